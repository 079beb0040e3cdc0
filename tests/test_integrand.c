/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_integrand.c: the test integrands: reference integrals against
 * independent quadratures, autocorrelations against direct integration of
 * f(x) f(x + t), spectra against Fourier coefficients, the light field's
 * shear, parameter checks and the plugin loader.
 *
 * Built a second time with -DANISO_TEST_PLUGIN as the shared object
 * libtestintegrand.so that the plugin test loads. */
#include <config.h>

#include <math.h>
#include <stddef.h>

#ifdef ANISO_TEST_PLUGIN

/* f(x) = 1 + cos(2 pi (x_0 + 2 x_1)) / 2 on the 2-torus. */
const double aniso_integrand_reference = 1.0;
const size_t aniso_integrand_dim = 2;

double aniso_integrand_eval(const double *x, size_t d);
double aniso_integrand_autocorrelation(const double *t, size_t d);

double
aniso_integrand_eval(const double *x, size_t d)
{
    (void) d;
    return 1.0 + 0.5 * cos(2.0 * M_PI * (x[0] + 2.0 * x[1]));
}

double
aniso_integrand_autocorrelation(const double *t, size_t d)
{
    (void) d;
    return 1.0 + 0.125 * cos(2.0 * M_PI * (t[0] + 2.0 * t[1]));
}

#else

#include <check.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>

#include "core/error.h"
#include "verify/integrand.h"
#include "core/pointset.h"
#include "core/rng.h"

#include "testutil.h"

/* The shared helper (testutil.c) under the name the tests below use. */
#define make testutil_integrand

/* ---- registry and parameters -------------------------------------------------- */

START_TEST(test_registry)
{
    size_t n, i;
    const aniso_integrand_info *list = aniso_integrand_list(&n);
    ck_assert_uint_eq(n, 7);
    for (i = 0; i < n; i++) {
        aniso_integrand *f = make(list[i].name, NULL);
        double x[4] = { 0.1, 0.7, 0.3, 0.9 }, v;
        ck_assert_uint_eq(aniso_integrand_dim(f), list[i].dim_default);
        ck_assert_int_eq(aniso_integrand_get_class(f), list[i].cls);
        ck_assert_int_eq(aniso_integrand_has_autocorrelation(f), list[i].has_autocorrelation);
        ck_assert_int_eq(aniso_integrand_has_spectrum(f), list[i].has_spectrum);
        ck_assert(isfinite(aniso_integrand_integral(f)));
        ck_assert(strlen(aniso_integrand_integral_text(f)) > 0);
        ck_assert(strlen(aniso_integrand_description(f)) > 0);
        v = aniso_integrand_evaluate(f, x);
        ck_assert(isfinite(v));
        /* Any real x is reduced mod 1. */
        x[0] += 3.0;
        ck_assert(fabs(aniso_integrand_evaluate(f, x) - v) < 1e-12);
        aniso_integrand_free(f);
    }
}
END_TEST

START_TEST(test_reference_text_30_digits)
{
    aniso_integrand *f = make("disk", NULL);
    /* pi / 16 */
    ck_assert_str_eq(aniso_integrand_integral_text(f), "0.196349540849362077403915211455");
    aniso_integrand_free(f);
}
END_TEST

START_TEST(test_bad_parameters)
{
    aniso_integrand_params p;
    aniso_integrand *f = NULL;
    long zero[2] = { 0, 0 }, freq[4] = { 1, 2, -1, -2 };
    double amp[2] = { 1, 1 };

    ck_assert_int_eq(aniso_integrand_alloc("nonesuch", NULL, &f), ANISO_EINVAL);
    ck_assert(strstr(aniso_error_message(), "disk") != NULL);
    aniso_integrand_params_default(&p);
    p.radius = 0.3;
    ck_assert_int_eq(aniso_integrand_alloc("disk", &p, &f), ANISO_EINVAL);
    aniso_integrand_params_default(&p);
    p.dim = 3;
    ck_assert_int_eq(aniso_integrand_alloc("disk", &p, &f), ANISO_ENOTSUP);
    aniso_integrand_params_default(&p);
    p.direction = zero;
    p.direction_len = 2;
    ck_assert_int_eq(aniso_integrand_alloc("step", &p, &f), ANISO_EINVAL);
    aniso_integrand_params_default(&p);
    p.cos_terms = 2;
    p.cos_freq = freq;
    p.cos_amp = amp;
    ck_assert_int_eq(aniso_integrand_alloc("cosines", &p, &f), ANISO_EINVAL);
    ck_assert(strstr(aniso_error_message(), "opposite") != NULL);
    aniso_integrand_params_default(&p);
    p.sigma = 0.0;
    ck_assert_int_eq(aniso_integrand_alloc("gaussian", &p, &f), ANISO_EINVAL);
    ck_assert_int_eq(aniso_integrand_alloc("plugin:/nonexistent/libx.so", NULL, &f), ANISO_EIO);
}
END_TEST

/* ---- reference integrals ---------------------------------------------------------- */

typedef struct {
    const aniso_integrand *f;
    double x[ANISO_MAX_DIM];
    size_t axis;
} slice;

static double
slice_eval(double t, void *ctx)
{
    slice *s = ctx;
    s->x[s->axis] = t;
    return aniso_integrand_evaluate(s->f, s->x);
}

