/*
 * tests/test_fix.c - Q16.16 scalars against the exact reference.
 *
 * mul, div and sqrt must be the exact value rounded to nearest (ties away
 * from zero) and saturated: each result is compared with ql_ref_* (exact
 * 128-bit integer math, ports/host/ref) and its distance from the exact
 * value is measured (bound 0.5 LSB).  rsqrt: within 1 LSB, judged with exact
 * integers.  Curated edge tables plus >= 10^7 random cases each, with
 * magnitudes spread over every exponent.  The rest (add, sub, abs, clamp,
 * from_int, round) against 64-bit integer references.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qtest.h"
#include <qlight/qlight.h>
#include "ref/ref.h"

#define SEED 0x51F1C0DE2026ull

static int64_t sat64(int64_t v)
{
    return v > INT32_MAX ? INT32_MAX : v < INT32_MIN ? INT32_MIN : v;
}

/* A random int32 whose magnitude is spread over all exponents: a random
 * 32-bit pattern shifted right by 0..31, random sign; INT32_MIN now and then. */
static int32_t rnd_fix(qt_rng *r)
{
    uint32_t u = qt_u32(r);
    unsigned k = qt_u32(r) % 32u;
    int32_t m = (int32_t)((u >> 1) >> k);
    if ((qt_u32(r) & 0xFFFu) == 0)
        return INT32_MIN;
    return (u & 1u) ? -m : m;
}

/* Mostly positive (the domain), a negative one in 16. */
static int32_t rnd_pos(qt_rng *r)
{
    int32_t v = rnd_fix(r);
    if ((qt_u32(r) & 15u) != 0 && v < 0)
        v = v == INT32_MIN ? INT32_MAX : -v;
    return v;
}

/* The curated edge values: 0, +-1 LSB, carry boundaries of the 16-bit
 * halves, one, halves, sqrt(2^31)-ish product boundaries, the extremes. */
static const int32_t edge_pos[] = {
    0, 1, 2, 3, 0x7FFF, 0x8000, 0x8001, 0xFFFF, 0x10000, 0x10001, 0x17FFF, 0x18000,
    0x18001, 0x1FFFF, 0x20000, 46340, 46341, 0xB504F3, 0xB504F4, 0x7FFF, 0x10000 * 181,
    0x00FFFFFF, 0x01000000, 0x3FFFFFFF, 0x40000000, 0x40000001, 0x7FFF0000, 0x7FFF7FFF,
    0x7FFF8000, 0x7FFFFFFE, INT32_MAX,
};
#define N_EDGE_POS (sizeof edge_pos / sizeof edge_pos[0])
static int32_t edges[2 * N_EDGE_POS + 2];
static unsigned n_edges;

static void make_edges(void)
{
    unsigned i;
    n_edges = 0;
    for (i = 0; i < N_EDGE_POS; i++) {
        edges[n_edges++] = edge_pos[i];
        if (edge_pos[i] != 0)
            edges[n_edges++] = -edge_pos[i];
    }
    edges[n_edges++] = INT32_MIN;
    edges[n_edges++] = INT32_MIN + 1;
}

/* ----------------------------------------------------------------- mul */

typedef struct {
    uint64_t cases, sat, wrong, ties;
    long double maxerr;
    int32_t wa, wb;
    int unary;
} stat_t;

static void stat_init(stat_t *s) { memset(s, 0, sizeof *s); }

static void check_mul(stat_t *s, int32_t a, int32_t b)
{
    ql_fix got = ql_fix_mul(a, b), want = ql_ref_mul(a, b);
    s->cases++;
    if (want == INT32_MAX || want == INT32_MIN) {
        s->sat++;
    } else {
        long double e = ql_ref_mul_err(a, b, got);
        if (e > s->maxerr) {
            s->maxerr = e;
            s->wa = a;
            s->wb = b;
        }
    }
    if (!QT_CHECK(got == want, "ql_fix_mul(%ld, %ld) = %ld, want %ld", (long)a, (long)b,
                  (long)got, (long)want))
        s->wrong++;
}

static void report(const char *what, const stat_t *s, double bound)
{
    printf("%s: max error %.5Lf LSB (bound %g) over %llu cases (%llu saturated/out of "
           "domain), worst at ",
           what, s->maxerr, bound, (unsigned long long)s->cases, (unsigned long long)s->sat);
    if (s->unary)
        printf("(%ld)\n", (long)s->wa);
    else
        printf("(%ld, %ld)\n", (long)s->wa, (long)s->wb);
    QT_CHECK(s->maxerr <= (long double)bound, "%s: max error %.4Lf > bound %g", what,
             s->maxerr, bound);
}

