/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* variance.h: measured Monte Carlo variance over a sweep of N, the variance
 * predicted from the same point sets, and the log-log convergence slope.
 *
 * For each N the sampler can make (aniso_sampler_n_sweep), R realisations
 * are drawn; realisation r is Cranley-Patterson rotated by
 * aniso_transform_shift_vector(aniso_variance_shift_seed(seed, N), r, ...)
 * (a shift of its own for every (seed, N, r): independent across N even
 * where the sets are nested across N, as random's are) and then optionally
 * lens-sheared (x' = frac(x + s u), y' = frac(y + s v), as
 * aniso_transform_shear_lens), and the estimate I_r = (1/N) sum_k f(x_k)
 * is formed.  Shifting first (in the sheared coordinates) keeps
 * x' - s u' = frac(x + dx) mod 1 for every real s: a light field
 * T(x - s u) sheared by its own s is exactly 2-D integration of T.  Then
 *
 *   variance = sum_r (I_r - mean)^2 / (R - 1), the sample variance, with a
 *   chi-square confidence interval: [nu v / chi2_{nu}(1 - a/2),
 *   nu v / chi2_{nu}(a/2)].  nu is the kurtosis-adjusted (Satterthwaite)
 *   nu = 2 / (2/(R-1) + (k - 3)/R), k the sample kurtosis, in both
 *   directions (R - 1 for normal estimates, more for a stratified
 *   sampler's light-tailed ones, at most R (R - 1) since k >= 1).
 *
 * With no_shift the sets are used as generated and `variance` is the mean
 * squared error sum_r (I_r - I)^2 / R about the reference I, with `bias`
 * the mean error; the interval uses nu = 2R / (k' - 1), k' the kurtosis
 * about I, in both directions, at most R (R - 1).  A deterministic
 * sampler has one set: R = 1 and no interval (NaN).
 *
 * predicted: the exact dual form of doc/theory.md section 2 for the sheared,
 * unshifted set X_r,
 *     V(X_r) = N^-2 sum_{j,k} A(x_j - x_k) - I^2,
 * A the torus autocorrelation, averaged over the first P realisations,
 * for N <= predict_max_n only (an O(N^2) pair sum).  P is the larger of
 * predict_realizations and predict_pairs / (N (N - 1) / 2) (more sets
 * where they are cheap: the spread of V(X_r) is largest at small N), at
 * most R.  NaN where not computed: N above the cap, no closed-form A (the
 * light fields), no_shift (the identity needs the shift), a non-integer
 * shear (then f o shear has no closed-form A), or an integrand that is not
 * periodic.  The result's prediction_note says which.
 *
 * slope: weighted least squares of ln(variance) on ln N with weights
 * (R_i - 1)/2 (the design's, fixed: on a curved ln v the slope's target,
 * the same fit to the true variances, then does not move with estimated
 * kurtosis), slope = sum_i c_i ln v_i; the lack-of-fit test below weights
 * by nu_i/2 = 1/Var(ln v_i).  The slope's standard error slope_se is the
 * jackknife of the whole sweep over realisation indices, from the
 * estimates kept in the result: realisation r left out at every N at once
 * (each v_i recomputed exactly without it) gives s_(-r), and Var(slope) =
 * (R-1)/R sum_r (s_(-r) - mean)^2.  Where a sampler's sets at different N
 * are correlated (nested sets, a user's program that reuses streams), the
 * same index at every N leaves together, so that covariance is in the
 * error; only different realisation indices are taken as independent.
 * slope_nu is the Satterthwaite dof of that variance from the kurtosis of
 * the pseudo-deviations (both directions), and the interval is slope +-
 * t_{slope_nu} slope_se: one quantile family, so a p-value is computed
 * from slope_se and slope_nu alone, whatever the lack of fit: the
 * jackknife's target is the same fit to the true variances, curved or not,
 * so the interval is not widened (verify decides on a widened one,
 * aniso_variance_fit_conservative).  Without estimates (the predicted
 * variance, aniso_variance_fit_slope) the weights are taken as known:
 * slope_se = 1/sqrt(sum w (x - xbar)^2), slope_nu by Satterthwaite over
 * the points' dof.  Without intervals (deterministic sampler, no shift)
 * the fit is unweighted with n - 2 dof.  A rate N^-p gives slope -p.
 * Lack of fit is also tested: chi^2 against chi^2_{n-2} (lof_p); when it
 * is significant, lack_of_fit is set and the sweep should be read per N
 * (measured against predicted), not as one slope.
 *
 * Self-check: at each predicted N, identity_z and identity_p compare the
 * measurement with the identity (aniso_variance_identity_check()).
 *
 * Determinism: every estimate depends only on (seed, r, N).  For a random
 * sampler each N is split into independent work items, blocks of
 * realisations that one OpenMP thread generates, measures and (for the
 * first P) predicts on its own; each estimate is summed by one thread in
 * point order, each value kept in its realisation's slot and all
 * reductions done serially in realisation order, so results are
 * bit-identical whatever the thread count or schedule.
 */
#ifndef ANISO_VARIANCE_H
#define ANISO_VARIANCE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "../core/error.h"
#include "integrand.h"
#include "../core/pointset.h"
#include "../samplers/sampler.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most N values in one sweep. */
#define ANISO_VARIANCE_MAX_POINTS 256

/* Level of the lack-of-fit test of a slope fit (aniso_variance_fit.lack_of_fit). */
#define ANISO_VARIANCE_LOF_ALPHA 0.01

/* Family-wise level (per sweep) at which a disagreement between the
 * measured variance and the exact identity is an internal error: small,
 * because a false alarm stops a run and `verify --all` checks about 60
 * sweeps; a real fault (a wrong shift, shear or A) is many sd off
 * (aniso_variance_identity_check). */
#define ANISO_VARIANCE_IDENTITY_ALPHA 1e-6

typedef struct {
    uint64_t layout;              /* the caller's aniso_variance_layout(): set by
                                   * aniso_variance_options_default, checked */
    size_t n_min, n_max;          /* N range (default 16 .. 65536) */
    double n_ratio;               /* spacing of the sweep (default 2) */
    const size_t *n_list;         /* explicit N values instead of the range (or NULL) */
    size_t n_count;
    size_t realizations;          /* R (default 1000); at least 2 with the shift */
    uint64_t seed;                /* default 1 */
    int no_shift;                 /* measure unshifted sets: MSE and bias */
    int shear_set;                /* apply the lens shear `shear` after the shift (d >= 4) */
    double shear;
    size_t predict_max_n;         /* largest N predicted (default 4096; 0: none) */
    size_t predict_realizations;  /* least P, realisations in the prediction (default 16) */
    double predict_pairs;         /* pair budget per N for a larger P (default 2^24) */
    double confidence;            /* of every interval (default 0.95) */
    size_t batch_values;          /* memory cap: doubles generated at once (default 2^22) */
    /* Called after each N (may be NULL); for progress display. */
    void (*progress)(void *ctx, size_t done, size_t total, size_t n);
    void *progress_ctx;
} aniso_variance_options;

/* aniso_variance_options_default(o) is below, after the structs its
 * layout stamp covers. */

/* Named sweep sizes (`--sizes`): DEFAULT is each command's own defaults,
 * QUICK a smoke test of seconds, PAPER the sizes of the supplementary's
 * experiments (N to 2^20 in 2-D, 2^16 in 4-D, R >= 1000).  The numbers per
 * command are in doc/guide.md ("Sizes and threads") and aniso(1). */
typedef enum {
    ANISO_SIZES_DEFAULT = 0,
    ANISO_SIZES_QUICK = 1,
    ANISO_SIZES_PAPER = 2
} aniso_sizes;

/* "quick", "default", "paper" -> *out; ANISO_EINVAL naming the choices
 * otherwise. */
int aniso_variance_sizes_parse(const char *name, aniso_sizes *out);
/* A static string; do not free. */
const char *aniso_variance_sizes_name(aniso_sizes s);

/* Set the sweep of o (N range, realisations, prediction range) to the
 * preset for a sampler of dimension dim; DEFAULT leaves o as it is. */
void aniso_variance_options_sizes(aniso_variance_options *o, aniso_sizes s, size_t dim);

typedef struct {
    size_t n;
    size_t realizations;     /* estimates measured (1 for deterministic, no shift) */
    double mean;             /* mean estimate */
    double bias;             /* mean - I */
    double bias_se;          /* standard error of the mean (NaN if R < 2) */
    double variance;         /* sample variance (shifted) or MSE (no_shift) */
    double lower, upper;     /* confidence interval of `variance` (NaN if none) */
    double dof;              /* chi-square degrees of freedom used (NaN if none) */
    double kurtosis;         /* sample kurtosis of the estimates (NaN if R < 4) */
    double predicted;        /* dual-form prediction (NaN: not computed) */
    double predicted_se;     /* its standard error over the P sets (NaN if P < 2) */
    size_t predicted_realizations; /* P (0: not computed) */
    /* The exact identity as a self-check: z = (variance - predicted) / se,
     * se combining the chi-square spread of `variance` and predicted_se;
     * identity_p its two-sided p-value (Student t with Welch-Satterthwaite
     * degrees of freedom).  NaN where not predicted. */
    double identity_z, identity_p;
    /* Wall-clock time of the N, split between measurement and prediction
     * in proportion to the thread time each took (they run interleaved on
     * the threads for a random sampler). */
    double seconds_measure;
    double seconds_predict;
} aniso_variance_point;

typedef struct {
    double slope, intercept;  /* ln(var) ~ intercept + slope ln N */
    double slope_se;          /* standard error of the slope (the jackknife over
                               * realisations when the estimates are known) */
    double slope_nu;          /* its degrees of freedom: the interval and any p-value
                               * use Student t with slope_nu */
    double slope_lo, slope_hi;/* slope -+ t_{slope_nu} slope_se (NaN with fewer than
                               * 3 points) */
    double confidence;
    double chi2_red;          /* chi^2 / (n - 2) of the weighted fit (NaN if unweighted) */
    double lof_p;             /* lack-of-fit p-value: P(chi^2_{n-2} >= chi^2) (NaN if
                               * unweighted or fewer than 3 points) */
    int lack_of_fit;          /* lof_p < ANISO_VARIANCE_LOF_ALPHA: ln(variance) is not a
                               * line in ln N over this range (a staircase, an oscillation,
                               * curvature); the slope does not summarise the sweep */
    size_t points_used;       /* points with a positive finite variance in range */
    double n_min, n_max;      /* N range fitted */
    int weighted;
} aniso_variance_fit;

typedef struct {
    char sampler[256];
    char integrand[256];
    char integrand_description[512];
    size_t dim;
    uint64_t seed;
    size_t realizations;     /* R asked for */
    int no_shift;
    int sheared;
    double shear;
    int deterministic;       /* the sampler (or input) gives one set per N */
    double reference;        /* I */
    double confidence;
    size_t predict_max_n, predict_realizations;
    size_t count;
    aniso_variance_point *points;  /* count of them, increasing N */
    /* Every estimate I_r, point i's points[i].realizations of them at
     * estimates + i * estimates_stride (what the slope's jackknife error
     * and every refit use; NULL in a result built by hand: then the
     * weights give the error). */
    double *estimates;
    size_t estimates_stride;
    aniso_variance_fit fit;        /* slope of the measured variance, all points */
    aniso_variance_fit predicted_fit; /* slope of the predicted variance where computed
                                       * (points_used 0 if none) */
    char prediction_note[512];     /* how `predicted` was computed or why not */
    size_t identity_points;        /* N values with an identity comparison */
    double identity_p_family;      /* Bonferroni-adjusted smallest identity_p (1 if none) */
    size_t identity_worst;         /* index of the point with the smallest identity_p */
    double seconds;                /* total wall-clock time */
} aniso_variance_result;

/* The versioned layout of this header's structs (core/error.h, "layout
 * stamps"): aniso_variance_result's text buffers (sampler, integrand,
 * integrand_description, prediction_note) are part of it.  Bump
 * ANISO_VARIANCE_LAYOUT with any change to aniso_variance_options,
 * _point, _fit or _result. */
#define ANISO_VARIANCE_LAYOUT 1
static inline uint64_t
aniso_variance_layout(void)
{
    uint64_t h = aniso_layout_mix(UINT64_C(14695981039346656037), ANISO_VARIANCE_LAYOUT);
    h = aniso_layout_mix(h, sizeof(aniso_variance_options));
    h = aniso_layout_mix(h, sizeof(aniso_variance_point));
    h = aniso_layout_mix(h, sizeof(aniso_variance_fit));
    return aniso_layout_mix(h, sizeof(aniso_variance_result));
}

/* Fill o (the caller's; nothing to free) with the defaults and the
 * caller's layout stamp (the stamp the library checks, so call it through
 * aniso_variance_options_default). */
void aniso_variance_options_init(aniso_variance_options *o, uint64_t layout);
/* The defaults with the caller's own stamp (o is the caller's: nothing to
 * free). */
static inline void
aniso_variance_options_default(aniso_variance_options *o)
{
    aniso_variance_options_init(o, aniso_variance_layout());
}

/* Sweep N for a sampler (its dimension must be the integrand's).  N values
 * are o->n_list, or aniso_sampler_n_sweep(s, n_min, n_max, n_ratio). */
/* The caller frees *out with aniso_variance_result_free. */
int aniso_variance_sweep(aniso_sampler *s, const aniso_integrand *f,
                         const aniso_variance_options *o, aniso_variance_result **out);

/* The sweeps of m integrands (1 <= m <= 64) on the same point sets: each
 * (N, realisation) set is made once and measured for every integrand, in
 * work items (core/sched.h), so a user's exec: program runs once per set
 * however many integrands there are.  o is an array of m options that
 * agree on everything but the shear (shear_set, shear) and progress (taken
 * from o[0]); out[c] is integrand c's sweep, the same bits as
 * aniso_variance_sweep(s, f[c], &o[c]) apart from the timing fields. */
/* The caller frees each out[c] with aniso_variance_result_free. */
int aniso_variance_sweep_multi(aniso_sampler *s, const aniso_integrand *const *f,
                               const aniso_variance_options *o, size_t m,
                               aniso_variance_result **out);

/* The same for given point sets, one per N (e.g. read from files), each
 * with its realisations; sets[i] is not modified.  The N range options
 * are ignored.  A set with several realisations uses at most
 * o->realizations of them (0: all); a set with one realisation is
 * treated as a deterministic sampler: o->realizations shifts of it (0:
 * 1000), or itself once with no_shift. */
/* The caller frees *out with aniso_variance_result_free. */
int aniso_variance_sweep_pointsets(const aniso_pointset *const *sets, size_t count,
                                   const aniso_integrand *f, const aniso_variance_options *o,
                                   aniso_variance_result **out);

void aniso_variance_result_free(aniso_variance_result *r);

/* The estimates I_r for realisations 0..R-1 of ps, where realisation i is
 * realisation first + i of the sweep (whose shift it gets, unless
 * o->no_shift); est has R entries. */
int aniso_variance_estimates(const aniso_pointset *ps, size_t first, const aniso_integrand *f,
                             const aniso_variance_options *o, double *est);

/* The seed of the shifts at N: realisation r of a sweep at N is shifted by
 * aniso_transform_shift_vector(aniso_variance_shift_seed(seed, N), r, d, .),
 * independent across (seed, N, r). */
uint64_t aniso_variance_shift_seed(uint64_t seed, size_t n);

/* Statistics of R estimates (R >= 2 with the shift): fills every field of
 * pt except n, predicted*, seconds*.  no_shift: MSE about `reference`. */
int aniso_variance_statistics(const double *est, size_t R, double reference, int no_shift,
                              double confidence, aniso_variance_point *pt);

/* The dual form V(X) = N^-2 sum_{j,k} A(x_j - x_k) - I^2 for one set of n
 * points (row-major n x d, d = the integrand's dimension): the exact
 * variance over a uniform Cranley-Patterson shift.  ANISO_ENOTSUP when A is
 * not known in closed form. */
int aniso_variance_dual_form(const double *x, size_t n, const aniso_integrand *f, double *out);

/* Log-log slope through (n[i], v[i]), i < count, skipping v <= 0 or NaN.
 * dof[i] (may be NULL: unweighted) gives weights dof/2.  Needs 2 points;
 * the interval needs 3. */
int aniso_variance_fit_slope(const double *n, const double *v, const double *dof,
                             size_t count, double confidence, aniso_variance_fit *fit);

/* The fit of point i's R[i] estimates est[i * stride ..] at N = n[i]
 * (each point's variance and dof by aniso_variance_statistics, about their
 * mean, or about `reference` with no_shift), with the jackknife error: the
 * estimates of one realisation index at different N may be correlated,
 * different indices must be independent. */
int aniso_variance_fit_slope_estimates(const double *n, const double *est, size_t stride,
                                       const size_t *R, size_t count, int no_shift,
                                       double reference, double confidence,
                                       aniso_variance_fit *fit);

/* The interval a verdict reads as the rate's: f's own (se, nu, ci =
 * slope -+ t_nu se at f->confidence) when ln v is a line; under lack of
 * fit (lack_of_fit and chi2_red > 1) se widened by sqrt(chi2_red) and nu
 * at most points_used - 2, the scatter about the line counted as error.
 * Returns 1 when it widened, 0 otherwise; ci is NaN with fewer than 3
 * points. */
int aniso_variance_fit_conservative(const aniso_variance_fit *f, double *se, double *nu,
                                    double ci[2]);

/* Refit the measured (which = 0) or predicted (which = 1) variance of a
 * result over n_min <= N <= n_max (the measured one with the jackknife
 * error from r->estimates). */
int aniso_variance_refit(const aniso_variance_result *r, int which, double n_min,
                         double n_max, aniso_variance_fit *fit);

/* The exact identity as a self-check: the measured variance and the
 * identity's prediction from the same point sets (doc/theory.md section 2)
 * must agree at every N where both exist.  ANISO_EINTERNAL, with N and both
 * numbers in the message, when the Bonferroni-adjusted p-value over the
 * sweep's N is below alpha (0: ANISO_VARIANCE_IDENTITY_ALPHA): that is a bug
 * in aniso (the estimator, the shift or A), never a property of the
 * sampler.  ANISO_SUCCESS when nothing was predicted. */
int aniso_variance_identity_check(const aniso_variance_result *r, double alpha);

/* Recompute every identity_z, identity_p and the result's identity_*
 * fields from the points' variance, dof and predicted values (done by the
 * sweeps; call it after changing points). */
void aniso_variance_identity_update(aniso_variance_result *r);

/* Print one line per N: N, measured variance [interval], the identity's
 * prediction +- se, z and p (or why there is no prediction), preceded by
 * `prefix` on each line. */
int aniso_variance_identity_print(const aniso_variance_result *r, const char *prefix,
                                  FILE *fp);

/* Write `n,variance,lower,upper,predicted` and one row per N (17
 * significant digits, "nan" where not available). */
int aniso_variance_write_csv(const aniso_variance_result *r, FILE *fp);

#ifdef __cplusplus
}
#endif

#endif
