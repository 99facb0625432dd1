/*
 * src/mat.c - 4x4 transforms, the normal matrix, clip-space clipping and
 * the viewport mapping.
 *
 * Every sum of products goes through ql__acc (src/ql_geom.h): exact, then
 * rounded once.  Nothing here needs a 64-bit multiply, divide or variable
 * 64-bit shift helper; divisions are 32-bit restoring loops or ql_fix_div,
 * and the viewport's reciprocal of w is Newton from 32x32 products.
 */
#include <qlight/mat.h>
#include "ql_geom.h"
#include "ql_raster.h"    /* ql__recip16 (the reciprocal seed with a 64-bit multiply) */

void ql_mat4_identity(ql_mat4 *out)
{
    int i, j;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            out->m[i][j] = i == j ? QL_FIX_ONE : 0;
}

void ql_mat4_mul(ql_mat4 *out, const ql_mat4 *a, const ql_mat4 *b)
{
    ql_mat4 r;
    int i, j, k;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            ql__acc acc = {0, 0};
            for (k = 0; k < 4; k++)
                ql__acc_mul(&acc, a->m[i][k], b->m[k][j]);
            r.m[i][j] = ql__acc_q16(&acc);
        }
    *out = r;
}

void ql_mat4_translate(ql_mat4 *out, ql_vec3 t)
{
    ql_mat4_identity(out);
    out->m[0][3] = t.x;
    out->m[1][3] = t.y;
    out->m[2][3] = t.z;
}

void ql_mat4_scale(ql_mat4 *out, ql_vec3 s)
{
    ql_mat4_identity(out);
    out->m[0][0] = s.x;
    out->m[1][1] = s.y;
    out->m[2][2] = s.z;
}

/* Rotation in the plane of axes (p, q): p -> p cos + q sin. */
static void ql__rotate(ql_mat4 *out, ql_angle a, int p, int q)
{
    ql_fix c = ql_cos(a), s = ql_sin(a);
    ql_mat4_identity(out);
    out->m[p][p] = c;
    out->m[p][q] = -s;
    out->m[q][p] = s;
    out->m[q][q] = c;
}

void ql_mat4_rotate_x(ql_mat4 *out, ql_angle a) { ql__rotate(out, a, 1, 2); }
void ql_mat4_rotate_y(ql_mat4 *out, ql_angle a) { ql__rotate(out, a, 2, 0); }
void ql_mat4_rotate_z(ql_mat4 *out, ql_angle a) { ql__rotate(out, a, 0, 1); }

/* round(n / d) for d > 0, by restoring division (setup code only). */
static uint64_t ql__udiv64r(uint64_t n, uint32_t d)
{
    uint64_t q = 0, r = 0;
    int i;
    for (i = 63; i >= 0; i--) {
        r = (r << 1) | ((n >> 63) & 1u);
        n <<= 1;
        q <<= 1;
        if (r >= d) {
            r -= d;
            q |= 1u;
        }
    }
    return q + (r >= d - r ? 1u : 0u);
}

static bool ql__is_zero(ql_vec3 v) { return v.x == 0 && v.y == 0 && v.z == 0; }

int ql_mat4_look_at(ql_mat4 *out, ql_vec3 eye, ql_vec3 target, ql_vec3 up)
{
    ql_vec3 f = ql_vec3_normalize(ql_vec3_sub(target, eye));
    ql_vec3 s, u;
    int rc = 0;
    if (ql__is_zero(f)) {
        ql_vec3 neg = { ql__subs(0, eye.x), ql__subs(0, eye.y), ql__subs(0, eye.z) };
        ql_mat4_translate(out, neg);
        return -1;
    }
    s = ql_vec3_normalize(ql_vec3_cross(f, ql_vec3_normalize(up)));
    if (ql__is_zero(s)) {
        /* up parallel to f (or zero): take +y, or +z if f is along y. */
        ql_vec3 alt = { 0, QL_FIX_ONE, 0 };
        rc = -1;
        s = ql_vec3_normalize(ql_vec3_cross(f, alt));
        if (ql__is_zero(s)) {
            ql_vec3 alt2 = { 0, 0, QL_FIX_ONE };
            s = ql_vec3_normalize(ql_vec3_cross(f, alt2));
        }
    }
    u = ql_vec3_cross(s, f);
    out->m[0][0] = s.x;  out->m[0][1] = s.y;  out->m[0][2] = s.z;
    out->m[1][0] = u.x;  out->m[1][1] = u.y;  out->m[1][2] = u.z;
    out->m[2][0] = -f.x; out->m[2][1] = -f.y; out->m[2][2] = -f.z;
    out->m[0][3] = ql__subs(0, ql_vec3_dot(s, eye));
    out->m[1][3] = ql__subs(0, ql_vec3_dot(u, eye));
    out->m[2][3] = ql_vec3_dot(f, eye);
    out->m[3][0] = 0; out->m[3][1] = 0; out->m[3][2] = 0;
    out->m[3][3] = QL_FIX_ONE;
    return rc;
}

