/*
 * examples/firmware/semihost.c - console and exit through semihosting.
 *
 * ARM (Thumb, M-profile): BKPT 0xAB with r0 = operation, r1 = argument.
 * RISC-V: the three-instruction sequence slli/ebreak/srai, uncompressed,
 * with a0/a1.  qemu runs with -semihosting-config enable=on,target=native.
 * SYS_EXIT_EXTENDED makes qemu exit with the given status, so a test's
 * result leaves qemu as its exit code.
 */
#include "fw.h"

#define SYS_WRITE0 0x04
#define SYS_EXIT 0x18
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

#if defined(__arm__)
static uintptr_t sh_call(uintptr_t op, const void *arg)
{
    register uintptr_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}
#elif defined(__riscv)
/* The sequence must not straddle a page: keep it aligned. */
__attribute__((noinline, aligned(16))) static uintptr_t sh_call(uintptr_t op, const void *arg)
{
    register uintptr_t a0 __asm__("a0") = op;
    register const void *a1 __asm__("a1") = arg;
    __asm__ volatile(".option push\n\t.option norvc\n\t"
                     "slli x0, x0, 0x1f\n\tebreak\n\tsrai x0, x0, 7\n\t"
                     ".option pop"
                     : "+r"(a0) : "r"(a1) : "memory");
    return a0;
}
#else
#error "fw: unsupported target"
#endif

/* Output is collected into lines: one semihosting call per line. */
static char line_buf[128];
static size_t line_len;

void fw_flush(void)
{
    if (line_len) {
        line_buf[line_len] = 0;
        sh_call(SYS_WRITE0, line_buf);
        line_len = 0;
    }
}

void fw_write(const char *s, size_t n)
{
    while (n--) {
        char c = *s++;
        if (c == 0)
            continue;               /* SYS_WRITE0 cannot carry a NUL */
        line_buf[line_len++] = c;
        if (c == '\n' || line_len == sizeof line_buf - 1)
            fw_flush();
    }
}

void fw_puts(const char *s)
{
    size_t n = 0;
    while (s[n])
        n++;
    fw_write(s, n);
}

void fw_exit(int code)
{
    uintptr_t blk[2];
    fw_flush();
    blk[0] = ADP_STOPPED_APPLICATION_EXIT;
    blk[1] = (uintptr_t)code;
    if (code == 0)
        sh_call(SYS_EXIT, (const void *)(uintptr_t)ADP_STOPPED_APPLICATION_EXIT);
    else
        sh_call(SYS_EXIT_EXTENDED, blk);
    for (;;) {
    }
}
