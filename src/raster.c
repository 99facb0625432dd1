/*
 * src/raster.c - the scanline triangle rasterizer.
 *
 * Edges.  Pixel column c of row r is inside a left edge when its centre
 * 16c + 8 >= X(r) and inside a right edge when 16c + 8 < X(r), X(r) the
 * exact crossing of the edge with the row's centre line (subpixels).  Both
 * tests reduce to one boundary F(r) = ceil((X(r) - 8) / 16), so the span is
 * [F_left, F_right) and an edge shared by two triangles gives both the same
 * F (it depends only on the edge's end points, ordered top to bottom).
 * F is kept exactly as an integer and a remainder over 16 dy and stepped per
 * row with additions only; the one division per edge is 32-bit.
 *
 * Attributes.  Each is an affine function a(col, row) = A + (col - c0) gx +
 * (row - r0) gy evaluated in uint32 (wrapping) arithmetic, with integer
 * gradients per pixel: the value at a pixel depends only on the triangle and
 * the pixel, never on the band or on where a span or chunk starts, so bands
 * are bit-identical to a full frame.  Gradients come from one reciprocal of
 * the triangle's doubled area (relative error below 2^-14), so the error at
 * a pixel is below 2^-14 of the attribute's range over the triangle plus
 * half an LSB per pixel of distance from the anchor vertex.  Attributes are
 * scaled so that range is at most 2^24 - 2^28 LSB with margins the span
 * loops rely on (see "safe" below).
 */
#include <qlight/raster.h>
#include <qlight/light.h>
#include "ql_raster.h"
#include "ql_shade.h"

#define QL__EXACT   (1L << 26)            /* |x|, |y| below: exact path */
#define QL__CLIPLIM (1L << 25)            /* bigger triangles are clipped to this */
#define QL__SAFE    (2048L * QL_SUBPIXEL) /* bbox extent for the unclamped loops */
#define QL__CHUNK   1024                  /* packed RGB565 spans re-anchor this often */

/* Specialised row walkers (the lean Gouraud and flat walks, Phong's spans
 * for one and two point lights) cost flash; -Os builds keep the general
 * ones, which draw the same pixels. */
#if defined(__OPTIMIZE_SIZE__)
#define QL__SPECIALISE 0
#else
#define QL__SPECIALISE 1
#endif

/* Span bodies are inlined into one row walker per kind (see ql__walk_rows),
 * so a row costs no call and the triangle's state stays in registers. */
#define QL__SPAN QL_INLINE void
#if defined(__GNUC__)
#define QL__NOINLINE __attribute__((noinline))
#define QL__ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define QL__NOINLINE
#define QL__ALWAYS_INLINE static inline
#endif

/* floor(a / 2^s), 0 <= s <= 31, without shifting a negative value: ~a is
 * not negative when a is, and ~(~a >> s) = floor(a / 2^s).  GCC and clang
 * make it one arithmetic shift (asrs, sar, sra) on every target here. */
QL_INLINE int32_t ql__sar(int32_t a, unsigned s)
{
    return a < 0 ? ~(~a >> s) : a >> s;
}
QL_INLINE int32_t ql__fl16(int32_t a) { return ql__sar(a, 4); }

/* Exact a * b for |a| * |b| < 2^63. */
QL_INLINE int64_t ql__smul64(int32_t a, int32_t b)
{
    uint64_t m = ql__umul64(ql__uabs(a), ql__uabs(b));
    return ((a < 0) != (b < 0)) ? -(int64_t)m : (int64_t)m;
}

/* floor(n / d), n < d * 2^32, remainder in *rem: restoring division. */
static uint32_t ql__udiv64(uint64_t n, uint32_t d, uint32_t *rem)
{
    uint32_t hi = (uint32_t)(n >> 32), lo = (uint32_t)n, q = 0;
    int i;
    for (i = 0; i < 32; i++) {
        uint32_t top = hi >> 31;
        hi = (hi << 1) | (lo >> 31);
        lo <<= 1;
        q <<= 1;
        if (top || hi >= d) {
            hi -= d;
            q |= 1u;
        }
    }
    *rem = hi;
    return q;
}

/* ------------------------------------------------------------------ edges */

typedef struct {
    int32_t f;   /* boundary column F of the current row */
    int32_t r;   /* F * d - N, in [0, d) */
    int32_t s;   /* floor(dx / dy): whole columns per row */
    int32_t t;   /* 16 (dx - s dy): remainder step */
    int32_t d;   /* 16 dy */
} ql__edge;

/* Edge from (xt, yt) down to (xb, yb), yt < yb, set up at row `row` whose
 * centre 16 row + 8 lies in [yt, yb).  All values below 2^26 in magnitude. */
/* floor(n / d) and n mod d when n < 16 d (d < 2^27): four restoring
 * steps, cheaper than a division on cores without one and on x86 alike. */
QL_INLINE uint32_t ql__div16(uint32_t n, uint32_t d, uint32_t *rem)
{
    uint32_t q = 0;
    if (n >= d << 3) { n -= d << 3; q += 8; }
    if (n >= d << 2) { n -= d << 2; q += 4; }
    if (n >= d << 1) { n -= d << 1; q += 2; }
    if (n >= d) { n -= d; q += 1; }
    *rem = n;
    return q;
}

static void ql__edge_init(ql__edge *e, int32_t xt, int32_t yt, int32_t xb, int32_t yb,
                          int32_t row)
{
    int32_t dy = yb - yt, dx = xb - xt;
    int32_t k = 16 * row + 8 - yt;             /* [0, dy) */
    int32_t s, m, b, f;
    uint32_t j, rem, adx = ql__uabs(dx);
    /* s = floor(dx / dy), m = dx - s dy in [0, dy) */
    if (adx < 16u * (uint32_t)dy) {
        uint32_t q = ql__div16(adx, (uint32_t)dy, &rem);
        if (dx >= 0 || rem == 0) {
            s = dx >= 0 ? (int32_t)q : -(int32_t)q;
            m = (int32_t)rem;
        } else {
            s = -(int32_t)q - 1;
            m = dy - (int32_t)rem;
        }
    } else {
        s = dx / dy;
        if (dx % dy < 0)
            s--;
        m = dx - s * dy;
    }
    if (k < 16) {
        /* The edge starts on this row or the one before: k m < 16 dy. */
        j = ql__div16((uint32_t)(k * m), (uint32_t)dy, &rem);
    } else if ((((uint32_t)k | (uint32_t)m) >> 16) == 0) {
        uint32_t km = (uint32_t)k * (uint32_t)m;
        j = km / (uint32_t)dy;
        rem = km - j * (uint32_t)dy;
    } else {
        j = ql__udiv64(ql__umul64((uint32_t)k, (uint32_t)m), (uint32_t)dy, &rem);
    }
    /* N = (xt - 8) dy + k dx = b dy + rem, crossing - 8 = (b + rem/dy) / 16 */
    b = xt - 8 + k * s + (int32_t)j;
    f = ql__fl16(b);
    if (rem == 0) {
        if (b - 16 * f)
            f++;
        e->r = (16 * f - b) * dy;
    } else {
        f++;
        e->r = (16 * f - b) * dy - (int32_t)rem;
    }
    e->f = f;
    e->s = s;
    e->t = 16 * m;
    e->d = 16 * dy;
}

QL_INLINE void ql__edge_step(ql__edge *e)
{
    e->r -= e->t;
    e->f += e->s;
    if (e->r < 0) {
        e->r += e->d;
        e->f++;
    }
}

/* First row whose centre is at or below y (subpixels): ceil((y - 8) / 16). */
QL_INLINE int32_t ql__rowc(int32_t y) { return ql__fl16(y + 7); }

/* ------------------------------------------------------------- attributes */

typedef struct {
    int32_t  dx1, dy1, dx2, dy2;   /* v1 - v0, v2 - v0 of the sorted vertices */
    uint32_t inv;                  /* ~2^63 / m, |o| = m 2^e, m in [2^31, 2^32) */
    int32_t  e;
    bool     oneg;                 /* o < 0 */
    bool     small;                /* all of dx1..dy2 below 2^12: the fast setup */
    uint32_t lim;                  /* small: |d| < lim keeps |d dx|, |d dy| < 2^30 */
    unsigned rsh;                  /* small: 27 + g->e when in [1, 31], else 0 */
    uint32_t il;                   /* inv = (2^16 + il) 2^15, il in [1, 2^16) */
    int32_t  c0, r0, ox, oy;       /* anchor pixel; its centre minus v0 (subpixels) */
} ql__geom;

/*
 * A plane is kept as its value at pixel (0, 0) modulo 2^32 (the anchor
 * value minus c0 gx + r0 gy): a(col, row) = a + col gx + row gy, the same
 * value modulo 2^32 as from the anchor, so row and span starts can be
 * stepped incrementally without changing a bit.
 */
typedef struct {
    uint32_t a;                    /* value at pixel (0, 0), modulo 2^32 */
    uint32_t gx, gy;               /* per pixel, modulo 2^32 */
    uint32_t gx5;                  /* round(gx / 32) modulo 2^32 (packed RGB565) */
} ql__plane;

/* |x| = m 2^e with m in [2^31, 2^32) (truncated); x != 0. */
static uint32_t ql__norm64(uint64_t x, int32_t *e)
{
    uint32_t hi = (uint32_t)(x >> 32), lo = (uint32_t)x;
    unsigned s;
    if (hi) {
        s = ql__clz32(hi);
        *e = 32 - (int32_t)s;
        return s ? (hi << s) | (lo >> (32u - s)) : hi;
    }
    s = ql__clz32(lo);
    *e = -(int32_t)s;
    return lo << s;
}

/*
 * 16 num / o per pixel, rounded, as a 64-bit value (only its low bits are
 * used: every attribute value is computed modulo 2^32 and is in range where
 * it is used, so a gradient may be far beyond int32 on a thin sliver).
 * False if it reaches 2^62 (a sliver thinner than 2^-36 pixel).
 */
static bool ql__grad(const ql__geom *g, int64_t num, int64_t *out)
{
    uint64_t mag, q;
    uint32_t m, hi;
    int32_t e, sh;
    *out = 0;
    if (num == 0)
        return true;
    mag = num < 0 ? 0u - (uint64_t)num : (uint64_t)num;
    m = ql__norm64(mag, &e);
    hi = ql__umulhi(m, g->inv);            /* (m / m_o) 2^31, in (2^30, 2^32) */
    sh = e - g->e - 27;                    /* result = hi 2^sh */
    if (sh > 29)
        return false;
    if (sh <= -33)
        return true;
    if (sh >= 0)
        q = (sh ? (uint64_t)(hi >> (32 - sh)) << 32 : 0u) | (uint32_t)(hi << sh);
    else
        q = ((hi >> (unsigned)(-sh - 1)) + 1u) >> 1;
    *out = ((num < 0) != g->oneg) ? -(int64_t)q : (int64_t)q;
    return true;
}

/* round(G o / 16) modulo 2^32 for |o| <= 8, |G| < 2^62. */
static uint32_t ql__goff(int64_t G, int32_t o)
{
    uint64_t mg = G < 0 ? 0u - (uint64_t)G : (uint64_t)G;
    uint32_t mo = ql__uabs(o);
    uint64_t p = ql__umul64((uint32_t)mg, mo) + ((uint64_t)((uint32_t)(mg >> 32) * mo) << 32);
    bool neg = (G < 0) != (o < 0);
    uint64_t sp = neg ? 0u - p : p;        /* G o modulo 2^64 */
    return (uint32_t)((sp + 8u) >> 4);     /* floor((G o + 8) / 16) modulo 2^32 */
}

/* Plane through values a0, a1, a2 (|a| < 2^28) at the sorted vertices.  A
 * gradient too steep to represent even so makes the attribute constant. */
static void ql__plane_init(ql__plane *p, const ql__geom *g, int32_t a0, int32_t a1, int32_t a2)
{
    int32_t d1 = a1 - a0, d2 = a2 - a0;
    int64_t nx = ql__smul64(d1, g->dy2) - ql__smul64(d2, g->dy1);
    int64_t ny = ql__smul64(d2, g->dx1) - ql__smul64(d1, g->dx2);
    int64_t gx, gy;
    if (!ql__grad(g, nx, &gx) || !ql__grad(g, ny, &gy)) {
        p->gx = p->gy = p->gx5 = 0;
        p->a = (uint32_t)a0;
        return;
    }
    p->gx = (uint32_t)gx;
    p->gy = (uint32_t)gy;
    p->gx5 = (uint32_t)(((uint64_t)gx + 16u) >> 5);  /* floor((gx + 16) / 32) mod 2^32 */
    p->a = (uint32_t)a0 + ql__goff(gx, g->ox) + ql__goff(gy, g->oy) -
           (uint32_t)g->c0 * p->gx - (uint32_t)g->r0 * p->gy;
}

/*
 * The same plane for a small triangle (g->small: |o| < 2^25) in 32-bit
 * steps with one 32x32 high product per gradient: |num| < 2^42 is split
 * into 12-bit halves, 1 / |o| = inv 2^(s - 63) with s = clz |o| = -g->e.
 * Gradients of 2^27 and above go to ql__plane_init.  Precision as there
 * (the products are exact, the reciprocal the same).
 */
QL_INLINE bool ql__grad_fast(const ql__geom *g, int32_t d1, int32_t d2, int32_t ea, int32_t eb,
                             int32_t *out)
{
    /* num = d1 ea - d2 eb, |d| < 2^29, |e| < 2^12 */
    int32_t sh = -g->e - 27;
    uint32_t n, q;
    bool nneg;
    if ((ql__uabs(d1) | ql__uabs(d2)) < g->lim) {
        /* Both products below 2^30: num in 32 bits, the same n as below. */
        int32_t num = d1 * ea - d2 * eb;
        nneg = num < 0;
        n = ql__uabs(num);
    } else {
        int32_t h1 = ql__sar(d1, 12), l1 = d1 - 4096 * h1, h2 = ql__sar(d2, 12), l2 = d2 - 4096 * h2;
        int32_t nh = h1 * ea - h2 * eb, nl = l1 * ea - l2 * eb;
        int64_t num = (int64_t)nh * 4096 + nl;
        uint64_t mag = num < 0 ? 0u - (uint64_t)num : (uint64_t)num;
        nneg = num < 0;
        if (mag >> 32) {
            /* |num| < 2^44: 6 bits off below 2^38 (every triangle below
             * 2^11 subpixels a side), else 12 */
            if (mag >> 38) {
                n = (uint32_t)(mag >> 12);
                sh += 12;
            } else {
                n = (uint32_t)(mag >> 6);
                sh += 6;
            }
        } else {
            n = (uint32_t)mag;
        }
    }
    q = ql__umulhi(n, g->inv);
    if (sh >= 0) {
        if (q >= (1u << (27 - sh)))
            return false;
        q <<= sh;
    } else if (sh > -32) {
        q = ((q >> (unsigned)(-sh - 1)) + 1u) >> 1;
    } else {
        q = 0;
    }
    if (q >= (1u << 27))
        return false;
    *out = (nneg != g->oneg) ? -(int32_t)q : (int32_t)q;
    return true;
}

static void ql__plane_set(ql__plane *p, const ql__geom *g, int32_t a0, int32_t a1, int32_t a2)
{
    int32_t gx, gy;
    if (g->small && ql__grad_fast(g, a1 - a0, a2 - a0, g->dy2, g->dy1, &gx) &&
        ql__grad_fast(g, a2 - a0, a1 - a0, g->dx1, g->dx2, &gy)) {
        /* |g| < 2^27, |o| <= 8: the offsets fit in 32 bits. */
        p->gx = (uint32_t)gx;
        p->gy = (uint32_t)gy;
        p->gx5 = (uint32_t)ql__sar(gx + 16, 5);
        p->a = (uint32_t)a0 + (uint32_t)ql__fl16(gx * g->ox + 8) + (uint32_t)ql__fl16(gy * g->oy + 8) -
               (uint32_t)g->c0 * p->gx - (uint32_t)g->r0 * p->gy;
        return;
    }
    ql__plane_init(p, g, a0, a1, a2);
}

/*
 * ql__umulhi(n, inv) for n < 2^31 and inv = (2^16 + il) 2^15 (ql__tri_exact's
 * reciprocal): floor(n (2^16 + il) / 2^17) with n = nh 2^16 + nl is
 * floor((n + nh il + floor(nl il / 2^16)) / 2), exact, and the sum stays
 * below 2^32.  Two 16 x 16 products instead of four.
 */
QL_INLINE uint32_t ql__umulhi_inv(uint32_t n, uint32_t inv, uint32_t il)
{
#if QL_CONFIG_WIDE_MUL
    (void)il;
    return ql__umulhi(n, inv);
#else
    (void)inv;
    return (n + (n >> 16) * il + (((n & 0xFFFFu) * il) >> 16)) >> 1;
#endif
}

/*
 * ql__plane_set for the common small case inline: both numerators in 32
 * bits (|d| < g->lim) and a right shift (g->rsh != 0); the same arithmetic
 * as ql__grad_fast on that path, so the same bits.  Anything else goes to
 * ql__plane_set.
 */
QL_INLINE void ql__plane_small(ql__plane *p, const ql__geom *g, int32_t a0, int32_t a1, int32_t a2)
{
    int32_t d1 = a1 - a0, d2 = a2 - a0, nx, ny, gx, gy;
    uint32_t qx, qy;
    unsigned rs = g->rsh;
    /* |d| < lim (a power of two) as one unsigned compare each */
    if ((uint32_t)d1 + (g->lim - 1u) >= 2u * g->lim - 1u ||
        (uint32_t)d2 + (g->lim - 1u) >= 2u * g->lim - 1u || rs == 0) {
        ql__plane_set(p, g, a0, a1, a2);
        return;
    }
    nx = d1 * g->dy2 - d2 * g->dy1;
    ny = d2 * g->dx1 - d1 * g->dx2;
    qx = ql__umulhi_inv(ql__uabs(nx), g->inv, g->il);
    qy = ql__umulhi_inv(ql__uabs(ny), g->inv, g->il);
    qx = ((qx >> (rs - 1u)) + 1u) >> 1;
    qy = ((qy >> (rs - 1u)) + 1u) >> 1;
    if ((qx | qy) >= (1u << 27)) {
        ql__plane_set(p, g, a0, a1, a2);
        return;
    }
    gx = ((nx < 0) != g->oneg) ? -(int32_t)qx : (int32_t)qx;
    gy = ((ny < 0) != g->oneg) ? -(int32_t)qy : (int32_t)qy;
    p->gx = (uint32_t)gx;
    p->gy = (uint32_t)gy;
    p->gx5 = (uint32_t)ql__sar(gx + 16, 5);
    p->a = (uint32_t)a0 + (uint32_t)ql__fl16(gx * g->ox + 8) + (uint32_t)ql__fl16(gy * g->oy + 8) -
           (uint32_t)g->c0 * p->gx - (uint32_t)g->r0 * p->gy;
}

QL_INLINE uint32_t ql__plane_at(const ql__plane *p, const ql__geom *g, int32_t col, int32_t row)
{
    (void)g;
    return p->a + (uint32_t)col * p->gx + (uint32_t)row * p->gy;
}

/* -------------------------------------------------------------- triangles */

/*
 * A per-pixel vector of the incremental Phong spans (N, E - P or a light's
 * position minus P).  Its components are planes of c 2^(24 - b), c the
 * Q16.16 value and b the bit length of the largest component at the three
 * vertices (so the common plane setup applies: differences below 2^21), and
 * a span steps them in 16.16 (<< 6) with one add each, reading 14-bit
 * integers as ql_shade_fast does.  sh0: the exponent of |v|^2 at vertex 0
 * (see ql__pv_unit).
 */
#define QL__PV 4
typedef struct {
    ql__plane pl[3];
    uint32_t  row[3];         /* the current row's values at column 0, << 6, biased */
    unsigned  sh0;
    uint32_t  lo0;            /* the asm spans' first state word: 2^30 >> sh0, or QL__LERP_K (lerp) */
} ql__pvec;

typedef struct {
    ql__pvec pv[QL__PV];
    int32_t pcl[QL_PREP_MAX_LIGHTS][3], pcv[3];
    int8_t pli[QL_PREP_MAX_LIGHTS]; /* light i: its pv index, or -1: constant pcl[i] */
    int8_t pvi;               /* V: pv index, or -1: constant pcv */
    uint8_t pnv;              /* vectors in pv */
    uint8_t lerp;             /* QL__LERP_*: which of pv interpolate unit vectors (ql__pv_lerp) */
} ql__pinc;

typedef struct {
    /* What the row walks touch first: small offsets (one Thumb-1 load). */
    const ql__bandv *v;
    const ql_raster_state *st;
    ql__plane z;
    uint32_t yz, yc[3];       /* the current row's depth (and RGB565 channels) at column 0 */
    uint32_t grb, ggw;        /* Gouraud RGB565: packed per-pixel steps */
    uint32_t flat[4];         /* Flat: packed value per x & 3 (one row) */
    bool ztest, safe, little;
    bool fast;                /* Phong: st->prep is usable (per-pixel ql_shade_fast) */
    bool pinc;                /* Phong: incremental spans (ql__pinc_setup) */
    bool swap;                /* RGB565_BE on a little-endian CPU */
    /* The planes of the shading mode (Gouraud's first: small offsets).
     * Phong's incremental spans (ql__pinc_setup): N, V (local viewer) and
     * the vectors to point lights, each as three planes; the unit vectors
     * that do not vary (directional lights, a viewer at infinity) in pcl
     * and pcv. */
    union {
        ql__plane ch[3];      /* Gouraud: levels << 16 (or I << 8 with gamma) */
        ql__plane ph[6];      /* Phong, ql_shade per pixel: normal, position, << fb */
        ql__pinc pi;          /* Phong, incremental spans */
    } u;
    ql__geom g;
    uint32_t lev[3];
    unsigned fbn, fbp;
    ql_shade_tri stri;        /* Phong: its per-triangle scaling */
} ql__tri;

/* Per-pixel lighting for Phong: the one place the lighting equation is
 * called from the span loops (prepared path when the state has one). */
QL_INLINE ql_rgb ql__shade_pixel(const ql__tri *t, ql_vec3 pos, ql_vec3 n)
{
    if (t->fast)
        return ql_shade_fast(t->st->prep, &t->stri, pos, n);
    return ql_shade(t->st->scene, t->st->material, pos, n);
}

QL_INLINE uint32_t ql__dith(int32_t x, int32_t y)
{
    return 4096u * ql__bayer[((uint32_t)y & 3u) * 4u + ((uint32_t)x & 3u)] + 2048u;
}

/* 16-bit pixel swap for RGB565_BE on a little-endian CPU (REV16 on Arm). */
QL_INLINE uint32_t ql__swap16(uint32_t c)
{
#if defined(__GNUC__)
    return __builtin_bswap16((uint16_t)c);
#else
    return ((c & 0xFFu) << 8) | ((c >> 8) & 0xFFu);
#endif
}

/* The 16-bit loops below walk a negative byte offset up to zero from the
 * span's end, so one register indexes both the pixel and the depth row and
 * doubles as the loop counter (ldrh/strh [base, off] on Thumb-1). */
#define QL__AT16(base, off) (*(uint16_t *)(void *)((base) + (off)))

QL__SPAN ql__span_flat(const ql__tri *t, int32_t y, int32_t xl, int32_t xr,
                       uint8_t *rowp, uint16_t *zp)
{
    const ql__bandv *v = t->v;
    uint32_t z = t->yz + (uint32_t)xl * t->z.gx, gz = t->z.gx;
    int32_t x;
    (void)y;
    if (v->bpp == 2 && !v->dither) {
        uint32_t c = t->flat[0];
        uint8_t *pe = rowp + 2 * xr;
        int32_t off = -2 * (xr - xl);
        if (v->fmt == QL_FMT_RGB565_BE && t->little)
            c = ql__swap16(c);
        if (!t->ztest) {
            do {
                QL__AT16(pe, off) = (uint16_t)c;
                off += 2;
            } while (off);
        } else {
            uint8_t *ze = (uint8_t *)(zp + xr);
            do {
                uint32_t zz = z >> 8;
                if (zz < QL__AT16(ze, off)) {
                    QL__AT16(ze, off) = (uint16_t)zz;
                    QL__AT16(pe, off) = (uint16_t)c;
                }
                z += gz;
                off += 2;
            } while (off);
        }
        return;
    }
    if (v->fmt == QL_FMT_RGB888) {
        uint8_t r = (uint8_t)(t->flat[0] >> 16), g = (uint8_t)(t->flat[0] >> 8), b = (uint8_t)t->flat[0];
        uint8_t *p = rowp + 3 * xl;
        for (x = xl; x < xr; x++, z += gz, p += 3) {
            if (t->ztest) {
                uint32_t zz = z >> 8;
                if (zz >= zp[x])
                    continue;
                zp[x] = (uint16_t)zz;
            }
            p[0] = r;
            p[1] = g;
            p[2] = b;
        }
        return;
    }
    for (x = xl; x < xr; x++, z += gz) {
        if (t->ztest) {
            uint32_t zz = z >> 8;
            if (zz >= zp[x])
                continue;
            zp[x] = (uint16_t)zz;
        }
        ql__store(v->fmt, rowp, x, t->flat[(uint32_t)x & 3u]);
    }
}

