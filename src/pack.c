/*
 * src/pack.c - pixel formats, bands, packing, dither and gamma.
 * The conversions are the ones raster.h's contract states; raster.c's span
 * loops compute the same values by other (faster) routes.
 */
#include <qlight/raster.h>
#include "ql_raster.h"

const uint8_t ql__bayer[16] = {
    0, 8, 2, 10,
    12, 4, 14, 6,
    3, 11, 1, 9,
    15, 7, 13, 5,
};

/* round(32768 * sRGB(i / 256)), IEC 61966-2-1; tools/gen_gamma.py. */
const uint16_t ql_gamma_srgb[QL_GAMMA_SIZE] = {
        0,  1628,  2776,  3619,  4309,  4904,  5434,  5914,  6355,  6766,
     7150,  7513,  7857,  8184,  8497,  8798,  9087,  9365,  9634,  9895,
    10148, 10393, 10632, 10864, 11091, 11312, 11528, 11739, 11946, 12149,
    12347, 12542, 12733, 12920, 13105, 13286, 13464, 13639, 13812, 13982,
    14149, 14314, 14477, 14637, 14795, 14951, 15105, 15258, 15408, 15556,
    15703, 15848, 15992, 16133, 16274, 16412, 16550, 16685, 16820, 16953,
    17085, 17215, 17345, 17473, 17600, 17725, 17850, 17974, 18096, 18217,
    18338, 18457, 18576, 18693, 18810, 18925, 19040, 19154, 19267, 19379,
    19490, 19601, 19710, 19819, 19927, 20035, 20141, 20247, 20353, 20457,
    20561, 20664, 20767, 20869, 20970, 21071, 21171, 21270, 21369, 21467,
    21565, 21662, 21758, 21854, 21950, 22045, 22139, 22233, 22326, 22419,
    22511, 22603, 22695, 22785, 22876, 22966, 23055, 23144, 23233, 23321,
    23409, 23496, 23583, 23670, 23756, 23842, 23927, 24012, 24096, 24180,
    24264, 24347, 24430, 24513, 24595, 24677, 24759, 24840, 24921, 25001,
    25081, 25161, 25241, 25320, 25399, 25477, 25556, 25634, 25711, 25789,
    25866, 25942, 26019, 26095, 26171, 26246, 26321, 26396, 26471, 26545,
    26620, 26693, 26767, 26840, 26914, 26986, 27059, 27131, 27203, 27275,
    27347, 27418, 27489, 27560, 27631, 27701, 27771, 27841, 27911, 27980,
    28049, 28118, 28187, 28256, 28324, 28392, 28460, 28528, 28595, 28662,
    28729, 28796, 28863, 28929, 28996, 29062, 29127, 29193, 29259, 29324,
    29389, 29454, 29519, 29583, 29647, 29711, 29775, 29839, 29903, 29966,
    30030, 30093, 30155, 30218, 30281, 30343, 30405, 30467, 30529, 30591,
    30653, 30714, 30775, 30836, 30897, 30958, 31018, 31079, 31139, 31199,
    31259, 31319, 31379, 31438, 31498, 31557, 31616, 31675, 31734, 31792,
    31851, 31909, 31967, 32025, 32083, 32141, 32199, 32256, 32314, 32371,
    32428, 32485, 32542, 32599, 32655, 32712, 32768,
};

unsigned ql_format_bytes(ql_format fmt)
{
    switch (fmt) {
    case QL_FMT_RGB565:
    case QL_FMT_RGB565_BE: return 2;
    case QL_FMT_RGB888: return 3;
    case QL_FMT_GRAY8: return 1;
    default: return 0;
    }
}

bool ql__band_view(const ql_band *b, ql__bandv *v)
{
    unsigned bpp;
    v->r0 = v->r1 = 0;
    v->cy = 0;
    v->cid = QL__NOCARRY;
    v->cvi[0] = v->cvi[1] = 0;
    if (!b || !b->pixels || b->width < 1 || b->width > QL_SCREEN_MAX ||
        b->height < 1 || b->height > QL_SCREEN_MAX || b->rows < 0)
        return false;
    bpp = ql_format_bytes(b->format);
    if (!bpp)
        return false;
    v->stride = b->stride ? b->stride : (size_t)b->width * bpp;
    if (v->stride < (size_t)b->width * bpp)
        return false;
    /* 16-bit pixels are stored as uint16_t: rows must be 2-byte aligned. */
    if (bpp == 2 && (((uintptr_t)b->pixels | v->stride) & 1u))
        return false;
    v->pix = (uint8_t *)b->pixels;
    v->depth = b->depth;
    v->w = b->width;
    v->h = b->height;
    v->y0 = b->y0;
    v->fmt = b->format;
    v->bpp = bpp;
    v->dither = b->dither && b->format != QL_FMT_RGB888;
    v->gamma = b->gamma;
    /* r1 = min(y0 + rows, height) without forming y0 + rows (it may
     * overflow): rows >= 0 and height >= 1, so height - rows cannot. */
    v->r0 = b->y0 < 0 ? 0 : b->y0;
    v->r1 = b->y0 >= b->height - b->rows ? b->height : b->y0 + b->rows;
    if (v->r1 < v->r0)
        v->r1 = v->r0;
    return true;
}

