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
};
