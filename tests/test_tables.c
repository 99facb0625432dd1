/*
 * tests/test_tables.c - the core's const tables and internal building blocks.
 *
 * Every entry of the tables in src/tables.c is recomputed in long double
 * from its defining formula (tools/gen_tables.py, src/tables.c) and must be
 * a nearest rounding of it.  The inline helpers of src/ql_internal.h are
 * checked against exact 128-bit arithmetic; this file selects their
 * 16x16 partial-product path (QL_CONFIG_WIDE_MUL = 0) in every build, since
 * the wide path is a plain 64-bit product.  ql__rsqrt_norm: relative error
 * below 2^-26 on every 4096th x of [2^30, 2^32) plus random x; ql__rsq_fast
 * likewise (below 2^-26), with the bounds its callers rely on.
 */
#ifndef QL_CONFIG_WIDE_MUL
#define QL_CONFIG_WIDE_MUL 0
#endif

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "qtest.h"
#include "../src/ql_internal.h"

#define SEED 0x7AB1E5C0DE2026ull

__extension__ typedef unsigned __int128 u128;
__extension__ typedef __int128 i128;

static void test_tables(void)
{
    const long double h = 1.0L / 256.0L, ln2 = logl(2.0L);
    long double worst;
    unsigned i;

    qt_case("tables: ql__rsqrt_table[i] = min(65535, round((1/sqrt((64+i)/256) - 1) 2^16))");
    worst = 0;
    for (i = 0; i < QL__RSQRT_TABLE_SIZE; i++) {
        long double X = (64.0L + i) / 256.0L;
        long double v = (1.0L / sqrtl(X) - 1.0L) * 65536.0L, e;
        if (v > 65535.0L)
            v = 65535.0L;
        e = fabsl((long double)ql__rsqrt_table[i] - v);
        if (e > worst) worst = e;
        QT_CHECK(e <= 0.5L + 1e-9L, "rsqrt_table[%u] = %u, formula %.4Lf", i,
                 (unsigned)ql__rsqrt_table[i], v);
    }
    printf("rsqrt table: %u entries, max |entry - formula| %.4Lf (bound 0.5)\n",
           QL__RSQRT_TABLE_SIZE, worst);
    qt_end();

    qt_case("tables: ql__log2_table[j] = round(2^31 (log2 M + h^2/(16 M^2 ln 2))), M = 1 + j/256");
    worst = 0;
    for (i = 0; i < QL__LOG2_TABLE_SIZE; i++) {
        long double M = 1.0L + i / 256.0L;
        long double v = 2147483648.0L * (log2l(M) + h * h / (16.0L * M * M * ln2)), e;
        e = fabsl((long double)ql__log2_table[i] - v);
        if (e > worst) worst = e;
        QT_CHECK(e <= 0.5L + 1e-6L, "log2_table[%u] = %lu, formula %.4Lf", i,
                 (unsigned long)ql__log2_table[i], v);
    }
    printf("log2 table: %u entries, max |entry - formula| %.4Lf (bound 0.5)\n",
           QL__LOG2_TABLE_SIZE, worst);
    qt_end();

    qt_case("tables: ql__exp2_table[j] = round(2^31 2^(-j/256) (1 - h^2 ln(2)^2 / 16))");
    worst = 0;
    for (i = 0; i < QL__EXP2_TABLE_SIZE; i++) {
        long double v = 2147483648.0L * exp2l(-(long double)i / 256.0L) *
                        (1.0L - h * h * ln2 * ln2 / 16.0L),
                    e;
        e = fabsl((long double)ql__exp2_table[i] - v);
        if (e > worst) worst = e;
        QT_CHECK(e <= 0.5L + 1e-6L, "exp2_table[%u] = %lu, formula %.4Lf", i,
                 (unsigned long)ql__exp2_table[i], v);
    }
    printf("exp2 table: %u entries, max |entry - formula| %.4Lf (bound 0.5)\n",
           QL__EXP2_TABLE_SIZE, worst);
    qt_end();
}

/* A 32-bit pattern with its magnitude spread over all exponents. */
static uint32_t rnd_u32(qt_rng *r)
{
    uint32_t v = qt_u32(r);
    return v >> (qt_u32(r) % 32u);
}

