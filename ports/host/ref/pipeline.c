/*
 * ports/host/ref/pipeline.c - the double-precision image pipeline (see pipeline.h).
 */
#include "pipeline.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <qlight/raster.h>

#define PI_D 3.14159265358979323846

/* Screen coordinates are clamped to this many 1/16 px so the exact edge
 * products (< 2^61) fit int64; nothing on any real screen is that far. */
#define COORD_LIMIT (INT64_C(1) << 29)

/* ------------------------------------------------------- double matrices */

void ql_refp_identity(ql_refp_mat4 *o)
{
    int i, j;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            o->m[i][j] = i == j ? 1.0 : 0.0;
}

void ql_refp_mul(ql_refp_mat4 *o, const ql_refp_mat4 *a, const ql_refp_mat4 *b)
{
    ql_refp_mat4 r;
    int i, j, k;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            double s = 0;
            for (k = 0; k < 4; k++)
                s += a->m[i][k] * b->m[k][j];
            r.m[i][j] = s;
        }
    *o = r;
}

void ql_refp_translate(ql_refp_mat4 *o, double x, double y, double z)
{
    ql_refp_identity(o);
    o->m[0][3] = x;
    o->m[1][3] = y;
    o->m[2][3] = z;
}

void ql_refp_scale(ql_refp_mat4 *o, double x, double y, double z)
{
    ql_refp_identity(o);
    o->m[0][0] = x;
    o->m[1][1] = y;
    o->m[2][2] = z;
}

static double angle_rad(ql_angle a)
{
    /* wraps modulo 65536, like ql_sin */
    uint32_t u = (uint32_t)a & 0xFFFFu;
    return 2.0 * PI_D * (double)u / 65536.0;
}

/* rotation in the (i, j) plane: counter-clockwise seen from the third axis */
static void rot(ql_refp_mat4 *o, int i, int j, ql_angle a)
{
    double t = angle_rad(a), c = cos(t), s = sin(t);
    ql_refp_identity(o);
    o->m[i][i] = c;
    o->m[i][j] = -s;
    o->m[j][i] = s;
    o->m[j][j] = c;
}

void ql_refp_rotate_x(ql_refp_mat4 *o, ql_angle a) { rot(o, 1, 2, a); }
void ql_refp_rotate_y(ql_refp_mat4 *o, ql_angle a) { rot(o, 2, 0, a); }
void ql_refp_rotate_z(ql_refp_mat4 *o, ql_angle a) { rot(o, 0, 1, a); }

int ql_refp_look_at(ql_refp_mat4 *o, ql_ref_vec3 eye, ql_ref_vec3 target, ql_ref_vec3 up)
{
    ql_ref_vec3 f = { target.x - eye.x, target.y - eye.y, target.z - eye.z };
    ql_ref_vec3 s, u;
    int rc = 0;
    if (ql_ref_vlength(f) == 0) {
        ql_refp_translate(o, -eye.x, -eye.y, -eye.z);
        return -1;
    }
    f = ql_ref_vnormalize(f);
    s = ql_ref_vcross(f, up);
    if (ql_ref_vlength(s) < 1e-12) {
        ql_ref_vec3 y = { 0, 1, 0 }, z = { 0, 0, 1 };
        rc = -1;
        s = ql_ref_vcross(f, y);
        if (ql_ref_vlength(s) < 1e-12)
            s = ql_ref_vcross(f, z);
    }
    s = ql_ref_vnormalize(s);
    u = ql_ref_vcross(s, f);
    ql_refp_identity(o);
    o->m[0][0] = s.x;  o->m[0][1] = s.y;  o->m[0][2] = s.z;
    o->m[1][0] = u.x;  o->m[1][1] = u.y;  o->m[1][2] = u.z;
    o->m[2][0] = -f.x; o->m[2][1] = -f.y; o->m[2][2] = -f.z;
    o->m[0][3] = -ql_ref_vdot(s, eye);
    o->m[1][3] = -ql_ref_vdot(u, eye);
    o->m[2][3] = ql_ref_vdot(f, eye);
    return rc;
}

void ql_refp_perspective(ql_refp_mat4 *o, ql_angle fovy, double aspect, double znear, double zfar)
{
    double f = 1.0 / tan(angle_rad(fovy) / 2.0);
    memset(o, 0, sizeof *o);
    if (!(aspect > 0))
        aspect = 1;
    o->m[0][0] = f / aspect;
    o->m[1][1] = f;
    o->m[2][2] = (zfar + znear) / (znear - zfar);
    o->m[2][3] = 2.0 * zfar * znear / (znear - zfar);
    o->m[3][2] = -1.0;
}

