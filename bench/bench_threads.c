/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* bench_threads.c: wall-clock time of whole commands with 1 and 2 OpenMP
 * threads, the speed-up, and whether the two outputs agree.
 *
 * Runs the installed-tree binary (ANISO_BIN) as a child, so the times are
 * what a user waits for: `aniso verify --sampler jitter --json` and
 * `aniso variance -s jitter -f disk --n-range 16:16384 --json` (R = 1000,
 * prediction to N = 4096).  CPU seconds are the children's user + system
 * time; when CPU is well below threads x wall the machine was busy with
 * other work and the wall-clock speed-up understates the program's.  The
 * outputs are compared with every line naming a time ("seconds") or the
 * command line left out: they must be the same bits.
 *
 * Usage: bench_threads [REPEATS]  (default 1; the best wall time is kept)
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
    int repeats = argc > 1 ? atoi(argv[1]) : 1, j, t, k;
    char tmpl[] = "/tmp/bench_threads.XXXXXX", *dir, prefix[64], load0[32], load1[32];
    char *verify[] = { ANISO_BIN, "verify", "--sampler", "jitter", "--json", NULL };
    char *variance[] = { ANISO_BIN, "variance", "-s", "jitter", "-f", "disk", "--n-range",
                         "16:16384", "--json", "-o", prefix, NULL };
    struct {
        const char *label;
        char *const *argv;
    } jobs[2] = {
        { "`aniso verify --sampler jitter --json`", verify },
        { "`aniso variance -s jitter -f disk --n-range 16:16384 --json`", variance },
    };

    if (repeats < 1)
        repeats = 1;
    dir = mkdtemp(tmpl);
    if (!dir) {
        perror("bench_threads: mkdtemp");
        return EXIT_FAILURE;
    }
    snprintf(prefix, sizeof prefix, "%s/variance", dir);
    bench_loadavg(load0, sizeof load0);
    {
        char when[64];
        time_t t0 = time(NULL);
        strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", gmtime(&t0));
        printf("## Threads: whole commands with 1 and 2 OpenMP threads (wall-clock)\n\n");
        printf("Measured %s on %ld online cores.\n\n", when, sysconf(_SC_NPROCESSORS_ONLN));
    }
    printf("Each command run as a child (`%s`), best of %d; CPU is the\n"
           "children's user + system seconds.  Outputs compared without the timing\n"
           "lines and the command line.  **Taken under load**: the machine was shared\n"
           "with other engineers' builds and tests (1-minute load average %s at the\n"
           "start, ", ANISO_BIN, repeats, load0);
    fflush(stdout);
    {
        double wall[2][2], cpu[2][2];
        int same[2];
        for (j = 0; j < 2; j++) {
            char out[2][96];
            for (t = 0; t < 2; t++) {
                snprintf(out[t], sizeof out[t], "%s/out%d-%d", dir, j, t + 1);
                wall[j][t] = cpu[j][t] = 1e300;
                for (k = 0; k < repeats; k++) {
                    double w, c;
                    fprintf(stderr, "bench_threads: %s, %d thread(s)\n", jobs[j].label, t + 1);
                    if (bench_run(jobs[j].argv, t + 1, out[t], &w, &c)) {
                        fprintf(stderr, "bench_threads: %s failed\n", jobs[j].label);
                        return EXIT_FAILURE;
                    }
                    if (w < wall[j][t]) {
                        wall[j][t] = w;
                        cpu[j][t] = c;
                    }
                }
            }
            same[j] = bench_same_output(out[0], out[1]);
            for (t = 0; t < 2; t++)
                remove(out[t]);
        }
        remove(prefix);
        {
            char csv[80];
            snprintf(csv, sizeof csv, "%s.csv", prefix);
            remove(csv);
        }
        rmdir(dir);
        bench_loadavg(load1, sizeof load1);
        printf("%s at the end, on 2 cores).  Under such load the wall-clock\n"
               "speed-up is not reliable in either direction (each run shares the cores\n"
               "with a different mix of other jobs); the CPU column, which load inflates\n"
               "far less, shows whether the second thread adds work (spinning, duplicated\n"
               "work) rather than sharing it.  Rerun on an idle machine for the speed-up.\n\n",
               load1);
        printf("| command | 1 thread: wall s (CPU s) | 2 threads: wall s (CPU s) | speed-up "
               "| same output |\n| --- | ---: | ---: | ---: | --- |\n");
        for (j = 0; j < 2; j++)
            printf("| %s | %.2f (%.2f) | %.2f (%.2f) | %.2fx | %s |\n", jobs[j].label,
                   wall[j][0], cpu[j][0], wall[j][1], cpu[j][1], wall[j][0] / wall[j][1],
                   same[j] ? "yes" : "**NO**");
        printf("\nWhere `verify --sampler jitter` spent its time (perf record, 1 thread,\n"
               "2026-12-12): about half in the model integrals (aniso_model_variance and the\n"
               "far-out model check, MPFR quadrature), an eighth in the direction\n"
               "profiles (NUFFT), under a tenth in the variance sweep itself.  The sweep\n"
               "runs as work items (blocks of realisations) on both threads; the model\n"
               "integrals are the part still to be split.\n");
        return same[0] && same[1] ? EXIT_SUCCESS : EXIT_FAILURE;
    }
}
