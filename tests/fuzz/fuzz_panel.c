/*
 * tests/fuzz/fuzz_panel.c - the panel driver (src/panel.c) into the
 * datasheet-based emulator (ports/host/panel_emu.c), round trip.
 *
 * An input picks a model (any 32-bit value), rotation and flags, then a
 * sequence of operations with arbitrary int32 arguments: rectangles
 * (ql_panel_write_rect), whole pictures sent as bands of any height
 * (ql_panel_flush), raw windows with any byte count, rotation changes,
 * ql_panel_frame_bytes with any band height, backlight, sleep.
 * Invariants (panel.h):
 *   ql_panel_init refuses unknown models and rotations with the stated
 *     errors and then sends nothing;
 *   a rectangle outside the picture or reversed gives QL_PANEL_ERR_RANGE and
 *     sends nothing; one inside is accepted;
 *   after every operation the glass equals a model kept here from the
 *     header's rotation formula (picture (x, y) -> glass), with the colour
 *     order and inversion flags applied: bit for bit, and pixels never
 *     written since reset are unwritten in both;
 *   the emulator sees no timing/protocol violation, no pixel outside frame
 *     memory and (for whole rectangles) no overrun;
 *   ql_panel_frame_bytes: bands = ceil(height / band_lines), 3 command and
 *     8 parameter bytes per band plus width*height*2 pixel bytes;
 *   frame.h -> ql_panel_flush -> emulator (any band_rows, single or double
 *     buffered, dirty tracking): the flushed rectangles tile the picture top
 *     to bottom, the glass shows the rendered picture, and a second identical
 *     frame with dirty tracking sends nothing.
 * Pixel buffers are malloc'd at their exact size so ASan sees any over-read.
 */
#include <qlight/panel.h>
#include "panel_emu.h"
#include "fz.h"

#if defined(__has_include)
#if __has_include(<qlight/frame.h>)
#include <qlight/frame.h>
#define HAVE_FRAME 1
#endif
#endif
#ifndef HAVE_FRAME
#define HAVE_FRAME 0
#endif

#define GW_MAX 240
#define GH_MAX 320

static qle_panel emu; /* 230 KB: static, re-initialised per input */
static uint16_t model_px[GH_MAX][GW_MAX];
static uint8_t model_st[GH_MAX][GW_MAX]; /* 0 unwritten, 1 known, 2 unknown */

typedef struct {
    int gw, gh;
    int flip_bgr, flip_inv;
} ctx;

/* Picture (x, y) at rotation r of a glass gw x gh -> glass (gx, gy). */
static void to_glass(const ctx *c, unsigned rot, int x, int y, int *gx, int *gy)
{
    switch (rot) {
    case 0: *gx = x; *gy = y; break;
    case 1: *gx = c->gw - 1 - y; *gy = x; break;
    case 2: *gx = c->gw - 1 - x; *gy = c->gh - 1 - y; break;
    default: *gx = y; *gy = c->gh - 1 - x; break;
    }
}

static uint16_t shown(const ctx *c, uint16_t v)
{
    if (c->flip_bgr)
        v = (uint16_t)(((v & 0x1Fu) << 11) | (v & 0x07E0u) | (v >> 11));
    if (c->flip_inv)
        v = (uint16_t)~v;
    return v;
}

/* The glass against the model.  Reads the emulator's frame memory directly
 * (qle_panel is a public struct; the same as qle_glass, without a call per
 * pixel), with the colour order and inversion qle_glass applies. */
