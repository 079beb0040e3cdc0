/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* verify_impl.h: what the parts of verify share (not installed).
 *
 * The pipeline of aniso_verify_sampler, one file per step:
 *   catalog.c     the claims a d-dimensional verify makes and the
 *                 directions they need (the claim catalogue);
 *   directions.c  the directions measured: profiles over an N sweep, b_k,
 *                 c_k, g_k, snapped;
 *   claims.c      the variance sweeps, model integrals, rates and the
 *                 far-out checks: each claim's evidence;
 *   verdict.c     the verdicts from the evidence and the rules (pure);
 *   verify.c      options, the run over one or several samplers, Holm
 *                 over results, the user's claims;
 *   json.c        a run's results as one JSON document;
 *   budget.c      aniso_verify_run: the looks of --budget. */
#ifndef ANISO_VERIFY_IMPL_H
#define ANISO_VERIFY_IMPL_H

#include <stddef.h>

#include "../theory/rate.h"
#include "integrand.h"
#include "verify.h"

/* The most N in a profile sweep: a sweep asking for more is refused with
 * a message, never cut short. */
#define PROFILE_SWEEP_MAX 64

/* The most claim specs of one verify, and directions per spec part. */
#define VERIFY_MAX_SPECS 12
#define VERIFY_MAX_SPEC_DIRS 8

/* A direction to measure: a lattice line or a cone. */
typedef struct {
    int lattice;
    long dir[8];
    size_t dir_len;
    double angle, half_angle;
} dirspec;

/* The directions of one verify, each measured once whatever the number of
 * claims using it. */
typedef struct {
    aniso_verify_direction *dirs;
    size_t ndirs, cap;
    dirspec *specs;
    int oom;        /* an add failed for memory: the claims' indices are void */
} dirset;

/* What the model integral of a claim is (by construction, not by the
 * integrand's name). */
typedef enum { MODEL_NONE = 0, MODEL_DISK, MODEL_GAUSS2, MODEL_STEP_LINE } model_kind;

/* One claim of the catalogue, with its directions' indices in the dirset. */
typedef struct {
    const char *key;            /* published key */
    const char *integrand;
    char label[96];
    aniso_rate_class cls;
    unsigned d_rate;            /* d passed to the rate */
    int line_claim;             /* the energy lies on one lattice line */
    size_t ndir;
    long dir_index[VERIFY_MAX_SPEC_DIRS];
    int sheared;
    double shear;
    aniso_integrand_params params;
    long step_dir[8];
    size_t step_len;
    int skip;                   /* issue 11 (model): no claim (e.g. a non-periodic light field) */
    /* A second part with its own class (the occluder pixel: the stripe's
     * edge is a step on one line, the texture behind it smooth); the claim's
     * rate is the slower of the two. */
    size_t ndir2;
    long dir_index2[VERIFY_MAX_SPEC_DIRS];
    aniso_rate_class cls2;
    unsigned d_rate2;
    model_kind model;
} claimspec;

/* directions.c (internal names, vfy_: not exported from the library) */

/* Index of spec in ds, adding it (unmeasured) when new; -1 (and ds->oom
 * set) when out of memory. */
long vfy_dirset_add(dirset *ds, const dirspec *spec);

/* Frees d's arrays. */
void vfy_direction_clear(aniso_verify_direction *d);

/* Measure every direction of ds on s: profiles at each N of the profile
 * sweep, fits, growths, snapped exponents. */
int vfy_measure_directions(aniso_sampler *s, const aniso_verify_options *o,
                                    dirset *ds, const char *name);

/* The N of the profile sweep into nv (room for PROFILE_SWEEP_MAX + 1) and
 * their count into *nsweep; an error names `name` when the sweep is too
 * long or too short. */
int vfy_profile_sweep_n(aniso_sampler *s, const aniso_verify_options *o, const char *name,
                        size_t *nv, size_t *nsweep);

/* catalog.c */

/* The claims of a d-dimensional verify into specs[0..*nspec-1] (room for
 * VERIFY_MAX_SPECS), their directions into ds. */
int vfy_build_specs(size_t d, const aniso_verify_options *o, dirset *ds,
                             claimspec *specs, size_t *nspec);

/* claims.c */

/* The part of a claim's variance options that decides its sets: N range
 * or list, realisations, seed (every claim's sweep shares them). */
void vfy_variance_sets_options(const aniso_sampler *s, const aniso_verify_options *o,
                               aniso_variance_options *vo);

/* Every claim of specs[0..nspec-1] on s into r (whose directions are
 * measured): sweeps, model integrals, rates, far-out checks, p-values. */
int vfy_run_claims(aniso_sampler *s, const aniso_verify_options *o,
                            const claimspec *specs, size_t nspec, aniso_verify_result *r);

/* variance.c */

/* The N of a variance sweep with options o on s into ns (room for
 * ANISO_VARIANCE_MAX_POINTS) and their count into *count; errors for a bad
 * list or range. */
int vfy_variance_ns(const aniso_sampler *s, const aniso_variance_options *o, size_t *ns,
                    size_t *count);

/* plan.c */

/* Tell s the sets the profile and variance sweeps of a verify with o and
 * specs will ask for (aniso_sampler_plan), so that an exec: sampler makes
 * them in few runs, ahead and in parallel.  Only out of memory fails: a
 * sweep that cannot be planned reports its own error when it runs. */
int vfy_plan_sets(aniso_sampler *s, const aniso_verify_options *o, const claimspec *specs,
                  size_t nspec);

#endif
