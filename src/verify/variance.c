/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* variance.c: variance sweeps and the dual-form prediction (see
 * variance.h); the slope fits are variance_fit.c. */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>

#include "../core/error.h"
#include "../core/lock.h"
#include "../core/numeric.h"
#include "../core/rng.h"
#include "../core/sched.h"
#include "../core/transform.h"
#include "variance.h"
#include "verify_impl.h"

void
aniso_variance_options_init(aniso_variance_options *o, uint64_t layout)
{
    memset(o, 0, sizeof *o);
    o->layout = layout;
    o->n_min = 16;
    o->n_max = 65536;
    o->n_ratio = 2.0;
    o->realizations = 1000;
    o->seed = 1;
    o->predict_max_n = 4096;
    o->predict_realizations = 16;
    o->predict_pairs = 16777216.0;
    o->confidence = 0.95;
    o->batch_values = (size_t) 1 << 22;
}

int
aniso_variance_sizes_parse(const char *name, aniso_sizes *out)
{
    if (name && !strcmp(name, "quick"))
        *out = ANISO_SIZES_QUICK;
    else if (name && !strcmp(name, "default"))
        *out = ANISO_SIZES_DEFAULT;
    else if (name && !strcmp(name, "paper"))
        *out = ANISO_SIZES_PAPER;
    else
        return aniso_error(ANISO_EINVAL, "unknown sizes '%s' (known: quick, default, paper)",
                           name ? name : "");
    return ANISO_SUCCESS;
}

const char *
aniso_variance_sizes_name(aniso_sizes s)
{
    return s == ANISO_SIZES_QUICK ? "quick" : s == ANISO_SIZES_PAPER ? "paper" : "default";
}

void
aniso_variance_options_sizes(aniso_variance_options *o, aniso_sizes s, size_t dim)
{
    if (s == ANISO_SIZES_QUICK) {
        o->n_min = 16;
        o->n_max = 1024;
        o->realizations = 64;
        o->predict_max_n = 256;
    } else if (s == ANISO_SIZES_PAPER) {
        /* The supplementary's plots reach N ~ 10^6 in 2-D; 4-D sets cost
         * d times more per point and its 4-D plots stop near 2^16. */
        o->n_min = 16;
        o->n_max = dim >= 4 ? (size_t) 1 << 16 : (size_t) 1 << 20;
        o->realizations = 1024;
        o->predict_max_n = 4096;
    }
}

/* Neumaier's compensated sum (core/numeric.h), under its short local name. */
typedef aniso_numeric_sum ksum;
#define ksum_add aniso_numeric_sum_add
#define ksum_value aniso_numeric_sum_value

/* ---- estimates ------------------------------------------------------------- */

static int
check_options(const aniso_variance_options *o, size_t d)
{
    int st = aniso_layout_check(o->layout, aniso_variance_layout(), "verify/variance.h",
                                "variance");
    if (st)
        return st;
    if (!(o->confidence > 0.0 && o->confidence < 1.0))
        return aniso_error(ANISO_EINVAL, "confidence must be in (0, 1), not %g", o->confidence);
    if (o->shear_set) {
        if (!isfinite(o->shear))
            return aniso_error(ANISO_EINVAL, "shear %g is not finite", o->shear);
        if (d < 4)
            return aniso_error(ANISO_EINVAL, "the lens shear acts on (x,u) and (y,v): it needs "
                               "a 4-D integrand, not %zu-D", d);
    }
    return ANISO_SUCCESS;
}

/* The shift seed of every realisation at N: derived from (seed, N), so
 * the shifts at different N are independent even where a sampler's sets
 * are nested across N (random's stream r makes the first N points of
 * every larger N).  With one shift per realisation for every N the
 * estimates at different N were correlated through it, and the slope's
 * error was 1.2-1.3 times the fit's SE for random. */
uint64_t
aniso_variance_shift_seed(uint64_t seed, size_t n)
{
    return aniso_rng_derive(seed, (uint64_t) n, 0x4e2d5368696674ULL);
}
#define shift_seed aniso_variance_shift_seed

/* Realisation `first + i` of one set, sheared and shifted as configured,
 * into y (n x d). */
static void
transform_set(const double *x, size_t n, size_t d, size_t r, const aniso_variance_options *o,
              int shift, double *y)
{
    double sh[ANISO_MAX_DIM];
    size_t k, j;
    memcpy(y, x, n * d * sizeof *y);
    /* In estimate_one()'s order: shift, then shear. */
    if (shift) {
        aniso_transform_shift_vector(shift_seed(o->seed, n), r, d, sh);
        for (k = 0; k < n; k++)
            for (j = 0; j < d; j++)
                y[k * d + j] = aniso_transform_frac(y[k * d + j] + sh[j]);
    }
    if (o->shear_set)
        for (k = 0; k < n; k++) {
            double *p = y + k * d;
            /* Exactly aniso_transform_shear_lens(). */
            p[0] = aniso_transform_frac(p[0] + o->shear * p[2]);
            p[1] = aniso_transform_frac(p[1] + o->shear * p[3]);
        }
}

/* One estimate: sheared, shifted by realisation r's shift at N = n,
 * summed in order. */
static double
estimate_one(const double *x, size_t n, size_t d, size_t r, const aniso_integrand *f,
             const aniso_variance_options *o)
{
    double sh[ANISO_MAX_DIM], y[ANISO_MAX_DIM];
    ksum s = { 0, 0 };
    size_t k, j;
    if (!o->no_shift)
        aniso_transform_shift_vector(shift_seed(o->seed, n), r, d, sh);
    for (k = 0; k < n; k++) {
        memcpy(y, x + k * d, d * sizeof *y);
        /* Shift, then shear: the shift is in the sheared coordinates, so
         * x' - s u' = frac(x + dx) + integer for every real s, and a light
         * field T(x - s u) sheared by its own s is exactly the 2-D estimate
         * of T.  (Shifting after the shear moves u alone; when u wraps, s
         * is added to T's argument, a whole period only for integer s.) */
        if (!o->no_shift)
            for (j = 0; j < d; j++)
                y[j] = aniso_transform_frac(y[j] + sh[j]);
        if (o->shear_set) {
            y[0] = aniso_transform_frac(y[0] + o->shear * y[2]);
            y[1] = aniso_transform_frac(y[1] + o->shear * y[3]);
        }
        ksum_add(&s, aniso_integrand_evaluate(f, y));
    }
    return ksum_value(&s) / (double) n;
}

