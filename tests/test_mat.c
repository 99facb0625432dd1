/*
 * tests/test_mat.c - trig, 4x4 transforms, the normal matrix, clipping and
 * the viewport against exact (128-bit integer) and double references.
 *
 * - ql_sin / ql_cos: exhaustive over all 65536 angles against sin() in
 *   double; the bound is 1.5 LSB (header), the measured maximum is printed.
 * - mul / transform: every element is the exact sum of products rounded to
 *   nearest (ties away from zero) and saturated: judged with __int128.
 * - rotations, look-at, perspective: against double formulas.
 * - normal matrix: under non-uniform scale, rotation and mirroring the
 *   transformed normal stays perpendicular to transformed tangents and
 *   matches the double inverse-transpose direction.
 * - clipping: cases with 0..3 vertices behind the near plane, shared-edge
 *   consistency, outputs on the right side of every plane and equal to the
 *   barycentric blend of the inputs.
 * - wild input: random int32 matrices and vectors (UBSan run checks UB).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qtest.h"
#include <qlight/qlight.h>
#include <qlight/trig.h>
#include <qlight/mat.h>
#include "../src/ql_geom.h"   /* the internal fast rows, judged here directly */

#define SEED 0x3A7C0FFEE2026ull

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

static const double TAU = 6.283185307179586476925286766559;

static double fx(ql_fix v) { return (double)v / 65536.0; }
static ql_fix tofix(double d) { return (ql_fix)lround(d * 65536.0); }

/* Exact Q32 sum -> Q16 rounded to nearest (ties away), saturated. */
static int32_t round_sat(i128 s)
{
    int neg = s < 0;
    i128 m = neg ? -s : s;
    m = (m + 32768) >> 16;
    if (neg) m = -m;
    if (m > INT32_MAX) return INT32_MAX;
    if (m < INT32_MIN) return INT32_MIN;
    return (int32_t)m;
}

static int32_t cl(int32_t v) { return v == INT32_MIN ? -INT32_MAX : v; }

static int32_t rnd_fix(qt_rng *r)
{
    uint32_t u = qt_u32(r);
    unsigned k = qt_u32(r) % 32u;
    int32_t m = (int32_t)((u >> 1) >> k);
    if ((qt_u32(r) & 0xFFu) == 0)
        return (qt_u32(r) & 1u) ? INT32_MIN : INT32_MAX;
    return (u & 1u) ? -m : m;
}

static void test_trig(void)
{
    double maxe = 0, maxc = 0;
    int32_t worst = 0;
    int a;
    qt_case("trig: ql_sin/ql_cos exhaustive over 65536 angles, bound 1.5 LSB");
    for (a = 0; a < 65536; a++) {
        double es = sin(TAU * a / 65536.0) * 65536.0, ec = cos(TAU * a / 65536.0) * 65536.0;
        double e1 = fabs(ql_sin(a) - es), e2 = fabs(ql_cos(a) - ec);
        if (e1 > maxe) { maxe = e1; worst = a; }
        if (e2 > maxc) maxc = e2;
        QT_CHECK(e1 < 1.5 && e2 < 1.5, "angle %d: sin %d (%.3f) cos %d (%.3f)", a,
                 ql_sin(a), es, ql_cos(a), ec);
        QT_CHECK(ql_sin(a) >= -65536 && ql_sin(a) <= 65536, "range at %d", a);
    }
    QT_CHECK(ql_sin(0) == 0 && ql_sin(16384) == 65536 && ql_sin(32768) == 0 &&
             ql_sin(49152) == -65536 && ql_cos(0) == 65536, "exact quadrant points");
    printf("  sin max error %.4f LSB (at angle %d), cos max error %.4f LSB, bound 1.5\n",
           maxe, worst, maxc);
    qt_end();

    qt_case("trig: any int32 wraps modulo 65536");
    {
        qt_rng r = { SEED };
        int i;
        int32_t edge[] = { INT32_MIN, INT32_MAX, -1, -16384, 65536, -65536, INT32_MIN + 16383 };
        for (i = 0; i < (int)(sizeof edge / sizeof edge[0]); i++) {
            int32_t v = edge[i], w = (int32_t)((uint32_t)v & 0xFFFFu);
            QT_CHECK(ql_sin(v) == ql_sin(w) && ql_cos(v) == ql_cos(w), "wrap %d", v);
        }
        for (i = 0; i < 100000; i++) {
            int32_t v = (int32_t)qt_u32(&r), w = (int32_t)((uint32_t)v & 0xFFFFu);
            if (!QT_CHECK(ql_sin(v) == ql_sin(w) && ql_cos(v) == ql_cos(w), "wrap %d", v))
                break;
        }
        /* Symmetries that hold exactly by construction of the quadrant table. */
        for (i = 0; i < 65536; i++)
            if (!QT_CHECK(ql_sin(-i) == -ql_sin(i) && ql_cos(-i) == ql_cos(i), "symmetry %d", i))
                break;
    }
    qt_end();
}

/* A viewport of 1..max pixels each way (width drawn first). */
static ql_viewport rnd_viewport(qt_rng *r, int32_t max)
{
    ql_viewport vp;
    vp.width = qt_range(r, 1, max);
    vp.height = qt_range(r, 1, max);
    return vp;
}

/* A clip-space point inside the view volume of w (x, y, z drawn in order). */
static ql_vec4 rnd_clip_in(qt_rng *r, ql_fix w)
{
    ql_vec4 c;
    c.x = qt_range(r, -w, w);
    c.y = qt_range(r, -w, w);
    c.z = qt_range(r, -w, w);
    c.w = w;
    return c;
}

