/*
 * tests/test_shade.c - ql_shade against the double-precision reference.
 *
 * Random scenes as issue 2 describes them (1-4 lights mixing point and
 * directional, attenuation on or off, both specular models, local and
 * infinite viewer; coordinates in [-50, 50], colours and k's in [0, 1],
 * intensities in [0, 1.5], c1 in [0, 2], c2 in [0, 0.5], c3 in [0, 0.1],
 * shininess 0..255, normals of any length in [0.05, 5]).  The reference
 * (ports/host/ref) evaluates the same Q16 inputs in double.  Each channel
 * is taken to 8 bits (round(255 I)); the bound is |diff| <= 1 for shininess
 * <= 64, <= 2 up to 255, and >= 99% of channels equal.  Cases within 2^-9
 * of a jump of the equation (the N.L > 0 gate, a spot cone's edge, the
 * Blinn L + V = 0 point) or with a light or the viewer closer than 0.01
 * are left out of the maximum and counted.  Spot lights have their own
 * case; near-mirror cases at shininess 255 are measured, not bounded.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qtest.h"
#include <qlight/qlight.h>
#include "ref/ref.h"

#define SEED 0x5AADE0F1E2026ull
#define JUMP_EPS (1.0 / 512.0) /* 2^-9 */
#define NEAR_EPS 0.01
#define MAXL 4

typedef struct {
    ql_scene scene;
    ql_light lights[MAXL];
    ql_material m;
    ql_vec3 point, normal;
} tcase;

static double rnd_unit(qt_rng *r) { return (double)(qt_next(r) >> 11) / 9007199254740992.0; }

/* Uniform Q16 in [lo, hi] (given as reals). */
static ql_fix rq(qt_rng *r, double lo, double hi)
{
    return qt_range(r, ql_ref_q(lo), ql_ref_q(hi));
}

static ql_vec3 rcoord_in(qt_rng *r, double c)
{
    ql_vec3 v;
    v.x = rq(r, -c, c);
    v.y = rq(r, -c, c);
    v.z = rq(r, -c, c);
    return v;
}
static ql_vec3 rcoord(qt_rng *r) { return rcoord_in(r, 50); }

static ql_rgb rcolour(qt_rng *r, double hi)
{
    ql_rgb c;
    c.r = rq(r, 0, hi);
    c.g = rq(r, 0, hi);
    c.b = rq(r, 0, hi);
    return c;
}

static ql_ref_vec3 rdir(qt_rng *r)
{
    ql_ref_vec3 v;
    double l2;
    do {
        v.x = 2 * rnd_unit(r) - 1;
        v.y = 2 * rnd_unit(r) - 1;
        v.z = 2 * rnd_unit(r) - 1;
        l2 = v.x * v.x + v.y * v.y + v.z * v.z;
    } while (l2 > 1 || l2 < 1e-6);
    return ql_ref_vnormalize(v);
}

static ql_ref_vec3 rv(double x, double y, double z)
{
    ql_ref_vec3 v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}

static ql_vec3 qvec(ql_ref_vec3 v, double s)
{
    ql_vec3 q;
    q.x = ql_ref_q(v.x * s);
    q.y = ql_ref_q(v.y * s);
    q.z = ql_ref_q(v.z * s);
    return q;
}

static void gen_material(qt_rng *r, ql_material *m)
{
    memset(m, 0, sizeof *m);
    m->diffuse = rcolour(r, 1);
    m->specular = rcolour(r, 1);
    m->ka = rq(r, 0, 1);
    m->kd = rq(r, 0, 1);
    m->ks = rq(r, 0, 1);
    m->shininess = (unsigned)qt_range(r, 0, 255);
}

/* flags: GEN_SPOT puts spot lights among the point and directional ones;
 * GEN_WIDE draws from the whole domain of light.h's bounds (coordinates
 * in [-100, 100], intensities and c1..c3 in [0, 4]) instead of the issue's
 * test distribution. */
#define GEN_SPOT 1
#define GEN_WIDE 2
#define GEN_ATT 4 /* with GEN_WIDE: attenuation always on, c's log-uniform */

/* 0 (one time in four) or log-uniform in [2^-16, 4]. */
static ql_fix rlogc(qt_rng *r)
{
    if ((qt_u32(r) & 3u) == 0)
        return 0;
    int e = (int)(qt_u32(r) % 18u) - 16;   /* drawn first: gcc's argument order, kept */
    return ql_ref_q(ldexp(1.0 + rnd_unit(r), e));
}

