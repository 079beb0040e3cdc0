/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_quad.c: the MPFR double-exponential quadrature against integrals
 * with known values (60 digits at 256 bits), the error estimate against the
 * true error, precision raising, the oscillatory method, Bessel zeros and
 * the Hankel series, and GSL's QAG/QAGIU in double. */
#include <config.h>

#include <check.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>

#include "core/error.h"
#include "theory/quad.h"

/* |r.value - exact| in a fresh variable. */
static double
true_error(const aniso_quad_result *r, const mpfr_t exact, mpfr_t err_out)
{
    mpfr_set_prec(err_out, 512);
    mpfr_sub(err_out, r->value, exact, MPFR_RNDN);
    mpfr_abs(err_out, err_out, MPFR_RNDN);
    return mpfr_get_d(err_out, MPFR_RNDU);
}

static int
f_log(mpfr_t y, const mpfr_t x, void *p)
{
    (void) p;
    mpfr_log(y, x, MPFR_RNDN);
    return ANISO_SUCCESS;
}

static int
f_gauss(mpfr_t y, const mpfr_t x, void *p)
{
    (void) p;
    mpfr_sqr(y, x, MPFR_RNDN);
    mpfr_neg(y, y, MPFR_RNDN);
    mpfr_exp(y, y, MPFR_RNDN);
    return ANISO_SUCCESS;
}

static int
f_j1sq_over_x(mpfr_t y, const mpfr_t x, void *p)
{
    (void) p;
    mpfr_j1(y, x, MPFR_RNDN);
    mpfr_sqr(y, y, MPFR_RNDN);
    mpfr_div(y, y, x, MPFR_RNDN);
    return ANISO_SUCCESS;
}

/* 60 digits at 256 bits: int_0^1 log x = -1, an endpoint singularity. */
START_TEST(test_log_60_digits)
{
    aniso_quad_options o;
    aniso_quad_result r;
    mpfr_t exact, e;
    double te;
    aniso_quad_options_default(&o);
    o.epsrel = 1e-60;
    o.prec = 256;
    /* MPFR's log is correctly rounded, so one pass at 256 bits may trust
     * it (confirm = 0): 60 digits at 256 bits */
    o.confirm = 0;
    aniso_quad_result_init(&r);
    mpfr_inits2(512, exact, e, (mpfr_ptr) 0);
    mpfr_set_si(exact, -1, MPFR_RNDN);
    ck_assert_int_eq(aniso_quad_integrate_d(f_log, NULL, 0, 1, 0, NULL, &o, NULL, &r), 0);
    te = true_error(&r, exact, e);
    /* the asked accuracy, and the estimate bounds the true error */
    ck_assert_msg(te <= 1e-60, "true error %g", te);
    ck_assert_msg(te <= aniso_quad_result_err_d(&r), "estimate %g below true error %g",
                  aniso_quad_result_err_d(&r), te);
    ck_assert(aniso_quad_result_err_d(&r) <= 1e-60);
    ck_assert_int_eq(r.prec, 256);
    ck_assert_int_eq(r.passes, 1);
    ck_assert_int_ge(aniso_quad_result_digits(&r), 60);
    /* with the default confirmation: a second pass at 384 bits agrees */
    o.confirm = 1;
    ck_assert_int_eq(aniso_quad_integrate_d(f_log, NULL, 0, 1, 0, NULL, &o, NULL, &r), 0);
    ck_assert_int_eq(r.passes, 2);
    ck_assert(true_error(&r, exact, e) <= 1e-60);
    ck_assert(true_error(&r, exact, e) <= aniso_quad_result_err_d(&r));
    mpfr_clears(exact, e, (mpfr_ptr) 0);
    aniso_quad_result_clear(&r);
}
END_TEST

