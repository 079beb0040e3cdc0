/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/regular.c: the cell centres of an m^d grid. */
#include <config.h>

#include "../core/error.h"
#include "../core/pointset.h"
#include "common.h"
#include "samplers.h"

static int
regular_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    size_t m = aniso_sampler_iroot(n, d), cell[ANISO_MAX_DIM], k, j;
    double dm;

    (void) seed;
    (void) realization;
    if (m == 0 || d > ANISO_MAX_DIM)
        return aniso_error(ANISO_EINVAL, "regular: N = %zu is not a %zu-th power", n, d);
    dm = (double) m;
    for (j = 0; j < d; j++)
        cell[j] = 0;
    for (k = 0; k < n; k++) {
        for (j = 0; j < d; j++)
            out[k * d + j] = ((double) cell[j] + 0.5) / dm;
        for (j = 0; j < d && ++cell[j] == m; j++)
            cell[j] = 0;
    }
    return ANISO_SUCCESS;
}

const aniso_sampler_type aniso_sampler_regular = {
    "regular",
    "cell centres (i + 1/2)/m of an m^d grid, coordinate 0 fastest",
    1, 0, 2,
    1,
    "N = m^d (a perfect d-th power)",
    aniso_smp_n_power_ok,
    aniso_smp_n_power_round,
    regular_generate,
    "regular grid (product midpoint rule)",
    ANISO_N_ANY,
    NULL,
    NULL,
};
