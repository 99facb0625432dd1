/*
 * tests/test_panel.c - the panel driver (src/panel.c) against the module
 * emulator (ports/host/panel_emu.c), and the spidev chunking of the Linux
 * port (ports/linux/spi_chunk.c).
 *
 * The expected glass is computed here from the convention of panel.h
 * ("rotation r turns the picture r x 90 degrees clockwise on the glass"),
 * the emulator maps addresses from the datasheets' MADCTL rules; the
 * driver's own offset table is used by neither.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <qlight/panel.h>
#include "panel_emu.h"
#include "../ports/linux/spi_chunk.h"
#include "qtest.h"

#include <qlight/frame.h>
#include <qlight/raster.h>

static const struct { ql_panel_model m; const char *name; int gw, gh; } panels[] = {
    {QL_PANEL_ST7789_240X240, "st7789-240x240", 240, 240},
    {QL_PANEL_ST7789_240X320, "st7789-240x320", 240, 320},
    {QL_PANEL_ST7789_135X240, "st7789-135x240", 135, 240},
    {QL_PANEL_ILI9341_240X320, "ili9341", 240, 320},
};
#define NPANELS (sizeof panels / sizeof panels[0])

static qle_panel emu; /* large: static */

/* A picture pixel: a hash of position and seed, so misplaced pixels show. */
static uint16_t pattern(int x, int y, unsigned seed)
{
    uint32_t h = (uint32_t)x * 0x9E3779B1u ^ ((uint32_t)y + seed * 0x85EBCA77u) * 0xC2B2AE3Du;
    h ^= h >> 15;
    h *= 0x27D4EB2Fu;
    h ^= h >> 13;
    return (uint16_t)h;
}

/* Picture coordinates shown at glass (gx, gy) for rotation r on a W x H
 * glass: the inverse of (x, y) -> r0 (x, y), r1 (W-1-y, x), r2 (W-1-x, H-1-y),
 * r3 (y, H-1-x). */
static void glass_to_picture(int r, int W, int H, int gx, int gy, int *x, int *y)
{
    switch (r) {
    case 0: *x = gx; *y = gy; break;
    case 1: *x = gy; *y = W - 1 - gx; break;
    case 2: *x = W - 1 - gx; *y = H - 1 - gy; break;
    default: *x = H - 1 - gy; *y = gx; break;
    }
}

static uint8_t frame[320 * 240 * 2];

static void fill_frame(int w, int h, unsigned seed)
{
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint16_t v = pattern(x, y, seed);
            frame[(y * w + x) * 2] = (uint8_t)(v >> 8);
            frame[(y * w + x) * 2 + 1] = (uint8_t)v;
        }
}

static int send_bands(ql_panel *p, int band)
{
    int w = p->geo.width, h = p->geo.height;
    for (int y = 0; y < h; y += band) {
        int y1 = y + band - 1 < h - 1 ? y + band - 1 : h - 1;
        int e = ql_panel_write_rect(p, 0, y, w - 1, y1, frame + (size_t)y * w * 2);
        if (e) return e;
    }
    return 0;
}

static uint16_t swap_rb(uint16_t v) { return (uint16_t)(((v & 31u) << 11) | (v & 0x7E0u) | (v >> 11)); }

/* Compare glass and picture; returns mismatches, sets *unwritten. */
static long compare_glass(int r, int gw, int gh, int pw, unsigned seed, uint32_t flags,
                          long *unwritten)
{
    long bad = 0;
    *unwritten = 0;
    for (int gy = 0; gy < gh; gy++)
        for (int gx = 0; gx < gw; gx++) {
            int x, y;
            uint16_t got, want;
            glass_to_picture(r, gw, gh, gx, gy, &x, &y);
            (void)pw;
            want = pattern(x, y, seed);
            if (flags & QL_PANEL_FLIP_BGR) want = swap_rb(want);
            if (flags & QL_PANEL_FLIP_INVERT) want = (uint16_t)~want;
            if (!qle_glass(&emu, gx, gy, &got)) {
                ++*unwritten;
                continue;
            }
            if (got != want && bad++ < 3)
                printf("  glass (%d,%d) = %04X, picture (%d,%d) = %04X\n", gx, gy, got, x, y, want);
        }
    return bad;
}

