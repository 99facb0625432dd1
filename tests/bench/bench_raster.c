/*
 * tests/bench/bench_raster.c - `make bench`, rasterizer part: host
 * megapixels per second of the draw call against the double-precision
 * pipeline of the host port, in one run, and the RAM a banded frame needs.
 *
 * What is timed.
 *  - fixed: what a user does every frame: ql_draw_begin (matrices, the
 *    per-frame vertex pass into a caller vertex buffer, triangle binning;
 *    the mesh's bounding sphere is computed once, before the timing, and
 *    passed in the draw parameters as the example firmware does),
 *    then ql_frame_render walking 16-line bands (clear colour and depth,
 *    ql_draw_band, a flush callback that only touches the band), with a
 *    carry buffer (ql_draw_set_carry) so triangles crossing a band edge
 *    are set up once.  Formats
 *    RGB565 big-endian (what SPI panels take) and RGB888; no dither, no
 *    gamma.  Phong twice: lit by ql_shade per pixel (draw params without
 *    prep), and prepared (ql_shade_prepare once per frame, inside the timed
 *    frame, so pixels are lit by ql_shade_fast); Gouraud the same way
 *    (exact ql_shade per vertex, and prepared: ql_shade_fast per vertex).
 *  - double: ql_refp_render of ports/host/ref/pipeline.h over the whole
 *    frame (transforms, depth, interpolation, ql_ref_shade per pixel or
 *    vertex, all in double) into a linear-colour frame.  Its snapped vertex
 *    positions are taken from the fixed vertex pass once, outside the
 *    timing, and its output is not packed to a display format: both leave
 *    work out of the double side, so the ratios are, if anything, low.
 *  Mpix/s = covered pixels of the frame (distinct pixels some triangle
 *  wrote, counted once in an untimed frame, the same count for both
 *  pipelines up to the few pixels they disagree on) / median frame time.
 *
 * Timing: clock_gettime(CLOCK_MONOTONIC); every case is warmed up, then
 * timed `reps` times, each sample rendering frames repeatedly for at least
 * `sample_ns`; the median of the per-frame times is reported.  Fixed and
 * double samples alternate, so both sides see the same load.  The cores
 * are shared with other jobs, so the same samples are also measured in
 * thread CPU time (CLOCK_THREAD_CPUTIME_ID), with the share of wall time
 * the thread actually ran: when that share is low the CPU-time figures are
 * the ones to trust.
 *
 * Memory: --stack FILE reads the deepest stack chains of ql_draw_band that
 * mk/bench-raster.mk computed from -fstack-usage/-fcallgraph-info
 * (tests/mcu/size.sh): the host library and, when the Arm toolchain is
 * there, the Cortex-M0+ -O2 library of mk/firmware.mk.
 *
 * --profile-phong-sphere N: render N frames of the Phong sphere at 240x240
 * (RGB565 BE, ql_shade) and nothing else, for `make bench-raster-profile`
 * (callgrind); --profile-prepared-sphere N the same with params.prep
 * (ql_shade_fast); --profile-gouraud-sphere N the Gouraud sphere;
 * --profile-gouraud-teapot N the Gouraud teapot at 320x240
 * (--profile-prepared-gouraud-teapot N: with params.prep).  --quick: fewer, shorter samples.
 *
 * Nothing here asserts on time; not part of `make test`.
 */
#include <stdint.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <qlight/qlight.h>
#include <qlight/draw.h>
#include <qlight/frame.h>
#include <qlight/mesh.h>
#include <qlight/raster.h>
#include "sim.h"

#ifndef BENCH_CFLAGS
#define BENCH_CFLAGS "?"
#endif

enum { BAND_ROWS = 16 };
/* Words of the carry buffer (ql_draw_set_carry): 64 KB, room for every
 * set-up that crosses a band edge in these scenes (the breakdown prints
 * what was dropped). */
enum { CARRY_WORDS = 16384 };

static int reps = 7;
static double sample_ns = 1.5e8;

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static double cpu_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* ------------------------------------------------------------ the cases */

typedef enum { MODE_FLAT, MODE_GOURAUD, MODE_PHONG, MODE_PHONG_PREP, MODE_GOURAUD_PREP, MODE_COUNT } mode;

static const char *const mode_name[MODE_COUNT] = {
    "flat", "Gouraud", "Phong (ql_shade)", "Phong (prepared)", "Gouraud (prepared)"
};

