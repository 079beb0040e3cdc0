/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/nrooks.c: N-rooks / Latin hypercube sampling. */
#include <config.h>

#include <stdlib.h>

#include "../core/error.h"
#include "common.h"
#include "samplers.h"

static int
nrooks_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    gsl_rng *r;
    uint32_t *perm;
    size_t j, k;
    double inv_n = 1.0 / (double) n;
    int status;

    if (n > ANISO_SMP_MAX_N)
        return aniso_error(ANISO_EINVAL, "nrooks: N = %zu is too large", n);
    perm = malloc(n * sizeof *perm);
    if (!perm)
        return aniso_error(ANISO_ENOMEM, "nrooks: out of memory for %zu points", n);
    status = aniso_smp_rng_alloc(seed, realization, &r);
    if (status) {
        free(perm);
        return status;
    }
    /* x_kj = (pi_j(k) + U) / N with an independent permutation per axis. */
    for (j = 0; j < d; j++) {
        aniso_smp_random_perm(r, perm, n);
        for (k = 0; k < n; k++)
            out[k * d + j] = aniso_smp_stratum(perm[k], gsl_rng_uniform(r), n, inv_n);
    }
    gsl_rng_free(r);
    free(perm);
    return ANISO_SUCCESS;
}

/* Published rates verify checks as O() bounds (proven: 1, empirical: 0). */
static const aniso_sampler_rate rates_nrooks[] = {
    { "disk", 1, 1, 0, 1,
      "Singh & Jarosz 2017, Convergence analysis for anisotropic Monte Carlo sampling spectra, ACM TOG 36(4):137: flat off the axes gives N^-1" },
    { "gaussian", 1, 1, 0, 1,
      "Singh & Jarosz 2017, ACM TOG 36(4):137: flat off the axes gives N^-1" },
    { "step", 2, 1, 0, 1,
      "Stein 1987, Technometrics 29(2): Latin hypercube sampling removes additive parts; the axis has N strata" },
    { NULL, 0, 0, 0, 0, NULL }
};

const aniso_sampler_type aniso_sampler_nrooks = {
    "nrooks",
    "Latin hypercube: one point in each of the N strata of every axis",
    1, 0, 2,
    0,
    "any N >= 1",
    aniso_smp_n_any_ok,
    aniso_smp_n_any_round,
    nrooks_generate,
    "McKay, Beckman & Conover 1979, Technometrics 21(2):239-245; Shirley 1991 (N-rooks)",
    ANISO_N_ANY,
    NULL,
    rates_nrooks,
};