void ql_refp_from_q(ql_refp_mat4 *o, const ql_mat4 *m)
{
    int i, j;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            o->m[i][j] = ql_ref_d(m->m[i][j]);
}

/* ------------------------------------------------------------- vertices */

typedef struct { double x, y, z, w; } dvec4;

typedef struct {
    int64_t X, Y;       /* 1/16 px */
    double  z;          /* NDC */
    double  invw;
    double  wp[3];      /* world position */
    double  n[3];       /* world normal */
    double  c[3];       /* Gouraud colour */
} rvert;

/* What a mesh vertex contributes before clipping. */
typedef struct {
    dvec4   clip;
    double  wp[3], n[3], c[3];
} pvert;

static dvec4 xform4(const ql_refp_mat4 *m, double x, double y, double z, double w)
{
    dvec4 r;
    r.x = m->m[0][0] * x + m->m[0][1] * y + m->m[0][2] * z + m->m[0][3] * w;
    r.y = m->m[1][0] * x + m->m[1][1] * y + m->m[1][2] * z + m->m[1][3] * w;
    r.z = m->m[2][0] * x + m->m[2][1] * y + m->m[2][2] * z + m->m[2][3] * w;
    r.w = m->m[3][0] * x + m->m[3][1] * y + m->m[3][2] * z + m->m[3][3] * w;
    return r;
}

/* Inverse-transpose of the upper 3x3 (cofactor matrix / det, sign kept). */
static void normal_matrix(const ql_refp_mat4 *m, double nm[3][3])
{
    const double (*a)[4] = m->m;
    double c[3][3], det;
    int i, j;
    c[0][0] = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    c[0][1] = a[1][2] * a[2][0] - a[1][0] * a[2][2];
    c[0][2] = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    c[1][0] = a[0][2] * a[2][1] - a[0][1] * a[2][2];
    c[1][1] = a[0][0] * a[2][2] - a[0][2] * a[2][0];
    c[1][2] = a[0][1] * a[2][0] - a[0][0] * a[2][1];
    c[2][0] = a[0][1] * a[1][2] - a[0][2] * a[1][1];
    c[2][1] = a[0][2] * a[1][0] - a[0][0] * a[1][2];
    c[2][2] = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    det = a[0][0] * c[0][0] + a[0][1] * c[0][1] + a[0][2] * c[0][2];
    /* the cofactor matrix is det * inverse-transpose; normals are directions,
     * so only the sign of det matters (keeps outward normals outward) */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            nm[i][j] = det < 0 ? -c[i][j] : c[i][j];
}

static int64_t clamp_coord(double v)
{
    double r = floor(v + 0.5);
    if (!(r > -(double)COORD_LIMIT))
        return -COORD_LIMIT;
    if (r > (double)COORD_LIMIT)
        return COORD_LIMIT;
    return (int64_t)r;
}

/* Own snapping: the viewport mapping of mat.h, rounded to 1/16 px. */
static void own_snap(const ql_refp_params *p, dvec4 c, rvert *o)
{
    double w = c.w > 0 ? c.w : 1e-300;
    double sx = (c.x / w + 1.0) * p->width / 2.0;
    double sy = (1.0 - c.y / w) * p->height / 2.0;
    o->X = clamp_coord(sx * 16.0);
    o->Y = clamp_coord(sy * 16.0);
}

static void make_rvert(const ql_refp_params *p, const pvert *v, long idx, rvert *o)
{
    int k;
    double w = v->clip.w > 0 ? v->clip.w : 1e-300;
    if (idx >= 0 && p->snapped && (!p->snapped_ok || p->snapped_ok[idx])) {
        int64_t X = p->snapped[idx].x, Y = p->snapped[idx].y;
        o->X = X < -COORD_LIMIT ? -COORD_LIMIT : X > COORD_LIMIT ? COORD_LIMIT : X;
        o->Y = Y < -COORD_LIMIT ? -COORD_LIMIT : Y > COORD_LIMIT ? COORD_LIMIT : Y;
    } else {
        own_snap(p, v->clip, o);
    }
    o->z = v->clip.z / w;
    o->invw = 1.0 / w;
    for (k = 0; k < 3; k++) {
        o->wp[k] = v->wp[k];
        o->n[k] = v->n[k];
        o->c[k] = v->c[k];
    }
}

static ql_ref_rgb shade(const ql_refp_params *p, const double wp[3], const double n[3])
{
    ql_ref_vec3 P = { wp[0], wp[1], wp[2] }, N = { n[0], n[1], n[2] };
    return ql_ref_shade(&p->scene, &p->material, P, N);
}

