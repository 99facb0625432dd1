/*
 * tests/test_obj.c - the host OBJ reader (ports/host/obj.c) and obj2c.
 *
 * Good files: every face form (v, v/vt, v//vn, v/vt/vn), quads and
 * polygons (fan triangulation), negative indices, CRLF, comments (also at
 * line ends), o/g/s/usemtl/mtllib/vt ignored, missing normals computed from
 * the faces (area-weighted), given normals normalised, (v, vn) pairs kept
 * apart, a fitted load.  Expected meshes are written out by hand here.
 * Bad files: each error message names the file and the line and the problem.
 * obj2c: its output compiles (checked by the build) and matches the reader.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "qtest.h"
#include <qlight/qlight.h>
#include <qlight/mesh.h>
#include "obj.h"

static int parse(const char *text, const char *name, const ql_obj_options *o, ql_obj *obj, char *err)
{
    return ql_obj_parse(text, strlen(text), name, o, obj, err, 256);
}

static int vec_eq(ql_vec3 a, double x, double y, double z, int tol)
{
    return abs(a.x - (int)lround(x * 65536)) <= tol && abs(a.y - (int)lround(y * 65536)) <= tol &&
           abs(a.z - (int)lround(z * 65536)) <= tol;
}

/* The triangle list as position triples (by value), to compare independent of vertex order. */
static void tri_pos(const ql_obj *o, uint32_t t, ql_vec3 p[3])
{
    int k;
    for (k = 0; k < 3; k++) p[k] = o->positions[o->indices[3 * t + k]];
}

