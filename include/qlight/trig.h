/*
 * qlight/trig.h - sine and cosine of binary angles.
 *
 * A ql_angle is 65536 units per full turn (16384 = 90 degrees); every int32
 * value is valid and wraps modulo 65536, so angles may be accumulated freely
 * (in unsigned arithmetic, or with ql_angle values that stay in range).
 * Results are Q16.16 in [-1, 1] (QL_FIX_ONE is returned exactly at 0, 90,
 * 180 and 270 degrees, and sin(0) = 0 exactly).
 *
 * Method: a const table of sin over the first quadrant, 256 intervals
 * (512 bytes of flash), linear interpolation on the 6 low bits, quadrant
 * symmetry.  Error against the exact sin(2 pi a / 65536) * 65536:
 * below 1.5 LSB for every angle (interpolation sag <= 0.31 LSB, table
 * rounding 0.5, interpolation rounding 0.5); measured maximum over all
 * 65536 angles by tests/test_mat.c, printed there and in the README.
 * Cost: one table pair, one 16x6-bit multiply; no division, no 64-bit.
 */
#ifndef QLIGHT_TRIG_H
#define QLIGHT_TRIG_H

#include <qlight/fix.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Angle constants (ql_angle units). */
#define QL_ANGLE_TURN    65536
#define QL_ANGLE_HALF    32768
#define QL_ANGLE_QUARTER 16384
/* Whole degrees as a ql_angle, rounded to nearest (a constant expression for |d| <= 32767). */
#define QL_ANGLE_DEG(d) ((ql_angle)(((d) * 65536 + ((d) >= 0 ? 180 : -180)) / 360))

/**
 * sin(2 pi a / 65536).
 * @param a  any int32 (wraps modulo 65536)
 * @return   Q16.16 in [-QL_FIX_ONE, QL_FIX_ONE], error < 1.5 LSB
 */
ql_fix ql_sin(ql_angle a);

/**
 * cos(2 pi a / 65536) = ql_sin(a + 16384) (computed without overflow).
 * @param a  any int32 (wraps modulo 65536)
 * @return   Q16.16 in [-QL_FIX_ONE, QL_FIX_ONE], error < 1.5 LSB
 */
ql_fix ql_cos(ql_angle a);

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_TRIG_H */
