/*
 * tests/test_mesh.c - mesh validation, bounds, the generators and the
 * generated teapot.
 *
 * A mesh is "closed with consistent winding" when, after welding vertices
 * at equal positions, every directed edge a->b occurs exactly once and its
 * reverse b->a exactly once (so every edge has two triangles that traverse
 * it in opposite directions).  "Outward": each non-degenerate triangle's
 * geometric normal (cross product, in double) points the same way as its
 * vertex normals.  Normals are unit within 2 LSB.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qtest.h"
#include <qlight/qlight.h>
#include <qlight/mesh.h>
#ifdef QL_TEST_TEAPOT
#include "teapot.h"
#endif

/* Weld by exact position: map each vertex to the first vertex at its position. */
static uint32_t *weld_map(const ql_mesh *m)
{
    uint32_t *map = malloc(sizeof *map * (m->vertex_count ? m->vertex_count : 1));
    uint32_t i, j;
    for (i = 0; i < m->vertex_count; i++) {
        map[i] = i;
        for (j = 0; j < i; j++)
            if (memcmp(&m->positions[i], &m->positions[j], sizeof(ql_vec3)) == 0) {
                map[i] = map[j];
                break;
            }
    }
    return map;
}

typedef struct { uint32_t a, b; } edge;
static int edge_cmp(const void *x, const void *y)
{
    const edge *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    if (p->b != q->b) return p->b < q->b ? -1 : 1;
    return 0;
}

/* Counts: directed edges appearing more than once, edges without a reverse. */
static void edge_stats(const ql_mesh *m, uint32_t *dup, uint32_t *open, uint32_t *degenerate)
{
    uint32_t *map = weld_map(m);
    edge *e = malloc(sizeof *e * 3 * (m->triangle_count ? m->triangle_count : 1));
    uint32_t n = 0, t, i;
    *dup = *open = *degenerate = 0;
    for (t = 0; t < m->triangle_count; t++) {
        uint32_t v[3];
        for (i = 0; i < 3; i++) v[i] = map[m->indices[3 * t + i]];
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) { (*degenerate)++; continue; }
        for (i = 0; i < 3; i++) { e[n].a = v[i]; e[n].b = v[(i + 1) % 3]; n++; }
    }
    qsort(e, n, sizeof *e, edge_cmp);
    for (i = 0; i < n; i++) {
        edge r = { e[i].b, e[i].a };
        if (i + 1 < n && edge_cmp(&e[i], &e[i + 1]) == 0) (*dup)++;
        if (!bsearch(&r, e, n, sizeof *e, edge_cmp)) (*open)++;
    }
    free(e);
    free(map);
}

static double fx(ql_fix v) { return v / 65536.0; }

/* Worst |normal| - 1 in LSB, and triangles whose winding disagrees with the normals. */
static void normal_stats(const ql_mesh *m, double *worst_len, uint32_t *inward)
{
    uint32_t v, t;
    *worst_len = 0;
    *inward = 0;
    for (v = 0; v < m->vertex_count; v++) {
        const ql_vec3 *n = &m->normals[v];
        double l = sqrt((double)n->x * n->x + (double)n->y * n->y + (double)n->z * n->z);
        if (fabs(l - 65536) > *worst_len) *worst_len = fabs(l - 65536);
    }
    for (t = 0; t < m->triangle_count; t++) {
        const ql_index *ix = m->indices + 3 * t;
        const ql_vec3 *p0 = &m->positions[ix[0]], *p1 = &m->positions[ix[1]], *p2 = &m->positions[ix[2]];
        double e1[3] = { fx(p1->x) - fx(p0->x), fx(p1->y) - fx(p0->y), fx(p1->z) - fx(p0->z) };
        double e2[3] = { fx(p2->x) - fx(p0->x), fx(p2->y) - fx(p0->y), fx(p2->z) - fx(p0->z) };
        double c[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0] };
        double s = 0, cl = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        int i;
        if (cl < 1e-12) continue;
        for (i = 0; i < 3; i++) {
            const ql_vec3 *n = &m->normals[ix[i]];
            s += (c[0] * fx(n->x) + c[1] * fx(n->y) + c[2] * fx(n->z)) / cl;
        }
        if (s <= 0) (*inward)++;
    }
}

static void check_closed(const char *name, const ql_mesh *m)
{
    uint32_t dup, open, degen, inward, bad;
    double wl;
    edge_stats(m, &dup, &open, &degen);
    normal_stats(m, &wl, &inward);
    QT_CHECK(ql_mesh_validate(m, &bad) == QL_MESH_OK, "%s: validate", name);
    QT_CHECK(dup == 0 && open == 0 && degen == 0, "%s: %u duplicated edges, %u open edges, %u degenerate",
             name, dup, open, degen);
    QT_CHECK(inward == 0, "%s: %u triangles wound against their normals", name, inward);
    QT_CHECK(wl <= 2.0, "%s: normal length off by %.2f LSB", name, wl);
    printf("  %s: %u vertices, %u triangles, closed, normals |n|-1 <= %.2f LSB\n", name,
           m->vertex_count, m->triangle_count, wl);
}