static void test_mul(void)
{
    unsigned i, j;
    int k;
    stat_t s;
    qt_rng r = {SEED ^ 1};
    uint64_t n = qt_scaled(10000000);

    qt_case("mul: edge table (all pairs of edges and their neighbours)");
    stat_init(&s);
    for (i = 0; i < n_edges; i++)
        for (j = 0; j < n_edges; j++)
            for (k = -1; k <= 1; k++) {
                int64_t b = (int64_t)edges[j] + k;
                if (b < INT32_MIN || b > INT32_MAX)
                    continue;
                check_mul(&s, edges[i], (int32_t)b);
            }
    /* Known values. */
    QT_CHECK(ql_fix_mul(QL_FIX_ONE, QL_FIX_ONE) == QL_FIX_ONE, "1*1");
    QT_CHECK(ql_fix_mul(1, QL_FIX_HALF) == 1, "LSB*0.5 must round away to 1 LSB");
    QT_CHECK(ql_fix_mul(-1, QL_FIX_HALF) == -1, "-LSB*0.5 must round away to -1 LSB");
    QT_CHECK(ql_fix_mul(1, QL_FIX_HALF - 1) == 0, "LSB*(0.5-LSB) rounds to 0");
    QT_CHECK(ql_fix_mul(INT32_MIN, INT32_MIN) == INT32_MAX, "MIN*MIN saturates to MAX");
    QT_CHECK(ql_fix_mul(INT32_MIN, QL_FIX_ONE) == INT32_MIN, "MIN*1 = MIN");
    QT_CHECK(ql_fix_mul(INT32_MIN, -QL_FIX_ONE) == INT32_MAX, "MIN*-1 saturates to MAX");
    QT_CHECK(ql_fix_mul(INT32_MAX, -QL_FIX_ONE) == -INT32_MAX, "MAX*-1 = -MAX");
    report("mul edges", &s, 0.5);
    qt_end();

    qt_case("mul: rounding ties (product = odd * 2^15) round away from zero");
    stat_init(&s);
    for (i = 0; i < qt_scaled(200000); i++) {
        unsigned sh = qt_u32(&r) % 16u;
        uint32_t ua = qt_u32(&r), sa = 16 + qt_u32(&r) % 16u;
        uint32_t ub = qt_u32(&r), sb = 16 + qt_u32(&r) % 16u;
        int32_t a = (int32_t)(((ua >> sa) | 1u) << sh);
        int32_t b = (int32_t)(((ub >> sb) | 1u) << (15 - sh));
        if (qt_u32(&r) & 1u)
            a = -a;
        if (qt_u32(&r) & 1u)
            b = -b;
        check_mul(&s, a, b);
    }
    report("mul ties", &s, 0.5);
    qt_end();

    qt_case("mul: saturation edges (|a*b| around 2^47 -+ 2^15)");
    stat_init(&s);
    for (i = 0; i < qt_scaled(200000); i++) {
        int32_t b = rnd_fix(&r);
        uint64_t ub = b < 0 ? (uint64_t)0 - (uint64_t)(int64_t)b : (uint64_t)b;
        int side;
        if (ub < 2)
            continue;
        for (side = 0; side < 2; side++) {
            /* Smallest |a| with |a*b| >= 2^47 - 2^15 (side 0) or 2^47 + 2^15 (side 1). */
            uint64_t lim = side ? ((uint64_t)1 << 47) + 32768u : ((uint64_t)1 << 47) - 32768u;
            uint64_t a0 = (lim + ub - 1) / ub;
            int64_t d;
            for (d = -1; d <= 1; d++) {
                int64_t a = (int64_t)a0 + d;
                if (a > INT32_MAX)
                    continue;
                check_mul(&s, (int32_t)a, b);
                check_mul(&s, (int32_t)-a, b);
            }
        }
    }
    report("mul saturation edges", &s, 0.5);
    qt_end();

    qt_case("mul: random, magnitudes over all exponents");
    stat_init(&s);
    for (i = 0; i < n; i++) {
        ql_fix b = rnd_fix(&r), a = rnd_fix(&r);
        check_mul(&s, a, b);
    }
    report("mul", &s, 0.5);
    qt_end();
}

/* ----------------------------------------------------------------- div */

