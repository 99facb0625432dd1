/*
 * qlight/draw.h - the draw call: one mesh into one band.
 *
 *   mesh + model/view/projection + ql_scene + ql_material + shading -> band
 *
 * CONTRACT
 *
 * Spaces.  The mesh is in model space; model maps it to world space, view
 *   to eye space, proj to clip space (mat.h's conventions).  LIGHTING IS IN
 *   WORLD SPACE: the scene's light positions/directions and its viewer are
 *   world coordinates (with local_viewer, viewer = the camera position).
 *   Normals go through the inverse-transpose of the model matrix's upper
 *   3x3 (ql_mat4_normal_matrix), so non-uniform scale is lit correctly.
 * Shading.  FLAT: one ql_shade per triangle at the centroid of its world
 *   positions with its geometric normal (p1 - p0) x (p2 - p0) (exact, then
 *   scaled to 32 bits).  GOURAUD: ql_shade per vertex (or ql_shade_fast
 *   with params.prep), colours interpolated.  PHONG: world positions and
 *   unit world normals interpolated, ql_shade per pixel in the rasterizer
 *   (or ql_shade_fast with params.prep).
 *   Interpolation is affine in screen space.
 * Culling and depth.  Back faces (clockwise on screen; meshes are
 *   counter-clockwise from outside) are culled unless QL_DRAW_NO_CULL; the
 *   band's depth buffer (if any) is tested and written unless
 *   QL_DRAW_NO_DEPTH.
 * Clipping.  Triangles with a vertex outside the near or far plane, or
 *   outside the guard band |x|, |y| <= QL_DRAW_GUARD w, are clipped in clip
 *   space (ql_clip_triangle) into up to 9-gons, interpolating the vertex
 *   attributes (Gouraud colours, Phong positions and normals) with the
 *   clip's barycentric weights; the rest are drawn directly.
 * Two ways to do the vertex work, same pixels bit for bit:
 *   - a per-frame vertex pass (ql_draw_begin with buffers): every vertex
 *     transformed, projected and (Gouraud) lit once per frame into a caller
 *     buffer, and each triangle's screen row range stored, so a band only
 *     rasterizes the triangles that touch it.  Vertices used only by culled
 *     triangles are not lit.
 *   - per-band vertex work (ql_draw_begin without buffers, for parts with
 *     too little RAM): each band re-transforms the mesh, rejects the
 *     triangles that cannot reach it with a division-free clip-space test
 *     (conservative, 2 rows of margin), and does the full vertex work only
 *     for the rest.
 *   Whole-mesh rejection: the mesh's bounding sphere is tested against the
 *   six frustum planes (in model space, exactly); a mesh entirely outside
 *   draws nothing and costs nothing per band.
 * Safety.  Every index is checked against vertex_count at draw time; a
 *   triangle with a bad index is skipped.  Nothing reads outside the mesh's
 *   arrays or the caller's buffers, whatever they hold; arithmetic saturates.
 * Memory.  All caller-owned: the context (ql_draw_ctx), the optional vertex
 *   buffer (sizeof(ql_draw_vertex) = 36 bytes per vertex) and triangle
 *   buffer (sizeof(ql_draw_tri) = 8 bytes per triangle of the mesh: room for
 *   all of them, the pass fills as many as it keeps).
 */
#ifndef QLIGHT_DRAW_H
#define QLIGHT_DRAW_H

#include <stdint.h>
#include <stdbool.h>
#include <qlight/light.h>
#include <qlight/mat.h>
#include <qlight/mesh.h>
#include <qlight/raster.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Guard band of the side clip planes, in units of w (NDC). */
#define QL_DRAW_GUARD 64

/* Runs of kept triangles whose row bounds a band tests before the
 * triangles (ql_draw_ctx; 4 bytes of context each). */
#define QL_DRAW_BLOCKS 32

/* ql_draw_params.flags */
#define QL_DRAW_NO_CULL  0x1u   /* draw back faces too */
#define QL_DRAW_NO_DEPTH 0x2u   /* neither test nor write depth */

