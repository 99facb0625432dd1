/*
 * tests/test_regress_shade.c - inputs that crashed tests/fuzz/fuzz_shade,
 * replayed through the fuzz target's own checks (tests/fuzz/fuzz_shade.c is
 * compiled in; a failed invariant aborts, which fails this test).
 *
 * 1. fuzz_shade-attenuation-div0: a point light with large attenuation
 *    coefficients; a working-tree build of 08:49 UTC divided by zero in
 *    ql__divfrac (src/ql_internal.h:172, UBSan "division by zero") from the
 *    attenuation term of ql_shade.  The attenuation was rewritten since
 *    (7975a64, 466d718); this keeps the input in the suite.
 * 2. fast-channel-clamp: colours and k's in [1, 2) (the fast channel path
 *    takes factors below 2) with a light of intensity below 1: ql_shade
 *    clamped a Od + b Os to 2 before multiplying by Ip, so kd = Od = 1.9,
 *    Ip = 0.25, N.L = 1 gave 0.5 instead of 1.9 * 1.9 * 0.25 = 0.9025.
 */
#include "fuzz/fuzz_shade.c"
#include "qtest.h"
#include <math.h>
#include <string.h>

static const uint8_t crash_attenuation_div0[] = {
  0x2b, 0x09, 0xdd, 0xdd, 0xdd, 0x19, 0x09, 0x09, 0x09, 0x09, 0x09, 0x09,
  0x09, 0x09, 0x09, 0xbd, 0xe3, 0xbd, 0xe3, 0x71, 0x71, 0x71, 0xff, 0x71,
  0x65, 0x65, 0x65, 0x65, 0x65, 0x65, 0x65, 0x65, 0x65, 0x65, 0x65, 0x65,
  0x65, 0x65, 0x7a, 0x65, 0x71, 0x65, 0x65, 0x65, 0x65, 0x65, 0x65, 0x65,
  0x65, 0x65, 0x71, 0x71, 0x71, 0x71, 0x01, 0x09, 0x09, 0x09, 0x01, 0x00,
  0x02, 0x00, 0x00, 0x09, 0x09, 0x09, 0x52, 0xa3, 0x00, 0x00, 0x4e, 0x4e,
  0x4e, 0x4e, 0x4e, 0x00, 0x4e, 0x4e, 0x4e, 0x4e, 0x4e, 0x4e, 0x49, 0x4e,
  0x4e, 0x4e, 0x4e, 0x4e, 0x96, 0x96, 0x9d, 0x31, 0x6a, 0x00, 0x00, 0x2d,
  0x00, 0x71, 0x71, 0x71
};

static void fast_channel_clamp(void)
{
    static const double k[] = { 1.9, 1.5, 1.99 }, ip[] = { 0.25, 0.5, 0.75, 0.999 };
    unsigned i, j;
    qt_case("regress: fast channel path, kd = Od in [1, 2), Ip < 1 (no clamp before the Ip product)");
    for (i = 0; i < sizeof k / sizeof k[0]; i++)
        for (j = 0; j < sizeof ip / sizeof ip[0]; j++) {
            ql_light lt;
            ql_material m;
            ql_scene sc;
            ql_vec3 p = { 0, 0, 0 }, n = { 0, 0, QL_FIX_ONE };
            ql_rgb c;
            double want;
            memset(&lt, 0, sizeof lt);
            memset(&m, 0, sizeof m);
            memset(&sc, 0, sizeof sc);
            lt.type = QL_LIGHT_DIRECTIONAL;
            lt.position.z = QL_FIX_ONE; /* N.L = 1 */
            lt.intensity.r = lt.intensity.g = lt.intensity.b = (ql_fix)(ip[j] * 65536.0 + 0.5);
            m.kd = m.diffuse.r = m.diffuse.g = m.diffuse.b = (ql_fix)(k[i] * 65536.0 + 0.5);
            sc.lights = &lt;
            sc.light_count = 1;
            sc.viewer.z = QL_FIX_ONE;
            c = ql_shade(&sc, &m, p, n);
            /* the exact value of the equation for these Q16 inputs, clamped to 1 */
            want = (m.kd / 65536.0) * (m.diffuse.r / 65536.0) * (lt.intensity.r / 65536.0);
            if (want > 1.0)
                want = 1.0;
            QT_CHECK(fabs(c.r - 65536.0 * want) <= 2.0 && c.r == c.g && c.g == c.b,
                     "k = Od = %g, Ip = %g: got %.6f, want %.6f", k[i], ip[j], c.r / 65536.0, want);
        }
    qt_end();
}

int main(void)
{
    qt_case("regress: fuzz_shade input 'attenuation-div0' (ql_shade attenuation with huge c's) passes every invariant");
    QT_CHECK(LLVMFuzzerTestOneInput(crash_attenuation_div0, sizeof crash_attenuation_div0) == 0, "target returned non-zero");
    qt_end();
    fast_channel_clamp();
    return qt_summary();
}
