/*
 * tests/test_raster.c - the rasterizer, bands, packing and the frame helper.
 *
 * Coverage is judged by a counting sink (GRAY8 band, flat white, every
 * triangle drawn into a cleared band and each lit pixel counted) against
 * ASCII maps worked out by hand from the fill rule, and against an
 * independent oracle: the top-left rule written as three exact edge
 * functions per pixel centre (int64), nothing shared with the scanline code.
 * Colours are judged against double-precision formulas of the contract.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <qlight/raster.h>
#include <qlight/frame.h>
#include <qlight/light.h>
#include "qtest.h"
#include "ref/ref.h"
#include "../src/ql_raster.h"   /* internal: ql__recip16, ql__raster_tri_view */

#define SW 64
#define SH 48

typedef ql_raster_vertex vtx;

/* A vertex at two random coordinates, drawn in a fixed order. */
static vtx VR(qt_rng *r, int32_t lo_x, int32_t hi_x, int32_t lo_y, int32_t hi_y);

static vtx V(int32_t x, int32_t y)
{
    vtx v;
    memset(&v, 0, sizeof v);
    v.x = x;
    v.y = y;
    return v;
}

static vtx VR(qt_rng *r, int32_t lo_x, int32_t hi_x, int32_t lo_y, int32_t hi_y)
{
    int32_t x = qt_range(r, lo_x, hi_x);
    return V(x, qt_range(r, lo_y, hi_y));
}

/* ---------------------------------------------------------------- oracle */

/* Top-left rule by edge functions: is pixel (c, r)'s centre covered? */
static int oracle(const vtx *a, const vtx *b, const vtx *c, int col, int row)
{
    const vtx *p[3] = { a, b, c };
    int64_t o = ((int64_t)b->x - a->x) * ((int64_t)c->y - a->y) -
                ((int64_t)c->x - a->x) * ((int64_t)b->y - a->y);
    int64_t px = 16 * (int64_t)col + 8, py = 16 * (int64_t)row + 8;
    int s = o > 0 ? 1 : -1, k;
    if (o == 0)
        return 0;
    for (k = 0; k < 3; k++) {
        const vtx *e0 = p[k], *e1 = p[(k + 1) % 3];
        int64_t A = ((int64_t)e1->x - e0->x) * s, B = ((int64_t)e1->y - e0->y) * s;
        int64_t E = A * (py - e0->y) - B * (px - e0->x);
        /* dE/dx = -B, dE/dy = A: interior side. */
        int left = -B > 0, top = B == 0 && A > 0;
        if (E < 0 || (E == 0 && !left && !top))
            return 0;
    }
    return 1;
}

/* --------------------------------------------------------- counting sink */

static uint8_t sink_px[SW * SH];
static int counts[SW * SH];

static void sink_clear(void) { memset(counts, 0, sizeof counts); }

/* Draw one triangle flat white into a cleared full-screen GRAY8 band and count. */
static uint32_t sink_tri(int w, int h, const vtx *a, const vtx *b, const vtx *c, bool cull)
{
    ql_band band;
    ql_raster_state st;
    uint32_t n;
    int i, lit = 0;
    ql_band_init(&band, QL_FMT_GRAY8, w, h, 0, h, sink_px, NULL);
    memset(sink_px, 0, sizeof sink_px);
    memset(&st, 0, sizeof st);
    st.shading = QL_SHADE_FLAT;
    st.cull_back = cull;
    st.flat_color.r = st.flat_color.g = st.flat_color.b = QL_FIX_ONE;
    n = ql_raster_triangle(&band, &st, a, b, c);
    for (i = 0; i < w * h; i++) {
        if (sink_px[i]) {
            counts[i]++;
            lit++;
        }
    }
    QT_CHECK((int)n == lit, "returned %u pixels, %d lit", n, lit);
    return n;
}

/* Compare counts (w x h) with a map: '.' = 0, 'X' = 1, digits = counts. */
static void expect_map(int w, int h, const char *const *map)
{
    int x, y;
    for (y = 0; y < h; y++) {
        for (x = 0; x < w; x++) {
            char ch = map[y][x];
            int want = ch == '.' ? 0 : ch == 'X' ? 1 : ch - '0';
            if (!QT_CHECK(counts[y * w + x] == want, "pixel (%d, %d): %d hits, map says %d",
                          x, y, counts[y * w + x], want)) {
                int yy, xx;
                for (yy = 0; yy < h; yy++) {
                    printf("    ");
                    for (xx = 0; xx < w; xx++)
                        putchar(counts[yy * w + xx] ? (char)('0' + counts[yy * w + xx]) : '.');
                    printf("   %s\n", map[yy]);
                }
                return;
            }
        }
    }
}

static void test_maps(void)
{
    vtx a, b, c, d, e;

    qt_case("fill rule: vertices on pixel centres (top and left edges in, right and bottom out)");
    {
        static const char *const m1[] = { "XXXX.", "XXX..", "XX...", "X....", "....." };
        static const char *const m2[] = { "1111.", "1111.", "1111.", "1111.", "....." };
        a = V(8, 8), b = V(72, 8), c = V(8, 72), d = V(72, 72);
        sink_clear();
        sink_tri(5, 5, &a, &b, &c, false);
        expect_map(5, 5, m1);
        sink_tri(5, 5, &b, &d, &c, false);
        expect_map(5, 5, m2);
    }
    qt_end();

    qt_case("fill rule: shared diagonal edges of a fan, each pixel once");
    {
        static const char *const m[] = { "......", ".1111.", ".1111.", ".1111.", ".1111.", "......" };
        vtx q[4];
        int k;
        q[0] = V(16, 16), q[1] = V(80, 16), q[2] = V(80, 80), q[3] = V(16, 80);
        e = V(48, 48);
        sink_clear();
        for (k = 0; k < 4; k++)
            sink_tri(6, 6, &q[k], &q[(k + 1) % 4], &e, false);
        expect_map(6, 6, m);
    }
    qt_end();

    qt_case("fill rule: thin sliver (crossing at x = 4.0 px on the row centre)");
    {
        static const char *const m[] = { "XXXX.....", ".........", "........." };
        a = V(0, 6), b = V(128, 10), c = V(0, 10);
        sink_clear();
        sink_tri(9, 3, &a, &b, &c, false);
        expect_map(9, 3, m);
    }
    qt_end();

    qt_case("fill rule: subpixel vertices (quarter-pixel corners, half-pixel shift)");
    {
        static const char *const m1[] = { "XXX.", "XX..", "X...", "...." };
        static const char *const m2[] = { ".XXX", ".XX.", ".X..", "...." };
        a = V(4, 4), b = V(60, 4), c = V(4, 60);
        sink_clear();
        sink_tri(4, 4, &a, &b, &c, false);
        expect_map(4, 4, m1);
        a = V(12, 4), b = V(68, 4), c = V(12, 60);
        sink_clear();
        sink_tri(4, 4, &a, &b, &c, false);
        expect_map(4, 4, m2);
    }
    qt_end();

    qt_case("winding: counter-clockwise on screen is front, culled set is the clockwise one");
    {
        static const char *const none[] = { ".....", ".....", ".....", ".....", "....." };
        static const char *const m1[] = { "XXXX.", "XXX..", "XX...", "X....", "....." };
        a = V(8, 8), b = V(72, 8), c = V(8, 72);
        /* a, b, c: right along the top, then down-left: clockwise as seen. */
        sink_clear();
        sink_tri(5, 5, &a, &b, &c, true);
        expect_map(5, 5, none);
        sink_clear();
        sink_tri(5, 5, &a, &c, &b, true);
        expect_map(5, 5, m1);
    }
    qt_end();

    qt_case("degenerate: zero-area triangles draw nothing");
    {
        a = V(8, 8), b = V(72, 40), c = V(40, 24); /* collinear */
        sink_clear();
        QT_CHECK(sink_tri(5, 5, &a, &b, &c, false) == 0, "collinear drew");
        QT_CHECK(sink_tri(5, 5, &a, &a, &a, false) == 0, "point drew");
        QT_CHECK(sink_tri(5, 5, &a, &b, &b, false) == 0, "segment drew");
        /* Collinear through the huge-coordinate path too. */
        a = V(-(1 << 30), -(1 << 30)), b = V(1 << 30, 1 << 30), c = V(40, 40);
        QT_CHECK(sink_tri(5, 5, &a, &b, &c, false) == 0, "huge collinear drew");
        a = V(INT32_MIN, INT32_MIN), b = V(INT32_MAX, INT32_MAX), c = V(-1, -1);
        QT_CHECK(sink_tri(5, 5, &a, &b, &c, false) == 0, "extreme collinear drew");
        a = V(INT32_MIN, 40), b = V(INT32_MAX, 40), c = V(0, 40);
        QT_CHECK(sink_tri(5, 5, &a, &b, &c, false) == 0, "extreme horizontal line drew");
    }
    qt_end();
}

/* Random small triangles, subpixel vertices: scanline == edge-function oracle. */
static void test_oracle(void)
{
    qt_rng r = { 0x5EED0001u };
    uint64_t n = qt_scaled(20000), i;
    long mism = 0, lit = 0;
    qt_case("fill rule: 20000 random subpixel triangles equal the edge-function oracle");
    for (i = 0; i < n && mism < 5; i++) {
        vtx p[3];
        int k, x, y, span = (i & 3) ? 6 * 16 : 40 * 16;
        for (k = 0; k < 3; k++) {
            /* Snap some to centres, edges or corners to hit the ties. */
            int32_t x0 = qt_range(&r, -32, SW * 16 + 32), y0 = qt_range(&r, -32, SH * 16 + 32);
            if (k > 0 && (i & 1)) {
                x0 = p[0].x + qt_range(&r, -span, span);
                y0 = p[0].y + qt_range(&r, -span, span);
            }
            if ((i % 5) == 0) {
                x0 = x0 / 8 * 8;
                y0 = y0 / 8 * 8;
            }
            p[k] = V(x0, y0);
        }
        if ((i % 7) == 0)
            p[2].y = p[1].y; /* flat edge */
        if ((i % 11) == 0)
            p[2].x = p[0].x; /* vertical edge */
        sink_clear();
        sink_tri(SW, SH, &p[0], &p[1], &p[2], false);
        for (y = 0; y < SH; y++)
            for (x = 0; x < SW; x++) {
                int want = oracle(&p[0], &p[1], &p[2], x, y);
                lit += counts[y * SW + x];
                if (counts[y * SW + x] != want) {
                    mism++;
                    QT_CHECK(0, "tri (%d,%d) (%d,%d) (%d,%d) pixel (%d,%d): %d, oracle %d",
                             p[0].x, p[0].y, p[1].x, p[1].y, p[2].x, p[2].y, x, y,
                             counts[y * SW + x], want);
                    y = SH;
                    break;
                }
            }
    }
    printf("  %llu triangles, %ld pixels lit, %ld mismatches\n", (unsigned long long)i, lit, mism);
    QT_CHECK(lit > 0, "nothing drawn");
    qt_end();
}

