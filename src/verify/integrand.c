/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* integrand.c: the registry of 1-periodic test integrands (see integrand.h). */
#include <config.h>

#include <dlfcn.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_sf_bessel.h>
#include <mpfr.h>

#include "../core/error.h"
#include "../core/numeric.h"
#include "integrand.h"
#include "../core/pointset.h"
#include "../core/rng.h"

enum kind {
    K_GAUSSIAN, K_COSINES, K_DISK, K_BALL, K_STEP, K_LIGHTFIELD, K_OCCLUDER, K_PLUGIN
};

/* Gauss-Legendre nodes per cell: exact for degree <= 15, the texture is
 * degree <= 12 in each variable (13 after one integration). */
#define GL_NODES 8
/* Most cosine terms accepted. */
#define MAX_COS_TERMS 4096

static const aniso_integrand_info registry[] = {
    { "gaussian", "periodised Gaussian sum_k exp(-|x-c+k|^2/(2 sigma^2)) (smooth)", 2, 1, 0,
      ANISO_INTEGRAND_BEST, 1, 1 },
    { "cosines", "a_0 + sum_j a_j cos(2 pi nu_j.x + phi_j), known coefficients (smooth)", 2, 1,
      0, ANISO_INTEGRAND_BEST, 1, 1 },
    { "disk", "indicator of a disk of radius R <= 1/4 (worst case)", 2, 2, 2,
      ANISO_INTEGRAND_WORST, 1, 1 },
    { "ball", "indicator of a ball of radius R <= 1/4 in 3-D (worst case)", 3, 3, 3,
      ANISO_INTEGRAND_WORST, 1, 1 },
    { "step", "periodic step 1[frac(p.x) < 1/2] along an integer direction p", 2, 1, 0,
      ANISO_INTEGRAND_LINE, 1, 1 },
    { "lightfield", "4-D light field T(x - s u, y - s v) of a Perlin-textured plane", 4, 4, 4,
      ANISO_INTEGRAND_BEST, 0, 0 },
    { "lightfield-occluder", "4-D light field: stripe occluder at shear s1 before a textured "
      "plane at shear s2", 4, 4, 4, ANISO_INTEGRAND_LINE, 0, 0 },
};

#define N_REGISTRY (sizeof registry / sizeof registry[0])

typedef double (*plugin_eval_fn)(const double *x, size_t d);

struct aniso_integrand {
    enum kind kind;
    char *name;
    size_t d;
    aniso_integrand_class cls;
    int periodic;
    char description[512];

    double ref, ref_err;
    char ref_text[64];
    char ref_method[128];

    /* gaussian */
    double sigma;
    int images, images_a; /* image range K for f and for A (sigma sqrt 2) */
    /* gaussian, disk, ball */
    double center[ANISO_MAX_DIM];
    double radius;
    /* step */
    long dir[ANISO_MAX_DIM];
    /* cosines */
    size_t nterms;
    long *freq;
    double *amp, *phase, a0;
    /* light fields */
    double s_plane, s_occ, occ_width, occ_value;
    size_t cells;
    double *grad; /* cells x cells x 2 */
    gsl_integration_glfixed_table *gl;
    /* plugin */
    void *handle;
    plugin_eval_fn p_eval;
    plugin_eval_fn p_acf;
};

const char *
aniso_integrand_class_name(aniso_integrand_class c)
{
    switch (c) {
    case ANISO_INTEGRAND_BEST: return "best";
    case ANISO_INTEGRAND_WORST: return "worst";
    case ANISO_INTEGRAND_LINE: return "line";
    default: return "unknown";
    }
}

void
aniso_integrand_params_default(aniso_integrand_params *p)
{
    memset(p, 0, sizeof *p);
    p->sigma = 0.1;
    p->radius = 0.25;
    p->shear = NAN;
    p->shear_occluder = NAN;
    p->shear_plane = NAN;
    p->occluder_width = NAN;
    p->occluder_value = NAN;
    p->texture_seed = 1;
    p->cos_const = NAN;
}

const aniso_integrand_info *
aniso_integrand_list(size_t *count)
{
    if (count)
        *count = N_REGISTRY;
    return registry;
}

/* ---- small helpers ------------------------------------------------------ */

static double
frac(double x)
{
    double f = x - floor(x);
    return f < 1.0 ? f : 0.0;
}

/* Minimum-image representative of t in [-1/2, 1/2). */
static double
min_image(double t)
{
    return t - floor(t + 0.5);
}

/* Neumaier's compensated sum (core/numeric.h), under its short local name. */
typedef aniso_numeric_sum ksum;
#define ksum_add aniso_numeric_sum_add
#define ksum_value aniso_numeric_sum_value

static int
is_integer(double x)
{
    return isfinite(x) && x == floor(x);
}

/* Reference text with 30 significant digits from an MPFR value. */
static void
set_ref_mpfr(aniso_integrand *f, mpfr_t v, const char *method)
{
    f->ref = mpfr_get_d(v, MPFR_RNDN);
    mpfr_snprintf(f->ref_text, sizeof f->ref_text, "%.30Rg", v);
    /* The double is the correctly rounded value of the exact expression in
     * the (double) parameters. */
    f->ref_err = 0.5 * fabs(f->ref) * DBL_EPSILON;
    snprintf(f->ref_method, sizeof f->ref_method, "%s", method);
}

