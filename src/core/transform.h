/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* transform.h: measure-preserving maps of the unit torus applied to point
 * sets: toroidal shear, Cranley-Patterson rotation.
 *
 * Each keeps points in [0,1)^d and keeps a uniform point uniform, so an
 * estimator stays unbiased.  A Cranley-Patterson rotation leaves the
 * periodogram at integer frequencies unchanged; an integer unimodular shear
 * permutes it (P_{AX}(nu) = P_X(A^T nu)).
 */
#ifndef ANISO_TRANSFORM_H
#define ANISO_TRANSFORM_H

#include <stdint.h>

#include "pointset.h"

#ifdef __cplusplus
extern "C" {
#endif

/* x' = frac(M x) for every point, M a d x d row-major matrix.  M must be
 * measure-preserving on the torus: unit triangular (ones on the diagonal,
 * any real entries on one side), or integer with determinant +-1.
 * Otherwise ANISO_EINVAL. */
int aniso_transform_shear_matrix(aniso_pointset *ps, const double *m);

/* The paper's lens shear on a 4-D (x, y, u, v) set: x' = frac(x + s u),
 * y' = frac(y + s v).  Needs d >= 4. */
int aniso_transform_shear_lens(aniso_pointset *ps, double s);

/* Cranley-Patterson rotation: every realisation r gets its own uniform
 * shift drawn from stream r of `seed`: x' = frac(x + shift). */
int aniso_transform_shift(aniso_pointset *ps, uint64_t seed);

/* The shift that aniso_transform_shift() applies to realisation r, written
 * to shift[0..d-1]. */
void aniso_transform_shift_vector(uint64_t seed, size_t r, size_t d, double *shift);

/* frac(x) guaranteed in [0,1) (x - floor(x) can round to 1). */
double aniso_transform_frac(double x);

#ifdef __cplusplus
}
#endif

#endif
