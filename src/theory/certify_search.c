/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* certify_search.c: look for a counterexample where the bisection of an
 * inequality got stuck (see certify_search.h).
 *
 * Why: the boxes a bisection leaves undecided are where RHS - LHS is
 * small against the width of its enclosure, that is where the claim
 * touches or dips below 0.  A claim false only on a sliver there
 * (1 + 1.0000000001 (t - 1/3) <= exp(t - 1/3): only for t - 1/3 in
 * (0, 2e-10)) is missed by every midpoint and by any uniform sample of
 * the whole box, and would pass as CHECKED.  Minimising the slack inside
 * those boxes finds such slivers; each candidate is judged by its own
 * point enclosure, so a point found is a certified counterexample and a
 * search that finds none concludes nothing.
 */
#include <config.h>

#include <stdlib.h>
#include <time.h>

#include "../core/error.h"
#include "certify_search.h"

#define SEARCH_PROBES 64    /* boxes whose midpoints are ranked */
#define SEARCH_STARTS 4     /* of which the lowest are descended from */
#define SEARCH_SWEEPS 3     /* coordinate sweeps per start */
#define SEARCH_ITERS 80     /* golden-section steps per coordinate (0.618^80 ~ 2e-17) */

typedef struct {
    claimfile *cf;
    step *S;
    arf_struct *pt;
    double deadline;
    size_t evals, limit;   /* point enclosures made, and allowed */
    int found;
    arb_t d;
} sctx;

/* The slack at X->pt: its midpoint in v (+inf when not enclosed); sets
 * X->found when the enclosure certifies the violation. */
static void
slack(sctx *X, arf_t v)
{
    int strict = X->S->cmp == CMP_LT || X->S->cmp == CMP_GT;
    if (X->found) {
        arf_pos_inf(v);   /* found: X->pt stays at the counterexample */
        return;
    }
    if (X->evals >= X->limit) {
        arf_pos_inf(v);   /* out of budget: stopped() ends the loops */
        return;
    }
    X->evals++;
    if (aniso_certify_slack_at(X->cf, X->S, X->pt, X->d) || !arb_is_finite(X->d)) {
        arf_pos_inf(v);
        return;
    }
    arf_set(v, arb_midref(X->d));
    if (strict ? arb_is_nonpositive(X->d) : arb_is_negative(X->d))
        X->found = 1;
}

/* Coordinate k at u in [0, 1] of box b: lo + u (hi - lo), or
 * lo (hi/lo)^u on log ranges (any point of the box will do: it is
 * clamped to it), the integer below that on integer ranges (whose box
 * ends are integers): a counterexample must be a point of the claim's
 * box. */
static void
coord_at(sctx *X, const arf_struct *b, size_t k, const arf_t u)
{
    slong p = (slong) X->S->prec;
    arb_t t, w;
    if (X->found)
        return;   /* X->pt stays at the counterexample */
    arb_init(t);
    arb_init(w);
    if (X->S->params[k].mode == R_LOG && arf_sgn(b + 2 * k) > 0) {
        arb_set_arf(t, b + 2 * k + 1);
        arb_set_arf(w, b + 2 * k);
        arb_div(t, t, w, p);
        arb_set_arf(w, u);
        arb_pow(t, t, w, p);
        arb_set_arf(w, b + 2 * k);
        arb_mul(t, t, w, p);
    } else {
        arb_set_arf(t, b + 2 * k + 1);
        arb_set_arf(w, b + 2 * k);
        arb_sub(t, t, w, p);
        arb_set_arf(w, u);
        arb_mul(t, t, w, p);
        arb_set_arf(w, b + 2 * k);
        arb_add(t, t, w, p);
    }
    arf_set(X->pt + k, arb_midref(t));
    if (X->S->params[k].mode == R_INT)
        arf_floor(X->pt + k, X->pt + k);   /* an integer parameter stays an integer */
    if (arf_cmp(X->pt + k, b + 2 * k) < 0)
        arf_set(X->pt + k, b + 2 * k);
    if (arf_cmp(X->pt + k, b + 2 * k + 1) > 0)
        arf_set(X->pt + k, b + 2 * k + 1);
    arb_clear(t);
    arb_clear(w);
}

