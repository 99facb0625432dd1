/*
 * src/ql_internal.h - arithmetic building blocks shared by the library's
 * modules.  Not installed, not part of the API.
 *
 * Everything here is exact or states its rounding, and none of it calls a
 * 64-bit libgcc helper on armv6-m: 32x32->64 products come from four 16x16
 * partial products when QL_CONFIG_WIDE_MUL is 0 (both paths give the same
 * bits), 64-bit values are only added, compared and shifted by constants
 * (inline on every target), never multiplied, divided or shifted by a
 * variable amount.
 */
#ifndef QL_INTERNAL_H
#define QL_INTERNAL_H

#include <stdint.h>
#include <stdbool.h>
#include <qlight/config.h>
#include <qlight/vec.h>

/* Small helpers: the compiler decides what to inline (-Os keeps one copy a
 * file, -O2 inlines the hot ones). */
#define QL_INLINE static inline

/* Kept out of line: a function whose 64-bit temporaries would otherwise
 * spill into its caller's frame (stack depth matters on 16 KB parts). */
#if defined(__GNUC__)
#define QL_NOINLINE __attribute__((noinline))
#else
#define QL_NOINLINE
#endif

/* |a| as unsigned: exact for INT32_MIN too. */
QL_INLINE uint32_t ql__uabs(int32_t a)
{
    return a < 0 ? 0u - (uint32_t)a : (uint32_t)a;
}

/*
 * 32-bit load and store of the bytes at a 4-aligned p, whatever the type of
 * the object there (a uint16_t band, a byte buffer): through memcpy, so C's
 * aliasing rules hold, and one ldr/str once the compiler knows the
 * alignment.
 */
#if defined(__GNUC__)
QL_INLINE uint32_t ql__load32a(const void *p)
{
    uint32_t v;
    __builtin_memcpy(&v, __builtin_assume_aligned(p, 4), 4);
    return v;
}
QL_INLINE void ql__store32a(void *p, uint32_t v)
{
    __builtin_memcpy(__builtin_assume_aligned(p, 4), &v, 4);
}
#else
QL_INLINE uint32_t ql__load32a(const void *p)
{
    uint32_t v;
    const unsigned char *s = (const unsigned char *)p;
    unsigned char *d = (unsigned char *)&v;
    d[0] = s[0]; d[1] = s[1]; d[2] = s[2]; d[3] = s[3];
    return v;
}
QL_INLINE void ql__store32a(void *p, uint32_t v)
{
    const unsigned char *s = (const unsigned char *)&v;
    unsigned char *d = (unsigned char *)p;
    d[0] = s[0]; d[1] = s[1]; d[2] = s[2]; d[3] = s[3];
}
#endif

/* Signed magnitude -> int32, saturating: neg ? -mag : mag. */
QL_INLINE int32_t ql__sat_mag32(uint32_t mag, bool neg)
{
    if (neg)
        return mag >= 0x80000000u ? INT32_MIN : -(int32_t)mag;
    return mag > 0x7FFFFFFFu ? INT32_MAX : (int32_t)mag;
}

QL_INLINE int32_t ql__sat_mag64(uint64_t mag, bool neg)
{
    if (neg)
        return mag >= 0x80000000u ? INT32_MIN : -(int32_t)(uint32_t)mag;
    return mag > 0x7FFFFFFFu ? INT32_MAX : (int32_t)(uint32_t)mag;
}

/* Saturating int32 add/sub in 32-bit unsigned arithmetic: the sum wraps
 * exactly when both operands have the same sign and the result's differs. */
QL_INLINE int32_t ql__sat64(int64_t v)
{
    return v > INT32_MAX ? INT32_MAX : v < INT32_MIN ? INT32_MIN : (int32_t)v;
}
QL_INLINE int32_t ql__adds(int32_t a, int32_t b)
{
    uint32_t ua = (uint32_t)a, r = ua + (uint32_t)b;
    if (((ua ^ r) & ((uint32_t)b ^ r)) >> 31)
        return a < 0 ? INT32_MIN : INT32_MAX;
    return (int32_t)r;
}
QL_INLINE int32_t ql__subs(int32_t a, int32_t b)
{
    uint32_t ua = (uint32_t)a, r = ua - (uint32_t)b;
    if (((ua ^ (uint32_t)b) & (ua ^ r)) >> 31)
        return a < 0 ? INT32_MIN : INT32_MAX;
    return (int32_t)r;
}

