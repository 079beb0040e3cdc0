/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_fit.c: log-log slopes, the monomial model on exact profiles, and
 * the fitted b_k, rho_k and c_k of the built-in samplers against theory.
 *
 * Tolerances.  The fit has no closed-form sampling law, so the spreads
 * below were measured over independent seeds (mean +- standard deviation)
 * and each band is at least 4 standard deviations beyond the measured bias,
 * which makes a failure of a correct implementation rarer than about 1e-4:
 *  - jitter N = 4096 (m = 64), R = 256 axis profile: b_k 1.993 +- 0.019,
 *    rho_k / (sqrt(3) m / pi) 1.010 +- 0.022 (R = 512 here: sd / sqrt 2);
 *    bands 2 +- 0.2 (10 sd) and 10 % (5.8 sd).
 *  - random N = 1024, R = 32, axis: b_k 0.006 +- 0.011; band 0 +- 0.2.
 *  - multijitter axes, N = 256, 1024, 4096, R = 32: c_k 0.996 +- 0.004;
 *    band 1 +- 0.05 (11 sd).
 *  - multijitter diagonal (1,1), N = 4096, 16384, 65536: c_k 0.483 +- 0.017
 *    at R = 64; R = 256 here (sd ~0.0085): band 1/2 +- 0.05, 3.9 sd beyond
 *    the bias.  This is the tightest of the bands.
 */
#include <config.h>

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/error.h"
#include "spectrum/fit.h"
#include "core/pointset.h"
#include "spectrum/profile.h"
#include "samplers/sampler.h"
#include "theory/floor.h"

static aniso_profile *
line_profile(const char *name, size_t n, size_t R, uint64_t seed, long p, long q, size_t jmax)
{
    aniso_sampler *s;
    aniso_pointset *ps;
    aniso_profile_options po = aniso_profile_options_default();
    aniso_profile *pr;
    const long dir[2] = { p, q };
    ck_assert_msg(aniso_sampler_alloc(name, 2, &s) == 0, "%s", aniso_error_message());
    ck_assert_msg(aniso_sampler_generate(s, n, R, seed, &ps) == 0, "%s", aniso_error_message());
    aniso_sampler_free(s);
    po.jmax = jmax;
    ck_assert_msg(aniso_profile_line(ps, dir, &po, &pr) == 0, "%s", aniso_error_message());
    aniso_pointset_free(ps);
    return pr;
}

START_TEST(test_loglog)
{
    double x[6], y[6], sig[6];
    aniso_slope sl;
    size_t i;
    for (i = 0; i < 6; i++) {
        x[i] = 1.0 + i;
        y[i] = 3.0 * pow(x[i], 2.5) * (1.0 + ((i % 2) ? 0.01 : -0.01));
        sig[i] = 0.01;
    }
    ck_assert_int_eq(aniso_fit_loglog(x, y, NULL, 6, 0.95, 0, &sl), 0);
    ck_assert_double_eq_tol(sl.slope, 2.5, 0.02);
    ck_assert(sl.residual_scaled);
    ck_assert(sl.slope_ci[0] < sl.slope && sl.slope < sl.slope_ci[1]);
    ck_assert_double_eq_tol(exp(sl.intercept), 3.0, 0.05);
    ck_assert_int_eq(aniso_fit_loglog(x, y, sig, 6, 0.95, 0, &sl), 0);
    ck_assert(!sl.residual_scaled);
    /* known sigma: se = sigma / sqrt(sum (log x - mean)^2) */
    {
        double m = 0.0, sxx = 0.0;
        for (i = 0; i < 6; i++)
            m += log(x[i]) / 6.0;
        for (i = 0; i < 6; i++)
            sxx += (log(x[i]) - m) * (log(x[i]) - m);
        ck_assert_double_eq_tol(sl.slope_se, 0.01 / sqrt(sxx), 1e-12);
    }
    ck_assert_int_eq(aniso_fit_loglog(x, y, NULL, 1, 0.95, 0, &sl), ANISO_EINVAL);
}
END_TEST

