/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* benchutil.h: what the benchmarks share: the clock, the failure message,
 * and the variance sweep they time or calibrate. */
#ifndef ANISO_BENCHUTIL_H
#define ANISO_BENCHUTIL_H

#include <stddef.h>
#include <stdint.h>

#include "core/numeric.h"
#include "verify/variance.h"

/* Print "PROG: WHAT: <the library's error message>" on standard error and
 * return EXIT_FAILURE (main's status). */
int bench_fail(const char *prog, const char *what);

/* A measurement-only variance sweep: the library's defaults with R
 * realisations per N and no O(N^2) dual-form prediction (neither bench
 * times or judges the prediction through this). */
void bench_sweep_options(aniso_variance_options *o, size_t R);

/* Run argv with OMP_NUM_THREADS=threads, stdout to the file `out`; its
 * wall-clock and CPU seconds.  0 on exit 0 or 1 (a claim that fails is a
 * result, not an error), -1 otherwise. */
int bench_run(char *const *argv, int threads, const char *out, double *wall, double *cpu);

/* 1 if the two files agree on every line without "seconds" or "command". */
int bench_same_output(const char *a, const char *b);

/* The 1-minute load average as text ("unknown" if unreadable). */
void bench_loadavg(char *buf, size_t len);

#endif