static void check_div(stat_t *s, int32_t a, int32_t b)
{
    ql_fix got = ql_fix_div(a, b), want = ql_ref_div(a, b);
    s->cases++;
    if (b == 0 || want == INT32_MAX || want == INT32_MIN) {
        s->sat++;
    } else {
        long double e = ql_ref_div_err(a, b, got);
        if (e > s->maxerr) {
            s->maxerr = e;
            s->wa = a;
            s->wb = b;
        }
    }
    if (!QT_CHECK(got == want, "ql_fix_div(%ld, %ld) = %ld, want %ld", (long)a, (long)b,
                  (long)got, (long)want))
        s->wrong++;
}

static void test_div(void)
{
    unsigned i, j;
    int k;
    stat_t s;
    qt_rng r = {SEED ^ 2};
    uint64_t n = qt_scaled(10000000);

    qt_case("div: edge table, division by zero by sign, 0/0");
    stat_init(&s);
    for (i = 0; i < n_edges; i++)
        for (j = 0; j < n_edges; j++)
            for (k = -1; k <= 1; k++) {
                int64_t b = (int64_t)edges[j] + k;
                if (b < INT32_MIN || b > INT32_MAX)
                    continue;
                check_div(&s, edges[i], (int32_t)b);
            }
    QT_CHECK(ql_fix_div(0, 0) == 0, "0/0 = 0");
    QT_CHECK(ql_fix_div(1, 0) == QL_FIX_MAX, "LSB/0 = MAX");
    QT_CHECK(ql_fix_div(INT32_MAX, 0) == QL_FIX_MAX, "MAX/0 = MAX");
    QT_CHECK(ql_fix_div(-1, 0) == QL_FIX_MIN, "-LSB/0 = MIN");
    QT_CHECK(ql_fix_div(INT32_MIN, 0) == QL_FIX_MIN, "MIN/0 = MIN");
    QT_CHECK(ql_fix_div(INT32_MIN, -QL_FIX_ONE) == QL_FIX_MAX, "MIN/-1 saturates to MAX");
    QT_CHECK(ql_fix_div(INT32_MIN, QL_FIX_ONE) == QL_FIX_MIN, "MIN/1 = MIN");
    QT_CHECK(ql_fix_div(QL_FIX_ONE, 3 * QL_FIX_ONE) == 21845, "1/3");
    QT_CHECK(ql_fix_div(2 * QL_FIX_ONE, 3 * QL_FIX_ONE) == 43691, "2/3");
    QT_CHECK(ql_fix_div(1, 2 * QL_FIX_ONE) == 1, "LSB/2 rounds away to LSB");
    QT_CHECK(ql_fix_div(-1, 2 * QL_FIX_ONE) == -1, "-LSB/2 rounds away to -LSB");
    QT_CHECK(ql_fix_div(1, -2 * QL_FIX_ONE) == -1, "LSB/-2 rounds away to -LSB");
    report("div edges", &s, 0.5);
    qt_end();

    qt_case("div: rounding ties (a*2^16/b = odd/2) round away from zero");
    stat_init(&s);
    for (i = 0; i < qt_scaled(200000); i++) {
        /* b = 2^(jj+1) u, a = 2^(jj-16) u o with u, o odd: a*2^16/b = o/2. */
        unsigned jj = 16 + qt_u32(&r) % 14u;
        uint32_t umax = (uint32_t)(0x7FFFFFFFu >> (jj + 1));
        uint32_t u = (qt_u32(&r) % (umax + 1u)) | 1u;
        uint64_t au = ((uint64_t)u) << (jj - 16);
        uint64_t omax = 0x7FFFFFFFull / au;
        uint64_t o;
        int32_t a, b;
        if (u > umax || omax < 1)
            continue;
        o = (qt_next(&r) % omax) | 1u;
        a = (int32_t)(au * o);
        b = (int32_t)((uint64_t)u << (jj + 1));
        if (qt_u32(&r) & 1u)
            a = -a;
        if (qt_u32(&r) & 1u)
            b = -b;
        check_div(&s, a, b);
    }
    report("div ties", &s, 0.5);
    qt_end();

    qt_case("div: saturation edges (|a/b| around 2^15 -+ 2^-17)");
    stat_init(&s);
    for (i = 0; i < qt_scaled(200000); i++) {
        uint32_t num = qt_u32(&r), bits = 1u + qt_u32(&r) % 16u;
        uint64_t ub = 1u + num % (1u << bits);
        int side;
        for (side = 0; side < 2; side++) {
            /* Smallest |a| with |a| 2^17 >= (2^32 -+ 1) |b|. */
            uint64_t lim = (side ? ((uint64_t)1 << 32) + 1u : ((uint64_t)1 << 32) - 1u) * ub;
            uint64_t a0 = (lim + (1u << 17) - 1u) >> 17;
            int64_t d;
            for (d = -1; d <= 1; d++) {
                int64_t a = (int64_t)a0 + d;
                if (a > INT32_MAX)
                    continue;
                check_div(&s, (int32_t)a, (int32_t)ub);
                check_div(&s, (int32_t)-a, (int32_t)ub);
                check_div(&s, (int32_t)a, -(int32_t)ub);
                check_div(&s, (int32_t)-a, -(int32_t)ub);
            }
        }
    }
    report("div saturation edges", &s, 0.5);
    qt_end();

    qt_case("div: random, magnitudes over all exponents");
    stat_init(&s);
    for (i = 0; i < n; i++) {
        ql_fix b = rnd_fix(&r), a = rnd_fix(&r);
        check_div(&s, a, b);
    }
    report("div", &s, 0.5);
    qt_end();
}