START_TEST(test_gaussian_reference_quadrature)
{
    /* The periodised Gaussian is a product of 1-D periodised Gaussians g,
     * so int f = (int_0^1 f(x, c) dx)^2 / f(c, c); QAG (61-point
     * Gauss-Kronrod, relative tolerance 1e-14, split at the peak) of the
     * smooth periodic slice is independent of the closed form
     * (2 pi sigma^2)^(d/2). */
    double sigmas[3] = { 0.05, 0.1, 0.3 };
    int k;
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
    for (k = 0; k < 3; k++) {
        aniso_integrand_params p;
        aniso_integrand *f;
        slice s;
        gsl_function F;
        double v, err, fcc, ref;
        aniso_integrand_params_default(&p);
        p.sigma = sigmas[k];
        f = make("gaussian", &p);
        memset(&s, 0, sizeof s);
        s.f = f;
        s.x[0] = s.x[1] = 0.5;
        fcc = aniso_integrand_evaluate(f, s.x);
        F.function = slice_eval;
        F.params = &s;
        {
            double v1, v2;
            int st1 = gsl_integration_qag(&F, 0.0, 0.5, 1e-17, 1e-14, 1000, GSL_INTEG_GAUSS61,
                                          w, &v1, &err);
            int st2 = gsl_integration_qag(&F, 0.5, 1.0, 1e-17, 1e-14, 1000, GSL_INTEG_GAUSS61,
                                          w, &v2, &err);
            /* GSL_EROUND: converged to the rounding level. */
            ck_assert_msg((st1 == 0 || st1 == GSL_EROUND) && (st2 == 0 || st2 == GSL_EROUND),
                          "QAG failed: %d %d", st1, st2);
            v = v1 + v2;
        }
        s.x[0] = 0.5;
        ref = aniso_integrand_integral(f);
        ck_assert_msg(fabs(v * v / fcc - ref) < 1e-13 * ref, "sigma %g: %.17g vs %.17g",
                      sigmas[k], v * v / fcc, ref);
        aniso_integrand_free(f);
    }
    gsl_integration_workspace_free(w);
}
END_TEST

/* Midpoint rule on an M^d grid (the rectangle rule, exact for
 * trigonometric polynomials of degree < M). */
static double
grid_mean(const aniso_integrand *f, size_t M)
{
    size_t d = aniso_integrand_dim(f), total = 1, i, j;
    double s = 0.0, x[ANISO_MAX_DIM];
    for (j = 0; j < d; j++)
        total *= M;
    for (i = 0; i < total; i++) {
        size_t q = i;
        for (j = 0; j < d; j++) {
            x[j] = ((double) (q % M) + 0.5) / (double) M;
            q /= M;
        }
        s += aniso_integrand_evaluate(f, x);
    }
    return s / (double) total;
}

START_TEST(test_cosines_and_step_reference)
{
    aniso_integrand *f = make("cosines", NULL);
    aniso_integrand_params p;
    long dir[2] = { 2, 3 };
    /* The default frequencies are below 7: a 64^2 midpoint rule is exact. */
    ck_assert(fabs(grid_mean(f, 64) - aniso_integrand_integral(f)) < 1e-13);
    aniso_integrand_free(f);
    /* Step 1[frac(2x + 3y) < 1/2]: on a 1000^2 midpoint grid frac(2x+3y)
     * takes the values (2i + 3j + 2.5)/1000 mod 1, each residue equally
     * often, and exactly half of them are below 1/2. */
    aniso_integrand_params_default(&p);
    p.direction = dir;
    p.direction_len = 2;
    f = make("step", &p);
    ck_assert(fabs(grid_mean(f, 1000) - 0.5) < 1e-12);
    ck_assert_str_eq(aniso_integrand_integral_text(f), "0.5");
    aniso_integrand_free(f);
}
END_TEST

/* Where the indicator of the disk changes along y at abscissa x, found by
 * bisection on evaluate() only. */
static double
edge(const aniso_integrand *f, double x, double inside, double outside)
{
    double p[2];
    int it;
    for (it = 0; it < 200; it++) {
        double m = 0.5 * (inside + outside);
        p[0] = x;
        p[1] = m;
        if (aniso_integrand_evaluate(f, p) > 0.5)
            inside = m;
        else
            outside = m;
    }
    return 0.5 * (inside + outside);
}

static double
chord(double x, void *ctx)
{
    const aniso_integrand *f = ctx;
    double p[2] = { x, 0.5 };
    if (aniso_integrand_evaluate(f, p) < 0.5)
        return 0.0;
    return edge(f, x, 0.5, 1.0) - edge(f, x, 0.5, 0.0);
}

START_TEST(test_disk_reference_quadrature)
{
    /* int f = int chord(x) dx with chord lengths found by bisection of the
     * indicator (no use of the radius): QAGS on [0.25, 0.75] (the disk's
     * extent, bisected likewise) copes with the square-root ends; the
     * bisection error is 2^-200, QAGS's below 1e-10. */
    aniso_integrand *f = make("disk", NULL);
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
    gsl_function F;
    double v, err;
    F.function = chord;
    F.params = f;
    gsl_integration_qags(&F, 0.25, 0.75, 1e-12, 1e-11, 1000, w, &v, &err);
    ck_assert_msg(fabs(v - aniso_integrand_integral(f)) < 1e-9, "%.15g vs %.15g", v,
                  aniso_integrand_integral(f));
    gsl_integration_workspace_free(w);
    aniso_integrand_free(f);
}
END_TEST

START_TEST(test_ball_reference_monte_carlo)
{
    /* 4 10^6 uniform points: the hit fraction is Binomial/n with mean
     * 4/3 pi R^3 = 0.0654 and sd sqrt(p(1-p)/n) = 1.24e-4; 5 sd bounds the
     * failure probability by 6e-7. */
    aniso_integrand *f = make("ball", NULL);
    gsl_rng *r = aniso_rng_alloc(11, 0);
    size_t n = 4000000, i, hits = 0;
    double p = aniso_integrand_integral(f), x[3];
    for (i = 0; i < n; i++) {
        x[0] = gsl_rng_uniform(r);
        x[1] = gsl_rng_uniform(r);
        x[2] = gsl_rng_uniform(r);
        hits += aniso_integrand_evaluate(f, x) > 0.5;
    }
    ck_assert(fabs(p - 4.0 / 3.0 * M_PI / 64.0) < 1e-16);
    ck_assert(fabs((double) hits / (double) n - p) < 5.0 * sqrt(p * (1 - p) / (double) n));
    gsl_rng_free(r);
    aniso_integrand_free(f);
}
END_TEST

