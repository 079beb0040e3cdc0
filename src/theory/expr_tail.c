/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* expr_tail.c: certified tails of integrals to infinity
 * (aniso_arb_tail, expr_arb_impl.h; the rule is in proofs/README.md).
 *
 * For y >= T (T >= 1) every subexpression of the integrand is bounded by
 * an envelope
 *     v(y) = c(y) y^alpha exp(-beta y^2 - gamma y),  c(y) in C for all y >= T,
 * with C an Arb ball and alpha, beta >= 0, gamma exact numbers.  The
 * envelopes are built from the expression tree: constants (c = their
 * value), the variable (c = +-1, alpha = 1), products (the exponents add),
 * sums (the slower term dominates; the other is multiplied by its ratio,
 * which is shown to decrease on [T, inf) and so lies in (0, ratio(T)]),
 * quotients by a pure power, powers, exp of a polynomial of degree <= 2
 * (built separately: a0 + a1 y + a2 y^2, ball coefficients), |sin|,
 * |cos|, |sinc|, |J_n| <= 1, and min/max (decided when one side's
 * supremum over [T, inf) is below the other's infimum, else bounded by
 * |u| + |v|).  Whatever the tree has no envelope for, the tail has none.
 *
 * The tail int_T^inf c(y) w(y) dy, with w = y^alpha exp(...) >= 0, lies in
 * C * int_T^inf w (the mean value theorem for integrals), and
 *     beta = gamma = 0, alpha < -1:  int_T^inf w = T^(alpha+1) / (-alpha-1);
 *     otherwise, when k = 2 beta T + gamma - max(alpha, 0)/T > 0:
 *         -w'/w = -alpha/y + 2 beta y + gamma >= k on [T, inf), hence
 *         w(y) <= w(T) exp(-k (y - T)) and int_T^inf w <= w(T) / k.
 * Every bound is an Arb enclosure: nothing is sampled.
 */
#include <config.h>

#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "expr_arb_impl.h"

typedef struct {
    arb_t c, al, be, ga;
} env;

typedef struct {
    arb_t a[3];          /* a0 + a1 y + a2 y^2 */
} tpoly;

/* A binding of a slot that depends on y: its envelope and, when it has
 * one, its polynomial form. */
typedef struct ebind {
    mpfr_srcptr *slot;
    const env *e;
    const tpoly *q;      /* NULL: not a polynomial of degree <= 2 */
    const struct ebind *up;
} ebind;

typedef struct {
    actx *C;
    arb_t T;
    slong p;
    int depth;
} tctx;

static int
tnotsup(const node *n, const char *what)
{
    return aniso_error(ANISO_ENOTSUP, "column %zu: the tail of int() to inf: %s", n->col, what);
}

static void
env_init(env *e)
{
    arb_init(e->c);
    arb_init(e->al);
    arb_init(e->be);
    arb_init(e->ga);
}

static void
env_clear(env *e)
{
    arb_clear(e->c);
    arb_clear(e->al);
    arb_clear(e->be);
    arb_clear(e->ga);
}

static void
env_set(env *d, const env *s)
{
    arb_set(d->c, s->c);
    arb_set(d->al, s->al);
    arb_set(d->be, s->be);
    arb_set(d->ga, s->ga);
}

static void
tp_init(tpoly *q)
{
    int i;
    for (i = 0; i < 3; i++)
        arb_init(q->a[i]);
}

static void
tp_clear(tpoly *q)
{
    int i;
    for (i = 0; i < 3; i++)
        arb_clear(q->a[i]);
}

/* x := hull(0, x) */
static void
with_zero(arb_t x, slong p)
{
    arb_t z;
    arb_init(z);
    arb_union(x, x, z, p);
    arb_clear(z);
}

/* Make alpha, beta, gamma exact: alpha -> its upper bound u (y^(alpha-u)
 * lies in [T^(lo-u), 1] for y >= T >= 1), beta and gamma -> their lower
 * bounds l (exp(-(beta-l) y^2) lies in (0, 1]).  beta must be >= 0. */