int
aniso_variance_estimates(const aniso_pointset *ps, size_t first, const aniso_integrand *f,
                         const aniso_variance_options *o, double *est)
{
    size_t n = aniso_pointset_n(ps), d = aniso_pointset_dim(ps);
    size_t R = aniso_pointset_realizations(ps), i;
    long ri;
    int st;

    if (d != aniso_integrand_dim(f))
        return aniso_error(ANISO_EINVAL, "the points are %zu-D but integrand '%s' is %zu-D", d,
                           aniso_integrand_name(f), aniso_integrand_dim(f));
    if ((st = check_options(o, d)))
        return st;
#pragma omp parallel for schedule(dynamic, 1)
    for (ri = 0; ri < (long) R; ri++)
        est[ri] = estimate_one(aniso_pointset_const_data(ps, (size_t) ri), n, d,
                               first + (size_t) ri, f, o);
    for (i = 0; i < R; i++)
        if (!isfinite(est[i]))
            return aniso_error(ANISO_EDOM, "integrand '%s' gave a non-finite estimate for "
                               "realisation %zu, N = %zu", aniso_integrand_name(f), first + i, n);
    return ANISO_SUCCESS;
}

/* ---- statistics --------------------------------------------------------------- */

/* Chi-square quantile: Wilson-Hilferty start, then safeguarded Newton on
 * gsl_cdf_chisq_P (gsl_cdf_chisq_Pinv fails to converge, and so aborts
 * through GSL's error handler, for large nu). */
static double
chisq_quantile(double p, double nu)
{
    double z = gsl_cdf_ugaussian_Pinv(p), c = 2.0 / (9.0 * nu);
    double x = nu * pow(1.0 - c + z * sqrt(c), 3.0), lo = 0.0, hi = INFINITY;
    int it;
    if (!(x > 0.0))
        x = nu * 1e-3;
    for (it = 0; it < 100; it++) {
        double F = gsl_cdf_chisq_P(x, nu) - p, g = gsl_ran_chisq_pdf(x, nu), nx;
        if (F > 0.0)
            hi = x;
        else
            lo = x;
        nx = g > 0.0 ? x - F / g : NAN;
        if (!(nx > lo && nx < hi))
            nx = isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * x;
        if (fabs(nx - x) <= 1e-13 * x) {
            x = nx;
            break;
        }
        x = nx;
    }
    return x;
}

int
aniso_variance_statistics(const double *est, size_t R, double reference, int no_shift,
                          double confidence, aniso_variance_point *pt)
{
    ksum s = { 0, 0 }, s2 = { 0, 0 }, s4 = { 0, 0 }, z2 = { 0, 0 }, z4 = { 0, 0 };
    double mean, m2, m4, a = 1.0 - confidence, nu, v;
    size_t i;

    if (R == 0)
        return aniso_error(ANISO_EINVAL, "no estimates");
    if (!no_shift && R < 2)
        return aniso_error(ANISO_EINVAL, "a sample variance needs at least 2 realisations");
    if (!(confidence > 0.0 && confidence < 1.0))
        return aniso_error(ANISO_EINVAL, "confidence must be in (0, 1)");
    for (i = 0; i < R; i++)
        ksum_add(&s, est[i]);
    mean = ksum_value(&s) / (double) R;
    for (i = 0; i < R; i++) {
        double e = est[i] - mean, z = est[i] - reference;
        ksum_add(&s2, e * e);
        ksum_add(&s4, e * e * e * e);
        ksum_add(&z2, z * z);
        ksum_add(&z4, z * z * z * z);
    }
    m2 = ksum_value(&s2) / (double) R;
    m4 = ksum_value(&s4) / (double) R;
    pt->realizations = R;
    pt->mean = mean;
    pt->bias = mean - reference;
    pt->bias_se = R >= 2 ? sqrt(ksum_value(&s2) / (double) (R - 1) / (double) R) : NAN;
    pt->kurtosis = R >= 4 && m2 > 0.0 ? m4 / (m2 * m2) : NAN;
    pt->lower = pt->upper = pt->dof = NAN;

    if (!no_shift) {
        double k = pt->kurtosis;
        v = ksum_value(&s2) / (double) (R - 1);
        nu = (double) (R - 1);
        /* Both directions: a light-tailed estimate (a stratified sampler's,
         * kurtosis below 3) has a more precise variance than a normal one.
         * k >= 1 always, so the denominator is >= 2 / (R (R - 1)). */
        if (isfinite(k))
            nu = 2.0 / (2.0 / (double) (R - 1) + (k - 3.0) / (double) R);
    } else {
        double q2 = ksum_value(&z2) / (double) R, q4 = ksum_value(&z4) / (double) R;
        v = q2;
        nu = R >= 2 ? (double) R : NAN;
        if (R >= 4 && q2 > 0.0) {
            double k = q4 / (q2 * q2);
            /* Both directions, at most R (R - 1) as with the shift (k -> 1
             * is an error of constant size: an exact MSE). */
            nu = k - 1.0 > 2.0 / (double) (R - 1) ? 2.0 * (double) R / (k - 1.0)
                                                   : (double) R * (double) (R - 1);
        }
    }
    pt->variance = v;
    if (isfinite(nu)) {
        if (nu < 1.0)
            nu = 1.0;
        pt->dof = nu;
        if (v > 0.0) {
            pt->lower = nu * v / chisq_quantile(1.0 - 0.5 * a, nu);
            pt->upper = nu * v / chisq_quantile(0.5 * a, nu);
        } else
            pt->lower = pt->upper = 0.0;
    }
    return ANISO_SUCCESS;
}

/* ---- the dual form ----------------------------------------------------------------- */

/* The dual form with its rows on threads (par) or on the calling thread
 * alone (inside a work item: one item per thread is the better split).
 * Each row is summed by one thread in point order and the rows in row
 * order, so both give the same bits. */
