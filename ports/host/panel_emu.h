/*
 * ports/host/panel_emu.h - an emulator of an ST7789 / ILI9341 module,
 * decoding the byte stream of a 4-wire SPI bus (each byte with DC low is a
 * command, bytes with DC high are its parameters or pixel data) into frame
 * memory and the glass.
 *
 * It is written from the datasheets' description, not from src/panel.c:
 *   - frame memory is 240 columns x 320 rows of RGB565 (COLMOD 0x55 needed to
 *     decode 16-bit pixels; after reset COLMOD is 0x66 and pixel data is an
 *     error here);
 *   - CASET / RASET (4 bytes each: start high, start low, end high, end low,
 *     inclusive) set the column and row counter ranges; RAMWR restarts the
 *     counters at (start column, start row); pixels advance the column
 *     counter, wrapping to the next row at the end column;
 *   - MADCTL: MV exchanges rows and columns (the column counter addresses
 *     physical rows), then MX mirrors physical columns (239 - c) and MY
 *     physical rows (319 - r); bit 3 selects BGR order;
 *   - the module shows a window of frame memory on its glass (native
 *     orientation), with an RGB or BGR colour filter, and IPS modules show
 *     inverted colours unless INVON is set;
 *   - timing: after RESX goes high, SWRESET or SLPOUT, 5 ms before the next
 *     command; SLPOUT no sooner than 120 ms after a reset; SLPIN no sooner
 *     than 120 ms after SLPOUT.  Breaking a rule counts a violation.
 * Frame memory is undefined after a reset: every glass pixel not written
 * since the last reset is reported as such.
 */
#ifndef QL_PANEL_EMU_H
#define QL_PANEL_EMU_H

#include <stddef.h>
#include <stdint.h>
#include <qlight/panel.h>

#define QLE_MEM_W 240
#define QLE_MEM_H 320
#define QLE_MAX_EVENTS 1024

/* A module: where its glass sits in frame memory and what it is made of. */
typedef struct qle_module {
    const char *name;
    int glass_x, glass_y, glass_w, glass_h;
    int bgr_filter; /* 1: the glass has a BGR colour filter */
    int ips;        /* 1: IPS glass, shows inverted colours without INVON */
} qle_module;

/* What happened on the bus, in order (the first QLE_MAX_EVENTS). */
enum { QLE_EV_CMD = 1, QLE_EV_RESET = 2, QLE_EV_BACKLIGHT = 3 };
typedef struct qle_event {
    uint32_t t_ms;     /* emulated clock: sum of delays so far */
    uint8_t kind;      /* QLE_EV_* */
    uint8_t value;     /* command byte, or the pin level */
    uint8_t nparam;    /* parameter bytes that followed (up to 4 kept) */
    uint8_t param[4];
} qle_event;

typedef struct qle_panel {
    const qle_module *mod;
    uint32_t clock_ms;
    /* pins */
    int resx, backlight;
    /* controller registers */
    uint8_t madctl, colmod, sleeping, display_on, inverted;
    uint16_t xs, xe, ys, ye;   /* counter ranges */
    uint16_t c, r;             /* counters */
    uint8_t cur;               /* command whose parameters are arriving */
    uint8_t nparam;
    uint8_t param[4];
    int have_half;             /* first byte of a pixel received */
    uint8_t half;
    int window_full;           /* RAMWR filled the window once */
    /* timing */
    int64_t t_ready;           /* no command before this time */
    int64_t t_slpout_ok;       /* no SLPOUT before this time */
    int64_t t_slpin_ok;        /* no SLPIN before this time */
    /* memory */
    uint16_t mem[QLE_MEM_H][QLE_MEM_W];
    uint8_t written[QLE_MEM_H][QLE_MEM_W];
    /* accounting */
    qle_event ev[QLE_MAX_EVENTS];
    unsigned nev, ev_dropped;
    unsigned violations;       /* timing and protocol errors */
    char first_violation[160];
    unsigned long overruns;    /* pixels past the end of a window */
    unsigned long outside;     /* pixels addressed outside frame memory */
    unsigned long pixels;      /* pixels stored */
    unsigned long cmd_bytes, data_bytes;
} qle_panel;

/* The modules of ql_panel_model, described independently of the driver
 * (indexed by ql_panel_model; entry 0 is NULL). */
const qle_module *qle_module_for(ql_panel_model model);

/* Power-on state (as after a hardware reset). */
void qle_init(qle_panel *e, const qle_module *mod);

/* Bus input. */
void qle_cmd(qle_panel *e, const uint8_t *b, size_t n);
void qle_data(qle_panel *e, const uint8_t *b, size_t n);
void qle_reset_pin(qle_panel *e, int level);
void qle_backlight_pin(qle_panel *e, int on);
void qle_delay(qle_panel *e, uint32_t ms);

/* A ql_panel_bus that feeds this emulator (user = e). */
ql_panel_bus qle_bus(qle_panel *e);

/* What glass pixel (gx, gy) shows as RGB565 (colour filter and inversion
 * applied); returns 0 when it was never written since reset (then *rgb is
 * 0), 1 otherwise.  The display being off or asleep is not considered:
 * check e->display_on and e->sleeping. */
int qle_glass(const qle_panel *e, int gx, int gy, uint16_t *rgb);

/* Count of glass pixels not written since reset. */
unsigned long qle_unwritten(const qle_panel *e);

/* Write the glass as a binary PPM (P6): unwritten pixels as a magenta/black
 * checker, everything black when the display is off or asleep.
 * Returns 0 or -1 (errno set). */
int qle_write_ppm(const qle_panel *e, const char *path);

#endif /* QL_PANEL_EMU_H */
