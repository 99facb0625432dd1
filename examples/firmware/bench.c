/*
 * examples/firmware/bench.c - instruction counts of qlight on the target.
 *
 * Run by `make bench-mcu` under qemu -icount (see count.c).  Every figure
 * is the instruction count of a loop over a fixed set of inputs minus the
 * count of the same loop calling an empty function of the same signature
 * (the calibration), divided by the number of calls: the cost of the call
 * itself, repeatable to the instruction.
 *
 * ql_shade is set beside the same lighting equation written in plain C
 * (tests/bench/bench_shade.h, shared with the host bench) compiled for
 * `float` and for `double`: soft-float library calls on Cortex-M0+ and
 * RV32, single-precision hardware on Cortex-M4F.  Powers x^n in those
 * versions use square-and-multiply (cheaper than libm's pow), square roots
 * libm's sqrtf/sqrt.
 *
 * Output: lines "@ KEY VALUE" (VALUE in tenths of an instruction) that
 * tests/mcu/bench_table.sh turns into the tables; human-readable lines
 * besides.  The sample points are those of the sphere scene (issue 3): a
 * grid over the visible disc of the unit sphere, camera at (0, 0, 3),
 * point light at (2, 2, 3) with c1 = 1, material (0.8, 0.3, 0.2) / 1,
 * ka 1, kd 0.9, ks 0.6, shininess 32; the two-light cases add a
 * directional light from (-1, 0.5, 1), intensity 0.5.
 */
#include "fw.h"
#include <qlight/qlight.h>
#include <stdbool.h>

#include <qlight/raster.h>
#include <qlight/draw.h>
#include "scenes.h"
#include "fw_sphere.h"

#ifndef FW_LIB_OPT
#define FW_LIB_OPT "O2"
#endif

#define NOINLINE __attribute__((noinline, noclone))

float sqrtf(float x);
double sqrt(double x);

#if defined(__arm__)
/* newlib's sqrt wrappers set errno for negative arguments (never here). */
int *__errno(void);
int *__errno(void)
{
    static int e;
    return &e;
}
#endif

/* ------------------------------------------------------- float, double */

static float powi_f(float x, unsigned n)
{
    float r = 1.0f;
    while (n) {
        if (n & 1u)
            r *= x;
        x *= x;
        n >>= 1;
    }
    return r;
}

static double powi_d(double x, unsigned n)
{
    double r = 1.0;
    while (n) {
        if (n & 1u)
            r *= x;
        x *= x;
        n >>= 1;
    }
    return r;
}

#define BS_T float
#define BS_(name) name##_f
#define BS_ADD(a, b) ((a) + (b))
#define BS_SUB(a, b) ((a) - (b))
#define BS_MUL(a, b) ((a) * (b))
#define BS_DIV(a, b) ((a) / (b))
#define BS_SQRT(a) sqrtf(a)
#define BS_POW(x, n) powi_f((x), (n))
#define BS_ONE 1.0f
#define BS_ZERO 0.0f
#include "bench/bench_shade.h"

#define BS_T double
#define BS_(name) name##_d
#define BS_ADD(a, b) ((a) + (b))
#define BS_SUB(a, b) ((a) - (b))
#define BS_MUL(a, b) ((a) * (b))
#define BS_DIV(a, b) ((a) / (b))
#define BS_SQRT(a) sqrt(a)
#define BS_POW(x, n) powi_d((x), (n))
#define BS_ONE 1.0
#define BS_ZERO 0.0
#include "bench/bench_shade.h"

/* ------------------------------------------------------------ inputs */

#define NPTS 52
static ql_vec3 pts[NPTS];            /* on the unit sphere: point = normal */
static vec_f pts_f[NPTS];
static vec_d pts_d[NPTS];

static void make_points(void)
{
    int i, j, n = 0;
    /* an 8 x 8 grid over [-1, 1]^2, cells whose centre is on the disc */
    for (j = 0; j < 8 && n < NPTS; j++)
        for (i = 0; i < 8 && n < NPTS; i++) {
            ql_fix x = (ql_fix)((2 * i - 7) * 65536 / 8), y = (ql_fix)((7 - 2 * j) * 65536 / 8);
            ql_fix r2 = ql_fix_mul(x, x) + ql_fix_mul(y, y);
            if (r2 >= 65536)
                continue;
            pts[n].x = x;
            pts[n].y = y;
            pts[n].z = ql_fix_sqrt(65536 - r2);
            pts_f[n].x = (float)x / 65536.0f;
            pts_f[n].y = (float)y / 65536.0f;
            pts_f[n].z = (float)pts[n].z / 65536.0f;
            pts_d[n].x = (double)x / 65536.0;
            pts_d[n].y = (double)y / 65536.0;
            pts_d[n].z = (double)pts[n].z / 65536.0;
            n++;
        }
    while (n < NPTS) {      /* (the grid has 52 such cells) */
        pts[n] = pts[n - 1];
        pts_f[n] = pts_f[n - 1];
        pts_d[n] = pts_d[n - 1];
        n++;
    }
}