/* Flat, 16-bit pixels, no dither, depth test on (the lean row walk): the
 * depth-tested loop of ql__span_flat alone. */
QL__ALWAYS_INLINE void ql__span_flat16z(const ql__tri *t, int32_t xl, int32_t xr, uint8_t *rowp,
                                        uint16_t *zp)
{
    uint32_t z = t->yz + (uint32_t)xl * t->z.gx, gz = t->z.gx, c = t->flat[0];
    uint8_t *pe = rowp + 2 * xr, *ze = (uint8_t *)(zp + xr);
    int32_t off = -2 * (xr - xl);
    if (t->swap)
        c = ql__swap16(c);
    do {
        uint32_t zz = z >> 8;
        if (zz < QL__AT16(ze, off)) {
            QL__AT16(ze, off) = (uint16_t)zz;
            QL__AT16(pe, off) = (uint16_t)c;
        }
        z += gz;
        off += 2;
    } while (off);
}

/*
 * The depth-tested packed RGB565 loop in Thumb-1 for armv6-m (Cortex-M0/M0+):
 * GCC spills two of its eleven live values, this keeps the eight that the
 * body touches in r0-r7 and the four constants in r8-r12 (ADD and CMP take
 * high registers).  Two pixels an iteration: the depth pointer is the only
 * index (the pixel is at a fixed byte distance from its depth, d1 and d2 =
 * d1 + 2), so the loop test is paid once for two pixels; an odd count
 * enters at the second pixel.  19.5 instructions for a drawn RGB565_BE
 * pixel, 18.5 native, 8.5 for a pixel behind.  Same arithmetic as the C
 * loop, so the same pixels.  GCC at -O1 and above except -Os (which cannot
 * spare the eight low registers); QL_CONFIG_RASTER_ASM 0 (config.h) uses
 * the C loop everywhere.
 *
 * Operands: zq = off = -2 n in, then the walking depth address (from
 * ze + off, 2 less for an odd n); ze and pe just past the last depth entry
 * and pixel.
 */
#if QL_CONFIG_RASTER_ASM && defined(__GNUC__) && !defined(__clang__) && \
    defined(__ARM_ARCH_6M__) && defined(__thumb__) && defined(__OPTIMIZE__) && \
    !defined(__OPTIMIZE_SIZE__)
#define QL__ASM_M0 1
/* A naked function's entry and exit: r4-r11 and lr saved (36 bytes, which
 * -fstack-usage does not see), and restored with the return. */
#define QL__ASM_SAVE                                                           \
        ".syntax unified\n\t"                                                  \
        "push  {r4, r5, r6, r7, lr}\n\t"                                       \
        "mov   r4, r8\n\t"                                                     \
        "mov   r5, r9\n\t"                                                     \
        "mov   r6, r10\n\t"                                                    \
        "mov   r7, r11\n\t"                                                    \
        "push  {r4, r5, r6, r7}\n\t"
#define QL__ASM_RESTORE                                                        \
        "pop   {r4, r5, r6, r7}\n\t"                                           \
        "mov   r8, r4\n\t"                                                     \
        "mov   r9, r5\n\t"                                                     \
        "mov   r10, r6\n\t"                                                    \
        "mov   r11, r7\n\t"                                                    \
        "pop   {r4, r5, r6, r7, pc}\n"
/* One pixel of the loop, register names as strings (the inline loop below
 * passes its operands, the row walker ql__lrows_m0 fixed registers). */
#define QL__G565_PIXEL_R(OFS, D, SKIP, SWAP, ZQ, Z, RB, GW, T1, T2, GZ, GRB, GGW) \
        "ldrh  " T2 ", [" ZQ ", #" OFS "]\n\t"                                 \
        "lsrs  " T1 ", " Z ", #8\n\t"                                          \
        "cmp   " T1 ", " T2 "\n\t"                                             \
        "bhs   " SKIP "f\n\t"                                                  \
        "strh  " T1 ", [" ZQ ", #" OFS "]\n\t"                                 \
        "lsrs  " T1 ", " RB ", #27\n\t"                                        \
        "lsls  " T1 ", " T1 ", #11\n\t"                                        \
        "lsrs  " T2 ", " GW ", #26\n\t"                                        \
        "lsls  " T2 ", " T2 ", #5\n\t"                                         \
        "orrs  " T1 ", " T2 "\n\t"                                             \
        "lsls  " T2 ", " RB ", #16\n\t"                                        \
        "lsrs  " T2 ", " T2 ", #27\n\t"                                        \
        "orrs  " T1 ", " T2 "\n\t"                                             \
        SWAP                                                                   \
        "strh  " T1 ", [" ZQ ", " D "]\n"                                       \
        SKIP ":\n\t"                                                          \
        "add   " Z ", " GZ "\n\t"                                              \
        "add   " RB ", " GRB "\n\t"                                            \
        "add   " GW ", " GGW "\n\t"
#define QL__G565_PIXEL(OFS, D, SKIP, SWAP)                                     \
    QL__G565_PIXEL_R(OFS, "%[" D "]", SKIP, SWAP, "%[zq]", "%[z]", "%[rb]", "%[gw]", \
                     "%[t1]", "%[t2]", "%[gz]", "%[grb]", "%[ggw]")
#define QL__G565_ASM(SWAP)                                                     \
    __asm__ volatile(                                                          \
        ".syntax unified\n\t"                                                  \
        "lsls  %[t1], %[zq], #31\n\t"      /* C = bit 1 of -2 n: n odd */    \
        "add   %[zq], %[ze]\n\t"                                               \
        "bcc   1f\n\t"                                                         \
        "subs  %[zq], #2\n\t"                                                  \
        "b     3f\n"                                                           \
        "1:\n\t"                                                               \
        QL__G565_PIXEL("0", "d1", "2", SWAP)                                   \
        "3:\n\t"                                                               \
        QL__G565_PIXEL("2", "d2", "4", SWAP)                                   \
        "adds  %[zq], #4\n\t"                                                  \
        "cmp   %[zq], %[ze]\n\t"                                               \
        "bne   1b\n\t"                                                         \
        : [zq] "+l"(zq), [rb] "+l"(rb), [z] "+l"(z), [gw] "+l"(gw),            \
          [t1] "=&l"(t1), [t2] "=&l"(t2)                                       \
        : [d1] "l"(d1), [d2] "l"(d2), [ze] "h"(ze),                            \
          [grb] "h"(grb), [ggw] "h"(ggw), [gz] "h"(gz)                         \
        : "cc", "memory")
/* The loop over the -off / 2 pixels (at least one) ending at pe (pixels)
 * and ze (depth). */
#define QL__G565_ASM_RUN(swap)                                                 \
    do {                                                                       \
        uint32_t d1 = (uint32_t)(uintptr_t)pe - (uint32_t)(uintptr_t)ze;       \
        uint32_t d2 = d1 + 2u, zq = (uint32_t)off, t1, t2;                     \
        if (swap)                                                              \
            QL__G565_ASM("rev16 %[t1], %[t1]\n\t");                            \
        else                                                                   \
            QL__G565_ASM("");                                                  \
        (void)zq;                                                              \
        (void)t1;                                                              \
        (void)t2;                                                              \
    } while (0)
/* Naked functions (the asm is the whole body) and their unused parameters.
 * noipa: GCC must not assume from the (opaque) body that the blocks they
 * are given are left alone (GCC 8 and later; before, noinline and noclone
 * do the same). */
#define QL__UNUSED __attribute__((unused))
#if __GNUC__ >= 8
#define QL__NAKED __attribute__((naked, noipa))
#else
#define QL__NAKED __attribute__((naked, noinline, noclone))
#endif
#else
#define QL__ASM_M0 0
#endif

/* Gouraud, RGB565(_BE), no dither or gamma, safe triangle: R and B as 5.11
 * fields of one word, G as 6.26 in another (see the header's accuracy). */
QL__SPAN ql__span_g565(const ql__tri *t, int32_t y, int32_t xl, int32_t xr,
                       uint8_t *rowp, uint16_t *zp)
{
    bool swap = t->swap;
    uint32_t r = t->yc[0] + (uint32_t)xl * t->u.ch[0].gx + 32768u;
    uint32_t g = t->yc[1] + (uint32_t)xl * t->u.ch[1].gx + 32768u;
    uint32_t b = t->yc[2] + (uint32_t)xl * t->u.ch[2].gx + 32768u;
    uint32_t z = t->yz + (uint32_t)xl * t->z.gx;
    uint32_t gz = t->z.gx, grb = t->grb, ggw = t->ggw;
    (void)y;
    for (;;) {
        int32_t cnt = xr - xl < QL__CHUNK ? xr - xl : QL__CHUNK;
        uint32_t rb = ((r >> 5) << 16) + (b >> 5), gw = g << 10;
        uint8_t *pe = rowp + 2 * (xl + cnt);
        int32_t off = -2 * cnt;
        if (!t->ztest) {
            do {
                uint32_t c = (rb >> 27) << 11 | (gw >> 26) << 5 | (rb << 16) >> 27;
                QL__AT16(pe, off) = (uint16_t)(swap ? ql__swap16(c) : c);
                rb += grb;
                gw += ggw;
                off += 2;
            } while (off);
        } else {
            uint8_t *ze = (uint8_t *)(zp + xl + cnt);
#if QL__ASM_M0
            QL__G565_ASM_RUN(swap);
#else
            if (swap) {
                do {
                    uint32_t zz = z >> 8;
                    if (zz < QL__AT16(ze, off)) {
                        uint32_t c = (rb >> 27) << 11 | (gw >> 26) << 5 | (rb << 16) >> 27;
                        QL__AT16(ze, off) = (uint16_t)zz;
                        QL__AT16(pe, off) = (uint16_t)ql__swap16(c);
                    }
                    z += gz;
                    rb += grb;
                    gw += ggw;
                    off += 2;
                } while (off);
            } else {
                do {
                    uint32_t zz = z >> 8;
                    if (zz < QL__AT16(ze, off)) {
                        uint32_t c = (rb >> 27) << 11 | (gw >> 26) << 5 | (rb << 16) >> 27;
                        QL__AT16(ze, off) = (uint16_t)zz;
                        QL__AT16(pe, off) = (uint16_t)c;
                    }
                    z += gz;
                    rb += grb;
                    gw += ggw;
                    off += 2;
                } while (off);
            }
#endif
        }
        xl += cnt;
        if (xl >= xr)
            return;
        /* Re-anchor the next chunk from the exact planes. */
        r = t->yc[0] + (uint32_t)xl * t->u.ch[0].gx + 32768u;
        g = t->yc[1] + (uint32_t)xl * t->u.ch[1].gx + 32768u;
        b = t->yc[2] + (uint32_t)xl * t->u.ch[2].gx + 32768u;
        z = t->yz + (uint32_t)xl * t->z.gx;
    }
}

/*
 * The same loop for the usual triangle (ql__tri_exact's "lean" case: depth
 * test on, every span inside the screen's columns and shorter than
 * QL__CHUNK), the byte swap a constant: no clamping, chunking or tests
 * left in the row walk.  The same pixels as ql__span_g565.  (armv6-m builds
 * with QL__ASM_M0 walk these triangles in ql__lrows_m0 instead.)
 */
QL__ALWAYS_INLINE void ql__span_g565z(const ql__tri *t, int32_t xl, int32_t xr, uint8_t *rowp,
                                      uint16_t *zp, bool swap)
{
    uint32_t r = t->yc[0] + (uint32_t)xl * t->u.ch[0].gx + 32768u;
    uint32_t g = t->yc[1] + (uint32_t)xl * t->u.ch[1].gx + 32768u;
    uint32_t b = t->yc[2] + (uint32_t)xl * t->u.ch[2].gx + 32768u;
    uint32_t z = t->yz + (uint32_t)xl * t->z.gx;
    uint32_t gz = t->z.gx, grb = t->grb, ggw = t->ggw;
    uint32_t rb = ((r >> 5) << 16) + (b >> 5), gw = g << 10;
    uint8_t *pe = rowp + 2 * xr, *ze = (uint8_t *)(zp + xr);
    int32_t off = -2 * (xr - xl);
    do {
        uint32_t zz = z >> 8;
        if (zz < QL__AT16(ze, off)) {
            uint32_t c = (rb >> 27) << 11 | (gw >> 26) << 5 | (rb << 16) >> 27;
            QL__AT16(ze, off) = (uint16_t)zz;
            QL__AT16(pe, off) = (uint16_t)(swap ? ql__swap16(c) : c);
        }
        z += gz;
        rb += grb;
        gw += ggw;
        off += 2;
    } while (off);
}

/* Gouraud, RGB888, no gamma, safe triangle. */
QL__SPAN ql__span_g888(const ql__tri *t, int32_t y, int32_t xl, int32_t xr,
                              uint8_t *rowp, uint16_t *zp)
{
    uint32_t r = ql__plane_at(&t->u.ch[0], &t->g, xl, y) + 32768u;
    uint32_t g = ql__plane_at(&t->u.ch[1], &t->g, xl, y) + 32768u;
    uint32_t b = ql__plane_at(&t->u.ch[2], &t->g, xl, y) + 32768u;
    uint32_t z = ql__plane_at(&t->z, &t->g, xl, y);
    uint32_t gr = t->u.ch[0].gx, gg = t->u.ch[1].gx, gb = t->u.ch[2].gx;
    uint32_t gz = t->z.gx;
    uint8_t *p = rowp + 3 * xl;
    int32_t x;
    for (x = xl; x < xr; x++, p += 3, r += gr, g += gg, b += gb, z += gz) {
        if (t->ztest) {
            uint32_t zz = z >> 8;
            if (zz >= zp[x])
                continue;
            zp[x] = (uint16_t)zz;
        }
        p[0] = (uint8_t)(r >> 16);
        p[1] = (uint8_t)(g >> 16);
        p[2] = (uint8_t)(b >> 16);
    }
    return;
}

/* One interpolated Gouraud channel to its level, clamped. */
QL_INLINE uint32_t ql__glevel(int32_t acc, uint32_t lev, uint32_t off, const uint16_t *gamma)
{
    int32_t q;
    if (gamma) {
        uint32_t i = acc <= 0 ? 0u : ((uint32_t)acc + 128u) >> 8;
        return ql__quant(ql__gamma(gamma, i > 65536u ? 65536u : i), lev, off);
    }
    q = ql__sar(ql__adds(acc, (int32_t)off), 16);
    return q < 0 ? 0u : (uint32_t)q > lev ? lev : (uint32_t)q;
}

/* Gouraud, any format, dither, gamma and clamping. */
QL__SPAN ql__span_gany(const ql__tri *t, int32_t y, int32_t xl, int32_t xr,
                              uint8_t *rowp, uint16_t *zp)
{
    const ql__bandv *v = t->v;
    uint32_t a[3], ga[3], z = ql__plane_at(&t->z, &t->g, xl, y), gz = t->z.gx;
    unsigned nch = v->fmt == QL_FMT_GRAY8 ? 1u : 3u, k;
    int32_t x;
    for (k = 0; k < nch; k++) {
        a[k] = ql__plane_at(&t->u.ch[k], &t->g, xl, y);
        ga[k] = t->u.ch[k].gx;
    }
    for (x = xl; x < xr; x++, z += gz) {
        uint32_t off = v->dither ? ql__dith(x, y) : 32768u, px;
        bool draw = true;
        if (t->ztest) {
            uint32_t zz = z >> 8;
            if (zz >= zp[x])
                draw = false;
            else
                zp[x] = (uint16_t)zz;
        }
        if (draw) {
            if (nch == 1) {
                px = ql__glevel((int32_t)a[0], 255u, off, v->gamma);
            } else {
                uint32_t l0 = ql__glevel((int32_t)a[0], t->lev[0], off, v->gamma);
                uint32_t l1 = ql__glevel((int32_t)a[1], t->lev[1], off, v->gamma);
                uint32_t l2 = ql__glevel((int32_t)a[2], t->lev[2], off, v->gamma);
                px = v->bpp == 2 ? l0 << 11 | l1 << 5 | l2 : l0 << 16 | l1 << 8 | l2;
            }
            ql__store(v->fmt, rowp, x, px);
        }
        for (k = 0; k < nch; k++)
            a[k] += ga[k];
    }
    return;
}

QL__SPAN ql__span_phong(const ql__tri *t, int32_t y, int32_t xl, int32_t xr,
                        uint8_t *rowp, uint16_t *zp)
{
    const ql__bandv *v = t->v;
    uint32_t z = ql__plane_at(&t->z, &t->g, xl, y), gz = t->z.gx;
    uint32_t n0 = ql__plane_at(&t->u.ph[0], &t->g, xl, y), n1 = ql__plane_at(&t->u.ph[1], &t->g, xl, y);
    uint32_t n2 = ql__plane_at(&t->u.ph[2], &t->g, xl, y), p0 = ql__plane_at(&t->u.ph[3], &t->g, xl, y);
    uint32_t p1 = ql__plane_at(&t->u.ph[4], &t->g, xl, y), p2 = ql__plane_at(&t->u.ph[5], &t->g, xl, y);
    /* Q16 = round(acc / 2^fb) = ((acc + bias) >> fb) - (2^31 >> fb), bias = 2^31 + half */
    uint32_t bn = 0x80000000u + ((1u << t->fbn) >> 1), cn = 0x80000000u >> t->fbn;
    uint32_t bp = 0x80000000u + ((1u << t->fbp) >> 1), cp = 0x80000000u >> t->fbp;
    unsigned fbn = t->fbn, fbp = t->fbp;
    /* the steps as locals: stack slots are one load on Thumb-1 */
    const uint32_t gn0 = t->u.ph[0].gx, gn1 = t->u.ph[1].gx, gn2 = t->u.ph[2].gx;
    const uint32_t gp0 = t->u.ph[3].gx, gp1 = t->u.ph[4].gx, gp2 = t->u.ph[5].gx;
    /* Direct packing unless dither or gamma ask for ql__pack. */
    int direct = v->dither || v->gamma ? -1 : (int)v->fmt;
    bool swap = v->fmt == QL_FMT_RGB565_BE && t->little;
    int32_t x;
    for (x = xl; x < xr; x++, z += gz) {
        if (!t->ztest || (z >> 8) < zp[x]) {
            uint32_t k = (uint32_t)(x - xl);
            ql_vec3 nn, pp;
            ql_rgb c;
            uint32_t r, g, b;
            if (t->ztest)
                zp[x] = (uint16_t)(z >> 8);
            nn.x = (ql_fix)(((n0 + k * gn0 + bn) >> fbn) - cn);
            nn.y = (ql_fix)(((n1 + k * gn1 + bn) >> fbn) - cn);
            nn.z = (ql_fix)(((n2 + k * gn2 + bn) >> fbn) - cn);
            pp.x = (ql_fix)(((p0 + k * gp0 + bp) >> fbp) - cp);
            pp.y = (ql_fix)(((p1 + k * gp1 + bp) >> fbp) - cp);
            pp.z = (ql_fix)(((p2 + k * gp2 + bp) >> fbp) - cp);
            c = ql__shade_pixel(t, pp, nn);
            /* shading results are in [0, 1]: no clamp needed */
            r = (uint32_t)c.r, g = (uint32_t)c.g, b = (uint32_t)c.b;
            switch (direct) {
            case QL_FMT_RGB565:
            case QL_FMT_RGB565_BE: {
                uint32_t px = ((31u * r + 32768u) >> 16) << 11 | ((63u * g + 32768u) >> 16) << 5 |
                              ((31u * b + 32768u) >> 16);
                ((uint16_t *)(void *)rowp)[x] = (uint16_t)(swap ? ql__swap16(px) : px);
                break;
            }
            case QL_FMT_RGB888:
                rowp[3 * x] = (uint8_t)((255u * r + 32768u) >> 16);
                rowp[3 * x + 1] = (uint8_t)((255u * g + 32768u) >> 16);
                rowp[3 * x + 2] = (uint8_t)((255u * b + 32768u) >> 16);
                break;
            default:
                ql__store(v->fmt, rowp, x, ql__pack(v, c, x, y));
                break;
            }
        }
    }
}

/*
 * Incremental Phong spans (the prepared path, QL_SPECULAR_PHONG): per pixel
 * the components of N, V = E - P and L = Lpos - P step with one add each
 * (planes of their own, so P itself is never formed), and each vector is
 * normalized as ql_shade_fast normalizes (14-bit components, the rsqrt
 * seed table, Q1.15 unit vectors); the lighting after that is the same code
 * (ql__shade_light).  The exponent of |v|^2 is kept from pixel to pixel and
 * only recomputed when |v|^2 leaves its power-of-four range; the value it
 * gives depends on |v|^2 alone, so a pixel's colour depends only on the
 * triangle and the pixel (bands stay bit-identical).
 */
typedef struct {
    uint32_t c[3], g[3];      /* components 2^16 + 2^31 + 2^15 (c >> 16 = comp + 2^15, rounded) */
    uint32_t lo;              /* |v|^2 in [lo, 4 lo) keeps sh */
    unsigned sh, m;           /* |v|^2 2^sh in [2^30, 2^32); m = 16 - sh / 2 */
} ql__pspan;

QL_INLINE void ql__pspan_start(ql__pspan *q, const ql__pvec *v, int32_t x)
{
    int k;
    for (k = 0; k < 3; k++) {
        q->g[k] = v->pl[k].gx << 6;
        q->c[k] = v->row[k] + (uint32_t)x * q->g[k];
    }
    q->sh = v->sh0;
    q->lo = 0x40000000u >> v->sh0;
    q->m = 16u - v->sh0 / 2u;
}

/* The values at column 0 of row y (then stepped per row by ql__pvec_down). */
QL_INLINE void ql__pvec_row(ql__pvec *v, int32_t y)
{
    int k;
    for (k = 0; k < 3; k++)
        v->row[k] = ((v->pl[k].a + (uint32_t)y * v->pl[k].gy) << 6) + 0x80008000u;
}

QL_INLINE void ql__pvec_down(ql__pvec *v)
{
    v->row[0] += v->pl[0].gy << 6;
    v->row[1] += v->pl[1].gy << 6;
    v->row[2] += v->pl[2].gy << 6;
}

QL_INLINE void ql__pspan_step(ql__pspan *q)
{
    q->c[0] += q->g[0];
    q->c[1] += q->g[1];
    q->c[2] += q->g[2];
}

/* q's 14-bit components and their squared length. */
QL__ALWAYS_INLINE uint32_t ql__pv_sq(const ql__pspan *q, int32_t *x, int32_t *y, int32_t *z)
{
    *x = (int32_t)(q->c[0] >> 16) - 32768;
    *y = (int32_t)(q->c[1] >> 16) - 32768;
    *z = (int32_t)(q->c[2] >> 16) - 32768;
    return (uint32_t)*x * (uint32_t)*x + (uint32_t)*y * (uint32_t)*y + (uint32_t)*z * (uint32_t)*z;
}

/* The unit vector of q's components in Q1.15 (as ql_shade_fast's); false
 * for the zero vector. */
#if QL__SPECIALISE
QL__ALWAYS_INLINE
#else
QL_INLINE
#endif
bool ql__pv_unit(ql__pspan *q, int32_t u[3])
{
    int32_t x, y, z;
    uint32_t s = ql__pv_sq(q, &x, &y, &z);
    uint32_t xs, f, t0, t1, y15;
    unsigned i, m;
    if (s - q->lo >= 3u * q->lo) {
        if (s == 0)
            return false;
        q->sh = ql__clz32(s) & ~1u;
        q->lo = 0x40000000u >> q->sh;
        q->m = 16u - q->sh / 2u;
    }
    xs = s << q->sh;                       /* [2^30, 2^32) */
    i = (unsigned)(xs >> 24) - 64u;
    f = (xs >> 8) & 0xFFFFu;
    t0 = ql__rsqrt_table[i];
    t1 = ql__rsqrt_table[i + 1];
    y15 = (0x10000u + t0 - (((t0 - t1) * f) >> 16)) >> 1;
    m = q->m;
    /* floor(comp y15 / 2^m): |comp y15| < 2^31 for components below 2^15 */
    u[0] = ql__sar((int32_t)((uint32_t)x * y15), m);
    u[1] = ql__sar((int32_t)((uint32_t)y * y15), m);
    u[2] = ql__sar((int32_t)((uint32_t)z * y15), m);
    return true;
}

/* 3 2^28 + 2^13: f = (3 - |v|^2) / 2 rounded to Q1.15 (the asm spans read
 * it from the vector's state) */
#define QL__LERP_K 0x30002000u

