/*
 * src/draw.c - the draw call (see qlight/draw.h).
 *
 * Both ways of doing the vertex work call the same two functions per
 * vertex, ql__vpos (clip position, outcode, snapped screen position) and
 * ql__vattr (world position, normal, Gouraud colour), and walk the
 * triangles in index order, so the per-band path and the vertex-buffer
 * path give the same pixels bit for bit, and so do bands of any height.
 */
#include <qlight/draw.h>
#include "ql_geom.h"
#include "ql_raster.h"

#define QL__GUARD_FIX ((ql_fix)QL_DRAW_GUARD * QL_FIX_ONE)
/* The largest screen coordinate (subpixels) of a clipped vertex. */
#define QL__GUARD_SUB ((int32_t)1 << 25)

/* Shortest sub-run of kept triangles (2^QL__SUB_MIN) the vertex pass makes. */
#ifndef QL__SUB_MIN
#define QL__SUB_MIN 3
#endif

/* The 32-bit-only rows (ql__xform_t) where 64-bit products are library
 * calls (armv6-m); with a 64-bit multiply instruction the fast ql__row4
 * path is shorter.  The same bits either way. */
#define QL__TINY_ROWS (!QL_CONFIG_WIDE_MUL)

/* Outcode against near, far and the guard band (exact; the same planes
 * ql_clip_triangle uses). */
static unsigned ql__outcode(ql_vec4 v)
{
    unsigned code = 0;
    int64_t gw;
    /* Common case in 32 bits: |x|, |y|, |z| <= 2^30 and |w| < 2^24, so
     * |64 w| < 2^30 and no sum below leaves int32.  Same planes, same bits. */
    if (ql__small30(v.x) && ql__small30(v.y) && ql__small30(v.z) &&
        (uint32_t)v.w + 0x01000000u < 0x02000000u) {
        int32_t g = v.w * QL_DRAW_GUARD;
        if (v.z + v.w < 0) code |= QL_CLIP_NEAR;
        if (v.w - v.z < 0) code |= QL_CLIP_FAR;
        if (g + v.x < 0) code |= QL_CLIP_LEFT;
        if (g - v.x < 0) code |= QL_CLIP_RIGHT;
        if (g + v.y < 0) code |= QL_CLIP_BOTTOM;
        if (g - v.y < 0) code |= QL_CLIP_TOP;
        return code;
    }
    gw = (int64_t)v.w * QL_DRAW_GUARD;
    if ((int64_t)v.z + v.w < 0) code |= QL_CLIP_NEAR;
    if ((int64_t)v.w - v.z < 0) code |= QL_CLIP_FAR;
    if (gw + v.x < 0) code |= QL_CLIP_LEFT;
    if (gw - v.x < 0) code |= QL_CLIP_RIGHT;
    if (gw + v.y < 0) code |= QL_CLIP_BOTTOM;
    if (gw - v.y < 0) code |= QL_CLIP_TOP;
    return code;
}

static bool ql__p_small(ql_vec3 p)
{
    return ql__small30(p.x) && ql__small30(p.y) && ql__small30(p.z);
}

/*
 * `rows` rows of a split matrix (4 entries a row) applied to *pp, into out:
 * ql__row_small's values (ql_geom.h: m[0] x + m[1] y + m[2] z + m[3] in
 * Q16, exact, rounded once), from three 32-bit products a term instead of
 * four: with m = mh 2^16 + ml and p = ph 2^16 + pl,
 * m p / 2^16 = mh p + ml ph + ml pl / 2^16, where |mh p| < 2^28 and
 * |ml ph| < 2^22 for |m|, |p| < 2^22, and the three ml pl < 2^32 are
 * summed with their carries.  The same bits.  false (out untouched) when a
 * coordinate of p is not below 2^22 in magnitude.  One call a vertex: the
 * split of p is shared by the rows.  The translation is always added (the
 * 3 x 3 normal matrix's split has zero fourth entries): four arguments,
 * all in registers.
 */
static inline bool ql__xform_rows(const ql__split *m, unsigned rows, unsigned step, const ql_vec3 *pp,
                                  int32_t *out)
{
    ql__split s0, s1, s2;
    ql_vec3 p = *pp;
    unsigned i;
    if (!(ql__small22(p.x) && ql__small22(p.y) && ql__small22(p.z)))
        return false;
    s0 = ql__split16(p.x);
    s1 = ql__split16(p.y);
    s2 = ql__split16(p.z);
    for (i = 0; i < rows; i++, m += step) {
        uint32_t l0 = m[0].l, l1 = m[1].l, l2 = m[2].l;
        uint32_t c0 = l0 * s0.l, c1 = l1 * s1.l, c2 = l2 * s2.l;
        int32_t a = m[0].h * p.x + m[1].h * p.y + m[2].h * p.z +
                    (int32_t)l0 * s0.h + (int32_t)l1 * s1.h + (int32_t)l2 * s2.h;
        /* c0 + c1 + c2 = cy 2^32 + cs, cy <= 2 (the carries) */
        uint32_t c01 = c0 + c1, cs = c01 + c2;
        uint32_t cy = (c01 < c0 ? 1u : 0u) + (cs < c01 ? 1u : 0u);
        int32_t q;
        uint32_t r;
        a += m[3].h * 65536 + (int32_t)m[3].l;   /* zero in normal_split */
        q = a + (int32_t)(cy << 16) + (int32_t)(cs >> 16);
        r = cs & 0xFFFFu;
        out[i] = q + (r > 0x8000u || (r == 0x8000u && q >= 0) ? 1 : 0);
    }
    return true;
}

/* Consecutive rows (4 entries apart). */
static bool ql__xform_t(const ql__split *m, unsigned rows, const ql_vec3 *pp, int32_t *out)
{
    return ql__xform_rows(m, rows, 4, pp, out);
}

/* The clip-space position of *pp and its outcode (out->clip). */
static inline void ql__vpos_clip(const ql_draw_ctx *c, const ql_vec3 *pp, ql_vec4 *qo, ql_draw_vertex *out)
{
    int32_t t[4];
    ql_vec4 q;
    if (QL__TINY_ROWS && c->mvp_tiny && ql__xform_t(c->mvp_split, 4, pp, t)) {
        q.x = t[0];
        q.y = t[1];
        q.z = t[2];
        q.w = t[3];
    } else {
        ql_vec3 p = *pp;
        bool fast = c->mvp_small && ql__p_small(p);
        q.x = ql__row4(c->mvp.m[0], p.x, p.y, p.z, fast);
        q.y = ql__row4(c->mvp.m[1], p.x, p.y, p.z, fast);
        q.z = ql__row4(c->mvp.m[2], p.x, p.y, p.z, fast);
        q.w = ql__row4(c->mvp.m[3], p.x, p.y, p.z, fast);
    }
    out->clip = (uint8_t)ql__outcode(q);
    *qo = q;
}

