/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* rng.h: reproducible random streams.
 *
 * Every realisation r of every computation draws from its own GSL generator
 * seeded from (seed, r) by a strong integer mix, so a result depends only on
 * the seed and the realisation index: not on the thread count, nor on which
 * other realisations were computed.
 */
#ifndef ANISO_RNG_H
#define ANISO_RNG_H

#include <stdint.h>
#include <gsl/gsl_rng.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The GSL generator type aniso uses (mt19937). */
/* A static GSL type; do not free. */
const gsl_rng_type *aniso_rng_type(void);

/* Name of that generator, for provenance records. */
/* A static string; do not free. */
const char *aniso_rng_name(void);

/* A generator for stream `stream` of `seed`; NULL when out of memory.
 * Free with gsl_rng_free(). */
gsl_rng *aniso_rng_alloc(uint64_t seed, uint64_t stream);

/* Reseed an existing generator to stream `stream` of `seed`. */
void aniso_rng_reseed(gsl_rng *r, uint64_t seed, uint64_t stream);

/* A 64-bit value derived from (seed, stream, salt); used to seed hash-based
 * samplers (CMJ, Owen scrambling) reproducibly. */
uint64_t aniso_rng_derive(uint64_t seed, uint64_t stream, uint64_t salt);

/* SplitMix64 finaliser: a bijective 64-bit mix. */
uint64_t aniso_rng_mix64(uint64_t x);

#ifdef __cplusplus
}
#endif

#endif