static void test_good(void)
{
    char err[256];
    ql_obj o;
    qt_case("obj: face forms, polygons, negative indices, CRLF, comments, ignored statements");
    {
        /* a unit square as one quad (v//vn) plus a triangle (v/vt/vn), CRLF, comments */
        const char *t =
            "# a comment\r\n"
            "mtllib x.mtl\r\n"
            "o thing\r\ng group\r\ns 1\r\nusemtl red\r\n"
            "v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0   # trailing comment\r\n"
            "vt 0 0\r\nvt 1 0\r\nvt 1 1\r\n"
            "vn 0 0 2\r\n"
            "f 1//1 2//1 3//1 4//1\r\n"
            "v 0 0 1\r\n"
            "f -5/1/1 -3/2/-1 -1/3/1\r\n"
            "\r\n";
        if (QT_CHECK(parse(t, "sq.obj", NULL, &o, err) == 0, "parse: %s", err)) {
            ql_vec3 p[3];
            QT_CHECK(o.mesh.triangle_count == 3 && o.file_faces == 2, "3 triangles from a quad and a triangle, got %u",
                     o.mesh.triangle_count);
            QT_CHECK(o.mesh.vertex_count == 5, "5 distinct (v, vn) pairs, got %u", o.mesh.vertex_count);
            tri_pos(&o, 0, p);
            QT_CHECK(vec_eq(p[0], 0, 0, 0, 0) && vec_eq(p[1], 1, 0, 0, 0) && vec_eq(p[2], 1, 1, 0, 0), "fan triangle 1");
            tri_pos(&o, 1, p);
            QT_CHECK(vec_eq(p[0], 0, 0, 0, 0) && vec_eq(p[1], 1, 1, 0, 0) && vec_eq(p[2], 0, 1, 0, 0), "fan triangle 2");
            tri_pos(&o, 2, p);
            /* -5 = v1, -3 = v3, -1 = v5 */
            QT_CHECK(vec_eq(p[0], 0, 0, 0, 0) && vec_eq(p[1], 1, 1, 0, 0) && vec_eq(p[2], 0, 0, 1, 0), "negative indices");
            QT_CHECK(vec_eq(o.normals[o.indices[0]], 0, 0, 1, 0), "given normal normalised");
            QT_CHECK(o.computed_normals == 0, "no computed normals");
            QT_CHECK(ql_mesh_validate(&o.mesh, NULL) == QL_MESH_OK, "valid");
            ql_obj_free(&o);
        }
    }
    {
        /* no normals at all: a tetrahedron; normals from the faces (area-weighted) */
        const char *t = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2/1 3/2 4/3\n";
        if (QT_CHECK(parse(t, "tet.obj", NULL, &o, err) == 0, "parse: %s", err)) {
            uint32_t v;
            double s3 = 1 / sqrt(3.0);
            QT_CHECK(o.mesh.vertex_count == 4 && o.mesh.triangle_count == 4 && o.computed_normals == 4,
                     "tetrahedron: %u vertices, %u triangles, %u computed normals", o.mesh.vertex_count,
                     o.mesh.triangle_count, o.computed_normals);
            for (v = 0; v < o.mesh.vertex_count; v++) {
                ql_vec3 p = o.positions[v], n = o.normals[v];
                /* origin: (-1,-1,-1)/sqrt3 (three unit-area... faces of area 1/2 each);
                 * (1,0,0): faces z=0 (0,0,-1), y=0 (0,-1,0) and the slanted (1,1,1):
                 * sum (1, 0, 0) */
                if (p.x == 0 && p.y == 0 && p.z == 0) QT_CHECK(vec_eq(n, -s3, -s3, -s3, 1), "origin normal");
                else if (p.x) QT_CHECK(vec_eq(n, 1, 0, 0, 1), "x normal %d %d %d", n.x, n.y, n.z);
                else if (p.y) QT_CHECK(vec_eq(n, 0, 1, 0, 1), "y normal");
                else QT_CHECK(vec_eq(n, 0, 0, 1, 1), "z normal");
            }
            ql_obj_free(&o);
        }
    }
    {
        /* a hexagon (polygon fan), degenerate corner dropped, w ignored, fit */
        const char *t = "v 100 0 0 1\nv 200 0 0\nv 200 100 0\nv 100 100 0\nv 100 100 0\nf 1 2 3 4 4\n";
        ql_obj_options opt = { 1.0 };
        if (QT_CHECK(parse(t, "hex.obj", &opt, &o, err) == 0, "parse: %s", err)) {
            uint32_t v;
            double worst = 0;
            QT_CHECK(o.mesh.triangle_count == 2 && o.dropped_triangles == 1, "2 triangles + 1 dropped: %u %u",
                     o.mesh.triangle_count, o.dropped_triangles);
            for (v = 0; v < o.mesh.vertex_count; v++) {
                double l = hypot(o.positions[v].x / 65536.0, o.positions[v].y / 65536.0);
                if (l > worst) worst = l;
            }
            QT_CHECK(fabs(worst - 1) < 1e-4, "fitted radius %f", worst);
            QT_CHECK(fabs(o.fit_scale - 1 / (50 * sqrt(2.0))) < 1e-12 && o.fit_center[0] == 150, "fit factor %g",
                     o.fit_scale);
            ql_obj_free(&o);
        }
    }
    {
        /* the same position with two normals stays two vertices; mixed forms */
        const char *t = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 -1\nvn 0 -1 0\n"
                        "f 1//1 3//1 2//1\nf 1//2 2//2 4//2\nf 1 4 3\n";
        if (QT_CHECK(parse(t, "mixed.obj", NULL, &o, err) == 0, "parse: %s", err)) {
            QT_CHECK(o.mesh.vertex_count == 9, "pairs (v, vn): %u (want 3 + 3 + 3)", o.mesh.vertex_count);
            QT_CHECK(o.computed_normals == 3, "computed for the face without normals: %u", o.computed_normals);
            ql_obj_free(&o);
        }
    }
    qt_end();
}

