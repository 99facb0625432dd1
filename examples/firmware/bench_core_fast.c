/*
 * examples/firmware/bench_core_fast.c - instruction counts of the core's
 * arithmetic and of ql_shade_fast, for the core's own tuning loop
 * (`make bench-core-mcu`: cortex-m0plus code on qemu mps2-an385, -icount).
 *
 * Each figure is a loop over the sphere scene's sample points (the same
 * inputs as examples/firmware/bench.c: the grid over the visible disc of
 * the unit sphere, camera (0, 0, 3), point light (2, 2, 3) with c1 = 1,
 * material (0.8, 0.3, 0.2) / 1, ka 1, kd 0.9, ks 0.6, n = 32; the
 * two-light cases add a directional light from (-1, 0.5, 1), 0.5; _att:
 * c2 = 0.1, c3 = 0.01 besides c1 = 1) minus
 * the same loop calling an empty function of the same signature, per call,
 * in tenths of an instruction.  ql_shade_fast is measured with one
 * prepared triangle covering every sample point (the per-pixel cost as a
 * Phong span pays it; the span's interpolation is not included).
 */
#include "fw.h"
#include <qlight/qlight.h>
#include <stdbool.h>

#ifndef FW_LIB_OPT
#define FW_LIB_OPT "O2"
#endif

#define NPTS 52
#define Q(v) ((ql_fix)((v) * 65536.0 + ((v) < 0 ? -0.5 : 0.5)))

static ql_vec3 pts[NPTS];
static ql_light lights[2];
static ql_material mat;
static ql_scene scene;
static volatile int32_t sink;

static void make_points(void)
{
    int i, j, n = 0;
    for (j = 0; j < 8 && n < NPTS; j++)
        for (i = 0; i < 8 && n < NPTS; i++) {
            ql_fix x = (ql_fix)((2 * i - 7) * 65536 / 8), y = (ql_fix)((7 - 2 * j) * 65536 / 8);
            ql_fix r2 = ql_fix_mul(x, x) + ql_fix_mul(y, y);
            if (r2 >= 65536)
                continue;
            pts[n].x = x;
            pts[n].y = y;
            pts[n].z = ql_fix_sqrt(65536 - r2);
            n++;
        }
    while (n < NPTS) {
        pts[n] = pts[n - 1];
        n++;
    }
}

static void make_scene(unsigned nlights, int blinn, int local)
{
    static const ql_light zero_light;
    lights[0] = zero_light;
    lights[0].type = QL_LIGHT_POINT;
    lights[0].position.x = Q(2.0);
    lights[0].position.y = Q(2.0);
    lights[0].position.z = Q(3.0);
    lights[0].intensity.r = lights[0].intensity.g = lights[0].intensity.b = QL_FIX_ONE;
    lights[0].c1 = QL_FIX_ONE;
    lights[1] = zero_light;
    lights[1].type = QL_LIGHT_DIRECTIONAL;
    lights[1].position.x = Q(-1.0);
    lights[1].position.y = Q(0.5);
    lights[1].position.z = Q(1.0);
    lights[1].intensity.r = lights[1].intensity.g = lights[1].intensity.b = Q(0.5);
    mat.diffuse.r = Q(0.8);
    mat.diffuse.g = Q(0.3);
    mat.diffuse.b = Q(0.2);
    mat.specular.r = mat.specular.g = mat.specular.b = QL_FIX_ONE;
    mat.ka = QL_FIX_ONE;
    mat.kd = Q(0.9);
    mat.ks = Q(0.6);
    mat.shininess = 32;
    scene.ambient.r = scene.ambient.g = scene.ambient.b = Q(0.1);
    scene.lights = lights;
    scene.light_count = nlights;
    scene.viewer.x = scene.viewer.y = 0;
    scene.viewer.z = local ? QL_FIX_INT(3) : QL_FIX_ONE;
    scene.local_viewer = local;
    scene.specular_model = blinn ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
}

static uint32_t per_call10(uint64_t total, uint64_t empty, uint32_t calls)
{
    uint64_t d = total > empty ? total - empty : 0;
    return (uint32_t)((d * 10u + calls / 2u) / calls);
}

static void show(const char *key, uint32_t v10)
{
    fw_printf("@ %s %lu\n", key, (unsigned long)v10);
    fw_printf("  %-34s %6lu.%lu\n", key, (unsigned long)(v10 / 10u), (unsigned long)(v10 % 10u));
}

