/*
 * tests/bench/bench_core.c - `make bench`: speed and accuracy of qlight's
 * core against libfixmath and against plain double code, in one run.
 *
 * For every operation it prints nanoseconds per call for the three sides,
 * the time ratios against qlight measured in the same run, and the largest
 * error of each side in LSB (2^-16) against a long double evaluation of
 * the exact value over the same inputs.  Nothing here asserts on time; the
 * figures are for the README.  Not part of `make test`.
 *
 * Timing.  Inputs come from arrays (so no call can be hoisted), each call's
 * result is added into an accumulator that ends in a volatile sink, every
 * side makes one out-of-line call per operation (qlight and libfixmath from
 * their static libraries, the double code through noinline functions), the
 * clock is clock_gettime(CLOCK_MONOTONIC), each case is warmed up, then
 * timed REPS times over >= SAMPLE_NS each and the median is reported.
 * The figures include the loop and call overhead, printed on its own line.
 *
 * libfixmath, as Debian 12 ships it (libfixmath-dev 0~20220222-3: header
 * <libfixmath/fix16.h>, static library liblibfixmath.a, so -llibfixmath):
 *  - Built with the upstream defaults: no FIXMATH_NO_ROUNDING (mul and div
 *    round to nearest), no FIXMATH_NO_OVERFLOW (overflow is reported),
 *    no FIXMATH_NO_64BIT, no FIXMATH_OPTIMIZE_8BIT.  We compare against it
 *    as shipped, with the same header defaults.
 *  - The archive is compiled without optimisation (its code keeps every
 *    local on the stack frame: see `objdump -d liblibfixmath.a`), so its
 *    times are those of an -O0 build against our -O2.  That is what a
 *    Debian user links; a vendored -O2 copy would be faster.
 *  - Overflow returns fix16_overflow, which is 0x80000000 == fix16_minimum:
 *    an in-band sentinel that is also a legal value, returned for positive
 *    overflow too (a product of two large positives comes back as -32768).
 *    fix16_div by 0 also returns fix16_minimum, whatever the sign.  qlight
 *    saturates by the sign of the exact result instead.  The inputs here
 *    stay in range, so the sentinel is never hit, except in the
 *    "normalize, any magnitude" row, where v.v overflows for |v| > 181 and
 *    underflows to 0 for tiny v: that row shows what the naive libfixmath
 *    normalize does over qlight's full domain.
 *  - fix16_sqrt of a negative value returns -sqrt(|x|) (qlight: 0); no
 *    negative inputs are timed.
 *  - libfixmath has no pow: x^n is square-and-multiply with fix16_mul
 *    (one to fourteen multiplies, each rounded, so errors grow with n).
 *  - fix16_add/fix16_sub are out-of-line calls with overflow checks in this
 *    build; the libfixmath normalize and shade use plain (wrapping,
 *    unsigned) adds instead, which is what a user with in-range data would
 *    write and keeps the comparison about mul/div/sqrt.
 *
 * Host figures say nothing definite about a Cortex-M0 (no FPU there, and
 * the library is built for it); they compare the three on this machine.
 */
#include <stdint.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <time.h>

#include <qlight/qlight.h>
#include <libfixmath/fix16.h>

#ifndef BENCH_CFLAGS
#define BENCH_CFLAGS "?"
#endif

#if defined(__clang__)
#define NOINLINE __attribute__((noinline))
#elif defined(__GNUC__)
#define NOINLINE __attribute__((noinline, noclone))
#else
#define NOINLINE
#endif

/* ------------------------------------------------------------ parameters */

enum {
    NS = 1 << 16,          /* inputs per scalar operation */
    NC = 1 << 13,          /* shading cases per shade row */
    REPS = 15,             /* timed samples per measurement (median) */
    WARMUP_NS = 20000000   /* warm-up per measurement */
};
#define SAMPLE_NS 4.0e6    /* minimum length of one timed sample */

static volatile uint64_t sink;

/* ------------------------------------------------------------ random */

static uint64_t rng_state = 0x9E3779B97F4A7C15u;

