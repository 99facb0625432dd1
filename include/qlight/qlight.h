/*
 * qlight - integer-only lighting and rasterization for microcontrollers.
 *
 * CONTRACT
 *
 * Numbers.  ql_fix is Q16.16 in an int32_t (value * 65536): range
 *   [-32768, 32768 - 2^-16], one LSB = 2^-16.  ql_angle is a binary angle,
 *   65536 units per turn; every int32 value is valid and wraps.
 * Rounding.  Functions that round do so to nearest, ties away from zero,
 *   once, from the exact intermediate (products are formed exactly).  Each
 *   function's header states its error bound; the README lists the measured
 *   figures and the command that reproduces them.
 * Saturation.  No arithmetic in qlight overflows.  A result that does not
 *   fit becomes QL_FIX_MAX or QL_FIX_MIN by the sign of the exact result.
 *   Division by zero saturates by the sign of the dividend (0/0 = 0);
 *   sqrt of a non-positive value is 0; rsqrt of it is QL_FIX_MAX.
 * Domains.  Every function accepts every value of its argument types.
 *   Where a function has a working domain (unit vectors for reflect, x in
 *   [0, 1] for ql_spec_pow, the lighting domain in light.h) it states what
 *   happens outside it: clamping or saturation, never undefined behaviour.
 * Memory.  qlight never allocates and keeps no mutable state: every buffer
 *   and context is the caller's, and its tables are const (flash).
 *   Functions are reentrant: two calls may run at once when they write
 *   different caller memory (a draw context with a carry buffer writes that
 *   buffer from ql_draw_band: see draw.h); pointer arguments may be NULL
 *   where stated.
 * Freestanding.  The library includes only <stdint.h>, <stddef.h>,
 *   <stdbool.h> and <limits.h>, uses no float or double and calls nothing
 *   from libc except what the compiler may emit for struct copies (memcpy,
 *   memset, memmove, memcmp).
 * Geometry, fill rule, pixel formats, bands.  See raster.h (its contract
 *   block: y-down screen, pixel centres at +1/2, top-left fill rule,
 *   counter-clockwise front faces, formats and byte order, the promise
 *   never to write outside a band), mat.h and draw.h (right-handed world
 *   and view space, camera looking down -z, clip-space near-plane
 *   clipping) and panel.h (the display bus seam).
 * Failures.  Math and raster calls cannot fail: they saturate, clamp or
 *   clip.  Setup calls (band, frame, mesh, draw, panel) return 0 or a
 *   negative error and say so in their headers.
 * ABI.  Public structs may grow at the end in minor versions; initialise
 *   them with = {0} or memset so that new fields start at zero, and zero is
 *   always their neutral value.
 */
#ifndef QLIGHT_QLIGHT_H
#define QLIGHT_QLIGHT_H

#define QL_VERSION_MAJOR 0
#define QL_VERSION_MINOR 1
#define QL_VERSION_PATCH 0

#include <qlight/config.h>
#include <qlight/fix.h>
#include <qlight/vec.h>
#include <qlight/pow.h>
#include <qlight/light.h>
#include <qlight/trig.h>
#include <qlight/mat.h>
#include <qlight/mesh.h>
#include <qlight/raster.h>
#include <qlight/frame.h>
#include <qlight/draw.h>
#include <qlight/panel.h>

#endif /* QLIGHT_QLIGHT_H */
