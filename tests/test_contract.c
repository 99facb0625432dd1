/*
 * tests/test_contract.c - one check per sentence of the headers' contract
 * blocks (qlight.h, config.h, fix.h, vec.h, pow.h, light.h, trig.h, mat.h,
 * raster.h, frame.h, mesh.h, draw.h, panel.h).  Each case is named after the header and the sentence it
 * checks (quoted, shortened).  Expected values come from the sentence
 * itself or from hand arithmetic, never from the code under test.
 * Sentences that a C test cannot check (documentation promises, include
 * discipline) are checked by tests/fuzz/check-contract-syms.sh or listed as
 * untested in the robustness note.
 * Under the sanitizer builds (make test, make test-sanitize-gcc) the edge
 * sweeps also prove "no overflow": UBSan aborts on any signed overflow.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <qlight/qlight.h>
#include "qtest.h"

#if defined(__has_include)
#if __has_include(<qlight/trig.h>)
#include <qlight/trig.h>
#define HAVE_TRIG 1
#endif
#if __has_include(<qlight/raster.h>) && __has_include(<qlight/frame.h>)
#include <qlight/raster.h>
#include <qlight/frame.h>
#define HAVE_RASTER 1
#endif
#if __has_include(<qlight/mat.h>)
#include <qlight/mat.h>
#define HAVE_MAT 1
#endif
#if __has_include(<qlight/mesh.h>) && __has_include(<qlight/draw.h>) && defined(HAVE_RASTER) && defined(HAVE_MAT)
#include <qlight/mesh.h>
#include <qlight/draw.h>
#define HAVE_DRAW 1
#endif
#if __has_include(<qlight/panel.h>) && __has_include("panel_emu.h")
#include <qlight/panel.h>
#include "panel_emu.h"
#define HAVE_PANEL 1
#endif
#endif
#ifndef HAVE_TRIG
#define HAVE_TRIG 0
#endif
#ifndef HAVE_PANEL
#define HAVE_PANEL 0
#endif
#ifndef HAVE_RASTER
#define HAVE_RASTER 0
#endif
#ifndef HAVE_MAT
#define HAVE_MAT 0
#endif
#ifndef HAVE_DRAW
#define HAVE_DRAW 0
#endif

static const int32_t edges[] = {
    0, 1, -1, 2, -2, 32767, 32768, -32768, 65535, 65536, -65536, 65537, 0x7FFF0000,
    -0x7FFF0000, 0x40000000, -0x40000000, INT32_MAX, INT32_MIN, INT32_MAX - 1, INT32_MIN + 1,
    0x00FFFFFF, 0x01000000, 46341, 2965821, -2965821,
};
#define NE ((int)(sizeof edges / sizeof edges[0]))

static int rgb_eq(ql_rgb a, ql_rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
static int rgb_in01(ql_rgb c)
{
    return c.r >= 0 && c.r <= QL_FIX_ONE && c.g >= 0 && c.g <= QL_FIX_ONE && c.b >= 0 &&
           c.b <= QL_FIX_ONE;
}
static ql_vec3 v3(ql_fix x, ql_fix y, ql_fix z)
{
    ql_vec3 v = { x, y, z };
    return v;
}
static ql_rgb rgb(ql_fix r, ql_fix g, ql_fix b)
{
    ql_rgb c = { r, g, b };
    return c;
}
static double d(ql_fix a) { return a / 65536.0; }
#define F(x) ((ql_fix)lround((x) * 65536.0))

/* ------------------------------------------------------------ qlight.h */
static void contract_qlight(void)
{
    qt_case("qlight.h Numbers: 'ql_fix is Q16.16 in an int32_t: range [-32768, 32768 - 2^-16], one LSB = 2^-16'");
    (void)QT_CHECK(sizeof(ql_fix) == 4 && (ql_fix)-1 < 0, "ql_fix is not a signed 32-bit type");
    (void)QT_CHECK(QL_FIX_ONE == 65536 && QL_FIX_MAX == INT32_MAX && QL_FIX_MIN == INT32_MIN, "constants");
    QT_CHECK(ql_fix_from_int(-32768) == QL_FIX_MIN, "-32768 -> %d", ql_fix_from_int(-32768));
    QT_CHECK(d(QL_FIX_MAX) == 32768.0 - 1.0 / 65536.0, "max = %.17g", d(QL_FIX_MAX));
    QT_CHECK(ql_fix_mul(1, QL_FIX_ONE) == 1, "one LSB times 1.0");
    qt_end();

    qt_case("qlight.h Numbers: 'ql_angle is a binary angle, 65536 units per turn; every int32 value is valid and wraps'");
#if HAVE_TRIG
    {
        (void)QT_CHECK(sizeof(ql_angle) == 4, "ql_angle size");
        qt_rng r = { 0x5EED0001u };
        for (int i = 0; i < 20000; i++) {
            int32_t a = (int32_t)qt_u32(&r);
            int32_t b = (int32_t)((uint32_t)a + 65536u * (qt_u32(&r) & 0xFFFFu));
            if (!QT_CHECK(ql_sin(a) == ql_sin(b) && ql_cos(a) == ql_cos(b),
                          "sin/cos(%d) != sin/cos(%d) (same angle mod 65536)", a, b))
                break;
        }
        QT_CHECK(ql_sin(INT32_MIN) == ql_sin(0) && ql_cos(INT32_MAX) == ql_cos(65535),
                 "extreme angles do not wrap");
        QT_CHECK(ql_sin(16384) == QL_FIX_ONE && ql_sin(-16384) == -QL_FIX_ONE && ql_cos(0) == QL_FIX_ONE,
                 "quarter turn is 16384 units");
    }
#else
    (void)QT_CHECK(0, "qlight/trig.h missing: ql_angle has no function to check");
#endif
    qt_end();

    qt_case("qlight.h Rounding: 'to nearest, ties away from zero, once, from the exact intermediate'");
    /* 1 LSB * 0.5 = 0.5 LSB exactly: a tie. */
    QT_CHECK(ql_fix_mul(1, QL_FIX_HALF) == 1 && ql_fix_mul(-1, QL_FIX_HALF) == -1, "mul tie");
    QT_CHECK(ql_fix_mul(3, QL_FIX_HALF) == 2 && ql_fix_mul(-3, QL_FIX_HALF) == -2, "mul 1.5 LSB");
    QT_CHECK(ql_fix_div(1, 2 * QL_FIX_ONE) == 1 && ql_fix_div(-1, 2 * QL_FIX_ONE) == -1, "div tie");
    QT_CHECK(ql_fix_round(QL_FIX_HALF) == 1 && ql_fix_round(-QL_FIX_HALF) == -1, "round tie");
    /* once: (1,1,1).(0.5,0.5,0.5) = 1.5 LSB -> 2 (three roundings would give 3) */
    QT_CHECK(ql_vec3_dot(v3(1, 1, 1), v3(QL_FIX_HALF, QL_FIX_HALF, QL_FIX_HALF)) == 2, "dot rounds once");
    /* exact intermediate: 3 LSB * 21845 LSB = 65535 / 2^16 = 0.99998 LSB -> 1 (a truncated
     * or pre-shifted product gives 0); (2^31 - 1) LSB * 1 LSB = 32767.99998 LSB -> 32768 */
    QT_CHECK(ql_fix_mul(3, 21845) == 1 && ql_fix_mul(-3, 21845) == -1, "mul(3, 21845) = %d", ql_fix_mul(3, 21845));
    QT_CHECK(ql_fix_mul(QL_FIX_MAX, 1) == 32768, "mul(max, 1) = %d", ql_fix_mul(QL_FIX_MAX, 1));
    qt_end();

    qt_case("qlight.h Saturation: 'No arithmetic in qlight overflows' (edge sweep of every scalar and vector function)");
    {
        int bad = 0;
        for (int i = 0; i < NE; i++)
            for (int j = 0; j < NE; j++) {
                ql_fix a = edges[i], b = edges[j];
                int64_t s = (int64_t)a + b, t = (int64_t)a - b;
                bad += ql_fix_add(a, b) != (s > INT32_MAX ? INT32_MAX : s < INT32_MIN ? INT32_MIN : s);
                bad += ql_fix_sub(a, b) != (t > INT32_MAX ? INT32_MAX : t < INT32_MIN ? INT32_MIN : t);
                ql_fix m = ql_fix_mul(a, b), q = ql_fix_div(a, b);
                double em = d(a) * d(b), eq = b ? d(a) / d(b) : 0;
                bad += em > 32768.0 ? m != QL_FIX_MAX : em < -32768.0 ? m != QL_FIX_MIN : fabs(d(m) - em) > 1.0 / 65536;
                if (b)
                    bad += eq >= 32768.0 ? q != QL_FIX_MAX : eq < -32768.0 ? q != QL_FIX_MIN : fabs(d(q) - eq) > 1.0 / 65536;
                ql_vec3 va = v3(a, b, a), vb = v3(b, b, a);
                (void)ql_vec3_dot(va, vb); (void)ql_vec3_cross(va, vb); (void)ql_vec3_normalize(va);
                (void)ql_vec3_length(va); (void)ql_vec3_reflect(va, vb); (void)ql_vec3_scale(va, b);
                (void)ql_spec_pow(a, (unsigned)b);
                (void)ql_fix_sqrt(a); (void)ql_fix_rsqrt(a); (void)ql_fix_round(a);
            }
        QT_CHECK(bad == 0, "%d results wrapped instead of saturating", bad);
    }
    qt_end();

    qt_case("qlight.h Saturation: 'a result that does not fit becomes QL_FIX_MAX or QL_FIX_MIN by the sign of the exact result'");
    QT_CHECK(ql_fix_mul(QL_FIX_MAX, QL_FIX_MAX) == QL_FIX_MAX, "max*max");
    QT_CHECK(ql_fix_mul(QL_FIX_MIN, QL_FIX_MIN) == QL_FIX_MAX, "min*min");
    QT_CHECK(ql_fix_mul(QL_FIX_MAX, QL_FIX_MIN) == QL_FIX_MIN, "max*min");
    QT_CHECK(ql_fix_mul(QL_FIX_MIN, -QL_FIX_ONE) == QL_FIX_MAX, "min * -1 = +32768 does not fit");
    QT_CHECK(ql_fix_div(QL_FIX_MIN, -QL_FIX_ONE) == QL_FIX_MAX, "min / -1");
    QT_CHECK(ql_fix_div(QL_FIX_ONE, 1) == QL_FIX_MAX && ql_fix_div(-QL_FIX_ONE, 1) == QL_FIX_MIN, "1 / LSB");
    QT_CHECK(ql_fix_add(QL_FIX_MAX, 1) == QL_FIX_MAX && ql_fix_sub(QL_FIX_MIN, 1) == QL_FIX_MIN, "add/sub");
    QT_CHECK(ql_fix_abs(QL_FIX_MIN) == QL_FIX_MAX, "|min|");
    QT_CHECK(ql_vec3_dot(v3(QL_FIX_MIN, QL_FIX_MIN, 0), v3(QL_FIX_MAX, QL_FIX_MAX, 0)) == QL_FIX_MIN, "dot");
    qt_end();

    qt_case("qlight.h Saturation: 'Division by zero saturates by the sign of the dividend (0/0 = 0)'");
    QT_CHECK(ql_fix_div(1, 0) == QL_FIX_MAX && ql_fix_div(QL_FIX_MAX, 0) == QL_FIX_MAX, "+/0");
    QT_CHECK(ql_fix_div(-1, 0) == QL_FIX_MIN && ql_fix_div(QL_FIX_MIN, 0) == QL_FIX_MIN, "-/0");
    QT_CHECK(ql_fix_div(0, 0) == 0, "0/0");
    qt_end();

    qt_case("qlight.h Saturation: 'sqrt of a non-positive value is 0; rsqrt of it is QL_FIX_MAX'");
    for (int i = 0; i < NE; i++)
        if (edges[i] <= 0)
            QT_CHECK(ql_fix_sqrt(edges[i]) == 0 && ql_fix_rsqrt(edges[i]) == QL_FIX_MAX, "a = %d", edges[i]);
    qt_end();

    qt_case("qlight.h Domains: 'Every function accepts every value of its argument types' (edges: defined, repeatable results)");
    {
        int bad = 0;
        for (int i = 0; i < NE; i++)
            for (int j = 0; j < NE; j++) {
                ql_fix a = edges[i], b = edges[j];
                ql_vec3 va = v3(a, b, b), vb = v3(b, a, -1);
                bad += ql_fix_mul(a, b) != ql_fix_mul(a, b);
                bad += ql_fix_div(a, b) != ql_fix_div(a, b);
                ql_vec3 n1 = ql_vec3_normalize(va), n2 = ql_vec3_normalize(va);
                bad += memcmp(&n1, &n2, sizeof n1) != 0;
                ql_fix p = ql_spec_pow(a, (unsigned)b);
                bad += p < 0 || p > QL_FIX_ONE;
                ql_fix s = ql_fix_sqrt(a), rs = ql_fix_rsqrt(a);
                bad += s < 0 || rs <= 0;
                ql_vec3 r = ql_vec3_reflect(va, vb);
                ql_vec3 r2 = ql_vec3_reflect(va, vb);
                bad += memcmp(&r, &r2, sizeof r) != 0;
            }
        QT_CHECK(bad == 0, "%d results not defined/repeatable", bad);
    }
    qt_end();

    qt_case("qlight.h Domains: 'outside a working domain (reflect, ql_spec_pow, light.h): clamping or saturation'");
    QT_CHECK(ql_spec_pow(-5 * QL_FIX_ONE, 3) == ql_spec_pow(0, 3) && ql_spec_pow(QL_FIX_MIN, 7) == 0,
             "pow below 0 not clamped");
    QT_CHECK(ql_spec_pow(3 * QL_FIX_ONE, 200) == QL_FIX_ONE && ql_spec_pow(QL_FIX_MAX, 9) == QL_FIX_ONE,
             "pow above 1 not clamped to 1^n = 1");
    {
        /* reflect of l = (0,0,-big) about n = (0,0,big): 2 (N.L) N - L, huge: saturates */
        ql_vec3 r = ql_vec3_reflect(v3(0, 0, -0x40000000), v3(0, 0, 0x40000000));
        QT_CHECK(r.z == QL_FIX_MIN && r.x == 0 && r.y == 0, "reflect did not saturate: z = %d", r.z);
        ql_vec3 r2 = ql_vec3_reflect(v3(0, 0, 0x40000000), v3(0, 0, 0x40000000));
        QT_CHECK(r2.z == QL_FIX_MAX, "reflect did not saturate: z = %d", r2.z);
    }
    qt_end();

    qt_case("qlight.h Memory: 'qlight never allocates and keeps no mutable state' (same call, same result, interleaved)");
    {
        ql_light lt[1];
        memset(lt, 0, sizeof lt);
        lt[0].type = QL_LIGHT_POINT;
        lt[0].position = v3(F(2), F(3), F(4));
        lt[0].intensity = rgb(F(1), F(1), F(1));
        ql_scene sc;
        memset(&sc, 0, sizeof sc);
        sc.lights = lt;
        sc.light_count = 1;
        sc.viewer = v3(0, 0, F(5));
        sc.local_viewer = 1;
        ql_material m;
        memset(&m, 0, sizeof m);
        m.diffuse = rgb(F(0.8), F(0.5), F(0.2));
        m.specular = rgb(F(1), F(1), F(1));
        m.kd = F(0.7);
        m.ks = F(0.5);
        m.shininess = 40;
        ql_rgb first = ql_shade(&sc, &m, v3(0, 0, 0), v3(0, F(0.3), F(1)));
        ql_material m2 = m;
        m2.shininess = 3;
        (void)ql_shade(&sc, &m2, v3(F(1), 0, 0), v3(F(1), 0, 0));
        (void)ql_spec_pow(F(0.3), 200);
        (void)ql_vec3_normalize(v3(5, 7, 9));
        QT_CHECK(rgb_eq(first, ql_shade(&sc, &m, v3(0, 0, 0), v3(0, F(0.3), F(1)))),
                 "result changed after other calls: hidden state");
    }
    qt_end();

    qt_case("qlight.h Memory: 'pointer arguments may be NULL where stated' (ql_shade: scene, material, lights)");
    {
        ql_scene sc;
        memset(&sc, 0, sizeof sc);
        sc.ambient = rgb(F(1), F(1), F(1));
        sc.light_count = 5; /* lights NULL */
        ql_material m;
        memset(&m, 0, sizeof m);
        m.ka = F(1);
        m.diffuse = rgb(F(0.5), F(0.25), F(1));
        ql_rgb c = ql_shade(&sc, &m, v3(0, 0, 0), v3(0, 0, F(1)));
        QT_CHECK(c.r == F(0.5) && c.g == F(0.25) && c.b == F(1), "NULL lights: (%d, %d, %d)", c.r, c.g, c.b);
        c = ql_shade(NULL, &m, v3(0, 0, 0), v3(0, 0, F(1)));
        QT_CHECK(c.r == 0 && c.g == 0 && c.b == 0, "NULL scene");
        c = ql_shade(&sc, NULL, v3(0, 0, 0), v3(0, 0, F(1)));
        QT_CHECK(c.r == 0 && c.g == 0 && c.b == 0, "NULL material");
    }
    qt_end();

    qt_case("qlight.h ABI: 'initialise them with = {0} ... zero is always their neutral value'");
    {
        ql_scene sc = { 0 };
        ql_material m = { 0 };
        ql_rgb c = ql_shade(&sc, &m, v3(F(1), F(2), F(3)), v3(0, 0, F(1)));
        QT_CHECK(c.r == 0 && c.g == 0 && c.b == 0, "zero scene and material are not black");
        /* a zero light (point, at the origin, no intensity) adds nothing */
        ql_light lt = { 0 };
        sc.lights = &lt;
        sc.light_count = 1;
        sc.ambient = rgb(F(0.5), F(0.5), F(0.5));
        m.ka = F(1);
        m.kd = F(1);
        m.diffuse = rgb(F(1), F(1), F(1));
        c = ql_shade(&sc, &m, v3(F(1), 0, 0), v3(F(-1), 0, 0));
        QT_CHECK(c.r == F(0.5) && c.g == F(0.5) && c.b == F(0.5), "zero light not neutral: %d", c.r);
    }
    qt_end();
}

