/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* modelcheck.h: the paper's monomial model as a hypothesis to test, not
 * an assumption (doc/theory.md sections 2-4).
 *
 * Per direction the model is
 *     P_S(rho n_k; N) = gamma_k(N) min(1, (rho / rho_k(N))^b_k),
 *     rho_k(N) = alpha a_k N^c_k,  gamma_k(N) = gamma_k N^g_k,
 * gamma_k's growth g_k included: a jitter whose cells in one column share
 * one x offset has gamma_k = sqrt N along (1,0), g = 1/2, and its axis
 * step converges as N^-1 where the model without g predicts N^-3/2.
 *
 *  - aniso_modelcheck_rate: the symbolic rate with growth: a factor N^g
 *    on a direction's profile multiplies its variance by N^g, so its rate
 *    N^-p becomes N^-(p - g); the infimum over directions is taken after.
 *  - aniso_modelcheck_variance: the model's variance at one N (the polar
 *    integral of model.h, MPFR inside), to set beside the measured one and
 *    the exact identity at the same N.
 *  - aniso_modelcheck_agree: at each measured N, the model's variance
 *    against the identity's (or the measurement's) with its uncertainty;
 *    where they disagree the model does not describe the sampler, and its
 *    symbolic claims are "model does not apply" (with the numbers), never
 *    an invented rate.
 *  - aniso_modelcheck_asymptotic: an asymptotic rate claim checked where it
 *    lives, on the fitted model far out (local slopes d ln Var / d ln N up
 *    to N = 2^40), so that a sweep that has not reached the asymptotic
 *    range reads "holds asymptotically in the model; the measured range is
 *    pre-asymptotic (local slope X at N = Y)" instead of a FAIL.
 */
#ifndef ANISO_MODELCHECK_H
#define ANISO_MODELCHECK_H

#include <stddef.h>

#include "../theory/dirmodel.h"
#include "../theory/model.h"
#include "../theory/rate.h"
#include "variance.h"
#include "verdict.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One direction (cone or line) of the fitted model: theory/dirmodel.h's
 * type (gamma, g, b, a, c, measure). */
typedef aniso_dirmodel aniso_modelcheck_direction;

/* verify.h's measured direction and claim: this header only passes
 * pointers to them, so it does not include verify.h (which does not
 * include this one either). */
struct aniso_verify_direction;
struct aniso_verify_claim;

/* Whether direction k of dirs[0..n) enters the rate and the model's
 * variance: a cone (measure > 0); a line when every direction is a line
 * (a line's own claim); and a line among cones whose level grows (g != 0):
 * its lattice frequencies j n carry P_S = gamma N^g min(1, (rho/rho_k)^b),
 * so although a line has measure zero in the continuous integral its sum
 * over j grows with N and may set the rate (a jitter whose columns share
 * their x offset: g = 1/2 along (1,0)).  A line whose level does not grow
 * is as in the continuous theory, negligible beside the cones. */
int aniso_modelcheck_counts(const aniso_modelcheck_direction *dirs, size_t n, size_t k);

/* One lattice line's rate among cones, for a d-dimensional integrand of
 * class cls: the sum over j of min(1, (j/rho_k)^b) P_f(j) with P_f ~
 * rho^-(d+1) (worst) converges to rho_k^-min(b, d) (a log at b = d), so
 * Var ~ N^-(1 + min(b, d) c) (log N at b = d); with a fast-decaying P_f
 * (best) N^-(1 + b c); then N^g for the growth: p - g.  For d = 1 this is
 * aniso_rate_predict's own. */
int aniso_modelcheck_line_rate(aniso_rate_class cls, unsigned d, double b, double c,
                               double g, aniso_rate *out);

/* The symbolic rate with gamma growth: per direction aniso_rate_combine's
 * rate N^-p (log N)^q (a line among cones: aniso_modelcheck_line_rate),
 * then p - g_k; the result is the slowest direction that counts
 * (aniso_modelcheck_counts; smallest p - g, then largest q), *dominant its
 * index (may be NULL).  Exact when p and g are simple fractions (g within
 * 1e-12 of a fraction with denominator <= 12), else p is a decimal. */
int aniso_modelcheck_rate(aniso_rate_class cls, unsigned d,
                          const aniso_modelcheck_direction *dirs, size_t n, aniso_rate *out,
                          size_t *dominant);

/* The model's variance at N: (1/N) sum_k measure_k int rho^(d-1) P_S P_f
 * over the directions of non-zero measure, plus for each line that counts
 * (aniso_modelcheck_counts) its lattice sum (1/N) 2 sum_{j >= 1} P_S(j|n|)
 * P_f(j|n|) (summed to j = 20000, the tail as the integral of the
 * spectrum's local power law). */
int aniso_modelcheck_variance(const aniso_modelcheck_direction *dirs, size_t n,
                              const aniso_model_spectrum *pf, unsigned d, double N,
                              double *var);

/* The model's local slope d ln Var / d ln N at N (central difference over
 * N/2 .. 2N). */
int aniso_modelcheck_local_slope(const aniso_modelcheck_direction *dirs, size_t n,
                                 const aniso_model_spectrum *pf, unsigned d, double N,
                                 double *slope);

