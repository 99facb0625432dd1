/*
 * tests/test_pipeline.c - the fixed-point pipeline against the double one.
 *
 * For the teapot and torus scenes, Gouraud and Phong (and flat on the
 * teapot and the cube), RGB888: the fixed
 * pipeline (frame.h + draw.h, band by band, as qlight-sim renders) and the
 * double-precision pipeline of ports/host/ref/pipeline.c, fed the fixed
 * pipeline's snapped vertex positions (ql_draw_vertex_screen) and doing
 * everything else in double.  Over the pixels where both chose the same
 * triangle: >= 99% within 1 level (every channel), none beyond 3.
 *
 * "The triangle the fixed pipeline chose" comes from re-running the
 * library's rasterizer over the draw call's vertex buffer with triangle
 * numbers as flat colours (ports/host/sim.c); this test first checks that
 * the re-run's depth buffer equals the real frame's bit for bit, so the
 * numbers are the draw call's own choice and not a guess.
 *
 * Gouraud with params.prep (ql_shade_fast per vertex): the simulator has
 * no prep switch, so this file draws the same frame itself (the
 * simulator's draw parameters, bands and format); without prep that frame
 * must equal the simulator's byte for byte (so the setup is the same),
 * and with prep its geometry (depth, hence the triangle at each pixel) is
 * unchanged, so the same-triangle pixels of the exact frame are compared
 * with the double pipeline under the same bounds.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qtest.h"
#include "sim.h"
#include "ppm.h"
#include <qlight/draw.h>
#include <qlight/frame.h>

/* The simulator's fixed frame (ports/host/sim.c: draw parameters, 16-line
 * bands in job->format, no dither) drawn here, with prep when not NULL.
 * rgb: width * height * 3 bytes as displayed. */
typedef struct {
    const qlsim_job *job;
    ql_draw_ctx      draw;
    uint8_t         *rgb;
} own_frame;

static void own_render(void *user, const ql_band *band)
{
    own_frame *f = user;
    (void)ql_draw_band(&f->draw, band);
}

static void own_flush(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const void *pixels)
{
    own_frame *f = user;
    (void)x0;
    (void)x1;
    (void)ql_ppm_from_pixels((int)f->job->format, pixels, 0, f->job->width, y1 - y0 + 1,
                             f->rgb + (size_t)y0 * (size_t)f->job->width * 3u);
}

static int own_fixed(const qlsim_job *job, unsigned frame, unsigned frames, const ql_shade_prep *prep,
                     ql_shade_prep *prep_out, uint8_t *rgb)
{
    ql_mat4 m, v, p;
    ql_scene scene;
    ql_draw_params dp;
    ql_frame fr;
    ql_frame_config cfg;
    own_frame f;
    int rows = job->band_lines > 0 ? job->band_lines : QL_FRAME_DEFAULT_ROWS, rc = 0;
    void *band_px;
    uint16_t *band_depth;
    ql_draw_vertex *verts = malloc((job->mesh.vertex_count + 1) * sizeof *verts);
    ql_draw_tri *tris = malloc((job->mesh.triangle_count + 1) * sizeof *tris);
    if (rows > job->height)
        rows = job->height;
    band_px = malloc((size_t)rows * (size_t)job->width * ql_format_bytes(job->format) + 4);
    band_depth = malloc((size_t)rows * (size_t)job->width * sizeof *band_depth);
    qlsim_matrices(job, frame, frames, &m, &v, &p);
    scene = qls_light_scene(job->def, job->specular);
    memset(&dp, 0, sizeof dp);
    dp.mesh = &job->mesh;
    dp.model = &m;
    dp.view = &v;
    dp.proj = &p;
    dp.scene = &scene;
    dp.material = &job->def->material;
    dp.shading = job->shading == QLS_SHADE_FLAT      ? QL_SHADE_FLAT
                 : job->shading == QLS_SHADE_GOURAUD ? QL_SHADE_GOURAUD
                                                     : QL_SHADE_PHONG;
    dp.flags = job->cull_back ? 0u : QL_DRAW_NO_CULL;
    if (prep_out) {
        /* prepared here, from this frame's own scene (as a caller does) */
        if (!ql_shade_prepare(prep_out, &scene, &job->def->material))
            rc = -1;
        dp.prep = prep_out;
    } else {
        dp.prep = prep;
    }
    f.job = job;
    f.rgb = rgb;
    if (rc == 0 && verts && tris && band_px && band_depth &&
        ql_draw_begin(&f.draw, &dp, job->width, job->height, verts, job->mesh.vertex_count, tris,
                      job->mesh.triangle_count) == QL_DRAW_OK) {
        memset(&cfg, 0, sizeof cfg);
        cfg.format = job->format;
        cfg.width = job->width;
        cfg.height = job->height;
        cfg.band_rows = rows;
        cfg.pixels[0] = band_px;
        cfg.depth = band_depth;
        cfg.dither = job->dither != 0;
        cfg.clear_color = job->def->background;
        cfg.render = own_render;
        cfg.flush = own_flush;
        cfg.user = &f;
        if (ql_frame_init(&fr, &cfg) != 0 || ql_frame_render(&fr) != 0)
            rc = -1;
    } else {
        rc = -1;
    }
    free(verts);
    free(tris);
    free(band_px);
    free(band_depth);
    return rc;
}

