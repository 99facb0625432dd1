/*
 * ports/host/obj.h - Wavefront OBJ reader (host port, hosted C99).
 *
 * Reads real files into a qlight mesh (ql_mesh, 16-bit indices):
 *   v x y z [w]           positions (w ignored; so are r g b colours after
 *                         x y z [w]; anything else after them is an error)
 *   vn x y z              normals (normalised on load)
 *   vt ...                accepted, ignored (no textures)
 *   f a b c ...           faces of 3 or more vertices, each a as v, v/vt,
 *                         v//vn or v/vt/vn; 1-based indices, negative ones
 *                         count back from the last v (vn) defined so far;
 *                         polygons are triangulated as a fan (v0, vi, vi+1),
 *                         right for convex polygons; the winding is kept
 *                         (counter-clockwise is the front, as OBJ has it)
 *   o g s usemtl mtllib   accepted, ignored; so are the other statements of
 *                         the OBJ specification (l, p, vp, curves, ...)
 *   # ...                 comments, also at the end of a line
 * Lines may end in CRLF; blank lines are fine.  Each distinct (v, vn) pair
 * of the faces becomes one mesh vertex.  A face corner without a normal
 * (or with a zero one) gets the vertex's normal computed from the faces:
 * the area-weighted sum of the normals of every triangle using that
 * position.  Degenerate triangles (a repeated vertex) are dropped.
 *
 * Errors name the file, the line and the problem, as "FILE:LINE: problem"
 * (e.g. "cube.obj:12: face index 9 out of range (8 vertices so far)").
 * Coordinates must fit Q16 (|c| < 32768) unless opt->fit_radius is set:
 * then the mesh is centred on its bounding box and scaled so that its
 * farthest vertex lies at fit_radius (the factor is reported).
 */
#ifndef QL_HOST_OBJ_H
#define QL_HOST_OBJ_H

#include <stddef.h>
#include <stdint.h>
#include <qlight/mesh.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double fit_radius;      /* > 0: centre and scale the mesh to this bounding radius */
} ql_obj_options;

typedef struct {
    ql_mesh   mesh;         /* views the arrays below (validated) */
    ql_vec3  *positions;    /* mesh.vertex_count (heap) */
    ql_vec3  *normals;      /* mesh.vertex_count */
    ql_index *indices;      /* 3 * mesh.triangle_count */
    /* what the file held */
    uint32_t  file_positions, file_normals, file_faces;
    uint32_t  computed_normals;   /* mesh vertices whose normal came from the faces */
    uint32_t  dropped_triangles;  /* degenerate ones */
    double    fit_center[3], fit_scale;  /* mesh = (file - center) * scale (1 and 0 without fit) */
} ql_obj;

/**
 * Load an OBJ file.
 * @param path    file name (also used in messages)
 * @param opt     options, or NULL for none
 * @param out     receives the mesh; free it with ql_obj_free
 * @param err     receives "FILE:LINE: problem" (or "FILE: problem") on error
 * @return 0, or -1 on error (out is then empty)
 */
int ql_obj_load(const char *path, const ql_obj_options *opt, ql_obj *out, char *err, size_t errlen);

/** The same from memory: text of len bytes, name used in messages. */
int ql_obj_parse(const char *text, size_t len, const char *name, const ql_obj_options *opt,
                 ql_obj *out, char *err, size_t errlen);

/** Free what ql_obj_load / ql_obj_parse allocated (safe on a zeroed or freed ql_obj). */
void ql_obj_free(ql_obj *obj);

#ifdef __cplusplus
}
#endif

#endif /* QL_HOST_OBJ_H */
