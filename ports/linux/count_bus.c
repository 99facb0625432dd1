/* ports/linux/count_bus.c - see count_bus.h. */
#include "count_bus.h"

#include <string.h>

static int count_cmd(void *u, const uint8_t *b, size_t n)
{
    qlp_count_bus *c = u;
    c->cmd_bytes += (uint64_t)n;
    return c->inner.write_cmd(c->inner.user, b, n);
}

static int count_data(void *u, const uint8_t *b, size_t n)
{
    qlp_count_bus *c = u;
    c->data_bytes += (uint64_t)n;
    return c->inner.write_data(c->inner.user, b, n);
}

static int count_reset(void *u, int level)
{
    qlp_count_bus *c = u;
    return c->inner.set_reset(c->inner.user, level);
}

static int count_backlight(void *u, int on)
{
    qlp_count_bus *c = u;
    return c->inner.set_backlight(c->inner.user, on);
}

static void count_delay(void *u, uint32_t ms)
{
    qlp_count_bus *c = u;
    c->inner.delay_ms(c->inner.user, ms);
}

ql_panel_bus qlp_count_bus_make(qlp_count_bus *c, const ql_panel_bus *inner)
{
    ql_panel_bus bus;
    memset(c, 0, sizeof *c);
    c->inner = *inner;
    memset(&bus, 0, sizeof bus);
    bus.write_cmd = inner->write_cmd ? count_cmd : NULL;
    bus.write_data = inner->write_data ? count_data : NULL;
    bus.set_reset = inner->set_reset ? count_reset : NULL;
    bus.set_backlight = inner->set_backlight ? count_backlight : NULL;
    bus.delay_ms = inner->delay_ms ? count_delay : NULL;
    bus.user = c;
    return bus;
}