static int
dual_form(const double *x, size_t n, const aniso_integrand *f, int par, double *out)
{
    size_t d = aniso_integrand_dim(f), j;
    double *row, a0, I = aniso_integrand_integral(f), zero[ANISO_MAX_DIM] = { 0 };
    ksum tot = { 0, 0 };
    long jj;

    if (!aniso_integrand_has_autocorrelation(f))
        return aniso_error(ANISO_ENOTSUP, "integrand '%s' has no closed-form autocorrelation: "
                           "the dual form cannot be evaluated", aniso_integrand_name(f));
    if (n == 0)
        return aniso_error(ANISO_EINVAL, "empty point set");
    row = malloc(n * sizeof *row);
    if (!row)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    a0 = aniso_integrand_autocorrelation(f, zero);
    /* Rows j < k only (A(-t) = A(t)); the longest rows first. */
#pragma omp parallel for schedule(dynamic, 16) if (par)
    for (jj = 0; jj < (long) n; jj++) {
        const double *p = x + (size_t) jj * d;
        double t[ANISO_MAX_DIM];
        ksum s = { 0, 0 };
        size_t k, i;
        for (k = (size_t) jj + 1; k < n; k++) {
            const double *q = x + k * d;
            for (i = 0; i < d; i++)
                t[i] = p[i] - q[i];
            ksum_add(&s, aniso_integrand_autocorrelation(f, t));
        }
        row[jj] = ksum_value(&s);
    }
    for (j = 0; j < n; j++)
        ksum_add(&tot, 2.0 * row[j]);
    ksum_add(&tot, (double) n * a0);
    free(row);
    /* Subtract I^2 N^2 inside the compensated sum: the variance is a tiny
     * difference of the two. */
    ksum_add(&tot, -I * I * (double) n * (double) n);
    *out = ksum_value(&tot) / ((double) n * (double) n);
    if (!isfinite(*out))
        return aniso_error(ANISO_EDOM, "the autocorrelation of '%s' gave a non-finite value",
                           aniso_integrand_name(f));
    return ANISO_SUCCESS;
}

int
aniso_variance_dual_form(const double *x, size_t n, const aniso_integrand *f, double *out)
{
    return dual_form(x, n, f, 1, out);
}

/* ---- slope fits ------------------------------------------------------------------------ */

/* Thread count the work items are sized for. */
static size_t
thread_count(void)
{
#ifdef _OPENMP
    int t = omp_get_max_threads();
    return t > 1 ? (size_t) t : 1;
#else
    return 1;
#endif
}

/* ---- sweeps ----------------------------------------------------------------------------- */

static int
prediction_possible(const aniso_integrand *f, const aniso_variance_options *o, char *note,
                    size_t len)
{
    if (o->no_shift) {
        snprintf(note, len, "not computed: the dual-form identity holds for Cranley-Patterson "
                 "shifted sets, and --no-shift measures unshifted ones");
        return 0;
    }
    if (!aniso_integrand_has_autocorrelation(f)) {
        snprintf(note, len, "not computed: integrand '%s' has no closed-form torus "
                 "autocorrelation A(t)", aniso_integrand_name(f));
        return 0;
    }
    if (o->shear_set && o->shear != floor(o->shear)) {
        /* The sheared estimator is the shift of f(S y), S the shear; for
         * integer s, S is a torus automorphism and the pair differences of
         * S X with A_f are exact; otherwise A_{f o S} has no closed form. */
        snprintf(note, len, "not computed: the shear %.6g is not an integer, so the sheared "
                 "integrand's torus autocorrelation has no closed form", o->shear);
        return 0;
    }
    if (!aniso_integrand_is_periodic(f)) {
        snprintf(note, len, "not computed: integrand '%s' is not 1-periodic, so the identity "
                 "is not exact", aniso_integrand_name(f));
        return 0;
    }
    if (o->predict_max_n == 0 || o->predict_realizations == 0) {
        snprintf(note, len, "not computed: prediction disabled");
        return 0;
    }
    snprintf(note, len, "exact dual form N^-2 sum_{j,k} A(x_j - x_k) - I^2 on the "
             "%s sets, mean over the first P realisations (P = max(%zu, %.3g / (N(N-1)/2)), "
             "at most R), for N <= %zu; NaN (not predicted) above",
             o->shear_set ? "sheared, unshifted" : "unshifted", o->predict_realizations,
             o->predict_pairs, o->predict_max_n);
    return 1;
}

/* Sets in the prediction at N for R realisations. */
static size_t
predict_count(const aniso_variance_options *o, size_t n, size_t R)
{
    double pairs = 0.5 * (double) n * (double) (n > 1 ? n - 1 : 1);
    double extra = o->predict_pairs > 0.0 ? floor(o->predict_pairs / pairs) : 0.0;
    size_t P = o->predict_realizations;
    if (extra > (double) P)
        P = extra > (double) R ? R : (size_t) extra;
    return P < R ? P : R;
}

/* Predicted variance of realisations 0..P-1 of the sets in ps (whose
 * realisation i is sweep realisation first + i).  par: use the threads,
 * over the sets when there are enough of them (one dual form per thread),
 * else over each set's rows; 0 inside a work item.  Each value depends on
 * its set alone, so the split changes no bit. */
static int
predict_sets(const aniso_pointset *ps, size_t P, const aniso_integrand *f,
             const aniso_variance_options *o, int par, double *vals)
{
    size_t n = aniso_pointset_n(ps), d = aniso_pointset_dim(ps);
    int over_sets = par && P >= 2 * thread_count(), failed = 0;
    char msg[1024] = "";
    long i;

#pragma omp parallel if (over_sets)
    {
        double *y = malloc(n * d * sizeof *y);
        int st = y ? ANISO_SUCCESS : aniso_error(ANISO_ENOMEM, "out of memory");
#pragma omp for schedule(dynamic, 1)
        for (i = 0; i < (long) P; i++) {
            if (st)
                continue;
            /* Shear only (integer s here): S(x + d) = S x + S d mod 1, so
             * the pair differences of S X are those of every shifted,
             * sheared set. */
            transform_set(aniso_pointset_const_data(ps, (size_t) i), n, d, 0, o, 0, y);
            st = dual_form(y, n, f, par && !over_sets, &vals[i]);
        }
        if (st) {
            static aniso_lock fail_lock = ANISO_LOCK_INIT; /* locks without OpenMP too */
            aniso_lock_acquire(&fail_lock);
            if (!failed) {
                failed = st;
                snprintf(msg, sizeof msg, "%s", aniso_error_message());
            }
            aniso_lock_release(&fail_lock);
        }
        free(y);
    }
    return failed ? aniso_error(failed, "%s", msg) : ANISO_SUCCESS;
}

