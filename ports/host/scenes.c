/*
 * ports/host/scenes.c - the named scenes (see scenes.h).  Freestanding C99.
 */
#include "scenes.h"

/* The generated const teapot (mk/scene.mk: $(TEAPOT_INC)/teapot.h, y up,
 * y in [-1.575, 1.575], spout towards +x).  Compile this file with
 * -I$(TEAPOT_INC) and link $(ASSETS_LIB) (or compile $(TEAPOT_C)). */
#include "teapot.h"

#define F(i)       QL_FIX_INT(i)
#define R(n, d)    QL_FIX_RATIO(n, d)
#define V3(x, y, z) { (x), (y), (z) }
#define RGB(r, g, b) { (r), (g), (b) }

static const qls_scene_def scenes[QLS_SCENE_COUNT] = {
    /*
     * sphere: defined exactly by the rasterizer issue, so that an outside
     * ray-caster can render it analytically (tests/test_sphere.c).
     */
    [QLS_SCENE_SPHERE] = {
        .name = "sphere",
        .summary = "unit UV sphere 64x32, one white point light, Phong (R.V) n = 32",
        .eye = V3(0, 0, F(3)), .target = V3(0, 0, 0), .up = V3(0, F(1), 0),
        .fovy = QL_ANGLE_DEG(45), .znear = F(1), .zfar = F(10),
        .ambient = RGB(R(1, 10), R(1, 10), R(1, 10)),
        .lights = {
            { .type = QL_LIGHT_POINT, .position = V3(F(2), F(2), F(3)),
              .intensity = RGB(F(1), F(1), F(1)), .c1 = F(1) },
        },
        .light_count = 1,
        .specular = QL_SPECULAR_PHONG,
        .material = { .diffuse = RGB(R(8, 10), R(3, 10), R(2, 10)),
                      .specular = RGB(F(1), F(1), F(1)),
                      .ka = F(1), .kd = R(9, 10), .ks = R(6, 10), .shininess = 32 },
        .background = RGB(0, 0, 0),
        .geom = QLS_GEOM_SPHERE, .a = F(1), .u = 64, .v = 32,
        .scale = F(1),
        .shading = QLS_SHADE_PHONG, .width = 256, .height = 256,
    },
    /*
     * teapot: the default demo scene.  A warm key light above right and a
     * cool blue fill light from the left; white porcelain.
     */
    [QLS_SCENE_TEAPOT] = {
        .name = "teapot",
        .summary = "Utah teapot, warm key + blue fill point lights, Phong (R.V) n = 40",
        .eye = V3(R(3, 10), R(34, 10), R(78, 10)), .target = V3(R(3, 10), R(-1, 10), 0), .up = V3(0, F(1), 0),
        .fovy = QL_ANGLE_DEG(40), .znear = F(1), .zfar = F(30),
        .ambient = RGB(R(8, 100), R(8, 100), R(10, 100)),
        .lights = {
            { .type = QL_LIGHT_POINT, .position = V3(F(6), F(8), F(7)),
              .intensity = RGB(F(1), R(72, 100), R(45, 100)) },
            { .type = QL_LIGHT_POINT, .position = V3(F(-9), F(2), F(4)),
              .intensity = RGB(R(20, 100), R(40, 100), F(1)) },
        },
        .light_count = 2,
        .specular = QL_SPECULAR_PHONG,
        .material = { .diffuse = RGB(R(85, 100), R(85, 100), R(85, 100)),
                      .specular = RGB(F(1), F(1), F(1)),
                      .ka = F(1), .kd = R(8, 10), .ks = R(5, 10), .shininess = 40 },
        .background = RGB(0, 0, 0),
        .geom = QLS_GEOM_TEAPOT, .u = QL_TEAPOT_LEVEL, .v = QL_TEAPOT_LEVEL,
        .rot_y = QL_ANGLE_DEG(-30),
        .scale = F(1),
        .shading = QLS_SHADE_PHONG, .width = 320, .height = 240,
    },
    /* torus: tilted towards the camera, one white light, green plastic. */
    [QLS_SCENE_TORUS] = {
        .name = "torus",
        .summary = "torus R = 1, r = 0.4, 48x24, tilted 60 deg, one white point light, Phong n = 24",
        .eye = V3(0, 0, F(4)), .target = V3(0, 0, 0), .up = V3(0, F(1), 0),
        .fovy = QL_ANGLE_DEG(45), .znear = F(1), .zfar = F(10),
        .ambient = RGB(R(1, 10), R(1, 10), R(1, 10)),
        .lights = {
            { .type = QL_LIGHT_POINT, .position = V3(F(3), F(3), F(4)),
              .intensity = RGB(F(1), F(1), F(1)) },
        },
        .light_count = 1,
        .specular = QL_SPECULAR_PHONG,
        .material = { .diffuse = RGB(R(2, 10), R(7, 10), R(3, 10)),
                      .specular = RGB(F(1), F(1), F(1)),
                      .ka = F(1), .kd = R(9, 10), .ks = R(5, 10), .shininess = 24 },
        .background = RGB(0, 0, 0),
        .geom = QLS_GEOM_TORUS, .a = F(1), .b = R(4, 10), .u = 48, .v = 24,
        .rot_x = QL_ANGLE_DEG(60), .rot_y = QL_ANGLE_DEG(0),
        .scale = F(1),
        .shading = QLS_SHADE_PHONG, .width = 256, .height = 256,
    },
    /* cube: flat faces, turned to show three of them, two lights. */
    [QLS_SCENE_CUBE] = {
        .name = "cube",
        .summary = "cube of edge 2 turned 25/30 deg, white key point + blue fill directional light, Blinn n = 16",
        .eye = V3(0, 0, F(5)), .target = V3(0, 0, 0), .up = V3(0, F(1), 0),
        .fovy = QL_ANGLE_DEG(45), .znear = F(1), .zfar = F(10),
        .ambient = RGB(R(1, 10), R(1, 10), R(1, 10)),
        .lights = {
            { .type = QL_LIGHT_POINT, .position = V3(F(2), F(4), F(5)),
              .intensity = RGB(R(9, 10), R(9, 10), R(9, 10)) },
            { .type = QL_LIGHT_DIRECTIONAL, .position = V3(F(-1), R(2, 10), F(1)),
              .intensity = RGB(R(4, 10), R(55, 100), F(1)) },
        },
        .light_count = 2,
        .specular = QL_SPECULAR_BLINN,
        .material = { .diffuse = RGB(R(85, 100), R(55, 100), R(25, 100)),
                      .specular = RGB(F(1), F(1), F(1)),
                      .ka = F(1), .kd = R(8, 10), .ks = R(4, 10), .shininess = 16 },
        .background = RGB(0, 0, 0),
        .geom = QLS_GEOM_CUBE, .a = F(1),
        .rot_x = QL_ANGLE_DEG(25), .rot_y = QL_ANGLE_DEG(30),
        .scale = F(1),
        .shading = QLS_SHADE_FLAT, .width = 256, .height = 256,
    },
};