static uint64_t rng_u64(void)
{
    /* splitmix64 */
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

static uint32_t rng_u32(void) { return (uint32_t)(rng_u64() >> 32); }

/* Uniform integer in [lo, hi]. */
static int64_t rng_range(int64_t lo, int64_t hi)
{
    return lo + (int64_t)(rng_u64() % (uint64_t)(hi - lo + 1));
}

/* Uniform double in [lo, hi). */
static double rng_real(double lo, double hi)
{
    return lo + (hi - lo) * ((double)(rng_u64() >> 11) * 0x1p-53);
}

/* A magnitude with a uniformly chosen bit length in [1, bits]. */
static uint32_t rng_mag(int bits)
{
    int e = (int)rng_range(1, bits);
    uint32_t top = (uint32_t)1 << (e - 1);
    return top | (rng_u32() & (top - 1u));
}

static int32_t rng_signed_mag(int bits)
{
    uint32_t m = rng_mag(bits > 31 ? 31 : bits);
    return (rng_u32() & 1u) ? -(int32_t)m : (int32_t)m;
}

/* Real value -> nearest Q16.16 raw value (inputs only, in range). */
static int32_t to_q(double v)
{
    return (int32_t)lround(v * 65536.0);
}

/* ------------------------------------------------------------ clock */

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* A timed kernel: runs over its input arrays once, returns the accumulated
 * results; `n` is the number of calls it made. */
typedef struct {
    uint64_t (*run)(void);
    size_t n;
} kernel;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median nanoseconds per call of k. */
static double time_kernel(kernel k)
{
    double t0, samples[REPS];
    unsigned long passes = 1, p;
    int r;
    uint64_t acc = 0;

    /* Warm-up, and the number of passes that makes one sample long enough. */
    t0 = now_ns();
    do {
        acc += k.run();
    } while (now_ns() - t0 < WARMUP_NS);
    for (;;) {
        double t;
        t0 = now_ns();
        for (p = 0; p < passes; p++)
            acc += k.run();
        t = now_ns() - t0;
        if (t >= SAMPLE_NS)
            break;
        passes *= 2;
    }
    for (r = 0; r < REPS; r++) {
        t0 = now_ns();
        for (p = 0; p < passes; p++)
            acc += k.run();
        samples[r] = (now_ns() - t0) / ((double)passes * (double)k.n);
    }
    sink = acc;
    qsort(samples, REPS, sizeof samples[0], cmp_double);
    return samples[REPS / 2];
}

/* ------------------------------------------------------------ the three sides */

/* Plain double code: one noinline call per operation, like the libraries. */
NOINLINE static double d_mul(double a, double b) { return a * b; }
NOINLINE static double d_div(double a, double b) { return a / b; }
NOINLINE static double d_sqrt(double a) { return a > 0.0 ? sqrt(a) : 0.0; }
NOINLINE static double d_pow(double x, unsigned n)
{
    return pow(x < 0.0 ? 0.0 : x > 1.0 ? 1.0 : x, (double)n);
}

/* The empty call: the harness's own cost, included in every figure. */
NOINLINE static int32_t empty_call(int32_t a, int32_t b) { return a ^ b; }

/* libfixmath's x^n: square-and-multiply (libfixmath has no pow). */
NOINLINE static fix16_t fx_pow(fix16_t x, unsigned n)
{
    fix16_t r = fix16_one;
    if (x < 0)
        x = 0;
    if (x > fix16_one)
        x = fix16_one;
    while (n) {
        if (n & 1u)
            r = fix16_mul(r, x);
        n >>= 1;
        if (n)
            x = fix16_mul(x, x);
    }
    return r;
}

static fix16_t fx_add(fix16_t a, fix16_t b) { return (fix16_t)((uint32_t)a + (uint32_t)b); }
static fix16_t fx_sub(fix16_t a, fix16_t b) { return (fix16_t)((uint32_t)a - (uint32_t)b); }

#define BS_T fix16_t
#define BS_(name) name##_fx
#define BS_ADD(a, b) fx_add(a, b)
#define BS_SUB(a, b) fx_sub(a, b)
#define BS_MUL(a, b) fix16_mul(a, b)
#define BS_DIV(a, b) fix16_div(a, b)
#define BS_SQRT(a) fix16_sqrt(a)
#define BS_POW(x, n) fx_pow(x, n)
#define BS_ONE fix16_one
#define BS_ZERO 0
#include "bench_shade.h"

#define BS_T double
#define BS_(name) name##_d
#define BS_ADD(a, b) ((a) + (b))
#define BS_SUB(a, b) ((a) - (b))
#define BS_MUL(a, b) ((a) * (b))
#define BS_DIV(a, b) ((a) / (b))
#define BS_SQRT(a) sqrt(a)
#define BS_POW(x, n) pow(x, (double)(n))
#define BS_ONE 1.0
#define BS_ZERO 0.0
#include "bench_shade.h"

/* The exact side: long double (64-bit mantissa on x86). */
#define BS_T long double
#define BS_(name) name##_ld
#define BS_ADD(a, b) ((a) + (b))
#define BS_SUB(a, b) ((a) - (b))
#define BS_MUL(a, b) ((a) * (b))
#define BS_DIV(a, b) ((a) / (b))
#define BS_SQRT(a) sqrtl(a)
#define BS_POW(x, n) powl(x, (long double)(n))
#define BS_ONE 1.0L
#define BS_ZERO 0.0L
#include "bench_shade.h"

/* ------------------------------------------------------------ inputs */

static int32_t qa[NS], qb[NS];          /* scalar operands, Q16 raw */
static double da[NS], db[NS];           /* the same, as double */
static unsigned pn[NS];                 /* exponents for pow */
static ql_vec3 qv[NS];                  /* vectors for normalize */
static vec_d dv[NS];
static vec_fx fv[NS];

static double q2d(int32_t q) { return (double)q / 65536.0; }
static long double q2ld(int32_t q) { return (long double)q / 65536.0L; }

static void set_pairs(size_t i, int32_t a, int32_t b)
{
    qa[i] = a;
    qb[i] = b;
    da[i] = q2d(a);
    db[i] = q2d(b);
}

/* Products that fit: |a| < 2^ea, |b| < 2^eb, ea + eb <= 47. */
static void gen_mul(void)
{
    size_t i;
    for (i = 0; i < NS; i++) {
        int ea = (int)rng_range(1, 31);
        int eb = 47 - ea < 31 ? 47 - ea : 31;
        set_pairs(i, rng_signed_mag(ea), rng_signed_mag(eb));
    }
}

/* Quotients that fit: |a| < 2^ea, |b| >= 2^(eb-1), eb >= ea - 14. */
static void gen_div(void)
{
    size_t i;
    for (i = 0; i < NS; i++) {
        int ea = (int)rng_range(1, 31);
        int lo = ea - 14 < 1 ? 1 : ea - 14;
        int eb = (int)rng_range(lo, 31);
        int32_t b = (int32_t)((uint32_t)1 << (eb - 1) | (rng_u32() & (((uint32_t)1 << (eb - 1)) - 1u)));
        set_pairs(i, rng_signed_mag(ea), (rng_u32() & 1u) ? -b : b);
    }
}

/* Positive values spread over every bit length. */
static void gen_sqrt(void)
{
    size_t i;
    for (i = 0; i < NS; i++)
        set_pairs(i, (int32_t)rng_mag(31), 0);
}

/* x uniform over the 65537 values of [0, 1]; n fixed, or -1 for 0..255. */
static void gen_pow(int n)
{
    size_t i;
    for (i = 0; i < NS; i++) {
        set_pairs(i, (int32_t)rng_range(0, QL_FIX_ONE), 0);
        pn[i] = n < 0 ? (unsigned)rng_range(0, 255) : (unsigned)n;
    }
}

static void set_vec(size_t i, int32_t x, int32_t y, int32_t z)
{
    qv[i].x = x; qv[i].y = y; qv[i].z = z;
    fv[i].x = x; fv[i].y = y; fv[i].z = z;
    dv[i].x = q2d(x); dv[i].y = q2d(y); dv[i].z = q2d(z);
}

/* A random direction (uniform on the sphere) of length len. */
static void rng_dir(double len, double out[3])
{
    double x, y, z, l;
    do {
        x = rng_real(-1, 1);
        y = rng_real(-1, 1);
        z = rng_real(-1, 1);
        l = sqrt(x * x + y * y + z * z);
    } while (l > 1.0 || l < 1e-3);
    out[0] = x / l * len;
    out[1] = y / l * len;
    out[2] = z / l * len;
}

/* Vectors of length log-uniform in [0.05, 100]: normals and light
 * directions of the lighting domain. */
static void gen_norm_domain(void)
{
    size_t i;
    for (i = 0; i < NS; i++) {
        double v[3];
        rng_dir(0.05 * pow(2000.0, rng_real(0, 1)), v);
        set_vec(i, to_q(v[0]), to_q(v[1]), to_q(v[2]));
        if (!qv[i].x && !qv[i].y && !qv[i].z)
            set_vec(i, 1, 0, 0);
    }
}

/* Any magnitude: components with a shared random bit length 1..31 (from
 * one LSB up to the whole int32 range), random signs; never zero. */
static void gen_norm_any(void)
{
    size_t i;
    for (i = 0; i < NS; i++) {
        int e = (int)rng_range(1, 31);
        int32_t c[3];
        int k;
        for (k = 0; k < 3; k++) {
            uint32_t m = rng_u32() & (((uint32_t)1 << e) - 1u);
            if (m > 0x7FFFFFFFu)
                m = 0x7FFFFFFFu;
            c[k] = (rng_u32() & 1u) ? -(int32_t)m : (int32_t)m;
        }
        if (!c[0] && !c[1] && !c[2])
            c[rng_range(0, 2)] = 1;
        set_vec(i, c[0], c[1], c[2]);
    }
}

/* Shading cases in the test domain of light.h: coordinates in [-50, 50],
 * colours and k's in [0, 1], ambient in [0, 0.2], intensities in [0, 1.5],
 * attenuation off or c1 in [0, 2], c2 in [0, 0.5], c3 in [0, 0.1],
 * shininess 0..255, normals of length [0.05, 5], a local viewer.  Light 0
 * is a point light and the normal is turned to face it, so every case runs
 * the diffuse and specular path at least once; light 1 (when present) is
 * directional and faces either way. */
typedef struct {
    ql_scene    s;
    ql_light    l[2];
    ql_material m;
    ql_vec3     p, n;
} case_q;

static case_q cq[NC];
static case_d cd[NC];
static case_fx cf[NC];
static case_ld cl[NC];

static ql_vec3 qvec(const double v[3])
{
    ql_vec3 r;
    r.x = to_q(v[0]); r.y = to_q(v[1]); r.z = to_q(v[2]);
    return r;
}

static ql_rgb qrgb(double lo, double hi)
{
    ql_rgb c;
    c.r = to_q(rng_real(lo, hi));
    c.g = to_q(rng_real(lo, hi));
    c.b = to_q(rng_real(lo, hi));
    return c;
}

static void rng_point(double v[3])
{
    v[0] = rng_real(-50, 50);
    v[1] = rng_real(-50, 50);
    v[2] = rng_real(-50, 50);
}

/* Copy a qlight case to the other number types (the same Q16 inputs). */
#define CONVERT_CASE(dst, src, CV)                                          \
    do {                                                                    \
        unsigned j_;                                                        \
        memset(&(dst), 0, sizeof(dst));                                     \
        (dst).s.ia.r = CV((src).s.ambient.r);                               \
        (dst).s.ia.g = CV((src).s.ambient.g);                               \
        (dst).s.ia.b = CV((src).s.ambient.b);                               \
        (dst).s.count = (src).s.light_count;                                \
        (dst).s.viewer.x = CV((src).s.viewer.x);                            \
        (dst).s.viewer.y = CV((src).s.viewer.y);                            \
        (dst).s.viewer.z = CV((src).s.viewer.z);                            \
        (dst).s.local = (src).s.local_viewer;                               \
        (dst).s.blinn = (src).s.specular_model == QL_SPECULAR_BLINN;        \
        for (j_ = 0; j_ < (src).s.light_count; j_++) {                      \
            const ql_light *q_ = &(src).l[j_];                              \
            (dst).l[j_].directional = q_->type == QL_LIGHT_DIRECTIONAL;     \
            (dst).l[j_].pos.x = CV(q_->position.x);                         \
            (dst).l[j_].pos.y = CV(q_->position.y);                         \
            (dst).l[j_].pos.z = CV(q_->position.z);                         \
            (dst).l[j_].ip.r = CV(q_->intensity.r);                         \
            (dst).l[j_].ip.g = CV(q_->intensity.g);                         \
            (dst).l[j_].ip.b = CV(q_->intensity.b);                         \
            (dst).l[j_].c1 = CV(q_->c1);                                    \
            (dst).l[j_].c2 = CV(q_->c2);                                    \
            (dst).l[j_].c3 = CV(q_->c3);                                    \
        }                                                                   \
        (dst).s.lights = (dst).l;                                           \
        (dst).m.od.r = CV((src).m.diffuse.r);                               \
        (dst).m.od.g = CV((src).m.diffuse.g);                               \
        (dst).m.od.b = CV((src).m.diffuse.b);                               \
        (dst).m.os.r = CV((src).m.specular.r);                              \
        (dst).m.os.g = CV((src).m.specular.g);                              \
        (dst).m.os.b = CV((src).m.specular.b);                              \
        (dst).m.ka = CV((src).m.ka);                                        \
        (dst).m.kd = CV((src).m.kd);                                        \
        (dst).m.ks = CV((src).m.ks);                                        \
        (dst).m.n = (src).m.shininess;                                      \
        (dst).p.x = CV((src).p.x);                                          \
        (dst).p.y = CV((src).p.y);                                          \
        (dst).p.z = CV((src).p.z);                                          \
        (dst).n.x = CV((src).n.x);                                          \
        (dst).n.y = CV((src).n.y);                                          \
        (dst).n.z = CV((src).n.z);                                          \
    } while (0)

static int32_t same_q(int32_t q) { return q; }

static void gen_shade(unsigned nlights, ql_specular_model model)
{
    size_t i;
    for (i = 0; i < NC; i++) {
        case_q *c = &cq[i];
        double p[3], v[3], lp[3], nn[3], dl;
        unsigned k;

        memset(c, 0, sizeof *c);
        rng_point(p);
        rng_point(v);
        rng_point(lp);
        c->p = qvec(p);
        c->s.ambient = qrgb(0, 0.2);
        c->s.viewer = qvec(v);
        c->s.local_viewer = 1;
        c->s.specular_model = model;
        c->s.light_count = nlights;
        c->s.lights = c->l;
        for (k = 0; k < nlights; k++) {
            ql_light *l = &c->l[k];
            l->intensity = qrgb(0, 1.5);
            if (k == 0) {
                l->type = QL_LIGHT_POINT;
                l->position = qvec(lp);
                if (rng_u32() & 1u) {
                    l->c1 = to_q(rng_real(0, 2));
                    l->c2 = to_q(rng_real(0, 0.5));
                    l->c3 = to_q(rng_real(0, 0.1));
                }
            } else {
                double dir[3];
                rng_dir(rng_real(0.05, 5), dir);
                l->type = QL_LIGHT_DIRECTIONAL;
                l->position = qvec(dir);
            }
        }
        c->m.diffuse = qrgb(0, 1);
        c->m.specular = qrgb(0, 1);
        c->m.ka = to_q(rng_real(0, 1));
        c->m.kd = to_q(rng_real(0, 1));
        c->m.ks = to_q(rng_real(0, 1));
        c->m.shininess = (unsigned)rng_range(0, 255);
        rng_dir(rng_real(0.05, 5), nn);
        dl = nn[0] * (lp[0] - p[0]) + nn[1] * (lp[1] - p[1]) + nn[2] * (lp[2] - p[2]);
        if (dl < 0) {
            nn[0] = -nn[0]; nn[1] = -nn[1]; nn[2] = -nn[2];
        }
        c->n = qvec(nn);

        CONVERT_CASE(cd[i], *c, q2d);
        CONVERT_CASE(cf[i], *c, same_q);
        CONVERT_CASE(cl[i], *c, q2ld);
    }
}

/* Cases where the exact equation jumps nearby (the N.L > 0 gate within
 * 2^-9, L + V within 2^-9 of zero for Blinn) or a light or the viewer is
 * closer than 0.01: left out of the maximum error, as in the tests. */
static int near_jump(const case_ld *c)
{
    const long double eps = 1.0L / 512;
    long double len, vlen;
    vec_ld N = normalize_len_ld(c->n, &len);
    vec_ld V = normalize_len_ld(vsub_ld(c->s.viewer, c->p), &vlen);
    unsigned i;

    if (vlen < 0.01L)
        return 1;
    for (i = 0; i < c->s.count; i++) {
        const light_ld *l = &c->l[i];
        long double d, hl;
        vec_ld L = normalize_len_ld(l->directional ? l->pos : vsub_ld(l->pos, c->p), &d);
        if (!l->directional && d < 0.01L)
            return 1;
        if (fabsl(dot_ld(N, L)) < eps)
            return 1;
        if (c->s.blinn) {
            (void)normalize_len_ld(vadd_ld(L, V), &hl);
            if (hl < eps)
                return 1;
        }
    }
    return 0;
}

/* ------------------------------------------------------------ kernels */

static uint64_t dbits(double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

static uint64_t k_empty(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NS; i++)
        acc += (uint32_t)empty_call(qa[i], qb[i]);
    return acc;
}

/* Kernels over (qa, qb) for the Q16 sides and (da, db) for double. */
#define KERNEL_Q2(name, call)                                               \
    static uint64_t name(void)                                              \
    {                                                                       \
        uint64_t acc = 0;                                                   \
        size_t i;                                                           \
        for (i = 0; i < NS; i++)                                            \
            acc += (uint32_t)call(qa[i], qb[i]);                            \
        return acc;                                                         \
    }
#define KERNEL_D2(name, call)                                               \
    static uint64_t name(void)                                              \
    {                                                                       \
        uint64_t acc = 0;                                                   \
        size_t i;                                                           \
        for (i = 0; i < NS; i++)                                            \
            acc += dbits(call(da[i], db[i]));                               \
        return acc;                                                         \
    }

KERNEL_Q2(k_mul_ql, ql_fix_mul)
KERNEL_Q2(k_mul_fx, fix16_mul)
KERNEL_D2(k_mul_d, d_mul)
KERNEL_Q2(k_div_ql, ql_fix_div)
KERNEL_Q2(k_div_fx, fix16_div)
KERNEL_D2(k_div_d, d_div)

static uint64_t k_sqrt_ql(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NS; i++)
        acc += (uint32_t)ql_fix_sqrt(qa[i]);
    return acc;
}

