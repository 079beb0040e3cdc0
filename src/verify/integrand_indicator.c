/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* verify/integrand_indicator.c: the discontinuous integrands with closed
 * forms: the indicators of a disk and a ball (the worst case of
 * doc/theory.md section 3) and the periodic step along a lattice direction
 * (energy on a lattice line); formulas in integrand.h. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_math.h>
#include <gsl/gsl_sf_bessel.h>
#include <mpfr.h>

#include "../core/error.h"
#include "integrand_impl.h"

/* ---- disk and ball ---------------------------------------------------------- */

typedef struct {
    double radius;
    double center[ANISO_MAX_DIM];
} body_data;

static double
body_value(const aniso_integrand *f, const double *x)
{
    const body_data *b = f->data;
    double r2 = 0.0;
    size_t i;
    for (i = 0; i < f->d; i++) {
        double t = aniso_igd_min_image(x[i] - b->center[i]);
        r2 += t * t;
    }
    return r2 < b->radius * b->radius ? 1.0 : 0.0;
}

/* |t|^2 at the minimum image. */
static double
min_image_norm2(const double *t, size_t d)
{
    double r2 = 0.0;
    size_t i;
    for (i = 0; i < d; i++) {
        double u = aniso_igd_min_image(t[i]);
        r2 += u * u;
    }
    return r2;
}

/* R <= 1/4: only the minimum image can overlap, so A(t) is the overlap of
 * two bodies at the minimum-image distance. */
static double
disk_acf(const aniso_integrand *f, const double *t)
{
    const body_data *b = f->data;
    double R = b->radius, r2 = min_image_norm2(t, f->d), r;
    if (r2 >= 4.0 * R * R)
        return 0.0;
    r = sqrt(r2);
    return 2.0 * R * R * acos(r / (2.0 * R)) - 0.5 * r * sqrt(4.0 * R * R - r2);
}

static double
ball_acf(const aniso_integrand *f, const double *t)
{
    const body_data *b = f->data;
    double R = b->radius, r2 = min_image_norm2(t, f->d), r;
    if (r2 >= 4.0 * R * R)
        return 0.0;
    r = sqrt(r2);
    return M_PI * (4.0 * R + r) * (2.0 * R - r) * (2.0 * R - r) / 12.0;
}

static int
disk_spectrum(const aniso_integrand *f, const double *nu, double *out)
{
    const body_data *b = f->data;
    double n2 = aniso_igd_norm2(nu, f->d), R = b->radius, r = sqrt(n2);
    if (r == 0.0)
        *out = M_PI * M_PI * R * R * R * R;
    else {
        double J = gsl_sf_bessel_J1(2.0 * M_PI * R * r);
        *out = R * R * J * J / n2;
    }
    return ANISO_SUCCESS;
}

static int
ball_spectrum(const aniso_integrand *f, const double *nu, double *out)
{
    const body_data *b = f->data;
    double R = b->radius, z = 2.0 * M_PI * R * sqrt(aniso_igd_norm2(nu, f->d)), v;
    if (z == 0.0)
        v = 4.0 / 3.0 * M_PI * R * R * R;
    else
        v = 4.0 * M_PI * R * R * R * gsl_sf_bessel_j1(z) / z;
    *out = v * v;
    return ANISO_SUCCESS;
}

/* Disk (d = 2) or ball (d = 3): I = pi R^2 or 4/3 pi R^3. */
static int
body_init(aniso_integrand *f, const char *arg, const aniso_integrand_params *p)
{
    body_data *b;
    mpfr_t v, t;
    char c[256];
    int st;
    (void) arg;
    if (!(p->radius > 0.0 && p->radius <= 0.25))
        return aniso_error(ANISO_EINVAL, "%s: radius must be in (0, 1/4], not %g (a larger "
                           "body would overlap its periodic images' lens)", f->name, p->radius);
    if (!(f->data = b = calloc(1, sizeof *b)))
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if ((st = aniso_igd_set_center(b->center, f->d, p)))
        return st;
    b->radius = p->radius;
    mpfr_inits2(128, v, t, (mpfr_ptr) 0);
    mpfr_const_pi(v, MPFR_RNDN);
    mpfr_set_d(t, b->radius, MPFR_RNDN);
    mpfr_pow_ui(t, t, (unsigned long) f->d, MPFR_RNDN);
    mpfr_mul(v, v, t, MPFR_RNDN);
    if (f->d == 3) {
        mpfr_mul_ui(v, v, 4, MPFR_RNDN);
        mpfr_div_ui(v, v, 3, MPFR_RNDN);
    }
    aniso_igd_set_ref_mpfr(f, v, f->d == 2 ? "closed form pi R^2" : "closed form 4/3 pi R^3");
    mpfr_clears(v, t, (mpfr_ptr) 0);
    aniso_igd_center_text(b->center, f->d, c, sizeof c);
    snprintf(f->description, sizeof f->description, "%s d=%zu R=%.6g centre=(%s)", f->name,
             f->d, b->radius, c);
    return ANISO_SUCCESS;
}