void ql_mat4_perspective(ql_mat4 *out, ql_angle fovy, ql_fix aspect, ql_fix znear, ql_fix zfar)
{
    ql_fix f, nf;
    int i, j;
    if (fovy < 2) fovy = 2;
    if (fovy > 32766) fovy = 32766;
    if (aspect <= 0) aspect = QL_FIX_ONE;
    if (znear < 256) znear = 256;
    if (zfar < ql__adds(znear, 256)) zfar = ql__adds(znear, 256);
    if (zfar - znear < 256) znear = zfar - 256;   /* zfar saturated at QL_FIX_MAX */
    {
        ql_angle half = (ql_angle)((uint32_t)fovy >> 1);
        f = ql_fix_div(ql_cos(half), ql_sin(half));
    }
    nf = znear - zfar;                             /* < 0, no overflow: both > 0 */
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            out->m[i][j] = 0;
    out->m[0][0] = ql_fix_div(f, aspect);
    out->m[1][1] = f;
    out->m[2][2] = ql_fix_div(ql__adds(zfar, znear), nf);
    /* 2 f n / (n - f): the exact product, one rounded division. */
    out->m[2][3] = ql__sat_mag64(ql__udiv64r(ql__umul64((uint32_t)zfar, (uint32_t)znear) << 1,
                                             (uint32_t)(zfar - znear)), true);
    out->m[3][2] = -QL_FIX_ONE;
}

/* Rows through the fast exact path when every operand is within
 * [-2^30, 2^30] (bit-identical to the general path, see ql_geom.h). */
static bool ql__vec_small(ql_vec3 p)
{
    return ql__small30(p.x) && ql__small30(p.y) && ql__small30(p.z);
}

ql_vec4 ql_mat4_transform(const ql_mat4 *m, ql_vec3 p)
{
    bool fast = ql__vec_small(p) && ql__all_small(&m->m[0][0], 16);
    ql_vec4 v;
    v.x = ql__row4(m->m[0], p.x, p.y, p.z, fast);
    v.y = ql__row4(m->m[1], p.x, p.y, p.z, fast);
    v.z = ql__row4(m->m[2], p.x, p.y, p.z, fast);
    v.w = ql__row4(m->m[3], p.x, p.y, p.z, fast);
    return v;
}

ql_vec3 ql_mat4_transform_point(const ql_mat4 *m, ql_vec3 p)
{
    bool fast = ql__vec_small(p) && ql__all_small(&m->m[0][0], 12);
    ql_vec3 v;
    v.x = ql__row4(m->m[0], p.x, p.y, p.z, fast);
    v.y = ql__row4(m->m[1], p.x, p.y, p.z, fast);
    v.z = ql__row4(m->m[2], p.x, p.y, p.z, fast);
    return v;
}

ql_vec3 ql_mat3_transform(const ql_mat3 *n, ql_vec3 v)
{
    bool fast = ql__vec_small(v) && ql__all_small(&n->m[0][0], 9);
    ql_vec3 o;
    o.x = ql__row3(n->m[0], v.x, v.y, v.z, fast);
    o.y = ql__row3(n->m[1], v.x, v.y, v.z, fast);
    o.z = ql__row3(n->m[2], v.x, v.y, v.z, fast);
    return o;
}