/* The shading the double pipeline does for a mode (prepared = the same). */
static mode base_mode(mode md)
{
    return md == MODE_PHONG_PREP ? MODE_PHONG : md == MODE_GOURAUD_PREP ? MODE_GOURAUD : md;
}

/* Everything one scene needs, fixed and double. */
typedef struct {
    qlsim_job       job;
    const char     *name;
    ql_mat4         m, v, p;
    ql_scene        scene;
    ql_draw_vertex *verts;
    ql_draw_tri    *tris;
    uint32_t       *carry;      /* CARRY_WORDS for ql_draw_set_carry */
    int             use_carry;  /* 0: no carried set-ups (the breakdown's comparison) */
    void           *band_px;
    uint16_t       *band_depth;
    ql_draw_ctx     draw;
    ql_shade_prep   prep;
    ql_vec3         bound_center;   /* the mesh's bounding sphere, once (as firmware keeps it) */
    ql_fix          bound_radius;
    mode            md;
    ql_format       fmt;
    int32_t         rows;       /* band rows (BAND_ROWS; the breakdown also uses the height) */
    int             begin_only; /* 1: the frame is ql_draw_begin alone */
    unsigned long   covered;    /* counted by the untimed frame */
    unsigned long   written;    /* ql_draw_band's sum (depth-test passes) */
    unsigned        sink;
    /* double */
    ql_ref_light    lights[QLS_MAX_LIGHTS];
    ql_refp_params  rp;
    ql_refp_mesh    rm;
    ql_ref_rgb     *color;
    int32_t        *tri;
    ql_screen_pos  *snapped;
    uint8_t        *snapped_ok;
    uint32_t       *idx;
} bench_scene;

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p) {
        fprintf(stderr, "bench_raster: out of memory\n");
        exit(2);
    }
    return p;
}

static void scene_open(bench_scene *s, const char *name, int w, int h)
{
    char err[256];
    memset(s, 0, sizeof *s);
    if (qlsim_job_init(&s->job, name, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "bench_raster: %s\n", err);
        exit(2);
    }
    s->name = name;
    s->job.width = w;
    s->job.height = h;
    s->job.band_lines = BAND_ROWS;
    qlsim_matrices(&s->job, 0, 1, &s->m, &s->v, &s->p);
    s->scene = qls_light_scene(s->job.def, s->job.specular);
    s->verts = xmalloc(s->job.mesh.vertex_count * sizeof *s->verts);
    s->tris = xmalloc(s->job.mesh.triangle_count * sizeof *s->tris);
    s->carry = xmalloc(CARRY_WORDS * sizeof *s->carry);
    s->use_carry = 1;
    s->rows = BAND_ROWS;
    /* A const mesh's bounding sphere is known before the first frame (the
     * example firmware passes it too): not frame work. */
    if (ql_mesh_bounds(&s->job.mesh, &s->bound_center, &s->bound_radius) != 0)
        s->bound_radius = 0;
    /* room for one band as tall as the screen (the breakdown's full-frame run) */
    s->band_px = xmalloc((size_t)h * (size_t)w * 4u);
    s->band_depth = xmalloc((size_t)h * (size_t)w * sizeof *s->band_depth);
}

static void scene_close(bench_scene *s)
{
    free(s->verts);
    free(s->tris);
    free(s->carry);
    free(s->band_px);
    free(s->band_depth);
    free(s->color);
    free(s->tri);
    free(s->snapped);
    free(s->snapped_ok);
    free(s->idx);
    qlsim_job_free(&s->job);
}

/* ------------------------------------------------------------- fixed path */

static void render_cb(void *user, const ql_band *band)
{
    bench_scene *s = user;
    s->written += ql_draw_band(&s->draw, band);
}

/* The untimed counting frame: covered pixels from the band's depth. */
static void count_cb(void *user, const ql_band *band)
{
    bench_scene *s = user;
    int32_t r, x;
    render_cb(user, band);
    for (r = 0; r < band->rows && band->y0 + r < band->height; r++)
        for (x = 0; x < band->width; x++)
            s->covered += band->depth[(size_t)r * (size_t)band->width + (size_t)x] != QL_DEPTH_FAR;
}

/* The port's side of a flush: the pixels are there; a real port sends them. */
static void flush_cb(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
                     const void *pixels)
{
    bench_scene *s = user;
    (void)x0;
    (void)y0;
    (void)x1;
    (void)y1;
    s->sink += *(const unsigned char *)pixels;
}

