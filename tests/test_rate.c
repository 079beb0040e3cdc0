/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_rate.c: symbolic rates (doc/theory.md's table, row by row), their
 * combination, the fits, the numeric confirmation, and the models the
 * confirmation integrates (profiles, spectra, radial integrals against
 * closed forms). */
#include <config.h>

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"
#include "theory/model.h"
#include "theory/rate.h"

static void
check_rate(aniso_rate_class cls, long bn, long bd, unsigned d, long cn, long cd, long pn,
           long pd, int q, const char *text)
{
    aniso_rate r;
    char buf[64];
    ck_assert_int_eq(aniso_rate_predict_q(cls, bn, bd, d, cn, cd, &r), 0);
    ck_assert_msg(r.p_num == pn && r.p_den == pd && r.q == q,
                  "%s b=%ld/%ld d=%u c=%ld/%ld: got %ld/%ld q=%d, expected %ld/%ld q=%d",
                  aniso_rate_class_name(cls), bn, bd, d, cn, cd, r.p_num, r.p_den, r.q, pn, pd, q);
    ck_assert(r.exact);
    ck_assert_int_eq(aniso_rate_format(&r, buf, sizeof buf), 0);
    ck_assert_str_eq(buf, text);
}

/* doc/theory.md section 4, one direction: worst b > 1 -> 1/(N N_k), b = 1 ->
 * log N_k/(N N_k), 0 < b < 1 -> 1/(N N_k^b), b = 0 -> 1/N; best ->
 * 1/(N N_k^b).  With N_k = N^(1/2) (2-D isotropic) and N_k = N (an axis). */
START_TEST(test_theory_table)
{
    check_rate(ANISO_RATE_WORST, 2, 1, 2, 1, 2, 3, 2, 0, "N^-3/2");
    check_rate(ANISO_RATE_WORST, 1, 1, 2, 1, 2, 3, 2, 1, "N^-3/2 log N");
    check_rate(ANISO_RATE_WORST, 1, 2, 2, 1, 2, 5, 4, 0, "N^-5/4");
    check_rate(ANISO_RATE_WORST, 0, 1, 2, 1, 2, 1, 1, 0, "N^-1");
    check_rate(ANISO_RATE_BEST, 2, 1, 2, 1, 2, 2, 1, 0, "N^-2");
    check_rate(ANISO_RATE_BEST, 1, 1, 2, 1, 2, 3, 2, 0, "N^-3/2");
    check_rate(ANISO_RATE_BEST, 0, 1, 2, 1, 2, 1, 1, 0, "N^-1");
    check_rate(ANISO_RATE_WORST, 2, 1, 2, 1, 1, 2, 1, 0, "N^-2");
    check_rate(ANISO_RATE_WORST, 1, 1, 2, 1, 1, 2, 1, 1, "N^-2 log N");
    /* the isotropic (Pilleboue) rows, d = 3: N^-(1+1/d), with the log at
     * b = 1, N^-(1+b/d) below; best N^-(1+b/d) */
    check_rate(ANISO_RATE_WORST, 2, 1, 3, 1, 3, 4, 3, 0, "N^-4/3");
    check_rate(ANISO_RATE_WORST, 1, 1, 3, 1, 3, 4, 3, 1, "N^-4/3 log N");
    check_rate(ANISO_RATE_WORST, 1, 2, 3, 1, 3, 7, 6, 0, "N^-7/6");
    check_rate(ANISO_RATE_BEST, 2, 1, 3, 1, 3, 5, 3, 0, "N^-5/3");
    /* a fixed knee (c = 0) gives 1/N whatever b */
    check_rate(ANISO_RATE_BEST, 2, 1, 2, 0, 1, 1, 1, 0, "N^-1");
    /* b rational in lowest terms: 3/2 with c = 1/3 (worst, b > 1) */
    check_rate(ANISO_RATE_WORST, 6, 4, 3, 2, 6, 4, 3, 0, "N^-4/3");
}
END_TEST

START_TEST(test_predict_double)
{
    aniso_rate r;
    char buf[64];
    /* 1/3 as a double is recognised as the fraction */
    ck_assert_int_eq(aniso_rate_predict(ANISO_RATE_WORST, 2, 3, 1.0 / 3, &r), 0);
    ck_assert(r.exact && r.p_num == 4 && r.p_den == 3);
    ck_assert_int_eq(aniso_rate_predict(ANISO_RATE_BEST, 0.75, 2, 0.5, &r), 0);
    ck_assert(r.exact && r.p_num == 11 && r.p_den == 8);
    /* an irrational b: p in double, marked inexact */
    ck_assert_int_eq(aniso_rate_predict(ANISO_RATE_BEST, M_SQRT2, 2, 0.5, &r), 0);
    ck_assert(!r.exact);
    ck_assert(fabs(r.p - (1 + M_SQRT2 / 2)) < 1e-15);
    ck_assert_int_eq(aniso_rate_format(&r, buf, sizeof buf), 0);
    ck_assert_str_eq(buf, "N^-1.70711");
    /* errors */
    ck_assert_int_eq(aniso_rate_predict(ANISO_RATE_WORST, -1, 2, 0.5, &r), ANISO_EINVAL);
    ck_assert_int_eq(aniso_rate_predict(ANISO_RATE_WORST, 1, 0, 0.5, &r), ANISO_EINVAL);
    ck_assert_int_eq(aniso_rate_predict(ANISO_RATE_WORST, 1, 2, NAN, &r), ANISO_EINVAL);
    ck_assert_int_eq(aniso_rate_predict_q(ANISO_RATE_WORST, 1, 0, 2, 1, 2, &r), ANISO_EINVAL);
}
END_TEST

START_TEST(test_parse_rational)
{
    long n, d;
    aniso_rate_class c;
    ck_assert_int_eq(aniso_rate_parse_rational("0.25", &n, &d), 0);
    ck_assert(n == 1 && d == 4);
    ck_assert_int_eq(aniso_rate_parse_rational("3/2", &n, &d), 0);
    ck_assert(n == 3 && d == 2);
    ck_assert_int_eq(aniso_rate_parse_rational("6/-4", &n, &d), 0);
    ck_assert(n == -3 && d == 2);
    ck_assert_int_eq(aniso_rate_parse_rational("1e-1", &n, &d), 0);
    ck_assert(n == 1 && d == 10);
    ck_assert_int_eq(aniso_rate_parse_rational("-2", &n, &d), 0);
    ck_assert(n == -2 && d == 1);
    ck_assert_int_eq(aniso_rate_parse_rational("0.5/1.5", &n, &d), 0);
    ck_assert(n == 1 && d == 3);
    ck_assert_int_eq(aniso_rate_parse_rational("abc", &n, &d), ANISO_EINVAL);
    ck_assert_int_eq(aniso_rate_parse_rational("1/0", &n, &d), ANISO_EINVAL);
    ck_assert_int_eq(aniso_rate_parse_rational("", &n, &d), ANISO_EINVAL);
    ck_assert_int_eq(aniso_rate_parse_rational("1.2.3", &n, &d), ANISO_EINVAL);
    ck_assert_int_eq(aniso_rate_parse_rational("12345678901234567", &n, &d), ANISO_EINVAL);
    ck_assert_int_eq(aniso_rate_class_parse("Worst", &c), 0);
    ck_assert_int_eq(c, ANISO_RATE_WORST);
    ck_assert_int_eq(aniso_rate_class_parse("best", &c), 0);
    ck_assert_int_eq(c, ANISO_RATE_BEST);
    ck_assert_int_eq(aniso_rate_class_parse("typical", &c), ANISO_EINVAL);
}
END_TEST

/* Combination (supplementary Eq. 27, 28, 32, 33). */
START_TEST(test_combine)
{
    aniso_rate r;
    size_t dom;
    /* a flat cone of non-zero measure: 1/N */
    aniso_rate_direction flat[] = { { 2, 0.5, 5.0 }, { 0, 0.5, 1.28 } };
    /* the same flat direction as a line (measure 0) does not count */
    aniso_rate_direction hair[] = { { 2, 0.5, 2 * M_PI }, { 0, 1, 0 } };
    /* the smaller b is not the slower: 1/2 with c = 1 vs 4/5 with c = 1/2 */
    aniso_rate_direction inf[] = { { 0.5, 1, M_PI }, { 0.8, 0.5, M_PI } };
    /* a tie in p broken by the log */
    aniso_rate_direction tie[] = { { 2, 0.5, M_PI }, { 1, 0.5, M_PI } };
    ck_assert_int_eq(aniso_rate_combine(ANISO_RATE_WORST, 2, flat, 2, &r, &dom), 0);
    ck_assert(r.p_num == 1 && r.p_den == 1 && dom == 1);
    ck_assert_int_eq(aniso_rate_combine(ANISO_RATE_WORST, 2, hair, 2, &r, &dom), 0);
    ck_assert(r.p_num == 3 && r.p_den == 2 && dom == 0);
    ck_assert_int_eq(aniso_rate_combine(ANISO_RATE_WORST, 2, inf, 2, &r, &dom), 0);
    ck_assert(r.p_num == 7 && r.p_den == 5 && dom == 1);
    ck_assert_int_eq(aniso_rate_combine(ANISO_RATE_WORST, 2, tie, 2, &r, &dom), 0);
    ck_assert(r.p_num == 3 && r.p_den == 2 && r.q == 1 && dom == 1);
    ck_assert_int_eq(aniso_rate_combine(ANISO_RATE_BEST, 2, inf, 2, &r, &dom), 0);
    ck_assert(r.p_num == 7 && r.p_den == 5);
    ck_assert_int_eq(aniso_rate_combine(ANISO_RATE_WORST, 2, hair + 1, 1, &r, &dom),
                     ANISO_EINVAL);
}
END_TEST

/* Fits on synthetic data with known laws. */
START_TEST(test_fit)
{
    double t[13], y[13];
    aniso_rate_fit_result f[3];
    int i, q;
    /* y = ln 3 - 1.5 t + ln(t + 2.5): q = 1, c0 = 2.5 */
    for (i = 0; i < 13; i++) {
        t[i] = (100 + 25 * i) * M_LN2;
        y[i] = log(3) - 1.5 * t[i] + log(t[i] + 2.5);
    }
    ck_assert_int_eq(aniso_rate_fit_best(t, y, 13, f, &q), 0);
    ck_assert_int_eq(q, 1);
    ck_assert(fabs(f[1].s + 1.5) < 1e-9);
    ck_assert(fabs(f[1].c0 - 2.5) < 1e-4);
    ck_assert(fabs(exp(f[1].a) - 3) < 1e-6);
    /* a pure power: q = 0 wins even though q = 1 could let c0 grow */
    for (i = 0; i < 13; i++)
        y[i] = -2.25 * t[i] + 0.125;
    ck_assert_int_eq(aniso_rate_fit_best(t, y, 13, f, &q), 0);
    ck_assert_int_eq(q, 0);
    ck_assert(fabs(f[0].s + 2.25) < 1e-12);
    /* as x -> 0 (t < 0): y = 2 t, q = 0 */
    for (i = 0; i < 13; i++) {
        t[i] = -(20 + 5 * i) * M_LN2;
        y[i] = 2 * t[i] + 1.190;
    }
    ck_assert_int_eq(aniso_rate_fit_best(t, y, 13, f, &q), 0);
    ck_assert_int_eq(q, 0);
    ck_assert(fabs(f[0].s - 2) < 1e-12);
    ck_assert_int_eq(aniso_rate_fit(t, y, 2, 0, 0, 1, &f[0]), ANISO_EINVAL);
}
END_TEST

/* The numeric confirmation agrees with the symbolic rate, including near
 * b = 1 where a short log-log fit would be off. */
START_TEST(test_confirm)
{
    static const struct {
        aniso_rate_class cls;
        double b, c;
        unsigned d;
    } cases[] = {
        { ANISO_RATE_WORST, 2, 0.5, 2 }, { ANISO_RATE_WORST, 1, 0.5, 2 },
        { ANISO_RATE_WORST, 0.5, 0.5, 2 }, { ANISO_RATE_WORST, 1.05, 0.5, 2 },
        { ANISO_RATE_WORST, 0.95, 1.0 / 3, 3 }, { ANISO_RATE_BEST, 2, 0.5, 2 },
        { ANISO_RATE_BEST, 3, 1, 1 }, { ANISO_RATE_WORST, 0, 0.5, 2 },
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        aniso_rate r;
        aniso_rate_confirmation cf;
        ck_assert_int_eq(aniso_rate_predict(cases[i].cls, cases[i].b, cases[i].d, cases[i].c,
                                            &r), 0);
        ck_assert_int_eq(aniso_rate_confirm(cases[i].cls, cases[i].b, cases[i].d, cases[i].c,
                                            &r, NULL, &cf), 0);
        ck_assert_msg(cf.pass, "%s b=%g c=%g: p_fit %g (want %g), q_fit %d (want %d)",
                      aniso_rate_class_name(cases[i].cls), cases[i].b, cases[i].c,
                      cf.p_fit[r.q], r.p, cf.q_fit, r.q);
        ck_assert(cf.log2n_lo >= 100 && cf.log2n_hi > cf.log2n_lo);
        ck_assert(strstr(cf.model, "N = 2^") != NULL);
        aniso_rate_confirmation_clear(&cf);
    }
    /* the transient near b = 1 pushes the sweep further out */
    {
        aniso_rate r;
        aniso_rate_confirmation cf;
        aniso_rate_predict(ANISO_RATE_WORST, 1.05, 2, 0.5, &r);
        aniso_rate_confirm(ANISO_RATE_WORST, 1.05, 2, 0.5, &r, NULL, &cf);
        ck_assert(cf.log2n_lo >= 799);   /* 20 / (c |b - 1|) = 800 */
        aniso_rate_confirmation_clear(&cf);
    }
}
END_TEST

/* Profiles and spectra: values at known points. */
START_TEST(test_model_eval)
{
    aniso_model_profile *p;
    aniso_model_spectrum *s;
    double rho[] = { 1, 4, 16 }, val[] = { 0.01, 0.16, 1 };
    ck_assert_int_eq(aniso_model_profile_monomial(2.5, 2, 8, &p), 0);
    ck_assert(fabs(aniso_model_profile_eval_d(p, 4) - 2.5 * 0.25) < 1e-15);
    ck_assert(fabs(aniso_model_profile_eval_d(p, 100) - 2.5) < 1e-15);
    ck_assert(aniso_model_profile_eval_d(p, 0) == 0);
    aniso_model_profile_free(p);
    /* log-log table: exact at the knots, geometric at log-midpoints,
     * the first segment's law below, constant beyond the last knot */
    ck_assert_int_eq(aniso_model_profile_tabulated(rho, val, 3, &p), 0);
    ck_assert(fabs(aniso_model_profile_eval_d(p, 4) - 0.16) < 1e-15);
    ck_assert(fabs(aniso_model_profile_eval_d(p, 2) - 0.04) < 1e-15);
    ck_assert(fabs(aniso_model_profile_eval_d(p, 8) - 0.4) < 1e-15);
    ck_assert(fabs(aniso_model_profile_eval_d(p, 0.5) - 0.0025) < 1e-16);
    ck_assert(fabs(aniso_model_profile_eval_d(p, 1e6) - 1) < 1e-15);
    aniso_model_profile_free(p);
    val[1] = -1;
    ck_assert_int_eq(aniso_model_profile_tabulated(rho, val, 3, &p), ANISO_EINVAL);
    ck_assert_int_eq(aniso_model_profile_monomial(1, -1, 2, &p), ANISO_EINVAL);
    /* the knee of a sweep: rho_k = alpha a N^c; N = 2^20, c = 1/2, a = 2,
     * alpha = 1.5: rho_k = 3 * 2^10, so P_S(2^10) = (1/3)^2 */
    ck_assert_int_eq(aniso_model_profile_monomial_n(1, 2, 1.5, 2, 0.5, 20, &p), 0);
    ck_assert(fabs(aniso_model_profile_eval_d(p, 1024) - 1.0 / 9) < 1e-15);
    aniso_model_profile_free(p);
    ck_assert_int_eq(aniso_model_profile_monomial_n(1, 2, 0, 2, 0.5, 20, &p), ANISO_EINVAL);
    ck_assert_int_eq(aniso_model_spectrum_worst(1, 2, 2, &s), 0);
    ck_assert(fabs(aniso_model_spectrum_eval_d(s, 1) - 1) < 1e-15);
    ck_assert(fabs(aniso_model_spectrum_eval_d(s, 4) - 0.125) < 1e-15);
    aniso_model_spectrum_free(s);
    ck_assert_int_eq(aniso_model_spectrum_disk(0.25, &s), 0);
    /* R^2 J_1^2(2 pi R rho)/rho^2 at rho = 1: J_1(pi/2) = 0.5668240889...
     * (GSL would say the same); at 0 the limit pi^2 R^4 */
    ck_assert(fabs(aniso_model_spectrum_eval_d(s, 1) - 0.0625 * 0.56682408890587393 *
                   0.56682408890587393) < 1e-15);
    ck_assert(fabs(aniso_model_spectrum_eval_d(s, 0) - M_PI * M_PI / 256) < 1e-15);
    aniso_model_spectrum_free(s);
    ck_assert_int_eq(aniso_model_spectrum_gaussian(2, 0.5, &s), 0);
    ck_assert(fabs(aniso_model_spectrum_eval_d(s, 2) - 2 * exp(-2)) < 1e-15);
    aniso_model_spectrum_free(s);
    ck_assert(fabs(aniso_model_sphere_area(1) - 2) < 1e-15);
    ck_assert(fabs(aniso_model_sphere_area(2) - 2 * M_PI) < 1e-14);
    ck_assert(fabs(aniso_model_sphere_area(3) - 4 * M_PI) < 1e-14);
}
END_TEST

/* Radial integrals against closed forms. */
START_TEST(test_model_radial)
{
    aniso_model_profile *p;
    aniso_model_spectrum *s;
    aniso_quad_options o;
    aniso_quad_result r;
    double b = 1.5, rk = 37, rm = 1.5, want;
    unsigned d = 3;
    aniso_quad_options_default(&o);
    o.epsrel = 1e-25;
    aniso_quad_result_init(&r);
    /* worst envelope: rm^(d+1) [rm^(b-1)/((d+b) rk^b) + (rk^(b-1) - rm^(b-1))/((b-1) rk^b)
     * + 1/rk] (worst-regimes.claim) */
    ck_assert_int_eq(aniso_model_profile_monomial(1, b, rk, &p), 0);
    ck_assert_int_eq(aniso_model_spectrum_worst(1, rm, d, &s), 0);
    ck_assert_int_eq(aniso_model_radial(p, s, d, &o, NULL, &r), 0);
    want = pow(rm, d + 1) * (pow(rm, b - 1) / ((d + b) * pow(rk, b))
                             + (pow(rk, b - 1) - pow(rm, b - 1)) / ((b - 1) * pow(rk, b))
                             + 1 / rk);
    ck_assert_msg(fabs(aniso_quad_result_get_d(&r) - want) <= 1e-14 * want, "%.17g vs %.17g",
                  aniso_quad_result_get_d(&r), want);
    aniso_model_spectrum_free(s);
    /* Gaussian: rho_k^-b Gamma((d+b)/2)/2 minus the part beyond rho_k,
     * negligible at rho_k = 37 (exp(-1369)) */
    ck_assert_int_eq(aniso_model_spectrum_gaussian(1, 1, &s), 0);
    ck_assert_int_eq(aniso_model_radial(p, s, d, &o, NULL, &r), 0);
    want = pow(rk, -b) * tgamma((d + b) / 2) / 2;
    ck_assert_msg(fabs(aniso_quad_result_get_d(&r) - want) <= 1e-14 * want, "%.17g vs %.17g",
                  aniso_quad_result_get_d(&r), want);
    aniso_model_spectrum_free(s);
    aniso_model_profile_free(p);
    /* the disk with a flat profile gamma: gamma R^2 / 2 (Parseval) */
    ck_assert_int_eq(aniso_model_profile_monomial(0.75, 0, 3, &p), 0);
    ck_assert_int_eq(aniso_model_spectrum_disk(0.25, &s), 0);
    ck_assert_int_eq(aniso_model_radial(p, s, 2, &o, NULL, &r), 0);
    ck_assert(fabs(aniso_quad_result_get_d(&r) - 0.75 * 0.0625 / 2) < 1e-16);
    ck_assert_int_eq(aniso_model_radial(p, s, 3, &o, NULL, &r), ANISO_EINVAL);
    aniso_model_profile_free(p);
    aniso_model_spectrum_free(s);
    /* a spectrum that does not decay fast enough: divergent */
    {
        double rho[] = { 1, 10 }, val[] = { 1, 0.1 };
        ck_assert_int_eq(aniso_model_profile_monomial(1, 2, 5, &p), 0);
        ck_assert_int_eq(aniso_model_spectrum_tabulated(rho, val, 2, &s), 0);
        ck_assert_int_eq(aniso_model_radial(p, s, 2, &o, NULL, &r), ANISO_EDOM);
        aniso_model_spectrum_free(s);
        aniso_model_profile_free(p);
    }
    aniso_quad_result_clear(&r);
}
END_TEST

/* The disk with jitter's profile against an independent computation: plain
 * tanh-sinh on [0, rho_k] (a short, smooth range) plus the tail from
 * Parseval, R^2 (1/2 - int_0^x_k J_1^2/x dx), the last integral by plain
 * tanh-sinh too. */
typedef struct {
    double R, rk;
    int part;
} disk_p;

static int
f_disk(mpfr_t y, const mpfr_t x, void *params)
{
    const disk_p *dp = params;
    mpfr_t t;
    mpfr_init2(t, mpfr_get_prec(y) + 16);
    if (dp->part == 0) {
        /* rho (rho/rk)^2 R^2 J_1^2(2 pi R rho) / rho^2 = R^2 rho J_1^2 / rk^2 */
        mpfr_const_pi(t, MPFR_RNDN);
        mpfr_mul_d(t, t, 2 * dp->R, MPFR_RNDN);
        mpfr_mul(t, t, x, MPFR_RNDN);
        mpfr_j1(t, t, MPFR_RNDN);
        mpfr_sqr(t, t, MPFR_RNDN);
        mpfr_mul(t, t, x, MPFR_RNDN);
        mpfr_mul_d(y, t, dp->R * dp->R / (dp->rk * dp->rk), MPFR_RNDN);
    } else {
        mpfr_j1(t, x, MPFR_RNDN);
        mpfr_sqr(t, t, MPFR_RNDN);
        mpfr_div(y, t, x, MPFR_RNDN);
    }
    mpfr_clear(t);
    return ANISO_SUCCESS;
}

START_TEST(test_model_disk)
{
    disk_p dp = { 0.25, 3.0, 0 };
    aniso_model_profile *p;
    aniso_model_spectrum *s;
    aniso_model_cone cones[2];
    aniso_quad_options o;
    aniso_quad_result r, q;
    double want, low, tail, var, err;
    mpfr_t N;
    aniso_quad_options_default(&o);
    o.epsrel = 1e-20;
    aniso_quad_result_init(&r);
    aniso_quad_result_init(&q);
    ck_assert_int_eq(aniso_quad_integrate_d(f_disk, &dp, 0, dp.rk, 0, NULL, &o, NULL, &q), 0);
    low = aniso_quad_result_get_d(&q);
    dp.part = 1;
    ck_assert_int_eq(aniso_quad_integrate_d(f_disk, &dp, 0, 2 * M_PI * dp.R * dp.rk, 0, NULL,
                                            &o, NULL, &q), 0);
    tail = dp.R * dp.R * (0.5 - aniso_quad_result_get_d(&q));
    want = low + tail;
    ck_assert_int_eq(aniso_model_profile_monomial(1, 2, dp.rk, &p), 0);
    ck_assert_int_eq(aniso_model_spectrum_disk(dp.R, &s), 0);
    ck_assert_int_eq(aniso_model_radial(p, s, 2, &o, NULL, &r), 0);
    ck_assert_msg(fabs(aniso_quad_result_get_d(&r) - want) <= 1e-14 * want, "%.17g vs %.17g",
                  aniso_quad_result_get_d(&r), want);
    /* two cones of measure pi with this profile = the full circle: (2 pi / N) R */
    cones[0].profile = cones[1].profile = p;
    cones[0].measure = cones[1].measure = M_PI;
    mpfr_init2(N, 64);
    mpfr_set_ui(N, 1024, MPFR_RNDN);
    ck_assert_int_eq(aniso_model_variance(cones, 2, s, 2, N, &o, NULL, &r), 0);
    ck_assert(fabs(aniso_quad_result_get_d(&r) - 2 * M_PI * want / 1024) <= 1e-14 * want);
    ck_assert_int_eq(aniso_model_variance_d(cones, 2, s, 2, 1024, &var, &err), 0);
    ck_assert(fabs(var - 2 * M_PI * want / 1024) <= 1e-12 * var && err <= 1e-11 * var);
    cones[1].measure = -1;
    ck_assert_int_eq(aniso_model_variance(cones, 2, s, 2, N, &o, NULL, &r), ANISO_EINVAL);
    mpfr_clear(N);
    aniso_model_profile_free(p);
    aniso_model_spectrum_free(s);
    aniso_quad_result_clear(&r);
    aniso_quad_result_clear(&q);
}
END_TEST

/* aniso_model_variance_d runs one precision pass (no confirming pass):
 * on the kind of profile verify measures (a tabulated, jitter-like
 * 1 - exp(-(rho/rho_k)^2) on 48 bins, flat below the first) it must still
 * agree with the confirmed integral at 1e-20 (an independent pass at far
 * higher precision and tolerance) to the 1e-12 it promises, for the disk
 * and the Gaussian; likewise a monomial profile with the worst-case
 * envelope.  A workspace reused over the three spectra must give the same
 * bits as a fresh one per call (it keeps only nodes and Bessel zeros). */
START_TEST(test_model_variance_one_pass)
{
    double rho[49], val[49], var, err, want;
    aniso_model_profile *p[2];
    aniso_model_spectrum *s[3];
    aniso_model_cone cones[2];
    aniso_quad_options o;
    aniso_quad_result r, q;
    aniso_quad_workspace *w = aniso_quad_alloc();
    mpfr_t N;
    int i, k;
    rho[0] = 1.0 / 64;
    val[0] = 1 - exp(-1.0 / 64);
    for (i = 1; i < 49; i++) {
        rho[i] = 1.5 * i;
        val[i] = 1 - exp(-pow(rho[i] / 12.0, 2)) + 0.01 * sin(i);
    }
    ck_assert_int_eq(aniso_model_profile_tabulated(rho, val, 49, &p[0]), 0);
    ck_assert_int_eq(aniso_model_profile_monomial(0.9, 2, 12.0, &p[1]), 0);
    ck_assert_int_eq(aniso_model_spectrum_disk(0.25, &s[0]), 0);
    ck_assert_int_eq(aniso_model_spectrum_gaussian(pow(2 * M_PI * 0.01, 2),
                                                   4 * M_PI * M_PI * 0.01, &s[1]), 0);
    ck_assert_int_eq(aniso_model_spectrum_worst(1, 1, 2, &s[2]), 0);
    aniso_quad_options_default(&o);
    o.epsrel = 1e-20;
    aniso_quad_result_init(&r);
    aniso_quad_result_init(&q);
    mpfr_init2(N, 64);
    mpfr_set_ui(N, 4096, MPFR_RNDN);
    for (k = 0; k < 3; k++) {
        cones[0].profile = cones[1].profile = p[k == 2];
        cones[0].measure = 2.0;
        cones[1].measure = 2 * M_PI - 2.0;
        ck_assert_int_eq(aniso_model_variance(cones, 2, s[k], 2, N, &o, NULL, &r), 0);
        want = aniso_quad_result_get_d(&r);
        ck_assert_int_eq(aniso_model_variance_d(cones, 2, s[k], 2, 4096, &var, &err), 0);
        ck_assert_msg(fabs(var - want) <= 1e-12 * want && err <= 1e-12 * var,
                      "spectrum %d: %.17g vs %.17g (estimate %g)", k, var, want, err);
        ck_assert_int_eq(aniso_model_variance(cones, 2, s[k], 2, N, &o, w, &q), 0);
        ck_assert(mpfr_equal_p(q.value, r.value));
    }
    mpfr_clear(N);
    aniso_quad_free(w);
    for (k = 0; k < 3; k++)
        aniso_model_spectrum_free(s[k]);
    aniso_model_profile_free(p[0]);
    aniso_model_profile_free(p[1]);
    aniso_quad_result_clear(&r);
    aniso_quad_result_clear(&q);
}
END_TEST

#include "testutil.h"

int
main(void)
{
    Suite *s = suite_create("rate");
    TCase *tc = tcase_create("core");

    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_theory_table);
    tcase_add_test(tc, test_predict_double);
    tcase_add_test(tc, test_parse_rational);
    tcase_add_test(tc, test_combine);
    tcase_add_test(tc, test_fit);
    tcase_add_test(tc, test_confirm);
    tcase_add_test(tc, test_model_eval);
    tcase_add_test(tc, test_model_radial);
    tcase_add_test(tc, test_model_disk);
    tcase_add_test(tc, test_model_variance_one_pass);
    suite_add_tcase(s, tc);
    return aniso_test_run(s);
}