/* Gauss-Legendre on [a, b] split into `pieces`, `nodes` nodes each. */
static double
gl_texture(const aniso_integrand *f, size_t pieces, size_t nodes)
{
    gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(nodes);
    double s = 0.0, h = 1.0 / (double) pieces;
    size_t i, j, a, b;
    for (i = 0; i < pieces; i++)
        for (j = 0; j < pieces; j++)
            for (a = 0; a < nodes; a++)
                for (b = 0; b < nodes; b++) {
                    double x, y, wx, wy;
                    gsl_integration_glfixed_point(i * h, (i + 1) * h, a, &x, &wx, t);
                    gsl_integration_glfixed_point(j * h, (j + 1) * h, b, &y, &wy, t);
                    s += wx * wy * aniso_integrand_texture(f, x, y);
                }
    gsl_integration_glfixed_table_free(t);
    return s;
}

START_TEST(test_lightfield_reference)
{
    /* An independent rule: 12 Gauss-Legendre nodes on each half cell (8
     * per cell of the 4-cell texture are exact already; 12 on a 2x finer
     * split is exact too, with different rounding).  Agreement to 1e-13.
     * Then the 4-D integral of L itself: for fixed (u, v), int L dx dy
     * over the cells shifted by s u, s v equals int T; checked at random
     * (u, v) with 8 nodes per shifted cell. */
    aniso_integrand_params p;
    aniso_integrand *f;
    gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(8);
    gsl_rng *r = aniso_rng_alloc(3, 0);
    double ref, s_values[3] = { 2.0, -1.0, 0.37 };
    int k, trial;

    for (k = 0; k < 3; k++) {
        aniso_integrand_params_default(&p);
        p.shear = s_values[k];
        f = make("lightfield", &p);
        ref = aniso_integrand_integral(f);
        ck_assert_msg(fabs(gl_texture(f, 8, 12) - ref) < 1e-13, "%.17g vs %.17g",
                      gl_texture(f, 8, 12), ref);
        ck_assert(ref > 0.2 && ref < 0.35);
        for (trial = 0; trial < 3; trial++) {
            double u = gsl_rng_uniform(r), v = gsl_rng_uniform(r), s = 0.0, h = 0.25;
            double ox = s_values[k] * u, oy = s_values[k] * v;
            size_t i, j, a, b;
            for (i = 0; i < 4; i++)
                for (j = 0; j < 4; j++)
                    for (a = 0; a < 8; a++)
                        for (b = 0; b < 8; b++) {
                            double x[4], wx, wy;
                            gsl_integration_glfixed_point(ox + i * h, ox + (i + 1) * h, a, &x[0],
                                                          &wx, t);
                            gsl_integration_glfixed_point(oy + j * h, oy + (j + 1) * h, b, &x[1],
                                                          &wy, t);
                            x[2] = u;
                            x[3] = v;
                            s += wx * wy * aniso_integrand_evaluate(f, x);
                        }
            ck_assert_msg(fabs(s - ref) < 1e-13, "s=%g u=%g: %.17g vs %.17g", s_values[k], u,
                          s, ref);
        }
        ck_assert_int_eq(aniso_integrand_is_periodic(f), k < 2);
        aniso_integrand_free(f);
    }
    gsl_integration_glfixed_table_free(t);
    gsl_rng_free(r);
}
END_TEST

/* int over (x, y) of the occluder light field at fixed u, v: x split at the
 * occluder's edges and the plane's cell edges, y at the plane's cell
 * edges, 8 Gauss-Legendre nodes on each piece (exact for the piecewise
 * polynomial texture). */
typedef struct {
    const aniso_integrand *f;
    double s1, s2, w;
    gsl_integration_glfixed_table *t;
} occ_ctx;

static int
cmpd(const void *a, const void *b)
{
    double x = *(const double *) a, y = *(const double *) b;
    return (x > y) - (x < y);
}

static double
occ_slice(double u, void *ctx)
{
    occ_ctx *c = ctx;
    double bx[64], v = 0.29, s = 0.0, h = 0.25;
    size_t nb = 0, i, j, a, b;
    int k;
    bx[nb++] = 0.0;
    bx[nb++] = 1.0;
    for (k = -4; k <= 4; k++) {
        double e[3] = { c->s1 * u - floor(c->s1 * u) + k, c->s1 * u - floor(c->s1 * u) + c->w + k,
                        c->s2 * u - floor(c->s2 * u) + k * h };
        int m;
        for (m = 0; m < 3; m++)
            if (e[m] > 0.0 && e[m] < 1.0)
                bx[nb++] = e[m];
    }
    qsort(bx, nb, sizeof *bx, cmpd);
    for (i = 0; i + 1 < nb; i++)
        for (j = 0; j < 4; j++)
            for (a = 0; a < 8; a++)
                for (b = 0; b < 8; b++) {
                    double x[4], wx, wy, oy = c->s2 * v;
                    if (!(bx[i + 1] > bx[i]))
                        continue;
                    gsl_integration_glfixed_point(bx[i], bx[i + 1], a, &x[0], &wx, c->t);
                    gsl_integration_glfixed_point(oy + j * h, oy + (j + 1) * h, b, &x[1], &wy,
                                                  c->t);
                    x[2] = u;
                    x[3] = v;
                    s += wx * wy * aniso_integrand_evaluate(c->f, x);
                }
    return s;
}