/*
 * The unit vector of q's components when they interpolate unit vectors
 * (ql__pinc.lerp: Q1.14 at the vertices, no two of them more than about
 * 8.8 degrees apart, see ql__pinc_lerp): one Newton step for 1/|v| from 1,
 * u = v (3 - |v|^2) / 2, in Q1.15.  Between the vertices |v|^2 = 1 - d
 * with d <= 1/128, so |u| is within 3 d^2 / 8 < 2.3e-5 of 1; no table, no
 * exponent.  The same arithmetic for any components (modulo 2^32), so any
 * input has a defined result.
 */
QL__ALWAYS_INLINE void ql__pv_lerp(const ql__pspan *q, int32_t u[3])
{
    int32_t x, y, z;
    uint32_t s = ql__pv_sq(q, &x, &y, &z);
    uint32_t f = (uint32_t)ql__sar((int32_t)(QL__LERP_K - s), 14); /* (3 - |v|^2) / 2, Q1.15 */
    u[0] = ql__sar((int32_t)((uint32_t)x * f), 14);
    u[1] = ql__sar((int32_t)((uint32_t)y * f), 14);
    u[2] = ql__sar((int32_t)((uint32_t)z * f), 14);
}

/* ql__pinc.lerp: no vector, every one but N (pv[0]), or all of them
 * interpolate unit vectors (the modes the set-up chooses from). */
#define QL__LERP_NONE 0
#define QL__LERP_BUT_N 1
#define QL__LERP_ALL 2
/* the mode's vectors as a mask (bit i: pv[i]); whether pv[i] is one */
#define QL__LERP_MASK(mode) ((mode) == QL__LERP_ALL ? 0xFu : (mode) == QL__LERP_BUT_N ? 0xEu : 0u)
#define QL__LERP_BIT(mask, i) ((((mask) >> (unsigned)(i)) & 1u) != 0)
#define QL__LERPS(mode, i) QL__LERP_BIT(QL__LERP_MASK(mode), i)

/* ql__pv_unit, or ql__pv_lerp (never zero) for interpolated unit vectors. */
QL__ALWAYS_INLINE bool ql__pv_get(ql__pspan *q, int32_t u[3], bool lerp)
{
    if (lerp) {
        ql__pv_lerp(q, u);
        return true;
    }
    return ql__pv_unit(q, u);
}

QL_INLINE int32_t ql__dot15(const int32_t a[3], const int32_t b[3])
{
    return (int32_t)((uint32_t)a[0] * (uint32_t)b[0] + (uint32_t)a[1] * (uint32_t)b[1] +
                     (uint32_t)a[2] * (uint32_t)b[2]);
}

/* The unit vector of the viewer direction: from q (local viewer) or the
 * constant; false when it is zero. */
QL_INLINE bool ql__pv_view(const ql__tri *t, ql__pspan *q, int32_t uv[3], unsigned lmask)
{
    if (t->u.pi.pvi < 0) {
        uv[0] = t->u.pi.pcv[0];
        uv[1] = t->u.pi.pcv[1];
        uv[2] = t->u.pi.pcv[2];
        return true;
    }
    return ql__pv_get(&q[t->u.pi.pvi], uv, QL__LERP_BIT(lmask, t->u.pi.pvi));
}

/*
 * nv vectors in t->pv.  pl: the layout N, V, L1 .. L(nv-2) (local viewer,
 * point lights only), nv then a compile-time constant.  lm: t->u.pi.lerp
 * (a constant in the specialised spans).  The viewer's unit vector is only
 * formed at pixels some light faces.
 */
QL__ALWAYS_INLINE void ql__span_pinc(ql__tri *t, int32_t y, int32_t xl, int32_t xr,
                                     uint8_t *rowp, uint16_t *zp, unsigned nv, bool pl, int lm)
{
    const ql__bandv *v = t->v;
    const ql_shade_prep *p = t->st->prep;
    ql__pspan q[QL__PV];
    uint32_t z = ql__plane_at(&t->z, &t->g, xl, y), gz = t->z.gx;
    int direct = v->dither || v->gamma ? -1 : (int)v->fmt;
    bool swap = v->fmt == QL_FMT_RGB565_BE && t->little;
    unsigned i, nl = pl ? nv - 2u : p->light_count;
    const unsigned lmask = QL__LERP_MASK(lm);
    int32_t x;
    for (i = 0; i < nv; i++)
        ql__pspan_start(&q[i], &t->u.pi.pv[i], xl);
    for (x = xl; x < xr; x++, z += gz) {
        if (!t->ztest || (z >> 8) < zp[x]) {
            int32_t un[3], uv[3], ul[3], acc[3];
            int have_v = -1;              /* not formed yet */
            int32_t nvd = 0;
            ql_rgb c;
            uint32_t r, g, b;
            if (t->ztest)
                zp[x] = (uint16_t)(z >> 8);
            acc[0] = p->ambient[0];
            acc[1] = p->ambient[1];
            acc[2] = p->ambient[2];
            if (ql__pv_get(&q[0], un, QL__LERP_BIT(lmask, 0))) {
                for (i = 0; i < nl; i++) {
                    const int32_t *lv = ul;
                    int32_t nld;
                    if (pl) {
                        if (!ql__pv_get(&q[2 + i], ul, QL__LERP_BIT(lmask, 2)))
                            continue;
                    } else if (t->u.pi.pli[i] >= 0) {
                        if (!ql__pv_get(&q[t->u.pi.pli[i]], ul, QL__LERP_BIT(lmask, t->u.pi.pli[i])))
                            continue;
                    } else {
                        lv = t->u.pi.pcl[i];
                    }
                    nld = ql__dot15(un, lv);
                    if (nld <= 0)
                        continue;
                    if (have_v < 0) {
                        have_v = pl ? ql__pv_get(&q[1], uv, QL__LERP_BIT(lmask, 1)) : ql__pv_view(t, q, uv, lmask);
                        if (have_v)
                            nvd = ql__dot15(un, uv);
                    }
                    ql__shade_light_c(p, &p->light[i], acc, nld, have_v > 0, nvd,
                                      have_v > 0 ? ql__dot15(lv, uv) : 0, nl > 3u);
                }
            }
            /* every term >= 0; uncapped sums (nl <= 3) below 2^32 - 2^10 */
            c.r = ql__shade_channel_u((uint32_t)acc[0]);
            c.g = ql__shade_channel_u((uint32_t)acc[1]);
            c.b = ql__shade_channel_u((uint32_t)acc[2]);
            r = (uint32_t)c.r, g = (uint32_t)c.g, b = (uint32_t)c.b;
            switch (direct) {
            case QL_FMT_RGB565:
            case QL_FMT_RGB565_BE: {
                uint32_t px = ((31u * r + 32768u) >> 16) << 11 | ((63u * g + 32768u) >> 16) << 5 |
                              ((31u * b + 32768u) >> 16);
                ((uint16_t *)(void *)rowp)[x] = (uint16_t)(swap ? ql__swap16(px) : px);
                break;
            }
            case QL_FMT_RGB888:
                rowp[3 * x] = (uint8_t)((255u * r + 32768u) >> 16);
                rowp[3 * x + 1] = (uint8_t)((255u * g + 32768u) >> 16);
                rowp[3 * x + 2] = (uint8_t)((255u * b + 32768u) >> 16);
                break;
            default:
                ql__store(v->fmt, rowp, x, ql__pack(v, c, x, y));
                break;
            }
        }
        /* (written out: nv <= QL__PV = 4, a constant in the specialised spans) */
        ql__pspan_step(&q[0]);
        if (nv > 1u)
            ql__pspan_step(&q[1]);
        if (nv > 2u)
            ql__pspan_step(&q[2]);
        if (nv > 3u)
            ql__pspan_step(&q[3]);
    }
}

#if QL__ASM_M0
/*
 * The prepared Phong span of one point light and a local viewer
 * (QL__K_PINC3: N, V = E - P, L = Lpos - P) in Thumb-1 for armv6-m, for
 * RGB565 and RGB565_BE with the depth test and without dither or gamma.
 * GCC's code for ql__span_pinc spends about 540 instructions a pixel (it
 * rematerializes constants and spills most of the three vectors' states);
 * this loop keeps the vectors' states in one block (ql__pm0) that a
 * pointer walks with ldm / stm.  The same arithmetic as the C, step for
 * step, so the same pixels and depth values:
 *
 * - a vector's components are kept as c - 2^31 (ql__pspan's c: then the
 *   14-bit component is c >> 16 read as signed, one asrs);
 * - ql__pv_unit: |v|^2 against [lo, 4 lo) as (s - lo) < 3 lo, unsigned;
 *   outside (or zero) a software clz gives the new even exponent (the
 *   result depends on |v|^2 alone, so the exponents are simply carried
 *   from span to span); floor(comp y15 / 2^m) as asrs of the product;
 * - L and N first (N.L <= 0 or a zero vector: the ambient pixel, packed
 *   once a triangle), V only at pixels the light faces; S = 0 when V is
 *   zero;
 * - ql__spec_lookup: spec_const folded into the first test (xmax =
 *   INT32_MIN, then the saturated value 65535; else xmax = 0x8000 and the
 *   table's last entry);
 * - the ambient terms carry ql__shade_channel_u's 0x400 (sums modulo
 *   2^32), the packed fields are (62 v + 2^16) >> 17 = (31 v + 2^15) >>
 *   16 (126 v for G), and the clamp of a channel to 1.0 is done on its
 *   field: (31 v + 2^15) >> 16 is 31 at v = 2^16 and above (one test of
 *   R | B | G >> 1 <= 31 for the three).
 *
 * The block: r12.  r8 = the rsqrt table's address - 128, r9 = 0x10000,
 * r10 = z, r11 = gz, lr = off (-2 n up to 0: the pixel at pe + off, its
 * depth at ze + off).  r8-r11 are saved and restored, so a build that
 * reserves one of them must set QL_CONFIG_RASTER_ASM 0 (as for the walks).
 */
typedef struct {
    uint32_t ze;           /*   0: depth address just past the span */
    uint32_t l[10];        /*   4: L: g[3], c[3] - 2^31, lo, 3 lo, sh, m */
    int32_t  ul[3];        /*  44: its unit vector, Q1.15 */
    uint32_t n[10];        /*  56: N */
    int32_t  un[3];        /*  96 */
    uint32_t v[10];        /* 108: V */
    uint32_t nl15;         /* 148: N.L >> 15 */
    int32_t  xmax;         /* 152: spec_const ? INT32_MIN : 0x8000 */
    int32_t  x0;           /* 156: pow_x0 */
    uint32_t scale;        /* 160: pow_scale */
    uint32_t pow;          /* 164: &pow_table[0] */
    uint32_t kd[3];        /* 168: light 0 */
    uint32_t ks[3];        /* 180 */
    uint32_t amb[3];       /* 192: ambient + 0x400 (modulo 2^32) */
    uint32_t pe;           /* 204: pixel address just past the span */
    uint32_t ssat;         /* 208: spec_const ? 65535 : pow_table[128] */
    uint32_t ambpx;        /* 212: the pixel of the ambient term alone */
    uint32_t tabm;         /* 216: (address of ql__rsqrt_table) - 128 */
    uint32_t k10000;       /* 220: 0x10000 */
    uint32_t zp;           /* 224: the row's depth entries */
    uint32_t row[9];       /* 228: the row's values at column 0: L, N, V as c - 2^31 */
    uint32_t gy[9];        /* 264: their steps from row to row */
    uint32_t zrow, gzy;    /* 300: the depth plane's */
    uint32_t gz;           /* 308 */
} ql__pm0;

/* The asm below reads the block at these offsets. */
typedef char ql__pm0_chk[offsetof(ql__pm0, l) == 4 && offsetof(ql__pm0, ul) == 44 &&
                         offsetof(ql__pm0, n) == 56 && offsetof(ql__pm0, un) == 96 &&
                         offsetof(ql__pm0, v) == 108 && offsetof(ql__pm0, nl15) == 148 &&
                         offsetof(ql__pm0, pow) == 164 && offsetof(ql__pm0, kd) == 168 &&
                         offsetof(ql__pm0, amb) == 192 && offsetof(ql__pm0, pe) == 204 &&
                         offsetof(ql__pm0, ambpx) == 212 && offsetof(ql__pm0, zp) == 224 &&
                         offsetof(ql__pm0, row) == 228 && offsetof(ql__pm0, zrow) == 300 &&
                         offsetof(ql__pm0, gz) == 308 ? 1 : -1];

/* One vector's step (r7 = its state: g, c, ...): c += g; r7 then at lo. */
#define QL__PM0_STEP                                                           \
        "ldm   r7!, {r0, r1, r2, r3, r4, r5}\n\t"                              \
        "adds  r0, r3\n\t"                                                     \
        "adds  r1, r4\n\t"                                                     \
        "adds  r2, r5\n\t"                                                     \
        "subs  r7, #12\n\t"                                                    \
        "stm   r7!, {r0, r1, r2}\n\t"
/* A vector's step (r7 = its state, then at lo) with its components x, y, z
 * (before the step) in r3, r4, r5 and s = x^2 + y^2 + z^2 in r0. */
#define QL__PM0_SQ                                                             \
        QL__PM0_STEP                               /* r3-r5: c before */      \
        "asrs  r3, r3, #16\n\t"                    /* x */                    \
        "asrs  r4, r4, #16\n\t"                    /* y */                    \
        "asrs  r5, r5, #16\n\t"                    /* z */                    \
        "movs  r0, r3\n\t"                                                     \
        "muls  r0, r0\n\t"                                                     \
        "movs  r1, r4\n\t"                                                     \
        "muls  r1, r1\n\t"                                                     \
        "adds  r0, r1\n\t"                                                     \
        "movs  r1, r5\n\t"                                                     \
        "muls  r1, r1\n\t"                                                     \
        "adds  r0, r1\n\t"                         /* s = |v|^2 */

/* ql__pv_unit of the vector at r7 (then stepped): the unit vector in r3,
 * r4, r5, r7 just past the state; the zero vector: to label ZERO (far).
 * B, S: local label numbers. */
#define QL__PM0_UNIT(B, S, ZERO)                                               \
        QL__PM0_SQ                                                             \
        "ldm   r7!, {r1, r2, r6}\n\t"              /* lo, 3 lo, sh */         \
        "subs  r1, r0, r1\n\t"                                                 \
        "cmp   r1, r2\n\t"                                                     \
        "blo   " B "f\n\t"                                                     \
        /* s outside [lo, 4 lo): zero, or sh = clz(s) & ~1, xs = s << sh */    \
        "cmp   r0, #0\n\t"                                                     \
        "bne   1f\n\t"                                                         \
        "b     " ZERO "f\n"                                                    \
        "1:\n\t"                                                               \
        "movs  r6, #0\n\t"                                                     \
        "lsrs  r1, r0, #16\n\t"                                                \
        "bne   1f\n\t"                                                         \
        "lsls  r0, #16\n\t"                                                    \
        "adds  r6, #16\n"                                                      \
        "1:\n\t"                                                               \
        "lsrs  r1, r0, #24\n\t"                                                \
        "bne   1f\n\t"                                                         \
        "lsls  r0, #8\n\t"                                                     \
        "adds  r6, #8\n"                                                       \
        "1:\n\t"                                                               \
        "lsrs  r1, r0, #28\n\t"                                                \
        "bne   1f\n\t"                                                         \
        "lsls  r0, #4\n\t"                                                     \
        "adds  r6, #4\n"                                                       \
        "1:\n\t"                                                               \
        "lsrs  r1, r0, #30\n\t"                                                \
        "bne   1f\n\t"                                                         \
        "lsls  r0, #2\n\t"                                                     \
        "adds  r6, #2\n"                                                       \
        "1:\n\t"                                                               \
        "movs  r1, #1\n\t"                                                     \
        "lsls  r1, #30\n\t"                                                    \
        "lsrs  r1, r6\n\t"                         /* lo = 2^30 >> sh */      \
        "lsls  r2, r1, #1\n\t"                                                 \
        "adds  r2, r1\n\t"                                                     \
        "subs  r7, #12\n\t"                                                    \
        "stm   r7!, {r1, r2, r6}\n\t"                                          \
        "lsrs  r1, r6, #1\n\t"                                                 \
        "movs  r2, #16\n\t"                                                    \
        "subs  r2, r1\n\t"                                                     \
        "str   r2, [r7]\n\t"                       /* m = 16 - sh / 2 */      \
        "b     " S "f\n"                                                       \
        B ":\n\t"                                                              \
        "lsls  r0, r6\n"                           /* xs in [2^30, 2^32) */   \
        S ":\n\t"                                                              \
        "lsrs  r1, r0, #24\n\t"                                                \
        "lsls  r1, #1\n\t"                                                     \
        "add   r1, r8\n\t"                         /* &table[i], i = xs >> 24 - 64 */ \
        "ldrh  r2, [r1]\n\t"                       /* t0 */                   \
        "ldrh  r1, [r1, #2]\n\t"                   /* t1 */                   \
        "lsls  r0, #8\n\t"                                                     \
        "lsrs  r0, #16\n\t"                        /* f */                    \
        "subs  r1, r2, r1\n\t"                                                 \
        "muls  r1, r0\n\t"                                                     \
        "lsrs  r1, #16\n\t"                                                    \
        "subs  r2, r1\n\t"                                                     \
        "add   r2, r9\n\t"                                                     \
        "lsrs  r2, #1\n\t"                         /* y15 */                  \
        "ldm   r7!, {r6}\n\t"                      /* m */                    \
        "muls  r3, r2\n\t"                                                     \
        "asrs  r3, r6\n\t"                                                     \
        "muls  r4, r2\n\t"                                                     \
        "asrs  r4, r6\n\t"                                                     \
        "muls  r5, r2\n\t"                                                     \
        "asrs  r5, r6\n\t"

/* ql__pv_lerp of the vector at r7 (then stepped; the state's word at lo
 * holds QL__LERP_K): the unit vector in r3, r4, r5, r7 just past the state.
 * B, S, ZERO: unused (as QL__PM0_UNIT's, so the two are interchangeable;
 * an interpolated unit vector is never zero). */
#define QL__PM0_LERP(B, S, ZERO)                                               \
        QL__PM0_SQ                                 /* s, Q2.28 */             \
        "ldr   r1, [r7]\n\t"                       /* QL__LERP_K */            \
        "adds  r7, #16\n\t"                                                    \
        "subs  r1, r0\n\t"                                                     \
        "asrs  r1, r1, #14\n\t"                    /* f = (3 - s) / 2, Q1.15 */ \
        "muls  r3, r1\n\t"                                                     \
        "asrs  r3, r3, #14\n\t"                                                \
        "muls  r4, r1\n\t"                                                     \
        "asrs  r4, r4, #14\n\t"                                                \
        "muls  r5, r1\n\t"                                                     \
        "asrs  r5, r5, #14\n\t"

/* A vector's c at xl (r1) from its row values (r6, stepped on); r7 = the
 * state, then at lo. */
#define QL__PM0_START                                                          \
        "ldm   r7!, {r0, r2, r3}\n\t"              /* g */                    \
        "muls  r0, r1\n\t"                                                     \
        "muls  r2, r1\n\t"                                                     \
        "muls  r3, r1\n\t"                                                     \
        "ldm   r6!, {r4, r5}\n\t"                                              \
        "adds  r0, r4\n\t"                                                     \
        "adds  r2, r5\n\t"                                                     \
        "ldm   r6!, {r4}\n\t"                                                  \
        "adds  r3, r4\n\t"                                                     \
        "stm   r7!, {r0, r2, r3}\n\t"
/* Three row values (r0) plus their steps (r1), both stepped on. */
#define QL__PM0_DOWN                                                           \
        "ldm   r0!, {r2, r3, r4}\n\t"                                          \
        "ldm   r1!, {r5, r6, r7}\n\t"                                          \
        "adds  r2, r5\n\t"                                                     \
        "adds  r3, r6\n\t"                                                     \
        "adds  r4, r7\n\t"                                                     \
        "subs  r0, #12\n\t"                                                    \
        "stm   r0!, {r2, r3, r4}\n\t"
/* The pixel from the light terms r0, r1, r3 (R, G, B, Q5.27), r7 = amb:
 * plus ambient + 0x400, to Q16, the RGB565 fields (clamped at 88), stored
 * at pe + off; r1 = off after. */
#define QL__PM0_PACK(SWAP)                                                     \
        "ldm   r7!, {r2, r4, r5, r6}\n\t"          /* ambient + 0x400, pe */  \
        "adds  r0, r2\n\t"                                                     \
        "adds  r1, r4\n\t"                                                     \
        "adds  r3, r5\n\t"                                                     \
        "lsrs  r0, #11\n\t"                                                    \
        "lsrs  r1, #11\n\t"                                                    \
        "lsrs  r3, #11\n\t"                        /* Q16 channels */         \
        /* (31 v + 2^15) >> 16 as (62 v + 2^16) >> 17 (and 63 as 126), at     \
         * most 31, 63: one test of R | B | G >> 1 <= 31 */                    \
        "movs  r7, #62\n\t"                                                    \
        "muls  r0, r7\n\t"                                                     \
        "add   r0, r9\n\t"                                                     \
        "lsrs  r0, #17\n\t"                        /* R */                    \
        "muls  r3, r7\n\t"                                                     \
        "add   r3, r9\n\t"                                                     \
        "lsrs  r3, #17\n\t"                        /* B */                    \
        "movs  r5, #126\n\t"                                                   \
        "muls  r5, r1\n\t"                                                     \
        "add   r5, r9\n\t"                                                     \
        "lsrs  r5, #17\n\t"                        /* G */                    \
        "lsrs  r4, r5, #1\n\t"                                                 \
        "orrs  r4, r0\n\t"                                                     \
        "orrs  r4, r3\n\t"                                                     \
        "cmp   r4, #31\n\t"                                                    \
        "bls   18f\n\t"                                                        \
        "b     88f\n"                                                          \
        "18:\n\t"                                                              \
        "lsls  r0, #11\n\t"                                                    \
        "lsls  r5, #5\n\t"                                                     \
        "orrs  r0, r5\n\t"                                                     \
        "orrs  r0, r3\n\t"                                                     \
        SWAP                                                                   \
        "mov   r1, lr\n\t"                                                     \
        "strh  r0, [r6, r1]\n"
/* The clamp of the fields R (r0), B (r3), G (r5), back to 18. */
#define QL__PM0_CLAMP                                                          \
        "88:\n\t"                                                              \
        "cmp   r0, #31\n\t"                                                    \
        "bls   1f\n\t"                                                         \
        "movs  r0, #31\n"                                                      \
        "1:\n\t"                                                               \
        "cmp   r3, #31\n\t"                                                    \
        "bls   1f\n\t"                                                         \
        "movs  r3, #31\n"                                                      \
        "1:\n\t"                                                               \
        "cmp   r5, #63\n\t"                                                    \
        "bls   1f\n\t"                                                         \
        "movs  r5, #63\n"                                                      \
        "1:\n\t"                                                               \
        "b     18b\n"
/* The pixel packed and stored (label 17), the next one (label 19; back to
 * 10 while off < 0), then at the span's end (label 0) r0 = the block. */
#define QL__PM_NEXT(SWAP)                                                      \
        "17:\n\t"                                                              \
        QL__PM0_PACK(SWAP)                                                     \
        /* the next pixel (r1 = off) */                                        \
        "19:\n\t"                                                              \
        "add   r10, r11\n\t"                                                   \
        "adds  r1, #2\n\t"                                                     \
        "mov   lr, r1\n\t"                                                     \
        "beq   0f\n\t"                                                         \
        "b     10b\n"                                                          \
        /* the next row's values: row += gy, zrow += gzy */                    \
        "0:\n\t"                                                               \
        "mov   r0, r12\n\t"

/* A light's terms (r2 = N.L >> 15, r6 = S, r7 = its kd[3] then ks[3]):
 * kd nl15 + (ks S >> 1) per channel in r0, r1, r3 (r7 past ks). */
#define QL__PM_TERMS                                                           \
        "ldm   r7!, {r0, r1, r3}\n\t"              /* kd */                   \
        "muls  r0, r2\n\t"                                                     \
        "muls  r1, r2\n\t"                                                     \
        "muls  r3, r2\n\t"                                                     \
        "ldm   r7!, {r2, r4, r5}\n\t"              /* ks */                   \
        "muls  r2, r6\n\t"                                                     \
        "muls  r4, r6\n\t"                                                     \
        "muls  r5, r6\n\t"                                                     \
        "lsrs  r2, #1\n\t"                                                     \
        "lsrs  r4, #1\n\t"                                                     \
        "lsrs  r5, #1\n\t"                                                     \
        "adds  r0, r2\n\t"                                                     \
        "adds  r1, r4\n\t"                                                     \
        "adds  r3, r5\n\t"

/* A span function's exit (r1 = &zrow): zrow += gzy, r4-r11 restored, return. */
#define QL__PM_LEAVE                                                           \
        "ldm   r1!, {r2, r3}\n\t"                                              \
        "adds  r2, r3\n\t"                                                     \
        "subs  r1, #8\n\t"                                                     \
        "str   r2, [r1]\n\t"                                                   \
        QL__ASM_RESTORE

/* A span function's entry: r4-r11 and lr saved; r12 = the block (r0),
 * pe = rowp + 2 xr in r3, off = 2 (xl - xr) in lr, r4 = the block. */
