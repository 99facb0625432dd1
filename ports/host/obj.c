/*
 * ports/host/obj.c - Wavefront OBJ reader (see obj.h).
 */
#include "obj.h"
#include "pathmsg.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct { double x, y, z; } dv3;

typedef struct {
    void  *data;
    size_t count, cap, size;
} vec;

static int vec_push(vec *v, const void *item)
{
    if (v->count == v->cap) {
        size_t nc = v->cap ? v->cap * 2 : 256;
        void *nd = realloc(v->data, nc * v->size);
        if (!nd)
            return -1;
        v->data = nd;
        v->cap = nc;
    }
    memcpy((char *)v->data + v->count * v->size, item, v->size);
    v->count++;
    return 0;
}

/* A face corner: position index, normal index (-1: none), both 0-based. */
typedef struct { long v, n; } corner;

typedef struct {
    const char *name;
    char *err;
    size_t errlen;
    long line;
} ctx;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static int fail(ctx *c, const char *fmt, ...)
{
    char msg[320];
    int n;
    va_list ap;
    if (c->line > 0)
        n = snprintf(msg, sizeof msg, ":%ld: ", c->line);
    else
        n = snprintf(msg, sizeof msg, ": ");
    va_start(ap, fmt);
    vsnprintf(msg + n, sizeof msg - (size_t)n, fmt, ap);
    va_end(ap);
    ql_path_msg(c->err, c->errlen, c->name, msg);
    return -1;
}

static const char *const ignored[] = {
    "o", "g", "s", "usemtl", "mtllib", "vt", "vp", "l", "p", "cstype", "deg", "bmat", "step",
    "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "con", "mg",
    "bevel", "c_interp", "d_interp", "lod", "maplib", "usemap", "shadow_obj", "trace_obj",
    "ctech", "stech", 0
};

/* Parse up to 3 doubles (v and vn); returns how many. */
static int parse_numbers(ctx *c, char **p, double out[3], int want, const char *what)
{
    int n = 0;
    while (n < want) {
        char *end;
        double d;
        while (**p == ' ' || **p == '\t') (*p)++;
        if (!**p)
            break;
        errno = 0;
        d = strtod(*p, &end);
        if (end == *p || (*end && !isspace((unsigned char)*end)))
            return fail(c, "%s: '%.*s' is not a number", what, (int)strcspn(*p, " \t"), *p), -1;
        /* ERANGE on underflow is a coordinate near zero (accepted);
         * on overflow strtod returns HUGE_VAL */
        if (!isfinite(d) || (errno == ERANGE && fabs(d) > 1.0))
            return fail(c, "%s: number out of range", what), -1;
        out[n++] = d;
        *p = end;
    }
    if (n < want)
        return fail(c, "%s needs %d coordinates, found %d", what, want, n), -1;
    return n;
}

/* Resolve a 1-based or negative OBJ index against count items so far;
 * txt/len is the index as written (for the message). */
static int resolve(ctx *c, long i, const char *txt, int len, size_t count, const char *what,
                   long *out)
{
    if (i == 0)
        return fail(c, "%s index 0 (OBJ indices start at 1)", what);
    if (i > 0) {
        if ((size_t)i > count)
            return fail(c, "%s index %.*s out of range (%zu defined so far)", what, len, txt, count);
        *out = i - 1;
    } else {
        /* -(i + 1) cannot overflow, even for LONG_MIN */
        if ((unsigned long)-(i + 1) >= count)
            return fail(c, "%s index %.*s out of range (%zu defined so far)", what, len, txt, count);
        *out = (long)count + i;
    }
    return 0;
}

/* One index of a face corner at p: 0 and *end set, 1 when there is no
 * number, 2 when it does not fit a long (*end still set past its digits). */
static int parse_index(const char *p, char **end, long *out)
{
    errno = 0;
    *out = strtol(p, end, 10);
    if (*end == p)
        return 1;
    return errno == ERANGE ? 2 : 0;
}

