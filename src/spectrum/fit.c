/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* fit.c: monomial profile fits, bootstrap intervals, growth exponents,
 * log-log slopes.  See fit.h. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_rng.h>

#include "../core/error.h"
#include "../core/numeric.h"
#include "fit.h"
#include "../core/rng.h"

/* Profile values at or below this are zeros (rounding of exact zeros). */
#define TINY 1e-10

const char *
aniso_fit_ci_name(aniso_fit_ci ci)
{
    switch (ci) {
    case ANISO_FIT_CI_BOOTSTRAP: return "bootstrap over realisations";
    case ANISO_FIT_CI_RESIDUALS: return "regression residuals";
    default: return "none";
    }
}

/* ---- log-log slopes ------------------------------------------------------- */

static int
loglog(const double *x, const double *y, const double *w, size_t n, double level,
       int known_sigma, aniso_slope *out)
{
    double *lx, *ly, chi2, xm, S, vs, vi, q;
    aniso_numeric_line line;
    size_t i, m;

    memset(out, 0, sizeof *out);
    out->slope = out->intercept = out->slope_se = out->intercept_se = NAN;
    out->slope_ci[0] = out->slope_ci[1] = NAN;
    out->level = level;
    if (!(level > 0.0 && level < 1.0))
        return aniso_error(ANISO_EINVAL, "fit: confidence level %g not in (0, 1)", level);
    lx = malloc(2 * (n ? n : 1) * sizeof *lx);
    if (!lx)
        return aniso_error(ANISO_ENOMEM, "fit: out of memory");
    ly = lx + (n ? n : 1);
    /* The logs of the usable points; NAN marks the others, which the line
     * fit skips. */
    for (i = 0; i < n; i++) {
        int ok = x[i] > 0.0 && y[i] > 0.0 && isfinite(x[i]) && isfinite(y[i]);
        lx[i] = ok ? log(x[i]) : NAN;
        ly[i] = ok ? log(y[i]) : NAN;
    }
    aniso_numeric_line_fit(lx, ly, w, n, &line);
    free(lx);
    m = line.n;
    out->n = m;
    if (m < 2)
        return aniso_error(ANISO_EINVAL, "fit: a slope needs 2 positive points, %zu given", m);
    if (!(line.sxx > 0.0))
        return aniso_error(ANISO_EINVAL, "fit: all x values are equal");
    out->slope = line.slope;
    out->intercept = line.intercept;
    chi2 = line.chi2;
    xm = line.xmean;
    S = line.wsum;
    vs = 1.0 / line.sxx;
    out->chi2 = chi2;
    vi = 1.0 / S + xm * xm / line.sxx;
    if (known_sigma) {
        q = gsl_cdf_ugaussian_Pinv(0.5 + 0.5 * level);
        out->residual_scaled = 0;
    } else {
        out->residual_scaled = 1;
        if (m > 2) {
            double s2 = chi2 / (double) (m - 2);
            vs *= s2;
            vi *= s2;
            q = gsl_cdf_tdist_Pinv(0.5 + 0.5 * level, (double) (m - 2));
        } else {
            vs = vi = INFINITY;
            q = INFINITY;
        }
    }
    out->slope_se = sqrt(vs);
    out->intercept_se = sqrt(vi);
    out->slope_ci[0] = out->slope - q * out->slope_se;
    out->slope_ci[1] = out->slope + q * out->slope_se;
    if (!isfinite(out->slope_ci[0]) || !isfinite(out->slope_ci[1])) {
        out->slope_ci[0] = -INFINITY;
        out->slope_ci[1] = INFINITY;
    }
    return ANISO_SUCCESS;
}

int
aniso_fit_loglog(const double *x, const double *y, const double *sigma, size_t n, double level,
                 int scale_residuals, aniso_slope *out)
{
    double *w;
    size_t i;
    int st;
    if (!x || !y || !out)
        return aniso_error(ANISO_EINVAL, "fit: missing argument");
    if (!sigma)
        return loglog(x, y, NULL, n, level, 0, out);
    w = malloc(sizeof(double) * (n ? n : 1));
    if (!w)
        return aniso_error(ANISO_ENOMEM, "fit: out of memory");
    for (i = 0; i < n; i++)
        w[i] = sigma[i] > 0.0 ? 1.0 / (sigma[i] * sigma[i]) : 0.0;
    st = loglog(x, y, w, n, level, !scale_residuals, out);
    free(w);
    return st;
}

int
aniso_fit_loglog_weighted(const double *x, const double *y, const double *w, size_t n,
                          double level, aniso_slope *out)
{
    if (!x || !y || !out)
        return aniso_error(ANISO_EINVAL, "fit: missing argument");
    return loglog(x, y, w, n, level, 0, out);
}

/* ---- the monomial model ------------------------------------------------------ */

aniso_fit_options
aniso_fit_options_default(void)
{
    aniso_fit_options o;
    memset(&o, 0, sizeof o);
    return o;
}

static aniso_fit_options
resolve(const aniso_fit_options *opt)
{
    aniso_fit_options o = opt ? *opt : aniso_fit_options_default();
    if (!o.bootstrap)
        o.bootstrap = 200;
    if (!(o.level > 0.0 && o.level < 1.0))
        o.level = 0.95;
    if (!o.min_band)
        o.min_band = 4;
    if (!(o.flat_b > 0.0))
        o.flat_b = 0.3;
    if (!o.max_iter)
        o.max_iter = 50;
    return o;
}

