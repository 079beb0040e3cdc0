/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* report/collect_verify.c: the variance sweeps, predicted rates and
 * verdicts, all taken from aniso_verify_sampler() through verify.h (the
 * report never judges). */
#include <config.h>

#ifndef _GNU_SOURCE
#define _GNU_SOURCE 1
#endif

#include "internal.h"

/* A reference rate drawn over a variance plot. */
typedef struct {
    double slope, q;
    char text[64];     /* "N^-3/2" */
    char who[48];      /* "spectrum", "published" */
} theory_line;

static const char *
variance_figure(rctx *c, const char *id, const char *label, const char *cls_text,
                const aniso_variance_result *r, const theory_line *th, size_t nth)
{
    static const char *const thcol[3] = { "#D55E00", "#CC79A7", "#E69F00" };
    size_t i, k, m = r->count;
    double *n = malloc((m ? m : 1) * sizeof *n), *t = malloc((m ? m : 1) * sizeof *t);
    double *var = malloc((m ? m : 1) * sizeof *var), *lo = malloc((m ? m : 1) * sizeof *lo);
    double *hi = malloc((m ? m : 1) * sizeof *hi), *pr = malloc((m ? m : 1) * sizeof *pr);
    char title[400], cap[2400], lfit[200], lth[3][200], lme[200], name[128], extra[300];
    char cextra[300], thtext[400], e1[1200], e2[200], e3[1200], e4[1200];
    aniso_plot *pl = NULL;
    int anypred = 0;
    char *nm = aniso_rpt_gp_name(c), *lab = aniso_plot_escape(label);
    const char *fig = NULL;

    if (!n || !t || !var || !lo || !hi || !pr || !lab) {
        aniso_rpt_problem(c, "variance", "out of memory");
        goto out;
    }
    for (i = 0; i < m; i++) {
        const aniso_variance_point *p = &r->points[i];
        n[i] = (double) p->n;
        var[i] = p->variance;
        lo[i] = isfinite(p->lower) ? p->lower : p->variance;
        hi[i] = isfinite(p->upper) ? p->upper : p->variance;
        pr[i] = p->predicted;
        anypred |= isfinite(p->predicted);
    }
    if (r->sheared) {
        snprintf(extra, sizeof extra, ", samples sheared by s = %.3g", r->shear);
        snprintf(cextra, sizeof cextra, ", samples sheared by s = %.3g (x' = x + s u, "
                 "y' = y + s v)", r->shear);
    } else {
        extra[0] = cextra[0] = '\0';
    }
    snprintf(title, sizeof title, "%s: variance of the estimate of ∫f\nf = %s%s", nm ? nm : "",
             lab, extra);
    snprintf(name, sizeof name, "variance-%s", id);
    pl = aniso_rpt_figure_new(title, "number of samples N", 1, "variance of the estimate", 1,
                              640, 480, "bottom left");
    if (!pl)
        goto out;
    aniso_plot_column(pl, "n", n, m);
    aniso_plot_column(pl, "variance", var, m);
    aniso_plot_column(pl, "lower", lo, m);
    aniso_plot_column(pl, "upper", hi, m);
    aniso_plot_column(pl, "predicted", pr, m);
    snprintf(lme, sizeof lme, "measured, %zu shifted realisations (%.0f%% interval)",
             r->realizations, 100 * r->confidence);
    aniso_rpt_errorbars(pl, "n", "variance", "lower", "upper", lme, NULL, 0);
    if (anypred) {
        aniso_rpt_series(pl, ANISO_PLOT_LINESPOINTS, "n", "predicted",
                         "predicted from the point sets' spectra (exact identity)", "#009E73",
                         0.7, 1);
    }
    if (isfinite(r->fit.slope) && isfinite(r->fit.intercept)) {
        if (isfinite(r->fit.slope_lo))
            snprintf(lfit, sizeof lfit, "fitted slope %.3f [%.3f, %.3f]", r->fit.slope,
                     r->fit.slope_lo, r->fit.slope_hi);
        else
            snprintf(lfit, sizeof lfit, "fitted slope %.3f", r->fit.slope);
        aniso_rpt_power(pl, "n", "fit", exp(r->fit.intercept), r->fit.slope, lfit, "#0072B2", 0,
                        0.7);
    }
    thtext[0] = '\0';
    for (k = 0; k < nth && k < 3 && isfinite(r->fit.slope) && m; k++) {
        /* The predicted rate through the fitted line's value at the middle N: only its
         * slope is predicted. */
        double lm = 0.5 * (log(n[0]) + log(n[m - 1]));
        double yfit = r->fit.intercept + r->fit.slope * lm;
        double q = isfinite(th[k].q) ? th[k].q : 0.0;
        double c0 = yfit - th[k].slope * lm - q * log(lm);
        char col[16];
        size_t used = strlen(thtext);
        if (!isfinite(th[k].slope))
            continue;
        for (i = 0; i < m; i++)
            t[i] = exp(c0 + th[k].slope * log(n[i]) + q * log(log(n[i])));
        snprintf(col, sizeof col, "theory_%zu", k);
        aniso_plot_column(pl, col, t, m);
        {
            char gr[128];
            aniso_rpt_gp_rate(gr, sizeof gr, th[k].text);
            snprintf(lth[k], sizeof lth[k], "%s rate %s (slope %.3g)", th[k].who, gr,
                     th[k].slope);
        }
        aniso_rpt_series(pl, ANISO_PLOT_LINES, "n", col, lth[k], thcol[k], 0, 1);
        snprintf(thtext + used, sizeof thtext - used, "%s%s rate %s", used ? "; " : "",
                 th[k].who, th[k].text);
    }
    {
        int anypos = 0;
        for (i = 0; i < m; i++)
            anypos |= var[i] > 0 && isfinite(var[i]);
        aniso_plot_note(pl, anypos ? "a random shift per realisation; rate lines go through "
                                     "the fit at the middle N: only slopes are predicted"
                                   : "the measured variance is zero at every N: exact "
                                     "integration, nothing to draw on a log axis");
    }
    snprintf(cap, sizeof cap, "Variance of the estimate (1/N) Σ f(x<sub>k</sub> + s) of ∫f for "
             "%s (%s%s) against N, over %zu realisations each with its own uniform random "
             "shift s, with %.0f%% chi-square intervals. %s Blue: the weighted least-squares "
             "fit of log variance on log N%s%s.", aniso_rpt_esc(e1, sizeof e1, r->integrand_description),
             aniso_rpt_esc(e2, sizeof e2, cls_text), cextra, r->realizations, 100 * r->confidence,
             anypred ? "Green: the variance predicted from the same point sets by the exact "
                       "identity Var = N<sup>−2</sup> Σ<sub>j,k</sub> A(x<sub>j</sub> − "
                       "x<sub>k</sub>) − I² (doc/theory.md §2); it must agree with the "
                       "measurement within the interval."
                     : aniso_rpt_esc(e3, sizeof e3, r->prediction_note),
             thtext[0] ? "; dashed: the predicted rates, " : "", aniso_rpt_esc(e4, sizeof e4, thtext));
    fig = aniso_rpt_figure(c, pl, name, title, cap);
    pl = NULL;
out:
    aniso_plot_free(pl);
    free(nm);
    free(lab);
    free(n);
    free(t);
    free(var);
    free(lo);
    free(hi);
    free(pr);
    return fig;
}