/* ----------------------------------------------------------- rasterizer */

static int64_t edge(const rvert *a, const rvert *b, int64_t px, int64_t py)
{
    return (b->X - a->X) * (py - a->Y) - (b->Y - a->Y) * (px - a->X);
}

/* floor(a / 16) for any a */
static int64_t floor_div16(int64_t a)
{
    return a >= 0 ? a / 16 : -((-a + 15) / 16);
}

static int top_left(const rvert *a, const rvert *b)
{
    int64_t dx = b->X - a->X, dy = b->Y - a->Y;
    return (dy == 0 && dx > 0) || dy < 0;
}

static void raster_tri(const ql_refp_params *p, rvert v0, rvert v1, rvert v2, long tri,
                       const ql_ref_rgb *flat, ql_refp_frame *out, ql_refp_stats *st,
                       double *zbuf)
{
    const rvert *v[3];
    int64_t area, xmin, xmax, ymin, ymax, x, y;
    int tl0, tl1, tl2;

    area = edge(&v0, &v1, v2.X, v2.Y);
    /* screen y is down: counter-clockwise in NDC has area < 0 here */
    if (area == 0) {
        st->triangles_skipped++;
        return;
    }
    if (area > 0 && p->cull_back) {
        st->triangles_culled++;
        return;
    }
    st->triangles_drawn++;
    if (area < 0) {
        rvert t = v1;
        v1 = v2;
        v2 = t;
        area = -area;
    }
    v[0] = &v0;
    v[1] = &v1;
    v[2] = &v2;
    xmin = v0.X < v1.X ? v0.X : v1.X;
    xmin = xmin < v2.X ? xmin : v2.X;
    xmax = v0.X > v1.X ? v0.X : v1.X;
    xmax = xmax > v2.X ? xmax : v2.X;
    ymin = v0.Y < v1.Y ? v0.Y : v1.Y;
    ymin = ymin < v2.Y ? ymin : v2.Y;
    ymax = v0.Y > v1.Y ? v0.Y : v1.Y;
    ymax = ymax > v2.Y ? ymax : v2.Y;
    /* pixels whose centre 16x + 8 lies in [min, max] */
    xmin = -floor_div16(-(xmin - 8));
    ymin = -floor_div16(-(ymin - 8));
    xmax = floor_div16(xmax - 8);
    ymax = floor_div16(ymax - 8);
    if (xmin < 0)
        xmin = 0;
    if (ymin < 0)
        ymin = 0;
    if (xmax > p->width - 1)
        xmax = p->width - 1;
    if (ymax > p->height - 1)
        ymax = p->height - 1;
    tl0 = top_left(v[1], v[2]);
    tl1 = top_left(v[2], v[0]);
    tl2 = top_left(v[0], v[1]);
    for (y = ymin; y <= ymax; y++) {
        int64_t py = 16 * y + 8;
        for (x = xmin; x <= xmax; x++) {
            int64_t px = 16 * x + 8;
            int64_t e0 = edge(v[1], v[2], px, py);
            int64_t e1 = edge(v[2], v[0], px, py);
            int64_t e2 = edge(v[0], v[1], px, py);
            double l0, l1, l2, z;
            size_t i;
            if (e0 < 0 || (e0 == 0 && !tl0) || e1 < 0 || (e1 == 0 && !tl1) ||
                e2 < 0 || (e2 == 0 && !tl2))
                continue;
            l0 = (double)e0 / (double)area;
            l1 = (double)e1 / (double)area;
            l2 = 1.0 - l0 - l1;
            z = l0 * v0.z + l1 * v1.z + l2 * v2.z;
            i = (size_t)y * (size_t)p->width + (size_t)x;
            if (!(z < zbuf[i]))
                continue;
            zbuf[i] = z;
            st->pixels_written++;
            if (out->tri)
                out->tri[i] = (int32_t)tri;
            if (out->color) {
                ql_ref_rgb c;
                double a0 = l0, a1 = l1, a2 = l2;
                if (p->perspective_correct) {
                    double s;
                    a0 *= v0.invw;
                    a1 *= v1.invw;
                    a2 *= v2.invw;
                    s = a0 + a1 + a2;
                    a0 /= s;
                    a1 /= s;
                    a2 /= s;
                }
                if (p->shading == QL_REFP_FLAT) {
                    c = *flat;
                } else if (p->shading == QL_REFP_GOURAUD) {
                    c.r = a0 * v0.c[0] + a1 * v1.c[0] + a2 * v2.c[0];
                    c.g = a0 * v0.c[1] + a1 * v1.c[1] + a2 * v2.c[1];
                    c.b = a0 * v0.c[2] + a1 * v1.c[2] + a2 * v2.c[2];
                } else {
                    double wp[3], n[3];
                    int k;
                    for (k = 0; k < 3; k++) {
                        wp[k] = a0 * v0.wp[k] + a1 * v1.wp[k] + a2 * v2.wp[k];
                        n[k] = a0 * v0.n[k] + a1 * v1.n[k] + a2 * v2.n[k];
                    }
                    c = shade(p, wp, n);
                }
                c.r = c.r < 0 ? 0 : c.r > 1 ? 1 : c.r;
                c.g = c.g < 0 ? 0 : c.g > 1 ? 1 : c.g;
                c.b = c.b < 0 ? 0 : c.b > 1 ? 1 : c.b;
                out->color[i] = c;
            }
        }
    }
}

