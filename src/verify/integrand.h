/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* integrand.h: 1-periodic test integrands on the unit torus, with their
 * exact integrals, torus autocorrelations and Fourier spectra.
 *
 * Every built-in integrand is 1-periodic in every coordinate (a Gaussian is
 * periodised, a step lies along an integer lattice direction, a texture
 * tiles), so that a Cranley-Patterson rotation keeps the spectrum the theory
 * assumes (doc/theory.md sections 2-3).  The one exception is the light field
 * with a non-integer shear, which is periodic in (x, y) but not in the lens
 * coordinates (u, v); aniso_integrand_is_periodic() says so.
 *
 * Built-in integrands (CLI names):
 *
 *   gaussian   f(x) = sum_{k in Z^d} exp(-|x - c + k|^2 / (2 sigma^2)), any d
 *              (default 2, sigma 0.1, c = (0.5, ..)).  I = (2 pi sigma^2)^(d/2);
 *              A(t) = (pi sigma^2)^(d/2) sum_k exp(-|t + k|^2 / (4 sigma^2));
 *              |f^(nu)|^2 = (2 pi sigma^2)^d exp(-4 pi^2 sigma^2 |nu|^2).
 *   cosines    f(x) = a_0 + sum_j a_j cos(2 pi nu_j . x + phi_j) with distinct
 *              integer nu_j (none zero, no two equal or opposite).  Default
 *              (any d): a_0 = 1, six terms nu_j = j e_{(j-1) mod d} + e_{j mod d}
 *              (d = 1: nu_j = j), a_j = 1/j, phi_j = j.  A(t) = a_0^2 +
 *              sum_j a_j^2/2 cos(2 pi nu_j . t); |f^(+-nu_j)|^2 = a_j^2 / 4.
 *   disk       1[|x - c|_torus < R], d = 2, 0 < R <= 1/4 (default 1/4,
 *              c = (0.5, 0.5)).  I = pi R^2; A(t) = lens area
 *              2 R^2 acos(r/2R) - (r/2) sqrt(4R^2 - r^2) at the minimum-image
 *              distance r; |f^(nu)|^2 = R^2 J_1(2 pi R |nu|)^2 / |nu|^2.
 *   ball       1[|x - c|_torus < R], d = 3, 0 < R <= 1/4.  I = 4/3 pi R^3;
 *              A(t) = pi (4R + r)(2R - r)^2 / 12; |f^(nu)|^2 from
 *              f^ = 4 pi R^3 j_1(2 pi R |nu|) / (2 pi R |nu|).
 *   step       1[frac(p . x) < 1/2] for an integer direction p (default (1,0);
 *              d = the length of p).  I = 1/2; A(t) = 1/2 - min(s, 1 - s),
 *              s = frac(p . t); spectrum on the lattice line j p only:
 *              |f^(j p)|^2 = 1 / (pi j)^2 for odd j, 0 for even j != 0.
 *   lightfield L(x, y, u, v) = T(x - s u, y - s v), d = 4, default s = 2: a
 *              plane at the depth whose circle of confusion is s pixels,
 *              seen through a thin lens.  T(x, y) = (1/2 + n(x, y)/2)^2 with
 *              n a periodic Perlin gradient noise (unit gradients on a
 *              P x P lattice of period 1, default P = 4 cells, quintic fade
 *              6t^5 - 15t^4 + 10t^3).  T is a polynomial of degree <= 12 in
 *              each variable on every cell, so an 8-node Gauss-Legendre rule
 *              per cell integrates it exactly: I = int T (for every real s,
 *              since x -> x - s u is a rotation for each u), to rounding
 *              (about 1e-16).  The lens shear by +s
 *              (aniso_transform_shear_lens) inverts L exactly:
 *              L(frac(x + s u), frac(y + s v), u, v) = T(x, y).
 *              No closed-form A or spectrum.
 *   lightfield-occluder  two depths: L = c_o where frac(x - s1 u) < w (a
 *              periodic stripe occluder at shear s1, in front), else
 *              T(x - s2 u, y - s2 v) (the textured plane at shear s2).
 *              Defaults s1 = 3, s2 = 1, w = 0.5, c_o = 0.1.  Integrating y
 *              first and substituting a = x - s1 u,
 *              I = c_o w + int_0^1 du int_w^1 tau(a - (s2 - s1) u) da with
 *              tau(x) = int_0^1 T(x, y) dy, a piecewise polynomial: a nested
 *              Gauss-Legendre rule split at every break point is exact (for
 *              integer s2 - s1 != 0 this is c_o w + (1 - w) int T).
 *              No closed-form A or spectrum.
 *   plugin:PATH a user's integrand in a shared object loaded with dlopen.
 *              It must export
 *                  double aniso_integrand_eval(const double *x, size_t d);
 *                  const double aniso_integrand_reference;  (int f over [0,1)^d)
 *              and may export
 *                  const size_t aniso_integrand_dim;  (else params dim, else 2)
 *                  double aniso_integrand_autocorrelation(const double *t, size_t d);
 *              (A(t) = int f(x) f(x + t) dx, which enables the predicted
 *              variance).  eval must be thread-safe and 1-periodic.
 *
 * Evaluation is thread-safe: an integrand is read-only once allocated.
 */
