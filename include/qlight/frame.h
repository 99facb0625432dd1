/*
 * qlight/frame.h - render a screen band by band and hand each band to a
 * display port.
 *
 * CONTRACT
 *
 * A W x H screen is cut into bands of `band_rows` rows (0 means
 * QL_FRAME_DEFAULT_ROWS; a value above H means one band); the last band may
 * be shorter.  ql_frame_render() walks them top to bottom; for each band it
 *   1. skips it entirely if the caller marked it clean (ql_frame_mark_clean),
 *   2. clears it: pixels to clear_color (packed with the band's dither and
 *      gamma), depth (if any) to QL_DEPTH_FAR,
 *   3. calls render(user, band): the caller draws meshes and any 2D overlay,
 *   4. if dirty tracking is on (bands != NULL): hashes the band's pixels
 *      and skips the flush when the hash equals the one last flushed,
 *   5. calls flush(user, 0, y0, W - 1, y1, pixels): inclusive screen
 *      rectangle, pixels in the band's format and byte order, rows packed
 *      (stride = W * bytes per pixel).
 * Double buffering (pixels[1] != NULL): band i renders into pixels[i & 1]
 *   while band i - 1 may still be in transfer.  The port calls
 *   ql_frame_flush_done() (from an interrupt if it likes) when a transfer
 *   has finished; before rendering into a buffer that is still in flight,
 *   and before ql_frame_render returns, the library waits, calling
 *   idle(user) (if set) in the loop.  With one buffer, flush must be
 *   complete when it returns and ql_frame_flush_done is not needed.
 * Dirty tracking keeps a 32-bit hash per band: a band whose pixels changed
 *   but hash the same (probability about 2^-32 per band) is not resent;
 *   ql_frame_invalidate() forces the next frame to send everything.
 * Memory: all caller-owned (the config, the band buffers, the per-band
 *   state array).  Pixel buffers: band_rows * W * bytes per pixel each,
 *   4-byte aligned; depth: band_rows * W uint16_t, one buffer is enough.
 */
#ifndef QLIGHT_FRAME_H
#define QLIGHT_FRAME_H

#include <stdint.h>
#include <stdbool.h>
#include <qlight/raster.h>

#ifdef __cplusplus
extern "C" {
#endif

#define QL_FRAME_DEFAULT_ROWS 16

/* Bands a screen of height h (>= 1) has at band_rows rows (0 = default;
 * any value above h means one band; no overflow for any int32 band_rows). */
#define QL__FRAME_ROWS(band_rows) ((band_rows) > 0 ? (band_rows) : QL_FRAME_DEFAULT_ROWS)
#define QL_FRAME_BAND_COUNT(h, band_rows)                                      \
    (QL__FRAME_ROWS(band_rows) >= (h) ? 1                                     \
                                      : ((h) - 1) / QL__FRAME_ROWS(band_rows) + 1)

/* Per-band state, one per band, caller-owned (zero-initialise). */
typedef struct {
    uint32_t hash;      /* hash of the pixels last flushed */
    uint8_t  flags;     /* internal: hash valid, marked clean */
} ql_frame_band;

typedef void (*ql_frame_render_fn)(void *user, const ql_band *band);
typedef void (*ql_frame_flush_fn)(void *user, int32_t x0, int32_t y0,
                                  int32_t x1, int32_t y1, const void *pixels);
typedef void (*ql_frame_idle_fn)(void *user);

typedef struct {
    ql_format format;
    int32_t   width, height;   /* the logical (rotated) screen */
    int32_t   band_rows;       /* 0: QL_FRAME_DEFAULT_ROWS */
    void     *pixels[2];       /* band buffers; pixels[1] NULL: single buffer */
    uint16_t *depth;           /* band_rows * width, or NULL: no depth buffer */
    bool      dither;
    const uint16_t *gamma;
    ql_rgb    clear_color;
    ql_frame_band *bands;      /* band_count entries, or NULL: no dirty tracking */
    ql_frame_render_fn render; /* may be NULL (cleared bands only) */
    ql_frame_flush_fn  flush;  /* may be NULL (render only) */
    ql_frame_idle_fn   idle;   /* may be NULL */
    void     *user;
} ql_frame_config;

/* Figures of the last ql_frame_render call. */
typedef struct {
    int32_t bands;        /* bands of the screen */
    int32_t rendered;     /* bands cleared and rendered */
    int32_t flushed;      /* bands sent */
    int32_t unchanged;    /* bands rendered but not sent (hash equal) */
    int32_t skipped;      /* bands marked clean, not rendered */
} ql_frame_stats;

/* The frame: configuration plus the little state the walk needs (each
 * counter is written by one side only, so flush_done may run in an ISR). */
typedef struct {
    ql_frame_config cfg;
    ql_frame_stats  stats;
    uint32_t started;             /* transfers handed to flush */
    volatile uint32_t done;       /* transfers reported by ql_frame_flush_done */
    int32_t  rows;                /* effective band height */
    int32_t  count;               /* bands */
    unsigned cur;                 /* buffer the next band renders into */
    bool     ok;                  /* ql_frame_init accepted the config */
} ql_frame;

/**
 * Set up a frame (copies cfg).
 * @return 0 when usable; -1 for a bad size, format, band_rows < 0 or no
 *         pixel buffer (the frame then renders nothing).
 */
int ql_frame_init(ql_frame *f, const ql_frame_config *cfg);

/** Number of bands of the frame's screen (0 for an unusable frame). */
int32_t ql_frame_band_count(const ql_frame *f);

/**
 * Render one frame band by band (see the contract).
 * @return 0, or -1 if the frame is not usable.
 */
int ql_frame_render(ql_frame *f);

/**
 * Mark the bands covering screen rows [y0, y1) clean: the next
 * ql_frame_render neither renders nor sends them (the panel keeps what it
 * shows).  Needs dirty tracking (bands != NULL); otherwise does nothing.
 * The mark lasts one frame.
 */
void ql_frame_mark_clean(ql_frame *f, int32_t y0, int32_t y1);

/** Forget every band's hash: the next frame sends every band. */
void ql_frame_invalidate(ql_frame *f);

/** A transfer handed to flush has finished (double buffering). */
void ql_frame_flush_done(ql_frame *f);

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_FRAME_H */