static int parse_corner(ctx *c, const char *tok, size_t len, size_t nv, size_t nn, corner *out)
{
    static const char *const part[3] = { "face", "face texture", "face normal" };
    char buf[96];
    char *p, *end;
    const char *txt[3] = { NULL, NULL, NULL };
    int tlen[3] = { 0, 0, 0 }, range[3] = { 0, 0, 0 }, k;
    long vi, ti = 0, ni = 0;
    int have_n = 0;
    if (len >= sizeof buf)
        return fail(c, "face vertex '%.*s' too long", (int)len, tok);
    memcpy(buf, tok, len);
    buf[len] = 0;
    p = buf;
    if ((range[0] = parse_index(p, &end, &vi)) == 1)
        return fail(c, "bad face vertex '%s' (want v, v/vt, v//vn or v/vt/vn)", buf);
    txt[0] = p;
    tlen[0] = (int)(end - p);
    p = end;
    if (*p == '/') {
        p++;
        if (*p != '/') {
            if ((range[1] = parse_index(p, &end, &ti)) == 1)
                return fail(c, "bad face vertex '%s' (want v, v/vt, v//vn or v/vt/vn)", buf);
            txt[1] = p;
            tlen[1] = (int)(end - p);
            p = end;
        }
        if (*p == '/') {
            p++;
            if ((range[2] = parse_index(p, &end, &ni)) == 1)
                return fail(c, "bad face vertex '%s' (want v, v/vt, v//vn or v/vt/vn)", buf);
            txt[2] = p;
            tlen[2] = (int)(end - p);
            p = end;
            have_n = 1;
        }
    }
    if (*p)
        return fail(c, "bad face vertex '%s' (want v, v/vt, v//vn or v/vt/vn)", buf);
    for (k = 0; k < 3; k++)
        if (range[k])
            return fail(c, "%s index %.*s out of range", part[k], tlen[k], txt[k]);
    (void)ti;   /* texture coordinates are ignored (only overflow is checked) */
    if (resolve(c, vi, txt[0], tlen[0], nv, "face", &out->v))
        return -1;
    out->n = -1;
    if (have_n && resolve(c, ni, txt[2], tlen[2], nn, "face normal", &out->n))
        return -1;
    return 0;
}

/* Divide n by a power of two near its largest |component| (exact, so the
 * direction is unchanged); returns n's original length, inf when that
 * exceeds a double, 0 for a zero vector. */
static double rescale3(dv3 *n)
{
    double m = fabs(n->x) > fabs(n->y) ? fabs(n->x) : fabs(n->y);
    int e;
    if (fabs(n->z) > m) m = fabs(n->z);
    if (!(m > 0))
        return 0;
    (void)frexp(m, &e);
    n->x = ldexp(n->x, -e);
    n->y = ldexp(n->y, -e);
    n->z = ldexp(n->z, -e);
    return ldexp(sqrt(n->x * n->x + n->y * n->y + n->z * n->z), e);
}

/* Open-addressing map (v, n) -> mesh vertex. */
typedef struct { long v, n; uint32_t id; int used; } slot;

static uint32_t hash2(long v, long n)
{
    uint64_t h = (uint64_t)(v + 1) * 0x9E3779B97F4A7C15ull ^ (uint64_t)(n + 2) * 0xC2B2AE3D27D4EB4Full;
    return (uint32_t)(h >> 32);
}

void ql_obj_free(ql_obj *obj)
{
    if (!obj)
        return;
    free(obj->positions);
    free(obj->normals);
    free(obj->indices);
    memset(obj, 0, sizeof *obj);
}

