/* cli/cli.h: what every `aniso <command>` shares: exit codes, error
 * printing and option-value parsing.  Commands hold no mathematics: they
 * parse options, call libaniso and print. */
#ifndef ANISO_CLI_H
#define ANISO_CLI_H

#include <stddef.h>
#include <stdint.h>

#include <jansson.h>

/* Exit codes (documented in aniso(1)). */
enum {
    ANISO_EXIT_OK = 0,      /* success; every check passed */
    ANISO_EXIT_FAIL = 1,    /* a checked claim or proof step failed */
    ANISO_EXIT_USAGE = 2,   /* bad command line */
    ANISO_EXIT_DATA = 3,    /* bad input data, or an N/d the sampler cannot do */
    ANISO_EXIT_RUNTIME = 4  /* I/O error, out of memory, user command failed */
};

/* Print "aniso CMD: <library message>" on stderr; return the exit code for
 * the library status. */
int aniso_cli_error(const char *cmd, int status);

/* Print "aniso CMD: <message>" and a hint to --help; return ANISO_EXIT_USAGE. */
int aniso_cli_usage_error(const char *cmd, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Parse a whole-string value; 0 on success, otherwise print a usage error
 * naming the option and return ANISO_EXIT_USAGE. */
int aniso_cli_parse_size(const char *cmd, const char *opt, const char *s, size_t *out);
int aniso_cli_parse_u64(const char *cmd, const char *opt, const char *s, uint64_t *out);
int aniso_cli_parse_double(const char *cmd, const char *opt, const char *s, double *out);
/* "lo:hi" with lo <= hi. */
int aniso_cli_parse_range(const char *cmd, const char *opt, const char *s, size_t *lo,
                          size_t *hi);
/* Comma-separated doubles, at most max; *count gets how many. */
int aniso_cli_parse_doubles(const char *cmd, const char *opt, const char *s, double *out,
                            size_t max, size_t *count);
/* Comma-separated sizes, at most max. */
int aniso_cli_parse_sizes(const char *cmd, const char *opt, const char *s, size_t *out,
                          size_t max, size_t *count);

/* The command line as one string (for provenance records); static storage. */
const char *aniso_cli_command_line(void);
void aniso_cli_set_command_line(int argc, char **argv);

/* A JSON number, or null for NaN and infinities (JSON has neither). */
json_t *aniso_cli_json_number(double x);

/* [lo, hi] of an interval, each as aniso_cli_json_number(). */
json_t *aniso_cli_json_pair(const double v[2]);

/* 1 when standard error is a terminal (progress bars only then). */
int aniso_cli_stderr_is_tty(void);

#endif