static void
set_ref_double(aniso_integrand *f, double v, double err, const char *method)
{
    f->ref = v;
    snprintf(f->ref_text, sizeof f->ref_text, "%.17g", v);
    f->ref_err = err;
    snprintf(f->ref_method, sizeof f->ref_method, "%s", method);
}

/* ---- periodised Gaussian -------------------------------------------------- */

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
    double u = min_image(t), sum = 0.0, inv = 1.0 / (2.0 * s * s);
    int k;
    /* Smallest terms first. */
    for (k = K; k >= 1; k--) {
        double a = u + k, b = u - k;
        sum += exp(-a * a * inv) + exp(-b * b * inv);
    }
    return sum + exp(-u * u * inv);
}

static double
gaussian_eval(const aniso_integrand *f, const double *x)
{
    double v = 1.0;
    size_t i;
    for (i = 0; i < f->d; i++)
        v *= gauss1(x[i] - f->center[i], f->sigma, f->images);
    return v;
}

static double
gaussian_acf(const aniso_integrand *f, const double *t)
{
    double v = pow(M_PI * f->sigma * f->sigma, 0.5 * (double) f->d);
    double s2 = f->sigma * M_SQRT2;
    size_t i;
    for (i = 0; i < f->d; i++)
        v *= gauss1(t[i], s2, f->images_a);
    return v;
}

/* ---- Perlin texture ------------------------------------------------------ */

