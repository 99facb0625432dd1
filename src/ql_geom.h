/*
 * src/ql_geom.h - exact accumulation helpers for the transform, mesh and
 * draw modules.  Not installed, not part of the API.
 *
 * A ql__acc holds a sum of 32x32-bit products exactly, as the sum of the
 * positive and the sum of the negative products (two uint64 magnitudes).
 * Operands are clamped to [-INT32_MAX, INT32_MAX] first (INT32_MIN counts
 * as -INT32_MAX: one LSB on a value that saturates anyway), so each product
 * is below 2^62 and four of them fit each magnitude.  Only 64-bit adds,
 * compares and constant shifts: nothing calls a libgcc helper on armv6-m.
 */
#ifndef QL_GEOM_H
#define QL_GEOM_H

#include "ql_internal.h"
#include <qlight/mat.h>

#if defined(__GNUC__)
#define QL_NOINLINE __attribute__((noinline))
#else
#define QL_NOINLINE
#endif

typedef struct { uint64_t pos, neg; } ql__acc;

QL_INLINE uint32_t ql__uabs_c(int32_t a)
{
    uint32_t u = ql__uabs(a);
    return u > 0x7FFFFFFFu ? 0x7FFFFFFFu : u;
}

/* acc += a * b (at most 4 calls per accumulator). */
QL_INLINE void ql__acc_mul(ql__acc *acc, int32_t a, int32_t b)
{
    uint64_t p = ql__umul64(ql__uabs_c(a), ql__uabs_c(b));
    if ((a < 0) != (b < 0))
        acc->neg += p;
    else
        acc->pos += p;
}

/* acc += v * 2^16 (a Q16 value added to a Q32 sum). */
QL_INLINE void ql__acc_add16(ql__acc *acc, int32_t v)
{
    uint64_t p = (uint64_t)ql__uabs_c(v) << 16;
    if (v < 0)
        acc->neg += p;
    else
        acc->pos += p;
}

/* Magnitude and sign of the sum. */
QL_INLINE uint64_t ql__acc_mag(const ql__acc *acc, bool *neg)
{
    if (acc->pos >= acc->neg) {
        *neg = false;
        return acc->pos - acc->neg;
    }
    *neg = true;
    return acc->neg - acc->pos;
}

/* round(sum / 2^16), ties away from zero, saturating to int32. */
QL_INLINE int32_t ql__acc_q16(const ql__acc *acc)
{
    bool neg;
    uint64_t m = ql__acc_mag(acc, &neg);
    return ql__sat_mag64((m >> 16) + ((m >> 15) & 1u), neg);
}

/* v >> s for s < 64 without a variable 64-bit shift (no __aeabi_llsr). */
QL_INLINE uint64_t ql__shr64(uint64_t v, unsigned s)
{
    uint32_t lo = (uint32_t)v, hi = (uint32_t)(v >> 32);
    if (s >= 32u) {
        lo = s >= 64u ? 0u : hi >> (s - 32u);
        hi = 0;
    } else if (s) {
        lo = (lo >> s) | (hi << (32u - s));
        hi >>= s;
    }
    return ((uint64_t)hi << 32) | lo;
}

/* Number of significant bits of v (0 for v == 0). */
QL_INLINE unsigned ql__bits64(uint64_t v)
{
    uint32_t hi = (uint32_t)(v >> 32), lo = (uint32_t)v;
    if (hi)
        return 64u - ql__clz32(hi);
    return lo ? 32u - ql__clz32(lo) : 0u;
}

#endif /* QL_GEOM_H */

/*
 * Fast path for sums of at most four products whose operands all lie in
 * [-2^30, 2^30]: each product is below 2^60 in magnitude and the sum below
 * 2^62, so plain modular uint64 arithmetic holds it exactly and its top
 * bit is its sign.  The result is bit-identical to the ql__acc path.
 */
QL_INLINE bool ql__small30(int32_t v)
{
    return (uint32_t)v + 0x40000000u <= 0x80000000u;
}

/* a * b modulo 2^64 (two's complement), from the unsigned product. */
QL_INLINE uint64_t ql__smul_mod(int32_t a, int32_t b)
{
#if QL_CONFIG_WIDE_MUL
    return (uint64_t)((int64_t)a * b);
#else
    uint32_t ua = (uint32_t)a, ub = (uint32_t)b;
    uint32_t corr = (a < 0 ? ub : 0u) + (b < 0 ? ua : 0u);
    return ql__umul64(ua, ub) - ((uint64_t)corr << 32);
#endif
}