static int
env_norm(tctx *X, const node *n, env *e)
{
    arf_t u;
    arb_t f, t;
    int st = ANISO_SUCCESS;
    if (!arb_is_finite(e->c) || !arb_is_finite(e->al) || !arb_is_finite(e->be)
        || !arb_is_finite(e->ga))
        return tnotsup(n, "a non-finite bound");
    arf_init(u);
    arb_init(f);
    arb_init(t);
    if (!arb_is_exact(e->al)) {
        arb_get_ubound_arf(u, e->al, X->p);
        arb_set_arf(t, u);
        arb_sub(t, e->al, t, X->p);          /* alpha - u <= 0 */
        arb_pow(f, X->T, t, X->p);           /* T^(alpha - u), in (0, 1] */
        arb_one(t);
        arb_union(f, f, t, X->p);
        arb_mul(e->c, e->c, f, X->p);
        arb_set_arf(e->al, u);
    }
    if (!arb_is_exact(e->be)) {
        arb_get_lbound_arf(u, e->be, X->p);
        arb_set_arf(e->be, u);
        arb_one(t);
        with_zero(t, X->p);
        arb_mul(e->c, e->c, t, X->p);
    }
    if (arb_is_negative(e->be) || !arb_is_nonnegative(e->be))
        st = tnotsup(n, "a factor that grows like exp(y^2)");
    if (!st && !arb_is_exact(e->ga)) {
        arb_get_lbound_arf(u, e->ga, X->p);
        arb_set_arf(e->ga, u);
        arb_one(t);
        with_zero(t, X->p);
        arb_mul(e->c, e->c, t, X->p);
    }
    arf_clear(u);
    arb_clear(f);
    arb_clear(t);
    return st;
}

/* w(T) = T^alpha exp(-beta T^2 - gamma T) */
static void
w_at_T(tctx *X, const env *e, arb_t w)
{
    arb_t t;
    arb_init(t);
    arb_mul(t, e->be, X->T, X->p);
    arb_add(t, t, e->ga, X->p);
    arb_mul(t, t, X->T, X->p);
    arb_neg(t, t);
    arb_exp(t, t, X->p);
    arb_pow(w, X->T, e->al, X->p);
    arb_mul(w, w, t, X->p);
    arb_clear(t);
}

/* 1 when y^da exp(-db y^2 - dg y) does not increase on [T, inf): its log
 * derivative da/y - 2 db y - dg <= max(da, 0)/T - 2 db T - dg <= 0 (db >= 0). */
static int
nonincreasing(tctx *X, const arb_t da, const arb_t db, const arb_t dg)
{
    arb_t s, t;
    int ok;
    arb_init(s);
    arb_init(t);
    arb_nonnegative_part(s, da);
    if (arb_is_nonpositive(da))
        arb_zero(s);
    arb_div(s, s, X->T, X->p);
    arb_mul(t, db, X->T, X->p);
    arb_mul_2exp_si(t, t, 1);
    arb_sub(s, s, t, X->p);
    arb_sub(s, s, dg, X->p);
    ok = arb_is_nonnegative(db) && arb_is_nonpositive(s);
    arb_clear(s);
    arb_clear(t);
    return ok;
}

/* 1 when w does not decrease on [T, inf): alpha >= 0, beta = 0, gamma <= 0. */
static int
nondecreasing(const env *e)
{
    return arb_is_nonnegative(e->al) && arb_is_zero(e->be) && arb_is_nonpositive(e->ga);
}

/* d = a + b, both normalised: the dominant term (smaller beta, then
 * smaller gamma, then larger alpha) keeps its exponents; the other is
 * multiplied by its ratio to it, in (0, ratio(T)] when the ratio does not
 * increase on [T, inf). */
