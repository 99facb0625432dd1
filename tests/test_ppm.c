/*
 * tests/test_ppm.c - ports/host/ppm: writer, reader, display conversion.
 *
 * Round trip of random images; hand-made P5/P6 headers with comments and
 * odd whitespace; every reader error names the file and the problem;
 * RGB565 (both byte orders) and GRAY8 conversion against the formulas of
 * raster.h written out again here (r8 = r5 << 3 | r5 >> 2, ...), over all
 * 65536 RGB565 values.  (netpbm's own reading of the simulator's files is
 * tests/test_ppm.sh.)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include "qtest.h"
#include "ppm.h"
#include <qlight/raster.h>

static char dir[] = "/tmp/qlight-test-ppm-XXXXXX";

static void path_of(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
}

static void write_raw(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (f) {
        fwrite(data, 1, n, f);
        fclose(f);
    }
}

static void expect_error(const char *name, const char *content, size_t len, int code,
                         const char *text)
{
    char path[512], err[512];
    ql_ppm_image img;
    int rc;
    path_of(path, sizeof path, name);
    write_raw(path, content, len);
    rc = ql_ppm_read(path, &img, err, sizeof err);
    QT_CHECK(rc == code, "%s: rc %d, want %d (%s)", name, rc, code, err);
    QT_CHECK(strstr(err, path) == err, "%s: message '%s' does not start with the file name", name,
             err);
    QT_CHECK(strstr(err, text) != NULL, "%s: message '%s' lacks '%s'", name, err, text);
    QT_CHECK(img.rgb == NULL && img.width == 0, "%s: image not zeroed on failure", name);
}

int main(void)
{
    char path[512], err[512];
    qt_rng rng = { 0x5eed0001u };
    int i;

    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }

    qt_case("ppm: write then read back, random sizes and pixels");
    for (i = 0; i < 20; i++) {
        int w = qt_range(&rng, 1, 70), h = qt_range(&rng, 1, 50), k;
        size_t n = (size_t)w * (size_t)h * 3;
        uint8_t *px = malloc(n);
        ql_ppm_image img;
        for (k = 0; k < (int)n; k++)
            px[k] = (uint8_t)qt_u32(&rng);
        path_of(path, sizeof path, "rt.ppm");
        QT_CHECK(ql_ppm_write(path, w, h, px, i & 1 ? "a comment" : NULL, err, sizeof err) == 0,
                 "write: %s", err);
        QT_CHECK(ql_ppm_read(path, &img, err, sizeof err) == 0, "read: %s", err);
        QT_CHECK(img.width == w && img.height == h && img.maxval == 255 && img.channels == 3,
                 "header %dx%d maxval %d ch %d, want %dx%d", img.width, img.height, img.maxval,
                 img.channels, w, h);
        QT_CHECK(img.rgb && memcmp(img.rgb, px, n) == 0, "pixels differ (%dx%d)", w, h);
        ql_ppm_free(&img);
        free(px);
    }
    qt_end();

    qt_case("ppm: P5 and P6 with comments and mixed whitespace");
    {
        static const char p5[] = "P5\n# made by hand\n3 # width\n 2\n#max\n200\n\x01\x02\x03\x04\x05\xc8";
        static const char p6[] = "P6 1\t1 255\r\x0a\x0b\x0c";
        ql_ppm_image img;
        path_of(path, sizeof path, "g.pgm");
        write_raw(path, p5, sizeof p5 - 1);
        QT_CHECK(ql_ppm_read(path, &img, err, sizeof err) == 0, "P5: %s", err);
        QT_CHECK(img.width == 3 && img.height == 2 && img.maxval == 200 && img.channels == 1,
                 "P5 header %dx%d maxval %d", img.width, img.height, img.maxval);
        QT_CHECK(img.rgb && img.rgb[0] == 1 && img.rgb[1] == 1 && img.rgb[2] == 1 &&
                     img.rgb[15] == 200 && img.rgb[17] == 200,
                 "P5 grey not expanded to RGB");
        ql_ppm_free(&img);
        path_of(path, sizeof path, "c.ppm");
        write_raw(path, p6, sizeof p6 - 1);
        QT_CHECK(ql_ppm_read(path, &img, err, sizeof err) == 0, "P6: %s", err);
        QT_CHECK(img.rgb && img.rgb[0] == 0x0a && img.rgb[1] == 0x0b && img.rgb[2] == 0x0c,
                 "P6 pixel after a CR separator");
        ql_ppm_free(&img);
    }
    qt_end();

    qt_case("ppm: reader errors name the file and the problem");
    expect_error("magic.ppm", "P3\n1 1\n255\n0 0 0\n", 16, QL_PPM_EFORMAT, "magic must be P6 or P5");
    expect_error("empty.ppm", "", 0, QL_PPM_EFORMAT, "magic");
    expect_error("nowidth.ppm", "P6\n# c\n", 7, QL_PPM_EFORMAT, "missing width");
    expect_error("noheight.ppm", "P6 4 x", 6, QL_PPM_EFORMAT, "missing height");
    expect_error("maxval.ppm", "P6 1 1 300\n\0\0\0", 14, QL_PPM_EFORMAT, "unsupported maxval 300");
    expect_error("zero.ppm", "P6 0 1 255\n", 11, QL_PPM_EFORMAT, "unsupported size 0x1");
    expect_error("short.ppm", "P6 2 2 255\n\1\2\3\4\5", 16, QL_PPM_EFORMAT, "truncated: 5 of 12");
    expect_error("big.pgm", "P5 2 1 100\n\1\x65", 13, QL_PPM_EFORMAT, "exceeds maxval 100");
    expect_error("p61.ppm", "P61 1 255\n\0\0\0", 13, QL_PPM_EFORMAT, "no whitespace after the magic P6");
    {
        /* A 20-byte file whose header claims 65535 x 65535: truncated, found
         * without first allocating the 12.9 GB the header claims (checked in
         * a child limited to 1 GB of address space; sanitizer builds reserve
         * more than that for themselves, so they check the message only). */
        static const char hdr[] = "P6 65535 65535 255\n\1";
        int limited = 1;
