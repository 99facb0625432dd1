/*
 * examples/firmware/main.c - the example firmware: lit meshes rendered band
 * by band for a 240x240 ST7789 panel, as a display driver would.
 *
 * For the teapot and the sphere scene (ports/host/scenes.c) in flat,
 * Gouraud and Phong shading (Phong and Gouraud also through the prepared
 * fast path, "phong_prep" and "gouraud_prep": ql_shade_fast per pixel or
 * per vertex), one frame each: RGB565 big-endian bands with
 * a 16-bit depth buffer, drawn by ql_draw_band from the frame helper's
 * render callback and pushed through the panel driver (ql_panel_flush)
 * to a bus whose write_data computes a CRC-32 of the pixel bytes (on a
 * board it would start the SPI transfer).  Prints per frame:
 *     frame SCENE.SHADING crc 0xXXXXXXXX insns N flush F stack S
 * N: instructions of the frame (vertex work, band clears, rasterization)
 * without the flush; F: those of the flushes (panel driver + CRC);
 * S: the deepest stack of one ql_draw_band call, measured by painting.
 *
 * Configurations (the make file sets them per machine):
 *   FW_BAND_ROWS 8, FW_VERTEX_BUFFER 0: 16 KB RAM (microbit): 7.5 KB of
 *     band buffers, meshes const in flash, vertex work redone per band
 *     (with the draw call's row memo and a 32-slot vertex cache, 3.8 KB);
 *   FW_BAND_ROWS 16, FW_VERTEX_BUFFER 1: the per-frame vertex buffer.
 * The draw call promises the same pixels either way, so every platform
 * and configuration must print the same CRCs; the same file built for the
 * host (without QL_FW) prints the host's.
 */
#ifdef QL_FW
#include "fw.h"
#define OUT fw_printf
#else
#include <stdio.h>
#define OUT printf
#endif

#include <qlight/qlight.h>
#include <qlight/draw.h>
#include <qlight/frame.h>
#include <qlight/panel.h>

#include "scenes.h"
#include "teapot.h"
#include "fw_sphere.h"

#define W 240
#define H 240

#ifndef FW_BAND_ROWS
#define FW_BAND_ROWS 16
#endif
#ifndef FW_VERTEX_BUFFER
#define FW_VERTEX_BUFFER 1
#endif
#define FW_MAX_VERTICES 2304u
#define FW_MAX_TRIANGLES 4096u

/* --------------------------------------------------- instruction counts */
#ifdef QL_FW
static uint64_t now(void) { return fw_count(); }
static uint64_t insns(uint64_t d) { return fw_count_insns(d); }
#else
static uint64_t now(void) { return 0; }
static uint64_t insns(uint64_t d) { return d; }
#endif

/* --------------------------------------------------------- buffers (RAM) */
static uint32_t band_px[FW_BAND_ROWS * W * 2 / 4];     /* RGB565 BE, 4-byte aligned */
static uint16_t band_depth[FW_BAND_ROWS * W];
static ql_frame_band band_state[QL_FRAME_BAND_COUNT(H, FW_BAND_ROWS)];
#if FW_VERTEX_BUFFER
static ql_draw_vertex verts[FW_MAX_VERTICES];
static ql_draw_tri tris[FW_MAX_TRIANGLES];
/* Set-ups carried from band to band (ql_draw_set_carry); FW_CARRY_WORDS 0:
 * none (the same pixels, more instructions). */
#ifndef FW_CARRY_WORDS
#define FW_CARRY_WORDS 4096u
#endif
#if FW_CARRY_WORDS
static uint32_t carry[FW_CARRY_WORDS];
#endif
#else
/* Per-band vertex work: the row memo (a byte a vertex and two a run of 16
 * triangles: each vertex's screen row and each run's rows, worked out once
 * a frame; 2,624 B for meshes up to 2,112 vertices and 4,096 triangles, the
 * teapot's 2,082 and 4,032, the sphere's 1,986 and 3,968) and a 32-slot
 * vertex cache (1.25 KB), both kept across the bands of a frame.  (64
 * slots would save 1% of a frame but leave the 16 KB part too little
 * stack: a draw call and its callers take up to 2.7 KB.) */
