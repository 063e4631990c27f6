/*
 * usart.c - the debug console on USART1 (PA9 TX, PA10 RX, alternate function
 * 7), 8N1, polled transmit (RM0090 section 30). Under QEMU's netduinoplus2,
 * USART1 is the machine's first serial port (-nographic: stdout).
 */
#include "stm32f405.h"

#define RCC_AHB1ENR_GPIOAEN (1u << 0)
#define RCC_APB2ENR_USART1EN (1u << 4)
#define USART_SR_TXE (1u << 7)
#define USART_CR1_TE (1u << 3)
#define USART_CR1_UE (1u << 13)

void stm32_usart1_init(uint32_t pclk2_hz, uint32_t baud)
{
    RCC_AHB1ENR |= RCC_AHB1ENR_GPIOAEN;
    RCC_APB2ENR |= RCC_APB2ENR_USART1EN;
    (void)RCC_APB2ENR;                                          /* the enable takes 2 AHB cycles: read back */
    GPIOA_MODER = (GPIOA_MODER & ~(0xFu << 18)) | (0xAu << 18); /* PA9, PA10: alternate function */
    GPIOA_AFRH = (GPIOA_AFRH & ~(0xFFu << 4)) | (0x77u << 4);   /* AF7: USART1 */
    USART1_BRR = (pclk2_hz + baud / 2u) / baud;                 /* OVER8 = 0: USARTDIV * 16 */
    USART1_CR1 = USART_CR1_UE | USART_CR1_TE;
}

void stm32_usart1_puts(const char *s)
{
    for (; *s != '\0'; ++s) {
        while ((USART1_SR & USART_SR_TXE) == 0u) {}
        USART1_DR = (uint32_t)(uint8_t)*s;
    }
}
