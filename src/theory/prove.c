/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* prove.c: running a parsed claim file (see prove.h for the format,
 * prove_parse.c for the reading).
 *
 * Random parameter points come from aniso_rng streams (seed, step index),
 * so a run is reproducible.
 */
#include <config.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <float.h>

#include <gsl/gsl_multifit.h>
#include <gsl/gsl_rng.h>
#include <mpfr.h>

#include "../core/error.h"
#include "../core/pointset.h"
#include "../core/rng.h"
#include "expr.h"
#include "prove.h"
#include "prove_impl.h"
#include "certify.h"
#include "rate.h"

/* ---- The result table ------------------------------------------------------- */

struct aniso_prove_table {
    aniso_prove_row *rows;
    size_t n, cap;
    int allow_exec;
    double time_limit;    /* CPU seconds per step; 0: none */
    char *only;           /* check only the steps of this name; NULL: all */
};

const char *
aniso_prove_verdict_name(int verdict)
{
    return verdict == ANISO_PROVE_PROVED ? "PROVED"
         : verdict == ANISO_PROVE_FAILED ? "FAILED" : "UNDECIDED";
}

void
aniso_prove_table_set_allow_exec(aniso_prove_table *t, int allow)
{
    t->allow_exec = allow;
}

void
aniso_prove_table_set_time_limit(aniso_prove_table *t, double seconds)
{
    t->time_limit = seconds > 0 ? seconds : 0;
}

int
aniso_prove_table_set_step(aniso_prove_table *t, const char *name)
{
    char *c = name ? strdup(name) : NULL;
    if (name && !c)
        return aniso_error(ANISO_ENOMEM, "aniso_prove_table_set_step: out of memory");
    free(t->only);
    t->only = c;
    return ANISO_SUCCESS;
}

size_t
aniso_prove_table_count(const aniso_prove_table *t, int verdict)
{
    size_t i, c = 0;
    for (i = 0; i < t->n; i++)
        c += t->rows[i].verdict == verdict;
    return c;
}

aniso_prove_table *
aniso_prove_table_alloc(void)
{
    aniso_prove_table *t = calloc(1, sizeof *t);
    if (!t)
        aniso_error(ANISO_ENOMEM, "aniso_prove_table_alloc: out of memory");
    else
        t->time_limit = 120;
    return t;
}

static void
row_clear(aniso_prove_row *r)
{
    free((char *) r->file);
    free((char *) r->step);
    free((char *) r->method);
    free((char *) r->measured);
    free((char *) r->expected);
    free((char *) r->margin);
    free((char *) r->note);
}

void
aniso_prove_table_free(aniso_prove_table *t)
{
    size_t i;
    if (!t)
        return;
    for (i = 0; i < t->n; i++)
        row_clear(&t->rows[i]);
    free(t->rows);
    free(t->only);
    free(t);
}

size_t
aniso_prove_table_size(const aniso_prove_table *t)
{
    return t->n;
}

const aniso_prove_row *
aniso_prove_table_row(const aniso_prove_table *t, size_t i)
{
    return i < t->n ? &t->rows[i] : NULL;
}

size_t
aniso_prove_table_failures(const aniso_prove_table *t)
{
    size_t i, f = 0;
    for (i = 0; i < t->n; i++)
        f += !t->rows[i].pass;
    return f;
}

static char *
fmt(const char *f, ...) __attribute__((format(printf, 1, 2)));

static char *
fmt(const char *f, ...)
{
    va_list ap;
    char *s;
    int n;
    va_start(ap, f);
    n = vsnprintf(NULL, 0, f, ap);
    va_end(ap);
    if (n < 0 || !(s = malloc((size_t) n + 1)))
        return NULL;
    va_start(ap, f);
    vsnprintf(s, (size_t) n + 1, f, ap);
    va_end(ap);
    return s;
}

/* ---- Point sets as functions ------------------------------------------------------------ */

/* The point set v names, made on first use (a program only with
 * allow_exec). */
static int
pset_get(claimfile *cf, mpfr_srcptr v, const pset_entry **out)
{
    long k;
    pset_entry *e;
    int st;
    if (!mpfr_integer_p(v) || !mpfr_fits_slong_p(v, MPFR_RNDN)
        || (k = mpfr_get_si(v, MPFR_RNDN)) < 0 || (size_t) k >= cf->npsets) {
        return aniso_error(ANISO_EFORMAT, "the argument must be a point set");
    }
    e = &cf->psets[k];
    *out = e;
    if (e->ps)
        return ANISO_SUCCESS;
    if (e->is_exec && !cf->allow_exec)
        return aniso_error(ANISO_ENOTSUP, "point set %s (line %u) runs a program: checked "
                           "only with --allow-exec", e->name, e->line);
    if ((st = aniso_sampler_generate(e->smp, e->n, e->R, e->seed, &e->ps))) {
        e->ps = NULL;
        return aniso_error_prefix(e->is_exec ? st : ANISO_EFORMAT, "point set %s (line %u)",
                                  e->name, e->line);
    }
    return ANISO_SUCCESS;
}

static int
get_index(mpfr_srcptr v, size_t max, size_t *out)
{
    long k;
    if (!mpfr_integer_p(v) || !mpfr_fits_slong_p(v, MPFR_RNDN))
        return ANISO_EFORMAT;
    k = mpfr_get_si(v, MPFR_RNDN);
    if (k < 0 || (size_t) k >= max)
        return ANISO_EFORMAT;
    *out = (size_t) k;
    return ANISO_SUCCESS;
}

static int
cf_coord(mpfr_t y, size_t nargs, mpfr_srcptr *args, void *data)
{
    const pset_entry *e = NULL;
    int pst = pset_get(data, args[0], &e);
    size_t r, k, j;
    (void) nargs;
    if (pst)
        return pst;
    if (get_index(args[1], aniso_pointset_realizations(e->ps), &r)
        || get_index(args[2], aniso_pointset_n(e->ps), &k)
        || get_index(args[3], aniso_pointset_dim(e->ps), &j))
        return aniso_error(ANISO_EFORMAT, "coord(%s, r, k, j): index out of range (r < %zu, "
                           "k < %zu, j < %zu)", e->name, aniso_pointset_realizations(e->ps),
                           aniso_pointset_n(e->ps), aniso_pointset_dim(e->ps));
    mpfr_set_d(y, aniso_pointset_const_data(e->ps, r)[k * aniso_pointset_dim(e->ps) + j],
               MPFR_RNDN);
    return ANISO_SUCCESS;
}

static int
cf_npoints(mpfr_t y, size_t nargs, mpfr_srcptr *args, void *data)
{
    const pset_entry *e = NULL;
    int pst = pset_get(data, args[0], &e);
    (void) nargs;
    if (pst)
        return pst;
    mpfr_set_ui(y, (unsigned long) aniso_pointset_n(e->ps), MPFR_RNDN);
    return ANISO_SUCCESS;
}

/* P_X(nu) = (1/N) |sum_k exp(-2 pi i nu . x_k)|^2 of realisation r. */
static int
cf_periodogram(mpfr_t y, size_t nargs, mpfr_srcptr *args, void *data)
{
    const pset_entry *e = NULL;
    int pst = pset_get(data, args[0], &e);
    size_t r, n, d, k, j;
    const double *x;
    mpfr_t sc, ss, arg, s, c, twopi;
    mpfr_prec_t p = mpfr_get_prec(y) + 32;
    if (pst)
        return pst;
    n = aniso_pointset_n(e->ps);
    d = aniso_pointset_dim(e->ps);
    if (nargs != d + 2)
        return aniso_error(ANISO_EDOM, "periodogram(%s, r, nu_1..nu_%zu) takes %zu arguments",
                           e->name, d, d + 2);
    if (get_index(args[1], aniso_pointset_realizations(e->ps), &r))
        return aniso_error(ANISO_EFORMAT, "periodogram(%s, r, ...): no realisation r",
                           e->name);
    x = aniso_pointset_const_data(e->ps, r);
    mpfr_inits2(p, sc, ss, arg, s, c, twopi, (mpfr_ptr) 0);
    mpfr_const_pi(twopi, MPFR_RNDN);
    mpfr_mul_2ui(twopi, twopi, 1, MPFR_RNDN);
    mpfr_set_zero(sc, 1);
    mpfr_set_zero(ss, 1);
    for (k = 0; k < n; k++) {
        mpfr_set_zero(arg, 1);
        for (j = 0; j < d; j++) {
            mpfr_set_d(s, x[k * d + j], MPFR_RNDN);
            mpfr_mul(s, s, args[2 + j], MPFR_RNDN);
            mpfr_add(arg, arg, s, MPFR_RNDN);
        }
        mpfr_mul(arg, arg, twopi, MPFR_RNDN);
        mpfr_sin_cos(s, c, arg, MPFR_RNDN);
        mpfr_add(sc, sc, c, MPFR_RNDN);
        mpfr_add(ss, ss, s, MPFR_RNDN);
    }
    mpfr_sqr(sc, sc, MPFR_RNDN);
    mpfr_sqr(ss, ss, MPFR_RNDN);
    mpfr_add(sc, sc, ss, MPFR_RNDN);
    mpfr_div_ui(y, sc, (unsigned long) n, MPFR_RNDN);
    mpfr_clears(sc, ss, arg, s, c, twopi, (mpfr_ptr) 0);
    return ANISO_SUCCESS;
}

