/*
 * src/mesh.c - mesh validation, bounds and generators (setup code: 32-bit
 * divisions are fine here, nothing runs per pixel).
 */
#include <qlight/mesh.h>
#include <qlight/trig.h>
#include "ql_geom.h"

int ql_mesh_validate(const ql_mesh *mesh, uint32_t *bad)
{
    uint32_t t, n;
    if (bad)
        *bad = 0;
    if (!mesh)
        return QL_MESH_ERR_NULL;
    if (mesh->vertex_count > QL_MESH_MAX_VERTICES || mesh->triangle_count > QL_MESH_MAX_TRIANGLES)
        return QL_MESH_ERR_COUNT;
    if ((mesh->vertex_count && !mesh->positions) || (mesh->triangle_count && !mesh->indices))
        return QL_MESH_ERR_NULL;
    n = mesh->vertex_count;
    for (t = 0; t < mesh->triangle_count; t++) {
        const ql_index *i = mesh->indices + 3u * t;
        if (i[0] >= n || i[1] >= n || i[2] >= n) {
            if (bad)
                *bad = t;
            return QL_MESH_ERR_INDEX;
        }
    }
    return QL_MESH_OK;
}

int ql_mesh_bounds(const ql_mesh *mesh, ql_vec3 *center, ql_fix *radius)
{
    ql_fix lo[3], hi[3];
    ql_vec3 c = { 0, 0, 0 };
    uint32_t v;
    uint64_t best = 0;
    bool huge = false;
    int k;
    if (!mesh || !mesh->positions || mesh->vertex_count == 0) {
        if (center) *center = c;
        if (radius) *radius = 0;
        return -1;
    }
    lo[0] = hi[0] = mesh->positions[0].x;
    lo[1] = hi[1] = mesh->positions[0].y;
    lo[2] = hi[2] = mesh->positions[0].z;
    for (v = 1; v < mesh->vertex_count; v++) {
        ql_fix p[3] = { mesh->positions[v].x, mesh->positions[v].y, mesh->positions[v].z };
        for (k = 0; k < 3; k++) {
            if (p[k] < lo[k]) lo[k] = p[k];
            if (p[k] > hi[k]) hi[k] = p[k];
        }
    }
    /* Midpoint without overflow: lo + (hi - lo) / 2 in unsigned. */
    c.x = (ql_fix)((uint32_t)lo[0] + (((uint32_t)hi[0] - (uint32_t)lo[0]) >> 1));
    c.y = (ql_fix)((uint32_t)lo[1] + (((uint32_t)hi[1] - (uint32_t)lo[1]) >> 1));
    c.z = (ql_fix)((uint32_t)lo[2] + (((uint32_t)hi[2] - (uint32_t)lo[2]) >> 1));
    for (v = 0; v < mesh->vertex_count; v++) {
        const ql_vec3 *p = &mesh->positions[v];
        int64_t d[3] = { (int64_t)p->x - c.x, (int64_t)p->y - c.y, (int64_t)p->z - c.z };
        uint64_t s = 0;
        for (k = 0; k < 3; k++) {
            uint64_t a = (uint64_t)(d[k] < 0 ? -d[k] : d[k]);
            if (a > 0x7FFFFFFFu) { huge = true; break; }
            s += ql__umul64((uint32_t)a, (uint32_t)a);
        }
        if (huge)
            break;
        if (s > best)
            best = s;
    }
    if (center) *center = c;
    if (radius) {
        if (huge) {
            *radius = QL_FIX_MAX;
        } else {
            /* ceil(sqrt(best)) by bisection on 32-bit roots (exact, no helper). */
            uint32_t r = 0, bit = 0x80000000u;
            uint64_t rr;
            while (bit) {
                uint64_t t = (uint64_t)(r | bit);
                if (ql__umul64((uint32_t)t, (uint32_t)t) <= best)
                    r |= bit;
                bit >>= 1;
            }
            rr = ql__umul64(r, r);
            if (rr < best)
                r++;
            *radius = r >= 0x7FFFFFFDu ? QL_FIX_MAX : (ql_fix)(r + 2u);
        }
    }
    return 0;
}

