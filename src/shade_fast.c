/*
 * src/shade_fast.c - the lighting equation prepared for per-pixel use.
 *
 * ql_shade() is exact to a few Q16 LSB and costs full 32x32 products; per
 * pixel that is more than a Phong span can afford on a Cortex-M0.  Here the
 * per-pixel vectors are brought to 14-bit integers with a shift chosen once
 * per triangle (the block scaling of its three vertices, which bounds every
 * affine interpolant inside), normalized with the rsqrt seed table of the
 * core (relative error about 2^-15) into Q1.15 unit vectors, and combined
 * with 16x16->32 products only.  Everything per light and material that does
 * not depend on the pixel (f_att Ip kd Od, f_att Ip ks Os, ambient, the
 * viewer or light direction when constant, a table of x^n for the
 * material's n) is computed once by ql_shade_prepare().
 *
 * Phong's R.V comes from the scalars: R.V = 2 (N.L)(N.V) - L.V, and Blinn's
 * N.H from H = (L + V) / 2, normalized, so neither needs R as a vector.
 */
#include <qlight/light.h>
#include "ql_internal.h"
#include "ql_shade.h"

#define WBITS 14 /* per-pixel vector components below 2^WBITS */

/* Shift that brings magnitudes below 2^(m's bit length) under 2^WBITS. */
static int scale_for(uint32_t m)
{
    if (m == 0)
        return 0;
    return (int)(32u - ql__clz32(m)) - WBITS;
}

static uint32_t vmag_or(ql_vec3 v)
{
    return ql__uabs(v.x) | ql__uabs(v.y) | ql__uabs(v.z);
}

typedef struct { int32_t x, y, z; } v16;

/* a - b modulo 2^32 per component: exact for the bounded coordinates a
 * prepared triangle holds; never undefined for others. */
static inline ql_vec3 vsub(ql_vec3 a, ql_vec3 b)
{
    ql_vec3 r = { (int32_t)((uint32_t)a.x - (uint32_t)b.x), (int32_t)((uint32_t)a.y - (uint32_t)b.y),
                  (int32_t)((uint32_t)a.z - (uint32_t)b.z) };
    return r;
}

/*
 * Per-pixel products and sums in modular 32-bit arithmetic: with a
 * triangle's own scaling nothing wraps (components below 2^WBITS + 1, unit
 * vectors below 2^15 + 1); with a mismatched ql_shade_tri the result is
 * wrong but defined (and clamped to [0, 1] at the end), never undefined.
 */
static inline int32_t mul32(int32_t a, int32_t b) { return (int32_t)((uint32_t)a * (uint32_t)b); }
static inline int32_t add32(int32_t a, int32_t b) { return (int32_t)((uint32_t)a + (uint32_t)b); }

/*
 * Unit vector in Q1.15 from components below 2^WBITS (+1 for rounding at
 * the interpolants' edges).  false for the zero vector.
 */
static inline bool unit15(int32_t x, int32_t y, int32_t z, v16 *u)
{
    uint32_t s = (uint32_t)add32(add32(mul32(x, x), mul32(y, y)), mul32(z, z)); /* < 3 * 2^28 + small */
    if (s == 0)
        return false;
    /* s 4^k in [2^30, 2^32), then Y = 1/sqrt(s 4^k / 2^32) from the seed table. */
    unsigned k = ql__clz32(s) >> 1;
    uint32_t xs = s << (2 * k);
    unsigned i = (unsigned)(xs >> 24) - 64u;
    uint32_t f = (xs >> 8) & 0xFFFFu;
    uint32_t t0 = ql__rsqrt_table[i], t1 = ql__rsqrt_table[i + 1];
    int32_t y15 = (int32_t)((0x10000u + t0 - (((t0 - t1) * f) >> 16)) >> 1); /* Y in Q1.15 */
    /* u = w Y 2^k / 2^16 in Q1.15: (w y15) >> (16 - k), k in [1, 15]. */
    int sh = 16 - (int)k;
    u->x = ql__scale_down(mul32(x, y15), sh);
    u->y = ql__scale_down(mul32(y, y15), sh);
    u->z = ql__scale_down(mul32(z, y15), sh);
    return true;
}

static inline int32_t dot15(v16 a, v16 b) /* Q2.30 */
{
    return add32(add32(mul32(a.x, b.x), mul32(a.y, b.y)), mul32(a.z, b.z));
}

/* Q16 value in [0, 4] to Q4.12, rounded; outside: not usable. */
static bool to12(int32_t v, int32_t *out)
{
    if (v < 0 || v > 4 * QL_FIX_ONE)
        return false;
    *out = (v + 8) >> 4;
    return true;
}