START_TEST(test_monomial_exact_model)
{
    /* gamma (rho / rho_k)^b below the knee, gamma beyond: recovered */
    double rho[400], y[400], c[400];
    aniso_profile_fit f;
    size_t i;
    for (i = 0; i < 400; i++) {
        rho[i] = 1.0 + i;
        c[i] = 1.0;
        y[i] = rho[i] < 50.0 ? 0.8 * pow(rho[i] / 50.0, 1.5) : 0.8;
    }
    ck_assert_int_eq(aniso_fit_monomial(rho, y, c, 400, NULL, &f), 0);
    ck_assert(f.converged);
    ck_assert(!f.flat);
    ck_assert_double_eq_tol(f.b_k, 1.5, 1e-9);
    ck_assert_double_eq_tol(f.gamma_k, 0.8, 1e-12);
    ck_assert_double_eq_tol(f.rho_k, 50.0, 1e-6);
    ck_assert_double_eq_tol(f.N_k, 50.0 / ANISO_FIT_ALPHA, 1e-5);
    ck_assert_double_eq_tol(f.band_rho_max, 12.0, 1e-12);
    /* flat */
    for (i = 0; i < 400; i++)
        y[i] = 1.0;
    ck_assert_int_eq(aniso_fit_monomial(rho, y, c, 400, NULL, &f), 0);
    ck_assert(f.flat);
    ck_assert(isnan(f.rho_k));
    ck_assert_double_eq_tol(f.b_k, 0.0, 1e-12);
}
END_TEST

START_TEST(test_jitter_b_and_rho)
{
    aniso_profile *p = line_profile("jitter", 4096, 512, 7, 1, 0, 256);
    aniso_fit_options fo = aniso_fit_options_default();
    aniso_profile_fit f;
    double want = sqrt(3.0) * 64.0 / M_PI;
    fo.no_bootstrap = 1;
    ck_assert_int_eq(aniso_fit_profile(p, &fo, &f), 0);
    ck_assert_msg(fabs(f.b_k - 2.0) < 0.2, "jitter b_k = %g", f.b_k);
    ck_assert_msg(fabs(f.rho_k / want - 1.0) < 0.1, "jitter rho_k = %g, want %g", f.rho_k, want);
    ck_assert_msg(fabs(f.N_k / 64.0 - 1.0) < 0.1, "jitter N_k = %g", f.N_k);
    ck_assert(!f.flat);
    ck_assert_int_eq(f.intervals, ANISO_FIT_CI_RESIDUALS);
    aniso_profile_fit_clear(&f);
    aniso_profile_free(p);
}
END_TEST

START_TEST(test_random_flat)
{
    aniso_profile *p = line_profile("random", 1024, 32, 8, 1, 0, 0);
    aniso_fit_options fo = aniso_fit_options_default();
    aniso_profile_fit f;
    fo.bootstrap = 50;
    ck_assert_int_eq(aniso_fit_profile(p, &fo, &f), 0);
    ck_assert_msg(fabs(f.b_k) < 0.2, "random b_k = %g", f.b_k);
    ck_assert(f.flat);
    ck_assert(isnan(f.rho_k));
    ck_assert_int_eq(f.intervals, ANISO_FIT_CI_BOOTSTRAP);
    ck_assert(f.b_k_ci[0] <= f.b_k && f.b_k <= f.b_k_ci[1]);
    aniso_profile_fit_clear(&f);
    aniso_profile_free(p);
}
END_TEST

static aniso_growth
multijitter_growth(long p, long q, size_t R, size_t lo, size_t hi, uint64_t seed)
{
    aniso_profile_fit f[8];
    aniso_fit_options fo = aniso_fit_options_default();
    aniso_growth g;
    double nv[8];
    size_t k = 0, n, i;
    fo.bootstrap = 100;
    for (n = lo; n <= hi; n *= 4, k++) {
        size_t jmax = (p && q) ? (size_t) (6.0 * sqrt((double) n)) : 3 * n;
        aniso_profile *pr = line_profile("multijitter", n, R, seed + k, p, q, jmax);
        fo.seed = seed + k;
        ck_assert_int_eq(aniso_fit_profile(pr, &fo, &f[k]), 0);
        nv[k] = (double) n;
        aniso_profile_free(pr);
    }
    ck_assert_int_eq(aniso_fit_growth(nv, f, k, 0.95, &g), 0);
    ck_assert_int_eq(g.intervals, ANISO_FIT_CI_BOOTSTRAP);
    ck_assert_uint_eq(g.npoints, k);
    for (i = 0; i < k; i++)
        aniso_profile_fit_clear(&f[i]);
    return g;
}