/* def: NULL, or a scene definition replacing the named one (camera tests) */
static void run_def(const char *scene, const qls_scene_def *def, qls_shading shading,
                    unsigned frame, unsigned frames)
{
    char name[160], err[256];
    qlsim_job job;
    size_t npix, i;
    uint8_t *fx, *rf, *cov;
    int32_t *tf, *tr;
    uint16_t *depth, *tdepth;
    long cov_f = 0, cov_r = 0, both = 0, same = 0, differ = 0, within1 = 0, beyond3 = 0;
    long depth_mismatch = 0, clipped = 0, cov_mismatch = 0, union_mismatch = 0;
    long hist[8] = { 0 }, clipped_ref = 0;
    int maxd = 0, rc;
    double sse = 0, sum = 0;

    snprintf(name, sizeof name, "pipeline: %s %s frame %u/%u, fixed vs double over same-triangle "
             "pixels", scene, qlsim_shading_name(shading), frame, frames);
    qt_case(name);
    rc = qlsim_job_init(&job, scene, NULL, err, sizeof err);
    QT_CHECK(rc == 0, "job: %s", err);
    if (rc != 0) {
        qt_end();
        return;
    }
    if (def)
        job.def = def;
    job.shading = shading;
    job.format = QL_FMT_RGB888;
    npix = (size_t)job.width * (size_t)job.height;
    fx = malloc(npix * 3);
    rf = malloc(npix * 3);
    cov = malloc(npix);
    tf = malloc(npix * sizeof *tf);
    tr = malloc(npix * sizeof *tr);
    depth = malloc(npix * sizeof *depth);
    tdepth = malloc(npix * sizeof *tdepth);
    if (!fx || !rf || !cov || !tf || !tr || !depth || !tdepth) {
        QT_CHECK(0, "out of memory");
        goto out;
    }
    rc = qlsim_render_fixed_ex(&job, frame, frames, fx, cov, tf, depth, tdepth, err, sizeof err);
    QT_CHECK(rc == 0, "fixed: %s", err);
    if (rc == 0) {
        rc = qlsim_render_reference(&job, frame, frames, rf, tr, err, sizeof err);
        QT_CHECK(rc == 0, "reference: %s", err);
    }
    if (rc != 0)
        goto out;

    for (i = 0; i < npix; i++) {
        int d = 0, c;
        if (tf[i] != -2 && depth[i] != tdepth[i])
            depth_mismatch++;
        if (tf[i] == -2) {
            clipped++;
            clipped_ref += tr[i] >= 0;
            continue;   /* clipped triangles: not compared (see the header) */
        }
        if (tf[i] != -2 && (tf[i] != -1) != (cov[i] != 0))
            cov_mismatch++;
        if ((cov[i] != 0) != (tr[i] >= 0))
            union_mismatch++;
        cov_f += cov[i] != 0;
        cov_r += tr[i] >= 0;
        if (!(cov[i] && tr[i] >= 0))
            continue;
        both++;
        if (tf[i] != tr[i]) {
            differ++;
            continue;
        }
        same++;
        for (c = 0; c < 3; c++) {
            int e = abs((int)fx[3 * i + c] - (int)rf[3 * i + c]);
            d = e > d ? e : d;
            sum += e;
            sse += (double)e * e;
        }
        hist[d < 7 ? d : 7]++;
        within1 += d <= 1;
        beyond3 += d > 3;
        maxd = d > maxd ? d : maxd;
    }
    {
        double mse = same ? sse / (3.0 * (double)same) : 0;
        printf("%-7s %-7s %u/%u %dx%d: covered fixed %ld, double %ld, both %ld; same triangle %ld, "
               "differs %ld\n", scene, qlsim_shading_name(shading), frame, frames, job.width, job.height,
               cov_f, cov_r, both, same, differ);
        printf("%-7s %-7s %u/%u within 1 level %.3f%% (bound >= 99%%), beyond 3: %ld (bound 0), max %d, "
               "mean %.4f, PSNR %.2f dB; |d| histogram 0..6,7+: %ld %ld %ld %ld %ld %ld %ld %ld\n",
               scene, qlsim_shading_name(shading), frame, frames, same ? 100.0 * (double)within1 / (double)same : 0.0,
               beyond3, maxd, same ? sum / (3.0 * (double)same) : 0.0,
               mse > 0 ? 10.0 * log10(255.0 * 255.0 / mse) : 99.0, hist[0], hist[1], hist[2],
               hist[3], hist[4], hist[5], hist[6], hist[7]);
    }
    QT_CHECK(depth_mismatch == 0, "triangle-id pass depth differs from the frame's at %ld pixels "
             "(ids would not be the draw call's choice)", depth_mismatch);
    QT_CHECK(cov_mismatch == 0, "triangle-id pass coverage differs at %ld pixels", cov_mismatch);
    /* same snapped vertices, same culling, same fill rule: the same pixels */
    QT_CHECK(union_mismatch == 0 || def, "the pipelines cover different pixels at %ld places "
             "(fill rule or culling differ)", union_mismatch);
    if (def) {
        printf("%-7s %-7s near-plane clipping: %ld pixels of clipped triangles (not compared), "
               "the double pipeline covers %ld of them; covered by one pipeline only: %ld\n",
               scene, qlsim_shading_name(shading), clipped, clipped_ref, union_mismatch);
        QT_CHECK(clipped > 100, "only %ld pixels of clipped triangles: the camera test is empty",
                 clipped);
        QT_CHECK(clipped_ref >= (long)(0.99 * (double)clipped),
                 "double pipeline covers %ld of %ld clipped pixels", clipped_ref, clipped);
        /* and the other way: what the double pipeline draws of the clipped
         * triangles, the fixed one draws too (a fan triangle built from the
         * wrong polygon vertices leaves hundreds of pixels to one side) */
        QT_CHECK(union_mismatch <= 20 + clipped / 500, "the pipelines cover different pixels at %ld "
                 "places (bound %ld)", union_mismatch, 20 + clipped / 500);
    } else {
        QT_CHECK(clipped == 0, "%ld pixels from clipped triangles (not reproduced)", clipped);
    }
    QT_CHECK(same >= 10000, "only %ld same-triangle pixels: the comparison would be empty", same);
    QT_CHECK(same >= (long)(0.97 * (double)both), "same triangle at only %ld of %ld pixels", same,
             both);
    QT_CHECK((double)within1 >= 0.99 * (double)same, "within 1 level: %ld of %ld (< 99%%)",
             within1, same);
    QT_CHECK(beyond3 == 0, "%ld pixels beyond 3 levels (max %d)", beyond3, maxd);
out:
    qt_end();
    free(fx);
    free(rf);
    free(cov);
    free(tf);
    free(tr);
    free(depth);
    free(tdepth);
    qlsim_job_free(&job);
}