/* ---------------------------------------------------------------- sqrt */

static void check_sqrt(stat_t *s, int32_t a)
{
    ql_fix got = ql_fix_sqrt(a), want = ql_ref_sqrt(a);
    s->cases++;
    s->unary = 1;
    if (a <= 0)
        s->sat++;
    if (a > 0) {
        long double e = ql_ref_sqrt_err(a, got);
        if (e > s->maxerr) {
            s->maxerr = e;
            s->wa = a;
        }
    }
    QT_CHECK(got == want, "ql_fix_sqrt(%ld) = %ld, want %ld", (long)a, (long)got, (long)want);
}

static void test_sqrt(void)
{
    unsigned i;
    int32_t a;
    stat_t s;
    qt_rng r = {SEED ^ 3};
    uint64_t n = qt_scaled(10000000);

    qt_case("sqrt: edges, a <= 0 -> 0, perfect squares, rounding boundaries");
    stat_init(&s);
    for (i = 0; i < n_edges; i++) {
        int k;
        for (k = -1; k <= 1; k++) {
            int64_t v = (int64_t)edges[i] + k;
            if (v >= INT32_MIN && v <= INT32_MAX)
                check_sqrt(&s, (int32_t)v);
        }
    }
    QT_CHECK(ql_fix_sqrt(0) == 0, "sqrt(0)");
    QT_CHECK(ql_fix_sqrt(-1) == 0, "sqrt(-LSB) = 0");
    QT_CHECK(ql_fix_sqrt(INT32_MIN) == 0, "sqrt(MIN) = 0");
    QT_CHECK(ql_fix_sqrt(QL_FIX_ONE) == QL_FIX_ONE, "sqrt(1)");
    QT_CHECK(ql_fix_sqrt(4 * QL_FIX_ONE) == 2 * QL_FIX_ONE, "sqrt(4)");
    QT_CHECK(ql_fix_sqrt(1) == 256, "sqrt(LSB) = 2^-8");
    /* Around (g + 1/2)^2 = g^2 + g + 1/4 in units of 2^-32, i.e. a ~ (g^2 + g) / 2^16. */
    for (i = 0; i < qt_scaled(300000); i++) {
        uint64_t g = 1u + qt_next(&r) % 11863283u; /* sqrt(2^47) */
        int64_t a0 = (int64_t)((g * g + g) >> 16);
        int64_t d;
        for (d = -1; d <= 1; d++)
            if (a0 + d >= 0 && a0 + d <= INT32_MAX)
                check_sqrt(&s, (int32_t)(a0 + d));
        a0 = (int64_t)((g * g) >> 16);
        for (d = -1; d <= 1; d++)
            if (a0 + d >= 0 && a0 + d <= INT32_MAX)
                check_sqrt(&s, (int32_t)(a0 + d));
    }
    report("sqrt edges", &s, 0.5);
    qt_end();

    qt_case("sqrt: exhaustive over [0, 2^20] and the top 2^20 values");
    stat_init(&s);
    for (a = 0; a <= (1 << 20); a++)
        check_sqrt(&s, a);
    for (a = INT32_MAX - (1 << 20); a < INT32_MAX; a++)
        check_sqrt(&s, a);
    check_sqrt(&s, INT32_MAX);
    report("sqrt small/top exhaustive", &s, 0.5);
    qt_end();

    qt_case("sqrt: random, magnitudes over all exponents");
    stat_init(&s);
    for (i = 0; i < n; i++)
        check_sqrt(&s, rnd_pos(&r));
    report("sqrt", &s, 0.5);
    qt_end();
}

