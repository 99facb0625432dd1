/*
 * src/vec.c - 3-vectors: exact products, one rounding, saturation.
 *
 * Sums of products are kept as two unsigned 64-bit accumulators, one for
 * the positive and one for the negative products (three products of two
 * int32 reach 3 * 2^62, beyond int64), so nothing can overflow and the
 * difference is rounded once.
 */
#include <qlight/vec.h>
#include "ql_internal.h"

typedef struct { uint64_t pos, neg; } acc64;

QL_INLINE void acc_mul(acc64 *acc, int32_t a, int32_t b)
{
    uint64_t p = ql__umul64(ql__uabs(a), ql__uabs(b));
    if ((a < 0) != (b < 0))
        acc->neg += p;
    else
        acc->pos += p;
}

/* round(acc / 2^16), saturating. */
QL_INLINE int32_t acc_round16(acc64 acc)
{
    bool neg = acc.neg > acc.pos;
    uint64_t mag = neg ? acc.neg - acc.pos : acc.pos - acc.neg;
    return ql__sat_mag64((mag + 0x8000u) >> 16, neg);
}

/* round(acc / 2^30), saturating. */
QL_INLINE int32_t acc_round30(acc64 acc)
{
    bool neg = acc.neg > acc.pos;
    uint64_t mag = neg ? acc.neg - acc.pos : acc.pos - acc.neg;
    return ql__sat_mag64((mag + 0x20000000u) >> 30, neg);
}

#if !QL_CONFIG_WIDE_MUL
/*
 * The same sums in 32-bit words (armv6-m): each product as hi:lo from four
 * 16x16 partials, added with explicit carries to the positive or the
 * negative pair; the difference rounded once at bit S.  Same bits.
 */
typedef struct { uint32_t plo, phi, nlo, nhi; } acc32;

#if defined(__GNUC__)
#define QL__ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define QL__ALWAYS_INLINE static inline
#endif

QL__ALWAYS_INLINE void acc32_mul(acc32 *acc, int32_t a, int32_t b)
{
    uint32_t ua = ql__uabs(a), ub = ql__uabs(b);
    uint32_t al = ua & 0xFFFFu, ah = ua >> 16, bl = ub & 0xFFFFu, bh = ub >> 16;
    uint32_t lh = al * bh, mid = lh + ah * bl;
    uint32_t hi = ah * bh + (mid >> 16) + (mid < lh ? 0x10000u : 0u);
    uint32_t ll = al * bl, lo = ll + (mid << 16);
    hi += lo < ll;
    if ((a < 0) != (b < 0)) {
        acc->nlo += lo;
        acc->nhi += hi + (acc->nlo < lo);
    } else {
        acc->plo += lo;
        acc->phi += hi + (acc->plo < lo);
    }
}

/* round(acc / 2^S), ties away from zero, saturating; 1 <= S <= 31. */
QL__ALWAYS_INLINE int32_t acc32_round(acc32 acc, unsigned S)
{
    bool neg = acc.nhi > acc.phi || (acc.nhi == acc.phi && acc.nlo > acc.plo);
    uint32_t hi, lo;
    if (neg) {
        lo = acc.nlo - acc.plo;
        hi = acc.nhi - acc.phi - (acc.nlo < acc.plo);
    } else {
        lo = acc.plo - acc.nlo;
        hi = acc.phi - acc.nhi - (acc.plo < acc.nlo);
    }
    uint32_t lr = lo + (1u << (S - 1));
    hi += lr < lo;
    if (hi >= (1u << (S - 1)))
        return neg ? INT32_MIN : INT32_MAX;
    uint32_t mag = (hi << (32 - S)) | (lr >> S);
    return neg ? -(int32_t)mag : (int32_t)mag;
}