#define Q(v) ((ql_fix)((v) * 65536.0 + ((v) < 0 ? -0.5 : 0.5)))

static ql_light q_lights[2];
static ql_material q_mat;
static ql_scene q_scene;
static light_f f_lights[2];
static mat_f f_mat;
static scene_f f_scene;
static light_d d_lights[2];
static mat_d d_mat;
static scene_d d_scene;

/* One point light (the sphere scene) or two; Phong or Blinn. */
static void make_scene(unsigned nlights, int blinn)
{
    static const double lp[2][3] = { { 2, 2, 3 }, { -1, 0.5, 1 } };
    static const double li[2] = { 1.0, 0.5 };
    static const ql_light zero_light;
    unsigned k;
    for (k = 0; k < 2; k++) {
        q_lights[k] = zero_light;
        q_lights[k].type = k == 0 ? QL_LIGHT_POINT : QL_LIGHT_DIRECTIONAL;
        q_lights[k].position.x = Q(lp[k][0]);
        q_lights[k].position.y = Q(lp[k][1]);
        q_lights[k].position.z = Q(lp[k][2]);
        q_lights[k].intensity.r = q_lights[k].intensity.g = q_lights[k].intensity.b = Q(li[k]);
        q_lights[k].c1 = k == 0 ? QL_FIX_ONE : 0;

        f_lights[k].directional = d_lights[k].directional = k == 1;
        f_lights[k].pos.x = (float)lp[k][0];
        f_lights[k].pos.y = (float)lp[k][1];
        f_lights[k].pos.z = (float)lp[k][2];
        f_lights[k].ip.r = f_lights[k].ip.g = f_lights[k].ip.b = (float)li[k];
        f_lights[k].c1 = k == 0 ? 1.0f : 0.0f;
        f_lights[k].c2 = f_lights[k].c3 = 0.0f;
        d_lights[k].pos.x = lp[k][0];
        d_lights[k].pos.y = lp[k][1];
        d_lights[k].pos.z = lp[k][2];
        d_lights[k].ip.r = d_lights[k].ip.g = d_lights[k].ip.b = li[k];
        d_lights[k].c1 = k == 0 ? 1.0 : 0.0;
        d_lights[k].c2 = d_lights[k].c3 = 0.0;
    }
    q_mat.diffuse.r = Q(0.8);
    q_mat.diffuse.g = Q(0.3);
    q_mat.diffuse.b = Q(0.2);
    q_mat.specular.r = q_mat.specular.g = q_mat.specular.b = QL_FIX_ONE;
    q_mat.ka = QL_FIX_ONE;
    q_mat.kd = Q(0.9);
    q_mat.ks = Q(0.6);
    q_mat.shininess = 32;
    f_mat.od.r = 0.8f; f_mat.od.g = 0.3f; f_mat.od.b = 0.2f;
    f_mat.os.r = f_mat.os.g = f_mat.os.b = 1.0f;
    f_mat.ka = 1.0f; f_mat.kd = 0.9f; f_mat.ks = 0.6f; f_mat.n = 32;
    d_mat.od.r = 0.8; d_mat.od.g = 0.3; d_mat.od.b = 0.2;
    d_mat.os.r = d_mat.os.g = d_mat.os.b = 1.0;
    d_mat.ka = 1.0; d_mat.kd = 0.9; d_mat.ks = 0.6; d_mat.n = 32;

    q_scene.ambient.r = q_scene.ambient.g = q_scene.ambient.b = Q(0.1);
    q_scene.lights = q_lights;
    q_scene.light_count = nlights;
    q_scene.viewer.x = q_scene.viewer.y = 0;
    q_scene.viewer.z = QL_FIX_INT(3);
    q_scene.local_viewer = 1;
    q_scene.specular_model = blinn ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
    f_scene.ia.r = f_scene.ia.g = f_scene.ia.b = 0.1f;
    f_scene.lights = f_lights;
    f_scene.count = nlights;
    f_scene.viewer.x = f_scene.viewer.y = 0.0f;
    f_scene.viewer.z = 3.0f;
    f_scene.local = 1;
    f_scene.blinn = blinn;
    d_scene.ia.r = d_scene.ia.g = d_scene.ia.b = 0.1;
    d_scene.lights = d_lights;
    d_scene.count = nlights;
    d_scene.viewer.x = d_scene.viewer.y = 0.0;
    d_scene.viewer.z = 3.0;
    d_scene.local = 1;
    d_scene.blinn = blinn;
}