static int
register_cfuncs(claimfile *cf)
{
    int st;
    if ((st = aniso_expr_defs_add_cfunc(cf->defs, "coord", 4, cf_coord, cf))
        || (st = aniso_expr_defs_add_cfunc(cf->defs, "npoints", 1, cf_npoints, cf))
        || (st = aniso_expr_defs_add_cfunc(cf->defs, "periodogram", -1, cf_periodogram, cf)))
        return st;
    return ANISO_SUCCESS;
}


/* ---- Running ---------------------------------------------------------------------------------- */

/* Bind lets and point sets of cf into e. */
static void
bind_globals(claimfile *cf, aniso_expr *e)
{
    size_t i;
    if (!e)
        return;
    for (i = 0; i < cf->nlets; i++)
        aniso_expr_set_var(e, cf->lets[i].name, cf->lets[i].val);
    for (i = 0; i < cf->npsets; i++)
        aniso_expr_set_var(e, cf->psets[i].name, cf->psets[i].idx);
}

/* Mark the lets e uses. */
static void
mark_lets(claimfile *cf, const aniso_expr *e)
{
    size_t i;
    if (!e)
        return;
    for (i = 0; i < cf->nlets; i++)
        if (aniso_expr_uses_var(e, cf->lets[i].name))
            cf->lets[i].needed = 1;
}

/* Mark the lets a step needs, directly or through other lets. */
static void
mark_step_lets(claimfile *cf, const step *S)
{
    size_t i, k;
    for (i = 0; i < cf->nlets; i++)
        cf->lets[i].needed = 0;
    mark_lets(cf, S->lhs);
    mark_lets(cf, S->rhs);
    mark_lets(cf, S->over_lo);
    mark_lets(cf, S->over_hi);
    mark_lets(cf, S->coef);
    mark_lets(cf, S->expo);
    for (k = 0; k < S->nparams; k++) {
        mark_lets(cf, S->params[k].lo);
        mark_lets(cf, S->params[k].hi);
    }
    /* a let only uses earlier ones: one backward pass closes the set */
    for (i = cf->nlets; i-- > 0;)
        if (cf->lets[i].needed)
            mark_lets(cf, cf->lets[i].expr);
}

/* Evaluate the needed lets (in order) at precision p, if not already. */
static int
eval_lets(claimfile *cf, mpfr_prec_t p)
{
    size_t i;
    int st;
    for (i = 0; i < cf->nlets; i++) {
        let_entry *le = &cf->lets[i];
        if (le->vprec == p || !le->needed)
            continue;
        bind_globals(cf, le->expr);
        mpfr_set_prec(le->val, p);
        if ((st = aniso_expr_eval(le->expr, le->val)))
            return aniso_error_prefix(st, "let %s", le->name);
        le->vprec = p;
    }
    return ANISO_SUCCESS;
}

typedef struct {
    char *measured, *expected, *margin, *note, *method;
    double margin_value;
    int pass;
    int undecided;     /* neither shown nor refuted (budget, precision, consent) */
    double deadline;   /* CPU seconds at which the step's time runs out; 0: none */
} verdict;

static void
vclear(verdict *v)
{
    double dl = v->deadline;
    free(v->measured);
    free(v->expected);
    free(v->margin);
    free(v->note);
    free(v->method);
    memset(v, 0, sizeof *v);
    v->deadline = dl;
}

static void vfail(verdict *v, const char *why);

static int
out_of_time(const verdict *v)
{
    return v->deadline > 0 && (double) clock() / CLOCKS_PER_SEC > v->deadline;
}

/* A step whose evaluation stopped with status st: a step that cannot be
 * evaluated as written (ANISO_EFORMAT) makes the file malformed (st is
 * returned); running out of time, a method that did not converge or a
 * program the user did not allow leave it UNDECIDED; any other error
 * (a domain error, a sign change along a sweep) refutes it. */
static int
verror(verdict *v, int st, const char *why)
{
    char msg[700];
    if (st == ANISO_EFORMAT)
        return st;
    if (out_of_time(v))
        snprintf(msg, sizeof msg, "the step's time limit ran out (%s)", why);
    else
        snprintf(msg, sizeof msg, "%s", why);
    vfail(v, msg);
    v->undecided = out_of_time(v) || st == ANISO_ENOCONV || st == ANISO_ENOTSUP
                   || st == ANISO_ECHILD;
    return ANISO_SUCCESS;
}

static void
vfail(verdict *v, const char *why)
{
    vclear(v);
    v->undecided = 0;
    v->measured = fmt("error");
    v->expected = fmt("-");
    v->margin = fmt("-");
    v->note = fmt("%s", why);
    v->margin_value = -INFINITY;
    v->pass = 0;
}

static double log2_of(mpfr_srcptr x);

static double
to_d(mpfr_srcptr x)
{
    return mpfr_get_d(x, MPFR_RNDN);
}

/* Draw the step's parameters (point i) into vals; returns a status. */
static int
draw_params(claimfile *cf, step *S, gsl_rng *r, mpfr_t *vals, mpfr_prec_t p)
{
    size_t k;
    int st;
    mpfr_t lo, hi;
    mpfr_inits2(p, lo, hi, (mpfr_ptr) 0);
    for (k = 0; k < S->nparams; k++) {
        param *pa = &S->params[k];
        double u = gsl_rng_uniform(r), a, b;
        bind_globals(cf, pa->lo);
        bind_globals(cf, pa->hi);
        if ((st = aniso_expr_eval(pa->lo, lo)) || (st = aniso_expr_eval(pa->hi, hi))) {
            mpfr_clears(lo, hi, (mpfr_ptr) 0);
            return aniso_error_prefix(st, "range of %s", pa->var);
        }
        a = to_d(lo);
        b = to_d(hi);
        /* a range that cannot be sampled as written is a malformed step */
        if (!isfinite(a) || !isfinite(b) || a > b) {
            mpfr_clears(lo, hi, (mpfr_ptr) 0);
            return aniso_error(ANISO_EFORMAT, "the range of %s is [%.6g, %.6g]: it must be "
                               "finite with lo <= hi", pa->var, a, b);
        }
        mpfr_set_prec(vals[k], p);
        if (pa->mode == R_INT) {
            double fa = ceil(a), fb = floor(b);
            double m = fa + floor(u * (fb - fa + 1));
            if (fb < fa) {
                mpfr_clears(lo, hi, (mpfr_ptr) 0);
                return aniso_error(ANISO_EFORMAT, "range of %s holds no integer", pa->var);
            }
            if (m > fb)
                m = fb;
            mpfr_set_d(vals[k], m, MPFR_RNDN);
        } else if (pa->mode == R_LOG) {
            if (!(a > 0) || !(b > 0)) {
                mpfr_clears(lo, hi, (mpfr_ptr) 0);
                return aniso_error(ANISO_EFORMAT, "a log range of %s needs lo, hi > 0 (it is "
                                   "[%.6g, %.6g])", pa->var, a, b);
            }
            mpfr_set_d(vals[k], exp(log(a) + u * (log(b) - log(a))), MPFR_RNDN);
        } else
            mpfr_set_d(vals[k], a + u * (b - a), MPFR_RNDN);
    }
    mpfr_clears(lo, hi, (mpfr_ptr) 0);
    return ANISO_SUCCESS;
}

/* Room for a step's parameter values, initialised at p bits (one spare
 * entry, so a step without parameters still gets an array); NULL when
 * out of memory. */
static mpfr_t *
params_alloc(const step *S, mpfr_prec_t p)
{
    mpfr_t *vals = calloc(S->nparams + 1, sizeof *vals);
    size_t i;
    if (vals)
        for (i = 0; i < S->nparams; i++)
            mpfr_init2(vals[i], p);
    return vals;
}