static int
valid_bin(double rho, double y, double c)
{
    return rho > 0.0 && isfinite(rho) && y > TINY && isfinite(y) && c > 0.0;
}

/* Weighted mean of y over valid bins with rho >= lo, or (none) over the top
 * quarter of the valid bins. */
static double
high_level(const double *rho, const double *y, const double *c, size_t nb, double lo)
{
    double s = 0.0, w = 0.0;
    size_t i, nvalid = 0, seen = 0;
    for (i = 0; i < nb; i++)
        if (rho[i] >= lo && valid_bin(rho[i], y[i], c[i])) {
            s += c[i] * y[i];
            w += c[i];
        }
    if (w > 0.0)
        return s / w;
    for (i = 0; i < nb; i++)
        if (valid_bin(rho[i], y[i], c[i]))
            nvalid++;
    for (i = 0; i < nb; i++)
        if (valid_bin(rho[i], y[i], c[i])) {
            if (4 * seen >= 3 * nvalid) {
                s += c[i] * y[i];
                w += c[i];
            }
            seen++;
        }
    return w > 0.0 ? s / w : NAN;
}

/* Fit b, log A on the valid bins with rho <= hi (at least min_band of the
 * first valid bins).  Returns the bins used, 0 on failure. */
static size_t
band_fit(const double *rho, const double *y, const double *c, size_t nb, double hi,
         size_t min_band, double level, aniso_slope *sl, size_t *last)
{
    double *bx = malloc(sizeof(double) * nb), *by = malloc(sizeof(double) * nb);
    double *bw = malloc(sizeof(double) * nb);
    size_t i, m = 0;
    if (!bx || !by || !bw) {
        free(bx); free(by); free(bw);
        return 0;
    }
    *last = 0;
    for (i = 0; i < nb; i++) {
        if (!valid_bin(rho[i], y[i], c[i]))
            continue;
        if (rho[i] > hi && m >= min_band)
            break;
        bx[m] = rho[i];
        by[m] = y[i];
        bw[m] = c[i];
        m++;
        *last = i;
    }
    if (m < 2 || loglog(bx, by, bw, m, level, 0, sl) != ANISO_SUCCESS) {
        aniso_error_clear();
        m = 0;
    }
    free(bx); free(by); free(bw);
    return m;
}

/* The radius where the profile first reaches gamma / 2, interpolated in
 * log-log between the bins either side; NAN when the first valid bin is
 * already there (the rise is not resolved at this N) or it is never
 * reached.  Under P_N(rho) = g(rho / rho_k(N)) it scales exactly as rho_k,
 * with no model of the rise's shape: the knee fit's band, forced to
 * min_band bins at small N, reaches past rho_k and biases rho_k up there. */
static double
half_level(const double *rho, const double *y, const double *c, size_t nb, double gamma)
{
    size_t i, prev = (size_t) -1, m = 0;
    double h = 0.5 * gamma, cross = NAN, sw = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
    if (!(gamma > 0.0) || !isfinite(gamma))
        return NAN;
    for (i = 0; i < nb; i++) {
        if (!valid_bin(rho[i], y[i], c[i]))
            continue;
        if (y[i] >= h) {
            double t;
            if (prev == (size_t) -1)
                return NAN;
            t = (log(h) - log(y[prev])) / (log(y[i]) - log(y[prev]));
            cross = exp(log(rho[prev]) + t * (log(rho[i]) - log(rho[prev])));
            break;
        }
        prev = i;
    }
    if (!isfinite(cross))
        return NAN;
    /* The first crossing of one noisy bin comes early where many bins sit
     * near the level (a line profile at large N): where the rise holds
     * several bins between 0.3 and 0.7 gamma (up to the first that reaches
     * 0.7), their count-weighted log-log line crosses gamma / 2 instead. */
    for (i = 0; i < nb; i++) {
        double lx, ly;
        if (!valid_bin(rho[i], y[i], c[i]))
            continue;
        if (y[i] >= 0.7 * gamma)
            break;
        if (y[i] < 0.3 * gamma)
            continue;
        lx = log(rho[i]);
        ly = log(y[i]);
        sw += c[i];
        sx += c[i] * lx;
        sy += c[i] * ly;
        sxx += c[i] * lx * lx;
        sxy += c[i] * lx * ly;
        m++;
    }
    if (m >= 3) {
        double den = sw * sxx - sx * sx, slope, icpt;
        if (den > 0.0) {
            slope = (sw * sxy - sx * sy) / den;
            icpt = (sy - slope * sx) / sw;
            if (slope > 0.0 && isfinite(slope))
                return exp((log(h) - icpt) / slope);
        }
    }
    return cross;
}


/* ---- low-frequency floor (fit.h; doc/theory.md "A low-frequency floor") ---- */

static void
floor_clear(aniso_profile_fit *out)
{
    out->floor = 0;
    out->floor_bins = 0;
    out->floor_level = out->floor_rho = out->floor_b = NAN;
    out->floor_gamma = out->floor_knee = NAN;
    out->floor_level_ci[0] = out->floor_level_ci[1] = NAN;
    out->floor_rho_ci[0] = out->floor_rho_ci[1] = NAN;
    out->floor_b_ci[0] = out->floor_b_ci[1] = NAN;
}

