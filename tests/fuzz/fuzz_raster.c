/*
 * tests/fuzz/fuzz_raster.c - the rasterizer and band functions (raster.h)
 * on arbitrary bands, triangles and vertex attributes.
 *
 * Every input builds a band (any format value, screen up to 40 x 40 or any
 * int32 size, first row anywhere, 0..24 rows or any int32, stride 0 / padded
 * / too small / odd, misaligned pixels, depth or not, dither, gamma) and a
 * full-frame band of the same screen, then draws up to 8 triangles with any
 * int32 coordinates and attributes into both.  Checked (raster.h contract):
 *   Safety: nothing is written outside the band's pixel and depth buffers
 *     (64 guard bytes each side, poisoned for ASan and compared after),
 *     rows of the band outside the screen and invalid bands are never
 *     written;
 *   bounded work: each call returns at most (on-screen rows x width)
 *     pixels and takes under 1 s of CPU (libFuzzer's -timeout backs it);
 *   Bands: the band's rows equal the full frame's rows bit for bit (pixels
 *     and depth) after every triangle, put and fill_rect;
 *   ql_raster_rows: a triangle changes no row outside [row0, row1);
 *   zero-area triangles draw nothing; culled back faces draw nothing;
 *   Fill rule: two triangles on opposite sides of a shared edge (exact
 *     domain) never both draw a pixel;
 *   ql_band_pixel: non-NULL exactly for on-screen pixels of the band's rows,
 *     at y * stride + x * bpp.
 */
#include <time.h>
#include <qlight/qlight.h>
#include <qlight/raster.h>
#include "fz.h"

__extension__ typedef __int128 i128;

#define SMAX 40

typedef struct {
    ql_band b;
    uint8_t *pix;
    size_t pix_n;
    uint16_t *depth;
    size_t depth_n;
    int valid;
    int32_t r0, r1; /* on-screen rows of the band */
    size_t stride;
    unsigned bpp;
} tband;

static const ql_light fz_light = { QL_LIGHT_POINT, { 10 << 16, -(20 << 16), 30 << 16 },
                                   { 1 << 16, 1 << 16, 1 << 16 }, 0, 0, 0, { 0, 0, 0 }, 0, 0 };

static ql_raster_vertex fz_vertex(fz_in *in, int32_t W, int32_t H, uint8_t mode)
{
    ql_raster_vertex v;
    memset(&v, 0, sizeof v);
    if (mode & 1u) {
        v.x = fz_i32(in);
        v.y = fz_i32(in);
    } else {
        /* within a few pixels of the screen, any subpixel position */
        v.x = (int32_t)(fz_u16(in) % (uint32_t)((W + 8) * 16)) - 64;
        v.y = (int32_t)(fz_u16(in) % (uint32_t)((H + 8) * 16)) - 64;
    }
    v.z = fz_u16(in);
    if (mode & 2u) {
        v.color.r = fz_i32(in);
        v.color.g = fz_i32(in);
        v.color.b = fz_i32(in);
        v.normal.x = fz_i32(in);
        v.normal.y = fz_i32(in);
        v.normal.z = fz_i32(in);
        v.pos.x = fz_i32(in);
        v.pos.y = fz_i32(in);
        v.pos.z = fz_i32(in);
    } else {
        v.color.r = fz_u16(in);
        v.color.g = fz_u16(in);
        v.color.b = fz_u16(in);
        v.normal.x = (int16_t)fz_u16(in);
        v.normal.y = (int16_t)fz_u16(in);
        v.normal.z = 1 << 16;
        v.pos.x = (int16_t)fz_u16(in) * 4;
        v.pos.y = (int16_t)fz_u16(in) * 4;
        v.pos.z = 0;
    }
    return v;
}

static i128 orient(const ql_raster_vertex *a, const ql_raster_vertex *b, const ql_raster_vertex *c)
{
    return (i128)((int64_t)b->x - a->x) * ((int64_t)c->y - a->y) -
           (i128)((int64_t)c->x - a->x) * ((int64_t)b->y - a->y);
}