#define QL__PM_ENTER                                                           \
        QL__ASM_SAVE                                                           \
        /* the span xl (r1) .. xr (r2) of the row at rowp (r3) */              \
        "mov   r12, r0\n\t"                                                    \
        "lsls  r2, #1\n\t"                                                     \
        "adds  r3, r2\n\t"                         /* pe = rowp + 2 xr */     \
        "lsls  r4, r1, #1\n\t"                                                 \
        "subs  r4, r2\n\t"                                                     \
        "mov   lr, r4\n\t"                         /* off = -2 n */           \
        "movs  r4, r0\n\t"

/* The span's z at xl (the block's gz at offset GZ and zrow at ZROW, from
 * r6; xl in r1), then a pixel's depth test (label 10; r1 = the pixel's
 * offset): a hidden pixel goes to 80, a visible one stores its depth and
 * goes on with r7 = the first vector's state. */
#define QL__PM_ZTEST(GZ, ZROW)                                                 \
        "ldr   r5, [r6, #" GZ "]\n\t"                                          \
        "mov   r11, r5\n\t"                        /* gz */                   \
        "muls  r5, r1\n\t"                                                     \
        "ldr   r4, [r6, #" ZROW "]\n\t"                                        \
        "adds  r4, r5\n\t"                                                     \
        "mov   r10, r4\n\t"                        /* z = zrow + xl gz */     \
        "mov   r1, lr\n"                                                       \
        /* a pixel (r1 = off): the depth test */                               \
        "10:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "ldm   r7!, {r3}\n\t"                      /* ze; r7 = first vector */ \
        "ldrh  r2, [r3, r1]\n\t"                                               \
        "mov   r0, r10\n\t"                                                    \
        "lsrs  r0, #8\n\t"                                                     \
        "cmp   r0, r2\n\t"                                                     \
        "blo   11f\n\t"                                                        \
        "b     80f\n"                                                          \
        "11:\n\t"                                                              \
        "strh  r0, [r3, r1]\n\t"

#define QL__PM0_ASM(SWAP, UN, UL)                                              \
    __asm__ volatile(                                                          \
        QL__PM_ENTER                                                           \
        "adds  r4, #204\n\t"                                                   \
        "str   r3, [r4]\n\t"                                                   \
        "ldr   r5, [r4, #12]\n\t"                                              \
        "mov   r8, r5\n\t"                         /* tabm */                 \
        "ldr   r5, [r4, #16]\n\t"                                              \
        "mov   r9, r5\n\t"                         /* 0x10000 */              \
        "ldr   r3, [r4, #20]\n\t"                                              \
        "adds  r3, r2\n\t"                                                     \
        "str   r3, [r0]\n\t"                       /* ze = zp + 2 xr */       \
        /* c = row + xl g (ql__pspan_start) for L, N, V */                     \
        "movs  r6, r4\n\t"                                                     \
        "adds  r6, #24\n\t"                        /* row */                  \
        "adds  r7, r0, #4\n\t"                     /* L */                    \
        QL__PM0_START                                                          \
        "adds  r7, #28\n\t"                                                    \
        QL__PM0_START                                                          \
        "adds  r7, #28\n\t"                                                    \
        QL__PM0_START                                                          \
        QL__PM_ZTEST("44", "36")                                               \
        /* L and N, N.L */                                                     \
        UL("21", "22", "81")                                                   \
        "stm   r7!, {r3, r4, r5}\n\t"              /* ul; r7 = N */           \
        UN("23", "24", "82")                                                   \
        "stm   r7!, {r3, r4, r5}\n\t"              /* un; r7 = V */           \
        "subs  r7, #64\n\t"                                                    \
        "ldm   r7!, {r0, r1, r2}\n\t"              /* ul */                   \
        "muls  r0, r3\n\t"                                                     \
        "muls  r1, r4\n\t"                                                     \
        "adds  r0, r1\n\t"                                                     \
        "muls  r2, r5\n\t"                                                     \
        "adds  r0, r2\n\t"                         /* N.L, Q2.30 */           \
        "cmp   r0, #0\n\t"                                                     \
        "bgt   12f\n\t"                                                        \
        "b     82f\n"                                                          \
        "12:\n\t"                                                              \
        "lsrs  r0, #15\n\t"                                                    \
        "adds  r7, #52\n\t"                        /* V */                    \
        "str   r0, [r7, #40]\n\t"                  /* nl15 */                 \
        /* V, L.V and N.V */                                                   \
        UL("25", "26", "84")                                                   \
        "subs  r7, #104\n\t"                                                   \
        "ldm   r7!, {r0, r1, r2}\n\t"              /* ul */                   \
        "muls  r0, r3\n\t"                                                     \
        "muls  r1, r4\n\t"                                                     \
        "adds  r0, r1\n\t"                                                     \
        "muls  r2, r5\n\t"                                                     \
        "adds  r0, r2\n\t"                         /* L.V */                  \
        "adds  r7, #40\n\t"                                                    \
        "ldm   r7!, {r1, r2, r6}\n\t"              /* un */                   \
        "muls  r1, r3\n\t"                                                     \
        "muls  r2, r4\n\t"                                                     \
        "adds  r1, r2\n\t"                                                     \
        "muls  r6, r5\n\t"                                                     \
        "adds  r1, r6\n\t"                         /* N.V */                  \
        "adds  r7, #40\n\t"                                                    \
        "ldm   r7!, {r2, r3, r4, r5, r6}\n\t"      /* nl15 xmax x0 scale pow */ \
        /* ql__spec_lookup of (nl15 (N.V >> 15) - (L.V >> 1)) >> 14 */         \
        "asrs  r1, #15\n\t"                                                    \
        "muls  r1, r2\n\t"                                                     \
        "asrs  r0, #1\n\t"                                                     \
        "subs  r1, r0\n\t"                                                     \
        "asrs  r1, #14\n\t"                        /* x15 */                  \
        "cmp   r1, r3\n\t"                                                     \
        "blt   13f\n\t"                                                        \
        "b     86f\n"                                                          \
        "13:\n\t"                                                              \
        "subs  r1, r4\n\t"                         /* t = x15 - pow_x0 */     \
        "bgt   14f\n\t"                                                        \
        "b     87f\n"                                                          \
        "14:\n\t"                                                              \
        "muls  r1, r5\n\t"                                                     \
        "lsrs  r1, #15\n\t"                        /* pos, Q7.8 */            \
        "lsrs  r3, r1, #8\n\t"                                                 \
        "cmp   r3, #127\n\t"                                                   \
        "bls   15f\n\t"                                                        \
        "b     86f\n"                                                          \
        "15:\n\t"                                                              \
        "uxtb  r1, r1\n\t"                                                     \
        "lsls  r3, #1\n\t"                                                     \
        "adds  r3, r6\n\t"                                                     \
        "ldrh  r4, [r3]\n\t"                                                   \
        "ldrh  r5, [r3, #2]\n\t"                                               \
        "subs  r5, r4\n\t"                                                     \
        "muls  r5, r1\n\t"                                                     \
        "lsrs  r5, #8\n\t"                                                     \
        "adds  r6, r4, r5\n"                       /* S */                    \
        /* the light's terms (r2 = nl15, r6 = S, r7 = kd) and the pixel */     \
        "16:\n\t"                                                              \
        QL__PM_TERMS                                                           \
        QL__PM_NEXT(SWAP)                                                      \
        "adds  r0, #228\n\t"                                                   \
        "movs  r1, r0\n\t"                                                     \
        "adds  r1, #36\n\t"                                                    \
        QL__PM0_DOWN                                                           \
        QL__PM0_DOWN                                                           \
        QL__PM0_DOWN                                                           \
        QL__PM_LEAVE                                                           \
        /* behind: the three vectors stepped (r7 = L) */                       \
        "80:\n\t"                                                              \
        QL__PM0_STEP                                                           \
        "adds  r7, #28\n\t"                                                    \
        QL__PM0_STEP                                                           \
        "adds  r7, #28\n\t"                                                    \
        QL__PM0_STEP                                                           \
        "mov   r1, lr\n\t"                                                     \
        "b     19b\n"                                                          \
        /* L zero: N and V stepped, the ambient pixel */                       \
        "81:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #56\n\t"                                                    \
        QL__PM0_STEP                                                           \
        "adds  r7, #28\n\t"                                                    \
        QL__PM0_STEP                                                           \
        "b     85f\n"                                                          \
        /* N zero or N.L <= 0: V stepped, the ambient pixel */                 \
        "82:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #108\n\t"                                                   \
        QL__PM0_STEP                                                           \
        "85:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #204\n\t"                                                   \
        "ldm   r7!, {r0, r4, r6}\n\t"              /* pe, ssat, ambpx */      \
        "mov   r1, lr\n\t"                                                     \
        "strh  r6, [r0, r1]\n\t"                                               \
        "b     19b\n"                                                          \
        /* V zero, or x^n = 0: S = 0, the diffuse term alone (r2 = nl15) */    \
        "84:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #148\n\t"                                                   \
        "ldm   r7!, {r2, r3, r4, r5, r6}\n\t"                                  \
        "87:\n\t"                                                              \
        "ldm   r7!, {r0, r1, r3}\n\t"              /* kd */                   \
        "muls  r0, r2\n\t"                                                     \
        "muls  r1, r2\n\t"                                                     \
        "muls  r3, r2\n\t"                                                     \
        "adds  r7, #12\n\t"                                                    \
        "b     17b\n"                                                          \
        /* a channel beyond 1.0: R, B at most 31, G at most 63 */              \
        QL__PM0_CLAMP                                                          \
        /* x^n saturated (r7 = kd) */                                          \
        "86:\n\t"                                                              \
        "ldr   r6, [r7, #40]\n\t"                  /* ssat */                 \
        "b     16b\n\t")

/* The span [xl, xr) of the row at rowp (its depth entries at b->zp) from
 * the block, which then holds the next row's values (RGB565; the _s
 * variant byte-swaps the pixels for RGB565_BE on a little-endian CPU).
 * Naked: the asm is the whole function. */
#define QL__PM_RUN_FNS(NAME, T, ASM, UN, UL)                                   \
    QL__NAKED static void NAME(T *b QL__UNUSED, int32_t xl QL__UNUSED,         \
                               int32_t xr QL__UNUSED, uint8_t *rowp QL__UNUSED) \
    {                                                                          \
        ASM("", UN, UL);                                                       \
    }                                                                          \
    QL__NAKED static void NAME##_s(T *b QL__UNUSED, int32_t xl QL__UNUSED,     \
                                   int32_t xr QL__UNUSED, uint8_t *rowp QL__UNUSED) \
    {                                                                          \
        ASM("rev16 r0, r0\n\t", UN, UL);                                       \
    }
/* N and the other vectors through the rsqrt table (QL__LERP_NONE), the
 * others interpolated unit vectors (_m, QL__LERP_BUT_N), all of them (_l) */
QL__PM_RUN_FNS(ql__pm0_run, ql__pm0, QL__PM0_ASM, QL__PM0_UNIT, QL__PM0_UNIT)
QL__PM_RUN_FNS(ql__pm0_run_m, ql__pm0, QL__PM0_ASM, QL__PM0_UNIT, QL__PM0_LERP)
QL__PM_RUN_FNS(ql__pm0_run_l, ql__pm0, QL__PM0_ASM, QL__PM0_LERP, QL__PM0_LERP)

/* The vectors of the block in the order the asm takes them: L, N, V. */
static const uint8_t ql__pm0_pv[3] = { 2, 0, 1 };

/* One vector's span state s[10] (g, c, lo, 3 lo, sh, m as the asm blocks
 * lay them out; c is set per span) and its row values at `row` (ql__pvec_row's
 * plus 2^31) and row steps. */
static void ql__pm_vec(uint32_t s[10], uint32_t rv[3], uint32_t gv[3], const ql__pvec *pv, int32_t row)
{
    unsigned j;
    for (j = 0; j < 3; j++) {
        const ql__plane *q = &pv->pl[j];
        s[j] = q->gx << 6;
        rv[j] = ((q->a + (uint32_t)row * q->gy) << 6) + 0x00008000u;
        gv[j] = q->gy << 6;
    }
    s[6] = pv->lo0;
    s[7] = 3u * s[6];
    s[8] = pv->sh0;
    s[9] = 16u - pv->sh0 / 2u;
}

/* The power table's parameters into block B (both blocks name their
 * fields alike). */
#define QL__PM_POW(B, P)                                                       \
    do {                                                                       \
        (B)->xmax = (P)->spec_const ? INT32_MIN : 0x8000;                      \
        (B)->x0 = (P)->pow_x0;                                                 \
        (B)->scale = (P)->pow_scale;                                           \
        (B)->pow = (uint32_t)(uintptr_t)(P)->pow_table;                        \
        (B)->ssat = (P)->spec_const ? 65535u : (P)->pow_table[QL_PREP_POW_SIZE - 1]; \
    } while (0)

/* The ambient term, the depth plane at row ROW and the constants of block B. */
#define QL__PM_TRI(B, T, P, ROW)                                               \
    do {                                                                       \
        (B)->ambpx = ql__pm_ambient(T, P, (B)->amb);                           \
        (B)->gz = (T)->z.gx;                                                   \
        (B)->k10000 = 0x10000u;                                                \
        (B)->tabm = (uint32_t)(uintptr_t)ql__rsqrt_table - 128u;               \
        (B)->zrow = (T)->z.a + (uint32_t)(ROW) * (T)->z.gy;                    \
        (B)->gzy = (T)->z.gy;                                                  \
    } while (0)

/* The ambient sums as the asm blocks start them (amb + 0x400, modulo
 * 2^32) and the RGB565 pixel of the ambient term alone (byte-swapped for
 * RGB565_BE on a little-endian CPU). */
static uint32_t ql__pm_ambient(const ql__tri *t, const ql_shade_prep *p, uint32_t amb[3])
{
    uint32_t c[3], px;
    unsigned k;
    for (k = 0; k < 3; k++) {
        amb[k] = (uint32_t)p->ambient[k] + 0x400u;
        c[k] = (uint32_t)ql__shade_channel_u((uint32_t)p->ambient[k]);
    }
    px = ((31u * c[0] + 32768u) >> 16) << 11 | ((63u * c[1] + 32768u) >> 16) << 5 |
         ((31u * c[2] + 32768u) >> 16);
    return t->swap ? ql__swap16(px) : px;
}

/* The triangle's constants in the block and the row values at row `row`
 * (once a triangle; the exponent states then carry from span to span). */
QL__ALWAYS_INLINE void ql__pm0_init(ql__pm0 *b, const ql__tri *t, int32_t row)
{
    const ql_shade_prep *p = t->st->prep;
    const ql_prep_light *pl = &p->light[0];
    uint32_t *s[3];
    unsigned k;
    s[0] = b->l;
    s[1] = b->n;
    s[2] = b->v;
    for (k = 0; k < 3; k++)
        ql__pm_vec(s[k], &b->row[3u * k], &b->gy[3u * k], &t->u.pi.pv[ql__pm0_pv[k]], row);
    QL__PM_POW(b, p);
    for (k = 0; k < 3; k++) {
        b->kd[k] = (uint32_t)pl->kd[k];
        b->ks[k] = (uint32_t)pl->ks[k];
    }
    QL__PM_TRI(b, t, p, row);
}

/* The next row's values (ql__pvec_down's steps) for a row without a span
 * (the asm steps those it draws). */
#define QL__PM_DOWN_FN(NAME, T, N)                                             \
    QL__ALWAYS_INLINE void NAME(T *b)                                          \
    {                                                                          \
        unsigned k;                                                            \
        for (k = 0; k < (N); k++)                                              \
            b->row[k] += b->gy[k];                                             \
        b->zrow += b->gzy;                                                     \
    }
QL__PM_DOWN_FN(ql__pm0_down, ql__pm0, 9u)

/* The asm span of t's lerp mode and byte order for block type T (RUN the
 * functions' stem), picked once a walk: ql__span_pinc(t, y, xl, xr, rowp,
 * zp, 3 or 4, true, t's lerp mode) for the RGB565 formats with the depth
 * test, no dither or gamma, the same pixels and depth (the block's zp set
 * by the walk). */
#define QL__PM_PICK_FN(NAME, FN, T, RUN)                                       \
    typedef void (*FN)(T *, int32_t, int32_t, uint8_t *);                      \
    QL_INLINE FN NAME(const ql__tri *t)                                        \
    {                                                                          \
        switch (t->u.pi.lerp) {                                                \
        case QL__LERP_ALL: return t->swap ? RUN##_l_s : RUN##_l;               \
        case QL__LERP_BUT_N: return t->swap ? RUN##_m_s : RUN##_m;             \
        default: return t->swap ? RUN##_s : RUN;                               \
        }                                                                      \
    }
QL__PM_PICK_FN(ql__pm0_pick, ql__pm0_fn, ql__pm0, ql__pm0_run)

/*
 * The same for two point lights and a local viewer (QL__K_PINC4: N, V =
 * E - P, L1, L2): N, then L1 and L2 with their N.L (a zero L: 0, the light
 * skipped), V only when some N.L > 0 (zero: S = 0 for both lights), then
 * per light with N.L > 0 its diffuse and specular terms (the same
 * arithmetic as above, ql__shade_light_c without the cap: the sums modulo
 * 2^32 as the C's), light 1's terms held on the stack and added to light
 * 2's.  The same registers as ql__pm0.
 */
typedef struct {
    uint32_t ze;           /*   0 */
    uint32_t n[10];        /*   4: N: g[3], c[3] - 2^31, lo, 3 lo, sh, m */
    int32_t  un[3];        /*  44 */
    uint32_t v[10];        /*  56: V */
    int32_t  uv[3];        /*  96 */
    int32_t  nv15;         /* 108: N.V >> 15 */
    uint32_t ssat;         /* 112: spec_const ? 65535 : pow_table[128] */
    int32_t  xmax;         /* 116: spec_const ? INT32_MIN : 0x8000 */
    int32_t  x0;           /* 120 */
    uint32_t scale;        /* 124 */
    uint32_t pow;          /* 128 */
    uint32_t spare[3];     /* 132: (unused; the offsets below are the asm's) */
    uint32_t amb[3];       /* 144: ambient + 0x400 (modulo 2^32) */
    uint32_t pe;           /* 156 */
    uint32_t ambpx;        /* 160 */
    uint32_t l1[10];       /* 164: L1 */
    int32_t  ul1[3];       /* 204 */
    int32_t  d1;           /* 216: N.L1 (0: a zero L1) */
    uint32_t kd1[3];       /* 220 */
    uint32_t ks1[3];       /* 232 */
    uint32_t l2[10];       /* 244: L2 */
    int32_t  ul2[3];       /* 284 */
    int32_t  d2;           /* 296 */
    uint32_t kd2[3];       /* 300 */
    uint32_t ks2[3];       /* 312 */
    uint32_t tabm;         /* 324 */
    uint32_t k10000;       /* 328 */
    uint32_t zp;           /* 332 */
    uint32_t row[12];      /* 336: N, V, L1, L2 */
    uint32_t gy[12];       /* 384 */
    uint32_t zrow, gzy;    /* 432 */
    uint32_t gz;           /* 440 */
} ql__pm4;

typedef char ql__pm4_chk[offsetof(ql__pm4, n) == 4 && offsetof(ql__pm4, un) == 44 &&
                         offsetof(ql__pm4, v) == 56 && offsetof(ql__pm4, uv) == 96 &&
                         offsetof(ql__pm4, nv15) == 108 && offsetof(ql__pm4, ssat) == 112 &&
                         offsetof(ql__pm4, pow) == 128 &&
                         offsetof(ql__pm4, amb) == 144 && offsetof(ql__pm4, pe) == 156 &&
                         offsetof(ql__pm4, ambpx) == 160 && offsetof(ql__pm4, l1) == 164 &&
                         offsetof(ql__pm4, ul1) == 204 && offsetof(ql__pm4, d1) == 216 &&
                         offsetof(ql__pm4, l2) == 244 && offsetof(ql__pm4, ul2) == 284 &&
                         offsetof(ql__pm4, d2) == 296 && offsetof(ql__pm4, tabm) == 324 &&
                         offsetof(ql__pm4, row) == 336 && offsetof(ql__pm4, gy) == 384 &&
                         offsetof(ql__pm4, zrow) == 432 && offsetof(ql__pm4, gz) == 440 ? 1 : -1];

/* N.L (or N.V) in r0 of the unit vector r3-r5 and un (r6 = the block). */
#define QL__PM4_DOTN                                                           \
        "mov   r6, r12\n\t"                                                    \
        "adds  r6, #44\n\t"                                                    \
        "ldm   r6!, {r0, r1, r2}\n\t"                                          \
        "muls  r0, r3\n\t"                                                     \
        "muls  r1, r4\n\t"                                                     \
        "adds  r0, r1\n\t"                                                     \
        "muls  r2, r5\n\t"                                                     \
        "adds  r0, r2\n\t"
/* A light's terms in r0, r1, r3 (r7 = its ul, d, kd, ks); d <= 0: to SKIP
 * (far). */
#define QL__PM4_LIGHT(SKIP)                                                    \
        "ldm   r7!, {r3, r4, r5}\n\t"              /* ul */                   \
        "ldm   r7!, {r2}\n\t"                      /* d; r7 = kd */           \
        "cmp   r2, #0\n\t"                                                     \
        "bgt   1f\n\t"                                                         \
        "b     " SKIP "f\n"                                                    \
        "1:\n\t"                                                               \
        "lsrs  r2, #15\n\t"                        /* nl15 */                 \
        "mov   r6, r12\n\t"                                                    \
        "ldr   r0, [r6, #96]\n\t"                                              \
        "muls  r3, r0\n\t"                                                     \
        "ldr   r0, [r6, #100]\n\t"                                             \
        "muls  r4, r0\n\t"                                                     \
        "adds  r3, r4\n\t"                                                     \
        "ldr   r0, [r6, #104]\n\t"                                             \
        "muls  r5, r0\n\t"                                                     \
        "adds  r3, r5\n\t"                         /* L.V */                  \
        "ldr   r1, [r6, #108]\n\t"                 /* N.V >> 15 */            \
        "muls  r1, r2\n\t"                                                     \
        "asrs  r3, #1\n\t"                                                     \
        "subs  r1, r3\n\t"                                                     \
        "asrs  r1, #14\n\t"                        /* x15 */                  \
        "adds  r6, #112\n\t"                                                   \
        "ldm   r6!, {r0, r3, r4, r5}\n\t"          /* ssat xmax x0 scale */   \
        "cmp   r1, r3\n\t"                                                     \
        "bge   4f\n\t"                                                         \
        "subs  r1, r4\n\t"                         /* t = x15 - pow_x0 */     \
        "ble   2f\n\t"                                                         \
        "muls  r1, r5\n\t"                                                     \
        "lsrs  r1, #15\n\t"                        /* pos, Q7.8 */            \
        "lsrs  r3, r1, #8\n\t"                                                 \
        "cmp   r3, #127\n\t"                                                   \
        "bhi   4f\n\t"                                                         \
        "uxtb  r1, r1\n\t"                                                     \
        "ldr   r6, [r6]\n\t"                       /* pow */                  \
        "lsls  r3, #1\n\t"                                                     \
        "adds  r3, r6\n\t"                                                     \
        "ldrh  r4, [r3]\n\t"                                                   \
        "ldrh  r5, [r3, #2]\n\t"                                               \
        "subs  r5, r4\n\t"                                                     \
        "muls  r5, r1\n\t"                                                     \
        "lsrs  r5, #8\n\t"                                                     \
        "adds  r6, r4, r5\n\t"                     /* S */                    \
        "b     3f\n"                                                           \
        "2:\n\t"                                                               \
        "movs  r6, #0\n\t"                                                     \
        "b     3f\n"                                                           \
        "4:\n\t"                                                               \
        "movs  r6, r0\n"                                                       \
        "3:\n\t"                                                               \
        QL__PM_TERMS
/* The diffuse term of a light with d > 0 (r7 = its d) added to r0, r1, r3. */
#define QL__PM4_DIFF                                                           \
        "ldm   r7!, {r2}\n\t"                                                  \
        "cmp   r2, #0\n\t"                                                     \
        "ble   1f\n\t"                                                         \
        "lsrs  r2, #15\n\t"                                                    \
        "ldm   r7!, {r4, r5, r6}\n\t"                                          \
        "muls  r4, r2\n\t"                                                     \
        "muls  r5, r2\n\t"                                                     \
        "muls  r6, r2\n\t"                                                     \
        "adds  r0, r4\n\t"                                                     \
        "adds  r1, r5\n\t"                                                     \
        "adds  r3, r6\n"                                                       \
        "1:\n\t"