/* The measured sweep r of verify's result as the report's variance entry
 * (id: its file-name part, label: verify's name of the sweep, cls: the
 * integrand class of its claims). */
static json_t *
variance_json(const char *id, const char *label, const char *cls,
              const aniso_variance_result *r)
{
    json_t *o = json_object(), *pts = json_array();
    size_t i;
    char ref[64];
    json_object_set_new(o, "id", json_string(id));
    json_object_set_new(o, "integrand", json_string(r->integrand));
    json_object_set_new(o, "label", json_string(label));
    json_object_set_new(o, "description", json_string(r->integrand_description));
    json_object_set_new(o, "class", json_string(cls));
    json_object_set_new(o, "sheared", json_boolean(r->sheared != 0));
    json_object_set_new(o, "shear", jnum(r->sheared ? r->shear : NAN));
    json_object_set_new(o, "shear_note", json_null());
    snprintf(ref, sizeof ref, "%.17g", r->reference);
    json_object_set_new(o, "reference", jnum(r->reference));
    json_object_set_new(o, "reference_text", json_string(ref));
    json_object_set_new(o, "reference_method", json_string("the integrand's reference integral"));
    json_object_set_new(o, "realizations", json_integer((json_int_t) r->realizations));
    json_object_set_new(o, "confidence", jnum(r->confidence));
    json_object_set_new(o, "deterministic", json_boolean(r->deterministic));
    json_object_set_new(o, "prediction_note", json_string(r->prediction_note));
    json_object_set_new(o, "slope", jnum(r->fit.slope));
    json_object_set_new(o, "slope_ci", jpair2(r->fit.slope_lo, r->fit.slope_hi));
    json_object_set_new(o, "intercept", jnum(r->fit.intercept));
    json_object_set_new(o, "fit_n_range", jpair2(r->fit.n_min, r->fit.n_max));
    json_object_set_new(o, "chi2_red", jnum(r->fit.chi2_red));
    json_object_set_new(o, "predicted_slope", r->predicted_fit.points_used
                                                  ? jnum(r->predicted_fit.slope) : json_null());
    json_object_set_new(o, "predicted_slope_ci",
                        r->predicted_fit.points_used
                            ? jpair2(r->predicted_fit.slope_lo, r->predicted_fit.slope_hi)
                            : jpair2(NAN, NAN));
    json_object_set_new(o, "seconds", jnum(r->seconds));
    for (i = 0; i < r->count; i++) {
        const aniso_variance_point *p = &r->points[i];
        json_t *e = json_object();
        json_object_set_new(e, "n", json_integer((json_int_t) p->n));
        json_object_set_new(e, "realizations", json_integer((json_int_t) p->realizations));
        json_object_set_new(e, "mean", jnum(p->mean));
        json_object_set_new(e, "bias", jnum(p->bias));
        json_object_set_new(e, "variance", jnum(p->variance));
        json_object_set_new(e, "lower", jnum(p->lower));
        json_object_set_new(e, "upper", jnum(p->upper));
        json_object_set_new(e, "predicted", jnum(p->predicted));
        json_object_set_new(e, "predicted_se", jnum(p->predicted_se));
        json_array_append_new(pts, e);
    }
    json_object_set_new(o, "points", pts);
    return o;
}

