/*
 * tests/test_vec.c - 3-vectors against the reference (ports/host/ref).
 *
 * normalize: each component within 1 LSB of the exact unit vector for every
 * non-zero input over the whole int32 range (random magnitudes over all
 * exponents, mixed exponents, axis-aligned, tiny, INT32_MIN components);
 * zero -> zero.  dot: one rounding of the exact sum (judged with 128-bit
 * integers) and <= 1 LSB for unit vectors; cross: exact then one rounding;
 * reflect: <= 2 LSB per component for unit n, l; length: <= 1 LSB.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "qtest.h"
#include <qlight/qlight.h>
#include "ref/ref.h"

#define SEED 0x5EC3A11CE2026ull

static int32_t sat64(int64_t v)
{
    return (int32_t)(v > INT32_MAX ? INT32_MAX : v < INT32_MIN ? INT32_MIN : v);
}

/* Magnitude spread over all exponents, random sign, INT32_MIN now and then. */
static int32_t rnd_fix(qt_rng *r)
{
    uint32_t u = qt_u32(r);
    unsigned k = qt_u32(r) % 32u;
    int32_t m = (int32_t)((u >> 1) >> k);
    if ((qt_u32(r) & 0x3FFu) == 0)
        return INT32_MIN;
    return (u & 1u) ? -m : m;
}

static double rnd_unit(qt_rng *r) { return (double)(qt_next(r) >> 11) / 9007199254740992.0; }

/* A random direction (uniform on the sphere) in double. */
static ql_ref_vec3 rnd_dir(qt_rng *r)
{
    ql_ref_vec3 v;
    double l2;
    do {
        v.x = 2 * rnd_unit(r) - 1;
        v.y = 2 * rnd_unit(r) - 1;
        v.z = 2 * rnd_unit(r) - 1;
        l2 = v.x * v.x + v.y * v.y + v.z * v.z;
    } while (l2 > 1 || l2 < 1e-6);
    return ql_ref_vnormalize(v);
}

/* A vector with one exponent: a random direction scaled to a random
 * magnitude between 2^-16 and 2^15 (in Q16 units 1 .. 2^31), rounded. */
static ql_vec3 rnd_vec_scaled(qt_rng *r)
{
    ql_ref_vec3 d = rnd_dir(r);
    int e = (int)(qt_u32(r) % 31u);      /* drawn first: gcc's argument order, kept */
    double mag = ldexp(1.0 + rnd_unit(r), e); /* [1, 2^31) LSB */
    ql_vec3 v;
    v.x = ql_ref_q(d.x * mag / 65536.0);
    v.y = ql_ref_q(d.y * mag / 65536.0);
    v.z = ql_ref_q(d.z * mag / 65536.0);
    return v;
}

static ql_vec3 rnd_vec_mixed(qt_rng *r)
{
    ql_vec3 v;
    v.x = rnd_fix(r);
    v.y = rnd_fix(r);
    v.z = rnd_fix(r);
    return v;
}

/* A unit vector rounded to Q16 (what a caller would pass as "unit"). */
static ql_vec3 rnd_unit_q(qt_rng *r)
{
    ql_ref_vec3 d = rnd_dir(r);
    ql_vec3 v;
    v.x = ql_ref_q(d.x);
    v.y = ql_ref_q(d.y);
    v.z = ql_ref_q(d.z);
    return v;
}

/* ----------------------------------------------------------- normalize */

typedef struct {
    unsigned long long cases;
    long double maxerr;
    ql_vec3 worst;
} nstat;

