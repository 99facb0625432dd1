/*
 * qlight/light.h - the lighting equation.
 *
 * Per colour channel:
 *   I = Ia ka Od + sum over lights of f_att Ip [kd Od max(0, N.L) + ks Os S]
 * clamped to [0, QL_FIX_ONE], with
 *   N = normalize(normal); a zero normal gives the ambient term only;
 *   point and spot light: L = normalize(position - point),
 *     d = |position - point|, d == 0 drops the light;
 *   directional light: L = normalize(position), f_att = 1 (a zero position
 *     drops the light);
 *   f_att = min(1, 1 / (c1 + c2 d + c3 d^2)); c1 = c2 = c3 = 0 means 1;
 *     negative c's count as 0;
 *   spot light: f_att is further scaled by (-L.D)^spot_exponent where
 *     -L.D >= spot_cos_cutoff and by 0 outside the cone (Warn's model),
 *     D = normalize(spot_direction); a zero spot_direction gives no light;
 *   V = normalize(viewer - point) with local_viewer, else normalize(viewer);
 *   Phong: S = max(0, R.V)^n, R = 2 (N.L) N - L;
 *   Blinn: S = max(0, N.H)^n, H = normalize(L + V), S = 0 where L + V = 0;
 *   S counts only where N.L > 0; a zero V gives S = 0.
 * Powers go through ql_spec_pow (n, p clamped to QL_SHININESS_MAX).
 *
 * Domain of the stated error bounds: coordinates |c| <= 100, colours and
 * k's in [0, 1], intensities in [0, 4], c1..c3 in [0, 4], shininess 0..255.
 * Outside it every result is still defined: intermediate products and
 * sums saturate and each channel is clamped to [0, 1] (position - point
 * and viewer - point are formed exactly, for any coordinates).  NULL scene
 * or material gives black; NULL lights is taken as no lights.
 *
 * ABI: these structs may grow at the end in minor versions.  Initialise
 * them with = {0} (or memset) and set the fields you use, so new fields
 * start at their neutral zero.
 */
#ifndef QLIGHT_LIGHT_H
#define QLIGHT_LIGHT_H

#include <qlight/vec.h>
#include <qlight/pow.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct { ql_fix r, g, b; } ql_rgb;

typedef struct {
    ql_rgb   diffuse;      /* O_d */
    ql_rgb   specular;     /* O_s */
    ql_fix   ka, kd, ks;
    unsigned shininess;    /* n */
} ql_material;

typedef enum {
    QL_LIGHT_POINT,
    QL_LIGHT_DIRECTIONAL,
    QL_LIGHT_SPOT
} ql_light_type;

typedef struct {
    ql_light_type type;
    ql_vec3 position;      /* point, spot: position; directional: direction towards the light (any length) */
    ql_rgb  intensity;     /* I_p, may exceed 1 */
    ql_fix  c1, c2, c3;    /* attenuation; all zero means none */
    /* Spot lights only (ignored by the other types): */
    ql_vec3  spot_direction;   /* axis of the cone, from the light outwards (any length) */
    ql_fix   spot_cos_cutoff;  /* cosine of the cone's half-angle */
    unsigned spot_exponent;    /* p in (-L.D)^p */
} ql_light;

typedef enum { QL_SPECULAR_PHONG, QL_SPECULAR_BLINN } ql_specular_model;

typedef struct {
    ql_rgb   ambient;      /* I_a */
    const ql_light *lights;
    unsigned light_count;
    ql_vec3  viewer;       /* local_viewer: eye position; else direction towards the viewer */
    int      local_viewer;
    ql_specular_model specular_model;
} ql_scene;

/**
 * Evaluate the lighting equation above at one surface point.
 * @param scene   lights, ambient and viewer
 * @param m       material
 * @param point   surface point (world or eye space, as the scene)
 * @param normal  surface normal, any length
 * @return each channel in [0, QL_FIX_ONE]
 */
ql_rgb ql_shade(const ql_scene *scene, const ql_material *m, ql_vec3 point, ql_vec3 normal);


/* ------------------------------------------------------------------------
 * Prepared shading: the same equation, prepared once per draw call and
 * evaluated per pixel with 16x16-bit products (Phong spans).
 *
 * ql_shade_prepare() says whether the fast path serves the scene: up to
 * QL_PREP_MAX_LIGHTS point or directional lights with constant attenuation
 * (c2 = c3 = 0), no spot lights, shininess <= QL_PREP_MAX_SHININESS.  For
 * anything else it returns false and the caller uses ql_shade().
 * Accuracy (measured by tests/test_shade_fast.c, asserted there): against
 * ql_shade at points of small triangles, at most 3 levels in 8 bits and
 * >= 99.9% of channels within 1 (measured: 3 levels in 5 of 3 million
 * channels, 99.999% within 1, 99.0% equal).
 * Directions are held to about 2^-15, x^n comes from a 129-entry table of
 * the material's own exponent over the range where x^n >= 2^-10.
 */
#define QL_PREP_MAX_LIGHTS    4
#define QL_PREP_MAX_SHININESS 128u
#define QL_PREP_POW_SIZE      129

typedef struct {
    int      point;         /* 1: point light at pos; 0: directional, dir */
    ql_vec3  pos;           /* Q16.16 */
    int16_t  dir[3];        /* unit vector towards the light, Q1.14 */
    int32_t  kd[3];         /* f_att Ip kd Od per channel, Q4.12 */
    int32_t  ks[3];         /* f_att Ip ks Os per channel, Q4.12 */
} ql_prep_light;

typedef struct {
    bool     usable;        /* false: use ql_shade() */
    bool     local_viewer, blinn, spec_const;
    unsigned light_count;
    int32_t  ambient[3];    /* Ia ka Od, Q5.27 */
    ql_vec3  eye;           /* local viewer position, Q16.16 */
    int16_t  vdir[3];       /* infinite viewer direction, Q1.14 */
    int32_t  pow_x0;        /* the table covers x in [pow_x0, 1], Q1.15 */
    uint32_t pow_scale;     /* 2^30 / (2^15 - pow_x0) */
    uint16_t pow_table[QL_PREP_POW_SIZE]; /* x^n, Q0.16 (65535 = 1) */
    ql_prep_light light[QL_PREP_MAX_LIGHTS];
} ql_shade_prep;

/* Per-triangle scaling of the per-pixel vectors (from its three vertices). */
typedef struct {
    int8_t sh_n, sh_v;
    int8_t sh_l[QL_PREP_MAX_LIGHTS];
} ql_shade_tri;

/**
 * Prepare scene + material for ql_shade_fast().
 * @return true when the fast path serves them (see above); false leaves
 *         p->usable false.  NULL arguments give false.
 */
bool ql_shade_prepare(ql_shade_prep *p, const ql_scene *scene, const ql_material *m);

/**
 * Choose the per-triangle scaling from the triangle's vertex positions and
 * normals (every point shaded inside it must be a convex combination of
 * them, as affine interpolation gives).
 */
void ql_shade_prepare_triangle(const ql_shade_prep *p, ql_shade_tri *t,
                               const ql_vec3 pos[3], const ql_vec3 normal[3]);

/**
 * The lighting equation at one point inside a prepared triangle (t may be
 * NULL: the scaling is then taken from this point alone).  Each channel in
 * [0, QL_FIX_ONE]; an unusable p gives black.
 */
ql_rgb ql_shade_fast(const ql_shade_prep *p, const ql_shade_tri *t, ql_vec3 point, ql_vec3 normal);

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_LIGHT_H */