START_TEST(test_multijitter_axes_c)
{
    aniso_growth gx = multijitter_growth(1, 0, 32, 256, 4096, 100);
    aniso_growth gy = multijitter_growth(0, 1, 32, 256, 4096, 200);
    ck_assert_msg(fabs(gx.c_k - 1.0) < 0.05, "multijitter x axis c_k = %g", gx.c_k);
    ck_assert_msg(fabs(gy.c_k - 1.0) < 0.05, "multijitter y axis c_k = %g", gy.c_k);
    ck_assert(gx.c_k_ci[0] < gx.c_k_ci[1]);
}
END_TEST

START_TEST(test_multijitter_diagonal_c)
{
    aniso_growth g = multijitter_growth(1, 1, 256, 4096, 65536, 300);
    ck_assert_msg(fabs(g.c_k - 0.5) < 0.05, "multijitter diagonal c_k = %g [%g, %g]", g.c_k,
                  g.c_k_ci[0], g.c_k_ci[1]);
}
END_TEST

START_TEST(test_jitter_c_from_small_n)
{
    /* Jitter's expected periodogram is a function of nu / m alone (m = sqrt N
     * strata per axis; doc/theory.md section 1), so every radius of its
     * profile grows as N^(1/2): c = 1/2 exactly.  The case: a sweep
     * from N = 16 (as point files 16..4096) gave c = 1/3, because the knee
     * fit's low band, forced to 4 bins, reaches past the knee at small N.
     * Here the cone verify uses (22.5 degrees, half-angle 15), R = 64,
     * N = 16..4096 by 4: c must hold 1/2 and exclude 1/3 in its 99.9 %
     * bootstrap interval (coverage failure 0.1 % for a random seed; the
     * interval measured at R = 32 is [0.46, 0.54], at R = 128 [0.49, 0.52],
     * so 1/3 is more than 5 half-widths away).  N = 16 does not resolve the
     * half level (its rise starts above the first bin) and is excluded. */
    aniso_sampler *s;
    aniso_profile_fit f[5];
    aniso_fit_options fo = aniso_fit_options_default();
    aniso_profile_options po = aniso_profile_options_default();
    aniso_growth g;
    double nv[5], angle = 22.5;
    size_t k, n;
    ck_assert_int_eq(aniso_sampler_alloc("jitter", 2, &s), 0);
    fo.bootstrap = 100;
    po.half_angle = 15.0;
    for (k = 0, n = 16; n <= 4096; n *= 4, k++) {
        aniso_pointset *ps;
        aniso_profile *pr;
        ck_assert_int_eq(aniso_sampler_generate(s, n, 64, 11, &ps), 0);
        ck_assert_msg(aniso_profile_cones(ps, &angle, 1, &po, &pr) == 0, "%s",
                      aniso_error_message());
        fo.seed = 11 + k;
        ck_assert_int_eq(aniso_fit_profile(pr, &fo, &f[k]), 0);
        nv[k] = (double) n;
        aniso_profile_free(pr);
        aniso_pointset_free(ps);
    }
    ck_assert_int_eq(aniso_fit_growth(nv, f, 5, 0.999, &g), 0);
    ck_assert_int_eq(g.scale, ANISO_GROWTH_HALF_LEVEL);
    ck_assert_int_eq(g.intervals, ANISO_FIT_CI_BOOTSTRAP);
    ck_assert_msg(g.c_k_ci[0] <= 0.5 && 0.5 <= g.c_k_ci[1] && g.c_k_ci[0] > 1.0 / 3.0,
                  "jitter c_k = %.3f [%.3f, %.3f] (from N = %g, %zu excluded)", g.c_k,
                  g.c_k_ci[0], g.c_k_ci[1], g.n_min_used, g.excluded);
    ck_assert(g.n_min_used >= 64.0);
    for (k = 0; k < 5; k++)
        aniso_profile_fit_clear(&f[k]);
    aniso_sampler_free(s);
}
END_TEST