static void ql__vpos(const ql_draw_ctx *c, uint32_t vi, ql_vec4 *clip, ql_draw_vertex *out)
{
    ql_vec4 q;
    ql__vpos_clip(c, &c->p.mesh->positions[vi], &q, out);
    if (out->clip == 0) {
        ql_screen_pos s = ql_viewport_map(&c->vp, q);
        out->x = s.x;
        out->y = s.y;
        out->z = (uint16_t)s.depth;
    } else {
        out->x = out->y = 0;
        out->z = 0;
    }
    if (clip)
        *clip = q;
}

static ql_vec3 ql__vnormal(const ql_draw_ctx *c, uint32_t vi)
{
    ql_vec3 zero = { 0, 0, 0 };
    ql_vec3 n;
    int32_t t[3];
    if (!c->p.mesh->normals)
        return zero;
    n = c->p.mesh->normals[vi];
    /* The normal matrix is scaled to elements of at most 2^16 (always
     * tiny) and mesh normals are about unit length: 32-bit rows, the same
     * bits as ql_mat3_transform. */
    if (QL__TINY_ROWS && c->normal_tiny && ql__xform_t(c->normal_split, 3, &c->p.mesh->normals[vi], t)) {
        ql_vec3 o;
        o.x = t[0];
        o.y = t[1];
        o.z = t[2];
        return o;
    }
    if (!QL__TINY_ROWS && c->normal_tiny) {
        /* elements below 2^22: ql_mat3_transform's fast rows without its
         * per-call checks of the matrix */
        bool fast = ql__p_small(n);
        ql_vec3 o;
        o.x = ql__row3(c->normal.m[0], n.x, n.y, n.z, fast);
        o.y = ql__row3(c->normal.m[1], n.x, n.y, n.z, fast);
        o.z = ql__row3(c->normal.m[2], n.x, n.y, n.z, fast);
        return o;
    }
    return ql_mat3_transform(&c->normal, n);
}

static void ql__vattr(const ql_draw_ctx *c, uint32_t vi, ql_draw_vertex *out)
{
    ql_vec3 p = c->p.mesh->positions[vi], world;
    int32_t t[3];
    if (QL__TINY_ROWS && c->model_tiny && ql__xform_t(c->model_split, 3, &c->p.mesh->positions[vi], t)) {
        world.x = t[0];
        world.y = t[1];
        world.z = t[2];
    } else {
        bool fast = c->model_small && ql__p_small(p);
        world.x = ql__row4(c->model.m[0], p.x, p.y, p.z, fast);
        world.y = ql__row4(c->model.m[1], p.x, p.y, p.z, fast);
        world.z = ql__row4(c->model.m[2], p.x, p.y, p.z, fast);
    }
    switch (c->p.shading) {
    case QL_SHADE_GOURAUD: {
        /* params.prep (usable) lights the vertices with ql_shade_fast, the
         * scaling taken from the vertex alone; else the exact ql_shade. */
        ql_rgb rgb = c->gouraud_fast ? ql_shade_fast(c->p.prep, 0, world, ql__vnormal(c, vi))
                                     : ql_shade(c->p.scene, c->p.material, world, ql__vnormal(c, vi));
        out->a.x = rgb.r;
        out->a.y = rgb.g;
        out->a.z = rgb.b;
        break;
    }
    case QL_SHADE_PHONG:
        out->a = world;
        out->n = ql_vec3_normalize(ql__vnormal(c, vi));
        break;
    default:
        out->a = world;
        break;
    }
}

/* The fields of a raster vertex the shading mode reads; r's other fields
 * must already be zero (the callers zero their vertices once, not per
 * triangle: a raster vertex is 48 bytes). */
static inline void ql__to_raster(ql_shading sh, const ql_draw_vertex *d, ql_raster_vertex *r)
{
    r->x = d->x;
    r->y = d->y;
    r->z = d->z;
    if (sh == QL_SHADE_GOURAUD) {
        r->color.r = d->a.x;
        r->color.g = d->a.y;
        r->color.b = d->a.z;
    } else if (sh == QL_SHADE_PHONG) {
        r->pos = d->a;
        r->normal = d->n;
    }
}

/* Exact sign of x1 y2 - x2 y1 for any int32 differences (kept out of
 * line: the common case below needs none of its 64-bit work). */
static QL_NOINLINE int ql__area_sign_wide(int32_t x1, int32_t y1, int32_t x2, int32_t y2)
{
    ql__acc acc = { 0, 0 };
    bool neg;
    uint64_t m;
    ql__acc_mul(&acc, x1, y2);
    ql__acc_mul(&acc, -ql__sat_mag32(ql__uabs_c(x2), x2 < 0), y1);
    m = ql__acc_mag(&acc, &neg);
    return m == 0 ? 0 : neg ? -1 : 1;
}

/* Whether the raster would draw the triangle at all: the exact sign of its
 * screen-space signed area (raster.h: < 0 is front), zero never, back
 * faces only with QL_DRAW_NO_CULL. */
static inline bool ql__keep(const ql_draw_vertex *a, const ql_draw_vertex *b, const ql_draw_vertex *d,
                            bool small, bool nocull)
{
    /* Vertices inside the guard band (outcode 0) have |x|, |y| < 2^25: the
     * differences cannot overflow. */
    int32_t x1 = b->x - a->x, y1 = b->y - a->y;
    int32_t x2 = d->x - a->x, y2 = d->y - a->y;
    int32_t ar;
    /* Differences below 2^15 (2048 px; small: the caller knows they are):
     * both products below 2^30, exact in int32. */
    if (small || ((uint32_t)x1 + 0x7FFFu < 0xFFFFu && (uint32_t)y1 + 0x7FFFu < 0xFFFFu &&
        (uint32_t)x2 + 0x7FFFu < 0xFFFFu && (uint32_t)y2 + 0x7FFFu < 0xFFFFu))
        ar = x1 * y2 - x2 * y1;
    else
        ar = ql__area_sign_wide(x1, y1, x2, y2);
    /* front (negative) always; back only without culling; degenerate never */
    return ar < 0 || (ar != 0 && nocull);
}