/* ------------------------------------------------------------ loops */

static volatile int32_t sink_i;
static volatile float sink_f;
static volatile double sink_d;

__attribute__((noipa)) static ql_rgb empty_q(const ql_scene *s, const ql_material *m,
                                             ql_vec3 p, ql_vec3 n)
{
    ql_rgb c;
    (void)s; (void)m; (void)p; (void)n;
    c.r = c.g = c.b = 0;
    return c;
}
__attribute__((noipa)) static rgb_f empty_f(const scene_f *s, const mat_f *m, vec_f p, vec_f n)
{
    rgb_f c;
    (void)s; (void)m; (void)p; (void)n;
    c.r = c.g = c.b = 0.0f;
    return c;
}
__attribute__((noipa)) static rgb_d empty_d(const scene_d *s, const mat_d *m, vec_d p, vec_d n)
{
    rgb_d c;
    (void)s; (void)m; (void)p; (void)n;
    c.r = c.g = c.b = 0.0;
    return c;
}

typedef ql_rgb (*shade_q_fn)(const ql_scene *, const ql_material *, ql_vec3, ql_vec3);
typedef rgb_f (*shade_f_fn)(const scene_f *, const mat_f *, vec_f, vec_f);
typedef rgb_d (*shade_d_fn)(const scene_d *, const mat_d *, vec_d, vec_d);

__attribute__((noinline)) static uint64_t loop_q(shade_q_fn f)
{
    uint64_t t0 = fw_count(), t1;
    int32_t acc = 0;
    unsigned i;
    for (i = 0; i < NPTS; i++) {
        ql_rgb c = f(&q_scene, &q_mat, pts[i], pts[i]);
        acc += c.r ^ c.g ^ c.b;
    }
    t1 = fw_count();
    sink_i = acc;
    return fw_count_insns(t1 - t0);
}

__attribute__((noinline)) static uint64_t loop_f(shade_f_fn f)
{
    uint64_t t0 = fw_count(), t1;
    float acc = 0;
    unsigned i;
    for (i = 0; i < NPTS; i++) {
        rgb_f c = f(&f_scene, &f_mat, pts_f[i], pts_f[i]);
        acc += c.r + c.g + c.b;
    }
    t1 = fw_count();
    sink_f = acc;
    return fw_count_insns(t1 - t0);
}

__attribute__((noinline)) static uint64_t loop_d(shade_d_fn f)
{
    uint64_t t0 = fw_count(), t1;
    double acc = 0;
    unsigned i;
    for (i = 0; i < NPTS; i++) {
        rgb_d c = f(&d_scene, &d_mat, pts_d[i], pts_d[i]);
        acc += c.r + c.g + c.b;
    }
    t1 = fw_count();
    sink_d = acc;
    return fw_count_insns(t1 - t0);
}

/* Tenths of an instruction per call. */
static uint32_t per_call10(uint64_t total, uint64_t empty, uint32_t calls)
{
    uint64_t d = total > empty ? total - empty : 0;
    return (uint32_t)((d * 10u + calls / 2u) / calls);
}

static void put10(const char *key, uint32_t v10)
{
    fw_printf("@ %s %lu\n", key, (unsigned long)v10);
}

static void show10(const char *label, uint32_t v10)
{
    fw_printf("  %-28s %8lu.%lu\n", label, (unsigned long)(v10 / 10u), (unsigned long)(v10 % 10u));
}

static void bench_shade(void)
{
    static const struct { const char *key, *label; unsigned nl; int blinn; } cases[] = {
        { "1p_phong", "1 point light, Phong", 1, 0 },
        { "1p_blinn", "1 point light, Blinn", 1, 1 },
        { "2l_phong", "2 lights, Phong", 2, 0 },
        { "2l_blinn", "2 lights, Blinn", 2, 1 },
    };
    unsigned c;
    fw_printf("ql_shade: instructions per call (mean over %d sphere points)\n", NPTS);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char key[48];
        uint32_t q, f, d;
        make_scene(cases[c].nl, cases[c].blinn);
        q = per_call10(loop_q(ql_shade), loop_q(empty_q), NPTS);
        f = per_call10(loop_f(shade_f), loop_f(empty_f), NPTS);
        d = per_call10(loop_d(shade_d), loop_d(empty_d), NPTS);
        fw_snprintf(key, sizeof key, "shade.%s.fixed", cases[c].key);
        put10(key, q);
        fw_snprintf(key, sizeof key, "shade.%s.float", cases[c].key);
        put10(key, f);
        fw_snprintf(key, sizeof key, "shade.%s.double", cases[c].key);
        put10(key, d);
        fw_printf(" %s\n", cases[c].label);
        show10("qlight (fixed)", q);
        show10("float", f);
        show10("double", d);
    }
}

