/*
 * qlight/pow.h - x^n for the specular term.
 */
#ifndef QLIGHT_POW_H
#define QLIGHT_POW_H

#include <qlight/fix.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Largest exponent ql_spec_pow honours; larger n are treated as this. */
#define QL_SHININESS_MAX 255u

/**
 * x^n for the specular and spot terms.  x is clamped to [0, 1] first;
 * n > QL_SHININESS_MAX is treated as QL_SHININESS_MAX; 0^0 = 1 (x^0 = 1).
 * Error <= 16 LSB (2^-12) against the exact x^n for every Q16 x in [0, 1]
 * and every n in 0..QL_SHININESS_MAX (tested exhaustively).
 * Cost: a handful of 32-bit multiplies and two table look-ups, whatever n.
 */
ql_fix ql_spec_pow(ql_fix x, unsigned n);

#ifdef __cplusplus
}
#endif

#endif /* QLIGHT_POW_H */
