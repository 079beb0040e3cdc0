/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* bench_variance.c: wall-clock time of a variance sweep.
 *
 * Prints a Markdown section: one sampler (jitter, or the first argument)
 * on the disk in 2-D over N = 16 .. 65536 (the sampler's valid N nearest
 * the powers of two) with 1000 realisations each (or the second argument),
 * without the O(N^2) prediction -- the goal is under 30 s on this
 * machine's 2 cores -- then, separately, the cost of the dual-form
 * prediction per point set, and the whole default sweep with prediction
 * (as `aniso variance` runs it).
 *
 * Build: gcc -O2 -fopenmp -I. -Isrc bench/bench_variance.c -Lsrc/.libs -laniso \
 *            $(pkg-config --cflags --libs gsl)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "benchutil.h"
#include "core/error.h"
#include "verify/integrand.h"
#include "samplers/sampler.h"
#include "verify/variance.h"

#define fail(what) bench_fail("bench_variance", what)

int
main(int argc, char **argv)
{
    const char *sname = argc > 1 ? argv[1] : "jitter";
    size_t R = argc > 2 ? strtoul(argv[2], NULL, 0) : 1000, i, k;
    const char *inames[2] = { "disk", "gaussian" };
    size_t pn[3] = { 256, 1024, 4096 };
    aniso_integrand *f = NULL;
    aniso_sampler *s = NULL;
    aniso_variance_options o;
    aniso_variance_result *r = NULL;
    double t0, t, threads = 1;

#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    if (R < 2)
        R = 2;
    if (aniso_integrand_alloc("disk", NULL, &f))
        return fail("disk");
    if (aniso_sampler_alloc(sname, 2, &s))
        return fail(sname);

    printf("## Variance sweep (`aniso variance`)\n\n");
    printf("%s on the disk (R = 1/4), 2-D, N = 16 .. 65536 (ratio 2), %zu realisations\n"
           "per N, Cranley-Patterson shifted, %g OpenMP threads; measurement only (no\n"
           "O(N^2) prediction).  Goal: under 30 s wall-clock.\n\n", sname, R, threads);
    bench_sweep_options(&o, R);
    t0 = aniso_numeric_seconds();
    if (aniso_variance_sweep(s, f, &o, &r))
        return fail("sweep");
    t = aniso_numeric_seconds() - t0;
    printf("| N | variance | seconds |\n| ---: | ---: | ---: |\n");
    for (i = 0; i < r->count; i++)
        printf("| %zu | %.4e | %.3f |\n", r->points[i].n, r->points[i].variance,
               r->points[i].seconds_measure);
    {
        double pts = 0.0;
        for (i = 0; i < r->count; i++)
            pts += (double) r->points[i].n;
        printf("\n- total: **%.2f s wall-clock** (%s the 30 s goal); %.1f M points generated "
               "and evaluated per second\n", t, t < 30.0 ? "meets" : "misses",
               pts * (double) R / t / 1e6);
    }
    printf("- fitted slope: %.4f [%.4f, %.4f] (95 %%)\n\n", r->fit.slope, r->fit.slope_lo,
           r->fit.slope_hi);
    aniso_variance_result_free(r);
    r = NULL;

    printf("Dual-form prediction N^-2 sum_{j,k} A(x_j - x_k) - I^2: seconds per point set\n"
           "(N (N - 1) / 2 autocorrelation evaluations, threaded over rows).\n\n");
    printf("| integrand | N | seconds per set | M pairs/s |\n| --- | ---: | ---: | ---: |\n");
    for (k = 0; k < 2; k++) {
        aniso_integrand *g = NULL;
        aniso_sampler *j = NULL;
        if (aniso_integrand_alloc(inames[k], NULL, &g))
            return fail(inames[k]);
        if (aniso_sampler_alloc("jitter", 2, &j))
            return fail("jitter");
        for (i = 0; i < 3; i++) {
            aniso_pointset *ps = NULL;
            double v, pairs = 0.5 * (double) pn[i] * (double) (pn[i] - 1);
            size_t reps = 0;
            if (aniso_sampler_generate(j, pn[i], 1, 1, &ps))
                return fail("generate");
            t0 = aniso_numeric_seconds();
            do {
                if (aniso_variance_dual_form(aniso_pointset_const_data(ps, 0), pn[i], g, &v))
                    return fail("dual form");
                reps++;
                t = aniso_numeric_seconds() - t0;
            } while (t < 0.5);
            printf("| %s | %zu | %.4f | %.1f |\n", inames[k], pn[i], t / (double) reps,
                   pairs * (double) reps / t / 1e6);
            aniso_pointset_free(ps);
        }
        aniso_sampler_free(j);
        aniso_integrand_free(g);
    }

    aniso_variance_options_default(&o);
    o.realizations = R;
    t0 = aniso_numeric_seconds();
    if (aniso_variance_sweep(s, f, &o, &r))
        return fail("sweep");
    t = aniso_numeric_seconds() - t0;
    {
        double tp = 0.0;
        for (i = 0; i < r->count; i++)
            tp += r->points[i].seconds_predict;
        printf("\nDefault sweep with prediction (N <= %zu, %zu sets per N): **%.2f s** "
               "wall-clock, of which prediction %.2f s.\n", o.predict_max_n,
               o.predict_realizations, t, tp);
    }
    aniso_variance_result_free(r);
    aniso_sampler_free(s);
    aniso_integrand_free(f);
    return EXIT_SUCCESS;
}