static void
finish_prediction(aniso_variance_point *pt, const double *vals, size_t P, int exact)
{
    ksum s = { 0, 0 }, s2 = { 0, 0 };
    double mean;
    size_t i;
    for (i = 0; i < P; i++)
        ksum_add(&s, vals[i]);
    mean = ksum_value(&s) / (double) P;
    for (i = 0; i < P; i++)
        ksum_add(&s2, (vals[i] - mean) * (vals[i] - mean));
    pt->predicted = mean;
    pt->predicted_realizations = P;
    if (exact)
        pt->predicted_se = 0.0;
    else
        pt->predicted_se = P >= 2 ? sqrt(ksum_value(&s2) / (double) (P - 1) / (double) P) : NAN;
}

/* A result of count points with room for stride estimates per point. */
static aniso_variance_result *
result_alloc(size_t count, size_t stride, const aniso_integrand *f,
             const aniso_variance_options *o)
{
    aniso_variance_result *r = calloc(1, sizeof *r);
    if (!r)
        return NULL;
    r->points = calloc(count ? count : 1, sizeof *r->points);
    r->estimates = malloc((count ? count : 1) * (stride ? stride : 1) * sizeof *r->estimates);
    if (!r->points || !r->estimates) {
        free(r->points);
        free(r->estimates);
        free(r);
        return NULL;
    }
    r->estimates_stride = stride;
    r->count = count;
    snprintf(r->integrand, sizeof r->integrand, "%s", aniso_integrand_name(f));
    snprintf(r->integrand_description, sizeof r->integrand_description, "%s",
             aniso_integrand_description(f));
    r->dim = aniso_integrand_dim(f);
    r->seed = o->seed;
    r->realizations = o->realizations;
    r->no_shift = o->no_shift;
    r->sheared = o->shear_set;
    r->shear = o->shear_set ? o->shear : 0.0;
    r->reference = aniso_integrand_integral(f);
    r->confidence = o->confidence;
    r->predict_max_n = o->predict_max_n;
    r->predict_realizations = o->predict_realizations;
    return r;
}

void
aniso_variance_result_free(aniso_variance_result *r)
{
    if (!r)
        return;
    free(r->points);
    free(r->estimates);
    free(r);
}

/* The identity's z and p at one point (see aniso_variance_point). */
static void
identity_compare(aniso_variance_point *pt, double reference)
{
    double v = pt->variance, p = pt->predicted, nu = pt->dof, sp = pt->predicted_se;
    double scale, vm, vp, vr, se, df, P = (double) pt->predicted_realizations;
    pt->identity_z = pt->identity_p = NAN;
    /* A failed identity stops aniso (exit 4), so its error must not be
     * understated.  The kurtosis-adjusted nu exceeds R - 1 when the
     * estimates look platykurtic, and for an integrand whose estimates
     * take few values (a step on a stratified sampler) the sample kurtosis
     * of R = 64 misses their rare values: nu near 1000 from 64 estimates
     * made cmj's step at N = 121 fail at z = -5.6 in 4 of 40 quick runs.
     * Normal theory (nu = R - 1) is the cap: conservative for light tails,
     * and heavier tails still lower nu. */
    if (pt->realizations >= 2 && nu > (double) (pt->realizations - 1))
        nu = (double) (pt->realizations - 1);
    if (!(isfinite(v) && isfinite(p) && nu > 0.0 && isfinite(sp) && P >= 1.0))
        return;
    /* Var(v) = 2 sigma^4 / nu (nu already kurtosis-adjusted); sigma^2 taken
     * as the larger of the two estimates, so a low measurement is not
     * given a small error of its own making. */
    scale = v > p ? v : p;
    vm = 2.0 * scale * scale / nu;
    vp = sp * sp;
    /* Rounding: the identity subtracts I^2 from a sum of the same size. */
    vr = pow(1e-13 * (reference * reference + fabs(p)), 2.0);
    se = sqrt(vm + vp + vr);
    if (!(se > 0.0))
        return;
    pt->identity_z = (v - p) / se;
    /* Welch-Satterthwaite: the prediction's se is itself estimated from
     * P sets (P - 1 degrees of freedom); an exact prediction has none. */
    df = (vm + vp) * (vm + vp) / (vm * vm / nu + (P >= 2.0 && vp > 0.0 ? vp * vp / (P - 1.0) : 0.0));
    if (!(df > 0.0) || !isfinite(df))
        df = nu;
    pt->identity_p = 2.0 * gsl_cdf_tdist_Q(fabs(pt->identity_z), df);
}

void
aniso_variance_identity_update(aniso_variance_result *r)
{
    size_t i, m = 0;
    double pmin = 1.0;
    r->identity_worst = 0;
    for (i = 0; i < r->count; i++) {
        identity_compare(&r->points[i], r->reference);
        if (isfinite(r->points[i].identity_p)) {
            m++;
            if (r->points[i].identity_p < pmin || m == 1) {
                pmin = r->points[i].identity_p;
                r->identity_worst = i;
            }
        }
    }
    r->identity_points = m;
    r->identity_p_family = m ? (pmin * (double) m < 1.0 ? pmin * (double) m : 1.0) : 1.0;
}

int
aniso_variance_identity_check(const aniso_variance_result *r, double alpha)
{
    const aniso_variance_point *pt;
    if (alpha <= 0.0)
        alpha = ANISO_VARIANCE_IDENTITY_ALPHA;
    if (r->identity_points == 0 || r->identity_p_family >= alpha)
        return ANISO_SUCCESS;
    pt = &r->points[r->identity_worst];
    return aniso_error(ANISO_EINTERNAL, "internal error: the measured variance disagrees with "
                       "the exact identity (doc/theory.md section 2) for %s on %s at N = %zu: "
                       "measured %.6g (%zu realisations, %.4g dof), identity %.6g +- %.3g "
                       "(%zu sets), z = %.2f, p = %.3g, Bonferroni over %zu N: %.3g < %g",
                       r->sampler, r->integrand, pt->n, pt->variance, pt->realizations,
                       pt->dof, pt->predicted, pt->predicted_se, pt->predicted_realizations,
                       pt->identity_z, pt->identity_p, r->identity_points,
                       r->identity_p_family, alpha);
}

