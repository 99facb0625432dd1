/*
 * ports/host/panel_emu.c - ST7789 / ILI9341 module emulator (see panel_emu.h).
 * The address mapping here follows the datasheets' MADCTL description; it
 * shares no table with src/panel.c on purpose.
 */
#include "panel_emu.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Command bytes, from the datasheets' command tables. */
enum {
    C_SWRESET = 0x01, C_SLPIN = 0x10, C_SLPOUT = 0x11, C_NORON = 0x13,
    C_INVOFF = 0x20, C_INVON = 0x21, C_DISPOFF = 0x28, C_DISPON = 0x29,
    C_CASET = 0x2A, C_RASET = 0x2B, C_RAMWR = 0x2C, C_MADCTL = 0x36, C_COLMOD = 0x3A
};

/* The modules as their makers describe them (independent of the driver). */
static const qle_module modules[] = {
    {"st7789-240x240", 0, 0, 240, 240, 0, 1},
    {"st7789-240x320", 0, 0, 240, 320, 0, 1},
    {"st7789-135x240", 52, 40, 135, 240, 0, 1},
    {"ili9341", 0, 0, 240, 320, 1, 0},
};

const qle_module *qle_module_for(ql_panel_model model)
{
    switch (model) {
    case QL_PANEL_ST7789_240X240: return &modules[0];
    case QL_PANEL_ST7789_240X320: return &modules[1];
    case QL_PANEL_ST7789_135X240: return &modules[2];
    case QL_PANEL_ILI9341_240X320: return &modules[3];
    default: return NULL;
    }
}

#if defined(__GNUC__)
static void violation(qle_panel *e, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
#endif
static void violation(qle_panel *e, const char *fmt, ...)
{
    if (e->violations++ == 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->first_violation, sizeof e->first_violation, fmt, ap);
        va_end(ap);
    }
}

static void event(qle_panel *e, uint8_t kind, uint8_t value)
{
    if (e->nev >= QLE_MAX_EVENTS) {
        e->ev_dropped++;
        return;
    }
    e->ev[e->nev].t_ms = e->clock_ms;
    e->ev[e->nev].kind = kind;
    e->ev[e->nev].value = value;
    e->ev[e->nev].nparam = 0;
    memset(e->ev[e->nev].param, 0, sizeof e->ev[e->nev].param);
    e->nev++;
}

/* Register state after a hardware or software reset (datasheet reset
 * tables): sleep in, display off, MADCTL 0, COLMOD 0x66 (18 bit), INVOFF,
 * CASET 0..239, RASET 0..319.  Frame memory becomes undefined. */
static void reset_regs(qle_panel *e)
{
    e->madctl = 0;
    e->colmod = 0x66;
    e->sleeping = 1;
    e->display_on = 0;
    e->inverted = 0;
    e->xs = 0; e->xe = QLE_MEM_W - 1;
    e->ys = 0; e->ye = QLE_MEM_H - 1;
    e->c = 0; e->r = 0;
    e->cur = 0; e->nparam = 0;
    e->have_half = 0;
    e->window_full = 0;
    memset(e->written, 0, sizeof e->written);
}

void qle_init(qle_panel *e, const qle_module *mod)
{
    memset(e, 0, sizeof *e);
    e->mod = mod;
    e->resx = 1;
    reset_regs(e);
    e->t_ready = 5;        /* power-on: as if RESX just rose at t = 0 */
    e->t_slpout_ok = 120;
    e->t_slpin_ok = 0;
}

void qle_delay(qle_panel *e, uint32_t ms)
{
    e->clock_ms += ms;
}

void qle_reset_pin(qle_panel *e, int level)
{
    level = level ? 1 : 0;
    event(e, QLE_EV_RESET, (uint8_t)level);
    if (e->resx && !level) reset_regs(e);
    if (!e->resx && level) {
        e->t_ready = (int64_t)e->clock_ms + 5;
        e->t_slpout_ok = (int64_t)e->clock_ms + 120;
    }
    e->resx = level;
}

void qle_backlight_pin(qle_panel *e, int on)
{
    event(e, QLE_EV_BACKLIGHT, (uint8_t)(on ? 1 : 0));
    e->backlight = on ? 1 : 0;
}