static void test_generators(void)
{
    static ql_vec3 pos[QL_SPHERE_VERTICES(128, 64)], nrm[QL_SPHERE_VERTICES(128, 64)];
    static ql_index idx[3 * QL_SPHERE_TRIANGLES(128, 64)];
    ql_mesh m;
    unsigned sizes[][2] = { { 3, 2 }, { 8, 4 }, { 64, 32 }, { 128, 64 } };
    size_t k;
    qt_case("generators: sphere, torus, cube closed, consistently wound, unit normals");
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        char name[64];
        snprintf(name, sizeof name, "sphere %ux%u", sizes[k][0], sizes[k][1]);
        if (QT_CHECK(ql_mesh_sphere(&m, pos, nrm, idx, QL_SPHERE_VERTICES(128, 64), QL_SPHERE_TRIANGLES(128, 64),
                                    sizes[k][0], sizes[k][1], QL_FIX_ONE) == 0, "%s", name)) {
            check_closed(name, &m);
            if (sizes[k][0] == 64) {
                /* every vertex on the unit sphere */
                double worst = 0;
                uint32_t v;
                for (v = 0; v < m.vertex_count; v++) {
                    double l = sqrt(pow(fx(pos[v].x), 2) + pow(fx(pos[v].y), 2) + pow(fx(pos[v].z), 2));
                    if (fabs(l - 1) * 65536 > worst) worst = fabs(l - 1) * 65536;
                }
                QT_CHECK(worst <= 2.0, "sphere radius error %.2f LSB", worst);
                printf("  sphere 64x32: worst |p| - 1 = %.2f LSB\n", worst);
            }
        }
    }
    QT_CHECK(ql_mesh_torus(&m, pos, nrm, idx, QL_SPHERE_VERTICES(128, 64), QL_SPHERE_TRIANGLES(128, 64),
                           48, 24, QL_FIX_ONE, QL_FIX_RATIO(2, 5)) == 0, "torus");
    check_closed("torus 48x24", &m);
    QT_CHECK(ql_mesh_cube(&m, pos, nrm, idx, 24, 12, QL_FIX_ONE) == 0, "cube");
    check_closed("cube", &m);
    /* parameter and capacity errors write nothing */
    QT_CHECK(ql_mesh_sphere(&m, pos, nrm, idx, 10, 10, 64, 32, QL_FIX_ONE) == -1, "sphere: small buffer");
    QT_CHECK(ql_mesh_sphere(&m, pos, nrm, idx, 100000, 100000, 2, 32, QL_FIX_ONE) == -1, "sphere: 2 slices");
    QT_CHECK(ql_mesh_sphere(&m, pos, nrm, idx, 100000, 100000, 64, 32, 0) == -1, "sphere: radius 0");
    QT_CHECK(ql_mesh_sphere(&m, pos, nrm, idx, 0xFFFFFFFFu, 0xFFFFFFFFu, 1024, 1024, QL_FIX_ONE) == -1,
             "sphere: more vertices than 16-bit indices reach");
    QT_CHECK(ql_mesh_torus(&m, pos, nrm, idx, 100000, 100000, 8, 8, QL_FIX_ONE, QL_FIX_ONE) == -1, "torus: minor >= major");
    QT_CHECK(ql_mesh_cube(&m, pos, nrm, idx, 23, 12, QL_FIX_ONE) == -1, "cube: small buffer");
    qt_end();
}

static void test_validate_bounds(void)
{
    ql_vec3 p[4] = { { 0, 0, 0 }, { 65536, 0, 0 }, { 0, 65536, 0 }, { -65536, -131072, 3 * 65536 } };
    ql_index ix[6] = { 0, 1, 2, 0, 2, 3 };
    ql_mesh m = { p, NULL, ix, 4, 2 };
    uint32_t bad;
    ql_vec3 c;
    ql_fix r;
    unsigned i;
    qt_case("validate: bad indices, counts and NULLs rejected; bounds enclose every vertex");
    QT_CHECK(ql_mesh_validate(&m, &bad) == QL_MESH_OK, "good mesh");
    ix[5] = 4;
    QT_CHECK(ql_mesh_validate(&m, &bad) == QL_MESH_ERR_INDEX && bad == 1, "index == count: triangle %u", bad);
    ix[5] = 0xFFFF;
    QT_CHECK(ql_mesh_validate(&m, &bad) == QL_MESH_ERR_INDEX && bad == 1, "index 65535");
    ix[5] = 3;
    m.vertex_count = 65537;
    QT_CHECK(ql_mesh_validate(&m, &bad) == QL_MESH_ERR_COUNT, "65537 vertices");
    m.vertex_count = 4;
    m.triangle_count = 0x01000000u;
    QT_CHECK(ql_mesh_validate(&m, &bad) == QL_MESH_ERR_COUNT, "2^24 triangles");
    m.triangle_count = 2;
    m.indices = NULL;
    QT_CHECK(ql_mesh_validate(&m, &bad) == QL_MESH_ERR_NULL, "NULL indices");
    QT_CHECK(ql_mesh_validate(NULL, &bad) == QL_MESH_ERR_NULL, "NULL mesh");
    m.indices = ix;
    QT_CHECK(ql_mesh_bounds(&m, &c, &r) == 0, "bounds");
    for (i = 0; i < 4; i++) {
        double d = sqrt(pow(fx(p[i].x) - fx(c.x), 2) + pow(fx(p[i].y) - fx(c.y), 2) + pow(fx(p[i].z) - fx(c.z), 2));
        QT_CHECK(d <= fx(r), "vertex %u at %.6f outside radius %.6f", i, d, fx(r));
        QT_CHECK(fx(r) - d < 1e-3 || i != 3, "radius tight");
    }
    {
        ql_vec3 w[2] = { { INT32_MIN, INT32_MIN, 0 }, { INT32_MAX, INT32_MAX, 0 } };
        ql_mesh mw = { w, NULL, ix, 2, 0 };
        QT_CHECK(ql_mesh_bounds(&mw, &c, &r) == 0 && r == QL_FIX_MAX, "huge extents: radius saturates");
        mw.vertex_count = 0;
        QT_CHECK(ql_mesh_bounds(&mw, &c, &r) == -1 && r == 0, "no vertices");
    }
    qt_end();
}