static void gen_case(qt_rng *r, tcase *t, int flags)
{
    const int spot = flags & GEN_SPOT, wide = flags & GEN_WIDE;
    const double C = wide ? 100 : 50;
    unsigned i, n = (unsigned)qt_range(r, 1, MAXL);
    memset(t, 0, sizeof *t);
    gen_material(r, &t->m);
    t->point = rcoord_in(r, C);
    {
        double len = 0.05 + 4.95 * rnd_unit(r);   /* drawn before the direction (as gcc did) */
        t->normal = qvec(rdir(r), len);
    }
    t->scene.ambient = rcolour(r, 1);
    t->scene.lights = t->lights;
    t->scene.light_count = n;
    t->scene.viewer = rcoord_in(r, C);
    t->scene.local_viewer = (int)(qt_u32(r) & 1u);
    t->scene.specular_model = (qt_u32(r) & 1u) ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
    for (i = 0; i < n; i++) {
        ql_light *l = &t->lights[i];
        unsigned kind = qt_u32(r) % (spot ? 4u : 2u);
        l->type = kind == 0 ? QL_LIGHT_POINT : kind == 1 ? QL_LIGHT_DIRECTIONAL : QL_LIGHT_SPOT;
        l->position = rcoord_in(r, C);
        l->intensity = rcolour(r, wide ? 4 : 1.5);
        if (flags & GEN_ATT) {
            if (l->type == QL_LIGHT_DIRECTIONAL)
                l->type = QL_LIGHT_POINT;
            l->c1 = rlogc(r);
            l->c2 = rlogc(r);
            l->c3 = rlogc(r);
        } else if (qt_u32(r) & 1u) {
            l->c1 = rq(r, 0, wide ? 4 : 2);
            l->c2 = rq(r, 0, wide ? 4 : 0.5);
            l->c3 = rq(r, 0, wide ? 4 : 0.1);
        }
        if (l->type == QL_LIGHT_SPOT) {
            /* Aim near the point so that the cone is hit about half the time. */
            ql_ref_vec3 p = ql_ref_vec(t->point), q = ql_ref_vec(l->position), d, j = rdir(r);
            double len, wob = 0.6 * rnd_unit(r);
            d.x = p.x - q.x;
            d.y = p.y - q.y;
            d.z = p.z - q.z;
            len = ql_ref_vlength(d);
            d.x += j.x * wob * len;
            d.y += j.y * wob * len;
            d.z += j.z * wob * len;
            l->spot_direction = qvec(ql_ref_vnormalize(d), 0.05 + 9.95 * rnd_unit(r));
            l->spot_cos_cutoff = rq(r, wide ? -0.5 : 0, 1);
            l->spot_exponent = (unsigned)qt_range(r, 0, 255);
        }
    }
}

static void dump_case(const tcase *t)
{
    unsigned i;
    const ql_material *m = &t->m;
    printf("    material: Od=(%ld,%ld,%ld) Os=(%ld,%ld,%ld) ka=%ld kd=%ld ks=%ld n=%u\n",
           (long)m->diffuse.r, (long)m->diffuse.g, (long)m->diffuse.b, (long)m->specular.r,
           (long)m->specular.g, (long)m->specular.b, (long)m->ka, (long)m->kd, (long)m->ks,
           m->shininess);
    printf("    point=(%ld,%ld,%ld) normal=(%ld,%ld,%ld)\n", (long)t->point.x, (long)t->point.y,
           (long)t->point.z, (long)t->normal.x, (long)t->normal.y, (long)t->normal.z);
    printf("    scene: Ia=(%ld,%ld,%ld) viewer=(%ld,%ld,%ld) local=%d model=%s lights=%u\n",
           (long)t->scene.ambient.r, (long)t->scene.ambient.g, (long)t->scene.ambient.b,
           (long)t->scene.viewer.x, (long)t->scene.viewer.y, (long)t->scene.viewer.z,
           t->scene.local_viewer,
           t->scene.specular_model == QL_SPECULAR_BLINN ? "blinn" : "phong",
           t->scene.light_count);
    for (i = 0; i < t->scene.light_count; i++) {
        const ql_light *l = &t->lights[i];
        printf("    light %u: type=%d pos=(%ld,%ld,%ld) Ip=(%ld,%ld,%ld) c=(%ld,%ld,%ld) "
               "D=(%ld,%ld,%ld) cos=%ld p=%u\n",
               i, (int)l->type, (long)l->position.x, (long)l->position.y, (long)l->position.z,
               (long)l->intensity.r, (long)l->intensity.g, (long)l->intensity.b, (long)l->c1,
               (long)l->c2, (long)l->c3, (long)l->spot_direction.x, (long)l->spot_direction.y,
               (long)l->spot_direction.z, (long)l->spot_cos_cutoff, l->spot_exponent);
    }
}

static int to8_fix(ql_fix v) { return (int)(((int64_t)v * 255 + 32768) >> 16); }

/* ------------------------------------------------------ the accuracy run */

#define NHIST 6

