/*
 * src/light.c - the lighting equation (see include/qlight/light.h).
 *
 * Working precision: directions are kept as component magnitudes and a
 * reciprocal length (never scaled to unit vectors), cosines come out in
 * Q2.30 within about 2^-26, colour terms Q4.28 (range +-8, saturating), so
 * the rounding of the arithmetic stays far below one 8-bit level; what is
 * left is the error of the cosines and of the power (see README,
 * "Accuracy").  Every product is formed from 16x16 partials in 32-bit words:
 * no 64-bit helper on Cortex-M0.
 */
#include <qlight/light.h>
#include "ql_internal.h"

#define ONE28 (1 << 28)

/* The products of the general channel path.  Where they are formed from
 * 16x16 partials, out of line: inlined, their 64-bit temporaries made
 * ql_shade's Cortex-M0 frame 800 bytes deep (216 at -O2 now, 232 at -Os,
 * plus 56 + 40 for the out-of-line direction preparation at -Os). */
#if QL_CONFIG_WIDE_MUL
#define QL__MULFN QL_INLINE
#else
#define QL__MULFN QL_NOINLINE static
#endif
QL__MULFN int32_t mul16(int32_t a, int32_t b) { return ql__mulsh16(a, b); }
QL__MULFN int32_t mul30(int32_t a, int32_t b) { return ql__mulsh30(a, b); }
QL__MULFN int32_t mul4(int32_t a, int32_t b) { return ql__mulsh4(a, b); }

/* Channel of Q4.28 in [0, 2^29] (the fast path) -> Q16.16 clamped to 1. */
QL_INLINE ql_fix channel_out29(uint32_t acc28)
{
    uint32_t v = (acc28 + 0x800u) >> 12;
    return v > QL_FIX_ONE ? QL_FIX_ONE : (ql_fix)v;
}

/* Channel of Q4.28 -> Q16.16 clamped to [0, 1]. */
static ql_fix channel_out(int32_t acc28)
{
    if (acc28 <= 0)
        return 0;
    uint32_t v = ((uint32_t)acc28 + 0x800u) >> 12;
    return v > QL_FIX_ONE ? QL_FIX_ONE : (ql_fix)v;
}

/* f_att = min(1, 1 / (c1 + c2 d + c3 d^2)) in Q4.28; negative c's count as 0. */
QL_NOINLINE static int32_t attenuation28(const ql_light *lt, ql_fix d)
{
    uint32_t c1 = lt->c1 > 0 ? (uint32_t)lt->c1 : 0u;
    uint32_t c2 = lt->c2 > 0 ? (uint32_t)lt->c2 : 0u;
    uint32_t c3 = lt->c3 > 0 ? (uint32_t)lt->c3 : 0u;
    if ((c1 | c2 | c3) == 0)
        return ONE28;
    uint32_t ud = d > 0 ? (uint32_t)d : 0u;
    /* The denominator in Q32.  d^2 is exact in Q32; c3 d^2 takes it at 24
     * fraction bits below d = 16 and at 16 above (where the term is large),
     * so the relative error of the sum stays below 2^-24 or so. */
    uint64_t dd = ql__umul64(ud, ud);
    uint64_t t3 = 0;
    if (c3 != 0) {
        if (dd < ((uint64_t)1 << 40)) {
            t3 = ql__umul64(c3, (uint32_t)((dd + 0x80u) >> 8)) >> 8;
        } else {
            /* d^2 in Q16 can need 46 bits: c3 times its two words. */
            uint64_t dd16 = (dd + 0x8000u) >> 16;
            uint64_t hi = ql__umul64(c3, (uint32_t)(dd16 >> 32));
            t3 = hi >= ((uint64_t)1 << 31) ? ((uint64_t)1 << 63)
                                           : (hi << 32) + ql__umul64(c3, (uint32_t)dd16);
        }
    }
    /* The first two terms are below 2^62 together; the sum saturates. */
    uint64_t D = ((uint64_t)c1 << 16) + ql__umul64(c2, ud);
    D = D + t3 < D ? UINT64_MAX : D + t3;
    if (D <= ((uint64_t)1 << 32))
        return ONE28;
    /* 2^60 / D by a reciprocal square root, squared: D = x 2^(32 - e) with
     * x in [2^30, 2^32) (e even, <= 30), y = 2^30 / sqrt(x / 2^32) within
     * 2^-26, so 2^60 / D = (y^2 / 2^32) 2^(e - 32), relative error about
     * 2^-25 (no division loop). */
    uint32_t dh = (uint32_t)(D >> 32), dl = (uint32_t)D; /* dh >= 1 */
    unsigned e = ql__clz32(dh) & ~1u;
    if (e == 0)
        return 0; /* D >= 2^62: f below 2^-30 */
    uint32_t x = (dh << e) | (dl >> (32u - e));
    uint32_t y = ql__rsq_fast(x);
    return (int32_t)(ql__umulhi(y, y) >> (32u - e));
}

