/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* expr_poly.c: exact polynomial certificates for inequalities whose sides
 * are polynomials in the parameters and max / min of parameters (see
 * expr_poly.h).
 *
 * Why: C1 p + C2 q <= 2 max(C1, C2) max(p, q) holds with equality along
 * C1 = C2, p = q, and with RHS - LHS = 0 on whole faces of the box for
 * the tight forms, so no ball enclosure of a box across those sets can
 * decide it, and bisection never ends.  Split into the orderings of the
 * arguments of each max, with the larger written as the smaller plus a
 * slack s >= 0, the difference becomes a polynomial in nonnegative
 * variables; when its exact expansion has no negative coefficient it is
 * >= 0 everywhere, which is a proof.  Nothing else is concluded: a
 * negative coefficient (1.9 max(C1, C2) max(p, q)), a parameter whose box
 * reaches below its lower end's sign, pi, a transcendental function, a
 * quotient by a non-constant: ANISO_ENOTSUP, and the step is left to the
 * enclosures.
 */
#include <config.h>

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include <flint/fmpq_mpoly.h>
#include <fmpz_extras.h>   /* Arb: fmpz_ui_pow_ui */

#include "../core/error.h"
#include "expr_impl.h"
#include "expr_poly.h"

#define POLY_MAX_TERMS 20000   /* an expansion larger than this is not tried */
#define POLY_MAX_CASES 720
#define POLY_MAX_GROUP 6       /* parameters linked by max / min: 6! orderings */

int
aniso_expr_num_fmpq(const char *s, fmpq_t q)
{
    fmpz_t m, t;
    long frac = 0, ex = 0;
    int seen = 0, dot = 0;
    fmpz_init(m);
    fmpz_init(t);
    for (; *s; s++) {
        if (isdigit((unsigned char) *s)) {
            fmpz_mul_ui(m, m, 10);
            fmpz_add_ui(m, m, (ulong) (*s - '0'));
            frac += dot;
            seen = 1;
        } else if (*s == '.' && !dot)
            dot = 1;
        else
            break;
    }
    if (*s == 'e' || *s == 'E') {
        char *end;
        ex = strtol(s + 1, &end, 10);
        s = end;
    }
    if (!seen || *s || ex > 4000 || ex < -4000) {
        fmpz_clear(m);
        fmpz_clear(t);
        return 0;
    }
    ex -= frac;
    fmpz_ui_pow_ui(t, 10, (ulong) (ex < 0 ? -ex : ex));
    if (ex >= 0) {
        fmpz_mul(m, m, t);
        fmpz_one(t);
    }
    fmpq_set_fmpz_frac(q, m, t);
    fmpz_clear(m);
    fmpz_clear(t);
    return 1;
}

typedef struct pbind {
    mpfr_srcptr *slot;
    const fmpq_mpoly_struct *val;
    const struct pbind *up;
} pbind;

typedef struct {
    size_t np;
    const char *const *names;
    aniso_poly_let let;
    void *data;
    fmpq_mpoly_ctx_t ctx;
    fmpq_mpoly_struct *sub;   /* parameter k stands for sub[k] */
    int ident;                /* evaluating a max / min argument: parameters as themselves */
    int collect;              /* first pass: link the arguments of each max / min */
    size_t *parent;           /* union-find over the parameters */
    int *inmax;               /* parameter k is an argument of some max / min */
    const size_t *rank;       /* this case: the position of k in its group's ordering */
    int inlet;                /* inside a let: its names are lets only (it has no parameters) */
    int depth;
} pctx;

static int
pnotsup(const node *n, const char *what)
{
    return aniso_error(ANISO_ENOTSUP, "column %zu: %s is not a polynomial of the parameters",
                       n->col, what);
}

static size_t
uf_find(size_t *p, size_t k)
{
    while (p[k] != k)
        k = p[k] = p[p[k]];
    return k;
}

static int pev(pctx *X, const aniso_expr *e, const node *n, fmpq_mpoly_t out, const pbind *pb);

