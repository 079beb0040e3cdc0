/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* report/collect_floor.c: a low-frequency floor of the sampler's spectrum
 * (the floor fields of the profile fits, spectrum/fit.h) and what it
 * predicts (theory/floor.h), as report.json's `floor` and one sentence on
 * the page: "low-frequency floor at level F [lo, hi] below rho_f = R;
 * predicts N^-1 asymptotically, N^-3/2 before N ~ M". */
#include <config.h>

#ifndef _GNU_SOURCE
#define _GNU_SOURCE 1
#endif

#include "../theory/floor.h"
#include "internal.h"

/* The floor at one profile N: the median direction (by level) of those
 * whose fit found one. */
typedef struct {
    double n, level, level_ci[2], rho, rho_ci[2], b, b_ci[2], gamma;
    size_t floored, fitted;
} floor_at;

static int
cmp_level(const void *a, const void *b)
{
    double x = (*(const aniso_profile_fit *const *) a)->floor_level;
    double y = (*(const aniso_profile_fit *const *) b)->floor_level;
    return (x > y) - (x < y);
}

static void
floor_at_n(const rctx *c, size_t k, floor_at *out)
{
    const aniso_profile_fit *f[MAX_DIRS], *mid;
    size_t i, m = 0;
    memset(out, 0, sizeof *out);
    out->n = (double) c->pn[k];
    for (i = 0; i < c->ndirs; i++) {
        if (!c->dirs[i].have[k])
            continue;
        out->fitted++;
        if (c->dirs[i].fit[k].floor)
            f[m++] = &c->dirs[i].fit[k];
    }
    out->floored = m;
    if (!m)
        return;
    qsort(f, m, sizeof *f, cmp_level);
    mid = f[(m - 1) / 2];
    out->level = mid->floor_level;
    out->level_ci[0] = mid->floor_level_ci[0];
    out->level_ci[1] = mid->floor_level_ci[1];
    out->rho = mid->floor_rho;
    out->rho_ci[0] = mid->floor_rho_ci[0];
    out->rho_ci[1] = mid->floor_rho_ci[1];
    out->b = mid->floor_b;
    out->b_ci[0] = mid->floor_b_ci[0];
    out->b_ci[1] = mid->floor_b_ci[1];
    out->gamma = mid->floor_gamma;
}

/* A growth exponent over the sweep's floors (log y on log N, residual
 * interval) into *x and ci; 0 when fewer than 3 N. */
static int
sweep_growth(const double *n, const double *y, size_t m, double *x, double ci[2])
{
    aniso_slope sl;
    *x = ci[0] = ci[1] = NAN;
    if (m < 3 || aniso_fit_loglog(n, y, NULL, m, CONFIDENCE, 1, &sl) != ANISO_SUCCESS) {
        aniso_error_clear();
        return 0;
    }
    *x = sl.slope;
    ci[0] = sl.slope_ci[0];
    ci[1] = sl.slope_ci[1];
    return 1;
}

/* "71", "7.1e+03", "1.2e+06": N at two significant digits. */
static void
n_text(char *buf, size_t size, double n)
{
    if (isinf(n))
        snprintf(buf, size, "beyond 2^60");
    else if (n < 1e4)
        snprintf(buf, size, "%.0f", n < 10 ? n : 10.0 * round(n / 10.0));
    else
        snprintf(buf, size, "%.2g", n);
}

static json_t *
prediction_json(aniso_rate_class cls, const aniso_floor_model *m, char *words, size_t size)
{
    aniso_floor_prediction pr;
    json_t *o = json_object();
    char nt[32], at[48], pt[48];
    json_object_set_new(o, "class", json_string(aniso_rate_class_name(cls)));
    if (aniso_floor_predict(cls, m, &pr) != ANISO_SUCCESS) {
        json_object_set_new(o, "error", json_string(aniso_error_message()));
        aniso_error_clear();
        snprintf(words, size, "no prediction");
        return o;
    }
    aniso_floor_rate_text(&pr.asymptotic, at, sizeof at);
    aniso_floor_rate_text(&pr.pre, pt, sizeof pt);
    json_object_set_new(o, "asymptotic", json_string(at));
    json_object_set_new(o, "asymptotic_slope", jnum(-pr.asymptotic.p));
    json_object_set_new(o, "pre_asymptotic", json_string(pt));
    json_object_set_new(o, "pre_asymptotic_slope", jnum(-pr.pre.p));
    json_object_set_new(o, "n_cross", jnum(pr.n_cross));
    json_object_set_new(o, "floor_share_n0", jnum(pr.share_n0));
    n_text(nt, sizeof nt, pr.n_cross);
    if (pr.n_cross <= 1.0)
        snprintf(words, size, "%s at every N (the floor's part dominates already at N = 1)",
                 at);
    else if (isinf(pr.n_cross))
        snprintf(words, size, "%s, the floor taking over only %s", pt, nt);
    else
        snprintf(words, size, "%s asymptotically, %s before N ~ %s", at, pt, nt);
    json_object_set_new(o, "text", json_string(words));
    return o;
}

/* The floor's model at the largest N where most fitted directions have
 * one, with its growth over the sweep; 0 when there is none. */