int ql_band_init(ql_band *band, ql_format fmt, int32_t width, int32_t height,
                 int32_t y0, int32_t rows, void *pixels, uint16_t *depth)
{
    ql__bandv v;
    if (!band)
        return -1;
    band->format = fmt;
    band->width = width;
    band->height = height;
    band->y0 = y0;
    band->rows = rows;
    band->pixels = pixels;
    band->stride = 0;
    band->depth = depth;
    band->dither = false;
    band->gamma = 0;
    return ql__band_view(band, &v) ? 0 : -1;
}

uint32_t ql__pack(const ql__bandv *v, ql_rgb c, int32_t x, int32_t y)
{
    uint32_t r = ql__chan(c.r), g = ql__chan(c.g), b = ql__chan(c.b), off = 32768u;
    if (v->dither)
        off = 4096u * ql__bayer[((uint32_t)y & 3u) * 4u + ((uint32_t)x & 3u)] + 2048u;
    switch (v->fmt) {
    case QL_FMT_RGB565:
    case QL_FMT_RGB565_BE:
        if (v->gamma) {
            r = ql__gamma(v->gamma, r);
            g = ql__gamma(v->gamma, g);
            b = ql__gamma(v->gamma, b);
        }
        return ql__quant(r, 31, off) << 11 | ql__quant(g, 63, off) << 5 | ql__quant(b, 31, off);
    case QL_FMT_RGB888:
        if (v->gamma) {
            r = ql__gamma(v->gamma, r);
            g = ql__gamma(v->gamma, g);
            b = ql__gamma(v->gamma, b);
        }
        return ql__quant(r, 255, 32768u) << 16 | ql__quant(g, 255, 32768u) << 8 |
               ql__quant(b, 255, 32768u);
    case QL_FMT_GRAY8: {
        uint32_t l = ql__luma(r, g, b);
        if (v->gamma)
            l = ql__gamma(v->gamma, l);
        return ql__quant(l, 255, off);
    }
    default:
        return 0;
    }
}

uint32_t ql_pack(const ql_band *band, ql_rgb c, int32_t x, int32_t y)
{
    ql__bandv v;
    ql__band_view(band, &v);
    if (!band || !ql_format_bytes(band->format))
        return 0;
    v.fmt = band->format;
    v.dither = band->dither && band->format != QL_FMT_RGB888;
    v.gamma = band->gamma;
    return ql__pack(&v, c, x, y);
}

void *ql_band_pixel(const ql_band *band, int32_t x, int32_t y)
{
    ql__bandv v;
    if (!ql__band_view(band, &v) || x < 0 || x >= v.w || y < v.r0 || y >= v.r1)
        return 0;
    return v.pix + (size_t)(y - v.y0) * v.stride + (size_t)x * v.bpp;
}

void ql_band_put(const ql_band *band, int32_t x, int32_t y, ql_rgb c)
{
    ql_band_fill_rect(band, x, y, x + (x < INT32_MAX), y + (y < INT32_MAX), c);
}

/* n copies of v from p: two per 32-bit store where aligned (clears are a
 * visible part of a microcontroller frame). */
static void ql__fill16(uint16_t *p, size_t n, uint16_t v)
{
    if (n && ((uintptr_t)p & 2u)) {
        *p++ = v;
        n--;
    }
    {
        /* 32-bit stores through ql__store32a: the band is uint16_t. */
        uint8_t *w = (uint8_t *)(void *)p;
        uint32_t vv = (uint32_t)v * 0x10001u;
        size_t i, m = n >> 1;
        for (i = 0; i + 4 <= m; i += 4) {
            ql__store32a(w + 4 * i, vv);
            ql__store32a(w + 4 * i + 4, vv);
            ql__store32a(w + 4 * i + 8, vv);
            ql__store32a(w + 4 * i + 12, vv);
        }
        for (; i < m; i++)
            ql__store32a(w + 4 * i, vv);
        p += 2 * m;
    }
    if (n & 1u)
        *p = v;
}

