/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_variance.c: variance sweeps against integrands of known variance,
 * the dual-form identity, slope fits on synthetic data, the light-field
 * shear, thread-count independence and the CSV output. */
#include <config.h>

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>

#include "core/error.h"
#include "verify/integrand.h"
#include "core/pointset.h"
#include "core/rng.h"
#include "samplers/sampler.h"
#include "core/transform.h"
#include "verify/variance.h"

#include "testutil.h"

/* The shared helper (testutil.c) under the name the tests below use. */
#define make testutil_integrand

static aniso_sampler *
sampler(const char *name, size_t d)
{
    aniso_sampler *s = NULL;
    int st = aniso_sampler_alloc(name, d, &s);
    ck_assert_msg(st == 0, "sampler %s: %s", name, aniso_error_message());
    return s;
}

static aniso_variance_result *
sweep(aniso_sampler *s, const aniso_integrand *f, const aniso_variance_options *o)
{
    aniso_variance_result *r = NULL;
    int st = aniso_variance_sweep(s, f, o, &r);
    ck_assert_msg(st == 0, "sweep: %s", aniso_error_message());
    return r;
}

/* The sample variance of R estimates with kurtosis k has relative standard
 * deviation sqrt(2/(R-1) + (k-3)/R) <= sqrt((k - 1)/R) for k >= 1; five
 * of these bound a two-sided normal tail by 5.7e-7 (s^2 is very nearly
 * normal at R >= 4000).  k is the sample kurtosis, at least 3 here. */
static double
var_tol(const aniso_variance_point *p)
{
    double k = isfinite(p->kurtosis) && p->kurtosis > 3.0 ? p->kurtosis : 3.0;
    return 5.0 * sqrt((k - 1.0) / (double) p->realizations);
}

/* The shared helper (testutil.c) under the name the tests below use. */
#define sinc testutil_sinc

/* ---- integrands with known variance ------------------------------------------------- */

START_TEST(test_cosine_variance)
{
    /* f = cos(2 pi nu.x): under random shifts Var = E[P(nu)] / (2N), with
     * E[P] = 1 for random points and 1 - sinc^2(pi nu_1/m) sinc^2(pi nu_2/m)
     * for m x m jitter.  R = 20000 realisations per N: tolerance var_tol
     * (about 5 sqrt(2/R) = 5 %; six checks, failure probability < 4e-6).
     * The prediction (mean of P_X(nu)/(2N) over 2000 sets) is checked
     * against the same exact value within 5 of its own standard errors. */
    long freq[2] = { 1, 2 };
    double amp = 1.0;
    size_t ns[2] = { 16, 64 };
    const char *names[3] = { "random", "jitter", "nrooks" };
    aniso_integrand_params p;
    aniso_integrand *f;
    int k;
    size_t i;

    aniso_integrand_params_default(&p);
    p.cos_terms = 1;
    p.cos_freq = freq;
    p.cos_amp = &amp;
    p.cos_const = 0.0;
    f = make("cosines", &p);
    for (k = 0; k < 3; k++) {
        aniso_sampler *s = sampler(names[k], 2);
        aniso_variance_options o;
        aniso_variance_result *r;
        aniso_variance_options_default(&o);
        o.n_list = ns;
        o.n_count = 2;
        o.realizations = 20000;
        o.predict_realizations = 2000;
        o.predict_pairs = 0;
        o.seed = 7;
        r = sweep(s, f, &o);
        for (i = 0; i < 2; i++) {
            const aniso_variance_point *pt = &r->points[i];
            double N = (double) pt->n, m = sqrt(N), EP, exact;
            if (k == 0)
                EP = 1.0;
            else if (k == 1)
                EP = 1.0 - pow(sinc(M_PI / m) * sinc(2.0 * M_PI / m), 2.0);
            else /* N-rooks off the axes (doc/theory.md section 1) */
                EP = 1.0 + pow(sinc(M_PI / N) * sinc(2.0 * M_PI / N), 2.0) / (N - 1.0);
            exact = EP / (2.0 * N);
            ck_assert_msg(fabs(pt->variance / exact - 1.0) < var_tol(pt),
                          "%s N=%zu: %.6g vs exact %.6g (tol %.3g)", names[k], pt->n,
                          pt->variance, exact, var_tol(pt));
            ck_assert(pt->lower < pt->variance && pt->variance < pt->upper);
            ck_assert_uint_eq(pt->predicted_realizations, 2000);
            ck_assert_msg(fabs(pt->predicted - exact) < 5.0 * pt->predicted_se,
                          "%s N=%zu: predicted %.6g +- %.3g vs %.6g", names[k], pt->n,
                          pt->predicted, pt->predicted_se, exact);
            /* Unbiased under the shift: |mean| < 5 standard errors. */
            ck_assert(fabs(pt->bias) < 5.0 * pt->bias_se);
        }
        aniso_variance_result_free(r);
        aniso_sampler_free(s);
    }
    aniso_integrand_free(f);
}
END_TEST

/* ---- the dual-form identity on fixed sets ---------------------------------------------- */

static void
check_dual_form(const char *iname, const aniso_integrand_params *p, const char *sname,
                size_t n, int shear, double s)
{
    aniso_integrand *f = make(iname, p);
    size_t d = aniso_integrand_dim(f);
    aniso_sampler *smp = sampler(sname, d);
    aniso_pointset *ps = NULL;
    const aniso_pointset *sets[1];
    aniso_variance_options o;
    aniso_variance_result *r = NULL;
    const aniso_variance_point *pt;
    double direct;
    int st;

    ck_assert_int_eq(aniso_sampler_generate(smp, n, 1, 99, &ps), 0);
    aniso_variance_options_default(&o);
    o.realizations = 40000;
    o.seed = 5;
    o.shear_set = shear;
    o.shear = s;
    sets[0] = ps;
    st = aniso_variance_sweep_pointsets(sets, 1, f, &o, &r);
    ck_assert_msg(st == 0, "%s", aniso_error_message());
    pt = &r->points[0];
    ck_assert(r->deterministic);
    ck_assert_uint_eq(pt->realizations, 40000);
    ck_assert_uint_eq(pt->predicted_realizations, 1);
    ck_assert(pt->predicted_se == 0.0);
    ck_assert_msg(fabs(pt->variance / pt->predicted - 1.0) < var_tol(pt),
                  "%s/%s N=%zu shear=%g: shifts give %.6g, the dual form %.6g (tol %.3g)",
                  iname, sname, n, s, pt->variance, pt->predicted, var_tol(pt));
    if (!shear) {
        ck_assert_int_eq(aniso_variance_dual_form(aniso_pointset_const_data(ps, 0), n, f,
                                                  &direct), 0);
        ck_assert(direct == pt->predicted);
    }
    aniso_variance_result_free(r);
    aniso_pointset_free(ps);
    aniso_sampler_free(smp);
    aniso_integrand_free(f);
}