static int in_exact(const ql_raster_vertex *v)
{
    return v->x > -QL_RASTER_EXACT && v->x < QL_RASTER_EXACT && v->y > -QL_RASTER_EXACT &&
           v->y < QL_RASTER_EXACT;
}

/* Compare band rows with the full frame's rows. */
static void compare(const tband *t, const tband *f, const char *after)
{
    if (!t->valid)
        return;
    size_t rowb = (size_t)t->b.width * t->bpp;
    for (int32_t y = t->r0; y < t->r1; y++) {
        const uint8_t *a = (const uint8_t *)t->b.pixels + (size_t)(y - t->b.y0) * t->stride;
        const uint8_t *b = f->pix + (size_t)y * f->stride;
        if (memcmp(a, b, rowb) != 0) {
            size_t i = 0;
            while (a[i] == b[i]) i++;
            FZ_CHECK(0, "after %s: band row %d differs from the full frame at byte %zu (%02x vs %02x); "
                     "band y0 %d rows %d, screen %dx%d fmt %d dither %d gamma %d",
                     after, y, i, a[i], b[i], t->b.y0, t->b.rows, t->b.width, t->b.height,
                     (int)t->b.format, t->b.dither, t->b.gamma != NULL);
        }
        if (t->depth && f->depth)
            FZ_CHECK(memcmp(t->depth + (size_t)(y - t->b.y0) * t->b.width, f->depth + (size_t)y * f->b.width,
                            (size_t)t->b.width * 2) == 0,
                     "after %s: band depth row %d differs from the full frame", after, y);
    }
}

