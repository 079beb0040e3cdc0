/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* verify/integrand_smooth.c: the smooth integrands with closed forms, the
 * periodised Gaussian and the cosine sums (formulas in integrand.h). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mpfr.h>

#include "../core/error.h"
#include "integrand_impl.h"

/* Most cosine terms accepted. */
#define MAX_COS_TERMS 4096

/* ---- periodised Gaussian -------------------------------------------------- */

typedef struct {
    double sigma;
    int images, images_a; /* image range K for f and for A (sigma sqrt 2) */
    double center[ANISO_MAX_DIM];
} gaussian_data;

/* Images |k| <= K of u in [-1/2, 1/2]: a dropped image (|k| >= K + 1, at
 * distance >= K + 1/2) is below the largest term (distance <= 1/2) by
 * exp(-K (K + 1) / (2 s^2)) < e^-40 when K (K + 1) > 80 s^2. */
static int
gauss_images(double s)
{
    int K = 1;
    while ((double) (K * (K + 1)) <= 80.0 * s * s)
        K++;
    return K;
}

static double
gauss1(double t, double s, int K)
{
    double u = aniso_igd_min_image(t), sum = 0.0, inv = 1.0 / (2.0 * s * s);
    int k;
    /* Smallest terms first. */
    for (k = K; k >= 1; k--) {
        double a = u + k, b = u - k;
        sum += exp(-a * a * inv) + exp(-b * b * inv);
    }
    return sum + exp(-u * u * inv);
}

static double
gaussian_value(const aniso_integrand *f, const double *x)
{
    const gaussian_data *g = f->data;
    double v = 1.0;
    size_t i;
    for (i = 0; i < f->d; i++)
        v *= gauss1(x[i] - g->center[i], g->sigma, g->images);
    return v;
}

static double
gaussian_acf(const aniso_integrand *f, const double *t)
{
    const gaussian_data *g = f->data;
    double v = pow(M_PI * g->sigma * g->sigma, 0.5 * (double) f->d);
    double s2 = g->sigma * M_SQRT2;
    size_t i;
    for (i = 0; i < f->d; i++)
        v *= gauss1(t[i], s2, g->images_a);
    return v;
}

static int
gaussian_spectrum(const aniso_integrand *f, const double *nu, double *out)
{
    const gaussian_data *g = f->data;
    double s2 = g->sigma * g->sigma, n2 = aniso_igd_norm2(nu, f->d);
    *out = pow(2.0 * M_PI * s2, (double) f->d) * exp(-4.0 * M_PI * M_PI * s2 * n2);
    return ANISO_SUCCESS;
}

static int
gaussian_init(aniso_integrand *f, const char *arg, const aniso_integrand_params *p)
{
    gaussian_data *g;
    mpfr_t v, t;
    char c[256];
    int st;
    (void) arg;
    if (!(p->sigma > 0.0 && p->sigma <= 1.0))
        return aniso_error(ANISO_EINVAL, "gaussian: sigma must be in (0, 1], not %g", p->sigma);
    if (!(f->data = g = calloc(1, sizeof *g)))
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if ((st = aniso_igd_set_center(g->center, f->d, p)))
        return st;
    g->sigma = p->sigma;
    g->images = gauss_images(g->sigma);
    g->images_a = gauss_images(g->sigma * M_SQRT2);
    mpfr_inits2(128, v, t, (mpfr_ptr) 0);
    mpfr_const_pi(v, MPFR_RNDN);
    mpfr_mul_ui(v, v, 2, MPFR_RNDN);
    mpfr_set_d(t, g->sigma, MPFR_RNDN);
    mpfr_sqr(t, t, MPFR_RNDN);
    mpfr_mul(v, v, t, MPFR_RNDN);           /* 2 pi sigma^2 */
    mpfr_set_ui(t, (unsigned long) f->d, MPFR_RNDN);
    mpfr_div_ui(t, t, 2, MPFR_RNDN);
    mpfr_pow(v, v, t, MPFR_RNDN);           /* ^(d/2) */
    aniso_igd_set_ref_mpfr(f, v, "closed form (2 pi sigma^2)^(d/2)");
    mpfr_clears(v, t, (mpfr_ptr) 0);
    aniso_igd_center_text(g->center, f->d, c, sizeof c);
    snprintf(f->description, sizeof f->description,
             "gaussian d=%zu sigma=%.6g centre=(%s) images |k|<=%d", f->d, g->sigma, c,
             g->images);
    return ANISO_SUCCESS;
}

