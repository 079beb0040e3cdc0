/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* besselj.c: int_X^Y x^mu J_n(x)^2 dx from the Hankel expansion with
 * rigorous remainder bounds (see besselj.h).  The general quadrature that
 * uses it for the tail of an oscillatory integral is in quad.c.
 */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <mpfr.h>

#include "../core/error.h"
#include "besselj.h"

/* ---- Hankel-series integral of x^mu J_n(x)^2 ---------------------------- */

/* Complex helpers on pairs (re, im). */
static void
cmul(mpfr_t re, mpfr_t im, const mpfr_t ar, const mpfr_t ai, const mpfr_t br,
     const mpfr_t bi, mpfr_t t1, mpfr_t t2)
{
    mpfr_mul(t1, ar, br, MPFR_RNDN);
    mpfr_mul(t2, ai, bi, MPFR_RNDN);
    mpfr_mul(im, ar, bi, MPFR_RNDN);
    mpfr_fma(im, ai, br, im, MPFR_RNDN);
    mpfr_sub(re, t1, t2, MPFR_RNDN);
}

/* e^(2ix) G(x; s), the antiderivative of x^-s e^(2ix) to J terms of the
 * integration by parts: G = (1/(2i)) x^-s (U + iV) = (x^-s / 2) (V - i U),
 * U + iV = sum_(l<J) (s)_l (2ix)^-l.  Adds sign * (cr + i ci) * that to
 * (accr, acci), where (cr, ci) is a complex coefficient.  Also returns in
 * *mag the magnitude of x^-s/2 sum |terms| (for rounding bounds).  The
 * caller supplies x^-s (xs) and cos 2x, sin 2x, which depend on x and s
 * only, not on the coefficient. */
static void
osc_boundary(mpfr_t accr, mpfr_t acci, const mpfr_t cr, const mpfr_t ci, const mpfr_t x,
             const mpfr_t s, const mpfr_t xs_in, const mpfr_t cs, const mpfr_t sn,
             unsigned long J, int sign, mpfr_t mag, mpfr_prec_t p)
{
    mpfr_t U, V, c, t, xs, gr, gi, t1, t2, er, ei;
    unsigned long l;
    mpfr_inits2(p, U, V, c, t, xs, gr, gi, t1, t2, er, ei, (mpfr_ptr) 0);
    mpfr_set_ui(c, 1, MPFR_RNDN);
    mpfr_set_zero(U, 1);
    mpfr_set_zero(V, 1);
    mpfr_set_zero(mag, 1);
    for (l = 0; l < J; l++) {
        /* term c_l = (s)_l / (2x)^l; (-i)^l: l%4 = 0: +U, 1: -V, 2: -U, 3: +V */
        switch (l % 4) {
        case 0: mpfr_add(U, U, c, MPFR_RNDN); break;
        case 1: mpfr_sub(V, V, c, MPFR_RNDN); break;
        case 2: mpfr_sub(U, U, c, MPFR_RNDN); break;
        default: mpfr_add(V, V, c, MPFR_RNDN); break;
        }
        mpfr_abs(t, c, MPFR_RNDN);
        mpfr_add(mag, mag, t, MPFR_RNDN);
        mpfr_add_ui(t, s, l, MPFR_RNDN);
        mpfr_mul(c, c, t, MPFR_RNDN);
        mpfr_div(c, c, x, MPFR_RNDN);
        mpfr_div_2ui(c, c, 1, MPFR_RNDN);
    }
    mpfr_div_2ui(xs, xs_in, 1, MPFR_RNDN);
    mpfr_mul(mag, mag, xs, MPFR_RNDN);
    mpfr_mul(gr, V, xs, MPFR_RNDN);
    mpfr_mul(gi, U, xs, MPFR_RNDN);
    mpfr_neg(gi, gi, MPFR_RNDN);
    cmul(er, ei, cs, sn, gr, gi, t1, t2);        /* e^(2ix) G */
    cmul(t1, t2, cr, ci, er, ei, U, V);          /* coefficient * that */
    if (sign > 0) {
        mpfr_add(accr, accr, t1, MPFR_RNDN);
        mpfr_add(acci, acci, t2, MPFR_RNDN);
    } else {
        mpfr_sub(accr, accr, t1, MPFR_RNDN);
        mpfr_sub(acci, acci, t2, MPFR_RNDN);
    }
    mpfr_abs(t, cr, MPFR_RNDN);
    mpfr_abs(t1, ci, MPFR_RNDN);
    mpfr_add(t, t, t1, MPFR_RNDN);
    mpfr_mul(mag, mag, t, MPFR_RNDN);
    mpfr_clears(U, V, c, t, xs, gr, gi, t1, t2, er, ei, (mpfr_ptr) 0);
}

