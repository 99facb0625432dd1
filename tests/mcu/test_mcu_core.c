/*
 * tests/mcu/test_mcu_core.c - the core library on the target itself.
 *
 * Built for the host (gcc, clang) and for every firmware target (Cortex-M0+,
 * Cortex-M4, RV32), from the same source:
 *   - exact checks with 64-bit integer witnesses written here (no 128-bit
 *     type, no libm, so they run on 32-bit targets): ql_fix_mul, ql_fix_div
 *     and ql_fix_sqrt are the exact result rounded to nearest (ties away from
 *     zero) and saturated; ql_fix_rsqrt is within 1 LSB of 2^24/sqrt(a);
 *     add/sub/abs/clamp/from_int/round against int64 arithmetic;
 *   - the build options took effect (ql_config() against what the target
 *     should select);
 *   - digests: CRC-32 of the results of every public core function over a
 *     fixed pseudo-random input stream (vectors, pow, ql_shade on
 *     random scenes, the rasterizer in every format and shading).  Each digest is printed as "digest NAME 0x........";
 *     tests/mcu/same_digests.sh asserts they are equal on the host (gcc,
 *     clang) and on every target, i.e. the integer pipeline is bit-identical
 *     everywhere; the host suite proves the host results accurate.
 * Counts are fixed (not scaled): the digests must cover the same inputs
 * everywhere.  MCU_N_RANDOM overrides the random count of the exact checks.
 */
#ifdef QL_FW
#include "fw.h"
#define QT_PRINTF fw_printf
#define crc32_update fw_crc32
#endif
#include "qtest.h"

#include <qlight/qlight.h>
#include <stdbool.h>

#include "../src/ql_raster.h" /* internal: ql__pinc_mode (the prepared spans' lerp modes) */