static void fixed_frame(bench_scene *s, ql_frame_render_fn cb)
{
    ql_draw_params dp;
    ql_frame fr;
    ql_frame_config cfg;
    const qlsim_job *job = &s->job;
    int rc;

    memset(&dp, 0, sizeof dp);
    dp.mesh = &job->mesh;
    dp.model = &s->m;
    dp.view = &s->v;
    dp.proj = &s->p;
    dp.scene = &s->scene;
    dp.material = &job->def->material;
    dp.bound_center = s->bound_center;
    dp.bound_radius = s->bound_radius;
    dp.shading = base_mode(s->md) == MODE_FLAT ? QL_SHADE_FLAT
                 : base_mode(s->md) == MODE_GOURAUD ? QL_SHADE_GOURAUD : QL_SHADE_PHONG;
    if ((s->md == MODE_PHONG_PREP || s->md == MODE_GOURAUD_PREP) &&
        ql_shade_prepare(&s->prep, &s->scene, &job->def->material))
        dp.prep = &s->prep;
    rc = ql_draw_begin(&s->draw, &dp, job->width, job->height, s->verts, job->mesh.vertex_count,
                       s->tris, job->mesh.triangle_count);
    if (rc != QL_DRAW_OK) {
        fprintf(stderr, "bench_raster: ql_draw_begin: %d\n", rc);
        exit(2);
    }
    if (s->begin_only)
        return;
    if (s->use_carry)
        ql_draw_set_carry(&s->draw, s->carry, CARRY_WORDS);
    memset(&cfg, 0, sizeof cfg);
    cfg.format = s->fmt;
    cfg.width = job->width;
    cfg.height = job->height;
    cfg.band_rows = s->rows;
    cfg.pixels[0] = s->band_px;
    cfg.depth = s->band_depth;
    cfg.clear_color = job->def->background;
    cfg.render = cb;
    cfg.flush = flush_cb;
    cfg.user = s;
    if (ql_frame_init(&fr, &cfg) != 0 || ql_frame_render(&fr) != 0) {
        fprintf(stderr, "bench_raster: ql_frame refused the frame\n");
        exit(2);
    }
}

/* ---------------------------------------------------------- double path */

static void double_setup(bench_scene *s, mode md)
{
    const qlsim_job *job = &s->job;
    const qls_scene_def *d = job->def;
    size_t npix = (size_t)job->width * (size_t)job->height, i;
    unsigned l;
    ql_refp_params *p = &s->rp;

    if (!s->color) {
        s->color = xmalloc(npix * sizeof *s->color);
        s->tri = xmalloc(npix * sizeof *s->tri);
        s->snapped = xmalloc((job->mesh.vertex_count + 1) * sizeof *s->snapped);
        s->snapped_ok = xmalloc(job->mesh.vertex_count + 1);
        s->idx = xmalloc(((size_t)job->mesh.triangle_count * 3 + 1) * sizeof *s->idx);
        if (qlsim_snapped(job, 0, 1, s->snapped, s->snapped_ok) != 0)
            memset(s->snapped_ok, 0, job->mesh.vertex_count + 1);
        for (i = 0; i < (size_t)job->mesh.triangle_count * 3; i++)
            s->idx[i] = job->mesh.indices[i];
    }
    memset(p, 0, sizeof *p);
    for (l = 0; l < d->light_count && l < QLS_MAX_LIGHTS; l++)
        s->lights[l] = ql_ref_light_q(&d->lights[l]);
    p->scene.ambient = ql_ref_rgb_q(d->ambient);
    p->scene.lights = s->lights;
    p->scene.light_count = l;
    p->scene.viewer = ql_ref_vec(d->eye);
    p->scene.local_viewer = 1;
    p->scene.specular_model = job->specular;
    p->material = ql_ref_material_q(&d->material);
    p->shading = md == MODE_FLAT ? QL_REFP_FLAT : md == MODE_GOURAUD ? QL_REFP_GOURAUD
                                                                     : QL_REFP_PHONG;
    p->cull_back = job->cull_back;
    p->perspective_correct = 0;   /* as the draw call: affine */
    p->width = job->width;
    p->height = job->height;
    p->background = ql_ref_rgb_q(d->background);
    qlsim_matrices_d(job, 0, 1, &p->model, &p->view, &p->proj);
    p->snapped = s->snapped;
    p->snapped_ok = s->snapped_ok;
    s->rm.positions = job->mesh.positions;
    s->rm.normals = job->mesh.normals;
    s->rm.vertex_count = job->mesh.vertex_count;
    s->rm.indices = s->idx;
    s->rm.triangle_count = job->mesh.triangle_count;
}

