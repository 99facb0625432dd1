/*
 * tests/mcu/sys_hosted.c - just enough of a hosted C environment under the
 * firmware runtime to run the project's unit tests (tests/test_*.c) on a
 * target: stdio to the semihosting console, malloc from the RAM between
 * .bss and the stack, exit() to qemu's exit status, and an environment
 * holding QL_TEST_SCALE so that qt_scaled() scales the random-case counts
 * down for qemu (FW_TEST_SCALE, a string, from the make file).
 *
 * Arm: newlib's libc and libm with these system calls.  RISC-V (the
 * riscv64-unknown-elf toolchain has no libc): picolibc's, with its stdio
 * streams defined here and its heap between the linker's __heap_start and
 * __heap_end.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <errno.h>
#include "fw.h"

#ifndef FW_TEST_SCALE
#define FW_TEST_SCALE "0.01"
#endif

static char scale_var[] = "QL_TEST_SCALE=" FW_TEST_SCALE;
static char *env_vars[] = { scale_var, 0 };
char **environ = env_vars;

void _exit(int code);
void _exit(int code)
{
    fflush(stdout);
    fw_exit(code);
}

#if defined(__arm__)
#include <sys/stat.h>

extern char _ebss[], _estack[], FW_STACK_SIZE[];

int _write(int fd, const char *buf, int n);
int _read(int fd, char *buf, int n);
int _close(int fd);
int _lseek(int fd, int off, int whence);
int _fstat(int fd, struct stat *st);
int _isatty(int fd);
int _getpid(void);
int _kill(int pid, int sig);
void *_sbrk(ptrdiff_t incr);

int _write(int fd, const char *buf, int n)
{
    (void)fd;
    fw_write(buf, (size_t)n);
    return n;
}

int _read(int fd, char *buf, int n)
{
    (void)fd;
    (void)buf;
    (void)n;
    return 0;
}

int _close(int fd)
{
    (void)fd;
    return -1;
}

int _lseek(int fd, int off, int whence)
{
    (void)fd;
    (void)off;
    (void)whence;
    return 0;
}

int _fstat(int fd, struct stat *st)
{
    (void)fd;
    st->st_mode = S_IFCHR;
    return 0;
}

int _isatty(int fd)
{
    (void)fd;
    return 1;               /* line buffered: each line reaches the console */
}

int _getpid(void)
{
    return 1;
}

int _kill(int pid, int sig)
{
    (void)pid;
    fw_printf("killed by signal %d\n", sig);
    fw_exit(128 + sig);
}

void *_sbrk(ptrdiff_t incr)
{
    static char *brk;
    char *limit = _estack - (uintptr_t)FW_STACK_SIZE, *old;
    if (!brk)
        brk = (char *)(((uintptr_t)_ebss + 7u) & ~(uintptr_t)7u);
    if (incr > limit - brk) {
        errno = ENOMEM;
        return (void *)-1;
    }
    old = brk;
    brk += incr;
    return old;
}
#else
static int put(char c, FILE *f)
{
    (void)f;
    fw_write(&c, 1);
    if (c == '\n')
        fw_flush();
    return (unsigned char)c;
}

static FILE console = FDEV_SETUP_STREAM(put, NULL, NULL, _FDEV_SETUP_WRITE);
FILE *const stdin = &console;
FILE *const stdout = &console;
FILE *const stderr = &console;
#endif