/*
 * Geometry for ql_shade: 32-bit words only, products from three 16x16
 * partials (the low one dropped).  A direction is never scaled to a unit
 * vector: it is kept as the magnitudes of its components, shifted so the
 * largest is in [2^30, 2^31), their signs, and z = 2^62 / |u| from one
 * reciprocal square root (seed + one Newton step).  A dot product of unit
 * vectors is then (u_a . u_b) z_a z_b / 2^124: three short products for
 * u_a . u_b, two for the scale, instead of nine to scale each vector and
 * three more for the dot.  Every cosine the equation needs (N.L, N.V, L.V,
 * -L.D) is such a dot; R.V = 2 (N.L)(N.V) - L.V and N.H = (N.L + N.V) /
 * sqrt(2 + 2 L.V) are scalars of them.  Dot products come out within about
 * 2^-26 of the exact cosines: far below what an 8-bit channel can show even
 * at shininess 255 (255 * 2^-26 < 2^-17).
 */

/* A direction: u the component magnitudes (largest in [2^30, 2^31)), bit i
 * of neg set where component i is negative, z in (2^30, 2^32) with
 * 1 / |u| = z / 2^62 (relative error about 2^-26). */
typedef struct { uint32_t u[3]; uint32_t neg; uint32_t z; } dir;

/* a - b as a direction, the difference exact (its magnitudes fit 32 bits
 * unsigned: no saturation); |a - b| in Q16.16 into len if not NULL
 * (relative error below 2^-25 before its rounding, saturating).  false for
 * a == b (len 0, d not set).  With b = 0 (constant) the compiler keeps
 * only the absolute values. */
#if defined(__GNUC__) && !defined(__OPTIMIZE_SIZE__)
#define QL__HOT_INLINE static inline __attribute__((always_inline))
#else
#define QL__HOT_INLINE QL_NOINLINE static
#endif
QL__HOT_INLINE bool prep_in(const ql_vec3 *pa, const ql_vec3 *pb, dir *d, ql_fix *len)
{
    ql_vec3 a = *pa, b = *pb;
    uint32_t ux, uy, uz, neg = 0;
#define QL__DIFF(u, i, ai, bi)                                                \
    if ((ai) < (bi)) {                                                        \
        u = (uint32_t)(bi) - (uint32_t)(ai);                                  \
        neg |= 1u << (i);                                                     \
    } else {                                                                  \
        u = (uint32_t)(ai) - (uint32_t)(bi);                                  \
    }
    QL__DIFF(ux, 0, a.x, b.x)
    QL__DIFF(uy, 1, a.y, b.y)
    QL__DIFF(uz, 2, a.z, b.z)
#undef QL__DIFF
    uint32_t m = ux | uy | uz;
    if (m == 0) {
        if (len)
            *len = 0;
        return false;
    }
    d->neg = neg;
    int sh;
    unsigned s = ql__clz32(m);
    if (s == 0) {
        ux >>= 1;
        uy >>= 1;
        uz >>= 1;
        sh = -1;
    } else {
        sh = (int)s - 1;
        ux <<= sh;
        uy <<= sh;
        uz <<= sh;
    }
    d->u[0] = ux;
    d->u[1] = uy;
    d->u[2] = uz;
    /* |u|^2 / 2^32 in [2^28, 3 * 2^30): the largest square alone is at
     * least 2^28 (its high half is >= 2^14). */
    uint32_t S = ql__sq3(ux) + ql__sq3(uy) + ql__sq3(uz);
    unsigned k = 0;
    uint32_t x = S;
    if (S < 0x40000000u) {
        x = S << 2;
        k = 1;
    }
    /* y = 2^46 / sqrt(x) in (2^30, 2^31) and x = |u|^2 4^k / 2^32, so
     * 2^62 / |u| = 2^k y.  With k = 1, x is a multiple of 4 below
     * 1.25 * 2^30 where y is large, and y <= 2^31 - 5 there (checked for
     * every such x by tests/test_tables.c): z = 2 y fits. */
    uint32_t y = ql__rsq_fast(x);
    d->z = y << k;
    if (len) {
        uint32_t L = ql__hi3(x, y); /* |u| 2^(k - 2) */
        int e = (int)k + sh - 2;
        if (e <= -2)
            *len = QL_FIX_MAX;
        else if (e == -1)
            *len = L >= 0x40000000u ? QL_FIX_MAX : (ql_fix)(L << 1);
        else if (e == 0)
            *len = (ql_fix)L;
        else
            *len = (ql_fix)((L + (1u << (e - 1))) >> e);
    }
    return true;
}