/* Flat colour: centroid and geometric normal of the world triangle. */
static QL_NOINLINE ql_rgb ql__flat_color(const ql_draw_ctx *c, ql_vec3 p0, ql_vec3 p1, ql_vec3 p2)
{
    ql_fix e1[3] = { ql__subs(p1.x, p0.x), ql__subs(p1.y, p0.y), ql__subs(p1.z, p0.z) };
    ql_fix e2[3] = { ql__subs(p2.x, p0.x), ql__subs(p2.y, p0.y), ql__subs(p2.z, p0.z) };
    uint64_t mag[3];
    bool neg[3];
    unsigned k, bits = 0;
    ql_vec3 n, centre;
    ql_fix cc[3];
    ql_fix q0[3] = { p0.x, p0.y, p0.z }, q1[3] = { p1.x, p1.y, p1.z }, q2[3] = { p2.x, p2.y, p2.z };
    for (k = 0; k < 3; k++) {
        static const unsigned char nx[3] = { 1, 2, 0 }, nn[3] = { 2, 0, 1 };
        ql__acc acc = { 0, 0 };
        unsigned i = nx[k], j = nn[k];
        ql__acc_mul(&acc, e1[i], e2[j]);
        ql__acc_mul(&acc, -ql__sat_mag32(ql__uabs_c(e1[j]), e1[j] < 0), e2[i]);
        mag[k] = ql__acc_mag(&acc, &neg[k]);
        if (ql__bits64(mag[k]) > bits)
            bits = ql__bits64(mag[k]);
    }
    /* Keep 30 significant bits of the largest component (direction only). */
    {
        ql_fix r[3];
        for (k = 0; k < 3; k++) {
            uint64_t v = bits > 30u ? ql__shr64(mag[k], bits - 30u) : mag[k];
            r[k] = neg[k] ? -(ql_fix)(uint32_t)v : (ql_fix)(uint32_t)v;
        }
        n.x = r[0]; n.y = r[1]; n.z = r[2];
    }
    /* Centroid: round(sum / 3) exactly. */
    for (k = 0; k < 3; k++) {
        int64_t s = (int64_t)q0[k] + q1[k] + q2[k];
        bool sn = s < 0;
        uint64_t m = (uint64_t)(sn ? -s : s) + 1u;          /* round(m/3) = floor((m+1)/3) */
        uint32_t hi = (uint32_t)(m >> 32), lo = (uint32_t)m;  /* hi <= 1 */
        /* lo / 3 exactly as a multiply-high (no division helper on armv6-m) */
        uint32_t lq = ql__umulhi(lo, 0xAAAAAAABu) >> 1, lr = lo - 3u * lq;
        uint32_t q = hi * 1431655765u + lq + (lr + hi >= 3u ? 1u : 0u);
        cc[k] = ql__sat_mag32(q, sn);
    }
    centre.x = cc[0]; centre.y = cc[1]; centre.z = cc[2];
    return ql_shade(c->p.scene, c->p.material, centre, n);
}

/* The raster state of the context's draw call into *st. */
static void ql__state(const ql_draw_ctx *c, ql_raster_state *st)
{
    static const ql_raster_state zero;  /* fields added later start neutral */
    *st = zero;
    st->shading = c->p.shading;
    st->depth_test = !(c->p.flags & QL_DRAW_NO_DEPTH);
    st->cull_back = !(c->p.flags & QL_DRAW_NO_CULL);
    st->flat_color.r = st->flat_color.g = st->flat_color.b = 0;
    st->scene = c->p.scene;
    st->material = c->p.material;
    st->prep = c->p.shading == QL_SHADE_PHONG ? c->p.prep : 0;
}

/* b0 a0 + b1 a1 + b2 a2, exact then rounded once. */
static ql_fix ql__bary(const ql_fix b[3], ql_fix a0, ql_fix a1, ql_fix a2)
{
    ql__acc acc = { 0, 0 };
    ql__acc_mul(&acc, b[0], a0);
    ql__acc_mul(&acc, b[1], a1);
    ql__acc_mul(&acc, b[2], a2);
    return ql__acc_q16(&acc);
}

static void ql__clip_vertex(const ql_draw_ctx *c, const ql_clip_vertex *cv,
                            const ql_draw_vertex d[3], ql_raster_vertex *r)
{
    ql_screen_pos s = ql_viewport_map(&c->vp, cv->pos);
    ql_draw_vertex t = { 0 };
    /* Inside the guard band a vertex lies below 2^25 subpixels (64 screens
     * out on the largest screen; tests/test_mat.c measures the clipped
     * scenes' largest); only rounding near w = 0 with huge clip coordinates
     * puts one beyond, and it is clamped there, so ql__raster_tri_guard
     * draws every clipped piece. */
    t.x = s.x < -QL__GUARD_SUB ? -QL__GUARD_SUB : s.x > QL__GUARD_SUB ? QL__GUARD_SUB : s.x;
    t.y = s.y < -QL__GUARD_SUB ? -QL__GUARD_SUB : s.y > QL__GUARD_SUB ? QL__GUARD_SUB : s.y;
    t.z = (uint16_t)s.depth;
    t.a.x = ql__bary(cv->b, d[0].a.x, d[1].a.x, d[2].a.x);
    t.a.y = ql__bary(cv->b, d[0].a.y, d[1].a.y, d[2].a.y);
    t.a.z = ql__bary(cv->b, d[0].a.z, d[1].a.z, d[2].a.z);
    t.n.x = ql__bary(cv->b, d[0].n.x, d[1].n.x, d[2].n.x);
    t.n.y = ql__bary(cv->b, d[0].n.y, d[1].n.y, d[2].n.y);
    t.n.z = ql__bary(cv->b, d[0].n.z, d[1].n.z, d[2].n.z);
    ql__to_raster(c->p.shading, &t, r);
}

/* One band's drawing state, set up once per band: what the triangle loops
 * read, in one place (few live registers on Thumb-1). */
typedef struct {
    ql_raster_vertex      rv[3];    /* zeroed once per band; first: short offsets */
    const ql_draw_ctx    *c;
    const ql_draw_vertex *v;        /* the vertex buffer (NULL: per-band work) */
    const ql_index       *idx;      /* the mesh's indices */
    uint32_t              nt, nv;   /* triangles, vertices that may be read */
    uint32_t              u0, u1;   /* the band's screen rows [u0, u1) */
    ql__bandv             bv;
    ql_raster_state       st;
} ql__band_job;

/* Fan triangle k (2 <= k < n) of the clipped polygon of the clip-space
 * vertices q with attributes d: its vertices 0, k - 1 and k into the
 * band's raster vertices.  Returns n, the polygon's vertex count (nothing
 * written when k >= n).  The polygon lives in this frame alone, so the
 * raster call that draws the triangle does not stack on it; each fan
 * triangle clips again (clipping is exact and deterministic: the same
 * polygon every time), which only triangles crossing a clip plane pay. */
static QL_NOINLINE unsigned ql__clip_fan(ql__band_job *j, const ql_vec4 q[3], const ql_draw_vertex d[3],
                                         unsigned k)
{
    ql_clip_vertex poly[QL_CLIP_MAX_VERTS];
    unsigned n = ql_clip_triangle(q, QL_CLIP_ALL, QL__GUARD_FIX, poly);
    if (k < n) {
        ql__clip_vertex(j->c, &poly[0], d, &j->rv[0]);
        ql__clip_vertex(j->c, &poly[k - 1], d, &j->rv[1]);
        ql__clip_vertex(j->c, &poly[k], d, &j->rv[2]);
    }
    return n;
}

/* A triangle with a vertex outside a clip plane: recompute its vertices
 * from the mesh, clip, and draw the polygon as a fan (through the band's
 * raster vertices).  Kept out of line: its vertices stay off the common
 * path's stack. */
