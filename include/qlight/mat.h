/*
 * qlight/mat.h - Q16.16 4x4 transforms, clipping and the viewport.
 *
 * Conventions (OpenGL's): right-handed coordinates, column vectors
 * (p' = M p), m[row][col], so ql_mat4_mul(out, a, b) = a * b applies b
 * first.  The camera looks down -z with +y up; the projection maps the
 * view frustum to clip space with -w <= x, y, z <= w inside; screen y grows
 * downwards.  A rotation by a positive angle is counter-clockwise when
 * looking from the positive axis towards the origin.
 *
 * Arithmetic: every matrix element and every transformed coordinate is the
 * exact sum of its products rounded once to nearest (error <= 0.5 LSB),
 * saturating to QL_FIX_MIN / QL_FIX_MAX.  (INT32_MIN operands count as
 * -INT32_MAX inside products.)  Every function accepts every input; the
 * builders clamp parameters outside their domains as documented.
 * No function allocates or keeps state; outputs may alias inputs.
 */
#ifndef QLIGHT_MAT_H
#define QLIGHT_MAT_H

#include <qlight/vec.h>
#include <qlight/trig.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct { ql_fix x, y, z, w; } ql_vec4;

/* A Q16 value as floor(v / 2^16) and v mod 2^16 (internal: the draw call's
 * 32-bit-only transform rows keep matrices in this form). */
typedef struct { int16_t h; uint16_t l; } ql_split16;
typedef struct { ql_fix m[4][4]; } ql_mat4;   /* m[row][col] */
typedef struct { ql_fix m[3][3]; } ql_mat3;   /* m[row][col] */

/** out = I. */
void ql_mat4_identity(ql_mat4 *out);

/** out = a * b (b applied first); each element exact then rounded once. */
void ql_mat4_mul(ql_mat4 *out, const ql_mat4 *a, const ql_mat4 *b);

/** out = translation by t. */
void ql_mat4_translate(ql_mat4 *out, ql_vec3 t);

/** out = scale by s (per axis; negative and zero factors allowed). */
void ql_mat4_scale(ql_mat4 *out, ql_vec3 s);

/** out = rotation by a about the x, y or z axis (ql_angle, any int32). */
void ql_mat4_rotate_x(ql_mat4 *out, ql_angle a);
void ql_mat4_rotate_y(ql_mat4 *out, ql_angle a);
void ql_mat4_rotate_z(ql_mat4 *out, ql_angle a);

/**
 * View matrix of a camera at eye looking at target, up giving "up".
 * @return 0, or -1 when eye == target (out = translation by -eye) or up is
 *         parallel to the view direction (another up axis is used: +y, else +z,
 *         so the matrix is still a rigid motion).  Directions are normalised
 *         to within 1 LSB per component; the rows are orthonormal to ~2 LSB.
 */
int ql_mat4_look_at(ql_mat4 *out, ql_vec3 eye, ql_vec3 target, ql_vec3 up);

/**
 * Perspective projection (gluPerspective).
 * @param fovy    vertical field of view, ql_angle (65536 per turn), clamped to [2, 32766]
 * @param aspect  width / height, Q16; <= 0 counts as 1
 * @param znear   distance to the near plane, clamped to >= 1/256 (256 LSB)
 * @param zfar    distance to the far plane, clamped to >= znear + 1/256
 */
void ql_mat4_perspective(ql_mat4 *out, ql_angle fovy, ql_fix aspect, ql_fix znear, ql_fix zfar);

/** M (p, 1): exact per row, rounded once, saturating. */
ql_vec4 ql_mat4_transform(const ql_mat4 *m, ql_vec3 p);

/** The first three rows of M (p, 1) (affine part; row 3 ignored). */
ql_vec3 ql_mat4_transform_point(const ql_mat4 *m, ql_vec3 p);

/**
 * Normal matrix: the inverse-transpose of the upper 3x3 of m, which keeps
 * normals perpendicular to surfaces under non-uniform scale and shear.
 * It is scaled by a positive factor (normals are directions: lighting
 * normalises them) so that its largest element has magnitude in [0.5, 1]:
 * exact cofactors (64-bit) rounded once after the scaling, so each element
 * is within 0.5 LSB of (largest-normalised) exact value.  A mirroring
 * matrix (det < 0) keeps the sign that makes outward normals stay outward.
 * @return 0, or -1 when the upper 3x3 has rank <= 1 (out = zero matrix:
 *         lit by the ambient term only).  A rank-2 (flattening) matrix gives
 *         its cofactor matrix, which maps normals to the flattened normal.
 */
