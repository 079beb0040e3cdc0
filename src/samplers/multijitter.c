/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/multijitter.c: Chiu-Shirley-Wang multi-jittered sampling. */
#include <config.h>

#include <stdlib.h>

#include "../core/error.h"
#include "common.h"
#include "samplers.h"

static int
mj_n_ok(size_t n, size_t d)
{
    (void) d;
    return aniso_smp_mj_factor(n, NULL, NULL);
}

static size_t
mj_n_round(size_t n, size_t d)
{
    (void) d;
    return aniso_smp_mj_round(n);
}

static int
multijitter_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    size_t m, k;
    uint32_t *scratch;
    gsl_rng *r;
    int status;

    (void) d;
    if (n > ANISO_SMP_MAX_N || !aniso_smp_mj_factor(n, &m, &k))
        return aniso_error(ANISO_EINVAL, "multijitter: N = %zu has no m x n factorisation "
                           "with m <= n <= 2m", n);
    scratch = malloc((n + m) * sizeof *scratch);
    if (!scratch)
        return aniso_error(ANISO_ENOMEM, "multijitter: out of memory for %zu points", n);
    status = aniso_smp_rng_alloc(seed, realization, &r);
    if (status) {
        free(scratch);
        return status;
    }
    aniso_smp_multijitter_fill(r, m, k, out, 2, scratch);
    gsl_rng_free(r);
    free(scratch);
    return ANISO_SUCCESS;
}

/* Published rates verify checks as O() bounds (proven: 1, empirical: 0). */
static const aniso_sampler_rate rates_multijitter[] = {
    { "disk", 3, 2, 0, 1,
      "Singh & Jarosz 2017, ACM TOG 36(4):137: the sqrt(N) off-axis strata dominate" },
    { "gaussian", 2, 1, 0, 0,
      "Singh & Jarosz 2017 reasoning: sqrt(N) off-axis strata, b = 2 (empirical)" },
    { "step", 2, 1, 0, 0,
      "N strata along the axes (empirical, from the stratification)" },
    { NULL, 0, 0, 0, 0, NULL }
};

const aniso_sampler_type aniso_sampler_multijitter = {
    "multijitter",
    "2-D multi-jitter: one point per cell of an m x n grid and per 1/N stratum of each axis",
    2, 2, 2,
    0,
    "N = m n with m the largest divisor of N not above sqrt(N) and n <= 2m "
    "(squares, powers of two, m(m+1), ...)",
    mj_n_ok,
    mj_n_round,
    multijitter_generate,
    "Chiu, Shirley & Wang 1994, Multi-jittered sampling, Graphics Gems IV, pp. 370-374",
    ANISO_N_ANY,
    NULL,
    rates_multijitter,
};