START_TEST(test_dual_form_fixed_set)
{
    /* For one fixed point set, the variance over 40000 Cranley-Patterson
     * shifts against N^-2 sum A(x_j - x_k) - I^2 (exact for that set).
     * Tolerance var_tol; eight checks: failure probability < 5e-6. */
    aniso_integrand_params p;
    long dir[2] = { 2, 1 };
    aniso_integrand_params_default(&p);
    check_dual_form("disk", &p, "jitter", 64, 0, 0);
    check_dual_form("disk", &p, "random", 64, 0, 0);
    check_dual_form("gaussian", &p, "nrooks", 64, 0, 0);
    check_dual_form("cosines", &p, "jitter", 36, 0, 0);
    check_dual_form("ball", &p, "jitter", 27, 0, 0);
    p.direction = dir;
    p.direction_len = 2;
    check_dual_form("step", &p, "cmj", 64, 0, 0);
    aniso_integrand_params_default(&p);
    p.dim = 4;
    p.sigma = 0.15;
    check_dual_form("gaussian", &p, "jitter", 81, 1, 3.0);
    check_dual_form("gaussian", &p, "random", 81, 1, -2.0);
}
END_TEST

START_TEST(test_sweep_prediction_agrees)
{
    /* Jitter on the disk, R = 4000, prediction from P = 64 sets: measured
     * and predicted agree within 5 combined standard errors (the relative
     * sd of the measured variance is sqrt((k-1)/R) <= 2.3 %; failure
     * probability < 2e-6 for three N). */
    aniso_integrand *f = make("disk", NULL);
    aniso_sampler *s = sampler("jitter", 2);
    size_t ns[3] = { 16, 64, 256 }, i;
    aniso_variance_options o;
    aniso_variance_result *r;
    aniso_variance_options_default(&o);
    o.n_list = ns;
    o.n_count = 3;
    o.realizations = 4000;
    o.predict_realizations = 64;
    r = sweep(s, f, &o);
    for (i = 0; i < 3; i++) {
        const aniso_variance_point *pt = &r->points[i];
        double sv = var_tol(pt) / 5.0 * pt->variance;
        ck_assert_msg(fabs(pt->variance - pt->predicted)
                      < 5.0 * sqrt(sv * sv + pt->predicted_se * pt->predicted_se),
                      "N=%zu: %.6g vs predicted %.6g +- %.3g", pt->n, pt->variance,
                      pt->predicted, pt->predicted_se);
    }
    ck_assert(strstr(r->prediction_note, "dual form") != NULL);
    aniso_variance_result_free(r);
    aniso_sampler_free(s);
    aniso_integrand_free(f);
}
END_TEST

START_TEST(test_prediction_cap_and_unknown_acf)
{
    aniso_integrand *f = make("disk", NULL), *lf = make("lightfield", NULL);
    aniso_sampler *s = sampler("jitter", 2), *s4 = sampler("random", 4);
    size_t ns[2] = { 16, 64 };
    aniso_variance_options o;
    aniso_variance_result *r;
    aniso_variance_options_default(&o);
    o.n_list = ns;
    o.n_count = 2;
    o.realizations = 50;
    o.predict_max_n = 20;
    r = sweep(s, f, &o);
    ck_assert(isfinite(r->points[0].predicted));
    ck_assert(isnan(r->points[1].predicted));
    ck_assert_uint_eq(r->points[1].predicted_realizations, 0);
    aniso_variance_result_free(r);
    r = sweep(s4, lf, &o);
    ck_assert(isnan(r->points[0].predicted));
    ck_assert(strstr(r->prediction_note, "no closed-form") != NULL);
    ck_assert_uint_eq(r->predicted_fit.points_used, 0);
    aniso_variance_result_free(r);
    {
        /* A non-integer shear: f o shear has no closed-form A, so no
         * prediction (and the note says why), though f's A is known. */
        aniso_integrand_params p;
        aniso_integrand *g4;
        aniso_integrand_params_default(&p);
        p.dim = 4;
        g4 = make("gaussian", &p);
        o.shear_set = 1;
        o.shear = 1.5;
        r = sweep(s4, g4, &o);
        ck_assert(isnan(r->points[0].predicted));
        ck_assert(strstr(r->prediction_note, "not an integer") != NULL);
        aniso_variance_result_free(r);
        o.shear_set = 0;
        aniso_integrand_free(g4);
    }
    aniso_sampler_free(s);
    aniso_sampler_free(s4);
    aniso_integrand_free(f);
    aniso_integrand_free(lf);
}
END_TEST

/* ---- slope fits --------------------------------------------------------------------------- */