int ql_mat4_normal_matrix(ql_mat3 *out, const ql_mat4 *m)
{
    /* Cofactor C[i][j] = (-1)^(i+j) minor(i, j) = a[i1][j1] a[i2][j2] - a[i1][j2] a[i2][j1]
     * with (i1, i2), (j1, j2) the cyclic successors: C = det(A) A^-T. */
    uint64_t mag[3][3];
    bool neg[3][3];
    uint64_t top = 0;
    unsigned bits, i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            static const unsigned char next[5] = { 0, 1, 2, 0, 1 };
            unsigned i1 = next[i + 1u], i2 = next[i + 2u];
            unsigned j1 = next[j + 1u], j2 = next[j + 2u];
            ql__acc acc = {0, 0};
            ql__acc_mul(&acc, m->m[i1][j1], m->m[i2][j2]);
            ql__acc_mul(&acc, -ql__sat_mag32(ql__uabs_c(m->m[i1][j2]), m->m[i1][j2] < 0),
                        m->m[i2][j1]);
            mag[i][j] = ql__acc_mag(&acc, &neg[i][j]);
            if (mag[i][j] > top)
                top = mag[i][j];
        }
    if (top == 0) {
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                out->m[i][j] = 0;
        return -1;
    }
    /* Scale so that the largest magnitude lands in [2^15, 2^16]. */
    bits = ql__bits64(top);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            uint64_t v = mag[i][j];
            uint32_t r;
            if (bits > 16u) {
                unsigned s = bits - 16u;
                r = (uint32_t)(ql__shr64(v, s) + (ql__shr64(v, s - 1u) & 1u));
            } else {
                r = (uint32_t)v << (16u - bits);
            }
            out->m[i][j] = neg[i][j] ? -(ql_fix)r : (ql_fix)r;
        }
    /* sign(det A) = sign(sum_j a0j C0j), with the scaled cofactors (exact sum). */
    {
        ql__acc acc = {0, 0};
        bool dneg;
        for (j = 0; j < 3; j++)
            ql__acc_mul(&acc, m->m[0][j], out->m[0][j]);
        (void)ql__acc_mag(&acc, &dneg);
        if (dneg)
            for (i = 0; i < 3; i++)
                for (j = 0; j < 3; j++)
                    out->m[i][j] = -out->m[i][j];
    }
    return 0;
}

/* ------------------------------------------------------------- clipping */

/* Signed distance of v to a plane, scaled (inside >= 0), exact in int64. */
static int64_t ql__smul64(int32_t a, int32_t b)
{
    uint64_t p = ql__umul64(ql__uabs_c(a), ql__uabs_c(b));
    return (a < 0) != (b < 0) ? -(int64_t)p : (int64_t)p;
}

static int64_t ql__plane_dist(ql_vec4 v, unsigned plane, ql_fix g)
{
    switch (plane) {
    case QL_CLIP_NEAR:   return (int64_t)v.z + v.w;
    case QL_CLIP_FAR:    return (int64_t)v.w - v.z;
    case QL_CLIP_LEFT:   return ql__smul64(g, v.w) + ql__smul64(v.x, QL_FIX_ONE);
    case QL_CLIP_RIGHT:  return ql__smul64(g, v.w) - ql__smul64(v.x, QL_FIX_ONE);
    case QL_CLIP_BOTTOM: return ql__smul64(g, v.w) + ql__smul64(v.y, QL_FIX_ONE);
    default:             return ql__smul64(g, v.w) - ql__smul64(v.y, QL_FIX_ONE);
    }
}

unsigned ql_clip_outcode(ql_vec4 v, unsigned planes, ql_fix g)
{
    unsigned code = 0, p;
    if (g <= 0)
        g = QL_FIX_ONE;
    for (p = 1u; p <= QL_CLIP_TOP; p <<= 1)
        if ((planes & p) && ql__plane_dist(v, p, g) < 0)
            code |= p;
    return code;
}

/* round(a (1 - t) + b t) with t in Q30 [0, 1]. */
static ql_fix ql__blend(ql_fix a, ql_fix b, uint32_t t)
{
    ql__acc acc = {0, 0};
    bool neg;
    uint64_t m;
    ql__acc_mul(&acc, a, (int32_t)(0x40000000u - t));
    ql__acc_mul(&acc, b, (int32_t)t);
    m = ql__acc_mag(&acc, &neg);
    return ql__sat_mag64((m >> 30) + ((m >> 29) & 1u), neg);
}

