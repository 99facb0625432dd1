/*
 * ports/host/sim.c - render a named scene on the host (see sim.h).
 */
#include "sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <qlight/frame.h>

/* ------------------------------------------------------------------ job */

const char *qlsim_shading_name(qls_shading s)
{
    switch (s) {
    case QLS_SHADE_FLAT: return "flat";
    case QLS_SHADE_GOURAUD: return "gouraud";
    case QLS_SHADE_PHONG: return "phong";
    }
    return "?";
}

const char *qlsim_format_name(ql_format f)
{
    switch (f) {
    case QL_FMT_RGB565: return "rgb565";
    case QL_FMT_RGB565_BE: return "rgb565be";
    case QL_FMT_RGB888: return "rgb888";
    case QL_FMT_GRAY8: return "gray8";
    }
    return "?";
}

static void set_err(char *err, size_t errlen, const char *msg, const char *arg)
{
    if (err && errlen)
        snprintf(err, errlen, "%s%s", arg ? arg : "", msg);
}

int qlsim_job_init(qlsim_job *job, const char *scene, const char *obj,
                   char *err, size_t errlen)
{
    uint32_t nv, nt;
    memset(job, 0, sizeof *job);
    job->def = scene ? qls_scene_by_name(scene) : qls_default_scene();
    if (!job->def) {
        set_err(err, errlen, ": unknown scene (accepted: sphere, teapot, torus, cube)", scene);
        return -1;
    }
    job->shading = job->def->shading;
    job->specular = job->def->specular;
    job->width = (int)job->def->width;
    job->height = (int)job->def->height;
    job->band_lines = QL_FRAME_DEFAULT_ROWS;
    job->format = QL_FMT_RGB888;
    job->cull_back = 1;

    qls_mesh_counts(job->def, &nv, &nt);
    if (nv > 0) {
        size_t bytes = (size_t)nv * 2 * sizeof(ql_vec3) + (size_t)nt * 3 * sizeof(ql_index);
        ql_vec3 *pos;
        job->storage = malloc(bytes);
        if (!job->storage) {
            set_err(err, errlen, ": out of memory for the mesh", job->def->name);
            return -1;
        }
        pos = job->storage;
        if (qls_build_mesh(job->def, &job->mesh, pos, pos + nv, (ql_index *)(pos + 2 * (size_t)nv),
                           nv, nt) != 0) {
            set_err(err, errlen, ": mesh generator refused the scene's parameters", job->def->name);
            qlsim_job_free(job);
            return -1;
        }
    } else if (qls_build_mesh(job->def, &job->mesh, NULL, NULL, NULL, 0, 0) != 0) {
        set_err(err, errlen, ": the scene's mesh is not available in this build", job->def->name);
        return -1;
    }
    if (obj) {
        set_err(err, errlen, ": --obj: the OBJ reader is not available in this build", obj);
        qlsim_job_free(job);
        return -1;
    }
    return 0;
}

void qlsim_job_free(qlsim_job *job)
{
    if (!job)
        return;
    free(job->storage);
    job->storage = NULL;
    memset(&job->mesh, 0, sizeof job->mesh);
}

/* ------------------------------------------------------------- matrices */

void qlsim_matrices(const qlsim_job *job, unsigned frame, unsigned frames,
                    ql_mat4 *model, ql_mat4 *view, ql_mat4 *proj)
{
    qls_model_matrix(job->def, frame, frames, model);
    if (job->fit_scale) {
        ql_mat4 s, t;
        ql_vec3 c = job->fit_center;
        ql_mat4_scale(&s, (ql_vec3){ job->fit_scale, job->fit_scale, job->fit_scale });
        ql_mat4_translate(&t, (ql_vec3){ -c.x, -c.y, -c.z });
        ql_mat4_mul(&s, &s, &t);
        ql_mat4_mul(model, model, &s);
    }
    qls_view_matrix(job->def, view);
    qls_projection_matrix(job->def, (unsigned)job->width, (unsigned)job->height, proj);
}

void qlsim_matrices_d(const qlsim_job *job, unsigned frame, unsigned frames,
                      ql_refp_mat4 *model, ql_refp_mat4 *view, ql_refp_mat4 *proj)
{
    const qls_scene_def *d = job->def;
    ql_refp_mat4 t, ry, rx, s;
    double k = d->scale ? ql_ref_d(d->scale) : 1.0;
    uint32_t ang = (uint32_t)d->rot_y + (uint32_t)qls_turntable_angle(frame, frames);
    ql_ref_vec3 eye = ql_ref_vec(d->eye), target = ql_ref_vec(d->target), up = ql_ref_vec(d->up);

    ql_refp_translate(&t, ql_ref_d(d->translate.x), ql_ref_d(d->translate.y),
                      ql_ref_d(d->translate.z));
    ql_refp_rotate_y(&ry, (ql_angle)(ang & 0xFFFFu));
    ql_refp_rotate_x(&rx, d->rot_x);
    ql_refp_scale(&s, k, k, k);
    ql_refp_mul(model, &rx, &s);
    ql_refp_mul(model, &ry, model);
    ql_refp_mul(model, &t, model);
    if (job->fit_scale) {
        ql_refp_mat4 fs, ft;
        double f = ql_ref_d(job->fit_scale);
        ql_refp_scale(&fs, f, f, f);
        ql_refp_translate(&ft, -ql_ref_d(job->fit_center.x), -ql_ref_d(job->fit_center.y),
                          -ql_ref_d(job->fit_center.z));
        ql_refp_mul(&fs, &fs, &ft);
        ql_refp_mul(model, model, &fs);
    }
    (void)ql_refp_look_at(view, eye, target, up);
    ql_refp_perspective(proj, d->fovy, (double)job->width / (double)job->height,
                        ql_ref_d(d->znear), ql_ref_d(d->zfar));
}

