/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* bench_paper.c: one sampler verified at the sizes of the paper's
 * experiments (`--sizes paper`: variance N 16 .. 2^20, R = 1024; profiles
 * 256 .. 65536 with 64 sets; the dual-form prediction to N = 4096), with
 * every OpenMP thread the machine has: what a researcher validating a new
 * sampler at full size waits for, and how much memory it needs.
 *
 * Runs the build's binary (ANISO_BIN) as a child.  Prints the wall-clock
 * and CPU seconds, the child's peak resident memory, and each claim's
 * measured slope and verdict, read back from the --json output.
 *
 * Usage: bench_paper [SAMPLER [THREADS]]  (default jitter, all cores)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <jansson.h>

#include "benchutil.h"

#ifndef ANISO_BIN
#define ANISO_BIN "../src/aniso"
#endif

/* One line per claim of the run: what a reader of the table checks the
 * full-size verdicts against. */
static int
print_claims(const char *path)
{
    json_error_t je;
    json_t *doc = json_load_file(path, 0, &je), *results, *r, *claims, *c;
    size_t i, j;

    if (!doc) {
        fprintf(stderr, "bench_paper: %s:%d: %s\n", path, je.line, je.text);
        return -1;
    }
    results = json_object_get(doc, "results");
    printf("| claim | rate | measured slope [95 %%] | N range | verdict | reason (when not "
           "PASS) |\n| --- | --- | --- | --- | --- | --- |\n");
    json_array_foreach(results, i, r) {
        claims = json_object_get(r, "claims");
        json_array_foreach(claims, j, c) {
            json_t *ci = json_object_get(c, "slope_ci"), *nr = json_object_get(c, "n_range");
            const char *v = json_string_value(json_object_get(c, "verdict"));
            const char *why = json_string_value(json_object_get(c, "reason"));
            printf("| %s | %s(%s) | %.3f [%.3f, %.3f] | %.0f .. %.0f | %s | %s |\n",
                   json_string_value(json_object_get(c, "label")),
                   json_string_value(json_object_get(c, "bound")),
                   json_string_value(json_object_get(c, "rate")),
                   json_number_value(json_object_get(c, "slope")),
                   json_number_value(json_array_get(ci, 0)),
                   json_number_value(json_array_get(ci, 1)),
                   json_number_value(json_array_get(nr, 0)),
                   json_number_value(json_array_get(nr, 1)), v ? v : "?",
                   v && strcmp(v, "PASS") && why ? why : "");
        }
    }
    json_decref(doc);
    return 0;
}

int
main(int argc, char **argv)
{
    const char *sampler = argc > 1 ? argv[1] : "jitter";
    long threads = argc > 2 ? atol(argv[2]) : sysconf(_SC_NPROCESSORS_ONLN);
    char tmpl[] = "/tmp/bench_paper.XXXXXX", out[64], load0[32], load1[32], when[64];
    char *cmd[] = { ANISO_BIN, "verify", "--sampler", (char *) sampler, "--sizes", "paper",
                    "--json", "-q", NULL };
    double wall, cpu;
    struct rusage ru;
    time_t t0;
    int fd, st;

    if (threads < 1)
        threads = 1;
    fd = mkstemp(tmpl);
    if (fd < 0) {
        perror("bench_paper: mkstemp");
        return EXIT_FAILURE;
    }
    close(fd);
    snprintf(out, sizeof out, "%s", tmpl);
    bench_loadavg(load0, sizeof load0);
    fprintf(stderr, "bench_paper: aniso verify --sampler %s --sizes paper, %ld thread(s)\n",
            sampler, threads);
    if (bench_run(cmd, (int) threads, out, &wall, &cpu)) {
        fprintf(stderr, "bench_paper: the verify run failed\n");
        remove(out);
        return EXIT_FAILURE;
    }
    bench_loadavg(load1, sizeof load1);
    getrusage(RUSAGE_CHILDREN, &ru);
    t0 = time(NULL);
    strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", gmtime(&t0));
    printf("## One sampler at --sizes paper\n\n");
    printf("`aniso verify --sampler %s --sizes paper --json`, %ld OpenMP thread(s), ended %s; "
           "1-minute load average %s at the start and %s at the end (above 0 the machine "
           "was shared: compare the CPU column).\n\n", sampler, threads, when, load0, load1);
    printf("| wall s | CPU s | peak memory MiB |\n| ---: | ---: | ---: |\n");
    printf("| %.1f | %.1f | %.0f |\n\n", wall, cpu, ru.ru_maxrss / 1024.0);
    st = print_claims(out);
    remove(out);
    return st ? EXIT_FAILURE : EXIT_SUCCESS;
}