/* ------------------------------------------------------------ ql_shade */

typedef ql_rgb (*shade_fn)(const ql_scene *, const ql_material *, ql_vec3, ql_vec3);
__attribute__((noipa)) static ql_rgb empty_shade(const ql_scene *s, const ql_material *m,
                                                 ql_vec3 p, ql_vec3 n)
{
    ql_rgb c = { p.x, n.y, 0 };
    (void)s; (void)m;
    return c;
}
__attribute__((noinline)) static uint64_t loop_shade(shade_fn f)
{
    uint64_t t0 = fw_count(), t1;
    int32_t acc = 0;
    unsigned i;
    for (i = 0; i < NPTS; i++) {
        ql_rgb c = f(&scene, &mat, pts[i], pts[i]);
        acc += c.r ^ c.g ^ c.b;
    }
    t1 = fw_count();
    sink = acc;
    return fw_count_insns(t1 - t0);
}

/* -------------------------------------------------------- shade_fast */

static ql_shade_prep prep;
static ql_shade_tri tri;
typedef ql_rgb (*fast_fn)(const ql_shade_prep *, const ql_shade_tri *, ql_vec3, ql_vec3);
__attribute__((noipa)) static ql_rgb empty_fast(const ql_shade_prep *p, const ql_shade_tri *t,
                                                ql_vec3 pt, ql_vec3 n)
{
    ql_rgb c = { pt.x, n.y, 0 };
    (void)p; (void)t;
    return c;
}
__attribute__((noinline)) static uint64_t loop_fast(fast_fn f)
{
    uint64_t t0 = fw_count(), t1;
    int32_t acc = 0;
    unsigned i;
    for (i = 0; i < NPTS; i++) {
        ql_rgb c = f(&prep, &tri, pts[i], pts[i]);
        acc += c.r ^ c.g ^ c.b;
    }
    t1 = fw_count();
    sink = acc;
    return fw_count_insns(t1 - t0);
}

/* ------------------------------------------------------ building blocks */

typedef struct { int32_t x, y, z; } v30;
bool ql__normalize30(ql_vec3 v, v30 *out, ql_fix *len);
int32_t ql__dot30(v30 a, v30 b);
int32_t ql__pow30(int32_t x30, unsigned n);

static ql_vec3 to_light[NPTS];
static v30 unit30[NPTS];

__attribute__((noipa)) static int32_t e_ii(int32_t a, int32_t b) { (void)b; return a; }
__attribute__((noipa)) static int32_t e_i(int32_t a) { return a; }
__attribute__((noipa)) static int32_t e_vv(ql_vec3 a, ql_vec3 b) { (void)b; return a.x; }
__attribute__((noipa)) static ql_vec3 e_v(ql_vec3 a) { return a; }
__attribute__((noipa)) static int32_t e_iu(int32_t a, unsigned n) { (void)n; return a; }
__attribute__((noipa)) static bool e_n30(ql_vec3 v, v30 *o, ql_fix *l)
{
    (void)v; (void)o; (void)l;
    return true;
}
__attribute__((noipa)) static int32_t e_d30(v30 a, v30 b) { (void)b; return a.x; }
__attribute__((noipa)) static int32_t pow30_n32(int32_t x, unsigned n)
{
    (void)n;
    return ql__pow30(x, 32);
}
__attribute__((noipa)) static bool n30_len(ql_vec3 v, v30 *o, ql_fix *l)
{
    ql_fix d;
    (void)l;
    return ql__normalize30(v, o, &d) && d > 0;
}

#define LOOP(name, T, call)                                                    \
    __attribute__((noinline)) static uint64_t name(T f)                        \
    {                                                                          \
        uint64_t t0 = fw_count(), t1;                                          \
        int32_t acc = 0;                                                       \
        unsigned i;                                                            \
        for (i = 0; i < NPTS; i++)                                             \
            acc += call;                                                       \
        t1 = fw_count();                                                       \
        sink = acc;                                                            \
        return fw_count_insns(t1 - t0);                                        \
    }
