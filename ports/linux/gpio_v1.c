/* ports/linux/gpio_v1.c - gpio.h on libgpiod 1.x (Debian 12: 1.6.3). */
#include "gpio.h"
#include "errmsg.h"

#include <errno.h>
#include <gpiod.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

static const char *const line_names[QLP_LINES] = {"DC", "RESET", "backlight", "TE"};

struct qlp_gpio {
    struct gpiod_chip *chip;
    struct gpiod_line *line[QLP_LINES];
};

const char *qlp_gpio_api(void)
{
    static char buf[48];
    snprintf(buf, sizeof buf, "libgpiod v1 (%s)", gpiod_version_string());
    return buf;
}

void qlp_gpio_close(qlp_gpio *g)
{
    if (!g) return;
    for (int i = 0; i < QLP_LINES; i++)
        if (g->line[i]) gpiod_line_release(g->line[i]);
    if (g->chip) gpiod_chip_close(g->chip);
    free(g);
}

static void open_error(const char *chip, char *err, size_t errlen)
{
    int e = errno;
    char path[4096];
    qlp_gpio_chip_path(chip, path, sizeof path);
    qlp_gpio_open_msg(chip, path, e, err, errlen);
}

qlp_gpio *qlp_gpio_open(const qlp_gpio_config *cfg, char *err, size_t errlen)
{
    const char *consumer = cfg->consumer && *cfg->consumer ? cfg->consumer : "qlight";
    qlp_gpio *g;
    unsigned n;
    if (cfg->offset[QLP_LINE_DC] < 0) {
        snprintf(err, errlen, "the DC line is required (--dc N)");
        return NULL;
    }
    g = calloc(1, sizeof *g);
    if (!g) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    errno = 0;
    /* A name with a '/' is a path, as in gpio_v2.c: gpiod_chip_open_lookup
     * would put /dev/ in front of it unless it starts with /dev/, and report
     * ENOENT for an existing file, whatever the real error. */
    if (strchr(cfg->chip, '/')) g->chip = gpiod_chip_open(cfg->chip);
    else g->chip = gpiod_chip_open_lookup(cfg->chip);
    if (!g->chip) {
        open_error(cfg->chip, err, errlen);
        free(g);
        return NULL;
    }
    n = gpiod_chip_num_lines(g->chip);
    for (int i = 0; i < QLP_LINES; i++) {
        int off = cfg->offset[i], r, flags = 0, init = 0;
        struct gpiod_line *l;
        if (off < 0) continue;
        if ((unsigned)off >= n) {
            snprintf(err, errlen, "%s line %d: chip %s (%s) has lines 0..%u; check the offset with 'gpioinfo %s'",
                     line_names[i], off, gpiod_chip_name(g->chip), gpiod_chip_label(g->chip), n - 1,
                     gpiod_chip_name(g->chip));
            goto fail;
        }
        for (int j = 0; j < i; j++)
            if (cfg->offset[j] == off) {
                snprintf(err, errlen, "%s and %s are both line %d", line_names[j], line_names[i], off);
                goto fail;
            }
        l = gpiod_chip_get_line(g->chip, (unsigned)off);
        if (!l) {
            snprintf(err, errlen, "%s line %d: %s", line_names[i], off, strerror(errno));
            goto fail;
        }
        if (i == QLP_LINE_BL && cfg->backlight_active_low) flags |= GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW;
        if (i == QLP_LINE_RESET) init = 1;
        if (i == QLP_LINE_TE) r = gpiod_line_request_rising_edge_events(l, consumer);
        else r = gpiod_line_request_output_flags(l, consumer, flags, init);
        if (r < 0) {
            int e = errno;
            if (e == EBUSY) {
                const char *who;
                gpiod_line_update(l);
                who = gpiod_line_consumer(l);
                snprintf(err, errlen,
                         "%s line %d of %s is already in use by '%s': stop that program or free the pin "
                         "(a device-tree overlay may claim it; 'gpioinfo %s' shows the users)",
                         line_names[i], off, gpiod_chip_name(g->chip), who ? who : "?",
                         gpiod_chip_name(g->chip));
            } else if (e == EACCES || e == EPERM) {
                char path[128];
                qlp_gpio_chip_path(cfg->chip, path, sizeof path);
                qlp_perm_msg(err, errlen, path, e);
            } else {
                snprintf(err, errlen, "cannot request %s line %d: %s", line_names[i], off, strerror(e));
            }
            goto fail;
        }
        g->line[i] = l;
    }
    return g;
fail:
    qlp_gpio_close(g);
    return NULL;
}

int qlp_gpio_set(qlp_gpio *g, int line, int value, char *err, size_t errlen)
{
    if (line < 0 || line >= QLP_LINES || line == QLP_LINE_TE || !g->line[line]) return 0;
    if (gpiod_line_set_value(g->line[line], value ? 1 : 0) < 0) {
        snprintf(err, errlen, "setting %s: %s", line_names[line], strerror(errno));
        return -1;
    }
    return 0;
}

int qlp_gpio_wait_te(qlp_gpio *g, int timeout_ms, char *err, size_t errlen)
{
    struct timespec ts;
    struct gpiod_line_event ev;
    int r;
    if (!g->line[QLP_LINE_TE]) return 0;
    ts.tv_sec = timeout_ms / 1000;
    ts.tv_nsec = (long)(timeout_ms % 1000) * 1000000L;
    r = gpiod_line_event_wait(g->line[QLP_LINE_TE], &ts);
    if (r < 0) {
        if (errno == EINTR) return 0;
        snprintf(err, errlen, "waiting for TE: %s", strerror(errno));
        return -1;
    }
    if (r == 0) return 0;
    if (gpiod_line_event_read(g->line[QLP_LINE_TE], &ev) < 0) {
        snprintf(err, errlen, "reading TE event: %s", strerror(errno));
        return -1;
    }
    return 1;
}