static ql_angle ql__frac_angle(unsigned num, unsigned den, uint32_t turn)
{
    /* round(turn * num / den), turn <= 65536, num <= den <= 1024. */
    return (ql_angle)((turn * num + den / 2u) / den);
}

int ql_mesh_sphere(ql_mesh *out, ql_vec3 *pos, ql_vec3 *nrm, ql_index *idx,
                   uint32_t vcap, uint32_t tcap,
                   unsigned slices, unsigned stacks, ql_fix radius)
{
    uint32_t nv, nt, i, j, v = 0, t = 0, south;
    if (!out || !pos || !nrm || !idx || slices < 3u || slices > 1024u ||
        stacks < 2u || stacks > 1024u || radius <= 0)
        return -1;
    nv = QL_SPHERE_VERTICES(slices, stacks);
    nt = QL_SPHERE_TRIANGLES(slices, stacks);
    if (nv > QL_MESH_MAX_VERTICES || nv > vcap || nt > tcap)
        return -1;
    {
        ql_vec3 n = { 0, QL_FIX_ONE, 0 };
        nrm[v] = n;
        pos[v++] = ql_vec3_scale(n, radius);
    }
    for (i = 1; i < stacks; i++) {
        ql_angle th = ql__frac_angle(i, stacks, 32768u);
        ql_fix st = ql_sin(th), ct = ql_cos(th);
        for (j = 0; j < slices; j++) {
            ql_angle ph = ql__frac_angle(j, slices, 65536u);
            ql_vec3 n = { ql_fix_mul(st, ql_cos(ph)), ct, ql_fix_mul(st, ql_sin(ph)) };
            n = ql_vec3_normalize(n);
            nrm[v] = n;
            pos[v++] = ql_vec3_scale(n, radius);
        }
    }
    {
        ql_vec3 n = { 0, -QL_FIX_ONE, 0 };
        nrm[v] = n;
        pos[v++] = ql_vec3_scale(n, radius);
    }
    south = v - 1u;
    for (j = 0; j < slices; j++) {
        uint32_t j1 = j + 1u == slices ? 0u : j + 1u;
        /* north cap */
        idx[t++] = 0;
        idx[t++] = (ql_index)(1u + j1);
        idx[t++] = (ql_index)(1u + j);
        for (i = 1; i + 1u < stacks; i++) {
            uint32_t a = 1u + (i - 1u) * slices + j, d = 1u + (i - 1u) * slices + j1;
            uint32_t b = a + slices, c = d + slices;
            idx[t++] = (ql_index)a; idx[t++] = (ql_index)d; idx[t++] = (ql_index)c;
            idx[t++] = (ql_index)a; idx[t++] = (ql_index)c; idx[t++] = (ql_index)b;
        }
        /* south cap */
        idx[t++] = (ql_index)(1u + (stacks - 2u) * slices + j);
        idx[t++] = (ql_index)(1u + (stacks - 2u) * slices + j1);
        idx[t++] = (ql_index)south;
    }
    out->positions = pos;
    out->normals = nrm;
    out->indices = idx;
    out->vertex_count = nv;
    out->triangle_count = nt;
    return 0;
}

