/*
 * qlight/mesh.h - indexed triangle meshes, generators and bounds.
 *
 * A mesh is four caller arrays (or const arrays in flash): positions and
 * per-vertex normals (ql_vec3, Q16), and 16-bit indices (ql_index =
 * uint16_t), three per triangle, counter-clockwise as seen from outside
 * (the front face) in right-handed coordinates.  So a mesh has at most
 * QL_MESH_MAX_VERTICES = 65536 vertices.
 *
 * Check a mesh once when it is built or loaded with ql_mesh_validate.
 * Whatever a mesh holds, the draw call never reads outside
 * positions[0 .. vertex_count), normals[0 .. vertex_count) and
 * indices[0 .. 3 triangle_count): a triangle with an index out of range is
 * skipped at draw time too, so a mesh that changed after validation is
 * still safe.  normals may be NULL: vertices then have a zero normal (lit by
 * the ambient term only in Gouraud and Phong; flat shading never uses them).
 *
 * Generators write into caller buffers sized with the QL_*_VERTICES and
 * QL_*_TRIANGLES macros; each returns 0, or -1 when a parameter is outside
 * its range or a buffer is too small (nothing is written then).  Their
 * meshes are closed and consistently wound, with unit normals (within 1 LSB
 * per component).
 */
#ifndef QLIGHT_MESH_H
#define QLIGHT_MESH_H

#include <stddef.h>
#include <stdint.h>
#include <qlight/vec.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef uint16_t ql_index;

#define QL_MESH_MAX_VERTICES  65536u
#define QL_MESH_MAX_TRIANGLES 0x00FFFFFFu   /* keeps 3 * count within 32 bits */

typedef struct {
    const ql_vec3  *positions;   /* vertex_count */
    const ql_vec3  *normals;     /* vertex_count, or NULL */
    const ql_index *indices;     /* 3 * triangle_count */
    uint32_t vertex_count;
    uint32_t triangle_count;
} ql_mesh;

/* ql_mesh_validate results. */
#define QL_MESH_OK          0
#define QL_MESH_ERR_NULL   -1    /* mesh, positions or indices NULL (with counts > 0) */
#define QL_MESH_ERR_COUNT  -2    /* vertex_count > 65536 or triangle_count too large */
#define QL_MESH_ERR_INDEX  -3    /* an index >= vertex_count */

/**
 * Check a mesh once: arrays present, counts within the index type, every
 * index in range.  Degenerate triangles (repeated indices) are allowed (they
 * draw nothing).
 * @param mesh  the mesh
 * @param bad   if not NULL, receives the first bad triangle's number (0 otherwise)
 * @return QL_MESH_OK or a QL_MESH_ERR_* value
 */
int ql_mesh_validate(const ql_mesh *mesh, uint32_t *bad);

/**
 * A bounding sphere: the centre of the axis-aligned box of all vertices
 * and the largest distance to it, rounded up by 2 LSB (so every vertex is
 * inside).  Coordinates whose differences do not fit Q16 give radius
 * QL_FIX_MAX.
 * @return 0, or -1 for a mesh without vertices (centre 0, radius 0)
 */
int ql_mesh_bounds(const ql_mesh *mesh, ql_vec3 *center, ql_fix *radius);

/* --------------------------------------------------------- generators */

/* A UV sphere of `slices` meridians and `stacks` bands, single pole vertices. */
#define QL_SPHERE_VERTICES(slices, stacks)  (2u + ((stacks) - 1u) * (slices))
#define QL_SPHERE_TRIANGLES(slices, stacks) (2u * (slices) * ((stacks) - 1u))
#define QL_TORUS_VERTICES(rings, sides)     ((rings) * (sides))
#define QL_TORUS_TRIANGLES(rings, sides)    (2u * (rings) * (sides))
#define QL_CUBE_VERTICES  24u
#define QL_CUBE_TRIANGLES 12u

/**
 * UV sphere centred at the origin, poles on the y axis.
 * Vertex positions are radius * the unit normal (each within 1 LSB of
 * the true sphere for radius <= 1, plus the sin/cos error).
 * @param slices  3 .. 1024 (around y)
 * @param stacks  2 .. 1024 (pole to pole)
 * @param radius  > 0
 * @param pos, nrm  room for vcap vertices; idx room for 3 * tcap indices
 * @param out     receives the mesh (pointing at the buffers)
 */
int ql_mesh_sphere(ql_mesh *out, ql_vec3 *pos, ql_vec3 *nrm, ql_index *idx,
                   uint32_t vcap, uint32_t tcap,
                   unsigned slices, unsigned stacks, ql_fix radius);

/**
 * Torus around the y axis: tube centre at distance `major` from the axis,
 * tube radius `minor` (0 < minor < major).
 * @param rings  3 .. 1024 (around y), sides 3 .. 1024 (around the tube)
 */
int ql_mesh_torus(ql_mesh *out, ql_vec3 *pos, ql_vec3 *nrm, ql_index *idx,
                  uint32_t vcap, uint32_t tcap,
                  unsigned rings, unsigned sides, ql_fix major, ql_fix minor);

/**
 * Axis-aligned cube centred at the origin, edge 2 * half (> 0), flat
 * normals: 4 vertices per face (24), 12 triangles.  Closed by position
 * (faces share positions, not vertices).
 */
int ql_mesh_cube(ql_mesh *out, ql_vec3 *pos, ql_vec3 *nrm, ql_index *idx,
                 uint32_t vcap, uint32_t tcap, ql_fix half);

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_MESH_H */
