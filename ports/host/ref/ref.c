/*
 * ports/host/ref/ref.c - the double-precision (and exact-integer) reference.
 *
 * Written from the equations in the public headers, independently of src/
 * (see ref.h).  Integer results are judged with 128-bit arithmetic so that
 * "within 0.5 LSB" and "ties away from zero" are decided exactly.
 */
#include "ref.h"

#include <math.h>
#include <stddef.h>

__extension__ typedef __int128 ref_i128;
__extension__ typedef unsigned __int128 ref_u128;

/* ------------------------------------------------------------ conversions */

double ql_ref_d(ql_fix a) { return (double)a / 65536.0; }

ql_fix ql_ref_q(double v)
{
    double r;
    if (v != v)
        return 0;
    r = v * 65536.0;
    r = r < 0 ? -floor(-r + 0.5) : floor(r + 0.5);
    if (r >= 2147483647.0)
        return INT32_MAX;
    if (r <= -2147483648.0)
        return INT32_MIN;
    return (ql_fix)r;
}

int ql_ref_to8(double v)
{
    if (!(v > 0))
        return 0;
    if (v > 1)
        v = 1;
    return (int)floor(255.0 * v + 0.5);
}

/* Round a signed 128-bit value n / 2^s to nearest (ties away), saturate. */
static ql_fix sat128(ref_i128 v)
{
    if (v > INT32_MAX)
        return INT32_MAX;
    if (v < INT32_MIN)
        return INT32_MIN;
    return (ql_fix)v;
}

static ref_i128 round_shift(ref_i128 n, unsigned s)
{
    ref_u128 mag = n < 0 ? (ref_u128)(-n) : (ref_u128)n;
    ref_i128 q = (ref_i128)((mag + ((ref_u128)1 << (s - 1))) >> s);
    return n < 0 ? -q : q;
}

/* n / d rounded to nearest, ties away from zero, d != 0. */
static ref_i128 round_div(ref_i128 n, ref_i128 d)
{
    int neg = (n < 0) != (d < 0);
    ref_u128 un = n < 0 ? (ref_u128)(-n) : (ref_u128)n;
    ref_u128 ud = d < 0 ? (ref_u128)(-d) : (ref_u128)d;
    ref_u128 q = un / ud, r = un % ud;
    if (2 * r >= ud)
        q++;
    return neg ? -(ref_i128)q : (ref_i128)q;
}

static long double absl_i128(ref_i128 v) { return (long double)(v < 0 ? -v : v); }

/* ---------------------------------------------------------------- scalars */

ql_fix ql_ref_mul(ql_fix a, ql_fix b)
{
    return sat128(round_shift((ref_i128)a * b, 16));
}

ql_fix ql_ref_div(ql_fix a, ql_fix b)
{
    if (b == 0)
        return a > 0 ? INT32_MAX : a < 0 ? INT32_MIN : 0;
    return sat128(round_div((ref_i128)a * 65536, b));
}

/* floor(sqrt(n)) exactly, n < 2^63. */
static uint64_t isqrt64(uint64_t n)
{
    uint64_t g = (uint64_t)sqrtl((long double)n);
    while (g > 0 && (ref_u128)g * g > n)
        g--;
    while ((ref_u128)(g + 1) * (g + 1) <= n)
        g++;
    return g;
}

ql_fix ql_ref_sqrt(ql_fix a)
{
    uint64_t n, g;
    if (a <= 0)
        return 0;
    n = (uint64_t)a << 16;
    g = isqrt64(n);
    /* round: g + 1 when n > (g + 1/2)^2 = g^2 + g + 1/4, i.e. n > g^2 + g. */
    if (n > g * g + g)
        g++;
    return (ql_fix)g;
}

long double ql_ref_rsqrt(ql_fix a)
{
    return 16777216.0L / sqrtl((long double)a);
}

int ql_ref_rsqrt_within1(ql_fix a, ql_fix got)
{
    /* |g - 2^24/sqrt(a)| <= 1  <=>  (g-1)^2 a <= 2^48 <= (g+1)^2 a, g >= 1. */
    ref_i128 g = got, lo, hi, t = (ref_i128)1 << 48;
    if (a <= 0 || got < 1)
        return 0;
    lo = (g - 1) * (g - 1) * a;
    hi = (g + 1) * (g + 1) * a;
    return lo <= t && t <= hi;
}