START_TEST(test_slope_exact)
{
    double n[6], v[6], dof[6];
    aniso_variance_fit fit;
    int i;
    for (i = 0; i < 6; i++) {
        n[i] = 16.0 * pow(4.0, i);
        v[i] = 3.0 * pow(n[i], -1.5);
        dof[i] = 999;
    }
    ck_assert_int_eq(aniso_variance_fit_slope(n, v, dof, 6, 0.95, &fit), 0);
    ck_assert(fabs(fit.slope + 1.5) < 1e-12);
    ck_assert(fabs(fit.intercept - log(3.0)) < 1e-11);
    ck_assert(fit.weighted && fit.points_used == 6);
    ck_assert(fit.slope_lo < -1.5 && fit.slope_hi > -1.5);
    /* Unweighted, and points with zero variance skipped. */
    v[2] = 0.0;
    ck_assert_int_eq(aniso_variance_fit_slope(n, v, NULL, 6, 0.95, &fit), 0);
    ck_assert(fabs(fit.slope + 1.5) < 1e-12 && fit.points_used == 5 && !fit.weighted);
    ck_assert_int_eq(aniso_variance_fit_slope(n, v, NULL, 1, 0.95, &fit), ANISO_EINVAL);
}
END_TEST

START_TEST(test_slope_synthetic_noise)
{
    /* ln v_i = ln 2 - 1.5 ln N_i + e_i, e_i ~ N(0, 2/nu), nu = 999 (the
     * log of a sample variance with 1000 realisations), 12 values of N,
     * 2000 trials.  With correct weights the slope's sd is
     * 1/sqrt(sum w (x - xbar)^2), which is the reported slope_se (the
     * weights taken as known, no estimates given) unless lack of fit
     * widens it; slope_nu by Satterthwaite is >= 999 here, so the interval
     * covers -1.5 with probability 0.95 (a little more on the ~1 % of
     * trials flagged lack of fit).  Checks: the mean slope within 5
     * standard errors (sd/sqrt(2000)) of -1.5; the empirical sd within 8 %
     * of the analytic one (sd of a sd estimate from 2000 draws is 1.6 %,
     * 5 of them); coverage within 0.95 +- 5 sqrt(0.95 0.05/2000) =
     * [0.926, 0.975].  Failure probability < 1e-5. */
    gsl_rng *rng = aniso_rng_alloc(17, 0);
    double n[12], v[12], dof[12], x[12], xbar = 0, sxx = 0, sd, sum = 0, sum2 = 0;
    size_t covered = 0, trials = 2000, t, lof = 0;
    int i;
    for (i = 0; i < 12; i++) {
        n[i] = 16.0 * pow(2.0, i);
        dof[i] = 999.0;
        x[i] = log(n[i]);
        xbar += x[i] / 12.0;
    }
    for (i = 0; i < 12; i++)
        sxx += 0.5 * dof[i] * (x[i] - xbar) * (x[i] - xbar);
    sd = 1.0 / sqrt(sxx);
    for (t = 0; t < trials; t++) {
        aniso_variance_fit fit;
        for (i = 0; i < 12; i++)
            v[i] = 2.0 * pow(n[i], -1.5) * exp(gsl_ran_gaussian(rng, sqrt(2.0 / dof[i])));
        ck_assert_int_eq(aniso_variance_fit_slope(n, v, dof, 12, 0.95, &fit), 0);
        sum += fit.slope;
        sum2 += fit.slope * fit.slope;
        covered += fit.slope_lo <= -1.5 && -1.5 <= fit.slope_hi;
        lof += fit.lack_of_fit;
        if (!fit.lack_of_fit)
            ck_assert(fabs(fit.slope_se / sd - 1.0) < 1e-9);
        ck_assert(fit.slope_nu >= 999.0 * (1 - 1e-9) || fit.lack_of_fit);
    }
    /* A true power law: the lack-of-fit test at level 0.01 fires on a
     * Binomial(2000, 0.01) count, mean 20, sd 4.45; 20 + 5 sd = 42. */
    ck_assert_msg(lof <= 42, "lack of fit on %zu of 2000 straight lines", lof);
    {
        double mean = sum / trials, esd = sqrt(sum2 / trials - mean * mean);
        ck_assert_msg(fabs(mean + 1.5) < 5.0 * sd / sqrt((double) trials), "mean slope %.5f",
                      mean);
        ck_assert_msg(fabs(esd / sd - 1.0) < 0.08, "sd %.5f vs %.5f", esd, sd);
        ck_assert_msg((double) covered / trials >= 0.926 && (double) covered / trials <= 0.975,
                      "coverage %.4f", (double) covered / trials);
    }
    gsl_rng_free(rng);
}
END_TEST

START_TEST(test_slope_lack_of_fit_widens)
{
    /* v = N^-1.5 ln N is not a power law: with weights from nu = 10^5 the
     * curvature gives chi2_red >> 1.  The fit's own interval is the
     * slope's (the known weights' 1/sqrt(sxx), not widened); the
     * conservative one a verdict reads is widened by sqrt(chi2_red), with
     * n - 2 = 6 dof. */
    double n[8], v[8], dof[8];
    aniso_variance_fit fit;
    int i;
    for (i = 0; i < 8; i++) {
        n[i] = 16.0 * pow(4.0, i);
        v[i] = pow(n[i], -1.5) * log(n[i]);
        dof[i] = 1e5;
    }
    ck_assert_int_eq(aniso_variance_fit_slope(n, v, dof, 8, 0.95, &fit), 0);
    ck_assert(fit.chi2_red > 10.0);
    ck_assert(fit.lack_of_fit && fit.lof_p < 1e-6);
    ck_assert(fit.slope > -1.5 && fit.slope < -1.2);
    {
        double xbar = 0, sxx = 0;
        for (i = 0; i < 8; i++)
            xbar += log(n[i]) / 8.0;
        for (i = 0; i < 8; i++)
            sxx += 0.5 * dof[i] * (log(n[i]) - xbar) * (log(n[i]) - xbar);
        double se, nu, ci[2];
        ck_assert(fabs(fit.slope_se - sqrt(1.0 / sxx)) < 1e-9 * fit.slope_se);
        ck_assert_int_eq(aniso_variance_fit_conservative(&fit, &se, &nu, ci), 1);
        ck_assert(fabs(se - sqrt(fit.chi2_red / sxx)) < 1e-9 * se);
        ck_assert(nu == 6.0);
        /* t_6 at 97.5 % is 2.4469 */
        ck_assert(fabs((ci[1] - ci[0]) / (2.0 * se) - 2.4469) < 1e-3);
    }
    {
        /* A line (v = N^-1.5 exactly): no lack of fit, the same interval. */
        double se, nu, ci[2];
        for (i = 0; i < 8; i++)
            v[i] = pow(n[i], -1.5);
        ck_assert_int_eq(aniso_variance_fit_slope(n, v, dof, 8, 0.95, &fit), 0);
        ck_assert(!fit.lack_of_fit);
        ck_assert_int_eq(aniso_variance_fit_conservative(&fit, &se, &nu, ci), 0);
        ck_assert(se == fit.slope_se && nu == fit.slope_nu);
        ck_assert(ci[0] == fit.slope_lo && ci[1] == fit.slope_hi);
    }
}
END_TEST