/* int_0^inf exp(-x^2) = sqrt(pi)/2 by the exp-sinh rule. */
START_TEST(test_gauss_60_digits)
{
    aniso_quad_options o;
    aniso_quad_result r;
    mpfr_t exact, e;
    double te;
    aniso_quad_options_default(&o);
    o.epsrel = 1e-60;
    o.prec = 256;
    o.confirm = 0;      /* exp is correctly rounded: one pass at 256 bits */
    aniso_quad_result_init(&r);
    mpfr_inits2(512, exact, e, (mpfr_ptr) 0);
    mpfr_const_pi(exact, MPFR_RNDN);
    mpfr_sqrt(exact, exact, MPFR_RNDN);
    mpfr_div_2ui(exact, exact, 1, MPFR_RNDN);
    ck_assert_int_eq(aniso_quad_integrate_d(f_gauss, NULL, 0, INFINITY, 0, NULL, &o, NULL, &r),
                     0);
    te = true_error(&r, exact, e);
    ck_assert_msg(te <= 1e-60, "true error %g", te);
    ck_assert(te <= aniso_quad_result_err_d(&r));
    mpfr_clears(exact, e, (mpfr_ptr) 0);
    aniso_quad_result_clear(&r);
}
END_TEST

/* int_0^inf J_1(x)^2 / x dx = 1/2 through the oscillatory method: zero to
 * zero of J_1, then the Hankel tail (plain tanh-sinh cannot do this). */
START_TEST(test_besselj1sq_oscillatory)
{
    aniso_quad_options o;
    aniso_quad_result r;
    aniso_quad_besselj2_params bp = { 1, -1.0 };
    long n = 1;
    mpfr_t a, exact, e;
    double te;
    aniso_quad_options_default(&o);
    o.epsrel = 1e-60;
    o.prec = 256;
    o.confirm = 0;      /* mpfr_j1 is correctly rounded: one pass at 256 bits */
    aniso_quad_result_init(&r);
    mpfr_inits2(512, a, exact, e, (mpfr_ptr) 0);
    mpfr_set_zero(a, 1);
    mpfr_set_d(exact, 0.5, MPFR_RNDN);
    ck_assert_int_eq(aniso_quad_oscillatory(f_j1sq_over_x, NULL, a, aniso_quad_besselj_zero_fn,
                                            &n, 0, aniso_quad_besselj2_tail, &bp, &o, NULL,
                                            &r), 0);
    te = true_error(&r, exact, e);
    ck_assert_msg(te <= 1e-60, "true error %g", te);
    ck_assert(te <= aniso_quad_result_err_d(&r));
    /* the same through the one-call form */
    {
        mpfr_t mu, lo, hi;
        mpfr_inits2(64, mu, lo, hi, (mpfr_ptr) 0);
        mpfr_set_si(mu, -1, MPFR_RNDN);
        mpfr_set_zero(lo, 1);
        mpfr_set_inf(hi, 1);
        ck_assert_int_eq(aniso_quad_besselj2_integral(1, mu, lo, hi, &o, NULL, &r), 0);
        te = true_error(&r, exact, e);
        ck_assert_msg(te <= 1e-60, "true error %g", te);
        ck_assert(te <= aniso_quad_result_err_d(&r));
        mpfr_clears(mu, lo, hi, (mpfr_ptr) 0);
    }
    mpfr_clears(a, exact, e, (mpfr_ptr) 0);
    aniso_quad_result_clear(&r);
}
END_TEST

/* Weber-Schafheitlin: int_0^inf J_n(t)^2 t^-l dt = Gamma(l) Gamma(n + (1-l)/2)
 * / (2^l Gamma((1+l)/2)^2 Gamma(n + (1+l)/2)) (DLMF 10.22.57 with mu = nu). */
