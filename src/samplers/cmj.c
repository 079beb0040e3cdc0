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
};