START_TEST(test_growth_residuals)
{
    /* deterministic: no replicates, interval from the residuals */
    aniso_profile_fit f[4];
    double nv[4] = { 64, 256, 1024, 4096 };
    aniso_growth g;
    size_t i;
    memset(f, 0, sizeof f);
    for (i = 0; i < 4; i++)
        f[i].rho_k = 2.0 * pow(nv[i], 0.7) * (1.0 + 0.01 * ((i % 2) ? 1 : -1));
    ck_assert_int_eq(aniso_fit_growth(nv, f, 4, 0.95, &g), 0);
    ck_assert_int_eq(g.intervals, ANISO_FIT_CI_RESIDUALS);
    ck_assert_double_eq_tol(g.c_k, 0.7, 0.01);
    ck_assert(g.c_k_ci[0] < 0.7 && 0.7 < g.c_k_ci[1]);
    f[1].rho_k = f[2].rho_k = f[3].rho_k = NAN;
    ck_assert_int_eq(aniso_fit_growth(nv, f, 4, 0.95, &g), ANISO_EINVAL);
}
END_TEST

/* A sampler whose only randomisation is a toroidal shift (a rank-1 lattice
 * or R_2 with a random shift) gives R copies of one spectrum: |S(k)|^2 does
 * not change under a shift.  Resampling those R sets would give intervals
 * of zero width; the fit must see it from the data and take the residual
 * intervals of a deterministic sampler instead.  The same realisations
 * shifted by nothing but their own jitter keep the bootstrap. */
START_TEST(test_shift_only_realisations)
{
    const size_t n = 1024, R = 16;
    const long dir[2] = { 1, 0 };
    aniso_sampler *s;
    aniso_pointset *one, *ps;
    aniso_profile_options po = aniso_profile_options_default();
    aniso_profile *pr;
    aniso_fit_options fo = aniso_fit_options_default();
    aniso_profile_fit f;
    size_t r, i;
    uint64_t x = 88172645463325252ULL;

    ck_assert_int_eq(aniso_sampler_alloc("jitter", 2, &s), 0);
    ck_assert_int_eq(aniso_sampler_generate(s, n, 1, 5, &one), 0);
    aniso_sampler_free(s);
    ps = aniso_pointset_alloc(n, 2, R);
    ck_assert_ptr_nonnull(ps);
    for (r = 0; r < R; r++) {
        double sh[2], *dst = aniso_pointset_data(ps, r);
        const double *src = aniso_pointset_const_data(one, 0);
        for (i = 0; i < 2; i++) {
            /* xorshift64: any shift in [0,1) will do */
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            sh[i] = (double) (x >> 11) * 0x1.0p-53;
        }
        for (i = 0; i < n; i++) {
            double a = src[2 * i] + sh[0], b = src[2 * i + 1] + sh[1];
            dst[2 * i] = a - floor(a);
            dst[2 * i + 1] = b - floor(b);
        }
    }
    po.jmax = 256;
    ck_assert_int_eq(aniso_profile_line(ps, dir, &po, &pr), 0);
    fo.bootstrap = 64;
    ck_assert_int_eq(aniso_fit_profile(pr, &fo, &f), 0);
    ck_assert_int_eq(f.intervals, ANISO_FIT_CI_RESIDUALS);
    ck_assert_uint_eq(f.nboot, 0);
    aniso_profile_fit_clear(&f);
    aniso_profile_free(pr);
    aniso_pointset_free(ps);
    aniso_pointset_free(one);

    pr = line_profile("jitter", n, R, 5, 1, 0, 256);
    ck_assert_int_eq(aniso_fit_profile(pr, &fo, &f), 0);
    ck_assert_int_eq(f.intervals, ANISO_FIT_CI_BOOTSTRAP);
    ck_assert_uint_eq(f.nboot, 64);
    aniso_profile_fit_clear(&f);
    aniso_profile_free(pr);
}
END_TEST

