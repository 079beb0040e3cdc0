/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* bench_coverage.c: coverage of the variance sweep's 95 % slope interval
 * (issue 20, item 2).
 *
 * For each (sampler, integrand) below and each size (quick: N = 16..1024,
 * R = 64; default: N = 16..4096, R = 256, verify's variance sweeps), SEEDS
 * independent seeds (1..SEEDS, see below) each run one variance sweep (measurement
 * only, no dual-form prediction) and the interval [slope_lo, slope_hi] is
 * checked against the true slope over the same N:
 *  - random: -1 exactly (the variance of random sampling is sigma^2 / N
 *    at every N; the sets are nested across N, the case a correlated
 *    user's sampler makes);
 *  - the others: the slope of one long independent reference sweep over
 *    the same N, seed 1000003, R_ref = 64 R realisations (its own SE is
 *    1/8 of a run's, which moves a 95 % coverage by less than 0.001).
 * Reported per row: the coverage with its binomial sd, the empirical sd of
 * the slope over the seeds against the mean reported slope_se (their
 * ratio should be 1), the mean slope_nu, and how often lack of fit fired.
 *
 * Usage: bench_coverage [SEEDS (200)] [SIZES: quick|default|both (both)]
 *                       [SAMPLER:INTEGRAND (all rows)]
 * The seeds are FIRST..FIRST+SEEDS-1, FIRST from $COVERAGE_FIRST (1).
 * Prints a Markdown section; progress on standard error.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "benchutil.h"
#include "core/error.h"
#include "samplers/sampler.h"
#include "verify/integrand.h"
#include "verify/variance.h"

typedef struct {
    const char *sampler, *integrand;
    int exact;        /* 1: the true slope is -1 (random) */
} row;

static const row rows[] = {
    { "random", "disk", 1 },     { "jitter", "disk", 0 }, { "jitter", "gaussian", 0 },
    { "nrooks", "disk", 0 },     { "nrooks", "step", 0 }, { "cmj", "disk", 0 },
    { "cmj", "gaussian", 0 },
};
#define NROW (sizeof rows / sizeof rows[0])

#define fail(what) bench_fail("bench_coverage", what)

static void
size_options(aniso_variance_options *vo, int quick, size_t R, uint64_t seed)
{
    bench_sweep_options(vo, R);
    vo->n_min = 16;
    vo->n_max = quick ? 1024 : 4096;
    vo->n_ratio = 2.0;
    vo->seed = seed;
    vo->confidence = 0.95;
}

int
main(int argc, char **argv)
{
    size_t seeds = argc > 1 ? (size_t) strtoul(argv[1], NULL, 10) : 200;
    /* COVERAGE_FIRST: the first seed, so that more seeds can be added to a
     * row without rerunning the ones already counted. */
    const char *first_env = getenv("COVERAGE_FIRST");
    uint64_t first = first_env && *first_env ? strtoull(first_env, NULL, 10) : 1;
    const char *which = argc > 2 ? argv[2] : "both", *only = argc > 3 ? argv[3] : NULL;
    int qfirst = strcmp(which, "default") ? 1 : 0, qlast = strcmp(which, "quick") ? 0 : 1;
    double cpu0 = (double) clock() / CLOCKS_PER_SEC, t0 = aniso_numeric_seconds();
    size_t i;
    int quick;
    char load[64];

    bench_loadavg(load, sizeof load);
    printf("## Coverage of the slope interval\n\n");
    printf("`bench_coverage %zu %s`: %zu independent seeds (%llu..%llu) per row, one variance\n"
           "sweep each (measurement only), 95 %% interval slope -+ t_{slope_nu} slope_se\n"
           "(slope_se the jackknife over realisations, src/verify/variance.h).  quick: N =\n"
           "16..1024, R = 64; default: N = 16..4096, R = 256 (verify's variance sweeps).\n"
           "True slope: -1 for random (theory: sigma^2 / N exactly); otherwise the slope\n"
           "of one independent reference sweep over the same N with 64 R realisations\n"
           "(seed 1000003).  sd/se: the slopes' sd over the seeds over the mean slope_se\n"
           "(1 when the SE is right); coverage sd = sqrt(0.95 0.05 / seeds).\n\n",
           seeds, which, seeds, (unsigned long long) first,
           (unsigned long long) (first + seeds - 1));
    printf("| sampler | integrand | sizes | true slope | coverage | sd/se | mean se | "
           "mean nu | lack of fit |\n|---|---|---|---|---|---|---|---|---|\n");
    fflush(stdout);
    for (quick = qfirst; quick >= qlast; quick--) {
        size_t R = quick ? 64 : 256;
        for (i = 0; i < NROW; i++) {
            aniso_sampler *s;
            aniso_integrand *f;
            aniso_integrand_params ip;
            aniso_variance_options vo;
            aniso_variance_result *vr = NULL;
            long dir[2] = { 1, 0 };
            double truth, sum = 0, sum2 = 0, sse = 0, snu = 0;
            size_t covered = 0, lof = 0, covered_lof = 0, k;
            uint64_t seed;
            char name[64];

            snprintf(name, sizeof name, "%s:%s", rows[i].sampler, rows[i].integrand);
            if (only && strcmp(only, name))
                continue;
            aniso_integrand_params_default(&ip);
            ip.direction = dir;
            ip.direction_len = 2;
            if (aniso_sampler_alloc(rows[i].sampler, 2, &s))
                return fail(rows[i].sampler);
            if (aniso_integrand_alloc(rows[i].integrand, &ip, &f))
                return fail(rows[i].integrand);
            if (rows[i].exact)
                truth = -1.0;
            else {
                size_options(&vo, quick, 64 * R, 1000003);
                if (aniso_variance_sweep(s, f, &vo, &vr))
                    return fail("reference sweep");
                truth = vr->fit.slope;
                aniso_variance_result_free(vr);
            }
            for (seed = first; seed < first + seeds; seed++) {
                size_options(&vo, quick, R, seed);
                if (aniso_variance_sweep(s, f, &vo, &vr))
                    return fail("variance sweep");
                sum += vr->fit.slope;
                sum2 += vr->fit.slope * vr->fit.slope;
                sse += vr->fit.slope_se;
                snu += vr->fit.slope_nu;
                covered += vr->fit.slope_lo <= truth && truth <= vr->fit.slope_hi;
                lof += vr->fit.lack_of_fit;
                covered_lof += vr->fit.lack_of_fit && vr->fit.slope_lo <= truth
                               && truth <= vr->fit.slope_hi;
                aniso_variance_result_free(vr);
            }
            k = seeds;
            {
                double mean = sum / (double) k;
                double sd = sqrt((sum2 - (double) k * mean * mean) / (double) (k - 1));
                printf("| %s | %s | %s | %.4f | %.3f +- %.3f | %.2f | %.4f | %.0f | %zu/%zu |\n",
                       rows[i].sampler, rows[i].integrand, quick ? "quick" : "default", truth,
                       (double) covered / (double) k, sqrt(0.95 * 0.05 / (double) k),
                       sd / (sse / (double) k), sse / (double) k, snu / (double) k, lof, k);
                fflush(stdout);
            }
            /* Where the misses are: the widened intervals of the sweeps whose
             * lack of fit fired against the others (the widening's effect). */
            fprintf(stderr, "bench_coverage: %s %s %s: covered %zu/%zu without lack of fit, "
                    "%zu/%zu with it\n", rows[i].sampler, rows[i].integrand,
                    quick ? "quick" : "default", covered - covered_lof, k - lof, covered_lof, lof);
            fprintf(stderr, "bench_coverage: %s %s %s done, %.0f s\n", rows[i].sampler,
                    rows[i].integrand, quick ? "quick" : "default", aniso_numeric_seconds() - t0);
            aniso_sampler_free(s);
            aniso_integrand_free(f);
        }
    }
    printf("\nCPU %.0f s, wall %.0f s (load average at the start %s).\n",
           (double) clock() / CLOCKS_PER_SEC - cpu0, aniso_numeric_seconds() - t0, load);
    return 0;
}