int
aniso_variance_identity_print(const aniso_variance_result *r, const char *prefix, FILE *fp)
{
    size_t i;
    if (!prefix)
        prefix = "";
    fprintf(fp, "%s%8s  %-36s  %-24s  %7s  %8s\n", prefix, "N", "measured variance [interval]",
            "identity +- se", "z", "p");
    for (i = 0; i < r->count; i++) {
        const aniso_variance_point *p = &r->points[i];
        char meas[64], pred[48];
        snprintf(meas, sizeof meas, "%.4g [%.4g, %.4g]", p->variance, p->lower, p->upper);
        if (isfinite(p->predicted)) {
            snprintf(pred, sizeof pred, "%.4g +- %.2g", p->predicted, p->predicted_se);
            fprintf(fp, "%s%8zu  %-36s  %-24s  %7.2f  %8.3g\n", prefix, p->n, meas, pred,
                    p->identity_z, p->identity_p);
        } else
            fprintf(fp, "%s%8zu  %-36s  %-24s\n", prefix, p->n, meas, "(not predicted)");
    }
    if (r->identity_points)
        fprintf(fp, "%sidentity: %zu N compared, Bonferroni p = %.3g (self-check level %g)\n",
                prefix, r->identity_points, r->identity_p_family, ANISO_VARIANCE_IDENTITY_ALPHA);
    else {
        /* the note quotes the integrand's name (a plugin's path): one line */
        char *note = aniso_pointset_escape(r->prediction_note);
        fprintf(fp, "%sidentity: %s\n", prefix, note ? note : "?");
        free(note);
    }
    if (r->fit.lack_of_fit)
        fprintf(fp, "%slack of fit: ln(variance) is not a line in ln N (chi^2/dof = %.3g, "
                "p = %.3g < %g): read the sweep per N, not as the slope %.3f\n", prefix,
                r->fit.chi2_red, r->fit.lof_p, ANISO_VARIANCE_LOF_ALPHA, r->fit.slope);
    return ferror(fp) ? aniso_error(ANISO_EIO, "write error") : ANISO_SUCCESS;
}

static void
finish_result(aniso_variance_result *r, double t0)
{
    aniso_variance_identity_update(r);
    /* A fit failure (too few positive points) leaves NaN slopes. */
    if (aniso_variance_refit(r, 0, 0.0, INFINITY, &r->fit))
        aniso_error_clear();
    if (aniso_variance_refit(r, 1, 0.0, INFINITY, &r->predicted_fit))
        aniso_error_clear();
    r->seconds = aniso_numeric_seconds() - t0;
}

/* One N of a sweep over m integrands, cut into independent work items
 * (core/sched.h).  Item k covers realisations [first_k, first_k + count_k)
 * of every integrand: a random sampler's item makes those sets (each
 * depends only on (seed, r)) once and measures each integrand's estimate on
 * them and, for r < P, its dual form; a deterministic sampler's one set is
 * made before, and its items are blocks of shifts.  Every value lands in
 * its own slot of the item's block and the statistics are reduced later in
 * realisation order, so the result is the same bits for any thread count,
 * rank count and schedule.  The first P realisations are cut into small
 * items (P / 16 each) so that the O(N^2) predictions spread over the
 * threads; the rest into blocks of at most R / 16 that together keep to the
 * memory cap. */
typedef struct {
    aniso_sampler *s;
    const aniso_pointset *det_set;      /* the deterministic sampler's set, or NULL */
    const aniso_integrand *const *f;
    const aniso_variance_options *o;    /* m of them, agreeing on all but the shear */
    const int *predict;                 /* m flags: predicted at this N */
    size_t m, n, d, R, P, B, Bp, np;
    int serial_gen;
} sweep_ctx;

/* An item's block: thread times, then est[B * m], then pv[Bp * m]
 * (realisation j of the item, integrand c at j * m + c). */
static size_t
sweep_block_doubles(const sweep_ctx *c)
{
    return 2 + c->B * c->m + c->Bp * c->m;
}

static void
sweep_item_range(const sweep_ctx *c, size_t k, size_t *first, size_t *count)
{
    if (k < c->np) {
        *first = k * c->Bp;
        *count = c->P - *first < c->Bp ? c->P - *first : c->Bp;
    } else {
        *first = c->P + (k - c->np) * c->B;
        *count = c->R - *first < c->B ? c->R - *first : c->B;
    }
}

static int
sweep_item(void *ctx, size_t k, void *result)
{
    const sweep_ctx *c = ctx;
    double *blk = result, *est = blk + 2, *pv = blk + 2 + c->B * c->m;
    double ta = aniso_numeric_seconds(), tb;
    aniso_pointset *ps = NULL;
    size_t first, count, take, j, i;
    int st = ANISO_SUCCESS;

    sweep_item_range(c, k, &first, &count);
    take = first < c->P ? count : 0;
    if (!c->det_set) {
        /* exec: samplers run one child at a time (users' programs may not
         * be re-entrant); built-in types and point-set samplers are pure. */
        if (c->serial_gen) {
            static aniso_lock generate_lock = ANISO_LOCK_INIT; /* without OpenMP too */
            aniso_lock_acquire(&generate_lock);
            st = aniso_sampler_generate_range(c->s, c->n, c->o[0].seed, first, count, &ps);
            aniso_lock_release(&generate_lock);
        } else
            st = aniso_sampler_generate_range(c->s, c->n, c->o[0].seed, first, count, &ps);
    }
    for (j = 0; j < count && !st; j++) {
        const double *x = c->det_set ? aniso_pointset_const_data(c->det_set, 0)
                                     : aniso_pointset_const_data(ps, j);
        for (i = 0; i < c->m; i++)
            est[j * c->m + i] = estimate_one(x, c->n, c->d, first + j, c->f[i], &c->o[i]);
    }
    tb = aniso_numeric_seconds();
    if (!st && take && !c->det_set) {
        double *vals = malloc(take * sizeof *vals);
        if (!vals)
            st = aniso_error(ANISO_ENOMEM, "out of memory");
        for (i = 0; i < c->m && !st; i++) {
            if (!c->predict[i])
                continue;
            st = predict_sets(ps, take, c->f[i], &c->o[i], 0, vals);
            for (j = 0; j < take && !st; j++)
                pv[j * c->m + i] = vals[j];
        }
        free(vals);
    }
    blk[0] = tb - ta;
    blk[1] = aniso_numeric_seconds() - tb;
    aniso_pointset_free(ps);
    return st;
}

