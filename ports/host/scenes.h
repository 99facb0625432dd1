/*
 * ports/host/scenes.h - the named scenes: sphere, teapot, torus, cube.
 *
 * The ONE place where each scene's camera, lights, material and
 * tessellation are defined.  The simulator, the tests, the benchmarks and
 * the firmware and panel demos read them from here, and the README's
 * table of scene parameters (and every frame CRC that refers to a scene)
 * is written from this file.
 *
 * This file and scenes.c are freestanding C99 (only qlight headers, no
 * libc, all data const), so firmware can compile them as they are.
 *
 * Coordinates: world space, right-handed, +y up (mat.h's conventions).
 * Lighting happens in world space; the scene's viewer is the camera
 * position with a local viewer.  The model matrix of frame k of an
 * N-frame turntable is
 *     M = T(translate) * Ry(rot_y + k * 65536 / N) * Rx(rot_x) * S(scale)
 * (the teapot spins about its own vertical axis).
 */
#ifndef QL_SCENES_H
#define QL_SCENES_H

#include <stddef.h>
#include <stdint.h>
#include <qlight/qlight.h>
#include <qlight/mat.h>
#include <qlight/mesh.h>

#ifdef __cplusplus
extern "C" {
#endif

#define QLS_MAX_LIGHTS 4

typedef enum {
    QLS_SCENE_SPHERE,
    QLS_SCENE_TEAPOT,
    QLS_SCENE_TORUS,
    QLS_SCENE_CUBE,
    QLS_SCENE_COUNT
} qls_scene_id;

/* The geometry a scene draws. */
typedef enum {
    QLS_GEOM_SPHERE,   /* UV sphere: radius a, slices x stacks (u x v) */
    QLS_GEOM_TORUS,    /* torus about the y axis: ring radius a, tube radius b, u x v segments */
    QLS_GEOM_CUBE,     /* axis-aligned cube of half-edge a, flat faces (24 vertices, 12 triangles) */
    QLS_GEOM_TEAPOT,   /* the Utah teapot's 32 patches, tessellated at build time (u = v = per patch) */
    QLS_GEOM_OBJ       /* a file given with --obj (host only) */
} qls_geom;

/* Shading modes of the named scenes (the same three as draw.h). */
typedef enum { QLS_SHADE_FLAT, QLS_SHADE_GOURAUD, QLS_SHADE_PHONG } qls_shading;

typedef struct {
    const char *name;
    const char *summary;       /* one line for --help and the README */
    /* camera */
    ql_vec3     eye, target, up;
    ql_angle    fovy;          /* vertical field of view (ql_angle) */
    ql_fix      znear, zfar;
    /* lighting (world space) */
    ql_rgb      ambient;
    ql_light    lights[QLS_MAX_LIGHTS];
    unsigned    light_count;
    ql_specular_model specular;
    ql_material material;
    ql_rgb      background;    /* clear colour */
    /* geometry and model transform */
    qls_geom    geom;
    ql_fix      a, b;          /* sizes, see qls_geom */
    unsigned    u, v;          /* tessellation, see qls_geom */
    ql_vec3     translate;
    ql_angle    rot_x, rot_y;
    ql_fix      scale;         /* uniform */
    qls_shading shading;       /* the scene's default shading mode */
    unsigned    width, height; /* the scene's default image size */
} qls_scene_def;

/** The definition of scene id (NULL for an id out of range). */
const qls_scene_def *qls_scene(qls_scene_id id);

/** The scene called name ("sphere", ...), NULL when there is none. */
const qls_scene_def *qls_scene_by_name(const char *name);

/** The default demo scene (the teapot, Phong, two coloured lights). */
const qls_scene_def *qls_default_scene(void);

/**
 * A ql_scene (lights, ambient, viewer = eye, local viewer) for def; lights
 * points into def.  Specular model override: pass def->specular to keep it.
 */
ql_scene qls_light_scene(const qls_scene_def *def, ql_specular_model specular);

/**
 * The model matrix of frame `frame` of an N-frame turntable (N = 0 or 1: no spin).
 */
void qls_model_matrix(const qls_scene_def *def, unsigned frame, unsigned frames, ql_mat4 *out);

/** View and projection matrices for an image of width x height pixels. */
void qls_view_matrix(const qls_scene_def *def, ql_mat4 *out);
void qls_projection_matrix(const qls_scene_def *def, unsigned width, unsigned height, ql_mat4 *out);

/**
 * Vertex and triangle counts of the scene's generated mesh (sphere, torus,
 * cube; 0 for the teapot, which is a const mesh, and for OBJ).
 */
void qls_mesh_counts(const qls_scene_def *def, uint32_t *vertices, uint32_t *triangles);

/**
 * The scene's mesh: generated into the caller's buffers (sized with
 * qls_mesh_counts) for sphere, torus and cube, the const teapot otherwise.
 * @return 0, or -1 when the buffers are too small or the scene has no mesh
 */
int qls_build_mesh(const qls_scene_def *def, ql_mesh *out, ql_vec3 *pos, ql_vec3 *nrm,
                   ql_index *idx, uint32_t vcap, uint32_t tcap);

/** The turntable angle of a frame: frame * 65536 / frames (0 when frames <= 1). */
ql_angle qls_turntable_angle(unsigned frame, unsigned frames);

#ifdef __cplusplus
}
#endif

#endif /* QL_SCENES_H */
