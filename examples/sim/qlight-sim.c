/*
 * examples/sim/qlight-sim.c - the host simulator: render a scene to PPM.
 *
 *   qlight-sim [--scene sphere|teapot|torus|cube] [--obj FILE]
 *              [--shading flat|gouraud|phong] [--size WxH] [--band-lines N]
 *              [--format rgb565|rgb888|gray8] [--dither]
 *              [--specular phong|blinn] [--prepared] [--reference] [--diff FILE]
 *              [--frames N] [-o FILE]
 *
 * Exit status: 0 on success, 2 for a bad command line, 1 when rendering or
 * writing fails.  Messages name the flag and the accepted values.
 */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#include "ppm.h"
#include "scenes.h"
#include "sim.h"

#define PROG "qlight-sim"
#define MAX_SIZE 4096
#define MAX_FRAMES 100000
#define PATH_BUF 4096       /* file names, with the NUL */

static const char usage_text[] =
    "usage: " PROG " [options]\n"
    "Render a scene with the qlight fixed-point pipeline to a binary PPM (P6).\n"
    "\n"
    "  --scene NAME          sphere | teapot | torus | cube (default teapot)\n"
    "  --obj FILE            draw the mesh of an OBJ file, lit and framed like the scene\n"
    "  --shading MODE        flat | gouraud | phong (default: the scene's)\n"
    "  --size WxH            image size, 1..4096 each (default: the scene's)\n"
    "  --band-lines N        rows per band, N >= 1 (default 16)\n"
    "  --format FMT          rgb565 | rgb888 | gray8 (default rgb888)\n"
    "  --dither              4x4 ordered dither (rgb565, gray8)\n"
    "  --specular MODEL      phong | blinn (default: the scene's)\n"
    "  --prepared            light with the prepared equation (ql_shade_prepare: Gouraud\n"
    "                        vertices, Phong pixels) where it serves the scene\n"
    "  --reference           render through the double-precision pipeline instead\n"
    "  --diff FILE           also write a heat map of |fixed - reference| to FILE and\n"
    "                        print max, mean and PSNR over the covered pixels\n"
    "  --frames N            turntable: N frames, one turn; -o must hold a frame\n"
    "                        number pattern such as out/spin-%03d.ppm\n"
    "  -o FILE               output file (default out/SCENE.ppm; '-' is stdout)\n"
    "  -h, --help            this text\n";

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
static int usage_error(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, PROG ": ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n(" PROG " --help lists the options)\n");
    return 2;
}

typedef struct {
    const char *scene, *obj, *out, *diff;
    int shading;            /* -1: the scene's */
    int specular;           /* -1: the scene's */
    int width, height;      /* 0: the scene's */
    int band_lines;
    int format;
    int dither, reference, prepared;
    long frames;            /* 0: a single image */
} options;

static int parse_choice(const char *flag, const char *val, const char *const *names,
                        const int *values, int n, int *out)
{
    int i;
    char list[128] = "";
    for (i = 0; i < n; i++) {
        if (strcmp(val, names[i]) == 0) {
            *out = values[i];
            return 0;
        }
    }
    for (i = 0; i < n; i++) {
        strncat(list, names[i], sizeof list - strlen(list) - 1);
        if (i + 1 < n)
            strncat(list, ", ", sizeof list - strlen(list) - 1);
    }
    return usage_error("%s: unknown value '%s' (accepted: %s)", flag, val, list);
}

static int parse_int(const char *flag, const char *val, long lo, long hi, long *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(val, &end, 10);
    if (end == val || *end != 0 || errno != 0 || v < lo || v > hi)
        return usage_error("%s: '%s' is not a whole number in %ld..%ld", flag, val, lo, hi);
    *out = v;
    return 0;
}

