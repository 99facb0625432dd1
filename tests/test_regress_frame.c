/*
 * tests/test_regress_frame.c - QL_FRAME_BAND_COUNT for band heights near
 * INT32_MAX.
 *
 * frame.h: "a value above H means one band"; the macro computes
 * (h + band_rows - 1) / band_rows, a signed int overflow (undefined
 * behaviour in the caller's code) for band_rows > INT32_MAX - h + 1, while
 * ql_frame_init clamps band_rows to the height and reports one band.
 * Found while writing the frame case of tests/fuzz/fuzz_panel.  The UB is
 * reported by the sanitizer groups of make test and make test-sanitize-gcc;
 * every build checks the value against ql_frame_band_count.
 */
#include <stdio.h>
#include <string.h>
#include <qlight/frame.h>
#include "qtest.h"

int main(void)
{
    static uint8_t px[240 * 2 * 240];
    volatile int32_t rows_v[] = { 1, 16, 239, 240, 241, 1000, INT32_MAX - 240, INT32_MAX - 1, INT32_MAX };
    qt_case("regress: QL_FRAME_BAND_COUNT(h, band_rows) = ql_frame_band_count for any band_rows >= 0 (no overflow)");
    for (unsigned i = 0; i < sizeof rows_v / sizeof rows_v[0]; i++) {
        int32_t h = 240, r = rows_v[i];
        ql_frame_config c;
        ql_frame f;
        memset(&c, 0, sizeof c);
        c.format = QL_FMT_RGB565_BE;
        c.width = 240;
        c.height = h;
        c.band_rows = r;
        c.pixels[0] = px;
        QT_CHECK(ql_frame_init(&f, &c) == 0, "init");
        int32_t want = r >= h ? 1 : h / r + (h % r != 0);
        int32_t mac = (int32_t)QL_FRAME_BAND_COUNT(h, r);
        QT_CHECK(mac == want && ql_frame_band_count(&f) == want, "band_rows %d: macro %d, ql_frame_band_count %d, want %d",
                 r, mac, ql_frame_band_count(&f), want);
    }
    qt_end();
    return qt_summary();
}