/* ------------------------------------------------------------ config.h */
static void contract_config(void)
{
    qt_case("config.h: 'ql_config() reports the options the library was actually compiled with'");
    {
        /* This file sees the default; the main and sanitizer builds compile
         * the library with the same default (no QL_DEFS). */
        unsigned want = QL_CONFIG_WIDE_MUL ? QL_CONFIG_BIT_WIDE_MUL : 0u;
        const char *e = getenv("QL_EXPECT_WIDE_MUL");
        if (e && *e)
            want = (e[0] == '1') ? QL_CONFIG_BIT_WIDE_MUL : 0u;
        QT_CHECK((ql_config() & QL_CONFIG_BIT_WIDE_MUL) == want, "ql_config() = %#x, want %#x", ql_config(), want);
    }
    qt_end();
}

/* ------------------------------------------------------------ fix.h */
static void contract_fix(void)
{
    qt_case("fix.h: 'ties away from zero (so f(-a, b) == -f(a, b))' (mul, div, where nothing saturates)");
    {
        qt_rng r = { 0xC0117AC7u };
        int bad = 0;
        for (uint64_t i = 0; i < qt_scaled(200000); i++) {
            ql_fix a = (ql_fix)qt_u32(&r), b = (ql_fix)qt_u32(&r);
            if ((i & 3) == 0) a >>= (qt_u32(&r) & 31);
            if ((i & 3) == 1) b >>= (qt_u32(&r) & 31);
            if (a == QL_FIX_MIN)
                continue;
            ql_fix m = ql_fix_mul(a, b), mn = ql_fix_mul(-a, b);
            if (m != QL_FIX_MAX && m != QL_FIX_MIN && mn != QL_FIX_MAX && mn != QL_FIX_MIN)
                bad += mn != -m;
            if (b != 0) {
                ql_fix q = ql_fix_div(a, b), qn = ql_fix_div(-a, b);
                if (q != QL_FIX_MAX && q != QL_FIX_MIN && qn != QL_FIX_MAX && qn != QL_FIX_MIN)
                    bad += qn != -q;
            }
            ql_fix ro = ql_fix_round(a), rn = ql_fix_round(-a);
            bad += rn != -ro;
        }
        QT_CHECK(bad == 0, "%d asymmetric results", bad);
    }
    qt_end();

    qt_case("fix.h: 'Every function here is total: any pair of int32 inputs gives a defined result'");
    {
        int bad = 0;
        for (int i = 0; i < NE; i++)
            for (int j = 0; j < NE; j++) {
                ql_fix a = edges[i], b = edges[j];
                ql_fix lo = a < b ? a : b, hi = a < b ? b : a;
                for (int k = 0; k < NE; k++) {
                    ql_fix c = ql_fix_clamp(edges[k], lo, hi);
                    bad += c < lo || c > hi || (edges[k] >= lo && edges[k] <= hi && c != edges[k]);
                }
                bad += ql_fix_from_int(a) != (a > 32767 ? QL_FIX_MAX : a < -32768 ? QL_FIX_MIN : a * 65536);
            }
        QT_CHECK(bad == 0, "%d wrong results among clamp/from_int", bad);
        QT_CHECK(ql_fix_round(QL_FIX_MAX) == 32768 && ql_fix_round(QL_FIX_MIN) == -32768, "round edges");
    }
    qt_end();

    qt_case("fix.h: rsqrt 'The largest result, for a = 1 LSB, is 256.0'");
    QT_CHECK(ql_fix_rsqrt(1) == 256 * QL_FIX_ONE, "rsqrt(1 LSB) = %d", ql_fix_rsqrt(1));
    {
        int bad = 0;
        for (int i = 0; i < NE; i++) bad += ql_fix_rsqrt(edges[i]) > 256 * QL_FIX_ONE && edges[i] > 0;
        QT_CHECK(bad == 0, "rsqrt above 256");
    }
    qt_end();

    qt_case("fix.h: QL_FIX_INT / QL_FIX_RATIO 'constant, rounded to nearest'");
    {
        enum { k1 = QL_FIX_INT(-3), k2 = QL_FIX_RATIO(1, 3), k3 = QL_FIX_RATIO(-1, 3), k4 = QL_FIX_RATIO(1, 131072) };
        (void)QT_CHECK(k1 == -196608 && k2 == 21845 && k3 == -21845 && k4 == 1, "%d %d %d %d", k1, k2, k3, k4);
    }
    qt_end();
}

/* ------------------------------------------------------------ vec.h */
static void contract_vec(void)
{
    qt_case("vec.h: 'Products are formed exactly and rounded once at the end'");
    /* cross: y*z' - z*y' with each product 0.5 LSB: exact 1 - 0.5 = 0.5 LSB -> 1 (ties away),
     * rounding each product first would give 1 - 1 = 0 */
    {
        ql_vec3 c = ql_vec3_cross(v3(0, 2, 1), v3(0, QL_FIX_HALF, QL_FIX_HALF));
        QT_CHECK(c.x == 1, "cross.x = %d, want 1 (2*0.5 - 1*0.5 = 0.5 LSB)", c.x);
        QT_CHECK(ql_vec3_dot(v3(1, 1, -1), v3(QL_FIX_HALF, QL_FIX_HALF, QL_FIX_HALF)) == 1, "dot 0.5 LSB");
    }
    qt_end();

    qt_case("vec.h: 'results saturate per component'");
    {
        ql_vec3 s = ql_vec3_scale(v3(QL_FIX_MAX, QL_FIX_ONE, QL_FIX_MIN), 2 * QL_FIX_ONE);
        QT_CHECK(s.x == QL_FIX_MAX && s.y == 2 * QL_FIX_ONE && s.z == QL_FIX_MIN, "scale (%d, %d, %d)", s.x, s.y, s.z);
        ql_vec3 a = ql_vec3_add(v3(QL_FIX_MAX, 1, QL_FIX_MIN), v3(1, 1, -1));
        QT_CHECK(a.x == QL_FIX_MAX && a.y == 2 && a.z == QL_FIX_MIN, "add");
        ql_vec3 c = ql_vec3_cross(v3(QL_FIX_MAX, 0, 0), v3(0, QL_FIX_MAX, 0));
        QT_CHECK(c.x == 0 && c.y == 0 && c.z == QL_FIX_MAX, "cross (%d, %d, %d)", c.x, c.y, c.z);
        QT_CHECK(ql_vec3_length(v3(QL_FIX_MAX, QL_FIX_MAX, QL_FIX_MAX)) == QL_FIX_MAX, "length saturates");
        QT_CHECK(ql_vec3_length(v3(QL_FIX_MIN, 0, 0)) == QL_FIX_MAX, "length(min) saturates");
    }
    qt_end();

    qt_case("vec.h: normalize 'Any non-zero v over the whole int32 range, from one LSB up ... Zero gives zero'");
    {
        ql_vec3 n = ql_vec3_normalize(v3(0, 0, 0));
        QT_CHECK(n.x == 0 && n.y == 0 && n.z == 0, "zero");
        n = ql_vec3_normalize(v3(1, 0, 0));
        QT_CHECK(n.x == QL_FIX_ONE && n.y == 0 && n.z == 0, "1 LSB: (%d, %d, %d)", n.x, n.y, n.z);
        n = ql_vec3_normalize(v3(0, QL_FIX_MIN, 0));
        QT_CHECK(n.x == 0 && n.y == -QL_FIX_ONE && n.z == 0, "min: (%d, %d, %d)", n.x, n.y, n.z);
        n = ql_vec3_normalize(v3(QL_FIX_MIN, QL_FIX_MIN, QL_FIX_MIN));
        int want = -(int)lround(65536.0 / sqrt(3.0));
        QT_CHECK(abs(n.x - want) <= 1 && n.x == n.y && n.y == n.z, "(min,min,min): %d, want %d", n.x, want);
        n = ql_vec3_normalize(v3(3, -4, 0)); /* (0.6, -0.8, 0) */
        QT_CHECK(abs(n.x - 39322) <= 1 && abs(n.y + 52429) <= 1 && n.z == 0, "3-4-5: (%d, %d)", n.x, n.y);
    }
    qt_end();
}

/* ------------------------------------------------------------ pow.h */
static void contract_pow(void)
{
    qt_case("pow.h: 'x is clamped to [0, 1] first'");
    {
        int bad = 0;
        for (unsigned n = 0; n <= 300; n += 7) {
            bad += ql_spec_pow(-1, n) != ql_spec_pow(0, n) || ql_spec_pow(QL_FIX_MIN, n) != ql_spec_pow(0, n);
            bad += ql_spec_pow(QL_FIX_ONE + 1, n) != ql_spec_pow(QL_FIX_ONE, n) ||
                   ql_spec_pow(QL_FIX_MAX, n) != ql_spec_pow(QL_FIX_ONE, n);
        }
        QT_CHECK(bad == 0, "%d unclamped", bad);
        QT_CHECK(ql_spec_pow(QL_FIX_ONE, 255) == QL_FIX_ONE && ql_spec_pow(0, 1) == 0, "1^255, 0^1");
    }
    qt_end();

    qt_case("pow.h: 'n > QL_SHININESS_MAX is treated as QL_SHININESS_MAX' (and QL_SHININESS_MAX >= 255)");
    {
        (void)QT_CHECK(QL_SHININESS_MAX >= 255u, "QL_SHININESS_MAX = %u", QL_SHININESS_MAX);
        int bad = 0;
        static const unsigned big[] = { QL_SHININESS_MAX + 1u, 1000u, 65536u, 0x80000000u, 0xFFFFFFFFu };
        for (int x = 0; x <= QL_FIX_ONE; x += 257)
            for (unsigned k = 0; k < sizeof big / sizeof big[0]; k++)
                bad += ql_spec_pow(x, big[k]) != ql_spec_pow(x, QL_SHININESS_MAX);
        QT_CHECK(bad == 0, "%d differ", bad);
    }
    qt_end();

    qt_case("pow.h: '0^0 = 1 (x^0 = 1)'");
    {
        int bad = 0;
        for (int i = 0; i < NE; i++) bad += ql_spec_pow(edges[i], 0) != QL_FIX_ONE;
        QT_CHECK(ql_spec_pow(0, 0) == QL_FIX_ONE && bad == 0, "x^0 != 1 for %d edges", bad);
    }
    qt_end();
}

