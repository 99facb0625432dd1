/*
 * tests/test_regress_panel.c - regressions found by tests/fuzz/fuzz_panel.
 *
 * 1. ql_panel_frame_bytes with a band height near UINT32_MAX: the band
 *    count ceil(height / band_lines) was computed as
 *    (height + band_lines - 1) / band_lines in 32 bits, which wraps for
 *    band_lines > UINT32_MAX - height + 1 and gave 0 bands (no command or
 *    parameter bytes).  panel.h: bytes on the wire "for one full picture
 *    sent as bands of band_lines rows"; a band height above the picture's
 *    is one band.  Found with input tests/fuzz/crashes/fuzz_panel-frame-bytes-wrap.
 * The expected figures are computed here from that definition (3 command
 * bytes CASET/RASET/RAMWR and 8 address bytes per band, 2 bytes a pixel).
 */
#include <stdio.h>
#include <string.h>
#include <qlight/panel.h>
#include "panel_emu.h"
#include "qtest.h"

static qle_panel emu;

int main(void)
{
    static const uint32_t lines[] = {
        1u, 7u, 16u, 239u, 240u, 241u, 320u, 321u, 65535u, 0x7FFFFFFFu, 0x80000000u,
        0xFFFFFEC0u, 0xFFFFFF00u, 0xFFFFFF10u, 0xFFFFFFFEu, 0xFFFFFFFFu,
    };
    qt_case("regress: ql_panel_frame_bytes band count for every band height (no 32-bit wrap)");
    for (unsigned m = 1; m < QL_PANEL_MODEL_COUNT; m++)
        for (uint32_t r = 0; r < 4; r++) {
            ql_panel_config cfg;
            memset(&cfg, 0, sizeof cfg);
            cfg.model = (ql_panel_model)m;
            cfg.rotation = r;
            qle_init(&emu, qle_module_for(cfg.model));
            ql_panel_bus bus = qle_bus(&emu);
            ql_panel p;
            if (!QT_CHECK(ql_panel_init(&p, &bus, &cfg) == 0, "init model %u", m))
                continue;
            uint64_t h = p.geo.height, w = p.geo.width;
            for (unsigned i = 0; i < sizeof lines / sizeof lines[0]; i++) {
                uint32_t c = 0, a = 0, px = 0;
                uint32_t tot = ql_panel_frame_bytes(&p, lines[i], &c, &a, &px);
                uint64_t bands = h / lines[i] + (h % lines[i] != 0);
                uint64_t want = bands * 11u + w * h * 2u;
                QT_CHECK(tot == want && c == bands * 3u && a == bands * 8u && px == w * h * 2u,
                         "model %u rotation %u band_lines %u: %u bytes (%u cmd, %u param), want %llu "
                         "(%llu bands)", m, r, lines[i], tot, c, a, (unsigned long long)want,
                         (unsigned long long)bands);
            }
        }
    qt_end();
    return qt_summary();
}
