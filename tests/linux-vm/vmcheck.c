/*
 * tests/linux-vm/vmcheck.c - runs inside the test VM (static, libgpiod v1
 * for its own probing): drives each qlight-panel binary given on the
 * command line against /dev/spidev0.0 (bound to the spisim recorder) and
 * the gpio-sim chip, and checks what the kernel saw.
 *
 *   vmcheck DEMO...        env: SIM_CHIP (gpiochipN), SIM_DIR (sysfs dir of the sim chip)
 *
 * Lines of the sim chip: 0 DC, 1 RESET, 2 backlight, 3 TE.
 * From the recorder (tests/linux-vm/spisim.c): every byte's class (command
 * or data, from the DCS grammar, not from DC) against the DC level sampled
 * at its transfer; init order and delays (CLOCK_MONOTONIC timestamps);
 * speeds and mode; the sum of each spi_message's transfers <= spidev's
 * bufsiz; the first frame's pixel bytes == the demo's framebuffer dump;
 * RESET and backlight levels sampled per transfer.  The reset pulse and its
 * timing come from gpiolib's gpio_value trace events (CLOCK_MONOTONIC).
 * The recorded stream is also replayed into the panel emulator
 * (ports/host/panel_emu.c), timing included: the glass must equal the last
 * picture turned by the rotation.  Prints qtest lines.
 */
#define _GNU_SOURCE 1
#include <errno.h>
#include <fcntl.h>
#include <gpiod.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <qlight/panel.h>
#include "panel_emu.h"
#include "qtest.h"

#define LOG_PATH "/sys/kernel/debug/spisim/log"

struct __attribute__((packed)) rec {
    uint64_t t;
    uint32_t len, speed, msg;
    uint8_t bpw, mode, dc, rst, bl, flags;
    uint16_t pad;
};

typedef struct {
    const struct rec *h;
    const uint8_t *d;
} recref;

static const char *chipname, *simdir;
static size_t bufsiz = 4096;
static uint8_t *logbuf;
static size_t loglen;
static recref *recs;
static size_t nrecs;

static uint64_t now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

/* ------------------------------------------------------------ recorder */
static void log_clear(void)
{
    int fd = open(LOG_PATH, O_WRONLY);
    if (fd < 0 || write(fd, "c", 1) != 1) printf("  cannot clear %s: %s\n", LOG_PATH, strerror(errno));
    if (fd >= 0) close(fd);
}

static void log_load(void)
{
    int fd = open(LOG_PATH, O_RDONLY);
    size_t cap = 1 << 20, off = 0;
    ssize_t k;
    free(logbuf);
    free(recs);
    logbuf = malloc(cap);
    loglen = 0;
    nrecs = 0;
    recs = NULL;
    if (fd < 0) return;
    while ((k = read(fd, logbuf + loglen, cap - loglen)) > 0) {
        loglen += (size_t)k;
        if (loglen == cap) logbuf = realloc(logbuf, cap *= 2);
    }
    close(fd);
    recs = malloc(sizeof *recs * (loglen / sizeof(struct rec) + 1));
    while (off + sizeof(struct rec) <= loglen) {
        const struct rec *h = (const struct rec *)(logbuf + off);
        if (off + sizeof *h + h->len > loglen) break;
        recs[nrecs].h = h;
        recs[nrecs].d = logbuf + off + sizeof *h;
        nrecs++;
        off += sizeof *h + h->len;
    }
}

/* ------------------------------------------------------------ GPIO edges */
/* Every value the kernel sets on a GPIO is a gpio_value trace event
 * (gpiolib's tracepoint, physical level after active-low); with
 * trace_clock = mono its timestamps are CLOCK_MONOTONIC, the recorder's
 * clock.  RESET and backlight edges are read from there. */
#define TRACE_DIR "/sys/kernel/debug/tracing"
typedef struct {
    uint64_t t_a, t_b; /* both the event time (kept as a range for the reports) */
    int line, value;
} edge;
#define MAX_EDGES 65536
static edge edges[MAX_EDGES];
static int nedges;
static int gpio_base = -1;

static void trace_clear(void)
{
    int fd = open(TRACE_DIR "/trace", O_WRONLY | O_TRUNC);
    if (fd >= 0) close(fd);
    else printf("  cannot clear the trace: %s\n", strerror(errno));
}