/* ------------------------------------------------------------ light.h */
typedef struct {
    ql_light lt[4];
    ql_scene sc;
    ql_material m;
} rig;

/* One light, white material, kd = 1, ks = 0, no ambient: result = f_att Ip (N.L) Od. */
static void rig_init(rig *r, ql_light_type type, ql_vec3 pos)
{
    memset(r, 0, sizeof *r);
    r->lt[0].type = type;
    r->lt[0].position = pos;
    r->lt[0].intensity = rgb(F(1), F(1), F(1));
    r->sc.lights = r->lt;
    r->sc.light_count = 1;
    r->sc.viewer = v3(0, 0, F(1));
    r->m.diffuse = rgb(F(1), F(1), F(1));
    r->m.specular = rgb(F(1), F(1), F(1));
    r->m.kd = F(1);
    r->m.shininess = 10;
}

static ql_rgb rig_shade(rig *r, ql_vec3 point, ql_vec3 normal)
{
    return ql_shade(&r->sc, &r->m, point, normal);
}

static int near_(ql_fix got, double want, double tol_lsb)
{
    return fabs(got - want * 65536.0) <= tol_lsb;
}

static void contract_light(void)
{
    const ql_vec3 O = v3(0, 0, 0), Z = v3(0, 0, F(1));
    rig r;

    qt_case("light.h: 'I = Ia ka Od + sum f_att Ip [kd Od max(0, N.L) + ks Os S] clamped to [0, QL_FIX_ONE]'");
    rig_init(&r, QL_LIGHT_DIRECTIONAL, v3(0, F(0.6), F(0.8))); /* N.L = 0.8 */
    r.sc.ambient = rgb(F(0.5), F(0.5), F(0.5));
    r.m.ka = F(0.2);
    r.m.diffuse = rgb(F(0.5), F(0.25), F(0.125));
    r.lt[0].intensity = rgb(F(1), F(2), F(0.5));
    {
        ql_rgb c = rig_shade(&r, O, Z);
        /* r: 0.5*0.2*0.5 + 1*0.8*0.5 = 0.45; g: 0.025 + 2*0.8*0.25 = 0.425; b: 0.0125 + 0.5*0.8*0.125 = 0.0625 */
        QT_CHECK(near_(c.r, 0.45, 16) && near_(c.g, 0.425, 16) && near_(c.b, 0.0625, 16),
                 "(%f, %f, %f), want (0.45, 0.425, 0.0625)", d(c.r), d(c.g), d(c.b));
        r.lt[0].intensity = rgb(F(100), -F(100), F(3));
        c = rig_shade(&r, O, Z);
        QT_CHECK(c.r == QL_FIX_ONE && c.g == 0 && c.b <= QL_FIX_ONE, "not clamped: (%d, %d, %d)", c.r, c.g, c.b);
    }
    qt_end();

    qt_case("light.h: 'N = normalize(normal); a zero normal gives the ambient term only'");
    rig_init(&r, QL_LIGHT_DIRECTIONAL, v3(0, 0, F(1)));
    r.sc.ambient = rgb(F(0.25), F(0.25), F(0.25));
    r.m.ka = F(1);
    {
        ql_rgb c1 = rig_shade(&r, O, v3(0, 0, 7)), c2 = rig_shade(&r, O, v3(0, 0, F(3000)));
        QT_CHECK(abs(c1.r - c2.r) <= 1 && near_(c1.r, 1.0, 1), "normal length matters: %d vs %d", c1.r, c2.r);
        ql_rgb c0 = rig_shade(&r, O, v3(0, 0, 0));
        QT_CHECK(c0.r == F(0.25) && c0.g == F(0.25) && c0.b == F(0.25), "zero normal: %d", c0.r);
    }
    qt_end();

    qt_case("light.h: 'point and spot light: L = normalize(position - point), d = |position - point|, d == 0 drops the light'");
    rig_init(&r, QL_LIGHT_POINT, v3(F(3), F(4), F(0)));
    {
        /* point at the origin, normal (0.6, 0.8, 0): N.L = 1 */
        ql_rgb c = rig_shade(&r, O, v3(F(0.6), F(0.8), 0));
        QT_CHECK(near_(c.r, 1.0, 2), "N.L = 1: %f", d(c.r));
        c = rig_shade(&r, v3(F(1), F(1), F(0)), v3(F(1), 0, 0)); /* L = (2,3,0)/sqrt13 */
        QT_CHECK(near_(c.r, 2.0 / sqrt(13.0), 4), "offset point: %f, want %f", d(c.r), 2.0 / sqrt(13.0));
        r.sc.ambient = rgb(F(0.125), 0, 0);
        r.m.ka = F(1);
        c = rig_shade(&r, v3(F(3), F(4), 0), Z); /* at the light */
        QT_CHECK(c.r == F(0.125) && c.g == 0, "light at the point not dropped: %d", c.r);
        r.lt[0].type = QL_LIGHT_SPOT;
        r.lt[0].spot_direction = v3(0, 0, -F(1));
        r.lt[0].spot_cos_cutoff = -F(1);
        c = rig_shade(&r, v3(F(3), F(4), 0), Z);
        QT_CHECK(c.r == F(0.125) && c.g == 0, "spot at the point not dropped: %d", c.r);
    }
    qt_end();

    qt_case("light.h: 'directional light: L = normalize(position), f_att = 1 (a zero position drops the light)'");
    rig_init(&r, QL_LIGHT_DIRECTIONAL, v3(0, 0, F(1000)));
    {
        ql_rgb c0 = rig_shade(&r, v3(F(50), F(-50), F(3)), Z);
        r.lt[0].c1 = F(4);
        r.lt[0].c3 = F(4);
        ql_rgb c1 = rig_shade(&r, v3(F(50), F(-50), F(3)), Z);
        QT_CHECK(rgb_eq(c0, c1) && near_(c0.r, 1.0, 2), "attenuation applied to a directional light");
        r.lt[0].position = O;
        ql_rgb c2 = rig_shade(&r, O, Z);
        QT_CHECK(c2.r == 0 && c2.g == 0 && c2.b == 0, "zero direction not dropped");
    }
    qt_end();

    qt_case("light.h: 'f_att = min(1, 1 / (c1 + c2 d + c3 d^2)); c1 = c2 = c3 = 0 means 1; negative c's count as 0'");
    rig_init(&r, QL_LIGHT_POINT, v3(0, 0, F(2))); /* d = 2, N.L = 1 */
    {
        ql_rgb c = rig_shade(&r, O, Z);
        QT_CHECK(near_(c.r, 1.0, 2), "no attenuation: %f", d(c.r));
        r.lt[0].c3 = F(1); /* 1/4 */
        c = rig_shade(&r, O, Z);
        QT_CHECK(near_(c.r, 0.25, 2), "c3: %f, want 0.25", d(c.r));
        r.lt[0].c3 = 0;
        r.lt[0].c1 = F(1);
        r.lt[0].c2 = F(0.5); /* 1/(1 + 1) */
        c = rig_shade(&r, O, Z);
        QT_CHECK(near_(c.r, 0.5, 2), "c1 + c2 d: %f, want 0.5", d(c.r));
        r.lt[0].c1 = F(0.25);
        r.lt[0].c2 = 0; /* 1/0.25 = 4 -> min 1 */
        c = rig_shade(&r, O, Z);
        QT_CHECK(near_(c.r, 1.0, 2), "min(1, 4): %f", d(c.r));
        ql_rgb base = c;
        r.lt[0].c2 = -F(3);
        r.lt[0].c3 = QL_FIX_MIN;
        c = rig_shade(&r, O, Z);
        QT_CHECK(rgb_eq(c, base), "negative c's count: %d vs %d", c.r, base.r);
        r.lt[0].c1 = -F(1);
        r.lt[0].c2 = -1;
        r.lt[0].c3 = -F(2);
        c = rig_shade(&r, O, Z);
        QT_CHECK(near_(c.r, 1.0, 2), "all negative must mean no attenuation: %f", d(c.r));
    }
    qt_end();

    qt_case("light.h: spot 'f_att scaled by (-L.D)^spot_exponent where -L.D >= spot_cos_cutoff, 0 outside the cone'");
    rig_init(&r, QL_LIGHT_SPOT, v3(0, 0, F(4)));
    r.lt[0].spot_direction = v3(0, F(-3), F(-4)); /* towards the origin would be (0,0,-1); -L.D = 0.8 */
    r.lt[0].spot_cos_cutoff = F(0.7);
    r.lt[0].spot_exponent = 2;
    {
        ql_rgb c = rig_shade(&r, O, Z); /* N.L = 1, (0.8)^2 = 0.64 */
        QT_CHECK(near_(c.r, 0.64, 20), "inside the cone: %f, want 0.64", d(c.r));
        r.lt[0].spot_cos_cutoff = F(0.81);
        c = rig_shade(&r, O, Z);
        QT_CHECK(c.r == 0, "outside the cone: %f, want 0", d(c.r));
        r.lt[0].spot_cos_cutoff = F(0.7);
        r.lt[0].spot_exponent = 0;
        c = rig_shade(&r, O, Z);
        QT_CHECK(near_(c.r, 1.0, 4), "exponent 0: %f, want 1", d(c.r));
    }
    qt_end();

    qt_case("light.h: spot 'D = normalize(spot_direction); a zero spot_direction gives no light'");
    rig_init(&r, QL_LIGHT_SPOT, v3(0, 0, F(4)));
    r.lt[0].spot_cos_cutoff = QL_FIX_MIN;
    {
        ql_rgb c = rig_shade(&r, O, Z);
        QT_CHECK(c.r == 0 && c.g == 0 && c.b == 0, "zero direction lit: %d", c.r);
        r.lt[0].spot_direction = v3(0, 0, -3); /* any length */
        ql_rgb c1 = rig_shade(&r, O, Z);
        r.lt[0].spot_direction = v3(0, 0, -F(30000));
        ql_rgb c2 = rig_shade(&r, O, Z);
        QT_CHECK(abs(c1.r - c2.r) <= 1 && near_(c1.r, 1.0, 4), "direction length matters: %d vs %d", c1.r, c2.r);
    }
    qt_end();

    qt_case("light.h: 'V = normalize(viewer - point) with local_viewer, else normalize(viewer)'");
    rig_init(&r, QL_LIGHT_POINT, v3(F(-1), F(2), F(3)));
    r.m.ks = F(1);
    r.m.kd = F(0.3);
    {
        ql_vec3 p = v3(F(0.5), F(-0.25), F(0.125)), eye = v3(F(2), F(1), F(4));
        r.sc.local_viewer = 1;
        r.sc.viewer = eye;
        ql_rgb c1 = rig_shade(&r, p, Z);
        r.sc.local_viewer = 0;
        r.sc.viewer = ql_vec3_sub(eye, p);
        ql_rgb c2 = rig_shade(&r, p, Z);
        QT_CHECK(rgb_eq(c1, c2), "local viewer %d vs direction %d", c1.r, c2.r);
        r.sc.viewer = ql_vec3_scale(r.sc.viewer, F(100)); /* any length */
        ql_rgb c3 = rig_shade(&r, p, Z);
        QT_CHECK(abs(c3.r - c2.r) <= 16, "viewer length matters: %d vs %d", c3.r, c2.r);
    }
    qt_end();

    qt_case("light.h: 'Phong: S = max(0, R.V)^n, R = 2 (N.L) N - L'");
    rig_init(&r, QL_LIGHT_DIRECTIONAL, v3(0, F(0.6), F(0.8)));
    r.m.kd = 0;
    r.m.ks = F(1);
    r.m.shininess = 1;
    {
        r.sc.viewer = v3(0, F(-0.6), F(0.8)); /* the mirror direction: R.V = 1 */
        ql_rgb c = rig_shade(&r, O, Z);
        QT_CHECK(near_(c.r, 1.0, 20), "mirror: %f, want 1", d(c.r));
        r.sc.viewer = v3(0, 0, F(1)); /* R.V = 0.8 */
        c = rig_shade(&r, O, Z);
        QT_CHECK(near_(c.r, 0.8, 20), "R.V = 0.8: %f", d(c.r));
        r.sc.viewer = v3(0, F(0.6), F(-0.8)); /* R.V = -1 -> 0 */
        c = rig_shade(&r, O, Z);
        QT_CHECK(c.r == 0, "R.V < 0 lit: %f", d(c.r));
    }
    qt_end();

    qt_case("light.h: 'Blinn: S = max(0, N.H)^n, H = normalize(L + V), S = 0 where L + V = 0'");
    rig_init(&r, QL_LIGHT_DIRECTIONAL, v3(0, F(0.6), F(0.8)));
    r.sc.specular_model = QL_SPECULAR_BLINN;
    r.m.kd = 0;
    r.m.ks = F(1);
    r.m.shininess = 1;
    {
        r.sc.viewer = v3(0, F(-0.6), F(0.8)); /* H = (0, 0, 1): N.H = 1 */
        ql_rgb c = rig_shade(&r, O, Z);
        QT_CHECK(near_(c.r, 1.0, 20), "N.H = 1: %f", d(c.r));
        r.sc.viewer = v3(0, F(0.6), F(0.8)); /* H = L: N.H = 0.8 */
        c = rig_shade(&r, O, Z);
        QT_CHECK(near_(c.r, 0.8, 20), "N.H = 0.8: %f", d(c.r));
        r.sc.viewer = v3(0, F(-0.6), F(-0.8)); /* V = -L */
        c = rig_shade(&r, O, Z);
        QT_CHECK(c.r == 0, "L + V = 0 lit: %f", d(c.r));
    }
    qt_end();

    qt_case("light.h: 'S counts only where N.L > 0'");
    rig_init(&r, QL_LIGHT_DIRECTIONAL, v3(0, F(0.6), F(-0.8))); /* below the surface */
    r.m.ks = F(1);
    r.m.shininess = 0; /* S = 1 wherever it counts */
    r.sc.viewer = v3(0, F(-0.6), F(-0.8));
    {
        ql_rgb c = rig_shade(&r, O, Z);
        QT_CHECK(c.r == 0 && c.g == 0 && c.b == 0, "light behind the surface lit: %d", c.r);
        r.lt[0].position = v3(F(1), 0, 0); /* N.L = 0 exactly */
        c = rig_shade(&r, O, Z);
        QT_CHECK(c.r == 0, "N.L = 0 lit: %d", c.r);
    }
    qt_end();

    qt_case("light.h: 'a zero V gives S = 0'");
    rig_init(&r, QL_LIGHT_DIRECTIONAL, v3(0, 0, F(1)));
    r.m.kd = 0;
    r.m.ks = F(1);
    r.m.shininess = 0;
    r.sc.viewer = O;
    {
        ql_rgb c = rig_shade(&r, O, Z);
        QT_CHECK(c.r == 0, "zero viewer direction gives S = %d", c.r);
        r.sc.local_viewer = 1;
        r.sc.viewer = v3(F(1), F(2), F(3));
        c = rig_shade(&r, v3(F(1), F(2), F(3)), Z); /* eye at the point */
        QT_CHECK(c.r == 0, "eye at the point gives S = %d", c.r);
    }
    qt_end();

    qt_case("light.h: 'Powers go through ql_spec_pow (n, p clamped to QL_SHININESS_MAX)'");
    rig_init(&r, QL_LIGHT_SPOT, v3(0, F(0.2), F(4)));
    r.lt[0].spot_direction = v3(0, F(-0.2), F(-4.5));
    r.lt[0].spot_cos_cutoff = 0;
    r.m.ks = F(1);
    r.sc.viewer = v3(0, F(-0.01), F(1));
    {
        r.m.shininess = QL_SHININESS_MAX;
        r.lt[0].spot_exponent = QL_SHININESS_MAX;
        ql_rgb c0 = rig_shade(&r, O, Z);
        r.m.shininess = 100000;
        r.lt[0].spot_exponent = 0xFFFFFFFFu;
        ql_rgb c1 = rig_shade(&r, O, Z);
        QT_CHECK(rgb_eq(c0, c1) && c0.r > 0, "n, p above the maximum: %d vs %d", c1.r, c0.r);
    }
    qt_end();

    qt_case("light.h: 'Outside it every result is still defined: products and sums saturate and each channel is clamped to [0, 1]'");
    {
        int bad = 0;
        qt_rng g = { 0x11647u };
        for (uint64_t i = 0; i < qt_scaled(20000); i++) {
            rig_init(&r, (ql_light_type)(qt_u32(&g) % 3u), v3(edges[qt_u32(&g) % NE], edges[qt_u32(&g) % NE], (ql_fix)qt_u32(&g)));
            r.lt[0].intensity = rgb(edges[qt_u32(&g) % NE], (ql_fix)qt_u32(&g), QL_FIX_MAX);
            r.lt[0].c1 = edges[qt_u32(&g) % NE];
            r.lt[0].c2 = (ql_fix)qt_u32(&g);
            r.lt[0].spot_direction = v3((ql_fix)qt_u32(&g), edges[qt_u32(&g) % NE], 1);
            r.lt[0].spot_cos_cutoff = edges[qt_u32(&g) % NE];
            r.lt[0].spot_exponent = qt_u32(&g);
            r.lt[1] = r.lt[0];
            r.lt[1].type = QL_LIGHT_POINT;
            r.sc.light_count = 2;
            r.sc.ambient = rgb(QL_FIX_MAX, QL_FIX_MIN, edges[qt_u32(&g) % NE]);
            r.sc.viewer = v3(edges[qt_u32(&g) % NE], (ql_fix)qt_u32(&g), edges[qt_u32(&g) % NE]);
            r.sc.local_viewer = (int)(qt_u32(&g) & 1);
            r.sc.specular_model = (ql_specular_model)(qt_u32(&g) & 1);
            r.m.ka = edges[qt_u32(&g) % NE];
            r.m.kd = (ql_fix)qt_u32(&g);
            r.m.ks = edges[qt_u32(&g) % NE];
            r.m.diffuse = rgb(QL_FIX_MAX, edges[qt_u32(&g) % NE], QL_FIX_MIN);
            r.m.specular = rgb(edges[qt_u32(&g) % NE], QL_FIX_MAX, (ql_fix)qt_u32(&g));
            r.m.shininess = qt_u32(&g);
            ql_vec3 p = v3(edges[qt_u32(&g) % NE], (ql_fix)qt_u32(&g), edges[qt_u32(&g) % NE]);
            ql_vec3 n = v3((ql_fix)qt_u32(&g), edges[qt_u32(&g) % NE], edges[qt_u32(&g) % NE]);
            bad += !rgb_in01(rig_shade(&r, p, n));
        }
        QT_CHECK(bad == 0, "%d results outside [0, 1]", bad);
        /* saturation, not wrap: ambient far above 1 stays at 1 */
        rig_init(&r, QL_LIGHT_DIRECTIONAL, v3(0, 0, F(1)));
        r.sc.ambient = rgb(QL_FIX_MAX, QL_FIX_MAX, QL_FIX_MAX);
        r.m.ka = QL_FIX_MAX;
        r.m.diffuse = rgb(QL_FIX_MAX, QL_FIX_MAX, QL_FIX_MAX);
        r.lt[0].intensity = rgb(QL_FIX_MAX, QL_FIX_MAX, QL_FIX_MAX);
        ql_rgb c = rig_shade(&r, O, Z);
        QT_CHECK(c.r == QL_FIX_ONE && c.g == QL_FIX_ONE && c.b == QL_FIX_ONE, "huge positive terms wrapped: %d", c.r);
        r.sc.ambient = rgb(QL_FIX_MIN, QL_FIX_MIN, QL_FIX_MIN);
        r.lt[0].intensity = rgb(QL_FIX_MIN, QL_FIX_MIN, QL_FIX_MIN);
        c = rig_shade(&r, O, Z);
        QT_CHECK(c.r == 0 && c.g == 0 && c.b == 0, "huge negative terms wrapped: %d", c.r);
    }
    qt_end();

    qt_case("light.h: 'NULL scene or material gives black; NULL lights is taken as no lights'");
    rig_init(&r, QL_LIGHT_DIRECTIONAL, v3(0, 0, F(1)));
    r.sc.ambient = rgb(F(0.5), F(0.5), F(0.5));
    r.m.ka = F(1);
    {
        ql_rgb c = ql_shade(NULL, &r.m, O, Z);
        QT_CHECK(c.r == 0 && c.g == 0 && c.b == 0, "NULL scene");
        c = ql_shade(&r.sc, NULL, O, Z);
        QT_CHECK(c.r == 0 && c.g == 0 && c.b == 0, "NULL material");
        r.sc.lights = NULL;
        r.sc.light_count = 0xFFFFFFFFu;
        c = rig_shade(&r, O, Z);
        QT_CHECK(c.r == F(0.5) && c.g == F(0.5), "NULL lights: %d", c.r);
    }
    qt_end();

    qt_case("light.h ABI: 'new fields start at their neutral zero' (spot fields ignored by point and directional lights)");
    for (int t = 0; t < 2; t++) {
        rig_init(&r, t ? QL_LIGHT_DIRECTIONAL : QL_LIGHT_POINT, v3(F(1), F(2), F(3)));
        r.m.ks = F(0.5);
        ql_rgb c0 = rig_shade(&r, O, Z);
        r.lt[0].spot_direction = v3(F(1), 0, 0);
        r.lt[0].spot_cos_cutoff = F(1);
        r.lt[0].spot_exponent = 77;
        ql_rgb c1 = rig_shade(&r, O, Z);
        QT_CHECK(rgb_eq(c0, c1) && c0.r > 0, "type %d: spot fields used", t);
    }
    qt_end();
}