static void one_cmd(qle_panel *e, uint8_t c)
{
    int64_t now = e->clock_ms;
    e->cmd_bytes++;
    event(e, QLE_EV_CMD, c);
    e->cur = c;
    e->nparam = 0;
    e->have_half = 0;
    if (!e->resx) {
        violation(e, "command 0x%02X while RESX is low", c);
        return;
    }
    if (now < e->t_ready)
        violation(e, "command 0x%02X at %lld ms, before %lld ms (5 ms rule)", c, (long long)now,
                  (long long)e->t_ready);
    switch (c) {
    case C_SWRESET:
        reset_regs(e);
        e->cur = c;
        e->t_ready = now + 5;
        e->t_slpout_ok = now + 120;
        break;
    case C_SLPOUT:
        if (now < e->t_slpout_ok)
            violation(e, "SLPOUT at %lld ms, needs %lld ms (120 ms after reset/SLPIN)",
                      (long long)now, (long long)e->t_slpout_ok);
        e->sleeping = 0;
        e->t_ready = now + 5;
        e->t_slpin_ok = now + 120;
        break;
    case C_SLPIN:
        if (now < e->t_slpin_ok)
            violation(e, "SLPIN at %lld ms, needs %lld ms (120 ms after SLPOUT)",
                      (long long)now, (long long)e->t_slpin_ok);
        e->sleeping = 1;
        e->t_ready = now + 5;
        e->t_slpout_ok = now + 120;
        break;
    case C_DISPON: e->display_on = 1; break;
    case C_DISPOFF: e->display_on = 0; break;
    case C_INVON: e->inverted = 1; break;
    case C_INVOFF: e->inverted = 0; break;
    case C_RAMWR:
        e->c = e->xs;
        e->r = e->ys;
        e->window_full = 0;
        break;
    default: break;
    }
}

void qle_cmd(qle_panel *e, const uint8_t *b, size_t n)
{
    for (size_t i = 0; i < n; i++) one_cmd(e, b[i]);
}

/* Store one pixel at the counters, following MADCTL. */
static void put_pixel(qle_panel *e, uint16_t v)
{
    unsigned pc, pr, lim_c, lim_r;
    int mv = (e->madctl & 0x20) != 0, mx = (e->madctl & 0x40) != 0, my = (e->madctl & 0x80) != 0;
    if (e->window_full) {
        e->overruns++;
        return;
    }
    /* MV exchanges rows and columns: the column counter then walks the
     * physical rows (0..319) and the row counter the physical columns. */
    lim_c = mv ? QLE_MEM_H : QLE_MEM_W;
    lim_r = mv ? QLE_MEM_W : QLE_MEM_H;
    if (e->c >= lim_c || e->r >= lim_r) {
        e->outside++;
    } else {
        pc = mv ? e->r : e->c;
        pr = mv ? e->c : e->r;
        if (mx) pc = QLE_MEM_W - 1 - pc;
        if (my) pr = QLE_MEM_H - 1 - pr;
        e->mem[pr][pc] = v;
        e->written[pr][pc] = 1;
        e->pixels++;
    }
    if (e->c >= e->xe) {
        e->c = e->xs;
        if (e->r >= e->ye) e->window_full = 1;
        else e->r++;
    } else {
        e->c++;
    }
}

void qle_data(qle_panel *e, const uint8_t *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint8_t v = b[i];
        e->data_bytes++;
        if (!e->resx) {
            violation(e, "data while RESX is low");
            continue;
        }
        if (e->nev > 0 && e->ev[e->nev - 1].kind == QLE_EV_CMD && e->ev[e->nev - 1].value == e->cur &&
            e->ev[e->nev - 1].nparam < 255) {
            qle_event *ev = &e->ev[e->nev - 1];
            if (ev->nparam < 4) ev->param[ev->nparam] = v;
            ev->nparam++;
        }
        switch (e->cur) {
        case C_CASET:
        case C_RASET:
            if (e->nparam < 4) e->param[e->nparam] = v;
            e->nparam++;
            if (e->nparam == 4) {
                uint16_t s = (uint16_t)((e->param[0] << 8) | e->param[1]);
                uint16_t t = (uint16_t)((e->param[2] << 8) | e->param[3]);
                if (s > t) violation(e, "%s start %u > end %u", e->cur == C_CASET ? "CASET" : "RASET", s, t);
                if (e->cur == C_CASET) { e->xs = s; e->xe = t; }
                else { e->ys = s; e->ye = t; }
            } else if (e->nparam > 4) {
                violation(e, "more than 4 parameter bytes after 0x%02X", e->cur);
            }
            break;
        case C_MADCTL:
        case C_COLMOD:
            if (e->nparam == 0) {
                if (e->cur == C_MADCTL) e->madctl = v;
                else e->colmod = v;
            } else {
                violation(e, "extra parameter byte after 0x%02X", e->cur);
            }
            e->nparam++;
            break;
        case C_RAMWR:
            if (e->colmod != 0x55) {
                violation(e, "pixel data with COLMOD 0x%02X (16-bit needs 0x55)", e->colmod);
                break;
            }
            if (!e->have_half) {
                e->half = v;
                e->have_half = 1;
            } else {
                e->have_half = 0;
                put_pixel(e, (uint16_t)((e->half << 8) | v)); /* big-endian on the wire */
            }
            break;
        default:
            violation(e, "data byte 0x%02X after command 0x%02X, which takes none here", v, e->cur);
            break;
        }
    }
}