static QL_NOINLINE uint32_t ql__draw_clipped(ql__band_job *j, const uint32_t vi[3])
{
    const ql_draw_ctx *c = j->c;
    ql_draw_vertex d[3];
    ql_vec4 q[3];
    unsigned k;
    uint32_t px = 0;
    for (k = 0; k < 3; k++) {
        ql__vpos(c, vi[k], &q[k], &d[k]);
        d[k].n.x = d[k].n.y = d[k].n.z = 0;
    }
    if (d[0].clip & d[1].clip & d[2].clip)
        return 0;                       /* all outside one plane */
    for (k = 0; k < 3; k++)
        ql__vattr(c, vi[k], &d[k]);
    if (c->p.shading == QL_SHADE_FLAT)
        j->st.flat_color = ql__flat_color(c, d[0].a, d[1].a, d[2].a);
    for (k = 2; k < ql__clip_fan(j, q, d, k); k++)
        px += ql__raster_tri_guard(&j->bv, &j->st, &j->rv[0], &j->rv[1], &j->rv[2]);
    return px;
}

static bool ql__band_ok(const ql_draw_ctx *c, const ql_band *band)
{
    return c && c->ready && band && band->width == c->vp.width && band->height == c->vp.height;
}

/* Model-space frustum test of the bounding sphere: false when outside a plane. */
static bool ql__sphere_visible(const ql_mat4 *m, ql_vec3 ctr, ql_fix radius)
{
    int plane;
    if (radius < 0)
        return true;
    for (plane = 0; plane < 6; plane++) {
        int row = plane >> 1;
        ql_fix pl[4];
        int k;
        bool sat = false;
        for (k = 0; k < 4; k++) {
            int64_t v = (plane & 1) ? (int64_t)m->m[3][k] - m->m[row][k]
                                    : (int64_t)m->m[3][k] + m->m[row][k];
            if (v > INT32_MAX || v < -INT32_MAX)
                sat = true;
            pl[k] = ql__sat64(v);
        }
        if (sat)
            continue;                   /* cannot judge exactly: keep */
        {
            ql__acc acc = { 0, 0 };
            ql_vec3 nrm = { pl[0], pl[1], pl[2] };
            ql_fix len = ql_vec3_length(nrm);
            uint64_t reach, dist;
            bool neg;
            ql__acc_mul(&acc, pl[0], ctr.x);
            ql__acc_mul(&acc, pl[1], ctr.y);
            ql__acc_mul(&acc, pl[2], ctr.z);
            ql__acc_add16(&acc, pl[3]);
            dist = ql__acc_mag(&acc, &neg);     /* Q32 */
            if (len >= QL_FIX_MAX - 2)
                continue;
            reach = ql__umul64((uint32_t)radius, (uint32_t)(len + 2));   /* Q32 */
            if (neg && dist > reach)
                return false;
        }
    }
    return true;
}