static uint64_t k_sqrt_fx(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NS; i++)
        acc += (uint32_t)fix16_sqrt(qa[i]);
    return acc;
}

static uint64_t k_sqrt_d(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NS; i++)
        acc += dbits(d_sqrt(da[i]));
    return acc;
}

static uint64_t k_pow_ql(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NS; i++)
        acc += (uint32_t)ql_spec_pow(qa[i], pn[i]);
    return acc;
}

static uint64_t k_pow_fx(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NS; i++)
        acc += (uint32_t)fx_pow(qa[i], pn[i]);
    return acc;
}

static uint64_t k_pow_d(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NS; i++)
        acc += dbits(d_pow(da[i], pn[i]));
    return acc;
}

static uint64_t k_norm_ql(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NS; i++) {
        ql_vec3 r = ql_vec3_normalize(qv[i]);
        acc += (uint32_t)r.x + (uint32_t)r.y + (uint32_t)r.z;
    }
    return acc;
}

static uint64_t k_norm_fx(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NS; i++) {
        vec_fx r = normalize_fx(fv[i]);
        acc += (uint32_t)r.x + (uint32_t)r.y + (uint32_t)r.z;
    }
    return acc;
}

static uint64_t k_norm_d(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NS; i++) {
        vec_d r = normalize_d(dv[i]);
        acc += dbits(r.x) + dbits(r.y) + dbits(r.z);
    }
    return acc;
}

