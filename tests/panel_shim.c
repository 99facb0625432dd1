/*
 * tests/panel_shim.c - an LD_PRELOAD shim that lets tests/panel_port_check.sh
 * drive build/qlight-panel's hardware path without hardware.
 *
 * Always built in:
 *   - ioctl(): SPI_IOC_* requests on a regular file succeed (mode, bits,
 *     speed, and SPI_IOC_MESSAGE, which "sends" every byte); other requests
 *     on a regular file fail with ENOTTY, everything else goes to libc.
 *     SHIM_FAIL_MSG=N fails the Nth message with EIO.
 *   - sigaction(): SHIM_RAISE_INT=1 raises SIGINT right after the SIGHUP
 *     handler is installed (a Ctrl-C during setup).
 * With -DSHIM_GPIOD (the binary must use libgpiod v1 dynamically), a fake
 * libgpiod v1: the chip "fake" with 64 lines; every other name fails with
 * ENOENT.  SHIM_DC=N names the DC line, so 1-byte messages sent with DC low
 * are logged as commands.  SHIM_FAIL_LINE=N SHIM_FAIL_VALUE=V fail setting
 * line N to V (EIO) the SHIM_FAIL_NTH-th time (default 1); SHIM_FAIL_CMD=0xNN fails the message carrying command
 * NN.  SHIM_TRACE=FILE appends "cmd NN", "set N V", "release N", "close".
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <linux/spi/spidev.h>

static long envl(const char *n, long d)
{
    const char *s = getenv(n);
    return s ? strtol(s, NULL, 0) : d;
}

static void trace(const char *fmt, ...)
{
    const char *path = getenv("SHIM_TRACE");
    FILE *f;
    va_list ap;
    if (!path || !(f = fopen(path, "a"))) return;
    va_start(ap, fmt);
    vfprintf(f, fmt, ap);
    va_end(ap);
    fputc('\n', f);
    fclose(f);
}

static int dc_level = -1;
static long nmsg;

static int is_regular(int fd)
{
    struct stat st;
    return fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
}

int ioctl(int fd, unsigned long req, ...)
{
    static int (*real)(int, unsigned long, ...);
    va_list ap;
    void *arg;
    va_start(ap, req);
    arg = va_arg(ap, void *);
    va_end(ap);
    if (!real) real = (int (*)(int, unsigned long, ...))dlsym(RTLD_NEXT, "ioctl");
    if (!is_regular(fd)) return real(fd, req, arg);
    if (_IOC_TYPE(req) != SPI_IOC_MAGIC) {
        errno = ENOTTY;
        return -1;
    }
    if (_IOC_NR(req) == 0 && _IOC_DIR(req) == _IOC_WRITE) {
        const struct spi_ioc_transfer *t = arg;
        unsigned n = _IOC_SIZE(req) / sizeof *t;
        long total = 0;
        nmsg++;
        for (unsigned i = 0; i < n; i++) total += t[i].len;
        if (nmsg == envl("SHIM_FAIL_MSG", -1)) {
            errno = EIO;
            return -1;
        }
        if (total == 1 && dc_level == 0) {
            unsigned c = *(const uint8_t *)(uintptr_t)t[0].tx_buf;
            trace("cmd %02x", c);
            if ((long)c == envl("SHIM_FAIL_CMD", -1)) {
                errno = EIO;
                return -1;
            }
        }
        return (int)total;
    }
    return 0;
}

int sigaction(int sig, const struct sigaction *a, struct sigaction *o)
{
    static int (*real)(int, const struct sigaction *, struct sigaction *);
    int r;
    if (!real) real = (int (*)(int, const struct sigaction *, struct sigaction *))dlsym(RTLD_NEXT, "sigaction");
    r = real(sig, a, o);
    if (sig == SIGHUP && a && a->sa_handler != SIG_DFL && a->sa_handler != SIG_IGN && envl("SHIM_RAISE_INT", 0))
        raise(SIGINT);
    return r;
}

#ifdef SHIM_GPIOD
#include <gpiod.h>
#include <time.h>

struct gpiod_chip { int unused; };
struct gpiod_line { unsigned off; int requested; };
static struct gpiod_chip the_chip;
static struct gpiod_line lines[64];
static long fail_count;

const char *gpiod_version_string(void) { return "shim"; }

static struct gpiod_chip *open_fake(const char *name)
{
    if (strcmp(name, "fake") != 0) {
        errno = ENOENT;
        return NULL;
    }
    return &the_chip;
}
struct gpiod_chip *gpiod_chip_open_lookup(const char *d) { return open_fake(d); }
struct gpiod_chip *gpiod_chip_open(const char *p) { return open_fake(p); }
void gpiod_chip_close(struct gpiod_chip *c) { (void)c; trace("close"); }
unsigned gpiod_chip_num_lines(struct gpiod_chip *c) { (void)c; return 64; }
const char *gpiod_chip_name(struct gpiod_chip *c) { (void)c; return "gpiochipF"; }
const char *gpiod_chip_label(struct gpiod_chip *c) { (void)c; return "fake"; }
struct gpiod_line *gpiod_chip_get_line(struct gpiod_chip *c, unsigned o)
{
    (void)c;
    if (o >= 64) {
        errno = EINVAL;
        return NULL;
    }
    lines[o].off = o;
    return &lines[o];
}
int gpiod_line_request_output_flags(struct gpiod_line *l, const char *consumer, int flags, int v)
{
    (void)consumer;
    (void)flags;
    l->requested = 1;
    if ((long)l->off == envl("SHIM_DC", -1)) dc_level = v;
    return 0;
}
int gpiod_line_request_rising_edge_events(struct gpiod_line *l, const char *consumer)
{
    (void)consumer;
    l->requested = 1;
    return 0;
}
int gpiod_line_update(struct gpiod_line *l) { (void)l; return 0; }
const char *gpiod_line_consumer(struct gpiod_line *l) { (void)l; return "other"; }
void gpiod_line_release(struct gpiod_line *l)
{
    l->requested = 0;
    trace("release %u", l->off);
}
int gpiod_line_set_value(struct gpiod_line *l, int v)
{
    if ((long)l->off == envl("SHIM_FAIL_LINE", -1) && v == envl("SHIM_FAIL_VALUE", -1) &&
        ++fail_count == envl("SHIM_FAIL_NTH", 1)) {
        errno = EIO;
        return -1;
    }
    if ((long)l->off == envl("SHIM_DC", -1)) dc_level = v;
    else trace("set %u %d", l->off, v);
    return 0;
}
int gpiod_line_event_wait(struct gpiod_line *l, const struct timespec *ts)
{
    (void)l;
    nanosleep(ts, NULL);
    return 1;
}
int gpiod_line_event_read(struct gpiod_line *l, struct gpiod_line_event *ev)
{
    (void)l;
    memset(ev, 0, sizeof *ev);
    return 0;
}
#endif