int ql_draw_begin(ql_draw_ctx *ctx, const ql_draw_params *p, int32_t width, int32_t height,
                  ql_draw_vertex *verts, uint32_t vert_cap, ql_draw_tri *tris, uint32_t tri_cap)
{
    ql_mat4 vp;
    const ql_mesh *mesh;
    ql_vec3 bc;
    ql_fix br;
    int rc = QL_DRAW_OK;
    uint32_t i, t, nvx;
    int32_t xmin = INT32_MAX, xmax = INT32_MIN, ymin = INT32_MAX, ymax = INT32_MIN;
    if (!ctx)
        return QL_DRAW_ERR_PARAM;
    ctx->ready = false;
    ctx->visible = false;
    ctx->verts = 0;
    ctx->tris = 0;
    ctx->vertex_count = ctx->triangle_count = 0;
    ctx->tris_visible = ctx->tris_clipped = 0;
    ctx->memo = 0;
    ctx->memo_bytes = 0;
    ctx->memo_rows = false;
    ctx->memo_shift = 0;
    ctx->cache = 0;
    ctx->cache_tags = 0;
    ctx->cache_mask = 0;
    ctx->block_tris = 0;
    ctx->tri_sub = 0;
    ctx->carry = 0;
    ctx->carry_words = 0;
    if (!p || !p->mesh || width < 1 || height < 1 || width > QL_SCREEN_MAX || height > QL_SCREEN_MAX ||
        (p->shading != QL_SHADE_FLAT && p->shading != QL_SHADE_GOURAUD && p->shading != QL_SHADE_PHONG))
        return QL_DRAW_ERR_PARAM;
    mesh = p->mesh;
    if (mesh->vertex_count > QL_MESH_MAX_VERTICES || mesh->triangle_count > QL_MESH_MAX_TRIANGLES ||
        (mesh->vertex_count && !mesh->positions) || (mesh->triangle_count && !mesh->indices))
        return QL_DRAW_ERR_MESH;
    ctx->p = *p;
    ctx->vp.width = width;
    ctx->vp.height = height;
    ctx->vertex_count = mesh->vertex_count;
    ctx->triangle_count = mesh->triangle_count;
    if (p->model) ctx->model = *p->model; else ql_mat4_identity(&ctx->model);
    if (p->proj) vp = *p->proj; else ql_mat4_identity(&vp);
    if (p->view) ql_mat4_mul(&vp, &vp, p->view);
    ql_mat4_mul(&ctx->mvp, &vp, &ctx->model);
    (void)ql_mat4_normal_matrix(&ctx->normal, &ctx->model);
    ctx->gouraud_fast = p->shading == QL_SHADE_GOURAUD && p->prep && p->prep->usable;
    ctx->normal_tiny = true;
    for (i = 0; i < 12; i++) {
        int32_t e = (i & 3) == 3 ? 0 : ctx->normal.m[i >> 2][i & 3];
        ctx->normal_split[i] = ql__split16(e);
        if (!ql__small22(e)) ctx->normal_tiny = false;
    }
    ctx->mvp_small = ql__all_small(&ctx->mvp.m[0][0], 16);
    ctx->model_small = ql__all_small(&ctx->model.m[0][0], 12);
    ctx->mvp_tiny = ctx->model_tiny = true;
    for (i = 0; i < 16; i++) {
        int32_t e = ctx->mvp.m[i >> 2][i & 3];
        ctx->mvp_split[i] = ql__split16(e);
        if (!ql__small22(e)) ctx->mvp_tiny = false;
        if (i < 12) {
            e = ctx->model.m[i >> 2][i & 3];
            ctx->model_split[i] = ql__split16(e);
            if (!ql__small22(e)) ctx->model_tiny = false;
        }
    }
    ctx->ready = true;

    bc = p->bound_center;
    br = p->bound_radius;
    if (br == 0 && ql_mesh_bounds(mesh, &bc, &br) != 0)
        return QL_DRAW_OK;              /* no vertices: nothing to draw */
    ctx->visible = ql__sphere_visible(&ctx->mvp, bc, br);
    if (!ctx->visible)
        return QL_DRAW_OK;

    if (!verts && !tris)
        return QL_DRAW_OK;
    if (!verts || !tris || vert_cap < mesh->vertex_count || tri_cap < mesh->triangle_count)
        return QL_DRAW_ERR_SMALL;       /* per-band work */

    /* The per-frame vertex pass: positions, then triangles (winding and
     * screen rows, which read y only), then the attributes of the vertices
     * that visible triangles use. */
    nvx = mesh->vertex_count;
    for (i = 0; i < nvx; i++) {
        ql_draw_vertex *e = &verts[i];
        ql__vpos(ctx, i, 0, e);
        e->used = 0;
        if (e->clip == 0) {
            if (e->x < xmin) xmin = e->x;
            if (e->x > xmax) xmax = e->x;
            if (e->y < ymin) ymin = e->y;
            if (e->y > ymax) ymax = e->y;
        }
    }
    {
        const ql_index *ix = mesh->indices;
        uint32_t ntri = mesh->triangle_count, kept = 0, clipped = 0;
        /* Vertices inside the guard band have |x|, |y| < 2^25.  When the
         * unclipped ones span less than 2^15 (2048 px) both ways, every
         * edge difference does too and the winding products fit int32
         * (ql__keep's test without its range checks). */
        bool small = xmin > xmax || ((uint32_t)(xmax - xmin) < 0x8000u && (uint32_t)(ymax - ymin) < 0x8000u);
        bool nocull = (p->flags & QL_DRAW_NO_CULL) != 0;
        for (t = 0; t < ntri; t++, ix += 3) {
            uint32_t a = ix[0], b = ix[1], d = ix[2];
            ql_draw_vertex *pa, *pb, *pd;
            int32_t r0 = 0, r1 = height;
            if (a >= nvx || b >= nvx || d >= nvx)
                continue;
            pa = verts + a; pb = verts + b; pd = verts + d;
            if (pa->clip | pb->clip | pd->clip) {
                if (pa->clip & pb->clip & pd->clip)
                    continue;
                clipped++;              /* clipped later, on every band (full rows) */
            } else {
                int32_t lo, hi;
                if (!ql__keep(pa, pb, pd, small, nocull))
                    continue;
                /* ql_raster_rows' rows (those whose centre 16 r + 8 lies
                 * in [lo, hi), clipped to [0, height]), in 32 bits: inside
                 * the guard band |y| < 2^25, so floor((y + 7) / 16) is a
                 * shift of y + 7 + 2^30 > 0. */
                lo = pa->y < pb->y ? pa->y : pb->y;
                hi = pa->y ^ pb->y ^ lo;
                if (pd->y < lo) lo = pd->y;
                if (pd->y > hi) hi = pd->y;
                r0 = (int32_t)(((uint32_t)(lo + 7) + 0x40000000u) >> 4) - 0x04000000;
                r1 = (int32_t)(((uint32_t)(hi + 7) + 0x40000000u) >> 4) - 0x04000000;
                if (r0 < 0) r0 = 0;
                if (r1 > height) r1 = height;
                if (r0 >= r1)
                    continue;
                pa->used = pb->used = pd->used = 1;
            }
            tris[kept].tri = t;
            tris[kept].row0 = (int16_t)r0;
            tris[kept].row1 = (int16_t)r1;
            kept++;
        }
        ctx->tris_visible = kept;
        ctx->tris_clipped = clipped;
    }
    for (i = 0; i < nvx; i++)
        if (verts[i].used)
            ql__vattr(ctx, i, &verts[i]);
    /* Row bounds of runs of consecutive kept triangles: a band skips the
     * runs it cannot touch instead of testing each triangle (meshes come
     * in rows or patches, so a band meets few runs).  When the rest of the
     * triangle buffer has room (culling keeps about half), the runs are cut
     * into sub-runs of 2^sub triangles whose rows are stored there, one
     * entry each, so a band tests the sub-runs of the runs it meets and the
     * triangles of the sub-runs it meets. */
    {
        uint32_t n = ctx->tris_visible, room = tri_cap - n;
        uint32_t bt = (n + QL_DRAW_BLOCKS - 1u) / QL_DRAW_BLOCKS, b, j, ns;
        unsigned sub;
        for (sub = QL__SUB_MIN; ((uint32_t)1 << sub) < bt; sub++)
            if (((n - 1u) >> sub) + 1u <= room)
                break;
        if (((uint32_t)1 << sub) >= bt)
            sub = 0;                    /* runs too short, or no room */
        ns = sub ? ((n - 1u) >> sub) + 1u : 0u;
        for (j = 0; j < ns; j++) {
            uint32_t k = j << sub, end = n - k > ((uint32_t)1 << sub) ? k + ((uint32_t)1 << sub) : n;
            int16_t lo = tris[k].row0, hi = tris[k].row1;
            for (k++; k < end; k++) {
                if (tris[k].row0 < lo) lo = tris[k].row0;
                if (tris[k].row1 > hi) hi = tris[k].row1;
            }
            tris[n + j].tri = j << sub;
            tris[n + j].row0 = lo;
            tris[n + j].row1 = hi;
        }
        if (sub)
            bt = ((bt - 1u) | (((uint32_t)1 << sub) - 1u)) + 1u;   /* whole sub-runs */
        ctx->tri_sub = (uint8_t)sub;
        ctx->block_tris = bt;
        for (b = 0; bt && b * bt < n; b++) {
            /* from the sub-runs' rows when there are some */
            const ql_draw_tri *e = sub ? tris + n : tris;
            uint32_t k = b * bt, end = k + bt < n ? k + bt : n;
            int16_t lo, hi;
            if (sub) {
                k >>= sub;
                end = ((end - 1u) >> sub) + 1u;
            }
            lo = e[k].row0;
            hi = e[k].row1;
            for (k++; k < end; k++) {
                if (e[k].row0 < lo) lo = e[k].row0;
                if (e[k].row1 > hi) hi = e[k].row1;
            }
            ctx->block_row0[b] = lo;
            ctx->block_row1[b] = hi;
        }
    }
    ctx->verts = verts;
    ctx->tris = tris;
    return rc;
}

/* The clip-space y and w of the vertex at *pp (the rows ql__vpos
 * computes, the same bits); false when they do not place its triangles
 * (w <= 0, a saturated value, or outside a clip plane: a clipped
 * triangle's pieces are made in clip space, where Q16 rounding near a
 * small w moves them by many rows, so the band tests leave such triangles
 * to every band, as the per-frame vertex pass does). */
static bool ql__vertex_yw(const ql_draw_ctx *c, const ql_vec3 *pp, ql_fix *yc_out, ql_fix *w_out)
{
    ql_vec4 q;
    ql_draw_vertex d;
    ql__vpos_clip(c, pp, &q, &d);
    *yc_out = q.y;
    *w_out = q.w;
    return d.clip == 0 && !(q.w <= 0 || q.y == QL_FIX_MAX || q.y == QL_FIX_MIN || q.w == QL_FIX_MAX);
}

/* Division-free test: 1 when the vertex projects at least 2 rows above
 * band row y0, 2 when at least 2 rows below row y1, 0 otherwise (or when
 * ql__vertex_yw cannot place it). */