/* Near-plane clip of a triangle in clip space: z >= -w.  Attributes are
 * linear in clip space, so they are blended with the same parameter. */
static int clip_near(const pvert in[3], pvert out[4])
{
    int n = 0, i, k;
    for (i = 0; i < 3; i++) {
        const pvert *a = &in[i], *b = &in[(i + 1) % 3];
        double da = a->clip.z + a->clip.w, db = b->clip.z + b->clip.w;
        if (da >= 0)
            out[n++] = *a;
        if ((da >= 0) != (db >= 0)) {
            double t = da / (da - db);
            pvert *o = &out[n++];
            o->clip.x = a->clip.x + t * (b->clip.x - a->clip.x);
            o->clip.y = a->clip.y + t * (b->clip.y - a->clip.y);
            o->clip.z = a->clip.z + t * (b->clip.z - a->clip.z);
            o->clip.w = a->clip.w + t * (b->clip.w - a->clip.w);
            for (k = 0; k < 3; k++) {
                o->wp[k] = a->wp[k] + t * (b->wp[k] - a->wp[k]);
                o->n[k] = a->n[k] + t * (b->n[k] - a->n[k]);
                o->c[k] = a->c[k] + t * (b->c[k] - a->c[k]);
            }
        }
    }
    return n;
}

int ql_refp_render(const ql_refp_params *p, const ql_refp_mesh *mesh,
                   ql_refp_frame *out, ql_refp_stats *stats)
{
    ql_refp_stats st;
    ql_refp_mat4 vp;
    double nm[3][3];
    pvert *pv;
    double *zbuf;
    size_t npix, i;
    unsigned t;

    memset(&st, 0, sizeof st);
    if (!p || !mesh || !out || p->width <= 0 || p->height <= 0 || !mesh->positions ||
        (mesh->triangle_count && !mesh->indices))
        return -1;
    npix = (size_t)p->width * (size_t)p->height;
    zbuf = out->depth ? out->depth : malloc(npix * sizeof *zbuf);
    pv = malloc((mesh->vertex_count ? mesh->vertex_count : 1) * sizeof *pv);
    if (!zbuf || !pv) {
        if (zbuf != out->depth)
            free(zbuf);
        free(pv);
        return -1;
    }
    for (i = 0; i < npix; i++) {
        zbuf[i] = HUGE_VAL;
        if (out->tri)
            out->tri[i] = -1;
        if (out->color)
            out->color[i] = p->background;
    }

    ql_refp_mul(&vp, &p->proj, &p->view);
    normal_matrix(&p->model, nm);
    for (i = 0; i < mesh->vertex_count; i++) {
        ql_ref_vec3 q = ql_ref_vec(mesh->positions[i]);
        dvec4 w = xform4(&p->model, q.x, q.y, q.z, 1.0);
        pvert *o = &pv[i];
        int k;
        o->wp[0] = w.x;
        o->wp[1] = w.y;
        o->wp[2] = w.z;
        o->clip = xform4(&vp, w.x, w.y, w.z, 1.0);
        if (mesh->normals) {
            ql_ref_vec3 n = ql_ref_vec(mesh->normals[i]);
            for (k = 0; k < 3; k++)
                o->n[k] = nm[k][0] * n.x + nm[k][1] * n.y + nm[k][2] * n.z;
        } else {
            o->n[0] = o->n[1] = o->n[2] = 0;
        }
        if (p->shading == QL_REFP_GOURAUD) {
            ql_ref_rgb c = shade(p, o->wp, o->n);
            o->c[0] = c.r;
            o->c[1] = c.g;
            o->c[2] = c.b;
        } else {
            o->c[0] = o->c[1] = o->c[2] = 0;
        }
    }

    for (t = 0; t < mesh->triangle_count; t++) {
        const uint32_t *ix = mesh->indices + 3 * (size_t)t;
        pvert tri[3];
        ql_ref_rgb flat = { 0, 0, 0 };
        int k, inside = 0;
        if (ix[0] >= mesh->vertex_count || ix[1] >= mesh->vertex_count ||
            ix[2] >= mesh->vertex_count) {
            st.triangles_skipped++;
            continue;
        }
        for (k = 0; k < 3; k++) {
            tri[k] = pv[ix[k]];
            inside += tri[k].clip.z + tri[k].clip.w >= 0 && tri[k].clip.w > 0;
        }
        if (p->shading == QL_REFP_FLAT) {
            double e1[3], e2[3], cen[3], n[3];
            for (k = 0; k < 3; k++) {
                e1[k] = tri[1].wp[k] - tri[0].wp[k];
                e2[k] = tri[2].wp[k] - tri[0].wp[k];
                cen[k] = (tri[0].wp[k] + tri[1].wp[k] + tri[2].wp[k]) / 3.0;
            }
            n[0] = e1[1] * e2[2] - e1[2] * e2[1];
            n[1] = e1[2] * e2[0] - e1[0] * e2[2];
            n[2] = e1[0] * e2[1] - e1[1] * e2[0];
            flat = shade(p, cen, n);
        }
        if (inside == 3) {
            rvert r[3];
            for (k = 0; k < 3; k++)
                make_rvert(p, &tri[k], (long)ix[k], &r[k]);
            raster_tri(p, r[0], r[1], r[2], (long)t, &flat, out, &st, zbuf);
        } else {
            pvert poly[4];
            rvert r[4];
            int n = clip_near(tri, poly), j;
            st.triangles_clipped++;
            for (j = 0; j < n; j++) {
                /* an original vertex keeps the fixed pipeline's snapping */
                long idx = -1;
                for (k = 0; k < 3; k++)
                    if (memcmp(&poly[j].clip, &tri[k].clip, sizeof poly[j].clip) == 0)
                        idx = (long)ix[k];
                if (poly[j].clip.w <= 0)
                    poly[j].clip.w = 1e-300;
                make_rvert(p, &poly[j], idx, &r[j]);
            }
            for (j = 1; j + 1 < n; j++)
                raster_tri(p, r[0], r[j], r[j + 1], (long)t, &flat, out, &st, zbuf);
        }
    }
    free(pv);
    if (zbuf != out->depth)
        free(zbuf);
    if (stats)
        *stats = st;
    return 0;
}