/* A variable: a call's argument, a parameter, or a let (its expression). */
static int
pvar(pctx *X, const aniso_expr *e, const node *n, fmpq_mpoly_t out, const pbind *pb)
{
    const pbind *s;
    const aniso_expr *le;
    size_t i, k;
    int st;
    for (s = pb; s && s->slot != n->slot; s = s->up)
        ;
    if (s) {
        /* a call's argument is bound to its value in the slacks, which
         * may look like a parameter (x - 1 at lo = 1 is y): inside max /
         * min only parameters themselves are taken */
        if (X->ident)
            return pnotsup(n, "a defined function's argument inside max or min");
        fmpq_mpoly_set(out, s->val, X->ctx);
        return ANISO_SUCCESS;
    }
    for (i = 0; i < e->nvars; i++)
        if (n->slot == &e->vars[i]->value)
            break;
    if (i == e->nvars)
        return pnotsup(n, "a variable");
    for (k = 0; k < X->np && !X->inlet; k++)
        if (strcmp(e->vars[i]->name, X->names[k]) == 0) {
            if (X->ident)
                fmpq_mpoly_gen(out, (slong) k, X->ctx);
            else
                fmpq_mpoly_set(out, X->sub + k, X->ctx);
            return ANISO_SUCCESS;
        }
    if (!X->let || !(le = X->let(e->vars[i]->name, X->data)) || !le->root)
        return pnotsup(n, e->vars[i]->name);
    X->inlet++;
    st = pev(X, le, le->root, out, NULL);
    X->inlet--;
    return st;
}

/* max / min of parameters: the argument ranked last / first in this
 * case's ordering of their group (first pass: link them, any value). */
static int
pmaxmin(pctx *X, const aniso_expr *e, const node *n, fmpq_mpoly_t out, const pbind *pb)
{
    fmpq_mpoly_t a;
    size_t i, k, best = 0, first = 0;
    int st = ANISO_SUCCESS, saved = X->ident;
    if (X->ident)
        return pnotsup(n, "a max or min inside a max or min");
    fmpq_mpoly_init(a, X->ctx);
    X->ident = 1;
    for (i = 0; i < n->nkids && !st; i++) {
        if ((st = pev(X, e, n->kids[i], a, pb)))
            break;
        for (k = 0; k < X->np && !fmpq_mpoly_is_gen(a, (slong) k, X->ctx); k++)
            ;
        if (k == X->np) {
            st = pnotsup(n->kids[i], "an argument of max or min that is not a parameter");
            break;
        }
        if (i == 0)
            first = best = k;
        if (X->collect) {
            X->inmax[k] = 1;
            X->parent[uf_find(X->parent, k)] = uf_find(X->parent, first);
        } else if (n->fid == F_MAX ? X->rank[k] > X->rank[best] : X->rank[k] < X->rank[best])
            best = k;
    }
    X->ident = saved;
    if (!st)
        fmpq_mpoly_set(out, X->sub + best, X->ctx);
    fmpq_mpoly_clear(a, X->ctx);
    return st;
}

/* A defined function's call: its arguments bound to its parameters. */
static int
pcall(pctx *X, const aniso_expr *e, const node *n, fmpq_mpoly_t out, const pbind *pb)
{
    size_t i, m = n->nkids ? n->nkids : 1;
    fmpq_mpoly_struct *vals = calloc(m, sizeof *vals);
    pbind *bs = calloc(m, sizeof *bs);
    const pbind *top = pb;
    int st = ANISO_SUCCESS;
    if (!vals || !bs) {
        free(vals);
        free(bs);
        return ANISO_ENOMEM;
    }
    for (i = 0; i < n->nkids; i++)
        fmpq_mpoly_init(vals + i, X->ctx);
    if (!n->body)
        st = pnotsup(n, "a call");
    for (i = 0; i < n->nkids && !st; i++) {
        st = pev(X, e, n->kids[i], vals + i, pb);
        bs[i].slot = &n->args[i];
        bs[i].val = vals + i;
        bs[i].up = top;
        top = &bs[i];
    }
    if (!st)
        st = pev(X, e, n->body, out, top);
    for (i = 0; i < n->nkids; i++)
        fmpq_mpoly_clear(vals + i, X->ctx);
    free(vals);
    free(bs);
    return st;
}