static void
verdict_json_add(json_t *arr, const aniso_report_verdict *v)
{
    json_t *o = json_object();
    json_object_set_new(o, "claim", json_string(v->claim));
    json_object_set_new(o, "integrand", json_string(v->integrand));
    json_object_set_new(o, "class", json_string(v->integrand_class));
    json_object_set_new(o, "sheared", json_boolean(v->sheared != 0));
    json_object_set_new(o, "shear", jnum(v->shear));
    json_object_set_new(o, "expected_slope", jnum(v->expected_slope));
    json_object_set_new(o, "log_power", jnum(v->log_power));
    json_object_set_new(o, "expected_text", json_string(v->expected_text));
    json_object_set_new(o, "basis", json_string(v->basis));
    json_object_set_new(o, "measured_slope", jnum(v->measured_slope));
    json_object_set_new(o, "measured_ci", jpair(v->measured_ci));
    json_object_set_new(o, "n_range", jpair2(v->n_min, v->n_max));
    json_object_set_new(o, "tolerance", jnum(v->tolerance));
    json_object_set_new(o, "threshold", jnum(v->threshold));
    json_object_set_new(o, "verdict", json_string(aniso_verify_verdict_name(v->verdict)));
    json_object_set_new(o, "reason", json_string(v->reason));
    json_object_set_new(o, "source", json_string(v->source));
    json_array_append_new(arr, o);
}

