/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* variance_fit.c: the slope of ln variance against ln N over a sweep, its
 * jackknife standard error and dof, and the refits of a result over a
 * range of N (see variance.h). */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include "../core/error.h"
#include "../core/numeric.h"
#include "variance.h"

typedef aniso_numeric_sum ksum;
#define ksum_add aniso_numeric_sum_add
#define ksum_value aniso_numeric_sum_value

/* One point of a slope fit: N, the variance and its dof, and (when known)
 * the R estimates it came from with the centre their deviations are taken
 * about (their mean, or the reference I for an MSE). */
typedef struct {
    double n, v, nu;
    const double *est;
    size_t R;
    double centre;
    int mse;          /* v is the MSE about centre (no_shift), not a sample variance */
} fit_point;

/* The Satterthwaite dof of a variance estimated from R values of
 * kurtosis k, in both directions, within [1, R (R - 1)] (k >= 1 always,
 * and k = 1 is the upper end). */
static double
kurtosis_dof(double k, size_t R)
{
    double nu, top = (double) R * (double) (R - 1);
    if (R < 2)
        return NAN;
    if (!isfinite(k))
        return (double) (R - 1);
    nu = 2.0 / (2.0 / (double) (R - 1) + (k - 3.0) / (double) R);
    if (!(nu > 0.0) || nu > top)
        nu = nu > 0.0 ? top : 1.0;
    return nu < 1.0 ? 1.0 : nu;
}

/* Two-sided Student t quantile for the slope's interval: the one quantile
 * family of the fit (interval, p-values from slope_se and slope_nu). */
static double
slope_quantile(double confidence, double nu)
{
    if (!(nu > 0.0))
        return NAN;
    if (nu > 1e8)
        return gsl_cdf_ugaussian_Pinv(0.5 + 0.5 * confidence);
    return gsl_cdf_tdist_Pinv(0.5 + 0.5 * confidence, nu);
}

/* The slope's variance from the estimates themselves: the jackknife of
 * the whole sweep over realisation indices.  Leaving realisation r out at
 * every N at once (each v_i recomputed without it, exactly: SS - R/(R-1)
 * (e_r - mean)^2 over R - 2 for a sample variance, sum z^2 - z_r^2 over
 * R - 1 for an MSE) gives the slope s_(-r) = sum_i c_i ln v_i^(-r) with the
 * weights fixed; Var = (R-1)/R sum_r (s_(-r) - mean)^2.  Realisations with
 * different indices are independent; the same index at two N may be
 * correlated (a sampler whose sets are nested or reuse streams across N):
 * leaving it out at every N keeps that covariance in the result.  The
 * jackknife keeps the log's curvature, which the first-order sandwich
 * (infinitesimal jackknife) drops: at R = 64 the latter's error was 6-8 %
 * low.  *nu: the kurtosis Satterthwaite dof of the sum of the squared
 * pseudo-deviations.  ANISO_EINVAL when some point has no estimates (the
 * caller then falls back to the weights). */
static int
jackknife(const fit_point *pt, const size_t *idx, const double *c, size_t m, double *var,
         double *nu)
{
    size_t i, r, Rmin = (size_t) -1, Rmax = 0;
    ksum s1 = { 0, 0 }, s2 = { 0, 0 }, s4 = { 0, 0 };
    double *S, mean, S2, S4;

    for (i = 0; i < m; i++) {
        const fit_point *p = &pt[idx[i]];
        if (!p->est || p->R < 3 || !(p->v > 0.0))
            return ANISO_EINVAL;
        if (p->R < Rmin)
            Rmin = p->R;
        if (p->R > Rmax)
            Rmax = p->R;
    }
    S = calloc(Rmax, sizeof *S);
    if (!S)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < m; i++) {
        const fit_point *p = &pt[idx[i]];
        ksum ss = { 0, 0 };
        double R = (double) p->R, lv = log(p->v), SS;
        int mse = p->mse;
        for (r = 0; r < p->R; r++) {
            double e = p->est[r] - p->centre;
            ksum_add(&ss, e * e);
        }
        SS = ksum_value(&ss);
        for (r = 0; r < Rmax; r++) {
            double vr = p->v;
            if (r < p->R) {
                double e = p->est[r] - p->centre;
                vr = mse ? (SS - e * e) / (R - 1.0) : (SS - R / (R - 1.0) * e * e) / (R - 2.0);
            }
            /* A leave-one-out variance of 0 (all other estimates equal)
             * has no log: that realisation's pseudo-value is the largest
             * change a positive variance allows, 0 here. */
            S[r] += c[i] * (vr > 0.0 ? log(vr) - lv : 0.0);
        }
    }
    for (r = 0; r < Rmax; r++)
        ksum_add(&s1, S[r]);
    mean = ksum_value(&s1) / (double) Rmax;
    for (r = 0; r < Rmax; r++) {
        double e = S[r] - mean;
        ksum_add(&s2, e * e);
        ksum_add(&s4, e * e * e * e);
    }
    free(S);
    S2 = ksum_value(&s2);
    S4 = ksum_value(&s4);
    *var = S2 * (double) (Rmax - 1) / (double) Rmax;
    *nu = S2 > 0.0 ? kurtosis_dof((double) Rmax * S4 / (S2 * S2), Rmin) : (double) (Rmin - 1);
    return ANISO_SUCCESS;
}

