/*
 * tests/qtest.h - the test harness every qlight test binary uses.
 *
 * A binary runs named cases.  A case passes when none of its checks failed:
 *     qt_case("mul: edge table");
 *     QT_CHECK(got == want, "mul(%d, %d) = %d, want %d", a, b, got, want);
 *     qt_end();
 * main() returns qt_summary(), which prints "qtest: P passed, F failed" (the
 * line tests/run.sh adds up) and returns non-zero when anything failed.
 * Only the first few failures of a case are printed.
 *
 * qt_scaled(n) scales random-case counts by the environment variable
 * QL_TEST_SCALE (a factor, default 1; valgrind runs use e.g. 0.01).
 * Define QT_PRINTF before including to print through something else
 * (firmware builds use their semihosting printf).
 */
#ifndef QTEST_H
#define QTEST_H

#include <stdint.h>

#ifndef QT_PRINTF
#include <stdio.h>
#include <stdlib.h>
#define QT_PRINTF printf
#define QT_HAVE_GETENV 1
#else
#define QT_HAVE_GETENV 0
#endif

#define QT_MAX_SHOWN 8

static int qt_passed, qt_failed;
static int qt_case_fail;
static const char *qt_case_name;

static inline void qt_case(const char *name)
{
    qt_case_name = name;
    qt_case_fail = 0;
}

static inline void qt_end(void)
{
    if (qt_case_fail == 0) {
        qt_passed++;
        QT_PRINTF("ok   %s\n", qt_case_name);
    } else {
        qt_failed++;
        QT_PRINTF("FAIL %s (%d failed checks)\n", qt_case_name, qt_case_fail);
    }
    qt_case_name = 0;
}

/* Returns 1 when the check passed, so a loop may stop at the first failure. */
#define QT_CHECK(cond, ...)                                                   \
    ((cond) ? 1 : (qt_case_fail++ < QT_MAX_SHOWN                               \
                       ? (QT_PRINTF("  %s:%d: ", __FILE__, __LINE__),          \
                          QT_PRINTF(__VA_ARGS__), QT_PRINTF("\n"), 0)          \
                       : 0))

static inline int qt_summary(void)
{
    QT_PRINTF("qtest: %d passed, %d failed\n", qt_passed, qt_failed);
    return qt_failed ? 1 : 0;
}

static inline uint64_t qt_scaled(uint64_t n)
{
#if QT_HAVE_GETENV
    const char *s = getenv("QL_TEST_SCALE");
    if (s && *s) {
        double f = strtod(s, 0);
        if (f > 0) {
            double v = (double)n * f;
            return v < 1.0 ? 1 : (uint64_t)v;
        }
    }
#endif
    return n;
}

/* xorshift64*: a small, fast, seedable generator; every test states its seed. */
typedef struct { uint64_t s; } qt_rng;
static inline uint64_t qt_next(qt_rng *r)
{
    uint64_t x = r->s;
    x ^= x >> 12; x ^= x << 25; x ^= x >> 27;
    r->s = x;
    return x * 2685821657736338717ull;
}
static inline uint32_t qt_u32(qt_rng *r) { return (uint32_t)(qt_next(r) >> 32); }
/* Uniform in [lo, hi] for lo <= hi. */
static inline int32_t qt_range(qt_rng *r, int32_t lo, int32_t hi)
{
    uint64_t span = (uint64_t)((int64_t)hi - (int64_t)lo) + 1u;
    return (int32_t)((int64_t)lo + (int64_t)(qt_next(r) % span));
}

#endif /* QTEST_H */