/* ------------------------------------------- attenuation, prepared path */

/* The point light with distance attenuation (c1 = 1, c2 = 0.1, c3 = 0.01),
 * and ql_shade_fast per call with one prepared triangle covering every
 * sample point: the per-pixel lighting a prepared Phong span pays (its
 * interpolation is in the span figures below). */
static const ql_shade_prep *prep_p; /* on bench_shade_more's stack: the 16 KB microbit has no room for it in .bss */
static ql_shade_tri prep_tri;
typedef ql_rgb (*fast_fn)(const ql_shade_prep *, const ql_shade_tri *, ql_vec3, ql_vec3);
__attribute__((noipa)) static ql_rgb empty_fast(const ql_shade_prep *p, const ql_shade_tri *t,
                                                ql_vec3 pt, ql_vec3 n)
{
    ql_rgb c;
    (void)p; (void)t; (void)pt; (void)n;
    c.r = c.g = c.b = 0;
    return c;
}
__attribute__((noinline)) static uint64_t loop_fast(fast_fn f)
{
    uint64_t t0 = fw_count(), t1;
    int32_t acc = 0;
    unsigned i;
    for (i = 0; i < NPTS; i++) {
        ql_rgb c = f(prep_p, &prep_tri, pts[i], pts[i]);
        acc += c.r ^ c.g ^ c.b;
    }
    t1 = fw_count();
    sink_i = acc;
    return fw_count_insns(t1 - t0);
}

static void bench_shade_more(void)
{
    static const struct { const char *key, *label; unsigned nl; int blinn; } cases[] = {
        { "fast.1p_phong", "1 point light, Phong", 1, 0 },
        { "fast.1p_blinn", "1 point light, Blinn", 1, 1 },
        { "fast.2l_phong", "2 lights, Phong", 2, 0 },
    };
    const ql_vec3 corner[3] = { { -QL_FIX_ONE, -QL_FIX_ONE, -QL_FIX_ONE },
                                { QL_FIX_ONE, QL_FIX_ONE, QL_FIX_ONE }, { 0, 0, 0 } };
    ql_shade_prep prep;
    unsigned c;
    uint32_t v;
    prep_p = &prep;
    make_scene(1, 0);
    q_lights[0].c2 = Q(0.1);
    q_lights[0].c3 = Q(0.01);
    v = per_call10(loop_q(ql_shade), loop_q(empty_q), NPTS);
    put10("shade.1p_phong_att.fixed", v);
    fw_printf("ql_shade, 1 point light with c2 = 0.1, c3 = 0.01:\n");
    show10("qlight (fixed)", v);
    fw_printf("ql_shade_fast (prepared) per call:\n");
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        make_scene(cases[c].nl, cases[c].blinn);
        if (!ql_shade_prepare(&prep, &q_scene, &q_mat)) {
            fw_printf("bench: ql_shade_prepare refused the sphere scene\n");
            fw_exit(1);
        }
        ql_shade_prepare_triangle(&prep, &prep_tri, corner, corner);
        v = per_call10(loop_fast(ql_shade_fast), loop_fast(empty_fast), NPTS);
        put10(cases[c].key, v);
        show10(cases[c].label, v);
    }
}

/* ------------------------------------------------- building blocks */

/* Internal entry points of the library (src/ql_internal.h), measured to
 * show where ql_shade's instructions go.  Weak: if the library renames
 * them, their rows are left out instead of the bench failing to link. */
typedef struct { int32_t x, y, z; } bench_v30;
__attribute__((weak)) bool ql__normalize30(ql_vec3 v, bench_v30 *out, ql_fix *len);
__attribute__((weak)) int32_t ql__dot30(bench_v30 a, bench_v30 b);
__attribute__((weak)) int32_t ql__pow30(int32_t x30, unsigned n);

static ql_vec3 to_light[NPTS];
static bench_v30 unit30[NPTS];

__attribute__((noipa)) static int32_t e_ii(int32_t a, int32_t b) { (void)b; return a; }
__attribute__((noipa)) static int32_t e_i(int32_t a) { return a; }
__attribute__((noipa)) static int32_t e_vv(ql_vec3 a, ql_vec3 b) { (void)b; return a.x; }
__attribute__((noipa)) static ql_vec3 e_v(ql_vec3 a) { return a; }
__attribute__((noipa)) static int32_t e_iu(int32_t a, unsigned n) { (void)n; return a; }
__attribute__((noipa)) static bool e_n30(ql_vec3 v, bench_v30 *o, ql_fix *l)
{
    (void)v; (void)o; (void)l;
    return true;
}
__attribute__((noipa)) static int32_t e_d30(bench_v30 a, bench_v30 b) { (void)b; return a.x; }

