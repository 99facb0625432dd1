/*
 * src/ql_shade.h - what shade_fast.c and the rasterizer's Phong spans share:
 * the per-pixel arithmetic of the prepared lighting equation.  Not installed.
 */
#ifndef QL_SHADE_INTERNAL_H
#define QL_SHADE_INTERNAL_H

#include <stdint.h>
#include <stdbool.h>
#include <qlight/light.h>
#include "ql_internal.h"

/* floor(q / 2^sh) for sh >= 1 without shifting a negative value; sh <= 0
 * multiplies, modulo 2^32. */
QL_INLINE int32_t ql__scale_down(int32_t q, int sh)
{
    if (sh <= 0)
        return (int32_t)((uint32_t)q << (-sh & 31));
    if (sh > 31)
        sh = 31;
    /* ~q is not negative when q is: one arithmetic shift for the compilers */
    return q < 0 ? ~(~q >> sh) : q >> sh;
}

/* x^n from the material's table, x in Q1.15 (any value; clamped). */
QL_INLINE uint32_t ql__spec_lookup(const ql_shade_prep *p, int32_t x15)
{
    uint32_t pos, j, fr, a, b;
    int32_t t;
    if (p->spec_const)
        return 65535u;
    if (x15 >= 0x8000)
        return p->pow_table[QL_PREP_POW_SIZE - 1];
    t = x15 - p->pow_x0;
    if (t <= 0)
        return 0;
    pos = ((uint32_t)t * p->pow_scale) >> 15; /* Q7.8 over the table */
    j = pos >> 8;
    fr = pos & 0xFFu;
    if (j >= QL_PREP_POW_SIZE - 1)
        return p->pow_table[QL_PREP_POW_SIZE - 1];
    a = p->pow_table[j];
    b = p->pow_table[j + 1];
    return a + (((b - a) * fr) >> 8); /* table is increasing */
}

/* One light's diffuse and specular terms added to acc[3] (Q5.27, capped at
 * 2.0): nl = N.L in Q2.30 (> 0), nv = N.V and lv = L.V in Q2.30 when have_v.
 * cap false: no cap, for at most three lights (every term is >= 0: the
 * ambient term below 2^29 and each light's below 2^30 keep the sum below
 * 2^32 read as unsigned, and a sum beyond 2.0 gives 1 either way). */
QL_INLINE void ql__shade_light_c(const ql_shade_prep *p, const ql_prep_light *pl, int32_t acc[3],
                                 int32_t nl, bool have_v, int32_t nv, int32_t lv, bool cap)
{
    int32_t nl15 = (int32_t)((uint32_t)nl >> 15);   /* nl > 0 */
    uint32_t S = 0;
    if (have_v) {
        /* R.V = 2 (N.L)(N.V) - L.V, formed as half of it in Q2.29. */
        int32_t half = (int32_t)((uint32_t)nl15 * (uint32_t)ql__scale_down(nv, 15) -
                                 (uint32_t)ql__scale_down(lv, 1));
        S = ql__spec_lookup(p, ql__scale_down(half, 14));
    }
    /* the three channels written out (compilers keep the loop otherwise) */
#define QL__SHADE_CH(c)                                                        \
    do {                                                                       \
        uint32_t a = (uint32_t)acc[c] + (uint32_t)pl->kd[c] * (uint32_t)nl15 + \
                     (((uint32_t)pl->ks[c] * S) >> 1);                         \
        if (cap && a > (1u << 28))                                             \
            a = 1u << 28;           /* beyond 2.0 the result is 1 anyway */    \
        acc[c] = (int32_t)a;                                                   \
    } while (0)
    QL__SHADE_CH(0);
    QL__SHADE_CH(1);
    QL__SHADE_CH(2);
#undef QL__SHADE_CH
}

QL_INLINE void ql__shade_light(const ql_shade_prep *p, const ql_prep_light *pl, int32_t acc[3],
                               int32_t nl, bool have_v, int32_t nv, int32_t lv)
{
    ql__shade_light_c(p, pl, acc, nl, have_v, nv, lv, true);
}

/* Q5.27 sum to a Q16 channel in [0, 1]. */
QL_INLINE ql_fix ql__shade_channel(int32_t acc27)
{
    uint32_t v;
    if (acc27 <= 0)
        return 0;
    v = ((uint32_t)acc27 + 0x400u) >> 11;
    return v > QL_FIX_ONE ? QL_FIX_ONE : (ql_fix)v;
}

/* The same for a sum known to be >= 0 and below 2^32 - 2^10 (read as
 * unsigned: ql__shade_light_c without the cap). */
QL_INLINE ql_fix ql__shade_channel_u(uint32_t acc27)
{
    uint32_t v = (acc27 + 0x400u) >> 11;
    return v > QL_FIX_ONE ? QL_FIX_ONE : (ql_fix)v;
}

#endif /* QL_SHADE_INTERNAL_H */