/* The same, out of line: for the directions that are not on every call's
 * path (spot axis, half vector). */
static const ql_vec3 zero3 = { 0, 0, 0 };
#if defined(__GNUC__) && !defined(__OPTIMIZE_SIZE__)
QL_NOINLINE static bool prep(ql_vec3 v, dir *d)
{
    return prep_in(&v, &zero3, d, 0);
}
#else
#define prep(v, d) prep_in(&(v), &zero3, (d), 0) /* already out of line */
#endif

/* The cosine of the angle between two directions in Q2.30, within about
 * 2^-26 (so at most 2^-24 beyond [-1, 1]). */
QL_NOINLINE static int32_t ddot(const dir *a, const dir *b)
{
    /* u_a . u_b / 2^32 as positive and negative parts, each below 3 * 2^30
     * (Cauchy-Schwarz on the magnitudes). */
    uint32_t p0 = ql__hi3(a->u[0], b->u[0]), p1 = ql__hi3(a->u[1], b->u[1]);
    uint32_t p2 = ql__hi3(a->u[2], b->u[2]);
    uint32_t pos = 0, neg = 0, sg = a->neg ^ b->neg;
    if (sg & 1u)
        neg = p0;
    else
        pos = p0;
    if (sg & 2u)
        neg += p1;
    else
        pos += p1;
    if (sg & 4u)
        neg += p2;
    else
        pos += p2;
    /* cos = P Z / 2^60 with P = pos - neg, Z = z_a z_b / 2^32: in Q2.30,
     * 4 hi(|P| Z).  The short products only lower P and Z, and z is within
     * 2^-26 of its exact value, so |P Z| < 2^60 (1 + 2^-25): c < 2^29 and
     * the result is within [-1 - 2^-24, 1 + 2^-24] (every use takes that:
     * the power clamps at 1, the sums below stay in 32 bits). */
    uint32_t Z = ql__hi3(a->z, b->z);
    bool minus = neg > pos;
    uint32_t P = minus ? neg - pos : pos - neg;
    uint32_t c = ql__hi3(P, Z); /* 0 where P is: the N.L > 0 gate */
    return minus ? -(int32_t)(c << 2) : (int32_t)(c << 2);
}

/* Signed Q2.30 component i of the unit vector of d. */
static int32_t dcomp(const dir *d, int i)
{
    uint32_t c = ql__hi3(d->u[i], d->z) + 1u;
    if (c > QL__ONE30)
        c = QL__ONE30;
    return (d->neg >> i) & 1u ? -(int32_t)c : (int32_t)c;
}

/*
 * Fast channel arithmetic, for colours, k's and Ia in [0, 2) and Ip in
 * [0, 4): every term is non-negative, so clamping a partial sum at 2^29
 * (2.0 in Q4.28) changes nothing of the result (clamped to 1.0 at the end),
 * and neither does clamping a factor that is then multiplied by Ip >= 1.
 * Ranges (Q4.28): ambient < 2^31 (clamped), a and b < 2^29 + 2^20, t = a Od +
 * b Os < 2^31 + 2^22 (clamped to 2^29 where Ip >= 1), Ip t < 2^31 + 2^22,
 * the running sum (kept <= 2^29) plus that < 2^32: no step wraps.
 */
#define CLAMP29(v) ((v) > (1u << 29) ? (1u << 29) : (v))
/* floor(x c / 2^16) for x < 2^30, c < 2^18 (c's 2 low bits dropped in the
 * low half: 2^-16 relative). */
QL_INLINE uint32_t mulc(uint32_t x, uint32_t c)
{
    return (x >> 16) * c + ((ql__lo16(x) * (c >> 2)) >> 14);
}

/* Q16.16 -> Q2.30 clamped to the representable [-2, 2). */
static int32_t fix_to_30(ql_fix a)
{
    if (a >= 2 * QL_FIX_ONE)
        return INT32_MAX;
    if (a < -2 * QL_FIX_ONE)
        return INT32_MIN;
    return a * (1 << 14);
}