static void check_norm(nstat *s, ql_vec3 v)
{
    ql_vec3 got = ql_vec3_normalize(v);
    long double len = ql_ref_length_lsb(v), e, ex, ey, ez;
    s->cases++;
    if (len == 0) {
        QT_CHECK(got.x == 0 && got.y == 0 && got.z == 0, "normalize(0) = (%ld, %ld, %ld)",
                 (long)got.x, (long)got.y, (long)got.z);
        return;
    }
    ex = fabsl((long double)got.x - 65536.0L * (long double)v.x / len);
    ey = fabsl((long double)got.y - 65536.0L * (long double)v.y / len);
    ez = fabsl((long double)got.z - 65536.0L * (long double)v.z / len);
    e = ex > ey ? ex : ey;
    e = e > ez ? e : ez;
    if (e > s->maxerr) {
        s->maxerr = e;
        s->worst = v;
    }
    QT_CHECK(e <= 1.0L, "normalize(%ld, %ld, %ld) = (%ld, %ld, %ld), error %.4Lf LSB > 1",
             (long)v.x, (long)v.y, (long)v.z, (long)got.x, (long)got.y, (long)got.z, e);
}

static void nreport(const char *what, const nstat *s)
{
    printf("normalize %s: max error %.4Lf LSB (bound 1) over %llu vectors, worst at "
           "(%ld, %ld, %ld)\n",
           what, s->maxerr, s->cases, (long)s->worst.x, (long)s->worst.y, (long)s->worst.z);
}

static void test_normalize(void)
{
    static const int32_t axis_mag[] = {1, 2, 3, 0x7FFF, 0x8000, 0xFFFF, 0x10000, 0x10001,
                                       0x12345, 0x7FFFFF, 0x800000, 0x3FFFFFFF, 0x40000000,
                                       0x7FFFFFFE, INT32_MAX};
    nstat s = {0, 0, {0, 0, 0}};
    qt_rng r = {SEED ^ 1};
    unsigned i, ax;
    int x, y, z;
    const uint64_t n = qt_scaled(2000000);

    qt_case("normalize: zero -> zero, axis-aligned, tiny (all |c| <= 4), INT32_MIN components");
    check_norm(&s, (ql_vec3){0, 0, 0});
    for (i = 0; i < sizeof axis_mag / sizeof axis_mag[0]; i++)
        for (ax = 0; ax < 3; ax++) {
            int sg;
            for (sg = -1; sg <= 1; sg += 2) {
                ql_vec3 v = {0, 0, 0};
                int32_t c = sg * axis_mag[i];
                if (ax == 0) v.x = c;
                if (ax == 1) v.y = c;
                if (ax == 2) v.z = c;
                check_norm(&s, v);
            }
        }
    for (x = -4; x <= 4; x++)
        for (y = -4; y <= 4; y++)
            for (z = -4; z <= 4; z++)
                check_norm(&s, (ql_vec3){x, y, z});
    {
        static const int32_t big[] = {INT32_MIN, INT32_MIN + 1, INT32_MAX, -INT32_MAX, 0, 1, -1,
                                      0x40000000, -0x40000000, 0x10000};
        unsigned a, b, c;
        for (a = 0; a < 10; a++)
            for (b = 0; b < 10; b++)
                for (c = 0; c < 10; c++)
                    check_norm(&s, (ql_vec3){big[a], big[b], big[c]});
    }
    nreport("edges", &s);
    qt_end();

    qt_case("normalize: random directions, one magnitude from 1 LSB to 2^31 LSB");
    s.cases = 0;
    s.maxerr = 0;
    for (i = 0; i < n; i++)
        check_norm(&s, rnd_vec_scaled(&r));
    nreport("random scaled", &s);
    qt_end();

    qt_case("normalize: random components, each with its own exponent");
    s.cases = 0;
    s.maxerr = 0;
    for (i = 0; i < n; i++)
        check_norm(&s, rnd_vec_mixed(&r));
    nreport("random mixed exponents", &s);
    qt_end();

    qt_case("normalize: tiny random vectors (components in [-64, 64] LSB)");
    s.cases = 0;
    s.maxerr = 0;
    for (i = 0; i < qt_scaled(300000); i++) {
        ql_vec3 v;
        v.x = qt_range(&r, -64, 64);
        v.y = qt_range(&r, -64, 64);
        v.z = qt_range(&r, -64, 64);
        check_norm(&s, v);
    }
    nreport("tiny", &s);
    qt_end();
}

