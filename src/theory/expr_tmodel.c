/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* expr_tmodel.c: Taylor models of claim expressions in one real parameter
 * (aniso_expr_tmodel_identity; certify.h), for identities and integrals
 * over a real range, where a ball over a box of width w is about w wide
 * and no bisection can narrow the difference of the sides to 1e-40.
 *
 * Each side is expanded at the box's centre p0 as a truncated series in
 * eps = p - p0 with ball coefficients (Arb's acb_poly series functions:
 * exp, sin/cos, log, sqrt, pow, sinc, gamma, quotients), and the series
 * of the difference D = LHS - RHS is bounded on |eps| <= w by
 *     |D(p0 + eps)| <= sum_{k<=K} |d_k| w^k + |d_{K+1}(B)| w^(K+1),
 * Taylor's theorem with the Lagrange remainder: d_{K+1}(B) is the same
 * series computed with the centre replaced by the whole box ball B, an
 * enclosure of D^(K+1)(xi)/(K+1)! for every xi in B.  When D vanishes
 * identically, the d_k are balls about 0 as narrow as the precision and
 * the remainder falls like (w/rho)^(K+1): a true identity is certified on
 * boxes of moderate width.  Only analytic operations are expanded
 * (log, sqrt and non-integer powers where the real part is positive, so
 * no branch cut is crossed; a quotient whose divisor may vanish gives a
 * non-finite series); min, max, abs, floor, Bessel functions, C functions
 * and the like have no series here (ANISO_ENOTSUP), and the step goes on
 * as before.
 *
 * int(f, x, lo, hi): when f does not read the parameter, the value at p0
 * is the certified enclosure of expr_arb.c (tails to inf included) and a
 * limit that depends on the parameter adds int_{l0}^{l(eps)} f, the
 * series of f(l(eps)) l'(eps) integrated term by term (the fundamental
 * theorem); when f reads it, over finite limits that do not, each
 * coefficient of f's series in eps is integrated by Arb's rigorous
 * integration (acb_calc_integrate), the series evaluated at complex x
 * through the same holomorphic operations.
 */
#include <config.h>

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../core/error.h"
#include "expr_arb_impl.h"
#include <acb_calc.h>
#include <acb_poly.h>

/* A truncated series in eps and whether it depends on the parameter. */
typedef struct {
    acb_poly_t p;
    int dep;
} tser;

typedef struct tbind {
    mpfr_srcptr *slot;
    const tser *val;
    const struct tbind *up;
} tbind;

typedef struct {
    const aniso_expr *e;
    const char *var;        /* the parameter expanded */
    arb_t centre;           /* its centre: a point, or the whole box (box mode) */
    int box;                /* centre is the box: only the top coefficient is used */
    aniso_expr_ball_var look;
    void *data;
    aniso_arb_cache *cache;
    slong len, prec;
    int depth, in_int;
    unsigned tick;
    size_t nodes;           /* nodes evaluated: the work done, for the caller's budget */
} tctx;

static int tev(tctx *X, const node *n, tser *out, const tbind *b);

static int
tnotsup(const node *n, const char *what)
{
    return aniso_error(ANISO_ENOTSUP, "column %zu: %s has no Taylor model here", n->col, what);
}

static void
tinit(tser *s)
{
    acb_poly_init(s->p);
    s->dep = 0;
}

static void
tclear(tser *s)
{
    acb_poly_clear(s->p);
}

static void
tconst_arb(tser *s, const arb_t v)
{
    acb_t c;
    acb_init(c);
    acb_set_arb(c, v);
    acb_poly_set_acb(s->p, c);
    acb_clear(c);
    s->dep = 0;
}

/* Every coefficient of s is replaced by an indeterminate ball (an
 * operation undefined somewhere on the ball: no certificate follows). */