/* Whether the bins v[0..m-1] lie on a level: their count-weighted
 * log-log slope is below flat_b, or its residual interval holds 0 while
 * the slope stays below 1 (a few noisy bins of a level scatter more than
 * flat_b; a rho^2 rise is steep and regular, and its interval excludes 0). */
static int
on_level(const double *rho, const double *y, const double *c, const size_t *v, size_t m,
         double flat_b, double level)
{
    double bx[64], by[64], bw[64];
    aniso_slope sl;
    size_t i;
    if (m < 3)
        return 1; /* two noisy bins say nothing of a slope; the 2x rule guards */
    if (m > 64)
        m = 64; /* the first 64 bins decide: a floor is at the lowest frequencies */
    for (i = 0; i < m; i++) {
        bx[i] = rho[v[i]];
        by[i] = y[v[i]];
        bw[i] = c[v[i]];
    }
    if (loglog(bx, by, bw, m, level, 0, &sl) != ANISO_SUCCESS) {
        aniso_error_clear();
        return 0;
    }
    if (fabs(sl.slope) < flat_b)
        return 1;
    return fabs(sl.slope) < 1.0 && sl.slope_ci[0] <= 0.0 && sl.slope_ci[1] >= 0.0;
}

/* The floor of the mean profile (rho, y, count) into out's floor fields. */
static void
detect_floor(const double *rho, const double *y, const double *c, size_t nb,
             const aniso_fit_options *o, aniso_profile_fit *out)
{
    size_t *v = malloc((nb ? nb : 1) * sizeof *v), nv = 0, i, nfl = 0, m;
    double gamma, s = 0.0, w = 0.0, level, hi, la = NAN, b = NAN;

    floor_clear(out);
    if (!v)
        return;
    for (i = 0; i < nb; i++)
        if (valid_bin(rho[i], y[i], c[i]))
            v[nv++] = i;
    if (nv < o->min_band + 2)
        goto done;
    for (i = nv / 2; i < nv; i++) {
        s += c[v[i]] * y[v[i]];
        w += c[v[i]];
    }
    gamma = s / w;
    /* Grow the band from the lowest bin while it stays on a level and no
     * bin has risen past twice the level so far. */
    s = w = 0.0;
    for (i = 0; i < nv / 2; i++) {
        if (i && y[v[i]] > 2.0 * s / w)
            break;
        if (!on_level(rho, y, c, v, i + 1, o->flat_b, o->level))
            break;
        s += c[v[i]] * y[v[i]];
        w += c[v[i]];
        nfl = i + 1;
    }
    if (nfl < o->min_band)
        goto done;
    level = s / w;
    /* Its upper bound: the bins' values scatter like exponentials (sd =
     * mean) over w independent lattice values, a conservative bound for
     * means over realisations. */
    hi = level * (1.0 + 1.96 / sqrt(w));
    if (!(hi < 0.5 * gamma))
        goto done;
    /* The rise above it: the bins from the floor's end up to the first that
     * reaches gamma / 2, which must exist. */
    for (m = nfl; m < nv && y[v[m]] < 0.5 * gamma; m++)
        ;
    if (m == nv)
        goto done;
    if (m + 1 - nfl >= 2) {
        double bx[64], by[64], bw[64];
        size_t k, nk = 0;
        aniso_slope sl;
        for (k = nfl; k <= m && nk < 64; k++, nk++) {
            bx[nk] = rho[v[k]];
            by[nk] = y[v[k]];
            bw[nk] = c[v[k]];
        }
        if (loglog(bx, by, bw, nk, o->level, 0, &sl) == ANISO_SUCCESS && sl.slope > 0.0) {
            b = sl.slope;
            la = sl.intercept;
        }
        aniso_error_clear();
    }
    out->floor = 1;
    out->floor_bins = nfl;
    out->floor_level = level;
    out->floor_gamma = gamma;
    if (isfinite(b)) {
        out->floor_b = b;
        out->floor_rho = exp((log(level) - la) / b);
        out->floor_knee = exp((log(gamma) - la) / b);
    } else {
        out->floor_rho = rho[v[nfl - 1]];
    }
done:
    free(v);
}

/* The floor level's interval: over realisations (each's level over the
 * floor band), or from the band's bins for one realisation. */
static void
floor_level_interval(const aniso_profile *p, double level, aniso_profile_fit *f)
{
    size_t nb = p->nbins, R = p->realizations, i, k, seen = 0, m = 0;
    double s = 0.0, s2 = 0.0, q, sd;
    int per_real = R >= 2 && p->each;
    size_t nobs = per_real ? R : f->floor_bins;
    if (!f->floor || nobs < 2)
        return;
    for (k = 0; k < (per_real ? R : 1); k++) {
        double ls = 0.0, lw = 0.0;
        seen = 0;
        for (i = 0; i < nb && seen < f->floor_bins; i++) {
            if (!valid_bin(p->rho[i], p->mean[i], p->count[i]))
                continue;
            seen++;
            if (per_real) {
                ls += p->count[i] * p->each[k * nb + i];
                lw += p->count[i];
            } else {
                s += p->mean[i];
                s2 += p->mean[i] * p->mean[i];
                m++;
            }
        }
        if (per_real && lw > 0.0) {
            double lk = ls / lw;
            s += lk;
            s2 += lk * lk;
            m++;
        }
    }
    if (m < 2)
        return;
    sd = sqrt(fmax(0.0, (s2 - s * s / (double) m) / (double) (m - 1)));
    q = gsl_cdf_tdist_Pinv(0.5 + 0.5 * level, (double) (m - 1));
    f->floor_level_ci[0] = fmax(0.0, f->floor_level - q * sd / sqrt((double) m));
    f->floor_level_ci[1] = f->floor_level + q * sd / sqrt((double) m);
}

