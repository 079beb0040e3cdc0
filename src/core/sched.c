/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Copyright (C) 2026 the aniso authors; see COPYING. */
/* core/sched.c: the work-item scheduler (see sched.h).
 *
 * Under MPI a top-level aniso_sched_run deals item k to rank k mod size
 * (cyclic: neighbouring items, which callers order by N or by integrand,
 * have similar costs, so each rank gets a similar mix), runs the rank's
 * share on its threads, and then every rank makes the same collectives in
 * the same order: one MPI_Allreduce that agrees on whether every rank
 * could allocate its buffers, one that merges the per-item statuses, one
 * MPI_Allgatherv of the blocks, and, when an item failed, two MPI_Bcast of
 * the lowest failing item's message from the rank that ran it.  A failure
 * inside an item is therefore never rank-local: every rank returns the
 * same status and message and goes on (or stops) identically.  Only
 * failures outside aniso_sched_run can leave one rank behind while the
 * others wait in a collective; aniso_sched_finalize aborts the run then. */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif
#ifdef ANISO_HAVE_MPI
#include <limits.h>
#include <mpi.h>
#endif

#include "error.h"
#include "sched.h"

/* Nested calls run serially: an item that itself cuts work into items
 * must not start a second distribution (under MPI only one rank is
 * inside the item, and a collective there would hang). */
static _Thread_local int in_item;

#ifdef ANISO_HAVE_MPI
/* A private copy of MPI_COMM_WORLD, so that the scheduler's collectives
 * never match a program's own; MPI_COMM_NULL until aniso_sched_init
 * started (or joined) MPI. */
static MPI_Comm comm = MPI_COMM_NULL;
static int world_rank, world_size = 1;
/* 1 when aniso_sched_init called MPI_Init_thread, so finalize is ours;
 * a program that started MPI itself also ends it. */
static int we_started;

/* Whether a process manager started this process: mpirun/mpiexec of
 * Open MPI (OMPI_COMM_WORLD_SIZE), MPICH's and Intel's Hydra (PMI_SIZE),
 * PMIx launchers such as srun --mpi=pmix (PMIX_RANK).  Run directly, aniso
 * is one process and leaves MPI alone: a singleton MPI_Init costs most of
 * a second, on every command.  ANISO_MPI=1 forces MPI on, ANISO_MPI=0 off. */
static int
launched_by_mpi(void)
{
    const char *force = getenv("ANISO_MPI");

    if (force && *force)
        return strcmp(force, "0") != 0;
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}
#endif

int
aniso_sched_in_item(void)
{
    return in_item;
}

int
aniso_sched_have_mpi(void)
{
#ifdef ANISO_HAVE_MPI
    return 1;
#else
    return 0;
#endif
}

int
aniso_sched_init(int *argc, char ***argv)
{
#ifdef ANISO_HAVE_MPI
    int initialized = 0, finalized = 0, provided = MPI_THREAD_SINGLE;

    if (comm != MPI_COMM_NULL)
        return ANISO_SUCCESS;
    MPI_Initialized(&initialized);
    MPI_Finalized(&finalized);
    if (finalized)
        return aniso_error(ANISO_ENOTSUP, "aniso_sched_init: MPI was already finalized");
    if (!initialized) {
        if (!launched_by_mpi())
            return ANISO_SUCCESS;
        /* Only the thread that called init makes MPI calls (aniso_sched_run
         * distributes only outside parallel regions): FUNNELED suffices. */
        if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
            return aniso_error(ANISO_ENOTSUP, "aniso_sched_init: MPI_Init_thread failed");
        we_started = 1;
    } else {
        MPI_Query_thread(&provided);
    }
#ifdef _OPENMP
    /* An MPI that cannot live with other threads at all: items run on one
     * thread (the same bits, more slowly). */
    if (provided < MPI_THREAD_FUNNELED)
        omp_set_num_threads(1);
#endif
    MPI_Comm_dup(MPI_COMM_WORLD, &comm);
    MPI_Comm_rank(comm, &world_rank);
    MPI_Comm_size(comm, &world_size);
#else
    (void) argc;
    (void) argv;
#endif
    return ANISO_SUCCESS;
}

void
aniso_sched_finalize(int status)
{
#ifdef ANISO_HAVE_MPI
    if (comm == MPI_COMM_NULL)
        return;
    if (status != 0 && world_size > 1) {
        /* The other ranks may be waiting in a collective this rank will
         * never reach: end them all.  A non-root rank first gives the root
         * a moment, so that when every rank failed alike (an item's error,
         * which all ranks return) the root's own report is not cut short
         * by this rank's abort. */
        fflush(stdout);
        fprintf(stderr, "aniso: rank %d of %d failed (exit status %d): stopping every rank\n",
                world_rank, world_size, status);
        fflush(stderr);
        if (world_rank != 0)
            sleep(2);
        MPI_Abort(MPI_COMM_WORLD, status);
    }
    MPI_Comm_free(&comm);
    comm = MPI_COMM_NULL;
    world_rank = 0;
    world_size = 1;
    if (we_started)
        MPI_Finalize();
    we_started = 0;
#else
    (void) status;
#endif
}

int
aniso_sched_rank(void)
{
#ifdef ANISO_HAVE_MPI
    return world_rank;
#else
    return 0;
#endif
}