static int parse_size(const char *val, int *w, int *h)
{
    char *end;
    const char *hs;
    long a, b;
    errno = 0;
    /* plain digits only: strtol alone takes ' 5' and '+5' */
    if (!isdigit((unsigned char)val[0]))
        goto bad;
    a = strtol(val, &end, 10);
    if (end == val || (*end != 'x' && *end != 'X'))
        goto bad;
    hs = end + 1;
    if (!isdigit((unsigned char)hs[0]))
        goto bad;
    b = strtol(hs, &end, 10);
    if (end == hs || *end != 0)
        goto bad;
    if (errno != 0)     /* beyond long */
        return usage_error("--size: '%s' is out of range (width and height 1..%d)", val, MAX_SIZE);
    if (a < 1 || b < 1 || a > MAX_SIZE || b > MAX_SIZE)
        return usage_error("--size: %ldx%ld is out of range (width and height 1..%d)", a, b,
                           MAX_SIZE);
    *w = (int)a;
    *h = (int)b;
    return 0;
bad:
    return usage_error("--size: '%s' is not WxH (e.g. 320x240)", val);
}

/* A frame pattern holds exactly one %d conversion (flags 0-9 allowed, a
 * field width of at most MAX_WIDTH), %% escapes.  0, -1 for a bad pattern,
 * -2 for a width that is too large. */
#define MAX_WIDTH 99
static int check_pattern(const char *p)
{
    int conv = 0;
    for (; *p; p++) {
        long width = 0;
        if (*p != '%')
            continue;
        p++;
        if (*p == '%')
            continue;
        while (*p >= '0' && *p <= '9') {
            if (width <= MAX_WIDTH)
                width = width * 10 + (*p - '0');
            p++;
        }
        if (*p != 'd')
            return -1;
        if (width > MAX_WIDTH)
            return -2;
        conv++;
    }
    return conv == 1 ? 0 : -1;
}

/* The file name of frame k: 0, or -1 when it does not fit n bytes. */
static int frame_name(char *buf, size_t n, const char *pattern, long frames, long k)
{
    int len;
    if (frames > 1) {
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
#endif
        len = snprintf(buf, n, pattern, (int)k);   /* checked by check_pattern: one %d */
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
    } else {
        len = snprintf(buf, n, "%s", pattern);
    }
    return len < 0 || (size_t)len >= n ? -1 : 0;
}

/* -o / --diff: a frame pattern whose width is sane, and file names (the
 * longest is the last frame's) that fit the path buffer. */
static int check_output(const char *flag, const char *pattern, long frames)
{
    char buf[PATH_BUF];
    long last = frames > 1 ? frames - 1 : 0;
    if (frames > 1) {
        int pc = check_pattern(pattern);
        if (pc == -2)
            return usage_error("--frames %ld: %s: the frame number's field width is too large "
                               "(at most %d)", frames, flag, MAX_WIDTH);
        if (pc != 0)
            return usage_error("--frames %ld: %s must be a pattern with one frame number "
                               "conversion, e.g. %s out/spin-%%03d.ppm", frames, flag, flag);
    }
    if (frame_name(buf, sizeof buf, pattern, frames, last) != 0) {
        if (frames > 1)
            return usage_error("%s: path too long: the name of frame %ld does not fit %d bytes",
                               flag, last, PATH_BUF - 1);
        return usage_error("%s: path too long (%zu bytes; at most %d)", flag, strlen(pattern),
                           PATH_BUF - 1);
    }
    return 0;
}

