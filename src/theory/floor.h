/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* floor.h: the convergence rate of a spectrum with a low-frequency floor
 * (blue noise, Poisson disk; doc/theory.md "A low-frequency floor").
 *
 * Model (per direction, isotropic in the integral): below the knee K,
 *     P_N(rho) = max(F_N, gamma (rho / K_N)^b),   gamma beyond K_N,
 * a power law that stops falling at rho_f = K (F / gamma)^(1/b).  The
 * shape moves out with N: rho_f, K ~ N^c (c = 1/d when the point set only
 * rescales, as dart throwing at a fixed relative radius does), and the
 * level may move too, F ~ N^g (g = 0 for such a set).  With the random
 * shift, N Var = integral of P_N |f^|^2, split into the floor's part
 * F integral_{rho < rho_f} |f^|^2 and the power law's above.  As rho_f
 * grows the floor's part tends to F times the integrand's whole energy:
 * Var -> F E / N, the rate N^-(1 - g) (N^-1 for a constant floor,
 * Pilleboue et al. 2015), while the power law's part falls with the rate
 * of the monomial rules for (b, c) (rate.h): the pre-asymptotic rate.
 * The cross-over N is where the two parts are equal, computed with the
 * rate module's model spectra of the integrand classes (worst: min(1,
 * rho^-(d+1)), flat to the lattice's first frequency; best: exp(-rho^2)),
 * integrated over shells rho^(d-1) d rho in closed form.  For a real
 * integrand whose spectrum turns over at frequency s instead of 1, the
 * cross-over moves by the factor s^(1/c).
 */
#ifndef ANISO_FLOOR_H
#define ANISO_FLOOR_H

#include <stddef.h>

#include "rate.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double level;         /* F > 0 at n0 */
    double level_growth;  /* g in F ~ N^g (0: constant) */
    double rho_f;         /* where the power law meets the floor, at n0 (> 0) */
    double b;             /* exponent of the power law above the floor (> 0) */
    double gamma;         /* the high-frequency level (> F) */
    double c;             /* rho_f and the knee grow as N^c (> 0) */
    double n0;            /* the N the above were measured at (>= 1) */
    unsigned d;           /* dimension (>= 1) */
} aniso_floor_model;

typedef struct {
    aniso_rate asymptotic;     /* the slower of N^-(1 - g) and the power law's rate */
    aniso_rate pre;            /* the power law's rate, aniso_rate_predict(cls, b, d, c) */
    double n_cross;            /* N where the floor's part equals the power law's:
                                * 1 when the floor dominates from the start, INFINITY
                                * when not below 2^60 (or never: its rate is the faster) */
    double share_n0;           /* the floor's share of N Var at n0 (0..1) */
} aniso_floor_prediction;

/* The floor's part and the power law's part of N Var at N (model m, class
 * cls) into *floor_part and *power_part.  ANISO_EINVAL for a model outside
 * the ranges above. */
int aniso_floor_parts(aniso_rate_class cls, const aniso_floor_model *m, double n,
                      double *floor_part, double *power_part);

/* The rates and the cross-over N of model m for integrands of class cls
 * (in words: aniso_floor_rate_text of out->asymptotic and out->pre). */
int aniso_floor_predict(aniso_rate_class cls, const aniso_floor_model *m,
                        aniso_floor_prediction *out);

/* A rate of a prediction as text into buf of size bytes: exact ones as
 * aniso_rate_format writes them ("N^-3/2"), inexact ones (from a fitted b
 * or level growth) at three digits ("N^-1.57"). */
void aniso_floor_rate_text(const aniso_rate *r, char *buf, size_t size);

#ifdef __cplusplus
}
#endif

#endif