START_TEST(test_bootstrap_thread_independence)
{
#ifdef _OPENMP
    aniso_profile *p = line_profile("jitter", 1024, 16, 9, 1, 0, 128);
    aniso_fit_options fo = aniso_fit_options_default();
    aniso_profile_fit a, b;
    int saved = omp_get_max_threads();
    fo.bootstrap = 64;
    fo.seed = 3;
    omp_set_num_threads(1);
    ck_assert_int_eq(aniso_fit_profile(p, &fo, &a), 0);
    omp_set_num_threads(2);
    ck_assert_int_eq(aniso_fit_profile(p, &fo, &b), 0);
    omp_set_num_threads(saved);
    ck_assert_uint_eq(a.nboot, 64);
    ck_assert(memcmp(a.boot_rho, b.boot_rho, sizeof(double) * 64) == 0);
    ck_assert(memcmp(a.boot_b, b.boot_b, sizeof(double) * 64) == 0);
    ck_assert(memcmp(a.rho_k_ci, b.rho_k_ci, sizeof a.rho_k_ci) == 0);
    aniso_profile_fit_clear(&a);
    aniso_profile_fit_clear(&b);
    aniso_profile_free(p);
#endif
}
END_TEST

START_TEST(test_outliers)
{
    aniso_profile_fit f[9];
    int flags[9];
    size_t i;
    memset(f, 0, sizeof f);
    for (i = 0; i < 9; i++) {
        f[i].b_k = 2.0;
        f[i].N_k = 64.0;
        f[i].b_k_ci[0] = f[i].b_k_ci[1] = f[i].N_k_ci[0] = f[i].N_k_ci[1] = NAN;
    }
    f[0].N_k = 4096.0;   /* a hairline */
    f[4].b_k = 0.0;      /* a flat direction */
    ck_assert_int_eq(aniso_fit_outliers(f, 9, flags), 0);
    ck_assert_int_eq(flags[0], ANISO_FIT_STANDS_N);
    ck_assert_int_eq(flags[4], ANISO_FIT_STANDS_B);
    for (i = 1; i < 9; i++)
        if (i != 4)
            ck_assert_int_eq(flags[i], 0);
}
END_TEST

START_TEST(test_outliers_family_wise)
{
    /* 36 directions, b_k = 2 [1.8, 2.2] and N_k = 64 [60, 68] except two:
     * b = 3.0 [2.7, 3.3] is outside median + 0.5 at its own 95 % but not
     * after widening to 1 - 0.05/72 (72 tests: z = 3.39 against 1.96, the
     * lower end 3.0 - 0.3 * 1.73 = 2.48 < 2.5); b = 3.5 [3.1, 3.9] still is
     * (3.5 - 0.4 * 1.73 = 2.81 > 2.5). */
    aniso_profile_fit f[36];
    int flags[36];
    size_t i;
    memset(f, 0, sizeof f);
    for (i = 0; i < 36; i++) {
        f[i].b_k = 2.0;
        f[i].b_k_ci[0] = 1.8;
        f[i].b_k_ci[1] = 2.2;
        f[i].N_k = 64.0;
        f[i].N_k_ci[0] = 60.0;
        f[i].N_k_ci[1] = 68.0;
    }
    f[3].b_k = 3.0;
    f[3].b_k_ci[0] = 2.7;
    f[3].b_k_ci[1] = 3.3;
    f[7].b_k = 3.5;
    f[7].b_k_ci[0] = 3.1;
    f[7].b_k_ci[1] = 3.9;
    ck_assert_int_eq(aniso_fit_outliers(f, 36, flags), 0);
    for (i = 0; i < 36; i++)
        ck_assert_int_eq(flags[i], i == 7 ? ANISO_FIT_STANDS_B : 0);
    /* With a looser family-wise alpha the widening is smaller: at alpha =
     * 0.999 (z(1 - 0.999/144) = 2.46, factor 1.26: 3.0 - 0.3 * 1.26 = 2.62)
     * direction 3 is flagged. */
    ck_assert_int_eq(aniso_fit_outliers_fw(f, 36, 0.95, 0.999, flags), 0);
    ck_assert_int_eq(flags[3], ANISO_FIT_STANDS_B);
    ck_assert_int_eq(aniso_fit_outliers_fw(f, 36, 0.95, 0.0, flags), ANISO_EINVAL);
}
END_TEST


/* ---- the low-frequency floor (fit.h, theory/floor.h) ---------------------- */