static void
weber(mpfr_t out, long n, double l)
{
    mpfr_t a, b;
    mpfr_inits2(mpfr_get_prec(out), a, b, (mpfr_ptr) 0);
    mpfr_set_d(a, l, MPFR_RNDN);
    mpfr_gamma(out, a, MPFR_RNDN);
    mpfr_set_d(a, (double) n + (1 - l) / 2, MPFR_RNDN);
    mpfr_gamma(a, a, MPFR_RNDN);
    mpfr_mul(out, out, a, MPFR_RNDN);
    mpfr_set_d(a, (1 + l) / 2, MPFR_RNDN);
    mpfr_gamma(a, a, MPFR_RNDN);
    mpfr_sqr(a, a, MPFR_RNDN);
    mpfr_div(out, out, a, MPFR_RNDN);
    mpfr_set_d(a, (double) n + (1 + l) / 2, MPFR_RNDN);
    mpfr_gamma(a, a, MPFR_RNDN);
    mpfr_div(out, out, a, MPFR_RNDN);
    mpfr_set_ui(a, 2, MPFR_RNDN);
    mpfr_set_d(b, l, MPFR_RNDN);
    mpfr_pow(a, a, b, MPFR_RNDN);
    mpfr_div(out, out, a, MPFR_RNDN);
    mpfr_clears(a, b, (mpfr_ptr) 0);
}

START_TEST(test_besselj2_weber)
{
    /* orders and powers chosen to exercise a singular end (n = 0, l = 1/2:
     * t^-1/2 at 0) and a fast decay (l = 5/2); 30 digits at 128 bits */
    static const long ns[] = { 0, 2, 1 };
    static const double ls[] = { 0.5, 1.5, 2.5 };
    aniso_quad_options o;
    aniso_quad_result r;
    mpfr_t mu, lo, hi, exact, e;
    int i;
    aniso_quad_options_default(&o);
    o.epsrel = 1e-30;
    o.confirm = 0;
    aniso_quad_result_init(&r);
    mpfr_inits2(256, mu, lo, hi, exact, e, (mpfr_ptr) 0);
    for (i = 0; i < 3; i++) {
        double te;
        mpfr_set_d(mu, -ls[i], MPFR_RNDN);
        mpfr_set_zero(lo, 1);
        mpfr_set_inf(hi, 1);
        ck_assert_int_eq(aniso_quad_besselj2_integral(ns[i], mu, lo, hi, &o, NULL, &r), 0);
        weber(exact, ns[i], ls[i]);
        te = true_error(&r, exact, e);
        ck_assert_msg(te <= 1e-30 * mpfr_get_d(exact, MPFR_RNDN), "n=%ld l=%g: error %g", ns[i],
                      ls[i], te);
        ck_assert_msg(te <= aniso_quad_result_err_d(&r), "n=%ld: estimate below the error",
                      ns[i]);
    }
    mpfr_clears(mu, lo, hi, exact, e, (mpfr_ptr) 0);
    aniso_quad_result_clear(&r);
}
END_TEST

/* The Hankel-series integral over a finite range against tanh-sinh with a
 * breakpoint every unit (each piece is smooth): [60, 240] for x^-1 J_1^2
 * and [40, 120] for x^2 J_0^2 (a growing power). */
typedef struct {
    long n;
    double mu;
} bjp;

static int
f_bj(mpfr_t y, const mpfr_t x, void *p)
{
    const bjp *b = p;
    mpfr_t t;
    mpfr_init2(t, mpfr_get_prec(y));
    mpfr_jn(y, b->n, x, MPFR_RNDN);
    mpfr_sqr(y, y, MPFR_RNDN);
    mpfr_set_d(t, b->mu, MPFR_RNDN);
    mpfr_pow(t, x, t, MPFR_RNDN);
    mpfr_mul(y, y, t, MPFR_RNDN);
    mpfr_clear(t);
    return ANISO_SUCCESS;
}