static uint64_t k_shade_ql(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NC; i++) {
        const case_q *c = &cq[i];
        ql_rgb r = ql_shade(&c->s, &c->m, c->p, c->n);
        acc += (uint32_t)r.r + (uint32_t)r.g + (uint32_t)r.b;
    }
    return acc;
}

static uint64_t k_shade_fx(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NC; i++) {
        const case_fx *c = &cf[i];
        rgb_fx r = shade_fx(&c->s, &c->m, c->p, c->n);
        acc += (uint32_t)r.r + (uint32_t)r.g + (uint32_t)r.b;
    }
    return acc;
}

static uint64_t k_shade_d(void)
{
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < NC; i++) {
        const case_d *c = &cd[i];
        rgb_d r = shade_d(&c->s, &c->m, c->p, c->n);
        acc += dbits(r.r) + dbits(r.g) + dbits(r.b);
    }
    return acc;
}

/* ------------------------------------------------------------ accuracy */

/* Largest |result - exact| in LSB for each side; exact values in LSB. */
typedef struct {
    double q, fx, d;
    /* Shade rows only: at 8 bits (round(255 I)), the largest difference from
     * the exact value's 8 bits and the number of equal channels. */
    int has8, max8[3];
    long eq8[3], n8;
} errs;

static errs errs0(void)
{
    errs e;
    memset(&e, 0, sizeof e);
    return e;
}