/* base ^ k with k an integer constant (negative only for a constant base). */
static int
ppow(pctx *X, const node *n, fmpq_mpoly_t out, const fmpq_mpoly_t a, const fmpq_mpoly_t b)
{
    fmpq_t k, c;
    int st = ANISO_SUCCESS;
    fmpq_init(k);
    fmpq_init(c);
    if (!fmpq_mpoly_is_fmpq(b, X->ctx)) {
        st = pnotsup(n, "a power with a variable exponent");
        goto out;
    }
    fmpq_mpoly_get_fmpq(k, b, X->ctx);
    if (!fmpz_is_one(fmpq_denref(k)) || !fmpz_fits_si(fmpq_numref(k)) || labs(fmpz_get_si(fmpq_numref(k))) > 64) {
        st = pnotsup(n, "a power other than a small integer");
        goto out;
    }
    if (fmpz_sgn(fmpq_numref(k)) >= 0) {
        /* (m terms)^e has up to C(e + m - 1, m - 1) terms: refuse a large
         * expansion before computing it */
        double terms = 1, m = (double) fmpq_mpoly_length(a, X->ctx);
        ulong e = fmpz_get_ui(fmpq_numref(k)), i;
        for (i = 1; i <= e && m > 1 && terms <= POLY_MAX_TERMS; i++)
            terms = terms * (m - 1 + (double) i) / (double) i;
        if (terms > POLY_MAX_TERMS)
            st = pnotsup(n, "an expansion this large");
        else if (!fmpq_mpoly_pow_ui(out, a, e, X->ctx))
            st = pnotsup(n, "the power");
    } else if (fmpq_mpoly_is_fmpq(a, X->ctx)) {
        fmpq_mpoly_get_fmpq(c, a, X->ctx);
        if (fmpq_is_zero(c))
            st = pnotsup(n, "a negative power of 0");
        else {
            fmpq_pow_si(c, c, fmpz_get_si(fmpq_numref(k)));
            fmpq_mpoly_set_fmpq(out, c, X->ctx);
        }
    } else
        st = pnotsup(n, "a negative power of a variable");
out:
    fmpq_clear(k);
    fmpq_clear(c);
    return st;
}

static int
pbinary(pctx *X, const aniso_expr *e, const node *n, fmpq_mpoly_t out, const pbind *pb)
{
    fmpq_mpoly_t a, b;
    fmpq_t c;
    int st;
    fmpq_mpoly_init(a, X->ctx);
    fmpq_mpoly_init(b, X->ctx);
    fmpq_init(c);
    if (!(st = pev(X, e, n->kids[0], a, pb)) && !(st = pev(X, e, n->kids[1], b, pb))) {
        switch (n->type) {
        case N_ADD: fmpq_mpoly_add(out, a, b, X->ctx); break;
        case N_SUB: fmpq_mpoly_sub(out, a, b, X->ctx); break;
        case N_MUL:
            /* a product of la and lb terms has up to la lb */
            if ((double) fmpq_mpoly_length(a, X->ctx) * (double) fmpq_mpoly_length(b, X->ctx)
                > 4.0 * POLY_MAX_TERMS)
                st = pnotsup(n, "an expansion this large");
            else
                fmpq_mpoly_mul(out, a, b, X->ctx);
            break;
        case N_DIV:
            if (!fmpq_mpoly_is_fmpq(b, X->ctx))
                st = pnotsup(n, "a quotient by a non-constant");
            else {
                fmpq_mpoly_get_fmpq(c, b, X->ctx);
                if (fmpq_is_zero(c))
                    st = pnotsup(n, "a quotient by 0");
                else
                    fmpq_mpoly_scalar_div_fmpq(out, a, c, X->ctx);
            }
            break;
        default: st = ppow(X, n, out, a, b);
        }
    }
    if (!st && fmpq_mpoly_length(out, X->ctx) > POLY_MAX_TERMS)
        st = pnotsup(n, "an expansion this large");
    fmpq_mpoly_clear(a, X->ctx);
    fmpq_mpoly_clear(b, X->ctx);
    fmpq_clear(c);
    return st;
}

