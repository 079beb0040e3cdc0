/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* rate.h: symbolic convergence rates Var ~ N^-p (log N)^q and their
 * numeric confirmation (doc/theory.md section 4; supplementary Eq. 20-33).
 *
 * One direction n_k whose profile is monomial with exponent b_k and knee
 * rho_k ~ N^(c_k) (c_k the growth of the strata count N_k along n_k):
 *
 *     class   b_k           rate of Var            regime
 *     worst   b > 1         N^-(1 + c)             1/(N N_k)
 *     worst   b = 1         N^-(1 + c) log N       log N_k/(N N_k)
 *     worst   0 < b < 1     N^-(1 + b c)           1/(N N_k^b)
 *     best    b > 0         N^-(1 + b c)           1/(N N_k^b)
 *     either  b = 0, c = 0  N^-1                   flat profile / fixed knee
 *
 * p is rational when b and c are (b = 2, c = 1/2: p = 3/2).  Several
 * directions combine by the infimum (the slowest rate wins, a log breaking
 * ties); a flat direction of non-zero measure therefore gives N^-1; lines
 * of measure zero do not count in the continuous theory.  The paper proves
 * these as upper bounds (O); for the model integrands used here (the
 * envelope C min(1, rho^-(d+1)), a Gaussian) whose energy in the cone is
 * bounded below they are also tight (Theta).
 *
 * The numeric confirmation integrates the monomial profile (gamma = 1,
 * rho_k = N^c) times the class's model spectrum (worst: min(1, rho^-(d+1)),
 * rho_min = 1; best: exp(-rho^2)) over the sphere in MPFR for N = 2^L,
 * L = 100 .. 400 (moved further out when the next-order term decays slowly,
 * e.g. for b near 1), fits ln Var = ln C - p ln N + q ln(ln N + c0) for
 * q = 0, 1, 2 and requires the best q to be the symbolic one and p within
 * 0.01.
 */
#ifndef ANISO_RATE_H
#define ANISO_RATE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    ANISO_RATE_WORST = 0,  /* indicator of a smooth convex body (Brandolini et al.) */
    ANISO_RATE_BEST = 1    /* smooth, fast-decaying spectrum */
} aniso_rate_class;

/* Var ~ N^-p (log N)^q with p = p_num / p_den (reduced, p_den > 0). */
typedef struct {
    long p_num, p_den;
    int q;
    double p;             /* p_num / p_den, or the exact value when inexact */
    int exact;            /* 1: p is exactly p_num/p_den; 0: a nearby fraction */
    const char *regime;   /* "b > 1", "b = 1", "0 < b < 1", "b = 0", "c = 0" */
} aniso_rate;

/* "worst" or "best" (case-insensitive) into *cls; ANISO_EINVAL otherwise. */
/* The name is a static string; do not free. */
int aniso_rate_class_parse(const char *s, aniso_rate_class *cls);
const char *aniso_rate_class_name(aniso_rate_class cls);

/* A rational from "3", "-2", "3/2", "0.25", "1e-1" (decimal inputs are
 * exact: 0.25 = 1/4).  ANISO_EINVAL for anything else or too many digits. */
int aniso_rate_parse_rational(const char *s, long *num, long *den);

/* The rate for one direction with rational b = b_num/b_den >= 0, c =
 * c_num/c_den >= 0 in d >= 1 dimensions.  ANISO_EINVAL for bad inputs. */
int aniso_rate_predict_q(aniso_rate_class cls, long b_num, long b_den, unsigned d,
                         long c_num, long c_den, aniso_rate *rate);

/* The same from doubles: b and c are turned into fractions with
 * denominators up to 10^6 when they are within 1e-12 of one (then exact);
 * otherwise p is computed in double and rate->exact is 0. */
int aniso_rate_predict(aniso_rate_class cls, double b, unsigned d, double c,
                       aniso_rate *rate);

/* "N^-3/2", "N^-2 log N", "N^-1", "N^-2 (log N)^2", "N^-1.2346" (inexact). */
int aniso_rate_format(const aniso_rate *rate, char *buf, size_t size);

/* One direction (or cone) of a sampler's spectrum. */
typedef struct {
    double b;         /* low-frequency exponent b_k */
    double c;         /* rho_k ~ N^c */
    double measure;   /* solid angle of the cone; 0 for a line */
} aniso_rate_direction;

/* Combine directions: the infimum of the per-direction rates over the
 * directions of non-zero measure (smallest p, then largest q).  *dominant
 * (if not NULL) gets the index of the direction that sets it.  Errors:
 * ANISO_EINVAL when no direction has non-zero measure. */
int aniso_rate_combine(aniso_rate_class cls, unsigned d, const aniso_rate_direction *dirs,
                       size_t n, aniso_rate *out, size_t *dominant);

/* ---- Fits ------------------------------------------------------------------ */

/* Least-squares fit of y_i = a + s t_i + q ln(|t_i| + c0) with q fixed and
 * c0 searched in [c0_lo, c0_hi] (ignored for q = 0); t_i = ln x_i.  Used for
 * x -> inf (t > 0) and x -> 0 (t < 0). */
typedef struct {
    double a, s, c0;
    double rms;        /* root-mean-square residual of y */
} aniso_rate_fit_result;

int aniso_rate_fit(const double *t, const double *y, size_t n, int q, double c0_lo,
                   double c0_hi, aniso_rate_fit_result *out);

/* Fit q = 0, 1, 2 and pick the best q (smallest residual); c0 is searched
 * in [-min|t|/2, min|t|].  fits[] receives the three fits. */
int aniso_rate_fit_best(const double *t, const double *y, size_t n,
                        aniso_rate_fit_result fits[3], int *q_best);

/* ---- Numeric confirmation -------------------------------------------------------- */

typedef struct {
    double log2n_lo, log2n_hi;  /* 0: automatic (100 .. 400, moved out for slow transients) */
    size_t npoints;             /* 0: 13 */
    double epsrel;              /* integral tolerance; 0: 1e-20 */
} aniso_rate_confirm_options;

typedef struct {
    double p_fit[3];            /* fitted p for q = 0, 1, 2 */
    double rms[3];              /* residuals of ln Var */
    double c0[3];
    int q_fit;                  /* the q with the smallest residual */
    double p_err;               /* |p_fit[q] - p| at the symbolic q */
    int pass;                   /* q_fit == q and p_err <= 0.01 */
    double log2n_lo, log2n_hi;
    size_t npoints;
    char *model;                /* what was integrated (aniso_rate_confirmation_clear frees it) */
} aniso_rate_confirmation;

/* Confirm rate (from aniso_rate_predict for the same inputs) numerically.
 * opt may be NULL.  Returns ANISO_SUCCESS whether or not it passed (see
 * out->pass), or the error of an integral that failed.  The caller
 * releases *out's text with aniso_rate_confirmation_clear, on failure
 * too. */
int aniso_rate_confirm(aniso_rate_class cls, double b, unsigned d, double c,
                       const aniso_rate *rate, const aniso_rate_confirm_options *opt,
                       aniso_rate_confirmation *out);

/* Frees cf's model text (cf itself is the caller's); cf may be NULL. */
void aniso_rate_confirmation_clear(aniso_rate_confirmation *cf);

#ifdef __cplusplus
}
#endif

#endif
