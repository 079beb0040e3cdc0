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
 * U + iV = sum_(l<J) (s)_l (2ix)^-l.  Adds sign * (cr + i ci) * that to (accr, acci), where
 * (cr, ci) is a complex coefficient.  Also returns in *mag the magnitude of
 * x^-s/2 sum |terms| (for rounding bounds). */
static void
osc_boundary(mpfr_t accr, mpfr_t acci, const mpfr_t cr, const mpfr_t ci, const mpfr_t x,
             const mpfr_t s, unsigned long J, int sign, mpfr_t mag, mpfr_prec_t p)
{
    mpfr_t U, V, c, t, xs, cs, sn, gr, gi, t1, t2, er, ei;
    unsigned long l;
    mpfr_inits2(p, U, V, c, t, xs, cs, sn, gr, gi, t1, t2, er, ei, (mpfr_ptr) 0);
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
    mpfr_neg(t, s, MPFR_RNDN);
    mpfr_pow(xs, x, t, MPFR_RNDN);
    mpfr_div_2ui(xs, xs, 1, MPFR_RNDN);
    mpfr_mul(mag, mag, xs, MPFR_RNDN);
    mpfr_mul(gr, V, xs, MPFR_RNDN);
    mpfr_mul(gi, U, xs, MPFR_RNDN);
    mpfr_neg(gi, gi, MPFR_RNDN);
    mpfr_mul_2ui(t, x, 1, MPFR_RNDN);
    mpfr_sin_cos(sn, cs, t, MPFR_RNDN);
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
    mpfr_clears(U, V, c, t, xs, cs, sn, gr, gi, t1, t2, er, ei, (mpfr_ptr) 0);
}