static int to8(long double v)
{
    v = v < 0 ? 0 : v > 1 ? 1 : v;
    return (int)lroundl(v * 255.0L);
}

static void upd8(errs *e, int side, long double got, long double exact)
{
    int d = abs(to8(got) - to8(exact));
    if (d > e->max8[side])
        e->max8[side] = d;
    e->eq8[side] += d == 0;
}

static void upd(double *m, long double got_lsb, long double exact_lsb)
{
    long double e = fabsl(got_lsb - exact_lsb);
    if ((double)e > *m || e != e)
        *m = e != e ? HUGE_VAL : (double)e;
}

static errs acc_mul(void)
{
    errs e = errs0();
    size_t i;
    for (i = 0; i < NS; i++) {
        long double x = (long double)qa[i] * qb[i] / 65536.0L;
        upd(&e.q, ql_fix_mul(qa[i], qb[i]), x);
        upd(&e.fx, fix16_mul(qa[i], qb[i]), x);
        upd(&e.d, (long double)d_mul(da[i], db[i]) * 65536.0L, x);
    }
    return e;
}

static errs acc_div(void)
{
    errs e = errs0();
    size_t i;
    for (i = 0; i < NS; i++) {
        long double x = (long double)qa[i] * 65536.0L / qb[i];
        upd(&e.q, ql_fix_div(qa[i], qb[i]), x);
        upd(&e.fx, fix16_div(qa[i], qb[i]), x);
        upd(&e.d, (long double)d_div(da[i], db[i]) * 65536.0L, x);
    }
    return e;
}

