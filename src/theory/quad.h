/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* quad.h: high-precision double-exponential quadrature in MPFR.
 *
 * Finite intervals use the tanh-sinh rule, semi-infinite ones the exp-sinh
 * rule (x = a + s exp(pi/2 sinh t)); both tolerate integrable endpoint
 * singularities.  Interval breakpoints (a profile's knee rho_k, a cone edge)
 * split the range into pieces that are integrated separately.  Each pass
 * halves the step until successive levels agree; the error estimate is the
 * last level difference plus truncation and rounding terms, which bounds the
 * error of the returned value when the rule converges at least linearly (it
 * converges quadratically for analytic integrands, so the bound is loose by
 * about the square of itself).  Around the passes runs a Ziv-style loop: when
 * the estimate misses the tolerance the working precision is raised by half
 * and the pass repeated, until it succeeds or max_prec is reached; and (the
 * default, option confirm) a value is accepted only when the passes at two
 * successive precisions agree within the tolerance, so that an integrand
 * that loses digits to cancellation cannot pass its noise off as a result.
 * A pass that raises the precision without halving the estimate stops the
 * loop (the rule, not the precision, is the limit: add breakpoints).
 *
 * Oscillatory integrands on [a, inf) (the disk spectrum's J_1^2) are
 * integrated zero to zero up to a cut-off X and the tail from X is added by a
 * caller-supplied method with a bounded error; the module supplies the zeros
 * of J_n and the Hankel-series integral of x^mu J_n(x)^2 with a rigorous
 * remainder bound (DLMF 10.17(iii)).
 *
 * Argument order follows MPFR inside this module: outputs first for the
 * special functions, GSL order (inputs, workspace, result) for integrators.
 */
#ifndef ANISO_QUAD_H
#define ANISO_QUAD_H

#include <stddef.h>
#include <mpfr.h>

#include "besselj.h"

#ifdef __cplusplus
extern "C" {
#endif

/* An integrand: set y = f(x), rounded to y's precision.  x may carry more
 * bits than y near an endpoint (so that b - x is exact); integrands should
 * not assume its precision.  Return ANISO_SUCCESS or an error status, which
 * aborts the integration. */
typedef int (*aniso_quad_fn)(mpfr_t y, const mpfr_t x, void *params);

/* Options.  Zero-initialise and set what you need; aniso_quad_options_default
 * fills in the defaults described on each field. */
typedef struct {
    double epsrel;          /* relative tolerance (default 1e-30) */
    double epsabs;          /* absolute tolerance (default 0) */
    int rel_to_l1;          /* measure epsrel against int |f| instead of |int f| */
    mpfr_prec_t prec;       /* first working precision; 0: from epsrel, +32 guard bits */
    mpfr_prec_t max_prec;   /* give up above this; 0: 8 x first, at least 2048 */
    int max_level;          /* deepest halving level; 0: grows with the precision */
    double scale;           /* length scale s of the exp-sinh map; 0: max(|a|, 1) */
    int confirm;            /* accept only when the values at two successive
                             * precisions agree within the tolerance (default 1);
                             * 0 trusts the integrand to a few ulps, one pass */
    int log_map;            /* integrate finite pieces [a, b] with 0 < a, b > 1024 a
                             * in u = ln x (power laws over many decades), and
                             * likewise pieces below 0 in u = ln(-x) */
} aniso_quad_options;

/* Fill *opt with the defaults. */
void aniso_quad_options_default(aniso_quad_options *opt);

/* A result: value and error estimate (MPFR), the precision of the accepted
 * pass, the deepest level, integrand calls over all passes, and the number
 * of precision passes. */
typedef struct {
    mpfr_t value;
    mpfr_t abserr;
    mpfr_prec_t prec;
    int level;
    size_t neval;
    int passes;
} aniso_quad_result;

/* Initialise (value and error are NaN) and release a result. */
void aniso_quad_result_init(aniso_quad_result *r);
void aniso_quad_result_clear(aniso_quad_result *r);

/* The value and the error estimate as doubles. */
double aniso_quad_result_get_d(const aniso_quad_result *r);
double aniso_quad_result_err_d(const aniso_quad_result *r);

/* The value with `digits` significant digits ("-1.000...e+00" form) in buf;
 * returns ANISO_SUCCESS or ANISO_EINVAL when buf is too small. */
int aniso_quad_result_get_str(const aniso_quad_result *r, int digits, char *buf,
                              size_t size);

/* Correct decimal digits the error estimate guarantees relative to the
 * value (floor(-log10(err/|value|))); 0 when the value is zero or the
 * estimate is not finite. */
int aniso_quad_result_digits(const aniso_quad_result *r);

/* Workspace: node and weight caches (per precision), the zeros of J_n that
 * aniso_quad_besselj2_integral needed so far, and temporaries.  One
 * workspace serves one integration at a time; nested integrals need one
 * workspace each.  Reusing it for a series of integrals saves the nodes and
 * zeros and changes no bits. */
typedef struct aniso_quad_workspace aniso_quad_workspace;

/* NULL when out of memory (message recorded). */
/* The caller frees the workspace with aniso_quad_free. */
aniso_quad_workspace *aniso_quad_alloc(void);
void aniso_quad_free(aniso_quad_workspace *w);

/* int_a^b f(x) dx.  a < b; a may be -inf and b +inf (then the range is
 * split at 0 or at the breakpoints).  pts[0..npts-1] are breakpoints
 * strictly inside (a, b), increasing.  Returns ANISO_SUCCESS, ANISO_ENOCONV
 * (r holds the best value and its estimate), ANISO_EINVAL (bad interval or
 * breakpoints), ANISO_EDOM (the integrand was NaN inside the interval), or
 * the integrand's own error status. */
int aniso_quad_integrate(aniso_quad_fn f, void *params, const mpfr_t a, const mpfr_t b,
                         size_t npts, mpfr_srcptr *pts, const aniso_quad_options *opt,
                         aniso_quad_workspace *w, aniso_quad_result *r);

/* The same with double limits and breakpoints (b may be INFINITY). */
int aniso_quad_integrate_d(aniso_quad_fn f, void *params, double a, double b,
                           size_t npts, const double *pts, const aniso_quad_options *opt,
                           aniso_quad_workspace *w, aniso_quad_result *r);

/* ---- Oscillatory integrals on [a, inf) ------------------------------- */

/* The k-th breakpoint (k = 1, 2, ...) of an oscillatory integrand, strictly
 * increasing in k (zeros, or points half a period apart), at z's precision. */
typedef int (*aniso_quad_zero_fn)(mpfr_t z, unsigned long k, void *params);

/* int_X^inf f with a bound on its error, at value's precision. */
typedef int (*aniso_quad_tail_fn)(mpfr_t value, mpfr_t abserr, const mpfr_t X,
                                  void *params);

/* int_a^inf f: tanh-sinh from a to the first breakpoint above a, then zero
 * to zero up to the cut-off breakpoint z_K, plus tail(z_K).  nzeros > 0
 * fixes K (counting from the first breakpoint above a); nzeros = 0 chooses
 * it, doubling K from 16 until the tail's error bound is below a quarter of
 * the tolerance.  The tail bound is added to the error estimate.  Returns
 * as aniso_quad_integrate. */
int aniso_quad_oscillatory(aniso_quad_fn f, void *fparams, const mpfr_t a,
                           aniso_quad_zero_fn zero, void *zparams, unsigned long nzeros,
                           aniso_quad_tail_fn tail, void *tparams,
                           const aniso_quad_options *opt, aniso_quad_workspace *w,
                           aniso_quad_result *r);

/* The k-th positive zero j_{n,k} of J_n (n >= 0, k >= 1), at z's precision:
 * McMahon's expansion refined by Newton's method on mpfr_jn. */
int aniso_quad_besselj_zero(mpfr_t z, long n, unsigned long k);

/* int_lo^hi x^mu J_n(x)^2 dx for 0 <= lo < hi <= +inf: tanh-sinh zero to
 * zero (breakpoints at the zeros of J_n) from lo up to a cut-off X_c, the
 * first zero above max(30, ln(1/epsrel)/2 + 12), where the Hankel series'
 * error (about e^(-2X)) is below the tolerance; aniso_quad_besselj2_power
 * from X_c to hi (or for all of [lo, hi] when lo >= X_c).  hi = inf needs mu < 0,
 * lo = 0 needs mu + 2n > -1.  Tolerances and precision raising from opt;
 * returns as aniso_quad_integrate. */
int aniso_quad_besselj2_integral(long n, const mpfr_t mu, const mpfr_t lo, const mpfr_t hi,
                                 const aniso_quad_options *opt, aniso_quad_workspace *w,
                                 aniso_quad_result *r);

/* Parameters for the ready-made J_n^2 tail: int_X^inf x^mu J_n(x)^2 dx, and
 * the zeros of J_n, for aniso_quad_oscillatory. */
typedef struct {
    long n;
    double mu;
} aniso_quad_besselj2_params;

/* aniso_quad_tail_fn for aniso_quad_besselj2_params. */
int aniso_quad_besselj2_tail(mpfr_t value, mpfr_t abserr, const mpfr_t X, void *params);

/* aniso_quad_zero_fn giving the zeros of J_n; params points to a long n. */
int aniso_quad_besselj_zero_fn(mpfr_t z, unsigned long k, void *params);

#ifdef __cplusplus
}
#endif

#endif