#ifndef FW_CACHE_SLOTS
#define FW_CACHE_SLOTS 32u
#endif
#define FW_MEMO_VERTICES 2112u
static uint8_t memo[QL_DRAW_MEMO_ROWS_BYTES(FW_MEMO_VERTICES, FW_MAX_TRIANGLES)];
static ql_draw_vertex cache_slots[FW_CACHE_SLOTS];
static uint32_t cache_tags[FW_CACHE_SLOTS];
#endif

typedef struct {
    ql_draw_ctx draw;
    ql_panel    panel;
    int         ramwr;          /* the bus: pixel data follows RAMWR */
    uint32_t    crc;
    uint32_t    pixel_bytes;
    uint64_t    flush_ticks;
    int         measure_stack;
    uint32_t    stack_max;
    uint32_t    stack_total;    /* the deepest stack below the top of RAM (the draw call's callers too) */
} app_state;

static app_state app;

/* ------------------------------------------------------- the panel bus */

/* CRC-32 (IEEE), bytewise with a nibble table. */
static uint32_t crc32(uint32_t crc, const uint8_t *p, size_t n)
{
    static const uint32_t t[16] = {
        0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
        0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
        0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu,
    };
    crc = ~crc;
    while (n--) {
        crc ^= *p++;
        crc = (crc >> 4) ^ t[crc & 15u];
        crc = (crc >> 4) ^ t[crc & 15u];
    }
    return ~crc;
}

static int bus_cmd(void *user, const uint8_t *b, size_t n)
{
    app_state *a = user;
    if (n)
        a->ramwr = b[n - 1] == 0x2C;   /* RAMWR: memory write follows */
    return 0;
}

static int bus_data(void *user, const uint8_t *b, size_t n)
{
    app_state *a = user;
    if (a->ramwr) {                     /* a board starts the SPI/DMA transfer here */
        a->crc = crc32(a->crc, b, n);
        a->pixel_bytes += (uint32_t)n;
    }
    return 0;
}

static int bus_pin(void *user, int level)
{
    (void)user;
    (void)level;
    return 0;
}

static void bus_delay(void *user, uint32_t ms)
{
    (void)user;
    (void)ms;
}

/* ---------------------------------------------------- frame callbacks */

#if defined(__GNUC__) && defined(QL_FW)
/* Paint the stack below the caller with a pattern, run ql_draw_band, and
 * find the deepest word it touched. */
extern uint32_t _ebss[], _estack[];
#define PAINT 0xA5C3A5C3u
static uint32_t *stack_pointer(void)
{
    uintptr_t sp;
#if defined(__arm__)
    __asm__ volatile("mov %0, sp" : "=r"(sp));
#else
    __asm__ volatile("mv %0, sp" : "=r"(sp));
#endif
    return (uint32_t *)sp;
}

__attribute__((noinline)) static uint32_t draw_band_measured(const ql_draw_ctx *c, const ql_band *b,
                                                             uint32_t *total)
{
    /* leave 16 words below our own frame untouched */
    uint32_t *top = stack_pointer() - 16, *lo = _ebss + 16, *p, d;
    if (top - lo > 4096)
        lo = top - 4096;                /* 16 KB is plenty for a draw call */
    for (p = lo; p < top; p++)
        *p = PAINT;
    (void)ql_draw_band(c, b);
    for (p = lo; p < top && *p == PAINT; p++)
        ;
    /* bytes below this function's frame used by ql_draw_band and its callees */
    d = (uint32_t)((uintptr_t)top - (uintptr_t)p) + 64u;
    *total = (uint32_t)((uintptr_t)_estack - (uintptr_t)top) + d;
    return d;
}
#endif

