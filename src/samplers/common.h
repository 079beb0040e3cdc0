/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/common.h: helpers shared by the built-in samplers (internal).
 *
 * Random numbers: every randomised sampler draws from one GSL generator per
 * realisation (aniso_rng_alloc(seed, realization)) or hashes a seed derived
 * from (seed, realization), so a realisation depends on nothing else.
 *
 * Strata: a coordinate (c + u)/n with c an integer stratum and u uniform in
 * [0,1) is computed by aniso_smp_stratum(), which guarantees that the double
 * returned lies in [c/n, (c+1)/n) as a real number, so that stratification
 * survives rounding (and the value is always below 1).
 */
#ifndef ANISO_SAMPLERS_COMMON_H
#define ANISO_SAMPLERS_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include <gsl/gsl_rng.h>

/* The largest double below 1. */
#define ANISO_SMP_BELOW_ONE 0x1.fffffffffffffp-1

/* Largest N a sampler makes (as sampler.c's MAX_N); beyond it index types
 * and tables would overflow. */
#define ANISO_SMP_MAX_N ((size_t) 1 << 30)

/* ---- random numbers --------------------------------------------------- */

/* The generator of realisation r; ANISO_ENOMEM (with a message) on failure. */
int aniso_smp_rng_alloc(uint64_t seed, size_t realization, gsl_rng **out);

/* Uniform integer in [0, n), n >= 1, unbiased (Lemire's multiply-and-reject
 * on 32-bit outputs, gsl_rng_uniform_int for other generators). */
uint32_t aniso_smp_uniform_int(gsl_rng *r, uint32_t n);

/* a[0..n-1] = a uniformly random permutation of 0..n-1 (inside-out
 * Fisher-Yates). */
void aniso_smp_random_perm(gsl_rng *r, uint32_t *a, size_t n);

/* Apply a uniformly random permutation to the n rows of `cols` columns
 * starting at out (row stride `stride` doubles), in place. */
void aniso_smp_shuffle_rows(gsl_rng *r, double *out, size_t n, size_t stride, size_t cols);

/* ---- strata ------------------------------------------------------------- */

/* The slow path of aniso_smp_stratum: move x by ulps until
 * c <= x * n < c + 1 holds exactly. */
double aniso_smp_stratum_fix(double x, size_t c, size_t n);

/* (c + u) / n for a stratum c < n and u in [0,1), inv_n = 1.0 / n. */
static inline double
aniso_smp_stratum(size_t c, double u, size_t n, double inv_n)
{
    double x = ((double) c + u) * inv_n;
    /* Rounding can only cross a stratum edge when u is within about
     * n * 2^-52 of 0 or 1; n <= 2^30 leaves 2^-22, and 2^-16 is ample. */
    if (u < 0x1p-16 || u > 1.0 - 0x1p-16)
        x = aniso_smp_stratum_fix(x, c, n);
    return x;
}

/* ---- N rules -------------------------------------------------------------- */

int aniso_smp_n_any_ok(size_t n, size_t d);
size_t aniso_smp_n_any_round(size_t n, size_t d);

/* N = m^d. */
int aniso_smp_n_power_ok(size_t n, size_t d);
size_t aniso_smp_n_power_round(size_t n, size_t d);

/* m^k, saturating at SIZE_MAX. */
size_t aniso_smp_ipow(size_t m, size_t k);

/* The multi-jitter factorisation of n: m = the largest divisor of n with
 * m <= sqrt(n), k = n / m.  Returns 1 (and sets *m, *k when not NULL) when
 * k <= 2 m, else 0. */
int aniso_smp_mj_factor(size_t n, size_t *m, size_t *k);

/* floor(sqrt(n)), exactly. */
size_t aniso_smp_isqrt(size_t n);

/* The valid multi-jitter N nearest to n (ties upward). */
size_t aniso_smp_mj_round(size_t n);

/* ---- shared 2-D constructions ---------------------------------------------- */

/* d-dimensional jitter on an m^d grid (n = m^d points): point k lies in the
 * cell whose coordinates are the base-m digits of k, coordinate 0 fastest.
 * Writes coordinates 0..d-1 of each point at out[k * stride + j]. */
void aniso_smp_jitter_fill(gsl_rng *r, size_t m, size_t d, double *out, size_t stride);

/* Chiu-Shirley-Wang multi-jitter, m columns by k rows (n = m k points), with
 * independent per-column x and per-row y shuffles.  scratch holds n + m
 * uint32_t. */
void aniso_smp_multijitter_fill(gsl_rng *r, size_t m, size_t k, double *out, size_t stride,
                                uint32_t *scratch);

/* Kensler's correlated multi-jitter (Listing 6, aspect 1) of n points for
 * pattern p. */
void aniso_smp_cmj_fill(size_t n, uint32_t p, double *out, size_t stride);

/* Kensler's hashed permutation of {0..l-1} and hashed uniform (CMJ memo). */
static inline uint32_t
aniso_smp_cmj_permute(uint32_t i, uint32_t l, uint32_t p)
{
    uint32_t w = l - 1;

    if (l <= 1)
        return 0;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    do {
        i ^= p;
        i *= 0xe170893dU;
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i *= 0x0929eb3fU;
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i *= 1U | p >> 27;
        i *= 0x6935fa69U;
        i ^= (i & w) >> 11;
        i *= 0x74dcb303U;
        i ^= (i & w) >> 2;
        i *= 0x9e501cc3U;
        i ^= (i & w) >> 2;
        i *= 0xc860a3dfU;
        i &= w;
        i ^= i >> 5;
    } while (i >= l);
    return (l & w) == 0 ? (i + p) & w : (i + p) % l;
}

static inline double
aniso_smp_cmj_randfloat(uint32_t i, uint32_t p)
{
    i ^= p;
    i ^= i >> 17;
    i ^= i >> 10;
    i *= 0xb36534e5U;
    i ^= i >> 12;
    i ^= i >> 21;
    i *= 0x93fc4795U;
    i ^= 0xdf6e307fU;
    i ^= i >> 17;
    i *= 1U | p >> 18;
    /* 2^32 + 512 keeps the result below 1. */
    return (double) i * (1.0 / 4294967808.0);
}

/* ---- Sobol --------------------------------------------------------------- */

/* Dimensions with direction numbers (van der Corput plus Joe-Kuo 2..64). */
#define ANISO_SMP_SOBOL_DIMS 64

/* The left-aligned direction numbers V_1..V_32 (v[0..31]) of Sobol
 * dimension dim, 0-based (0 is van der Corput). */
void aniso_smp_sobol_directions(size_t dim, uint32_t v[32]);

/* The Joe-Kuo row of dimension dim (1-based rows: dim >= 1 is file row
 * d = dim + 1): degree s, coefficients a, initial m_1..m_s.  0 for dim 0 or
 * out of range. */
int aniso_smp_sobol_poly(size_t dim, unsigned *s, unsigned *a, const unsigned short **m);

#endif