/* The truncated Hankel series of J_n at one X and working precision p:
 * the coefficients a_k (Kmax of them), the K terms kept in P and Q, the
 * polynomials P, Q in 1/x (pc, qc: deg + 1 each) and the coefficients of
 * P^2 + Q^2, P^2 - Q^2, -2 P Q (A, B, C: 2 deg + 1 each). */
typedef struct {
    mpfr_prec_t p;
    unsigned long Kmax, K, deg;
    mpfr_t *a, *pc, *qc, *A, *B, *C;
} hankel;

static void
hankel_clear(hankel *h)
{
    unsigned long i;
    if (h->pc) {
        for (i = 0; i <= h->deg; i++) {
            mpfr_clear(h->pc[i]);
            mpfr_clear(h->qc[i]);
        }
        for (i = 0; i <= 2 * h->deg; i++) {
            mpfr_clear(h->A[i]);
            mpfr_clear(h->B[i]);
            mpfr_clear(h->C[i]);
        }
    }
    free(h->pc); free(h->qc); free(h->A); free(h->B); free(h->C);
    if (h->a) {
        for (i = 0; i < h->Kmax; i++)
            mpfr_clear(h->a[i]);
        free(h->a);
    }
    memset(h, 0, sizeof *h);
}

/* Hankel coefficients a_k = prod_{j<=k} (4n^2 - (2j-1)^2) / (k! 8^k),
 * kept while |a_k| X^-k decreases (the series' useful range). */
static int
hankel_coefficients(hankel *h, long n, const mpfr_t X)
{
    mpfr_prec_t p = h->p;
    unsigned long i, nacoef = 8;
    mpfr_t nu4, t, t1;
    int st = ANISO_SUCCESS;

    h->a = malloc(nacoef * sizeof *h->a);
    if (!h->a)
        return aniso_error(ANISO_ENOMEM, "aniso_quad_besselj2_power: out of memory");
    mpfr_inits2(p, nu4, t, t1, (mpfr_ptr) 0);
    mpfr_set_si(nu4, 4 * n * n, MPFR_RNDN);
    mpfr_init2(h->a[0], p);
    mpfr_set_ui(h->a[0], 1, MPFR_RNDN);
    h->Kmax = 1;
    for (i = 1;; i++) {
        if (i >= nacoef) {
            mpfr_t *na = realloc(h->a, 2 * nacoef * sizeof *h->a);
            if (!na) {
                st = aniso_error(ANISO_ENOMEM, "aniso_quad_besselj2_power: out of memory");
                break;
            }
            h->a = na;
            nacoef *= 2;
        }
        mpfr_init2(h->a[i], p);
        mpfr_set_si(t, (long) (2 * i - 1) * (long) (2 * i - 1), MPFR_RNDN);
        mpfr_sub(t, nu4, t, MPFR_RNDN);
        mpfr_mul(h->a[i], h->a[i - 1], t, MPFR_RNDN);
        mpfr_div_ui(h->a[i], h->a[i], 8 * i, MPFR_RNDN);
        h->Kmax = i + 1;
        /* stop once a_i / (a_(i-1) X) >= 1 (terms grow) or far enough */
        mpfr_div(t, h->a[i], X, MPFR_RNDN);
        mpfr_abs(t, t, MPFR_RNDN);
        mpfr_abs(t1, h->a[i - 1], MPFR_RNDN);
        if ((mpfr_cmp(t, t1) >= 0 && !mpfr_zero_p(h->a[i])) || i > 4 * (unsigned long) p)
            break;
        if (mpfr_zero_p(h->a[i]))
            break;      /* half-integer order: the series terminates */
    }
    mpfr_clears(nu4, t, t1, (mpfr_ptr) 0);
    return st;
}

