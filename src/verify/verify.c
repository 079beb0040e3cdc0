/* verify.c: claims, predictions and verdicts for a sampler (see verify.h). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_cdf.h>

#include "../core/error.h"
#include "../spectrum/fit.h"
#include "integrand.h"
#include "../theory/model.h"
#include "../spectrum/profile.h"
#include "../theory/rate.h"
#include "verify.h"
#include "modelcheck.h"   /* issue 11 (model) */

const char *
aniso_verdict_name(aniso_verdict v)
{
    switch (v) {
    case ANISO_VERDICT_PASS: return "PASS";
    case ANISO_VERDICT_FAIL: return "FAIL";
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

/* ---- verdict logic ------------------------------------------------------- */

double
aniso_verify_p_value(double expected, double slope, const double ci[2], double tolerance,
                     double confidence, int upper_bound)
{
    double z = gsl_cdf_ugaussian_Pinv(0.5 + confidence / 2.0);
    double se = (ci[1] - ci[0]) / (2.0 * z);
    /* A bound N^-p is contradicted only by a shallower slope (one-sided). */
    double excess = upper_bound ? slope - expected - tolerance
                                : fabs(slope - expected) - tolerance;
    if (!isfinite(se) || se <= 0.0 || !isfinite(slope) || !isfinite(expected))
        return 1.0;
    if (excess <= 0.0)
        return 1.0;
    return (upper_bound ? 1.0 : 2.0) * gsl_cdf_ugaussian_Q(excess / se);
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
    double dist = fabs(slope - expected);

    if (!isfinite(expected)) {
        snprintf(reason, reason_size, "no symbolic prediction (the monomial law does not apply)");
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    if (!isfinite(slope) || !isfinite(half)) {
        snprintf(reason, reason_size, "no slope could be fitted (too few N with a positive variance)");
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    if (half > max_halfwidth) {
        snprintf(reason, reason_size, "interval half-width %.3f exceeds %.3f: more realisations "
                 "or a longer sweep needed", half, max_halfwidth);
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    if (dist <= half + tolerance) {
        snprintf(reason, reason_size, "slope %.3f within %.3f (half-width) + %.3f (tolerance) of "
                 "%.3f", slope, half, tolerance, expected);
        return ANISO_VERDICT_PASS;
    }
    if (upper_bound && slope < expected) {
        snprintf(reason, reason_size, "slope %.3f is steeper than the bound %.3f: the upper "
                 "bound O(N^%.3f) holds (the sampler converges faster)", slope, expected,
                 expected);
        return ANISO_VERDICT_PASS;
    }
    /* Outside.  A sweep still in its transient would make any claim look
     * wrong: compare the upper half of the sweep with the whole. */
    if (isfinite(slope_upper) && fabs(slope_upper - slope) > tolerance + half
        && fabs(slope_upper - expected) < dist) {
        snprintf(reason, reason_size, "slope %.3f is %.3f from %.3f, but the upper half of the "
                 "sweep gives %.3f: not yet asymptotic", slope, dist, expected, slope_upper);
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    if (!rejected) {
        snprintf(reason, reason_size, "slope %.3f is %.3f from %.3f (beyond half-width %.3f + "
                 "tolerance %.3f) but not significant after the Holm correction",
                 slope, dist, expected, half, tolerance);
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    snprintf(reason, reason_size, "slope %.3f is %.3f from %.3f: beyond half-width %.3f + "
             "tolerance %.3f, significant after the Holm correction", slope, dist, expected,
             half, tolerance);
    return ANISO_VERDICT_FAIL;
}

/* ---- direction measurements -------------------------------------------- */

typedef struct {
    int lattice;
    long dir[8];
    size_t dir_len;
    double angle, half_angle;
} dirspec;

/* The integer nearest x when it lies inside [lo - 0.05, hi + 0.05] and
 * within 0.35 of x; x itself otherwise.  The symbolic rate wants the exact
 * exponent the interval supports. */
static double
snap_b(double x, const double ci[2])
{
    double lo = isfinite(ci[0]) ? ci[0] : x, hi = isfinite(ci[1]) ? ci[1] : x;
    double k = floor(x + 0.5);
    /* Only when the interval (widened by 0.05) singles out one integer
     * near x: otherwise the fitted value itself is the honest input. */
    if (k >= lo - 0.05 && k <= hi + 0.05 && fabs(k - x) <= 0.35
        && !(k - 1 >= lo - 0.05) && !(k + 1 <= hi + 0.05))
        return k < 0 ? 0 : k;
    return x < 0 ? 0 : x;
}

/* The simple fraction a growth exponent most likely is, when its interval
 * (widened by 0.02) contains exactly one of the candidates; otherwise the
 * fitted value (an interval that holds both 1/3 and 1/2 cannot say which). */
static double
snap_c(double x, const double ci[2])
{
    static const double cand[] = { 0.25, 1.0 / 3.0, 0.5, 2.0 / 3.0, 0.75, 1.0 };
    double lo = isfinite(ci[0]) ? ci[0] : x, hi = isfinite(ci[1]) ? ci[1] : x;
    double pick = x;
    size_t i, inside = 0;
    for (i = 0; i < sizeof cand / sizeof cand[0]; i++)
        if (cand[i] >= lo - 0.02 && cand[i] <= hi + 0.02 && fabs(cand[i] - x) <= 0.1) {
            pick = cand[i];
            inside++;
        }
    return inside == 1 ? pick : x;
}

typedef struct {
    aniso_verify_direction *dirs;
    size_t ndirs, cap;
    dirspec *specs;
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

/* Index of spec in the set, adding it (unmeasured) when new. */
static long
dirset_add(dirset *ds, const dirspec *spec)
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
        d->lattice = spec->lattice;
        d->dir_len = spec->dir_len;
        memcpy(d->dir, spec->dir, sizeof d->dir);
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

static double *
dup_array(const double *x, size_t n)
{
    double *y = malloc((n ? n : 1) * sizeof *y);
    if (y && n)
        memcpy(y, x, n * sizeof *y);
    return y;
}

/* Measure every direction of ds: profiles at each N of the sweep, fits,
 * growth. */
static int
measure_directions(aniso_sampler *s, const aniso_verify_options *o, dirset *ds,
                   const char *name)
{
    size_t nv[16], nsweep, k, i;
    aniso_profile_fit *fits = NULL;
    int st = ANISO_SUCCESS;
    aniso_fit_options fo = aniso_fit_options_default();
    aniso_profile_options po = aniso_profile_options_default();
    int det = aniso_sampler_is_deterministic(s);
    size_t R = det ? 1 : o->profile_realizations;
    size_t Rmax = aniso_sampler_max_realizations(s);

    /* A user's point files have what they have. */
    if (Rmax && R > Rmax)
        R = Rmax;

    /* In 4-D the knees sit at N^(1/4): a line profile needs larger N before
     * its low band holds enough frequencies to fit (lines are cheap). */
    nsweep = aniso_sampler_n_sweep(s, o->profile_n_min,
                                   aniso_sampler_dim(s) >= 4 ? 4 * o->profile_n_max
                                                             : o->profile_n_max,
                                   o->profile_ratio, nv, 16);
    if (nsweep < 2)
        return aniso_error(ANISO_EINVAL, "sampler '%s' has fewer than 2 valid N in %zu..%zu "
                           "for the profile sweep", name, o->profile_n_min, o->profile_n_max);
    fits = calloc(ds->ndirs * nsweep, sizeof *fits);
    if (!fits)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    fo.bootstrap = 100;
    fo.seed = o->seed;
    fo.deterministic = det;
    fo.level = o->confidence;

    for (k = 0; k < nsweep && !st; k++) {
        aniso_pointset *ps = NULL;
        double angles[16], half = 0.0;
        size_t ncone = 0, cone_idx[16];

        if (o->progress)
            o->progress(o->progress_ctx, name, "spectrum profiles",
                        0.3 * (double) k / (double) nsweep);
        st = aniso_sampler_generate(s, nv[k], R, o->seed, &ps);
        if (st)
            break;
        for (i = 0; i < ds->ndirs; i++)
            if (!ds->specs[i].lattice && ncone < 16) {
                angles[ncone] = ds->specs[i].angle;
                half = ds->specs[i].half_angle;
                cone_idx[ncone++] = i;
            }
        if (ncone) {
            aniso_profile *cp[16];
            aniso_profile_options co = po;
            co.half_angle = half;
            st = aniso_profile_cones(ps, angles, ncone, &co, cp);
            for (i = 0; i < ncone && !st; i++) {
                aniso_verify_direction *d = &ds->dirs[cone_idx[i]];
                st = aniso_fit_profile(cp[i], &fo, &fits[cone_idx[i] * nsweep + k]);
                d->nbins[k] = cp[i]->nbins;
                d->rho[k] = dup_array(cp[i]->rho, cp[i]->nbins);
                d->mean[k] = dup_array(cp[i]->mean, cp[i]->nbins);
            }
            if (!st)
                for (i = 0; i < ncone; i++)
                    aniso_profile_free(cp[i]);
        }
        for (i = 0; i < ds->ndirs && !st; i++) {
            aniso_profile *lp = NULL;
            aniso_verify_direction *d = &ds->dirs[i];
            if (!ds->specs[i].lattice)
                continue;
            st = aniso_profile_line(ps, ds->specs[i].dir, &po, &lp);
            if (st)
                break;
            st = aniso_fit_profile(lp, &fo, &fits[i * nsweep + k]);
            d->nbins[k] = lp->nbins;
            d->rho[k] = dup_array(lp->rho, lp->nbins);
            d->mean[k] = dup_array(lp->mean, lp->nbins);
            d->jmax[k] = lp->jmax;
            d->line[k] = dup_array(lp->line, lp->jmax + 1);
            aniso_profile_free(lp);
        }
        aniso_pointset_free(ps);
    }

    for (i = 0; i < ds->ndirs && !st; i++) {
        aniso_verify_direction *d = &ds->dirs[i];
        const aniso_profile_fit *top = &fits[i * nsweep + nsweep - 1];
        double nvd[16];
        aniso_growth g;
        d->nsweep = nsweep;
        for (k = 0; k < nsweep; k++) {
            d->n[k] = nv[k];
            nvd[k] = (double) nv[k];
        }
        d->b_k = top->b_k;
        d->b_k_ci[0] = top->b_k_ci[0];
        d->b_k_ci[1] = top->b_k_ci[1];
        d->rho_k = top->rho_k;
        d->N_k = top->N_k;
        d->flat = top->flat;
        {
            /* A lattice or a net has P = 0 (to rounding) below its first
             * peak: count the vanishing bins of the lower quarter. */
            size_t kk = nsweep - 1, b, low = 0, zero = 0;
            double rmax = d->nbins[kk] ? d->rho[kk][d->nbins[kk] - 1] : 0.0;
            for (b = 0; b < d->nbins[kk]; b++)
                if (d->rho[kk][b] <= rmax / 4.0) {
                    low++;
                    zero += d->mean[kk][b] < 1e-9;
                }
            d->zero_region = !isfinite(d->b_k) || (low > 0 && 2 * zero > low);
        }
        d->c_k = d->c_k_ci[0] = d->c_k_ci[1] = NAN;
        /* issue 11 (model): gamma_k and its growth over the sweep. */
        d->gamma_k = top->gamma_k;
        d->g_k = d->g_k_ci[0] = d->g_k_ci[1] = NAN;
        d->g_used = 0.0;
        if (aniso_fit_gamma_growth(nvd, &fits[i * nsweep], nsweep, o->confidence, &g) == 0) {
            d->g_k = g.c_k;
            d->g_k_ci[0] = g.c_k_ci[0];
            d->g_k_ci[1] = g.c_k_ci[1];
            d->g_used = aniso_modelcheck_snap_growth(d->g_k, d->g_k_ci);
        } else
            aniso_error_clear();
        if (!d->flat && aniso_fit_growth(nvd, &fits[i * nsweep], nsweep, o->confidence, &g) == 0) {
            d->c_k = g.c_k;
            d->c_k_ci[0] = g.c_k_ci[0];
            d->c_k_ci[1] = g.c_k_ci[1];
        }
        if (d->flat || !isfinite(d->c_k)) {
            /* A flat profile has no knee to grow: the rate is N^-1 whatever c. */
            d->b_used = 0.0;
            d->c_used = 0.0;
        } else {
            d->b_used = snap_b(d->b_k, d->b_k_ci);
            d->c_used = snap_c(d->c_k, d->c_k_ci);
            if (d->c_used < 0.0) /* a knee that does not grow gives no gain */
                d->c_used = 0.0;
        }
    }
    if (!st) {
        /* The minimum over four noisy cone estimates of c_k is biased low
         * (an isotropic jitter would come out N^-4/3 whenever one cone
         * lands near 1/3).  When every cone's interval holds the pooled
         * (inverse-variance weighted) growth, the cones share one c: use it
         * for all of them. */
        double sw = 0.0, swc = 0.0, pooled, se, pci[2];
        size_t ncones = 0, agree = 0;
        const double z = 1.959963984540054;
        for (i = 0; i < ds->ndirs; i++) {
            const aniso_verify_direction *d = &ds->dirs[i];
            double sd = (d->c_k_ci[1] - d->c_k_ci[0]) / (2.0 * z);
            if (d->lattice || d->flat || !isfinite(d->c_k) || !(sd > 0))
                continue;
            sw += 1.0 / (sd * sd);
            swc += d->c_k / (sd * sd);
            ncones++;
        }
        if (ncones >= 2) {
            pooled = swc / sw;
            se = 1.0 / sqrt(sw);
            for (i = 0; i < ds->ndirs; i++) {
                const aniso_verify_direction *d = &ds->dirs[i];
                if (d->lattice || d->flat || !isfinite(d->c_k))
                    continue;
                agree += pooled >= d->c_k_ci[0] - 0.02 && pooled <= d->c_k_ci[1] + 0.02;
            }
            if (agree == ncones) {
                pci[0] = pooled - z * se;
                pci[1] = pooled + z * se;
                for (i = 0; i < ds->ndirs; i++) {
                    aniso_verify_direction *d = &ds->dirs[i];
                    if (d->lattice || d->flat || !isfinite(d->c_k))
                        continue;
                    d->c_used = snap_c(pooled, pci);
                    if (d->c_used < 0.0)
                        d->c_used = 0.0;
                }
            }
        }
    }
    for (i = 0; i < ds->ndirs * nsweep; i++)
        aniso_profile_fit_clear(&fits[i]);
    free(fits);
    return st;
}

static void
direction_clear(aniso_verify_direction *d)
{
    size_t k;
    for (k = 0; k < 16; k++) {
        free(d->rho[k]);
        free(d->mean[k]);
        free(d->line[k]);
    }
}

/* ---- claims ---------------------------------------------------------------- */

/* A published expectation: sampler, integrand label prefix, p, tolerance,
 * note. */
typedef struct {
    const char *sampler;
    const char *claim;      /* key: "disk", "gaussian", "step", "ball", "lf", "lf-sheared",
                             * "gaussian4" */
    long p_num, p_den;
    int q;
    double tolerance;
    const char *note;
} published;

static const published published_rates[] = {
    { "random", "disk", 1, 1, 0, 0.1, "i.i.d. sampling: Var = sigma^2/N" },
    { "random", "gaussian", 1, 1, 0, 0.1, "i.i.d. sampling: Var = sigma^2/N" },
    { "random", "step", 1, 1, 0, 0.1, "i.i.d. sampling: Var = sigma^2/N" },
    { "jitter", "disk", 3, 2, 0, 0.1, "Pilleboue et al. 2015: jitter worst case N^-(1+1/d)" },
    { "jitter", "gaussian", 2, 1, 0, 0.1, "Pilleboue et al. 2015: jitter best case N^-(1+2/d)" },
    { "jitter", "step", 3, 2, 0, 0.1, "the axis has sqrt(N) strata: N^-1 N_k^-1" },
    { "jitter", "ball", 4, 3, 0, 0.1, "Pilleboue et al. 2015: N^-(1+1/d), d = 3" },
    { "nrooks", "disk", 1, 1, 0, 0.1, "Singh & Jarosz 2017: flat off the axes gives N^-1" },
    { "nrooks", "gaussian", 1, 1, 0, 0.1, "Singh & Jarosz 2017: flat off the axes gives N^-1" },
    { "nrooks", "step", 2, 1, 0, 0.15, "the axis has N strata (Stein 1987: LHS removes additive parts)" },
    { "multijitter", "disk", 3, 2, 0, 0.1, "Singh & Jarosz 2017: the sqrt(N) off-axis strata dominate" },
    { "multijitter", "gaussian", 2, 1, 0, 0.15, "sqrt(N) off-axis strata, b = 2" },
    { "multijitter", "step", 2, 1, 0, 0.15, "N strata along the axes" },
    { "cmj", "disk", 3, 2, 0, 0.1, "Singh & Jarosz 2017: the sqrt(N) off-axis strata dominate" },
    { "cmj", "gaussian", 2, 1, 0, 0.15, "sqrt(N) off-axis strata, b = 2" },
    { "cmj", "step", 2, 1, 0, 0.15, "N strata along the axes" },
    { "sobol-owen", "disk", 3, 2, 0, 0.15, "empirical for scrambled nets with edges (He & Wang 2015: about N^-(1+1/(2d-1)))" },
    { "sobol-owen", "gaussian", 3, 1, 1, 0.35, "Owen 1997: N^-3 (log N)^(d-1) for smooth integrands" },
    { "stratified4d", "gaussian4", 3, 2, 0, 0.1, "Pilleboue et al. 2015: jitter best case N^-(1+2/d), d = 4" },
    { "stratified4d", "lf", 3, 2, 0, 0.15, "4-D jitter: N^(1/4) strata along every direction" },
    { "stratified4d", "lf-sheared", 3, 2, 0, 0.15, "XY projection: N^(1/4) strata per axis" },
    { "stratified2d", "lf", 1, 1, 0, 0.15, "Singh & Jarosz 2017: XU is decorrelated by the shuffle" },
    { "stratified2d", "lf-sheared", 2, 1, 0, 0.15, "Singh & Jarosz 2017: shear aligns the integrand with XY (sqrt(N) strata)" },
    { "multijitter-shuffled", "lf", 1, 1, 0, 0.15, "Singh & Jarosz 2017: XU is decorrelated by the shuffle" },
    { "multijitter-shuffled", "lf-sheared", 2, 1, 0, 0.15, "Singh & Jarosz 2017: shear aligns the integrand with XY" },
    { "cmj-shuffled", "lf", 1, 1, 0, 0.15, "Singh & Jarosz 2017: XU is decorrelated by the shuffle" },
    { "cmj-shuffled", "lf-sheared", 2, 1, 0, 0.15, "Singh & Jarosz 2017: shear aligns the integrand with XY" },
    { NULL, NULL, 0, 0, 0, 0, NULL }
};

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

/* Slope of the model variance over the profile sweep; NaN with a note when
 * there is no model for this claim. */
static double
model_slope(const claimspec *cs, const aniso_verify_result *r, char *note, size_t note_size)
{
    const aniso_verify_direction *d0 = &r->directions[cs->dir_index[0]];
    size_t nsweep = d0->nsweep, k, i;
    double nv[16], var[16];
    aniso_slope sl;
    aniso_model_spectrum *pf = NULL;

    if (cs->line_claim && cs->step_len == 2) {
        for (k = 0; k < nsweep; k++) {
            if (!d0->line[k])
                goto none;
            nv[k] = (double) d0->n[k];
            var[k] = step_line_variance(d0->line[k], d0->jmax[k], d0->n[k]);
        }
        snprintf(note, note_size, "exact lattice-line sum (1/N) sum_odd j P(j)/(pi j)^2 of the "
                 "measured line spectrum, N = %zu..%zu", d0->n[0], d0->n[nsweep - 1]);
    } else if (!strcmp(cs->integrand, "disk") || (!strcmp(cs->integrand, "gaussian")
                                                && cs->d_rate == 2 && !cs->line_claim)) {
        if (!strcmp(cs->integrand, "disk"))
            aniso_model_spectrum_disk(0.25, &pf);
        else {
            double sg = 0.1, c2 = 2.0 * M_PI * sg * sg;
            aniso_model_spectrum_gaussian(c2 * c2, 4.0 * M_PI * M_PI * sg * sg, &pf);
        }
        if (!pf)
            goto none;
        for (k = 0; k < nsweep; k++) {
            aniso_model_cone cones[8];
            aniso_model_profile *prof[8];
            size_t nc = 0;
            double abserr;
            int st = 0;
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
            nv[k] = (double) d0->n[k];
            if (!st)
                st = aniso_model_variance_d(cones, nc, pf, 2, nv[k], &var[k], &abserr);
            for (i = 0; i < nc; i++)
                aniso_model_profile_free(prof[i]);
            if (st) {
                aniso_model_spectrum_free(pf);
                goto none;
            }
        }
        aniso_model_spectrum_free(pf);
        snprintf(note, note_size, "polar integral of the measured cone profiles times the %s "
                 "spectrum (model.h), N = %zu..%zu", cs->integrand, d0->n[0], d0->n[nsweep - 1]);
    } else {
        goto none;
    }
    if (aniso_fit_loglog(nv, var, NULL, nsweep, 0.95, 1, &sl) == 0)
        return sl.slope;
none:
    snprintf(note, note_size, "no spectrum model for %s in %u-D", cs->integrand, cs->d_rate);
    return NAN;
}

static int
run_claims(aniso_sampler *s, const aniso_verify_options *o, const claimspec *specs,
           size_t nspec, aniso_verify_result *r)
{
    size_t c, i;
    int st = ANISO_SUCCESS;
    const char *name = aniso_sampler_name(s);
    size_t squares[64], nsq = 0;

    /* Correlated multi-jitter fills its m x n cells exactly only at N = m n;
     * at other N the columns are uneven and the variance jumps between
     * neighbouring N, which a power-of-two sweep mixes into one slope.
     * Sweep it over squares. */
    if (!strncmp(name, "cmj", 3)) {
        double m;
        for (m = ceil(sqrt((double) o->n_min)); m * m <= (double) o->n_max && nsq < 64;
             m = ceil(m * sqrt(o->n_ratio > 1.1 ? o->n_ratio : 2.0))) {
            size_t v = (size_t) (m * m);
            if (nsq == 0 || v > squares[nsq - 1])
                squares[nsq++] = v;
        }
    }

    for (c = 0; c < nspec && !st; c++) {
        const claimspec *cs = &specs[c];
        aniso_integrand *f = NULL;
        aniso_variance_options vo;
        aniso_variance_result *vr = NULL;
        aniso_verify_claim *cl;
        aniso_rate_direction rd[8];
        size_t dominant = 0, k;
        const published *pub;
        double upper_lo;
        aniso_variance_fit upper;

        if (cs->skip)   /* issue 11 (model) */
            continue;
        if (o->progress)
            o->progress(o->progress_ctx, name, cs->label, 0.3 + 0.7 * (double) c / (double) nspec);
        st = aniso_integrand_alloc(cs->integrand, &cs->params, &f);
        if (st)
            break;
        aniso_variance_options_default(&vo);
        vo.n_min = o->n_min;
        vo.n_max = o->n_max;
        vo.n_ratio = o->n_ratio;
        if (nsq) {
            vo.n_list = squares;
            vo.n_count = nsq;
        }
        vo.realizations = o->realizations;
        vo.seed = o->seed;
        vo.predict_max_n = o->predict_max_n;
        /* The prediction is shown beside the measurement, not used for the
         * verdict: a smaller pair budget keeps --all quick. */
        vo.predict_pairs = (double) (1 << 20);
        vo.confidence = o->confidence;
        vo.shear_set = cs->sheared;
        vo.shear = cs->shear;
        st = aniso_variance_sweep(s, f, &vo, &vr);
        /* issue 11 (model): the measurement must agree with the exact
         * identity from the same sets; if not, aniso is wrong (exit 4). */
        if (!st && (st = aniso_variance_identity_check(vr, 0.0)))
            aniso_variance_result_free(vr);
        if (st) {
            aniso_integrand_free(f);
            break;
        }
        if (r->nsweeps < 16) {
            aniso_variance_result **ns = realloc(r->sweeps, (r->nsweeps + 1) * sizeof *ns);
            if (!ns) {
                aniso_variance_result_free(vr);
                aniso_integrand_free(f);
                st = aniso_error(ANISO_ENOMEM, "out of memory");
                break;
            }
            r->sweeps = ns;
            snprintf(r->sweep_label[r->nsweeps], sizeof r->sweep_label[0], "%s", cs->label);
            r->sweeps[r->nsweeps++] = vr;
        }
        /* Slope over the upper half of the sweep (in log N), for the
         * asymptotic check. */
        upper_lo = sqrt(vr->fit.n_min * vr->fit.n_max);
        if (aniso_variance_refit(vr, 0, upper_lo, vr->fit.n_max, &upper) != 0
            || upper.points_used < 3)
            upper.slope = NAN;

        /* The spectrum claim. */
        if ((st = result_add_claim(r, &cl)))
            break;
        snprintf(cl->integrand, sizeof cl->integrand, "%s", cs->integrand);
        snprintf(cl->label, sizeof cl->label, "%s", cs->label);
        snprintf(cl->integrand_class, sizeof cl->integrand_class, "%s",
                 aniso_integrand_class_name(aniso_integrand_get_class(f)));
        snprintf(cl->source, sizeof cl->source, "spectrum");
        cl->sheared = cs->sheared;
        cl->shear = cs->shear;
        cl->sweep = (int) r->nsweeps - 1;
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
                                              &dominant);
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
                dominant = cs->ndir + dom2;
            }
        }
        if (st) {
            aniso_integrand_free(f);
            break;
        }
        /* A fitted (unsnapped) input gives a fraction with a large
         * denominator: that is a measured number, print it as one. */
        if (cl->rate.p_den > 24)
            cl->rate.exact = 0;
        aniso_rate_format(&cl->rate, cl->rate_text, sizeof cl->rate_text);
        cl->expected_slope = -cl->rate.p;
        for (k = 0; k < cs->ndir + cs->ndir2; k++)
            if (r->directions[k < cs->ndir ? cs->dir_index[k]
                                           : cs->dir_index2[k - cs->ndir]].zero_region)
                break;
        if (k < cs->ndir + cs->ndir2) {
            cl->expected_slope = NAN;
            cl->rate.p = NAN;
            snprintf(cl->rate_text, sizeof cl->rate_text, "none");
            snprintf(cl->rule, sizeof cl->rule, "the profile along %s vanishes below its first "
                     "peak (a lattice or net): no monomial law, no symbolic rate",
                     r->directions[k < cs->ndir ? cs->dir_index[k]
                                                : cs->dir_index2[k - cs->ndir]].label);
        } else {
            const aniso_verify_direction *d =
                &r->directions[dominant < cs->ndir ? cs->dir_index[dominant]
                                                   : cs->dir_index2[dominant - cs->ndir]];
            snprintf(cl->rule, sizeof cl->rule, "%s%s class; %s over %zu direction%s: dominant %s "
                     "(b_k = %.2f -> %g, c_k = %.3f -> %.3g; %s)",
                     cs->ndir2 ? "slower of edge (worst, 1 line) and texture (best); " : "",
                     aniso_rate_class_name(dominant < cs->ndir ? cs->cls : cs->cls2),
                     cs->ndir + cs->ndir2 > 1 ? "infimum" : "one line", cs->ndir + cs->ndir2,
                     cs->ndir + cs->ndir2 > 1 ? "s" : "",
                     d->label, d->b_k, d->b_used, d->c_k, d->c_used, cl->rate.regime);
        }
        cl->tolerance = o->tolerance + (cl->rate.q ? 0.05 : 0.0);
        cl->model_slope = model_slope(cs, r, cl->model_note, sizeof cl->model_note);
        cl->model_disagrees = isfinite(cl->model_slope) && isfinite(cl->expected_slope)
                              && fabs(cl->model_slope - cl->expected_slope) > cl->tolerance;
        cl->slope = vr->fit.slope;
        cl->slope_ci[0] = vr->fit.slope_lo;
        cl->slope_ci[1] = vr->fit.slope_hi;
        cl->slope_upper = upper.slope;
        cl->n_lo = vr->fit.n_min;
        cl->n_hi = vr->fit.n_max;
        cl->points = vr->fit.points_used;
        /* issue 11 (model): the claim checked far out in the fitted model. */
        {
            const aniso_verify_direction *dp[8];
            for (k = 0; k < cs->ndir; k++)
                dp[k] = &r->directions[cs->dir_index[k]];
            aniso_modelcheck_verify_claim(dp, cs->ndir, cs->cls, cs->d_rate, cl);
            aniso_modelcheck_verify_shape(dp, cs->ndir, cs->cls, cs->d_rate, vr, cl);
        }

        /* The published claim, where there is one. */
        for (pub = published_rates; o->theory_claims && pub->sampler; pub++) {
            aniso_verify_claim *tc, *sc;
            if (strcmp(pub->sampler, name) || strcmp(pub->claim, cs->key))
                continue;
            if ((st = result_add_claim(r, &tc)))
                break;
            sc = &r->claims[r->nclaims - 2];
            *tc = *sc;
            snprintf(tc->source, sizeof tc->source, "theory");
            /* Published rates are the papers' O() bounds. */
            tc->upper_bound = 1;
            tc->rate.p_num = pub->p_num;
            tc->rate.p_den = pub->p_den;
            tc->rate.q = pub->q;
            tc->rate.p = (double) pub->p_num / (double) pub->p_den;
            tc->rate.exact = 1;
            tc->rate.regime = "published";
            aniso_rate_format(&tc->rate, tc->rate_text, sizeof tc->rate_text);
            tc->expected_slope = -tc->rate.p;
            snprintf(tc->rule, sizeof tc->rule, "%s", pub->note);
            tc->tolerance = pub->tolerance;
            tc->model_slope = NAN;
            tc->model_disagrees = 0;
            snprintf(tc->model_note, sizeof tc->model_note, "-");
            {
                /* issue 11 (model): the published rate far out in the model. */
                const aniso_verify_direction *dp[8];
                for (k = 0; k < cs->ndir; k++)
                    dp[k] = &r->directions[cs->dir_index[k]];
                aniso_modelcheck_verify_claim(dp, cs->ndir, cs->cls, cs->d_rate, tc);
            }
            break;
        }
        aniso_integrand_free(f);
    }
    for (i = 0; i < r->nclaims; i++)
        r->claims[i].p_value = aniso_verify_p_value(r->claims[i].expected_slope,
                                                    r->claims[i].slope, r->claims[i].slope_ci,
                                                    r->claims[i].tolerance, o->confidence,
                                                    r->claims[i].upper_bound);
    return st;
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

    if (d == 2) {
        double a;
        claimspec *disk = &specs[nspec++], *gauss = &specs[nspec++], *step = &specs[nspec++];
        /* Four cones between the axes and the diagonals, each standing for
         * its 45-degree sector (and the antipode): the lattice lines 0, 45,
         * 90, 135 degrees are hairlines of measure zero, and a cone that
         * contains one mixes two laws (multi-jitter's axes have N strata,
         * the rest sqrt(N)), which no monomial fits. */
        for (a = 22.5; a < 180.0; a += 45.0) {
            dirspec c = cone(a, 15.0);
            long idx = dirset_add(&ds, &c);
            disk->dir_index[disk->ndir++] = idx;
            gauss->dir_index[gauss->ndir++] = idx;
        }
        {
            dirspec l = line2(1, 0), l2 = line2(0, 1), l3 = line2(1, 1);
            step->dir_index[step->ndir++] = dirset_add(&ds, &l);
            dirset_add(&ds, &l2);
            dirset_add(&ds, &l3);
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
        step->step_dir[0] = 1;
        step->step_len = 2;
        for (i = 0; i < nspec; i++)
            aniso_integrand_params_default(&specs[i].params);
        step->params.direction = step->step_dir;
        step->params.direction_len = 2;
    } else if (d == 3) {
        claimspec *ball = &specs[nspec++];
        long v[3][3] = { { 1, 0, 0 }, { 1, 1, 0 }, { 1, 1, 1 } };
        for (i = 0; i < 3; i++) {
            dirspec l = lineN(v[i], 3);
            ball->dir_index[ball->ndir++] = dirset_add(&ds, &l);
        }
        ball->key = "ball";
        ball->integrand = "ball";
        snprintf(ball->label, sizeof ball->label, "ball R=1/4 (worst)");
        ball->cls = ANISO_RATE_WORST;
        ball->d_rate = 3;
        aniso_integrand_params_default(&ball->params);
    } else if (d == 4) {
        long s2 = (long) llround(o.shear);
        /* issue 11 (model): a non-integer plane shear s is allowed; the
         * light field is then not periodic in (u, v), so the unsheared claim
         * has no lattice directions and is skipped, while sheared by s (shift,
         * then shear) it is exactly 2-D integration of T along (a, b, 0, 0). */
        int s_int = o.shear == floor(o.shear);
        claimspec *lf = &specs[nspec++], *lfs = &specs[nspec++], *g4 = &specs[nspec++];
        long v[4][4] = { { 1, 0, 0, 0 }, { 0, 0, 1, 0 }, { 1, 0, 1, 0 }, { 1, 1, 1, 1 } };
        for (i = 0; i < 4; i++) {
            dirspec l = lineN(v[i], 4);
            g4->dir_index[g4->ndir++] = dirset_add(&ds, &l);
        }
        /* L = T(x - s u, y - s v): unsheared, the estimator sees directions
         * (a, b, -s a, -s b); sheared by s, (a, b, 0, 0). */
        if (s_int && (st = add_plane_lines(&ds, -s2, lf)))
            goto fail;
        for (i = 0; i < nspec; i++)
            aniso_integrand_params_default(&specs[i].params);
        lf->key = "lf";
        lf->integrand = "lightfield";
        snprintf(lf->label, sizeof lf->label, "lightfield s=%ld, no shear", s2);
        lf->cls = ANISO_RATE_BEST;
        lf->d_rate = 2;
        lf->params.shear = (double) s2;
        if (!s_int) {
            snprintf(lf->label, sizeof lf->label, "lightfield s=%g, no shear", o.shear);
            lf->params.shear = o.shear;
            lf->skip = 1;
        }
        *lfs = *lf;
        lfs->skip = 0;
        lfs->key = "lf-sheared";
        snprintf(lfs->label, sizeof lfs->label, "lightfield s=%ld, sheared by %ld", s2, s2);
        if (!s_int)
            snprintf(lfs->label, sizeof lfs->label, "lightfield s=%g, sheared by %g", o.shear,
                     o.shear);
        lfs->sheared = 1;
        lfs->shear = lf->params.shear;
        lfs->ndir = 0;
        if ((st = add_plane_lines(&ds, 0, lfs)))
            goto fail;
        {
            /* The occluder pixel (defaults s1 = 3 in front, s2 = 1 behind),
             * sheared by the nearest and by the farthest depth: sheared by
             * s, the stripe edge frac(x - s1 u) is seen along (1,0,s-s1,0)
             * and the texture along the plane (a, b, (s-s2) a, (s-s2) b). */
            const long s1 = 3, s2o = 1;
            const long sh[2] = { s1, s2o };
            size_t w;
            for (w = 0; w < 2; w++) {
                claimspec *oc = &specs[nspec++];
                long e[4] = { 1, 0, sh[w] - s1, 0 };
                dirspec l = lineN(e, 4);
                aniso_integrand_params_default(&oc->params);
                oc->key = w ? "occ-far" : "occ-near";
                oc->integrand = "lightfield-occluder";
                snprintf(oc->label, sizeof oc->label, "occluder pixel, sheared by %s depth (%ld)",
                         w ? "farthest" : "nearest", sh[w]);
                oc->cls = ANISO_RATE_WORST;
                oc->d_rate = 1;
                oc->dir_index[oc->ndir++] = dirset_add(&ds, &l);
                oc->sheared = 1;
                oc->shear = (double) sh[w];
                {
                    claimspec tmp;
                    memset(&tmp, 0, sizeof tmp);
                    if ((st = add_plane_lines(&ds, sh[w] - s2o, &tmp)))
                        goto fail;
                    memcpy(oc->dir_index2, tmp.dir_index, sizeof tmp.dir_index);
                    oc->ndir2 = tmp.ndir;
                }
                oc->cls2 = ANISO_RATE_BEST;
                oc->d_rate2 = 2;
            }
        }
        g4->key = "gaussian4";
        g4->integrand = "gaussian";
        snprintf(g4->label, sizeof g4->label, "periodic gaussian 4-D sigma=0.1 (best)");
        g4->cls = ANISO_RATE_BEST;
        g4->d_rate = 4;
        g4->params.dim = 4;
    } else {
        st = aniso_error(ANISO_ENOTSUP, "verify covers 2-, 3- and 4-D samplers, not %zu-D", d);
        goto fail;
    }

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
            c->verdict = aniso_verify_decide(c->expected_slope, c->slope, c->slope_ci,
                                             c->slope_upper, c->tolerance, max_halfwidth,
                                             rej[k], c->upper_bound, c->reason,
                                             sizeof c->reason);
            /* The symbolic rate rests on the monomial law; when the measured
             * profiles themselves integrate to another slope, the law, not
             * the paper's reasoning, is what the measurement contradicts. */
            if (c->verdict == ANISO_VERDICT_FAIL && c->model_disagrees)
                c->verdict = ANISO_VERDICT_INCONCLUSIVE,
                snprintf(c->reason, sizeof c->reason, "measured %.3f is far from the monomial "
                         "prediction %.3f, but the measured profiles integrate to %.3f: the "
                         "spectrum is not a monomial in the dominant direction", c->slope,
                         c->expected_slope, c->model_slope);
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
    free(r->claims);
    free(r);
}