#ifndef ANISO_INTEGRAND_H
#define ANISO_INTEGRAND_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The integrand classes of doc/theory.md section 3. */
typedef enum {
    ANISO_INTEGRAND_BEST = 0,  /* smooth: spectrum decays fast (gaussian, cosines, lightfield) */
    ANISO_INTEGRAND_WORST = 1, /* indicator of a smooth convex body (disk, ball) */
    ANISO_INTEGRAND_LINE = 2,  /* discontinuous along hyperplanes: energy on lattice lines
                                * (step, lightfield-occluder) */
    ANISO_INTEGRAND_UNKNOWN = 3 /* a user's plugin */
} aniso_integrand_class;

/* "best", "worst", "line" or "unknown". */
/* A static string; do not free. */
const char *aniso_integrand_class_name(aniso_integrand_class c);

/* Parameters.  Call aniso_integrand_params_default() first, then set what
 * you need; a zero or NaN field keeps the integrand's default where noted.
 * Arrays are copied by aniso_integrand_alloc(). */
typedef struct {
    size_t dim;              /* 0: the integrand's default dimension */
    double sigma;            /* gaussian: width of each image (default 0.1), 0 < sigma <= 1 */
    double radius;           /* disk, ball: 0 < R <= 1/4 (default 1/4) */
    const double *center;    /* gaussian, disk, ball: dim coordinates (NULL: 0.5 each) */
    const long *direction;   /* step: integer direction (NULL: (1, 0)) */
    size_t direction_len;    /* its length = the dimension */
    double shear;            /* lightfield: s (NaN: 2) */
    double shear_occluder;   /* lightfield-occluder: s1 (NaN: 3) */
    double shear_plane;      /* lightfield-occluder: s2 (NaN: 1) */
    double occluder_width;   /* lightfield-occluder: w in (0, 1) (NaN: 0.5) */
    double occluder_value;   /* lightfield-occluder: c_o (NaN: 0.1) */
    size_t texture_cells;    /* lightfield*: Perlin cells per period (0: 4), 1..64 */
    uint64_t texture_seed;   /* lightfield*: gradient table seed (default 1) */
    size_t cos_terms;        /* cosines: number of terms (0: the default set) */
    const long *cos_freq;    /* cos_terms x dim integer frequencies, row-major */
    const double *cos_amp;   /* cos_terms amplitudes a_j */
    const double *cos_phase; /* cos_terms phases (NULL: 0) */
    double cos_const;        /* a_0 (NaN: 1 for the default set, 0 otherwise) */
} aniso_integrand_params;

void aniso_integrand_params_default(aniso_integrand_params *p);

/* An integrand: a type bound to its parameters and dimension (opaque;
 * read-only once allocated). */
typedef struct aniso_integrand aniso_integrand;

/* An integrand type: one row of the table aniso_integrand_types().  The
 * operations are the library's (a built-in implements them in its own file
 * under src/verify with the internal integrand_impl.h); callers use the
 * aniso_integrand_* functions below, which call through the type. */
typedef struct {
    const char *name;         /* CLI name, e.g. "disk"; with arg, the prefix "plugin:" */
    const char *arg;          /* NULL; or what follows the prefix in a spec, e.g. "PATH" */
    const char *description;  /* one line */
    aniso_integrand_class cls;
    size_t dim_default, dim_min, dim_max; /* dim_max 0: any; dim_min 0: init decides */
    /* The dimension the parameters ask for, before the range check (NULL:
     * p->dim, or dim_default when it is 0). */
    int (*dimension)(const aniso_integrand_params *p, size_t *d);
    /* Check p (and arg, the text after a prefix), make the private data
     * and set the reference and the description of f. */
    int (*init)(aniso_integrand *f, const char *arg, const aniso_integrand_params *p);
    /* f(x), any real x (reduced mod 1). */
    double (*value)(const aniso_integrand *f, const double *x);
    /* |f^(nu)|^2 at a finite nu (NULL: not known). */
    int (*spectrum)(const aniso_integrand *f, const double *nu, double *out);
    /* A(t) (NULL: not known). */
    double (*autocorrelation)(const aniso_integrand *f, const double *t);
    /* Frees the private data (NULL: free()). */
    void (*free_data)(void *data);
} aniso_integrand_type;