/* K (terms in P and Q): the smallest K >= max(1, n/2) with the truncation
 * bound scale e(X) below tgt, within the useful range.  ANISO_ENOCONV:
 * the series' smallest term is reached first (K is the last one that
 * fits; the bound stays valid but above the target). */
static int
hankel_choose_terms(hankel *h, long n, const mpfr_t mu, const mpfr_t X, const mpfr_t scale,
                    const mpfr_t tgt)
{
    unsigned long K, Kmin = (unsigned long) (n / 2) + 1;
    mpfr_t t, t1, t2, bound;
    int st = ANISO_SUCCESS;

    mpfr_inits2(h->p, t, t1, t2, bound, (mpfr_ptr) 0);
    for (K = Kmin;; K++) {
        unsigned long kp = 2 * K, kq = 2 * K + 1;
        if (kq >= h->Kmax) {
            K = K > Kmin ? K - 1 : Kmin;
            if (2 * K + 1 >= h->Kmax || mpfr_cmp_ui(mu, 2 * K) >= 0)
                st = aniso_error(ANISO_EINVAL,
                                 "aniso_quad_besselj2_power: X too small for order %ld", n);
            else
                st = ANISO_ENOCONV;
            break;
        }
        /* need 2K > mu */
        if (mpfr_cmp_ui(mu, kp) >= 0)
            continue;
        /* e(X) = |a_2K| X^-2K + |a_2K+1| X^-(2K+1) */
        mpfr_abs(t1, h->a[kp], MPFR_RNDU);
        mpfr_pow_si(t, X, -(long) kp, MPFR_RNDU);
        mpfr_mul(t1, t1, t, MPFR_RNDU);
        mpfr_abs(t2, h->a[kq], MPFR_RNDU);
        mpfr_pow_si(t, X, -(long) kq, MPFR_RNDU);
        mpfr_mul(t2, t2, t, MPFR_RNDU);
        mpfr_add(bound, t1, t2, MPFR_RNDU);
        mpfr_mul(bound, bound, scale, MPFR_RNDU);
        if (mpfr_cmp(bound, tgt) <= 0)
            break;
    }
    h->K = K;
    mpfr_clears(t, t1, t2, bound, (mpfr_ptr) 0);
    return st;
}

/* P_K, Q_K in y = 1/x (p_(2k) = (-1)^k a_2k, q_(2k+1) = (-1)^k a_(2k+1))
 * and A = P^2 + Q^2, B = P^2 - Q^2, C = -2 P Q. */
