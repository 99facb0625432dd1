/*
 * qlight/panel.h - MIPI-DCS style driver for small SPI TFT controllers:
 * Sitronix ST7789 (240x240, 240x320 and 135x240 modules) and Ilitek ILI9341
 * (240x320).
 *
 * CONTRACT
 *
 * Bus.  The driver talks only through a ql_panel_bus: a struct of function
 *   pointers plus `void *user` (write command bytes with DC low, write data
 *   bytes with DC high, set the RESET pin level, switch the backlight, wait
 *   milliseconds).  It includes no OS header and keeps no global state; the
 *   ql_panel struct is the caller's.  Every byte with DC low is one DCS
 *   command; its parameters follow with DC high.
 * Glass.  "The glass" is the module seen in its native orientation (portrait
 *   for every supported module, the FPC at the bottom as the datasheets draw
 *   it), frame memory (0, 0) at its top-left for MADCTL = 0.  Both
 *   controllers hold 240 columns x 320 rows of frame memory; a module shows a
 *   window of it (see ql_panel_geometry).
 * Rotation.  Rotation r (0..3) shows the picture turned r x 90 degrees
 *   clockwise on the glass.  Rotation 0 is upright in the native orientation
 *   (MADCTL MY = MX = MV = 0).  Rotations 1 and 3 swap the picture's width
 *   and height.  Picture pixel (x, y) lands on glass pixel
 *     r = 0: (x, y)           r = 1: (W-1-y, x)
 *     r = 2: (W-1-x, H-1-y)   r = 3: (y, H-1-x)
 *   where W x H is the glass size.
 * Pixels.  RGB565, big-endian on the wire (high byte first), COLMOD 0x55.
 *   Rectangles are inclusive (x0..x1, y0..y1) in picture coordinates of the
 *   current rotation; pixel data is row after row, left to right.
 * Errors.  Setup and I/O return 0 or a negative ql_panel_err.  A rectangle
 *   outside the picture, or reversed, is refused with QL_PANEL_ERR_RANGE
 *   before anything is sent.  A bus callback that returns non-zero stops the
 *   call and gives QL_PANEL_ERR_BUS.
 *
 * ABI: the structs may grow at the end; initialise them with = {0}.
 */
#ifndef QLIGHT_PANEL_H
#define QLIGHT_PANEL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Error codes (0 is success). */
typedef enum {
    QL_PANEL_OK = 0,
    QL_PANEL_ERR_ARG = -1,      /* NULL panel/bus/config or a missing mandatory callback */
    QL_PANEL_ERR_MODEL = -2,    /* unknown ql_panel_model */
    QL_PANEL_ERR_ROTATION = -3, /* rotation not in 0..3 */
    QL_PANEL_ERR_RANGE = -4,    /* rectangle outside the picture or reversed */
    QL_PANEL_ERR_BUS = -5       /* a bus callback reported failure */
} ql_panel_err;

/* Supported modules.  0 is "none" and is refused by ql_panel_init. */
typedef enum {
    QL_PANEL_NONE = 0,
    QL_PANEL_ST7789_240X240 = 1,
    QL_PANEL_ST7789_240X320 = 2,
    QL_PANEL_ST7789_135X240 = 3,
    QL_PANEL_ILI9341_240X320 = 4
} ql_panel_model;
#define QL_PANEL_MODEL_COUNT 5

/* ql_panel_config.flags.  Zero gives the usual module: ST7789 modules are
 * IPS glass with an RGB filter and need INVON; ILI9341 modules are TN glass
 * with a BGR filter and run with INVOFF. */
#define QL_PANEL_FLIP_BGR 0x1u    /* use the other colour order (MADCTL bit 3) */
#define QL_PANEL_FLIP_INVERT 0x2u /* use the other inversion (INVON/INVOFF) */

/* DCS command bytes used by the driver (same values on both controllers). */
enum {
    QL_DCS_NOP = 0x00,
    QL_DCS_SWRESET = 0x01,
    QL_DCS_SLPIN = 0x10,
    QL_DCS_SLPOUT = 0x11,
    QL_DCS_NORON = 0x13,
    QL_DCS_INVOFF = 0x20,
    QL_DCS_INVON = 0x21,
    QL_DCS_DISPOFF = 0x28,
    QL_DCS_DISPON = 0x29,
    QL_DCS_CASET = 0x2A,
    QL_DCS_RASET = 0x2B,
    QL_DCS_RAMWR = 0x2C,
    QL_DCS_TEON = 0x35,
    QL_DCS_MADCTL = 0x36,
    QL_DCS_COLMOD = 0x3A
};

