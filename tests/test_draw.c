/*
 * tests/test_draw.c - the draw call.
 *
 * - Bands: rendering band by band (heights 1, 7, 16, 53) gives the full
 *   frame's bytes bit for bit, for every format, dither setting and shading
 *   mode (and Phong through ql_shade_fast), on the sphere (64 x 32) and the
 *   teapot; and the per-band vertex work (with and without memo and cache) gives
 *   the same bytes as the per-frame vertex buffer.
 * - Gouraud through params.prep (ql_shade_fast per vertex) against the
 *   exact ql_shade Gouraud frame, RGB888: the same pixels covered, every
 *   channel within 3 levels (light.h's bound for ql_shade_fast, which
 *   affine interpolation of the vertex colours cannot widen) and >= 99%
 *   within 1; an unusable prep gives the exact frame bit for bit.
 * - Safety: meshes with out-of-range indices draw exactly what the mesh
 *   without those triangles draws, and read only their arrays (exact-size
 *   heap copies: the ASan run catches any stray read; guard words around
 *   the caller's vertex and triangle buffers and the per-band memo catch
 *   stray writes).
 * - Watertight: a closed convex mesh covers each pixel of its silhouette
 *   exactly once with culling (pixels written == pixels covered), twice
 *   without culling or depth, and leaves no hole inside the silhouette.
 * - Clipping: a ground triangle crossing the near plane covers the pixels a
 *   double-precision ray cast says it covers (to within a pixel at the
 *   edges); band/full and buffer/per-band equality hold with clipping too.
 * - Rejection: bounding-sphere rejection never drops a mesh that would
 *   draw a pixel (random cameras, compared with rejection disabled).
 * - Wild input: random int32 matrices and vertices draw without fault.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qtest.h"
#include <qlight/qlight.h>
#include <qlight/mat.h>
#include <qlight/mesh.h>
#include <qlight/raster.h>
#include <qlight/draw.h>
#include "teapot.h"

#define SEED 0xD4A3C0DE2026ull
#define W 96
#define H 80

static ql_vec3 V3(double x, double y, double z)
{
    ql_vec3 v = { (ql_fix)lround(x * 65536), (ql_fix)lround(y * 65536), (ql_fix)lround(z * 65536) };
    return v;
}

typedef struct {
    ql_mat4 model, view, proj;
    ql_light lights[4];
    ql_scene scene;
    ql_material mat;
} setup;

static void make_setup(setup *s, ql_vec3 eye, ql_angle spin, int w, int h)
{
    ql_mat4 r, t;
    memset(s, 0, sizeof *s);
    ql_mat4_rotate_y(&r, spin);
    ql_mat4_rotate_x(&t, 3000);
    ql_mat4_mul(&s->model, &r, &t);
    ql_mat4_look_at(&s->view, eye, V3(0, 0, 0), V3(0, 1, 0));
    ql_mat4_perspective(&s->proj, QL_ANGLE_DEG(45), (ql_fix)(((int64_t)w << 16) / h), V3(0.5, 0, 0).x, V3(40, 0, 0).x);
    s->lights[0].type = QL_LIGHT_POINT;
    s->lights[0].position = V3(2, 2, 3);
    s->lights[0].intensity.r = s->lights[0].intensity.g = s->lights[0].intensity.b = QL_FIX_ONE;
    s->lights[1].type = QL_LIGHT_DIRECTIONAL;
    s->lights[1].position = V3(-1, 0.5, 0.2);
    s->lights[1].intensity.r = V3(0.2, 0, 0).x; s->lights[1].intensity.g = V3(0.3, 0, 0).x;
    s->lights[1].intensity.b = V3(0.9, 0, 0).x;
    s->scene.ambient.r = s->scene.ambient.g = s->scene.ambient.b = V3(0.1, 0, 0).x;
    s->scene.lights = s->lights;
    s->scene.light_count = 2;
    s->scene.viewer = eye;
    s->scene.local_viewer = 1;
    s->mat.diffuse = (ql_rgb){ V3(0.8, 0, 0).x, V3(0.3, 0, 0).x, V3(0.2, 0, 0).x };
    s->mat.specular = (ql_rgb){ QL_FIX_ONE, QL_FIX_ONE, QL_FIX_ONE };
    s->mat.ka = QL_FIX_ONE; s->mat.kd = V3(0.9, 0, 0).x; s->mat.ks = V3(0.6, 0, 0).x;
    s->mat.shininess = 32;
}

static void make_params(ql_draw_params *p, const setup *s, const ql_mesh *m, ql_shading sh)
{
    memset(p, 0, sizeof *p);
    p->mesh = m;
    p->model = &s->model;
    p->view = &s->view;
    p->proj = &s->proj;
    p->scene = &s->scene;
    p->material = &s->mat;
    p->shading = sh;
}

#define GUARD 0x5AA5C33Cu

/* What the carry buffers of render() did (summed over its calls), and in
 * its last call. */
static ql_draw_carry_figures g_carry, g_carry_last;
/* The bands' gamma table (NULL: linear), for every render() call. */
static const uint16_t *g_gamma;

/* Render a whole frame band by band; returns the frame bytes (malloc).
 * per_band: 1 no vertex buffer, 2 the same with memo and cache; 0 vertex
 * buffer; 3 with a carry buffer that holds every set-up, 4 with the
 * smallest carry buffer (set-ups dropped), 5 with a carry buffer and the
 * bands bottom to top, each drawn twice (nothing carried), 6 with a carry
 * buffer, top to bottom, each band drawn twice, 7 with a carry buffer and
 * bands of changing heights (band_rows, 1, band_rows + 5, 3, ...) from
 * y0 = -3, 8 with a carry buffer scribbled on between bands (random bits
 * of random words, header and entries: other pixels may come out, never a
 * write outside the band), 9 per-band work with the row memo (a byte a
 * vertex) and the cache, 10 the row memo alone with the bands bottom to top,
 * each drawn twice.  Sets *writes to the pixels written (of one drawing of
 * each band). */
