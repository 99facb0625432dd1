/*
 * tests/test_shade_fast.c - ql_shade_prepare / ql_shade_fast against
 * ql_shade (itself within 1 level of the double reference, test_shade.c)
 * at points inside small random triangles, the way a Phong span uses them.
 */
#include <math.h>
#include "qtest.h"
#include <qlight/qlight.h>

static ql_fix fx(double v) { return (ql_fix)lrint(v * 65536.0); }
static double uni(qt_rng *r, double lo, double hi) { return lo + (hi - lo) * (double)qt_u32(r) / 4294967296.0; }
static int to8(ql_fix c) { return (int)((255 * (int64_t)c + 32768) >> 16); }

/* The equation jumps where N.L crosses 0 (S counts only where N.L > 0):
 * points within 2^-9 of that for any light are counted apart, as in
 * test_shade.c. */
static int near_gate(const ql_scene *sc, ql_vec3 p, ql_vec3 n)
{
    double nx = n.x, ny = n.y, nz = n.z, nn = sqrt(nx * nx + ny * ny + nz * nz);
    for (unsigned i = 0; i < sc->light_count; i++) {
        const ql_light *l = &sc->lights[i];
        double lx = l->position.x, ly = l->position.y, lz = l->position.z;
        if (l->type == QL_LIGHT_POINT) { lx -= p.x; ly -= p.y; lz -= p.z; }
        double ll = sqrt(lx * lx + ly * ly + lz * lz);
        if (fabs((nx * lx + ny * ly + nz * lz) / (nn * ll)) < 1.0 / 512)
            return 1;
    }
    return 0;
}

typedef struct { ql_light lights[QL_PREP_MAX_LIGHTS]; ql_scene sc; ql_material m; } world;

static void random_world(qt_rng *r, world *w, unsigned max_n)
{
    *w = (world){0};
    unsigned nl = 1 + qt_u32(r) % QL_PREP_MAX_LIGHTS;
    for (unsigned i = 0; i < nl; i++) {
        ql_light *l = &w->lights[i];
        l->type = (qt_u32(r) & 1) ? QL_LIGHT_POINT : QL_LIGHT_DIRECTIONAL;
        double a = uni(r, 0, 6.283), b = uni(r, -1.2, 1.2), d = uni(r, 2, 10);
        l->position = (ql_vec3){ fx(d * cos(a) * cos(b)), fx(d * sin(b)), fx(d * sin(a) * cos(b)) };
        l->intensity.r = fx(uni(r, 0, 1.5));
        l->intensity.g = fx(uni(r, 0, 1.5));
        l->intensity.b = fx(uni(r, 0, 1.5));
        l->c1 = (qt_u32(r) & 1) ? fx(uni(r, 0, 2)) : 0;
    }
    w->sc.lights = w->lights;
    w->sc.light_count = nl;
    w->sc.ambient.r = fx(uni(r, 0, 0.3));
    w->sc.ambient.g = fx(uni(r, 0, 0.3));
    w->sc.ambient.b = fx(uni(r, 0, 0.3));
    w->sc.local_viewer = (int)(qt_u32(r) & 1);
    double a = uni(r, 0, 6.283), d = uni(r, 3, 10);
    w->sc.viewer.x = fx(d * cos(a));
    w->sc.viewer.y = fx(uni(r, -2, 2));
    w->sc.viewer.z = fx(d * sin(a));
    w->sc.specular_model = (qt_u32(r) & 1) ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
    w->m.diffuse.r = fx(uni(r, 0, 1));
    w->m.diffuse.g = fx(uni(r, 0, 1));
    w->m.diffuse.b = fx(uni(r, 0, 1));
    w->m.specular.r = fx(uni(r, 0, 1));
    w->m.specular.g = fx(uni(r, 0, 1));
    w->m.specular.b = fx(uni(r, 0, 1));
    w->m.ka = fx(uni(r, 0, 1));
    w->m.kd = fx(uni(r, 0, 1));
    w->m.ks = fx(uni(r, 0, 1));
    w->m.shininess = qt_u32(r) % (max_n + 1);
}

