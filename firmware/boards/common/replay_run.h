/*
 * replay_run.h - the replay run of the boards that run under QEMU (the
 * qemu-mps2-an386 board, the stm32f405 replay image): a recorded input stream
 * (adse_replay.h) through the firmware loop and the replay HAL, the files
 * through semihosting, the figures on the board's console. The board brings
 * up its clocks and console, then calls adse_replay_run.
 */
#ifndef ADSE_REPLAY_RUN_H
#define ADSE_REPLAY_RUN_H

#include <stdint.h>

/* The board's console (semihosting SYS_WRITE0, a USART, ...): s as is, no newline added. Blocking. */
void board_console_puts(const char *s);

/*
 * Replay the stream named on the QEMU command line (replay_run.c), pacing the
 * ticks with SysTick on the processor clock, which counts systick_hz per
 * second (a multiple of 500, at most 500 * 2^24). Exits through semihosting
 * with 0 (done), 1 (I/O or format error) or 2 (loop init refused).
 */
void adse_replay_run(uint32_t systick_hz) __attribute__((noreturn));

#endif /* ADSE_REPLAY_RUN_H */
