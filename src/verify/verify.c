/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* verify.c: verify's options, the run over one sampler (catalogue,
 * directions, claims, verdicts: verify_impl.h lists the files) and over
 * several (threads or MPI ranks), Holm over results, the user's claims
 * (see verify.h). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../core/error.h"
#include "../core/sched.h"
#include "../theory/dirmodel.h"
#include "../theory/rate.h"
#include "verify.h"
#include "verify_impl.h"

void
aniso_verify_options_init(aniso_verify_options *o, uint64_t layout)
{
    memset(o, 0, sizeof *o);
    o->layout = layout;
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
    aniso_verdict_rules_default(&o->rules);
    o->max_looks = 4;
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

/* ---- the verdict rules on a claim (verdict.c holds them) ---------------- */

void
aniso_verify_claim_evidence(const aniso_verify_claim *c, aniso_verdict_evidence *e)
{
    aniso_verdict_evidence_init(e);
    e->spectrum = !strcmp(c->source, "spectrum");
    e->upper_bound = c->upper_bound;
    e->expected = c->expected_slope;
    e->rate_text = c->rate_text;
    e->slope = c->slope;
    e->ci[0] = c->slope_ci[0];
    e->ci[1] = c->slope_ci[1];
    e->se = c->slope_se;
    e->nu = c->slope_nu;
    e->n_lo = c->n_lo;
    e->n_hi = c->n_hi;
    e->slope_upper = c->slope_upper;
    e->se_upper = c->slope_upper_se;
    e->nu_upper = c->slope_upper_nu;
    e->upper_n[0] = c->upper_n[0];
    e->upper_n[1] = c->upper_n[1];
    e->realizations = (double) c->realizations;
    e->slope_top = c->slope_top;
    e->top_n[0] = c->top_n[0];
    e->top_n[1] = c->top_n[1];
    e->lack_of_fit = c->lack_of_fit;
    e->lof_p = c->lof_p;
    e->chi2_red = c->chi2_red;
    e->model_applies = c->model_applies;
    e->model_applies_note = c->model_applies_note;
    e->model_disagrees = c->model_disagrees;
    e->model_slope_common = c->model_slope_common;
    e->slope_common = c->slope_common;
    e->slope_common_ci[0] = c->slope_common_ci[0];
    e->slope_common_ci[1] = c->slope_common_ci[1];
    e->common_n[0] = c->common_n[0];
    e->common_n[1] = c->common_n[1];
    e->asymptotic_holds = c->asymptotic_holds;
    e->asymptotic_pre = c->asymptotic_pre;
    e->asymptotic_slope = c->asymptotic_slope;
    e->asymptotic_local = c->asymptotic_local;
}

double
aniso_verify_claim_p_value(const aniso_verify_claim *c, const aniso_verdict_rules *rules)
{
    aniso_verdict_evidence e;
    aniso_verdict_rules r = *rules;
    aniso_verify_claim_evidence(c, &e);
    r.margin = c->tolerance;
    return aniso_verdict_p_value(&e, &r);
}

/* c's verdict and reason under rules, the margin its own tolerance, and
 * for a claim neither PASS nor FAIL what would decide it.  The reasons do
 * not quote seconds: the same data give the same text on any machine. */
static aniso_verdict
decide_claim(aniso_verify_claim *c, int rejected, const aniso_verdict_rules *rules)
{
    aniso_verdict_evidence e;
    aniso_verdict_rules r = *rules;
    char reason[sizeof c->reason], need[320];
    aniso_verify_claim_evidence(c, &e);
    r.margin = c->tolerance;
    c->verdict = aniso_verdict_decide(&e, &r, rejected, c->p_holm, reason, sizeof reason);
    memcpy(c->reason, reason, sizeof reason);
    c->need_realizations = c->need_n[0] = c->need_n[1] = NAN;
    if (c->verdict != ANISO_VERDICT_PASS && c->verdict != ANISO_VERDICT_FAIL)
        aniso_verdict_needed(&e, &r, &c->need_realizations, c->need_n, need, sizeof need);
    if (c->verdict != ANISO_VERDICT_INCONCLUSIVE && isfinite(c->need_realizations)
        && c->need_realizations <= e.realizations)
        /* The slope already decides (a NOMODEL, a THEORY): another rule holds
         * the verdict, which more realisations of this sweep would not move. */
        c->need_realizations = c->need_n[0] = c->need_n[1] = NAN;
    return c->verdict;
}

aniso_verdict
aniso_verify_decide_claim(aniso_verify_claim *c, int rejected, double max_halfwidth)
{
    aniso_verdict_rules rules;
    aniso_verdict_rules_default(&rules);
    rules.max_halfwidth = max_halfwidth;
    return decide_claim(c, rejected, &rules);
}

aniso_verdict
aniso_verify_decide(double expected, double slope, const double ci[2], double slope_upper,
                    double tolerance, double max_halfwidth, int rejected, int upper_bound,
                    char *reason, size_t reason_size)
{
    aniso_verdict_evidence e;
    aniso_verdict_rules r;
    aniso_verdict_evidence_init(&e);
    aniso_verdict_rules_default(&r);
    e.expected = expected;
    e.slope = slope;
    e.ci[0] = ci[0];
    e.ci[1] = ci[1];
    e.slope_upper = slope_upper;
    e.upper_bound = upper_bound;
    r.margin = tolerance;
    r.max_halfwidth = max_halfwidth;
    return aniso_verdict_base(&e, &r, rejected, reason, reason_size);
}

double
aniso_verify_p_value(double expected, double slope, const double ci[2], double tolerance,
                     double confidence, int upper_bound)
{
    aniso_verdict_evidence e;
    aniso_verdict_rules r;
    aniso_verdict_evidence_init(&e);
    aniso_verdict_rules_default(&r);
    e.expected = expected;
    e.slope = slope;
    e.ci[0] = ci[0];
    e.ci[1] = ci[1];
    e.upper_bound = upper_bound;
    r.margin = tolerance;
    r.confidence = confidence;
    return aniso_verdict_p_value(&e, &r);
}

int
aniso_verify_holm_reject(const double *p, size_t m, double alpha, int *rejected,
                         double *adjusted)
{
    return aniso_verdict_holm(p, m, alpha, rejected, adjusted);
}

double
aniso_verify_snap_b(double x, const double ci[2], int *snapped)
{
    return aniso_dirmodel_snap(ANISO_DIRMODEL_B, x, ci, 0.0, snapped);
}

double
aniso_verify_snap_c(double x, const double ci[2], int *snapped)
{
    return aniso_dirmodel_snap(ANISO_DIRMODEL_C, x, ci, 0.0, snapped);
}

int
aniso_verify_sampler(aniso_sampler *s, const aniso_verify_options *o_in,
                     aniso_verify_result **out)
{
    aniso_verify_options o;
    aniso_verify_result *r;
    dirset ds;
    claimspec specs[VERIFY_MAX_SPECS];
    size_t nspec = 0, d = aniso_sampler_dim(s), i;
    int st = ANISO_SUCCESS;
    struct timespec t0, t1;

    if (o_in && (st = aniso_layout_check(o_in->layout, aniso_verify_layout(),
                                         "verify/verify.h", "verify")))
        return st;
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

    if ((st = vfy_build_specs(d, &o, &ds, specs, &nspec)))
        goto fail;
    /* Before the sweeps: an exec: sampler makes their sets ahead. */
    if ((st = vfy_plan_sets(s, &o, specs, nspec)))
        goto fail;
    if ((st = vfy_measure_directions(s, &o, &ds, r->sampler)))
        goto fail;
    r->directions = ds.dirs;
    r->ndirections = ds.ndirs;
    ds.dirs = NULL;
    if ((st = vfy_run_claims(s, &o, specs, nspec, r)))
        goto fail;
    free(ds.specs);
    ds.specs = NULL;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    r->seconds = (double) (t1.tv_sec - t0.tv_sec) + 1e-9 * (double) (t1.tv_nsec - t0.tv_nsec);
    aniso_verify_holm_rules(&r, 1, &o.rules);
    if (o.progress)
        o.progress(o.progress_ctx, r->sampler, "done", 1.0);
    *out = r;
    return ANISO_SUCCESS;

fail:
    if (ds.dirs) {
        for (i = 0; i < ds.ndirs; i++)
            vfy_direction_clear(&ds.dirs[i]);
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
    for (i = 0; i < count; i++)
        if ((st = aniso_layout_check(o[i]->layout, aniso_verify_layout(), "verify/verify.h",
                                     "verify")))
            return st;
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

size_t
aniso_verify_hidden_discrepancies(const aniso_verify_result *r, char *text, size_t text_size)
{
    aniso_verdict_rules rules;
    size_t i, n = 0;
    aniso_verdict_rules_default(&rules);
    if (text && text_size)
        text[0] = '\0';
    for (i = 0; i < r->nclaims; i++) {
        const aniso_verify_claim *c = &r->claims[i];
        aniso_verdict_evidence e;
        double half = (c->slope_ci[1] - c->slope_ci[0]) / 2.0;
        aniso_verify_claim_evidence(c, &e);
        if (!aniso_verdict_hidden(&e, c->verdict, &rules, NULL))
            continue;
        if (n++ == 0 && text && text_size)
            snprintf(text, text_size, "%s, %s claim %s on %s: predicted %.3f, measured %.3f "
                     "+- %.3f, verdict %s", r->sampler, c->source, c->rate_text, c->label,
                     c->expected_slope, c->slope, half, aniso_verify_verdict_name(c->verdict));
    }
    return n;
}

/* The Holm family of claim c under rules: 0 (every claim, or the
 * spectrum and published claims) or 1 (the user's, with family USER). */
static int
claim_family(const aniso_verify_claim *c, const aniso_verdict_rules *rules)
{
    return rules->family == ANISO_VERDICT_FAMILY_USER && !strcmp(c->source, "user");
}

/* Holm could not run (a p-value outside [0, 1], no memory): no claim of
 * the run may keep a verdict it was not tested for, so each reads
 * INCONCLUSIVE with the reason and p_holm NaN, never a silent PASS. */
static void
holm_failed(aniso_verify_result *const *results, size_t count, const char *why)
{
    size_t i, j;
    for (i = 0; i < count; i++)
        for (j = 0; j < results[i]->nclaims; j++) {
            aniso_verify_claim *c = &results[i]->claims[j];
            c->p_holm = NAN;
            c->verdict = ANISO_VERDICT_INCONCLUSIVE;
            snprintf(c->reason, sizeof c->reason, "not decided: the family-wise test "
                     "failed (%s)", why);
        }
}

size_t
aniso_verify_holm_rules(aniso_verify_result *const *results, size_t count,
                        const aniso_verdict_rules *rules)
{
    size_t m = 0, i, j, k;
    double *p, *adj;
    int *rej, fam;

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
        holm_failed(results, count, "out of memory");
        return 0;
    }
    /* Each family on its own: its p-values in the run's order. */
    for (fam = 0; fam < 2; fam++) {
        k = 0;
        for (i = 0; i < count; i++)
            for (j = 0; j < results[i]->nclaims; j++)
                if (claim_family(&results[i]->claims[j], rules) == fam)
                    p[k++] = results[i]->claims[j].p_value;
        if (aniso_verdict_holm(p, k, rules->alpha, rej, adj)) {
            free(p);
            free(adj);
            free(rej);
            holm_failed(results, count, aniso_error_message());
            return 0;
        }
        k = 0;
        for (i = 0; i < count; i++)
            for (j = 0; j < results[i]->nclaims; j++) {
                aniso_verify_claim *c = &results[i]->claims[j];
                if (claim_family(c, rules) != fam)
                    continue;
                c->p_holm = adj[k];
                decide_claim(c, rej[k], rules);
                k++;
            }
    }
    free(p);
    free(adj);
    free(rej);
    return m;
}

size_t
aniso_verify_holm(aniso_verify_result *const *results, size_t count, double alpha,
                  double max_halfwidth)
{
    aniso_verdict_rules rules;
    aniso_verdict_rules_default(&rules);
    rules.alpha = alpha;
    rules.max_halfwidth = max_halfwidth;
    rules.family = ANISO_VERDICT_FAMILY_ALL;
    return aniso_verify_holm_rules(results, count, &rules);
}

void
aniso_verify_result_free(aniso_verify_result *r)
{
    size_t i;
    if (!r)
        return;
    for (i = 0; i < r->ndirections; i++)
        vfy_direction_clear(&r->directions[i]);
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
aniso_verify_claim_parse_checked(const char *text, aniso_verify_user_claim *c, uint64_t layout)
{
    char buf[128], *p, *colon, *e, num[48];
    size_t len, i;
    int bound = 0, paren = 0;

    if (aniso_layout_check(layout, aniso_verify_layout(), "verify/verify.h", "claim"))
        return ANISO_EINVAL;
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
    for (e = p + strlen(p); e > p && e[-1] == ' ';)
        *--e = '\0';
    if (!*p || strlen(p) >= sizeof c->key)
        return aniso_error(ANISO_EINVAL, "claim '%s': no integrand before ':'", text);
    memcpy(c->key, p, strlen(p) + 1);   /* it fits: checked above */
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