/* An exact floor model max(F, gamma (rho / K)^b) below K, gamma beyond, on
 * bins rho = 1..200: the floor is found, the power law above it is exact
 * (its bins lie beyond rho_f), so b and the knee come out exactly; the
 * level is the band's mean, which includes the first bins of the rise
 * below twice the level, so it lies in [F, 1.5 F]. */
START_TEST(test_floor_exact_model)
{
    double rho[200], y[200], c[200];
    const double F = 0.1, K = 40.0, b = 2.0;
    aniso_profile_fit f;
    size_t i;
    for (i = 0; i < 200; i++) {
        rho[i] = 1.0 + (double) i;
        c[i] = 1.0;
        y[i] = rho[i] < K ? fmax(F, pow(rho[i] / K, b)) : 1.0;
    }
    ck_assert_int_eq(aniso_fit_monomial(rho, y, c, 200, NULL, &f), 0);
    ck_assert_msg(f.floor, "no floor found on an exact floor model");
    ck_assert(f.floor_level >= F && f.floor_level <= 1.5 * F);
    ck_assert_double_eq_tol(f.floor_b, b, 1e-9);
    ck_assert_double_eq_tol(f.floor_knee, K, 1e-6 * K);
    ck_assert_double_eq_tol(f.floor_gamma, 1.0, 1e-12);
    /* rho_f = K (level / gamma)^(1/b): where the fitted law meets the level */
    ck_assert_double_eq_tol(f.floor_rho, K * sqrt(f.floor_level), 1e-6 * K);
    ck_assert(f.floor_bins >= 4);
    /* The same profile without the floor (a pure rho^2 rise) and a level
     * profile at 1 (random sampling) have none. */
    for (i = 0; i < 200; i++)
        y[i] = rho[i] < K ? pow(rho[i] / K, b) : 1.0;
    ck_assert_int_eq(aniso_fit_monomial(rho, y, c, 200, NULL, &f), 0);
    ck_assert(!f.floor);
    ck_assert(isnan(f.floor_level) && isnan(f.floor_rho));
    ck_assert_double_eq_tol(f.b_k, 2.0, 1e-9);
    for (i = 0; i < 200; i++)
        y[i] = 1.0;
    ck_assert_int_eq(aniso_fit_monomial(rho, y, c, 200, NULL, &f), 0);
    ck_assert(!f.floor);
    ck_assert(f.flat);
}
END_TEST

/* No floor where there is none: jitter, random and cmj along the axes and
 * the diagonal, N = 256, 1024, 4096, R = 16.  A false floor needs the
 * first >= 4 bins to sit level below half the high level: jitter's and
 * cmj's rise as rho^2 from the first bin (each bin is >= 4x the first
 * two's level within 2 bins, against the 2x rule), random's bins are
 * means of 16 exponentials around 1 (a mean below 0.5 has probability
 * ~1e-3 per bin, for 4 bins together < 1e-12).  The monomial fit is not
 * touched: random's axis stays flat (N^-1). */
START_TEST(test_floor_none_in_builtins)
{
    static const char *const names[3] = { "jitter", "random", "cmj" };
    static const size_t ns[3] = { 256, 1024, 4096 };
    static const long dirs[3][2] = { { 1, 0 }, { 0, 1 }, { 1, 1 } };
    size_t a, k, j;
    for (a = 0; a < 3; a++)
        for (k = 0; k < 3; k++)
            for (j = 0; j < 3; j++) {
                aniso_profile *p = line_profile(names[a], ns[k], 16, 7, dirs[j][0],
                                                dirs[j][1], 0);
                aniso_fit_options o = aniso_fit_options_default();
                aniso_profile_fit f;
                o.no_bootstrap = 1;
                ck_assert_int_eq(aniso_fit_profile(p, &o, &f), 0);
                ck_assert_msg(!f.floor, "%s N = %zu (%ld,%ld): a floor at %g", names[a], ns[k],
                              dirs[j][0], dirs[j][1], f.floor_level);
                if (a == 1 && j == 0)
                    ck_assert_msg(f.flat, "random N = %zu axis: not flat (b_k %g)", ns[k], f.b_k);
                aniso_profile_fit_clear(&f);
                aniso_profile_free(p);
            }
}
END_TEST

