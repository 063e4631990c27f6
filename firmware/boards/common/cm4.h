/*
 * cm4.h - the few Cortex-M4 core registers the boards use (ARMv7-M ARM B3).
 */
#ifndef ADSE_CM4_H
#define ADSE_CM4_H

#include <stdint.h>

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u) /* SysTick control and status */
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u) /* reload value (24 bit) */
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u) /* current value (counts down) */
#define SYST_CSR_ENABLE 1u
#define SYST_CSR_TICKINT 2u
#define SYST_CSR_CLKSOURCE 4u /* 1: processor clock */

void Reset_Handler(void);
void Default_Handler(void);
void SysTick_Handler(void);

#endif /* ADSE_CM4_H */
