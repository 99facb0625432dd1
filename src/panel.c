/*
 * panel.c - ST7789 / ILI9341 driver over the ql_panel_bus seam.
 *
 * Addressing, from the datasheets (ST7789V: MADCTL (36h) and the "Memory
 * Data Write/Read Direction" table; ILI9341: MADCTL (36h) and its memory
 * address mapping figures; checked: both describe the same counters):
 * CASET sets the column counter range, RASET the row counter range; pixels
 * fill the window column by column then row by row whatever MADCTL says.
 * MADCTL maps the counters to physical frame memory (240 columns x 320
 * rows):
 *   MV = 0: physical column = column counter, physical row = row counter;
 *   MV = 1: physical row = column counter, physical column = row counter
 *           (rows and columns exchanged);
 *   then MX = 1: physical column -> 239 - physical column,
 *        MY = 1: physical row    -> 319 - physical row.
 *
 * The modules.  A module's glass shows a window of frame memory starting
 * at (gx0, gy0), gw x gh pixels:
 *   240x320 ST7789 and ILI9341: the whole memory, (0, 0), 240 x 320.
 *   240x240 ST7789: gate lines G1..G240 are wired, i.e. rows 0..239 for
 *     MADCTL = 0 (the ST7789V datasheet allows 240x240 panels using the first
 *     240 of its 320 gate lines; modules such as the 1.3" IPS boards are
 *     built that way).  A rotation with MY set counts rows from 319, so its
 *     RASET (or CASET under MV) needs the 80-row offset: 320 - 0 - 240 = 80.
 *   135x240 ST7789: columns 52..186 and rows 40..279 (the common 1.14"
 *     modules centre the glass: (240-135)/2 rounds to 52 on one side and 53
 *     on the other, (320-240)/2 = 40; the module makers' offsets agree).  The
 *     datasheet's memory size and the MX/MY reflections give the mirrored
 *     offsets 240 - 52 - 135 = 53 and 320 - 40 - 240 = 40.
 *
 * Rotation r turns the picture r x 90 degrees clockwise on the glass (see
 * panel.h).  Solving "picture (x, y) sent at counters (x + ox, y + oy) lands
 * on memory (gx0 + glass x, gy0 + glass y)" with the rules above gives:
 *   r = 0: MADCTL 0,          ox = gx0,                oy = gy0
 *   r = 1: MADCTL MV|MX,      ox = gy0,                oy = 240 - gx0 - gw
 *   r = 2: MADCTL MX|MY,      ox = 240 - gx0 - gw,     oy = 320 - gy0 - gh
 *   r = 3: MADCTL MV|MY,      ox = 320 - gy0 - gh,     oy = gx0
 * e.g. r = 1: glass (W-1-y, x) must be memory column gx0 + W-1-y and row
 * gy0 + x; with MV the row is the column counter x + ox (so ox = gy0, MY = 0)
 * and the column is 239 - (row counter y + oy) under MX (so oy = 240-gx0-W).
 * 240x240: rotation 2 needs oy = 80 and rotation 3 ox = 80, as the module
 * notes say; 135x240 gives (52,40) (40,53) (53,40) (40,52).
 * The module conventions of the port's brief (a 240x240 module shows rows
 * 0-239, so a rotation setting MY needs the 80-row offset; a 135x240 module
 * shows columns 52-186 and rows 40-279) were checked against this
 * derivation from the datasheets' MADCTL rules and agree with it, and with
 * the offsets module vendors publish.
 * tests/test_panel.c checks all of this against an emulator written from the
 * datasheet rules, not from this table.
 */
#include <qlight/panel.h>

#define MEM_W 240u
#define MEM_H 320u

typedef struct {
    uint16_t gw, gh, gx0, gy0;
    uint8_t bgr;    /* colour filter order of the usual module */
    uint8_t invert; /* the usual module needs INVON */
    uint32_t max_hz;
} model_info;