static void run(const char *scene, qls_shading shading, unsigned frame, unsigned frames)
{
    run_def(scene, NULL, shading, frame, frames);
}

/* Gouraud lit by ql_shade_fast (params.prep), or Phong through the
 * prepared (incremental) spans, against the double pipeline. */
static void run_prepared(const char *scene, qls_shading shading, unsigned frame, unsigned frames)
{
    const char *sname = shading == QLS_SHADE_PHONG ? "phong" : "gouraud";
    char name[160], err[256];
    qlsim_job job;
    size_t npix, i;
    uint8_t *fx, *own, *pr, *rf, *cov;
    int32_t *tf, *tr;
    ql_shade_prep prep;
    long same = 0, within1 = 0, beyond3 = 0, equal_exact = 0, hist[8] = { 0 };
    int maxd = 0, rc;
    double sum = 0;

    snprintf(name, sizeof name, "pipeline: %s %s, prepared (params.prep) frame %u/%u, fixed vs "
             "double over same-triangle pixels", scene, sname, frame, frames);
    qt_case(name);
    rc = qlsim_job_init(&job, scene, NULL, err, sizeof err);
    QT_CHECK(rc == 0, "job: %s", err);
    if (rc != 0) {
        qt_end();
        return;
    }
    job.shading = shading;
    job.format = QL_FMT_RGB888;
    npix = (size_t)job.width * (size_t)job.height;
    fx = malloc(npix * 3);
    own = malloc(npix * 3);
    pr = malloc(npix * 3);
    rf = malloc(npix * 3);
    cov = malloc(npix);
    tf = malloc(npix * sizeof *tf);
    tr = malloc(npix * sizeof *tr);
    if (!fx || !own || !pr || !rf || !cov || !tf || !tr) {
        QT_CHECK(0, "out of memory");
        goto out;
    }
    rc = qlsim_render_fixed(&job, frame, frames, fx, cov, tf, err, sizeof err);
    QT_CHECK(rc == 0, "fixed: %s", err);
    if (rc == 0) {
        rc = qlsim_render_reference(&job, frame, frames, rf, tr, err, sizeof err);
        QT_CHECK(rc == 0, "reference: %s", err);
    }
    if (rc == 0) {
        rc = own_fixed(&job, frame, frames, NULL, NULL, own);
        QT_CHECK(rc == 0, "own exact frame failed");
    }
    if (rc == 0) {
        rc = own_fixed(&job, frame, frames, NULL, &prep, pr);
        QT_CHECK(rc == 0, "prepared frame failed (ql_shade_prepare refused the scene?)");
    }
    if (rc != 0)
        goto out;
    QT_CHECK(memcmp(own, fx, npix * 3) == 0, "this file's exact frame differs from the simulator's "
             "(the prepared frame would not be the simulator's geometry)");
    for (i = 0; i < npix; i++) {
        int d = 0, c;
        if (!(cov[i] && tr[i] >= 0 && tf[i] >= 0 && tf[i] == tr[i]))
            continue;
        same++;
        equal_exact += memcmp(pr + 3 * i, fx + 3 * i, 3) == 0;
        for (c = 0; c < 3; c++) {
            int e = abs((int)pr[3 * i + c] - (int)rf[3 * i + c]);
            d = e > d ? e : d;
            sum += e;
        }
        hist[d < 7 ? d : 7]++;
        if (d >= 2 && getenv("QL_DEBUG"))
            printf("DBG %s %zu,%zu fixed %u %u %u double %u %u %u exact %u %u %u\n", scene, i % (size_t)job.width,
                   i / (size_t)job.width, pr[3 * i], pr[3 * i + 1], pr[3 * i + 2], rf[3 * i], rf[3 * i + 1],
                   rf[3 * i + 2], fx[3 * i], fx[3 * i + 1], fx[3 * i + 2]);
        within1 += d <= 1;
        beyond3 += d > 3;
        maxd = d > maxd ? d : maxd;
    }
    printf("%-7s %-7s prepared %u/%u: same-triangle pixels %ld, within 1 level of double %.3f%% "
           "(bound >= 99%%), beyond 3: %ld (bound 0), max %d, mean %.4f; equal to the exact fixed "
           "frame %.2f%%; |d| histogram 0..6,7+: %ld %ld %ld %ld %ld %ld %ld %ld\n",
           scene, sname, frame, frames, same, same ? 100.0 * (double)within1 / (double)same : 0.0, beyond3,
           maxd, same ? sum / (3.0 * (double)same) : 0.0,
           same ? 100.0 * (double)equal_exact / (double)same : 0.0, hist[0], hist[1], hist[2],
           hist[3], hist[4], hist[5], hist[6], hist[7]);
    QT_CHECK(same >= 10000, "only %ld same-triangle pixels: the comparison would be empty", same);
    QT_CHECK((double)within1 >= 0.99 * (double)same, "within 1 level: %ld of %ld (< 99%%)", within1,
             same);
    QT_CHECK(beyond3 == 0, "%ld pixels beyond 3 levels (max %d)", beyond3, maxd);
out:
    qt_end();
    free(fx);
    free(own);
    free(pr);
    free(rf);
    free(cov);
    free(tf);
    free(tr);
    qlsim_job_free(&job);
}