static uint32_t g_scribble = 0x5C81BB1Eu;
static uint8_t *render(const ql_draw_params *p, ql_format fmt, int dither, int band_rows,
                       int per_band, int w, int h, uint32_t *writes, int *guard_ok)
{
    unsigned bpp = ql_format_bytes(fmt);
    uint8_t *frame = calloc((size_t)w * h * bpp, 1);
    uint8_t *px = malloc((size_t)w * (band_rows + 5) * bpp);
    uint16_t *depth = malloc(sizeof *depth * (size_t)w * (band_rows + 5));
    uint32_t nv = p->mesh->vertex_count, nt = p->mesh->triangle_count;
    /* buffers with guard words on both sides */
    uint32_t *vraw = malloc(sizeof(ql_draw_vertex) * (nv + 2) + 8), *traw = malloc(sizeof(ql_draw_tri) * (nt + 2) + 8);
    ql_draw_vertex *verts = (ql_draw_vertex *)(void *)(vraw + 9);
    ql_draw_tri *tris = (ql_draw_tri *)(void *)(traw + 1);
    ql_draw_ctx ctx;
    int k, rc;
    *writes = 0;
    for (k = 0; k < 9; k++) vraw[k] = GUARD;
    traw[0] = GUARD;
    memset(verts, 0x77, sizeof *verts * nv);
    memcpy((uint8_t *)(verts + nv), &(uint32_t){ GUARD }, 4);
    memcpy((uint8_t *)(tris + nt), &(uint32_t){ GUARD }, 4);
    int rows_memo = per_band == 9 || per_band == 10;
    size_t memo_n = rows_memo ? QL_DRAW_MEMO_ROWS_BYTES(nv, nt) : QL_DRAW_MEMO_BYTES(nv);
    uint8_t *memo = malloc(memo_n + 1);
    int carry = per_band >= 3 && per_band <= 8, reverse = per_band == 5 || per_band == 10;
    int twice = per_band == 5 || per_band == 6 || per_band == 10;
    int mixed = per_band == 7, scribble = per_band == 8;
    uint32_t carry_words = per_band == 4 ? QL_DRAW_CARRY_MIN : 65536u;
    uint32_t *craw = malloc(sizeof *craw * (carry_words + 2));
    craw[0] = craw[carry_words + 1] = GUARD;
    if (carry)
        per_band = 0;
    rc = per_band ? ql_draw_begin(&ctx, p, w, h, NULL, 0, NULL, 0)
                  : ql_draw_begin(&ctx, p, w, h, verts, nv, tris, nt);
    if (rc != QL_DRAW_OK)
        printf("  ql_draw_begin: %d\n", rc);
    /* cache: 16 slots (many collisions) with a guard slot and tag after them */
    ql_draw_vertex *cache = malloc(sizeof *cache * 17);
    uint32_t *tags = malloc(sizeof *tags * 17);
    memset(&cache[16], 0x5A, sizeof cache[16]);
    tags[16] = GUARD;
    memo[memo_n] = 0xA5;
    if (per_band == 2 || rows_memo) {
        ql_draw_set_memo(&ctx, memo, (uint32_t)memo_n);
        if (rows_memo && !QT_CHECK(ctx.memo_rows && ctx.memo == memo, "the row memo was taken"))
            rows_memo = 0;
    }
    if (per_band == 2 || per_band == 9)
        ql_draw_set_cache(&ctx, cache, tags, 16);
    if (carry)
        ql_draw_set_carry(&ctx, craw + 1, carry_words);
    if (mixed) {
        /* bands of changing heights from above the screen (each fits px) */
        static const int add[4] = { 0, -100, 5, -200 };
        int yb = -3, i = 0;
        while (yb < h) {
            int rows = add[i & 3] < -50 ? (add[i & 3] == -100 ? 1 : 3) : band_rows + add[i & 3];
            ql_band b;
            ql_rgb black = { 0, 0, 0 };
            int r, first = yb < 0 ? -yb : 0;
            if (rows > band_rows + 5)
                rows = band_rows + 5;
            ql_band_init(&b, fmt, w, h, yb, rows, px, depth);
            b.dither = dither != 0;
            b.gamma = g_gamma;
            ql_band_clear(&b, black, QL_DEPTH_FAR);
            *writes += ql_draw_band(&ctx, &b);
            for (r = first; r < rows && yb + r < h; r++)
                memcpy(frame + (size_t)(yb + r) * w * bpp, px + (size_t)r * w * bpp, (size_t)w * bpp);
            yb += rows;
            i++;
        }
    }
    for (k = 0; !mixed && k * band_rows < h; k++) {
        int last = (h - 1) / band_rows, rep;
        int yb = (reverse ? last - k : k) * band_rows;
        int rows = h - yb < band_rows ? h - yb : band_rows;
        for (rep = 0; rep < (twice ? 2 : 1); rep++) {
            ql_band b;
            ql_rgb black = { 0, 0, 0 };
            uint32_t n;
            ql_band_init(&b, fmt, w, h, yb, rows, px, depth);
            b.dither = dither != 0;
            b.gamma = g_gamma;
            ql_band_clear(&b, black, QL_DEPTH_FAR);
            n = ql_draw_band(&ctx, &b);
            if (rep == 0)
                *writes += n;
            if (scribble) {
                int j;
                for (j = 0; j < 4; j++) {
                    g_scribble = g_scribble * 1103515245u + 12345u;
                    /* the header (18 words) and the first entries, mostly */
                    craw[1 + (g_scribble >> 8) % ((g_scribble & 1u) ? 64u : 2048u)] ^= 1u << (g_scribble >> 27);
                }
            }
        }
        memcpy(frame + (size_t)yb * w * bpp, px, (size_t)rows * w * bpp);
    }
    memset(&g_carry_last, 0, sizeof g_carry_last);
    if (carry) {
        ql_draw_get_carry_figures(&ctx, &g_carry_last);
        g_carry.reused += g_carry_last.reused;
        g_carry.stored += g_carry_last.stored;
        g_carry.dropped += g_carry_last.dropped;
    }
    {
        uint32_t g1, g2;
        memcpy(&g1, (uint8_t *)(verts + nv), 4);
        memcpy(&g2, (uint8_t *)(tris + nt), 4);
        uint8_t pat[sizeof(ql_draw_vertex)];
        memset(pat, 0x5A, sizeof pat);
        *guard_ok = vraw[8] == GUARD && traw[0] == GUARD && g1 == GUARD && g2 == GUARD &&
                    memo[memo_n] == 0xA5 && tags[16] == GUARD &&
                    memcmp(&cache[16], pat, sizeof pat) == 0 && craw[0] == GUARD &&
                    craw[carry_words + 1] == GUARD;
    }
    free(craw);
    free(memo);
    free(cache);
    free(tags);
    free(px); free(depth); free(vraw); free(traw);
    return frame;
}

static ql_vec3 sp_pos[QL_SPHERE_VERTICES(64, 32)], sp_nrm[QL_SPHERE_VERTICES(64, 32)];
static ql_index sp_idx[3 * QL_SPHERE_TRIANGLES(64, 32)];

static void test_bands(const char *name, const ql_mesh *m, ql_vec3 eye)
{
    static const ql_format fmts[] = { QL_FMT_RGB565, QL_FMT_RGB565_BE, QL_FMT_RGB888, QL_FMT_GRAY8 };
    static const int heights[] = { 1, 7, 16, 53 };
    static const char *const pb_name[8] = {
        "vertex buffer", "per-band work", "per-band work with memo and cache",
        "vertex buffer, carried set-ups", "vertex buffer, smallest carry buffer",
        "vertex buffer, carry buffer, bands bottom to top and twice",
        "per-band work with the row memo and cache", "per-band work, row memo, bands bottom to top and twice"
    };
    static const int pb_mode[8] = { 0, 1, 2, 3, 4, 5, 9, 10 };
    ql_draw_carry_figures before = g_carry;
    uint32_t reused_sh[5] = { 0, 0, 0, 0, 0 };
    setup s;
    char title[160];
    int f, sh, d, hi, combos = 0;
    make_setup(&s, eye, 5000, W, H);
    snprintf(title, sizeof title, "%s: bands (1, 7, 16, 53 rows) == full frame, per-band work == vertex buffer == carried set-ups, all formats x dither x shading (+ Phong and Gouraud prepared)", name);
    qt_case(title);
    ql_shade_prep prep;
    QT_CHECK(ql_shade_prepare(&prep, &s.scene, &s.mat), "the test scene suits ql_shade_fast");
    for (sh = 0; sh < 5; sh++)     /* 3, 4: Phong, Gouraud through ql_shade_fast (params.prep) */
        for (f = 0; f < 4; f++)
            for (d = 0; d < 2; d++) {
                ql_draw_params p;
                uint32_t wfull, w2;
                int gok, covered = 0, i;
                uint8_t *full;
                unsigned bpp = ql_format_bytes(fmts[f]);
                if (d && (fmts[f] == QL_FMT_RGB888)) continue;
                make_params(&p, &s, m, sh == 3 ? QL_SHADE_PHONG : sh == 4 ? QL_SHADE_GOURAUD : (ql_shading)sh);
                if (sh >= 3) p.prep = &prep;
                full = render(&p, fmts[f], d, H, 0, W, H, &wfull, &gok);
                QT_CHECK(gok, "guard words around the vertex/triangle buffers");
                for (i = 0; i < W * H * (int)bpp; i++) covered += full[i] != 0;
                QT_CHECK(wfull > 500 && covered > 500, "the mesh is drawn (%u writes)", wfull);
                for (hi = 0; hi < 4; hi++) {
                    int pb;
                    for (pb = 0; pb < 8; pb++) {
                        uint8_t *img = render(&p, fmts[f], d, heights[hi], pb_mode[pb], W, H, &w2, &gok);
                        QT_CHECK(memcmp(img, full, (size_t)W * H * bpp) == 0,
                                 "shading %d format %d dither %d: %d-row bands (%s) differ from the full frame",
                                 sh, f, d, heights[hi], pb_name[pb]);
                        QT_CHECK(w2 == wfull, "writes %u vs %u", w2, wfull);
                        QT_CHECK(gok, "guard words");
                        if (pb == 3)
                            reused_sh[sh] += g_carry_last.reused;
                        if (pb == 5)
                            QT_CHECK(g_carry_last.reused == 0,
                                     "bands bottom to top reused %u carried set-ups", g_carry_last.reused);
                        free(img);
                        combos++;
                    }
                }
                free(full);
            }
    printf("  %s: %d band/path combinations equal to the full frame\n", name, combos);
    printf("  %s: carry buffers: %u set-ups reused, %u stored, %u dropped (full halves)\n", name,
           g_carry.reused - before.reused, g_carry.stored - before.stored, g_carry.dropped - before.dropped);
    QT_CHECK(g_carry.reused - before.reused > 1000u, "set-ups were carried across band edges");
    for (sh = 0; sh < 5; sh++)
        QT_CHECK(reused_sh[sh] > 0u, "shading %d: no set-up was carried", sh);
    QT_CHECK(g_carry.dropped - before.dropped > 0u, "the smallest carry buffer dropped some set-ups");
    qt_end();
}

