/*
 * src/frame.c - the band walk: clear, render, hash, flush.
 */
#include <qlight/frame.h>
#include "ql_raster.h"

#define QL__BAND_HASHED 0x1u   /* hash holds what the panel shows */
#define QL__BAND_CLEAN  0x2u   /* skip this band in the next frame */

int ql_frame_init(ql_frame *f, const ql_frame_config *cfg)
{
    int32_t rows;
    if (!f)
        return -1;
    f->stats.bands = f->stats.rendered = f->stats.flushed = 0;
    f->stats.unchanged = f->stats.skipped = 0;
    f->started = 0;
    f->done = 0;
    f->cur = 0;
    f->ok = false;
    f->rows = f->count = 0;
    if (!cfg)
        return -1;
    f->cfg = *cfg;
    if (cfg->width < 1 || cfg->width > QL_SCREEN_MAX || cfg->height < 1 ||
        cfg->height > QL_SCREEN_MAX || cfg->band_rows < 0 || !cfg->pixels[0] ||
        !ql_format_bytes(cfg->format))
        return -1;
    rows = cfg->band_rows ? cfg->band_rows : QL_FRAME_DEFAULT_ROWS;
    if (rows > cfg->height)
        rows = cfg->height;
    f->rows = rows;
    f->count = (cfg->height + rows - 1) / rows;
    f->ok = true;
    return 0;
}

int32_t ql_frame_band_count(const ql_frame *f)
{
    return f && f->ok ? f->count : 0;
}

/* 32-bit hash of a band's bytes (word-wise where aligned). */
static uint32_t ql__hash(const uint8_t *p, size_t n)
{
    uint32_t h = 0x811C9DC5u ^ (uint32_t)n;
    size_t i = 0;
    if (((uintptr_t)p & 3u) == 0) {
        for (; i + 4 <= n; i += 4) {
            h = (h ^ ql__load32a(p + i)) * 0x01000193u;
            h ^= h >> 15;
        }
    }
    for (; i < n; i++)
        h = (h ^ p[i]) * 0x01000193u;
    h ^= h >> 16;
    h *= 0x85EBCA6Bu;
    h ^= h >> 13;
    return h;
}

/* Wait until at most `n` transfers are outstanding. */
static void ql__wait(ql_frame *f, uint32_t n)
{
    while (f->started - f->done > n) {
        if (f->cfg.idle)
            f->cfg.idle(f->cfg.user);
    }
}

int ql_frame_render(ql_frame *f)
{
    const ql_frame_config *c;
    bool dbl;
    int32_t i;
    size_t bpp;
    if (!f || !f->ok)
        return -1;
    c = &f->cfg;
    dbl = c->pixels[1] != 0;
    bpp = ql_format_bytes(c->format);
    f->stats.bands = f->count;
    f->stats.rendered = f->stats.flushed = f->stats.unchanged = f->stats.skipped = 0;
    for (i = 0; i < f->count; i++) {
        int32_t y0 = i * f->rows;
        int32_t n = c->height - y0 < f->rows ? c->height - y0 : f->rows;
        ql_frame_band *st = c->bands ? &c->bands[i] : 0;
        void *buf;
        ql_band band;
        if (st && (st->flags & QL__BAND_CLEAN)) {
            st->flags &= (uint8_t)~QL__BAND_CLEAN;
            f->stats.skipped++;
            continue;
        }
        buf = c->pixels[dbl ? f->cur : 0];
        /* The buffer we render into is never the one flushed last; the one
         * flushed before that may still be in transfer. */
        if (dbl)
            ql__wait(f, 1);
        ql_band_init(&band, c->format, c->width, c->height, y0, n, buf, c->depth);
        band.dither = c->dither;
        band.gamma = c->gamma;
        ql_band_clear(&band, c->clear_color, QL_DEPTH_FAR);
        if (c->render)
            c->render(c->user, &band);
        f->stats.rendered++;
        if (st) {
            uint32_t h = ql__hash((const uint8_t *)buf, (size_t)n * (size_t)c->width * bpp);
            if ((st->flags & QL__BAND_HASHED) && st->hash == h) {
                f->stats.unchanged++;
                continue;
            }
            st->hash = h;
            st->flags |= QL__BAND_HASHED;
        }
        if (c->flush) {
            if (dbl)
                f->started++;
            c->flush(c->user, 0, y0, c->width - 1, y0 + n - 1, buf);
        }
        f->stats.flushed++;
        if (dbl)
            f->cur ^= 1u;
    }
    if (dbl)
        ql__wait(f, 0);
    return 0;
}

void ql_frame_mark_clean(ql_frame *f, int32_t y0, int32_t y1)
{
    int32_t i, a, b;
    if (!f || !f->ok || !f->cfg.bands || y1 <= y0)
        return;
    if (y0 < 0) y0 = 0;
    if (y1 > f->cfg.height) y1 = f->cfg.height;
    if (y1 <= y0)
        return;
    a = y0 / f->rows;
    b = (y1 - 1) / f->rows;
    for (i = a; i <= b; i++)
        f->cfg.bands[i].flags |= QL__BAND_CLEAN;
}

void ql_frame_invalidate(ql_frame *f)
{
    int32_t i;
    if (!f || !f->ok || !f->cfg.bands)
        return;
    for (i = 0; i < f->count; i++)
        f->cfg.bands[i].flags &= (uint8_t)~QL__BAND_HASHED;
}

void ql_frame_flush_done(ql_frame *f)
{
    if (f && f->done != f->started)
        f->done = f->done + 1u;
}
