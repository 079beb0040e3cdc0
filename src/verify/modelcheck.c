/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* modelcheck.c: the monomial model tested against the sampler (see
 * modelcheck.h). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include "../core/error.h"
#include "../core/numeric.h"
#include "../core/sched.h"
#include "../spectrum/fit.h"
#include "modelcheck.h"
#include "verify.h"

/* g as a fraction with a small denominator, when it is one. */
static int
simple_fraction(double g, long *num, long *den)
{
    long q;
    for (q = 1; q <= 12; q++) {
        double p = g * (double) q;
        if (fabs(p - nearbyint(p)) < 1e-12 * (double) q) {
            *num = (long) nearbyint(p);
            *den = q;
            return 1;
        }
    }
    return 0;
}

typedef aniso_numeric_sum ksum_t;

/* gcd(a, b), and 1 for gcd(0, 0): a divisor that leaves 0/x alone. */
static long
gcd_l(long a, long b)
{
    long g = aniso_numeric_gcd(a, b);
    return g ? g : 1;
}

int
aniso_modelcheck_counts(const aniso_modelcheck_direction *dirs, size_t n, size_t k)
{
    size_t j;
    if (dirs[k].measure > 0.0)
        return 1;
    for (j = 0; j < n && !(dirs[j].measure > 0.0); j++)
        ;
    /* All lines: a line's own claim.  Among cones: a line whose level grows. */
    return j == n || (isfinite(dirs[k].g) && dirs[k].g != 0.0);
}

/* A line among cones (aniso_modelcheck_counts says it counts). */
static int
is_line_among_cones(const aniso_modelcheck_direction *dirs, size_t n, size_t k)
{
    size_t j;
    if (dirs[k].measure > 0.0)
        return 0;
    for (j = 0; j < n; j++)
        if (dirs[j].measure > 0.0)
            return 1;
    return 0;
}

int
aniso_modelcheck_line_rate(aniso_rate_class cls, unsigned d, double b, double c, double g,
                           aniso_rate *out)
{
    int st;
    if (d < 1)
        return aniso_error(ANISO_EINVAL, "modelcheck: d must be >= 1");
    /* The worst class's threshold moves from b = 1 to b = d: the cone
     * formula at (b/d, c d) gives 1 + c d above it, a log at it and
     * 1 + (b/d)(c d) = 1 + b c below. */
    if (cls == ANISO_RATE_WORST)
        st = aniso_rate_predict(cls, b / (double) d, d, c * (double) d, out);
    else
        st = aniso_rate_predict(cls, b, d, c, out);
    if (st)
        return st;
    if (isfinite(g) && g != 0.0) {
        long gn, gd;
        out->p -= g;
        if (out->exact && simple_fraction(g, &gn, &gd)) {
            long num = out->p_num * gd - gn * out->p_den, den = out->p_den * gd;
            long q = gcd_l(num, den);
            out->p_num = num / q;
            out->p_den = den / q;
        } else {
            out->exact = 0;
            out->p_num = (long) nearbyint(out->p * 1000.0);
            out->p_den = 1000;
        }
    }
    return ANISO_SUCCESS;
}

int
aniso_modelcheck_rate(aniso_rate_class cls, unsigned d, const aniso_modelcheck_direction *dirs,
                      size_t n, aniso_rate *out, size_t *dominant)
{
    size_t k, best = (size_t) -1;
    aniso_rate r, pick;
    double pbest = INFINITY;
    int st;

    memset(&pick, 0, sizeof pick);
    for (k = 0; k < n; k++) {
        aniso_rate_direction rd;
        double p;
        if (!aniso_modelcheck_counts(dirs, n, k))
            continue;
        if (!isfinite(dirs[k].g))
            return aniso_error(ANISO_EINVAL, "modelcheck: direction %zu has no growth value",
                               k + 1);
        rd.b = dirs[k].b;
        rd.c = dirs[k].c;
        rd.measure = dirs[k].measure > 0.0 ? dirs[k].measure : 1.0;
        if (is_line_among_cones(dirs, n, k)) {
            /* Its rate with g already in; p - g below then takes none. */
            if ((st = aniso_modelcheck_line_rate(cls, d, rd.b, rd.c, 0.0, &r)))
                return st;
        } else if ((st = aniso_rate_combine(cls, d, &rd, 1, &r, NULL)))
            return st;
        p = r.p - dirs[k].g;
        if (p < pbest - 1e-12 || (fabs(p - pbest) <= 1e-12 && r.q > pick.q)) {
            long gn, gd;
            pbest = p;
            best = k;
            pick = r;
            pick.p = p;
            if (r.exact && simple_fraction(dirs[k].g, &gn, &gd)) {
                /* p_num/p_den - gn/gd, reduced */
                long num = r.p_num * gd - gn * r.p_den, den = r.p_den * gd, g = gcd_l(num, den);
                pick.p_num = num / g;
                pick.p_den = den / g;
            } else if (dirs[k].g != 0.0) {
                pick.exact = 0;
                pick.p_num = (long) nearbyint(p * 1000.0);
                pick.p_den = 1000;
            }
        }
    }
    if (best == (size_t) -1)
        return aniso_error(ANISO_EINVAL, "modelcheck: no direction to combine");
    *out = pick;
    if (dominant)
        *dominant = best;
    return ANISO_SUCCESS;
}

/* int_a^inf min(1, (rho/rho_k)^b) rho^-e drho, e > 1 (the tail of a line
 * sum under a spectrum of local power -e). */