static void rnd_mat(qt_rng *r, ql_mat4 *m, int wild)
{
    int i, j;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            m->m[i][j] = wild ? rnd_fix(r) : qt_range(r, -4 * 65536, 4 * 65536);
}

static void test_mul_transform(void)
{
    qt_rng r = { SEED + 1 };
    int n, i, j, k, wild;
    qt_case("mat4: mul and transform exact-then-rounded-once, saturating (random, wild int32)");
    for (wild = 0; wild < 2; wild++)
        for (n = 0; n < (int)qt_scaled(20000); n++) {
            ql_mat4 a, b, c, c2;
            ql_vec3 p;
            p.x = wild ? rnd_fix(&r) : qt_range(&r, -8 * 65536, 8 * 65536);
            p.y = wild ? rnd_fix(&r) : qt_range(&r, -8 * 65536, 8 * 65536);
            p.z = wild ? rnd_fix(&r) : qt_range(&r, -8 * 65536, 8 * 65536);
            ql_vec4 t;
            ql_vec3 tp;
            int bad = 0;
            rnd_mat(&r, &a, wild);
            rnd_mat(&r, &b, wild);
            ql_mat4_mul(&c, &a, &b);
            for (i = 0; i < 4; i++)
                for (j = 0; j < 4; j++) {
                    i128 s = 0;
                    for (k = 0; k < 4; k++)
                        s += (i128)cl(a.m[i][k]) * cl(b.m[k][j]);
                    bad += c.m[i][j] != round_sat(s);
                }
            /* aliasing: out == a */
            c2 = a;
            ql_mat4_mul(&c2, &c2, &b);
            bad += memcmp(&c2, &c, sizeof c) != 0;
            t = ql_mat4_transform(&a, p);
            tp = ql_mat4_transform_point(&a, p);
            for (i = 0; i < 4; i++) {
                i128 s = (i128)cl(a.m[i][0]) * cl(p.x) + (i128)cl(a.m[i][1]) * cl(p.y) +
                         (i128)cl(a.m[i][2]) * cl(p.z) + (i128)cl(a.m[i][3]) * 65536;
                int32_t got = i == 0 ? t.x : i == 1 ? t.y : i == 2 ? t.z : t.w;
                bad += got != round_sat(s);
            }
            bad += tp.x != t.x || tp.y != t.y || tp.z != t.z;
            if (!QT_CHECK(bad == 0, "case %d (wild %d): %d mismatches", n, wild, bad))
                break;
        }
    qt_end();
}

/* The internal transform rows: general, 2^30 fast path, 2^22 split path:
 * every one equal to the exact value rounded once, ties away from zero. */
static void test_rows(void)
{
    qt_rng r = { SEED + 11 };
    long n, fast = 0, tiny = 0;
    qt_case("rows: the three exact row paths (general, < 2^30, < 2^22 split) agree with __int128");
    for (n = 0; n < (long)qt_scaled(2000000); n++) {
        int32_t m[4], p[3];
        int k, lim = (int)(n % 3);
        ql__split ms[4], ps[3];
        i128 s3, s4;
        int32_t want3, want4;
        bool f30, f22;
        for (k = 0; k < 4; k++) {
            int32_t v = lim == 0 ? rnd_fix(&r) : lim == 1 ? qt_range(&r, -(1 << 30), 1 << 30)
                                                          : qt_range(&r, -(1 << 22) + 1, (1 << 22) - 1);
            if (qt_u32(&r) % 16u == 0) v = (int32_t)(qt_u32(&r) % 3u) * 32768 - 32768;  /* ties */
            m[k] = v;
            if (k < 3) p[k] = lim == 2 ? qt_range(&r, -(1 << 22) + 1, (1 << 22) - 1) : rnd_fix(&r);
        }
        if (n % 5 == 0) { p[0] = 32768; p[1] = 0; p[2] = 0; m[1] = m[2] = 0; m[3] = 0; }   /* exact halves */
        s3 = (i128)cl(m[0]) * cl(p[0]) + (i128)cl(m[1]) * cl(p[1]) + (i128)cl(m[2]) * cl(p[2]);
        s4 = s3 + (i128)cl(m[3]) * 65536;
        want3 = round_sat(s3);
        want4 = round_sat(s4);
        f30 = ql__all_small(m, 4) && ql__all_small(p, 3);
        f22 = ql__small22(m[0]) && ql__small22(m[1]) && ql__small22(m[2]) && ql__small22(m[3]) &&
              ql__small22(p[0]) && ql__small22(p[1]) && ql__small22(p[2]);
        fast += f30;
        tiny += f22;
        if (!QT_CHECK(ql__row4(m, p[0], p[1], p[2], false) == want4 && ql__row3(m, p[0], p[1], p[2], false) == want3,
                      "general row %ld", n)) break;
        if (f30 && !QT_CHECK(ql__row4(m, p[0], p[1], p[2], true) == want4 && ql__row3(m, p[0], p[1], p[2], true) == want3,
                             "2^30 row %ld: %d want %d", n, ql__row4(m, p[0], p[1], p[2], true), want4)) break;
        if (f22) {
            for (k = 0; k < 4; k++) ms[k] = ql__split16(m[k]);
            for (k = 0; k < 3; k++) ps[k] = ql__split16(p[k]);
            if (!QT_CHECK(ql__row_small(ms, ps, true) == want4 && ql__row_small(ms, ps, false) == want3,
                          "split row %ld: %d want %d (m %d %d %d %d p %d %d %d)", n, ql__row_small(ms, ps, true), want4,
                          m[0], m[1], m[2], m[3], p[0], p[1], p[2])) break;
        }
    }
    /* Each fast path must carry a good share of the cases, at any QL_TEST_SCALE. */
    QT_CHECK(fast > n / 10 && tiny > n / 10, "paths exercised: %ld fast, %ld split", fast, tiny);
    printf("  %ld rows: %ld through the 2^30 path, %ld through the split path, all exact\n", n, fast, tiny);
    qt_end();
}

