/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* expr_poly.h: exact polynomial certificates for inequalities with max
 * and min of parameters (expr_poly.c; proofs/README.md, "Exact polynomial
 * certificates").  Internal to the library; not installed. */
#ifndef ANISO_EXPR_POLY_H
#define ANISO_EXPR_POLY_H

#include <stddef.h>
#include <flint/fmpz.h>
#include <flint/fmpq.h>

#include "expr.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The decimal text of a claim's number (digits, a point, an exponent) as
 * an exact rational: 1, or 0 when it is not such a number. */
int aniso_expr_num_fmpq(const char *s, fmpq_t q);

/* The expression of the let called name, or NULL when there is none. */
typedef const aniso_expr *(*aniso_poly_let)(const char *name, void *data);

/* Certify lhs <= rhs (lhs < rhs when strict) for every point of the box
 * whose parameter k (named names[k]) is >= lo[k] (the box's lower ends,
 * exact; the upper ends are not needed).  Each max / min whose arguments
 * are parameters is split into the orderings of the parameters it links
 * (one case per ordering, *ncases of them); in each case every parameter
 * is written as lo + a sum of slacks >= 0 (the smallest of a linked group
 * as lo + y, the next as it + y', ...), and rhs - lhs, expanded exactly
 * (FLINT fmpq_mpoly), must have no negative coefficient (and a positive
 * constant term when strict): a polynomial with nonnegative coefficients
 * is >= 0 at nonnegative arguments.  ANISO_SUCCESS: certified;
 * ANISO_ENOTSUP (with the reason) when the expressions are not of this
 * form or a case has a negative coefficient (nothing is concluded then);
 * ANISO_ENOMEM. */
int aniso_expr_poly_inequality(const aniso_expr *lhs, const aniso_expr *rhs, int strict,
                               size_t nparams, const char *const *names, const fmpq *lo,
                               aniso_poly_let let, void *data, size_t *ncases);

#ifdef __cplusplus
}
#endif

#endif
