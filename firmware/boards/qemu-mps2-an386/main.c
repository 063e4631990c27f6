/*
 * main.c - qemu-mps2-an386 board (Cortex-M4F, AN386 FPGA image): the replay
 * run (boards/common/replay_run.c) with SysTick on the 25 MHz SYSCLK that QEMU
 * models for this machine and the semihosting console.
 *
 *   qemu-system-arm -M mps2-an386 -nographic \
 *       -semihosting-config enable=on,target=native -kernel adse.elf \
 *       [-icount shift=0] -append "IN.adri OUT.adro"
 */
#include "replay_run.h"
#include "semihost.h"

#define SYSCLK_HZ 25000000u

void board_console_puts(const char *s) { sh_puts(s); }

int main(void) { adse_replay_run(SYSCLK_HZ); }
