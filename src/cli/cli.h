/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cli.h: what every `aniso <command>` shares: exit codes, error
 * printing and option-value parsing.  Commands hold no mathematics: they
 * parse options, call libaniso and print. */
#ifndef ANISO_CLI_H
#define ANISO_CLI_H

#include <stddef.h>
#include <stdint.h>

#include <jansson.h>

#include "../core/pointset.h"
#include "../samplers/sampler.h"
#include "../verify/verify.h"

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

/* The command line as one string (for provenance records); static storage.
 * Shell-quoted, control characters escaped (aniso_pointset_escape): it
 * holds no newline, so a header writer prints it as it is. */
const char *aniso_cli_command_line(void);
void aniso_cli_set_command_line(int argc, char **argv);

/* Process set-up, first thing in main: aniso_init() (OpenMP threads
 * clamped, GSL's abort off) and SIGPIPE -> exit 4 (removing temporary
 * files), as aniso(1)'s EXIT STATUS says. */
void aniso_cli_init_process(void);

/* A JSON number, or null for NaN and infinities (JSON has neither). */
json_t *aniso_cli_json_number(double x);

/* [lo, hi] of an interval, each as aniso_cli_json_number(). */
json_t *aniso_cli_json_pair(const double v[2]);

/* 1 when standard error is a terminal (progress bars only then). */
int aniso_cli_stderr_is_tty(void);

/* A command says that it reached its failing exit code after its last
 * MPI collective (e.g. report's count of problems, taken from the results
 * every rank holds), so no rank is left waiting for this one: main then
 * ends the run normally, each rank with its code (mpirun exits with the
 * first non-zero one), instead of aborting the ranks as for a failure
 * that may strand the others in a collective. */
void aniso_cli_outcome_agreed(void);
int aniso_cli_outcome_is_agreed(void);

/* ---- option groups: one table-driven parser ------------------------------
 *
 * A command describes its own options as a table of aniso_cli_opt (each
 * with its value's type, where it goes and its valid range) and names the
 * shared groups it takes; aniso_cli_parse() parses both, checks every value
 * against its range (exit 2 with the range), suggests the nearest option for
 * a typo, and prints the help (the groups' lines written once, here). */

/* Largest values the shared groups accept (stated in the error messages). */
#define ANISO_CLI_MAX_N ((size_t) 1 << 30)          /* the samplers' limit */
#define ANISO_CLI_MAX_R ((size_t) 1 << 31)          /* ANISO_POINTSET_MAX_VALUES */
#define ANISO_CLI_MAX_TIMEOUT 1e6                   /* seconds (11.6 days) */
#define ANISO_CLI_MAX_INPUTS 256
#define ANISO_CLI_MAX_NLIST 64
#define ANISO_CLI_MAX_JOBS 256                      /* aniso_sampler_set_jobs caps there */
/* The default spectrum window: max(32, 2 ceil(sqrt N)), capped here; the
 * same rule and cap as the library's default cone window (profile.c). */
#define ANISO_CLI_FREQ_CAP 512
#define ANISO_CLI_MAX_FREQ 4096

/* The shared groups. */
enum {
    ANISO_CLI_SOURCE = 1u << 0,       /* -s/--sampler, -i/--input..., -d/--dim, --wrap,
                                         --columns, --timeout, --jobs */
    ANISO_CLI_SEED = 1u << 1,         /* --seed */
    ANISO_CLI_N = 1u << 2,            /* -n N, --n N: one N */
    ANISO_CLI_SWEEP = 1u << 3,        /* --n LIST, --n-range LO:HI, --ratio (--n-ratio) */
    ANISO_CLI_REALIZATIONS = 1u << 4, /* -r/--realizations (--realisations) */
    ANISO_CLI_ROUND = 1u << 5,        /* --round */
    ANISO_CLI_OUTPUT = 1u << 6,       /* -o/--output */
    ANISO_CLI_JSON = 1u << 7,         /* --json */
    ANISO_CLI_QUIET = 1u << 8,        /* -q/--quiet */
    ANISO_CLI_SIZES_PRESET = 1u << 9, /* --sizes quick|default|paper (into sizes) */
    /* Policies rather than options: */
    ANISO_CLI_SOURCE_OPTIONAL = 1u << 16, /* neither --sampler nor --input is allowed */
    ANISO_CLI_INPUT_TAKES_R = 1u << 17,   /* -r means something with --input */
    ANISO_CLI_INPUT_TAKES_SEED = 1u << 18, /* --seed means something with --input */
    ANISO_CLI_ARGS = 1u << 19,            /* operands (prove's FILE...): args, nargs */
    ANISO_CLI_SHORT_N_LIST = 1u << 20,    /* with SWEEP: -n takes a LIST too, as --n */
    ANISO_CLI_SAMPLER_REPEAT = 1u << 21,  /* -s may be repeated: samplers, nsamplers
                                             (sampler is the first) */
    ANISO_CLI_INPUT_TAKES_RANGE = 1u << 22 /* --n-range selects among the files' N */
};

