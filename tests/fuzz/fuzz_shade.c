/*
 * tests/fuzz/fuzz_shade.c - ql_shade on arbitrary scenes, materials,
 * lights (point, directional, spot and unknown types), points and normals:
 * every field any int32 (or any unsigned / enum bit pattern).
 *
 * Invariants (light.h):
 *   no undefined behaviour (UBSan aborts), every channel in [0, QL_FIX_ONE];
 *   NULL scene or material gives black; NULL lights is taken as no lights;
 *   a zero normal gives the ambient term only (= the scene without lights);
 *   a light that is dropped (point/spot light at the point, directional with
 *     a zero position, spot with a zero direction, unknown type) contributes
 *     nothing: removing it from the array changes no bit of the result;
 *   the spot fields are ignored by point and directional lights;
 *   negative c's count as 0;
 *   n and p above QL_SHININESS_MAX behave as QL_SHININESS_MAX.
 */
#include <qlight/qlight.h>
#include "fz.h"

#define MAXL 4

static ql_rgb fz_rgb(fz_in *in)
{
    ql_rgb c;
    c.r = fz_i32(in);
    c.g = fz_i32(in);
    c.b = fz_i32(in);
    return c;
}

static int same(ql_rgb a, ql_rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

static void check_range(ql_rgb c, const char *what)
{
    FZ_CHECK(c.r >= 0 && c.r <= QL_FIX_ONE && c.g >= 0 && c.g <= QL_FIX_ONE && c.b >= 0 &&
                 c.b <= QL_FIX_ONE,
             "%s: channel outside [0, 1]: (%d, %d, %d)", what, c.r, c.g, c.b);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in = { data, size };
    ql_light lights[MAXL];
    memset(lights, 0, sizeof lights);
    ql_scene sc;
    memset(&sc, 0, sizeof sc);
    ql_material m;
    memset(&m, 0, sizeof m);

    uint8_t flags = fz_u8(&in);
    unsigned count = (flags & 7u) % (MAXL + 1);
    sc.ambient = fz_rgb(&in);
    sc.viewer = fz_vec3(&in, 1, 0);
    sc.local_viewer = (flags & 8u) ? (int)fz_i32(&in) : 0;
    sc.specular_model = (flags & 16u) ? QL_SPECULAR_BLINN : QL_SPECULAR_PHONG;
    if (flags & 32u)
        sc.specular_model = (ql_specular_model)fz_u32raw(&in); /* any bit pattern */
    m.diffuse = fz_rgb(&in);
    m.specular = fz_rgb(&in);
    m.ka = fz_i32(&in);
    m.kd = fz_i32(&in);
    m.ks = fz_i32(&in);
    m.shininess = (flags & 64u) ? fz_u32raw(&in) : fz_u8(&in);
    ql_vec3 point = fz_vec3(&in, 1, 0), normal = fz_vec3(&in, 1, 0);
    for (unsigned i = 0; i < count; i++) {
        ql_light *l = &lights[i];
        uint8_t t = fz_u8(&in);
        l->type = (ql_light_type)(t % 4u); /* 3: an unknown type */
        if (t & 0x80u)
            l->type = (ql_light_type)fz_u32raw(&in);
        l->position = fz_vec3(&in, 1, 0);
        l->intensity = fz_rgb(&in);
        if (t & 4u) {
            l->c1 = fz_i32(&in);
            l->c2 = fz_i32(&in);
            l->c3 = fz_i32(&in);
        }
        l->spot_direction = fz_vec3(&in, 1, 0);
        l->spot_cos_cutoff = fz_i32(&in);
        l->spot_exponent = (t & 8u) ? fz_u32raw(&in) : fz_u8(&in);
        /* Light positions at the point, to reach the d == 0 path. */
        if ((t & 0x30u) == 0x30u)
            l->position = point;
    }
    sc.lights = lights;
    sc.light_count = count;

    ql_rgb c = ql_shade(&sc, &m, point, normal);
    check_range(c, "shade");
    FZ_CHECK(same(c, ql_shade(&sc, &m, point, normal)), "shade is not deterministic");

    /* NULL scene or material: black. */
    ql_rgb z = ql_shade(NULL, &m, point, normal);
    FZ_CHECK(z.r == 0 && z.g == 0 && z.b == 0, "NULL scene not black");
    z = ql_shade(&sc, NULL, point, normal);
    FZ_CHECK(z.r == 0 && z.g == 0 && z.b == 0, "NULL material not black");

    /* The ambient term alone: no lights, NULL lights, zero normal. */
    ql_scene amb = sc;
    amb.light_count = 0;
    ql_rgb a0 = ql_shade(&amb, &m, point, normal);
    check_range(a0, "no lights");
    amb.lights = NULL;
    amb.light_count = count + (flags >> 7) * 1000u;
    FZ_CHECK(same(a0, ql_shade(&amb, &m, point, normal)), "NULL lights differs from no lights");
    ql_vec3 zero = { 0, 0, 0 };
    FZ_CHECK(same(a0, ql_shade(&sc, &m, point, zero)), "zero normal is not the ambient term only");

    /* Shininess above the maximum behaves as the maximum. */
    if (m.shininess > QL_SHININESS_MAX) {
        ql_material m2 = m;
        m2.shininess = QL_SHININESS_MAX;
        FZ_CHECK(same(c, ql_shade(&sc, &m2, point, normal)), "shininess %u != max", m.shininess);
    }

    for (unsigned i = 0; i < count; i++) {
        ql_light *l = &lights[i];
        ql_light saved = *l;
        int dropped = 0;
        if (l->type == QL_LIGHT_DIRECTIONAL)
            dropped = l->position.x == 0 && l->position.y == 0 && l->position.z == 0;
        else if (l->type == QL_LIGHT_POINT || l->type == QL_LIGHT_SPOT)
            dropped = l->position.x == point.x && l->position.y == point.y &&
                      l->position.z == point.z;
        else
            dropped = 1; /* unknown type */
        if (l->type == QL_LIGHT_SPOT && l->spot_direction.x == 0 && l->spot_direction.y == 0 &&
            l->spot_direction.z == 0)
            dropped = 1;
        if (dropped) {
            /* Remove light i: the others in the same order. */
            ql_light rest[MAXL];
            unsigned k = 0;
            for (unsigned j = 0; j < count; j++)
                if (j != i)
                    rest[k++] = lights[j];
            ql_scene s2 = sc;
            s2.lights = rest;
            s2.light_count = k;
            FZ_CHECK(same(c, ql_shade(&s2, &m, point, normal)), "dropped light %u contributes", i);
        }
        if (l->type == QL_LIGHT_POINT || l->type == QL_LIGHT_DIRECTIONAL) {
            /* Spot fields ignored. */
            l->spot_direction.x ^= 0x5A5A5;
            l->spot_cos_cutoff = ~l->spot_cos_cutoff;
            l->spot_exponent += 77u;
            FZ_CHECK(same(c, ql_shade(&sc, &m, point, normal)), "spot fields change light %u", i);
            *l = saved;
        }
        if (l->type != QL_LIGHT_DIRECTIONAL) {
            /* Negative c's count as 0. */
            int changed = 0;
            if (l->c1 < 0) { l->c1 = 0; changed = 1; }
            if (l->c2 < 0) { l->c2 = 0; changed = 1; }
            if (l->c3 < 0) { l->c3 = 0; changed = 1; }
            if (changed)
                FZ_CHECK(same(c, ql_shade(&sc, &m, point, normal)), "negative c of light %u counts", i);
            *l = saved;
        }
        if (l->type == QL_LIGHT_SPOT && l->spot_exponent > QL_SHININESS_MAX) {
            l->spot_exponent = QL_SHININESS_MAX;
            FZ_CHECK(same(c, ql_shade(&sc, &m, point, normal)), "spot exponent above max differs");
            *l = saved;
        }
    }
    return 0;
}
