/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* verify.c: claims, predictions and verdicts for a sampler (see verify.h). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_cdf.h>

#include "../core/error.h"
#include "../core/sched.h"
#include "../spectrum/fit.h"
#include "integrand.h"
#include "../theory/model.h"
#include "../spectrum/profile.h"
#include "../spectrum/sweep.h"
#include "../theory/rate.h"
#include "verify.h"
#include "modelcheck.h"   /* issue 11 (model) */

const char *
aniso_verify_verdict_name(aniso_verdict v)
{
    switch (v) {
    case ANISO_VERDICT_PASS: return "PASS";
    case ANISO_VERDICT_FAIL: return "FAIL";
    case ANISO_VERDICT_THEORY: return "THEORY";
    case ANISO_VERDICT_NOMODEL: return "NOMODEL";
    case ANISO_VERDICT_PREASYMPTOTIC: return "PREASYMPTOTIC";
    default: return "INCONCLUSIVE";
    }
}

void
aniso_verify_options_default(aniso_verify_options *o)
{
    memset(o, 0, sizeof *o);
    o->n_min = 16;
    o->n_max = 4096;
    o->n_ratio = 2.0;
    o->realizations = 256;
    o->profile_n_min = 256;
    o->profile_n_max = 16384;
    o->profile_ratio = 4.0;
    o->profile_realizations = 32;
    o->predict_max_n = 1024;
    o->seed = 1;
    o->tolerance = 0.1;
    o->max_halfwidth = 0.1;
    o->alpha = 0.05;
    o->confidence = 0.95;
    o->shear = 2.0;
    o->theory_claims = 1;
}

void
aniso_verify_options_sizes(aniso_verify_options *o, aniso_sizes s)
{
    aniso_verify_options d;
    aniso_verify_options_default(&d);
    o->n_min = d.n_min;
    o->n_max = d.n_max;
    o->n_max_4d = 0;
    o->n_ratio = d.n_ratio;
    o->realizations = d.realizations;
    o->profile_n_min = d.profile_n_min;
    o->profile_n_max = d.profile_n_max;
    o->profile_ratio = d.profile_ratio;
    o->profile_realizations = d.profile_realizations;
    o->predict_max_n = d.predict_max_n;
    if (s == ANISO_SIZES_QUICK) {
        o->n_max = 1024;
        o->realizations = 64;
        o->profile_n_max = 4096;
        o->profile_realizations = 8;
        o->predict_max_n = 256;
    } else if (s == ANISO_SIZES_PAPER) {
        o->n_max = (size_t) 1 << 20;
        o->n_max_4d = (size_t) 1 << 16;
        o->realizations = 1024;
        o->profile_n_max = 65536;
        o->profile_realizations = 64;
        o->predict_max_n = 4096;
    }
}

/* ---- verdict logic ------------------------------------------------------- */

double
aniso_verify_p_value(double expected, double slope, const double ci[2], double tolerance,
                     double confidence, int upper_bound)
{
    double z = gsl_cdf_ugaussian_Pinv(0.5 + confidence / 2.0);
    double se = (ci[1] - ci[0]) / (2.0 * z);
    double d = slope - expected, p;
    if (!isfinite(se) || se <= 0.0 || !isfinite(slope) || !isfinite(expected))
        return 1.0;
    /* A bound N^-p is contradicted only by a shallower slope (one-sided):
     * the null is "true slope <= -p + m", least favourable at its edge. */
    if (upper_bound)
        return gsl_cdf_ugaussian_Q((d - tolerance) / se);
    /* The null "|true slope + p| <= m": the supremum over it of
     * P(|estimate + p| >= |d|) is attained at the edge nearest d, where it
     * is Q((|d| - m)/se) + Q((|d| + m)/se). */
    p = gsl_cdf_ugaussian_Q((fabs(d) - tolerance) / se)
        + gsl_cdf_ugaussian_Q((fabs(d) + tolerance) / se);
    return p > 1.0 ? 1.0 : p;
}

int
aniso_verify_holm_reject(const double *p, size_t m, double alpha, int *rejected,
                         double *adjusted)
{
    size_t *order, i, j;
    double running = 0.0;
    int stop = 0;

    if (m == 0)
        return ANISO_SUCCESS;
    order = malloc(m * sizeof *order);
    if (!order)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < m; i++)
        order[i] = i;
    for (i = 0; i < m; i++)
        if (!(p[i] >= 0.0 && p[i] <= 1.0)) {
            free(order);
            return aniso_error(ANISO_EINVAL, "Holm: p-value %zu is %g, not in [0,1]", i, p[i]);
        }
    /* Insertion sort by p (m is small), stable so ties keep their order. */
    for (i = 1; i < m; i++) {
        size_t k = order[i];
        for (j = i; j > 0 && p[order[j - 1]] > p[k]; j--)
            order[j] = order[j - 1];
        order[j] = k;
    }
    for (i = 0; i < m; i++) {
        size_t k = order[i];
        double adj = (double) (m - i) * p[k];
        if (adj > 1.0)
            adj = 1.0;
        if (adj < running)
            adj = running; /* adjusted p-values are monotone */
        running = adj;
        if (adjusted)
            adjusted[k] = adj;
        if (!stop && p[k] <= alpha / (double) (m - i))
            rejected[k] = 1;
        else {
            rejected[k] = 0;
            stop = 1;
        }
    }
    free(order);
    return ANISO_SUCCESS;
}