typedef struct {
    const ql_mesh     *mesh;
    const ql_mat4     *model;      /* model -> world; NULL = identity */
    const ql_mat4     *view;       /* world -> eye; NULL = identity */
    const ql_mat4     *proj;       /* eye -> clip; NULL = identity */
    const ql_scene    *scene;      /* world space; NULL = black */
    const ql_material *material;   /* NULL = black */
    ql_shading         shading;
    unsigned           flags;      /* QL_DRAW_* */
    /* Bounding sphere in model space (ql_mesh_bounds); radius 0: computed
     * by ql_draw_begin (one pass over the positions); negative: no test. */
    ql_vec3            bound_center;
    ql_fix             bound_radius;
    /* PHONG and GOURAUD, optional: scene + material prepared with
     * ql_shade_prepare (once per frame); a usable one lights the Phong
     * pixels, or the Gouraud vertices, with ql_shade_fast (light.h's
     * accuracy: within 3 levels in 8 bits of ql_shade) instead of
     * ql_shade.  NULL (zero) or unusable: the exact ql_shade.  FLAT
     * ignores it. */
    const ql_shade_prep *prep;
} ql_draw_params;

/* One vertex of the per-frame vertex buffer (36 bytes). */
typedef struct {
    int32_t  x, y;        /* screen, 1/16 px */
    uint16_t z;           /* depth */
    uint8_t  clip;        /* QL_CLIP_* outcode: non-zero takes the clipping path */
    uint8_t  used;        /* internal: referenced by a visible triangle */
    ql_vec3  a;           /* FLAT, PHONG: world position; GOURAUD: colour r, g, b */
    ql_vec3  n;           /* PHONG: unit world normal */
} ql_draw_vertex;

/* A triangle the vertex pass kept (front-facing or not culled, on screen):
 * its number in the mesh and its screen rows [row0, row1).  The pass stores
 * the kept triangles in mesh order, so a band scans only those. */
typedef struct {
    uint32_t tri;
    int16_t  row0, row1;
} ql_draw_tri;

/* The state of one mesh draw for one frame: caller-owned, filled by ql_draw_begin. */
typedef struct {
    ql_draw_params  p;
    ql_mat4         mvp;          /* model -> clip */
    ql_mat4         model;        /* model -> world */
    ql_mat3         normal;       /* inverse-transpose of model's 3x3, scaled */
    ql_viewport     vp;
    ql_draw_vertex *verts;        /* NULL: per-band vertex work */
    ql_draw_tri    *tris;
    uint32_t        vertex_count, triangle_count;
    bool            visible;      /* false: rejected whole, draws nothing */
    bool            ready;        /* ql_draw_begin succeeded */
    /* Figures of the vertex pass (for benchmarks and tests). */
    uint32_t        tris_visible; /* triangles kept by the vertex pass (entries of tris) */
    uint32_t        tris_clipped; /* triangles taking the clipping path */
    bool            mvp_small, model_small;   /* internal: fast exact transform rows */
    bool            mvp_tiny, model_tiny;     /* internal: 32-bit-only rows (elements < 64) */
    ql_split16      mvp_split[16], model_split[12];   /* internal */
    uint8_t        *memo;         /* per-band work: 2 bits a vertex (or a byte: memo_rows), or NULL */
    uint32_t        memo_bytes;
    bool            memo_rows;    /* internal: memo keeps each vertex's screen row for the frame */
    uint8_t         memo_shift;   /* internal: rows per memo step, log2 */
    ql_draw_vertex *cache;        /* per-band work: vertex cache, or NULL */
    uint32_t       *cache_tags;   /* vertex number + 1 per slot (0 = empty) */
    uint32_t        cache_mask;   /* slots - 1 */
    bool            gouraud_fast; /* internal: Gouraud vertices lit by ql_shade_fast */
    bool            normal_tiny;  /* internal: normal elements below 2^22 (fast rows) */
    ql_split16      normal_split[12];   /* internal: rows of normal, 4 a row (4th zero) */
    uint8_t         tri_sub;      /* internal: sub-runs of 2^tri_sub kept triangles (0: none) */
    /* internal: the vertex pass's kept triangles in QL_DRAW_BLOCKS runs of
     * block_tris (0: none, else a multiple of 2^tri_sub), with each run's
     * screen rows [row0, row1); the sub-runs' rows are stored in tris after
     * the kept triangles */
    uint32_t        block_tris;
    int16_t         block_row0[QL_DRAW_BLOCKS], block_row1[QL_DRAW_BLOCKS];
    uint32_t       *carry;        /* set-ups carried between bands (ql_draw_set_carry), or NULL */
    uint32_t        carry_words;
} ql_draw_ctx;