static int
floor_model(const rctx *c, json_t *o, aniso_floor_model *m, floor_at *top)
{
    double nv[MAX_N], lv[MAX_N], rv[MAX_N], g, gci[2], cc, cci[2];
    size_t k, np = 0, best = (size_t) -1;
    floor_at fa;
    int snapped = 0;
    for (k = 0; k < c->npn; k++) {
        floor_at_n(c, k, &fa);
        if (fa.fitted && 2 * fa.floored > fa.fitted) {
            nv[np] = fa.n;
            lv[np] = fa.level;
            rv[np] = fa.rho;
            np++;
            best = k;
        }
    }
    if (best == (size_t) -1)
        return 0;
    floor_at_n(c, best, top);
    memset(m, 0, sizeof *m);
    m->level = top->level;
    m->rho_f = top->rho;
    m->gamma = top->gamma;
    m->n0 = top->n;
    m->d = (unsigned) c->d;
    /* The level's growth: 0 unless the sweep says otherwise (a dart
     * throwing set only rescales, so its floor keeps its level). */
    m->level_growth = 0.0;
    if (sweep_growth(nv, lv, np, &g, gci) && !(gci[0] <= 0.0 && gci[1] >= 0.0))
        m->level_growth = g;
    json_object_set_new(o, "level_growth", jnum(g));
    json_object_set_new(o, "level_growth_ci", jpair(gci));
    json_object_set_new(o, "level_growth_used", jnum(m->level_growth));
    /* rho_f ~ N^c: the snapped measured growth, or 1/d (a set that only rescales) */
    m->c = 1.0 / (double) c->d;
    if (sweep_growth(nv, rv, np, &cc, cci)) {
        double s = aniso_verify_snap_c(cc, cci, &snapped);
        if (snapped && s > 0.0)
            m->c = s;
    }
    json_object_set_new(o, "rho_growth", jnum(cc));
    json_object_set_new(o, "rho_growth_ci", jpair(cci));
    json_object_set_new(o, "c_used", jnum(m->c));
    json_object_set_new(o, "c_source", json_string(snapped ? "the measured growth of rho_f, "
                                                             "snapped"
                                                           : "1/d: the set only rescales "
                                                             "with N (the sweep does not "
                                                             "settle it)"));
    json_object_set_new(o, "sweep_n", jarray_d(nv, np));
    m->b = isfinite(top->b) ? aniso_verify_snap_b(top->b, top->b_ci, NULL) : NAN;
    json_object_set_new(o, "b_used", jnum(m->b));
    return 1;
}

void
aniso_rpt_section_floor(rctx *c)
{
    json_t *o = json_object(), *preds = json_array();
    aniso_floor_model m;
    floor_at top;
    char worst[300], best[300], text[1000], b1[32], b2[32], b3[32], b4[32];

    json_object_set_new(c->doc, "floor", o);
    if (!floor_model(c, o, &m, &top)) {
        json_object_set_new(o, "found", json_false());
        json_object_set_new(o, "text", json_null());
        json_decref(preds);
        return;
    }
    json_object_set_new(o, "found", json_true());
    json_object_set_new(o, "n", jnum(top.n));
    json_object_set_new(o, "directions", json_integer((json_int_t) top.floored));
    json_object_set_new(o, "directions_fitted", json_integer((json_int_t) top.fitted));
    json_object_set_new(o, "level", jnum(top.level));
    json_object_set_new(o, "level_ci", jpair(top.level_ci));
    json_object_set_new(o, "rho_f", jnum(top.rho));
    json_object_set_new(o, "rho_f_ci", jpair(top.rho_ci));
    json_object_set_new(o, "b", jnum(top.b));
    json_object_set_new(o, "b_ci", jpair(top.b_ci));
    json_object_set_new(o, "gamma", jnum(top.gamma));
    json_object_set_new(o, "predictions", preds);
#define G(b, x) (snprintf(b, sizeof b, "%.2g", x), b)
    if (!isfinite(m.b) || !(m.b > 0.0)) {
        snprintf(text, sizeof text, "low-frequency floor at level %s [%s, %s] below ρ_f = %s "
                 "(N = %.0f); predicts N^-1 asymptotically (no power law resolved above it, "
                 "so no pre-asymptotic rate)", G(b1, top.level), G(b2, top.level_ci[0]),
                 G(b3, top.level_ci[1]), G(b4, top.rho), top.n);
    } else {
        json_array_append_new(preds, prediction_json(ANISO_RATE_WORST, &m, worst, sizeof worst));
        json_array_append_new(preds, prediction_json(ANISO_RATE_BEST, &m, best, sizeof best));
        snprintf(text, sizeof text, "low-frequency floor at level %s [%s, %s] below ρ_f = %s "
                 "(N = %.0f); predicts %s for discontinuous integrands (the disk); %s for "
                 "smooth ones (the Gaussian)", G(b1, top.level), G(b2, top.level_ci[0]),
                 G(b3, top.level_ci[1]), G(b4, top.rho), top.n, worst, best);
    }
#undef G
    json_object_set_new(o, "text", json_string(text));
}