static void double_frame(bench_scene *s, ql_refp_stats *st)
{
    ql_refp_frame out;
    out.color = s->color;
    out.tri = NULL;
    out.depth = NULL;
    if (ql_refp_render(&s->rp, &s->rm, &out, st) != 0) {
        fprintf(stderr, "bench_raster: ql_refp_render failed\n");
        exit(2);
    }
    s->sink += (unsigned)(s->color[0].r > 0.5);
}

static unsigned long double_covered(bench_scene *s)
{
    ql_refp_frame out;
    size_t i, n = (size_t)s->job.width * (size_t)s->job.height;
    unsigned long c = 0;
    out.color = s->color;
    out.tri = s->tri;
    out.depth = NULL;
    if (ql_refp_render(&s->rp, &s->rm, &out, NULL) != 0)
        return 0;
    for (i = 0; i < n; i++)
        c += s->tri[i] >= 0;
    return c;
}

/* ------------------------------------------------------------- timing */

typedef void (*frame_fn)(bench_scene *s);

static void run_fixed(bench_scene *s)
{
    fixed_frame(s, render_cb);
}

static void run_double(bench_scene *s)
{
    double_frame(s, NULL);
}

/*
 * Time fn[0] and fn[1] with their samples interleaved (a0 b0 a1 b1 ...), so
 * that both see the same load on the shared cores.  Per side: wall[] the
 * median seconds per frame, wall clock (the figure); cpu[] the median of
 * the same samples in this thread's CPU time (what the frame costs when
 * other jobs hold the cores); on[] the share of its timed wall time the
 * thread ran.  nfn = 1 times fn[0] alone.
 */
static void time_frames_n(bench_scene *s, const frame_fn *fn, int nfn, double *wall, double *cpu,
                          double *on)
{
    double t[2][32], c[2][32], wsum[2] = { 0, 0 }, csum[2] = { 0, 0 }, t0, c0;
    long n[2], k;
    int r, j;
    for (j = 0; j < nfn; j++) {   /* warm-up, and the frame count of one sample */
        t0 = now_ns();
        fn[j](s);
        fn[j](s);
        n[j] = (long)(sample_ns / ((now_ns() - t0) / 2.0 + 1.0)) + 1;
    }
    for (r = 0; r < reps && r < 32; r++)
        for (j = 0; j < nfn; j++) {
            t0 = now_ns();
            c0 = cpu_ns();
            for (k = 0; k < n[j]; k++)
                fn[j](s);
            c[j][r] = cpu_ns() - c0;
            t[j][r] = now_ns() - t0;
            wsum[j] += t[j][r];
            csum[j] += c[j][r];
            c[j][r] /= (double)n[j];
            t[j][r] /= (double)n[j];
        }
    for (j = 0; j < nfn; j++) {
        qsort(t[j], (size_t)r, sizeof t[j][0], cmp_double);
        qsort(c[j], (size_t)r, sizeof c[j][0], cmp_double);
        wall[j] = t[j][r / 2] * 1e-9;
        cpu[j] = c[j][r / 2] * 1e-9;
        on[j] = csum[j] / wsum[j];
    }
}

/* ------------------------------------------------------------- reports */

typedef struct {
    const char   *scene;
    int           w, h;
    mode          md;
    ql_format     fmt;
    unsigned long covered, covered_ref, written;
    double        fixed_s, double_s;
    double        fixed_cpu, double_cpu;   /* median CPU seconds per frame */
    double        fixed_on, double_on;     /* on-CPU share while timed */
} result;

enum { MAX_RESULTS = 32 };
static result results[MAX_RESULTS];
static int nresults;

static const char *fmt_name(ql_format f)
{
    return f == QL_FMT_RGB565_BE ? "RGB565 BE" : "RGB888";
}

static void machine(void)
{
    char line[256];
    FILE *f = fopen("/proc/cpuinfo", "r");
    int cpus = 0;
    char model[200] = "unknown";
    if (f) {
        while (fgets(line, sizeof line, f)) {
            if (strncmp(line, "model name", 10) == 0) {
                char *c = strchr(line, ':');
                if (c && cpus == 0) {
                    snprintf(model, sizeof model, "%s", c + 2);
                    model[strcspn(model, "\n")] = 0;
                }
                cpus++;
            }
        }
        fclose(f);
    }
    printf("Machine: %s, %d logical CPUs (shared with other jobs: expect a few %% noise);\n"
           "one thread.  Build: %s.\n", model, cpus, BENCH_CFLAGS);
}