int main(void)
{
    qt_rng rng = { 0x5fa57ull };
    printf("test_shade_fast: seed 0x5fa57\n");

    qt_case("shade_fast: points in random triangles vs ql_shade, 8-bit bounds");
    uint64_t hist[5] = { 0 }, total = 0, worlds = qt_scaled(20000), pts = 50, gated = 0;
    int worst = 0;
    unsigned worst_n = 0;
    for (uint64_t wi = 0; wi < worlds; wi++) {
        world w;
        random_world(&rng, &w, QL_PREP_MAX_SHININESS);
        ql_shade_prep prep;
        if (!QT_CHECK(ql_shade_prepare(&prep, &w.sc, &w.m), "prepare refused an in-domain world %u", (unsigned)wi))
            continue;
        /* A small triangle near the origin, normals near its face normal. */
        double c[3] = { uni(&rng, -1, 1), uni(&rng, -1, 1), uni(&rng, -1, 1) };
        double s = uni(&rng, 0.02, 0.3);
        ql_vec3 P[3], N[3];
        double base[3];
        base[0] = uni(&rng, -1, 1);
        base[1] = uni(&rng, -1, 1);
        base[2] = uni(&rng, -1, 1);
        double bl = sqrt(base[0] * base[0] + base[1] * base[1] + base[2] * base[2]) + 1e-9;
        for (int k = 0; k < 3; k++) {
            P[k].x = fx(c[0] + s * uni(&rng, -1, 1));
            P[k].y = fx(c[1] + s * uni(&rng, -1, 1));
            P[k].z = fx(c[2] + s * uni(&rng, -1, 1));
            double len = uni(&rng, 0.8, 1.25);
            double nx = base[0] / bl + uni(&rng, -0.1, 0.1), ny = base[1] / bl + uni(&rng, -0.1, 0.1), nz = base[2] / bl + uni(&rng, -0.1, 0.1);
            double nn = sqrt(nx * nx + ny * ny + nz * nz);
            N[k] = (ql_vec3){ fx(len * nx / nn), fx(len * ny / nn), fx(len * nz / nn) };
        }
        ql_shade_tri tri;
        ql_shade_prepare_triangle(&prep, &tri, P, N);
        for (uint64_t pi = 0; pi < pts; pi++) {
            double b0 = uni(&rng, 0, 1), b1 = uni(&rng, 0, 1);
            if (b0 + b1 > 1) { b0 = 1 - b0; b1 = 1 - b1; }
            double b2 = 1 - b0 - b1;
            ql_vec3 p = { (ql_fix)lrint(b0 * P[0].x + b1 * P[1].x + b2 * P[2].x), (ql_fix)lrint(b0 * P[0].y + b1 * P[1].y + b2 * P[2].y), (ql_fix)lrint(b0 * P[0].z + b1 * P[1].z + b2 * P[2].z) };
            ql_vec3 n = { (ql_fix)lrint(b0 * N[0].x + b1 * N[1].x + b2 * N[2].x), (ql_fix)lrint(b0 * N[0].y + b1 * N[1].y + b2 * N[2].y), (ql_fix)lrint(b0 * N[0].z + b1 * N[1].z + b2 * N[2].z) };
            if (near_gate(&w.sc, p, n)) {
                gated++;
                continue;
            }
            ql_rgb a = ql_shade(&w.sc, &w.m, p, n), f = ql_shade_fast(&prep, &tri, p, n);
            int d[3] = { abs(to8(a.r) - to8(f.r)), abs(to8(a.g) - to8(f.g)), abs(to8(a.b) - to8(f.b)) };
            for (int k = 0; k < 3; k++) {
                hist[d[k] > 4 ? 4 : d[k]]++;
                total++;
                if (d[k] > worst) { worst = d[k]; worst_n = w.m.shininess; }
            }
        }
    }
    double within1 = 100.0 * (double)(hist[0] + hist[1]) / (double)total;
    printf("shade_fast: %llu points within 2^-9 of the N.L gate left out\n", (unsigned long long)gated);
    printf("shade_fast: %llu channels; 8-bit difference to ql_shade: 0:%llu 1:%llu 2:%llu 3:%llu >=4:%llu\n",
           (unsigned long long)total, (unsigned long long)hist[0], (unsigned long long)hist[1],
           (unsigned long long)hist[2], (unsigned long long)hist[3], (unsigned long long)hist[4]);
    printf("shade_fast: max difference %d (bound 3) at shininess %u; within 1 level %.4f%% (bound >= 99.9%%); equal %.3f%%\n",
           worst, worst_n, within1, 100.0 * (double)hist[0] / (double)total);
    QT_CHECK(worst <= 3, "max 8-bit difference %d > 3", worst);
    QT_CHECK(within1 >= 99.9, "within 1 level %.4f%% < 99.9%%", within1);
    qt_end();

    qt_case("shade_fast: prepare refuses what the fast path does not serve");
    {
        world w;
        random_world(&rng, &w, 32);
        ql_shade_prep prep;
        w.lights[0].c2 = QL_FIX_ONE / 8;
        QT_CHECK(!ql_shade_prepare(&prep, &w.sc, &w.m) && !prep.usable, "distance attenuation accepted");
        w.lights[0].c2 = 0;
        w.lights[0].type = QL_LIGHT_SPOT;
        QT_CHECK(!ql_shade_prepare(&prep, &w.sc, &w.m), "spot light accepted");
        w.lights[0].type = QL_LIGHT_POINT;
        w.m.shininess = QL_PREP_MAX_SHININESS + 1;
        QT_CHECK(!ql_shade_prepare(&prep, &w.sc, &w.m), "shininess above the table's range accepted");
        w.m.shininess = 8;
        w.m.kd = -1;
        QT_CHECK(!ql_shade_prepare(&prep, &w.sc, &w.m), "negative kd accepted");
        QT_CHECK(!ql_shade_prepare(&prep, NULL, &w.m) && !ql_shade_prepare(NULL, &w.sc, &w.m), "NULL accepted");
        ql_rgb c = ql_shade_fast(&prep, NULL, (ql_vec3){0, 0, 0}, (ql_vec3){0, 0, QL_FIX_ONE});
        QT_CHECK(c.r == 0 && c.g == 0 && c.b == 0, "unusable prep did not give black");
    }
    qt_end();

    qt_case("shade_fast: mismatched triangle scaling and wild inputs stay in [0, 1]");
    {
        uint64_t n = qt_scaled(200000);
        int bad = 0;
        for (uint64_t i = 0; i < n; i++) {
            world w;
            random_world(&rng, &w, QL_PREP_MAX_SHININESS);
            ql_shade_prep prep;
            if (!ql_shade_prepare(&prep, &w.sc, &w.m))
                continue;
            ql_shade_tri tri;
            for (unsigned k = 0; k < sizeof tri.sh_l; k++) tri.sh_l[k] = (int8_t)(qt_u32(&rng) % 256);
            tri.sh_n = (int8_t)(qt_u32(&rng) % 256);
            tri.sh_v = (int8_t)(qt_u32(&rng) % 256);
            ql_vec3 p, nrm;
            p.x = (ql_fix)qt_u32(&rng);
            p.y = (ql_fix)qt_u32(&rng);
            p.z = (ql_fix)qt_u32(&rng);
            nrm.x = (ql_fix)qt_u32(&rng);
            nrm.y = (ql_fix)qt_u32(&rng);
            nrm.z = (ql_fix)qt_u32(&rng);
            ql_rgb c = ql_shade_fast(&prep, (i & 1) ? &tri : NULL, p, nrm);
            if (c.r < 0 || c.r > QL_FIX_ONE || c.g < 0 || c.g > QL_FIX_ONE || c.b < 0 || c.b > QL_FIX_ONE)
                bad++;
        }
        QT_CHECK(bad == 0, "%d results outside [0, 1]", bad);
    }
    qt_end();
    return qt_summary();
}