/* Store px[(x - x0) & 3] at columns [x0, x1) of a row, format by format. */
static void ql__fill_row(ql_format fmt, uint8_t *rowp, int32_t x0, int32_t x1, const uint32_t px[4])
{
    int32_t x;
    switch (fmt) {
    case QL_FMT_RGB565:
    case QL_FMT_RGB565_BE: {
        uint16_t *p = (uint16_t *)(void *)rowp;
        uint16_t w[4];
        int k;
        const uint16_t probe = 1;
        bool swap = fmt == QL_FMT_RGB565_BE && *(const uint8_t *)&probe == 1;
        for (k = 0; k < 4; k++) {
            /* RGB565_BE: high byte first in memory, whatever the CPU's order */
            uint32_t q = px[k];
            w[k] = (uint16_t)(swap ? ((q & 0xFFu) << 8) | ((q >> 8) & 0xFFu) : q);
        }
        if (x1 <= x0)
            break;
        if (w[0] == w[1] && w[0] == w[2] && w[0] == w[3])
            ql__fill16(p + x0, (size_t)(x1 - x0), w[0]);
        else
            for (x = x0; x < x1; x++)
                p[x] = w[(uint32_t)(x - x0) & 3u];
        break;
    }
    case QL_FMT_RGB888:
        for (x = x0; x < x1; x++) {
            uint32_t q = px[(uint32_t)(x - x0) & 3u];
            rowp[3 * x] = (uint8_t)(q >> 16);
            rowp[3 * x + 1] = (uint8_t)(q >> 8);
            rowp[3 * x + 2] = (uint8_t)q;
        }
        break;
    default:
        for (x = x0; x < x1; x++)
            rowp[x] = (uint8_t)px[(uint32_t)(x - x0) & 3u];
        break;
    }
}

void ql_band_fill_rect(const ql_band *band, int32_t x0, int32_t y0,
                       int32_t x1, int32_t y1, ql_rgb c)
{
    ql__bandv v;
    int32_t y;
    if (!ql__band_view(band, &v))
        return;
    if (x0 < 0) x0 = 0;
    if (x1 > v.w) x1 = v.w;
    if (y0 < v.r0) y0 = v.r0;
    if (y1 > v.r1) y1 = v.r1;
    if (x0 >= x1)
        return;   /* (also keeps x0 + 3 below from overflowing) */
    for (y = y0; y < y1; y++) {
        uint8_t *rowp = v.pix + (size_t)(y - v.y0) * v.stride;
        uint32_t px[4];
        int32_t k;
        /* At most four distinct values along a row (dither period 4). */
        for (k = 0; k < 4; k++)
            px[k] = ql__pack(&v, c, x0 + k, y);
        ql__fill_row(v.fmt, rowp, x0, x1, px);
    }
}

void ql_band_clear(const ql_band *band, ql_rgb color, uint16_t depth)
{
    ql__bandv v;
    if (!ql__band_view(band, &v))
        return;
    ql_band_fill_rect(band, 0, v.r0, v.w, v.r1, color);
    if (v.depth)
        ql__fill16(v.depth + (size_t)(v.r0 - v.y0) * (size_t)v.w,
                   (size_t)(v.r1 - v.r0) * (size_t)v.w, depth);
}

void ql_pixel_rgb888(ql_format fmt, const void *px, uint8_t rgb[3])
{
    const uint8_t *p = (const uint8_t *)px;
    uint32_t v, r5, g6, b5;
    switch (fmt) {
    case QL_FMT_RGB565:
    case QL_FMT_RGB565_BE:
        if (fmt == QL_FMT_RGB565)
            v = *(const uint16_t *)px;
        else
            v = (uint32_t)p[0] << 8 | p[1];
        r5 = v >> 11;
        g6 = (v >> 5) & 63u;
        b5 = v & 31u;
        rgb[0] = (uint8_t)(r5 << 3 | r5 >> 2);
        rgb[1] = (uint8_t)(g6 << 2 | g6 >> 4);
        rgb[2] = (uint8_t)(b5 << 3 | b5 >> 2);
        break;
    case QL_FMT_RGB888:
        rgb[0] = p[0];
        rgb[1] = p[1];
        rgb[2] = p[2];
        break;
    case QL_FMT_GRAY8:
        rgb[0] = rgb[1] = rgb[2] = p[0];
        break;
    default:
        rgb[0] = rgb[1] = rgb[2] = 0;
        break;
    }
}