int ql_mesh_torus(ql_mesh *out, ql_vec3 *pos, ql_vec3 *nrm, ql_index *idx,
                  uint32_t vcap, uint32_t tcap,
                  unsigned rings, unsigned sides, ql_fix major, ql_fix minor)
{
    uint32_t nv, nt, i, j, t = 0;
    if (!out || !pos || !nrm || !idx || rings < 3u || rings > 1024u || sides < 3u ||
        sides > 1024u || minor <= 0 || major <= minor || major > QL_FIX_INT(16384))
        return -1;
    nv = QL_TORUS_VERTICES(rings, sides);
    nt = QL_TORUS_TRIANGLES(rings, sides);
    if (nv > QL_MESH_MAX_VERTICES || nv > vcap || nt > tcap)
        return -1;
    for (i = 0; i < rings; i++) {
        ql_angle u = ql__frac_angle(i, rings, 65536u);
        ql_fix cu = ql_cos(u), su = ql_sin(u);
        for (j = 0; j < sides; j++) {
            ql_angle w = ql__frac_angle(j, sides, 65536u);
            ql_fix cv = ql_cos(w), sv = ql_sin(w);
            ql_vec3 n = { ql_fix_mul(cv, cu), sv, ql_fix_mul(cv, su) };
            ql_vec3 c = { ql_fix_mul(major, cu), 0, ql_fix_mul(major, su) };
            uint32_t k = i * sides + j;
            n = ql_vec3_normalize(n);
            nrm[k] = n;
            pos[k] = ql_vec3_add(c, ql_vec3_scale(n, minor));
        }
    }
    for (i = 0; i < rings; i++) {
        uint32_t i1 = i + 1u == rings ? 0u : i + 1u;
        for (j = 0; j < sides; j++) {
            uint32_t j1 = j + 1u == sides ? 0u : j + 1u;
            uint32_t a = i * sides + j, b = i * sides + j1, c = i1 * sides + j1, d = i1 * sides + j;
            /* outward winding: u runs towards -z at u = 0 seen from +x ... see tests */
            idx[t++] = (ql_index)a; idx[t++] = (ql_index)b; idx[t++] = (ql_index)c;
            idx[t++] = (ql_index)a; idx[t++] = (ql_index)c; idx[t++] = (ql_index)d;
        }
    }
    out->positions = pos;
    out->normals = nrm;
    out->indices = idx;
    out->vertex_count = nv;
    out->triangle_count = nt;
    return 0;
}

int ql_mesh_cube(ql_mesh *out, ql_vec3 *pos, ql_vec3 *nrm, ql_index *idx,
                 uint32_t vcap, uint32_t tcap, ql_fix half)
{
    /* For each face: axis of the normal, its sign; corners in CCW order seen from outside. */
    static const signed char corner[6][4][3] = {
        { { 1, -1,  1 }, { 1, -1, -1 }, { 1,  1, -1 }, { 1,  1,  1 } },    /* +x */
        { { -1, -1, -1 }, { -1, -1,  1 }, { -1,  1,  1 }, { -1,  1, -1 } }, /* -x */
        { { -1, 1,  1 }, { 1, 1,  1 }, { 1, 1, -1 }, { -1, 1, -1 } },      /* +y */
        { { -1, -1, -1 }, { 1, -1, -1 }, { 1, -1,  1 }, { -1, -1,  1 } },  /* -y */
        { { -1, -1, 1 }, { 1, -1, 1 }, { 1, 1, 1 }, { -1, 1, 1 } },        /* +z */
        { { 1, -1, -1 }, { -1, -1, -1 }, { -1, 1, -1 }, { 1, 1, -1 } },    /* -z */
    };
    uint32_t f, k, t = 0;
    if (!out || !pos || !nrm || !idx || half <= 0 || vcap < QL_CUBE_VERTICES || tcap < QL_CUBE_TRIANGLES)
        return -1;
    for (f = 0; f < 6; f++) {
        ql_vec3 n = { 0, 0, 0 };
        ql_fix s = (f & 1u) ? -QL_FIX_ONE : QL_FIX_ONE;
        if (f < 2) n.x = s; else if (f < 4) n.y = s; else n.z = s;
        for (k = 0; k < 4; k++) {
            ql_vec3 p = { corner[f][k][0] < 0 ? -half : half, corner[f][k][1] < 0 ? -half : half,
                          corner[f][k][2] < 0 ? -half : half };
            pos[4 * f + k] = p;
            nrm[4 * f + k] = n;
        }
        idx[t++] = (ql_index)(4 * f); idx[t++] = (ql_index)(4 * f + 1); idx[t++] = (ql_index)(4 * f + 2);
        idx[t++] = (ql_index)(4 * f); idx[t++] = (ql_index)(4 * f + 2); idx[t++] = (ql_index)(4 * f + 3);
    }
    out->positions = pos;
    out->normals = nrm;
    out->indices = idx;
    out->vertex_count = QL_CUBE_VERTICES;
    out->triangle_count = QL_CUBE_TRIANGLES;
    return 0;
}
