/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* expr_mono.c: identities of monomials shown by exact exponent arithmetic
 * (aniso_expr_monomial_identity, certify.h); moved out of expr_arb.c,
 * which encloses and integrates. */
#include <config.h>

#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "expr_arb_impl.h"

/* ---- Monomial normal form ------------------------------------------------- */

/* c * prod x_i^(e_i): a constant ball and rational exponents of the
 * step's parameters (valid for x_i > 0, which the caller checks). */
#define MONO_MAX 8
typedef struct {
    arb_t c;
    int nv;
    long key[MONO_MAX];   /* the parameter (is_param - 1) */
    fmpq_t ex[MONO_MAX];
} mono;

typedef struct mbind {
    mpfr_srcptr *slot;
    const mono *val;
    const struct mbind *up;
} mbind;

typedef struct {
    actx *C;
    int (*is_param)(const char *name, void *data);
} mctx;

static void
mono_init(mono *m)
{
    int i;
    arb_init(m->c);
    arb_one(m->c);
    m->nv = 0;
    for (i = 0; i < MONO_MAX; i++)
        fmpq_init(m->ex[i]);
}

static void
mono_clear(mono *m)
{
    int i;
    arb_clear(m->c);
    for (i = 0; i < MONO_MAX; i++)
        fmpq_clear(m->ex[i]);
}

static void
mono_set(mono *d, const mono *s)
{
    int i;
    arb_set(d->c, s->c);
    d->nv = s->nv;
    for (i = 0; i < s->nv; i++) {
        d->key[i] = s->key[i];
        fmpq_set(d->ex[i], s->ex[i]);
    }
}

/* d *= s^k (k = +1 or -1): exponents added; -1 on full table. */
static int
mono_mul(mono *d, const mono *s, int k, slong p)
{
    int i, j;
    if (k > 0)
        arb_mul(d->c, d->c, s->c, p);
    else
        arb_div(d->c, d->c, s->c, p);
    for (i = 0; i < s->nv; i++) {
        for (j = 0; j < d->nv; j++)
            if (d->key[j] == s->key[i])
                break;
        if (j == d->nv) {
            if (d->nv == MONO_MAX)
                return -1;
            d->key[d->nv] = s->key[i];
            fmpq_zero(d->ex[d->nv++]);
        }
        if (k > 0)
            fmpq_add(d->ex[j], d->ex[j], s->ex[i]);
        else
            fmpq_sub(d->ex[j], d->ex[j], s->ex[i]);
    }
    /* drop zero exponents (x^0 = 1 for x > 0) */
    for (i = j = 0; i < d->nv; i++)
        if (!fmpq_is_zero(d->ex[i])) {
            d->key[j] = d->key[i];
            fmpq_set(d->ex[j++], d->ex[i]);
        }
    d->nv = j;
    return 0;
}

/* 1 when a and b have the same exponents. */
static int
mono_same(const mono *a, const mono *b)
{
    int i, j;
    if (a->nv != b->nv)
        return 0;
    for (i = 0; i < a->nv; i++) {
        for (j = 0; j < b->nv; j++)
            if (b->key[j] == a->key[i])
                break;
        if (j == b->nv || !fmpq_equal(a->ex[i], b->ex[j]))
            return 0;
    }
    return 1;
}

/* The exact rational an exact ball holds, when its denominator is a
 * power of two below 2^30. */
static int
ball_rational(const arb_t x, fmpq_t q)
{
    fmpz_t m, e;
    int ok = 0;
    if (!arb_is_exact(x) || !arb_is_finite(x))
        return 0;
    fmpz_init(m);
    fmpz_init(e);
    arf_get_fmpz_2exp(m, e, arb_midref(x));
    if (fmpz_cmp_si(e, -30) >= 0 && fmpz_cmp_si(e, 30) <= 0 && fmpz_bits(m) < 40) {
        slong k = fmpz_get_si(e);
        fmpz_t one;
        fmpz_init(one);
        fmpz_one(one);
        if (k >= 0) {
            fmpz_mul_2exp(m, m, (ulong) k);
            fmpq_set_fmpz_frac(q, m, one);
        } else {
            fmpz_mul_2exp(one, one, (ulong) -k);
            fmpq_set_fmpz_frac(q, m, one);
        }
        fmpz_clear(one);
        ok = 1;
    }
    fmpz_clear(m);
    fmpz_clear(e);
    return ok;
}