static int
hankel_square(hankel *h)
{
    mpfr_prec_t p = h->p;
    unsigned long i, j, deg = 2 * h->K + 1;
    mpfr_t t, t1, t2;

    h->pc = malloc((deg + 1) * sizeof *h->pc);
    h->qc = malloc((deg + 1) * sizeof *h->qc);
    h->A = malloc((2 * deg + 1) * sizeof *h->A);
    h->B = malloc((2 * deg + 1) * sizeof *h->B);
    h->C = malloc((2 * deg + 1) * sizeof *h->C);
    if (!h->pc || !h->qc || !h->A || !h->B || !h->C) {
        free(h->pc); free(h->qc); free(h->A); free(h->B); free(h->C);
        h->pc = h->qc = h->A = h->B = h->C = NULL;
        return aniso_error(ANISO_ENOMEM, "aniso_quad_besselj2_power: out of memory");
    }
    h->deg = deg;
    for (i = 0; i <= deg; i++) {
        mpfr_init2(h->pc[i], p);
        mpfr_init2(h->qc[i], p);
        mpfr_set_zero(h->pc[i], 1);
        mpfr_set_zero(h->qc[i], 1);
    }
    for (i = 0; i < h->K; i++) {
        mpfr_set(h->pc[2 * i], h->a[2 * i], MPFR_RNDN);
        mpfr_set(h->qc[2 * i + 1], h->a[2 * i + 1], MPFR_RNDN);
        if (i % 2) {
            mpfr_neg(h->pc[2 * i], h->pc[2 * i], MPFR_RNDN);
            mpfr_neg(h->qc[2 * i + 1], h->qc[2 * i + 1], MPFR_RNDN);
        }
    }
    for (j = 0; j <= 2 * deg; j++) {
        mpfr_init2(h->A[j], p);
        mpfr_init2(h->B[j], p);
        mpfr_init2(h->C[j], p);
        mpfr_set_zero(h->A[j], 1);
        mpfr_set_zero(h->B[j], 1);
        mpfr_set_zero(h->C[j], 1);
    }
    mpfr_inits2(p, t, t1, t2, (mpfr_ptr) 0);
    for (i = 0; i <= deg; i++)
        for (j = 0; j <= deg; j++) {
            mpfr_mul(t, h->pc[i], h->pc[j], MPFR_RNDN);
            mpfr_mul(t1, h->qc[i], h->qc[j], MPFR_RNDN);
            mpfr_add(t2, t, t1, MPFR_RNDN);
            mpfr_add(h->A[i + j], h->A[i + j], t2, MPFR_RNDN);
            mpfr_sub(t2, t, t1, MPFR_RNDN);
            mpfr_add(h->B[i + j], h->B[i + j], t2, MPFR_RNDN);
            mpfr_mul(t, h->pc[i], h->qc[j], MPFR_RNDN);
            mpfr_mul_2ui(t, t, 1, MPFR_RNDN);
            mpfr_sub(h->C[i + j], h->C[i + j], t, MPFR_RNDN);
        }
    mpfr_clears(t, t1, t2, (mpfr_ptr) 0);
    return ANISO_SUCCESS;
}

/* x^(mu - j), j = 0 .. count - 1, at precision p, rounded to nearest (v)
 * and upward (up): the smooth part needs X^(mu - j) and Y^(mu - j), the
 * oscillating part the same powers one step on (x^-s_j = x^(mu - 1 - j))
 * and upper bounds X^(1 - s_j) = X^(mu - j) for its remainders.  One
 * mpfr_pow (its logarithm is most of the cost) instead of three per j:
 * x^mu and x^-j are formed with 32 extra bits and multiplied, so that v
 * is within about an ulp of the correctly rounded power (inside the
 * rounding allowance of the bound, 2^8 ulps per term), and up uses upward
 * rounding throughout (positive factors), so that it stays an upper
 * bound. */
typedef struct {
    unsigned long count;
    mpfr_t *v, *up;
} power_table;

static void
power_table_clear(power_table *pt)
{
    unsigned long j;
    if (pt->v)
        for (j = 0; j < pt->count; j++) {
            mpfr_clear(pt->v[j]);
            mpfr_clear(pt->up[j]);
        }
    free(pt->v);
    free(pt->up);
    pt->v = pt->up = NULL;
}