static int
fit_monomial(const double *rho, const double *y, const double *count, size_t nb,
             const aniso_fit_options *opt, aniso_profile_fit *out);

int
aniso_fit_monomial(const double *rho, const double *y, const double *count, size_t nb,
                   const aniso_fit_options *opt, aniso_profile_fit *out)
{
    const aniso_fit_options o = resolve(opt);
    int st = fit_monomial(rho, y, count, nb, &o, out);
    if (!st)
        detect_floor(rho, y, count, nb, &o, out);
    else
        floor_clear(out);
    return st;
}

/* The monomial fit alone (aniso_fit_monomial without the floor). */
static int
fit_monomial(const double *rho, const double *y, const double *count, size_t nb,
             const aniso_fit_options *opt, aniso_profile_fit *out)
{
    const aniso_fit_options o = *opt;
    double gamma, rk, rho_min = INFINITY, rho_max = 0.0, lo_a = NAN;
    size_t i, nvalid = 0, seen, iter, band = 0, prev_last = (size_t) -1, prev_last2 = (size_t) -1;
    size_t last = 0;
    aniso_slope sl;

    memset(out, 0, sizeof *out);
    out->angle = NAN;
    out->b_k = out->A_k = out->gamma_k = out->rho_k = out->N_k = NAN;
    out->b_k_ci[0] = out->b_k_ci[1] = out->gamma_k_ci[0] = out->gamma_k_ci[1] = NAN;
    out->rho_k_ci[0] = out->rho_k_ci[1] = out->N_k_ci[0] = out->N_k_ci[1] = NAN;
    out->band_rho_max = NAN;
    out->rho_half = NAN;
    for (i = 0; i < nb; i++)
        if (valid_bin(rho[i], y[i], count[i])) {
            nvalid++;
            if (rho[i] < rho_min)
                rho_min = rho[i];
            if (rho[i] > rho_max)
                rho_max = rho[i];
        }
    if (nvalid < 3)
        return ANISO_SUCCESS; /* nothing to fit: converged = 0, values NAN */

    /* start: gamma over the upper half of the valid bins */
    {
        double s = 0.0, w = 0.0;
        seen = 0;
        for (i = 0; i < nb; i++)
            if (valid_bin(rho[i], y[i], count[i])) {
                if (2 * seen >= nvalid) {
                    s += count[i] * y[i];
                    w += count[i];
                }
                seen++;
            }
        gamma = s / w;
    }
    rk = rho_max;
    for (i = 0; i < nb; i++)
        if (valid_bin(rho[i], y[i], count[i]) && y[i] >= 0.5 * gamma) {
            rk = rho[i];
            break;
        }

    for (iter = 0; iter < o.max_iter; iter++) {
        double rnew;
        band = band_fit(rho, y, count, nb, rk / 4.0, o.min_band, o.level, &sl, &last);
        if (!band)
            return ANISO_SUCCESS;
        out->b_k = sl.slope;
        lo_a = sl.intercept;
        if (fabs(sl.slope) < o.flat_b) {
            out->flat = 1;
            break;
        }
        rnew = exp((log(gamma) - lo_a) / sl.slope);
        if (!isfinite(rnew))
            rnew = rho_max;
        if (rnew < rho_min)
            rnew = rho_min;
        if (rnew > 10.0 * rho_max)
            rnew = 10.0 * rho_max;
        if (last == prev_last && fabs(log(rnew / rk)) < 1e-9) {
            rk = rnew;
            out->converged = 1;
            break;
        }
        if (iter >= 2 && last == prev_last2 && last != prev_last) {
            /* a 2-cycle between two discrete bands: settle on the smaller */
            double hi = rho[last < prev_last ? last : prev_last];
            band = band_fit(rho, y, count, nb, hi, o.min_band, o.level, &sl, &last);
            if (!band)
                return ANISO_SUCCESS;
            out->b_k = sl.slope;
            lo_a = sl.intercept;
            if (fabs(sl.slope) < o.flat_b)
                out->flat = 1;
            else
                rk = exp((log(gamma) - lo_a) / sl.slope);
            out->converged = 1;
            break;
        }
        prev_last2 = prev_last;
        prev_last = last;
        rk = rnew;
        gamma = high_level(rho, y, count, nb, 2.0 * rk);
        if (!(gamma > 0.0))
            return ANISO_SUCCESS;
    }
    if (out->flat) {
        band = band_fit(rho, y, count, nb, rho_max / 4.0, o.min_band, o.level, &sl, &last);
        if (!band)
            return ANISO_SUCCESS;
        out->b_k = sl.slope;
        lo_a = sl.intercept;
        gamma = high_level(rho, y, count, nb, 0.0);
        out->converged = 1;
        out->rho_k = out->N_k = NAN;
    } else {
        /* gamma consistent with the final knee, then the knee from it */
        gamma = high_level(rho, y, count, nb, 2.0 * rk);
        out->rho_k = exp((log(gamma) - lo_a) / out->b_k);
        out->N_k = out->rho_k / ANISO_FIT_ALPHA;
    }
    out->gamma_k = gamma;
    out->A_k = exp(lo_a);
    out->band = band;
    out->band_rho_max = rho[last];
    out->rho_half = out->flat ? NAN : half_level(rho, y, count, nb, gamma);
    out->b_k_ci[0] = sl.slope_ci[0];
    out->b_k_ci[1] = sl.slope_ci[1];
    return ANISO_SUCCESS;
}

