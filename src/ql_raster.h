/*
 * src/ql_raster.h - what pack.c, raster.c and frame.c share.  Not installed.
 */
#ifndef QL_RASTER_INTERNAL_H
#define QL_RASTER_INTERNAL_H

#include <stdint.h>
#include <stdbool.h>
#include <stddef.h>
#include <qlight/raster.h>
#include "ql_internal.h"

/* A validated band: the on-screen rows [r0, r1) (screen rows) it may write. */
typedef struct {
    uint8_t  *pix;        /* screen row y is at pix + (y - y0) * stride */
    size_t    stride;
    uint16_t *depth;      /* screen row y at depth + (y - y0) * w, or NULL */
    int32_t   w, h, y0, r0, r1;
    ql_format fmt;
    unsigned  bpp;
    bool      dither;
    const uint16_t *gamma;
    /* Set-ups carried between bands (draw.c with ql_draw_set_carry): the
     * buffer this band reads and writes, or NULL; cid the number of the
     * triangle being drawn whose set-up may be kept (QL__NOCARRY: none). */
    uint32_t *cy;
    uint32_t  cid;
    uint32_t  cvi[2];     /* its vertex indices: a | b << 16, d */
} ql__bandv;

#define QL__NOCARRY 0xFFFFFFFFu

/* False for an invalid band (then r0 == r1); a valid band may still have
 * no on-screen rows (r0 == r1). */
bool ql__band_view(const ql_band *b, ql__bandv *v);

/*
 * ql_raster_triangle on a band already validated by ql__band_view: the
 * same pixels and return value as ql_raster_triangle(band, st, ...) for
 * the band v was made from (0 when v has no on-screen rows).  For draw
 * calls that rasterize many triangles into one band: validate the band
 * once, then call this per triangle.  st and the vertices must not be NULL.
 */
uint32_t ql__raster_tri_view(const ql__bandv *v, const ql_raster_state *st,
                             const ql_raster_vertex *v0, const ql_raster_vertex *v1,
                             const ql_raster_vertex *v2);

/*
 * ql__raster_tri_view for the draw call's triangles, which lie inside the
 * guard band: below 2^25 subpixels (|x|, |y| <= QL_DRAW_GUARD w in clip
 * space; draw.c clamps a clipped vertex there), so it leaves out the
 * clipping of huge triangles and its stack.  The same pixels as
 * ql__raster_tri_view for every triangle with coordinates below 2^26; one
 * beyond is not drawn (0).
 */
uint32_t ql__raster_tri_guard(const ql__bandv *v, const ql_raster_state *st,
                              const ql_raster_vertex *v0, const ql_raster_vertex *v1,
                              const ql_raster_vertex *v2);

/*
 * Carried set-ups (raster.c).  A carry buffer is uint32_t words: a header,
 * then two halves; each band reads the set-ups the band above it stored
 * in one half (in triangle order) and stores, in the other, those of its
 * triangles that go on below it.  ql__carry_init: a new frame (false when
 * the buffer is too small).  ql__carry_band: at the start of a band with
 * view v, from the owner (the draw context) and the buffer's size; returns
 * the buffer to put in v->cy, or NULL.  ql__carry_draw: triangle v->cid
 * (vertex indices v->cvi) from its carried set-up when the band above
 * stored it (*px its pixels, as ql__raster_tri_view would count them);
 * false: draw it afresh (with v->cid set, ql__raster_tri_view then keeps
 * its set-up when it goes on below the band).
 */
#define QL__CARRY_HDR 18u
/* header words (OWNER and GAMMA: two words each, a pointer's halves) */
enum {
    QL__H_MAGIC, QL__H_OWNER, QL__H_COUNT = QL__H_OWNER + 2, QL__H_NEXT, QL__H_KEY, QL__H_W,
    QL__H_GAMMA, QL__H_HALF = QL__H_GAMMA + 2, QL__H_RDH, QL__H_RD, QL__H_RDEND, QL__H_WR,
    QL__H_CONT, QL__H_REUSED, QL__H_STORED, QL__H_DROPPED
};
bool ql__carry_init(uint32_t *words, uint32_t count, const void *owner);

/* Test hook: the lerp mode (0 none, 1 every vector but N, 2 all: the
 * prepared Phong spans' interpolated unit vectors) the set-up gives the
 * triangle a, b, c, or -1 when the incremental spans do not serve it. */
int ql__pinc_mode(const ql_raster_state *st, const ql_raster_vertex *a, const ql_raster_vertex *b,
                  const ql_raster_vertex *c);
uint32_t *ql__carry_band(uint32_t *words, uint32_t count, const void *owner, const ql__bandv *v,
                         unsigned shading);