static int
env_add(tctx *X, const node *n, env *d, const env *a, const env *b)
{
    const env *D = a, *O = b;
    arb_t da, db, dg, r, t;
    int cmp, st = ANISO_SUCCESS;
    if (arb_equal(a->al, b->al) && arb_equal(a->be, b->be) && arb_equal(a->ga, b->ga)) {
        arb_add(d->c, a->c, b->c, X->p);
        arb_set(d->al, a->al);
        arb_set(d->be, a->be);
        arb_set(d->ga, a->ga);
        return ANISO_SUCCESS;
    }
    cmp = arf_cmp(arb_midref(a->be), arb_midref(b->be));
    if (cmp == 0)
        cmp = arf_cmp(arb_midref(a->ga), arb_midref(b->ga));
    if (cmp == 0)
        cmp = -arf_cmp(arb_midref(a->al), arb_midref(b->al));
    if (cmp > 0) {
        D = b;
        O = a;
    }
    arb_init(da);
    arb_init(db);
    arb_init(dg);
    arb_init(r);
    arb_init(t);
    arb_sub(da, O->al, D->al, X->p);
    arb_sub(db, O->be, D->be, X->p);
    arb_sub(dg, O->ga, D->ga, X->p);
    if (!nonincreasing(X, da, db, dg))
        st = tnotsup(n, "a sum whose terms are not ordered on [T, inf)");
    else {
        /* ratio(T) = T^da exp(-db T^2 - dg T) */
        env q;
        env_init(&q);
        arb_set(q.al, da);
        arb_set(q.be, db);
        arb_set(q.ga, dg);
        w_at_T(X, &q, r);
        env_clear(&q);
        arb_mul(t, O->c, r, X->p);
        with_zero(t, X->p);
        arb_add(t, t, D->c, X->p);
        arb_set(d->al, D->al);
        arb_set(d->be, D->be);
        arb_set(d->ga, D->ga);
        arb_set(d->c, t);
    }
    arb_clear(da);
    arb_clear(db);
    arb_clear(dg);
    arb_clear(r);
    arb_clear(t);
    return st;
}

static void
env_mul(tctx *X, env *d, const env *a, const env *b)
{
    arb_mul(d->c, a->c, b->c, X->p);
    arb_add(d->al, a->al, b->al, X->p);
    arb_add(d->be, a->be, b->be, X->p);
    arb_add(d->ga, a->ga, b->ga, X->p);
}

/* Bounds of v over [T, inf): *have 0 when not known. */
static void
env_upper(tctx *X, const env *e, arb_t u, int *have)
{
    arb_t w;
    arb_init(w);
    *have = 0;
    if (nonincreasing(X, e->al, e->be, e->ga)) {
        arf_t hi;
        arf_init(hi);
        w_at_T(X, e, w);
        arb_get_ubound_arf(hi, e->c, X->p);
        if (arf_sgn(hi) < 0)
            arf_zero(hi);
        arb_set_arf(u, hi);
        arb_mul(u, u, w, X->p);
        *have = 1;
        arf_clear(hi);
    } else if (nondecreasing(e) && arb_is_nonpositive(e->c)) {
        w_at_T(X, e, w);
        arb_mul(u, e->c, w, X->p);
        *have = 1;
    }
    arb_clear(w);
}

static void
env_lower(tctx *X, const env *e, arb_t l, int *have)
{
    arb_t w;
    arb_init(w);
    *have = 0;
    if (nondecreasing(e) && arb_is_nonnegative(e->c)) {
        w_at_T(X, e, w);
        arb_mul(l, e->c, w, X->p);
        *have = 1;
    } else if (nonincreasing(X, e->al, e->be, e->ga)) {
        arf_t lo;
        arf_init(lo);
        w_at_T(X, e, w);
        arb_get_lbound_arf(lo, e->c, X->p);
        if (arf_sgn(lo) > 0)
            arf_zero(lo);
        arb_set_arf(l, lo);
        arb_mul(l, l, w, X->p);
        *have = 1;
        arf_clear(lo);
    }
    arb_clear(w);
}

/* 1 when u(y) <= v(y) for every y >= T, shown by sup u <= inf v. */
static int
env_below(tctx *X, const env *u, const env *v)
{
    arb_t a, b;
    int ha, hb, ok;
    arb_init(a);
    arb_init(b);
    env_upper(X, u, a, &ha);
    env_lower(X, v, b, &hb);
    ok = ha && hb && arb_le(a, b);
    arb_clear(a);
    arb_clear(b);
    return ok;
}

/* |v| as an envelope whose c is symmetric: [-|C|, |C|] */
static void
env_abs_hull(tctx *X, env *e)
{
    arb_t t;
    arb_init(t);
    arb_abs(e->c, e->c);
    arb_neg(t, e->c);
    arb_union(e->c, e->c, t, X->p);
    arb_clear(t);
}

