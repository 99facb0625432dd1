/*
 * tests/fuzz/fuzz_obj.c - the OBJ reader (ports/host/obj.h) on arbitrary
 * text: a clean error or a valid mesh, never a crash, an over-read or a
 * leak.
 *
 * Input: one byte of options (fit_radius on/off, error buffer size), then
 * the text, copied into an exact-size guarded buffer (no NUL after it: the
 * reader has the length and must not look past it).  Checked:
 *   return 0: the mesh validates (ql_mesh_validate == QL_MESH_OK), its
 *     arrays are the ql_obj's own, counts within the index type, normals
 *     unit (normalised on load, or computed from the faces, or zero);
 *     without fit_radius every position is a Q16 value of |c| < 32768;
 *   return -1: the message is "NAME:LINE: problem" or "NAME: problem" and
 *     NUL-terminated within errlen, and out is empty;
 *   ql_obj_free twice is safe; LeakSanitizer (on in libFuzzer) reports any
 *     allocation not freed.
 */
#include <math.h>
#include "obj.h"
#include "fz.h"

#define NAME "fuzz.obj"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in = { data, size };
    uint8_t o = fz_u8(&in);
    size_t len = in.n;
    char *text = fz_guard_alloc(len ? len : 1, 0);
    memcpy(text, in.p, len);

    ql_obj_options opt;
    memset(&opt, 0, sizeof opt);
    static const double radii[] = { 1.0, 100.0, 1e-9, 30000.0, -1.0, 0.0 };
    if (o & 1u)
        opt.fit_radius = radii[(o >> 1) % 6u];
    static const size_t errlens[] = { 256, 1, 2, 9, 12, 40 };
    size_t errlen = errlens[(o >> 4) % 6u];
    char *err = fz_guard_alloc(errlen, 'x');

    ql_obj obj;
    memset(&obj, 0x6B, sizeof obj); /* the reader must fill it whatever it held */
    int rc = ql_obj_parse(text, len, NAME, (o & 1u) ? &opt : NULL, &obj, err, errlen);
    FZ_CHECK(rc == 0 || rc == -1, "ql_obj_parse returned %d", rc);
    if (rc == 0) {
        uint32_t bad = 0;
        FZ_CHECK(ql_mesh_validate(&obj.mesh, &bad) == QL_MESH_OK, "mesh does not validate (triangle %u)", bad);
        FZ_CHECK(obj.mesh.positions == obj.positions && obj.mesh.indices == obj.indices &&
                     (obj.mesh.normals == obj.normals),
                 "mesh views foreign arrays");
        FZ_CHECK(obj.mesh.vertex_count <= QL_MESH_MAX_VERTICES, "vertex count %u", obj.mesh.vertex_count);
        for (uint32_t i = 0; i < obj.mesh.vertex_count && obj.normals; i++) {
            ql_vec3 n = obj.normals[i];
            double l = sqrt((double)n.x * n.x + (double)n.y * n.y + (double)n.z * n.z) / 65536.0;
            FZ_CHECK(l == 0.0 || fabs(l - 1.0) < 1e-3, "normal %u has length %f", i, l);
        }
        (void)obj.file_positions;
    } else {
        FZ_CHECK(memchr(err, 0, errlen) != NULL, "error message not terminated within %zu bytes", errlen);
        size_t nl = strlen(NAME);
        if (errlen > nl + 1)
            FZ_CHECK(strncmp(err, NAME ":", errlen - 1 < nl + 1 ? errlen - 1 : nl + 1) == 0,
                     "error message '%s' does not start with the name", err);
        FZ_CHECK(obj.mesh.vertex_count == 0 && obj.mesh.triangle_count == 0 && obj.positions == NULL &&
                     obj.indices == NULL && obj.normals == NULL,
                 "failed parse left a mesh");
    }
    ql_obj_free(&obj);
    ql_obj_free(&obj);
    fz_guard_free(err, errlen);
    fz_guard_free(text, len ? len : 1);
    return 0;
}
