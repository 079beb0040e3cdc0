/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/random.c: independent uniform points. */
#include <config.h>

#include "../core/error.h"
#include "common.h"
#include "samplers.h"

static int
random_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    gsl_rng *r;
    size_t i, count = n * d;
    int status = aniso_smp_rng_alloc(seed, realization, &r);

    if (status)
        return status;
    for (i = 0; i < count; i++)
        out[i] = gsl_rng_uniform(r);
    gsl_rng_free(r);
    return ANISO_SUCCESS;
}

/* Published rates verify checks as O() bounds (proven: 1, empirical: 0). */
static const aniso_sampler_rate rates_random[] = {
    { "disk", 1, 1, 0, 1,
      "i.i.d. sampling: Var = sigma^2 / N (any textbook; e.g. Owen, Monte Carlo theory, methods and examples, ch. 2)" },
    { "gaussian", 1, 1, 0, 1,
      "i.i.d. sampling: Var = sigma^2 / N (any textbook; e.g. Owen, Monte Carlo theory, methods and examples, ch. 2)" },
    { "step", 1, 1, 0, 1,
      "i.i.d. sampling: Var = sigma^2 / N (any textbook; e.g. Owen, Monte Carlo theory, methods and examples, ch. 2)" },
    { NULL, 0, 0, 0, 0, NULL }
};

const aniso_sampler_type aniso_sampler_random = {
    "random",
    "independent uniform points (white noise)",
    1, 0, 2,
    0,
    "any N >= 1",
    aniso_smp_n_any_ok,
    aniso_smp_n_any_round,
    random_generate,
    "uniform i.i.d. Monte Carlo sampling",
    ANISO_N_ANY,
    NULL,
    rates_random,
};