static void
tindet(tctx *X, tser *s)
{
    slong i;
    acb_poly_fit_length(s->p, X->len);
    for (i = 0; i < X->len; i++)
        acb_indeterminate(s->p->coeffs + i);
    _acb_poly_set_length(s->p, X->len);
}

/* The constant coefficient of s (0 when s is the zero series). */
static void
tc0(acb_t c, const tser *s)
{
    acb_poly_get_coeff_acb(c, s->p, 0);
}

/* 1 when the series is a constant exact integer in [lo, hi]. */
static int
tget_long(const tser *s, long lo, long hi, long *out)
{
    acb_t c;
    int ok;
    acb_init(c);
    tc0(c, s);
    ok = !s->dep && acb_poly_length(s->p) <= 1 && arb_is_zero(acb_imagref(c))
         && arb_is_exact(acb_realref(c)) && arb_is_int(acb_realref(c))
         && arf_cmp_si(arb_midref(acb_realref(c)), lo) >= 0
         && arf_cmp_si(arb_midref(acb_realref(c)), hi) <= 0;
    if (ok)
        *out = arf_get_si(arb_midref(acb_realref(c)), ARF_RND_DOWN);
    acb_clear(c);
    return ok;
}

/* 1 when the real part of the constant coefficient is positive (log,
 * sqrt and non-integer powers are holomorphic there, away from the cut). */
static int
tre_positive(const tser *s)
{
    acb_t c;
    int ok;
    acb_init(c);
    tc0(c, s);
    ok = arb_is_positive(acb_realref(c));
    acb_clear(c);
    return ok;
}

static int
tev_func(tctx *X, const node *n, tser *out, const tbind *b)
{
    tser a;
    acb_poly_t t;
    int st;
    if (n->nkids != 1)
        return tnotsup(n, n->name ? n->name : "a function");
    tinit(&a);
    acb_poly_init(t);
    if ((st = tev(X, n->kids[0], &a, b)))
        goto done;
    out->dep = a.dep;
    switch (n->fid) {
    case F_SIN: acb_poly_sin_series(out->p, a.p, X->len, X->prec); break;
    case F_COS: acb_poly_cos_series(out->p, a.p, X->len, X->prec); break;
    case F_EXP: acb_poly_exp_series(out->p, a.p, X->len, X->prec); break;
    case F_SINC: acb_poly_sinc_series(out->p, a.p, X->len, X->prec); break;
    case F_GAMMA: acb_poly_gamma_series(out->p, a.p, X->len, X->prec); break;
    case F_SINH: case F_COSH:
        /* (exp(a) -+ exp(-a))/2 */
        acb_poly_exp_series(out->p, a.p, X->len, X->prec);
        acb_poly_neg(a.p, a.p);
        acb_poly_exp_series(t, a.p, X->len, X->prec);
        if (n->fid == F_SINH)
            acb_poly_sub(out->p, out->p, t, X->prec);
        else
            acb_poly_add(out->p, out->p, t, X->prec);
        acb_poly_scalar_mul_2exp_si(out->p, out->p, -1);
        break;
    case F_LOG: case F_SQRT:
        if (!tre_positive(&a))
            tindet(X, out);
        else if (n->fid == F_LOG)
            acb_poly_log_series(out->p, a.p, X->len, X->prec);
        else
            acb_poly_sqrt_series(out->p, a.p, X->len, X->prec);
        break;
    default:
        st = tnotsup(n, n->name ? n->name : "a function");
    }
done:
    tclear(&a);
    acb_poly_clear(t);
    return st;
}

/* out = a^c: an exact integer exponent for every base, else a constant
 * or series exponent where the base's real part is positive. */