static errs acc_sqrt(void)
{
    errs e = errs0();
    size_t i;
    for (i = 0; i < NS; i++) {
        long double x = sqrtl((long double)qa[i] * 65536.0L);
        upd(&e.q, ql_fix_sqrt(qa[i]), x);
        upd(&e.fx, fix16_sqrt(qa[i]), x);
        upd(&e.d, (long double)d_sqrt(da[i]) * 65536.0L, x);
    }
    return e;
}

static errs acc_pow(void)
{
    errs e = errs0();
    size_t i;
    for (i = 0; i < NS; i++) {
        long double x = powl(q2ld(qa[i]), (long double)pn[i]) * 65536.0L;
        upd(&e.q, ql_spec_pow(qa[i], pn[i]), x);
        upd(&e.fx, fx_pow(qa[i], pn[i]), x);
        upd(&e.d, (long double)d_pow(da[i], pn[i]) * 65536.0L, x);
    }
    return e;
}

static errs acc_norm(void)
{
    errs e = errs0();
    size_t i;
    for (i = 0; i < NS; i++) {
        long double x = qv[i].x, y = qv[i].y, z = qv[i].z;
        long double l = sqrtl(x * x + y * y + z * z);
        long double ex = x / l * 65536.0L, ey = y / l * 65536.0L, ez = z / l * 65536.0L;
        ql_vec3 r = ql_vec3_normalize(qv[i]);
        vec_fx f = normalize_fx(fv[i]);
        vec_d d = normalize_d(dv[i]);
        upd(&e.q, r.x, ex); upd(&e.q, r.y, ey); upd(&e.q, r.z, ez);
        upd(&e.fx, f.x, ex); upd(&e.fx, f.y, ey); upd(&e.fx, f.z, ez);
        upd(&e.d, (long double)d.x * 65536.0L, ex);
        upd(&e.d, (long double)d.y * 65536.0L, ey);
        upd(&e.d, (long double)d.z * 65536.0L, ez);
    }
    return e;
}

static unsigned shade_excluded;

static errs acc_shade(void)
{
    errs e = errs0();
    size_t i;
    e.has8 = 1;
    shade_excluded = 0;
    for (i = 0; i < NC; i++) {
        const case_q *c = &cq[i];
        rgb_ld x;
        ql_rgb r;
        rgb_fx f;
        rgb_d d;
        if (near_jump(&cl[i])) {
            shade_excluded++;
            continue;
        }
        x = shade_ld(&cl[i].s, &cl[i].m, cl[i].p, cl[i].n);
        x.r *= 65536.0L; x.g *= 65536.0L; x.b *= 65536.0L;
        r = ql_shade(&c->s, &c->m, c->p, c->n);
        f = shade_fx(&cf[i].s, &cf[i].m, cf[i].p, cf[i].n);
        d = shade_d(&cd[i].s, &cd[i].m, cd[i].p, cd[i].n);
        upd(&e.q, r.r, x.r); upd(&e.q, r.g, x.g); upd(&e.q, r.b, x.b);
        upd(&e.fx, f.r, x.r); upd(&e.fx, f.g, x.g); upd(&e.fx, f.b, x.b);
        upd(&e.d, (long double)d.r * 65536.0L, x.r);
        upd(&e.d, (long double)d.g * 65536.0L, x.g);
        upd(&e.d, (long double)d.b * 65536.0L, x.b);
        upd8(&e, 0, r.r / 65536.0L, x.r / 65536.0L);
        upd8(&e, 0, r.g / 65536.0L, x.g / 65536.0L);
        upd8(&e, 0, r.b / 65536.0L, x.b / 65536.0L);
        upd8(&e, 1, f.r / 65536.0L, x.r / 65536.0L);
        upd8(&e, 1, f.g / 65536.0L, x.g / 65536.0L);
        upd8(&e, 1, f.b / 65536.0L, x.b / 65536.0L);
        upd8(&e, 2, (long double)d.r, x.r / 65536.0L);
        upd8(&e, 2, (long double)d.g, x.g / 65536.0L);
        upd8(&e, 2, (long double)d.b, x.b / 65536.0L);
        e.n8 += 3;
    }
    return e;
}