START_TEST(test_occluder_reference)
{
    /* (a) Integer s2 - s1: the reference is c_o w + (1 - w) int T exactly
     * (the stripe and the plane decorrelate over the lens).  (b) Any
     * shears: an independent rule, adaptive QAG over u (tolerance 1e-13)
     * of the exact (x, y) integral at each u (occ_slice), agreement 1e-11. */
    aniso_integrand_params p;
    aniso_integrand *f;
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(2000);
    double shears[3][2] = { { 3, 1 }, { 0.7, 2.3 }, { -1.25, 0.5 } };
    int k;

    aniso_integrand_params_default(&p);
    f = make("lightfield-occluder", &p);
    ck_assert(fabs(aniso_integrand_integral(f)
                   - (0.1 * 0.5 + 0.5 * gl_texture(f, 8, 12))) < 1e-13);
    aniso_integrand_free(f);

    for (k = 0; k < 3; k++) {
        occ_ctx c;
        gsl_function F;
        double v, err;
        aniso_integrand_params_default(&p);
        p.shear_occluder = shears[k][0];
        p.shear_plane = shears[k][1];
        p.occluder_width = 0.4;
        f = make("lightfield-occluder", &p);
        c.f = f;
        c.s1 = shears[k][0];
        c.s2 = shears[k][1];
        c.w = 0.4;
        c.t = gsl_integration_glfixed_table_alloc(8);
        F.function = occ_slice;
        F.params = &c;
        gsl_integration_qag(&F, 0.0, 1.0, 1e-14, 1e-13, 2000, GSL_INTEG_GAUSS21, w, &v, &err);
        ck_assert_msg(fabs(v - aniso_integrand_integral(f)) < 1e-11, "shears %g %g: %.17g vs "
                      "%.17g", c.s1, c.s2, v, aniso_integrand_integral(f));
        gsl_integration_glfixed_table_free(c.t);
        aniso_integrand_free(f);
    }
    gsl_integration_workspace_free(w);
}
END_TEST

/* ---- seams ----------------------------------------------------------------------------- */

START_TEST(test_smooth_integrands_have_no_seam)
{
    /* 1-periodic and continuous: f just below 1 and at 0 in each coordinate
     * agree to O(1e-9) (the Lipschitz constants are below 100). */
    const char *names[3] = { "gaussian", "cosines", "lightfield" };
    gsl_rng *r = aniso_rng_alloc(4, 0);
    int k, trial;
    size_t j, i;
    for (k = 0; k < 3; k++) {
        aniso_integrand *f = make(names[k], NULL);
        size_t d = aniso_integrand_dim(f);
        for (trial = 0; trial < 50; trial++) {
            double a[4], b[4];
            for (i = 0; i < d; i++)
                a[i] = gsl_rng_uniform(r);
            for (j = 0; j < d; j++) {
                memcpy(b, a, sizeof a);
                a[j] = 1.0 - 1e-12;
                b[j] = 0.0;
                ck_assert_msg(fabs(aniso_integrand_evaluate(f, a) - aniso_integrand_evaluate(f, b))
                              < 1e-9, "%s seam in coordinate %zu", names[k], j);
                a[j] = gsl_rng_uniform(r);
            }
        }
        aniso_integrand_free(f);
    }
    gsl_rng_free(r);
}
END_TEST

/* ---- autocorrelations ------------------------------------------------------------------ */

/* (1/M^d) sum over the midpoint grid of f(x) f(x + t). */
static double
grid_acf(const aniso_integrand *f, const double *t, size_t M)
{
    size_t d = aniso_integrand_dim(f), total = 1, i, j;
    double s = 0.0, x[ANISO_MAX_DIM], y[ANISO_MAX_DIM];
    for (j = 0; j < d; j++)
        total *= M;
    for (i = 0; i < total; i++) {
        size_t q = i;
        for (j = 0; j < d; j++) {
            x[j] = ((double) (q % M) + 0.5) / (double) M;
            y[j] = x[j] + t[j];
            q /= M;
        }
        s += aniso_integrand_evaluate(f, x) * aniso_integrand_evaluate(f, y);
    }
    return s / (double) total;
}

START_TEST(test_acf_smooth)
{
    /* Gaussian (sigma 0.1): f f(. + t) is smooth and periodic, so the
     * 64^2 midpoint rule errs by about its Fourier coefficients at
     * 64: exp(-pi^2 sigma^2 64^2) ~ 1e-176, i.e. rounding.  Cosines: the
     * product is a trigonometric polynomial of degree < 13 < 64: exact.
     * 3-D Gaussian with a 32^3 grid likewise. */
    double ts[4][3] = { { 0, 0, 0 }, { 0.1, 0.05, 0.2 }, { 0.45, -0.3, 0.7 }, { 0.93, 0.5, 0.01 } };
    aniso_integrand_params p;
    aniso_integrand *f;
    int k;
    f = make("gaussian", NULL);
    for (k = 0; k < 4; k++) {
        double a = aniso_integrand_autocorrelation(f, ts[k]), g = grid_acf(f, ts[k], 64);
        ck_assert_msg(fabs(a - g) < 1e-13 * aniso_integrand_autocorrelation(f, ts[0]) + 1e-300,
                      "gaussian t=(%g,%g): %.17g vs %.17g", ts[k][0], ts[k][1], a, g);
    }
    aniso_integrand_free(f);
    f = make("cosines", NULL);
    for (k = 0; k < 4; k++)
        ck_assert(fabs(aniso_integrand_autocorrelation(f, ts[k]) - grid_acf(f, ts[k], 64)) < 1e-12);
    aniso_integrand_free(f);
    aniso_integrand_params_default(&p);
    p.dim = 3;
    p.sigma = 0.15;
    f = make("gaussian", &p);
    for (k = 0; k < 4; k++) {
        double a = aniso_integrand_autocorrelation(f, ts[k]), g = grid_acf(f, ts[k], 32);
        ck_assert_msg(fabs(a - g) < 1e-13 * aniso_integrand_autocorrelation(f, ts[0]),
                      "gaussian 3-D: %.17g vs %.17g", a, g);
    }
    aniso_integrand_free(f);
}
END_TEST