/* round(s / 2^16), ties away from zero, saturating; s a signed sum below 2^62 held mod 2^64. */
QL_INLINE int32_t ql__mod_q16(uint64_t s)
{
    bool neg = (s >> 63) != 0;
    uint64_t m = neg ? 0u - s : s;
    return ql__sat_mag64((m + 0x8000u) >> 16, neg);
}

/* m[0] x + m[1] y + m[2] z + m[3] (x 2^16), fast when every operand is small. */
QL_INLINE int32_t ql__row4(const int32_t m[4], int32_t x, int32_t y, int32_t z, bool fast)
{
    if (fast) {
        uint64_t s = ql__smul_mod(m[0], x) + ql__smul_mod(m[1], y) + ql__smul_mod(m[2], z) +
                     ((uint64_t)(uint32_t)m[3] << 16) - (m[3] < 0 ? (uint64_t)1 << 48 : 0u);
        return ql__mod_q16(s);
    } else {
        ql__acc acc = {0, 0};
        ql__acc_mul(&acc, m[0], x);
        ql__acc_mul(&acc, m[1], y);
        ql__acc_mul(&acc, m[2], z);
        ql__acc_add16(&acc, m[3]);
        return ql__acc_q16(&acc);
    }
}

/* The same for three products (no translation). */
QL_INLINE int32_t ql__row3(const int32_t m[3], int32_t x, int32_t y, int32_t z, bool fast)
{
    if (fast) {
        return ql__mod_q16(ql__smul_mod(m[0], x) + ql__smul_mod(m[1], y) + ql__smul_mod(m[2], z));
    } else {
        ql__acc acc = {0, 0};
        ql__acc_mul(&acc, m[0], x);
        ql__acc_mul(&acc, m[1], y);
        ql__acc_mul(&acc, m[2], z);
        return ql__acc_q16(&acc);
    }
}

/* Whether every element of an n-element array is small (ql__small30). */
QL_INLINE bool ql__all_small(const int32_t *v, unsigned n)
{
    unsigned i;
    for (i = 0; i < n; i++)
        if (!ql__small30(v[i]))
            return false;
    return true;
}

/*
 * Fastest path, for operands all below 2^22 in magnitude (64.0 in Q16):
 * both factors split into a signed high and an unsigned low 16-bit half,
 * every partial product and every partial sum fits 32 bits, so a row costs
 * twelve 32-bit multiplies (one instruction each on Cortex-M0) and no
 * 64-bit arithmetic.  Exact, rounded once (ties away from zero): the same
 * bits as ql__row4.
 */
typedef ql_split16 ql__split;

QL_INLINE bool ql__small22(int32_t v)
{
    return (uint32_t)v + 0x00400000u < 0x00800000u;
}

QL_INLINE ql__split ql__split16(int32_t v)
{
    ql__split s;
    s.h = (int16_t)(v < 0 ? ~(~v >> 16) : v >> 16);   /* floor(v / 2^16): one arithmetic shift */
    s.l = (uint16_t)((uint32_t)v & 0xFFFFu);
    return s;
}

/* m[0] x + m[1] y + m[2] z + (m[3] if translate) in Q16; all |.| < 2^22. */
QL_INLINE int32_t ql__row_small(const ql__split m[4], const ql__split p[3], bool translate)
{
    int32_t a = 0;
    uint32_t bh = 0, bl = 0;
    int k;
    for (k = 0; k < 3; k++) {
        uint32_t ll = (uint32_t)m[k].l * p[k].l;
        a += (int32_t)m[k].h * p[k].h * 65536 + (int32_t)m[k].h * (int32_t)p[k].l +
             (int32_t)m[k].l * (int32_t)p[k].h;
        bh += ll >> 16;
        bl += ll & 0xFFFFu;
    }
    if (translate)
        a += (int32_t)m[3].h * 65536 + (int32_t)m[3].l;
    {
        int32_t q = a + (int32_t)bh + (int32_t)(bl >> 16);
        uint32_t r = bl & 0xFFFFu;
        return q + (r > 0x8000u || (r == 0x8000u && q >= 0) ? 1 : 0);
    }
}