int ql_obj_parse(const char *text, size_t len, const char *name, const ql_obj_options *opt,
                 ql_obj *out, char *err, size_t errlen)
{
    ctx c = { name ? name : "<obj>", err, errlen, 0 };
    vec pos = { 0, 0, 0, sizeof(dv3) }, nrm = { 0, 0, 0, sizeof(dv3) }, tris = { 0, 0, 0, sizeof(corner) };
    vec facev = { 0, 0, 0, sizeof(corner) };
    vec tline = { 0, 0, 0, sizeof(long) };   /* the line of each triangle (for messages) */
    size_t off = 0, i;
    char *line = NULL;
    size_t linecap = 0;
    int rc = -1;
    slot *map = NULL;
    size_t mapcap = 0;
    uint32_t nverts = 0, ntris = 0;
    long *vkey = NULL, *nkey = NULL;
    dv3 *acc = NULL;
    /* mesh position = (file / unit - ctr) * gain: unit is a power of two
     * near the largest |coordinate| used (so the division is exact and
     * nothing below overflows), ctr the centre and gain the fit in units of
     * unit; without a fit unit = gain = 1, ctr = 0 */
    double ctr[3] = { 0, 0, 0 }, unit = 1, gain = 1;

    if (!out)
        return fail(&c, "no output");
    memset(out, 0, sizeof *out);
    if (err && errlen)
        err[0] = 0;
    while (off < len) {
        size_t e = off, l;
        char *p, *kw;
        c.line++;
        while (e < len && text[e] != '\n') e++;
        l = e - off;
        if (l + 1 > linecap) {
            char *nl = realloc(line, l + 1);
            if (!nl) { fail(&c, "out of memory"); goto done; }
            line = nl;
            linecap = l + 1;
        }
        memcpy(line, text + off, l);
        line[l] = 0;
        off = e + 1;
        if (memchr(line, 0, l)) { fail(&c, "NUL byte: not a text file"); goto done; }
        if (l && line[l - 1] == '\r') line[--l] = 0;
        { char *h = strchr(line, '#'); if (h) *h = 0; }
        p = line;
        while (*p == ' ' || *p == '\t') p++;
        if (!*p) continue;
        kw = p;
        while (*p && !isspace((unsigned char)*p)) p++;
        if (*p) *p++ = 0;
        if (strcmp(kw, "v") == 0 || strcmp(kw, "vn") == 0) {
            double d[3];
            int isv = kw[1] == 0;
            if (parse_numbers(&c, &p, d, 3, isv ? "v" : "vn") < 0) goto done;
            if (isv) {
                /* an optional w, or the r g b (w r g b) colour extension,
                 * may follow: numbers, ignored; anything else is an error */
                dv3 q = { d[0], d[1], d[2] };
                int extra = 0;
                for (;;) {
                    double x[3];
                    while (*p == ' ' || *p == '\t') p++;
                    if (!*p)
                        break;
                    if (++extra > 4) { fail(&c, "v has more than 7 numbers (x y z [w] [r g b])"); goto done; }
                    if (parse_numbers(&c, &p, x, 1, "v") < 0) goto done;
                }
                if (!(opt && opt->fit_radius > 0) &&
                    (fabs(q.x) >= 32767.5 || fabs(q.y) >= 32767.5 || fabs(q.z) >= 32767.5)) {
                    fail(&c, "v (%g, %g, %g) outside the Q16 range |c| < 32768 (use a fit radius)", q.x, q.y, q.z);
                    goto done;
                }
                if (vec_push(&pos, &q)) { fail(&c, "out of memory"); goto done; }
            } else {
                while (*p == ' ' || *p == '\t') p++;
                if (*p) { fail(&c, "vn has more than 3 coordinates"); goto done; }
                {
                    dv3 q = { d[0], d[1], d[2] };
                    if (vec_push(&nrm, &q)) { fail(&c, "out of memory"); goto done; }
                }
            }
        } else if (strcmp(kw, "f") == 0) {
            facev.count = 0;
            for (;;) {
                size_t tl;
                corner cn;
                while (*p == ' ' || *p == '\t') p++;
                if (!*p) break;
                tl = strcspn(p, " \t");
                if (parse_corner(&c, p, tl, pos.count, nrm.count, &cn)) goto done;
                if (vec_push(&facev, &cn)) { fail(&c, "out of memory"); goto done; }
                p += tl;
            }
            if (facev.count < 3) { fail(&c, "face with %zu vertices (need at least 3)", facev.count); goto done; }
            out->file_faces++;
            for (i = 1; i + 1 < facev.count; i++) {
                const corner *f = facev.data;
                if (f[0].v == f[i].v || f[i].v == f[i + 1].v || f[0].v == f[i + 1].v) {
                    out->dropped_triangles++;
                    continue;
                }
                if (vec_push(&tris, &f[0]) || vec_push(&tris, &f[i]) || vec_push(&tris, &f[i + 1]) ||
                    vec_push(&tline, &c.line)) {
                    fail(&c, "out of memory");
                    goto done;
                }
            }
        } else {
            int k, known = 0;
            for (k = 0; ignored[k]; k++)
                if (strcmp(kw, ignored[k]) == 0) known = 1;
            if (!known) { fail(&c, "unknown statement '%s'", kw); goto done; }
        }
    }
    c.line = 0;
    out->file_positions = (uint32_t)pos.count;
    out->file_normals = (uint32_t)nrm.count;
    if (tris.count == 0) { fail(&c, "no faces"); goto done; }
    if (tris.count / 3 > QL_MESH_MAX_TRIANGLES) { fail(&c, "%zu triangles: too many", tris.count / 3); goto done; }

    /* Fit: centre on the bounding box of the used positions, scale to fit_radius. */
    {
        const dv3 *P = pos.data;
        double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL }, r2 = 0;
        double big = 0;
        const corner *t = tris.data;
        int k, e;
        for (i = 0; i < tris.count; i++) {
            const double *q = &P[t[i].v].x;
            for (k = 0; k < 3; k++)
                if (fabs(q[k]) > big) big = fabs(q[k]);
        }
        if (big > 0) {
            (void)frexp(big, &e);
            unit = ldexp(1.0, e - 1);   /* big / unit in [1, 2); 2^1023 at most */
        }
        for (i = 0; i < tris.count; i++) {
            const double *q = &P[t[i].v].x;
            for (k = 0; k < 3; k++) {
                double u = q[k] / unit;
                if (u < lo[k]) lo[k] = u;
                if (u > hi[k]) hi[k] = u;
            }
        }
        if (opt && opt->fit_radius > 0) {
            double scale;
            if (opt->fit_radius >= 32767) { fail(&c, "fit radius %g does not fit Q16", opt->fit_radius); goto done; }
            for (k = 0; k < 3; k++) ctr[k] = lo[k] / 2 + hi[k] / 2;
            for (i = 0; i < tris.count; i++) {
                const double *q = &P[t[i].v].x;
                double d = 0;
                for (k = 0; k < 3; k++)
                    d += (q[k] / unit - ctr[k]) * (q[k] / unit - ctr[k]);   /* < 48 */
                if (d > r2) r2 = d;
            }
            gain = r2 > 0 ? opt->fit_radius / sqrt(r2) : unit;
            scale = gain / unit;
            if (!(scale > 0) || !isfinite(scale)) {
                fail(&c, "fit radius %g: scale %g for coordinates up to %g is not usable", opt->fit_radius,
                     scale, big);
                goto done;
            }
            for (k = 0; k < 3; k++) out->fit_center[k] = ctr[k] * unit;
            out->fit_scale = scale;
        } else {
            /* (every v was checked against the Q16 range on its line) */
            unit = 1;
            out->fit_scale = 0;
        }
    }

    /* Distinct (v, vn) pairs -> mesh vertices. */
    mapcap = 1;
    while (mapcap < tris.count * 2) mapcap <<= 1;
    map = calloc(mapcap, sizeof *map);
    vkey = malloc(sizeof *vkey * tris.count);
    nkey = malloc(sizeof *nkey * tris.count);
    out->indices = malloc(sizeof *out->indices * tris.count);
    if (!map || !vkey || !nkey || !out->indices) { fail(&c, "out of memory"); goto done; }
    {
        const corner *t = tris.data;
        for (i = 0; i < tris.count; i++) {
            uint32_t h = hash2(t[i].v, t[i].n) & (uint32_t)(mapcap - 1);
            while (map[h].used && (map[h].v != t[i].v || map[h].n != t[i].n))
                h = (h + 1) & (uint32_t)(mapcap - 1);
            if (!map[h].used) {
                if (nverts >= QL_MESH_MAX_VERTICES) {
                    c.line = ((const long *)tline.data)[i / 3];   /* the face that crossed the limit */
                    fail(&c, "more than %u distinct vertices: too many for 16-bit indices", QL_MESH_MAX_VERTICES);
                    goto done;
                }
                map[h].used = 1;
                map[h].v = t[i].v;
                map[h].n = t[i].n;
                map[h].id = nverts;
                vkey[nverts] = t[i].v;
                nkey[nverts] = t[i].n;
                nverts++;
            }
            out->indices[i] = (ql_index)map[h].id;
        }
        ntris = (uint32_t)(tris.count / 3);
    }
    /* Face normals accumulated per file position (area-weighted). */
    acc = calloc(pos.count, sizeof *acc);
    out->positions = malloc(sizeof *out->positions * nverts);
    out->normals = malloc(sizeof *out->normals * nverts);
    if (!acc || !out->positions || !out->normals) { fail(&c, "out of memory"); goto done; }
    {
        const corner *t = tris.data;
        const dv3 *P = pos.data;
        for (i = 0; i < tris.count; i += 3) {
            /* in units of unit: the direction is the same, nothing overflows */
            dv3 a = { P[t[i].v].x / unit, P[t[i].v].y / unit, P[t[i].v].z / unit };
            dv3 b = { P[t[i + 1].v].x / unit, P[t[i + 1].v].y / unit, P[t[i + 1].v].z / unit };
            dv3 d = { P[t[i + 2].v].x / unit, P[t[i + 2].v].y / unit, P[t[i + 2].v].z / unit };
            dv3 e1 = { b.x - a.x, b.y - a.y, b.z - a.z }, e2 = { d.x - a.x, d.y - a.y, d.z - a.z };
            dv3 n = { e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x };
            int k;
            for (k = 0; k < 3; k++) {
                acc[t[i + k].v].x += n.x;
                acc[t[i + k].v].y += n.y;
                acc[t[i + k].v].z += n.z;
            }
        }
    }
    {
        const dv3 *P = pos.data, *N = nrm.data;
        uint32_t v;
        for (v = 0; v < nverts; v++) {
            const dv3 *p = &P[vkey[v]];
            dv3 n = { 0, 0, 0 };
            double l;
            double q[3] = { (p->x / unit - ctr[0]) * gain, (p->y / unit - ctr[1]) * gain,
                            (p->z / unit - ctr[2]) * gain };
            out->positions[v].x = (ql_fix)lround(q[0] * 65536);
            out->positions[v].y = (ql_fix)lround(q[1] * 65536);
            out->positions[v].z = (ql_fix)lround(q[2] * 65536);
            if (nkey[v] >= 0)
                n = N[nkey[v]];
            l = rescale3(&n);
            if (!(l > 1e-30)) {
                n = acc[vkey[v]];
                l = rescale3(&n);
                out->computed_normals++;
            }
            if (l > 0) {
                l = sqrt(n.x * n.x + n.y * n.y + n.z * n.z);   /* of the rescaled n, in [0.5, 1.8) */
                out->normals[v].x = (ql_fix)lround(n.x / l * 65536);
                out->normals[v].y = (ql_fix)lround(n.y / l * 65536);
                out->normals[v].z = (ql_fix)lround(n.z / l * 65536);
            } else {
                out->normals[v].x = out->normals[v].y = out->normals[v].z = 0;
            }
        }
    }
    if (opt && opt->fit_radius > 0) {
        /* a fit too small for Q16 collapses every triangle */
        const ql_vec3 *q = out->positions;
        const ql_index *x = out->indices;
        uint32_t t;
        for (t = 0; t < ntris; t++) {
            ql_vec3 a = q[x[3 * t]], b = q[x[3 * t + 1]], d = q[x[3 * t + 2]];
            double e1[3] = { (double)b.x - a.x, (double)b.y - a.y, (double)b.z - a.z };
            double e2[3] = { (double)d.x - a.x, (double)d.y - a.y, (double)d.z - a.z };
            if (e1[1] * e2[2] != e1[2] * e2[1] || e1[2] * e2[0] != e1[0] * e2[2] ||
                e1[0] * e2[1] != e1[1] * e2[0])
                break;
        }
        if (t == ntris) {
            fail(&c, "fit radius %g (scale %g): every triangle has zero area in Q16", opt->fit_radius,
                 out->fit_scale);
            goto done;
        }
    }
    out->mesh.positions = out->positions;
    out->mesh.normals = out->normals;
    out->mesh.indices = out->indices;
    out->mesh.vertex_count = nverts;
    out->mesh.triangle_count = ntris;
    {
        uint32_t bad;
        if (ql_mesh_validate(&out->mesh, &bad) != QL_MESH_OK) { fail(&c, "internal: mesh does not validate"); goto done; }
    }
    rc = 0;