START_TEST(test_acf_indicators_monte_carlo)
{
    /* A(t) = E f(X) f(X + t) with X uniform: for indicators the average
     * over n = 200000 points is Binomial/n with sd sqrt(A(1-A)/n) <= 1.1e-3;
     * 5 sd per check over 16 checks keeps the failure probability below
     * 1e-5.  The t's include 0, a point near the edge 2R, one beyond it,
     * and ones across the seam (minimum image). */
    const char *names[3] = { "disk", "ball", "step" };
    double ts[6][3] = { { 0, 0, 0 }, { 0.1, 0.05, 0.02 }, { 0.3, 0.3, 0.0 },
                        { 0.93, 0.04, 0.97 }, { 0.46, 0.1, 0.0 }, { 0.7, 0.2, 0.4 } };
    gsl_rng *r = aniso_rng_alloc(21, 0);
    aniso_integrand_params p;
    long dir[2] = { 1, 2 };
    int k, m;
    size_t n = 200000, i, j;

    for (k = 0; k < 3; k++) {
        aniso_integrand *f;
        aniso_integrand_params_default(&p);
        if (k == 2) {
            p.direction = dir;
            p.direction_len = 2;
        }
        f = make(names[k], &p);
        for (m = 0; m < (k == 2 ? 4 : 6); m++) {
            size_t d = aniso_integrand_dim(f), hits = 0;
            double A = aniso_integrand_autocorrelation(f, ts[m]);
            for (i = 0; i < n; i++) {
                double x[3], y[3];
                for (j = 0; j < d; j++) {
                    x[j] = gsl_rng_uniform(r);
                    y[j] = x[j] + ts[m][j];
                }
                hits += aniso_integrand_evaluate(f, x) * aniso_integrand_evaluate(f, y) > 0.5;
            }
            ck_assert_msg(fabs((double) hits / (double) n - A)
                          <= 5.0 * sqrt(A * (1 - A) / (double) n) + 1e-12,
                          "%s t=(%g,%g,%g): %.6g vs %.6g", names[k], ts[m][0], ts[m][1],
                          ts[m][2], (double) hits / (double) n, A);
        }
        /* A(0) = int f^2 = int f for an indicator. */
        ck_assert(fabs(aniso_integrand_autocorrelation(f, ts[0]) - aniso_integrand_integral(f))
                  < 1e-15);
        aniso_integrand_free(f);
    }
    gsl_rng_free(r);
}
END_TEST

/* ---- spectra ------------------------------------------------------------------------------ */

/* |sum over the midpoint grid of f(x) exp(-2 pi i nu.x)|^2 / M^(2d) */
static double
grid_power(const aniso_integrand *f, const double *nu, size_t M)
{
    size_t d = aniso_integrand_dim(f), total = 1, i, j;
    double re = 0.0, im = 0.0, x[ANISO_MAX_DIM];
    for (j = 0; j < d; j++)
        total *= M;
    for (i = 0; i < total; i++) {
        size_t q = i;
        double ph = 0.0, v;
        for (j = 0; j < d; j++) {
            x[j] = ((double) (q % M) + 0.5) / (double) M;
            ph += nu[j] * x[j];
            q /= M;
        }
        v = aniso_integrand_evaluate(f, x);
        re += v * cos(2 * M_PI * ph);
        im -= v * sin(2 * M_PI * ph);
    }
    return (re * re + im * im) / ((double) total * (double) total);
}

START_TEST(test_spectrum_smooth)
{
    /* Exact grids as for the autocorrelation. */
    double nus[5][2] = { { 0, 0 }, { 1, 0 }, { 1, 2 }, { 3, 1 }, { -2, 5 } };
    aniso_integrand *g = make("gaussian", NULL), *c = make("cosines", NULL);
    int k;
    for (k = 0; k < 5; k++) {
        double a, b;
        ck_assert_int_eq(aniso_integrand_spectrum(g, nus[k], &a), 0);
        b = grid_power(g, nus[k], 64);
        ck_assert_msg(fabs(a - b) < 1e-13 * 0.0039, "gaussian: %.17g vs %.17g", a, b);
        ck_assert_int_eq(aniso_integrand_spectrum(c, nus[k], &a), 0);
        ck_assert(fabs(a - grid_power(c, nus[k], 64)) < 1e-13);
    }
    aniso_integrand_free(g);
    aniso_integrand_free(c);
}
END_TEST

static double
hankel_disk(double r, void *ctx)
{
    double rho = *(double *) ctx;
    return 2 * M_PI * r * gsl_sf_bessel_J0(2 * M_PI * rho * r);
}

static double
hankel_ball(double r, void *ctx)
{
    double rho = *(double *) ctx, z = 2 * M_PI * rho * r;
    return 4 * M_PI * r * r * (z == 0 ? 1.0 : sin(z) / z);
}