/* A file-name part from a label: "disk R=1/4 (worst)" -> "disk-R-1-4-worst". */
static void
safe_id(char *buf, size_t size, const char *s)
{
    size_t k = 0;
    int dash = 0;
    for (; *s && k + 1 < size; s++) {
        char ch = *s;
        if ((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || (ch >= 'A' && ch <= 'Z')) {
            buf[k++] = ch;
            dash = 0;
        } else if (ch == '-' && k && !dash) {
            buf[k++] = 'm';  /* a minus sign: keep it distinct */
        } else if (k && !dash) {
            buf[k++] = '-';
            dash = 1;
        }
    }
    while (k && buf[k - 1] == '-')
        k--;
    buf[k] = '\0';
    if (!k)
        snprintf(buf, size, "sweep");
}

static void
verify_progress(void *ctx, const char *sampler, const char *step, double fraction)
{
    rctx *c = ctx;
    char s[160];
    (void) sampler;
    snprintf(s, sizeof s, "verify: %s", step);
    aniso_rpt_progress(c, s, 0.40 + 0.50 * (fraction < 0 ? 0 : fraction > 1 ? 1 : fraction));
}

static json_t *
verify_direction_json(const aniso_verify_direction *d)
{
    json_t *o = json_object(), *v = json_array(), *ns = json_array();
    size_t i;
    json_object_set_new(o, "label", json_string(d->label));
    json_object_set_new(o, "lattice", json_boolean(d->lattice));
    for (i = 0; i < d->dir_len; i++)
        json_array_append_new(v, json_integer(d->dir[i]));
    json_object_set_new(o, "vector", d->lattice ? v : (json_decref(v), json_null()));
    json_object_set_new(o, "angle", d->lattice ? json_null() : jnum(d->angle));
    json_object_set_new(o, "half_angle", d->lattice ? json_null() : jnum(d->half_angle));
    json_object_set_new(o, "measure", jnum(d->measure));
    for (i = 0; i < d->nsweep; i++)
        json_array_append_new(ns, json_integer((json_int_t) d->n[i]));
    json_object_set_new(o, "n", ns);
    json_object_set_new(o, "b_k", jnum(d->b_k));
    json_object_set_new(o, "b_k_ci", jpair(d->b_k_ci));
    json_object_set_new(o, "rho_k", jnum(d->rho_k));
    json_object_set_new(o, "N_k", jnum(d->N_k));
    json_object_set_new(o, "flat", json_boolean(d->flat));
    json_object_set_new(o, "c_k", jnum(d->c_k));
    json_object_set_new(o, "c_k_ci", jpair(d->c_k_ci));
    json_object_set_new(o, "b_used", jnum(d->b_used));
    json_object_set_new(o, "c_used", jnum(d->c_used));
    return o;
}

/* A rate for the page: the rate module writes inexact exponents as big
 * fractions ("N^-3151013/1685889"); show those as decimals ("N^-1.869"). */
static void
pretty_rate(char *buf, size_t size, const char *text, double slope, double q)
{
    const char *slash = text ? strchr(text, '/') : NULL;
    size_t digits = 0;
    if (slash)
        while (slash[1 + digits] >= '0' && slash[1 + digits] <= '9')
            digits++;
    if (!text || !*text) {
        snprintf(buf, size, "none");
    } else if (digits >= 3 && isfinite(slope)) {
        int qi = isfinite(q) ? (int) q : 0;
        if (qi == 0)
            snprintf(buf, size, "N^%.4g", slope);
        else if (qi == 1)
            snprintf(buf, size, "N^%.4g log N", slope);
        else
            snprintf(buf, size, "N^%.4g (log N)^%d", slope, qi);
    } else {
        snprintf(buf, size, "%s", text);
    }
}

/* One claim of verify as a row of the verdict table. */
static void
verdict_from_claim(const aniso_verify_claim *cl, const aniso_verdict_rules *rules,
                   aniso_report_verdict *v)
{
    memset(v, 0, sizeof *v);
    pretty_rate(v->expected_text, sizeof v->expected_text, cl->rate_text, cl->expected_slope,
                cl->rate.q);
    /* Published rates are checked as upper bounds, spectrum predictions as
     * tight rates: say which. */
    if (isfinite(cl->expected_slope))
        snprintf(v->claim, sizeof v->claim, cl->upper_bound ? "Var[%s] = O(%s)"
                                                            : "Var[%s] ~ %s (tight)",
                 cl->label, v->expected_text);
    else
        snprintf(v->claim, sizeof v->claim, "Var[%s]: no rate predicted", cl->label);
    snprintf(v->integrand, sizeof v->integrand, "%s", cl->integrand);
    snprintf(v->integrand_class, sizeof v->integrand_class, "%s", cl->integrand_class);
    v->sheared = cl->sheared;
    v->shear = cl->sheared ? cl->shear : NAN;
    v->expected_slope = cl->expected_slope;
    v->log_power = cl->rate.q;
    if (isfinite(cl->model_slope))
        snprintf(v->basis, sizeof v->basis, "%s; the measured profiles integrate to slope %.3f "
                 "(%s)", cl->rule, cl->model_slope, cl->model_note);
    else
        snprintf(v->basis, sizeof v->basis, "%s", cl->rule);
    v->measured_slope = cl->slope;
    v->measured_ci[0] = cl->slope_ci[0];
    v->measured_ci[1] = cl->slope_ci[1];
    v->n_min = cl->n_lo;
    v->n_max = cl->n_hi;
    v->tolerance = cl->tolerance;
    v->threshold = rules->max_halfwidth;
    v->verdict = cl->verdict;
    snprintf(v->reason, sizeof v->reason, "%s", cl->reason);
    snprintf(v->source, sizeof v->source, "verify: %s", cl->source);
}

static void
count_verdict(rctx *c, aniso_verdict v)
{
    c->res->verdicts++;
    if (v == ANISO_VERDICT_PASS)
        c->res->pass++;
    else if (v == ANISO_VERDICT_FAIL)
        c->res->fail++;
    else
        /* INCONCLUSIVE and the explained findings (THEORY, NOMODEL,
         * PREASYMPTOTIC): neither a PASS nor a FAIL of the sampler; each
         * is shown under its own name with its reason. */
        c->res->inconclusive++;
}

/* The variance entry of sweep k of verify's result: the measured sweep,
 * every claim made on it, and its figure. */
static json_t *
sweep_json(rctx *c, const aniso_verify_result *r, size_t k)
{
    size_t i;
    const aniso_variance_result *vr = r->sweeps[k];
    theory_line tl[3];
    size_t nth = 0;
    const char *cls = NULL, *verdict = NULL;
    char id[96], clsbuf[64];
    json_t *o, *th = json_array();
    for (i = 0; i < r->nclaims; i++) {
        const aniso_verify_claim *cl = &r->claims[i];
        json_t *t;
        if (cl->sweep != (int) k)
            continue;
        cls = cl->integrand_class;
        if (!verdict || strcmp(cl->source, "spectrum") == 0)
            verdict = aniso_verify_verdict_name(cl->verdict);
        if (nth < 3) {
            memset(&tl[nth], 0, sizeof tl[nth]);
            tl[nth].slope = cl->expected_slope;
            tl[nth].q = cl->rate.q;
            pretty_rate(tl[nth].text, sizeof tl[nth].text, cl->rate_text,
                        cl->expected_slope, cl->rate.q);
            snprintf(tl[nth].who, sizeof tl[nth].who, "%s",
                     strcmp(cl->source, "theory") == 0 ? "published" : "spectrum's");
            nth++;
        }
        t = json_object();
        json_object_set_new(t, "source", json_string(cl->source));
        json_object_set_new(t, "available", json_boolean(isfinite(cl->expected_slope)));
        json_object_set_new(t, "slope", jnum(cl->expected_slope));
        json_object_set_new(t, "log_power", json_integer(cl->rate.q));
        {
            char pr[64];
            pretty_rate(pr, sizeof pr, cl->rate_text, cl->expected_slope, cl->rate.q);
            json_object_set_new(t, "text", json_string(isfinite(cl->expected_slope)
                                                           ? pr : cl->reason));
        }
        json_object_set_new(t, "basis", json_string(cl->rule));
        json_object_set_new(t, "model_slope", jnum(cl->model_slope));
        json_array_append_new(th, t);
    }
    safe_id(id, sizeof id, r->sweep_label[k]);
    snprintf(clsbuf, sizeof clsbuf, "%s", cls ? cls : "unknown");
    o = variance_json(id, r->sweep_label[k], clsbuf, vr);
    json_object_set_new(o, "theories", th);
    /* The spectrum's claim first: it is what the page calls "theory". */
    {
        json_t *t0 = json_object(), *first = NULL;
        size_t j;
        json_array_foreach(th, j, first)
            if (strcmp(get_s(first, "source"), "spectrum") == 0)
                break;
        if (!first)
            first = json_array_get(th, 0);
        if (first) {
            json_object_update(t0, first);
        } else {
            json_object_set_new(t0, "available", json_false());
            json_object_set_new(t0, "text", json_string("no claim for this sweep"));
        }
        json_object_set_new(o, "theory", t0);
    }
    json_object_set_new(o, "verdict", jstr(verdict));
    {
        const char *fig = variance_figure(c, id, r->sweep_label[k],
                                          cls ? cls : "unknown class", vr, tl, nth);
        json_object_set_new(o, "figure", jstr(fig));
    }
    return o;
}

/* The options the report's verify runs with: verify's sizes (its preset),
 * or the report's own with --tiny and --thorough (see below). */
void
aniso_rpt_verify_options(const rctx *c, aniso_verify_options *vo)
{
    aniso_verify_options_default(vo);
    if (!c->o.tiny && !c->o.thorough) {
        /* verify's sizes (its preset, as `aniso verify --sizes`), so that
         * the report's verdicts are verify's; its profile sweep too (the
         * report's own fits have theirs).  The 4-D limit of the preset
         * holds unless the user gave another variance range. */
        aniso_verify_options_sizes(vo, (aniso_sizes) c->o.sizes);
        if (c->o.variance_n_max != vo->n_max)
            vo->n_max_4d = 0;
        if (c->o.verify_profile_n_min && c->o.verify_profile_n_max) {
            vo->profile_n_min = c->o.verify_profile_n_min;
            vo->profile_n_max = c->o.verify_profile_n_max;
        }
    } else {
        vo->profile_n_min = c->o.profile_n_min;
        vo->profile_n_max = c->o.profile_n_max;
        vo->profile_ratio = c->o.profile_ratio;
        vo->profile_realizations = c->o.spectrum_realizations;
    }
    vo->n_min = c->o.variance_n_min;
    vo->n_max = c->o.variance_n_max;
    vo->n_ratio = c->o.variance_ratio;
    /* Every run of an exec: sampler is a process: it gets its own (smaller)
     * realisation count; point files are rotated, which is cheap. */
    vo->realizations = c->smp && !c->type ? c->o.exec_realizations : c->o.variance_realizations;
    vo->predict_max_n = c->o.predict_max_n;
    vo->seed = c->o.seed;
    /* The verdict thresholds are verify's own (aniso_verdict_rules_default,
     * set by aniso_verify_options_default above): the report keeps no copy. */
    /* the user's claims (their own Holm family, rules.family's default) */
    vo->user_claims = c->o.user_claims;
    vo->nuser_claims = c->o.nuser_claims;
    vo->budget = c->o.budget;
}

/* verify --budget's looks: each look's N range, realisations and
 * seconds (as in verify's JSON), and the budget. */
static json_t *
looks_json(const aniso_verify_result *r, double budget)
{
    json_t *o = json_object(), *lk = json_array();
    size_t i;
    for (i = 0; i < r->looks && i < ANISO_VERIFY_MAX_LOOKS; i++)
        json_array_append_new(lk, json_pack("{s:[f,f], s:f, s:f}", "n_range", r->look_n[i][0],
                                            r->look_n[i][1], "realizations", r->look_r[i],
                                            "seconds", r->look_seconds[i]));
    json_object_set_new(o, "budget_seconds", json_real(budget));
    json_object_set_new(o, "looks", lk);
    return o;
}

/* Variance sweeps, predicted rates and verdicts of a sampler from
 * aniso_verify_sampler() (aniso_verify_run with a budget): the verdict
 * table is verify's. */
static int
section_variance_verify(rctx *c)
{
    aniso_verify_options vo;
    aniso_verify_result *r = NULL;
    json_t *arr, *ver, *dirs;
    size_t k, i;
    int st;
    aniso_sampler *s = c->smp ? c->smp : c->vsmp;

    if (!s) {
        aniso_rpt_problem(c, "verdicts", "no sampler and no point files to verify");
        return ANISO_EINVAL;
    }
    aniso_rpt_progress(c, "verify", 0.40);
    aniso_rpt_verify_options(c, &vo);
    vo.progress = verify_progress;
    vo.progress_ctx = c;
    /* With a budget, verify's looks (one sampler: its own budget); the
     * verdicts are then the last look's, each at alpha / K. */
    if ((st = vo.budget > 0.0 ? aniso_verify_run(&s, 1, &vo, &r)
                              : aniso_verify_sampler(s, &vo, &r))) {
        aniso_rpt_problem_lib(c, "verdicts", "aniso verify", st);
        return st;
    }
    arr = json_array();
    ver = json_array();
    dirs = json_array();
    json_object_set_new(c->doc, "variance", arr);
    json_object_set_new(c->doc, "verdicts", ver);
    json_object_set_new(c->doc, "verify_directions", dirs);
    for (i = 0; i < r->ndirections; i++)
        json_array_append_new(dirs, verify_direction_json(&r->directions[i]));
    if (vo.budget > 0.0)
        json_object_set_new(c->doc, "verify_looks", looks_json(r, vo.budget));
    for (k = 0; k < r->nsweeps; k++)
        json_array_append_new(arr, sweep_json(c, r, k));
    for (i = 0; i < r->nclaims; i++) {
        aniso_report_verdict v;
        verdict_from_claim(&r->claims[i], &vo.rules, &v);
        verdict_json_add(ver, &v);
        count_verdict(c, v.verdict);
    }
    aniso_verify_result_free(r);
    return ANISO_SUCCESS;
}

/* Every verdict comes from verify (one engine for built-in samplers,
 * exec: samplers and point files); when verify cannot run, the page says
 * why and shows no verdicts rather than a second opinion. */
void
aniso_rpt_section_variance(rctx *c)
{
    if (section_variance_verify(c) != ANISO_SUCCESS) {
        json_object_set_new(c->doc, "variance", json_array());
        json_object_set_new(c->doc, "verdicts", json_array());
    }
}