const qls_scene_def *qls_scene(qls_scene_id id)
{
    return (unsigned)id < QLS_SCENE_COUNT ? &scenes[id] : NULL;
}

const qls_scene_def *qls_scene_by_name(const char *name)
{
    unsigned i;
    if (!name)
        return NULL;
    for (i = 0; i < QLS_SCENE_COUNT; i++) {
        const char *a = scenes[i].name, *b = name;
        while (*a && *a == *b) {
            a++;
            b++;
        }
        if (*a == 0 && *b == 0)
            return &scenes[i];
    }
    return NULL;
}

const qls_scene_def *qls_default_scene(void)
{
    return &scenes[QLS_SCENE_TEAPOT];
}

ql_scene qls_light_scene(const qls_scene_def *def, ql_specular_model specular)
{
    ql_scene s = { { 0, 0, 0 }, NULL, 0, { 0, 0, 0 }, 0, QL_SPECULAR_PHONG };
    if (!def)
        return s;
    s.ambient = def->ambient;
    s.lights = def->lights;
    s.light_count = def->light_count;
    s.viewer = def->eye;
    s.local_viewer = 1;
    s.specular_model = specular;
    return s;
}

ql_angle qls_turntable_angle(unsigned frame, unsigned frames)
{
    if (frames <= 1)
        return 0;
    frame %= frames;
    /* frame * 65536 / frames without overflow for frames < 2^16 */
    return (ql_angle)(((uint32_t)frame * 65536u) / frames);
}