static const uint32_t uedges[] = {0u, 1u, 2u, 0x7FFFu, 0x8000u, 0xFFFFu, 0x10000u, 0x10001u,
                                  0x7FFFFFFFu, 0x80000000u, 0x80000001u, 0xFFFF0000u,
                                  0xFFFFFFFEu, 0xFFFFFFFFu, 0x00FF00FFu, 0xAAAAAAAAu};
#define N_UEDGES (sizeof uedges / sizeof uedges[0])

static void test_clz_mul(void)
{
    qt_rng r = {SEED ^ 1};
    unsigned i, j;
    const uint64_t n = qt_scaled(1000000);

    qt_case("clz: ql__clz32_soft and ql__clz32 = __builtin_clz (every single bit, runs, random)");
    for (i = 0; i < 32; i++) {
        uint32_t b = 1u << i, run = 0xFFFFFFFFu >> (31 - i);
        QT_CHECK(ql__clz32_soft(b) == (unsigned)__builtin_clz(b), "clz_soft(1<<%u) = %u", i,
                 ql__clz32_soft(b));
        QT_CHECK(ql__clz32_soft(run) == (unsigned)__builtin_clz(run), "clz_soft(%#lx)",
                 (unsigned long)run);
        QT_CHECK(ql__clz32_soft(b | 1u) == (unsigned)__builtin_clz(b | 1u), "clz_soft(%#lx)",
                 (unsigned long)(b | 1u));
        QT_CHECK(ql__clz32(b) == (unsigned)__builtin_clz(b), "clz32(1<<%u)", i);
    }
    for (i = 0; i < n; i++) {
        uint32_t x = rnd_u32(&r);
        if (x == 0)
            continue;
        if (!QT_CHECK(ql__clz32_soft(x) == (unsigned)__builtin_clz(x) &&
                          ql__clz32(x) == (unsigned)__builtin_clz(x),
                      "clz(%#lx): soft %u, builtin %d", (unsigned long)x, ql__clz32_soft(x),
                      __builtin_clz(x)))
            break;
    }
    qt_end();

    qt_case("umul64/umulhi (16x16 partial products) = exact 128-bit product");
    printf("helpers under test: QL_CONFIG_WIDE_MUL = %d\n", QL_CONFIG_WIDE_MUL);
    for (i = 0; i < N_UEDGES; i++)
        for (j = 0; j < N_UEDGES; j++) {
            uint32_t a = uedges[i], b = uedges[j];
            u128 p = (u128)a * b;
            QT_CHECK(ql__umul64(a, b) == (uint64_t)p && ql__umulhi(a, b) == (uint32_t)(p >> 32),
                     "umul64/umulhi(%#lx, %#lx)", (unsigned long)a, (unsigned long)b);
        }
    for (i = 0; i < n; i++) {
        uint32_t a = (i & 1) ? qt_u32(&r) : rnd_u32(&r), b = (i & 2) ? qt_u32(&r) : rnd_u32(&r);
        u128 p = (u128)a * b;
        if (!QT_CHECK(ql__umul64(a, b) == (uint64_t)p && ql__umulhi(a, b) == (uint32_t)(p >> 32),
                      "umul64/umulhi(%#lx, %#lx)", (unsigned long)a, (unsigned long)b))
            break;
    }
    qt_end();

    qt_case("mulsh S in {4, 14, 16, 28, 29, 30}: round(a b / 2^S) ties away, saturating");
    for (i = 0; i < n; i++) {
        int32_t a = (int32_t)((i & 1) ? qt_u32(&r) : rnd_u32(&r));
        int32_t b = (int32_t)((i & 2) ? qt_u32(&r) : rnd_u32(&r));
        static const unsigned S[] = {4, 14, 16, 28, 29, 30};
        int32_t got[6];
        unsigned k;
        if ((i & 0xFF) == 0) a = INT32_MIN;
        if ((i & 0x1FF) == 1) b = INT32_MIN;
        got[0] = ql__mulsh4(a, b);
        got[1] = ql__mulsh14(a, b);
        got[2] = ql__mulsh16(a, b);
        got[3] = ql__mulsh28(a, b);
        got[4] = ql__mulsh29(a, b);
        got[5] = ql__mulsh30(a, b);
        for (k = 0; k < 6; k++) {
            i128 p = (i128)a * b;
            u128 m = p < 0 ? (u128)(-p) : (u128)p;
            i128 q = (i128)((m + ((u128)1 << (S[k] - 1))) >> S[k]);
            i128 want;
            if (p < 0) q = -q;
            want = q > INT32_MAX ? INT32_MAX : q < INT32_MIN ? INT32_MIN : q;
            if (!QT_CHECK(got[k] == (int32_t)want, "mulsh%u(%ld, %ld) = %ld, want %ld", S[k],
                          (long)a, (long)b, (long)got[k], (long)(int32_t)want))
                break;
        }
    }
    qt_end();

    qt_case("divfrac: floor(n 2^bits / d) for n < d, bits <= 32 (result fits)");
    for (i = 0; i < n / 4; i++) {
        uint32_t d = rnd_u32(&r), nn;
        unsigned bits = qt_u32(&r) % 33u;
        u128 want;
        if (d < 2) d = 2;
        nn = qt_u32(&r) % d;
        want = ((u128)nn << bits) / d;
        if (want > 0xFFFFFFFFu)
            continue;
        if (!QT_CHECK(ql__divfrac(nn, d, bits) == (uint32_t)want, "divfrac(%lu, %lu, %u)",
                      (unsigned long)nn, (unsigned long)d, bits))
            break;
    }
    qt_end();
}