/* The table: a NULL-terminated array of every type, the built-ins then
 * plugin:. */
/* A static table; do not free. */
const aniso_integrand_type *const *aniso_integrand_types(void);

/* The type a spec names (a built-in name, or a prefix such as "plugin:"
 * followed by its argument), or NULL. */
/* A static row of the table; do not free. */
const aniso_integrand_type *aniso_integrand_type_lookup(const char *spec);

/* One row of the list of built-ins, made from the type table. */
typedef struct {
    const char *name;
    const char *description;
    size_t dim_default, dim_min, dim_max; /* dim_max 0: any */
    aniso_integrand_class cls;
    int has_autocorrelation;
    int has_spectrum;
} aniso_integrand_info;

/* The built-in integrands (the types without an argument: plugin: not
 * included); *count gets how many. */
/* A static table; do not free. */
const aniso_integrand_info *aniso_integrand_list(size_t *count);

/* An integrand from a spec (a built-in name or "plugin:PATH") and
 * parameters (NULL: defaults).  Errors: unknown name (the message lists the
 * known ones), a parameter out of range (ANISO_EINVAL), unsupported
 * dimension (ANISO_ENOTSUP), a plugin that cannot be loaded (ANISO_EIO) or
 * lacks a symbol (ANISO_EFORMAT). */
/* The caller frees *out with aniso_integrand_free. */
int aniso_integrand_alloc(const char *spec, const aniso_integrand_params *p,
                          aniso_integrand **out);
void aniso_integrand_free(aniso_integrand *f);

/* Owned by f (borrowed), valid while f lives. */
const char *aniso_integrand_name(const aniso_integrand *f);
size_t aniso_integrand_dim(const aniso_integrand *f);
aniso_integrand_class aniso_integrand_get_class(const aniso_integrand *f);
/* The type f was made from. */
/* A static row of the table; do not free. */
const aniso_integrand_type *aniso_integrand_get_type(const aniso_integrand *f);
/* One line giving the integrand and its parameters, for provenance. */
/* Owned by f (borrowed), valid while f lives. */
const char *aniso_integrand_description(const aniso_integrand *f);
/* 0 for the light field with a non-integer shear (not periodic in u, v). */
int aniso_integrand_is_periodic(const aniso_integrand *f);

/* f(x) for x in [0,1)^d (any real x is reduced mod 1). */
double aniso_integrand_evaluate(const aniso_integrand *f, const double *x);

/* The reference integral over [0,1)^d as a double, */
double aniso_integrand_integral(const aniso_integrand *f);
/* its decimal text (30 significant digits computed with MPFR for the
 * closed forms; 17 for the quadratures and plugins), */
/* Owned by f (borrowed), valid while f lives. */
const char *aniso_integrand_integral_text(const aniso_integrand *f);
/* and a bound on its absolute error (rounding for closed forms). */
double aniso_integrand_integral_error(const aniso_integrand *f);
/* How the reference was obtained, e.g. "closed form pi R^2". */
/* Owned by f (borrowed), valid while f lives. */
const char *aniso_integrand_integral_method(const aniso_integrand *f);

/* 1 when the torus autocorrelation A(t) = int f(x) f(x + t) dx is known in
 * closed form (the exact dual variance form needs it). */
int aniso_integrand_has_autocorrelation(const aniso_integrand *f);
/* A(t), t any real d-vector (A is 1-periodic).  NaN when unknown. */
double aniso_integrand_autocorrelation(const aniso_integrand *f, const double *t);

/* 1 when |f^(nu)|^2 is known. */
int aniso_integrand_has_spectrum(const aniso_integrand *f);
/* |f^(nu)|^2 at a d-vector nu: the squared Fourier coefficient at integer
 * nu.  Off the lattice: for gaussian, disk and ball the squared continuous
 * Fourier transform of the unperiodised body (what the continuous theory
 * integrates); for step and cosines 0 (their spectrum is a set of lattice
 * points).  ANISO_ENOTSUP when not known. */
int aniso_integrand_spectrum(const aniso_integrand *f, const double *nu, double *out);

/* Parameters of the light fields, for callers choosing a matching shear:
 * the plane's shear (lightfield: s; occluder: s2) and the occluder's (s1;
 * NaN for lightfield).  ANISO_ENOTSUP for other integrands. */
int aniso_integrand_lightfield_shears(const aniso_integrand *f, double *plane,
                                      double *occluder);

/* The texture T(x, y) of the light fields (for tests). NaN otherwise. */
double aniso_integrand_texture(const aniso_integrand *f, double x, double y);

#ifdef __cplusplus
}
#endif

#endif
