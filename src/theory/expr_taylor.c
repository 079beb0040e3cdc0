/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* expr_taylor.c: Taylor series of a claim expression in one variable, for
 * the touching inequalities of certify.c (aniso_expr_taylor_exact,
 * aniso_expr_taylor_ball; certify.h).
 *
 * Exact: the coefficients at a rational point c as rationals (FLINT's
 * fmpq_poly series), for expressions made of rational numbers, the
 * variable, + - * /, integer powers and sin, cos, exp, sinc of arguments
 * that vanish at c (their series then has rational coefficients).
 * Complex: the enclosure of the same expression on a complex ball (acb),
 * every operation holomorphic where finite (the quotients and negative
 * powers exclude 0 then), for a Cauchy bound on the remainder of the
 * exact expansion.  Anything else (lets, sums, sqrt, ...) has no series
 * here (ANISO_ENOTSUP) and the inequality goes on to bisection as
 * before.
 */
#include <config.h>

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "expr_arb_impl.h"
#include "expr_poly.h"
#include <acb.h>
#include <flint/fmpq_poly.h>

typedef struct sbind {
    mpfr_srcptr *slot;
    const void *val;     /* fmpq_poly_struct or acb_struct */
    const struct sbind *up;
} sbind;

typedef struct {
    const aniso_expr *e;
    const char *var;
    slong len, prec;
    int ball;
    const fmpq *c;       /* exact: the point */
    acb_srcptr x;        /* complex: the ball */
    slong lost;          /* exact: terms lost to sinc's division by its argument */
    int depth;
} sctx;

static int
snotsup(const node *n, const char *what)
{
    return aniso_error(ANISO_ENOTSUP, "column %zu: %s has no Taylor series here", n->col, what);
}

static int ser(sctx *X, const node *n, void *out, const sbind *sb);

/* exact or ball polynomial helpers */
#define QP(p) ((fmpq_poly_struct *) (p))
#define AP(p) ((acb_struct *) (p))

static void *
snew(sctx *X)
{
    if (X->ball) {
        acb_struct *p = malloc(sizeof *p);
        if (p)
            acb_init(p);
        return p;
    } else {
        fmpq_poly_struct *p = malloc(sizeof *p);
        if (p)
            fmpq_poly_init(p);
        return p;
    }
}

static void
sfree(sctx *X, void *p)
{
    if (!p)
        return;
    if (X->ball)
        acb_clear(AP(p));
    else
        fmpq_poly_clear(QP(p));
    free(p);
}

/* The valuation (index of the first nonzero coefficient; len if none;
 * on balls, of the first coefficient not certainly 0). */
static slong
sval(sctx *X, const void *p)
{
    slong i;
    {
        fmpq_t t;
        fmpq_init(t);
        for (i = 0; i < fmpq_poly_length(QP(p)); i++) {
            fmpq_poly_get_coeff_fmpq(t, QP(p), i);
            if (!fmpq_is_zero(t)) {
                fmpq_clear(t);
                return i;
            }
        }
        fmpq_clear(t);
    }
    return X->len;
}

/* out = a / b: exact series with b(0) != 0; complex values, b away
 * from 0 (else non-finite, and no bound follows). */
static int
sdiv(sctx *X, const node *n, void *out, void *a, void *b)
{
    fmpq_t t;
    int st = ANISO_SUCCESS;
    if (X->ball) {
        acb_div(AP(out), AP(a), AP(b), X->prec);
        return ANISO_SUCCESS;
    }
    fmpq_init(t);
    fmpq_poly_get_coeff_fmpq(t, QP(b), 0);
    if (fmpq_is_zero(t))
        st = snotsup(n, "a quotient by a series vanishing at the point");
    else
        fmpq_poly_div_series(QP(out), QP(a), QP(b), X->len);
    fmpq_clear(t);
    return st;
}

