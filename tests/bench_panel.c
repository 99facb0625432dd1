/*
 * tests/bench_panel.c - `make bench-panel`: what the Linux panel port puts
 * on the wire (figures, never asserted).
 *
 * 1. A full 240x240 ST7789 frame at several band heights: bytes on the
 *    wire (commands, parameters, pixels), the command overhead, spidev
 *    ioctls (one per command byte run, one per parameter run, pixel data
 *    split with the port's own qlp_send_chunked at bufsiz 4096 / 65536)
 *    and DC line writes.
 * 2. The turntable (the teapot scene, 120 frames a turn, 16-line bands,
 *    dirty bands): the share of bands skipped and the bytes per frame.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <qlight/panel.h>
#include "../ports/linux/spi_chunk.h"
#include "../examples/linux/scene.h"

typedef struct {
    size_t bufsiz;
    unsigned long ioctls, dc_writes, cmd_bytes, data_bytes;
    int dc;
} counter;

static int count_msg(void *ctx, const qlp_seg *x, unsigned n)
{
    (void)x; (void)n;
    ((counter *)ctx)->ioctls++;
    return 0;
}
static void set_dc(counter *c, int v)
{
    if (c->dc != v) c->dc_writes++;
    c->dc = v;
}
static int w_cmd(void *u, const uint8_t *b, size_t n)
{
    counter *c = u;
    qlp_seg s = {b, (uint32_t)n};
    set_dc(c, 0);
    c->cmd_bytes += n;
    return qlp_send_chunked(&s, 1, c->bufsiz, QLP_SPIDEV_ALIGN, count_msg, c);
}
static int w_data(void *u, const uint8_t *b, size_t n)
{
    counter *c = u;
    qlp_seg s = {b, (uint32_t)n};
    set_dc(c, 1);
    c->data_bytes += n;
    return qlp_send_chunked(&s, 1, c->bufsiz, QLP_SPIDEV_ALIGN, count_msg, c);
}
static void w_delay(void *u, uint32_t ms) { (void)u; (void)ms; }

static ql_panel panel;
static counter cnt;

static int flush(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const uint8_t *px)
{
    (void)user;
    return ql_panel_write_rect(&panel, x0, y0, x1, y1, px);
}

static void setup(size_t bufsiz)
{
    ql_panel_bus bus;
    ql_panel_config cfg = {0};
    memset(&bus, 0, sizeof bus);
    bus.write_cmd = w_cmd;
    bus.write_data = w_data;
    bus.delay_ms = w_delay;
    bus.user = &cnt;
    cfg.model = QL_PANEL_ST7789_240X240;
    memset(&cnt, 0, sizeof cnt);
    cnt.bufsiz = bufsiz;
    cnt.dc = -1;
    if (ql_panel_init(&panel, &bus, &cfg) != 0) {
        fprintf(stderr, "bench_panel: init failed\n");
        exit(1);
    }
    memset(&cnt, 0, sizeof cnt);
    cnt.bufsiz = bufsiz;
    cnt.dc = -1;
}

int main(void)
{
    static uint8_t frame[240 * 240 * 2];
    static const int bands[] = {8, 16, 32, 60, 240};
    static const size_t bufs[] = {4096, 65536};
    for (size_t i = 0; i < sizeof frame; i++) frame[i] = (uint8_t)(i * 13);
    printf("bench-panel: one full 240x240 ST7789 frame, RGB565 big-endian\n");
    printf("%-7s %-7s %9s %8s %8s %10s %7s %9s\n", "bands", "bufsiz", "bytes", "cmd", "param", "overhead", "ioctls",
           "DC writes");
    for (unsigned b = 0; b < sizeof bands / sizeof bands[0]; b++)
        for (unsigned k = 0; k < sizeof bufs / sizeof bufs[0]; k++) {
            unsigned long c0;
            setup(bufs[k]);
            c0 = cnt.cmd_bytes;
            for (int y = 0; y < 240; y += bands[b]) {
                int y1 = y + bands[b] - 1 < 239 ? y + bands[b] - 1 : 239;
                ql_panel_write_rect(&panel, 0, y, 239, y1, frame + (size_t)y * 480);
            }
            {
                unsigned long total = cnt.cmd_bytes + cnt.data_bytes, px = panel.pixel_bytes;
                unsigned long over = total - px;
                printf("%-7d %-7zu %9lu %8lu %8lu %9.3f%% %7lu %9lu\n", bands[b], bufs[k], total, cnt.cmd_bytes - c0,
                       cnt.data_bytes - px, 100.0 * (double)over / (double)total, cnt.ioctls, cnt.dc_writes);
            }
        }
    printf("(goal: command overhead <= 0.5%% of the bytes)\n\n");

    printf("bench-panel: turntable, 120 frames a turn, 240x240, 16-line bands, dirty bands on\n");
    printf("%-8s %-8s %7s %7s %9s %12s %11s\n", "scene", "shading", "bands", "sent", "skipped", "bytes/frame", "render ms");
    {
        static const char *const names[] = {"teapot", "teapot", "teapot", "sphere"};
        static const int shade[] = {QLD_SHADE_FLAT, QLD_SHADE_GOURAUD, QLD_SHADE_PHONG, QLD_SHADE_PHONG};
        static const char *const sname[] = {"flat", "gouraud", "phong", "phong"};
        for (unsigned s = 0; s < 4; s++) {
            char err[256];
            unsigned long skipped = 0, total_bands = 0;
            qld_scene *sc;
            struct timespec t0, t1;
            double ms;
            setup(4096);
            sc = qld_scene_new(names[s], 240, 240, 16, shade[s], 1, err, sizeof err);
            if (!sc) {
                fprintf(stderr, "bench_panel: %s\n", err);
                return 1;
            }
            clock_gettime(CLOCK_MONOTONIC, &t0);
            for (uint32_t f = 0; f < 121; f++) {
                if (f == 1) { /* frame 0 sends everything: count from frame 1 */
                    skipped = 0;
                    memset(&cnt, 0, sizeof cnt);
                    cnt.bufsiz = 4096;
                    cnt.dc = -1;
                }
                qld_scene_frame(sc, f, flush, NULL, &skipped);
                if (f >= 1) total_bands += 15;
            }
            clock_gettime(CLOCK_MONOTONIC, &t1);
            ms = ((double)(t1.tv_sec - t0.tv_sec) * 1e3 + (double)(t1.tv_nsec - t0.tv_nsec) / 1e6) / 121.0;
            printf("%-8s %-8s %7lu %7lu %8.1f%% %12lu %11.2f\n", names[s], sname[s], total_bands, total_bands - skipped,
                   100.0 * (double)skipped / (double)total_bands, (cnt.cmd_bytes + cnt.data_bytes) / 120ul, ms);
            qld_scene_free(sc);
        }
    }
    return 0;
}
