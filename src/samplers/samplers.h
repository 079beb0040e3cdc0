/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/samplers.h: the built-in sampler types (internal).
 * Each is defined in its own file in this folder and listed, in this
 * order, in the registry in ../sampler.c. */
#ifndef ANISO_SAMPLERS_SAMPLERS_H
#define ANISO_SAMPLERS_SAMPLERS_H

#include "sampler.h"

extern const aniso_sampler_type aniso_sampler_random;
extern const aniso_sampler_type aniso_sampler_regular;
extern const aniso_sampler_type aniso_sampler_jitter;
extern const aniso_sampler_type aniso_sampler_nrooks;
extern const aniso_sampler_type aniso_sampler_multijitter;
extern const aniso_sampler_type aniso_sampler_cmj;
extern const aniso_sampler_type aniso_sampler_sobol;
extern const aniso_sampler_type aniso_sampler_sobol_owen;
extern const aniso_sampler_type aniso_sampler_halton;
extern const aniso_sampler_type aniso_sampler_halton_scrambled;
extern const aniso_sampler_type aniso_sampler_stratified4d;
extern const aniso_sampler_type aniso_sampler_stratified2d;
extern const aniso_sampler_type aniso_sampler_multijitter_shuffled;
extern const aniso_sampler_type aniso_sampler_cmj_shuffled;

#endif
