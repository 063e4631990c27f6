/*
 * clock.c - the STM32F405 clock tree (RM0090 section 6): the HSE crystal
 * (HSE_HZ, 8 MHz on most F4 flight controllers; PORTING POINT) -> PLL with
 * M = HSE/2 MHz (VCO input 2 MHz, the jitter optimum), N = 168, P = 2, Q = 7
 * -> VCO 336 MHz, SYSCLK 168 MHz, AHB 168 MHz,
 * APB1 42 MHz (/4), APB2 84 MHz (/2), USB/SDIO 48 MHz; flash 5 wait states
 * with prefetch and both caches (RM0090 table 10, 2.7-3.6 V). The F405's
 * regulator resets to scale 1 (PWR_CR.VOS = 1), which 168 MHz needs.
 *
 * Every wait is bounded (CLOCK_POLLS: about 60 ms on the 16 MHz HSI; a
 * crystal starts in 2 ms): a board whose crystal does not start or whose PLL
 * does not lock keeps running on the HSI and says so (stm32_clock_t), instead
 * of hanging in reset.
 *
 * Under QEMU 7.2 (netduinoplus2) the RCC and the flash interface are
 * unimplemented devices: writes are ignored and reads return 0, so HSERDY
 * never sets and the result is STM32_CLOCK_NO_HSE; the machine runs the core
 * and SysTick at a fixed 168 MHz whatever the RCC says (replay_main.c).
 */
#include "stm32f405.h"

#define HSE_HZ 8000000u
#define CLOCK_POLLS 200000u

#define RCC_CR_HSEON (1u << 16)
#define RCC_CR_HSERDY (1u << 17)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define PLLCFGR_VALUE                                                                                                  \
    ((HSE_HZ / 2000000u) | (168u << 6) | (0u << 16) /* P = 2 */ | (1u << 22) /* source HSE */ | (7u << 24))
#define CFGR_SW_PLL 2u
#define CFGR_SWS_MASK (3u << 2)
#define CFGR_SWS_PLL (2u << 2)
#define CFGR_PRESCALERS ((5u << 10) /* APB1 /4 */ | (4u << 13) /* APB2 /2 */)
#define FLASH_ACR_5WS (5u | (1u << 8) | (1u << 9) | (1u << 10)) /* latency, PRFTEN, ICEN, DCEN */

/* Poll until (reg & mask) == want, at most CLOCK_POLLS reads. */
static int wait_bits(volatile uint32_t *reg, uint32_t mask, uint32_t want)
{
    uint32_t k;
    for (k = 0; k < CLOCK_POLLS; ++k) {
        if ((*reg & mask) == want) return 1;
    }
    return 0;
}

static stm32_clock_t on_hsi(stm32_clock_step_t failed)
{
    stm32_clock_t c;
    RCC_CFGR = 0u; /* SYSCLK = HSI, every prescaler 1 */
    (void)wait_bits(&RCC_CFGR, CFGR_SWS_MASK, 0u);
    RCC_CR &= ~RCC_CR_PLLON;
    c.sysclk_hz = STM32_HSI_HZ;
    c.pclk2_hz = STM32_HSI_HZ;
    c.failed = failed;
    return c;
}

stm32_clock_t stm32_clock_init(void)
{
    stm32_clock_t c;
    RCC_CR |= RCC_CR_HSEON;
    if (!wait_bits(&RCC_CR, RCC_CR_HSERDY, RCC_CR_HSERDY)) return on_hsi(STM32_CLOCK_NO_HSE);
    RCC_PLLCFGR = PLLCFGR_VALUE;
    RCC_CR |= RCC_CR_PLLON;
    if (!wait_bits(&RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY)) return on_hsi(STM32_CLOCK_NO_PLL_LOCK);
    FLASH_ACR = FLASH_ACR_5WS;
    if (!wait_bits(&FLASH_ACR, 7u, 5u)) return on_hsi(STM32_CLOCK_NO_FLASH_WS);
    RCC_CFGR = CFGR_PRESCALERS;
    RCC_CFGR = CFGR_PRESCALERS | CFGR_SW_PLL;
    if (!wait_bits(&RCC_CFGR, CFGR_SWS_MASK, CFGR_SWS_PLL)) return on_hsi(STM32_CLOCK_NO_SWITCH);
    c.sysclk_hz = STM32_SYSCLK_HZ;
    c.pclk2_hz = STM32_SYSCLK_HZ / 2u;
    c.failed = STM32_CLOCK_PLL;
    return c;
}

const char *stm32_clock_step_str(stm32_clock_step_t s)
{
    switch (s) {
    case STM32_CLOCK_PLL: return "PLL locked, SYSCLK 168 MHz";
    case STM32_CLOCK_NO_HSE: return "HSE did not start (RCC_CR.HSERDY never set), running on the 16 MHz HSI";
    case STM32_CLOCK_NO_PLL_LOCK: return "PLL did not lock (RCC_CR.PLLRDY never set), running on the 16 MHz HSI";
    case STM32_CLOCK_NO_FLASH_WS: return "FLASH_ACR did not take 5 wait states, running on the 16 MHz HSI";
    case STM32_CLOCK_NO_SWITCH: return "RCC_CFGR.SWS did not confirm the PLL, running on the 16 MHz HSI";
    }
    return "?";
}
