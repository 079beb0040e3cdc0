/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* certify.c: branch-and-bound certification of identity and inequality
 * steps (see certify.h and proofs/README.md).
 *
 * The box of the `for` ranges is enclosed in Arb balls, both sides are
 * enclosed over it, and a box whose enclosures neither prove nor refute
 * the step is bisected along its widest coordinate (in ln x for log
 * ranges, over integers for int ranges).  Boxes are taken first in, first
 * out, so the search refines the whole box evenly and the verdict does not
 * depend on the order of the parameters.  Each undecided box's midpoint is
 * also enclosed as a point: a point that certifiably violates the step is
 * a counterexample, confirmed in MPFR.
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../core/error.h"
#include "certify.h"
#include "expr_poly.h"
#include "certify_search.h"

typedef struct {
    claimfile *cf;
    step *S;
    arb_ptr balls;     /* the parameters' balls (NULL: lets only) */
    int depth;
} lookup_ctx;

/* Free variables: the step's parameters, then the lets (enclosed from
 * their own expressions, not from their rounded MPFR values). */
static int
lookup(arb_t out, const char *name, slong prec, void *data)
{
    lookup_ctx *L = data, inner;
    size_t k;
    if (L->balls)
        for (k = 0; k < L->S->nparams; k++)
            if (strcmp(L->S->params[k].var, name) == 0) {
                arb_set(out, L->balls + k);
                return ANISO_SUCCESS;
            }
    if (L->depth > 64)
        return aniso_error(ANISO_ENOTSUP, "lets nested too deeply");
    for (k = 0; k < L->cf->nlets; k++)
        if (strcmp(L->cf->lets[k].name, name) == 0) {
            inner = *L;
            inner.balls = NULL;
            inner.depth++;
            return aniso_expr_enclose_cached(L->cf->lets[k].expr, out, prec, lookup, &inner,
                                             L->cf->arbcache);
        }
    /* a point set stands for its index (coord(X, ...) reads it) */
    for (k = 0; k < L->cf->npsets; k++)
        if (strcmp(L->cf->psets[k].name, name) == 0) {
            arb_set_ui(out, (ulong) k);
            return ANISO_SUCCESS;
        }
    return aniso_error(ANISO_ENOTSUP, "'%s' has no ball enclosure", name);
}

static int
param_index(const char *name, void *data)
{
    lookup_ctx *L = data;
    size_t k;
    for (k = 0; k < L->S->nparams; k++)
        if (strcmp(L->S->params[k].var, name) == 0)
            return (int) k + 1;
    return 0;
}

/* An identity of monomials in parameters that are positive on the whole
 * box (b: the initial box), shown by exact exponent arithmetic. */
static int
try_monomial(claimfile *cf, step *S, const arf_struct *b, double *relerr)
{
    lookup_ctx L = { cf, S, NULL, 0 };
    size_t k;
    if (S->kind != K_IDENTITY || !S->rel || S->nparams == 0)
        return 0;
    for (k = 0; k < S->nparams; k++)
        if (arf_sgn(b + 2 * k) <= 0)
            return 0;
    return aniso_expr_monomial_identity(S->lhs, S->rhs, (slong) S->prec, lookup, param_index,
                                        &L, S->tol, relerr);
}

static const aniso_expr *
let_expr(const char *name, void *data)
{
    claimfile *cf = data;
    size_t k;
    for (k = 0; k < cf->nlets; k++)
        if (strcmp(cf->lets[k].name, name) == 0)
            return cf->lets[k].expr;
    return NULL;
}

/* An inequality of polynomials and max / min of parameters, shown by
 * exact expansion in each ordering of the max / min arguments (the big-O
 * sum bounds: equality along p = q, where no enclosure decides a box);
 * b: the initial box, whose lower ends are the parameters' lower bounds.
 * 1 and *ncases when certified, 0 when not (nothing concluded). */
static int
try_polycases(claimfile *cf, step *S, const arf_struct *b, size_t *ncases)
{
    const char **names;
    fmpq *lo;
    size_t k;
    int ok = 0;
    if (S->kind != K_INEQUALITY || S->nparams == 0)
        return 0;
    names = malloc(S->nparams * sizeof *names);
    lo = _fmpq_vec_init((slong) S->nparams);
    if (names) {
        for (k = 0; k < S->nparams; k++) {
            fmpz_t m;
            slong e;
            names[k] = S->params[k].var;
            fmpz_init(m);
            arf_get_fmpz_2exp(m, &e, b + 2 * k);   /* exact: the lower end is m 2^e */
            fmpq_set_fmpz_frac(lo + k, m, (fmpz_t) { 1 });
            if (e >= 0)
                fmpq_mul_2exp(lo + k, lo + k, (ulong) e);
            else
                fmpq_div_2exp(lo + k, lo + k, (ulong) -e);
            fmpz_clear(m);
        }
        ok = aniso_expr_poly_inequality(S->cmp <= CMP_LT ? S->lhs : S->rhs,
                                        S->cmp <= CMP_LT ? S->rhs : S->lhs,
                                        S->cmp == CMP_LT || S->cmp == CMP_GT, S->nparams,
                                        names, lo, let_expr, cf, ncases) == ANISO_SUCCESS;
    }
    free(names);
    _fmpq_vec_clear(lo, (slong) S->nparams);
    return ok;
}

/* +1: the step holds for every value in the balls; -1: it fails for every
 * one; 0: neither is known.  worst gets the bound used (slack lower bound
 * for inequalities, relative-or-absolute error upper bound for
 * identities). */