#define QL__PM4_ASM(SWAP, UN, UL)                                              \
    __asm__ volatile(                                                          \
        QL__PM_ENTER                                                           \
        "adds  r4, #156\n\t"                                                   \
        "str   r3, [r4]\n\t"                                                   \
        "adds  r4, #168\n\t"                       /* tabm */                 \
        "ldm   r4!, {r5, r6, r7}\n\t"              /* tabm, 0x10000, zp */    \
        "mov   r8, r5\n\t"                                                     \
        "mov   r9, r6\n\t"                                                     \
        "adds  r7, r2\n\t"                                                     \
        "str   r7, [r0]\n\t"                       /* ze = zp + 2 xr */       \
        /* c = row + xl g for N, V, L1, L2 */                                  \
        "movs  r6, r4\n\t"                         /* row */                  \
        "adds  r7, r0, #4\n\t"                     /* N */                    \
        QL__PM0_START                                                          \
        "adds  r7, #28\n\t"                                                    \
        QL__PM0_START                                                          \
        "adds  r7, #84\n\t"                                                    \
        QL__PM0_START                                                          \
        "adds  r7, #56\n\t"                                                    \
        QL__PM0_START                                                          \
        QL__PM_ZTEST("56", "48")                                               \
        /* N; L1, L2 and their N.L */                                          \
        UN("21", "22", "81")                                                   \
        "stm   r7!, {r3, r4, r5}\n\t"              /* un; r7 = V */           \
        "adds  r7, #108\n\t"                       /* L1 */                   \
        UL("23", "24", "82")                                                   \
        "stm   r7!, {r3, r4, r5}\n\t"              /* ul1; r7 = d1 */         \
        QL__PM4_DOTN                                                           \
        "str   r0, [r7]\n"                                                     \
        "12:\n\t"                                                              \
        "adds  r7, #28\n\t"                        /* L2 */                   \
        UL("25", "26", "83")                                                   \
        "stm   r7!, {r3, r4, r5}\n\t"              /* ul2; r7 = d2 */         \
        QL__PM4_DOTN                                                           \
        "str   r0, [r7]\n"                                                     \
        "13:\n\t"                                                              \
        "cmp   r0, #0\n\t"                                                     \
        "bgt   14f\n\t"                                                        \
        "mov   r6, r12\n\t"                                                    \
        "adds  r6, #216\n\t"                                                   \
        "ldr   r1, [r6]\n\t"                       /* d1 */                   \
        "cmp   r1, #0\n\t"                                                     \
        "bgt   14f\n\t"                                                        \
        "b     84f\n"                                                          \
        /* V and N.V */                                                        \
        "14:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #56\n\t"                                                    \
        UL("27", "28", "86")                                                   \
        "stm   r7!, {r3, r4, r5}\n\t"              /* uv; r7 = nv15 */        \
        QL__PM4_DOTN                                                           \
        "asrs  r0, #15\n\t"                                                    \
        "str   r0, [r7]\n\t"                                                   \
        /* light 1's terms pushed, 0 when it is skipped */                     \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #204\n\t"                                                   \
        QL__PM4_LIGHT("30")                                                    \
        "31:\n\t"                                                              \
        "push  {r0, r1, r3}\n\t"                                               \
        /* light 2's, plus light 1's */                                        \
        "adds  r7, #40\n\t"                       /* ul2 */                  \
        QL__PM4_LIGHT("32")                                                    \
        "pop   {r2, r4, r5}\n\t"                                               \
        "adds  r0, r2\n\t"                                                     \
        "adds  r1, r4\n\t"                                                     \
        "adds  r3, r5\n\t"                                                     \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #144\n"                                                     \
        /* the pixel (r7 = amb) */                                             \
        QL__PM_NEXT(SWAP)                                                      \
        "adds  r0, #255\n\t"                                                   \
        "adds  r0, #(336 - 255)\n\t"                                           \
        "movs  r1, r0\n\t"                                                     \
        "adds  r1, #48\n\t"                                                    \
        QL__PM0_DOWN                                                           \
        QL__PM0_DOWN                                                           \
        QL__PM0_DOWN                                                           \
        QL__PM0_DOWN                                                           \
        QL__PM_LEAVE                                                           \
        /* light 1 skipped: 0, r7 = L2's state (ul2 at + 40) */                \
        "30:\n\t"                                                              \
        "movs  r0, #0\n\t"                                                     \
        "movs  r1, #0\n\t"                                                     \
        "movs  r3, #0\n\t"                                                     \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #244\n\t"                                                   \
        "b     31b\n"                                                          \
        /* light 2 skipped: light 1's terms alone */                           \
        "32:\n\t"                                                              \
        "pop   {r0, r1, r3}\n\t"                                               \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #144\n\t"                                                   \
        "b     17b\n"                                                          \
        /* behind: the four vectors stepped (r7 = N) */                        \
        "80:\n\t"                                                              \
        QL__PM0_STEP                                                           \
        "adds  r7, #28\n\t"                                                    \
        QL__PM0_STEP                                                           \
        "adds  r7, #84\n\t"                                                    \
        QL__PM0_STEP                                                           \
        "adds  r7, #56\n\t"                                                    \
        QL__PM0_STEP                                                           \
        "mov   r1, lr\n\t"                                                     \
        "b     19b\n"                                                          \
        /* L1 zero: d1 = 0 */                                                  \
        "82:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #216\n\t"                                                   \
        "movs  r0, #0\n\t"                                                     \
        "str   r0, [r7]\n\t"                                                   \
        "b     12b\n"                                                          \
        /* L2 zero: d2 = 0 */                                                  \
        "83:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #255\n\t"                                                   \
        "adds  r7, #(296 - 255)\n\t"                                           \
        "movs  r0, #0\n\t"                                                     \
        "str   r0, [r7]\n\t"                                                   \
        "b     13b\n"                                                          \
        /* no light faces: V stepped, the ambient pixel */                     \
        "84:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #56\n\t"                                                    \
        QL__PM0_STEP                                                           \
        "85:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #156\n\t"                                                   \
        "ldm   r7!, {r0, r6}\n\t"                  /* pe, ambpx */            \
        "mov   r1, lr\n\t"                                                     \
        "strh  r6, [r0, r1]\n\t"                                               \
        "b     19b\n"                                                          \
        /* N zero: V, L1, L2 stepped, the ambient pixel */                     \
        "81:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #56\n\t"                                                    \
        QL__PM0_STEP                                                           \
        "adds  r7, #84\n\t"                                                    \
        QL__PM0_STEP                                                           \
        "adds  r7, #56\n\t"                                                    \
        QL__PM0_STEP                                                           \
        "b     85b\n"                                                          \
        /* V zero: S = 0, the diffuse terms alone */                           \
        "86:\n\t"                                                              \
        "movs  r0, #0\n\t"                                                     \
        "movs  r1, #0\n\t"                                                     \
        "movs  r3, #0\n\t"                                                     \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #216\n\t"                                                   \
        QL__PM4_DIFF                                                           \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #255\n\t"                                                   \
        "adds  r7, #(296 - 255)\n\t"                                           \
        QL__PM4_DIFF                                                           \
        "mov   r7, r12\n\t"                                                    \
        "adds  r7, #144\n\t"                                                   \
        "b     17b\n"                                                          \
        QL__PM0_CLAMP)

QL__PM_RUN_FNS(ql__pm4_run, ql__pm4, QL__PM4_ASM, QL__PM0_UNIT, QL__PM0_UNIT)
QL__PM_RUN_FNS(ql__pm4_run_m, ql__pm4, QL__PM4_ASM, QL__PM0_UNIT, QL__PM0_LERP)
QL__PM_RUN_FNS(ql__pm4_run_l, ql__pm4, QL__PM4_ASM, QL__PM0_LERP, QL__PM0_LERP)

/* ql__pm0_init for two lights: the vectors in pv's order N, V, L1, L2. */
QL__ALWAYS_INLINE void ql__pm4_init(ql__pm4 *b, const ql__tri *t, int32_t row)
{
    const ql_shade_prep *p = t->st->prep;
    uint32_t *s[4], *kd[2], *ks[2];
    unsigned k, j;
    s[0] = b->n;
    s[1] = b->v;
    s[2] = b->l1;
    s[3] = b->l2;
    kd[0] = b->kd1;
    kd[1] = b->kd2;
    ks[0] = b->ks1;
    ks[1] = b->ks2;
    for (k = 0; k < 4; k++)
        ql__pm_vec(s[k], &b->row[3u * k], &b->gy[3u * k], &t->u.pi.pv[k], row);
    QL__PM_POW(b, p);
    for (k = 0; k < 3; k++) {
        for (j = 0; j < 2; j++) {
            kd[j][k] = (uint32_t)p->light[j].kd[k];
            ks[j][k] = (uint32_t)p->light[j].ks[k];
        }
    }
    QL__PM_TRI(b, t, p, row);
}

QL__PM_DOWN_FN(ql__pm4_down, ql__pm4, 12u)

QL__PM_PICK_FN(ql__pm4_pick, ql__pm4_fn, ql__pm4, ql__pm4_run)
#endif

/* The row walk of one triangle: two edges, the middle row where the short
 * side changes, and the band's rows [ra, rb). */
typedef struct {
    ql__edge el, es;           /* long edge v0-v2, short edge v0-v1 then v1-v2 */
    int32_t ra, rm, rb;
    int32_t xm, ym, xb, yb;    /* v1 and v2, to start v1-v2 at row rm */
    bool longleft;
} ql__walk;

/* (the Phong kinds of one lerp mode each: ...M for QL__LERP_BUT_N, ...L
 * for QL__LERP_ALL) */
enum { QL__K_FLAT, QL__K_G565, QL__K_G888, QL__K_GANY, QL__K_PHONG, QL__K_PINC, QL__K_PINC3, QL__K_PINC4,
       QL__K_PINC3M, QL__K_PINC4M, QL__K_PINC3L, QL__K_PINC4L, QL__K_G565Z, QL__K_G565ZS, QL__K_FLATZ,
       QL__K_PINC3M0, QL__K_PINC4M0 };

QL__ALWAYS_INLINE uint32_t ql__walk_rows(ql__tri *t, ql__walk *w, int kind)
{
    const ql__bandv *v = t->v;
    ql__edge *lft = w->longleft ? &w->el : &w->es, *rgt = w->longleft ? &w->es : &w->el;
    int32_t row = w->ra, vw = v->w;
    size_t stride = v->stride;
    uint8_t *rowp = v->pix + (size_t)(row - v->y0) * stride;
    uint16_t *zp = v->depth ? v->depth + (size_t)(row - v->y0) * (size_t)vw : 0;
    uint32_t n = 0;
    /* Row values at column 0 (stepped by gy: the same bits as ql__plane_at). */
    const bool lean = kind == QL__K_G565Z || kind == QL__K_G565ZS || kind == QL__K_FLATZ;
    const bool pinc3 = kind == QL__K_PINC3 || kind == QL__K_PINC3M || kind == QL__K_PINC3L;
    const bool pinc4 = kind == QL__K_PINC4 || kind == QL__K_PINC4M || kind == QL__K_PINC4L;
    const bool pinc = kind == QL__K_PINC || pinc3 || pinc4;
#if QL__ASM_M0
    ql__pm0 pm;               /* QL__K_PINC3M0: the asm span's block, its own row values */
    ql__pm4 pm4;              /* QL__K_PINC4M0 */
    ql__pm0_fn run0 = 0;      /* (the asm span of the triangle's lerp mode) */
    ql__pm4_fn run4 = 0;
    const bool pm0k = kind == QL__K_PINC3M0, pm4k = kind == QL__K_PINC4M0;
    if (pm0k) {
        ql__pm0_init(&pm, t, row);
        run0 = ql__pm0_pick(t);
    }
    if (pm4k) {
        ql__pm4_init(&pm4, t, row);
        run4 = ql__pm4_pick(t);
    }
#endif
    if (kind == QL__K_FLAT || kind == QL__K_G565 || lean)
        t->yz = t->z.a + (uint32_t)row * t->z.gy;
    if (pinc) {
        unsigned i;
        for (i = 0; i < t->u.pi.pnv; i++)
            ql__pvec_row(&t->u.pi.pv[i], row);
    }
    if (kind == QL__K_G565 || kind == QL__K_G565Z || kind == QL__K_G565ZS) {
        t->yc[0] = t->u.ch[0].a + (uint32_t)row * t->u.ch[0].gy;
        t->yc[1] = t->u.ch[1].a + (uint32_t)row * t->u.ch[1].gy;
        t->yc[2] = t->u.ch[2].a + (uint32_t)row * t->u.ch[2].gy;
    }
    for (;;) {
        int32_t xl = lft->f, xr = rgt->f;
        if (!lean) {
            if (xl < 0) xl = 0;
            if (xr > vw) xr = vw;
        }
        if (xl < xr) {
            n += (uint32_t)(xr - xl);
            switch (kind) {
            case QL__K_G565Z: ql__span_g565z(t, xl, xr, rowp, zp, false); break;
            case QL__K_G565ZS: ql__span_g565z(t, xl, xr, rowp, zp, true); break;
            case QL__K_FLATZ: ql__span_flat16z(t, xl, xr, rowp, zp); break;
            case QL__K_G565: ql__span_g565(t, row, xl, xr, rowp, zp); break;
            case QL__K_G888: ql__span_g888(t, row, xl, xr, rowp, zp); break;
            case QL__K_GANY: ql__span_gany(t, row, xl, xr, rowp, zp); break;
            case QL__K_PHONG: ql__span_phong(t, row, xl, xr, rowp, zp); break;
            case QL__K_PINC: ql__span_pinc(t, row, xl, xr, rowp, zp, t->u.pi.pnv, false, t->u.pi.lerp); break;
            case QL__K_PINC3: ql__span_pinc(t, row, xl, xr, rowp, zp, 3, true, QL__LERP_NONE); break;
            case QL__K_PINC4: ql__span_pinc(t, row, xl, xr, rowp, zp, 4, true, QL__LERP_NONE); break;
            case QL__K_PINC3M: ql__span_pinc(t, row, xl, xr, rowp, zp, 3, true, QL__LERP_BUT_N); break;
            case QL__K_PINC4M: ql__span_pinc(t, row, xl, xr, rowp, zp, 4, true, QL__LERP_BUT_N); break;
            case QL__K_PINC3L: ql__span_pinc(t, row, xl, xr, rowp, zp, 3, true, QL__LERP_ALL); break;
            case QL__K_PINC4L: ql__span_pinc(t, row, xl, xr, rowp, zp, 4, true, QL__LERP_ALL); break;
#if QL__ASM_M0
            case QL__K_PINC3M0:
                pm.zp = (uint32_t)(uintptr_t)zp;
                run0(&pm, xl, xr, rowp);
                break;
            case QL__K_PINC4M0:
                pm4.zp = (uint32_t)(uintptr_t)zp;
                run4(&pm4, xl, xr, rowp);
                break;
#endif
            default:
                if (v->dither) {
                    int32_t k;
                    for (k = 0; k < 4; k++)
                        t->flat[(uint32_t)(xl + k) & 3u] = ql__pack(v, t->st->flat_color, xl + k, row);
                }
                ql__span_flat(t, row, xl, xr, rowp, zp);
                break;
            }
        }
#if QL__ASM_M0
        else if (pm0k) {
            ql__pm0_down(&pm);
        } else if (pm4k) {
            ql__pm4_down(&pm4);
        }
#endif
        if (++row >= w->rb)
            break;
        ql__edge_step(&w->el);
        if (row == w->rm)
            ql__edge_init(&w->es, w->xm, w->ym, w->xb, w->yb, row);
        else
            ql__edge_step(&w->es);
        rowp += stride;
        if (lean || zp)
            zp += vw;
        if (kind == QL__K_FLAT || kind == QL__K_G565 || lean)
            t->yz += t->z.gy;
        if (pinc) {
            unsigned i, nv = pinc3 ? 3u : pinc4 ? 4u : t->u.pi.pnv;
            for (i = 0; i < nv; i++)
                ql__pvec_down(&t->u.pi.pv[i]);
        }
        if (kind == QL__K_G565 || kind == QL__K_G565Z || kind == QL__K_G565ZS) {
            t->yc[0] += t->u.ch[0].gy;
            t->yc[1] += t->u.ch[1].gy;
            t->yc[2] += t->u.ch[2].gy;
        }
    }
    return n;
}

static QL__NOINLINE uint32_t ql__rows_flat(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_FLAT); }
static QL__NOINLINE uint32_t ql__rows_g565(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_G565); }
#if !QL__ASM_M0
/* (armv6-m: ql__rows_g565m0 and ql__rows_flatm0 below) */
static QL__NOINLINE uint32_t ql__rows_flatz(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_FLATZ); }
static QL__NOINLINE uint32_t ql__rows_g565z(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_G565Z); }
static QL__NOINLINE uint32_t ql__rows_g565zs(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_G565ZS); }
#endif
static QL__NOINLINE uint32_t ql__rows_g888(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_G888); }
static QL__NOINLINE uint32_t ql__rows_gany(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_GANY); }
static QL__NOINLINE uint32_t ql__rows_phong(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_PHONG); }
static QL__NOINLINE uint32_t ql__rows_pinc(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_PINC); }
static QL__NOINLINE uint32_t ql__rows_pinc3(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_PINC3); }
static QL__NOINLINE uint32_t ql__rows_pinc4(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_PINC4); }
#if !QL__ASM_M0
static QL__NOINLINE uint32_t ql__rows_pinc3m(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_PINC3M); }
static QL__NOINLINE uint32_t ql__rows_pinc4m(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_PINC4M); }
static QL__NOINLINE uint32_t ql__rows_pinc3l(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_PINC3L); }
static QL__NOINLINE uint32_t ql__rows_pinc4l(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_PINC4L); }
#endif
#if QL__ASM_M0
static QL__NOINLINE uint32_t ql__rows_pinc3m0(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_PINC3M0); }
static QL__NOINLINE uint32_t ql__rows_pinc4m0(ql__tri *t, ql__walk *w) { return ql__walk_rows(t, w, QL__K_PINC4M0); }
#endif

#if QL__ASM_M0
/*
 * The lean RGB565 Gouraud row walk (QL__K_G565Z / QL__K_G565ZS) in Thumb-1
 * for armv6-m, and the flat one (QL__K_FLATZ) below.  GCC's code for
 * ql__walk_rows spent about 112 instructions a row around the pixel loop
 * (it reloads t, steps the edges and the row values in memory, recomputes
 * r, g, b, z at xl with four multiplies); this one about 45 (make
 * profile-mcu, sphere Gouraud frame), for about 130 more a triangle in
 * set-up (the walk pays for itself from two rows a triangle):
 *
 * - the row values are kept at the span's first pixel (xl, row) with the
 *   rounding bias folded in, and stepped along the left edge with one add
 *   each: from row to row xl moves by s or s + 1 columns (the edge's carry),
 *   so the value changes by gy + s gx or gy + (s + 1) gx, both computed once
 *   a run (dv[0], dv[1]).  Modulo 2^32 this is exactly the value the C walk
 *   computes at (xl, row), so the same pixels;
 * - G is kept as gw = (g + bias) << 10 (linear, so it steps the same way);
 * - an edge keeps w = ~r instead of r (r in [0, d)): r - t < 0 exactly when
 *   w + t carries, so the step is adds / bcc / adds (adcs and subs d on a
 *   carry), and ldm / stm move the five words of an edge at once;
 * - the state is one block (ql__lrow, in the caller's frame) addressed from
 *   one register, the per-triangle constants of the pixel loop stay in
 *   r9-r11, the depth row in lr; the pixel's byte distance from its depth
 *   entry is constant (the walk is used only when the band's stride is 2 w).
 *
 * A run stops after `count` rows (the middle row rm starts a new short edge;
 * ql__rows_m0 restarts it from C); its first row enters after the step, with
 * the values as set up.  Registers in the pixel loop as in QL__G565_ASM:
 * zq r0, t1 r1, rb r2, t2 r3, gw r4, z r5, d1 r6, d2 r7, ze r8, grb r9,
 * ggw r10, gz r11; the block in r12.  r8-r11 are saved and restored, so a
 * build that reserves one of them (-ffixed-r9, -msingle-pic-base) must set
 * QL_CONFIG_RASTER_ASM 0.
 */
typedef struct {
    uint32_t e[2][5];      /*   0: left, right edge: s, t, d, f, ~r */
    uint32_t val[4];       /*  40: R, B, GW, Z at (xl, row), biased */
    uint32_t dv[2][4];     /*  56: row steps: left edge's carry clear, set */
    uint32_t zrow;         /*  88: address of the row's depth entries */
    uint32_t vw2;          /*  92: depth row bytes */
    uint32_t d1;           /*  96: pixel address minus depth address */
    uint32_t count;        /* 100: rows left in this run (at least 1) */
    uint32_t nacc;         /* 104: -2 x the pixels in spans */
    uint32_t row;          /* 108: the first row of the run */
} ql__lrow;

/* The asm below reads the edges and planes at these offsets. */
typedef char ql__lrow_chk[offsetof(ql__edge, f) == 0 && offsetof(ql__edge, d) == 16 &&
                          offsetof(ql__tri, z) == 8 && offsetof(ql__tri, grb) == 40 &&
                          offsetof(ql__tri, ggw) == 44 && offsetof(ql__tri, u) == 72 &&
                          sizeof(ql__plane) == 16 && offsetof(ql__lrow, row) == 108 &&
                          offsetof(ql__walk, es) == 20 && offsetof(ql__walk, longleft) == 68 &&
                          sizeof(bool) == 1 && offsetof(ql__bandv, pix) == 0 &&
                          offsetof(ql__bandv, depth) == 8 && offsetof(ql__bandv, w) == 12 &&
                          offsetof(ql__bandv, y0) == 20 ? 1 : -1];

/* One plane's value at (xl, row) and its two row steps (ql__lrow_run):
 * r3 = the plane (a, gx, gy, gx5), r1 = xl, r8 = s of the left edge, r9 =
 * row, r10 = the bias, r0 = &val[0]. */
#define QL__LROW_PLANE(VOFF, DOFF0, DOFF1, BIAS, SHIFT)                         \
        "ldm   r3!, {r4, r5, r6, r7}\n\t"                                      \
        "mov   r7, r9\n\t"                                                     \
        "muls  r7, r6\n\t"                                                     \
        "adds  r4, r7\n\t"                     /* a + row gy */               \
        "movs  r7, r1\n\t"                                                     \
        "muls  r7, r5\n\t"                                                     \
        "adds  r4, r7\n\t"                     /* + xl gx */                  \
        BIAS                                                                   \
        "mov   r7, r8\n\t"                                                     \
        "muls  r7, r5\n\t"                                                     \
        "adds  r6, r7\n\t"                     /* gy + s gx */                \
        "adds  r5, r6\n\t"                     /* gy + (s + 1) gx */          \
        SHIFT                                                                  \
        "str   r4, [r0, #" VOFF "]\n\t"                                        \
        "str   r6, [r0, #" DOFF0 "]\n\t"                                       \
        "str   r5, [r0, #" DOFF1 "]\n\t"

/* Parts shared by the Gouraud and flat walks. */
#define QL__LROWS_ENTER                                                         \
        QL__ASM_SAVE                                                           \
        "mov   r12, r0\n\t"                                                    \
        /* the band's constants: r0 = s, r1 = w, r2 = t */                     \
        "movs  r3, r2\n\t"                                                     \
        "ldr   r4, [r3, #0]\n\t"                 /* t->v */                    \
        "ldr   r5, [r4, #12]\n\t"                                              \
        "lsls  r5, #1\n\t"                       /* vw2 = 2 w */               \
        "ldr   r6, [r4, #0]\n\t"                                               \
        "ldr   r7, [r4, #8]\n\t"                                               \
        "subs  r6, r7\n\t"                       /* d1 = pix - depth */        \
        "str   r5, [r0, #92]\n\t"                                              \
        "str   r6, [r0, #96]\n\t"                                              \
        "ldr   r6, [r4, #20]\n\t"                                              \
        "ldr   r4, [r0, #108]\n\t"                                             \
        "subs  r4, r6\n\t"                                                     \
        "muls  r4, r5\n\t"                                                     \
        "adds  r7, r4\n\t"                                                     \
        "str   r7, [r0, #88]\n\t"                /* zrow of s->row */          \
        /* lft = el, rgt = es when the long edge is on the left */             \
        "movs  r2, #68\n\t"                                                    \
        "ldrb  r4, [r1, r2]\n\t"                                               \
        "movs  r2, r1\n\t"                                                     \
        "adds  r2, #20\n\t"                                                    \
        "cmp   r4, #0\n\t"                                                     \
        "bne   5f\n\t"                                                         \
        "movs  r4, r1\n\t"                                                     \
        "movs  r1, r2\n\t"                                                     \
        "movs  r2, r4\n"                                                        \
        "5:\n\t"
#define QL__LROWS_EDGES                                                         \
        /* the edges from lft (r1) and rgt (r2): s t d f ~r */                 \
        "ldm   r1, {r1, r4, r5, r6, r7}\n\t"     /* f r s t d */               \
        "mvns  r4, r4\n\t"                                                     \
        "stm   r0!, {r5, r6, r7}\n\t"                                          \
        "stm   r0!, {r1, r4}\n\t"                                              \
        "mov   r8, r5\n\t"                                                     \
        "ldm   r2, {r2, r4, r5, r6, r7}\n\t"                                   \
        "mvns  r4, r4\n\t"                                                     \
        "stm   r0!, {r5, r6, r7}\n\t"                                          \
        "stm   r0!, {r2, r4}\n\t"                /* r0 = val */