/*
 * Carried set-ups in every prepared-Phong layout (the one-light and
 * two-light incremental spans, constant unit vectors for directional lights
 * and a viewer at infinity, ql_shade_fast per pixel for Blinn and for more
 * vectors than the spans take), Gouraud and flat with a gamma table, and
 * band sequences other than plain top to bottom: every one equal to the
 * full frame, each layout's set-ups actually carried in the roomy buffer.
 */
static void test_carry_layouts(const ql_mesh *m, ql_vec3 eye)
{
    static const char *const lname[6] = {
        "1 point light, local viewer", "2 point lights, local viewer",
        "1 directional light, viewer at infinity", "point + directional, local viewer",
        "4 point lights (ql_shade_fast per pixel)", "1 point light, Blinn"
    };
    static const ql_format fmts[3] = { QL_FMT_RGB565_BE, QL_FMT_RGB888, QL_FMT_GRAY8 };
    static const int modes[5] = { 3, 4, 5, 6, 7 };
    int cfg, f, mi, frames = 0;
    qt_case("carry: prepared Phong in every layout, Gouraud and flat with gamma, bands twice, "
            "mixed heights from y0 < 0, the smallest buffer: all == the full frame");
    for (cfg = 0; cfg < 8; cfg++) {
        setup s;
        ql_shade_prep prep;
        ql_draw_params p;
        int i, lay = cfg < 6 ? cfg : 3;
        ql_shading sh = cfg < 6 ? QL_SHADE_PHONG : cfg == 6 ? QL_SHADE_GOURAUD : QL_SHADE_FLAT;
        make_setup(&s, eye, 7000, W, H);
        for (i = 0; i < 4; i++) {
            s.lights[i] = s.lights[0];
            s.lights[i].position = V3(2.0 - 1.3 * i, 2.0 - 0.7 * i, 3.0);
            s.lights[i].intensity.r = s.lights[i].intensity.g = s.lights[i].intensity.b = V3(0.4, 0, 0).x;
        }
        s.scene.light_count = lay == 1 ? 2u : lay == 4 ? 4u : 1u;
        if (lay == 2) {
            s.lights[0].type = QL_LIGHT_DIRECTIONAL;
            s.lights[0].position = V3(-1, 0.5, 0.2);
            s.scene.local_viewer = 0;
        }
        if (lay == 3) {         /* make_setup's own pair: point + directional */
            make_setup(&s, eye, 7000, W, H);
        }
        if (lay == 5)
            s.scene.specular_model = QL_SPECULAR_BLINN;
        make_params(&p, &s, m, sh);
        if (sh == QL_SHADE_PHONG) {
            if (!QT_CHECK(ql_shade_prepare(&prep, &s.scene, &s.mat), "%s: not prepared", lname[lay]))
                continue;
            p.prep = &prep;
        }
        g_gamma = sh == QL_SHADE_PHONG ? NULL : ql_gamma_srgb;
        for (f = 0; f < 3; f++) {
            uint32_t wf, wb;
            int gok, d = f == 2 && cfg == 7;   /* dithered flat GRAY8: not carried, still equal */
            unsigned bpp = ql_format_bytes(fmts[f]);
            uint8_t *full = render(&p, fmts[f], d, H, 0, W, H, &wf, &gok);
            for (mi = 0; mi < 5; mi++) {
                int rows = mi == 4 ? 9 : 16;
                uint8_t *img = render(&p, fmts[f], d, rows, modes[mi], W, H, &wb, &gok);
                QT_CHECK(memcmp(img, full, (size_t)W * H * bpp) == 0 && wb == wf && gok,
                         "%s, shading %d, format %d, carry mode %d: differs from the full frame "
                         "(writes %u vs %u, guards %d)", cfg < 6 ? lname[lay] : cfg == 6 ? "Gouraud+gamma" : "flat+gamma",
                         (int)sh, (int)fmts[f], modes[mi], wb, wf, gok);
                if (modes[mi] == 3 && !d)
                    QT_CHECK(g_carry_last.reused > 0u, "%s, format %d: nothing carried", 
                             cfg < 6 ? lname[lay] : cfg == 6 ? "Gouraud+gamma" : "flat+gamma", (int)fmts[f]);
                if (modes[mi] == 5)
                    QT_CHECK(g_carry_last.reused == 0u, "bottom to top: %u carried", g_carry_last.reused);
                free(img);
                frames++;
            }
            free(full);
        }
    }
    g_gamma = NULL;
    printf("  %d carried frames equal to their full frames (6 Phong layouts, Gouraud and flat with "
           "sRGB gamma, 3 formats, 5 band sequences)\n", frames);
    qt_end();
}

/*
 * A mesh whose indices change between two bands of a frame: a carried
 * set-up is only used for the same triangle (its slot and its vertex
 * indices), so the frame equals that of a context without a carry buffer.
 */
/*
 * Prepared Phong with triangles big enough for the lerp modes (the sphere
 * at 400 x 400: most of its triangles are 32 pixels or more, crossing
 * band edges), carried: equal to the full frame, set-ups reused; and with
 * the carry buffer scribbled on between bands: no write outside the band
 * (guards; the sanitizer build checks the reads).
 */
static void test_carry_lerp(const ql_mesh *m)
{
    static const ql_format fmts[2] = { QL_FMT_RGB565_BE, QL_FMT_RGB888 };
    setup s;
    ql_shade_prep prep;
    ql_draw_params p;
    int f, nl, k;
    qt_case("carry: prepared Phong in its lerp modes (sphere at 400 x 400), carried == the full frame; "
            "a scribbled-on carry buffer draws inside its bands");
    for (nl = 1; nl <= 2; nl++) {
        make_setup(&s, V3(0, 0, 3), 7000, 400, 400);
        s.lights[1] = s.lights[0];
        s.lights[1].position = V3(-2, 1, 3);
        s.scene.light_count = (unsigned)nl;
        make_params(&p, &s, m, QL_SHADE_PHONG);
        if (!QT_CHECK(ql_shade_prepare(&prep, &s.scene, &s.mat), "not prepared"))
            continue;
        p.prep = &prep;
        for (f = 0; f < 2; f++) {
            uint32_t wf, wb;
            int gok;
            unsigned bpp = ql_format_bytes(fmts[f]);
            uint8_t *full = render(&p, fmts[f], 0, 400, 0, 400, 400, &wf, &gok), *img;
            img = render(&p, fmts[f], 0, 16, 3, 400, 400, &wb, &gok);
            QT_CHECK(memcmp(img, full, (size_t)400 * 400 * bpp) == 0 && wb == wf && gok,
                     "%d light(s), format %d: the carried frame differs (writes %u vs %u, guards %d)", nl,
                     (int)fmts[f], wb, wf, gok);
            QT_CHECK(g_carry_last.reused > 100u, "%d light(s), format %d: %u set-ups carried", nl, (int)fmts[f],
                     g_carry_last.reused);
            free(img);
            for (k = 0; k < 4; k++) {
                img = render(&p, fmts[f], 0, 16, 8, 400, 400, &wb, &gok);
                QT_CHECK(gok, "%d light(s), format %d: a guard broken with a scribbled-on carry buffer", nl,
                         (int)fmts[f]);
                free(img);
            }
            free(full);
        }
    }
    qt_end();
}