static void compare_glass(const ctx *c)
{
    const qle_module *m = emu.mod;
    int swap = (((emu.madctl >> 3) & 1) ^ (m->bgr_filter ? 1 : 0)) != 0;
    int inv = (emu.inverted ^ (m->ips ? 1 : 0)) != 0;
    for (int y = 0; y < c->gh; y++) {
        const uint16_t *mem = emu.mem[m->glass_y + y] + m->glass_x;
        const uint8_t *wr = emu.written[m->glass_y + y] + m->glass_x;
        for (int x = 0; x < c->gw; x++) {
            uint8_t st = model_st[y][x];
            if (st == 2)
                continue;
            int w = wr[x] != 0;
            if (w != (st == 1))
                FZ_CHECK(0, "glass (%d, %d): written %d, model %d", x, y, w, st);
            if (w) {
                uint16_t v = mem[x];
                if (swap) v = (uint16_t)(((v & 0x1Fu) << 11) | (v & 0x07E0u) | (v >> 11));
                if (inv) v = (uint16_t)~v;
                if (v != shown(c, model_px[y][x]))
                    FZ_CHECK(0, "glass (%d, %d) = %04x, want %04x", x, y, v, shown(c, model_px[y][x]));
            }
        }
    }
    /* qle_glass agrees on a few pixels (the function the emulator exports) */
    for (int k = 0; k < 4; k++) {
        int x = (k & 1) ? c->gw - 1 : 0, y = (k & 2) ? c->gh - 1 : 0;
        uint16_t v;
        int w = qle_glass(&emu, x, y, &v);
        if (model_st[y][x] != 2)
            FZ_CHECK(w == (model_st[y][x] == 1) && (!w || v == shown(c, model_px[y][x])), "qle_glass (%d, %d)", x, y);
    }
}

static uint16_t pix(uint32_t seed, int x, int y)
{
    uint32_t h = seed ^ ((uint32_t)x * 0x9E3779B1u) ^ ((uint32_t)y * 0x85EBCA77u);
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    return (uint16_t)h;
}

/* Send rect [x0..x1] x [y0..y1] of a picture with seed; update the model. */
static int send_rect(ql_panel *p, const ctx *c, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
                     uint32_t seed, int flush)
{
    unsigned rot = p->cfg.rotation;
    int inside = x0 >= 0 && y0 >= 0 && x0 <= x1 && y0 <= y1 && x1 < (int32_t)p->geo.width &&
                 y1 < (int32_t)p->geo.height;
    size_t n = inside ? (size_t)(x1 - x0 + 1) * (size_t)(y1 - y0 + 1) * 2u : 2u;
    uint8_t *buf = malloc(n);
    FZ_CHECK(buf != NULL, "malloc");
    if (inside) {
        size_t k = 0;
        for (int32_t y = y0; y <= y1; y++)
            for (int32_t x = x0; x <= x1; x++) {
                uint16_t v = pix(seed, x, y);
                buf[k++] = (uint8_t)(v >> 8);
                buf[k++] = (uint8_t)v;
            }
    } else {
        buf[0] = buf[1] = 0xA5;
    }
    unsigned long cb = emu.cmd_bytes, db = emu.data_bytes;
    int e;
    if (flush) {
        int32_t before = p->err;
        ql_panel_flush(p, x0, y0, x1, y1, buf);
        e = p->err != before ? p->err : 0;
        if (!inside)
            FZ_CHECK(p->err != 0, "flush of a bad rectangle left no error");
        p->err = 0;
    } else {
        e = ql_panel_write_rect(p, x0, y0, x1, y1, buf);
    }
    free(buf);
    if (!inside) {
        FZ_CHECK(e == QL_PANEL_ERR_RANGE, "rect (%d,%d)-(%d,%d) outside %ux%u: %d", x0, y0, x1, y1,
                 p->geo.width, p->geo.height, e);
        FZ_CHECK(emu.cmd_bytes == cb && emu.data_bytes == db, "refused rectangle sent bytes");
        return e;
    }
    FZ_CHECK(e == 0, "rect (%d,%d)-(%d,%d) in %ux%u refused: %d", x0, y0, x1, y1, p->geo.width,
             p->geo.height, e);
    for (int32_t y = y0; y <= y1; y++)
        for (int32_t x = x0; x <= x1; x++) {
            int gx, gy;
            to_glass(c, rot, x, y, &gx, &gy);
            FZ_CHECK(gx >= 0 && gy >= 0 && gx < c->gw && gy < c->gh, "mapping off the glass");
            model_px[gy][gx] = pix(seed, x, y);
            model_st[gy][gx] = 1;
        }
    return 0;
}


#if HAVE_FRAME
typedef struct {
    ql_panel *p;
    ql_frame *f;
    uint32_t seed;
    int32_t next_y, W, H;
    int dbl;
    unsigned long flushes;
} frame_ctx;

static void fr_render(void *user, const ql_band *band)
{
    frame_ctx *fc = user;
    for (int32_t y = band->y0; y < band->y0 + band->rows && y < fc->H; y++) {
        uint8_t *row = ql_band_pixel(band, 0, y);
        FZ_CHECK(row != NULL && ql_band_pixel(band, fc->W - 1, y) == row + 2 * (fc->W - 1),
                 "band row %d missing", y);
        for (int32_t x = 0; x < fc->W; x++) {
            uint16_t v = pix(fc->seed, x, y);
            row[2 * x] = (uint8_t)(v >> 8);
            row[2 * x + 1] = (uint8_t)v;
        }
    }
}