/* Whether every point used has its estimates (then the jackknife). */
static int
with_estimates(const fit_point *pt, const size_t *idx, size_t m)
{
    size_t i;
    for (i = 0; i < m; i++)
        if (!pt[idx[i]].est || pt[idx[i]].R < 3 || !(pt[idx[i]].v > 0.0))
            return 0;
    return 1;
}

/* The fit over the points with a positive finite variance. */
static int
fit_points(const fit_point *pt, size_t count, double confidence, aniso_variance_fit *fit)
{
    double *x, *y, *w, *c, lo = INFINITY, hi = -INFINITY, se2 = NAN, nu = NAN;
    aniso_numeric_line line;
    size_t m = 0, i, *idx;
    int weighted = 1, st = ANISO_SUCCESS;

    memset(fit, 0, sizeof *fit);
    fit->slope = fit->intercept = fit->slope_se = fit->slope_lo = fit->slope_hi = NAN;
    fit->slope_nu = fit->chi2_red = fit->lof_p = NAN;
    fit->n_min = fit->n_max = NAN;
    fit->confidence = confidence;
    if (!(confidence > 0.0 && confidence < 1.0))
        return aniso_error(ANISO_EINVAL, "confidence must be in (0, 1)");
    for (i = 0; i < count; i++)
        if (pt[i].v > 0.0 && isfinite(pt[i].v) && !(pt[i].nu > 0.0 && isfinite(pt[i].nu)))
            weighted = 0;
    x = malloc((count + 1) * sizeof *x);
    y = malloc((count + 1) * sizeof *y);
    w = malloc((count + 1) * sizeof *w);
    c = malloc((count + 1) * sizeof *c);
    idx = malloc((count + 1) * sizeof *idx);
    if (!x || !y || !w || !c || !idx) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto out;
    }
    for (i = 0; i < count; i++) {
        if (!(pt[i].v > 0.0 && isfinite(pt[i].v) && pt[i].n > 0.0))
            continue;
        x[m] = log(pt[i].n);
        y[m] = log(pt[i].v);
        w[m] = weighted ? 0.5 * pt[i].nu : 1.0;
        idx[m] = i;
        if (pt[i].n < lo) lo = pt[i].n;
        if (pt[i].n > hi) hi = pt[i].n;
        m++;
    }
    fit->points_used = m;
    fit->weighted = weighted;
    if (m < 2) {
        st = aniso_error(ANISO_EINVAL, "a slope needs at least 2 points with a positive "
                         "variance, not %zu", m);
        goto out;
    }
    fit->n_min = lo;
    fit->n_max = hi;
    aniso_numeric_line_fit(x, y, weighted ? w : NULL, m, &line);
    if (!(line.sxx > 0.0)) {
        st = aniso_error(ANISO_ENOCONV, "least-squares fit failed (all N equal?)");
        goto out;
    }
    if (m >= 3 && weighted) {
        fit->chi2_red = line.chi2 / (double) (m - 2);
        /* The weights are 1/Var(ln v), so a straight line leaves
         * chi^2 ~ chi^2_{m-2}; a staircase or a bend does not. */
        fit->lof_p = gsl_cdf_chisq_Q(line.chi2, (double) (m - 2));
        fit->lack_of_fit = fit->lof_p < ANISO_VARIANCE_LOF_ALPHA;
    }
    for (i = 0; i < m && with_estimates(pt, idx, m); i++)
        w[i] = 0.5 * (double) (pt[idx[i]].R - 1);
    if (with_estimates(pt, idx, m)) {
        /* With the estimates the slope's error is the jackknife, valid for
         * any fixed weights: the design's (R_i - 1)/2, not the estimated
         * kurtosis', so that on a curved ln v (a pre-asymptotic sweep) the
         * slope's target, the same fit to the true variances, does not
         * move with the kurtosis estimates (whose noise the jackknife does
         * not see).  The kurtosis weights above test the lack of fit. */
        aniso_numeric_line_fit(x, y, w, m, &line);
        weighted = 1;
    }
    fit->slope = line.slope;
    fit->intercept = line.intercept;
    /* slope = sum_i c_i ln v_i */
    for (i = 0; i < m; i++)
        c[i] = (weighted ? w[i] : 1.0) * (x[i] - line.xmean) / line.sxx;
    st = jackknife(pt, idx, c, m, &se2, &nu);
    if (st == ANISO_EINVAL) {
        /* No estimates (a summary, the prediction): the weights as the
         * known 1 / Var(ln v_i), independent points, Satterthwaite's dof
         * over them; unweighted, the residuals with m - 2. */
        st = ANISO_SUCCESS;
        if (weighted) {
            double num = 0.0, den = 0.0;
            for (i = 0; i < m; i++) {
                double a = c[i] * c[i] / w[i];
                num += a;
                den += a * a / pt[idx[i]].nu;
            }
            se2 = 1.0 / line.sxx;
            nu = den > 0.0 ? num * num / den : NAN;
        } else if (m > 2) {
            se2 = line.chi2 / (double) (m - 2) / line.sxx;
            nu = (double) (m - 2);
        }
    }
    if (st)
        goto out;
    /* No widening for lack of fit here: the jackknife is the slope's error
     * whatever the curve (its target is the same fit to the true
     * variances), so this interval keeps its 95 %; verify decides on the
     * conservative one (aniso_variance_fit_conservative). */
    fit->slope_se = sqrt(se2);
    fit->slope_nu = nu;
    if (m >= 3 && isfinite(fit->slope_se)) {
        double q = slope_quantile(confidence, nu);
        fit->slope_lo = fit->slope - q * fit->slope_se;
        fit->slope_hi = fit->slope + q * fit->slope_se;
    }