/* Q30 t = da / (da - db) for da >= 0 > db, rounded, in [0, 2^30]. */
static uint32_t ql__clip_t(int64_t da, int64_t db)
{
    uint64_t num = (uint64_t)da, den = (uint64_t)da + (uint64_t)(-(db + 1)) + 1u;
    unsigned bits = ql__bits64(den);
    uint32_t q;
    if (bits > 32u) {
        num = ql__shr64(num, bits - 32u);
        den = ql__shr64(den, bits - 32u);
    }
    if (num >= den)
        return 0x40000000u;
    q = ql__divfrac((uint32_t)num, (uint32_t)den, 31);
    return (q >> 1) + (q & 1u);
}

/* The point of edge a -> b on the plane, interpolated from the inside end. */
static void ql__clip_edge(const ql_clip_vertex *in, const ql_clip_vertex *out,
                          int64_t din, int64_t dout, ql_clip_vertex *r)
{
    uint32_t t = ql__clip_t(din, dout);
    int k;
    r->pos.x = ql__blend(in->pos.x, out->pos.x, t);
    r->pos.y = ql__blend(in->pos.y, out->pos.y, t);
    r->pos.z = ql__blend(in->pos.z, out->pos.z, t);
    r->pos.w = ql__blend(in->pos.w, out->pos.w, t);
    for (k = 0; k < 3; k++)
        r->b[k] = ql__blend(in->b[k], out->b[k], t);
}

unsigned ql_clip_triangle(const ql_vec4 v[3], unsigned planes, ql_fix g,
                          ql_clip_vertex out[QL_CLIP_MAX_VERTS])
{
    ql_clip_vertex tmp[QL_CLIP_MAX_VERTS];
    int64_t d[QL_CLIP_MAX_VERTS];
    unsigned n = 3, p, i, k;
    if (g <= 0)
        g = QL_FIX_ONE;
    for (i = 0; i < 3; i++) {
        out[i].pos = v[i];
        for (k = 0; k < 3; k++)
            out[i].b[k] = i == k ? QL_FIX_ONE : 0;
    }
    for (p = 1u; p <= QL_CLIP_TOP; p <<= 1) {
        unsigned m = 0, outside = 0;
        if (!(planes & p))
            continue;
        for (i = 0; i < n; i++) {
            d[i] = ql__plane_dist(out[i].pos, p, g);
            outside += d[i] < 0;
        }
        if (outside == 0)
            continue;
        if (outside == n)
            return 0;
        for (i = 0; i < n; i++) {
            unsigned j = i + 1u == n ? 0u : i + 1u;
            if (d[i] >= 0)
                tmp[m++] = out[i];
            if ((d[i] >= 0) != (d[j] >= 0)) {
                /* Always from the inside end, so a shared edge of two
                 * triangles gets the same point whichever way it runs. */
                if (d[i] >= 0)
                    ql__clip_edge(&out[i], &out[j], d[i], d[j], &tmp[m]);
                else
                    ql__clip_edge(&out[j], &out[i], d[j], d[i], &tmp[m]);
                m++;
            }
        }
        for (i = 0; i < m; i++)
            out[i] = tmp[i];
        n = m;
    }
    return n;
}

/* ------------------------------------------------------------- viewport */