static double
power_tail(double a, double b, double rho_k, double e)
{
    double t = 0.0;
    if (a < rho_k) {
        /* (1/rho_k^b) int_a^rho_k rho^(b - e) */
        double q = b - e + 1.0;
        t += fabs(q) < 1e-12 ? log(rho_k / a) / pow(rho_k, b)
                             : (pow(rho_k, q) - pow(a, q)) / q / pow(rho_k, b);
        a = rho_k;
    }
    return t + pow(a, 1.0 - e) / (e - 1.0);
}

/* A lattice line's sum 2 sum_{j >= 1} P_S(j |n|) P_f(j |n|), P_S = level
 * min(1, (rho/rho_k)^b): directly to j = J, then the integral from
 * (J + 1/2)|n| with the spectrum's local power law there (measured over
 * a factor 2; none when the spectrum has fallen to 0 or faster than any
 * power). */
static double
line_sum(double level, double b, double rho_k, double norm, const aniso_model_spectrum *pf)
{
    const long J = 20000;
    ksum_t s = { 0, 0 };
    double a = ((double) J + 0.5) * norm, f1, f2, e;
    long j;
    for (j = 1; j <= J; j++) {
        double rho = (double) j * norm, ps = rho < rho_k ? pow(rho / rho_k, b) : 1.0;
        aniso_numeric_sum_add(&s, ps * aniso_model_spectrum_eval_d(pf, rho));
    }
    f1 = aniso_model_spectrum_eval_d(pf, a);
    f2 = aniso_model_spectrum_eval_d(pf, 2.0 * a);
    if (f1 > 0.0 && f2 > 0.0) {
        e = log(f1 / f2) / log(2.0);
        if (e > 1.0 && e < 50.0)
            aniso_numeric_sum_add(&s, f1 * pow(a, e) * power_tail(a, b, rho_k, e) / norm);
    }
    return 2.0 * level * aniso_numeric_sum_value(&s);
}

