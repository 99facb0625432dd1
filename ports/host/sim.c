/*
 * ports/host/sim.c - render a named scene on the host (see sim.h).
 */
#include "sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <qlight/draw.h>
#include <qlight/frame.h>

#include "obj.h"
#include "ppm.h"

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
        /* framed like the scene: the file's mesh is centred and scaled to
         * the bounding sphere of the scene's own mesh, then put where it is */
        ql_vec3 c = { 0, 0, 0 };
        ql_fix r = QL_FIX_ONE;
        ql_obj_options opt;
        ql_obj *o = calloc(1, sizeof *o);
        if (!o) {
            set_err(err, errlen, ": out of memory", obj);
            qlsim_job_free(job);
            return -1;
        }
        if (ql_mesh_bounds(&job->mesh, &c, &r) != 0 || r <= 0)
            r = QL_FIX_ONE;
        memset(&opt, 0, sizeof opt);
        opt.fit_radius = ql_ref_d(r);
        if (ql_obj_load(obj, &opt, o, err, errlen) != 0) {
            free(o);
            qlsim_job_free(job);
            return -1;
        }
        free(job->storage);
        job->storage = NULL;
        job->obj = o;
        job->mesh = o->mesh;
        job->fit_scale = QL_FIX_ONE;
        job->fit_center.x = -c.x;
        job->fit_center.y = -c.y;
        job->fit_center.z = -c.z;
    }
    return 0;
}