/* A jittered grid of quads inside a subpixel rectangle: every pixel whose
 * centre is in [x0, x1) x [y0, y1) is hit exactly once, all others never. */
static void test_grid(void)
{
    qt_rng r = { 0x5EED0002u };
    int rep;
    qt_case("watertight: tessellated jittered grids hit every covered pixel exactly once");
    for (rep = 0; rep < 40; rep++) {
        enum { G = 9 };
        int32_t gx[G + 1][G + 1], gy[G + 1][G + 1];
        int32_t x0 = qt_range(&r, -40, 100), x1 = qt_range(&r, SW * 16 - 100, SW * 16 + 40);
        int32_t y0 = qt_range(&r, -40, 100), y1 = qt_range(&r, SH * 16 - 100, SH * 16 + 40);
        int i, j, x, y, bad = 0;
        for (j = 0; j <= G; j++)
            for (i = 0; i <= G; i++) {
                int32_t bx = x0 + (x1 - x0) * i / G, by = y0 + (y1 - y0) * j / G;
                int32_t jit = (x1 - x0) / G / 6;
                if (i > 0 && i < G) bx += qt_range(&r, -jit, jit);
                if (j > 0 && j < G) by += qt_range(&r, -jit, jit);
                gx[j][i] = bx;
                gy[j][i] = by;
            }
        sink_clear();
        for (j = 0; j < G; j++)
            for (i = 0; i < G; i++) {
                vtx a = V(gx[j][i], gy[j][i]), b = V(gx[j][i + 1], gy[j][i + 1]);
                vtx c = V(gx[j + 1][i + 1], gy[j + 1][i + 1]), d = V(gx[j + 1][i], gy[j + 1][i]);
                if (qt_u32(&r) & 1) {
                    sink_tri(SW, SH, &a, &b, &c, false);
                    sink_tri(SW, SH, &c, &d, &a, false);
                } else {
                    sink_tri(SW, SH, &b, &a, &d, false);  /* either winding */
                    sink_tri(SW, SH, &b, &c, &d, false);
                }
            }
        for (y = 0; y < SH && !bad; y++)
            for (x = 0; x < SW; x++) {
                int32_t cx = 16 * x + 8, cy = 16 * y + 8;
                int want = cx >= x0 && cx < x1 && cy >= y0 && cy < y1;
                if (!QT_CHECK(counts[y * SW + x] == want, "grid %d pixel (%d, %d): %d hits, want %d",
                              rep, x, y, counts[y * SW + x], want)) {
                    bad = 1;
                    break;
                }
            }
    }
    qt_end();
}

/* A closed UV sphere, orthographic: every pixel is covered by 0 or 2
 * triangles (one front, one back) and culling keeps exactly half. */
static void test_closed(void)
{
    qt_rng r = { 0x5EED0003u };
    int rep;
    qt_case("watertight: closed sphere silhouettes, 0 or 2 hits per pixel, culling halves them");
    for (rep = 0; rep < 12; rep++) {
        enum { SL = 16, ST = 10 };
        static vtx pv[(ST + 1) * SL];
        static int cnt_all[SW * SH];
        double ax = (double)qt_u32(&r) / 4294967296.0 * 6.283, ay = (double)qt_u32(&r) / 4294967296.0 * 6.283;
        double cx = 32 + (double)(qt_u32(&r) % 100) / 37.0, cy = 24 + (double)(qt_u32(&r) % 100) / 41.0;
        double rad = 14 + (double)(qt_u32(&r) % 80) / 10.0;
        int i, j, x, y, bad = 0, front = 0;
        for (j = 0; j <= ST; j++)
            for (i = 0; i < SL; i++) {
                double th = 3.14159265358979 * j / ST, ph = 6.28318530717959 * i / SL;
                double X = sin(th) * cos(ph), Y = cos(th), Z = sin(th) * sin(ph), t;
                t = X * cos(ay) + Z * sin(ay); Z = -X * sin(ay) + Z * cos(ay); X = t;
                t = Y * cos(ax) - Z * sin(ax); Z = Y * sin(ax) + Z * cos(ax); Y = t;
                pv[j * SL + i] = V((int32_t)floor((cx + rad * X) * 16 + 0.5),
                                   (int32_t)floor((cy - rad * Y) * 16 + 0.5));
            }
        for (int pass = 0; pass < 2; pass++) {
            sink_clear();
            for (j = 0; j < ST; j++)
                for (i = 0; i < SL; i++) {
                    const vtx *a = &pv[j * SL + i], *b = &pv[j * SL + (i + 1) % SL];
                    const vtx *c = &pv[(j + 1) * SL + (i + 1) % SL], *d = &pv[(j + 1) * SL + i];
                    if (j > 0)
                        sink_tri(SW, SH, a, b, c, pass == 1);
                    if (j < ST - 1)
                        sink_tri(SW, SH, a, c, d, pass == 1);
                }
            if (pass == 0)
                memcpy(cnt_all, counts, sizeof counts);
        }
        for (y = 0; y < SH && !bad; y++)
            for (x = 0; x < SW; x++) {
                int a = cnt_all[y * SW + x], f = counts[y * SW + x];
                front += f;
                if (!QT_CHECK((a == 0 || a == 2) && f * 2 == a,
                              "sphere %d pixel (%d, %d): %d hits in all, %d front", rep, x, y, a, f)) {
                    bad = 1;
                    break;
                }
            }
        QT_CHECK(front > 400, "sphere %d: only %d front pixels", rep, front);
    }
    qt_end();
}

/* ------------------------------------------------------------ guard bytes */

#define GUARD 64
#define GUARD_BYTE 0xA5

static int32_t rcoord(qt_rng *r, int32_t lim)
{
    switch (qt_u32(r) % 10) {
    case 0: return INT32_MIN + (int32_t)(qt_u32(r) % 4);
    case 1: return INT32_MAX - (int32_t)(qt_u32(r) % 4);
    case 2: return (int32_t)qt_u32(r);
    case 3: {
        int32_t sg = qt_u32(r) & 1 ? 1 : -1;
        return sg * ((1 << 26) + qt_range(r, -40, 40));
    }
    case 4: {
        int32_t sg = qt_u32(r) & 1 ? 1 : -1;
        return sg * ((1 << 25) + qt_range(r, -40, 40));
    }
    case 5: return qt_range(r, -(1 << 20), 1 << 20);
    default: return qt_range(r, -16 * 8, 16 * (lim + 8));
    }
}

static void fill_vtx(qt_rng *r, vtx *v, int32_t w, int32_t h)
{
    v->x = rcoord(r, w);
    v->y = rcoord(r, h);
    v->z = (uint16_t)qt_u32(r);
    v->color.r = (ql_fix)(qt_u32(r) % 90000) - 10000;
    v->color.g = (ql_fix)(qt_u32(r) % 70000);
    v->color.b = (qt_u32(r) & 7) ? (ql_fix)(qt_u32(r) % 65537) : (ql_fix)qt_u32(r);
    v->normal.x = (ql_fix)qt_range(r, -70000, 70000);
    v->normal.y = (qt_u32(r) & 15) ? (ql_fix)qt_range(r, -70000, 70000) : (ql_fix)qt_u32(r);
    v->normal.z = (ql_fix)qt_range(r, -70000, 70000);
    v->pos.x = (ql_fix)qt_range(r, -200000, 200000);
    v->pos.y = (ql_fix)qt_range(r, -200000, 200000);
    v->pos.z = (qt_u32(r) & 15) ? (ql_fix)qt_range(r, -200000, 200000) : (ql_fix)qt_u32(r);
}

static ql_light g_light;
static ql_scene g_scene;
static ql_material g_mat;
static ql_shade_prep g_prep;

static void setup_scene(void)
{
    memset(&g_light, 0, sizeof g_light);
    memset(&g_scene, 0, sizeof g_scene);
    memset(&g_mat, 0, sizeof g_mat);
    g_light.type = QL_LIGHT_POINT;
    g_light.position.x = 2 * QL_FIX_ONE;
    g_light.position.y = 2 * QL_FIX_ONE;
    g_light.position.z = 3 * QL_FIX_ONE;
    g_light.intensity.r = g_light.intensity.g = g_light.intensity.b = QL_FIX_ONE;
    g_light.c1 = QL_FIX_ONE;
    g_scene.ambient.r = g_scene.ambient.g = g_scene.ambient.b = QL_FIX_RATIO(1, 10);
    g_scene.lights = &g_light;
    g_scene.light_count = 1;
    g_scene.viewer.z = 3 * QL_FIX_ONE;
    g_scene.local_viewer = 1;
    g_mat.diffuse.r = QL_FIX_RATIO(8, 10);
    g_mat.diffuse.g = QL_FIX_RATIO(3, 10);
    g_mat.diffuse.b = QL_FIX_RATIO(2, 10);
    g_mat.specular.r = g_mat.specular.g = g_mat.specular.b = QL_FIX_ONE;
    g_mat.ka = QL_FIX_ONE;
    g_mat.kd = QL_FIX_RATIO(9, 10);
    g_mat.ks = QL_FIX_RATIO(6, 10);
    g_mat.shininess = 32;
}

