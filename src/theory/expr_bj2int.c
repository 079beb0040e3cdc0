/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* expr_bj2int.c: ball enclosures of int_a^b x^mu J_n(x)^2 dx (see
 * expr_bj2int.h), so that besselj2int steps are certified, not sampled.
 *
 * The theorems relied on:
 *  - J_n(z) = (z/2)^n 0F1(; n + 1; -z^2/4) / n! (DLMF 10.16.9), so that
 *    x^mu J_n(x)^2 = x^(mu + 2n) 4^-n (0F1(; n + 1; -x^2/4) / n!)^2, an
 *    entire function when mu + 2n is a nonnegative integer, holomorphic
 *    for Re x > 0 otherwise; Arb's acb_hypgeom_0f1 (regularised) encloses
 *    the 0F1 / n! factor, and acb_calc_integrate the integral over a
 *    finite segment (Petras' Gauss-Legendre bounds on ellipses).
 *  - |J_n(x)| <= (x/2)^n / n! for real x >= 0, n >= 0 (DLMF 10.14.4), so
 *    0 <= int_0^e x^mu J_n^2 <= e^(mu + 2n + 1) / ((mu + 2n + 1) 4^n n!^2)
 *    when mu + 2n > -1: the piece next to the branch point 0 of a
 *    non-integer power.
 *  - |J_n(x)| <= 1 for real x (DLMF 10.14.1): the derivative of the
 *    integral in an end is the integrand there, so a wide ball of an end
 *    moves the value by at most its radius times sup |x^mu|.
 *  - Weber-Schafheitlin (DLMF 10.22.57 with mu = nu = n, lambda = -mu):
 *    int_0^inf t^-lambda J_n(t)^2 dt
 *      = Gamma(lambda) Gamma(n + (1 - lambda)/2)
 *        / (2^lambda Gamma((1 + lambda)/2)^2 Gamma(n + (1 + lambda)/2))
 *    for 0 < lambda < 2n + 1: the integral to +inf is that less the
 *    integral over (0, a).  (The MPFR evaluator instead sums zero to zero
 *    and a Hankel series, quad.c and besselj.c: the sampled check and
 *    this enclosure are independent computations.)
 */
#include <config.h>

#include <acb_calc.h>
#include <acb_hypgeom.h>

#include "../core/error.h"
#include "expr_bj2int.h"

typedef struct {
    long n;
    arb_t k;        /* the exponent mu + 2n */
    int kint;       /* ... a nonnegative integer (then the integrand is entire) */
    slong ki;
} bjf;

/* f(z) = z^(mu + 2n) (2^-n 0F1(; n + 1; -z^2/4) / n!)^2 */
static int
bj_integrand(acb_ptr res, const acb_t z, void *param, slong order, slong prec)
{
    bjf *F = param;
    acb_t w, a, t;
    acb_init(w);
    acb_init(a);
    acb_init(t);
    acb_mul(w, z, z, prec);
    acb_mul_2exp_si(w, w, -2);
    acb_neg(w, w);
    acb_set_si(a, F->n + 1);
    acb_hypgeom_0f1(t, a, w, 1, prec);
    acb_mul_2exp_si(t, t, -F->n);
    acb_mul(t, t, t, prec);
    if (F->kint)
        acb_pow_si(w, z, F->ki, prec);
    else {
        acb_set_arb(a, F->k);
        /* holomorphic only off the branch cut (order 1 asks for that) */
        acb_pow_analytic(w, z, a, order != 0, prec);
    }
    acb_mul(res, w, t, prec);
    acb_clear(w);
    acb_clear(a);
    acb_clear(t);
    return 0;
}

/* int_a^b f over a finite segment, 0 <= a < b exact. */
static int
bj_segment(arb_t out, bjf *F, const arb_t a, const arb_t b, slong prec)
{
    acb_t r, lo, hi;
    arb_t e, c;
    mag_t tol;
    acb_calc_integrate_opt_t opt;
    double bw = arf_get_d(arb_midref(b), ARF_RND_UP);
    int st = ANISO_SUCCESS, pass;
    acb_init(r);
    acb_init(lo);
    acb_init(hi);
    arb_init(e);
    arb_init(c);
    mag_init(tol);
    acb_calc_integrate_opt_init(opt);
    /* a few evaluations per oscillation of J_n^2, beyond the default for
     * smooth integrands; b is bounded by the caller */
    opt->eval_limit = 50 * prec + 1000 + (slong) (64 * bw);
    arb_zero(out);
    acb_set_arb(lo, a);
    if (!F->kint && arb_is_zero(a)) {
        /* [0, e]: 0 <= piece <= e^(k + 1) / ((k + 1) 4^n n!^2), e small
         * enough that this is below 2^-prec */
        slong j = 1;
        arb_add_ui(c, F->k, 1, prec);
        if (!arb_is_positive(c)) {
            st = aniso_error(ANISO_ENOTSUP, "besselj2int: int from 0 diverges "
                             "(mu + 2n <= -1)");
            goto out;
        }
        do {
            arb_set_ui(e, 1);
            arb_mul_2exp_si(e, e, -j);
            arb_min(e, e, b, prec);
            arb_pow(acb_realref(r), e, c, prec);
            arb_div(acb_realref(r), acb_realref(r), c, prec);
            j *= 2;
        } while (j < 4 * prec && arf_cmpabs_2exp_si(arb_midref(acb_realref(r)), -prec) > 0);
        if (arf_cmpabs_2exp_si(arb_midref(acb_realref(r)), -prec) > 0) {
            st = aniso_error(ANISO_ENOTSUP, "besselj2int: the power at 0 decays too slowly");
            goto out;
        }
        arb_fac_ui(c, (ulong) F->n, prec);
        arb_mul(c, c, c, prec);
        arb_mul_2exp_si(c, c, 2 * F->n);
        arb_div(acb_realref(r), acb_realref(r), c, prec);
        arb_union(out, out, acb_realref(r), prec);   /* [0, bound] */
        acb_set_arb(lo, e);
    }
    acb_set_arb(hi, b);
    for (pass = 0; pass < 2; pass++) {
        if (pass == 0)
            mag_set_ui_2exp_si(tol, 1, -prec);
        else {
            /* a small integral: once more, relative to it */
            arb_get_mag_lower(tol, e);
            mag_mul_2exp_si(tol, tol, -prec);
        }
        acb_calc_integrate(r, bj_integrand, F, lo, hi, prec, tol, opt, prec);
        arb_set(e, acb_realref(r));
        if (arb_contains_zero(e) || arb_rel_accuracy_bits(e) >= prec - 16)
            break;
    }
    if (!arb_is_finite(e))
        st = aniso_error(ANISO_ENOCONV, "besselj2int: Arb's integration did not converge");
    arb_add(out, out, e, prec);
out:
    acb_clear(r);
    acb_clear(lo);
    acb_clear(hi);
    arb_clear(e);
    arb_clear(c);
    mag_clear(tol);
    return st;
}

/* Weber-Schafheitlin: int_0^inf x^mu J_n^2, lambda = -mu in (0, 2n + 1). */
static void
bj_weber(arb_t out, long n, const arb_t mu, slong prec)
{
    arb_t l, t, u;
    arb_init(l);
    arb_init(t);
    arb_init(u);
    arb_neg(l, mu);
    arb_gamma(out, l, prec);
    arb_sub_ui(t, l, 1, prec);
    arb_neg(t, t);
    arb_mul_2exp_si(t, t, -1);
    arb_add_si(t, t, n, prec);
    arb_gamma(t, t, prec);
    arb_mul(out, out, t, prec);
    arb_add_ui(t, l, 1, prec);
    arb_mul_2exp_si(t, t, -1);
    arb_add_si(u, t, n, prec);
    arb_gamma(u, u, prec);
    arb_gamma(t, t, prec);
    arb_mul(t, t, t, prec);
    arb_mul(t, t, u, prec);
    arb_set_ui(u, 2);
    arb_pow(u, u, l, prec);
    arb_mul(t, t, u, prec);
    arb_div(out, out, t, prec);
    arb_clear(l);
    arb_clear(t);
    arb_clear(u);
}

/* sup |x^mu| over the ball x (> 0 when mu < 0), times its radius. */
static int
bj_end_error(mag_t err, const arb_t x, const arb_t mu, slong prec)
{
    arb_t t;
    int ok;
    arb_init(t);
    arb_nonnegative_part(t, x);
    arb_pow(t, t, mu, prec);
    ok = arb_is_finite(t);
    if (ok) {
        arb_get_mag(err, t);
        mag_mul(err, err, arb_radref(x));
    }
    arb_clear(t);
    return ok;
}

int
aniso_bj2int_enclose(arb_t out, long n, const arb_t mu, const arb_t a, const arb_t b, int binf,
                     slong prec)
{
    bjf F;
    arb_t am, bm, v;
    mag_t ea, eb;
    int st = ANISO_SUCCESS;
    if (n < 0)
        n = -n;   /* J_-n = (-1)^n J_n: the same square */
    if (!arb_is_exact(mu))
        return aniso_error(ANISO_ENOCONV, "besselj2int: the power spans several values");
    if (!arb_is_finite(a) || (!binf && !arb_is_finite(b)))
        return aniso_error(ANISO_ENOTSUP, "besselj2int: an end is not finite");
    if (!arb_is_nonnegative(a) || (!binf && !arb_le(a, b)))
        return aniso_error(ANISO_ENOTSUP, "besselj2int: needs 0 <= a <= b");
    if (arf_cmpabs_2exp_si(arb_midref(binf ? a : b), 12) > 0)
        return aniso_error(ANISO_ENOTSUP, "besselj2int: an end beyond 2^12 (too many "
                           "oscillations to integrate)");
    arb_init(F.k);
    arb_init(am);
    arb_init(bm);
    arb_init(v);
    mag_init(ea);
    mag_init(eb);
    F.n = n;
    arb_add_si(F.k, mu, 2 * n, prec);
    F.kint = arb_is_int(F.k) && arb_is_nonnegative(F.k)
             && arf_cmpabs_2exp_si(arb_midref(F.k), 30) < 0;
    F.ki = F.kint ? arf_get_si(arb_midref(F.k), ARF_RND_NEAR) : 0;
    /* the ends at their midpoints; a wide ball's radius times sup |f| */
    arb_set_arf(am, arb_midref(a));
    if (!arb_is_exact(a) && !bj_end_error(ea, a, mu, prec)) {
        st = aniso_error(ANISO_ENOCONV, "besselj2int: the lower end's ball reaches 0");
        goto out;
    }
    if (!binf) {
        arb_set_arf(bm, arb_midref(b));
        if (!arb_is_exact(b) && !bj_end_error(eb, b, mu, prec)) {
            st = aniso_error(ANISO_ENOCONV, "besselj2int: the upper end's ball reaches 0");
            goto out;
        }
    }
    if (binf) {
        arb_t l;
        arb_init(l);
        arb_neg(l, mu);
        if (!arb_is_positive(l) || !(arb_sub_si(l, l, 2 * n + 1, prec), arb_is_negative(l)))
            st = aniso_error(ANISO_ENOTSUP, "besselj2int to inf needs -2n - 1 < mu < 0");
        arb_clear(l);
        if (st)
            goto out;
        bj_weber(out, n, mu, prec);
        if (!arb_is_zero(am)) {
            arb_zero(bm);
            if ((st = bj_segment(v, &F, bm, am, prec)))
                goto out;
            arb_sub(out, out, v, prec);
        }
    } else if (arb_eq(am, bm))
        arb_zero(out);
    else if ((st = bj_segment(out, &F, am, bm, prec)))
        goto out;
    arb_add_error_mag(out, ea);
    arb_add_error_mag(out, eb);
out:
    arb_clear(F.k);
    arb_clear(am);
    arb_clear(bm);
    arb_clear(v);
    mag_clear(ea);
    mag_clear(eb);
    return st;
}