static double
fade(double t)
{
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

static double
perlin(const aniso_integrand *f, double x, double y)
{
    size_t P = f->cells, i0, j0, i1, j1;
    double X = frac(x) * (double) P, Y = frac(y) * (double) P, fx, fy, u, v;
    const double *g00, *g10, *g01, *g11;
    double d00, d10, d01, d11;

    i0 = (size_t) X;
    j0 = (size_t) Y;
    if (i0 >= P)
        i0 = P - 1;
    if (j0 >= P)
        j0 = P - 1;
    fx = X - (double) i0;
    fy = Y - (double) j0;
    i1 = (i0 + 1) % P;
    j1 = (j0 + 1) % P;
    g00 = f->grad + 2 * (i0 * P + j0);
    g10 = f->grad + 2 * (i1 * P + j0);
    g01 = f->grad + 2 * (i0 * P + j1);
    g11 = f->grad + 2 * (i1 * P + j1);
    d00 = g00[0] * fx + g00[1] * fy;
    d10 = g10[0] * (fx - 1.0) + g10[1] * fy;
    d01 = g01[0] * fx + g01[1] * (fy - 1.0);
    d11 = g11[0] * (fx - 1.0) + g11[1] * (fy - 1.0);
    u = fade(fx);
    v = fade(fy);
    return (1.0 - v) * ((1.0 - u) * d00 + u * d10) + v * ((1.0 - u) * d01 + u * d11);
}

static double
texture(const aniso_integrand *f, double x, double y)
{
    double a = 0.5 + 0.5 * perlin(f, x, y);
    return a * a;
}


/* tau(x) = int_0^1 T(x, y) dy, exact: T is a polynomial in y on each cell. */
static double
texture_marginal(const aniso_integrand *f, double x)
{
    const gsl_integration_glfixed_table *t = f->gl;
    double h = 1.0 / (double) f->cells;
    ksum s = { 0, 0 };
    size_t j, b;
    for (j = 0; j < f->cells; j++)
        for (b = 0; b < GL_NODES; b++) {
            double y, w;
            gsl_integration_glfixed_point((double) j * h, (double) (j + 1) * h, b, &y, &w, t);
            ksum_add(&s, w * texture(f, x, y));
        }
    return ksum_value(&s);
}

static double
texture_integral(const aniso_integrand *f)
{
    const gsl_integration_glfixed_table *t = f->gl;
    double h = 1.0 / (double) f->cells;
    ksum s = { 0, 0 };
    size_t i, a;
    for (i = 0; i < f->cells; i++)
        for (a = 0; a < GL_NODES; a++) {
            double x, w;
            gsl_integration_glfixed_point((double) i * h, (double) (i + 1) * h, a, &x, &w, t);
            ksum_add(&s, w * texture_marginal(f, x));
        }
    return ksum_value(&s);
}

static int
cmp_double(const void *a, const void *b)
{
    double x = *(const double *) a, y = *(const double *) b;
    return (x > y) - (x < y);
}

/* Sorted break points of [lo, hi] at lo, hi and c + k h in between. */
static size_t
breaks(double lo, double hi, double c, double h, double *out, size_t max)
{
    size_t n = 0;
    long k, k0 = (long) ceil((lo - c) / h), k1 = (long) floor((hi - c) / h);
    out[n++] = lo;
    for (k = k0; k <= k1 && n + 1 < max; k++) {
        double b = c + (double) k * h;
        if (b > lo && b < hi)
            out[n++] = b;
    }
    out[n++] = hi;
    return n;
}

/* G(u) = int_w^1 tau(a - D u) da, split where a - D u crosses a cell edge. */
static double
occluder_inner(const aniso_integrand *f, double D, double u)
{
    const gsl_integration_glfixed_table *t = f->gl;
    double h = 1.0 / (double) f->cells, bp[200];
    size_t nb = breaks(f->occ_width, 1.0, D * u, h, bp, 200), i, a;
    ksum s = { 0, 0 };
    for (i = 0; i + 1 < nb; i++)
        for (a = 0; a < GL_NODES; a++) {
            double x, w;
            gsl_integration_glfixed_point(bp[i], bp[i + 1], a, &x, &w, t);
            ksum_add(&s, w * texture_marginal(f, x - D * u));
        }
    return ksum_value(&s);
}

static int
occluder_reference(const aniso_integrand *f, double *out)
{
    const gsl_integration_glfixed_table *t = f->gl;
    double D = f->s_plane - f->s_occ, h = 1.0 / (double) f->cells, *bp;
    size_t max, nb = 0, i, a;
    ksum s = { 0, 0 };

    if (D == 0.0) {
        *out = f->occ_value * f->occ_width + occluder_inner(f, 0.0, 0.0);
        return ANISO_SUCCESS;
    }
    /* G is a polynomial in u between the u where w - D u or 1 - D u lies on
     * a cell edge k h. */
    max = 2 * ((size_t) ceil(fabs(D) / h) + 4) + 4;
    bp = malloc(max * sizeof *bp);
    if (!bp)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    bp[nb++] = 0.0;
    bp[nb++] = 1.0;
    {
        double ends[2] = { f->occ_width, 1.0 };
        int e;
        for (e = 0; e < 2; e++) {
            /* u = (end - k h) / D in (0, 1) */
            double lo = D > 0 ? ends[e] - D : ends[e], hi = D > 0 ? ends[e] : ends[e] - D;
            long k, k0 = (long) ceil(lo / h), k1 = (long) floor(hi / h);
            for (k = k0; k <= k1 && nb < max; k++) {
                double u = (ends[e] - (double) k * h) / D;
                if (u > 0.0 && u < 1.0)
                    bp[nb++] = u;
            }
        }
    }
    qsort(bp, nb, sizeof *bp, cmp_double);
    for (i = 0; i + 1 < nb; i++) {
        if (!(bp[i + 1] > bp[i]))
            continue;
        for (a = 0; a < GL_NODES; a++) {
            double u, w;
            gsl_integration_glfixed_point(bp[i], bp[i + 1], a, &u, &w, t);
            ksum_add(&s, w * occluder_inner(f, D, u));
        }
    }
    free(bp);
    *out = f->occ_value * f->occ_width + ksum_value(&s);
    return ANISO_SUCCESS;
}

static double
lightfield_eval(const aniso_integrand *f, const double *x)
{
    return texture(f, x[0] - f->s_plane * x[2], x[1] - f->s_plane * x[3]);
}

static double
occluder_eval(const aniso_integrand *f, const double *x)
{
    if (frac(x[0] - f->s_occ * x[2]) < f->occ_width)
        return f->occ_value;
    return texture(f, x[0] - f->s_plane * x[2], x[1] - f->s_plane * x[3]);
}

/* ---- evaluation ------------------------------------------------------------- */

double
aniso_integrand_evaluate(const aniso_integrand *f, const double *x)
{
    size_t i, j;
    switch (f->kind) {
    case K_GAUSSIAN:
        return gaussian_eval(f, x);
    case K_COSINES: {
        double v = f->a0;
        for (j = 0; j < f->nterms; j++) {
            const long *nu = f->freq + j * f->d;
            double z = 0.0;
            for (i = 0; i < f->d; i++)
                z += (double) nu[i] * frac(x[i]);
            v += f->amp[j] * cos(2.0 * M_PI * frac(z) + f->phase[j]);
        }
        return v;
    }
    case K_DISK:
    case K_BALL: {
        double r2 = 0.0;
        for (i = 0; i < f->d; i++) {
            double t = min_image(x[i] - f->center[i]);
            r2 += t * t;
        }
        return r2 < f->radius * f->radius ? 1.0 : 0.0;
    }
    case K_STEP: {
        double z = 0.0;
        for (i = 0; i < f->d; i++)
            z += (double) f->dir[i] * frac(x[i]);
        return frac(z) < 0.5 ? 1.0 : 0.0;
    }
    case K_LIGHTFIELD:
        return lightfield_eval(f, x);
    case K_OCCLUDER:
        return occluder_eval(f, x);
    case K_PLUGIN:
        return f->p_eval(x, f->d);
    }
    return NAN;
}

double
aniso_integrand_texture(const aniso_integrand *f, double x, double y)
{
    if (f->kind != K_LIGHTFIELD && f->kind != K_OCCLUDER)
        return NAN;
    return texture(f, x, y);
}

int
aniso_integrand_has_autocorrelation(const aniso_integrand *f)
{
    switch (f->kind) {
    case K_GAUSSIAN: case K_COSINES: case K_DISK: case K_BALL: case K_STEP:
        return 1;
    case K_PLUGIN:
        return f->p_acf != NULL;
    default:
        return 0;
    }
}

double
aniso_integrand_autocorrelation(const aniso_integrand *f, const double *t)
{
    size_t i, j;
    switch (f->kind) {
    case K_GAUSSIAN:
        return gaussian_acf(f, t);
    case K_COSINES: {
        ksum s = { 0, 0 };
        for (j = 0; j < f->nterms; j++) {
            const long *nu = f->freq + j * f->d;
            double z = 0.0;
            for (i = 0; i < f->d; i++)
                z += (double) nu[i] * min_image(t[i]);
            ksum_add(&s, 0.5 * f->amp[j] * f->amp[j] * cos(2.0 * M_PI * min_image(z)));
        }
        ksum_add(&s, f->a0 * f->a0);
        return ksum_value(&s);
    }
    case K_DISK:
    case K_BALL: {
        double r2 = 0.0, r, R = f->radius;
        for (i = 0; i < f->d; i++) {
            double u = min_image(t[i]);
            r2 += u * u;
        }
        /* R <= 1/4: only the minimum image can overlap. */
        if (r2 >= 4.0 * R * R)
            return 0.0;
        r = sqrt(r2);
        if (f->kind == K_DISK)
            return 2.0 * R * R * acos(r / (2.0 * R)) - 0.5 * r * sqrt(4.0 * R * R - r2);
        return M_PI * (4.0 * R + r) * (2.0 * R - r) * (2.0 * R - r) / 12.0;
    }
    case K_STEP: {
        double z = 0.0, s;
        for (i = 0; i < f->d; i++)
            z += (double) f->dir[i] * min_image(t[i]);
        s = frac(z);
        return 0.5 - (s < 1.0 - s ? s : 1.0 - s);
    }
    case K_PLUGIN:
        if (f->p_acf)
            return f->p_acf(t, f->d);
        return NAN;
    default:
        return NAN;
    }
}

int
aniso_integrand_has_spectrum(const aniso_integrand *f)
{
    switch (f->kind) {
    case K_GAUSSIAN: case K_COSINES: case K_DISK: case K_BALL: case K_STEP:
        return 1;
    default:
        return 0;
    }
}

int
aniso_integrand_spectrum(const aniso_integrand *f, const double *nu, double *out)
{
    size_t i, j;
    double n2 = 0.0;

    for (i = 0; i < f->d; i++) {
        if (!isfinite(nu[i]))
            return aniso_error(ANISO_EDOM, "frequency component %zu is not finite", i);
        n2 += nu[i] * nu[i];
    }
    switch (f->kind) {
    case K_GAUSSIAN: {
        double s2 = f->sigma * f->sigma;
        *out = pow(2.0 * M_PI * s2, (double) f->d) * exp(-4.0 * M_PI * M_PI * s2 * n2);
        return ANISO_SUCCESS;
    }
    case K_COSINES: {
        *out = 0.0;
        if (n2 == 0.0) {
            *out = f->a0 * f->a0;
            return ANISO_SUCCESS;
        }
        for (j = 0; j < f->nterms; j++) {
            const long *q = f->freq + j * f->d;
            int plus = 1, minus = 1;
            for (i = 0; i < f->d; i++) {
                plus &= nu[i] == (double) q[i];
                minus &= nu[i] == -(double) q[i];
            }
            if (plus || minus) {
                *out = 0.25 * f->amp[j] * f->amp[j];
                break;
            }
        }
        return ANISO_SUCCESS;
    }
    case K_DISK: {
        double R = f->radius, r = sqrt(n2);
        if (r == 0.0)
            *out = M_PI * M_PI * R * R * R * R;
        else {
            double J = gsl_sf_bessel_J1(2.0 * M_PI * R * r);
            *out = R * R * J * J / n2;
        }
        return ANISO_SUCCESS;
    }
    case K_BALL: {
        double R = f->radius, z = 2.0 * M_PI * R * sqrt(n2), v;
        if (z == 0.0)
            v = 4.0 / 3.0 * M_PI * R * R * R;
        else
            v = 4.0 * M_PI * R * R * R * gsl_sf_bessel_j1(z) / z;
        *out = v * v;
        return ANISO_SUCCESS;
    }
    case K_STEP: {
        /* Nonzero only at nu = j p. */
        size_t piv = 0;
        double jj;
        while (f->dir[piv] == 0)
            piv++;
        jj = nu[piv] / (double) f->dir[piv];
        *out = 0.0;
        if (!is_integer(jj))
            return ANISO_SUCCESS;
        for (i = 0; i < f->d; i++)
            if (nu[i] != jj * (double) f->dir[i])
                return ANISO_SUCCESS;
        if (jj == 0.0)
            *out = 0.25;
        else if (fmod(fabs(jj), 2.0) == 1.0)
            *out = 1.0 / (M_PI * M_PI * jj * jj);
        return ANISO_SUCCESS;
    }
    default:
        return aniso_error(ANISO_ENOTSUP, "the spectrum of integrand '%s' is not known in "
                           "closed form", f->name);
    }
}

/* ---- accessors ------------------------------------------------------------------ */

const char *aniso_integrand_name(const aniso_integrand *f) { return f->name; }
size_t aniso_integrand_dim(const aniso_integrand *f) { return f->d; }
aniso_integrand_class aniso_integrand_get_class(const aniso_integrand *f) { return f->cls; }
const char *aniso_integrand_description(const aniso_integrand *f) { return f->description; }
int aniso_integrand_is_periodic(const aniso_integrand *f) { return f->periodic; }
double aniso_integrand_integral(const aniso_integrand *f) { return f->ref; }
const char *aniso_integrand_integral_text(const aniso_integrand *f) { return f->ref_text; }
double aniso_integrand_integral_error(const aniso_integrand *f) { return f->ref_err; }
const char *aniso_integrand_integral_method(const aniso_integrand *f) { return f->ref_method; }

int
aniso_integrand_lightfield_shears(const aniso_integrand *f, double *plane, double *occluder)
{
    if (f->kind == K_LIGHTFIELD) {
        *plane = f->s_plane;
        *occluder = NAN;
        return ANISO_SUCCESS;
    }
    if (f->kind == K_OCCLUDER) {
        *plane = f->s_plane;
        *occluder = f->s_occ;
        return ANISO_SUCCESS;
    }
    return aniso_error(ANISO_ENOTSUP, "integrand '%s' is not a light field", f->name);
}

void
aniso_integrand_free(aniso_integrand *f)
{
    if (!f)
        return;
    if (f->handle)
        dlclose(f->handle);
    free(f->name);
    free(f->freq);
    free(f->amp);
    free(f->phase);
    free(f->grad);
    if (f->gl)
        gsl_integration_glfixed_table_free(f->gl);
    free(f);
}

/* ---- construction ---------------------------------------------------------------- */

static int
set_center(aniso_integrand *f, const aniso_integrand_params *p)
{
    size_t i;
    for (i = 0; i < f->d; i++) {
        double c = p->center ? p->center[i] : 0.5;
        if (!isfinite(c))
            return aniso_error(ANISO_EINVAL, "centre coordinate %zu is not finite", i + 1);
        f->center[i] = frac(c);
    }
    return ANISO_SUCCESS;
}

static void
center_text(const aniso_integrand *f, char *buf, size_t len)
{
    size_t i, used = 0;
    buf[0] = '\0';
    for (i = 0; i < f->d && used + 24 < len; i++)
        used += (size_t) snprintf(buf + used, len - used, "%s%.6g", i ? "," : "", f->center[i]);
}

static int
init_gaussian(aniso_integrand *f, const aniso_integrand_params *p)
{
    mpfr_t v, t;
    char c[256];
    int st;
    if (!(p->sigma > 0.0 && p->sigma <= 1.0))
        return aniso_error(ANISO_EINVAL, "gaussian: sigma must be in (0, 1], not %g", p->sigma);
    if ((st = set_center(f, p)))
        return st;
    f->sigma = p->sigma;
    f->images = gauss_images(f->sigma);
    f->images_a = gauss_images(f->sigma * M_SQRT2);
    mpfr_inits2(128, v, t, (mpfr_ptr) 0);
    mpfr_const_pi(v, MPFR_RNDN);
    mpfr_mul_ui(v, v, 2, MPFR_RNDN);
    mpfr_set_d(t, f->sigma, MPFR_RNDN);
    mpfr_sqr(t, t, MPFR_RNDN);
    mpfr_mul(v, v, t, MPFR_RNDN);           /* 2 pi sigma^2 */
    mpfr_set_ui(t, (unsigned long) f->d, MPFR_RNDN);
    mpfr_div_ui(t, t, 2, MPFR_RNDN);
    mpfr_pow(v, v, t, MPFR_RNDN);           /* ^(d/2) */
    set_ref_mpfr(f, v, "closed form (2 pi sigma^2)^(d/2)");
    mpfr_clears(v, t, (mpfr_ptr) 0);
    center_text(f, c, sizeof c);
    snprintf(f->description, sizeof f->description,
             "gaussian d=%zu sigma=%.6g centre=(%s) images |k|<=%d", f->d, f->sigma, c,
             f->images);
    return ANISO_SUCCESS;
}

static int
init_ball(aniso_integrand *f, const aniso_integrand_params *p)
{
    mpfr_t v, t;
    char c[256];
    int st;
    if (!(p->radius > 0.0 && p->radius <= 0.25))
        return aniso_error(ANISO_EINVAL, "%s: radius must be in (0, 1/4], not %g (a larger "
                           "body would overlap its periodic images' lens)", f->name, p->radius);
    if ((st = set_center(f, p)))
        return st;
    f->radius = p->radius;
    mpfr_inits2(128, v, t, (mpfr_ptr) 0);
    mpfr_const_pi(v, MPFR_RNDN);
    mpfr_set_d(t, f->radius, MPFR_RNDN);
    mpfr_pow_ui(t, t, (unsigned long) f->d, MPFR_RNDN);
    mpfr_mul(v, v, t, MPFR_RNDN);
    if (f->d == 3) {
        mpfr_mul_ui(v, v, 4, MPFR_RNDN);
        mpfr_div_ui(v, v, 3, MPFR_RNDN);
    }
    set_ref_mpfr(f, v, f->d == 2 ? "closed form pi R^2" : "closed form 4/3 pi R^3");
    mpfr_clears(v, t, (mpfr_ptr) 0);
    center_text(f, c, sizeof c);
    snprintf(f->description, sizeof f->description, "%s d=%zu R=%.6g centre=(%s)", f->name,
             f->d, f->radius, c);
    return ANISO_SUCCESS;
}

static int
init_step(aniso_integrand *f, const aniso_integrand_params *p)
{
    mpfr_t v;
    size_t i, used;
    int nonzero = 0;
    for (i = 0; i < f->d; i++) {
        long q = p->direction ? p->direction[i] : (i == 0 ? 1 : 0);
        if (q > 1000000 || q < -1000000)
            return aniso_error(ANISO_EINVAL, "step: direction component %ld is too large", q);
        f->dir[i] = q;
        nonzero |= q != 0;
    }
    if (!nonzero)
        return aniso_error(ANISO_EINVAL, "step: the direction must not be zero");
    mpfr_init2(v, 128);
    mpfr_set_d(v, 0.5, MPFR_RNDN);
    set_ref_mpfr(f, v, "closed form 1/2");
    mpfr_clear(v);
    used = (size_t) snprintf(f->description, sizeof f->description, "step 1[frac(p.x)<1/2] p=(");
    for (i = 0; i < f->d && used + 24 < sizeof f->description; i++)
        used += (size_t) snprintf(f->description + used, sizeof f->description - used, "%s%ld",
                                  i ? "," : "", f->dir[i]);
    snprintf(f->description + used, sizeof f->description - used, ")");
    return ANISO_SUCCESS;
}

static int
init_cosines(aniso_integrand *f, const aniso_integrand_params *p)
{
    size_t j, k, i, d = f->d;
    mpfr_t v;
    if (p->cos_terms > MAX_COS_TERMS)
        return aniso_error(ANISO_EINVAL, "cosines: at most %d terms", MAX_COS_TERMS);
    if (p->cos_terms && (!p->cos_freq || !p->cos_amp))
        return aniso_error(ANISO_EINVAL, "cosines: cos_terms given without frequencies and "
                           "amplitudes");
    f->nterms = p->cos_terms ? p->cos_terms : 6;
    f->freq = calloc(f->nterms * d, sizeof *f->freq);
    f->amp = calloc(f->nterms, sizeof *f->amp);
    f->phase = calloc(f->nterms, sizeof *f->phase);
    if (!f->freq || !f->amp || !f->phase)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if (p->cos_terms) {
        memcpy(f->freq, p->cos_freq, f->nterms * d * sizeof *f->freq);
        for (j = 0; j < f->nterms; j++) {
            f->amp[j] = p->cos_amp[j];
            f->phase[j] = p->cos_phase ? p->cos_phase[j] : 0.0;
        }
        f->a0 = isnan(p->cos_const) ? 0.0 : p->cos_const;
    } else {
        for (j = 1; j <= 6; j++) {
            long *nu = f->freq + (j - 1) * d;
            if (d == 1)
                nu[0] = (long) j;
            else {
                nu[(j - 1) % d] += (long) j;
                nu[j % d] += 1;
            }
            f->amp[j - 1] = 1.0 / (double) j;
            f->phase[j - 1] = (double) j;
        }
        f->a0 = isnan(p->cos_const) ? 1.0 : p->cos_const;
    }
    for (j = 0; j < f->nterms; j++) {
        int zero = 1;
        if (!isfinite(f->amp[j]) || !isfinite(f->phase[j]))
            return aniso_error(ANISO_EINVAL, "cosines: term %zu has a non-finite amplitude or "
                               "phase", j + 1);
        for (i = 0; i < d; i++) {
            zero &= f->freq[j * d + i] == 0;
            if (labs(f->freq[j * d + i]) > 1000000)
                return aniso_error(ANISO_EINVAL, "cosines: term %zu frequency too large", j + 1);
        }
        if (zero)
            return aniso_error(ANISO_EINVAL, "cosines: term %zu has frequency 0 (use the "
                               "constant a_0)", j + 1);
        for (k = 0; k < j; k++) {
            int same = 1, opp = 1;
            for (i = 0; i < d; i++) {
                same &= f->freq[j * d + i] == f->freq[k * d + i];
                opp &= f->freq[j * d + i] == -f->freq[k * d + i];
            }
            if (same || opp)
                return aniso_error(ANISO_EINVAL, "cosines: terms %zu and %zu have equal or "
                                   "opposite frequencies (merge them)", k + 1, j + 1);
        }
    }
    if (!isfinite(f->a0))
        return aniso_error(ANISO_EINVAL, "cosines: the constant is not finite");
    mpfr_init2(v, 128);
    mpfr_set_d(v, f->a0, MPFR_RNDN);
    set_ref_mpfr(f, v, "closed form a_0");
    mpfr_clear(v);
    snprintf(f->description, sizeof f->description, "cosines d=%zu terms=%zu a0=%.6g%s", d,
             f->nterms, f->a0, p->cos_terms ? "" : " (default set nu_j = j e_(j-1) + e_j, "
             "a_j = 1/j, phi_j = j)");
    return ANISO_SUCCESS;
}

static int
init_texture(aniso_integrand *f, const aniso_integrand_params *p)
{
    size_t P = p->texture_cells ? p->texture_cells : 4, i;
    if (P > 64)
        return aniso_error(ANISO_EINVAL, "texture cells must be 1..64, not %zu", P);
    f->cells = P;
    f->grad = malloc(2 * P * P * sizeof *f->grad);
    f->gl = gsl_integration_glfixed_table_alloc(GL_NODES);
    if (!f->grad || !f->gl)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < P * P; i++) {
        uint64_t h = aniso_rng_derive(p->texture_seed, i, 0x5065726c696eULL);
        double th = 2.0 * M_PI * (double) (h >> 11) * 0x1.0p-53;
        f->grad[2 * i] = cos(th);
        f->grad[2 * i + 1] = sin(th);
    }
    return ANISO_SUCCESS;
}