START_TEST(test_hankel_finite_range)
{
    static const bjp cases[] = { { 1, -1.0 }, { 0, 2.0 } };
    static const double X[] = { 60, 40 }, Y[] = { 240, 120 };
    aniso_quad_options o;
    aniso_quad_result r;
    mpfr_t mu, x, y, v, e, d;
    double pts[600];
    int c;
    aniso_quad_options_default(&o);
    o.epsrel = 1e-40;
    o.prec = 160;
    o.confirm = 0;
    aniso_quad_result_init(&r);
    mpfr_inits2(160, mu, x, y, v, e, d, (mpfr_ptr) 0);
    for (c = 0; c < 2; c++) {
        size_t np = 0;
        double t;
        int st;
        for (t = X[c] + 1; t < Y[c]; t += 1)
            pts[np++] = t;
        ck_assert_int_eq(aniso_quad_integrate_d(f_bj, (void *) &cases[c], X[c], Y[c], np, pts,
                                                &o, NULL, &r), 0);
        mpfr_set_d(mu, cases[c].mu, MPFR_RNDN);
        mpfr_set_d(x, X[c], MPFR_RNDN);
        mpfr_set_d(y, Y[c], MPFR_RNDN);
        st = aniso_quad_besselj2_power(v, e, cases[c].n, mu, x, y);
        /* at X = 40..60 the series' smallest term is e^-2X ~ 1e-35..1e-52:
         * ANISO_ENOCONV just says 160 bits are out of reach; the bound holds */
        ck_assert(st == ANISO_SUCCESS || st == ANISO_ENOCONV);
        mpfr_sub(d, v, r.value, MPFR_RNDN);
        mpfr_abs(d, d, MPFR_RNDN);
        /* both errors: the quadrature's estimate and the series' bound */
        ck_assert_msg(mpfr_get_d(d, MPFR_RNDN)
                      <= mpfr_get_d(e, MPFR_RNDU) + aniso_quad_result_err_d(&r),
                      "case %d: |series - quadrature| = %g, bound %g", c,
                      mpfr_get_d(d, MPFR_RNDN), mpfr_get_d(e, MPFR_RNDU));
        ck_assert(mpfr_get_d(d, MPFR_RNDN) <= 1e-30 * fabs(mpfr_get_d(v, MPFR_RNDN)));
    }
    mpfr_clears(mu, x, y, v, e, d, (mpfr_ptr) 0);
    aniso_quad_result_clear(&r);
}
END_TEST

/* The error estimate bounds the true error on several integrals with
 * known values, at several tolerances. */
typedef struct {
    const char *name;
    int kind;
    double a, b;
    double exact;
} known;

static int
f_known(mpfr_t y, const mpfr_t x, void *p)
{
    const known *k = p;
    mpfr_t t;
    switch (k->kind) {
    case 0: mpfr_rec_sqrt(y, x, MPFR_RNDN); break;                  /* x^-1/2 */
    case 1: mpfr_sin(y, x, MPFR_RNDN); break;                       /* sin */
    case 2: mpfr_sqr(y, x, MPFR_RNDN); mpfr_ui_div(y, 1, y, MPFR_RNDN); break;  /* x^-2 */
    case 3:                                                         /* 1/(1+x^2) */
        mpfr_sqr(y, x, MPFR_RNDN);
        mpfr_add_ui(y, y, 1, MPFR_RNDN);
        mpfr_ui_div(y, 1, y, MPFR_RNDN);
        break;
    default:                                                        /* x^3 log x */
        mpfr_init2(t, mpfr_get_prec(y));
        mpfr_log(t, x, MPFR_RNDN);
        mpfr_pow_ui(y, x, 3, MPFR_RNDN);
        mpfr_mul(y, y, t, MPFR_RNDN);
        mpfr_clear(t);
    }
    return ANISO_SUCCESS;
}