static const model_info models[QL_PANEL_MODEL_COUNT] = {
    {0, 0, 0, 0, 0, 0, 0},
    {240, 240, 0, 0, 0, 1, 62500000u},  /* ST7789 240x240 IPS */
    {240, 320, 0, 0, 0, 1, 62500000u},  /* ST7789 240x320 IPS */
    {135, 240, 52, 40, 0, 1, 62500000u}, /* ST7789 135x240 IPS */
    {240, 320, 0, 0, 1, 0, 10000000u},  /* ILI9341 240x320 TN, BGR filter */
};

static const uint8_t rot_madctl[4] = {
    0u, QL_MADCTL_MV | QL_MADCTL_MX, QL_MADCTL_MX | QL_MADCTL_MY, QL_MADCTL_MV | QL_MADCTL_MY};

int ql_panel_geometry(ql_panel_model model, uint32_t rotation, ql_panel_geometry_info *out)
{
    const model_info *m;
    if (!out) return QL_PANEL_ERR_ARG;
    if ((unsigned)model == 0u || (unsigned)model >= QL_PANEL_MODEL_COUNT) return QL_PANEL_ERR_MODEL;
    if (rotation > 3u) return QL_PANEL_ERR_ROTATION;
    m = &models[model];
    out->mem_w = (uint16_t)MEM_W;
    out->mem_h = (uint16_t)MEM_H;
    out->glass_w = m->gw;
    out->glass_h = m->gh;
    out->glass_x = m->gx0;
    out->glass_y = m->gy0;
    out->madctl = rot_madctl[rotation];
    switch (rotation) {
    case 0:
        out->off_x = m->gx0;
        out->off_y = m->gy0;
        break;
    case 1:
        out->off_x = m->gy0;
        out->off_y = (uint16_t)(MEM_W - m->gx0 - m->gw);
        break;
    case 2:
        out->off_x = (uint16_t)(MEM_W - m->gx0 - m->gw);
        out->off_y = (uint16_t)(MEM_H - m->gy0 - m->gh);
        break;
    default:
        out->off_x = (uint16_t)(MEM_H - m->gy0 - m->gh);
        out->off_y = m->gx0;
        break;
    }
    if (rotation & 1u) {
        out->width = m->gh;
        out->height = m->gw;
    } else {
        out->width = m->gw;
        out->height = m->gh;
    }
    return QL_PANEL_OK;
}

uint32_t ql_panel_max_write_hz(ql_panel_model model)
{
    if ((unsigned)model == 0u || (unsigned)model >= QL_PANEL_MODEL_COUNT) return 0u;
    return models[model].max_hz;
}

static int cmd(ql_panel *p, uint8_t c)
{
    if (p->bus.write_cmd(p->bus.user, &c, 1u) != 0) return QL_PANEL_ERR_BUS;
    p->cmd_bytes += 1u;
    return QL_PANEL_OK;
}

static int data(ql_panel *p, const uint8_t *b, size_t n)
{
    if (n == 0u) return QL_PANEL_OK;
    if (p->bus.write_data(p->bus.user, b, n) != 0) return QL_PANEL_ERR_BUS;
    p->data_bytes += (uint32_t)n;
    return QL_PANEL_OK;
}

static int cmd1(ql_panel *p, uint8_t c, uint8_t arg)
{
    int e = cmd(p, c);
    return e ? e : data(p, &arg, 1u);
}

static void wait(ql_panel *p, uint32_t ms)
{
    p->bus.delay_ms(p->bus.user, ms);
}

/* MADCTL for the panel's configuration at the geometry geo. */
static uint8_t madctl_for(const ql_panel *p, const ql_panel_geometry_info *geo)
{
    uint32_t bgr = models[p->cfg.model].bgr ^ ((p->cfg.flags & QL_PANEL_FLIP_BGR) ? 1u : 0u);
    return (uint8_t)(geo->madctl | (bgr ? QL_MADCTL_BGR : 0u));
}