static void free_band(tband *t)
{
    fz_guard_free(t->pix, t->pix_n);
    if (t->depth)
        fz_guard_free(t->depth, t->depth_n);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in = { data, size };
    uint8_t h0 = fz_u8(&in), h1 = fz_u8(&in), h2 = fz_u8(&in);

    ql_format fmt = (ql_format)(h0 & 3u);
    if ((h0 & 0xC0u) == 0xC0u)
        fmt = (ql_format)fz_u32raw(&in);
    int32_t W = 1 + fz_u8(&in) % SMAX, H = 1 + fz_u8(&in) % SMAX;
    if ((h0 & 0xC4u) == 0xC4u) { /* any size: mostly invalid bands */
        W = fz_i32(&in);
        H = fz_i32(&in);
    }
    int32_t y0 = (int32_t)(int8_t)fz_u8(&in) % (SMAX + 10);
    int32_t rows = fz_u8(&in) % 25;
    if (h1 & 0x80u)
        rows = fz_i32(&in); /* negative or huge: invalid or clipped (allocation capped below) */
    unsigned bpp = ql_format_bytes(fmt);
    unsigned bpp_alloc = bpp ? bpp : 3;
    int32_t Wa = (W >= 1 && W <= QL_SCREEN_MAX) ? W : 4;
    size_t stride = 0;
    switch ((h1 >> 4) & 3u) {
    case 0: stride = 0; break;
    case 1: stride = (size_t)Wa * bpp_alloc + (fz_u8(&in) % 9u); break;
    case 2: { /* maybe too small */
        size_t d = fz_u8(&in) % 3u, full = (size_t)Wa * bpp_alloc;
        stride = full > d ? full - d : 1;
        break;
    }
    default: stride = (size_t)fz_u8(&in) % 200u; break;
    }
    size_t eff = stride ? stride : (size_t)Wa * bpp_alloc;
    int32_t rows_a = rows < 0 ? 0 : rows > 64 ? 64 : rows;
    if (rows > 64)
        rows = 64; /* the buffer must hold rows * stride (negative rows stay: invalid bands) */
    int misalign = (h1 & 0x08u) != 0;

    tband t;
    memset(&t, 0, sizeof t);
    t.pix_n = eff * (size_t)rows_a + (size_t)misalign + 1;
    uint8_t *raw = fz_guard_alloc(t.pix_n, 0x5C);
    t.pix = raw;
    int with_depth = (h1 & 0x04u) != 0;
    if (with_depth) {
        t.depth_n = (size_t)Wa * (size_t)rows_a * 2 + 2;
        t.depth = fz_guard_alloc(t.depth_n, 0x3C);
    }
    memset(&t.b, 0, sizeof t.b);
    t.b.format = fmt;
    t.b.width = W;
    t.b.height = H;
    t.b.y0 = y0;
    t.b.rows = rows;
    t.b.pixels = (h2 & 0x80u) ? NULL : raw + misalign;
    t.b.stride = stride;
    t.b.depth = t.depth;
    t.b.dither = (h1 & 1u) != 0;
    t.b.gamma = (h1 & 2u) ? ql_gamma_srgb : NULL;

    t.valid = t.b.pixels && W >= 1 && W <= QL_SCREEN_MAX && H >= 1 && H <= QL_SCREEN_MAX && rows >= 0 &&
              bpp != 0 && (stride == 0 || stride >= (size_t)W * bpp) &&
              !(bpp == 2 && ((((uintptr_t)t.b.pixels) | stride) & 1u));
    if (t.valid) {
        t.bpp = bpp;
        t.stride = eff;
        int64_t end = (int64_t)y0 + t.b.rows;
        t.r0 = y0 < 0 ? 0 : y0;
        t.r1 = end > H ? H : (int32_t)end;
        if (t.r1 < t.r0) t.r1 = t.r0;
    }
    /* ql_band_init agrees on validity (for the stride 0 / aligned case it covers). */
    if (stride == 0 && t.b.pixels) {
        ql_band tmp;
        int e = ql_band_init(&tmp, fmt, W, H, y0, t.b.rows, t.b.pixels, t.depth);
        FZ_CHECK((e == 0) == (t.valid != 0), "ql_band_init says %d, the contract says valid = %d", e, t.valid);
    }

    /* The full frame of the same screen (only for valid screens). */
    tband f;
    memset(&f, 0, sizeof f);
    /* (a valid screen from any int32 size can be 32767 x 32767: no full frame of that) */
    int have_full = t.valid && (int64_t)W * H <= 256 * 256;
    if (have_full) {
        f.bpp = bpp;
        f.stride = (size_t)W * bpp;
        f.pix_n = f.stride * (size_t)H;
        f.pix = fz_guard_alloc(f.pix_n, 0x5C);
        if (with_depth) {
            f.depth_n = (size_t)W * H * 2;
            f.depth = fz_guard_alloc(f.depth_n, 0x3C);
        }
        FZ_CHECK(ql_band_init(&f.b, fmt, W, H, 0, H, f.pix, f.depth) == 0, "full frame band refused");
        f.b.dither = t.b.dither;
        f.b.gamma = t.b.gamma;
        f.valid = 1;
        f.r0 = 0;
        f.r1 = H;
    }

    /* Snapshot of the band buffer: what must stay (rows off the screen, everything if invalid). */
    uint8_t *snap = malloc(t.pix_n);
    FZ_CHECK(snap != NULL, "malloc");
    memcpy(snap, t.pix, t.pix_n);

    ql_rgb clear = { fz_i32(&in), fz_i32(&in), fz_i32(&in) };
    uint16_t clear_z = fz_u16(&in);
    ql_band_clear(&t.b, clear, clear_z);
    if (have_full) {
        ql_band_clear(&f.b, clear, clear_z);
        compare(&t, &f, "clear");
    }

    ql_material mat;
    memset(&mat, 0, sizeof mat);
    mat.diffuse.r = mat.diffuse.g = mat.diffuse.b = 50000;
    mat.specular.r = mat.specular.g = mat.specular.b = 65536;
    mat.ka = 6000;
    mat.kd = 50000;
    mat.ks = 30000;
    mat.shininess = fz_u8(&in);
    ql_scene sc;
    memset(&sc, 0, sizeof sc);
    sc.ambient.r = sc.ambient.g = sc.ambient.b = 20000;
    sc.lights = &fz_light;
    sc.light_count = 1;
    sc.viewer.z = 1 << 16;
    sc.specular_model = (h2 & 1u) ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
    sc.local_viewer = (h2 & 4u) ? 1 : 0;
    /* The prepared equation (incremental Phong spans) for Phong triangles
     * with op bit 6; unusable when the scene is outside its domain. */
    ql_shade_prep prep;
    ql_shade_prepare(&prep, &sc, &mat);

    int32_t band_area = t.valid ? (t.r1 - t.r0) * W : 0;
    uint8_t *before = have_full ? malloc(f.pix_n) : NULL;

    int ntri = 0;
    while (fz_more(&in) && ntri++ < 8) {
        uint8_t op = fz_u8(&in);
        if ((op & 7u) == 7u) {
            /* 2D: put, fill_rect, band_pixel */
            int32_t x = (op & 8u) ? fz_i32(&in) : (int32_t)fz_u8(&in) % (SMAX + 4) - 2;
            int32_t y = (op & 8u) ? fz_i32(&in) : (int32_t)fz_u8(&in) % (SMAX + 4) - 2;
            int32_t x1 = (op & 16u) ? fz_i32(&in) : (int32_t)(x > INT32_MAX - 16 ? INT32_MAX : x + fz_u8(&in) % 16);
            int32_t y1 = (op & 16u) ? fz_i32(&in) : (int32_t)(y > INT32_MAX - 16 ? INT32_MAX : y + fz_u8(&in) % 16);
            ql_rgb c = { fz_i32(&in), fz_i32(&in), fz_i32(&in) };
            if (op & 32u) {
                ql_band_fill_rect(&t.b, x, y, x1, y1, c);
                if (have_full) ql_band_fill_rect(&f.b, x, y, x1, y1, c);
            } else {
                ql_band_put(&t.b, x, y, c);
                if (have_full) ql_band_put(&f.b, x, y, c);
            }
            void *p = ql_band_pixel(&t.b, x, y);
            int inside = t.valid && x >= 0 && x < W && y >= t.r0 && y < t.r1;
            FZ_CHECK((p != NULL) == inside, "ql_band_pixel(%d, %d) = %p, inside = %d", x, y, p, inside);
            if (p)
                FZ_CHECK((uint8_t *)p == (uint8_t *)t.b.pixels + (size_t)(y - y0) * t.stride + (size_t)x * bpp,
                         "ql_band_pixel(%d, %d) at the wrong address", x, y);
            if (have_full) compare(&t, &f, "put/fill_rect");
            continue;
        }
        ql_raster_state st;
        memset(&st, 0, sizeof st);
        st.shading = (ql_shading)(op % 3u);
        if ((op & 0xF8u) == 0xF8u)
            st.shading = (ql_shading)fz_u32raw(&in);
        st.depth_test = (op & 8u) != 0;
        st.cull_back = (op & 16u) != 0;
        st.flat_color.r = fz_u16(&in);
        st.flat_color.g = fz_u16(&in);
        st.flat_color.b = fz_u16(&in);
        st.scene = (op & 32u) ? NULL : &sc;
        st.material = &mat;
        if (op & 64u)
            st.prep = &prep;
        uint8_t vm = fz_u8(&in);
        ql_raster_vertex v[4];
        for (int k = 0; k < 3; k++)
            v[k] = fz_vertex(&in, have_full ? W : SMAX, have_full ? H : SMAX, (uint8_t)(vm >> (2 * k)));
        i128 area = orient(&v[0], &v[1], &v[2]);

        if (have_full) memcpy(before, f.pix, f.pix_n);
        clock_t c0 = clock();
        uint32_t n = ql_raster_triangle(&t.b, &st, &v[0], &v[1], &v[2]);
        uint32_t nf = have_full ? ql_raster_triangle(&f.b, &st, &v[0], &v[1], &v[2]) : 0;
        double secs = (double)(clock() - c0) / CLOCKS_PER_SEC;
        FZ_CHECK(secs < 1.0, "two triangles took %.2f s of CPU", secs);
        FZ_CHECK(n <= (uint32_t)band_area, "triangle wrote %u pixels into a band of %d", n, band_area);
        if (have_full)
            FZ_CHECK(nf <= (uint32_t)(W * H), "triangle wrote %u pixels into a %dx%d frame", nf, W, H);
        if (area == 0)
            FZ_CHECK(n == 0 && nf == 0, "zero-area triangle wrote %u / %u pixels", n, nf);
        if (st.cull_back && area > 0)
            FZ_CHECK(n == 0 && nf == 0, "culled back face wrote %u / %u pixels", n, nf);
        if (have_full) {
            int32_t r0, r1;
            ql_raster_rows(&v[0], &v[1], &v[2], H, &r0, &r1);
            FZ_CHECK(r0 >= 0 && r1 <= H, "ql_raster_rows [%d, %d) outside [0, %d)", r0, r1, H);
            for (int32_t y = 0; y < H; y++) {
                if (y >= r0 && y < r1)
                    continue;
                FZ_CHECK(memcmp(before + (size_t)y * f.stride, f.pix + (size_t)y * f.stride, f.stride) == 0,
                         "row %d changed, outside ql_raster_rows [%d, %d)", y, r0, r1);
            }
            if (area == 0 || (st.cull_back && area > 0))
                FZ_CHECK(memcmp(before, f.pix, f.pix_n) == 0, "a triangle that draws nothing changed pixels");
            compare(&t, &f, "triangle");
        }

        /* Shared edge: v0 v1 with v2 and a fourth vertex on the other side. */
        if (have_full && (vm & 0x40u)) {
            v[3] = fz_vertex(&in, W, H, 0);
            i128 o2 = area, o3 = orient(&v[0], &v[1], &v[3]);
            if (in_exact(&v[0]) && in_exact(&v[1]) && in_exact(&v[2]) && in_exact(&v[3]) &&
                ((o2 > 0 && o3 < 0) || (o2 < 0 && o3 > 0))) {
                uint8_t *g = fz_guard_alloc((size_t)W * H, 0);
                ql_band gb;
                FZ_CHECK(ql_band_init(&gb, QL_FMT_GRAY8, W, H, 0, H, g, NULL) == 0, "gray band");
                ql_raster_state ws;
                memset(&ws, 0, sizeof ws);
                ws.shading = QL_SHADE_FLAT;
                ws.flat_color.r = ws.flat_color.g = ws.flat_color.b = QL_FIX_ONE;
                uint32_t n1 = ql_raster_triangle(&gb, &ws, &v[0], &v[1], &v[2]);
                uint32_t n2 = ql_raster_triangle(&gb, &ws, &v[1], &v[0], &v[3]);
                uint32_t lit = 0;
                for (int32_t i = 0; i < W * H; i++) lit += g[i] != 0;
                FZ_CHECK(lit == n1 + n2, "shared edge: %u + %u pixels written, %u distinct: a pixel drawn twice",
                         n1, n2, lit);
                fz_guard_free(g, (size_t)W * H);
            }
        }
    }

    /* Rows of the band outside the screen, and invalid bands: untouched. */
    if (!t.valid) {
        FZ_CHECK(memcmp(snap, t.pix, t.pix_n) == 0, "an invalid band was written");
    } else {
        for (int32_t r = 0; r < t.b.rows; r++) {
            int32_t y = y0 + r;
            if (y >= t.r0 && y < t.r1)
                continue;
            size_t off = (size_t)misalign + (size_t)r * t.stride;
            FZ_CHECK(memcmp(snap + off, t.pix + off, (size_t)W * bpp) == 0,
                     "band row %d (screen row %d, outside the %dx%d screen) was written", r, y, W, H);
        }
    }
    free(snap);
    free(before);
    free_band(&t);
    if (have_full)
        free_band(&f);
    return 0;
}