int main(void)
{
    unsigned k;
    qls_scene_def close;
    run("teapot", QLS_SHADE_GOURAUD, 0, 1);
    run("teapot", QLS_SHADE_PHONG, 0, 1);
    run("torus", QLS_SHADE_GOURAUD, 0, 1);
    run("torus", QLS_SHADE_PHONG, 0, 1);
    /* more poses: three more turntable frames of the teapot and torus */
    for (k = 1; k < 4; k++) {
        run("teapot", k & 1 ? QLS_SHADE_PHONG : QLS_SHADE_GOURAUD, k, 4);
        run("torus", k & 1 ? QLS_SHADE_GOURAUD : QLS_SHADE_PHONG, k, 4);
    }
    /* not asked by the issue, same bounds: flat lights the centroid */
    run("teapot", QLS_SHADE_FLAT, 0, 1);
    run("cube", QLS_SHADE_FLAT, 0, 1);
    /* Gouraud through params.prep (ql_shade_fast per vertex), same bounds */
    run_prepared("teapot", QLS_SHADE_GOURAUD, 0, 1);
    run_prepared("torus", QLS_SHADE_GOURAUD, 0, 1);
    run_prepared("teapot", QLS_SHADE_GOURAUD, 2, 4);
    run_prepared("torus", QLS_SHADE_GOURAUD, 3, 4);
    /* Phong through the prepared spans (interpolated unit vectors where the
     * set-up allows them: most of the sphere's triangles, all but N on the
     * teapot's and the torus'), same bounds */
    run_prepared("teapot", QLS_SHADE_PHONG, 0, 1);
    run_prepared("torus", QLS_SHADE_PHONG, 0, 1);
    run_prepared("sphere", QLS_SHADE_PHONG, 0, 1);
    run_prepared("teapot", QLS_SHADE_PHONG, 1, 4);
    run_prepared("torus", QLS_SHADE_PHONG, 2, 4);
    /* the sphere seen from 2.2 with the near plane at 1.3: the near plane
     * cuts off its front cap (z > 0.9), a ring stays (both pipelines clip;
     * pixels of clipped triangles are left out of the comparison) */
    close = *qls_scene(QLS_SCENE_SPHERE);
    close.eye.z = QL_FIX_RATIO(22, 10);
    close.znear = QL_FIX_RATIO(13, 10);
    run_def("sphere", &close, QLS_SHADE_PHONG, 0, 1);
    run_def("sphere", &close, QLS_SHADE_GOURAUD, 0, 1);
    run_def("sphere", &close, QLS_SHADE_FLAT, 0, 1);
    return qt_summary();
}