/* Count leading zeros, x != 0.  The portable form is the reference and is
 * tested against the builtin; targets without a clz instruction use it. */
QL_INLINE unsigned ql__clz32_soft(uint32_t x)
{
    /* Leading zeros of a nibble (x >> 28 after the shifts below). */
    static const uint8_t nib[16] = { 4, 3, 2, 2, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0 };
    /* Tests on the top bits (x >> 16 == 0, not x <= 0xFFFF): one shift
     * each on Thumb-1 instead of building the constant. */
    unsigned n = 0;
    if ((x >> 16) == 0) { n += 16; x <<= 16; }
    if ((x >> 24) == 0) { n += 8; x <<= 8; }
    if ((x >> 28) == 0) { n += 4; x <<= 4; }
    return n + nib[x >> 28];
}
QL_INLINE unsigned ql__clz32(uint32_t x)
{
#if defined(__GNUC__) && (defined(__ARM_FEATURE_CLZ) || defined(__x86_64__) || \
                          defined(__i386__) || defined(__aarch64__) || defined(__riscv_zbb))
    return (unsigned)__builtin_clz(x);
#else
    return ql__clz32_soft(x);
#endif
}

/* Exact a*b as 64 bits. */
QL_INLINE uint64_t ql__umul64(uint32_t a, uint32_t b)
{
#if QL_CONFIG_WIDE_MUL
    return (uint64_t)a * b;
#else
    uint32_t al = a & 0xFFFFu, ah = a >> 16, bl = b & 0xFFFFu, bh = b >> 16;
    uint32_t ll = al * bl, lh = al * bh, hl = ah * bl, hh = ah * bh;
    uint32_t mid = (ll >> 16) + (lh & 0xFFFFu) + (hl & 0xFFFFu);
    uint32_t lo = (mid << 16) | (ll & 0xFFFFu);
    uint32_t hi = hh + (lh >> 16) + (hl >> 16) + (mid >> 16);
    return ((uint64_t)hi << 32) | lo;
#endif
}

/* floor(a*b / 2^32), exact. */
QL_INLINE uint32_t ql__umulhi(uint32_t a, uint32_t b)
{
#if QL_CONFIG_WIDE_MUL
    return (uint32_t)(((uint64_t)a * b) >> 32);
#else
    uint32_t al = a & 0xFFFFu, ah = a >> 16, bl = b & 0xFFFFu, bh = b >> 16;
    uint32_t ll = al * bl, lh = al * bh, hl = ah * bl, hh = ah * bh;
    uint32_t mid = (ll >> 16) + (lh & 0xFFFFu) + (hl & 0xFFFFu);
    return hh + (lh >> 16) + (hl >> 16) + (mid >> 16);
#endif
}

/*
 * round(a*b / 2^S), ties away from zero, saturating, for the fixed shifts
 * the library uses (a constant shift keeps 64-bit shifts inline).
 */
#if QL_CONFIG_WIDE_MUL
#define QL__DEFINE_MULSH(S)                                                   \
    QL_INLINE int32_t ql__mulsh##S(int32_t a, int32_t b)                      \
    {                                                                         \
        uint64_t p = ql__umul64(ql__uabs(a), ql__uabs(b));                    \
        return ql__sat_mag64((p + ((uint64_t)1 << ((S) - 1))) >> (S),         \
                             (a < 0) != (b < 0));                             \
    }
#else
/* 32-bit words only: the 64-bit product as hi:lo from four partials with
 * explicit carries, rounded, shifted, saturated (same bits as above). */