/* ------------------------------------------------------------ panel.h */
#if HAVE_PANEL
typedef struct {
    qle_panel *emu;
    int fail_after; /* fail the n-th call (0: never) */
    int calls, calls_after_fail, failed;
    uint8_t cmds[4096];
    int ncmd;
    int params[4096]; /* parameter bytes after each command */
    uint8_t last_data[8];
    size_t last_n;
} rec;

static int rec_tick(rec *r)
{
    r->calls++;
    if (r->failed) {
        r->calls_after_fail++;
        return 1;
    }
    if (r->fail_after && r->calls >= r->fail_after) {
        r->failed = 1;
        return 1;
    }
    return 0;
}
static int rec_cmd(void *u, const uint8_t *b, size_t n)
{
    rec *r = u;
    if (rec_tick(r)) return 1;
    for (size_t i = 0; i < n && r->ncmd < 4096; i++) {
        r->cmds[r->ncmd] = b[i];
        r->params[r->ncmd++] = 0;
    }
    qle_cmd(r->emu, b, n);
    return 0;
}
static int rec_data(void *u, const uint8_t *b, size_t n)
{
    rec *r = u;
    if (rec_tick(r)) return 1;
    if (r->ncmd) r->params[r->ncmd - 1] += (int)n;
    r->last_n = n < 8 ? n : 8;
    memcpy(r->last_data, b, r->last_n);
    qle_data(r->emu, b, n);
    return 0;
}
static int rec_reset(void *u, int level)
{
    rec *r = u;
    if (rec_tick(r)) return 1;
    qle_reset_pin(r->emu, level);
    return 0;
}
static int rec_bl(void *u, int on)
{
    rec *r = u;
    if (rec_tick(r)) return 1;
    qle_backlight_pin(r->emu, on);
    return 0;
}
static void rec_delay(void *u, uint32_t ms)
{
    rec *r = u;
    qle_delay(r->emu, ms);
}
static ql_panel_bus rec_bus(rec *r)
{
    ql_panel_bus b;
    memset(&b, 0, sizeof b);
    b.write_cmd = rec_cmd;
    b.write_data = rec_data;
    b.set_reset = rec_reset;
    b.set_backlight = rec_bl;
    b.delay_ms = rec_delay;
    b.user = r;
    return b;
}

static qle_panel emu;
static rec R;

static int start(ql_panel *p, ql_panel_model m, uint32_t rot, uint32_t flags, int fail_after)
{
    memset(&R, 0, sizeof R);
    R.emu = &emu;
    R.fail_after = fail_after;
    qle_init(&emu, qle_module_for(m));
    ql_panel_bus b = rec_bus(&R);
    ql_panel_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.model = m;
    cfg.rotation = rot;
    cfg.flags = flags;
    return ql_panel_init(p, &b, &cfg);
}

static int param_count(uint8_t c)
{
    switch (c) {
    case QL_DCS_CASET: case QL_DCS_RASET: return 4;
    case QL_DCS_COLMOD: case QL_DCS_MADCTL: return 1;
    case QL_DCS_RAMWR: return -1; /* pixel data */
    case QL_DCS_NOP: case QL_DCS_SWRESET: case QL_DCS_SLPIN: case QL_DCS_SLPOUT: case QL_DCS_NORON:
    case QL_DCS_INVOFF: case QL_DCS_INVON: case QL_DCS_DISPOFF: case QL_DCS_DISPON: return 0;
    default: return -2; /* not a DCS command the driver knows */
    }
}