static void test_rsqrt_norm(void)
{
    qt_rng r = {SEED ^ 2};
    uint64_t x;
    long double worst = 0;
    uint32_t wx = 0;
    unsigned long long cases = 0, i;

    qt_case("ql__rsqrt_norm: relative error < 2^-26 over [2^30, 2^32) (every 4096th + random)");
    for (x = 0x40000000u; x <= 0xFFFFFFFFu + 4096ull; x += 4096) {
        uint32_t xx = x > 0xFFFFFFFFu ? 0xFFFFFFFFu : (uint32_t)x;
        long double want = 70368744177664.0L / sqrtl((long double)xx); /* 2^46 / sqrt(x) */
        long double e = fabsl((long double)ql__rsqrt_norm(xx) - want) / want;
        cases++;
        if (e > worst) { worst = e; wx = xx; }
        if (!QT_CHECK(e < 1.0L / 67108864.0L, "rsqrt_norm(%#lx): relative error 2^%.2Lf",
                      (unsigned long)xx, log2l(e)))
            break;
        if (xx == 0xFFFFFFFFu)
            break;
    }
    for (i = 0; i < qt_scaled(1000000); i++) {
        uint32_t xx = 0x40000000u + qt_u32(&r) % 0xC0000000u;
        long double want = 70368744177664.0L / sqrtl((long double)xx);
        long double e = fabsl((long double)ql__rsqrt_norm(xx) - want) / want;
        cases++;
        if (e > worst) { worst = e; wx = xx; }
        if (!QT_CHECK(e < 1.0L / 67108864.0L, "rsqrt_norm(%#lx): relative error 2^%.2Lf",
                      (unsigned long)xx, log2l(e)))
            break;
    }
    printf("rsqrt_norm: max relative error 2^%.2Lf (bound 2^-26) over %llu x, worst x=%#lx\n",
           worst > 0 ? log2l(worst) : -999.0L, cases, (unsigned long)wx);
    qt_end();
}

