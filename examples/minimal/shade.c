/* examples/minimal/shade.c - light one surface point (the README's example). */
#include <stdio.h>
#include <qlight/qlight.h>

int main(void)
{
    ql_light lamp = {0};                        /* = {0}: fields added later stay neutral */
    lamp.type = QL_LIGHT_POINT;
    lamp.position = (ql_vec3){ QL_FIX_INT(2), QL_FIX_INT(2), QL_FIX_INT(3) };
    lamp.intensity = (ql_rgb){ QL_FIX_ONE, QL_FIX_ONE, QL_FIX_ONE };
    lamp.c1 = QL_FIX_ONE;                       /* f_att = 1 / (1 + 0 d + 0 d^2) */

    ql_scene scene = {0};
    scene.ambient = (ql_rgb){ QL_FIX_RATIO(1, 10), QL_FIX_RATIO(1, 10), QL_FIX_RATIO(1, 10) };
    scene.lights = &lamp;
    scene.light_count = 1;
    scene.viewer = (ql_vec3){ 0, 0, QL_FIX_INT(3) };
    scene.local_viewer = 1;
    scene.specular_model = QL_SPECULAR_PHONG;

    ql_material mat = {0};
    mat.diffuse = (ql_rgb){ QL_FIX_RATIO(8, 10), QL_FIX_RATIO(3, 10), QL_FIX_RATIO(2, 10) };
    mat.specular = (ql_rgb){ QL_FIX_ONE, QL_FIX_ONE, QL_FIX_ONE };
    mat.ka = QL_FIX_ONE;
    mat.kd = QL_FIX_RATIO(9, 10);
    mat.ks = QL_FIX_RATIO(6, 10);
    mat.shininess = 32;

    /* The point of the unit sphere facing the camera; normals need not be unit. */
    ql_vec3 point = { 0, 0, QL_FIX_ONE };
    ql_vec3 normal = { 0, 0, QL_FIX_INT(5) };
    ql_rgb c = ql_shade(&scene, &mat, point, normal);

    printf("r %.4f g %.4f b %.4f\n", c.r / 65536.0, c.g / 65536.0, c.b / 65536.0);
    return 0;
}