/* ---- bootstrap ------------------------------------------------------------- */

static int
cmp_double(const void *a, const void *b)
{
    double x = *(const double *) a, y = *(const double *) b;
    return (x > y) - (x < y);
}

/* Percentile interval of the finite values of v (n of them); NAN if fewer
 * than half are finite. */
static void
percentile(const double *v, size_t n, double level, double ci[2])
{
    double *s = malloc(sizeof(double) * (n ? n : 1));
    size_t m = 0, i;
    ci[0] = ci[1] = NAN;
    if (!s)
        return;
    for (i = 0; i < n; i++)
        if (isfinite(v[i]))
            s[m++] = v[i];
    if (m >= 2 && 2 * m >= n) {
        double a = 0.5 * (1.0 - level), pos;
        size_t lo;
        qsort(s, m, sizeof(double), cmp_double);
        pos = a * (double) (m - 1);
        lo = (size_t) floor(pos);
        ci[0] = s[lo] + (pos - lo) * (s[lo + 1 < m ? lo + 1 : lo] - s[lo]);
        pos = (1.0 - a) * (double) (m - 1);
        lo = (size_t) floor(pos);
        ci[1] = s[lo] + (pos - lo) * (s[lo + 1 < m ? lo + 1 : lo] - s[lo]);
    }
    free(s);
}

void
aniso_profile_fit_clear(aniso_profile_fit *f)
{
    if (!f)
        return;
    free(f->boot_rho);
    free(f->boot_b);
    free(f->boot_rho_half);
    free(f->boot_gamma);
    f->boot_rho = f->boot_b = f->boot_rho_half = f->boot_gamma = NULL;
    f->nboot = 0;
}

static double *
dup_replicates(const double *x, size_t n, int *failed)
{
    double *y;
    if (!x)
        return NULL;
    y = malloc((n ? n : 1) * sizeof *y);
    if (!y)
        *failed = 1;
    else if (n)
        memcpy(y, x, n * sizeof *y);
    return y;
}

int
aniso_profile_fit_copy(aniso_profile_fit *dst, const aniso_profile_fit *src)
{
    int failed = 0;
    *dst = *src;
    dst->boot_rho = dup_replicates(src->boot_rho, src->nboot, &failed);
    dst->boot_b = dup_replicates(src->boot_b, src->nboot, &failed);
    dst->boot_rho_half = dup_replicates(src->boot_rho_half, src->nboot, &failed);
    dst->boot_gamma = dup_replicates(src->boot_gamma, src->nboot, &failed);
    if (failed) {
        aniso_profile_fit_clear(dst);
        return aniso_error(ANISO_ENOMEM, "fit: out of memory for %zu replicates", src->nboot);
    }
    return ANISO_SUCCESS;
}

/* Whether every realisation's bin means are the same (to 1e-9 relative):
 * then the sets hold one spectrum R times (a sampler whose only
 * randomisation is a toroidal shift, which leaves |S(k)|^2 unchanged) and
 * resampling them gives intervals of zero width, so the fit is treated as
 * a deterministic sampler's.  Decided from the data, not the sampler. */
static int
realizations_identical(const aniso_profile *p)
{
    size_t k, b, nb = p->nbins;
    if (!p->each || p->realizations < 2)
        return 0;
    for (k = 1; k < p->realizations; k++)
        for (b = 0; b < nb; b++) {
            double a = p->each[b], x = p->each[k * nb + b];
            if (isfinite(a) != isfinite(x)
                || (isfinite(a) && fabs(x - a) > 1e-9 * fmax(1.0, fabs(a))))
                return 0;
        }
    return 1;
}