/* ------------------------------------------------------------ rows */

typedef struct {
    char   name[48];
    double ns_q, ns_fx, ns_d;
    errs   err;
    char   note[64];
} row;

enum { MAX_ROWS = 24 };
static row rows[MAX_ROWS];
static int nrows;

static kernel kern(uint64_t (*run)(void), size_t n)
{
    kernel k;
    k.run = run;
    k.n = n;
    return k;
}

static void measure(const char *name, uint64_t (*q)(void), uint64_t (*fx)(void),
                    uint64_t (*d)(void), size_t n, errs (*acc)(void))
{
    row *r = &rows[nrows++];
    snprintf(r->name, sizeof r->name, "%s", name);
    r->err = acc();
    r->ns_q = time_kernel(kern(q, n));
    r->ns_fx = time_kernel(kern(fx, n));
    r->ns_d = time_kernel(kern(d, n));
    r->note[0] = '\0';
    fprintf(stderr, "  %-34s done\n", name);
}

static void fmt_err(char *buf, size_t size, double e)
{
    if (e == HUGE_VAL)
        snprintf(buf, size, "inf");
    else if (e >= 1e6)
        snprintf(buf, size, "%.1e", e);
    else if (e >= 1000.0)
        snprintf(buf, size, "%.0f", e);
    else if (e >= 0.01 || e == 0.0)
        snprintf(buf, size, "%.2f", e);
    else
        snprintf(buf, size, "%.1e", e);
}

static void print_tables(double overhead)
{
    static const char *const head[] = {
        "operation", "qlight ns", "libfixmath ns", "double ns",
        "libfixmath/qlight", "double/qlight",
        "qlight err", "libfixmath err", "double err"
    };
    enum { NCOL = 9 };
    char cell[MAX_ROWS][NCOL][48];
    int w[NCOL], i, k;

    for (i = 0; i < nrows; i++) {
        const row *r = &rows[i];
        memcpy(cell[i][0], r->name, sizeof r->name);
        snprintf(cell[i][1], 48, "%.1f", r->ns_q);
        snprintf(cell[i][2], 48, "%.1f", r->ns_fx);
        snprintf(cell[i][3], 48, "%.1f", r->ns_d);
        snprintf(cell[i][4], 48, "%.2f", r->ns_fx / r->ns_q);
        snprintf(cell[i][5], 48, "%.2f", r->ns_d / r->ns_q);
        fmt_err(cell[i][6], 48, r->err.q);
        fmt_err(cell[i][7], 48, r->err.fx);
        fmt_err(cell[i][8], 48, r->err.d);
    }
    for (k = 0; k < NCOL; k++) {
        w[k] = (int)strlen(head[k]);
        for (i = 0; i < nrows; i++)
            if ((int)strlen(cell[i][k]) > w[k])
                w[k] = (int)strlen(cell[i][k]);
    }

    printf("\nTime: ns per call (median of %d), ratios = time / qlight time (same run).\n", REPS);
    printf("Error: largest |result - exact| in LSB (2^-16) over the same inputs, exact = long double.\n");
    printf("Loop + call overhead (an empty out-of-line call): %.2f ns, included in every time.\n\n",
           overhead);
    for (k = 0; k < NCOL; k++)
        printf(k == 0 ? "%-*s" : "  %*s", w[k], head[k]);
    printf("\n");
    for (k = 0; k < NCOL; k++) {
        int j;
        printf(k == 0 ? "" : "  ");
        for (j = 0; j < w[k]; j++)
            putchar('-');
    }
    printf("\n");
    for (i = 0; i < nrows; i++) {
        for (k = 0; k < NCOL; k++)
            printf(k == 0 ? "%-*s" : "  %*s", w[k], cell[i][k]);
        printf("\n");
    }

    printf("\nMarkdown:\n\n|");
    for (k = 0; k < NCOL; k++)
        printf(" %s |", head[k]);
    printf("\n|");
    for (k = 0; k < NCOL; k++)
        printf(k == 0 ? "---|" : "---:|");
    printf("\n");
    for (i = 0; i < nrows; i++) {
        printf("|");
        for (k = 0; k < NCOL; k++)
            printf(" %s |", cell[i][k]);
        printf("\n");
    }
}