static int
init_lightfield(aniso_integrand *f, const aniso_integrand_params *p)
{
    int st;
    f->s_plane = isnan(p->shear) ? 2.0 : p->shear;
    if (!isfinite(f->s_plane) || fabs(f->s_plane) > 1000.0)
        return aniso_error(ANISO_EINVAL, "lightfield: shear must be finite, |s| <= 1000");
    if ((st = init_texture(f, p)))
        return st;
    f->periodic = is_integer(f->s_plane);
    /* The rule is exact; the bound covers rounding in 1024 terms <= 1. */
    set_ref_double(f, texture_integral(f), 1e-13,
                   "Gauss-Legendre 8x8 per texture cell (exact for the piecewise "
                   "polynomial texture; int T for every shear)");
    snprintf(f->description, sizeof f->description,
             "lightfield L=T(x-s u,y-s v) s=%.6g; T=(1/2+perlin/2)^2 period 1, %zu cells, "
             "texture seed %llu%s", f->s_plane, f->cells, (unsigned long long) p->texture_seed,
             f->periodic ? "" : "; non-integer s: not periodic in (u,v)");
    return ANISO_SUCCESS;
}

static int
init_occluder(aniso_integrand *f, const aniso_integrand_params *p)
{
    double ref = NAN;
    int st;
    f->s_occ = isnan(p->shear_occluder) ? 3.0 : p->shear_occluder;
    f->s_plane = isnan(p->shear_plane) ? 1.0 : p->shear_plane;
    f->occ_width = isnan(p->occluder_width) ? 0.5 : p->occluder_width;
    f->occ_value = isnan(p->occluder_value) ? 0.1 : p->occluder_value;
    if (!isfinite(f->s_occ) || !isfinite(f->s_plane) || fabs(f->s_occ) > 100.0
        || fabs(f->s_plane) > 100.0)
        return aniso_error(ANISO_EINVAL, "lightfield-occluder: shears must be finite, |s| <= 100");
    if (!(f->occ_width > 0.0 && f->occ_width < 1.0))
        return aniso_error(ANISO_EINVAL, "lightfield-occluder: occluder width must be in (0, 1)");
    if (!isfinite(f->occ_value))
        return aniso_error(ANISO_EINVAL, "lightfield-occluder: occluder value must be finite");
    if ((st = init_texture(f, p)))
        return st;
    f->periodic = is_integer(f->s_occ) && is_integer(f->s_plane);
    if ((st = occluder_reference(f, &ref)))
        return st;
    set_ref_double(f, ref, 1e-13,
                   "c_o w + nested Gauss-Legendre over (u, a, y) split at every break point "
                   "(exact for the piecewise polynomial texture)");
    snprintf(f->description, sizeof f->description,
             "lightfield-occluder: c_o=%.6g where frac(x-s1 u)<w, else T(x-s2 u,y-s2 v); "
             "s1=%.6g s2=%.6g w=%.6g; T=(1/2+perlin/2)^2, %zu cells, texture seed %llu%s",
             f->occ_value, f->s_occ, f->s_plane, f->occ_width, f->cells,
             (unsigned long long) p->texture_seed,
             f->periodic ? "" : "; non-integer shear: not periodic in (u,v)");
    return ANISO_SUCCESS;
}

