/* ports/linux/gpio_v2.c - gpio.h on libgpiod >= 2.0. */
#include "gpio.h"
#include "errmsg.h"

#include <errno.h>
#include <gpiod.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char *const line_names[QLP_LINES] = {"DC", "RESET", "backlight", "TE"};

struct qlp_gpio {
    struct gpiod_chip *chip;
    struct gpiod_line_request *req;
    struct gpiod_edge_event_buffer *events;
    int offset[QLP_LINES];
    char name[64];
};

const char *qlp_gpio_api(void)
{
    static char buf[48];
    snprintf(buf, sizeof buf, "libgpiod v2 (%s)", gpiod_api_version());
    return buf;
}

void qlp_gpio_close(qlp_gpio *g)
{
    if (!g) return;
    if (g->req) gpiod_line_request_release(g->req);
    if (g->events) gpiod_edge_event_buffer_free(g->events);
    if (g->chip) gpiod_chip_close(g->chip);
    free(g);
}

/* Consumer of a line, or "?" (into buf). */
static const char *line_user(struct gpiod_chip *chip, unsigned off, char *buf, size_t n, int *used)
{
    struct gpiod_line_info *li = gpiod_chip_get_line_info(chip, off);
    *used = 0;
    snprintf(buf, n, "?");
    if (li) {
        const char *c = gpiod_line_info_get_consumer(li);
        *used = gpiod_line_info_is_used(li);
        if (c) snprintf(buf, n, "%s", c);
        gpiod_line_info_free(li);
    }
    return buf;
}