static int
tev_pow(tctx *X, tser *out, tser *a, tser *c)
{
    long k;
    out->dep = a->dep || c->dep;
    if (tget_long(c, -(1L << 30), 1L << 30, &k)) {
        if (k < 0) {
            acb_poly_inv_series(a->p, a->p, X->len, X->prec);
            k = -k;
        }
        acb_poly_pow_ui_trunc_binexp(out->p, a->p, (ulong) k, X->len, X->prec);
        return ANISO_SUCCESS;
    }
    if (!tre_positive(a)) {
        tindet(X, out);
        return ANISO_SUCCESS;
    }
    if (!c->dep && acb_poly_length(c->p) <= 1) {
        acb_t e;
        acb_init(e);
        tc0(e, c);
        acb_poly_pow_acb_series(out->p, a->p, e, X->len, X->prec);
        acb_clear(e);
    } else
        acb_poly_pow_series(out->p, a->p, c->p, X->len, X->prec);
    return ANISO_SUCCESS;
}

static int
tev_sum(tctx *X, const node *n, tser *out, const tbind *b)
{
    tser lo, hi, k, t;
    long a = 0, z = -1, i;
    int st, prod = n->type == N_PROD;
    tbind inner;
    tinit(&lo);
    tinit(&hi);
    tinit(&k);
    tinit(&t);
    if ((st = tev(X, n->kids[2], &lo, b)) || (st = tev(X, n->kids[3], &hi, b)))
        goto done;
    if (!tget_long(&lo, LONG_MIN / 2, LONG_MAX / 2, &a)
        || !tget_long(&hi, LONG_MIN / 2, LONG_MAX / 2, &z)) {
        st = tnotsup(n, "a sum whose bounds are not one integer");
        goto done;
    }
    if (z >= a && (unsigned long) (z - a) >= (unsigned long) ANISO_EXPR_MAX_SUM_TERMS) {
        st = tnotsup(n, "a sum over too many terms");
        goto done;
    }
    acb_poly_set_si(out->p, prod ? 1 : 0);
    out->dep = 0;
    inner.slot = (mpfr_srcptr *) &n->bind;
    inner.val = &k;
    inner.up = b;
    for (i = a; i <= z && !st; i++) {
        acb_poly_set_si(k.p, i);
        if ((st = tev(X, n->kids[0], &t, &inner)))
            break;
        out->dep |= t.dep;
        if (prod)
            acb_poly_mullow(out->p, out->p, t.p, X->len, X->prec);
        else
            acb_poly_add(out->p, out->p, t.p, X->prec);
    }
done:
    tclear(&lo);
    tclear(&hi);
    tclear(&k);
    tclear(&t);
    return st;
}

static int
tev_call(tctx *X, const node *n, tser *out, const tbind *b)
{
    size_t m = n->nkids ? n->nkids : 1, i;
    tser *args = calloc(m, sizeof *args);
    tbind *bs = calloc(m, sizeof *bs);
    int st = ANISO_SUCCESS;
    if (!args || !bs) {
        free(args);
        free(bs);
        return ANISO_ENOMEM;
    }
    for (i = 0; i < m; i++)
        tinit(args + i);
    for (i = 0; i < n->nkids && !st; i++) {
        st = tev(X, n->kids[i], args + i, b);
        bs[i].slot = &n->args[i];
        bs[i].val = args + i;
        bs[i].up = i ? &bs[i - 1] : b;
    }
    if (!st)
        st = n->body ? tev(X, n->body, out, n->nkids ? &bs[n->nkids - 1] : b)
                     : tnotsup(n, "a call");
    for (i = 0; i < m; i++)
        tclear(args + i);
    free(args);
    free(bs);
    return st;
}

/* ---- int() ----------------------------------------------------------- */

/* The variables as the ball evaluator sees them: the parameter at the
 * centre (a point), the others as the caller gives them. */
static int
centre_look(arb_t out, const char *name, slong prec, void *data)
{
    tctx *X = data;
    if (strcmp(name, X->var) == 0) {
        arb_set(out, X->centre);
        return ANISO_SUCCESS;
    }
    return X->look(out, name, prec, X->data);
}

/* The enclosure of the int() node n at the centre by expr_arb.c, the
 * bindings b (constants there: the integrand does not read the
 * parameter, and the limits are taken at eps = 0) as balls. */
