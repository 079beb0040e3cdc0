/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Copyright (C) 2026 the aniso authors; see COPYING. */
/* core/sched.c: the work-item scheduler (see sched.h). */
#include <config.h>

#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "error.h"
#include "sched.h"

/* Nested calls run serially: an item that itself cuts work into items
 * must not start a second distribution (under MPI only one rank is
 * inside the item, and a collective there would hang). */
static _Thread_local int in_item;

int
aniso_sched_in_item(void)
{
    return in_item;
}

int
aniso_sched_have_mpi(void)
{
    return 0;
}

int
aniso_sched_init(int *argc, char ***argv)
{
    (void) argc;
    (void) argv;
    return ANISO_SUCCESS;
}

void
aniso_sched_finalize(int status)
{
    (void) status;
}

int
aniso_sched_rank(void)
{
    return 0;
}

int
aniso_sched_size(void)
{
    return 1;
}

int
aniso_sched_is_root(void)
{
    return aniso_sched_rank() == 0;
}

/* Items first..count-1 with stride `stride` (this rank's share), on the
 * threads.  Each failing item's status goes to status[k] and its message
 * to msg[k] (malloc'ed), so that the lowest failing item can be chosen
 * afterwards, whatever the order the threads reached them. */
static void
run_local(size_t first, size_t stride, size_t count, size_t result_size,
          aniso_sched_item_fn fn, void *ctx, char *results, int *status, char **msg,
          int parallel)
{
    long k, n = (long) ((count - first + stride - 1) / stride);

    (void) parallel;
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
    for (k = 0; k < n; k++) {
        size_t item = first + (size_t) k * stride;
        int outer = in_item, st;

        in_item = 1;
        memset(results + item * result_size, 0, result_size);
        st = fn(ctx, item, results + item * result_size);
        in_item = outer;
        if (st) {
            status[item] = st;
            msg[item] = strdup(aniso_error_message());
        }
    }
}

int
aniso_sched_run(size_t count, size_t result_size, aniso_sched_item_fn fn, void *ctx,
                void *results)
{
    int *status;
    char **msg;
    size_t k;
    int ret = ANISO_SUCCESS;

    if (count == 0)
        return ANISO_SUCCESS;
    if (!fn || (result_size && !results))
        return aniso_error(ANISO_EINVAL, "aniso_sched_run: no item function or no result array");
    status = calloc(count, sizeof *status);
    msg = calloc(count, sizeof *msg);
    if (!status || !msg) {
        free(status);
        free(msg);
        return aniso_error(ANISO_ENOMEM, "aniso_sched_run: cannot allocate %zu item slots",
                           count);
    }
    run_local(0, 1, count, result_size, fn, ctx, results, status, msg, !in_item && count > 1);
    for (k = 0; k < count; k++)
        if (status[k]) {
            ret = aniso_error(status[k], "%s", msg[k] ? msg[k] : aniso_strerror(status[k]));
            break;
        }
    for (k = 0; k < count; k++)
        free(msg[k]);
    free(msg);
    free(status);
    return ret;
}