int
aniso_modelcheck_variance(const aniso_modelcheck_direction *dirs, size_t n,
                          const aniso_model_spectrum *pf, unsigned d, double N, double *var)
{
    aniso_model_profile **prof;
    aniso_model_cone *cones;
    size_t k, m = 0, lines = 0;
    int st = ANISO_SUCCESS;

    if (n == 0 || !(N > 0.0) || !isfinite(N))
        return aniso_error(ANISO_EINVAL, "modelcheck: need directions and N > 0");
    for (k = 0; k < n; k++)
        lines += !(dirs[k].measure > 0.0);
    prof = calloc(n, sizeof *prof);
    cones = calloc(n, sizeof *cones);
    if (!prof || !cones) {
        free(prof);
        free(cones);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    for (k = 0; k < n && !st; k++) {
        double level = dirs[k].gamma * pow(N, dirs[k].g);
        /* Directions of zero measure count alone when all are lines (one
         * line's own integral, measure 1); a growing line among cones is
         * its lattice sum, added below. */
        if (!(dirs[k].measure > 0.0) && lines < n)
            continue;
        st = aniso_model_profile_monomial_n(level, dirs[k].b, ANISO_FIT_ALPHA, dirs[k].a,
                                            dirs[k].c, log2(N), &prof[k]);
        if (!st) {
            cones[m].profile = prof[k];
            cones[m].measure = dirs[k].measure > 0.0 ? dirs[k].measure : 1.0;
            m++;
        }
    }
    if (!st)
        st = aniso_model_variance_d(cones, m, pf, d, N, var, NULL);
    for (k = 0; k < n && !st; k++)
        if (is_line_among_cones(dirs, n, k) && aniso_modelcheck_counts(dirs, n, k)) {
            double level = dirs[k].gamma * pow(N, dirs[k].g);
            double rho_k = ANISO_FIT_ALPHA * dirs[k].a * pow(N, dirs[k].c);
            *var += line_sum(level, dirs[k].b, rho_k, dirs[k].norm > 0.0 ? dirs[k].norm : 1.0,
                             pf) / N;
        }
    for (k = 0; k < n; k++)
        aniso_model_profile_free(prof[k]);
    free(prof);
    free(cones);
    return st;
}

int
aniso_modelcheck_local_slope(const aniso_modelcheck_direction *dirs, size_t n,
                             const aniso_model_spectrum *pf, unsigned d, double N,
                             double *slope)
{
    double lo, hi;
    int st;
    if ((st = aniso_modelcheck_variance(dirs, n, pf, d, 0.5 * N, &lo)))
        return st;
    if ((st = aniso_modelcheck_variance(dirs, n, pf, d, 2.0 * N, &hi)))
        return st;
    if (!(lo > 0.0) || !(hi > 0.0))
        return aniso_error(ANISO_EDOM, "modelcheck: the model's variance is not positive at "
                           "N = %g", N);
    *slope = (log(hi) - log(lo)) / log(4.0);
    return ANISO_SUCCESS;
}

void
aniso_modelcheck_asymptotic_free(aniso_modelcheck_asymptotic_result *r)
{
    if (!r)
        return;
    free(r->n);
    free(r->slope);
    free(r->text);
    free(r);
}

/* ---- the far-out ladder: model variances as work items ------------------- */

/* One model (directions, spectrum, d) and the N its checks need. */
typedef struct {
    const aniso_modelcheck_direction *dirs;
    size_t ndir;
    const aniso_model_spectrum *pf;
    unsigned d;
    double *N;                /* distinct N, in the order first needed */
    size_t count, cap;
    size_t first;             /* its first item in the table */
} ladder_model;

/* A block: the model's variance at one N, or the status and message of
 * its failure (plain data: blocks may travel between ranks). */
typedef struct {
    int status;
    double var;
    char msg[256];
} ladder_point;

typedef struct {
    ladder_model *models;
    size_t nmodels;
    const size_t *item_model; /* item -> model */
} ladder_ctx;

static int
ladder_item(void *ctx, size_t item, void *result)
{
    const ladder_ctx *c = ctx;
    const ladder_model *m = &c->models[c->item_model[item]];
    ladder_point *pt = result;
    pt->status = aniso_modelcheck_variance(m->dirs, m->ndir, m->pf, m->d, m->N[item - m->first],
                                           &pt->var);
    if (pt->status) {
        snprintf(pt->msg, sizeof pt->msg, "%s", aniso_error_message());
        aniso_error_clear();
    }
    /* A failure is data here: the check that needs this N reports it. */
    return ANISO_SUCCESS;
}

static int
ladder_need(ladder_model *m, double N)
{
    size_t i;
    for (i = 0; i < m->count; i++)
        if (m->N[i] == N)
            return ANISO_SUCCESS;
    if (m->count == m->cap) {
        size_t nc = m->cap ? 2 * m->cap : 64;
        double *nn = realloc(m->N, nc * sizeof *nn);
        if (!nn)
            return aniso_error(ANISO_ENOMEM, "out of memory");
        m->N = nn;
        m->cap = nc;
    }
    m->N[m->count++] = N;
    return ANISO_SUCCESS;
}

/* The far-out check's arguments, checked; n_far 0 becomes 2^40. */
static int
asymptotic_args(double expected, double tolerance, double n_lo, double n_hi, double *n_far)
{
    if (*n_far <= 0.0)
        *n_far = ldexp(1.0, 40);
    if (!(n_lo >= 2.0) || !(n_hi >= n_lo) || !(*n_far >= n_hi) || !isfinite(*n_far))
        return aniso_error(ANISO_EINVAL, "modelcheck: need 2 <= n_lo <= n_hi <= n_far");
    if (!isfinite(expected) || !(tolerance >= 0.0))
        return aniso_error(ANISO_EINVAL, "modelcheck: need a finite expected slope and a "
                           "tolerance >= 0");
    return ANISO_SUCCESS;
}

/* Every N at which the check of (n_lo, n_hi, n_far) evaluates the model:
 * N/2 and 2N for N = 2^i, i = floor(log2 n_lo) .. ceil(log2 n_far), for
 * n_hi and for n_far. */
static int
asymptotic_need(ladder_model *m, double n_lo, double n_hi, double n_far)
{
    long i, i0 = (long) floor(log2(n_lo)), i1 = (long) ceil(log2(n_far));
    int st = ANISO_SUCCESS;
    for (i = i0; i <= i1 && !st; i++) {
        double N = ldexp(1.0, (int) i);
        if (!(st = ladder_need(m, 0.5 * N)))
            st = ladder_need(m, 2.0 * N);
    }
    if (!st && !(st = ladder_need(m, 0.5 * n_hi)))
        st = ladder_need(m, 2.0 * n_hi);
    if (!st && !(st = ladder_need(m, 0.5 * n_far)))
        st = ladder_need(m, 2.0 * n_far);
    return st;
}

/* The model's variance at N from the table (as aniso_modelcheck_variance
 * would return it). */
static int
ladder_var(const ladder_model *m, const ladder_point *table, double N, double *var)
{
    size_t i;
    for (i = 0; i < m->count; i++)
        if (m->N[i] == N) {
            const ladder_point *pt = &table[m->first + i];
            if (pt->status)
                return aniso_error(pt->status, "%s", pt->msg);
            *var = pt->var;
            return ANISO_SUCCESS;
        }
    return aniso_error(ANISO_EINTERNAL, "modelcheck: N = %g missing from the ladder", N);
}

/* aniso_modelcheck_local_slope from the table. */
static int
ladder_local_slope(const ladder_model *m, const ladder_point *table, double N, double *slope)
{
    double lo, hi;
    int st;
    if ((st = ladder_var(m, table, 0.5 * N, &lo)))
        return st;
    if ((st = ladder_var(m, table, 2.0 * N, &hi)))
        return st;
    if (!(lo > 0.0) || !(hi > 0.0))
        return aniso_error(ANISO_EDOM, "modelcheck: the model's variance is not positive at "
                           "N = %g", N);
    *slope = (log(hi) - log(lo)) / log(4.0);
    return ANISO_SUCCESS;
}

/* The far-out check from the table (the arguments already checked). */
static int
asymptotic_judge(const ladder_model *m, const ladder_point *table, double expected,
                 double tolerance, double n_lo, double n_hi, double n_far,
                 aniso_modelcheck_asymptotic_result **out)
{
    aniso_modelcheck_asymptotic_result *r;
    long i, i0 = (long) floor(log2(n_lo)), i1 = (long) ceil(log2(n_far));
    int st = ANISO_SUCCESS;

    r = calloc(1, sizeof *r);
    if (!r)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    r->n = malloc((size_t) (i1 - i0 + 1) * sizeof *r->n);
    r->slope = malloc((size_t) (i1 - i0 + 1) * sizeof *r->slope);
    if (!r->n || !r->slope) {
        aniso_modelcheck_asymptotic_free(r);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    r->expected = expected;
    r->tolerance = tolerance;
    r->n_far = n_far;
    r->n_measured = n_hi;
    for (i = i0; i <= i1 && !st; i++) {
        r->n[r->count] = ldexp(1.0, (int) i);
        st = ladder_local_slope(m, table, r->n[r->count], &r->slope[r->count]);
        r->count++;
    }
    if (!st)
        st = ladder_local_slope(m, table, n_hi, &r->slope_measured_end);
    if (!st)
        st = ladder_local_slope(m, table, n_far, &r->slope_far);
    if (st) {
        aniso_modelcheck_asymptotic_free(r);
        return st;
    }
    r->holds = fabs(r->slope_far - expected) <= tolerance;
    r->pre_asymptotic = r->holds && !(fabs(r->slope_measured_end - expected) <= tolerance);
    {
        char text[320];
        if (r->pre_asymptotic)
            snprintf(text, sizeof text, "holds asymptotically in the model (local slope "
                     "%.3f at N = 2^%.0f); the measured range is pre-asymptotic (local slope "
                     "%.3f at N = %.0f)", r->slope_far, log2(n_far), r->slope_measured_end,
                     n_hi);
        else if (r->holds)
            snprintf(text, sizeof text, "holds in the model from the measured range on "
                     "(local slope %.3f at N = %.0f, %.3f at N = 2^%.0f)", r->slope_measured_end,
                     n_hi, r->slope_far, log2(n_far));
        else
            snprintf(text, sizeof text, "does not hold in the model: local slope %.3f at "
                     "N = 2^%.0f, %.3f from the claimed %.3f (tolerance %.3g)", r->slope_far,
                     log2(n_far), r->slope_far - expected, expected, tolerance);
        if (!(r->text = strdup(text))) {
            aniso_modelcheck_asymptotic_free(r);
            return aniso_error(ANISO_ENOMEM, "out of memory");
        }
    }
    *out = r;
    return ANISO_SUCCESS;
}

/* Every model's variance at every N it needs, as one set of work items.
 * *table is indexed by
 * models[i].first + j. */
static int
ladder_run(ladder_model *models, size_t nmodels, ladder_point **table)
{
    size_t total = 0, i, j, *item_model;
    ladder_ctx c;
    int st;

    for (i = 0; i < nmodels; i++) {
        models[i].first = total;
        total += models[i].count;
    }
    *table = calloc(total ? total : 1, sizeof **table);
    item_model = malloc((total ? total : 1) * sizeof *item_model);
    if (!*table || !item_model) {
        free(*table);
        *table = NULL;
        free(item_model);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    for (i = 0; i < nmodels; i++)
        for (j = 0; j < models[i].count; j++)
            item_model[models[i].first + j] = i;
    c.models = models;
    c.nmodels = nmodels;
    c.item_model = item_model;
    st = aniso_sched_run(total, sizeof **table, ladder_item, &c, *table);
    free(item_model);
    return st;
}

int
aniso_modelcheck_asymptotic(const aniso_modelcheck_direction *dirs, size_t n,
                            const aniso_model_spectrum *pf, unsigned d, double expected,
                            double tolerance, double n_lo, double n_hi, double n_far,
                            aniso_modelcheck_asymptotic_result **out)
{
    ladder_model m;
    ladder_point *table = NULL;
    int st;

    if ((st = asymptotic_args(expected, tolerance, n_lo, n_hi, &n_far)))
        return st;
    memset(&m, 0, sizeof m);
    m.dirs = dirs;
    m.ndir = n;
    m.pf = pf;
    m.d = d;
    /* Each N once: neighbouring local slopes share their ends. */
    if (!(st = asymptotic_need(&m, n_lo, n_hi, n_far)) && !(st = ladder_run(&m, 1, &table)))
        st = asymptotic_judge(&m, table, expected, tolerance, n_lo, n_hi, n_far, out);
    free(table);
    free(m.N);
    return st;
}

int
aniso_modelcheck_agree(const double *N, const double *model, const double *ref,
                       const double *ref_se, size_t count, double rel_tol, int *applies,
                       size_t *worst, char *text, size_t text_size)
{
    size_t i, w = 0, used = 0;
    double excess = -INFINITY;
    *applies = 1;
    if (worst)
        *worst = 0;
    if (text && text_size)
        text[0] = 0;
    for (i = 0; i < count; i++) {
        double rs, e;
        if (!(model[i] > 0.0) || !(ref[i] > 0.0) || !isfinite(model[i]) || !isfinite(ref[i]))
            continue;
        rs = ref_se && isfinite(ref_se[i]) ? ref_se[i] / ref[i] : 0.0;
        e = fabs(log(model[i]) - log(ref[i])) - (rel_tol + 3.0 * rs);
        used++;
        if (e > excess) {
            excess = e;
            w = i;
        }
    }
    if (!used)
        return aniso_error(ANISO_EINVAL, "modelcheck: no N with both a model and a reference "
                           "variance");
    *applies = excess <= 0.0;
    if (worst)
        *worst = w;
    if (text && text_size)
        snprintf(text, text_size, "%s: at N = %.0f the model's variance is %.4g, the "
                 "identity's %.4g +- %.2g (a factor %.3g, allowed %.3g)",
                 *applies ? "the model applies" : "model does not apply", N[w], model[w],
                 ref[w], ref_se ? ref_se[w] : 0.0, model[w] / ref[w],
                 exp(rel_tol + 3.0 * (ref_se && isfinite(ref_se[w]) ? ref_se[w] / ref[w] : 0)));
    return ANISO_SUCCESS;
}

int
aniso_modelcheck_rate_growth(aniso_rate_class cls, unsigned d, const aniso_rate_direction *dirs,
                             const double *g, size_t n, aniso_rate *out, size_t *dominant)
{
    aniso_modelcheck_direction md[16];
    size_t k;
    int any = 0;
    for (k = 0; g && k < n; k++)
        any |= g[k] != 0.0;
    if (!any || n > 16)
        return aniso_rate_combine(cls, d, dirs, n, out, dominant);
    for (k = 0; k < n; k++) {
        md[k].gamma = 1.0;
        md[k].g = g[k];
        md[k].b = dirs[k].b;
        md[k].a = 1.0;
        md[k].c = dirs[k].c;
        md[k].measure = dirs[k].measure;
    }
    return aniso_modelcheck_rate(cls, d, md, n, out, dominant);
}

/* The fitted model of verify's directions (see aniso_modelcheck_verify_claim). */
static void
fill_model(const aniso_verify_direction *const *dirs, size_t ndir,
           aniso_modelcheck_direction *md)
{
    size_t k;
    for (k = 0; k < ndir; k++) {
        const aniso_verify_direction *v = dirs[k];
        double ntop = v->nsweep ? (double) v->n[v->nsweep - 1] : NAN;
        md[k].gamma = isfinite(v->gamma_k) && v->gamma_k > 0.0 ? v->gamma_k : 1.0;
        md[k].g = isfinite(v->g_used) ? v->g_used : 0.0;
        /* gamma_k was fitted at the largest profile N: the level at N = 1 */
        if (md[k].g != 0.0 && ntop > 0.0)
            md[k].gamma /= pow(ntop, md[k].g);
        md[k].b = v->b_used;
        md[k].c = v->c_used;
        md[k].a = 1.0;
        if (v->N_k > 0.0 && isfinite(v->N_k) && ntop > 0.0)
            md[k].a = v->N_k / pow(ntop, v->c_used);
        md[k].measure = v->lattice ? 0.0 : v->measure;
        md[k].norm = 1.0;
        if (v->lattice && v->dir && v->dir_len) {
            double s2 = 0.0;
            size_t i;
            for (i = 0; i < v->dir_len; i++)
                s2 += (double) v->dir[i] * (double) v->dir[i];
            md[k].norm = sqrt(s2);
        }
    }
}

static int
class_spectrum(aniso_rate_class cls, unsigned d, aniso_model_spectrum **pf)
{
    return cls == ANISO_RATE_BEST ? aniso_model_spectrum_gaussian(1.0, 4.0 * M_PI * M_PI * 0.01, pf)
                                  : aniso_model_spectrum_worst(1.0, 1.0, d, pf);
}

/* Solve C x = y in place for a symmetric positive definite m x m C
 * (Cholesky, C overwritten by its factor); ANISO_EDOM when C is not
 * positive definite. */
static int
cholesky_solve(double *C, size_t m, double *y, size_t nrhs)
{
    size_t i, j, k, r;
    for (j = 0; j < m; j++) {
        double d = C[j * m + j];
        for (k = 0; k < j; k++)
            d -= C[j * m + k] * C[j * m + k];
        if (!(d > 0.0))
            return ANISO_EDOM;
        C[j * m + j] = sqrt(d);
        for (i = j + 1; i < m; i++) {
            double v = C[i * m + j];
            for (k = 0; k < j; k++)
                v -= C[i * m + k] * C[j * m + k];
            C[i * m + j] = v / C[j * m + j];
        }
    }
    for (r = 0; r < nrhs; r++) {
        double *b = y + r * m;
        for (i = 0; i < m; i++) {
            for (k = 0; k < i; k++)
                b[i] -= C[i * m + k] * b[k];
            b[i] /= C[i * m + i];
        }
        for (i = m; i-- > 0;) {
            for (k = i + 1; k < m; k++)
                b[i] -= C[k * m + i] * b[k];
            b[i] /= C[i * m + i];
        }
    }
    return ANISO_SUCCESS;
}

/* Direction k's own term of aniso_modelcheck_variance at N (0 when it
 * does not count): the model is a sum over directions, so a change to one
 * direction's parameters changes only its term. */
static int
direction_part(const aniso_modelcheck_direction *dirs, size_t n, size_t k,
               const aniso_model_spectrum *pf, unsigned d, double N, aniso_quad_workspace *w,
               double *part)
{
    size_t j, lines = 0;
    double level = dirs[k].gamma * pow(N, dirs[k].g);
    int st;

    *part = 0.0;
    for (j = 0; j < n; j++)
        lines += !(dirs[j].measure > 0.0);
    if (dirs[k].measure > 0.0 || lines == n) {
        aniso_model_profile *prof = NULL;
        aniso_model_cone cone;
        st = aniso_model_profile_monomial_n(level, dirs[k].b, ANISO_FIT_ALPHA, dirs[k].a,
                                            dirs[k].c, log2(N), &prof);
        if (st)
            return st;
        cone.profile = prof;
        cone.measure = dirs[k].measure > 0.0 ? dirs[k].measure : 1.0;
        /* 1e-8, not 1e-12: the sensitivities enter the covariance as
         * changes of a few per cent per sd, and 1e-8 keeps MPFR within one
         * limb (the tolerance plus its 32 guard bits). */
        st = aniso_model_variance_d_eps(&cone, 1, pf, d, N, 1e-8, w, part, NULL);
        aniso_model_profile_free(prof);
        return st;
    }
    if (aniso_modelcheck_counts(dirs, n, k)) {
        double rho_k = ANISO_FIT_ALPHA * dirs[k].a * pow(N, dirs[k].c);
        *part = line_sum(level, dirs[k].b, rho_k, dirs[k].norm > 0.0 ? dirs[k].norm : 1.0, pf) /
                N;
    }
    return ANISO_SUCCESS;
}

/* One sensitivity job: direction k's parameter q (0 b, 1 c, 2 g) one sd
 * up. */
typedef struct {
    size_t k, q;
    double sd;
} sens_job;

/* ln of the model's variance at N with job j's parameter moved, into *D
 * as the change from lm: exp(lm) with direction k's own term base
 * replaced.  Returns 0 on success. */
static int
sensitivity_row(const aniso_verify_direction *const *dirs, size_t ndir,
                const aniso_modelcheck_direction *md, const aniso_model_spectrum *pf,
                unsigned d, const sens_job *j, double N, double lm, double base,
                aniso_quad_workspace *w, double *D)
{
    size_t k = j->k;
    double ntop = dirs[k]->nsweep ? (double) dirs[k]->n[dirs[k]->nsweep - 1] : NAN;
    double v, sd = j->sd;
    aniso_modelcheck_direction mp[16];

    if (j->q == 2 && aniso_modelcheck_counts(md, ndir, k)) {
        /* gamma pivots at the largest profile N, where it was measured:
         * the term is linear in its level gamma N^g, which moves by
         * (N / ntop)^sd, so no integral is needed. */
        v = exp(lm) + base * (pow(ntop > 0.0 ? N / ntop : N, sd) - 1.0);
    } else {
        memcpy(mp, md, ndir * sizeof *mp);
        if (j->q == 0)
            mp[k].b = fmax(0.05, md[k].b + sd);
        else if (j->q == 1) {
            /* The knee pivots at the largest profile N, where N_k was
             * measured. */
            mp[k].c = fmax(0.0, md[k].c + sd);
            if (ntop > 0.0)
                mp[k].a = md[k].a * pow(ntop, md[k].c - mp[k].c);
        } else {
            mp[k].g = md[k].g + sd;
            if (ntop > 0.0)
                mp[k].gamma = md[k].gamma * pow(ntop, md[k].g - mp[k].g);
        }
        if (direction_part(mp, ndir, k, pf, d, N, w, &v))
            return -1;
        v = exp(lm) - base + v;
    }
    if (!(v > 0.0))
        return -1;
    *D = log(v) - lm;
    return 0;
}

/* The fitted parameters' uncertainty pushed through the model: for each
 * direction k and each of b, c and g with a finite interval (at the fits'
 * level `confidence`, so sd = half-width / z), the model's ln variance at
 * every N with that parameter one sd up (b >= 0.05 and c >= 0 kept),
 * D = ln m+ - lm, the change per sd (lm the model's ln variance).  The
 * parameters' errors are taken as independent, so Cov(ln model_i,
 * ln model_j) = sum_p D_pi D_pj.  The model is a sum over directions, so
 * m+ is exp(lm) with direction k's own term (direction_part) replaced:
 * one direction's integral per parameter and N, not all of them.  D has
 * room for 3 ndir rows of m values; *np gets the rows used. */
static int
model_sensitivity(const aniso_verify_direction *const *dirs, size_t ndir,
                  const aniso_modelcheck_direction *md, const aniso_model_spectrum *pf,
                  unsigned d, const double *N, const double *lm, size_t m, double confidence,
                  double *D, size_t *np)
{
    double z = gsl_cdf_ugaussian_Pinv(0.5 + 0.5 * confidence);
    double *base = malloc(ndir * m * sizeof *base);
    sens_job jobs[48];
    size_t k, q, njobs = 0, j;
    int ok[48], used[16] = { 0 }, base_ok[16], oom = 0;
    long t;

    *np = 0;
    if (!base)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (k = 0; k < ndir; k++) {
        base_ok[k] = 1;
        for (q = 0; q < 3; q++) {
            const double *ci = q == 0 ? dirs[k]->b_k_ci : q == 1 ? dirs[k]->c_k_ci
                                                                 : dirs[k]->g_k_ci;
            double sd = 0.5 * (ci[1] - ci[0]) / z;
            if (!(sd > 0.0) || !isfinite(sd))
                continue;
            jobs[njobs].k = k;
            jobs[njobs].q = q;
            jobs[njobs].sd = sd;
            ok[njobs] = 1;
            used[k] = 1;
            njobs++;
        }
    }
    /* Each integral is independent of the others and lands in its own
     * slot: the threads (outside a work item) change no bit.  A workspace
     * per thread keeps its nodes and Bessel zeros from one integral to the
     * next; what it caches does not depend on which integral came first. */
#pragma omp parallel if (!aniso_sched_in_item())
    {
        aniso_quad_workspace *w = aniso_quad_alloc();
        if (!w) {
#pragma omp atomic write
            oom = 1;
        }
#pragma omp for schedule(dynamic, 1)
        for (t = 0; t < (long) (ndir * m); t++) {
            size_t kk = (size_t) t / m, ii = (size_t) t % m;
            if (w && used[kk] &&
                direction_part(md, ndir, kk, pf, d, N[ii], w, &base[kk * m + ii])) {
#pragma omp atomic write
                base_ok[kk] = 0;
                aniso_error_clear();
            }
        }
        /* (the omp for's barrier: every base term is in) */
#pragma omp for schedule(dynamic, 1)
        for (t = 0; t < (long) (njobs * m); t++) {
            size_t jj = (size_t) t / m, ii = (size_t) t % m, kk = jobs[jj].k;
            if (!w || !base_ok[kk] ||
                sensitivity_row(dirs, ndir, md, pf, d, &jobs[jj], N[ii], lm[ii],
                                base[kk * m + ii], w, &D[jj * m + ii])) {
#pragma omp atomic write
                ok[jj] = 0;
                aniso_error_clear();
            }
        }
        aniso_quad_free(w);
    }
    free(base);
    if (oom)
        return aniso_error(ANISO_ENOMEM, "out of memory for a quadrature workspace");
    /* The rows whose integrals all succeeded, in order. */
    for (j = 0; j < njobs; j++)
        if (ok[j]) {
            if (*np != j)
                memmove(D + *np * m, D + j * m, m * sizeof *D);
            (*np)++;
        }
    return ANISO_SUCCESS;
}

int
aniso_modelcheck_verify_shape(const aniso_verify_direction *const *dirs, size_t ndir,
                              aniso_rate_class cls, unsigned d, const aniso_variance_result *vr,
                              const aniso_verdict_rules *rules, aniso_verify_claim *cl)
{
    aniso_modelcheck_direction md[16];
    aniso_model_spectrum *pf = NULL;
    double r[ANISO_VARIANCE_MAX_POINTS], s2[ANISO_VARIANCE_MAX_POINTS];
    double Nv[ANISO_VARIANCE_MAX_POINTS], lm[ANISO_VARIANCE_MAX_POINTS];
    double *C = NULL, *D = NULL, *y = NULL;
    double chi2 = 0.0, p, rmin = INFINITY, rmax = -INFINITY, a1 = 0.0, ar = 0.0, rr = 0.0;
    const double tau = rules->nomodel_tau;
    size_t i, j, q, m = 0, np = 0, imin = 0, imax = 0, idx[ANISO_VARIANCE_MAX_POINTS];
    int st;

    cl->model_applies = -1;
    snprintf(cl->model_applies_note, sizeof cl->model_applies_note, "not tested");
    if (ndir == 0 || ndir > 16 || !vr)
        return ANISO_SUCCESS;
    for (i = 0; i < ndir; i++)
        if (!isfinite(dirs[i]->b_used) || !isfinite(dirs[i]->c_used))
            return ANISO_SUCCESS;
    fill_model(dirs, ndir, md);
    if ((st = class_spectrum(cls, d, &pf)))
        return st;
    {
        /* The model at every N of the sweep: independent integrals, each in
         * its own slot (the threads change no bit). */
        long t;
#pragma omp parallel for schedule(dynamic, 1) if (!aniso_sched_in_item())
        for (t = 0; t < (long) vr->count; t++)
            if (aniso_modelcheck_variance(md, ndir, pf, d, (double) vr->points[t].n, &lm[t])) {
                lm[t] = NAN;
                aniso_error_clear();
            }
    }
    for (i = 0; i < vr->count; i++) {
        const aniso_variance_point *pt = &vr->points[i];
        double ref, rel, model = lm[i];
        if (isfinite(pt->predicted) && pt->predicted > 0.0) {
            ref = pt->predicted;
            rel = isfinite(pt->predicted_se) ? pt->predicted_se / ref : 0.0;
        } else if (pt->variance > 0.0 && pt->dof > 0.0) {
            ref = pt->variance;
            rel = sqrt(2.0 / pt->dof);
        } else
            continue;
        if (!(model > 0.0))
            continue;
        r[m] = log(ref / model);
        s2[m] = rel * rel + tau * tau;
        Nv[m] = (double) pt->n;
        lm[m] = log(model);
        idx[m] = i;
        m++;
    }
    if (m < 3) {
        aniso_model_spectrum_free(pf);
        return ANISO_SUCCESS;
    }
    C = calloc(m * m, sizeof *C);
    D = calloc(3 * ndir * m, sizeof *D);
    y = malloc(2 * m * sizeof *y);
    if (!C || !D || !y) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto out;
    }
    if ((st = model_sensitivity(dirs, ndir, md, pf, d, Nv, lm, m,
                                vr->confidence > 0.0 ? vr->confidence : 0.95, D, &np)))
        goto out;
    /* C = diag(s2) + sum_p D_p D_p^T: the measurement's and the model's
     * own uncertainty, the latter correlated across N. */
    for (i = 0; i < m; i++) {
        for (j = 0; j < m; j++) {
            double c = i == j ? s2[i] : 0.0;
            for (q = 0; q < np; q++)
                c += D[q * m + i] * D[q * m + j];
            C[i * m + j] = c;
        }
        y[i] = r[i];
        y[m + i] = 1.0;
    }
    if (cholesky_solve(C, m, y, 2)) {
        st = aniso_error(ANISO_EINTERNAL, "modelcheck: covariance not positive definite");
        goto out;
    }
    /* chi^2 of r about the best free constant (generalised least squares
     * of r on 1): r' C^-1 r - (1' C^-1 r)^2 / 1' C^-1 1, with m - 1 dof. */
    for (i = 0; i < m; i++) {
        rr += r[i] * y[i];
        ar += y[i];
        a1 += y[m + i];
    }
    chi2 = rr - ar * ar / a1;
    if (chi2 < 0.0)
        chi2 = 0.0;
    for (i = 0; i < m; i++) {
        if (r[i] < rmin) {
            rmin = r[i];
            imin = idx[i];
        }
        if (r[i] > rmax) {
            rmax = r[i];
            imax = idx[i];
        }
    }
    p = gsl_cdf_chisq_Q(chi2, (double) (m - 1));
    cl->model_applies = p >= rules->nomodel_p;
    snprintf(cl->model_applies_note, sizeof cl->model_applies_note,
             "%s: variance / model from %.3g (N = %zu) to %.3g (N = %zu) over %zu N "
             "(chi^2/dof = %.3g, p = %.2g; tolerance %.0f %% per N and the fitted "
             "exponents' uncertainty)",
             cl->model_applies ? "the monomial model applies" : "model does not apply",
             exp(rmin), vr->points[imin].n, exp(rmax), vr->points[imax].n, m,
             chi2 / (double) (m - 1), p, 100.0 * tau);
out:
    aniso_model_spectrum_free(pf);
    free(C);
    free(D);
    free(y);
    return st;
}

/* Whether two jobs have the same fitted model (then the same variances). */
static int
same_model(const aniso_modelcheck_job *a, const aniso_modelcheck_job *b)
{
    size_t k;
    if (a->ndir != b->ndir || a->cls != b->cls || a->d != b->d)
        return 0;
    for (k = 0; k < a->ndir; k++)
        if (a->dirs[k] != b->dirs[k])
            return 0;
    return 1;
}

static int
claim_checkable(const aniso_modelcheck_job *j)
{
    const aniso_verify_claim *cl = j->claim;
    return isfinite(cl->expected_slope) && j->ndir > 0 && j->ndir <= 16
           && cl->n_hi >= cl->n_lo && cl->n_lo >= 2.0;
}

int
aniso_modelcheck_verify_claims(const aniso_modelcheck_job *jobs, size_t count,
                               const aniso_verdict_rules *rules)
{
    const double far = ldexp(1.0, (int) rules->far_log2n);
    ladder_model *models = NULL;
    aniso_modelcheck_direction (*md)[16] = NULL;
    aniso_model_spectrum **pf = NULL;
    int *pf_status = NULL;
    char (*pf_msg)[256] = NULL;
    size_t *job_model = NULL, nmodels = 0, i, k;
    ladder_point *table = NULL;
    int st = ANISO_SUCCESS;

    if (count == 0)
        return ANISO_SUCCESS;
    models = calloc(count, sizeof *models);
    md = calloc(count, sizeof *md);
    pf = calloc(count, sizeof *pf);
    pf_status = calloc(count, sizeof *pf_status);
    pf_msg = calloc(count, sizeof *pf_msg);
    job_model = calloc(count, sizeof *job_model);
    if (!models || !md || !pf || !pf_status || !pf_msg || !job_model) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto out;
    }
    /* The distinct models and the N each needs. */
    for (i = 0; i < count && !st; i++) {
        aniso_verify_claim *cl = jobs[i].claim;
        double n_far = far;
        cl->asymptotic_slope = cl->asymptotic_local = NAN;
        cl->asymptotic_holds = cl->asymptotic_pre = 0;
        snprintf(cl->asymptotic_note, sizeof cl->asymptotic_note, "-");
        job_model[i] = (size_t) -1;
        if (!claim_checkable(&jobs[i])
            || asymptotic_args(cl->expected_slope, cl->tolerance, cl->n_lo, cl->n_hi, &n_far)) {
            aniso_error_clear();
            continue;
        }
        for (k = 0; k < i; k++)
            if (job_model[k] != (size_t) -1 && same_model(&jobs[k], &jobs[i]))
                break;
        if (k < i)
            job_model[i] = job_model[k];
        else {
            ladder_model *m = &models[nmodels];
            job_model[i] = nmodels;
            fill_model(jobs[i].dirs, jobs[i].ndir, md[nmodels]);
            pf_status[nmodels] = class_spectrum(jobs[i].cls, jobs[i].d, &pf[nmodels]);
            if (pf_status[nmodels]) {
                snprintf(pf_msg[nmodels], sizeof pf_msg[0], "%s", aniso_error_message());
                aniso_error_clear();
            }
            m->dirs = md[nmodels];
            m->ndir = jobs[i].ndir;
            m->pf = pf[nmodels];
            m->d = jobs[i].d;
            nmodels++;
        }
        if (!pf_status[job_model[i]])
            st = asymptotic_need(&models[job_model[i]], cl->n_lo, cl->n_hi, n_far);
    }
    if (!st)
        st = ladder_run(models, nmodels, &table);
    for (i = 0; i < count && !st; i++) {
        aniso_verify_claim *cl = jobs[i].claim;
        aniso_modelcheck_asymptotic_result *res = NULL;
        size_t mi = job_model[i];
        int cst;
        if (mi == (size_t) -1) {
            if (claim_checkable(&jobs[i])) {
                /* Arguments the check refuses: say why, as for a failure. */
                double n_far = far;
                asymptotic_args(cl->expected_slope, cl->tolerance, cl->n_lo, cl->n_hi, &n_far);
                snprintf(cl->asymptotic_note, sizeof cl->asymptotic_note,
                         "no far-out model: %s", aniso_error_message());
                aniso_error_clear();
            }
            continue;
        }
        if (pf_status[mi])
            cst = aniso_error(pf_status[mi], "%s", pf_msg[mi]);
        else
            cst = asymptotic_judge(&models[mi], table, cl->expected_slope, cl->tolerance,
                                   cl->n_lo, cl->n_hi, far, &res);
        if (cst) {
            /* No model far out (a spectrum that does not fall fast enough
             * for this d, a knee at 0): say so, it is not a verdict. */
            snprintf(cl->asymptotic_note, sizeof cl->asymptotic_note, "no far-out model: %s",
                     aniso_error_message());
            aniso_error_clear();
            continue;
        }
        cl->asymptotic_slope = res->slope_far;
        cl->asymptotic_local = res->slope_measured_end;
        cl->asymptotic_holds = res->holds;
        cl->asymptotic_pre = res->pre_asymptotic;
        snprintf(cl->asymptotic_note, sizeof cl->asymptotic_note, "%s", res->text);
        aniso_modelcheck_asymptotic_free(res);
    }
out:
    for (i = 0; models && i < nmodels; i++) {
        free(models[i].N);
        aniso_model_spectrum_free(pf[i]);
    }
    free(models);
    free(md);
    free(pf);
    free(pf_status);
    free(pf_msg);
    free(job_model);
    free(table);
    return st;
}

int
aniso_modelcheck_verify_claim(const aniso_verify_direction *const *dirs, size_t ndir,
                              aniso_rate_class cls, unsigned d, const aniso_verdict_rules *rules,
                              aniso_verify_claim *cl)
{
    aniso_modelcheck_job job;
    job.dirs = dirs;
    job.ndir = ndir;
    job.cls = cls;
    job.d = d;
    job.claim = cl;
    return aniso_modelcheck_verify_claims(&job, 1, rules);
}
