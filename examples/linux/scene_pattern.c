/*
 * examples/linux/scene_pattern.c - a test pattern for qlight-panel: colour
 * bars with a corner marker (so rotation and mirroring are visible) and a
 * square moving round the picture (so dirty bands can be skipped).
 */
#include "scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct qld_scene {
    int w, h, band;
    int dirty;
    uint8_t *px;
    uint32_t *hash;
    uint8_t *valid;
};

qld_scene *qld_scene_new(int width, int height, int band_lines, int shading, int dirty, char *err, size_t errlen)
{
    qld_scene *s = calloc(1, sizeof *s);
    int nb = (height + band_lines - 1) / band_lines;
    (void)shading;
    if (!s) goto oom;
    s->w = width;
    s->h = height;
    s->band = band_lines;
    s->dirty = dirty;
    s->px = malloc((size_t)width * (size_t)band_lines * 2);
    s->hash = calloc((size_t)nb, sizeof *s->hash);
    s->valid = calloc((size_t)nb, 1);
    if (!s->px || !s->hash || !s->valid) goto oom;
    return s;
oom:
    snprintf(err, errlen, "out of memory");
    qld_scene_free(s);
    return NULL;
}

static uint16_t rgb565(unsigned r, unsigned g, unsigned b)
{
    return (uint16_t)(((r >> 3) << 11) | ((g >> 2) << 5) | (b >> 3));
}

static uint16_t pixel(const qld_scene *s, int x, int y, int bx, int by)
{
    static const uint8_t bars[8][3] = {{255, 255, 255}, {255, 255, 0}, {0, 255, 255}, {0, 255, 0},
                                       {255, 0, 255},   {255, 0, 0},   {0, 0, 255},   {0, 0, 0}};
    int k = x * 8 / s->w;
    unsigned shade = (unsigned)(255 - y * 200 / s->h);
    if (x < 16 && y < 16) return rgb565(255, 0, 0); /* top-left marker */
    if (x >= bx && x < bx + 24 && y >= by && y < by + 24) return rgb565(255, 255, 255);
    return rgb565(bars[k][0] * shade / 255u, bars[k][1] * shade / 255u, bars[k][2] * shade / 255u);
}

int qld_scene_frame(qld_scene *s, uint32_t frame, qld_flush_fn flush, void *user, unsigned long *skipped)
{
    int bx, by, per = 2 * (s->w - 24) + 2 * (s->h - 24);
    int t = (int)(frame * 4u % (uint32_t)per);
    if (t < s->w - 24) { bx = t; by = 0; }
    else if ((t -= s->w - 24) < s->h - 24) { bx = s->w - 24; by = t; }
    else if ((t -= s->h - 24) < s->w - 24) { bx = s->w - 24 - t; by = s->h - 24; }
    else { t -= s->w - 24; bx = 0; by = s->h - 24 - t; }
    for (int y0 = 0, b = 0; y0 < s->h; y0 += s->band, b++) {
        int y1 = y0 + s->band - 1 < s->h - 1 ? y0 + s->band - 1 : s->h - 1;
        uint32_t h = 2166136261u;
        uint8_t *p = s->px;
        int e;
        for (int y = y0; y <= y1; y++)
            for (int x = 0; x < s->w; x++) {
                uint16_t v = pixel(s, x, y, bx, by);
                *p++ = (uint8_t)(v >> 8);
                *p++ = (uint8_t)v;
                h = (h ^ v) * 16777619u;
            }
        if (s->dirty && s->valid[b] && s->hash[b] == h) {
            ++*skipped;
            continue;
        }
        e = flush(user, 0, y0, s->w - 1, y1, s->px);
        if (e) return e;
        s->hash[b] = h;
        s->valid[b] = 1;
    }
    return 0;
}

void qld_scene_free(qld_scene *s)
{
    if (!s) return;
    free(s->px);
    free(s->hash);
    free(s->valid);
    free(s);
}