/* Free params_alloc's array; NULL is a no-op. */
static void
params_free(const step *S, mpfr_t *vals)
{
    size_t i;
    if (!vals)
        return;
    for (i = 0; i < S->nparams; i++)
        mpfr_clear(vals[i]);
    free(vals);
}

static void
bind_params(step *S, aniso_expr *e, mpfr_t *vals)
{
    size_t k;
    if (!e)
        return;
    for (k = 0; k < S->nparams; k++)
        aniso_expr_set_var(e, S->params[k].var, vals[k]);
}

static char *
point_text(step *S, mpfr_t *vals)
{
    char buf[512];
    size_t k, len = 0;
    buf[0] = '\0';
    for (k = 0; k < S->nparams && len + 40 < sizeof buf; k++)
        len += (size_t) snprintf(buf + len, sizeof buf - len, "%s%s=%.10g", k ? ", " : "",
                                 S->params[k].var, to_d(vals[k]));
    return fmt("%s", buf);
}

static const char *
method_name(const step *S)
{
    switch (S->kind) {
    case K_IDENTITY: return "identity";
    case K_INTEGRAL: return "integral";
    case K_INEQUALITY: return "inequality";
    case K_LIMIT: return "limit";
    case K_MC: return "mc";
    default: return S->bound_o ? "asymptotic(O)" : "asymptotic(Theta)";
    }
}

/* When every variable of S ranges over integers with at most `limit`
 * combinations, set each range's elo/ecount, *yes = 1 and *total to the
 * count (the caller then visits every combination once, set_grid_point);
 * else *yes = 0. */
static int
int_grid(claimfile *cf, step *S, mpfr_prec_t p, size_t limit, int *yes, size_t *total)
{
    size_t k, tot = 1;
    int all_int = S->nparams > 0, st = ANISO_SUCCESS;
    mpfr_t lo, hi;
    *yes = 0;
    mpfr_inits2(p, lo, hi, (mpfr_ptr) 0);
    for (k = 0; k < S->nparams && !st; k++) {
        double a, b;
        if (S->params[k].mode != R_INT) {
            all_int = 0;
            break;
        }
        bind_globals(cf, S->params[k].lo);
        bind_globals(cf, S->params[k].hi);
        if ((st = aniso_expr_eval(S->params[k].lo, lo))
            || (st = aniso_expr_eval(S->params[k].hi, hi)))
            break;
        a = ceil(to_d(lo));
        b = floor(to_d(hi));
        S->params[k].elo = a;
        /* beyond 2^53 the count is not exact (nor enumerable anyway):
         * never convert such a double to size_t */
        S->params[k].ecount = b >= a && b - a < 9007199254740992.0 ? (size_t) (b - a + 1) : 0;
        if (S->params[k].ecount == 0 || tot > limit / S->params[k].ecount + 1)
            all_int = 0;
        else
            tot *= S->params[k].ecount;
    }
    mpfr_clears(lo, hi, (mpfr_ptr) 0);
    if (!st && all_int && tot <= limit) {
        *yes = 1;
        *total = tot;
    }
    return st;
}

/* The i-th combination of an enumerated integer grid (int_grid). */
static void
set_grid_point(step *S, mpfr_t *vals, mpfr_prec_t p, size_t i)
{
    size_t k, rest = i;
    for (k = 0; k < S->nparams; k++) {
        mpfr_set_prec(vals[k], p);
        mpfr_set_d(vals[k], S->params[k].elo + (double) (rest % S->params[k].ecount),
                   MPFR_RNDN);
        rest /= S->params[k].ecount;
    }
}

/* The verdict of a sampled step that evaluated at every point: worst is
 * the smallest slack (inequality) or the largest error, at worst_pt; qerr
 * the largest error estimate of an integral. */
static void
points_verdict(const step *S, verdict *v, double worst, double qerr, const char *worst_pt,
               int all, size_t npts)
{
    static const char *const cmps[] = { "<=", "<", ">=", ">" };
    if (S->kind == K_INEQUALITY) {
        int strict = S->cmp == CMP_LT || S->cmp == CMP_GT;
        v->pass = strict ? worst > 0 : worst >= 0;
        v->margin_value = worst;
        v->measured = fmt("min slack %.3g", worst);
        v->expected = fmt("LHS %s RHS at %s%zu point%s (sampled)", cmps[S->cmp],
                          all ? "all " : "", npts, npts == 1 ? "" : "s");
        v->margin = fmt("%.3g", worst);
        v->note = fmt("sampled, not certified: worst point %s; slack = (RHS - LHS) / "
                      "max(|LHS|, |RHS|)", worst_pt && *worst_pt ? worst_pt : "(no parameters)");
    } else {
        double dig = worst > 0 ? log10(S->tol / worst) : INFINITY;
        v->pass = worst <= S->tol && !isnan(worst);
        if (isnan(worst))
            dig = -INFINITY;
        if (S->kind == K_INTEGRAL && qerr > S->tol) {
            v->pass = 0;
            dig = fmin(dig, log10(S->tol / qerr));
        }
        v->margin_value = dig;
        v->measured = fmt("%.3g", worst);
        v->expected = fmt("<= %.3g %s at %s%zu point%s (sampled)", S->tol,
                          S->rel ? "rel" : "abs", all ? "all " : "", npts, npts == 1 ? "" : "s");
        v->margin = isinf(dig) && dig > 0 ? fmt("exact") : isinf(dig) ? fmt("-")
                  : fmt("%.1f digits", dig);
        v->note = fmt("sampled, not certified: worst point %s; largest integral error "
                      "estimate %.3g (relative)",
                      worst_pt && *worst_pt ? worst_pt : "(no parameters)", qerr);
    }
}