static double maxdiff_mat(const ql_mat4 *m, double d[4][4])
{
    double e = 0;
    int i, j;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            double x = fabs(m->m[i][j] - d[i][j] * 65536.0);
            if (x > e) e = x;
        }
    return e;
}

static void test_builders(void)
{
    qt_rng r = { SEED + 2 };
    double worst_rot = 0, worst_persp = 0, worst_look = 0;
    int n;
    qt_case("mat4: translate/scale/rotations/look-at/perspective vs double");
    {
        ql_mat4 m;
        ql_vec3 t = { 65536, -2 * 65536, 3 * 65536 }, p = { 1000, 2000, -3000 };
        ql_vec4 q;
        ql_mat4_translate(&m, t);
        q = ql_mat4_transform(&m, p);
        QT_CHECK(q.x == 66536 && q.y == -129072 && q.z == 193608 && q.w == 65536, "translate");
        ql_mat4_scale(&m, t);
        q = ql_mat4_transform(&m, p);
        QT_CHECK(q.x == 1000 && q.y == -4000 && q.z == -9000 && q.w == 65536, "scale");
        /* rotate_x by 90 degrees: y -> z, z -> -y (counter-clockwise from +x). */
        ql_mat4_rotate_x(&m, 16384);
        q = ql_mat4_transform(&m, p);
        QT_CHECK(q.x == 1000 && q.y == 3000 && q.z == 2000, "rotate_x 90: %d %d %d", q.x, q.y, q.z);
        ql_mat4_rotate_y(&m, 16384);   /* z -> x, x -> -z */
        q = ql_mat4_transform(&m, p);
        QT_CHECK(q.x == -3000 && q.y == 2000 && q.z == -1000, "rotate_y 90: %d %d %d", q.x, q.y, q.z);
        ql_mat4_rotate_z(&m, 16384);   /* x -> y, y -> -x */
        q = ql_mat4_transform(&m, p);
        QT_CHECK(q.x == -2000 && q.y == 1000 && q.z == -3000, "rotate_z 90: %d %d %d", q.x, q.y, q.z);
    }
    for (n = 0; n < 2000; n++) {
        ql_angle a = (ql_angle)qt_u32(&r);
        double th = TAU * ((uint32_t)a & 0xFFFFu) / 65536.0, c = cos(th), s = sin(th);
        double dx[4][4] = { {1,0,0,0}, {0,c,-s,0}, {0,s,c,0}, {0,0,0,1} };
        double dy[4][4] = { {c,0,s,0}, {0,1,0,0}, {-s,0,c,0}, {0,0,0,1} };
        double dz[4][4] = { {c,-s,0,0}, {s,c,0,0}, {0,0,1,0}, {0,0,0,1} };
        ql_mat4 m;
        double e;
        ql_mat4_rotate_x(&m, a); e = maxdiff_mat(&m, dx); if (e > worst_rot) worst_rot = e;
        ql_mat4_rotate_y(&m, a); e = maxdiff_mat(&m, dy); if (e > worst_rot) worst_rot = e;
        ql_mat4_rotate_z(&m, a); e = maxdiff_mat(&m, dz); if (e > worst_rot) worst_rot = e;
    }
    QT_CHECK(worst_rot < 1.5, "rotation element error %.3f LSB", worst_rot);
    for (n = 0; n < 2000; n++) {
        ql_angle fov = qt_range(&r, 2000, 30000);
        ql_fix aspect = qt_range(&r, 20000, 200000);
        ql_fix zn = qt_range(&r, 3000, 3 * 65536), zf = zn + qt_range(&r, 1000, 200 * 65536);
        double f = 1.0 / tan(TAU * (fov / 2) / 65536.0), dn = fx(zn), df = fx(zf);
        double d[4][4] = { { f / fx(aspect), 0, 0, 0 }, { 0, f, 0, 0 },
                           { 0, 0, (df + dn) / (dn - df), 2 * df * dn / (dn - df) },
                           { 0, 0, -1, 0 } };
        ql_mat4 m;
        double e;
        ql_mat4_perspective(&m, fov, aspect, zn, zf);
        /* relative to the magnitude of f (cot inherits the sin/cos error). */
        e = maxdiff_mat(&m, d) / (1.0 + f * f / fx(aspect));
        if (e > worst_persp) worst_persp = e;
    }
    QT_CHECK(worst_persp < 4.0, "perspective error %.3f LSB (scaled by 1 + f^2/aspect)", worst_persp);
    for (n = 0; n < 2000; n++) {
        double ex = qt_range(&r, -10 * 65536, 10 * 65536), ey = qt_range(&r, -10 * 65536, 10 * 65536),
               ez = qt_range(&r, -10 * 65536, 10 * 65536);
        ql_vec3 eye = { (ql_fix)ex, (ql_fix)ey, (ql_fix)ez }, tgt = { 0, 0, 0 }, up = { 0, 65536, 0 };
        double e[3] = { ex / 65536, ey / 65536, ez / 65536 }, fl, f[3], s[3], u[3], sl;
        double d[4][4];
        ql_mat4 m;
        int k;
        fl = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        if (fl < 0.5 || fabs(e[1]) > 0.95 * fl) continue;
        for (k = 0; k < 3; k++) f[k] = -e[k] / fl;
        s[0] = -f[2]; s[1] = 0; s[2] = f[0];  /* f x (0,1,0) */
        sl = sqrt(s[0] * s[0] + s[2] * s[2]);
        s[0] /= sl; s[2] /= sl;
        u[0] = s[1] * f[2] - s[2] * f[1]; u[1] = s[2] * f[0] - s[0] * f[2]; u[2] = s[0] * f[1] - s[1] * f[0];
        for (k = 0; k < 3; k++) { d[0][k] = s[k]; d[1][k] = u[k]; d[2][k] = -f[k]; d[3][k] = 0; }
        d[0][3] = -(s[0] * e[0] + s[1] * e[1] + s[2] * e[2]);
        d[1][3] = -(u[0] * e[0] + u[1] * e[1] + u[2] * e[2]);
        d[2][3] = (f[0] * e[0] + f[1] * e[1] + f[2] * e[2]);
        d[3][3] = 1;
        QT_CHECK(ql_mat4_look_at(&m, eye, tgt, up) == 0, "look_at rc");
        {
            double x = maxdiff_mat(&m, d);
            if (x > worst_look) worst_look = x;
        }
    }
    QT_CHECK(worst_look < 40.0, "look_at error %.3f LSB (translation column scales with |eye| <= 17)", worst_look);
    {
        ql_mat4 m;
        ql_vec3 eye = { 0, 0, 3 << 16 }, tgt = { 0, 0, 0 }, up = { 0, 65536, 0 }, par = { 0, 0, 65536 };
        ql_vec4 q;
        QT_CHECK(ql_mat4_look_at(&m, eye, tgt, up) == 0, "look_at sphere camera");
        q = ql_mat4_transform(&m, tgt);
        QT_CHECK(q.x == 0 && q.y == 0 && q.z == -3 * 65536, "target -> (0,0,-3): %d %d %d", q.x, q.y, q.z);
        QT_CHECK(ql_mat4_look_at(&m, eye, eye, up) == -1, "eye == target -> -1");
        QT_CHECK(ql_mat4_look_at(&m, eye, tgt, par) == -1, "up parallel -> -1");
        q = ql_mat4_transform(&m, tgt);
        QT_CHECK(q.z == -3 * 65536, "fallback up still looks at the target: z %d", q.z);
    }
    printf("  rotation %.3f LSB, perspective %.3f (scaled), look-at %.3f LSB\n",
           worst_rot, worst_persp, worst_look);
    qt_end();
}