static int tenv(tctx *X, const node *n, env *out, const ebind *eb, const abind *ab);
static int tpol(tctx *X, const node *n, tpoly *out, const ebind *eb, const abind *ab);

/* 1 when n depends on a slot bound in eb (the variable y, or a defined
 * function's argument that depends on it). */
static int
depends(const node *n, const ebind *eb, int depth)
{
    size_t i;
    if (depth > 400)
        return 1;
    if (n->type == N_VAR) {
        const ebind *s;
        for (s = eb; s; s = s->up)
            if (s->slot == n->slot)
                return 1;
        return 0;
    }
    if (n->type == N_CALL) {
        ebind *bs;
        const ebind *top = eb;
        int d;
        if (!n->body)
            return 1;
        bs = calloc(n->nkids ? n->nkids : 1, sizeof *bs);
        if (!bs)
            return 1;
        for (i = 0; i < n->nkids; i++)
            if (depends(n->kids[i], eb, depth + 1)) {
                bs[i].slot = &n->args[i];
                bs[i].up = top;
                top = &bs[i];
            }
        d = depends(n->body, top, depth + 1);
        free(bs);
        return d;
    }
    for (i = 0; i < n->nkids; i++)
        if (depends(n->kids[i], eb, depth + 1))
            return 1;
    return 0;
}

/* The integer an exact ball holds, within [lo, hi]. */
static int
tget_long(const arb_t x, long lo, long hi, long *out)
{
    if (!arb_is_exact(x) || !arb_is_int(x) || arf_cmpabs_2exp_si(arb_midref(x), 40) >= 0)
        return 0;
    *out = arf_get_si(arb_midref(x), ARF_RND_DOWN);
    return *out >= lo && *out <= hi;
}

/* Bind a call's arguments (konst ones as balls, the others as envelopes
 * with their polynomial forms) and run f on the body. */
typedef struct {
    env *e;
    tpoly *q;
    int wantpoly;
} callout;

static int
tcall(tctx *X, const node *n, callout *o, const ebind *eb, const abind *ab)
{
    size_t k = n->nkids ? n->nkids : 1, i;
    env *es = calloc(k, sizeof *es);
    tpoly *qs = calloc(k, sizeof *qs);
    ebind *ebs = calloc(k, sizeof *ebs);
    abind *abs_ = calloc(k, sizeof *abs_);
    arb_ptr vals = _arb_vec_init((slong) k);
    const ebind *etop = eb;
    const abind *atop = ab;
    int st = ANISO_SUCCESS;
    if (!es || !qs || !ebs || !abs_ || !n->body) {
        st = es && qs && ebs && abs_ ? tnotsup(n, "a call") : ANISO_ENOMEM;
        goto done;
    }
    for (i = 0; i < n->nkids; i++) {
        env_init(es + i);
        tp_init(qs + i);
    }
    for (i = 0; i < n->nkids && !st; i++) {
        if (!depends(n->kids[i], eb, 0)) {
            st = aniso_arb_eval_node(X->C, n->kids[i], vals + i, ab);
            abs_[i].slot = &n->args[i];
            abs_[i].val = vals + i;
            abs_[i].up = atop;
            atop = &abs_[i];
            continue;
        }
        st = tenv(X, n->kids[i], es + i, eb, ab);
        ebs[i].slot = &n->args[i];
        ebs[i].e = es + i;
        ebs[i].q = tpol(X, n->kids[i], qs + i, eb, ab) == ANISO_SUCCESS ? qs + i : NULL;
        ebs[i].up = etop;
        etop = &ebs[i];
    }
    if (!st)
        st = o->wantpoly ? tpol(X, n->body, o->q, etop, atop) : tenv(X, n->body, o->e, etop, atop);
    for (i = 0; i < n->nkids; i++) {
        env_clear(es + i);
        tp_clear(qs + i);
    }
done:
    free(es);
    free(qs);
    free(ebs);
    free(abs_);
    _arb_vec_clear(vals, (slong) k);
    return st;
}

