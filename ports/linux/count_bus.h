/*
 * ports/linux/count_bus.h - a ql_panel_bus that counts the bytes going
 * through another one, in 64-bit counters (ql_panel's own cmd_bytes and
 * data_bytes are 32-bit and wrap after 4 GiB, about 37,000 full 240x240
 * frames: a few minutes of the emulated demo).
 */
#ifndef QLP_COUNT_BUS_H
#define QLP_COUNT_BUS_H

#include <stdint.h>
#include <qlight/panel.h>

typedef struct qlp_count_bus {
    ql_panel_bus inner;
    uint64_t cmd_bytes;   /* bytes written with DC low */
    uint64_t data_bytes;  /* bytes written with DC high */
} qlp_count_bus;

/* Fill c (counters zero) and return a bus that counts and forwards to
 * inner; optional callbacks stay NULL when inner's are. */
ql_panel_bus qlp_count_bus_make(qlp_count_bus *c, const ql_panel_bus *inner);

#endif /* QLP_COUNT_BUS_H */