START_TEST(test_slope_staircase_is_lack_of_fit)
{
    /* The broken jitter: the variance is equal at N = 32 and 64,
     * at 128 and 256, ... (a staircase of overall slope -1).  With nu = 255
     * (R = 256) each ln v has sd sqrt(2/255) = 0.089; a step of ln 2 per
     * pair leaves residuals of +-0.35 = 4 sd around the line, chi^2 ~ 16
     * per point: p far below 0.01.  Noise is added (seeded) so that the
     * test is about data a sweep could give. */
    gsl_rng *rng = aniso_rng_alloc(29, 0);
    double n[8], v[8], dof[8];
    aniso_variance_fit fit;
    int i;
    for (i = 0; i < 8; i++) {
        n[i] = 32.0 * pow(2.0, i);
        v[i] = pow(n[i - i % 2], -1.0) * exp(gsl_ran_gaussian(rng, sqrt(2.0 / 255.0)));
        dof[i] = 255.0;
    }
    ck_assert_int_eq(aniso_variance_fit_slope(n, v, dof, 8, 0.95, &fit), 0);
    ck_assert_msg(fit.lack_of_fit && fit.lof_p < 1e-6, "lof p %.3g", fit.lof_p);
    gsl_rng_free(rng);
}
END_TEST

START_TEST(test_identity_self_check)
{
    /* Jitter on the disk: the measured variance agrees with the identity
     * at every N (the check's family-wise false-alarm rate is 1e-6 by
     * construction).  A measurement tripled at one N must be an internal
     * error naming that N: R = 256, so the relative sd of a sample variance
     * is sqrt(2/255) = 8.9 %, of the tripled one 27 % of the prediction
     * (the check scales by the larger estimate), z ~ 7.5, p ~ 1e-13, times
     * 6 N: far below 1e-6. */
    aniso_integrand *f = make("disk", NULL);
    aniso_sampler *s = sampler("jitter", 2);
    aniso_variance_options o;
    aniso_variance_result *r;
    char buf[4096], line[64];
    FILE *fp = tmpfile();
    size_t i;
    aniso_variance_options_default(&o);
    o.n_min = 16;
    o.n_max = 512;
    o.realizations = 256;
    o.predict_realizations = 32;
    o.predict_pairs = 0;
    r = sweep(s, f, &o);
    ck_assert_uint_eq(r->identity_points, r->count);
    for (i = 0; i < r->count; i++)
        ck_assert(isfinite(r->points[i].identity_z) && r->points[i].identity_p > 0.0);
    ck_assert_msg(aniso_variance_identity_check(r, 0.0) == ANISO_SUCCESS, "%s",
                  aniso_error_message());
    ck_assert_int_eq(aniso_variance_identity_print(r, "  ", fp), 0);
    rewind(fp);
    buf[fread(buf, 1, sizeof buf - 1, fp)] = 0;
    snprintf(line, sizeof line, "identity: %zu N compared", r->count);
    ck_assert_msg(strstr(buf, line) != NULL, "%s", buf);
    fclose(fp);
    r->points[2].variance *= 3.0;
    aniso_variance_identity_update(r);
    ck_assert_uint_eq(r->identity_worst, 2);
    ck_assert_int_eq(aniso_variance_identity_check(r, 0.0), ANISO_EINTERNAL);
    snprintf(line, sizeof line, "at N = %zu:", r->points[2].n);
    ck_assert_msg(strstr(aniso_error_message(), line) != NULL, "%s", aniso_error_message());
    aniso_variance_result_free(r);
    aniso_sampler_free(s);
    aniso_integrand_free(f);
}
END_TEST

/* ---- statistics ---------------------------------------------------------------------------- */

START_TEST(test_chisq_interval_coverage)
{
    /* Normal estimates, R = 200, 4000 trials: the chi-square interval has
     * coverage 0.95 (the kurtosis adjustment, both directions, makes its
     * dof about R - 1 on average, narrower below sample kurtosis 3 and
     * wider above; the sample kurtosis' own sd, sqrt(24/R) = 0.35, costs
     * coverage at small R: 0.932 at R = 50, hence R = 200 here).  Accept
     * 0.95 +- 5 sd of the 4000, i.e. [3731, 3869], with sd = sqrt(0.95
     * 0.05 / 4000) = 0.0034: failure probability < 1e-6. */
    gsl_rng *rng = aniso_rng_alloc(23, 0);
    double est[200];
    size_t covered = 0, t, i;
    for (t = 0; t < 4000; t++) {
        aniso_variance_point pt;
        for (i = 0; i < 200; i++)
            est[i] = 1.0 + gsl_ran_gaussian(rng, 0.1);
        ck_assert_int_eq(aniso_variance_statistics(est, 200, 1.0, 0, 0.95, &pt), 0);
        covered += pt.lower <= 0.01 && 0.01 <= pt.upper;
        ck_assert(pt.dof <= 200.0 * 199.0 && pt.dof >= 1.0);
    }
    ck_assert_msg(covered >= 3731 && covered <= 3869, "coverage %zu / 4000", covered);
    /* MSE mode about the reference: with R = 4 exact values. */
    {
        double e[4] = { 1.1, 0.9, 1.2, 1.0 };
        aniso_variance_point pt;
        ck_assert_int_eq(aniso_variance_statistics(e, 4, 1.0, 1, 0.95, &pt), 0);
        ck_assert(fabs(pt.variance - (0.01 + 0.01 + 0.04) / 4.0) < 1e-15);
        ck_assert(fabs(pt.bias - 0.05) < 1e-15);
    }
    ck_assert_int_eq(aniso_variance_statistics(est, 1, 1.0, 0, 0.95, NULL), ANISO_EINVAL);
    gsl_rng_free(rng);
}
END_TEST