void qlsim_job_free(qlsim_job *job)
{
    if (!job)
        return;
    free(job->storage);
    job->storage = NULL;
    if (job->obj) {
        ql_obj_free(job->obj);
        free(job->obj);
        job->obj = NULL;
    }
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

/* ------------------------------------------------------------ fixed path */

static void draw_params(const qlsim_job *job, const ql_mat4 *m, const ql_mat4 *v, const ql_mat4 *p,
                        const ql_scene *scene, ql_draw_params *dp)
{
    memset(dp, 0, sizeof *dp);
    dp->mesh = &job->mesh;
    dp->model = m;
    dp->view = v;
    dp->proj = p;
    dp->scene = scene;
    dp->material = &job->def->material;
    dp->shading = job->shading == QLS_SHADE_FLAT      ? QL_SHADE_FLAT
                  : job->shading == QLS_SHADE_GOURAUD ? QL_SHADE_GOURAUD
                                                      : QL_SHADE_PHONG;
    dp->flags = job->cull_back ? 0u : QL_DRAW_NO_CULL;
}

/* Everything one fixed-point frame needs (heap buffers). */
typedef struct {
    const qlsim_job *job;
    ql_mat4          m, v, p;
    ql_scene         scene;
    ql_shade_prep    prep;      /* job->prepared */
    ql_draw_ctx      draw;
    ql_draw_vertex  *verts;
    ql_draw_tri     *tris;
    uint32_t        *carry;     /* SIM_CARRY_WORDS for ql_draw_set_carry */
    uint8_t         *rgb;       /* frame image, or NULL */
    uint8_t         *covered;   /* or NULL */
    uint16_t        *depth;     /* the whole frame's depth, or NULL */
} fixed_frame;

/* Words of the carry buffer: 64 KB, room for every repeat of the named
 * scenes at their default sizes. */
#define SIM_CARRY_WORDS 16384u

static void fixed_release(fixed_frame *f)
{
    free(f->verts);
    free(f->tris);
    free(f->carry);
    f->verts = NULL;
    f->tris = NULL;
    f->carry = NULL;
}

static int fixed_begin(fixed_frame *f, const qlsim_job *job, unsigned frame, unsigned frames,
                       char *err, size_t errlen)
{
    ql_draw_params dp;
    int rc;
    memset(f, 0, sizeof *f);
    f->job = job;
    qlsim_matrices(job, frame, frames, &f->m, &f->v, &f->p);
    f->scene = qls_light_scene(job->def, job->specular);
    draw_params(job, &f->m, &f->v, &f->p, &f->scene, &dp);
    if (job->prepared && ql_shade_prepare(&f->prep, &f->scene, &job->def->material))
        dp.prep = &f->prep;
    f->verts = malloc((job->mesh.vertex_count + 1) * sizeof *f->verts);
    f->tris = malloc((job->mesh.triangle_count + 1) * sizeof *f->tris);
    f->carry = malloc(SIM_CARRY_WORDS * sizeof *f->carry);
    if (!f->verts || !f->tris || !f->carry) {
        fixed_release(f);
        set_err(err, errlen, "out of memory (vertex buffer)", NULL);
        return -1;
    }
    rc = ql_draw_begin(&f->draw, &dp, job->width, job->height, f->verts, job->mesh.vertex_count,
                       f->tris, job->mesh.triangle_count);
    if (rc != QL_DRAW_OK) {
        char msg[96];
        snprintf(msg, sizeof msg, "ql_draw_begin failed (%d)", rc);
        fixed_release(f);
        set_err(err, errlen, msg, NULL);
        return -1;
    }
    /* set-ups carried across band edges (the same pixels, less work) */
    ql_draw_set_carry(&f->draw, f->carry, SIM_CARRY_WORDS);
    return 0;
}

static void fixed_render_cb(void *user, const ql_band *band)
{
    fixed_frame *f = user;
    int32_t r, x, w = band->width;
    (void)ql_draw_band(&f->draw, band);
    for (r = 0; r < band->rows && band->y0 + r < band->height; r++) {
        size_t row = (size_t)(band->y0 + r) * (size_t)w;
        for (x = 0; x < w; x++) {
            uint16_t d = band->depth[(size_t)r * (size_t)w + (size_t)x];
            if (f->covered)
                f->covered[row + (size_t)x] = d != QL_DEPTH_FAR;
            if (f->depth)
                f->depth[row + (size_t)x] = d;
        }
    }
}

static void fixed_flush_cb(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
                           const void *pixels)
{
    fixed_frame *f = user;
    int w = f->job->width;
    (void)x0;
    (void)x1;
    if (f->rgb)
        (void)ql_ppm_from_pixels((int)f->job->format, pixels, 0, w, y1 - y0 + 1,
                                 f->rgb + (size_t)y0 * (size_t)w * 3u);
}

/*
* The triangle the fixed pipeline chose at each pixel.  The draw call's own
 * rasterizer is run again over the frame's vertex buffer, triangle by
 * triangle in mesh order, with the same culling and depth test, each
 * triangle flat-filled with its number (24 bits through an RGB888 band).
 * Since the depth values and the order are those of the draw call, the
 * winner at every pixel is the draw call's (the caller can confirm it: the
 * depth buffer must equal the real frame's bit for bit).  Triangles that
 * take the clipping path are not reproduced: where the real frame's depth
 * (frame_depth) is nearer than anything this pass drew, a clipped triangle
 * won, and the pixel gets -2.
 */
static int fixed_tri_ids(const fixed_frame *f, const uint16_t *frame_depth, int32_t *tri,
                         uint16_t *id_depth)
{
    const qlsim_job *job = f->job;
    int W = job->width, H = job->height;
    size_t npix = (size_t)W * (size_t)H, i;
    uint8_t *px = malloc(npix * 3);
    ql_band band;
    ql_raster_state st;
    uint32_t t;
    if (!px)
        return -1;
    ql_band_init(&band, QL_FMT_RGB888, W, H, 0, H, px, id_depth);
    ql_band_clear(&band, (ql_rgb){ 0, 0, 0 }, QL_DEPTH_FAR);
    memset(&st, 0, sizeof st);
    st.shading = QL_SHADE_FLAT;
    st.depth_test = true;
    st.cull_back = job->cull_back != 0;
    for (t = 0; t < job->mesh.triangle_count && f->draw.visible; t++) {
        const ql_index *ix = job->mesh.indices + 3 * (size_t)t;
        ql_raster_vertex rv[3];
        uint32_t id = t + 1, k, clipped = 0;
        memset(rv, 0, sizeof rv);
        if (ix[0] >= job->mesh.vertex_count || ix[1] >= job->mesh.vertex_count ||
            ix[2] >= job->mesh.vertex_count)
            continue;
        for (k = 0; k < 3; k++) {
            const ql_draw_vertex *dv = &f->verts[ix[k]];
            rv[k].x = dv->x;
            rv[k].y = dv->y;
            rv[k].z = dv->z;
            clipped |= dv->clip;
        }
        if (clipped)
            continue;   /* the clipping path: not reproduced */
        /* channel value c / 255 exactly packs to c: I = ceil(c * 65536 / 255) */
        st.flat_color.r = (ql_fix)((((id >> 16) & 255u) * 65536u + 254u) / 255u);
        st.flat_color.g = (ql_fix)((((id >> 8) & 255u) * 65536u + 254u) / 255u);
        st.flat_color.b = (ql_fix)(((id & 255u) * 65536u + 254u) / 255u);
        (void)ql_raster_triangle(&band, &st, &rv[0], &rv[1], &rv[2]);
    }
    for (i = 0; i < npix; i++) {
        uint32_t id = (uint32_t)px[3 * i] << 16 | (uint32_t)px[3 * i + 1] << 8 | px[3 * i + 2];
        if (frame_depth[i] < id_depth[i])
            tri[i] = -2;
        else
            tri[i] = id == 0 ? -1 : (int32_t)(id - 1);
    }
    free(px);
    return 0;
}

int qlsim_render_fixed_ex(const qlsim_job *job, unsigned frame, unsigned frames,
                          uint8_t *rgb, uint8_t *covered, int32_t *tri, uint16_t *depth,
                          uint16_t *tri_depth, char *err, size_t errlen)
{
    fixed_frame f;
    ql_frame fr;
    ql_frame_config cfg;
    unsigned bpp = ql_format_bytes(job->format);
    int rows = job->band_lines > 0 ? job->band_lines : QL_FRAME_DEFAULT_ROWS;
    void *band_px;
    uint16_t *band_depth, *own_depth = NULL;
    int rc = 0;

    if (rows > job->height)
        rows = job->height;
    if (fixed_begin(&f, job, frame, frames, err, errlen) != 0)
        return -1;
    f.rgb = rgb;
    f.covered = covered;
    f.depth = depth;
    if (tri && !depth) {   /* the id pass needs the frame's depth */
        f.depth = own_depth = malloc((size_t)job->width * (size_t)job->height * sizeof *own_depth);
        if (!own_depth) {
            set_err(err, errlen, "out of memory (depth)", NULL);
            fixed_release(&f);
            return -1;
        }
    }
    band_px = malloc((size_t)rows * (size_t)job->width * bpp + 4);
    band_depth = malloc((size_t)rows * (size_t)job->width * sizeof *band_depth);
    if (!band_px || !band_depth) {
        set_err(err, errlen, "out of memory (band buffers)", NULL);
        rc = -1;
        goto out;
    }
    memset(&cfg, 0, sizeof cfg);
    cfg.format = job->format;
    cfg.width = job->width;
    cfg.height = job->height;
    cfg.band_rows = rows;
    cfg.pixels[0] = band_px;
    cfg.depth = band_depth;
    cfg.dither = job->dither != 0;
    cfg.clear_color = job->def->background;
    cfg.render = fixed_render_cb;
    cfg.flush = fixed_flush_cb;
    cfg.user = &f;
    if (ql_frame_init(&fr, &cfg) != 0 || ql_frame_render(&fr) != 0) {
        set_err(err, errlen, "ql_frame_init/ql_frame_render refused the frame", NULL);
        rc = -1;
        goto out;
    }
    if (tri) {
        uint16_t *td = tri_depth ? tri_depth
                                 : malloc((size_t)job->width * (size_t)job->height * sizeof *td);
        if (!td || fixed_tri_ids(&f, f.depth, tri, td) != 0) {
            set_err(err, errlen, "out of memory (triangle ids)", NULL);
            rc = -1;
        }
        if (td != tri_depth)
            free(td);
    }
out:
    free(band_px);
    free(band_depth);
    free(own_depth);
    fixed_release(&f);
    return rc;
}

int qlsim_render_fixed(const qlsim_job *job, unsigned frame, unsigned frames,
                       uint8_t *rgb, uint8_t *covered, int32_t *tri,
                       char *err, size_t errlen)
{
    return qlsim_render_fixed_ex(job, frame, frames, rgb, covered, tri, NULL, NULL, err, errlen);
}

int qlsim_snapped(const qlsim_job *job, unsigned frame, unsigned frames,
                  ql_screen_pos *snapped, uint8_t *snapped_ok)
{
    fixed_frame f;
    uint32_t i;
    if (fixed_begin(&f, job, frame, frames, NULL, 0) != 0)
        return -1;
    for (i = 0; i < job->mesh.vertex_count; i++)
        snapped_ok[i] = ql_draw_vertex_screen(&f.draw, i, &snapped[i]) == 0;
    fixed_release(&f);
    return 0;
}

int qlsim_has_tri_ids(void)
{
    return 1;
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
    if (qlsim_snapped(job, frame, frames, snapped, ok) != 0)
        memset(ok, 0, job->mesh.vertex_count + 1);   /* own snapping */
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