static void test_guard(void)
{
    static const ql_format fmts[4] = { QL_FMT_RGB565, QL_FMT_RGB565_BE, QL_FMT_RGB888, QL_FMT_GRAY8 };
    qt_rng r = { 0x5EED0004u };
    uint64_t n = qt_scaled(100000), i;
    static uint8_t pix[GUARD + 9 * (40 * 3 + 2) + GUARD];
    static uint16_t zbuf[GUARD + 40 * 9 + GUARD];
    long broken = 0;
    uint64_t drawn = 0;
    char name[128];
    snprintf(name, sizeof name,
             "guard bytes: %llu random triangles (extreme int32 coordinates), all formats and shadings",
             (unsigned long long)n);
    qt_case(name);
    for (i = 0; i < n && broken < 3; i++) {
        ql_band band;
        ql_raster_state st;
        vtx v[3];
        int32_t w = 1 + (int32_t)(qt_u32(&r) % 40), h = 1 + (int32_t)(qt_u32(&r) % 30);
        int32_t rows = 1 + (int32_t)(qt_u32(&r) % 9), y0 = qt_range(&r, -10, h + 2);
        ql_format f = fmts[i & 3];
        size_t bpp = ql_format_bytes(f), stride = (size_t)w * bpp + (qt_u32(&r) & 1) * 2;
        size_t bytes = stride * (size_t)rows, k;
        int t;
        memset(pix, GUARD_BYTE, sizeof pix);
        memset(zbuf, GUARD_BYTE, sizeof zbuf);
        ql_band_init(&band, f, w, h, y0, rows, pix + GUARD, (qt_u32(&r) & 3) ? zbuf + GUARD : NULL);
        band.stride = stride;
        band.dither = (qt_u32(&r) & 1) != 0;
        band.gamma = (qt_u32(&r) & 3) == 0 ? ql_gamma_srgb : NULL;
        memset(&st, 0, sizeof st);
        st.shading = (ql_shading)((i >> 2) % 3);
        /* Phong per pixel is slow: keep it to one triangle in eight. */
        if (st.shading == QL_SHADE_PHONG && (i & 0x38))
            st.shading = QL_SHADE_GOURAUD;
        st.depth_test = (qt_u32(&r) & 3) != 0;
        st.cull_back = (qt_u32(&r) & 3) == 0;
        st.flat_color.r = (ql_fix)qt_u32(&r);
        st.flat_color.g = QL_FIX_HALF;
        st.scene = &g_scene;
        st.material = &g_mat;
        for (t = 0; t < 3; t++)
            fill_vtx(&r, &v[t], w, h);
        if (i % 3 == 0) { v[1].y = v[0].y; }
        if (i % 13 == 0) { v[2] = v[1]; v[2].x = v[2].x < INT32_MAX ? v[2].x + 1 : v[2].x - 1; }
        drawn += ql_raster_triangle(&band, &st, &v[0], &v[1], &v[2]);
        for (k = 0; k < GUARD; k++) {
            if (pix[k] != GUARD_BYTE || pix[GUARD + bytes + k] != GUARD_BYTE)
                break;
        }
        for (t = 0; t < GUARD; t++)
            if (zbuf[t] != 0xA5A5u || zbuf[GUARD + (size_t)rows * (size_t)w + (size_t)t] != 0xA5A5u)
                break;
        if (k < GUARD || t < GUARD) {
            broken++;
            QT_CHECK(0, "triangle %llu (fmt %d, %dx%d band y0 %d rows %d): guard overwritten",
                     (unsigned long long)i, (int)f, w, h, y0, rows);
        }
    }
    printf("  %llu triangles, %llu pixels covered, %ld guard failures\n",
           (unsigned long long)i, (unsigned long long)drawn, broken);
    /* About 8 pixels a triangle reach the band: ask for a share of that. */
    QT_CHECK(drawn > 2 * i, "too few pixels drawn (%llu for %llu triangles) for the test to mean much",
             (unsigned long long)drawn, (unsigned long long)i);
    qt_end();

    qt_case("invalid input: NULL and invalid bands or states draw nothing");
    {
        ql_band band;
        ql_raster_state st;
        vtx a = V(0, 0), b = V(500, 0), c = V(0, 500);
        memset(&st, 0, sizeof st);
        memset(pix, GUARD_BYTE, sizeof pix);
        ql_band_init(&band, QL_FMT_GRAY8, 10, 10, 0, 10, pix, NULL);
        QT_CHECK(ql_raster_triangle(NULL, &st, &a, &b, &c) == 0, "NULL band");
        QT_CHECK(ql_raster_triangle(&band, NULL, &a, &b, &c) == 0, "NULL state");
        QT_CHECK(ql_raster_triangle(&band, &st, NULL, &b, &c) == 0, "NULL vertex");
        band.width = 0;
        QT_CHECK(ql_raster_triangle(&band, &st, &a, &b, &c) == 0, "width 0");
        band.width = 10;
        band.stride = 5;
        QT_CHECK(ql_raster_triangle(&band, &st, &a, &b, &c) == 0, "stride too small");
        band.stride = 0;
        band.format = (ql_format)9;
        QT_CHECK(ql_raster_triangle(&band, &st, &a, &b, &c) == 0, "bad format");
        band.format = QL_FMT_RGB565;
        band.pixels = pix + 1;
        QT_CHECK(ql_raster_triangle(&band, &st, &a, &b, &c) == 0, "odd address for 16-bit pixels");
        QT_CHECK(ql_band_init(&band, QL_FMT_RGB565, 10, 10, 0, 10, pix + 1, NULL) == -1,
                 "band_init accepted an odd address");
        QT_CHECK(pix[0] == GUARD_BYTE && pix[1] == GUARD_BYTE && pix[50] == GUARD_BYTE,
                 "an invalid call wrote");
        st.shading = (ql_shading)7;
        ql_band_init(&band, QL_FMT_GRAY8, 10, 10, 0, 10, pix, NULL);
        QT_CHECK(ql_raster_triangle(&band, &st, &a, &b, &c) == 0, "bad shading mode drew");
    }
    qt_end();
}

/* ------------------------------------------------------- bands == frame */

#define FW 61
#define FH 47

static void draw_scene(const ql_band *band, int sh, uint32_t seed, int ntri)
{
    qt_rng r = { seed };
    ql_raster_state st;
    int i, k;
    memset(&st, 0, sizeof st);
    st.shading = sh == 3 ? QL_SHADE_PHONG : (ql_shading)sh;
    st.prep = sh == 3 ? &g_prep : NULL;
    st.depth_test = true;
    st.scene = &g_scene;
    st.material = &g_mat;
    for (i = 0; i < ntri; i++) {
        vtx v[3];
        int32_t cx = qt_range(&r, -80, FW * 16 + 80), cy = qt_range(&r, -80, FH * 16 + 80);
        for (k = 0; k < 3; k++) {
            fill_vtx(&r, &v[k], FW, FH);
            v[k].x = cx + qt_range(&r, -300, 300);
            v[k].y = cy + qt_range(&r, -300, 300);
            if (i == 0) /* one big triangle over everything, through the clip path */
                v[k].x = k == 0 ? -(1 << 27) : k == 1 ? (1 << 27) : 0, v[k].y = k == 2 ? (1 << 28) : -100;
            v[k].color.r = (ql_fix)(qt_u32(&r) % 65537);
            v[k].normal.x = qt_range(&r, -65536, 65536);
            v[k].normal.y = qt_range(&r, -65536, 65536);
            v[k].normal.z = qt_range(&r, 0, 65536);
            v[k].pos.x = qt_range(&r, -65536, 65536);
            v[k].pos.y = qt_range(&r, -65536, 65536);
            v[k].pos.z = qt_range(&r, 0, 65536);
        }
        st.flat_color = v[0].color;
        ql_raster_triangle(band, &st, &v[0], &v[1], &v[2]);
    }
}

static void test_bands(void)
{
    static const ql_format fmts[4] = { QL_FMT_RGB565, QL_FMT_RGB565_BE, QL_FMT_RGB888, QL_FMT_GRAY8 };
    static const int heights[5] = { 1, 5, 16, 23, 100 };
    static uint8_t full[FW * FH * 3], part[FW * FH * 3];
    static uint16_t zf[FW * FH], zp[FW * FH];
    ql_rgb bg = { 3000, 20000, 40000 };
    int fi, sh, dith, hi, configs = 0, diffs = 0;
    qt_case("bands: band-by-band rendering equals the full frame bit for bit "
            "(4 formats x flat, Gouraud, Phong, prepared Phong x dither/gamma, heights 1 5 16 23 100)");
    for (fi = 0; fi < 4; fi++)
        for (sh = 0; sh < 4; sh++)
            for (dith = 0; dith < 3; dith++) {
                ql_band band;
                size_t bytes = (size_t)FW * FH * ql_format_bytes(fmts[fi]);
                int ntri = sh >= 2 ? 60 : 200;
                ql_band_init(&band, fmts[fi], FW, FH, 0, FH, full, zf);
                band.dither = dith == 1;
                band.gamma = dith == 2 ? ql_gamma_srgb : NULL;
                ql_band_clear(&band, bg, QL_DEPTH_FAR);
                draw_scene(&band, sh, 0x5EED0100u + (uint32_t)sh, ntri);
                for (hi = 0; hi < 5; hi++) {
                    int32_t y0;
                    memset(part, 0x5A, sizeof part);
                    for (y0 = 0; y0 < FH; y0 += heights[hi]) {
                        int32_t rows = heights[hi];
                        size_t off = (size_t)y0 * FW * ql_format_bytes(fmts[fi]);
                        ql_band_init(&band, fmts[fi], FW, FH, y0, rows, part + off, zp);
                        band.dither = dith == 1;
                        band.gamma = dith == 2 ? ql_gamma_srgb : NULL;
                        ql_band_clear(&band, bg, QL_DEPTH_FAR);
                        draw_scene(&band, sh, 0x5EED0100u + (uint32_t)sh, ntri);
                    }
                    configs++;
                    if (memcmp(full, part, bytes) != 0) {
                        size_t b = 0;
                        while (full[b] == part[b])
                            b++;
                        diffs++;
                        QT_CHECK(0, "format %d shading %d dither/gamma %d band height %d: "
                                 "first difference at byte %zu (row %zu)", fi, sh, dith,
                                 heights[hi], b, b / (FW * ql_format_bytes(fmts[fi])));
                    }
                }
            }
    printf("  %d configurations compared, %d differ\n", configs, diffs);
    qt_end();
}

/* ---------------------------------------------------------------- packing */

static long refq(double v) { return (long)floor(v + 0.5); }