START_TEST(test_spectrum_indicators)
{
    /* The Fourier transform of a radial indicator is a Hankel transform,
     * 2 pi int_0^R r J_0(2 pi rho r) dr (disk) or 4 pi int_0^R r^2
     * sinc(2 pi rho r) dr (ball): QAG to 1e-13, independent of the J_1 and
     * j_1 closed forms, at integer and non-integer frequencies.  Then the
     * step's exact line spectrum against a 1024^2 midpoint grid: the grid
     * sum of 1[x < 1/2] e^(-2 pi i j x) has modulus 1 / (M sin(pi j / M))
     * for odd j, a relative error in the power of (pi j / M)^2 / 3 <
     * 3e-5 for j <= 3, and is zero (to rounding) at even j and off the
     * line. */
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
    aniso_integrand *disk = make("disk", NULL), *ball = make("ball", NULL), *step;
    double rhos[5] = { 0.0, 1.0, 2.5, 7.0, 31.0 };
    double line[5][2] = { { 1, 0 }, { 3, 0 }, { 2, 0 }, { 1, 1 }, { 0, 1 } };
    int k;
    for (k = 0; k < 5; k++) {
        gsl_function F;
        double v, err, a, nu2[2] = { rhos[k] * 0.6, rhos[k] * 0.8 }, nu3[3] = { 0, rhos[k], 0 };
        F.params = &rhos[k];
        F.function = hankel_disk;
        gsl_integration_qag(&F, 0.0, 0.25, 1e-15, 1e-13, 1000, GSL_INTEG_GAUSS61, w, &v, &err);
        ck_assert_int_eq(aniso_integrand_spectrum(disk, nu2, &a), 0);
        ck_assert_msg(fabs(a - v * v) < 1e-12 * 0.04, "disk rho %g: %.17g vs %.17g", rhos[k], a,
                      v * v);
        F.function = hankel_ball;
        gsl_integration_qag(&F, 0.0, 0.25, 1e-15, 1e-13, 1000, GSL_INTEG_GAUSS61, w, &v, &err);
        ck_assert_int_eq(aniso_integrand_spectrum(ball, nu3, &a), 0);
        ck_assert_msg(fabs(a - v * v) < 1e-12 * 0.005, "ball rho %g: %.17g vs %.17g", rhos[k], a,
                      v * v);
    }
    step = make("step", NULL);
    for (k = 0; k < 5; k++) {
        double a, b;
        aniso_integrand_spectrum(step, line[k], &a);
        b = grid_power(step, line[k], 1024);
        ck_assert_msg(fabs(a - b) < 1e-4 * (a > 0 ? a : 1e-6), "step nu (%g,%g): %.10g vs %.10g",
                      line[k][0], line[k][1], a, b);
    }
    {
        double odd[2] = { 0.5, 0 }, a;
        aniso_integrand_spectrum(step, odd, &a);
        ck_assert(a == 0.0);
    }
    gsl_integration_workspace_free(w);
    aniso_integrand_free(disk);
    aniso_integrand_free(ball);
    aniso_integrand_free(step);
}
END_TEST

START_TEST(test_spectrum_unknown)
{
    aniso_integrand *f = make("lightfield", NULL);
    double nu[4] = { 1, 0, 0, 0 }, a;
    ck_assert_int_eq(aniso_integrand_spectrum(f, nu, &a), ANISO_ENOTSUP);
    ck_assert(isnan(aniso_integrand_autocorrelation(f, nu)));
    aniso_integrand_free(f);
}
END_TEST

/* ---- light-field shear ---------------------------------------------------------------------- */

START_TEST(test_lightfield_shear_inverts)
{
    /* L(frac(x + s u), frac(y + s v), u, v) = T(x, y) for every real s: the
     * lens shear by the plane's own s turns L into the 2-D texture.  T is
     * Lipschitz (< 10), and frac(x + s u) - s u differs from x by rounding
     * (|s| < 4: 1e-15), so 1e-12. */
    double svals[5] = { 2.0, -3.0, 1.0, 0.37, 3.7 };
    gsl_rng *r = aniso_rng_alloc(9, 0);
    int k, i;
    for (k = 0; k < 5; k++) {
        aniso_integrand_params p;
        aniso_integrand *f;
        double pl, oc;
        aniso_integrand_params_default(&p);
        p.shear = svals[k];
        f = make("lightfield", &p);
        ck_assert_int_eq(aniso_integrand_lightfield_shears(f, &pl, &oc), 0);
        ck_assert(pl == svals[k] && isnan(oc));
        for (i = 0; i < 1000; i++) {
            double x = gsl_rng_uniform(r), y = gsl_rng_uniform(r), u = gsl_rng_uniform(r);
            double v = gsl_rng_uniform(r), q[4];
            q[0] = x + svals[k] * u;
            q[0] -= floor(q[0]);
            q[1] = y + svals[k] * v;
            q[1] -= floor(q[1]);
            q[2] = u;
            q[3] = v;
            ck_assert(fabs(aniso_integrand_evaluate(f, q) - aniso_integrand_texture(f, x, y))
                      < 1e-12);
        }
        aniso_integrand_free(f);
    }
    gsl_rng_free(r);
}
END_TEST

/* ---- the type table -------------------------------------------------------------------------- */

/* The test plugin (built from this file with -DANISO_TEST_PLUGIN). */
#define TEST_PLUGIN TEST_BUILDDIR "/.libs/libtestintegrand.so"

/* An instance of table entry t with default parameters: a prefix type gets
 * the test plugin as its argument. */
static aniso_integrand *
make_type(const aniso_integrand_type *t)
{
    char spec[1024];
    if (t->arg) {
        ck_assert_msg(strcmp(t->name, "plugin:") == 0, "no test argument for prefix type %s",
                      t->name);
        snprintf(spec, sizeof spec, "%s%s", t->name, TEST_PLUGIN);
    } else
        snprintf(spec, sizeof spec, "%s", t->name);
    ck_assert(aniso_integrand_type_lookup(spec) == t);
    return make(spec, NULL);
}

