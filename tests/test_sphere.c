/*
 * tests/test_sphere.c - the analytic sphere check of the rasterizer issue.
 *
 * The fixed-point pipeline renders `qlight-sim --scene sphere --shading
 * phong --size 256x256` (in-process: the same scenes module and render path
 * as the simulator, RGB888).  This file ray-casts the TRUE unit sphere in
 * double precision with the sphere scene's definition written out again
 * here from the issue text (not read from scenes.c, so a wrong scene
 * definition fails too): camera at (0, 0, 3) looking at the origin, up +y,
 * vertical field of view 45 deg, one point light at (2, 2, 3) of intensity
 * 1 with c1 = 1, c2 = c3 = 0, ambient 0.1, diffuse (0.8, 0.3, 0.2), specular
 * 1, ka = 1, kd = 0.9, ks = 0.6, n = 32, Phong R.V with a local viewer,
 * black background, 8-bit = round(255 I).  Each pixel centre's ray hits the
 * sphere at P; the normal is exactly P.
 *
 * Judged over the pixels whose centre lies at least 2 pixels inside the
 * sphere's silhouette (a circle of radius 128 tan(asin(1/3)) / tan(22.5 deg)
 * pixels about the image centre): PSNR >= 48 dB and no channel off by more
 * than 6 levels.  Outside the margin, every pixel farther than 2 px outside
 * the silhouette must be background on both sides.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qtest.h"
#include "sim.h"

#define W 256
#define H 256
#define PI_D 3.14159265358979323846

typedef struct { double x, y, z; } v3;

static v3 v(double x, double y, double z) { v3 r = { x, y, z }; return r; }
static v3 sub(v3 a, v3 b) { return v(a.x - b.x, a.y - b.y, a.z - b.z); }
static v3 mul(v3 a, double s) { return v(a.x * s, a.y * s, a.z * s); }
static double dot(v3 a, v3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static v3 unit(v3 a) { return mul(a, 1.0 / sqrt(dot(a, a))); }

static int to8(double i)
{
    if (!(i > 0))
        return 0;
    if (i > 1)
        i = 1;
    return (int)floor(255.0 * i + 0.5);
}

/* Ray-cast pixel (px, py); returns 0 for a miss (background). */
static int raycast(int px, int py, int rgb[3])
{
    const v3 eye = v(0, 0, 3), light = v(2, 2, 3);
    const double od[3] = { 0.8, 0.3, 0.2 }, os[3] = { 1, 1, 1 };
    const double ia = 0.1, ip = 1.0, ka = 1.0, kd = 0.9, ks = 0.6;
    const double t = tan(22.5 * PI_D / 180.0);
    double nx = 2.0 * (px + 0.5) / W - 1.0, ny = 1.0 - 2.0 * (py + 0.5) / H;
    v3 d = unit(v(nx * t * ((double)W / H), ny * t, -1.0));
    /* |eye + s d|^2 = 1 */
    double b = dot(eye, d), c = dot(eye, eye) - 1.0, disc = b * b - c, s;
    v3 p, n, l, r, vv;
    double ndl, rdv, spec, att;
    int k;
    if (disc < 0)
        return 0;
    s = -b - sqrt(disc);
    p = v(eye.x + s * d.x, eye.y + s * d.y, eye.z + s * d.z);
    n = unit(p);
    l = unit(sub(light, p));
    vv = unit(sub(eye, p));
    ndl = dot(n, l);
    r = sub(mul(n, 2.0 * ndl), l);
    rdv = dot(r, vv);
    spec = ndl > 0 ? pow(rdv > 0 ? rdv : 0.0, 32) : 0.0;
    att = 1.0;  /* min(1, 1 / (c1 + c2 d + c3 d^2)) with c1 = 1, c2 = c3 = 0 */
    for (k = 0; k < 3; k++) {
        double i = ia * ka * od[k] + att * ip * (kd * od[k] * (ndl > 0 ? ndl : 0) + ks * os[k] * spec);
        rgb[k] = to8(i);
    }
    return 1;
}

typedef struct {
    double psnr, mse;
    long   n, outside_n, outside_bad, inside_miss;
    int    maxerr, worst_x, worst_y;
} judged;