START_TEST(test_no_shift_deterministic)
{
    /* A regular grid without the shift: one set per N, the squared error of
     * its single estimate, no interval. */
    aniso_integrand *f = make("disk", NULL);
    aniso_sampler *s = sampler("regular", 2);
    aniso_variance_options o;
    aniso_variance_result *r;
    size_t i;
    aniso_variance_options_default(&o);
    o.no_shift = 1;
    o.n_min = 16;
    o.n_max = 4096;
    r = sweep(s, f, &o);
    ck_assert(r->deterministic && r->count >= 5);
    for (i = 0; i < r->count; i++) {
        const aniso_variance_point *pt = &r->points[i];
        ck_assert_uint_eq(pt->realizations, 1);
        ck_assert(fabs(pt->variance - pt->bias * pt->bias) <= 1e-15 * pt->variance);
        ck_assert(isnan(pt->lower) && isnan(pt->upper) && isnan(pt->predicted));
    }
    ck_assert(strstr(r->prediction_note, "--no-shift") != NULL);
    ck_assert(!r->fit.weighted);
    aniso_variance_result_free(r);
    aniso_sampler_free(s);
    aniso_integrand_free(f);
}
END_TEST

/* ---- determinism ------------------------------------------------------------------------------ */

static void
same_results(const aniso_variance_result *a, const aniso_variance_result *b)
{
    size_t i;
    ck_assert_uint_eq(a->count, b->count);
    for (i = 0; i < a->count; i++) {
        const aniso_variance_point *p = &a->points[i], *q = &b->points[i];
        ck_assert_uint_eq(p->n, q->n);
        ck_assert(memcmp(&p->variance, &q->variance, sizeof(double)) == 0);
        ck_assert(memcmp(&p->mean, &q->mean, sizeof(double)) == 0);
        ck_assert(memcmp(&p->lower, &q->lower, sizeof(double)) == 0);
        ck_assert(memcmp(&p->upper, &q->upper, sizeof(double)) == 0);
        ck_assert(memcmp(&p->predicted, &q->predicted, sizeof(double)) == 0);
        ck_assert(memcmp(&p->predicted_se, &q->predicted_se, sizeof(double)) == 0);
    }
    ck_assert(memcmp(&a->fit.slope, &b->fit.slope, sizeof(double)) == 0);
}

START_TEST(test_thread_count_independence)
{
    /* Bit-identical results with 1, 2 and 3 threads, and a small batch cap
     * (several generation batches per N) changes nothing either. */
    aniso_integrand *f = make("disk", NULL);
    const char *names[2] = { "jitter", "cmj" };
    size_t ns[3] = { 16, 256, 1024 };
    int k;
    for (k = 0; k < 2; k++) {
        aniso_sampler *s = sampler(names[k], 2);
        aniso_variance_options o;
        aniso_variance_result *a, *b, *c;
        aniso_variance_options_default(&o);
        o.n_list = ns;
        o.n_count = 3;
        o.realizations = 300;
        o.predict_realizations = 4;
        o.predict_pairs = 0;
#ifdef _OPENMP
        omp_set_num_threads(1);
#endif
        a = sweep(s, f, &o);
#ifdef _OPENMP
        omp_set_num_threads(3);
#endif
        b = sweep(s, f, &o);
        o.batch_values = 5000;
        c = sweep(s, f, &o);
        same_results(a, b);
        same_results(a, c);
        aniso_variance_result_free(b);
        aniso_variance_result_free(c);
#ifdef _OPENMP
        omp_set_num_threads(2);
#endif
        b = sweep(s, f, &o);
        o.batch_values = 0;
        c = sweep(s, f, &o);
        same_results(a, b);
        same_results(a, c);
        aniso_variance_result_free(a);
        aniso_variance_result_free(b);
        aniso_variance_result_free(c);
        aniso_sampler_free(s);
    }
    aniso_integrand_free(f);
}
END_TEST

/* The sweep's work items against the per-realisation definition: each
 * point of a sweep at 1 and at 2 threads must be, bit for bit, the
 * statistics of the estimates aniso_variance_estimates() gives for one set
 * of all R realisations generated at once, and its prediction the mean of
 * the dual forms of the first P of them.  A wrong slot, block bound or
 * seed in the split (N x block of realisations) changes bits.  Exact
 * comparison: both sides sum the same doubles in the same order. */