static int
tint_at_centre(tctx *X, const node *n, const tbind *b, arb_t out)
{
    const tbind *s;
    size_t nb = 0, i;
    abind *ab;
    arb_ptr vals;
    actx C;
    acb_t c;
    int st = ANISO_SUCCESS;
    for (s = b; s; s = s->up)
        nb++;
    ab = calloc(nb ? nb : 1, sizeof *ab);
    vals = _arb_vec_init((slong) (nb ? nb : 1));
    acb_init(c);
    if (!ab) {
        st = ANISO_ENOMEM;
        goto done;
    }
    for (s = b, i = 0; s; s = s->up, i++) {
        tc0(c, s->val);
        if (!arb_is_zero(acb_imagref(c))) {
            st = tnotsup(n, "int() inside a complex integrand");
            goto done;
        }
        arb_set(vals + i, acb_realref(c));
        ab[i].slot = s->slot;
        ab[i].val = vals + i;
        ab[i].up = i + 1 < nb ? &ab[i + 1] : NULL;
    }
    memset(&C, 0, sizeof C);
    C.e = X->e;
    C.var = centre_look;
    C.data = X;
    C.prec = X->prec;
    C.cache = X->cache;
    st = aniso_arb_eval_node(&C, n, out, nb ? ab : NULL);
    X->nodes += 1000;   /* an integral by expr_arb.c: its work, roughly, in nodes */
done:
    free(ab);
    _arb_vec_clear(vals, (slong) (nb ? nb : 1));
    acb_clear(c);
    return st;
}

typedef struct {
    tctx *X;
    const node *n;
    const tbind *b;
    slong k;
    int err;
} tintegrand;

/* Coefficient k of the integrand's series in eps at the complex point x
 * (holomorphic in x wherever finite: the operations above). */
static int
tint_coeff(acb_ptr out, const acb_t x, void *param, slong order, slong prec)
{
    tintegrand *I = param;
    tser xv, f;
    tbind xb;
    int st;
    (void) order;
    (void) prec;
    tinit(&xv);
    tinit(&f);
    acb_poly_set_acb(xv.p, x);
    xb.slot = (mpfr_srcptr *) &I->n->bind;
    xb.val = &xv;
    xb.up = I->b;
    st = tev(I->X, I->n->kids[0], &f, &xb);
    if (st) {
        I->err = st;
        acb_indeterminate(out);
    } else
        acb_poly_get_coeff_acb(out, f.p, I->k);
    tclear(&xv);
    tclear(&f);
    return 0;
}

/* int over [lo, hi] (constants) of an integrand that reads the parameter:
 * each coefficient integrated by acb_calc_integrate. */
static int
tint_coeffs(tctx *X, const node *n, const tbind *b, const tser *lo, const tser *hi, tser *out)
{
    acb_t a, z, v;
    mag_t tol;
    tintegrand I;
    acb_calc_integrate_opt_t opt;
    slong k;
    int st = ANISO_SUCCESS;
    if (X->in_int)
        return tnotsup(n, "int() inside an integrand");
    acb_init(a);
    acb_init(z);
    acb_init(v);
    mag_init(tol);
    tc0(a, lo);
    tc0(z, hi);
    mag_one(tol);
    mag_mul_2exp_si(tol, tol, -X->prec);
    acb_calc_integrate_opt_init(opt);
    I.X = X;
    I.n = n;
    I.b = b;
    I.err = 0;
    acb_poly_zero(out->p);
    out->dep = 1;
    X->in_int = 1;
    for (k = 0; k < X->len && !st; k++) {
        I.k = k;
        acb_calc_integrate(v, tint_coeff, &I, a, z, X->prec, tol, opt, X->prec);
        if (I.err)
            st = I.err;
        else
            acb_poly_set_coeff_acb(out->p, k, v);
    }
    X->in_int = 0;
    acb_clear(a);
    acb_clear(z);
    acb_clear(v);
    mag_clear(tol);
    return st;
}

