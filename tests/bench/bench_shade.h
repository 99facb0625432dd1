/*
 * tests/bench/bench_shade.h - one plain transcription of the lighting
 * equation of include/qlight/light.h (point and directional lights, Phong
 * and Blinn), written once and instantiated by bench_core.c for three
 * number types: double (the "plain double code" of the benchmark), long
 * double (the exact reference the errors are measured against) and
 * libfixmath's fix16_t (what a libfixmath user would write: fix16_mul,
 * fix16_div, fix16_sqrt, normalize as v / sqrt(v.v)).
 *
 * Writing it once means the three sides evaluate the same equation in the
 * same order; only the arithmetic differs.  It shares no code with src/.
 *
 * Include it (no include guard: it is meant to be included several times)
 * after defining:
 *   BS_T          the scalar type
 *   BS_(name)     name mangling, e.g. name##_d
 *   BS_ADD(a, b), BS_SUB(a, b), BS_MUL(a, b), BS_DIV(a, b), BS_SQRT(a)
 *   BS_POW(x, n)  x^n for x >= 0, unsigned n, with 0^0 = 1
 *   BS_ONE, BS_ZERO
 * and NOINLINE (the includer's attribute keeping a function out of line, so
 * the double and fix16 code pay one call per operation like the libraries).
 * The file #undefs them all at the end.
 */

typedef struct { BS_T x, y, z; } BS_(vec);
typedef struct { BS_T r, g, b; } BS_(rgb);
typedef struct {
    int      directional;   /* 0: point light */
    BS_(vec) pos;           /* point: position; directional: towards the light */
    BS_(rgb) ip;
    BS_T     c1, c2, c3;
} BS_(light);
typedef struct {
    BS_(rgb) od, os;
    BS_T     ka, kd, ks;
    unsigned n;
} BS_(mat);
typedef struct {
    BS_(rgb)          ia;
    const BS_(light) *lights;
    unsigned          count;
    BS_(vec)          viewer;
    int               local;
    int               blinn;
} BS_(scene);
/* One shading call's inputs; s.lights points at l. */
typedef struct {
    BS_(scene) s;
    BS_(light) l[2];
    BS_(mat)   m;
    BS_(vec)   p, n;
} BS_(case);

static BS_T BS_(dot)(BS_(vec) a, BS_(vec) b)
{
    return BS_ADD(BS_ADD(BS_MUL(a.x, b.x), BS_MUL(a.y, b.y)), BS_MUL(a.z, b.z));
}

static BS_(vec) BS_(vsub)(BS_(vec) a, BS_(vec) b)
{
    BS_(vec) r;
    r.x = BS_SUB(a.x, b.x);
    r.y = BS_SUB(a.y, b.y);
    r.z = BS_SUB(a.z, b.z);
    return r;
}

static BS_(vec) BS_(vadd)(BS_(vec) a, BS_(vec) b)
{
    BS_(vec) r;
    r.x = BS_ADD(a.x, b.x);
    r.y = BS_ADD(a.y, b.y);
    r.z = BS_ADD(a.z, b.z);
    return r;
}

/* v / |v|; *len = |v|.  A zero length gives the zero vector. */
static BS_(vec) BS_(normalize_len)(BS_(vec) v, BS_T *len)
{
    BS_T l = BS_SQRT(BS_(dot)(v, v));
    BS_(vec) r;
    *len = l;
    if (!(l > BS_ZERO)) {
        r.x = r.y = r.z = BS_ZERO;
        return r;
    }
    r.x = BS_DIV(v.x, l);
    r.y = BS_DIV(v.y, l);
    r.z = BS_DIV(v.z, l);
    return r;
}

#if defined(__GNUC__)
__attribute__((unused))
#endif
NOINLINE static BS_(vec) BS_(normalize)(BS_(vec) v)
{
    BS_T l;
    return BS_(normalize_len)(v, &l);
}

static BS_T BS_(clamp01)(BS_T v)
{
    return v < BS_ZERO ? BS_ZERO : v > BS_ONE ? BS_ONE : v;
}

NOINLINE static BS_(rgb) BS_(shade)(const BS_(scene) *s, const BS_(mat) *m, BS_(vec) p, BS_(vec) nrm)
{
    BS_(rgb) c;
    BS_(vec) N, V;
    BS_T nlen, vlen;
    unsigned i;

    c.r = BS_MUL(BS_MUL(s->ia.r, m->ka), m->od.r);
    c.g = BS_MUL(BS_MUL(s->ia.g, m->ka), m->od.g);
    c.b = BS_MUL(BS_MUL(s->ia.b, m->ka), m->od.b);
    N = BS_(normalize_len)(nrm, &nlen);
    if (!(nlen > BS_ZERO))
        goto out;
    V = BS_(normalize_len)(s->local ? BS_(vsub)(s->viewer, p) : s->viewer, &vlen);

    for (i = 0; i < s->count; i++) {
        const BS_(light) *lt = &s->lights[i];
        BS_(vec) L;
        BS_T d, f = BS_ONE, nl, S = BS_ZERO, dif, spe;

        L = BS_(normalize_len)(lt->directional ? lt->pos : BS_(vsub)(lt->pos, p), &d);
        if (!(d > BS_ZERO))
            continue;
        if (!lt->directional) {
            BS_T den = BS_ADD(BS_ADD(lt->c1, BS_MUL(lt->c2, d)), BS_MUL(lt->c3, BS_MUL(d, d)));
            if (den > BS_ONE)
                f = BS_DIV(BS_ONE, den);
        }
        nl = BS_(dot)(N, L);
        if (!(nl > BS_ZERO))
            continue;
        if (vlen > BS_ZERO) {
            if (s->blinn) {
                BS_T hlen, nh;
                BS_(vec) H = BS_(normalize_len)(BS_(vadd)(L, V), &hlen);
                if (hlen > BS_ZERO) {
                    nh = BS_(dot)(N, H);
                    S = BS_POW(nh > BS_ZERO ? nh : BS_ZERO, m->n);
                }
            } else {
                BS_T t = BS_ADD(nl, nl), rv;
                BS_(vec) R;
                R.x = BS_SUB(BS_MUL(t, N.x), L.x);
                R.y = BS_SUB(BS_MUL(t, N.y), L.y);
                R.z = BS_SUB(BS_MUL(t, N.z), L.z);
                rv = BS_(dot)(R, V);
                S = BS_POW(rv > BS_ZERO ? rv : BS_ZERO, m->n);
            }
        }
        dif = BS_MUL(m->kd, nl);
        spe = BS_MUL(m->ks, S);
        c.r = BS_ADD(c.r, BS_MUL(BS_MUL(f, lt->ip.r), BS_ADD(BS_MUL(dif, m->od.r), BS_MUL(spe, m->os.r))));
        c.g = BS_ADD(c.g, BS_MUL(BS_MUL(f, lt->ip.g), BS_ADD(BS_MUL(dif, m->od.g), BS_MUL(spe, m->os.g))));
        c.b = BS_ADD(c.b, BS_MUL(BS_MUL(f, lt->ip.b), BS_ADD(BS_MUL(dif, m->od.b), BS_MUL(spe, m->os.b))));
    }
out:
    c.r = BS_(clamp01)(c.r);
    c.g = BS_(clamp01)(c.g);
    c.b = BS_(clamp01)(c.b);
    return c;
}

#undef BS_T
#undef BS_
#undef BS_ADD
#undef BS_SUB
#undef BS_MUL
#undef BS_DIV
#undef BS_SQRT
#undef BS_POW
#undef BS_ONE
#undef BS_ZERO