/* Double inverse-transpose of the upper 3x3. */
static void inv_t(double a[3][3], double o[3][3])
{
    double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                 a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                 a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            o[i][j] = (a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1]) / det;
        }
}

static void test_normal_matrix(void)
{
    qt_rng r = { SEED + 3 };
    double worst_ang = 0, worst_perp = 0;
    int n, flips = 0;
    qt_case("normal matrix: inverse-transpose under non-uniform scale, rotation, mirroring");
    for (n = 0; n < (int)qt_scaled(20000); n++) {
        ql_mat4 s, rx, ry, t, m;
        ql_mat3 nm;
        ql_vec3 sc, tr;
        sc.x = qt_range(&r, 6554, 4 << 16);
        sc.y = qt_range(&r, 6554, 4 << 16);
        sc.z = qt_range(&r, 6554, 4 << 16);
        tr.x = qt_range(&r, -65536, 65536);
        tr.y = 0;
        tr.z = qt_range(&r, -65536, 65536);
        double a[3][3], it[3][3];
        int i, j;
        if (n % 4 == 3) { sc.y = -sc.y; flips++; }
        ql_mat4_scale(&s, sc);
        ql_mat4_rotate_x(&rx, (ql_angle)qt_u32(&r));
        ql_mat4_rotate_y(&ry, (ql_angle)qt_u32(&r));
        ql_mat4_translate(&t, tr);
        ql_mat4_mul(&m, &rx, &s);
        ql_mat4_mul(&m, &ry, &m);
        ql_mat4_mul(&m, &t, &m);
        if (!QT_CHECK(ql_mat4_normal_matrix(&nm, &m) == 0, "rc"))
            break;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                a[i][j] = fx(m.m[i][j]);
        inv_t(a, it);
        {
            /* random unit normal and a tangent perpendicular to it */
            double nn[3] = { qt_range(&r, -65536, 65536), qt_range(&r, -65536, 65536), qt_range(&r, -65536, 65536) };
            double l = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]), tg[3], en[3], gl[3], mt[3];
            ql_vec3 qn;
            ql_vec3 got;
            double dot = 0, gl_l = 0, en_l = 0, mt_l = 0, perp = 0;
            if (l < 1000) continue;
            for (i = 0; i < 3; i++) nn[i] /= l;
            tg[0] = nn[1]; tg[1] = -nn[0]; tg[2] = 0;   /* perpendicular */
            qn.x = tofix(nn[0]); qn.y = tofix(nn[1]); qn.z = tofix(nn[2]);
            got = ql_mat3_transform(&nm, qn);
            for (i = 0; i < 3; i++) {
                en[i] = it[i][0] * nn[0] + it[i][1] * nn[1] + it[i][2] * nn[2];
                mt[i] = a[i][0] * tg[0] + a[i][1] * tg[1] + a[i][2] * tg[2];
            }
            gl[0] = fx(got.x); gl[1] = fx(got.y); gl[2] = fx(got.z);
            for (i = 0; i < 3; i++) {
                dot += gl[i] * en[i]; gl_l += gl[i] * gl[i]; en_l += en[i] * en[i];
                mt_l += mt[i] * mt[i]; perp += gl[i] * mt[i];
            }
            dot /= sqrt(gl_l * en_l);
            perp /= sqrt(gl_l * mt_l);
            {
                double ang = acos(dot > 1 ? 1 : dot);
                if (!QT_CHECK(dot > 0, "normal flipped (case %d, dot %f)", n, dot)) break;
                if (ang > worst_ang) worst_ang = ang;
                if (fabs(perp) > worst_perp) worst_perp = fabs(perp);
            }
        }
    }
    QT_CHECK(worst_ang < 2e-3, "direction error %.3g rad", worst_ang);
    QT_CHECK(worst_perp < 2e-3, "perpendicularity %.3g", worst_perp);
    printf("  worst direction error %.3g rad, worst |cos(normal, tangent)| %.3g (%d mirrored cases)\n",
           worst_ang, worst_perp, flips);
    {
        /* rank-1 and zero */
        ql_mat4 z;
        ql_mat3 nm;
        ql_vec3 sc = { 65536, 0, 0 };
        ql_mat4_scale(&z, sc);
        QT_CHECK(ql_mat4_normal_matrix(&nm, &z) == -1, "rank 1 -> -1");
        QT_CHECK(nm.m[0][0] == 0 && nm.m[2][2] == 0, "rank 1 -> zero matrix");
        sc.y = 65536;   /* rank 2: flatten z; the normal becomes +-z */
        ql_mat4_scale(&z, sc);
        QT_CHECK(ql_mat4_normal_matrix(&nm, &z) == 0 && nm.m[2][2] != 0 && nm.m[0][0] == 0,
                 "rank 2 keeps the flattened normal");
    }
    qt_end();
}

