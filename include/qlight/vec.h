/*
 * qlight/vec.h - 3-vectors of Q16.16.
 *
 * Products are formed exactly (64-bit, or from 16x16 partials on armv6-m)
 * and rounded once at the end; results saturate per component.
 */
#ifndef QLIGHT_VEC_H
#define QLIGHT_VEC_H

#include <qlight/fix.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct { ql_fix x, y, z; } ql_vec3;

/** Component-wise a + b and a - b, saturating. */
ql_vec3 ql_vec3_add(ql_vec3 a, ql_vec3 b);
ql_vec3 ql_vec3_sub(ql_vec3 a, ql_vec3 b);
/** s * v, each component rounded to nearest and saturating. */
ql_vec3 ql_vec3_scale(ql_vec3 v, ql_fix s);

/**
 * a . b with one rounding (the exact sum of the three products, rounded to
 * nearest), saturating.  Error <= 0.5 LSB for any inputs that do not saturate.
 */
ql_fix ql_vec3_dot(ql_vec3 a, ql_vec3 b);

/** a x b, each component exact then rounded once, saturating. */
ql_vec3 ql_vec3_cross(ql_vec3 a, ql_vec3 b);

/**
 * |v|, rounded to within 1 LSB, saturating at QL_FIX_MAX (|v| can reach
 * sqrt(3) * 32768, which does not fit).
 */
ql_fix ql_vec3_length(ql_vec3 v);

/**
 * v / |v|.  Any non-zero v over the whole int32 range, from one LSB up;
 * each component within 1 LSB of the exact unit vector.  Zero gives zero.
 */
ql_vec3 ql_vec3_normalize(ql_vec3 v);

/**
 * R = 2 (N.L) N - L: the mirror of l about n (meant for unit n and l).
 * Any inputs: each component is the exact value rounded once (error <= 0.5
 * LSB), saturating by the sign of the exact value.
 */
ql_vec3 ql_vec3_reflect(ql_vec3 l, ql_vec3 n);

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_VEC_H */
