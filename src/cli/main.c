/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/main.c: `aniso <command> [options]`: dispatch to one command. */
#include <config.h>

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "../core/error.h"
#include "../core/sched.h"
#include "cli.h"
#include "commands.h"

/* Commands from other groups, declared here so each group adds one line. */
int aniso_cmd_spectrum(int argc, char **argv);
int aniso_cmd_profile(int argc, char **argv);
int aniso_cmd_prove(int argc, char **argv);
int aniso_cmd_predict(int argc, char **argv);
int aniso_cmd_variance(int argc, char **argv);
int aniso_cmd_verify(int argc, char **argv);
int aniso_cmd_report(int argc, char **argv);
int aniso_cmd_discrepancy(int argc, char **argv);
int aniso_cmd_pcf(int argc, char **argv);

static const aniso_cli_command commands[] = {
    { "samplers", aniso_cmd_samplers, "list the built-in samplers" },
    { "generate", aniso_cmd_generate, "write point sets of a sampler" },
    { "spectrum", aniso_cmd_spectrum, "expected power spectrum, radial mean, anisotropy" },
    { "profile", aniso_cmd_profile, "directional profiles and fitted b_k, N_k, c_k" },
    { "variance", aniso_cmd_variance, "measured variance convergence over N" },
    { "verify", aniso_cmd_verify, "a verdict for every convergence claim" },
    /* ANISO-COMMANDS: one line per command, in workflow order */
    { "prove", aniso_cmd_prove, "check the derivations in proofs/" },
    { "predict", aniso_cmd_predict, "print the symbolic rate for b, d, c" },
    { "report", aniso_cmd_report, "an HTML convergence report per sampler" },
    { "discrepancy", aniso_cmd_discrepancy, "L2-star, centred and wrap-around discrepancies over N" },
    { "pcf", aniso_cmd_pcf, "pair correlation function g(r) on the torus" },
    { NULL, NULL, NULL }
};

static void
usage(FILE *fp)
{
    const aniso_cli_command *c;
    fprintf(fp, "Usage: aniso <command> [options]\n"
                "       aniso --help | --version\n\n"
                "Verify convergence-rate claims for Monte Carlo sampling patterns from\n"
                "their Fourier spectra (Singh & Jarosz 2017).\n\nCommands:\n");
    for (c = commands; c->name; c++)
        fprintf(fp, "  %-10s %s\n", c->name, c->summary);
    fprintf(fp, "\nRun 'aniso help <command>' (or 'aniso <command> --help') for its options.\n"
                "Exit status: 0 success, 1 a checked claim failed, 2 usage error,\n"
                "3 bad input data or N, 4 I/O or runtime failure.  See aniso(1).\n");
}

static const aniso_cli_command *
find(const char *name)
{
    const aniso_cli_command *c;
    for (c = commands; c->name; c++)
        if (strcmp(name, c->name) == 0)
            return c;
    return NULL;
}

static int
unknown_command(const char *name)
{
    const char *names[32], *hint;
    size_t k = 0;
    const aniso_cli_command *c;
    for (c = commands; c->name && k < 32; c++)
        names[k++] = c->name;
    hint = aniso_cli_suggest(name, names, k);
    if (hint)
        fprintf(stderr, "aniso: unknown command '%s' (did you mean '%s'?)\n",
                aniso_cli_shown(name), hint);
    else
        fprintf(stderr, "aniso: unknown command '%s' (try 'aniso --help')\n",
                aniso_cli_shown(name));
    return ANISO_EXIT_USAGE;
}

/* Everything a command printed must reach standard output: a full disk or
 * a closed pipe is an I/O failure (exit 4), not a success. */
static int
finish_stdout(int code)
{
    /* errno as the command left it: the reason of a write that failed
     * earlier (stdio keeps only the error flag), if it is one a write gives */
    int before = errno, err = 0;
    if (ferror(stdout))
        err = (before == ENOSPC || before == EIO || before == EPIPE || before == EFBIG
               || before == EDQUOT || before == EBADF || before == ENXIO) ? before : -1;
    errno = 0;
    if (fflush(stdout) != 0 && err <= 0)
        err = errno ? errno : -1;
    if (fclose(stdout) != 0 && !err)
        err = errno ? errno : -1;
    if (!err)
        return code;
    fprintf(stderr, "aniso: stdout: %s\n", err > 0 ? strerror(err) : "write error");
    return ANISO_EXIT_RUNTIME;
}