/* Work items of one N that may run at once within the memory cap
 * batch_values (see sweep_one_multi). */
#define ITEMS_IN_CAP 8

/* One N of a sweep over m integrands into pts[i] (integrand i's point). */
static int
sweep_one_multi(aniso_sampler *s, size_t n, const aniso_integrand *const *f,
                const aniso_variance_options *o, size_t m, int deterministic,
                const int *predict_ok, aniso_variance_point *const *pts,
                double *const *rows)
{
    const aniso_variance_options *o0 = &o[0];
    size_t d = aniso_integrand_dim(f[0]), R = o0->realizations, P = 0;
    size_t cap = o0->batch_values ? o0->batch_values : ((size_t) 1 << 22);
    size_t nitems, k, j, i, bd;
    aniso_pointset *ps = NULL;
    double t0 = aniso_numeric_seconds(), *blocks = NULL, *est = NULL, *pv = NULL, tm = 0.0, tp = 0.0, wall;
    int predict[64], any_predict = 0, st = ANISO_SUCCESS;
    sweep_ctx c;

    if (deterministic && o0->no_shift)
        R = 1;
    for (i = 0; i < m; i++) {
        predict[i] = predict_ok[i] && n <= o0->predict_max_n;
        any_predict |= predict[i];
    }
    if (any_predict)
        P = deterministic ? 1 : predict_count(o0, n, R);
    memset(&c, 0, sizeof c);
    c.s = s;
    c.f = f;
    c.o = o;
    c.predict = predict;
    c.m = m;
    c.n = n;
    c.d = d;
    c.R = R;
    c.serial_gen = aniso_sampler_get_type(s) == NULL;
    if (deterministic) {
        /* One set; realisation r differs only by its shift. */
        if ((st = aniso_sampler_generate_range(s, n, o0->seed, 0, 1, &ps)))
            return st;
        c.det_set = ps;
        c.P = 0;
        c.B = (R + 15) / 16;
        c.Bp = 0;
        c.np = 0;
    } else {
        c.P = P;
        /* The item count depends on the inputs alone (N, R, d, P, the cap),
         * never on the thread count: under MPI every rank must make the
         * same aniso_sched_run call whatever its OMP_NUM_THREADS.  Items
         * are sized so that ITEMS_IN_CAP of them at once keep within the
         * memory cap (more threads than that hold proportionally more). */
        c.B = cap / (n * d * ITEMS_IN_CAP);
        if (c.B > (R + 15) / 16)
            c.B = (R + 15) / 16;
        if (c.B < 1)
            c.B = 1;
        c.Bp = (P + 15) / 16;
        if (c.Bp > c.B)
            c.Bp = c.B;
        if (c.Bp < 1)
            c.Bp = 1;
        c.np = P ? (P + c.Bp - 1) / c.Bp : 0;
    }
    nitems = c.np + (R - c.P + c.B - 1) / c.B;
    bd = sweep_block_doubles(&c);
    blocks = malloc(nitems * bd * sizeof *blocks);
    est = malloc(R * sizeof *est);
    pv = malloc((P ? P : 1) * sizeof *pv);
    if (!blocks || !est || !pv) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto out;
    }
    if ((st = aniso_sched_run(nitems, bd * sizeof *blocks, sweep_item, &c, blocks)))
        goto out;
    for (k = 0; k < nitems; k++) {
        tm += blocks[k * bd];
        tp += blocks[k * bd + 1];
    }
    if (deterministic && P) {
        /* One dual form per integrand, on the unshifted set. */
        double t1 = aniso_numeric_seconds();
        for (i = 0; i < m && !st; i++)
            if (predict[i]) {
                st = predict_sets(ps, 1, f[i], &o[i], !aniso_sched_in_item(), pv);
                if (!st)
                    finish_prediction(pts[i], pv, 1, 1);
            }
        tp += aniso_numeric_seconds() - t1;
        if (st)
            goto out;
    }
    wall = aniso_numeric_seconds() - t0;
    for (i = 0; i < m && !st; i++) {
        aniso_variance_point *pt = pts[i];
        double pr, pse;
        size_t pn;
        for (k = 0; k < nitems; k++) {
            size_t first, count;
            const double *b = blocks + k * bd;
            sweep_item_range(&c, k, &first, &count);
            for (j = 0; j < count; j++) {
                est[first + j] = b[2 + j * m + i];
                if (first + j < c.P)
                    pv[first + j] = b[2 + c.B * m + j * m + i];
            }
        }
        for (j = 0; j < R; j++)
            if (!isfinite(est[j])) {
                st = aniso_error(ANISO_EDOM, "integrand '%s' gave a non-finite estimate for "
                                 "realisation %zu, N = %zu", aniso_integrand_name(f[i]), j, n);
                goto out;
            }
        if (!deterministic) {
            pt->predicted = pt->predicted_se = NAN;
            pt->predicted_realizations = 0;
            if (predict[i] && P)
                finish_prediction(pt, pv, P, 0);
        } else if (!predict[i]) {
            pt->predicted = pt->predicted_se = NAN;
            pt->predicted_realizations = 0;
        }
        pr = pt->predicted;
        pse = pt->predicted_se;
        pn = pt->predicted_realizations;
        /* Kept for the slope's standard error (the jackknife over realisations). */
        memcpy(rows[i], est, R * sizeof *est);
        st = aniso_variance_statistics(est, R, aniso_integrand_integral(f[i]), o[i].no_shift,
                                       o[i].confidence, pt);
        pt->n = n;
        /* The N's wall-clock time, apportioned by the thread time each
         * part took, shared evenly by the integrands measured together. */
        pt->seconds_measure = (tm + tp > 0.0 ? wall * tm / (tm + tp) : wall) / (double) m;
        pt->seconds_predict = (tm + tp > 0.0 ? wall * tp / (tm + tp) : 0.0) / (double) m;
        pt->predicted = pr;
        pt->predicted_se = pse;
        pt->predicted_realizations = pn;
    }