static void test_v30(void)
{
    qt_rng r = {SEED ^ 3};
    unsigned long long i;
    long double worst = 0, worstlen = 0, worstpow = 0;
    const uint64_t n = qt_scaled(1000000);

    qt_case("normalize30: components within 2^-26, |v| relative 2^-25; dot30 rounded once");
    for (i = 0; i < n; i++) {
        ql_vec3 v;
        ql__v30 u, w;
        ql_fix len;
        long double L, e;
        int32_t c[3], vv[3];
        unsigned k;
        v.x = (int32_t)(rnd_u32(&r) ^ ((qt_u32(&r) & 1u) ? 0xFFFFFFFFu : 0));
        v.y = (int32_t)(rnd_u32(&r) ^ ((qt_u32(&r) & 1u) ? 0xFFFFFFFFu : 0));
        v.z = (int32_t)(rnd_u32(&r) ^ ((qt_u32(&r) & 1u) ? 0xFFFFFFFFu : 0));
        if (!ql__normalize30(v, &u, &len)) {
            QT_CHECK(v.x == 0 && v.y == 0 && v.z == 0 && u.x == 0 && u.y == 0 && u.z == 0,
                     "normalize30 refused a non-zero vector");
            continue;
        }
        L = sqrtl((long double)v.x * v.x + (long double)v.y * v.y + (long double)v.z * v.z);
        c[0] = u.x; c[1] = u.y; c[2] = u.z;
        vv[0] = v.x; vv[1] = v.y; vv[2] = v.z;
        for (k = 0; k < 3; k++) {
            e = fabsl((long double)c[k] - 1073741824.0L * vv[k] / L) / 1073741824.0L;
            if (e > worst) worst = e;
            QT_CHECK(e < 1.0L / 67108864.0L, "normalize30(%ld,%ld,%ld)[%u]: error 2^%.2Lf",
                     (long)v.x, (long)v.y, (long)v.z, k, log2l(e));
        }
        if (L < 2147483647.0L) {
            /* Relative 2^-25 before the final rounding to Q16 (+0.5 LSB). */
            e = (fabsl((long double)len - L) - 0.5L) / L;
            if (e > worstlen) worstlen = e;
            QT_CHECK(e < 1.0L / 33554432.0L,
                     "normalize30 length of (%ld,%ld,%ld) = %ld, exact %.3Lf", (long)v.x,
                     (long)v.y, (long)v.z, (long)len, L);
        } else {
            QT_CHECK(len == QL_FIX_MAX || L - (long double)len <= 1.0L, "length saturation");
        }
        /* dot30 of two unit vectors: the exact sum rounded once to Q2.30. */
        v.x = (int32_t)qt_u32(&r);
        v.y = (int32_t)qt_u32(&r);
        v.z = (int32_t)qt_u32(&r);
        if (ql__normalize30(v, &w, NULL)) {
            i128 s = (i128)u.x * w.x + (i128)u.y * w.y + (i128)u.z * w.z;
            u128 m = s < 0 ? (u128)(-s) : (u128)s;
            i128 q = (i128)((m + ((u128)1 << 29)) >> 30);
            if (s < 0) q = -q;
            QT_CHECK(ql__dot30(u, w) == (int32_t)q, "dot30 not the once-rounded exact sum");
        }
    }
    printf("normalize30: max component error 2^%.2Lf (bound 2^-26), length error beyond its "
           "0.5 LSB rounding relative 2^%.2Lf (bound 2^-25)\n",
           worst > 0 ? log2l(worst) : -999.0L, worstlen > 0 ? log2l(worstlen) : -999.0L);
    qt_end();

    qt_case("pow30: x in Q2.30 (not just multiples of 2^-16), n in 0..255, <= 16 LSB");
    for (i = 0; i < n; i++) {
        int32_t x30 = (int32_t)(qt_u32(&r) % 0x40000001u);
        unsigned nn = qt_u32(&r) % 256u;
        long double x, want, e;
        if ((i & 3) == 0) { /* bias to the steep part near 1 */
            uint32_t u = qt_u32(&r);
            x30 = 0x40000000 - (int32_t)(u % (1u << (qt_u32(&r) % 24u)));
        }
        x = (long double)x30 / 1073741824.0L;
        want = nn ? 65536.0L * powl(x, (long double)nn) : 65536.0L;
        e = fabsl((long double)ql__pow30(x30, nn) - want);
        if (e > worstpow) worstpow = e;
        if (!QT_CHECK(e <= 16.0L, "pow30(%ld, %u) = %ld, exact %.3Lf", (long)x30, nn,
                      (long)ql__pow30(x30, nn), want))
            break;
    }
    printf("pow30: max error %.3Lf LSB (bound 16) over %llu random (x30, n)\n", worstpow,
           (unsigned long long)n);
    qt_end();
}

/*
 * ql__rsq_fast (the seed and one Newton step from short products): its
 * relative error, and the two facts src/ql_internal.h and src/light.c rely
 * on without a clamp: the Newton residual d = |x y0^2 - 1| (Q4.28) stays
 * below 2^16 (so (y >> 15) d fits 32 bits), and y < 2^31 where src/light.c
 * doubles it (x = 4 S, a multiple of 4, near 2^30).  The residual is
 * recomputed here from the seed with exact 64-bit products (an upper bound
 * of the helper's own, which is short by at most 3 units).
 */