/* int_{l0}^{l(eps)} f of an integrand that does not read the parameter:
 * the series of f(l(eps)) l'(eps), integrated term by term. */
static int
tint_limit(tctx *X, const node *n, const tbind *b, const tser *l, tser *out)
{
    tser f;
    tbind xb;
    acb_poly_t d;
    int st;
    tinit(&f);
    acb_poly_init(d);
    xb.slot = (mpfr_srcptr *) &n->bind;
    xb.val = l;
    xb.up = b;
    st = tev(X, n->kids[0], &f, &xb);
    if (!st) {
        acb_poly_derivative(d, l->p, X->prec);
        acb_poly_mullow(f.p, f.p, d, X->len - 1, X->prec);
        acb_poly_integral(out->p, f.p, X->prec);
        acb_poly_truncate(out->p, X->len);
        out->dep = 1;
    }
    tclear(&f);
    acb_poly_clear(d);
    return st;
}

static int
is_inf(const node *n)
{
    return n->type == N_INF || (n->type == N_NEG && n->kids[0]->type == N_INF);
}

static int
tev_int(tctx *X, const node *n, tser *out, const tbind *b)
{
    tser lo, hi, f, xv, g;
    tbind xb;
    int st = ANISO_SUCCESS, loinf = is_inf(n->kids[2]), hiinf = is_inf(n->kids[3]);
    tinit(&lo);
    tinit(&hi);
    tinit(&f);
    tinit(&xv);
    tinit(&g);
    if ((!loinf && (st = tev(X, n->kids[2], &lo, b)))
        || (!hiinf && (st = tev(X, n->kids[3], &hi, b))))
        goto done;
    /* does the integrand read the parameter?  (a structural flag: the
     * value at x = 1 is not used) */
    acb_poly_one(xv.p);
    xb.slot = (mpfr_srcptr *) &n->bind;
    xb.val = &xv;
    xb.up = b;
    X->in_int++;
    st = tev(X, n->kids[0], &f, &xb);
    X->in_int--;
    if (st)
        goto done;
    if (f.dep) {
        if (lo.dep || hi.dep || loinf || hiinf) {
            /* to inf: the coefficients' tails would need majorants of
             * their own, and integrating every coefficient over a long
             * range costs too much (polar-inner: seconds per box) */
            st = tnotsup(n, "int() with moving limits, or to inf, of an integrand that "
                            "reads the parameter");
            goto done;
        }
        st = tint_coeffs(X, n, b, &lo, &hi, out);
        goto done;
    }
    /* the value at the centre; in box mode with a moving limit it is not
     * known on the whole box (indeterminate: only the top coefficient is
     * used, and the other operations spread the indeterminacy) */
    if (X->box && (lo.dep || hi.dep)) {
        acb_poly_zero(out->p);
        acb_poly_fit_length(out->p, 1);
        acb_indeterminate(out->p->coeffs);
        _acb_poly_set_length(out->p, 1);
    } else {
        arb_t v;
        arb_init(v);
        st = tint_at_centre(X, n, b, v);
        if (!st)
            tconst_arb(out, v);
        arb_clear(v);
        if (st)
            goto done;
    }
    out->dep = 0;
    if (hi.dep) {
        if ((st = tint_limit(X, n, b, &hi, &g)))
            goto done;
        acb_poly_add(out->p, out->p, g.p, X->prec);
        out->dep = 1;
    }
    if (lo.dep) {
        if ((st = tint_limit(X, n, b, &lo, &g)))
            goto done;
        acb_poly_sub(out->p, out->p, g.p, X->prec);
        out->dep = 1;
    }
done:
    tclear(&lo);
    tclear(&hi);
    tclear(&f);
    tclear(&xv);
    tclear(&g);
    return st;
}

/* ---- The tree -------------------------------------------------------- */