static int
power_table_init(power_table *pt, const mpfr_t x, const mpfr_t mu, unsigned long count,
                 mpfr_prec_t p)
{
    mpfr_t xm, xmu, xj, xju;
    unsigned long j;
    pt->count = count;
    pt->v = malloc(count * sizeof *pt->v);
    pt->up = malloc(count * sizeof *pt->up);
    if (!pt->v || !pt->up) {
        free(pt->v);
        free(pt->up);
        pt->v = pt->up = NULL;
        return aniso_error(ANISO_ENOMEM, "aniso_quad_besselj2_power: out of memory");
    }
    mpfr_inits2(p + 32, xm, xmu, xj, xju, (mpfr_ptr) 0);
    mpfr_pow(xm, x, mu, MPFR_RNDN);
    mpfr_set(xmu, xm, MPFR_RNDN);
    mpfr_nextabove(xmu);                 /* >= x^mu: xm is within half an ulp */
    mpfr_set_ui(xj, 1, MPFR_RNDN);
    mpfr_set_ui(xju, 1, MPFR_RNDN);
    for (j = 0; j < count; j++) {
        mpfr_init2(pt->v[j], p);
        mpfr_init2(pt->up[j], p);
        if (j) {
            mpfr_div(xj, xj, x, MPFR_RNDN);
            mpfr_div(xju, xju, x, MPFR_RNDU);
        }
        mpfr_mul(pt->v[j], xm, xj, MPFR_RNDN);
        mpfr_mul(pt->up[j], xmu, xju, MPFR_RNDU);
    }
    mpfr_clears(xm, xmu, xj, xju, (mpfr_ptr) 0);
    return ANISO_SUCCESS;
}

static mpfr_srcptr
power_at(const power_table *pt, unsigned long j)
{
    return pt->v[j];
}

/* Non-oscillating part: sum_j A_j int_X^Y x^(mu-1-j) dx into sum, the sum
 * of the terms' magnitudes into mag (both before the factor 1/pi). */
static void
smooth_part(const hankel *h, const mpfr_t mu, const mpfr_t X, const mpfr_t Y, int yinf,
            power_table *px, power_table *py, mpfr_t sum, mpfr_t mag)
{
    mpfr_t s, t, t2;
    unsigned long j;
    mpfr_inits2(h->p, s, t, t2, (mpfr_ptr) 0);
    mpfr_set_zero(sum, 1);
    mpfr_set_zero(mag, 1);
    for (j = 0; j <= 2 * h->deg; j++) {
        if (mpfr_zero_p(h->A[j]))
            continue;
        mpfr_sub_ui(s, mu, j, MPFR_RNDN);        /* exponent + 1 = mu - j */
        if (mpfr_zero_p(s)) {
            mpfr_div(t, Y, X, MPFR_RNDN);
            mpfr_log(t, t, MPFR_RNDN);
        } else {
            if (yinf)
                mpfr_set_zero(t2, 1);
            else
                mpfr_set(t2, power_at(py, j), MPFR_RNDN);
            mpfr_sub(t, t2, power_at(px, j), MPFR_RNDN);
            mpfr_div(t, t, s, MPFR_RNDN);
        }
        mpfr_mul(t, t, h->A[j], MPFR_RNDN);
        mpfr_add(sum, sum, t, MPFR_RNDN);
        mpfr_abs(t, t, MPFR_RNDN);
        mpfr_add(mag, mag, t, MPFR_RNDN);
    }
    mpfr_clears(s, t, t2, (mpfr_ptr) 0);
}

/* The number J of integration-by-parts terms for I_j = int x^-s e^(2ix)
 * (s = sj, coefficient cr + i ci): grow J while the remainder bound
 * |(s)_J| / 2^J X^(1-s-J) / (s+J-1) (|cr| + |ci|) shrinks and exceeds
 * tgt / nterms.  rem receives the bound; ANISO_ENOCONV when the smallest
 * term is reached first (rem still valid). */