static void fr_flush(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const void *pixels)
{
    frame_ctx *fc = user;
    FZ_CHECK(x0 == 0 && x1 == fc->W - 1 && y0 >= fc->next_y && y1 >= y0 && y1 < fc->H,
             "flush (%d,%d)-(%d,%d), next row %d, picture %dx%d", x0, y0, x1, y1, fc->next_y, fc->W, fc->H);
    fc->next_y = y1 + 1;
    fc->flushes++;
    ql_panel_flush(fc->p, x0, y0, x1, y1, pixels);
    if (fc->dbl)
        ql_frame_flush_done(fc->f);
}

static void frame_op(ql_panel *p, const ctx *c, fz_in *in, uint8_t op)
{
    int32_t band_rows = (op & 0x80u) ? fz_i32(in) : (int32_t)(fz_u16(in) % 400u);
    uint8_t fl = fz_u8(in);
    int32_t W = p->geo.width, H = p->geo.height;
    int32_t eff = band_rows == 0 ? QL_FRAME_DEFAULT_ROWS : band_rows;
    if (eff > H) eff = H;
    if (eff < 1) eff = 1;
    size_t bn = (size_t)eff * (size_t)W * 2u;
    uint8_t *b0 = fz_guard_alloc(bn, 0), *b1 = (fl & 1u) ? fz_guard_alloc(bn, 0) : NULL;
    int32_t nb = (H + eff - 1) / eff;
    ql_frame_band *st = (fl & 2u) ? fz_guard_alloc((size_t)nb * sizeof(ql_frame_band), 0) : NULL;
    ql_frame f;
    frame_ctx fc;
    memset(&fc, 0, sizeof fc);
    fc.p = p;
    fc.f = &f;
    fc.seed = fz_u32raw(in);
    fc.W = W;
    fc.H = H;
    fc.dbl = b1 != NULL;
    ql_frame_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.format = QL_FMT_RGB565_BE;
    cfg.width = W;
    cfg.height = H;
    cfg.band_rows = band_rows;
    cfg.pixels[0] = b0;
    cfg.pixels[1] = b1;
    cfg.bands = st;
    cfg.render = fr_render;
    cfg.flush = fr_flush;
    cfg.user = &fc;
    unsigned long cb = emu.cmd_bytes, db = emu.data_bytes;
    int e = ql_frame_init(&f, &cfg);
    if (band_rows < 0) {
        FZ_CHECK(e == -1 && ql_frame_render(&f) == -1 && ql_frame_band_count(&f) == 0,
                 "band_rows %d accepted", band_rows);
        FZ_CHECK(emu.cmd_bytes == cb && emu.data_bytes == db, "refused frame sent bytes");
    } else {
        FZ_CHECK(e == 0, "frame init: %d", e);
        FZ_CHECK(ql_frame_band_count(&f) == nb, "band count %d, want %d", ql_frame_band_count(&f), nb);
        FZ_CHECK(ql_frame_render(&f) == 0, "render");
        FZ_CHECK(p->err == 0, "panel error %d", p->err);
        FZ_CHECK(fc.next_y == H && f.stats.flushed == nb && f.stats.rendered == nb,
                 "frame covered rows up to %d of %d, %d flushed of %d", fc.next_y, H, f.stats.flushed, nb);
        for (int32_t y = 0; y < H; y++)
            for (int32_t x = 0; x < W; x++) {
                int gx, gy;
                to_glass(c, p->cfg.rotation, x, y, &gx, &gy);
                model_px[gy][gx] = pix(fc.seed, x, y);
                model_st[gy][gx] = 1;
            }
        if (st) {
            /* the same picture again: every band unchanged, nothing sent */
            cb = emu.cmd_bytes;
            db = emu.data_bytes;
            fc.next_y = 0;
            FZ_CHECK(ql_frame_render(&f) == 0, "render 2");
            FZ_CHECK(f.stats.unchanged == nb && f.stats.flushed == 0 && emu.cmd_bytes == cb && emu.data_bytes == db,
                     "second identical frame: %d unchanged of %d, %d flushed", f.stats.unchanged, nb, f.stats.flushed);
        }
    }
    fz_guard_free(b0, bn);
    if (b1) fz_guard_free(b1, bn);
    if (st) fz_guard_free(st, (size_t)nb * sizeof(ql_frame_band));
}
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in = { data, size };
    ql_panel_config cfg = { 0 };
    uint8_t head = fz_u8(&in);
    cfg.model = (ql_panel_model)((head & 0x80u) ? fz_u32raw(&in) : 1u + (head & 3u));
    cfg.rotation = (head & 0x40u) ? fz_u32raw(&in) : (head >> 2) & 3u;
    cfg.flags = (head >> 4) & 3u;
    if (head & 0x20u && (head & 0x80u))
        cfg.flags = fz_u32raw(&in);

    const qle_module *mod =
        ((uint32_t)cfg.model >= 1u && (uint32_t)cfg.model < QL_PANEL_MODEL_COUNT) ? qle_module_for(cfg.model) : NULL;
    qle_init(&emu, mod ? mod : qle_module_for(QL_PANEL_ST7789_240X240));
    ql_panel_bus bus = qle_bus(&emu);
    ql_panel p;
    memset(&p, 0, sizeof p);
    int e = ql_panel_init(&p, &bus, &cfg);
    if (!mod) {
        FZ_CHECK(e == QL_PANEL_ERR_MODEL, "model %u accepted: %d", (unsigned)cfg.model, e);
        FZ_CHECK(emu.cmd_bytes == 0 && emu.data_bytes == 0, "refused init sent bytes");
        return 0;
    }
    if (cfg.rotation > 3u) {
        FZ_CHECK(e == QL_PANEL_ERR_ROTATION, "rotation %u accepted: %d", cfg.rotation, e);
        FZ_CHECK(emu.cmd_bytes == 0 && emu.data_bytes == 0, "refused init sent bytes");
        return 0;
    }
    FZ_CHECK(e == 0, "init failed: %d", e);
    FZ_CHECK(emu.violations == 0, "init: %s", emu.first_violation);

    ctx c;
    c.gw = mod->glass_w;
    c.gh = mod->glass_h;
    c.flip_bgr = (cfg.flags & QL_PANEL_FLIP_BGR) != 0;
    c.flip_inv = (cfg.flags & QL_PANEL_FLIP_INVERT) != 0;
    FZ_CHECK(c.gw <= GW_MAX && c.gh <= GH_MAX, "glass too large");
    memset(model_st, 0, sizeof model_st);
    FZ_CHECK(p.geo.width * p.geo.height == (unsigned)(c.gw * c.gh), "picture size");

    int ops = 0, raw = 0, frames = 0; /* whole pictures cost ~1 ms each: at most 2 per input */
    while (fz_more(&in) && ops++ < 16) {
        uint8_t op = fz_u8(&in);
        switch (op % 8u) {
        case 0: case 1: { /* a rectangle, coordinates any int32 or in range */
            int32_t x0, y0, x1, y1;
            if (op & 0x80u) {
                x0 = fz_i32(&in); y0 = fz_i32(&in); x1 = fz_i32(&in); y1 = fz_i32(&in);
            } else {
                int W = p.geo.width, H = p.geo.height;
                x0 = fz_u16(&in) % (W + 2) - 1; x1 = fz_u16(&in) % (W + 2) - 1;
                y0 = fz_u16(&in) % (H + 2) - 1; y1 = fz_u16(&in) % (H + 2) - 1;
                if ((op & 0x40u) && x0 > x1) { int32_t t = x0; x0 = x1; x1 = t; }
                if ((op & 0x40u) && y0 > y1) { int32_t t = y0; y0 = y1; y1 = t; }
            }
            send_rect(&p, &c, x0, y0, x1, y1, fz_u32raw(&in), op & 1u);
            break;
        }
        case 2: { /* the whole picture in bands of any height */
            if (frames++ >= 2)
                break;
            uint32_t lines = (op & 0x80u) ? fz_u32raw(&in) : 1u + fz_u16(&in) % 400u;
            uint32_t seed = fz_u32raw(&in);
            int32_t H = p.geo.height;
            if (lines == 0) lines = 1;
            for (int64_t y0 = 0; y0 < H; y0 += lines) {
                int64_t y1 = y0 + lines - 1;
                if (y1 >= H) y1 = H - 1;
                send_rect(&p, &c, 0, (int32_t)y0, p.geo.width - 1, (int32_t)y1, seed, 1);
            }
            break;
        }
        case 3: { /* rotation, any value */
            uint32_t r = (op & 0x80u) ? fz_u32raw(&in) : (uint32_t)(op >> 3) & 3u;
            unsigned old = p.cfg.rotation;
            unsigned long cb = emu.cmd_bytes;
            e = ql_panel_set_rotation(&p, r);
            if (r > 3u) {
                FZ_CHECK(e == QL_PANEL_ERR_ROTATION && p.cfg.rotation == old && emu.cmd_bytes == cb,
                         "rotation %u: %d", r, e);
            } else {
                FZ_CHECK(e == 0 && p.cfg.rotation == r, "rotation %u: %d", r, e);
                FZ_CHECK(((r & 1u) ? p.geo.height : p.geo.width) == (unsigned)c.gw, "rotated size");
            }
            break;
        }
        case 4: { /* a raw window and any number of bytes */
            int W = p.geo.width, H = p.geo.height;
            int32_t x0 = fz_u16(&in) % W, y0 = fz_u16(&in) % H;
            int32_t x1 = x0 + fz_u8(&in) % 8, y1 = y0 + fz_u8(&in) % 8;
            if (x1 >= W) x1 = W - 1;
            if (y1 >= H) y1 = H - 1;
            size_t n = fz_u8(&in);
            e = ql_panel_window(&p, x0, y0, x1, y1);
            FZ_CHECK(e == 0, "window refused: %d", e);
            uint8_t *b = malloc(n ? n : 1);
            FZ_CHECK(b != NULL, "malloc");
            for (size_t i = 0; i < n; i++) b[i] = fz_u8(&in);
            e = ql_panel_write_pixels(&p, b, n);
            FZ_CHECK(e == 0, "write_pixels: %d", e);
            free(b);
            FZ_CHECK(ql_panel_write_pixels(&p, NULL, 1) == QL_PANEL_ERR_ARG, "NULL pixels accepted");
            FZ_CHECK(ql_panel_write_pixels(&p, NULL, 0) == 0, "NULL, 0 refused");
            /* The window's pixels are now whatever the controller made of it. */
            for (int32_t y = y0; y <= y1; y++)
                for (int32_t x = x0; x <= x1; x++) {
                    int gx, gy;
                    to_glass(&c, p.cfg.rotation, x, y, &gx, &gy);
                    model_st[gy][gx] = 2;
                }
            raw = 1;
            break;
        }
        case 5: { /* frame bytes for any band height */
            uint32_t lines = (op & 0x80u) ? fz_u32raw(&in) : fz_u16(&in);
            uint32_t cmdb = 0, parb = 0, pxb = 0;
            uint32_t tot = ql_panel_frame_bytes(&p, lines, &cmdb, &parb, &pxb);
            if (lines == 0) {
                FZ_CHECK(tot == 0, "frame_bytes(0) = %u", tot);
            } else {
                uint64_t h = p.geo.height;
                uint64_t bands = (h + lines - 1) / lines;
                uint64_t want = bands * 11u + (uint64_t)p.geo.width * h * 2u;
                FZ_CHECK(tot == want && cmdb == bands * 3u && parb == bands * 8u,
                         "frame_bytes(%u) = %u (%u cmd, %u param), want %llu (%llu bands)", lines,
                         tot, cmdb, parb, (unsigned long long)want, (unsigned long long)bands);
            }
            break;
        }
        case 6:
#if HAVE_FRAME
            if (frames++ < 2)
                frame_op(&p, &c, &in, op);
#endif
            break;
        default: /* backlight, or sleep (then the display is off: the glass still holds memory) */
            if (op & 0x80u) {
                FZ_CHECK(ql_panel_sleep(&p) == 0, "sleep");
            } else {
                FZ_CHECK(ql_panel_backlight(&p, (int)fz_i32(&in)) == 0, "backlight");
            }
            break;
        }
        FZ_CHECK(emu.violations == 0, "emulator: %s", emu.first_violation);
        FZ_CHECK(emu.outside == 0, "pixels outside frame memory: %lu", emu.outside);
        if (!raw)
            FZ_CHECK(emu.overruns == 0, "overruns: %lu", emu.overruns);
    }
    compare_glass(&c);
    return 0;
}
