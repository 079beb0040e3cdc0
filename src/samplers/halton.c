/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/halton.c: the Halton sequence, plain and with random digit
 * permutations. */
#include <config.h>

#include <stdlib.h>

#include "../core/error.h"
#include "common.h"
#include "samplers.h"

#define HALTON_DIMS 64

/* The first 64 primes: the bases of dimensions 0..63. */
static const unsigned primes[HALTON_DIMS] = {
    2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53,
    59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131,
    137, 139, 149, 151, 157, 163, 167, 173, 179, 181, 191, 193, 197, 199, 211, 223,
    227, 229, 233, 239, 241, 251, 257, 263, 269, 271, 277, 281, 283, 293, 307, 311,
};

/* Digits kept per base: the most with b^K <= 2^53, so that the scaled
 * radical inverse V = sum_k sigma_k(d_k) b^(K-1-k) is an exact integer
 * below 2^53 and x = V / b^K is correctly rounded (phi_3(5) is the double
 * nearest 7/9). */
#define MAX_DIGITS 53
/* Largest b K over the bases above (b = 311: K = 6). */
#define MAX_PERM 2048
/* Low digits of the index are looked up in a table of at most this size. */
#define LOW_TABLE 4096

/* K for base b: the most digits with b^K <= 2^53. */
static unsigned
digits_for(unsigned b, uint64_t *bk)
{
    uint64_t B = 1;
    unsigned K = 0;

    while (B <= ((uint64_t) 1 << 53) / b) {
        B *= b;
        K++;
    }
    if (bk)
        *bk = B;
    return K;
}

/* Radical inverses of n = 0..count-1 in base b into out[n * stride], with
 * digit permutations perm[k * b + digit] (NULL for the identity). */
static void
halton_dim(unsigned b, const uint32_t *perm, size_t count, double *out, size_t stride,
           uint64_t *low_table)
{
    uint64_t w[MAX_DIGITS];  /* w[k] = b^(K-1-k) */
    uint64_t B, tsize = 1, lo;
    unsigned K = digits_for(b, &B), t, k;
    size_t limit = count < LOW_TABLE ? count : LOW_TABLE, i, hi;
    double Bd = (double) B;

    for (k = 0; k < K; k++) {
        uint64_t p = 1;
        unsigned e;
        for (e = 0; e + 1 + k < K; e++)
            p *= b;
        w[k] = p;
    }
    /* t low digits, b^t <= max(b, limit). */
    for (t = 1, tsize = b; t < K && tsize * b <= limit; t++)
        tsize *= b;
    for (lo = 0; lo < tsize; lo++) {
        uint64_t v = 0, r = lo;
        for (k = 0; k < t; k++, r /= b)
            v += (uint64_t) (perm ? perm[k * b + r % b] : r % b) * w[k];
        low_table[lo] = v;
    }
    for (hi = 0, i = 0; i < count; hi++) {
        uint64_t vh = 0, r = hi;
        size_t end = i + tsize < count ? i + (size_t) tsize : count;
        for (k = t; k < K; k++, r /= b) {
            uint64_t digit = r % b;
            if (perm)
                vh += (uint64_t) perm[k * b + digit] * w[k];
            else if (digit)
                vh += digit * w[k];
            else if (r == 0)
                break;
        }
        for (lo = 0; i < end; i++, lo++) {
            double x = (double) (vh + low_table[lo]) / Bd;
            out[i * stride] = x < 1.0 ? x : ANISO_SMP_BELOW_ONE;
        }
    }
}

static int
halton_run(size_t n, size_t d, uint64_t seed, size_t realization, double *out, int scrambled)
{
    uint64_t *low_table;
    uint32_t *perm = NULL;
    gsl_rng *r = NULL;
    size_t j;
    int status = ANISO_SUCCESS;

    if (d < 1 || d > HALTON_DIMS)
        return aniso_error(ANISO_ENOTSUP, "halton: %zu dimensions (1 to %d available)", d,
                           HALTON_DIMS);
    low_table = malloc(LOW_TABLE * sizeof *low_table);
    if (scrambled)
        perm = malloc(MAX_PERM * sizeof *perm);
    if (!low_table || (scrambled && !perm)) {
        free(low_table);
        free(perm);
        return aniso_error(ANISO_ENOMEM, "halton: out of memory");
    }
    if (scrambled) {
        status = aniso_smp_rng_alloc(seed, realization, &r);
        if (status) {
            free(low_table);
            free(perm);
            return status;
        }
    }
    for (j = 0; j < d; j++) {
        unsigned b = primes[j], K = digits_for(b, NULL), k;
        if (scrambled) {
            /* One permutation of the digits per digit position; K b <=
             * MAX_PERM for every base in the table. */
            if ((size_t) K * b > MAX_PERM) {
                status = aniso_error(ANISO_EFAILED, "halton: base %u needs %zu permutation "
                                     "entries", b, (size_t) K * b);
                break;
            }
            for (k = 0; k < K; k++)
                aniso_smp_random_perm(r, perm + (size_t) k * b, b);
        }
        halton_dim(b, perm, n, out + j, d, low_table);
    }
    if (r)
        gsl_rng_free(r);
    free(low_table);
    free(perm);
    return status;
}

static int
halton_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    return halton_run(n, d, seed, realization, out, 0);
}

static int
halton_scrambled_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    return halton_run(n, d, seed, realization, out, 1);
}

const aniso_sampler_type aniso_sampler_halton = {
    "halton",
    "Halton sequence, the first d primes as bases, from index 0 (the origin)",
    1, HALTON_DIMS, 2,
    1,
    "any N >= 1",
    aniso_smp_n_any_ok,
    aniso_smp_n_any_round,
    halton_generate,
    "Halton 1960, On the efficiency of certain quasi-random sequences of points in "
    "evaluating multi-dimensional integrals, Numer. Math. 2:84-90",
    ANISO_N_ANY,
    NULL,
    NULL,
};

const aniso_sampler_type aniso_sampler_halton_scrambled = {
    "halton-scrambled",
    "Halton with one random permutation of the digits per dimension and digit position",
    1, HALTON_DIMS, 2,
    0,
    "any N >= 1",
    aniso_smp_n_any_ok,
    aniso_smp_n_any_round,
    halton_scrambled_generate,
    "Halton 1960, Numer. Math. 2:84-90, with random digit permutations (Braaten & Weller "
    "1979, J. Comput. Phys. 33:249-258; pbrt-v4 ScrambledRadicalInverse)",
    ANISO_N_ANY,
    NULL,
    NULL,
};
