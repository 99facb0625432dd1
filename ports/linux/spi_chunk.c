/* ports/linux/spi_chunk.c - see spi_chunk.h. */
#include "spi_chunk.h"

/* Rounded up to a multiple of a (a >= 1, no overflow for our sizes). */
static size_t round_up(size_t v, size_t a)
{
    return (v + a - 1) / a * a;
}

int qlp_send_chunked(const qlp_seg *segs, unsigned nseg, size_t bufsiz, size_t align, qlp_msg_fn fn,
                     void *ctx)
{
    qlp_seg msg[QLP_MAX_XFERS];
    unsigned n = 0;
    size_t used = 0; /* aligned bytes of the message so far */
    if (bufsiz == 0) bufsiz = 1;
    if (align == 0 || align > bufsiz) align = 1;
    for (unsigned i = 0; i < nseg; i++) {
        const uint8_t *p = segs[i].buf;
        size_t left = segs[i].len;
        while (left > 0) {
            /* The largest k with round_up(k, align) <= bufsiz - used. */
            size_t room = (bufsiz - used) / align * align, k;
            if (room == 0) {
                /* cannot happen: a full message is sent below */
                room = align;
            }
            k = left < room ? left : room;
            msg[n].buf = p;
            msg[n].len = (uint32_t)k;
            n++;
            used += round_up(k, align);
            p += k;
            left -= k;
            if (bufsiz - used < align || n == QLP_MAX_XFERS) {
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