aniso_verdict
aniso_verify_decide(double expected, double slope, const double ci[2], double slope_upper,
                    double tolerance, double max_halfwidth, int rejected, int upper_bound,
                    char *reason, size_t reason_size)
{
    double half = (ci[1] - ci[0]) / 2.0;
    double lo = expected - tolerance, hi = expected + tolerance;
    int inside, transient;
    char tail[160] = "";

    if (!isfinite(expected)) {
        snprintf(reason, reason_size, "no symbolic prediction (the monomial law does not apply)");
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    if (!isfinite(slope) || !isfinite(half)) {
        snprintf(reason, reason_size, "no slope could be fitted (too few N with a positive variance)");
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    /* A sweep still in its transient has no single slope: the upper half
     * of the sweep differs from the whole, in either direction. */
    transient = isfinite(slope_upper) && fabs(slope_upper - slope) > tolerance + half;
    if (transient)
        snprintf(tail, sizeof tail, "; the upper half of the sweep gives %.3f (whole %.3f): not "
                 "yet asymptotic", slope_upper, slope);
    /* A significant rejection is never hidden, not even by the transient
     * rule: it only withholds a PASS. */
    if (rejected) {
        if (upper_bound)
            snprintf(reason, reason_size, "FAIL rule: rejected by Holm-Bonferroni over all claims "
                     "of the run (null: true slope <= %.3f + %.2g); slope %.3f [%.3f, %.3f]%s",
                     expected, tolerance, slope, ci[0], ci[1], tail);
        else
            snprintf(reason, reason_size, "FAIL rule: rejected by Holm-Bonferroni over all claims "
                     "of the run (null: true slope within %.2g of %.3f); slope %.3f [%.3f, %.3f]%s",
                     tolerance, expected, slope, ci[0], ci[1], tail);
        return ANISO_VERDICT_FAIL;
    }
    inside = upper_bound ? ci[1] <= hi : (ci[0] >= lo && ci[1] <= hi);
    if (inside && half > max_halfwidth) {
        snprintf(reason, reason_size, "the interval [%.3f, %.3f] meets the PASS rule but its "
                 "half-width %.3f exceeds %.3f: more realisations or a longer sweep needed",
                 ci[0], ci[1], half, max_halfwidth);
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    if (inside && transient) {
        snprintf(reason, reason_size, "the interval [%.3f, %.3f] meets the PASS rule, but the "
                 "upper half of the sweep gives %.3f (whole %.3f): not yet asymptotic, no PASS",
                 ci[0], ci[1], slope_upper, slope);
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    if (inside) {
        if (upper_bound)
            snprintf(reason, reason_size, "PASS rule (bound): interval [%.3f, %.3f] ends at or "
                     "below %.3f + %.2g = %.3f", ci[0], ci[1], expected, tolerance, hi);
        else
            snprintf(reason, reason_size, "PASS rule (equivalence, TOST): interval [%.3f, %.3f] "
                     "lies within %.3f +- %.2g = [%.3f, %.3f]", ci[0], ci[1], expected,
                     tolerance, lo, hi);
        return ANISO_VERDICT_PASS;
    }
    if (upper_bound)
        snprintf(reason, reason_size, "interval [%.3f, %.3f] reaches above %.3f (PASS needs its "
                 "upper end <= %.3f + %.2g), but the bound is not rejected after Holm: more "
                 "realisations or a longer sweep needed%s", ci[0], ci[1], hi, expected,
                 tolerance, tail);
    else
        snprintf(reason, reason_size, "interval [%.3f, %.3f] is not within %.3f +- %.2g (PASS "
                 "needs the whole interval inside), and the claim is not rejected after Holm: "
                 "more realisations or a longer sweep needed%s", ci[0], ci[1], expected,
                 tolerance, tail);
    return ANISO_VERDICT_INCONCLUSIVE;
}

/* ---- direction measurements -------------------------------------------- */

typedef struct {
    int lattice;
    long dir[8];
    size_t dir_len;
    double angle, half_angle;
} dirspec;

/* The symbolic rate wants the exact exponent when the data single it out,
 * and the fitted value when they do not: the unwidened interval decides
 * (an estimate near a candidate proves nothing if the interval also holds
 * its neighbour). */
double
aniso_verify_snap_b(double x, const double ci[2], int *snapped)
{
    double lo = ci[0], hi = ci[1], k;
    if (snapped)
        *snapped = 0;
    if (!isfinite(x))
        return NAN;
    if (!isfinite(lo) || !isfinite(hi) || lo > hi)
        return x < 0 ? NAN : x;
    k = ceil(lo < 0 ? 0 : lo);
    /* Integers >= 0 in [lo, hi]: exactly one, k, when k + 1 > hi. */
    if (k <= hi && k + 1.0 > hi) {
        if (snapped)
            *snapped = 1;
        return k;
    }
    /* b < 0 is unphysical: with an interval reaching 0 the boundary is the
     * honest value, without one there is no rate. */
    if (x < 0)
        return hi < 0 ? NAN : 0.0;
    return x;
}

static const double c_candidates[] = { 0.0, 0.25, 1.0 / 3.0, 0.5, 2.0 / 3.0, 0.75, 1.0 };

double
aniso_verify_snap_c(double x, const double ci[2], int *snapped)
{
    double lo = ci[0], hi = ci[1], pick = NAN;
    size_t i, inside = 0;
    if (snapped)
        *snapped = 0;
    if (!isfinite(x))
        return NAN;
    if (!isfinite(lo) || !isfinite(hi) || lo > hi)
        return x;
    for (i = 0; i < sizeof c_candidates / sizeof c_candidates[0]; i++)
        if (c_candidates[i] >= lo && c_candidates[i] <= hi) {
            pick = c_candidates[i];
            inside++;
        }
    if (inside == 1) {
        if (snapped)
            *snapped = 1;
        return pick;
    }
    /* An interval over three candidates cannot tell 1/4 from 1/2: any
     * rate built on it would be invented. */
    if (inside >= 3)
        return NAN;
    return x;
}

/* The most N in a profile sweep: a sweep asking for more is refused with
 * a message, never cut short. */
#define PROFILE_SWEEP_MAX 64

static void
direction_clear(aniso_verify_direction *d)
{
    size_t k;
    for (k = 0; k < d->nalloc; k++) {
        if (d->rho)
            free(d->rho[k]);
        if (d->mean)
            free(d->mean[k]);
        if (d->line)
            free(d->line[k]);
    }
    free(d->rho);
    free(d->mean);
    free(d->line);
    free(d->n);
    free(d->nbins);
    free(d->jmax);
    free(d->dir);
    d->rho = d->mean = d->line = NULL;
    d->n = d->nbins = d->jmax = NULL;
    d->dir = NULL;
    d->nalloc = d->nsweep = 0;
}

/* Room for a profile sweep of up to nsweep N (zeroed) and a line's
 * direction of dir_len entries. */
static int
direction_alloc(aniso_verify_direction *d, size_t nsweep, size_t dir_len)
{
    d->nalloc = nsweep;
    d->n = calloc(nsweep, sizeof *d->n);
    d->nbins = calloc(nsweep, sizeof *d->nbins);
    d->jmax = calloc(nsweep, sizeof *d->jmax);
    d->rho = calloc(nsweep, sizeof *d->rho);
    d->mean = calloc(nsweep, sizeof *d->mean);
    d->line = calloc(nsweep, sizeof *d->line);
    d->dir = dir_len ? calloc(dir_len, sizeof *d->dir) : NULL;
    if (!d->n || !d->nbins || !d->jmax || !d->rho || !d->mean || !d->line
        || (dir_len && !d->dir))
        return aniso_error(ANISO_ENOMEM, "out of memory");
    return ANISO_SUCCESS;
}

typedef struct {
    aniso_verify_direction *dirs;
    size_t ndirs, cap;
    dirspec *specs;
    int oom;        /* an add failed for memory: the claims' indices are void */
} dirset;

static int
same_spec(const dirspec *a, const dirspec *b)
{
    if (a->lattice != b->lattice)
        return 0;
    if (a->lattice)
        return a->dir_len == b->dir_len && !memcmp(a->dir, b->dir, a->dir_len * sizeof(long));
    return a->angle == b->angle && a->half_angle == b->half_angle;
}

/* Index of spec in the set, adding it (unmeasured) when new; -1 when out
 * of memory. */
static long
dirset_insert(dirset *ds, const dirspec *spec)
{
    size_t i;
    for (i = 0; i < ds->ndirs; i++)
        if (same_spec(&ds->specs[i], spec))
            return (long) i;
    if (ds->ndirs == ds->cap) {
        size_t nc = ds->cap ? 2 * ds->cap : 16;
        aniso_verify_direction *nd = realloc(ds->dirs, nc * sizeof *nd);
        dirspec *ns;
        if (!nd)
            return -1;
        ds->dirs = nd;
        ns = realloc(ds->specs, nc * sizeof *ns);
        if (!ns)
            return -1;
        ds->specs = ns;
        ds->cap = nc;
    }
    memset(&ds->dirs[ds->ndirs], 0, sizeof ds->dirs[0]);
    ds->specs[ds->ndirs] = *spec;
    {
        aniso_verify_direction *d = &ds->dirs[ds->ndirs];
        if (direction_alloc(d, PROFILE_SWEEP_MAX, spec->dir_len)) {
            direction_clear(d);
            return -1;
        }
        d->lattice = spec->lattice;
        d->dir_len = spec->dir_len;
        if (spec->dir_len)
            memcpy(d->dir, spec->dir, spec->dir_len * sizeof *d->dir);
        d->angle = spec->angle;
        d->half_angle = spec->half_angle;
        if (spec->lattice) {
            size_t j, len = 0;
            len += (size_t) snprintf(d->label, sizeof d->label, "(");
            for (j = 0; j < spec->dir_len && len < sizeof d->label; j++)
                len += (size_t) snprintf(d->label + len, sizeof d->label - len, "%s%ld",
                                         j ? "," : "", spec->dir[j]);
            if (len < sizeof d->label)
                snprintf(d->label + len, sizeof d->label - len, ") line");
        } else {
            snprintf(d->label, sizeof d->label, "%g deg cone +-%g", spec->angle,
                     spec->half_angle);
            /* It stands for a 45-degree sector and its antipode (P(-nu) =
             * P(nu)): four of them cover the circle. */
            d->measure = M_PI / 2.0;
        }
    }
    return (long) ds->ndirs++;
}

/* dirset_insert that remembers a failure, so that the claim builders can
 * store indices unchecked and build_specs refuses the whole set once. */
static long
dirset_add(dirset *ds, const dirspec *spec)
{
    long i = dirset_insert(ds, spec);
    if (i < 0)
        ds->oom = 1;
    return i;
}

static double *
dup_array(const double *x, size_t n)
{
    double *y = malloc((n ? n : 1) * sizeof *y);
    if (y && n)
        memcpy(y, x, n * sizeof *y);
    return y;
}

/* The N of the profile sweep into nv (room for PROFILE_SWEEP_MAX + 1, so
 * that a sweep too long is seen as such) and their count into *nsweep. */
static int
profile_sweep_n(aniso_sampler *s, const aniso_verify_options *o, const char *name, size_t *nv,
                size_t *nsweep)
{
    /* In 4-D the knees sit at N^(1/4): a line profile needs larger N before
     * its low band holds enough frequencies to fit (lines are cheap). */
    *nsweep = aniso_sampler_n_sweep(s, o->profile_n_min,
                                    aniso_sampler_dim(s) >= 4 ? 4 * o->profile_n_max
                                                              : o->profile_n_max,
                                    o->profile_ratio, nv, PROFILE_SWEEP_MAX + 1);
    if (*nsweep > PROFILE_SWEEP_MAX)
        return aniso_error(ANISO_EINVAL, "sampler '%s': the profile sweep %zu..%zu at ratio %g "
                           "has more than %d N; use a larger profile ratio", name,
                           o->profile_n_min, o->profile_n_max, o->profile_ratio,
                           PROFILE_SWEEP_MAX);
    if (*nsweep < 2)
        return aniso_error(ANISO_EINVAL, "sampler '%s' has fewer than 2 valid N in %zu..%zu "
                           "for the profile sweep", name, o->profile_n_min, o->profile_n_max);
    return ANISO_SUCCESS;
}

static void
profile_sweep_options(const aniso_verify_options *o, int det, const dirset *ds,
                      aniso_profile_sweep_options *so)
{
    size_t i;
    aniso_profile_sweep_options_default(so);
    so->fit.bootstrap = 100;
    so->fit.seed = o->seed;
    so->fit.deterministic = det;
    so->fit.level = o->confidence;
    so->seed = o->seed;
    /* The cones share one half-angle (the cone specs all carry the same). */
    for (i = 0; i < ds->ndirs; i++)
        if (!ds->specs[i].lattice)
            so->profile.half_angle = ds->specs[i].half_angle;
}

/* The directions keep their profiles at every N (the report plots them)
 * after the sweep is freed. */
static void
copy_profiles(const aniso_profile_sweep *sw, dirset *ds, size_t nsweep)
{
    size_t k, i;
    for (k = 0; k < nsweep; k++)
        for (i = 0; i < ds->ndirs; i++) {
            const aniso_profile *p = aniso_profile_sweep_profile(sw, i, k);
            aniso_verify_direction *d = &ds->dirs[i];
            d->nbins[k] = p->nbins;
            d->rho[k] = dup_array(p->rho, p->nbins);
            d->mean[k] = dup_array(p->mean, p->nbins);
            if (ds->specs[i].lattice) {
                d->jmax[k] = p->jmax;
                d->line[k] = dup_array(p->line, p->jmax + 1);
            }
        }
}

/* Whether d at sweep index kk looks like a lattice or a net: no fitted b,
 * or most of the lower quarter of its profile vanishing. */
static int
zero_region(const aniso_verify_direction *d, size_t kk)
{
    /* A lattice or a net has P = 0 (to rounding) below its first
     * peak: count the vanishing bins of the lower quarter. */
    size_t b, low = 0, zero = 0;
    double rmax = d->nbins[kk] ? d->rho[kk][d->nbins[kk] - 1] : 0.0;
    for (b = 0; b < d->nbins[kk]; b++)
        if (d->rho[kk][b] <= rmax / 4.0) {
            low++;
            zero += d->mean[kk][b] < 1e-9;
        }
    return !isfinite(d->b_k) || (low > 0 && 2 * zero > low);
}

/* d's growths over the sweep: gamma_k's (g_k) and the knee's (c_k, which
 * a flat profile does not have). */
static void
direction_growth(const aniso_profile_sweep *sw, size_t i, double confidence,
                 aniso_verify_direction *d)
{
    aniso_growth g;
    d->c_k = d->c_k_ci[0] = d->c_k_ci[1] = NAN;
    /* issue 11 (model): gamma_k and its growth over the sweep. */
    d->g_k = d->g_k_ci[0] = d->g_k_ci[1] = NAN;
    d->g_used = 0.0;
    if (aniso_profile_sweep_growth(sw, i, confidence, ANISO_GROWTH_LEVEL, &g) == 0) {
        d->g_k = g.c_k;
        d->g_k_ci[0] = g.c_k_ci[0];
        d->g_k_ci[1] = g.c_k_ci[1];
        d->g_used = aniso_modelcheck_snap_growth(d->g_k, d->g_k_ci);
    } else
        aniso_error_clear();
    if (!d->flat
        && aniso_profile_sweep_growth(sw, i, confidence, ANISO_GROWTH_KNEE, &g) == 0) {
        d->c_k = g.c_k;
        d->c_k_ci[0] = g.c_k_ci[0];
        d->c_k_ci[1] = g.c_k_ci[1];
    }
}

/* b_used and c_used, the exponents the rate takes, from the fitted b_k
 * and c_k and their intervals. */
static void
direction_snap(aniso_verify_direction *d)
{
    /* Flatness and the log regime are decided by b's interval: b is
     * 0 only when the interval holds 0 and no other integer. */
    double b = aniso_verify_snap_b(d->b_k, d->b_k_ci, &d->b_snapped);
    if (d->flat && !(d->b_snapped && b == 0.0) && isfinite(d->b_k_ci[0])
        && d->b_k_ci[0] > 0.0)
        d->flat = 0; /* the fit's point-estimate rule, overruled */
    if (d->b_snapped && b == 0.0)
        d->flat = 1;
    d->b_used = b;
    if (d->flat) {
        /* A flat profile has no knee to grow: the rate is N^-1 whatever c. */
        d->b_used = 0.0;
        d->c_used = 0.0;
        d->b_snapped = 1;
        d->c_snapped = 1;
    } else if (!isfinite(d->c_k)) {
        /* Not flat, but no knee was found to follow: no c, no rate. */
        d->c_used = NAN;
        d->c_undetermined = 1;
    } else {
        d->c_used = aniso_verify_snap_c(d->c_k, d->c_k_ci, &d->c_snapped);
        d->c_undetermined = !isfinite(d->c_used);
        if (d->c_used < 0.0) /* a knee that does not grow gives no gain */
            d->c_used = 0.0;
    }
}

/* Direction i's exponents: b_k and the knee from the fit at the sweep's
 * largest N, the growths over the whole sweep. */
static void
direction_fit(const aniso_profile_sweep *sw, size_t i, const size_t *nv, size_t nsweep,
              double confidence, aniso_verify_direction *d)
{
    const aniso_profile_fit *top = aniso_profile_sweep_fit(sw, i, nsweep - 1);
    size_t k;
    d->nsweep = nsweep;
    for (k = 0; k < nsweep; k++)
        d->n[k] = nv[k];
    d->b_k = top->b_k;
    d->b_k_ci[0] = top->b_k_ci[0];
    d->b_k_ci[1] = top->b_k_ci[1];
    d->rho_k = top->rho_k;
    d->N_k = top->N_k;
    d->flat = top->flat;
    d->zero_region = zero_region(d, nsweep - 1);
    d->gamma_k = top->gamma_k;
    direction_growth(sw, i, confidence, d);
    direction_snap(d);
}

/* The minimum over four noisy cone estimates of c_k is biased low (an
 * isotropic jitter would come out N^-4/3 whenever one cone lands near
 * 1/3).  When every cone's interval holds the pooled (inverse-variance
 * weighted) growth, the cones share one c: use it for all of them. */
static void
pool_cone_growth(dirset *ds, double confidence)
{
    double sw = 0.0, swc = 0.0, pooled, se, pci[2];
    size_t ncones = 0, agree = 0, i;
    const double z = gsl_cdf_ugaussian_Pinv(0.5 + confidence / 2.0);
    for (i = 0; i < ds->ndirs; i++) {
        const aniso_verify_direction *d = &ds->dirs[i];
        double sd = (d->c_k_ci[1] - d->c_k_ci[0]) / (2.0 * z);
        if (d->lattice || d->flat || !isfinite(d->c_k) || !(sd > 0))
            continue;
        sw += 1.0 / (sd * sd);
        swc += d->c_k / (sd * sd);
        ncones++;
    }
    if (ncones < 2)
        return;
    pooled = swc / sw;
    se = 1.0 / sqrt(sw);
    for (i = 0; i < ds->ndirs; i++) {
        const aniso_verify_direction *d = &ds->dirs[i];
        if (d->lattice || d->flat || !isfinite(d->c_k))
            continue;
        agree += pooled >= d->c_k_ci[0] && pooled <= d->c_k_ci[1];
    }
    if (agree != ncones)
        return;
    pci[0] = pooled - z * se;
    pci[1] = pooled + z * se;
    for (i = 0; i < ds->ndirs; i++) {
        aniso_verify_direction *d = &ds->dirs[i];
        if (d->lattice || d->flat || !isfinite(d->c_k))
            continue;
        d->c_used = aniso_verify_snap_c(pooled, pci, &d->c_snapped);
        d->c_undetermined = !isfinite(d->c_used);
        if (d->c_used < 0.0)
            d->c_used = 0.0;
    }
}

/* Measure every direction of ds: profiles at each N of the sweep, fits,
 * growth (the library's profile sweep, aniso_profile_sweep). */
static int
measure_directions(aniso_sampler *s, const aniso_verify_options *o, dirset *ds,
                   const char *name)
{
    size_t nv[PROFILE_SWEEP_MAX + 1], Rv[PROFILE_SWEEP_MAX + 1], nsweep, k, i;
    aniso_profile_sweep *sw = NULL;
    aniso_profile_sweep_options so;
    int st = ANISO_SUCCESS;
    int det = aniso_sampler_is_deterministic(s);
    size_t R = det ? 1 : o->profile_realizations;
    size_t Rmax = aniso_sampler_max_realizations(s);

    /* A user's point files have what they have. */
    if (Rmax && R > Rmax)
        R = Rmax;
    if ((st = profile_sweep_n(s, o, name, nv, &nsweep)))
        return st;
    profile_sweep_options(o, det, ds, &so);
    for (k = 0; k < nsweep; k++)
        Rv[k] = R;
    if (o->progress)
        o->progress(o->progress_ctx, name, "spectrum profiles", 0.0);
    st = aniso_profile_sweep_alloc(&so, aniso_sampler_dim(s), &sw);
    for (i = 0; i < ds->ndirs && !st; i++)
        st = ds->specs[i].lattice ? aniso_profile_sweep_add_line(sw, ds->specs[i].dir, NULL)
                                  : aniso_profile_sweep_add_cone(sw, ds->specs[i].angle, NULL);
    if (!st)
        st = aniso_profile_sweep_run(sw, s, nv, Rv, nsweep);
    if (!st)
        st = aniso_profile_sweep_check(sw);
    if (!st) {
        copy_profiles(sw, ds, nsweep);
        for (i = 0; i < ds->ndirs; i++)
            direction_fit(sw, i, nv, nsweep, o->confidence, &ds->dirs[i]);
        pool_cone_growth(ds, o->confidence);
    }
    aniso_profile_sweep_free(sw);
    return st;
}


/* ---- claims ---------------------------------------------------------------- */

/* What the model integral of a claim is (by construction, not by the
 * integrand's name). */
typedef enum { MODEL_NONE = 0, MODEL_DISK, MODEL_GAUSS2, MODEL_STEP_LINE } model_kind;

typedef struct {
    const char *key;            /* published key */
    const char *integrand;
    char label[96];
    aniso_rate_class cls;
    unsigned d_rate;            /* d passed to the rate */
    int line_claim;             /* the energy lies on one lattice line */
    size_t ndir;
    long dir_index[8];
    int sheared;
    double shear;
    aniso_integrand_params params;
    long step_dir[8];
    size_t step_len;
    int skip;                   /* issue 11 (model): no claim (e.g. a non-periodic light field) */
    /* A second part with its own class (the occluder pixel: the stripe's
     * edge is a step on one line, the texture behind it smooth); the claim's
     * rate is the slower of the two. */
    size_t ndir2;
    long dir_index2[8];
    aniso_rate_class cls2;
    unsigned d_rate2;
    model_kind model;
} claimspec;

static int
result_add_claim(aniso_verify_result *r, aniso_verify_claim **out)
{
    aniso_verify_claim *nc = realloc(r->claims, (r->nclaims + 1) * sizeof *nc);
    if (!nc)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    r->claims = nc;
    *out = &nc[r->nclaims++];
    memset(*out, 0, sizeof **out);
    (*out)->model_slope = NAN;
    (*out)->slope = (*out)->slope_upper = NAN;
    (*out)->slope_ci[0] = (*out)->slope_ci[1] = NAN;
    (*out)->p_value = (*out)->p_holm = 1.0;
    return ANISO_SUCCESS;
}

/* The variance the measured line spectrum implies for the step along that
 * line: (1/N) sum_{j odd} P(j) / (pi j)^2, plus the tail beyond jmax with
 * P bounded by N/(N-1) ~ 1 (sum_{j > J odd} 1/(pi j)^2 < 1/(2 pi^2 (J-1))). */
static double
step_line_variance(const double *line, size_t jmax, size_t n)
{
    double v = 0.0;
    size_t j;
    for (j = 1; j <= jmax; j += 2)
        v += line[j] / (M_PI * M_PI * (double) j * (double) j);
    v += 1.0 / (2.0 * M_PI * M_PI * (double) (jmax > 1 ? jmax - 1 : 1));
    return v / (double) n;
}

/* The model variance of one claim at one profile N (a work item's block:
 * plain data).  ok = 0: no model there (no line spectrum, a profile too
 * sparse to tabulate, an integral that failed). */
typedef struct {
    int ok;
    double var;
} model_point;

typedef struct {
    const claimspec *specs;
    const size_t *item_claim;   /* item -> spec index */
    const size_t *first_item;   /* spec index -> its first item */
    const aniso_verify_result *r;
} model_ctx;

/* The model variance of claim cs at the profile sweep's N number k: the
 * exact line sum for a step, else the polar integral of the measured cone
 * profiles times the integrand's own spectrum (cs->params). */
static int
model_item(void *ctx, size_t item, void *result)
{
    const model_ctx *mc = ctx;
    size_t c = mc->item_claim[item], k = item - mc->first_item[c], i;
    const claimspec *cs = &mc->specs[c];
    const aniso_verify_result *r = mc->r;
    const aniso_verify_direction *d0 = &r->directions[cs->dir_index[0]];
    model_point *mp = result;
    aniso_model_spectrum *pf = NULL;
    aniso_model_cone cones[8];
    aniso_model_profile *prof[8];
    size_t nc = 0;
    double abserr;
    int st = 0;

    mp->ok = 0;
    if (cs->model == MODEL_STEP_LINE && cs->step_len == 2) {
        if (d0->line[k]) {
            mp->var = step_line_variance(d0->line[k], d0->jmax[k], d0->n[k]);
            mp->ok = 1;
        }
        return ANISO_SUCCESS;
    }
    if (cs->model != MODEL_DISK && cs->model != MODEL_GAUSS2)
        return ANISO_SUCCESS;
    if (cs->model == MODEL_DISK)
        aniso_model_spectrum_disk(cs->params.radius, &pf);
    else {
        double sg = cs->params.sigma, c2 = 2.0 * M_PI * sg * sg;
        aniso_model_spectrum_gaussian(c2 * c2, 4.0 * M_PI * M_PI * sg * sg, &pf);
    }
    if (!pf) {
        aniso_error_clear();
        return ANISO_SUCCESS;
    }
    for (i = 0; i < cs->ndir && nc < 8; i++) {
        const aniso_verify_direction *d = &r->directions[cs->dir_index[i]];
        /* The table needs positive values: drop empty bins. */
        double rr[4096], yy[4096];
        size_t b, m = 1;
        /* Below the first bin the table would extrapolate the power
         * law through the two lowest, noisiest bins (one or two
         * lattice points each) into the region that holds most of a
         * disk's energy; hold the first value instead. */
        rr[0] = yy[0] = 0.0;
        for (b = 0; b < d->nbins[k] && m < 4096; b++)
            if (d->mean[k][b] > 0 && d->rho[k][b] > 0 && (m == 1 || d->rho[k][b] > rr[m - 1])) {
                rr[m] = d->rho[k][b];
                yy[m++] = d->mean[k][b];
            }
        if (m > 1) {
            rr[0] = rr[1] / 64.0;
            yy[0] = yy[1];
        }
        if (m < 3 || aniso_model_profile_tabulated(rr, yy, m, &prof[nc]))
            st = 1;
        else {
            cones[nc].profile = prof[nc];
            cones[nc].measure = d->measure;
            nc++;
        }
    }
    if (!st)
        st = aniso_model_variance_d(cones, nc, pf, 2, (double) d0->n[k], &mp->var, &abserr);
    for (i = 0; i < nc; i++)
        aniso_model_profile_free(prof[i]);
    aniso_model_spectrum_free(pf);
    mp->ok = !st;
    /* A failed integral is no model for this claim, not an error of the run. */
    aniso_error_clear();
    return ANISO_SUCCESS;
}

/* The model variance of every live claim at every N of the profile sweep,
 * each one a work item (the integrals are most of verify's time).
 * table[first[c] + k] is spec c at profile N number k. */
static int
model_table(const claimspec *specs, size_t nspec, const aniso_verify_result *r,
            size_t *first, model_point **table)
{
    size_t c, total = 0, *item_claim, k;
    model_ctx mc;
    int st;

    for (c = 0; c < nspec; c++) {
        first[c] = total;
        if (!specs[c].skip)
            total += r->directions[specs[c].dir_index[0]].nsweep;
    }
    *table = calloc(total ? total : 1, sizeof **table);
    item_claim = malloc((total ? total : 1) * sizeof *item_claim);
    if (!*table || !item_claim) {
        free(item_claim);
        free(*table);
        *table = NULL;
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    for (c = 0; c < nspec; c++)
        if (!specs[c].skip)
            for (k = 0; k < r->directions[specs[c].dir_index[0]].nsweep; k++)
                item_claim[first[c] + k] = c;
    mc.specs = specs;
    mc.item_claim = item_claim;
    mc.first_item = first;
    mc.r = r;
    st = aniso_sched_run(total, sizeof **table, model_item, &mc, *table);
    free(item_claim);
    return st;
}

/* Slope of the model variance over the profile sweep's N in [n_lo, n_hi]
 * (*used gets how many) from the claim's row of the model table; NaN with
 * a note when there is no model for this claim. */
static double
model_slope(const claimspec *cs, const aniso_verify_result *r, const model_point *row,
            double n_lo, double n_hi, size_t *used, char *note, size_t note_size)
{
    const aniso_verify_direction *d0 = &r->directions[cs->dir_index[0]];
    size_t nsweep = d0->nsweep, k, k0 = 0, k1;
    double *nv, *var, slope = NAN;
    aniso_slope sl;

    *used = 0;
    while (k0 < nsweep && (double) d0->n[k0] < n_lo)
        k0++;
    for (k1 = k0; k1 < nsweep && (double) d0->n[k1] <= n_hi; k1++)
        ;
    if (k1 < k0 + 2) {
        snprintf(note, note_size, "fewer than 2 profile N in %.0f..%.0f", n_lo, n_hi);
        return NAN;
    }
    for (k = k0; k < k1; k++)
        if (!row[k].ok)
            goto none;
    nv = malloc((k1 - k0) * sizeof *nv);
    var = malloc((k1 - k0) * sizeof *var);
    if (!nv || !var) {
        free(nv);
        free(var);
        goto none;
    }
    for (k = k0; k < k1; k++) {
        nv[k - k0] = (double) d0->n[k];
        var[k - k0] = row[k].var;
    }
    if (cs->model == MODEL_STEP_LINE)
        snprintf(note, note_size, "exact lattice-line sum (1/N) sum_odd j P(j)/(pi j)^2 of the "
                 "measured line spectrum, N = %zu..%zu", d0->n[k0], d0->n[k1 - 1]);
    else
        snprintf(note, note_size, "polar integral of the measured cone profiles times the %s "
                 "spectrum (model.h), N = %zu..%zu", cs->integrand, d0->n[k0], d0->n[k1 - 1]);
    if (aniso_fit_loglog(nv, var, NULL, k1 - k0, 0.95, 1, &sl) == 0) {
        *used = k1 - k0;
        slope = sl.slope;
    }
    free(nv);
    free(var);
    if (isfinite(slope) || *used)
        return slope;
none:
    snprintf(note, note_size, "no spectrum model for %s in %u-D", cs->integrand, cs->d_rate);
    return NAN;
}

/* The expected slope of a claim N^-p (log N)^q over a sweep lo..hi: a log
 * factor steepens nothing asymptotically but flattens a finite sweep by
 * q / ln N; take it at the sweep's geometric middle. */
static double
claim_slope(const aniso_rate *rate, double lo, double hi)
{
    double mid = sqrt(lo * hi);
    if (rate->q && mid > 1.0)
        return -rate->p + (double) rate->q / log(mid);
    return -rate->p;
}

/* Add a fixed-rate claim (published or the user's) on the measurements of
 * the spectrum claim at index base. */
static int
add_fixed_claim(aniso_verify_result *r, size_t base, const char *source, long p_num,
                long p_den, int q, int upper_bound, const char *rule)
{
    aniso_verify_claim *tc;
    int st = result_add_claim(r, &tc);
    if (st)
        return st;
    *tc = r->claims[base];
    snprintf(tc->source, sizeof tc->source, "%s", source);
    tc->upper_bound = upper_bound;
    memset(&tc->rate, 0, sizeof tc->rate);
    tc->rate.p_num = p_num;
    tc->rate.p_den = p_den;
    tc->rate.q = q;
    tc->rate.p = (double) p_num / (double) p_den;
    tc->rate.exact = 1;
    tc->rate.regime = source;
    aniso_rate_format(&tc->rate, tc->rate_text, sizeof tc->rate_text);
    tc->expected_slope = claim_slope(&tc->rate, tc->n_lo, tc->n_hi);
    snprintf(tc->rule, sizeof tc->rule, "%s", rule);
    tc->model_slope = tc->model_slope_common = NAN;
    tc->model_disagrees = 0;
    snprintf(tc->model_note, sizeof tc->model_note, "-");
    return ANISO_SUCCESS;
}

/* "b 1.98 [1.90, 2.07] -> 2" or "c 0.218 [0.130, 0.346] -> fitted 0.218". */
static void
describe_exponent(char *buf, size_t size, const char *name, double x, const double ci[2],
                  double used, int snapped, int undetermined)
{
    if (undetermined)
        snprintf(buf, size, "%s %.3g [%.3g, %.3g] -> undetermined", name, x, ci[0], ci[1]);
    else if (snapped)
        snprintf(buf, size, "%s %.3g [%.3g, %.3g] -> snapped %.4g", name, x, ci[0], ci[1], used);
    else
        snprintf(buf, size, "%s %.3g [%.3g, %.3g] -> fitted %.3g", name, x, ci[0], ci[1], used);
}

/* A claim to check far out in the model of spec `spec`'s directions. */
typedef struct {
    size_t spec, claim;
} far_out;

static int
far_out_add(far_out **list, size_t *n, size_t *cap, size_t spec, size_t claim)
{
    if (*n == *cap) {
        size_t nc = *cap ? 2 * *cap : 16;
        far_out *nl = realloc(*list, nc * sizeof *nl);
        if (!nl)
            return aniso_error(ANISO_ENOMEM, "out of memory");
        *list = nl;
        *cap = nc;
    }
    (*list)[*n].spec = spec;
    (*list)[*n].claim = claim;
    (*n)++;
    return ANISO_SUCCESS;
}

/* What the steps of run_claims share: one sampler's specs, its result
 * and what the claims are built from. */
typedef struct {
    aniso_sampler *s;
    const aniso_verify_options *o;
    const claimspec *specs;
    size_t nspec;
    aniso_verify_result *r;
    aniso_integrand *fs[12];          /* per spec; NULL for a skipped one */
    size_t sweep_of[12];              /* spec -> its sweep in r->sweeps */
    size_t model_first[12];           /* spec -> its first row of mtab */
    model_point *mtab;
    /* Per spec, its directions: the far-out jobs point at them. */
    const aniso_verify_direction *dps[12][8];
    far_out *far;
    size_t nfar, far_cap;
} claims_ctx;

/* Every user claim must name a claim this dimension has. */
static int
check_user_claims(const claims_ctx *x)
{
    const aniso_verify_options *o = x->o;
    size_t c, u;
    for (u = 0; u < o->nuser_claims; u++) {
        for (c = 0; c < x->nspec; c++)
            if (!strcmp(o->user_claims[u].key, x->specs[c].key))
                break;
        if (c == x->nspec) {
            char known[256] = "";
            for (c = 0; c < x->nspec; c++) {
                if (c)
                    strncat(known, ", ", sizeof known - strlen(known) - 1);
                strncat(known, x->specs[c].key, sizeof known - strlen(known) - 1);
            }
            return aniso_error(ANISO_EINVAL, "claim '%s': no integrand '%s' in a %zu-D verify "
                               "(known: %s)", o->user_claims[u].text, o->user_claims[u].key,
                               aniso_sampler_dim(x->s), known);
        }
    }
    return ANISO_SUCCESS;
}

static void
claim_variance_options(const claims_ctx *x, const claimspec *cs, aniso_variance_options *vo)
{
    const aniso_verify_options *o = x->o;
    aniso_variance_options_default(vo);
    vo->n_min = o->n_min;
    vo->n_max = aniso_sampler_dim(x->s) >= 4 && o->n_max_4d ? o->n_max_4d : o->n_max;
    vo->n_ratio = o->n_ratio;
    if (o->n_list && o->n_count) {
        vo->n_list = o->n_list;
        vo->n_count = o->n_count;
    }
    vo->realizations = o->realizations;
    vo->seed = o->seed;
    vo->predict_max_n = o->predict_max_n;
    /* The prediction is shown beside the measurement, not used for the
     * verdict: a smaller pair budget keeps --all quick. */
    vo->predict_pairs = (double) (1 << 20);
    vo->confidence = o->confidence;
    vo->shear_set = cs->sheared;
    vo->shear = cs->shear;
}

/* r takes the sweeps vr[0..nlive-1] of specs live[] (the claims index
 * them by position); on failure the ones not taken are freed. */
static int
keep_sweeps(claims_ctx *x, const size_t *live, aniso_variance_result **vr, size_t nlive)
{
    aniso_verify_result *r = x->r;
    size_t i;
    for (i = 0; i < nlive; i++) {
        aniso_variance_result **ns = realloc(r->sweeps, (r->nsweeps + 1) * sizeof *ns);
        char (*nl)[96] = ns ? realloc(r->sweep_label, (r->nsweeps + 1) * sizeof *nl) : NULL;
        if (ns)
            r->sweeps = ns;
        if (!nl) {
            for (; i < nlive; i++)
                aniso_variance_result_free(vr[i]);
            return aniso_error(ANISO_ENOMEM, "out of memory");
        }
        r->sweep_label = nl;
        snprintf(r->sweep_label[r->nsweeps], sizeof r->sweep_label[0], "%s",
                 x->specs[live[i]].label);
        x->sweep_of[live[i]] = r->nsweeps;
        r->sweeps[r->nsweeps++] = vr[i];
    }
    return ANISO_SUCCESS;
}

/* Every claim's sweep on the same sets: each (N, realisation) set is
 * made once and measured for every integrand. */
static int
run_sweeps(claims_ctx *x)
{
    const aniso_integrand *live_f[12];
    aniso_variance_options live_o[12];
    aniso_variance_result *live_vr[12] = { NULL };
    size_t live[12], nlive = 0, c, i;
    int st = ANISO_SUCCESS;

    for (c = 0; c < x->nspec && !st; c++) {
        if (x->specs[c].skip)   /* issue 11 (model) */
            continue;
        st = aniso_integrand_alloc(x->specs[c].integrand, &x->specs[c].params, &x->fs[c]);
        if (st)
            break;
        claim_variance_options(x, &x->specs[c], &live_o[nlive]);
        live_f[nlive] = x->fs[c];
        live[nlive++] = c;
    }
    if (!st && nlive) {
        if (x->o->progress)
            x->o->progress(x->o->progress_ctx, aniso_sampler_name(x->s), "variance sweeps", 0.3);
        st = aniso_variance_sweep_multi(x->s, live_f, live_o, nlive, live_vr);
    }
    for (i = 0; i < nlive && !st; i++) {
        /* issue 11 (model): the measurement must agree with the exact
         * identity from the same sets; if not, aniso is wrong (exit 4). */
        st = aniso_variance_identity_check(live_vr[i], 0.0);
    }
    if (st) {
        for (i = 0; i < nlive; i++)
            aniso_variance_result_free(live_vr[i]);
        return st;
    }
    return keep_sweeps(x, live, live_vr, nlive);
}

/* Direction k of cs, counting its first part's directions, then its
 * second part's. */
static const aniso_verify_direction *
spec_direction(const claimspec *cs, const aniso_verify_result *r, size_t k)
{
    return &r->directions[k < cs->ndir ? cs->dir_index[k] : cs->dir_index2[k - cs->ndir]];
}

/* Slope over the upper half of the sweep (in log N), for the asymptotic
 * check; NaN when that half has too few points. */
static double
upper_half_slope(aniso_variance_result *vr)
{
    double upper_lo = sqrt(vr->fit.n_min * vr->fit.n_max);
    aniso_variance_fit upper;
    if (aniso_variance_refit(vr, 0, upper_lo, vr->fit.n_max, &upper) != 0
        || upper.points_used < 3)
        return NAN;
    return upper.slope;
}

/* The spectrum claim's identity and measurement: what cs is, and the fit
 * of its sweep vr (number `sweep`). */
static void
claim_measurement(const claimspec *cs, const aniso_integrand *f, size_t sweep,
                  const aniso_variance_result *vr, double slope_upper, double tolerance,
                  aniso_verify_claim *cl)
{
    snprintf(cl->integrand, sizeof cl->integrand, "%s", cs->integrand);
    snprintf(cl->label, sizeof cl->label, "%s", cs->label);
    snprintf(cl->integrand_class, sizeof cl->integrand_class, "%s",
             aniso_integrand_class_name(aniso_integrand_get_class(f)));
    snprintf(cl->source, sizeof cl->source, "spectrum");
    cl->sheared = cs->sheared;
    cl->shear = cs->shear;
    cl->sweep = (int) sweep;
    cl->slope = vr->fit.slope;
    cl->slope_ci[0] = vr->fit.slope_lo;
    cl->slope_ci[1] = vr->fit.slope_hi;
    cl->slope_upper = slope_upper;
    cl->n_lo = vr->fit.n_min;
    cl->n_hi = vr->fit.n_max;
    cl->points = vr->fit.points_used;
    cl->lack_of_fit = vr->fit.lack_of_fit;
    cl->lof_p = vr->fit.lof_p;
    cl->chi2_red = vr->fit.chi2_red;
    cl->tolerance = tolerance;
}

/* cl->rate from the measured exponents of cs's directions, and which
 * direction dominates it (numbered as spec_direction); *undetermined
 * when a direction has no b or no c, and then no rate. */
static int
claim_rate(const claimspec *cs, const aniso_verify_result *r, aniso_verify_claim *cl,
           size_t *dominant, int *undetermined)
{
    aniso_rate_direction rd[8];
    size_t k;
    int st = ANISO_SUCCESS;

    for (k = 0; k < cs->ndir + cs->ndir2; k++) {
        const aniso_verify_direction *d = spec_direction(cs, r, k);
        if (!isfinite(d->b_used) || !isfinite(d->c_used))
            *undetermined = 1;
    }
    if (*undetermined)
        return ANISO_SUCCESS;
    for (k = 0; k < cs->ndir; k++) {
        const aniso_verify_direction *d = &r->directions[cs->dir_index[k]];
        rd[k].b = d->b_used;
        rd[k].c = d->c_used;
        rd[k].measure = d->lattice ? 1.0 : d->measure;
    }
    {
        /* issue 11 (model): the rate with gamma_k's growth (N^-(p - g)). */
        double gk[8];
        for (k = 0; k < cs->ndir; k++)
            gk[k] = r->directions[cs->dir_index[k]].g_used;
        st = aniso_modelcheck_rate_growth(cs->cls, cs->d_rate, rd, gk, cs->ndir, &cl->rate,
                                          dominant);
    }
    if (!st && cs->ndir2) {
        aniso_rate r2;
        size_t dom2 = 0;
        for (k = 0; k < cs->ndir2; k++) {
            const aniso_verify_direction *d = &r->directions[cs->dir_index2[k]];
            rd[k].b = d->b_used;
            rd[k].c = d->c_used;
            rd[k].measure = 1.0;
        }
        st = aniso_rate_combine(cs->cls2, cs->d_rate2, rd, cs->ndir2, &r2, &dom2);
        /* The sum of the two parts' variances is the big-O of the larger. */
        if (!st && (r2.p < cl->rate.p || (r2.p == cl->rate.p && r2.q > cl->rate.q))) {
            cl->rate = r2;
            *dominant = cs->ndir + dom2;
        }
    }
    return st;
}

static void
claim_rate_text(aniso_verify_claim *cl, int undetermined)
{
    /* A fitted (unsnapped) input gives a measured number, not a
     * fraction: print it with three significant digits. */
    if (cl->rate.p_den > 24)
        cl->rate.exact = 0;
    if (!undetermined && !cl->rate.exact) {
        char lg[24] = "";
        if (cl->rate.q == 1)
            snprintf(lg, sizeof lg, " log N");
        else if (cl->rate.q > 1)
            snprintf(lg, sizeof lg, " (log N)^%d", cl->rate.q);
        snprintf(cl->rate_text, sizeof cl->rate_text, "N^-%.3g%s (fitted)", cl->rate.p, lg);
    } else if (!undetermined)
        aniso_rate_format(&cl->rate, cl->rate_text, sizeof cl->rate_text);
    cl->expected_slope = undetermined ? NAN : claim_slope(&cl->rate, cl->n_lo, cl->n_hi);
}

/* A claim without a symbolic rate, and its rule saying why: direction
 * `zero` of cs (numbered as spec_direction) vanishes below its first
 * peak, or, when zero is past the last one, a direction's exponents are
 * undetermined. */
static void
rule_no_rate(const claimspec *cs, const aniso_verify_result *r, aniso_verify_claim *cl,
             size_t zero)
{
    size_t j, total = cs->ndir + cs->ndir2;
    cl->expected_slope = NAN;
    cl->rate.p = NAN;
    snprintf(cl->rate_text, sizeof cl->rate_text, "none");
    if (zero < total) {
        snprintf(cl->rule, sizeof cl->rule, "the profile along %s vanishes below its "
                 "first peak (a lattice or net): no monomial law, no symbolic rate",
                 spec_direction(cs, r, zero)->label);
        return;
    }
    for (j = 0; j < total; j++) {
        const aniso_verify_direction *d = spec_direction(cs, r, j);
        char bt[96], ct[96];
        if (isfinite(d->b_used) && isfinite(d->c_used))
            continue;
        describe_exponent(bt, sizeof bt, "b_k", d->b_k, d->b_k_ci, d->b_used,
                          d->b_snapped, !isfinite(d->b_used));
        describe_exponent(ct, sizeof ct, "c_k", d->c_k, d->c_k_ci, d->c_used,
                          d->c_snapped, !isfinite(d->c_used));
        snprintf(cl->rule, sizeof cl->rule, "along %s the data do not fix the "
                 "exponents (%s; %s): no symbolic rate", d->label, bt, ct);
        break;
    }
}

/* The rule of a claim with a rate: its class and the dominant direction's
 * exponents. */
static void
rule_dominant(const claimspec *cs, const aniso_verify_result *r, aniso_verify_claim *cl,
              size_t dominant)
{
    const aniso_verify_direction *d = spec_direction(cs, r, dominant);
    size_t total = cs->ndir + cs->ndir2;
    char bt[96], ct[96];
    describe_exponent(bt, sizeof bt, "b_k", d->b_k, d->b_k_ci, d->b_used, d->b_snapped, 0);
    if (d->flat)
        snprintf(ct, sizeof ct, "flat: c_k unused");
    else
        describe_exponent(ct, sizeof ct, "c_k", d->c_k, d->c_k_ci, d->c_used, d->c_snapped, 0);
    snprintf(cl->rule, sizeof cl->rule, "%s%s class; %s over %zu direction%s: dominant %s "
             "(%s; %s; %s)",
             cs->ndir2 ? "slower of edge (worst, 1 line) and texture (best); " : "",
             aniso_rate_class_name(dominant < cs->ndir ? cs->cls : cs->cls2),
             total > 1 ? "infimum" : "one line", total, total > 1 ? "s" : "", d->label, bt, ct,
             cl->rate.regime);
}

static void
claim_rule(const claimspec *cs, const aniso_verify_result *r, aniso_verify_claim *cl,
           size_t dominant, int undetermined)
{
    size_t k;
    for (k = 0; k < cs->ndir + cs->ndir2; k++)
        if (spec_direction(cs, r, k)->zero_region)
            break;
    if (k < cs->ndir + cs->ndir2 || undetermined)
        rule_no_rate(cs, r, cl, k);
    else
        rule_dominant(cs, r, cl, dominant);
}

/* Spec c's model slopes: over the whole profile sweep, and over the N it
 * shares with the variance sweep vr, beside the measured slope there. */
static void
claim_model(const claims_ctx *x, size_t c, aniso_variance_result *vr, aniso_verify_claim *cl)
{
    const claimspec *cs = &x->specs[c];
    const aniso_verify_result *r = x->r;
    const model_point *row = x->mtab + x->model_first[c];
    size_t used = 0;
    char note2[160];
    aniso_variance_fit common;

    cl->model_slope = model_slope(cs, r, row, 0.0, INFINITY, &used, cl->model_note,
                                  sizeof cl->model_note);
    /* The model and the measurement over the N both sweeps share: the
     * THEORY verdict compares them at the same N. */
    cl->model_slope_common = model_slope(cs, r, row, vr->fit.n_min, vr->fit.n_max, &used, note2,
                                         sizeof note2);
    cl->slope_common = cl->slope_common_ci[0] = cl->slope_common_ci[1] = NAN;
    cl->common_n[0] = cl->common_n[1] = NAN;
    if (isfinite(cl->model_slope_common)) {
        const aniso_verify_direction *d0 = &r->directions[cs->dir_index[0]];
        size_t k0 = 0;
        while (k0 < d0->nsweep && (double) d0->n[k0] < vr->fit.n_min)
            k0++;
        cl->common_n[0] = (double) d0->n[k0];
        cl->common_n[1] = (double) d0->n[k0 + used - 1];
        if (aniso_variance_refit(vr, 0, cl->common_n[0], cl->common_n[1], &common) == 0
            && common.points_used >= 2) {
            cl->slope_common = common.slope;
            cl->slope_common_ci[0] = common.slope_lo;
            cl->slope_common_ci[1] = common.slope_hi;
        }
    }
    cl->model_disagrees = isfinite(cl->model_slope_common) && isfinite(cl->expected_slope)
                          && fabs(cl->model_slope_common - cl->expected_slope)
                             > cl->tolerance;
}

/* Spec c's spectrum claim, added to r as claim *base: the rate its
 * measured directions imply against its sweep. */
static int
spectrum_claim(claims_ctx *x, size_t c, size_t *base)
{
    const claimspec *cs = &x->specs[c];
    aniso_verify_result *r = x->r;
    aniso_variance_result *vr = r->sweeps[x->sweep_of[c]];
    aniso_verify_claim *cl;
    size_t dominant = 0, k;
    double slope_upper = upper_half_slope(vr);
    int undetermined = 0, st;

    if ((st = result_add_claim(r, &cl)))
        return st;
    *base = r->nclaims - 1;
    claim_measurement(cs, x->fs[c], x->sweep_of[c], vr, slope_upper, x->o->tolerance, cl);
    if ((st = claim_rate(cs, r, cl, &dominant, &undetermined)))
        return st;
    claim_rate_text(cl, undetermined);
    claim_rule(cs, r, cl, dominant, undetermined);
    claim_model(x, c, vr, cl);
    /* issue 11 (model): the claim checked far out in the fitted model
     * (later, with every claim's), and whether that model describes the
     * sweep. */
    for (k = 0; k < cs->ndir; k++)
        x->dps[c][k] = &r->directions[cs->dir_index[k]];
    if ((st = far_out_add(&x->far, &x->nfar, &x->far_cap, c, *base)))
        return st;
    /* Its own failure (memory for the class spectrum) must not pass as
     * "not tested". */
    return aniso_modelcheck_verify_shape(x->dps[c], cs->ndir, cs->cls, cs->d_rate, vr, cl);
}

/* The claims published for spec c, from the sampler's type, measured as
 * spectrum claim `base`. */
static int
published_claims(claims_ctx *x, size_t c, size_t base)
{
    const aniso_sampler_rate *rates = aniso_sampler_rates(x->s);
    size_t i;
    int st = ANISO_SUCCESS;
    for (i = 0; x->o->theory_claims && rates && rates[i].claim && !st; i++) {
        char rule[400];
        if (strcmp(rates[i].claim, x->specs[c].key))
            continue;
        snprintf(rule, sizeof rule, "%s: %s", rates[i].proven ? "proven" : "empirical",
                 rates[i].citation);
        st = add_fixed_claim(x->r, base, "theory", rates[i].p_num, rates[i].p_den, rates[i].q,
                             1, rule);
        if (!st)
            st = far_out_add(&x->far, &x->nfar, &x->far_cap, c, x->r->nclaims - 1);
    }
    return st;
}

/* The user's claims about spec c, measured as spectrum claim `base`. */
static int
user_claims(claims_ctx *x, size_t c, size_t base)
{
    const aniso_verify_options *o = x->o;
    size_t u;
    int st = ANISO_SUCCESS;
    for (u = 0; u < o->nuser_claims && !st; u++) {
        const aniso_verify_user_claim *uc = &o->user_claims[u];
        char rule[400];
        if (strcmp(uc->key, x->specs[c].key))
            continue;
        snprintf(rule, sizeof rule, "the user's claim '%s'", uc->text);
        st = add_fixed_claim(x->r, base, "user", uc->rate.p_num, uc->rate.p_den, uc->rate.q,
                             uc->upper_bound, rule);
        if (!st)
            st = far_out_add(&x->far, &x->nfar, &x->far_cap, c, x->r->nclaims - 1);
    }
    return st;
}

/* issue 11 (model): every claim checked far out in the model fitted to
 * its spec's directions, all the integrals as one set of items (the
 * published and user claims share their spectrum claim's). */
static int
check_far_out(const claims_ctx *x)
{
    aniso_modelcheck_job *jobs;
    size_t i;
    int st = ANISO_SUCCESS;

    if (!x->nfar)
        return ANISO_SUCCESS;
    jobs = malloc(x->nfar * sizeof *jobs);
    if (!jobs)
        st = aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < x->nfar && !st; i++) {
        const claimspec *cs = &x->specs[x->far[i].spec];
        jobs[i].dirs = x->dps[x->far[i].spec];
        jobs[i].ndir = cs->ndir;
        jobs[i].cls = cs->cls;
        jobs[i].d = cs->d_rate;
        jobs[i].claim = &x->r->claims[x->far[i].claim];
    }
    if (!st) {
        if (x->o->progress)
            x->o->progress(x->o->progress_ctx, aniso_sampler_name(x->s), "far-out model", 0.8);
        st = aniso_modelcheck_verify_claims(jobs, x->nfar);
    }
    free(jobs);
    return st;
}

static int
run_claims(aniso_sampler *s, const aniso_verify_options *o, const claimspec *specs,
           size_t nspec, aniso_verify_result *r)
{
    claims_ctx x;
    size_t c, i, base = 0;
    int st;

    if (nspec > 12)
        return aniso_error(ANISO_EINTERNAL, "verify: %zu claim specs, at most 12", nspec);
    memset(&x, 0, sizeof x);
    x.s = s;
    x.o = o;
    x.specs = specs;
    x.nspec = nspec;
    x.r = r;
    if ((st = check_user_claims(&x)))
        return st;
    st = run_sweeps(&x);
    if (!st) {
        if (o->progress)
            o->progress(o->progress_ctx, aniso_sampler_name(s), "model integrals", 0.6);
        st = model_table(specs, nspec, r, x.model_first, &x.mtab);
    }
    for (c = 0; c < nspec && !st; c++) {
        if (specs[c].skip)   /* issue 11 (model) */
            continue;
        st = spectrum_claim(&x, c, &base);
        if (!st)
            st = published_claims(&x, c, base);
        if (!st)
            st = user_claims(&x, c, base);
    }
    if (!st)
        st = check_far_out(&x);
    for (c = 0; c < nspec; c++)
        aniso_integrand_free(x.fs[c]);
    free(x.mtab);
    free(x.far);
    if (st)
        return st;
    for (i = 0; i < r->nclaims; i++)
        r->claims[i].p_value = aniso_verify_p_value(r->claims[i].expected_slope,
                                                    r->claims[i].slope, r->claims[i].slope_ci,
                                                    r->claims[i].tolerance, o->confidence,
                                                    r->claims[i].upper_bound);
    return ANISO_SUCCESS;
}

static dirspec
line2(long a, long b)
{
    dirspec d;
    memset(&d, 0, sizeof d);
    d.lattice = 1;
    d.dir[0] = a;
    d.dir[1] = b;
    d.dir_len = 2;
    return d;
}

static dirspec
lineN(const long *a, size_t len)
{
    dirspec d;
    memset(&d, 0, sizeof d);
    d.lattice = 1;
    memcpy(d.dir, a, len * sizeof(long));
    d.dir_len = len;
    return d;
}

static dirspec
cone(double angle, double half)
{
    dirspec d;
    memset(&d, 0, sizeof d);
    d.angle = angle;
    d.half_angle = half;
    return d;
}

/* Add the lines spanning a 2-D frequency plane (a, b, k a, k b) of a 4-D
 * light field seen through the sampler: (1,0,k,0), (0,1,0,k), (1,1,k,k). */
static int
add_plane_lines(dirset *ds, long k, claimspec *cs)
{
    long v[3][4] = { { 1, 0, k, 0 }, { 0, 1, 0, k }, { 1, 1, k, k } };
    size_t i;
    for (i = 0; i < 3; i++) {
        dirspec d = lineN(v[i], 4);
        long idx = dirset_add(ds, &d);
        if (idx < 0)
            return aniso_error(ANISO_ENOMEM, "out of memory");
        cs->dir_index[cs->ndir++] = idx;
    }
    return ANISO_SUCCESS;
}

/* The 2-D claims (disk, gaussian, step) and their directions. */
static void
specs_2d(dirset *ds, claimspec *specs, size_t *nspec)
{
    double a;
    size_t i, first = *nspec;
    claimspec *disk = &specs[(*nspec)++], *gauss = &specs[(*nspec)++],
              *step = &specs[(*nspec)++];
    /* Four cones between the axes and the diagonals, each standing for
     * its 45-degree sector (and the antipode): the lattice lines 0, 45,
     * 90, 135 degrees are hairlines of measure zero, and a cone that
     * contains one mixes two laws (multi-jitter's axes have N strata,
     * the rest sqrt(N)), which no monomial fits. */
    for (a = 22.5; a < 180.0; a += 45.0) {
        dirspec c = cone(a, 15.0);
        long idx = dirset_add(ds, &c);
        disk->dir_index[disk->ndir++] = idx;
        gauss->dir_index[gauss->ndir++] = idx;
    }
    {
        dirspec l = line2(1, 0), l2 = line2(0, 1), l3 = line2(1, 1);
        step->dir_index[step->ndir++] = dirset_add(ds, &l);
        dirset_add(ds, &l2);
        dirset_add(ds, &l3);
    }
    disk->key = "disk";
    disk->integrand = "disk";
    snprintf(disk->label, sizeof disk->label, "disk R=1/4 (worst)");
    disk->cls = ANISO_RATE_WORST;
    disk->d_rate = 2;
    gauss->key = "gaussian";
    gauss->integrand = "gaussian";
    snprintf(gauss->label, sizeof gauss->label, "periodic gaussian sigma=0.1 (best)");
    gauss->cls = ANISO_RATE_BEST;
    gauss->d_rate = 2;
    step->key = "step";
    step->integrand = "step";
    snprintf(step->label, sizeof step->label, "step along (1,0) (line)");
    step->cls = ANISO_RATE_WORST;
    step->d_rate = 1;
    step->line_claim = 1;
    disk->model = MODEL_DISK;
    gauss->model = MODEL_GAUSS2;
    step->model = MODEL_STEP_LINE;
    step->step_dir[0] = 1;
    step->step_len = 2;
    for (i = first; i < *nspec; i++)
        aniso_integrand_params_default(&specs[i].params);
    step->params.direction = step->step_dir;
    step->params.direction_len = 2;
}

/* The 3-D claim (ball) and its directions. */
static void
specs_3d(dirset *ds, claimspec *specs, size_t *nspec)
{
    claimspec *ball = &specs[(*nspec)++];
    long v[3][3] = { { 1, 0, 0 }, { 1, 1, 0 }, { 1, 1, 1 } };
    size_t i;
    for (i = 0; i < 3; i++) {
        dirspec l = lineN(v[i], 3);
        ball->dir_index[ball->ndir++] = dirset_add(ds, &l);
    }
    ball->key = "ball";
    ball->integrand = "ball";
    snprintf(ball->label, sizeof ball->label, "ball R=1/4 (worst)");
    ball->cls = ANISO_RATE_WORST;
    ball->d_rate = 3;
    aniso_integrand_params_default(&ball->params);
}

/* The occluder pixel (defaults s1 = 3 in front, s2 = 1 behind), sheared
 * by the nearest and by the farthest depth: sheared by s, the stripe edge
 * frac(x - s1 u) is seen along (1,0,s-s1,0) and the texture along the
 * plane (a, b, (s-s2) a, (s-s2) b). */
static int
specs_occluder(dirset *ds, claimspec *specs, size_t *nspec)
{
    const long s1 = 3, s2o = 1;
    const long sh[2] = { s1, s2o };
    size_t w;
    int st;
    for (w = 0; w < 2; w++) {
        claimspec *oc = &specs[(*nspec)++];
        claimspec tmp;
        long e[4] = { 1, 0, sh[w] - s1, 0 };
        dirspec l = lineN(e, 4);
        aniso_integrand_params_default(&oc->params);
        oc->key = w ? "occ-far" : "occ-near";
        oc->integrand = "lightfield-occluder";
        snprintf(oc->label, sizeof oc->label, "occluder pixel, sheared by %s depth (%ld)",
                 w ? "farthest" : "nearest", sh[w]);
        oc->cls = ANISO_RATE_WORST;
        oc->d_rate = 1;
        oc->dir_index[oc->ndir++] = dirset_add(ds, &l);
        oc->sheared = 1;
        oc->shear = (double) sh[w];
        memset(&tmp, 0, sizeof tmp);
        if ((st = add_plane_lines(ds, sh[w] - s2o, &tmp)))
            return st;
        memcpy(oc->dir_index2, tmp.dir_index, sizeof tmp.dir_index);
        oc->ndir2 = tmp.ndir;
        oc->cls2 = ANISO_RATE_BEST;
        oc->d_rate2 = 2;
    }
    return ANISO_SUCCESS;
}

/* The 4-D claims (the light field unsheared and sheared by the plane
 * shear, the occluder pixel, a 4-D gaussian) and their directions. */
static int
specs_4d(dirset *ds, claimspec *specs, size_t *nspec, double shear)
{
    long s2 = (long) llround(shear);
    /* issue 11 (model): a non-integer plane shear s is allowed; the
     * light field is then not periodic in (u, v), so the unsheared claim
     * has no lattice directions and is skipped, while sheared by s (shift,
     * then shear) it is exactly 2-D integration of T along (a, b, 0, 0). */
    int s_int = shear == floor(shear), st;
    size_t i, first = *nspec;
    claimspec *lf = &specs[(*nspec)++], *lfs = &specs[(*nspec)++], *g4 = &specs[(*nspec)++];
    long v[4][4] = { { 1, 0, 0, 0 }, { 0, 0, 1, 0 }, { 1, 0, 1, 0 }, { 1, 1, 1, 1 } };
    for (i = 0; i < 4; i++) {
        dirspec l = lineN(v[i], 4);
        g4->dir_index[g4->ndir++] = dirset_add(ds, &l);
    }
    /* L = T(x - s u, y - s v): unsheared, the estimator sees directions
     * (a, b, -s a, -s b); sheared by s, (a, b, 0, 0). */
    if (s_int && (st = add_plane_lines(ds, -s2, lf)))
        return st;
    for (i = first; i < *nspec; i++)
        aniso_integrand_params_default(&specs[i].params);
    lf->key = "lf";
    lf->integrand = "lightfield";
    snprintf(lf->label, sizeof lf->label, "lightfield s=%ld, no shear", s2);
    lf->cls = ANISO_RATE_BEST;
    lf->d_rate = 2;
    lf->params.shear = (double) s2;
    if (!s_int) {
        snprintf(lf->label, sizeof lf->label, "lightfield s=%g, no shear", shear);
        lf->params.shear = shear;
        lf->skip = 1;
    }
    *lfs = *lf;
    lfs->skip = 0;
    lfs->key = "lf-sheared";
    snprintf(lfs->label, sizeof lfs->label, "lightfield s=%ld, sheared by %ld", s2, s2);
    if (!s_int)
        snprintf(lfs->label, sizeof lfs->label, "lightfield s=%g, sheared by %g", shear, shear);
    lfs->sheared = 1;
    lfs->shear = lf->params.shear;
    lfs->ndir = 0;
    if ((st = add_plane_lines(ds, 0, lfs)))
        return st;
    if ((st = specs_occluder(ds, specs, nspec)))
        return st;
    g4->key = "gaussian4";
    g4->integrand = "gaussian";
    snprintf(g4->label, sizeof g4->label, "periodic gaussian 4-D sigma=0.1 (best)");
    g4->cls = ANISO_RATE_BEST;
    g4->d_rate = 4;
    g4->params.dim = 4;
    return ANISO_SUCCESS;
}

/* The claims of a d-dimensional verify into specs[0..*nspec-1], their
 * directions into ds. */
static int
build_specs(size_t d, const aniso_verify_options *o, dirset *ds, claimspec *specs,
            size_t *nspec)
{
    int st = ANISO_SUCCESS;
    if (d == 2)
        specs_2d(ds, specs, nspec);
    else if (d == 3)
        specs_3d(ds, specs, nspec);
    else if (d == 4)
        st = specs_4d(ds, specs, nspec, o->shear);
    else
        return aniso_error(ANISO_ENOTSUP, "verify covers 2-, 3- and 4-D samplers, not %zu-D", d);
    if (!st && ds->oom)
        st = aniso_error(ANISO_ENOMEM, "verify: out of memory for the directions");
    return st;
}

int
aniso_verify_sampler(aniso_sampler *s, const aniso_verify_options *o_in,
                     aniso_verify_result **out)
{
    aniso_verify_options o;
    aniso_verify_result *r;
    dirset ds;
    claimspec specs[12];
    size_t nspec = 0, d = aniso_sampler_dim(s), i;
    int st = ANISO_SUCCESS;
    struct timespec t0, t1;

    if (o_in)
        o = *o_in;
    else
        aniso_verify_options_default(&o);
    clock_gettime(CLOCK_MONOTONIC, &t0);
    memset(&ds, 0, sizeof ds);
    memset(specs, 0, sizeof specs);
    r = calloc(1, sizeof *r);
    if (!r)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    snprintf(r->sampler, sizeof r->sampler, "%s", aniso_sampler_name(s));
    r->dim = d;
    r->deterministic = aniso_sampler_is_deterministic(s);
    r->seed = o.seed;

    if ((st = build_specs(d, &o, &ds, specs, &nspec)))
        goto fail;
    if ((st = measure_directions(s, &o, &ds, r->sampler)))
        goto fail;
    r->directions = ds.dirs;
    r->ndirections = ds.ndirs;
    ds.dirs = NULL;
    if ((st = run_claims(s, &o, specs, nspec, r)))
        goto fail;
    free(ds.specs);
    ds.specs = NULL;
    aniso_verify_holm(&r, 1, o.alpha, o.max_halfwidth);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    r->seconds = (double) (t1.tv_sec - t0.tv_sec) + 1e-9 * (double) (t1.tv_nsec - t0.tv_nsec);
    if (o.progress)
        o.progress(o.progress_ctx, r->sampler, "done", 1.0);
    *out = r;
    return ANISO_SUCCESS;

fail:
    if (ds.dirs) {
        for (i = 0; i < ds.ndirs; i++)
            direction_clear(&ds.dirs[i]);
        free(ds.dirs);
    }
    free(ds.specs);
    aniso_verify_result_free(r);
    return aniso_error_prefix(st, "verify %s", aniso_sampler_name(s));
}

/* One sampler of aniso_verify_samplers on the threads: its status and
 * message (the result itself stays in the process, see below). */
typedef struct {
    int status;
    char msg[1024];
} sampler_block;

typedef struct {
    aniso_sampler *const *s;
    const size_t *order;          /* item -> sampler, the costliest first (NULL: item i
                                   * is sampler i) */
    const aniso_verify_options *const *o;  /* sampler i's options */
    aniso_verify_result **out;
} samplers_ctx;

static int
sampler_item(void *ctx, size_t item, void *result)
{
    const samplers_ctx *c = ctx;
    sampler_block *b = result;
    size_t i = c->order[item];
    b->status = aniso_verify_sampler(c->s[i], c->o[i], &c->out[i]);
    if (b->status)
        snprintf(b->msg, sizeof b->msg, "%s", aniso_error_message());
    /* The first failing sampler in the caller's order is reported, as when
     * they run one after another: a failure is data here. */
    return ANISO_SUCCESS;
}

/* The samplers as whole items of aniso_sched_run_bytes (under MPI): item
 * k is sampler order[k]; its buffer is its status (an int) followed by
 * its packed result or, when it failed, its message, so that the first
 * failing sampler in the caller's order is reported whatever the deal. */
static int
sampler_bytes_item(void *ctx, size_t item, void **buf, size_t *len)
{
    const samplers_ctx *c = ctx;
    size_t i = c->order[item], n = 0;
    aniso_verify_result *r = NULL;
    void *packed = NULL;
    char *out;
    int st = aniso_verify_sampler(c->s[i], c->o[i], &r);

    if (!st)
        st = aniso_verify_result_pack(r, &packed, &n);
    aniso_verify_result_free(r);
    if (st) {
        packed = strdup(aniso_error_message());
        n = packed ? strlen(packed) + 1 : 0;
    }
    if (!(out = malloc(sizeof st + n))) {
        free(packed);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    memcpy(out, &st, sizeof st);
    if (n)
        memcpy(out + sizeof st, packed, n);
    free(packed);
    *buf = out;
    *len = sizeof st + n;
    return ANISO_SUCCESS;
}

/* order[0..count-1]: the samplers, costliest first as far as their types
 * tell: higher dimensions first, and within one the random samplers before
 * the deterministic ones (which have one set per N).  Both the threads'
 * dynamic schedule and the ranks' dynamic deal want the long items early.
 * Returns count. */
static size_t
costliest_first(aniso_sampler *const *s, size_t count, size_t *order)
{
    size_t i, k = 0, d, maxd = 0;
    int det;
    for (i = 0; i < count; i++)
        if (aniso_sampler_dim(s[i]) > maxd)
            maxd = aniso_sampler_dim(s[i]);
    for (d = maxd + 1; d-- > 0;)
        for (det = 0; det < 2; det++)
            for (i = 0; i < count; i++)
                if (aniso_sampler_dim(s[i]) == d && !!aniso_sampler_is_deterministic(s[i]) == det)
                    order[k++] = i;
    return k;
}

/* Under MPI: every sampler an item on some rank, its packed result
 * gathered on every rank and unpacked.  The items go costliest first (the
 * 4-D samplers, then within a dimension the random before the
 * deterministic ones, which have one set per N), the order in which the
 * scheduler's dynamic deal hands them out: a rank that finishes early
 * takes the next, so no estimate of a sampler's cost is needed (a greedy
 * deal by an estimate of the points measured 11 % off the best split,
 * doc/scaling.md). */
static int
samplers_over_ranks(aniso_sampler *const *s, size_t count, const aniso_verify_options *const *o,
                    aniso_verify_result **out)
{
    void **bufs = calloc(count, sizeof *bufs);
    size_t *lens = calloc(count, sizeof *lens), *order = malloc(count * sizeof *order);
    size_t i, k, item;
    int st = ANISO_SUCCESS, fst;
    samplers_ctx c;

    /* A rank short of these few bytes returns before the collectives; its
     * ENOMEM is its own, and aniso_sched_finalize ends the others. */
    if (!bufs || !lens || !order) {
        free(bufs);
        free(lens);
        free(order);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    k = costliest_first(s, count, order);
    c.s = s;
    c.order = order;
    c.o = o;
    c.out = out;
    st = aniso_sched_run_bytes(k, sampler_bytes_item, &c, NULL, bufs, lens);
    for (i = 0; i < count && !st; i++) {
        for (item = 0; item < k && order[item] != i; item++)
            ;
        if (item == k || lens[item] < sizeof fst) {
            st = aniso_error(ANISO_EINTERNAL, "verify: no result for sampler %zu", i);
            break;
        }
        memcpy(&fst, bufs[item], sizeof fst);
        if (fst)
            st = aniso_error(fst, "%.*s", (int) (lens[item] - sizeof fst),
                             (const char *) bufs[item] + sizeof fst);
        else
            st = aniso_verify_result_unpack((const char *) bufs[item] + sizeof fst,
                                            lens[item] - sizeof fst, &out[i]);
    }
    for (i = 0; i < k; i++)
        free(bufs[i]);
    free(bufs);
    free(lens);
    free(order);
    return st;
}

static int
verify_samplers(aniso_sampler *const *s, size_t count, const aniso_verify_options *const *o,
                aniso_verify_result **out)
{
    sampler_block *blocks;
    size_t *order, i;
    samplers_ctx c;
    int st = ANISO_SUCCESS;

    for (i = 0; i < count; i++)
        out[i] = NULL;
    if (count == 0)
        return ANISO_SUCCESS;
    if (count > 1 && count >= (size_t) aniso_sched_size() && aniso_sched_size() > 1
        && !aniso_sched_in_item()) {
        st = samplers_over_ranks(s, count, o, out);
        goto done;
    }
    /* Inside an item, one sampler, or fewer samplers than ranks: the
     * samplers run one after another and their own items are what is
     * distributed. */
    if (count == 1 || aniso_sched_size() > 1 || aniso_sched_in_item()) {
        for (i = 0; i < count && !st; i++)
            st = aniso_verify_sampler(s[i], o[i], &out[i]);
        goto done;
    }
    blocks = calloc(count, sizeof *blocks);
    order = malloc(count * sizeof *order);
    if (!blocks || !order) {
        free(blocks);
        free(order);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    /* The threads take whole samplers (their own items then run serially
     * on the thread), the costliest first: a long item last would leave
     * the other threads idle. */
    costliest_first(s, count, order);
    c.s = s;
    c.order = order;
    c.o = o;
    c.out = out;
    st = aniso_sched_run(count, sizeof *blocks, sampler_item, &c, blocks);
    for (i = 0; i < count && !st; i++) {
        size_t item;
        for (item = 0; order[item] != i; item++)
            ;
        if (blocks[item].status)
            st = aniso_error(blocks[item].status, "%s", blocks[item].msg);
    }
    free(blocks);
    free(order);
done:
    if (st)
        for (i = 0; i < count; i++) {
            aniso_verify_result_free(out[i]);
            out[i] = NULL;
        }
    return st;
}

int
aniso_verify_samplers(aniso_sampler *const *s, size_t count, const aniso_verify_options *o,
                      aniso_verify_result **out)
{
    const aniso_verify_options **each = malloc((count ? count : 1) * sizeof *each);
    size_t i;
    int st;

    if (!each)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < count; i++)
        each[i] = o;
    st = verify_samplers(s, count, each, out);
    free(each);
    return st;
}

/* Put "head (old reason)" into c->reason; truncating a long one is fine:
 * its start says the rule. */
static void
reason_prefix(aniso_verify_claim *c, const char *head)
{
    char big[2048];
    snprintf(big, sizeof big, "%s (%s)", head, c->reason);
    memcpy(c->reason, big, sizeof c->reason - 1);
    c->reason[sizeof c->reason - 1] = '\0';
}

/* The model integral of the measured profiles and the measurement agree
 * over the N both sweeps share: the model's slope lies in the measured
 * interval widened by the margin. */
static int
model_matches_measurement(const aniso_verify_claim *c)
{
    return isfinite(c->model_slope_common) && isfinite(c->slope_common)
           && isfinite(c->slope_common_ci[0]) && isfinite(c->slope_common_ci[1])
           && c->model_slope_common >= c->slope_common_ci[0] - c->tolerance
           && c->model_slope_common <= c->slope_common_ci[1] + c->tolerance;
}

aniso_verdict
aniso_verify_decide_claim(aniso_verify_claim *c, int rejected, double max_halfwidth)
{
    char head[640];
    aniso_verdict base = aniso_verify_decide(c->expected_slope, c->slope, c->slope_ci,
                                             c->slope_upper, c->tolerance, max_halfwidth,
                                             rejected, c->upper_bound, c->reason,
                                             sizeof c->reason);
    c->verdict = base;
    /* A spectrum claim's rate is the fitted monomial model's; where that
     * model is shown (per N, with numbers) not to describe the sampler,
     * its rate is not the sampler's: neither a PASS nor a FAIL of it means
     * anything about the sampler.  The measurement's own decision stays in
     * the reason, so a rejection is visible.  Published and user rates do
     * not come from the model: for them this finding explains nothing. */
    if (!strcmp(c->source, "spectrum") && c->model_applies == 0) {
        const char *note = c->model_applies_note, *pre = "model does not apply: ";
        if (!strncmp(note, pre, strlen(pre)))
            note += strlen(pre);
        if (isfinite(c->expected_slope))
            snprintf(head, sizeof head, "model does not apply: %s; the symbolic rate %s is not "
                     "this sampler's (measured %.3f [%.3f, %.3f] %s)", note, c->rate_text,
                     c->slope, c->slope_ci[0], c->slope_ci[1],
                     base == ANISO_VERDICT_FAIL ? "REJECTS it" : base == ANISO_VERDICT_PASS
                     ? "would PASS" : "is inconclusive");
        else
            snprintf(head, sizeof head, "model does not apply: %s; no symbolic rate", note);
        reason_prefix(c, head);
        return c->verdict = ANISO_VERDICT_NOMODEL;
    }
    /* A slope that does not describe the sweep pins no rate: no PASS, and
     * no demotion of a FAIL that rests on comparing slopes. */
    if (c->lack_of_fit) {
        if (base == ANISO_VERDICT_PASS) {
            snprintf(head, sizeof head, "lack of fit: ln variance is not a line over the sweep "
                     "(reduced chi^2 %.3g, p %.2g): compare per N with the predictions; the "
                     "slope's PASS is withheld", c->chi2_red, c->lof_p);
            reason_prefix(c, head);
            return c->verdict = ANISO_VERDICT_INCONCLUSIVE;
        }
        if (base == ANISO_VERDICT_FAIL) {
            snprintf(head, sizeof head, "FAIL; lack of fit too (reduced chi^2 %.3g, p %.2g): "
                     "compare per N", c->chi2_red, c->lof_p);
            reason_prefix(c, head);
        }
        return base;
    }
    if (base != ANISO_VERDICT_FAIL)
        return base;
    /* Rejected at the measured N, but the rate holds far out in a model
     * whose agreement with the measurement at the measured N was itself
     * tested (per N, and by slope where the model integral exists). */
    if (c->asymptotic_holds && c->asymptotic_pre && c->model_applies == 1
        && (!isfinite(c->model_slope_common) || model_matches_measurement(c))) {
        snprintf(head, sizeof head, "PREASYMPTOTIC rule: rejected at the measured N (slope "
                 "%.3f [%.3f, %.3f], Holm p %.2g), but holds asymptotically in the model (local "
                 "slope %.3f at N = 2^40); the measured range is pre-asymptotic (local slope "
                 "%.3f at N = %.0f); the model agrees with the measurement there (per N%s)",
                 c->slope, c->slope_ci[0], c->slope_ci[1], c->p_holm, c->asymptotic_slope,
                 c->asymptotic_local, c->n_hi,
                 isfinite(c->model_slope_common) ? " and by slope over the common N" : "");
        reason_prefix(c, head);
        return c->verdict = ANISO_VERDICT_PREASYMPTOTIC;
    }
    /* The symbolic rate rests on the monomial law.  When, over the same
     * N, the measured profiles integrate to the measured slope while the
     * symbolic rate is elsewhere, the measurement refutes the symbolic
     * step, not the sampler: a finding about the theory, shown as such.
     * Anything else stays a FAIL. */
    if (!strcmp(c->source, "spectrum") && c->model_disagrees && model_matches_measurement(c)) {
        snprintf(head, sizeof head, "THEORY rule: the symbolic rate %.3f is rejected, but over "
                 "N = %.0f..%.0f the measured profiles integrate to %.3f, within the measured "
                 "%.3f [%.3f, %.3f] +- %.2g: the monomial law, not the sampler, is refuted",
                 c->expected_slope, c->common_n[0], c->common_n[1], c->model_slope_common,
                 c->slope_common, c->slope_common_ci[0], c->slope_common_ci[1], c->tolerance);
        reason_prefix(c, head);
        return c->verdict = ANISO_VERDICT_THEORY;
    }
    return base;
}

size_t
aniso_verify_hidden_discrepancies(const aniso_verify_result *r, char *text, size_t text_size)
{
    size_t i, n = 0;
    if (text && text_size)
        text[0] = '\0';
    for (i = 0; i < r->nclaims; i++) {
        const aniso_verify_claim *c = &r->claims[i];
        double half = (c->slope_ci[1] - c->slope_ci[0]) / 2.0;
        /* A bound O(N^-p) is contradicted only by a shallower slope: cmj's
         * N^-3 on the Gaussian is no discrepancy with O(N^-2). */
        double gap = c->upper_bound ? c->slope - c->expected_slope
                                    : fabs(c->expected_slope - c->slope);
        if (!(isfinite(gap) && isfinite(half)) || gap <= 2.0 * half || gap <= 0.25)
            continue;
        if (c->verdict != ANISO_VERDICT_PASS && c->verdict != ANISO_VERDICT_INCONCLUSIVE)
            continue;
        if (n++ == 0 && text && text_size)
            snprintf(text, text_size, "%s, %s claim %s on %s: predicted %.3f, measured %.3f "
                     "+- %.3f, verdict %s", r->sampler, c->source, c->rate_text, c->label,
                     c->expected_slope, c->slope, half, aniso_verify_verdict_name(c->verdict));
    }
    return n;
}

size_t
aniso_verify_holm(aniso_verify_result *const *results, size_t count, double alpha,
                  double max_halfwidth)
{
    size_t m = 0, i, j, k = 0;
    double *p, *adj;
    int *rej;

    for (i = 0; i < count; i++)
        m += results[i]->nclaims;
    if (m == 0)
        return 0;
    p = malloc(m * sizeof *p);
    adj = malloc(m * sizeof *adj);
    rej = calloc(m, sizeof *rej);
    if (!p || !adj || !rej) {
        free(p);
        free(adj);
        free(rej);
        return 0;
    }
    for (i = 0; i < count; i++)
        for (j = 0; j < results[i]->nclaims; j++)
            p[k++] = results[i]->claims[j].p_value;
    aniso_verify_holm_reject(p, m, alpha, rej, adj);
    k = 0;
    for (i = 0; i < count; i++)
        for (j = 0; j < results[i]->nclaims; j++, k++) {
            aniso_verify_claim *c = &results[i]->claims[j];
            c->p_holm = adj[k];
            aniso_verify_decide_claim(c, rej[k], max_halfwidth);
        }
    free(p);
    free(adj);
    free(rej);
    return m;
}

void
aniso_verify_result_free(aniso_verify_result *r)
{
    size_t i;
    if (!r)
        return;
    for (i = 0; i < r->ndirections; i++)
        direction_clear(&r->directions[i]);
    free(r->directions);
    for (i = 0; i < r->nsweeps; i++)
        aniso_variance_result_free(r->sweeps[i]);
    free(r->sweeps);
    free(r->sweep_label);
    free(r->claims);
    free(r);
}

/* ---- the user's claims ------------------------------------------------------ */

int
aniso_verify_claim_parse(const char *text, aniso_verify_user_claim *c)
{
    char buf[128], *p, *colon, *e, num[48];
    size_t len, i;
    int bound = 0, paren = 0;

    memset(c, 0, sizeof *c);
    if (strlen(text) >= sizeof buf || strlen(text) >= sizeof c->text)
        return aniso_error(ANISO_EINVAL, "claim '%.40s...': too long", text);
    snprintf(c->text, sizeof c->text, "%s", text);
    snprintf(buf, sizeof buf, "%s", text);
    colon = strchr(buf, ':');
    if (!colon)
        return aniso_error(ANISO_EINVAL, "claim '%s': expected 'INTEGRAND: RATE', e.g. "
                           "'disk: O(N^-1.5)'", text);
    *colon = '\0';
    /* The key, trimmed. */
    for (p = buf; *p == ' '; p++)
        ;
    for (e = p + strlen(p); e > p && e[-1] == ' '; e--)
        *--e = '\0';
    if (!*p || strlen(p) >= sizeof c->key)
        return aniso_error(ANISO_EINVAL, "claim '%s': no integrand before ':'", text);
    snprintf(c->key, sizeof c->key, "%s", p);
    for (p = colon + 1; *p == ' '; p++)
        ;
    if (!strncmp(p, "O(", 2)) {
        bound = 1;
        paren = 1;
        p += 2;
    } else if (!strncmp(p, "Theta(", 6)) {
        paren = 1;
        p += 6;
    }
    if (strncmp(p, "N^-", 3))
        return aniso_error(ANISO_EINVAL, "claim '%s': the rate must read N^-P, O(N^-P) or "
                           "Theta(N^-P)", text);
    p += 3;
    for (len = 0; p[len] && (strchr("0123456789./", p[len])) && len + 1 < sizeof num; len++)
        num[len] = p[len];
    num[len] = '\0';
    if (!len || aniso_rate_parse_rational(num, &c->rate.p_num, &c->rate.p_den) != 0
        || c->rate.p_num <= 0)
        return aniso_error(ANISO_EINVAL, "claim '%s': exponent '%s' is not a positive number "
                           "or fraction", text, num);
    p += len;
    while (*p == ' ')
        p++;
    if (!strncmp(p, "log N", 5)) {
        c->rate.q = 1;
        p += 5;
    } else if (!strncmp(p, "(log N)^", 8)) {
        long q = strtol(p + 8, &e, 10);
        if (e == p + 8 || q < 1 || q > 8)
            return aniso_error(ANISO_EINVAL, "claim '%s': bad log power", text);
        c->rate.q = (int) q;
        p = e;
    }
    while (*p == ' ')
        p++;
    if (paren) {
        if (*p != ')')
            return aniso_error(ANISO_EINVAL, "claim '%s': missing ')'", text);
        p++;
    }
    for (i = 0; p[i] == ' '; i++)
        ;
    if (p[i])
        return aniso_error(ANISO_EINVAL, "claim '%s': unexpected '%s' after the rate", text,
                           p + i);
    c->rate.p = (double) c->rate.p_num / (double) c->rate.p_den;
    c->rate.exact = 1;
    c->rate.regime = "claimed";
    c->upper_bound = bound;
    return ANISO_SUCCESS;
}

int
aniso_verify_samplers_each(aniso_sampler *const *s, size_t count,
                           const aniso_verify_options *const *o, aniso_verify_result **out)
{
    return verify_samplers(s, count, o, out);
}