static void render(void *user, const ql_band *band)
{
    app_state *a = user;
#if defined(__GNUC__) && defined(QL_FW)
    if (a->measure_stack) {
        uint32_t total, d = draw_band_measured(&a->draw, band, &total);
        if (d > a->stack_max)
            a->stack_max = d;
        if (total > a->stack_total)
            a->stack_total = total;
        return;
    }
#endif
    (void)ql_draw_band(&a->draw, band);
}

static void flush(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const void *px)
{
    app_state *a = user;
    uint64_t t0 = now();
    ql_panel_flush(&a->panel, x0, y0, x1, y1, px);
    a->flush_ticks += now() - t0;
}

/* ------------------------------------------------------------- frames */

/* shading 0..2: flat, Gouraud, Phong (ql_shade per pixel); 3: Phong with
 * the prepared fast path (ql_shade_prepare / ql_shade_fast per pixel); 4:
 * Gouraud with the same (ql_shade_fast per vertex). */
static int frame(const char *name, qls_scene_id id, const ql_mesh *mesh, unsigned mode)
{
    ql_shading shading = mode < 3 ? (ql_shading)mode : mode == 3 ? QL_SHADE_PHONG : QL_SHADE_GOURAUD;
    static ql_shade_prep prep;
    const qls_scene_def *def = qls_scene(id);
    ql_mat4 model, view, proj;
    ql_scene scene;
    ql_draw_params dp;
    ql_frame_config cfg;
    ql_frame fr;
    uint64_t t0, t1, total, fl;
    int rc, pass;
    static const char *const names[] = { "flat", "gouraud", "phong", "phong_prep", "gouraud_prep" };
    const char *sname = names[mode];

    qls_model_matrix(def, 0, 1, &model);
    qls_view_matrix(def, &view);
    qls_projection_matrix(def, W, H, &proj);
    scene = qls_light_scene(def, def->specular);
    {
        static const ql_draw_params zero_dp;
        static const ql_frame_config zero_cfg;
        dp = zero_dp;
        cfg = zero_cfg;
    }
    dp.mesh = mesh;
    /* A const mesh's bounding sphere is known before the first frame (a
     * product would store it with the mesh); computing it is not frame work. */
    if (ql_mesh_bounds(mesh, &dp.bound_center, &dp.bound_radius) != 0)
        dp.bound_radius = 0;
    dp.model = &model;
    dp.view = &view;
    dp.proj = &proj;
    dp.scene = &scene;
    dp.material = &def->material;
    dp.shading = shading;
    if (mode >= 3) {
        if (!ql_shade_prepare(&prep, &scene, &def->material)) {
            OUT("frame %s.%s: scene not served by ql_shade_prepare\n", name, sname);
            return 1;
        }
        dp.prep = &prep;
    }

    cfg.format = QL_FMT_RGB565_BE;
    cfg.width = W;
    cfg.height = H;
    cfg.band_rows = FW_BAND_ROWS;
    cfg.pixels[0] = band_px;
    cfg.depth = band_depth;
    cfg.clear_color = def->background;
    cfg.render = render;
    cfg.flush = flush;
    cfg.user = &app;
    cfg.bands = 0;               /* no dirty tracking: every band is sent */
    (void)band_state;

    /* pass 0 counts instructions, pass 1 measures the stack (not counted) */
    for (pass = 0; pass < 2; pass++) {
        app.crc = 0;
        app.pixel_bytes = 0;
        app.flush_ticks = 0;
        app.measure_stack = pass;
        app.stack_max = app.stack_total = 0;
        t0 = now();
#if FW_VERTEX_BUFFER
        rc = ql_draw_begin(&app.draw, &dp, W, H, verts, FW_MAX_VERTICES, tris, FW_MAX_TRIANGLES);
#if FW_CARRY_WORDS
        ql_draw_set_carry(&app.draw, carry, FW_CARRY_WORDS);
#endif
#else
        rc = ql_draw_begin(&app.draw, &dp, W, H, 0, 0, 0, 0);
        if (rc == QL_DRAW_ERR_SMALL)
            rc = QL_DRAW_OK;     /* no buffers: per-band vertex work, as intended */
        ql_draw_set_memo(&app.draw, memo, sizeof memo);
        ql_draw_set_cache(&app.draw, cache_slots, cache_tags, FW_CACHE_SLOTS);
#endif
        if (rc != QL_DRAW_OK) {
            OUT("frame %s.%s: ql_draw_begin failed (%d)\n", name, sname, rc);
            return 1;
        }
        if (ql_frame_init(&fr, &cfg) != 0 || ql_frame_render(&fr) != 0) {
            OUT("frame %s.%s: frame setup failed\n", name, sname);
            return 1;
        }
        t1 = now();
        if (pass == 0) {
            total = insns(t1 - t0);
            fl = insns(app.flush_ticks);
            OUT("frame %s.%s crc 0x%08lx insns %lu flush %lu", name, sname,
                (unsigned long)app.crc, (unsigned long)(total - fl), (unsigned long)fl);
#ifdef QL_FW
            OUT(" (bands of %d rows, %s)\n@ frame.%s.%s %lu0\n@ crc.%s.%s 0x%08lx\n", FW_BAND_ROWS,
                FW_VERTEX_BUFFER ? "per-frame vertex buffer" : "per-band vertex work", name,
                sname, (unsigned long)(total - fl), name, sname,
                (unsigned long)app.crc);
#else
            OUT("\n");
#endif
        }
        if (app.pixel_bytes != (uint32_t)W * H * 2u || app.panel.err != 0) {
            OUT("frame %s.%s: %lu pixel bytes sent (want %u), panel error %d\n", name,
                sname, (unsigned long)app.pixel_bytes, W * H * 2u,
                (int)app.panel.err);
            return 1;
        }
#ifdef QL_FW
        if (pass == 1)
            OUT("@ stack.%s.%s %lu0\nstack %s.%s: deepest ql_draw_band %lu bytes, %lu with its callers\n",
                name, sname, (unsigned long)app.stack_max, name, sname,
                (unsigned long)app.stack_max, (unsigned long)app.stack_total);
#else
        break;
#endif
    }
    return 0;
}

