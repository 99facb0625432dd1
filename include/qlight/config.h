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

/*
 * QL_CONFIG_RASTER_ASM: 1 = on armv6-m with GCC at -O1..-O3 (not -Os), the
 * depth-tested RGB565 Gouraud and flat row walks run as Thumb-1 assembly
 * (a Gouraud pixel 19.5 instructions instead of about 31, about 44 a row
 * instead of 112), and so do the prepared Phong spans of one and two point
 * lights with a local viewer (231 and about 338 a pixel instead of 543 and
 * 739; 192 and 204 for one light in the lerp modes); the same pixels;
 * 0 = the C walks everywhere.  Set 0 when building with
 * -fno-omit-frame-pointer (the loops need r7) or with a reserved r9
 * (-ffixed-r9, -msingle-pic-base: the walks use r8-r12 and lr, saved and
 * restored).
 */
#ifndef QL_CONFIG_RASTER_ASM
#define QL_CONFIG_RASTER_ASM 1
#endif

#if QL_CONFIG_RASTER_ASM != 0 && QL_CONFIG_RASTER_ASM != 1
#error "QL_CONFIG_RASTER_ASM must be 0 or 1"
#endif

/* Bits returned by ql_config(). */
#define QL_CONFIG_BIT_WIDE_MUL 0x1u
#define QL_CONFIG_BIT_RASTER_ASM 0x2u /* the assembly span is compiled in */

#endif /* QLIGHT_CONFIG_H */