static int
tev_leaf(tctx *X, const node *n, tser *out, const tbind *b)
{
    const tbind *s;
    size_t i;
    arb_t v;
    int st = ANISO_SUCCESS;
    if (n->type == N_VAR) {
        for (s = b; s; s = s->up)
            if (s->slot == n->slot) {
                acb_poly_set(out->p, s->val->p);
                out->dep = s->val->dep;
                return ANISO_SUCCESS;
            }
        for (i = 0; i < X->e->nvars; i++)
            if (n->slot == &X->e->vars[i]->value)
                break;
        if (i == X->e->nvars)
            return tnotsup(n, "the variable");
        if (strcmp(X->e->vars[i]->name, X->var) == 0) {
            /* centre + eps */
            acb_t c;
            acb_init(c);
            acb_set_arb(c, X->centre);
            acb_poly_set_acb(out->p, c);
            acb_poly_set_coeff_si(out->p, 1, 1);
            out->dep = 1;
            acb_clear(c);
            return ANISO_SUCCESS;
        }
    }
    arb_init(v);
    if (n->type == N_PI)
        arb_const_pi(v, X->prec);
    else if (n->type == N_NUM) {
        size_t len = strspn(n->name, "0123456789");
        if (len > 0 && len < 18 && n->name[len] == '\0')
            arb_set_si(v, strtol(n->name, NULL, 10));
        else if (arb_set_str(v, n->name, X->prec))
            st = tnotsup(n, "the number");
    } else
        st = X->look(v, X->e->vars[i]->name, X->prec, X->data);
    if (!st)
        tconst_arb(out, v);
    arb_clear(v);
    return st;
}

static int
tev(tctx *X, const node *n, tser *out, const tbind *b)
{
    tser a, c;
    int st = ANISO_SUCCESS;
    X->nodes++;
    if (X->e->deadline > 0 && ++X->tick >= 1024) {
        X->tick = 0;
        if ((double) clock() / CLOCKS_PER_SEC > X->e->deadline)
            return aniso_error(ANISO_ENOCONV, "the time limit ran out");
    }
    if (++X->depth > 400) {
        X->depth--;
        return tnotsup(n, "an expression nested this deeply");
    }
    tinit(&a);
    tinit(&c);
    switch (n->type) {
    case N_NUM: case N_PI: case N_VAR:
        st = tev_leaf(X, n, out, b);
        break;
    case N_NEG:
        if (!(st = tev(X, n->kids[0], out, b)))
            acb_poly_neg(out->p, out->p);
        break;
    case N_ADD: case N_SUB: case N_MUL: case N_DIV: case N_POW:
        if ((st = tev(X, n->kids[0], &a, b)) || (st = tev(X, n->kids[1], &c, b)))
            break;
        out->dep = a.dep || c.dep;
        switch (n->type) {
        case N_ADD: acb_poly_add(out->p, a.p, c.p, X->prec); break;
        case N_SUB: acb_poly_sub(out->p, a.p, c.p, X->prec); break;
        case N_MUL: acb_poly_mullow(out->p, a.p, c.p, X->len, X->prec); break;
        case N_DIV:
            if (acb_poly_length(c.p) == 0)
                tindet(X, out);
            else
                acb_poly_div_series(out->p, a.p, c.p, X->len, X->prec);
            break;
        default: st = tev_pow(X, out, &a, &c);
        }
        break;
    case N_FUNC:
        st = tev_func(X, n, out, b);
        break;
    case N_SUM: case N_PROD:
        st = tev_sum(X, n, out, b);
        break;
    case N_CALL:
        st = tev_call(X, n, out, b);
        break;
    case N_INT:
        st = tev_int(X, n, out, b);
        break;
    default:
        st = tnotsup(n, n->name ? n->name : "the expression");
    }
    if (!st)
        acb_poly_truncate(out->p, X->len);
    tclear(&a);
    tclear(&c);
    X->depth--;
    return st;
}

