/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* verdict.c: the verdict rules as a pure function of a claim's evidence
 * and the rules (see verdict.h).  Nothing here measures or allocates
 * beyond Holm's sort. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include "../core/error.h"
#include "verdict.h"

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
aniso_verdict_rules_default(aniso_verdict_rules *r)
{
    memset(r, 0, sizeof *r);
    r->alpha = 0.05;
    r->margin = 0.1;
    r->max_halfwidth = 0.1;
    r->confidence = 0.95;
    r->tost_level = 0.05;
    r->nomodel_p = 1e-3;
    r->nomodel_tau = 0.1;
    r->hidden_gap = 0.25;
    r->hidden_halfwidths = 2.0;
    r->growth_zero = 0.05;
    r->far_log2n = 40.0;
    r->family = ANISO_VERDICT_FAMILY_USER;
}

int
aniso_verdict_rules_format(const aniso_verdict_rules *r, char *buf, size_t size)
{
    return snprintf(buf, size,
                    "alpha %.10g\nmargin %.10g\nmax_halfwidth %.10g\nconfidence %.10g\n"
                    "tost_level %.10g\nnomodel_p %.10g\nnomodel_tau %.10g\n"
                    "hidden_gap %.10g\nhidden_halfwidths %.10g\ngrowth_zero %.10g\n"
                    "far_log2n %.10g\nfamily %s\n",
                    r->alpha, r->margin, r->max_halfwidth, r->confidence, r->tost_level,
                    r->nomodel_p, r->nomodel_tau, r->hidden_gap, r->hidden_halfwidths,
                    r->growth_zero, r->far_log2n,
                    r->family == ANISO_VERDICT_FAMILY_ALL ? "all" : "user");
}

void
aniso_verdict_evidence_init(aniso_verdict_evidence *e)
{
    memset(e, 0, sizeof *e);
    e->expected = e->slope = e->ci[0] = e->ci[1] = NAN;
    e->se = e->nu = NAN;
    e->n_lo = e->n_hi = e->slope_upper = NAN;
    e->se_upper = e->nu_upper = e->upper_n[0] = e->upper_n[1] = NAN;
    e->slope_top = e->top_n[0] = e->top_n[1] = NAN;
    e->realizations = e->seconds = NAN;
    e->lof_p = e->chi2_red = NAN;
    e->model_applies = -1;
    e->model_slope_common = e->slope_common = NAN;
    e->slope_common_ci[0] = e->slope_common_ci[1] = NAN;
    e->common_n[0] = e->common_n[1] = NAN;
    e->asymptotic_slope = e->asymptotic_local = NAN;
}

double
aniso_verdict_quantile(double p, double nu)
{
    if (isfinite(nu) && nu > 0.0)
        return gsl_cdf_tdist_Pinv(p, nu);
    return gsl_cdf_ugaussian_Pinv(p);
}

/* P(T > x), T ~ t_nu (normal when nu is NaN or infinite). */
static double
upper_tail(double x, double nu)
{
    if (isfinite(nu) && nu > 0.0)
        return gsl_cdf_tdist_Q(x, nu);
    return gsl_cdf_ugaussian_Q(x);
}

double
aniso_verdict_se_from_ci(const double ci[2], double confidence, double nu)
{
    return (ci[1] - ci[0]) / (2.0 * aniso_verdict_quantile(0.5 + confidence / 2.0, nu));
}

/* e's se, recovered from its interval when it has none. */
static double
evidence_se(const aniso_verdict_evidence *e, const aniso_verdict_rules *r)
{
    if (isfinite(e->se) && e->se > 0.0)
        return e->se;
    return aniso_verdict_se_from_ci(e->ci, r->confidence, e->nu);
}

