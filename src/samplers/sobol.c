/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/sobol.c: the Sobol sequence (Joe-Kuo direction numbers, natural
 * order from index 0) and its Owen (nested uniform) scrambling. */
#include <config.h>

#include <stdlib.h>

#include "../core/error.h"
#include "../core/rng.h"
#include "common.h"
#include "samplers.h"

/* 2^-32: a 32-bit Sobol integer v is the point v 2^-32, exactly. */
#define TWO_M32 (1.0 / 4294967296.0)

/* Prefix XORs of the direction numbers: p[c] = V_1 ^ ... ^ V_(c+1).  Going
 * from index i to i + 1 clears the c trailing ones of i and sets the next
 * bit, so x(i + 1) = x(i) ^ p[c] with c = ctz(~i): natural order at the
 * cost of Gray-code order. */
static void
sobol_prefix(size_t dim, uint32_t p[32])
{
    uint32_t v[32], acc = 0;
    int c;

    aniso_smp_sobol_directions(dim, v);
    for (c = 0; c < 32; c++)
        p[c] = acc ^= v[c];
}

static inline int
trailing_ones(uint32_t i)
{
    return i == 0xffffffffU ? 32 : __builtin_ctz(~i);
}

static int
sobol_check(const char *name, size_t n, size_t d)
{
    if (d < 1 || d > ANISO_SMP_SOBOL_DIMS)
        return aniso_error(ANISO_ENOTSUP, "%s: %zu dimensions (1 to %d available)", name, d,
                           ANISO_SMP_SOBOL_DIMS);
    if (n > ((size_t) 1 << 31))
        return aniso_error(ANISO_EINVAL, "%s: N = %zu exceeds 2^31", name, n);
    return ANISO_SUCCESS;
}

static int
sobol_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    uint32_t p[ANISO_SMP_SOBOL_DIMS][32];
    size_t j, i;
    int status = sobol_check("sobol", n, d);

    (void) seed;
    (void) realization;
    if (status)
        return status;
    for (j = 0; j < d; j++)
        sobol_prefix(j, p[j]);
    if (d == 2) {
        uint32_t x0 = 0, x1 = 0;
        for (i = 0; i < n; i++) {
            int c = trailing_ones((uint32_t) i);
            out[2 * i] = (double) x0 * TWO_M32;
            out[2 * i + 1] = (double) x1 * TWO_M32;
            x0 ^= p[0][c & 31];
            x1 ^= p[1][c & 31];
        }
        return ANISO_SUCCESS;
    }
    for (j = 0; j < d; j++) {
        uint32_t x = 0;
        for (i = 0; i < n; i++) {
            out[i * d + j] = (double) x * TWO_M32;
            x ^= p[j][trailing_ones((uint32_t) i) & 31];
        }
    }
    return ANISO_SUCCESS;
}

/* ---- Owen scrambling ------------------------------------------------------
 *
 * A nested uniform scramble flips output bit k+1 (counting from the most
 * significant, k = 0..31) by a random bit attached to the node of the binary
 * tree given by the k leading input bits.  Here the node (k, prefix) draws
 * its bit from the top of node_hash(seed_dim, k, prefix), so the scramble is
 * exact (one independent bit per node, up to the quality of the hash).
 *
 * With N points and L = ceil(log2 N), the first N points of any Sobol
 * dimension have distinct L-bit prefixes (each dimension is a
 * (0,1)-sequence).  Below depth L every node holds at most one point, and
 * the flips of its subtree are then just independent bits of that point: we
 * take them all from node (L, prefix)'s hash.  Above, the map from L-bit
 * input prefixes to L-bit output prefixes is tabulated level by level, one
 * hash per node, about N hashes in all; each point then costs one table
 * look-up.  For L > TABLE_BITS the table covers the top TABLE_BITS levels
 * and the remaining levels are hashed per point. */

#define OWEN_TABLE_BITS 22

static inline uint64_t
node_hash(uint64_t seed, unsigned k, uint32_t prefix)
{
    uint64_t x = seed ^ (((uint64_t) k << 32 | prefix) * 0x9e3779b97f4a7c15ULL);
    /* A strong 64-bit finaliser (murmur3's fmix64). */
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdULL;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ULL;
    x ^= x >> 33;
    return x;
}

/* Tabulate levels 0..bits-1: t[prefix] = scrambled prefix (bits bits). */
static void
owen_table(uint64_t seed, unsigned bits, uint32_t *t)
{
    unsigned k;
    uint32_t q;

    t[0] = 0;
    for (k = 0; k < bits; k++) {
        /* Descending, so that t[q] is read before t[2q], t[2q+1] are
         * written over it. */
        for (q = (uint32_t) 1 << k; q-- > 0;) {
            uint32_t o = t[q] << 1;
            uint32_t f = (uint32_t) (node_hash(seed, k, q) >> 63);
            t[2 * q] = o | f;
            t[2 * q + 1] = o | (f ^ 1U);
        }
    }
}