#ifdef QL_TEST_TEAPOT
static void test_teapot(void)
{
    const ql_mesh *m = &ql_teapot;
    uint32_t dup, open, degen, inward, bad;
    double wl;
    qt_case("teapot: valid, welded, no degenerate triangles, consistent winding, outward, open only at the data set's boundaries");
    QT_CHECK(ql_mesh_validate(m, &bad) == QL_MESH_OK, "validate (bad triangle %u)", bad);
    {
        /* Welded: two vertices may share a position only at a crease
         * (normals more than 60 degrees apart: where the handle's end
         * touches the body). */
        uint32_t v, w, dups = 0, creases = 0, outward_bad = 0, side = 0;
        for (v = 0; v < m->vertex_count; v++) {
            const ql_vec3 *a = &m->positions[v], *na = &m->normals[v];
            for (w = v + 1; w < m->vertex_count; w++)
                if (memcmp(a, &m->positions[w], sizeof *a) == 0) {
                    const ql_vec3 *nb = &m->normals[w];
                    double d = (fx(na->x) * fx(nb->x) + fx(na->y) * fx(nb->y) + fx(na->z) * fx(nb->z));
                    if (d > 0.5) dups++; else creases++;
                }
            /* The body's sides (|z| > 1: away from handle and spout, which
             * lie within |z| < 0.7; radius > 1.45 and -1.3 < y < 0.7: below
             * the rim's lip, above the bottom) must have outward radial normals. */
            if (fabs(fx(a->z)) > 1.0 && fx(a->x) * fx(a->x) + fx(a->z) * fx(a->z) > 1.45 * 1.45 &&
                fx(a->y) > -1.3 && fx(a->y) < 0.7) {
                side++;
                outward_bad += fx(na->x) * fx(a->x) + fx(na->z) * fx(a->z) <= 0;
            }
        }
        QT_CHECK(dups == 0, "%u vertex pairs share position and normal (not welded)", dups);
        QT_CHECK(creases <= 2, "%u crease splits (want only the handle's end)", creases);
        QT_CHECK(side > 100 && outward_bad == 0, "%u of %u body-side vertices have inward normals", outward_bad, side);
        printf("  teapot: %u crease split(s), %u body-side vertices all outward\n", creases, side);
    }
    edge_stats(m, &dup, &open, &degen);
    normal_stats(m, &wl, &inward);
    QT_CHECK(dup == 0, "%u directed edges used twice (inconsistent winding)", dup);
    QT_CHECK(degen == 0, "%u degenerate triangles", degen);
    QT_CHECK(inward == 0, "%u triangles wound against their normals", inward);
    QT_CHECK(wl <= 2.0, "normal length off by %.2f LSB", wl);
    /* The 32-patch teapot is open only where the data set is: the rim's
     * inner lip and the lid's edge (4 L edges each, L = level), and the two
     * ends of the handle and of the spout (2 L each): 16 L in all.  Every
     * other edge (the body with its bottom, the lid with its knob, the
     * seams of handle and spout) is shared by exactly two triangles. */
    printf("  teapot: %u vertices, %u triangles, %u open (boundary) edges, |n|-1 <= %.2f LSB\n",
           m->vertex_count, m->triangle_count, open, wl);
    QT_CHECK(open == 16u * QL_TEAPOT_LEVEL, "open edges %u, want 16 * level = %u", open,
             16u * QL_TEAPOT_LEVEL);
    qt_end();
}
#endif

int main(void)
{
    test_generators();
    test_validate_bounds();
#ifdef QL_TEST_TEAPOT
    test_teapot();
#endif
    return qt_summary();
}