/* ------------------------------------------------------ display packing */

/* floor(max * v + offset), v clamped to [0, 1]: offset 1/2 is rounding to
 * nearest, (B + 1/2) / 16 the ordered dither of raster.h. */
static int level(double v, int max, double offset)
{
    double r;
    if (!(v > 0))
        v = 0;
    if (v > 1)
        v = 1;
    r = floor(max * v + offset);
    return r > max ? max : (int)r;
}

static uint8_t rep5(int v) { return (uint8_t)(v << 3 | v >> 2); }
static uint8_t rep6(int v) { return (uint8_t)(v << 2 | v >> 4); }

void ql_refp_pack(ql_ref_rgb c, int format, int dither, int x, int y, uint8_t out[3])
{
    static const int bayer[4][4] = {
        { 0, 8, 2, 10 }, { 12, 4, 14, 6 }, { 3, 11, 1, 9 }, { 15, 7, 13, 5 }
    };
    double off = 0.5;
    if (dither && (format == QL_FMT_RGB565 || format == QL_FMT_RGB565_BE || format == QL_FMT_GRAY8))
        off = (bayer[y & 3][x & 3] + 0.5) / 16.0;
    switch (format) {
    case QL_FMT_RGB565:
    case QL_FMT_RGB565_BE:
        out[0] = rep5(level(c.r, 31, off));
        out[1] = rep6(level(c.g, 63, off));
        out[2] = rep5(level(c.b, 31, off));
        break;
    case QL_FMT_GRAY8: {
        double r = c.r < 0 ? 0 : c.r > 1 ? 1 : c.r;
        double g = c.g < 0 ? 0 : c.g > 1 ? 1 : c.g;
        double b = c.b < 0 ? 0 : c.b > 1 ? 1 : c.b;
        double yv = (19595.0 * r + 38470.0 * g + 7471.0 * b) / 65536.0;
        out[0] = out[1] = out[2] = (uint8_t)level(yv, 255, off);
        break;
    }
    default:
        out[0] = (uint8_t)level(c.r, 255, 0.5);
        out[1] = (uint8_t)level(c.g, 255, 0.5);
        out[2] = (uint8_t)level(c.b, 255, 0.5);
        break;
    }
}