typedef struct {
    unsigned long long scenes, channels, excluded_gate, excluded_cone, excluded_half,
        excluded_near, hist[NHIST], hist_excl[NHIST];
    int max8[2];                /* [0]: shininess <= 64, [1]: <= 255 */
    double maxq16;              /* largest |got - 65536 I| among counted cases */
    unsigned long long worst_i[2];
    unsigned long long out_of_range;
} sstat;

static int bucket(const tcase *t)
{
    unsigned n = t->m.shininess, i;
    for (i = 0; i < t->scene.light_count; i++)
        if (t->lights[i].type == QL_LIGHT_SPOT && t->lights[i].spot_exponent > n)
            n = t->lights[i].spot_exponent;
    return n <= 64 ? 0 : 1;
}

static void run_accuracy(const char *name, int flags, uint64_t count, uint64_t seed)
{
    static const int bound[2] = {1, 2};
    sstat s;
    qt_rng r = {seed};
    tcase t, worst[2], worstq;
    ql_rgb worstq_got = {0, 0, 0};
    ql_ref_rgb worstq_want = {0, 0, 0};
    unsigned long long i;
    unsigned k;
    double eq;

    memset(&s, 0, sizeof s);
    memset(worst, 0, sizeof worst);
    memset(&worstq, 0, sizeof worstq);
    for (i = 0; i < count; i++) {
        ql_rgb got;
        ql_ref_rgb want;
        ql_ref_jumps j;
        int excl, b, d8[3];
        double dq[3];
        gen_case(&r, &t, flags);
        got = ql_shade(&t.scene, &t.m, t.point, t.normal);
        want = ql_ref_shade_q(&t.scene, &t.m, t.point, t.normal);
        j = ql_ref_shade_jumps_q(&t.scene, &t.m, t.point, t.normal);
        s.scenes++;
        if (got.r < 0 || got.r > QL_FIX_ONE || got.g < 0 || got.g > QL_FIX_ONE || got.b < 0 ||
            got.b > QL_FIX_ONE)
            s.out_of_range++;
        d8[0] = abs(to8_fix(got.r) - ql_ref_to8(want.r));
        d8[1] = abs(to8_fix(got.g) - ql_ref_to8(want.g));
        d8[2] = abs(to8_fix(got.b) - ql_ref_to8(want.b));
        dq[0] = fabs((double)got.r - 65536.0 * want.r);
        dq[1] = fabs((double)got.g - 65536.0 * want.g);
        dq[2] = fabs((double)got.b - 65536.0 * want.b);
        excl = 1;
        if (j.near < NEAR_EPS)
            s.excluded_near++;
        else if (j.gate < JUMP_EPS)
            s.excluded_gate++;
        else if (j.cone < JUMP_EPS)
            s.excluded_cone++;
        else if (j.halfway < JUMP_EPS)
            s.excluded_half++;
        else
            excl = 0;
        b = bucket(&t);
        for (k = 0; k < 3; k++) {
            int h = d8[k] < NHIST - 1 ? d8[k] : NHIST - 1;
            if (excl) {
                s.hist_excl[h]++;
                continue;
            }
            s.channels++;
            s.hist[h]++;
            if (dq[k] > s.maxq16) {
                s.maxq16 = dq[k];
                worstq = t;
                worstq_got = got;
                worstq_want = want;
            }
            if (d8[k] > s.max8[b]) {
                s.max8[b] = d8[k];
                s.worst_i[b] = i;
                worst[b] = t;
            }
        }
    }

    printf("%s: %llu scenes (seed 0x%llx), %llu channels counted; excluded scenes: %llu light/"
           "viewer < 0.01, %llu |N.L| < 2^-9, %llu spot cone edge < 2^-9, %llu |L+V| < 2^-9\n",
           name, s.scenes, (unsigned long long)seed, s.channels, s.excluded_near,
           s.excluded_gate, s.excluded_cone, s.excluded_half);
    printf("%s: 8-bit difference histogram (counted):", name);
    for (k = 0; k < NHIST; k++)
        printf(" %s%u:%llu", k == NHIST - 1 ? ">=" : "", k, s.hist[k]);
    printf("\n%s: 8-bit difference histogram (excluded):", name);
    for (k = 0; k < NHIST; k++)
        printf(" %s%u:%llu", k == NHIST - 1 ? ">=" : "", k, s.hist_excl[k]);
    eq = s.channels ? (double)s.hist[0] / (double)s.channels : 0;
    printf("\n%s: shininess <= 64: max 8-bit difference %d (bound %d); shininess <= 255: max %d "
           "(bound %d); equal %.4f%% (bound >= 99%%); largest Q16 difference %.1f LSB\n",
           name, s.max8[0], bound[0], s.max8[1], bound[1], 100.0 * eq, s.maxq16);
    if (s.maxq16 > 8) {
        printf("  largest Q16 difference at: got (%ld,%ld,%ld), reference (%.2f,%.2f,%.2f)\n",
               (long)worstq_got.r, (long)worstq_got.g, (long)worstq_got.b,
               65536.0 * worstq_want.r, 65536.0 * worstq_want.g, 65536.0 * worstq_want.b);
        dump_case(&worstq);
    }
    for (k = 0; k < 2; k++)
        if (s.max8[k] > bound[k]) {
            printf("  worst case of bucket %u (scene #%llu):\n", k, s.worst_i[k]);
            dump_case(&worst[k]);
        }
    QT_CHECK(s.out_of_range == 0, "%llu results outside [0, 1]", s.out_of_range);
    QT_CHECK(s.max8[0] <= bound[0], "shininess <= 64: max 8-bit difference %d > %d", s.max8[0],
             bound[0]);
    QT_CHECK(s.max8[1] <= bound[1], "shininess <= 255: max 8-bit difference %d > %d", s.max8[1],
             bound[1]);
    QT_CHECK(eq >= 0.99, "only %.4f%% of channels equal", 100.0 * eq);
    /* The exclusions must stay the rare exception they are meant to be. */
    QT_CHECK(s.excluded_near + s.excluded_gate + s.excluded_cone + s.excluded_half <=
                 s.scenes / 10,
             "too many excluded scenes");
}