static void contract_panel(void)
{
    ql_panel p;
    static const ql_panel_model models[] = { QL_PANEL_ST7789_240X240, QL_PANEL_ST7789_240X320,
                                             QL_PANEL_ST7789_135X240, QL_PANEL_ILI9341_240X320 };
    static uint8_t px[240 * 320 * 2];

    qt_case("panel.h Bus: 'Every byte with DC low is one DCS command; its parameters follow with DC high'");
    for (unsigned i = 0; i < 4; i++) {
        QT_CHECK(start(&p, models[i], i, 0, 0) == 0, "init");
        QT_CHECK(ql_panel_write_rect(&p, 1, 2, 3, 4, px) == 0, "rect");
        QT_CHECK(ql_panel_set_rotation(&p, 3 - i) == 0, "rotation");
        QT_CHECK(ql_panel_sleep(&p) == 0, "sleep");
        for (int k = 0; k < R.ncmd; k++) {
            int want = param_count(R.cmds[k]);
            QT_CHECK(want != -2 && (want == -1 ? R.params[k] >= 0 : R.params[k] == want),
                     "command 0x%02x followed by %d parameter bytes", R.cmds[k], R.params[k]);
        }
    }
    qt_end();

    qt_case("panel.h Bus: 'keeps no global state; the ql_panel struct is the caller's' (two panels interleaved)");
    {
        ql_panel a, b;
        QT_CHECK(start(&a, QL_PANEL_ST7789_135X240, 1, 0, 0) == 0, "init a");
        QT_CHECK(start(&b, QL_PANEL_ILI9341_240X320, 0, 0, 0) == 0, "init b");
        QT_CHECK(a.geo.width == 240 && a.geo.height == 135 && b.geo.width == 240 && b.geo.height == 320,
                 "a %ux%u b %ux%u", a.geo.width, a.geo.height, b.geo.width, b.geo.height);
        QT_CHECK(ql_panel_window(&a, 0, 0, 239, 134) == 0 && ql_panel_window(&a, 0, 135, 0, 135) == QL_PANEL_ERR_RANGE,
                 "panel a uses panel b's size");
    }
    qt_end();

    qt_case("panel.h Glass: 'Both controllers hold 240 columns x 320 rows of frame memory; a module shows a window of it'");
    for (unsigned i = 0; i < 4; i++)
        for (uint32_t r = 0; r < 4; r++) {
            ql_panel_geometry_info g;
            QT_CHECK(ql_panel_geometry(models[i], r, &g) == 0, "geometry");
            QT_CHECK(g.mem_w == 240 && g.mem_h == 320 && g.glass_x + g.glass_w <= 240 &&
                         g.glass_y + g.glass_h <= 320,
                     "model %d: memory %ux%u glass %ux%u at (%u, %u)", models[i], g.mem_w, g.mem_h,
                     g.glass_w, g.glass_h, g.glass_x, g.glass_y);
        }
    qt_end();

    qt_case("panel.h Rotation: 'Rotation 0 ... MADCTL MY = MX = MV = 0'; 'Rotations 1 and 3 swap the picture's width and height'");
    for (unsigned i = 0; i < 4; i++) {
        ql_panel_geometry_info g0, g;
        ql_panel_geometry(models[i], 0, &g0);
        QT_CHECK((g0.madctl & (QL_MADCTL_MY | QL_MADCTL_MX | QL_MADCTL_MV)) == 0, "madctl %#x", g0.madctl);
        QT_CHECK(g0.width == g0.glass_w && g0.height == g0.glass_h, "rotation 0 size");
        for (uint32_t r = 1; r < 4; r++) {
            ql_panel_geometry(models[i], r, &g);
            QT_CHECK((r & 1) ? (g.width == g0.height && g.height == g0.width) : (g.width == g0.width && g.height == g0.height),
                     "rotation %u: %ux%u", r, g.width, g.height);
        }
    }
    qt_end();

    qt_case("panel.h Rotation: 'Picture pixel (x, y) lands on glass pixel r0 (x, y), r1 (W-1-y, x), r2 (W-1-x, H-1-y), r3 (y, H-1-x)'");
    for (unsigned i = 0; i < 4; i++)
        for (uint32_t r = 0; r < 4; r++) {
            if (!QT_CHECK(start(&p, models[i], r, 0, 0) == 0, "init"))
                continue;
            int W = qle_module_for(models[i])->glass_w, H = qle_module_for(models[i])->glass_h;
            int pw = p.geo.width, ph = p.geo.height;
            const int pts[5][2] = { { 0, 0 }, { pw - 1, 0 }, { 0, ph - 1 }, { pw - 1, ph - 1 }, { pw / 3, ph / 5 } };
            for (int k = 0; k < 5; k++) {
                int x = pts[k][0], y = pts[k][1], gx, gy;
                uint8_t one[2] = { (uint8_t)(0x10 + k), (uint8_t)(0x20 + 16 * r + i) };
                QT_CHECK(ql_panel_write_rect(&p, x, y, x, y, one) == 0, "write");
                switch (r) {
                case 0: gx = x; gy = y; break;
                case 1: gx = W - 1 - y; gy = x; break;
                case 2: gx = W - 1 - x; gy = H - 1 - y; break;
                default: gx = y; gy = H - 1 - x; break;
                }
                uint16_t v;
                QT_CHECK(qle_glass(&emu, gx, gy, &v) == 1 && v == (uint16_t)(one[0] << 8 | one[1]),
                         "model %d rotation %u: picture (%d, %d) not at glass (%d, %d)", models[i], r, x, y, gx, gy);
            }
            QT_CHECK(qle_unwritten(&emu) == (unsigned long)(W * H - 5), "pixels written elsewhere");
        }
    qt_end();

    qt_case("panel.h Pixels: 'RGB565, big-endian on the wire (high byte first), COLMOD 0x55'");
    QT_CHECK(start(&p, QL_PANEL_ST7789_240X240, 0, 0, 0) == 0, "init");
    {
        int colmod = 0;
        for (int k = 0; k < R.ncmd; k++) colmod += R.cmds[k] == QL_DCS_COLMOD;
        QT_CHECK(colmod == 1 && emu.colmod == 0x55, "COLMOD sent %d times, emulator colmod %#x", colmod, emu.colmod);
        uint8_t one[2] = { 0xF8, 0x1F };
        QT_CHECK(ql_panel_write_rect(&p, 7, 9, 7, 9, one) == 0, "write");
        QT_CHECK(R.last_n == 2 && R.last_data[0] == 0xF8 && R.last_data[1] == 0x1F, "bytes not sent verbatim");
        uint16_t v;
        QT_CHECK(qle_glass(&emu, 7, 9, &v) == 1 && v == 0xF81F, "glass %04x", v);
    }
    qt_end();

    qt_case("panel.h Pixels: 'Rectangles are inclusive (x0..x1, y0..y1) in picture coordinates; row after row, left to right'");
    QT_CHECK(start(&p, QL_PANEL_ST7789_240X320, 0, 0, 0) == 0, "init");
    {
        for (int k = 0; k < 2 * 3 * 2; k++) px[k] = (uint8_t)(k + 1);
        QT_CHECK(ql_panel_write_rect(&p, 10, 20, 11, 22, px) == 0, "2x3 rect");
        int bad = 0;
        for (int y = 20; y <= 22; y++)
            for (int x = 10; x <= 11; x++) {
                uint16_t v;
                int k = ((y - 20) * 2 + (x - 10)) * 2;
                bad += qle_glass(&emu, x, y, &v) != 1 || v != (uint16_t)(px[k] << 8 | px[k + 1]);
            }
        QT_CHECK(bad == 0 && qle_unwritten(&emu) == 240ul * 320 - 6, "%d pixels wrong", bad);
    }
    qt_end();

    qt_case("panel.h Errors: 'A rectangle outside the picture, or reversed, is refused with QL_PANEL_ERR_RANGE before anything is sent'");
    QT_CHECK(start(&p, QL_PANEL_ST7789_135X240, 0, 0, 0) == 0, "init");
    {
        static const int32_t bad_rects[][4] = {
            { -1, 0, 0, 0 }, { 0, -1, 0, 0 }, { 5, 0, 4, 0 }, { 0, 5, 0, 4 }, { 0, 0, 135, 0 },
            { 0, 0, 0, 240 }, { INT32_MIN, 0, INT32_MAX, 10 }, { 0, 0, INT32_MAX, INT32_MAX },
            { 134, 239, 135, 239 },
        };
        int before = R.calls;
        for (unsigned k = 0; k < sizeof bad_rects / sizeof bad_rects[0]; k++) {
            const int32_t *b = bad_rects[k];
            QT_CHECK(ql_panel_write_rect(&p, b[0], b[1], b[2], b[3], px) == QL_PANEL_ERR_RANGE &&
                         ql_panel_window(&p, b[0], b[1], b[2], b[3]) == QL_PANEL_ERR_RANGE,
                     "rect %u accepted", k);
        }
        QT_CHECK(R.calls == before, "refused rectangles reached the bus (%d calls)", R.calls - before);
        QT_CHECK(ql_panel_write_rect(&p, 134, 239, 134, 239, px) == 0, "last pixel refused");
    }
    qt_end();

    qt_case("panel.h Errors: 'Setup and I/O return 0 or a negative ql_panel_err'");
    {
        ql_panel_config cfg;
        memset(&cfg, 0, sizeof cfg);
        ql_panel_bus b = rec_bus(&R);
        QT_CHECK(ql_panel_init(&p, &b, &cfg) == QL_PANEL_ERR_MODEL, "model 0");
        cfg.model = (ql_panel_model)QL_PANEL_MODEL_COUNT;
        QT_CHECK(ql_panel_init(&p, &b, &cfg) == QL_PANEL_ERR_MODEL, "model count");
        cfg.model = QL_PANEL_ST7789_240X240;
        cfg.rotation = 4;
        QT_CHECK(ql_panel_init(&p, &b, &cfg) == QL_PANEL_ERR_ROTATION, "rotation 4");
        QT_CHECK(ql_panel_init(NULL, &b, &cfg) == QL_PANEL_ERR_ARG && ql_panel_init(&p, NULL, &cfg) == QL_PANEL_ERR_ARG &&
                     ql_panel_init(&p, &b, NULL) == QL_PANEL_ERR_ARG, "NULL arguments");
        b.write_cmd = NULL;
        cfg.rotation = 0;
        QT_CHECK(ql_panel_init(&p, &b, &cfg) == QL_PANEL_ERR_ARG, "missing write_cmd");
        QT_CHECK(start(&p, QL_PANEL_ST7789_240X240, 0, 0, 0) == 0, "init");
        QT_CHECK(ql_panel_set_rotation(&p, 4) == QL_PANEL_ERR_ROTATION && ql_panel_set_rotation(&p, 0xFFFFFFFFu) == QL_PANEL_ERR_ROTATION,
                 "bad rotation accepted");
        QT_CHECK(ql_panel_write_pixels(&p, NULL, 2) == QL_PANEL_ERR_ARG && ql_panel_write_rect(&p, 0, 0, 0, 0, NULL) == QL_PANEL_ERR_ARG,
                 "NULL pixels");
        QT_CHECK(ql_panel_set_rotation(NULL, 0) == QL_PANEL_ERR_ARG && ql_panel_window(NULL, 0, 0, 0, 0) == QL_PANEL_ERR_ARG &&
                     ql_panel_backlight(NULL, 1) == QL_PANEL_ERR_ARG && ql_panel_sleep(NULL) == QL_PANEL_ERR_ARG,
                 "NULL panel");
        int codes[] = { QL_PANEL_ERR_ARG, QL_PANEL_ERR_MODEL, QL_PANEL_ERR_ROTATION, QL_PANEL_ERR_RANGE, QL_PANEL_ERR_BUS };
        for (unsigned k = 0; k < 5; k++) QT_CHECK(codes[k] < 0 && ql_panel_strerror(codes[k]) != NULL, "code %d", codes[k]);
    }
    qt_end();

    qt_case("panel.h Errors: 'A bus callback that returns non-zero stops the call and gives QL_PANEL_ERR_BUS'");
    {
        /* fail the n-th bus call of init for every n until init succeeds */
        int n, bad = 0;
        for (n = 1; n < 64; n++) {
            int e = start(&p, QL_PANEL_ILI9341_240X320, 1, 0, n);
            if (!R.failed)
                break; /* init needed fewer calls */
            bad += e != QL_PANEL_ERR_BUS || R.calls_after_fail != 0;
        }
        QT_CHECK(bad == 0 && n > 5, "%d inits went on after a failed call (or no BUS error), n = %d", bad, n);
        QT_CHECK(start(&p, QL_PANEL_ILI9341_240X320, 0, 0, 0) == 0, "init");
        R.fail_after = R.calls + 2; /* CASET ok, its parameters fail */
        QT_CHECK(ql_panel_write_rect(&p, 0, 0, 9, 9, px) == QL_PANEL_ERR_BUS && R.calls_after_fail == 0,
                 "write_rect went on after a failed call");
        R.failed = 0;
        R.fail_after = R.calls + 1;
        ql_panel_flush(&p, 0, 0, 9, 9, px);
        QT_CHECK(p.err == QL_PANEL_ERR_BUS, "flush kept err %d", p.err);
    }
    qt_end();
}
#endif


/* ------------------------------------------------------------ trig.h, mat.h */
#if HAVE_TRIG
static void contract_trig(void)
{
    qt_case("trig.h: 'Results are Q16.16 in [-1, 1] (QL_FIX_ONE exactly at 0, 90, 180, 270 degrees, sin(0) = 0 exactly)'");
    QT_CHECK(ql_sin(0) == 0 && ql_cos(0) == QL_FIX_ONE && ql_sin(16384) == QL_FIX_ONE && ql_cos(16384) == 0 &&
                 ql_sin(32768) == 0 && ql_cos(32768) == -QL_FIX_ONE && ql_sin(49152) == -QL_FIX_ONE &&
                 ql_cos(49152) == 0,
             "quadrant values: sin 90 = %d, cos 180 = %d, sin 270 = %d", ql_sin(16384), ql_cos(32768), ql_sin(49152));
    {
        int bad = 0;
        for (int32_t a = 0; a < 65536; a++) {
            ql_fix sv = ql_sin(a), cv = ql_cos(a);
            bad += sv < -QL_FIX_ONE || sv > QL_FIX_ONE || cv < -QL_FIX_ONE || cv > QL_FIX_ONE;
        }
        QT_CHECK(bad == 0, "%d angles outside [-1, 1]", bad);
    }
    qt_end();
}
#endif

