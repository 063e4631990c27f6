/*
 * semihost.c - ARM semihosting, the minimal set (see semihost.h).
 */
#include "semihost.h"

#include <string.h>

#define SYS_OPEN 0x01
#define SYS_CLOSE 0x02
#define SYS_WRITE0 0x04
#define SYS_WRITE 0x05
#define SYS_READ 0x06
#define SYS_GET_CMDLINE 0x15
#define SYS_EXIT_EXTENDED 0x20
#define ADP_Stopped_ApplicationExit 0x20026u

static int sh_call(int op, void *arg)
{
    register int r0 __asm__("r0") = op;
    register void *r1 __asm__("r1") = arg;
    __asm volatile("bkpt #0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

int sh_open(const char *path, int mode)
{
    uintptr_t a[3];
    a[0] = (uintptr_t)path;
    a[1] = (uintptr_t)mode;
    a[2] = (uintptr_t)strlen(path);
    return sh_call(SYS_OPEN, a);
}

int sh_close(int fd)
{
    uintptr_t a[1];
    a[0] = (uintptr_t)fd;
    return sh_call(SYS_CLOSE, a);
}

size_t sh_read(int fd, void *buf, size_t n)
{
    uintptr_t a[3];
    a[0] = (uintptr_t)fd;
    a[1] = (uintptr_t)buf;
    a[2] = (uintptr_t)n;
    return (size_t)sh_call(SYS_READ, a);
}

size_t sh_write(int fd, const void *buf, size_t n)
{
    uintptr_t a[3];
    a[0] = (uintptr_t)fd;
    a[1] = (uintptr_t)buf;
    a[2] = (uintptr_t)n;
    return (size_t)sh_call(SYS_WRITE, a);
}

int sh_cmdline(char *buf, size_t cap)
{
    uintptr_t a[2];
    a[0] = (uintptr_t)buf;
    a[1] = (uintptr_t)cap;
    return sh_call(SYS_GET_CMDLINE, a);
}

void sh_puts(const char *s) { (void)sh_call(SYS_WRITE0, (void *)(uintptr_t)s); }

void sh_exit(int code)
{
    uintptr_t a[2];
    a[0] = ADP_Stopped_ApplicationExit;
    a[1] = (uintptr_t)code;
    (void)sh_call(SYS_EXIT_EXTENDED, a);
    for (;;) {}
}
