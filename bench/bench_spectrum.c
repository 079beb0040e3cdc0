/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* bench_spectrum.c: the spectrum's exact and fast paths against a naive
 * double-precision direct sum of the same points on the same lattice.
 *
 * Reference task (issue 3): 16 realisations of 2-D jitter, N = 4096, on the
 * window K = 128 (257 x 257 lattice points).  Times are CPU seconds
 * (getrusage, all threads), so they do not flatter the threaded paths.
 * The naive sum runs over the same half plane (P(-nu) = P(nu)) with one
 * sin/cos per point and frequency, as PSA and UTK do (PSA uses a full
 * window in single precision).  Also N = 65536, K = 256, R = 16 for both
 * paths (the naive sum there is estimated from a sample of rows), the fast
 * path's largest error against the exact path in units of N, and the peak
 * resident memory.  Prints a Markdown section.
 *
 * Build: gcc -O2 -fopenmp -I. -Isrc bench/bench_spectrum.c -Lsrc/.libs -laniso -lm
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/error.h"
#include "core/pointset.h"
#include "samplers/sampler.h"
#include "spectrum/spectrum.h"

static double
cpu(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double) ru.ru_utime.tv_sec + 1e-6 * (double) ru.ru_utime.tv_usec
           + (double) ru.ru_stime.tv_sec + 1e-6 * (double) ru.ru_stime.tv_usec;
}

