/* tests/test_linux_count.c - ports/linux/count_bus.c: the byte counters the
 * demo's --emulate statistics come from go past 4 GiB without wrapping, and
 * every callback is forwarded. */
#include "qtest.h"
#include "../ports/linux/count_bus.c"

static uint64_t got_bytes;
static int got_calls, got_level = -1;
static uint32_t got_ms;
static int w(void *u, const uint8_t *b, size_t n) { (void)b; got_calls++; got_bytes += n; return u ? 7 : 0; }
static int lv(void *u, int l) { (void)u; got_calls++; got_level = l; return 0; }
static void dl(void *u, uint32_t ms) { (void)u; got_calls++; got_ms = ms; }

int main(void)
{
    static const uint8_t px[4];
    ql_panel_bus inner = {w, w, lv, lv, dl, NULL}, bus;
    qlp_count_bus c;
    qt_case("count bus: 64-bit totals past 4 GiB");
    bus = qlp_count_bus_make(&c, &inner);
    /* The buffer is never read by w(), so large counts need no memory. */
    for (int i = 0; i < 3; i++) QT_CHECK(bus.write_data(bus.user, px, 2000000000u) == 0, "write_data %d", i);
    QT_CHECK(bus.write_cmd(bus.user, px, 3) == 0, "write_cmd");
    QT_CHECK(c.data_bytes == 6000000000ull, "data_bytes %llu, want 6000000000", (unsigned long long)c.data_bytes);
    QT_CHECK(c.cmd_bytes == 3, "cmd_bytes %llu, want 3", (unsigned long long)c.cmd_bytes);
    QT_CHECK(c.cmd_bytes + c.data_bytes == got_bytes, "forwarded %llu bytes", (unsigned long long)got_bytes);
    qt_end();
    qt_case("count bus: forwards every callback, its result and user");
    got_calls = 0;
    QT_CHECK(bus.set_reset(bus.user, 1) == 0 && got_level == 1, "set_reset");
    QT_CHECK(bus.set_backlight(bus.user, 0) == 0 && got_level == 0, "set_backlight");
    bus.delay_ms(bus.user, 120);
    QT_CHECK(got_ms == 120 && got_calls == 3, "delay_ms %u, %d calls", (unsigned)got_ms, got_calls);
    inner.user = &got_calls;
    bus = qlp_count_bus_make(&c, &inner);
    QT_CHECK(bus.write_cmd(bus.user, px, 1) == 7, "the inner result comes back");
    inner.set_reset = NULL;
    inner.set_backlight = NULL;
    bus = qlp_count_bus_make(&c, &inner);
    QT_CHECK(!bus.set_reset && !bus.set_backlight && bus.delay_ms, "missing optional callbacks stay NULL");
    qt_end();
    return qt_summary();
}
