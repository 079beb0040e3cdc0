/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* profile.h: 1-D spectra along lattice directions, radial statistics and
 * directional profiles of expected periodograms.
 *
 * Line spectra.  Along an integer direction a (of R^d) the lattice points
 * j a carry exactly the 1-D periodogram of t_k = frac(a . x_k) at integer j
 * (doc/theory.md section 1), so a profile along a can reach any frequency at
 * O(N J) cost (exact) or O(N + J log J) (1-D type-1 NUFFT).  |j a| = j |a|.
 *
 * Radial statistics (PSA's definitions).  Over the full window, shells
 * [i w, (i+1) w) of |nu| (DC excluded; only shells inside the window's
 * inscribed circle): mean of P, variance of P with the n - 1 denominator,
 * anisotropy = 10 log10(variance / mean^2) dB, and the lattice-point count.
 *
 * Directional profiles.  P_S(rho n) along lattice directions from line
 * spectra, elsewhere as the mean over the lattice points of a 2-D window
 * within a cone of chosen half-angle around n (angles mod 180 degrees,
 * since P(-nu) = P(nu)).  A profile keeps, besides the mean over
 * realisations, each realisation's bin means, so that fits can bootstrap
 * over realisations.
 */
#ifndef ANISO_PROFILE_H
#define ANISO_PROFILE_H

#include <stddef.h>

#include "../core/pointset.h"
#include "spectrum.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- radial statistics ------------------------------------------------ */

typedef struct {
    size_t nshells;
    double width;
    double *rho;            /* shell centre (i + 1/2) w */
    double *mean;
    double *variance;       /* n - 1 denominator; NAN with one point */
    double *anisotropy_db;  /* 10 log10(variance / mean^2); NAN if undefined */
    size_t *count;
} aniso_radial;

/* The caller frees *out with aniso_profile_radial_free. */
int aniso_profile_radial_compute(const aniso_spectrum *s, double width, aniso_radial **out);
void aniso_profile_radial_free(aniso_radial *r);
/* The 0.1 names, kept as aliases for one release. */
#define aniso_radial_compute aniso_profile_radial_compute
#define aniso_radial_free aniso_profile_radial_free

/* ---- profiles ---------------------------------------------------------- */

typedef struct {
    size_t n, d, realizations;
    int lattice;               /* 1: from a line spectrum; 0: cone mean */
    long dir[ANISO_MAX_DIM];   /* the integer direction (lattice profiles) */
    double angle;              /* degrees in the plane of dims (NAN if none) */
    double half_angle;         /* cone half-angle in degrees (0 for lattice) */
    size_t dims[2];
    aniso_spectrum_path path;  /* path used */
    double error_bound;        /* bound on |P - P_exact| / N */
    /* bins */
    size_t nbins;
    double *rho;               /* mean |nu| of the bin's lattice values */
    double *count;             /* independent lattice values in the bin */
    double *mean;              /* mean over realisations */
    double *each;              /* realizations x nbins */
    /* line profiles: the unbinned mean line spectrum, j = 0..jmax */
    size_t jmax;
    double step;               /* |a| */
    double *line;
} aniso_profile;

void aniso_profile_free(aniso_profile *p);

typedef struct {
    size_t jmax;           /* line: frequencies j = 1..jmax (0: ceil(3 N / |a|), >= 64) */
    size_t freq;           /* cone: window K (0: max(32, 2 ceil(sqrt N)), <= 512) */
    double half_angle;     /* cone half-angle, degrees (0: 3) */
    double shell;          /* cone radial bin width (0: 1) */
    size_t dims[2];        /* plane for angles (default 0, 1) */
    aniso_spectrum_path path;
    double tol;            /* NUFFT tolerance (0: 1e-12) */
    size_t linear_bins;    /* line: j up to this are one bin each (0: 64) */
    double bin_ratio;      /* line: then bins growing by this ratio (0: 1.05) */
    long max_lattice;      /* an angle is a lattice direction if it is that of an
                            * integer (p, q) with |p|, |q| <= this (0: 8; -1: never) */
} aniso_profile_options;

aniso_profile_options aniso_profile_options_default(void);

/* The 1-D spectrum of the projection t = frac(dir . x): mean over
 * realisations of |sum_k exp(-2 pi i j t_k)|^2 / N for j = 0..jmax into
 * out (jmax + 1 values); exact (O(N J)) or 1-D NUFFT.  *path_used and
 * *bound may be NULL. */
int aniso_profile_line_spectrum(const aniso_pointset *ps, const long *dir, size_t jmax,
                        aniso_spectrum_path path, double tol, double *out,
                        aniso_spectrum_path *path_used, double *bound);
/* The 0.1 name, kept as an alias for one release. */
#define aniso_line_spectrum aniso_profile_line_spectrum

/* A lattice-direction profile (line spectrum, binned, per realisation). */
/* The caller frees *out with aniso_profile_free. */
int aniso_profile_line(const aniso_pointset *ps, const long *dir,
                       const aniso_profile_options *opt, aniso_profile **out);

/* The size of a line profile before it is computed: its number of bins
 * (0 for the zero vector), and its highest j in *jmax (may be NULL), for n
 * points in d dimensions along dir. */
size_t aniso_profile_line_size(size_t n, const long *dir, size_t d,
                               const aniso_profile_options *opt, size_t *jmax);

/* An upper bound on the bins of a cone profile at n points (the shells of
 * its window; empty shells are dropped, so a profile may have fewer). */
size_t aniso_profile_cone_size(size_t n, const aniso_profile_options *opt);

/* Cone profiles around `count` angles (degrees) in the plane of opt->dims,
 * from one pass over the realisations' 2-D periodograms.  out[i] for
 * angle i; free each with aniso_profile_free. */
int aniso_profile_cones(const aniso_pointset *ps, const double *angles, size_t count,
                        const aniso_profile_options *opt, aniso_profile **out);

/* If angle (degrees) is the direction of an integer (p, q) with |p|, |q| <=
 * max_lattice (gcd 1), return 1 and set p, q. */
int aniso_profile_lattice_direction(double angle, long max_lattice, long *p, long *q);

/* Profiles for a list of angles: lattice directions exactly, the others as
 * cones (one spectrum pass). */
/* The caller frees each out[i] with aniso_profile_free; out is the caller's
 * array of count pointers. */
int aniso_profile_directions(const aniso_pointset *ps, const double *angles, size_t count,
                             const aniso_profile_options *opt, aniso_profile **out);

/* count equally spaced angles 0, 180/count, ... (degrees) into angles. */
void aniso_profile_scan_angles(size_t count, double *angles);

#ifdef __cplusplus
}
#endif

#endif
