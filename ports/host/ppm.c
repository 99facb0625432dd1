/*
 * ports/host/ppm.c - PPM/PGM writer and reader, RGB888 display conversion.
 */
#include "ppm.h"
#include "pathmsg.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <qlight/raster.h>

#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
static int fail(char *err, size_t errlen, int code, const char *path, const char *fmt, ...)
{
    if (err && errlen > 0) {
        char msg[320] = ": ";
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg + 2, sizeof msg - 2, fmt, ap);
        va_end(ap);
        ql_path_msg(err, errlen, path, msg);
    }
    return code;
}

int ql_ppm_write(const char *path, int w, int h, const uint8_t *rgb,
                 const char *comment, char *err, size_t errlen)
{
    FILE *f;
    int to_stdout, regular = 0;
    size_t n;

    if (!path)
        return fail(err, errlen, QL_PPM_EARG, path, "no file name");
    if (w <= 0 || h <= 0 || !rgb)
        return fail(err, errlen, QL_PPM_EARG, path, "bad image (%dx%d%s)", w, h,
                    rgb ? "" : ", no pixels");
    if ((size_t)w > (SIZE_MAX / 3) / (size_t)h)
        return fail(err, errlen, QL_PPM_EARG, path, "image too large (%dx%d)", w, h);
    to_stdout = strcmp(path, "-") == 0;
    f = to_stdout ? stdout : fopen(path, "wb");
    if (!f)
        return fail(err, errlen, QL_PPM_EIO, path, "cannot create: %s", strerror(errno));
    /* A file that cannot be written completely is removed again, but only
     * a plain one: not a device or a pipe (/dev/full stays), and not one
     * reached through a symbolic link or with other hard links (removing
     * the name would leave the truncated data behind another name). */
    if (!to_stdout) {
        struct stat st, ln;
        regular = fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && st.st_nlink == 1 &&
                  lstat(path, &ln) == 0 && S_ISREG(ln.st_mode) && ln.st_dev == st.st_dev &&
                  ln.st_ino == st.st_ino;
    }
    if (comment && strchr(comment, '\n') == NULL)
        fprintf(f, "P6\n# %s\n%d %d\n255\n", comment, w, h);
    else
        fprintf(f, "P6\n%d %d\n255\n", w, h);
    n = (size_t)w * (size_t)h * 3u;
    errno = 0;
    if (fwrite(rgb, 1, n, f) != n || fflush(f) != 0 || ferror(f)) {
        int e = errno;
        if (!to_stdout)
            fclose(f);
        if (regular && remove(path) == 0)
            return fail(err, errlen, QL_PPM_EIO, path, "write failed: %s (incomplete file removed)",
                        e ? strerror(e) : "I/O error");
        return fail(err, errlen, QL_PPM_EIO, path, "write failed: %s", e ? strerror(e) : "I/O error");
    }
    if (!to_stdout && fclose(f) != 0) {
        int e = errno;
        if (regular && remove(path) == 0)
            return fail(err, errlen, QL_PPM_EIO, path, "close failed: %s (incomplete file removed)",
                        strerror(e));
        return fail(err, errlen, QL_PPM_EIO, path, "close failed: %s", strerror(e));
    }
    return QL_PPM_OK;
}

/* Skip whitespace and '#' comments (to the end of the line). */
static int skip_space(FILE *f)
{
    int c;
    for (;;) {
        c = getc(f);
        if (c == '#') {
            while ((c = getc(f)) != EOF && c != '\n' && c != '\r')
                ;
            if (c == EOF)
                return EOF;
        } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
            continue;
        } else {
            return c;
        }
    }
}