/* The polynomial form (degree <= 2 in y) of n. */
static int
tpol(tctx *X, const node *n, tpoly *out, const ebind *eb, const abind *ab)
{
    tpoly a, b;
    int st = ANISO_SUCCESS, i, j;
    long k;
    if (++X->depth > 400) {
        X->depth--;
        return tnotsup(n, "an expression nested too deeply");
    }
    if (!depends(n, eb, 0)) {
        st = aniso_arb_eval_node(X->C, n, out->a[0], ab);
        arb_zero(out->a[1]);
        arb_zero(out->a[2]);
        X->depth--;
        return st;
    }
    tp_init(&a);
    tp_init(&b);
    switch (n->type) {
    case N_VAR: {
        const ebind *s;
        for (s = eb; s && s->slot != n->slot; s = s->up)
            ;
        if (!s || !s->q)
            st = tnotsup(n, "not a polynomial");
        else
            for (i = 0; i < 3; i++)
                arb_set(out->a[i], s->q->a[i]);
        break;
    }
    case N_NEG:
        if (!(st = tpol(X, n->kids[0], out, eb, ab)))
            for (i = 0; i < 3; i++)
                arb_neg(out->a[i], out->a[i]);
        break;
    case N_ADD: case N_SUB: case N_MUL:
        if ((st = tpol(X, n->kids[0], &a, eb, ab)) || (st = tpol(X, n->kids[1], &b, eb, ab)))
            break;
        if (n->type != N_MUL) {
            for (i = 0; i < 3; i++)
                if (n->type == N_ADD)
                    arb_add(out->a[i], a.a[i], b.a[i], X->p);
                else
                    arb_sub(out->a[i], a.a[i], b.a[i], X->p);
            break;
        }
        for (i = 0; i < 3; i++)
            arb_zero(out->a[i]);
        for (i = 0; i < 3 && !st; i++)
            for (j = 0; j < 3 && !st; j++) {
                arb_t t;
                if (arb_is_zero(a.a[i]) || arb_is_zero(b.a[j]))
                    continue;
                if (i + j > 2) {
                    st = tnotsup(n, "a polynomial of degree above 2 in exp()");
                    break;
                }
                arb_init(t);
                arb_mul(t, a.a[i], b.a[j], X->p);
                arb_add(out->a[i + j], out->a[i + j], t, X->p);
                arb_clear(t);
            }
        break;
    case N_DIV:
        if (depends(n->kids[1], eb, 0)) {
            st = tnotsup(n, "a quotient in exp()");
            break;
        }
        if ((st = tpol(X, n->kids[0], &a, eb, ab))
            || (st = aniso_arb_eval_node(X->C, n->kids[1], b.a[0], ab)))
            break;
        for (i = 0; i < 3; i++)
            arb_div(out->a[i], a.a[i], b.a[0], X->p);
        break;
    case N_POW:
        if (depends(n->kids[1], eb, 0)
            || (st = aniso_arb_eval_node(X->C, n->kids[1], b.a[0], ab)))
            break;
        if (!tget_long(b.a[0], 0, 2, &k)) {
            st = tnotsup(n, "a power in exp() other than 0, 1, 2");
            break;
        }
        if ((st = tpol(X, n->kids[0], &a, eb, ab)))
            break;
        arb_one(out->a[0]);
        arb_zero(out->a[1]);
        arb_zero(out->a[2]);
        if (k >= 1)
            for (i = 0; i < 3; i++)
                arb_set(out->a[i], a.a[i]);
        if (k == 2) {
            if (!arb_is_zero(a.a[2]) || (!arb_is_zero(a.a[1]) && !arb_is_zero(a.a[2]))) {
                st = tnotsup(n, "a polynomial of degree above 2 in exp()");
                break;
            }
            arb_mul(out->a[2], a.a[1], a.a[1], X->p);
            arb_mul(out->a[1], a.a[0], a.a[1], X->p);
            arb_mul_2exp_si(out->a[1], out->a[1], 1);
            arb_mul(out->a[0], a.a[0], a.a[0], X->p);
        }
        break;
    case N_CALL: {
        callout o = { NULL, out, 1 };
        st = tcall(X, n, &o, eb, ab);
        break;
    }
    default:
        st = tnotsup(n, "not a polynomial of degree <= 2");
    }
    tp_clear(&a);
    tp_clear(&b);
    X->depth--;
    return st;
}