static void test_rsq_fast(void)
{
    qt_rng r = {SEED ^ 3};
    uint64_t x;
    long double worst = 0;
    uint32_t wx = 0, dmax = 0, dx = 0, ymax = 0;
    unsigned long long cases = 0, i;

    qt_case("ql__rsq_fast: relative error < 2^-26 over [2^30, 2^32) (every 64th + random); "
            "Newton residual < 2^16; y < 2^31 for 4 | x near 2^30");
    for (x = 0x40000000u, i = 0; x <= 0xFFFFFFFFu; x += 64, i++) {
        uint32_t xx = (uint32_t)x;
        if (i % 2u == 1u)
            xx += (uint32_t)(qt_u32(&r) % 64u); /* not only multiples of 64 */
        unsigned k = (xx >> 24) - 64u;
        uint32_t f = (xx >> 8) & 0xFFFFu, t0 = ql__rsqrt_table[k], t1 = ql__rsqrt_table[k + 1];
        uint32_t t = t0 - (((t0 - t1) * f) >> 16);
        u128 y0 = 0x40000000u + ((u128)t << 14);
        i128 res = (i128)((xx * y0 * y0) >> 64) - 0x10000000; /* x y0^2 / 2^92 - 1, Q4.28 */
        uint32_t d = (uint32_t)(res < 0 ? -res : res);
        if (d > dmax) { dmax = d; dx = xx; }
        if (!QT_CHECK(d < 0x10000u, "rsq_fast(%#lx): Newton residual %lu >= 2^16",
                      (unsigned long)xx, (unsigned long)d))
            break;
        if (i % 16u == 0u || xx < 0x40100000u) {
            long double want = 70368744177664.0L / sqrtl((long double)xx);
            long double e = fabsl((long double)ql__rsq_fast(xx) - want) / want;
            cases++;
            if (e > worst) { worst = e; wx = xx; }
            if (!QT_CHECK(e < 1.0L / 67108864.0L, "rsq_fast(%#lx): relative error 2^%.2Lf",
                          (unsigned long)xx, log2l(e)))
                break;
        }
    }
    for (i = 0; i < qt_scaled(300000); i++) {
        uint32_t xx = 0x40000000u + qt_u32(&r) % 0xC0000000u;
        long double want = 70368744177664.0L / sqrtl((long double)xx);
        long double e = fabsl((long double)ql__rsq_fast(xx) - want) / want;
        cases++;
        if (e > worst) { worst = e; wx = xx; }
        if (!QT_CHECK(e < 1.0L / 67108864.0L, "rsq_fast(%#lx): relative error 2^%.2Lf",
                      (unsigned long)xx, log2l(e)))
            break;
    }
    /* y < 2^31: every multiple of 4 in [2^30, 2^30 + 2^20]; beyond, the
     * exact value is below 2^31 (1 - 2^-11) and the relative error above
     * (< 2^-26) keeps y below 2^31. */
    for (x = 0x40000000u; x <= 0x40100000u; x += 4) {
        uint32_t y = ql__rsq_fast((uint32_t)x);
        if (y > ymax)
            ymax = y;
        if (!QT_CHECK(y < 0x80000000u, "rsq_fast(%#lx) = %#lx >= 2^31", (unsigned long)x,
                      (unsigned long)y))
            break;
    }
    printf("rsq_fast: max relative error 2^%.2Lf (bound 2^-26) over %llu x, worst x=%#lx; "
           "Newton residual max %lu at x=%#lx (bound 65535; 16701 over every x); "
           "max y near 2^30 %#lx (bound 0x7fffffff)\n",
           worst > 0 ? log2l(worst) : -999.0L, cases, (unsigned long)wx, (unsigned long)dmax,
           (unsigned long)dx, (unsigned long)ymax);
    qt_end();
}

int main(void)
{
    printf("test_tables: seed 0x%llx, QL_TEST_SCALE=%s\n", (unsigned long long)SEED,
           getenv("QL_TEST_SCALE") ? getenv("QL_TEST_SCALE") : "1");
    test_tables();
    test_clz_mul();
    test_rsqrt_norm();
    test_rsq_fast();
    test_v30();
    return qt_summary();
}
