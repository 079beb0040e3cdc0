/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/cmj.c: Kensler's correlated multi-jittered sampling. */
#include <config.h>

#include "../core/error.h"
#include "../core/rng.h"
#include "common.h"
#include "samplers.h"

/* Salt of the pattern seed p (also used by cmj-shuffled). */
#define CMJ_SALT 0x636d6aULL

static int
cmj_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    uint32_t p = (uint32_t) aniso_rng_derive(seed, (uint64_t) realization, CMJ_SALT);

    (void) d;
    if (n > ANISO_SMP_MAX_N)
        return aniso_error(ANISO_EINVAL, "cmj: N = %zu is too large", n);
    aniso_smp_cmj_fill(n, p, out, 2);
    return ANISO_SUCCESS;
}

/* Published rates verify checks as O() bounds (proven: 1, empirical: 0). */
static const aniso_sampler_rate rates_cmj[] = {
    { "disk", 3, 2, 0, 1,
      "Singh & Jarosz 2017, ACM TOG 36(4):137: the sqrt(N) off-axis strata dominate" },
    { "gaussian", 2, 1, 0, 0,
      "Singh & Jarosz 2017 reasoning: sqrt(N) off-axis strata, b = 2 (empirical)" },
    { "step", 2, 1, 0, 0,
      "N strata along the axes (empirical, from the stratification)" },
    { NULL, 0, 0, 0, 0, NULL }
};

const aniso_sampler_type aniso_sampler_cmj = {
    "cmj",
    "2-D correlated multi-jitter, any N (m = floor(sqrt N) columns, N strata in y, "
    "shuffled order)",
    2, 2, 2,
    0,
    "any N >= 1 (x and the m x n cells are fully stratified when N = m n, "
    "m = floor(sqrt N))",
    aniso_smp_n_any_ok,
    aniso_smp_n_any_round,
    cmj_generate,
    "Kensler 2013, Correlated Multi-Jittered Sampling, Pixar Technical Memo 13-01, "
    "Listing 6",
    ANISO_N_SQUARE, /* m x m cells complete only at N = m^2 */
    NULL,
    rates_cmj,
};
