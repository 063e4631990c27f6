/*
 * semihost.h - ARM semihosting (bkpt 0xAB) calls used by the replay boards:
 * host files, the console and exit. Blocking (the debugger/QEMU services the
 * call); only the replay boards use them, never the loop.
 */
#ifndef ADSE_SEMIHOST_H
#define ADSE_SEMIHOST_H

#include <stddef.h>
#include <stdint.h>

#define SH_MODE_RB 1 /* fopen "rb" */
#define SH_MODE_WB 5 /* fopen "wb" */

/* Handle (>= 0) or -1. */
int sh_open(const char *path, int mode);
int sh_close(int fd);
/* Bytes NOT read/written (0 = all), as the semihosting spec defines. */
size_t sh_read(int fd, void *buf, size_t n);
size_t sh_write(int fd, const void *buf, size_t n);
/* The command line given to QEMU (-append), NUL-terminated; 0 or -1. */
int sh_cmdline(char *buf, size_t cap);
void sh_puts(const char *s); /* console, no newline added */
void sh_exit(int code) __attribute__((noreturn));

#endif /* ADSE_SEMIHOST_H */