static int
pev(pctx *X, const aniso_expr *e, const node *n, fmpq_mpoly_t out, const pbind *pb)
{
    int st = ANISO_SUCCESS;
    if (++X->depth > 200) {
        X->depth--;
        return pnotsup(n, "an expression nested this deeply");
    }
    switch (n->type) {
    case N_NUM: {
        fmpq_t q;
        fmpq_init(q);
        if (!aniso_expr_num_fmpq(n->name, q))
            st = pnotsup(n, "the number");
        else
            fmpq_mpoly_set_fmpq(out, q, X->ctx);
        fmpq_clear(q);
        break;
    }
    case N_VAR: st = pvar(X, e, n, out, pb); break;
    case N_NEG:
        if (!(st = pev(X, e, n->kids[0], out, pb)))
            fmpq_mpoly_neg(out, out, X->ctx);
        break;
    case N_ADD: case N_SUB: case N_MUL: case N_DIV: case N_POW:
        st = pbinary(X, e, n, out, pb);
        break;
    case N_FUNC:
        if (n->fid == F_MAX || n->fid == F_MIN)
            st = pmaxmin(X, e, n, out, pb);
        else
            st = pnotsup(n, n->name ? n->name : "a function");
        break;
    case N_CALL: st = pcall(X, e, n, out, pb); break;
    default: st = pnotsup(n, n->name ? n->name : "the expression");
    }
    X->depth--;
    return st;
}

/* g = rhs - lhs under the current substitution; 1 when every coefficient
 * is >= 0 (and the constant term > 0 when strict), 0 when not, < 0 on an
 * error (its negated status). */
static int
pcase(pctx *X, const aniso_expr *lhs, const aniso_expr *rhs, int strict)
{
    fmpq_mpoly_t l, r;
    fmpq_t c;
    slong i, len;
    ulong *zero;
    int st, ok = 1;
    fmpq_mpoly_init(l, X->ctx);
    fmpq_mpoly_init(r, X->ctx);
    fmpq_init(c);
    zero = calloc(X->np + 1, sizeof *zero);
    if (!zero)
        st = ANISO_ENOMEM;
    else if (!(st = pev(X, lhs, lhs->root, l, NULL)) && !(st = pev(X, rhs, rhs->root, r, NULL))) {
        fmpq_mpoly_sub(r, r, l, X->ctx);
        len = fmpq_mpoly_length(r, X->ctx);
        for (i = 0; i < len && ok; i++) {
            fmpq_mpoly_get_term_coeff_fmpq(c, r, i, X->ctx);
            ok = fmpq_sgn(c) >= 0;
        }
        if (ok && strict) {
            fmpq_mpoly_get_coeff_fmpq_ui(c, r, zero, X->ctx);
            ok = fmpq_sgn(c) > 0;
        }
        if (!ok)
            aniso_error(ANISO_ENOTSUP, "a case of the exact polynomial has a %s",
                        strict && i == len ? "zero constant term (strict)" : "negative coefficient");
    }
    free(zero);
    fmpq_mpoly_clear(l, X->ctx);
    fmpq_mpoly_clear(r, X->ctx);
    fmpq_clear(c);
    return st ? -st : ok;
}

/* Decode case number c into orderings of the groups (the factorial
 * number system, group by group) and set rank[] and the substitution:
 * the group's first parameter lo + y, each next one the previous + y. */