/* A decimal header field; -1 when missing, -2 when too large. */
static long read_field(FILE *f)
{
    long v = 0;
    int c = skip_space(f);
    if (c < '0' || c > '9')
        return -1;
    while (c >= '0' && c <= '9') {
        if (v > 100000000L)
            return -2;
        v = v * 10 + (c - '0');
        c = getc(f);
    }
    /* exactly one whitespace byte ends a field (the last one before the raster) */
    if (c != ' ' && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f')
        return c == EOF ? -1 : -3;
    return v;
}

int ql_ppm_read(const char *path, ql_ppm_image *img, char *err, size_t errlen)
{
    FILE *f;
    int c0, c1, channels;
    long w, h, maxval;
    size_t npix, nbytes, got, i;
    uint8_t *data, *rgb;
    static const char *const field_name[3] = { "width", "height", "maxval" };
    long *fields[3];

    if (!img)
        return fail(err, errlen, QL_PPM_EARG, path, "no image");
    memset(img, 0, sizeof *img);
    if (!path)
        return fail(err, errlen, QL_PPM_EARG, path, "no file name");
    f = fopen(path, "rb");
    if (!f)
        return fail(err, errlen, QL_PPM_EIO, path, "cannot open: %s", strerror(errno));
    c0 = getc(f);
    c1 = getc(f);
    if (c0 != 'P' || (c1 != '6' && c1 != '5')) {
        fclose(f);
        return fail(err, errlen, QL_PPM_EFORMAT, path,
                    "not a binary PPM/PGM file (magic must be P6 or P5)");
    }
    {
        /* the magic ends in whitespace (or a comment): "P61 1 255" is not P6 */
        int c2 = getc(f);
        if (c2 != ' ' && c2 != '\t' && c2 != '\n' && c2 != '\r' && c2 != '\v' && c2 != '\f' && c2 != '#') {
            fclose(f);
            return fail(err, errlen, QL_PPM_EFORMAT, path,
                        "not a binary PPM/PGM file (no whitespace after the magic P%c)", c1);
        }
        ungetc(c2, f);
    }
    channels = c1 == '6' ? 3 : 1;
    fields[0] = &w;
    fields[1] = &h;
    fields[2] = &maxval;
    for (i = 0; i < 3; i++) {
        long v = read_field(f);
        if (v < 0) {
            fclose(f);
            return fail(err, errlen, QL_PPM_EFORMAT, path, "bad or missing %s in the header",
                        field_name[i]);
        }
        *fields[i] = v;
    }
    if (w <= 0 || h <= 0 || w > 65535 || h > 65535) {
        fclose(f);
        return fail(err, errlen, QL_PPM_EFORMAT, path, "unsupported size %ldx%ld", w, h);
    }
    if (maxval < 1 || maxval > 255) {
        fclose(f);
        return fail(err, errlen, QL_PPM_EFORMAT, path,
                    "unsupported maxval %ld (only 1..255: one byte a sample)", maxval);
    }
    npix = (size_t)w * (size_t)h;
    nbytes = npix * (size_t)channels;
    /* The pixels are read into a buffer that grows as they arrive, so a
     * short file whose header claims a huge image is reported as truncated
     * without first allocating what the header claims (up to 12 GB). */
    {
        size_t cap = nbytes < ((size_t)1 << 20) ? nbytes : ((size_t)1 << 20);
        data = malloc(cap);
        got = 0;
        while (data) {
            got += fread(data + got, 1, cap - got, f);
            if (got < cap || cap == nbytes)
                break;                      /* end of file, or all pixels */
            {
                size_t ncap = cap > nbytes / 2 ? nbytes : 2 * cap;
                uint8_t *nd = realloc(data, ncap);
                if (!nd) {
                    free(data);
                    data = NULL;
                    break;
                }
                data = nd;
                cap = ncap;
            }
        }
    }
    fclose(f);
    if (data && got != nbytes) {
        free(data);
        return fail(err, errlen, QL_PPM_EFORMAT, path, "truncated: %zu of %zu pixel bytes",
                    got, nbytes);
    }
    rgb = channels == 3 ? data : malloc(npix * 3u);
    if (!data || !rgb) {
        free(data);
        if (rgb != data)
            free(rgb);
        return fail(err, errlen, QL_PPM_ENOMEM, path, "out of memory");
    }
    for (i = 0; i < nbytes; i++) {
        if (data[i] > maxval) {
            int sample = data[i];
            free(data);
            if (rgb != data)
                free(rgb);
            return fail(err, errlen, QL_PPM_EFORMAT, path,
                        "sample %d at byte %zu exceeds maxval %ld", sample, i, maxval);
        }
    }
    if (channels == 1) {
        for (i = 0; i < npix; i++)
            rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = data[i];
        free(data);
    }
    img->width = (int)w;
    img->height = (int)h;
    img->maxval = (int)maxval;
    img->channels = channels;
    img->rgb = rgb;
    return QL_PPM_OK;
}

void ql_ppm_free(ql_ppm_image *img)
{
    if (img) {
        free(img->rgb);
        memset(img, 0, sizeof *img);
    }
}

int ql_ppm_from_pixels(int format, const void *pixels, size_t stride,
                       int w, int h, uint8_t *rgb)
{
    int x, y;
    unsigned bpp;
    if (!pixels || !rgb || w < 0 || h < 0)
        return QL_PPM_EARG;
    bpp = ql_format_bytes((ql_format)format);
    if (bpp == 0)
        return QL_PPM_EARG;
    if (stride == 0)
        stride = (size_t)w * bpp;
    for (y = 0; y < h; y++) {
        const uint8_t *row = (const uint8_t *)pixels + (size_t)y * stride;
        uint8_t *o = rgb + (size_t)y * (size_t)w * 3u;
        for (x = 0; x < w; x++, o += 3)
            ql_pixel_rgb888((ql_format)format, row + (size_t)x * bpp, o);
    }
    return QL_PPM_OK;
}

void ql_ppm_heatmap(int w, int h, const uint8_t *a, const uint8_t *b,
                    const uint8_t *mask, int full, uint8_t *out)
{
    /* black -> blue -> green -> yellow -> red -> white */
    static const uint8_t ramp[6][3] = {
        { 0, 0, 0 }, { 0, 0, 255 }, { 0, 255, 0 }, { 255, 255, 0 }, { 255, 0, 0 }, { 255, 255, 255 }
    };
    size_t i, n = (size_t)(w > 0 ? w : 0) * (size_t)(h > 0 ? h : 0);
    if (full < 1)
        full = 1;
    for (i = 0; i < n; i++) {
        int d = 0, k;
        uint8_t *o = out + 3 * i;
        if (mask && !mask[i]) {
            o[0] = o[1] = o[2] = 40;
            continue;
        }
        for (k = 0; k < 3; k++) {
            int e = abs((int)a[3 * i + k] - (int)b[3 * i + k]);
            if (e > d)
                d = e;
        }
        if (d == 0) {
            o[0] = o[1] = o[2] = 0;
        } else if (d >= full) {
            o[0] = o[1] = o[2] = 255;
        } else {
            /* 1 level is already visible (blue); full levels reach white */
            double t = 1.0 + 4.0 * (double)(d - 1) / (double)(full > 1 ? full - 1 : 1);
            int s = (int)t;
            double f = t - s;
            if (s >= 5) {
                s = 4;
                f = 1.0;
            }
            for (k = 0; k < 3; k++)
                o[k] = (uint8_t)(ramp[s][k] + f * (ramp[s + 1][k] - ramp[s][k]) + 0.5);
        }
    }
}
