/*
 * qlight/config.h - build options.
 *
 * Every option is 0 or 1 and is tested with #if, so -Wundef catches a
 * misspelled name.  Defaults sit behind #ifndef; define QL_CONFIG_USER_FILE
 * (as a quoted file name) to pull in a file of your own overrides first.
 * ql_config() reports the options the library was actually compiled with,
 * so a build can assert that its settings took effect.
 */
#ifndef QLIGHT_CONFIG_H
#define QLIGHT_CONFIG_H

#ifdef QL_CONFIG_USER_FILE
#include QL_CONFIG_USER_FILE
#endif

/*
 * QL_CONFIG_WIDE_MUL: 1 = form 32x32->64 products with the compiler's 64-bit
 * multiply (one instruction on Cortex-M3/M4, RV32IM and 64-bit hosts);
 * 0 = form them from four 16x16->32 partial products, which avoids the
 * 41-instruction __aeabi_lmul call on Cortex-M0/M0+ (armv6-m).
 * Both paths compute the exact product, so results are bit-identical.
 * Default: 0 on armv6-m and on RISC-V without the M extension, else 1.
 */
#ifndef QL_CONFIG_WIDE_MUL
#if defined(__ARM_ARCH_6M__) || (defined(__riscv) && !defined(__riscv_mul))
#define QL_CONFIG_WIDE_MUL 0
#else
#define QL_CONFIG_WIDE_MUL 1
#endif
#endif

#if QL_CONFIG_WIDE_MUL != 0 && QL_CONFIG_WIDE_MUL != 1
#error "QL_CONFIG_WIDE_MUL must be 0 or 1"
#endif

/* Bits returned by ql_config(). */
#define QL_CONFIG_BIT_WIDE_MUL 0x1u

#endif /* QLIGHT_CONFIG_H */