static void test_rotations(void)
{
    static const int bands[] = {16, 7, 320};
    for (unsigned i = 0; i < NPANELS; i++)
        for (int r = 0; r < 4; r++)
            for (unsigned b = 0; b < sizeof bands / sizeof bands[0]; b++) {
                char name[128];
                ql_panel p;
                ql_panel_bus bus;
                ql_panel_config cfg = {0};
                unsigned seed = i * 16u + (unsigned)r * 4u + b;
                long unwritten = 0, bad;
                int e, pw, ph;
                snprintf(name, sizeof name, "glass = picture turned: %s rotation %d, %d-line bands",
                         panels[i].name, r, bands[b]);
                qt_case(name);
                qle_init(&emu, qle_module_for(panels[i].m));
                bus = qle_bus(&emu);
                cfg.model = panels[i].m;
                cfg.rotation = (uint32_t)r;
                e = ql_panel_init(&p, &bus, &cfg);
                QT_CHECK(e == 0, "init: %s", ql_panel_strerror(e));
                pw = (r & 1) ? panels[i].gh : panels[i].gw;
                ph = (r & 1) ? panels[i].gw : panels[i].gh;
                QT_CHECK(p.geo.width == pw && p.geo.height == ph, "picture %dx%d, want %dx%d",
                         p.geo.width, p.geo.height, pw, ph);
                fill_frame(pw, ph, seed);
                e = send_bands(&p, bands[b]);
                QT_CHECK(e == 0, "bands: %s", ql_panel_strerror(e));
                bad = compare_glass(r, panels[i].gw, panels[i].gh, pw, seed, 0, &unwritten);
                QT_CHECK(bad == 0, "%ld glass pixels differ", bad);
                QT_CHECK(unwritten == 0, "%ld glass pixels never written", unwritten);
                QT_CHECK(emu.overruns == 0 && emu.outside == 0, "overruns %lu, outside memory %lu",
                         emu.overruns, emu.outside);
                QT_CHECK(emu.pixels == (unsigned long)pw * (unsigned long)ph, "pixels stored %lu, want %d",
                         emu.pixels, pw * ph);
                QT_CHECK(emu.violations == 0, "protocol: %s", emu.first_violation);
                QT_CHECK(emu.display_on && !emu.sleeping, "display on %d, sleeping %d", emu.display_on,
                         emu.sleeping);
                qt_end();
            }
}

/* Rotation changed after init: a second picture fully replaces the first. */
static void test_set_rotation(void)
{
    for (unsigned i = 0; i < NPANELS; i++) {
        char name[96];
        ql_panel p;
        ql_panel_bus bus;
        ql_panel_config cfg = {0};
        long unwritten, bad;
        snprintf(name, sizeof name, "set_rotation 0 -> 3 -> 1: %s", panels[i].name);
        qt_case(name);
        qle_init(&emu, qle_module_for(panels[i].m));
        bus = qle_bus(&emu);
        cfg.model = panels[i].m;
        QT_CHECK(ql_panel_init(&p, &bus, &cfg) == 0, "init");
        QT_CHECK(ql_panel_set_rotation(&p, 3) == 0, "rotation 3");
        fill_frame(p.geo.width, p.geo.height, 99);
        QT_CHECK(send_bands(&p, 10) == 0, "send");
        bad = compare_glass(3, panels[i].gw, panels[i].gh, p.geo.width, 99, 0, &unwritten);
        QT_CHECK(bad == 0 && unwritten == 0, "rotation 3: %ld differ, %ld unwritten", bad, unwritten);
        QT_CHECK(ql_panel_set_rotation(&p, 1) == 0, "rotation 1");
        fill_frame(p.geo.width, p.geo.height, 98);
        QT_CHECK(send_bands(&p, 10) == 0, "send");
        bad = compare_glass(1, panels[i].gw, panels[i].gh, p.geo.width, 98, 0, &unwritten);
        QT_CHECK(bad == 0 && unwritten == 0, "rotation 1: %ld differ, %ld unwritten", bad, unwritten);
        QT_CHECK(ql_panel_set_rotation(&p, 4) == QL_PANEL_ERR_ROTATION, "rotation 4 refused");
        QT_CHECK(emu.violations == 0, "protocol: %s", emu.first_violation);
        qt_end();
    }
}

/* --bgr and --invert: the glass shows swapped / complemented colours. */
static void test_flags(void)
{
    static const uint32_t fl[] = {QL_PANEL_FLIP_BGR, QL_PANEL_FLIP_INVERT,
                                  QL_PANEL_FLIP_BGR | QL_PANEL_FLIP_INVERT};
    for (unsigned i = 0; i < NPANELS; i++)
        for (unsigned f = 0; f < 3; f++) {
            char name[96];
            ql_panel p;
            ql_panel_bus bus;
            ql_panel_config cfg = {0};
            long unwritten, bad;
            snprintf(name, sizeof name, "flags %s%s: %s", (fl[f] & 1) ? "bgr " : "",
                     (fl[f] & 2) ? "invert " : "", panels[i].name);
            qt_case(name);
            qle_init(&emu, qle_module_for(panels[i].m));
            bus = qle_bus(&emu);
            cfg.model = panels[i].m;
            cfg.rotation = 2;
            cfg.flags = fl[f];
            QT_CHECK(ql_panel_init(&p, &bus, &cfg) == 0, "init");
            fill_frame(p.geo.width, p.geo.height, 7);
            QT_CHECK(send_bands(&p, 24) == 0, "send");
            bad = compare_glass(2, panels[i].gw, panels[i].gh, p.geo.width, 7, fl[f], &unwritten);
            QT_CHECK(bad == 0 && unwritten == 0, "%ld differ, %ld unwritten", bad, unwritten);
            qt_end();
        }
}