int main(void)
{
    ql_panel_bus bus;
    ql_panel_config pc;
    int fails = 0;
    unsigned s;
    static const ql_panel_bus zero_bus;
    static const ql_panel_config zero_pc;

#ifdef QL_FW
    fw_count_init();
    if (fw_count_check() != 0)
        OUT("(instruction counts need qemu -icount)\n");
#endif
    bus = zero_bus;
    bus.write_cmd = bus_cmd;
    bus.write_data = bus_data;
    bus.set_reset = bus_pin;
    bus.set_backlight = bus_pin;
    bus.delay_ms = bus_delay;
    bus.user = &app;
    pc = zero_pc;
    pc.model = QL_PANEL_ST7789_240X240;
    if (ql_panel_init(&app.panel, &bus, &pc) != 0) {
        OUT("panel init failed\n");
        return 1;
    }
    OUT("qlight firmware example: 240x240 RGB565 BE, bands of %d rows, %s\n", FW_BAND_ROWS,
        FW_VERTEX_BUFFER ? "per-frame vertex buffer" : "per-band vertex work");
    for (s = 0; s < 5; s++)
        fails += frame("teapot", QLS_SCENE_TEAPOT, &ql_teapot, s);
    for (s = 0; s < 5; s++)
        fails += frame("sphere", QLS_SCENE_SPHERE, &fw_sphere, s);
    OUT("qtest: %d passed, %d failed\n", 10 - fails, fails);
    return fails ? 1 : 0;
}
