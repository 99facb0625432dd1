/*
 * ports/linux/gpio.h - the panel's control lines through libgpiod.
 *
 * Two backends with one interface: gpio_v1.c (libgpiod 1.x, Debian 12's
 * 1.6.3) and gpio_v2.c (libgpiod >= 2.0); the build picks one with
 * `pkg-config --atleast-version=2.0 libgpiod`.  DC is required; RESET,
 * backlight and TE (tearing effect, input) are optional (offset -1).
 * Levels passed to qlp_gpio_set are logical: the backlight line may be
 * requested active-low, so "on" drives it low.  Initial levels on request:
 * DC low, RESET high (not in reset), backlight off.
 */
#ifndef QLP_GPIO_H
#define QLP_GPIO_H

#include <stddef.h>

enum { QLP_LINE_DC = 0, QLP_LINE_RESET = 1, QLP_LINE_BL = 2, QLP_LINE_TE = 3, QLP_LINES = 4 };

typedef struct qlp_gpio_config {
    const char *chip;         /* "gpiochip0", "0", a path ("/dev/gpiochip0": has a '/') or (v1) a label */
    const char *consumer;     /* shown by gpioinfo; default "qlight" */
    int offset[QLP_LINES];    /* line offsets, -1 = not wired (DC must be wired) */
    int backlight_active_low;
} qlp_gpio_config;

typedef struct qlp_gpio qlp_gpio;

/* "libgpiod v1 (1.6.3)" or "libgpiod v2 (2.2.1)": the backend built in. */
const char *qlp_gpio_api(void);

/* Open the chip and request the lines.  On error returns NULL with a message
 * in err (bad chip, offset out of range, line in use by whom, permission);
 * nothing is left requested or open. */
qlp_gpio *qlp_gpio_open(const qlp_gpio_config *cfg, char *err, size_t errlen);

/* Set a requested output line to logical value 0/1.  Returns 0 or -1 (err). */
int qlp_gpio_set(qlp_gpio *g, int line, int value, char *err, size_t errlen);

/* Wait for a rising edge on TE, at most timeout_ms.  Returns 1 (edge),
 * 0 (timeout, or TE not wired) or -1 (error, err set). */
int qlp_gpio_wait_te(qlp_gpio *g, int timeout_ms, char *err, size_t errlen);

/* Release every line and close the chip (NULL is fine). */
void qlp_gpio_close(qlp_gpio *g);

/* Shared by the backends: "/dev/gpiochipN" for "N" or "gpiochipN", a name
 * with a '/' as it is (a path, opened as such by v1 and v2), else
 * "/dev/NAME". */
void qlp_gpio_chip_path(const char *chip, char *out, size_t n);

/* The message for a chip that did not open (errnum from libgpiod): the
 * permission advice, "missing", "not a GPIO chip", or the OS error. */
void qlp_gpio_open_msg(const char *chip, const char *path, int errnum, char *err, size_t errlen);

#endif /* QLP_GPIO_H */
