/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* json.c: a verify run as one JSON document, the one writer of a verify
 * result (`aniso verify --json` prints it; see verify.h). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "../core/error.h"
#include "../core/rng.h"
#include "verify.h"

/* A number, or null when it is not finite (JSON has no NaN). */
static json_t *
jnum(double x)
{
    return isfinite(x) ? json_real(x) : json_null();
}

static json_t *
jpair(const double v[2])
{
    json_t *a = json_array();
    json_array_append_new(a, jnum(v[0]));
    json_array_append_new(a, jnum(v[1]));
    return a;
}

static json_t *
direction_json(const aniso_verify_direction *d)
{
    json_t *e = json_object();
    json_object_set_new(e, "direction", json_string(d->label));
    json_object_set_new(e, "lattice", json_boolean(d->lattice));
    json_object_set_new(e, "b_k", jnum(d->b_k));
    json_object_set_new(e, "b_k_ci", jpair(d->b_k_ci));
    json_object_set_new(e, "rho_k", jnum(d->rho_k));
    json_object_set_new(e, "N_k", jnum(d->N_k));
    json_object_set_new(e, "c_k", jnum(d->c_k));
    json_object_set_new(e, "c_k_ci", jpair(d->c_k_ci));
    json_object_set_new(e, "gamma_k", jnum(d->gamma_k));
    json_object_set_new(e, "g_k", jnum(d->g_k));
    json_object_set_new(e, "g_k_ci", jpair(d->g_k_ci));
    json_object_set_new(e, "g_used", jnum(d->g_used));
    json_object_set_new(e, "flat", json_boolean(d->flat));
    json_object_set_new(e, "b_used", jnum(d->b_used));
    json_object_set_new(e, "c_used", jnum(d->c_used));
    json_object_set_new(e, "b_snapped", json_boolean(d->b_snapped));
    json_object_set_new(e, "c_snapped", json_boolean(d->c_snapped));
    json_object_set_new(e, "c_undetermined", json_boolean(d->c_undetermined));
    return e;
}

/* The seconds a claim's "to decide" would take at the run's speed r_seconds
 * (the sweeps scale with the realisations); NaN when unknown. */
static double
need_seconds(const aniso_verify_claim *c, double r_seconds)
{
    if (!isfinite(c->need_realizations) || !(c->realizations > 0))
        return NAN;
    return r_seconds * c->need_realizations / (double) c->realizations;
}

