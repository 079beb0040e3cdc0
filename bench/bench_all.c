/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* bench_all.c: issue 14's targets, wall-clock: `aniso verify --all` and
 * `aniso report --all -o DIR`, both at --sizes default, with 1 and 2
 * OpenMP threads; the speed-up, and whether verify's two outputs are the
 * same bits (lines naming a time or the command line left out).
 *
 * Runs the build's binary (ANISO_BIN) as a child, so the times are what a
 * user waits for.  CPU seconds are the children's user + system time:
 * when CPU is well below threads x wall the machine was busy with other
 * work and the wall-clock speed-up understates the program's.
 *
 * Usage: bench_all [REPEATS]  (default 1; the best wall time is kept)
 */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "benchutil.h"

#ifndef ANISO_BIN
#define ANISO_BIN "../src/aniso"
#endif

int
main(int argc, char **argv)
{
    int repeats = argc > 1 ? atoi(argv[1]) : 1, j, t, k, ok = 1;
    char tmpl[] = "/tmp/bench_all.XXXXXX", *dir, rdir[2][64], load0[32], load1[32];
    char *verify[] = { ANISO_BIN, "verify", "--all", "--sizes", "default", "--json", "-q",
                       NULL };
    char *report[2][10] = {
        { ANISO_BIN, "report", "--all", "--sizes", "default", "-q", "-o", rdir[0], NULL },
        { ANISO_BIN, "report", "--all", "--sizes", "default", "-q", "-o", rdir[1], NULL },
    };
    const char *label[2] = { "`aniso verify --all --sizes default`",
                             "`aniso report --all -o DIR --sizes default`" };
    double wall[2][2], cpu[2][2];
    int same = 0;

    if (repeats < 1)
        repeats = 1;
    dir = mkdtemp(tmpl);
    if (!dir) {
        perror("bench_all: mkdtemp");
        return EXIT_FAILURE;
    }
    for (t = 0; t < 2; t++)
        snprintf(rdir[t], sizeof rdir[t], "%s/reports%d", dir, t + 1);
    bench_loadavg(load0, sizeof load0);
    for (j = 0; j < 2 && ok; j++) {
        char out[2][96];
        for (t = 0; t < 2 && ok; t++) {
            snprintf(out[t], sizeof out[t], "%s/out%d-%d", dir, j, t + 1);
            wall[j][t] = cpu[j][t] = 1e300;
            for (k = 0; k < repeats && ok; k++) {
                double w, c;
                fprintf(stderr, "bench_all: %s, %d thread(s)\n", label[j], t + 1);
                if (bench_run(j ? report[t] : verify, t + 1, out[t], &w, &c)) {
                    fprintf(stderr, "bench_all: %s failed\n", label[j]);
                    ok = 0;
                } else if (w < wall[j][t]) {
                    wall[j][t] = w;
                    cpu[j][t] = c;
                }
            }
        }
        if (j == 0 && ok)
            same = bench_same_output(out[0], out[1]);
        for (t = 0; t < 2; t++)
            remove(out[t]);
    }
    bench_loadavg(load1, sizeof load1);
    {
        /* The report folders are the user's kind of output: leave none. */
        char cmd[160];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
        if (system(cmd) != 0)
            fprintf(stderr, "bench_all: could not remove %s\n", dir);
    }
    if (!ok)
        return EXIT_FAILURE;
    {
        char when[64];
        time_t t0 = time(NULL);
        strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", gmtime(&t0));
        printf("## verify --all and report --all at --sizes default, 1 and 2 threads "
               "(wall-clock)\n\n");
        printf("Measured %s on %ld online cores, best of %d, 1-minute load average %s at "
               "the start and %s at the end (above 0 the machine was shared and the "
               "speed-up is not reliable).  Issue 14's targets: each under 60 s with 2 "
               "threads, 2 threads at least 1.8x faster than 1.\n\n", when,
               sysconf(_SC_NPROCESSORS_ONLN), repeats, load0, load1);
    }
    printf("| command | 1 thread: wall s (CPU s) | 2 threads: wall s (CPU s) | speed-up "
           "| same output |\n| --- | ---: | ---: | ---: | --- |\n");
    for (j = 0; j < 2; j++)
        printf("| %s | %.1f (%.1f) | %.1f (%.1f) | %.2fx | %s |\n", label[j], wall[j][0],
               cpu[j][0], wall[j][1], cpu[j][1], wall[j][0] / wall[j][1],
               j ? "(files not compared)" : same ? "yes" : "**NO**");
    return same ? EXIT_SUCCESS : EXIT_FAILURE;
}