int
aniso_quad_besselj2_power(mpfr_t value, mpfr_t abserr, long n, const mpfr_t mu,
                          const mpfr_t X, const mpfr_t Y)
{
    mpfr_prec_t p = mpfr_get_prec(value) + 32;
    int yinf = mpfr_inf_p(Y) && mpfr_sgn(Y) > 0, st = ANISO_SUCCESS;
    unsigned long K, Kmin, Kmax = 0, i, j, deg = 0;
    mpfr_t *a = NULL, *pc = NULL, *qc = NULL, *A = NULL, *B = NULL, *C = NULL;
    mpfr_t nu4, t, t1, t2, s, sum, bound, mag, accr, acci, phr, phi, cr, ci, tgt, scale,
        lead;
    unsigned long nacoef;

    if (n < 0 || !mpfr_number_p(mu) || !mpfr_number_p(X) || mpfr_cmp_ui(X, 30) < 0
        || mpfr_nan_p(Y) || mpfr_cmp(Y, X) <= 0)
        return aniso_error(ANISO_EINVAL,
                           "aniso_quad_besselj2_power: need n >= 0, 30 <= X < Y");
    if (yinf && mpfr_sgn(mu) >= 0)
        return aniso_error(ANISO_EINVAL,
                           "aniso_quad_besselj2_power: int to inf diverges for mu >= 0");

    mpfr_inits2(p, nu4, t, t1, t2, s, sum, bound, mag, accr, acci, phr, phi, cr, ci, tgt,
                scale, lead, (mpfr_ptr) 0);
    /* Hankel coefficients a_k = prod_{j<=k} (4n^2 - (2j-1)^2) / (k! 8^k),
     * kept while |a_k| X^-k decreases (the series' useful range). */
    mpfr_set_si(nu4, 4 * n * n, MPFR_RNDN);
    nacoef = 8;
    a = malloc(nacoef * sizeof *a);
    if (!a) {
        st = aniso_error(ANISO_ENOMEM, "aniso_quad_besselj2_power: out of memory");
        goto out;
    }
    mpfr_init2(a[0], p);
    mpfr_set_ui(a[0], 1, MPFR_RNDN);
    for (i = 1;; i++) {
        if (i >= nacoef) {
            mpfr_t *na = realloc(a, 2 * nacoef * sizeof *a);
            if (!na) {
                Kmax = i;
                st = aniso_error(ANISO_ENOMEM, "aniso_quad_besselj2_power: out of memory");
                goto out;
            }
            a = na;
            nacoef *= 2;
        }
        mpfr_init2(a[i], p);
        mpfr_set_si(t, (long) (2 * i - 1) * (long) (2 * i - 1), MPFR_RNDN);
        mpfr_sub(t, nu4, t, MPFR_RNDN);
        mpfr_mul(a[i], a[i - 1], t, MPFR_RNDN);
        mpfr_div_ui(a[i], a[i], 8 * i, MPFR_RNDN);
        Kmax = i + 1;
        /* stop once a_i / (a_(i-1) X) >= 1 (terms grow) or far enough */
        mpfr_div(t, a[i], X, MPFR_RNDN);
        mpfr_abs(t, t, MPFR_RNDN);
        mpfr_abs(t1, a[i - 1], MPFR_RNDN);
        if ((mpfr_cmp(t, t1) >= 0 && !mpfr_zero_p(a[i])) || i > 4 * (unsigned long) p)
            break;
        if (mpfr_zero_p(a[i]))
            break;      /* half-integer order: the series terminates */
    }
    /* Target: 2^-p relative to the leading term X^(mu) / (pi |mu|) or the
     * log; we use X^mu as the scale (the integrand's size times X). */
    mpfr_pow(scale, X, mu, MPFR_RNDN);
    if (!yinf) {
        mpfr_pow(t, Y, mu, MPFR_RNDN);
        if (mpfr_cmp(t, scale) > 0)
            mpfr_set(scale, t, MPFR_RNDN);
    }
    mpfr_mul_2si(tgt, scale, -(long) p + 16, MPFR_RNDN);

    /* Choose K (terms in P and Q): the smallest K >= max(1, n/2) with the
     * truncation bound below tgt, within the useful range. */
    Kmin = (unsigned long) (n / 2) + 1;
    for (K = Kmin;; K++) {
        unsigned long kp = 2 * K, kq = 2 * K + 1;
        if (kq >= Kmax) {
            /* The series' smallest term is reached: keep the last K; the
             * bound is valid but above the target. */
            K = K > Kmin ? K - 1 : Kmin;
            if (2 * K + 1 >= Kmax || mpfr_cmp_ui(mu, 2 * K) >= 0) {
                st = aniso_error(ANISO_EINVAL,
                                 "aniso_quad_besselj2_power: X too small for order %ld", n);
                goto out;
            }
            st = ANISO_ENOCONV;
            break;
        }
        /* need 2K > mu */
        if (mpfr_cmp_ui(mu, kp) >= 0)
            continue;
        /* e(X) = |a_2K| X^-2K + |a_2K+1| X^-(2K+1) */
        mpfr_abs(t1, a[kp], MPFR_RNDU);
        mpfr_pow_si(t, X, -(long) kp, MPFR_RNDU);
        mpfr_mul(t1, t1, t, MPFR_RNDU);
        mpfr_abs(t2, a[kq], MPFR_RNDU);
        mpfr_pow_si(t, X, -(long) kq, MPFR_RNDU);
        mpfr_mul(t2, t2, t, MPFR_RNDU);
        mpfr_add(bound, t1, t2, MPFR_RNDU);
        mpfr_mul(bound, bound, scale, MPFR_RNDU);
        if (mpfr_cmp(bound, tgt) <= 0)
            break;
    }
    /* P_K, Q_K coefficients in y = 1/x: p_(2k) = (-1)^k a_2k, q_(2k+1) =
     * (-1)^k a_(2k+1). */
    deg = 2 * K + 1;
    pc = malloc((deg + 1) * sizeof *pc);
    qc = malloc((deg + 1) * sizeof *qc);
    A = malloc((2 * deg + 1) * sizeof *A);
    B = malloc((2 * deg + 1) * sizeof *B);
    C = malloc((2 * deg + 1) * sizeof *C);
    if (!pc || !qc || !A || !B || !C) {
        free(pc); free(qc); free(A); free(B); free(C);
        pc = qc = A = B = C = NULL;
        st = aniso_error(ANISO_ENOMEM, "aniso_quad_besselj2_power: out of memory");
        goto out;
    }
    for (i = 0; i <= deg; i++) {
        mpfr_init2(pc[i], p);
        mpfr_init2(qc[i], p);
        mpfr_set_zero(pc[i], 1);
        mpfr_set_zero(qc[i], 1);
    }
    for (i = 0; i < K; i++) {
        mpfr_set(pc[2 * i], a[2 * i], MPFR_RNDN);
        mpfr_set(qc[2 * i + 1], a[2 * i + 1], MPFR_RNDN);
        if (i % 2) {
            mpfr_neg(pc[2 * i], pc[2 * i], MPFR_RNDN);
            mpfr_neg(qc[2 * i + 1], qc[2 * i + 1], MPFR_RNDN);
        }
    }
    /* A = P^2 + Q^2, B = P^2 - Q^2, C = -2 P Q */
    for (j = 0; j <= 2 * deg; j++) {
        mpfr_init2(A[j], p);
        mpfr_init2(B[j], p);
        mpfr_init2(C[j], p);
        mpfr_set_zero(A[j], 1);
        mpfr_set_zero(B[j], 1);
        mpfr_set_zero(C[j], 1);
    }
    for (i = 0; i <= deg; i++)
        for (j = 0; j <= deg; j++) {
            mpfr_mul(t, pc[i], pc[j], MPFR_RNDN);
            mpfr_mul(t1, qc[i], qc[j], MPFR_RNDN);
            mpfr_add(t2, t, t1, MPFR_RNDN);
            mpfr_add(A[i + j], A[i + j], t2, MPFR_RNDN);
            mpfr_sub(t2, t, t1, MPFR_RNDN);
            mpfr_add(B[i + j], B[i + j], t2, MPFR_RNDN);
            mpfr_mul(t, pc[i], qc[j], MPFR_RNDN);
            mpfr_mul_2ui(t, t, 1, MPFR_RNDN);
            mpfr_sub(C[i + j], C[i + j], t, MPFR_RNDN);
        }

    /* Non-oscillating part: (1/pi) sum_j A_j int_X^Y x^(mu-1-j) dx. */
    mpfr_set_zero(sum, 1);
    mpfr_set_zero(mag, 1);
    for (j = 0; j <= 2 * deg; j++) {
        if (mpfr_zero_p(A[j]))
            continue;
        mpfr_sub_ui(s, mu, j, MPFR_RNDN);        /* exponent + 1 = mu - j */
        if (mpfr_zero_p(s)) {
            mpfr_div(t, Y, X, MPFR_RNDN);
            mpfr_log(t, t, MPFR_RNDN);
        } else {
            mpfr_pow(t1, X, s, MPFR_RNDN);
            if (yinf)
                mpfr_set_zero(t2, 1);
            else
                mpfr_pow(t2, Y, s, MPFR_RNDN);
            mpfr_sub(t, t2, t1, MPFR_RNDN);
            mpfr_div(t, t, s, MPFR_RNDN);
        }
        mpfr_mul(t, t, A[j], MPFR_RNDN);
        mpfr_add(sum, sum, t, MPFR_RNDN);
        mpfr_abs(t, t, MPFR_RNDN);
        mpfr_add(mag, mag, t, MPFR_RNDN);
    }
    mpfr_set(lead, sum, MPFR_RNDN);

    /* Oscillating part: Re( sum_j (B_j - i C_j) e^(-i phi) I_j ) / pi,
     * I_j = int_X^Y x^(-s_j) e^(2ix) dx, s_j = j + 1 - mu. */
    mpfr_const_pi(t, MPFR_RNDN);
    mpfr_mul_d(t, t, (double) n + 0.5, MPFR_RNDN);
    mpfr_sin_cos(phi, phr, t, MPFR_RNDN);
    mpfr_neg(phi, phi, MPFR_RNDN);               /* e^(-i phi) */
    mpfr_set_zero(accr, 1);
    mpfr_set_zero(acci, 1);
    mpfr_set_zero(bound, 1);
    for (j = 0; j <= 2 * deg; j++) {
        unsigned long J;
        mpfr_t rem, c, sj;
        if (mpfr_zero_p(B[j]) && mpfr_zero_p(C[j]))
            continue;
        mpfr_inits2(p, rem, c, sj, (mpfr_ptr) 0);
        mpfr_neg(t1, C[j], MPFR_RNDN);
        cmul(cr, ci, B[j], t1, phr, phi, t, t2);
        mpfr_ui_sub(sj, j + 1, mu, MPFR_RNDN);
        /* J: grow while the remainder bound |(s)_J| / 2^J X^(1-s-J) / (s+J-1)
         * shrinks and exceeds tgt/(number of terms). */
        mpfr_set_ui(c, 1, MPFR_RNDN);   /* |(s)_J| / (2X)^J */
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
            mpfr_ui_sub(t1, 1, sj, MPFR_RNDN);
            mpfr_pow(t1, X, t1, MPFR_RNDU);
            mpfr_mul(rem, c, t1, MPFR_RNDU);
            mpfr_div(rem, rem, t, MPFR_RNDU);
            mpfr_abs(t1, cr, MPFR_RNDU);
            mpfr_abs(t2, ci, MPFR_RNDU);
            mpfr_add(t1, t1, t2, MPFR_RNDU);
            mpfr_mul(rem, rem, t1, MPFR_RNDU);
            mpfr_mul_ui(t2, rem, 2 * deg + 1, MPFR_RNDU);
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
        mpfr_add(bound, bound, rem, MPFR_RNDU);
        if (!yinf) {
            osc_boundary(accr, acci, cr, ci, Y, sj, J, +1, t, p);
            mpfr_add(mag, mag, t, MPFR_RNDN);
        }
        osc_boundary(accr, acci, cr, ci, X, sj, J, -1, t, p);
        mpfr_add(mag, mag, t, MPFR_RNDN);
        mpfr_clears(rem, c, sj, (mpfr_ptr) 0);
    }
    mpfr_add(sum, sum, accr, MPFR_RNDN);
    mpfr_const_pi(t, MPFR_RNDN);
    mpfr_div(sum, sum, t, MPFR_RNDN);
    mpfr_div(mag, mag, t, MPFR_RNDN);
    mpfr_div(bound, bound, t, MPFR_RNDU);

    /* Hankel truncation: (2/pi) (2 M_X + e(X)) [|a_2K| X^(mu-2K)/(2K-mu) +
     * |a_2K+1| X^(mu-1-2K)/(2K+1-mu)], M_X = sum |p_j| X^-j + |q_j| X^-j. */
    {
        mpfr_t MX, eX, h1, h2;
        mpfr_inits2(p, MX, eX, h1, h2, (mpfr_ptr) 0);
        mpfr_set_zero(MX, 1);
        for (i = 0; i <= deg; i++) {
            mpfr_pow_si(t, X, -(long) i, MPFR_RNDU);
            mpfr_abs(t1, pc[i], MPFR_RNDU);
            mpfr_abs(t2, qc[i], MPFR_RNDU);
            mpfr_add(t1, t1, t2, MPFR_RNDU);
            mpfr_mul(t1, t1, t, MPFR_RNDU);
            mpfr_add(MX, MX, t1, MPFR_RNDU);
        }
        mpfr_abs(h1, a[2 * K], MPFR_RNDU);
        mpfr_pow_si(t, X, -(long) (2 * K), MPFR_RNDU);
        mpfr_mul(h1, h1, t, MPFR_RNDU);
        mpfr_abs(h2, a[2 * K + 1], MPFR_RNDU);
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
        mpfr_clears(MX, eX, h1, h2, (mpfr_ptr) 0);
    }
    /* Rounding: (number of terms) 2^-p' of the magnitudes summed. */
    mpfr_mul_2si(t, mag, -(long) p + 8, MPFR_RNDU);
    mpfr_mul_ui(t, t, 4 * deg + 8, MPFR_RNDU);
    mpfr_add(bound, bound, t, MPFR_RNDU);

    mpfr_set(value, sum, MPFR_RNDN);
    mpfr_set(abserr, bound, MPFR_RNDU);
    (void) lead;
    if (st == ANISO_ENOCONV)
        aniso_error(ANISO_ENOCONV,
                    "aniso_quad_besselj2_power: the series cannot reach %ld bits at this X",
                    (long) mpfr_get_prec(value));
out:
    if (pc) {
        for (i = 0; i <= deg; i++) {
            mpfr_clear(pc[i]);
            mpfr_clear(qc[i]);
        }
        for (j = 0; j <= 2 * deg; j++) {
            mpfr_clear(A[j]);
            mpfr_clear(B[j]);
            mpfr_clear(C[j]);
        }
    }
    free(pc); free(qc); free(A); free(B); free(C);
    if (a) {
        for (i = 0; i < Kmax; i++)
            mpfr_clear(a[i]);
        free(a);
    }
    mpfr_clears(nu4, t, t1, t2, s, sum, bound, mag, accr, acci, phr, phi, cr, ci, tgt, scale,
                lead, (mpfr_ptr) 0);
    return st;
}
