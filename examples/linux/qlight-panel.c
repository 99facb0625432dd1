/*
 * examples/linux/qlight-panel.c - drive an ST7789 / ILI9341 SPI panel from
 * Linux: spidev for the bytes, libgpiod for DC, RESET and backlight.  It
 * shows the teapot (or another named scene) turning, lit per pixel, drawn
 * with the draw call through the frame helper (scene_teapot.c).
 *
 *   qlight-panel --spi /dev/spidev0.0 --gpiochip gpiochip0 --dc 25 --reset 27 \
 *       --backlight 18 --panel st7789-240x240 --rotation 0 --speed 32000000 \
 *       --mode 0 --frames 0 --shading phong --band-lines 16
 *   qlight-panel --emulate glass.ppm --panel st7789-135x240 --rotation 1 --frames 3
 *
 * Every exit path (errors, --frames reached, SIGINT, SIGTERM, SIGHUP, and
 * SIGPIPE: the reader of stdout went away, as in `qlight-panel | head -1`)
 * releases the lines and closes the devices, and leaves the panel with the
 * backlight off, display off and in sleep (unless --keep-on).  Exit status: 0 done or
 * stopped by a signal, 1 runtime error (message on stderr; a failed shutdown,
 * a write error on stdout and a requested file not written included), 2 bad
 * usage.  The output files (--emulate, --dump-frame, --dump-last) are checked
 * to be creatable before any device is opened.  Stopped (or failed) before
 * the first frame was complete, the tool writes none of them (the glass would
 * show unwritten pixels), removes those it created, says so and exits 1.
 */
#define _GNU_SOURCE 1
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <qlight/panel.h>
#include "panel_emu.h"
#include "panel_bus.h"
#include "count_bus.h"
#include "scene.h"
#include "scenes.h"

typedef struct {
    const char *spi, *chip, *emulate, *dump, *dump_last, *consumer, *scene;
    int dc, reset, backlight, te, bl_active_low;
    ql_panel_model model;
    unsigned rotation, mode;
    uint32_t speed, flags;
    long frames;
    int shading;
    int band_lines;
    int keep_on, quiet, no_dirty;
} opts;

static volatile sig_atomic_t stop_signal;

static void on_signal(int sig)
{
    stop_signal = sig;
}

static const struct { const char *name; ql_panel_model m; } panel_names[] = {
    {"st7789-240x240", QL_PANEL_ST7789_240X240},
    {"st7789-240x320", QL_PANEL_ST7789_240X320},
    {"st7789-135x240", QL_PANEL_ST7789_135X240},
    {"ili9341", QL_PANEL_ILI9341_240X320},
};

static void usage(FILE *f)
{
    fprintf(f,
            "usage: qlight-panel [--spi /dev/spidevB.C] [--gpiochip NAME] --dc N [--reset N]\n"
            "         [--backlight N [--backlight-active-low]] [--te N]\n"
            "         [--panel st7789-240x240|st7789-240x320|st7789-135x240|ili9341]\n"
            "         [--rotation 0..3] [--speed HZ] [--mode 0|3] [--bgr] [--invert]\n"
            "         [--frames N] [--shading flat|gouraud|phong] [--band-lines N]\n"
            "         [--emulate FILE.ppm] [--keep-on] [--consumer NAME] [--no-dirty]\n"
            "         [--scene teapot|sphere|torus|cube]\n"
            "         [--dump-frame FILE] [--dump-last FILE] [--quiet]\n"
            "defaults: --spi /dev/spidev0.0 --gpiochip gpiochip0 --panel st7789-240x240 --rotation 0\n"
            "          --speed 32000000 --mode 0 --frames 0 (until Ctrl-C) --shading phong --band-lines 16\n"
            "--bgr / --invert flip the module's usual colour order / inversion (colours wrong: try them).\n"
            "--emulate drives the panel emulator instead of hardware and writes the glass (native\n"
            "orientation, so rotations 1-3 appear turned) to FILE.ppm.\n"
            "--dump-frame / --dump-last write the first / the last picture sent (RGB565 big-endian,\n"
            "rotated picture size, row after row) for tests.\n"
            "Numbers are decimal (a leading 0 is not octal, 0x is refused).\n"
            "The output files are checked before starting; stopped before the first frame is complete,\n"
            "none is written: it says so and exits 1. A write error on stdout is an error, too.\n"
            "SIGINT, SIGTERM, SIGHUP and SIGPIPE stop it (exit 0) and leave the panel dark (unless --keep-on).\n");
}

