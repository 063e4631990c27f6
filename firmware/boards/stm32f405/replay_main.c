/*
 * replay_main.c - the stm32f405 replay image: the board's own startup and
 * vector table (96 interrupts), flash/SRAM map, clock tree (clock.c) and
 * USART1 console (usart.c), running the replay (boards/common/replay_run.c)
 * where the flight controller's drivers would be. `make test` boots it under
 * QEMU 7.2's netduinoplus2 (an STM32F405RG) and compares its output stream
 * with the host build's:
 *
 *   qemu-system-arm -M netduinoplus2 -nographic \
 *       -semihosting-config enable=on,target=native \
 *       -kernel adse-stm32f405-replay.elf -icount shift=0,sleep=off -append "IN.adri OUT.adro"
 *
 * What QEMU 7.2 does not model, and what this image does about it:
 *  - the RCC and the flash interface (unimplemented devices: writes ignored,
 *    reads 0): stm32_clock_init runs the real sequence, times out on HSERDY and
 *    reports it on the console; the machine clocks the core and SysTick at a
 *    fixed 168 MHz anyway, which is the rate the clock tree sets on the chip,
 *    so SysTick is programmed for 168 MHz and the replay's calibration (67200
 *    counts per 400000 instructions) confirms the rate;
 *  - the 64 KiB CCM at 0x10000000 (unmapped): link_replay.ld puts the stack at
 *    the top of SRAM instead (link.ld, the flight image, keeps it in CCM);
 *  - OTP: the team key is the replay HAL's test key, not adse_hal_team_key's
 *    OTP read of board.c (QEMU has no OTP block; an access would fault).
 */
#include "replay_run.h"
#include "stm32f405.h"

#define CONSOLE_BAUD 115200u

void board_console_puts(const char *s) { stm32_usart1_puts(s); }

int main(void)
{
    const stm32_clock_t clk = stm32_clock_init();
    stm32_usart1_init(clk.pclk2_hz, CONSOLE_BAUD);
    board_console_puts("adse-fw: board stm32f405 (USART1 console); clock: ");
    board_console_puts(stm32_clock_step_str(clk.failed));
    board_console_puts("\n");
    adse_replay_run(STM32_SYSCLK_HZ);
}
