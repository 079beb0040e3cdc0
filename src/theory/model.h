/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* model.h: sampling-profile models, integrand spectra, and the variance
 * integral in polar form (doc/theory.md sections 2-4).
 *
 * A profile P_S(rho n_k) along one direction is a piecewise power law:
 * the monomial model gamma (rho/rho_k)^b below the knee rho_k and gamma
 * above it, or a table of measured (rho, P_S) pairs interpolated linearly
 * in log-log (a power law through the first two points below the first,
 * constant beyond the last).  Profiles use the periodogram normalisation
 * (random sampling has level 1).
 *
 * An integrand spectrum P_f(rho) is radial: the worst-case envelope
 * C min(1, (rho/rho_min)^-(d+1)) (a plateau C below rho_min), the exact
 * disk of radius R in 2-D, R^2 J_1^2(2 pi R rho) / rho^2, the best-case
 * Gaussian C exp(-c rho^2), or a table (log-log, constant below the first
 * point, the last segment's power law beyond the last).
 *
 * The inner radial integral of a direction is
 *     R(n_k) = int_0^inf rho^(d-1) P_S(rho n_k) P_f(rho) drho,
 * computed by quad.h in the variable u = ln rho (so that knees at 2^400 and
 * power laws over hundreds of decades cost a few hundred nodes), with the
 * knees as breakpoints; for the disk, as a sum over the profile's segments
 * of integrals x^mu J_1(x)^2 by the oscillatory method.  The variance over
 * cones is Var = (1/N) sum_k |Delta n_k| R(n_k) (supplementary Eq. 9-12).
 *
 * Numbers that can be huge (rho_k = 2^400, N) are MPFR; every constructor
 * also has a double form.
 */
#ifndef ANISO_MODEL_H
#define ANISO_MODEL_H

#include <stddef.h>
#include <mpfr.h>

#include "quad.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct aniso_model_profile aniso_model_profile;
typedef struct aniso_model_spectrum aniso_model_spectrum;

/* The monomial profile gamma min(1, (rho/rho_k)^b); gamma > 0, b >= 0,
 * rho_k > 0.  Errors: ANISO_EINVAL, ANISO_ENOMEM. */
/* The caller frees *out with aniso_model_profile_free. */
int aniso_model_profile_monomial(double gamma, double b, double rho_k,
                                 aniso_model_profile **out);

/* The same with an MPFR knee (rho_k = 2^400 is fine). */
/* The caller frees *out with aniso_model_profile_free. */
int aniso_model_profile_monomial_mpfr(double gamma, double b, const mpfr_t rho_k,
                                      aniso_model_profile **out);

/* The monomial profile at N = 2^log2_n for a sweep over N: the knee is
 * rho_k = alpha N_k with N_k = a N^c (doc/theory.md section 4), computed in
 * MPFR so that N = 2^400 is fine.  alpha, a > 0, c >= 0. */
/* The caller frees *out with aniso_model_profile_free. */
int aniso_model_profile_monomial_n(double gamma, double b, double alpha, double a, double c,
                                   double log2_n, aniso_model_profile **out);

/* A measured profile: n >= 2 points, rho increasing and > 0, values > 0. */
/* The caller frees *out with aniso_model_profile_free. */
int aniso_model_profile_tabulated(const double *rho, const double *value, size_t n,
                                  aniso_model_profile **out);

void aniso_model_profile_free(aniso_model_profile *p);

/* P_S(rho) at y's precision, and as a double. */
int aniso_model_profile_eval(const aniso_model_profile *p, mpfr_t y, const mpfr_t rho);
double aniso_model_profile_eval_d(const aniso_model_profile *p, double rho);

/* Worst-case envelope C min(1, (rho/rho_min)^-(d+1)); C, rho_min > 0,
 * d >= 1. */
/* The caller frees *out with aniso_model_spectrum_free. */
int aniso_model_spectrum_worst(double C, double rho_min, unsigned d,
                               aniso_model_spectrum **out);

/* The disk of radius R (2-D): R^2 J_1^2(2 pi R rho) / rho^2. */
/* The caller frees *out with aniso_model_spectrum_free. */
int aniso_model_spectrum_disk(double R, aniso_model_spectrum **out);

/* Best case: C exp(-c rho^2); C, c > 0. */
/* The caller frees *out with aniso_model_spectrum_free. */
int aniso_model_spectrum_gaussian(double C, double c, aniso_model_spectrum **out);

/* A tabulated spectrum, as for profiles (values > 0; the last segment must
 * fall faster than rho^-d for the integrals to exist). */
/* The caller frees *out with aniso_model_spectrum_free. */
int aniso_model_spectrum_tabulated(const double *rho, const double *value, size_t n,
                                   aniso_model_spectrum **out);

void aniso_model_spectrum_free(aniso_model_spectrum *s);

/* P_f(rho) at y's precision, and as a double. */
int aniso_model_spectrum_eval(const aniso_model_spectrum *s, mpfr_t y, const mpfr_t rho);
double aniso_model_spectrum_eval_d(const aniso_model_spectrum *s, double rho);

/* A one-line description ("monomial gamma=1 b=2 rho_k=2^50", "disk R=0.25"). */
void aniso_model_profile_describe(const aniso_model_profile *p, char *buf, size_t size);
void aniso_model_spectrum_describe(const aniso_model_spectrum *s, char *buf, size_t size);

/* The inner radial integral R = int_0^inf rho^(d-1) P_S P_f drho in d
 * dimensions (the disk needs d = 2).  opt may be NULL (relative 1e-30), w
 * may be NULL (a temporary workspace).  Returns as aniso_quad_integrate,
 * or ANISO_EDOM when the integral diverges (a spectrum that does not fall
 * fast enough). */
int aniso_model_radial(const aniso_model_profile *ps, const aniso_model_spectrum *pf,
                       unsigned d, const aniso_quad_options *opt, aniso_quad_workspace *w,
                       aniso_quad_result *r);

/* One cone of directions: its profile and its measure |Delta n_k| (solid
 * angle; in 2-D the angle in radians; all cones of the sphere sum to
 * aniso_model_sphere_area(d)). */
typedef struct {
    const aniso_model_profile *profile;
    double measure;
} aniso_model_cone;

/* Var = (1/N) sum_k measure_k R(n_k).  N > 0.  The error estimate is the
 * sum of the cones' estimates over N.  w may be NULL (one temporary
 * workspace then serves all the cones). */
int aniso_model_variance(const aniso_model_cone *cones, size_t ncones,
                         const aniso_model_spectrum *pf, unsigned d, const mpfr_t N,
                         const aniso_quad_options *opt, aniso_quad_workspace *w,
                         aniso_quad_result *r);

/* The same in doubles (relative accuracy 1e-12), in one precision pass:
 * these integrands are positive and accurate to a few ulps, so the
 * confirming pass of aniso_quad_options.confirm would compare only
 * rounding noise far below the tolerance (see model.c). */
int aniso_model_variance_d(const aniso_model_cone *cones, size_t ncones,
                           const aniso_model_spectrum *pf, unsigned d, double N, double *var,
                           double *abserr);

/* aniso_model_variance_d to relative accuracy epsrel (> 0) instead of
 * 1e-12, in workspace w (NULL: a temporary one; reusing one for a series
 * of integrals keeps its nodes and Bessel zeros).  abserr may be NULL. */
int aniso_model_variance_d_eps(const aniso_model_cone *cones, size_t ncones,
                               const aniso_model_spectrum *pf, unsigned d, double N,
                               double epsrel, aniso_quad_workspace *w, double *var,
                               double *abserr);

/* |S^(d-1)| = 2 pi^(d/2) / Gamma(d/2): 2 for d = 1, 2 pi for d = 2, 4 pi
 * for d = 3. */
double aniso_model_sphere_area(unsigned d);

#ifdef __cplusplus
}
#endif

#endif