const aniso_integrand_type aniso_integrand_gaussian = {
    "gaussian", NULL,
    "periodised Gaussian sum_k exp(-|x-c+k|^2/(2 sigma^2)) (smooth)",
    ANISO_INTEGRAND_BEST, 2, 1, 0,
    NULL, gaussian_init, gaussian_value, gaussian_spectrum, gaussian_acf, NULL
};

/* ---- cosine sums ---------------------------------------------------------------- */

typedef struct {
    size_t nterms;
    long *freq;   /* nterms x d, row-major */
    double *amp, *phase, a0;
} cosines_data;

static double
cosines_value(const aniso_integrand *f, const double *x)
{
    const cosines_data *c = f->data;
    double v = c->a0;
    size_t i, j;
    for (j = 0; j < c->nterms; j++) {
        const long *nu = c->freq + j * f->d;
        double z = 0.0;
        for (i = 0; i < f->d; i++)
            z += (double) nu[i] * aniso_igd_frac(x[i]);
        v += c->amp[j] * cos(2.0 * M_PI * aniso_igd_frac(z) + c->phase[j]);
    }
    return v;
}

static double
cosines_acf(const aniso_integrand *f, const double *t)
{
    const cosines_data *c = f->data;
    aniso_igd_sum s = { 0, 0 };
    size_t i, j;
    for (j = 0; j < c->nterms; j++) {
        const long *nu = c->freq + j * f->d;
        double z = 0.0;
        for (i = 0; i < f->d; i++)
            z += (double) nu[i] * aniso_igd_min_image(t[i]);
        aniso_numeric_sum_add(&s, 0.5 * c->amp[j] * c->amp[j]
                                  * cos(2.0 * M_PI * aniso_igd_min_image(z)));
    }
    aniso_numeric_sum_add(&s, c->a0 * c->a0);
    return aniso_numeric_sum_value(&s);
}

static int
cosines_spectrum(const aniso_integrand *f, const double *nu, double *out)
{
    const cosines_data *c = f->data;
    size_t i, j;
    *out = 0.0;
    if (aniso_igd_norm2(nu, f->d) == 0.0) {
        *out = c->a0 * c->a0;
        return ANISO_SUCCESS;
    }
    for (j = 0; j < c->nterms; j++) {
        const long *q = c->freq + j * f->d;
        int plus = 1, minus = 1;
        for (i = 0; i < f->d; i++) {
            plus &= nu[i] == (double) q[i];
            minus &= nu[i] == -(double) q[i];
        }
        if (plus || minus) {
            *out = 0.25 * c->amp[j] * c->amp[j];
            break;
        }
    }
    return ANISO_SUCCESS;
}

static void
cosines_free(void *data)
{
    cosines_data *c = data;
    free(c->freq);
    free(c->amp);
    free(c->phase);
    free(c);
}

/* The terms from p, or the default set nu_j = j e_(j-1) + e_j, a_j = 1/j,
 * phi_j = j. */
static void
cosines_fill(cosines_data *c, size_t d, const aniso_integrand_params *p)
{
    size_t j;
    if (p->cos_terms) {
        memcpy(c->freq, p->cos_freq, c->nterms * d * sizeof *c->freq);
        for (j = 0; j < c->nterms; j++) {
            c->amp[j] = p->cos_amp[j];
            c->phase[j] = p->cos_phase ? p->cos_phase[j] : 0.0;
        }
        c->a0 = isnan(p->cos_const) ? 0.0 : p->cos_const;
        return;
    }
    for (j = 1; j <= 6; j++) {
        long *nu = c->freq + (j - 1) * d;
        if (d == 1)
            nu[0] = (long) j;
        else {
            nu[(j - 1) % d] += (long) j;
            nu[j % d] += 1;
        }
        c->amp[j - 1] = 1.0 / (double) j;
        c->phase[j - 1] = (double) j;
    }
    c->a0 = isnan(p->cos_const) ? 1.0 : p->cos_const;
}