#define QL__LROWS_STEP                                                         \
        /* next row: step the edges (r7 = the block) */                        \
        "10:\n\t"                                                              \
        "ldm   r7!, {r0, r1, r2, r3, r4}\n\t"    /* left s t d f w */          \
        "adds  r4, r1\n\t"                                                     \
        "bcc   11f\n\t"                                                        \
        "adcs  r3, r0\n\t"                       /* f += s + 1 */              \
        "subs  r4, r2\n\t"                                                     \
        "movs  r6, #16\n\t"                      /* dv[1] */                   \
        "b     12f\n"                                                          \
        "11:\n\t"                                                              \
        "adds  r3, r0\n\t"                                                     \
        "movs  r6, #0\n"                         /* dv[0] */                   \
        "12:\n\t"                                                              \
        "subs  r7, #8\n\t"                                                     \
        "stm   r7!, {r3, r4}\n\t"                                              \
        "ldm   r7!, {r0, r1, r2, r4, r5}\n\t"    /* right s t d f w */         \
        "adds  r5, r1\n\t"                                                     \
        "bcc   13f\n\t"                                                        \
        "adcs  r4, r0\n\t"                                                     \
        "subs  r5, r2\n\t"                                                     \
        "b     14f\n"                                                          \
        "13:\n\t"                                                              \
        "adds  r4, r0\n"                                                       \
        "14:\n\t"                                                              \
        "subs  r7, #8\n\t"                                                     \
        "stm   r7!, {r4, r5}\n"
#define QL__LROWS_LEAVE                                                         \
        QL__ASM_RESTORE

/* A span of the row (r3 = XL - XR; none: on to label SKIP): ze (r8) =
 * zrow + 2 XR, zq (r0) = -2 n, nacc (r7 the block) += -2 n. */
#define QL__LROWS_SPAN(XL, XR, SKIP)                                            \
        "subs  r3, " XL ", " XR "\n\t"                                         \
        "bge   " SKIP "f\n\t"                                                  \
        "lsls  " XR ", #1\n\t"                                                 \
        "mov   r1, lr\n\t"                                                     \
        "adds  r1, " XR "\n\t"                                                 \
        "mov   r8, r1\n\t"                       /* ze = zrow + 2 xr */        \
        "lsls  r0, r3, #1\n\t"                   /* zq = off = -2 n */         \
        "ldr   r1, [r7, #64]\n\t"                                              \
        "adds  r1, r0\n\t"                                                     \
        "str   r1, [r7, #64]\n\t"                /* nacc */
/* The two-pixel loop's entry (an odd count enters at the second pixel, 3)
 * and, after it, the next row (label 30) or the return. */
#define QL__LROWS_LOOP_ENTER                                                    \
        "lsls  r1, r0, #31\n\t"                                                \
        "add   r0, r8\n\t"                                                     \
        "bcc   1f\n\t"                                                         \
        "subs  r0, #2\n\t"                                                     \
        "b     3f\n"                                                           \
        "1:\n\t"
#define QL__LROWS_LOOP_LEAVE                                                    \
        "adds  r0, #4\n\t"                                                     \
        "cmp   r0, r8\n\t"                                                     \
        "bne   1b\n"                                                           \
        "30:\n\t"                                                              \
        "mov   r7, r12\n\t"                                                    \
        "ldr   r1, [r7, #92]\n\t"                                              \
        "add   lr, r1\n\t"                       /* zrow += 2 w */             \
        "ldr   r1, [r7, #100]\n\t"                                             \
        "subs  r1, #1\n\t"                                                     \
        "str   r1, [r7, #100]\n\t"                                             \
        "bne   10b\n\t"                                                        \
        QL__LROWS_LEAVE

/* The row values (R B GW Z, from r7 = val) plus the row step at offset r6
 * of dv, stored back; r7 back at val + 16. */
#define QL__LROWS_ADD_STEP                                                      \
        "adds  r6, r7\n\t"                                                     \
        "ldr   r1, [r6, #0]\n\t"                                               \
        "adds  r2, r1\n\t"                                                     \
        "ldr   r1, [r6, #4]\n\t"                                               \
        "adds  r3, r1\n\t"                                                     \
        "ldr   r1, [r6, #8]\n\t"                                               \
        "adds  r4, r1\n\t"                                                     \
        "ldr   r1, [r6, #12]\n\t"                                              \
        "adds  r5, r1\n\t"                                                     \
        "subs  r7, #16\n\t"                                                    \
        "stm   r7!, {r2, r3, r4, r5}\n\t"
#define QL__LROWS_ASM(SWAP)                                                    \
    __asm__ volatile(                                                          \
        QL__LROWS_ENTER                                                        \
        QL__LROWS_EDGES                                                        \
        "ldr   r4, [r0, #68]\n\t"                                              \
        "mov   r9, r4\n\t"                       /* row */                     \
        "movs  r4, #128\n\t"                                                   \
        "lsls  r4, #8\n\t"                                                     \
        "mov   r10, r4\n\t"                      /* the bias 32768 */          \
        /* the planes of t (r3): Z, then R, G, B */                            \
        "adds  r3, #8\n\t"                                                     \
        "ldr   r5, [r3, #4]\n\t"                                               \
        "mov   r11, r5\n\t"                      /* gz */                      \
        QL__LROW_PLANE("12", "28", "44", "", "")                               \
        "adds  r3, #48\n\t"                                                    \
        QL__LROW_PLANE("0", "16", "32", "add   r4, r10\n\t", "")                \
        QL__LROW_PLANE("8", "24", "40", "add   r4, r10\n\t",                    \
                       "lsls  r4, #10\n\tlsls  r6, #10\n\tlsls  r5, #10\n\t")  \
        QL__LROW_PLANE("4", "20", "36", "add   r4, r10\n\t", "")                \
        "subs  r3, #80\n\t"                                                    \
        "ldm   r3!, {r4, r5}\n\t"                                              \
        "mov   r9, r4\n\t"                       /* grb */                     \
        "mov   r10, r5\n\t"                      /* ggw */                     \
        "ldr   r4, [r0, #48]\n\t"                                              \
        "mov   lr, r4\n\t"                       /* zrow */                    \
        /* the first row: the values as they are (r1 = xl, r2 = xr) */        \
        "mov   r7, r0\n\t"                                                     \
        QL__LROWS_SPAN("r1", "r2", "30")                                       \
        "ldm   r7!, {r2, r3, r4, r5}\n\t"                                      \
        "b     21f\n"                                                          \
        QL__LROWS_STEP                                                         \
        /* r3 = xl, r4 = xr, r6 = the row step's offset in dv, r7 = val */     \
        "20:\n\t"                                                              \
        QL__LROWS_SPAN("r3", "r4", "40")                                       \
        "ldm   r7!, {r2, r3, r4, r5}\n\t"        /* R B GW Z */                \
        QL__LROWS_ADD_STEP                                                     \
        "21:\n\t"                                                              \
        "lsrs  r2, #5\n\t"                                                     \
        "lsls  r2, #16\n\t"                                                    \
        "lsrs  r3, #5\n\t"                                                     \
        "adds  r2, r3\n\t"                       /* rb */                      \
        "ldr   r6, [r7, #40]\n\t"                /* d1 */                      \
        "adds  r7, r6, #2\n\t"                   /* d2 */                      \
        /* the pixel loop of QL__G565_ASM */                                   \
        QL__LROWS_LOOP_ENTER                                                   \
        QL__G565_PIXEL_R("0", "r6", "2", SWAP, "r0", "r5", "r2", "r4", "r1", "r3", \
                         "r11", "r9", "r10")                                   \
        "3:\n\t"                                                               \
        QL__G565_PIXEL_R("2", "r7", "4", SWAP, "r0", "r5", "r2", "r4", "r1", "r3", \
                         "r11", "r9", "r10")                                   \
        QL__LROWS_LOOP_LEAVE                                                   \
        /* an empty row: the row values only */                                \
        "40:\n\t"                                                              \
        "ldm   r7!, {r2, r3, r4, r5}\n\t"                                      \
        QL__LROWS_ADD_STEP                                                     \
        "b     30b\n\t")

/* The flat walk (QL__K_FLATZ): the same rows with Z alone, the pixel loop of
 * ql__span_flat16z two pixels an iteration (8.5 instructions for a drawn
 * pixel, 6.5 behind; GCC's loop takes 10 and 8).  SWAP byte-swaps the
 * colour (r4). */
#define QL__LROWSF_PIXEL(OFS, D, SKIP)                                         \
        "ldrh  r3, [r0, #" OFS "]\n\t"                                         \
        "lsrs  r1, r5, #8\n\t"                                                 \
        "cmp   r1, r3\n\t"                                                     \
        "bhs   " SKIP "f\n\t"                                                  \
        "strh  r1, [r0, #" OFS "]\n\t"                                         \
        "strh  r4, [r0, " D "]\n"                                              \
        SKIP ":\n\t"                                                           \
        "add   r5, r11\n\t"
#define QL__LROWSF_ASM(SWAP)                                                   \
    __asm__ volatile(                                                          \
        QL__LROWS_ENTER                                                        \
        QL__LROWS_EDGES                                                        \
        "ldr   r4, [r0, #68]\n\t"                                              \
        "mov   r9, r4\n\t"                       /* row */                     \
        "adds  r3, #8\n\t"                                                     \
        "ldr   r5, [r3, #4]\n\t"                                               \
        "mov   r11, r5\n\t"                      /* gz */                      \
        QL__LROW_PLANE("12", "28", "44", "", "")                               \
        "ldr   r4, [r3, #24]\n\t"                /* flat[0] */                 \
        SWAP                                                                   \
        "mov   r10, r4\n\t"                                                    \
        "ldr   r4, [r0, #48]\n\t"                                              \
        "mov   lr, r4\n\t"                       /* zrow */                    \
        "mov   r7, r0\n\t"                                                     \
        QL__LROWS_SPAN("r1", "r2", "30")                                       \
        "ldr   r5, [r7, #12]\n\t"                /* Z */                       \
        "b     21f\n"                                                          \
        QL__LROWS_STEP                                                         \
        "20:\n\t"                                                              \
        QL__LROWS_SPAN("r3", "r4", "40")                                       \
        "ldr   r5, [r7, #12]\n\t"                                              \
        "adds  r6, r7\n\t"                                                     \
        "ldr   r1, [r6, #28]\n\t"                /* dv[c][3] */                \
        "adds  r5, r1\n\t"                                                     \
        "str   r5, [r7, #12]\n"                  /* Z */                       \
        "21:\n\t"                                                              \
        "mov   r4, r10\n\t"                      /* the colour */              \
        "ldr   r6, [r7, #56]\n\t"                /* d1 */                      \
        "adds  r7, r6, #2\n\t"                   /* d2 */                      \
        QL__LROWS_LOOP_ENTER                                                   \
        QL__LROWSF_PIXEL("0", "r6", "2")                                       \
        "3:\n\t"                                                               \
        QL__LROWSF_PIXEL("2", "r7", "4")                                       \
        QL__LROWS_LOOP_LEAVE                                                   \
        "40:\n\t"                                                              \
        "ldr   r5, [r7, #12]\n\t"                                              \
        "adds  r6, r7\n\t"                                                     \
        "ldr   r1, [r6, #28]\n\t"                                              \
        "adds  r5, r1\n\t"                                                     \
        "str   r5, [r7, #12]\n\t"                                              \
        "b     30b\n\t")

/* The walk over s->count rows from s->row with w's edges (at that row) and
 * t's planes, adding -2 x its pixels to s->nacc: RGB565 and RGB565_BE on a
 * little-endian CPU.  Naked: the asm is the whole function. */
/* One walk: the asm body ASM with the byte swap SWAP (or none). */
#define QL__LROWS_FN(NAME, ASM, SWAP)                                            \
    QL__NAKED static void NAME(ql__lrow *s QL__UNUSED, const ql__walk *w QL__UNUSED, \
                               const ql__tri *t QL__UNUSED)                     \
    {                                                                          \
        ASM(SWAP);                                                             \
    }
QL__LROWS_FN(ql__lrows_m0, QL__LROWS_ASM, "")
QL__LROWS_FN(ql__lrows_m0s, QL__LROWS_ASM, "rev16 r1, r1\n\t")
/* The same for the flat walk, RGB565 and RGB565_BE (little-endian CPU). */
QL__LROWS_FN(ql__lrowsf_m0, QL__LROWSF_ASM, "")
QL__LROWS_FN(ql__lrowsf_m0s, QL__LROWSF_ASM, "rev16 r4, r4\n\t")

typedef void (*ql__lrows_fn)(ql__lrow *, const ql__walk *, const ql__tri *);

/* ql__walk_rows for the lean kinds with the band's stride 2 w, walked by
 * run (native) or runs (RGB565_BE byte swap): the same pixels and count. */
QL__ALWAYS_INLINE uint32_t ql__rows_m0(ql__tri *t, ql__walk *w, ql__lrows_fn run, ql__lrows_fn runs)
{
    ql__lrow s;
    int32_t ra = w->ra, rm = w->rm, rb = w->rb;
    bool split = rm > ra && rm < rb, swap = t->swap;
    /* (direct calls once inlined: the static stack check sees them) */
    s.nacc = 0;
    s.row = (uint32_t)ra;
    s.count = (uint32_t)((split ? rm : rb) - ra);
    if (swap)
        runs(&s, w, t);
    else
        run(&s, w, t);
    if (split) {
        /* Row rm: the long edge one step on from where the walk left it
         * (row rm - 1), the short one restarted as v1-v2. */
        unsigned k = w->longleft ? 0u : 1u;
        w->el.f = (int32_t)s.e[k][3];
        w->el.r = (int32_t)~s.e[k][4];
        ql__edge_step(&w->el);
        ql__edge_init(&w->es, w->xm, w->ym, w->xb, w->yb, rm);
        s.row = (uint32_t)rm;
        s.count = (uint32_t)(rb - rm);
        if (swap)
            runs(&s, w, t);
        else
            run(&s, w, t);
    }
    return (0u - s.nacc) >> 1;
}
static QL__NOINLINE uint32_t ql__rows_g565m0(ql__tri *t, ql__walk *w)
{
    return ql__rows_m0(t, w, ql__lrows_m0, ql__lrows_m0s);
}
static QL__NOINLINE uint32_t ql__rows_flatm0(ql__tri *t, ql__walk *w)
{
    return ql__rows_m0(t, w, ql__lrowsf_m0, ql__lrowsf_m0s);
}
#endif

/* Planes and seed exponent of one vector from its Q16 values c[vertex][axis]
 * at the sorted vertices: c 2^(27 - b) with b the bit length of the largest. */
static QL__NOINLINE void ql__pvec_set(ql__pvec *pv, const ql__geom *g, int32_t c[3][3])
{
    uint32_t m = 0, s0 = 0;
    int32_t a[3][3];
    int sh;
    unsigned k, j;
    for (k = 0; k < 3; k++)
        for (j = 0; j < 3; j++)
            m |= ql__uabs(c[k][j]);
    sh = m ? 24 - (int)(32u - ql__clz32(m)) : 0;
    for (k = 0; k < 3; k++)
        for (j = 0; j < 3; j++)
            a[k][j] = sh >= 0 ? (int32_t)((uint32_t)c[k][j] << sh) : ql__sar(c[k][j], (unsigned)-sh);
    for (j = 0; j < 3; j++) {
        int32_t c0 = ql__sar(a[0][j] + 512, 10);    /* the 14-bit component at vertex 0 */
        ql__plane_small(&pv->pl[j], g, a[0][j], a[1][j], a[2][j]);
        s0 += (uint32_t)c0 * (uint32_t)c0;
    }
    pv->sh0 = s0 ? ql__clz32(s0) & ~1u : 0u;
    pv->lo0 = 0x40000000u >> pv->sh0;
}

/*
 * ql__pinc's lerp mode (ql__pv_lerp): a vector whose values at the three
 * vertices point within about 8.8 degrees of each other, and whose lengths
 * differ little, is interpolated as its unit vectors and normalized per
 * pixel by one Newton step from 1 instead of the rsqrt table: N of a
 * tessellated smooth mesh, and E - P, Lpos - P of a triangle small against
 * its distance to the eye and the light.
 *
 * The unit vectors u[3][3] (Q1.14) of c[3][3] at a shared scale; whether
 * the vector qualifies:
 * - every pairwise u_i.u_j >= 1 - 3/256, so inside the triangle |v|^2 =
 *   1 - d with d <= (2/3)(1 - min u_i.u_j) <= 1/128 (the Newton step's
 *   length error 3 d^2 / 8 < 2.3e-5);
 * - interpolating the unit vectors instead of the vectors turns the
 *   direction by at most about theta rho / 4 (theta the largest angle,
 *   rho the relative spread of the lengths): required below about 2^-11
 *   rad (a review measured up to 5.5e-4 on accepted near-limit triangles,
 *   with the Q1.14 rounding of the vertices' unit vectors),
 *   as D R^2 <= 2^-17 with D = 1 - min u_i.u_j ~ theta^2 / 2 and R the
 *   relative spread of |v|^2 ~ 2 rho.
 */
#define QL__LERP_MIN_DOT ((1 << 28) - (3 << 20))
/* Triangles from 32 pixels (|o| = 2 area 16^2 >= 2^14) try the lerp modes. */
#define QL__LERP_MIN_E (-17)
static QL__NOINLINE bool ql__pinc_lerp(int32_t c[3][3], int32_t u[3][3])
{
    uint32_t m = 0, sq[3], smin, smax;
    int32_t x[3][3], dmin;
    unsigned k, b;
    for (k = 0; k < 3; k++)
        m |= ql__uabs(c[k][0]) | ql__uabs(c[k][1]) | ql__uabs(c[k][2]);
    if (m == 0)
        return false;
    b = 32u - ql__clz32(m);
    /* components to 15 bits, shared: floor(c / 2^(b - 15)) (vectors below
     * 2^14 in Q16 are never tried) */
    if (b < 15u)
        return false;
    b -= 15u;
    for (k = 0; k < 3; k++) {
        int32_t x0 = ql__sar(c[k][0], b), x1 = ql__sar(c[k][1], b), x2 = ql__sar(c[k][2], b);
        x[k][0] = x0;
        x[k][1] = x1;
        x[k][2] = x2;
        sq[k] = (uint32_t)x0 * (uint32_t)x0 + (uint32_t)x1 * (uint32_t)x1 + (uint32_t)x2 * (uint32_t)x2;
    }
    smin = sq[0] < sq[1] ? sq[0] : sq[1];
    smin = sq[2] < smin ? sq[2] : smin;
    smax = sq[0] > sq[1] ? sq[0] : sq[1];
    smax = sq[2] > smax ? sq[2] : smax;
    /* smax >= 2^28 (a component of 2^14 or more); R > 1/8 refused */
    if (smax - smin > smin >> 3)
        return false;
    /* A cheap test first (most vectors that fail, fail it): |v_i - v_j|^2 =
     * (l_i - l_j)^2 + 2 l_i l_j (1 - cos) is at most 0.0037 + 2 (9/8)
     * (3/256) = 0.0300 < 8/256 of the smallest |v|^2 for a vector that
     * qualifies (R <= 1/8, the dot bound below), so each component differs
     * by less than 2^14 there.  It only ever refuses what the full test
     * below would. */
    for (k = 0; k < 3; k++) {
        const int32_t *a = x[k], *d = x[k == 2 ? 0 : k + 1];
        uint32_t d0 = ql__uabs(a[0] - d[0]), d1 = ql__uabs(a[1] - d[1]), d2 = ql__uabs(a[2] - d[2]);
        if ((d0 | d1 | d2) >= 0x4000u || d0 * d0 + d1 * d1 + d2 * d2 > 8u * (smin >> 8))
            return false;
    }
    for (k = 0; k < 3; k++) {
        /* 1 / |x| from ql__pv_unit's seed (2^14 / sqrt(xs / 2^32) here),
         * xs = |x|^2 2^sh in [2^30, 2^32) (|x|^2 >= 2^27.8 here); |u|
         * within about 2^-14 of 1, which the Newton step corrects with the
         * rest; |x| y14 <= 2^(30 - sh / 2), rounded to 2^r */
        unsigned sh = sq[k] >= 0x40000000u ? 0u : sq[k] >= 0x10000000u ? 2u : 4u, r = 16u - sh / 2u;
        uint32_t xs = sq[k] << sh, t0, t1, f, y14;
        int32_t half = 1 << (r - 1u);
        unsigned i = (unsigned)(xs >> 24) - 64u;
        f = (xs >> 8) & 0xFFFFu;
        t0 = ql__rsqrt_table[i];
        t1 = ql__rsqrt_table[i + 1];
        y14 = (0x10000u + t0 - (((t0 - t1) * f) >> 16)) >> 2;
        u[k][0] = ql__sar((int32_t)((uint32_t)x[k][0] * y14) + half, r);
        u[k][1] = ql__sar((int32_t)((uint32_t)x[k][1] * y14) + half, r);
        u[k][2] = ql__sar((int32_t)((uint32_t)x[k][2] * y14) + half, r);
    }
    {
        int32_t d0 = (int32_t)((uint32_t)u[0][0] * (uint32_t)u[1][0] + (uint32_t)u[0][1] * (uint32_t)u[1][1] +
                               (uint32_t)u[0][2] * (uint32_t)u[1][2]);
        int32_t d1 = (int32_t)((uint32_t)u[1][0] * (uint32_t)u[2][0] + (uint32_t)u[1][1] * (uint32_t)u[2][1] +
                               (uint32_t)u[1][2] * (uint32_t)u[2][2]);
        int32_t d2 = (int32_t)((uint32_t)u[2][0] * (uint32_t)u[0][0] + (uint32_t)u[2][1] * (uint32_t)u[0][1] +
                               (uint32_t)u[2][2] * (uint32_t)u[0][2]);
        dmin = d0 < d1 ? d0 : d1;
        dmin = d2 < dmin ? d2 : dmin;
    }
    if (dmin < QL__LERP_MIN_DOT)
        return false;
    {
        /* D R^2 <= 2^-17: D28 ds^2 <= 2^11 smin^2, on smin >> 16 (in [2^11.8,
         * 3 2^14]: a below 2^12, bb at most 3 2^14, every product below
         * 2^32) */
        uint32_t a = (smax - smin) >> 16, bb = smin >> 16;
        uint32_t d = dmin >= (1 << 28) ? 0u : (uint32_t)((1 << 28) - dmin) >> 7; /* < 3 2^13 */
        return ((d * a) >> 12) * a <= (bb * bb) >> 8;
    }
}

/* The lerp mode's planes: the unit vectors u[vertex][axis] in Q1.14, read
 * back by the spans as 14-bit integers (a = u 2^10, as ql__pvec_set). */
static QL__NOINLINE void ql__pvec_unit(ql__pvec *pv, const ql__geom *g, int32_t u[3][3])
{
    unsigned j;
    for (j = 0; j < 3; j++)
        ql__plane_small(&pv->pl[j], g, u[0][j] * 1024, u[1][j] * 1024, u[2][j] * 1024);
    pv->sh0 = 0;
    pv->lo0 = QL__LERP_K;     /* (QL__PM0_LERP's constant) */
}

/* Vector k's values at the three vertices (Q16): the normals (o NULL) or
 * o - P, saturating. */
static void ql__pinc_raw(const ql_vec3 *o, const ql_raster_vertex *const s[3], int32_t c[3][3])
{
    unsigned k;
    for (k = 0; k < 3; k++) {
        if (o) {
            c[k][0] = ql__subs(o->x, s[k]->pos.x);
            c[k][1] = ql__subs(o->y, s[k]->pos.y);
            c[k][2] = ql__subs(o->z, s[k]->pos.z);
        } else {
            c[k][0] = s[k]->normal.x;
            c[k][1] = s[k]->normal.y;
            c[k][2] = s[k]->normal.z;
        }
    }
}

/* Whether the incremental Phong spans serve this triangle (prepared scene,
 * Phong's R.V, at most QL__PV per-pixel vectors); sets their planes, as
 * interpolated unit vectors (ql__pinc_lerp) for every vector but N when
 * those all qualify, and for N too when it qualifies as well. */