int ql_mat4_normal_matrix(ql_mat3 *out, const ql_mat4 *m);

/** N n: exact per row, rounded once, saturating. */
ql_vec3 ql_mat3_transform(const ql_mat3 *n, ql_vec3 v);

/* ------------------------------------------------------------- clipping */

/* Planes for ql_clip_triangle / ql_clip_outcode (bit mask). */
#define QL_CLIP_NEAR   0x01u   /* z >= -w */
#define QL_CLIP_FAR    0x02u   /* z <=  w */
#define QL_CLIP_LEFT   0x04u   /* x >= -g w */
#define QL_CLIP_RIGHT  0x08u   /* x <=  g w */
#define QL_CLIP_BOTTOM 0x10u   /* y >= -g w */
#define QL_CLIP_TOP    0x20u   /* y <=  g w */
#define QL_CLIP_GUARD  0x3Cu   /* the four side planes at the guard band g */
#define QL_CLIP_ALL    0x3Fu

/* Largest polygon ql_clip_triangle returns (3 vertices + one per plane). */
#define QL_CLIP_MAX_VERTS 9

/**
 * A vertex of a clipped polygon: its clip-space position and its
 * barycentric weights over the input triangle (Q16, b[0] + b[1] + b[2] =
 * QL_FIX_ONE to within a few LSB), so any attribute can be interpolated as
 * b0 a0 + b1 a1 + b2 a2.
 */
typedef struct {
    ql_vec4 pos;
    ql_fix  b[3];
} ql_clip_vertex;

/**
 * Outcode of a clip-space point: the bits of the planes of `planes` it lies
 * outside of.  Exact (64-bit comparisons); g is the guard-band factor of the
 * side planes (Q16, <= 0 counts as 1).
 */
unsigned ql_clip_outcode(ql_vec4 v, unsigned planes, ql_fix g);

/**
 * Clip a triangle against the planes of `planes` (Sutherland-Hodgman, in
 * clip space), keeping the vertex order (so the winding).
 * With planes = QL_CLIP_NEAR the result has at most 4 vertices: the
 * triangle becomes 0, 1 or 2 triangles.  Intersection parameters are exact
 * quotients rounded to 2^-30; new positions are exact blends rounded once.
 * @param v       the triangle in clip space
 * @param planes  QL_CLIP_* mask
 * @param g       guard-band factor for the side planes (Q16, <= 0 counts as 1)
 * @param out     room for QL_CLIP_MAX_VERTS vertices
 * @return the number of vertices of the convex polygon (0 or 3..9); its
 *         triangles are (out[0], out[i], out[i+1]) for i = 1 .. n-2.
 */
unsigned ql_clip_triangle(const ql_vec4 v[3], unsigned planes, ql_fix g,
                          ql_clip_vertex out[QL_CLIP_MAX_VERTS]);

/* ------------------------------------------------------------- viewport */

/* Subpixel bits of screen coordinates produced by ql_viewport_map (the
 * same value as raster.h's, which defines it too). */
#ifndef QL_SUBPIXEL_BITS
#define QL_SUBPIXEL_BITS 4
#endif

/**
 * The screen a projection maps to: width x height pixels, y down.
 * Zero is not a usable value: ql_viewport_map treats width/height < 1 as 1.
 */
typedef struct {
    int32_t width, height;
} ql_viewport;

/** A projected vertex: screen position in 1/16 pixel, depth in [0, 65535]. */
typedef struct {
    int32_t  x, y;      /* screen fixed point, QL_SUBPIXEL_BITS fraction bits */
    uint32_t depth;     /* 0 = near plane, 65535 = far plane */
} ql_screen_pos;

/**
 * Perspective divide and viewport mapping of a clip-space point with w > 0:
 *   x = (x/w + 1) W/2, y = (1 - y/w) H/2 (pixels, y down; pixel centres at
 *   i + 1/2), depth = round((z/w + 1)/2 * 65535) clamped to [0, 65535].
 * x/w is formed through a 32-bit-normalised reciprocal of w (relative error
 * < 2^-31) and rounded to Q16 (NDC), saturating at +-32768, then scaled: the
 * screen position is within 1/16 px + 2^-16 NDC of exact.  w <= 0 is
 * treated as w = 1 LSB (callers clip against the near plane first).
 */
ql_screen_pos ql_viewport_map(const ql_viewport *vp, ql_vec4 clip);

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_MAT_H */