/* Partial windows: only the rectangle is written; the rest stays unwritten. */
static void test_partial(void)
{
    ql_panel p;
    ql_panel_bus bus;
    ql_panel_config cfg = {0};
    uint8_t px[2 * 10 * 5];
    long n = 0, other = 0;
    qt_case("partial window on 135x240 rotation 1 touches exactly its pixels");
    qle_init(&emu, qle_module_for(QL_PANEL_ST7789_135X240));
    bus = qle_bus(&emu);
    cfg.model = QL_PANEL_ST7789_135X240;
    cfg.rotation = 1;
    QT_CHECK(ql_panel_init(&p, &bus, &cfg) == 0, "init");
    for (int k = 0; k < 50; k++) { px[2 * k] = (uint8_t)(k >> 8); px[2 * k + 1] = (uint8_t)(k + 1); }
    QT_CHECK(ql_panel_write_rect(&p, 230, 130, 239, 134, px) == 0, "rect at the far corner");
    for (int gy = 0; gy < 240; gy++)
        for (int gx = 0; gx < 135; gx++) {
            uint16_t v;
            int x, y;
            glass_to_picture(1, 135, 240, gx, gy, &x, &y);
            if (qle_glass(&emu, gx, gy, &v)) {
                int k = (y - 130) * 10 + (x - 230);
                if (x >= 230 && y >= 130 && v == (uint16_t)(k + 1)) n++;
                else other++;
            }
        }
    QT_CHECK(n == 50 && other == 0, "%ld pixels in place, %ld elsewhere", n, other);
    QT_CHECK(emu.overruns == 0 && emu.outside == 0, "overruns %lu outside %lu", emu.overruns, emu.outside);
    qt_end();
}

/* The emulator's mapping against hand-worked datasheet cases. */
static void test_emulator_mapping(void)
{
    static const struct { uint8_t madctl; int c, r, pc, pr; } cases[] = {
        {0x00, 0, 0, 0, 0},     {0x00, 5, 7, 5, 7},       {0x40, 5, 7, 234, 7},
        {0x80, 5, 7, 5, 312},   {0xC0, 5, 7, 234, 312},   {0x20, 5, 7, 7, 5},
        {0x60, 5, 7, 232, 5},   {0xA0, 5, 7, 7, 314},     {0xE0, 5, 7, 232, 314},
        {0x20, 319, 239, 239, 319},
    };
    qt_case("emulator: MADCTL address mapping (MV exchanges, MX/MY mirror)");
    for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        uint8_t c;
        uint8_t a[4];
        uint8_t px[2] = {0x12, (uint8_t)(0x30 + i)};
        qle_init(&emu, qle_module_for(QL_PANEL_ST7789_240X320));
        qle_delay(&emu, 200);
        c = 0x3A; qle_cmd(&emu, &c, 1); a[0] = 0x55; qle_data(&emu, a, 1);
        c = 0x36; qle_cmd(&emu, &c, 1); qle_data(&emu, &cases[i].madctl, 1);
        a[0] = (uint8_t)(cases[i].c >> 8); a[1] = (uint8_t)cases[i].c; a[2] = a[0]; a[3] = a[1];
        c = 0x2A; qle_cmd(&emu, &c, 1); qle_data(&emu, a, 4);
        a[0] = (uint8_t)(cases[i].r >> 8); a[1] = (uint8_t)cases[i].r; a[2] = a[0]; a[3] = a[1];
        c = 0x2B; qle_cmd(&emu, &c, 1); qle_data(&emu, a, 4);
        c = 0x2C; qle_cmd(&emu, &c, 1); qle_data(&emu, px, 2);
        QT_CHECK(emu.written[cases[i].pr][cases[i].pc] && emu.mem[cases[i].pr][cases[i].pc] == (0x1230 + i) &&
                     emu.pixels == 1,
                 "MADCTL %02X counters (%d,%d): want memory col %d row %d", cases[i].madctl, cases[i].c,
                 cases[i].r, cases[i].pc, cases[i].pr);
        QT_CHECK(emu.violations == 0, "%s", emu.first_violation);
    }
    qt_end();

    qt_case("emulator: timing rules and protocol errors are detected");
    {
        uint8_t c = 0x01, d = 0;
        qle_init(&emu, qle_module_for(QL_PANEL_ILI9341_240X320));
        qle_delay(&emu, 10);
        qle_cmd(&emu, &c, 1);              /* SWRESET */
        qle_delay(&emu, 2);
        c = 0x11; qle_cmd(&emu, &c, 1);    /* SLPOUT 2 ms later: two rules broken */
        QT_CHECK(emu.violations == 2, "violations %u, want 2", emu.violations);
        qle_delay(&emu, 10);
        c = 0x2C; qle_cmd(&emu, &c, 1);
        qle_data(&emu, &d, 1);             /* pixel with COLMOD 0x66 */
        QT_CHECK(emu.violations == 3, "violations %u, want 3", emu.violations);
        qle_delay(&emu, 10);
        c = 0x10; qle_cmd(&emu, &c, 1);    /* SLPIN 22 ms after SLPOUT */
        QT_CHECK(emu.violations == 4, "violations %u, want 4", emu.violations);
        QT_CHECK(qle_unwritten(&emu) == 240ul * 320ul, "all unwritten after reset: %lu", qle_unwritten(&emu));
    }
    qt_end();
}