/* ql_draw_begin results */
#define QL_DRAW_OK         0
#define QL_DRAW_ERR_PARAM -1    /* NULL ctx/params/mesh, bad screen size or shading */
#define QL_DRAW_ERR_MESH  -2    /* counts beyond the index type, NULL arrays */
#define QL_DRAW_ERR_SMALL -3    /* buffers smaller than the mesh: per-band work is used */

/**
 * Set up a mesh draw for a width x height screen: matrices, the normal
 * matrix, whole-mesh rejection and (with buffers) the per-frame vertex pass.
 * @param ctx     caller's context (overwritten)
 * @param p       what to draw (copied; the mesh and scene must stay valid
 *                until the last ql_draw_band of the frame)
 * @param width, height  the screen, 1 .. QL_SCREEN_MAX
 * @param verts   vertex buffer of vert_cap entries, or NULL for per-band work
 * @param vert_cap  entries in verts (>= mesh vertex_count)
 * @param tris    triangle buffer of tri_cap entries (>= triangle_count), or NULL;
 *                all tri_cap entries are the context's until the frame ends
 *                (the kept triangles first, then, where room is left, the
 *                row bounds of runs of them)
 * @return QL_DRAW_OK; QL_DRAW_ERR_SMALL (ctx usable, per-band work);
 *         QL_DRAW_ERR_PARAM / QL_DRAW_ERR_MESH (ctx draws nothing)
 */
int ql_draw_begin(ql_draw_ctx *ctx, const ql_draw_params *p, int32_t width, int32_t height,
                  ql_draw_vertex *verts, uint32_t vert_cap, ql_draw_tri *tris, uint32_t tri_cap);

/**
 * Draw the mesh set up by ql_draw_begin into one band (of the same screen
 * size; another size draws nothing).  Bands may come in any order and any
 * height: together they give the full frame's pixels bit for bit.
 * @return the pixels its triangles cover in the band (before the depth
 *         test), as ql_raster_triangle counts them
 */
uint32_t ql_draw_band(const ql_draw_ctx *ctx, const ql_band *band);

/* Bytes of the per-band memo for a mesh of n vertices (2 bits a vertex). */
#define QL_DRAW_MEMO_BYTES(n) (((n) + 3u) / 4u)
/* Bytes of the frame-long row memo for a mesh of nv vertices and nt
 * triangles: a byte a vertex and two a run of QL_DRAW_MEMO_RUN triangles. */
#define QL_DRAW_MEMO_RUN 16u
#define QL_DRAW_MEMO_ROWS_BYTES(nv, nt) ((nv) + 2u * (((nt) + QL_DRAW_MEMO_RUN - 1u) / QL_DRAW_MEMO_RUN))