START_TEST(test_work_items_match_definition)
{
    aniso_integrand *f = make("disk", NULL);
    aniso_sampler *s = sampler("jitter", 2);
    size_t ns[3] = { 16, 64, 400 }, Pexp[3] = { 203, 49, 16 }, R = 203, i, j, t;
    aniso_variance_options o;
    aniso_variance_options_default(&o);
    o.n_list = ns;
    o.n_count = 3;
    o.realizations = R;
    o.seed = 99;
    /* P = max(16, floor(1e5 / (N(N-1)/2))) capped at R: 203 (all) at
     * N = 16, 49 at 64, 16 at 400 (single-set items). */
    o.predict_pairs = 1e5;
    o.batch_values = 3000;  /* several measure blocks per N, odd sizes */
    for (t = 1; t <= 2; t++) {
        aniso_variance_result *r;
#ifdef _OPENMP
        omp_set_num_threads((int) t);
#endif
        r = sweep(s, f, &o);
        for (i = 0; i < r->count; i++) {
            const aniso_variance_point *p = &r->points[i];
            aniso_variance_point q;
            aniso_pointset *ps = NULL;
            double *est = malloc(R * sizeof *est), mean = 0.0;
            size_t P = p->predicted_realizations, n = ns[i];
            ck_assert(est != NULL);
            ck_assert_int_eq(aniso_sampler_generate_range(s, n, o.seed, 0, R, &ps), 0);
            ck_assert_int_eq(aniso_variance_estimates(ps, 0, f, &o, est), 0);
            ck_assert_int_eq(aniso_variance_statistics(est, R, aniso_integrand_integral(f), 0,
                                                       o.confidence, &q), 0);
            ck_assert_uint_eq(p->realizations, R);
            ck_assert(memcmp(&p->variance, &q.variance, sizeof(double)) == 0);
            ck_assert(memcmp(&p->mean, &q.mean, sizeof(double)) == 0);
            ck_assert(memcmp(&p->dof, &q.dof, sizeof(double)) == 0);
            ck_assert_uint_eq(P, Pexp[i]);
            /* The prediction's mean: compensated in the library, plain
             * here, so equal to rounding (P <= 203 terms of one sign). */
            for (j = 0; j < P; j++) {
                double v;
                ck_assert_int_eq(aniso_variance_dual_form(aniso_pointset_const_data(ps, j), n,
                                                          f, &v), 0);
                mean += v;
            }
            mean /= (double) P;
            ck_assert_msg(fabs(mean - p->predicted) <= 1e-12 * fabs(mean),
                          "N = %zu: predicted %.17g, dual forms %.17g", n, p->predicted, mean);
            aniso_pointset_free(ps);
            free(est);
        }
        aniso_variance_result_free(r);
    }
    aniso_sampler_free(s);
    aniso_integrand_free(f);
}
END_TEST

START_TEST(test_pointsets_match_sweep)
{
    /* The same realisations given as point sets get the same shifts:
     * identical results. */
    aniso_integrand *f = make("gaussian", NULL);
    aniso_sampler *s = sampler("nrooks", 2);
    size_t ns[2] = { 32, 128 }, i;
    aniso_pointset *ps[2];
    aniso_variance_options o;
    aniso_variance_result *a, *b = NULL;
    aniso_variance_options_default(&o);
    o.n_list = ns;
    o.n_count = 2;
    o.realizations = 200;
    o.seed = 3;
    a = sweep(s, f, &o);
    for (i = 0; i < 2; i++)
        ck_assert_int_eq(aniso_sampler_generate(s, ns[i], 200, 3, &ps[i]), 0);
    ck_assert_int_eq(aniso_variance_sweep_pointsets((const aniso_pointset *const *) ps, 2, f,
                                                    &o, &b), 0);
    same_results(a, b);
    for (i = 0; i < 2; i++)
        aniso_pointset_free(ps[i]);
    aniso_variance_result_free(a);
    aniso_variance_result_free(b);
    aniso_sampler_free(s);
    aniso_integrand_free(f);
}
END_TEST

/* ---- the light-field shear ------------------------------------------------------------------- */

START_TEST(test_lightfield_shear_same_for_every_s)
{
    /* Single plane with a tiling texture, L = T(x - s u, y - s v): with
     * the samples sheared by the same s the estimate is the 2-D estimate
     * (1/N) sum T(x_k, y_k) of the texture, for every s (integer or not),
     * to rounding (1e-12: 256 terms of T <= 1, each argument off by a few
     * ulps of s u <= 4).  With the Cranley-Patterson shift d, applied before
     * the shear, it is the 2-D estimate of T at frac(x + d), again for
     * every real s: x' - s u' = frac(x + dx) + integer. */
    aniso_sampler *smp = sampler("random", 4);
    aniso_pointset *ps = NULL;
    double svals[7] = { -2.5, 0.3, 0.5, 1.0, 1.7, 2.0, -3.0 }, est[4];
    size_t n = 256, R = 4, r, k;
    int i;
    ck_assert_int_eq(aniso_sampler_generate(smp, n, R, 13, &ps), 0);
    for (i = 0; i < 7; i++) {
        aniso_integrand_params p;
        aniso_integrand *f;
        aniso_variance_options o;
        aniso_integrand_params_default(&p);
        p.shear = svals[i];
        f = make("lightfield", &p);
        aniso_variance_options_default(&o);
        o.seed = 77;
        o.shear_set = 1;
        o.shear = svals[i];
        o.no_shift = 1;
        ck_assert_int_eq(aniso_variance_estimates(ps, 0, f, &o, est), 0);
        for (r = 0; r < R; r++) {
            const double *x = aniso_pointset_const_data(ps, r);
            double s2 = 0.0;
            for (k = 0; k < n; k++)
                s2 += aniso_integrand_texture(f, x[4 * k], x[4 * k + 1]);
            ck_assert_msg(fabs(est[r] - s2 / n) < 1e-12, "s=%g r=%zu: %.17g vs %.17g",
                          svals[i], r, est[r], s2 / n);
        }
        o.no_shift = 0;
        ck_assert_int_eq(aniso_variance_estimates(ps, 0, f, &o, est), 0);
        for (r = 0; r < R; r++) {
            const double *x = aniso_pointset_const_data(ps, r);
            double sh[4], s2 = 0.0;
            aniso_transform_shift_vector(aniso_variance_shift_seed(77, n), r, 4, sh);
            for (k = 0; k < n; k++)
                s2 += aniso_integrand_texture(f, aniso_transform_frac(x[4 * k] + sh[0]),
                                              aniso_transform_frac(x[4 * k + 1] + sh[1]));
            ck_assert_msg(fabs(est[r] - s2 / n) < 1e-12, "shifted s=%g r=%zu: %.17g vs %.17g",
                          svals[i], r, est[r], s2 / n);
        }
        aniso_integrand_free(f);
    }
    aniso_pointset_free(ps);
    aniso_sampler_free(smp);
}
END_TEST

