/*
 * tests/test_regress_raster.c - regressions found by tests/fuzz/fuzz_raster.
 *
 * 1. ql_band_fill_rect (and ql_band_put, ql_band_clear through it) with x0
 *    near INT32_MAX: src/pack.c packs the row's four dither phases as
 *    ql__pack(&v, c, x0 + k, y) for k = 0..3 before clipping x0 to the
 *    width, so x0 = INT32_MAX - 1 overflows a signed int (undefined
 *    behaviour; UBSan: "signed integer overflow: 2147483646 + 2").  raster.h:
 *    "No function here writes outside ... whatever the input ... any int32
 *    values"; qlight.h: no undefined behaviour.  Input:
 *    tests/fuzz/crashes/fuzz_raster-fill-rect-x-overflow.
 *    The UB itself is caught by the sanitizer groups of `make test` and
 *    `make test-sanitize-gcc`; every build checks that nothing is written.
 * 2. ql_raster_rows of a triangle below the screen: "[*row0, *row1) ...
 *    clipped to [0, height)", but row0 = row1 = the first row of the
 *    triangle (e.g. [1171, 1171) for a 25-row screen) was returned: empty,
 *    but not clipped (a caller storing rows in int16_t, or indexing per-row
 *    tables by row0, goes out of range).  Input:
 *    tests/fuzz/crashes/fuzz_raster-rows-below-screen.
 */
#include <stdio.h>
#include <string.h>
#include <qlight/raster.h>
#include "qtest.h"

int main(void)
{
    static const ql_format fmts[] = { QL_FMT_RGB565, QL_FMT_RGB565_BE, QL_FMT_RGB888, QL_FMT_GRAY8 };
    static const int32_t xs[] = { INT32_MAX, INT32_MAX - 1, INT32_MAX - 2, INT32_MAX - 3, 32767, 16 };
    qt_case("regress: ql_band_fill_rect / ql_band_put with x0 near INT32_MAX (no overflow, nothing written)");
    for (unsigned f = 0; f < 4; f++)
        for (int dither = 0; dither < 2; dither++) {
            uint16_t buf[16 * 4 * 2];
            ql_band b;
            memset(buf, 0x5C, sizeof buf);
            QT_CHECK(ql_band_init(&b, fmts[f], 16, 4, 0, 4, buf, NULL) == 0, "band");
            b.dither = dither != 0;
            ql_rgb c = { QL_FIX_ONE, QL_FIX_ONE / 3, 0 };
            for (unsigned i = 0; i < sizeof xs / sizeof xs[0]; i++) {
                ql_band_fill_rect(&b, xs[i], 0, INT32_MAX, 4, c);
                ql_band_fill_rect(&b, xs[i], INT32_MIN, xs[i], INT32_MAX, c);
                ql_band_put(&b, xs[i], 1, c);
            }
            uint16_t ref[16 * 4 * 2];
            memset(ref, 0x5C, sizeof ref);
            QT_CHECK(memcmp(buf, ref, sizeof buf) == 0, "format %u: pixels written right of the screen", f);
        }
    qt_end();

    qt_case("regress: ql_raster_rows stays within [0, height] for triangles above, below and across the screen");
    {
        static const int32_t ys[][3] = {
            { 20000, 20016, 20100 }, { 25 * 16, 25 * 16 + 1, 30 * 16 }, { -500, -100, -17 },
            { INT32_MAX, INT32_MAX - 5, INT32_MAX }, { INT32_MIN, INT32_MIN, INT32_MIN + 9 }, { INT32_MIN, 0, INT32_MAX },
        };
        for (unsigned i = 0; i < sizeof ys / sizeof ys[0]; i++) {
            ql_raster_vertex v[3];
            memset(v, 0, sizeof v);
            for (int k = 0; k < 3; k++) { v[k].y = ys[i][k]; v[k].x = 16 * k; }
            int32_t r0 = -7, r1 = -7;
            ql_raster_rows(&v[0], &v[1], &v[2], 25, &r0, &r1);
            QT_CHECK(r0 >= 0 && r0 <= 25 && r1 >= r0 && r1 <= 25, "y %d..%d: rows [%d, %d) outside [0, 25]", ys[i][0], ys[i][2], r0, r1);
        }
    }
    qt_end();
    return qt_summary();
}
