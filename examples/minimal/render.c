/*
 * examples/minimal/render.c - a lit sphere into a 240x240 RGB565 screen, 16
 * rows at a time (the README's rendering example).  The flush callback is
 * where a firmware would start the SPI transfer of the band; here it
 * copies the band into a full frame and the program prints a checksum and
 * how many pixels the sphere covered.
 */
#include <stdio.h>
#include <string.h>
#include <qlight/qlight.h>

#define W 240
#define H 240
#define ROWS 16
#define SLICES 32
#define STACKS 16
#define NV ((SLICES + 1) * (STACKS + 1))
#define NT (2 * SLICES * STACKS)

static ql_vec3 pos[NV], nrm[NV];
static ql_index idx[3 * NT];
static ql_draw_vertex vbuf[NV];          /* per-frame vertex pass: 36 bytes a vertex */
static ql_draw_tri tbuf[NT];
static uint16_t band_px[W * ROWS], band_z[W * ROWS];   /* 7.5 KB + 7.5 KB */
static uint16_t screen[W * H];           /* the "display" */

static void render(void *user, const ql_band *band)
{
    ql_draw_band(user, band);            /* a mesh; 2D overlays could follow */
}

static void flush(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const void *px)
{
    (void)user;
    (void)x0;
    (void)x1;
    memcpy(&screen[y0 * W], px, (size_t)(y1 - y0 + 1) * W * 2);
}

int main(void)
{
    ql_mesh sphere;
    if (ql_mesh_sphere(&sphere, pos, nrm, idx, NV, NT, SLICES, STACKS, QL_FIX_ONE) != 0)
        return 1;

    ql_light lamp = {0};
    lamp.type = QL_LIGHT_POINT;
    lamp.position = (ql_vec3){ QL_FIX_INT(2), QL_FIX_INT(2), QL_FIX_INT(3) };
    lamp.intensity = (ql_rgb){ QL_FIX_ONE, QL_FIX_ONE, QL_FIX_ONE };
    ql_scene scene = {0};
    scene.ambient = (ql_rgb){ QL_FIX_RATIO(1, 10), QL_FIX_RATIO(1, 10), QL_FIX_RATIO(1, 10) };
    scene.lights = &lamp;
    scene.light_count = 1;
    scene.viewer = (ql_vec3){ 0, 0, QL_FIX_INT(3) };   /* world space: the camera */
    scene.local_viewer = 1;
    ql_material mat = {0};
    mat.diffuse = (ql_rgb){ QL_FIX_RATIO(8, 10), QL_FIX_RATIO(3, 10), QL_FIX_RATIO(2, 10) };
    mat.specular = (ql_rgb){ QL_FIX_ONE, QL_FIX_ONE, QL_FIX_ONE };
    mat.ka = QL_FIX_ONE;
    mat.kd = QL_FIX_RATIO(9, 10);
    mat.ks = QL_FIX_RATIO(6, 10);
    mat.shininess = 32;

    ql_mat4 view, proj;
    ql_mat4_look_at(&view, scene.viewer, (ql_vec3){ 0, 0, 0 }, (ql_vec3){ 0, QL_FIX_ONE, 0 });
    ql_mat4_perspective(&proj, 65536 / 8 /* 45 degrees */, QL_FIX_ONE, QL_FIX_ONE, QL_FIX_INT(10));

    ql_draw_params dp = {0};
    dp.mesh = &sphere;
    dp.view = &view;
    dp.proj = &proj;
    dp.scene = &scene;
    dp.material = &mat;
    dp.shading = QL_SHADE_GOURAUD;
    ql_draw_ctx ctx;
    if (ql_draw_begin(&ctx, &dp, W, H, vbuf, NV, tbuf, NT) != QL_DRAW_OK)
        return 1;

    ql_frame_config fc = {0};
    fc.format = QL_FMT_RGB565_BE;        /* the byte order SPI panels take */
    fc.width = W;
    fc.height = H;
    fc.band_rows = ROWS;
    fc.pixels[0] = band_px;
    fc.depth = band_z;
    fc.render = render;
    fc.flush = flush;
    fc.user = &ctx;
    ql_frame frame;
    if (ql_frame_init(&frame, &fc) != 0 || ql_frame_render(&frame) != 0)
        return 1;

    uint32_t sum = 0, lit = 0;
    for (int i = 0; i < W * H; i++) {
        sum = sum * 31u + screen[i];
        lit += screen[i] != 0;
    }
    printf("240x240 RGB565 BE in %d bands: %u pixels lit, checksum %08x\n",
           (int)ql_frame_band_count(&frame), (unsigned)lit, (unsigned)sum);
    return 0;
}
