/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* benchutil.c: see benchutil.h. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "core/error.h"
#include "benchutil.h"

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

/* CPU seconds of the children waited for so far. */
static double
child_cpu(void)
{
    struct rusage ru;
    getrusage(RUSAGE_CHILDREN, &ru);
    return (double) ru.ru_utime.tv_sec + 1e-6 * (double) ru.ru_utime.tv_usec
           + (double) ru.ru_stime.tv_sec + 1e-6 * (double) ru.ru_stime.tv_usec;
}

/* Run argv with OMP_NUM_THREADS=threads, stdout to `out`; 0 on exit 0 or
 * 1 (a claim that fails is a result, not an error). */
int
bench_run(char *const *argv, int threads, const char *out, double *wall, double *cpu)
{
    char nt[16];
    double t0 = aniso_numeric_seconds(), c0 = child_cpu();
    int status;
    pid_t pid;

    snprintf(nt, sizeof nt, "%d", threads);
    pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        int fd = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0)
            _exit(127);
        dup2(fd, 1);
        close(fd);
        setenv("OMP_NUM_THREADS", nt, 1);
        execv(argv[0], argv);
        _exit(127);
    }
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return -1;
    *wall = aniso_numeric_seconds() - t0;
    *cpu = child_cpu() - c0;
    return WIFEXITED(status) && WEXITSTATUS(status) <= 1 ? 0 : -1;
}

/* 1 if the two files agree on every line without "seconds" or "command". */
int
bench_same_output(const char *a, const char *b)
{
    FILE *fa = fopen(a, "r"), *fb = fopen(b, "r");
    char la[8192], lb[8192];
    int same = fa && fb;
    while (same) {
        char *pa, *pb;
        do
            pa = fgets(la, sizeof la, fa);
        while (pa && (strstr(la, "seconds") || strstr(la, "\"command\"")));
        do
            pb = fgets(lb, sizeof lb, fb);
        while (pb && (strstr(lb, "seconds") || strstr(lb, "\"command\"")));
        if (!pa || !pb) {
            same = !pa && !pb;
            break;
        }
        same = strcmp(la, lb) == 0;
    }
    if (fa)
        fclose(fa);
    if (fb)
        fclose(fb);
    return same;
}

void
bench_loadavg(char *buf, size_t len)
{
    FILE *fp = fopen("/proc/loadavg", "r");
    buf[0] = '\0';
    if (fp) {
        if (fgets(buf, (int) len, fp))
            buf[strcspn(buf, " ")] = '\0';
        fclose(fp);
    }
    if (!buf[0])
        snprintf(buf, len, "unknown");
}
