/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_profile.c: line spectra along lattice directions (against the 2-D
 * spectrum at j (p, q) and a naive sum in 4-D), the NUFFT line path, PSA's
 * radial statistics, cone profiles against the spectrum they average,
 * lattice-direction detection, and the profile sweep against its parts
 * (same bits, any thread count, failures kept where they happen). */
#include <config.h>

#include <check.h>
#include <math.h>
#ifdef _OPENMP
#include <omp.h>
#else
#define omp_set_num_threads(t) ((void) (t))
#endif
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/pointset.h"
#include "spectrum/profile.h"
#include "core/rng.h"
#include "samplers/sampler.h"
#include "spectrum/spectrum.h"
#include "spectrum/sweep.h"

#include "testutil.h"

/* The shared helper under the name the tests below use. */
#define uniform_set testutil_uniform_set

START_TEST(test_line_equals_lattice_points)
{
    aniso_pointset *ps = uniform_set(400, 2, 3, 41);
    aniso_spectrum_options o = aniso_spectrum_options_default(30);
    aniso_spectrum *s;
    static const long dirs[][2] = { { 1, 0 }, { 0, 1 }, { 1, 1 }, { -1, 1 }, { 2, -1 }, { 3, 1 } };
    double line[31];
    size_t i;
    long j;
    o.path = ANISO_SPECTRUM_EXACT;
    ck_assert_int_eq(aniso_spectrum_compute(ps, &o, &s), 0);
    for (i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
        long jmax = 30 / (labs(dirs[i][0]) > labs(dirs[i][1]) ? labs(dirs[i][0]) : labs(dirs[i][1]));
        ck_assert_int_eq(aniso_profile_line_spectrum(ps, dirs[i], (size_t) jmax, ANISO_SPECTRUM_EXACT, 0,
                                             line, NULL, NULL), 0);
        for (j = 0; j <= jmax; j++) {
            double want = aniso_spectrum_at(s, j * dirs[i][0], j * dirs[i][1]);
            ck_assert_msg(fabs(line[j] - want) < 1e-12 * 400, "dir (%ld,%ld) j %ld: %g vs %g",
                          dirs[i][0], dirs[i][1], j, line[j], want);
        }
    }
    aniso_spectrum_free(s);
    aniso_pointset_free(ps);
}
END_TEST

START_TEST(test_line_4d_naive_and_nufft)
{
    /* a lattice direction of R^4: far beyond any 2-D window */
    aniso_pointset *ps = uniform_set(300, 4, 2, 42);
    const long dir[4] = { 1, -2, 0, 3 };
    const size_t J = 700;
    double *ex = malloc(sizeof(double) * (J + 1)), *fa = malloc(sizeof(double) * (J + 1));
    double bound, worst = 0.0;
    aniso_spectrum_path used;
    size_t j, r, k;
    ck_assert_int_eq(aniso_profile_line_spectrum(ps, dir, J, ANISO_SPECTRUM_EXACT, 0, ex, &used, NULL), 0);
    ck_assert_int_eq(used, ANISO_SPECTRUM_EXACT);
    for (j = 0; j <= J; j += 37) {
        double P = 0.0;
        for (r = 0; r < 2; r++) {
            const double *x = aniso_pointset_const_data(ps, r);
            double re = 0.0, im = 0.0;
            for (k = 0; k < 300; k++) {
                double a = -2.0 * M_PI * (double) j
                           * (x[4 * k] - 2.0 * x[4 * k + 1] + 3.0 * x[4 * k + 3]);
                re += cos(a);
                im += sin(a);
            }
            P += (re * re + im * im) / 300.0;
        }
        /* the naive phase 2 pi j a.x is itself rounded to ~j |a.x| eps */
        ck_assert_msg(fabs(ex[j] - P / 2.0) < 1e-11 * 300, "j = %zu: %g vs %g", j, ex[j], P / 2);
    }
    ck_assert_int_eq(aniso_profile_line_spectrum(ps, dir, J, ANISO_SPECTRUM_NUFFT, 0, fa, &used, &bound), 0);
    ck_assert_int_eq(used, ANISO_SPECTRUM_NUFFT);
    for (j = 0; j <= J; j++)
        worst = fmax(worst, fabs(ex[j] - fa[j]) / 300.0);
    ck_assert_msg(worst <= bound && worst < 1e-9, "nufft line error %g N (bound %g)", worst, bound);
    free(ex);
    free(fa);
    aniso_pointset_free(ps);
}
END_TEST

