/* exec.h: running a user's sampler program (internal to libaniso).
 *
 * The command is split into words (single and double quotes group, a
 * backslash escapes), {n}, {d}, {seed} and {realization} are substituted in
 * each word, and the program is run directly, without a shell, with its
 * standard output read as a point file. */
#ifndef ANISO_EXEC_H
#define ANISO_EXEC_H

#include <stddef.h>
#include <stdint.h>

typedef struct aniso_exec aniso_exec;

/* Parse `cmd`; ANISO_EINVAL for an empty command or unbalanced quotes. */
int aniso_exec_alloc(const char *cmd, aniso_exec **out);
void aniso_exec_free(aniso_exec *e);

/* Seconds one run may take before it is killed (default 60). */
void aniso_exec_set_timeout(aniso_exec *e, double seconds);

/* Run for one realisation and store its n x d points in out.  Errors: the
 * program cannot start, exits non-zero, times out, prints bad points or a
 * number of points or dimension other than asked. */
int aniso_exec_run(aniso_exec *e, size_t n, size_t d, uint64_t seed, size_t realization,
                   double *out);

#endif