START_TEST(test_lightfield_shear_slopes)
{
    /* The case: stratified2d (strata in (x, y)) on a light field of
     * plane shear s, sheared by s, is 2-D stratified integration of the
     * smooth texture T, so Var ~ N^-2 (doc/theory.md section 4: jitter on
     * a smooth 2-D function), for every s.  The estimates at s = 0.5 and
     * s = 1.7 equal those at s = 1 to rounding (previous test), so the
     * three sweeps give the same variances to 1e-6 relative and the same
     * slopes to 1e-6; before the fix s = 0.5 gave -1.04.  The slope itself
     * has a standard error near 0.03 (R = 200, nu = 199 per point: sd of
     * ln v ~ 0.1 over 7 points spanning ln 64 = 4.2): -2 +- 0.3 is ten
     * standard errors, room for the pre-asymptotic curvature. */
    aniso_sampler *smp = sampler("stratified2d", 4);
    double svals[3] = { 1.0, 0.5, 1.7 }, slope1 = NAN;
    aniso_variance_result *r1 = NULL;
    int i;
    for (i = 0; i < 3; i++) {
        aniso_integrand_params p;
        aniso_integrand *f;
        aniso_variance_options o;
        aniso_variance_result *r;
        size_t k;
        aniso_integrand_params_default(&p);
        p.shear = svals[i];
        f = make("lightfield", &p);
        aniso_variance_options_default(&o);
        o.n_min = 64;
        o.n_max = 4096;
        o.realizations = 200;
        o.seed = 5;
        o.shear_set = 1;
        o.shear = svals[i];
        r = sweep(smp, f, &o);
        ck_assert_msg(r->fit.slope < -1.7 && r->fit.slope > -2.3, "s=%g: slope %.3f",
                      svals[i], r->fit.slope);
        if (i == 0) {
            slope1 = r->fit.slope;
            r1 = r;
        } else {
            ck_assert_msg(fabs(r->fit.slope - slope1) < 1e-6, "s=%g: slope %.6f vs %.6f at s=1",
                          svals[i], r->fit.slope, slope1);
            for (k = 0; k < r->count; k++)
                ck_assert(fabs(r->points[k].variance / r1->points[k].variance - 1.0) < 1e-6);
            aniso_variance_result_free(r);
        }
        aniso_integrand_free(f);
    }
    aniso_variance_result_free(r1);
    aniso_sampler_free(smp);
}
END_TEST

/* ---- errors and output ------------------------------------------------------------------------- */

START_TEST(test_errors)
{
    aniso_integrand *f = make("disk", NULL), *b = make("ball", NULL);
    aniso_sampler *s = sampler("jitter", 2);
    aniso_variance_options o;
    aniso_variance_result *r = NULL;
    size_t bad[1] = { 17 };
    aniso_variance_options_default(&o);
    ck_assert_int_eq(aniso_variance_sweep(s, b, &o, &r), ANISO_EINVAL);
    o.shear_set = 1;
    o.shear = 1.0;
    ck_assert_int_eq(aniso_variance_sweep(s, f, &o, &r), ANISO_EINVAL);
    ck_assert(strstr(aniso_error_message(), "4-D") != NULL);
    aniso_variance_options_default(&o);
    o.realizations = 1;
    ck_assert_int_eq(aniso_variance_sweep(s, f, &o, &r), ANISO_EINVAL);
    aniso_variance_options_default(&o);
    o.n_list = bad;
    o.n_count = 1;
    ck_assert_int_eq(aniso_variance_sweep(s, f, &o, &r), ANISO_EINVAL);
    aniso_variance_options_default(&o);
    o.n_min = 17;
    o.n_max = 24;
    ck_assert_int_eq(aniso_variance_sweep(s, f, &o, &r), ANISO_EINVAL);
    ck_assert(r == NULL);
    aniso_sampler_free(s);
    aniso_integrand_free(f);
    aniso_integrand_free(b);
}
END_TEST

START_TEST(test_csv)
{
    aniso_integrand *f = make("step", NULL);
    aniso_sampler *s = sampler("multijitter", 2);
    aniso_variance_options o;
    aniso_variance_result *r;
    char line[512];
    FILE *fp = tmpfile();
    size_t rows = 0;
    aniso_variance_options_default(&o);
    o.n_min = 16;
    o.n_max = 1024;
    o.realizations = 100;
    o.predict_max_n = 100;
    r = sweep(s, f, &o);
    ck_assert_int_eq(aniso_variance_write_csv(r, fp), 0);
    rewind(fp);
    ck_assert(fgets(line, sizeof line, fp) != NULL);
    ck_assert_str_eq(line, "n,variance,lower,upper,predicted\n");
    while (fgets(line, sizeof line, fp)) {
        size_t n;
        double v, lo, hi;
        char pred[64];
        ck_assert_int_eq(sscanf(line, "%zu,%lg,%lg,%lg,%63s", &n, &v, &lo, &hi, pred), 5);
        ck_assert_uint_eq(n, r->points[rows].n);
        ck_assert(lo <= v && v <= hi);
        if (n > 100)
            ck_assert_str_eq(pred, "nan");
        rows++;
    }
    ck_assert_uint_eq(rows, r->count);
    /* Multi-jitter on an axis-aligned step: about N^-2 (doc/theory.md); a loose
     * sanity bound on the sweep's slope. */
    ck_assert_msg(r->fit.slope < -1.6, "slope %.3f", r->fit.slope);
    fclose(fp);
    aniso_variance_result_free(r);
    aniso_sampler_free(s);
    aniso_integrand_free(f);
}
END_TEST

