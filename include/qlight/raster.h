/*
 * qlight/raster.h - pixel formats, bands and the scanline triangle rasterizer.
 *
 * CONTRACT
 *
 * Screen.  A W x H logical screen, 1 <= W, H <= QL_SCREEN_MAX.  x grows to
 *   the right, y grows DOWN.  Pixel (col, row) covers [col, col+1) x
 *   [row, row+1); its centre is (col + 1/2, row + 1/2).
 * Bands.  A ql_band is rows [y0, y0 + rows) of the screen with its own
 *   pixel (and optional depth) storage, owned by the caller.  Drawing into a
 *   band gives exactly the pixels that drawing the same calls into a full
 *   frame gives on those rows, bit for bit, in every format, shading mode
 *   and dither setting: nothing depends on where a band starts.
 * Vertices.  x and y are int32 in 1/16 pixel (QL_SUBPIXEL_BITS = 4); the
 *   exact domain is |x|, |y| < QL_RASTER_EXACT (2^26 subpixels, about 4 M
 *   pixels).  Triangles with a vertex outside it are first clipped against
 *   the square |x|, |y| <= 2^25 (their other edges stay exact); any int32
 *   input is accepted.
 * Fill rule.  Top-left: a pixel is drawn when its centre is inside the
 *   triangle, or on a left edge or a flat top edge; not when it is on a
 *   right edge or a flat bottom edge.  Edge positions are computed exactly
 *   (integer arithmetic, no rounding), from the edge's two end points only,
 *   so triangles that share an edge never both draw a pixel and never leave
 *   a gap along it: a closed mesh hits every covered pixel exactly once.
 *   A zero-area triangle draws nothing.
 * Winding.  Front-facing means counter-clockwise as seen on the screen,
 *   i.e. (x1-x0)(y2-y0) - (x2-x0)(y1-y0) < 0 in these y-down coordinates
 *   (counter-clockwise in y-up NDC, as OpenGL).  Culling is on request.
 * Depth.  16 bits, 0 = near, 65535 = far, interpolated affinely; a pixel
 *   passes when its depth is LESS than the stored value (which it then
 *   replaces).  Clear to 0xFFFF for a normal frame.
 * Interpolation.  Depth, Gouraud colours and Phong normals and positions
 *   are interpolated AFFINELY in screen space (not perspective-correct):
 *   each is a plane a(col, row) evaluated exactly in integers at the pixel
 *   centre, from gradients whose relative error is below 2^-14; a pixel's
 *   value depends only on the triangle and the pixel (never on the band or
 *   the span), which is what makes bands bit-identical to a full frame.
 *   Measured (tests/test_raster): Gouraud pixels within 1 level of
 *   round(L x the double-precision affine interpolant), >= 99.6% equal;
 *   Phong pixels within 1 level of ql_shade at the double affine normal and
 *   position.  Affine interpolation costs accuracy only where a triangle
 *   spans a large depth range on screen: tessellate where perspective
 *   matters.  Phong normals and positions are clamped to +-1024.0.
 * Colours.  ql_rgb channels are linear Q16.16 intensities; each is clamped
 *   to [0, 1] before packing (see "Packing" below).
 * Safety.  No function here writes outside [pixels, pixels + rows*stride)
 *   or [depth, depth + rows*W) of the band it is given, whatever the input:
 *   degenerate, sliver, off-screen or huge triangles, any int32 values,
 *   invalid bands (which draw nothing).  Work per triangle is bounded by the
 *   pixels it covers in the band plus the band's rows: off-band rows are
 *   never iterated.  Nothing can fail; there is no error return.
 * Arithmetic.  Integer only: no float, no 64-bit multiply, divide or
 *   variable shift (32-bit divisions are used at most per edge, never per
 *   pixel; the per-triangle reciprocal is formed by multiplications).
 *   On armv6-m (GCC, -O1..-O3, not -Os) the depth-tested Gouraud RGB565
 *   loop is Thumb-1 assembly, 20 instructions per drawn RGB565_BE pixel
 *   (same results as the C loop); QL_CONFIG_RASTER_ASM 0 (config.h) uses
 *   C everywhere (needed with -fno-omit-frame-pointer there).
 *
 * PACKING (every port and check agrees on these; I is a channel clamped to
 * [0, 65536]):
 *   8-bit:    round(255 I)      = (255 I + 32768) >> 16
 *   RGB565:   r5 = (31 I_r + 32768) >> 16, g6 = (63 I_g + 32768) >> 16,
 *             b5 = (31 I_b + 32768) >> 16, value r5 << 11 | g6 << 5 | b5
 *   GRAY8:    Y = floor((19595 I_r + 38470 I_g + 7471 I_b) / 65536) (exact),
 *             gray = round(255 Y) as 8-bit above
 *   RGB565 -> 8 bits by bit replication: r8 = r5 << 3 | r5 >> 2,
 *             g8 = g6 << 2 | g6 >> 4
 *   Dither (RGB565 and GRAY8 only, when band->dither): the rounding offset
 *   1/2 becomes (B[y & 3][x & 3] + 1/2) / 16 with the 4x4 Bayer matrix
 *     0  8  2 10 / 12  4 14  6 / 3 11  1  9 / 15  7 13  5
 *   keyed to SCREEN coordinates: e.g. r5 = (31 I + 4096 B + 2048) >> 16.
 *   Gamma (band->gamma != NULL): each I (Y for GRAY8) is replaced by the
 *   table's value first: QL_GAMMA_SIZE entries in Q1.15 (32768 = 1.0),
 *   entry i for I = i/256, linearly interpolated:
 *     g = (t[i] (256 - f) + t[i+1] f + 128) >> 8 (i = I >> 8, f = I & 255),
 *     I' = min(2 g, 65536).  ql_gamma_srgb is one such table (sRGB).
 *   Memory layout: RGB565 is a uint16_t per pixel in the CPU's byte order
 *   (2-byte aligned rows); RGB565_BE is two bytes per pixel, high byte first
 *   (what SPI panels take); RGB888 is three bytes R, G, B; GRAY8 one byte.
 *   Rows are `stride` bytes apart (0 = W * bytes per pixel).
 */