/* --------------------------------------------------------------- rsqrt */

static void check_rsqrt(stat_t *s, int32_t a)
{
    ql_fix got = ql_fix_rsqrt(a);
    s->cases++;
    s->unary = 1;
    if (a <= 0) {
        s->sat++;
        QT_CHECK(got == QL_FIX_MAX, "ql_fix_rsqrt(%ld) = %ld, want QL_FIX_MAX", (long)a,
                 (long)got);
        return;
    }
    {
        long double e = ql_ref_rsqrt(a) - (long double)got;
        if (e < 0)
            e = -e;
        if (e > s->maxerr) {
            s->maxerr = e;
            s->wa = a;
        }
    }
    QT_CHECK(ql_ref_rsqrt_within1(a, got), "ql_fix_rsqrt(%ld) = %ld, exact %.4Lf (bound 1 LSB)",
             (long)a, (long)got, ql_ref_rsqrt(a));
}

static void test_rsqrt(void)
{
    unsigned i;
    int32_t a;
    stat_t s;
    qt_rng r = {SEED ^ 4};
    uint64_t n = qt_scaled(10000000);

    qt_case("rsqrt: edges, a <= 0 -> MAX, 1 LSB -> 256.0");
    stat_init(&s);
    for (i = 0; i < n_edges; i++) {
        int k;
        for (k = -1; k <= 1; k++) {
            int64_t v = (int64_t)edges[i] + k;
            if (v >= INT32_MIN && v <= INT32_MAX)
                check_rsqrt(&s, (int32_t)v);
        }
    }
    QT_CHECK(ql_fix_rsqrt(1) == 256 * QL_FIX_ONE, "rsqrt(LSB) = %ld, want 256.0",
             (long)ql_fix_rsqrt(1));
    QT_CHECK(ql_fix_rsqrt(0) == QL_FIX_MAX, "rsqrt(0) = MAX");
    QT_CHECK(ql_fix_rsqrt(INT32_MIN) == QL_FIX_MAX, "rsqrt(MIN) = MAX");
    report("rsqrt edges", &s, 1.0);
    qt_end();

    qt_case("rsqrt: exhaustive over [1, 2^20] and the top 2^20 values");
    stat_init(&s);
    for (a = 1; a <= (1 << 20); a++)
        check_rsqrt(&s, a);
    for (a = INT32_MAX - (1 << 20); a < INT32_MAX; a++)
        check_rsqrt(&s, a);
    check_rsqrt(&s, INT32_MAX);
    report("rsqrt small/top exhaustive", &s, 1.0);
    qt_end();

    qt_case("rsqrt: random, magnitudes over all exponents");
    stat_init(&s);
    for (i = 0; i < n; i++)
        check_rsqrt(&s, rnd_pos(&r));
    report("rsqrt", &s, 1.0);
    qt_end();
}

/* ---------------------------------------------------- the simple ones */

static int32_t ref_round(int32_t a)
{
    int64_t v = a;
    return (int32_t)(v >= 0 ? (v + 32768) / 65536 : -((-v + 32768) / 65536));
}

static void check_simple(int32_t a, int32_t b, int32_t c)
{
    int32_t lo = b < c ? b : c, hi = b < c ? c : b;
    int64_t wa = a;
    QT_CHECK(ql_fix_add(a, b) == sat64((int64_t)a + b), "add(%ld, %ld) = %ld", (long)a, (long)b,
             (long)ql_fix_add(a, b));
    QT_CHECK(ql_fix_sub(a, b) == sat64((int64_t)a - b), "sub(%ld, %ld) = %ld", (long)a, (long)b,
             (long)ql_fix_sub(a, b));
    QT_CHECK(ql_fix_abs(a) == sat64(wa < 0 ? -wa : wa), "abs(%ld) = %ld", (long)a,
             (long)ql_fix_abs(a));
    QT_CHECK(ql_fix_clamp(a, lo, hi) == (a < lo ? lo : a > hi ? hi : a),
             "clamp(%ld, %ld, %ld) = %ld", (long)a, (long)lo, (long)hi,
             (long)ql_fix_clamp(a, lo, hi));
    QT_CHECK(ql_fix_from_int(a) == sat64(wa * 65536), "from_int(%ld) = %ld", (long)a,
             (long)ql_fix_from_int(a));
    QT_CHECK(ql_fix_round(a) == ref_round(a), "round(%ld) = %ld, want %ld", (long)a,
             (long)ql_fix_round(a), (long)ref_round(a));
}