static json_t *
claim_json(const aniso_verify_claim *c, double r_seconds)
{
    json_t *e = json_object();
    json_object_set_new(e, "integrand", json_string(c->integrand));
    json_object_set_new(e, "label", json_string(c->label));
    json_object_set_new(e, "class", json_string(c->integrand_class));
    json_object_set_new(e, "source", json_string(c->source));
    json_object_set_new(e, "sheared", json_boolean(c->sheared));
    json_object_set_new(e, "rate", json_string(c->rate_text));
    json_object_set_new(e, "bound", json_string(c->upper_bound ? "O" : "Theta"));
    json_object_set_new(e, "p", jnum(c->rate.p));
    json_object_set_new(e, "log_power", json_integer(c->rate.q));
    json_object_set_new(e, "expected_slope", jnum(c->expected_slope));
    json_object_set_new(e, "rule", json_string(c->rule));
    json_object_set_new(e, "model_slope", jnum(c->model_slope));
    json_object_set_new(e, "model", json_string(c->model_note));
    json_object_set_new(e, "asymptotic_slope", jnum(c->asymptotic_slope));
    json_object_set_new(e, "asymptotic_local_slope",
                        jnum(c->asymptotic_local));
    json_object_set_new(e, "asymptotic_holds", json_boolean(c->asymptotic_holds));
    json_object_set_new(e, "pre_asymptotic", json_boolean(c->asymptotic_pre));
    json_object_set_new(e, "asymptotic", json_string(c->asymptotic_note));
    json_object_set_new(e, "model_applies", c->model_applies < 0
                                                ? json_null()
                                                : json_boolean(c->model_applies));
    json_object_set_new(e, "model_applies_note", json_string(c->model_applies_note));
    json_object_set_new(e, "slope", jnum(c->slope));
    json_object_set_new(e, "slope_ci", jpair(c->slope_ci));
    json_object_set_new(e, "slope_se", jnum(c->slope_se));
    json_object_set_new(e, "slope_nu", jnum(c->slope_nu));
    json_object_set_new(e, "slope_upper_half", jnum(c->slope_upper));
    json_object_set_new(e, "slope_upper_half_se", jnum(c->slope_upper_se));
    json_object_set_new(e, "upper_half_n", jpair(c->upper_n));
    json_object_set_new(e, "slope_top", jnum(c->slope_top));
    json_object_set_new(e, "top_n", jpair(c->top_n));
    json_object_set_new(e, "model_slope_common", jnum(c->model_slope_common));
    json_object_set_new(e, "slope_common", jnum(c->slope_common));
    json_object_set_new(e, "slope_common_ci", jpair(c->slope_common_ci));
    json_object_set_new(e, "common_n", jpair(c->common_n));
    json_object_set_new(e, "n_range", json_pack("[o, o]", jnum(c->n_lo), jnum(c->n_hi)));
    json_object_set_new(e, "realizations", json_integer((json_int_t) c->realizations));
    json_object_set_new(e, "tolerance", jnum(c->tolerance));
    json_object_set_new(e, "margin", jnum(c->tolerance));
    json_object_set_new(e, "p_value", jnum(c->p_value));
    json_object_set_new(e, "p_holm", jnum(c->p_holm));
    json_object_set_new(e, "verdict", json_string(aniso_verify_verdict_name(c->verdict)));
    json_object_set_new(e, "reason", json_string(c->reason));
    json_object_set_new(e, "lack_of_fit", json_boolean(c->lack_of_fit));
    json_object_set_new(e, "lof_p", jnum(c->lof_p));
    if (c->look)
        json_object_set_new(e, "look", json_integer(c->look));
    /* Time-dependent numbers only under a key "seconds" (a run on another
     * machine differs there alone). */
    json_object_set_new(e, "to_decide", isfinite(c->need_n[0])
                                            ? json_pack("{s:o, s:o, s:o}", "realizations",
                                                        jnum(c->need_realizations), "n_range",
                                                        jpair(c->need_n), "seconds",
                                                        jnum(need_seconds(c, r_seconds)))
                                            : json_null());
    return e;
}

static json_t *achieves_json(const aniso_verify_result *r);

static json_t *
result_json(const aniso_verify_result *r)
{
    json_t *o = json_object(), *dirs = json_array(), *claims = json_array();
    size_t i;
    json_object_set_new(o, "sampler", json_string(r->sampler));
    json_object_set_new(o, "dim", json_integer((json_int_t) r->dim));
    json_object_set_new(o, "deterministic", json_boolean(r->deterministic));
    json_object_set_new(o, "seconds", json_real(r->seconds));
    for (i = 0; i < r->ndirections; i++)
        json_array_append_new(dirs, direction_json(&r->directions[i]));
    for (i = 0; i < r->nclaims; i++)
        json_array_append_new(claims, claim_json(&r->claims[i], r->seconds));
    json_object_set_new(o, "directions", dirs);
    json_object_set_new(o, "claims", claims);
    json_object_set_new(o, "achieves", achieves_json(r));
    if (r->looks) {
        json_t *lk = json_array();
        for (i = 0; i < r->looks && i < ANISO_VERIFY_MAX_LOOKS; i++)
            json_array_append_new(lk, json_pack("{s:o, s:o, s:o}", "n_range",
                                                jpair(r->look_n[i]), "realizations",
                                                jnum(r->look_r[i]), "seconds",
                                                jnum(r->look_seconds[i])));
        json_object_set_new(o, "looks", lk);
    }
    return o;
}