/*
 * floor((2^31 - 1) 2^32 / wn) for wn in [2^31, 2^32): the same bits as the
 * 32-step restoring division ql__divfrac(0x7FFFFFFF, wn, 32).  Without a
 * 64-bit multiply (armv6-m), from 32-bit products only:
 *  1. u ~ 2^47 / wn from d = wn >> 16 in [2^15, 2^16): ql__recip16's linear
 *     seed and its two truncated Newton steps, without its exact correction
 *     (u in [2^15, 2^16) for every wn by an exhaustive host run; the clamp to
 *     2^16 - 1 only keeps u 2^16 in 32 bits by construction).
 *  2. r0 = u 2^16.  h = floor(wn r0 / 2^32) exactly, in two 32-bit products:
 *     wn u = d u 2^16 + wl u (wl = wn & 0xFFFF; d u < 2^32 and wl u < 2^32
 *     as u < 2^16), so h = d u + floor(wl u / 2^16).  With N = (2^31 - 1)
 *     2^32, m = |2^31 - 1 - h| is |N - wn r0| / 2^32 to within one unit;
 *     the seed leaves m < 2^17 (every wn, exhaustive host run: m < 96354).
 *  3. With x = N / wn and eps = (N - wn r0) / N, x = r0 / (1 - eps) = r0 (1 +
 *     eps + eps^2 + ...).  q = floor(u m / 2^15) ~ r0 |eps| (u m < 2^33 is
 *     split as u (m >> 8) 2^8 + u (m & 255), products below 2^25 and 2^24;
 *     the floor of the sum is exact; q < 2^16 96354 / 2^15 < 2^18), and the
 *     second-order term q^2 / r0 is taken as ((q >> 2)^2) >> 28 ((q >> 2)^2
 *     < 2^32).  The third order is below 2^32 |eps|^3 < 2^-10.  r = r0 +- q
 *     + that lies in [floor - 3, floor + 3] for every wn (exhaustive host
 *     run; the error left is the truncations and the 2^32 for r0 above).
 *  4. The exact remainder N - wn r (one ql__umulhi and one muls, 64-bit add
 *     and compare inline on armv6-m) moves r to the floor: at most 3 steps.
 *  The result equals floor(N / wn) for every wn in [2^31, 2^32) (exhaustive
 *  host run of this function against the 64-bit division).
 */
static uint32_t ql__recip_w(uint32_t wn)
{
#if QL_CONFIG_WIDE_MUL
    /* With a 64-bit multiply instruction (Cortex-M3/M4, RV32M, x86-64) the
     * shorter way to the same bits: seed 2^15 floor((2^32 - 1) / (wn >> 16))
     * (ql__recip16: relative error below 2^-14), one Newton step r += r (N -
     * wn r) / 2^63 with the error term truncated to 32 bits (r within a few
     * units), then the exact 64-bit remainder moves r to the floor. */
    const uint64_t N = ((uint64_t)0x7FFFFFFFu) << 32;
    uint32_t r = ql__recip16(wn >> 16) << 15;   /* (2^31 - 2^15, 2^32) */
    uint64_t p = ql__umul64(wn, r);
    if (p <= N)
        r += ql__umulhi(r, (uint32_t)((N - p) >> 18)) >> 13;
    else
        r -= ql__umulhi(r, (uint32_t)((p - N) >> 18)) >> 13;
    p = ql__umul64(wn, r);
    while (p > N) {                             /* r too big */
        r--;
        p -= wn;
    }
    while (N - p >= wn) {                       /* r too small */
        r++;
        p += wn;
    }
    return r;
#else
    uint32_t d = wn >> 16, wl = wn & 0xFFFFu;
    uint32_t u = 92521u - ((d * 61681u) >> 16), p, h, m, q, r, t;
    p = d * u;                                  /* the two steps, unrolled */
    if (p <= 0x80000000u)
        u += (u * ((0x80000000u - p) >> 12)) >> 19;
    else
        u -= (u * ((p - 0x80000000u) >> 12)) >> 19;
    p = d * u;
    if (p <= 0x80000000u)
        u += (u * ((0x80000000u - p) >> 12)) >> 19;
    else
        u -= (u * ((p - 0x80000000u) >> 12)) >> 19;
    if (u > 0xFFFFu)
        u = 0xFFFFu;
    h = d * u + ((wl * u) >> 16);               /* floor(wn u 2^16 / 2^32) */
    m = h <= 0x7FFFFFFFu ? 0x7FFFFFFFu - h : h - 0x7FFFFFFFu;
    q = (u * (m >> 8) + ((u * (m & 255u)) >> 8)) >> 7;
    if (h <= 0x7FFFFFFFu)                       /* r0 below x */
        r = (u << 16) + q + (((q >> 2) * (q >> 2)) >> 28);
    else
        r = (u << 16) - q + (((q >> 2) * (q >> 2)) >> 28);
    /* R = N - wn r = t 2^32 + L in two words: L = -(wn r) mod 2^32 and t =
     * 2^31 - 1 - floor(wn r / 2^32) - [L != 0], read as signed (|R| < 4 wn,
     * so t lies in [-4, 3]; every step below keeps it exact). */
    m = wn * r;
    t = 0x7FFFFFFFu - ql__umulhi(wn, r) - (m != 0u ? 1u : 0u);
    m = 0u - m;
    while (t >> 31) {                           /* R < 0: r too big */
        r--;
        m += wn;
        t += m < wn ? 1u : 0u;                  /* the carry of L + wn */
    }
    while (t != 0u || m >= wn) {                /* R >= wn: r too small */
        r++;
        t -= m < wn ? 1u : 0u;                  /* the borrow of L - wn */
        m -= wn;
    }
    return r;
#endif
}

