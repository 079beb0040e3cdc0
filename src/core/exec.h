/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* exec.h: running a user's sampler program (internal to libaniso).
 *
 * The command is split into words (single and double quotes group, a
 * backslash escapes), {n}, {d}, {seed}, {realization} and {count} are
 * substituted in each word, and the program is run directly, without a
 * shell, with its standard output read as points.
 *
 * Batches.  A command holding {count} is asked for {count} realisations
 * starting at {realization} in one run; it prints each set of {n} points
 * followed by a line holding only `#` (also after the last set).  Lines
 * starting with `#` and more text are comments; blank lines are ignored.
 * Realisation r must depend only on ({seed}, {realization} + its place),
 * never on where the batch starts, so that any batching gives the same
 * points.  Without {count}, one realisation per run, read as a point file
 * (any format aniso reads).
 *
 * The program runs in its own process group with standard input from
 * /dev/null.  The group is killed (SIGKILL) on a timeout, on bad output, and
 * when aniso receives SIGINT or SIGTERM: the first run installs handlers for
 * those two signals that kill the running groups and then do what the
 * previous disposition did (a signal the program ignores stays ignored).
 *
 * No orphans, whatever kills aniso (SIGKILL, SIGHUP, SIGQUIT, the OOM
 * killer): aniso forks a small watcher that leads the process group and
 * forks the program.  The watcher holds the read end of a pipe whose only
 * write end is aniso's; when aniso dies the kernel closes it, the watcher
 * sees end of file and kills the whole group.  This is plain POSIX (fork,
 * pipe, pselect, kill), so it works on every system aniso builds on; on
 * Linux the program also gets PR_SET_PDEATHSIG(SIGKILL) against its
 * watcher, so that it dies even if the watcher alone is killed.
 * (PR_SET_PDEATHSIG alone would not do: it reaches only the direct child,
 * not what a shell script started, and fires when the forking *thread*
 * ends.)  The watcher exits with the program's status.
 *
 * Time limit: a single run has --timeout seconds; in a batch each set must
 * be complete within the limit of the previous one (of the start for the
 * first), so a batch of c sets has at most c times the limit and a stuck
 * program is caught within one limit.
 *
 * Reading stops at end of output, or ANISO_EXEC_GRACE seconds after the
 * program exited if something it started still holds its standard output.
 * The output is parsed as it arrives, never held whole, and capped at
 * ANISO_EXEC_BYTES_PER_VALUE bytes per coordinate plus
 * ANISO_EXEC_HEADER_BYTES (per run). */
#ifndef ANISO_EXEC_H
#define ANISO_EXEC_H

#include <stddef.h>
#include <stdint.h>

typedef struct aniso_exec aniso_exec;

/* Longest time limit (seconds; larger requests are capped to it). */
#define ANISO_EXEC_MAX_TIMEOUT (365.0 * 86400.0)
/* Seconds to keep reading after the program exited. */
#define ANISO_EXEC_GRACE 1.0
/* Output allowance: "%.17g" of a coordinate is at most 24 characters, so
 * 40 per coordinate leaves room for padding and separators. */
#define ANISO_EXEC_BYTES_PER_VALUE 40
#define ANISO_EXEC_HEADER_BYTES ((size_t) 1 << 20)
/* Most sampler processes run at once (aniso_exec_run_jobs). */
#define ANISO_EXEC_MAX_JOBS 256

/* Parse `cmd`; ANISO_EINVAL for an empty command or unbalanced quotes. */
int aniso_exec_alloc(const char *cmd, aniso_exec **out);
void aniso_exec_free(aniso_exec *e);

/* 1 when the command holds {count} (the batch protocol). */
int aniso_exec_batched(const aniso_exec *e);

/* Seconds one run (one set of a batch) may take before it is killed
 * (default 60; at most ANISO_EXEC_MAX_TIMEOUT). */
void aniso_exec_set_timeout(aniso_exec *e, double seconds);

/* Stop every run of e, now and later: a running program's group is killed
 * within 100 ms and its run fails (ANISO_ECHILD, "no longer needed"); no
 * new program starts.  Safe from any thread while others run e (the
 * sampler's planned batches call it when the sampler is freed before
 * their output was used). */
void aniso_exec_cancel(aniso_exec *e);

/* Run for one realisation and store its n x d points in out.  Errors: the
 * program cannot start, exits non-zero, times out, prints bad points or a
 * number of points or dimension other than asked. */
int aniso_exec_run(aniso_exec *e, size_t n, size_t d, uint64_t seed, size_t realization,
                   double *out);

/* One run: realisations first..first+count-1 into out[count * n * d]
 * (count must be 1 unless the command is batched). */
typedef struct {
    size_t first, count;
    double *out;
} aniso_exec_job;

/* Run every job, at most `parallel` processes at once (1: one after the
 * other; capped at ANISO_EXEC_MAX_JOBS).  The points do not depend on
 * `parallel`.  On failure the error is that of the first failing job in
 * the list, and no job after a failure is started. */
int aniso_exec_run_jobs(aniso_exec *e, size_t n, size_t d, uint64_t seed,
                        const aniso_exec_job *jobs, size_t njobs, size_t parallel);

#endif