START_TEST(test_radial_definitions)
{
    /* synthetic window: P(u,v) = 1 + u (anisotropic), checked against a
     * direct computation of PSA's ring mean, n-1 variance and dB */
    const long K = 8;
    double *vals = malloc(sizeof(double) * 17 * 17);
    aniso_spectrum *s;
    aniso_radial *r;
    long u, v;
    size_t i;
    for (u = -K; u <= K; u++)
        for (v = -K; v <= K; v++)
            vals[(u + K) * 17 + (v + K)] = (u == 0 && v == 0) ? 100.0 : 2.0 + 0.1 * (double) u;
    ck_assert_int_eq(aniso_spectrum_from_values(100, 2, 1, 8, vals, &s), 0);
    ck_assert_int_eq(aniso_profile_radial_compute(s, 2.0, &r), 0);
    ck_assert_uint_eq(r->nshells, 4);
    for (i = 0; i < r->nshells; i++) {
        double sum = 0.0, sum2 = 0.0, m, var;
        size_t c = 0;
        for (u = -K; u <= K; u++)
            for (v = -K; v <= K; v++) {
                double rho = sqrt((double) (u * u + v * v));
                if ((u || v) && rho >= 2.0 * i && rho < 2.0 * (i + 1)) {
                    sum += vals[(u + K) * 17 + (v + K)];
                    c++;
                }
            }
        m = sum / c;
        for (u = -K; u <= K; u++)
            for (v = -K; v <= K; v++) {
                double rho = sqrt((double) (u * u + v * v)), e = vals[(u + K) * 17 + (v + K)] - m;
                if ((u || v) && rho >= 2.0 * i && rho < 2.0 * (i + 1))
                    sum2 += e * e;
            }
        var = sum2 / (c - 1);
        ck_assert_uint_eq(r->count[i], c);
        ck_assert_double_eq_tol(r->rho[i], 2.0 * i + 1.0, 1e-15);
        ck_assert_double_eq_tol(r->mean[i], m, 1e-13);
        ck_assert_double_eq_tol(r->variance[i], var, 1e-13);
        ck_assert_double_eq_tol(r->anisotropy_db[i], 10.0 * log10(var / (m * m)), 1e-10);
    }
    aniso_profile_radial_free(r);
    aniso_spectrum_free(s);
    free(vals);
}
END_TEST

START_TEST(test_radial_random_level)
{
    /* PSA: a flat random spectrum over R realisations has anisotropy near
     * -10 log10 R dB (the variance of a mean of R unit exponentials is
     * 1/R).  Averaged over shells 20..60 (about 5000 independent values) the
     * ring variance has a relative standard deviation near 2 %, 0.1 dB: a
     * 0.6 dB band is 6 standard deviations. */
    aniso_sampler *smp;
    aniso_pointset *ps;
    aniso_spectrum_options o = aniso_spectrum_options_default(64);
    aniso_spectrum *s;
    aniso_radial *r;
    double sum = 0.0;
    size_t i, c = 0;
    ck_assert_int_eq(aniso_sampler_alloc("random", 2, &smp), 0);
    ck_assert_int_eq(aniso_sampler_generate(smp, 1024, 16, 5, &ps), 0);
    aniso_sampler_free(smp);
    ck_assert_int_eq(aniso_spectrum_compute(ps, &o, &s), 0);
    ck_assert_int_eq(aniso_profile_radial_compute(s, 1.0, &r), 0);
    for (i = 20; i < 60; i++) {
        sum += r->anisotropy_db[i];
        c++;
    }
    ck_assert_msg(fabs(sum / c + 10.0 * log10(16.0)) < 0.6, "mean anisotropy %g dB", sum / c);
    aniso_profile_radial_free(r);
    aniso_spectrum_free(s);
    aniso_pointset_free(ps);
}
END_TEST