int ql_panel_init(ql_panel *p, const ql_panel_bus *bus, const ql_panel_config *cfg)
{
    ql_panel_geometry_info geo;
    int e;
    uint32_t inv;
    if (!p || !bus || !cfg) return QL_PANEL_ERR_ARG;
    if (!bus->write_cmd || !bus->write_data || !bus->delay_ms) return QL_PANEL_ERR_ARG;
    e = ql_panel_geometry(cfg->model, cfg->rotation, &geo);
    if (e) return e;
    {
        ql_panel z = {0};
        *p = z;
    }
    p->bus = *bus;
    p->cfg = *cfg;
    p->geo = geo;

    if (p->bus.set_backlight && p->bus.set_backlight(p->bus.user, 0) != 0) return QL_PANEL_ERR_BUS;
    if (p->bus.set_reset) {
        /* RESX: a low pulse >= 10 us resets; then 5 ms before commands and
         * 120 ms before SLPOUT (reset timing tables of both datasheets). */
        if (p->bus.set_reset(p->bus.user, 1) != 0) return QL_PANEL_ERR_BUS;
        wait(p, 1u);
        if (p->bus.set_reset(p->bus.user, 0) != 0) return QL_PANEL_ERR_BUS;
        wait(p, QL_PANEL_RESET_LOW_MS);
        if (p->bus.set_reset(p->bus.user, 1) != 0) return QL_PANEL_ERR_BUS;
        wait(p, QL_PANEL_RESET_WAIT_MS);
    }
    /* SWRESET: 5 ms before the next command, 120 ms before SLPOUT. */
    if ((e = cmd(p, QL_DCS_SWRESET)) != 0) return e;
    wait(p, QL_PANEL_SWRESET_MS);
    /* SLPOUT: 5 ms before the next command, 120 ms before any SLPIN. */
    if ((e = cmd(p, QL_DCS_SLPOUT)) != 0) return e;
    wait(p, QL_PANEL_SLPOUT_MS);
    /* COLMOD 0x55: 65K colours (RGB interface bits), 16 bits per pixel on
     * the MCU interface. */
    if ((e = cmd1(p, QL_DCS_COLMOD, 0x55u)) != 0) return e;
    p->madctl = madctl_for(p, &p->geo);
    if ((e = cmd1(p, QL_DCS_MADCTL, p->madctl)) != 0) return e;
    inv = models[p->cfg.model].invert ^ ((p->cfg.flags & QL_PANEL_FLIP_INVERT) ? 1u : 0u);
    if ((e = cmd(p, inv ? QL_DCS_INVON : QL_DCS_INVOFF)) != 0) return e;
    p->inverted = (uint8_t)inv;
    if ((e = cmd(p, QL_DCS_NORON)) != 0) return e;
    if ((e = cmd(p, QL_DCS_DISPON)) != 0) return e;
    wait(p, QL_PANEL_DISPON_MS);
    p->on = 1u;
    return QL_PANEL_OK;
}

int ql_panel_set_rotation(ql_panel *p, uint32_t rotation)
{
    ql_panel_geometry_info geo;
    uint8_t madctl;
    int e;
    if (!p || !p->bus.write_cmd || !p->bus.write_data) return QL_PANEL_ERR_ARG;
    e = ql_panel_geometry(p->cfg.model, rotation, &geo);
    if (e) return e;
    madctl = madctl_for(p, &geo);
    /* the new rotation is taken only once the controller has it (on a bus
     * error it may hold either: call again, or ql_panel_init) */
    e = cmd1(p, QL_DCS_MADCTL, madctl);
    if (e) return e;
    p->geo = geo;
    p->cfg.rotation = rotation;
    p->madctl = madctl;
    return QL_PANEL_OK;
}

static int addr(ql_panel *p, uint8_t c, uint32_t a, uint32_t b)
{
    uint8_t v[4];
    int e = cmd(p, c);
    if (e) return e;
    v[0] = (uint8_t)(a >> 8);
    v[1] = (uint8_t)(a & 0xFFu);
    v[2] = (uint8_t)(b >> 8);
    v[3] = (uint8_t)(b & 0xFFu);
    return data(p, v, 4u);
}