static unsigned ql__band_side(const ql_draw_ctx *c, const ql_vec3 *pp, int32_t y0, int32_t y1)
{
    ql_fix yc, w;
    int32_t H = c->vp.height;
    if (!ql__vertex_yw(c, pp, &yc, &w))
        return 0;
    /* screen row sy = (1 - yc/w) H / 2:  sy < K  <=>  (w - yc) H - 2 K w < 0. */
    {
        int k;
        bool small = ql__small30(w) && ql__small30(yc);
        /* |w - yc| < 2^31: (w - yc) H once for both tests */
        uint64_t base = small ? ql__smul_mod(w - yc, H) : 0u;
        for (k = 0; k < 2; k++) {
            int32_t k2 = k == 0 ? 2 * (y0 - 2) : 2 * (y1 + 2);
            bool neg;
            uint64_t mag;
            if (small) {
                /* products below 2^46: exact in modular 64 bits */
                uint64_t sum = base + ql__smul_mod(w, -k2);
                neg = (sum >> 63) != 0;
                mag = sum;
            } else {
                ql__acc a = { 0, 0 };
                ql__acc_mul(&a, w, H);
                ql__acc_mul(&a, yc, -H);
                ql__acc_mul(&a, w, -k2);
                mag = ql__acc_mag(&a, &neg);
            }
            if (k == 0 && neg && mag)
                return 1;
            if (k == 1 && !neg && mag)
                return 2;
        }
    }
    return 0;
}


/* A triangle whose vertices are all inside the clip planes. */
static uint32_t ql__draw_tri(ql__band_job *j, const ql_draw_vertex *a, const ql_draw_vertex *b,
                             const ql_draw_vertex *d)
{
    ql_shading sh = j->st.shading;
    if (sh == QL_SHADE_FLAT)
        j->st.flat_color = ql__flat_color(j->c, a->a, b->a, d->a);
    ql__to_raster(sh, a, &j->rv[0]);
    ql__to_raster(sh, b, &j->rv[1]);
    ql__to_raster(sh, d, &j->rv[2]);
    return ql__raster_tri_guard(&j->bv, &j->st, &j->rv[0], &j->rv[1], &j->rv[2]);
}

/* Vertex vi through the per-band cache (attributes too when attr). */
static const ql_draw_vertex *ql__cached(const ql_draw_ctx *c, uint32_t vi, bool attr)
{
    /* multiplicative hash: meshes walk rows of vertices with a fixed
     * stride, which a plain vi & mask would map onto the same slots */
    uint32_t slot = ((vi * 0x9E3779B1u) >> 16) & c->cache_mask;
    ql_draw_vertex *e = &c->cache[slot];
    if (c->cache_tags[slot] != vi + 1u) {
        ql__vpos(c, vi, 0, e);
        e->used = 0;
        c->cache_tags[slot] = vi + 1u;
    }
    if (attr && !e->used) {
        ql__vattr(c, vi, e);
        e->used = 1;
    }
    return e;
}

/* Kept triangle ix of the vertex pass.  Its indices are checked again
 * (the mesh may have changed since the vertex pass; nothing is read
 * outside the arrays).  A vertex is marked used only by a kept triangle
 * with all three inside the clip planes, so three used vertices are drawn
 * directly, without a look at their outcodes. */
static uint32_t ql__draw_kept(ql__band_job *j, const ql_index *ix, uint32_t k)
{
    uint32_t nv = j->nv, a = ix[0], b = ix[1], d = ix[2];
    const ql_draw_vertex *pa, *pb, *pd;
    if (a >= nv || b >= nv || d >= nv)
        return 0;
    pa = j->v + a; pb = j->v + b; pd = j->v + d;
    if (pa->used & pb->used & pd->used) {
        uint32_t px;
        if (!j->bv.cy)
            return ql__draw_tri(j, pa, pb, pd);
        /* set up by the band above (the same slot and vertices), or set up
         * here (and maybe kept) */
        j->bv.cid = k;
        j->bv.cvi[0] = a | b << 16;
        j->bv.cvi[1] = d;
        if (!ql__carry_maybe(j->bv.cy, k) || !ql__carry_draw(&j->bv, &j->st, &px))
            px = ql__draw_tri(j, pa, pb, pd);
        j->bv.cid = QL__NOCARRY;        /* (the clipped path keeps nothing) */
        return px;
    }
    if (pa->clip | pb->clip | pd->clip) {
        uint32_t vi[3];
        vi[0] = a; vi[1] = b; vi[2] = d;
        return ql__draw_clipped(j, vi);
    }
    return 0;
}

/* The kept triangles [t, te) whose rows meet the band's, in order. */
static uint32_t ql__band_tris(ql__band_job *j, const ql_draw_tri *t, const ql_draw_tri *te)
{
    uint32_t px = 0, u0 = j->u0, u1 = j->u1;
    for (; t < te; t++) {
        /* stored rows lie in [0, height]: compared as unsigned, they load
         * with short loads on Thumb-1 */
        if ((uint16_t)t->row1 <= u0 || (uint16_t)t->row0 >= u1 || t->tri >= j->nt)
            continue;
        px += ql__draw_kept(j, j->idx + 3u * t->tri, (uint32_t)(t - j->c->tris));
    }
    return px;
}

/* A band from the per-frame vertex buffer: the runs of kept triangles
 * whose rows meet the band's, in order; inside them the sub-runs (when the
 * vertex pass had room for them) whose rows meet the band's; then each of
 * their triangles on its own rows. */
static uint32_t ql__band_buffered(ql__band_job *j)
{
    const ql_draw_ctx *ctx = j->c;
    const ql_draw_tri *tl = ctx->tris, *tn = tl + ctx->tris_visible;
    uint32_t n = ctx->tris_visible, px = 0, blk;
    uint32_t bt = ctx->block_tris ? ctx->block_tris : n;   /* no runs: one */
    uint32_t u0 = j->u0, u1 = j->u1;
    unsigned sub = ctx->tri_sub;
    if (!sub) {
        uint32_t k0;
        for (blk = 0, k0 = 0; k0 < n && blk < QL_DRAW_BLOCKS; blk++, k0 += bt) {
            if (ctx->block_tris && (ctx->block_row1[blk] <= (int32_t)u0 || ctx->block_row0[blk] >= (int32_t)u1))
                continue;
            px += ql__band_tris(j, tl + k0, n - k0 < bt ? tn : tl + k0 + bt);
        }
    } else {
        /* the sub-runs' rows follow the kept triangles, one entry each; a
         * run holds bt >> sub whole sub-runs */
        const ql_draw_tri *sb = tn, *sr = sb, *se = sb + ((n - 1u) >> sub) + 1u;
        uint32_t per = bt >> sub, len = (uint32_t)1 << sub;
        for (blk = 0; sr < se && blk < QL_DRAW_BLOCKS; blk++) {
            const ql_draw_tri *srn = (uint32_t)(se - sr) < per ? se : sr + per;
            if (ctx->block_row1[blk] <= (int32_t)u0 || ctx->block_row0[blk] >= (int32_t)u1) {
                sr = srn;
                continue;
            }
            for (; sr < srn; sr++) {
                const ql_draw_tri *t;
                if ((uint16_t)sr->row1 <= u0 || (uint16_t)sr->row0 >= u1)
                    continue;
                t = tl + ((uint32_t)(sr - sb) << sub);
                px += ql__band_tris(j, t, (uint32_t)(tn - t) < len ? tn : t + len);
            }
        }
    }
    return px;
}