/* ------------------------------------------- near-mirror, shininess 255 */

static void near_mirror(void)
{
    qt_rng r = {SEED ^ 0x77};
    unsigned long long hist[NHIST] = {0}, n = qt_scaled(200000), i;
    int max8 = 0, model;
    double maxq = 0;
    unsigned k;

    qt_case("shade: adversarial near-mirror cases at shininess 255 (measured, not bounded)");
    for (model = 0; model < 4; model++) {
        const int blinn = model & 1, local = model >> 1;
        for (i = 0; i < n / 2; i++) {
            tcase t;
            ql_ref_vec3 N = rdir(&r), L, V, R, perturb = rdir(&r);
            double nl, th;
            ql_rgb got;
            ql_ref_rgb want;
            memset(&t, 0, sizeof t);
            do {
                L = rdir(&r);
                nl = ql_ref_vdot(N, L);
            } while (nl < 0.05);
            R = ql_ref_vreflect(L, N);
            /* V within a small angle of the mirror direction (Phong) or such
             * that H is within it of N (Blinn). */
            th = 0.12 * rnd_unit(&r);
            if (!blinn) {
                V.x = R.x + th * perturb.x;
                V.y = R.y + th * perturb.y;
                V.z = R.z + th * perturb.z;
            } else {
                V.x = R.x + 2 * th * perturb.x;
                V.y = R.y + 2 * th * perturb.y;
                V.z = R.z + 2 * th * perturb.z;
            }
            t.m.specular.r = t.m.specular.g = t.m.specular.b = QL_FIX_ONE;
            t.m.ks = QL_FIX_ONE;
            t.m.shininess = 255;
            t.normal = qvec(N, 0.05 + 4.95 * rnd_unit(&r));
            t.point = rcoord(&r);
            if (local) {
                /* Point light and local eye along L and V from the point. */
                ql_ref_vec3 p0 = ql_ref_vec(t.point);
                double dl = 0.5 + 40 * rnd_unit(&r), dv = 0.5 + 40 * rnd_unit(&r);
                ql_ref_vec3 Vn = ql_ref_vnormalize(V);
                t.lights[0].type = QL_LIGHT_POINT;
                t.lights[0].position = qvec(rv(p0.x + dl * L.x, p0.y + dl * L.y, p0.z + dl * L.z), 1);
                t.scene.local_viewer = 1;
                V = rv(p0.x + dv * Vn.x, p0.y + dv * Vn.y, p0.z + dv * Vn.z);
            } else {
                t.lights[0].type = QL_LIGHT_DIRECTIONAL;
                t.lights[0].position = qvec(L, 1 + 40 * rnd_unit(&r));
            }
            t.lights[0].intensity.r = t.lights[0].intensity.g = t.lights[0].intensity.b =
                QL_FIX_ONE;
            t.scene.lights = t.lights;
            t.scene.light_count = 1;
            t.scene.viewer = local ? qvec(V, 1) : qvec(ql_ref_vnormalize(V), 1 + 40 * rnd_unit(&r));
            t.scene.specular_model = blinn ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
            got = ql_shade(&t.scene, &t.m, t.point, t.normal);
            want = ql_ref_shade_q(&t.scene, &t.m, t.point, t.normal);
            {
                int d = abs(to8_fix(got.r) - ql_ref_to8(want.r));
                double q = fabs((double)got.r - 65536.0 * want.r);
                hist[d < NHIST - 1 ? d : NHIST - 1]++;
                if (d > max8) max8 = d;
                if (q > maxq) maxq = q;
                QT_CHECK(got.r >= 0 && got.r <= QL_FIX_ONE && got.r == got.g && got.g == got.b,
                         "near-mirror result out of range or channels differ");
            }
        }
    }
    printf("near-mirror (n=255, %llu cases: Phong and Blinn, directional light + infinite viewer "
           "and point light + local viewer): max 8-bit difference %d, largest Q16 difference "
           "%.1f LSB (not part of the bound); histogram:",
           2 * n, max8, maxq);
    for (k = 0; k < NHIST; k++)
        printf(" %s%u:%llu", k == NHIST - 1 ? ">=" : "", k, hist[k]);
    printf("\n");
    qt_end();
}

