/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* claims.c: each claim's evidence: the variance sweeps (every integrand
 * measured on the same sets), the model integrals of the measured
 * profiles, the symbolic rate with its rule, the model's test against the
 * sweep and the far-out check, and the p-values.  The verdicts are
 * verdict.c's. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "../core/numeric.h"
#include "../core/sched.h"
#include "../spectrum/fit.h"
#include "../theory/model.h"
#include "../theory/rate.h"
#include "integrand.h"
#include "modelcheck.h"
#include "verify_impl.h"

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
    (*out)->slope_se = (*out)->slope_nu = NAN;
    (*out)->slope_upper_se = (*out)->slope_upper_nu = NAN;
    (*out)->upper_n[0] = (*out)->upper_n[1] = NAN;
    (*out)->slope_top = (*out)->top_n[0] = (*out)->top_n[1] = NAN;
    (*out)->need_realizations = (*out)->need_n[0] = (*out)->need_n[1] = NAN;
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
    const size_t *order;        /* item -> the table index it computes */
    const aniso_verify_result *r;
} model_ctx;

/* The model variance of claim cs at the profile sweep's N number k: the
 * exact line sum for a step, else the polar integral of the measured cone
 * profiles times the integrand's own spectrum (cs->params). */
static int
model_item(void *ctx, size_t item, void *result)
{
    const model_ctx *mc = ctx;
    size_t at = mc->order[item], c = mc->item_claim[at], k = at - mc->first_item[c], i;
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
    size_t c, total = 0, *item_claim, k, j, *order;
    model_point *blocks;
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
    /* issue 20 (item 8): the items run largest profile N first (an
     * integral's cost grows with the profile's bins): in table order the
     * last claim's largest N started last and ran alone.  order[j] is the
     * table index item j computes; its block lands at item j, then moves. */
    order = malloc((total ? total : 1) * sizeof *order);
    blocks = malloc((total ? total : 1) * sizeof *blocks);
    if (!order || !blocks) {
        free(order);
        free(blocks);
        free(item_claim);
        free(*table);
        *table = NULL;
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    for (c = 0; c < nspec; c++)
        if (!specs[c].skip)
            for (k = 0; k < r->directions[specs[c].dir_index[0]].nsweep; k++)
                item_claim[first[c] + k] = c;
    for (k = 0, j = 0; k <= PROFILE_SWEEP_MAX && j < total; k++)
        for (c = nspec; c-- > 0;) {
            size_t ns = specs[c].skip ? 0 : r->directions[specs[c].dir_index[0]].nsweep;
            if (k < ns)
                order[j++] = first[c] + ns - 1 - k;
        }
    mc.specs = specs;
    mc.item_claim = item_claim;
    mc.first_item = first;
    mc.order = order;
    mc.r = r;
    st = aniso_sched_run(total, sizeof *blocks, model_item, &mc, blocks);
    for (j = 0; j < total && !st; j++)
        (*table)[order[j]] = blocks[j];
    free(order);
    free(blocks);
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
    aniso_integrand *fs[VERIFY_MAX_SPECS];          /* per spec; NULL for a skipped one */
    size_t sweep_of[VERIFY_MAX_SPECS];              /* spec -> its sweep in r->sweeps */
    size_t model_first[VERIFY_MAX_SPECS];           /* spec -> its first row of mtab */
    model_point *mtab;
    /* Per spec, its first part's directions with its growing lines
     * (spec_direction's first ndps): the model checks point at them. */
    const aniso_verify_direction *dps[VERIFY_MAX_SPECS][2 * VERIFY_MAX_SPEC_DIRS];
    size_t ndps[VERIFY_MAX_SPECS];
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

void
vfy_variance_sets_options(const aniso_sampler *s, const aniso_verify_options *o,
                          aniso_variance_options *vo)
{
    aniso_variance_options_default(vo);
    vo->n_min = o->n_min;
    vo->n_max = aniso_sampler_dim(s) >= 4 && o->n_max_4d ? o->n_max_4d : o->n_max;
    vo->n_ratio = o->n_ratio;
    if (o->n_list && o->n_count) {
        vo->n_list = o->n_list;
        vo->n_count = o->n_count;
    }
    vo->realizations = o->realizations;
    vo->seed = o->seed;
}

static void
claim_variance_options(const claims_ctx *x, const claimspec *cs, aniso_variance_options *vo)
{
    const aniso_verify_options *o = x->o;
    vfy_variance_sets_options(x->s, o, vo);
    vo->predict_max_n = o->predict_max_n;
    /* The prediction is shown beside the measurement, not used for the
     * verdict: a smaller pair budget keeps --all quick. */
    vo->predict_pairs = (double) (1 << 20);
    vo->confidence = o->rules.confidence;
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
    const aniso_integrand *live_f[VERIFY_MAX_SPECS];
    aniso_variance_options live_o[VERIFY_MAX_SPECS];
    aniso_variance_result *live_vr[VERIFY_MAX_SPECS] = { NULL };
    size_t live[VERIFY_MAX_SPECS], nlive = 0, c, i;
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
        double t0 = aniso_numeric_seconds();
        st = aniso_variance_sweep_multi(x->s, live_f, live_o, nlive, live_vr);
        x->r->sweep_seconds = aniso_numeric_seconds() - t0;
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

/* issue 20 (item 4): the lattice lines whose level grows.  A line has
 * measure zero in the continuous integral, but its lattice frequencies j n
 * carry P_S = gamma N^g min(1, (rho/rho_k)^b): with g > 0 their sum grows
 * with N and may set the rate of any integrand whose spectrum reaches the
 * line (a jitter whose column cells share their x offset: g = 1/2 along
 * (1,0), the Gaussian N^-3/2 instead of N^-2).  So a claim over cones that
 * cover the sampler's whole frequency space (the same dimension, not
 * sheared) also takes every measured line with g_used > 0; idx gets their
 * indices in r->directions (at most room), the count is returned. */
static size_t
growing_lines(const claimspec *cs, const aniso_verify_result *r, size_t *idx, size_t room)
{
    size_t j, k, n = 0;
    int cone = 0;
    if (cs->sheared || cs->d_rate != r->dim)
        return 0;
    for (k = 0; k < cs->ndir; k++)
        cone |= !r->directions[cs->dir_index[k]].lattice;
    if (!cone)
        return 0;
    for (j = 0; j < r->ndirections && n < room; j++) {
        const aniso_verify_direction *d = &r->directions[j];
        if (!d->lattice || d->dir_len != r->dim || !(d->g_used > 0.0))
            continue;
        for (k = 0; k < cs->ndir && (size_t) cs->dir_index[k] != j; k++)
            ;
        if (k == cs->ndir)
            idx[n++] = j;
    }
    return n;
}

/* Room for a claim's growing lines beside its own directions. */
#define VERIFY_MAX_LINES (VERIFY_MAX_SPEC_DIRS)

/* How many directions spec_direction numbers for cs: its first part's,
 * then the growing lines (growing_lines; they join the first part), then
 * its second part's. */
static size_t
spec_first(const claimspec *cs, const aniso_verify_result *r)
{
    size_t idx[VERIFY_MAX_LINES];
    return cs->ndir + growing_lines(cs, r, idx, VERIFY_MAX_LINES);
}

static size_t
spec_total(const claimspec *cs, const aniso_verify_result *r)
{
    return spec_first(cs, r) + cs->ndir2;
}

/* Direction k of cs, counting its first part's directions, its growing
 * lines, then its second part's. */
static const aniso_verify_direction *
spec_direction(const claimspec *cs, const aniso_verify_result *r, size_t k)
{
    size_t idx[VERIFY_MAX_LINES], nl = growing_lines(cs, r, idx, VERIFY_MAX_LINES);
    if (k < cs->ndir)
        return &r->directions[cs->dir_index[k]];
    if (k < cs->ndir + nl)
        return &r->directions[idx[k - cs->ndir]];
    return &r->directions[cs->dir_index2[k - cs->ndir - nl]];
}

/* The degrees of freedom of a fit's slope: the fit's own slope_nu (its
 * interval is slope +- t_{slope_nu} slope_se, variance.h), or, from a fit
 * without one, the m - 2 of its m points.  The one place verify reads nu. */
static double
fit_nu(const aniso_variance_fit *f)
{
    if (isfinite(f->slope_nu) && f->slope_nu > 0.0)
        return f->slope_nu;
    return f->points_used >= 3 ? (double) f->points_used - 2.0 : NAN;
}

/* The measurement of the sweep vr into cl: the whole fit, the upper half
 * of the sweep (in log N; the transient rule) and the local slope at the
 * top (the last three N), each with se and nu (NaN where too few points). */
static void
claim_slopes(const aniso_variance_result *vr, aniso_verify_claim *cl)
{
    double upper_lo = sqrt(vr->fit.n_min * vr->fit.n_max);
    aniso_variance_fit f;
    size_t i, used = 0;
    double ci[2];
    cl->slope = vr->fit.slope;
    /* The verdicts read the slope as the rate: under lack of fit its
     * interval is the widened one (variance.h). */
    aniso_variance_fit_conservative(&vr->fit, &cl->slope_se, &cl->slope_nu, cl->slope_ci);
    if (!(isfinite(cl->slope_nu) && cl->slope_nu > 0.0))
        cl->slope_nu = fit_nu(&vr->fit);
    cl->slope_upper = cl->slope_upper_se = cl->slope_upper_nu = NAN;
    cl->upper_n[0] = cl->upper_n[1] = NAN;
    if (aniso_variance_refit(vr, 0, upper_lo, vr->fit.n_max, &f) == 0 && f.points_used >= 3) {
        cl->slope_upper = f.slope;
        aniso_variance_fit_conservative(&f, &cl->slope_upper_se, &cl->slope_upper_nu, ci);
        if (!(isfinite(cl->slope_upper_nu) && cl->slope_upper_nu > 0.0))
            cl->slope_upper_nu = fit_nu(&f);
        cl->upper_n[0] = f.n_min;
        cl->upper_n[1] = f.n_max;
    }
    aniso_error_clear();
    cl->slope_top = cl->top_n[0] = cl->top_n[1] = NAN;
    /* The third-largest N with a positive variance inside the fit's range. */
    for (i = vr->count; i-- > 0;)
        if ((double) vr->points[i].n <= vr->fit.n_max && vr->points[i].variance > 0.0
            && ++used == 3)
            break;
    if (used == 3 && aniso_variance_refit(vr, 0, (double) vr->points[i].n, vr->fit.n_max, &f) == 0
        && f.points_used >= 2) {
        cl->slope_top = f.slope;
        cl->top_n[0] = f.n_min;
        cl->top_n[1] = f.n_max;
    }
    aniso_error_clear();
}

/* The spectrum claim's identity and measurement: what cs is, and the fit
 * of its sweep vr (number `sweep`). */
static void
claim_measurement(const claimspec *cs, const aniso_integrand *f, size_t sweep,
                  const aniso_variance_result *vr, double tolerance, aniso_verify_claim *cl)
{
    snprintf(cl->integrand, sizeof cl->integrand, "%s", cs->integrand);
    snprintf(cl->label, sizeof cl->label, "%s", cs->label);
    snprintf(cl->integrand_class, sizeof cl->integrand_class, "%s",
             aniso_integrand_class_name(aniso_integrand_get_class(f)));
    snprintf(cl->source, sizeof cl->source, "spectrum");
    cl->sheared = cs->sheared;
    cl->shear = cs->shear;
    cl->sweep = (int) sweep;
    claim_slopes(vr, cl);
    cl->n_lo = vr->fit.n_min;
    cl->n_hi = vr->fit.n_max;
    cl->points = vr->fit.points_used;
    cl->realizations = vr->realizations;
    cl->lack_of_fit = vr->fit.lack_of_fit;
    cl->lof_p = vr->fit.lof_p;
    cl->chi2_red = vr->fit.chi2_red;
    cl->tolerance = tolerance;
}

/* cl->rate from the measured exponents of cs's directions, and which
 * direction dominates it (numbered as spec_direction); *undetermined
 * when a direction has no b or no c, and then no rate.  The first part
 * with its growing lines is aniso_modelcheck_rate's (each line's rate by
 * aniso_modelcheck_line_rate, N^g of every direction in); without a
 * growing line it is aniso_rate_combine's with the cones' growth. */
static int
claim_rate(const claimspec *cs, const aniso_verify_result *r, aniso_verify_claim *cl,
           size_t *dominant, int *undetermined)
{
    aniso_rate_direction rd[8];
    size_t k, first = spec_first(cs, r), total = spec_total(cs, r);
    int st = ANISO_SUCCESS;

    for (k = 0; k < total; k++) {
        const aniso_verify_direction *d = spec_direction(cs, r, k);
        if (!isfinite(d->b_used) || !isfinite(d->c_used))
            *undetermined = 1;
    }
    if (*undetermined)
        return ANISO_SUCCESS;
    if (first > cs->ndir) {
        aniso_modelcheck_direction md[VERIFY_MAX_SPEC_DIRS + VERIFY_MAX_LINES];
        for (k = 0; k < first; k++) {
            const aniso_verify_direction *d = spec_direction(cs, r, k);
            memset(&md[k], 0, sizeof md[k]);
            md[k].gamma = md[k].a = 1.0;
            md[k].g = d->g_used;
            md[k].b = d->b_used;
            md[k].c = d->c_used;
            md[k].measure = d->lattice ? 0.0 : d->measure;
        }
        st = aniso_modelcheck_rate(cs->cls, cs->d_rate, md, first, &cl->rate, dominant);
    } else {
        /* issue 11 (model): the rate with gamma_k's growth (N^-(p - g)). */
        double gk[8];
        for (k = 0; k < cs->ndir; k++) {
            const aniso_verify_direction *d = &r->directions[cs->dir_index[k]];
            rd[k].b = d->b_used;
            rd[k].c = d->c_used;
            rd[k].measure = d->lattice ? 1.0 : d->measure;
            gk[k] = d->g_used;
        }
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
            *dominant = first + dom2;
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
    size_t j, total = spec_total(cs, r);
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
    size_t total = spec_total(cs, r), first = spec_first(cs, r);
    char bt[96], ct[96], gt[160] = "";
    describe_exponent(bt, sizeof bt, "b_k", d->b_k, d->b_k_ci, d->b_used, d->b_snapped, 0);
    if (d->flat)
        snprintf(ct, sizeof ct, "flat: c_k unused");
    else
        describe_exponent(ct, sizeof ct, "c_k", d->c_k, d->c_k_ci, d->c_used, d->c_snapped, 0);
    if (d->g_used != 0.0)
        snprintf(gt, sizeof gt, "; level grows as N^%.3g (g_k %.3g [%.3g, %.3g])%s", d->g_used,
                 d->g_k, d->g_k_ci[0], d->g_k_ci[1],
                 d->lattice && first > cs->ndir ? ", its lattice sum sets the rate" : "");
    snprintf(cl->rule, sizeof cl->rule, "%s%s class; %s over %zu direction%s%s: dominant %s "
             "(%s; %s; %s%s)",
             cs->ndir2 ? "slower of edge (worst, 1 line) and texture (best); " : "",
             aniso_rate_class_name(dominant < first ? cs->cls : cs->cls2),
             total > 1 ? "infimum" : "one line", total, total > 1 ? "s" : "",
             first > cs->ndir ? " (with the lines whose level grows)" : "", d->label, bt, ct,
             cl->rate.regime, gt);
}

static void
claim_rule(const claimspec *cs, const aniso_verify_result *r, aniso_verify_claim *cl,
           size_t dominant, int undetermined)
{
    size_t k;
    size_t total = spec_total(cs, r);
    for (k = 0; k < total; k++)
        if (spec_direction(cs, r, k)->zero_region)
            break;
    if (k < total || undetermined)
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
            double se, nu;
            cl->slope_common = common.slope;
            aniso_variance_fit_conservative(&common, &se, &nu, cl->slope_common_ci);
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
    int undetermined = 0, st;

    if ((st = result_add_claim(r, &cl)))
        return st;
    *base = r->nclaims - 1;
    claim_measurement(cs, x->fs[c], x->sweep_of[c], vr, x->o->rules.margin, cl);
    if ((st = claim_rate(cs, r, cl, &dominant, &undetermined)))
        return st;
    claim_rate_text(cl, undetermined);
    claim_rule(cs, r, cl, dominant, undetermined);
    claim_model(x, c, vr, cl);
    /* issue 11 (model): the claim checked far out in the fitted model
     * (later, with every claim's), and whether that model describes the
     * sweep. */
    x->ndps[c] = spec_first(cs, r);
    for (k = 0; k < x->ndps[c]; k++)
        x->dps[c][k] = spec_direction(cs, r, k);
    if ((st = far_out_add(&x->far, &x->nfar, &x->far_cap, c, *base)))
        return st;
    /* Its own failure (memory for the class spectrum) must not pass as
     * "not tested". */
    return aniso_modelcheck_verify_shape(x->dps[c], x->ndps[c], cs->cls, cs->d_rate, vr,
                                         &x->o->rules, cl);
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
        jobs[i].ndir = x->ndps[x->far[i].spec];
        jobs[i].cls = cs->cls;
        jobs[i].d = cs->d_rate;
        jobs[i].claim = &x->r->claims[x->far[i].claim];
    }
    if (!st) {
        if (x->o->progress)
            x->o->progress(x->o->progress_ctx, aniso_sampler_name(x->s), "far-out model", 0.8);
        st = aniso_modelcheck_verify_claims(jobs, x->nfar, &x->o->rules);
    }
    free(jobs);
    return st;
}

int
vfy_run_claims(aniso_sampler *s, const aniso_verify_options *o, const claimspec *specs,
           size_t nspec, aniso_verify_result *r)
{
    claims_ctx x;
    size_t c, i, base = 0;
    int st;

    if (nspec > VERIFY_MAX_SPECS)
        return aniso_error(ANISO_EINTERNAL, "verify: %zu claim specs, at most %d", nspec,
                           VERIFY_MAX_SPECS);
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
        r->claims[i].p_value = aniso_verify_claim_p_value(&r->claims[i], &o->rules);
    return ANISO_SUCCESS;
}