ql_rgb ql_shade(const ql_scene *scene, const ql_material *m, ql_vec3 point, ql_vec3 normal)
{
    ql_rgb out = { 0, 0, 0 };
    if (!scene || !m)
        return out;

    /* Fast channel arithmetic when every colour factor is in [0, 2). */
    uint32_t any = (uint32_t)scene->ambient.r | (uint32_t)scene->ambient.g |
                   (uint32_t)scene->ambient.b | (uint32_t)m->ka | (uint32_t)m->kd |
                   (uint32_t)m->ks | (uint32_t)m->diffuse.r | (uint32_t)m->diffuse.g |
                   (uint32_t)m->diffuse.b | (uint32_t)m->specular.r |
                   (uint32_t)m->specular.g | (uint32_t)m->specular.b;
    bool fast = (any >> 17) == 0;

    int32_t acc_r, acc_g, acc_b;
    if (fast) {
        uint32_t ka = (uint32_t)m->ka;
        acc_r = (int32_t)CLAMP29(mulc(mulc((uint32_t)scene->ambient.r << 12, ka), (uint32_t)m->diffuse.r));
        acc_g = (int32_t)CLAMP29(mulc(mulc((uint32_t)scene->ambient.g << 12, ka), (uint32_t)m->diffuse.g));
        acc_b = (int32_t)CLAMP29(mulc(mulc((uint32_t)scene->ambient.b << 12, ka), (uint32_t)m->diffuse.b));
    } else {
        /* Ambient: Ia ka Od. */
        acc_r = mul16(mul4(scene->ambient.r, m->ka), m->diffuse.r);
        acc_g = mul16(mul4(scene->ambient.g, m->ka), m->diffuse.g);
        acc_b = mul16(mul4(scene->ambient.b, m->ka), m->diffuse.b);
    }

    dir N, V;
    if (prep_in(&normal, &zero3, &N, 0) && scene->lights) {
        bool have_v = m->ks != 0 && prep_in(&scene->viewer, scene->local_viewer ? &point : &zero3, &V, 0);
        bool phong = scene->specular_model != QL_SPECULAR_BLINN;
        /* N.V once, when a light first reaches the specular term (not at
         * all on the unlit side). */
        int32_t nv = 0;
        bool nv_done = false;

        for (unsigned i = 0; i < scene->light_count; i++) {
            const ql_light *lt = &scene->lights[i];
            dir L;
            int32_t f28 = ONE28;

            bool positional = lt->type == QL_LIGHT_POINT || lt->type == QL_LIGHT_SPOT;
            if (!positional && lt->type != QL_LIGHT_DIRECTIONAL)
                continue; /* unknown type: no light */
            ql_fix d = 0;
            bool need_d = positional && ((lt->c2 > 0) || (lt->c3 > 0));
            /* A zero vector drops the light (a point light at the point, a
             * directional light without direction). */
            if (!prep_in(&lt->position, positional ? &point : &zero3, &L, need_d ? &d : 0))
                continue;
            if (positional) {
                if (lt->c1 > QL_FIX_ONE || need_d)
                    f28 = attenuation28(lt, d);
                if (lt->type == QL_LIGHT_SPOT) {
                    dir D;
                    if (!prep(lt->spot_direction, &D))
                        continue;
                    /* -L.D: the direction from the light to the point against the axis. */
                    int32_t cs = -ddot(&L, &D);
                    if (cs < fix_to_30(lt->spot_cos_cutoff))
                        continue;
                    f28 = mul16(f28, ql__pow30(cs, lt->spot_exponent));
                }
            }

            int32_t nl = ddot(&N, &L);
            if (nl <= 0)
                continue;

            /* S = max(0, c)^n: with n = 0 that is 1 wherever N.L > 0. */
            int32_t S = 0;
            if (have_v) {
                int32_t c;
                bool have_s = true;
                if (!nv_done) {
                    nv = ddot(&N, &V);
                    nv_done = true;
                }
                int32_t lv = ddot(&L, &V);
                if (phong) {
                    /* R.V = 2 (N.L)(N.V) - L.V (nl > 0), modular: the result is in range. */
                    uint32_t t = ql__hi3((uint32_t)nl, ql__uabs(nv)) << 3;
                    c = (int32_t)((nv < 0 ? 0u - t : t) - (uint32_t)lv);
                } else if (lv >= -(1 << 29)) {
                    /* N.H = (N.L + N.V) / |L + V| with |L + V|^2 = 2 + 2 L.V in
                     * [1, 4]: y = 2^31 / |L + V| from x = 2^30 |L + V|^2. */
                    uint32_t x = lv >= QL__ONE30 ? 0xFFFFFFFFu : 0x80000000u + 2u * (uint32_t)lv;
                    uint32_t y = ql__rsq_fast(x);
                    if (nv < 0 && ql__uabs(nv) >= (uint32_t)nl) {
                        c = 0; /* N.H <= 0 */
                    } else {
                        uint32_t q = ql__hi3((uint32_t)nl + (uint32_t)nv, y) << 1;
                        c = q > QL__ONE30 ? QL__ONE30 : (int32_t)q;
                    }
                } else {
                    /* L and V more than 120 degrees apart: |L + V| from the
                     * half vector itself (the scalar form loses precision
                     * as L + V -> 0). */
                    ql_vec3 h = { dcomp(&L, 0) / 2 + dcomp(&V, 0) / 2,
                                  dcomp(&L, 1) / 2 + dcomp(&V, 1) / 2,
                                  dcomp(&L, 2) / 2 + dcomp(&V, 2) / 2 };
                    dir H;
                    have_s = prep(h, &H); /* L + V = 0: no half vector, S = 0 */
                    c = have_s ? ddot(&N, &H) : 0;
                }
                if (have_s)
                    S = ql__pow30(c, m->shininess);
            }

            if (fast && ((((uint32_t)lt->intensity.r | (uint32_t)lt->intensity.g |
                           (uint32_t)lt->intensity.b) >> 18) == 0)) {
                /* a = f kd (N.L), b = f ks S in Q4.28, non-negative, <= 2^29. */
                /* (f = 1: mulc(2^28, k) is k 2^12 exactly.) */
                uint32_t f = (uint32_t)f28;
                uint32_t fkd = f == ONE28 ? (uint32_t)m->kd << 12 : mulc(f, (uint32_t)m->kd);
                uint32_t fks = f == ONE28 ? (uint32_t)m->ks << 12 : mulc(f, (uint32_t)m->ks);
                uint32_t a = ql__hi3(fkd, (uint32_t)nl) << 2;
                uint32_t b = mulc(fks, (uint32_t)S);
#define CH(acc, od, os, ip)                                                                  \
    {                                                                                        \
        uint32_t t = mulc(a, (uint32_t)(od)) + mulc(b, (uint32_t)(os));                      \
        if ((uint32_t)(ip) >= 0x10000u)                                                      \
            t = CLAMP29(t);                                                                  \
        uint32_t v = (uint32_t)(acc) + mulc(t, (uint32_t)(ip));                              \
        acc = (int32_t)CLAMP29(v);                                                           \
    }
                CH(acc_r, m->diffuse.r, m->specular.r, lt->intensity.r)
                CH(acc_g, m->diffuse.g, m->specular.g, lt->intensity.g)
                CH(acc_b, m->diffuse.b, m->specular.b, lt->intensity.b)
#undef CH
                continue;
            }

            /* Scalars of this light: a = f kd (N.L), b = f ks S, in Q4.28. */
            fast = false; /* the sums may leave [0, 2^29] */
            int32_t a28 = mul30(mul16(f28, m->kd), nl);
            int32_t b28 = have_v ? mul16(mul16(f28, m->ks), S) : 0;

            /* Ip (a Od + b Os) per channel. */
            acc_r = ql__adds(acc_r, mul16(ql__adds(mul16(a28, m->diffuse.r),
                                                         mul16(b28, m->specular.r)),
                                                lt->intensity.r));
            acc_g = ql__adds(acc_g, mul16(ql__adds(mul16(a28, m->diffuse.g),
                                                         mul16(b28, m->specular.g)),
                                                lt->intensity.g));
            acc_b = ql__adds(acc_b, mul16(ql__adds(mul16(a28, m->diffuse.b),
                                                         mul16(b28, m->specular.b)),
                                                lt->intensity.b));
        }
    }

    if (fast) {
        out.r = channel_out29((uint32_t)acc_r);
        out.g = channel_out29((uint32_t)acc_g);
        out.b = channel_out29((uint32_t)acc_b);
    } else {
        out.r = channel_out(acc_r);
        out.g = channel_out(acc_g);
        out.b = channel_out(acc_b);
    }
    return out;
}