/* Decimal digits only: no sign, no spaces, and a leading 0 is not octal nor
 * 0x hex ("025" is 25, "0x19" is refused).  lo >= 0 for every option. */
static int parse_int(const char *s, long lo, long hi, long *out)
{
    long v = 0;
    if (!*s) return -1;
    for (; *s; s++) {
        int d = *s - '0';
        if (d < 0 || d > 9 || v > (hi - d) / 10) return -1;
        v = v * 10 + d;
    }
    if (v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

static int parse(int argc, char **argv, opts *o)
{
    memset(o, 0, sizeof *o);
    o->spi = "/dev/spidev0.0";
    o->chip = "gpiochip0";
    o->consumer = "qlight-panel";
    o->dc = o->reset = o->backlight = o->te = -1;
    o->model = QL_PANEL_ST7789_240X240;
    o->speed = 32000000u;
    o->shading = QLD_SHADE_PHONG;
    o->band_lines = 16;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        long n;
#define NEED_ARG()                                                            \
    do {                                                                      \
        if (!v) {                                                             \
            fprintf(stderr, "qlight-panel: %s needs a value\n", a);           \
            return -1;                                                        \
        }                                                                     \
        i++;                                                                  \
    } while (0)
#define INT_ARG(lo, hi)                                                        \
    do {                                                                       \
        NEED_ARG();                                                            \
        if (parse_int(v, lo, hi, &n)) {                                        \
            fprintf(stderr, "qlight-panel: %s %s: want a decimal number in %ld..%ld\n", a, v, (long)(lo), (long)(hi)); \
            return -1;                                                         \
        }                                                                      \
    } while (0)
        if (!strcmp(a, "--spi")) { NEED_ARG(); o->spi = v; }
        else if (!strcmp(a, "--gpiochip")) { NEED_ARG(); o->chip = v; }
        else if (!strcmp(a, "--dc")) { INT_ARG(0, 65535); o->dc = (int)n; }
        else if (!strcmp(a, "--reset")) { INT_ARG(0, 65535); o->reset = (int)n; }
        else if (!strcmp(a, "--backlight")) { INT_ARG(0, 65535); o->backlight = (int)n; }
        else if (!strcmp(a, "--te")) { INT_ARG(0, 65535); o->te = (int)n; }
        else if (!strcmp(a, "--backlight-active-low")) o->bl_active_low = 1;
        else if (!strcmp(a, "--panel")) {
            unsigned k;
            NEED_ARG();
            for (k = 0; k < sizeof panel_names / sizeof panel_names[0]; k++)
                if (!strcmp(v, panel_names[k].name)) break;
            if (k == sizeof panel_names / sizeof panel_names[0]) {
                fprintf(stderr, "qlight-panel: unknown panel '%s' (st7789-240x240, st7789-240x320, st7789-135x240, ili9341)\n", v);
                return -1;
            }
            o->model = panel_names[k].m;
        }
        else if (!strcmp(a, "--rotation")) { INT_ARG(0, 3); o->rotation = (unsigned)n; }
        else if (!strcmp(a, "--speed")) { INT_ARG(100000, 200000000); o->speed = (uint32_t)n; }
        else if (!strcmp(a, "--mode")) {
            INT_ARG(0, 3);
            if (n != 0 && n != 3) {
                fprintf(stderr, "qlight-panel: --mode %ld: the panels use mode 0, or 3 for modules without CS\n", n);
                return -1;
            }
            o->mode = (unsigned)n;
        }
        else if (!strcmp(a, "--bgr")) o->flags |= QL_PANEL_FLIP_BGR;
        else if (!strcmp(a, "--invert")) o->flags |= QL_PANEL_FLIP_INVERT;
        else if (!strcmp(a, "--frames")) { INT_ARG(0, 1000000000); o->frames = n; }
        else if (!strcmp(a, "--shading")) {
            NEED_ARG();
            if (!strcmp(v, "flat")) o->shading = QLD_SHADE_FLAT;
            else if (!strcmp(v, "gouraud")) o->shading = QLD_SHADE_GOURAUD;
            else if (!strcmp(v, "phong")) o->shading = QLD_SHADE_PHONG;
            else {
                fprintf(stderr, "qlight-panel: --shading %s: flat, gouraud or phong\n", v);
                return -1;
            }
        }
        else if (!strcmp(a, "--band-lines")) { INT_ARG(1, 320); o->band_lines = (int)n; }
        else if (!strcmp(a, "--emulate")) { NEED_ARG(); o->emulate = v; }
        else if (!strcmp(a, "--dump-frame")) { NEED_ARG(); o->dump = v; }
        else if (!strcmp(a, "--dump-last")) { NEED_ARG(); o->dump_last = v; }
        else if (!strcmp(a, "--consumer")) { NEED_ARG(); o->consumer = v; }
        else if (!strcmp(a, "--scene")) {
            NEED_ARG();
            /* Checked here, so a bad name is usage (2) before any device is opened. */
            if (!qls_scene_by_name(v)) {
                fprintf(stderr, "qlight-panel: unknown scene '%s' (teapot, sphere, torus, cube)\n", v);
                return -1;
            }
            o->scene = v;
        }
        else if (!strcmp(a, "--keep-on")) o->keep_on = 1;
        else if (!strcmp(a, "--no-dirty")) o->no_dirty = 1;
        else if (!strcmp(a, "--quiet")) o->quiet = 1;
        else if (!strcmp(a, "--help") || !strcmp(a, "-h")) { usage(stdout); exit(0); }
        else {
            fprintf(stderr, "qlight-panel: unknown option '%s'\n", a);
            return -1;
        }
#undef INT_ARG
#undef NEED_ARG
    }
    if (!o->emulate && o->dc < 0) {
        fprintf(stderr, "qlight-panel: --dc N is required (the GPIO line offset of the panel's DC pin), or use --emulate FILE.ppm\n");
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------ the run */
typedef struct {
    opts o;
    ql_panel panel;
    qle_panel *emu;
    qlp_count_bus count;            /* --emulate: bytes sent, 64-bit (the panel's counters are 32-bit) */
    qlp_spi spi;
    qlp_gpio *gpio;
    qlp_bus bus;
    int panel_up;
    /* the output files: --emulate, --dump-frame, --dump-last */
    const char *out_path[3];
    int out_created[3];             /* created empty by check_outputs() */
    int out_written[3];
    uint8_t *dump_buf;              /* the first picture (--dump-frame) */
    uint8_t *last_buf;              /* every band sent, so the last picture (--dump-last) */
    /* statistics */
    uint64_t flush_ns;
    unsigned long bands_sent, bands_skipped;
    unsigned long te_edges, te_timeouts;
} run;

/* Bytes sent so far: spidev's count, or the emulated bus's (64-bit both). */
static unsigned long long bytes_sent(const run *r)
{
    return r->emu ? (unsigned long long)(r->count.cmd_bytes + r->count.data_bytes) : r->spi.bytes;
}

static uint64_t xfer_ns(const run *r)
{
    return r->emu ? r->flush_ns : r->bus.xfer_ns;
}

/* The flush seam: one band (inclusive rectangle, RGB565 BE rows). */
static int flush_band(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const uint8_t *px)
{
    run *r = user;
    uint64_t t0 = qlp_now_ns();
    int e = ql_panel_write_rect(&r->panel, x0, y0, x1, y1, px);
    r->flush_ns += qlp_now_ns() - t0;
    for (int k = 0; k < 2; k++) {
        uint8_t *buf = k ? r->last_buf : r->dump_buf;
        size_t w = (size_t)r->panel.geo.width;
        if (!buf || e) continue;
        for (int32_t y = y0; y <= y1; y++)
            memcpy(buf + ((size_t)y * w + (size_t)x0) * 2, px + (size_t)(y - y0) * (size_t)(x1 - x0 + 1) * 2,
                   (size_t)(x1 - x0 + 1) * 2);
    }
    r->bands_sent++;
    return e;
}

static void report_error(run *r, const char *what, int e)
{
    if (e == QL_PANEL_ERR_BUS && r->bus.err[0])
        fprintf(stderr, "qlight-panel: %s: %s\n", what, r->bus.err);
    else
        fprintf(stderr, "qlight-panel: %s: %s\n", what, ql_panel_strerror(e));
}

static int write_dump(const run *r, const char *path, const uint8_t *buf)
{
    FILE *f = fopen(path, "wb");
    size_t n = (size_t)r->panel.geo.width * r->panel.geo.height * 2;
    int ok = f && fwrite(buf, 1, n, f) == n;
    if (f && fclose(f) != 0) ok = 0;
    if (!ok) fprintf(stderr, "qlight-panel: cannot write %s: %s\n", path, strerror(errno));
    return ok ? 0 : -1;
}

enum { OUT_EMU = 0, OUT_DUMP = 1, OUT_LAST = 2 };

/* Before any device is opened: can each output file be written?  A missing
 * one is created (empty; removed again unless written).  Returns -1 with the
 * message printed. */
static int check_outputs(run *r)
{
    for (int k = 0; k < 3; k++) {
        const char *p = r->out_path[k];
        struct stat st;
        int fd;
        if (!p) continue;
        for (int j = 0; j < k; j++)
            if (r->out_path[j] && !strcmp(r->out_path[j], p)) {
                fprintf(stderr, "qlight-panel: %s is named for two outputs\n", p);
                return -1;
            }
        fd = open(p, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            close(fd);
            r->out_created[k] = 1;
            continue;
        }
        if (errno == EEXIST && stat(p, &st) == 0) {
            if (S_ISDIR(st.st_mode)) errno = EISDIR;
            else if (access(p, W_OK) == 0) continue;
        }
        fprintf(stderr, "qlight-panel: cannot create %s: %s\n", p, strerror(errno));
        return -1;
    }
    return 0;
}

/* "A", "A and B" or "A, B and C": the outputs not written. */
static void unwritten_list(const run *r, char *buf, size_t n)
{
    int left = 0, done = 0;
    for (int k = 0; k < 3; k++) left += r->out_path[k] && !r->out_written[k];
    buf[0] = '\0';
    for (int k = 0; k < 3; k++) {
        size_t len = strlen(buf);
        if (!r->out_path[k] || r->out_written[k]) continue;
        done++;
        snprintf(buf + len, n - len, "%s%s", done == 1 ? "" : done == left ? " and " : ", ", r->out_path[k]);
    }
}

/* stdout: the first write error, reported once (not EPIPE after SIGPIPE: the
 * reader went away, which stops the demo like SIGINT).  Returns -1 after an
 * error. */
static int check_stdout(void)
{
    static int reported;
    int e = fflush(stdout) ? errno : 0;
    if (!ferror(stdout)) return 0;
    if (stop_signal == SIGPIPE) return 0;
    if (!reported) fprintf(stderr, "qlight-panel: writing to stdout: %s\n", e ? strerror(e) : "write error");
    reported = 1;
    return -1;
}

/* Leave the panel in the stated state and give everything back.  Returns
 * -1 when the panel could not be put to sleep (the message is printed). */
static int shutdown_all(run *r)
{
    int status = 0;
    if (r->panel_up && !r->o.keep_on) {
        int e = ql_panel_sleep(&r->panel);
        if (e) {
            report_error(r, "putting the panel to sleep", e);
            status = -1;
        }
    }
    if (r->gpio) qlp_gpio_close(r->gpio);
    r->gpio = NULL;
    qlp_spi_close(&r->spi);
    free(r->emu);
    r->emu = NULL;
    free(r->dump_buf);
    r->dump_buf = NULL;
    free(r->last_buf);
    r->last_buf = NULL;
    for (int k = 0; k < 3; k++)
        if (r->out_created[k] && !r->out_written[k]) unlink(r->out_path[k]);
    return status;
}

int main(int argc, char **argv)
{
    static run R;
    run *r = &R;
    ql_panel_bus bus;
    ql_panel_config cfg = {0};
    ql_panel_geometry_info geo;
    qld_scene *scene = NULL;
    char err[512];
    int e, status = 0;
    uint32_t limit;
    uint64_t t_start, t_last;
    unsigned long frames_done = 0, last_frames = 0, last_sent = 0, last_skipped = 0;
    uint64_t last_xfer = 0, last_render = 0, render_ns = 0;
    unsigned long long last_bytes = 0;
    struct sigaction sa;

    r->spi.fd = -1;
    if (parse(argc, argv, &r->o)) {
        usage(stderr);
        return 2;
    }
    r->out_path[OUT_EMU] = r->o.emulate;
    r->out_path[OUT_DUMP] = r->o.dump;
    r->out_path[OUT_LAST] = r->o.dump_last;
    /* Signals first, before any output file is created: a Ctrl-C during
     * setup also ends cleanly.  No SA_RESTART, so a blocking wait returns
     * and the loop sees the flag. */
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    /* Without a handler, a reader of stdout that goes away (| head) would
     * kill the process with the panel lit: stop like SIGINT instead (the
     * writes to stdout then fail with EPIPE and are dropped). */
    sigaction(SIGPIPE, &sa, NULL);
    /* A file size limit makes a write fail with EFBIG (reported, the panel
     * put to sleep) instead of killing the process. */
    (void)signal(SIGXFSZ, SIG_IGN);
    if (check_outputs(r)) {
        shutdown_all(r);
        return 1;
    }

    e = ql_panel_geometry(r->o.model, r->o.rotation, &geo);
    if (e) {
        fprintf(stderr, "qlight-panel: %s\n", ql_panel_strerror(e));
        shutdown_all(r);
        return 2;
    }
    limit = ql_panel_max_write_hz(r->o.model);
    if (!r->o.emulate && limit && r->o.speed > limit)
        fprintf(stderr,
                "qlight-panel: warning: --speed %u Hz is above the datasheet write clock limit of %u Hz for this "
                "controller; many modules cope, if the picture breaks up lower it\n",
                (unsigned)r->o.speed, (unsigned)limit);

    if (r->o.emulate) {
        r->emu = malloc(sizeof *r->emu);
        if (!r->emu) {
            fprintf(stderr, "qlight-panel: out of memory\n");
            shutdown_all(r);
            return 1;
        }
        qle_init(r->emu, qle_module_for(r->o.model));
        bus = qle_bus(r->emu);
        bus = qlp_count_bus_make(&r->count, &bus);
    } else {
        qlp_gpio_config gc;
        if (qlp_spi_open(&r->spi, r->o.spi, r->o.mode, r->o.speed, err, sizeof err)) {
            fprintf(stderr, "qlight-panel: %s\n", err);
            shutdown_all(r);
            return 1;
        }
        memset(&gc, 0, sizeof gc);
        gc.chip = r->o.chip;
        gc.consumer = r->o.consumer;
        gc.offset[QLP_LINE_DC] = r->o.dc;
        gc.offset[QLP_LINE_RESET] = r->o.reset;
        gc.offset[QLP_LINE_BL] = r->o.backlight;
        gc.offset[QLP_LINE_TE] = r->o.te;
        gc.backlight_active_low = r->o.bl_active_low;
        r->gpio = qlp_gpio_open(&gc, err, sizeof err);
        if (!r->gpio) {
            fprintf(stderr, "qlight-panel: %s\n", err);
            shutdown_all(r);
            return 1;
        }
        bus = qlp_bus_make(&r->bus, &r->spi, r->gpio, r->o.speed);
        if (r->o.reset < 0) bus.set_reset = NULL;
        if (r->o.backlight < 0) bus.set_backlight = NULL;
    }
    if (r->o.dump) r->dump_buf = calloc((size_t)geo.width * geo.height, 2);
    if (r->o.dump_last) r->last_buf = calloc((size_t)geo.width * geo.height, 2);
    if (r->o.dump || r->o.dump_last) {
        if ((r->o.dump && !r->dump_buf) || (r->o.dump_last && !r->last_buf)) {
            fprintf(stderr, "qlight-panel: out of memory\n");
            shutdown_all(r);
            return 1;
        }
    }
    if (!r->o.quiet)
        printf("qlight-panel: %s, %ux%u picture (rotation %u), %s, %u Hz mode %u, %s\n",
               panel_names[r->o.model - 1].name, geo.width, geo.height, r->o.rotation,
               r->o.emulate ? "emulated" : r->o.spi, (unsigned)r->o.speed, r->o.mode,
               r->o.emulate ? "no GPIO" : qlp_gpio_api());

    cfg.model = r->o.model;
    cfg.rotation = r->o.rotation;
    cfg.flags = r->o.flags;
    r->panel_up = 1; /* from here on, shut the panel down on exit */
    e = ql_panel_init(&r->panel, &bus, &cfg);
    if (e) {
        report_error(r, "panel init", e);
        shutdown_all(r);
        return 1;
    }
    if (!r->o.emulate) qlp_bus_pixel_speed(&r->bus);

    scene = qld_scene_new(r->o.scene, geo.width, geo.height, r->o.band_lines, r->o.shading, !r->o.no_dirty, err, sizeof err);
    if (!scene) {
        fprintf(stderr, "qlight-panel: %s\n", err);
        shutdown_all(r);
        return 1;
    }
    {
        uint32_t c, a, px, total = ql_panel_frame_bytes(&r->panel, (uint32_t)r->o.band_lines, &c, &a, &px);
        if (!r->o.quiet)
            printf("qlight-panel: full frame %u bytes on the wire (%u command, %u parameter, %u pixel), "
                   "bus bound %.1f fps at %u Hz\n",
                   total, c, a, px, (double)r->o.speed / 8.0 / (double)total, (unsigned)r->o.speed);
    }

    t_start = t_last = qlp_now_ns();
    while (!stop_signal && (r->o.frames == 0 || (long)frames_done < r->o.frames)) {
        uint64_t t0, x0;
        if (r->gpio && r->o.te >= 0) {
            int te = qlp_gpio_wait_te(r->gpio, 100, err, sizeof err);
            if (te < 0) {
                fprintf(stderr, "qlight-panel: %s\n", err);
                status = 1;
                break;
            }
            if (te > 0) r->te_edges++;
            else r->te_timeouts++;
        }
        t0 = qlp_now_ns();
        x0 = xfer_ns(r);
        e = qld_scene_frame(scene, (uint32_t)frames_done, flush_band, r, &r->bands_skipped);
        render_ns += (qlp_now_ns() - t0) - (xfer_ns(r) - x0);
        if (e) {
            report_error(r, "sending a band", e);
            status = 1;
            break;
        }
        if (frames_done == 0) {
            if (r->dump_buf) {
                if (write_dump(r, r->o.dump, r->dump_buf)) {
                    status = 1;
                    break;
                }
                r->out_written[OUT_DUMP] = 1;
            }
            free(r->dump_buf);
            r->dump_buf = NULL;
            /* The first full picture is in frame memory: light it. */
            e = ql_panel_backlight(&r->panel, 1);
            if (e) {
                report_error(r, "backlight", e);
                status = 1;
                break;
            }
        }
        frames_done++;
        {
            uint64_t now = qlp_now_ns();
            if (!r->o.quiet && now - t_last >= 1000000000u) {
                double s = (double)(now - t_last) / 1e9;
                unsigned long nf = frames_done - last_frames;
                double xs = (double)(xfer_ns(r) - last_xfer) / 1e9;
                unsigned long long bytes = bytes_sent(r);
                uint32_t total = ql_panel_frame_bytes(&r->panel, (uint32_t)r->o.band_lines, NULL, NULL, NULL);
                printf("%.1f fps | render %.2f ms | transfer %.2f ms per frame | SPI %.2f MB/s | bands %lu sent, %lu "
                       "skipped | bus bound %.1f fps\n",
                       (double)nf / s, (double)(render_ns - last_render) / 1e6 / (double)(nf ? nf : 1),
                       xs * 1e3 / (double)(nf ? nf : 1), xs > 0 ? (double)(bytes - last_bytes) / xs / 1e6 : 0.0,
                       r->bands_sent - last_sent, r->bands_skipped - last_skipped,
                       (double)r->o.speed / 8.0 / (double)total);
                if (check_stdout()) {
                    status = 1;
                    break;
                }
                t_last = now;
                last_frames = frames_done;
                last_xfer = xfer_ns(r);
                last_render = render_ns;
                last_bytes = bytes;
                last_sent = r->bands_sent;
                last_skipped = r->bands_skipped;
            }
        }
    }
    if (!r->o.quiet) {
        double s = (double)(qlp_now_ns() - t_start) / 1e9;
        printf("qlight-panel: %lu frames in %.2f s (%.1f fps), bands %lu sent, %lu skipped, %lu ioctls, %llu bytes%s\n",
               frames_done, s, s > 0 ? (double)frames_done / s : 0.0, r->bands_sent, r->bands_skipped,
               r->spi.ioctls, bytes_sent(r),
               stop_signal == SIGINT ? ", stopped by SIGINT"
               : stop_signal == SIGTERM ? ", stopped by SIGTERM"
               : stop_signal == SIGHUP ? ", stopped by SIGHUP"
               : stop_signal ? ", stopped by SIGPIPE" : "");
        if (r->o.te >= 0 && r->gpio)
            printf("qlight-panel: TE: %lu frames started on an edge, %lu after the 100 ms timeout\n", r->te_edges,
                   r->te_timeouts);
    }
    if (frames_done == 0 && (r->o.emulate || r->o.dump || r->o.dump_last)) {
        /* No complete picture: a PPM or dump now would show unwritten
         * pixels, or nothing at all; writing none is the clearer result. */
        char list[3 * 4200];
        unwritten_list(r, list, sizeof list);
        if (list[0])
            fprintf(stderr, "qlight-panel: %s before the first frame was complete: %s not written\n",
                    stop_signal == SIGINT ? "stopped by SIGINT"
                    : stop_signal == SIGTERM ? "stopped by SIGTERM"
                    : stop_signal == SIGHUP ? "stopped by SIGHUP"
                    : stop_signal ? "stopped by SIGPIPE" : "failed",
                    list);
        status = 1;
    } else if (r->last_buf) {
        if (write_dump(r, r->o.dump_last, r->last_buf)) status = 1;
        else r->out_written[OUT_LAST] = 1;
    }
    if (r->emu && frames_done > 0) {
        if (qle_write_ppm(r->emu, r->o.emulate)) {
            fprintf(stderr, "qlight-panel: cannot write %s: %s\n", r->o.emulate, strerror(errno));
            status = 1;
        } else {
            r->out_written[OUT_EMU] = 1;
            if (!r->o.quiet)
                    printf("qlight-panel: glass written to %s (%lu pixels never written, %u protocol violations%s%s)\n",
                       r->o.emulate, qle_unwritten(r->emu), r->emu->violations, r->emu->violations ? ": " : "",
                       r->emu->first_violation);
        }
    }
    qld_scene_free(scene);
    if (shutdown_all(r)) status = 1;
    if (check_stdout()) status = 1;
    return status;
}