int
aniso_verify_achievement(const aniso_verify_result *r, size_t k, char *buf, size_t size)
{
    const aniso_verify_claim *c;
    char pred[160];
    if (k >= r->nclaims || strcmp(r->claims[k].source, "spectrum"))
        return 0;
    c = &r->claims[k];
    if (c->verdict == ANISO_VERDICT_NOMODEL)
        snprintf(pred, sizeof pred, "no symbolic rate (the fitted model does not describe "
                 "its variance; %s is not its rate)", c->rate_text);
    else if (!isfinite(c->expected_slope))
        snprintf(pred, sizeof pred, "no symbolic rate");
    else
        snprintf(pred, sizeof pred, "predicted %s (slope %.3f)", c->rate_text,
                 c->expected_slope);
    if (!isfinite(c->slope))
        /* an exact integration (variance 0) or too few positive variances */
        snprintf(buf, size, "%s: %s, no slope measured (the variance is 0 or positive at too "
                 "few N): %s", c->label, pred, aniso_verify_verdict_name(c->verdict));
    else
        snprintf(buf, size, "%s: %s, measured %.3f [%.3f, %.3f] over N = %.0f..%.0f: %s",
                 c->label, pred, c->slope, c->slope_ci[0], c->slope_ci[1], c->n_lo, c->n_hi,
                 aniso_verify_verdict_name(c->verdict));
    return 1;
}

/* The "achieves" lines of r as JSON: per spectrum claim its label, rate,
 * slopes, verdict and the sentence of aniso_verify_achievement. */
static json_t *
achieves_json(const aniso_verify_result *r)
{
    json_t *a = json_array();
    size_t k;
    for (k = 0; k < r->nclaims; k++) {
        const aniso_verify_claim *c = &r->claims[k];
        char line[512];
        int has_rate = isfinite(c->expected_slope) && c->verdict != ANISO_VERDICT_NOMODEL;
        if (!aniso_verify_achievement(r, k, line, sizeof line))
            continue;
        json_array_append_new(a, json_pack("{s:s, s:o, s:o, s:o, s:o, s:o, s:s, s:s}",
                                           "integrand", c->label, "rate",
                                           has_rate ? json_string(c->rate_text) : json_null(),
                                           "expected_slope", jnum(has_rate ? c->expected_slope
                                                                           : NAN),
                                           "slope", jnum(c->slope), "slope_ci",
                                           jpair(c->slope_ci), "n_range",
                                           json_pack("[o,o]", jnum(c->n_lo), jnum(c->n_hi)),
                                           "verdict", aniso_verify_verdict_name(c->verdict),
                                           "text", line));
    }
    return a;
}

void
aniso_verify_count(aniso_verify_result *const *results, size_t nres, aniso_verify_counts *n)
{
    size_t i, k;
    memset(n, 0, sizeof *n);
    for (i = 0; i < nres; i++) {
        n->claims += results[i]->nclaims;
        for (k = 0; k < results[i]->nclaims; k++) {
            aniso_verdict v = results[i]->claims[k].verdict;
            n->fail += v == ANISO_VERDICT_FAIL;
            n->pass += v == ANISO_VERDICT_PASS;
            n->inconclusive += v == ANISO_VERDICT_INCONCLUSIVE;
            n->theory += v == ANISO_VERDICT_THEORY;
            n->nomodel += v == ANISO_VERDICT_NOMODEL;
            n->preasymptotic += v == ANISO_VERDICT_PREASYMPTOTIC;
        }
        /* issue 11: a discrepancy beyond twice the half-width and 0.25
         * must read FAIL or a finding, never PASS or INCONCLUSIVE. */
        n->hidden += aniso_verify_hidden_discrepancies(results[i], NULL, 0);
    }
}

