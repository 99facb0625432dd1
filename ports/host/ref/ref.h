/*
 * ports/host/ref/ref.h - the double-precision (and exact-integer) reference.
 *
 * The independent witness the error-bound tests and the simulator judge the
 * library against.  It is a plain transcription of the equations in the
 * public headers (fix.h, vec.h, pow.h, light.h) and shares no code with
 * src/: it includes the public headers for their struct types only, turns
 * every ql_fix into a double (exactly: value = raw / 65536) and computes in
 * double, long double or exact 128-bit integers.  Hosted C99 (uses libm).
 *
 * Scalars are given two ways:
 *   ql_ref_mul/div/sqrt  the correctly rounded result (nearest, ties away
 *                        from zero, then saturated) from exact integer math:
 *                        a library result equal to it is within 0.5 LSB;
 *   ql_ref_*_err         the distance of a given result from the exact value,
 *                        in LSB, for reporting the measured figure.
 */
#ifndef QL_REF_H
#define QL_REF_H

#include <stdint.h>
#include <qlight/qlight.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------ conversions */

/** raw / 65536, exact. */
double ql_ref_d(ql_fix a);
/** Nearest ql_fix to v (ties away from zero), saturating; NaN gives 0. */
ql_fix ql_ref_q(double v);
/** A channel in [0, 1] (clamped first) to 8 bits: round(255 * v). */
int ql_ref_to8(double v);

/* ---------------------------------------------------------------- scalars */

/** round(a * b / 2^16), saturating: the exact product, rounded once. */
ql_fix ql_ref_mul(ql_fix a, ql_fix b);
/** round(a * 2^16 / b), saturating; b == 0 by the sign of a, 0/0 = 0. */
ql_fix ql_ref_div(ql_fix a, ql_fix b);
/** round(sqrt(a * 2^16)) for a > 0, else 0. */
ql_fix ql_ref_sqrt(ql_fix a);
/** 2^24 / sqrt(a) in LSB (the exact 1/sqrt of the Q16 value), a > 0. */
long double ql_ref_rsqrt(ql_fix a);
/** 1 when |got - 2^24/sqrt(a)| <= 1 LSB, judged with exact integers (a > 0). */
int ql_ref_rsqrt_within1(ql_fix a, ql_fix got);

/** |got - a*b/2^16| in LSB (the unsaturated exact product). */
long double ql_ref_mul_err(ql_fix a, ql_fix b, ql_fix got);
/** |got - a*2^16/b| in LSB, b != 0. */
long double ql_ref_div_err(ql_fix a, ql_fix b, ql_fix got);
/** |got - sqrt(a*2^16)| in LSB, a >= 0. */
long double ql_ref_sqrt_err(ql_fix a, ql_fix got);

/* ---------------------------------------------------------------- vectors */

typedef struct { double x, y, z; } ql_ref_vec3;

ql_ref_vec3 ql_ref_vec(ql_vec3 v);                 /* exact conversion */
double      ql_ref_vdot(ql_ref_vec3 a, ql_ref_vec3 b);
ql_ref_vec3 ql_ref_vcross(ql_ref_vec3 a, ql_ref_vec3 b);
double      ql_ref_vlength(ql_ref_vec3 v);         /* overflow-safe */
/** v / |v|; the zero vector gives zero. */
ql_ref_vec3 ql_ref_vnormalize(ql_ref_vec3 v);
/** 2 (n.l) n - l. */
ql_ref_vec3 ql_ref_vreflect(ql_ref_vec3 l, ql_ref_vec3 n);

/** Exact a.b of Q16 vectors, rounded once (ties away), saturated. */
ql_fix ql_ref_dot_exact(ql_vec3 a, ql_vec3 b);
/** Exact a x b of Q16 vectors, each component rounded once, saturated. */
ql_vec3 ql_ref_cross_exact(ql_vec3 a, ql_vec3 b);
/** |v| in LSB from the exact sum of squares (long double). */
long double ql_ref_length_lsb(ql_vec3 v);

/* ------------------------------------------------------------------ power */

/** x^n in long double (0^0 = 1), no clamping. */
long double ql_ref_pow(long double x, unsigned n);

/* -------------------------------------------------------------- shading */

typedef struct { double r, g, b; } ql_ref_rgb;

typedef struct {
    ql_ref_rgb diffuse, specular;
    double     ka, kd, ks;
    unsigned   shininess;
} ql_ref_material;

typedef struct {
    ql_light_type type;
    ql_ref_vec3   position;
    ql_ref_rgb    intensity;
    double        c1, c2, c3;
    ql_ref_vec3   spot_direction;
    double        spot_cos_cutoff;
    unsigned      spot_exponent;
} ql_ref_light;

typedef struct {
    ql_ref_rgb          ambient;
    const ql_ref_light *lights;
    unsigned            light_count;
    ql_ref_vec3         viewer;
    int                 local_viewer;
    ql_specular_model   specular_model;
} ql_ref_scene;

/*
 * How close a shading point is to the places where the equation jumps or
 * is singular, so that tests can leave such cases out of an error maximum.
 * Each field is HUGE_VAL (+infinity) when nothing of its kind is present.
 */
typedef struct {
    double gate;     /* min over lights of |N.L| (the N.L > 0 gate of S) */
    double cone;     /* min over spot lights of |-L.D - spot_cos_cutoff| */
    double halfway;  /* Blinn: min over lights (N.L > 0) of |L + V| (S = 0 at L + V = 0) */
    double near;     /* min distance from the point to a point/spot light or a local viewer */
} ql_ref_jumps;

/**
 * The lighting equation of light.h in double, per channel, clamped to
 * [0, 1].  Follows light.h to the letter: zero normal -> ambient only,
 * d == 0 or a zero direction drops a light, negative c's count as 0,
 * exponents clamped to QL_SHININESS_MAX, powers of a base clamped to
 * [0, 1] (as ql_spec_pow does), 0^0 = 1.  NULL scene or material -> black.
 */
ql_ref_rgb ql_ref_shade(const ql_ref_scene *s, const ql_ref_material *m,
                        ql_ref_vec3 point, ql_ref_vec3 normal);
/** Distances to the jumps of the equation at this point (see ql_ref_jumps). */
ql_ref_jumps ql_ref_shade_jumps(const ql_ref_scene *s, const ql_ref_material *m,
                                ql_ref_vec3 point, ql_ref_vec3 normal);

/** The same two on Q16.16 inputs, converted exactly to double. */
ql_ref_rgb ql_ref_shade_q(const ql_scene *s, const ql_material *m,
                          ql_vec3 point, ql_vec3 normal);
ql_ref_jumps ql_ref_shade_jumps_q(const ql_scene *s, const ql_material *m,
                                  ql_vec3 point, ql_vec3 normal);

/** Conversions of the Q16 structs (a light of a scene: convert one by one). */
ql_ref_light    ql_ref_light_q(const ql_light *l);
ql_ref_material ql_ref_material_q(const ql_material *m);
ql_ref_rgb      ql_ref_rgb_q(ql_rgb c);

#ifdef __cplusplus
}
#endif

#endif /* QL_REF_H */
