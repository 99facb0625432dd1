/* ports/linux/spidev.c - see spidev.h. */
#include "spidev.h"
#include "spi_chunk.h"
#include "errmsg.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>
#include <linux/spi/spidev.h>

static size_t read_bufsiz(void)
{
    char buf[32];
    FILE *f = fopen("/sys/module/spidev/parameters/bufsiz", "r");
    size_t v;
    if (!f) return QLP_DEFAULT_BUFSIZ;
    v = fgets(buf, sizeof buf, f) ? qlp_parse_bufsiz(buf) : QLP_DEFAULT_BUFSIZ;
    fclose(f);
    return v;
}

int qlp_spi_open(qlp_spi *s, const char *path, unsigned mode, uint32_t max_hz, char *err, size_t errlen)
{
    uint8_t m = (uint8_t)mode, bits = 8;
    uint32_t hz = max_hz;
    memset(s, 0, sizeof *s);
    s->fd = -1;
    if (mode > 3) {
        snprintf(err, errlen, "SPI mode %u: use 0 or 3 (3 for modules without a CS pin)", mode);
        return -1;
    }
    snprintf(s->path, sizeof s->path, "%s", path);
    s->fd = open(path, O_RDWR | O_CLOEXEC);
    if (s->fd < 0) {
        int e = errno;
        if (e == ENOENT)
            snprintf(err, errlen,
                     "%s does not exist: enable SPI (Raspberry Pi: dtparam=spi=on in config.txt or "
                     "raspi-config, then reboot; elsewhere a device-tree node with compatible spidev "
                     "or modprobe spidev) and check that no display overlay (fbtft, tinydrm, mipi-dbi) "
                     "holds this chip select; ls /dev/spidev* lists what exists",
                     path);
        else if (e == EACCES || e == EPERM)
            qlp_perm_msg(err, errlen, path, e);
        else
            snprintf(err, errlen, "cannot open %s: %s", path, strerror(e));
        return -1;
    }
    if (ioctl(s->fd, SPI_IOC_WR_MODE, &m) < 0) {
        if (errno == ENOTTY)  /* /dev/null, a regular file, another driver's device */
            snprintf(err, errlen,
                     "%s is not a spidev device (SPI_IOC_WR_MODE: %s): pass the panel's /dev/spidevB.C "
                     "(ls /dev/spidev* lists them)",
                     path, strerror(errno));
        else
            snprintf(err, errlen, "%s: SPI mode %u refused by the controller (%s)", path, mode, strerror(errno));
        goto fail;
    }
    if (ioctl(s->fd, SPI_IOC_WR_BITS_PER_WORD, &bits) < 0) {
        snprintf(err, errlen, "%s: 8 bits per word refused (%s)", path, strerror(errno));
        goto fail;
    }
    if (ioctl(s->fd, SPI_IOC_WR_MAX_SPEED_HZ, &hz) < 0) {
        snprintf(err, errlen, "%s: speed %u Hz refused (%s)", path, (unsigned)max_hz, strerror(errno));
        goto fail;
    }
    s->mode = m;
    s->max_hz = max_hz;
    s->bufsiz = read_bufsiz();
    return 0;
fail:
    close(s->fd);
    s->fd = -1;
    return -1;
}

typedef struct {
    qlp_spi *s;
    uint32_t hz;
    char *err;
    size_t errlen;
} send_ctx;

static int send_msg(void *ctx, const qlp_seg *x, unsigned n)
{
    send_ctx *c = ctx;
    struct spi_ioc_transfer tr[QLP_MAX_XFERS];
    unsigned long total = 0;
    int r;
    memset(tr, 0, sizeof tr);
    for (unsigned i = 0; i < n; i++) {
        tr[i].tx_buf = (unsigned long)(uintptr_t)x[i].buf;
        tr[i].len = x[i].len;
        tr[i].speed_hz = c->hz;
        tr[i].bits_per_word = 8;
        total += x[i].len;
    }
    do {
        /* SPI_IOC_MESSAGE(n) with its size spelled out: the macro's
         * char[SPI_MSGSIZE(n)] is a VLA for a variable n. */
        r = ioctl(c->s->fd, _IOC(_IOC_WRITE, SPI_IOC_MAGIC, 0, (unsigned)n * sizeof(struct spi_ioc_transfer)), tr);
    } while (r < 0 && errno == EINTR);
    c->s->ioctls++;
    if (r < 0) {
        if (errno == EMSGSIZE)
            snprintf(c->err, c->errlen,
                     "%s: message of %lu bytes refused (EMSGSIZE): spidev bufsiz is smaller than "
                     "the %zu read from /sys/module/spidev/parameters/bufsiz?",
                     c->s->path, total, c->s->bufsiz);
        else
            snprintf(c->err, c->errlen, "%s: SPI transfer failed: %s", c->s->path, strerror(errno));
        return -1;
    }
    if ((unsigned long)r != total) {
        snprintf(c->err, c->errlen, "%s: short transfer: %d of %lu bytes sent", c->s->path, r, total);
        return -1;
    }
    c->s->bytes += total;
    return 0;
}

int qlp_spi_write(qlp_spi *s, const uint8_t *b, size_t n, uint32_t speed_hz, char *err, size_t errlen)
{
    qlp_seg seg;
    send_ctx c;
    if (n == 0) return 0;
    if (n > UINT32_MAX) {
        snprintf(err, errlen, "write of %zu bytes too large", n);
        return -1;
    }
    seg.buf = b;
    seg.len = (uint32_t)n;
    c.s = s;
    c.hz = speed_hz ? speed_hz : s->max_hz;
    c.err = err;
    c.errlen = errlen;
    return qlp_send_chunked(&seg, 1, s->bufsiz, QLP_SPIDEV_ALIGN, send_msg, &c) ? -1 : 0;
}

void qlp_spi_close(qlp_spi *s)
{
    if (s->fd >= 0) close(s->fd);
    s->fd = -1;
}
