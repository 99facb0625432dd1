/*
 * tools/teapot_gen.c - tessellate the Utah teapot (tools/teapot_patches.h)
 * into a const qlight mesh, at build time.
 *
 *   teapot_gen LEVEL OUT.c OUT.h       (LEVEL 2..64; at 1 the half-tubes of
 *                                       handle and spout collapse to chords)
 *
 * Each of the 32 bicubic patches is evaluated on a LEVEL x LEVEL grid of
 * quads (two triangles each).  Output coordinates: y up (data z), the data
 * y axis becomes -z, centred on the height (y = data z - 1.575), original
 * size: height 3.15, spout towards +x, handle towards -x.
 *
 * - Welding: grid points closer than 1e-7 are one vertex, so patch seams
 *   share vertices (rim/body/bottom, the knob/lid, the patches of handle
 *   and spout) and the collapsed rows at the lid's top and the bottom's
 *   centre become single pole vertices; triangles that collapse there are
 *   dropped.  Points at one position whose surfaces meet at a crease
 *   (normals more than 60 degrees apart: only where the handle's end
 *   touches the body) stay separate vertices.
 * - Normals: the analytic patch normal dPu x dPv, normalised; at a
 *   degenerate point (zero derivative, the poles) it is taken a small step
 *   inside the patch; welded points average their unit normals.
 * - Orientation: patches that share an edge are made consistent (each
 *   shared edge traversed in opposite directions), then each connected part
 *   is turned so that its normals point away from the control points'
 *   centres (outward), and triangles are wound counter-clockwise seen from
 *   the side the normal points to.
 * The counts go to OUT.h (QL_TEAPOT_VERTICES, QL_TEAPOT_TRIANGLES,
 * QL_TEAPOT_LEVEL).  The mesh is open only at the data set's own
 * boundaries: the rim's inner lip, the lid's edge, both ends of the handle
 * and of the spout (tests/test_mesh.c checks 16 LEVEL open edges).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "teapot_patches.h"

typedef struct { double x, y, z; } v3;

static v3 add(v3 a, v3 b) { v3 r = { a.x + b.x, a.y + b.y, a.z + b.z }; return r; }
static v3 sub(v3 a, v3 b) { v3 r = { a.x - b.x, a.y - b.y, a.z - b.z }; return r; }
static v3 mul(v3 a, double s) { v3 r = { a.x * s, a.y * s, a.z * s }; return r; }
static double dot(v3 a, v3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static v3 cross(v3 a, v3 b)
{
    v3 r = { a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x };
    return r;
}
static double len(v3 a) { return sqrt(dot(a, a)); }
static v3 unit(v3 a) { double l = len(a); return l > 0 ? mul(a, 1 / l) : a; }

static void bern(double t, double b[4], double d[4])
{
    double s = 1 - t;
    b[0] = s * s * s; b[1] = 3 * t * s * s; b[2] = 3 * t * t * s; b[3] = t * t * t;
    d[0] = -3 * s * s; d[1] = 3 * s * s - 6 * t * s; d[2] = 6 * t * s - 3 * t * t; d[3] = 3 * t * t;
}

static v3 ctrl(int p, int r, int c)
{
    const double *q = teapot_point[teapot_patch[p][4 * r + c]];
    v3 v = { q[0], q[2] - 1.575, -q[1] };   /* z up -> y up, centred on the height */
    return v;
}

/* Position and derivatives of patch p at (u, v): u along rows, v along columns. */
static void eval(int p, double u, double v, v3 *pos, v3 *du, v3 *dv)
{
    double bu[4], du_[4], bv[4], dv_[4];
    v3 P = { 0, 0, 0 }, U = { 0, 0, 0 }, V = { 0, 0, 0 };
    int r, c;
    bern(u, bu, du_);
    bern(v, bv, dv_);
    for (r = 0; r < 4; r++)
        for (c = 0; c < 4; c++) {
            v3 q = ctrl(p, r, c);
            P = add(P, mul(q, bu[r] * bv[c]));
            U = add(U, mul(q, du_[r] * bv[c]));
            V = add(V, mul(q, bu[r] * dv_[c]));
        }
    *pos = P; *du = U; *dv = V;
}