/* Init order and delays, read from the emulator's event log. */
static void test_init_sequence(void)
{
    for (unsigned i = 0; i < NPANELS; i++) {
        char name[96];
        ql_panel p;
        ql_panel_bus bus;
        ql_panel_config cfg = {0};
        static const uint8_t want[] = {0x01, 0x11, 0x3A, 0x36, 0xFF, 0x13, 0x29};
        unsigned k = 0, resets = 0;
        uint32_t t_rst_low = 0, t_rst_high = 0, t_prev = 0;
        int bl_on = 0, ok_order = 1, bl_events = 0;
        uint8_t inv_want;
        snprintf(name, sizeof name, "init order and delays: %s", panels[i].name);
        qt_case(name);
        qle_init(&emu, qle_module_for(panels[i].m));
        bus = qle_bus(&emu);
        cfg.model = panels[i].m;
        cfg.rotation = 1;
        QT_CHECK(ql_panel_init(&p, &bus, &cfg) == 0, "init");
        inv_want = qle_module_for(panels[i].m)->ips ? 0x21 : 0x20;
        for (unsigned j = 0; j < emu.nev; j++) {
            const qle_event *ev = &emu.ev[j];
            if (ev->kind == QLE_EV_RESET) {
                QT_CHECK(k == 0, "reset pin moved after the first command");
                resets++;
                if (ev->value == 0) t_rst_low = ev->t_ms;
                else if (resets > 1) t_rst_high = ev->t_ms;
                QT_CHECK(ev->value == (resets == 2 ? 0 : 1), "reset edge %u level %u", resets, ev->value);
            } else if (ev->kind == QLE_EV_BACKLIGHT) {
                bl_events++;
                bl_on = ev->value;
            } else {
                uint8_t w = k < sizeof want ? want[k] : 0;
                if (w == 0xFF) w = inv_want;
                if (ev->value != w) ok_order = 0;
                if (k == 0) {
                    QT_CHECK(t_rst_high - t_rst_low >= 1, "reset low for %u ms", t_rst_high - t_rst_low);
                    QT_CHECK(ev->t_ms - t_rst_high >= 120, "SWRESET %u ms after reset release, want >= 120",
                             ev->t_ms - t_rst_high);
                } else if (k == 1 || k == 2) {
                    QT_CHECK(ev->t_ms - t_prev >= 120, "command %u: %u ms after the previous, want >= 120", k,
                             ev->t_ms - t_prev);
                }
                if (ev->value == 0x3A) QT_CHECK(ev->nparam == 1 && ev->param[0] == 0x55, "COLMOD 0x%02X", ev->param[0]);
                if (ev->value == 0x36)
                    QT_CHECK(ev->nparam == 1 && ev->param[0] == p.madctl, "MADCTL param %02X", ev->param[0]);
                t_prev = ev->t_ms;
                k++;
            }
        }
        QT_CHECK(resets == 3, "reset edges %u, want high-low-high", resets);
        QT_CHECK(ok_order && k == sizeof want, "command order (%u commands)", k);
        QT_CHECK(bl_events >= 1 && bl_on == 0, "backlight switched off and left off during init");
        QT_CHECK(emu.violations == 0, "protocol: %s", emu.first_violation);
        QT_CHECK(emu.sleeping == 0 && emu.display_on == 1, "awake and on");
        /* sleep: backlight off, DISPOFF, SLPIN */
        QT_CHECK(ql_panel_backlight(&p, 1) == 0 && emu.backlight == 1, "backlight on");
        QT_CHECK(ql_panel_sleep(&p) == 0, "sleep");
        QT_CHECK(emu.backlight == 0 && emu.sleeping == 1 && emu.display_on == 0, "off state: bl %d sleep %d on %d",
                 emu.backlight, emu.sleeping, emu.display_on);
        QT_CHECK(emu.nev >= 2 && emu.ev[emu.nev - 2].value == 0x28 && emu.ev[emu.nev - 1].value == 0x10,
                 "DISPOFF then SLPIN last");
        QT_CHECK(emu.violations == 0, "protocol: %s", emu.first_violation);
        qt_end();
    }
}