static int mev(mctx *M, const node *n, mono *out, const mbind *mb);

/* out = a^q for a monomial a and a rational q: the constant by Arb (a
 * positive constant unless q is an integer). */
static int
mono_pow(mono *out, const mono *a, const fmpq_t q, slong p)
{
    int i;
    mono_set(out, a);
    if (fmpz_is_one(fmpq_denref(q)) && fmpz_bits(fmpq_numref(q)) < 30)
        arb_pow_fmpz(out->c, a->c, fmpq_numref(q), p);
    else if (arb_is_positive(a->c))
        arb_pow_fmpq(out->c, a->c, q, p);
    else
        return -1;
    for (i = 0; i < out->nv; i++)
        fmpq_mul(out->ex[i], out->ex[i], q);
    return 0;
}

/* A subtree with no parameter: its ball (bindings must all be constant). */
static int
mev_const(mctx *M, const node *n, mono *out, const mbind *mb)
{
    abind *ab = NULL, *prev = NULL;
    size_t k = 0, cnt = 0;
    const mbind *s;
    int st;
    for (s = mb; s; s = s->up)
        cnt++;
    if (cnt && !(ab = calloc(cnt, sizeof *ab)))
        return ANISO_ENOMEM;
    for (s = mb; s; s = s->up) {
        if (s->val->nv) {
            free(ab);
            return ANISO_ENOTSUP;
        }
        ab[k].slot = s->slot;
        ab[k].val = s->val->c;
        ab[k].up = NULL;
        if (prev)
            prev->up = &ab[k];
        prev = &ab[k++];
    }
    out->nv = 0;
    st = aniso_arb_eval_node(M->C, n, out->c, cnt ? ab : NULL);
    free(ab);
    return st;
}

static int
uses_param(mctx *M, const node *n, const mbind *mb, int depth)
{
    size_t i;
    if (depth > 400)
        return 1;
    if (n->type == N_VAR) {
        const mbind *s;
        for (s = mb; s; s = s->up)
            if (s->slot == n->slot)
                return s->val->nv > 0;
        for (i = 0; i < M->C->e->nvars; i++)
            if (n->slot == &M->C->e->vars[i]->value)
                return M->is_param(M->C->e->vars[i]->name, M->C->data) > 0;
        return 0;
    }
    if (n->type == N_CALL)
        return 1;   /* decided by mev through the body */
    for (i = 0; i < n->nkids; i++)
        if (uses_param(M, n->kids[i], mb, depth + 1))
            return 1;
    return 0;
}

