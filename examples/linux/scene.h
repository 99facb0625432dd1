/*
 * examples/linux/scene.h - what qlight-panel shows: a picture rendered band
 * by band and handed to a flush callback (RGB565 big-endian rows);
 * scene_teapot.c draws the named scenes with the draw call.
 */
#ifndef QLD_SCENE_H
#define QLD_SCENE_H

#include <stddef.h>
#include <stdint.h>
#include <qlight/panel.h>

enum { QLD_SHADE_FLAT = 0, QLD_SHADE_GOURAUD = 1, QLD_SHADE_PHONG = 2 };

typedef struct qld_scene qld_scene;

/* Returns 0 or a negative ql_panel_err (the first error stops the frame). */
typedef int (*qld_flush_fn)(void *user, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const uint8_t *px);

/* Scene `name` (ports/host/scenes.h; NULL: the teapot) as a width x height
 * picture in bands of band_lines rows; dirty != 0 skips bands whose pixels
 * did not change since they were last sent. */
qld_scene *qld_scene_new(const char *name, int width, int height, int band_lines, int shading, int dirty,
                         char *err, size_t errlen);

/* Render frame number `frame` (a turntable of 120 frames per turn) and
 * flush its bands; adds the bands not sent to *skipped.  Returns 0 or the
 * first flush error (a ql_panel_err). */
int qld_scene_frame(qld_scene *s, uint32_t frame, qld_flush_fn flush, void *user, unsigned long *skipped);

void qld_scene_free(qld_scene *s);

#endif /* QLD_SCENE_H */
