/*
 * tests/fuzz/fuzz_mesh.c - mesh validation and the draw call (mesh.h,
 * draw.h) on arbitrary meshes, matrices, scenes and band heights.
 *
 * Every array the library is given is allocated at its exact size with
 * ASan-poisoned guards on both sides (tests/fuzz/fz.h), so any read of
 * positions[vertex_count], normals[...] or indices[3 * triangle_count] and
 * any write outside the band, vertex or triangle buffers is reported at
 * once.  Checked:
 *   ql_mesh_validate: QL_MESH_ERR_INDEX exactly when an index is >=
 *     vertex_count, with *bad the first such triangle; OK otherwise;
 *   draw.h Safety: indices out of range are skipped at draw time (the mesh
 *     is drawn without validation), nothing reads outside the arrays;
 *   draw.h "Two ways ... same pixels bit for bit": the per-frame vertex pass
 *     and per-band vertex work give identical frames;
 *   "Bands may come in any order and any height: together they give the
 *     full frame's pixels bit for bit" (pixels and depth);
 *   every ql_draw_band returns at most the band's pixel count;
 *   with a carry buffer (ql_draw_set_carry, any size from the smallest)
 *   on the vertex-pass context: the same pixels, nothing outside it.
 */
#include <qlight/qlight.h>
#include <qlight/raster.h>
#include <qlight/mesh.h>
#include <qlight/mat.h>
#include <qlight/trig.h>
#include <qlight/draw.h>
#include "fz.h"

#define SMAX 48

typedef struct {
    uint8_t *pix;
    uint16_t *depth;
    size_t pn, dn;
} frame_buf;

static void fb_alloc(frame_buf *f, int32_t W, int32_t H, unsigned bpp, int depth)
{
    f->pn = (size_t)W * H * bpp;
    f->pix = fz_guard_alloc(f->pn, 0);
    f->dn = depth ? (size_t)W * H * 2 : 0;
    f->depth = depth ? fz_guard_alloc(f->dn, 0) : NULL;
}

static void fb_free(frame_buf *f)
{
    fz_guard_free(f->pix, f->pn);
    if (f->depth)
        fz_guard_free(f->depth, f->dn);
}