#define LOOP(name, T, call)                                                    \
    __attribute__((noinline)) static uint64_t name(T f)                        \
    {                                                                          \
        uint64_t t0 = fw_count(), t1;                                          \
        int32_t acc = 0;                                                       \
        unsigned i;                                                            \
        for (i = 0; i < NPTS; i++)                                             \
            acc += call;                                                       \
        t1 = fw_count();                                                       \
        sink_i = acc;                                                          \
        return fw_count_insns(t1 - t0);                                        \
    }
typedef int32_t (*fn_ii)(int32_t, int32_t);
typedef int32_t (*fn_i)(int32_t);
typedef int32_t (*fn_vv)(ql_vec3, ql_vec3);
typedef ql_vec3 (*fn_v)(ql_vec3);
typedef int32_t (*fn_iu)(int32_t, unsigned);
typedef bool (*fn_n30)(ql_vec3, bench_v30 *, ql_fix *);
typedef int32_t (*fn_d30)(bench_v30, bench_v30);
LOOP(loop_ii, fn_ii, f(to_light[i].x, pts[i].z | 1))
LOOP(loop_i, fn_i, f(to_light[i].x < 0 ? -to_light[i].x : to_light[i].x))
LOOP(loop_vv, fn_vv, f(pts[i], pts[(i + 1) % NPTS]))
LOOP(loop_v, fn_v, f(to_light[i]).x)
LOOP(loop_iu, fn_iu, f(pts[i].z, 32u))
LOOP(loop_n30, fn_n30, (int32_t)f(to_light[i], &unit30[i], 0))
LOOP(loop_d30, fn_d30, f(unit30[i], unit30[(i + 1) % NPTS]))

__attribute__((noipa)) static int32_t pow30_n32(int32_t x, unsigned n)
{
    (void)n;
    return ql__pow30(x, 32);
}

static void bench_blocks(void)
{
    unsigned i;
    for (i = 0; i < NPTS; i++)
        to_light[i] = ql_vec3_sub(q_lights[0].position, pts[i]);
    put10("fn.mul", per_call10(loop_ii(ql_fix_mul), loop_ii(e_ii), NPTS));
    put10("fn.div", per_call10(loop_ii(ql_fix_div), loop_ii(e_ii), NPTS));
    put10("fn.sqrt", per_call10(loop_i(ql_fix_sqrt), loop_i(e_i), NPTS));
    put10("fn.rsqrt", per_call10(loop_i(ql_fix_rsqrt), loop_i(e_i), NPTS));
    put10("fn.dot", per_call10(loop_vv(ql_vec3_dot), loop_vv(e_vv), NPTS));
    put10("fn.normalize", per_call10(loop_v(ql_vec3_normalize), loop_v(e_v), NPTS));
    put10("fn.spec_pow", per_call10(loop_iu(ql_spec_pow), loop_iu(e_iu), NPTS));
    if (!ql__normalize30 || !ql__dot30 || !ql__pow30)
        return;
    for (i = 0; i < NPTS; i++)
        ql__normalize30(to_light[i], &unit30[i], 0);
    put10("fn.normalize30", per_call10(loop_n30(ql__normalize30), loop_n30(e_n30), NPTS));
    put10("fn.dot30", per_call10(loop_d30(ql__dot30), loop_d30(e_d30), NPTS));
    {   /* x30 = the Q2.30 cosines of the sphere points, n = 32 */
        static int32_t x30[NPTS];
        fn_iu f = pow30_n32;
        uint64_t t0, t1, te;
        int32_t acc = 0;
        for (i = 0; i < NPTS; i++)
            x30[i] = pts[i].z << 14;
        t0 = fw_count();
        for (i = 0; i < NPTS; i++)
            acc += f(x30[i], 32u);
        t1 = fw_count();
        te = fw_count_insns(t1 - t0);
        f = e_iu;
        t0 = fw_count();
        for (i = 0; i < NPTS; i++)
            acc += f(x30[i], 32u);
        t1 = fw_count();
        sink_i = acc;
        put10("fn.pow30", per_call10(te, fw_count_insns(t1 - t0), NPTS));
    }
}

/* ------------------------------------------------------ spans, vertices */

/*
 * Per pixel: a rectangle of two triangles, 8 rows high, drawn into a
 * 240 x 8 RGB565 BE band with depth test, at two widths; the difference of
 * the counts over the difference of the pixels written is the marginal cost
 * of a pixel of a span (edge and row set-up cancel).  Flat: one colour;
 * Gouraud: four different vertex colours; Phong: normals and positions of
 * a patch of the sphere scene's sphere, its light and material.
 */
#define SB_W 240
#define SB_ROWS 8
static uint32_t sb_px[SB_W * SB_ROWS / 2];
static uint16_t sb_depth[SB_W * SB_ROWS];

