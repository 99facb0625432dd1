/*
 * tests/panel_glass_cmp.c - compare the glass a `qlight-panel --emulate`
 * run wrote (PPM, native orientation) with the picture it rendered
 * (--dump-frame: RGB565 big-endian, W x H of the rotated picture).
 *
 *   panel_glass_cmp DUMP GLASS.ppm W H ROTATION
 *
 * Glass pixel (gx, gy) must show picture pixel (x, y) with rotation r
 * turning the picture r x 90 degrees clockwise (qlight/panel.h), RGB565
 * expanded to 8 bits by bit replication.  Exit 0 when every pixel matches.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv)
{
    FILE *f;
    int w, h, r, gw, gh, maxv, bad = 0;
    unsigned char *dump, *ppm;
    if (argc != 6) {
        fprintf(stderr, "usage: panel_glass_cmp DUMP GLASS.ppm W H ROTATION\n");
        return 2;
    }
    w = atoi(argv[3]);
    h = atoi(argv[4]);
    r = atoi(argv[5]);
    dump = malloc((size_t)w * h * 2);
    f = fopen(argv[1], "rb");
    if (!f || !dump || fread(dump, 2, (size_t)w * h, f) != (size_t)w * h) {
        fprintf(stderr, "panel_glass_cmp: cannot read %d x %d pixels from %s\n", w, h, argv[1]);
        return 1;
    }
    fclose(f);
    f = fopen(argv[2], "rb");
    if (!f || fscanf(f, "P6 %d %d %d", &gw, &gh, &maxv) != 3 || maxv != 255 || fgetc(f) == EOF) {
        fprintf(stderr, "panel_glass_cmp: %s is not a binary PPM\n", argv[2]);
        return 1;
    }
    if (gw != ((r & 1) ? h : w) || gh != ((r & 1) ? w : h)) {
        fprintf(stderr, "panel_glass_cmp: glass %dx%d does not fit a %dx%d picture at rotation %d\n", gw, gh, w, h, r);
        return 1;
    }
    ppm = malloc((size_t)gw * gh * 3);
    if (!ppm || fread(ppm, 3, (size_t)gw * gh, f) != (size_t)gw * gh) {
        fprintf(stderr, "panel_glass_cmp: %s is short\n", argv[2]);
        return 1;
    }
    fclose(f);
    for (int gy = 0; gy < gh; gy++)
        for (int gx = 0; gx < gw; gx++) {
            int x, y;
            unsigned v, r5, g6, b5;
            unsigned char want[3];
            const unsigned char *got = ppm + ((size_t)gy * gw + gx) * 3;
            switch (r) {
            case 0: x = gx; y = gy; break;
            case 1: x = gy; y = gw - 1 - gx; break;
            case 2: x = gw - 1 - gx; y = gh - 1 - gy; break;
            default: x = gh - 1 - gy; y = gx; break;
            }
            v = (unsigned)dump[((size_t)y * w + x) * 2] << 8 | dump[((size_t)y * w + x) * 2 + 1];
            r5 = v >> 11; g6 = (v >> 5) & 63u; b5 = v & 31u;
            want[0] = (unsigned char)(r5 << 3 | r5 >> 2);
            want[1] = (unsigned char)(g6 << 2 | g6 >> 4);
            want[2] = (unsigned char)(b5 << 3 | b5 >> 2);
            if (memcmp(got, want, 3) != 0 && bad++ < 3)
                fprintf(stderr, "  glass (%d,%d) = %u,%u,%u; picture (%d,%d) = %u,%u,%u\n", gx, gy, got[0], got[1],
                        got[2], x, y, want[0], want[1], want[2]);
        }
    if (bad) fprintf(stderr, "panel_glass_cmp: %d of %d glass pixels differ\n", bad, gw * gh);
    free(dump);
    free(ppm);
    return bad ? 1 : 0;
}
