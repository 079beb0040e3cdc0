/* cli/main.c: `aniso <command> [options]`: dispatch to one command. */
#include <config.h>

#include <stdio.h>
#include <string.h>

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
    fprintf(fp, "\nRun 'aniso <command> --help' for a command's options.\n"
                "Exit status: 0 success, 1 a checked claim failed, 2 usage error,\n"
                "3 bad input data or N, 4 I/O or runtime failure.  See aniso(1).\n");
}

int
main(int argc, char **argv)
{
    const aniso_cli_command *c;

    aniso_cli_set_command_line(argc, argv);
    if (argc < 2) {
        usage(stderr);
        return ANISO_EXIT_USAGE;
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
    for (c = commands; c->name; c++)
        if (strcmp(argv[1], c->name) == 0)
            return c->run(argc - 1, argv + 1);
    fprintf(stderr, "aniso: unknown command '%s' (try 'aniso --help')\n", argv[1]);
    return ANISO_EXIT_USAGE;
}