static int
out_of_time(const sctx *X)
{
    return X->evals >= X->limit
           || (X->deadline > 0 && (double) clock() / CLOCKS_PER_SEC > X->deadline);
}

/* Golden-section search for the minimum of the slack along coordinate k
 * of box b, the other coordinates held; X->pt left at the best point
 * seen (the ends included: a minimum on the boundary). */
static void
golden(sctx *X, const arf_struct *b, size_t k)
{
    arf_t g, g1, a, z, c1, c2, f1, f2, best, bu, v, fb;
    int i, e;
    arf_init(a); arf_init(z); arf_init(c1); arf_init(c2); arf_init(f1);
    arf_init(f2); arf_init(best); arf_init(bu); arf_init(v); arf_init(fb);
    arf_init(g); arf_init(g1);
    arf_set_d(g, 0.6180339887498949);          /* the golden ratio's inverse */
    arf_set_d(g1, 1 - 0.6180339887498949);
    /* the current point, then both ends */
    arf_set(bu, X->pt + k);
    slack(X, fb);
    arf_set(best, X->pt + k);
    for (e = 0; e < 2 && !X->found; e++) {
        arf_set_ui(v, (ulong) e);
        coord_at(X, b, k, v);
        slack(X, v);
        if (arf_cmp(v, fb) < 0) {
            arf_set(fb, v);
            arf_set(best, X->pt + k);
        }
    }
    arf_zero(a);
    arf_one(z);
    arf_set(c1, g1);
    arf_set(c2, g);
    coord_at(X, b, k, c1);
    slack(X, f1);
    coord_at(X, b, k, c2);
    slack(X, f2);
    for (i = 0; i < SEARCH_ITERS && !X->found && !out_of_time(X); i++) {
        /* keep the bracket with the lower inner value; one new point */
        arf_sub(v, z, a, 64, ARF_RND_NEAR);
        if (arf_cmp(f1, f2) <= 0) {
            arf_set(z, c2);
            arf_set(c2, c1);
            arf_set(f2, f1);
            arf_mul(v, v, g1, 64, ARF_RND_NEAR);   /* (z - a)(1 - g) g ~ new width's share */
            arf_mul(v, v, g, 64, ARF_RND_NEAR);
            arf_add(c1, a, v, 64, ARF_RND_NEAR);
            coord_at(X, b, k, c1);
            slack(X, f1);
            if (arf_cmp(f1, fb) < 0)
                arf_set(fb, f1), arf_set(best, X->pt + k);
        } else {
            arf_set(a, c1);
            arf_set(c1, c2);
            arf_set(f1, f2);
            arf_mul(v, v, g, 64, ARF_RND_NEAR);
            arf_mul(v, v, g, 64, ARF_RND_NEAR);
            arf_add(c2, a, v, 64, ARF_RND_NEAR);
            coord_at(X, b, k, c2);
            slack(X, f2);
            if (arf_cmp(f2, fb) < 0)
                arf_set(fb, f2), arf_set(best, X->pt + k);
        }
    }
    if (!X->found)
        arf_set(X->pt + k, best);
    (void) bu;
    arf_clear(a); arf_clear(z); arf_clear(c1); arf_clear(c2); arf_clear(f1);
    arf_clear(f2); arf_clear(best); arf_clear(bu); arf_clear(v); arf_clear(fb);
    arf_clear(g); arf_clear(g1);
}

