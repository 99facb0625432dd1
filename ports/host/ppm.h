/*
 * ports/host/ppm.h - PPM/PGM files and RGB888 display conversion (host port).
 *
 * Writer: binary PPM (P6), maxval 255, one "# comment" line optional.
 * Reader (for tests and tools): binary P6 and P5, any maxval 1..255,
 *   comments anywhere in the header; P5 is expanded to grey RGB888.
 * Every function that can fail returns 0 on success or a negative
 * QL_PPM_E* code and writes a message naming the file and the problem
 * ("out/x.ppm: cannot create: No such file or directory") into err (when
 * err is non-NULL and errlen > 0).
 *
 * Display conversion: a band or frame of any qlight pixel format to RGB888,
 * with the conversions of raster.h (RGB565 shown by bit replication,
 * r8 = r5 << 3 | r5 >> 2, g8 = g6 << 2 | g6 >> 4; GRAY8 shown as grey).
 *
 * Hosted C99 (stdio, stdlib); not part of the freestanding library.
 */
#ifndef QL_PPM_H
#define QL_PPM_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
    QL_PPM_OK = 0,
    QL_PPM_EIO = -1,       /* open, read or write failed (errno text in the message) */
    QL_PPM_EFORMAT = -2,   /* not a P5/P6 file, bad header or truncated data */
    QL_PPM_EARG = -3,      /* bad argument (size <= 0, NULL pixels, too large) */
    QL_PPM_ENOMEM = -4
};

/** A decoded image: width * height * 3 bytes of RGB888, rows top to bottom. */
typedef struct {
    int      width, height;
    int      maxval;        /* as read (the pixels are not rescaled) */
    int      channels;      /* 3 for P6, 1 for P5 (pixels still hold RGB888) */
    uint8_t *rgb;           /* malloc'ed by ql_ppm_read; free with ql_ppm_free */
} ql_ppm_image;

/**
 * Write rgb (w * h * 3 bytes, rows top to bottom) as P6, maxval 255.
 * @param path     file name ("-" writes to stdout)
 * @param comment  one header comment line without '#', or NULL
 * @return QL_PPM_OK or a negative code; err receives "path: problem"
 */
int ql_ppm_write(const char *path, int w, int h, const uint8_t *rgb,
                 const char *comment, char *err, size_t errlen);

/**
 * Read a binary P6 or P5 file (maxval 1..255, comments in the header).
 * @param img  filled on success (img->rgb allocated), zeroed on failure
 * @return QL_PPM_OK or a negative code; err receives "path: problem"
 */
int ql_ppm_read(const char *path, ql_ppm_image *img, char *err, size_t errlen);

/** Free what ql_ppm_read allocated; safe on a zeroed image. */
void ql_ppm_free(ql_ppm_image *img);

/**
 * Convert w x h pixels of a qlight pixel format to RGB888.
 * @param format  a ql_format of raster.h (QL_FMT_RGB565, _RGB565_BE, _RGB888, _GRAY8)
 * @param pixels  first pixel of the first row
 * @param stride  bytes from one row to the next
 * @param rgb     w * h * 3 bytes out, rows packed
 * @return QL_PPM_OK, or QL_PPM_EARG for an unknown format or NULL buffers
 */
int ql_ppm_from_pixels(int format, const void *pixels, size_t stride,
                       int w, int h, uint8_t *rgb);

/**
 * Heat map of |a - b| (max over channels) per pixel: black where equal,
 * then blue, green, yellow, red, white as the difference grows to `full`
 * levels or more; pixels with mask[i] == 0 (mask may be NULL) are shown dark grey.
 */
void ql_ppm_heatmap(int w, int h, const uint8_t *a, const uint8_t *b,
                    const uint8_t *mask, int full, uint8_t *out);

#ifdef __cplusplus
}
#endif

#endif /* QL_PPM_H */
