/*
 * tests/fuzz/fuzz_shade_fast.c - prepared shading (light.h:
 * ql_shade_prepare, ql_shade_prepare_triangle, ql_shade_fast) on arbitrary
 * scenes, materials, triangles and points inside them (any int32 values,
 * and the usable domain: up to QL_PREP_MAX_LIGHTS point/directional lights,
 * c2 = c3 = 0, shininess <= QL_PREP_MAX_SHININESS).
 * Invariants: no undefined behaviour; each channel in [0, QL_FIX_ONE]; an
 * unusable prep (or NULL arguments to prepare) gives false and black; the
 * result is a function of its inputs (repeatable).
 */
#include <qlight/qlight.h>
#include "fz.h"

static ql_fix fz_unit(fz_in *in, int wide) { return wide ? fz_i32(in) : fz_u16(in) + (fz_u8(in) == 255); }

static int in01(ql_rgb c)
{
    return c.r >= 0 && c.r <= QL_FIX_ONE && c.g >= 0 && c.g <= QL_FIX_ONE && c.b >= 0 && c.b <= QL_FIX_ONE;
}

/* sum of w_i v_i / 256 with w summing to 256, exact in 64 bits */
static ql_vec3 mix(const ql_vec3 v[3], const uint32_t w[3])
{
    ql_vec3 r;
    r.x = (ql_fix)(((int64_t)v[0].x * w[0] + (int64_t)v[1].x * w[1] + (int64_t)v[2].x * w[2]) / 256);
    r.y = (ql_fix)(((int64_t)v[0].y * w[0] + (int64_t)v[1].y * w[1] + (int64_t)v[2].y * w[2]) / 256);
    r.z = (ql_fix)(((int64_t)v[0].z * w[0] + (int64_t)v[1].z * w[1] + (int64_t)v[2].z * w[2]) / 256);
    return r;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in = { data, size };
    uint8_t h = fz_u8(&in);
    int wide = (h & 1u) != 0;
    ql_light lt[QL_PREP_MAX_LIGHTS + 1];
    memset(lt, 0, sizeof lt);
    ql_scene sc;
    memset(&sc, 0, sizeof sc);
    ql_material m;
    memset(&m, 0, sizeof m);
    sc.light_count = (h >> 1) % (QL_PREP_MAX_LIGHTS + 2);
    sc.lights = lt;
    sc.local_viewer = (h & 0x10u) != 0;
    sc.specular_model = (h & 0x20u) ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
    sc.viewer = fz_vec3(&in, wide, 256);
    sc.ambient.r = fz_unit(&in, wide);
    sc.ambient.g = fz_unit(&in, wide);
    sc.ambient.b = fz_unit(&in, wide);
    m.diffuse.r = fz_unit(&in, wide);
    m.diffuse.g = fz_unit(&in, wide);
    m.diffuse.b = fz_unit(&in, wide);
    m.specular.r = fz_unit(&in, wide);
    m.specular.g = fz_unit(&in, wide);
    m.specular.b = fz_unit(&in, wide);
    m.ka = fz_unit(&in, wide);
    m.kd = fz_unit(&in, wide);
    m.ks = fz_unit(&in, wide);
    m.shininess = (h & 0x40u) ? fz_u32raw(&in) : fz_u8(&in) % (QL_PREP_MAX_SHININESS + 1);
    for (unsigned i = 0; i < sc.light_count; i++) {
        uint8_t t = fz_u8(&in);
        lt[i].type = (ql_light_type)(t & 1u);
        if (t & 0x80u)
            lt[i].type = (ql_light_type)fz_u32raw(&in);
        lt[i].position = fz_vec3(&in, wide || (t & 2u), 256);
        lt[i].intensity.r = wide ? fz_i32(&in) : fz_unit(&in, 0) * ((t & 4u) ? 4 : 1);
        lt[i].intensity.g = fz_unit(&in, wide);
        lt[i].intensity.b = fz_unit(&in, wide);
        lt[i].c1 = (t & 8u) ? fz_i32(&in) : fz_u16(&in) * 2;
        if (t & 0x10u) {
            lt[i].c2 = fz_i32(&in);
            lt[i].c3 = fz_i32(&in);
        }
    }

    static ql_shade_prep p; /* large: static */
    bool ok = ql_shade_prepare(&p, &sc, &m);
    FZ_CHECK(ok == p.usable, "prepare returned %d, usable %d", ok, p.usable);
    FZ_CHECK(!ql_shade_prepare(&p, NULL, &m) && !p.usable, "NULL scene prepared");
    FZ_CHECK(!ql_shade_prepare(&p, &sc, NULL) && !p.usable, "NULL material prepared");
    FZ_CHECK(!ql_shade_prepare(NULL, &sc, &m), "NULL prep prepared");
    bool ok2 = ql_shade_prepare(&p, &sc, &m);
    FZ_CHECK(ok == ok2, "prepare not repeatable");

    ql_vec3 pos[3], nrm[3];
    int twide = (h & 0x80u) != 0;
    for (int k = 0; k < 3; k++) {
        pos[k] = fz_vec3(&in, twide, 256);
        nrm[k] = fz_vec3(&in, twide, 256);
    }
    ql_shade_tri t;
    memset(&t, 0, sizeof t);
    ql_shade_prepare_triangle(&p, &t, pos, nrm);
    int points = 0;
    do {
        uint32_t w[3];
        w[0] = fz_u8(&in);
        w[1] = fz_u8(&in) % (257u - w[0]);
        w[2] = 256u - w[0] - w[1];
        ql_vec3 pt = mix(pos, w), n = mix(nrm, w);
        ql_rgb c = ql_shade_fast(&p, &t, pt, n);
        FZ_CHECK(in01(c), "shade_fast: (%d, %d, %d) outside [0, 1]", c.r, c.g, c.b);
        ql_rgb c2 = ql_shade_fast(&p, NULL, pt, n);
        FZ_CHECK(in01(c2), "shade_fast (no triangle): (%d, %d, %d) outside [0, 1]", c2.r, c2.g, c2.b);
        if (!p.usable)
            FZ_CHECK(c.r == 0 && c.g == 0 && c.b == 0 && c2.r == 0 && c2.g == 0 && c2.b == 0,
                     "unusable prep not black");
        ql_rgb c3 = ql_shade_fast(&p, &t, pt, n);
        FZ_CHECK(c3.r == c.r && c3.g == c.g && c3.b == c.b, "shade_fast not repeatable");
    } while (fz_more(&in) && ++points < 16);
    return 0;
}