START_TEST(test_cones_average_the_spectrum)
{
    aniso_pointset *ps = uniform_set(500, 2, 4, 43);
    aniso_profile_options po = aniso_profile_options_default();
    aniso_spectrum_options so = aniso_spectrum_options_default(20);
    const double angles[2] = { 30.0, 100.0 };
    aniso_profile *cones[2];
    aniso_spectrum *s;
    size_t a, b, r;
    po.freq = 20;
    po.half_angle = 10.0;
    ck_assert_int_eq(aniso_profile_cones(ps, angles, 2, &po, cones), 0);
    ck_assert_int_eq(aniso_spectrum_compute(ps, &so, &s), 0);
    for (a = 0; a < 2; a++) {
        const aniso_profile *p = cones[a];
        ck_assert(!p->lattice);
        ck_assert_double_eq(p->angle, angles[a]);
        ck_assert_uint_gt(p->nbins, 5);
        for (b = 0; b < p->nbins; b++) {
            double sum = 0.0, rs = 0.0, cnt = 0.0, m = 0.0;
            long u, v;
            for (u = -20; u <= 20; u++)
                for (v = 0; v <= 20; v++) {
                    double rho = sqrt((double) (u * u + v * v)), ang, dd;
                    if ((v == 0 && u <= 0) || rho >= 20.0)
                        continue;
                    ang = atan2((double) v, (double) u) * 180.0 / M_PI;
                    dd = fmod(fabs(ang - angles[a]), 180.0);
                    dd = dd > 90.0 ? 180.0 - dd : dd;
                    if (dd > 10.0 + 1e-9 || fabs(rho - p->rho[b]) >= 1.0)
                        continue;
                    if ((size_t) floor(rho) != (size_t) floor(p->rho[b]))
                        continue;
                    sum += aniso_spectrum_at(s, u, v);
                    rs += rho;
                    cnt += 1.0;
                }
            ck_assert_double_eq(cnt, p->count[b]);
            ck_assert_double_eq_tol(rs / cnt, p->rho[b], 1e-12);
            ck_assert_double_eq_tol(sum / cnt, p->mean[b], 1e-9 * 500);
            for (r = 0; r < 4; r++)
                m += p->each[r * p->nbins + b];
            ck_assert_double_eq_tol(m / 4.0, p->mean[b], 1e-12 * 500);
        }
        aniso_profile_free(cones[a]);
    }
    aniso_spectrum_free(s);
    aniso_pointset_free(ps);
}
END_TEST

START_TEST(test_line_profile_bins)
{
    aniso_pointset *ps = uniform_set(256, 2, 3, 44);
    aniso_profile_options po = aniso_profile_options_default();
    const long dir[2] = { 1, 1 };
    aniso_profile *p;
    size_t b, j, total = 0;
    po.jmax = 500;
    ck_assert_int_eq(aniso_profile_line(ps, dir, &po, &p), 0);
    ck_assert(p->lattice);
    ck_assert_double_eq_tol(p->angle, 45.0, 1e-12);
    ck_assert_double_eq_tol(p->step, sqrt(2.0), 1e-15);
    ck_assert_uint_eq(p->jmax, 500);
    /* the first 64 bins are single frequencies */
    for (b = 0; b < 64; b++) {
        ck_assert_double_eq(p->count[b], 1.0);
        ck_assert_double_eq_tol(p->rho[b], sqrt(2.0) * (b + 1), 1e-12);
        ck_assert_double_eq_tol(p->mean[b], p->line[b + 1], 1e-12);
    }
    for (b = 0; b < p->nbins; b++)
        total += (size_t) p->count[b];
    ck_assert_uint_eq(total, 500);
    for (j = 0; j < 3; j++)
        ck_assert(p->each[j * p->nbins] >= 0.0);
    aniso_profile_free(p);
    aniso_pointset_free(ps);
}
END_TEST