static int
init_plugin(aniso_integrand *f, const aniso_integrand_params *p, const char *path)
{
    const double *ref;
    const size_t *dim;
    void *sym;
    const char *e;

    if (!*path)
        return aniso_error(ANISO_EINVAL, "plugin: needs a path, as plugin:./libmyf.so");
    f->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!f->handle) {
        e = dlerror();
        return aniso_error(ANISO_EIO, "cannot load integrand plugin '%s': %s", path,
                           e ? e : "unknown error");
    }
    sym = dlsym(f->handle, "aniso_integrand_eval");
    if (!sym)
        return aniso_error(ANISO_EFORMAT, "integrand plugin '%s' does not export "
                           "double aniso_integrand_eval(const double *x, size_t d)", path);
    /* POSIX guarantees the object-to-function pointer conversion for dlsym. */
    memcpy(&f->p_eval, &sym, sizeof sym);
    ref = dlsym(f->handle, "aniso_integrand_reference");
    if (!ref)
        return aniso_error(ANISO_EFORMAT, "integrand plugin '%s' does not export "
                           "const double aniso_integrand_reference (its integral)", path);
    if (!isfinite(*ref))
        return aniso_error(ANISO_EFORMAT, "integrand plugin '%s': reference is not finite",
                           path);
    dim = dlsym(f->handle, "aniso_integrand_dim");
    if (dim)
        f->d = *dim;
    else if (p->dim)
        f->d = p->dim;
    else
        f->d = 2;
    if (p->dim && f->d != p->dim)
        return aniso_error(ANISO_ENOTSUP, "integrand plugin '%s' is %zu-dimensional, not "
                           "%zu-D", path, f->d, p->dim);
    if (f->d < 1 || f->d > ANISO_MAX_DIM)
        return aniso_error(ANISO_ENOTSUP, "integrand plugin '%s': dimension %zu out of range",
                           path, f->d);
    sym = dlsym(f->handle, "aniso_integrand_autocorrelation");
    if (sym)
        memcpy(&f->p_acf, &sym, sizeof sym);
    f->periodic = 1;
    set_ref_double(f, *ref, 0.5 * fabs(*ref) * DBL_EPSILON, "given by the plugin");
    snprintf(f->description, sizeof f->description, "plugin %s d=%zu%s", path, f->d,
             f->p_acf ? " (with autocorrelation)" : "");
    return ANISO_SUCCESS;
}

