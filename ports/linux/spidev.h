/*
 * ports/linux/spidev.h - write-only SPI through the kernel's spidev driver.
 *
 * Every open sets mode, 8 bits per word and the maximum speed (the kernel
 * resets the speed when the last user closes the device).  Each transfer
 * carries its own speed_hz, so the init sequence can run slower than the
 * pixels.  Writes are split with qlp_send_chunked so that no SPI_IOC_MESSAGE
 * exceeds spidev's bufsiz (read from /sys/module/spidev/parameters/bufsiz,
 * 4096 when that file is absent).
 */
#ifndef QLP_SPIDEV_H
#define QLP_SPIDEV_H

#include <limits.h>
#include <stddef.h>
#include <stdint.h>

#ifndef PATH_MAX
#define PATH_MAX 4096
#endif

typedef struct qlp_spi {
    int fd;
    char path[PATH_MAX];           /* for messages: the whole path (a longer one does not open) */
    uint8_t mode;
    uint32_t max_hz;
    size_t bufsiz;
    /* statistics */
    unsigned long ioctls;
    unsigned long long bytes;
} qlp_spi;

/* Open path with SPI mode 0..3 and max_hz.  On error returns -1 with a
 * message in err saying what to do; nothing is left open. */
int qlp_spi_open(qlp_spi *s, const char *path, unsigned mode, uint32_t max_hz, char *err, size_t errlen);

/* Write n bytes at speed_hz (0 = max_hz).  Returns 0, or -1 with err set
 * (a short transfer included). */
int qlp_spi_write(qlp_spi *s, const uint8_t *b, size_t n, uint32_t speed_hz, char *err, size_t errlen);

void qlp_spi_close(qlp_spi *s);

#endif /* QLP_SPIDEV_H */