const aniso_integrand_type aniso_integrand_disk = {
    "disk", NULL,
    "indicator of a disk of radius R <= 1/4 (worst case)",
    ANISO_INTEGRAND_WORST, 2, 2, 2,
    NULL, body_init, body_value, disk_spectrum, disk_acf, NULL
};

const aniso_integrand_type aniso_integrand_ball = {
    "ball", NULL,
    "indicator of a ball of radius R <= 1/4 in 3-D (worst case)",
    ANISO_INTEGRAND_WORST, 3, 3, 3,
    NULL, body_init, body_value, ball_spectrum, ball_acf, NULL
};

/* ---- periodic step ------------------------------------------------------------------- */

typedef struct {
    long dir[ANISO_MAX_DIM];
} step_data;

static double
step_value(const aniso_integrand *f, const double *x)
{
    const step_data *s = f->data;
    double z = 0.0;
    size_t i;
    for (i = 0; i < f->d; i++)
        z += (double) s->dir[i] * aniso_igd_frac(x[i]);
    return aniso_igd_frac(z) < 0.5 ? 1.0 : 0.0;
}

static double
step_acf(const aniso_integrand *f, const double *t)
{
    const step_data *sd = f->data;
    double z = 0.0, s;
    size_t i;
    for (i = 0; i < f->d; i++)
        z += (double) sd->dir[i] * aniso_igd_min_image(t[i]);
    s = aniso_igd_frac(z);
    return 0.5 - (s < 1.0 - s ? s : 1.0 - s);
}

/* Nonzero only at nu = j p. */
static int
step_spectrum(const aniso_integrand *f, const double *nu, double *out)
{
    const step_data *s = f->data;
    size_t piv = 0, i;
    double jj;
    while (s->dir[piv] == 0)
        piv++;
    jj = nu[piv] / (double) s->dir[piv];
    *out = 0.0;
    if (!aniso_igd_is_integer(jj))
        return ANISO_SUCCESS;
    for (i = 0; i < f->d; i++)
        if (nu[i] != jj * (double) s->dir[i])
            return ANISO_SUCCESS;
    if (jj == 0.0)
        *out = 0.25;
    else if (fmod(fabs(jj), 2.0) == 1.0)
        *out = 1.0 / (M_PI * M_PI * jj * jj);
    return ANISO_SUCCESS;
}

/* The dimension is the direction's length when one is given. */
static int
step_dimension(const aniso_integrand_params *p, size_t *d)
{
    *d = p->dim ? p->dim : aniso_integrand_step.dim_default;
    if (!p->direction_len)
        return ANISO_SUCCESS;
    if (p->dim && p->dim != p->direction_len)
        return aniso_error(ANISO_EINVAL, "step: the direction has %zu components but the "
                           "dimension is %zu", p->direction_len, p->dim);
    *d = p->direction_len;
    return ANISO_SUCCESS;
}

static int
step_init(aniso_integrand *f, const char *arg, const aniso_integrand_params *p)
{
    step_data *s;
    mpfr_t v;
    size_t i, used;
    int nonzero = 0;
    (void) arg;
    if (!(f->data = s = calloc(1, sizeof *s)))
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < f->d; i++) {
        long q = p->direction ? p->direction[i] : (i == 0 ? 1 : 0);
        if (q > 1000000 || q < -1000000)
            return aniso_error(ANISO_EINVAL, "step: direction component %ld is too large", q);
        s->dir[i] = q;
        nonzero |= q != 0;
    }
    if (!nonzero)
        return aniso_error(ANISO_EINVAL, "step: the direction must not be zero");
    mpfr_init2(v, 128);
    mpfr_set_d(v, 0.5, MPFR_RNDN);
    aniso_igd_set_ref_mpfr(f, v, "closed form 1/2");
    mpfr_clear(v);
    used = (size_t) snprintf(f->description, sizeof f->description, "step 1[frac(p.x)<1/2] p=(");
    for (i = 0; i < f->d && used + 24 < sizeof f->description; i++)
        used += (size_t) snprintf(f->description + used, sizeof f->description - used, "%s%ld",
                                  i ? "," : "", s->dir[i]);
    snprintf(f->description + used, sizeof f->description - used, ")");
    return ANISO_SUCCESS;
}

const aniso_integrand_type aniso_integrand_step = {
    "step", NULL,
    "periodic step 1[frac(p.x) < 1/2] along an integer direction p",
    ANISO_INTEGRAND_LINE, 2, 1, 0,
    step_dimension, step_init, step_value, step_spectrum, step_acf, NULL
};