/**
 * Give per-band vertex work a small scratch buffer in which the bands
 * remember which vertices lie wholly above or below them, so a band tests
 * each vertex once instead of once per triangle corner.  Two sizes:
 *  - QL_DRAW_MEMO_BYTES(vertex_count) bytes (2 bits a vertex, 497 for the
 *    64 x 32 sphere): each band works its vertices out again;
 *  - QL_DRAW_MEMO_ROWS_BYTES(vertex_count, triangle_count) bytes or more
 *    (a byte a vertex and two a run of 16 triangles: 2,482 for the sphere):
 *    each vertex's screen row (in steps of one row up to 253 rows, of a
 *    power of two rows on taller screens) and each run's range of rows are
 *    worked out once a frame, by the first band that needs them; a band
 *    then passes over the runs that cannot reach it and sorts the other
 *    triangles out with three byte compares.  The mesh's positions and
 *    indices must not change during the frame (as for the vertex cache).
 * Optional (NULL or too small: none); the same pixels either way (a
 * vertex is only ever taken for above or below a band with two rows to
 * spare, and only when it lies inside every clip plane: a clipped
 * triangle is drawn on every band).  Call after ql_draw_begin (which forgets it; ql_draw_set_memo
 * clears the buffer); the buffer must stay valid while drawing, and
 * ql_draw_band writes to it.
 */
void ql_draw_set_memo(ql_draw_ctx *ctx, uint8_t *memo, uint32_t bytes);

/**
 * Give per-band vertex work a direct-mapped vertex cache: `slots` entries
 * (a power of two; others are rounded down) of transformed, projected and
 * lit vertices, kept across the bands of the frame, so a vertex shared by
 * several triangles is not redone for each.  sizeof(ql_draw_vertex) + 4
 * bytes a slot (40: 64 slots are 2.5 KB).  Optional (NULL: none); same
 * pixels either way.  Call after ql_draw_begin (which forgets any cache).
 */
void ql_draw_set_cache(ql_draw_ctx *ctx, ql_draw_vertex *slots, uint32_t *tags, uint32_t count);

/**
 * Give the per-frame vertex pass's bands a buffer in which a triangle that
 * goes on below a band keeps its set-up (sorted vertices, attribute planes:
 * all but its edges) for the band below, which starts walking it there
 * instead of setting it up again: about a third of the set-ups of a
 * 240 x 240 frame in 16-line bands.  Each band reads what the band above
 * stored and stores its own in the other half, so the bands must come top
 * to bottom, one after the other (as ql_frame_render gives them); any other
 * band, or one of another format, simply starts afresh.  A set-up takes 31
 * words (Gouraud), 18 (flat), 42 (Phong) or 16 + 10 a per-pixel vector + 3
 * a directional light + 3 for a viewer at infinity (prepared Phong: 46 for
 * one point light and a local viewer); a half stores while a largest entry
 * (71 words) still fits, the rest are set up again below.  In 16-line
 * bands 4,096 words (16 KB) carry every Gouraud and flat set-up of the
 * sphere scene at 240 x 240 and the teapot at 320 x 240, and 8,192 every
 * Phong one.  Optional (NULL, or fewer than QL_DRAW_CARRY_MIN words:
 * none); the same pixels either way, provided the mesh's arrays, the scene,
 * the material, params.prep and the bands' gamma table do not change
 * during the frame (a triangle whose indices changed is set up afresh).
 * Call after ql_draw_begin (which forgets it); one buffer per context; it
 * must stay valid while drawing.  With a carry buffer, ql_draw_band writes
 * to it: do not draw bands of one context from two threads or cores at
 * once (without one, ql_draw_band only reads the context).
 */
#define QL_DRAW_CARRY_MIN 256u
void ql_draw_set_carry(ql_draw_ctx *ctx, uint32_t *words, uint32_t count);

/* What the carry buffer did since ql_draw_set_carry (for tests and benchmarks). */
typedef struct {
    uint32_t reused;   /* triangles walked from a carried set-up */
    uint32_t stored;   /* set-ups stored for the band below */
    uint32_t dropped;  /* set-ups not stored: the half was full */
} ql_draw_carry_figures;
void ql_draw_get_carry_figures(const ql_draw_ctx *ctx, ql_draw_carry_figures *out);

/**
 * Snapped screen position of vertex i from the vertex pass (for the
 * double-precision reference).  Needs a context with a vertex buffer.
 * @return 0, or -1 when unavailable (no buffer, i out of range, or the
 *         vertex lies outside a clip plane: its triangles are clipped)
 */
int ql_draw_vertex_screen(const ql_draw_ctx *ctx, uint32_t i, ql_screen_pos *out);

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_DRAW_H */