QL_INLINE int32_t dot3_round(int32_t ax, int32_t ay, int32_t az, int32_t bx, int32_t by,
                             int32_t bz, unsigned S)
{
    acc32 acc = { 0, 0, 0, 0 };
    acc32_mul(&acc, ax, bx);
    acc32_mul(&acc, ay, by);
    acc32_mul(&acc, az, bz);
    return acc32_round(acc, S);
}
#endif

ql_vec3 ql_vec3_add(ql_vec3 a, ql_vec3 b)
{
    ql_vec3 r = { ql__adds(a.x, b.x), ql__adds(a.y, b.y), ql__adds(a.z, b.z) };
    return r;
}

ql_vec3 ql_vec3_sub(ql_vec3 a, ql_vec3 b)
{
    ql_vec3 r = { ql__subs(a.x, b.x), ql__subs(a.y, b.y), ql__subs(a.z, b.z) };
    return r;
}

ql_vec3 ql_vec3_scale(ql_vec3 v, ql_fix s)
{
    ql_vec3 r = { ql__mulsh16(v.x, s), ql__mulsh16(v.y, s), ql__mulsh16(v.z, s) };
    return r;
}

ql_fix ql_vec3_dot(ql_vec3 a, ql_vec3 b)
{
#if !QL_CONFIG_WIDE_MUL
    return dot3_round(a.x, a.y, a.z, b.x, b.y, b.z, 16);
#else
    acc64 acc = { 0, 0 };
    acc_mul(&acc, a.x, b.x);
    acc_mul(&acc, a.y, b.y);
    acc_mul(&acc, a.z, b.z);
    return acc_round16(acc);
#endif
}

int32_t ql__dot30(ql__v30 a, ql__v30 b)
{
#if !QL_CONFIG_WIDE_MUL
    return dot3_round(a.x, a.y, a.z, b.x, b.y, b.z, 30);
#else
    acc64 acc = { 0, 0 };
    acc_mul(&acc, a.x, b.x);
    acc_mul(&acc, a.y, b.y);
    acc_mul(&acc, a.z, b.z);
    return acc_round30(acc);
#endif
}

ql_vec3 ql_vec3_cross(ql_vec3 a, ql_vec3 b)
{
    ql_vec3 r;
    acc64 acc;
    /* a1*b2 - a2*b1: the subtracted product goes to the other accumulator,
     * which is exact for INT32_MIN operands too. */
#define CROSS(out, a1, b2, a2, b1)                                            \
    acc.pos = 0;                                                              \
    acc.neg = 0;                                                              \
    acc_mul(&acc, a1, b2);                                                    \
    {                                                                         \
        acc64 sub = { 0, 0 };                                                 \
        acc_mul(&sub, a2, b1);                                                \
        acc.pos += sub.neg;                                                   \
        acc.neg += sub.pos;                                                   \
    }                                                                         \
    out = acc_round16(acc)
    CROSS(r.x, a.y, b.z, a.z, b.y);
    CROSS(r.y, a.z, b.x, a.x, b.z);
    CROSS(r.z, a.x, b.y, a.y, b.x);
#undef CROSS
    return r;
}

bool ql__normalize30(ql_vec3 v, ql__v30 *out, ql_fix *len)
{
    uint32_t m[3];
    bool ok = ql__normalize_mag(v, m, len);
    out->x = v.x < 0 ? -(int32_t)m[0] : (int32_t)m[0];
    out->y = v.y < 0 ? -(int32_t)m[1] : (int32_t)m[1];
    out->z = v.z < 0 ? -(int32_t)m[2] : (int32_t)m[2];
    return ok;
}

ql_vec3 ql_vec3_normalize(ql_vec3 v)
{
    ql__v30 n;
    ql_vec3 r = { 0, 0, 0 };
    if (!ql__normalize30(v, &n, 0))
        return r;
    /* Q2.30 -> Q16.16, rounded to nearest (magnitudes, then the sign). */
    uint32_t mx = ql__uabs(n.x), my = ql__uabs(n.y), mz = ql__uabs(n.z);
    r.x = (int32_t)((mx + 0x2000u) >> 14);
    r.y = (int32_t)((my + 0x2000u) >> 14);
    r.z = (int32_t)((mz + 0x2000u) >> 14);
    if (n.x < 0) r.x = -r.x;
    if (n.y < 0) r.y = -r.y;
    if (n.z < 0) r.z = -r.z;
    return r;
}