/* The largest distance of a mesh vertex from the origin, in units. */
static double mesh_radius(const ql_obj *o)
{
    uint32_t v;
    double worst = 0;
    for (v = 0; v < o->mesh.vertex_count; v++) {
        double l = sqrt((double)o->positions[v].x * o->positions[v].x + (double)o->positions[v].y * o->positions[v].y +
                        (double)o->positions[v].z * o->positions[v].z) / 65536.0;
        if (l > worst) worst = l;
    }
    return worst;
}

static void test_fit_extremes(void)
{
    char err[256];
    ql_obj o;
    ql_obj_options one = { 1.0 }, tiny = { 1e-300 };
    qt_case("obj: fit of huge and tiny coordinates, tiny fit radii, huge normals");
    /* underflow is a coordinate near zero, not an error; w and r g b colours may follow */
    if (QT_CHECK(parse("v 0 0 1e-310\nv 1 0 -1e-400 1\nv 0 1 0 0.5 0.25 1\nf 1 2 3\n", "under.obj", NULL, &o, err) == 0,
                 "underflow, w, colours: %s", err)) {
        QT_CHECK(o.positions[0].z == 0 && o.positions[1].z == 0, "near-zero z: %d %d", o.positions[0].z, o.positions[1].z);
        ql_obj_free(&o);
    }
    /* r2 of these overflows a double: the mesh must not collapse to the origin */
    if (QT_CHECK(parse("v 0 0 0\nv 2e154 0 0\nv 0 2e154 0\nf 1 2 3\n", "e154.obj", &one, &o, err) == 0, "%s", err)) {
        QT_CHECK(fabs(mesh_radius(&o) - 1) < 1e-4, "2e154: fitted radius %f", mesh_radius(&o));
        QT_CHECK(fabs(o.fit_scale * 1e154 * sqrt(2.0) - 1) < 1e-12 && o.fit_center[0] == 1e154, "2e154: scale %g centre %g",
                 o.fit_scale, o.fit_center[0]);
        ql_obj_free(&o);
    }
    if (QT_CHECK(parse("v -1.7e308 0 0\nv 1.7e308 0 0\nv 0 1.7e308 -1.7e308\nf 1 2 3\n", "e308.obj", &one, &o, err) == 0,
                 "%s", err)) {
        QT_CHECK(fabs(mesh_radius(&o) - 1) < 1e-4, "1.7e308: fitted radius %f", mesh_radius(&o));
        QT_CHECK(o.fit_scale > 0 && isfinite(o.fit_scale), "1.7e308: scale %g", o.fit_scale);
        ql_obj_free(&o);
    }
    if (QT_CHECK(parse("v 0 0 0\nv 1e-300 0 0\nv 0 1e-300 0\nf 1 2 3\n", "e-300.obj", &one, &o, err) == 0, "%s", err)) {
        QT_CHECK(fabs(mesh_radius(&o) - 1) < 1e-4, "1e-300: fitted radius %f", mesh_radius(&o));
        ql_obj_free(&o);
    }
    /* a radius too small for Q16, a scale that underflows: refused */
    QT_CHECK(parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "small.obj", &tiny, &o, err) == -1 &&
                 strstr(err, "small.obj: fit radius 1e-300 (scale 1.41421e-300): every triangle has zero area in Q16"),
             "fit 1e-300: %s", err);
    QT_CHECK(parse("v -1.7e308 0 0\nv 1.7e308 0 0\nv 0 1.7e308 0\nf 1 2 3\n", "zero.obj", &tiny, &o, err) == -1 &&
                 strstr(err, "zero.obj: fit radius 1e-300: scale 0 for coordinates up to 1.7e+308 is not usable"),
             "scale 0: %s", err);
    /* a given normal whose length overflows a double is still a direction */
    if (QT_CHECK(parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1e300 1e300 1e300\nf 1//1 2//1 3//1\n", "vn.obj", NULL, &o, err) == 0,
                 "%s", err)) {
        double s3 = 1 / sqrt(3.0);
        QT_CHECK(vec_eq(o.normals[0], s3, s3, s3, 1) && o.computed_normals == 0, "vn 1e300: normal %d %d %d (computed %u)",
                 o.normals[0].x, o.normals[0].y, o.normals[0].z, o.computed_normals);
        ql_obj_free(&o);
    }
    qt_end();
}