/* round(v * 2^16 / w)-style NDC: round(|c| * r / 2^s), saturating, signed. */
static ql_fix ql__ndc(ql_fix c, uint32_t r, unsigned s)
{
    uint64_t p = ql__umul64(ql__uabs_c(c), r);
    uint64_t q = ql__shr64(p, s) + (ql__shr64(p, s - 1u) & 1u);
    return ql__sat_mag64(q, c < 0);
}

/*
 * The same value as ql__ndc(c, r, 47 - e) for |c| < 2^(38 - e), e >= 7
 * (every point inside the guard band |x|, |y| <= 64 w with w < 2^25):
 * with cn = |c| 2^(e - 6) < 2^32, |c| r / 2^(47 - e) = cn r / 2^41, and
 * round(cn r / 2^41) = ((floor(cn r / 2^32) >> 8) + 1) >> 1 exactly (the
 * rounding bit 2^40 lies in the high word; the shift first keeps the
 * increment from overflowing).  One 32x32 high product, no
 * 64-bit shift; |result| < 2^23, no saturation.
 */
static inline ql_fix ql__ndc_small(ql_fix c, uint32_t r, unsigned e)
{
    /* floor(cn r / 2^32) >> 8 without the low partial product first: with
     * cn = ch 2^16 + cl and r = rh 2^16 + rl, cn r = ch rh 2^32 + (cl rh +
     * ch rl) 2^16 + cl rl, so hi = ch rh + (cl rh >> 16) + (ch rl >> 16)
     * falls short of floor(cn r / 2^32) by k in {0, 1, 2} (the dropped low
     * halves sum below 3 2^16 before the shift).  When hi and hi + 2 share
     * bits 8 and up, hi >> 8 is exact; else (1 case in 128) the exact high
     * product decides (hi + 2 may wrap only for hi >= 2^32 - 2: that takes
     * the exact path too). */
    uint32_t cn = ql__uabs(c) << (e - 6u), q;
#if QL_CONFIG_WIDE_MUL
    uint32_t hi = ql__umulhi(cn, r);            /* one instruction there */
#else
    uint32_t ch = cn >> 16, cl = cn & 0xFFFFu;
    uint32_t hi = ch * (r >> 16) + ((cl * (r >> 16)) >> 16) + ((ch * (r & 0xFFFFu)) >> 16);
    if (((hi + 2u) ^ hi) >> 8)
        hi = ql__umulhi(cn, r);
#endif
    q = ((hi >> 8) + 1u) >> 1;
    return c < 0 ? -(ql_fix)q : (ql_fix)q;
}

/* Whether |x|, |y| and |z| < 2^(38 - e) (so ql__ndc_small applies), e in
 * [7, 31]: one shift of the three magnitudes or'ed. */
static bool ql__ndc_fits3(ql_vec4 c, unsigned e)
{
    return ((ql__uabs(c.x) | ql__uabs(c.y) | ql__uabs(c.z)) >> (38u - e)) == 0;
}