#define QL__DEFINE_MULSH(S)                                                   \
    QL_INLINE int32_t ql__mulsh##S(int32_t a, int32_t b)                      \
    {                                                                         \
        bool neg = (a < 0) != (b < 0);                                        \
        uint32_t ua = ql__uabs(a), ub = ql__uabs(b);                          \
        uint32_t al = ua & 0xFFFFu, ah = ua >> 16, bl = ub & 0xFFFFu, bh = ub >> 16; \
        uint32_t lh = al * bh, mid = lh + ah * bl;                            \
        uint32_t hi = ah * bh + (mid >> 16) + (mid < lh ? 0x10000u : 0u);     \
        uint32_t ll = al * bl, lo = ll + (mid << 16);                         \
        hi += lo < ll;                                                        \
        uint32_t lr = lo + (1u << ((S) - 1));                                 \
        hi += lr < lo;                                                        \
        if (hi >= (1u << ((S) - 1)))                                          \
            return neg ? INT32_MIN : INT32_MAX;                               \
        uint32_t mag = (hi << (32 - (S))) | (lr >> (S));                      \
        return neg ? -(int32_t)mag : (int32_t)mag;                            \
    }
#endif
QL__DEFINE_MULSH(4)
QL__DEFINE_MULSH(14)
QL__DEFINE_MULSH(16)
QL__DEFINE_MULSH(28)
QL__DEFINE_MULSH(29)
QL__DEFINE_MULSH(30)

/*
 * floor(n * 2^bits / d) for n < d, bits <= 32, by restoring division
 * (the result must fit 32 bits).  No division instruction or helper.
 */
QL_INLINE uint32_t ql__divfrac(uint32_t n, uint32_t d, unsigned bits)
{
#if QL_CONFIG_WIDE_MUL && UINTPTR_MAX > 0xFFFFFFFFu
    /* 64-bit hosts: one division instruction, the same quotient. */
    return (uint32_t)(((uint64_t)n << bits) / d);
#else
    uint32_t q = 0;
    while (bits--) {
        /* n < d <= 2^32 - 1: keep the bit shifted out of n. */
        uint32_t top = n >> 31;
        n <<= 1;
        q <<= 1;
        if (top || n >= d) {
            n -= d;
            q |= 1u;
        }
    }
    return q;
#endif
}

/* A unit vector in Q2.30 (the library's working precision for lighting). */
typedef struct { int32_t x, y, z; } ql__v30;

#define QL__ONE30 0x40000000

/*
 * 2^30 / sqrt(x / 2^32) for x in [2^30, 2^32): the result is in (2^30, 2^31],
 * relative error below 2^-26 (tested exhaustively over the seed table's range).
 */
uint32_t ql__rsqrt_norm(uint32_t x);

/*
 * v / |v| in Q2.30, each component within 2^-26 of the exact value.
 * Returns false (and a zero vector) for v == 0.  If len is not NULL it
 * receives |v| in Q16.16 (relative error below 2^-25 before the final
 * rounding to Q16, so within 2^-25 |v| + 0.5 LSB; saturating).
 */
bool ql__normalize30(ql_vec3 v, ql__v30 *out, ql_fix *len);

/* a.b for Q2.30 vectors, in Q2.30, rounded, saturating. */
int32_t ql__dot30(ql__v30 a, ql__v30 b);

/* x^n with x in Q2.30 clamped to [0, 1], n clamped to QL_SHININESS_MAX: Q16.16. */
int32_t ql__pow30(int32_t x30, unsigned n);

/* QL_CONFIG_BIT_RASTER_ASM when src/raster.c compiled its assembly span. */
unsigned ql__raster_config(void);

/* Constant tables (src/tables.c), exported for the table self-test. */
#define QL__RSQRT_TABLE_SIZE 193
#define QL__LOG2_TABLE_SIZE 257
#define QL__EXP2_TABLE_SIZE 257
extern const uint16_t ql__rsqrt_table[QL__RSQRT_TABLE_SIZE];
extern const uint32_t ql__log2_table[QL__LOG2_TABLE_SIZE];
extern const uint32_t ql__exp2_table[QL__EXP2_TABLE_SIZE];

/* x & 0xFFFF.  On Thumb-1 (armv6-m) one uxth: GCC lowers the mask to two
 * shifts there.  Same bits on every target. */
QL_INLINE uint32_t ql__lo16(uint32_t x)
{
#if defined(__GNUC__) && defined(__thumb__) && !defined(__thumb2__)
    uint32_t r;
    __asm__("uxth %0, %1" : "=l"(r) : "l"(x));
    return r;
#else
    return x & 0xFFFFu;
#endif
}