/* ----------------------------------------------------------------- dot */

static void test_dot(void)
{
    qt_rng r = {SEED ^ 2};
    unsigned i;
    long double maxerr = 0, maxerr_n = 0;
    unsigned long long wrong = 0, sat = 0;
    const uint64_t n = qt_scaled(2000000);

    qt_case("dot: one rounding of the exact sum, arbitrary inputs (saturated too)");
    for (i = 0; i < n; i++) {
        ql_vec3 a = rnd_vec_mixed(&r), b = rnd_vec_mixed(&r);
        ql_fix got = ql_vec3_dot(a, b), want = ql_ref_dot_exact(a, b);
        if (want == INT32_MAX || want == INT32_MIN)
            sat++;
        if (!QT_CHECK(got == want, "dot((%ld,%ld,%ld), (%ld,%ld,%ld)) = %ld, want %ld", (long)a.x,
                      (long)a.y, (long)a.z, (long)b.x, (long)b.y, (long)b.z, (long)got,
                      (long)want))
            wrong++;
    }
    {
        static const int32_t e[] = {INT32_MIN, INT32_MAX, 0, 1, -1, 0x8000, -0x8000, 0x10000};
        unsigned a1, a2, b1, b2;
        for (a1 = 0; a1 < 8; a1++)
            for (a2 = 0; a2 < 8; a2++)
                for (b1 = 0; b1 < 8; b1++)
                    for (b2 = 0; b2 < 8; b2++) {
                        ql_vec3 a = {e[a1], e[a2], e[b1]}, b = {e[b2], e[a1], e[a2]};
                        QT_CHECK(ql_vec3_dot(a, b) == ql_ref_dot_exact(a, b),
                                 "dot of edge vectors (%ld,%ld,%ld).(%ld,%ld,%ld)", (long)a.x,
                                 (long)a.y, (long)a.z, (long)b.x, (long)b.y, (long)b.z);
                    }
    }
    printf("dot exact: %llu random cases (%llu saturated), %llu not the once-rounded exact sum\n",
           (unsigned long long)n, sat, wrong);
    qt_end();

    qt_case("dot: unit vectors, <= 1 LSB against double");
    for (i = 0; i < n; i++) {
        ql_vec3 a = rnd_unit_q(&r), b = rnd_unit_q(&r);
        ql_vec3 na = ql_vec3_normalize(rnd_vec_scaled(&r)), nb = ql_vec3_normalize(rnd_vec_scaled(&r));
        long double e = fabsl((long double)ql_vec3_dot(a, b) -
                              65536.0L * (long double)ql_ref_vdot(ql_ref_vec(a), ql_ref_vec(b)));
        long double en = fabsl((long double)ql_vec3_dot(na, nb) -
                               65536.0L * (long double)ql_ref_vdot(ql_ref_vec(na), ql_ref_vec(nb)));
        if (e > maxerr) maxerr = e;
        if (en > maxerr_n) maxerr_n = en;
    }
    printf("dot (unit vectors rounded to Q16): max error %.4Lf LSB (bound 1)\n", maxerr);
    printf("dot (unit vectors from ql_vec3_normalize): max error %.4Lf LSB (bound 1)\n", maxerr_n);
    QT_CHECK(maxerr <= 1.0L && maxerr_n <= 1.0L, "dot of unit vectors: %.4Lf / %.4Lf LSB > 1",
             maxerr, maxerr_n);
    qt_end();
}

/* --------------------------------------------------------------- cross */