static bool unit_dir15(ql_vec3 d, int16_t out[3])
{
    ql__v30 u;
    if (!ql__normalize30(d, &u, 0))
        return false;
    /* Q2.30 -> Q1.14 rounded (magnitudes, then signs). */
    int32_t c[3] = { u.x, u.y, u.z };
    for (int i = 0; i < 3; i++) {
        uint32_t mag = (ql__uabs(c[i]) + 0x8000u) >> 16;
        out[i] = (int16_t)(c[i] < 0 ? -(int32_t)mag : (int32_t)mag);
    }
    return true;
}

bool ql_shade_prepare(ql_shade_prep *p, const ql_scene *scene, const ql_material *m)
{
    if (!p)
        return false;
    p->usable = false;
    if (!scene || !m || (scene->light_count > 0 && !scene->lights))
        return false;
    if (scene->light_count > QL_PREP_MAX_LIGHTS || m->shininess > QL_PREP_MAX_SHININESS)
        return false;
    const ql_fix one = QL_FIX_ONE;
    const ql_fix *unit_range[] = { &m->diffuse.r, &m->diffuse.g, &m->diffuse.b, &m->specular.r,
                                   &m->specular.g, &m->specular.b, &m->ka, &m->kd, &m->ks };
    for (unsigned i = 0; i < sizeof unit_range / sizeof unit_range[0]; i++)
        if (*unit_range[i] < 0 || *unit_range[i] > one)
            return false;

    p->local_viewer = scene->local_viewer != 0;
    p->blinn = scene->specular_model == QL_SPECULAR_BLINN;
    p->light_count = scene->light_count;
    p->eye = scene->viewer;
    p->vdir[0] = p->vdir[1] = p->vdir[2] = 0;
    if (!p->local_viewer && !unit_dir15(scene->viewer, p->vdir))
        return false; /* zero viewer direction: leave it to ql_shade */

    const ql_fix amb[3] = { scene->ambient.r, scene->ambient.g, scene->ambient.b };
    const ql_fix od[3] = { m->diffuse.r, m->diffuse.g, m->diffuse.b };
    const ql_fix os[3] = { m->specular.r, m->specular.g, m->specular.b };
    for (int c = 0; c < 3; c++) {
        if (amb[c] < 0 || amb[c] > 4 * one)
            return false;
        /* Ia ka Od in Q5.27 (<= 4). */
        p->ambient[c] = ql__mulsh16(ql__mulsh16(amb[c], m->ka), od[c]) * (1 << 11);
    }

    for (unsigned i = 0; i < scene->light_count; i++) {
        const ql_light *lt = &scene->lights[i];
        ql_prep_light *pl = &p->light[i];
        if (lt->c2 != 0 || lt->c3 != 0 || lt->c1 < 0)
            return false;
        if (lt->type == QL_LIGHT_POINT) {
            pl->point = 1;
            pl->pos = lt->position;
            pl->dir[0] = pl->dir[1] = pl->dir[2] = 0;
        } else if (lt->type == QL_LIGHT_DIRECTIONAL) {
            pl->point = 0;
            pl->pos = lt->position;
            if (!unit_dir15(lt->position, pl->dir))
                return false;
        } else {
            return false;
        }
        /* Point: f_att = min(1, 1 / c1) (c1 = 0: none); directional: 1. */
        ql_fix f = (pl->point && lt->c1 > one) ? ql_fix_div(one, lt->c1) : one;
        const ql_fix ip[3] = { lt->intensity.r, lt->intensity.g, lt->intensity.b };
        for (int c = 0; c < 3; c++) {
            ql_fix fi = ql_fix_mul(f, ip[c]);
            if (!to12(ql_fix_mul(ql_fix_mul(fi, m->kd), od[c]), &pl->kd[c]) ||
                !to12(ql_fix_mul(ql_fix_mul(fi, m->ks), os[c]), &pl->ks[c]))
                return false;
        }
    }

    /* x^n table over [x0, 1] where x0^n is about 2^-10 (below it: 0). */
    p->spec_const = m->shininess == 0;
    p->pow_x0 = 0;
    p->pow_scale = 1u << 15;
    if (!p->spec_const) {
        uint32_t lo = 0, hi = QL__ONE30; /* bisection on pow30(x) >= 64 (2^-10) */
        while (hi - lo > 1) {
            uint32_t mid = lo + (hi - lo) / 2;
            if (ql__pow30((int32_t)mid, m->shininess) >= 64)
                hi = mid;
            else
                lo = mid;
        }
        int32_t x0 = (int32_t)(lo >> 15);
        if (x0 > 0x7FF0)
            x0 = 0x7FF0;
        p->pow_x0 = x0;
        p->pow_scale = (1u << 30) / (uint32_t)(0x8000 - x0);
        for (int j = 0; j < QL_PREP_POW_SIZE; j++) {
            /* x_j = x0 + j (1 - x0) / 128 in Q2.30. */
            uint32_t x30 = ((uint32_t)x0 << 15) + (((0x8000u - (uint32_t)x0) * (uint32_t)j) << 8);
            int32_t v = ql__pow30((int32_t)x30, m->shininess);
            p->pow_table[j] = (uint16_t)(v >= 65535 ? 65535 : v);
        }
    }
    p->usable = true;
    return true;
}