/* A Poisson-disk sampler (tests/poisson_disk: dart throwing at 0.65 of
 * the hexagonal radius, run as exec:) has a floor.  Measured at N = 1024,
 * R = 16 over three directions: F = 0.136 .. 0.153 with 95% intervals of
 * +-0.02 over realisations; the band [0.08, 0.25] is 3 interval
 * half-widths beyond the measured spread either side. */
START_TEST(test_floor_poisson_disk)
{
    aniso_sampler *s;
    aniso_pointset *ps;
    aniso_profile_options po = aniso_profile_options_default();
    aniso_fit_options o = aniso_fit_options_default();
    aniso_profile *p;
    aniso_profile_fit f;
    const long dir[2] = { 1, 0 };
    ck_assert_msg(aniso_sampler_alloc("exec:./poisson_disk {n} {seed} {realization}", 2, &s)
                      == 0, "%s", aniso_error_message());
    ck_assert_msg(aniso_sampler_generate(s, 1024, 16, 1, &ps) == 0, "%s",
                  aniso_error_message());
    aniso_sampler_free(s);
    ck_assert_int_eq(aniso_profile_line(ps, dir, &po, &p), 0);
    aniso_pointset_free(ps);
    o.bootstrap = 50;
    ck_assert_int_eq(aniso_fit_profile(p, &o, &f), 0);
    ck_assert_msg(f.floor, "no floor for Poisson disk");
    ck_assert_msg(f.floor_level > 0.08 && f.floor_level < 0.25, "floor %g", f.floor_level);
    ck_assert(f.floor_level_ci[0] < f.floor_level && f.floor_level < f.floor_level_ci[1]);
    ck_assert(f.floor_rho > 1.0 && f.floor_rho < f.floor_knee);
    aniso_profile_fit_clear(&f);
    aniso_profile_free(p);
}
END_TEST

/* The floor rule's parts against their closed forms in 2-D, worked by hand:
 * worst class w = min(1, rho^-3), shells rho d rho; with rho_f > 1 and
 * b = 2 the floor's part is F (1/2 + (1 - 1/rho_f)), the power law's
 * gamma K^-2 (K - rho_f) + gamma / K.  Best class w = exp(-rho^2): the
 * floor's part F (1 - exp(-rho_f^2)) / 2, the power law's gamma K^-2
 * [(rho^2 + 1) exp(-rho^2) / 2] from K to rho_f, plus gamma exp(-K^2) / 2. */
START_TEST(test_floor_rule_parts)
{
    aniso_floor_model m = { .level = 0.14, .level_growth = 0.0, .rho_f = 13.5, .b = 2.0,
                            .gamma = 1.0, .c = 0.5, .n0 = 1024.0, .d = 2 };
    double fp, pp, K, rf;
    ck_assert_int_eq(aniso_floor_parts(ANISO_RATE_WORST, &m, 1024.0, &fp, &pp), 0);
    K = 13.5 * sqrt(1.0 / 0.14);
    ck_assert_double_eq_tol(fp, 0.14 * (1.5 - 1.0 / 13.5), 1e-12);
    ck_assert_double_eq_tol(pp, (K - 13.5) / (K * K) + 1.0 / K, 1e-12);
    /* at 4x the N, rho_f and K double (c = 1/2) */
    ck_assert_int_eq(aniso_floor_parts(ANISO_RATE_WORST, &m, 4096.0, &fp, &pp), 0);
    rf = 27.0;
    K = rf * sqrt(1.0 / 0.14);
    ck_assert_double_eq_tol(fp, 0.14 * (1.5 - 1.0 / rf), 1e-12);
    ck_assert_double_eq_tol(pp, (K - rf) / (K * K) + 1.0 / K, 1e-12);
    m.rho_f = 0.5;
    m.level = 0.2;
    m.n0 = 1.0;
    K = 0.5 * sqrt(5.0);
    ck_assert_int_eq(aniso_floor_parts(ANISO_RATE_BEST, &m, 1.0, &fp, &pp), 0);
    ck_assert_double_eq_tol(fp, 0.2 * (1.0 - exp(-0.25)) / 2.0, 1e-12);
    ck_assert_double_eq_tol(pp, ((0.25 + 1.0) * exp(-0.25) - (K * K + 1.0) * exp(-K * K))
                                        / (2.0 * K * K) + exp(-K * K) / 2.0, 1e-12);
    m.b = -1.0;
    ck_assert_int_eq(aniso_floor_parts(ANISO_RATE_BEST, &m, 1.0, &fp, &pp), ANISO_EINVAL);
    aniso_error_clear();
}
END_TEST