static ql_vec4 v4(double x, double y, double z, double w)
{
    ql_vec4 v = { tofix(x), tofix(y), tofix(z), tofix(w) };
    return v;
}

/* Clip-space triangle of a perspective camera: w = -z_eye, z = a z_eye + b. */
static ql_vec4 eye_to_clip(double x, double y, double z)
{
    double n = 0.5, f = 20, a = (f + n) / (n - f), b = 2 * f * n / (n - f);
    return v4(x, y, a * z + b, -z);
}

static void test_clip(void)
{
    qt_rng r = { SEED + 4 };
    int n, counts[10] = {0};
    uint32_t guard_n = 0, guard_max = 0;
    qt_case("clip: near plane (0..3 vertices behind), every plane, barycentric consistency");
    {
        ql_vec4 t[3];
        ql_clip_vertex o[QL_CLIP_MAX_VERTS];
        unsigned k;
        t[0] = eye_to_clip(0, 0, -2); t[1] = eye_to_clip(1, 0, -2); t[2] = eye_to_clip(0, 1, -2);
        k = ql_clip_triangle(t, QL_CLIP_NEAR, 0, o);
        QT_CHECK(k == 3 && memcmp(&o[0].pos, &t[0], sizeof t[0]) == 0 && o[1].b[1] == 65536, "in front: unchanged (%u)", k);
        t[0] = eye_to_clip(0, 0, 1); t[1] = eye_to_clip(1, 0, 1); t[2] = eye_to_clip(0, 1, -0.2);
        QT_CHECK(ql_clip_triangle(t, QL_CLIP_NEAR, 0, o) == 0, "behind: nothing");
        t[0] = eye_to_clip(0, 0, 1); t[1] = eye_to_clip(1, 0, -2); t[2] = eye_to_clip(0, 1, -2);
        QT_CHECK((k = ql_clip_triangle(t, QL_CLIP_NEAR, 0, o)) == 4, "one behind: 4 vertices (2 triangles), got %u", k);
        t[0] = eye_to_clip(0, 0, 1); t[1] = eye_to_clip(1, 0, 1); t[2] = eye_to_clip(0, 1, -2);
        QT_CHECK((k = ql_clip_triangle(t, QL_CLIP_NEAR, 0, o)) == 3, "two behind: 3 vertices, got %u", k);
        /* exactly on the plane counts as inside */
        t[0] = v4(0, 0, -1, 1); t[1] = v4(1, 0, -1, 1); t[2] = v4(0, 1, -1, 1);
        QT_CHECK(ql_clip_triangle(t, QL_CLIP_NEAR, 0, o) == 3, "on the plane: kept");
    }
    for (n = 0; n < (int)qt_scaled(100000); n++) {
        ql_vec4 t[3];
        ql_clip_vertex o[QL_CLIP_MAX_VERTS];
        unsigned planes = n % 2 ? QL_CLIP_NEAR : QL_CLIP_ALL, k, i;
        ql_fix g = n % 3 ? 2 * 65536 : 65536;
        int bad = 0;
        for (i = 0; i < 3; i++)
            t[i] = eye_to_clip(qt_range(&r, -5 * 65536, 5 * 65536) / 65536.0,
                               qt_range(&r, -5 * 65536, 5 * 65536) / 65536.0,
                               qt_range(&r, -30 * 65536, 5 * 65536) / 65536.0);
        {
            /* The draw call's clipping (draw.c: every plane, its guard
             * band) on the largest screen: scene vertices stay below 2^25
             * subpixels, so the draw call never needs the raster's clipping
             * of huge triangles (it clamps a vertex beyond, which only
             * rounding near w = 0 with huge clip coordinates makes). */
            unsigned kd = ql_clip_triangle(t, QL_CLIP_ALL, (ql_fix)QL_DRAW_GUARD * QL_FIX_ONE, o);
            for (i = 0; i < kd; i++) {
                ql_viewport vp = { QL_SCREEN_MAX, QL_SCREEN_MAX };
                ql_screen_pos s = ql_viewport_map(&vp, o[i].pos);
                uint32_t ax = s.x < 0 ? 0u - (uint32_t)s.x : (uint32_t)s.x;
                uint32_t ay = s.y < 0 ? 0u - (uint32_t)s.y : (uint32_t)s.y;
                if (ax > guard_max) guard_max = ax;
                if (ay > guard_max) guard_max = ay;
                guard_n++;
            }
        }
        k = ql_clip_triangle(t, planes, g, o);
        bad += k == 1 || k == 2 || k > QL_CLIP_MAX_VERTS || (planes == QL_CLIP_NEAR && k > 4);
        counts[k < 10 ? k : 9]++;
        for (i = 0; i < k && i < QL_CLIP_MAX_VERTS; i++) {
            ql_vec4 p = o[i].pos;
            double bx = 0, by = 0, bz = 0, bw = 0, bs = fx(o[i].b[0]) + fx(o[i].b[1]) + fx(o[i].b[2]);
            unsigned c;
            int j;
            for (j = 0; j < 3; j++) {
                bx += fx(o[i].b[j]) * fx(t[j].x); by += fx(o[i].b[j]) * fx(t[j].y);
                bz += fx(o[i].b[j]) * fx(t[j].z); bw += fx(o[i].b[j]) * fx(t[j].w);
            }
            /* within 8 LSB * scale of the blend of the inputs */
            if (fabs(bs - 1) > 8.0 / 65536) { bad++; printf("  bsum %f\n", bs); }
            if (fabs(bx - fx(p.x)) > 1e-3 || fabs(by - fx(p.y)) > 1e-3 ||
                   fabs(bz - fx(p.z)) > 1e-3 || fabs(bw - fx(p.w)) > 1e-3) printf("  blend %f %f %f %f vs %f %f %f %f\n", bx,by,bz,bw,fx(p.x),fx(p.y),fx(p.z),fx(p.w));
            bad += fabs(bx - fx(p.x)) > 1e-3 || fabs(by - fx(p.y)) > 1e-3 ||
                   fabs(bz - fx(p.z)) > 1e-3 || fabs(bw - fx(p.w)) > 1e-3;
            /* inside every plane to within a few LSB of rounding */
            {
                ql_vec4 q = p;
                q.w += 4;
                q.w = q.w < 0 ? 0 : q.w;
                c = ql_clip_outcode(q, planes & (QL_CLIP_NEAR | QL_CLIP_FAR), g);
                bad += c != 0;
                if (c) printf("  outcode %x: %d %d %d %d\n", c, p.x, p.y, p.z, p.w);
                if (planes & QL_CLIP_GUARD) {
                    double lim = fx(g) * fx(p.w) + 8.0 / 65536;
                    bad += fabs(fx(p.x)) > lim || fabs(fx(p.y)) > lim;
                    if (fabs(fx(p.x)) > lim || fabs(fx(p.y)) > lim) printf("  guard %d %d %d %d g %d\n", p.x, p.y, p.z, p.w, g);
                }
            }
        }
        if (!QT_CHECK(bad == 0, "case %d: %d problems (k=%u)", n, bad, k))
            break;
    }
    printf("  polygon sizes over random triangles: 0:%d 3:%d 4:%d 5:%d 6:%d 7:%d 8+:%d\n",
           counts[0], counts[3], counts[4], counts[5], counts[6], counts[7], counts[8] + counts[9]);
    QT_CHECK(counts[0] > 0 && counts[3] > 0 && counts[4] > 0 && counts[5] > 0, "cases exercised");
    printf("  draw-call clipping, %u vertices on a %d x %d screen: largest |x|, |y| %u subpixels (bound 2^25 = %u)\n",
           guard_n, QL_SCREEN_MAX, QL_SCREEN_MAX, guard_max, 1u << 25);
    QT_CHECK(guard_n > 1000 && guard_max < (1u << 25), "draw-call clipping inside 2^25 subpixels");
    {
        /* Shared edge: two triangles sharing an edge crossing the plane get identical cut points. */
        ql_vec4 a = eye_to_clip(0.3, 0.2, 1.0), b = eye_to_clip(-0.4, 0.1, -3.0);
        ql_vec4 t1[3], t2[3];
        ql_clip_vertex o1[QL_CLIP_MAX_VERTS], o2[QL_CLIP_MAX_VERTS];
        unsigned k1, k2, i, j, shared = 0;
        t1[0] = a; t1[1] = b; t1[2] = eye_to_clip(1, 1, -2);
        t2[0] = b; t2[1] = a; t2[2] = eye_to_clip(-1, -1, -2);
        k1 = ql_clip_triangle(t1, QL_CLIP_NEAR, 0, o1);
        k2 = ql_clip_triangle(t2, QL_CLIP_NEAR, 0, o2);
        for (i = 0; i < k1; i++)
            for (j = 0; j < k2; j++)
                shared += memcmp(&o1[i].pos, &o2[j].pos, sizeof(ql_vec4)) == 0;
        QT_CHECK(shared == 2, "shared edge: %u identical points (want 2: b and the cut)", shared);
    }
    qt_end();

    qt_case("clip: wild int32 clip coordinates");
    for (n = 0; n < (int)qt_scaled(100000); n++) {
        ql_vec4 t[3];
        ql_clip_vertex o[QL_CLIP_MAX_VERTS];
        unsigned k, i;
        for (i = 0; i < 3; i++) {
            t[i].x = rnd_fix(&r); t[i].y = rnd_fix(&r); t[i].z = rnd_fix(&r); t[i].w = rnd_fix(&r);
        }
        k = ql_clip_triangle(t, QL_CLIP_ALL, rnd_fix(&r), o);
        if (!QT_CHECK(k == 0 || (k >= 3 && k <= QL_CLIP_MAX_VERTS), "k=%u", k)) break;
        for (i = 0; i < k; i++) {
            ql_viewport vp = { 240, 240 };
            ql_screen_pos s = ql_viewport_map(&vp, o[i].pos);
            if (!QT_CHECK(s.depth <= 65535, "depth %u", s.depth)) break;
        }
    }
    qt_end();
}