int
aniso_sched_size(void)
{
#ifdef ANISO_HAVE_MPI
    return world_size;
#else
    return 1;
#endif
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
    long k, n = first < count ? (long) ((count - first + stride - 1) / stride) : 0;

    (void) parallel;
#pragma omp parallel for schedule(dynamic, 1) if (parallel && n > 1)
    for (k = 0; k < n; k++) {
        size_t item = first + (size_t) k * stride;
        /* no offset from NULL when the items have no results */
        char *block = result_size ? results + item * result_size : NULL;
        int outer = in_item, st;

        in_item = 1;
        if (block)
            memset(block, 0, result_size);
        st = fn(ctx, item, block);
        in_item = outer;
        if (st) {
            status[item] = st;
            msg[item] = strdup(aniso_error_message());
        }
    }
}

#ifdef ANISO_HAVE_MPI
/* Whether this call is distributed over the ranks: at the top level, on
 * the thread that started MPI, outside any parallel region (a call from
 * inside one is made by several threads at once, which cannot all enter
 * the same collectives), and with counts MPI's int arguments can hold.
 * Every rank decides alike, since every rank makes the same calls. */
static int
distributed(size_t count, size_t result_size)
{
    int is_main = 0;

    if (comm == MPI_COMM_NULL || world_size < 2 || in_item)
        return 0;
#ifdef _OPENMP
    if (omp_in_parallel())
        return 0;
#endif
    MPI_Is_thread_main(&is_main);
    return is_main && count <= INT_MAX && result_size <= INT_MAX;
}

/* This rank's share of the cyclic deal, run, and every rank's blocks,
 * statuses and the lowest failure's message gathered on every rank.
 * status and msg may be NULL (their allocation failed): the rank still
 * joins the first collective, which then fails the call on every rank. */
static int
run_distributed(size_t count, size_t result_size, aniso_sched_item_fn fn, void *ctx,
                char *results, int *status, char **msg)
{
    size_t K = (size_t) world_size, r = (size_t) world_rank, mine, j, k, q;
    int *counts = malloc(K * sizeof *counts), *displs = malloc(K * sizeof *displs);
    char *send = NULL, *stage = NULL, *text;
    int fail, len, ret = ANISO_SUCCESS;
    MPI_Datatype block;

    mine = r < count ? (count - r + K - 1) / K : 0;
    if (result_size) {
        send = malloc(mine ? mine * result_size : 1);
        stage = malloc(count * result_size);
    }
    fail = !status || !msg || !counts || !displs || (result_size && (!send || !stage));
    /* Agree first that every rank can take part: a rank that returned
     * alone here would leave the others waiting below. */
    MPI_Allreduce(MPI_IN_PLACE, &fail, 1, MPI_INT, MPI_MAX, comm);
    if (fail) {
        ret = aniso_error(ANISO_ENOMEM, "aniso_sched_run: buffers for %zu items of %zu bytes "
                                        "could not be allocated on every rank",
                          count, result_size);
        goto done;
    }
    run_local(r, K, count, result_size, fn, ctx, results, status, msg, 1);

    /* Each item ran on exactly one rank, the others hold 0: the maximum
     * is its status. */
    MPI_Allreduce(MPI_IN_PLACE, status, (int) count, MPI_INT, MPI_MAX, comm);

    if (result_size) {
        for (q = 0; q < K; q++) {
            counts[q] = q < count ? (int) ((count - q + K - 1) / K) : 0;
            displs[q] = q ? displs[q - 1] + counts[q - 1] : 0;
        }
        for (j = 0; j < mine; j++)
            memcpy(send + j * result_size, results + (r + j * K) * result_size, result_size);
        MPI_Type_contiguous((int) result_size, MPI_BYTE, &block);
        MPI_Type_commit(&block);
        MPI_Allgatherv(send, (int) mine, block, stage, counts, displs, block, comm);
        MPI_Type_free(&block);
        for (q = 0; q < K; q++)
            for (j = 0; j < (size_t) counts[q]; j++)
                memcpy(results + (q + j * K) * result_size,
                       stage + ((size_t) displs[q] + j) * result_size, result_size);
    }

    /* The lowest failing item's message, from the rank that ran it. */
    for (k = 0; k < count && !status[k]; k++)
        ;
    if (k < count) {
        char buf[1024];
        int owner = (int) (k % K);

        text = msg[k] ? msg[k] : (char *) aniso_strerror(status[k]);
        len = owner == world_rank ? (int) strlen(text) : 0;
        if (len > (int) sizeof buf - 1)
            len = (int) sizeof buf - 1;
        if (owner == world_rank)
            memcpy(buf, text, (size_t) len);
        MPI_Bcast(&len, 1, MPI_INT, owner, comm);
        MPI_Bcast(buf, len, MPI_CHAR, owner, comm);
        buf[len] = '\0';
        ret = aniso_error(status[k], "%s", buf);
    }
done:
    free(stage);
    free(send);
    free(displs);
    free(counts);
    return ret;
}
#endif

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
#ifdef ANISO_HAVE_MPI
    if (distributed(count, result_size)) {
        ret = run_distributed(count, result_size, fn, ctx, results, status, msg);
        goto done;
    }
#endif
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
#ifdef ANISO_HAVE_MPI
done:
#endif
    for (k = 0; msg && k < count; k++)
        free(msg[k]);
    free(msg);
    free(status);
    return ret;
}