/* Exact integer square root of a 64-bit value, rounded to nearest. */
static uint32_t isqrt64_round(uint64_t n)
{
    uint64_t rem = 0, root = 0;
    for (int i = 0; i < 32; i++) {
        rem = (rem << 2) | (n >> 62);
        n <<= 2;
        root <<= 1;
        uint64_t trial = (root << 1) | 1u;
        if (rem >= trial) {
            rem -= trial;
            root |= 1u;
        }
    }
    /* root < 2^32; round up iff rem > root.  root + 1 may reach 2^32. */
    uint64_t r = root + (rem > root ? 1u : 0u);
    return r > 0xFFFFFFFFu ? 0xFFFFFFFFu : (uint32_t)r;
}

ql_fix ql_vec3_length(ql_vec3 v)
{
    /* Sum of squares exact in 64 bits: at most 3 * 2^62 < 2^64. */
    uint32_t ux = ql__uabs(v.x), uy = ql__uabs(v.y), uz = ql__uabs(v.z);
    uint64_t s = ql__umul64(ux, ux) + ql__umul64(uy, uy) + ql__umul64(uz, uz);
    uint32_t r = isqrt64_round(s);
    return r > (uint32_t)QL_FIX_MAX ? QL_FIX_MAX : (ql_fix)r;
}

/*
 * One component of R = 2 (N.L) N - L, exact then rounded once: D is the
 * exact N.L in Q32 (sign + 64-bit magnitude, below 3 * 2^62), so the term
 * 2 D n / 2^32 needs a 96-bit product, formed from two 32x32 products.
 * With P = |D n| = q 2^31 + r, R = +-(q + r / 2^31) - l exactly; the
 * integer part and the fraction r are rounded together (ties away from
 * zero, of R itself).
 */
static int32_t reflect1(bool dneg, uint64_t dmag, int32_t n, int32_t l)
{
    uint32_t nm = ql__uabs(n);
    bool neg = dneg != (n < 0);
    uint64_t lo = ql__umul64((uint32_t)dmag, nm);
    uint64_t hi = ql__umul64((uint32_t)(dmag >> 32), nm); /* P = hi 2^32 + lo, hi < 2^62 */
    if (hi >= 0x80000000u)
        return neg ? INT32_MIN : INT32_MAX; /* |2 D n| / 2^32 >= 2^32 > any l */
    /* q = floor(P / 2^31) below 2^34, r = P mod 2^31. */
    uint64_t q = 2u * hi + (lo >> 31);
    uint32_t r = (uint32_t)lo & 0x7FFFFFFFu;
    int64_t sv = neg ? -(int64_t)q - l : (int64_t)q - l;
    if (!neg)
        sv += sv >= 0 ? (r >= 0x40000000u) : (r > 0x40000000u);
    else
        sv -= sv <= 0 ? (r >= 0x40000000u) : (r > 0x40000000u);
    return ql__sat64(sv);
}

ql_vec3 ql_vec3_reflect(ql_vec3 l, ql_vec3 n)
{
    acc64 acc = { 0, 0 };
    acc_mul(&acc, l.x, n.x);
    acc_mul(&acc, l.y, n.y);
    acc_mul(&acc, l.z, n.z);
    bool dneg = acc.neg > acc.pos;
    uint64_t dmag = dneg ? acc.neg - acc.pos : acc.pos - acc.neg;
    ql_vec3 r = { reflect1(dneg, dmag, n.x, l.x), reflect1(dneg, dmag, n.y, l.y),
                  reflect1(dneg, dmag, n.z, l.z) };
    return r;
}