/* The viewport mapping exactly as mat.h documents it, in __int128. */
static int32_t ref_ndc(int32_t c, uint32_t w)
{
    int e = __builtin_clz(w);
    u128 wn = (u128)w << e;
    u128 r = (((u128)0x7FFFFFFFu) << 32) / wn;
    u128 p = (u128)(uint32_t)(c == INT32_MIN ? INT32_MAX : (c < 0 ? -c : c)) * r;
    int s = 47 - e;
    u128 q = (p + ((u128)1 << (s - 1))) >> s;
    if (q > 0x7FFFFFFF) q = c < 0 ? 0x80000000u : 0x7FFFFFFF;
    return c < 0 ? (q == 0x80000000u ? INT32_MIN : -(int32_t)q) : (int32_t)q;
}

static int32_t ref_screen(int32_t ndc, int32_t k)
{
    i128 t = ((i128)(ndc == INT32_MIN ? -INT32_MAX : ndc) + 65536) * k;
    int neg = t < 0;
    i128 m = neg ? -t : t;
    m = (m + 4096) >> 13;
    if (m > INT32_MAX) m = neg ? (i128)INT32_MAX + 1 : INT32_MAX;
    return neg ? (int32_t)-m : (int32_t)m;
}

static void test_viewport_exact(void)
{
    qt_rng r = { SEED + 6 };
    int n;
    qt_case("viewport: bit-exact against the documented integer algorithm (fast and general paths)");
    for (n = 0; n < (int)qt_scaled(300000); n++) {
        ql_viewport vp = rnd_viewport(&r, 32767);
        ql_vec4 c;
        ql_screen_pos s;
        int32_t nx, ny;
        uint32_t w;
        if (n % 3 == 0) {
            c.w = rnd_fix(&r); c.x = rnd_fix(&r); c.y = rnd_fix(&r); c.z = rnd_fix(&r);
        } else {
            c.w = qt_range(&r, 1, 100 << 16);
            c.x = qt_range(&r, -c.w, c.w); c.y = qt_range(&r, -c.w, c.w); c.z = qt_range(&r, -c.w, c.w);
            if (n % 3 == 2) { c.x *= 60; c.y /= 7; }   /* inside the guard band, off screen */
        }
        w = c.w > 0 ? (uint32_t)c.w : 1u;
        nx = ref_ndc(c.x, w);
        ny = ref_ndc(c.y, w);
        s = ql_viewport_map(&vp, c);
        if (!QT_CHECK(s.x == ref_screen(nx, vp.width) && s.y == ref_screen(ny == INT32_MIN ? INT32_MAX : -ny, vp.height),
                      "case %d: (%d, %d) want (%d, %d)", n, s.x, s.y, ref_screen(nx, vp.width),
                      ref_screen(ny == INT32_MIN ? INT32_MAX : -ny, vp.height)))
            break;
    }
    qt_end();
}