/* Descend from the midpoint of box b: coordinate sweeps of golden(). */
static void
descend(sctx *X, const arf_struct *b)
{
    size_t k, np = X->S->nparams;
    int s;
    arf_t half;
    arf_init(half);
    arf_set_d(half, 0.5);
    for (k = 0; k < np; k++)
        coord_at(X, b, k, half);
    for (s = 0; s < SEARCH_SWEEPS && !X->found && !out_of_time(X); s++)
        for (k = 0; k < np && !X->found; k++)
            if (X->S->params[k].mode != R_INT && !arf_equal(b + 2 * k, b + 2 * k + 1))
                golden(X, b, k);
    arf_clear(half);
}

int
aniso_certify_search(claimfile *cf, step *S, arf_struct *const *boxes, size_t n,
                     double deadline, arf_struct *pt)
{
    sctx X;
    size_t i, j, np = S->nparams, probes = n < SEARCH_PROBES ? n : SEARCH_PROBES;
    size_t start[SEARCH_STARTS];
    arf_struct val[SEARCH_STARTS];
    arf_t v, half;
    int nstart = 0, s;
    if (S->kind != K_INEQUALITY || np == 0 || n == 0)
        return 0;
    X.cf = cf;
    X.S = S;
    X.pt = pt;
    X.deadline = deadline;
    X.found = 0;
    /* at most a quarter of the bisection's own budget, which is spent */
    X.evals = 0;
    X.limit = S->boxes / 4 + 2 * SEARCH_PROBES;
    arb_init(X.d);
    arf_init(v);
    arf_init(half);
    arf_set_d(half, 0.5);
    for (s = 0; s < SEARCH_STARTS; s++)
        arf_init(val + s);
    /* rank the midpoints of boxes spread over the list: keep the lowest */
    for (i = 0; i < probes && !X.found && !out_of_time(&X); i++) {
        const arf_struct *b = boxes[i * n / probes];
        for (j = 0; j < np; j++)
            coord_at(&X, b, j, half);
        slack(&X, v);
        for (s = 0; s < nstart && arf_cmp(val + s, v) <= 0; s++)
            ;
        if (s < SEARCH_STARTS) {
            int t = nstart < SEARCH_STARTS ? nstart++ : SEARCH_STARTS - 1;
            for (; t > s; t--) {
                arf_set(val + t, val + t - 1);
                start[t] = start[t - 1];
            }
            arf_set(val + s, v);
            start[s] = i * n / probes;
        }
    }
    /* first across the hull of all the boxes (a sliver between boxes
     * that were never probed: the slack is often unimodal there), then
     * inside the lowest probes */
    if (!X.found) {
        arf_struct *h = malloc(2 * np * sizeof *h);
        if (h) {
            for (j = 0; j < 2 * np; j++)
                arf_init(h + j);
            for (j = 0; j < np; j++) {
                arf_set(h + 2 * j, boxes[0] + 2 * j);
                arf_set(h + 2 * j + 1, boxes[0] + 2 * j + 1);
                for (i = 1; i < n; i++) {
                    if (arf_cmp(boxes[i] + 2 * j, h + 2 * j) < 0)
                        arf_set(h + 2 * j, boxes[i] + 2 * j);
                    if (arf_cmp(boxes[i] + 2 * j + 1, h + 2 * j + 1) > 0)
                        arf_set(h + 2 * j + 1, boxes[i] + 2 * j + 1);
                }
            }
            descend(&X, h);
            for (j = 0; j < 2 * np; j++)
                arf_clear(h + j);
            free(h);
        }
    }
    for (s = 0; s < nstart && !X.found && !out_of_time(&X); s++)
        descend(&X, boxes[start[s]]);
    if (X.found) {
        /* the point itself, once more: the verdict rests on this alone */
        int strict = S->cmp == CMP_LT || S->cmp == CMP_GT;
        X.found = !aniso_certify_slack_at(cf, S, pt, X.d) && arb_is_finite(X.d)
                  && (strict ? arb_is_nonpositive(X.d) : arb_is_negative(X.d));
    }
    for (s = 0; s < SEARCH_STARTS; s++)
        arf_clear(val + s);
    arf_clear(v);
    arf_clear(half);
    arb_clear(X.d);
    return X.found;
}