qlp_gpio *qlp_gpio_open(const qlp_gpio_config *cfg, char *err, size_t errlen)
{
    const char *consumer = cfg->consumer && *cfg->consumer ? cfg->consumer : "qlight";
    char path[4096];
    qlp_gpio *g;
    struct gpiod_chip_info *info;
    struct gpiod_line_config *lc = NULL;
    struct gpiod_request_config *rc = NULL;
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
    qlp_gpio_chip_path(cfg->chip, path, sizeof path);
    g->chip = gpiod_chip_open(path);
    if (!g->chip) {
        qlp_gpio_open_msg(cfg->chip, path, errno, err, errlen);
        free(g);
        return NULL;
    }
    info = gpiod_chip_get_info(g->chip);
    if (!info) {
        snprintf(err, errlen, "GPIO chip %s: %s", path, strerror(errno));
        goto fail;
    }
    n = (unsigned)gpiod_chip_info_get_num_lines(info);
    snprintf(g->name, sizeof g->name, "%s", gpiod_chip_info_get_name(info));
    {
        char label[64];
        snprintf(label, sizeof label, "%s", gpiod_chip_info_get_label(info));
        gpiod_chip_info_free(info);
        for (int i = 0; i < QLP_LINES; i++) {
            int off = cfg->offset[i];
            g->offset[i] = -1;
            if (off < 0) continue;
            if ((unsigned)off >= n) {
                snprintf(err, errlen, "%s line %d: chip %s (%s) has lines 0..%u; check the offset with 'gpioinfo %s'",
                         line_names[i], off, g->name, label, n - 1, g->name);
                goto fail;
            }
            for (int j = 0; j < i; j++)
                if (cfg->offset[j] == off) {
                    snprintf(err, errlen, "%s and %s are both line %d", line_names[j], line_names[i], off);
                    goto fail;
                }
        }
    }
    lc = gpiod_line_config_new();
    rc = gpiod_request_config_new();
    if (!lc || !rc) {
        snprintf(err, errlen, "out of memory");
        goto fail;
    }
    gpiod_request_config_set_consumer(rc, consumer);
    for (int i = 0; i < QLP_LINES; i++) {
        struct gpiod_line_settings *ls;
        unsigned off;
        int r;
        if (cfg->offset[i] < 0) continue;
        off = (unsigned)cfg->offset[i];
        ls = gpiod_line_settings_new();
        if (!ls) {
            snprintf(err, errlen, "out of memory");
            goto fail;
        }
        if (i == QLP_LINE_TE) {
            gpiod_line_settings_set_direction(ls, GPIOD_LINE_DIRECTION_INPUT);
            gpiod_line_settings_set_edge_detection(ls, GPIOD_LINE_EDGE_RISING);
        } else {
            gpiod_line_settings_set_direction(ls, GPIOD_LINE_DIRECTION_OUTPUT);
            if (i == QLP_LINE_BL && cfg->backlight_active_low) gpiod_line_settings_set_active_low(ls, true);
            gpiod_line_settings_set_output_value(ls, i == QLP_LINE_RESET ? GPIOD_LINE_VALUE_ACTIVE
                                                                         : GPIOD_LINE_VALUE_INACTIVE);
        }
        r = gpiod_line_config_add_line_settings(lc, &off, 1, ls);
        gpiod_line_settings_free(ls);
        if (r < 0) {
            snprintf(err, errlen, "line settings for %s: %s", line_names[i], strerror(errno));
            goto fail;
        }
        g->offset[i] = (int)off;
    }
    g->req = gpiod_chip_request_lines(g->chip, rc, lc);
    if (!g->req) {
        int e = errno;
        if (e == EBUSY) {
            /* Name the line and its user. */
            int found = 0;
            for (int i = 0; i < QLP_LINES && !found; i++) {
                char who[64];
                int used;
                if (g->offset[i] < 0) continue;
                line_user(g->chip, (unsigned)g->offset[i], who, sizeof who, &used);
                if (used) {
                    snprintf(err, errlen,
                             "%s line %d of %s is already in use by '%s': stop that program or free the pin "
                             "(a device-tree overlay may claim it; 'gpioinfo %s' shows the users)",
                             line_names[i], g->offset[i], g->name, who, g->name);
                    found = 1;
                }
            }
            if (!found) snprintf(err, errlen, "a line of %s is busy (EBUSY); 'gpioinfo %s' shows the users", g->name, g->name);
        } else if (e == EACCES || e == EPERM) {
            qlp_perm_msg(err, errlen, path, e);
        } else {
            snprintf(err, errlen, "cannot request the lines of %s: %s", g->name, strerror(e));
        }
        goto fail;
    }
    if (g->offset[QLP_LINE_TE] >= 0) {
        g->events = gpiod_edge_event_buffer_new(4);
        if (!g->events) {
            snprintf(err, errlen, "out of memory");
            goto fail;
        }
    }
    gpiod_line_config_free(lc);
    gpiod_request_config_free(rc);
    return g;
fail:
    if (lc) gpiod_line_config_free(lc);
    if (rc) gpiod_request_config_free(rc);
    qlp_gpio_close(g);
    return NULL;
}

int qlp_gpio_set(qlp_gpio *g, int line, int value, char *err, size_t errlen)
{
    if (line < 0 || line >= QLP_LINES || line == QLP_LINE_TE || g->offset[line] < 0) return 0;
    if (gpiod_line_request_set_value(g->req, (unsigned)g->offset[line],
                                     value ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE) < 0) {
        snprintf(err, errlen, "setting %s: %s", line_names[line], strerror(errno));
        return -1;
    }
    return 0;
}

int qlp_gpio_wait_te(qlp_gpio *g, int timeout_ms, char *err, size_t errlen)
{
    int r;
    if (g->offset[QLP_LINE_TE] < 0) return 0;
    r = gpiod_line_request_wait_edge_events(g->req, (int64_t)timeout_ms * 1000000);
    if (r < 0) {
        if (errno == EINTR) return 0;
        snprintf(err, errlen, "waiting for TE: %s", strerror(errno));
        return -1;
    }
    if (r == 0) return 0;
    if (gpiod_line_request_read_edge_events(g->req, g->events, 4) < 0) {
        snprintf(err, errlen, "reading TE events: %s", strerror(errno));
        return -1;
    }
    return 1;
}