double
aniso_verdict_p_value(const aniso_verdict_evidence *e, const aniso_verdict_rules *r)
{
    double se = evidence_se(e, r), nu = e->nu;
    double d = e->slope - e->expected, p, m = r->margin;
    if (!isfinite(se) || se <= 0.0 || !isfinite(e->slope) || !isfinite(e->expected))
        return 1.0;
    /* A bound N^-p is contradicted only by a shallower slope (one-sided):
     * the null is "true slope <= -p + m", least favourable at its edge. */
    if (e->upper_bound)
        return upper_tail((d - m) / se, nu);
    /* The null "|true slope + p| <= m": the supremum over it of
     * P(|estimate + p| >= |d|) is attained at the edge nearest d, where it
     * is Q((|d| - m)/se) + Q((|d| + m)/se). */
    p = upper_tail((fabs(d) - m) / se, nu) + upper_tail((fabs(d) + m) / se, nu);
    return p > 1.0 ? 1.0 : p;
}

int
aniso_verdict_holm(const double *p, size_t m, double alpha, int *rejected, double *adjusted)
{
    size_t *order, i, j;
    double running = 0.0;
    int stop = 0;

    if (m == 0)
        return ANISO_SUCCESS;
    for (i = 0; i < m; i++)
        if (!(p[i] >= 0.0 && p[i] <= 1.0))
            return aniso_error(ANISO_EINVAL, "Holm: p-value %zu is %g, not in [0,1]", i, p[i]);
    order = malloc(m * sizeof *order);
    if (!order)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < m; i++)
        order[i] = i;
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

/* Where the sweep is: its N range and the local slope at its top. */
static void
where_text(const aniso_verdict_evidence *e, char *buf, size_t size)
{
    if (isfinite(e->slope_top))
        snprintf(buf, size, "; sweep N = %.0f..%.0f, local slope at its top %.3f (N = %.0f..%.0f)",
                 e->n_lo, e->n_hi, e->slope_top, e->top_n[0], e->top_n[1]);
    else if (isfinite(e->n_lo))
        snprintf(buf, size, "; sweep N = %.0f..%.0f", e->n_lo, e->n_hi);
    else
        buf[0] = '\0';
}

/* Whether the upper half of the sweep agrees with the claim (its own
 * two-sided interval at rules.confidence meets the claim's region) while
 * the whole sweep is further from it: the sweep looks pre-asymptotic. */
static int
upper_half_agrees(const aniso_verdict_evidence *e, const aniso_verdict_rules *r)
{
    double se_u = e->se_upper, q, d_u;
    if (!isfinite(e->slope_upper) || !(se_u > 0.0))
        return 0;
    q = aniso_verdict_quantile(0.5 + r->confidence / 2.0, e->nu_upper);
    d_u = e->slope_upper - e->expected;
    if (e->upper_bound)
        return d_u - r->margin <= q * se_u && e->slope > e->slope_upper;
    return fabs(d_u) - r->margin <= q * se_u && fabs(d_u) < fabs(e->slope - e->expected);
}

/* The FAIL reason: which null Holm rejected, the numbers, where. */
static void
fail_reason(const aniso_verdict_evidence *e, const aniso_verdict_rules *r, const char *tail,
            char *reason, size_t size)
{
    char where[200], pre[320] = "";
    double m = r->margin;
    where_text(e, where, sizeof where);
    if (upper_half_agrees(e, r))
        snprintf(pre, sizeof pre, "; the upper half of the sweep (N = %.0f..%.0f) gives %.3f "
                 "+- %.3f, which agrees with the claim: the sweep looks pre-asymptotic, a "
                 "higher top N would decide", e->upper_n[0], e->upper_n[1], e->slope_upper,
                 e->se_upper);
    if (e->upper_bound)
        snprintf(reason, size, "FAIL rule: rejected by Holm-Bonferroni over its family "
                 "of claims (null: true slope <= %.3f + %.2g); slope %.3f [%.3f, %.3f]%s%s%s",
                 e->expected, m, e->slope, e->ci[0], e->ci[1], where, pre, tail);
    else
        snprintf(reason, size, "FAIL rule: rejected by Holm-Bonferroni over its family "
                 "of claims (null: true slope within %.2g of %.3f); slope %.3f [%.3f, %.3f]"
                 "%s%s%s", m, e->expected, e->slope, e->ci[0], e->ci[1], where, pre, tail);
}

/* The transient rule: the upper half's slope differs from the whole's by
 * more than the margin, beyond its own noise.  The whole-sweep slope is
 * the efficient estimate on a superset of the upper half's points, so
 * their difference has variance se_upper^2 - se^2 (the two are
 * uncorrelated with the difference, as in a Hausman test); without
 * se_upper the whole sweep's se stands in. */
