/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* sampler.h: the sampler registry and sampler instances.
 *
 * Like GSL's gsl_qrng_type, each sampler is a const table row
 * (aniso_sampler_type) with its name, the dimensions and N it can do, and
 * its generate function.  An instance (aniso_sampler) is a type bound to a
 * dimension, or a user's command (`exec:CMD`).
 *
 * Determinism: realisation r of a sampler with seed s depends only on
 * (s, r); aniso_sampler_generate() runs realisations on threads and the
 * result is bit-identical whatever the thread count.
 */
#ifndef ANISO_SAMPLER_H
#define ANISO_SAMPLER_H

#include <stddef.h>
#include <stdint.h>

#include "../core/pointset.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Fill out[0 .. n*d-1] (row-major, n points of d coordinates, each in
 * [0,1)) with realisation `realization` for `seed`.  Called only with an n
 * and d the type accepts.  Returns a status. */
typedef int (*aniso_sampler_generate_fn)(size_t n, size_t d, uint64_t seed,
                                         size_t realization, double *out);

/* Which N a sampler makes (or, for a built-in type, at which N its
 * structure is complete, e.g. correlated multi-jitter's m x m cells). */
typedef enum {
    ANISO_N_ANY = 0,
    ANISO_N_SQUARE,           /* N = m^2 */
    ANISO_N_POW2,             /* N = 2^k */
    ANISO_N_POW4,             /* N = 4^k */
    ANISO_N_LIST              /* a user's list (aniso_sampler_set_n_list) */
} aniso_n_rule;

/* "any", "square", "pow2", "pow4", "list"; parse returns ANISO_EINVAL for
 * anything else. */
/* A static string; do not free. */
const char *aniso_sampler_n_rule_name(aniso_n_rule r);
int aniso_sampler_n_rule_parse(const char *s, aniso_n_rule *r);

/* A published convergence rate Var = O(N^-p (log N)^q) for one of
 * verify's claim keys ("disk", "gaussian", "step", "ball", "lf",
 * "lf-sheared", "gaussian4", "occ-near", "occ-far"). */
typedef struct {
    const char *claim;        /* NULL ends a list */
    long p_num, p_den;
    int q;
    int proven;               /* 1: a theorem; 0: an empirical observation */
    const char *citation;     /* where it is published, and what it says */
} aniso_sampler_rate;

typedef struct {
    const char *name;         /* CLI name, e.g. "jitter" */
    const char *description;  /* one line */
    size_t dim_min, dim_max;  /* supported dimensions; dim_max 0 means any */
    size_t dim_default;       /* used when the caller asks for d = 0 */
    int deterministic;        /* every realisation is the same point set */
    const char *n_rule;       /* human-readable N rule, e.g. "N = m^d" */
    /* 1 when the sampler can make n points in d dimensions. */
    int (*n_ok)(size_t n, size_t d);
    /* The valid N nearest to n (ties go up). */
    size_t (*n_round)(size_t n, size_t d);
    aniso_sampler_generate_fn generate;
    const char *reference;    /* the published algorithm */
    /* The N at which its structure is complete: the N sweeps use (ANY: all
     * the N it can make). */
    aniso_n_rule sweep_rule;
    /* Dimensions `verify --all` checks it in, 0-terminated (NULL: its
     * default dimension only). */
    const size_t *verify_dims;
    /* Its published rates, ended by a NULL claim (NULL: none known). */
    const aniso_sampler_rate *rates;
} aniso_sampler_type;

/* The registry: a NULL-terminated array of every built-in type. */
/* A static table; do not free. */
const aniso_sampler_type *const *aniso_sampler_types(void);

/* The type called `name`, or NULL. */
/* A static row of the table; do not free. */
const aniso_sampler_type *aniso_sampler_type_lookup(const char *name);

typedef struct aniso_sampler aniso_sampler;