START_TEST(test_estimate_bounds_error)
{
    static const known ks[] = {
        { "x^-1/2 on [0,1]", 0, 0, 1, 2 },
        { "sin on [0,pi]", 1, 0, M_PI, 2 },
        { "x^-2 on [1,inf)", 2, 1, INFINITY, 1 },
        { "1/(1+x^2) on [0,1]", 3, 0, 1, M_PI / 4 },
        { "x^3 log x on [0,1]", 4, 0, 1, -1.0 / 16 },
    };
    static const double eps[] = { 1e-8, 1e-20, 1e-40 };
    aniso_quad_options o;
    aniso_quad_result r;
    mpfr_t exact, e;
    size_t i, j;
    aniso_quad_result_init(&r);
    mpfr_inits2(512, exact, e, (mpfr_ptr) 0);
    for (i = 0; i < sizeof ks / sizeof ks[0]; i++)
        for (j = 0; j < 3; j++) {
            double te;
            aniso_quad_options_default(&o);
            o.epsrel = eps[j];
            ck_assert_int_eq(aniso_quad_integrate_d(f_known, (void *) &ks[i], ks[i].a, ks[i].b,
                                                    0, NULL, &o, NULL, &r), 0);
            /* exact values at 512 bits: pi/4 and 2 from MPFR, others exact */
            if (ks[i].kind == 3) {
                mpfr_const_pi(exact, MPFR_RNDN);
                mpfr_div_2ui(exact, exact, 2, MPFR_RNDN);
            } else if (ks[i].kind == 1) {
                /* the interval ends at the double nearest pi: 1 - cos(b) */
                mpfr_set_d(exact, ks[i].b, MPFR_RNDN);
                mpfr_cos(exact, exact, MPFR_RNDN);
                mpfr_ui_sub(exact, 1, exact, MPFR_RNDN);
            } else if (ks[i].kind == 4) {
                mpfr_set_si(exact, -1, MPFR_RNDN);
                mpfr_div_ui(exact, exact, 16, MPFR_RNDN);
            } else
                mpfr_set_d(exact, ks[i].exact, MPFR_RNDN);
            te = true_error(&r, exact, e);
            ck_assert_msg(te <= aniso_quad_result_err_d(&r), "%s at %g: error %g > estimate %g",
                          ks[i].name, eps[j], te, aniso_quad_result_err_d(&r));
            ck_assert_msg(aniso_quad_result_err_d(&r) <= eps[j] * fabs(ks[i].exact),
                          "%s: estimate %g misses %g", ks[i].name,
                          aniso_quad_result_err_d(&r), eps[j]);
        }
    mpfr_clears(exact, e, (mpfr_ptr) 0);
    aniso_quad_result_clear(&r);
}
END_TEST

/* Precision raising: (exp(eps x) - 1)/eps with eps = 2^-40 loses 40 bits to
 * cancellation, so a 64-bit pass sees noise at 2^-24 and a 20-digit
 * request needs about 110 bits: the loop must raise and get there. */
static int
f_cancel(mpfr_t y, const mpfr_t x, void *p)
{
    (void) p;
    mpfr_mul_2si(y, x, -40, MPFR_RNDN);
    mpfr_expm1(y, y, MPFR_RNDN);
    /* expm1 would be exact: do it the cancelling way on purpose */
    mpfr_add_ui(y, y, 1, MPFR_RNDN);
    mpfr_sub_ui(y, y, 1, MPFR_RNDN);
    mpfr_mul_2si(y, y, 40, MPFR_RNDN);
    return ANISO_SUCCESS;
}

START_TEST(test_precision_raising)
{
    aniso_quad_options o;
    aniso_quad_result r;
    mpfr_t exact, e, t;
    double te;
    aniso_quad_options_default(&o);
    o.epsrel = 1e-20;
    o.prec = 64;
    aniso_quad_result_init(&r);
    mpfr_inits2(512, exact, e, t, (mpfr_ptr) 0);
    /* exact: (e^eps - 1 - eps) / eps^2 */
    mpfr_set_ui(t, 1, MPFR_RNDN);
    mpfr_mul_2si(t, t, -40, MPFR_RNDN);
    mpfr_expm1(exact, t, MPFR_RNDN);
    mpfr_sub(exact, exact, t, MPFR_RNDN);
    mpfr_mul_2si(exact, exact, 80, MPFR_RNDN);
    ck_assert_int_eq(aniso_quad_integrate_d(f_cancel, NULL, 0, 1, 0, NULL, &o, NULL, &r), 0);
    te = true_error(&r, exact, e);
    ck_assert_msg(r.passes > 1 && r.prec > 64, "no raising: %d passes at %ld bits", r.passes,
                  (long) r.prec);
    ck_assert_msg(te <= 1e-20 * 0.5, "error %g", te);
    ck_assert(te <= aniso_quad_result_err_d(&r));
    ck_assert_int_ge(aniso_quad_result_digits(&r), 20);
    mpfr_clears(exact, e, t, (mpfr_ptr) 0);
    aniso_quad_result_clear(&r);
}
END_TEST

