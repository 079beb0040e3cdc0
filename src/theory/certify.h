/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* certify.h: rigorous ball enclosures (Arb) of claim expressions, and the
 * branch-and-bound that certifies identity and inequality steps over their
 * parameter boxes.  Internal to the library; not installed (it exposes
 * Arb's types). */
#ifndef ANISO_CERTIFY_H
#define ANISO_CERTIFY_H

#include <arb.h>
#include <arb_hypgeom.h>
#include <acb.h>
#include <flint/fmpq_poly.h>

#include "expr.h"
#include "prove_impl.h"

/* The ball of a free variable at precision prec: ANISO_SUCCESS, or
 * ANISO_ENOTSUP when it has none. */
typedef int (*aniso_expr_ball_var)(arb_t out, const char *name, slong prec, void *data);

/* Enclose e in a ball at working precision prec: every value the MPFR
 * evaluator could return for values of the free variables in their balls
 * lies in out (where it is finite; a non-finite ball means nothing is
 * known).  ANISO_ENOTSUP (message naming the column) for what has no
 * enclosure here: int(), besselj2int, besseljzero, inf, C functions
 * (point sets), sums whose bounds are not one exact integer. */
int aniso_expr_enclose(const aniso_expr *e, arb_t out, slong prec, aniso_expr_ball_var var,
                       void *data);

/* A C function's ball enclosure: y contains f(x) for every x in the
 * argument balls; ANISO_ENOCONV when the balls must be narrowed first
 * (an index spanning several integers), another code when never. */
typedef int (*aniso_expr_ball_cfunc)(arb_t y, size_t nargs, arb_srcptr args, slong prec,
                                     void *data);

/* Give the C function `name` of d (aniso_expr_defs_add_cfunc) a ball
 * enclosure, so that expressions using it can be certified. */
int aniso_expr_defs_set_ball(aniso_expr_defs *d, const char *name, aniso_expr_ball_cfunc fn);

/* Enclosures of int() already computed, keyed by the integrand's shape
 * and the balls of its limits and outer variables (a claim file's
 * identities evaluate the same integral at many boxes). */
typedef struct aniso_arb_cache aniso_arb_cache;
/* The caller frees it with aniso_arb_cache_free; NULL when out of memory. */
aniso_arb_cache *aniso_arb_cache_alloc(void);
void aniso_arb_cache_free(aniso_arb_cache *c);

/* As aniso_expr_enclose, with integrals looked up in and added to cache
 * (may be NULL).  int() over finite limits is enclosed by Arb's rigorous
 * integration (acb_calc_integrate), split at its breakpoints; infinite
 * limits, and limits or outer variables given as wide balls, have none
 * (ANISO_ENOTSUP, ANISO_ENOCONV: split the box). */
int aniso_expr_enclose_cached(const aniso_expr *e, arb_t out, slong prec,
                              aniso_expr_ball_var var, void *data, aniso_arb_cache *cache);

/* 0 if e certainly has no enclosure (besselj2int, besseljzero, inf, a C
 * function without a ball version); 1 otherwise. */
int aniso_expr_enclosable(const aniso_expr *e);

/* 1 if e contains int() (in itself or the functions it calls). */
int aniso_expr_has_int(const aniso_expr *e);

/* Whether l = r is an identity of monomials: both sides reduce, by exact
 * rational arithmetic on the exponents, to c * prod x_i^e_i with the same
 * exponents (x_i the names for which is_param gives k + 1 > 0, each > 0 on the box, which
 * the caller must check) and constants (Arb balls) within relative tol;
 * then 1 and *relerr an upper bound of |cl - cr| / max(|cl|, |cr|).
 * 0 when not shown (not monomials, other exponents, constants apart). */
int aniso_expr_monomial_identity(const aniso_expr *l, const aniso_expr *r, slong prec,
                                 aniso_expr_ball_var var,
                                 int (*is_param)(const char *, void *), void *data,
                                 double tol, double *relerr);

/* The Taylor coefficients of e in the variable var at the rational point
 * c, exactly, to length len (expr_taylor.c); *valid of them are exact
 * (sinc's division by its argument loses terms).  ANISO_ENOTSUP when e
 * has no rational series there (pi, a let, sqrt, sin of a nonzero
 * argument, ...). */
int aniso_expr_taylor_exact(const aniso_expr *e, const char *var, const fmpq_t c, slong len,
                            fmpq_poly_t out, slong *valid);

/* The enclosure of e on the complex ball z (var = z), through operations
 * holomorphic wherever the result is finite: a bound of |e| there bounds
 * its Taylor coefficients (Cauchy).  ANISO_ENOTSUP as above. */
int aniso_expr_taylor_complex(const aniso_expr *e, const char *var, const acb_t z, slong prec,
                              acb_t out);

/* A Taylor model of l - r in the real parameter var on [lo, hi]
 * (expr_tmodel.c): both sides expanded at the centre to order K in Arb
 * balls, the remainder by the Lagrange form (the order-(K+1) coefficient
 * enclosed with the centre replaced by the whole box).  *ok = 1 when
 * |l - r| <= tol (times max(|l|, |r|) when rel) is shown for every value
 * of var in [lo, hi], *err then an upper bound of the error (relative
 * when rel).  *work grows by the expression nodes evaluated (integrals
 * evaluated inside count their integrand's nodes).  The other variables are read through look (points, for a
 * certificate that means something).  ANISO_ENOTSUP (message naming the
 * column) when an operation has no series here: min, max, abs, floor,
 * Bessel functions, sums with bounds that depend on var, int() to inf of
 * an integrand that reads var, ... */
int aniso_expr_tmodel_identity(const aniso_expr *l, const aniso_expr *r, const char *var,
                               const arf_t lo, const arf_t hi, slong K, slong prec,
                               aniso_expr_ball_var look, void *data, aniso_arb_cache *cache,
                               double tol, int rel, int *ok, double *err, size_t *work);

enum { CERT_PROVED, CERT_FAILED, CERT_UNDECIDED, CERT_NOTSUP };

/* What a certification attempt found. */
typedef struct {
    int outcome;        /* CERT_* */
    size_t boxes;       /* boxes evaluated */
    size_t left;        /* boxes neither certified nor refuted (UNDECIDED) */
    size_t taylor;      /* boxes certified by an exact Taylor expansion */
    size_t tmodel;      /* boxes certified by a Taylor model (expr_tmodel.c) */
    int tmodel_terms;   /* its number of terms (order + 1) */
    size_t tm_work[2];  /* nodes a Taylor model evaluated on boxes it failed, certified */
    double margin;      /* inequality: a lower bound of min slack; identity: digits */
    char *point;        /* FAILED: the counterexample point; UNDECIDED: the hull
                         * of the boxes left ("x in [a, b], ...") */
    char *why;          /* FAILED / NOTSUP: what was found */
    int symbolic;       /* PROVED by the monomial normal form, no boxes */
    size_t cases;       /* PROVED by exact polynomials in this many cases (expr_poly.c) */
} aniso_certify_result;

/* Certify step S of cf (identity or inequality, parameters bound through
 * the lets of cf) over its box with at most S->boxes evaluations, by
 * bisection, until the CPU clock passes deadline (0: none).  Returns a
 * status (ANISO_ENOMEM); the outcome is in r (free r->point, r->why). */
int aniso_certify_step(claimfile *cf, step *S, double deadline, aniso_certify_result *r);

/* Enclose step S at one point (vals, a value per parameter, exact): *cls
 * +1 when the enclosures certify the step there, -1 when they refute it,
 * 0 when neither (or no enclosure); *measure the bound used (slack lower
 * bound, error upper bound; as the sampled check's measure). */
int aniso_certify_point(claimfile *cf, step *S, mpfr_t *vals, int *cls, double *measure);

#endif