static void test_bad(void)
{
    static const struct { const char *text, *want; } cases[] = {
        { "v 0 0 0\nv 1 0 0\nf 1 2 3\n", "bad.obj:3: face index 3 out of range" },
        { "v 0 0 0\nv 1 0 0\nv 1 1 1\n\n# c\nf 1 2 0\n", "bad.obj:6: face index 0" },
        { "v 0 0 0\nv 1 0 0\nv 1 1 1\nf 1 2 -4\n", "bad.obj:4: face index -4 out of range" },
        { "v 0 0\n", "bad.obj:1: v needs 3 coordinates" },
        { "v 0 0 zz\n", "bad.obj:1: v: 'zz' is not a number" },
        { "v 0 0 0\r\nv 1 0 0\r\nv 1 1 1\r\nf 1 2\r\n", "bad.obj:4: face with 2 vertices" },
        { "v 0 0 0\nv 1 0 0\nv 1 1 1\nf 1/2/3/4 2 3\n", "bad.obj:4: bad face vertex '1/2/3/4'" },
        { "v 0 0 0\nv 1 0 0\nv 1 1 1\nf 1//1 2//1 3//1\n", "bad.obj:4: face normal index 1 out of range" },
        { "v 0 0 0\nfrobnicate 1\n", "bad.obj:2: unknown statement 'frobnicate'" },
        { "v 1e6 0 0\n", "bad.obj:1: v (1e+06, 0, 0) outside the Q16 range" },
        { "v 0 0 0\n", "bad.obj: no faces" },
        { "vn 0 0 1 1\n", "bad.obj:1: vn has more than 3 coordinates" },
        { "v 0 0 1e999\n", "bad.obj:1: v: number out of range" },
        { "v 0 0 -1e400\n", "bad.obj:1: v: number out of range" },
        { "v 0 0 0 garbage\n", "bad.obj:1: v: 'garbage' is not a number" },
        { "v 0 0 0\nv 1 0 0 1 x\n", "bad.obj:2: v: 'x' is not a number" },
        { "v 0 0 0 1 0.5 0.5 0.5 9\n", "bad.obj:1: v has more than 7 numbers" },
        /* indices beyond long: out of range, quoted as written (no -LONG_MIN) */
        { "v 0 0 0\nv 1 0 0\nv 1 1 1\nf 1 2 -9223372036854775808\n",
          "bad.obj:4: face index -9223372036854775808 out of range (3 defined so far)" },
        { "v 0 0 0\nv 1 0 0\nv 1 1 1\nf 1 2 -9223372036854775809\n",
          "bad.obj:4: face index -9223372036854775809 out of range" },
        { "v 0 0 0\nv 1 0 0\nv 1 1 1\nf 1 2 99999999999999999999\n",
          "bad.obj:4: face index 99999999999999999999 out of range" },
        { "v 0 0 0\nv 1 0 0\nv 1 1 1\nvn 0 0 1\nf 1//1 2//1 3//-99999999999999999999\n",
          "bad.obj:5: face normal index -99999999999999999999 out of range" },
        { "v 0 0 0\nv 1 0 0\nv 1 1 1\nvn 0 0 1\nf 1//1 2//1 3//-9223372036854775808\n",
          "bad.obj:5: face normal index -9223372036854775808 out of range (1 defined so far)" },
        { "v 0 0 0\nv 1 0 0\nv 1 1 1\nf 1/99999999999999999999 2 3\n",
          "bad.obj:4: face texture index 99999999999999999999 out of range" },
    };
    size_t i;
    char err[256];
    ql_obj o;
    qt_case("obj: bad files fail with FILE:LINE: problem");
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = parse(cases[i].text, "bad.obj", NULL, &o, err);
        QT_CHECK(rc == -1 && strncmp(err, cases[i].want, strlen(cases[i].want)) == 0,
                 "case %zu: got '%s', want '%s...'", i, rc ? err : "(success)", cases[i].want);
        QT_CHECK(o.mesh.vertex_count == 0 && o.positions == NULL, "case %zu: empty result", i);
    }
    QT_CHECK(ql_obj_load("/nonexistent/x.obj", NULL, &o, err, sizeof err) == -1 &&
             strncmp(err, "/nonexistent/x.obj: cannot open", 31) == 0, "missing file: %s", err);
    {
        /* a path longer than the message buffer: shortened from the front, the reason kept */
        char longp[600];
        const char *want = "/x.obj: cannot open: No such file or directory";
        memset(longp, 'd', sizeof longp);
        memcpy(longp, "/nonexistent/", 13);
        memcpy(longp + sizeof longp - 7, "/x.obj", 7);
        QT_CHECK(ql_obj_load(longp, NULL, &o, err, sizeof err) == -1 && strncmp(err, "...", 3) == 0 &&
                     strlen(err) == sizeof err - 1 && strcmp(err + strlen(err) - strlen(want), want) == 0,
                 "long path: %s", err);
        QT_CHECK(ql_obj_parse("v 0 0 0\n", 8, longp, NULL, &o, err, sizeof err) == -1 &&
                     strcmp(err + strlen(err) - strlen("/x.obj: no faces"), "/x.obj: no faces") == 0,
                 "long name: %s", err);
    }
    {
        /* 65537 distinct vertices: too many for 16-bit indices */
        size_t cap = 70000u * 40u, n = 0;
        char *t = malloc(cap);
        unsigned k;
        for (k = 0; k < 65539u; k++) n += (size_t)snprintf(t + n, cap - n, "v %u 0 0\n", k % 1000u);
        for (k = 0; k + 2 < 65539u; k += 3) n += (size_t)snprintf(t + n, cap - n, "f %u %u %u\n", k + 1, k + 2, k + 3);
        /* the face of line 65539 + 21846 brings vertex 65537 (the 21846th face) */
        QT_CHECK(ql_obj_parse(t, n, "big.obj", NULL, &o, err, sizeof err) == -1 &&
                     strcmp(err, "big.obj:87385: more than 65536 distinct vertices: too many for 16-bit indices") == 0,
                 "too many vertices: %s", err);
        free(t);
    }
    printf("  e.g. \"%s\"\n", err);
    qt_end();
}