static int
parts_terms(const mpfr_t sj, const mpfr_t cr, const mpfr_t ci, const mpfr_t X,
            const mpfr_t xs1, const mpfr_t tgt, unsigned long nterms, mpfr_prec_t p,
            unsigned long *Jout, mpfr_t rem)
{
    mpfr_t c, t, t1, t2, cm;
    unsigned long J;
    int st = ANISO_SUCCESS;

    mpfr_inits2(p, c, t, t1, t2, cm, (mpfr_ptr) 0);
    mpfr_set_ui(c, 1, MPFR_RNDN);   /* |(s)_J| / (2X)^J */
    /* |cr| + |ci| (and xs1 >= X^(1-s)) do not depend on J */
    mpfr_abs(t1, cr, MPFR_RNDU);
    mpfr_abs(t2, ci, MPFR_RNDU);
    mpfr_add(cm, t1, t2, MPFR_RNDU);
    for (J = 1;; J++) {
        mpfr_add_ui(t, sj, J - 1, MPFR_RNDN);
        mpfr_mul(c, c, t, MPFR_RNDN);
        mpfr_div(c, c, X, MPFR_RNDN);
        mpfr_div_2ui(c, c, 1, MPFR_RNDN);
        mpfr_abs(c, c, MPFR_RNDN);
        /* rem = c X^(1-s) / (s+J-1), valid when s+J-1 > 0 */
        mpfr_add_ui(t, sj, J - 1, MPFR_RNDN);
        if (mpfr_sgn(t) <= 0)
            continue;
        mpfr_mul(rem, c, xs1, MPFR_RNDU);
        mpfr_div(rem, rem, t, MPFR_RNDU);
        mpfr_mul(rem, rem, cm, MPFR_RNDU);
        mpfr_mul_ui(t2, rem, nterms, MPFR_RNDU);
        if (mpfr_cmp(t2, tgt) <= 0)
            break;
        /* stop at the smallest term: the next factor (s+J)/(2X) >= 1 */
        mpfr_add_ui(t, sj, J, MPFR_RNDN);
        mpfr_div(t, t, X, MPFR_RNDN);
        mpfr_abs(t, t, MPFR_RNDN);
        if (mpfr_cmp_ui(t, 2) >= 0 || J > 8 * (unsigned long) p) {
            st = ANISO_ENOCONV;
            break;
        }
    }
    *Jout = J;
    mpfr_clears(c, t, t1, t2, cm, (mpfr_ptr) 0);
    return st;
}

/* Oscillating part: sum_j (B_j - i C_j) e^(-i phi) I_j, I_j = int_X^Y
 * x^(-s_j) e^(2ix) dx, s_j = j + 1 - mu, added to (accr, acci); the
 * integration-by-parts remainders into bound, the magnitudes into mag
 * (all before the factor 1/pi).  Returns ANISO_ENOCONV as parts_terms. */
static int
oscillating_part(const hankel *h, long n, const mpfr_t mu, const mpfr_t X, const mpfr_t Y,
                 int yinf, const mpfr_t tgt, power_table *px, power_table *py, mpfr_t accr,
                 mpfr_t acci, mpfr_t bound, mpfr_t mag)
{
    mpfr_prec_t p = h->p;
    mpfr_t t, t1, t2, phr, phi, cr, ci, csx, snx, csy, sny, rem, sj;
    unsigned long j, J;
    int st = ANISO_SUCCESS;

    mpfr_inits2(p, t, t1, t2, phr, phi, cr, ci, csx, snx, csy, sny, rem, sj, (mpfr_ptr) 0);
    mpfr_const_pi(t, MPFR_RNDN);
    mpfr_mul_d(t, t, (double) n + 0.5, MPFR_RNDN);
    mpfr_sin_cos(phi, phr, t, MPFR_RNDN);
    mpfr_neg(phi, phi, MPFR_RNDN);               /* e^(-i phi) */
    /* e^(2ix) at both ends (2x rounded to p bits, as before) */
    mpfr_mul_2ui(t, X, 1, MPFR_RNDN);
    mpfr_sin_cos(snx, csx, t, MPFR_RNDN);
    if (!yinf) {
        mpfr_mul_2ui(t, Y, 1, MPFR_RNDN);
        mpfr_sin_cos(sny, csy, t, MPFR_RNDN);
    }
    mpfr_set_zero(accr, 1);
    mpfr_set_zero(acci, 1);
    mpfr_set_zero(bound, 1);
    for (j = 0; j <= 2 * h->deg; j++) {
        if (mpfr_zero_p(h->B[j]) && mpfr_zero_p(h->C[j]))
            continue;
        mpfr_neg(t1, h->C[j], MPFR_RNDN);
        cmul(cr, ci, h->B[j], t1, phr, phi, t, t2);
        mpfr_ui_sub(sj, j + 1, mu, MPFR_RNDN);
        if (parts_terms(sj, cr, ci, X, px->up[j], tgt, 2 * h->deg + 1, p, &J, rem)
            == ANISO_ENOCONV)
            st = ANISO_ENOCONV;
        mpfr_add(bound, bound, rem, MPFR_RNDU);
        if (!yinf) {
            osc_boundary(accr, acci, cr, ci, Y, sj, power_at(py, j + 1), csy, sny, J, +1, t,
                         p);
            mpfr_add(mag, mag, t, MPFR_RNDN);
        }
        osc_boundary(accr, acci, cr, ci, X, sj, power_at(px, j + 1), csx, snx, J, -1, t, p);
        mpfr_add(mag, mag, t, MPFR_RNDN);
    }
    mpfr_clears(t, t1, t2, phr, phi, cr, ci, csx, snx, csy, sny, rem, sj, (mpfr_ptr) 0);
    return st;
}