static v3 normal_at(int p, double u, double v)
{
    v3 P, U, V, n;
    eval(p, u, v, &P, &U, &V);
    n = cross(U, V);
    if (len(n) < 1e-9) {
        /* degenerate (a collapsed row): step into the patch */
        double eu = u < 0.5 ? 1e-4 : -1e-4, ev = v < 0.5 ? 1e-4 : -1e-4;
        eval(p, u + eu, v + ev, &P, &U, &V);
        n = cross(U, V);
    }
    return unit(n);
}

typedef struct { v3 p, n; int patch; } gpt;

int main(int argc, char **argv)
{
    int level = argc > 1 ? atoi(argv[1]) : 0;
    int g, np, p, i, j, k, nv = 0, nt = 0;
    gpt *pts;
    int *vid, *tri, *tpatch, *flip, *comp;
    v3 *vp, *vn;
    FILE *fc, *fh;
    if (argc != 4 || level < 2 || level > 64) {
        fprintf(stderr, "usage: teapot_gen LEVEL(2..64) OUT.c OUT.h\n");
        return 2;
    }
    g = level + 1;
    np = TEAPOT_PATCH_COUNT * g * g;
    pts = calloc((size_t)np, sizeof *pts);
    vid = calloc((size_t)np, sizeof *vid);
    vp = calloc((size_t)np, sizeof *vp);
    vn = calloc((size_t)np, sizeof *vn);
    tri = calloc((size_t)TEAPOT_PATCH_COUNT * level * level * 2 * 3, sizeof *tri);
    tpatch = calloc((size_t)TEAPOT_PATCH_COUNT * level * level * 2, sizeof *tpatch);
    flip = calloc(TEAPOT_PATCH_COUNT, sizeof *flip);
    comp = calloc(TEAPOT_PATCH_COUNT, sizeof *comp);
    if (!pts || !vid || !vp || !vn || !tri || !tpatch || !flip || !comp) {
        fprintf(stderr, "teapot_gen: out of memory\n");
        return 1;
    }
    for (p = 0; p < TEAPOT_PATCH_COUNT; p++)
        for (i = 0; i < g; i++)
            for (j = 0; j < g; j++) {
                gpt *q = &pts[(p * g + i) * g + j];
                v3 U, V;
                eval(p, (double)i / level, (double)j / level, &q->p, &U, &V);
                q->n = normal_at(p, (double)i / level, (double)j / level);
                q->patch = p;
            }

    /* Orientation of patches: first make neighbours consistent.  Patches
     * p and q are neighbours when a grid edge of p coincides with one of q;
     * consistent when they run in opposite directions (after flips). */
    for (p = 0; p < TEAPOT_PATCH_COUNT; p++)
        comp[p] = -1;
    {
        int ncomp = 0, stack[TEAPOT_PATCH_COUNT], sp;
        for (p = 0; p < TEAPOT_PATCH_COUNT; p++) {
            if (comp[p] >= 0) continue;
            comp[p] = ncomp;
            flip[p] = 0;
            sp = 0;
            stack[sp++] = p;
            while (sp) {
                int a = stack[--sp], b;
                for (b = 0; b < TEAPOT_PATCH_COUNT; b++) {
                    /* boundary edges of a: the 4 sides, in the grid's own direction */
                    int side, found = 0, rel = 0;
                    if (b == a) continue;
                    for (side = 0; side < 4 && !found; side++) {
                        int s;
                        for (s = 0; s < level && !found; s++) {
                            /* edge (i0,j0)->(i1,j1) of a, oriented as the quad loop a,b,c,d */
                            int i0, j0, i1, j1, sb, tb;
                            v3 A, B;
                            switch (side) {
                            case 0: i0 = s; j0 = 0; i1 = s + 1; j1 = 0; break;           /* j = 0, i up */
                            case 1: i0 = level; j0 = s; i1 = level; j1 = s + 1; break;   /* i = L, j up */
                            case 2: i0 = s + 1; j0 = level; i1 = s; j1 = level; break;   /* j = L, i down */
                            default: i0 = 0; j0 = s + 1; i1 = 0; j1 = s; break;          /* i = 0, j down */
                            }
                            A = pts[(a * g + i0) * g + j0].p;
                            B = pts[(a * g + i1) * g + j1].p;
                            if (len(sub(A, B)) < 1e-7) continue;
                            for (sb = 0; sb < 4 && !found; sb++)
                                for (tb = 0; tb < level && !found; tb++) {
                                    int k0, l0, k1, l1;
                                    v3 C, D;
                                    switch (sb) {
                                    case 0: k0 = tb; l0 = 0; k1 = tb + 1; l1 = 0; break;
                                    case 1: k0 = level; l0 = tb; k1 = level; l1 = tb + 1; break;
                                    case 2: k0 = tb + 1; l0 = level; k1 = tb; l1 = level; break;
                                    default: k0 = 0; l0 = tb + 1; k1 = 0; l1 = tb; break;
                                    }
                                    C = pts[(b * g + k0) * g + l0].p;
                                    D = pts[(b * g + k1) * g + l1].p;
                                    if (len(sub(A, C)) < 1e-7 && len(sub(B, D)) < 1e-7) { found = 1; rel = 1; }
                                    else if (len(sub(A, D)) < 1e-7 && len(sub(B, C)) < 1e-7) { found = 1; rel = 0; }
                                }
                        }
                    }
                    if (!found) continue;
                    /* same direction => b must be flipped relative to a */
                    if (comp[b] < 0) {
                        comp[b] = ncomp;
                        flip[b] = flip[a] ^ rel;
                        stack[sp++] = b;
                    } else if (flip[b] != (flip[a] ^ rel)) {
                        fprintf(stderr, "teapot_gen: patches %d and %d cannot be oriented consistently\n", a, b);
                        return 1;
                    }
                }
            }
            ncomp++;
        }
        /* Outward: per component, the normals should point away from each
         * patch's control-point centre (area-weighted vote). */
        for (k = 0; k < ncomp; k++) {
            double vote = 0;
            for (p = 0; p < TEAPOT_PATCH_COUNT; p++) {
                v3 m = { 0, 0, 0 };
                int r, c;
                if (comp[p] != k) continue;
                for (r = 0; r < 4; r++)
                    for (c = 0; c < 4; c++)
                        m = add(m, mul(ctrl(p, r, c), 1.0 / 16));
                for (i = 0; i < level; i++)
                    for (j = 0; j < level; j++) {
                        v3 P, U, V;
                        eval(p, (i + 0.5) / level, (j + 0.5) / level, &P, &U, &V);
                        vote += (flip[p] ? -1 : 1) * dot(cross(U, V), sub(P, m)) / (level * level);
                    }
            }
            if (vote < 0)
                for (p = 0; p < TEAPOT_PATCH_COUNT; p++)
                    if (comp[p] == k) flip[p] ^= 1;
        }
    }
    for (k = 0; k < np; k++)
        if (flip[pts[k].patch]) pts[k].n = mul(pts[k].n, -1);

    /* Weld: same position and normals within 60 degrees. */
    for (k = 0; k < np; k++) {
        int found = -1;
        for (i = 0; i < nv && found < 0; i++)
            if (len(sub(pts[k].p, vp[i])) < 1e-7 && dot(unit(vn[i]), pts[k].n) > 0.5)
                found = i;
        if (found < 0) {
            found = nv++;
            vp[found] = pts[k].p;
            vn[found].x = vn[found].y = vn[found].z = 0;
        }
        vn[found] = add(vn[found], pts[k].n);
        vid[k] = found;
    }
    if (nv > 65536) {
        fprintf(stderr, "teapot_gen: %d vertices exceed 16-bit indices; use a lower level\n", nv);
        return 1;
    }
    /* Triangles: quad (i,j) (i+1,j) (i+1,j+1) (i,j+1) follows dPu x dPv. */
    for (p = 0; p < TEAPOT_PATCH_COUNT; p++)
        for (i = 0; i < level; i++)
            for (j = 0; j < level; j++) {
                int a = vid[(p * g + i) * g + j], b = vid[(p * g + i + 1) * g + j];
                int c = vid[(p * g + i + 1) * g + j + 1], d = vid[(p * g + i) * g + j + 1];
                int t[2][3] = { { a, b, c }, { a, c, d } };
                int m;
                for (m = 0; m < 2; m++) {
                    int x = t[m][0], y = t[m][1], z = t[m][2];
                    v3 gn;
                    if (x == y || y == z || x == z) continue;       /* collapsed at a pole */
                    if (flip[p]) { int s = y; y = z; z = s; }
                    gn = cross(sub(vp[y], vp[x]), sub(vp[z], vp[x]));
                    if (len(gn) < 1e-12) continue;                  /* zero area */
                    tri[3 * nt] = x; tri[3 * nt + 1] = y; tri[3 * nt + 2] = z;
                    tpatch[nt++] = p;
                }
            }

    fc = fopen(argv[2], "w");
    fh = fopen(argv[3], "w");
    if (!fc || !fh) {
        fprintf(stderr, "teapot_gen: cannot write %s / %s\n", argv[2], argv[3]);
        return 1;
    }
    fprintf(fh, "/* Generated by tools/teapot_gen.c (level %d): do not edit, do not commit. */\n"
                "#ifndef QL_TEAPOT_H\n#define QL_TEAPOT_H\n#include <qlight/mesh.h>\n"
                "#define QL_TEAPOT_LEVEL %d\n#define QL_TEAPOT_VERTICES %du\n#define QL_TEAPOT_TRIANGLES %du\n"
                ""
                "/* The Utah teapot: y up, centred on its height (y in [-1.575, 1.575]), spout +x. */\n"
                "extern const ql_mesh ql_teapot;\n#endif\n",
            level, level, nv, nt);
    fprintf(fc, "/* Generated by tools/teapot_gen.c (level %d): do not edit, do not commit. */\n"
                "#include \"teapot.h\"\n\n", level);
    fprintf(fc, "static const ql_vec3 ql_teapot_positions[%d] = {\n", nv);
    for (i = 0; i < nv; i++)
        fprintf(fc, "    { %ld, %ld, %ld },\n", lround(vp[i].x * 65536), lround(vp[i].y * 65536),
                lround(vp[i].z * 65536));
    fprintf(fc, "};\n\nstatic const ql_vec3 ql_teapot_normals[%d] = {\n", nv);
    for (i = 0; i < nv; i++) {
        v3 n = unit(vn[i]);
        fprintf(fc, "    { %ld, %ld, %ld },\n", lround(n.x * 65536), lround(n.y * 65536), lround(n.z * 65536));
    }
    fprintf(fc, "};\n\nstatic const ql_index ql_teapot_indices[%d] = {\n", 3 * nt);
    for (i = 0; i < nt; i++)
        fprintf(fc, "    %d, %d, %d,\n", tri[3 * i], tri[3 * i + 1], tri[3 * i + 2]);
    fprintf(fc, "};\n\nconst ql_mesh ql_teapot = {\n    ql_teapot_positions, ql_teapot_normals, ql_teapot_indices,\n"
                "    %du, %du\n};\n", nv, nt);
    fclose(fc);
    fclose(fh);
    fprintf(stderr, "teapot_gen: level %d: %d vertices, %d triangles\n", level, nv, nt);
    free(pts); free(vid); free(vp); free(vn); free(tri); free(tpatch); free(flip); free(comp);
    return 0;
}
