/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* verify/integrand_lightfield.c: the 4-D light fields of a Perlin-textured
 * plane seen through a thin lens, alone and behind a stripe occluder, with
 * their references by exact piecewise Gauss-Legendre rules (formulas in
 * integrand.h).  No closed-form spectrum or autocorrelation. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>

#include "../core/error.h"
#include "../core/rng.h"
#include "integrand_impl.h"

/* Gauss-Legendre nodes per cell: exact for degree <= 15, the texture is
 * degree <= 12 in each variable (13 after one integration). */
#define GL_NODES 8

typedef struct {
    double s_plane, s_occ, occ_width, occ_value; /* s_occ NaN for lightfield */
    size_t cells;
    double *grad;                                /* cells x cells x 2 */
    gsl_integration_glfixed_table *gl;
} lightfield_data;

/* ---- Perlin texture ------------------------------------------------------ */

static double
fade(double t)
{
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

static double
perlin(const lightfield_data *L, double x, double y)
{
    size_t P = L->cells, i0, j0, i1, j1;
    double X = aniso_igd_frac(x) * (double) P, Y = aniso_igd_frac(y) * (double) P, fx, fy, u, v;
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
    g00 = L->grad + 2 * (i0 * P + j0);
    g10 = L->grad + 2 * (i1 * P + j0);
    g01 = L->grad + 2 * (i0 * P + j1);
    g11 = L->grad + 2 * (i1 * P + j1);
    d00 = g00[0] * fx + g00[1] * fy;
    d10 = g10[0] * (fx - 1.0) + g10[1] * fy;
    d01 = g01[0] * fx + g01[1] * (fy - 1.0);
    d11 = g11[0] * (fx - 1.0) + g11[1] * (fy - 1.0);
    u = fade(fx);
    v = fade(fy);
    return (1.0 - v) * ((1.0 - u) * d00 + u * d10) + v * ((1.0 - u) * d01 + u * d11);
}

static double
texture(const lightfield_data *L, double x, double y)
{
    double a = 0.5 + 0.5 * perlin(L, x, y);
    return a * a;
}

/* tau(x) = int_0^1 T(x, y) dy, exact: T is a polynomial in y on each cell. */
static double
texture_marginal(const lightfield_data *L, double x)
{
    const gsl_integration_glfixed_table *t = L->gl;
    double h = 1.0 / (double) L->cells;
    aniso_igd_sum s = { 0, 0 };
    size_t j, b;
    for (j = 0; j < L->cells; j++)
        for (b = 0; b < GL_NODES; b++) {
            double y, w;
            gsl_integration_glfixed_point((double) j * h, (double) (j + 1) * h, b, &y, &w, t);
            aniso_numeric_sum_add(&s, w * texture(L, x, y));
        }
    return aniso_numeric_sum_value(&s);
}

static double
texture_integral(const lightfield_data *L)
{
    const gsl_integration_glfixed_table *t = L->gl;
    double h = 1.0 / (double) L->cells;
    aniso_igd_sum s = { 0, 0 };
    size_t i, a;
    for (i = 0; i < L->cells; i++)
        for (a = 0; a < GL_NODES; a++) {
            double x, w;
            gsl_integration_glfixed_point((double) i * h, (double) (i + 1) * h, a, &x, &w, t);
            aniso_numeric_sum_add(&s, w * texture_marginal(L, x));
        }
    return aniso_numeric_sum_value(&s);
}

/* ---- the occluder's reference ------------------------------------------------ */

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
occluder_inner(const lightfield_data *L, double D, double u)
{
    const gsl_integration_glfixed_table *t = L->gl;
    double h = 1.0 / (double) L->cells, bp[200];
    size_t nb = breaks(L->occ_width, 1.0, D * u, h, bp, 200), i, a;
    aniso_igd_sum s = { 0, 0 };
    for (i = 0; i + 1 < nb; i++)
        for (a = 0; a < GL_NODES; a++) {
            double x, w;
            gsl_integration_glfixed_point(bp[i], bp[i + 1], a, &x, &w, t);
            aniso_numeric_sum_add(&s, w * texture_marginal(L, x - D * u));
        }
    return aniso_numeric_sum_value(&s);
}

/* The u in (0, 1) where w - D u or 1 - D u lies on a cell edge k h, after
 * bp[0 .. *nb - 1], at most max in all. */
static void
occluder_breaks(const lightfield_data *L, double D, double *bp, size_t *nb, size_t max)
{
    double h = 1.0 / (double) L->cells, ends[2] = { L->occ_width, 1.0 };
    int e;
    for (e = 0; e < 2; e++) {
        /* u = (end - k h) / D in (0, 1) */
        double lo = D > 0 ? ends[e] - D : ends[e], hi = D > 0 ? ends[e] : ends[e] - D;
        long k, k0 = (long) ceil(lo / h), k1 = (long) floor(hi / h);
        for (k = k0; k <= k1 && *nb < max; k++) {
            double u = (ends[e] - (double) k * h) / D;
            if (u > 0.0 && u < 1.0)
                bp[(*nb)++] = u;
        }
    }
}

static int
occluder_reference(const lightfield_data *L, double *out)
{
    const gsl_integration_glfixed_table *t = L->gl;
    double D = L->s_plane - L->s_occ, h = 1.0 / (double) L->cells, *bp;
    size_t max, nb = 0, i, a;
    aniso_igd_sum s = { 0, 0 };

    if (D == 0.0) {
        *out = L->occ_value * L->occ_width + occluder_inner(L, 0.0, 0.0);
        return ANISO_SUCCESS;
    }
    /* G is a polynomial in u between its break points. */
    max = 2 * ((size_t) ceil(fabs(D) / h) + 4) + 4;
    bp = malloc(max * sizeof *bp);
    if (!bp)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    bp[nb++] = 0.0;
    bp[nb++] = 1.0;
    occluder_breaks(L, D, bp, &nb, max);
    qsort(bp, nb, sizeof *bp, cmp_double);
    for (i = 0; i + 1 < nb; i++) {
        if (!(bp[i + 1] > bp[i]))
            continue;
        for (a = 0; a < GL_NODES; a++) {
            double u, w;
            gsl_integration_glfixed_point(bp[i], bp[i + 1], a, &u, &w, t);
            aniso_numeric_sum_add(&s, w * occluder_inner(L, D, u));
        }
    }
    free(bp);
    *out = L->occ_value * L->occ_width + aniso_numeric_sum_value(&s);
    return ANISO_SUCCESS;
}

/* ---- the two light fields ---------------------------------------------------------- */

static double
lightfield_value(const aniso_integrand *f, const double *x)
{
    const lightfield_data *L = f->data;
    return texture(L, x[0] - L->s_plane * x[2], x[1] - L->s_plane * x[3]);
}

static double
occluder_value(const aniso_integrand *f, const double *x)
{
    const lightfield_data *L = f->data;
    if (aniso_igd_frac(x[0] - L->s_occ * x[2]) < L->occ_width)
        return L->occ_value;
    return texture(L, x[0] - L->s_plane * x[2], x[1] - L->s_plane * x[3]);
}

static void
lightfield_free(void *data)
{
    lightfield_data *L = data;
    free(L->grad);
    if (L->gl)
        gsl_integration_glfixed_table_free(L->gl);
    free(L);
}

/* The private data with the texture's gradient table; the shears are the
 * caller's. */
static int
texture_init(aniso_integrand *f, const aniso_integrand_params *p, lightfield_data **out)
{
    size_t P = p->texture_cells ? p->texture_cells : 4, i;
    lightfield_data *L;
    if (!(f->data = L = calloc(1, sizeof *L)))
        return aniso_error(ANISO_ENOMEM, "out of memory");
    *out = L;
    if (P > 64)
        return aniso_error(ANISO_EINVAL, "texture cells must be 1..64, not %zu", P);
    L->cells = P;
    L->grad = malloc(2 * P * P * sizeof *L->grad);
    L->gl = gsl_integration_glfixed_table_alloc(GL_NODES);
    if (!L->grad || !L->gl)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < P * P; i++) {
        uint64_t h = aniso_rng_derive(p->texture_seed, i, 0x5065726c696eULL);
        double th = 2.0 * M_PI * (double) (h >> 11) * 0x1.0p-53;
        L->grad[2 * i] = cos(th);
        L->grad[2 * i + 1] = sin(th);
    }
    return ANISO_SUCCESS;
}