static int
classify(const step *S, const arb_t L, const arb_t R, slong prec, double *worst, double *excess)
{
    arb_t d, sc, t;
    int res = 0;
    *excess = 0;   /* unknown: a non-finite enclosure says nothing of the width */
    if (!arb_is_finite(L) || !arb_is_finite(R))
        return 0;
    arb_init(d);
    arb_init(sc);
    arb_init(t);
    arb_abs(sc, L);
    arb_abs(t, R);
    arb_max(sc, sc, t, prec);
    if (S->kind == K_INEQUALITY) {
        int strict = S->cmp == CMP_LT || S->cmp == CMP_GT;
        if (S->cmp <= CMP_LT)
            arb_sub(d, R, L, prec);
        else
            arb_sub(d, L, R, prec);
        if (strict ? arb_is_positive(d) : arb_is_nonnegative(d))
            res = 1;
        else if (strict ? arb_is_nonpositive(d) : arb_is_negative(d))
            res = -1;
        if (res == 1) {
            /* slack = d / scale >= lower(d) / upper(scale) */
            arf_t lo, hi;
            arf_init(lo);
            arf_init(hi);
            arb_get_lbound_arf(lo, d, 53);
            arb_get_ubound_arf(hi, sc, 53);
            *worst = arf_is_zero(hi) ? 0 : arf_get_d(lo, ARF_RND_DOWN) / arf_get_d(hi, ARF_RND_UP);
            if (isnan(*worst))
                *worst = 0;
            arf_clear(lo);
            arf_clear(hi);
        }
    } else {
        arb_sub(d, L, R, prec);
        arb_abs(d, d);
        arb_set_d(t, S->tol);
        if (S->rel)
            arb_mul(t, t, sc, prec);
        if (arb_le(d, t))
            res = 1;
        else if (arb_gt(d, t))
            res = -1;
        else {
            /* how many times the tolerance the enclosure's width is */
            double w = mag_get_d(arb_radref(d)), tt = arf_get_d(arb_midref(t), ARF_RND_UP);
            *excess = tt > 0 && isfinite(w / tt) ? w / tt : 0;
        }
        if (res == 1) {
            arf_t hi, lo;
            arf_init(hi);
            arf_init(lo);
            arb_get_ubound_arf(hi, d, 53);
            arb_get_lbound_arf(lo, sc, 53);
            *worst = arf_get_d(hi, ARF_RND_UP);
            if (S->rel && !arf_is_zero(hi))
                *worst /= arf_get_d(lo, ARF_RND_DOWN);
            arf_clear(hi);
            arf_clear(lo);
        }
    }
    arb_clear(d);
    arb_clear(sc);
    arb_clear(t);
    return res;
}

/* Enclose both sides with the parameters in balls: ANISO_SUCCESS and the
 * class in *cls, ANISO_ENOCONV when the box must be split before the
 * expression can be enclosed, ANISO_ENOTSUP when it never can. */
static int
enclose_sides(claimfile *cf, step *S, arb_ptr balls, int *cls, double *worst, double *excess)
{
    lookup_ctx L = { cf, S, balls, 0 };
    arb_t l, r;
    int st;
    slong prec = (slong) S->prec;
    arb_init(l);
    arb_init(r);
    st = aniso_expr_enclose_cached(S->lhs, l, prec, lookup, &L, cf->arbcache);
    if (!st)
        st = aniso_expr_enclose_cached(S->rhs, r, prec, lookup, &L, cf->arbcache);
    if (!st)
        *cls = classify(S, l, r, prec, worst, excess);
    arb_clear(l);
    arb_clear(r);
    return st;
}

int
aniso_certify_slack_at(claimfile *cf, step *S, arf_srcptr pt, arb_t d)
{
    arb_ptr balls = _arb_vec_init((slong) S->nparams + 1);
    lookup_ctx L = { cf, S, balls, 0 };
    arb_t l;
    size_t k;
    int st;
    arb_init(l);
    for (k = 0; k < S->nparams; k++)
        arb_set_arf(balls + k, pt + k);
    st = aniso_expr_enclose_cached(S->lhs, l, (slong) S->prec, lookup, &L, cf->arbcache);
    if (!st)
        st = aniso_expr_enclose_cached(S->rhs, d, (slong) S->prec, lookup, &L, cf->arbcache);
    if (!st) {
        arb_sub(d, d, l, (slong) S->prec);
        if (S->cmp > CMP_LT)
            arb_neg(d, d);
    }
    arb_clear(l);
    _arb_vec_clear(balls, (slong) S->nparams + 1);
    return st;
}

/* A box: 2 nparams endpoints, lo_k = b[2k], hi_k = b[2k + 1]. */
typedef struct {
    arf_struct *b;
} box;

static arf_struct *
box_new(size_t np)
{
    arf_struct *b = malloc((2 * np + 1) * sizeof *b);
    size_t i;
    if (b)
        for (i = 0; i < 2 * np; i++)
            arf_init(b + i);
    return b;
}

static void
box_free(arf_struct *b, size_t np)
{
    size_t i;
    if (!b)
        return;
    for (i = 0; i < 2 * np; i++)
        arf_clear(b + i);
    free(b);
}

/* The point p (an arf per parameter) as text. */
static char *
point_text(const step *S, arf_srcptr pt)
{
    char buf[512];
    size_t k, len = 0;
    buf[0] = '\0';
    for (k = 0; k < S->nparams && len + 40 < sizeof buf; k++)
        len += (size_t) snprintf(buf + len, sizeof buf - len, "%s%s=%.17g", k ? ", " : "",
                                 S->params[k].var, arf_get_d(pt + k, ARF_RND_NEAR));
    return strdup(buf[0] ? buf : "(no parameters)");
}

/* Widen the hull h (lo, hi per parameter; *have once set) by box b. */
static void
hull_add(const step *S, arf_struct *h, const arf_struct *b, int *have)
{
    size_t k;
    for (k = 0; k < S->nparams; k++) {
        if (!*have || arf_cmp(b + 2 * k, h + 2 * k) < 0)
            arf_set(h + 2 * k, b + 2 * k);
        if (!*have || arf_cmp(b + 2 * k + 1, h + 2 * k + 1) > 0)
            arf_set(h + 2 * k + 1, b + 2 * k + 1);
    }
    *have = 1;
}

/* The hull h as text: where the undecided boxes lie. */
static char *
hull_text(const step *S, const arf_struct *h)
{
    char buf[512];
    size_t k, len = 0;
    mpfr_t a, b;
    /* through MPFR: a box can end far below a double's range (2^-20000) */
    mpfr_inits2(64, a, b, (mpfr_ptr) 0);
    buf[0] = '\0';
    for (k = 0; k < S->nparams && len + 100 < sizeof buf; k++) {
        arf_get_mpfr(a, h + 2 * k, MPFR_RNDD);
        arf_get_mpfr(b, h + 2 * k + 1, MPFR_RNDU);
        len += (size_t) mpfr_snprintf(buf + len, sizeof buf - len, "%s%s in [%.6Rg, %.6Rg]",
                                      k ? ", " : "", S->params[k].var, a, b);
    }
    mpfr_clears(a, b, (mpfr_ptr) 0);
    return strdup(buf[0] ? buf : "(no parameters)");
}