static judged judge(const uint8_t *img)
{
    const double radius = (H / 2.0) * tan(asin(1.0 / 3.0)) / tan(22.5 * PI_D / 180.0);
    judged j;
    double sse = 0;
    int x, y;
    memset(&j, 0, sizeof j);
    j.worst_x = j.worst_y = -1;
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            double dx = x + 0.5 - W / 2.0, dy = y + 0.5 - H / 2.0, r = sqrt(dx * dx + dy * dy);
            const uint8_t *f = img + 3 * ((size_t)y * W + (size_t)x);
            int ref[3] = { 0, 0, 0 }, k, hit = raycast(x, y, ref);
            if (r <= radius - 2.0) {
                if (!hit)
                    j.inside_miss++;
                for (k = 0; k < 3; k++) {
                    int e = abs((int)f[k] - ref[k]);
                    sse += (double)e * e;
                    if (e > j.maxerr) {
                        j.maxerr = e;
                        j.worst_x = x;
                        j.worst_y = y;
                    }
                }
                j.n++;
            } else if (r >= radius + 2.0) {
                j.outside_n++;
                if (f[0] | f[1] | f[2] || hit)
                    j.outside_bad++;
            }
        }
    }
    j.mse = j.n ? sse / (3.0 * (double)j.n) : 1e9;
    j.psnr = j.mse > 0 ? 10.0 * log10(255.0 * 255.0 / j.mse) : 99.0;
    return j;
}

static void check_judged(const char *what, const judged *j, double min_psnr, int max_levels)
{
    printf("sphere: %s: PSNR %.2f dB (bound >= %.0f), max error %d levels at (%d, %d) "
           "(bound <= %d), MSE %.4f over %ld pixels; %ld of %ld pixels outside not background\n",
           what, j->psnr, min_psnr, j->maxerr, j->worst_x, j->worst_y, max_levels, j->mse, j->n,
           j->outside_bad, j->outside_n);
    QT_CHECK(j->inside_miss == 0, "%ld judged pixels where the ray misses the sphere", j->inside_miss);
    QT_CHECK(j->n > 30000, "only %ld pixels judged", j->n);
    QT_CHECK(j->psnr >= min_psnr, "PSNR %.2f dB < %.0f", j->psnr, min_psnr);
    QT_CHECK(j->maxerr <= max_levels, "max error %d levels > %d", j->maxerr, max_levels);
    QT_CHECK(j->outside_bad == 0, "%ld pixels beyond 2 px outside the silhouette are not black",
             j->outside_bad);
}

int main(void)
{
    static uint8_t img[W * H * 3], dbl[W * H * 3];
    const double radius = (H / 2.0) * tan(asin(1.0 / 3.0)) / tan(22.5 * PI_D / 180.0);
    char err[256];
    qlsim_job job;
    judged j;
    int rc;

    printf("sphere: silhouette radius %.3f px; judged: pixel centres >= 2 px inside it\n", radius);
    rc = qlsim_job_init(&job, "sphere", NULL, err, sizeof err);
    qt_case("sphere scene: job");
    QT_CHECK(rc == 0, "job: %s", err);
    qt_end();
    if (rc != 0)
        return qt_summary();
    job.shading = QLS_SHADE_PHONG;
    job.width = W;
    job.height = H;
    job.format = QL_FMT_RGB888;

    /* The witness first: the double pipeline on the same tessellation
     * (the issue quotes about 58 dB and 3 levels for it). */
    qt_case("sphere: double pipeline (same 64x32 mesh) vs ray-cast true sphere");
    rc = qlsim_render_reference(&job, 0, 1, dbl, NULL, err, sizeof err);
    QT_CHECK(rc == 0, "reference render: %s", err);
    if (rc == 0) {
        j = judge(dbl);
        check_judged("double pipeline", &j, 52.0, 4);
    }
    qt_end();

    qt_case("sphere: fixed pipeline (qlight-sim --scene sphere --shading phong --size 256x256) "
            "vs ray-cast true sphere");
    rc = qlsim_render_fixed(&job, 0, 1, img, NULL, NULL, err, sizeof err);
    QT_CHECK(rc == 0, "render: %s", err);
    if (rc == 0) {
        j = judge(img);
        check_judged("fixed pipeline", &j, 48.0, 6);
    }
    qt_end();

    /* The same through the prepared equation (incremental Phong spans). */
    qt_case("sphere: fixed pipeline, prepared (qlight-sim ... --prepared) vs ray-cast true sphere");
    job.prepared = 1;
    rc = qlsim_render_fixed(&job, 0, 1, img, NULL, NULL, err, sizeof err);
    QT_CHECK(rc == 0, "render: %s", err);
    if (rc == 0) {
        j = judge(img);
        check_judged("fixed pipeline, prepared", &j, 48.0, 6);
    }
    qt_end();
    qlsim_job_free(&job);
    return qt_summary();
}