/* The row memo: its step on tall screens (one row up to 253, then powers
 * of two), the 2-bit memo when the buffer is smaller, and tall frames of
 * per-band work with it equal to the vertex buffer's. */
static void test_rows_memo(const ql_mesh *m)
{
    static const int heights[3] = { 240, 600, 1100 };
    static const unsigned shifts[3] = { 0, 2, 3 };
    static uint8_t memo[QL_DRAW_MEMO_ROWS_BYTES(QL_SPHERE_VERTICES(64, 32), QL_SPHERE_TRIANGLES(64, 32))];
    setup s;
    ql_draw_params p;
    ql_draw_ctx ctx;
    int i, mode;
    qt_case("row memo: steps of a row (up to 253 rows) or a power of two; per-band work with it == the vertex buffer on tall screens");
    for (i = 0; i < 3; i++) {
        make_setup(&s, V3(0, 0, 3), 5000, 120, heights[i]);
        make_params(&p, &s, m, QL_SHADE_GOURAUD);
        QT_CHECK(ql_draw_begin(&ctx, &p, 120, heights[i], NULL, 0, NULL, 0) == QL_DRAW_OK, "begin");
        ql_draw_set_memo(&ctx, memo, QL_DRAW_MEMO_ROWS_BYTES(m->vertex_count, m->triangle_count));
        QT_CHECK(ctx.memo_rows && ctx.memo_shift == shifts[i], "height %d: rows memo %d, shift %u (want %u)",
                 heights[i], ctx.memo_rows, ctx.memo_shift, shifts[i]);
        ql_draw_set_memo(&ctx, memo, QL_DRAW_MEMO_ROWS_BYTES(m->vertex_count, m->triangle_count) - 1u);
        QT_CHECK(!ctx.memo_rows && ctx.memo == memo, "height %d: a byte short takes the 2-bit memo", heights[i]);
        for (mode = 0; mode < 2; mode++) {
            uint32_t wf, wb;
            int gok, gok2;
            uint8_t *full = render(&p, QL_FMT_RGB565, 0, heights[i], 0, 120, heights[i], &wf, &gok);
            uint8_t *img = render(&p, QL_FMT_RGB565, 0, mode ? 7 : 16, mode ? 10 : 9, 120, heights[i], &wb, &gok2);
            QT_CHECK(wf > 1000 && wb == wf && gok && gok2 && memcmp(img, full, (size_t)120 * heights[i] * 2) == 0,
                     "height %d, %s: the frame differs (writes %u vs %u)", heights[i],
                     mode ? "7-row bands bottom to top, twice" : "16-row bands with the cache", wb, wf);
            free(full);
            free(img);
        }
    }
    qt_end();
}

/* Triangles with a vertex just in front of a near plane at a small w: their
 * clipped pieces are made in clip space, where a rounding step moves a
 * piece by many rows on a tall screen, so per-band work (every memo) must
 * not sort them out by their vertices' rows (found in review: per-band
 * work missed pixels of these three).  Also a band of INT32_MAX rows
 * through every band test (its row limits once overflowed). */
static uint32_t one_tri_draw(const ql_draw_params *p, int w, int h, int rows, int mode, uint16_t *img)
{
    static ql_draw_vertex v[3];
    static ql_draw_tri t[8];
    static uint8_t memo[64];
    static uint16_t px[16 * 8], dp[16 * 8];
    ql_draw_ctx c;
    uint32_t n = 0;
    int y;
    if (mode == 0)
        (void)ql_draw_begin(&c, p, w, h, v, 3, t, 8);
    else
        (void)ql_draw_begin(&c, p, w, h, NULL, 0, NULL, 0);
    if (mode == 2)
        ql_draw_set_memo(&c, memo, QL_DRAW_MEMO_BYTES(3));
    if (mode == 3)
        ql_draw_set_memo(&c, memo, QL_DRAW_MEMO_ROWS_BYTES(3, 1));
    for (y = 0; y < h; y += rows) {
        ql_band b;
        ql_rgb k = { 0, 0, 0 };
        int r = h - y < rows ? h - y : rows;
        ql_band_init(&b, QL_FMT_RGB565, w, h, y, r, px, dp);
        ql_band_clear(&b, k, QL_DEPTH_FAR);
        n += ql_draw_band(&c, &b);
        memcpy(img + (size_t)y * w, px, sizeof(uint16_t) * (size_t)w * r);
    }
    return n;
}

static void test_near_small_w(void)
{
    static const struct { int h; int32_t c; ql_vec3 v[3]; } cases[] = {
        { 1000, 40, { { 3, 9, 16 }, { -367, 246, 431 }, { -20, 108, 189 } } },
        { 1000, 40, { { -7, -13, 17 }, { -182, -421, 546 }, { 726, -783, 1017 } } },
        { 32767, 1310, { { -199, -155, 314 }, { 5738, -9387, 19003 }, { -24469, -15264, 30896 } } },
    };
    static ql_vec3 pos[3], nrm[3];
    static ql_index idx[3] = { 0, 1, 2 };
    ql_mesh m = { pos, nrm, idx, 3, 1 };
    ql_mat4 pp;
    ql_draw_params p;
    ql_scene sc;
    ql_material mat;
    unsigned i, mode;
    qt_case("per-band work: triangles clipped at a small w, and bands of saturated heights, as the vertex buffer draws them");
    memset(&sc, 0, sizeof sc);
    memset(&mat, 0, sizeof mat);
    sc.ambient.r = sc.ambient.g = sc.ambient.b = QL_FIX_ONE;
    mat.diffuse.r = mat.diffuse.g = mat.diffuse.b = QL_FIX_ONE;
    mat.ka = QL_FIX_ONE;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int h = cases[i].h;
        uint16_t *ref = calloc((size_t)16 * h, 2), *img = calloc((size_t)16 * h, 2);
        uint32_t n0, n;
        memcpy(pos, cases[i].v, sizeof pos);
        ql_mat4_identity(&pp);
        pp.m[2][2] = 65536; pp.m[2][3] = -cases[i].c; pp.m[3][2] = 65536; pp.m[3][3] = 0;
        memset(&p, 0, sizeof p);
        p.mesh = &m; p.proj = &pp; p.scene = &sc; p.material = &mat;
        p.shading = QL_SHADE_FLAT; p.flags = QL_DRAW_NO_CULL; p.bound_radius = -1;
        n0 = one_tri_draw(&p, 16, h, 8, 0, ref);
        QT_CHECK(n0 > 0, "case %u: the vertex buffer draws the piece (%u)", i, n0);
        for (mode = 1; mode < 4; mode++) {
            n = one_tri_draw(&p, 16, h, 8, (int)mode, img);
            QT_CHECK(n == n0 && memcmp(img, ref, (size_t)16 * h * 2) == 0,
                     "case %u, per-band work %s: %u writes, vertex buffer %u", i,
                     mode == 1 ? "without a memo" : mode == 2 ? "with the 2-bit memo" : "with the row memo", n, n0);
        }
        free(ref);
        free(img);
    }
    {
        /* saturated band heights: every band test, no overflow (UBSan) */
        static ql_vec3 tp[3] = { { 0, 0, 0 }, { 65536, 0, 0 }, { 0, 65536, 0 } };
        static ql_index ti[3] = { 0, 2, 1 };
        static uint16_t px[8 * 8], dp[8 * 8];
        static uint8_t memo[16];
        ql_mesh tm = { tp, nrm, ti, 3, 1 };
        ql_draw_ctx c;
        ql_band b;
        uint32_t want = 0, got;
        memset(&p, 0, sizeof p);
        p.mesh = &tm; p.scene = &sc; p.material = &mat;
        p.shading = QL_SHADE_FLAT; p.flags = QL_DRAW_NO_CULL; p.bound_radius = -1;
        for (mode = 0; mode < 3; mode++) {
            (void)ql_draw_begin(&c, &p, 8, 8, NULL, 0, NULL, 0);
            if (mode == 1) ql_draw_set_memo(&c, memo, QL_DRAW_MEMO_BYTES(3));
            if (mode == 2) ql_draw_set_memo(&c, memo, QL_DRAW_MEMO_ROWS_BYTES(3, 1));
            ql_band_init(&b, QL_FMT_RGB565, 8, 8, 0, 8, px, dp);
            if (mode == 0) want = ql_draw_band(&c, &b);
            b.rows = INT32_MAX;
            got = ql_draw_band(&c, &b);
            QT_CHECK(got == want && want > 0, "mode %u: a band of INT32_MAX rows: %u writes (want %u)", mode, got, want);
        }
    }
    qt_end();
}