int ql_panel_window(ql_panel *p, int32_t x0, int32_t y0, int32_t x1, int32_t y1)
{
    int e;
    if (!p || !p->bus.write_cmd || !p->bus.write_data) return QL_PANEL_ERR_ARG;
    if (x0 < 0 || y0 < 0 || x0 > x1 || y0 > y1 || x1 >= (int32_t)p->geo.width ||
        y1 >= (int32_t)p->geo.height)
        return QL_PANEL_ERR_RANGE;
    e = addr(p, QL_DCS_CASET, (uint32_t)x0 + p->geo.off_x, (uint32_t)x1 + p->geo.off_x);
    if (!e) e = addr(p, QL_DCS_RASET, (uint32_t)y0 + p->geo.off_y, (uint32_t)y1 + p->geo.off_y);
    if (!e) e = cmd(p, QL_DCS_RAMWR);
    if (!e) p->rects += 1u;
    return e;
}

int ql_panel_write_pixels(ql_panel *p, const uint8_t *px, size_t n)
{
    int e;
    if (!p || !p->bus.write_data || (!px && n)) return QL_PANEL_ERR_ARG;
    e = data(p, px, n);
    if (!e) p->pixel_bytes += (uint32_t)n;
    return e;
}

int ql_panel_write_rect(ql_panel *p, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
                        const uint8_t *px)
{
    int e;
    if (!px) return QL_PANEL_ERR_ARG;
    e = ql_panel_window(p, x0, y0, x1, y1);
    if (e) return e;
    /* The window check bounds both factors by 320, so this cannot overflow. */
    return ql_panel_write_pixels(p, px, (size_t)(x1 - x0 + 1) * (size_t)(y1 - y0 + 1) * 2u);
}

void ql_panel_flush(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
                    const void *pixels)
{
    ql_panel *p = (ql_panel *)user;
    int e;
    if (!p) return;
    e = ql_panel_write_rect(p, x0, y0, x1, y1, (const uint8_t *)pixels);
    if (e && !p->err) p->err = e;
}

int ql_panel_backlight(ql_panel *p, int on)
{
    if (!p) return QL_PANEL_ERR_ARG;
    if (!p->bus.set_backlight) return QL_PANEL_OK;
    return p->bus.set_backlight(p->bus.user, on ? 1 : 0) ? QL_PANEL_ERR_BUS : QL_PANEL_OK;
}

int ql_panel_sleep(ql_panel *p)
{
    int first, e;
    if (!p || !p->bus.write_cmd || !p->bus.delay_ms) return QL_PANEL_ERR_ARG;
    first = ql_panel_backlight(p, 0);
    e = cmd(p, QL_DCS_DISPOFF);
    if (!first) first = e;
    e = cmd(p, QL_DCS_SLPIN);
    if (!first) first = e;
    wait(p, QL_PANEL_SLPIN_MS);
    p->on = 0u;
    return first;
}

uint32_t ql_panel_frame_bytes(const ql_panel *p, uint32_t band_lines, uint32_t *cmd_bytes,
                              uint32_t *param_bytes, uint32_t *pixel_bytes)
{
    uint32_t bands, c, a, px;
    if (!p || band_lines == 0u) return 0u;
    /* ceil(height / band_lines) without the wrap of height + band_lines - 1 */
    bands = (uint32_t)p->geo.height / band_lines + ((uint32_t)p->geo.height % band_lines != 0u ? 1u : 0u);
    c = bands * 3u;          /* CASET, RASET, RAMWR */
    a = bands * 8u;          /* two 4-byte address pairs */
    px = (uint32_t)p->geo.width * p->geo.height * 2u;
    if (cmd_bytes) *cmd_bytes = c;
    if (param_bytes) *param_bytes = a;
    if (pixel_bytes) *pixel_bytes = px;
    return c + a + px;
}

const char *ql_panel_strerror(int err)
{
    switch (err) {
    case QL_PANEL_OK: return "ok";
    case QL_PANEL_ERR_ARG: return "bad argument";
    case QL_PANEL_ERR_MODEL: return "unknown panel model";
    case QL_PANEL_ERR_ROTATION: return "rotation not in 0..3";
    case QL_PANEL_ERR_RANGE: return "rectangle outside the picture";
    case QL_PANEL_ERR_BUS: return "bus transfer failed";
    default: return "unknown error";
    }
}