static int
transient_rule(const aniso_verdict_evidence *e, const aniso_verdict_rules *r, double se)
{
    double sd, q;
    if (!isfinite(e->slope_upper))
        return 0;
    if (isfinite(e->se_upper) && e->se_upper > 0.0) {
        /* The difference of nested slopes has variance se_upper^2 - se^2
         * only while the whole sweep's slope is the efficient one; a
         * whole-sweep SE widened by lack of fit (or one above the upper
         * half's) breaks that and would leave no noise at all: then the
         * upper half's own SE. */
        double v = e->se_upper * e->se_upper - se * se;
        sd = e->lack_of_fit || !(v > 0.0) ? e->se_upper : sqrt(v);
        q = aniso_verdict_quantile(0.5 + r->confidence / 2.0, e->nu_upper);
    } else {
        sd = se;
        q = aniso_verdict_quantile(0.5 + r->confidence / 2.0, e->nu);
    }
    return fabs(e->slope_upper - e->slope) > r->margin + q * sd;
}

int
aniso_verdict_transient(const aniso_verdict_evidence *e, const aniso_verdict_rules *r)
{
    double se = evidence_se(e, r);
    return isfinite(se) && transient_rule(e, r, se);
}

void
aniso_verdict_needed(const aniso_verdict_evidence *e, const aniso_verdict_rules *r,
                     double *r_needed, double n_needed[2], char *text, size_t size)
{
    double se = evidence_se(e, r), d, excess, need, R = e->realizations, Rn, qf, qp, qh;
    text[0] = '\0';
    if (r_needed)
        *r_needed = NAN;
    if (n_needed)
        n_needed[0] = n_needed[1] = NAN;
    if (!isfinite(e->expected) || !isfinite(e->slope) || !isfinite(se) || !(se > 0.0))
        return;
    if (e->lack_of_fit || aniso_verdict_transient(e, r)) {
        double lo = sqrt(e->n_lo * e->n_hi);
        if (n_needed) {
            n_needed[0] = lo;
            n_needed[1] = 4.0 * e->n_hi;
        }
        snprintf(text, size, "to decide: a sweep past the transient, N = %.0f..%.0f (the "
                 "start of the upper half to 4 times the top; verify --budget does this)", lo,
                 4.0 * e->n_hi);
        return;
    }
    d = e->slope - e->expected;
    excess = e->upper_bound ? d - r->margin : fabs(d) - r->margin;
    qf = aniso_verdict_quantile(1.0 - r->alpha, e->nu);
    qp = aniso_verdict_quantile(1.0 - r->tost_level, e->nu);
    qh = aniso_verdict_quantile(0.5 + r->confidence / 2.0, e->nu);
    if (excess > 0.0)
        need = excess / qf;              /* a FAIL at the measured slope */
    else {
        need = -excess / qp;             /* a PASS at the measured slope */
        if (r->max_halfwidth / qh < need)
            need = r->max_halfwidth / qh;
    }
    if (!(need > 0.0) || !isfinite(R) || !(R > 0.0)) {
        snprintf(text, size, "to decide: a smaller standard error than %.3g (the slope sits "
                 "on the margin's edge: more realisations and a longer sweep)", se);
        return;
    }
    Rn = ceil(R * (se / need) * (se / need));
    if (r_needed)
        *r_needed = Rn;
    if (n_needed) {
        n_needed[0] = e->n_lo;
        n_needed[1] = e->n_hi;
    }
    if (isfinite(e->seconds) && e->seconds > 0.0)
        snprintf(text, size, "to decide: se %.3g instead of %.3g, about R = %.0f realisations "
                 "over N = %.0f..%.0f (about %.0f s at the speed of this run)", need, se, Rn,
                 e->n_lo, e->n_hi, e->seconds * Rn / R);
    else
        snprintf(text, size, "to decide: se %.3g instead of %.3g, about R = %.0f realisations "
                 "over N = %.0f..%.0f", need, se, Rn, e->n_lo, e->n_hi);
}