/* narrow: 0 the patch above; 1 its positions shrunk 8 times about its
 * centre (V and L then vary by about 1 degree: the prepared spans
 * interpolate them as unit vectors, QL__LERP_BUT_N); 2 its normals too
 * (about 4 degrees: N as well, QL__LERP_ALL). */
static uint64_t draw_rect(const ql_raster_state *st, int32_t w, uint32_t *pixels, int narrow)
{
    ql_band band;
    ql_raster_vertex v[4];
    ql_rgb black = { 0, 0, 0 };
    uint64_t t0, t1;
    int k;
    static const ql_raster_vertex zero_v;
    ql_band_init(&band, QL_FMT_RGB565_BE, SB_W, SB_ROWS, 0, SB_ROWS, sb_px, sb_depth);
    ql_band_clear(&band, black, QL_DEPTH_FAR);
    for (k = 0; k < 4; k++) {
        int right = k == 1 || k == 2, bottom = k >= 2;
        v[k] = zero_v;
        v[k].x = (int32_t)(((SB_W - w) / 2 + (right ? w : 0)) * QL_SUBPIXEL);
        v[k].y = (int32_t)((bottom ? SB_ROWS : 0) * QL_SUBPIXEL);
        v[k].z = (uint16_t)(20000 + 3000 * k);
        v[k].color.r = QL_FIX_RATIO(1 + k, 5);
        v[k].color.g = QL_FIX_RATIO(4 - k, 5);
        v[k].color.b = QL_FIX_RATIO(2, 5);
        /* a patch of the unit sphere facing the camera and the light */
        v[k].normal.x = right ? QL_FIX_RATIO(3, 10) : QL_FIX_RATIO(-1, 10);
        v[k].normal.y = bottom ? QL_FIX_RATIO(1, 10) : QL_FIX_RATIO(4, 10);
        v[k].normal.z = QL_FIX_RATIO(9, 10);
        v[k].pos = v[k].normal;
        if (narrow) {
            v[k].pos.x = QL_FIX_RATIO(1, 10) + (v[k].pos.x - QL_FIX_RATIO(1, 10)) / 8;
            v[k].pos.y = QL_FIX_RATIO(1, 4) + (v[k].pos.y - QL_FIX_RATIO(1, 4)) / 8;
        }
        if (narrow == 2) {
            v[k].normal.x = QL_FIX_RATIO(1, 10) + (v[k].normal.x - QL_FIX_RATIO(1, 10)) / 8;
            v[k].normal.y = QL_FIX_RATIO(1, 4) + (v[k].normal.y - QL_FIX_RATIO(1, 4)) / 8;
        }
    }
    t0 = fw_count();
    /* counter-clockwise on screen (y down): 0, 3, 1 and 1, 3, 2 */
    *pixels = ql_raster_triangle(&band, st, &v[0], &v[3], &v[1]);
    *pixels += ql_raster_triangle(&band, st, &v[1], &v[3], &v[2]);
    t1 = fw_count();
    return fw_count_insns(t1 - t0);
}

static void bench_spans(void)
{
    static const char *const key[6] = { "span.flat", "span.gouraud", "span.phong", "span.phong_prep",
                                        "span.phong_prep_m", "span.phong_prep_l" };
    static ql_shade_prep prep;
    ql_raster_state st;
    unsigned s;
    static const ql_raster_state zero_st;
    make_scene(1, 0);
    if (!ql_shade_prepare(&prep, &q_scene, &q_mat))
        fw_printf("ql_shade_prepare: the scene is not served by the prepared path\n");
    for (s = 0; s < 6; s++) {
        uint32_t p_small, p_big;
        uint64_t c_small, c_big;
        st = zero_st;
        st.shading = s < 3 ? (ql_shading)s : QL_SHADE_PHONG;
        st.prep = s >= 3 ? &prep : 0;
        st.depth_test = true;
        st.flat_color.r = QL_FIX_RATIO(1, 2);
        st.flat_color.g = QL_FIX_RATIO(1, 3);
        st.flat_color.b = QL_FIX_RATIO(1, 4);
        st.scene = &q_scene;
        st.material = &q_mat;
        c_small = draw_rect(&st, 64, &p_small, s > 3 ? s - 3 : 0);
        c_big = draw_rect(&st, 224, &p_big, s > 3 ? s - 3 : 0);
        if (p_big <= p_small) {
            fw_printf("%s: no pixels (%lu, %lu)\n", key[s], (unsigned long)p_small,
                      (unsigned long)p_big);
            continue;
        }
        put10(key[s], per_call10(c_big, c_small, p_big - p_small));
        fw_printf("  %s: %lu pixels in %lu insns, %lu pixels in %lu insns\n", key[s],
                  (unsigned long)p_small, (unsigned long)c_small, (unsigned long)p_big,
                  (unsigned long)c_big);
    }
}