static int parse_args(int argc, char **argv, options *o)
{
    static const char *const shading_names[] = { "flat", "gouraud", "phong" };
    static const int shading_values[] = { QLS_SHADE_FLAT, QLS_SHADE_GOURAUD, QLS_SHADE_PHONG };
    static const char *const format_names[] = { "rgb565", "rgb888", "gray8" };
    static const int format_values[] = { QL_FMT_RGB565, QL_FMT_RGB888, QL_FMT_GRAY8 };
    static const char *const spec_names[] = { "phong", "blinn" };
    static const int spec_values[] = { QL_SPECULAR_PHONG, QL_SPECULAR_BLINN };
    static const char *const takes_value[] = {
        "--scene", "--obj", "--shading", "--size", "--band-lines", "--format",
        "--specular", "--diff", "--frames", "-o"
    };
    int i;

    memset(o, 0, sizeof *o);
    o->shading = -1;
    o->specular = -1;
    o->band_lines = 16;
    o->format = QL_FMT_RGB888;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *val = NULL;
        size_t k;
        int rc = 0, needs = 0;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            fputs(usage_text, stdout);
            exit(0);
        }
        for (k = 0; k < sizeof takes_value / sizeof takes_value[0]; k++)
            if (strcmp(a, takes_value[k]) == 0)
                needs = 1;
        if (needs) {
            if (i + 1 >= argc)
                return usage_error("%s needs a value", a);
            val = argv[++i];
        }
        if (strcmp(a, "--scene") == 0) {
            if (!qls_scene_by_name(val))
                return usage_error("--scene: unknown scene '%s' (accepted: sphere, teapot, "
                                   "torus, cube)", val);
            o->scene = val;
        } else if (strcmp(a, "--obj") == 0) {
            o->obj = val;
        } else if (strcmp(a, "--shading") == 0) {
            rc = parse_choice(a, val, shading_names, shading_values, 3, &o->shading);
        } else if (strcmp(a, "--size") == 0) {
            rc = parse_size(val, &o->width, &o->height);
        } else if (strcmp(a, "--band-lines") == 0) {
            long n;
            rc = parse_int(a, val, 1, 32767, &n);
            o->band_lines = (int)n;
        } else if (strcmp(a, "--format") == 0) {
            rc = parse_choice(a, val, format_names, format_values, 3, &o->format);
        } else if (strcmp(a, "--dither") == 0) {
            o->dither = 1;
        } else if (strcmp(a, "--specular") == 0) {
            rc = parse_choice(a, val, spec_names, spec_values, 2, &o->specular);
        } else if (strcmp(a, "--reference") == 0) {
            o->reference = 1;
        } else if (strcmp(a, "--prepared") == 0) {
            o->prepared = 1;
        } else if (strcmp(a, "--diff") == 0) {
            o->diff = val;
        } else if (strcmp(a, "--frames") == 0) {
            rc = parse_int(a, val, 1, MAX_FRAMES, &o->frames);
        } else if (strcmp(a, "-o") == 0) {
            o->out = val;
        } else if (a[0] == '-') {
            return usage_error("unknown option '%s'", a);
        } else {
            return usage_error("unexpected argument '%s' (options start with --)", a);
        }
        if (rc)
            return rc;
    }
    if (o->frames > 1 && !o->out)
        return usage_error("--frames %ld: -o must be a pattern with one frame number "
                           "conversion, e.g. -o out/spin-%%03d.ppm", o->frames);
    if (o->out && check_output("-o", o->out, o->frames) != 0)
        return 2;
    if (o->diff && check_output("--diff", o->diff, o->frames) != 0)
        return 2;
    if (o->out && o->diff && strcmp(o->out, "-") == 0 && strcmp(o->diff, "-") == 0)
        return usage_error("-o - and --diff -: only one image can go to stdout");
    return 0;
}

/* Create the file's own directory (one level, like `mkdir out`) when its
 * parent exists; failures are left to fopen, which names the file. */
static void make_parent_dir(const char *path)
{
    char buf[PATH_BUF];
    char *slash;
    size_t n = strlen(path);
    if (n >= sizeof buf || strcmp(path, "-") == 0)
        return;
    memcpy(buf, path, n + 1);
    slash = strrchr(buf, '/');
    if (!slash || slash == buf)
        return;
    *slash = 0;
    (void)mkdir(buf, 0777);
}

/* Whether the file can be created (or overwritten), checked before the
 * render so that a bad -o or --diff (a directory, a missing or read-only
 * directory, '') fails before anything is written or reported.  0, or -1
 * with errno set. */
static int check_creatable(const char *path)
{
    char dir[PATH_BUF];
    struct stat st;
    const char *slash;
    if (path[0] == 0) {
        errno = ENOENT;
        return -1;
    }
    if (stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            errno = EISDIR;
            return -1;
        }
        return access(path, W_OK);
    }
    if (errno != ENOENT)
        return -1;
    slash = strrchr(path, '/');
    if (!slash)
        return access(".", W_OK | X_OK);
    if (slash == path)
        return access("/", W_OK | X_OK);
    if ((size_t)(slash - path) >= sizeof dir) {
        errno = ENAMETOOLONG;
        return -1;
    }
    memcpy(dir, path, (size_t)(slash - path));
    dir[slash - path] = 0;
    return access(dir, W_OK | X_OK);
}