int
aniso_fit_profile(const aniso_profile *p, const aniso_fit_options *opt, aniso_profile_fit *out)
{
    const aniso_fit_options o = resolve(opt);
    const size_t nb = p ? p->nbins : 0, R = p ? p->realizations : 0;
    double *boot_g = NULL, *boot_frho = NULL, *boot_fb = NULL;
    int st, failed = 0;
    size_t B, i;

    if (!p || !out)
        return aniso_error(ANISO_EINVAL, "fit: missing argument");
    st = aniso_fit_monomial(p->rho, p->mean, p->count, nb, &o, out);
    out->angle = p->angle;
    if (st)
        return st;
    floor_level_interval(p, o.level, out);
    if (o.deterministic || o.no_bootstrap || R < 2 || realizations_identical(p)) {
        /* b_k's interval from the band residuals (set by the fit); gamma's
         * from the spread of the high bins */
        double s = 0.0, s2 = 0.0, w = 0.0;
        size_t m = 0;
        out->intervals = ANISO_FIT_CI_RESIDUALS;
        if (isfinite(out->gamma_k)) {
            double lo = out->flat || !isfinite(out->rho_k) ? 0.0 : 2.0 * out->rho_k;
            for (i = 0; i < nb; i++)
                if (p->rho[i] >= lo && valid_bin(p->rho[i], p->mean[i], p->count[i])) {
                    s += p->mean[i];
                    s2 += p->mean[i] * p->mean[i];
                    w += 1.0;
                    m++;
                }
            if (m > 2) {
                double mean = s / w, sd = sqrt(fmax(0.0, (s2 - w * mean * mean) / (w - 1.0)));
                double q = gsl_cdf_tdist_Pinv(0.5 + 0.5 * o.level, (double) (m - 1));
                out->gamma_k_ci[0] = out->gamma_k - q * sd / sqrt(w);
                out->gamma_k_ci[1] = out->gamma_k + q * sd / sqrt(w);
            }
        }
        return ANISO_SUCCESS;
    }

    B = o.bootstrap;
    out->boot_rho = malloc(sizeof(double) * B);
    out->boot_b = malloc(sizeof(double) * B);
    out->boot_rho_half = malloc(sizeof(double) * B);
    boot_g = malloc(sizeof(double) * B);
    boot_frho = malloc(sizeof(double) * B);
    boot_fb = malloc(sizeof(double) * B);
    if (!out->boot_rho || !out->boot_b || !out->boot_rho_half || !boot_g || !boot_frho
        || !boot_fb) {
        free(boot_g);
        free(boot_frho);
        free(boot_fb);
        aniso_profile_fit_clear(out);
        return aniso_error(ANISO_ENOMEM, "fit: out of memory for %zu replicates", B);
    }
    out->nboot = B;
    aniso_init(); /* this thread's OpenMP count clamped (error.h) */
#pragma omp parallel reduction(| : failed)
    {
        double *ym = malloc(sizeof(double) * (nb ? nb : 1));
        gsl_rng *r = aniso_rng_alloc(o.seed, 0);
        long rep;
#pragma omp for schedule(static)
        for (rep = 0; rep < (long) B; rep++) {
            aniso_profile_fit f;
            size_t k, b;
            if (!ym || !r) {
                failed = 1;
                continue;
            }
            aniso_rng_reseed(r, o.seed, (uint64_t) rep);
            memset(ym, 0, sizeof(double) * nb);
            for (k = 0; k < R; k++) {
                size_t pick = (size_t) gsl_rng_uniform_int(r, R);
                const double *row = p->each + pick * nb;
                for (b = 0; b < nb; b++)
                    ym[b] += row[b];
            }
            for (b = 0; b < nb; b++)
                ym[b] /= (double) R;
            aniso_fit_monomial(p->rho, ym, p->count, nb, &o, &f);
            out->boot_rho[rep] = f.flat ? NAN : f.rho_k;
            out->boot_b[rep] = f.b_k;
            out->boot_rho_half[rep] = f.rho_half;
            boot_g[rep] = f.gamma_k;
            boot_frho[rep] = f.floor ? f.floor_rho : NAN;
            boot_fb[rep] = f.floor ? f.floor_b : NAN;
        }
        free(ym);
        if (r)
            gsl_rng_free(r);
    }
    if (failed) {
        free(boot_g);
        free(boot_frho);
        free(boot_fb);
        aniso_profile_fit_clear(out);
        return aniso_error(ANISO_ENOMEM, "fit: out of memory in the bootstrap");
    }
    if (out->floor) {
        /* NAN (the percentile's rule) unless at least half the replicates
         * found the floor too */
        percentile(boot_frho, B, o.level, out->floor_rho_ci);
        percentile(boot_fb, B, o.level, out->floor_b_ci);
    }
    free(boot_frho);
    free(boot_fb);
    /* Kept (not a copy): gamma_k's growth over a sweep needs replicates. */
    out->boot_gamma = boot_g;
    out->intervals = ANISO_FIT_CI_BOOTSTRAP;
    percentile(out->boot_b, B, o.level, out->b_k_ci);
    percentile(boot_g, B, o.level, out->gamma_k_ci);
    if (!out->flat) {
        percentile(out->boot_rho, B, o.level, out->rho_k_ci);
        out->N_k_ci[0] = out->rho_k_ci[0] / ANISO_FIT_ALPHA;
        out->N_k_ci[1] = out->rho_k_ci[1] / ANISO_FIT_ALPHA;
    }
    return ANISO_SUCCESS;
}

/* ---- growth ------------------------------------------------------------------ */

/* rho_k (half = 0), rho_half (1) or gamma_k (2) of a fit, and of its
 * replicate k. */
static double
scale_of(const aniso_profile_fit *f, int half)
{
    return half == 2 ? f->gamma_k : half ? f->rho_half : f->rho_k;
}

static double
scale_rep(const aniso_profile_fit *f, int half, size_t k)
{
    return half == 2 ? f->boot_gamma[k] : half ? f->boot_rho_half[k] : f->boot_rho[k];
}