#ifndef QL_FW
#include <stddef.h>
static uint32_t crc32_update(uint32_t crc, const void *data, size_t n)
{
    const unsigned char *p = data;
    crc = ~crc;
    while (n--) {
        unsigned k;
        crc ^= *p++;
        for (k = 0; k < 8; k++)
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}
#endif

#ifndef MCU_N_RANDOM
#define MCU_N_RANDOM 100000
#endif
#define SEED 0x5EEDF00D2026ull

static int32_t sat(int64_t v)
{
    return v > INT32_MAX ? INT32_MAX : v < INT32_MIN ? INT32_MIN : (int32_t)v;
}

/* A random int32 with its magnitude spread over all exponents. */
static int32_t rnd_fix(qt_rng *r)
{
    uint32_t u = qt_u32(r);
    unsigned k = qt_u32(r) % 32u;
    int32_t m = (int32_t)((u >> 1) >> k);
    if ((qt_u32(r) & 0x3FFu) == 0)
        return (qt_u32(r) & 1u) ? INT32_MIN : INT32_MAX;
    return (u & 1u) ? -m : m;
}

static const int32_t edges[] = {
    0, 1, -1, 2, -2, 0x7FFF, 0x8000, 0x8001, 0xFFFF, 0x10000, 0x10001, -0x10000,
    0x18000, -0x18000, 0xB504F3, 0xB504F4, -0xB504F3, 0x7FFFFF, 0x800000,
    0x7FFFFFFF, -0x7FFFFFFF, INT32_MIN, 0x40000000, -0x40000000, 12345678, -87654321,
};
#define N_EDGES (sizeof edges / sizeof edges[0])

/* Round |n| / 2^16 to nearest, ties away from zero, with n's sign. */
static int64_t round16(int64_t n)
{
    uint64_t mag = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    int64_t q = (int64_t)((mag + 0x8000u) >> 16);
    return n < 0 ? -q : q;
}

static int32_t want_mul(int32_t a, int32_t b)
{
    return sat(round16((int64_t)a * b));
}

static int32_t want_div(int32_t a, int32_t b)
{
    uint64_t n, d, q;
    bool neg = (a < 0) != (b < 0);
    if (b == 0)
        return a > 0 ? INT32_MAX : a < 0 ? INT32_MIN : 0;
    n = (uint64_t)(a < 0 ? -(int64_t)a : a) << 16;
    d = (uint64_t)(b < 0 ? -(int64_t)b : b);
    q = (2u * n + d) / (2u * d);    /* nearest, ties away: floor(n/d + 1/2) */
    return sat(neg ? -(int64_t)q : (int64_t)q);
}

static uint64_t isqrt64(uint64_t n)
{
    uint64_t r = 0, bit = (uint64_t)1 << 62;
    while (bit > n)
        bit >>= 2;
    while (bit) {
        if (n >= r + bit) {
            n -= r + bit;
            r = (r >> 1) + bit;
        } else {
            r >>= 1;
        }
        bit >>= 2;
    }
    return r;
}

static int32_t want_sqrt(int32_t a)
{
    uint64_t n, r;
    if (a <= 0)
        return 0;
    n = (uint64_t)a << 16;
    r = isqrt64(n);
    /* (r + 1/2)^2 = r^2 + r + 1/4: round up when n - r^2 > r (no ties) */
    if (n - r * r > r)
        r++;
    return (int32_t)r;
}

/* g^2 * a compared with 2^48 (-1, 0, 1), exactly, g <= 2^25. */
static int cmp_g2a(uint64_t g, uint32_t a)
{
    uint64_t g2 = g * g, lo = (g2 & 0xFFFFFFFFu) * a, hi = (g2 >> 32) * a, t;
    if (hi >= (1u << 16))
        return 1;
    t = (hi << 32) + lo;
    return t > ((uint64_t)1 << 48) ? 1 : t < ((uint64_t)1 << 48) ? -1 : 0;
}

/* |got - 2^24/sqrt(a)| <= 1: (got-1)^2 a <= 2^48 <= (got+1)^2 a. */
static int rsqrt_ok(int32_t a, int32_t got)
{
    if (got < 0)
        return 0;
    if (got >= 1 && cmp_g2a((uint64_t)got - 1u, (uint32_t)a) > 0)
        return 0;
    return cmp_g2a((uint64_t)got + 1u, (uint32_t)a) >= 0;
}

static void check_binary(const char *name, int32_t (*f)(int32_t, int32_t),
                         int32_t (*want)(int32_t, int32_t), int nonzero_b)
{
    qt_rng r = { SEED };
    unsigned i, j;
    uint32_t n = 0;
    qt_case(name);
    for (i = 0; i < N_EDGES; i++)
        for (j = 0; j < N_EDGES; j++) {
            int32_t a = edges[i], b = edges[j], got = f(a, b), w = want(a, b);
            n++;
            QT_CHECK(got == w, "%s(%ld, %ld) = %ld, want %ld", name, (long)a, (long)b,
                     (long)got, (long)w);
        }
    for (i = 0; i < MCU_N_RANDOM; i++) {
        int32_t a = rnd_fix(&r), b = rnd_fix(&r), got, w;
        if (nonzero_b && b == 0)
            b = 1;
        got = f(a, b);
        w = want(a, b);
        n++;
        if (!QT_CHECK(got == w, "%s(%ld, %ld) = %ld, want %ld", name, (long)a, (long)b,
                      (long)got, (long)w))
            break;
    }
    QT_PRINTF("  %s: %lu cases exact (bound 0.5 LSB, rounded to nearest)\n", name,
              (unsigned long)n);
    qt_end();
}

static void check_sqrt_rsqrt(void)
{
    qt_rng r = { SEED ^ 1u };
    unsigned i;
    qt_case("sqrt: exact rounding, rsqrt: within 1 LSB");
    for (i = 0; i < N_EDGES + MCU_N_RANDOM; i++) {
        int32_t a = i < N_EDGES ? edges[i] : rnd_fix(&r);
        int32_t s = ql_fix_sqrt(a), w = want_sqrt(a), q = ql_fix_rsqrt(a);
        if (!QT_CHECK(s == w, "ql_fix_sqrt(%ld) = %ld, want %ld", (long)a, (long)s, (long)w))
            break;
        if (a <= 0) {
            if (!QT_CHECK(q == QL_FIX_MAX, "ql_fix_rsqrt(%ld) = %ld, want QL_FIX_MAX", (long)a,
                          (long)q))
                break;
        } else if (!QT_CHECK(rsqrt_ok(a, q), "ql_fix_rsqrt(%ld) = %ld, not within 1 LSB", (long)a,
                             (long)q)) {
            break;
        }
    }
    QT_PRINTF("  sqrt, rsqrt: %lu inputs\n", (unsigned long)(N_EDGES + MCU_N_RANDOM));
    qt_end();
}

static void check_small_ops(void)
{
    qt_rng r = { SEED ^ 2u };
    unsigned i;
    qt_case("add/sub/abs/clamp/from_int/round against int64");
    for (i = 0; i < MCU_N_RANDOM; i++) {
        int32_t a = rnd_fix(&r), b = rnd_fix(&r), lo = a < b ? a : b, hi = a < b ? b : a;
        int32_t c = rnd_fix(&r), k = (int32_t)qt_u32(&r);
        int64_t rd = a < 0 ? -(((int64_t)0 - a + 0x8000) >> 16) : ((int64_t)a + 0x8000) >> 16;
        int ok = ql_fix_add(a, b) == sat((int64_t)a + b) &&
                 ql_fix_sub(a, b) == sat((int64_t)a - b) &&
                 ql_fix_abs(a) == sat(a < 0 ? -(int64_t)a : a) &&
                 ql_fix_clamp(c, lo, hi) == (c < lo ? lo : c > hi ? hi : c) &&
                 ql_fix_from_int(k) == sat((int64_t)k * 65536) &&
                 ql_fix_round(a) == (int32_t)rd;
        if (!QT_CHECK(ok, "a=%ld b=%ld c=%ld k=%ld", (long)a, (long)b, (long)c, (long)k))
            break;
    }
    qt_end();
}

static void check_config(void)
{
    unsigned want;
#if defined(__ARM_ARCH_6M__) || (defined(__riscv) && !defined(__riscv_mul))
    want = 0;
#else
    want = QL_CONFIG_BIT_WIDE_MUL;
#endif
    qt_case("build options took effect");
    QT_CHECK((ql_config() & QL_CONFIG_BIT_WIDE_MUL) == want,
             "ql_config() = 0x%x, want WIDE_MUL bit %u", ql_config(), want);
    QT_PRINTF("  ql_config() = 0x%x\n", ql_config());
    qt_end();
}

/* ------------------------------------------------------------ digests */

static uint32_t crc_i32(uint32_t crc, int32_t v)
{
    unsigned char b[4];
    uint32_t u = (uint32_t)v;
    b[0] = (unsigned char)u;
    b[1] = (unsigned char)(u >> 8);
    b[2] = (unsigned char)(u >> 16);
    b[3] = (unsigned char)(u >> 24);
    return crc32_update(crc, b, 4);
}

static uint32_t crc_vec(uint32_t crc, ql_vec3 v)
{
    return crc_i32(crc_i32(crc_i32(crc, v.x), v.y), v.z);
}

static ql_vec3 rnd_vec(qt_rng *r)
{
    ql_vec3 v;
    v.x = rnd_fix(r);
    v.y = rnd_fix(r);
    v.z = rnd_fix(r);
    return v;
}

/* A coordinate in [-lim, lim] (Q16). */
static ql_fix rnd_coord(qt_rng *r, int32_t lim)
{
    return qt_range(r, -lim * 65536, lim * 65536);
}

static ql_fix rnd_unit01(qt_rng *r)
{
    return qt_range(r, 0, 65536);
}

static ql_rgb rnd_rgb(qt_rng *r, int32_t max)
{
    ql_rgb c;
    c.r = qt_range(r, 0, max);
    c.g = qt_range(r, 0, max);
    c.b = qt_range(r, 0, max);
    return c;
}

static void digest(const char *name, uint32_t crc, unsigned n)
{
    qt_case(name);
    QT_PRINTF("digest %s 0x%08lx (%u results)\n", name, (unsigned long)crc, n);
    QT_CHECK(n > 0, "no results");
    qt_end();
}

/*
 * The rasterizer, bit for bit: random triangles in every format and shading
 * (flat, Gouraud, Phong with ql_shade, Phong with the prepared spans), depth
 * test on and off, dither, culling, into a 48 x 12 band of a 48 x 24
 * screen.  Most triangles are small and inside the band's columns (the lean
 * RGB565 walks and, on armv6-m, the assembly loop, odd and even spans);
 * some are tall (set-up beyond 2^11 subpixels a side), thin slivers, or
 * have arbitrary int32 coordinates (the clipping paths).  The digest covers
 * every return value and the band's pixels and depth after every group.
 */
#define RD_W 48
#define RD_ROWS 12
#define RD_Y0 6
static unsigned char rd_pix[RD_W * RD_ROWS * 3];
static uint16_t rd_depth[RD_W * RD_ROWS];

static void rnd_rvertex(qt_rng *r, unsigned mode, ql_raster_vertex *v)
{
    static const ql_raster_vertex zero_v;
    *v = zero_v;
    switch (mode) {
    case 5: /* tall: up to 250 pixels, inside the columns */
        v->x = qt_range(r, 0, 16 * RD_W);
        v->y = qt_range(r, -16 * 120, 16 * 130);
        break;
    case 6: /* anywhere in int32 */
        v->x = (int32_t)qt_u32(r);
        v->y = (int32_t)qt_u32(r);
        break;
    default: /* around the band, mostly inside its columns */
        v->x = qt_range(r, mode == 4 ? -64 : 0, 16 * RD_W + (mode == 4 ? 64 : 0));
        v->y = qt_range(r, 16 * RD_Y0 - 48, 16 * (RD_Y0 + RD_ROWS) + 48);
        break;
    }
    v->z = (uint16_t)qt_u32(r);
    v->color = rnd_rgb(r, (qt_u32(r) & 7u) ? 65536 : 90000);
    v->normal.x = rnd_coord(r, 1);
    v->normal.y = rnd_coord(r, 1);
    v->normal.z = qt_range(r, 0, 65536);
    v->pos.x = rnd_coord(r, 2);
    v->pos.y = rnd_coord(r, 2);
    v->pos.z = rnd_coord(r, 1);
}

/* The digests' scene around lights l (a local viewer at (0, 0, 3)) and
 * material (the sphere scene's). */
static void digest_scene(ql_scene *sc, ql_material *m, const ql_light *l)
{
    sc->ambient.r = sc->ambient.g = sc->ambient.b = 6554;
    sc->lights = l;
    sc->viewer.z = 3 * 65536;
    sc->local_viewer = 1;
    m->diffuse.r = 52429;
    m->diffuse.g = 19661;
    m->diffuse.b = 13107;
    m->specular.r = m->specular.g = m->specular.b = 65536;
    m->ka = 65536;
    m->kd = 58982;
    m->ks = 39322;
    m->shininess = 32;
}

static void raster_digest(qt_rng *r)
{
    static const ql_format fmts[4] = { QL_FMT_RGB565, QL_FMT_RGB565_BE, QL_FMT_RGB888, QL_FMT_GRAY8 };
    static const ql_light zero_light;
    static const ql_scene zero_scene;
    static const ql_material zero_material;
    static const ql_raster_state zero_st;
    static ql_shade_prep prep;
    ql_light l[2];
    ql_scene sc = zero_scene;
    ql_material m = zero_material;
    uint32_t crc = 0;
    unsigned i, n = 0, g;
    bool usable;
    l[0] = l[1] = zero_light;
    l[0].type = l[1].type = QL_LIGHT_POINT;
    l[0].position.x = 2 * 65536;
    l[0].position.y = 2 * 65536;
    l[0].position.z = 3 * 65536;
    l[0].intensity.r = l[0].intensity.g = l[0].intensity.b = 65536;
    l[1].position.x = -3 * 65536;
    l[1].position.z = 2 * 65536;
    l[1].intensity.r = 52429;
    l[1].intensity.b = 26214;
    l[0].c1 = l[1].c1 = 65536;
    digest_scene(&sc, &m, l);
    for (g = 0; g < 96; g++) {
        ql_band band;
        ql_raster_state st = zero_st;
        ql_format fmt = fmts[g & 3u];
        unsigned shade = (g >> 2) & 3u, bytes;
        ql_rgb bg;
        sc.light_count = 1 + (g >> 4 & 1u);
        usable = ql_shade_prepare(&prep, &sc, &m);
        crc = crc_i32(crc, usable ? 1 : 0);
        (void)ql_band_init(&band, fmt, RD_W, 2 * RD_ROWS, RD_Y0, RD_ROWS, rd_pix, rd_depth);
        band.dither = (g >> 5 & 1u) != 0;
        bg = rnd_rgb(r, 65536);
        ql_band_clear(&band, bg, QL_DEPTH_FAR);
        st.shading = shade == 0 ? QL_SHADE_FLAT : shade == 1 ? QL_SHADE_GOURAUD : QL_SHADE_PHONG;
        st.prep = shade == 3 ? &prep : 0;
        st.depth_test = (g % 3u) != 2u;
        st.cull_back = (g % 5u) == 4u;
        st.flat_color = rnd_rgb(r, 65536);
        st.scene = &sc;
        st.material = &m;
        for (i = 0; i < 24; i++) {
            ql_raster_vertex v[3];
            unsigned k, mode = qt_u32(r) % 8u;
            for (k = 0; k < 3; k++)
                rnd_rvertex(r, mode, &v[k]);
            if (mode == 7) {                /* a sliver: the third vertex near the first */
                v[2].x = v[0].x + qt_range(r, -2, 2);
                v[2].y = v[0].y + qt_range(r, -40, 40);
            }
            crc = crc_i32(crc, (int32_t)ql_raster_triangle(&band, &st, &v[0], &v[1], &v[2]));
            n++;
        }
        bytes = (unsigned)ql_format_bytes(fmt) * RD_W * RD_ROWS;
        crc = crc32_update(crc, rd_pix, bytes);
        crc = crc32_update(crc, rd_depth, sizeof rd_depth);
    }
    digest("raster", crc, n);
}

/*
 * The same for the draw call's usual case alone, where armv6-m builds use
 * their assembly row walks: RGB565 and RGB565_BE with depth, flat and
 * Gouraud, triangles of 1 to about 40 pixels inside the band's columns
 * crossing its top and bottom rows, shared edges (fans around a point) and
 * colours at 0 and 1.
 */
static void raster_lean_digest(qt_rng *r)
{
    static const ql_raster_state zero_st;
    uint32_t crc = 0;
    unsigned g, i, n = 0;
    for (g = 0; g < 64; g++) {
        ql_band band;
        ql_raster_state st = zero_st;
        ql_format fmt = (g & 1u) ? QL_FMT_RGB565_BE : QL_FMT_RGB565;
        int32_t size = 16 * (1 + (int32_t)(g % 5u) * 10);   /* 1 .. 41 pixels */
        ql_raster_vertex hub;
        (void)ql_band_init(&band, fmt, RD_W, 2 * RD_ROWS, RD_Y0, RD_ROWS, rd_pix, rd_depth);
        ql_band_clear(&band, rnd_rgb(r, 65536), QL_DEPTH_FAR);
        st.shading = (g & 2u) ? QL_SHADE_GOURAUD : QL_SHADE_FLAT;
        st.depth_test = true;
        st.flat_color = rnd_rgb(r, 65536);
        rnd_rvertex(r, 0, &hub);
        for (i = 0; i < 48; i++) {
            ql_raster_vertex v[3];
            unsigned k;
            for (k = 0; k < 3; k++) {
                rnd_rvertex(r, 0, &v[k]);
                v[k].x = qt_range(r, 0, 16 * RD_W);
                v[k].y = qt_range(r, 16 * RD_Y0 - size, 16 * (RD_Y0 + RD_ROWS) + size);
                if ((qt_u32(r) & 7u) == 0)
                    v[k].color.r = v[k].color.g = v[k].color.b = (qt_u32(r) & 1u) ? 65536 : 0;
            }
            if (g & 4u) {                   /* a fan: every triangle shares the hub */
                v[0] = hub;
                v[2] = v[1];
                v[2].x = qt_range(r, 0, 16 * RD_W);
            }
            if (i & 1u)
                st.flat_color = rnd_rgb(r, 65536);
            crc = crc_i32(crc, (int32_t)ql_raster_triangle(&band, &st, &v[0], &v[1], &v[2]));
            n++;
            if ((i & 7u) == 7u) {
                crc = crc32_update(crc, rd_pix, 2u * RD_W * RD_ROWS);
                crc = crc32_update(crc, rd_depth, sizeof rd_depth);
            }
        }
    }
    digest("raster_lean", crc, n);
}

/*
 * The prepared Phong spans in each of their lerp modes (none, all but N,
 * all), where armv6-m builds run one assembly span each (and its byte-
 * swapping twin): RGB565, RGB565_BE and RGB888 with depth, one and two
 * point lights and a local viewer, triangles of 10 to 40 pixels a side on
 * patches of a sphere (normals spread by about 2 or 20 degrees, positions
 * by 0.05 or 0.9).  The digest covers the pixels, the depth and how many
 * triangles took each mode, format and light count (asserted: every
 * combination at least 4 times).
 */
static void raster_lerp_digest(qt_rng *r)
{
    static const ql_light zero_light;
    static const ql_scene zero_scene;
    static const ql_material zero_material;
    static const ql_raster_state zero_st;
    static const ql_format fmts[3] = { QL_FMT_RGB565, QL_FMT_RGB565_BE, QL_FMT_RGB888 };
    static ql_shade_prep prep;
    ql_light l[2];
    ql_scene sc = zero_scene;
    ql_material m = zero_material;
    uint32_t crc = 0, seen[3][3][2] = { { { 0 } } };
    unsigned g, i, n = 0, f, k, j, low = 0;
    l[0] = l[1] = zero_light;
    l[0].type = l[1].type = QL_LIGHT_POINT;
    l[0].position.x = 2 * 65536;
    l[0].position.y = 2 * 65536;
    l[0].position.z = 3 * 65536;
    l[0].intensity.r = l[0].intensity.g = l[0].intensity.b = 45000;
    l[1].position.x = -2 * 65536;
    l[1].position.y = 65536;
    l[1].position.z = 3 * 65536;
    l[1].intensity.r = 40000;
    l[1].intensity.g = l[1].intensity.b = 30000;
    l[0].c1 = l[1].c1 = 65536;
    digest_scene(&sc, &m, l);
    for (g = 0; g < 48; g++) {
        ql_band band;
        ql_raster_state st = zero_st;
        unsigned nl = 1u + (g & 1u);
        f = (g >> 1) % 3u;
        sc.light_count = nl;
        if (!ql_shade_prepare(&prep, &sc, &m))
            crc = crc_i32(crc, -1);
        (void)ql_band_init(&band, fmts[f], RD_W, 2 * RD_ROWS, RD_Y0, RD_ROWS, rd_pix, rd_depth);
        ql_band_clear(&band, rnd_rgb(r, 65536), QL_DEPTH_FAR);
        st.shading = QL_SHADE_PHONG;
        st.prep = &prep;
        st.depth_test = true;
        st.scene = &sc;
        st.material = &m;
        for (i = 0; i < 12; i++) {
            ql_raster_vertex v[3];
            unsigned cls = i % 3u;                /* all, all but N, none */
            int32_t nsp = cls == 0 ? 1200 : 12000, psp = cls == 2 ? 30000 : 1600;
            int32_t side = 16 * qt_range(r, 10, 40), cx = qt_range(r, -30000, 30000);
            int32_t cy = qt_range(r, -30000, 30000), mode;
            for (k = 0; k < 3; k++)
                rnd_rvertex(r, 0, &v[k]);
            v[0].x = qt_range(r, 0, 16 * RD_W - side / 2);
            v[0].y = qt_range(r, 16 * RD_Y0 - side, 16 * (RD_Y0 + RD_ROWS));
            v[1].x = v[0].x + side;
            v[1].y = v[0].y + qt_range(r, 0, side / 2);
            v[2].x = v[0].x + qt_range(r, 0, side / 2);
            v[2].y = v[0].y + side;
            for (k = 0; k < 3; k++) {
                v[k].normal.x = cx + qt_range(r, -nsp, nsp);
                v[k].normal.y = cy + qt_range(r, -nsp, nsp);
                v[k].normal.z = 52000 + qt_range(r, -nsp, nsp);
                v[k].pos.x = cx + qt_range(r, -psp, psp);
                v[k].pos.y = cy + qt_range(r, -psp, psp);
                v[k].pos.z = 52000 + qt_range(r, -psp, psp);
            }
            mode = ql__pinc_mode(&st, &v[0], &v[1], &v[2]);
            if (mode >= 0 && mode <= 2)
                seen[mode][f][nl - 1u]++;
            crc = crc_i32(crc, mode);
            /* both windings: one of them is drawn */
            crc = crc_i32(crc, (int32_t)ql_raster_triangle(&band, &st, &v[0], &v[1], &v[2]));
            crc = crc_i32(crc, (int32_t)ql_raster_triangle(&band, &st, &v[0], &v[2], &v[1]));
            n += 2;
        }
        crc = crc32_update(crc, rd_pix, (unsigned)ql_format_bytes(fmts[f]) * RD_W * RD_ROWS);
        crc = crc32_update(crc, rd_depth, sizeof rd_depth);
    }
    qt_case("digest raster_lerp: every lerp mode in every format and light count");
    for (k = 0; k < 3; k++)
        for (f = 0; f < 3; f++)
            for (j = 0; j < 2; j++)
                low += seen[k][f][j] < 4u;
    QT_CHECK(low == 0, "%u mode/format/light combinations taken fewer than 4 times (modes all %lu, but N %lu, "
             "none %lu with one RGB565 light)", low, (unsigned long)seen[2][0][0], (unsigned long)seen[1][0][0],
             (unsigned long)seen[0][0][0]);
    qt_end();
    digest("raster_lerp", crc, n);
}

static void digests(void)
{
    qt_rng r = { SEED ^ 3u };
    uint32_t crc;
    unsigned i, n;

    crc = 0;
    n = 0;
    for (i = 0; i < 4000; i++) {
        ql_vec3 a = rnd_vec(&r), b = rnd_vec(&r);
        crc = crc_i32(crc, ql_vec3_dot(a, b));
        crc = crc_vec(crc, ql_vec3_cross(a, b));
        crc = crc_i32(crc, ql_vec3_length(a));
        crc = crc_vec(crc, ql_vec3_normalize(a));
        crc = crc_vec(crc, ql_vec3_add(a, b));
        crc = crc_vec(crc, ql_vec3_sub(a, b));
        crc = crc_vec(crc, ql_vec3_scale(a, b.x));
        crc = crc_vec(crc, ql_vec3_reflect(ql_vec3_normalize(a), ql_vec3_normalize(b)));
        n += 8;
    }
    digest("vec3", crc, n);

    crc = 0;
    n = 0;
    for (i = 0; i < 20000; i++) {
        ql_fix x = (ql_fix)(qt_u32(&r) % 65537u);
        unsigned e = qt_u32(&r) % 300u;
        crc = crc_i32(crc, ql_spec_pow(x, e));
        n++;
    }
    digest("pow", crc, n);

    crc = 0;
    n = 0;
    for (i = 0; i < 3000; i++) {
        static const ql_light zero_light;
        static const ql_scene zero_scene;
        static const ql_material zero_material;
        ql_light l[4];
        ql_scene s = zero_scene;
        ql_material m = zero_material;
        ql_vec3 p, nrm;
        ql_rgb c;
        unsigned k, nl = 1 + qt_u32(&r) % 4u;
        for (k = 0; k < nl; k++) {
            unsigned t;
            l[k] = zero_light;
            t = qt_u32(&r) % 3u;
            l[k].type = t == 0 ? QL_LIGHT_POINT : t == 1 ? QL_LIGHT_DIRECTIONAL : QL_LIGHT_SPOT;
            l[k].position.x = rnd_coord(&r, 50);
            l[k].position.y = rnd_coord(&r, 50);
            l[k].position.z = rnd_coord(&r, 50);
            l[k].intensity = rnd_rgb(&r, 98304);
            if (qt_u32(&r) & 1u) {
                l[k].c1 = qt_range(&r, 0, 2 * 65536);
                l[k].c2 = qt_range(&r, 0, 32768);
                l[k].c3 = qt_range(&r, 0, 6554);
            }
            l[k].spot_direction.x = rnd_coord(&r, 1);
            l[k].spot_direction.y = rnd_coord(&r, 1);
            l[k].spot_direction.z = rnd_coord(&r, 1);
            l[k].spot_cos_cutoff = rnd_unit01(&r);
            l[k].spot_exponent = qt_u32(&r) % 64u;
        }
        s.ambient = rnd_rgb(&r, 65536);
        s.lights = l;
        s.light_count = nl;
        s.viewer.x = rnd_coord(&r, 50);
        s.viewer.y = rnd_coord(&r, 50);
        s.viewer.z = rnd_coord(&r, 50);
        s.local_viewer = (int)(qt_u32(&r) & 1u);
        s.specular_model = (qt_u32(&r) & 1u) ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
        m.diffuse = rnd_rgb(&r, 65536);
        m.specular = rnd_rgb(&r, 65536);
        m.ka = rnd_unit01(&r);
        m.kd = rnd_unit01(&r);
        m.ks = rnd_unit01(&r);
        m.shininess = qt_u32(&r) % 256u;
        p.x = rnd_coord(&r, 50);
        p.y = rnd_coord(&r, 50);
        p.z = rnd_coord(&r, 50);
        nrm.x = rnd_coord(&r, 5);
        nrm.y = rnd_coord(&r, 5);
        nrm.z = rnd_coord(&r, 5);
        c = ql_shade(&s, &m, p, nrm);
        crc = crc_i32(crc_i32(crc_i32(crc, c.r), c.g), c.b);
        n++;
    }
    digest("shade", crc, n);

    raster_digest(&r);
    raster_lean_digest(&r);
    raster_lerp_digest(&r);
}

int main(void)
{
    check_config();
    check_binary("ql_fix_mul", ql_fix_mul, want_mul, 0);
    check_binary("ql_fix_div", ql_fix_div, want_div, 0);
    check_sqrt_rsqrt();
    check_small_ops();
    digests();
    return qt_summary();
}