static int
sobol_owen_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    unsigned L = 0, tb;
    uint32_t *t, p[32];
    size_t j, i;
    int status = sobol_check("sobol-owen", n, d);

    if (status)
        return status;
    while (((size_t) 1 << L) < n)
        L++;
    tb = L < OWEN_TABLE_BITS ? L : OWEN_TABLE_BITS;
    t = malloc(((size_t) 1 << tb) * sizeof *t);
    if (!t)
        return aniso_error(ANISO_ENOMEM, "sobol-owen: out of memory for %zu points", n);

    for (j = 0; j < d; j++) {
        uint64_t sd = aniso_rng_derive(seed, (uint64_t) realization, (uint64_t) j);
        uint32_t x = 0;

        sobol_prefix(j, p);
        owen_table(sd, tb, t);
        if (tb == L) {
            /* Fold the bits below depth L into the table. */
            uint32_t q, count = (uint32_t) 1 << L;
            uint32_t low = L ? ((uint32_t) 1 << (32 - L)) - 1 : 0xffffffffU;
            for (q = 0; q < count; q++) {
                uint32_t tail = (uint32_t) (node_hash(sd, L, q) >> 32) & low;
                t[q] = (L ? t[q] << (32 - L) : 0) | tail;
            }
            for (i = 0; i < n; i++) {
                uint32_t v = L ? t[x >> (32 - L)] ^ (x & low) : t[0] ^ x;
                out[i * d + j] = (double) v * TWO_M32;
                x ^= p[trailing_ones((uint32_t) i) & 31];
            }
        } else {
            uint32_t low = ((uint32_t) 1 << (32 - L)) - 1;
            for (i = 0; i < n; i++) {
                uint32_t o = t[x >> (32 - tb)], v;
                unsigned k;
                for (k = tb; k < L; k++) {
                    uint32_t f = (uint32_t) (node_hash(sd, k, x >> (32 - k)) >> 63);
                    o = o << 1 | (((x >> (31 - k)) & 1U) ^ f);
                }
                v = (o << (32 - L)) | ((uint32_t) (node_hash(sd, L, x >> (32 - L)) >> 32) & low);
                out[i * d + j] = (double) (v ^ (x & low)) * TWO_M32;
                x ^= p[trailing_ones((uint32_t) i) & 31];
            }
        }
    }
    free(t);
    return ANISO_SUCCESS;
}

const aniso_sampler_type aniso_sampler_sobol = {
    "sobol",
    "Sobol sequence, Joe-Kuo direction numbers, natural order from index 0 (the origin)",
    1, ANISO_SMP_SOBOL_DIMS, 2,
    1,
    "any N (nets at N = 2^k)",
    aniso_smp_n_any_ok,
    aniso_smp_n_any_round,
    sobol_generate,
    "Sobol 1967, USSR Comput. Math. Math. Phys. 7(4):86-112; direction numbers of "
    "Joe & Kuo 2008, SIAM J. Sci. Comput. 30(5):2635-2654 (new-joe-kuo-6.21201)",
    ANISO_N_ANY,
    NULL,
    NULL,
};

/* Published rates verify checks as O() bounds (proven: 1, empirical: 0). */
static const aniso_sampler_rate rates_sobol_owen[] = {
    { "disk", 3, 2, 0, 0,
      "empirical for scrambled nets with edges (He & Wang 2015: about N^-(1+1/(2d-1)))" },
    { "gaussian", 3, 1, 1, 1,
      "Owen 1997, Scrambled net variance for integrals of smooth functions, Ann. Stat. 25(4): N^-3 (log N)^(d-1)" },
    { NULL, 0, 0, 0, 0, NULL }
};

const aniso_sampler_type aniso_sampler_sobol_owen = {
    "sobol-owen",
    "Owen-scrambled Sobol (exact nested uniform scramble by per-node hashing)",
    1, ANISO_SMP_SOBOL_DIMS, 2,
    0,
    "any N (nets at N = 2^k)",
    aniso_smp_n_any_ok,
    aniso_smp_n_any_round,
    sobol_owen_generate,
    "Owen 1995, Randomly permuted (t,m,s)-nets and (t,s)-sequences, LNS 106:299-317; "
    "hashed per-node scrambling as in Burley 2020, JCGT 9(4); Joe-Kuo 2008 directions",
    ANISO_N_ANY,
    NULL,
    rates_sobol_owen,
};