static int fail_after;
static int failing_cmd(void *u, const uint8_t *b, size_t n) { (void)u; (void)b; (void)n; return --fail_after < 0 ? -1 : 0; }
static int ok_data(void *u, const uint8_t *b, size_t n) { (void)u; (void)b; (void)n; return 0; }
static void no_delay(void *u, uint32_t ms) { (void)u; (void)ms; }

static void test_errors(void)
{
    ql_panel p;
    ql_panel_bus bus;
    ql_panel_config cfg = {0};
    ql_panel_geometry_info g;
    uint8_t px[4] = {0};
    unsigned long before;
    qt_case("errors: bad model, rotation, arguments, rectangles, bus failure");
    qle_init(&emu, qle_module_for(QL_PANEL_ST7789_240X240));
    bus = qle_bus(&emu);
    QT_CHECK(ql_panel_init(&p, &bus, &cfg) == QL_PANEL_ERR_MODEL, "model 0");
    cfg.model = (ql_panel_model)9;
    QT_CHECK(ql_panel_init(&p, &bus, &cfg) == QL_PANEL_ERR_MODEL, "model 9");
    cfg.model = QL_PANEL_ST7789_240X240;
    cfg.rotation = 4;
    QT_CHECK(ql_panel_init(&p, &bus, &cfg) == QL_PANEL_ERR_ROTATION, "rotation 4");
    QT_CHECK(emu.cmd_bytes == 0 && emu.nev == 0, "nothing sent for a refused config");
    cfg.rotation = 0;
    QT_CHECK(ql_panel_init(NULL, &bus, &cfg) == QL_PANEL_ERR_ARG, "NULL panel");
    QT_CHECK(ql_panel_geometry(QL_PANEL_ILI9341_240X320, 0, NULL) == QL_PANEL_ERR_ARG, "NULL out");
    QT_CHECK(ql_panel_geometry(QL_PANEL_ILI9341_240X320, 1, &g) == 0 && g.width == 320 && g.height == 240,
             "ili9341 rotation 1 is 320x240");
    QT_CHECK(ql_panel_init(&p, &bus, &cfg) == 0, "init");
    before = emu.cmd_bytes + emu.data_bytes;
    QT_CHECK(ql_panel_write_rect(&p, 0, 0, 240, 0, px) == QL_PANEL_ERR_RANGE, "x1 = width");
    QT_CHECK(ql_panel_write_rect(&p, -1, 0, 0, 0, px) == QL_PANEL_ERR_RANGE, "x0 < 0");
    QT_CHECK(ql_panel_write_rect(&p, 0, 5, 0, 4, px) == QL_PANEL_ERR_RANGE, "y0 > y1");
    QT_CHECK(ql_panel_write_rect(&p, 0, 0, 0, 240, px) == QL_PANEL_ERR_RANGE, "y1 = height");
    QT_CHECK(ql_panel_write_rect(&p, 0, 0, 0, 0, NULL) == QL_PANEL_ERR_ARG, "NULL pixels");
    QT_CHECK(emu.cmd_bytes + emu.data_bytes == before, "nothing sent for refused rectangles");
    QT_CHECK(ql_panel_write_rect(&p, 239, 239, 239, 239, px) == 0, "last pixel accepted");
    bus.write_cmd = failing_cmd;
    bus.write_data = ok_data;
    bus.delay_ms = no_delay;
    bus.set_reset = NULL;
    bus.set_backlight = NULL;
    for (int n = 0; n < 7; n++) {
        fail_after = n;
        QT_CHECK(ql_panel_init(&p, &bus, &cfg) == QL_PANEL_ERR_BUS, "bus failure at command %d", n);
    }
    fail_after = 100;
    QT_CHECK(ql_panel_init(&p, &bus, &cfg) == 0, "init without reset/backlight lines");
    QT_CHECK(ql_panel_backlight(&p, 1) == 0, "backlight without a line is a no-op");
    bus.write_cmd = NULL;
    QT_CHECK(ql_panel_init(&p, &bus, &cfg) == QL_PANEL_ERR_ARG, "missing write_cmd");
    QT_CHECK(ql_panel_max_write_hz(QL_PANEL_ST7789_135X240) == 62500000u &&
                 ql_panel_max_write_hz(QL_PANEL_ILI9341_240X320) == 10000000u,
             "datasheet clock limits");
    QT_CHECK(strcmp(ql_panel_strerror(QL_PANEL_ERR_RANGE), "rectangle outside the picture") == 0, "strerror");
    qt_end();
}

/* A bus whose calls fail from the n-th on (cmd and data counted together). */
static int fail_from;
static int count_fail(void) { return --fail_from < 0 ? -1 : 0; }
static int ff_cmd(void *u, const uint8_t *b, size_t n) { (void)u; (void)b; (void)n; return count_fail(); }
static int ff_data(void *u, const uint8_t *b, size_t n) { (void)u; (void)b; (void)n; return count_fail(); }