/* PASS and the reasons of a withheld one: TOST at tost_level per side,
 * i.e. the (1 - 2 tost_level) interval tci inside the claim's region. */
static aniso_verdict
pass_or_not(const aniso_verdict_evidence *e, const aniso_verdict_rules *r, const double tci[2],
            int transient, const char *tail, char *reason, size_t size)
{
    const double *ci = e->ci, m = r->margin, x = e->expected;
    double half = (ci[1] - ci[0]) / 2.0, lo = x - m, hi = x + m;
    double lvl = 100.0 * (1.0 - 2.0 * r->tost_level), side = 100.0 * r->tost_level;
    int inside = e->upper_bound ? tci[1] <= hi : (tci[0] >= lo && tci[1] <= hi);
    char where[200], need[300], test[120];
    where_text(e, where, sizeof where);
    if (e->upper_bound) /* a one-sided test: the one-sided bound at tost_level */
        lvl = 100.0 * (1.0 - r->tost_level);
    if (e->upper_bound) /* what the PASS rule looks at, named for what it is */
        snprintf(test, sizeof test, "the one-sided %.3g %% bound %.3f", lvl, tci[1]);
    else
        snprintf(test, sizeof test, "the %.3g %% interval [%.3f, %.3f]", lvl, tci[0], tci[1]);
    if (inside && half > r->max_halfwidth) {
        aniso_verdict_needed(e, r, NULL, NULL, need, sizeof need);
        snprintf(reason, size, "%s meets the PASS rule but the %.0f %% interval has a "
                 "half-width %.3f above %.3f%s; %s", test, 100.0 * r->confidence, half,
                 r->max_halfwidth, where,
                 need[0] ? need : "more realisations or a longer sweep needed");
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    if (inside && transient) {
        aniso_verdict_needed(e, r, NULL, NULL, need, sizeof need);
        snprintf(reason, size, "%s meets the PASS rule, but the upper half of the sweep gives "
                 "%.3f (whole %.3f): not yet asymptotic, no PASS%s; %s", test, e->slope_upper,
                 e->slope, where, need);
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    if (inside) {
        if (e->upper_bound)
            snprintf(reason, size, "PASS rule (bound, one-sided test at %.3g %%): the "
                     "one-sided %.3g %% bound %.3f is at or below %.3f + %.2g = %.3f%s", side,
                     lvl, tci[1], x, m, hi, where);
        else
            snprintf(reason, size, "PASS rule (equivalence, TOST at %.3g %% per side): the "
                     "%.3g %% interval [%.3f, %.3f] lies within %.3f +- %.2g = [%.3f, %.3f]%s",
                     side, lvl, tci[0], tci[1], x, m, lo, hi, where);
        return ANISO_VERDICT_PASS;
    }
    aniso_verdict_needed(e, r, NULL, NULL, need + 2, sizeof need - 2);
    if (need[2]) {
        need[0] = ';';
        need[1] = ' ';
    } else
        need[0] = '\0';
    if (e->upper_bound)
        snprintf(reason, size, "the one-sided %.3g %% bound %.3f is above %.3f (PASS needs it "
                 "<= %.3f + %.2g), but the bound is not rejected after Holm%s%s%s", lvl,
                 tci[1], hi, x, m, where, tail, need);
    else
        snprintf(reason, size, "the %.3g %% interval [%.3f, %.3f] is not within %.3f +- %.2g "
                 "(PASS needs it inside), and the claim is not rejected after Holm%s%s%s", lvl,
                 tci[0], tci[1], x, m, where, tail, need);
    return ANISO_VERDICT_INCONCLUSIVE;
}

aniso_verdict
aniso_verdict_base(const aniso_verdict_evidence *e, const aniso_verdict_rules *r, int rejected,
                   char *reason, size_t reason_size)
{
    double half = (e->ci[1] - e->ci[0]) / 2.0, se = evidence_se(e, r), q, tci[2];
    int transient;
    char tail[160] = "";

    if (!isfinite(e->expected)) {
        snprintf(reason, reason_size, "no symbolic prediction (the monomial law does not apply)");
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    if (!isfinite(e->slope) || !isfinite(half) || !isfinite(se)) {
        snprintf(reason, reason_size, "no slope could be fitted (too few N with a positive "
                 "variance)");
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    /* A sweep still in its transient has no single slope: the upper half
     * of the sweep differs from the whole, in either direction. */
    transient = transient_rule(e, r, se);
    if (transient)
        snprintf(tail, sizeof tail, "; the upper half of the sweep gives %.3f (whole %.3f): not "
                 "yet asymptotic", e->slope_upper, e->slope);
    /* A significant rejection is never hidden, not even by the transient
     * rule: it only withholds a PASS. */
    if (rejected) {
        fail_reason(e, r, tail, reason, reason_size);
        return ANISO_VERDICT_FAIL;
    }
    q = aniso_verdict_quantile(1.0 - r->tost_level, e->nu);
    tci[0] = e->slope - q * se;
    tci[1] = e->slope + q * se;
    return pass_or_not(e, r, tci, transient, tail, reason, reason_size);
}

/* Put "head (old reason)" into reason; truncating a long one is fine: its
 * start says the rule. */
static void
reason_prefix(char *reason, size_t size, const char *head)
{
    char big[2048];
    snprintf(big, sizeof big, "%s (%s)", head, reason);
    snprintf(reason, size, "%s", big);
}

/* The model integral of the measured profiles and the measurement agree
 * over the N both sweeps share: the model's slope lies in the measured
 * interval widened by the margin. */
static int
model_matches_measurement(const aniso_verdict_evidence *e, double m)
{
    return isfinite(e->model_slope_common) && isfinite(e->slope_common)
           && isfinite(e->slope_common_ci[0]) && isfinite(e->slope_common_ci[1])
           && e->model_slope_common >= e->slope_common_ci[0] - m
           && e->model_slope_common <= e->slope_common_ci[1] + m;
}

/* A spectrum claim's rate is the fitted monomial model's; where that
 * model is shown (per N, with numbers) not to describe the sampler, its
 * rate is not the sampler's: neither a PASS nor a FAIL of it means
 * anything about the sampler.  The measurement's own decision stays in the
 * reason, so a rejection is visible. */
static aniso_verdict
nomodel_rule(const aniso_verdict_evidence *e, aniso_verdict base, char *reason, size_t size)
{
    char head[640];
    const char *note = e->model_applies_note ? e->model_applies_note : "";
    const char *pre = "model does not apply: ";
    if (!strncmp(note, pre, strlen(pre)))
        note += strlen(pre);
    if (isfinite(e->expected))
        snprintf(head, sizeof head, "model does not apply: %s; the symbolic rate %s is not "
                 "this sampler's (measured %.3f [%.3f, %.3f] %s)", note,
                 e->rate_text ? e->rate_text : "", e->slope, e->ci[0], e->ci[1],
                 base == ANISO_VERDICT_FAIL ? "REJECTS it" : base == ANISO_VERDICT_PASS
                 ? "would PASS" : "is inconclusive");
    else
        snprintf(head, sizeof head, "model does not apply: %s; no symbolic rate", note);
    reason_prefix(reason, size, head);
    return ANISO_VERDICT_NOMODEL;
}

/* A slope that does not describe the sweep pins no rate: no PASS, and no
 * demotion of a FAIL that rests on comparing slopes. */
static aniso_verdict
lack_of_fit_rule(const aniso_verdict_evidence *e, aniso_verdict base, char *reason, size_t size)
{
    char head[640];
    if (base == ANISO_VERDICT_PASS) {
        snprintf(head, sizeof head, "lack of fit: ln variance is not a line over the sweep "
                 "(reduced chi^2 %.3g, p %.2g): compare per N with the predictions; the "
                 "slope's PASS is withheld", e->chi2_red, e->lof_p);
        reason_prefix(reason, size, head);
        return ANISO_VERDICT_INCONCLUSIVE;
    }
    if (base == ANISO_VERDICT_FAIL) {
        snprintf(head, sizeof head, "FAIL; lack of fit too (reduced chi^2 %.3g, p %.2g): "
                 "compare per N", e->chi2_red, e->lof_p);
        reason_prefix(reason, size, head);
    } else if (base == ANISO_VERDICT_INCONCLUSIVE && isfinite(e->chi2_red)) {
        /* the interval in the reason is the widened one: say why it is wide */
        snprintf(head, sizeof head, "lack of fit: ln variance is not a line over the sweep "
                 "(reduced chi^2 %.3g, p %.2g), which widens the interval by %.2g",
                 e->chi2_red, e->lof_p, sqrt(e->chi2_red > 1.0 ? e->chi2_red : 1.0));
        reason_prefix(reason, size, head);
    }
    return base;
}

aniso_verdict
aniso_verdict_decide(const aniso_verdict_evidence *e, const aniso_verdict_rules *r,
                     int rejected, double p_holm, char *reason, size_t reason_size)
{
    char head[640];
    aniso_verdict base = aniso_verdict_base(e, r, rejected, reason, reason_size);
    /* Published and user rates do not come from the model: for them a
     * model that does not apply explains nothing. */
    if (e->spectrum && e->model_applies == 0)
        return nomodel_rule(e, base, reason, reason_size);
    if (e->lack_of_fit)
        return lack_of_fit_rule(e, base, reason, reason_size);
    if (base != ANISO_VERDICT_FAIL)
        return base;
    /* Rejected at the measured N, but the rate holds far out in a model
     * whose agreement with the measurement at the measured N was itself
     * tested (per N, and by slope where the model integral exists). */
    if (e->asymptotic_holds && e->asymptotic_pre && e->model_applies == 1
        && (!isfinite(e->model_slope_common) || model_matches_measurement(e, r->margin))) {
        snprintf(head, sizeof head, "PREASYMPTOTIC rule: rejected at the measured N (slope "
                 "%.3f [%.3f, %.3f], Holm p %.2g), but holds asymptotically in the model (local "
                 "slope %.3f at N = 2^%.0f); the measured range is pre-asymptotic (local slope "
                 "%.3f at N = %.0f); the model agrees with the measurement there (per N%s)",
                 e->slope, e->ci[0], e->ci[1], p_holm, e->asymptotic_slope, r->far_log2n,
                 e->asymptotic_local, e->n_hi,
                 isfinite(e->model_slope_common) ? " and by slope over the common N" : "");
        reason_prefix(reason, reason_size, head);
        return ANISO_VERDICT_PREASYMPTOTIC;
    }
    /* The symbolic rate rests on the monomial law.  When, over the same
     * N, the measured profiles integrate to the measured slope while the
     * symbolic rate is elsewhere, the measurement refutes the symbolic
     * step, not the sampler: a finding about the theory, shown as such.
     * Anything else stays a FAIL. */
    if (e->spectrum && e->model_disagrees && model_matches_measurement(e, r->margin)) {
        snprintf(head, sizeof head, "THEORY rule: the symbolic rate %.3f is rejected, but over "
                 "N = %.0f..%.0f the measured profiles integrate to %.3f, within the measured "
                 "%.3f [%.3f, %.3f] +- %.2g: the monomial law, not the sampler, is refuted",
                 e->expected, e->common_n[0], e->common_n[1], e->model_slope_common,
                 e->slope_common, e->slope_common_ci[0], e->slope_common_ci[1], r->margin);
        reason_prefix(reason, reason_size, head);
        return ANISO_VERDICT_THEORY;
    }
    return base;
}

int
aniso_verdict_hidden(const aniso_verdict_evidence *e, aniso_verdict v,
                     const aniso_verdict_rules *r, double *gap_out)
{
    double half = (e->ci[1] - e->ci[0]) / 2.0;
    /* A bound O(N^-p) is contradicted only by a shallower slope: cmj's
     * N^-3 on the Gaussian is no discrepancy with O(N^-2). */
    double gap = e->upper_bound ? e->slope - e->expected : fabs(e->expected - e->slope);
    if (gap_out)
        *gap_out = gap;
    if (!(isfinite(gap) && isfinite(half)) || gap <= r->hidden_halfwidths * half
        || gap <= r->hidden_gap)
        return 0;
    return v == ANISO_VERDICT_PASS || v == ANISO_VERDICT_INCONCLUSIVE;
}
