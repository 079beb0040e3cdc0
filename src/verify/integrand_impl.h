/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* verify/integrand_impl.h: what a built-in integrand type needs (internal).
 *
 * An instance is its type, its dimension and the common results every
 * type's init fills in (reference integral, description, periodicity);
 * everything particular to a type lives in its private data (`data`,
 * freed by the type's free_data).  Each family is defined in its own file
 * (integrand_smooth.c, integrand_indicator.c, integrand_lightfield.c,
 * integrand_plugin.c) and listed in the table in integrand.c.
 */
#ifndef ANISO_VERIFY_INTEGRAND_IMPL_H
#define ANISO_VERIFY_INTEGRAND_IMPL_H

#include <math.h>
#include <stddef.h>

#include <mpfr.h>

#include "../core/numeric.h"
#include "../core/pointset.h"
#include "integrand.h"

struct aniso_integrand {
    const aniso_integrand_type *type;
    char *name;              /* the spec it was made from */
    size_t d;
    aniso_integrand_class cls;
    int periodic;            /* 1 unless init says otherwise */
    int has_acf;             /* the type's autocorrelation applies (a plugin may lack one) */
    void *data;              /* the type's private data */
    char description[512];

    double ref, ref_err;
    char ref_text[64];
    char ref_method[128];
};

/* Not part of libaniso's interface (the table is: aniso_integrand_types). */
#pragma GCC visibility push(hidden)

/* The built-in types, in the order of the table in integrand.c. */
extern const aniso_integrand_type aniso_integrand_gaussian;
extern const aniso_integrand_type aniso_integrand_cosines;
extern const aniso_integrand_type aniso_integrand_disk;
extern const aniso_integrand_type aniso_integrand_ball;
extern const aniso_integrand_type aniso_integrand_step;
extern const aniso_integrand_type aniso_integrand_lightfield;
extern const aniso_integrand_type aniso_integrand_occluder;
extern const aniso_integrand_type aniso_integrand_plugin;

/* ---- small helpers (inline: they are on every evaluation's path) ---- */

/* x mod 1 in [0, 1). */
static inline double
aniso_igd_frac(double x)
{
    double f = x - floor(x);
    return f < 1.0 ? f : 0.0;
}

/* Minimum-image representative of t in [-1/2, 1/2). */
static inline double
aniso_igd_min_image(double t)
{
    return t - floor(t + 0.5);
}

static inline int
aniso_igd_is_integer(double x)
{
    return isfinite(x) && x == floor(x);
}

/* Neumaier's compensated sum (core/numeric.h), under a short local name. */
typedef aniso_numeric_sum aniso_igd_sum;

/* ---- shared by the types (integrand.c) ---- */

/* The reference from an MPFR value: the correctly rounded double, 30
 * significant digits of text, the method. */
void aniso_igd_set_ref_mpfr(aniso_integrand *f, mpfr_t v, const char *method);

/* The reference from a double with an absolute error bound. */
void aniso_igd_set_ref_double(aniso_integrand *f, double v, double err, const char *method);

/* center[0..d-1] = p->center reduced mod 1 (NULL: 0.5 each); ANISO_EINVAL
 * for a non-finite coordinate. */
int aniso_igd_set_center(double *center, size_t d, const aniso_integrand_params *p);

/* "c_0,c_1,..." in buf (as much as fits). */
void aniso_igd_center_text(const double *center, size_t d, char *buf, size_t len);

/* |nu|^2, summed in coordinate order. */
double aniso_igd_norm2(const double *nu, size_t d);

#pragma GCC visibility pop

#endif
