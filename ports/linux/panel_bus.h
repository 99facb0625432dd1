/*
 * ports/linux/panel_bus.h - the ql_panel_bus of a Linux board: pixels and
 * commands over spidev, DC / RESET / backlight over libgpiod.
 *
 * The init sequence runs at init_hz (at most 10 MHz: slow enough for any
 * wiring while the controller comes out of reset); call
 * qlp_bus_pixel_speed() after ql_panel_init to switch to the pixel speed.
 * DC is only written when it changes.  Delays sleep on CLOCK_MONOTONIC
 * and survive signals (the full time is always waited, so the datasheet
 * timings hold during a shutdown, too).
 * A failing callback returns -1 and keeps the first message in b->err.
 */
#ifndef QLP_PANEL_BUS_H
#define QLP_PANEL_BUS_H

#include <stdint.h>
#include <qlight/panel.h>
#include "gpio.h"
#include "spidev.h"

#define QLP_INIT_HZ_MAX 10000000u

typedef struct qlp_bus {
    qlp_spi *spi;
    qlp_gpio *gpio;
    uint32_t init_hz, pixel_hz, cur_hz;
    int dc;                        /* last DC level set, -1 unknown */
    char err[512];                 /* first error */
    uint64_t xfer_ns;              /* time spent in SPI writes */
} qlp_bus;

/* Fill b and return the seam; init_hz = min(QLP_INIT_HZ_MAX, pixel_hz). */
ql_panel_bus qlp_bus_make(qlp_bus *b, qlp_spi *spi, qlp_gpio *gpio, uint32_t pixel_hz);

/* From now on, transfers run at pixel_hz. */
void qlp_bus_pixel_speed(qlp_bus *b);

/* CLOCK_MONOTONIC in ns. */
uint64_t qlp_now_ns(void);

#endif /* QLP_PANEL_BUS_H */