static void trace_load(void)
{
    FILE *f = fopen(TRACE_DIR "/trace", "r");
    char line[512];
    nedges = 0;
    if (!f) return;
    while (fgets(line, sizeof line, f)) {
        char *ev = strstr(line, ": gpio_value: "), *ts;
        unsigned gpio;
        char op[8];
        int v;
        double t;
        if (!ev) continue;
        if (sscanf(ev + 14, "%u %7s %d", &gpio, op, &v) != 3 || strcmp(op, "set") != 0) continue;
        *ev = 0;
        ts = strrchr(line, ' ');
        if (!ts || sscanf(ts + 1, "%lf", &t) != 1) continue;
        if ((int)gpio - gpio_base < 1 || (int)gpio - gpio_base > 2 || nedges >= MAX_EDGES) continue;
        edges[nedges].t_a = edges[nedges].t_b = (uint64_t)(t * 1e9 + 0.5);
        edges[nedges].line = (int)gpio - gpio_base;
        edges[nedges].value = v;
        nedges++;
    }
    fclose(f);
}

/* TE: toggle line 3's pull from the simulator side while a run lasts. */
static volatile int te_stop;
static void *te_toggler(void *arg)
{
    char p[256];
    int k = 0;
    (void)arg;
    snprintf(p, sizeof p, "%s/sim_gpio3/pull", simdir);
    while (!te_stop) {
        struct timespec ts = {0, 4000000};
        int fd = open(p, O_WRONLY);
        const char *v = (k++ & 1) ? "pull-down" : "pull-up";
        if (fd >= 0) {
            if (write(fd, v, strlen(v)) < 0) {}
            close(fd);
        }
        nanosleep(&ts, NULL);
    }
    return NULL;
}

static void poll_start(void)
{
    trace_clear();
}
static void poll_end(void)
{
    trace_load();
}

/* ------------------------------------------------------------ running the demo */
static char out[65536];

/* Run argv (as uid when uid > 0); send signal sig after term_ms (0:
 * never).  Returns the exit status (128 + signal when killed by one),
 * output in `out`. */