/* The shade rows at 8 bits, text and markdown. */
static void print_8bit(void)
{
    int i, k, md;
    printf("\nShade at 8 bits (round(255 I) against the exact value's): largest difference,\n"
           "and the share of channels that are equal, same cases as above.\n");
    for (md = 0; md < 2; md++) {
        printf(md ? "\n| operation | qlight | libfixmath | double |\n|---|---:|---:|---:|\n" : "\n");
        if (!md)
            printf("%-28s  %19s  %19s  %19s\n", "operation", "qlight", "libfixmath", "double");
        for (i = 0; i < nrows; i++) {
            const errs *e = &rows[i].err;
            if (!e->has8)
                continue;
            printf(md ? "| %s |" : "%-28s", rows[i].name);
            for (k = 0; k < 3; k++) {
                char c[32];
                snprintf(c, sizeof c, "%d (%.2f%% equal)", e->max8[k],
                         e->n8 ? 100.0 * (double)e->eq8[k] / (double)e->n8 : 0.0);
                printf(md ? " %s |" : "  %19s", c);
            }
            printf("\n");
        }
    }
}

static void print_machine(void)
{
    FILE *f = fopen("/proc/cpuinfo", "r");
    char line[256];
    const char *cpu = "unknown";
    static char model[256];
    if (f) {
        while (fgets(line, sizeof line, f)) {
            if (strncmp(line, "model name", 10) == 0) {
                char *c = strchr(line, ':');
                if (c) {
                    snprintf(model, sizeof model, "%s", c + 2);
                    model[strcspn(model, "\n")] = '\0';
                    cpu = model;
                }
                break;
            }
        }
        fclose(f);
    }
    printf("qlight %d.%d.%d bench: cpu %s; compiler %s; CFLAGS %s\n",
           QL_VERSION_MAJOR, QL_VERSION_MINOR, QL_VERSION_PATCH, cpu,
#ifdef __VERSION__
           __VERSION__,
#else
           "?",
#endif
           BENCH_CFLAGS);
    printf("libfixmath: Debian libfixmath-dev as shipped (-llibfixmath, built -O0, rounding on, overflow sentinel on)\n");
}

int main(void)
{
    static const int pow_n[] = { 2, 16, 64, 255 };
    double overhead;
    size_t t;

    print_machine();
    fprintf(stderr, "bench: measuring (a few seconds)...\n");

    gen_mul();
    overhead = time_kernel(kern(k_empty, NS));
    measure("mul", k_mul_ql, k_mul_fx, k_mul_d, NS, acc_mul);
    gen_div();
    measure("div", k_div_ql, k_div_fx, k_div_d, NS, acc_div);
    gen_sqrt();
    measure("sqrt", k_sqrt_ql, k_sqrt_fx, k_sqrt_d, NS, acc_sqrt);
    gen_norm_domain();
    measure("normalize, length 0.05..100", k_norm_ql, k_norm_fx, k_norm_d, NS, acc_norm);
    gen_norm_any();
    measure("normalize, any magnitude", k_norm_ql, k_norm_fx, k_norm_d, NS, acc_norm);
    for (t = 0; t < sizeof pow_n / sizeof pow_n[0]; t++) {
        char name[48];
        gen_pow(pow_n[t]);
        snprintf(name, sizeof name, "pow, n = %d", pow_n[t]);
        measure(name, k_pow_ql, k_pow_fx, k_pow_d, NS, acc_pow);
    }
    gen_pow(-1);
    measure("pow, n in 0..255", k_pow_ql, k_pow_fx, k_pow_d, NS, acc_pow);
    {
        static const struct { unsigned nl; ql_specular_model m; const char *name; } sh[] = {
            { 1, QL_SPECULAR_PHONG, "shade, 1 point light, Phong" },
            { 1, QL_SPECULAR_BLINN, "shade, 1 point light, Blinn" },
            { 2, QL_SPECULAR_PHONG, "shade, 2 lights, Phong" },
            { 2, QL_SPECULAR_BLINN, "shade, 2 lights, Blinn" },
        };
        unsigned excl[4];
        for (t = 0; t < 4; t++) {
            gen_shade(sh[t].nl, sh[t].m);
            measure(sh[t].name, k_shade_ql, k_shade_fx, k_shade_d, NC, acc_shade);
            excl[t] = shade_excluded;
        }
        print_tables(overhead);
        print_8bit();
        printf("\nInputs: mul/div/sqrt/normalize/pow %d each, shade %d scenes per row.\n", NS, NC);
        printf("mul, div: operands of random bit length whose result fits; sqrt: positive, every bit length;\n");
        printf("normalize: random directions, |v| log-uniform in [0.05, 100], or components of a shared\n");
        printf("  random bit length 1..31 (1 LSB to the full int32 range); pow: x uniform in [0, 1].\n");
        printf("shade: the test domain of light.h, local viewer, light 0 a point light facing the normal\n");
        printf("  (attenuation on for half), light 1 directional; cases within 2^-9 of the N.L gate or of\n");
        printf("  L + V = 0, or with the viewer or light closer than 0.01, are left out of the error:");
        for (t = 0; t < 4; t++)
            printf(" %u", excl[t]);
        printf(" of %d.\n", NC);
        printf("libfixmath pow is square-and-multiply with fix16_mul; its normalize is v / fix16_sqrt(v.v).\n");
    }
    return 0;
}