/* ------------------------------------------------------------ snapping */

int qlsim_snapped(const qlsim_job *job, unsigned frame, unsigned frames,
                  ql_screen_pos *snapped, uint8_t *snapped_ok)
{
    ql_mat4 m, v, p, mvp;
    ql_viewport vp;
    uint32_t i;
    qlsim_matrices(job, frame, frames, &m, &v, &p);
    ql_mat4_mul(&mvp, &v, &m);
    ql_mat4_mul(&mvp, &p, &mvp);
    vp.width = job->width;
    vp.height = job->height;
    for (i = 0; i < job->mesh.vertex_count; i++) {
        ql_vec4 c = ql_mat4_transform(&mvp, job->mesh.positions[i]);
        snapped[i] = ql_viewport_map(&vp, c);
        snapped_ok[i] = ql_clip_outcode(c, QL_CLIP_NEAR, 0) == 0 && c.w > 0;
    }
    return 0;
}

int qlsim_has_tri_ids(void)
{
    return 0;
}

/* ----------------------------------------------------------- fixed path */

int qlsim_render_fixed(const qlsim_job *job, unsigned frame, unsigned frames,
                       uint8_t *rgb, uint8_t *covered, int32_t *tri,
                       char *err, size_t errlen)
{
    (void)job;
    (void)frame;
    (void)frames;
    (void)rgb;
    (void)covered;
    (void)tri;
    set_err(err, errlen, "the fixed-point draw call is not available in this build yet", NULL);
    return -1;
}

/* ------------------------------------------------------- reference path */

int qlsim_render_reference(const qlsim_job *job, unsigned frame, unsigned frames,
                           uint8_t *rgb, int32_t *tri, char *err, size_t errlen)
{
    const qls_scene_def *d = job->def;
    ql_ref_light lights[QLS_MAX_LIGHTS];
    ql_refp_params p;
    ql_refp_mesh m;
    ql_refp_frame out;
    ql_ref_rgb *color;
    ql_screen_pos *snapped;
    uint8_t *ok;
    uint32_t *idx;
    size_t npix = (size_t)job->width * (size_t)job->height, i;
    unsigned l;
    int rc, x, y;

    memset(&p, 0, sizeof p);
    for (l = 0; l < d->light_count && l < QLS_MAX_LIGHTS; l++)
        lights[l] = ql_ref_light_q(&d->lights[l]);
    p.scene.ambient = ql_ref_rgb_q(d->ambient);
    p.scene.lights = lights;
    p.scene.light_count = l;
    p.scene.viewer = ql_ref_vec(d->eye);
    p.scene.local_viewer = 1;
    p.scene.specular_model = job->specular;
    p.material = ql_ref_material_q(&d->material);
    p.shading = job->shading == QLS_SHADE_FLAT      ? QL_REFP_FLAT
                : job->shading == QLS_SHADE_GOURAUD ? QL_REFP_GOURAUD
                                                    : QL_REFP_PHONG;
    p.cull_back = job->cull_back;
    p.perspective_correct = 0;   /* raster.h: affine in screen space */
    p.width = job->width;
    p.height = job->height;
    p.background = ql_ref_rgb_q(d->background);
    qlsim_matrices_d(job, frame, frames, &p.model, &p.view, &p.proj);

    color = malloc(npix * sizeof *color);
    snapped = malloc((job->mesh.vertex_count + 1) * sizeof *snapped);
    ok = malloc(job->mesh.vertex_count + 1);
    idx = malloc(((size_t)job->mesh.triangle_count * 3 + 1) * sizeof *idx);
    if (!color || !snapped || !ok || !idx) {
        free(color);
        free(snapped);
        free(ok);
        free(idx);
        set_err(err, errlen, "out of memory (reference pipeline)", NULL);
        return -1;
    }
    qlsim_snapped(job, frame, frames, snapped, ok);
    p.snapped = snapped;
    p.snapped_ok = ok;
    for (i = 0; i < (size_t)job->mesh.triangle_count * 3; i++)
        idx[i] = job->mesh.indices[i];
    m.positions = job->mesh.positions;
    m.normals = job->mesh.normals;
    m.vertex_count = job->mesh.vertex_count;
    m.indices = idx;
    m.triangle_count = job->mesh.triangle_count;
    out.color = color;
    out.tri = tri;
    out.depth = NULL;
    rc = ql_refp_render(&p, &m, &out, NULL);
    if (rc == 0 && rgb) {
        for (y = 0; y < job->height; y++)
            for (x = 0; x < job->width; x++) {
                size_t k = (size_t)y * (size_t)job->width + (size_t)x;
                ql_refp_pack(color[k], (int)job->format, job->dither, x, y, rgb + 3 * k);
            }
    }
    free(color);
    free(snapped);
    free(ok);
    free(idx);
    if (rc != 0)
        set_err(err, errlen, "reference pipeline: bad parameters", NULL);
    return rc;
}
