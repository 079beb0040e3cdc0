/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* exec.h: running a user's sampler program (internal to libaniso).
 *
 * The command is split into words (single and double quotes group, a
 * backslash escapes), {n}, {d}, {seed} and {realization} are substituted in
 * each word, and the program is run directly, without a shell, with its
 * standard output read as a point file.
 *
 * The program runs in its own process group with standard input from
 * /dev/null.  The group is killed (SIGKILL) on a timeout, on bad output, and
 * when aniso receives SIGINT or SIGTERM: the first run installs handlers for
 * those two signals that kill the running groups and then do what the
 * previous disposition did (a signal the program ignores stays ignored).
 * Reading stops at end of output, or ANISO_EXEC_GRACE seconds after the
 * program exited if something it started still holds its standard output.
 * The output is parsed as it arrives, never held whole, and capped at
 * ANISO_EXEC_BYTES_PER_VALUE bytes per coordinate plus
 * ANISO_EXEC_HEADER_BYTES. */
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

/* Parse `cmd`; ANISO_EINVAL for an empty command or unbalanced quotes. */
int aniso_exec_alloc(const char *cmd, aniso_exec **out);
void aniso_exec_free(aniso_exec *e);

/* Seconds one run may take before it is killed (default 60; at most
 * ANISO_EXEC_MAX_TIMEOUT). */
void aniso_exec_set_timeout(aniso_exec *e, double seconds);

/* Run for one realisation and store its n x d points in out.  Errors: the
 * program cannot start, exits non-zero, times out, prints bad points or a
 * number of points or dimension other than asked. */
int aniso_exec_run(aniso_exec *e, size_t n, size_t d, uint64_t seed, size_t realization,
                   double *out);

#endif