/* round((a + b) * k / 2^13), a and b Q16, k a pixel count, saturating. */
static int32_t ql__to_screen(ql_fix a, ql_fix b, int32_t k)
{
    ql__acc acc = {0, 0};
    bool neg;
    uint64_t m;
    /* Fast exact path: |a + b| < 2^23 and 0 < k < 2^15 (every on-screen
     * vertex): with t = a + b = th 2^16 + tl, t k = th k 2^16 + tl k and
     * th k 2^16 is a multiple of 2^13, so the rounding needs tl k only
     * (below 2^31).  Same bits as the exact path below. */
    if (ql__small22(a) && ql__small22(b) && k > 0 && k < 32768) {
        int32_t t = a + b;
        uint32_t mag = ql__uabs(t), mh = mag >> 16, ml = mag & 0xFFFFu;
        uint32_t r = mh * (uint32_t)k * 8u + ((ml * (uint32_t)k + 4096u) >> 13);
        return t < 0 ? -(int32_t)r : (int32_t)r;
    }
    ql__acc_mul(&acc, a, k);
    ql__acc_mul(&acc, b, k);
    m = ql__acc_mag(&acc, &neg);
    return ql__sat_mag64((m >> 13) + ((m >> 12) & 1u), neg);
}

ql_screen_pos ql_viewport_map(const ql_viewport *vp, ql_vec4 clip)
{
    ql_screen_pos s;
    int32_t W = vp && vp->width > 0 ? vp->width : 1;
    int32_t H = vp && vp->height > 0 ? vp->height : 1;
    uint32_t w = clip.w > 0 ? (uint32_t)clip.w : 1u;
    unsigned e = ql__clz32(w);
    uint32_t wn = w << e;                       /* [2^31, 2^32) */
    /* r = floor((2^31 - 1) 2^32 / wn) ~ 2^63 / wn = 2^(63 - e) / w. */
    uint32_t r = ql__recip_w(wn);
    ql_fix nx, ny, nz;
    bool mapped = false;
    if (e >= 7u && ql__ndc_fits3(clip, e)) {
        nx = ql__ndc_small(clip.x, r, e);
        ny = ql__ndc_small(clip.y, r, e);
        nz = ql__ndc_small(clip.z, r, e);
        if (ql__small22(nx) && ql__small22(ny) && W < 32768 && H < 32768) {
            /* ql__to_screen's fast path, inline (the same bits): on-screen
             * and guard-band vertices of any panel */
            uint32_t mx = ql__uabs(nx + QL_FIX_ONE), my = ql__uabs(QL_FIX_ONE - ny);
            uint32_t rx = (mx >> 16) * (uint32_t)W * 8u + (((mx & 0xFFFFu) * (uint32_t)W + 4096u) >> 13);
            uint32_t ry = (my >> 16) * (uint32_t)H * 8u + (((my & 0xFFFFu) * (uint32_t)H + 4096u) >> 13);
            s.x = nx + QL_FIX_ONE < 0 ? -(int32_t)rx : (int32_t)rx;
            s.y = QL_FIX_ONE - ny < 0 ? -(int32_t)ry : (int32_t)ry;
            mapped = true;
        }
    } else {
        unsigned sh = 47u - e;                  /* c/w in Q16 = c r / 2^(47 - e) */
        nx = ql__ndc(clip.x, r, sh);
        ny = ql__ndc(clip.y, r, sh);
        nz = ql__ndc(clip.z, r, sh);
    }
    /* (ndc + 1) W/2 pixels, in 1/16 px: (ndc + 1) * W * 8 (Q16) -> >> 13. */
    if (!mapped) {
        s.x = ql__to_screen(nx, QL_FIX_ONE, W);
        s.y = ql__to_screen(-ql__sat_mag32(ql__uabs_c(ny), ny < 0), QL_FIX_ONE, H);
    }
    if (nz < -QL_FIX_ONE) nz = -QL_FIX_ONE;
    if (nz > QL_FIX_ONE) nz = QL_FIX_ONE;
    {
        /* (nz + 1) / 2 * 65535 = round(v * 65535 / 2^17), v in [0, 2^17]:
         * floor((v 2^16 - v + 2^16) / 2^17) = floor(v / 2) - [b 2^16 + 2^16 < v]
         * with b = v & 1 (the second term lies in [-2^16, 2^17)), in 32 bits. */
        uint32_t v = (uint32_t)(nz + QL_FIX_ONE);
        s.depth = (v >> 1) - ((((v & 1u) << 16) + 65536u < v) ? 1u : 0u);
    }
    return s;
}