int
aniso_integrand_alloc(const char *spec, const aniso_integrand_params *params,
                      aniso_integrand **out)
{
    aniso_integrand_params defaults;
    const aniso_integrand_params *p = params;
    const aniso_integrand_info *info = NULL;
    aniso_integrand *f;
    size_t i;
    int st;

    if (!spec)
        return aniso_error(ANISO_EINVAL, "no integrand given");
    if (!p) {
        aniso_integrand_params_default(&defaults);
        p = &defaults;
    }
    f = calloc(1, sizeof *f);
    if (!f)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    f->name = strdup(spec);
    if (!f->name) {
        free(f);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    f->periodic = 1;

    if (strncmp(spec, "plugin:", 7) == 0) {
        f->kind = K_PLUGIN;
        f->cls = ANISO_INTEGRAND_UNKNOWN;
        st = init_plugin(f, p, spec + 7);
        goto done;
    }
    for (i = 0; i < N_REGISTRY; i++)
        if (strcmp(registry[i].name, spec) == 0)
            info = &registry[i];
    if (!info) {
        char list[512] = "";
        for (i = 0; i < N_REGISTRY; i++) {
            if (i)
                strncat(list, ", ", sizeof list - strlen(list) - 1);
            strncat(list, registry[i].name, sizeof list - strlen(list) - 1);
        }
        aniso_integrand_free(f);
        return aniso_error(ANISO_EINVAL, "unknown integrand '%s' (known: %s; or plugin:PATH)",
                           spec, list);
    }
    f->kind = (enum kind) (info - registry);
    f->cls = info->cls;
    f->d = p->dim ? p->dim : info->dim_default;
    if (f->kind == K_STEP && p->direction_len) {
        if (p->dim && p->dim != p->direction_len) {
            aniso_integrand_free(f);
            return aniso_error(ANISO_EINVAL, "step: the direction has %zu components but the "
                               "dimension is %zu", p->direction_len, p->dim);
        }
        f->d = p->direction_len;
    }
    if (f->d < info->dim_min || (info->dim_max && f->d > info->dim_max)
        || f->d > ANISO_MAX_DIM) {
        aniso_integrand_free(f);
        if (info->dim_min == info->dim_max)
            return aniso_error(ANISO_ENOTSUP, "integrand '%s' is %zu-dimensional, not %zu-D",
                               spec, info->dim_min, p->dim);
        return aniso_error(ANISO_ENOTSUP, "integrand '%s' supports %zu to %d dimensions, not "
                           "%zu", spec, info->dim_min,
                           info->dim_max ? (int) info->dim_max : ANISO_MAX_DIM, f->d);
    }
    switch (f->kind) {
    case K_GAUSSIAN: st = init_gaussian(f, p); break;
    case K_COSINES: st = init_cosines(f, p); break;
    case K_DISK: case K_BALL: st = init_ball(f, p); break;
    case K_STEP: st = init_step(f, p); break;
    case K_LIGHTFIELD: st = init_lightfield(f, p); break;
    case K_OCCLUDER: st = init_occluder(f, p); break;
    default: st = aniso_error(ANISO_EINVAL, "internal: bad integrand kind");
    }
done:
    if (st) {
        aniso_integrand_free(f);
        return st;
    }
    *out = f;
    return ANISO_SUCCESS;
}