static void test_partial_bus(void)
{
    ql_panel p, q;
    ql_panel_bus bus = {0};
    ql_panel_config cfg = {0};
    qt_case("errors: a bus without write_data is refused, a failed rotation keeps the old one");
    bus.write_cmd = ff_cmd;
    bus.write_data = ff_data;
    bus.delay_ms = no_delay;
    cfg.model = QL_PANEL_ST7789_135X240;
    fail_from = 1000;
    QT_CHECK(ql_panel_init(&p, &bus, &cfg) == 0, "init");
    /* a struct whose bus lost write_data (the header: every call but
     * backlight needs write_cmd and write_data): refused, not called */
    q = p;
    q.bus.write_data = NULL;
    QT_CHECK(ql_panel_window(&q, 0, 0, 9, 9) == QL_PANEL_ERR_ARG, "window without write_data");
    QT_CHECK(ql_panel_set_rotation(&q, 1) == QL_PANEL_ERR_ARG, "rotation without write_data");
    QT_CHECK(ql_panel_write_rect(&q, 0, 0, 0, 0, (const uint8_t *)"ab") == QL_PANEL_ERR_ARG,
             "rect without write_data");
    for (int n = 0; n < 2; n++) {
        /* MADCTL's command (n = 0) or its parameter (n = 1) fails */
        q = p;
        fail_from = n;
        QT_CHECK(ql_panel_set_rotation(&q, 1) == QL_PANEL_ERR_BUS, "rotation, bus failure at call %d", n);
        QT_CHECK(q.cfg.rotation == 0 && q.geo.width == p.geo.width && q.geo.height == p.geo.height &&
                     q.geo.off_x == p.geo.off_x && q.geo.off_y == p.geo.off_y && q.madctl == p.madctl,
                 "failure at call %d: rotation %u, %ux%u, madctl 0x%02x kept (was 0, %ux%u, 0x%02x)", n,
                 (unsigned)q.cfg.rotation, (unsigned)q.geo.width, (unsigned)q.geo.height, q.madctl,
                 (unsigned)p.geo.width, (unsigned)p.geo.height, p.madctl);
    }
    fail_from = 1000;
    q = p;
    QT_CHECK(ql_panel_set_rotation(&q, 1) == 0 && q.cfg.rotation == 1 && q.geo.width == 240 &&
                 q.geo.height == 135 && q.madctl != p.madctl, "rotation 1 on a working bus");
    qt_end();
}

/* ------------------------------------------------------------ chunking */
static uint8_t sent[300000];
static size_t nsent;
static unsigned long nmsgs, maxmsg, bad_msgs, empty_xfers;
static size_t cur_bufsiz, cur_align;

static int collect(void *ctx, const qlp_seg *x, unsigned n)
{
    size_t sum = 0, aligned = 0;
    (void)ctx;
    if (n == 0 || n > QLP_MAX_XFERS) bad_msgs++;
    for (unsigned i = 0; i < n; i++) {
        if (x[i].len == 0) empty_xfers++;
        /* what spidev adds up: each length rounded to the allocation alignment */
        aligned += (x[i].len + cur_align - 1) / cur_align * cur_align;
        if (nsent + x[i].len <= sizeof sent) memcpy(sent + nsent, x[i].buf, x[i].len);
        nsent += x[i].len;
        sum += x[i].len;
    }
    if (sum > cur_bufsiz) bad_msgs++;
    if (cur_align <= cur_bufsiz && aligned > cur_bufsiz) bad_msgs++;
    if (sum > maxmsg) maxmsg = sum;
    nmsgs++;
    return 0;
}