/* The 32-step restoring division ql_viewport_map used before its Newton
 * reciprocal: floor((2^31 - 1) 2^32 / wn), wn in [2^31, 2^32). */
static uint32_t old_recip_loop(uint32_t wn)
{
    uint32_t n = 0x7FFFFFFFu, q = 0;
    int bits = 32;
    while (bits--) {
        uint32_t top = n >> 31;
        n <<= 1;
        q <<= 1;
        if (top || n >= wn) {
            n -= wn;
            q |= 1u;
        }
    }
    return q;
}

static uint32_t ref_depth(int32_t c, uint32_t w)
{
    int32_t nz = ref_ndc(c, w);
    uint64_t v;
    if (nz < -65536) nz = -65536;
    if (nz > 65536) nz = 65536;
    v = (uint64_t)(nz + 65536);
    return (uint32_t)((v * 65535u + 65536u) >> 17);
}

/* Every exponent of w with its edges (2^k - 1, 2^k, 2^k + 1) and random
 * mantissas, coordinates at the fast path's limits (0, +-w, +-64 w,
 * +-(2^(38 - clz w) - 1), +-2^(38 - clz w)) and beyond: x, y and depth
 * against the __int128 algorithm, whose reciprocal is checked against the
 * old restoring loop first. */
static void test_viewport_recip(void)
{
    qt_rng r = { SEED + 7 };
    unsigned k, j, cases = 0, fails = 0;
    qt_case("viewport: Newton reciprocal of w bit-exact with the old 32-step loop, all exponents and edges");
    for (k = 0; k < 31; k++) {
        for (j = 0; j < 3u + (unsigned)qt_scaled(400); j++) {
            uint32_t w, lim;
            int32_t cv[16];
            unsigned i, e, nc = 0;
            if (j == 0) w = 1u << k;
            else if (j == 1) w = (1u << k) + 1u;
            else if (j == 2) w = (1u << k) - 1u;
            else w = (1u << k) | (qt_u32(&r) & ((1u << k) - 1u));
            if (w == 0 || w > 0x7FFFFFFFu)
                continue;
            e = (unsigned)__builtin_clz(w);
            {
                uint32_t wn = w << e;
                uint32_t want = (uint32_t)((((u128)0x7FFFFFFFu) << 32) / wn);
                if (!QT_CHECK(old_recip_loop(wn) == want, "reference loop %u", wn))
                    fails++;
            }
            lim = e >= 7 ? (e >= 8 ? 1u << (38 - e) : 0x7FFFFFFFu) : 0x7FFFFFFFu;
            cv[nc++] = 0;
            cv[nc++] = (int32_t)w;
            cv[nc++] = (int32_t)(w > 0x7FFFFFFFu / 64 ? 0x7FFFFFFF : w * 64);
            cv[nc++] = (int32_t)(lim - 1u);
            cv[nc++] = (int32_t)(lim > 0x7FFFFFFFu ? 0x7FFFFFFFu : lim);
            cv[nc++] = INT32_MAX;
            cv[nc++] = (int32_t)(qt_u32(&r) % (w > 0x7FFFFFFFu / 64 ? 0x7FFFFFFFu : w * 64u + 1u));
            cv[nc++] = (int32_t)(qt_u32(&r) >> 1);
            for (i = 0; i < 8; i++)
                cv[nc++] = cv[i] == INT32_MIN ? INT32_MAX : -cv[i];
            cv[nc - 1] = INT32_MIN;
            for (i = 0; i < nc; i++) {
                ql_viewport vp = rnd_viewport(&r, 32767);
                ql_vec4 c;
                ql_screen_pos s;
                int32_t nx, ny, wx, wy;
                uint32_t wd;
                c.w = (int32_t)w;
                c.x = cv[i];
                c.y = cv[(i + 3) % nc];
                c.z = (i & 1) ? cv[i] : cv[(i + 5) % nc];
                nx = ref_ndc(c.x, w);
                ny = ref_ndc(c.y, w);
                wx = ref_screen(nx, vp.width);
                wy = ref_screen(ny == INT32_MIN ? INT32_MAX : -ny, vp.height);
                wd = ref_depth(c.z, w);
                s = ql_viewport_map(&vp, c);
                cases++;
                if (!QT_CHECK(s.x == wx && s.y == wy && s.depth == wd,
                              "w %u (%d, %d, %d): (%d, %d, %u) want (%d, %d, %u)", w, c.x, c.y, c.z,
                              s.x, s.y, s.depth, wx, wy, wd) && ++fails > 5)
                    break;
            }
            if (fails > 5)
                break;
        }
        if (fails > 5)
            break;
    }
    printf("  %u points over w = 1 .. 2^31 - 1 (every exponent), %u differences\n", cases, fails);
    qt_end();
}

