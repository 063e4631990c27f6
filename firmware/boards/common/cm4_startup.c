/*
 * cm4_startup.c - Cortex-M4F vector table and reset handler shared by the
 * boards. The board's linker script provides the symbols below; the board
 * defines main() and may override any handler (weak aliases).
 *
 * Reset: enable the FPU (CPACR CP10/CP11 full access) before any floating
 * point instruction, copy .data from flash, zero .bss, run main.
 * ADSE_BOARD_NUM_IRQ (compile-time) sizes the external interrupt part.
 */
#include <stdint.h>

/* External interrupt vectors, a multiple of 16 (>= the device's count). */
#ifndef ADSE_BOARD_NUM_IRQ
#define ADSE_BOARD_NUM_IRQ 32
#endif
#define D4 Default_Handler, Default_Handler, Default_Handler, Default_Handler
#define D16 D4, D4, D4, D4
#if ADSE_BOARD_NUM_IRQ == 32
#define IRQ_VECTORS D16, D16
#elif ADSE_BOARD_NUM_IRQ == 96
#define IRQ_VECTORS D16, D16, D16, D16, D16, D16
#else
#error "ADSE_BOARD_NUM_IRQ must be 32 or 96"
#endif

extern uint32_t __stack_top[]; /* initial MSP */
extern uint32_t __data_load[], __data_start[], __data_end[];
extern uint32_t __bss_start[], __bss_end[];

int main(void);
void Reset_Handler(void);
void Default_Handler(void);
void NMI_Handler(void) __attribute__((weak, alias("Default_Handler")));
void HardFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void MemManage_Handler(void) __attribute__((weak, alias("Default_Handler")));
void BusFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void UsageFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SVC_Handler(void) __attribute__((weak, alias("Default_Handler")));
void DebugMon_Handler(void) __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

typedef void (*vector_t)(void);

__attribute__((section(".isr_vector"), used)) const vector_t adse_vectors[16 + ADSE_BOARD_NUM_IRQ] = {
    (vector_t)(uintptr_t)__stack_top,
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0,
    0,
    0,
    0,
    SVC_Handler,
    DebugMon_Handler,
    0,
    PendSV_Handler,
    SysTick_Handler,
    IRQ_VECTORS /* external interrupts: none is enabled by adse */
};

#define CPACR (*(volatile uint32_t *)0xE000ED88u)

void Reset_Handler(void)
{
    uint32_t *s, *d;
    CPACR |= (0xFu << 20); /* CP10, CP11: full access */
    __asm volatile("dsb\n\tisb" ::: "memory");
    for (s = __data_load, d = __data_start; d < __data_end;) *d++ = *s++;
    for (d = __bss_start; d < __bss_end;) *d++ = 0u;
    (void)main();
    for (;;) __asm volatile("wfi");
}

/* Unexpected exception: stop here (a debugger shows which via IPSR). */
void Default_Handler(void)
{
    for (;;) __asm volatile("bkpt #0");
}
