/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/shuffled4d.c: 4-D samplers made of two independent 2-D patterns,
 * (x, y) and (u, v), joined by a uniformly random permutation of the (u, v)
 * points (the "padding" of pbrt's stratified and multi-jittered samplers):
 * stratified2d (2-D jitter), multijitter-shuffled and cmj-shuffled. */
#include <config.h>

#include <stdlib.h>

#include "../core/error.h"
#include "../core/rng.h"
#include "common.h"
#include "samplers.h"

/* The cmj sampler's salt, so that (x, y) of cmj-shuffled is the 2-D cmj
 * pattern of the same seed and realisation; (u, v) takes another. */
#define CMJ_SALT 0x636d6aULL
#define CMJ_UV_SALT 0x636d6a7576ULL

static int
n_ok_square(size_t n, size_t d)
{
    (void) d;
    return aniso_smp_n_power_ok(n, 2);
}

static size_t
n_round_square(size_t n, size_t d)
{
    (void) d;
    return aniso_smp_n_power_round(n, 2);
}

static int
n_ok_mj(size_t n, size_t d)
{
    (void) d;
    return aniso_smp_mj_factor(n, NULL, NULL);
}

static size_t
n_round_mj(size_t n, size_t d)
{
    (void) d;
    return aniso_smp_mj_round(n);
}

static int
stratified2d_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    size_t m = aniso_sampler_iroot(n, 2);
    gsl_rng *r;
    int status;

    (void) d;
    if (m == 0)
        return aniso_error(ANISO_EINVAL, "stratified2d: N = %zu is not a square", n);
    status = aniso_smp_rng_alloc(seed, realization, &r);
    if (status)
        return status;
    aniso_smp_jitter_fill(r, m, 2, out, 4);
    aniso_smp_jitter_fill(r, m, 2, out + 2, 4);
    aniso_smp_shuffle_rows(r, out + 2, n, 4, 2);
    gsl_rng_free(r);
    return ANISO_SUCCESS;
}

static int
multijitter_shuffled_generate(size_t n, size_t d, uint64_t seed, size_t realization,
                              double *out)
{
    size_t m, k;
    uint32_t *scratch;
    gsl_rng *r;
    int status;

    (void) d;
    if (n > ANISO_SMP_MAX_N || !aniso_smp_mj_factor(n, &m, &k))
        return aniso_error(ANISO_EINVAL, "multijitter-shuffled: N = %zu has no m x n "
                           "factorisation with m <= n <= 2m", n);
    scratch = malloc((n + m) * sizeof *scratch);
    if (!scratch)
        return aniso_error(ANISO_ENOMEM, "multijitter-shuffled: out of memory for %zu points",
                           n);
    status = aniso_smp_rng_alloc(seed, realization, &r);
    if (status) {
        free(scratch);
        return status;
    }
    aniso_smp_multijitter_fill(r, m, k, out, 4, scratch);
    aniso_smp_multijitter_fill(r, m, k, out + 2, 4, scratch);
    aniso_smp_shuffle_rows(r, out + 2, n, 4, 2);
    gsl_rng_free(r);
    free(scratch);
    return ANISO_SUCCESS;
}

static int
cmj_shuffled_generate(size_t n, size_t d, uint64_t seed, size_t realization, double *out)
{
    uint32_t pxy = (uint32_t) aniso_rng_derive(seed, (uint64_t) realization, CMJ_SALT);
    uint32_t puv = (uint32_t) aniso_rng_derive(seed, (uint64_t) realization, CMJ_UV_SALT);
    gsl_rng *r;
    int status;

    (void) d;
    if (n > ANISO_SMP_MAX_N)
        return aniso_error(ANISO_EINVAL, "cmj-shuffled: N = %zu is too large", n);
    status = aniso_smp_rng_alloc(seed, realization, &r);
    if (status)
        return status;
    aniso_smp_cmj_fill(n, pxy, out, 4);
    aniso_smp_cmj_fill(n, puv, out + 2, 4);
    aniso_smp_shuffle_rows(r, out + 2, n, 4, 2);
    gsl_rng_free(r);
    return ANISO_SUCCESS;
}