static void test_chunking(void)
{
    static const size_t bufs[] = {4096, 4093, 1, 65536, 4093, 200};
    static const size_t aligns[] = {QLP_SPIDEV_ALIGN, QLP_SPIDEV_ALIGN, QLP_SPIDEV_ALIGN, QLP_SPIDEV_ALIGN, 1, 8};
    static uint8_t src[240 * 240 * 2 + 1000];
    qt_rng rng = {0x5eed1234u};
    for (size_t i = 0; i < sizeof src; i++) src[i] = (uint8_t)qt_u32(&rng);
    for (unsigned b = 0; b < sizeof bufs / sizeof bufs[0]; b++) {
        char name[96];
        snprintf(name, sizeof name, "chunking: bufsiz %zu align %zu, every message <= bufsiz, bytes unchanged",
                 bufs[b], aligns[b]);
        qt_case(name);
        for (int trial = 0; trial < (int)qt_scaled(40); trial++) {
            qlp_seg segs[12];
            unsigned nseg = (unsigned)qt_range(&rng, 1, 12);
            size_t off = 0, total = 0;
            int r;
            for (unsigned s = 0; s < nseg; s++) {
                size_t len;
                switch (qt_range(&rng, 0, 3)) {
                case 0: len = 0; break;
                case 1: len = (size_t)qt_range(&rng, 1, 16); break;
                case 2:
                    len = bufs[b] * (size_t)qt_range(&rng, 0, 2);
                    len += (size_t)qt_range(&rng, 0, 1);
                    break;
                default: len = (size_t)qt_range(&rng, 0, 20000); break;
                }
                if (bufs[b] == 1 && len > 3000) len = 3000;
                if (trial == 0 && s == 0) len = 240 * 240 * 2; /* one full frame */
                if (off + len > sizeof src) len = sizeof src - off;
                segs[s].buf = src + off;
                segs[s].len = (uint32_t)len;
                off += len;
                total += len;
            }
            nsent = 0; nmsgs = 0; maxmsg = 0; bad_msgs = 0; empty_xfers = 0;
            cur_bufsiz = bufs[b];
            cur_align = aligns[b];
            r = qlp_send_chunked(segs, nseg, bufs[b], aligns[b], collect, NULL);
            QT_CHECK(r == 0, "returned %d", r);
            QT_CHECK(bad_msgs == 0 && empty_xfers == 0, "trial %d: %lu bad messages, %lu empty transfers", trial,
                     bad_msgs, empty_xfers);
            QT_CHECK(nsent == total && memcmp(sent, src, total) == 0, "trial %d: bytes changed (%zu of %zu)", trial,
                     nsent, total);
            if (trial == 0 && bufs[b] == 4096)
                printf("  full 240x240 frame at bufsiz 4096: largest message %lu bytes\n", maxmsg);
        }
        qt_end();
    }
    qt_case("chunking: one 240x240 frame: 29 messages at 4096, 30 of <= 3968 bytes at 4093 (128-byte rounding)");
    {
        qlp_seg s = {src, 240 * 240 * 2};
        nsent = 0; nmsgs = 0; maxmsg = 0; bad_msgs = 0; cur_bufsiz = 4096; cur_align = QLP_SPIDEV_ALIGN;
        QT_CHECK(qlp_send_chunked(&s, 1, 4096, QLP_SPIDEV_ALIGN, collect, NULL) == 0, "send");
        QT_CHECK(nmsgs == 29 && maxmsg == 4096 && bad_msgs == 0, "bufsiz 4096: %lu messages, largest %lu", nmsgs, maxmsg);
        nsent = 0; nmsgs = 0; maxmsg = 0; bad_msgs = 0; cur_bufsiz = 4093;
        QT_CHECK(qlp_send_chunked(&s, 1, 4093, QLP_SPIDEV_ALIGN, collect, NULL) == 0, "send");
        QT_CHECK(nmsgs == 30 && maxmsg == 3968 && bad_msgs == 0, "bufsiz 4093: %lu messages, largest %lu", nmsgs, maxmsg);
        QT_CHECK(nsent == 115200 && memcmp(sent, src, 115200) == 0, "bytes unchanged");
    }
    QT_CHECK(qlp_parse_bufsiz("4096\n") == 4096 && qlp_parse_bufsiz("65536") == 65536 &&
                 qlp_parse_bufsiz("") == 4096 && qlp_parse_bufsiz(NULL) == 4096 && qlp_parse_bufsiz("0") == 4096 &&
                 qlp_parse_bufsiz("x") == 4096,
             "bufsiz parsing");
    qt_end();
}

static void test_frame_bytes(void)
{
    ql_panel p;
    ql_panel_bus bus;
    ql_panel_config cfg = {0};
    uint32_t c, a, px, total;
    qt_case("command overhead of a full 240x240 frame in 16-line bands <= 0.5%");
    qle_init(&emu, qle_module_for(QL_PANEL_ST7789_240X240));
    bus = qle_bus(&emu);
    cfg.model = QL_PANEL_ST7789_240X240;
    QT_CHECK(ql_panel_init(&p, &bus, &cfg) == 0, "init");
    total = ql_panel_frame_bytes(&p, 16, &c, &a, &px);
    {
        unsigned long c0 = emu.cmd_bytes, d0 = emu.data_bytes;
        fill_frame(240, 240, 3);
        QT_CHECK(send_bands(&p, 16) == 0, "send");
        QT_CHECK(emu.cmd_bytes - c0 == c && emu.data_bytes - d0 == a + px, "measured %lu+%lu, computed %u+%u",
                 emu.cmd_bytes - c0, emu.data_bytes - d0, c, a + px);
    }
    printf("  %u bytes: %u command + %u parameter + %u pixel; overhead %u.%03u%% (bound 0.5%%)\n", total, c, a, px,
           (c + a) * 100u / total, (c + a) * 100000u / total % 1000u);
    QT_CHECK((c + a) * 1000u <= total * 5u, "overhead %u bytes of %u", c + a, total);
    qt_end();
}

/* ------------------------------------------------------------ frame helper */
/* A picture drawn with raster.h into RGB565_BE bands: dithered gradient
 * rectangles whose position depends on the frame number. */