/* The log map: int_1^(2^200) x^-2 = 1 - 2^-200 in a few hundred nodes. */
static int
f_inv_sq(mpfr_t y, const mpfr_t x, void *p)
{
    (void) p;
    mpfr_sqr(y, x, MPFR_RNDN);
    mpfr_ui_div(y, 1, y, MPFR_RNDN);
    return ANISO_SUCCESS;
}

START_TEST(test_log_map)
{
    aniso_quad_options o;
    aniso_quad_result r;
    mpfr_t exact, e;
    aniso_quad_options_default(&o);
    o.epsrel = 1e-40;
    o.log_map = 1;
    aniso_quad_result_init(&r);
    mpfr_inits2(512, exact, e, (mpfr_ptr) 0);
    mpfr_set_ui(exact, 1, MPFR_RNDN);
    mpfr_mul_2si(exact, exact, -200, MPFR_RNDN);
    mpfr_ui_sub(exact, 1, exact, MPFR_RNDN);
    ck_assert_int_eq(aniso_quad_integrate_d(f_inv_sq, NULL, 1, ldexp(1, 200), 0, NULL, &o,
                                            NULL, &r), 0);
    ck_assert(true_error(&r, exact, e) <= 1e-40);
    ck_assert(r.neval < 4000);
    /* and below 0: int_(-2^200)^(-1) x^-2, the same value */
    ck_assert_int_eq(aniso_quad_integrate_d(f_inv_sq, NULL, -ldexp(1, 200), -1, 0, NULL, &o,
                                            NULL, &r), 0);
    ck_assert(true_error(&r, exact, e) <= 1e-40);
    mpfr_clears(exact, e, (mpfr_ptr) 0);
    aniso_quad_result_clear(&r);
}
END_TEST

/* Breakpoints: |x - 0.3| on [0, 1] with the kink as a breakpoint is exact
 * to 40 digits; (0.3^2 + 0.7^2)/2 = 0.29. */
static int
f_kink(mpfr_t y, const mpfr_t x, void *p)
{
    (void) p;
    mpfr_sub_d(y, x, 0.3, MPFR_RNDN);
    mpfr_abs(y, y, MPFR_RNDN);
    return ANISO_SUCCESS;
}

START_TEST(test_breakpoints)
{
    aniso_quad_options o;
    aniso_quad_result r;
    mpfr_t exact, e, a, b, k;
    mpfr_srcptr pts[1];
    aniso_quad_options_default(&o);
    o.epsrel = 1e-40;
    aniso_quad_result_init(&r);
    mpfr_inits2(512, exact, e, a, b, k, (mpfr_ptr) 0);
    mpfr_set_ui(a, 0, MPFR_RNDN);
    mpfr_set_ui(b, 1, MPFR_RNDN);
    mpfr_set_d(k, 0.3, MPFR_RNDN); /* the double 0.3, as the integrand uses */
    pts[0] = k;
    ck_assert_int_eq(aniso_quad_integrate(f_kink, NULL, a, b, 1, pts, &o, NULL, &r), 0);
    /* exact for the kink at k: (k^2 + (1-k)^2)/2 */
    mpfr_sqr(exact, k, MPFR_RNDN);
    mpfr_ui_sub(e, 1, k, MPFR_RNDN);
    mpfr_sqr(e, e, MPFR_RNDN);
    mpfr_add(exact, exact, e, MPFR_RNDN);
    mpfr_div_2ui(exact, exact, 1, MPFR_RNDN);
    ck_assert(true_error(&r, exact, e) <= 1e-40 * 0.29);
    mpfr_clears(exact, e, a, b, k, (mpfr_ptr) 0);
    aniso_quad_result_clear(&r);
}
END_TEST

/* Against GSL in double (QAG 61-point and QAGIU), where double suffices. */
static double
g_esin(double x, void *p)
{
    (void) p;
    return exp(sin(x)) * cos(3 * x) + x * x;
}