static void test_carry_mesh_change(void)
{
    static ql_vec3 pos[QL_SPHERE_VERTICES(32, 16)], nrm[QL_SPHERE_VERTICES(32, 16)];
    static ql_index idx[2][3 * QL_SPHERE_TRIANGLES(32, 16)];
    static uint32_t words[8192];
    static ql_draw_vertex vb[2][QL_SPHERE_VERTICES(32, 16)];
    static ql_draw_tri tb[2][QL_SPHERE_TRIANGLES(32, 16)];
    ql_mesh m;
    setup s;
    ql_draw_params p;
    ql_draw_ctx c[2];
    uint8_t px[2][W * 16 * 2];
    uint16_t dz[2][W * 16];
    uint32_t nt, t, k;
    int y, same = 1, i;
    qt_case("carry: indices changed between bands: the carried frame equals the frame without carry");
    ql_mesh_sphere(&m, pos, nrm, idx[0], QL_SPHERE_VERTICES(32, 16), QL_SPHERE_TRIANGLES(32, 16), 32, 16,
                   QL_FIX_ONE);
    nt = m.triangle_count;
    for (t = 0; t < nt; t++)        /* the next triangle's indices */
        for (k = 0; k < 3; k++)
            idx[1][3 * t + k] = idx[0][3 * ((t + 1) % nt) + k];
    make_setup(&s, V3(0, 0, 3), 3000, W, H);
    make_params(&p, &s, &m, QL_SHADE_GOURAUD);
    for (i = 0; i < 2; i++) {
        m.indices = idx[0];
        QT_CHECK(ql_draw_begin(&c[i], &p, W, H, vb[i], QL_SPHERE_VERTICES(32, 16), tb[i],
                               QL_SPHERE_TRIANGLES(32, 16)) == QL_DRAW_OK, "begin");
    }
    ql_draw_set_carry(&c[0], words, 8192);
    for (y = 0; y < H; y += 16) {
        ql_rgb black = { 0, 0, 0 };
        m.indices = y >= 32 ? idx[1] : idx[0];
        for (i = 0; i < 2; i++) {
            ql_band b;
            ql_band_init(&b, QL_FMT_RGB565, W, H, y, 16, px[i], dz[i]);
            ql_band_clear(&b, black, QL_DEPTH_FAR);
            (void)ql_draw_band(&c[i], &b);
        }
        same &= memcmp(px[0], px[1], sizeof px[0]) == 0;
    }
    QT_CHECK(same, "the carried frame differs from the frame without a carry buffer");
    qt_end();
}

/* Gouraud lit by ql_shade_fast (params.prep) against the exact Gouraud frame. */
static void test_gouraud_prep(const char *name, const ql_mesh *m, ql_vec3 eye)
{
    setup s;
    ql_shade_prep prep, bad;
    ql_draw_params p;
    uint32_t w0, w1;
    int gok, spin;
    long px = 0, within1 = 0, equal = 0, beyond3 = 0, cover_diff = 0;
    int maxd = 0;
    char title[160];
    snprintf(title, sizeof title, "%s: Gouraud with params.prep (ql_shade_fast per vertex) within 3 levels of "
             "ql_shade, >= 99%% within 1; unusable prep = exact", name);
    qt_case(title);
    for (spin = 0; spin < 4; spin++) {
        uint8_t *ex, *fa;
        int i;
        make_setup(&s, eye, (ql_angle)(5000 + 4000 * spin), W, H);
        QT_CHECK(ql_shade_prepare(&prep, &s.scene, &s.mat), "the test scene suits ql_shade_fast");
        make_params(&p, &s, m, QL_SHADE_GOURAUD);
        ex = render(&p, QL_FMT_RGB888, 0, 16, 0, W, H, &w0, &gok);
        p.prep = &prep;
        fa = render(&p, QL_FMT_RGB888, 0, 16, 0, W, H, &w1, &gok);
        QT_CHECK(w0 == w1 && gok, "same pixels written (%u vs %u)", w0, w1);
        for (i = 0; i < W * H; i++) {
            int c, d = 0, ce = 0, cf = 0;
            for (c = 0; c < 3; c++) {
                int e = abs((int)ex[3 * i + c] - (int)fa[3 * i + c]);
                d = e > d ? e : d;
                ce |= ex[3 * i + c];
                cf |= fa[3 * i + c];
            }
            if ((ce != 0) != (cf != 0))
                cover_diff++;
            if (!ce && !cf)
                continue;
            px++;
            within1 += d <= 1;
            equal += d == 0;
            beyond3 += d > 3;
            maxd = d > maxd ? d : maxd;
        }
        free(fa);
        /* an unusable prep: the exact path, bit for bit */
        bad = prep;
        bad.usable = false;
        p.prep = &bad;
        fa = render(&p, QL_FMT_RGB888, 0, 16, 0, W, H, &w1, &gok);
        QT_CHECK(memcmp(fa, ex, (size_t)W * H * 3) == 0, "unusable prep: the exact frame");
        free(fa);
        free(ex);
    }
    printf("  %s: %ld lit pixels, %.3f%% within 1 level (bound >= 99%%), %.3f%% equal, max %d (bound 3), "
           "beyond 3: %ld\n", name, px, px ? 100.0 * (double)within1 / (double)px : 0.0,
           px ? 100.0 * (double)equal / (double)px : 0.0, maxd, beyond3);
    QT_CHECK(px > 2000, "only %ld lit pixels compared", px);
    QT_CHECK(cover_diff < px / 1000 + 4, "%ld pixels lit in one frame only", cover_diff);
    QT_CHECK(beyond3 == 0, "%ld pixels beyond 3 levels (max %d)", beyond3, maxd);
    QT_CHECK((double)within1 >= 0.99 * (double)px, "within 1 level: %ld of %ld", within1, px);
    qt_end();
}