/* |a - b| ORed over the components (saturating, as ql_vec3_sub). */
static inline uint32_t dmag_or(ql_vec3 a, ql_vec3 b)
{
    return ql__uabs(ql__subs(a.x, b.x)) | ql__uabs(ql__subs(a.y, b.y)) | ql__uabs(ql__subs(a.z, b.z));
}

/* The scaling of n points (3: a triangle's vertices, 1: a point alone). */
static void prep_scale(const ql_shade_prep *p, ql_shade_tri *t, const ql_vec3 *pos,
                       const ql_vec3 *normal, int n)
{
    uint32_t mn = 0, mv = 0;
    for (int k = 0; k < n; k++)
        mn |= vmag_or(normal[k]);
    t->sh_n = (int8_t)scale_for(mn);
    if (p->local_viewer)
        for (int k = 0; k < n; k++)
            mv |= dmag_or(p->eye, pos[k]);
    t->sh_v = (int8_t)scale_for(mv);
    for (unsigned i = 0; i < QL_PREP_MAX_LIGHTS; i++) {
        uint32_t ml = 0;
        if (i < p->light_count && p->light[i].point)
            for (int k = 0; k < n; k++)
                ml |= dmag_or(p->light[i].pos, pos[k]);
        t->sh_l[i] = (int8_t)scale_for(ml);
    }
}

void ql_shade_prepare_triangle(const ql_shade_prep *p, ql_shade_tri *t,
                               const ql_vec3 pos[3], const ql_vec3 normal[3])
{
    prep_scale(p, t, pos, normal, 3);
}

ql_rgb ql_shade_fast(const ql_shade_prep *p, const ql_shade_tri *t, ql_vec3 point, ql_vec3 normal)
{
    ql_rgb out = { 0, 0, 0 };
    if (!p || !p->usable)
        return out;
    ql_shade_tri own;
    if (!t) {
        prep_scale(p, &own, &point, &normal, 1);   /* the same scaling as three copies */
        t = &own;
    }
    int32_t acc[3] = { p->ambient[0], p->ambient[1], p->ambient[2] };

    v16 n, v;
    if (unit15(ql__scale_down(normal.x, t->sh_n), ql__scale_down(normal.y, t->sh_n),
               ql__scale_down(normal.z, t->sh_n), &n)) {
        bool have_v;
        if (p->local_viewer) {
            ql_vec3 d = vsub(p->eye, point);
            have_v = unit15(ql__scale_down(d.x, t->sh_v), ql__scale_down(d.y, t->sh_v),
                            ql__scale_down(d.z, t->sh_v), &v);
        } else {
            v.x = p->vdir[0] * 2;
            v.y = p->vdir[1] * 2;
            v.z = p->vdir[2] * 2;
            have_v = true;
        }
        int32_t nv = have_v ? dot15(n, v) : 0;

        for (unsigned i = 0; i < p->light_count; i++) {
            const ql_prep_light *pl = &p->light[i];
            v16 l;
            if (pl->point) {
                ql_vec3 d = vsub(pl->pos, point);
                int s = t->sh_l[i];
                if (!unit15(ql__scale_down(d.x, s), ql__scale_down(d.y, s), ql__scale_down(d.z, s), &l))
                    continue;
            } else {
                l.x = pl->dir[0] * 2;
                l.y = pl->dir[1] * 2;
                l.z = pl->dir[2] * 2;
            }
            int32_t nl = dot15(n, l); /* Q2.30 */
            if (nl <= 0)
                continue;
            if (!p->blinn) {
                ql__shade_light(p, pl, acc, nl, have_v, nv, have_v ? dot15(l, v) : 0);
                continue;
            }
            int32_t nl15 = ql__scale_down(nl, 15);
            uint32_t S = 0;
            if (have_v) {
                v16 h;
                /* H = (L + V) normalized; (L + V) / 4 keeps it below 2^WBITS. */
                if (unit15(ql__scale_down(add32(l.x, v.x), 2), ql__scale_down(add32(l.y, v.y), 2),
                           ql__scale_down(add32(l.z, v.z), 2), &h))
                    S = ql__spec_lookup(p, ql__scale_down(dot15(n, h), 15));
            }
            for (int c = 0; c < 3; c++) {
                int32_t a = add32(add32(acc[c], mul32(pl->kd[c], nl15)),
                                  (int32_t)(((uint32_t)pl->ks[c] * S) >> 1));
                acc[c] = a > (1 << 28) ? (1 << 28) : a; /* beyond 2.0 the result is 1 anyway */
            }
        }
    }
    out.r = ql__shade_channel(acc[0]);
    out.g = ql__shade_channel(acc[1]);
    out.b = ql__shade_channel(acc[2]);
    return out;
}
