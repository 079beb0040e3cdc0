/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* bench_samplers.c: single-threaded speed of every built-in sampler.
 *
 * For each sampler: N = its valid N nearest 2^20 (or the N given as the
 * first argument), in 2-D or, when it has no 2-D, its smallest dimension;
 * one realisation is generated over and over for at least 0.5 s (or the
 * seconds given as the second argument) and the rate printed as a Markdown
 * table row `| name | N | d | Mpts/s |`.
 *
 * Build: gcc -O2 -I. -Isrc bench/bench_samplers.c -Lsrc/.libs -laniso \
 *            $(pkg-config --cflags --libs gsl)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/error.h"
#include "core/numeric.h"
#include "samplers/sampler.h"

int
main(int argc, char **argv)
{
    const aniso_sampler_type *const *types = aniso_sampler_types();
    size_t target = (size_t) 1 << 20, i;
    double min_seconds = 0.5;
    const char *only = NULL;

    if (argc > 1)
        target = strtoul(argv[1], NULL, 0);
    if (argc > 2)
        min_seconds = strtod(argv[2], NULL);
    if (argc > 3)
        only = argv[3];
    if (target < 1)
        target = 1;

    printf("| sampler | N | d | Mpts/s |\n");
    printf("| --- | ---: | ---: | ---: |\n");
    for (i = 0; types[i]; i++) {
        const aniso_sampler_type *t = types[i];
        size_t d, n, reps = 0;
        double *out, t0, elapsed;
        int status = ANISO_SUCCESS;

        if (only && strcmp(only, t->name) != 0)
            continue;
        d = (t->dim_min <= 2 && (t->dim_max == 0 || t->dim_max >= 2)) ? 2 : t->dim_min;
        n = t->n_round(target, d);
        out = malloc(n * d * sizeof *out);
        if (!out) {
            fprintf(stderr, "bench_samplers: out of memory for %s\n", t->name);
            return EXIT_FAILURE;
        }
        /* One untimed run touches the output pages. */
        status = t->generate(n, d, 1, 0, out);
        t0 = aniso_numeric_seconds();
        do {
            if (!status)
                status = t->generate(n, d, 1, 0, out);
            reps++;
            elapsed = aniso_numeric_seconds() - t0;
        } while (!status && elapsed < min_seconds);
        if (status) {
            fprintf(stderr, "bench_samplers: %s: %s\n", t->name, aniso_error_message());
            free(out);
            return EXIT_FAILURE;
        }
        printf("| %s | %zu | %zu | %.1f |\n", t->name, n, d,
               (double) n * (double) reps / elapsed / 1e6);
        fflush(stdout);
        free(out);
    }
    return EXIT_SUCCESS;
}