#if HAVE_MAT
static void contract_mat(void)
{
    ql_mat4 T, S, M, Rm;
    ql_vec3 one_x = v3(QL_FIX_ONE, 0, 0);

    qt_case("mat.h: 'column vectors (p' = M p), ql_mat4_mul(out, a, b) = a * b applies b first'");
    ql_mat4_translate(&T, v3(QL_FIX_ONE, 0, 0));
    ql_mat4_scale(&S, v3(2 * QL_FIX_ONE, 2 * QL_FIX_ONE, 2 * QL_FIX_ONE));
    ql_mat4_mul(&M, &T, &S);
    {
        ql_vec3 q = ql_mat4_transform_point(&M, one_x); /* scale to 2, then +1 = 3 */
        QT_CHECK(q.x == 3 * QL_FIX_ONE && q.y == 0 && q.z == 0, "T*S (1,0,0) = (%f, %f, %f), want (3, 0, 0)", d(q.x), d(q.y), d(q.z));
    }
    qt_end();

    qt_case("mat.h: 'A rotation by a positive angle is counter-clockwise when looking from the positive axis'");
    ql_mat4_rotate_z(&Rm, 16384);
    {
        ql_vec3 q = ql_mat4_transform_point(&Rm, one_x);
        QT_CHECK(abs(q.x) <= 1 && abs(q.y - QL_FIX_ONE) <= 1, "rotate_z(90) (1,0,0) = (%d, %d)", q.x, q.y);
        ql_mat4_rotate_x(&Rm, 16384);
        q = ql_mat4_transform_point(&Rm, v3(0, QL_FIX_ONE, 0)); /* y -> z */
        QT_CHECK(abs(q.z - QL_FIX_ONE) <= 1 && abs(q.y) <= 1, "rotate_x(90) (0,1,0) = (%d, %d, %d)", q.x, q.y, q.z);
        ql_mat4_rotate_y(&Rm, 16384);
        q = ql_mat4_transform_point(&Rm, v3(0, 0, QL_FIX_ONE)); /* z -> x */
        QT_CHECK(abs(q.x - QL_FIX_ONE) <= 1 && abs(q.z) <= 1, "rotate_y(90) (0,0,1) = (%d, %d, %d)", q.x, q.y, q.z);
    }
    qt_end();

    qt_case("mat.h: 'The camera looks down -z ... -w <= x, y, z <= w inside; screen y grows downwards'");
    ql_mat4_perspective(&M, 16384, QL_FIX_ONE, QL_FIX_ONE, 10 * QL_FIX_ONE); /* 90 degrees, near 1, far 10 */
    {
        ql_vec4 n = ql_mat4_transform(&M, v3(0, 0, -QL_FIX_ONE)), f = ql_mat4_transform(&M, v3(0, 0, -10 * QL_FIX_ONE));
        QT_CHECK(n.w > 0 && abs(n.z + n.w) <= 2 && f.w > 0 && abs(f.z - f.w) <= 16,
                 "near plane z/w = %f, far plane z/w = %f (want -1, 1)", d(n.z) / d(n.w), d(f.z) / d(f.w));
        ql_vec4 top = ql_mat4_transform(&M, v3(0, QL_FIX_ONE, -QL_FIX_ONE)); /* on the top plane: y = w */
        QT_CHECK(abs(top.y - top.w) <= 2 && ql_clip_outcode(top, QL_CLIP_ALL, QL_FIX_ONE) == 0,
                 "top of the frustum: y %d w %d", top.y, top.w);
        ql_viewport vp = { 100, 50 };
        ql_screen_pos sp = ql_viewport_map(&vp, top);
        QT_CHECK(abs(sp.y) <= 1 && abs(sp.x - 50 * 16) <= 1, "top maps to screen (%d, %d)/16, want (50, 0)", sp.x, sp.y);
    }
    qt_end();

    qt_case("mat.h: 'exact sum of its products rounded once, saturating'; 'INT32_MIN operands count as -INT32_MAX'");
    {
        ql_mat4_identity(&M);
        M.m[0][3] = QL_FIX_MAX;
        ql_vec3 q = ql_mat4_transform_point(&M, v3(QL_FIX_MAX, 3, QL_FIX_HALF));
        QT_CHECK(q.x == QL_FIX_MAX && q.y == 3 && q.z == QL_FIX_HALF, "saturation: (%d, %d, %d)", q.x, q.y, q.z);
        ql_mat4_identity(&M);
        M.m[0][0] = QL_FIX_MIN;
        q = ql_mat4_transform_point(&M, one_x);
        QT_CHECK(q.x == -INT32_MAX, "MIN * 1: %d, want -INT32_MAX", q.x);
        ql_mat4_identity(&M);
        M.m[1][0] = 1;
        M.m[1][1] = 1;
        q = ql_mat4_transform_point(&M, v3(QL_FIX_HALF, QL_FIX_HALF, 0)); /* 0.5 + 0.5 LSB: one rounding -> 1 */
        QT_CHECK(q.y == 1, "two half-LSB products rounded once: %d, want 1", q.y);
    }
    qt_end();

    qt_case("mat.h: 'Every function accepts every input; the builders clamp parameters outside their domains'");
    {
        ql_mat4 P1, P2;
        ql_mat4_perspective(&P1, 0, -5, -QL_FIX_ONE, QL_FIX_MIN);
        ql_mat4_perspective(&P2, 2, QL_FIX_ONE, 256, 512); /* the documented clamp targets */
        QT_CHECK(memcmp(&P1, &P2, sizeof P1) == 0, "perspective(0, -5, -1, MIN) != perspective(2, 1, 1/256, 2/256)");
        QT_CHECK(ql_mat4_look_at(&M, v3(1, 2, 3), v3(1, 2, 3), v3(0, QL_FIX_ONE, 0)) == -1, "eye == target accepted");
        QT_CHECK(M.m[0][3] == -1 && M.m[1][3] == -2 && M.m[2][3] == -3 && M.m[0][0] == QL_FIX_ONE, "not a translation by -eye");
    }
    qt_end();

    qt_case("mat.h: 'No function allocates or keeps state; outputs may alias inputs'");
    {
        ql_mat4 A, B, C;
        ql_mat4_rotate_y(&A, 1234);
        ql_mat4_translate(&B, v3(5, -7, 9));
        ql_mat4_mul(&C, &A, &B);
        ql_mat4_mul(&A, &A, &B);
        QT_CHECK(memcmp(&A, &C, sizeof A) == 0, "mul(a, a, b) differs");
        ql_mat4_rotate_y(&A, 1234);
        ql_mat4_mul(&B, &A, &B);
        QT_CHECK(memcmp(&B, &C, sizeof B) == 0, "mul(b, a, b) differs");
    }
    qt_end();
}
#endif

/* ------------------------------------------------------------ raster.h, frame.h */
#if HAVE_RASTER
static ql_raster_vertex rv(int32_t x, int32_t y, uint16_t z)
{
    ql_raster_vertex v;
    memset(&v, 0, sizeof v);
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}

static uint8_t gray[16 * 16];

static ql_band gray_band(void)
{
    ql_band b;
    memset(gray, 0, sizeof gray);
    ql_band_init(&b, QL_FMT_GRAY8, 16, 16, 0, 16, gray, NULL);
    return b;
}

static ql_raster_state flat_white(void)
{
    ql_raster_state st;
    memset(&st, 0, sizeof st);
    st.shading = QL_SHADE_FLAT;
    st.flat_color = rgb(QL_FIX_ONE, QL_FIX_ONE, QL_FIX_ONE);
    return st;
}

static int lit_count(void)
{
    int n = 0;
    for (int i = 0; i < 256; i++) n += gray[i] != 0;
    return n;
}