static int
m_esin(mpfr_t y, const mpfr_t x, void *p)
{
    mpfr_t t;
    (void) p;
    mpfr_init2(t, mpfr_get_prec(y) + 16);
    mpfr_sin(t, x, MPFR_RNDN);
    mpfr_exp(t, t, MPFR_RNDN);
    mpfr_mul_ui(y, x, 3, MPFR_RNDN);
    mpfr_cos(y, y, MPFR_RNDN);
    mpfr_mul(t, t, y, MPFR_RNDN);
    mpfr_sqr(y, x, MPFR_RNDN);
    mpfr_add(y, y, t, MPFR_RNDN);
    mpfr_clear(t);
    return ANISO_SUCCESS;
}

static double
g_decay(double x, void *p)
{
    (void) p;
    return exp(-x) / (1 + x * x);
}

static int
m_decay(mpfr_t y, const mpfr_t x, void *p)
{
    mpfr_t t;
    (void) p;
    mpfr_init2(t, mpfr_get_prec(y) + 16);
    mpfr_sqr(t, x, MPFR_RNDN);
    mpfr_add_ui(t, t, 1, MPFR_RNDN);
    mpfr_neg(y, x, MPFR_RNDN);
    mpfr_exp(y, y, MPFR_RNDN);
    mpfr_div(y, y, t, MPFR_RNDN);
    mpfr_clear(t);
    return ANISO_SUCCESS;
}

START_TEST(test_against_gsl)
{
    gsl_integration_workspace *gw = gsl_integration_workspace_alloc(1000);
    gsl_function F;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    double gv, ge;
    aniso_quad_result r;
    aniso_quad_result_init(&r);
    F.params = NULL;
    F.function = g_esin;
    ck_assert_int_eq(gsl_integration_qag(&F, 0, 2.385, 0, 1e-12, 1000, GSL_INTEG_GAUSS61, gw,
                                         &gv, &ge), GSL_SUCCESS);
    ck_assert_int_eq(aniso_quad_integrate_d(m_esin, NULL, 0, 2.385, 0, NULL, NULL, NULL, &r), 0);
    /* GSL's own error estimate plus its rounding (a few ulps) */
    ck_assert_msg(fabs(aniso_quad_result_get_d(&r) - gv) <= ge + 8 * DBL_EPSILON * fabs(gv),
                  "qag %.17g vs %.17g", gv, aniso_quad_result_get_d(&r));
    F.function = g_decay;
    ck_assert_int_eq(gsl_integration_qagiu(&F, 0, 0, 1e-12, 1000, gw, &gv, &ge), GSL_SUCCESS);
    ck_assert_int_eq(aniso_quad_integrate_d(m_decay, NULL, 0, INFINITY, 0, NULL, NULL, NULL,
                                            &r), 0);
    ck_assert_msg(fabs(aniso_quad_result_get_d(&r) - gv) <= ge + 8 * DBL_EPSILON * fabs(gv),
                  "qagiu %.17g vs %.17g", gv, aniso_quad_result_get_d(&r));
    gsl_set_error_handler(old);
    gsl_integration_workspace_free(gw);
    aniso_quad_result_clear(&r);
}
END_TEST

/* Zeros of J_0 and J_1 against GSL (double), and J_n(z) ~ 0 at 256 bits. */
START_TEST(test_bessel_zeros)
{
    mpfr_t z, j;
    unsigned long k;
    long n;
    mpfr_inits2(256, z, j, (mpfr_ptr) 0);
    for (n = 0; n <= 2; n++)
        for (k = 1; k <= 30; k += 7) {
            double g = n == 0 ? gsl_sf_bessel_zero_J0(k) : n == 1 ? gsl_sf_bessel_zero_J1(k)
                                                         : gsl_sf_bessel_zero_Jnu(2, k);
            ck_assert_int_eq(aniso_quad_besselj_zero(z, n, k), 0);
            ck_assert_msg(fabs(mpfr_get_d(z, MPFR_RNDN) - g) <= 1e-12 * g, "j_%ld,%lu", n, k);
            mpfr_jn(j, n, z, MPFR_RNDN);
            /* |J_n| <= |J_n'| |dz| with |J_n'| < 1 and dz within 2^-250 z */
            ck_assert_msg(fabs(mpfr_get_d(j, MPFR_RNDN)) <= 1e-72, "J_%ld(j_%lu) = %g", n, k,
                          mpfr_get_d(j, MPFR_RNDN));
        }
    ck_assert_int_eq(aniso_quad_besselj_zero(z, -1, 1), ANISO_EINVAL);
    ck_assert_int_eq(aniso_quad_besselj_zero(z, 1, 0), ANISO_EINVAL);
    mpfr_clears(z, j, (mpfr_ptr) 0);
}
END_TEST

