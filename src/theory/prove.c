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
    char **skipped;       /* "file:line: name" of the steps `only` skipped */
    size_t nskipped, capskipped;
};

const char *
aniso_prove_verdict_name(int verdict)
{
    return verdict == ANISO_PROVE_PROVED ? "PROVED"
         : verdict == ANISO_PROVE_CHECKED ? "CHECKED"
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
aniso_prove_table_nskipped(const aniso_prove_table *t)
{
    return t->nskipped;
}

const char *
aniso_prove_table_skipped(const aniso_prove_table *t, size_t i)
{
    return i < t->nskipped ? t->skipped[i] : NULL;
}

/* Remember that `only` skipped step S of file. */
static int
note_skipped(aniso_prove_table *t, const char *file, const step *S)
{
    if (t->nskipped == t->capskipped) {
        size_t nc = t->capskipped ? 2 * t->capskipped : 16;
        char **ns = realloc(t->skipped, nc * sizeof *ns);
        if (!ns)
            return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
        t->skipped = ns;
        t->capskipped = nc;
    }
    if (!(t->skipped[t->nskipped] = prv_fmt("%s:%u: %s", file, S->line, S->name)))
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    t->nskipped++;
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
    free((char *) r->kind);
}

void
aniso_prove_table_free(aniso_prove_table *t)
{
    size_t i;
    if (!t)
        return;
    for (i = 0; i < t->n; i++)
        row_clear(&t->rows[i]);
    for (i = 0; i < t->nskipped; i++)
        free(t->skipped[i]);
    free(t->skipped);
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


char *
prv_fmt(const char *f, ...)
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

/* ---- Point sets as balls (certify.h): the coordinates are doubles, so
 * exact; the indices must be exact integers (a box over several
 * realisations is split until they are). ---- */

/* The integer ball x holds, as an MPFR value for the index checks above. */
static int
ball_index(const arb_t x, mpfr_t out)
{
    if (!arb_is_finite(x))
        return aniso_error(ANISO_ENOTSUP, "a point-set index is not finite");
    if (!arb_is_exact(x)) {
        arb_t fl, ce;
        int one;
        arb_init(fl);
        arb_init(ce);
        arb_floor(fl, x, 64);
        arb_ceil(ce, x, 64);
        one = arb_is_exact(fl) && arb_equal(fl, ce);
        arb_clear(fl);
        arb_clear(ce);
        return aniso_error(one ? ANISO_ENOTSUP : ANISO_ENOCONV,
                           "a point-set index spans several values");
    }
    arf_get_mpfr(out, arb_midref(x), MPFR_RNDN);
    return ANISO_SUCCESS;
}

/* The MPFR function fn at the exact integer arguments args[0..k). */
static int
ball_exact_call(aniso_expr_cfunc fn, arb_t y, size_t nargs, arb_srcptr args, void *data)
{
    mpfr_t a[4], v;
    mpfr_srcptr ap[4];
    size_t i;
    int st = ANISO_SUCCESS;
    if (nargs > 4)
        return aniso_error(ANISO_ENOTSUP, "too many arguments");
    mpfr_init2(v, 64);
    for (i = 0; i < nargs; i++) {
        mpfr_init2(a[i], 64);
        ap[i] = a[i];
    }
    for (i = 0; i < nargs && !st; i++)
        st = ball_index(args + i, a[i]);
    /* coord and npoints give doubles and integers: exact at 64 bits */
    if (!st && !(st = fn(v, nargs, ap, data)))
        arf_set_mpfr(arb_midref(y), v), mag_zero(arb_radref(y));
    for (i = 0; i < nargs; i++)
        mpfr_clear(a[i]);
    mpfr_clear(v);
    return st;
}

static int
cfb_coord(arb_t y, size_t nargs, arb_srcptr args, slong prec, void *data)
{
    (void) prec;
    return ball_exact_call(cf_coord, y, nargs, args, data);
}

static int
cfb_npoints(arb_t y, size_t nargs, arb_srcptr args, slong prec, void *data)
{
    (void) prec;
    return ball_exact_call(cf_npoints, y, nargs, args, data);
}

/* P_X(nu) enclosed: the sum of exp(-2 pi i nu . x_k) in balls, the
 * frequencies balls themselves (x_k exact). */
static int
cfb_periodogram(arb_t y, size_t nargs, arb_srcptr args, slong prec, void *data)
{
    const pset_entry *e = NULL;
    mpfr_t a0, a1;
    size_t r = 0, n, d, k, j;
    const double *x;
    arb_t sc, ss, arg, s, c;
    int st;
    mpfr_inits2(64, a0, a1, (mpfr_ptr) 0);
    if (!(st = ball_index(args + 0, a0)) && !(st = ball_index(args + 1, a1))
        && !(st = pset_get(data, a0, &e))) {
        n = aniso_pointset_n(e->ps);
        d = aniso_pointset_dim(e->ps);
        if (nargs != d + 2)
            st = aniso_error(ANISO_EDOM, "periodogram(%s, r, nu_1..nu_%zu) takes %zu "
                             "arguments", e->name, d, d + 2);
        else if (get_index(a1, aniso_pointset_realizations(e->ps), &r))
            st = aniso_error(ANISO_EFORMAT, "periodogram(%s, r, ...): no realisation r",
                             e->name);
    }
    mpfr_clears(a0, a1, (mpfr_ptr) 0);
    if (st)
        return st;
    x = aniso_pointset_const_data(e->ps, r);
    arb_init(sc);
    arb_init(ss);
    arb_init(arg);
    arb_init(s);
    arb_init(c);
    for (k = 0; k < n; k++) {
        arb_zero(arg);
        for (j = 0; j < d; j++) {
            arb_set_d(s, x[k * d + j]);
            arb_addmul(arg, s, args + 2 + j, prec);
        }
        arb_mul_2exp_si(arg, arg, 1);
        arb_sin_cos_pi(s, c, arg, prec);
        arb_add(sc, sc, c, prec);
        arb_add(ss, ss, s, prec);
    }
    arb_sqr(sc, sc, prec);
    arb_sqr(ss, ss, prec);
    arb_add(y, sc, ss, prec);
    arb_div_ui(y, y, (ulong) n, prec);
    arb_clear(sc);
    arb_clear(ss);
    arb_clear(arg);
    arb_clear(s);
    arb_clear(c);
    return ANISO_SUCCESS;
}

static int
register_cfuncs(claimfile *cf)
{
    int st;
    if ((st = aniso_expr_defs_add_cfunc(cf->defs, "coord", 4, cf_coord, cf))
        || (st = aniso_expr_defs_add_cfunc(cf->defs, "npoints", 1, cf_npoints, cf))
        || (st = aniso_expr_defs_add_cfunc(cf->defs, "periodogram", -1, cf_periodogram, cf))
        || (st = aniso_expr_defs_set_ball(cf->defs, "coord", cfb_coord))
        || (st = aniso_expr_defs_set_ball(cf->defs, "npoints", cfb_npoints))
        || (st = aniso_expr_defs_set_ball(cf->defs, "periodogram", cfb_periodogram)))
        return st;
    return ANISO_SUCCESS;
}


/* ---- Running ---------------------------------------------------------------------------------- */

/* Bind lets and point sets of cf into e. */
void
prv_bind_globals(claimfile *cf, aniso_expr *e)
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
int
prv_eval_lets(claimfile *cf, mpfr_prec_t p)
{
    size_t i;
    int st;
    for (i = 0; i < cf->nlets; i++) {
        let_entry *le = &cf->lets[i];
        if (le->vprec == p || !le->needed)
            continue;
        prv_bind_globals(cf, le->expr);
        mpfr_set_prec(le->val, p);
        if ((st = aniso_expr_eval(le->expr, le->val)))
            return aniso_error_prefix(st, "let %s", le->name);
        le->vprec = p;
    }
    return ANISO_SUCCESS;
}


void
prv_vclear(verdict *v)
{
    double dl = v->deadline;
    free(v->measured);
    free(v->expected);
    free(v->margin);
    free(v->note);
    free(v->method);
    free(v->kind);
    memset(v, 0, sizeof *v);
    v->deadline = dl;
}


int
prv_out_of_time(const verdict *v)
{
    return v->deadline > 0 && (double) clock() / CLOCKS_PER_SEC > v->deadline;
}

/* A step whose evaluation stopped with status st: a step that cannot be
 * evaluated as written (ANISO_EFORMAT) makes the file malformed (st is
 * returned); running out of time, a method that did not converge or a
 * program the user did not allow leave it UNDECIDED; any other error
 * (a domain error, a sign change along a sweep) refutes it. */
int
prv_verror(verdict *v, int st, const char *why)
{
    char msg[700];
    if (st == ANISO_EFORMAT)
        return st;
    if (prv_out_of_time(v))
        snprintf(msg, sizeof msg, "the step's time limit ran out (%s)", why);
    else
        snprintf(msg, sizeof msg, "%s", why);
    prv_vfail(v, msg);
    v->undecided = prv_out_of_time(v) || st == ANISO_ENOCONV || st == ANISO_ENOTSUP
                   || st == ANISO_ECHILD;
    return ANISO_SUCCESS;
}

void
prv_vfail(verdict *v, const char *why)
{
    prv_vclear(v);
    v->undecided = 0;
    v->measured = prv_fmt("error");
    v->expected = prv_fmt("-");
    v->margin = prv_fmt("-");
    v->note = prv_fmt("%s", why);
    v->margin_value = -INFINITY;
    v->pass = 0;
}


double
prv_to_d(mpfr_srcptr x)
{
    return mpfr_get_d(x, MPFR_RNDN);
}

/* Draw the step's parameters (point i) into vals; returns a status.  The
 * draw is made in MPFR at the step's precision from the range's own
 * bounds (never through doubles): [1, 1 + 1e-20] gives points inside it,
 * not 1 every time. */
static int
draw_params(claimfile *cf, step *S, gsl_rng *r, mpfr_t *vals, mpfr_prec_t p)
{
    size_t k;
    int st = ANISO_SUCCESS;
    mpfr_t lo, hi, u;
    mpfr_inits2(p, lo, hi, u, (mpfr_ptr) 0);
    for (k = 0; k < S->nparams && !st; k++) {
        param *pa = &S->params[k];
        /* 64 random bits, so that a range wider than 2^-53 of its scale
         * still sees distinct points */
        double u1 = gsl_rng_uniform(r), u2 = gsl_rng_uniform(r);
        prv_bind_globals(cf, pa->lo);
        prv_bind_globals(cf, pa->hi);
        if ((st = aniso_expr_eval(pa->lo, lo)) || (st = aniso_expr_eval(pa->hi, hi))) {
            st = aniso_error_prefix(st, "range of %s", pa->var);
            break;
        }
        /* a range that cannot be sampled as written is a malformed step */
        if (!mpfr_number_p(lo) || !mpfr_number_p(hi) || mpfr_cmp(lo, hi) > 0) {
            st = aniso_error(ANISO_EFORMAT, "the range of %s is [%.6g, %.6g]: it must be "
                             "finite with lo <= hi", pa->var, prv_to_d(lo), prv_to_d(hi));
            break;
        }
        mpfr_set_prec(vals[k], p);
        mpfr_set_d(u, u2, MPFR_RNDN);
        mpfr_mul_2si(u, u, -53, MPFR_RNDN);
        mpfr_add_d(u, u, u1, MPFR_RNDN);
        if (mpfr_cmp_ui(u, 1) >= 0)
            mpfr_set_d(u, u1, MPFR_RNDN);
        if (pa->mode == R_INT) {
            mpfr_ceil(lo, lo);
            mpfr_floor(hi, hi);
            if (mpfr_cmp(hi, lo) < 0) {
                st = aniso_error(ANISO_EFORMAT, "range of %s holds no integer", pa->var);
                break;
            }
            /* lo + floor(u (hi - lo + 1)), at most hi */
            mpfr_sub(vals[k], hi, lo, MPFR_RNDN);
            mpfr_add_ui(vals[k], vals[k], 1, MPFR_RNDN);
            mpfr_mul(vals[k], vals[k], u, MPFR_RNDD);
            mpfr_floor(vals[k], vals[k]);
            mpfr_add(vals[k], vals[k], lo, MPFR_RNDN);
            if (mpfr_cmp(vals[k], hi) > 0)
                mpfr_set(vals[k], hi, MPFR_RNDN);
        } else if (pa->mode == R_LOG) {
            if (mpfr_sgn(lo) <= 0 || mpfr_sgn(hi) <= 0) {
                st = aniso_error(ANISO_EFORMAT, "a log range of %s needs lo, hi > 0 (it is "
                                 "[%.6g, %.6g])", pa->var, prv_to_d(lo), prv_to_d(hi));
                break;
            }
            /* lo * (hi / lo)^u */
            mpfr_div(hi, hi, lo, MPFR_RNDN);
            mpfr_pow(hi, hi, u, MPFR_RNDN);
            mpfr_mul(vals[k], lo, hi, MPFR_RNDN);
        } else {
            mpfr_sub(hi, hi, lo, MPFR_RNDN);
            mpfr_mul(hi, hi, u, MPFR_RNDN);
            mpfr_add(vals[k], lo, hi, MPFR_RNDN);
        }
    }
    mpfr_clears(lo, hi, u, (mpfr_ptr) 0);
    return st;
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
        len += (size_t) mpfr_snprintf(buf + len, sizeof buf - len, "%s%s=%.10Rg",
                                      k ? ", " : "", S->params[k].var, vals[k]);
    return prv_fmt("%s", buf);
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
        prv_bind_globals(cf, S->params[k].lo);
        prv_bind_globals(cf, S->params[k].hi);
        if ((st = aniso_expr_eval(S->params[k].lo, lo))
            || (st = aniso_expr_eval(S->params[k].hi, hi)))
            break;
        a = ceil(prv_to_d(lo));
        b = floor(prv_to_d(hi));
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
    v->kind = all ? prv_fmt("enumerated at all %zu integer points, 2 precisions", npts)
                  : prv_fmt("sampled at %zu point%s, 2 precisions", npts, npts == 1 ? "" : "s");
    if (S->kind == K_INEQUALITY) {
        int strict = S->cmp == CMP_LT || S->cmp == CMP_GT;
        v->pass = strict ? worst > 0 : worst >= 0;
        v->margin_value = worst;
        v->measured = prv_fmt("min slack %.3g", worst);
        v->expected = prv_fmt("LHS %s RHS at %s%zu point%s (sampled)", cmps[S->cmp],
                          all ? "all " : "", npts, npts == 1 ? "" : "s");
        v->margin = prv_fmt("%.3g", worst);
        v->note = prv_fmt("sampled, not certified: worst point %s; slack = (RHS - LHS) / "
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
        v->measured = prv_fmt("%.3g", worst);
        v->expected = prv_fmt("<= %.3g %s at %s%zu point%s (sampled)", S->tol,
                          S->rel ? "rel" : "abs", all ? "all " : "", npts, npts == 1 ? "" : "s");
        v->margin = isinf(dig) && dig > 0 ? prv_fmt("exact") : isinf(dig) ? prv_fmt("-")
                  : prv_fmt("%.1f digits", dig);
        v->note = prv_fmt("sampled, not certified: worst point %s; largest integral error "
                      "estimate %.3g (relative)",
                      worst_pt && *worst_pt ? worst_pt : "(no parameters)", qerr);
    }
}

/* One point of a sampled step at precision p (the lets evaluated at p):
 * the error (identity, integral) or slack (inequality) in *m, the
 * largest integral error estimate folded into *qerr, the roundings that
 * hid a term in *absorbed; *nan 1 (NaN) or 2 (inf) when a side is not a
 * number. */
static int
eval_point(step *S, mpfr_prec_t p, mpfr_t L, mpfr_t R, double *m, double *qerr,
           size_t *absorbed, int *nan)
{
    double lost;
    aniso_expr_stats es;
    mpfr_t d, sc;
    int st;
    mpfr_set_prec(L, p);
    mpfr_set_prec(R, p);
    *nan = 0;
    *absorbed = 0;
    if ((st = aniso_expr_eval(S->lhs, L)))
        return st;
    aniso_expr_get_stats(S->lhs, &es);
    if (es.max_relerr > *qerr || isnan(es.max_relerr))
        *qerr = es.max_relerr;
    lost = es.lost;
    if ((st = aniso_expr_eval(S->rhs, R)))
        return st;
    aniso_expr_get_stats(S->rhs, &es);
    if (es.max_relerr > *qerr || isnan(es.max_relerr))
        *qerr = es.max_relerr;
    if (es.lost > lost || isnan(es.lost))
        lost = es.lost;
    /* inf or NaN on either side is a failure to evaluate the claim
     * there, never a point to skip (inf - inf, inf / inf are NaN) */
    if (!mpfr_number_p(L) || !mpfr_number_p(R)) {
        *nan = mpfr_nan_p(L) || mpfr_nan_p(R) ? 1 : 2;
        return ANISO_SUCCESS;
    }
    mpfr_inits2(p, d, sc, (mpfr_ptr) 0);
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
    } else {
        mpfr_sub(d, L, R, MPFR_RNDN);
        mpfr_abs(d, d, MPFR_RNDN);
        if (S->rel && !mpfr_zero_p(sc))
            mpfr_div(d, d, sc, MPFR_RNDN);
    }
    /* a slack or error below double range must not read as 0 */
    *m = prv_to_d(d);
    if (*m == 0 && !mpfr_zero_p(d))
        *m = mpfr_sgn(d) > 0 ? DBL_TRUE_MIN : -DBL_TRUE_MIN;
    /* a rounding that hid a term matters when what it hid could change
     * the verdict: more than the tolerance (identity: relative to the
     * scale, or absolute), more than the slack (inequality) */
    if (lost > 0) {
        double scale = fmax(fabs(prv_to_d(L)), fabs(prv_to_d(R)));
        double room = S->kind == K_INEQUALITY ? fabs(*m) * scale
                    : S->rel ? S->tol * scale : S->tol;
        *absorbed = !(lost < room);
    }
    mpfr_clears(d, sc, (mpfr_ptr) 0);
    return ANISO_SUCCESS;
}

/* Whether a point's measure holds the step. */
static int
point_holds(const step *S, double m)
{
    if (S->kind == K_INEQUALITY)
        return (S->cmp == CMP_LT || S->cmp == CMP_GT) ? m > 0 : m >= 0;
    return m <= S->tol && !isnan(m);
}

/* The kind of a sampled step ncert of whose npts points were enclosed
 * in Arb (each decided rigorously; still a sample of the box). */
static void
note_enclosed(verdict *v, int all, size_t npts, size_t ncert)
{
    char *kk = NULL;
    if (ncert == npts)
        kk = all ? prv_fmt("enumerated at all %zu integer points, each enclosed (Arb)", npts)
                 : prv_fmt("sampled at %zu point%s, each enclosed (Arb)", npts,
                           npts == 1 ? "" : "s");
    else if (ncert)
        kk = prv_fmt("%s (%zu enclosed in Arb)", v->kind, ncert);
    if (kk) {
        free(v->kind);
        v->kind = kk;
    }
}

/* identity, integral, inequality: random points, each evaluated at two
 * precisions, p and p2 = p + max(32, p/4) (the lets at each): a point
 * holds when it holds at both; it refutes the step when it fails at p2
 * with no term hidden by rounding there; otherwise (the precisions
 * disagree, or a term was absorbed or underflowed at p2: 1 + 1e-90 = 1)
 * it is undecided, and so is the step unless another point refutes it. */
static int
run_points(claimfile *cf, step *S, size_t index, verdict *v)
{
    mpfr_prec_t p = S->prec, p2 = p + (p / 4 > 32 ? p / 4 : 32);
    size_t npts = S->nparams ? S->points : 1, i, k, np = S->nparams ? S->nparams : 1;
    mpfr_t *vals, *pts = NULL, L, R;
    gsl_rng *r = aniso_rng_alloc(S->seed, index);
    double worst = S->kind == K_INEQUALITY ? INFINITY : 0, qerr = 0, *m1 = NULL;
    char *worst_pt = NULL, *undec_pt = NULL, *fail_pt = NULL;
    int st = ANISO_SUCCESS, nan = 0, all = 0, *cert = NULL;
    size_t nundec = 0, nfail = 0, absorbed = 0, ninit = 0, ncert = 0;

    vals = params_alloc(S, p);
    if (!r || !vals) {
        gsl_rng_free(r);
        params_free(S, vals);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    mpfr_inits2(p, L, R, (mpfr_ptr) 0);
    prv_bind_globals(cf, S->lhs);
    prv_bind_globals(cf, S->rhs);
    bind_params(S, S->lhs, vals);
    bind_params(S, S->rhs, vals);
    /* an integer box with no more points than `points` is visited whole,
     * each point once (random draws would repeat some and miss others) */
    if (S->nparams && (st = int_grid(cf, S, p, S->points, &all, &npts)) == ANISO_SUCCESS && !all)
        npts = S->points;
    if (!st && (!(pts = calloc(npts * np, sizeof *pts)) || !(m1 = calloc(npts, sizeof *m1))
                || !(cert = calloc(npts, sizeof *cert))))
        st = aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    /* pass 1, at p: draw (and keep) the points */
    for (i = 0; i < npts && !st; i++) {
        size_t ab;
        if (all)
            set_grid_point(S, vals, p, i);
        else if ((st = draw_params(cf, S, r, vals, p)))
            break;
        for (k = 0; k < S->nparams; k++) {
            mpfr_init2(pts[i * np + k], p);
            mpfr_set(pts[i * np + k], vals[k], MPFR_RNDN);
        }
        ninit = i + 1;
        /* the point enclosed in Arb first: where that decides, it is
         * rigorous at that point and no MPFR pass is needed */
        if (S->certify != CERT_OFF
            && (st = aniso_certify_point(cf, S, vals, &cert[i], &m1[i])))
            break;
        if (cert[i] != 0) {
            ncert += cert[i] == 1;
            continue;
        }
        if ((st = eval_point(S, p, L, R, &m1[i], &qerr, &ab, &nan)) || nan) {
            free(worst_pt);
            worst_pt = point_text(S, vals);
            break;
        }
    }
    /* pass 2, at p2, at the same points */
    if (!st && !nan)
        st = prv_eval_lets(cf, p2);
    for (i = 0; i < npts && !st && !nan; i++) {
        double m2;
        int h1, h2;
        for (k = 0; k < S->nparams; k++)
            mpfr_set(vals[k], pts[i * np + k], MPFR_RNDN);
        if (cert[i] != 0) {
            /* enclosed: certified at the point, or a certified
             * counterexample there */
            m2 = m1[i];
            if (cert[i] < 0 && !nfail++) {
                free(fail_pt);
                fail_pt = point_text(S, vals);
            }
            if (S->kind == K_INEQUALITY ? m2 < worst : m2 > worst || i == 0) {
                worst = m2;
                free(worst_pt);
                worst_pt = point_text(S, vals);
            }
            continue;
        }
        if ((st = eval_point(S, p2, L, R, &m2, &qerr, &absorbed, &nan)) || nan) {
            free(worst_pt);
            worst_pt = point_text(S, vals);
            break;
        }
        h1 = point_holds(S, m1[i]);
        h2 = point_holds(S, m2);
        if (!h2 && !absorbed) {
            if (!nfail++) {
                free(fail_pt);
                fail_pt = point_text(S, vals);
            }
        } else if (!h1 || !h2 || absorbed) {
            if (!nundec++)
                undec_pt = point_text(S, vals);
        }
        if (S->kind == K_INEQUALITY ? m2 < worst : m2 > worst || i == 0) {
            worst = m2;
            free(worst_pt);
            worst_pt = point_text(S, vals);
        }
    }
    if (!st)
        st = prv_eval_lets(cf, p);
    if (st) {
        char msg[600];
        snprintf(msg, sizeof msg, "%s%s%s", aniso_error_message(), worst_pt ? " at " : "",
                 worst_pt ? worst_pt : "");
        st = prv_verror(v, st, msg);
    } else if (nan) {
        char msg[600];
        snprintf(msg, sizeof msg, "%s is %s at %s", mpfr_number_p(L) ? "RHS" : "LHS",
                 nan == 1 ? "NaN" : "infinite",
                 worst_pt && *worst_pt ? worst_pt : "the point");
        prv_vfail(v, msg);
        v->measured = (free(v->measured), prv_fmt("%s", nan == 1 ? "NaN" : "inf"));
    } else {
        if (nfail) {
            /* the worst point refutes: report it */
            free(worst_pt);
            worst_pt = fail_pt;
            fail_pt = NULL;
        }
        points_verdict(S, v, worst, qerr, worst_pt, all, npts);
        note_enclosed(v, all, npts, ncert);
        if (nfail)
            v->pass = 0;
        else if (nundec) {
            char *nn = prv_fmt("%s; UNDECIDED: at %zu point%s (first %s) the two precisions "
                               "(%ld, %ld bits) disagree or rounding hid a term (absorbed, "
                               "underflowed)", v->note, nundec, nundec == 1 ? "" : "s",
                               undec_pt, (long) p, (long) p2);
            free(v->note);
            v->note = nn;
            v->undecided = 1;
            v->pass = 0;
        }
    }
    for (i = 0; i < ninit; i++)
        for (k = 0; k < S->nparams; k++)
            mpfr_clear(pts[i * np + k]);
    free(pts);
    free(m1);
    free(cert);
    params_free(S, vals);
    free(worst_pt);
    free(fail_pt);
    free(undec_pt);
    mpfr_clears(L, R, (mpfr_ptr) 0);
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
    prv_bind_globals(cf, S->lhs);
    prv_bind_globals(cf, S->rhs);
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
            v->measured = prv_fmt("min slack >= %.3g", cr.margin);
            v->expected = prv_fmt("LHS %s RHS on the whole box", cmps[S->cmp]);
            v->margin = prv_fmt("%.3g", cr.margin);
        } else {
            double dig = cr.margin > 0 ? log10(S->tol / cr.margin) : INFINITY;
            v->margin_value = dig;
            v->measured = prv_fmt("<= %.3g", cr.margin);
            v->expected = prv_fmt("<= %.3g %s on the whole box", S->tol, S->rel ? "rel" : "abs");
            v->margin = isinf(dig) ? prv_fmt("exact") : prv_fmt("%.1f digits", dig);
        }
        v->certified = 1;
        if (cr.symbolic) {
            v->note = prv_fmt("certified symbolically: both sides reduce to c * prod x^e with "
                              "the same rational exponents (every parameter > 0 on the box), "
                              "the constants enclosed in Arb (%ld bits)", (long) S->prec);
            v->kind = prv_fmt("certified (monomial identity)");
        } else if (cr.cases) {
            v->note = prv_fmt("certified exactly: in each of the %zu case%s (the orderings of "
                              "the max / min arguments), RHS - LHS expanded in the parameters' "
                              "slacks above their lower ends (all >= 0) has no negative "
                              "coefficient", cr.cases, cr.cases == 1 ? "" : "s");
            v->kind = prv_fmt("certified (exact polynomial, %zu case%s)", cr.cases,
                              cr.cases == 1 ? "" : "s");
        } else {
            v->note = prv_fmt("certified: ball enclosures (Arb, %ld bits) on %zu box%s%s",
                              (long) S->prec, cr.boxes, cr.boxes == 1 ? "" : "es",
                              cr.tmodel ? ", a Taylor model in the real parameter on each"
                              : cr.taylor ? ", touching boxes by an exact Taylor expansion" : "");
            v->kind = cr.tmodel ? prv_fmt("certified (Arb Taylor model, %d terms, %zu box%s)",
                                          cr.tmodel_terms, cr.boxes, cr.boxes == 1 ? "" : "es")
                    : cr.taylor ? prv_fmt("certified (Arb, %zu box%s, %zu by Taylor)", cr.boxes,
                                          cr.boxes == 1 ? "" : "es", cr.taylor)
                                : prv_fmt("certified (Arb, %zu box%s)", cr.boxes,
                                          cr.boxes == 1 ? "" : "es");
        }
    } else if (cr.outcome == CERT_FAILED) {
        *done = 1;
        prv_vfail(v, "");
        free(v->measured);
        free(v->expected);
        free(v->note);
        v->measured = prv_fmt("counterexample");
        v->expected = S->kind == K_INEQUALITY ? prv_fmt("LHS %s RHS on the whole box", cmps[S->cmp])
                    : prv_fmt("<= %.3g %s on the whole box", S->tol, S->rel ? "rel" : "abs");
        v->note = prv_fmt("certified counterexample at %s (ball enclosures exclude the claim "
                      "there); %s", cr.point ? cr.point : "?", cr.why ? cr.why : "");
    } else if (S->certify == CERT_REQUIRE) {
        *done = 1;
        prv_vfail(v, "");
        v->undecided = 1;
        free(v->measured);
        free(v->note);
        if (cr.outcome == CERT_NOTSUP) {
            v->measured = prv_fmt("not certifiable");
            v->note = prv_fmt("certify require: %s", cr.why ? cr.why : "no ball enclosure");
        } else {
            v->measured = prv_fmt("%zu box%s left", cr.left, cr.left == 1 ? "" : "es");
            v->note = prv_fmt("certify require: %zu box%s evaluated (budget %zu), %zu neither "
                          "certified nor refuted%s%s", cr.boxes, cr.boxes == 1 ? "" : "es",
                          S->boxes, cr.left, cr.point ? ", within " : "",
                          cr.point ? cr.point : "");
        }
    }
    if (*done)
        v->method = prv_fmt("%s, certified", method_name(S));
    else {
        v->method = prv_fmt("%s", method_name(S));
        *why_not = cr.outcome == CERT_NOTSUP
                 ? prv_fmt("%s", cr.why ? cr.why : "no ball enclosure")
                 : prv_fmt("%zu box%s left undecided after %zu evaluation%s%s%s", cr.left,
                       cr.left == 1 ? "" : "es", cr.boxes, cr.boxes == 1 ? "" : "s",
                       cr.point ? ", within " : "", cr.point ? cr.point : "");
    }
    free(cr.point);
    free(cr.why);
    return ANISO_SUCCESS;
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
    prv_bind_globals(cf, S->lhs);
    prv_bind_globals(cf, S->rhs);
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
        x = prv_to_d(f);
        dlt = x - mean;
        mean += dlt / (double) (i + 1);
        m2 += dlt * (x - mean);
    }
    if (st)
        st = prv_verror(v, st, aniso_error_message()); else {
        e = prv_to_d(E);
        /* one value has no standard error: NaN would pass every test below */
        se = nsamp > 1 ? sqrt(m2 / (double) (nsamp - 1) / (double) nsamp) : INFINITY;
        zs = se > 0 ? fabs(mean - e) / se : (mean == e ? 0 : INFINITY);
        v->pass = zs <= S->z && isfinite(mean);
        v->margin_value = S->z - zs;
        det = e != 0 ? (S->z + 2.326) * se / fabs(e) : INFINITY;
        /* a mean within z SE of the value says little when the SE is wide:
         * with `detect D` a step that cannot see a relative error D is not
         * PROVED (nor FAILED when the mean is in range) */
        /* without `detect` the default power applies: a step that cannot
         * see a 1 % error with probability 0.99 is UNDECIDED */
        if (v->pass && !(det <= (S->detect > 0 ? S->detect : 0.01)))
            v->undecided = 1;
        if (nsamp < 2) {
            v->pass = 0;
            v->undecided = 1;
            v->margin_value = -INFINITY;
        }
        v->measured = prv_fmt("%.6g +- %.2g", mean, se);
        /* power: a true mean off by r |E| is rejected with probability
         * 0.99 when r |E| >= (z + 2.326) SE (one-sided normal quantile);
         * shown on the row, since a pass says nothing without it */
        v->expected = prv_fmt("%.6g (within %g SE; detects %.2g %%)", e, S->z, 100 * det);
        v->kind = prv_fmt("Monte Carlo detecting %.2g %%", 100 * det);
        v->margin = nsamp < 2 ? prv_fmt("-") : prv_fmt("%.2f SE", v->margin_value);
        v->note = prv_fmt("%zu %s at %ld bits, |mean - expected| = %.2f standard errors; "
                      "detects a relative error of %.2g with probability 0.99 (a 1 %% error "
                      "needs about %.3g samples)",
                      nsamp, enumerate ? "values enumerated" : "random samples", (long) p, zs,
                      det, e != 0 ? (double) nsamp * pow(det / 0.01, 2) : INFINITY);
        if (v->undecided) {
            char *nn = nsamp < 2
                ? prv_fmt("%s; UNDECIDED: one value has no standard error", v->note)
                : prv_fmt("%s; UNDECIDED: the claim asks to detect %.2g", v->note,
                          S->detect > 0 ? S->detect : 0.01);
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
    r->verdict = v->undecided ? ANISO_PROVE_UNDECIDED
               : !v->pass ? ANISO_PROVE_FAILED
               : v->certified ? ANISO_PROVE_PROVED : ANISO_PROVE_CHECKED;
    /* a CHECKED row always says what it rests on */
    r->kind = r->verdict == ANISO_PROVE_FAILED || r->verdict == ANISO_PROVE_UNDECIDED
            ? strdup("-") : v->kind ? v->kind : strdup(v->certified ? "certified" : "numerical");
    if (r->kind != v->kind)
        free(v->kind);
    v->measured = v->expected = v->margin = v->note = v->kind = NULL;
    r->margin_value = v->margin_value;
    r->pass = r->verdict == ANISO_PROVE_PROVED || r->verdict == ANISO_PROVE_CHECKED;
    r->line = S->line;
    r->seconds = secs;
    if (!r->file || !r->step || !r->method || !r->measured || !r->expected || !r->margin
        || !r->note || !r->kind) {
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
    /* --time-limit covers reading the file too */
    if (t->time_limit > 0)
        cf.deadline = (double) clock() / CLOCKS_PER_SEC + t->time_limit;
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
        if (t->only && strcmp(S->name, t->only) != 0) {
            st = note_skipped(t, name, S);
            continue;
        }
        memset(&v, 0, sizeof v);
        if (t->time_limit > 0)
            v.deadline = (double) c0 / CLOCKS_PER_SEC + t->time_limit;
        set_deadline(&cf, S, v.deadline);
        mark_step_lets(&cf, S);
        st = prv_eval_lets(&cf, S->prec);
        if (st) {
            st = prv_verror(&v, st, aniso_error_message());
        } else {
            switch (S->kind) {
            case K_IDENTITY: case K_INEQUALITY: case K_INTEGRAL: {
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
                        char *n = prv_fmt("%s (certification: %s)", v.note, why_not);
                        free(v.note);
                        v.note = n;
                    }
                }
                free(why_not);
                break;
            }
            case K_LIMIT:
                st = prv_run_limit(&cf, S, &v);
                break;
            case K_ASYMPTOTIC:
                st = prv_run_asymptotic(&cf, S, &v);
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
        prv_vclear(&v);
    }
    aniso_arb_cache_free(cf.arbcache);
    cf.arbcache = NULL;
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
