/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* bench_theory.c: how long `aniso prove` takes over proofs/ (goal: under
 * 30 s CPU in all, issue 12; int() confirmed at two precisions and the
 * asymptotic sweeps moved out cost about twice the old 7 s), and one 60-digit integral; prints a Markdown section for
 * doc/benchmarks.md. */
#include <config.h>

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mpfr.h>

#include "core/error.h"
#include "core/numeric.h"
#include "theory/prove.h"
#include "theory/quad.h"

#ifndef PROOFS_DIR
#define PROOFS_DIR "proofs"
#endif

static int
cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *) a, *(char *const *) b);
}

static int
f_log(mpfr_t y, const mpfr_t x, void *p)
{
    (void) p;
    mpfr_log(y, x, MPFR_RNDN);
    return ANISO_SUCCESS;
}

int
main(void)
{
    DIR *d = opendir(PROOFS_DIR);
    struct dirent *e;
    char *names[256];
    size_t n = 0, i, steps = 0, failed = 0;
    double cpu_total = 0, wall_total = 0;
    int status = 0;

    printf("## Theory: `aniso prove` and the MPFR quadrature\n\n");
    if (!d) {
        printf("(no proofs directory %s)\n", PROOFS_DIR);
        return 1;
    }
    while ((e = readdir(d)) && n < 256) {
        size_t len = strlen(e->d_name);
        if (len > 6 && strcmp(e->d_name + len - 6, ".claim") == 0)
            names[n++] = strdup(e->d_name);
    }
    closedir(d);
    qsort(names, n, sizeof *names, cmp_str);
    printf("Every claim file of proofs/ checked by the library (`aniso prove` does the\n"
           "same); CPU seconds (goal: under 30 s in all).\n\n");
    printf("| file | steps | failed | CPU s | wall s |\n| --- | ---: | ---: | ---: | ---: |\n");
    for (i = 0; i < n; i++) {
        char path[4096];
        aniso_prove_table *t = aniso_prove_table_alloc();
        clock_t c0 = clock();
        double w0 = aniso_numeric_seconds(), cs, ws;
        int st;
        snprintf(path, sizeof path, "%s/%s", PROOFS_DIR, names[i]);
        st = aniso_prove_file(t, path);
        cs = (double) (clock() - c0) / CLOCKS_PER_SEC;
        ws = aniso_numeric_seconds() - w0;
        cpu_total += cs;
        wall_total += ws;
        if (st) {
            printf("| %s | error: %s | | | |\n", names[i], aniso_error_message());
            status = 1;
        } else {
            printf("| %s | %zu | %zu | %.2f | %.2f |\n", names[i], aniso_prove_table_size(t),
                   aniso_prove_table_failures(t), cs, ws);
            steps += aniso_prove_table_size(t);
            failed += aniso_prove_table_failures(t);
        }
        aniso_prove_table_free(t);
        free(names[i]);
    }
    printf("| **all %zu files** | %zu | %zu | **%.2f** | %.2f |\n\n", n, steps, failed,
           cpu_total, wall_total);
    printf("Goal under 30 s CPU: %s.\n\n", cpu_total < 30 ? "met" : "NOT met");

    /* 60-digit integrals at 256 bits */
    {
        aniso_quad_options o;
        aniso_quad_result r;
        mpfr_t mu, lo, hi;
        clock_t c0;
        double c1, c2;
        char buf[96];
        aniso_quad_options_default(&o);
        o.epsrel = 1e-60;
        o.prec = 256;
        aniso_quad_result_init(&r);
        mpfr_inits2(64, mu, lo, hi, (mpfr_ptr) 0);
        printf("| 60-digit integral (256 bits) | value | passes | nodes | CPU s |\n"
               "| --- | --- | ---: | ---: | ---: |\n");
        c0 = clock();
        if (aniso_quad_integrate_d(f_log, NULL, 0, 1, 0, NULL, &o, NULL, &r))
            status = 1;
        c1 = (double) (clock() - c0) / CLOCKS_PER_SEC;
        aniso_quad_result_get_str(&r, 62, buf, sizeof buf);
        printf("| int_0^1 log x dx (tanh-sinh, confirmed at 384 bits) | %.24s... | %d | %zu | "
               "%.3f |\n", buf, r.passes, r.neval, c1);
        mpfr_set_si(mu, -1, MPFR_RNDN);
        mpfr_set_zero(lo, 1);
        mpfr_set_inf(hi, 1);
        c0 = clock();
        if (aniso_quad_besselj2_integral(1, mu, lo, hi, &o, NULL, &r))
            status = 1;
        c2 = (double) (clock() - c0) / CLOCKS_PER_SEC;
        aniso_quad_result_get_str(&r, 62, buf, sizeof buf);
        printf("| int_0^inf J_1(x)^2/x dx (zero to zero + Hankel tail, confirmed) | %.24s... | "
               "%d | %zu | %.3f |\n", buf, r.passes, r.neval, c2);
        o.confirm = 0;
        c0 = clock();
        if (aniso_quad_besselj2_integral(1, mu, lo, hi, &o, NULL, &r))
            status = 1;
        c2 = (double) (clock() - c0) / CLOCKS_PER_SEC;
        printf("| the same, one pass (confirm = 0) | | %d | %zu | %.3f |\n", r.passes, r.neval,
               c2);
        mpfr_clears(mu, lo, hi, (mpfr_ptr) 0);
        aniso_quad_result_clear(&r);
    }
    mpfr_free_cache();
    return status;
}