out:
    aniso_pointset_free(ps);
    free(blocks);
    free(est);
    free(pv);
    return st;
}

int
vfy_variance_ns(const aniso_sampler *s, const aniso_variance_options *o, size_t *ns,
                size_t *count)
{
    size_t i;
    int st;
    if (o->n_list) {
        if (o->n_count == 0 || o->n_count > ANISO_VARIANCE_MAX_POINTS)
            return aniso_error(ANISO_EINVAL, "give 1 to %d values of N",
                               ANISO_VARIANCE_MAX_POINTS);
        for (i = 0; i < o->n_count; i++) {
            if ((st = aniso_sampler_check_n(s, o->n_list[i])))
                return st;
            if (i && o->n_list[i] <= o->n_list[i - 1])
                return aniso_error(ANISO_EINVAL, "N values must increase");
            ns[i] = o->n_list[i];
        }
        *count = o->n_count;
        return ANISO_SUCCESS;
    }
    if (o->n_min < 1 || o->n_min > o->n_max)
        return aniso_error(ANISO_EINVAL, "bad N range %zu:%zu", o->n_min, o->n_max);
    *count = aniso_sampler_n_sweep(s, o->n_min, o->n_max, o->n_ratio, ns,
                                   ANISO_VARIANCE_MAX_POINTS);
    if (*count == 0)
        return aniso_error(ANISO_EINVAL, "sampler '%s' can make no N in %zu:%zu",
                           aniso_sampler_name(s), o->n_min, o->n_max);
    return ANISO_SUCCESS;
}

/* Whether two integrands' options let them share one sweep's sets. */
static int
options_share_sets(const aniso_variance_options *a, const aniso_variance_options *b)
{
    size_t i;
    if (a->n_min != b->n_min || a->n_max != b->n_max || a->n_ratio != b->n_ratio
        || a->n_count != b->n_count || !a->n_list != !b->n_list
        || a->realizations != b->realizations || a->seed != b->seed
        || a->no_shift != b->no_shift || a->predict_max_n != b->predict_max_n
        || a->predict_realizations != b->predict_realizations
        || a->predict_pairs != b->predict_pairs || a->batch_values != b->batch_values)
        return 0;
    for (i = 0; a->n_list && i < a->n_count; i++)
        if (a->n_list[i] != b->n_list[i])
            return 0;
    return 1;
}

int
aniso_variance_sweep_multi(aniso_sampler *s, const aniso_integrand *const *f,
                           const aniso_variance_options *o, size_t m,
                           aniso_variance_result **out)
{
    size_t ns[ANISO_VARIANCE_MAX_POINTS], count, i, c, d;
    aniso_variance_result *r[64];
    aniso_variance_point *pts[64];
    int predict_ok[64];
    double t0 = aniso_numeric_seconds();
    int st = ANISO_SUCCESS, deterministic = aniso_sampler_is_deterministic(s);

    if (m == 0 || m > 64)
        return aniso_error(ANISO_EINVAL, "a shared sweep takes 1 to 64 integrands, not %zu", m);
    d = aniso_integrand_dim(f[0]);
    for (c = 0; c < m; c++) {
        out[c] = NULL;
        if (aniso_sampler_dim(s) != aniso_integrand_dim(f[c]))
            return aniso_error(ANISO_EINVAL, "sampler '%s' is %zu-D but integrand '%s' is "
                               "%zu-D", aniso_sampler_name(s), aniso_sampler_dim(s),
                               aniso_integrand_name(f[c]), aniso_integrand_dim(f[c]));
        if ((st = check_options(&o[c], d)))
            return st;
        if (c && !options_share_sets(&o[0], &o[c]))
            return aniso_error(ANISO_EINVAL, "a shared sweep needs the same N, realisations, "
                               "seed, shift and prediction options for every integrand "
                               "(integrand %zu, '%s', differs)", c + 1,
                               aniso_integrand_name(f[c]));
    }
    if (o->realizations < 1 || (o->realizations < 2 && !o->no_shift))
        return aniso_error(ANISO_EINVAL, "a variance over shifts needs at least 2 "
                           "realisations, not %zu", o->realizations);
    if (o->realizations > ((size_t) 1 << 26))
        return aniso_error(ANISO_EINVAL, "%zu realisations is too many", o->realizations);
    if ((st = vfy_variance_ns(s, o, ns, &count)))
        return st;
    for (c = 0; c < m; c++) {
        r[c] = result_alloc(count, deterministic && o->no_shift ? 1 : o->realizations, f[c],
                            &o[c]);
        if (!r[c]) {
            st = aniso_error(ANISO_ENOMEM, "out of memory");
            goto fail;
        }
        snprintf(r[c]->sampler, sizeof r[c]->sampler, "%s", aniso_sampler_name(s));
        r[c]->deterministic = deterministic;
        predict_ok[c] = prediction_possible(f[c], &o[c], r[c]->prediction_note,
                                            sizeof r[c]->prediction_note);
    }
    for (i = 0; i < count; i++) {
        double *rows[64];
        for (c = 0; c < m; c++) {
            rows[c] = r[c]->estimates + i * r[c]->estimates_stride;
            pts[c] = &r[c]->points[i];
            pts[c]->n = ns[i];
            pts[c]->predicted = pts[c]->predicted_se = NAN;
        }
        st = sweep_one_multi(s, ns[i], f, o, m, deterministic, predict_ok, pts, rows);
        if (st) {
            st = aniso_error_prefix(st, "N = %zu", ns[i]);
            goto fail;
        }
        if (o->progress)
            o->progress(o->progress_ctx, i + 1, count, ns[i]);
    }
    for (c = 0; c < m; c++) {
        finish_result(r[c], t0);
        out[c] = r[c];
    }
    return ANISO_SUCCESS;
fail:
    for (c = 0; c < m; c++)
        aniso_variance_result_free(r[c]);
    return st;
}

