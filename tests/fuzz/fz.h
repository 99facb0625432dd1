/*
 * tests/fuzz/fz.h - shared helpers of the libFuzzer targets.
 *
 * fz_in reads values from the fuzzer's bytes; past the end it yields zeros
 * (so every input, even empty, is a valid case).  fz_i32 mixes raw 32-bit
 * values with a table of edge values and small magnitudes, so a few bytes
 * reach saturation edges and the working domain alike.
 * FZ_CHECK aborts with a message: libFuzzer saves the input as a crash.
 */
#ifndef QL_FZ_H
#define QL_FZ_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <qlight/vec.h>

typedef struct {
    const uint8_t *p;
    size_t n;
} fz_in;

static inline int fz_more(const fz_in *in) { return in->n > 0; }

static inline uint8_t fz_u8(fz_in *in)
{
    if (in->n == 0)
        return 0;
    in->n--;
    return *in->p++;
}

static inline uint32_t fz_u32raw(fz_in *in)
{
    uint32_t v = 0;
    for (int i = 0; i < 4; i++)
        v |= (uint32_t)fz_u8(in) << (8 * i);
    return v;
}

static inline uint16_t fz_u16(fz_in *in)
{
    uint16_t lo = fz_u8(in);
    return (uint16_t)(lo | (uint16_t)(fz_u8(in) << 8));
}

static const int32_t fz_edges[] = {
    0, 1, -1, 2, -2, 0x7FFFFFFF, INT32_MIN, 0x7FFFFFFE, INT32_MIN + 1,
    65536, -65536, 65535, -65535, 65537, 32768, -32768, 32767, 0x8000,
    0x10000 * 2, 0x10000 * 100, -0x10000 * 100, 0x40000000, -0x40000000,
    0x3FFFFFFF, 0x00FFFFFF, 0x01000000, 46341 << 8, 0x0B504F33, 0x7FFF0000,
    -0x7FFF0000, 0x00010001, 0x00008001, 0x00007FFF, 0x00020000, 0x000B5050,
};
#define FZ_NEDGES ((int)(sizeof fz_edges / sizeof fz_edges[0]))

/* An int32: raw, an edge value (+-small offset), a small integer, or a Q16
 * value of moderate size. */
static inline int32_t fz_i32(fz_in *in)
{
    uint8_t tag = fz_u8(in);
    switch (tag & 3u) {
    case 0:
        return (int32_t)fz_u32raw(in);
    case 1: {
        int32_t e = fz_edges[(tag >> 2) % FZ_NEDGES];
        int32_t d = (int8_t)fz_u8(in) / 16; /* -8..7 */
        int64_t v = (int64_t)e + d;
        if (v > INT32_MAX || v < INT32_MIN)
            return e;
        return (int32_t)v;
    }
    case 2:
        return (int16_t)fz_u16(in);
    default:
        /* Q16 in +-128 (the lighting domain and a bit beyond). */
        return (int32_t)(int16_t)fz_u16(in) * 256 + (int32_t)(tag >> 2);
    }
}

/* A Q16 value in [lo, hi] (lo <= hi) from 16 bits of input. */
static inline int32_t fz_q_range(fz_in *in, int32_t lo, int32_t hi)
{
    uint32_t u = fz_u16(in);
    uint64_t span = (uint64_t)((int64_t)hi - lo);
    return (int32_t)(lo + (int64_t)((span * u) / 65535u));
}

/* A vector from the input: three int32 (wide), or three int16 times scale
 * (a bounded domain).  Components are read x, y, z, in that order. */
static inline ql_vec3 fz_vec3(fz_in *in, int wide, int32_t scale)
{
    ql_vec3 v;
    if (wide) {
        v.x = fz_i32(in);
        v.y = fz_i32(in);
        v.z = fz_i32(in);
    } else {
        v.x = (int16_t)fz_u16(in) * scale;
        v.y = (int16_t)fz_u16(in) * scale;
        v.z = (int16_t)fz_u16(in) * scale;
    }
    return v;
}

#define FZ_CHECK(cond, ...)                                                   \
    do {                                                                      \
        if (!(cond)) {                                                        \
            fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__,   \
                    #cond);                                                   \
            fprintf(stderr, __VA_ARGS__);                                     \
            fprintf(stderr, "\n");                                            \
            abort();                                                          \
        }                                                                     \
    } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#endif /* QL_FZ_H */

/*
 * Guarded buffers: GUARD bytes of a known value on both sides of n bytes,
 * poisoned for ASan (a write there is reported at once, with its stack);
 * fz_guard_free unpoisons, checks that no guard byte changed, frees.
 */
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FZ_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define FZ_ASAN 1
#endif
#ifdef FZ_ASAN
#include <sanitizer/asan_interface.h>
#define FZ_POISON(p, n) ASAN_POISON_MEMORY_REGION((p), (n))
#define FZ_UNPOISON(p, n) ASAN_UNPOISON_MEMORY_REGION((p), (n))
#else
#define FZ_POISON(p, n) ((void)(p), (void)(n))
#define FZ_UNPOISON(p, n) ((void)(p), (void)(n))
#endif

#define FZ_GUARD 64
#define FZ_GUARD_BYTE 0xA5

static inline void *fz_guard_alloc(size_t n, uint8_t fill)
{
    uint8_t *b = (uint8_t *)malloc(n + 2 * FZ_GUARD);
    if (!b)
        abort();
    memset(b, FZ_GUARD_BYTE, FZ_GUARD);
    memset(b + FZ_GUARD, fill, n);
    memset(b + FZ_GUARD + n, FZ_GUARD_BYTE, FZ_GUARD);
    FZ_POISON(b, FZ_GUARD);
    FZ_POISON(b + FZ_GUARD + n, FZ_GUARD);
    return b + FZ_GUARD;
}

static inline void fz_guard_free(void *p, size_t n)
{
    uint8_t *b = (uint8_t *)p - FZ_GUARD;
    FZ_UNPOISON(b, FZ_GUARD);
    FZ_UNPOISON(b + FZ_GUARD + n, FZ_GUARD);
    for (size_t i = 0; i < FZ_GUARD; i++) {
        FZ_CHECK(b[i] == FZ_GUARD_BYTE, "guard byte %d before the buffer changed", (int)(FZ_GUARD - i));
        FZ_CHECK(b[FZ_GUARD + n + i] == FZ_GUARD_BYTE, "guard byte %d after the buffer changed", (int)i);
    }
    free(b);
}