static int
defined_at(const aniso_profile_fit *f, int half, double n)
{
    double v = scale_of(f, half);
    return v > 0.0 && isfinite(v) && n > 0.0;
}

static int
growth_on(const double *nvals, const aniso_profile_fit *fits, size_t count, double level,
          int half, aniso_growth *out)
{
    double *x = NULL, *y = NULL, *w = NULL, *slopes = NULL;
    size_t i, m = 0, B = 0;
    int boot = 1, st = ANISO_SUCCESS;

    if (!nvals || !fits || !out)
        return aniso_error(ANISO_EINVAL, "fit: missing argument");
    memset(out, 0, sizeof *out);
    out->c_k = out->c_k_ci[0] = out->c_k_ci[1] = NAN;
    if (!(level > 0.0 && level < 1.0))
        level = 0.95;
    x = malloc(sizeof(double) * (count ? count : 1));
    y = malloc(sizeof(double) * (count ? count : 1));
    w = malloc(sizeof(double) * (count ? count : 1));
    if (!x || !y || !w) {
        st = aniso_error(ANISO_ENOMEM, "fit: out of memory");
        goto done;
    }
    for (i = 0; i < count; i++) {
        if (!defined_at(&fits[i], half, nvals[i]))
            continue;
        if (fits[i].nboot < 2 || (B && fits[i].nboot != B) || (half == 1 && !fits[i].boot_rho_half)
            || (half == 2 && !fits[i].boot_gamma))
            boot = 0;
        else
            B = fits[i].nboot;
        m++;
    }
    out->npoints = m;
    if (m < 2) {
        st = aniso_error(ANISO_EINVAL,
                         "fit: c_k needs a defined rho_k at 2 or more N, %zu given", m);
        goto done;
    }
    m = 0;
    for (i = 0; i < count; i++) {
        if (!defined_at(&fits[i], half, nvals[i]))
            continue;
        x[m] = nvals[i];
        y[m] = scale_of(&fits[i], half);
        w[m] = 1.0;
        if (boot) {
            /* weight 1 / var(log rho_k) from the replicates */
            double s = 0.0, s2 = 0.0;
            size_t k, f = 0;
            for (k = 0; k < B; k++) {
                double v = scale_rep(&fits[i], half, k);
                if (v > 0.0 && isfinite(v)) {
                    double l = log(v);
                    s += l;
                    s2 += l * l;
                    f++;
                }
            }
            if (f > 2) {
                double var = (s2 - s * s / (double) f) / (double) (f - 1);
                w[m] = var > 0.0 ? 1.0 / var : 1.0;
            }
        }
        m++;
    }
    if (boot) {
        if ((st = loglog(x, y, w, m, level, 1, &out->fit)))
            goto done;
        out->c_k = out->fit.slope;
        slopes = malloc(sizeof(double) * B);
        if (!slopes) {
            st = aniso_error(ANISO_ENOMEM, "fit: out of memory");
            goto done;
        }
        {
            double *yb = malloc(sizeof(double) * m);
            size_t k;
            if (!yb) {
                st = aniso_error(ANISO_ENOMEM, "fit: out of memory");
                goto done;
            }
            for (k = 0; k < B; k++) {
                size_t j = 0, ok = 1;
                aniso_slope sl;
                for (i = 0; i < count; i++) {
                    if (!defined_at(&fits[i], half, nvals[i]))
                        continue;
                    yb[j] = scale_rep(&fits[i], half, k);
                    if (!(yb[j] > 0.0) || !isfinite(yb[j]))
                        ok = 0;
                    j++;
                }
                slopes[k] = NAN;
                if (ok && loglog(x, yb, w, m, level, 1, &sl) == ANISO_SUCCESS)
                    slopes[k] = sl.slope;
                aniso_error_clear();
            }
            free(yb);
        }
        percentile(slopes, B, level, out->c_k_ci);
        out->intervals = ANISO_FIT_CI_BOOTSTRAP;
    } else {
        if ((st = loglog(x, y, NULL, m, level, 0, &out->fit)))
            goto done;
        out->c_k = out->fit.slope;
        out->c_k_ci[0] = out->fit.slope_ci[0];
        out->c_k_ci[1] = out->fit.slope_ci[1];
        out->intervals = ANISO_FIT_CI_RESIDUALS;
    }
done:
    free(x);
    free(y);
    free(w);
    free(slopes);
    return st;
}

int
aniso_fit_growth(const double *nvals, const aniso_profile_fit *fits, size_t count,
                 double level, aniso_growth *out)
{
    size_t i, resolved = 0;
    double nmin = INFINITY;
    int st;
    if (!nvals || !fits || !out)
        return aniso_error(ANISO_EINVAL, "fit: missing argument");
    for (i = 0; i < count; i++)
        if (defined_at(&fits[i], 1, nvals[i])) {
            resolved++;
            if (nvals[i] < nmin)
                nmin = nvals[i];
        }
    /* The half-level radius where at least two N resolve it: unbiased
     * under pure scaling, where the knee fit is biased low on a sweep that
     * starts at small N (jitter from N = 16 gave c = 1/3 for 1/2). */
    if (resolved >= 2) {
        st = growth_on(nvals, fits, count, level, 1, out);
        if (st == ANISO_SUCCESS) {
            out->scale = ANISO_GROWTH_HALF_LEVEL;
            out->excluded = count - out->npoints;
            out->n_min_used = nmin;
            return st;
        }
        aniso_error_clear();
    }
    st = growth_on(nvals, fits, count, level, 0, out);
    out->scale = ANISO_GROWTH_KNEE;
    out->excluded = count - out->npoints;
    out->n_min_used = NAN;
    for (i = 0; i < count; i++)
        if (defined_at(&fits[i], 0, nvals[i]) && !(nvals[i] >= out->n_min_used))
            out->n_min_used = nvals[i];
    return st;
}

