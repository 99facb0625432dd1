/*
 * src/fix.c - Q16.16 scalar arithmetic.
 *
 * Every function works on magnitudes in unsigned arithmetic and applies the
 * sign last, which gives rounding ties away from zero and keeps signed
 * overflow impossible.
 */
#include <qlight/fix.h>
#include "ql_internal.h"

unsigned ql_config(void)
{
    return (QL_CONFIG_WIDE_MUL ? QL_CONFIG_BIT_WIDE_MUL : 0u) | ql__raster_config();
}

ql_fix ql_fix_mul(ql_fix a, ql_fix b)
{
    return ql__mulsh16(a, b);
}

ql_fix ql_fix_div(ql_fix a, ql_fix b)
{
    if (b == 0)
        return a > 0 ? QL_FIX_MAX : a < 0 ? QL_FIX_MIN : 0;

    bool neg = (a < 0) != (b < 0);
    uint32_t ua = ql__uabs(a), ub = ql__uabs(b);
    /* Integer part first: 2^15 or more means |a/b| * 2^16 >= 2^31, which
     * saturates whatever the fraction (and INT32_MIN is the saturated value
     * of the one negative quotient of exactly -2^31 too). */
    uint32_t q = ua / ub;
    if (q >= 0x8000u)
        return neg ? QL_FIX_MIN : QL_FIX_MAX;
#if QL_CONFIG_WIDE_MUL && UINTPTR_MAX > 0xFFFFFFFFu
    /* 64-bit hosts divide in one instruction; same bits as the loop below. */
    q = (uint32_t)(((uint64_t)ua << 17) / ub);
#else
    uint32_t r = ua - q * ub;
    /* 17 more quotient bits: floor(ua * 2^17 / ub), then round the last. */
    q = (q << 17) | ql__divfrac(r, ub, 17);
#endif
    return ql__sat_mag32((q >> 1) + (q & 1u), neg);
}

ql_fix ql_fix_sqrt(ql_fix a)
{
    if (a <= 0)
        return 0;
    /* Digit-by-digit square root of a * 2^16 (48 bits, two bits a step):
     * the remainder never exceeds 2 * root + 1 < 2^25. */
    uint32_t x = (uint32_t)a, rem = 0, root = 0;
    for (int i = 0; i < 24; i++) {
        uint32_t pair = i < 16 ? (x >> 30) : 0u;
        x <<= 2;
        rem = (rem << 2) | pair;
        root <<= 1;
        uint32_t trial = (root << 1) | 1u;
        if (rem >= trial) {
            rem -= trial;
            root |= 1u;
        }
    }
    /* a*2^16 = root^2 + rem; round up iff a*2^16 > (root + 1/2)^2, i.e. rem > root. */
    return (ql_fix)(root + (rem > root ? 1u : 0u));
}

uint32_t ql__rsqrt_norm(uint32_t x)
{
    /* Seed: linear interpolation in a 192-interval table of 1/sqrt over
     * [1/4, 1), relative error below 2^-15. */
    unsigned i = (unsigned)(x >> 24) - 64u;
    uint32_t f = (x >> 8) & 0xFFFFu;
    uint32_t t0 = ql__rsqrt_table[i], t1 = ql__rsqrt_table[i + 1];
    uint32_t y = 0x40000000u + ((t0 - (((t0 - t1) * f) >> 16)) << 14);

    /* One Newton step, y += y (1 - X y^2) / 2, with the residual
     * d = (1 - X y^2) * 2^28 formed exactly enough (two full products) and
     * the small correction from a 16x16 product. */
    uint32_t u = ql__umulhi(x, ql__umulhi(y, y)); /* X y^2 in Q4.28 */
    uint32_t d = u <= 0x10000000u ? 0x10000000u - u : u - 0x10000000u;
    if (d > 0xFFFFu)
        d = 0xFFFFu; /* cannot happen with this seed; keeps the product in range */
    uint32_t c = ((y >> 15) * d) >> 14;
    return u <= 0x10000000u ? y + c : y - c;
}

ql_fix ql_fix_rsqrt(ql_fix a)
{
    if (a <= 0)
        return QL_FIX_MAX;
    /* a = x * 4^-k with x in [2^30, 2^32); then 1/sqrt(a / 2^16) * 2^16
     * = 2^24 / sqrt(a) = y * 2^(k - 22), y = 2^30 / sqrt(x / 2^32). */
    uint32_t x = (uint32_t)a;
    unsigned k = ql__clz32(x) >> 1;
    x <<= 2 * k;
    uint32_t y = ql__rsqrt_norm(x);
    unsigned sh = 22u - k; /* k <= 15, so sh >= 7 */
    return (ql_fix)((y + (1u << (sh - 1))) >> sh);
}

ql_fix ql_fix_add(ql_fix a, ql_fix b) { return ql__adds(a, b); }
ql_fix ql_fix_sub(ql_fix a, ql_fix b) { return ql__subs(a, b); }

ql_fix ql_fix_abs(ql_fix a)
{
    return a == QL_FIX_MIN ? QL_FIX_MAX : a < 0 ? -a : a;
}

ql_fix ql_fix_clamp(ql_fix a, ql_fix lo, ql_fix hi)
{
    return a < lo ? lo : a > hi ? hi : a;
}

ql_fix ql_fix_from_int(int32_t i)
{
    if (i > 32767)
        return QL_FIX_MAX;
    if (i < -32768)
        return QL_FIX_MIN;
    return (ql_fix)(i * QL_FIX_ONE);
}

int32_t ql_fix_round(ql_fix a)
{
    uint32_t m = ql__uabs(a);
    uint32_t r = (m + 0x8000u) >> 16;
    return a < 0 ? -(int32_t)r : (int32_t)r;
}
