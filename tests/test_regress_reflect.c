/*
 * tests/test_regress_reflect.c - ql_vec3_reflect outside unit vectors.
 *
 * Found by tests/test_contract.c (the qlight.h Saturation and Domains
 * sentences) while writing the fuzz targets.  vec.h: "For unit n and l ...
 * within 2 LSB; other inputs give a defined, saturated result"; qlight.h:
 * "A result that does not fit becomes QL_FIX_MAX or QL_FIX_MIN by the sign
 * of the exact result".  src/vec.c keeps N.L as Q2.30, which saturates for
 * |N.L| >= 2, and saturates 2 (N.L) n_i before subtracting l_i; so
 *   reflect((0,0,3), (0,0,1))          = (0,0,1)       exact (0,0,3)
 *   reflect((0,0,2), (0,0,2))          = (0,0,6)       exact (0,0,14)
 *   reflect((0,0,-16384), (0,0,16384)) = (0,0,-16384)  exact -2^43 + 2^14: QL_FIX_MIN
 * 2. (found by tests/fuzz/fuzz_fix after the fix of 1) Ties: src/vec.c rounds
 *    2 (N.L) n_i first and subtracts the integer l_i after, so an exact tie
 *    is rounded away from zero of 2 (N.L) n_i, not of R_i: reflect((1,0,0),
 *    (0.5,0,0)) = 2 * 0.5 LSB * 0.5 - 1 LSB = -0.5 LSB exactly -> -1 (ties
 *    away from zero, qlight.h "Rounding"), the library gives 0.  Within the
 *    0.5 LSB bound of vec.h, but not the tie rule.  Fix: round R_i's exact
 *    value (2 D n_i - l_i 2^32) once, e.g. fold l_i into the 96-bit sum
 *    before the rounding shift.
 * Expected values: R = 2 (N.L) N - L by hand, saturated.  The fix is the
 * core owner's: either form R exactly (then this test passes as written) or
 * state the clamping of N.L in vec.h (then change the expected values to
 * what the new sentence says).
 */
#include <stdio.h>
#include "qtest.h"
#include <qlight/qlight.h>

static ql_vec3 v3(ql_fix x, ql_fix y, ql_fix z)
{
    ql_vec3 v = { x, y, z };
    return v;
}

int main(void)
{
    qt_case("regress: reflect of a non-unit l with N.L >= 2 is the exact 2(N.L)N - L");
    {
        ql_vec3 r = ql_vec3_reflect(v3(0, 0, 3 * QL_FIX_ONE), v3(0, 0, QL_FIX_ONE));
        QT_CHECK(r.x == 0 && r.y == 0 && r.z == 3 * QL_FIX_ONE, "reflect((0,0,3), (0,0,1)).z = %f, want 3",
                 r.z / 65536.0);
        r = ql_vec3_reflect(v3(0, 0, 2 * QL_FIX_ONE), v3(0, 0, 2 * QL_FIX_ONE));
        QT_CHECK(r.z == 14 * QL_FIX_ONE, "reflect((0,0,2), (0,0,2)).z = %f, want 14", r.z / 65536.0);
    }
    qt_end();
    qt_case("regress: reflect saturates by the sign of the exact result");
    {
        ql_vec3 r = ql_vec3_reflect(v3(0, 0, -16384 * QL_FIX_ONE), v3(0, 0, 16384 * QL_FIX_ONE));
        QT_CHECK(r.z == QL_FIX_MIN, "reflect((0,0,-16384), (0,0,16384)).z = %d, want QL_FIX_MIN", r.z);
        r = ql_vec3_reflect(v3(0, 0, 16384 * QL_FIX_ONE - 1), v3(0, 0, 16384 * QL_FIX_ONE - 1));
        QT_CHECK(r.z == QL_FIX_MAX, "reflect(big, big).z = %d, want QL_FIX_MAX", r.z);
    }
    qt_end();
    qt_case("regress: reflect rounds exact ties of R (not of 2 (N.L) n) away from zero");
    {
        ql_vec3 r = ql_vec3_reflect(v3(1, 0, 0), v3(QL_FIX_HALF, 0, 0));
        QT_CHECK(r.x == -1 && r.y == 0 && r.z == 0, "reflect((1 LSB,0,0), (0.5,0,0)).x = %d, want -1 (-0.5 LSB, a tie)", r.x);
        r = ql_vec3_reflect(v3(-1, 0, 0), v3(QL_FIX_HALF, 0, 0));
        QT_CHECK(r.x == 1, "reflect((-1 LSB,0,0), (0.5,0,0)).x = %d, want 1", r.x);
        r = ql_vec3_reflect(v3(1073741823, 3408128, 0), v3(32768, 0, -370546199));
        QT_CHECK(r.x == -536870912, "fuzz case: x = %d, want -536870912 (exact -536870911.5)", r.x);
    }
    qt_end();
    return qt_summary();
}