/* ---- hairlines ------------------------------------------------------------------ */

static double
median_of(double *v, size_t n)
{
    if (!n)
        return NAN;
    qsort(v, n, sizeof(double), cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int
aniso_fit_outliers(const aniso_profile_fit *fits, size_t count, int *flags)
{
    return aniso_fit_outliers_fw(fits, count, 0.95, 0.05, flags);
}

/* An interval [lo, hi] around x at level `level`, widened (normal
 * approximation, each side separately) to level 1 - alpha / m. */
static void
widen(double x, double lo, double hi, double level, double alpha, size_t m, double *wlo,
      double *whi)
{
    double z0 = gsl_cdf_ugaussian_Pinv(0.5 + 0.5 * level);
    double z1 = gsl_cdf_ugaussian_Pinv(1.0 - 0.5 * alpha / (double) m), f = z1 / z0;
    if (!(f > 1.0))
        f = 1.0;
    *wlo = x - f * (x - lo);
    *whi = x + f * (hi - x);
}

int
aniso_fit_outliers_fw(const aniso_profile_fit *fits, size_t count, double level, double alpha,
                      int *flags)
{
    double *v, mn, mb;
    size_t i, m, tested = 0;
    if (!fits || !flags)
        return aniso_error(ANISO_EINVAL, "fit: missing argument");
    if (!(level > 0.0 && level < 1.0) || !(alpha > 0.0 && alpha < 1.0))
        return aniso_error(ANISO_EINVAL, "fit: level and alpha must be in (0, 1)");
    for (i = 0; i < count; i++)
        flags[i] = 0;
    if (count < 5) /* too few directions for a median to mean "typical" */
        return ANISO_SUCCESS;
    v = malloc(sizeof(double) * count);
    if (!v)
        return aniso_error(ANISO_ENOMEM, "fit: out of memory");
    for (i = m = 0; i < count; i++)
        if (fits[i].N_k > 0.0 && isfinite(fits[i].N_k))
            v[m++] = fits[i].N_k;
    mn = median_of(v, m);
    tested += m;
    for (i = m = 0; i < count; i++)
        if (isfinite(fits[i].b_k))
            v[m++] = fits[i].b_k;
    mb = median_of(v, m);
    tested += m;
    free(v);
    if (!tested)
        return ANISO_SUCCESS;
    /* Two tests per direction (N_k, b_k), `tested` in all: Bonferroni, so
     * an isotropic sampler gets no flag at all with probability >= 1 -
     * alpha (the 36-angle scan of a jitter flagged 3 of 10 seeds with each
     * interval at its own 95 %). */
    for (i = 0; i < count; i++) {
        const aniso_profile_fit *f = fits + i;
        double lo, hi;
        flags[i] = 0;
        if (isfinite(mn) && f->N_k > 0.0 && isfinite(f->N_k)) {
            lo = isfinite(f->N_k_ci[0]) ? f->N_k_ci[0] : f->N_k;
            hi = isfinite(f->N_k_ci[1]) ? f->N_k_ci[1] : f->N_k;
            /* on the log scale, where the bootstrap spread is symmetric */
            if (lo > 0.0 && hi > 0.0) {
                widen(log(f->N_k), log(lo), log(hi), level, alpha, tested, &lo, &hi);
                lo = exp(lo);
                hi = exp(hi);
            }
            if (lo > 2.0 * mn || hi < 0.5 * mn)
                flags[i] |= ANISO_FIT_STANDS_N;
        }
        if (isfinite(mb) && isfinite(f->b_k)) {
            lo = isfinite(f->b_k_ci[0]) ? f->b_k_ci[0] : f->b_k;
            hi = isfinite(f->b_k_ci[1]) ? f->b_k_ci[1] : f->b_k;
            widen(f->b_k, lo, hi, level, alpha, tested, &lo, &hi);
            if (lo > mb + 0.5 || hi < mb - 0.5)
                flags[i] |= ANISO_FIT_STANDS_B;
        }
    }
    return ANISO_SUCCESS;
}

int
aniso_fit_gamma_growth(const double *nvals, const aniso_profile_fit *fits, size_t count,
                       double level, aniso_growth *out)
{
    size_t i;
    int st;
    if (!nvals || !fits || !out)
        return aniso_error(ANISO_EINVAL, "fit: missing argument");
    st = growth_on(nvals, fits, count, level, 2, out);
    out->scale = ANISO_GROWTH_LEVEL;
    out->excluded = count - out->npoints;
    out->n_min_used = NAN;
    for (i = 0; i < count; i++)
        if (defined_at(&fits[i], 2, nvals[i]) && !(nvals[i] >= out->n_min_used))
            out->n_min_used = nvals[i];
    return st;
}