static char dir[256];

/* dir/name */
static const char *in_dir(const char *name)
{
    static char buf[16][512];
    static int k;
    k = (k + 1) % 16;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

/* Write text to the test directory's file name; its path into path. */
static bool make_file(char *path, size_t n, const char *name, const char *text)
{
    FILE *f;
    snprintf(path, n, "%s", in_dir(name));
    f = fopen(path, "w");
    if (!QT_CHECK(f != NULL, "cannot write %s", path))
        return false;
    fputs(text, f);
    fclose(f);
    return true;
}

static void test_file_and_obj2c(const char *obj2c)
{
    char err[256], cmd[2048];
    char path[512];
    ql_obj o;
    qt_case("obj: load from a file (cube with quads, v/vt/vn) and obj2c");
    if (!make_file(path, sizeof path, "test_obj_cube.obj",
                   "# cube\nv -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                   "vt 0 0\nvn 0 0 -1\nvn 0 0 1\nvn -1 0 0\nvn 1 0 0\nvn 0 -1 0\nvn 0 1 0\n"
                   "f 1/1/1 4/1/1 3/1/1 2/1/1\nf 5/1/2 6/1/2 7/1/2 8/1/2\nf 1/1/3 5/1/3 8/1/3 4/1/3\n"
                   "f 2/1/4 3/1/4 7/1/4 6/1/4\nf 1/1/5 2/1/5 6/1/5 5/1/5\nf 4/1/6 8/1/6 7/1/6 3/1/6\n")) {
        qt_end();
        return;
    }
    if (QT_CHECK(ql_obj_load(path, NULL, &o, err, sizeof err) == 0, "%s", err)) {
        uint32_t t;
        int outward = 1;
        QT_CHECK(o.mesh.vertex_count == 24 && o.mesh.triangle_count == 12, "cube: %u vertices %u triangles",
                 o.mesh.vertex_count, o.mesh.triangle_count);
        for (t = 0; t < o.mesh.triangle_count; t++) {
            ql_vec3 a = o.positions[o.indices[3 * t]], b = o.positions[o.indices[3 * t + 1]], c = o.positions[o.indices[3 * t + 2]];
            ql_vec3 n = o.normals[o.indices[3 * t]];
            double e1[3] = { b.x - (double)a.x, b.y - (double)a.y, b.z - (double)a.z };
            double e2[3] = { c.x - (double)a.x, c.y - (double)a.y, c.z - (double)a.z };
            double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2], cz = e1[0] * e2[1] - e1[1] * e2[0];
            if (cx * n.x + cy * n.y + cz * n.z <= 0) outward = 0;
        }
        QT_CHECK(outward, "counter-clockwise faces agree with their normals");
        {
            /* obj2c's output, compiled and linked with a main that compares it with the reader */
            FILE *m = fopen(in_dir("test_obj_main.c"), "w");
            int rc;
            fprintf(m, "#include <stdio.h>\n#include <string.h>\n#include <qlight/mesh.h>\nextern const ql_mesh cube;\n"
                       "int main(int argc, char **argv) {\n  FILE *f = argc > 1 ? fopen(argv[1], \"rb\") : NULL;\n"
                       "  static ql_vec3 p[24], n[24]; static ql_index i[36];\n"
                       "  if (!f || fread(p, sizeof p, 1, f) != 1 || fread(n, sizeof n, 1, f) != 1 || fread(i, sizeof i, 1, f) != 1) return 3;\n"
                       "  fclose(f);\n  if (cube.vertex_count != 24 || cube.triangle_count != 12) return 4;\n"
                       "  return memcmp(p, cube.positions, sizeof p) || memcmp(n, cube.normals, sizeof n) || memcmp(i, cube.indices, sizeof i) ? 5 : 0;\n}\n");
            fclose(m);
            m = fopen(in_dir("test_obj_ref.bin"), "wb");
            fwrite(o.positions, sizeof(ql_vec3), 24, m);
            fwrite(o.normals, sizeof(ql_vec3), 24, m);
            fwrite(o.indices, sizeof(ql_index), 36, m);
            fclose(m);
            snprintf(cmd, sizeof cmd,
                     "%s -n cube -o %s %s && cc -std=c99 -Wall -Wextra -Werror -Iinclude %s %s -o %s && %s %s",
                     obj2c, in_dir("test_obj_cube.c"), path, in_dir("test_obj_cube.c"), in_dir("test_obj_main.c"),
                     in_dir("test_obj_run"), in_dir("test_obj_run"), in_dir("test_obj_ref.bin"));
            rc = system(cmd);
            QT_CHECK(rc == 0, "obj2c output compiles and equals the reader's mesh (rc %d): %s", rc, cmd);
            snprintf(cmd, sizeof cmd, "%s %s 2>%s", obj2c, in_dir("none.obj"), in_dir("test_obj_err.txt"));
            rc = system(cmd);
            {
                FILE *f = fopen(in_dir("test_obj_err.txt"), "r");
                err[0] = 0;
                if (f) { if (!fgets(err, sizeof err, f)) err[0] = 0; fclose(f); }
            }
            QT_CHECK(rc != 0 && strstr(err, in_dir("none.obj: cannot open")), "obj2c error: %s", err);
        }
        ql_obj_free(&o);
    }
    qt_end();
}