/* MADCTL bits (ST7789V and ILI9341 datasheets, "Memory Data Access Control"). */
#define QL_MADCTL_MY 0x80u  /* row address order */
#define QL_MADCTL_MX 0x40u  /* column address order */
#define QL_MADCTL_MV 0x20u  /* row/column exchange */
#define QL_MADCTL_ML 0x10u  /* vertical refresh order (not used) */
#define QL_MADCTL_BGR 0x08u /* BGR colour order */
#define QL_MADCTL_MH 0x04u  /* horizontal refresh order (not used) */

/* Delays of the init sequence, in ms (see ql_panel_init). */
#define QL_PANEL_RESET_LOW_MS 10u  /* datasheets: RESX low >= 10 us */
#define QL_PANEL_RESET_WAIT_MS 120u /* after RESX high: 120 ms before SLPOUT */
#define QL_PANEL_SWRESET_MS 120u   /* after SWRESET: >= 5 ms, 120 ms before SLPOUT */
#define QL_PANEL_SLPOUT_MS 120u    /* after SLPOUT: >= 5 ms, 120 ms before SLPIN */
#define QL_PANEL_SLPIN_MS 120u     /* after SLPIN: >= 5 ms; 120 ms before SLPOUT */
#define QL_PANEL_DISPON_MS 20u     /* after DISPON, before the backlight comes on */

/* The bus seam.  Return 0 on success, non-zero on failure.  write_cmd,
 * write_data and delay_ms are required; set_reset and set_backlight may be
 * NULL when the module's pin is not wired. */
typedef struct ql_panel_bus {
    /* DC low, then n bytes; each byte is one command. */
    int (*write_cmd)(void *user, const uint8_t *bytes, size_t n);
    /* DC high, then n bytes (parameters or pixel data). */
    int (*write_data)(void *user, const uint8_t *bytes, size_t n);
    /* Electrical level of RESX: 0 = low (held in reset), 1 = high (run). */
    int (*set_reset)(void *user, int level);
    /* Backlight: 1 = on, 0 = off (the port handles active-low wiring). */
    int (*set_backlight)(void *user, int on);
    /* Wait at least ms milliseconds. */
    void (*delay_ms)(void *user, uint32_t ms);
    void *user;
} ql_panel_bus;

typedef struct ql_panel_config {
    ql_panel_model model;
    uint32_t rotation; /* 0..3 */
    uint32_t flags;    /* QL_PANEL_FLIP_* */
} ql_panel_config;

/* Where a module's glass sits in frame memory, and the address offsets one
 * rotation needs.  All values in pixels. */
typedef struct ql_panel_geometry_info {
    uint16_t mem_w, mem_h;     /* frame memory: 240 x 320 on both controllers */
    uint16_t glass_w, glass_h; /* glass in native orientation */
    uint16_t glass_x, glass_y; /* frame-memory column/row of glass pixel (0, 0) */
    uint16_t width, height;    /* picture size at this rotation */
    uint16_t off_x, off_y;     /* added to picture x (CASET) and y (RASET) */
    uint8_t madctl;            /* MY/MX/MV for this rotation (no BGR bit) */
} ql_panel_geometry_info;

/* Driver state: the caller's memory, filled by ql_panel_init. */
typedef struct ql_panel {
    ql_panel_bus bus;
    ql_panel_config cfg;
    ql_panel_geometry_info geo;
    uint8_t madctl;          /* as sent, BGR bit included */
    uint8_t inverted;        /* 1 when INVON was sent */
    uint8_t on;              /* 1 after DISPON, 0 after ql_panel_sleep */
    uint8_t pad_;
    uint32_t cmd_bytes;      /* bytes sent with DC low since init */
    uint32_t data_bytes;     /* parameter and pixel bytes sent with DC high */
    uint32_t pixel_bytes;    /* of data_bytes, pixel bytes after RAMWR */
    uint32_t rects;          /* ql_panel_write_rect / ql_panel_window calls */
    int32_t err;             /* first error of ql_panel_flush (sticky), 0 if none */
} ql_panel;

/**
 * Geometry of a module at a rotation, from the datasheet addressing rules
 * (the derivation is in src/panel.c).
 * @param model     a ql_panel_model
 * @param rotation  0..3
 * @param out       filled on success (may not be NULL)
 * @return 0, QL_PANEL_ERR_MODEL, QL_PANEL_ERR_ROTATION or QL_PANEL_ERR_ARG.
 */
int ql_panel_geometry(ql_panel_model model, uint32_t rotation, ql_panel_geometry_info *out);

