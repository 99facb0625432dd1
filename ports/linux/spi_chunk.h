/*
 * ports/linux/spi_chunk.h - split SPI writes into messages the spidev driver
 * accepts.
 *
 * spidev copies a whole SPI_IOC_MESSAGE through one buffer of `bufsiz` bytes
 * (module parameter, /sys/module/spidev/parameters/bufsiz, 4096 by
 * default): the SUM of a message's transfer lengths must not exceed it, or
 * the ioctl fails with EMSGSIZE.  spidev (Linux 6.1, spidev_message) also
 * rounds each transfer up to ARCH_KMALLOC_MINALIGN before adding it (8 bytes
 * on x86-64, 64 on 32-bit ARM, 128 on arm64), so with an odd bufsiz such as 4093 a 4093-byte
 * transfer is refused (found by the VM test).  qlp_send_chunked therefore
 * packs a list of byte segments, in order, into messages of at most
 * QLP_MAX_XFERS transfers such that the sum of the lengths, each rounded up
 * to `align`, is at most bufsiz (QLP_SPIDEV_ALIGN = 128 covers x86, ARM,
 * arm64 and RISC-V; when bufsiz < align it falls back to plain lengths).  Plain
 * C (no Linux header) so the host tests can run it.
 */
#ifndef QLP_SPI_CHUNK_H
#define QLP_SPI_CHUNK_H

#include <stddef.h>
#include <stdint.h>

#define QLP_MAX_XFERS 8
#define QLP_DEFAULT_BUFSIZ 4096u
#define QLP_SPIDEV_ALIGN 128u

typedef struct qlp_seg {
    const uint8_t *buf;
    uint32_t len;
} qlp_seg;

/* Called once per message with 1..QLP_MAX_XFERS non-empty transfers; returns
 * 0 to go on, non-zero to stop (that value is returned). */
typedef int (*qlp_msg_fn)(void *ctx, const qlp_seg *xfers, unsigned n);

/* Send segs[0..nseg) as messages (see above).  Empty segments are skipped.
 * bufsiz 0 is taken as 1, align 0 as 1.  Returns 0, or fn's first non-zero
 * return. */
int qlp_send_chunked(const qlp_seg *segs, unsigned nseg, size_t bufsiz, size_t align, qlp_msg_fn fn,
                     void *ctx);

/* Parse the text of /sys/module/spidev/parameters/bufsiz ("4096\n");
 * returns QLP_DEFAULT_BUFSIZ for NULL, empty, non-numeric or zero text. */
size_t qlp_parse_bufsiz(const char *text);

#endif /* QLP_SPI_CHUNK_H */
