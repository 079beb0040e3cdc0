/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* benchutil.c: see benchutil.h. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "core/error.h"
#include "benchutil.h"

double
bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double) ts.tv_sec + 1e-9 * (double) ts.tv_nsec;
}

int
bench_fail(const char *prog, const char *what)
{
    fprintf(stderr, "%s: %s: %s\n", prog, what, aniso_error_message());
    return EXIT_FAILURE;
}

void
bench_sweep_options(aniso_variance_options *o, size_t R)
{
    aniso_variance_options_default(o);
    o->realizations = R;
    o->predict_max_n = 0;
}