#ifndef QLIGHT_RASTER_H
#define QLIGHT_RASTER_H

#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>
#include <qlight/fix.h>
#include <qlight/vec.h>
#include <qlight/light.h>

#ifdef __cplusplus
extern "C" {
#endif

#define QL_SUBPIXEL_BITS 4
#define QL_SUBPIXEL      16          /* subpixels per pixel */
#define QL_SCREEN_MAX    32767       /* largest screen width / height */
#define QL_RASTER_EXACT  (1L << 26)  /* |x|, |y| below this: exact edges */
#define QL_GAMMA_SIZE    257
#define QL_DEPTH_FAR     0xFFFFu

/* Pixel formats. */
typedef enum {
    QL_FMT_RGB565 = 0,   /* uint16_t r5 g6 b5, native byte order */
    QL_FMT_RGB565_BE,    /* 2 bytes, high byte first (SPI panels) */
    QL_FMT_RGB888,       /* 3 bytes R, G, B */
    QL_FMT_GRAY8         /* 1 byte, luminance */
} ql_format;

/**
 * Bytes per pixel of a format.
 * @return 2, 2, 3 or 1; 0 for a value that is not a ql_format.
 */
unsigned ql_format_bytes(ql_format fmt);

/*
 * A band: rows [y0, y0 + rows) of a width x height screen.  Caller-owned;
 * set it up with ql_band_init or by hand (zero every field first).  Rows of
 * the band outside the screen are never written.  The band is invalid (and
 * every call draws nothing) when width or height is outside
 * [1, QL_SCREEN_MAX], rows < 0, pixels == NULL, the format is unknown or
 * stride is nonzero and below width * bytes per pixel.
 */
typedef struct {
    ql_format format;
    int32_t   width, height;   /* the screen */
    int32_t   y0, rows;        /* the band's first screen row and its row count */
    void     *pixels;          /* rows * stride bytes; row r is screen row y0 + r */
    size_t    stride;          /* bytes per pixel row; 0 means width * ql_format_bytes */
    uint16_t *depth;           /* rows * width values, or NULL: no depth buffer */
    bool      dither;          /* 4x4 ordered dither for RGB565(_BE) and GRAY8 */
    const uint16_t *gamma;     /* QL_GAMMA_SIZE entries (Q1.15), or NULL: linear */
} ql_band;

/* A linear-to-sRGB table for ql_band.gamma (exact to 1/32768 at the 257 knots). */
extern const uint16_t ql_gamma_srgb[QL_GAMMA_SIZE];

/**
 * Fill a band description (dither off, no gamma, stride = width * bpp).
 * @return 0 when the band is valid, -1 otherwise (the struct is filled anyway).
 */
int ql_band_init(ql_band *band, ql_format fmt, int32_t width, int32_t height,
                 int32_t y0, int32_t rows, void *pixels, uint16_t *depth);

/**
 * Clear the band's on-screen rows to one colour (packed with the band's
 * dither and gamma) and, if it has one, its depth buffer to `depth`.
 */
void ql_band_clear(const ql_band *band, ql_rgb color, uint16_t depth);

/**
 * The packed value of colour c at screen pixel (x, y) under the band's
 * format, dither and gamma: RGB565(_BE): r5 << 11 | g6 << 5 | b5 (the
 * logical value; byte order is applied when it is stored); RGB888:
 * r << 16 | g << 8 | b; GRAY8: 0..255.  Invalid format: 0.
 */
uint32_t ql_pack(const ql_band *band, ql_rgb c, int32_t x, int32_t y);

/** Write one pixel (screen coordinates) if it lies in the band; no depth. */
void ql_band_put(const ql_band *band, int32_t x, int32_t y, ql_rgb c);

/**
 * Fill screen rectangle [x0, x1) x [y0, y1), clipped to the band and the
 * screen, with colour c (dithered per pixel when the band dithers); no depth.
 * For 2D overlays drawn from a frame's render callback.
 */
void ql_band_fill_rect(const ql_band *band, int32_t x0, int32_t y0,
                       int32_t x1, int32_t y1, ql_rgb c);

/**
 * Read back a stored pixel as 8-bit R, G, B: RGB565 by bit replication
 * (r8 = r5 << 3 | r5 >> 2), GRAY8 as r = g = b.  px points at the pixel.
 */
void ql_pixel_rgb888(ql_format fmt, const void *px, uint8_t rgb[3]);

/** Address of screen pixel (x, y) in the band, or NULL if it is not in it. */
void *ql_band_pixel(const ql_band *band, int32_t x, int32_t y);

/* ------------------------------------------------------------ triangles */

typedef enum {
    QL_SHADE_FLAT = 0,   /* every pixel: state->flat_color */
    QL_SHADE_GOURAUD,    /* vertex colours, interpolated */
    QL_SHADE_PHONG       /* normals and positions interpolated, ql_shade per pixel */
} ql_shading;

/* A screen-space vertex. */
typedef struct {
    int32_t  x, y;       /* 1/16 pixel (see the contract) */
    uint16_t z;          /* depth, 0 = near */
    ql_rgb   color;      /* Gouraud: linear colour (clamped to [0, 1]) */
    ql_vec3  normal;     /* Phong: normal (any length; ql_shade normalizes) */
    ql_vec3  pos;        /* Phong: position in the scene's space */
} ql_raster_vertex;

typedef struct {
    ql_shading shading;
    bool       depth_test;    /* test and write the band's depth (if it has one) */
    bool       cull_back;     /* skip back-facing (clockwise on screen) triangles */
    ql_rgb     flat_color;    /* QL_SHADE_FLAT: the triangle's colour */
    const ql_scene    *scene;     /* QL_SHADE_PHONG (NULL: black) */
    const ql_material *material;  /* QL_SHADE_PHONG (NULL: black) */
    /* QL_SHADE_PHONG, optional: the prepared form of scene + material
     * (ql_shade_prepare); when set and usable, pixels are lit by the
     * prepared equation instead of ql_shade: incremental spans with
     * ql_shade_fast's arithmetic (Phong's R.V, at most four per-pixel
     * vectors: N, a local viewer, point lights), else ql_shade_fast per
     * pixel.  Within 1 level of ql_shade_fast at the pixel's affine normal
     * and position (tests/test_raster; light.h for ql_shade_fast's own). */
    const ql_shade_prep *prep;
} ql_raster_state;

/**
 * Rasterize one triangle into a band (see the contract for the fill rule,
 * winding, depth and interpolation).
 * @param band  target; an invalid band or NULL draws nothing
 * @param st    shading and tests; NULL draws nothing
 * @param v0,v1,v2  the vertices (NULL draws nothing)
 * @return the number of pixels the triangle covers in the band (before the
 *         depth test): the "covered pixels" of the speed figures
 * Accuracy (measured by tests/test_raster, see the contract): Gouraud
 * within 1 level of round(L x the exact affine interpolant) in every format
 * (the packed RGB565 loop drifts at most 1/4 level per 1024-pixel chunk
 * before it re-anchors); Phong normals and positions are carried with up to
 * 12 extra fraction bits (fewer when a component exceeds 16.0) and reach
 * ql_shade (or ql_shade_fast) rounded to Q16.
 */
uint32_t ql_raster_triangle(const ql_band *band, const ql_raster_state *st,
                            const ql_raster_vertex *v0, const ql_raster_vertex *v1,
                            const ql_raster_vertex *v2);

/**
 * The rows of the screen a triangle can touch: [*row0, *row1) (empty when
 * *row0 >= *row1), from its vertices' y only, clipped to [0, height).
 * Lets a draw call bin triangles to bands once per frame.
 */
void ql_raster_rows(const ql_raster_vertex *v0, const ql_raster_vertex *v1,
                    const ql_raster_vertex *v2, int32_t height,
                    int32_t *row0, int32_t *row1);

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_RASTER_H */