static void test_simple(void)
{
    unsigned i, j, k;
    qt_rng r = {SEED ^ 5};
    int32_t small;

    qt_case("add/sub/abs/clamp/from_int/round: edges, every small value, random");
    for (i = 0; i < n_edges; i++)
        for (j = 0; j < n_edges; j++)
            for (k = 0; k < n_edges; k += 7)
                check_simple(edges[i], edges[j], edges[k]);
    for (small = -70000; small <= 70000; small++)
        check_simple(small, small / 3, -small);
    for (i = 0; i < qt_scaled(2000000); i++) {
        ql_fix c = rnd_fix(&r), b = rnd_fix(&r), a = rnd_fix(&r);
        check_simple(a, b, c);
    }
    for (i = 0; i < qt_scaled(200000); i++) {
        ql_fix c = qt_range(&r, 0, QL_FIX_ONE), b = qt_range(&r, -QL_FIX_ONE, 0);
        ql_fix a = qt_range(&r, -QL_FIX_ONE, QL_FIX_ONE);
        check_simple(a, b, c);
    }
    QT_CHECK(ql_fix_round(QL_FIX_HALF) == 1, "round(0.5) = 1");
    QT_CHECK(ql_fix_round(-QL_FIX_HALF) == -1, "round(-0.5) = -1");
    QT_CHECK(ql_fix_round(QL_FIX_HALF - 1) == 0, "round(0.5 - LSB) = 0");
    QT_CHECK(ql_fix_round(INT32_MAX) == 32768, "round(MAX) = 32768");
    QT_CHECK(ql_fix_round(INT32_MIN) == -32768, "round(MIN) = -32768");
    QT_CHECK(ql_fix_abs(INT32_MIN) == QL_FIX_MAX, "abs(MIN) = MAX");
    QT_CHECK(ql_fix_from_int(32767) == 32767 * 65536, "from_int(32767)");
    QT_CHECK(ql_fix_from_int(32768) == QL_FIX_MAX, "from_int(32768) saturates");
    QT_CHECK(ql_fix_from_int(-32768) == INT32_MIN, "from_int(-32768) = MIN");
    QT_CHECK(ql_fix_from_int(-32769) == INT32_MIN, "from_int(-32769) saturates");
    {
        static const ql_fix consts[] = {QL_FIX_INT(3), QL_FIX_RATIO(1, 3), QL_FIX_RATIO(-1, 3),
                                        QL_FIX_RATIO(1, 2), QL_FIX_INT(-32768)};
        QT_CHECK(consts[0] == 3 * 65536 && consts[1] == 21845 && consts[2] == -21845 &&
                     consts[3] == 32768 && consts[4] == INT32_MIN,
                 "QL_FIX_INT / QL_FIX_RATIO constants");
    }
    qt_end();
}

static void test_config(void)
{
    const char *e = getenv("QL_EXPECT_WIDE_MUL");
    unsigned got = (ql_config() & QL_CONFIG_BIT_WIDE_MUL) ? 1u : 0u;
    qt_case("config: the build's QL_CONFIG_WIDE_MUL took effect");
    printf("ql_config() = 0x%x (wide mul %u), QL_EXPECT_WIDE_MUL=%s\n", ql_config(), got,
           e ? e : "(unset)");
    if (e && *e) {
        QT_CHECK((e[0] == '0' || e[0] == '1') && e[1] == 0,
                 "QL_EXPECT_WIDE_MUL must be 0 or 1, is '%s'", e);
        QT_CHECK(got == (unsigned)(e[0] - '0'), "wide mul is %u, expected %s", got, e);
    }
    qt_end();
}

int main(void)
{
    printf("test_fix: seed 0x%llx, scale factor QL_TEST_SCALE=%s\n", (unsigned long long)SEED,
           getenv("QL_TEST_SCALE") ? getenv("QL_TEST_SCALE") : "1");
    make_edges();
    test_config();
    test_mul();
    test_div();
    test_sqrt();
    test_rsqrt();
    test_simple();
    return qt_summary();
}