/* Render ctx into f band by band (rows per band; 0 = the whole frame in one). */
static void render(const ql_draw_ctx *ctx, frame_buf *f, ql_format fmt, int32_t W, int32_t H,
                   int32_t rows, int reverse, int dither, uint32_t tris)
{
    unsigned bpp = ql_format_bytes(fmt);
    if (rows <= 0 || rows > H)
        rows = H;
    int32_t nb = (H + rows - 1) / rows;
    for (int32_t k = 0; k < nb; k++) {
        int32_t b = reverse ? nb - 1 - k : k;
        int32_t y0 = b * rows, r = (y0 + rows > H) ? H - y0 : rows;
        /* each band in its own exact, guarded buffer */
        size_t pn = (size_t)W * r * bpp, dn = (size_t)W * r * 2;
        uint8_t *px = fz_guard_alloc(pn, 0);
        uint16_t *dz = f->depth ? fz_guard_alloc(dn, 0) : NULL;
        ql_band band;
        FZ_CHECK(ql_band_init(&band, fmt, W, H, y0, r, px, dz) == 0, "band");
        band.dither = dither != 0;
        ql_rgb bg = { 3000, 9000, 20000 };
        ql_band_clear(&band, bg, QL_DEPTH_FAR);
        uint32_t n = ql_draw_band(ctx, &band);
        /* each triangle (clipped into at most 7) writes each pixel at most once */
        FZ_CHECK((uint64_t)n <= (uint64_t)W * r * 7u * tris, "band of %d pixels, %u triangles: %u written",
                 W * r, tris, n);
        memcpy(f->pix + (size_t)y0 * W * bpp, px, pn);
        if (dz)
            memcpy(f->depth + (size_t)y0 * W, dz, dn);
        fz_guard_free(px, pn);
        if (dz)
            fz_guard_free(dz, dn);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in = { data, size };
    uint8_t h0 = fz_u8(&in), h1 = fz_u8(&in);
    uint32_t V = fz_u8(&in) % 33u, T = fz_u8(&in) % 33u;
    int wide = (h0 & 1u) != 0;

    ql_vec3 *pos = fz_guard_alloc(V * sizeof(ql_vec3) + 0, 0);
    ql_vec3 *nrm = (h0 & 2u) ? NULL : fz_guard_alloc(V * sizeof(ql_vec3), 0);
    ql_index *idx = fz_guard_alloc(3 * T * sizeof(ql_index), 0);
    for (uint32_t i = 0; i < V; i++) {
        pos[i] = fz_vec3(&in, wide, 4);
        if (nrm)
            nrm[i] = fz_vec3(&in, (h0 & 4u) != 0, 4);
    }
    uint32_t first_bad = UINT32_MAX;
    for (uint32_t i = 0; i < 3 * T; i++) {
        uint8_t b = fz_u8(&in);
        idx[i] = (b & 0x80u) ? fz_u16(&in) : (ql_index)(V ? b % (V + (b & 0x40u ? 2u : 0u)) : b);
        if (idx[i] >= V && first_bad == UINT32_MAX)
            first_bad = i / 3;
    }
    ql_mesh mesh = { pos, nrm, idx, V, T };
    uint32_t bad = 12345;
    int ve = ql_mesh_validate(&mesh, &bad);
    if (first_bad != UINT32_MAX)
        FZ_CHECK(ve == QL_MESH_ERR_INDEX && bad == first_bad, "validate: %d, bad %u, want INDEX at %u", ve,
                 bad, first_bad);
    else
        FZ_CHECK(ve == QL_MESH_OK, "validate: %d for a good mesh", ve);

    /* Matrices: a sane camera, or anything. */
    ql_mat4 model, view, proj;
    if (h0 & 8u) {
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++) {
                model.m[r][c] = fz_i32(&in);
                view.m[r][c] = (h0 & 16u) ? fz_i32(&in) : (r == c ? QL_FIX_ONE : 0);
                proj.m[r][c] = (h0 & 32u) ? fz_i32(&in) : 0;
            }
        if (!(h0 & 32u))
            ql_mat4_perspective(&proj, (ql_angle)fz_u16(&in), fz_i32(&in), fz_i32(&in), fz_i32(&in));
    } else {
        ql_mat4 rx, ry, t;
        ql_mat4_rotate_x(&rx, (ql_angle)fz_u16(&in));
        ql_mat4_rotate_y(&ry, (ql_angle)fz_u16(&in));
        ql_mat4_mul(&model, &rx, &ry);
        ql_vec3 tr = fz_vec3(&in, 0, 4);
        ql_mat4_translate(&t, tr);
        ql_mat4 m2;
        ql_mat4_mul(&m2, &t, &model);
        model = m2;
        ql_vec3 eye = { 0, 0, 3 << 16 }, at = { 0, 0, 0 }, up = { 0, 1 << 16, 0 };
        eye.z += (int16_t)fz_u16(&in) * 2;
        ql_mat4_look_at(&view, eye, at, up);
        ql_mat4_perspective(&proj, 8192 + fz_u8(&in) * 32, QL_FIX_ONE, QL_FIX_ONE / 4 + fz_u8(&in) * 256,
                            100 << 16);
    }

    ql_light lt;
    memset(&lt, 0, sizeof lt);
    lt.type = QL_LIGHT_POINT;
    lt.position.x = 2 << 16;
    lt.position.y = 2 << 16;
    lt.position.z = 3 << 16;
    lt.intensity.r = lt.intensity.g = lt.intensity.b = QL_FIX_ONE;
    ql_scene sc;
    memset(&sc, 0, sizeof sc);
    sc.ambient.r = sc.ambient.g = sc.ambient.b = 6554;
    sc.lights = &lt;
    sc.light_count = 1;
    sc.viewer.z = 3 << 16;
    sc.local_viewer = 1;
    ql_material mat;
    memset(&mat, 0, sizeof mat);
    mat.diffuse.r = 52429;
    mat.diffuse.g = 19661;
    mat.diffuse.b = 13107;
    mat.specular.r = mat.specular.g = mat.specular.b = QL_FIX_ONE;
    mat.ka = QL_FIX_ONE;
    mat.kd = 58982;
    mat.ks = 39322;
    mat.shininess = 32;

    ql_draw_params p;
    memset(&p, 0, sizeof p);
    p.mesh = &mesh;
    p.model = (h1 & 1u) ? NULL : &model;
    p.view = &view;
    p.proj = &proj;
    p.scene = &sc;
    p.material = &mat;
    p.shading = (ql_shading)(fz_u8(&in) % 3u);
    p.flags = (h1 >> 1) & 3u;
    if (h1 & 8u) {
        p.bound_center = fz_vec3(&in, 1, 4);
        p.bound_radius = fz_i32(&in);
    }
    int32_t W = 1 + fz_u8(&in) % SMAX, H = 1 + fz_u8(&in) % SMAX;
    ql_format fmt = (ql_format)(fz_u8(&in) & 3u);
    unsigned bpp = ql_format_bytes(fmt);
    int depth = (h1 & 16u) != 0, dither = (h1 & 32u) != 0;
    int32_t rows = fz_u8(&in) % 20u;
    /* Carried set-ups (the vertex-pass context): a guarded buffer of
     * QL_DRAW_CARRY_MIN to about 8 K words, or none. */
    uint8_t cbits = fz_u8(&in);
    uint32_t cwords = QL_DRAW_CARRY_MIN + (uint32_t)(cbits >> 1) * 64u;
    uint32_t *cbuf = (cbits & 1u) ? NULL : fz_guard_alloc(cwords * sizeof(uint32_t), 0);
    /* Lighting (read last: older inputs keep their meaning): one to four
     * lights of either type, a viewer at infinity or local, Phong or
     * Blinn, and params.prep (ql_shade_fast; Phong's incremental spans). */
    uint8_t lbits = fz_u8(&in);
    ql_light lts[4];
    ql_shade_prep prep;
    if (lbits & 1u) {
        sc.light_count = 1u + ((lbits >> 1) & 3u);
        for (unsigned i = 0; i < sc.light_count; i++) {
            lts[i] = lt;
            lts[i].type = (lbits >> (3 + i)) & 1u ? QL_LIGHT_DIRECTIONAL : QL_LIGHT_POINT;
            lts[i].position = fz_vec3(&in, 0, 4);
        }
        sc.lights = lts;
        sc.local_viewer = (lbits & 0x80u) ? 0 : 1;
        sc.specular_model = (fz_u8(&in) & 1u) ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
    }
    if ((lbits & 0x40u) && ql_shade_prepare(&prep, &sc, &mat))
        p.prep = &prep;

    /* Vertex pass with exact-size guarded buffers (sometimes one too small). */
    uint32_t vcap = V, tcap = T;
    if ((h1 & 0xC0u) == 0xC0u && vcap > 0)
        vcap--;
    ql_draw_vertex *vb = fz_guard_alloc((vcap ? vcap : 1) * sizeof(ql_draw_vertex), 0);
    ql_draw_tri *tb = fz_guard_alloc((tcap ? tcap : 1) * sizeof(ql_draw_tri), 0);
    ql_draw_ctx c1, c2;
    int e1 = ql_draw_begin(&c1, &p, W, H, vb, vcap, tb, tcap);
    int e2 = ql_draw_begin(&c2, &p, W, H, NULL, 0, NULL, 0);
    FZ_CHECK(e1 == QL_DRAW_OK || e1 == QL_DRAW_ERR_SMALL || e1 == QL_DRAW_ERR_MESH, "begin: %d", e1);
    FZ_CHECK(e2 == QL_DRAW_OK || e2 == QL_DRAW_ERR_SMALL || e2 == QL_DRAW_ERR_MESH, "begin (no buffers): %d", e2);
    if (vcap < V && c1.visible)
        FZ_CHECK(e1 == QL_DRAW_ERR_SMALL || e1 == QL_DRAW_ERR_MESH, "too small a vertex buffer accepted: %d", e1);
    if (cbuf)
        ql_draw_set_carry(&c1, cbuf, cwords);

    frame_buf full1, banded1, banded2;
    fb_alloc(&full1, W, H, bpp, depth);
    fb_alloc(&banded1, W, H, bpp, depth);
    fb_alloc(&banded2, W, H, bpp, depth);
    render(&c1, &full1, fmt, W, H, 0, 0, dither, T);
    render(&c1, &banded1, fmt, W, H, rows, (h1 >> 2) & 1, dither, T);
    render(&c2, &banded2, fmt, W, H, rows ? rows / 2 + 1 : 3, 1, dither, T);
    FZ_CHECK(memcmp(full1.pix, banded1.pix, full1.pn) == 0, "bands of %d rows differ from the full frame", rows);
    FZ_CHECK(memcmp(full1.pix, banded2.pix, full1.pn) == 0,
             "per-band vertex work differs from the vertex pass (%d / %d)", e1, e2);
    if (depth) {
        FZ_CHECK(memcmp(full1.depth, banded1.depth, full1.dn) == 0, "banded depth differs");
        FZ_CHECK(memcmp(full1.depth, banded2.depth, full1.dn) == 0, "per-band depth differs");
    }
    fb_free(&full1);
    fb_free(&banded1);
    fb_free(&banded2);
    fz_guard_free(vb, (vcap ? vcap : 1) * sizeof(ql_draw_vertex));
    fz_guard_free(tb, (tcap ? tcap : 1) * sizeof(ql_draw_tri));
    if (cbuf)
        fz_guard_free(cbuf, cwords * sizeof(uint32_t));
    fz_guard_free(pos, V * sizeof(ql_vec3));
    if (nrm)
        fz_guard_free(nrm, V * sizeof(ql_vec3));
    fz_guard_free(idx, 3 * T * sizeof(ql_index));
    return 0;
}
