/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* expr_arb_impl.h: the ball evaluator's context, shared by expr_arb.c
 * (enclosures, integrals) and expr_tail.c (certified tails of integrals
 * to infinity).  Internal to the library; not installed. */
#ifndef ANISO_EXPR_ARB_IMPL_H
#define ANISO_EXPR_ARB_IMPL_H

#include <arb.h>
#include "expr_impl.h"
#include "certify.h"
#include "expr_arbcache.h"

/* Bindings of the variables of enclosing sum/prod and defined-function
 * calls while enclosing: the slot the MPFR evaluator would read, and the
 * ball that stands for it. */
typedef struct abind {
    mpfr_srcptr *slot;
    arb_srcptr val;
    const struct abind *up;
} abind;

typedef struct {
    const aniso_expr *e;
    aniso_expr_ball_var var;
    void *data;
    slong prec;
    unsigned tick;
    aniso_arb_cache *cache;
    int in_int;         /* an integrand is being enclosed (no nested int()) */
    int timed_out;      /* the deadline passed inside an integrand */
} actx;

/* The ball enclosure of node n with the bindings b (expr_arb.c). */
int aniso_arb_eval_node(actx *C, const node *n, arb_t out, const abind *b);

/* Enclose the tail int_T^inf f(s y) dy of the integrand of the N_INT node
 * n (s = -1 when neg, else +1), T >= 1 exact, from a majorant of the form
 * c(y) y^alpha exp(-beta y^2 - gamma y) derived from the expression tree
 * (expr_tail.c).  ANISO_ENOTSUP when the integrand has no such form. */
int aniso_arb_tail(actx *C, const node *n, const abind *b, const arb_t T, int neg, arb_t out);

#endif