static int
lightfield_init(aniso_integrand *f, const char *arg, const aniso_integrand_params *p)
{
    double s = isnan(p->shear) ? 2.0 : p->shear;
    lightfield_data *L;
    int st;
    (void) arg;
    if (!isfinite(s) || fabs(s) > 1000.0)
        return aniso_error(ANISO_EINVAL, "lightfield: shear must be finite, |s| <= 1000");
    if ((st = texture_init(f, p, &L)))
        return st;
    L->s_plane = s;
    L->s_occ = NAN;
    f->periodic = aniso_igd_is_integer(L->s_plane);
    /* The rule is exact; the bound covers rounding in 1024 terms <= 1. */
    aniso_igd_set_ref_double(f, texture_integral(L), 1e-13,
                             "Gauss-Legendre 8x8 per texture cell (exact for the piecewise "
                             "polynomial texture; int T for every shear)");
    snprintf(f->description, sizeof f->description,
             "lightfield L=T(x-s u,y-s v) s=%.6g; T=(1/2+perlin/2)^2 period 1, %zu cells, "
             "texture seed %llu%s", L->s_plane, L->cells, (unsigned long long) p->texture_seed,
             f->periodic ? "" : "; non-integer s: not periodic in (u,v)");
    return ANISO_SUCCESS;
}