/* ---- The certificate ------------------------------------------------- */

/* The series of e at centre c (a point, or the box in box mode) with len
 * coefficients. */
static int
tseries(const aniso_expr *e, const char *var, const arb_t c, int box, slong len, slong prec,
        aniso_expr_ball_var look, void *data, aniso_arb_cache *cache, acb_poly_t out,
        size_t *work)
{
    tctx X;
    tser s;
    int st;
    memset(&X, 0, sizeof X);
    X.e = e;
    X.var = var;
    arb_init(X.centre);
    arb_set(X.centre, c);
    X.box = box;
    X.look = look;
    X.data = data;
    X.cache = cache;
    X.len = len;
    X.prec = prec;
    tinit(&s);
    st = tev(&X, e->root, &s, NULL);
    if (!st)
        acb_poly_set(out, s.p);
    *work += X.nodes;
    tclear(&s);
    arb_clear(X.centre);
    return st;
}

/* sum_{k0 <= k < n} |c_k| w^k, as a ball whose upper end bounds it. */
static void
abs_sum(arb_t out, const acb_poly_t p, slong k0, slong n, const arb_t w, slong prec)
{
    acb_t c;
    arb_t t, u;
    slong k;
    acb_init(c);
    arb_init(t);
    arb_init(u);
    arb_zero(out);
    for (k = k0; k < n; k++) {
        acb_poly_get_coeff_acb(c, p, k);
        acb_abs(t, c, prec);
        arb_pow_ui(u, w, (ulong) k, prec);
        arb_addmul(out, t, u, prec);
    }
    acb_clear(c);
    arb_clear(t);
    arb_clear(u);
}

typedef struct {
    const char *var;
    arb_srcptr box;
    aniso_expr_ball_var look;
    void *data;
} boxlook;

/* The variables with the parameter as the whole box. */
static int
box_look(arb_t out, const char *name, slong prec, void *data)
{
    boxlook *B = data;
    if (strcmp(name, B->var) == 0) {
        arb_set(out, B->box);
        return ANISO_SUCCESS;
    }
    return B->look(out, name, prec, B->data);
}

/* A lower bound of |e| on the box from its plain ball enclosure there
 * (tight for a monotone side, exp(-a^2)/2), else -1. */
static void
abs_lower_ball(arb_t out, const aniso_expr *e, boxlook *B, slong prec, aniso_arb_cache *cache)
{
    arb_t v;
    arb_init(v);
    if (aniso_expr_enclose_cached(e, v, prec, box_look, B, cache) == ANISO_SUCCESS
        && arb_is_finite(v)) {
        arb_abs(v, v);
        arb_get_lbound_arf(arb_midref(out), v, prec);
        mag_zero(arb_radref(out));
    } else
        arb_set_si(out, -1);
    arb_clear(v);
}

/* A lower bound of |f| on the box from its model: |f_0| - the rest. */
static void
abs_lower(arb_t out, const acb_poly_t f, const acb_poly_t fb, slong K, const arb_t w, slong prec)
{
    arb_t rest, top;
    acb_t c;
    arb_init(rest);
    arb_init(top);
    acb_init(c);
    abs_sum(rest, f, 1, K + 1, w, prec);
    acb_poly_get_coeff_acb(c, fb, K + 1);
    acb_abs(top, c, prec);
    arb_pow_ui(out, w, (ulong) (K + 1), prec);
    arb_addmul(rest, top, out, prec);
    acb_poly_get_coeff_acb(c, f, 0);
    acb_abs(out, c, prec);
    arb_sub(out, out, rest, prec);
    arb_clear(rest);
    arb_clear(top);
    acb_clear(c);
}