START_TEST(test_lattice_detection_and_directions)
{
    long p, q;
    aniso_pointset *ps = uniform_set(128, 2, 2, 45);
    aniso_profile_options po = aniso_profile_options_default();
    const double angles[4] = { 0.0, 90.0, 135.0, 12.5 };
    aniso_profile *prof[4];
    size_t i;
    ck_assert(aniso_profile_lattice_direction(45.0, 8, &p, &q));
    ck_assert(p == 1 && q == 1);
    ck_assert(aniso_profile_lattice_direction(135.0, 8, &p, &q));
    ck_assert(p == -1 && q == 1);
    ck_assert(aniso_profile_lattice_direction(atan2(1.0, 2.0) * 180.0 / M_PI, 8, &p, &q));
    ck_assert(p == 2 && q == 1);
    ck_assert(aniso_profile_lattice_direction(180.0, 8, &p, &q));
    ck_assert(p == 1 && q == 0);
    ck_assert(!aniso_profile_lattice_direction(30.0, 8, &p, &q));
    po.jmax = 100;
    po.freq = 16;
    ck_assert_int_eq(aniso_profile_directions(ps, angles, 4, &po, prof), 0);
    for (i = 0; i < 4; i++) {
        ck_assert_int_eq(prof[i]->lattice, i < 3);
        ck_assert_double_eq(prof[i]->angle, angles[i]);
        aniso_profile_free(prof[i]);
    }
    aniso_pointset_free(ps);
}
END_TEST


/* ---- the profile sweep ---------------------------------------------------- */

static int
same_doubles(const double *a, const double *b, size_t n)
{
    return n == 0 || memcmp(a, b, n * sizeof *a) == 0;
}

/* The bits of two profiles and two fits agree (scalars and arrays). */
static void
assert_same(const aniso_profile *p, const aniso_profile *q, const aniso_profile_fit *f,
            const aniso_profile_fit *g)
{
    ck_assert_uint_eq(p->nbins, q->nbins);
    ck_assert_uint_eq(p->realizations, q->realizations);
    ck_assert_int_eq(p->lattice, q->lattice);
    ck_assert(same_doubles(p->rho, q->rho, p->nbins));
    ck_assert(same_doubles(p->count, q->count, p->nbins));
    ck_assert(same_doubles(p->mean, q->mean, p->nbins));
    ck_assert(same_doubles(p->each, q->each, p->nbins * p->realizations));
    ck_assert_uint_eq(p->line ? p->jmax : 0, q->line ? q->jmax : 0);
    if (p->line)
        ck_assert(same_doubles(p->line, q->line, p->jmax + 1));
    ck_assert(memcmp(&p->angle, &q->angle, sizeof p->angle) == 0);
    ck_assert(memcmp(&f->b_k, &g->b_k, sizeof f->b_k) == 0);
    ck_assert(memcmp(&f->gamma_k, &g->gamma_k, sizeof f->gamma_k) == 0);
    ck_assert(memcmp(f->b_k_ci, g->b_k_ci, sizeof f->b_k_ci) == 0);
    ck_assert(memcmp(&f->rho_k, &g->rho_k, sizeof f->rho_k) == 0);
    ck_assert_uint_eq(f->nboot, g->nboot);
    ck_assert(same_doubles(f->boot_b, g->boot_b, f->nboot));
    ck_assert(same_doubles(f->boot_rho, g->boot_rho, f->nboot));
}

static aniso_profile_sweep *
small_sweep(aniso_sampler *smp, const size_t *n, const size_t *R, size_t count)
{
    aniso_profile_sweep_options so;
    aniso_profile_sweep *sw;
    const long axis[2] = { 1, 0 };
    aniso_profile_sweep_options_default(&so);
    so.seed = 7;
    so.fit.seed = 7;
    so.fit.bootstrap = 20;
    so.profile.freq = 24;
    ck_assert_int_eq(aniso_profile_sweep_alloc(&so, 2, &sw), 0);
    ck_assert_int_eq(aniso_profile_sweep_add_line(sw, axis, NULL), 0);
    ck_assert_int_eq(aniso_profile_sweep_add_angle(sw, 45.0, NULL), 0);   /* lattice (1,1) */
    ck_assert_int_eq(aniso_profile_sweep_add_cone(sw, 30.0, NULL), 0);
    ck_assert_int_eq(aniso_profile_sweep_add_angle(sw, 70.0, NULL), 0);   /* a cone */
    ck_assert_int_eq(aniso_profile_sweep_run(sw, smp, n, R, count), 0);
    ck_assert_int_eq(aniso_profile_sweep_check(sw), 0);
    return sw;
}