static void stack_lines(const char *file)
{
    char line[512];
    FILE *f = file ? fopen(file, "r") : NULL;
    if (!f) {
        printf("  draw call stack: not measured (run through make bench: mk/bench-raster.mk)\n");
        return;
    }
    while (fgets(line, sizeof line, f))
        printf("  %s", line);
    fclose(f);
}

/* The first "ql_draw_band N bytes" figure under the header containing tag. */
static long stack_of(const char *file, const char *tag)
{
    char line[512];
    FILE *f = file ? fopen(file, "r") : NULL;
    int in = 0;
    long v = -1;
    if (!f)
        return -1;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '=' || strstr(line, "== "))
            in = strstr(line, tag) != NULL;
        else if (in && v < 0) {
            char *p = strstr(line, "stack ql_draw_band ");
            if (p)
                v = strtol(p + 19, NULL, 10);
        }
    }
    fclose(f);
    return v;
}

static void memory_table(const char *stack_file)
{
    static const char *const names[2] = { "sphere", "teapot" };
    const int W = 240, H = 240;
    long st_host = stack_of(stack_file, "host");
    long st_m0 = stack_of(stack_file, "cortex-m0plus");
    unsigned i;
    printf("\n== RAM of a %dx%d frame, %d-line bands, one band buffer, per-frame vertex pass\n",
           W, H, BAND_ROWS);
    printf("   (bytes; vertex buffer %u B/vertex = sizeof(ql_draw_vertex), triangle rows %u B/triangle;\n"
           "    contexts: ql_draw_ctx %u, ql_frame %u; stack of ql_draw_band: host x86-64 %ld, "
           "Cortex-M0+ -O2 %ld)\n",
           (unsigned)sizeof(ql_draw_vertex), (unsigned)sizeof(ql_draw_tri),
           (unsigned)sizeof(ql_draw_ctx), (unsigned)sizeof(ql_frame), st_host, st_m0);
    printf("   %-7s %-9s %6s %6s %7s %7s %7s %6s %6s %8s %8s\n", "scene", "format", "verts", "tris",
           "band px", "depth", "vbuf", "tribuf", "ctx", "stack", "total");
    for (i = 0; i < 2; i++) {
        qlsim_job job;
        char err[200];
        unsigned f;
        if (qlsim_job_init(&job, names[i], NULL, err, sizeof err) != 0) {
            printf("   %s: %s\n", names[i], err);
            continue;
        }
        for (f = 0; f < 2; f++) {
            ql_format fmt = f ? QL_FMT_RGB888 : QL_FMT_RGB565_BE;
            unsigned long px = (unsigned long)BAND_ROWS * W * ql_format_bytes(fmt);
            unsigned long dep = (unsigned long)BAND_ROWS * W * 2u;
            unsigned long vb = (unsigned long)job.mesh.vertex_count * sizeof(ql_draw_vertex);
            unsigned long tb = (unsigned long)job.mesh.triangle_count * sizeof(ql_draw_tri);
            unsigned long ctx = sizeof(ql_draw_ctx) + sizeof(ql_frame);
            long stk = st_m0 > 0 ? st_m0 : st_host;
            printf("   %-7s %-9s %6u %6u %7lu %7lu %7lu %6lu %6lu %8ld %8lu\n", names[i], fmt_name(fmt),
                   (unsigned)job.mesh.vertex_count, (unsigned)job.mesh.triangle_count, px, dep, vb,
                   tb, ctx, stk, px + dep + vb + tb + ctx + (unsigned long)(stk > 0 ? stk : 0));
        }
        qlsim_job_free(&job);
    }
    printf("   stack column: %s; a second band buffer (DMA) adds one more \"band px\";\n"
           "   the optional carry buffer (ql_draw_set_carry) %u more (4,096 words, the example\n"
           "   firmware's: every Gouraud and flat set-up crossing a band edge of these scenes).\n",
           st_m0 > 0 ? "Cortex-M0+ -O2 figure" : "host figure", (unsigned)(4096u * sizeof(uint32_t)));
    printf("   Without vertex and triangle buffers (per-band vertex work, for 16 KB parts) the\n"
           "   vbuf and tribuf columns are 0, at the cost of re-transforming the mesh per band.\n");
    printf("   Stack chains (-fstack-usage + -fcallgraph-info, tests/mcu/size.sh):\n");
    stack_lines(stack_file);

    /* markdown */
    printf("\nMarkdown (README):\n\n");
    printf("| %dx%d, %d-line bands | verts | tris | band pixels | depth | vertex buffer | "
           "triangle rows | contexts | draw stack | total |\n", W, H, BAND_ROWS);
    printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (i = 0; i < 2; i++) {
        qlsim_job job;
        char err[200];
        unsigned f;
        if (qlsim_job_init(&job, names[i], NULL, err, sizeof err) != 0)
            continue;
        for (f = 0; f < 2; f++) {
            ql_format fmt = f ? QL_FMT_RGB888 : QL_FMT_RGB565_BE;
            unsigned long px = (unsigned long)BAND_ROWS * W * ql_format_bytes(fmt);
            unsigned long dep = (unsigned long)BAND_ROWS * W * 2u;
            unsigned long vb = (unsigned long)job.mesh.vertex_count * sizeof(ql_draw_vertex);
            unsigned long tb = (unsigned long)job.mesh.triangle_count * sizeof(ql_draw_tri);
            unsigned long ctx = sizeof(ql_draw_ctx) + sizeof(ql_frame);
            long stk = st_m0 > 0 ? st_m0 : st_host;
            printf("| %s, %s | %u | %u | %lu | %lu | %lu | %lu | %lu | %ld | %lu |\n", names[i],
                   fmt_name(fmt), (unsigned)job.mesh.vertex_count,
                   (unsigned)job.mesh.triangle_count, px, dep, vb, tb, ctx, stk,
                   px + dep + vb + tb + ctx + (unsigned long)(stk > 0 ? stk : 0));
        }
        qlsim_job_free(&job);
    }
}