static void test_cross(void)
{
    qt_rng r = {SEED ^ 3};
    unsigned i;
    const uint64_t n = qt_scaled(2000000);

    qt_case("cross: each component exact then rounded once, saturating");
    for (i = 0; i < n; i++) {
        ql_vec3 a = (i & 1) ? rnd_vec_mixed(&r) : rnd_vec_scaled(&r);
        ql_vec3 b = (i & 2) ? rnd_vec_mixed(&r) : rnd_vec_scaled(&r);
        ql_vec3 got = ql_vec3_cross(a, b), want = ql_ref_cross_exact(a, b);
        if (!QT_CHECK(got.x == want.x && got.y == want.y && got.z == want.z,
                      "cross((%ld,%ld,%ld), (%ld,%ld,%ld)) = (%ld,%ld,%ld), want (%ld,%ld,%ld)",
                      (long)a.x, (long)a.y, (long)a.z, (long)b.x, (long)b.y, (long)b.z,
                      (long)got.x, (long)got.y, (long)got.z, (long)want.x, (long)want.y,
                      (long)want.z))
            break;
    }
    {
        ql_vec3 a = {INT32_MIN, INT32_MIN, INT32_MIN}, b = {INT32_MAX, INT32_MIN, 1};
        ql_vec3 got = ql_vec3_cross(a, b), want = ql_ref_cross_exact(a, b);
        QT_CHECK(got.x == want.x && got.y == want.y && got.z == want.z, "cross of extremes");
        a = (ql_vec3){QL_FIX_ONE, 0, 0};
        b = (ql_vec3){0, QL_FIX_ONE, 0};
        got = ql_vec3_cross(a, b);
        QT_CHECK(got.x == 0 && got.y == 0 && got.z == QL_FIX_ONE, "x cross y = z");
    }
    qt_end();
}

/* ------------------------------------------------------------- reflect */

static void test_reflect(void)
{
    qt_rng r = {SEED ^ 4};
    unsigned i;
    long double maxerr = 0, maxerr_n = 0;
    ql_vec3 wl = {0, 0, 0}, wn = {0, 0, 0};
    const uint64_t n = qt_scaled(2000000);

    qt_case("reflect: unit n and l, <= 2 LSB per component against double");
    for (i = 0; i < n; i++) {
        int pass;
        for (pass = 0; pass < 2; pass++) {
            ql_vec3 l, nn, got;
            ql_ref_vec3 want;
            long double e, t;
            if (pass == 0) {
                l = rnd_unit_q(&r);
                nn = rnd_unit_q(&r);
            } else {
                l = ql_vec3_normalize(rnd_vec_scaled(&r));
                nn = ql_vec3_normalize(rnd_vec_scaled(&r));
            }
            got = ql_vec3_reflect(l, nn);
            want = ql_ref_vreflect(ql_ref_vec(l), ql_ref_vec(nn));
            e = fabsl((long double)got.x - 65536.0L * (long double)want.x);
            t = fabsl((long double)got.y - 65536.0L * (long double)want.y);
            if (t > e) e = t;
            t = fabsl((long double)got.z - 65536.0L * (long double)want.z);
            if (t > e) e = t;
            if (pass == 0 && e > maxerr) {
                maxerr = e;
                wl = l;
                wn = nn;
            }
            if (pass == 1 && e > maxerr_n)
                maxerr_n = e;
        }
    }
    printf("reflect (unit vectors rounded to Q16): max error %.4Lf LSB (bound 2), worst at "
           "l=(%ld,%ld,%ld) n=(%ld,%ld,%ld)\n",
           maxerr, (long)wl.x, (long)wl.y, (long)wl.z, (long)wn.x, (long)wn.y, (long)wn.z);
    printf("reflect (unit vectors from ql_vec3_normalize): max error %.4Lf LSB (bound 2)\n",
           maxerr_n);
    QT_CHECK(maxerr <= 2.0L && maxerr_n <= 2.0L, "reflect: %.4Lf / %.4Lf LSB > 2", maxerr,
             maxerr_n);
    {
        ql_vec3 l = {QL_FIX_ONE, 0, 0}, nn = {0, QL_FIX_ONE, 0}, got = ql_vec3_reflect(l, nn);
        QT_CHECK(got.x == -QL_FIX_ONE && got.y == 0 && got.z == 0, "reflect x about y = -x");
        l = (ql_vec3){0, QL_FIX_ONE, 0};
        got = ql_vec3_reflect(l, nn);
        QT_CHECK(got.x == 0 && got.y == QL_FIX_ONE && got.z == 0, "reflect y about y = y");
    }
    /* Wild inputs: defined (sanitizers watch), no bound. */
    for (i = 0; i < qt_scaled(200000); i++) {
        ql_vec3 rn = rnd_vec_mixed(&r), rv = rnd_vec_mixed(&r);   /* gcc's argument order, kept */
        ql_vec3 got = ql_vec3_reflect(rv, rn);
        (void)got;
    }
    qt_end();
}

