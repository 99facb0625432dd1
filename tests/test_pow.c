/*
 * tests/test_pow.c - ql_spec_pow, exhaustively.
 *
 * Every one of the 65537 Q16 values of x in [0, 1] and every n in 0..255:
 * |ql_spec_pow(x, n) - 65536 x^n| <= 16 LSB, with x^n in long double (a
 * running product, cross-checked against powl).  Plus the defined results:
 * x^0 = 1 (0^0 included), x clamped to [0, 1], n clamped to QL_SHININESS_MAX.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "qtest.h"
#include <qlight/qlight.h>
#include "ref/ref.h"

#define BOUND 16.0L
#define NMAX 255u

static long double maxerr_n[NMAX + 1];
static int32_t worstx_n[NMAX + 1];

static void test_exhaustive(void)
{
    int32_t xi, wx = 0;
    unsigned n, wn = 0;
    long double maxerr = 0, refcheck = 0;

    qt_case("spec_pow: every x in [0, 1] (65537) times every n in 0..255, <= 16 LSB");
    for (xi = 0; xi <= QL_FIX_ONE; xi++) {
        const long double x = (long double)xi / 65536.0L;
        long double p = 1.0L, p255 = 0; /* x^n */
        for (n = 0; n <= NMAX; n++) {
            if (n == NMAX)
                p255 = p;
            ql_fix got = ql_spec_pow(xi, n);
            long double e = fabsl((long double)got - 65536.0L * p);
            if (e > maxerr_n[n]) {
                maxerr_n[n] = e;
                worstx_n[n] = xi;
            }
            if (e > maxerr) {
                maxerr = e;
                wx = xi;
                wn = n;
            }
            if (!QT_CHECK(e <= BOUND, "ql_spec_pow(%ld, %u) = %ld, exact %.3Lf (error %.2Lf LSB)",
                          (long)xi, n, (long)got, 65536.0L * p, e))
                break;
            p *= x;
        }
        if (n > NMAX && ((xi & 63) == 0 || xi == QL_FIX_ONE)) {
            /* The running product against powl, in LSB. */
            long double d = fabsl(65536.0L * p255 - 65536.0L * ql_ref_pow(x, NMAX));
            if (d > refcheck)
                refcheck = d;
        }
    }
    printf("spec_pow: reference self-check, running product vs powl at n=255: %.3Le LSB\n",
           refcheck);
    QT_CHECK(refcheck < 1e-6L, "reference running product disagrees with powl");
    for (n = 0; n <= NMAX; n++) {
        if (n <= 4 || n == 8 || n == 16 || n == 32 || n == 64 || n == 100 || n == 128 ||
            n == 200 || n == 254 || n == 255)
            printf("spec_pow n=%3u: max error %6.3Lf LSB (bound 16) at x=%ld (%.6f)\n", n,
                   maxerr_n[n], (long)worstx_n[n], ql_ref_d(worstx_n[n]));
    }
    printf("spec_pow overall: max error %.3Lf LSB (bound 16) at x=%ld, n=%u; %u x %u cases\n",
           maxerr, (long)wx, wn, 65537u, NMAX + 1u);
    QT_CHECK(maxerr <= BOUND, "max error %.3Lf > 16", maxerr);
    qt_end();

    /* Informational: at the worst x, the error along n (and beyond 255 if
     * QL_SHININESS_MAX is larger).  Printed, not asserted. */
    {
        const long double x = (long double)wx / 65536.0L;
        printf("spec_pow at the worst x=%ld: error by n:", (long)wx);
        for (n = 0; n <= QL_SHININESS_MAX; n += (QL_SHININESS_MAX + 1u) / 16u) {
            long double e = fabsl((long double)ql_spec_pow(wx, n) - 65536.0L * ql_ref_pow(x, n));
            printf(" %u:%.2Lf", n, e);
        }
        printf(" %u:%.2Lf\n", QL_SHININESS_MAX,
               fabsl((long double)ql_spec_pow(wx, QL_SHININESS_MAX) -
                     65536.0L * ql_ref_pow(x, QL_SHININESS_MAX)));
#if QL_SHININESS_MAX > 255
        {
            long double m = 0;
            int32_t xj;
            for (n = 256; n <= QL_SHININESS_MAX; n++)
                for (xj = 0; xj <= QL_FIX_ONE; xj += 3) {
                    long double e = fabsl((long double)ql_spec_pow(xj, n) -
                                          65536.0L * ql_ref_pow((long double)xj / 65536.0L, n));
                    if (e > m) m = e;
                }
            printf("spec_pow n in 256..%u (every 3rd x): max error %.3Lf LSB (not asserted)\n",
                   QL_SHININESS_MAX, m);
        }
#else
        printf("spec_pow: QL_SHININESS_MAX = %u, nothing beyond n = 255 to measure\n",
               QL_SHININESS_MAX);
#endif
    }
}

static void test_defined(void)
{
    static const int32_t below[] = {-1, -2, -QL_FIX_ONE, -0x12345678, INT32_MIN};
    static const int32_t above[] = {QL_FIX_ONE + 1, 2 * QL_FIX_ONE, 0x12345678, INT32_MAX};
    static const unsigned bign[] = {QL_SHININESS_MAX + 1u, 1000u, 65536u, 0x7FFFFFFFu,
                                    0xFFFFFFFFu};
    unsigned i, n;
    int32_t xi;

    qt_case("spec_pow: x^0 = 1 (0^0 = 1), clamping of x and n");
    QT_CHECK(ql_spec_pow(0, 0) == QL_FIX_ONE, "0^0 = %ld, want 1", (long)ql_spec_pow(0, 0));
    for (xi = 0; xi <= QL_FIX_ONE; xi++)
        if (!QT_CHECK(ql_spec_pow(xi, 0) == QL_FIX_ONE, "x^0 at x=%ld is %ld", (long)xi,
                      (long)ql_spec_pow(xi, 0)))
            break;
    for (n = 0; n <= NMAX; n++) {
        ql_fix at0 = ql_spec_pow(0, n), at1 = ql_spec_pow(QL_FIX_ONE, n);
        for (i = 0; i < sizeof below / sizeof below[0]; i++)
            QT_CHECK(ql_spec_pow(below[i], n) == at0, "x=%ld < 0 must act as 0 (n=%u)",
                     (long)below[i], n);
        for (i = 0; i < sizeof above / sizeof above[0]; i++)
            QT_CHECK(ql_spec_pow(above[i], n) == at1, "x=%ld > 1 must act as 1 (n=%u)",
                     (long)above[i], n);
    }
    for (xi = 0; xi <= QL_FIX_ONE; xi += 7)
        for (i = 0; i < sizeof bign / sizeof bign[0]; i++)
            if (!QT_CHECK(ql_spec_pow(xi, bign[i]) == ql_spec_pow(xi, QL_SHININESS_MAX),
                          "n=%u must act as QL_SHININESS_MAX (x=%ld)", bign[i], (long)xi))
                break;
    qt_end();
}

int main(void)
{
    printf("test_pow: exhaustive (no random numbers), QL_SHININESS_MAX = %u\n", QL_SHININESS_MAX);
    test_exhaustive();
    test_defined();
    return qt_summary();
}