static QL__NOINLINE bool ql__pinc_setup(ql__tri *t, const ql_raster_vertex *const s[3])
{
    const ql_shade_prep *p = t->st->prep;
    const ql_vec3 *org[QL__PV];   /* vector i: N (NULL), E - P or Lpos - P */
    int32_t c[3][3], u[3][3];
    unsigned i, k, n = 0, need = 1u + (p->local_viewer ? 1u : 0u);
    /* The lerp modes' set-up (ql__pinc_lerp, about 700 Cortex-M0
     * instructions a vector) against 13-16 a pixel and vector saved: tried
     * from 32 pixels (|o| >= 2^(31 + e), QL__LERP_MIN_E: the best of 16,
     * 32, 64 on the sphere and teapot frames).  (A separate function whose
     * frame stays small: each vector's values are formed again where they
     * are needed instead of kept.) */
    int lm = t->g.e >= QL__LERP_MIN_E ? QL__LERP_BUT_N : QL__LERP_NONE;
    if (p->blinn)
        return false;
    for (i = 0; i < p->light_count; i++)
        need += p->light[i].point ? 1u : 0u;
    if (need > QL__PV)
        return false;
    org[n++] = 0;
    t->u.pi.pvi = -1;
    if (p->local_viewer) {
        t->u.pi.pvi = (int8_t)n;
        org[n++] = &p->eye;
    } else {
        for (k = 0; k < 3; k++)
            t->u.pi.pcv[k] = 2 * p->vdir[k];
    }
    for (i = 0; i < p->light_count; i++) {
        const ql_prep_light *pl = &p->light[i];
        if (!pl->point) {
            t->u.pi.pli[i] = -1;
            for (k = 0; k < 3; k++)
                t->u.pi.pcl[i][k] = 2 * pl->dir[k];
            continue;
        }
        t->u.pi.pli[i] = (int8_t)n;
        org[n++] = &pl->pos;
    }
    t->u.pi.pnv = (uint8_t)n;
    /* the vectors but N first, lights first (they fail more often than N's
     * neighbours: a light nearer than the eye), their planes set as each
     * qualifies (and set again if a later one does not) */
    for (i = n - 1u; i >= 1u && lm != QL__LERP_NONE; i--) {
        ql__pinc_raw(org[i], s, c);
        if (ql__pinc_lerp(c, u))
            ql__pvec_unit(&t->u.pi.pv[i], &t->g, u);
        else
            lm = QL__LERP_NONE;
    }
    if (lm == QL__LERP_NONE) {
        for (i = 0; i < n; i++) {
            ql__pinc_raw(org[i], s, c);
            ql__pvec_set(&t->u.pi.pv[i], &t->g, c);
        }
    } else {
        ql__pinc_raw(0, s, c);
        if (ql__pinc_lerp(c, u)) {
            lm = QL__LERP_ALL;
            ql__pvec_unit(&t->u.pi.pv[0], &t->g, u);
        } else {
            if (n == 1u)
                lm = QL__LERP_NONE;  /* N alone (no local viewer, no point light) */
            ql__pvec_set(&t->u.pi.pv[0], &t->g, c);
        }
    }
    t->u.pi.lerp = (uint8_t)lm;
    return true;
}

/* Test hook (ql_raster.h): the lerp mode the set-up gives the prepared
 * Phong triangle a, b, c (the mode does not depend on the vertex order),
 * or -1 when the incremental spans do not serve it. */
int ql__pinc_mode(const ql_raster_state *st, const ql_raster_vertex *a, const ql_raster_vertex *b,
                  const ql_raster_vertex *c)
{
    ql__tri t;
    const ql_raster_vertex *s[3];
    int64_t o;
    uint64_t mag;
    if ((ql__uabs(a->x) | ql__uabs(a->y) | ql__uabs(b->x) | ql__uabs(b->y) | ql__uabs(c->x) | ql__uabs(c->y)) >= 0x40000000u)
        return -1;              /* (the hook's own limit: differences in 32 bits) */
    o = ql__smul64(b->x - a->x, c->y - a->y) - ql__smul64(c->x - a->x, b->y - a->y);
    mag = o < 0 ? 0u - (uint64_t)o : (uint64_t)o;
    if (!st || !st->prep || !st->prep->usable || st->shading != QL_SHADE_PHONG || mag == 0)
        return -1;
    t.st = st;
    if ((mag >> 32) == 0)
        t.g.e = -(int32_t)ql__clz32((uint32_t)mag);
    else
        (void)ql__norm64(mag, &t.g.e);
    t.g.small = false;
    t.g.rsh = 0;           /* (the general plane set-up: the planes are not used) */
    t.g.dx1 = t.g.dy1 = t.g.dx2 = t.g.dy2 = 1;
    t.g.inv = 0x80000000u;
    t.g.il = 1;
    t.g.oneg = false;
    t.g.lim = 1;
    t.g.c0 = t.g.r0 = t.g.ox = t.g.oy = 0;
    s[0] = a;
    s[1] = b;
    s[2] = c;
    return ql__pinc_setup(&t, s) ? (int)t.u.pi.lerp : -1;
}

/* Extra fraction bits so that the largest |value| stays below 2^26. */
static unsigned ql__fbits(const ql_fix *a, const ql_fix *b, const ql_fix *c)
{
    uint32_t m = 0;
    unsigned k, fb = 12;
    for (k = 0; k < 3; k++)
        m |= ql__uabs(a[k]) | ql__uabs(b[k]) | ql__uabs(c[k]);
    while (fb && (m >> (26 - fb)) != 0)
        fb--;
    return fb;
}

QL_INLINE const ql_fix *ql__v3(const ql_vec3 *v) { return &v->x; }

/* Phong inputs are clamped to +-(2^26 - 1) LSB (about +-1024.0). */
QL_INLINE int32_t ql__pclamp(ql_fix a, unsigned fb)
{
    const int32_t lim = (1 << 26) - 1;
    return (a > lim ? lim : a < -lim ? -lim : a) * (1 << fb);
}

/* t's band and raster state, and whether RGB565_BE pixels need a byte swap
 * (the CPU's byte order, probed). */
QL_INLINE void ql__tri_bind(ql__tri *t, const ql__bandv *v, const ql_raster_state *st)
{
    const uint16_t probe = 1;
    t->v = v;
    t->st = st;
    t->little = *(const uint8_t *)&probe == 1;
    t->swap = v->fmt == QL_FMT_RGB565_BE && t->little;
}

/* ------------------------------------------------------ carried set-ups */

/*
 * A triangle that goes on below its band has its set-up (sorted vertices,
 * planes, flags: everything but the edges, which depend on the band's first
 * row) stored as words in the carry buffer for the band below, which then
 * starts its walk there instead of setting it up again.  The set-up does
 * not depend on the band (only on the triangle, the raster state and the
 * band's format, width, depth buffer, gamma and dither, which the buffer's
 * header keys), so the pixels are the same bits either way.  An entry
 * names its triangle by its number and its three vertex indices; the
 * buffer's header and every entry's names and counts are checked before
 * use, so a buffer the caller wrote into draws afresh (what no longer
 * matches) or, where only plane values changed, draws other pixels inside
 * its band: never out of bounds.
 */
enum {
    QL__E_ID, QL__E_META, QL__E_VI, QL__E_X = QL__E_VI + 2, QL__E_Y = QL__E_X + 3,
    QL__E_Z = QL__E_Y + 3, QL__E_U = QL__E_Z + 4
};
/* The largest entry: prepared Phong with QL__PV vectors and every constant
 * unit vector (lights beyond those are never prepared per pixel). */
#define QL__I8_WORDS(n) (((n) + 3u) / 4u)
#define QL__E_MAX (QL__E_U + QL__I8_WORDS(QL_PREP_MAX_LIGHTS) + 1u + 3u * QL_PREP_MAX_LIGHTS + 3u + 10u * QL__PV)
#define QL__CARRY_MAGIC 0x716C6379u     /* "qlcy" */
/* entry flags (QL__E_META bits 24..31) */
#define QL__CF_LONGLEFT 1u
#define QL__CF_LEAN     2u
#define QL__CF_ZTEST    4u
#define QL__CF_SAFE     8u
#define QL__CF_FAST     16u
#define QL__CF_PINC     32u

/* A pointer as two words (exact on 32- and 64-bit targets). */
static void ql__cptr(uint32_t w[2], const void *p)
{
    uintptr_t u = (uintptr_t)p;
    w[0] = (uint32_t)u;
    w[1] = (uint32_t)(u >> 16 >> 16);
}

/* uint32 -> int32, two's complement, without an implementation-defined conversion. */
QL_INLINE int32_t ql__cs32(uint32_t u)
{
    return u <= 0x7FFFFFFFu ? (int32_t)u : -(int32_t)(0xFFFFFFFFu - u) - 1;
}

static uint32_t *ql__cput_plane(uint32_t *w, const ql__plane *p)
{
    w[0] = p->a;
    w[1] = p->gx;
    w[2] = p->gy;
    w[3] = p->gx5;
    return w + 4;
}

static const uint32_t *ql__cget_plane(const uint32_t *w, ql__plane *p)
{
    p->a = w[0];
    p->gx = w[1];
    p->gy = w[2];
    p->gx5 = w[3];
    return w + 4;
}

/* n int8 values, four a word (the first `valid` of them: the rest are
 * stored as 0), and back (no implementation-defined casts). */
static uint32_t *ql__cput_i8s(uint32_t *w, const int8_t *b, unsigned valid, unsigned n)
{
    unsigned i, j;
    for (i = 0; i < n; i += 4) {
        uint32_t x = 0;
        for (j = 0; j < 4 && i + j < valid; j++)
            x |= (uint32_t)(uint8_t)b[i + j] << (8 * j);
        *w++ = x;
    }
    return w;
}

static const uint32_t *ql__cget_i8s(const uint32_t *w, int8_t *b, unsigned n)
{
    unsigned i, j;
    for (i = 0; i < n; i += 4, w++)
        for (j = 0; j < 4 && i + j < n; j++) {
            int x = (int)((*w >> (8 * j)) & 0xFFu);
            b[i + j] = (int8_t)(x >= 128 ? x - 256 : x);
        }
    return w;
}

/*
 * Store t (set up, not yet walked) for the band below when a largest entry
 * still fits the half; its length is where the writing ended.  Prepared
 * Phong: the lights' pv indices, pvi and pnv, the constant unit vectors in
 * use, then per vector its three planes (a, gx, gy: its spans never read
 * gx5) and sh0.
 */
static void ql__carry_put(const ql__bandv *v, const ql__tri *t, const int32_t sx[3],
                          const int32_t sy[3], bool longleft, bool lean, unsigned shading)
{
    uint32_t *h = v->cy, *e, *w, k;
    unsigned fl = (longleft ? QL__CF_LONGLEFT : 0u) | (lean ? QL__CF_LEAN : 0u) |
                  (t->ztest ? QL__CF_ZTEST : 0u) | (t->safe ? QL__CF_SAFE : 0u) |
                  (t->fast ? QL__CF_FAST : 0u) | (t->pinc ? QL__CF_PINC : 0u);
    if (h[QL__H_HALF] - h[QL__H_WR] < QL__E_MAX) {   /* (ql__carry_band: WR <= HALF) */
        h[QL__H_DROPPED]++;
        return;
    }
    e = h + QL__CARRY_HDR + (h[QL__H_RDH] ^ 1u) * h[QL__H_HALF] + h[QL__H_WR];
    e[QL__E_ID] = v->cid;
    e[QL__E_VI] = v->cvi[0];
    e[QL__E_VI + 1] = v->cvi[1];
    for (k = 0; k < 3; k++) {
        e[QL__E_X + k] = (uint32_t)sx[k];
        e[QL__E_Y + k] = (uint32_t)sy[k];
    }
    w = ql__cput_plane(e + QL__E_Z, &t->z);
    switch (shading) {
    case QL_SHADE_GOURAUD:
        for (k = 0; k < 3; k++)
            w = ql__cput_plane(w, &t->u.ch[k]);
        w[0] = t->grb;
        w[1] = t->ggw;
        w[2] = t->lev[0];
        w[3] = t->lev[1];
        w[4] = t->lev[2];
        w += 5;
        break;
    case QL_SHADE_PHONG:
        if (t->pinc) {
            const ql__pinc *pi = &t->u.pi;
            unsigned nl = t->st->prep->light_count, j;
            w = ql__cput_i8s(w, pi->pli, nl, QL_PREP_MAX_LIGHTS);
            *w++ = (uint32_t)(uint8_t)pi->pvi | (uint32_t)pi->pnv << 8 | (uint32_t)pi->lerp << 16;
            for (k = 0; k < nl; k++)
                if (pi->pli[k] < 0)
                    for (j = 0; j < 3; j++)
                        *w++ = (uint32_t)pi->pcl[k][j];
            if (pi->pvi < 0)
                for (j = 0; j < 3; j++)
                    *w++ = (uint32_t)pi->pcv[j];
            for (k = 0; k < pi->pnv; k++) {
                for (j = 0; j < 3; j++) {
                    w[0] = pi->pv[k].pl[j].a;
                    w[1] = pi->pv[k].pl[j].gx;
                    w[2] = pi->pv[k].pl[j].gy;
                    w += 3;
                }
                *w++ = pi->pv[k].sh0;
            }
        } else {
            int8_t b[2 + QL_PREP_MAX_LIGHTS] = { 0 };
            for (k = 0; k < 6; k++)
                w = ql__cput_plane(w, &t->u.ph[k]);
            *w++ = t->fbn;
            *w++ = t->fbp;
            if (t->fast) {          /* (the scaling is set only then) */
                b[0] = t->stri.sh_n;
                b[1] = t->stri.sh_v;
                for (k = 0; k < QL_PREP_MAX_LIGHTS; k++)
                    b[2 + k] = t->stri.sh_l[k];
            }
            w = ql__cput_i8s(w, b, 2u + QL_PREP_MAX_LIGHTS, 2u + QL_PREP_MAX_LIGHTS);
        }
        break;
    default:
        for (k = 0; k < 4; k++)
            w[k] = t->flat[k];
        w += 4;
        break;
    }
    k = (uint32_t)(w - e);
    e[QL__E_META] = k | (uint32_t)shading << 16 | (uint32_t)fl << 24;
    h[QL__H_WR] += k;
    h[QL__H_STORED]++;
}

/* The row walk of a set-up triangle over the band's rows [ra, rb) (rm:
 * the middle vertex's row): its edges at row ra, then the walker of its
 * kind. */
QL__ALWAYS_INLINE uint32_t ql__tri_run(ql__tri *t, ql__walk *w, const ql_raster_state *st, int32_t x0,
                                        int32_t ytop, int32_t ra, int32_t rm, int32_t rb, bool lean)
{
    const ql__bandv *v = t->v;
    lean = QL__SPECIALISE && lean;   /* (-Os: the lean walks are not built) */
    w->ra = ra;
    w->rm = rm;
    w->rb = rb;
    ql__edge_init(&w->el, x0, ytop, w->xb, w->yb, ra);
    if (ra < rm)
        ql__edge_init(&w->es, x0, ytop, w->xm, w->ym, ra);
    else
        ql__edge_init(&w->es, w->xm, w->ym, w->xb, w->yb, ra);
    switch (st->shading) {
    case QL_SHADE_GOURAUD:
        if (t->safe && !v->dither && !v->gamma && v->bpp == 2) {
#if QL__ASM_M0
            /* (another stride: the general walk, the same pixels) */
            if (lean && v->stride == 2u * (size_t)v->w)
                return ql__rows_g565m0(t, w);
#else
            if (lean)
                return t->swap ? ql__rows_g565zs(t, w) : ql__rows_g565z(t, w);
#endif
            return ql__rows_g565(t, w);
        }
        if (t->safe && !v->gamma && v->fmt == QL_FMT_RGB888)
            return ql__rows_g888(t, w);
        return ql__rows_gany(t, w);
    case QL_SHADE_PHONG:
        if (t->pinc) {
            /* the layout N, V, L1 [, L2]: a local viewer and point lights only */
            bool pl = QL__SPECIALISE && t->u.pi.pvi == 1 && t->u.pi.pnv == 2u + st->prep->light_count;
            int lm = t->u.pi.lerp;
#if QL__ASM_M0
            /* the asm spans: RGB565(_BE), depth test, no dither or gamma */
            bool asm565 = t->ztest && !v->dither && !v->gamma &&
                          (v->fmt == QL_FMT_RGB565 || v->fmt == QL_FMT_RGB565_BE);
            if (pl && asm565 && t->u.pi.pnv == 3)
                return ql__rows_pinc3m0(t, w);
            if (pl && asm565 && t->u.pi.pnv == 4)
                return ql__rows_pinc4m0(t, w);
            /* (the other formats: no C spans of the lerp modes here, the
             * general one draws the same pixels) */
            if (lm != QL__LERP_NONE)
                return ql__rows_pinc(t, w);
#else
            if (pl && t->u.pi.pnv == 3 && lm != QL__LERP_NONE)
                return lm == QL__LERP_ALL ? ql__rows_pinc3l(t, w) : ql__rows_pinc3m(t, w);
            if (pl && t->u.pi.pnv == 4 && lm != QL__LERP_NONE)
                return lm == QL__LERP_ALL ? ql__rows_pinc4l(t, w) : ql__rows_pinc4m(t, w);
#endif
            if (pl && t->u.pi.pnv == 3)
                return ql__rows_pinc3(t, w);
            if (pl && t->u.pi.pnv == 4)
                return ql__rows_pinc4(t, w);
            return ql__rows_pinc(t, w);
        }
        return ql__rows_phong(t, w);
    default:
#if QL__ASM_M0
        if (lean && !v->dither && v->bpp == 2 && v->stride == 2u * (size_t)v->w)
            return ql__rows_flatm0(t, w);
#else
        if (lean && !v->dither && v->bpp == 2)
            return ql__rows_flatz(t, w);
#endif
        return ql__rows_flat(t, w);
    }
}

/*
 * The exact path: every coordinate below QL__EXACT in magnitude.
 * want: 0 = any winding, -1 / +1: draw only if the orientation
 * (x1-x0)(y2-y0) - (x2-x0)(y1-y0) has that sign.  whole: the triangle
 * itself, not a piece of a clipped one (only a whole triangle's set-up is
 * carried to the band below: v->cid names one triangle).
 */
/* The Gouraud planes in general (RGB888, GRAY8, gamma, or channels to
 * clamp): levels << 16, or I << 8 for the gamma table (out of line: its
 * per-vertex values stay off the walk's stack). */
static QL__NOINLINE void ql__gouraud_any(ql__tri *t, const ql__bandv *v, const ql_raster_vertex *const s[3])
{
    int32_t c[3][3];
    bool gray = v->fmt == QL_FMT_GRAY8;
    unsigned k;
    t->lev[0] = t->lev[1] = t->lev[2] = 255u;
    if (v->bpp == 2)
        t->lev[0] = t->lev[2] = 31u, t->lev[1] = 63u;
    for (k = 0; k < 3; k++) {
        uint32_t r = ql__chan(s[k]->color.r), g = ql__chan(s[k]->color.g),
                 b = ql__chan(s[k]->color.b);
        if (gray) {
            uint32_t l = ql__luma(r, g, b);
            c[k][0] = (int32_t)(v->gamma ? 256u * l : 255u * l);
            c[k][1] = c[k][2] = 0;
        } else if (v->gamma) {
            c[k][0] = (int32_t)(256u * r);
            c[k][1] = (int32_t)(256u * g);
            c[k][2] = (int32_t)(256u * b);
        } else {
            c[k][0] = (int32_t)(t->lev[0] * r);
            c[k][1] = (int32_t)(t->lev[1] * g);
            c[k][2] = (int32_t)(t->lev[2] * b);
        }
    }
    for (k = 0; k < (gray ? 1u : 3u); k++)
        ql__plane_small(&t->u.ch[k], &t->g, c[0][k], c[1][k], c[2][k]);
    t->grb = (t->u.ch[0].gx5 << 16) + t->u.ch[2].gx5;
    t->ggw = t->u.ch[1].gx << 10;
}

/* ql__carry_put for the sorted vertices s (out of line: their coordinate
 * copies stay off the walk's stack). */
static QL__NOINLINE void ql__carry_put_s(const ql__bandv *v, const ql__tri *t, const ql_raster_vertex *const s[3],
                                         bool longleft, bool lean, unsigned shading)
{
    int32_t sx[3], sy[3];
    unsigned k;
    for (k = 0; k < 3; k++) {
        sx[k] = s[k]->x;
        sy[k] = s[k]->y;
    }
    ql__carry_put(v, t, sx, sy, longleft, lean, shading);
}

/* ql_shade_prepare_triangle for the vertices' clamped positions and
 * normals (out of line: its copies stay off the walk's stack). */
static QL__NOINLINE void ql__stri_setup(const ql_shade_prep *prep, ql_shade_tri *stri,
                                        const ql_raster_vertex *const s[3])
{
    ql_vec3 pv[3], nv[3];
    unsigned k;
    for (k = 0; k < 3; k++) {
        pv[k].x = ql__pclamp(s[k]->pos.x, 0);
        pv[k].y = ql__pclamp(s[k]->pos.y, 0);
        pv[k].z = ql__pclamp(s[k]->pos.z, 0);
        nv[k].x = ql__pclamp(s[k]->normal.x, 0);
        nv[k].y = ql__pclamp(s[k]->normal.y, 0);
        nv[k].z = ql__pclamp(s[k]->normal.z, 0);
    }
    ql_shade_prepare_triangle(prep, stri, pv, nv);
}