static int
occluder_init(aniso_integrand *f, const char *arg, const aniso_integrand_params *p)
{
    double s1 = isnan(p->shear_occluder) ? 3.0 : p->shear_occluder;
    double s2 = isnan(p->shear_plane) ? 1.0 : p->shear_plane;
    double w = isnan(p->occluder_width) ? 0.5 : p->occluder_width;
    double c = isnan(p->occluder_value) ? 0.1 : p->occluder_value, ref = NAN;
    lightfield_data *L;
    int st;
    (void) arg;
    if (!isfinite(s1) || !isfinite(s2) || fabs(s1) > 100.0 || fabs(s2) > 100.0)
        return aniso_error(ANISO_EINVAL, "lightfield-occluder: shears must be finite, |s| <= 100");
    if (!(w > 0.0 && w < 1.0))
        return aniso_error(ANISO_EINVAL, "lightfield-occluder: occluder width must be in (0, 1)");
    if (!isfinite(c))
        return aniso_error(ANISO_EINVAL, "lightfield-occluder: occluder value must be finite");
    if ((st = texture_init(f, p, &L)))
        return st;
    L->s_occ = s1;
    L->s_plane = s2;
    L->occ_width = w;
    L->occ_value = c;
    f->periodic = aniso_igd_is_integer(s1) && aniso_igd_is_integer(s2);
    if ((st = occluder_reference(L, &ref)))
        return st;
    aniso_igd_set_ref_double(f, ref, 1e-13,
                             "c_o w + nested Gauss-Legendre over (u, a, y) split at every "
                             "break point (exact for the piecewise polynomial texture)");
    snprintf(f->description, sizeof f->description,
             "lightfield-occluder: c_o=%.6g where frac(x-s1 u)<w, else T(x-s2 u,y-s2 v); "
             "s1=%.6g s2=%.6g w=%.6g; T=(1/2+perlin/2)^2, %zu cells, texture seed %llu%s",
             c, s1, s2, w, L->cells, (unsigned long long) p->texture_seed,
             f->periodic ? "" : "; non-integer shear: not periodic in (u,v)");
    return ANISO_SUCCESS;
}

const aniso_integrand_type aniso_integrand_lightfield = {
    "lightfield", NULL,
    "4-D light field T(x - s u, y - s v) of a Perlin-textured plane",
    ANISO_INTEGRAND_BEST, 4, 4, 4,
    NULL, lightfield_init, lightfield_value, NULL, NULL, lightfield_free
};

const aniso_integrand_type aniso_integrand_occluder = {
    "lightfield-occluder", NULL,
    "4-D light field: stripe occluder at shear s1 before a textured plane at shear s2",
    ANISO_INTEGRAND_LINE, 4, 4, 4,
    NULL, occluder_init, occluder_value, NULL, NULL, lightfield_free
};

/* ---- the light fields' own accessors ------------------------------------------------ */

static int
is_lightfield(const aniso_integrand *f)
{
    return f->type == &aniso_integrand_lightfield || f->type == &aniso_integrand_occluder;
}

int
aniso_integrand_lightfield_shears(const aniso_integrand *f, double *plane, double *occluder)
{
    const lightfield_data *L = f->data;
    if (!is_lightfield(f))
        return aniso_error(ANISO_ENOTSUP, "integrand '%s' is not a light field", f->name);
    *plane = L->s_plane;
    *occluder = L->s_occ;
    return ANISO_SUCCESS;
}

double
aniso_integrand_texture(const aniso_integrand *f, double x, double y)
{
    if (!is_lightfield(f))
        return NAN;
    return texture(f->data, x, y);
}
