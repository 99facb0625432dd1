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
 * sums saturate and each channel is clamped to [0, 1].  NULL scene or
 * material gives black; NULL lights is taken as no lights.
 *
 * ABI: these structs may grow at the end in minor versions.  Initialise
 * them with = {0} (or memset) and set the fields you use, so new fields
 * start at their neutral zero.
 */
#ifndef QLIGHT_LIGHT_H
#define QLIGHT_LIGHT_H

#include <qlight/vec.h>
#include <qlight/pow.h>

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

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_LIGHT_H */