bool ql__carry_draw(const ql__bandv *v, const ql_raster_state *st, uint32_t *px);
void ql__carry_figures(const uint32_t *words, uint32_t count, const void *owner, uint32_t out[3]);

/* Whether ql__carry_draw may find triangle id: the next stored set-up is
 * that of id or of one before it (entries come in triangle order). */
QL_INLINE bool ql__carry_maybe(const uint32_t *h, uint32_t id)
{
    uint32_t rd = h[QL__H_RD];
    return rd < h[QL__H_RDEND] && h[QL__CARRY_HDR + h[QL__H_RDH] * h[QL__H_HALF] + rd] <= id;
}

/*
 * floor((2^32 - 1) / d) for d in [2^15, 2^16), exact, with 32-bit products
 * only (no division: a call of about 120 instructions on Cortex-M0).
 * u ~ 2^31 / d from the linear estimate 2^15 (48 - 32 D) / 17, D = d / 2^16,
 * two Newton steps u += u (2^31 - d u) / 2^31 (each d u < 2^32, error
 * terms truncated), then q = 2 u corrected against its remainder (at most
 * three steps; tests/test_raster checks every d).
 */
QL_INLINE uint32_t ql__recip16(uint32_t d)
{
    uint32_t u = 92521u - ((d * 61681u) >> 16), p, q, r;
    int i;
    for (i = 0; i < 2; i++) {
        p = d * u;
        if (p <= 0x80000000u)
            u += (u * ((0x80000000u - p) >> 12)) >> 19;
        else
            u -= (u * ((p - 0x80000000u) >> 12)) >> 19;
    }
    q = 2u * u;
    r = 0xFFFFFFFFu - q * d;          /* true remainder modulo 2^32 */
    while (r >> 31) {                 /* q too big */
        q--;
        r += d;
    }
    while (r >= d) {
        q++;
        r -= d;
    }
    return q;
}

/* 4x4 Bayer matrix, index (y & 3) * 4 + (x & 3). */
extern const uint8_t ql__bayer[16];

#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__) && \
    __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#define QL__LITTLE_ENDIAN 1
#else
#define QL__LITTLE_ENDIAN 0
#endif

/* Channel clamped to [0, 65536]. */
QL_INLINE uint32_t ql__chan(ql_fix c)
{
    return c <= 0 ? 0u : c >= QL_FIX_ONE ? (uint32_t)QL_FIX_ONE : (uint32_t)c;
}

/* Gamma table lookup: I in [0, 65536] -> I' in [0, 65536]. */
QL_INLINE uint32_t ql__gamma(const uint16_t *t, uint32_t i)
{
    uint32_t k = i >> 8, f = i & 255u, g;
    if (k >= 256u)
        g = t[256];
    else
        g = (t[k] * (256u - f) + t[k + 1] * f + 128u) >> 8;
    g <<= 1;
    return g > 65536u ? 65536u : g;
}

/* Exact floor((19595 R + 38470 G + 7471 B) / 65536) for channels in [0, 65536]. */
QL_INLINE uint32_t ql__luma(uint32_t r, uint32_t g, uint32_t b)
{
    uint32_t lo = 19595u * (r & 0xFFFFu) + 38470u * (g & 0xFFFFu) + 7471u * (b & 0xFFFFu);
    return (lo >> 16) + 19595u * (r >> 16) + 38470u * (g >> 16) + 7471u * (b >> 16);
}

/* Level of I in [0, 65536] at L levels with rounding offset off (32768, or
 * 4096 B + 2048 when dithering): (L I + off) >> 16, never above L. */
QL_INLINE uint32_t ql__quant(uint32_t i, uint32_t levels, uint32_t off)
{
    return (levels * i + off) >> 16;
}

/* Packed value of c at screen (x, y) for a validated band. */
uint32_t ql__pack(const ql__bandv *v, ql_rgb c, int32_t x, int32_t y);

/* Store a packed value at column x of a row (rowp = start of the row). */
QL_INLINE void ql__store(ql_format fmt, uint8_t *rowp, int32_t x, uint32_t px)
{
    switch (fmt) {
    case QL_FMT_RGB565: {
        uint16_t *p = (uint16_t *)(void *)rowp;
        p[x] = (uint16_t)px;
        break;
    }
    case QL_FMT_RGB565_BE:
        rowp[2 * x] = (uint8_t)(px >> 8);
        rowp[2 * x + 1] = (uint8_t)px;
        break;
    case QL_FMT_RGB888:
        rowp[3 * x] = (uint8_t)(px >> 16);
        rowp[3 * x + 1] = (uint8_t)(px >> 8);
        rowp[3 * x + 2] = (uint8_t)px;
        break;
    default:
        rowp[x] = (uint8_t)px;
        break;
    }
}

#endif /* QL_RASTER_INTERNAL_H */