/* The midpoint of a box (the integer below it on int ranges, the
 * geometric mean on log ranges when it lies strictly inside). */
static void
box_mid(const step *S, const arf_struct *b, arf_struct *mid, size_t k)
{
    const arf_struct *lo = b + 2 * k, *hi = b + 2 * k + 1;
    arf_add(mid, lo, hi, ARF_PREC_EXACT, ARF_RND_DOWN);
    arf_mul_2exp_si(mid, mid, -1);
    if (S->params[k].mode == R_INT)
        arf_floor(mid, mid);
    else if (S->params[k].mode == R_LOG && arf_sgn(lo) > 0) {
        double g = sqrt(arf_get_d(lo, ARF_RND_NEAR)) * sqrt(arf_get_d(hi, ARF_RND_NEAR));
        arf_t t;
        arf_init(t);
        arf_set_d(t, g);
        if (isfinite(g) && arf_cmp(t, lo) > 0 && arf_cmp(t, hi) < 0)
            arf_set(mid, t);
        arf_clear(t);
    }
}

/* The coordinate to split: the widest relative to the original box (in
 * ln x on log ranges); -1 when the box is a point. */
static long
split_dim(const step *S, const arf_struct *b, const double *w0)
{
    size_t k;
    long best = -1;
    double bw = 0;
    for (k = 0; k < S->nparams; k++) {
        double lo = arf_get_d(b + 2 * k, ARF_RND_NEAR), hi = arf_get_d(b + 2 * k + 1, ARF_RND_NEAR);
        double w = S->params[k].mode == R_LOG ? log(hi / lo) : hi - lo;
        if (arf_equal(b + 2 * k, b + 2 * k + 1))
            continue;
        w = w0[k] > 0 ? w / w0[k] : 0;
        if (!(w > 0))
            w = 1e-300;  /* still splittable (a width below double's resolution) */
        if (w > bw) {
            bw = w;
            best = (long) k;
        }
    }
    return best;
}

/* Confirm a counterexample in MPFR (the engine for values): the note says
 * what MPFR finds there. */
static char *
confirm_mpfr(claimfile *cf, step *S, arf_srcptr pt)
{
    mpfr_t *v = calloc(S->nparams + 1, sizeof *v), L, R;
    size_t k;
    char buf[400];
    int st;
    (void) cf;
    if (!v)
        return NULL;
    mpfr_inits2(S->prec, L, R, (mpfr_ptr) 0);
    for (k = 0; k < S->nparams; k++) {
        mpfr_init2(v[k], S->prec);
        arf_get_mpfr(v[k], pt + k, MPFR_RNDN);
        aniso_expr_set_var(S->lhs, S->params[k].var, v[k]);
        aniso_expr_set_var(S->rhs, S->params[k].var, v[k]);
    }
    st = aniso_expr_eval(S->lhs, L);
    if (!st)
        st = aniso_expr_eval(S->rhs, R);
    if (st)
        snprintf(buf, sizeof buf, "MPFR cannot evaluate it there: %s", aniso_error_message());
    else if (!mpfr_number_p(L) || !mpfr_number_p(R))
        snprintf(buf, sizeof buf, "MPFR gives LHS = %s, RHS = %s there (a failed evaluation)",
                 mpfr_nan_p(L) ? "NaN" : mpfr_inf_p(L) ? "inf" : "finite",
                 mpfr_nan_p(R) ? "NaN" : mpfr_inf_p(R) ? "inf" : "finite");
    else
        snprintf(buf, sizeof buf, "MPFR: LHS = %.12g, RHS = %.12g", mpfr_get_d(L, MPFR_RNDN),
                 mpfr_get_d(R, MPFR_RNDN));
    for (k = 0; k < S->nparams; k++) {
        aniso_expr_set_var(S->lhs, S->params[k].var, NULL);
        aniso_expr_set_var(S->rhs, S->params[k].var, NULL);
        mpfr_clear(v[k]);
    }
    free(v);
    mpfr_clears(L, R, (mpfr_ptr) 0);
    return strdup(buf);
}

/* The initial box from the ranges: the hull of their enclosures (a
 * superset of the box the claim names); ANISO_ENOTSUP when a range has
 * none, or cannot be sampled as written (the sampled path then reports
 * that as a malformed step). */
static int
initial_box(claimfile *cf, step *S, arf_struct *b, double *w0)
{
    lookup_ctx L = { cf, S, NULL, 0 };
    arb_t lo, hi;
    size_t k;
    int st = ANISO_SUCCESS;
    arb_init(lo);
    arb_init(hi);
    for (k = 0; k < S->nparams && !st; k++) {
        param *pa = &S->params[k];
        if ((st = aniso_expr_enclose(pa->lo, lo, (slong) S->prec, lookup, &L))
            || (st = aniso_expr_enclose(pa->hi, hi, (slong) S->prec, lookup, &L)))
            break;
        if (!arb_is_finite(lo) || !arb_is_finite(hi)) {
            st = aniso_error(ANISO_ENOTSUP, "the range of %s is not finite", pa->var);
            break;
        }
        arb_get_lbound_arf(b + 2 * k, lo, (slong) S->prec);
        arb_get_ubound_arf(b + 2 * k + 1, hi, (slong) S->prec);
        if (pa->mode == R_INT) {
            arf_ceil(b + 2 * k, b + 2 * k);
            arf_floor(b + 2 * k + 1, b + 2 * k + 1);
        }
        if (arf_cmp(b + 2 * k, b + 2 * k + 1) > 0
            || (pa->mode == R_LOG && arf_sgn(b + 2 * k) <= 0)) {
            st = aniso_error(ANISO_ENOTSUP, "the range of %s cannot be enclosed", pa->var);
            break;
        }
        {
            double a = arf_get_d(b + 2 * k, ARF_RND_NEAR), z = arf_get_d(b + 2 * k + 1, ARF_RND_NEAR);
            w0[k] = pa->mode == R_LOG ? log(z / a) : z - a;
        }
    }
    arb_clear(lo);
    arb_clear(hi);
    return st;
}