static int
run(int argc, char **argv)
{
    const aniso_cli_command *c;
    if (argc < 2) {
        usage(stderr);
        return ANISO_EXIT_USAGE;
    }
    if (strcmp(argv[1], "help") == 0 && argc >= 3) {
        static char help_flag[] = "--help";
        char *av[3];
        if (!(c = find(argv[2])))
            return unknown_command(argv[2]);
        av[0] = argv[2];
        av[1] = help_flag;
        av[2] = NULL;
        return c->run(2, av);
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0
        || strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return ANISO_EXIT_OK;
    }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "-V") == 0) {
        printf("aniso %s\n", PACKAGE_VERSION);
        return ANISO_EXIT_OK;
    }
    if ((c = find(argv[1])))
        return c->run(argc - 1, argv + 1);
    return unknown_command(argv[1]);
}

/* Large allocations are announced so a long wait for memory is expected. */
static void
memory_notice(const char *line)
{
    fprintf(stderr, "aniso: note: %s\n", line);
}

/* Under MPI every rank runs the same command; only the root's output
 * counts.  A non-root rank's stdout goes to /dev/null and its stderr to an
 * unlinked temporary file, shown (each line prefixed with the rank) only
 * when the rank fails on its own: its notes and progress would repeat the
 * root's. */
static FILE *rank_log;
static int rank_stderr = -1;

static void
quiet_rank(void)
{
    if (aniso_sched_is_root())
        return;
    fflush(stdout);
    if (!freopen("/dev/null", "w", stdout))
        return;
    fflush(stderr);
    if (!(rank_log = tmpfile()))
        return;
    if ((rank_stderr = dup(STDERR_FILENO)) < 0 || dup2(fileno(rank_log), STDERR_FILENO) < 0) {
        if (rank_stderr >= 0)
            close(rank_stderr);
        rank_stderr = -1;
        fclose(rank_log);
        rank_log = NULL;
    }
}

/* Give stderr back; when show, copy what the rank wrote there (its last
 * 16 KiB: the error is at the end) to it, each line marked with the rank. */
static void
unquiet_rank(int show)
{
    char line[1200];
    long size;
    int at_start = 1;

    if (rank_stderr < 0)
        return;
    fflush(stderr);
    dup2(rank_stderr, STDERR_FILENO);
    close(rank_stderr);
    rank_stderr = -1;
    if (show && fseek(rank_log, 0, SEEK_END) == 0 && (size = ftell(rank_log)) > 0) {
        int c;
        fseek(rank_log, size > 16384 ? size - 16384 : 0, SEEK_SET);
        if (size > 16384) /* skip the partial line the cut fell in */
            while ((c = fgetc(rank_log)) != EOF && c != '\n')
                ;
        while (fgets(line, sizeof line, rank_log)) {
            if (at_start)
                fprintf(stderr, "aniso: rank %d: ", aniso_sched_rank());
            fputs(line, stderr);
            at_start = strchr(line, '\n') != NULL;
        }
        if (!at_start)
            fputc('\n', stderr);
    }
    fclose(rank_log);
    rank_log = NULL;
}

int
main(int argc, char **argv)
{
    int code, alone;

    aniso_cli_init_process();
    if (aniso_sched_init(&argc, &argv)) {
        fprintf(stderr, "aniso: %s\n", aniso_error_message());
        return ANISO_EXIT_RUNTIME;
    }
    quiet_rank();
    /* GSL's default handler aborts the process on any error it reports
     * (an allocation, an underflow in a special function); libaniso checks
     * the status GSL returns, so the program turns the abort off and a
     * GSL failure reaches the user as aniso's message and exit code. */
    gsl_set_error_handler_off();
    aniso_cli_set_command_line(argc, argv);
    aniso_memory_set_notice(memory_notice);
    code = finish_stdout(run(argc, argv));
    /* A claim's verdict and a usage error are reached alike by every rank
     * (the same argv, the same gathered results): they end the run
     * normally, with the root's report and mpirun exiting with the code.
     * Any other failure may be this rank's alone (its input file, its
     * disk, a sampler program it ran), with the others waiting in a
     * collective it will never reach: aniso_sched_finalize aborts them all
     * (MPI_Abort), after this rank has said why; unless the command says
     * the code was agreed on (aniso_cli_outcome_agreed).  Every exit from a command
     * comes back here, so no failure path skips this. */
    alone = code != ANISO_EXIT_OK && code != ANISO_EXIT_FAIL && code != ANISO_EXIT_USAGE
            && !aniso_cli_outcome_is_agreed();
    unquiet_rank(alone);
    aniso_sched_finalize(alone ? code : 0);
    return code;
}
