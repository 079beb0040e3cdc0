/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* plan.c: the sets a verify will ask its sampler for, told to the sampler
 * before the sweeps (aniso_sampler_plan).  A user's program with {count}
 * pays its start-up (an interpreter, imports) on every run; knowing every
 * request up front, the sampler makes each N in one run and runs them in
 * the background, several at once, while the sweeps measure. */
#include <config.h>

#include "../core/error.h"
#include "../core/sched.h"
#include "verify_impl.h"

int
vfy_plan_sets(aniso_sampler *s, const aniso_verify_options *o, const claimspec *specs,
              size_t nspec)
{
    size_t nv[PROFILE_SWEEP_MAX + 1 + ANISO_VARIANCE_MAX_POINTS];
    size_t cv[PROFILE_SWEEP_MAX + 1 + ANISO_VARIANCE_MAX_POINTS];
    size_t np = 0, nvar = 0, k, c, R;
    aniso_variance_options vo;
    int live = 0;

    if (aniso_sampler_get_type(s) || aniso_sampler_is_deterministic(s)
        || aniso_sampler_max_realizations(s))
        return ANISO_SUCCESS; /* built-in, a fixed set, files: nothing to run */
    /* The profile sweep: every N once, R sets each, largest first (the
     * order it makes them in, spectrum/sweep.c). */
    if (vfy_profile_sweep_n(s, o, "", nv, &np) != ANISO_SUCCESS) {
        aniso_error_clear(); /* the sweep says so itself */
        np = 0;
    }
    for (k = 0; k < np / 2; k++) {
        size_t t = nv[k];
        nv[k] = nv[np - 1 - k];
        nv[np - 1 - k] = t;
    }
    for (k = 0; k < np; k++)
        cv[k] = o->profile_realizations;
    /* The variance sweep, when a claim needs it: [0, R) at each of its N.
     * Under MPI the ranks share its work items, so each rank makes only
     * the sets of its own (as without a plan). */
    for (c = 0; c < nspec; c++)
        live |= !specs[c].skip;
    vfy_variance_sets_options(s, o, &vo);
    R = vo.realizations;
    if (live && aniso_sched_size() == 1 && R >= 2) {
        if (vfy_variance_ns(s, &vo, nv + np, &nvar) != ANISO_SUCCESS) {
            aniso_error_clear();
            nvar = 0;
        }
        for (k = 0; k < nvar; k++)
            cv[np + k] = R;
    }
    return aniso_sampler_plan(s, o->seed, nv, cv, np + nvar, NULL);
}