/* The rules in words, with their numbers. */
static json_t *
rules_json(const aniso_verdict_rules *r)
{
    return json_pack("{s:s, s:s, s:s, s:s, s:s, s:s, s:s, s:f, s:f}",
                     "fail", "rejected by Holm-Bonferroni over every claim of the run",
                     "pass", "tight: the whole interval within margin of -p (TOST); "
                     "bound: the interval's upper end <= -p + margin",
                     "inconclusive", "neither; or a PASS withheld (not yet asymptotic, "
                     "half-width above max_halfwidth)",
                     "theory", "a rejected spectrum claim whose model integral agrees "
                     "with the measurement at the same N",
                     "nomodel", "model does not apply: a spectrum claim whose fitted "
                     "monomial model does not describe the sampler's variance per N "
                     "(no symbolic rate; the measurement's decision is in the reason)",
                     "preasymptotic", "rejected at the measured N, but holds far out "
                     "(N = 2^40) in a model tested to agree with the measurement there",
                     "lack_of_fit", "ln variance not a line over the sweep: no PASS "
                     "(INCONCLUSIVE, compare per N); a FAIL stays a FAIL",
                     "margin", r->margin, "confidence", r->confidence);
}

int
aniso_verify_json(aniso_verify_result *const *results, size_t nres,
                  const aniso_verify_options *vo, const char *command, char **text)
{
    json_t *o = json_object(), *arr = json_array();
    aniso_verify_counts n;
    size_t i;

    *text = NULL;
    if (vo && aniso_layout_check(vo->layout, aniso_verify_layout(), "verify/verify.h",
                                 "verify JSON")) {
        json_decref(o);
        json_decref(arr);
        return ANISO_EINVAL;
    }
    aniso_verify_count(results, nres, &n);
    for (i = 0; i < nres; i++)
        json_array_append_new(arr, result_json(results[i]));
    json_object_set_new(o, "results", arr);
    json_object_set_new(o, "summary", json_pack("{s:I, s:I, s:I, s:I, s:I, s:I, s:I, s:I}",
                        "claims", (json_int_t) n.claims, "pass", (json_int_t) n.pass, "fail",
                        (json_int_t) n.fail, "inconclusive", (json_int_t) n.inconclusive,
                        "theory", (json_int_t) n.theory, "nomodel", (json_int_t) n.nomodel,
                        "preasymptotic", (json_int_t) n.preasymptotic,
                        "hidden_discrepancies", (json_int_t) n.hidden));
    json_object_set_new(o, "rules", rules_json(&vo->rules));
    {
        /* The families' sizes (rules.family): user claims apart, or all in one. */
        size_t nuser = 0, k;
        for (i = 0; i < nres; i++)
            for (k = 0; k < results[i]->nclaims; k++)
                nuser += !strcmp(results[i]->claims[k].source, "user");
        if (vo->rules.family == ANISO_VERDICT_FAMILY_ALL)
            nuser = 0;
        json_object_set_new(o, "multiple_testing",
                            json_pack("{s:s, s:f, s:I, s:s, s:I, s:I}", "method",
                                      "Holm-Bonferroni", "alpha", vo->rules.alpha, "family",
                                      (json_int_t) n.claims, "grouping",
                                      vo->rules.family == ANISO_VERDICT_FAMILY_ALL ? "all"
                                                                                   : "user",
                                      "family_defaults", (json_int_t) (n.claims - nuser),
                                      "family_user", (json_int_t) nuser));
    }
    json_object_set_new(o, "provenance", json_pack("{s:s, s:I, s:s, s:s}", "version",
                        PACKAGE_VERSION, "seed", (json_int_t) vo->seed, "rng",
                        aniso_rng_name(), "command", command ? command : ""));
    *text = json_dumps(o, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    json_decref(o);
    if (!*text)
        return aniso_error(ANISO_ENOMEM, "verify: out of memory for the JSON document");
    return ANISO_SUCCESS;
}