/* The band's memo entry of vertex v (2 bits a vertex: 0 unknown, else
 * band_side + 1), filled on a miss (out of line: the hit stays short). */
static QL_NOINLINE unsigned ql__memo_fill(const ql_draw_ctx *c, uint8_t *memo, uint32_t v, int32_t y0, int32_t y1)
{
    uint8_t *cell = &memo[v >> 2];
    unsigned shift = (v & 3u) * 2u, code = ql__band_side(c, &c->p.mesh->positions[v], y0, y1) + 1u;
    *cell = (uint8_t)(*cell | (code << shift));
    return code;
}

/* ql__band_side of vertex v through the band's memo. */
static inline unsigned ql__memo_side(const ql_draw_ctx *c, uint8_t *memo, uint32_t v, int32_t y0, int32_t y1)
{
    unsigned code = ((unsigned)memo[v >> 2] >> ((v & 3u) * 2u)) & 3u;
    if (code == 0)
        code = ql__memo_fill(c, memo, v, y0, y1);
    return code - 1u;
}

/*
 * The row memo (ql_draw_set_memo with a byte a vertex).  A vertex's entry:
 * 0 not yet known, 1 no row (w <= 0 or saturated: never above or below a
 * band), else 2 + s with s = min(floor(R / g), 253), R = (1 - y/w) H / 2
 * the vertex's screen row (a real number; ql__band_side compares the same
 * R) and g = 2^memo_shift rows.  Negative R counts as s = 0.  So R lies in
 * [s g, (s + 1) g) for s < 253 (below g for s = 0) and at or beyond 253 g
 * for s = 253.  A vertex is above band rows [y0, y1) with two rows to
 * spare (R < y0 - 2) when (s + 1) g <= y0 - 2, and below (R >= y1 + 2)
 * when s g >= y1 + 2: what ql__band_side would say, or nothing.
 */
static QL_NOINLINE unsigned ql__rows_fill(const ql_draw_ctx *c, uint8_t *memo, uint32_t v)
{
    ql_fix yc, w;
    unsigned code = 1u, k;
    if (ql__vertex_yw(c, &c->p.mesh->positions[v], &yc, &w)) {
        /* R / g = t H / (2 w g), t = w - y (below 2^32); both sides below 2^48 */
        int64_t t = (int64_t)w - yc;
        uint32_t q = 0;
        if (t > 0) {
            uint32_t g2 = 2u << c->memo_shift;
            uint64_t n = ql__umul64((uint32_t)t, (uint32_t)c->vp.height);
            uint64_t d = ql__umul64((uint32_t)w, g2);   /* (32-bit products: no 64-bit helper) */
            if (n >= ql__umul64((uint32_t)w, 253u * g2)) {
                q = 253u;
            } else {
                /* floor(n / d) < 253: eight restoring steps */
                uint64_t dk = d << 7;
                for (k = 0; k < 8; k++, dk >>= 1) {
                    q <<= 1;
                    if (n >= dk) {
                        n -= dk;
                        q |= 1u;
                    }
                }
            }
        }
        code = 2u + q;
    }
    memo[v] = (uint8_t)code;
    return code;
}

/* The row memo's entry of vertex v, filled on a miss. */
static inline unsigned ql__rows_code(const ql_draw_ctx *c, uint8_t *memo, uint32_t v)
{
    unsigned code = memo[v];
    return code ? code : ql__rows_fill(c, memo, v);
}

/* The row memo's entry of run r of QL_DRAW_MEMO_RUN triangles (two bytes
 * after the vertices' entries: the least and the greatest entry of the
 * vertices of its drawable triangles; a run with none reads as above
 * every band, 255 and 0), filled on a miss from the first ntri triangles
 * of vertices below nv: the bounds of every triangle in it. */
static QL_NOINLINE void ql__rows_run(const ql_draw_ctx *c, uint8_t *memo, uint8_t *run, uint32_t r,
                                     uint32_t ntri, uint32_t nv)
{
    const ql_index *ix = c->p.mesh->indices;
    uint32_t t = r * QL_DRAW_MEMO_RUN, te = ntri - t < QL_DRAW_MEMO_RUN ? ntri : t + QL_DRAW_MEMO_RUN;
    unsigned lo = 255u, hi = 0u, k;
    for (; t < te; t++) {
        const ql_index *p = ix + 3u * t;
        if (p[0] >= nv || p[1] >= nv || p[2] >= nv)
            continue;
        for (k = 0; k < 3; k++) {
            unsigned code = ql__rows_code(c, memo, p[k]);
            if (code < lo) lo = code;
            if (code > hi) hi = code;
        }
    }
    run[0] = (uint8_t)lo;
    run[1] = (uint8_t)hi;
}