int
aniso_variance_sweep(aniso_sampler *s, const aniso_integrand *f,
                     const aniso_variance_options *o, aniso_variance_result **out)
{
    const aniso_integrand *fs[1];
    fs[0] = f;
    return aniso_variance_sweep_multi(s, fs, o, 1, out);
}

int
aniso_variance_sweep_pointsets(const aniso_pointset *const *sets, size_t count,
                               const aniso_integrand *f, const aniso_variance_options *o,
                               aniso_variance_result **out)
{
    size_t i, d = aniso_integrand_dim(f), maxR = 0;
    aniso_variance_result *r;
    double t0 = aniso_numeric_seconds(), *est, *pv = NULL;
    int st, predict, all_single = 1;

    if (count == 0 || count > ANISO_VARIANCE_MAX_POINTS)
        return aniso_error(ANISO_EINVAL, "give 1 to %d point sets", ANISO_VARIANCE_MAX_POINTS);
    if ((st = check_options(o, d)))
        return st;
    for (i = 0; i < count; i++) {
        size_t R = aniso_pointset_realizations(sets[i]);
        if (aniso_pointset_dim(sets[i]) != d)
            return aniso_error(ANISO_EINVAL, "point set %zu is %zu-D but integrand '%s' is "
                               "%zu-D", i + 1, aniso_pointset_dim(sets[i]),
                               aniso_integrand_name(f), d);
        if (i && aniso_pointset_n(sets[i]) <= aniso_pointset_n(sets[i - 1]))
            return aniso_error(ANISO_EINVAL, "point sets must have increasing N (set %zu has "
                               "N = %zu after %zu)", i + 1, aniso_pointset_n(sets[i]),
                               aniso_pointset_n(sets[i - 1]));
        if (R > maxR)
            maxR = R;
        all_single &= R == 1;
    }
    if (all_single && !o->no_shift && o->realizations == 1)
        return aniso_error(ANISO_EINVAL, "a variance over shifts of one set needs at least 2 "
                           "realisations (shifts)");
    {
        size_t Rmax = maxR > o->realizations ? maxR : o->realizations;
        if (Rmax < 1000)
            Rmax = 1000;
        r = result_alloc(count, Rmax, f, o);
        if (!r)
            return aniso_error(ANISO_ENOMEM, "out of memory");
        est = malloc((Rmax ? Rmax : 1) * sizeof *est);
        pv = malloc(Rmax * sizeof *pv);
    }
    r->realizations = 0;
    snprintf(r->sampler, sizeof r->sampler, "%s",
             aniso_pointset_sampler(sets[0]) ? aniso_pointset_sampler(sets[0]) : "input");
    r->deterministic = all_single;
    predict = prediction_possible(f, o, r->prediction_note, sizeof r->prediction_note);
    if (!est || !pv) {
        free(est);
        free(pv);
        aniso_variance_result_free(r);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    for (i = 0; i < count && !st; i++) {
        const aniso_pointset *ps = sets[i];
        size_t n = aniso_pointset_n(ps), R = aniso_pointset_realizations(ps), k;
        aniso_variance_point *pt = &r->points[i];
        double tm = aniso_numeric_seconds();
        int single = R == 1;

        if (!single && o->realizations && o->realizations < R)
            R = o->realizations;
        if (single) {
            /* One set: realisations are its shifts (or the set itself). */
            R = o->no_shift ? 1 : (o->realizations ? o->realizations : 1000);
#pragma omp parallel for schedule(dynamic, 1)
            for (k = 0; k < R; k++)
                est[k] = estimate_one(aniso_pointset_const_data(ps, 0), n, d, k, f, o);
        } else {
#pragma omp parallel for schedule(dynamic, 1)
            for (k = 0; k < R; k++)
                est[k] = estimate_one(aniso_pointset_const_data(ps, k), n, d, k, f, o);
        }
        for (k = 0; k < R && !st; k++)
            if (!isfinite(est[k]))
                st = aniso_error(ANISO_EDOM, "integrand '%s' gave a non-finite estimate",
                                 aniso_integrand_name(f));
        if (!st && R < 2 && !o->no_shift)
            st = aniso_error(ANISO_EINVAL, "point set %zu: a variance needs at least 2 "
                             "realisations", i + 1);
        if (!st) {
            memcpy(r->estimates + i * r->estimates_stride, est, R * sizeof *est);
            st = aniso_variance_statistics(est, R, aniso_integrand_integral(f), o->no_shift,
                                           o->confidence, pt);
        }
        if (R > r->realizations)
            r->realizations = R;
        pt->n = n;
        pt->seconds_measure = aniso_numeric_seconds() - tm;
        pt->predicted = pt->predicted_se = NAN;
        if (!st && predict && n <= o->predict_max_n) {
            size_t P = single ? 1 : predict_count(o, n, R);
            tm = aniso_numeric_seconds();
            st = predict_sets(ps, P, f, o, 1, pv);
            if (!st)
                finish_prediction(pt, pv, P, single);
            pt->seconds_predict = aniso_numeric_seconds() - tm;
        }
        if (st)
            st = aniso_error_prefix(st, "point set %zu (N = %zu)", i + 1, n);
        else if (o->progress)
            o->progress(o->progress_ctx, i + 1, count, n);
    }
    free(est);
    free(pv);
    if (st) {
        aniso_variance_result_free(r);
        return st;
    }
    finish_result(r, t0);
    *out = r;
    return ANISO_SUCCESS;
}

/* ---- output ---------------------------------------------------------------------- */

/* Every CSV number the one way (core/numeric.h). */
#define put_num aniso_numeric_fput

int
aniso_variance_write_csv(const aniso_variance_result *r, FILE *fp)
{
    size_t i;
    fputs("n,variance,lower,upper,predicted\n", fp);
    for (i = 0; i < r->count; i++) {
        const aniso_variance_point *p = &r->points[i];
        fprintf(fp, "%zu,", p->n);
        put_num(fp, p->variance);
        fputc(',', fp);
        put_num(fp, p->lower);
        fputc(',', fp);
        put_num(fp, p->upper);
        fputc(',', fp);
        put_num(fp, p->predicted);
        fputc('\n', fp);
    }
    if (ferror(fp))
        return aniso_error(ANISO_EIO, "write error");
    return ANISO_SUCCESS;
}