/* The ball of [lo, hi]: exactly mid (lo + hi)/2, radius (hi - lo)/2 when
 * both are exact (dyadic ends, the usual case), so that a box [0, h] is
 * not widened below 0 (x^1.5 there would be NaN); else Arb's outward
 * rounding. */
static void
box_ball(arb_t x, const arf_t lo, const arf_t hi, slong prec)
{
    arf_t m, r;
    arf_init(m);
    arf_init(r);
    arf_add(m, lo, hi, ARF_PREC_EXACT, ARF_RND_DOWN);
    arf_mul_2exp_si(m, m, -1);
    arf_sub(r, hi, lo, ARF_PREC_EXACT, ARF_RND_DOWN);
    arf_mul_2exp_si(r, r, -1);
    if (arf_bits(m) <= prec && arf_bits(r) <= MAG_BITS) {
        arf_set(arb_midref(x), m);
        /* exact (arf_get_mag would round up by an ulp): r has at most
         * MAG_BITS bits */
        arf_get_mag_lower(arb_radref(x), r);
    } else {
        /* radius R = (hi - lo)/2 rounded up to a magnitude, midpoint
         * lo + R exactly: the ball is [lo, lo + 2R], its lower end lo
         * itself (a superset of [lo, hi] whose ends Arb would round
         * outward, [0, 0.001] reaching below 0) */
        mag_t R;
        mag_init(R);
        arf_get_mag(R, r);
        arf_set_mag(m, R);
        arf_add(arb_midref(x), lo, m, ARF_PREC_EXACT, ARF_RND_DOWN);
        mag_set(arb_radref(x), R);
        mag_clear(R);
        (void) prec;
    }
    arf_clear(m);
    arf_clear(r);
}

/* Split box b in two along dimension sd at its midpoint (mid + sd is
 * overwritten) and append both halves to the queue q[*head, *tail),
 * compacting or growing it as needed.  On failure b is freed. */
static int
queue_split(const step *S, arf_struct ***qp, size_t *head, size_t *tail, size_t *cap,
            arf_struct *b, arf_struct *mid, long sd)
{
    const size_t np = S->nparams;
    arf_struct **q = *qp, *c;
    size_t k;
    if (*tail + 2 > *cap) {
        /* compact the queue, then grow it */
        arf_struct **nq;
        memmove(q, q + *head, (*tail - *head) * sizeof *q);
        *tail -= *head;
        *head = 0;
        if (*tail + 2 > *cap) {
            nq = realloc(q, 2 * *cap * sizeof *q);
            if (!nq) {
                box_free(b, np);
                return ANISO_ENOMEM;
            }
            *qp = q = nq;
            *cap *= 2;
        }
    }
    c = box_new(np);
    if (!c) {
        box_free(b, np);
        return ANISO_ENOMEM;
    }
    for (k = 0; k < 2 * np; k++)
        arf_set(c + k, b + k);
    box_mid(S, b, mid + sd, (size_t) sd);
    /* b keeps [lo, mid], c gets [mid, hi] ([mid + 1, hi] on integers) */
    arf_set(b + 2 * sd + 1, mid + sd);
    arf_set(c + 2 * sd, mid + sd);
    if (S->params[sd].mode == R_INT)
        arf_add_ui(c + 2 * sd, c + 2 * sd, 1, ARF_PREC_EXACT, ARF_RND_DOWN);
    q[(*tail)++] = b;
    q[(*tail)++] = c;
    return ANISO_SUCCESS;
}

/* ---- Touching inequalities: an exact Taylor expansion ---------------- */

#define TAYLOR_LEN 24

/* g = RHS - LHS (LHS - RHS for >=) as exact series at c: 1 and *valid. */
static int
taylor_series(step *S, const fmpq_t c, fmpq_poly_t g, slong *valid)
{
    fmpq_poly_t r;
    slong vl, vr;
    int ok;
    fmpq_poly_init(r);
    ok = aniso_expr_taylor_exact(S->lhs, S->params[0].var, c, TAYLOR_LEN, g, &vl) == 0
         && aniso_expr_taylor_exact(S->rhs, S->params[0].var, c, TAYLOR_LEN, r, &vr) == 0;
    if (ok) {
        if (S->cmp <= CMP_LT)
            fmpq_poly_sub(g, r, g);
        else
            fmpq_poly_sub(g, g, r);
        *valid = vl < vr ? vl : vr;
    }
    fmpq_poly_clear(r);
    return ok;
}

/* |g| <= M on the complex ball c +- r (+- r i), g holomorphic there. */
static int
taylor_bound(step *S, const arf_t c, const arb_t r, arb_t M)
{
    acb_t z, l, q;
    int ok;
    acb_init(z);
    acb_init(l);
    acb_init(q);
    arf_set(arb_midref(acb_realref(z)), c);
    arb_get_mag(arb_radref(acb_realref(z)), r);
    mag_set(arb_radref(acb_imagref(z)), arb_radref(acb_realref(z)));
    ok = aniso_expr_taylor_complex(S->lhs, S->params[0].var, z, (slong) S->prec, l) == 0
         && aniso_expr_taylor_complex(S->rhs, S->params[0].var, z, (slong) S->prec, q) == 0;
    if (ok) {
        acb_sub(q, q, l, (slong) S->prec);
        acb_abs(M, q, (slong) S->prec);
        ok = arb_is_finite(M);
    }
    acb_clear(z);
    acb_clear(l);
    acb_clear(q);
    return ok;
}

/* 1 when the non-strict one-parameter inequality holds on [lo, hi], shown
 * at an exact point c (0, then the ends): g(c + h) = q_m h^m + E with
 * q_0..q_(m-1) exactly 0, q_m h^m >= 0 on the box (m even, or h of one
 * sign), and |E| <= |h|^m (sum_{m<k<K} |q_k| w^(k-m)
 * + M w^(K-m) / (r^K (1 - w/r))) by Cauchy's estimate |q_k| <= M/r^k,
 * M >= |g| on the disk of radius r > w = max |h| (proofs/README.md,
 * "Touching inequalities").  This decides what no enclosure can: boxes
 * that touch the equality at c (sinc(t)^2 >= 1 - t^2/3 at t = 0). */
static int taylor_try(step *S, const arf_struct *b, arf_t badc, int *baddir);

