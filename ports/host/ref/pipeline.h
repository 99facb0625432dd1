/*
 * ports/host/ref/pipeline.h - the double-precision image pipeline.
 *
 * The witness the fixed-point draw call is compared against, pixel by
 * pixel (qlight-sim --reference / --diff, tests/test_pipeline.c).  Given a
 * mesh, the model/view/projection matrices, the scene and the material it
 * renders a whole frame in double precision.  The one thing it may take
 * from the fixed pipeline is the screen position of each vertex after
 * snapping (ql_screen_pos, 1/16 px), so that both pipelines cover exactly
 * the same pixels; everything else (transforms, depth, interpolation,
 * lighting through ql_ref_shade of ref.h) is its own, in double.
 *
 * Rasterization: edge functions evaluated exactly on the 1/16-px vertex
 * positions at pixel centres (x + 1/2, y + 1/2), the top-left fill rule
 * (screen y down: an edge is "top" when horizontal with the interior below,
 * "left" when the interior is to its right), depth test "nearer wins"
 * (strictly less NDC z; the first triangle drawn wins a tie).  Triangles
 * whose winding is clockwise in NDC (counter-clockwise is front) are culled
 * when cull_back is set.  Triangles crossing the near plane are clipped in
 * clip space (double); their new vertices are snapped by this pipeline
 * itself (round to 1/16 px).
 *
 * Shading, in world space (the scene's lights and viewer):
 *   flat     one ql_ref_shade per triangle at its centroid, with the
 *            geometric normal (p1 - p0) x (p2 - p0);
 *   gouraud  ql_ref_shade per vertex, colours interpolated;
 *   phong    world positions and normals interpolated, ql_ref_shade per pixel.
 * Interpolation is affine in screen space by default, perspective-correct
 * (through 1/w) with perspective_correct set: set it to match the draw call.
 *
 * Hosted C99 (libm).  Shares no code with src/.
 */
#ifndef QL_REF_PIPELINE_H
#define QL_REF_PIPELINE_H

#include <stddef.h>
#include <stdint.h>
#include <qlight/qlight.h>
#include <qlight/mat.h>
#include "ref.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { QL_REFP_FLAT, QL_REFP_GOURAUD, QL_REFP_PHONG } ql_refp_shading;

typedef struct { double m[4][4]; } ql_refp_mat4;   /* m[row][col], column vectors */

/** A mesh in model space: Q16 data converted exactly. */
typedef struct {
    const ql_vec3  *positions;
    const ql_vec3  *normals;        /* per vertex; NULL: only flat shading is meaningful */
    unsigned        vertex_count;
    const uint32_t *indices;        /* 3 per triangle, each < vertex_count (else skipped) */
    unsigned        triangle_count;
} ql_refp_mesh;

typedef struct {
    ql_refp_mat4      model, view, proj;
    ql_ref_scene      scene;        /* world space */
    ql_ref_material   material;
    ql_refp_shading   shading;
    int               cull_back;
    int               perspective_correct;
    int               width, height;
    ql_ref_rgb        background;
    /* From the fixed pipeline (NULL: this pipeline snaps its own vertices to 1/16 px). */
    const ql_screen_pos *snapped;   /* vertex_count entries */
    const uint8_t    *snapped_ok;   /* NULL = every entry valid; else 0 = use own */
} ql_refp_params;

/** Output, caller-owned, width * height entries each (any pointer may be NULL). */
typedef struct {
    ql_ref_rgb *color;   /* linear colour, clamped to [0, 1]; background where uncovered */
    int32_t    *tri;     /* triangle index that covers the pixel, -1 = none */
    double     *depth;   /* NDC z of the winner, HUGE_VAL = none */
} ql_refp_frame;

/** Statistics of one render. */
typedef struct {
    unsigned long triangles_drawn;   /* after culling and clipping */
    unsigned long triangles_culled;
    unsigned long triangles_clipped; /* touched the near plane */
    unsigned long triangles_skipped; /* bad indices, degenerate */
    unsigned long pixels_written;    /* depth-test passes */
} ql_refp_stats;

/**
 * Render a frame.
 * @return 0, or -1 for bad parameters (size <= 0, no mesh)
 */
int ql_refp_render(const ql_refp_params *p, const ql_refp_mesh *mesh,
                   ql_refp_frame *out, ql_refp_stats *stats);

/* ------------------------------------------------------- double matrices */

void ql_refp_identity(ql_refp_mat4 *o);
void ql_refp_mul(ql_refp_mat4 *o, const ql_refp_mat4 *a, const ql_refp_mat4 *b);  /* a * b */
void ql_refp_translate(ql_refp_mat4 *o, double x, double y, double z);
void ql_refp_scale(ql_refp_mat4 *o, double x, double y, double z);
/** Rotations by a ql_angle (exactly 2 pi a / 65536 radians), as mat.h. */
void ql_refp_rotate_x(ql_refp_mat4 *o, ql_angle a);
void ql_refp_rotate_y(ql_refp_mat4 *o, ql_angle a);
void ql_refp_rotate_z(ql_refp_mat4 *o, ql_angle a);
/** gluLookAt; returns -1 for eye == target or up parallel to the view direction. */
int ql_refp_look_at(ql_refp_mat4 *o, ql_ref_vec3 eye, ql_ref_vec3 target, ql_ref_vec3 up);
/** gluPerspective, fovy a ql_angle. */
void ql_refp_perspective(ql_refp_mat4 *o, ql_angle fovy, double aspect, double znear, double zfar);
/** A Q16 matrix converted exactly. */
void ql_refp_from_q(ql_refp_mat4 *o, const ql_mat4 *m);

/* ------------------------------------------------------ display packing */

/**
 * A linear colour as the display shows it after packing in `format` (a
 * ql_format of raster.h): RGB888 round(255 I); RGB565 round(31 I),
 * round(63 I) shown by bit replication; GRAY8 round(255 Y) with
 * Y = (19595 R + 38470 G + 7471 B) / 65536.  With dither set, the 4x4
 * ordered dither of raster.h at screen pixel (x, y) for RGB565 and GRAY8.
 */
void ql_refp_pack(ql_ref_rgb c, int format, int dither, int x, int y, uint8_t out[3]);

#ifdef __cplusplus
}
#endif

#endif /* QL_REF_PIPELINE_H */
