/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* spectrum.h: expected periodograms of 2-D projections of point sets.
 *
 * Normalisation (doc/theory.md section 1): the periodogram
 *     P_X(nu) = |sum_k exp(-2 pi i nu . x_k)|^2 / N
 * on the integer lattice nu = (u, v), |u|, |v| <= K, of the projection of a
 * d-dimensional set onto coordinates (dims[0], dims[1]).  Random points have
 * level 1, P_X(0) = N.  The result is the mean over the R realisations,
 * an estimate of the expected power spectrum P_S.
 *
 * Paths.
 *  - exact: the 2-D sum factors into 1-D phase tables, and a realisation
 *    is one matrix product of its tables.  The table of -u is the conjugate
 *    of that of u, so the product is taken on the half plane v >= 0: by
 *    default in real arithmetic, [cos | sin](x)^T [cos | sin](y), one BLAS
 *    dgemm of (2K+2) x (2K+2) outputs that holds CC, CS, SC and SS for
 *    u, v = 0..K, from which |S(u,v)|^2 = (CC - SS)^2 + (SC + CS)^2 and
 *    |S(-u,v)|^2 = (CC + SS)^2 + (CS - SC)^2 (half the flops of the complex
 *    form); or, on request, one complex zgemm of the (2K+1) x N table of u
 *    with the N x (K+1) table of v.  Rounding only: it agrees with a
 *    double-precision direct sum to ~1e-15 N.
 *  - nufft: type-1 non-uniform FFT (nufft.h), O(N + K^2 log K) per
 *    realisation, with an error bound in units of N recorded in the result.
 *  - auto: nufft where its estimated cost is well below the exact path's.
 * P(0) is set to N exactly on every path.
 *
 * Determinism: realisations run on OpenMP threads (BLAS single-threaded
 * inside), each into its own buffer, and are summed in realisation order,
 * so the result is bit-identical whatever the thread count.  FFT plans are
 * made once with FFTW_ESTIMATE.
 *
 * Plans (the FFTW contract): a plan owns everything its executions need
 * (FFT plans, per-thread workspaces, the realisation buffers), made once
 * and reused by every execution, so executing allocates only the result;
 * it runs on at most the OpenMP threads there were when it was made.
 * Execute one plan from one thread at a time; different plans may run
 * at once (in parallel work items, say).  OpenBLAS is made single-threaded
 * the first time a plan is made (its pthread build has no per-call
 * control; aniso parallelises itself) and left so.
 */
#ifndef ANISO_SPECTRUM_H
#define ANISO_SPECTRUM_H

#include <stddef.h>

#include "../core/pointset.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    ANISO_SPECTRUM_AUTO = 0,
    ANISO_SPECTRUM_EXACT = 1,
    ANISO_SPECTRUM_NUFFT = 2
} aniso_spectrum_path;

/* "auto", "exact", "nufft"; and back (ANISO_EINVAL for other names). */
/* The name is a static string; do not free. */
const char *aniso_spectrum_path_name(aniso_spectrum_path path);
int aniso_spectrum_path_parse(const char *name, aniso_spectrum_path *out);

/* The normalisation string every output records. */
#define ANISO_SPECTRUM_NORMALISATION \
    "periodogram P(nu) = |sum_k exp(-2 pi i nu.x_k)|^2 / N on integer nu (random = 1, P(0) = N)"

typedef struct {
    size_t freq;             /* K: the window [-K, K]^2 (required, >= 1) */
    size_t dims[2];          /* projection coordinates (default 0, 1) */
    aniso_spectrum_path path;
    double tol;              /* nufft: bound on |P - P_exact| / N (0: 1e-12) */
    int complex_product;     /* exact: use zgemm instead of the real dgemm form */
} aniso_spectrum_options;

/* Options with K = freq, dims 0,1, path auto. */
aniso_spectrum_options aniso_spectrum_options_default(size_t freq);