/* The sweep is the building blocks run in order: the same point sets
 * (seed 7), aniso_profile_line / aniso_profile_cones and aniso_fit_profile
 * give the same bits, and the growth is aniso_fit_growth of those fits. */
START_TEST(test_sweep_equals_its_parts)
{
    const size_t n[3] = { 64, 256, 1024 }, R[3] = { 4, 4, 6 };
    aniso_sampler *smp;
    aniso_profile_sweep *sw;
    aniso_profile_fit direct[3][4];
    aniso_profile_sweep_options so;
    double nv[3];
    size_t k, i;
    ck_assert_int_eq(aniso_sampler_alloc("jitter", 2, &smp), 0);
    sw = small_sweep(smp, n, R, 3);
    aniso_profile_sweep_options_default(&so);
    so.fit.seed = 7;
    so.fit.bootstrap = 20;
    so.profile.freq = 24;
    ck_assert_uint_eq(aniso_profile_sweep_count(sw), 3);
    ck_assert_uint_eq(aniso_profile_sweep_ndirections(sw), 4);
    for (k = 0; k < 3; k++) {
        aniso_pointset *ps;
        aniso_profile *p[4], *cones[2];
        const long axis[2] = { 1, 0 }, diag[2] = { 1, 1 };
        const double ca[2] = { 30.0, 70.0 };
        ck_assert_uint_eq(aniso_profile_sweep_n(sw, k), n[k]);
        ck_assert_int_eq(aniso_sampler_generate(smp, n[k], R[k], 7, &ps), 0);
        ck_assert_int_eq(aniso_profile_line(ps, axis, &so.profile, &p[0]), 0);
        ck_assert_int_eq(aniso_profile_line(ps, diag, &so.profile, &p[1]), 0);
        p[1]->angle = 45.0;
        ck_assert_int_eq(aniso_profile_cones(ps, ca, 2, &so.profile, cones), 0);
        p[2] = cones[0];
        p[3] = cones[1];
        for (i = 0; i < 4; i++) {
            ck_assert_int_eq(aniso_fit_profile(p[i], &so.fit, &direct[k][i]), 0);
            ck_assert_int_eq(aniso_profile_sweep_status(sw, i, k), 0);
            assert_same(aniso_profile_sweep_profile(sw, i, k), p[i],
                        aniso_profile_sweep_fit(sw, i, k), &direct[k][i]);
            aniso_profile_free(p[i]);
        }
        aniso_pointset_free(ps);
        nv[k] = (double) n[k];
    }
    for (i = 0; i < 4; i++) {
        aniso_profile_fit col[3];
        aniso_growth a, b;
        int sa, sb;
        for (k = 0; k < 3; k++)
            col[k] = direct[k][i];
        sa = aniso_fit_growth(nv, col, 3, 0.95, &a);
        sb = aniso_profile_sweep_growth(sw, i, 0.95, ANISO_GROWTH_KNEE, &b);
        ck_assert_int_eq(sa, sb);
        if (!sa)
            ck_assert(memcmp(&a.c_k, &b.c_k, sizeof a.c_k) == 0);
        aniso_error_clear();
    }
    for (k = 0; k < 3; k++)
        for (i = 0; i < 4; i++)
            aniso_profile_fit_clear(&direct[k][i]);
    aniso_profile_sweep_free(sw);
    aniso_sampler_free(smp);
}
END_TEST