typedef struct {
    double expected;          /* the claim's slope -p */
    double tolerance;
    double slope_measured_end;/* the model's local slope at the largest measured N */
    double n_measured;        /* that N */
    double slope_far;         /* the model's local slope at n_far */
    double n_far;             /* 2^40 unless asked otherwise */
    size_t count;             /* local slopes at N = 2^i, i = log2 n_lo .. log2 n_far */
    double *n, *slope;
    int holds;                /* |slope_far - expected| <= tolerance */
    int pre_asymptotic;       /* holds, but not yet at the measured range */
    char *text;               /* the sentence for the verdict's reason (freed with r) */
} aniso_modelcheck_asymptotic_result;

/* Check the claim N^-p (expected = -p) on the model far out: local slopes
 * at N = 2^i from n_lo to n_far (0: 2^40).  holds when the far slope is
 * within tolerance of expected; pre_asymptotic when it holds but the
 * model's slope at n_hi (the measured range's end) is not within
 * tolerance.  Free with aniso_modelcheck_asymptotic_free. */
int aniso_modelcheck_asymptotic(const aniso_modelcheck_direction *dirs, size_t n,
                                const aniso_model_spectrum *pf, unsigned d, double expected,
                                double tolerance, double n_lo, double n_hi, double n_far,
                                aniso_modelcheck_asymptotic_result **out);
void aniso_modelcheck_asymptotic_free(aniso_modelcheck_asymptotic_result *r);

/* Agreement of the model's variance with a reference (the exact identity,
 * or the measurement) at count values of N: ref[i] +- ref_se[i] against
 * model[i], on the log scale with a relative model uncertainty rel_tol
 * (the fitted parameters' spread; e.g. 0.5 for a factor e^0.5).  Returns
 * in *applies 1 when every N agrees (|ln model - ln ref| <= rel_tol + 3
 * ref_se / ref), 0 otherwise with *worst the index of the largest
 * disagreement; text gets "model does not apply: at N = ..., model ...,
 * identity ...". */
int aniso_modelcheck_agree(const double *N, const double *model, const double *ref,
                           const double *ref_se, size_t count, double rel_tol, int *applies,
                           size_t *worst, char *text, size_t text_size);

/* ---- for verify ------------------------------------------------------------ */

/* aniso_rate_combine with growth g[k] per direction (NULL or all zero:
 * exactly aniso_rate_combine). */
int aniso_modelcheck_rate_growth(aniso_rate_class cls, unsigned d,
                                 const aniso_rate_direction *dirs, const double *g, size_t n,
                                 aniso_rate *out, size_t *dominant);

/* The asymptotic check of one verify claim on the fitted model of its
 * directions (b_used, c_used, g_used, gamma_k and N_k at the largest
 * profile N): expected_slope, tolerance, n_lo, n_hi are read from cl and
 * its asymptotic_* fields written; the far-out N is 2^rules->far_log2n.
 * The model spectrum is the class's
 * envelope (worst: C min(1, rho^-(d+1)); best: a Gaussian of sigma 0.1):
 * the far slope depends only on the class, the local slope at n_hi is
 * indicative.  A claim without an expected slope gets NaN fields. */
int aniso_modelcheck_verify_claim(const struct aniso_verify_direction *const *dirs, size_t ndir,
                                  aniso_rate_class cls, unsigned d,
                                  const aniso_verdict_rules *rules,
                                  struct aniso_verify_claim *cl);

/* One claim's far-out check for aniso_modelcheck_verify_claims. */
typedef struct {
    const struct aniso_verify_direction *const *dirs;
    size_t ndir;
    aniso_rate_class cls;
    unsigned d;
    struct aniso_verify_claim *claim;
} aniso_modelcheck_job;

/* aniso_modelcheck_verify_claim for count claims, the same bits, with the
 * model's variance at each N computed once for all claims on the same
 * directions (the same pointers), class and d, and every such integral a
 * work item (core/sched.h).  Returns 0 or an allocation failure. */
int aniso_modelcheck_verify_claims(const aniso_modelcheck_job *jobs, size_t count,
                                   const aniso_verdict_rules *rules);

/* Whether the fitted model describes the sampler's variance over the
 * sweep: at every N of vr, the model's variance (the directions as in
 * aniso_modelcheck_verify_claim) against the exact identity's prediction
 * where there is one, else the measurement, up to one free constant (the
 * class envelope fixes the shape, not the level): chi^2 of ln(ref / model)
 * about its weighted mean, each point's sd its relative se combined with
 * a model tolerance of rules->nomodel_tau, against chi^2 with n - 1 degrees
 * of freedom.
 * cl->model_applies = 0 ("model does not apply", with the ratios) when
 * p < rules->nomodel_p, 1 when it applies, -1 when not tested (fewer than 3 N, no
 * model).  The symbolic rate of a claim whose model does not apply is not
 * the sampler's rate. */
int aniso_modelcheck_verify_shape(const struct aniso_verify_direction *const *dirs, size_t ndir,
                                  aniso_rate_class cls, unsigned d,
                                  const aniso_variance_result *vr,
                                  const aniso_verdict_rules *rules,
                                  struct aniso_verify_claim *cl);

#ifdef __cplusplus
}
#endif

#endif