typedef enum {
    ANISO_CLI_FLAG,    /* no value: *(int *) target = 1 */
    ANISO_CLI_STRING,  /* *(const char **) target = the value */
    ANISO_CLI_STRINGS, /* repeatable: target is const char *[cap], *count */
    ANISO_CLI_SIZE,    /* *(size_t *) target: an integer in [min, max] */
    ANISO_CLI_U64,     /* *(uint64_t *) target: any non-negative integer */
    ANISO_CLI_DOUBLE,  /* *(double *) target: a finite number in [min, max] */
    ANISO_CLI_SIZES,   /* comma-separated integers in [min, max]: size_t[cap], *count */
    ANISO_CLI_DOUBLES, /* comma-separated numbers in [min, max]: double[cap], *count */
    ANISO_CLI_RANGE    /* LO:HI with min <= LO <= HI <= max: size_t[2] */
} aniso_cli_kind;

/* Flags of an option. */
enum {
    ANISO_CLI_OPEN_MIN = 1u << 0, /* min itself is not valid: (min, max] */
    ANISO_CLI_HIDDEN = 1u << 1,   /* an alias kept for old scripts: not in the help */
    ANISO_CLI_OPEN_MAX = 1u << 2  /* max itself is not valid: [min, max) */
};

typedef struct {
    const char *name;  /* long name without "--" (NULL: short only) */
    int letter;        /* short option, or 0 */
    aniso_cli_kind kind;
    void *target;
    double min, max;   /* valid values (numbers and list elements) */
    unsigned flags;
    const char *arg;   /* the value's name in the help ("K") */
    const char *help;  /* one line, or lines separated by '\n' */
    size_t cap;        /* lists: capacity of target */
    size_t *count;     /* lists: how many values were read */
    int *seen;         /* set to 1 when the option is given (may be NULL) */
} aniso_cli_opt;

/* What the shared groups parsed.  Set the defaults (aniso_cli_common_init,
 * then the command's own: R, output, ...) before aniso_cli_parse. */
typedef struct {
    unsigned groups;
    const char *sampler;
    const char *inputs[ANISO_CLI_MAX_INPUTS];
    size_t ninputs;
    size_t dim;              /* 0: the sampler's own */
    int wrap;
    double timeout;
    size_t jobs;             /* --jobs J (0: the thread count) */
    uint64_t seed;
    size_t n_list[ANISO_CLI_MAX_NLIST]; /* -n N or --n LIST, in the order given */
    size_t n_count;
    size_t n_range[2];
    double ratio;
    size_t R;
    int round;
    const char *output;
    int json, quiet;
    const char *sizes_text;  /* --sizes NAME as given */
    int sizes;               /* its aniso_sizes value (ANISO_SIZES_DEFAULT unless given) */
    int have_sizes;
    int have_seed, have_range, have_r, have_ratio, have_output, have_dim;
    const char *samplers[ANISO_CLI_MAX_INPUTS]; /* with SAMPLER_REPEAT: every -s */
    size_t nsamplers;
    const char *max_memory;  /* --max-memory SIZE (every command; applied by the parser) */
    const char *max_output;  /* --max-output SIZE (every command; applied by the parser) */
    const char *columns_text; /* --columns LIST (with --input) */
    size_t columns[ANISO_MAX_DIM]; /* the --columns list, numbered from 1 */
    size_t ncolumns;
    char **args;             /* with ANISO_CLI_ARGS: the operands after the options */
    size_t nargs;
    /* Help lines the command may override (NULL: the generic text). */
    const char *help_n, *help_r, *help_output, *arg_output;
} aniso_cli_common;

/* A command: its name, usage line(s), what it does, its groups and own
 * options (a table ending with a zero entry; may be NULL), and text after
 * the options. */
typedef struct {
    const char *name, *usage, *description;
    unsigned groups;
    const aniso_cli_opt *opts;
    const char *epilog;
} aniso_cli_spec;

/* Returned by aniso_cli_parse when the command should go on. */
#define ANISO_CLI_RUN (-1)

/* Every command that uses aniso_cli_parse also takes --max-memory SIZE
 * (the library's memory limit, set by the parser when it is given). */

/* Defaults: seed 1, R 1, timeout 60, ratio 2, output NULL. */
void aniso_cli_common_init(aniso_cli_common *c);