/* The rates: a constant floor gives N^-1 asymptotically and the monomial
 * rate of (b, c) before (worst, b = 2, c = 1/2 in 2-D: N^-3/2); at the
 * cross-over the two parts are equal, below it the power law's is the
 * larger, above it the floor's.  A floor falling as N^-1 (g = -1) has the
 * rate N^-2, faster than N^-3/2: the power law's rate holds and the floor
 * never takes over. */
START_TEST(test_floor_rule_rates)
{
    aniso_floor_model m = { .level = 0.14, .level_growth = 0.0, .rho_f = 13.5, .b = 2.0,
                            .gamma = 1.0, .c = 0.5, .n0 = 1024.0, .d = 2 };
    aniso_floor_prediction pr;
    double fp, pp;
    char text[48];
    ck_assert_int_eq(aniso_floor_predict(ANISO_RATE_WORST, &m, &pr), 0);
    aniso_floor_rate_text(&pr.asymptotic, text, sizeof text);
    ck_assert_str_eq(text, "N^-1");
    aniso_floor_rate_text(&pr.pre, text, sizeof text);
    ck_assert_str_eq(text, "N^-3/2");
    ck_assert(pr.n_cross > 1.0 && isfinite(pr.n_cross));
    ck_assert_int_eq(aniso_floor_parts(ANISO_RATE_WORST, &m, pr.n_cross, &fp, &pp), 0);
    ck_assert_double_eq_tol(fp / pp, 1.0, 1e-6);
    ck_assert_int_eq(aniso_floor_parts(ANISO_RATE_WORST, &m, pr.n_cross / 2, &fp, &pp), 0);
    ck_assert(fp < pp);
    ck_assert_int_eq(aniso_floor_parts(ANISO_RATE_WORST, &m, pr.n_cross * 2, &fp, &pp), 0);
    ck_assert(fp > pp);
    ck_assert(pr.share_n0 > 0.5); /* n0 = 1024 lies beyond the cross-over */
    m.level_growth = -1.0;
    ck_assert_int_eq(aniso_floor_predict(ANISO_RATE_WORST, &m, &pr), 0);
    aniso_floor_rate_text(&pr.asymptotic, text, sizeof text);
    ck_assert_str_eq(text, "N^-3/2");
    ck_assert(isinf(pr.n_cross));
    m.level_growth = 0.0;
    m.gamma = 0.1; /* a "floor" at the high level is no floor */
    ck_assert_int_eq(aniso_floor_predict(ANISO_RATE_WORST, &m, &pr), ANISO_EINVAL);
    aniso_error_clear();
}
END_TEST

static Suite *
suite(void)
{
    Suite *s = suite_create("fit");
    TCase *t = tcase_create("fits");
    tcase_set_timeout(t, 600);
    tcase_add_test(t, test_loglog);
    tcase_add_test(t, test_monomial_exact_model);
    tcase_add_test(t, test_growth_residuals);
    tcase_add_test(t, test_shift_only_realisations);
    tcase_add_test(t, test_jitter_c_from_small_n);
    tcase_add_test(t, test_outliers);
    tcase_add_test(t, test_outliers_family_wise);
    tcase_add_test(t, test_bootstrap_thread_independence);
    tcase_add_test(t, test_jitter_b_and_rho);
    tcase_add_test(t, test_random_flat);
    tcase_add_test(t, test_multijitter_axes_c);
    tcase_add_test(t, test_multijitter_diagonal_c);
    tcase_add_test(t, test_floor_exact_model);
    tcase_add_test(t, test_floor_none_in_builtins);
    tcase_add_test(t, test_floor_poisson_disk);
    tcase_add_test(t, test_floor_rule_parts);
    tcase_add_test(t, test_floor_rule_rates);
    suite_add_tcase(s, t);
    return s;
}

#include "testutil.h"

int
main(void)
{
    return aniso_test_run(suite());
}