/* A sampler from a spec: a built-in name, or "exec:CMD" for a user's
 * program.  d = 0 takes the type's default dimension.  Errors: unknown
 * name (the message lists the known ones), unsupported dimension. */
/* The caller frees *out with aniso_sampler_free. */
int aniso_sampler_alloc(const char *spec, size_t d, aniso_sampler **out);
void aniso_sampler_free(aniso_sampler *s);

/* A sampler made of a user's point sets, one per N (all of one dimension,
 * distinct N), called `name` in messages.  On success it owns the sets; on
 * failure the caller still does.  Realisation r at N is realisation r of
 * the set with N points; past the set's R realisations it is an error
 * (ANISO_EINVAL, with the count) once the caller has declared its count
 * with aniso_sampler_set_realizations_hint (verify does), else realisation
 * r mod R.  N values it has no set for are errors. */
int aniso_sampler_alloc_sets(const char *name, aniso_pointset **sets, size_t count,
                             aniso_sampler **out);

/* A caller's generator: fill out[0 .. n*d-1] (row-major, each coordinate
 * in [0,1)) with realisation `realization` for `seed`; return a status
 * (non-zero with aniso_error() set says what went wrong).  The library
 * calls it one realisation at a time within one generation, but verify's
 * parallel work items may call it from several threads at once: a
 * function that is not thread-safe serialises itself (the Python module
 * takes the interpreter's lock). */
typedef int (*aniso_sampler_callback_fn)(size_t n, size_t d, uint64_t seed,
                                         size_t realization, double *out, void *user_data);

/* A sampler whose points come from fn (with user_data, which the sampler
 * borrows), called `name` in messages, in d dimensions (1 ..
 * ANISO_MAX_DIM), any N (restrict it with aniso_sampler_set_n_rule).  Its
 * output is validated like every sampler's (finite, in [0,1)). */
/* The caller frees *out with aniso_sampler_free. */
int aniso_sampler_alloc_callback(const char *name, size_t d, aniso_sampler_callback_fn fn,
                                 void *user_data, aniso_sampler **out);

/* For point-set samplers the fewest realisations a set has (0 for
 * generators: unlimited). */
size_t aniso_sampler_max_realizations(const aniso_sampler *s);

/* The spec the sampler was made from, its dimension, and its type (NULL
 * for exec:). */
/* Strings and types returned here are owned by s (borrowed), valid while s
 * lives. */
const char *aniso_sampler_name(const aniso_sampler *s);
size_t aniso_sampler_dim(const aniso_sampler *s);
const aniso_sampler_type *aniso_sampler_get_type(const aniso_sampler *s);
int aniso_sampler_is_deterministic(const aniso_sampler *s);

/* ANISO_SUCCESS if the sampler can make n points, else ANISO_EINVAL with a
 * message giving its N rule and the nearest valid N. */
int aniso_sampler_check_n(const aniso_sampler *s, size_t n);

/* The valid N nearest to n. */
size_t aniso_sampler_round_n(const aniso_sampler *s, size_t n);

/* Valid N values in [lo, hi], increasing and roughly geometric (at most
 * `max` of them, spaced by about `ratio`, >= 1.1); returns how many were
 * written to out. */
size_t aniso_sampler_n_sweep(const aniso_sampler *s, size_t lo, size_t hi, double ratio,
                             size_t *out, size_t max);

/* Restrict the N the sampler is asked for to a rule (for exec: samplers:
 * the N the user's program can make; for a built-in type, intersected
 * with its own rule).  ANISO_N_LIST needs aniso_sampler_set_n_list. */
int aniso_sampler_set_n_rule(aniso_sampler *s, aniso_n_rule rule);

/* Restrict the N to a list (copied; increasing order not required). */
int aniso_sampler_set_n_list(aniso_sampler *s, const size_t *n, size_t count);

/* The rule sweeps follow: the instance's, else the type's sweep_rule. */
aniso_n_rule aniso_sampler_sweep_rule(const aniso_sampler *s);