START_TEST(test_type_table)
{
    /* Every entry can be made with default parameters, is what its row
     * says, and evaluates to finite values; the list of built-ins is the
     * table's entries without an argument, in order. */
    const aniso_integrand_type *const *types = aniso_integrand_types();
    size_t nlist, k = 0, i, j, m;
    const aniso_integrand_info *list = aniso_integrand_list(&nlist);
    gsl_rng *r = aniso_rng_alloc(5, 0);
    for (i = 0; types[i]; i++) {
        const aniso_integrand_type *t = types[i];
        aniso_integrand *f = make_type(t);
        size_t d = aniso_integrand_dim(f);
        double x[ANISO_MAX_DIM], v;
        ck_assert(aniso_integrand_get_type(f) == t);
        ck_assert_uint_eq(d, t->dim_default);
        ck_assert_int_eq(aniso_integrand_get_class(f), t->cls);
        ck_assert_int_eq(aniso_integrand_has_spectrum(f), t->spectrum != NULL);
        if (!t->autocorrelation)
            ck_assert(!aniso_integrand_has_autocorrelation(f));
        ck_assert(isfinite(aniso_integrand_integral(f)));
        ck_assert(aniso_integrand_integral_error(f) >= 0.0);
        ck_assert(strlen(aniso_integrand_description(f)) > 0);
        for (m = 0; m < 256; m++) {
            for (j = 0; j < d; j++)
                x[j] = 4.0 * gsl_rng_uniform(r) - 2.0;
            v = aniso_integrand_evaluate(f, x);
            ck_assert_msg(isfinite(v), "%s: f = %g", t->name, v);
            if (aniso_integrand_has_autocorrelation(f))
                ck_assert(isfinite(aniso_integrand_autocorrelation(f, x)));
            if (aniso_integrand_has_spectrum(f)) {
                for (j = 0; j < d; j++)
                    x[j] = floor(x[j] * 8.0);
                ck_assert_int_eq(aniso_integrand_spectrum(f, x, &v), 0);
                ck_assert(isfinite(v) && v >= 0.0);
            }
        }
        if (!t->arg) {
            ck_assert_uint_lt(k, nlist);
            ck_assert_str_eq(list[k].name, t->name);
            ck_assert_int_eq(list[k].has_spectrum, t->spectrum != NULL);
            ck_assert_int_eq(list[k].has_autocorrelation, t->autocorrelation != NULL);
            k++;
        }
        aniso_integrand_free(f);
    }
    ck_assert_uint_eq(k, nlist);
    gsl_rng_free(r);
}
END_TEST

/* (1/M^d) sum over the midpoint grid of g(t) cos(2 pi nu.t), g = A
 * (acf = 1) or f^2 (acf = 0, nu ignored), with a compensated sum. */
static double
grid_coef(const aniso_integrand *f, int acf, const double *nu, size_t M)
{
    size_t d = aniso_integrand_dim(f), total = 1, i, j;
    double s = 0.0, c = 0.0, t[ANISO_MAX_DIM];
    for (j = 0; j < d; j++)
        total *= M;
    for (i = 0; i < total; i++) {
        size_t q = i;
        double ph = 0.0, v, y;
        for (j = 0; j < d; j++) {
            t[j] = ((double) (q % M) + 0.5) / (double) M;
            ph += nu[j] * t[j];
            q /= M;
        }
        if (acf)
            v = aniso_integrand_autocorrelation(f, t) * cos(2.0 * M_PI * ph);
        else {
            v = aniso_integrand_evaluate(f, t);
            v *= v;
        }
        /* Neumaier */
        y = s + v;
        c += fabs(s) >= fabs(v) ? (s - y) + v : (v - y) + s;
        s = y;
    }
    return (s + c) / (double) total;
}

/* Per type: the grid for the checks below and the error bounds.  On the
 * midpoint grid of M^d points the mean of A(t) cos(2 pi nu.t) is A^(nu)
 * plus aliased coefficients A^(mu), mu = +-nu + k M with k != 0, each with
 * a factor of modulus <= 1/2, and A^ = |f^|^2 (the Fourier series of A
 * converges absolutely for all of these).  So the error is at most
 * sum_{k != 0} |f^(nu + k M)|^2 plus rounding (a compensated sum: below
 * 1e-13 A(0), from the phases); |nu| <= 4.5 below, so |nu + k M| >= |k|
 * (M - 5).  acf_tol bounds the aliasing; sq_tol bounds |grid mean of f^2 -
 * A(0)| likewise (NAN: not checked here). */
static const struct {
    const char *name;
    size_t M;
    double acf_tol, sq_tol;
} table_tol[] = {
    /* |f^|^2 <= (2 pi s^2)^2 exp(-4 pi^2 s^2 59^2) ~ e^-1370: rounding
     * only; f^2's coefficients fall as exp(-pi^2 s^2 |nu|^2), e^-340 at 59. */
    { "gaussian", 64, 0.0, 0.0 },
    /* A and f^2 are trigonometric polynomials of degree <= 12 < 59: exact. */
    { "cosines", 64, 0.0, 0.0 },
    /* |f^(rho)|^2 = R^2 J_1(2 pi R rho)^2 / rho^2 with J_1(z)^2 <= 2/(pi z)
     * (1 + 1e-5) for z >= 2 pi R 251 = 394: <= R / (pi^2 rho^3) (1 + 1e-5);
     * summed over Z^2 \ 0 (sum |k|^-3 = 9.034) at rho >= 251 |k|:
     * R 9.04 / (pi^2 251^3) = 1.45e-8.  f^2 = f for the indicators: A(0) =
     * I is checked against the reference in test_acf_indicators_monte_carlo,
     * and a midpoint rule on an indicator has no sharp bound (the cells
     * within a diameter of the boundary allow 9 % for the disk, 65 % for
     * the ball). */
    { "disk", 256, 2e-8, NAN },
    /* |j_1(z)| <= 1/z + 1/z^2, so |f^(rho)|^2 <= R^2 / (pi^2 rho^4)
     * (1 + 1/z)^2 with z >= 2 pi R 59 = 92: 1.022 R^2 / (pi^2 rho^4); over
     * Z^3 \ 0 (sum |k|^-4 = 16.53) at rho >= 59 |k|: 8.9e-9. */
    { "ball", 64, 1e-8, NAN },
    /* p = (1, 0): A^ lives on the line (j, 0), 1/(pi j)^2 at odd j; the
     * aliases on it sum to <= 2 zeta(2) / (pi^2 (M - 4)^2) = 1/(3 508^2) =
     * 1.3e-6 (the nu off the line have none).  f^2 = f jumps at x = 0 and
     * 1/2, cell edges of an even grid: the midpoint rule is exact. */
    { "step", 512, 1.3e-6, 0.0 },
    /* f^2 = (1 + cos(2 pi (x + 2 y)) / 2)^2 has frequencies up to (2, 4):
     * exact on a 16^2 grid. */
    { "plugin:", 16, 0.0, 0.0 },
};