static int enclose_sides(claimfile *cf, step *S, arb_ptr balls, int *cls, double *worst,
                         double *excess);

/* The exact expansion at c showed a leading term q_m h^m < 0 for h on the
 * side dir of c inside box b: g < 0 at c + dir h for every small enough
 * h > 0 (g(c + h) = q_m h^m (1 + O(h))), so a counterexample exists in
 * the box.  It is looked for at h = w 2^-j (w: the box's extent on that
 * side) and certified by the point enclosure, as any counterexample: 1
 * with the point in pt, else 0.  (1 + 1.0000000001 t <= exp(t) fails
 * only for t < 2e-10: no midpoint of a bisection reaches it.) */
static int
taylor_counterexample(claimfile *cf, step *S, const arf_struct *b, const arf_t c, int dir,
                      arf_struct *pt)
{
    arb_t ball;
    arf_t w;
    double bw, ex;
    int cls = 0, j;
    arb_init(ball);
    arf_init(w);
    if (dir > 0)
        arf_sub(w, b + 1, c, ARF_PREC_EXACT, ARF_RND_DOWN);
    else
        arf_sub(w, c, b, ARF_PREC_EXACT, ARF_RND_DOWN);
    for (j = 1; j <= 4 * (int) S->prec && cls != -1 && arf_sgn(w) > 0; j++) {
        arf_mul_2exp_si(w, w, -1);
        if (dir > 0)
            arf_add(pt, c, w, ARF_PREC_EXACT, ARF_RND_DOWN);
        else
            arf_sub(pt, c, w, ARF_PREC_EXACT, ARF_RND_DOWN);
        arb_set_arf(ball, pt);
        cls = 0;
        if (enclose_sides(cf, S, ball, &cls, &bw, &ex))
            cls = 0;
    }
    arb_clear(ball);
    arf_clear(w);
    return cls == -1;
}

/* taylor_try on box b: 1 with the slack 0 (the equality at the
 * expansion point) and the box counted in r->taylor; -1 with a certified
 * counterexample in pt when the expansion shows the claim false near its
 * point (at most 4 such searches per step: each box touching the point
 * would repeat it). */
static int
taylor_box(claimfile *cf, step *S, const arf_struct *b, double *slack, aniso_certify_result *r,
           arf_struct *pt, int *searches)
{
    arf_t badc;
    int dir = 0, res;
    arf_init(badc);
    res = taylor_try(S, b, badc, &dir);
    if (res) {
        *slack = 0;
        r->taylor++;
    } else if (dir && S->params[0].mode != R_INT   /* c + h must be a point of the claim */
               && (*searches)++ < 4 && taylor_counterexample(cf, S, b, badc, dir, pt))
        res = -1;
    arf_clear(badc);
    return res;
}

static int
taylor_try(step *S, const arf_struct *b, arf_t badc, int *baddir)
{
    const arf_struct *lo = b, *hi = b + 1;
    fmpq_poly_t g;
    fmpq_t c, q;
    arf_t cc;
    arb_t w, t, u, r, M, B;
    slong valid, m, k, K;
    int tryi, ok = 0, sgn;
    int strict = S->cmp == CMP_LT || S->cmp == CMP_GT;
    if (S->kind != K_INEQUALITY || S->nparams != 1)
        return 0;
    fmpq_poly_init(g);
    fmpq_init(c);
    fmpq_init(q);
    arf_init(cc);
    arb_init(w);
    arb_init(t);
    arb_init(u);
    arb_init(r);
    arb_init(M);
    arb_init(B);
    for (tryi = 0; tryi < 3 && !ok; tryi++) {
        fmpz_t mz;
        slong e;
        if (tryi == 0)
            arf_zero(cc);
        else
            arf_set(cc, tryi == 1 ? lo : hi);
        if (tryi > 0 && arf_is_zero(cc))
            continue;
        /* c as a rational (an arf is m 2^e) */
        fmpz_init(mz);
        arf_get_fmpz_2exp(mz, &e, cc);
        fmpq_set_fmpz_frac(c, mz, (fmpz_t) { 1 });
        if (e >= 0)
            fmpq_mul_2exp(c, c, (ulong) e);
        else
            fmpq_div_2exp(c, c, (ulong) -e);
        fmpz_clear(mz);
        if (arf_cmpabs_2exp_si(cc, 64) > 0 || !taylor_series(S, c, g, &valid) || valid < 2)
            continue;
        for (m = 0; m < valid; m++) {
            fmpq_poly_get_coeff_fmpq(q, g, m);
            if (!fmpq_is_zero(q))
                break;
        }
        if (m >= valid - 1)
            continue;
        /* q_m h^m < 0 on a side of c inside the box: the claim fails
         * near c (the caller looks for the counterexample) */
        if (!*baddir) {
            int side;
            for (side = 1; side >= -1; side -= 2)
                if ((side > 0 ? arf_cmp(hi, cc) > 0 : arf_cmp(lo, cc) < 0)
                    && fmpq_sgn(q) * (m % 2 == 1 ? side : 1) < 0) {
                    *baddir = side;
                    arf_set(badc, cc);
                    break;
                }
        }
        /* q_m h^m >= 0 on the box */
        sgn = fmpq_sgn(q);
        if (m % 2 == 1)
            sgn *= arf_cmp(lo, cc) >= 0 ? 1 : arf_cmp(hi, cc) <= 0 ? -1 : 0;
        if (sgn <= 0 || strict)
            continue;
        /* w = max(|lo - c|, |hi - c|) */
        arb_set_arf(t, lo);
        arb_set_arf(u, cc);
        arb_sub(t, t, u, 53);
        arb_abs(t, t);
        arb_set_arf(w, hi);
        arb_sub(w, w, u, 53);
        arb_abs(w, w);
        arb_max(w, w, t, 53);
        for (k = 0; k < 5 && !ok; k++) {
            /* r: 1.25 w, 2 w, 4 w, 1, 2 (r > w) */
            static const double f[] = { 1.25, 2, 4 };
            K = valid;
            if (k < 3)
                arb_mul_2exp_si(r, w, 0), arb_set_d(t, f[k]), arb_mul(r, w, t, 53);
            else
                arb_set_si(r, k - 2);
            if (!arb_is_positive(r) || !arb_gt(r, w) || !taylor_bound(S, cc, r, M))
                continue;
            /* B = |q_m| - sum |q_k| w^(k-m) - M w^(K-m) / (r^K (1 - w/r)) */
            arb_set_fmpq(B, q, (slong) S->prec);
            arb_abs(B, B);
            for (e = m + 1; e < K; e++) {
                fmpq_t a;
                fmpq_init(a);
                fmpq_poly_get_coeff_fmpq(a, g, e);
                arb_set_fmpq(t, a, (slong) S->prec);
                arb_abs(t, t);
                arb_pow_ui(u, w, (ulong) (e - m), (slong) S->prec);
                arb_mul(t, t, u, (slong) S->prec);
                arb_sub(B, B, t, (slong) S->prec);
                fmpq_clear(a);
            }
            arb_pow_ui(t, w, (ulong) (K - m), (slong) S->prec);
            arb_mul(t, t, M, (slong) S->prec);
            arb_pow_ui(u, r, (ulong) K, (slong) S->prec);
            arb_div(t, t, u, (slong) S->prec);
            arb_div(u, w, r, (slong) S->prec);
            arb_sub_si(u, u, 1, (slong) S->prec);
            arb_neg(u, u);
            arb_div(t, t, u, (slong) S->prec);
            arb_sub(B, B, t, (slong) S->prec);
            ok = arb_is_positive(B);
        }
    }
    fmpq_poly_clear(g);
    fmpq_clear(c);
    fmpq_clear(q);
    arf_clear(cc);
    arb_clear(w);
    arb_clear(t);
    arb_clear(u);
    arb_clear(r);
    arb_clear(M);
    arb_clear(B);
    return ok;
}