/* Mesh with bad indices: exact-size heap copies, compare with the mesh without them. */
static void test_bad_indices(const ql_mesh *m)
{
    qt_rng r = { SEED };
    setup s;
    ql_mesh bad, good;
    ql_vec3 *pos = malloc(sizeof *pos * m->vertex_count), *nrm = malloc(sizeof *nrm * m->vertex_count);
    ql_index *ib = malloc(sizeof *ib * 3 * m->triangle_count), *ig = malloc(sizeof *ig * 3 * m->triangle_count);
    uint32_t t, ng = 0, nbad = 0, vb;
    int sh;
    qt_case("safety: out-of-range indices are skipped, only the mesh's arrays are read");
    memcpy(pos, m->positions, sizeof *pos * m->vertex_count);
    memcpy(nrm, m->normals, sizeof *nrm * m->vertex_count);
    for (t = 0; t < m->triangle_count; t++) {
        int k;
        int corrupt = qt_u32(&r) % 7u == 0;
        for (k = 0; k < 3; k++)
            ib[3 * t + k] = m->indices[3 * t + k];
        if (corrupt) {
            ql_index wrong = (ql_index)(m->vertex_count + qt_u32(&r) % (65536u - m->vertex_count));
            ib[3 * t + qt_u32(&r) % 3u] = wrong;
            nbad++;
        } else {
            for (k = 0; k < 3; k++) ig[3 * ng + k] = m->indices[3 * t + k];
            ng++;
        }
    }
    bad.positions = pos; bad.normals = nrm; bad.indices = ib;
    bad.vertex_count = m->vertex_count; bad.triangle_count = m->triangle_count;
    good = bad;
    good.indices = ig;
    good.triangle_count = ng;
    QT_CHECK(ql_mesh_validate(&bad, &vb) == QL_MESH_ERR_INDEX, "validation rejects the corrupted mesh");
    make_setup(&s, V3(0, 0, 3), 1234, W, H);
    for (sh = 0; sh < 3; sh++) {
        ql_draw_params p;
        uint32_t w1, w2, w3;
        int g1, g2, g3;
        uint8_t *a, *b, *c;
        make_params(&p, &s, &bad, (ql_shading)sh);
        a = render(&p, QL_FMT_RGB888, 0, 16, 0, W, H, &w1, &g1);
        c = render(&p, QL_FMT_RGB888, 0, 16, 1 + (sh & 1), W, H, &w3, &g3);
        p.mesh = &good;
        b = render(&p, QL_FMT_RGB888, 0, 16, 0, W, H, &w2, &g2);
        QT_CHECK(memcmp(a, b, (size_t)W * H * 3) == 0 && memcmp(c, b, (size_t)W * H * 3) == 0,
                 "shading %d: the corrupted mesh draws what the mesh without those triangles draws", sh);
        QT_CHECK(w1 == w2 && w3 == w2 && g1 && g2 && g3, "writes %u %u %u, guards", w1, w2, w3);
        free(a); free(b); free(c);
    }
    printf("  %u of %u triangles corrupted\n", nbad, m->triangle_count);
    free(pos); free(nrm); free(ib); free(ig);
    qt_end();
}

/* Per-pixel hit counts: every triangle drawn on its own (same vertices,
 * same transform), coverage accumulated. */
static void count_hits(const ql_draw_params *p0, int w, int h, uint8_t *counts)
{
    uint8_t *px = malloc((size_t)w * h);
    uint32_t t;
    memset(counts, 0, (size_t)w * h);
    for (t = 0; t < p0->mesh->triangle_count; t++) {
        ql_mesh one = *p0->mesh;
        ql_draw_params p = *p0;
        ql_draw_ctx c;
        ql_band b;
        ql_rgb black = { 0, 0, 0 };
        int i;
        one.indices = p0->mesh->indices + 3u * t;
        one.triangle_count = 1;
        p.mesh = &one;
        p.bound_radius = -1;
        ql_draw_begin(&c, &p, w, h, NULL, 0, NULL, 0);
        ql_band_init(&b, QL_FMT_GRAY8, w, h, 0, h, px, NULL);
        ql_band_clear(&b, black, QL_DEPTH_FAR);
        if (ql_draw_band(&c, &b) == 0)
            continue;
        for (i = 0; i < w * h; i++)
            counts[i] += px[i] != 0;
    }
    free(px);
}

static void test_watertight(void)
{
    static ql_vec3 cp[24], cn[24];
    static ql_index ci[36];
    ql_mesh sphere, cube;
    int which, rim_total = 0;
    qt_case("watertight: closed convex meshes hit every pixel inside the silhouette exactly once (per-triangle counts)");
    ql_mesh_sphere(&sphere, sp_pos, sp_nrm, sp_idx, sizeof sp_pos / sizeof sp_pos[0],
                   sizeof sp_idx / sizeof sp_idx[0] / 3, 64, 32, QL_FIX_ONE);
    ql_mesh_cube(&cube, cp, cn, ci, 24, 12, V3(0.7, 0, 0).x);
    for (which = 0; which < 2; which++) {
        int spin;
        for (spin = 0; spin < 4; spin++) {
            setup s;
            ql_draw_params p;
            uint32_t wr, wr2;
            int gok, i, covered = 0, holes = 0;
            uint8_t *img, *img2;
            make_setup(&s, V3(0.3, 0.4, 3), spin * 2 * 7919, 160, 160);
            s.mat.ka = QL_FIX_ONE;
            s.scene.ambient.r = s.scene.ambient.g = s.scene.ambient.b = QL_FIX_ONE;   /* every covered pixel non-black */
            make_params(&p, &s, which ? &cube : &sphere, QL_SHADE_FLAT);
            p.flags = QL_DRAW_NO_DEPTH;
            img = render(&p, QL_FMT_GRAY8, 0, 16, 0, 160, 160, &wr, &gok);
            for (i = 0; i < 160 * 160; i++) covered += img[i] != 0;
            /* holes: an uncovered pixel with covered pixels left and right and above and below */
            for (i = 0; i < 160 * 160; i++) {
                int x = i % 160, y = i / 160, l = 0, rr = 0, u = 0, d = 0, k;
                if (img[i]) continue;
                for (k = 0; k < x; k++) l |= img[y * 160 + k] != 0;
                for (k = x + 1; k < 160; k++) rr |= img[y * 160 + k] != 0;
                for (k = 0; k < y; k++) u |= img[k * 160 + x] != 0;
                for (k = y + 1; k < 160; k++) d |= img[k * 160 + x] != 0;
                holes += l && rr && u && d;
            }
            QT_CHECK(covered > 2000, "%s: covered %d", which ? "cube" : "sphere", covered);
            QT_CHECK(holes == 0, "%s spin %d: %d holes", which ? "cube" : "sphere", spin, holes);
            {
                /* Per-pixel counts: inside the silhouette (all 8 neighbours
                 * covered) exactly one hit.  On the silhouette itself a
                 * triangle that is edge-on can snap to front-facing and
                 * overlap its neighbour (the snapped surface folds there):
                 * those pixels are counted and reported, not failed. */
                uint8_t *cnt = malloc(160 * 160);
                uint32_t sum = 0;
                int inner_bad = 0, rim_multi = 0, x, y;
                count_hits(&p, 160, 160, cnt);
                for (y = 0; y < 160; y++)
                    for (x = 0; x < 160; x++) {
                        int q = y * 160 + x, inner = 1, dx, dy;
                        sum += cnt[q];
                        if ((cnt[q] != 0) != (img[q] != 0)) inner_bad++;
                        for (dy = -1; dy <= 1; dy++)
                            for (dx = -1; dx <= 1; dx++) {
                                int xx = x + dx, yy = y + dy;
                                if (xx < 0 || yy < 0 || xx >= 160 || yy >= 160 || !img[yy * 160 + xx]) inner = 0;
                            }
                        if (inner && cnt[q] != 1) inner_bad++;
                        if (!inner && cnt[q] > 1) rim_multi++;
                    }
                QT_CHECK(inner_bad == 0, "%s spin %d: %d interior pixels not hit exactly once", which ? "cube" : "sphere", spin, inner_bad);
                QT_CHECK(sum == wr, "%s spin %d: per-triangle hits %u, draw call writes %u", which ? "cube" : "sphere", spin, sum, wr);
                QT_CHECK(rim_multi <= 4, "%s spin %d: %d silhouette pixels hit twice", which ? "cube" : "sphere", spin, rim_multi);
                rim_total += rim_multi;
                free(cnt);
            }
            p.flags = QL_DRAW_NO_DEPTH | QL_DRAW_NO_CULL;
            img2 = render(&p, QL_FMT_GRAY8, 0, 16, 0, 160, 160, &wr2, &gok);
            QT_CHECK(wr2 >= 2u * (uint32_t)covered && wr2 - 2u * (uint32_t)covered <= 2u * (wr - (uint32_t)covered),
                     "%s spin %d: %u writes without culling, want 2 x %d (+ the silhouette folds)",
                     which ? "cube" : "sphere", spin, wr2, covered);
            if (spin == 0)
                printf("  %s: %d covered pixels, %u writes culled, %u unculled, %d holes\n",
                       which ? "cube" : "sphere", covered, wr, wr2, holes);
            free(img);
            free(img2);
        }
    }
    printf("  silhouette pixels hit twice (snapped folds) over all views: %d\n", rim_total);
    qt_end();
}

