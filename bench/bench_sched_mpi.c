/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* bench_sched_mpi.c: what one aniso_sched_run call costs beyond its items
 * (the collectives that agree on buffers and statuses and gather the
 * blocks), for the gather term of doc/scaling.md.  Items do next to
 * nothing (fill their block), so the time per call is the scheduler's.
 * Run by bench_mpi.sh as `mpirun -np K bench_sched_mpi`; the root prints
 * Markdown table rows "| K | items | block bytes | microseconds per call |". */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/error.h"
#include "core/numeric.h"
#include "core/sched.h"

static int
fill_item(void *ctx, size_t item, void *result)
{
    size_t b = *(const size_t *) ctx;
    memset(result, (int) (item & 0xff), b);
    return 0;
}

int
main(int argc, char **argv)
{
    static const size_t items[] = { 64, 1024, 16384 }, bytes[] = { 64, 4096 };
    size_t i, j;
    int rep, reps;

    if (aniso_sched_init(&argc, &argv)) {
        fprintf(stderr, "bench_sched_mpi: %s\n", aniso_error_message());
        return 4;
    }
    for (i = 0; i < sizeof items / sizeof *items; i++)
        for (j = 0; j < sizeof bytes / sizeof *bytes; j++) {
            size_t n = items[i], b = bytes[j];
            char *buf = malloc(n * b);
            double t0, t;
            if (!buf) {
                fprintf(stderr, "bench_sched_mpi: out of memory\n");
                aniso_sched_finalize(4);
                return 4;
            }
            /* about 256 MiB of blocks per case, 3 to 40 calls */
            reps = (int) ((256u << 20) / (n * b));
            reps = reps < 3 ? 3 : reps > 40 ? 40 : reps;
            aniso_sched_run(n, b, fill_item, &b, buf); /* warm up */
            t0 = aniso_numeric_seconds();
            for (rep = 0; rep < reps; rep++)
                if (aniso_sched_run(n, b, fill_item, &b, buf)) {
                    fprintf(stderr, "bench_sched_mpi: %s\n", aniso_error_message());
                    aniso_sched_finalize(4);
                    return 4;
                }
            t = (aniso_numeric_seconds() - t0) / reps;
            if (aniso_sched_is_root())
                printf("| %d | %zu | %zu | %.0f |\n", aniso_sched_size(), n, b, 1e6 * t);
            free(buf);
        }
    aniso_sched_finalize(0);
    return 0;
}