/* exp(a0 + a1 y + a2 y^2) = e^a0 * exp(-(-a2) y^2 - (-a1) y) */
static int
env_exp(tctx *X, const node *n, const tpoly *q, env *out)
{
    arb_exp(out->c, q->a[0], X->p);
    arb_zero(out->al);
    arb_neg(out->be, q->a[2]);
    arb_neg(out->ga, q->a[1]);
    return env_norm(X, n, out);
}

/* min/max of the envelopes of the kids. */
static int
env_minmax(tctx *X, const node *n, env *out, const ebind *eb, const abind *ab)
{
    env v;
    size_t i;
    int st = ANISO_SUCCESS, isnin = n->fid == F_MIN;
    env_init(&v);
    for (i = 0; i < n->nkids && !st; i++) {
        if ((st = tenv(X, n->kids[i], i ? &v : out, eb, ab)) || i == 0)
            continue;
        if (env_below(X, out, &v)) {
            if (!isnin)
                env_set(out, &v);
        } else if (env_below(X, &v, out)) {
            if (isnin)
                env_set(out, &v);
        } else {
            /* |min(u, v)|, |max(u, v)| <= |u| + |v| */
            env w;
            env_init(&w);
            env_abs_hull(X, out);
            env_abs_hull(X, &v);
            env_set(&w, out);
            st = env_add(X, n, out, &w, &v);
            env_clear(&w);
        }
    }
    env_clear(&v);
    return st;
}

static int
env_pow(tctx *X, const node *n, env *out, const ebind *eb, const abind *ab)
{
    arb_t e;
    env a;
    long k;
    int st;
    arb_init(e);
    env_init(&a);
    if (depends(n->kids[1], eb, 0)) {
        /* c^q(y) with c > 0 constant: exp(q(y) log c) */
        tpoly q;
        int i;
        tp_init(&q);
        if (depends(n->kids[0], eb, 0))
            st = tnotsup(n, "a power whose base and exponent depend on the variable");
        else if (!(st = aniso_arb_eval_node(X->C, n->kids[0], e, ab))
                 && !(st = arb_is_positive(e) ? tpol(X, n->kids[1], &q, eb, ab)
                                              : tnotsup(n, "a power of a base <= 0"))) {
            arb_log(e, e, X->p);
            for (i = 0; i < 3; i++)
                arb_mul(q.a[i], q.a[i], e, X->p);
            st = env_exp(X, n, &q, out);
        }
        tp_clear(&q);
        goto done;
    }
    if ((st = aniso_arb_eval_node(X->C, n->kids[1], e, ab))
        || (st = tenv(X, n->kids[0], &a, eb, ab)))
        goto done;
    if (tget_long(e, -64, 64, &k)) {
        long i, m = k < 0 ? -k : k;
        arb_one(out->c);
        arb_zero(out->al);
        arb_zero(out->be);
        arb_zero(out->ga);
        for (i = 0; i < m; i++)
            env_mul(X, out, out, &a);
        if (k < 0) {
            if (!arb_is_zero(out->be) || !arb_is_zero(out->ga) || arb_contains_zero(out->c)) {
                st = tnotsup(n, "a negative power of a factor that is not a pure power");
                goto done;
            }
            arb_inv(out->c, out->c, X->p);
            arb_neg(out->al, out->al);
        }
    } else if (!arb_is_positive(a.c)) {
        st = tnotsup(n, "a real power of a factor not known to be positive");
        goto done;
    } else if (arb_is_positive(e) || (arb_is_negative(e) && arb_is_zero(a.be)
                                      && arb_is_zero(a.ga))) {
        /* (c y^a e^(...))^q = c^q y^(a q) e^(q ...), c(y)^q in C^q */
        arb_pow(out->c, a.c, e, X->p);
        arb_mul(out->al, a.al, e, X->p);
        arb_mul(out->be, a.be, e, X->p);
        arb_mul(out->ga, a.ga, e, X->p);
    } else {
        st = tnotsup(n, "a power of this sign");
        goto done;
    }
    st = env_norm(X, n, out);
done:
    arb_clear(e);
    env_clear(&a);
    return st;
}