/* identity, integral, inequality: random points. */
static int
run_points(claimfile *cf, step *S, size_t index, verdict *v)
{
    mpfr_prec_t p = S->prec;
    size_t npts = S->nparams ? S->points : 1, i;
    mpfr_t *vals, L, R, d, sc;
    gsl_rng *r = aniso_rng_alloc(S->seed, index);
    double worst = S->kind == K_INEQUALITY ? INFINITY : 0, qerr = 0;
    char *worst_pt = NULL;
    int st = ANISO_SUCCESS, nan = 0, all = 0;

    vals = params_alloc(S, p);
    if (!r || !vals) {
        gsl_rng_free(r);
        params_free(S, vals);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    mpfr_inits2(p, L, R, d, sc, (mpfr_ptr) 0);
    bind_globals(cf, S->lhs);
    bind_globals(cf, S->rhs);
    bind_params(S, S->lhs, vals);
    bind_params(S, S->rhs, vals);
    /* an integer box with no more points than `points` is visited whole,
     * each point once (random draws would repeat some and miss others) */
    if (S->nparams && (st = int_grid(cf, S, p, S->points, &all, &npts)) == ANISO_SUCCESS && !all)
        npts = S->points;
    for (i = 0; i < npts && !st; i++) {
        double m;
        aniso_expr_stats es;
        if (all)
            set_grid_point(S, vals, p, i);
        else if ((st = draw_params(cf, S, r, vals, p)))
            break;
        if ((st = aniso_expr_eval(S->lhs, L)))
            break;
        aniso_expr_get_stats(S->lhs, &es);
        if (es.max_relerr > qerr || isnan(es.max_relerr))
            qerr = es.max_relerr;
        if ((st = aniso_expr_eval(S->rhs, R)))
            break;
        aniso_expr_get_stats(S->rhs, &es);
        if (es.max_relerr > qerr || isnan(es.max_relerr))
            qerr = es.max_relerr;
        /* inf or NaN on either side is a failure to evaluate the claim
         * there, never a point to skip (inf - inf, inf / inf are NaN) */
        if (!mpfr_number_p(L) || !mpfr_number_p(R)) {
            nan = mpfr_nan_p(L) || mpfr_nan_p(R) ? 1 : 2;
            free(worst_pt);
            worst_pt = point_text(S, vals);
            break;
        }
        /* scale: max(|L|, |R|) */
        mpfr_abs(sc, L, MPFR_RNDN);
        mpfr_abs(d, R, MPFR_RNDN);
        mpfr_max(sc, sc, d, MPFR_RNDN);
        if (S->kind == K_INEQUALITY) {
            /* slack = (R - L) for <=, < ; (L - R) for >=, > ; over the scale */
            if (S->cmp <= CMP_LT)
                mpfr_sub(d, R, L, MPFR_RNDN);
            else
                mpfr_sub(d, L, R, MPFR_RNDN);
            if (!mpfr_zero_p(sc))
                mpfr_div(d, d, sc, MPFR_RNDN);
            m = to_d(d);
            if (m < worst) {
                worst = m;
                free(worst_pt);
                worst_pt = point_text(S, vals);
            }
        } else {
            mpfr_sub(d, L, R, MPFR_RNDN);
            mpfr_abs(d, d, MPFR_RNDN);
            if (S->rel && !mpfr_zero_p(sc))
                mpfr_div(d, d, sc, MPFR_RNDN);
            m = to_d(d);
            if (m > worst || i == 0) {
                worst = m;
                free(worst_pt);
                worst_pt = point_text(S, vals);
            }
        }
    }
    if (st) {
        char msg[600];
        snprintf(msg, sizeof msg, "%s%s%s", aniso_error_message(), worst_pt ? " at " : "",
                 worst_pt ? worst_pt : "");
        st = verror(v, st, msg);
    } else if (nan) {
        char msg[600];
        snprintf(msg, sizeof msg, "%s is %s at %s", mpfr_number_p(L) ? "RHS" : "LHS",
                 nan == 1 ? "NaN" : "infinite",
                 worst_pt && *worst_pt ? worst_pt : "the point");
        vfail(v, msg);
        v->measured = (free(v->measured), fmt("%s", nan == 1 ? "NaN" : "inf"));
    } else
        points_verdict(S, v, worst, qerr, worst_pt, all, npts);
    params_free(S, vals);
    free(worst_pt);
    mpfr_clears(L, R, d, sc, (mpfr_ptr) 0);
    gsl_rng_free(r);
    return st;
}

/* identity, inequality: certify over the box with ball arithmetic and
 * bisection (certify.c).  *done is 1 when the verdict is final (PROVED
 * certified, FAILED with a certified counterexample, or UNDECIDED under
 * `certify require`); 0 leaves the step to the sampled check. */
static int
run_certified(claimfile *cf, step *S, verdict *v, int *done, char **why_not)
{
    aniso_certify_result cr;
    static const char *const cmps[] = { "<=", "<", ">=", ">" };
    int st;
    *done = 0;
    bind_globals(cf, S->lhs);
    bind_globals(cf, S->rhs);
    st = aniso_certify_step(cf, S, v->deadline, &cr);
    if (st) {
        free(cr.point);
        free(cr.why);
        return st;
    }
    if (cr.outcome == CERT_PROVED) {
        *done = 1;
        v->pass = 1;
        if (S->kind == K_INEQUALITY) {
            v->margin_value = cr.margin;
            v->measured = fmt("min slack >= %.3g", cr.margin);
            v->expected = fmt("LHS %s RHS on the whole box", cmps[S->cmp]);
            v->margin = fmt("%.3g", cr.margin);
        } else {
            double dig = cr.margin > 0 ? log10(S->tol / cr.margin) : INFINITY;
            v->margin_value = dig;
            v->measured = fmt("<= %.3g", cr.margin);
            v->expected = fmt("<= %.3g %s on the whole box", S->tol, S->rel ? "rel" : "abs");
            v->margin = isinf(dig) ? fmt("exact") : fmt("%.1f digits", dig);
        }
        v->note = fmt("certified: ball enclosures (Arb, %ld bits) on %zu box%s",
                      (long) S->prec, cr.boxes, cr.boxes == 1 ? "" : "es");
    } else if (cr.outcome == CERT_FAILED) {
        *done = 1;
        vfail(v, "");
        free(v->measured);
        free(v->expected);
        free(v->note);
        v->measured = fmt("counterexample");
        v->expected = S->kind == K_INEQUALITY ? fmt("LHS %s RHS on the whole box", cmps[S->cmp])
                    : fmt("<= %.3g %s on the whole box", S->tol, S->rel ? "rel" : "abs");
        v->note = fmt("certified counterexample at %s (ball enclosures exclude the claim "
                      "there); %s", cr.point ? cr.point : "?", cr.why ? cr.why : "");
    } else if (S->certify == CERT_REQUIRE) {
        *done = 1;
        vfail(v, "");
        v->undecided = 1;
        free(v->measured);
        free(v->note);
        if (cr.outcome == CERT_NOTSUP) {
            v->measured = fmt("not certifiable");
            v->note = fmt("certify require: %s", cr.why ? cr.why : "no ball enclosure");
        } else {
            v->measured = fmt("%zu box%s left", cr.left, cr.left == 1 ? "" : "es");
            v->note = fmt("certify require: %zu box%s evaluated (budget %zu), %zu neither "
                          "certified nor refuted%s%s", cr.boxes, cr.boxes == 1 ? "" : "es",
                          S->boxes, cr.left, cr.point ? ", within " : "",
                          cr.point ? cr.point : "");
        }
    }
    if (*done)
        v->method = fmt("%s, certified", method_name(S));
    else {
        v->method = fmt("%s", method_name(S));
        *why_not = cr.outcome == CERT_NOTSUP
                 ? fmt("%s", cr.why ? cr.why : "no ball enclosure")
                 : fmt("%zu box%s left undecided after %zu evaluation%s%s%s", cr.left,
                       cr.left == 1 ? "" : "es", cr.boxes, cr.boxes == 1 ? "" : "s",
                       cr.point ? ", within " : "", cr.point ? cr.point : "");
    }
    free(cr.point);
    free(cr.why);
    return ANISO_SUCCESS;
}

/* The sweep of a limit or asymptotic step: V_i geometric from the near
 * end to the far end. */
static int
sweep_values(claimfile *cf, step *S, mpfr_prec_t p, mpfr_t lo, mpfr_t hi)
{
    int st;
    if (S->over_lo) {
        bind_globals(cf, S->over_lo);
        bind_globals(cf, S->over_hi);
        if ((st = aniso_expr_eval(S->over_lo, lo)) || (st = aniso_expr_eval(S->over_hi, hi)))
            return aniso_error_prefix(st, "sweep range");
    } else {
        /* defaults: asymptotic 2^100..2^400 (or the inverses); limits
         * 2^50..2^200 */
        long a = S->kind == K_ASYMPTOTIC ? 100 : 50, b = S->kind == K_ASYMPTOTIC ? 400 : 200;
        mpfr_set_ui(lo, 1, MPFR_RNDN);
        mpfr_set_ui(hi, 1, MPFR_RNDN);
        mpfr_mul_2si(lo, lo, S->to_zero ? -a : a, MPFR_RNDN);
        mpfr_mul_2si(hi, hi, S->to_zero ? -b : b, MPFR_RNDN);
    }
    if (S->sweep_scale > 1) {
        /* moved out: the same range in ln V, times the scale */
        mpfr_log(lo, lo, MPFR_RNDN);
        mpfr_mul_d(lo, lo, S->sweep_scale, MPFR_RNDN);
        mpfr_exp(lo, lo, MPFR_RNDN);
        mpfr_log(hi, hi, MPFR_RNDN);
        mpfr_mul_d(hi, hi, S->sweep_scale, MPFR_RNDN);
        mpfr_exp(hi, hi, MPFR_RNDN);
    }
    (void) p;
    if (mpfr_sgn(lo) <= 0 || mpfr_sgn(hi) <= 0 || !mpfr_number_p(lo) || !mpfr_number_p(hi))
        return aniso_error(ANISO_EDOM, "the sweep range must be positive and finite");
    return ANISO_SUCCESS;
}

/* f at the sweep's points into vals[]; at precision p. */
static int
eval_sweep(claimfile *cf, step *S, mpfr_prec_t p, size_t n, mpfr_t *xs, mpfr_t *fs)
{
    mpfr_t lo, hi, ratio;
    size_t i;
    int st;
    mpfr_inits2(p, lo, hi, ratio, (mpfr_ptr) 0);
    if ((st = sweep_values(cf, S, p, lo, hi)))
        goto out;
    mpfr_div(ratio, hi, lo, MPFR_RNDN);
    mpfr_log(ratio, ratio, MPFR_RNDN);
    mpfr_div_ui(ratio, ratio, (unsigned long) (n - 1), MPFR_RNDN);
    bind_globals(cf, S->lhs);
    for (i = 0; i < n; i++) {
        mpfr_set_prec(xs[i], p);
        mpfr_set_prec(fs[i], p);
        mpfr_mul_ui(xs[i], ratio, (unsigned long) i, MPFR_RNDN);
        mpfr_exp(xs[i], xs[i], MPFR_RNDN);
        mpfr_mul(xs[i], xs[i], lo, MPFR_RNDN);
        aniso_expr_set_var(S->lhs, S->var, xs[i]);
        if ((st = aniso_expr_eval(S->lhs, fs[i]))) {
            aniso_error_prefix(st, "at %s = 2^%.6g", S->var, log2_of(xs[i]));
            goto out;
        }
    }
out:
    mpfr_clears(lo, hi, ratio, (mpfr_ptr) 0);
    return st;
}

/* Evaluate the sweep, checking its far end and its middle against
 * p + p/2 bits and doubling p while they disagree by more than
 * rel_needed (cancellation, or a base rounded before a large power). */
static int
stable_sweep(claimfile *cf, step *S, size_t n, mpfr_t *xs, mpfr_t *fs, double rel_needed,
             mpfr_prec_t *p_used)
{
    mpfr_prec_t p = S->prec;
    int st;
    for (;;) {
        mpfr_t f2, d;
        mpfr_prec_t p2 = p + p / 2;
        if ((st = eval_sweep(cf, S, p, n, xs, fs)))
            return st;
        mpfr_inits2(p2, f2, d, (mpfr_ptr) 0);
        if ((st = eval_lets(cf, p2)))
            goto done;
        bind_globals(cf, S->lhs);
        {
            size_t which[2], k;
            mpfr_t x2, dk;
            which[0] = n - 1;
            which[1] = n / 2;
            mpfr_init2(x2, p2);
            mpfr_init2(dk, p2);
            mpfr_set_zero(d, 1);
            for (k = 0; k < 2 && !st; k++) {
                mpfr_set(x2, xs[which[k]], MPFR_RNDN);
                aniso_expr_set_var(S->lhs, S->var, x2);
                st = aniso_expr_eval(S->lhs, f2);
                if (st)
                    break;
                mpfr_sub(dk, f2, fs[which[k]], MPFR_RNDN);
                if (!mpfr_zero_p(f2))
                    mpfr_div(dk, dk, f2, MPFR_RNDN);
                mpfr_abs(dk, dk, MPFR_RNDN);
                mpfr_max(d, d, dk, MPFR_RNDN);
            }
            aniso_expr_set_var(S->lhs, S->var, NULL);
            mpfr_clears(x2, dk, (mpfr_ptr) 0);
        }
        if (st)
            goto done;
    done:
        {
            int ok = !st && mpfr_cmp_d(d, rel_needed) <= 0;
            mpfr_clears(f2, d, (mpfr_ptr) 0);
            if (st)
                return st;
            if ((st = eval_lets(cf, p)))
                return st;
            if (ok) {
                *p_used = p;
                return ANISO_SUCCESS;
            }
        }
        if (p >= 8192)
            return aniso_error(ANISO_ENOCONV, "the value at the far end of the sweep is not "
                               "stable even at %ld bits", (long) p);
        p *= 2;
        if ((st = eval_lets(cf, p)))
            return st;
    }
}

static int
run_limit(claimfile *cf, step *S, verdict *v)
{
    size_t n = S->points < 3 ? 3 : S->points, i;
    mpfr_t *xs = calloc(n, sizeof *xs), *fs = calloc(n, sizeof *fs), L, d;
    mpfr_prec_t pu = S->prec;
    double err_first = 0, err_last = 0;
    int st, falls = 1;
    if (!xs || !fs) {
        free(xs);
        free(fs);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    for (i = 0; i < n; i++) {
        mpfr_init2(xs[i], 64);
        mpfr_init2(fs[i], 64);
    }
    mpfr_inits2(64, L, d, (mpfr_ptr) 0);
    st = stable_sweep(cf, S, n, xs, fs, S->tol / 16, &pu);
    if (!st) {
        mpfr_set_prec(L, pu);
        mpfr_set_prec(d, pu);
        bind_globals(cf, S->rhs);
        st = aniso_expr_eval(S->rhs, L);
    }
    if (st)
        st = verror(v, st, aniso_error_message()); else {
        for (i = 0; i < n; i++) {
            double e;
            mpfr_sub(d, fs[i], L, MPFR_RNDN);
            mpfr_abs(d, d, MPFR_RNDN);
            if (S->rel && !mpfr_zero_p(L))
                mpfr_div(d, d, L, MPFR_RNDN);
            e = to_d(d);
            if (i == 0)
                err_first = e;
            else if (e > err_last * (1 + 1e-9) && err_last > S->tol * 1e-6)
                falls = 0;
            err_last = e;
        }
        v->pass = err_last <= S->tol && (falls || err_first <= S->tol) && !isnan(err_last);
        v->margin_value = err_last > 0 ? log10(S->tol / err_last) : INFINITY;
        if (isnan(err_last))
            v->margin_value = -INFINITY;
        /* the error did not fall: the margin must not read as holding */
        if (!v->pass && !(v->margin_value < 0))
            v->margin_value = -0.1;
        v->measured = fmt("%.3g", err_last);
        v->expected = fmt("<= %.3g %s as %s -> %s", S->tol, S->rel ? "rel" : "abs", S->var,
                          S->to_zero ? "0" : "inf");
        v->margin = isinf(v->margin_value) && v->margin_value > 0 ? fmt("exact")
                  : isinf(v->margin_value) ? fmt("-")
                  : !v->pass && !falls ? fmt("does not fall")
                  : fmt("%.1f digits", v->margin_value);
        v->note = fmt("error %.3g at %s = 2^%.6g falling to %.3g at %s = 2^%.6g (%zu points, "
                      "%ld bits)%s", err_first, S->var, log2_of(xs[0]), err_last, S->var,
                      log2_of(xs[n - 1]), n, (long) pu,
                      falls ? "" : "; the error does not fall");
    }
    for (i = 0; i < n; i++) {
        mpfr_clear(xs[i]);
        mpfr_clear(fs[i]);
    }
    free(xs);
    free(fs);
    mpfr_clears(L, d, (mpfr_ptr) 0);
    return st;
}

/* log2 of x, for notes that must not print "inf" for V beyond double range. */
static double
log2_of(mpfr_srcptr x)
{
    mpfr_t t;
    double r;
    mpfr_init2(t, 64);
    mpfr_log2(t, x, MPFR_RNDN);
    r = mpfr_get_d(t, MPFR_RNDN);
    mpfr_clear(t);
    return r;
}

/* Least squares of g on the columns of X (n x m): coefficients, the
 * diagonal of (X^T X)^-1 (the covariance for unit noise) and the rms
 * residual. */
static int
lsq(const double *X, const double *g, size_t n, size_t m, double *c, double *covd, double *rms)
{
    gsl_matrix *A = gsl_matrix_alloc(n, m), *cov = gsl_matrix_alloc(m, m);
    gsl_vector *y = gsl_vector_alloc(n), *cc = gsl_vector_alloc(m);
    gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(n, m);
    double chisq = 0, s2;
    size_t i, k;
    int st = ANISO_SUCCESS;
    if (!A || !cov || !y || !cc || !w)
        st = aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    else {
        for (i = 0; i < n; i++) {
            gsl_vector_set(y, i, g[i]);
            for (k = 0; k < m; k++)
                gsl_matrix_set(A, i, k, X[i * m + k]);
        }
        if (gsl_multifit_linear(A, y, cc, cov, &chisq, w))
            st = aniso_error(ANISO_ENOCONV, "the asymptotic fit failed");
        for (k = 0; k < m; k++)
            c[k] = gsl_vector_get(cc, k);
        *rms = sqrt(chisq / (double) n);
        /* GSL scales the covariance by chisq / (n - m): undo it.  An exact
         * fit (g = 0 to the last bit, as for N^-1 itself) has chisq = 0 and
         * a zero covariance, which would make every tolerance 0 and fail a
         * true claim: get (X^T X)^-1 from a fit of a data vector off the
         * columns' span instead (the covariance does not depend on y). */
        s2 = n > m ? chisq / (double) (n - m) : 0;
        if (!st && n > m && !(s2 > 0)) {
            gsl_vector *c2 = gsl_vector_alloc(m);
            if (!c2)
                st = aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
            else {
                for (i = 0; i < n; i++)
                    gsl_vector_set(y, i, (i & 1) ? 1.0 : -1.0);
                if (gsl_multifit_linear(A, y, c2, cov, &chisq, w))
                    st = aniso_error(ANISO_ENOCONV, "the asymptotic fit failed");
                s2 = chisq / (double) (n - m);
                gsl_vector_free(c2);
            }
        }
        for (k = 0; k < m; k++)
            covd[k] = s2 > 0 ? gsl_matrix_get(cov, k, k) / s2 : 0;
    }
    gsl_multifit_linear_free(w);
    gsl_vector_free(cc);
    gsl_vector_free(y);
    gsl_matrix_free(cov);
    gsl_matrix_free(A);
    return st;
}

/* Inverse powers of u in the fit: they absorb the next-order terms of a
 * log power, ln(1 + c0/u) = c0/u - c0^2/(2u^2) + ... */
#define ASY_NINV 4
#define ASY_MOVES 5
#define ASY_M (3 + ASY_NINV)   /* the fit's columns: 1, u, ln u, u^-1 .. u^-4 */

/* The state of an asymptotic step across its sweeps: the sweep, the
 * normalised g, the fit and its tolerances. */
typedef struct {
    size_t n;                   /* points along the sweep */
    mpfr_t *xs, *fs;            /* the variable and f at each point */
    double *X, *g, *u;          /* the fit's columns (n x ASY_M), g and u = |ln V| */
    mpfr_prec_t pu;             /* the precision the sweep needed */
    double P, C;                /* the claimed exponent and constant */
    int sign;                   /* f's sign along the sweep */
    double c[ASY_M], covd[ASY_M], rms, noise, gate;
    double tol_d, tol_k, tol_a, a0;
    double l2lo, l2hi, first_l2lo;   /* log2 of the sweep's ends; of the first sweep's */
    int moves, gate_ok;
    char *moved_err;            /* why the sweep could not move further out; NULL: it could */
} asy_state;

static void
asy_free(asy_state *A)
{
    size_t i;
    if (A->xs && A->fs)
        for (i = 0; i < A->n; i++) {
            mpfr_clear(A->xs[i]);
            mpfr_clear(A->fs[i]);
        }
    free(A->xs);
    free(A->fs);
    free(A->X);
    free(A->g);
    free(A->u);
    free(A->moved_err);
}

static int
asy_alloc(asy_state *A, size_t n, mpfr_prec_t p)
{
    size_t i;
    memset(A, 0, sizeof *A);
    A->n = n;
    A->pu = p;
    A->C = 1;
    A->xs = calloc(n, sizeof *A->xs);
    A->fs = calloc(n, sizeof *A->fs);
    A->X = calloc(n * ASY_M, sizeof *A->X);
    A->g = calloc(n, sizeof *A->g);
    A->u = calloc(n, sizeof *A->u);
    if (!A->xs || !A->fs || !A->X || !A->g || !A->u) {
        free(A->xs);
        free(A->fs);
        A->xs = A->fs = NULL;
        asy_free(A);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    for (i = 0; i < n; i++) {
        mpfr_init2(A->xs[i], 64);
        mpfr_init2(A->fs[i], 64);
    }
    return ANISO_SUCCESS;
}

/* From the sweep just evaluated: the claimed P and C, and
 * g = ln|f| - P ln V - Q ln u at every point; *gmax is max(1, |g|). */
static int
asy_normalise(claimfile *cf, step *S, asy_state *A, double *gmax)
{
    const size_t n = A->n;
    mpfr_t t, t2;
    size_t i;
    int st;
    mpfr_inits2(A->pu, t, t2, (mpfr_ptr) 0);
    bind_globals(cf, S->expo);
    bind_globals(cf, S->coef);
    st = aniso_expr_eval(S->expo, t);
    A->P = to_d(t);
    if (!st)
        st = aniso_expr_eval(S->coef, t);
    A->C = to_d(t);
    A->sign = 0;
    *gmax = 1;
    for (i = 0; i < n && !st; i++) {
        int sg = mpfr_sgn(A->fs[i]);
        if (sg == 0 || !mpfr_number_p(A->fs[i])) {
            st = aniso_error(ANISO_EDOM, "the expression is %s at %s = 2^%.6g",
                             mpfr_nan_p(A->fs[i]) ? "NaN" : "zero or infinite", S->var,
                             log2_of(A->xs[i]));
            break;
        }
        if (A->sign && sg != A->sign) {
            st = aniso_error(ANISO_EDOM, "the expression changes sign along the sweep");
            break;
        }
        A->sign = sg;
        /* g = ln|f| - P ln V - Q ln u, in MPFR: the terms cancel */
        mpfr_log(t2, A->xs[i], MPFR_RNDN);
        A->u[i] = fabs(to_d(t2));
        mpfr_mul_d(t2, t2, A->P, MPFR_RNDN);
        mpfr_abs(t, A->fs[i], MPFR_RNDN);
        mpfr_log(t, t, MPFR_RNDN);
        mpfr_sub(t, t, t2, MPFR_RNDN);
        mpfr_set_d(t2, A->u[i], MPFR_RNDN);
        mpfr_log(t2, t2, MPFR_RNDN);
        mpfr_mul_si(t2, t2, S->q, MPFR_RNDN);
        mpfr_sub(t, t, t2, MPFR_RNDN);
        A->g[i] = to_d(t);
        if (fabs(A->g[i]) > *gmax)
            *gmax = fabs(A->g[i]);
    }
    mpfr_clears(t, t2, (mpfr_ptr) 0);
    return st;
}

/* Fit g over the sweep, with the tolerances of delta and kappa and the
 * residual's gate (A->gate_ok). */
static int
asy_fit(const step *S, asy_state *A, double gmax)
{
    const size_t n = A->n, m = ASY_M;
    const double *u = A->u;
    double *X = A->X, *Xr, cr[ASY_M], cvr[ASY_M], rr, bias_d, bias_k, se_scale;
    size_t i, k;
    int st;
    A->l2lo = log2_of(A->xs[0]);
    A->l2hi = log2_of(A->xs[n - 1]);
    if (A->moves == 0)
        A->first_l2lo = A->l2lo;
    /* columns scaled to order 1 (s = u0/u in (0, 1]) for conditioning */
    for (i = 0; i < n; i++) {
        double sc = u[0] / u[i];
        X[i * m + 0] = 1;
        X[i * m + 1] = u[i] / u[0];
        X[i * m + 2] = log(u[i] / u[0]);
        for (k = 0; k < ASY_NINV; k++)
            X[i * m + 3 + k] = pow(sc, (double) (k + 1));
    }
    if ((st = lsq(X, A->g, n, m, A->c, A->covd, &A->rms)))
        return st;
    /* the truncation of the u^-j series biases the fit where the residual
     * does not show it: the change when the last term is dropped
     * estimates that bias */
    Xr = malloc(n * (m - 1) * sizeof *Xr);
    if (!Xr)
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    for (i = 0; i < n; i++)
        for (k = 0; k + 1 < m; k++)
            Xr[i * (m - 1) + k] = X[i * m + k];
    st = lsq(Xr, A->g, n, m - 1, cr, cvr, &rr);
    free(Xr);
    if (st)
        return st;
    bias_d = fabs(cr[1] - A->c[1]) / u[0];
    bias_k = fabs(cr[2] - A->c[2]);
    /* the noise of g: its rounding to double, and f's own error */
    A->noise = 4 * DBL_EPSILON * gmax + 1e-22;
    A->gate = 1e3 * A->noise;
    se_scale = fmax(A->rms, A->noise);
    A->tol_d = 8 * se_scale * sqrt(A->covd[1]) / u[0] + 2 * bias_d;
    A->tol_k = 8 * se_scale * sqrt(A->covd[2]) + 2 * bias_k;
    if (S->tol_set)
        A->tol_d = fmax(A->tol_d, S->tol);
    A->c[1] /= u[0];
    A->gate_ok = A->rms <= A->gate;
    return ANISO_SUCCESS;
}

/* The constant: a refit of g with the claimed exponent and log power,
 * giving a0 -> ln|C| and its tolerance. */
static int
asy_fit_constant(const step *S, asy_state *A)
{
    const size_t n = A->n, m = 1 + ASY_NINV;
    double cc[1 + ASY_NINV], cv[1 + ASY_NINV], r2;
    double *X2 = calloc(n * m, sizeof *X2);
    size_t i, k;
    int st;
    if (!X2)
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    for (i = 0; i < n; i++) {
        X2[i * m] = 1;
        for (k = 0; k < ASY_NINV; k++)
            X2[i * m + 1 + k] = pow(A->u[0] / A->u[i], (double) (k + 1));
    }
    st = lsq(X2, A->g, n, m, cc, cv, &r2);
    A->a0 = cc[0];
    A->tol_a = 8 * fmax(r2, A->noise) * sqrt(cv[0]);
    if (!st) {
        /* bias: the same fit without its last term, on a packed copy */
        double cr[1 + ASY_NINV], cvr[1 + ASY_NINV], rr;
        for (i = 0; i < n; i++)
            for (k = 0; k < ASY_NINV; k++)
                X2[i * ASY_NINV + k] = X2[i * m + k];
        if (!(st = lsq(X2, A->g, n, ASY_NINV, cr, cvr, &rr)))
            A->tol_a += 2 * fabs(cr[0] - cc[0]);
    }
    free(X2);
    if (S->ctol_set)
        A->tol_a = fmax(A->tol_a, S->ctol);
    return st;
}

/* P as a small fraction (-3/2) when it is one, else in %g. */
static void
power_text(double P, char *buf, size_t size)
{
    double ab = fabs(P);
    long num = 0, den;
    for (den = 1; den <= 1000; den++) {
        num = lround(ab * (double) den);
        if (fabs(ab * (double) den - (double) num) < 1e-9)
            break;
    }
    if (den <= 1000 && den > 1)
        snprintf(buf, size, "%s%ld/%ld", P < 0 ? "-" : "", num, den);
    else
        snprintf(buf, size, "%.6g", P);
}

/* The verdict of a fitted asymptotic step. */
static void
asy_verdict(const step *S, const asy_state *A, verdict *v)
{
    /* measured exponent: delta along u = |ln V| is -delta in ln V as V -> 0 */
    const double P = A->P, C = A->C, tol_d = A->tol_d, tol_k = A->tol_k, tol_a = A->tol_a;
    const int moves = A->moves, gate_ok = A->gate_ok;
    double delta = A->c[1], kappa = A->c[2], pm = S->to_zero ? P - delta : P + delta;
    double md = tol_d > 0 ? 1 - fabs(delta) / tol_d : -1;
    double mk = tol_k > 0 ? 1 - fabs(kappa) / tol_k : -1;
    double ma = 1, crel = 0, cfit = 0;
    char ptxt[64], where[200];
    power_text(P, ptxt, sizeof ptxt);
    if (moves)
        snprintf(where, sizeof where, "%.40s = 2^%.6g .. 2^%.6g (moved out %d time%s "
                 "from 2^%.6g)", S->var, A->l2lo, A->l2hi, moves, moves == 1 ? "" : "s",
                 A->first_l2lo);
    else
        snprintf(where, sizeof where, "%.40s = 2^%.6g .. 2^%.6g", S->var, A->l2lo, A->l2hi);
    if (S->has_coef && gate_ok) {
        cfit = A->sign * exp(A->a0);
        crel = fabs(cfit - C) / fabs(C);
        ma = (C * A->sign > 0 && tol_a > 0) ? 1 - fabs(A->a0 - log(fabs(C))) / tol_a : -1;
    }
    if (!gate_ok) {
        v->undecided = 1;
        v->pass = 0;
        v->margin_value = -1;
    } else if (S->bound_o) {
        /* O: a strictly faster power, or the same power with at most the
         * claimed log power (V^P's exponent error along u: delta) */
        int faster = delta < -tol_d;
        v->pass = faster || (fabs(delta) <= tol_d && kappa <= tol_k);
        v->margin_value = faster ? 1 : fmin(md, kappa <= 0 ? 1 : mk);
        if (!v->pass && v->margin_value >= 0)
            v->margin_value = -fabs(v->margin_value) - 1e-9;
    } else {
        v->pass = md >= 0 && mk >= 0 && (!S->has_coef || ma >= 0);
        v->margin_value = fmin(md, fmin(mk, S->has_coef ? ma : 1));
    }
    v->measured = S->has_coef && gate_ok
        ? fmt("p=%.9g q=%.5g C=%.9g", pm, S->q + kappa, cfit)
        : fmt("p=%.9g q=%.5g", pm, S->q + kappa);
    v->expected = S->has_coef
        ? fmt("%sp=%s q=%d C=%.9g", S->bound_o ? "O: " : "", ptxt, S->q, C)
        : fmt("%sp=%s q=%d", S->bound_o ? "O: " : "", ptxt, S->q);
    v->margin = !gate_ok ? fmt("fit rms %.2g > gate", A->rms) : fmt("%.3f", v->margin_value);
    v->note = fmt("looked over %s (%zu points, %ld bits); fit g = a + delta u + kappa "
                  "ln u + sum_j lambda_j u^-j of g = ln|f| - P ln %s - Q ln u, u = |ln "
                  "%s|: rms %.2g (gate %.2g), delta %.3g (tol %.2g), kappa %.3g (tol "
                  "%.2g)%s%s", where, A->n, (long) A->pu, S->var, S->var, A->rms, A->gate,
                  delta, tol_d, kappa, tol_k, S->has_coef ? "; constant relative error " : "",
                  S->has_coef ? "" : "");
    if (S->has_coef) {
        char *nn = fmt("%s%.3g (tol %.2g in ln C)", v->note, crel, tol_a);
        free(v->note);
        v->note = nn;
    }
    if (A->moved_err) {
        char *nn = fmt("%s; could not move further out: %s", v->note, A->moved_err);
        free(v->note);
        v->note = nn;
    }
}

/* f ~ C V^P (ln V)^Q.  Along a geometric sweep of V (u = |ln V|), the
 * normalised g = ln|f| - P ln V - Q ln u is fitted as
 *     g = a + delta u + kappa ln u + sum_j lambda_j u^-j   (j = 1..4):
 * delta is the exponent's error, kappa the log power's (both 0 for a true
 * Theta claim), a -> ln|C|.  Every tolerance is the fit's own standard
 * error (8 sigma) with the evaluation noise as its floor, and the residual
 * must pass a gate set by that noise: a claim whose remainder the fit
 * cannot absorb (slow convergence, b near 1) moves the sweep out (ln V
 * times 4, up to 4^5) and is UNDECIDED when it never passes. */
static int
run_asymptotic(claimfile *cf, step *S, verdict *v)
{
    asy_state A;
    int st;

    if ((st = asy_alloc(&A, S->points < 10 ? 10 : S->points, S->prec)))
        return st;
    S->sweep_scale = 1;
    for (A.moves = 0; A.moves <= ASY_MOVES && !st; A.moves++) {
        double gmax;
        S->sweep_scale = pow(4.0, A.moves);
        /* g needs f to about 22 digits: the fit works in doubles */
        st = stable_sweep(cf, S, A.n, A.xs, A.fs, 1e-22, &A.pu);
        if (st && A.moves > 0) {
            /* cannot look further out (a limit of the claim's own terms):
             * the last sweep's fit stands, undecided */
            char msg[400];
            snprintf(msg, sizeof msg, "%s", aniso_error_message());
            free(A.moved_err);
            A.moved_err = fmt("%s", msg);
            st = ANISO_SUCCESS;
            A.moves--;
            break;
        }
        if (st || (st = asy_normalise(cf, S, &A, &gmax)) || (st = asy_fit(S, &A, gmax)))
            break;
        if (A.gate_ok || out_of_time(v))
            break;
    }
    if (A.moves > ASY_MOVES)
        A.moves = ASY_MOVES;
    if (!st && A.gate_ok && S->has_coef)
        st = asy_fit_constant(S, &A);
    if (st)
        st = verror(v, st, aniso_error_message());
    else
        asy_verdict(S, &A, v);
    asy_free(&A);
    return st;
}

static int
run_mc(claimfile *cf, step *S, size_t index, verdict *v)
{
    mpfr_prec_t p = S->prec;
    mpfr_t *vals, f, E;
    gsl_rng *r = aniso_rng_alloc(S->seed, index);
    double mean = 0, m2 = 0, se, zs, e, det;
    size_t i, nsamp = S->samples;
    int st = ANISO_SUCCESS, enumerate = 0;
    vals = params_alloc(S, p);
    if (!r || !vals) {
        gsl_rng_free(r);
        params_free(S, vals);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    mpfr_inits2(p, f, E, (mpfr_ptr) 0);
    bind_globals(cf, S->lhs);
    bind_globals(cf, S->rhs);
    bind_params(S, S->lhs, vals);
    st = aniso_expr_eval(S->rhs, E);
    /* When every variable ranges over integers and there are at most
     * `samples` combinations (realisation indices), enumerate them once
     * each instead of drawing with replacement: the standard error is then
     * that of independent realisations, not inflated by repeated draws. */
    if (!st && (st = int_grid(cf, S, p, S->samples, &enumerate, &nsamp)) == ANISO_SUCCESS
        && !enumerate)
        nsamp = S->samples;
    for (i = 0; i < nsamp && !st; i++) {
        double x, dlt;
        if (enumerate)
            set_grid_point(S, vals, p, i);
        else if ((st = draw_params(cf, S, r, vals, p)))
            break;
        if ((st = aniso_expr_eval(S->lhs, f)))
            break;
        x = to_d(f);
        dlt = x - mean;
        mean += dlt / (double) (i + 1);
        m2 += dlt * (x - mean);
    }
    if (st)
        st = verror(v, st, aniso_error_message()); else {
        e = to_d(E);
        /* one value has no standard error: NaN would pass every test below */
        se = nsamp > 1 ? sqrt(m2 / (double) (nsamp - 1) / (double) nsamp) : INFINITY;
        zs = se > 0 ? fabs(mean - e) / se : (mean == e ? 0 : INFINITY);
        v->pass = zs <= S->z && isfinite(mean);
        v->margin_value = S->z - zs;
        det = e != 0 ? (S->z + 2.326) * se / fabs(e) : INFINITY;
        /* a mean within z SE of the value says little when the SE is wide:
         * with `detect D` a step that cannot see a relative error D is not
         * PROVED (nor FAILED when the mean is in range) */
        if (v->pass && S->detect > 0 && !(det <= S->detect))
            v->undecided = 1;
        if (nsamp < 2) {
            v->pass = 0;
            v->undecided = 1;
            v->margin_value = -INFINITY;
        }
        v->measured = fmt("%.6g +- %.2g", mean, se);
        /* power: a true mean off by r |E| is rejected with probability
         * 0.99 when r |E| >= (z + 2.326) SE (one-sided normal quantile);
         * shown on the row, since a pass says nothing without it */
        v->expected = fmt("%.6g (within %g SE; detects %.2g %%)", e, S->z, 100 * det);
        v->margin = nsamp < 2 ? fmt("-") : fmt("%.2f SE", v->margin_value);
        v->note = fmt("%zu %s at %ld bits, |mean - expected| = %.2f standard errors; "
                      "detects a relative error of %.2g with probability 0.99 (a 1 %% error "
                      "needs about %.3g samples)",
                      nsamp, enumerate ? "values enumerated" : "random samples", (long) p, zs,
                      det, e != 0 ? (double) nsamp * pow(det / 0.01, 2) : INFINITY);
        if (v->undecided) {
            char *nn = nsamp < 2
                ? fmt("%s; UNDECIDED: one value has no standard error", v->note)
                : fmt("%s; UNDECIDED: the claim asks to detect %.2g", v->note, S->detect);
            free(v->note);
            v->note = nn;
        }
    }
    params_free(S, vals);
    mpfr_clears(f, E, (mpfr_ptr) 0);
    gsl_rng_free(r);
    return st;
}

static int
add_row(aniso_prove_table *t, const char *file, const step *S, verdict *v, double secs)
{
    aniso_prove_row *r;
    if (t->n == t->cap) {
        size_t nc = t->cap ? 2 * t->cap : 32;
        aniso_prove_row *nr = realloc(t->rows, nc * sizeof *nr);
        if (!nr)
            return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
        t->rows = nr;
        t->cap = nc;
    }
    r = &t->rows[t->n];
    memset(r, 0, sizeof *r);
    r->file = strdup(file);
    r->step = strdup(S->name);
    r->method = strdup(v->method ? v->method : method_name(S));
    r->measured = v->measured ? v->measured : strdup("");
    r->expected = v->expected ? v->expected : strdup("");
    r->margin = v->margin ? v->margin : strdup("");
    r->note = v->note ? v->note : strdup("");
    v->measured = v->expected = v->margin = v->note = NULL;
    r->margin_value = v->margin_value;
    r->verdict = v->undecided ? ANISO_PROVE_UNDECIDED
               : v->pass ? ANISO_PROVE_PROVED : ANISO_PROVE_FAILED;
    r->pass = r->verdict == ANISO_PROVE_PROVED;
    r->line = S->line;
    r->seconds = secs;
    if (!r->file || !r->step || !r->method || !r->measured || !r->expected || !r->margin
        || !r->note) {
        row_clear(r);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    t->n++;
    return ANISO_SUCCESS;
}

/* Give every expression a step may evaluate the step's deadline. */
static void
set_deadline(claimfile *cf, step *S, double dl)
{
    size_t k;
    aniso_expr *es[] = { S->lhs, S->rhs, S->over_lo, S->over_hi, S->coef, S->expo };
    for (k = 0; k < sizeof es / sizeof es[0]; k++)
        if (es[k])
            aniso_expr_set_deadline(es[k], dl);
    for (k = 0; k < S->nparams; k++) {
        aniso_expr_set_deadline(S->params[k].lo, dl);
        aniso_expr_set_deadline(S->params[k].hi, dl);
    }
    for (k = 0; k < cf->nlets; k++)
        aniso_expr_set_deadline(cf->lets[k].expr, dl);
}

int
aniso_prove_text(aniso_prove_table *t, const char *name, const char *text)
{
    claimfile cf;
    size_t i;
    int st;

    memset(&cf, 0, sizeof cf);
    cf.file = name;
    cf.prec = 256;
    cf.points = 32;
    cf.seed = 1;
    cf.allow_exec = t->allow_exec;
    if (!(cf.defs = aniso_expr_defs_alloc()))
        return ANISO_ENOMEM;
    if ((st = register_cfuncs(&cf)) || (st = aniso_prove_parse(&cf, text))) {
        aniso_prove_claimfile_free(&cf);
        return st;
    }
    for (i = 0; i < cf.nsteps && !st; i++) {
        step *S = &cf.steps[i];
        verdict v;
        clock_t c0 = clock();
        if (t->only && strcmp(S->name, t->only) != 0)
            continue;
        memset(&v, 0, sizeof v);
        if (t->time_limit > 0)
            v.deadline = (double) c0 / CLOCKS_PER_SEC + t->time_limit;
        set_deadline(&cf, S, v.deadline);
        mark_step_lets(&cf, S);
        st = eval_lets(&cf, S->prec);
        if (st) {
            st = verror(&v, st, aniso_error_message());
        } else {
            switch (S->kind) {
            case K_IDENTITY: case K_INEQUALITY: {
                int done = 0;
                char *why_not = NULL;
                if (S->certify != CERT_OFF)
                    st = run_certified(&cf, S, &v, &done, &why_not);
                if (!st && !done) {
                    char *m = v.method;
                    v.method = NULL;
                    st = run_points(&cf, S, i, &v);
                    free(v.method);
                    v.method = m;
                    if (!st && why_not && v.note) {
                        char *n = fmt("%s (certification: %s)", v.note, why_not);
                        free(v.note);
                        v.note = n;
                    }
                }
                free(why_not);
                break;
            }
            case K_INTEGRAL:
                st = run_points(&cf, S, i, &v);
                break;
            case K_LIMIT:
                st = run_limit(&cf, S, &v);
                break;
            case K_ASYMPTOTIC:
                st = run_asymptotic(&cf, S, &v);
                break;
            default:
                st = run_mc(&cf, S, i, &v);
                break;
            }
        }
        if (st == ANISO_EFORMAT) {
            /* the message already names the column: add the step */
            char msg[700];
            snprintf(msg, sizeof msg, "%s", aniso_error_message());
            st = aniso_error(ANISO_EFORMAT, "%s:%u: step '%s' cannot be evaluated as "
                             "written: %s", name, S->line, S->name, msg);
        } else if (!st)
            st = add_row(t, name, S, &v, (double) (clock() - c0) / CLOCKS_PER_SEC);
        vclear(&v);
    }
    aniso_prove_claimfile_free(&cf);
    return st;
}

int
aniso_prove_file(aniso_prove_table *t, const char *path)
{
    FILE *fp = fopen(path, "rb");
    char *buf = NULL;
    size_t len = 0, cap = 0, got;
    int st;
    if (!fp)
        return aniso_error(ANISO_EIO, "%s: cannot open: %s", path, strerror(errno));
    for (;;) {
        if (len + 4096 + 1 > cap) {
            char *nb;
            cap = cap ? 2 * cap : 16384;
            if (cap > (size_t) 64 << 20) {
                free(buf);
                fclose(fp);
                return aniso_error(ANISO_EIO, "%s: file too large", path);
            }
            nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                fclose(fp);
                return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
            }
            buf = nb;
        }
        got = fread(buf + len, 1, 4096, fp);
        len += got;
        if (got < 4096)
            break;
    }
    if (ferror(fp)) {
        free(buf);
        fclose(fp);
        return aniso_error(ANISO_EIO, "%s: read error", path);
    }
    fclose(fp);
    buf[len] = '\0';
    if (strlen(buf) != len) {
        free(buf);
        return aniso_error(ANISO_EFORMAT, "%s:1:1: the file contains a NUL byte", path);
    }
    st = aniso_prove_text(t, path, buf);
    free(buf);
    return st;
}
