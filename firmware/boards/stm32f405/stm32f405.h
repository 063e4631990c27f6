/*
 * stm32f405.h - the STM32F405 registers the board uses (RM0090) and its
 * clock tree (clock.c) and debug console (usart.c).
 */
#ifndef ADSE_STM32F405_H
#define ADSE_STM32F405_H

#include <stdint.h>

#define STM32_REG(a) (*(volatile uint32_t *)(a))
#define RCC_CR STM32_REG(0x40023800u)
#define RCC_PLLCFGR STM32_REG(0x40023804u)
#define RCC_CFGR STM32_REG(0x40023808u)
#define RCC_AHB1ENR STM32_REG(0x40023830u)
#define RCC_APB2ENR STM32_REG(0x40023844u)
#define FLASH_ACR STM32_REG(0x40023C00u)
#define FLASH_KEYR STM32_REG(0x40023C04u)
#define FLASH_SR STM32_REG(0x40023C0Cu)
#define FLASH_CR STM32_REG(0x40023C10u)
#define FLASH_SR_BSY (1u << 16)
#define FLASH_SR_ERRORS 0xF2u /* PGSERR PGPERR PGAERR WRPERR OPERR */
#define FLASH_CR_PG (1u << 0)
#define FLASH_CR_LOCK (1u << 31)
#define FLASH_KEY1 0x45670123u
#define FLASH_KEY2 0xCDEF89ABu
#define GPIOA_MODER STM32_REG(0x40020000u)
#define GPIOA_AFRH STM32_REG(0x40020024u)
#define USART1_SR STM32_REG(0x40011000u)
#define USART1_DR STM32_REG(0x40011004u)
#define USART1_BRR STM32_REG(0x40011008u)
#define USART1_CR1 STM32_REG(0x4001100Cu)

#define STM32_HSI_HZ 16000000u
#define STM32_SYSCLK_HZ 168000000u /* with the PLL locked (clock.c) */

/* Where stm32_clock_init stopped: STM32_CLOCK_PLL is success. */
typedef enum {
    STM32_CLOCK_PLL = 0,     /* SYSCLK = PLL, 168 MHz */
    STM32_CLOCK_NO_HSE,      /* the crystal did not start (HSERDY not set) */
    STM32_CLOCK_NO_PLL_LOCK, /* the PLL did not lock (PLLRDY not set) */
    STM32_CLOCK_NO_FLASH_WS, /* the flash did not accept 5 wait states (FLASH_ACR reads back otherwise) */
    STM32_CLOCK_NO_SWITCH    /* RCC_CFGR.SWS did not confirm the switch to the PLL */
} stm32_clock_step_t;

typedef struct {
    uint32_t sysclk_hz; /* the core and SysTick (CLKSOURCE=1) clock */
    uint32_t pclk2_hz;  /* APB2: USART1 */
    stm32_clock_step_t failed;
} stm32_clock_t;

/*
 * HSE crystal -> PLL -> 168 MHz, with every wait bounded: on a failure the
 * chip is left on the 16 MHz HSI (all bus prescalers 1, PLL off) and the
 * result says which step failed. The figures are what the registers confirm.
 */
stm32_clock_t stm32_clock_init(void);
const char *stm32_clock_step_str(stm32_clock_step_t s);

/* USART1 on PA9 (TX) / PA10 (RX), AF7, 8N1 at baud from an APB2 clock of pclk2_hz; transmit only. */
void stm32_usart1_init(uint32_t pclk2_hz, uint32_t baud);
/* Polled transmit of s (bytes as they are: no CR is added before LF). */
void stm32_usart1_puts(const char *s);

#endif /* ADSE_STM32F405_H */
