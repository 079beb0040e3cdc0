/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/jitter.c: jittered (stratified) sampling in d dimensions, and its
 * 4-D instance stratified4d. */
#include <config.h>

#include "../core/error.h"
#include "../core/pointset.h"
#include "common.h"
#include "samplers.h"

static int
jitter_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    size_t m = aniso_sampler_iroot(n, d);
    gsl_rng *r;
    int status;

    if (m == 0 || d > ANISO_MAX_DIM)
        return aniso_error(ANISO_EINVAL, "jitter: N = %zu is not a %zu-th power", n, d);
    status = aniso_smp_rng_alloc(seed, realization, &r);
    if (status)
        return status;
    aniso_smp_jitter_fill(r, m, d, out, d);
    gsl_rng_free(r);
    return ANISO_SUCCESS;
}

static int
n_ok_4(size_t n, size_t d)
{
    (void) d;
    return aniso_smp_n_power_ok(n, 4);
}

static size_t
n_round_4(size_t n, size_t d)
{
    (void) d;
    return aniso_smp_n_power_round(n, 4);
}

/* Published rates verify checks as O() bounds (proven: 1, empirical: 0). */
static const aniso_sampler_rate rates_jitter[] = {
    { "disk", 3, 2, 0, 1,
      "Pilleboue et al. 2015, Variance analysis for Monte Carlo integration, ACM TOG 34(4): jitter worst case N^-(1+1/d)" },
    { "gaussian", 2, 1, 0, 1,
      "Pilleboue et al. 2015, ACM TOG 34(4): jitter best case N^-(1+2/d)" },
    { "step", 3, 2, 0, 0,
      "derivation (not a published theorem): the axis (1,0) has sqrt(N) strata, Var ~ N^-1 N_k^-1" },
    { "ball", 4, 3, 0, 1,
      "Pilleboue et al. 2015, ACM TOG 34(4): jitter worst case N^-(1+1/d), d = 3" },
    { NULL, 0, 0, 0, 0, NULL }
};

/* verify --all checks jitter in 2-D and 3-D (the ball). */
static const size_t dims_jitter[] = { 2, 3, 0 };

const aniso_sampler_type aniso_sampler_jitter = {
    "jitter",
    "one uniform point in each cell of an m^d grid, coordinate 0 fastest",
    1, 0, 2,
    0,
    "N = m^d (a perfect d-th power)",
    aniso_smp_n_power_ok,
    aniso_smp_n_power_round,
    jitter_generate,
    "Cook 1986, Stochastic sampling in computer graphics, ACM TOG 5(1):51-72",
    ANISO_N_ANY,
    dims_jitter,
    rates_jitter,
};

/* Published rates verify checks as O() bounds (proven: 1, empirical: 0). */
static const aniso_sampler_rate rates_stratified4d[] = {
    { "gaussian4", 3, 2, 0, 1,
      "Pilleboue et al. 2015, ACM TOG 34(4): jitter best case N^-(1+2/d), d = 4" },
    { "lf", 3, 2, 0, 0,
      "derivation: 4-D jitter has N^(1/4) strata along every direction" },
    { "lf-sheared", 3, 2, 0, 0,
      "derivation: the XY projection has N^(1/4) strata per axis" },
    { NULL, 0, 0, 0, 0, NULL }
};

const aniso_sampler_type aniso_sampler_stratified4d = {
    "stratified4d",
    "4-D jitter (x, y, u, v) with N^(1/4) strata per axis",
    4, 4, 4,
    0,
    "N = m^4 (a perfect fourth power)",
    n_ok_4,
    n_round_4,
    jitter_generate,
    "Cook 1986, Stochastic sampling in computer graphics, ACM TOG 5(1):51-72",
    ANISO_N_ANY,
    NULL,
    rates_stratified4d,
};
