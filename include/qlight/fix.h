/*
 * qlight/fix.h - Q16.16 fixed-point scalars.
 *
 * A ql_fix holds value * 65536 in an int32_t: range [-32768, 32768 - 2^-16],
 * resolution 2^-16 (one LSB).  Every function here is total: any pair of
 * int32 inputs gives a defined result, never undefined behaviour.
 *
 * Rounding: "to nearest" means the exact result rounded to the nearest
 * multiple of 2^-16, ties away from zero (so f(-a, b) == -f(a, b)).
 * Saturation: a result beyond the range becomes QL_FIX_MAX or QL_FIX_MIN,
 * by the sign of the exact result.
 */
#ifndef QLIGHT_FIX_H
#define QLIGHT_FIX_H

#include <stdint.h>
#include <qlight/config.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef int32_t ql_fix;                 /* Q16.16 */
typedef int32_t ql_angle;               /* binary angle: 65536 units per full turn */

#define QL_FIX_ONE   65536
#define QL_FIX_HALF  32768
#define QL_FIX_MAX   INT32_MAX
#define QL_FIX_MIN   INT32_MIN
#define QL_FIX_SHIFT 16

/* Integer constant -> ql_fix, for |i| <= 32767 (a constant expression). */
#define QL_FIX_INT(i) ((ql_fix)((i) * QL_FIX_ONE))
/* n/d as a ql_fix constant, rounded to nearest, for n*65536 within int32 and d > 0. */
#define QL_FIX_RATIO(n, d)                                                    \
    ((ql_fix)((n) >= 0 ? (((n) * QL_FIX_ONE) + (d) / 2) / (d)                  \
                       : -((((-(n)) * QL_FIX_ONE) + (d) / 2) / (d))))

/**
 * Product a*b, rounded to nearest, saturating.
 * @return the exact product rounded to nearest (error <= 0.5 LSB), or
 *         QL_FIX_MAX / QL_FIX_MIN where it does not fit.
 */
ql_fix ql_fix_mul(ql_fix a, ql_fix b);

/**
 * Quotient a/b, rounded to nearest, saturating (error <= 0.5 LSB).
 * b == 0: QL_FIX_MAX for a > 0, QL_FIX_MIN for a < 0, 0 for a == 0.
 */
ql_fix ql_fix_div(ql_fix a, ql_fix b);

/**
 * Square root, rounded to nearest (error <= 0.5 LSB).  a <= 0 gives 0.
 */
ql_fix ql_fix_sqrt(ql_fix a);

/**
 * Reciprocal square root 1/sqrt(a), within 1 LSB of the exact value.
 * a <= 0 gives QL_FIX_MAX.  The largest result, for a = 1 LSB, is 256.0.
 */
ql_fix ql_fix_rsqrt(ql_fix a);

/** a + b, saturating. */
ql_fix ql_fix_add(ql_fix a, ql_fix b);
/** a - b, saturating. */
ql_fix ql_fix_sub(ql_fix a, ql_fix b);
/** |a|, saturating (|QL_FIX_MIN| gives QL_FIX_MAX). */
ql_fix ql_fix_abs(ql_fix a);
/** a clamped to [lo, hi] (lo <= hi). */
ql_fix ql_fix_clamp(ql_fix a, ql_fix lo, ql_fix hi);
/** Integer i as a ql_fix, saturating. */
ql_fix ql_fix_from_int(int32_t i);
/** Nearest integer to a, ties away from zero. */
int32_t ql_fix_round(ql_fix a);

/** The QL_CONFIG_BIT_* options this library was compiled with. */
unsigned ql_config(void);

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_FIX_H */