out:
    free(x);
    free(y);
    free(w);
    free(c);
    free(idx);
    return st;
}

int
aniso_variance_fit_slope(const double *n, const double *v, const double *dof, size_t count,
                         double confidence, aniso_variance_fit *fit)
{
    fit_point *pt = malloc((count + 1) * sizeof *pt);
    size_t i;
    int st;
    if (!pt)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < count; i++) {
        pt[i].n = n[i];
        pt[i].v = v[i];
        pt[i].nu = dof ? dof[i] : NAN;
        pt[i].est = NULL;
        pt[i].R = 0;
        pt[i].centre = NAN;
        pt[i].mse = 0;
    }
    st = fit_points(pt, count, confidence, fit);
    free(pt);
    return st;
}

int
aniso_variance_fit_slope_estimates(const double *n, const double *est, size_t stride,
                                   const size_t *R, size_t count, int no_shift,
                                   double reference, double confidence,
                                   aniso_variance_fit *fit)
{
    fit_point *pt = malloc((count + 1) * sizeof *pt);
    size_t i;
    int st = ANISO_SUCCESS;
    if (!pt)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < count && !st; i++) {
        aniso_variance_point p;
        if (R[i] > stride)
            st = aniso_error(ANISO_EINVAL, "point %zu has %zu estimates, more than the "
                             "stride %zu", i + 1, R[i], stride);
        else
            st = aniso_variance_statistics(est + i * stride, R[i], reference, no_shift,
                                           confidence, &p);
        pt[i].n = n[i];
        pt[i].v = st ? NAN : p.variance;
        pt[i].nu = st ? NAN : p.dof;
        pt[i].est = est + i * stride;
        pt[i].R = R[i];
        pt[i].centre = no_shift || st ? reference : p.mean;
        pt[i].mse = no_shift;
    }
    if (!st)
        st = fit_points(pt, count, confidence, fit);
    free(pt);
    return st;
}

static int
refit_points(const aniso_variance_result *r, int which, double n_min, double n_max,
             aniso_variance_fit *fit)
{
    fit_point *pt = malloc((r->count + 1) * sizeof *pt);
    size_t i, m = 0;
    int st;

    if (!pt)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < r->count; i++) {
        const aniso_variance_point *p = &r->points[i];
        double val = which ? p->predicted : p->variance, nu;
        if ((double) p->n < n_min || (double) p->n > n_max || !(val > 0.0))
            continue;
        if (which) {
            double se = p->predicted_se;
            nu = se > 0.0 && isfinite(se) ? 2.0 * val * val / (se * se) : NAN;
        } else
            nu = p->dof;
        pt[m].n = (double) p->n;
        pt[m].v = val;
        pt[m].nu = nu;
        pt[m].est = !which && r->estimates && p->realizations <= r->estimates_stride
                        ? r->estimates + i * r->estimates_stride : NULL;
        pt[m].R = p->realizations;
        pt[m].centre = r->no_shift ? r->reference : p->mean;
        pt[m].mse = r->no_shift;
        m++;
    }
    st = fit_points(pt, m, r->confidence, fit);
    free(pt);
    return st;
}

int
aniso_variance_refit(const aniso_variance_result *r, int which, double n_min, double n_max,
                     aniso_variance_fit *fit)
{
    return refit_points(r, which, n_min, n_max, fit);
}

int
aniso_variance_fit_conservative(const aniso_variance_fit *f, double *se, double *nu,
                                double ci[2])
{
    double s = f->slope_se, n = f->slope_nu;
    if (f->lack_of_fit && f->chi2_red > 1.0) {
        /* ln v is not a line: the slope is still the best line's, but a
         * verdict reads it as the rate, so the scatter about the line is
         * counted as error, with its dof. */
        s *= sqrt(f->chi2_red);
        if (f->points_used >= 2 && n > (double) f->points_used - 2.0)
            n = (double) f->points_used - 2.0;
    }
    *se = s;
    *nu = n;
    ci[0] = ci[1] = NAN;
    if (f->points_used >= 3 && isfinite(s)) {
        double q = slope_quantile(f->confidence, n);
        ci[0] = f->slope - q * s;
        ci[1] = f->slope + q * s;
    }
    return f->lack_of_fit && f->chi2_red > 1.0;
}