static int
sfunc(sctx *X, const node *n, void *out, const sbind *sb)
{
    void *a;
    int st;
    if (n->nkids != 1)
        return snotsup(n, n->name ? n->name : "a function");
    a = snew(X);
    if (!a)
        return ANISO_ENOMEM;
    if ((st = ser(X, n->kids[0], a, sb))) {
        sfree(X, a);
        return st;
    }
    if (X->ball) {
        switch (n->fid) {
        case F_SIN: acb_sin(AP(out), AP(a), X->prec); break;
        case F_COS: acb_cos(AP(out), AP(a), X->prec); break;
        case F_EXP: acb_exp(AP(out), AP(a), X->prec); break;
        case F_SINC: acb_sinc(AP(out), AP(a), X->prec); break;
        default: st = snotsup(n, n->name ? n->name : "a function");
        }
    } else {
        fmpq_t c0;
        fmpq_init(c0);
        fmpq_poly_get_coeff_fmpq(c0, QP(a), 0);
        if (!fmpq_is_zero(c0))
            st = snotsup(n, "a transcendental function away from 0");
        else
            switch (n->fid) {
            case F_SIN: fmpq_poly_sin_series(QP(out), QP(a), X->len); break;
            case F_COS: fmpq_poly_cos_series(QP(out), QP(a), X->len); break;
            case F_EXP: fmpq_poly_exp_series(QP(out), QP(a), X->len); break;
            case F_SINC: {
                /* sin(u)/u with u = t^v w, w(0) != 0 */
                fmpq_poly_t s;
                slong v = sval(X, a);
                fmpq_poly_init(s);
                /* u is known mod t^len, so sin(u)/u mod t^(len - v) */
                X->lost += v;
                if (v >= X->len) {
                    fmpq_poly_one(QP(out));  /* u = 0 to this order: sinc = 1 + O(t^len) */
                } else {
                    fmpq_poly_sin_series(s, QP(a), X->len + v);
                    fmpq_poly_shift_right(s, s, v);
                    fmpq_poly_shift_right(QP(a), QP(a), v);
                    fmpq_poly_div_series(QP(out), s, QP(a), X->len);
                }
                fmpq_poly_clear(s);
                break;
            }
            default: st = snotsup(n, n->name ? n->name : "a function");
            }
        fmpq_clear(c0);
    }
    sfree(X, a);
    return st;
}

/* A defined function's call: its arguments' series bound to its
 * parameters, then its body. */
static int
scall(sctx *X, const node *n, void *out, const sbind *sb)
{
    int st = ANISO_SUCCESS;
    size_t i;
    size_t m = n->nkids ? n->nkids : 1;
    void **vals = calloc(m, sizeof *vals);
    sbind *bs = calloc(m, sizeof *bs);
    const sbind *top = sb;
    if (!vals || !bs || !n->body) {
        st = vals && bs ? snotsup(n, "a call") : ANISO_ENOMEM;
    } else {
        for (i = 0; i < n->nkids && !st; i++) {
            if (!(vals[i] = snew(X))) {
                st = ANISO_ENOMEM;
                break;
            }
            st = ser(X, n->kids[i], vals[i], sb);
            bs[i].slot = &n->args[i];
            bs[i].val = vals[i];
            bs[i].up = top;
            top = &bs[i];
        }
        if (!st)
            st = ser(X, n->body, out, top);
    }
    if (vals)
        for (i = 0; i < n->nkids; i++)
            sfree(X, vals[i]);
    free(vals);
    free(bs);
    return st;
}

