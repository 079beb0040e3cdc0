/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* rng.c: per-(seed, stream) generators (see rng.h). */
#include <config.h>

#include "rng.h"

uint64_t
aniso_rng_mix64(uint64_t x)
{
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

uint64_t
aniso_rng_derive(uint64_t seed, uint64_t stream, uint64_t salt)
{
    /* Mixing between the inputs keeps (s, t) and (t, s) apart. */
    return aniso_rng_mix64(aniso_rng_mix64(aniso_rng_mix64(seed) ^ stream) ^ salt);
}

const gsl_rng_type *
aniso_rng_type(void)
{
    return gsl_rng_mt19937;
}

const char *
aniso_rng_name(void)
{
    return "gsl mt19937, seeded by splitmix64(seed, realization)";
}

void
aniso_rng_reseed(gsl_rng *r, uint64_t seed, uint64_t stream)
{
    uint64_t s = aniso_rng_derive(seed, stream, 0x616e69736fULL);
    /* mt19937 takes an unsigned long seed; 0 would be replaced by GSL's
     * default seed, which would alias two streams. */
    unsigned long ul = (unsigned long) (s ^ (s >> 32));
    if (ul == 0)
        ul = 1;
    gsl_rng_set(r, ul);
}

gsl_rng *
aniso_rng_alloc(uint64_t seed, uint64_t stream)
{
    gsl_rng *r = gsl_rng_alloc(aniso_rng_type());
    if (r)
        aniso_rng_reseed(r, seed, stream);
    return r;
}