/* Error paths. */
static int
f_nan(mpfr_t y, const mpfr_t x, void *p)
{
    (void) p;
    mpfr_sub_d(y, x, 0.5, MPFR_RNDN);
    mpfr_log(y, y, MPFR_RNDN);   /* NaN below 0.5 */
    return ANISO_SUCCESS;
}

static int
f_inv(mpfr_t y, const mpfr_t x, void *p)
{
    (void) p;
    mpfr_ui_div(y, 1, x, MPFR_RNDN);
    return ANISO_SUCCESS;
}

START_TEST(test_errors)
{
    aniso_quad_options o;
    aniso_quad_result r;
    double pts[2] = { 0.7, 0.2 };
    aniso_quad_result_init(&r);
    aniso_quad_options_default(&o);
    ck_assert_int_eq(aniso_quad_integrate_d(f_log, NULL, 1, 1, 0, NULL, &o, NULL, &r),
                     ANISO_EINVAL);
    ck_assert_int_eq(aniso_quad_integrate_d(f_log, NULL, 2, 1, 0, NULL, &o, NULL, &r),
                     ANISO_EINVAL);
    ck_assert_int_eq(aniso_quad_integrate_d(f_log, NULL, 0, 1, 2, pts, &o, NULL, &r),
                     ANISO_EINVAL);
    pts[0] = 1.5;
    ck_assert_int_eq(aniso_quad_integrate_d(f_log, NULL, 0, 1, 1, pts, &o, NULL, &r),
                     ANISO_EINVAL);
    ck_assert_int_eq(aniso_quad_integrate_d(f_nan, NULL, 0, 1, 0, NULL, &o, NULL, &r),
                     ANISO_EDOM);
    /* the midpoint 0.5 gives log 0 = -inf, the left half NaN */
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "integrand is"));
    o.epsrel = 0;
    ck_assert_int_eq(aniso_quad_integrate_d(f_log, NULL, 0, 1, 0, NULL, &o, NULL, &r),
                     ANISO_EINVAL);
    /* a divergent integral does not converge, and says so */
    aniso_quad_options_default(&o);
    o.epsrel = 1e-10;
    ck_assert_int_eq(aniso_quad_integrate_d(f_inv, NULL, 1, INFINITY, 0, NULL, &o, NULL, &r),
                     ANISO_ENOCONV);
    aniso_quad_result_clear(&r);
}
END_TEST

#include "testutil.h"

int
main(void)
{
    Suite *s = suite_create("quad");
    TCase *tc = tcase_create("core");

    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_log_60_digits);
    tcase_add_test(tc, test_gauss_60_digits);
    tcase_add_test(tc, test_besselj1sq_oscillatory);
    tcase_add_test(tc, test_besselj2_weber);
    tcase_add_test(tc, test_hankel_finite_range);
    tcase_add_test(tc, test_estimate_bounds_error);
    tcase_add_test(tc, test_precision_raising);
    tcase_add_test(tc, test_log_map);
    tcase_add_test(tc, test_breakpoints);
    tcase_add_test(tc, test_against_gsl);
    tcase_add_test(tc, test_bessel_zeros);
    tcase_add_test(tc, test_errors);
    suite_add_tcase(s, tc);
    return aniso_test_run(s);
}