/* ------------------------------------------------ length, add, sub, scale */

static void test_misc(void)
{
    qt_rng r = {SEED ^ 5};
    unsigned i;
    long double maxerr = 0;
    const uint64_t n = qt_scaled(2000000);

    qt_case("length: <= 1 LSB, saturating at QL_FIX_MAX");
    for (i = 0; i < n; i++) {
        ql_vec3 v = (i & 1) ? rnd_vec_mixed(&r) : rnd_vec_scaled(&r);
        ql_fix got = ql_vec3_length(v);
        long double want = ql_ref_length_lsb(v);
        if (want >= (long double)INT32_MAX) {
            QT_CHECK(got == QL_FIX_MAX || want - (long double)got <= 1.0L,
                     "length(%ld,%ld,%ld) = %ld, want saturation", (long)v.x, (long)v.y,
                     (long)v.z, (long)got);
        } else {
            long double e = fabsl((long double)got - want);
            if (e > maxerr) maxerr = e;
            QT_CHECK(e <= 1.0L, "length(%ld,%ld,%ld) = %ld, exact %.3Lf", (long)v.x, (long)v.y,
                     (long)v.z, (long)got, want);
        }
    }
    QT_CHECK(ql_vec3_length((ql_vec3){INT32_MIN, INT32_MIN, INT32_MIN}) == QL_FIX_MAX,
             "length of the largest vector saturates");
    QT_CHECK(ql_vec3_length((ql_vec3){0, 0, 0}) == 0, "length(0) = 0");
    QT_CHECK(ql_vec3_length((ql_vec3){3 * QL_FIX_ONE, 4 * QL_FIX_ONE, 0}) == 5 * QL_FIX_ONE,
             "length(3, 4, 0) = 5");
    printf("length: max error %.4Lf LSB (bound 1)\n", maxerr);
    qt_end();

    qt_case("add/sub/scale: saturating, scale rounded once");
    for (i = 0; i < n; i++) {
        ql_vec3 a = rnd_vec_mixed(&r), b = rnd_vec_mixed(&r), s, d, k;
        ql_fix f = rnd_fix(&r);
        s = ql_vec3_add(a, b);
        d = ql_vec3_sub(a, b);
        k = ql_vec3_scale(a, f);
        if (!QT_CHECK(s.x == sat64((int64_t)a.x + b.x) && s.y == sat64((int64_t)a.y + b.y) &&
                          s.z == sat64((int64_t)a.z + b.z) &&
                          d.x == sat64((int64_t)a.x - b.x) && d.y == sat64((int64_t)a.y - b.y) &&
                          d.z == sat64((int64_t)a.z - b.z),
                      "add/sub of (%ld,%ld,%ld), (%ld,%ld,%ld)", (long)a.x, (long)a.y, (long)a.z,
                      (long)b.x, (long)b.y, (long)b.z))
            break;
        if (!QT_CHECK(k.x == ql_ref_mul(a.x, f) && k.y == ql_ref_mul(a.y, f) &&
                          k.z == ql_ref_mul(a.z, f),
                      "scale((%ld,%ld,%ld), %ld)", (long)a.x, (long)a.y, (long)a.z, (long)f))
            break;
    }
    qt_end();
}

int main(void)
{
    printf("test_vec: seed 0x%llx, QL_TEST_SCALE=%s\n", (unsigned long long)SEED,
           getenv("QL_TEST_SCALE") ? getenv("QL_TEST_SCALE") : "1");
    test_normalize();
    test_dot();
    test_cross();
    test_reflect();
    test_misc();
    return qt_summary();
}