/* Parse argv (argv[0] is the command).  Returns ANISO_CLI_RUN, or the exit
 * status to return now (0 after --help, 2 for a usage error, with the
 * message printed).  Checks every value against its range and the groups'
 * rules: exactly one of --sampler and --input (unless SOURCE_OPTIONAL), a
 * known sampler name, -r or --seed with --input only where they apply. */
int aniso_cli_parse(const aniso_cli_spec *spec, aniso_cli_common *c, int argc, char **argv);

/* Print the command's help on standard output. */
void aniso_cli_help(const aniso_cli_spec *spec, const aniso_cli_common *c);

/* The entry of names[0..count-1] nearest to `word` when it is close enough
 * to be a typo (edit distance at most 2, or a unique prefix), else NULL. */
const char *aniso_cli_suggest(const char *word, const char *const *names, size_t count);

/* A note on stderr ("aniso CMD: ...") unless --quiet. */
void aniso_cli_note(const aniso_cli_common *c, const char *cmd, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* The command's sampler (with --timeout applied), or an exit status.  For
 * a built-in sampler -d is checked against its dimensions. */
int aniso_cli_sampler(const char *cmd, const aniso_cli_common *c, aniso_sampler **out);

/* The N to use: n (or `fallback` when 0) rounded with --round (saying so
 * on stderr when it changes) and checked; an exit status on failure. */
int aniso_cli_resolve_n(const char *cmd, const aniso_cli_common *c, aniso_sampler *s,
                        size_t n, size_t fallback, size_t *out);

/* -r, or 1 for a deterministic sampler when -r was not given. */
size_t aniso_cli_realizations(const aniso_cli_common *c, const aniso_sampler *s);

/* R realisations of N points, with N x d x R checked against
 * ANISO_POINTSET_MAX_VALUES first (exit 2 naming the limit). */
int aniso_cli_generate(const char *cmd, const aniso_cli_common *c, aniso_sampler *s,
                       size_t n, size_t R, aniso_pointset **out);

/* The --input names with folders and globs expanded: a folder gives its
 * regular files (hidden ones left out), a name holding * ? or [ that is no
 * existing file is a glob (quoted so that the shell left it); each in
 * natural order (set-2 before set-10).  A folder without files or a
 * pattern without a match is an error.  *names is malloc'ed; free with
 * aniso_cli_free_names.  An exit status on failure (printed). */
int aniso_cli_expand_inputs(const char *cmd, const aniso_cli_common *c, char ***names,
                            size_t *count);
void aniso_cli_free_names(char **names, size_t count);

/* The --input files (aniso_cli_expand_inputs) as point sets, one per N in
 * increasing N: files with the same N are realisations of that N (a PSA
 * file holds one set, so several files make several realisations),
 * concatenated in the order given (a folder's or glob's: by name).
 * *sets is malloc'ed; free with aniso_cli_free_sets.  An exit status on
 * failure. */
int aniso_cli_read_inputs(const char *cmd, const aniso_cli_common *c,
                          aniso_pointset ***sets, size_t *count);
void aniso_cli_free_sets(aniso_pointset **sets, size_t count);

/* The inputs joined by commas for provenance lines (static storage). */
const char *aniso_cli_inputs_text(const aniso_cli_common *c);

/* s as it may be shown on standard output or error: escaped by
 * aniso_pointset_escape (a newline in a sampler, input, claim or folder
 * name never starts a line of aniso's own).  The text lives in a
 * per-thread ring of 16 (so up to 16 in one printf); "?" when out of
 * memory. */
const char *aniso_cli_shown(const char *s);

/* The sampler, or the inputs joined by commas, escaped for one line of a
 * '#' header (aniso_pointset_escape: a newline in a name never starts a
 * data row).  Malloc'ed; NULL when out of memory. */
char *aniso_cli_source_escaped(const aniso_cli_common *c);

/* 0 when `spec` names a built-in integrand or is plugin:PATH with a path;
 * otherwise a usage error (exit 2) with the nearest name or the list.  For
 * `variance` and `verify` (run it before aniso_integrand_alloc). */
int aniso_cli_check_integrand(const char *cmd, const char *spec);

/* The default spectrum window for N points (see ANISO_CLI_FREQ_CAP). */
size_t aniso_cli_default_freq(size_t n);


/* Claims from the file path, one `KEY: RATE` per line ('#' starts a
 * comment), appended to claims[*n..max-1], as `verify --claims` and
 * `report --claims` read them; a bad line is a one-line error naming the
 * file and line, and the command's exit status is returned. */
int aniso_cli_read_claims(const char *cmd, const char *path, aniso_verify_user_claim *claims,
                          size_t *n, size_t max);

#endif