/* Run `cmd 2>FILE` through the shell: the exit status (-1 when it did not
 * exit), its stderr's first line in msg. */
static int run_cmd(const char *cmd, char *msg, size_t n)
{
    char full[4096];
    const char *ef = in_dir("test_obj_stderr.txt");
    FILE *f;
    int st;
    snprintf(full, sizeof full, "(%s) 2>%s", cmd, ef);
    st = system(full);
    msg[0] = 0;
    f = fopen(ef, "r");
    if (f) {
        if (!fgets(msg, (int)n, f))
            msg[0] = 0;
        fclose(f);
    }
    msg[strcspn(msg, "\n")] = 0;
    return st != -1 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Run the command made from fmt; check its exit status and that its
 * stderr holds want (the check's label: the command). */
__attribute__((format(printf, 3, 4)))
static void expect_cmd(int want_rc, const char *want, const char *fmt, ...)
{
    char cmd[2048], msg[1024];
    va_list ap;
    int rc;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    rc = run_cmd(cmd, msg, sizeof msg);
    QT_CHECK(rc == want_rc && strstr(msg, want), "%s: exit %d (want %d), '%s' (want '%s')", cmd, rc,
             want_rc, msg, want);
}

/* obj2c's command line: errors exit 1 (2 for usage) with a message naming the problem. */
static void test_obj2c_cli(const char *obj2c)
{
    char cmd[2048], msg[1024], tri[512];
    int rc;
    qt_case("obj2c: write errors, bad names, messages");
    if (!make_file(tri, sizeof tri, "test_obj_tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")) {
        qt_end();
        return;
    }
    /* a full disk on stdout and on -o */
    expect_cmd(1, "obj2c: error writing stdout: No space left on device", "%s %s >/dev/full", obj2c, tri);
    expect_cmd(1, "obj2c: error writing /dev/full: No space left on device", "%s -o /dev/full %s", obj2c, tri);
    {
        /* a file size limit (EFBIG, not SIGXFSZ) cuts the output short: no partial file is left */
        const char *fan = in_dir("test_obj_fan.obj"), *c = in_dir("test_obj_fan.c");
        FILE *g = fopen(fan, "w");
        int k;
        if (g) {
            for (k = 0; k < 200; k++) fprintf(g, "v %d %d 0\n", k % 2 ? k : -k, k * k % 17);
            fputs("f", g);
            for (k = 1; k <= 200; k++) fprintf(g, " %d", k);
            fputs("\n", g);
            fclose(g);
        }
        remove(c);
        snprintf(cmd, sizeof cmd, "ulimit -f 1; exec %s -o %s %s", obj2c, c, fan);
        rc = run_cmd(cmd, msg, sizeof msg);
        g = fopen(c, "r");
        QT_CHECK(rc == 1 && strstr(msg, "File too large (incomplete file removed)") && g == NULL,
                 "ulimit -f 1: exit %d, '%s', %s", rc, msg, g ? "partial file left" : "no file");
        if (g) fclose(g);
        {
            /* through a symbolic link the name is kept (removing it would
             * leave the truncated data behind the target's name) */
            const char *lnk = in_dir("test_obj_lnk.c");
            struct stat ls;
            remove(lnk);
            QT_CHECK(symlink("test_obj_tgt.c", lnk) == 0, "symlink %s", lnk);
            snprintf(cmd, sizeof cmd, "ulimit -f 1; exec %s -o %s %s", obj2c, lnk, fan);
            rc = run_cmd(cmd, msg, sizeof msg);
            QT_CHECK(rc == 1 && !strstr(msg, "removed") && lstat(lnk, &ls) == 0 && S_ISLNK(ls.st_mode),
                     "ulimit -f 1 through a symlink: exit %d, '%s', the link %s", rc, msg,
                     lstat(lnk, &ls) == 0 ? "kept" : "removed");
        }
        g = fopen("/dev/full", "r");
        QT_CHECK(g != NULL, "-o /dev/full removed /dev/full");
        if (g) fclose(g);
    }
    {
        /* messages: the reason is given; --help is no error */
        expect_cmd(1, "obj2c: cannot write /nonexistent/a.c: No such file or directory", "%s -o /nonexistent/a.c %s",
                   obj2c, tri);
        expect_cmd(1, ": read error: Is a directory", "%s %s", obj2c, dir);
        snprintf(cmd, sizeof cmd, "%s --help | grep -q '^usage: obj2c'", obj2c);
        rc = run_cmd(cmd, msg, sizeof msg);
        QT_CHECK(rc == 0 && msg[0] == 0, "--help: exit %d, stderr '%s'", rc, msg);
        snprintf(cmd, sizeof cmd, "%s --help >/dev/null", obj2c);
        rc = run_cmd(cmd, msg, sizeof msg);
        QT_CHECK(rc == 0, "--help exits %d", rc);
    }
    {
        /* names that would not compile (or would clash with what the file includes) */
        static const char *const names[] = { "int", "static", "_Bool", "ql_mesh", "size_t", "uint16_t", "main",
                                             "_Foo", "a__b", "NULL", "INT8_MAX", "bool", "QL_X" };
        size_t k;
        for (k = 0; k < sizeof names / sizeof names[0]; k++) {
            char want[128];
            snprintf(cmd, sizeof cmd, "%s -n '%s' -o %s %s", obj2c, names[k], in_dir("test_obj_name.c"), tri);
            rc = run_cmd(cmd, msg, sizeof msg);
            snprintf(want, sizeof want, "obj2c: the mesh name '%s' ", names[k]);
            QT_CHECK(rc == 2 && strstr(msg, want) && strstr(msg, "(use -n NAME)"), "-n %s: exit %d, '%s'", names[k], rc,
                     msg);
        }
        /* the default name comes from the file name: int.obj */
        snprintf(cmd, sizeof cmd, "cp %s %s && %s %s >/dev/null", tri, in_dir("int.obj"), obj2c, in_dir("int.obj"));
        rc = run_cmd(cmd, msg, sizeof msg);
        QT_CHECK(rc == 2 && strstr(msg, "obj2c: the mesh name 'int' is a C keyword"), "int.obj: exit %d, '%s'", rc, msg);
    }
    {
        /* a path with comment delimiters in it: the header comment stays one comment */
        const char *d = in_dir("c*"), *obj = in_dir("c*/*t.obj"), *c = in_dir("test_obj_comment.c");
        snprintf(cmd, sizeof cmd, "mkdir -p '%s' && cp %s '%s' && %s -n t -o %s '%s' && "
                 "cc -std=c99 -Wall -Wextra -Werror -Iinclude -c %s -o %s", d, tri, obj, obj2c, c, obj, c,
                 in_dir("test_obj_comment.o"));
        rc = run_cmd(cmd, msg, sizeof msg);
        QT_CHECK(rc == 0, "obj2c of '%s' compiles warning-free: exit %d, '%s'", obj, rc, msg);
    }
    qt_end();
}

/* The test's own directory (BUILD/tests) holds its scratch files; obj2c is
 * BUILD/obj2c unless given as argv[1]. */
int main(int argc, char **argv)
{
    char obj2c[512];
    const char *slash = strrchr(argv[0], '/');
    (void)argc;
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - argv[0]) : 1, slash ? argv[0] : ".");
    if (argc > 1)
        snprintf(obj2c, sizeof obj2c, "%s", argv[1]);
    else
        snprintf(obj2c, sizeof obj2c, "%s/../obj2c", dir);
    test_good();
    test_fit_extremes();
    test_bad();
    test_file_and_obj2c(obj2c);
    test_obj2c_cli(obj2c);
    return qt_summary();
}