static void test_pack(void)
{
    ql_band b888, b565, bbe, bg8;
    static uint8_t dummy[16];
    long bad = 0;
    int32_t i;
    ql_band_init(&b888, QL_FMT_RGB888, 4, 4, 0, 1, dummy, NULL);
    ql_band_init(&b565, QL_FMT_RGB565, 4, 4, 0, 1, dummy, NULL);
    ql_band_init(&bbe, QL_FMT_RGB565_BE, 4, 4, 0, 1, dummy, NULL);
    ql_band_init(&bg8, QL_FMT_GRAY8, 4, 4, 0, 1, dummy, NULL);

    qt_case("pack: RGB888 and RGB565 = round(255 I), round(31 I), round(63 I) for every Q16 I in [0, 1]");
    for (i = -70000; i <= 140000 && bad < 5; i++) {
        ql_rgb c = { i, i, i };
        double I = i < 0 ? 0 : i > 65536 ? 1 : i / 65536.0;
        uint32_t p8 = ql_pack(&b888, c, 0, 0), p5 = ql_pack(&b565, c, 0, 0);
        long r8 = refq(255 * I), r5 = refq(31 * I), g6 = refq(63 * I);
        if (!QT_CHECK(p8 == (uint32_t)(r8 << 16 | r8 << 8 | r8) &&
                      p5 == (uint32_t)(r5 << 11 | g6 << 5 | r5) && ql_pack(&bbe, c, 0, 0) == p5,
                      "I = %d: 888 %06x 565 %04x, want %ld %ld %ld", i, p8, p5, r8, r5, g6))
            bad++;
    }
    qt_end();

    qt_case("pack: GRAY8 = round(255 Y), Y = floor((19595 R + 38470 G + 7471 B) / 65536)");
    {
        qt_rng r = { 0x5EED0005u };
        uint64_t n = qt_scaled(300000), k;
        bad = 0;
        for (k = 0; k < n && bad < 5; k++) {
            ql_rgb c;
            int64_t R, G, B, Y;
            if (k < 8) {
                c.r = (k & 1) ? 65536 : 0;
                c.g = (k & 2) ? 65536 : 0;
                c.b = (k & 4) ? 65536 : 0;
            } else {
                c.r = (ql_fix)(qt_u32(&r) % 65537);
                c.g = (ql_fix)(qt_u32(&r) % 65537);
                c.b = (ql_fix)(qt_u32(&r) % 65537);
            }
            R = c.r, G = c.g, B = c.b;
            Y = (19595 * R + 38470 * G + 7471 * B) / 65536;
            if (!QT_CHECK(ql_pack(&bg8, c, 0, 0) == (uint32_t)refq(255.0 * (double)Y / 65536.0),
                          "rgb %d %d %d: %u, want %ld", c.r, c.g, c.b, ql_pack(&bg8, c, 0, 0),
                          refq(255.0 * (double)Y / 65536.0)))
                bad++;
        }
    }
    qt_end();

    qt_case("pack: dither = floor(L I + (Bayer + 1/2) / 16) keyed to (x & 3, y & 3), mean = rounding");
    {
        static const int bay[4][4] = { { 0, 8, 2, 10 }, { 12, 4, 14, 6 }, { 3, 11, 1, 9 }, { 15, 7, 13, 5 } };
        double sum_err = 0;
        long cnt = 0;
        bad = 0;
        b565.dither = bg8.dither = b888.dither = true;
        for (i = 0; i <= 65536 && bad < 5; i += 7) {
            int x, y;
            for (y = 0; y < 8; y++)
                for (x = 0; x < 8; x++) {
                    ql_rgb c = { i, i, i };
                    double I = i / 65536.0, d = (bay[y & 3][x & 3] + 0.5) / 16;
                    long r5 = (long)floor(31 * I + d), g6 = (long)floor(63 * I + d);
                    long gr = (long)floor(255.0 * (double)i / 65536.0 + d); /* Y = I exactly */
                    uint32_t p = ql_pack(&b565, c, x + 100, y - 40);
                    if (!QT_CHECK(p == (uint32_t)(r5 << 11 | g6 << 5 | r5) &&
                                  ql_pack(&bg8, c, x, y) == (uint32_t)gr &&
                                  ql_pack(&b888, c, x, y) == (uint32_t)(refq(255 * I) * 0x10101),
                                  "I %d at (%d,%d): 565 %04x gray %u", i, x, y, p, ql_pack(&bg8, c, x, y)))
                        bad++;
                    sum_err += (double)r5 - 31 * I;
                    cnt++;
                }
        }
        printf("  mean dithered error %.4f levels (RGB565 red)\n", sum_err / (double)cnt);
        QT_CHECK(fabs(sum_err / (double)cnt) < 0.01, "dither is biased");
        b565.dither = bg8.dither = b888.dither = false;
    }
    qt_end();

    qt_case("pack: gamma table (sRGB knots within 1/65536; interpolation and quantisation exact)");
    {
        int k;
        bad = 0;
        for (k = 0; k < QL_GAMMA_SIZE; k++) {
            double x = k / 256.0, s = x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
            if (!QT_CHECK(fabs(ql_gamma_srgb[k] - 32768 * s) <= 0.5, "knot %d: %u vs %.3f", k,
                          ql_gamma_srgb[k], 32768 * s))
                break;
        }
        b888.gamma = ql_gamma_srgb;
        for (i = 0; i <= 65536 && bad < 5; i++) {
            ql_rgb c = { i, i, i };
            int kk = i >> 8, f = i & 255;
            double g = kk >= 256 ? ql_gamma_srgb[256]
                                 : ql_gamma_srgb[kk] + (ql_gamma_srgb[kk + 1] - ql_gamma_srgb[kk]) * f / 256.0;
            long gi = (long)floor(g + 0.5) * 2, want;
            if (gi > 65536) gi = 65536;
            want = refq(255.0 * (double)gi / 65536.0);
            if (!QT_CHECK(ql_pack(&b888, c, 0, 0) == (uint32_t)(want * 0x10101), "I %d: %06x want %ld", i,
                          ql_pack(&b888, c, 0, 0), want))
                bad++;
        }
        b888.gamma = NULL;
    }
    qt_end();

    qt_case("pack: RGB565 read back by bit replication, both byte orders; RGB888, GRAY8");
    {
        uint32_t v;
        bad = 0;
        for (v = 0; v < 65536 && bad < 5; v++) {
            uint16_t nat = (uint16_t)v;
            uint8_t be[2] = { (uint8_t)(v >> 8), (uint8_t)v }, a[3], b[3];
            uint32_t r5 = v >> 11, g6 = (v >> 5) & 63, b5 = v & 31;
            ql_pixel_rgb888(QL_FMT_RGB565, &nat, a);
            ql_pixel_rgb888(QL_FMT_RGB565_BE, be, b);
            if (!QT_CHECK(a[0] == (r5 << 3 | r5 >> 2) && a[1] == (g6 << 2 | g6 >> 4) &&
                          a[2] == (b5 << 3 | b5 >> 2) && memcmp(a, b, 3) == 0 &&
                          fabs(a[0] - 255.0 * r5 / 31) < 1 && fabs(a[1] - 255.0 * g6 / 63) < 1,
                          "565 %04x -> %u %u %u", v, a[0], a[1], a[2]))
                bad++;
        }
        {
            uint8_t px[3] = { 1, 2, 3 }, o[3];
            ql_pixel_rgb888(QL_FMT_RGB888, px, o);
            QT_CHECK(o[0] == 1 && o[1] == 2 && o[2] == 3, "888 read back");
            ql_pixel_rgb888(QL_FMT_GRAY8, px, o);
            QT_CHECK(o[0] == 1 && o[1] == 1 && o[2] == 1, "gray read back");
        }
        {
            /* Stored byte order: BE is high byte first in memory. */
            ql_band bb;
            uint16_t two[2] = { 0, 0 };
            ql_rgb red = { 65536, 0, 0 };
            ql_band_init(&bb, QL_FMT_RGB565_BE, 2, 1, 0, 1, two, NULL);
            ql_band_put(&bb, 0, 0, red);
            QT_CHECK(((uint8_t *)two)[0] == 0xF8 && ((uint8_t *)two)[1] == 0x00, "BE red stored as %02x %02x",
                     ((uint8_t *)two)[0], ((uint8_t *)two)[1]);
            ql_band_init(&bb, QL_FMT_RGB565, 2, 1, 0, 1, two, NULL);
            ql_band_put(&bb, 1, 0, red);
            QT_CHECK(two[1] == 0xF800, "native red stored as %04x", two[1]);
        }
    }
    qt_end();
}

/* Rasterized colours: flat and constant Gouraud equal ql_pack exactly;
 * Gouraud gradients within 1 level of the double affine interpolant. */