static void test_viewport(void)
{
    qt_rng r = { SEED + 5 };
    double worst = 0, worstd = 0;
    int n;
    qt_case("viewport: divide and mapping vs double (1/16 px + 2^-16 NDC)");
    for (n = 0; n < (int)qt_scaled(200000); n++) {
        ql_viewport vp = rnd_viewport(&r, 2048);
        ql_fix w = qt_range(&r, 256, 100 << 16);
        ql_vec4 c = rnd_clip_in(&r, w);
        ql_screen_pos s = ql_viewport_map(&vp, c);
        double ex = ((double)c.x / w + 1) * vp.width / 2 * 16, ey = (1 - (double)c.y / w) * vp.height / 2 * 16;
        double ed = ((double)c.z / w + 1) / 2 * 65535;
        double e = fmax(fabs(s.x - ex), fabs(s.y - ey)) / 16.0;
        double tol = 1.0 / 32 + 2.0 / 65536 * fmax(vp.width, vp.height);
        if (e > worst) worst = e;
        if (fabs(s.depth - ed) > worstd) worstd = fabs(s.depth - ed);
        if (!QT_CHECK(e <= tol && fabs(s.depth - ed) <= 1.01, "case %d: %d,%d (want %.3f,%.3f) depth %u (%.2f)",
                      n, s.x, s.y, ex, ey, s.depth, ed))
            break;
    }
    {
        ql_viewport vp = { 240, 240 };
        ql_vec4 c = { 0, 0, 0, 65536 }, big = { INT32_MAX, INT32_MIN, INT32_MAX, 1 };
        ql_screen_pos s = ql_viewport_map(&vp, c);
        QT_CHECK(s.x == 120 * 16 && s.y == 120 * 16 && s.depth == 32768, "centre: %d %d %u", s.x, s.y, s.depth);
        s = ql_viewport_map(&vp, big);
        QT_CHECK(s.x > 0 && s.y > 0 && s.depth == 65535, "huge saturates: %d %d %u", s.x, s.y, s.depth);
        s = ql_viewport_map(0, c);
        QT_CHECK(s.x == 8 && s.y == 8, "NULL viewport = 1x1");
    }
    printf("  worst screen error %.5f px, worst depth error %.3f\n", worst, worstd);
    qt_end();
}

int main(void)
{
    test_trig();
    test_mul_transform();
    test_rows();
    test_builders();
    test_normal_matrix();
    test_clip();
    test_viewport();
    test_viewport_exact();
    test_viewport_recip();
    return qt_summary();
}