static uint32_t ql__tri_exact(const ql__bandv *v, const ql_raster_state *st,
                              const ql_raster_vertex *p0, const ql_raster_vertex *p1,
                              const ql_raster_vertex *p2, int want, bool whole)
{
    const ql_raster_vertex *s[3] = { p0, p1, p2 }, *tmp;
    ql__tri t;
    int64_t o;
    bool flip = false;
    int32_t ytop, ymid, ybot, ra, rm, rb, x0, y0;
    ql__walk w;
    unsigned k;
    uint32_t em;
    bool lean;

    /* Sort by y; track the permutation's parity for the winding. */
    if (s[1]->y < s[0]->y) { tmp = s[0]; s[0] = s[1]; s[1] = tmp; flip = !flip; }
    if (s[2]->y < s[1]->y) { tmp = s[1]; s[1] = s[2]; s[2] = tmp; flip = !flip; }
    if (s[1]->y < s[0]->y) { tmp = s[0]; s[0] = s[1]; s[1] = tmp; flip = !flip; }
    x0 = s[0]->x;
    y0 = s[0]->y;
    t.g.dx1 = s[1]->x - x0;
    t.g.dy1 = s[1]->y - y0;
    t.g.dx2 = s[2]->x - x0;
    t.g.dy2 = s[2]->y - y0;
    em = ql__uabs(t.g.dx1) | ql__uabs(t.g.dy1) | ql__uabs(t.g.dx2) | ql__uabs(t.g.dy2);
    if ((em >> 15) == 0)
        o = (int64_t)(t.g.dx1 * t.g.dy2 - t.g.dx2 * t.g.dy1);
    else
        o = ql__smul64(t.g.dx1, t.g.dy2) - ql__smul64(t.g.dx2, t.g.dy1);
    if (o == 0)
        return 0;
    if (want && ((o < 0) != flip) != (want < 0))
        return 0;

    ytop = y0;
    ymid = s[1]->y;
    ybot = s[2]->y;
    ra = ql__rowc(ytop);
    rm = ql__rowc(ymid);
    rb = ql__rowc(ybot);
    if (ra < v->r0) ra = v->r0;
    if (rb > v->r1) rb = v->r1;
    if (ra >= rb)
        return 0;

    ql__tri_bind(&t, v, st);
    t.ztest = st->depth_test && v->depth;
    t.pinc = false;
    t.fast = false;
    {
        int32_t xmin = x0, xmax = x0;
        for (k = 1; k < 3; k++) {
            if (s[k]->x < xmin) xmin = s[k]->x;
            if (s[k]->x > xmax) xmax = s[k]->x;
        }
        /* No column centre 16 c + 8 in [xmin, xmax): nothing to draw. */
        if (xmax <= 8 || xmin > 16 * (v->w - 1) + 8)
            return 0;
        t.safe = xmax - xmin <= QL__SAFE && ybot - ytop <= QL__SAFE;
        /* every span inside the columns [0, w) and below QL__CHUNK pixels */
        lean = QL__SPECIALISE && t.ztest && xmin >= 0 && xmax <= 16 * v->w && xmax - xmin < 16 * QL__CHUNK;
    }

    /* Reciprocal of |o| and the anchor. */
    {
        uint64_t mag = o < 0 ? 0u - (uint64_t)o : (uint64_t)o;
        uint32_t m;
        if ((mag >> 32) == 0) {
            /* as ql__norm64 for |o| < 2^32 */
            unsigned sz = ql__clz32((uint32_t)mag);
            t.g.e = -(int32_t)sz;
            m = (uint32_t)mag << sz;
        } else {
            m = ql__norm64(mag, &t.g.e);
        }
        t.g.oneg = o < 0;
        t.g.small = (em >> 12) == 0;
        t.g.il = ql__recip16(m >> 16);          /* floor((2^32 - 1) / (m >> 16)), in (2^16, 2^17) */
        t.g.inv = t.g.il << 15;
        t.g.il -= 65536u;
        /* em < 2^L: |d| < 2^(30 - L) keeps each product below 2^30 */
        t.g.lim = em < 128u ? 1u << 23 : em < 512u ? 1u << 21 : em < 2048u ? 1u << 19 : 1u << 18;
        t.g.rsh = t.g.small && t.g.e > -27 && t.g.e < 5 ? (unsigned)(27 + t.g.e) : 0u;
        t.g.c0 = ql__fl16(x0);
        t.g.r0 = ql__fl16(y0);
        t.g.ox = 16 * t.g.c0 + 8 - x0;
        t.g.oy = 16 * t.g.r0 + 8 - y0;
    }
    if (t.ztest)
        ql__plane_small(&t.z, &t.g, 256 * s[0]->z + 128, 256 * s[1]->z + 128, 256 * s[2]->z + 128);
    else
        t.z.a = 0, t.z.gx = t.z.gy = t.z.gx5 = 0;

    switch (st->shading) {
    case QL_SHADE_GOURAUD: {
        uint32_t any = 0;
        for (k = 0; k < 3; k++)
            any |= (uint32_t)s[k]->color.r | (uint32_t)s[k]->color.g | (uint32_t)s[k]->color.b;
        if (v->bpp == 2 && !v->gamma && any < 65536u) {
            /* The usual case (RGB565, every channel in [0, 1): nothing to
             * clamp) straight into the planes: the same values as below. */
            ql__plane_small(&t.u.ch[0], &t.g, (int32_t)(31u * (uint32_t)s[0]->color.r),
                            (int32_t)(31u * (uint32_t)s[1]->color.r), (int32_t)(31u * (uint32_t)s[2]->color.r));
            ql__plane_small(&t.u.ch[1], &t.g, (int32_t)(63u * (uint32_t)s[0]->color.g),
                            (int32_t)(63u * (uint32_t)s[1]->color.g), (int32_t)(63u * (uint32_t)s[2]->color.g));
            ql__plane_small(&t.u.ch[2], &t.g, (int32_t)(31u * (uint32_t)s[0]->color.b),
                            (int32_t)(31u * (uint32_t)s[1]->color.b), (int32_t)(31u * (uint32_t)s[2]->color.b));
            t.grb = (t.u.ch[0].gx5 << 16) + t.u.ch[2].gx5;
            t.ggw = t.u.ch[1].gx << 10;
            t.lev[0] = t.lev[2] = 31u, t.lev[1] = 63u;
            break;
        }
        ql__gouraud_any(&t, v, s);
        break;
    }
    case QL_SHADE_PHONG: {
        t.fast = st->prep && st->prep->usable;
        if (t.fast && ql__pinc_setup(&t, s)) {
            t.fast = false;
            t.pinc = true;
            break;
        }
        if (t.fast)
            ql__stri_setup(st->prep, &t.stri, s);
        t.fbn = ql__fbits(ql__v3(&s[0]->normal), ql__v3(&s[1]->normal), ql__v3(&s[2]->normal));
        t.fbp = ql__fbits(ql__v3(&s[0]->pos), ql__v3(&s[1]->pos), ql__v3(&s[2]->pos));
        for (k = 0; k < 3; k++) {
            ql__plane_set(&t.u.ph[k], &t.g, ql__pclamp(ql__v3(&s[0]->normal)[k], t.fbn),
                           ql__pclamp(ql__v3(&s[1]->normal)[k], t.fbn),
                           ql__pclamp(ql__v3(&s[2]->normal)[k], t.fbn));
            ql__plane_set(&t.u.ph[3 + k], &t.g, ql__pclamp(ql__v3(&s[0]->pos)[k], t.fbp),
                           ql__pclamp(ql__v3(&s[1]->pos)[k], t.fbp),
                           ql__pclamp(ql__v3(&s[2]->pos)[k], t.fbp));
        }
        break;
    }
    default:
        if (!v->dither) {
            t.flat[0] = ql__pack(v, st->flat_color, 0, 0);
            t.flat[1] = t.flat[2] = t.flat[3] = t.flat[0];
        }
        break;
    }

    w.longleft = o > 0;
    w.xm = s[1]->x;
    w.ym = ymid;
    w.xb = s[2]->x;
    w.yb = ybot;
    if (whole && v->cy && v->cid != QL__NOCARRY && rb < ql__rowc(ybot) && rb < v->h &&
        (st->shading != QL_SHADE_FLAT || !v->dither)) {
        ql__carry_put_s(v, &t, s, w.longleft, lean, (unsigned)st->shading);
    }
    return ql__tri_run(&t, &w, st, x0, ytop, ra, rm, rb, lean);
}

/* ----------------------------------------------- carried set-ups: bands */

bool ql__carry_init(uint32_t *h, uint32_t count, const void *owner)
{
    uint32_t k;
    if (!h || count < QL__CARRY_HDR + 2u * QL__E_MAX)
        return false;
    for (k = 0; k < QL__CARRY_HDR; k++)
        h[k] = 0;
    h[QL__H_MAGIC] = QL__CARRY_MAGIC;
    ql__cptr(&h[QL__H_OWNER], owner);
    h[QL__H_COUNT] = count;
    h[QL__H_HALF] = (count - QL__CARRY_HDR) / 2u;
    return true;
}

/* Whether h is a header ql__carry_init wrote for this owner and buffer
 * size, with cursors inside their halves. */
static bool ql__carry_ok(const uint32_t *h, uint32_t count, const void *owner)
{
    uint32_t o[2];
    ql__cptr(o, owner);
    return h && h[QL__H_MAGIC] == QL__CARRY_MAGIC && h[QL__H_OWNER] == o[0] &&
           h[QL__H_OWNER + 1] == o[1] && h[QL__H_COUNT] == count && count >= QL__CARRY_HDR &&
           h[QL__H_HALF] == (count - QL__CARRY_HDR) / 2u && h[QL__H_RDH] <= 1u &&
           h[QL__H_WR] <= h[QL__H_HALF] && h[QL__H_RDEND] <= h[QL__H_HALF] &&
           h[QL__H_RD] <= h[QL__H_RDEND];
}

uint32_t *ql__carry_band(uint32_t *h, uint32_t count, const void *owner, const ql__bandv *v,
                         unsigned shading)
{
    uint32_t key = (uint32_t)v->fmt | (v->dither ? 0x100u : 0u) | (v->depth ? 0x200u : 0u) |
                   (uint32_t)shading << 12;
    uint32_t g[2];
    if (!ql__carry_ok(h, count, owner))
        return 0;
    ql__cptr(g, v->gamma);
    if (h[QL__H_CONT] == 1u && h[QL__H_NEXT] == (uint32_t)v->y0 && h[QL__H_KEY] == key &&
        h[QL__H_W] == (uint32_t)v->w && h[QL__H_GAMMA] == g[0] && h[QL__H_GAMMA + 1] == g[1]) {
        /* the band below the last one: read what it stored */
        h[QL__H_RDH] ^= 1u;
        h[QL__H_RDEND] = h[QL__H_WR];
    } else {
        h[QL__H_RDEND] = 0;
    }
    h[QL__H_RD] = 0;
    h[QL__H_WR] = 0;
    h[QL__H_CONT] = 1;
    h[QL__H_NEXT] = (uint32_t)v->r1;
    h[QL__H_KEY] = key;
    h[QL__H_W] = (uint32_t)v->w;
    h[QL__H_GAMMA] = g[0];
    h[QL__H_GAMMA + 1] = g[1];
    return h;
}

bool ql__carry_draw(const ql__bandv *v, const ql_raster_state *st, uint32_t *px)
{
    uint32_t *h = v->cy, id = v->cid;
    const uint32_t *base, *e, *w;
    uint32_t rd, end, meta, k, n;
    unsigned fl, shading;
    int32_t sx[3], sy[3], ra, rm, rb;
    ql__tri t;
    ql__walk wk;
    if (!h)
        return false;
    base = h + QL__CARRY_HDR + h[QL__H_RDH] * h[QL__H_HALF];
    rd = h[QL__H_RD];
    end = h[QL__H_RDEND];
    /* entries come in triangle order: skip those of triangles passed over
     * (an entry's length was checked when it was stored; checked again) */
    while (rd < end && base[rd + QL__E_ID] < id) {
        n = base[rd + QL__E_META] & 0xFFFFu;
        if (n < QL__E_U || n > QL__E_MAX || n > end - rd) {
            rd = end;
            break;
        }
        rd += n;
    }
    if (rd >= end || base[rd + QL__E_ID] != id) {
        h[QL__H_RD] = rd;
        return false;
    }
    e = base + rd;
    meta = e[QL__E_META];
    n = meta & 0xFFFFu;
    if (n < QL__E_U || n > QL__E_MAX || n > end - rd) {
        h[QL__H_RD] = end;
        return false;
    }
    h[QL__H_RD] = rd + n;
    shading = (meta >> 16) & 0xFFu;
    fl = meta >> 24;
    /* another triangle in this slot (the mesh changed), or another state */
    if (e[QL__E_VI] != v->cvi[0] || e[QL__E_VI + 1] != v->cvi[1] || shading != (unsigned)st->shading)
        return false;
    for (k = 0; k < 3; k++) {
        sx[k] = ql__cs32(e[QL__E_X + k]);
        sy[k] = ql__cs32(e[QL__E_Y + k]);
    }
    ql__tri_bind(&t, v, st);
    t.ztest = (fl & QL__CF_ZTEST) != 0;
    t.safe = (fl & QL__CF_SAFE) != 0;
    t.fast = (fl & QL__CF_FAST) != 0;
    t.pinc = (fl & QL__CF_PINC) != 0;
    w = ql__cget_plane(e + QL__E_Z, &t.z);
    switch (shading) {
    case QL_SHADE_GOURAUD:
        for (k = 0; k < 3; k++)
            w = ql__cget_plane(w, &t.u.ch[k]);
        t.grb = w[0];
        t.ggw = w[1];
        t.lev[0] = w[2];
        t.lev[1] = w[3];
        t.lev[2] = w[4];
        w += 5;
        break;
    case QL_SHADE_PHONG:
        if (t.pinc) {
            ql__pinc *pi = &t.u.pi;
            unsigned nl, j;
            if (!st->prep || st->prep->light_count > QL_PREP_MAX_LIGHTS)
                return false;       /* (not the state it was set up with) */
            nl = st->prep->light_count;
            w = ql__cget_i8s(w, pi->pli, QL_PREP_MAX_LIGHTS);
            {
                int8_t b[1];
                (void)ql__cget_i8s(w, b, 1);
                pi->pvi = b[0];
            }
            pi->pnv = (uint8_t)((*w >> 8) & 0xFFu);
            pi->lerp = (uint8_t)((*w++ >> 16) & 0xFFu);
            if (pi->lerp > QL__LERP_ALL)
                return false;
            /* every vector index inside pv (the spans index their states by them) */
            if (pi->pnv > QL__PV || pi->pvi >= (int)pi->pnv)
                return false;
            for (k = 0; k < nl; k++) {
                if (pi->pli[k] >= (int)pi->pnv)
                    return false;
                if (pi->pli[k] < 0)
                    for (j = 0; j < 3; j++)
                        pi->pcl[k][j] = ql__cs32(*w++);
            }
            if (pi->pvi < 0)
                for (j = 0; j < 3; j++)
                    pi->pcv[j] = ql__cs32(*w++);
            for (k = 0; k < pi->pnv; k++) {
                for (j = 0; j < 3; j++) {
                    pi->pv[k].pl[j].a = w[0];
                    pi->pv[k].pl[j].gx = w[1];
                    pi->pv[k].pl[j].gy = w[2];
                    pi->pv[k].pl[j].gx5 = 0;
                    w += 3;
                }
                pi->pv[k].sh0 = *w++ & 30u;     /* (even, below 32 whatever the buffer holds) */
                pi->pv[k].lo0 = QL__LERPS(pi->lerp, k) ? QL__LERP_K : 0x40000000u >> pi->pv[k].sh0;
            }
        } else {
            int8_t b[2 + QL_PREP_MAX_LIGHTS];
            for (k = 0; k < 6; k++)
                w = ql__cget_plane(w, &t.u.ph[k]);
            t.fbn = *w++;
            t.fbp = *w++;
            w = ql__cget_i8s(w, b, 2u + QL_PREP_MAX_LIGHTS);
            t.stri.sh_n = b[0];
            t.stri.sh_v = b[1];
            for (k = 0; k < QL_PREP_MAX_LIGHTS; k++)
                t.stri.sh_l[k] = b[2 + k];
        }
        break;
    default:
        for (k = 0; k < 4; k++)
            t.flat[k] = w[k];
        w += 4;
        break;
    }
    if ((uint32_t)(w - e) != n)
        return false;               /* not an entry ql__carry_put wrote */
    ra = ql__rowc(sy[0]);
    rm = ql__rowc(sy[1]);
    rb = ql__rowc(sy[2]);
    if (ra < v->r0) ra = v->r0;
    if (rb > v->r1) rb = v->r1;
    *px = 0;
    if (ra >= rb)
        return true;
    wk.longleft = (fl & QL__CF_LONGLEFT) != 0;
    wk.xm = sx[1];
    wk.ym = sy[1];
    wk.xb = sx[2];
    wk.yb = sy[2];
    /* on below this band too: keep it for the next */
    if (rb < ql__rowc(sy[2]) && rb < v->h)
        ql__carry_put(v, &t, sx, sy, wk.longleft, (fl & QL__CF_LEAN) != 0, shading);
    h[QL__H_REUSED]++;
    *px = ql__tri_run(&t, &wk, st, sx[0], sy[0], ra, rm, rb, (fl & QL__CF_LEAN) != 0);
    return true;
}

void ql__carry_figures(const uint32_t *h, uint32_t count, const void *owner, uint32_t out[3])
{
    bool ok = ql__carry_ok(h, count, owner);
    out[0] = ok ? h[QL__H_REUSED] : 0u;
    out[1] = ok ? h[QL__H_STORED] : 0u;
    out[2] = ok ? h[QL__H_DROPPED] : 0u;
}

/* --------------------------------------------------- huge coordinates */

/* Clip vertices are raster vertices: int32 coordinates hold every point
 * of a clipped int32 triangle (only ql__cross's midpoints need 64 bits). */
typedef ql_raster_vertex ql__cv;

/* a + (b - a) t / 2^32 for one Q16 value, t in [0, 2^32). */
static ql_fix ql__lerp32(ql_fix a, ql_fix b, uint32_t t)
{
    /* a (1 - t) + b t, each term exact to within 1 LSB. */
    uint32_t ta = 0u - t;  /* 2^32 - t */
    int32_t pa, pb;
    if (!t)
        return a;
    pa = (int32_t)ql__umulhi(ql__uabs(a), ta);   /* < 2^31 */
    pb = (int32_t)ql__umulhi(ql__uabs(b), t);
    return ql__adds(a < 0 ? -pa : pa, b < 0 ? -pb : pb);
}

/* The point where segment a-b crosses coordinate `lim` on axis `axis`
 * (a inside, b outside), found by bisection: within 1 subpixel, inside. */
static ql__cv ql__cross(const ql__cv *a, const ql__cv *b, int axis, int64_t lim, bool below)
{
    int64_t ix = a->x, iy = a->y, ox = b->x, oy = b->y;
    uint32_t ti = 0, to = 0xFFFFFFFFu;
    ql__cv r;
    int i;
    for (i = 0; i < 34; i++) {
        /* floor of the mean; |coordinates| < 2^32 */
        int64_t mx = (int64_t)(((uint64_t)(ix + ox) + ((uint64_t)1 << 40)) >> 1) - ((int64_t)1 << 39);
        int64_t my = (int64_t)(((uint64_t)(iy + oy) + ((uint64_t)1 << 40)) >> 1) - ((int64_t)1 << 39);
        uint32_t tm = ti + (to - ti) / 2;
        int64_t c = axis ? my : mx;
        bool in = below ? c <= lim : c >= lim;
        if (in) { ix = mx; iy = my; ti = tm; }
        else { ox = mx; oy = my; to = tm; }
    }
    r = *a;
    r.x = (int32_t)ix;     /* between the two ends: within int32 */
    r.y = (int32_t)iy;
    r.z = (uint16_t)ql__lerp32(a->z, b->z, ti);
    r.color.r = ql__lerp32(a->color.r, b->color.r, ti);
    r.color.g = ql__lerp32(a->color.g, b->color.g, ti);
    r.color.b = ql__lerp32(a->color.b, b->color.b, ti);
    r.normal.x = ql__lerp32(a->normal.x, b->normal.x, ti);
    r.normal.y = ql__lerp32(a->normal.y, b->normal.y, ti);
    r.normal.z = ql__lerp32(a->normal.z, b->normal.z, ti);
    r.pos.x = ql__lerp32(a->pos.x, b->pos.x, ti);
    r.pos.y = ql__lerp32(a->pos.y, b->pos.y, ti);
    r.pos.z = ql__lerp32(a->pos.z, b->pos.z, ti);
    return r;
}

/*
 * The triangle clipped to |x|, |y| <= QL__CLIPLIM (subpixels) into out:
 * the vertex count (below 3: nothing left).  A call of its own, so its
 * work buffer is gone before the pieces are drawn (the deepest stack of a
 * draw call does not hold both).  Clipping a triangle against
 * four lines leaves at most 7 vertices; 9 leaves room for crossings that
 * rounding moves.
 */
#define QL__CLIP_MAX 9
static QL__NOINLINE unsigned ql__clip_poly(const ql_raster_vertex *const p[3], ql_raster_vertex out[QL__CLIP_MAX])
{
    ql__cv buf[QL__CLIP_MAX];   /* passes alternate between out and buf */
    unsigned n = 3, pass, i;
    for (i = 0; i < 3; i++)
        out[i] = *p[i];
    for (pass = 0; pass < 4; pass++) {
        const ql__cv *in = pass & 1 ? buf : out;
        ql__cv *o = pass & 1 ? out : buf;
        int axis = (int)(pass >> 1);
        bool below = (pass & 1) != 0;
        int64_t lim = below ? QL__CLIPLIM : -QL__CLIPLIM;
        unsigned m = 0;
        for (i = 0; i < n && m + 2 <= QL__CLIP_MAX; i++) {
            const ql__cv *a = &in[i], *b = &in[(i + 1) % n];
            int64_t ca = axis ? a->y : a->x, cb = axis ? b->y : b->x;
            bool ina = below ? ca <= lim : ca >= lim, inb = below ? cb <= lim : cb >= lim;
            if (ina)
                o[m++] = *a;
            if (ina != inb) {
                /* From the inside end, whatever the edge's direction, so
                 * triangles sharing the edge clip it alike. */
                const ql__cv *pi = ina ? a : b, *po = ina ? b : a;
                o[m++] = ql__cross(pi, po, axis, lim, below);
            }
        }
        n = m;
        if (n < 3)
            return 0;
    }
    return n;                   /* four passes: the result is in out */
}

QL__ALWAYS_INLINE uint32_t ql__tri_clip(const ql__bandv *v, const ql_raster_state *st,
                                  const ql_raster_vertex *const p[3], int want)
{
    ql_raster_vertex q[QL__CLIP_MAX];
    unsigned n = ql__clip_poly(p, q), i;
    uint32_t drawn = 0;
    for (i = 1; i + 1 < n; i++)
        drawn += ql__tri_exact(v, st, &q[0], &q[i], &q[i + 1], want, false);
    return drawn;
}

/* ------------------------------------------------------------------ API */

/* For ql_config(): whether the assembly span was compiled in. */
unsigned ql__raster_config(void)
{
    return QL__ASM_M0 ? QL_CONFIG_BIT_RASTER_ASM : 0u;
}


/* The bounding magnitude of a triangle's screen coordinates and the
 * winding it must have (-1 front only, 0 either). */
QL__ALWAYS_INLINE uint32_t ql__tri_big(const ql_raster_state *st, const ql_raster_vertex *v0,
                              const ql_raster_vertex *v1, const ql_raster_vertex *v2, int *want)
{
    /* Front = negative orientation (counter-clockwise on a y-down screen). */
    *want = st->cull_back ? -1 : 0;
    return ql__uabs(v0->x) | ql__uabs(v0->y) | ql__uabs(v1->x) | ql__uabs(v1->y) |
           ql__uabs(v2->x) | ql__uabs(v2->y);
}

/* A triangle with a coordinate of 2^26 subpixels or more: its exact
 * winding, then the pieces of ql__tri_clip.  Out of line: the draw call's
 * triangles never come here (ql__raster_tri_guard). */
static QL__NOINLINE uint32_t ql__tri_huge(const ql__bandv *pv, const ql_raster_state *st,
                                          const ql_raster_vertex *v0, const ql_raster_vertex *v1,
                                          const ql_raster_vertex *v2, int want)
{
    const ql_raster_vertex *p[3];
    p[0] = v0;
    p[1] = v1;
    p[2] = v2;
    {
        /* Exact orientation sign with |differences| < 2^32. */
        int64_t dx1 = (int64_t)v1->x - v0->x, dy1 = (int64_t)v1->y - v0->y;
        int64_t dx2 = (int64_t)v2->x - v0->x, dy2 = (int64_t)v2->y - v0->y;
        uint64_t a = ql__umul64((uint32_t)(dx1 < 0 ? -dx1 : dx1), (uint32_t)(dy2 < 0 ? -dy2 : dy2));
        uint64_t b = ql__umul64((uint32_t)(dx2 < 0 ? -dx2 : dx2), (uint32_t)(dy1 < 0 ? -dy1 : dy1));
        bool an = a != 0 && (dx1 < 0) != (dy2 < 0), bn = b != 0 && (dx2 < 0) != (dy1 < 0);
        int sign; /* of (+-a) - (+-b) */
        if (!an && bn) sign = 1;
        else if (an && !bn) sign = -1;
        else if (!an) sign = a > b ? 1 : a < b ? -1 : 0;
        else sign = a > b ? -1 : a < b ? 1 : 0;
        if (sign == 0 || (want && sign > 0))
            return 0;
        /* The pieces keep the triangle's winding; a piece that rounding
         * flipped is dropped rather than drawn. */
        want = sign;
    }
    return ql__tri_clip(pv, st, p, want);
}

/* ql__raster_tri_view, or ql__raster_tri_guard with guard (no clipping of
 * huge triangles: not drawn). */
QL__ALWAYS_INLINE uint32_t ql__tri_view(const ql__bandv *pv, const ql_raster_state *st,
                                        const ql_raster_vertex *v0, const ql_raster_vertex *v1,
                                        const ql_raster_vertex *v2, bool guard)
{
    int want;
    uint32_t big;
    if (pv->r0 >= pv->r1 || (unsigned)st->shading > (unsigned)QL_SHADE_PHONG)
        return 0;
    big = ql__tri_big(st, v0, v1, v2, &want);
    if (big < (uint32_t)QL__EXACT)
        return ql__tri_exact(pv, st, v0, v1, v2, want, true);
    return guard ? 0u : ql__tri_huge(pv, st, v0, v1, v2, want);
}

uint32_t ql__raster_tri_view(const ql__bandv *pv, const ql_raster_state *st,
                             const ql_raster_vertex *v0, const ql_raster_vertex *v1,
                             const ql_raster_vertex *v2)
{
    return ql__tri_view(pv, st, v0, v1, v2, false);
}

uint32_t ql__raster_tri_guard(const ql__bandv *pv, const ql_raster_state *st,
                              const ql_raster_vertex *v0, const ql_raster_vertex *v1,
                              const ql_raster_vertex *v2)
{
    return ql__tri_view(pv, st, v0, v1, v2, true);   /* not a guard-band triangle: 0 (ql_raster.h) */
}

uint32_t ql_raster_triangle(const ql_band *band, const ql_raster_state *st,
                            const ql_raster_vertex *v0, const ql_raster_vertex *v1,
                            const ql_raster_vertex *v2)
{
    ql__bandv v;
    if (!st || !v0 || !v1 || !v2 || !ql__band_view(band, &v))
        return 0;
    return ql__raster_tri_view(&v, st, v0, v1, v2);
}

void ql_raster_rows(const ql_raster_vertex *v0, const ql_raster_vertex *v1,
                    const ql_raster_vertex *v2, int32_t height,
                    int32_t *row0, int32_t *row1)
{
    int32_t lo, hi, a, b;
    if (!row0 || !row1)
        return;
    *row0 = *row1 = 0;
    if (!v0 || !v1 || !v2)
        return;
    lo = v0->y < v1->y ? v0->y : v1->y;
    if (v2->y < lo) lo = v2->y;
    hi = v0->y > v1->y ? v0->y : v1->y;
    if (v2->y > hi) hi = v2->y;
    /* Rows whose centre 16 r + 8 lies in [lo, hi); computed in 64 bits. */
    a = (int32_t)((int64_t)(((uint64_t)((int64_t)lo + 7) + ((uint64_t)1 << 35)) >> 4) -
                  ((int64_t)1 << 31));
    b = (int32_t)((int64_t)(((uint64_t)((int64_t)hi + 7) + ((uint64_t)1 << 35)) >> 4) -
                  ((int64_t)1 << 31));
    /* Both ends clipped to [0, height]; an empty range stays empty. */
    if (a > height) a = height;
    if (a < 0) a = 0;
    if (b > height) b = height;
    if (b < a) b = a;
    *row0 = a;
    *row1 = b;
}
