/* ports/linux/spi_chunk.c - see spi_chunk.h. */
#include "spi_chunk.h"

int qlp_send_chunked(const qlp_seg *segs, unsigned nseg, size_t bufsiz, qlp_msg_fn fn, void *ctx)
{
    qlp_seg msg[QLP_MAX_XFERS];
    unsigned n = 0;
    size_t used = 0;
    if (bufsiz == 0) bufsiz = 1;
    for (unsigned i = 0; i < nseg; i++) {
        const uint8_t *p = segs[i].buf;
        size_t left = segs[i].len;
        while (left > 0) {
            size_t room = bufsiz - used, k = left < room ? left : room;
            msg[n].buf = p;
            msg[n].len = (uint32_t)k;
            n++;
            used += k;
            p += k;
            left -= k;
            if (used == bufsiz || n == QLP_MAX_XFERS) {
                int r = fn(ctx, msg, n);
                if (r) return r;
                n = 0;
                used = 0;
            }
        }
    }
    if (n > 0) return fn(ctx, msg, n);
    return 0;
}

size_t qlp_parse_bufsiz(const char *text)
{
    size_t v = 0;
    int digits = 0;
    if (!text) return QLP_DEFAULT_BUFSIZ;
    while (*text == ' ' || *text == '\t') text++;
    while (*text >= '0' && *text <= '9') {
        if (v > ((size_t)-1 - 9) / 10) return QLP_DEFAULT_BUFSIZ;
        v = v * 10 + (size_t)(*text - '0');
        text++;
        digits++;
    }
    if (!digits || v == 0) return QLP_DEFAULT_BUFSIZ;
    return v;
}