static int
env_func(tctx *X, const node *n, env *out, const ebind *eb, const abind *ab)
{
    tpoly q;
    int st = ANISO_SUCCESS;
    switch (n->fid) {
    case F_EXP:
        tp_init(&q);
        if (!(st = tpol(X, n->kids[0], &q, eb, ab)))
            st = env_exp(X, n, &q, out);
        tp_clear(&q);
        return st;
    case F_BESSELJ:
        if (depends(n->kids[0], eb, 0))
            return tnotsup(n, "a Bessel function of a varying order");
        {
            arb_t o;
            long k;
            arb_init(o);
            st = aniso_arb_eval_node(X->C, n->kids[0], o, ab);
            if (!st && !tget_long(o, -ANISO_EXPR_MAX_BESSEL_ORDER, ANISO_EXPR_MAX_BESSEL_ORDER, &k))
                st = tnotsup(n, "a Bessel function of a non-integer order");
            arb_clear(o);
            if (st)
                return st;
        }
        /* |J_n(x)| <= 1 for integer n and real x */
        /* fall through */
    case F_SIN: case F_COS: case F_SINC:
        arb_zero_pm_one(out->c);
        arb_zero(out->al);
        arb_zero(out->be);
        arb_zero(out->ga);
        return ANISO_SUCCESS;
    case F_ABS:
        if (!(st = tenv(X, n->kids[0], out, eb, ab))) {
            arb_abs(out->c, out->c);
            arb_nonnegative_part(out->c, out->c);
        }
        return st;
    case F_MIN: case F_MAX:
        return env_minmax(X, n, out, eb, ab);
    default:
        return tnotsup(n, n->name ? n->name : "a function");
    }
}

static int
tenv(tctx *X, const node *n, env *out, const ebind *eb, const abind *ab)
{
    env a, b;
    int st = ANISO_SUCCESS;
    if (X->C->timed_out)
        return aniso_error(ANISO_ENOCONV, "the time limit ran out");
    if (++X->depth > 400) {
        X->depth--;
        return tnotsup(n, "an expression nested too deeply");
    }
    if (!depends(n, eb, 0)) {
        st = aniso_arb_eval_node(X->C, n, out->c, ab);
        arb_zero(out->al);
        arb_zero(out->be);
        arb_zero(out->ga);
        X->depth--;
        return st;
    }
    env_init(&a);
    env_init(&b);
    switch (n->type) {
    case N_VAR: {
        const ebind *s;
        for (s = eb; s && s->slot != n->slot; s = s->up)
            ;
        if (!s)
            st = tnotsup(n, "a variable");
        else
            env_set(out, s->e);
        break;
    }
    case N_NEG:
        if (!(st = tenv(X, n->kids[0], out, eb, ab)))
            arb_neg(out->c, out->c);
        break;
    case N_ADD: case N_SUB: case N_MUL: case N_DIV:
        if ((st = tenv(X, n->kids[0], &a, eb, ab)) || (st = tenv(X, n->kids[1], &b, eb, ab)))
            break;
        if (n->type == N_SUB)
            arb_neg(b.c, b.c);
        if (n->type == N_ADD || n->type == N_SUB)
            st = env_add(X, n, out, &a, &b);
        else if (n->type == N_MUL)
            env_mul(X, out, &a, &b);
        else if (!arb_is_zero(b.be) || !arb_is_zero(b.ga) || arb_contains_zero(b.c))
            st = tnotsup(n, "a quotient by a factor that is not a nonzero pure power");
        else {
            arb_div(out->c, a.c, b.c, X->p);
            arb_sub(out->al, a.al, b.al, X->p);
            arb_set(out->be, a.be);
            arb_set(out->ga, a.ga);
        }
        if (!st)
            st = env_norm(X, n, out);
        break;
    case N_POW:
        st = env_pow(X, n, out, eb, ab);
        break;
    case N_FUNC:
        st = env_func(X, n, out, eb, ab);
        break;
    case N_SUM: {
        arb_t lo, hi, k;
        long i0 = 0, i1 = -1, i;
        abind in;
        arb_init(lo);
        arb_init(hi);
        arb_init(k);
        if (n->type != N_SUM || depends(n->kids[2], eb, 0) || depends(n->kids[3], eb, 0))
            st = tnotsup(n, "a sum with varying bounds");
        else if (!(st = aniso_arb_eval_node(X->C, n->kids[2], lo, ab))
                 && !(st = aniso_arb_eval_node(X->C, n->kids[3], hi, ab))
                 && (!tget_long(lo, -(1L << 30), 1L << 30, &i0)
                     || !tget_long(hi, -(1L << 30), 1L << 30, &i1)
                     || i1 - i0 >= 4096))
            st = tnotsup(n, "a sum with these bounds");
        in.slot = (mpfr_srcptr *) &n->bind;
        in.val = k;
        in.up = ab;
        arb_zero(out->c);
        arb_zero(out->al);
        arb_zero(out->be);
        arb_zero(out->ga);
        for (i = i0; !st && i <= i1; i++) {
            arb_set_si(k, i);
            if (!(st = tenv(X, n->kids[0], &a, eb, &in))) {
                env_set(&b, out);
                st = env_add(X, n, out, &b, &a);
            }
        }
        arb_clear(lo);
        arb_clear(hi);
        arb_clear(k);
        break;
    }
    case N_CALL: {
        callout o = { out, NULL, 0 };
        st = tcall(X, n, &o, eb, ab);
        break;
    }
    default:
        st = tnotsup(n, n->name ? n->name : "this expression");
    }
    env_clear(&a);
    env_clear(&b);
    X->depth--;
    return st;
}