static long
peak_kib(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

static aniso_pointset *
jitter(size_t n, size_t R)
{
    aniso_sampler *s;
    aniso_pointset *ps;
    if (aniso_sampler_alloc("jitter", 2, &s) || aniso_sampler_generate(s, n, R, 1, &ps)) {
        fprintf(stderr, "bench_spectrum: %s\n", aniso_error_message());
        exit(1);
    }
    aniso_sampler_free(s);
    return ps;
}

static aniso_spectrum *
run(const aniso_pointset *ps, size_t K, aniso_spectrum_path path, int zgemm, double *seconds)
{
    aniso_spectrum_options o = aniso_spectrum_options_default(K);
    aniso_spectrum *s;
    double t0;
    o.path = path;
    o.complex_product = zgemm;
    t0 = cpu();
    if (aniso_spectrum_compute(ps, &o, &s)) {
        fprintf(stderr, "bench_spectrum: %s\n", aniso_error_message());
        exit(1);
    }
    *seconds = cpu() - t0;
    return s;
}

/* Naive double direct sum over rows u = -K..K with stride, v = 0..K;
 * returns CPU seconds scaled to all rows and the largest |naive - exact| / N. */
static double
naive(const aniso_pointset *ps, long K, long stride, const aniso_spectrum *exact, double *err)
{
    const size_t n = aniso_pointset_n(ps), R = aniso_pointset_realizations(ps);
    double t0 = cpu(), worst = 0.0, rows = 0.0;
    long u, v;
    size_t r, k;
    for (u = -K; u <= K; u += stride) {
        rows += 1.0;
        for (v = 0; v <= K; v++) {
            double P = 0.0;
            for (r = 0; r < R; r++) {
                const double *x = aniso_pointset_const_data(ps, r);
                double re = 0.0, im = 0.0;
                for (k = 0; k < n; k++) {
                    double a = -2.0 * M_PI * ((double) u * x[2 * k] + (double) v * x[2 * k + 1]);
                    re += cos(a);
                    im += sin(a);
                }
                P += (re * re + im * im) / (double) n;
            }
            P /= (double) R;
            if (u || v)
                worst = fmax(worst, fabs(P - aniso_spectrum_at(exact, u, v)) / (double) n);
        }
    }
    *err = worst;
    return (cpu() - t0) * (double) (2 * K + 1) / rows;
}

static double
max_error(const aniso_spectrum *a, const aniso_spectrum *b, size_t K, size_t n)
{
    const double *x = aniso_spectrum_values(a), *y = aniso_spectrum_values(b);
    double worst = 0.0;
    size_t i;
    for (i = 0; i < (2 * K + 1) * (2 * K + 1); i++)
        worst = fmax(worst, fabs(x[i] - y[i]));
    return worst / (double) n;
}

int
main(int argc, char **argv)
{
    int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    aniso_pointset *ps;
    aniso_spectrum *ex, *zg, *fa;
    double t_ex, t_zg, t_fa, t_nv, e_nv, e_fa, t_ex2, t_fa2, e_fa2;
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif

    printf("## Spectrum: exact and fast paths against a naive direct sum\n\n");
    printf("Reference task: 16 realisations of 2-D jitter, N = 4096, window K = 128\n"
           "(257 x 257 lattice points).  CPU seconds summed over %d thread(s); BLAS %s,\n"
           "FFT %s.  The naive sum is a double-precision direct sum over the half\n"
           "plane (one sin/cos per point and frequency).\n\n", threads,
           aniso_spectrum_blas_name(), aniso_spectrum_fft_name());
    ps = jitter(4096, 16);
    ex = run(ps, 128, ANISO_SPECTRUM_EXACT, 0, &t_ex);
    zg = run(ps, 128, ANISO_SPECTRUM_EXACT, 1, &t_zg);
    fa = run(ps, 128, ANISO_SPECTRUM_NUFFT, 0, &t_fa);
    t_nv = naive(ps, 128, quick ? 16 : 1, ex, &e_nv);
    e_fa = max_error(fa, ex, 128, 4096);
    printf("| method | CPU s | naive / method | max error vs exact (units of N) |\n");
    printf("| --- | ---: | ---: | ---: |\n");
    printf("| naive double direct sum%s | %.2f | 1 | %.2g (vs exact) |\n",
           quick ? " (estimated from 1/16 of the rows)" : "", t_nv, e_nv);
    printf("| exact: phase tables + dgemm (real form), half plane | %.3f | %.0f | 0 |\n", t_ex,
           t_nv / t_ex);
    printf("| exact: phase tables + zgemm, half plane | %.3f | %.0f | %.2g |\n", t_zg,
           t_nv / t_zg, max_error(zg, ex, 128, 4096));
    printf("| fast: type-1 NUFFT (grid %zu, width %u, bound %.2g N) | %.3f | %.0f | %.2g |\n",
           aniso_spectrum_nufft_grid(fa), aniso_spectrum_nufft_width(fa),
           aniso_spectrum_error_bound(fa), t_fa, t_nv / t_fa, e_fa);
    aniso_spectrum_free(ex);
    aniso_spectrum_free(zg);
    aniso_spectrum_free(fa);
    aniso_pointset_free(ps);

    printf("\nFor scale (ANCHORS.md, same machine): PSA about 51 s, UTK's exact\n"
           "command-line path about 1160 s.\n\n");

    printf("Larger task: 16 realisations of 2-D jitter, N = 65536, K = 256.\n\n");
    ps = jitter(65536, 16);
    fa = run(ps, 256, ANISO_SPECTRUM_NUFFT, 0, &t_fa2);
    if (!quick) {
        ex = run(ps, 256, ANISO_SPECTRUM_EXACT, 0, &t_ex2);
        e_fa2 = max_error(fa, ex, 256, 65536);
        aniso_spectrum_free(ex);
    } else {
        t_ex2 = NAN;
        e_fa2 = NAN;
    }
    printf("| method | CPU s | max error vs exact (units of N) |\n| --- | ---: | ---: |\n");
    printf("| exact (dgemm) | %.2f | 0 |\n", t_ex2);
    printf("| fast (NUFFT, grid %zu, width %u) | %.3f | %.2g |\n",
           aniso_spectrum_nufft_grid(fa), aniso_spectrum_nufft_width(fa), t_fa2, e_fa2);
    aniso_spectrum_free(fa);
    aniso_pointset_free(ps);
    printf("\nPeak resident memory of the whole run: %.1f MiB.\n", (double) peak_kib() / 1024.0);
    return 0;
}