static int
ser(sctx *X, const node *n, void *out, const sbind *sb)
{
    void *a = NULL, *b = NULL;
    int st = ANISO_SUCCESS;
    size_t i;
    if (++X->depth > 200) {
        X->depth--;
        return snotsup(n, "an expression nested this deeply");
    }
    switch (n->type) {
    case N_NUM:
        if (X->ball) {
            arb_t v;
            arb_init(v);
            if (arb_set_str(v, n->name, X->prec))
                st = snotsup(n, "the number");
            else
                acb_set_arb(AP(out), v);
            arb_clear(v);
        } else {
            fmpq_t q;
            fmpq_init(q);
            if (!aniso_expr_num_fmpq(n->name, q))
                st = snotsup(n, "the number");
            else {
                fmpq_poly_zero(QP(out));
                fmpq_poly_set_coeff_fmpq(QP(out), 0, q);
            }
            fmpq_clear(q);
        }
        break;
    case N_PI:
        if (!X->ball)
            st = snotsup(n, "pi (not rational)");
        else {
            arb_t v;
            arb_init(v);
            arb_const_pi(v, X->prec);
            acb_set_arb(AP(out), v);
            arb_clear(v);
        }
        break;
    case N_VAR: {
        const sbind *s;
        for (s = sb; s && s->slot != n->slot; s = s->up)
            ;
        if (s) {
            if (X->ball)
                acb_set(AP(out), (acb_srcptr) s->val);
            else
                fmpq_poly_set(QP(out), (const fmpq_poly_struct *) s->val);
            break;
        }
        for (i = 0; i < X->e->nvars; i++)
            if (n->slot == &X->e->vars[i]->value)
                break;
        if (i == X->e->nvars || strcmp(X->e->vars[i]->name, X->var) != 0) {
            st = snotsup(n, "a variable other than the step's");
            break;
        }
        if (X->ball)
            acb_set(AP(out), X->x);
        else {
            fmpq_poly_zero(QP(out));
            fmpq_poly_set_coeff_fmpq(QP(out), 0, X->c);
            fmpq_poly_set_coeff_si(QP(out), 1, 1);
        }
        break;
    }
    case N_NEG:
        if (!(st = ser(X, n->kids[0], out, sb))) {
            if (X->ball)
                acb_neg(AP(out), AP(out));
            else
                fmpq_poly_neg(QP(out), QP(out));
        }
        break;
    case N_ADD: case N_SUB: case N_MUL: case N_DIV:
        a = snew(X);
        b = snew(X);
        if (!a || !b) {
            st = ANISO_ENOMEM;
            break;
        }
        if ((st = ser(X, n->kids[0], a, sb)) || (st = ser(X, n->kids[1], b, sb)))
            break;
        if (n->type == N_DIV)
            st = sdiv(X, n, out, a, b);
        else if (X->ball) {
            if (n->type == N_ADD)
                acb_add(AP(out), AP(a), AP(b), X->prec);
            else if (n->type == N_SUB)
                acb_sub(AP(out), AP(a), AP(b), X->prec);
            else
                acb_mul(AP(out), AP(a), AP(b), X->prec);
        } else {
            if (n->type == N_ADD)
                fmpq_poly_add(QP(out), QP(a), QP(b));
            else if (n->type == N_SUB)
                fmpq_poly_sub(QP(out), QP(a), QP(b));
            else
                fmpq_poly_mullow(QP(out), QP(a), QP(b), X->len);
        }
        break;
    case N_POW: {
        /* an integer exponent 0..64 written as a number */
        const node *k = n->kids[1];
        long e;
        char *end;
        if (k->type != N_NUM || (e = strtol(k->name, &end, 10), *end) || e < 0 || e > 64) {
            st = snotsup(n, "a power other than a small integer");
            break;
        }
        a = snew(X);
        if (!a) {
            st = ANISO_ENOMEM;
            break;
        }
        if ((st = ser(X, n->kids[0], a, sb)))
            break;
        if (X->ball)
            acb_pow_ui(AP(out), AP(a), (ulong) e, X->prec);
        else
            fmpq_poly_pow_trunc(QP(out), QP(a), (ulong) e, X->len);
        break;
    }
    case N_FUNC:
        st = sfunc(X, n, out, sb);
        break;
    case N_CALL:
        st = scall(X, n, out, sb);
        break;
    default:
        st = snotsup(n, n->name ? n->name : "the expression");
    }
    if (!st && !X->ball)
        fmpq_poly_truncate(QP(out), X->len);
    sfree(X, a);
    sfree(X, b);
    X->depth--;
    return st;
}

int
aniso_expr_taylor_exact(const aniso_expr *e, const char *var, const fmpq_t c, slong len,
                        fmpq_poly_t out, slong *valid)
{
    sctx X;
    int st;
    memset(&X, 0, sizeof X);
    X.e = e;
    X.var = var;
    X.len = len;
    X.c = c;
    st = ser(&X, e->root, out, NULL);
    *valid = len - X.lost;
    return st;
}

int
aniso_expr_taylor_complex(const aniso_expr *e, const char *var, const acb_t z, slong prec,
                          acb_t out)
{
    sctx X;
    memset(&X, 0, sizeof X);
    X.e = e;
    X.var = var;
    X.prec = prec;
    X.ball = 1;
    X.x = z;
    return ser(&X, e->root, out, NULL);
}