/* Ray cast: does the ray through screen point (sx, sy) hit the ground triangle? */
static int ground_in(double sx, double sy, int w, int h, double tanh_, double aspect)
{
    double rx = (2.0 * sx / w - 1) * tanh_ * aspect, ry = (1 - 2.0 * sy / h) * tanh_;
    double t, px, pz, e1, e2, e3;
    if (ry >= 0)
        return 0;
    t = -1 / ry; px = rx * t; pz = -t;          /* hit y = -1 at depth t */
    e1 = (6 - -6) * (pz - 4) - (4 - 4) * (px - -6);
    e2 = (0 - 6) * (pz - 4) - (-30 - 4) * (px - 6);
    e3 = (-6 - 0) * (pz - -30) - (4 - -30) * (px - 0);
    return ((e1 <= 0 && e2 <= 0 && e3 <= 0) || (e1 >= 0 && e2 >= 0 && e3 >= 0)) && t > 0.5 && t < 40;
}

static void test_clip_ground(void)
{
    /* Camera at the origin looking down -z; ground triangle in y = -1
     * reaching behind the camera. */
    static ql_vec3 gp[3], gn[3];
    static ql_index gi[3] = { 0, 1, 2 };
    ql_mesh g = { gp, gn, gi, 3, 1 };
    setup s;
    ql_draw_params p;
    uint32_t wr, wr2, wr3;
    int gok, x, y, wrong = 0, edge = 0, cov = 0;
    uint8_t *img, *img2, *img3;
    const int w = 120, h = 90;
    double tanh_ = tan(45.0 / 2 * 3.14159265358979323846 / 180), aspect = (double)w / h;
    qt_case("clipping: a triangle crossing the near plane covers what a ray cast says");
    gp[0] = V3(-6, -1, 4); gp[1] = V3(6, -1, 4); gp[2] = V3(0, -1, -30);
    gn[0] = gn[1] = gn[2] = V3(0, 1, 0);
    make_setup(&s, V3(0, 0, 0), 0, w, h);
    ql_mat4_identity(&s.model);
    {
        /* look_at from the origin: eye 0, target -z */
        ql_mat4_look_at(&s.view, V3(0, 0, 0), V3(0, 0, -1), V3(0, 1, 0));
    }
    s.scene.ambient.r = s.scene.ambient.g = s.scene.ambient.b = QL_FIX_ONE;
    make_params(&p, &s, &g, QL_SHADE_GOURAUD);
    p.flags = QL_DRAW_NO_CULL;
    img = render(&p, QL_FMT_GRAY8, 0, 16, 0, w, h, &wr, &gok);
    img2 = render(&p, QL_FMT_GRAY8, 0, 7, 2, w, h, &wr2, &gok);
    img3 = render(&p, QL_FMT_GRAY8, 0, h, 0, w, h, &wr3, &gok);
    QT_CHECK(memcmp(img, img2, (size_t)w * h) == 0 && memcmp(img, img3, (size_t)w * h) == 0 && wr == wr2,
             "clipped: bands and per-band work equal the full frame");
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            /* ray through the pixel centre */
            int inside = ground_in(x + 0.5, y + 0.5, w, h, tanh_, aspect), near_edge = 0, dx, dy;
            for (dy = -1; dy <= 1; dy++)
                for (dx = -1; dx <= 1; dx++)
                    near_edge |= ground_in(x + 0.5 + dx, y + 0.5 + dy, w, h, tanh_, aspect) != inside;
            if (near_edge) { edge++; continue; }
            cov += inside;
            wrong += (img[y * w + x] != 0) != inside;
        }
    QT_CHECK(cov > 1000, "covered %d", cov);
    QT_CHECK(wrong == 0, "%d pixels away from the edges disagree with the ray cast", wrong);
    printf("  ground triangle: %d covered (ray cast), %d edge pixels not judged, %d wrong\n", cov, edge, wrong);
    free(img); free(img2); free(img3);
    qt_end();
}

static void test_rejection(const ql_mesh *m)
{
    qt_rng r = { SEED + 7 };
    int n, rejected = 0, drawn = 0;
    qt_case("rejection: the bounding sphere never rejects a mesh that draws");
    /* At least 60 cameras whatever QL_TEST_SCALE, so both outcomes occur. */
    int ncam = (int)qt_scaled(300) < 60 ? 60 : (int)qt_scaled(300);
    for (n = 0; n < ncam; n++) {
        setup s;
        ql_draw_params p;
        ql_draw_ctx c1, c2;
        /* drawn last coordinate first (gcc's argument order, kept) */
        double ez = qt_range(&r, -6000, 6000) / 1000.0, ey = qt_range(&r, -6000, 6000) / 1000.0;
        double ex = qt_range(&r, -6000, 6000) / 1000.0;
        double tz = qt_range(&r, -8000, 8000) / 1000.0, ty = qt_range(&r, -8000, 8000) / 1000.0;
        double tx = qt_range(&r, -8000, 8000) / 1000.0;
        ql_vec3 eye = V3(ex, ey, ez);
        ql_vec3 tgt = V3(tx, ty, tz);
        uint8_t px[W * 3 * 8];
        uint16_t dp[W * 8];
        uint32_t w1 = 0, w2 = 0;
        int y;
        make_setup(&s, eye, 0, W, H);
        ql_mat4_look_at(&s.view, eye, tgt, V3(0, 1, 0));
        make_params(&p, &s, m, QL_SHADE_FLAT);
        ql_draw_begin(&c1, &p, W, H, NULL, 0, NULL, 0);
        p.bound_radius = -1;
        ql_draw_begin(&c2, &p, W, H, NULL, 0, NULL, 0);
        for (y = 0; y < H; y += 8) {
            ql_band b;
            ql_rgb black = { 0, 0, 0 };
            ql_band_init(&b, QL_FMT_RGB888, W, H, y, 8, px, dp);
            ql_band_clear(&b, black, QL_DEPTH_FAR);
            w1 += ql_draw_band(&c1, &b);
            ql_band_clear(&b, black, QL_DEPTH_FAR);
            w2 += ql_draw_band(&c2, &b);
        }
        rejected += !c1.visible;
        drawn += w2 > 0;
        if (!QT_CHECK(w1 == w2, "case %d: %u pixels with rejection, %u without (visible %d)", n, w1, w2, c1.visible))
            break;
    }
    QT_CHECK(rejected > ncam / 30 && drawn > ncam / 30, "both outcomes exercised: %d rejected, %d drawn", rejected, drawn);
    printf("  %d random cameras: %d meshes rejected whole, %d drew pixels\n", n, rejected, drawn);
    qt_end();
}