START_TEST(test_slope_jackknife_correlated)
{
    /* The jackknife error on estimates correlated across N, as a sampler
     * that reuses its streams across N makes them: m = 8 values of N
     * (16 .. 2048), R = 64 realisations, e_ir = sigma_i z_ir with
     * sigma_i^2 = N_i^-1.5 and z_ir = sqrt(rho) xi_{h(i) r} + sqrt(1 - rho)
     * eta_ir, h(i) the half (low four N, high four) of point i, rho = 0.9,
     * all standard normal: Corr(z_i, z_j) = rho within a half, 0 across.
     * For normal estimates Cov(ln v_i, ln v_j) = 2 Corr_ij^2 / (R - 1) to
     * first order, so with the fit's fixed weights (equal here, R - 1 at
     * every N) Var(slope) = 2/(R - 1) sum_ij c_i c_j Corr_ij^2, c the OLS
     * coefficients: 2.79 times the independent-points value 2/(R - 1)
     * sum c_i^2 (computed below and checked > 2), so an error that
     * ignored the covariance would fail every check.  2000 trials: the
     * empirical variance of the slope within 20 % of that (its relative
     * sd is sqrt(2/2000) = 3.2 %, plus an O(1/R) delta-method bias); the
     * mean reported slope_se^2 within 15 % of it (each has relative sd
     * about sqrt(2/slope_nu), nu ~ 60, so the mean's is 0.4 %; the jackknife
     * is biased by O(1/R)); coverage of -1.5 within 0.95 +- 5 sqrt(0.95
     * 0.05/2000) = [0.926, 0.974].  Failure probability < 1e-5. */
    enum { M = 8, R = 64 };
    const double rho = 0.9;
    gsl_rng *rng = aniso_rng_alloc(29, 0);
    double n[M], x[M], c[M], xbar = 0, sxx = 0, var_an = 0, var_ind = 0;
    double est[M * R], sum = 0, sum2 = 0, sse2 = 0;
    size_t Rs[M], covered = 0, trials = 2000, t;
    int i, j, r;
    for (i = 0; i < M; i++) {
        n[i] = 16.0 * pow(2.0, i);
        x[i] = log(n[i]);
        xbar += x[i] / M;
        Rs[i] = R;
    }
    for (i = 0; i < M; i++)
        sxx += (x[i] - xbar) * (x[i] - xbar);
    for (i = 0; i < M; i++)
        c[i] = (x[i] - xbar) / sxx;
    for (i = 0; i < M; i++)
        for (j = 0; j < M; j++) {
            double corr = i == j ? 1.0 : (i < M / 2) == (j < M / 2) ? rho : 0.0;
            var_an += 2.0 / (R - 1) * c[i] * c[j] * corr * corr;
        }
    for (i = 0; i < M; i++)
        var_ind += 2.0 / (R - 1) * c[i] * c[i];
    ck_assert_msg(var_an > 2.0 * var_ind, "%g vs %g", var_an, var_ind);
    for (t = 0; t < trials; t++) {
        aniso_variance_fit fit;
        for (r = 0; r < R; r++) {
            double xi[2] = { gsl_ran_ugaussian(rng), gsl_ran_ugaussian(rng) };
            for (i = 0; i < M; i++) {
                double z = sqrt(rho) * xi[i < M / 2 ? 0 : 1]
                           + sqrt(1.0 - rho) * gsl_ran_ugaussian(rng);
                est[i * R + r] = 1.0 + pow(n[i], -0.75) * z;
            }
        }
        ck_assert_int_eq(aniso_variance_fit_slope_estimates(n, est, R, Rs, M, 0, 1.0, 0.95,
                                                            &fit), 0);
        sum += fit.slope;
        sum2 += fit.slope * fit.slope;
        sse2 += fit.slope_se * fit.slope_se;
        covered += fit.slope_lo <= -1.5 && -1.5 <= fit.slope_hi;
        ck_assert(fit.slope_nu >= 1.0);
    }
    {
        double mean = sum / trials, evar = sum2 / trials - mean * mean;
        ck_assert_msg(fabs(evar / var_an - 1.0) < 0.2, "empirical var %g vs %g", evar, var_an);
        ck_assert_msg(fabs(sse2 / trials / var_an - 1.0) < 0.15, "mean se^2 %g vs %g",
                      sse2 / trials, var_an);
        ck_assert_msg((double) covered / trials >= 0.926 && (double) covered / trials <= 0.974,
                      "coverage %.4f", (double) covered / trials);
    }
    gsl_rng_free(rng);
}
END_TEST

/* Each test is its own case (CK_RUN_CASE=name runs one); the slow
 * statistical ones only at ANISO_TEST_LEVEL=expensive. */
int
main(void)
{
    Suite *s = suite_create("variance");
    int expensive = aniso_test_expensive();
    size_t i;
    const struct {
        const char *name;
        const TTest *test;
        int expensive;
    } tests[] = {
        { "cosine_variance", test_cosine_variance, 1 },
        { "dual_form_fixed_set", test_dual_form_fixed_set, 0 },
        { "sweep_prediction_agrees", test_sweep_prediction_agrees, 1 },
        { "prediction_cap_and_unknown_acf", test_prediction_cap_and_unknown_acf, 0 },
        { "slope_exact", test_slope_exact, 0 },
        { "slope_synthetic_noise", test_slope_synthetic_noise, 0 },
        { "slope_jackknife_correlated", test_slope_jackknife_correlated, 0 },
        { "slope_lack_of_fit_widens", test_slope_lack_of_fit_widens, 0 },
        { "slope_staircase_is_lack_of_fit", test_slope_staircase_is_lack_of_fit, 0 },
        { "identity_self_check", test_identity_self_check, 0 },
        { "chisq_interval_coverage", test_chisq_interval_coverage, 0 },
        { "no_shift_deterministic", test_no_shift_deterministic, 0 },
        { "thread_count_independence", test_thread_count_independence, 0 },
        { "work_items_match_definition", test_work_items_match_definition, 0 },
        { "pointsets_match_sweep", test_pointsets_match_sweep, 0 },
        { "lightfield_shear_same_for_every_s", test_lightfield_shear_same_for_every_s, 0 },
        { "lightfield_shear_slopes", test_lightfield_shear_slopes, 0 },
        { "errors", test_errors, 0 },
        { "csv", test_csv, 0 },
    };

    gsl_set_error_handler_off();
    for (i = 0; i < sizeof tests / sizeof tests[0]; i++) {
        TCase *tc;
        if (tests[i].expensive && !expensive)
            continue;
        tc = tcase_create(tests[i].name);
        tcase_set_timeout(tc, 600);
        tcase_add_test(tc, tests[i].test);
        suite_add_tcase(s, tc);
    }
    if (!expensive)
        printf("variance: the slow statistical cases run with ANISO_TEST_LEVEL=expensive\n");
    return aniso_test_run(s);
}