long double ql_ref_mul_err(ql_fix a, ql_fix b, ql_fix got)
{
    ref_i128 diff = (ref_i128)got * 65536 - (ref_i128)a * b;
    return absl_i128(diff) / 65536.0L;
}

long double ql_ref_div_err(ql_fix a, ql_fix b, ql_fix got)
{
    ref_i128 diff = (ref_i128)got * b - (ref_i128)a * 65536;
    return absl_i128(diff) / absl_i128(b);
}

long double ql_ref_sqrt_err(ql_fix a, ql_fix got)
{
    long double e = sqrtl((long double)a * 65536.0L);
    return fabsl((long double)got - e);
}

/* ---------------------------------------------------------------- vectors */

ql_ref_vec3 ql_ref_vec(ql_vec3 v)
{
    ql_ref_vec3 r;
    r.x = ql_ref_d(v.x);
    r.y = ql_ref_d(v.y);
    r.z = ql_ref_d(v.z);
    return r;
}

double ql_ref_vdot(ql_ref_vec3 a, ql_ref_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

ql_ref_vec3 ql_ref_vcross(ql_ref_vec3 a, ql_ref_vec3 b)
{
    ql_ref_vec3 r;
    r.x = a.y * b.z - a.z * b.y;
    r.y = a.z * b.x - a.x * b.z;
    r.z = a.x * b.y - a.y * b.x;
    return r;
}

double ql_ref_vlength(ql_ref_vec3 v) { return sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

ql_ref_vec3 ql_ref_vnormalize(ql_ref_vec3 v)
{
    double len = ql_ref_vlength(v);
    if (len == 0)
        return v;
    v.x /= len;
    v.y /= len;
    v.z /= len;
    return v;
}

ql_ref_vec3 ql_ref_vreflect(ql_ref_vec3 l, ql_ref_vec3 n)
{
    double k = 2.0 * ql_ref_vdot(n, l);
    ql_ref_vec3 r;
    r.x = k * n.x - l.x;
    r.y = k * n.y - l.y;
    r.z = k * n.z - l.z;
    return r;
}

ql_fix ql_ref_dot_exact(ql_vec3 a, ql_vec3 b)
{
    ref_i128 s = (ref_i128)a.x * b.x + (ref_i128)a.y * b.y + (ref_i128)a.z * b.z;
    return sat128(round_shift(s, 16));
}

ql_vec3 ql_ref_cross_exact(ql_vec3 a, ql_vec3 b)
{
    ql_vec3 r;
    r.x = sat128(round_shift((ref_i128)a.y * b.z - (ref_i128)a.z * b.y, 16));
    r.y = sat128(round_shift((ref_i128)a.z * b.x - (ref_i128)a.x * b.z, 16));
    r.z = sat128(round_shift((ref_i128)a.x * b.y - (ref_i128)a.y * b.x, 16));
    return r;
}

long double ql_ref_length_lsb(ql_vec3 v)
{
    /* Each square < 2^62 + 1, the sum < 2^64: exact in 64 bits and long double. */
    uint64_t s = (uint64_t)((int64_t)v.x * v.x) + (uint64_t)((int64_t)v.y * v.y) +
                 (uint64_t)((int64_t)v.z * v.z);
    return sqrtl((long double)s);
}

/* ------------------------------------------------------------------ power */

long double ql_ref_pow(long double x, unsigned n)
{
    if (n == 0)
        return 1.0L;
    return powl(x, (long double)n);
}

/* -------------------------------------------------------------- shading */

/* The power as light.h defines it: base clamped to [0, 1], exponent to
 * QL_SHININESS_MAX, 0^0 = 1. */
static double spec_pow(double x, unsigned n)
{
    if (n > QL_SHININESS_MAX)
        n = QL_SHININESS_MAX;
    if (!(x > 0))
        x = 0;
    if (x > 1)
        x = 1;
    if (n == 0)
        return 1.0;
    return pow(x, (double)n);
}

static ql_ref_vec3 vsub(ql_ref_vec3 a, ql_ref_vec3 b)
{
    ql_ref_vec3 r;
    r.x = a.x - b.x;
    r.y = a.y - b.y;
    r.z = a.z - b.z;
    return r;
}

static double clamp01(double v) { return v < 0 ? 0 : v > 1 ? 1 : v; }
static double nonneg(double v) { return v > 0 ? v : 0; }

/* One evaluation of the equation; lights come from s->lights, or converted
 * one at a time from ql (when not NULL). */
static void shade_core(const ql_ref_scene *s, const ql_light *ql, const ql_ref_material *m,
                       ql_ref_vec3 point, ql_ref_vec3 normal, ql_ref_rgb *out, ql_ref_jumps *jp)
{
    ql_ref_rgb I;
    ql_ref_jumps j;
    ql_ref_vec3 N, V;
    double vlen;
    unsigned i, n;

    j.gate = j.cone = j.halfway = j.near = HUGE_VAL;
    I.r = I.g = I.b = 0;
    if (s == NULL || m == NULL) {
        *out = I;
        *jp = j;
        return;
    }
    I.r = s->ambient.r * m->ka * m->diffuse.r;
    I.g = s->ambient.g * m->ka * m->diffuse.g;
    I.b = s->ambient.b * m->ka * m->diffuse.b;

    N = ql_ref_vnormalize(normal);
    if (s->local_viewer) {
        V = vsub(s->viewer, point);
        vlen = ql_ref_vlength(V);
        j.near = vlen;
    } else {
        V = s->viewer;
        vlen = ql_ref_vlength(V);
    }
    V = ql_ref_vnormalize(V);
    n = m->shininess;

    if (ql_ref_vlength(normal) > 0 && (s->lights != NULL || ql != NULL)) {
        for (i = 0; i < s->light_count; i++) {
            ql_ref_light lt = ql ? ql_ref_light_q(&ql[i]) : s->lights[i];
            ql_ref_vec3 L;
            double fatt = 1.0, NL, diff, S = 0.0;

            if (lt.type == QL_LIGHT_POINT || lt.type == QL_LIGHT_SPOT) {
                double d, c1 = nonneg(lt.c1), c2 = nonneg(lt.c2), c3 = nonneg(lt.c3);
                L = vsub(lt.position, point);
                d = ql_ref_vlength(L);
                if (d == 0)
                    continue;
                if (d < j.near)
                    j.near = d;
                L.x /= d;
                L.y /= d;
                L.z /= d;
                if (c1 != 0 || c2 != 0 || c3 != 0) {
                    double den = c1 + c2 * d + c3 * d * d;
                    fatt = den <= 1.0 ? 1.0 : 1.0 / den;
                }
                if (lt.type == QL_LIGHT_SPOT) {
                    ql_ref_vec3 D;
                    double c;
                    if (ql_ref_vlength(lt.spot_direction) == 0)
                        continue;
                    D = ql_ref_vnormalize(lt.spot_direction);
                    c = -ql_ref_vdot(L, D);
                    if (fabs(c - lt.spot_cos_cutoff) < j.cone)
                        j.cone = fabs(c - lt.spot_cos_cutoff);
                    if (c >= lt.spot_cos_cutoff)
                        fatt *= spec_pow(c, lt.spot_exponent);
                    else
                        fatt = 0.0;
                }
            } else if (lt.type == QL_LIGHT_DIRECTIONAL) {
                if (ql_ref_vlength(lt.position) == 0)
                    continue;
                L = ql_ref_vnormalize(lt.position);
            } else {
                continue;
            }

            NL = ql_ref_vdot(N, L);
            if (fabs(NL) < j.gate)
                j.gate = fabs(NL);
            diff = nonneg(NL);
            if (NL > 0 && vlen > 0) {
                if (s->specular_model == QL_SPECULAR_BLINN) {
                    ql_ref_vec3 H;
                    double h;
                    H.x = L.x + V.x;
                    H.y = L.y + V.y;
                    H.z = L.z + V.z;
                    h = ql_ref_vlength(H);
                    if (h < j.halfway)
                        j.halfway = h;
                    if (h > 0)
                        S = spec_pow(ql_ref_vdot(N, H) / h, n);
                } else {
                    ql_ref_vec3 R = ql_ref_vreflect(L, N);
                    S = spec_pow(ql_ref_vdot(R, V), n);
                }
            }
            I.r += fatt * lt.intensity.r * (m->kd * m->diffuse.r * diff + m->ks * m->specular.r * S);
            I.g += fatt * lt.intensity.g * (m->kd * m->diffuse.g * diff + m->ks * m->specular.g * S);
            I.b += fatt * lt.intensity.b * (m->kd * m->diffuse.b * diff + m->ks * m->specular.b * S);
        }
    }
    I.r = clamp01(I.r);
    I.g = clamp01(I.g);
    I.b = clamp01(I.b);
    *out = I;
    *jp = j;
}

ql_ref_rgb ql_ref_shade(const ql_ref_scene *s, const ql_ref_material *m,
                        ql_ref_vec3 point, ql_ref_vec3 normal)
{
    ql_ref_rgb out;
    ql_ref_jumps j;
    shade_core(s, NULL, m, point, normal, &out, &j);
    return out;
}

ql_ref_jumps ql_ref_shade_jumps(const ql_ref_scene *s, const ql_ref_material *m,
                                ql_ref_vec3 point, ql_ref_vec3 normal)
{
    ql_ref_rgb out;
    ql_ref_jumps j;
    shade_core(s, NULL, m, point, normal, &out, &j);
    return j;
}

ql_ref_rgb ql_ref_rgb_q(ql_rgb c)
{
    ql_ref_rgb r;
    r.r = ql_ref_d(c.r);
    r.g = ql_ref_d(c.g);
    r.b = ql_ref_d(c.b);
    return r;
}

ql_ref_light ql_ref_light_q(const ql_light *l)
{
    ql_ref_light r;
    r.type = l->type;
    r.position = ql_ref_vec(l->position);
    r.intensity = ql_ref_rgb_q(l->intensity);
    r.c1 = ql_ref_d(l->c1);
    r.c2 = ql_ref_d(l->c2);
    r.c3 = ql_ref_d(l->c3);
    r.spot_direction = ql_ref_vec(l->spot_direction);
    r.spot_cos_cutoff = ql_ref_d(l->spot_cos_cutoff);
    r.spot_exponent = l->spot_exponent;
    return r;
}

ql_ref_material ql_ref_material_q(const ql_material *m)
{
    ql_ref_material r;
    r.diffuse = ql_ref_rgb_q(m->diffuse);
    r.specular = ql_ref_rgb_q(m->specular);
    r.ka = ql_ref_d(m->ka);
    r.kd = ql_ref_d(m->kd);
    r.ks = ql_ref_d(m->ks);
    r.shininess = m->shininess;
    return r;
}

static void scene_q(const ql_scene *s, ql_ref_scene *r)
{
    r->ambient = ql_ref_rgb_q(s->ambient);
    r->lights = NULL;
    r->light_count = s->light_count;
    r->viewer = ql_ref_vec(s->viewer);
    r->local_viewer = s->local_viewer;
    r->specular_model = s->specular_model;
}

static void shade_q(const ql_scene *s, const ql_material *m, ql_vec3 point, ql_vec3 normal,
                    ql_ref_rgb *out, ql_ref_jumps *j)
{
    ql_ref_scene rs;
    ql_ref_material rm;
    if (s == NULL || m == NULL) {
        shade_core(NULL, NULL, NULL, ql_ref_vec(point), ql_ref_vec(normal), out, j);
        return;
    }
    scene_q(s, &rs);
    rm = ql_ref_material_q(m);
    if (s->lights == NULL)
        rs.light_count = 0;
    shade_core(&rs, s->lights, &rm, ql_ref_vec(point), ql_ref_vec(normal), out, j);
}

ql_ref_rgb ql_ref_shade_q(const ql_scene *s, const ql_material *m, ql_vec3 point, ql_vec3 normal)
{
    ql_ref_rgb out;
    ql_ref_jumps j;
    shade_q(s, m, point, normal, &out, &j);
    return out;
}

ql_ref_jumps ql_ref_shade_jumps_q(const ql_scene *s, const ql_material *m,
                                  ql_vec3 point, ql_vec3 normal)
{
    ql_ref_rgb out;
    ql_ref_jumps j;
    shade_q(s, m, point, normal, &out, &j);
    return j;
}