typedef int32_t (*fn_ii)(int32_t, int32_t);
typedef int32_t (*fn_i)(int32_t);
typedef int32_t (*fn_vv)(ql_vec3, ql_vec3);
typedef ql_vec3 (*fn_v)(ql_vec3);
typedef int32_t (*fn_iu)(int32_t, unsigned);
typedef bool (*fn_n30)(ql_vec3, v30 *, ql_fix *);
typedef int32_t (*fn_d30)(v30, v30);
LOOP(loop_ii, fn_ii, f(to_light[i].x, pts[i].z | 1))
LOOP(loop_i, fn_i, f(to_light[i].x < 0 ? -to_light[i].x : to_light[i].x))
LOOP(loop_vv, fn_vv, f(pts[i], pts[(i + 1) % NPTS]))
LOOP(loop_v, fn_v, f(to_light[i]).x)
LOOP(loop_iu, fn_iu, f(pts[i].z << 14, 32u))
LOOP(loop_n30, fn_n30, (int32_t)f(to_light[i], &unit30[i], 0))
LOOP(loop_d30, fn_d30, f(unit30[i], unit30[(i + 1) % NPTS]))

int main(void)
{
    static const struct { const char *key; unsigned nl; int blinn; } cases[] = {
        { "shade.1p_phong", 1, 0 }, { "shade.1p_blinn", 1, 1 },
        { "shade.2l_phong", 2, 0 }, { "shade.2l_blinn", 2, 1 },
    };
    unsigned c, i;
    fw_count_init();
    make_points();
    fw_printf("bench_core_fast: cortex-m0plus, library -%s, per call (tenths)\n", FW_LIB_OPT);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        make_scene(cases[c].nl, cases[c].blinn, 1);
        show(cases[c].key, per_call10(loop_shade(ql_shade), loop_shade(empty_shade), NPTS));
    }
    /* the point light with distance attenuation: c1 = 1, c2 = 0.1, c3 = 0.01 */
    make_scene(1, 0, 1);
    lights[0].c2 = Q(0.1);
    lights[0].c3 = Q(0.01);
    show("shade.1p_phong_att", per_call10(loop_shade(ql_shade), loop_shade(empty_shade), NPTS));
    for (c = 0; c < 4; c++) {
        static const char *keys[4] = { "fast.1p_phong_local", "fast.1p_blinn_local",
                                       "fast.2l_phong_local", "fast.1p_phong_infinite" };
        make_scene(c == 2 ? 2 : 1, c == 1, c != 3);
        if (!ql_shade_prepare(&prep, &scene, &mat)) {
            fw_printf("ql_shade_prepare failed\n");
            fw_exit(1);
        }
        {
            ql_vec3 pos[3] = { { -QL_FIX_ONE, -QL_FIX_ONE, -QL_FIX_ONE },
                               { QL_FIX_ONE, QL_FIX_ONE, QL_FIX_ONE }, { 0, 0, 0 } };
            ql_shade_prepare_triangle(&prep, &tri, pos, pos);
        }
        show(keys[c], per_call10(loop_fast(ql_shade_fast), loop_fast(empty_fast), NPTS));
    }
    make_scene(1, 0, 1);
    for (i = 0; i < NPTS; i++) {
        to_light[i] = ql_vec3_sub(lights[0].position, pts[i]);
        ql__normalize30(to_light[i], &unit30[i], 0);
    }
    show("fn.mul", per_call10(loop_ii(ql_fix_mul), loop_ii(e_ii), NPTS));
    show("fn.div", per_call10(loop_ii(ql_fix_div), loop_ii(e_ii), NPTS));
    show("fn.sqrt", per_call10(loop_i(ql_fix_sqrt), loop_i(e_i), NPTS));
    show("fn.rsqrt", per_call10(loop_i(ql_fix_rsqrt), loop_i(e_i), NPTS));
    show("fn.dot", per_call10(loop_vv(ql_vec3_dot), loop_vv(e_vv), NPTS));
    show("fn.normalize", per_call10(loop_v(ql_vec3_normalize), loop_v(e_v), NPTS));
    show("fn.spec_pow", per_call10(loop_iu(ql_spec_pow), loop_iu(e_iu), NPTS));
    show("fn.normalize30", per_call10(loop_n30(ql__normalize30), loop_n30(e_n30), NPTS));
    show("fn.normalize30_len", per_call10(loop_n30(n30_len), loop_n30(e_n30), NPTS));
    show("fn.dot30", per_call10(loop_d30(ql__dot30), loop_d30(e_d30), NPTS));
    show("fn.pow30_n32", per_call10(loop_iu(pow30_n32), loop_iu(e_iu), NPTS));
    fw_printf("bench_core_fast: done\n");
    fw_exit(0);
}