/* ------------------------------------------------------ defined results */

static int same(ql_rgb a, ql_rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

static int32_t rnd_wild(qt_rng *r)
{
    uint32_t u = qt_u32(r);
    int32_t m = (int32_t)((u >> 1) >> (qt_u32(r) % 32u));
    if ((qt_u32(r) & 0xFFu) == 0)
        return (u & 2u) ? INT32_MIN : INT32_MAX;
    return (u & 1u) ? -m : m;
}

static void defined_results(void)
{
    qt_rng r = {SEED ^ 0x99};
    unsigned long long i, n = qt_scaled(100000);
    ql_vec3 zero = {0, 0, 0};

    qt_case("shade: zero normal -> ambient only (= no lights; = Ia ka Od within 1 LSB)");
    for (i = 0; i < n; i++) {
        tcase t;
        ql_scene nolights;
        ql_rgb got, amb;
        ql_ref_rgb want;
        gen_case(&r, &t, GEN_SPOT);
        got = ql_shade(&t.scene, &t.m, t.point, zero);
        nolights = t.scene;
        nolights.light_count = 0;
        amb = ql_shade(&nolights, &t.m, t.point, t.normal);
        want = ql_ref_shade_q(&t.scene, &t.m, t.point, zero);
        if (!QT_CHECK(same(got, amb), "zero normal is not ambient only (case %llu)", i))
            break;
        if (!QT_CHECK(fabs(got.r - 65536.0 * want.r) <= 1 && fabs(got.g - 65536.0 * want.g) <= 1 &&
                          fabs(got.b - 65536.0 * want.b) <= 1,
                      "ambient (%ld,%ld,%ld) vs reference (%.2f,%.2f,%.2f)", (long)got.r,
                      (long)got.g, (long)got.b, 65536.0 * want.r, 65536.0 * want.g,
                      65536.0 * want.b))
            break;
    }
    qt_end();

    qt_case("shade: d == 0 drops a point/spot light; zero direction drops directional/spot");
    for (i = 0; i < n; i++) {
        tcase t, u;
        unsigned k;
        gen_case(&r, &t, GEN_SPOT);
        u = t;
        u.scene.lights = u.lights;
        k = (unsigned)qt_range(&r, 0, (int32_t)t.scene.light_count - 1);
        switch (qt_u32(&r) % 4u) {
        case 0: u.lights[k].type = QL_LIGHT_POINT; u.lights[k].position = t.point; break;
        case 1: u.lights[k].type = QL_LIGHT_SPOT; u.lights[k].position = t.point;
            u.lights[k].spot_direction.x = QL_FIX_ONE; break;
        case 2: u.lights[k].type = QL_LIGHT_DIRECTIONAL; u.lights[k].position = zero; break;
        default: u.lights[k].type = QL_LIGHT_SPOT; u.lights[k].spot_direction = zero;
            u.lights[k].spot_cos_cutoff = -QL_FIX_ONE; break;
        }
        /* Reference without that light. */
        t = u;
        t.scene.lights = t.lights;
        memmove(&t.lights[k], &t.lights[k + 1], (MAXL - 1 - k) * sizeof t.lights[0]);
        t.scene.light_count--;
        if (!QT_CHECK(same(ql_shade(&u.scene, &u.m, u.point, u.normal),
                           ql_shade(&t.scene, &t.m, t.point, t.normal)),
                      "dropped light %u still contributes (case %llu)", k, i))
            break;
    }
    qt_end();

    qt_case("shade: NULL scene/material -> black; NULL lights -> no lights; zero V -> no S");
    {
        tcase t;
        ql_rgb black = {0, 0, 0};
        ql_scene s2;
        ql_material m2;
        for (i = 0; i < 1000; i++) {
            gen_case(&r, &t, GEN_SPOT);
            QT_CHECK(same(ql_shade(NULL, &t.m, t.point, t.normal), black), "NULL scene");
            QT_CHECK(same(ql_shade(&t.scene, NULL, t.point, t.normal), black), "NULL material");
            QT_CHECK(same(ql_shade(NULL, NULL, t.point, t.normal), black), "NULL both");
            s2 = t.scene;
            s2.lights = NULL;
            t.scene.light_count = 0;
            QT_CHECK(same(ql_shade(&s2, &t.m, t.point, t.normal),
                          ql_shade(&t.scene, &t.m, t.point, t.normal)),
                     "NULL lights must act as no lights");
            gen_case(&r, &t, GEN_SPOT);
            m2 = t.m;
            m2.ks = 0;
            s2 = t.scene;
            s2.local_viewer = 0;
            s2.viewer = zero;
            QT_CHECK(same(ql_shade(&s2, &t.m, t.point, t.normal),
                          ql_shade(&s2, &m2, t.point, t.normal)),
                     "zero viewer direction must give S = 0");
            s2.local_viewer = 1;
            s2.viewer = t.point;
            QT_CHECK(same(ql_shade(&s2, &t.m, t.point, t.normal),
                          ql_shade(&s2, &m2, t.point, t.normal)),
                     "local viewer at the point must give S = 0");
        }
    }
    qt_end();

    qt_case("shade: shininess 0 gives S = 0^0 = 1 wherever N.L > 0, even where R.V, N.H <= 0");
    {
        ql_light l;
        ql_scene sc;
        ql_material m;
        ql_rgb got;
        memset(&l, 0, sizeof l);
        memset(&sc, 0, sizeof sc);
        memset(&m, 0, sizeof m);
        l.type = QL_LIGHT_DIRECTIONAL;
        l.position.z = QL_FIX_ONE;
        l.intensity.r = l.intensity.g = l.intensity.b = QL_FIX_ONE;
        sc.lights = &l;
        sc.light_count = 1;
        sc.viewer.z = -QL_FIX_ONE; /* R.V = -1 */
        m.specular.r = m.specular.g = m.specular.b = QL_FIX_ONE;
        m.ks = QL_FIX_HALF;
        got = ql_shade(&sc, &m, zero, l.position);
        QT_CHECK(got.r == QL_FIX_HALF && got.g == QL_FIX_HALF && got.b == QL_FIX_HALF,
                 "Phong, n = 0, R.V = -1: got %ld, want %d", (long)got.r, QL_FIX_HALF);
        {
            /* L = (10, 0, 1)/sqrt 101 (N.L = 0.0995), V = (0, 0, -1): N.H < 0. */
            ql_vec3 nz = {0, 0, QL_FIX_ONE};
            sc.specular_model = QL_SPECULAR_BLINN;
            l.position.x = 10 * QL_FIX_ONE;
            got = ql_shade(&sc, &m, zero, nz);
            QT_CHECK(got.r == QL_FIX_HALF && got.g == QL_FIX_HALF && got.b == QL_FIX_HALF,
                     "Blinn, n = 0, N.H < 0: got %ld, want %d", (long)got.r, QL_FIX_HALF);
            m.shininess = 1;
            got = ql_shade(&sc, &m, zero, nz);
        }
        QT_CHECK(got.r == 0, "Blinn, n = 1, N.H < 0: got %ld, want 0", (long)got.r);
    }
    qt_end();

    qt_case("shade: wild int32 inputs, every channel in [0, 1] (sanitizers watch for UB)");
    for (i = 0; i < n; i++) {
        tcase t;
        unsigned k;
        ql_rgb got;
        memset(&t, 0, sizeof t);
        t.m.diffuse.r = rnd_wild(&r); t.m.diffuse.g = rnd_wild(&r); t.m.diffuse.b = rnd_wild(&r);
        t.m.specular.r = rnd_wild(&r); t.m.specular.g = rnd_wild(&r); t.m.specular.b = rnd_wild(&r);
        t.m.ka = rnd_wild(&r); t.m.kd = rnd_wild(&r); t.m.ks = rnd_wild(&r);
        t.m.shininess = qt_u32(&r);
        t.m.shininess >>= qt_u32(&r) % 32u;
        t.point.x = rnd_wild(&r); t.point.y = rnd_wild(&r); t.point.z = rnd_wild(&r);
        t.normal.x = rnd_wild(&r); t.normal.y = rnd_wild(&r); t.normal.z = rnd_wild(&r);
        t.scene.ambient.r = rnd_wild(&r); t.scene.ambient.g = rnd_wild(&r);
        t.scene.ambient.b = rnd_wild(&r);
        t.scene.viewer.x = rnd_wild(&r); t.scene.viewer.y = rnd_wild(&r);
        t.scene.viewer.z = rnd_wild(&r);
        t.scene.local_viewer = (int)(qt_u32(&r) & 1u);
        t.scene.specular_model = (qt_u32(&r) & 1u) ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
        t.scene.lights = t.lights;
        t.scene.light_count = qt_u32(&r) % (MAXL + 1u);
        for (k = 0; k < MAXL; k++) {
            ql_light *l = &t.lights[k];
            unsigned ty = qt_u32(&r) % 3u;
            l->type = ty == 0 ? QL_LIGHT_POINT : ty == 1 ? QL_LIGHT_DIRECTIONAL : QL_LIGHT_SPOT;
            l->position.x = rnd_wild(&r); l->position.y = rnd_wild(&r);
            l->position.z = rnd_wild(&r);
            l->intensity.r = rnd_wild(&r); l->intensity.g = rnd_wild(&r);
            l->intensity.b = rnd_wild(&r);
            l->c1 = rnd_wild(&r); l->c2 = rnd_wild(&r); l->c3 = rnd_wild(&r);
            l->spot_direction.x = rnd_wild(&r); l->spot_direction.y = rnd_wild(&r);
            l->spot_direction.z = rnd_wild(&r);
            l->spot_cos_cutoff = rnd_wild(&r);
            l->spot_exponent = qt_u32(&r);
            l->spot_exponent >>= qt_u32(&r) % 32u;
        }
        got = ql_shade(&t.scene, &t.m, t.point, t.normal);
        if (!QT_CHECK(got.r >= 0 && got.r <= QL_FIX_ONE && got.g >= 0 && got.g <= QL_FIX_ONE &&
                          got.b >= 0 && got.b <= QL_FIX_ONE,
                      "wild case %llu: (%ld,%ld,%ld) outside [0, 1]", i, (long)got.r,
                      (long)got.g, (long)got.b))
            break;
    }
    qt_end();
}

/* ------------------------------------------ the witness, by hand */

static int near_rgb(ql_ref_rgb c, double r, double g, double b)
{
    return fabs(c.r - r) < 1e-12 && fabs(c.g - g) < 1e-12 && fabs(c.b - b) < 1e-12;
}

/* The reference on scenes small enough to work out on paper. */
static void reference_by_hand(void)
{
    ql_ref_light l;
    ql_ref_scene s;
    ql_ref_material m;
    ql_ref_rgb c;
    const ql_ref_vec3 o = rv(0, 0, 0), up = rv(0, 0, 1);

    qt_case("reference: hand-computed scenes (diffuse, attenuation, Phong, Blinn, spot)");
    memset(&l, 0, sizeof l);
    memset(&s, 0, sizeof s);
    memset(&m, 0, sizeof m);
    s.lights = &l;
    s.light_count = 1;
    l.type = QL_LIGHT_DIRECTIONAL;
    l.position = rv(0, 0, 3);
    l.intensity.r = l.intensity.g = l.intensity.b = 1;
    m.diffuse.r = 0.5;
    m.diffuse.g = 0.25;
    m.diffuse.b = 1;
    m.kd = 1;
    c = ql_ref_shade(&s, &m, o, rv(0, 0, 0.1));
    QT_CHECK(near_rgb(c, 0.5, 0.25, 1), "diffuse: (%g, %g, %g)", c.r, c.g, c.b);
    s.ambient.r = s.ambient.g = s.ambient.b = 0.5;
    m.ka = 0.5;
    c = ql_ref_shade(&s, &m, o, o);
    QT_CHECK(near_rgb(c, 0.125, 0.0625, 0.25), "zero normal, ambient: (%g, %g, %g)", c.r, c.g, c.b);
    s.ambient.r = s.ambient.g = s.ambient.b = 0;

    /* Point light at distance 2, c = (1, 1, 0): f = 1/3. */
    l.type = QL_LIGHT_POINT;
    l.position = rv(0, 0, 2);
    l.c1 = 1;
    l.c2 = 1;
    m.diffuse.r = m.diffuse.g = m.diffuse.b = 1;
    c = ql_ref_shade(&s, &m, o, up);
    QT_CHECK(near_rgb(c, 1.0 / 3, 1.0 / 3, 1.0 / 3), "attenuation 1/3: %g", c.r);
    l.c1 = 0.25; /* den = 0.25 + 2 + 0.25 * 4 = 3.25 */
    l.c2 = 1;
    l.c3 = 0.25;
    c = ql_ref_shade(&s, &m, o, up);
    QT_CHECK(near_rgb(c, 1 / 3.25, 1 / 3.25, 1 / 3.25), "attenuation 1/3.25: %g", c.r);
    l.c1 = 0.1; /* den < 1: f = 1 */
    l.c2 = 0.1;
    l.c3 = 0;
    c = ql_ref_shade(&s, &m, o, up);
    QT_CHECK(near_rgb(c, 1, 1, 1), "attenuation capped at 1: %g", c.r);
    l.c1 = l.c2 = l.c3 = 0;

    /* Phong: L = (0, .6, .8), N = z.  V = z: R = (0, -.6, .8), R.V = .8. */
    l.type = QL_LIGHT_DIRECTIONAL;
    l.position = rv(0, 0.6, 0.8);
    l.intensity.r = l.intensity.g = l.intensity.b = 0.5;
    m.kd = 0;
    m.ks = 1;
    m.specular.r = m.specular.g = m.specular.b = 1;
    m.shininess = 2;
    s.viewer = rv(0, 0, 7);
    c = ql_ref_shade(&s, &m, o, up);
    QT_CHECK(near_rgb(c, 0.32, 0.32, 0.32), "Phong 0.5 * 0.8^2: %g", c.r);
    s.local_viewer = 1;
    s.viewer = rv(0, -6, 8); /* the mirror direction: S = 1 */
    c = ql_ref_shade(&s, &m, o, up);
    QT_CHECK(near_rgb(c, 0.5, 0.5, 0.5), "Phong at the mirror: %g", c.r);
    s.local_viewer = 0;
    /* Blinn: H = (0, .6, 1.8)/|.|, N.H^2 = 3.24 / 3.6 = 0.9. */
    s.specular_model = QL_SPECULAR_BLINN;
    s.viewer = rv(0, 0, 1);
    c = ql_ref_shade(&s, &m, o, up);
    QT_CHECK(near_rgb(c, 0.45, 0.45, 0.45), "Blinn 0.5 * 0.9: %g", c.r);
    s.viewer = rv(0, -0.6, -0.8); /* L + V = 0: S = 0 */
    c = ql_ref_shade(&s, &m, o, up);
    QT_CHECK(near_rgb(c, 0, 0, 0), "Blinn L + V = 0: %g", c.r);
    s.specular_model = QL_SPECULAR_PHONG;
    l.position = rv(0, 0.6, -0.8); /* N.L < 0: no S even with n = 0 */
    m.shininess = 0;
    s.viewer = rv(0, 0, 1);
    c = ql_ref_shade(&s, &m, o, up);
    QT_CHECK(near_rgb(c, 0, 0, 0), "N.L < 0 gates S: %g", c.r);

    /* Spot at (0, 0, 2) pointing down, point (1, 0, 0): -L.D = 2/sqrt 5. */
    l.type = QL_LIGHT_SPOT;
    l.position = rv(0, 0, 2);
    l.spot_direction = rv(0, 0, -5);
    l.spot_exponent = 2;
    l.intensity.r = l.intensity.g = l.intensity.b = 1;
    m.ks = 0;
    m.kd = 1;
    l.spot_cos_cutoff = 0.85;
    c = ql_ref_shade(&s, &m, rv(1, 0, 0), up);
    QT_CHECK(near_rgb(c, 0.8 * 2 / sqrt(5.0), 0.8 * 2 / sqrt(5.0), 0.8 * 2 / sqrt(5.0)),
             "spot inside: %g", c.r);
    l.spot_cos_cutoff = 0.9;
    c = ql_ref_shade(&s, &m, rv(1, 0, 0), up);
    QT_CHECK(near_rgb(c, 0, 0, 0), "spot outside: %g", c.r);
    {
        ql_ref_jumps j = ql_ref_shade_jumps(&s, &m, rv(1, 0, 0), up);
        QT_CHECK(fabs(j.cone - (0.9 - 2 / sqrt(5.0))) < 1e-12 &&
                     fabs(j.gate - 2 / sqrt(5.0)) < 1e-12 && fabs(j.near - sqrt(5.0)) < 1e-12,
                 "jumps: cone %g gate %g near %g", j.cone, j.gate, j.near);
    }
    qt_end();
}

int main(void)
{
    uint64_t n = qt_scaled(1000000);
    printf("test_shade: seed 0x%llx, QL_TEST_SCALE=%s\n", (unsigned long long)SEED,
           getenv("QL_TEST_SCALE") ? getenv("QL_TEST_SCALE") : "1");

    reference_by_hand();

    qt_case("shade: random scenes (point + directional) vs double reference, 8-bit bounds");
    run_accuracy("shade", 0, n, SEED);
    qt_end();

    qt_case("shade: random scenes with spot lights (Warn) vs double reference, 8-bit bounds");
    run_accuracy("spot", GEN_SPOT, qt_scaled(300000), SEED ^ 0x5907);
    qt_end();

    qt_case("shade: whole bound domain of light.h (|c| <= 100, Ip and c's in [0, 4]), with spots");
    run_accuracy("wide", GEN_SPOT | GEN_WIDE, qt_scaled(300000), SEED ^ 0x31DE);
    qt_end();

    qt_case("shade: attenuation over the whole domain (d up to 346, c's log-uniform in "
            "[2^-16, 4] or 0)");
    run_accuracy("attenuation", GEN_SPOT | GEN_WIDE | GEN_ATT, qt_scaled(300000), SEED ^ 0xA77);
    qt_end();

    near_mirror();
    defined_results();
    return qt_summary();
}
