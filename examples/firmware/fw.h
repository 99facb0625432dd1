/*
 * examples/firmware/fw.h - the firmware runtime of the qlight examples.
 *
 * Bare-metal support for the example firmware, the benchmarks and the unit
 * tests run under qemu: console output and exit through semihosting, a
 * small printf, and a guest-side instruction counter.  Not part of the
 * library: a product replaces all of this with its own board support.
 *
 * Targets: Cortex-M (armv6-m and armv7e-m, startup_cm.c) and RV32
 * (startup_rv.S), selected by the compiler's predefined macros.
 */
#ifndef QL_FW_H
#define QL_FW_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

/* ------------------------------------------------------------ console */

/** Write bytes to the host console (buffered; flushed at '\n' and exit). */
void fw_write(const char *s, size_t n);
void fw_puts(const char *s);            /* no newline added */
void fw_flush(void);

/**
 * printf subset: flags "-+ 0#", width and precision (also '*'), length
 * hh h l ll z j t, conversions d i u o x X c s p % and, unless the build
 * defines FW_PRINTF_NO_FLOAT, f e g (doubles, to about 16 digits).
 */
int fw_printf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
int fw_vprintf(const char *fmt, va_list ap);
int fw_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap);
int fw_snprintf(char *buf, size_t size, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/** Leave qemu with this exit status (semihosting SYS_EXIT[_EXTENDED]). */
void fw_exit(int code) __attribute__((noreturn));

/* ------------------------------------------------- instruction counting */

/*
 * fw_count() is a free-running 64-bit counter: minstret on RISC-V (exact
 * under -icount shift=0), SysTick with CLKSOURCE=cpu on Cortex-M, which
 * under -icount shift=S advances FW_TICK_PS picoseconds per tick while
 * each instruction takes 2^S ns.  fw_count_insns() turns a difference of
 * two readings into instructions.  The make file passes the machine's
 * FW_TICK_PS and the FW_ICOUNT_SHIFT it runs qemu with; fw_count_init()
 * checks them against a loop of known length and reports a mismatch.
 */
void     fw_count_init(void);
uint64_t fw_count(void);
uint64_t fw_count_insns(uint64_t delta);
/** 0 when the counter agrees with a loop of known length (else prints why). */
int      fw_count_check(void);

/* ------------------------------------------------------------ helpers */

/** CRC-32 (IEEE 802.3, reflected, as zlib's crc32()), running form. */
uint32_t fw_crc32(uint32_t crc, const void *data, size_t n);

#endif /* QL_FW_H */