static const char *signal_after_file; /* signal only once this file exists */
static int run_as(char *const argv[], int term_ms, int sig, int uid)
{
    int p[2], st;
    size_t n = 0;
    pid_t pid;
    uint64_t t0 = now_ns();
    int sent = 0;
    if (pipe(p)) return -1;
    pid = fork();
    if (pid == 0) {
        if (uid > 0 && (setgid((gid_t)uid) != 0 || setuid((uid_t)uid) != 0)) _exit(126);
        dup2(p[1], 1);
        dup2(p[1], 2);
        close(p[0]);
        execv(argv[0], argv);
        perror("execv");
        _exit(127);
    }
    close(p[1]);
    for (;;) {
        struct pollfd pf = {p[0], POLLIN, 0};
        int r = poll(&pf, 1, 50);
        if (r > 0) {
            ssize_t k = read(p[0], out + n, sizeof out - 1 - n);
            if (k <= 0) break;
            n += (size_t)k;
        }
        if (term_ms && !sent && now_ns() - t0 > (uint64_t)term_ms * 1000000u &&
            (!signal_after_file || access(signal_after_file, F_OK) == 0)) {
            kill(pid, sig);
            sent = 1;
        }
    }
    out[n] = 0;
    close(p[0]);
    waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

static int run(char *const argv[], int term_ms)
{
    return run_as(argv, term_ms, SIGTERM, 0);
}

static void show_output(void)
{
    printf("  ---- demo output ----\n%s  ----\n", out);
}

/* ------------------------------------------------------------ gpio probing (v1) */
static int line_used(unsigned off, char *who, size_t n)
{
    struct gpiod_chip *c = gpiod_chip_open_lookup(chipname);
    struct gpiod_line *l;
    int used = -1;
    if (!c) return -1;
    l = gpiod_chip_get_line(c, off);
    if (l && gpiod_line_update(l) == 0) {
        used = gpiod_line_is_used(l);
        if (who) snprintf(who, n, "%s", gpiod_line_consumer(l) ? gpiod_line_consumer(l) : "");
    }
    gpiod_chip_close(c);
    return used;
}

static int lines_free(void)
{
    for (unsigned i = 0; i < 4; i++)
        if (line_used(i, NULL, 0) != 0) return 0;
    return 1;
}

/* ------------------------------------------------------------ analysis */
typedef struct {
    const char *panel;
    ql_panel_model model;
    int rotation, mode, active_low, keep_on;
    uint32_t speed;
    const char *dump0, *dumplast;
    int te;  /* pass --te 3 and toggle line 3 meanwhile */
    int sig; /* signal for a stopped run (default SIGTERM) */
} expect;

static uint8_t *read_file(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    uint8_t *b;
    long sz;
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    sz = ftell(f);
    fseek(f, 0, SEEK_SET);
    b = malloc((size_t)sz + 1);
    if (fread(b, 1, (size_t)sz, f) != (size_t)sz) {
        free(b);
        b = NULL;
    }
    fclose(f);
    *n = (size_t)sz;
    return b;
}

static int params_of(uint8_t c)
{
    switch (c) {
    case 0x01: case 0x10: case 0x11: case 0x13: case 0x20: case 0x21: case 0x28: case 0x29: return 0;
    case 0x36: case 0x3A: return 1;
    case 0x2A: case 0x2B: return 4;
    case 0x2C: return -1; /* pixel data: from the window */
    default: return -2;
    }
}

typedef struct {
    uint8_t cmd;
    uint64_t t;
    size_t rec;
    uint8_t p[4];
    int np;
} cmdinfo;

static cmdinfo cmds[200000];
static size_t ncmds;

static void analyze(const expect *x, int full_run)
{
    ql_panel_geometry_info g;
    long dc_bad = 0, unknown = 0, rst_bad = 0;
    size_t expect_data = 0;
    int in_pixels = 0, cur = -1;
    uint32_t xs = 0, xe = 0, ys = 0, ye = 0;
    size_t frame_bytes, got0 = 0, first_caset_rec = (size_t)-1;
    uint8_t *frame0;
    size_t dn = 0;
    uint8_t *dump0 = read_file(x->dump0, &dn);
    ql_panel_geometry(x->model, (uint32_t)x->rotation, &g);
    frame_bytes = (size_t)g.width * g.height * 2;
    frame0 = malloc(frame_bytes);
    ncmds = 0;

    QT_CHECK(nrecs > 0, "no SPI transfers recorded");
    {
        FILE *of = fopen("/sys/kernel/debug/spisim/overflow", "r");
        int ov = -1;
        if (of) {
            if (fscanf(of, "%d", &ov) != 1) ov = -1;
            fclose(of);
        }
        QT_CHECK(ov == 0, "recorder log overflowed (%d): the run recorded too much", ov);
    }
    /* Byte classes from the DCS grammar, against the sampled DC level. */
    for (size_t i = 0; i < nrecs; i++) {
        const struct rec *h = recs[i].h;
        if (h->rst != 1) rst_bad++;
        for (uint32_t k = 0; k < h->len; k++) {
            uint8_t b = recs[i].d[k];
            int is_data = expect_data > 0;
            if ((h->dc == 1) != is_data) dc_bad++;
            if (is_data) {
                expect_data--;
                if (in_pixels) {
                    if (got0 < frame_bytes) frame0[got0++] = b;
                } else if (ncmds > 0 && cmds[ncmds - 1].np < 4) {
                    cmds[ncmds - 1].p[cmds[ncmds - 1].np++] = b;
                }
                if (expect_data == 0 && !in_pixels && (cur == 0x2A || cur == 0x2B)) {
                    uint32_t s = (uint32_t)cmds[ncmds - 1].p[0] << 8 | cmds[ncmds - 1].p[1];
                    uint32_t e = (uint32_t)cmds[ncmds - 1].p[2] << 8 | cmds[ncmds - 1].p[3];
                    if (cur == 0x2A) { xs = s; xe = e; } else { ys = s; ye = e; }
                }
                continue;
            }
            /* a command byte */
            cur = b;
            in_pixels = 0;
            if (ncmds < sizeof cmds / sizeof cmds[0]) {
                cmds[ncmds].cmd = b;
                cmds[ncmds].t = h->t;
                cmds[ncmds].rec = i;
                cmds[ncmds].np = 0;
                ncmds++;
            }
            if (b == 0x2A && first_caset_rec == (size_t)-1) first_caset_rec = i;
            {
                int np = params_of(b);
                if (np == -2) unknown++;
                else if (np == -1) {
                    expect_data = (size_t)(xe - xs + 1) * (ye - ys + 1) * 2;
                    in_pixels = 1;
                } else expect_data = (size_t)np;
            }
        }
    }
    QT_CHECK(dc_bad == 0, "%ld bytes with the wrong DC level (command bytes need DC low, data DC high)", dc_bad);
    QT_CHECK(unknown == 0, "%ld unknown command bytes", unknown);
    QT_CHECK(rst_bad == 0, "%ld transfers while RESET was not high", rst_bad);
    printf("  %zu transfers, %zu command bytes\n", nrecs, ncmds);

    /* Init order and delays. */
    {
        static const uint8_t want[] = {0x01, 0x11, 0x3A, 0x36, 0xFF, 0x13, 0x29};
        int ok = ncmds >= 7;
        uint8_t inv = x->model == QL_PANEL_ILI9341_240X320 ? 0x20 : 0x21;
        for (int i = 0; ok && i < 7; i++) ok = cmds[i].cmd == (want[i] == 0xFF ? inv : want[i]);
        QT_CHECK(ok, "init order: SWRESET SLPOUT COLMOD MADCTL INV%s NORON DISPON", inv == 0x21 ? "ON" : "OFF");
        if (ok) {
            double d1 = (double)(cmds[1].t - cmds[0].t) / 1e6, d2 = (double)(cmds[2].t - cmds[1].t) / 1e6;
            QT_CHECK(cmds[2].np == 1 && cmds[2].p[0] == 0x55, "COLMOD parameter 0x%02X, want 0x55", cmds[2].p[0]);
            QT_CHECK(cmds[3].np == 1 && (cmds[3].p[0] & 0xE0) == g.madctl, "MADCTL 0x%02X, rotation bits want 0x%02X",
                     cmds[3].p[0], g.madctl);
            QT_CHECK(d1 >= 120.0, "SWRESET -> SLPOUT %.1f ms, want >= 120", d1);
            QT_CHECK(d2 >= 120.0, "SLPOUT -> next command %.1f ms, want >= 120", d2);
            printf("  delays: SWRESET->SLPOUT %.1f ms, SLPOUT->COLMOD %.1f ms\n", d1, d2);
            /* the reset pulse, from the gpio_value trace */
            {
                int saw_low = -1, rise = -1;
                for (int i = 0; i < nedges; i++)
                    if (edges[i].line == 1) {
                        if (edges[i].value == 0 && saw_low < 0 && edges[i].t_b < cmds[0].t) saw_low = i;
                        if (edges[i].value == 1 && saw_low >= 0 && rise < 0 && edges[i].t_b <= cmds[0].t) rise = i;
                    }
                QT_CHECK(saw_low >= 0 && rise >= 0, "RESET pulse (low, then high) before SWRESET (%d gpio events)", nedges);
                if (saw_low >= 0 && rise >= 0) {
                    double lo = (double)(edges[rise].t_b - edges[saw_low].t_b) / 1e6;
                    double gap = (double)(cmds[0].t - edges[rise].t_b) / 1e6;
                    QT_CHECK(lo >= 0.01, "RESET low for %.2f ms, want >= 10 us", lo);
                    QT_CHECK(gap >= 120.0, "RESET high -> SWRESET %.1f ms, want >= 120", gap);
                    printf("  RESET low %.2f ms; RESET high -> SWRESET %.1f ms\n", lo, gap);
                }
            }
        }
    }
    /* Speeds, mode, bits per word, message sizes. */
    {
        long bad_speed = 0, bad_mode = 0;
        uint32_t init_hz = x->speed < 10000000u ? x->speed : 10000000u;
        uint32_t msg = 0;
        size_t sum = 0, maxmsg = 0, nmsg = 0, over = 0;
        for (size_t i = 0; i < nrecs; i++) {
            const struct rec *h = recs[i].h;
            uint32_t want = i < first_caset_rec ? init_hz : x->speed;
            if (h->speed != want) bad_speed++;
            if (h->mode != x->mode || h->bpw != 8) bad_mode++;
            if (i == 0 || h->msg != msg) {
                if (sum > maxmsg) maxmsg = sum;
                if (sum > bufsiz) over++;
                sum = 0;
                msg = h->msg;
                nmsg++;
            }
            sum += h->len;
        }
        if (sum > maxmsg) maxmsg = sum;
        if (sum > bufsiz) over++;
        QT_CHECK(bad_speed == 0, "%ld transfers at the wrong speed (init %u Hz, then %u Hz)", bad_speed, init_hz,
                 x->speed);
        QT_CHECK(bad_mode == 0, "%ld transfers not SPI mode %d / 8 bits", bad_mode, x->mode);
        QT_CHECK(over == 0, "%zu messages over bufsiz %zu", over, bufsiz);
        printf("  %zu SPI messages, largest %zu bytes (bufsiz %zu)\n", nmsg, maxmsg, bufsiz);
    }
    /* The first frame: pixel bytes == the framebuffer, RGB565 big-endian. */
    QT_CHECK(dump0 && dn == frame_bytes, "dump %s: %zu bytes, want %zu", x->dump0, dn, frame_bytes);
    QT_CHECK(got0 == frame_bytes && dump0 && memcmp(frame0, dump0, frame_bytes) == 0,
             "first frame: %zu pixel bytes on the wire equal the framebuffer (%zu bytes)", got0, frame_bytes);
    /* Backlight: on while frames run (after the first), off at the end. */
    if (full_run) {
        int on = x->active_low ? 0 : 1, off = !on;
        long during = 0, during_bad = 0;
        size_t last_pixel_rec = 0;
        for (size_t i = 0; i < ncmds; i++)
            if (cmds[i].cmd == 0x2C) last_pixel_rec = cmds[i].rec;
        for (size_t i = 0; i < nrecs; i++)
            if (recs[i].h->len > 1000 && i <= last_pixel_rec && recs[i].h->bl != 0xff) {
                if (recs[i].h->bl == on) during++;
                else if (during) during_bad++;
            }
        QT_CHECK(during > 0 && during_bad == 0, "backlight (physical %d = on%s) during frames: %ld on, %ld off after on",
                 on, x->active_low ? ", active-low" : "", during, during_bad);
        if (x->keep_on) {
            int slept = 0;
            for (size_t i = 7; i < ncmds; i++)
                if (cmds[i].cmd == 0x28 || cmds[i].cmd == 0x10) slept = 1;
            QT_CHECK(!slept && ncmds > 0 && cmds[ncmds - 1].cmd == 0x2C, "--keep-on: no DISPOFF/SLPIN, last 0x%02X",
                     ncmds ? cmds[ncmds - 1].cmd : 0);
        } else {
            QT_CHECK(ncmds >= 2 && cmds[ncmds - 2].cmd == 0x28 && cmds[ncmds - 1].cmd == 0x10,
                     "ends with DISPOFF, SLPIN (last 0x%02X)", ncmds ? cmds[ncmds - 1].cmd : 0);
            QT_CHECK(ncmds >= 2 && recs[cmds[ncmds - 2].rec].h->bl == off,
                     "backlight off (physical %d) before DISPOFF", off);
        }
        /* initial level of the backlight at the first command: off */
        QT_CHECK(nrecs > 0 && recs[0].h->bl == off, "backlight off (physical %d) during init", off);
    }
    /* Replay into the emulator: timing rules and the final glass. */
    if (x->dumplast) {
        static qle_panel emu;
        size_t ln = 0;
        uint8_t *last = read_file(x->dumplast, &ln);
        uint64_t t0 = nrecs ? recs[0].h->t : 0;
        int ei = 0;
        long bad = 0;
        qle_init(&emu, qle_module_for(x->model));
        for (int i = 0; i < nedges; i++)
            if (edges[i].t_b < t0) t0 = edges[i].t_b;
        for (size_t i = 0; i < nrecs; i++) {
            const struct rec *h = recs[i].h;
            while (ei < nedges && edges[ei].t_b <= h->t) {
                if (edges[ei].line == 1) {
                    uint32_t ms = (uint32_t)((edges[ei].t_b - t0) / 1000000u);
                    if (ms > emu.clock_ms) qle_delay(&emu, ms - emu.clock_ms);
                    qle_reset_pin(&emu, edges[ei].value);
                }
                ei++;
            }
            {
                uint32_t ms = (uint32_t)((h->t - t0) / 1000000u);
                if (ms > emu.clock_ms) qle_delay(&emu, ms - emu.clock_ms);
            }
            if (h->dc == 0) qle_cmd(&emu, recs[i].d, h->len);
            else qle_data(&emu, recs[i].d, h->len);
        }
        if (!QT_CHECK(emu.violations == 0, "emulator replay: %u violations (%s)", emu.violations, emu.first_violation)) {
            printf("  edges (ms from the first record):");
            for (int i = 0; i < nedges && i < 12; i++)
                printf(" [line %d -> %d at %.2f..%.2f]", edges[i].line, edges[i].value,
                       ((double)edges[i].t_a - (double)recs[0].h->t) / 1e6, ((double)edges[i].t_b - (double)recs[0].h->t) / 1e6);
            printf("\n  records: first %.2f, last %.2f ms\n", 0.0, ((double)recs[nrecs - 1].h->t - (double)recs[0].h->t) / 1e6);
        }
        QT_CHECK(last && ln == frame_bytes, "last picture dump %zu bytes", ln);
        if (last && ln == frame_bytes) {
            int gw = emu.mod->glass_w, gh = emu.mod->glass_h;
            for (int gy = 0; gy < gh; gy++)
                for (int gx = 0; gx < gw; gx++) {
                    int px, py;
                    uint16_t got, want;
                    switch (x->rotation) {
                    case 0: px = gx; py = gy; break;
                    case 1: px = gy; py = gw - 1 - gx; break;
                    case 2: px = gw - 1 - gx; py = gh - 1 - gy; break;
                    default: px = gh - 1 - gy; py = gx; break;
                    }
                    want = (uint16_t)(last[((size_t)py * g.width + px) * 2] << 8 | last[((size_t)py * g.width + px) * 2 + 1]);
                    if (!qle_glass(&emu, gx, gy, &got) || got != want) bad++;
                }
            QT_CHECK(bad == 0, "emulated glass from the wire = last picture turned by rotation %d: %ld pixels differ",
                     x->rotation, bad);
        }
        free(last);
    }
    free(frame0);
    free(dump0);
}

/* ------------------------------------------------------------ scenarios */
static char *demo_argv[64];
static int demo_argc;
static char numbuf[16][24];
static void argv_reset(const char *demo)
{
    demo_argc = 0;
    demo_argv[demo_argc++] = (char *)(uintptr_t)demo;
    demo_argv[demo_argc] = NULL;
}
static void arg(const char *a)
{
    demo_argv[demo_argc++] = (char *)(uintptr_t)a;
    demo_argv[demo_argc] = NULL;
}
static const char *num(long v)
{
    static int k;
    k = (k + 1) % 16;
    snprintf(numbuf[k], sizeof numbuf[k], "%ld", v);
    return numbuf[k];
}

static void scenario_frames(const char *demo, const char *tag, const expect *x, int frames, int term_ms)
{
    char name[160];
    int rc;
    pthread_t te_thread;
    const char *signame = x->sig == SIGINT ? "SIGINT" : "SIGTERM";
    snprintf(name, sizeof name, "%s: %s %s rotation %d mode %d %u Hz%s%s%s%s%s", tag, demo, x->panel, x->rotation,
             x->mode, x->speed, x->active_low ? " backlight active-low" : "", x->te ? " TE" : "",
             x->keep_on ? " --keep-on" : "", term_ms ? ", stopped by " : "", term_ms ? signame : "");
    qt_case(name);
    log_clear();
    argv_reset(demo);
    arg("--spi"); arg("/dev/spidev0.0");
    arg("--gpiochip"); arg(chipname);
    arg("--dc"); arg("0");
    arg("--reset"); arg("1");
    arg("--backlight"); arg("2");
    if (x->active_low) arg("--backlight-active-low");
    arg("--panel"); arg(x->panel);
    arg("--rotation"); arg(num(x->rotation));
    arg("--mode"); arg(num(x->mode));
    arg("--speed"); arg(num((long)x->speed));
    arg("--frames"); arg(num(frames));
    arg("--band-lines"); arg("16");
    arg("--dump-frame"); arg(x->dump0);
    arg("--dump-last"); arg(x->dumplast);
    arg("--consumer"); arg("qlight-vm");
    if (x->te) { arg("--te"); arg("3"); }
    unlink(x->dump0);
    unlink(x->dumplast);
    signal_after_file = x->dump0; /* a stop signal comes after the first frame */
    if (x->keep_on) arg("--keep-on");
    poll_start();
    te_stop = 0;
    if (x->te) pthread_create(&te_thread, NULL, te_toggler, NULL);
    rc = run_as(demo_argv, term_ms, x->sig ? x->sig : SIGTERM, 0);
    if (x->te) {
        te_stop = 1;
        pthread_join(te_thread, NULL);
    }
    poll_end();
    log_load();
    QT_CHECK(rc == 0, "exit status %d, want 0", rc);
    if (term_ms) {
        char want[64];
        snprintf(want, sizeof want, "stopped by %s", signame);
        QT_CHECK(strstr(out, want) != NULL, "reports '%s'", want);
    }
    if (x->te) {
        const char *t = strstr(out, "TE: ");
        QT_CHECK(t && atoi(t + 4) > 0, "frames waited for TE edges (%s)", t ? "see output" : "no TE line");
    }
    if (x->speed > ql_panel_max_write_hz(x->model))
        QT_CHECK(strstr(out, "warning") && strstr(out, "datasheet"), "warns above the datasheet clock");
    else
        QT_CHECK(!strstr(out, "warning"), "no warning at %u Hz", x->speed);
    analyze(x, 1);
    QT_CHECK(lines_free(), "every line released after exit");
    if (qt_case_fail) show_output();
    else {
        const char *p = strstr(out, " frames in "), *e;
        while (p && p > out && p[-1] != '\n') p--;
        e = p ? strchr(p, '\n') : NULL;
        if (p) printf("  %.*s\n", (int)(e ? e - p : 200), p);
    }
    qt_end();
}

static void scenario_error(const char *demo, const char *tag, const char *const extra[], const char *want1,
                           const char *want2, int hold_dc)
{
    char name[200];
    struct gpiod_chip *hc = NULL;
    struct gpiod_line *hl = NULL;
    int rc;
    snprintf(name, sizeof name, "%s: %s exits with a clear error", tag, demo);
    qt_case(name);
    if (hold_dc) {
        hc = gpiod_chip_open_lookup(chipname);
        hl = hc ? gpiod_chip_get_line(hc, 0) : NULL;
        QT_CHECK(hl && gpiod_line_request_output(hl, "vm-holder", 0) == 0, "holder takes DC");
    }
    log_clear();
    argv_reset(demo);
    for (int i = 0; extra[i]; i++) arg(extra[i]);
    rc = run(demo_argv, 0);
    log_load();
    QT_CHECK(rc == 1, "exit status %d, want 1", rc);
    QT_CHECK(strstr(out, want1) != NULL, "message names the problem ('%s')", want1);
    if (want2) QT_CHECK(strstr(out, want2) != NULL, "message says more ('%s')", want2);
    QT_CHECK(nrecs == 0, "%zu SPI transfers, want none", nrecs);
    if (hold_dc) {
        char who[64];
        QT_CHECK(line_used(0, who, sizeof who) == 1 && !strcmp(who, "vm-holder"), "holder still owns DC ('%s')", who);
        gpiod_line_release(hl);
        gpiod_chip_close(hc);
    }
    QT_CHECK(lines_free(), "nothing left requested");
    if (qt_case_fail) show_output();
    else printf("  message: %s", strstr(out, "qlight-panel: ") ? strstr(out, "qlight-panel: ") : out);
    qt_end();
}

/* Not root: the message names the device's group. */
static void scenario_permission(const char *demo, const char *tag)
{
    char name[160];
    int rc;
    snprintf(name, sizeof name, "%s: %s as a user outside group 'spi': permission message", tag, demo);
    qt_case(name);
    QT_CHECK(chown("/dev/spidev0.0", 0, 123) == 0 && chmod("/dev/spidev0.0", 0660) == 0, "chgrp spi /dev/spidev0.0");
    log_clear();
    argv_reset(demo);
    arg("--gpiochip"); arg(chipname);
    arg("--dc"); arg("0");
    arg("--frames"); arg("1");
    rc = run_as(demo_argv, 0, SIGTERM, 1000);
    QT_CHECK(rc == 1, "exit status %d, want 1", rc);
    QT_CHECK(strstr(out, "permission denied on /dev/spidev0.0") != NULL, "says permission denied");
    QT_CHECK(strstr(out, "group 'spi'") && strstr(out, "usermod -aG spi"), "names the group and the fix");
    if (chown("/dev/spidev0.0", 0, 0) != 0 || chmod("/dev/spidev0.0", 0600) != 0) printf("  cannot restore\n");
    QT_CHECK(lines_free(), "nothing left requested");
    if (qt_case_fail) show_output();
    else printf("  message: %s", strstr(out, "qlight-panel: ") ? strstr(out, "qlight-panel: ") : out);
    qt_end();
}

/* The controller fails a transfer mid-frame: error message, panel put to
 * sleep all the same, lines released. */
static void scenario_spi_failure(const char *demo, const char *tag)
{
    char name[160];
    int rc;
    FILE *f;
    snprintf(name, sizeof name, "%s: %s SPI transfer failing mid-frame: clear error, clean exit", tag, demo);
    qt_case(name);
    log_clear();
    f = fopen("/sys/module/spisim/parameters/fail_msg", "w");
    QT_CHECK(f && fprintf(f, "40\n") > 0 && fclose(f) == 0, "arm the recorder to fail message 40");
    argv_reset(demo);
    arg("--gpiochip"); arg(chipname);
    arg("--dc"); arg("0");
    arg("--reset"); arg("1");
    arg("--backlight"); arg("2");
    arg("--frames"); arg("3");
    rc = run(demo_argv, 0);
    f = fopen("/sys/module/spisim/parameters/fail_msg", "w");
    if (f) {
        fprintf(f, "0\n");
        fclose(f);
    }
    log_load();
    QT_CHECK(rc == 1, "exit status %d, want 1", rc);
    QT_CHECK(strstr(out, "SPI transfer failed") != NULL, "names the failure");
    {
        int n = 0;
        uint8_t last2[2] = {0, 0};
        for (size_t i = 0; i < nrecs; i++)
            if (recs[i].h->dc == 0 && recs[i].h->len == 1) {
                last2[0] = last2[1];
                last2[1] = recs[i].d[0];
                n++;
            }
        QT_CHECK(n >= 2 && last2[0] == 0x28 && last2[1] == 0x10, "still ends with DISPOFF, SLPIN (%02X %02X)", last2[0],
                 last2[1]);
    }
    QT_CHECK(lines_free(), "every line released");
    if (qt_case_fail) show_output();
    else printf("  message: %s", strstr(out, "qlight-panel: sending") ? strstr(out, "qlight-panel: sending") : out);
    qt_end();
}

/* A stop signal during the init sequence: init completes (its delays are
 * waited out), no frame is drawn, the panel is put to sleep, lines freed. */
static void scenario_signal_init(const char *demo, const char *tag)
{
    char name[160];
    int rc, n = 0;
    uint8_t first = 0, last2[2] = {0, 0};
    snprintf(name, sizeof name, "%s: %s SIGTERM during the init sequence: clean stop", tag, demo);
    qt_case(name);
    log_clear();
    argv_reset(demo);
    arg("--gpiochip"); arg(chipname);
    arg("--dc"); arg("0");
    arg("--reset"); arg("1");
    arg("--backlight"); arg("2");
    arg("--frames"); arg("0");
    signal_after_file = NULL;
    rc = run_as(demo_argv, 200, SIGTERM, 0);
    log_load();
    QT_CHECK(rc == 0, "exit status %d, want 0", rc);
    QT_CHECK(strstr(out, "0 frames") && strstr(out, "stopped by SIGTERM"), "no frame, reports the stop");
    for (size_t i = 0; i < nrecs; i++)
        if (recs[i].h->dc == 0 && recs[i].h->len == 1) {
            if (n++ == 0) first = recs[i].d[0];
            last2[0] = last2[1];
            last2[1] = recs[i].d[0];
        }
    QT_CHECK(first == 0x01 && n == 9 && last2[0] == 0x28 && last2[1] == 0x10,
             "init (7 commands) then DISPOFF, SLPIN: %d commands, first %02X, last %02X %02X", n, first, last2[0],
             last2[1]);
    QT_CHECK(lines_free(), "every line released");
    if (qt_case_fail) show_output();
    qt_end();
}

int main(int argc, char **argv)
{
    char b[32];
    FILE *f;
    chipname = getenv("SIM_CHIP");
    simdir = getenv("SIM_DIR");
    if (getenv("SIM_BASE")) gpio_base = atoi(getenv("SIM_BASE"));
    if (!chipname || !simdir || argc < 2) {
        printf("usage: SIM_CHIP=gpiochipN SIM_DIR=... vmcheck DEMO...\n");
        return 2;
    }
    f = fopen("/sys/module/spidev/parameters/bufsiz", "r");
    if (f && fgets(b, sizeof b, f)) bufsiz = (size_t)strtoul(b, NULL, 10);
    if (f) fclose(f);
    printf("vmcheck: chip %s, spidev bufsiz %zu\n", chipname, bufsiz);
    for (int d = 1; d < argc; d++) {
        const char *demo = argv[d];
        const char *tag = strstr(demo, "v2") ? "libgpiod v2" : "libgpiod v1";
        int v2 = strstr(demo, "v2") != NULL;
        expect a = {"st7789-240x240", QL_PANEL_ST7789_240X240, 1, 3, 0, 0, 32000000u, "/tmp/f0.bin", "/tmp/fl.bin", 0, 0};
        expect bl = {"st7789-135x240", QL_PANEL_ST7789_135X240, 3, 0, 1, 0, 20000000u, "/tmp/f0.bin", "/tmp/fl.bin", 1, 0};
        expect c = {"ili9341", QL_PANEL_ILI9341_240X320, 2, 0, 0, 0, 40000000u, "/tmp/f0.bin", "/tmp/fl.bin", 0,
                    v2 ? SIGINT : SIGTERM};
        expect k = {"st7789-240x320", QL_PANEL_ST7789_240X320, 0, 0, 0, 1, 62500000u, "/tmp/f0.bin", "/tmp/fl.bin", 0, 0};
        static const char *const busy[] = {"--gpiochip", NULL, "--dc", "0", "--reset", "1", "--backlight", "2",
                                           "--frames", "1", NULL};
        static const char *bad_chip[] = {"--gpiochip", "gpiochip99", "--dc", "0", "--frames", "1", NULL};
        static const char *bad_off[] = {"--gpiochip", NULL, "--dc", "42", "--frames", "1", NULL};
        static const char *no_spi[] = {"--spi", "/dev/spidev7.7", "--gpiochip", NULL, "--dc", "0", NULL};
        const char *busy_args[16];
        memcpy(busy_args, busy, sizeof busy);
        busy_args[1] = chipname;
        bad_off[1] = chipname;
        no_spi[3] = chipname;
        scenario_frames(demo, tag, &a, 3, 0);
        scenario_frames(demo, tag, &bl, 2, 0);
        scenario_frames(demo, tag, &c, 0, 1200);
        scenario_frames(demo, tag, &k, 3, 0);
        scenario_signal_init(demo, tag);
        scenario_permission(demo, tag);
        scenario_spi_failure(demo, tag);
        scenario_error(demo, tag, busy_args, "already in use by 'vm-holder'", "DC line 0", 1);
        scenario_error(demo, tag, bad_chip, "no GPIO chip 'gpiochip99'", "gpiodetect", 0);
        scenario_error(demo, tag, bad_off, "has lines 0..7", "DC line 42", 0);
        scenario_error(demo, tag, no_spi, "/dev/spidev7.7 does not exist", "enable SPI", 0);
    }
    return qt_summary();
}