static int
mev(mctx *M, const node *n, mono *out, const mbind *mb)
{
    slong p = M->C->prec;
    mono a, c;
    int st = ANISO_SUCCESS;
    size_t i;
    if (n->type != N_CALL && !uses_param(M, n, mb, 0))
        return mev_const(M, n, out, mb);
    switch (n->type) {
    case N_VAR: {
        const mbind *s;
        for (s = mb; s; s = s->up)
            if (s->slot == n->slot) {
                mono_set(out, s->val);
                return ANISO_SUCCESS;
            }
        for (i = 0; i < M->C->e->nvars; i++)
            if (n->slot == &M->C->e->vars[i]->value)
                break;
        if (i == M->C->e->nvars)
            return ANISO_ENOTSUP;
        arb_one(out->c);
        out->nv = 1;
        out->key[0] = M->is_param(M->C->e->vars[i]->name, M->C->data) - 1;
        fmpq_one(out->ex[0]);
        return ANISO_SUCCESS;
    }
    case N_NEG:
        if ((st = mev(M, n->kids[0], out, mb)))
            return st;
        arb_neg(out->c, out->c);
        return ANISO_SUCCESS;
    case N_MUL: case N_DIV: case N_ADD: case N_SUB: case N_POW: case N_FUNC: {
        int ok = 1;
        if (n->type == N_FUNC && (n->fid != F_SQRT || n->nkids != 1))
            return ANISO_ENOTSUP;
        mono_init(&a);
        mono_init(&c);
        if ((st = mev(M, n->kids[0], &a, mb))
            || (n->type != N_FUNC && (st = mev(M, n->kids[1], &c, mb)))) {
            mono_clear(&a);
            mono_clear(&c);
            return st;
        }
        if (n->type == N_MUL || n->type == N_DIV) {
            mono_set(out, &a);
            ok = !mono_mul(out, &c, n->type == N_MUL ? 1 : -1, p);
        } else if (n->type == N_ADD || n->type == N_SUB) {
            /* like terms only */
            ok = mono_same(&a, &c);
            if (ok) {
                mono_set(out, &a);
                if (n->type == N_ADD)
                    arb_add(out->c, a.c, c.c, p);
                else
                    arb_sub(out->c, a.c, c.c, p);
            }
        } else {
            fmpq_t q;
            fmpq_init(q);
            if (n->type == N_FUNC)
                fmpq_set_si(q, 1, 2);
            else
                ok = c.nv == 0 && ball_rational(c.c, q);
            if (ok)
                ok = !mono_pow(out, &a, q, p);
            fmpq_clear(q);
        }
        mono_clear(&a);
        mono_clear(&c);
        return ok ? ANISO_SUCCESS : ANISO_ENOTSUP;
    }
    case N_CALL: {
        mono *args = calloc(n->nkids ? n->nkids : 1, sizeof *args);
        mbind *bs = calloc(n->nkids ? n->nkids : 1, sizeof *bs);
        if (!args || !bs) {
            free(args);
            free(bs);
            return ANISO_ENOMEM;
        }
        for (i = 0; i < n->nkids; i++)
            mono_init(&args[i]);
        for (i = 0; i < n->nkids && !st; i++) {
            st = mev(M, n->kids[i], &args[i], mb);
            bs[i].slot = &n->args[i];
            bs[i].val = &args[i];
            bs[i].up = i ? &bs[i - 1] : NULL;
        }
        /* the body sees only its parameters and the free variables */
        if (!st)
            st = mev(M, n->body, out, n->nkids ? &bs[n->nkids - 1] : NULL);
        for (i = 0; i < n->nkids; i++)
            mono_clear(&args[i]);
        free(args);
        free(bs);
        return st;
    }
    default:
        return ANISO_ENOTSUP;
    }
}

int
aniso_expr_monomial_identity(const aniso_expr *l, const aniso_expr *r, slong prec,
                             aniso_expr_ball_var var, int (*is_param)(const char *, void *),
                             void *data, double tol, double *relerr)
{
    actx C;
    mctx M;
    mono a, b;
    int st, res = 0;
    memset(&C, 0, sizeof C);
    C.var = var;
    C.data = data;
    C.prec = prec;
    M.C = &C;
    M.is_param = is_param;
    mono_init(&a);
    mono_init(&b);
    C.e = l;
    st = mev(&M, l->root, &a, NULL);
    C.e = r;
    if (!st)
        st = mev(&M, r->root, &b, NULL);
    if (!st && a.nv > 0 && mono_same(&a, &b) && arb_is_finite(a.c) && arb_is_finite(b.c)) {
        /* |ca - cb| <= tol max(|ca|, |cb|): the same relative error at
         * every point, the power of the parameters being common */
        arb_t d, s, t;
        arb_init(d);
        arb_init(s);
        arb_init(t);
        arb_sub(d, a.c, b.c, prec);
        arb_abs(d, d);
        arb_abs(s, a.c);
        arb_abs(t, b.c);
        arb_max(s, s, t, prec);
        arb_set_d(t, tol);
        arb_mul(t, t, s, prec);
        if (arb_is_positive(s) && arb_le(d, t)) {
            arf_t hi, lo;
            arf_init(hi);
            arf_init(lo);
            arb_get_ubound_arf(hi, d, 53);
            arb_get_lbound_arf(lo, s, 53);
            *relerr = arf_get_d(hi, ARF_RND_UP) / arf_get_d(lo, ARF_RND_DOWN);
            arf_clear(hi);
            arf_clear(lo);
            res = 1;
        }
        arb_clear(d);
        arb_clear(s);
        arb_clear(t);
    }
    mono_clear(&a);
    mono_clear(&b);
    return res;
}