typedef struct aniso_spectrum_plan aniso_spectrum_plan;
typedef struct aniso_spectrum aniso_spectrum;

/* A plan for point sets of n points in d dimensions. */
/* The caller frees *out with aniso_spectrum_plan_free. */
int aniso_spectrum_plan_alloc(const aniso_spectrum_options *opt, size_t n, size_t d,
                              aniso_spectrum_plan **out);
void aniso_spectrum_plan_free(aniso_spectrum_plan *p);
/* The path the plan will use (auto resolved). */
aniso_spectrum_path aniso_spectrum_plan_path(const aniso_spectrum_plan *p);
/* Bound on |P - P_exact| / N for this plan (rounding estimate for exact). */
double aniso_spectrum_plan_error_bound(const aniso_spectrum_plan *p);

/* Called once per realisation, in order r = 0..R-1, from the calling
 * thread, with that realisation's periodogram on the half plane
 * half[(u + K) * (K + 1) + v], u = -K..K, v = 0..K.  A non-zero return
 * stops the computation and is returned. */
typedef int (*aniso_spectrum_each_fn)(size_t r, const double *half, void *user);

/* The mean periodogram over the realisations of ps (n and d as planned). */
/* The caller frees *out with aniso_spectrum_free. */
int aniso_spectrum_execute(const aniso_spectrum_plan *p, const aniso_pointset *ps,
                           aniso_spectrum **out);

/* The same, also handing each realisation's periodogram to fn; out may be
 * NULL when only the callbacks are wanted. */
/* The caller frees *out with aniso_spectrum_free; `half` is borrowed for
 * the call only. */
int aniso_spectrum_execute_each(const aniso_spectrum_plan *p, const aniso_pointset *ps,
                                aniso_spectrum_each_fn fn, void *user, aniso_spectrum **out);

/* One call: plan, execute, free the plan. */
/* The caller frees *out with aniso_spectrum_free. */
int aniso_spectrum_compute(const aniso_pointset *ps, const aniso_spectrum_options *opt,
                           aniso_spectrum **out);

void aniso_spectrum_free(aniso_spectrum *s);

size_t aniso_spectrum_n(const aniso_spectrum *s);
size_t aniso_spectrum_dim(const aniso_spectrum *s);
size_t aniso_spectrum_realizations(const aniso_spectrum *s);
size_t aniso_spectrum_freq(const aniso_spectrum *s);
void aniso_spectrum_dims(const aniso_spectrum *s, size_t dims[2]);
aniso_spectrum_path aniso_spectrum_path_used(const aniso_spectrum *s);
double aniso_spectrum_error_bound(const aniso_spectrum *s);
/* NUFFT grid size and kernel width (0 for the exact path). */
size_t aniso_spectrum_nufft_grid(const aniso_spectrum *s);
unsigned aniso_spectrum_nufft_width(const aniso_spectrum *s);

/* The full window, row-major: values[(u + K) * (2K + 1) + (v + K)] is the
 * mean periodogram at (u, v); filled from the half plane by P(-nu) = P(nu). */
/* Owned by s (borrowed): valid while s lives, never freed by the caller. */
const double *aniso_spectrum_values(const aniso_spectrum *s);
/* The value at (u, v), |u|, |v| <= K (NAN outside the window). */
double aniso_spectrum_at(const aniso_spectrum *s, long u, long v);

/* A spectrum object from caller-supplied full-window values (copied), for
 * tests and for spectra computed elsewhere. */
/* The caller frees *out with aniso_spectrum_free; values stay the caller's. */
int aniso_spectrum_from_values(size_t n, size_t d, size_t realizations, size_t freq,
                               const double *values, aniso_spectrum **out);

/* The BLAS and FFT library names, for provenance. */
/* Static strings; do not free. */
const char *aniso_spectrum_blas_name(void);
const char *aniso_spectrum_fft_name(void);

#ifdef __cplusplus
}
#endif

#endif