int
aniso_expr_tmodel_identity(const aniso_expr *l, const aniso_expr *r, const char *var,
                           const arf_t lo, const arf_t hi, slong K, slong prec,
                           aniso_expr_ball_var look, void *data, aniso_arb_cache *cache,
                           double tol, int rel, int *ok, double *err, size_t *work)
{
    acb_poly_t L, R, Lb, Rb, D;
    arb_t c, bx, w, B, t, S, u;
    acb_t top;
    slong k;
    int st;
    *ok = 0;
    acb_poly_init(L);
    acb_poly_init(R);
    acb_poly_init(Lb);
    acb_poly_init(Rb);
    acb_poly_init(D);
    arb_init(c);
    arb_init(bx);
    arb_init(w);
    arb_init(B);
    arb_init(t);
    arb_init(S);
    arb_init(u);
    acb_init(top);
    /* the centre (exact), the half-width w, the box ball [c - w, c + w] */
    arf_add(arb_midref(c), lo, hi, ARF_PREC_EXACT, ARF_RND_DOWN);
    arf_mul_2exp_si(arb_midref(c), arb_midref(c), -1);
    arf_sub(arb_midref(w), hi, lo, ARF_PREC_EXACT, ARF_RND_DOWN);
    arf_mul_2exp_si(arb_midref(w), arb_midref(w), -1);
    arb_set(bx, c);
    arf_get_mag(arb_radref(bx), arb_midref(w));
    if ((st = tseries(l, var, c, 0, K + 1, prec, look, data, cache, L, work))
        || (st = tseries(r, var, c, 0, K + 1, prec, look, data, cache, R, work))
        || (st = tseries(l, var, bx, 1, K + 2, prec, look, data, cache, Lb, work))
        || (st = tseries(r, var, bx, 1, K + 2, prec, look, data, cache, Rb, work)))
        goto done;
    for (k = 0; k <= K + 1; k++) {
        acb_poly_get_coeff_acb(top, k <= K ? L : Lb, k);
        if (!acb_is_finite(top))
            goto done;
        acb_poly_get_coeff_acb(top, k <= K ? R : Rb, k);
        if (!acb_is_finite(top))
            goto done;
    }
    /* |D| <= sum_{k<=K} |d_k| w^k + |d_{K+1}(box)| w^(K+1) */
    acb_poly_sub(D, L, R, prec);
    abs_sum(B, D, 0, K + 1, w, prec);
    acb_poly_sub(D, Lb, Rb, prec);
    acb_poly_get_coeff_acb(top, D, K + 1);
    acb_abs(t, top, prec);
    arb_pow_ui(u, w, (ulong) (K + 1), prec);
    arb_addmul(B, t, u, prec);
    arb_set_d(t, tol);
    if (rel) {
        boxlook BL = { var, bx, look, data };
        abs_lower(S, L, Lb, K, w, prec);
        abs_lower(u, R, Rb, K, w, prec);
        arb_max(S, S, u, prec);
        abs_lower_ball(u, l, &BL, prec, cache);
        arb_max(S, S, u, prec);
        abs_lower_ball(u, r, &BL, prec, cache);
        arb_max(S, S, u, prec);
        arb_mul(t, t, S, prec);
    }
    if (arb_le(B, t) && (!rel || arb_is_positive(S))) {
        arf_t hb, lb;
        arf_init(hb);
        arf_init(lb);
        arb_get_ubound_arf(hb, B, 53);
        *err = arf_get_d(hb, ARF_RND_UP);
        if (rel) {
            arb_get_lbound_arf(lb, S, 53);
            *err /= arf_get_d(lb, ARF_RND_DOWN);
        }
        arf_clear(hb);
        arf_clear(lb);
        *ok = 1;
    }
done:
    acb_poly_clear(L);
    acb_poly_clear(R);
    acb_poly_clear(Lb);
    acb_poly_clear(Rb);
    acb_poly_clear(D);
    arb_clear(c);
    arb_clear(bx);
    arb_clear(w);
    arb_clear(B);
    arb_clear(t);
    arb_clear(S);
    arb_clear(u);
    acb_clear(top);
    return st;
}