static void test_colours(void)
{
    static const ql_format fmts[4] = { QL_FMT_RGB565, QL_FMT_RGB565_BE, QL_FMT_RGB888, QL_FMT_GRAY8 };
    static uint8_t pix[SW * SH * 3];
    static uint16_t zb[SW * SH];
    qt_rng r = { 0x5EED0006u };
    int fi, opt;
    qt_case("colours: flat and constant-colour Gouraud pixels equal ql_pack at their position");
    for (fi = 0; fi < 4; fi++)
        for (opt = 0; opt < 3; opt++) {
            int rep;
            for (rep = 0; rep < 30; rep++) {
                ql_band band;
                ql_raster_state st;
                vtx v[3];
                int k, x, y, bad = 0, lit = 0;
                ql_rgb c;
                c.r = (ql_fix)(qt_u32(&r) % 65537);
                c.g = (ql_fix)(qt_u32(&r) % 65537);
                c.b = (ql_fix)(qt_u32(&r) % 65537);
                ql_band_init(&band, fmts[fi], SW, SH, 0, SH, pix, zb);
                band.dither = opt == 1;
                band.gamma = opt == 2 ? ql_gamma_srgb : NULL;
                memset(pix, 0, sizeof pix);
                for (k = 0; k < 3; k++) {
                    v[k] = VR(&r, -100, SW * 16 + 100, -100, SH * 16 + 100);
                    v[k].color = c;
                    v[k].z = (uint16_t)(qt_u32(&r) % 60000);
                }
                memset(&st, 0, sizeof st);
                st.shading = rep & 1 ? QL_SHADE_GOURAUD : QL_SHADE_FLAT;
                st.flat_color = c;
                st.depth_test = (rep & 2) != 0;
                ql_band_clear(&band, c, QL_DEPTH_FAR);
                /* Cleared to c already: draw onto zero to see what is written. */
                memset(pix, 0, sizeof pix);
                ql_raster_triangle(&band, &st, &v[0], &v[1], &v[2]);
                for (y = 0; y < SH && !bad; y++)
                    for (x = 0; x < SW; x++) {
                        if (!oracle(&v[0], &v[1], &v[2], x, y))
                            continue;
                        {
                            uint8_t got[3], want[3];
                            uint8_t *p = (uint8_t *)ql_band_pixel(&band, x, y);
                            uint8_t tmp[4];
                            uint32_t pk = ql_pack(&band, c, x, y);
                            ql_band wb;
                            ql_band_init(&wb, fmts[fi], 1, 1, 0, 1, tmp, NULL);
                            ql_pixel_rgb888(fmts[fi], p, got);
                            if (fmts[fi] == QL_FMT_RGB565) { uint16_t s = (uint16_t)pk; memcpy(tmp, &s, 2); }
                            else if (fmts[fi] == QL_FMT_RGB565_BE) { tmp[0] = (uint8_t)(pk >> 8); tmp[1] = (uint8_t)pk; }
                            else if (fmts[fi] == QL_FMT_RGB888) { tmp[0] = (uint8_t)(pk >> 16); tmp[1] = (uint8_t)(pk >> 8); tmp[2] = (uint8_t)pk; }
                            else tmp[0] = (uint8_t)pk;
                            ql_pixel_rgb888(fmts[fi], tmp, want);
                            lit++;
                            if (!QT_CHECK(memcmp(got, want, 3) == 0,
                                          "fmt %d opt %d %s pixel (%d,%d): %u %u %u want %u %u %u", fi, opt,
                                          st.shading ? "gouraud" : "flat", x, y, got[0], got[1], got[2],
                                          want[0], want[1], want[2]))
                                bad = 1;
                            if (bad)
                                break;
                        }
                    }
                (void)lit;
            }
        }
    qt_end();

    qt_case("colours: Gouraud within 1 level of round(L x double affine interpolant), no dither");
    for (fi = 0; fi < 4; fi++) {
        long n = 0, exact = 0, max = 0;
        int rep;
        for (rep = 0; rep < 400; rep++) {
            ql_band band;
            ql_raster_state st;
            vtx v[3];
            int k, x, y;
            double det;
            ql_band_init(&band, fmts[fi], SW, SH, 0, SH, pix, NULL);
            memset(&st, 0, sizeof st);
            st.shading = QL_SHADE_GOURAUD;
            for (k = 0; k < 3; k++) {
                v[k] = VR(&r, -200, SW * 16 + 200, -200, SH * 16 + 200);
                if (rep % 3 == 0 && k > 0) /* small ones too */
                    v[k] = VR(&r, v[0].x - 60, v[0].x + 60, v[0].y - 60, v[0].y + 60);
                v[k].color.r = (ql_fix)(qt_u32(&r) % 65537);
                v[k].color.g = (ql_fix)(qt_u32(&r) % 65537);
                v[k].color.b = (ql_fix)(qt_u32(&r) % 65537);
                if (rep % 5 == 1) /* extremes: black and white corners */
                    v[k].color.r = v[k].color.g = v[k].color.b = (qt_u32(&r) & 1) ? 65536 : 0;
            }
            if (rep % 5 == 1 || rep % 5 == 3) {
                /* A sliver: v2 a few subpixels off the line v0-v1. */
                int32_t t = qt_range(&r, 1, 15);
                v[2].x = v[0].x + (v[1].x - v[0].x) * t / 16 + qt_range(&r, -3, 3);
                v[2].y = v[0].y + (v[1].y - v[0].y) * t / 16 + qt_range(&r, -3, 3);
            }
            memset(pix, 0, sizeof pix);
            ql_raster_triangle(&band, &st, &v[0], &v[1], &v[2]);
            det = (double)(v[1].x - v[0].x) * (v[2].y - v[0].y) - (double)(v[2].x - v[0].x) * (v[1].y - v[0].y);
            if (det == 0)
                continue;
            for (y = 0; y < SH; y++)
                for (x = 0; x < SW; x++) {
                    double px = 16.0 * x + 8, py = 16.0 * y + 8, l1, l2, l0, I[3], want[3];
                    uint8_t got[3];
                    int ch;
                    if (!oracle(&v[0], &v[1], &v[2], x, y))
                        continue;
                    l1 = ((px - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (py - v[0].y)) / det;
                    l2 = ((v[1].x - v[0].x) * (py - v[0].y) - (px - v[0].x) * (v[1].y - v[0].y)) / det;
                    l0 = 1 - l1 - l2;
                    I[0] = (l0 * v[0].color.r + l1 * v[1].color.r + l2 * v[2].color.r) / 65536;
                    I[1] = (l0 * v[0].color.g + l1 * v[1].color.g + l2 * v[2].color.g) / 65536;
                    I[2] = (l0 * v[0].color.b + l1 * v[1].color.b + l2 * v[2].color.b) / 65536;
                    ql_pixel_rgb888(fmts[fi], ql_band_pixel(&band, x, y), got);
                    if (fmts[fi] == QL_FMT_GRAY8) {
                        double Y = (19595 * I[0] + 38470 * I[1] + 7471 * I[2]) / 65536;
                        want[0] = want[1] = want[2] = refq(255 * Y);
                        got[1] = got[2] = got[0];
                    } else if (fmts[fi] == QL_FMT_RGB888) {
                        for (ch = 0; ch < 3; ch++) want[ch] = refq(255 * I[ch]);
                    } else {
                        /* compare in 5/6-bit levels */
                        long q[3] = { refq(31 * I[0]), refq(63 * I[1]), refq(31 * I[2]) };
                        got[0] = (uint8_t)(got[0] >> 3), got[1] = (uint8_t)(got[1] >> 2), got[2] = (uint8_t)(got[2] >> 3);
                        for (ch = 0; ch < 3; ch++) want[ch] = (double)q[ch];
                    }
                    {
                        long d = 0;
                        for (ch = 0; ch < 3; ch++) {
                            long dd = labs((long)got[ch] - (long)want[ch]);
                            if (dd > d) d = dd;
                        }
                        n++;
                        exact += d == 0;
                        if (d > max) max = d;
                    }
                }
        }
        printf("  format %d: %ld pixels, %.3f%% exact, max %ld level(s)\n", fi, n,
               100.0 * (double)exact / (double)(n ? n : 1), max);
        QT_CHECK(n > 10000 && max <= 1 && exact * 100 >= n * 99, "format %d: max %ld, exact %ld of %ld", fi,
                 max, exact, n);
    }
    qt_end();
}

/* A prepared Phong state of scene sc and the test material. */
static void phong_state(ql_raster_state *st, const ql_scene *sc, const ql_shade_prep *prep)
{
    memset(st, 0, sizeof *st);
    st->shading = QL_SHADE_PHONG;
    st->scene = sc;
    st->material = &g_mat;
    st->prep = prep;
}

/* The Q16 affine interpolants of v's normals and positions at the centre
 * of pixel (x, y) (det: the triangle's doubled signed area, non-zero). */
static void affine_q16(const vtx v[3], double det, int x, int y, ql_vec3 *nn, ql_vec3 *pp)
{
    double px = 16.0 * x + 8, py = 16.0 * y + 8, l1, l2, l0;
    l1 = ((px - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (py - v[0].y)) / det;
    l2 = ((v[1].x - v[0].x) * (py - v[0].y) - (px - v[0].x) * (v[1].y - v[0].y)) / det;
    l0 = 1 - l1 - l2;
#define LERP(f) (ql_fix)floor(l0 * v[0].f + l1 * v[1].f + l2 * v[2].f + 0.5)
    nn->x = LERP(normal.x); nn->y = LERP(normal.y); nn->z = LERP(normal.z);
    pp->x = LERP(pos.x); pp->y = LERP(pos.y); pp->z = LERP(pos.z);
#undef LERP
}

/* ql_shade_fast of the triangle v at (pp, nn), in 8-bit levels. */
static void fast_levels(const ql_shade_prep *prep, const vtx v[3], ql_vec3 pp, ql_vec3 nn, long w[3])
{
    ql_shade_tri stri;
    ql_vec3 tp[3] = { v[0].pos, v[1].pos, v[2].pos }, tn[3] = { v[0].normal, v[1].normal, v[2].normal };
    ql_rgb c;
    ql_shade_prepare_triangle(prep, &stri, tp, tn);
    c = ql_shade_fast(prep, &stri, pp, nn);
    w[0] = refq(255.0 * c.r / 65536);
    w[1] = refq(255.0 * c.g / 65536);
    w[2] = refq(255.0 * c.b / 65536);
}

/*
 * The prepared Phong path in every scene layout it takes: one or two point
 * lights with a local viewer (the specialised spans), directional lights,
 * a viewer at infinity, three lights (the general spans), four point lights
 * with a local viewer (beyond the spans' four vectors: ql_shade_fast per
 * pixel) and Blinn.  Each pixel against ql_shade_fast of the Q16 affine
 * interpolants: within 1 level, >= 90% equal.
 */
static void test_phong_prep_layouts(void)
{
    static uint8_t pix[SW * SH * 3];
    static const char *const name[] = { "1 point, local", "2 point, local", "directional, infinite viewer",
                                         "point + directional, infinite viewer", "3 point, local",
                                         "4 point, local", "2 point, local, Blinn" };
    int cfg;
    qt_case("phong: prepared path in every light/viewer layout = ql_shade_fast within 1 level, >= 90% equal");
    for (cfg = 0; cfg < 7; cfg++) {
        ql_light lt[4];
        ql_scene sc = g_scene;
        ql_shade_prep prep;
        qt_rng r = { 0x5EED0100u + (uint32_t)cfg };
        long n = 0, exact = 0, max = 0;
        int k, rep, nl = cfg == 0 || cfg == 2 ? 1 : cfg == 4 ? 3 : cfg == 5 ? 4 : 2;
        for (k = 0; k < 4; k++) {
            lt[k] = g_light;
            lt[k].position.x = (k & 1 ? -2 : 2) * QL_FIX_ONE + k * 9000;
            lt[k].position.y = (k & 2 ? -1 : 2) * QL_FIX_ONE;
            lt[k].intensity.r = QL_FIX_RATIO(1, 2);
            if ((cfg == 2 && k == 0) || (cfg == 3 && k == 1))
                lt[k].type = QL_LIGHT_DIRECTIONAL;
        }
        sc.lights = lt;
        sc.light_count = (unsigned)nl;
        sc.local_viewer = cfg == 2 || cfg == 3 ? 0 : 1;
        sc.specular_model = cfg == 6 ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
        QT_CHECK(ql_shade_prepare(&prep, &sc, &g_mat), "layout %s: not prepared", name[cfg]);
        for (rep = 0; rep < 30; rep++) {
            ql_band band;
            ql_raster_state st;
            vtx v[3];
            int x, y;
            double det;
            ql_band_init(&band, QL_FMT_RGB888, SW, SH, 0, SH, pix, NULL);
            phong_state(&st, &sc, &prep);
            for (k = 0; k < 3; k++) {
                double th = (double)qt_u32(&r) / 4294967296.0 * 1.2, ph = (double)qt_u32(&r) / 4294967296.0 * 6.28;
                v[k] = VR(&r, -100, SW * 16 + 100, -100, SH * 16 + 100);
                v[k].normal.x = (ql_fix)floor(65536 * sin(th) * cos(ph) + 0.5);
                v[k].normal.y = (ql_fix)floor(65536 * sin(th) * sin(ph) + 0.5);
                v[k].normal.z = (ql_fix)floor(65536 * cos(th) + 0.5);
                v[k].pos.x = qt_range(&r, -65536, 65536);
                v[k].pos.y = qt_range(&r, -65536, 65536);
                v[k].pos.z = qt_range(&r, -20000, 65536);
            }
            ql_raster_triangle(&band, &st, &v[0], &v[1], &v[2]);
            det = (double)(v[1].x - v[0].x) * (v[2].y - v[0].y) - (double)(v[2].x - v[0].x) * (v[1].y - v[0].y);
            if (det == 0)
                continue;
            for (y = 0; y < SH; y++)
                for (x = 0; x < SW; x++) {
                    ql_vec3 nn, pp;
                    uint8_t *p;
                    long d = 0, w[3];
                    int ch;
                    if (!oracle(&v[0], &v[1], &v[2], x, y))
                        continue;
                    affine_q16(v, det, x, y, &nn, &pp);
                    fast_levels(&prep, v, pp, nn, w);
                    p = (uint8_t *)ql_band_pixel(&band, x, y);
                    for (ch = 0; ch < 3; ch++)
                        if (labs(p[ch] - w[ch]) > d) d = labs(p[ch] - w[ch]);
                    n++;
                    exact += d == 0;
                    if (d > max) max = d;
                }
        }
        printf("  %-38s %6ld pixels, %.3f%% equal, max %ld level(s)\n", name[cfg], n,
               100.0 * (double)exact / (double)(n ? n : 1), max);
        QT_CHECK(n > 3000 && max <= 1 && exact * 100 >= n * 90, "layout %s: max %ld, %ld of %ld equal", name[cfg],
                 max, exact, n);
    }
    qt_end();
}

/* A unit vector within about `spread` radians of d (Q16). */
static ql_vec3 near_dir(qt_rng *r, const double d[3], double spread)
{
    double v[3], l;
    ql_vec3 o;
    int k;
    for (k = 0; k < 3; k++)
        v[k] = d[k] + spread * ((double)qt_u32(r) / 4294967296.0 - 0.5);
    l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    o.x = (ql_fix)floor(65536 * v[0] / l + 0.5);
    o.y = (ql_fix)floor(65536 * v[1] / l + 0.5);
    o.z = (ql_fix)floor(65536 * v[2] / l + 0.5);
    return o;
}

/*
 * The prepared Phong spans' lerp modes (interpolated unit vectors): big
 * triangles (10-40 pixels a side) on patches of a unit sphere facing the
 * eye (0, 0, 3), their normals spread by about 4, 16 or 50 degrees and
 * their positions by 0.02 or 0.5, in the one- and two-light layouts (the
 * specialised spans) and with a directional light (the general span).
 * The set-up's mode (ql__pinc_mode) is asserted to cover all three in
 * each layout: every vector interpolated (narrow normals and positions),
 * all but N (wide normals), none (wide positions, or a triangle below 32
 * pixels); it does not depend on the vertex order.  Each pixel is within
 * the prepared path's bounds: against ql_shade_fast of the Q16 affine
 * interpolants within 1 level, >= 90% equal; against the double equation
 * (ql_ref_shade_q) max 3 levels, >= 99.9% within 1.
 */
static void test_phong_lerp_modes(void)
{
    static uint8_t pix[SW * SH * 3];
    static const char *const name[] = { "1 point, local", "2 point, local", "point + directional, local" };
    static const double nsp[4] = { 0.07, 0.28, 0.9, 0.07 }, psp[4] = { 0.02, 0.02, 0.02, 0.5 };
    int cfg;
    qt_case("phong: the prepared spans' lerp modes, each taken; pixels within 1 level of ql_shade_fast "
            "(>= 90% equal) and 3 of the double equation (>= 99.9% within 1)");
    for (cfg = 0; cfg < 3; cfg++) {
        ql_light lt[2];
        ql_scene sc = g_scene;
        ql_shade_prep prep;
        qt_rng r = { 0x5EED0200u + (uint32_t)cfg };
        long n = 0, exact = 0, max = 0, nr = 0, within1r = 0, maxr = 0, modes[3] = { 0, 0, 0 }, order_bad = 0;
        int k, rep;
        for (k = 0; k < 2; k++) {
            lt[k] = g_light;
            lt[k].position.x = (k ? -2 : 2) * QL_FIX_ONE;
            lt[k].position.y = (k ? 1 : 2) * QL_FIX_ONE;
            lt[k].intensity.r = QL_FIX_RATIO(3, 5);
        }
        if (cfg == 2)
            lt[1].type = QL_LIGHT_DIRECTIONAL;
        sc.lights = lt;
        sc.light_count = cfg == 0 ? 1u : 2u;
        QT_CHECK(ql_shade_prepare(&prep, &sc, &g_mat), "layout %s: not prepared", name[cfg]);
        for (rep = 0; rep < 48; rep++) {
            ql_band band;
            ql_raster_state st;
            vtx v[3];
            int x, y, cls = rep % 4, mode;
            double d[3], th = (double)qt_u32(&r) / 4294967296.0 * 0.9, ph = (double)qt_u32(&r) / 4294967296.0 * 6.28;
            double det;
            int32_t side = rep % 12 == 11 ? 4 * 16 : qt_range(&r, 10 * 16, 40 * 16);
            d[0] = sin(th) * cos(ph);
            d[1] = sin(th) * sin(ph);
            d[2] = cos(th);
            ql_band_init(&band, QL_FMT_RGB888, SW, SH, 0, SH, pix, NULL);
            phong_state(&st, &sc, &prep);
            v[0] = VR(&r, 0, SW * 16 - side, 0, SH * 16 - side);
            v[1] = v[0];
            v[2] = v[0];
            v[1].x += side;
            v[1].y += qt_range(&r, 0, side / 2);
            v[2].x += qt_range(&r, 0, side / 2);
            v[2].y += side;
            for (k = 0; k < 3; k++) {
                v[k].normal = near_dir(&r, d, nsp[cls]);
                v[k].pos.x = (ql_fix)floor(65536 * (d[0] + psp[cls] * ((double)qt_u32(&r) / 4294967296.0 - 0.5)) + 0.5);
                v[k].pos.y = (ql_fix)floor(65536 * (d[1] + psp[cls] * ((double)qt_u32(&r) / 4294967296.0 - 0.5)) + 0.5);
                v[k].pos.z = (ql_fix)floor(65536 * (d[2] + psp[cls] * ((double)qt_u32(&r) / 4294967296.0 - 0.5)) + 0.5);
            }
            mode = ql__pinc_mode(&st, &v[0], &v[1], &v[2]);
            if (mode >= 0 && mode <= 2)
                modes[mode]++;
            order_bad += ql__pinc_mode(&st, &v[1], &v[2], &v[0]) != mode || ql__pinc_mode(&st, &v[2], &v[1], &v[0]) != mode;
            memset(pix, 0, sizeof pix);
            ql_raster_triangle(&band, &st, &v[0], &v[1], &v[2]);
            ql_raster_triangle(&band, &st, &v[0], &v[2], &v[1]);   /* whichever winding */
            det = (double)(v[1].x - v[0].x) * (v[2].y - v[0].y) - (double)(v[2].x - v[0].x) * (v[1].y - v[0].y);
            if (det == 0)
                continue;
            for (y = 0; y < SH; y++)
                for (x = 0; x < SW; x++) {
                    ql_vec3 nn, pp;
                    ql_ref_rgb rc;
                    uint8_t *p;
                    long dd = 0, dr = 0, w[3], wr[3];
                    int ch;
                    if (!oracle(&v[0], &v[1], &v[2], x, y) && !oracle(&v[0], &v[2], &v[1], x, y))
                        continue;
                    affine_q16(v, det, x, y, &nn, &pp);
                    fast_levels(&prep, v, pp, nn, w);
                    rc = ql_ref_shade_q(&sc, &g_mat, pp, nn);
                    wr[0] = refq(255.0 * rc.r); wr[1] = refq(255.0 * rc.g); wr[2] = refq(255.0 * rc.b);
                    p = (uint8_t *)ql_band_pixel(&band, x, y);
                    for (ch = 0; ch < 3; ch++) {
                        if (labs(p[ch] - w[ch]) > dd) dd = labs(p[ch] - w[ch]);
                        if (labs(p[ch] - wr[ch]) > dr) dr = labs(p[ch] - wr[ch]);
                    }
                    n++;
                    exact += dd == 0;
                    if (dd > max) max = dd;
                    nr++;
                    within1r += dr <= 1;
                    if (dr > maxr) maxr = dr;
                    if (dr > 1 && getenv("QL_DEBUG"))
                        printf("DBG cfg %d rep %d cls %d mode %d (%d,%d) got %u %u %u double %ld %ld %ld fast %ld %ld %ld\n", cfg, rep, cls, mode, x, y,
                               p[0], p[1], p[2], wr[0], wr[1], wr[2], w[0], w[1], w[2]);
                }
        }
        printf("  %-28s modes none/but N/all %ld/%ld/%ld; %6ld pixels: ql_shade_fast %.3f%% equal, max %ld; "
               "double %.3f%% within 1, max %ld\n", name[cfg], modes[0], modes[1], modes[2], n,
               100.0 * (double)exact / (double)(n ? n : 1), max, 100.0 * (double)within1r / (double)(nr ? nr : 1), maxr);
        QT_CHECK(modes[0] >= 5 && modes[1] >= 5 && modes[2] >= 5, "layout %s: modes %ld/%ld/%ld (each >= 5)",
                 name[cfg], modes[0], modes[1], modes[2]);
        QT_CHECK(order_bad == 0, "layout %s: the mode depends on the vertex order (%ld)", name[cfg], order_bad);
        QT_CHECK(n > 10000 && max <= 1 && exact * 100 >= n * 90, "layout %s: max %ld, %ld of %ld equal", name[cfg],
                 max, exact, n);
        QT_CHECK(maxr <= 3 && within1r * 1000 >= nr * 999, "layout %s: double max %ld, %ld of %ld within 1",
                 name[cfg], maxr, within1r, nr);
        {
            /* a big triangle with zero normals, or at the light: never a lerp
             * mode (and no undefined operation: fuzz_raster found a clz(0)) */
            ql_raster_state st;
            vtx v[3];
            phong_state(&st, &sc, &prep);
            for (k = 0; k < 3; k++) {
                v[k] = V(k == 1 ? 600 : 0, k == 2 ? 600 : 0);
                v[k].pos = lt[0].position;
            }
            QT_CHECK(ql__pinc_mode(&st, &v[0], &v[1], &v[2]) == 0, "layout %s: zero vectors took a lerp mode",
                     name[cfg]);
        }
    }
    qt_end();
}

/* Phong: each pixel equals ql_shade of the double affine interpolant of the
 * normals and positions (rounded to Q16) within 1 level; and the depth test. */
static void test_phong_depth(void)
{
    static uint8_t pix[SW * SH * 3];
    static uint16_t zb[SW * SH];
    int usep;
    for (usep = 0; usep < 3; usep++) {
    qt_rng r = { 0x5EED0007u };
    long n = 0, exact = 0, max = 0, within1 = 0;
    int rep;
    qt_case(usep == 2 ? "phong: prepared path against the double equation of the Q16 affine interpolants: "
                        "max <= 3 levels, >= 99.9% within 1"
            : usep ? "phong: prepared path, pixels = ql_shade_fast(affine normal, position) within 1 level"
                 : "phong: pixels = ql_shade(affine normal, position) within 1 level (RGB888)");
    QT_CHECK(!usep || g_prep.usable, "the test scene is not served by the prepared path");
    for (rep = 0; rep < 40; rep++) {
        ql_band band;
        ql_raster_state st;
        vtx v[3];
        int k, x, y;
        double det;
        ql_band_init(&band, QL_FMT_RGB888, SW, SH, 0, SH, pix, NULL);
        memset(&st, 0, sizeof st);
        st.shading = QL_SHADE_PHONG;
        st.scene = &g_scene;
        st.material = &g_mat;
        st.prep = usep ? &g_prep : NULL;
        for (k = 0; k < 3; k++) {
            double th = (double)qt_u32(&r) / 4294967296.0 * 1.2, ph = (double)qt_u32(&r) / 4294967296.0 * 6.28;
            v[k] = VR(&r, -100, SW * 16 + 100, -100, SH * 16 + 100);
            v[k].normal.x = (ql_fix)floor(65536 * sin(th) * cos(ph) + 0.5);
            v[k].normal.y = (ql_fix)floor(65536 * sin(th) * sin(ph) + 0.5);
            v[k].normal.z = (ql_fix)floor(65536 * cos(th) + 0.5);
            v[k].pos.x = qt_range(&r, -65536, 65536);
            v[k].pos.y = qt_range(&r, -65536, 65536);
            v[k].pos.z = qt_range(&r, -20000, 65536);
        }
        ql_raster_triangle(&band, &st, &v[0], &v[1], &v[2]);
        det = (double)(v[1].x - v[0].x) * (v[2].y - v[0].y) - (double)(v[2].x - v[0].x) * (v[1].y - v[0].y);
        if (det == 0)
            continue;
        for (y = 0; y < SH; y++)
            for (x = 0; x < SW; x++) {
                double px = 16.0 * x + 8, py = 16.0 * y + 8, l1, l2, l0;
                ql_vec3 nn, pp;
                ql_rgb c;
                uint8_t *p;
                long d, w[3];
                int ch;
                if (!oracle(&v[0], &v[1], &v[2], x, y))
                    continue;
                l1 = ((px - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (py - v[0].y)) / det;
                l2 = ((v[1].x - v[0].x) * (py - v[0].y) - (px - v[0].x) * (v[1].y - v[0].y)) / det;
                l0 = 1 - l1 - l2;
#define LERP(f) (ql_fix)floor(l0 * v[0].f + l1 * v[1].f + l2 * v[2].f + 0.5)
                nn.x = LERP(normal.x); nn.y = LERP(normal.y); nn.z = LERP(normal.z);
                pp.x = LERP(pos.x); pp.y = LERP(pos.y); pp.z = LERP(pos.z);
#undef LERP
                if (usep == 2) {
                    ql_ref_rgb rc = ql_ref_shade_q(&g_scene, &g_mat, pp, nn);
                    c.r = (ql_fix)floor(rc.r * 65536 + 0.5);
                    c.g = (ql_fix)floor(rc.g * 65536 + 0.5);
                    c.b = (ql_fix)floor(rc.b * 65536 + 0.5);
                } else if (usep) {
                    ql_shade_tri stri;
                    ql_vec3 tp[3] = { v[0].pos, v[1].pos, v[2].pos }, tn[3] = { v[0].normal, v[1].normal, v[2].normal };
                    ql_shade_prepare_triangle(&g_prep, &stri, tp, tn);
                    c = ql_shade_fast(&g_prep, &stri, pp, nn);
                } else {
                    c = ql_shade(&g_scene, &g_mat, pp, nn);
                }
                w[0] = refq(255.0 * c.r / 65536); w[1] = refq(255.0 * c.g / 65536); w[2] = refq(255.0 * c.b / 65536);
                p = (uint8_t *)ql_band_pixel(&band, x, y);
                d = 0;
                for (ch = 0; ch < 3; ch++)
                    if (labs(p[ch] - w[ch]) > d) d = labs(p[ch] - w[ch]);
                n++;
                exact += d == 0;
                within1 += d <= 1;
                if (d > max) max = d;
                if (d > 1 && getenv("QL_DEBUG"))
                    printf("DBG rep %d (%d,%d) n %d %d %d p %d %d %d got %u %u %u want %ld %ld %ld\n", rep, x, y,
                           nn.x, nn.y, nn.z, pp.x, pp.y, pp.z, p[0], p[1], p[2], w[0], w[1], w[2]);
            }
    }
    printf("  %ld pixels, %.3f%% exact, %.3f%% within 1, max %ld level(s)\n", n,
           100.0 * (double)exact / (double)(n ? n : 1), 100.0 * (double)within1 / (double)(n ? n : 1), max);
    if (usep == 2)
        QT_CHECK(n > 5000 && max <= 3 && within1 * 1000 >= n * 999, "max %ld, %ld of %ld within 1", max,
                 within1, n);
    else
        QT_CHECK(n > 5000 && max <= 1, "max %ld over %ld pixels", max, n);
    qt_end();
    }

    qt_case("depth: nearer triangle wins in either drawing order; LESS passes, equal fails");
    {
        ql_band band;
        ql_raster_state st;
        vtx a[3], b[3];
        int k, x, y, bad = 0, ord;
        memset(&st, 0, sizeof st);
        st.shading = QL_SHADE_FLAT;
        st.depth_test = true;
        for (k = 0; k < 3; k++) {
            a[k] = V(k == 1 ? 1000 : 0, k == 2 ? 760 : 0);
            b[k] = V(k == 1 ? 1000 : 10, k == 2 ? 760 : 40);
        }
        /* a: z from 100 (left) to 30000 (right); b: constant 15000 */
        a[0].z = 100, a[1].z = 30000, a[2].z = 100;
        b[0].z = b[1].z = b[2].z = 15000;
        for (ord = 0; ord < 2; ord++) {
            ql_band_init(&band, QL_FMT_GRAY8, SW, SH, 0, SH, pix, zb);
            ql_band_clear(&band, (ql_rgb){ 0, 0, 0 }, QL_DEPTH_FAR);
            for (k = 0; k < 2; k++) {
                int which = k ^ ord;
                st.flat_color.r = st.flat_color.g = st.flat_color.b = which ? 65536 : 32768;
                ql_raster_triangle(&band, &st, which ? &b[0] : &a[0], which ? &b[1] : &a[1],
                                   which ? &b[2] : &a[2]);
            }
            for (y = 0; y < SH && !bad; y++)
                for (x = 0; x < SW; x++) {
                    int ina = oracle(&a[0], &a[1], &a[2], x, y), inb = oracle(&b[0], &b[1], &b[2], x, y);
                    double za = 100 + (30000.0 - 100) * (16.0 * x + 8) / 1000.0;
                    uint8_t want;
                    if (ina && inb && fabs(za - 15000) < 2)
                        continue; /* too close to call */
                    want = ina && inb ? (za < 15000 ? 128 : 255) : ina ? 128 : inb ? 255 : 0;
                    if (!QT_CHECK(pix[y * SW + x] == want, "order %d pixel (%d,%d): %u want %u", ord, x, y,
                                  pix[y * SW + x], want))
                        bad = 1;
                }
        }
        /* Equal depth: the second draw of the same triangle fails the test. */
        ql_band_init(&band, QL_FMT_GRAY8, SW, SH, 0, SH, pix, zb);
        ql_band_clear(&band, (ql_rgb){ 0, 0, 0 }, QL_DEPTH_FAR);
        st.flat_color.r = st.flat_color.g = st.flat_color.b = 65536;
        QT_CHECK(ql_raster_triangle(&band, &st, &b[0], &b[1], &b[2]) > 0, "first draw");
        st.flat_color.r = 0;
        ql_raster_triangle(&band, &st, &b[0], &b[1], &b[2]);
        QT_CHECK(pix[20 * SW + 30] == 255, "equal depth passed (%u)", pix[20 * SW + 30]);
    }
    qt_end();
}

/* ---------------------------------------------------------------- frame */

typedef struct {
    int renders, flushes;
    int32_t band_y0[64], band_rows[64];
    int32_t fl[64][4];
    const void *fl_px[64];
    const void *rendered_into[64];
    int inflight[2];         /* per buffer index, simulated DMA */
    int order[8], head, tail; /* queue of buffers in flight */
    void *bufs[2];
    ql_frame *frame;
    int violations;
    int draw_row;            /* draw a pixel at this row (-1: none) */
    uint8_t image[40 * 50 * 3];
} fctx;

static void f_render(void *user, const ql_band *b)
{
    fctx *c = (fctx *)user;
    int k;
    if (c->renders < 64) {
        c->band_y0[c->renders] = b->y0;
        c->band_rows[c->renders] = b->rows;
        c->rendered_into[c->renders] = b->pixels;
    }
    for (k = 0; k < 2; k++)
        if (b->pixels == c->bufs[k] && c->inflight[k])
            c->violations++;
    c->renders++;
    if (c->draw_row >= b->y0 && c->draw_row < b->y0 + b->rows)
        ql_band_put(b, 5, c->draw_row, (ql_rgb){ 65536, 0, 0 });
}

static void f_flush(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const void *px)
{
    fctx *c = (fctx *)user;
    int k;
    if (c->flushes < 64) {
        c->fl[c->flushes][0] = x0, c->fl[c->flushes][1] = y0;
        c->fl[c->flushes][2] = x1, c->fl[c->flushes][3] = y1;
        c->fl_px[c->flushes] = px;
    }
    c->flushes++;
    memcpy(c->image + (size_t)y0 * (size_t)(x1 + 1) * 3, px, (size_t)(y1 - y0 + 1) * (size_t)(x1 + 1) * 3);
    for (k = 0; k < 2; k++)
        if (px == c->bufs[k]) {
            c->inflight[k] = 1;
            c->order[c->tail++ & 7] = k;
        }
}

/* The DMA finishes one transfer each time the library idles. */
static void f_idle(void *user)
{
    fctx *c = (fctx *)user;
    if (c->head != c->tail) {
        c->inflight[c->order[c->head++ & 7]] = 0;
        ql_frame_flush_done(c->frame);
    }
}

static void test_frame(void)
{
    static uint8_t buf0[40 * 16 * 3 + 4], buf1[40 * 16 * 3 + 4];
    static uint16_t depth[40 * 16];
    static fctx c;
    ql_frame f;
    ql_frame_config cfg;
    ql_frame_band bands[8];
    int i, ok;

    qt_case("frame: bands walk the screen, last shorter; 0 = 16 rows; taller than the screen = one band");
    memset(&cfg, 0, sizeof cfg);
    memset(&c, 0, sizeof c);
    c.draw_row = -1;
    cfg.format = QL_FMT_RGB888;
    cfg.width = 40;
    cfg.height = 50;
    cfg.pixels[0] = buf0;
    cfg.depth = depth;
    cfg.clear_color = (ql_rgb){ 0, 32768, 65536 };
    cfg.render = f_render;
    cfg.flush = f_flush;
    cfg.user = &c;
    QT_CHECK(ql_frame_init(&f, &cfg) == 0, "init");
    QT_CHECK(ql_frame_band_count(&f) == 4 && QL_FRAME_BAND_COUNT(50, 0) == 4, "band count %d",
             ql_frame_band_count(&f));
    QT_CHECK(ql_frame_render(&f) == 0, "render");
    QT_CHECK(c.renders == 4 && c.flushes == 4, "%d renders %d flushes", c.renders, c.flushes);
    for (i = 0; i < 4 && i < c.flushes; i++) {
        int32_t rows = i < 3 ? 16 : 2;
        QT_CHECK(c.band_y0[i] == 16 * i && c.band_rows[i] == rows, "band %d: y0 %d rows %d", i, c.band_y0[i],
                 c.band_rows[i]);
        QT_CHECK(c.fl[i][0] == 0 && c.fl[i][1] == 16 * i && c.fl[i][2] == 39 && c.fl[i][3] == 16 * i + rows - 1,
                 "flush %d: (%d,%d)-(%d,%d)", i, c.fl[i][0], c.fl[i][1], c.fl[i][2], c.fl[i][3]);
    }
    ok = 1;
    for (i = 0; i < 40 * 50; i++)
        ok &= c.image[3 * i] == 0 && c.image[3 * i + 1] == 128 && c.image[3 * i + 2] == 255;
    QT_CHECK(ok, "flushed pixels are not the clear colour");
    cfg.band_rows = 1;
    ql_frame_init(&f, &cfg);
    memset(&c, 0, sizeof c);
    c.draw_row = -1;
    ql_frame_render(&f);
    QT_CHECK(c.renders == 50 && c.flushes == 50 && f.stats.flushed == 50, "1-row bands: %d", c.renders);
    cfg.band_rows = 60;
    cfg.pixels[0] = c.image; /* big enough for the whole screen */
    {
        static uint8_t whole[40 * 50 * 3];
        static uint16_t wz[40 * 50];
        cfg.pixels[0] = whole;
        cfg.depth = wz;
        ql_frame_init(&f, &cfg);
        memset(&c, 0, sizeof c);
        c.draw_row = -1;
        ql_frame_render(&f);
        QT_CHECK(c.renders == 1 && c.band_rows[0] == 50 && c.fl[0][3] == 49, "one band: %d renders, rows %d",
                 c.renders, c.band_rows[0]);
    }
    cfg.band_rows = -1;
    QT_CHECK(ql_frame_init(&f, &cfg) == -1 && ql_frame_render(&f) == -1, "negative band_rows accepted");
    qt_end();

    qt_case("frame: dirty bands (equal hash not resent), mark clean skips rendering, invalidate");
    cfg.band_rows = 16;
    cfg.pixels[0] = buf0;
    cfg.depth = depth;
    memset(bands, 0, sizeof bands);
    cfg.bands = bands;
    ql_frame_init(&f, &cfg);
    memset(&c, 0, sizeof c);
    c.draw_row = -1;
    ql_frame_render(&f);
    QT_CHECK(c.flushes == 4 && f.stats.flushed == 4, "first frame: %d flushes", c.flushes);
    c.flushes = c.renders = 0;
    ql_frame_render(&f);
    QT_CHECK(c.flushes == 0 && c.renders == 4 && f.stats.unchanged == 4, "same frame: %d flushes %d renders",
             c.flushes, c.renders);
    c.flushes = c.renders = 0;
    c.draw_row = 20;
    ql_frame_render(&f);
    QT_CHECK(c.flushes == 1 && c.fl[0][1] == 16, "one changed band: %d flushes (y0 %d)", c.flushes, c.fl[0][1]);
    c.flushes = c.renders = 0;
    c.draw_row = 40;
    ql_frame_mark_clean(&f, 0, 17); /* bands 0 and 1 */
    ql_frame_render(&f);
    QT_CHECK(c.renders == 2 && f.stats.skipped == 2 && c.band_y0[0] == 32, "clean: %d renders, %d skipped",
             c.renders, f.stats.skipped);
    QT_CHECK(c.flushes == 1 && c.fl[0][1] == 32, "clean: %d flushes", c.flushes);
    c.flushes = c.renders = 0;
    ql_frame_render(&f); /* marks last one frame; band 1 still holds the row-20 pixel on the panel */
    QT_CHECK(c.renders == 4 && c.flushes == 1 && c.fl[0][1] == 16, "after clean: %d renders %d flushes",
             c.renders, c.flushes);
    c.flushes = c.renders = 0;
    ql_frame_invalidate(&f);
    ql_frame_render(&f);
    QT_CHECK(c.flushes == 4, "invalidate: %d flushes", c.flushes);
    qt_end();

    qt_case("frame: double buffering alternates buffers, never renders into one in flight, waits at the end");
    cfg.bands = NULL;
    cfg.pixels[0] = buf0;
    cfg.pixels[1] = buf1;
    cfg.idle = f_idle;
    ql_frame_init(&f, &cfg);
    memset(&c, 0, sizeof c);
    c.draw_row = 33;
    c.frame = &f;
    c.bufs[0] = buf0;
    c.bufs[1] = buf1;
    ql_frame_render(&f);
    QT_CHECK(c.flushes == 4 && c.violations == 0, "%d flushes, %d renders into a buffer in flight", c.flushes,
             c.violations);
    for (i = 0; i < 4; i++)
        QT_CHECK(c.fl_px[i] == (i & 1 ? (void *)buf1 : (void *)buf0), "band %d flushed from the wrong buffer", i);
    QT_CHECK(c.head == c.tail && f.started == f.done, "frame returned with %d transfers in flight",
             c.tail - c.head);
    QT_CHECK(c.image[(33 * 40 + 5) * 3] == 255 && c.image[(33 * 40 + 5) * 3 + 1] == 0, "drawn pixel lost");
    qt_end();
}

/* ---------------------------------------------------------- internals */

static void test_internal(void)
{
    uint32_t d, bad = 0, first = 0;
    qt_rng r = { 0x5EED0077u };
    uint64_t i, n = qt_scaled(20000), diff = 0, drawn = 0;
    static uint16_t pa[SW * SH], pb[SW * SH], za[SW * SH], zb[SW * SH];
    qt_case("internal: ql__recip16(d) = floor((2^32 - 1) / d) for every d in [2^15, 2^16)");
    for (d = 32768u; d < 65536u; d++)
        if (ql__recip16(d) != 0xFFFFFFFFu / d && bad++ == 0)
            first = d;
    QT_CHECK(bad == 0, "%u wrong, first d = %u", bad, first);
    qt_end();

    qt_case("internal: ql__raster_tri_view on a validated band = ql_raster_triangle (pixels, depth, count)");
    for (i = 0; i < n; i++) {
        ql_band ba, bb;
        ql__bandv bv;
        ql_raster_state st;
        vtx v[3];
        int k;
        uint32_t ca, cb;
        int32_t y0 = qt_range(&r, -8, SH), rows = qt_range(&r, 0, SH);
        if (i % 32 == 0) {
            memset(pa, 0, sizeof pa);
            memset(za, 0xFF, sizeof za);
            memcpy(pb, pa, sizeof pa);
            memcpy(zb, za, sizeof za);
        }
        ql_band_init(&ba, QL_FMT_RGB565_BE, SW, SH, y0, rows, pa, za);
        ql_band_init(&bb, QL_FMT_RGB565_BE, SW, SH, y0, rows, pb, zb);
        memset(&st, 0, sizeof st);
        st.shading = (ql_shading)qt_range(&r, 0, 1);
        st.depth_test = true;
        st.cull_back = (qt_u32(&r) & 1) != 0;
        st.flat_color.r = QL_FIX_ONE / 3;
        for (k = 0; k < 3; k++) {
            int32_t sz = (qt_u32(&r) & 1) ? 16 * 6 : 16 * SW;
            v[k] = VR(&r, -sz, 16 * SW + sz, -sz, 16 * SH + sz);
            v[k].z = (uint16_t)qt_range(&r, 0, 65535);
            v[k].color.r = qt_range(&r, 0, QL_FIX_ONE);
            v[k].color.g = qt_range(&r, 0, QL_FIX_ONE);
            v[k].color.b = qt_range(&r, 0, QL_FIX_ONE);
        }
        ca = ql_raster_triangle(&ba, &st, &v[0], &v[1], &v[2]);
        cb = ql__band_view(&bb, &bv) ? ql__raster_tri_view(&bv, &st, &v[0], &v[1], &v[2]) : 0;
        drawn += ca;
        if (ca != cb || memcmp(pa, pb, sizeof pa) || memcmp(za, zb, sizeof za))
            diff++;
    }
    printf("  %llu triangles, %llu pixels covered, %llu differing\n", (unsigned long long)n,
           (unsigned long long)drawn, (unsigned long long)diff);
    QT_CHECK(diff == 0 && drawn > 0, "%llu triangles differ (%llu pixels drawn)",
             (unsigned long long)diff, (unsigned long long)drawn);
    qt_end();
}

int main(void)
{
    setup_scene();
    ql_shade_prepare(&g_prep, &g_scene, &g_mat);
    test_maps();
    test_oracle();
    test_grid();
    test_closed();
    test_pack();
    test_colours();
    test_phong_depth();
    test_phong_prep_layouts();
    test_phong_lerp_modes();
    test_bands();
    test_guard();
    test_frame();
    test_internal();
    return qt_summary();
}