#if FW_BENCH_VERTEX_BUFFER
static ql_draw_vertex bv_verts[2304];
static ql_draw_tri bv_tris[4096];
#endif

/* Per vertex: ql_draw_begin's vertex pass over the sphere scene's mesh
 * (64 x 32) with the per-frame vertex buffer, per mesh vertex: transform,
 * project and bin (flat), plus lighting (Gouraud: exact ql_shade, and
 * prepared: params.prep, ql_shade_fast, as the "Phong (prepared)" frames;
 * ql_shade_prepare is once per frame and counted with the vertices). */
static void bench_vertices(void)
{
#if FW_BENCH_VERTEX_BUFFER
    const qls_scene_def *def = qls_scene(QLS_SCENE_SPHERE);
    ql_mat4 model, view, proj;
    ql_scene scene;
    ql_draw_params dp;
    ql_draw_ctx ctx;
    static const ql_draw_params zero_dp;
    static const char *const key[3] = { "vertex.transform", "vertex.gouraud", "vertex.gouraud_prep" };
    static ql_shade_prep prep;
    unsigned s;
    qls_model_matrix(def, 0, 1, &model);
    qls_view_matrix(def, &view);
    qls_projection_matrix(def, 240, 240, &proj);
    scene = qls_light_scene(def, def->specular);
    for (s = 0; s < 3; s++) {
        uint64_t t0, t1;
        int rc;
        dp = zero_dp;
        dp.mesh = &fw_sphere;
        if (ql_mesh_bounds(&fw_sphere, &dp.bound_center, &dp.bound_radius) != 0)
            dp.bound_radius = 0;  /* (known in advance for a const mesh) */
        dp.model = &model;
        dp.view = &view;
        dp.proj = &proj;
        dp.scene = &scene;
        dp.material = &def->material;
        dp.shading = s == 0 ? QL_SHADE_FLAT : QL_SHADE_GOURAUD;
        t0 = fw_count();
        if (s == 2) {
            if (!ql_shade_prepare(&prep, &scene, &def->material)) {
                fw_printf("ql_shade_prepare refused the sphere scene\n");
                return;
            }
            dp.prep = &prep;
        }
        rc = ql_draw_begin(&ctx, &dp, 240, 240, bv_verts, 2304, bv_tris, 4096);
        t1 = fw_count();
        if (rc != QL_DRAW_OK) {
            fw_printf("ql_draw_begin: %d\n", rc);
            return;
        }
        put10(key[s], per_call10(fw_count_insns(t1 - t0), 0, fw_sphere.vertex_count));
        fw_printf("  %s: %lu vertices, %lu triangles visible, %lu insns\n", key[s],
                  (unsigned long)fw_sphere.vertex_count, (unsigned long)ctx.tris_visible,
                  (unsigned long)fw_count_insns(t1 - t0));
    }
#endif
}

/* Profile mode (FW_PROFILE, `make profile-mcu`): each case once between
 * two marker calls; tests/mcu/profile.sh counts the instructions of every
 * function executed between them from qemu's execution trace. */
__attribute__((noinline)) void fw_prof_begin(void);
__attribute__((noinline)) void fw_prof_end(void);
__attribute__((noinline)) void fw_prof_begin(void) { __asm__ volatile("" ::: "memory"); }
__attribute__((noinline)) void fw_prof_end(void) { __asm__ volatile("" ::: "memory"); }

#ifdef FW_PROFILE
#if FW_BENCH_VERTEX_BUFFER
/* The profiled frames' band (16 rows, as the example firmware on this
 * machine) and carry buffer. */
#define PR_ROWS 16
#define PR_CARRY_WORDS 4096u
static uint32_t pr_px[SB_W * PR_ROWS / 2];
static uint16_t pr_depth[SB_W * PR_ROWS];
static uint32_t pr_carry[PR_CARRY_WORDS];

/* One profiled frame of dp: the vertex pass, then every band cleared and
 * drawn with carried set-ups (no flush). */
static void profile_frame(const ql_draw_params *dp)
{
    ql_draw_ctx ctx;
    ql_band band;
    ql_rgb black = { 0, 0, 0 };
    int32_t y;
    fw_prof_begin();
    (void)ql_draw_begin(&ctx, dp, 240, 240, bv_verts, 2304, bv_tris, 4096);
    ql_draw_set_carry(&ctx, pr_carry, PR_CARRY_WORDS);
    for (y = 0; y < 240; y += PR_ROWS) {
        ql_band_init(&band, QL_FMT_RGB565_BE, 240, 240, y, PR_ROWS, pr_px, pr_depth);
        ql_band_clear(&band, black, QL_DEPTH_FAR);
        (void)ql_draw_band(&ctx, &band);
    }
    fw_prof_end();
}
#endif
/* Regions 5..: a Phong span rectangle; the sphere scene's Gouraud frames
 * (vertex pass, then every 16-row band cleared and drawn with carried
 * set-ups, no flush), exact and prepared; its prepared Phong frame; the
 * Phong rectangle again through the prepared spans. */