/**
 * Reset and initialise the panel, leaving it on with the picture at the
 * configured rotation (frame memory undefined: write it before turning the
 * backlight on, or accept garbage for one frame).  Sequence:
 *   RESX high, low for QL_PANEL_RESET_LOW_MS, high, wait 120 ms (only when
 *   set_reset is wired); SWRESET, 120 ms; SLPOUT, 120 ms; COLMOD 0x55;
 *   MADCTL; INVON or INVOFF; NORON; DISPON, 20 ms.
 * The backlight is switched off at the start and left off: call
 * ql_panel_backlight after the first frame.
 * @param p    the caller's panel struct (overwritten)
 * @param bus  the bus (copied into p)
 * @param cfg  model, rotation, flags (copied)
 * @return 0 or a negative ql_panel_err; on error p is unusable.
 */
int ql_panel_init(ql_panel *p, const ql_panel_bus *bus, const ql_panel_config *cfg);

/**
 * Change the rotation: sends MADCTL and recomputes the picture size and
 * offsets.  The frame memory is not rewritten.  On an error p keeps the
 * rotation, size and offsets it had (after QL_PANEL_ERR_BUS the controller
 * may hold either rotation: call again, or ql_panel_init).
 * @return 0, QL_PANEL_ERR_ROTATION, QL_PANEL_ERR_ARG or QL_PANEL_ERR_BUS.
 */
int ql_panel_set_rotation(ql_panel *p, uint32_t rotation);

/**
 * Open a write window: CASET (x0 + off_x .. x1 + off_x), RASET (y0 + off_y ..
 * y1 + off_y), RAMWR.  Follow with ql_panel_write_pixels.
 * @return 0, QL_PANEL_ERR_RANGE (nothing sent), QL_PANEL_ERR_ARG, QL_PANEL_ERR_BUS.
 */
int ql_panel_window(ql_panel *p, int32_t x0, int32_t y0, int32_t x1, int32_t y1);

/**
 * Send pixel bytes (RGB565 big-endian) into the open window, DC high.
 * @param px  n bytes; n should be even (the controller pairs bytes)
 * @return 0, QL_PANEL_ERR_ARG (NULL with n > 0) or QL_PANEL_ERR_BUS.
 */
int ql_panel_write_pixels(ql_panel *p, const uint8_t *px, size_t n);

/**
 * Window plus pixels: the per-band flush.  px holds
 * (x1 - x0 + 1) * (y1 - y0 + 1) RGB565 big-endian pixels, row after row.
 * @return 0, QL_PANEL_ERR_RANGE (nothing sent), QL_PANEL_ERR_ARG, QL_PANEL_ERR_BUS.
 */
int ql_panel_write_rect(ql_panel *p, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
                        const uint8_t *px);

/**
 * The per-band flush in the shape of ql_frame_flush_fn (qlight/frame.h):
 * user is a ql_panel, pixels RGB565 big-endian rows packed (stride
 * (x1 - x0 + 1) * 2).  It cannot return an error, so the first one is kept
 * in p->err (and later bands are still attempted).
 */
void ql_panel_flush(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
                    const void *pixels);

/**
 * Backlight on (1) or off (0).  Without a backlight callback this is a no-op
 * returning 0.
 * @return 0, QL_PANEL_ERR_ARG or QL_PANEL_ERR_BUS.
 */
int ql_panel_backlight(ql_panel *p, int on);

/**
 * Leave the panel in its stated off state: backlight off, DISPOFF, SLPIN,
 * wait 120 ms (so a following reset or SLPOUT is within the datasheet).
 * Every step is attempted even when an earlier one fails.
 * @return 0 or the first error.
 */
int ql_panel_sleep(ql_panel *p);

/**
 * Bytes on the wire for one full picture sent as bands of band_lines rows:
 * commands (DC low), parameters, pixel bytes.  Pure arithmetic, for
 * planning and benchmarks.
 * @return total bytes, 0 for band_lines == 0 or a NULL panel.
 */
uint32_t ql_panel_frame_bytes(const ql_panel *p, uint32_t band_lines, uint32_t *cmd_bytes,
                              uint32_t *param_bytes, uint32_t *pixel_bytes);

/** Datasheet SPI write clock limit in Hz (62.5 MHz ST7789, 10 MHz ILI9341); 0 if unknown. */
uint32_t ql_panel_max_write_hz(ql_panel_model model);

/** Short static name of a ql_panel_err ("ok", "bad argument", ...). */
const char *ql_panel_strerror(int err);

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_PANEL_H */