static int frame_no;
static void frame_render(void *user, const ql_band *band)
{
    (void)user;
    for (int k = 0; k < 6; k++) {
        ql_rgb c = {(ql_fix)(k * 11000), (ql_fix)(65536 - k * 9000), (ql_fix)((k * 23456 + frame_no * 7000) & 0xFFFF)};
        int32_t x0 = (k * 37 + frame_no * 5) % 200, y0 = (k * 53) % 260;
        ql_band_fill_rect(band, x0, y0, x0 + 40 + k * 7, y0 + 30 + k * 5, c);
    }
}

/* Flush seam under test: the panel, plus a copy of the full picture. */
static uint8_t captured[320 * 240 * 2];
static ql_panel *flush_panel;
static int flush_calls;
static void capture_flush(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const void *px)
{
    int w = flush_panel->geo.width;
    (void)user;
    flush_calls++;
    for (int32_t y = y0; y <= y1; y++)
        memcpy(captured + ((size_t)y * w + x0) * 2, (const uint8_t *)px + (size_t)(y - y0) * (x1 - x0 + 1) * 2,
               (size_t)(x1 - x0 + 1) * 2);
    ql_panel_flush(flush_panel, x0, y0, x1, y1, px);
}

static void test_frame_seam(void)
{
    for (unsigned i = 0; i < NPANELS; i++)
        for (int r = 0; r < 4; r += 1) {
            static uint8_t bandpx[2][16 * 320 * 2];
            static ql_frame_band bands[64];
            char name[128];
            ql_panel p;
            ql_panel_bus bus;
            ql_panel_config cfg = {0};
            ql_frame_config fc;
            ql_frame f;
            long bad = 0, unwritten = 0;
            unsigned long bytes_before;
            snprintf(name, sizeof name, "frame helper -> ql_panel_flush -> emulator: %s rotation %d, dirty bands",
                     panels[i].name, r);
            qt_case(name);
            qle_init(&emu, qle_module_for(panels[i].m));
            bus = qle_bus(&emu);
            cfg.model = panels[i].m;
            cfg.rotation = (uint32_t)r;
            QT_CHECK(ql_panel_init(&p, &bus, &cfg) == 0, "init");
            memset(&fc, 0, sizeof fc);
            memset(bands, 0, sizeof bands);
            fc.format = QL_FMT_RGB565_BE;
            fc.width = p.geo.width;
            fc.height = p.geo.height;
            fc.band_rows = 16;
            fc.pixels[0] = bandpx[0];
            fc.dither = true;
            fc.clear_color.r = 9000;
            fc.clear_color.b = 30000;
            fc.bands = bands;
            fc.render = frame_render;
            fc.flush = capture_flush;
            flush_panel = &p;
            QT_CHECK(ql_frame_init(&f, &fc) == 0, "frame init");
            for (frame_no = 0; frame_no < 3; frame_no++) {
                flush_calls = 0;
                QT_CHECK(ql_frame_render(&f) == 0, "render");
                QT_CHECK(p.err == 0, "flush error %d", (int)p.err);
                if (frame_no == 0)
                    QT_CHECK(flush_calls == f.stats.bands, "first frame: %d of %d bands sent", flush_calls,
                             (int)f.stats.bands);
            }
            /* the glass shows the last picture (all bands ever sent, composed) */
            for (int gy = 0; gy < panels[i].gh; gy++)
                for (int gx = 0; gx < panels[i].gw; gx++) {
                    int x, y;
                    uint16_t got, want;
                    glass_to_picture(r, panels[i].gw, panels[i].gh, gx, gy, &x, &y);
                    want = (uint16_t)(captured[((size_t)y * p.geo.width + x) * 2] << 8 |
                                      captured[((size_t)y * p.geo.width + x) * 2 + 1]);
                    if (!qle_glass(&emu, gx, gy, &got)) unwritten++;
                    else if (got != want) bad++;
                }
            QT_CHECK(bad == 0 && unwritten == 0, "%ld glass pixels differ, %ld unwritten", bad, unwritten);
            /* an unchanged picture sends nothing */
            frame_no = 2;
            bytes_before = emu.cmd_bytes + emu.data_bytes;
            QT_CHECK(ql_frame_render(&f) == 0 && f.stats.flushed == 0 && f.stats.unchanged == f.stats.bands,
                     "same picture again: %d flushed, %d unchanged", (int)f.stats.flushed, (int)f.stats.unchanged);
            QT_CHECK(emu.cmd_bytes + emu.data_bytes == bytes_before, "no bytes sent for an unchanged picture");
            QT_CHECK(emu.violations == 0 && emu.overruns == 0 && emu.outside == 0, "protocol: %s", emu.first_violation);
            qt_end();
        }
}

int main(void)
{
    test_emulator_mapping();
    test_rotations();
    test_set_rotation();
    test_flags();
    test_partial();
    test_init_sequence();
    test_errors();
    test_partial_bus();
    test_chunking();
    test_frame_bytes();
    test_frame_seam();
    return qt_summary();
}