static double now_sec(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    options o;
    qlsim_job job;
    char err[512], out_default[256], path[PATH_BUF];
    uint8_t *img = NULL, *ref = NULL, *heat = NULL, *cov = NULL;
    int32_t *tri_f = NULL, *tri_r = NULL;
    size_t npix;
    long frames, k;
    int rc = parse_args(argc, argv, &o), status = 0;
    double t0;
    FILE *info;     /* the "wrote ..." lines: stderr when stdout carries an image */

    if (rc)
        return rc;
    /* beyond a file size limit (ulimit -f) a write fails with EFBIG and the
     * message names the file, instead of the signal killing the process */
    (void)signal(SIGXFSZ, SIG_IGN);
    info = (o.out && strcmp(o.out, "-") == 0) || (o.diff && strcmp(o.diff, "-") == 0) ? stderr
                                                                                       : stdout;
    if (qlsim_job_init(&job, o.scene, o.obj, err, sizeof err) != 0) {
        fprintf(stderr, PROG ": %s\n", err);
        return 1;
    }
    if (o.shading >= 0)
        job.shading = (qls_shading)o.shading;
    if (o.specular >= 0)
        job.specular = (ql_specular_model)o.specular;
    if (o.width > 0) {
        job.width = o.width;
        job.height = o.height;
    }
    job.band_lines = o.band_lines;
    job.format = (ql_format)o.format;
    job.dither = o.dither;
    job.prepared = o.prepared;
    if (!o.out) {
        int n = snprintf(out_default, sizeof out_default, "out/%s.ppm", job.def->name);
        if (n < 0 || (size_t)n >= sizeof out_default) {
            fprintf(stderr, PROG ": the default output name for '%s' is too long\n", job.def->name);
            qlsim_job_free(&job);
            return 1;
        }
        o.out = out_default;
    }

    npix = (size_t)job.width * (size_t)job.height;
    img = malloc(npix * 3);
    if (o.diff || o.reference)
        ref = malloc(npix * 3);
    if (o.diff) {
        heat = malloc(npix * 3);
        cov = malloc(npix);
        tri_f = malloc(npix * sizeof *tri_f);
        tri_r = malloc(npix * sizeof *tri_r);
    }
    if (!img || ((o.diff || o.reference) && !ref) || (o.diff && (!heat || !cov || !tri_f || !tri_r))) {
        fprintf(stderr, PROG ": out of memory for a %dx%d image\n", job.width, job.height);
        status = 1;
        goto done;
    }

    frames = o.frames > 1 ? o.frames : 1;
    {
        const char *outs[2] = { o.out, o.diff };
        int j;
        for (j = 0; j < 2; j++) {
            if (!outs[j] || strcmp(outs[j], "-") == 0)
                continue;
            if (frame_name(path, sizeof path, outs[j], frames, 0) != 0) {
                fprintf(stderr, PROG ": %s: path too long\n", j ? "--diff" : "-o");
                status = 1;
                goto done;
            }
            make_parent_dir(path);
            if (check_creatable(path) != 0) {
                if (path[0] == 0)
                    fprintf(stderr, PROG ": %s '': cannot create: empty file name\n", j ? "--diff" : "-o");
                else
                    fprintf(stderr, PROG ": %s: cannot create: %s\n", path, strerror(errno));
                status = 1;
                goto done;
            }
        }
    }
    t0 = now_sec();
    for (k = 0; k < frames; k++) {
        const uint8_t *shown;
        double t1 = now_sec();
        if (!o.reference || o.diff) {
            if (qlsim_render_fixed(&job, (unsigned)k, (unsigned)frames, img, cov, tri_f, err,
                                   sizeof err) != 0) {
                fprintf(stderr, PROG ": %s\n", err);
                status = 1;
                goto done;
            }
        }
        if (o.reference || o.diff) {
            if (qlsim_render_reference(&job, (unsigned)k, (unsigned)frames, ref, tri_r, err,
                                       sizeof err) != 0) {
                fprintf(stderr, PROG ": %s\n", err);
                status = 1;
                goto done;
            }
        }
        shown = o.reference ? ref : img;
        if (frame_name(path, sizeof path, o.out, frames, k) != 0) {
            fprintf(stderr, PROG ": -o: frame %ld: path too long\n", k);
            status = 1;
            goto done;
        }
        make_parent_dir(path);
        if (ql_ppm_write(path, job.width, job.height, shown, "qlight-sim", err, sizeof err) != 0) {
            fprintf(stderr, PROG ": %s\n", err);
            status = 1;
            goto done;
        }
        if (strcmp(path, "-") != 0)
            fprintf(info, "wrote %s: %s %dx%d %s %s%s%s%s in %.1f ms\n", path, o.obj ? o.obj : job.def->name,
                   job.width, job.height, qlsim_shading_name(job.shading),
                   qlsim_format_name(job.format), job.dither ? " dithered" : "",
                   job.prepared && !o.reference ? " prepared" : "",
                   o.reference ? " (double reference)" : "", (now_sec() - t1) * 1e3);
        if (o.diff) {
            /* statistics over the pixels both pipelines covered, and over
             * those where both chose the same triangle */
            size_t i;
            long n = 0, same = 0;
            int maxd = 0, maxs = 0, c;
            double sum = 0, sse = 0, sums = 0, sses = 0;
            uint8_t *mask = cov;
            for (i = 0; i < npix; i++) {
                int d = 0;
                if (!(cov[i] && tri_r[i] >= 0)) {
                    mask[i] = 0;
                    continue;
                }
                mask[i] = 1;
                n++;
                for (c = 0; c < 3; c++) {
                    int e = abs((int)img[3 * i + c] - (int)ref[3 * i + c]);
                    d = e > d ? e : d;
                    sum += e;
                    sse += (double)e * e;
                    if (tri_f[i] == tri_r[i]) {
                        sums += e;
                        sses += (double)e * e;
                    }
                }
                maxd = d > maxd ? d : maxd;
                if (tri_f[i] == tri_r[i]) {
                    same++;
                    maxs = d > maxs ? d : maxs;
                }
            }
            ql_ppm_heatmap(job.width, job.height, img, ref, mask, 8, heat);
            if (frame_name(path, sizeof path, o.diff, frames, k) != 0) {
                fprintf(stderr, PROG ": --diff: frame %ld: path too long\n", k);
                status = 1;
                goto done;
            }
            make_parent_dir(path);
            if (ql_ppm_write(path, job.width, job.height, heat, "qlight-sim |fixed - reference|",
                             err, sizeof err) != 0) {
                fprintf(stderr, PROG ": %s\n", err);
                status = 1;
                goto done;
            }
            if (n > 0) {
                double mse = sse / (3.0 * (double)n), mses = same ? sses / (3.0 * (double)same) : 0;
                fprintf(info, "wrote %s: |fixed - reference| over %ld covered pixels: max %d, mean %.4f, "
                       "PSNR %.2f dB\n", path, n, maxd, sum / (3.0 * (double)n),
                       mse > 0 ? 10.0 * log10(255.0 * 255.0 / mse) : HUGE_VAL);
                fprintf(info, "  same triangle at %ld pixels: max %d, mean %.4f, PSNR %.2f dB; "
                       "triangle differs at %ld\n", same, maxs,
                       same ? sums / (3.0 * (double)same) : 0.0,
                       mses > 0 ? 10.0 * log10(255.0 * 255.0 / mses) : HUGE_VAL, n - same);
            } else {
                fprintf(info, "wrote %s: no pixel covered by both pipelines\n", path);
            }
        }
    }
    if (frames > 1)
        fprintf(info, "%ld frames in %.1f ms\n", frames, (now_sec() - t0) * 1e3);
done:
    free(img);
    free(ref);
    free(heat);
    free(cov);
    free(tri_f);
    free(tri_r);
    qlsim_job_free(&job);
    return status;
}