/* The published rates of the sampler's type (NULL for exec: and point
 * sets, and types with none). */
/* A static table owned by the library (ended by a row whose claim is NULL);
 * do not free. */
const aniso_sampler_rate *aniso_sampler_rates(const aniso_sampler *s);

/* For exec: samplers, the time each run of the command may take
 * (default 60 s; in a batch, each set: see core/exec.h). */
void aniso_sampler_set_timeout(aniso_sampler *s, double seconds);

/* For exec: samplers, how many runs of the program may go at once (0, the
 * default: the OpenMP thread count; at most 256).  The points do not depend
 * on it. */
void aniso_sampler_set_jobs(aniso_sampler *s, size_t jobs);
size_t aniso_sampler_jobs(const aniso_sampler *s);

/* Callers will ask for realisations 0..R-1 at each N (0: unknown).  For
 * point-set samplers this makes asking past the files' count an error.
 * For exec: samplers with {count}: the program is then run for batches of
 * ceil(R/2) realisations (fewer when the memory limit asks), each made
 * once and kept, for every N and seed, while a quarter of the memory
 * limit holds them (a second sweep at the same N and seed reuses them);
 * when a request through aniso_sampler_generate_range is one of many at
 * an N (a second one, or one below half a batch), the batches after it
 * are made with it, up to the jobs count at once.  A request through
 * aniso_sampler_generate (every realisation the caller wants at that N)
 * is made as asked, cut at the batch grid, and never more.  Without a
 * hint each request is cut into two batches.  The batches depend on R,
 * N, d, the memory limit and the order of requests only, never on the
 * jobs or thread count; the protocol asks that realisation r depend
 * only on the seed and r anyway.  Requests made known ahead with
 * aniso_sampler_plan (verify's) are batched by the plan instead. */
void aniso_sampler_set_realizations_hint(aniso_sampler *s, size_t realizations);

/* The requests a caller is about to make, all at once: realisations 0 ..
 * count[i]-1 at n[i] and `seed`, for i < k (verify gives its profile and
 * variance sweeps' before running them).  For an exec: sampler with
 * {count} every N gets the fewest runs the memory limit allows: one run
 * of [0, max count at that N) unless an eighth of the limit (at most
 * 256 MiB) cannot hold it, minus what is already made.  Up to the jobs
 * count of them run at once, in the order given, in the background, so
 * that the programs' start-up overlaps with each other and with the
 * caller's work; a later request waits for its run.  The runs in flight
 * and the batches not yet read stay within a quarter of the memory limit
 * (a request the plan has not reached yet is made at once).  *runs (if
 * not NULL) gets the number of runs planned.  Other samplers: nothing
 * (0 runs).  The batches depend on the requests and the memory limit
 * only, never on the jobs or thread count, and realisation r is the same
 * set however it is batched.  Errors: out of memory; a run's failure is
 * reported by the request that needs it. */
int aniso_sampler_plan(aniso_sampler *s, uint64_t seed, const size_t *n, const size_t *count,
                       size_t k, size_t *runs);

/* Generate realisations first .. first+count-1 of n points into a new point
 * set (its realisation i is realisation first+i of the sampler). */
/* The caller frees *out with aniso_pointset_free. */
int aniso_sampler_generate_range(aniso_sampler *s, size_t n, uint64_t seed,
                                 size_t first, size_t count, aniso_pointset **out);

/* Generate R realisations 0..R-1 of n points. */
/* The caller frees *out with aniso_pointset_free. */
int aniso_sampler_generate(aniso_sampler *s, size_t n, size_t realizations, uint64_t seed,
                           aniso_pointset **out);

/* Helpers shared by the sampler implementations. */

/* The integer m with m^d == n, or 0 if there is none. */
size_t aniso_sampler_iroot(size_t n, size_t d);

/* 1 if n is a power of two. */
int aniso_sampler_is_pow2(size_t n);

#ifdef __cplusplus
}
#endif

#endif
