/*
 * examples/linux/scene_teapot.c - what qlight-panel shows: a named scene of
 * ports/host/scenes.h (the teapot by default) on a turntable, drawn with
 * the draw call (qlight/draw.h) band by band through the frame helper
 * (qlight/frame.h) in RGB565 big-endian, with dirty-band tracking: bands
 * whose pixels hash the same as last sent are not flushed.
 */
#include "scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <qlight/draw.h>
#include <qlight/frame.h>
#include "sim.h"

struct qld_scene {
    qlsim_job job;
    int job_ok;
    ql_frame frame;
    ql_frame_band *bands;
    void *px;
    uint16_t *depth;
    ql_draw_vertex *verts;
    ql_draw_tri *tris;
    ql_draw_ctx draw;
    ql_scene lights;
    ql_mat4 m, v, p;
    unsigned turn;       /* frames per turntable revolution */
    qld_flush_fn flush;
    void *flush_user;
    int err;
};

static void render_cb(void *user, const ql_band *band)
{
    qld_scene *s = user;
    (void)ql_draw_band(&s->draw, band);
}

static void flush_cb(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const void *pixels)
{
    qld_scene *s = user;
    int e;
    if (s->err) return; /* the bus failed: send nothing more this frame */
    e = s->flush(s->flush_user, x0, y0, x1, y1, (const uint8_t *)pixels);
    if (e) s->err = e;
}

qld_scene *qld_scene_new(const char *name, int width, int height, int band_lines, int shading, int dirty,
                         char *err, size_t errlen)
{
    qld_scene *s = calloc(1, sizeof *s);
    ql_frame_config cfg;
    int rows = band_lines < height ? band_lines : height, nb;
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    if (qlsim_job_init(&s->job, name, NULL, err, errlen) != 0) {
        free(s);
        return NULL;
    }
    s->job_ok = 1;
    s->job.width = width;
    s->job.height = height;
    s->job.band_lines = rows;
    s->job.format = QL_FMT_RGB565_BE;
    s->job.shading = shading == QLD_SHADE_FLAT ? QLS_SHADE_FLAT
                     : shading == QLD_SHADE_GOURAUD ? QLS_SHADE_GOURAUD : QLS_SHADE_PHONG;
    s->turn = 120;
    nb = QL_FRAME_BAND_COUNT(height, rows);
    s->bands = calloc((size_t)nb, sizeof *s->bands);
    s->px = malloc((size_t)rows * (size_t)width * 2 + 4);
    s->depth = malloc((size_t)rows * (size_t)width * sizeof *s->depth);
    s->verts = malloc(((size_t)s->job.mesh.vertex_count + 1) * sizeof *s->verts);
    s->tris = malloc(((size_t)s->job.mesh.triangle_count + 1) * sizeof *s->tris);
    if (!s->bands || !s->px || !s->depth || !s->verts || !s->tris) {
        snprintf(err, errlen, "out of memory");
        qld_scene_free(s);
        return NULL;
    }
    memset(&cfg, 0, sizeof cfg);
    cfg.format = QL_FMT_RGB565_BE;
    cfg.width = width;
    cfg.height = height;
    cfg.band_rows = rows;
    cfg.pixels[0] = s->px;
    cfg.depth = s->depth;
    cfg.clear_color = s->job.def->background;
    cfg.bands = dirty ? s->bands : NULL;
    cfg.render = render_cb;
    cfg.flush = flush_cb;
    cfg.user = s;
    if (ql_frame_init(&s->frame, &cfg) != 0) {
        snprintf(err, errlen, "ql_frame_init refused a %dx%d frame of %d-row bands", width, height, rows);
        qld_scene_free(s);
        return NULL;
    }
    return s;
}

int qld_scene_frame(qld_scene *s, uint32_t frame, qld_flush_fn flush, void *user, unsigned long *skipped)
{
    ql_draw_params dp;
    int rc;
    qlsim_matrices(&s->job, frame % s->turn, s->turn, &s->m, &s->v, &s->p);
    s->lights = qls_light_scene(s->job.def, s->job.specular);
    memset(&dp, 0, sizeof dp);
    dp.mesh = &s->job.mesh;
    dp.model = &s->m;
    dp.view = &s->v;
    dp.proj = &s->p;
    dp.scene = &s->lights;
    dp.material = &s->job.def->material;
    dp.shading = (ql_shading)s->job.shading;
    rc = ql_draw_begin(&s->draw, &dp, s->job.width, s->job.height, s->verts, s->job.mesh.vertex_count, s->tris,
                       s->job.mesh.triangle_count);
    if (rc != QL_DRAW_OK && rc != QL_DRAW_ERR_SMALL) return QL_PANEL_ERR_ARG;
    s->flush = flush;
    s->flush_user = user;
    s->err = 0;
    if (ql_frame_render(&s->frame) != 0) return QL_PANEL_ERR_ARG;
    *skipped += (unsigned long)(s->frame.stats.unchanged + s->frame.stats.skipped);
    return s->err;
}

void qld_scene_free(qld_scene *s)
{
    if (!s) return;
    if (s->job_ok) qlsim_job_free(&s->job);
    free(s->bands);
    free(s->px);
    free(s->depth);
    free(s->verts);
    free(s->tris);
    free(s);
}