/* Published rates verify checks as O() bounds (proven: 1, empirical: 0). */
static const aniso_sampler_rate rates_stratified2d[] = {
    { "lf", 1, 1, 0, 1,
      "Singh & Jarosz 2017, ACM TOG 36(4):137: XU is decorrelated by the shuffle" },
    { "lf-sheared", 2, 1, 0, 1,
      "Singh & Jarosz 2017, ACM TOG 36(4):137: shear aligns the integrand with XY (sqrt(N) strata)" },
    { NULL, 0, 0, 0, 0, NULL }
};

const aniso_sampler_type aniso_sampler_stratified2d = {
    "stratified2d",
    "4-D: (x, y) and (u, v) independent 2-D jitters on sqrt(N) x sqrt(N) grids, (u, v) "
    "randomly permuted against (x, y)",
    4, 4, 4,
    0,
    "N = m^2 (a perfect square)",
    n_ok_square,
    n_round_square,
    stratified2d_generate,
    "Cook 1986, ACM TOG 5(1):51-72; padded 2-D strata as in Pharr, Jakob & Humphreys, "
    "Physically Based Rendering (StratifiedSampler); Singh & Jarosz 2017",
    ANISO_N_ANY,
    NULL,
    rates_stratified2d,
};

/* Published rates verify checks as O() bounds (proven: 1, empirical: 0). */
static const aniso_sampler_rate rates_multijitter_shuffled[] = {
    { "lf", 1, 1, 0, 1,
      "Singh & Jarosz 2017, ACM TOG 36(4):137: XU is decorrelated by the shuffle" },
    { "lf-sheared", 2, 1, 0, 1,
      "Singh & Jarosz 2017, ACM TOG 36(4):137: shear aligns the integrand with XY (sqrt(N) strata)" },
    { NULL, 0, 0, 0, 0, NULL }
};

const aniso_sampler_type aniso_sampler_multijitter_shuffled = {
    "multijitter-shuffled",
    "4-D: (x, y) and (u, v) independent 2-D multi-jitters, (u, v) randomly permuted "
    "against (x, y)",
    4, 4, 4,
    0,
    "N = m n as for multijitter (m the largest divisor of N not above sqrt(N), n <= 2m)",
    n_ok_mj,
    n_round_mj,
    multijitter_shuffled_generate,
    "Chiu, Shirley & Wang 1994, Graphics Gems IV, pp. 370-374; padded as in "
    "Singh & Jarosz 2017, ACM TOG 36(4):137",
    ANISO_N_ANY,
    NULL,
    rates_multijitter_shuffled,
};

/* Published rates verify checks as O() bounds (proven: 1, empirical: 0). */
static const aniso_sampler_rate rates_cmj_shuffled[] = {
    { "lf", 1, 1, 0, 1,
      "Singh & Jarosz 2017, ACM TOG 36(4):137: XU is decorrelated by the shuffle" },
    { "lf-sheared", 2, 1, 0, 1,
      "Singh & Jarosz 2017, ACM TOG 36(4):137: shear aligns the integrand with XY (sqrt(N) strata)" },
    { NULL, 0, 0, 0, 0, NULL }
};

const aniso_sampler_type aniso_sampler_cmj_shuffled = {
    "cmj-shuffled",
    "4-D: (x, y) and (u, v) independent 2-D correlated multi-jitters, (u, v) randomly "
    "permuted against (x, y)",
    4, 4, 4,
    0,
    "any N >= 1 (as cmj)",
    aniso_smp_n_any_ok,
    aniso_smp_n_any_round,
    cmj_shuffled_generate,
    "Kensler 2013, Pixar Technical Memo 13-01, Listing 6; padded as in "
    "Singh & Jarosz 2017, ACM TOG 36(4):137",
    ANISO_N_SQUARE, /* m x m cells complete only at N = m^2 */
    NULL,
    rates_cmj_shuffled,
};