/* Hankel truncation: (2/pi) (2 M_X + e(X)) [|a_2K| X^(mu-2K)/(2K-mu) +
 * |a_2K+1| X^(mu-1-2K)/(2K+1-mu)], M_X = sum |p_j| X^-j + |q_j| X^-j,
 * added to bound. */
static void
truncation_bound(const hankel *h, const mpfr_t mu, const mpfr_t X, mpfr_t bound)
{
    mpfr_t MX, eX, h1, h2, t, t1, t2;
    unsigned long i, K = h->K;
    mpfr_inits2(h->p, MX, eX, h1, h2, t, t1, t2, (mpfr_ptr) 0);
    mpfr_set_zero(MX, 1);
    for (i = 0; i <= h->deg; i++) {
        mpfr_pow_si(t, X, -(long) i, MPFR_RNDU);
        mpfr_abs(t1, h->pc[i], MPFR_RNDU);
        mpfr_abs(t2, h->qc[i], MPFR_RNDU);
        mpfr_add(t1, t1, t2, MPFR_RNDU);
        mpfr_mul(t1, t1, t, MPFR_RNDU);
        mpfr_add(MX, MX, t1, MPFR_RNDU);
    }
    mpfr_abs(h1, h->a[2 * K], MPFR_RNDU);
    mpfr_pow_si(t, X, -(long) (2 * K), MPFR_RNDU);
    mpfr_mul(h1, h1, t, MPFR_RNDU);
    mpfr_abs(h2, h->a[2 * K + 1], MPFR_RNDU);
    mpfr_pow_si(t, X, -(long) (2 * K + 1), MPFR_RNDU);
    mpfr_mul(h2, h2, t, MPFR_RNDU);
    mpfr_add(eX, h1, h2, MPFR_RNDU);
    /* h1 X^mu / (2K - mu) + h2 X^mu / (2K + 1 - mu) */
    mpfr_pow(t, X, mu, MPFR_RNDU);
    mpfr_mul(h1, h1, t, MPFR_RNDU);
    mpfr_mul(h2, h2, t, MPFR_RNDU);
    mpfr_ui_sub(t1, 2 * K, mu, MPFR_RNDD);
    mpfr_div(h1, h1, t1, MPFR_RNDU);
    mpfr_ui_sub(t1, 2 * K + 1, mu, MPFR_RNDD);
    mpfr_div(h2, h2, t1, MPFR_RNDU);
    mpfr_add(h1, h1, h2, MPFR_RNDU);
    mpfr_mul_2ui(MX, MX, 1, MPFR_RNDU);
    mpfr_add(MX, MX, eX, MPFR_RNDU);
    mpfr_mul(h1, h1, MX, MPFR_RNDU);
    mpfr_mul_2ui(h1, h1, 1, MPFR_RNDU);
    mpfr_const_pi(t, MPFR_RNDD);
    mpfr_div(h1, h1, t, MPFR_RNDU);
    mpfr_add(bound, bound, h1, MPFR_RNDU);
    mpfr_clears(MX, eX, h1, h2, t, t1, t2, (mpfr_ptr) 0);
}