#if defined(__SANITIZE_ADDRESS__)
        limited = 0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
        limited = 0;
#endif
#endif
        path_of(path, sizeof path, "huge.ppm");
        write_raw(path, hdr, sizeof hdr - 1);
        if (limited) {
            pid_t pid = fork();
            int st = 0;
            if (pid == 0) {
                struct rlimit rl = { (rlim_t)1 << 30, (rlim_t)1 << 30 };
                ql_ppm_image img;
                char e[256];
                int rc;
                setrlimit(RLIMIT_AS, &rl);
                rc = ql_ppm_read(path, &img, e, sizeof e);
                _exit(rc == QL_PPM_EFORMAT && strstr(e, "truncated: 1 of 12884508675") ? 0 : 1);
            }
            QT_CHECK(pid > 0 && waitpid(pid, &st, 0) == pid && WIFEXITED(st) && WEXITSTATUS(st) == 0,
                     "a huge header in a 20-byte file under a 1 GB limit: child status %d", st);
        } else {
            ql_ppm_image img;
            QT_CHECK(ql_ppm_read(path, &img, err, sizeof err) == QL_PPM_EFORMAT &&
                         strstr(err, "truncated: 1 of 12884508675") != NULL, "huge header: '%s'", err);
        }
    }
    {
        ql_ppm_image img;
        path_of(path, sizeof path, "missing.ppm");
        QT_CHECK(ql_ppm_read(path, &img, err, sizeof err) == QL_PPM_EIO, "missing file: %s", err);
        QT_CHECK(strstr(err, "missing.ppm: cannot open: No such file") != NULL, "message '%s'", err);
        path_of(path, sizeof path, "no/such/dir/x.ppm");
        QT_CHECK(ql_ppm_write(path, 1, 1, (const uint8_t *)"abc", NULL, err, sizeof err) ==
                     QL_PPM_EIO, "write into a missing dir");
        QT_CHECK(strstr(err, "x.ppm: cannot create: No such file") != NULL, "message '%s'", err);
        QT_CHECK(ql_ppm_write(path, 0, 1, (const uint8_t *)"abc", NULL, err, sizeof err) ==
                     QL_PPM_EARG && strstr(err, "bad image (0x1)"), "size 0: '%s'", err);
    }
    {
        /* a path longer than the message: shortened from the front, the reason kept */
        ql_ppm_image img;
        char longp[700], small[96];
        const char *want = "/x.ppm: cannot open: No such file or directory";
        memset(longp, 'd', sizeof longp);
        memcpy(longp, "/nonexistent/", 13);
        memcpy(longp + sizeof longp - 7, "/x.ppm", 7);
        QT_CHECK(ql_ppm_read(longp, &img, small, sizeof small) == QL_PPM_EIO && strncmp(small, "...", 3) == 0 &&
                     strcmp(small + strlen(small) - strlen(want), want) == 0, "long path: '%s'", small);
        /* a buffer too small for the reason as well: cut, the name first */
        QT_CHECK(ql_ppm_read(longp, &img, small, 40) == QL_PPM_EIO && strlen(small) == 39 &&
                     strncmp(small, longp, 39) == 0, "small buffer: '%s'", small);
    }
    qt_end();

    qt_case("ppm: RGB565 (native, BE), RGB888, GRAY8 to RGB888, all 65536 RGB565 values");
    {
        static uint16_t native[65536];
        static uint8_t be[65536 * 2], out[65536 * 3], out_be[65536 * 3];
        uint8_t g[256], gout[256 * 3], rgb[6] = { 1, 2, 3, 250, 251, 252 }, rout[6];
        long bad = 0;
        unsigned v;
        for (v = 0; v < 65536; v++) {
            native[v] = (uint16_t)v;
            be[2 * v] = (uint8_t)(v >> 8);
            be[2 * v + 1] = (uint8_t)v;
        }
        QT_CHECK(ql_ppm_from_pixels(QL_FMT_RGB565, native, 0, 256, 256, out) == 0, "rgb565");
        QT_CHECK(ql_ppm_from_pixels(QL_FMT_RGB565_BE, be, 512, 256, 256, out_be) == 0, "rgb565be");
        for (v = 0; v < 65536; v++) {
            unsigned r5 = v >> 11, g6 = (v >> 5) & 63, b5 = v & 31;
            uint8_t want[3];
            want[0] = (uint8_t)((r5 << 3) | (r5 >> 2));
            want[1] = (uint8_t)((g6 << 2) | (g6 >> 4));
            want[2] = (uint8_t)((b5 << 3) | (b5 >> 2));
            if (memcmp(out + 3 * v, want, 3) != 0 || memcmp(out_be + 3 * v, want, 3) != 0)
                bad++;
        }
        QT_CHECK(bad == 0, "%ld RGB565 values converted wrongly", bad);
        QT_CHECK(out[3 * 0xFFFF] == 255 && out[3 * 0xFFFF + 1] == 255 && out[3 * 0xFFFF + 2] == 255,
                 "white is not 255");
        for (v = 0; v < 256; v++)
            g[v] = (uint8_t)v;
        QT_CHECK(ql_ppm_from_pixels(QL_FMT_GRAY8, g, 16, 16, 16, gout) == 0, "gray8");
        for (v = 0; v < 256; v++)
            QT_CHECK(gout[3 * v] == v && gout[3 * v + 1] == v && gout[3 * v + 2] == v, "grey %u", v);
        QT_CHECK(ql_ppm_from_pixels(QL_FMT_RGB888, rgb, 6, 2, 1, rout) == 0 &&
                     memcmp(rgb, rout, 6) == 0, "rgb888 copy");
        QT_CHECK(ql_ppm_from_pixels(99, rgb, 6, 2, 1, rout) == QL_PPM_EARG, "unknown format accepted");
    }
    qt_end();

    /* leave nothing behind */
    {
        static const char *const names[] = { "rt.ppm", "g.pgm", "c.ppm", "magic.ppm", "empty.ppm",
                                             "nowidth.ppm", "noheight.ppm", "maxval.ppm",
                                             "zero.ppm", "short.ppm", "big.pgm" };
        size_t k;
        for (k = 0; k < sizeof names / sizeof names[0]; k++) {
            path_of(path, sizeof path, names[k]);
            unlink(path);
        }
        rmdir(dir);
    }
    return qt_summary();
}