/* Why an identity or integral with int() over a real range is not
 * certified (a ball integral over a box is about as wide as the box: to
 * 1e-30 it would need boxes of width 1e-30); NULL when it may be. */
static char *
int_over_real(const step *S, const arf_struct *b)
{
    size_t k;
    for (k = 0; k < S->nparams; k++)
        if (S->params[k].mode != R_INT && S->kind != K_INEQUALITY
            && !arf_equal(b + 2 * k, b + 2 * k + 1)   /* a point range is fine */
            && (aniso_expr_has_int(S->lhs) || aniso_expr_has_int(S->rhs)))
            return prv_fmt("int() with %s over a real range (a ball enclosure over a box is "
                           "as wide as the box)", S->params[k].var);
    return NULL;
}

/* ---- Taylor models in one real parameter (expr_tmodel.c) ------------- */

#define TM_ORDER 48      /* the series' order K (K + 1 terms) */
#define TM_MAX_BOXES 400 /* boxes a Taylor model may fail on per step */
#define TM_WORK0 30000   /* nodes it may evaluate on failed boxes, beyond twice
                          * those on the boxes it certified */

/* The one real parameter of an identity or integral step with a range
 * wider than a point (the others integers or points), or -1. */
static long
tm_param(const step *S, const arf_struct *b)
{
    size_t k;
    long v = -1;
    if (S->kind == K_INEQUALITY)
        return -1;
    for (k = 0; k < S->nparams; k++)
        if (S->params[k].mode != R_INT && !arf_equal(b + 2 * k, b + 2 * k + 1)) {
            if (v >= 0)
                return -1;
            v = (long) k;
        }
    return v;
}

/* 1 when every parameter of box b but v is a point (an integer range
 * is split to points first: sums over it need one bound). */
static int
tm_ready(const step *S, const arf_struct *b, long v)
{
    size_t k;
    for (k = 0; k < S->nparams; k++)
        if ((long) k != v && !arf_equal(b + 2 * k, b + 2 * k + 1))
            return 0;
    return 1;
}

/* A Taylor model on box b (balls: its balls), once every parameter but
 * v is a point: *cls = 1 when it certifies the step there. */
static int
tm_box(claimfile *cf, step *S, const arf_struct *b, arb_ptr balls, long v, slong K, int *cls,
       double *bw, size_t *work)
{
    lookup_ctx L = { cf, S, balls, 0 };
    int ok = 0, st;
    double err = 0;
    st = aniso_expr_tmodel_identity(S->lhs, S->rhs, S->params[v].var, b + 2 * v,
                                    b + 2 * v + 1, K, (slong) S->prec, lookup, &L,
                                    cf->arbcache, S->tol, S->rel, &ok, &err, work);
    if (!st && ok) {
        *cls = 1;
        *bw = err;
    }
    return st;
}

/* The loop is over with n boxes left in q: PROVED when none, else the
 * hull of the undecided ones (with those already in hull) in r->point. */
static void
finish(const step *S, aniso_certify_result *r, arf_struct **q, size_t n, arf_struct *hull,
       int have_hull)
{
    size_t k;
    r->left += n;
    if (r->left == 0) {
        r->outcome = CERT_PROVED;
        return;
    }
    for (k = 0; k < n; k++)
        hull_add(S, hull, q[k], &have_hull);
    if (have_hull && S->nparams)
        r->point = hull_text(S, hull);
}

/* 1 (and *why) when an identity's enclosure on the first box is too
 * wide for bisection: a ball over a box of width w is about w wide, so an
 * enclosure E times the tolerance needs boxes about 1/E as wide along
 * each real range, beyond the budget by far (1 + 2 sum q^k cos 2 pi k t
 * on a box to 1e-40): say so rather than spend the budget, unless a
 * Taylor model may do it. */
static int
too_wide(const step *S, size_t nreal, double excess, char **why)
{
    if (S->kind == K_INEQUALITY || nreal == 0 || !(excess > 1e6 * (double) S->boxes))
        return 0;
    free(*why);
    *why = prv_fmt("over the real range%s the enclosure is %.2g times the tolerance (the "
                   "budget of %zu boxes cannot narrow it enough)", nreal > 1 ? "s" : "", excess,
                   S->boxes);
    return 1;
}

/* Whether the step has a Taylor model at all, tried at order 1 on box b
 * with the integer ranges at their lower ends: a step bisection cannot
 * certify (why: *hopeless) need not be bisected to find out.  When an
 * operation has no series, *v = -1 and *hopeless says so too. */
