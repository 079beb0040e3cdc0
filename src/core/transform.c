/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* transform.c: toroidal shear and Cranley-Patterson rotation (see
 * transform.h). */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "rng.h"
#include "transform.h"

double
aniso_transform_frac(double x)
{
    double f = x - floor(x);
    /* x - floor(x) is 1.0 for tiny negative x. */
    return f < 1.0 ? f : 0.0;
}

/* Determinant by Gaussian elimination with partial pivoting. */
static double
determinant(const double *m, size_t d)
{
    double a[ANISO_MAX_DIM * ANISO_MAX_DIM], det = 1.0;
    size_t i, j, k;
    memcpy(a, m, d * d * sizeof(double));
    for (k = 0; k < d; k++) {
        size_t p = k;
        for (i = k + 1; i < d; i++)
            if (fabs(a[i * d + k]) > fabs(a[p * d + k]))
                p = i;
        if (a[p * d + k] == 0.0)
            return 0.0;
        if (p != k) {
            for (j = 0; j < d; j++) {
                double t = a[k * d + j];
                a[k * d + j] = a[p * d + j];
                a[p * d + j] = t;
            }
            det = -det;
        }
        det *= a[k * d + k];
        for (i = k + 1; i < d; i++) {
            double f = a[i * d + k] / a[k * d + k];
            for (j = k; j < d; j++)
                a[i * d + j] -= f * a[k * d + j];
        }
    }
    return det;
}

static int
unit_triangular(const double *m, size_t d)
{
    size_t i, j;
    int lower = 1, upper = 1;
    for (i = 0; i < d; i++) {
        if (m[i * d + i] != 1.0)
            return 0;
        for (j = 0; j < d; j++) {
            if (j > i && m[i * d + j] != 0.0) lower = 0;
            if (j < i && m[i * d + j] != 0.0) upper = 0;
        }
    }
    return lower || upper;
}

static int
integer_unimodular(const double *m, size_t d)
{
    size_t i;
    for (i = 0; i < d * d; i++)
        if (m[i] != floor(m[i]) || fabs(m[i]) > 1e6)
            return 0;
    return fabs(fabs(determinant(m, d)) - 1.0) < 1e-9;
}

int
aniso_transform_shear_matrix(aniso_pointset *ps, const double *m)
{
    size_t d = aniso_pointset_dim(ps), n = aniso_pointset_n(ps);
    size_t R = aniso_pointset_realizations(ps), r, k, i, j;

    for (i = 0; i < d * d; i++)
        if (!isfinite(m[i]))
            return aniso_error(ANISO_EINVAL, "shear matrix entry %zu is not finite", i + 1);
    /* Only these maps keep the uniform measure on the torus (a unit
     * triangular map is a rotation of one coordinate for fixed others). */
    if (!unit_triangular(m, d) && !integer_unimodular(m, d))
        return aniso_error(ANISO_EINVAL, "shear matrix is not measure-preserving on the torus: "
                           "it must be unit triangular or integer with determinant +-1");
    for (r = 0; r < R; r++) {
        double *p = aniso_pointset_data(ps, r);
        for (k = 0; k < n; k++) {
            double x[ANISO_MAX_DIM];
            for (i = 0; i < d; i++) {
                double s = 0.0;
                for (j = 0; j < d; j++)
                    s += m[i * d + j] * p[k * d + j];
                x[i] = aniso_transform_frac(s);
            }
            memcpy(p + k * d, x, d * sizeof(double));
        }
    }
    return ANISO_SUCCESS;
}

int
aniso_transform_shear_lens(aniso_pointset *ps, double s)
{
    size_t d = aniso_pointset_dim(ps), n = aniso_pointset_n(ps);
    size_t R = aniso_pointset_realizations(ps), r, k;

    if (d < 4)
        return aniso_error(ANISO_EINVAL, "the lens shear acts on (x,u) and (y,v): it needs 4-D "
                           "points, not %zu-D", d);
    if (!isfinite(s))
        return aniso_error(ANISO_EINVAL, "shear %g is not finite", s);
    for (r = 0; r < R; r++) {
        double *p = aniso_pointset_data(ps, r);
        for (k = 0; k < n; k++) {
            double *x = p + k * d;
            x[0] = aniso_transform_frac(x[0] + s * x[2]);
            x[1] = aniso_transform_frac(x[1] + s * x[3]);
        }
    }
    return ANISO_SUCCESS;
}

void
aniso_transform_shift_vector(uint64_t seed, size_t r, size_t d, double *shift)
{
    size_t j;
    /* A stream of its own (salted), so the shift is independent of the
     * points drawn from stream r of the same seed. */
    uint64_t h = aniso_rng_derive(seed, r, 0x43505368696674ULL);
    for (j = 0; j < d; j++) {
        h = aniso_rng_mix64(h + j);
        shift[j] = (double) (h >> 11) * 0x1.0p-53;
    }
}

int
aniso_transform_shift(aniso_pointset *ps, uint64_t seed)
{
    size_t d = aniso_pointset_dim(ps), n = aniso_pointset_n(ps);
    size_t R = aniso_pointset_realizations(ps), r, k, j;

    for (r = 0; r < R; r++) {
        double shift[ANISO_MAX_DIM];
        double *p = aniso_pointset_data(ps, r);
        aniso_transform_shift_vector(seed, r, d, shift);
        for (k = 0; k < n; k++)
            for (j = 0; j < d; j++)
                p[k * d + j] = aniso_transform_frac(p[k * d + j] + shift[j]);
    }
    return ANISO_SUCCESS;
}