static void speed_case(const char *name, int w, int h)
{
    static const frame_fn fns[2] = { run_fixed, run_double };
    bench_scene s;
    mode md;
    unsigned f;
    unsigned long dcov[MODE_COUNT];

    scene_open(&s, name, w, h);
    for (md = MODE_FLAT; md < MODE_PHONG_PREP; md++) {
        double_setup(&s, md);
        dcov[md] = double_covered(&s);
    }
    dcov[MODE_PHONG_PREP] = dcov[MODE_PHONG];
    dcov[MODE_GOURAUD_PREP] = dcov[MODE_GOURAUD];
    for (f = 0; f < 2; f++) {
        for (md = MODE_FLAT; md < MODE_COUNT; md++) {
            result *r = &results[nresults < MAX_RESULTS ? nresults++ : MAX_RESULTS - 1];
            double wall[2], cpu[2], on[2];
            double_setup(&s, base_mode(md));
            s.md = md;
            s.fmt = f ? QL_FMT_RGB888 : QL_FMT_RGB565_BE;
            s.covered = 0;
            s.written = 0;
            fixed_frame(&s, count_cb);
            r->scene = name;
            r->w = w;
            r->h = h;
            r->md = md;
            r->fmt = s.fmt;
            r->covered = s.covered;
            r->written = s.written;
            r->covered_ref = dcov[md];
            time_frames_n(&s, fns, 2, wall, cpu, on);
            r->fixed_s = wall[0];
            r->double_s = wall[1];
            r->fixed_cpu = cpu[0];
            r->double_cpu = cpu[1];
            r->fixed_on = on[0];
            r->double_on = on[1];
            printf("   %-7s %3dx%-3d %-18s %-9s %6lu %6lu %7.2f %7.2f %7.2f %6.2fx | %7.2f %7.2f %6.2fx"
                   " %3.0f/%3.0f\n",
                   name, w, h, mode_name[md], fmt_name(s.fmt), r->covered, r->covered_ref,
                   r->fixed_s * 1e3, r->covered / r->fixed_s * 1e-6,
                   r->covered / r->double_s * 1e-6, r->double_s / r->fixed_s,
                   r->covered / r->fixed_cpu * 1e-6, r->covered / r->double_cpu * 1e-6,
                   r->double_cpu / r->fixed_cpu, r->fixed_on * 100, r->double_on * 100);
            fflush(stdout);
        }
    }
    scene_close(&s);
}

/* Where a frame's CPU time goes: the vertex pass alone, the banded frame,
 * and the same frame as one band (no re-setup of triangles that cross band
 * boundaries, one clear).  RGB565 BE. */