static void profile_raster(void)
{
    ql_raster_state st;
    static const ql_raster_state zero_st;
    uint32_t px;
    make_scene(1, 0);
    st = zero_st;
    st.shading = QL_SHADE_PHONG;
    st.depth_test = true;
    st.scene = &q_scene;
    st.material = &q_mat;
    fw_printf("profile 5: Phong rectangle 224 x 8 (1792 pixels), 1 calls\n");
    fw_prof_begin();
    (void)draw_rect(&st, 224, &px, 0);
    fw_prof_end();
#if FW_BENCH_VERTEX_BUFFER
    {
        const qls_scene_def *def = qls_scene(QLS_SCENE_SPHERE);
        ql_mat4 model, view, proj;
        ql_scene scene;
        ql_draw_params dp;
        static const ql_draw_params zero_dp;
        static ql_shade_prep prep;
        int pr;
        qls_model_matrix(def, 0, 1, &model);
        qls_view_matrix(def, &view);
        qls_projection_matrix(def, 240, 240, &proj);
        scene = qls_light_scene(def, def->specular);
        dp = zero_dp;
        dp.mesh = &fw_sphere;
        if (ql_mesh_bounds(&fw_sphere, &dp.bound_center, &dp.bound_radius) != 0)
            dp.bound_radius = 0;
        dp.model = &model;
        dp.view = &view;
        dp.proj = &proj;
        dp.scene = &scene;
        dp.material = &def->material;
        dp.shading = QL_SHADE_GOURAUD;
        for (pr = 0; pr < 2; pr++) {
            /* 6: exact ql_shade per vertex; 7: params.prep (ql_shade_fast) */
            if (pr == 1) {
                if (!ql_shade_prepare(&prep, &scene, &def->material)) {
                    fw_printf("ql_shade_prepare refused the sphere scene\n");
                    break;
                }
                dp.prep = &prep;
            }
            fw_printf("profile %d: sphere scene, Gouraud%s frame 240x240 (vertex pass + 15 bands of 16 "
                      "rows, carried set-ups: the example firmware's), 1 calls\n",
                      6 + pr, pr ? " (prepared, ql_shade_fast per vertex)" : "");
            profile_frame(&dp);
        }
        /* 8: the same frame, prepared Phong (the incremental spans) */
        dp.shading = QL_SHADE_PHONG;
        if (dp.prep) {
            fw_printf("profile 8: sphere scene, prepared Phong frame 240x240 (as 6), 1 calls\n");
            profile_frame(&dp);
        }
    }
#endif
    {
        /* 9: the same rectangle through the prepared spans (ql_shade_fast) */
        static ql_shade_prep prep;
        if (ql_shade_prepare(&prep, &q_scene, &q_mat)) {
            st.prep = &prep;
            fw_printf("profile 9: prepared Phong rectangle 224 x 8 (1792 pixels), 1 calls\n");
            fw_prof_begin();
            (void)draw_rect(&st, 224, &px, 0);
            fw_prof_end();
        }
    }
}
#endif

#ifdef FW_PROFILE
int main(void)
{
    static const struct { const char *label; unsigned nl; int blinn; } cases[] = {
        { "ql_shade, 1 point light, Phong", 1, 0 },
        { "ql_shade, 1 point light, Blinn", 1, 1 },
        { "ql_shade, 2 lights, Phong", 2, 0 },
        { "ql_shade, 2 lights, Blinn", 2, 1 },
    };
    unsigned c;
    make_points();
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        fw_printf("profile %u: %s, %d calls\n", c + 1, cases[c].label, NPTS);
        make_scene(cases[c].nl, cases[c].blinn);
        fw_prof_begin();
        (void)loop_q(ql_shade);
        fw_prof_end();
    }
    profile_raster();
    return 0;
}
#else
int main(void)
{
    fw_count_init();
    if (fw_count_check() != 0)
        return 1;
    fw_printf("bench-mcu: %s, library -%s\n", FW_MACHINE, FW_LIB_OPT);
    fw_printf("@ machine %s\n@ opt %s\n", FW_MACHINE, FW_LIB_OPT);
    make_points();
    bench_shade();
    bench_shade_more();
    make_scene(1, 0);
    bench_blocks();
    bench_spans();
    bench_vertices();
    fw_printf("@ end 0\n");
    return 0;
}
#endif