static int bus_cmd(void *u, const uint8_t *b, size_t n) { qle_cmd(u, b, n); return 0; }
static int bus_data(void *u, const uint8_t *b, size_t n) { qle_data(u, b, n); return 0; }
static int bus_reset(void *u, int level) { qle_reset_pin(u, level); return 0; }
static int bus_bl(void *u, int on) { qle_backlight_pin(u, on); return 0; }
static void bus_delay(void *u, uint32_t ms) { qle_delay(u, ms); }

ql_panel_bus qle_bus(qle_panel *e)
{
    ql_panel_bus b;
    memset(&b, 0, sizeof b);
    b.write_cmd = bus_cmd;
    b.write_data = bus_data;
    b.set_reset = bus_reset;
    b.set_backlight = bus_bl;
    b.delay_ms = bus_delay;
    b.user = e;
    return b;
}

int qle_glass(const qle_panel *e, int gx, int gy, uint16_t *rgb)
{
    int mx = e->mod->glass_x + gx, my = e->mod->glass_y + gy;
    uint16_t v;
    *rgb = 0;
    if (gx < 0 || gy < 0 || gx >= e->mod->glass_w || gy >= e->mod->glass_h) return 0;
    if (!e->written[my][mx]) return 0;
    v = e->mem[my][mx];
    /* MADCTL bit 3 swaps the R and B outputs; a BGR filter swaps them back. */
    if ((((e->madctl >> 3) & 1) ^ (e->mod->bgr_filter ? 1 : 0)) != 0)
        v = (uint16_t)(((v & 0x1Fu) << 11) | (v & 0x07E0u) | (v >> 11));
    /* IPS glass shows the complement unless INVON. */
    if ((e->inverted ^ (e->mod->ips ? 1 : 0)) != 0) v = (uint16_t)~v;
    *rgb = v;
    return 1;
}

unsigned long qle_unwritten(const qle_panel *e)
{
    unsigned long n = 0;
    for (int y = 0; y < e->mod->glass_h; y++)
        for (int x = 0; x < e->mod->glass_w; x++)
            if (!e->written[e->mod->glass_y + y][e->mod->glass_x + x]) n++;
    return n;
}

int qle_write_ppm(const qle_panel *e, const char *path)
{
    FILE *f = fopen(path, "wb");
    int w = e->mod->glass_w, h = e->mod->glass_h, ok;
    if (!f) return -1;
    fprintf(f, "P6\n%d %d\n255\n", w, h);
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            uint16_t v;
            uint8_t px[3] = {0, 0, 0};
            int wr = qle_glass(e, x, y, &v);
            if (!e->display_on || e->sleeping) {
                /* black */
            } else if (!wr) {
                if (((x >> 3) ^ (y >> 3)) & 1) { px[0] = 255; px[2] = 255; }
            } else {
                unsigned r5 = v >> 11, g6 = (v >> 5) & 63u, b5 = v & 31u;
                px[0] = (uint8_t)((r5 << 3) | (r5 >> 2));
                px[1] = (uint8_t)((g6 << 2) | (g6 >> 4));
                px[2] = (uint8_t)((b5 << 3) | (b5 >> 2));
            }
            fwrite(px, 1, 3, f);
        }
    }
    ok = ferror(f) == 0;
    if (fclose(f) != 0) ok = 0;
    if (!ok && errno == 0) errno = EIO;
    return ok ? 0 : -1;
}