static void breakdown(const char *name, int w, int h)
{
    static const mode mds[4] = { MODE_GOURAUD, MODE_GOURAUD_PREP, MODE_PHONG, MODE_PHONG_PREP };
    static const frame_fn fns[1] = { run_fixed };
    bench_scene s;
    unsigned i;
    double wall, on, c_begin, c_band, c_full, c_nocarry;
    ql_draw_carry_figures cf;
    scene_open(&s, name, w, h);
    s.fmt = QL_FMT_RGB565_BE;
    for (i = 0; i < 4; i++) {
        s.md = mds[i];
        s.begin_only = 1;
        time_frames_n(&s, fns, 1, &wall, &c_begin, &on);
        s.begin_only = 0;
        s.rows = BAND_ROWS;
        time_frames_n(&s, fns, 1, &wall, &c_band, &on);
        s.use_carry = 0;
        time_frames_n(&s, fns, 1, &wall, &c_nocarry, &on);
        s.use_carry = 1;
        s.rows = h;
        time_frames_n(&s, fns, 1, &wall, &c_full, &on);
        s.rows = BAND_ROWS;
        s.covered = 0;
        fixed_frame(&s, count_cb);
        ql_draw_get_carry_figures(&s.draw, &cf);
        printf("   %-7s %3dx%-3d %-18s %8.3f %8.3f %8.3f %8.3f %9.3f %6.0f%% %6u %6.1f %6.0f %5u/%u\n",
               name, w, h, mode_name[s.md], c_begin * 1e3, c_band * 1e3, c_nocarry * 1e3,
               c_full * 1e3, (c_band - c_full) * 1e3, 100.0 * c_begin / c_band,
               (unsigned)s.draw.tris_visible,
               (double)s.covered / (s.draw.tris_visible ? s.draw.tris_visible : 1),
               c_band * 1e9 / (double)(s.covered ? s.covered : 1), cf.reused, cf.dropped);
    }
    scene_close(&s);
}

static void goals(void)
{
    int i;
    printf("\n== Goals (issue 3): Gouraud >= 1.8x and per-pixel Phong >= 2.5x the double pipeline\n");
    for (i = 0; i < nresults; i++) {
        const result *r = &results[i];
        double goal = base_mode(r->md) == MODE_GOURAUD ? 1.8 : base_mode(r->md) == MODE_PHONG ? 2.5 : 0;
        double ratio = r->double_s / r->fixed_s, cratio = r->double_cpu / r->fixed_cpu;
        if (goal == 0)
            continue;
        printf("   %-7s %-18s %-9s ", r->scene, mode_name[r->md], fmt_name(r->fmt));
        if (ratio >= goal)
            printf("goal met: %.2fx >= %.1fx", ratio, goal);
        else
            printf("goal missed: %.1fx vs %.2fx", goal, ratio);
        printf("  (CPU time: %.2fx, %s)\n", cratio, cratio >= goal ? "met" : "missed");
    }
}

static void markdown_speed(void)
{
    int i;
    printf("\nMarkdown (README):\n\n");
    printf("| scene | shading | format | covered px | qlight Mpix/s | double Mpix/s | ratio | ratio (CPU time) |\n");
    printf("|---|---|---|---:|---:|---:|---:|---:|\n");
    for (i = 0; i < nresults; i++) {
        const result *r = &results[i];
        printf("| %s %dx%d | %s | %s | %lu | %.1f | %.1f | %.2fx | %.2fx |\n", r->scene, r->w, r->h,
               mode_name[r->md], fmt_name(r->fmt), r->covered, r->covered / r->fixed_s * 1e-6,
               r->covered / r->double_s * 1e-6, r->double_s / r->fixed_s,
               r->double_cpu / r->fixed_cpu);
    }
}

static int profile(const char *scene, int w, int h, mode md, long frames)
{
    bench_scene s;
    long k;
    scene_open(&s, scene, w, h);
    s.md = md;
    s.fmt = QL_FMT_RGB565_BE;
    for (k = 0; k < frames; k++)
        fixed_frame(&s, render_cb);
    printf("profile: %ld %s frames of the %s at %dx%d, RGB565 BE, "
           "%lu pixels written (sink %u)\n", frames, mode_name[md], scene, w, h, s.written, s.sink);
    scene_close(&s);
    return 0;
}