/* Same bits with one thread and with two (the work items are the N). */
START_TEST(test_sweep_same_bits_any_threads)
{
    const size_t n[3] = { 64, 256, 1024 }, R[3] = { 4, 4, 4 };
    aniso_sampler *smp;
    aniso_profile_sweep *one, *two;
    size_t k, i;
    ck_assert_int_eq(aniso_sampler_alloc("multijitter", 2, &smp), 0);
    omp_set_num_threads(1);
    one = small_sweep(smp, n, R, 3);
    omp_set_num_threads(2);
    two = small_sweep(smp, n, R, 3);
    for (k = 0; k < 3; k++)
        for (i = 0; i < 4; i++)
            assert_same(aniso_profile_sweep_profile(one, i, k),
                        aniso_profile_sweep_profile(two, i, k),
                        aniso_profile_sweep_fit(one, i, k), aniso_profile_sweep_fit(two, i, k));
    aniso_profile_sweep_free(one);
    aniso_profile_sweep_free(two);
    aniso_sampler_free(smp);
}
END_TEST

/* A failure is kept where it happened and the rest is measured: jitter
 * cannot make N = 50 (not a square), so that N's cells carry the
 * sampler's error, the other N are complete, and check reports it. */
START_TEST(test_sweep_keeps_failures)
{
    const size_t n[2] = { 64, 50 }, R[2] = { 2, 2 };
    aniso_profile_sweep_options so;
    aniso_profile_sweep *sw;
    aniso_sampler *smp;
    const long axis[2] = { 1, 0 };
    ck_assert_int_eq(aniso_sampler_alloc("jitter", 2, &smp), 0);
    aniso_profile_sweep_options_default(&so);
    so.fit.bootstrap = 10;
    ck_assert_int_eq(aniso_profile_sweep_alloc(&so, 2, &sw), 0);
    ck_assert_int_ne(aniso_profile_sweep_add_angle(sw, NAN, NULL), 0);
    ck_assert_int_eq(aniso_profile_sweep_add_line(sw, axis, NULL), 0);
    ck_assert_int_eq(aniso_profile_sweep_run(sw, smp, n, R, 2), 0);
    ck_assert_int_eq(aniso_profile_sweep_status(sw, 0, 0), 0);
    ck_assert_ptr_nonnull(aniso_profile_sweep_fit(sw, 0, 0));
    ck_assert_int_ne(aniso_profile_sweep_status(sw, 0, 1), 0);
    ck_assert_ptr_null(aniso_profile_sweep_profile(sw, 0, 1));
    ck_assert(strstr(aniso_profile_sweep_message(sw, 0, 1), "50") != NULL);
    ck_assert_int_eq(aniso_profile_sweep_check(sw), aniso_profile_sweep_status(sw, 0, 1));
    ck_assert(strstr(aniso_error_message(), "50") != NULL);
    /* one fitted N: no growth */
    {
        aniso_growth g;
        ck_assert_int_ne(aniso_profile_sweep_growth(sw, 0, 0.95, ANISO_GROWTH_KNEE, &g), 0);
    }
    /* a sweep runs once */
    ck_assert_int_ne(aniso_profile_sweep_run(sw, smp, n, R, 2), 0);
    aniso_error_clear();
    aniso_profile_sweep_free(sw);
    aniso_sampler_free(smp);
}
END_TEST

static Suite *
suite(void)
{
    Suite *s = suite_create("profile");
    TCase *t = tcase_create("profiles");
    tcase_set_timeout(t, 300);
    tcase_add_test(t, test_line_equals_lattice_points);
    tcase_add_test(t, test_line_4d_naive_and_nufft);
    tcase_add_test(t, test_radial_definitions);
    tcase_add_test(t, test_radial_random_level);
    tcase_add_test(t, test_cones_average_the_spectrum);
    tcase_add_test(t, test_line_profile_bins);
    tcase_add_test(t, test_lattice_detection_and_directions);
    tcase_add_test(t, test_sweep_equals_its_parts);
    tcase_add_test(t, test_sweep_same_bits_any_threads);
    tcase_add_test(t, test_sweep_keeps_failures);
    suite_add_tcase(s, t);
    return s;
}

int
main(void)
{
    return aniso_test_run(suite());
}
