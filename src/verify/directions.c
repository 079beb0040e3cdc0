/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* directions.c: verify's direction measurement: the profiles of every
 * direction a claim needs over the profile N sweep, b_k and c_k at the
 * largest N, the growths c_k and g_k over the sweep, and the exponents
 * snapped for the symbolic rate (aniso_dirmodel_snap). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include "../core/error.h"
#include "../spectrum/fit.h"
#include "../spectrum/profile.h"
#include "../spectrum/sweep.h"
#include "../theory/dirmodel.h"
#include "verify_impl.h"
#define PROFILE_SWEEP_MAX 64

void
vfy_direction_clear(aniso_verify_direction *d)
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
            vfy_direction_clear(d);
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
long
vfy_dirset_add(dirset *ds, const dirspec *spec)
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
int
vfy_profile_sweep_n(aniso_sampler *s, const aniso_verify_options *o, const char *name,
                    size_t *nv, size_t *nsweep)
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
    so->fit.level = o->rules.confidence;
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
                 double growth_zero, aniso_verify_direction *d)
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
        d->g_used = aniso_dirmodel_snap(ANISO_DIRMODEL_G, d->g_k, d->g_k_ci, growth_zero, NULL);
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
    double b = aniso_dirmodel_snap(ANISO_DIRMODEL_B, d->b_k, d->b_k_ci, 0.0, &d->b_snapped);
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
        d->c_used = aniso_dirmodel_snap(ANISO_DIRMODEL_C, d->c_k, d->c_k_ci, 0.0, &d->c_snapped);
        d->c_undetermined = !isfinite(d->c_used);
        if (d->c_used < 0.0) /* a knee that does not grow gives no gain */
            d->c_used = 0.0;
    }
}

/* Direction i's exponents: b_k and the knee from the fit at the sweep's
 * largest N, the growths over the whole sweep. */
static void
direction_fit(const aniso_profile_sweep *sw, size_t i, const size_t *nv, size_t nsweep,
              double confidence, double growth_zero, aniso_verify_direction *d)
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
    direction_growth(sw, i, confidence, growth_zero, d);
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
        d->c_used = aniso_dirmodel_snap(ANISO_DIRMODEL_C, pooled, pci, 0.0, &d->c_snapped);
        d->c_undetermined = !isfinite(d->c_used);
        if (d->c_used < 0.0)
            d->c_used = 0.0;
    }
}

/* Measure every direction of ds: profiles at each N of the sweep, fits,
 * growth (the library's profile sweep, aniso_profile_sweep). */
int
vfy_measure_directions(aniso_sampler *s, const aniso_verify_options *o, dirset *ds,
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
    if ((st = vfy_profile_sweep_n(s, o, name, nv, &nsweep)))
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
            direction_fit(sw, i, nv, nsweep, o->rules.confidence, o->rules.growth_zero,
                          &ds->dirs[i]);
        pool_cone_growth(ds, o->rules.confidence);
    }
    aniso_profile_sweep_free(sw);
    return st;
}

