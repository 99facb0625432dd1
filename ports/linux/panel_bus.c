/* ports/linux/panel_bus.c - see panel_bus.h. */
#include "panel_bus.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

uint64_t qlp_now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

/* Keep the first error message only. */
static int fail(qlp_bus *b, const char *msg)
{
    if (!b->err[0]) snprintf(b->err, sizeof b->err, "%s", msg);
    return -1;
}

static int set_dc(qlp_bus *b, int level)
{
    char e[512];
    if (b->dc == level) return 0;
    if (qlp_gpio_set(b->gpio, QLP_LINE_DC, level, e, sizeof e)) return fail(b, e);
    b->dc = level;
    return 0;
}

static int write_bytes(qlp_bus *b, const uint8_t *p, size_t n)
{
    char e[512];
    uint64_t t0 = qlp_now_ns();
    int r = qlp_spi_write(b->spi, p, n, b->cur_hz, e, sizeof e);
    b->xfer_ns += qlp_now_ns() - t0;
    return r ? fail(b, e) : 0;
}

static int bus_cmd(void *u, const uint8_t *p, size_t n)
{
    qlp_bus *b = u;
    return set_dc(b, 0) ? -1 : write_bytes(b, p, n);
}

static int bus_data(void *u, const uint8_t *p, size_t n)
{
    qlp_bus *b = u;
    return set_dc(b, 1) ? -1 : write_bytes(b, p, n);
}

static int bus_reset(void *u, int level)
{
    qlp_bus *b = u;
    char e[512];
    return qlp_gpio_set(b->gpio, QLP_LINE_RESET, level, e, sizeof e) ? fail(b, e) : 0;
}

static int bus_backlight(void *u, int on)
{
    qlp_bus *b = u;
    char e[512];
    return qlp_gpio_set(b->gpio, QLP_LINE_BL, on, e, sizeof e) ? fail(b, e) : 0;
}

static void bus_delay(void *u, uint32_t ms)
{
    struct timespec t;
    (void)u;
    clock_gettime(CLOCK_MONOTONIC, &t);
    t.tv_sec += ms / 1000u;
    t.tv_nsec += (long)(ms % 1000u) * 1000000L;
    if (t.tv_nsec >= 1000000000L) {
        t.tv_sec++;
        t.tv_nsec -= 1000000000L;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, NULL) == EINTR) {
    }
}

ql_panel_bus qlp_bus_make(qlp_bus *b, qlp_spi *spi, qlp_gpio *gpio, uint32_t pixel_hz)
{
    ql_panel_bus bus;
    memset(b, 0, sizeof *b);
    b->spi = spi;
    b->gpio = gpio;
    b->pixel_hz = pixel_hz;
    b->init_hz = pixel_hz < QLP_INIT_HZ_MAX ? pixel_hz : QLP_INIT_HZ_MAX;
    b->cur_hz = b->init_hz;
    b->dc = -1;
    memset(&bus, 0, sizeof bus);
    bus.write_cmd = bus_cmd;
    bus.write_data = bus_data;
    bus.set_reset = bus_reset;
    bus.set_backlight = bus_backlight;
    bus.delay_ms = bus_delay;
    bus.user = b;
    return bus;
}

void qlp_bus_pixel_speed(qlp_bus *b)
{
    b->cur_hz = b->pixel_hz;
}