static void contract_raster(void)
{
    ql_band b;
    ql_raster_state st = flat_white();

    qt_case("raster.h Screen: 'A W x H logical screen, 1 <= W, H <= QL_SCREEN_MAX'");
    {
        static uint8_t one[4];
        QT_CHECK(ql_band_init(&b, QL_FMT_GRAY8, 0, 1, 0, 1, one, NULL) == -1 &&
                     ql_band_init(&b, QL_FMT_GRAY8, 1, QL_SCREEN_MAX + 1, 0, 1, one, NULL) == -1 &&
                     ql_band_init(&b, QL_FMT_GRAY8, QL_SCREEN_MAX + 1, 1, 0, 0, one, NULL) == -1,
                 "out-of-range screens accepted");
        QT_CHECK(ql_band_init(&b, QL_FMT_GRAY8, 1, QL_SCREEN_MAX, QL_SCREEN_MAX - 1, 1, one, NULL) == 0,
                 "1 x QL_SCREEN_MAX refused");
    }
    qt_end();

    qt_case("raster.h Screen: 'x grows to the right, y grows DOWN; pixel (col, row) covers [col, col+1) x [row, row+1), centre (col + 1/2, row + 1/2)'");
    b = gray_band();
    {
        /* a small triangle around the centre (5.5, 2.5) of pixel (5, 2) only */
        ql_raster_vertex a = rv(5 * 16 + 4, 2 * 16 + 4, 0), c = rv(5 * 16 + 12, 2 * 16 + 4, 0), e = rv(5 * 16 + 8, 2 * 16 + 12, 0);
        uint32_t n = ql_raster_triangle(&b, &st, &a, &c, &e);
        QT_CHECK(n == 1 && gray[2 * 16 + 5] == 255 && lit_count() == 1, "%u pixels, (5, 2) = %d", n, gray[2 * 16 + 5]);
    }
    qt_end();

    qt_case("raster.h Fill rule: 'drawn when its centre is inside, or on a left edge or a flat top edge; not on a right edge or a flat bottom edge'");
    b = gray_band();
    {
        /* square with corners on the pixel centres (1.5, 1.5) .. (3.5, 3.5): left and top
         * edges through the centres of columns 1 and rows 1 (drawn), right and bottom edges through
         * column 3 and row 3 (not drawn): pixels (1..2, 1..2) */
        ql_raster_vertex p00 = rv(24, 24, 0), p10 = rv(56, 24, 0), p01 = rv(24, 56, 0), p11 = rv(56, 56, 0);
        uint32_t n = ql_raster_triangle(&b, &st, &p00, &p01, &p11) + ql_raster_triangle(&b, &st, &p00, &p11, &p10);
        int ok = n == 4 && lit_count() == 4;
        for (int y = 1; y <= 2; y++)
            for (int x = 1; x <= 2; x++) ok &= gray[y * 16 + x] == 255;
        QT_CHECK(ok, "%u pixels written, %d lit (want (1..2) x (1..2))", n, lit_count());
    }
    qt_end();

    qt_case("raster.h Fill rule: 'triangles that share an edge never both draw a pixel and never leave a gap'; 'A zero-area triangle draws nothing'");
    b = gray_band();
    {
        /* a fan of 12 triangles around (7.3, 8.1) covering a 12-gon: every pixel once */
        qt_rng g = { 77 };
        int32_t cx = 7 * 16 + 5, cy = 8 * 16 + 2;
        ql_raster_vertex ring[12];
        for (int k = 0; k < 12; k++) {
            double a = k * 2 * 3.14159265358979 / 12;
            ring[k] = rv(cx + (int32_t)lround(100 * cos(a)) + (int32_t)(qt_u32(&g) % 5), cy - (int32_t)lround(100 * sin(a)), 0);
        }
        ql_raster_vertex ctr = rv(cx, cy, 0);
        uint32_t n = 0;
        for (int k = 0; k < 12; k++) n += ql_raster_triangle(&b, &st, &ctr, &ring[k], &ring[(k + 1) % 12]);
        int holes = 0;
        for (int y = 0; y < 16; y++)
            for (int x = 0; x < 16; x++) {
                double px = (x + 0.5) * 16 - cx, py = (y + 0.5) * 16 - cy;
                holes += sqrt(px * px + py * py) < 90 && gray[y * 16 + x] == 0; /* well inside the 12-gon */
            }
        QT_CHECK(n == (uint32_t)lit_count() && holes == 0, "%u writes for %d pixels (double hits), %d holes", n, lit_count(), holes);
        ql_raster_vertex a = rv(3, 3, 0), c = rv(100, 100, 0), e = rv(200, 200, 0); /* collinear */
        QT_CHECK(ql_raster_triangle(&b, &st, &a, &c, &e) == 0 && ql_raster_triangle(&b, &st, &a, &a, &c) == 0,
                 "zero-area triangles drew");
    }
    qt_end();

    qt_case("raster.h Winding: 'Front-facing means (x1-x0)(y2-y0) - (x2-x0)(y1-y0) < 0; culling on request'");
    {
        ql_raster_vertex a = rv(16, 16, 0), c = rv(16, 160, 0), e = rv(160, 16, 0); /* expression < 0: front */
        ql_raster_state cs = st;
        cs.cull_back = true;
        b = gray_band();
        QT_CHECK(ql_raster_triangle(&b, &cs, &a, &c, &e) > 0, "front face culled");
        b = gray_band();
        QT_CHECK(ql_raster_triangle(&b, &cs, &a, &e, &c) == 0, "back face drawn with cull_back");
        b = gray_band();
        QT_CHECK(ql_raster_triangle(&b, &st, &a, &e, &c) > 0, "back face culled without cull_back");
    }
    qt_end();

    qt_case("raster.h Depth: '0 = near, a pixel passes when its depth is LESS than the stored value (which it then replaces)'");
    {
        static uint16_t zb[16 * 16];
        ql_band_init(&b, QL_FMT_GRAY8, 16, 16, 0, 16, gray, zb);
        memset(gray, 0, sizeof gray);
        ql_band_clear(&b, rgb(0, 0, 0), QL_DEPTH_FAR);
        ql_raster_state ds = st;
        ds.depth_test = true;
        ql_raster_vertex a = rv(0, 0, 1000), c = rv(0, 256, 1000), e = rv(256, 0, 1000);
        uint32_t n1 = ql_raster_triangle(&b, &ds, &a, &c, &e);
        QT_CHECK(n1 > 0 && zb[0] == 1000 && zb[16 + 1] == 1000, "depth not written: %u", zb[0]);
        /* same depth, another colour: nothing may change (equal is not less) */
        ds.flat_color = rgb(QL_FIX_ONE / 2, QL_FIX_ONE / 2, QL_FIX_ONE / 2);
        (void)ql_raster_triangle(&b, &ds, &a, &c, &e);
        int changed = 0;
        for (int k = 0; k < 256; k++) changed += gray[k] != 0 && gray[k] != 255;
        QT_CHECK(changed == 0, "equal depth passed: %d pixels rewritten", changed);
        a.z = c.z = e.z = 999;
        uint32_t n3 = ql_raster_triangle(&b, &ds, &a, &c, &e);
        QT_CHECK(n3 == n1 && zb[0] == 999 && gray[0] == 128, "nearer depth: %u of %u pixels, z %u, gray %d", n3, n1, zb[0], gray[0]);
    }
    qt_end();

    qt_case("raster.h Colours: 'each is clamped to [0, 1] before packing'; PACKING 8-bit, RGB565, GRAY8 formulas");
    {
        uint16_t b565[4];
        ql_band_init(&b, QL_FMT_RGB565, 2, 2, 0, 2, b565, NULL);
        ql_rgb c = { 2 * QL_FIX_ONE, -QL_FIX_ONE, QL_FIX_HALF };
        uint32_t v = ql_pack(&b, c, 0, 0);
        /* r5 = 31, g6 = 0, b5 = (31 * 32768 + 32768) >> 16 = 16 */
        QT_CHECK(v == (31u << 11 | 0u << 5 | 16u), "RGB565 of (2, -1, 0.5) = %#x", v);
        uint8_t b888[12];
        ql_band_init(&b, QL_FMT_RGB888, 2, 2, 0, 2, b888, NULL);
        v = ql_pack(&b, rgb(QL_FIX_HALF, QL_FIX_ONE, 0), 1, 1);
        QT_CHECK(v == (128u << 16 | 255u << 8 | 0u), "RGB888 of (0.5, 1, 0) = %#x", v); /* (255*32768+32768)>>16 = 128 */
        uint8_t g8[4];
        ql_band_init(&b, QL_FMT_GRAY8, 2, 2, 0, 2, g8, NULL);
        v = ql_pack(&b, rgb(QL_FIX_ONE, 0, 0), 0, 0); /* Y = 19595/65536 (exact), 255 Y -> (255*19595+32768)>>16 = 76 */
        QT_CHECK(v == 76u, "GRAY8 of red = %u, want 76", v);
        uint8_t px888[3];
        uint16_t p = (uint16_t)(21u << 11 | 42u << 5 | 5u);
        ql_pixel_rgb888(QL_FMT_RGB565, &p, px888); /* r8 = 21<<3 | 21>>2 = 173, g8 = 42<<2 | 42>>4 = 170, b8 = 41 */
        QT_CHECK(px888[0] == 173 && px888[1] == 170 && px888[2] == 41, "bit replication: %d %d %d", px888[0], px888[1], px888[2]);
    }
    qt_end();

    qt_case("raster.h PACKING: 'Dither: (31 I + 4096 B + 2048) >> 16 keyed to SCREEN coordinates'");
    {
        static const int bayer[4][4] = { { 0, 8, 2, 10 }, { 12, 4, 14, 6 }, { 3, 11, 1, 9 }, { 15, 7, 13, 5 } };
        uint16_t b565[4 * 4];
        ql_band_init(&b, QL_FMT_RGB565, 4, 9, 5, 4, b565, NULL); /* a band starting at screen row 5 */
        b.dither = true;
        int bad = 0;
        ql_fix I = 21000;
        for (int y = 5; y < 9; y++)
            for (int x = 0; x < 4; x++) {
                uint32_t r5 = (uint32_t)(31 * I + 4096 * bayer[y & 3][x & 3] + 2048) >> 16;
                uint32_t g6 = (uint32_t)(63 * I + 4096 * bayer[y & 3][x & 3] + 2048) >> 16;
                bad += ql_pack(&b, rgb(I, I, I), x, y) != (r5 << 11 | g6 << 5 | r5);
            }
        QT_CHECK(bad == 0, "%d dithered values differ", bad);
    }
    qt_end();

    qt_case("raster.h PACKING: 'Gamma: g = t[i] + ((t[i+1] - t[i]) f + 128) >> 8, I' = 2 g'");
    {
        uint8_t b888[3];
        ql_band_init(&b, QL_FMT_RGB888, 1, 1, 0, 1, b888, NULL);
        b.gamma = ql_gamma_srgb;
        int bad = 0;
        for (ql_fix I = 0; I <= QL_FIX_ONE; I += 997) {
            int i = I >> 8, f = I & 255;
            int32_t g = ql_gamma_srgb[i] + (i < 256 ? ((ql_gamma_srgb[i + 1] - ql_gamma_srgb[i]) * f + 128) >> 8 : 0);
            int32_t Ip = 2 * g > QL_FIX_ONE ? QL_FIX_ONE : 2 * g;
            uint32_t c8 = (uint32_t)(255 * Ip + 32768) >> 16;
            bad += ql_pack(&b, rgb(I, I, I), 0, 0) != (c8 << 16 | c8 << 8 | c8);
        }
        QT_CHECK(bad == 0 && ql_gamma_srgb[256] == 32768 && ql_gamma_srgb[0] == 0, "%d gamma values differ", bad);
    }
    qt_end();

    qt_case("raster.h PACKING: 'Memory layout: RGB565 native uint16_t, RGB565_BE high byte first, RGB888 R, G, B, GRAY8 one byte; stride'");
    {
        uint16_t n16[2 * 3];
        uint8_t be[2 * 2 * 3], c3[3 * 2 * 2 + 2], gb[3 * 2];
        ql_rgb c = rgb(QL_FIX_ONE, QL_FIX_HALF, 0);
        ql_band_init(&b, QL_FMT_RGB565, 2, 2, 0, 2, n16, NULL);
        b.stride = 6; /* 3 uint16_t a row */
        ql_band_put(&b, 1, 1, c);
        uint16_t w = (uint16_t)(31u << 11 | 32u << 5); /* g6 = (63*32768+32768)>>16 = 32 */
        QT_CHECK(n16[3 + 1] == w, "native RGB565 at row 1 (stride 6): %#x want %#x", n16[4], w);
        ql_band_init(&b, QL_FMT_RGB565_BE, 2, 2, 0, 2, be, NULL);
        ql_band_put(&b, 1, 0, c);
        QT_CHECK(be[2] == (w >> 8) && be[3] == (w & 0xFF), "BE bytes %02x %02x", be[2], be[3]);
        memset(c3, 0, sizeof c3);
        ql_band_init(&b, QL_FMT_RGB888, 2, 2, 0, 2, c3, NULL);
        b.stride = 7;
        ql_band_put(&b, 1, 1, c);
        QT_CHECK(c3[7 + 3] == 255 && c3[7 + 4] == 128 && c3[7 + 5] == 0, "RGB888 bytes %d %d %d", c3[10], c3[11], c3[12]);
        QT_CHECK(ql_format_bytes(QL_FMT_RGB565) == 2 && ql_format_bytes(QL_FMT_RGB565_BE) == 2 &&
                     ql_format_bytes(QL_FMT_RGB888) == 3 && ql_format_bytes(QL_FMT_GRAY8) == 1 &&
                     ql_format_bytes((ql_format)4) == 0 && ql_format_bytes((ql_format)-1) == 0,
                 "format bytes");
        (void)gb;
    }
    qt_end();

    qt_case("raster.h Safety: 'No function here writes outside the band, whatever the input ... invalid bands draw nothing'");
    {
        static uint8_t buf[64 + 4 * 8 * 3 + 64];
        static uint16_t zb[32 + 4 * 8 + 32];
        qt_rng g = { 991 };
        int bad = 0;
        for (uint64_t i = 0; i < qt_scaled(20000) + 200; i++) {
            memset(buf, 0xA5, sizeof buf);
            for (size_t k = 0; k < sizeof zb / 2; k++) zb[k] = 0xA5A5;
            ql_band_init(&b, (ql_format)(i & 3), 8, 12, (int32_t)(qt_u32(&g) % 16) - 2, 4, buf + 64, zb + 32);
            ql_raster_state rs;
            memset(&rs, 0, sizeof rs);
            rs.shading = (ql_shading)(i % 3);
            rs.depth_test = (i & 4) != 0;
            rs.flat_color = rgb(QL_FIX_ONE, 0, QL_FIX_ONE);
            ql_raster_vertex vv[3];
            for (int k = 0; k < 3; k++) {
                vv[k] = rv((i & 8) ? (int32_t)qt_u32(&g) : qt_range(&g, -300, 300), (i & 16) ? (int32_t)qt_u32(&g) : qt_range(&g, -300, 300), (uint16_t)qt_u32(&g));
                vv[k].color = rgb((ql_fix)qt_u32(&g), QL_FIX_ONE, 0);
            }
            ql_raster_triangle(&b, &rs, &vv[0], &vv[1], &vv[2]);
            for (int k = 0; k < 64; k++) bad += buf[k] != 0xA5 || buf[64 + 4 * 8 * 3 + k] != 0xA5;
            for (int k = 0; k < 32; k++) bad += zb[k] != 0xA5A5 || zb[32 + 32 + k] != 0xA5A5;
        }
        QT_CHECK(bad == 0, "%d guard bytes changed", bad);
        uint8_t g8[16];
        memset(g8, 0x11, sizeof g8);
        ql_band inv;
        ql_band_init(&inv, QL_FMT_GRAY8, 4, 4, 0, 4, g8, NULL);
        inv.rows = -1;
        ql_raster_vertex a = rv(0, 0, 0), c = rv(0, 64, 0), e = rv(64, 0, 0);
        uint32_t n = ql_raster_triangle(&inv, &st, &a, &c, &e);
        ql_band_clear(&inv, rgb(0, 0, 0), 0);
        inv.rows = 4;
        inv.stride = 3; /* below width */
        n += ql_raster_triangle(&inv, &st, &a, &c, &e);
        ql_band_fill_rect(&inv, 0, 0, 4, 4, rgb(0, 0, 0));
        int changed = 0;
        for (int k = 0; k < 16; k++) changed += g8[k] != 0x11;
        QT_CHECK(n == 0 && changed == 0, "invalid bands drew: %u pixels, %d bytes changed", n, changed);
    }
    qt_end();

    qt_case("raster.h Bands: 'Drawing into a band gives exactly the pixels of the full frame on those rows' (ql_raster_rows bounds them)");
    {
        static uint8_t full[16 * 3 * 16], part[16 * 3 * 5];
        ql_band fb, pb;
        ql_band_init(&fb, QL_FMT_RGB888, 16, 16, 0, 16, full, NULL);
        ql_band_init(&pb, QL_FMT_RGB888, 16, 16, 6, 5, part, NULL);
        ql_band_clear(&fb, rgb(0, 0, 0), 0);
        ql_band_clear(&pb, rgb(0, 0, 0), 0);
        ql_raster_state gs;
        memset(&gs, 0, sizeof gs);
        gs.shading = QL_SHADE_GOURAUD;
        ql_raster_vertex a = rv(5, 3, 0), c = rv(40, 250, 0), e = rv(250, 77, 0);
        a.color = rgb(QL_FIX_ONE, 0, 0);
        c.color = rgb(0, QL_FIX_ONE, 0);
        e.color = rgb(0, 0, QL_FIX_ONE);
        ql_raster_triangle(&fb, &gs, &a, &c, &e);
        ql_raster_triangle(&pb, &gs, &a, &c, &e);
        QT_CHECK(memcmp(full + 6 * 48, part, sizeof part) == 0, "band rows 6..10 differ from the full frame");
        int32_t r0, r1;
        ql_raster_rows(&a, &c, &e, 16, &r0, &r1);
        QT_CHECK(r0 <= 0 && r1 >= 16 && r1 <= 16, "rows [%d, %d)", r0, r1);
        ql_raster_vertex f0 = rv(0, 40, 0), f1 = rv(0, 70, 0), f2 = rv(100, 50, 0);
        ql_raster_rows(&f0, &f1, &f2, 16, &r0, &r1);
        QT_CHECK(r0 <= 2 && r1 >= 4 && r0 >= 0 && r1 <= 16, "rows of y in [40, 70]/16: [%d, %d)", r0, r1);
    }
    qt_end();
}

typedef struct {
    int32_t next, flushes, W, H, bad;
    ql_frame *f;
} fr_rec;

static void fr_flush_rec(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const void *px)
{
    fr_rec *r = user;
    r->bad += x0 != 0 || x1 != r->W - 1 || y0 != r->next || y1 < y0 || y1 >= r->H || px == NULL;
    r->next = y1 + 1;
    r->flushes++;
    if (r->f)
        ql_frame_flush_done(r->f); /* double buffering: the transfer is complete at once */
}