static void
set_case(pctx *X, unsigned long c, const fmpq *lo, size_t *rank, size_t *order)
{
    size_t k, j, g, m;
    fmpq_mpoly_t y;
    fmpq_mpoly_init(y, X->ctx);
    for (k = 0; k < X->np; k++) {
        fmpq_mpoly_gen(y, (slong) k, X->ctx);
        fmpq_mpoly_add_fmpq(X->sub + k, y, lo + k, X->ctx);
        rank[k] = 0;
    }
    for (g = 0; g < X->np; g++) {
        if (!X->inmax[g] || uf_find(X->parent, g) != g)
            continue;
        /* the members of group g, in index order */
        for (m = 0, k = 0; k < X->np; k++)
            if (X->inmax[k] && uf_find(X->parent, k) == g)
                order[m++] = k;
        /* the (c mod m!)-th permutation, by Lehmer code */
        for (j = 0; j < m; j++) {
            size_t pick = j + (size_t) (c % (m - j)), t = order[pick];
            c /= m - j;
            memmove(order + j + 1, order + j, (pick - j) * sizeof *order);
            order[j] = t;
            rank[t] = j;
            if (j > 0) {
                fmpq_mpoly_gen(y, (slong) t, X->ctx);
                fmpq_mpoly_add(X->sub + t, X->sub + order[j - 1], y, X->ctx);
            }
        }
    }
    fmpq_mpoly_clear(y, X->ctx);
}

int
aniso_expr_poly_inequality(const aniso_expr *lhs, const aniso_expr *rhs, int strict,
                           size_t nparams, const char *const *names, const fmpq *lo,
                           aniso_poly_let let, void *data, size_t *ncases)
{
    pctx X;
    size_t k, g, m, *rank, *order;
    unsigned long total = 1, c;
    int st = ANISO_SUCCESS, res;
    *ncases = 0;
    if (nparams == 0 || !lhs || !rhs || !lhs->root || !rhs->root)
        return aniso_error(ANISO_ENOTSUP, "no parameters");
    memset(&X, 0, sizeof X);
    X.np = nparams;
    X.names = names;
    X.let = let;
    X.data = data;
    fmpq_mpoly_ctx_init(X.ctx, (slong) nparams, ORD_LEX);
    X.sub = malloc(nparams * sizeof *X.sub);
    X.parent = malloc(nparams * sizeof *X.parent);
    X.inmax = calloc(nparams, sizeof *X.inmax);
    rank = calloc(nparams, sizeof *rank);
    order = calloc(nparams, sizeof *order);
    if (!X.sub || !X.parent || !X.inmax || !rank || !order) {
        free(X.sub);
        X.sub = NULL;
        st = ANISO_ENOMEM;
        goto out;
    }
    for (k = 0; k < nparams; k++) {
        fmpq_mpoly_init(X.sub + k, X.ctx);
        X.parent[k] = k;
    }
    X.rank = rank;
    /* first pass: the groups of parameters linked by max / min */
    X.collect = 1;
    set_case(&X, 0, lo, rank, order);
    if ((res = pcase(&X, lhs, rhs, strict)) < 0 && -res != ANISO_ENOTSUP) {
        st = -res;
        goto out;
    }
    if (res < 0) {
        st = ANISO_ENOTSUP;
        goto out;
    }
    X.collect = 0;
    for (g = 0; g < nparams; g++) {
        if (!X.inmax[g] || uf_find(X.parent, g) != g)
            continue;
        for (m = 0, k = 0; k < nparams; k++)
            m += X.inmax[k] && uf_find(X.parent, k) == g;
        if (m > POLY_MAX_GROUP) {
            st = aniso_error(ANISO_ENOTSUP, "max / min link %zu parameters (at most %d)", m,
                             POLY_MAX_GROUP);
            goto out;
        }
        while (m > 1)
            total *= m--;
        if (total > POLY_MAX_CASES) {
            st = aniso_error(ANISO_ENOTSUP, "more than %d orderings of the max / min arguments",
                             POLY_MAX_CASES);
            goto out;
        }
    }
    for (c = 0; c < total; c++) {
        set_case(&X, c, lo, rank, order);
        if ((res = pcase(&X, lhs, rhs, strict)) != 1) {
            st = res < 0 ? -res : ANISO_ENOTSUP;
            goto out;
        }
    }
    *ncases = total;
out:
    if (X.sub) {
        for (k = 0; k < nparams; k++)
            fmpq_mpoly_clear(X.sub + k, X.ctx);
        free(X.sub);
    }
    fmpq_mpoly_ctx_clear(X.ctx);
    free(X.parent);
    free(X.inmax);
    free(rank);
    free(order);
    return st;
}