static void test_wild(void)
{
    qt_rng r = { SEED + 9 };
    static ql_vec3 pos[64], nrm[64];
    static ql_index idx[3 * 64];
    int n;
    qt_case("wild input: random int32 matrices, vertices and indices draw without fault (carried set-ups = per-band work)");
    for (n = 0; n < (int)qt_scaled(400); n++) {
        ql_mesh m = { pos, nrm, idx, 64, 64 };
        ql_mat4 mm, vv, pp;
        ql_light l = { QL_LIGHT_POINT, { 1, 2, 3 }, { 65536, 65536, 65536 }, 0, 0, 0, { 0, 0, 0 }, 0, 0 };
        ql_scene sc;
        ql_material mat;
        ql_draw_params p;
        int i, j, sh = n % 3, dith;
        ql_format fmt;
        uint32_t w1, w2;
        int g1, g2;
        uint8_t *a, *b;
        memset(&sc, 0, sizeof sc);
        memset(&mat, 0, sizeof mat);
        sc.lights = &l; sc.light_count = 1;
        mat.kd = 65536; mat.diffuse.r = 65536;
        for (i = 0; i < 64; i++) {
            int32_t *c = &pos[i].x, *d = &nrm[i].x;
            for (j = 0; j < 3; j++) {
                c[j] = n & 1 ? (int32_t)qt_u32(&r) : qt_range(&r, -3 * 65536, 3 * 65536);
                d[j] = (int32_t)qt_u32(&r);
            }
        }
        for (i = 0; i < 3 * 64; i++) idx[i] = (ql_index)(qt_u32(&r) % 80u);
        for (i = 0; i < 4; i++)
            for (j = 0; j < 4; j++) {
                mm.m[i][j] = n & 2 ? (int32_t)qt_u32(&r) : qt_range(&r, -2 * 65536, 2 * 65536);
                vv.m[i][j] = qt_range(&r, -2 * 65536, 2 * 65536);
                pp.m[i][j] = n & 4 ? (int32_t)qt_u32(&r) : qt_range(&r, -2 * 65536, 2 * 65536);
            }
        memset(&p, 0, sizeof p);
        p.mesh = &m; p.model = &mm; p.view = &vv; p.proj = &pp; p.scene = &sc; p.material = &mat;
        p.shading = (ql_shading)sh;
        p.flags = n & 8 ? QL_DRAW_NO_CULL : 0;
        /* the vertex buffer with carried set-ups (a roomy or the smallest buffer) */
        {
            /* formats and dither vary (dithered flat triangles are never carried) */
            static const ql_format wf[4] = { QL_FMT_RGB565, QL_FMT_RGB565_BE, QL_FMT_RGB888, QL_FMT_GRAY8 };
            fmt = wf[(n >> 5) & 3];
            dith = (n >> 7) & 1;
        }
        a = render(&p, fmt, dith, 5, 3 + ((n >> 4) & 1), 48, 40, &w1, &g1);
        {
            /* per-band work: plain, memo and cache, row memo and cache, row memo */
            static const int pbm[4] = { 1, 2, 9, 10 };
            b = render(&p, fmt, dith, 40, pbm[(n & 1) | ((n >> 7) & 2)], 48, 40, &w2, &g2);
        }
        size_t bytes = (size_t)48 * 40 * ql_format_bytes(fmt);
        if (!QT_CHECK(g1 && g2 && w1 == w2 && memcmp(a, b, bytes) == 0,
                      "case %d: guards %d %d, writes %u %u, images %s", n, g1, g2, w1, w2,
                      memcmp(a, b, bytes) ? "differ" : "equal")) {
            free(a); free(b);
            break;
        }
        free(a); free(b);
    }
    qt_end();
}

static void test_api(void)
{
    ql_draw_ctx c;
    ql_draw_params p;
    ql_mesh m;
    qt_case("api: parameter errors, small buffers fall back to per-band work, vertex_screen");
    ql_mesh_sphere(&m, sp_pos, sp_nrm, sp_idx, sizeof sp_pos / sizeof sp_pos[0], sizeof sp_idx / sizeof sp_idx[0] / 3, 16, 8, QL_FIX_ONE);
    memset(&p, 0, sizeof p);
    QT_CHECK(ql_draw_begin(&c, NULL, W, H, NULL, 0, NULL, 0) == QL_DRAW_ERR_PARAM, "NULL params");
    QT_CHECK(ql_draw_begin(&c, &p, W, H, NULL, 0, NULL, 0) == QL_DRAW_ERR_PARAM && !c.ready, "NULL mesh");
    p.mesh = &m;
    {
        static uint32_t words[QL_DRAW_CARRY_MIN];
        ql_draw_carry_figures f = { 1, 1, 1 };
        ql_draw_set_carry(NULL, words, QL_DRAW_CARRY_MIN);          /* no ctx: nothing */
        memset(&c, 0, sizeof c);
        ql_draw_set_carry(&c, words, QL_DRAW_CARRY_MIN - 1u);
        QT_CHECK(c.carry == NULL, "a carry buffer below QL_DRAW_CARRY_MIN words is not used");
        ql_draw_set_carry(&c, NULL, 1u << 20);
        QT_CHECK(c.carry == NULL, "a NULL carry buffer is not used");
        ql_draw_get_carry_figures(&c, &f);
        QT_CHECK(f.reused == 0 && f.stored == 0 && f.dropped == 0, "no carry buffer: zero figures");
        ql_draw_get_carry_figures(NULL, &f);
        ql_draw_get_carry_figures(&c, NULL);
        ql_draw_set_carry(&c, words, QL_DRAW_CARRY_MIN);
        QT_CHECK(c.carry == words, "a QL_DRAW_CARRY_MIN-word carry buffer is used");
    }
    QT_CHECK(ql_draw_begin(&c, &p, 0, H, NULL, 0, NULL, 0) == QL_DRAW_ERR_PARAM, "width 0");
    QT_CHECK(c.carry == NULL, "ql_draw_begin forgets the carry buffer");
    p.shading = (ql_shading)7;
    QT_CHECK(ql_draw_begin(&c, &p, W, H, NULL, 0, NULL, 0) == QL_DRAW_ERR_PARAM, "bad shading");
    p.shading = QL_SHADE_FLAT;
    m.vertex_count = 70000;
    QT_CHECK(ql_draw_begin(&c, &p, W, H, NULL, 0, NULL, 0) == QL_DRAW_ERR_MESH, "vertex count beyond 16-bit indices");
    m.vertex_count = QL_SPHERE_VERTICES(16, 8);
    {
        static ql_draw_vertex v[200];
        static ql_draw_tri t[300];
        ql_screen_pos sp;
        QT_CHECK(ql_draw_begin(&c, &p, W, H, v, 10, t, 300) == QL_DRAW_ERR_SMALL && c.ready && !c.verts,
                 "small vertex buffer: per-band work");
        QT_CHECK(ql_draw_vertex_screen(&c, 0, &sp) == -1, "no vertex screen without a buffer");
        QT_CHECK(ql_draw_begin(&c, &p, W, H, v, 200, t, 300) == QL_DRAW_OK && c.verts == v, "buffers");
        /* identity view/proj: the sphere fills clip space; vertex 0 (north pole, y = 1) is on the top plane */
        QT_CHECK(ql_draw_vertex_screen(&c, 5, &sp) == 0 || v[5].clip != 0, "vertex_screen");
        QT_CHECK(ql_draw_vertex_screen(&c, 100000, &sp) == -1, "index out of range");
    }
    printf("  sizeof(ql_draw_vertex) = %u, sizeof(ql_draw_tri) = %u, sizeof(ql_draw_ctx) = %u\n",
           (unsigned)sizeof(ql_draw_vertex), (unsigned)sizeof(ql_draw_tri), (unsigned)sizeof(ql_draw_ctx));
    qt_end();
}

int main(void)
{
    ql_mesh sphere;
    ql_mesh_sphere(&sphere, sp_pos, sp_nrm, sp_idx, sizeof sp_pos / sizeof sp_pos[0],
                   sizeof sp_idx / sizeof sp_idx[0] / 3, 64, 32, QL_FIX_ONE);
    test_api();
    test_bands("sphere 64x32", &sphere, V3(0, 0, 3));
    test_bands("teapot", &ql_teapot, V3(0.5, 2.5, 7));
    test_carry_layouts(&sphere, V3(0, 0, 3));
    test_carry_mesh_change();
    test_carry_lerp(&sphere);
    test_rows_memo(&sphere);
    test_near_small_w();
    test_gouraud_prep("sphere 64x32", &sphere, V3(0, 0, 3));
    test_gouraud_prep("teapot", &ql_teapot, V3(0.5, 2.5, 7));
    test_bad_indices(&ql_teapot);
    test_watertight();
    test_clip_ground();
    test_rejection(&ql_teapot);
    test_wild();
    return qt_summary();
}
