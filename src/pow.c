/*
 * src/pow.c - x^n for the specular and spot terms.
 *
 * x^n = 2^-(n L) with L = -log2(x): log2 from a 256-interval table of the
 * mantissa with linear interpolation, 2^-t from a second one.  The cost is
 * the same for every n (two table look-ups, two 32x32 high products); the
 * error grows with n only through n times the log2 error, which the node
 * correction in src/tables.c keeps near 2^-21.5 where it matters (x near 1,
 * where x^n is large): about 5 LSB at n = 255.
 */
#include <qlight/pow.h>
#include "ql_internal.h"

int32_t ql__pow30(int32_t x30, unsigned n)
{
    if (n > QL_SHININESS_MAX)
        n = QL_SHININESS_MAX;
    if (n == 0)
        return QL_FIX_ONE; /* x^0 = 1, 0^0 included */
    if (x30 <= 0)
        return 0;
    if (x30 >= QL__ONE30)
        return QL_FIX_ONE;

    /* x = M 2^(1-s) with M = m / 2^31 in [1, 2); s >= 2 since x < 1. */
    uint32_t ux = (uint32_t)x30;
    unsigned s = ql__clz32(ux);
    uint32_t m = ux << s;
    unsigned j = (m >> 23) & 0xFFu;
    uint32_t g0 = ql__log2_table[j];
    uint32_t lg = g0 + ql__umulhi(ql__log2_table[j + 1] - g0, m << 9); /* log2 M, Q1.31 */

    /* L = -log2 x = (s - 1) - log2 M, in Q5.27. */
    uint32_t whole = (uint32_t)(s - 1u) << 27, frac = lg >> 4;
    if (frac >= whole)
        return QL_FIX_ONE; /* within the table's error of x = 1 */
    uint32_t L = whole - frac;

    /* E = n L; beyond 18 (x^n < 2^-18, a quarter LSB) the result is 0.
     * The first test bounds n L below 2^32, so the product cannot wrap. */
    if ((L >> 8) * n >= (18u << 19))
        return 0;
    uint32_t E = L * n;
    unsigned ei = E >> 27;
    if (ei >= 17)
        return 0;
    uint32_t ef = E & 0x07FFFFFFu;
    unsigned k = ef >> 19;
    uint32_t e0 = ql__exp2_table[k];
    uint32_t p = e0 - ql__umulhi(e0 - ql__exp2_table[k + 1], ef << 13); /* 2^-frac(E), Q1.31 */
    unsigned sh = 15u + ei;
    return (int32_t)((p + (1u << (sh - 1))) >> sh);
}

ql_fix ql_spec_pow(ql_fix x, unsigned n)
{
    if (x < 0)
        x = 0;
    if (x > QL_FIX_ONE)
        x = QL_FIX_ONE;
    return ql__pow30(x * (1 << 14), n);
}
