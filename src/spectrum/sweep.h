/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* sweep.h: the profile sweep: directional profiles of the expected
 * periodogram at every N of a sweep, their monomial fits (fit.h), and the
 * growth of the knee and of the level over N.  `aniso profile`, verify and
 * the report all measure through it.
 *
 * Plan the directions (lattice lines, angles in the options' plane, cones),
 * then run on a sampler (the sweep generates each N's realisations once,
 * for all directions) or on the caller's point sets (one per N).  Each N is
 * one work item of core/sched.h: its point set, its cone profiles (one
 * spectrum pass for all cones), its line profiles and every fit are
 * computed together and stored in a fixed-size block, so the results are
 * the same bits whatever the number of threads (or ranks).
 *
 * A (direction, N) cell that fails (its profile or its fit) keeps its
 * status and message, and the others are kept: a caller that must stop at
 * the first failure asks aniso_profile_sweep_check. */
#ifndef ANISO_SWEEP_H
#define ANISO_SWEEP_H

#include <stddef.h>
#include <stdint.h>

#include "../core/pointset.h"
#include "../samplers/sampler.h"
#include "fit.h"
#include "profile.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct aniso_profile_sweep aniso_profile_sweep;

typedef struct {
    aniso_profile_options profile;  /* every profile (one cone half-angle for all cones) */
    aniso_fit_options fit;          /* every fit (seed: the bootstrap's) */
    uint64_t seed;                  /* the generated point sets' seed (1) */
} aniso_profile_sweep_options;

/* Fill *o with the defaults: the profile and fit modules' own, seed 1. */
void aniso_profile_sweep_options_default(aniso_profile_sweep_options *o);

/* A sweep with no directions yet, for d-dimensional points (the options
 * are copied).  The caller frees *out with aniso_profile_sweep_free. */
int aniso_profile_sweep_alloc(const aniso_profile_sweep_options *o, size_t d,
                              aniso_profile_sweep **out);
void aniso_profile_sweep_free(aniso_profile_sweep *s);

/* Add a direction; its index (0, 1, ... in the order added) in *index
 * (may be NULL).  A lattice line along the integer vector dir (d values);
 * an angle (degrees) in the plane of the options' dims, measured along the
 * nearest lattice direction when it is one (aniso_profile_directions' rule)
 * and as a cone otherwise; a cone around an angle, always. */
int aniso_profile_sweep_add_line(aniso_profile_sweep *s, const long *dir, size_t *index);
int aniso_profile_sweep_add_angle(aniso_profile_sweep *s, double angle, size_t *index);
int aniso_profile_sweep_add_cone(aniso_profile_sweep *s, double angle, size_t *index);

/* Measure every direction at n[0..count-1], generating realizations[k]
 * realisations of n[k] points from smp with the options' seed.  Returns 0
 * when every cell was computed or recorded its failure; an error status
 * (out of memory, bad directions) otherwise.  A sweep runs once. */
int aniso_profile_sweep_run(aniso_profile_sweep *s, aniso_sampler *smp, const size_t *n,
                            const size_t *realizations, size_t count);

/* The same on the caller's point sets, one per N (kept by the caller). */
int aniso_profile_sweep_run_sets(aniso_profile_sweep *s, const aniso_pointset *const *sets,
                                 size_t count);

/* The first failure, in the order N, then (generation, the cones, the
 * lines in the order added): its status, with its message set again
 * through aniso_error; 0 when nothing failed. */
int aniso_profile_sweep_check(const aniso_profile_sweep *s);

/* The number of N and of directions. */
size_t aniso_profile_sweep_count(const aniso_profile_sweep *s);
size_t aniso_profile_sweep_ndirections(const aniso_profile_sweep *s);

/* The k-th N (the points per realisation). */
size_t aniso_profile_sweep_n(const aniso_profile_sweep *s, size_t k);

/* 0, or the status of the failure of direction i at the k-th N; its
 * message (a string the sweep owns; "" without failure). */
int aniso_profile_sweep_status(const aniso_profile_sweep *s, size_t i, size_t k);
const char *aniso_profile_sweep_message(const aniso_profile_sweep *s, size_t i, size_t k);

/* The profile and the fit of direction i at the k-th N: NULL when the
 * profile (for both) or the fit (for the fit) failed.  Both belong to the
 * sweep: valid until aniso_profile_sweep_free, never to be freed or cleared
 * by the caller (aniso_profile_fit_copy makes a fit of one's own). */
const aniso_profile *aniso_profile_sweep_profile(const aniso_profile_sweep *s, size_t i,
                                                 size_t k);
const aniso_profile_fit *aniso_profile_sweep_fit(const aniso_profile_sweep *s, size_t i,
                                                 size_t k);

/* The growth of direction i over the N whose cells did not fail, at
 * confidence `level`: of the knee (aniso_fit_growth) or, with
 * scale = ANISO_GROWTH_LEVEL, of gamma_k (aniso_fit_gamma_growth).  An
 * error status when fewer than 2 N were fitted or the growth is undefined
 * (a flat direction). */
int aniso_profile_sweep_growth(const aniso_profile_sweep *s, size_t i, double level,
                               aniso_growth_scale scale, aniso_growth *out);

#ifdef __cplusplus
}
#endif

#endif /* ANISO_SWEEP_H */