int
aniso_arb_tail(actx *C, const node *n, const abind *b, const arb_t T, int neg, arb_t out)
{
    tctx X;
    env y, f;
    tpoly q;
    ebind eb;
    arb_t w, k, t;
    int st;
    X.C = C;
    X.p = C->prec;
    X.depth = 0;
    arb_init(X.T);
    arb_set(X.T, T);
    env_init(&y);
    env_init(&f);
    tp_init(&q);
    arb_init(w);
    arb_init(k);
    arb_init(t);
    if (!arb_is_exact(T) || arf_cmp_si(arb_midref(T), 1) < 0) {
        st = tnotsup(n, "T below 1");
        goto done;
    }
    /* x = s y, y >= T */
    arb_set_si(y.c, neg ? -1 : 1);
    arb_one(y.al);
    arb_set_si(q.a[1], neg ? -1 : 1);
    eb.slot = (mpfr_srcptr *) &n->bind;
    eb.e = &y;
    eb.q = &q;
    eb.up = NULL;
    if ((st = tenv(&X, n->kids[0], &f, &eb, b)) || (st = env_norm(&X, n, &f)))
        goto done;
    if (arb_is_zero(f.be) && arb_is_zero(f.ga)) {
        arb_set_si(t, -1);
        if (!arb_lt(f.al, t)) {
            st = tnotsup(n, "a tail that decays no faster than 1/y");
            goto done;
        }
        /* int_T^inf y^a dy = T^(a+1) / (-a-1) */
        arb_add_si(t, f.al, 1, X.p);
        arb_pow(w, X.T, t, X.p);
        arb_neg(t, t);
        arb_div(w, w, t, X.p);
    } else {
        /* k = 2 beta T + gamma - max(alpha, 0)/T */
        arb_mul(k, f.be, X.T, X.p);
        arb_mul_2exp_si(k, k, 1);
        arb_add(k, k, f.ga, X.p);
        if (!arb_is_nonpositive(f.al)) {
            arb_nonnegative_part(t, f.al);
            arb_div(t, t, X.T, X.p);
            arb_sub(k, k, t, X.p);
        }
        if (!arb_is_positive(k)) {
            st = tnotsup(n, "a tail not yet decreasing at T");
            goto done;
        }
        w_at_T(&X, &f, w);
        arb_div(w, w, k, X.p);
        {
            /* the integral of w lies in [0, w(T)/k] */
            arf_t hi;
            arf_init(hi);
            arb_get_ubound_arf(hi, w, X.p);
            arb_set_arf(w, hi);
            arf_clear(hi);
            with_zero(w, X.p);
        }
    }
    arb_mul(out, f.c, w, X.p);
    if (!arb_is_finite(out))
        st = tnotsup(n, "a non-finite tail bound");
done:
    arb_clear(X.T);
    env_clear(&y);
    env_clear(&f);
    tp_clear(&q);
    arb_clear(w);
    arb_clear(k);
    arb_clear(t);
    return st;
}