/* Finite terms with distinct, non-zero, not opposite frequencies. */
static int
cosines_check(const cosines_data *c, size_t d)
{
    size_t j, k, i;
    for (j = 0; j < c->nterms; j++) {
        int zero = 1;
        if (!isfinite(c->amp[j]) || !isfinite(c->phase[j]))
            return aniso_error(ANISO_EINVAL, "cosines: term %zu has a non-finite amplitude or "
                               "phase", j + 1);
        for (i = 0; i < d; i++) {
            zero &= c->freq[j * d + i] == 0;
            if (labs(c->freq[j * d + i]) > 1000000)
                return aniso_error(ANISO_EINVAL, "cosines: term %zu frequency too large", j + 1);
        }
        if (zero)
            return aniso_error(ANISO_EINVAL, "cosines: term %zu has frequency 0 (use the "
                               "constant a_0)", j + 1);
        for (k = 0; k < j; k++) {
            int same = 1, opp = 1;
            for (i = 0; i < d; i++) {
                same &= c->freq[j * d + i] == c->freq[k * d + i];
                opp &= c->freq[j * d + i] == -c->freq[k * d + i];
            }
            if (same || opp)
                return aniso_error(ANISO_EINVAL, "cosines: terms %zu and %zu have equal or "
                                   "opposite frequencies (merge them)", k + 1, j + 1);
        }
    }
    if (!isfinite(c->a0))
        return aniso_error(ANISO_EINVAL, "cosines: the constant is not finite");
    return ANISO_SUCCESS;
}

static int
cosines_init(aniso_integrand *f, const char *arg, const aniso_integrand_params *p)
{
    size_t d = f->d;
    cosines_data *c;
    mpfr_t v;
    int st;
    (void) arg;
    if (p->cos_terms > MAX_COS_TERMS)
        return aniso_error(ANISO_EINVAL, "cosines: at most %d terms", MAX_COS_TERMS);
    if (p->cos_terms && (!p->cos_freq || !p->cos_amp))
        return aniso_error(ANISO_EINVAL, "cosines: cos_terms given without frequencies and "
                           "amplitudes");
    if (!(f->data = c = calloc(1, sizeof *c)))
        return aniso_error(ANISO_ENOMEM, "out of memory");
    c->nterms = p->cos_terms ? p->cos_terms : 6;
    c->freq = calloc(c->nterms * d, sizeof *c->freq);
    c->amp = calloc(c->nterms, sizeof *c->amp);
    c->phase = calloc(c->nterms, sizeof *c->phase);
    if (!c->freq || !c->amp || !c->phase)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    cosines_fill(c, d, p);
    if ((st = cosines_check(c, d)))
        return st;
    mpfr_init2(v, 128);
    mpfr_set_d(v, c->a0, MPFR_RNDN);
    aniso_igd_set_ref_mpfr(f, v, "closed form a_0");
    mpfr_clear(v);
    snprintf(f->description, sizeof f->description, "cosines d=%zu terms=%zu a0=%.6g%s", d,
             c->nterms, c->a0, p->cos_terms ? "" : " (default set nu_j = j e_(j-1) + e_j, "
             "a_j = 1/j, phi_j = j)");
    return ANISO_SUCCESS;
}

const aniso_integrand_type aniso_integrand_cosines = {
    "cosines", NULL,
    "a_0 + sum_j a_j cos(2 pi nu_j.x + phi_j), known coefficients (smooth)",
    ANISO_INTEGRAND_BEST, 2, 1, 0,
    NULL, cosines_init, cosines_value, cosines_spectrum, cosines_acf, cosines_free
};