START_TEST(test_type_table_spectrum_acf)
{
    /* For every type with a spectrum and an autocorrelation, the grid
     * Fourier coefficients of A agree with |f^|^2 at integer frequencies
     * (0, on and off the axes, so the step's off-line zeros too); for every
     * type with an autocorrelation, A(0) = int f^2 on the grid. */
    const aniso_integrand_type *const *types = aniso_integrand_types();
    const double nus[6][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 1, 2, 1 }, { 3, 0, 1 },
                               { -2, 4, 0 } };
    size_t i, k, j;
    for (i = 0; types[i]; i++) {
        const aniso_integrand_type *t = types[i];
        aniso_integrand *f;
        double a0, tol = -1.0, sq = -1.0, zero[ANISO_MAX_DIM] = { 0 };
        size_t M = 0;
        if (!t->autocorrelation)
            continue;
        for (k = 0; k < sizeof table_tol / sizeof table_tol[0]; k++)
            if (strcmp(table_tol[k].name, t->name) == 0) {
                M = table_tol[k].M;
                tol = table_tol[k].acf_tol;
                sq = table_tol[k].sq_tol;
            }
        ck_assert_msg(M > 0, "type %s: add its grid and error bounds to table_tol", t->name);
        f = make_type(t);
        a0 = aniso_integrand_autocorrelation(f, zero);
        if (!isnan(sq)) {
            double g = grid_coef(f, 0, zero, M);
            ck_assert_msg(fabs(g - a0) <= sq + 1e-13 * a0, "%s: A(0) = %.17g, grid int f^2 = "
                          "%.17g", t->name, a0, g);
        }
        for (k = 0; t->spectrum && k < 6; k++) {
            double nu[ANISO_MAX_DIM] = { 0 }, s, g;
            for (j = 0; j < aniso_integrand_dim(f) && j < 3; j++)
                nu[j] = nus[k][j];
            ck_assert_int_eq(aniso_integrand_spectrum(f, nu, &s), 0);
            g = grid_coef(f, 1, nu, M);
            ck_assert_msg(fabs(g - s) <= tol + 1e-13 * a0, "%s nu=(%g,%g,%g): |f^|^2 = %.17g, "
                          "grid A^ = %.17g", t->name, nu[0], nu[1], nu[2], s, g);
        }
        aniso_integrand_free(f);
    }
}
END_TEST

/* ---- plugin ------------------------------------------------------------------------------------ */

START_TEST(test_plugin)
{
    aniso_integrand *f = NULL;
    double x[2] = { 0.25, 0.1 }, t[2] = { 0.1, 0.3 };
    int st = aniso_integrand_alloc("plugin:" TEST_PLUGIN, NULL, &f);
    ck_assert_msg(st == 0, "%s", aniso_error_message());
    ck_assert_uint_eq(aniso_integrand_dim(f), 2);
    ck_assert(aniso_integrand_integral(f) == 1.0);
    ck_assert(fabs(aniso_integrand_evaluate(f, x) - (1 + 0.5 * cos(2 * M_PI * 0.45))) < 1e-15);
    ck_assert_int_eq(aniso_integrand_has_autocorrelation(f), 1);
    ck_assert(fabs(aniso_integrand_autocorrelation(f, t) - grid_acf(f, t, 16)) < 1e-13);
    ck_assert_int_eq(aniso_integrand_get_class(f), ANISO_INTEGRAND_UNKNOWN);
    aniso_integrand_free(f);
}
END_TEST

int
main(void)
{
    Suite *s = suite_create("integrand");
    TCase *tc = tcase_create("core");

    gsl_set_error_handler_off();
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, test_registry);
    tcase_add_test(tc, test_reference_text_30_digits);
    tcase_add_test(tc, test_bad_parameters);
    tcase_add_test(tc, test_gaussian_reference_quadrature);
    tcase_add_test(tc, test_cosines_and_step_reference);
    tcase_add_test(tc, test_disk_reference_quadrature);
    tcase_add_test(tc, test_ball_reference_monte_carlo);
    tcase_add_test(tc, test_lightfield_reference);
    tcase_add_test(tc, test_occluder_reference);
    tcase_add_test(tc, test_smooth_integrands_have_no_seam);
    tcase_add_test(tc, test_acf_smooth);
    tcase_add_test(tc, test_acf_indicators_monte_carlo);
    tcase_add_test(tc, test_spectrum_smooth);
    tcase_add_test(tc, test_spectrum_indicators);
    tcase_add_test(tc, test_spectrum_unknown);
    tcase_add_test(tc, test_lightfield_shear_inverts);
    tcase_add_test(tc, test_plugin);
    tcase_add_test(tc, test_type_table);
    tcase_add_test(tc, test_type_table_spectrum_acf);
    suite_add_tcase(s, tc);
    return aniso_test_run(s);
}

#endif