static void contract_frame(void)
{
    static uint8_t px[2][16 * 3 * 40];
    static ql_frame_band st[64];
    ql_frame f;
    ql_frame_config c;
    fr_rec r;

    qt_case("frame.h: 'bands of band_rows rows (0 means QL_FRAME_DEFAULT_ROWS; a value above H means one band); the last band may be shorter'");
    {
        static const int32_t rows[] = { 0, 1, 7, 16, 39, 40, 41, 1000, INT32_MAX };
        int bad = 0;
        for (unsigned i = 0; i < sizeof rows / sizeof rows[0]; i++) {
            memset(&c, 0, sizeof c);
            c.format = QL_FMT_GRAY8;
            c.width = 16;
            c.height = 40;
            c.band_rows = rows[i];
            c.pixels[0] = px[0];
            c.flush = fr_flush_rec;
            memset(&r, 0, sizeof r);
            r.W = 16;
            r.H = 40;
            c.user = &r;
            int32_t eff = rows[i] == 0 ? QL_FRAME_DEFAULT_ROWS : rows[i] > 40 ? 40 : rows[i];
            bad += ql_frame_init(&f, &c) != 0 || ql_frame_band_count(&f) != (40 + eff - 1) / eff;
            bad += ql_frame_render(&f) != 0 || r.next != 40 || r.bad != 0 || r.flushes != (40 + eff - 1) / eff;
        }
        QT_CHECK(bad == 0, "%d wrong band walks", bad);
        c.band_rows = -1;
        QT_CHECK(ql_frame_init(&f, &c) == -1 && ql_frame_render(&f) == -1, "band_rows -1 accepted");
    }
    qt_end();

    qt_case("frame.h: 'skips a band marked clean; hashes ... skips the flush when equal; ql_frame_invalidate sends everything'");
    {
        memset(&c, 0, sizeof c);
        memset(st, 0, sizeof st);
        c.format = QL_FMT_RGB888;
        c.width = 16;
        c.height = 40;
        c.band_rows = 10;
        c.pixels[0] = px[0];
        c.pixels[1] = px[1];
        c.bands = st;
        c.flush = fr_flush_rec;
        c.clear_color = rgb(QL_FIX_HALF, 0, 0);
        memset(&r, 0, sizeof r);
        r.W = 16;
        r.H = 40;
        c.user = &r;
        QT_CHECK(ql_frame_init(&f, &c) == 0, "init");
        r.f = &f;
        ql_frame_render(&f);
        int first = r.flushes;
        r.next = 0;
        r.flushes = 0;
        ql_frame_render(&f);
        int second = r.flushes, unchanged = f.stats.unchanged;
        ql_frame_mark_clean(&f, 10, 20);
        ql_frame_invalidate(&f);
        r.next = 0;
        r.flushes = 0;
        r.bad = 0;
        ql_frame_render(&f);
        QT_CHECK(first == 4 && second == 0 && unchanged == 4, "first %d, second %d flushes (%d unchanged)", first, second, unchanged);
        QT_CHECK(r.flushes == 3 && f.stats.skipped == 1, "after invalidate + clean: %d flushes, %d skipped", r.flushes, f.stats.skipped);
    }
    qt_end();
}
#endif

/* ------------------------------------------------------------ mesh.h, draw.h */
#if HAVE_DRAW
static void contract_draw(void)
{
    static const ql_vec3 P[4] = { { 0, 0, 0 }, { QL_FIX_ONE, 0, 0 }, { 0, QL_FIX_ONE, 0 }, { 0, 0, QL_FIX_ONE } };
    static const ql_index good[6] = { 0, 1, 2, 0, 2, 3 }, bad_idx[6] = { 0, 1, 2, 0, 2, 4 };
    ql_mesh m = { P, NULL, good, 4, 2 };
    uint32_t bad = 99;

    qt_case("mesh.h: 'Check a mesh once with ql_mesh_validate' (results QL_MESH_OK / ERR_NULL / ERR_COUNT / ERR_INDEX)");
    QT_CHECK(ql_mesh_validate(&m, &bad) == QL_MESH_OK && bad == 0, "good mesh");
    m.indices = bad_idx;
    QT_CHECK(ql_mesh_validate(&m, &bad) == QL_MESH_ERR_INDEX && bad == 1, "bad index: triangle %u", bad);
    m.indices = NULL;
    QT_CHECK(ql_mesh_validate(&m, &bad) == QL_MESH_ERR_NULL && ql_mesh_validate(NULL, &bad) == QL_MESH_ERR_NULL, "NULL arrays");
    m.indices = good;
    m.vertex_count = QL_MESH_MAX_VERTICES + 1;
    QT_CHECK(ql_mesh_validate(&m, &bad) == QL_MESH_ERR_COUNT, "vertex count beyond 16-bit indices");
    m.vertex_count = 4;
    m.triangle_count = QL_MESH_MAX_TRIANGLES + 1;
    QT_CHECK(ql_mesh_validate(&m, &bad) == QL_MESH_ERR_COUNT, "triangle count");
    m.triangle_count = 2;
    qt_end();

    qt_case("mesh.h: 'Generators ... return -1 when a parameter is outside its range or a buffer is too small (nothing is written then)'");
    {
        static ql_vec3 pos[64], nrm[64];
        static ql_index idx[3 * 64];
        ql_mesh out;
        memset(pos, 0x5A, sizeof pos);
        int e = ql_mesh_sphere(&out, pos, nrm, idx, 64, 64, 2, 2, QL_FIX_ONE) + ql_mesh_sphere(&out, pos, nrm, idx, 64, 64, 8, 1, QL_FIX_ONE) +
                ql_mesh_sphere(&out, pos, nrm, idx, 64, 64, 8, 8, 0) + ql_mesh_sphere(&out, pos, nrm, idx, 10, 64, 8, 8, QL_FIX_ONE) +
                ql_mesh_torus(&out, pos, nrm, idx, 64, 64, 4, 4, QL_FIX_ONE, QL_FIX_ONE) + ql_mesh_cube(&out, pos, nrm, idx, 23, 12, QL_FIX_ONE) +
                ql_mesh_cube(&out, pos, nrm, idx, 24, 12, 0);
        int touched = 0;
        for (size_t k = 0; k < sizeof pos; k++) touched += ((uint8_t *)pos)[k] != 0x5A;
        QT_CHECK(e == -7 && touched == 0, "sum of results %d (want -7), %d bytes written", e, touched);
        QT_CHECK(ql_mesh_cube(&out, pos, nrm, idx, 24, 12, QL_FIX_ONE) == 0 && out.vertex_count == 24 && out.triangle_count == 12 &&
                     ql_mesh_validate(&out, NULL) == QL_MESH_OK,
                 "cube");
    }
    qt_end();

    /* a camera at (0, 0, 3) looking at the origin, 16 x 16 */
    ql_mat4 view, proj;
    ql_mat4_look_at(&view, v3(0, 0, 3 * QL_FIX_ONE), v3(0, 0, 0), v3(0, QL_FIX_ONE, 0));
    ql_mat4_perspective(&proj, 8192, QL_FIX_ONE, QL_FIX_ONE / 2, 10 * QL_FIX_ONE);
    ql_light lt;
    memset(&lt, 0, sizeof lt);
    lt.type = QL_LIGHT_DIRECTIONAL;
    lt.position = v3(0, 0, QL_FIX_ONE);
    lt.intensity = rgb(QL_FIX_ONE, QL_FIX_ONE, QL_FIX_ONE);
    ql_scene sc;
    memset(&sc, 0, sizeof sc);
    sc.lights = &lt;
    sc.light_count = 1;
    sc.viewer = v3(0, 0, 3 * QL_FIX_ONE);
    sc.local_viewer = 1;
    sc.ambient = rgb(QL_FIX_ONE / 4, QL_FIX_ONE / 4, QL_FIX_ONE / 4);
    ql_material mat;
    memset(&mat, 0, sizeof mat);
    mat.diffuse = rgb(QL_FIX_ONE, QL_FIX_ONE, QL_FIX_ONE);
    mat.ka = QL_FIX_ONE;
    mat.kd = QL_FIX_ONE;
    /* a quad facing +z (counter-clockwise from the camera), and the same quad wound the other way */
    static const ql_vec3 Q[4] = { { -QL_FIX_ONE / 2, -QL_FIX_ONE / 2, 0 }, { QL_FIX_ONE / 2, -QL_FIX_ONE / 2, 0 },
                                  { QL_FIX_ONE / 2, QL_FIX_ONE / 2, 0 }, { -QL_FIX_ONE / 2, QL_FIX_ONE / 2, 0 } };
    static const ql_index front[6] = { 0, 1, 2, 0, 2, 3 }, back[6] = { 0, 2, 1, 0, 3, 2 }, wild[6] = { 0, 1, 2, 0, 60000, 3 };
    ql_mesh q = { Q, NULL, front, 4, 2 };
    ql_draw_params p;
    memset(&p, 0, sizeof p);
    p.mesh = &q;
    p.view = &view;
    p.proj = &proj;
    p.scene = &sc;
    p.material = &mat;
    p.shading = QL_SHADE_FLAT;
    static uint8_t g[16 * 16];
    static uint16_t zb[16 * 16];
    ql_band band;
    ql_draw_ctx ctx;
    static ql_draw_vertex vb[8];
    static ql_draw_tri tb[8];
#define DRAW(vbuf, tbuf) (memset(g, 0, sizeof g), ql_band_init(&band, QL_FMT_GRAY8, 16, 16, 0, 16, g, zb), \
                          ql_band_clear(&band, rgb(0, 0, 0), QL_DEPTH_FAR), \
                          ql_draw_begin(&ctx, &p, 16, 16, vbuf, 8, tbuf, 8), ql_draw_band(&ctx, &band))

    qt_case("draw.h Culling: 'Back faces (clockwise on screen) are culled unless QL_DRAW_NO_CULL'");
    {
        uint32_t nf = DRAW(vb, tb);
        q.indices = back;
        uint32_t nb = DRAW(vb, tb);
        p.flags = QL_DRAW_NO_CULL;
        uint32_t nb2 = DRAW(vb, tb);
        p.flags = 0;
        q.indices = front;
        QT_CHECK(nf > 20 && nb == 0 && nb2 == nf, "front %u, back %u, back with NO_CULL %u", nf, nb, nb2);
    }
    qt_end();

    qt_case("draw.h Depth: 'the band's depth buffer is tested and written unless QL_DRAW_NO_DEPTH'");
    {
        uint32_t n1 = DRAW(vb, tb);
        uint8_t first[256];
        memcpy(first, g, sizeof first);
        mat.diffuse = rgb(0, 0, 0); /* the same quad in black at the same depths */
        ql_draw_begin(&ctx, &p, 16, 16, vb, 8, tb, 8);
        (void)ql_draw_band(&ctx, &band);
        int same = memcmp(first, g, sizeof first) == 0;
        p.flags = QL_DRAW_NO_DEPTH;
        ql_draw_begin(&ctx, &p, 16, 16, vb, 8, tb, 8);
        (void)ql_draw_band(&ctx, &band);
        int black = 0;
        for (int k = 0; k < 256; k++) black += first[k] != 0 && g[k] == 0;
        p.flags = 0;
        mat.diffuse = rgb(QL_FIX_ONE, QL_FIX_ONE, QL_FIX_ONE);
        QT_CHECK(n1 > 20 && same && black == (int)n1, "depth test: unchanged %d; NO_DEPTH overwrote %d of %u", same, black, n1);
    }
    qt_end();

    qt_case("draw.h: 'Two ways to do the vertex work, same pixels bit for bit' (and NULL scene = black)");
    {
        for (int s = 0; s < 3; s++) {
            p.shading = (ql_shading)s;
            DRAW(vb, tb);
            uint8_t a[256];
            memcpy(a, g, sizeof a);
            DRAW(NULL, NULL);
            QT_CHECK(memcmp(a, g, sizeof a) == 0, "shading %d: per-band work differs from the vertex pass", s);
        }
        p.shading = QL_SHADE_GOURAUD;
        p.scene = NULL;
        uint32_t n = DRAW(vb, tb);
        int lit = 0;
        for (int k = 0; k < 256; k++) lit += g[k] != 0;
        QT_CHECK(n > 0 && lit == 0, "NULL scene: %u pixels, %d not black", n, lit);
        p.scene = &sc;
        p.shading = QL_SHADE_FLAT;
    }
    qt_end();

    qt_case("draw.h Safety: 'Every index is checked against vertex_count at draw time; a triangle with a bad index is skipped'");
    {
        uint32_t n_one;
        q.triangle_count = 1;
        n_one = DRAW(vb, tb);
        q.triangle_count = 2;
        q.indices = wild;
        uint32_t n_wild = DRAW(vb, tb), n_wild2 = DRAW(NULL, NULL);
        q.indices = front;
        QT_CHECK(n_wild == n_one && n_wild2 == n_one, "bad triangle drawn: %u / %u vs %u", n_wild, n_wild2, n_one);
    }
    qt_end();

    qt_case("draw.h: 'Whole-mesh rejection: a mesh entirely outside draws nothing'");
    {
        ql_mat4 far;
        ql_mat4_translate(&far, v3(0, 100 * QL_FIX_ONE, 0));
        p.model = &far;
        uint32_t n = DRAW(vb, tb);
        QT_CHECK(n == 0 && !ctx.visible, "mesh far outside: %u pixels, visible %d", n, ctx.visible);
        p.model = NULL;
        DRAW(vb, tb);
        QT_CHECK(ctx.visible, "NULL model (identity) rejected");
    }
    qt_end();

    qt_case("draw.h Memory: 'sizeof(ql_draw_vertex) = 36 bytes per vertex, sizeof(ql_draw_tri) = 8 bytes per triangle'");
    (void)QT_CHECK(sizeof(ql_draw_vertex) == 36 && sizeof(ql_draw_tri) == 8, "%zu, %zu", sizeof(ql_draw_vertex), sizeof(ql_draw_tri));
    qt_end();

    qt_case("mesh.h: 'normals may be NULL: vertices then have a zero normal (lit by the ambient term only in Gouraud and Phong)'");
    {
        int nbad = 0, lit = 0;
        for (int s2 = 1; s2 < 3; s2++) {
            p.shading = (ql_shading)s2;
            DRAW(vb, tb); /* q has no normals; ambient 0.25 * ka 1 * Od 1 -> gray round(255/4) = 64 */
            for (int k = 0; k < 256; k++) {
                lit += g[k] != 0;
                nbad += g[k] != 0 && g[k] != 64;
            }
        }
        p.shading = QL_SHADE_FLAT;
        QT_CHECK(lit > 20 && nbad == 0, "%d of %d pixels not the ambient level", nbad, lit);
    }
    qt_end();
#undef DRAW
}
#endif

int main(void)
{
    contract_qlight();
    contract_config();
    contract_fix();
    contract_vec();
    contract_pow();
    contract_light();
#if HAVE_TRIG
    contract_trig();
#endif
#if HAVE_MAT
    contract_mat();
#endif
#if HAVE_RASTER
    contract_raster();
    contract_frame();
#endif
#if HAVE_DRAW
    contract_draw();
#endif
#if HAVE_PANEL
    contract_panel();
#endif
    return qt_summary();
}