int
aniso_quad_besselj2_power(mpfr_t value, mpfr_t abserr, long n, const mpfr_t mu,
                          const mpfr_t X, const mpfr_t Y)
{
    mpfr_prec_t p = mpfr_get_prec(value) + 32;
    int yinf = mpfr_inf_p(Y) && mpfr_sgn(Y) > 0, st = ANISO_SUCCESS, st2;
    hankel h;
    power_table px, py;
    mpfr_t t, sum, bound, mag, accr, acci, tgt, scale;

    if (n < 0 || !mpfr_number_p(mu) || !mpfr_number_p(X) || mpfr_cmp_ui(X, 30) < 0
        || mpfr_nan_p(Y) || mpfr_cmp(Y, X) <= 0)
        return aniso_error(ANISO_EINVAL,
                           "aniso_quad_besselj2_power: need n >= 0, 30 <= X < Y");
    if (yinf && mpfr_sgn(mu) >= 0)
        return aniso_error(ANISO_EINVAL,
                           "aniso_quad_besselj2_power: int to inf diverges for mu >= 0");

    memset(&h, 0, sizeof h);
    memset(&px, 0, sizeof px);
    memset(&py, 0, sizeof py);
    h.p = p;
    mpfr_inits2(p, t, sum, bound, mag, accr, acci, tgt, scale, (mpfr_ptr) 0);
    if ((st = hankel_coefficients(&h, n, X)))
        goto out;
    /* Target: 2^-p relative to the leading term X^(mu) / (pi |mu|) or the
     * log; we use X^mu as the scale (the integrand's size times X). */
    mpfr_pow(scale, X, mu, MPFR_RNDN);
    if (!yinf) {
        mpfr_pow(t, Y, mu, MPFR_RNDN);
        if (mpfr_cmp(t, scale) > 0)
            mpfr_set(scale, t, MPFR_RNDN);
    }
    mpfr_mul_2si(tgt, scale, -(long) p + 16, MPFR_RNDN);
    st = hankel_choose_terms(&h, n, mu, X, scale, tgt);
    if (st && st != ANISO_ENOCONV)
        goto out;
    if ((st2 = hankel_square(&h))) {
        st = st2;
        goto out;
    }
    if ((st2 = power_table_init(&px, X, mu, 2 * h.deg + 2, p))
        || (!yinf && (st2 = power_table_init(&py, Y, mu, 2 * h.deg + 2, p)))) {
        st = st2;
        goto out;
    }
    smooth_part(&h, mu, X, Y, yinf, &px, &py, sum, mag);
    if (oscillating_part(&h, n, mu, X, Y, yinf, tgt, &px, &py, accr, acci, bound, mag)
        == ANISO_ENOCONV)
        st = ANISO_ENOCONV;
    mpfr_add(sum, sum, accr, MPFR_RNDN);
    mpfr_const_pi(t, MPFR_RNDN);
    mpfr_div(sum, sum, t, MPFR_RNDN);
    mpfr_div(mag, mag, t, MPFR_RNDN);
    mpfr_div(bound, bound, t, MPFR_RNDU);
    truncation_bound(&h, mu, X, bound);
    /* Rounding: (number of terms) 2^-p' of the magnitudes summed. */
    mpfr_mul_2si(t, mag, -(long) p + 8, MPFR_RNDU);
    mpfr_mul_ui(t, t, 4 * h.deg + 8, MPFR_RNDU);
    mpfr_add(bound, bound, t, MPFR_RNDU);

    mpfr_set(value, sum, MPFR_RNDN);
    mpfr_set(abserr, bound, MPFR_RNDU);
    if (st == ANISO_ENOCONV)
        aniso_error(ANISO_ENOCONV,
                    "aniso_quad_besselj2_power: the series cannot reach %ld bits at this X",
                    (long) mpfr_get_prec(value));
out:
    power_table_clear(&px);
    power_table_clear(&py);
    hankel_clear(&h);
    mpfr_clears(t, sum, bound, mag, accr, acci, tgt, scale, (mpfr_ptr) 0);
    return st;
}