done:
    free(line);
    free(pos.data);
    free(nrm.data);
    free(tris.data);
    free(facev.data);
    free(tline.data);
    free(map);
    free(vkey);
    free(nkey);
    free(acc);
    if (rc)
        ql_obj_free(out);
    return rc;
}

int ql_obj_load(const char *path, const ql_obj_options *opt, ql_obj *out, char *err, size_t errlen)
{
    FILE *f;
    char *buf = NULL;
    size_t n = 0, cap = 0;
    int rc;
    if (out)
        memset(out, 0, sizeof *out);
    char msg[160];
    if (!path) {
        ql_path_msg(err, errlen, "<obj>", ": no file name");
        return -1;
    }
    f = fopen(path, "rb");
    if (!f) {
        snprintf(msg, sizeof msg, ": cannot open: %s", strerror(errno));
        ql_path_msg(err, errlen, path, msg);
        return -1;
    }
    for (;;) {
        size_t got;
        if (n == cap) {
            size_t nc = cap ? cap * 2 : 65536;
            char *nb = realloc(buf, nc);
            if (!nb) {
                free(buf);
                fclose(f);
                ql_path_msg(err, errlen, path, ": out of memory");
                return -1;
            }
            buf = nb;
            cap = nc;
        }
        errno = 0;
        got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        /* e.g. a directory: "Is a directory" */
        snprintf(msg, sizeof msg, ": read error: %s", errno ? strerror(errno) : "I/O error");
        free(buf);
        fclose(f);
        ql_path_msg(err, errlen, path, msg);
        return -1;
    }
    fclose(f);
    rc = ql_obj_parse(buf ? buf : "", n, path, opt, out, err, errlen);
    free(buf);
    return rc;
}