int main(int argc, char **argv)
{
    const char *stack_file = NULL;
    int i;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--stack") == 0 && i + 1 < argc)
            stack_file = argv[++i];
        else if (strcmp(argv[i], "--quick") == 0) {
            reps = 3;
            sample_ns = 3e7;
        } else if (strcmp(argv[i], "--profile-phong-sphere") == 0 && i + 1 < argc)
            return profile("sphere", 240, 240, MODE_PHONG, strtol(argv[++i], NULL, 10));
        else if (strcmp(argv[i], "--profile-prepared-sphere") == 0 && i + 1 < argc)
            return profile("sphere", 240, 240, MODE_PHONG_PREP, strtol(argv[++i], NULL, 10));
        else if (strcmp(argv[i], "--profile-prepared-teapot") == 0 && i + 1 < argc)
            return profile("teapot", 320, 240, MODE_PHONG_PREP, strtol(argv[++i], NULL, 10));
        else if (strcmp(argv[i], "--profile-gouraud-sphere") == 0 && i + 1 < argc)
            return profile("sphere", 240, 240, MODE_GOURAUD, strtol(argv[++i], NULL, 10));
        else if (strcmp(argv[i], "--profile-gouraud-teapot") == 0 && i + 1 < argc)
            return profile("teapot", 320, 240, MODE_GOURAUD, strtol(argv[++i], NULL, 10));
        else if (strcmp(argv[i], "--profile-prepared-gouraud-teapot") == 0 && i + 1 < argc)
            return profile("teapot", 320, 240, MODE_GOURAUD_PREP, strtol(argv[++i], NULL, 10));
        else {
            fprintf(stderr, "usage: %s [--stack FILE] [--quick] [--profile-phong-sphere N] "
                    "[--profile-prepared-sphere N] [--profile-gouraud-sphere N] [--profile-gouraud-teapot N] "
                    "[--profile-prepared-gouraud-teapot N]\n",
                    argv[0]);
            return 2;
        }
    }
    printf("\n==== bench_raster: draw call (band by band) vs the double pipeline, host\n");
    machine();
    printf("Fixed: ql_draw_begin (vertex pass) + ql_frame_render of %d-line bands (clear, "
           "ql_draw_band\nwith set-ups carried across band edges, no-op flush) per frame.  Double: ql_refp_render of the whole frame "
           "(linear colour, not packed).\nMpix/s = covered pixels / median frame time "
           "(median of %d samples, each >= %.0f ms of frames;\nfixed and double samples "
           "interleaved, so both see the same load).\n", BAND_ROWS, reps,
           sample_ns * 1e-6);
    printf("Phong (prepared) = params.prep: ql_shade_fast per pixel; its double column is the same "
           "double Phong.\nGouraud (prepared) = params.prep: ql_shade_fast per vertex (the draw call "
           "lights Gouraud vertices\nwith it too); its double column is the same double Gouraud.  "
           "Gouraud = the exact ql_shade per vertex.\n\n");
    printf("covered = the fixed frame's covered pixels, (ref) the double pipeline's.  Left: wall\n"
           "clock (CLOCK_MONOTONIC), the figures.  Right: the same samples in thread CPU time\n"
           "(CLOCK_THREAD_CPUTIME_ID), and on-CPU %% = the share of the timed wall time the thread\n"
           "ran (fixed/double): well below 100 means the shared cores were busy, trust the right.\n\n");
    printf("   %-7s %-7s %-18s %-9s %6s %6s %7s %7s %7s %7s | %7s %7s %7s %s\n", "scene", "size",
           "shading", "format", "covrd", "(ref)", "ms/fr", "Mpix/s", "double", "ratio", "cpu Mp/s",
           "double", "ratio", "on-CPU %");
    speed_case("teapot", 320, 240);
    speed_case("sphere", 240, 240);
    printf("\n== Breakdown (CPU ms per frame, RGB565 BE): vertex pass = ql_draw_begin alone;\n"
           "   banded = the %d-line frame above (set-ups carried across band edges, %d-word carry\n"
           "   buffer); no carry = the same without the carry buffer; one band = the same frame as a\n"
           "   single %s-tall band; band cost = banded - one band (per-band clear and triangle scan,\n"
           "   carried walks restarted); share = vertex pass / banded frame; tris = triangles the\n"
           "   vertex pass kept (front-facing, on screen); px/tri = covered pixels per such triangle;\n"
           "   ns/px = banded frame CPU time per covered pixel; carried = set-ups reused / dropped\n"
           "   (no room) in one frame\n", BAND_ROWS, (int)CARRY_WORDS, "screen");
    printf("   %-7s %-7s %-18s %8s %8s %8s %8s %9s %7s %6s %6s %6s %s\n", "scene", "size", "shading",
           "vertex", "banded", "no carry", "one band", "band cost", "share", "tris", "px/tri", "ns/px",
           "carried");
    breakdown("teapot", 320, 240);
    breakdown("sphere", 240, 240);
    goals();
    markdown_speed();
    memory_table(stack_file);
    return 0;
}