/* About a*b / 2^32 from three partials (the low one dropped): short of
 * floor(a*b / 2^32) by 0..2. */
QL_INLINE uint32_t ql__hi3(uint32_t a, uint32_t b)
{
    uint32_t ah = a >> 16, al = ql__lo16(a), bh = b >> 16, bl = ql__lo16(b);
    return ah * bh + ((al * bh) >> 16) + ((ah * bl) >> 16);
}

/* About u^2 / 2^32 for u < 2^31 (short by 0..1). */
QL_INLINE uint32_t ql__sq3(uint32_t u)
{
    uint32_t uh = u >> 16, ul = ql__lo16(u);
    return uh * uh + ((uh * ul) >> 15);
}

/* 2^30 / sqrt(x / 2^32) for x in [2^30, 2^32), relative error about 2^-26:
 * the seed of ql__rsqrt_norm and one Newton step from short products. */
QL_INLINE uint32_t ql__rsq_fast(uint32_t x)
{
    unsigned i = (unsigned)(x >> 24) - 64u;
    uint32_t f = ql__lo16(x >> 8);
    uint32_t t0 = ql__rsqrt_table[i], t1 = ql__rsqrt_table[i + 1];
    uint32_t t = t0 - (((t0 - t1) * f) >> 16); /* seed (1 + t / 2^16) */
    uint32_t y = 0x40000000u + (t << 14);
    /* y^2 / 2^32 = 2^28 + 2^13 t + t^2 / 16 exactly (bar the floor). */
    uint32_t yy = 0x10000000u + (t << 13) + ((t * t) >> 4);
    uint32_t u = ql__hi3(x, yy) + 1u; /* X y^2 in Q4.28 */
    /* |X y^2 - 1| in Q4.28: at most 16701 over the whole domain (the seed is
     * within 2^-14), so (y >> 15) d fits 32 bits (every x checked by
     * tests/test_tables.c). */
    uint32_t d = u <= 0x10000000u ? 0x10000000u - u : u - 0x10000000u;
    uint32_t c = ((y >> 15) * d) >> 14;
    return u <= 0x10000000u ? y + c : y - c;
}

/*
 * The magnitudes of v / |v| in Q2.30 (the signs are those of v's
 * components), each within 2^-26 of the exact value, from short products
 * in 32-bit words; |v| in Q16.16 into len if not NULL (relative error below
 * 2^-25 before its rounding, saturating).  false and zeros for v == 0.
 */
QL_INLINE bool ql__normalize_mag(ql_vec3 v, uint32_t mag[3], ql_fix *len)
{
    uint32_t ux = ql__uabs(v.x), uy = ql__uabs(v.y), uz = ql__uabs(v.z);
    uint32_t m = ux | uy | uz;
    if (m == 0) {
        mag[0] = mag[1] = mag[2] = 0;
        if (len)
            *len = 0;
        return false;
    }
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
    uint32_t S = ql__sq3(ux) + ql__sq3(uy) + ql__sq3(uz); /* [2^28 - 2, 3 * 2^30) */
    unsigned k = S < 0x40000000u;
    uint32_t x = S << (2 * k);
    if (x < 0x40000000u)
        x = 0x40000000u; /* S short of 2^28 by the truncation */
    uint32_t y = ql__rsq_fast(x);
    /* u_i / |u| in Q2.30 = u_i 2^k y / 2^32 from three partials, + 1: the
     * short products lose 0..3 units, centred on 1.5. */
    uint32_t yh = y >> 16, yl = ql__lo16(y);
#define QL__COMP(c, u)                                                        \
    {                                                                         \
        uint32_t w = (u) << k, wh = w >> 16, wl = ql__lo16(w);                \
        uint32_t r = wh * yh + ((wl * yh) >> 16) + ((wh * yl) >> 16) + 1u;    \
        mag[c] = r;                                                           \
    }
    QL__COMP(0, ux)
    QL__COMP(1, uy)
    QL__COMP(2, uz)
#undef QL__COMP
    if (len) {
        uint32_t L = ql__hi3(x, y);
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

#endif /* QL_INTERNAL_H */