void qls_model_matrix(const qls_scene_def *def, unsigned frame, unsigned frames, ql_mat4 *out)
{
    ql_mat4 t, ry, rx, s, tmp;
    ql_fix k = def->scale ? def->scale : QL_FIX_ONE;
    uint32_t ang = (uint32_t)def->rot_y + (uint32_t)qls_turntable_angle(frame, frames);
    ql_mat4_translate(&t, def->translate);
    ql_mat4_rotate_y(&ry, (ql_angle)(ang & 0xFFFFu));
    ql_mat4_rotate_x(&rx, def->rot_x);
    ql_mat4_scale(&s, (ql_vec3){ k, k, k });
    ql_mat4_mul(&tmp, &rx, &s);
    ql_mat4_mul(&tmp, &ry, &tmp);
    ql_mat4_mul(out, &t, &tmp);
}

void qls_view_matrix(const qls_scene_def *def, ql_mat4 *out)
{
    (void)ql_mat4_look_at(out, def->eye, def->target, def->up);
}

void qls_projection_matrix(const qls_scene_def *def, unsigned width, unsigned height, ql_mat4 *out)
{
    ql_fix aspect = height ? ql_fix_div(ql_fix_from_int((int32_t)width), ql_fix_from_int((int32_t)height))
                           : QL_FIX_ONE;
    ql_mat4_perspective(out, def->fovy, aspect, def->znear, def->zfar);
}

void qls_mesh_counts(const qls_scene_def *def, uint32_t *vertices, uint32_t *triangles)
{
    uint32_t v = 0, t = 0;
    if (def) {
        switch (def->geom) {
        case QLS_GEOM_SPHERE:
            v = QL_SPHERE_VERTICES(def->u, def->v);
            t = QL_SPHERE_TRIANGLES(def->u, def->v);
            break;
        case QLS_GEOM_TORUS:
            v = QL_TORUS_VERTICES(def->u, def->v);
            t = QL_TORUS_TRIANGLES(def->u, def->v);
            break;
        case QLS_GEOM_CUBE:
            v = QL_CUBE_VERTICES;
            t = QL_CUBE_TRIANGLES;
            break;
        default:
            break;
        }
    }
    *vertices = v;
    *triangles = t;
}

int qls_build_mesh(const qls_scene_def *def, ql_mesh *out, ql_vec3 *pos, ql_vec3 *nrm,
                   ql_index *idx, uint32_t vcap, uint32_t tcap)
{
    if (!def || !out)
        return -1;
    switch (def->geom) {
    case QLS_GEOM_SPHERE:
        return ql_mesh_sphere(out, pos, nrm, idx, vcap, tcap, def->u, def->v, def->a);
    case QLS_GEOM_TORUS:
        return ql_mesh_torus(out, pos, nrm, idx, vcap, tcap, def->u, def->v, def->a, def->b);
    case QLS_GEOM_CUBE:
        return ql_mesh_cube(out, pos, nrm, idx, vcap, tcap, def->a);
    case QLS_GEOM_TEAPOT:
        *out = ql_teapot;
        return 0;
    default:
        return -1;
    }
}