static void
tm_probe(claimfile *cf, step *S, const arf_struct *b, arb_ptr balls, long *v, char **hopeless)
{
    size_t np = S->nparams, k, w = 0;
    arf_struct *pb = box_new(np);
    int cls = 0, st;
    double bw = 0;
    if (!pb)
        return;   /* out of memory: the loop finds out */
    for (k = 0; k < np; k++) {
        arf_set(pb + 2 * k, b + 2 * k);
        arf_set(pb + 2 * k + 1, (long) k == *v ? b + 2 * k + 1 : b + 2 * k);
        box_ball(balls + k, pb + 2 * k, pb + 2 * k + 1, (slong) S->prec);
    }
    st = tm_box(cf, S, pb, balls, *v, 1, &cls, &bw, &w);
    box_free(pb, np);
    if (st == ANISO_ENOTSUP) {
        char *why = prv_fmt("%s; no Taylor model: %s", *hopeless, aniso_error_message());
        free(*hopeless);
        *hopeless = why;
        *v = -1;
    }
}

/* The Taylor model on box b in the loop of aniso_certify_step: *cls = 1
 * when it certifies the box.  It is given up (*tmv = -1) when an
 * operation has no series or it failed on too many boxes; then a step
 * that bisection alone cannot certify (hopeless: why) is NOTSUP, and 1
 * is returned (also on an error, in *st). */
static int
tm_try(claimfile *cf, step *S, const arf_struct *b, arb_ptr balls, long *tmv,
       const char *hopeless, aniso_certify_result *r, int *cls, double *bw, int *st)
{
    /* r->tmodel_terms counts the boxes it failed on, until done; the
     * work on them is bounded by what it certified (nodes evaluated, a
     * measure of work that does not depend on the machine) */
    size_t w = 0;
    int more = r->tmodel_terms < TM_MAX_BOXES
               && r->tm_work[0] < TM_WORK0 + 2 * r->tm_work[1];
    int ts = more ? tm_box(cf, S, b, balls, *tmv, TM_ORDER, cls, bw, &w) : ANISO_ENOTSUP;
    if (!more)
        aniso_error(ANISO_ENOTSUP, "it failed on %d boxes (certified %zu)", r->tmodel_terms,
                    r->tmodel);
    r->tmodel_terms += ts == ANISO_SUCCESS && *cls != 1;
    r->tm_work[ts == ANISO_SUCCESS && *cls == 1] += w;
    if (ts == ANISO_ENOTSUP) {
        *tmv = -1;
        if (!hopeless)
            return 0;
        r->outcome = CERT_NOTSUP;
        r->why = prv_fmt("%s; no Taylor model: %s", hopeless, aniso_error_message());
        *st = ANISO_SUCCESS;
        return 1;
    }
    if (ts && ts != ANISO_ENOCONV) {
        *st = ts;
        return 1;
    }
    if (*cls == 1)
        r->tmodel++;
    return 0;
}

/* 1 when the enclosures over the whole box b already prove the step
 * (then the bisection does, on one box, with a margin to show). */
static int
whole_box_holds(claimfile *cf, step *S, const arf_struct *b)
{
    arb_ptr balls = _arb_vec_init((slong) S->nparams + 1);
    double worst = 0, excess = 0;
    size_t k;
    int cls = 0;
    for (k = 0; k < S->nparams; k++)
        box_ball(balls + k, b + 2 * k, b + 2 * k + 1, (slong) S->prec);
    if (enclose_sides(cf, S, balls, &cls, &worst, &excess))
        cls = 0;
    _arb_vec_clear(balls, (slong) S->nparams + 1);
    return cls == 1;
}

/* What is decided before any bisection, on the initial box b (set here,
 * with the widths w0): 1 when r->outcome is final (no enclosure of the
 * ranges; int() over a real range with no Taylor model: NOTSUP; a
 * monomial identity or an exact polynomial inequality: PROVED), else 0,
 * with *tmv the Taylor model's parameter (or -1) and *hopeless why
 * bisection alone cannot certify (NULL when it may). */
static int
decided_at_once(claimfile *cf, step *S, arf_struct *b, double *w0, arb_ptr balls, long *tmv,
                char **hopeless, aniso_certify_result *r, double *worst)
{
    *tmv = -1;
    if (initial_box(cf, S, b, w0)) {
        r->outcome = CERT_NOTSUP;
        r->why = strdup(aniso_error_message());
        return 1;
    }
    *tmv = tm_param(S, b);
    if ((*hopeless = int_over_real(S, b)) && *tmv >= 0)
        tm_probe(cf, S, b, balls, tmv, hopeless);
    if (*hopeless && *tmv < 0) {
        r->outcome = CERT_NOTSUP;
        r->why = *hopeless;
        *hopeless = NULL;
    } else if (try_monomial(cf, S, b, worst)) {
        r->outcome = CERT_PROVED;
        r->symbolic = 1;
    } else if (!*hopeless && !whole_box_holds(cf, S, b)
               && try_polycases(cf, S, b, &r->cases)) {
        r->outcome = CERT_PROVED;
        *worst = 0;   /* a lower bound of the slack: equality may be reached */
    } else
        return 0;
    return 1;
}

/* A certified counterexample at pt: r says where and what MPFR finds. */
static void
set_failed(claimfile *cf, step *S, arf_srcptr pt, aniso_certify_result *r)
{
    r->outcome = CERT_FAILED;
    r->point = point_text(S, pt);
    r->why = confirm_mpfr(cf, S, pt);
}

