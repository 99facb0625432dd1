/*
 * ports/host/sim.h - render a named scene (or an OBJ file) on the host,
 * through the fixed-point library or the double-precision pipeline.
 *
 * The engine of build/qlight-sim, shared with the tests (test_sphere,
 * test_pipeline) and the benchmarks, so that they judge exactly what the
 * simulator shows.  The fixed path walks the screen band by band with
 * frame.h and draws the mesh with the draw call; every band is converted
 * to RGB888 (raster.h's conversions) into one frame image.  The reference
 * path is ports/host/ref/pipeline.h fed with the fixed path's snapped
 * vertex positions.
 *
 * Hosted C99.  A job owns heap buffers (mesh storage); free it with
 * qlsim_job_free.
 */
#ifndef QL_SIM_H
#define QL_SIM_H

#include <stddef.h>
#include <stdint.h>
#include <qlight/qlight.h>
#include <qlight/mat.h>
#include <qlight/mesh.h>
#include <qlight/raster.h>
#include "scenes.h"
#include "ref/pipeline.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const qls_scene_def *def;   /* camera, lights, material */
    qls_shading  shading;
    ql_specular_model specular;
    int          width, height;
    int          band_lines;    /* rows per band, >= 1 */
    ql_format    format;
    int          dither;
    int          cull_back;     /* default 1 (closed meshes) */
    int          prepared;      /* 1: light with ql_shade_prepare's equation (Gouraud
                                 * vertices, Phong pixels) where it serves the scene */
    /* geometry */
    ql_mesh      mesh;
    ql_vec3      fit_center;    /* OBJ: model = scene model * S(fit_scale) * T(-fit_center) */
    ql_fix       fit_scale;     /* 0: no fit (the named scenes); OBJ: 1, the reader scales */
    void        *storage;       /* heap arrays behind mesh (NULL for const meshes) */
    void        *obj;           /* loaded OBJ (host reader), or NULL */
} qlsim_job;

/**
 * Set up a job for a named scene, or for an OBJ file lit and framed like
 * the scene: the OBJ reader centres the file's mesh on its bounding box
 * and scales it to the radius of the scene mesh's bounding sphere
 * (ql_mesh_bounds), and the model matrix moves it to that sphere's centre.  Defaults: the scene's shading, specular
 * model and size, 16-line bands, RGB888, no dither, back faces culled.
 * @param scene  a scene name, or NULL for the default (teapot)
 * @param obj    an OBJ file name, or NULL
 * @return 0, or -1 with a message in err
 */
int qlsim_job_init(qlsim_job *job, const char *scene, const char *obj,
                   char *err, size_t errlen);
void qlsim_job_free(qlsim_job *job);

/** The matrices of frame `frame` of `frames` (turntable), fixed and double. */
void qlsim_matrices(const qlsim_job *job, unsigned frame, unsigned frames,
                    ql_mat4 *model, ql_mat4 *view, ql_mat4 *proj);
void qlsim_matrices_d(const qlsim_job *job, unsigned frame, unsigned frames,
                      ql_refp_mat4 *model, ql_refp_mat4 *view, ql_refp_mat4 *proj);

/**
 * Render with the fixed-point library.
 * @param rgb      width * height * 3 bytes (RGB888 as displayed), or NULL
 * @param covered  width * height bytes: 1 where a triangle wrote, or NULL
 * @param tri      width * height: the triangle the draw call chose, -1 = none;
 *                 or NULL (see qlsim_has_tri_ids)
 * @param snapped  vertex_count entries: the vertex pass's snapped screen
 *                 positions, with snapped_ok flags (both may be NULL)
 * @return 0, or -1 with a message in err
 */
int qlsim_render_fixed(const qlsim_job *job, unsigned frame, unsigned frames,
                       uint8_t *rgb, uint8_t *covered, int32_t *tri,
                       char *err, size_t errlen);

/**
 * qlsim_render_fixed plus the frame's 16-bit depth buffer (depth, or NULL)
 * and the depth buffer of the triangle-id pass (tri_depth, or NULL): equal
 * bit for bit (outside the tri = -2 pixels) when the ids are the draw
 * call's own choice.  tri = -2 marks pixels won by triangles that took the
 * clipping path (not reproduced).
 */
int qlsim_render_fixed_ex(const qlsim_job *job, unsigned frame, unsigned frames,
                          uint8_t *rgb, uint8_t *covered, int32_t *tri, uint16_t *depth,
                          uint16_t *tri_depth, char *err, size_t errlen);

/** The fixed vertex pass's snapped positions (vertex_count entries each). */
int qlsim_snapped(const qlsim_job *job, unsigned frame, unsigned frames,
                  ql_screen_pos *snapped, uint8_t *snapped_ok);

/**
 * Render with the double pipeline, using the fixed pipeline's snapped
 * vertex positions.  rgb as displayed after packing in job->format (with
 * the same dither); tri: triangle per pixel, -1 = none (NULL allowed).
 */
int qlsim_render_reference(const qlsim_job *job, unsigned frame, unsigned frames,
                           uint8_t *rgb, int32_t *tri, char *err, size_t errlen);

/** 1 when the fixed path reports the chosen triangle per pixel exactly. */
int qlsim_has_tri_ids(void);

/** Names for messages. */
const char *qlsim_shading_name(qls_shading s);
const char *qlsim_format_name(ql_format f);

#ifdef __cplusplus
}
#endif

#endif /* QL_SIM_H */