uint32_t ql_draw_band(const ql_draw_ctx *ctx, const ql_band *band)
{
    const ql_mesh *mesh;
    ql__band_job j;
    uint8_t *memo, *runs = 0;
    uint32_t t, px = 0, nv, ntri, ca = 0, cb = 0;
    int32_t y0, y1;
    if (!ql__band_ok(ctx, band) || !ctx->visible || band->rows < 1)
        return 0;
    mesh = ctx->p.mesh;
    nv = ctx->vertex_count;
    if (nv > mesh->vertex_count)
        nv = mesh->vertex_count;        /* the mesh shrank since begin: stay inside */
    y0 = band->y0;
    y1 = ql__adds(band->y0, band->rows);
    if (y1 <= 0 || y0 >= ctx->vp.height)
        return 0;
    ql__state(ctx, &j.st);
    /* The band is validated once here, not per triangle. */
    if (!ql__band_view(band, &j.bv))
        return 0;
    {
        static const ql_raster_vertex zero;     /* (a const table: no copy on the stack) */
        j.rv[0] = j.rv[1] = j.rv[2] = zero;
    }
    j.c = ctx;
    j.v = ctx->verts;
    j.idx = mesh->indices;
    j.nt = mesh->triangle_count;
    j.nv = nv;
    /* y0 below 0 meets the same stored rows as 0 */
    j.u0 = y0 > 0 ? (uint32_t)y0 : 0u;
    j.u1 = (uint32_t)y1;
    if (ctx->verts) {
        if (ctx->carry)
            j.bv.cy = ql__carry_band(ctx->carry, ctx->carry_words, ctx, &j.bv, (unsigned)j.st.shading);
        return ql__band_buffered(&j);
    }
    /* Per-band vertex work.  The band tests take the band's rows clamped
     * to [-4, height + 4] (rows off the screen are never drawn; 2 (y +- 2)
     * then stays far inside int32). */
    if (y0 < -4)
        y0 = -4;
    if (y1 > ctx->vp.height + 4)
        y1 = ctx->vp.height + 4;
    memo = ctx->memo;
    if (memo && !ctx->memo_rows) {
        uint32_t b;
        for (b = 0; b < ctx->memo_bytes; b++)
            memo[b] = 0;
    }
    if (memo && ctx->memo_rows) {
        /* The band's limits on row-memo entries: above when every entry
         * lies in [2, ca], below when every one is at least cb. */
        int32_t g = (int32_t)1 << ctx->memo_shift;
        ca = y0 - 2 >= g ? (uint32_t)((y0 - 2) >> ctx->memo_shift) + 1u : 1u;
        cb = (((uint32_t)y1 + 1u + (uint32_t)g) >> ctx->memo_shift) + 2u;   /* ceil((y1 + 2) / g) + 2; y1 >= 1 */
        runs = memo + ctx->vertex_count;
    }
    ntri = ctx->triangle_count < mesh->triangle_count ? ctx->triangle_count : mesh->triangle_count;
    for (t = 0; t < ntri; t++) {
        const ql_index *ix = mesh->indices + 3u * t;
        uint32_t vi[3];
        ql_draw_vertex d[3];
        unsigned k, side = 3u;
        if (runs && (t & (QL_DRAW_MEMO_RUN - 1u)) == 0) {
            /* a run of triangles wholly above or below the band: pass it over */
            uint8_t *run = runs + 2u * (t / QL_DRAW_MEMO_RUN);
            if (run[0] == 0)
                ql__rows_run(ctx, memo, run, t / QL_DRAW_MEMO_RUN, ntri, nv);
            if ((run[0] >= 2u && run[1] <= ca) || run[0] >= cb) {
                t += QL_DRAW_MEMO_RUN - 1u;
                continue;
            }
        }
        vi[0] = ix[0]; vi[1] = ix[1]; vi[2] = ix[2];
        if (vi[0] >= nv || vi[1] >= nv || vi[2] >= nv)
            continue;
        if (memo && ctx->memo_rows) {
            unsigned c0 = ql__rows_code(ctx, memo, vi[0]), c1 = ql__rows_code(ctx, memo, vi[1]);
            unsigned c2 = ql__rows_code(ctx, memo, vi[2]);
            unsigned lo = c0 < c1 ? c0 : c1, hi = c0 ^ c1 ^ lo;
            if (c2 < lo) lo = c2;
            if (c2 > hi) hi = c2;
            if ((lo >= 2u && hi <= ca) || lo >= cb)
                continue;               /* wholly above or below the band */
            side = 0;
        } else if (memo) {
            side = ql__memo_side(ctx, memo, vi[0], y0, y1);
            if (side)
                side &= ql__memo_side(ctx, memo, vi[1], y0, y1);
            if (side)
                side &= ql__memo_side(ctx, memo, vi[2], y0, y1);
        } else {
            for (k = 0; k < 3 && side; k++)
                side &= ql__band_side(ctx, &mesh->positions[vi[k]], y0, y1);
        }
        if (side)
            continue;                   /* wholly above or below the band */
        if (ctx->cache) {
            /* copy each vertex out before the next fetch: two of them may
             * share a slot */
            for (k = 0; k < 3; k++)
                d[k] = *ql__cached(ctx, vi[k], false);
            if (d[0].clip | d[1].clip | d[2].clip) {
                px += ql__draw_clipped(&j, vi);
                continue;
            }
            if (!ql__keep(&d[0], &d[1], &d[2], false, (ctx->p.flags & QL_DRAW_NO_CULL) != 0))
                continue;
            for (k = 0; k < 3; k++)
                d[k] = *ql__cached(ctx, vi[k], true);
            px += ql__draw_tri(&j, &d[0], &d[1], &d[2]);
            continue;
        }
        for (k = 0; k < 3; k++)
            ql__vpos(ctx, vi[k], 0, &d[k]);
        if (d[0].clip | d[1].clip | d[2].clip) {
            px += ql__draw_clipped(&j, vi);
            continue;
        }
        if (!ql__keep(&d[0], &d[1], &d[2], false, (ctx->p.flags & QL_DRAW_NO_CULL) != 0))
            continue;
        for (k = 0; k < 3; k++)
            ql__vattr(ctx, vi[k], &d[k]);
        px += ql__draw_tri(&j, &d[0], &d[1], &d[2]);
    }
    return px;
}

void ql_draw_set_carry(ql_draw_ctx *ctx, uint32_t *words, uint32_t count)
{
    if (!ctx)
        return;
    ctx->carry = 0;
    ctx->carry_words = 0;
    if (words && count >= QL_DRAW_CARRY_MIN && ql__carry_init(words, count, ctx)) {
        ctx->carry = words;
        ctx->carry_words = count;
    }
}

void ql_draw_get_carry_figures(const ql_draw_ctx *ctx, ql_draw_carry_figures *out)
{
    uint32_t f[3];
    if (!out)
        return;
    ql__carry_figures(ctx ? ctx->carry : 0, ctx ? ctx->carry_words : 0u, ctx, f);
    out->reused = f[0];
    out->stored = f[1];
    out->dropped = f[2];
}

void ql_draw_set_memo(ql_draw_ctx *ctx, uint8_t *memo, uint32_t bytes)
{
    if (!ctx)
        return;
    ctx->memo_rows = false;
    ctx->memo_shift = 0;
    if (!memo || bytes < QL_DRAW_MEMO_BYTES(ctx->vertex_count) || ctx->verts) {
        ctx->memo = 0;
        ctx->memo_bytes = 0;
        return;
    }
    ctx->memo = memo;
    ctx->memo_bytes = QL_DRAW_MEMO_BYTES(ctx->vertex_count);
    if (ctx->vertex_count && bytes >= QL_DRAW_MEMO_ROWS_BYTES(ctx->vertex_count, ctx->triangle_count)) {
        /* a byte a vertex and two a run, kept for the frame: cleared once,
         * here; rows in steps of g = 2^memo_shift, 253 g >= height + 4 */
        uint32_t b;
        unsigned sh = 0;
        while ((253u << sh) < (uint32_t)ctx->vp.height + 4u)
            sh++;
        ctx->memo_rows = true;
        ctx->memo_shift = (uint8_t)sh;
        ctx->memo_bytes = QL_DRAW_MEMO_ROWS_BYTES(ctx->vertex_count, ctx->triangle_count);
        for (b = 0; b < ctx->memo_bytes; b++)
            memo[b] = 0;
    }
}

void ql_draw_set_cache(ql_draw_ctx *ctx, ql_draw_vertex *slots, uint32_t *tags, uint32_t count)
{
    uint32_t n = 1, i;
    if (!ctx)
        return;
    ctx->cache = 0;
    ctx->cache_tags = 0;
    ctx->cache_mask = 0;
    if (!slots || !tags || count == 0 || ctx->verts)
        return;
    while (n <= count / 2u)
        n <<= 1;
    for (i = 0; i < n; i++)
        tags[i] = 0;
    ctx->cache = slots;
    ctx->cache_tags = tags;
    ctx->cache_mask = n - 1u;
}

int ql_draw_vertex_screen(const ql_draw_ctx *ctx, uint32_t i, ql_screen_pos *out)
{
    if (!ctx || !ctx->verts || i >= ctx->vertex_count || ctx->verts[i].clip || !out)
        return -1;
    out->x = ctx->verts[i].x;
    out->y = ctx->verts[i].y;
    out->depth = ctx->verts[i].z;
    return 0;
}