int
aniso_certify_step(claimfile *cf, step *S, double deadline, aniso_certify_result *r)
{
    size_t np = S->nparams, head = 0, tail = 0, cap = 64, k, nreal = 0;
    arf_struct **q = NULL, *mid = NULL, *hull = NULL;
    double *w0 = NULL, worst = S->kind == K_INEQUALITY ? INFINITY : 0, excess = 0;
    arb_ptr balls = NULL;
    int st = ANISO_SUCCESS, have_hull = 0, ispoint, judged = 0, searches = 0;
    long tmv = -1;
    char *hopeless = NULL;    /* why bisection alone cannot certify (tm_box may) */

    memset(r, 0, sizeof *r);
    r->outcome = CERT_UNDECIDED;
    q = malloc(cap * sizeof *q);
    w0 = calloc(np + 1, sizeof *w0);
    mid = box_new(np);
    hull = box_new(np);
    balls = _arb_vec_init((slong) np + 1);
    if (!q || !w0 || !mid || !hull || !(q[0] = box_new(np))) {
        st = ANISO_ENOMEM;
        goto done;
    }
    tail = 1;
    if (!cf->arbcache && !(cf->arbcache = aniso_arb_cache_alloc())) {
        st = ANISO_ENOMEM;
        goto done;
    }
    for (k = 0; k < np; k++)
        nreal += S->params[k].mode != R_INT;
    if (decided_at_once(cf, S, q[0], w0, balls, &tmv, &hopeless, r, &worst))
        goto done;
    while (head < tail) {
        arf_struct *b = q[head];
        int cls = 0;
        double bw = worst;
        long sd;
        if (r->boxes >= S->boxes
            || (deadline > 0 && r->boxes % 64 == 0
                && (double) clock() / CLOCKS_PER_SEC > deadline))
            break;
        head++;
        r->boxes++;
        for (k = 0; k < np; k++)
            box_ball(balls + k, b + 2 * k, b + 2 * k + 1, (slong) S->prec);
        st = enclose_sides(cf, S, balls, &cls, &bw, &excess);
        /* judged on the first box with a finite, undecided enclosure (a
         * box over several integers of a sum bound is split first) */
        if (st == ANISO_SUCCESS && cls == 0 && excess > 0 && !judged++
            && too_wide(S, nreal, excess, &hopeless) && tmv < 0) {
            r->outcome = CERT_NOTSUP;
            r->why = hopeless, hopeless = NULL;
            box_free(b, np);
            goto done;
        }
        if (tmv >= 0 && cls == 0 && (st == ANISO_SUCCESS || st == ANISO_ENOCONV)
            && tm_ready(S, b, tmv) && tm_try(cf, S, b, balls, &tmv, hopeless, r, &cls, &bw, &st)) {
            box_free(b, np);
            goto done;
        }
        if (st && st != ANISO_ENOCONV) {
            if (st == ANISO_ENOTSUP) {
                r->outcome = CERT_NOTSUP;
                r->why = strdup(aniso_error_message());
                st = ANISO_SUCCESS;
            }
            box_free(b, np); /* taken off the queue: done frees only what is left */
            goto done;
        }
        st = ANISO_SUCCESS;
        if (cls == 0 && (cls = taylor_box(cf, S, b, &bw, r, mid, &searches)) == -1) {
            set_failed(cf, S, mid, r);
            box_free(b, np);
            goto done;
        }
        if (cls == 1) {
            if (S->kind == K_INEQUALITY ? bw < worst : bw > worst)
                worst = bw;
            box_free(b, np);
            continue;
        }
        /* the midpoint, as a point: a certified violation there refutes
         * the step (a whole box refuted has its midpoint refuted too); a
         * box that is a point already was that enclosure */
        ispoint = 1;
        for (k = 0; k < np; k++) {
            box_mid(S, b, mid + k, k);
            arb_set_arf(balls + k, mid + k);
            ispoint &= arf_equal(b + 2 * k, b + 2 * k + 1);
        }
        if (!ispoint) {
            cls = 0;
            st = enclose_sides(cf, S, balls, &cls, &bw, &excess);
        }
        if (st && st != ANISO_ENOCONV && st != ANISO_ENOTSUP) {
            box_free(b, np);
            goto done;
        }
        st = ANISO_SUCCESS;
        if (cls == -1) {
            set_failed(cf, S, mid, r);
            box_free(b, np);
            goto done;
        }
        sd = split_dim(S, b, w0);
        if (sd < 0) {
            /* a point box neither side of which is decided: left */
            r->left++;
            hull_add(S, hull, b, &have_hull);
            box_free(b, np);
            continue;
        }
        if ((st = queue_split(S, &q, &head, &tail, &cap, b, mid, sd)))
            goto done;
    }
    if (r->outcome == CERT_UNDECIDED && tail > head
        && aniso_certify_search(cf, S, q + head, tail - head, deadline, mid))
        set_failed(cf, S, mid, r);   /* the undecided boxes hold a sliver where it fails */
    if (r->outcome == CERT_UNDECIDED)
        finish(S, r, q + head, tail - head, hull, have_hull);
done:
    r->margin = worst;
    r->tmodel_terms = r->tmodel ? TM_ORDER + 1 : 0;
    free(hopeless);
    if (q) {
        while (head < tail)
            box_free(q[head++], np);
        free(q);
    }
    free(w0);
    box_free(mid, np);
    box_free(hull, np);
    if (balls)
        _arb_vec_clear(balls, (slong) np + 1);
    return st;
}

int
aniso_certify_point(claimfile *cf, step *S, mpfr_t *vals, int *cls, double *measure)
{
    arb_ptr balls = _arb_vec_init((slong) S->nparams + 1);
    double excess = 0;
    size_t k;
    int st;
    *cls = 0;
    *measure = S->kind == K_INEQUALITY ? INFINITY : 0;
    if (S->arb_misses >= 2 && S->arb_hits == 0) {
        /* two points neither decided: the rest in MPFR (no verdict rests
         * on this: an undecided point is checked in MPFR anyway) */
        _arb_vec_clear(balls, (slong) S->nparams + 1);
        return ANISO_SUCCESS;
    }
    if (!aniso_expr_enclosable(S->lhs) || !aniso_expr_enclosable(S->rhs)) {
        _arb_vec_clear(balls, (slong) S->nparams + 1);
        return ANISO_SUCCESS;
    }
    if (!cf->arbcache && !(cf->arbcache = aniso_arb_cache_alloc())) {
        _arb_vec_clear(balls, (slong) S->nparams + 1);
        return ANISO_ENOMEM;
    }
    for (k = 0; k < S->nparams; k++)
        arf_set_mpfr(arb_midref(balls + k), vals[k]);
    st = enclose_sides(cf, S, balls, cls, measure, &excess);
    _arb_vec_clear(balls, (slong) S->nparams + 1);
    if (st == ANISO_SUCCESS && *cls != 0)
        S->arb_hits++;
    else
        S->arb_misses++;
    if (st == ANISO_ENOCONV || st == ANISO_ENOTSUP) {
        *cls = 0;
        return ANISO_SUCCESS;
    }
    return st;
}
