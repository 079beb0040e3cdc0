/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cli.c: shared command-line helpers (see cli.h). */
#include <config.h>

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <glob.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../core/error.h"
#include "../core/outfile.h"
#include "../core/sched.h"
#include "../verify/variance.h"
#include "../verify/integrand.h"
#include "cli.h"

int
aniso_cli_error(const char *cmd, int status)
{
    const char *msg = aniso_error_message();
    fprintf(stderr, "aniso %s: %s\n", cmd, msg[0] ? msg : aniso_strerror(status));
    switch (status) {
    case ANISO_SUCCESS: return ANISO_EXIT_OK;
    case ANISO_EFAILED: return ANISO_EXIT_FAIL;
    case ANISO_EINVAL: case ANISO_EFORMAT: case ANISO_EDOM: case ANISO_ENOTSUP:
        return ANISO_EXIT_DATA;
    default: return ANISO_EXIT_RUNTIME;
    }
}

/* aniso_cli_shown's per-thread ring, freed when its thread ends (a
 * progress callback may run on a library thread). */
typedef struct {
    char *text[16];
    unsigned next;
} shown_ring;
static pthread_key_t shown_key;
static pthread_once_t shown_once = PTHREAD_ONCE_INIT;

static void
shown_ring_free(void *p)
{
    shown_ring *r = p;
    size_t i;
    for (i = 0; i < 16; i++)
        free(r->text[i]);
    free(r);
}

static void
shown_key_make(void)
{
    if (pthread_key_create(&shown_key, shown_ring_free) != 0)
        shown_key = (pthread_key_t) -1;
}

const char *
aniso_cli_shown(const char *s)
{
    shown_ring *r;
    char **slot;
    pthread_once(&shown_once, shown_key_make);
    if (!(r = pthread_getspecific(shown_key))) {
        if (!(r = calloc(1, sizeof *r)) || pthread_setspecific(shown_key, r) != 0) {
            free(r);
            return "?";
        }
    }
    slot = &r->text[r->next++ % 16];
    free(*slot);
    *slot = aniso_pointset_escape(s ? s : "");
    return *slot ? *slot : "?";
}

/* fmt's text formatted and, when it holds a control character (a raw
 * name), escaped (aniso_cli_shown), so the one line that a usage error or
 * a note is stays one line whatever it quotes.  A line without one is
 * printed as it is: the library's messages it may quote are escaped
 * already, and escaping them again would double their backslashes. */
static void
put_escaped(const char *fmt, va_list ap)
{
    char line[2048];
    const unsigned char *p;
    vsnprintf(line, sizeof line, fmt, ap);
    for (p = (const unsigned char *) line; *p && *p >= 0x20 && *p != 0x7f; p++)
        ;
    fputs(*p ? aniso_cli_shown(line) : line, stderr);
}

int
aniso_cli_usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "aniso %s: ", cmd);
    va_start(ap, fmt);
    put_escaped(fmt, ap);
    va_end(ap);
    fprintf(stderr, " (try 'aniso %s --help')\n", cmd);
    return ANISO_EXIT_USAGE;
}

int
aniso_cli_parse_u64(const char *cmd, const char *opt, const char *s, uint64_t *out)
{
    char *end;
    unsigned long long v;
    if (!s || !*s || *s == '-')
        return aniso_cli_usage_error(cmd, "%s needs a non-negative integer, not '%s'", opt,
                                     s ? s : "");
    errno = 0;
    v = strtoull(s, &end, 10);
    if (errno || *end)
        return aniso_cli_usage_error(cmd, "%s needs a non-negative integer, not '%s'", opt, s);
    *out = v;
    return 0;
}

int
aniso_cli_parse_size(const char *cmd, const char *opt, const char *s, size_t *out)
{
    uint64_t v = 0;
    int st = aniso_cli_parse_u64(cmd, opt, s, &v);
    if (st)
        return st;
    if (v > (uint64_t) SIZE_MAX / 2)
        return aniso_cli_usage_error(cmd, "%s value '%s' is too large", opt, s);
    *out = (size_t) v;
    return 0;
}

int
aniso_cli_parse_double(const char *cmd, const char *opt, const char *s, double *out)
{
    char *end;
    double v;
    if (!s || !*s)
        return aniso_cli_usage_error(cmd, "%s needs a number", opt);
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end || !isfinite(v))
        return aniso_cli_usage_error(cmd, "%s needs a finite number, not '%s'", opt, s);
    *out = v;
    return 0;
}

int
aniso_cli_parse_range(const char *cmd, const char *opt, const char *s, size_t *lo, size_t *hi)
{
    char buf[128];
    char *colon;
    int st;
    if (!s || strlen(s) >= sizeof buf || !(colon = strchr(s, ':')))
        return aniso_cli_usage_error(cmd, "%s needs LO:HI, not '%s'", opt, s ? s : "");
    strcpy(buf, s);
    colon = buf + (colon - s);
    *colon = '\0';
    if ((st = aniso_cli_parse_size(cmd, opt, buf, lo)))
        return st;
    if ((st = aniso_cli_parse_size(cmd, opt, colon + 1, hi)))
        return st;
    if (*lo < 1 || *lo > *hi)
        return aniso_cli_usage_error(cmd, "%s needs 1 <= LO <= HI, not '%s'", opt, s);
    return 0;
}

static int
parse_list(const char *cmd, const char *opt, const char *s, size_t max, size_t *count,
           int (*one)(const char *, const char *, const char *, void *, size_t), void *out)
{
    char buf[4096];
    char *tok, *save = NULL;
    size_t n = 0;
    int st;
    if (!s || !*s || strlen(s) >= sizeof buf)
        return aniso_cli_usage_error(cmd, "%s needs a comma-separated list", opt);
    strcpy(buf, s);
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (n == max)
            return aniso_cli_usage_error(cmd, "%s takes at most %zu values", opt, max);
        if ((st = one(cmd, opt, tok, out, n)))
            return st;
        n++;
    }
    if (n == 0)
        return aniso_cli_usage_error(cmd, "%s needs at least one value", opt);
    *count = n;
    return 0;
}

static int
one_double(const char *cmd, const char *opt, const char *tok, void *out, size_t i)
{
    return aniso_cli_parse_double(cmd, opt, tok, (double *) out + i);
}

static int
one_size(const char *cmd, const char *opt, const char *tok, void *out, size_t i)
{
    return aniso_cli_parse_size(cmd, opt, tok, (size_t *) out + i);
}

int
aniso_cli_parse_doubles(const char *cmd, const char *opt, const char *s, double *out,
                        size_t max, size_t *count)
{
    return parse_list(cmd, opt, s, max, count, one_double, out);
}

int
aniso_cli_parse_sizes(const char *cmd, const char *opt, const char *s, size_t *out,
                      size_t max, size_t *count)
{
    return parse_list(cmd, opt, s, max, count, one_size, out);
}

static char command_line[4096];

/* Append one argument to command_line, quoted for a POSIX shell.  An
 * argument with a control character (a newline could inject a data row
 * after "# command:") or a quote is written inside $'...' with the escapes
 * of aniso_pointset_escape (\n \r \t \\ \xHH, all of which $'...'
 * reads back) and \' for a quote, so the record stays one line and every
 * header writer can print it as it is. */
static size_t
append_arg(size_t len, const char *a, int first)
{
    const size_t cap = sizeof command_line;
    const unsigned char *p;
    int ctrl = 0, quote = strpbrk(a, " \t'\"$\\;|&*?") != NULL || !*a;
    char *esc;

    for (p = (const unsigned char *) a; *p; p++)
        if (*p < 0x20 || *p == 0x7f || *p == '\'')
            ctrl = 1;
    if (!first && len + 1 < cap)
        command_line[len++] = ' ';
    if (!ctrl) {
        int w = snprintf(command_line + len, cap - len, "%s%s%s", quote ? "'" : "", a,
                         quote ? "'" : "");
        return w < 0 ? len : len + (size_t) w < cap ? len + (size_t) w : cap - 1;
    }
    if (!(esc = aniso_pointset_escape(a))) {
        aniso_error_clear(); /* provenance only: leave the argument out */
        command_line[len] = '\0';
        return len;
    }
    if (len + 2 < cap) {
        command_line[len++] = '$';
        command_line[len++] = '\'';
    }
    for (p = (const unsigned char *) esc; *p && len + 3 < cap; p++) {
        if (*p == '\'')
            command_line[len++] = '\\';
        command_line[len++] = (char) *p;
    }
    free(esc);
    if (len + 1 < cap)
        command_line[len++] = '\'';
    command_line[len] = '\0';
    return len;
}

/* A write to a pipe or FIFO whose reader has gone raises SIGPIPE, whose
 * default action killed aniso with status 141; aniso(1) promises exit 4
 * for a failed write.  The handler removes the temporary files, says why
 * and exits 4 at once (a closed pipe means nobody wants the rest), using
 * only async-signal-safe calls.  A handler rather than SIG_IGN: an ignored
 * SIGPIPE would be inherited by the sampler programs aniso runs. */
static void
on_sigpipe(int sig)
{
    static const char msg[] = "aniso: write error: Broken pipe (the reader of a pipe or FIFO "
                              "went away)\n";
    (void) sig;
    aniso_outfile_remove_temporaries();
    if (write(STDERR_FILENO, msg, sizeof msg - 1) < 0) {
        /* nothing more can be said */
    }
    _exit(ANISO_EXIT_RUNTIME);
}

void
aniso_cli_init_process(void)
{
    struct sigaction sa;
    /* The per-thread OpenMP clamp and GSL's handler before anything runs:
     * the main thread's first parallel region may come before the first
     * allocation check. */
    aniso_init();
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigpipe;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGPIPE, &sa, NULL);
}

void
aniso_cli_set_command_line(int argc, char **argv)
{
    int i;
    size_t len = 0;
    command_line[0] = '\0';
    for (i = 0; i < argc && len + 8 < sizeof command_line; i++)
        len = append_arg(len, argv[i], i == 0);
}

const char *
aniso_cli_command_line(void)
{
    return command_line;
}

int
aniso_cli_stderr_is_tty(void)
{
    return isatty(STDERR_FILENO);
}

static int outcome_agreed;

void
aniso_cli_outcome_agreed(void)
{
    outcome_agreed = 1;
}

int
aniso_cli_outcome_is_agreed(void)
{
    return outcome_agreed;
}

json_t *
aniso_cli_json_number(double x)
{
    return isfinite(x) ? json_real(x) : json_null();
}

json_t *
aniso_cli_json_pair(const double v[2])
{
    json_t *a = json_array();
    json_array_append_new(a, aniso_cli_json_number(v[0]));
    json_array_append_new(a, aniso_cli_json_number(v[1]));
    return a;
}

/* ---- option groups ------------------------------------------------------ */

void
aniso_cli_common_init(aniso_cli_common *c)
{
    memset(c, 0, sizeof *c);
    c->seed = 1;
    c->R = 1;
    c->timeout = 60.0;
    c->ratio = 2.0;
}

static size_t
edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b), i, j, prev[64], cur[64];
    if (la >= 63 || lb >= 63)
        return (size_t) -1;
    for (j = 0; j <= lb; j++)
        prev[j] = j;
    for (i = 1; i <= la; i++) {
        cur[0] = i;
        for (j = 1; j <= lb; j++) {
            size_t sub = prev[j - 1] + (a[i - 1] != b[j - 1]);
            size_t del = prev[j] + 1, ins = cur[j - 1] + 1;
            cur[j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
        }
        memcpy(prev, cur, (lb + 1) * sizeof *prev);
    }
    return prev[lb];
}

const char *
aniso_cli_suggest(const char *word, const char *const *names, size_t count)
{
    const char *best = NULL, *prefix = NULL;
    size_t i, bestd = (size_t) -1, nprefix = 0, wl = strlen(word);
    /* Two edits catch a swapped or doubled letter; short words get one so
     * that 'ab' does not suggest every two-letter name. */
    size_t limit = wl <= 3 ? 1 : 2;
    if (!wl)
        return NULL;
    for (i = 0; i < count; i++) {
        size_t d;
        if (!names[i])
            continue;
        d = edit_distance(word, names[i]);
        if (d < bestd) {
            bestd = d;
            best = names[i];
        }
        if (strncmp(names[i], word, wl) == 0) {
            prefix = names[i];
            nprefix++;
        }
    }
    if (bestd <= limit)
        return best;
    return nprefix == 1 ? prefix : NULL;
}

void
aniso_cli_note(const aniso_cli_common *c, const char *cmd, const char *fmt, ...)
{
    va_list ap;
    if (c && c->quiet)
        return;
    fprintf(stderr, "aniso %s: ", cmd);
    va_start(ap, fmt);
    put_escaped(fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* The shared groups' options, bound to c's fields.  Returns how many. */
static size_t
group_opts(aniso_cli_common *c, unsigned g, aniso_cli_opt *o)
{
    size_t k = 0;
    const double maxn = (double) ANISO_CLI_MAX_N;
#define OPT(...) (o[k++] = (aniso_cli_opt) { __VA_ARGS__ })
    if (g & ANISO_CLI_SOURCE) {
        if (g & ANISO_CLI_SAMPLER_REPEAT)
            OPT("sampler", 's', ANISO_CLI_STRINGS, c->samplers, 0, 0, 0, "NAME",
                "built-in sampler (see 'aniso samplers') or 'exec:CMD';\nrepeat it for "
                "several", .cap = ANISO_CLI_MAX_INPUTS, .count = &c->nsamplers);
        else
            OPT("sampler", 's', ANISO_CLI_STRING, &c->sampler, 0, 0, 0, "NAME",
                "built-in sampler (see 'aniso samplers') or 'exec:CMD'", .seen = NULL);
        OPT("input", 'i', ANISO_CLI_STRINGS, c->inputs, 0, 0, 0, "FILE",
            "read points instead (aniso, UTK, PSA or CSV format);\nrepeat it: files "
            "with the same N are realisations\nof that N (a PSA file holds one set)",
            .cap = ANISO_CLI_MAX_INPUTS, .count = &c->ninputs);
        OPT("dim", 'd', ANISO_CLI_SIZE, &c->dim, 1, ANISO_MAX_DIM, 0, "D",
            "the sampler's dimension (default: its own)", .seen = &c->have_dim);
        OPT("wrap", 0, ANISO_CLI_FLAG, &c->wrap, 0, 0, 0, NULL,
            "with --input: fold coordinates onto [0,1)", .seen = NULL);
        OPT("columns", 0, ANISO_CLI_STRING, &c->columns_text, 0, 0, 0, "LIST",
            "with --input: the point is these fields of each\nrow, numbered from 1 as cut(1) "
            "(e.g. 2,3)", .seen = NULL);
        OPT("timeout", 0, ANISO_CLI_DOUBLE, &c->timeout, 0, ANISO_CLI_MAX_TIMEOUT,
            ANISO_CLI_OPEN_MIN, "SEC", "time limit per run of an exec: sampler (default 60;\n"
            "with {count}, per set of the batch)", .seen = NULL);
        OPT("jobs", 0, ANISO_CLI_SIZE, &c->jobs, 1, ANISO_CLI_MAX_JOBS, 0, "J",
            "exec: sampler runs at once (default: the thread\ncount); the results do not "
            "depend on it", .seen = NULL);
    }
    if (g & ANISO_CLI_SWEEP) {
        /* -n is one N, --n a list: both fill n_list */
        OPT(NULL, 'n', ANISO_CLI_SIZES, c->n_list, 1, maxn, 0,
            (g & ANISO_CLI_SHORT_N_LIST) ? "LIST" : "N", c->help_n ? c->help_n : "one N",
            .cap = (g & ANISO_CLI_SHORT_N_LIST) ? ANISO_CLI_MAX_NLIST : 1,
            .count = &c->n_count);
        OPT("n", 0, ANISO_CLI_SIZES, c->n_list, 1, maxn, 0, "LIST",
            "N values, comma-separated (a sweep)", .cap = ANISO_CLI_MAX_NLIST,
            .count = &c->n_count);
    } else if (g & ANISO_CLI_N) {
        OPT("n", 'n', ANISO_CLI_SIZES, c->n_list, 1, maxn, 0, "N",
            c->help_n ? c->help_n : "points per realisation", .cap = 1, .count = &c->n_count);
    }
    if (g & ANISO_CLI_SWEEP) {
        OPT("n-range", 0, ANISO_CLI_RANGE, c->n_range, 1, maxn, 0, "LO:HI",
            "sweep N over the sampler's valid values in [LO,HI]", .seen = &c->have_range);
        OPT("ratio", 0, ANISO_CLI_DOUBLE, &c->ratio, 1.1, 1e6, 0, "X",
            "spacing of the sweep (default 2; also --n-ratio)", .seen = &c->have_ratio);
        OPT("n-ratio", 0, ANISO_CLI_DOUBLE, &c->ratio, 1.1, 1e6, ANISO_CLI_HIDDEN, "X", NULL,
            .seen = &c->have_ratio);
    }
    if (g & ANISO_CLI_REALIZATIONS) {
        OPT("realizations", 'r', ANISO_CLI_SIZE, &c->R, 1, (double) ANISO_CLI_MAX_R, 0, "R",
            c->help_r ? c->help_r : "realisations (also --realisations)", .seen = &c->have_r);
        OPT("realisations", 0, ANISO_CLI_SIZE, &c->R, 1, (double) ANISO_CLI_MAX_R,
            ANISO_CLI_HIDDEN, "R", NULL, .seen = &c->have_r);
    }
    if (g & ANISO_CLI_SEED)
        OPT("seed", 0, ANISO_CLI_U64, &c->seed, 0, 0, 0, "S",
            "seed (default 1); same seed, same bits", .seen = &c->have_seed);
    if (g & ANISO_CLI_ROUND)
        OPT("round", 0, ANISO_CLI_FLAG, &c->round, 0, 0, 0, NULL,
            "use the nearest N the sampler can make (says so\non standard error when N changes)", .seen = NULL);
    if (g & ANISO_CLI_OUTPUT)
        OPT("output", 'o', ANISO_CLI_STRING, &c->output, 0, 0, 0,
            c->arg_output ? c->arg_output : "PREFIX",
            c->help_output ? c->help_output : "output prefix", .seen = &c->have_output);
    if (g & ANISO_CLI_JSON)
        OPT("json", 0, ANISO_CLI_FLAG, &c->json, 0, 0, 0, NULL,
            "print JSON on standard output", .seen = NULL);
    if (g & ANISO_CLI_SIZES_PRESET)
        OPT("sizes", 0, ANISO_CLI_STRING, &c->sizes_text, 0, 0, 0, "NAME",
            "sweep sizes: quick (seconds), default, paper (the\nsupplementary's N and R; "
            "minutes per sampler);\n-n, --n-range, -r and the like override it", .seen = &c->have_sizes);
    if (g & ANISO_CLI_QUIET)
        OPT("quiet", 'q', ANISO_CLI_FLAG, &c->quiet, 0, 0, 0, NULL,
            "no progress or notes on standard error (errors\nare still printed)", .seen = NULL);
    OPT("max-memory", 0, ANISO_CLI_STRING, &c->max_memory, 0, 0, 0, "SIZE",
        "memory limit, e.g. 4G or 512M (default: half the\nmachine's memory, or "
        "ANISO_MAX_MEMORY)", .seen = NULL);
    OPT("max-output", 0, ANISO_CLI_STRING, &c->max_output, 0, 0, 0, "SIZE",
        "largest output file an option may ask for, e.g.\n4G (default 1G; a spectrum CSV "
        "is refused before\nit is computed)", .seen = NULL);
#undef OPT
    return k;
}

static void
range_text(const aniso_cli_opt *o, char *buf, size_t len)
{
    if (o->kind == ANISO_CLI_DOUBLE || o->kind == ANISO_CLI_DOUBLES)
        snprintf(buf, len, "%s%g, %g%s", (o->flags & ANISO_CLI_OPEN_MIN) ? "(" : "[", o->min,
                 o->max, (o->flags & ANISO_CLI_OPEN_MAX) ? ")" : "]");
    else
        snprintf(buf, len, "%.0f..%.0f", o->min, o->max);
}

/* One scalar value of o's kind (or of a list element's kind) into out. */
static int
parse_scalar(const char *cmd, const char *opt, const aniso_cli_opt *o, const char *s,
             void *out)
{
    char range[96], *end;
    int is_int = o->kind == ANISO_CLI_SIZE || o->kind == ANISO_CLI_SIZES
                 || o->kind == ANISO_CLI_RANGE;
    double v;
    range_text(o, range, sizeof range);
    errno = 0;
    v = strtod(s, &end);
    if (!*s || end == s || *end || !isfinite(v))
        return aniso_cli_usage_error(cmd, "%s needs %s in %s, not '%s'", opt,
                                     is_int ? "an integer" : "a number", range, s);
    if (is_int && (v != floor(v) || strpbrk(s, "xX")))
        return aniso_cli_usage_error(cmd, "%s needs an integer in %s, not '%s'", opt, range, s);
    if (v < o->min || v > o->max || ((o->flags & ANISO_CLI_OPEN_MIN) && v == o->min)
        || ((o->flags & ANISO_CLI_OPEN_MAX) && v == o->max))
        return aniso_cli_usage_error(cmd, "%s must be in %s, not '%s'", opt, range, s);
    if (is_int) {
        /* exact for the decimal digits strtod may have rounded */
        unsigned long long u = strtoull(s, &end, 10);
        *(size_t *) out = *end ? (size_t) v : (size_t) u;
    } else {
        *(double *) out = v;
    }
    return 0;
}

static int
set_value(const char *cmd, const char *opt, const aniso_cli_opt *o, const char *arg)
{
    char buf[4096], *tok, *save = NULL;
    size_t n = 0;
    int st;
    if (o->seen)
        *o->seen = 1;
    if (o->kind != ANISO_CLI_FLAG && (!arg || !*arg))
        return aniso_cli_usage_error(cmd, "%s needs a value (%s)", opt, o->arg ? o->arg : "");
    switch (o->kind) {
    case ANISO_CLI_FLAG: *(int *) o->target = 1; return 0;
    case ANISO_CLI_STRING: *(const char **) o->target = arg; return 0;
    case ANISO_CLI_STRINGS:
        if (*o->count == o->cap)
            return aniso_cli_usage_error(cmd, "%s is given more than %zu times", opt, o->cap);
        ((const char **) o->target)[(*o->count)++] = arg;
        return 0;
    case ANISO_CLI_U64: return aniso_cli_parse_u64(cmd, opt, arg, (uint64_t *) o->target);
    case ANISO_CLI_SIZE:
    case ANISO_CLI_DOUBLE: return parse_scalar(cmd, opt, o, arg, o->target);
    case ANISO_CLI_RANGE: {
        size_t *r = o->target;
        const char *colon = strchr(arg, ':');
        if (!colon || strlen(arg) >= sizeof buf)
            return aniso_cli_usage_error(cmd, "%s needs LO:HI, not '%s'", opt, arg);
        memcpy(buf, arg, (size_t) (colon - arg));
        buf[colon - arg] = '\0';
        if ((st = parse_scalar(cmd, opt, o, buf, &r[0]))
            || (st = parse_scalar(cmd, opt, o, colon + 1, &r[1])))
            return st;
        if (r[0] > r[1])
            return aniso_cli_usage_error(cmd, "%s needs LO <= HI, not '%s'", opt, arg);
        return 0;
    }
    case ANISO_CLI_SIZES:
    case ANISO_CLI_DOUBLES:
        if (strlen(arg) >= sizeof buf)
            return aniso_cli_usage_error(cmd, "%s: list too long", opt);
        strcpy(buf, arg);
        for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
            void *slot = o->kind == ANISO_CLI_SIZES ? (void *) ((size_t *) o->target + n)
                                                    : (void *) ((double *) o->target + n);
            if (n == o->cap)
                return o->cap == 1
                    ? aniso_cli_usage_error(cmd, "%s takes one value in 'aniso %s', not '%s'",
                                            opt, cmd, arg)
                    : aniso_cli_usage_error(cmd, "%s takes at most %zu values", opt, o->cap);
            if ((st = parse_scalar(cmd, opt, o, tok, slot)))
                return st;
            n++;
        }
        if (n == 0)
            return aniso_cli_usage_error(cmd, "%s needs at least one value", opt);
        *o->count = n;
        return 0;
    }
    return 0;
}

static const aniso_cli_opt help_opt = { "help", 'h', ANISO_CLI_FLAG, NULL, 0, 0, 0, NULL,
                                        "this help (also 'aniso help CMD')", .seen = NULL };

/* Every option of the command: the groups', its own, then --help.  The
 * array is malloc'ed. */
static aniso_cli_opt *
all_opts(const aniso_cli_spec *spec, aniso_cli_common *c, size_t *count)
{
    size_t own = 0, k;
    aniso_cli_opt *all;
    while (spec->opts && (spec->opts[own].name || spec->opts[own].letter))
        own++;
    all = malloc((own + 32) * sizeof *all);
    if (!all)
        return NULL;
    k = group_opts(c, spec->groups, all);
    if (own)
        memcpy(all + k, spec->opts, own * sizeof *all);
    k += own;
    all[k++] = help_opt;
    *count = k;
    return all;
}

static void
unknown_option(const char *cmd, const char *typed, const aniso_cli_opt *all, size_t count)
{
    const char *names[128];
    const char *word = typed, *hint;
    char *eq;
    char buf[128];
    size_t i, k = 0;
    while (*word == '-')
        word++;
    snprintf(buf, sizeof buf, "%s", word);
    if ((eq = strchr(buf, '=')))
        *eq = '\0';
    for (i = 0; i < count && k < 128; i++)
        if (all[i].name)
            names[k++] = all[i].name;
    hint = aniso_cli_suggest(buf, names, k);
    if (hint)
        aniso_cli_usage_error(cmd, "unknown option '%s' (did you mean '--%s'?)", typed, hint);
    else
        aniso_cli_usage_error(cmd, "unknown option '%s'", typed);
}

static int
check_sampler_name(const char *cmd, const char *spec)
{
    const aniso_sampler_type *const *types = aniso_sampler_types();
    const char *names[64], *hint;
    char known[1024] = "";
    size_t k = 0, len = 0;
    if (strncmp(spec, "exec:", 5) == 0) {
        const char *p = spec + 5;
        while (*p == ' ' || *p == '\t')
            p++;
        if (!*p)
            return aniso_cli_usage_error(cmd, "--sampler exec: needs a command, e.g. "
                                         "'exec:./mysampler {n} {seed}'");
        return 0;
    }
    if (aniso_sampler_type_lookup(spec))
        return 0;
    for (k = 0; types[k] && k < 64; k++) {
        names[k] = types[k]->name;
        len += (size_t) snprintf(known + len, len < sizeof known ? sizeof known - len : 0,
                                 "%s%s", k ? ", " : "", types[k]->name);
    }
    hint = aniso_cli_suggest(spec, names, k);
    if (hint)
        return aniso_cli_usage_error(cmd, "unknown sampler '%s' (did you mean '%s'?)", spec,
                                     hint);
    return aniso_cli_usage_error(cmd, "unknown sampler '%s' (known: %s; or exec:CMD)", spec,
                                 known);
}

/* The groups' rules between options. */
static int
check_groups(const aniso_cli_spec *spec, aniso_cli_common *c)
{
    const char *cmd = spec->name;
    unsigned g = spec->groups;
    int st;
    size_t i;
    if (g & ANISO_CLI_SAMPLER_REPEAT) {
        c->sampler = c->nsamplers ? c->samplers[0] : NULL;
        for (i = 1; i < c->nsamplers; i++)
            if ((st = check_sampler_name(cmd, c->samplers[i])))
                return st;
    }
    if (g & ANISO_CLI_SOURCE) {
        if (c->sampler && c->ninputs)
            return aniso_cli_usage_error(cmd, "give exactly one of --sampler and --input");
        if (!(g & ANISO_CLI_SOURCE_OPTIONAL) && !c->sampler && !c->ninputs)
            return aniso_cli_usage_error(cmd, "give exactly one of --sampler and --input");
        if (c->sampler && (st = check_sampler_name(cmd, c->sampler)))
            return st;
        if (c->ninputs && c->have_r && !(g & ANISO_CLI_INPUT_TAKES_R))
            return aniso_cli_usage_error(cmd, "-r/--realizations does not apply to --input "
                                         "(every realisation in the files is used)");
        if (c->ninputs && c->n_count)
            return aniso_cli_usage_error(cmd, "-n does not apply to --input (the files' N "
                                         "is used)");
        if (c->ninputs && c->have_range && !(g & ANISO_CLI_INPUT_TAKES_RANGE))
            return aniso_cli_usage_error(cmd, "--n-range needs --sampler (with --input, "
                                         "files of several N make the sweep)");
        if (c->ninputs && c->have_seed && !(g & ANISO_CLI_INPUT_TAKES_SEED))
            aniso_cli_note(c, cmd, "warning: --seed has no effect with --input (the points "
                           "are read, not generated)");
    }
    if (c->columns_text) {
        if (aniso_pointset_parse_columns(c->columns_text, c->columns, ANISO_MAX_DIM,
                                         &c->ncolumns))
            return aniso_cli_usage_error(cmd, "--columns: %s", aniso_error_message());
        if (!c->ninputs)
            return aniso_cli_usage_error(cmd, "--columns applies to --input files only");
    }
    if (c->max_memory) {
        size_t bytes = 0;
        if (aniso_memory_parse(c->max_memory, &bytes))
            return aniso_cli_usage_error(cmd, "--max-memory: %s", aniso_error_message());
        aniso_memory_set_limit(bytes);
    }
    if (c->max_output) {
        size_t bytes = 0;
        if (aniso_memory_parse(c->max_output, &bytes))
            return aniso_cli_usage_error(cmd, "--max-output: %s", aniso_error_message());
        aniso_output_set_limit(bytes);
    }
    if (c->have_range && c->n_count)
        return aniso_cli_usage_error(cmd, "give --n LIST or --n-range, not both");
    if (c->have_sizes) {
        aniso_sizes z;
        if (aniso_variance_sizes_parse(c->sizes_text, &z))
            return aniso_cli_usage_error(cmd, "--sizes: %s", aniso_error_message());
        c->sizes = (int) z;
    }
    if (c->have_output && c->output && !*c->output)
        return aniso_cli_usage_error(cmd, "-o needs a non-empty name");
    return 0;
}

int
aniso_cli_parse(const aniso_cli_spec *spec, aniso_cli_common *c, int argc, char **argv)
{
    const char *cmd = spec->name;
    size_t count = 0, i, k = 0, nlong = 0;
    aniso_cli_opt *all;
    struct option *lo = NULL;
    char shorts[128] = ":";
    int ch, st = ANISO_CLI_RUN;

    c->groups = spec->groups;
    if (!(all = all_opts(spec, c, &count)) || !(lo = calloc(count + 1, sizeof *lo))) {
        free(all);
        fprintf(stderr, "aniso %s: out of memory\n", cmd);
        return ANISO_EXIT_RUNTIME;
    }
    k = 1;
    for (i = 0; i < count; i++) {
        if (all[i].name)
            lo[nlong++] = (struct option) { all[i].name,
                                            all[i].kind == ANISO_CLI_FLAG ? no_argument
                                                                          : required_argument,
                                            NULL, (int) (256 + i) };
        if (all[i].letter && k + 3 < sizeof shorts) {
            shorts[k++] = (char) all[i].letter;
            if (all[i].kind != ANISO_CLI_FLAG)
                shorts[k++] = ':';
        }
    }
    shorts[k] = '\0';
    opterr = 0;
    optind = 1;
    while (st == ANISO_CLI_RUN && (ch = getopt_long(argc, argv, shorts, lo, NULL)) != -1) {
        const aniso_cli_opt *o = NULL;
        char name[80];
        if (ch == '?' || ch == ':') {
            char typed[80];
            if (optopt && optopt < 256)
                snprintf(typed, sizeof typed, "-%c", optopt);
            else
                snprintf(typed, sizeof typed, "%s", argv[optind - 1]);
            if (ch == ':') {
                st = aniso_cli_usage_error(cmd, "option '%s' needs a value", typed);
            } else {
                unknown_option(cmd, typed, all, count);
                st = ANISO_EXIT_USAGE;
            }
            break;
        }
        if (ch >= 256) {
            o = &all[ch - 256];
            snprintf(name, sizeof name, "--%s", o->name);
        } else {
            for (i = 0; i < count && !o; i++)
                if (all[i].letter == ch)
                    o = &all[i];
            snprintf(name, sizeof name, "-%c", ch);
        }
        if (!o->target) { /* --help */
            aniso_cli_help(spec, c);
            st = ANISO_EXIT_OK;
            break;
        }
        if ((st = set_value(cmd, name, o, optarg)) == 0)
            st = ANISO_CLI_RUN;
    }
    if (st == ANISO_CLI_RUN && optind < argc && (spec->groups & ANISO_CLI_ARGS)) {
        c->args = argv + optind;
        c->nargs = (size_t) (argc - optind);
    } else if (st == ANISO_CLI_RUN && optind < argc) {
        st = aniso_cli_usage_error(cmd, "unexpected argument '%s'", argv[optind]);
    }
    if (st == ANISO_CLI_RUN && (st = check_groups(spec, c)) == 0)
        st = ANISO_CLI_RUN;
    free(lo);
    free(all);
    return st;
}

void
aniso_cli_help(const aniso_cli_spec *spec, const aniso_cli_common *c)
{
    aniso_cli_common copy = *c;
    size_t count = 0, i;
    aniso_cli_opt *all = all_opts(spec, &copy, &count);
    printf("Usage: aniso %s\n\n%s\n\n", spec->usage, spec->description);
    for (i = 0; all && i < count; i++) {
        const aniso_cli_opt *o = &all[i];
        char head[64];
        const char *p, *nl;
        if ((o->flags & ANISO_CLI_HIDDEN) || !o->help)
            continue;
        if (o->letter && o->name)
            snprintf(head, sizeof head, "-%c, --%s%s%s", o->letter, o->name, o->arg ? " " : "",
                     o->arg ? o->arg : "");
        else if (o->letter)
            snprintf(head, sizeof head, "-%c %s", o->letter, o->arg ? o->arg : "");
        else
            snprintf(head, sizeof head, "    --%s%s%s", o->name, o->arg ? " " : "",
                     o->arg ? o->arg : "");
        for (p = o->help; p; p = nl ? nl + 1 : NULL) {
            nl = strchr(p, '\n');
            printf("  %-24s%s%.*s\n", p == o->help ? head : "",
                   strlen(head) >= 24 && p == o->help ? " " : "",
                   (int) (nl ? (size_t) (nl - p) : strlen(p)), p);
        }
    }
    free(all);
    if (spec->epilog)
        printf("\n%s", spec->epilog);
}

/* ---- the point source --------------------------------------------------- */

int
aniso_cli_sampler(const char *cmd, const aniso_cli_common *c, aniso_sampler **out)
{
    int st = aniso_sampler_alloc(c->sampler, c->dim, out);
    if (st)
        return aniso_cli_error(cmd, st);
    aniso_sampler_set_timeout(*out, c->timeout);
    aniso_sampler_set_jobs(*out, c->jobs);
    return 0;
}

int
aniso_cli_resolve_n(const char *cmd, const aniso_cli_common *c, aniso_sampler *s, size_t n,
                    size_t fallback, size_t *out)
{
    int st;
    if (n == 0 && fallback == 0)
        return aniso_cli_usage_error(cmd, "--sampler needs -n N (at least 1)");
    if (n == 0) {
        n = aniso_sampler_round_n(s, fallback);
    } else if (c->round) {
        size_t r = aniso_sampler_round_n(s, n);
        if (r != n)
            aniso_cli_note(c, cmd, "--round: N = %zu -> %zu (the nearest N '%s' can make)", n,
                           r, aniso_sampler_name(s));
        n = r;
    }
    if ((st = aniso_sampler_check_n(s, n)))
        return aniso_cli_error(cmd, st);
    *out = n;
    return 0;
}

size_t
aniso_cli_realizations(const aniso_cli_common *c, const aniso_sampler *s)
{
    return (aniso_sampler_is_deterministic(s) && !c->have_r) ? 1 : c->R;
}

int
aniso_cli_generate(const char *cmd, const aniso_cli_common *c, aniso_sampler *s, size_t n,
                   size_t R, aniso_pointset **out)
{
    size_t d = aniso_sampler_dim(s);
    int st;
    (void) c;
    if (n > ANISO_POINTSET_MAX_VALUES / d / R)
        return aniso_cli_usage_error(cmd, "N x d x R = %zu x %zu x %zu is above the limit of "
                                     "%zu coordinates; lower -n or -r", n, d, R,
                                     ANISO_POINTSET_MAX_VALUES);
    if ((st = aniso_sampler_generate(s, n, R, c->seed, out)))
        return aniso_cli_error(cmd, st);
    return 0;
}

void
aniso_cli_free_sets(aniso_pointset **sets, size_t count)
{
    size_t i;
    if (!sets)
        return;
    for (i = 0; i < count; i++)
        aniso_pointset_free(sets[i]);
    free(sets);
}

/* The realisations of sets[0..k-1] (one N, one d) as one set. */
static int
concat_sets(const char *cmd, char *const *names, aniso_pointset **sets, const size_t *files,
            size_t k, aniso_pointset **out)
{
    size_t n = aniso_pointset_n(sets[0]), d = aniso_pointset_dim(sets[0]), R = 0, i, r, at = 0;
    aniso_pointset *ps;
    for (i = 0; i < k; i++) {
        if (aniso_pointset_dim(sets[i]) != d) {
            fprintf(stderr, "aniso %s: %s has %zu-D points but %s has %zu-D\n", cmd,
                    aniso_cli_shown(names[files[i]]), aniso_pointset_dim(sets[i]),
                    aniso_cli_shown(names[files[0]]), d);
            return ANISO_EXIT_DATA;
        }
        R += aniso_pointset_realizations(sets[i]);
    }
    if (R > ANISO_POINTSET_MAX_VALUES / n / d)
        return aniso_cli_usage_error(cmd, "the --input files hold more than %zu coordinates "
                                     "together", ANISO_POINTSET_MAX_VALUES);
    if (!(ps = aniso_pointset_alloc(n, d, R)))
        return aniso_cli_error(cmd, ANISO_ENOMEM);
    for (i = 0; i < k; i++)
        for (r = 0; r < aniso_pointset_realizations(sets[i]); r++)
            memcpy(aniso_pointset_data(ps, at++), aniso_pointset_const_data(sets[i], r),
                   n * d * sizeof(double));
    aniso_pointset_set_source(ps, aniso_pointset_sampler(sets[0]), aniso_pointset_seed(sets[0]));
    *out = ps;
    return 0;
}

/* Names in natural order: digit runs compare as numbers, so set-2 comes
 * before set-10 (then byte order, so that the order is total). */
static int
natural_cmp(const void *pa, const void *pb)
{
    const char *a = *(const char *const *) pa, *b = *(const char *const *) pb;
    const char *a0 = a, *b0 = b;
    while (*a && *b) {
        if (isdigit((unsigned char) *a) && isdigit((unsigned char) *b)) {
            const char *ea = a, *eb = b;
            size_t la, lb;
            while (*a == '0' && isdigit((unsigned char) a[1]))
                a++;
            while (*b == '0' && isdigit((unsigned char) b[1]))
                b++;
            for (ea = a; isdigit((unsigned char) *ea); ea++)
                ;
            for (eb = b; isdigit((unsigned char) *eb); eb++)
                ;
            la = (size_t) (ea - a);
            lb = (size_t) (eb - b);
            if (la != lb)
                return la < lb ? -1 : 1;
            if (memcmp(a, b, la))
                return memcmp(a, b, la);
            a = ea;
            b = eb;
            continue;
        }
        if (*a != *b)
            return (unsigned char) *a < (unsigned char) *b ? -1 : 1;
        a++;
        b++;
    }
    if (*a || *b)
        return *a ? 1 : -1;
    return strcmp(a0, b0);
}

/* Most files one run reads (a folder of PSA files, one per realisation). */
#define MAX_INPUT_FILES 100000

static int
add_name(const char *cmd, char ***names, size_t *count, size_t *cap, const char *name)
{
    if (*count == MAX_INPUT_FILES)
        return aniso_cli_usage_error(cmd, "--input: more than %d files", MAX_INPUT_FILES);
    if (*count == *cap) {
        size_t nc = *cap ? 2 * *cap : 16;
        char **nn = realloc(*names, nc * sizeof *nn);
        if (!nn)
            return aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "out of memory"));
        *names = nn;
        *cap = nc;
    }
    if (!((*names)[*count] = strdup(name)))
        return aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "out of memory"));
    (*count)++;
    return 0;
}

/* The regular files of a folder, hidden ones left out, in natural order. */
static int
add_folder(const char *cmd, const char *dir, char ***names, size_t *count, size_t *cap)
{
    DIR *dp = opendir(dir);
    struct dirent *de;
    size_t start = *count;
    int st = 0;
    if (!dp) {
        fprintf(stderr, "aniso %s: %s: cannot open the folder: %s\n", cmd, aniso_cli_shown(dir),
                strerror(errno));
        return ANISO_EXIT_RUNTIME;
    }
    while (!st && (de = readdir(dp))) {
        char *path;
        struct stat sb;
        size_t len = strlen(dir) + strlen(de->d_name) + 2;
        if (de->d_name[0] == '.')
            continue;
        if (!(path = malloc(len))) {
            st = aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "out of memory"));
            break;
        }
        snprintf(path, len, "%s%s%s", dir, dir[strlen(dir) - 1] == '/' ? "" : "/", de->d_name);
        if (stat(path, &sb) == 0 && S_ISREG(sb.st_mode))
            st = add_name(cmd, names, count, cap, path);
        free(path);
    }
    closedir(dp);
    if (!st && *count == start) {
        fprintf(stderr, "aniso %s: %s: the folder holds no files\n", cmd, aniso_cli_shown(dir));
        return ANISO_EXIT_DATA;
    }
    if (!st)
        qsort(*names + start, *count - start, sizeof **names, natural_cmp);
    return st;
}

int
aniso_cli_expand_inputs(const char *cmd, const aniso_cli_common *c, char ***names,
                        size_t *count)
{
    size_t i, cap = 0;
    int st = 0;
    *names = NULL;
    *count = 0;
    for (i = 0; i < c->ninputs && !st; i++) {
        const char *in = c->inputs[i];
        struct stat sb;
        if (strcmp(in, "-") != 0 && stat(in, &sb) == 0 && S_ISDIR(sb.st_mode)) {
            st = add_folder(cmd, in, names, count, &cap);
        } else if (strcmp(in, "-") != 0 && stat(in, &sb) != 0 && strpbrk(in, "*?[")) {
            /* A quoted glob: the shell left it to us. */
            glob_t g;
            size_t k, start = *count;
            int gr = glob(in, GLOB_ERR, NULL, &g);
            if (gr == GLOB_NOMATCH) {
                fprintf(stderr, "aniso %s: --input %s: no file matches\n", cmd,
                        aniso_cli_shown(in));
                st = ANISO_EXIT_DATA;
            } else if (gr != 0) {
                fprintf(stderr, "aniso %s: --input %s: cannot expand the pattern\n", cmd,
                        aniso_cli_shown(in));
                st = ANISO_EXIT_RUNTIME;
            }
            for (k = 0; !st && k < g.gl_pathc; k++)
                if (stat(g.gl_pathv[k], &sb) == 0 && !S_ISDIR(sb.st_mode))
                    st = add_name(cmd, names, count, &cap, g.gl_pathv[k]);
            if (gr == 0)
                globfree(&g);
            if (!st)
                qsort(*names + start, *count - start, sizeof **names, natural_cmp);
        } else {
            st = add_name(cmd, names, count, &cap, in);
        }
    }
    if (st) {
        aniso_cli_free_names(*names, *count);
        *names = NULL;
        *count = 0;
    }
    return st;
}

void
aniso_cli_free_names(char **names, size_t count)
{
    size_t i;
    for (i = 0; names && i < count; i++)
        free(names[i]);
    free(names);
}

int
aniso_cli_read_inputs(const char *cmd, const aniso_cli_common *c, aniso_pointset ***sets,
                      size_t *count)
{
    size_t m = 0, i, j, k, ngroups = 0;
    char **names = NULL;
    aniso_pointset **read = NULL, **groups = NULL, **tmp = NULL;
    size_t *order = NULL;
    aniso_read_options ro;
    int st;

    *sets = NULL;
    *count = 0;
    if ((st = aniso_cli_expand_inputs(cmd, c, &names, &m)))
        return st;
    read = calloc(m ? m : 1, sizeof *read);
    order = malloc((m ? m : 1) * sizeof *order);
    groups = calloc(m ? m : 1, sizeof *groups);
    tmp = calloc(m ? m : 1, sizeof *tmp);
    if (!read || !order || !groups || !tmp) {
        st = aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "out of memory"));
        goto done;
    }
    memset(&ro, 0, sizeof ro);
    ro.wrap = c->wrap;
    ro.expect_dim = c->dim;
    ro.columns = c->ncolumns ? c->columns : NULL;
    ro.ncolumns = c->ncolumns;
    for (i = 0; i < m; i++) {
        /* mpirun gives standard input to rank 0 alone: the other ranks
         * would read nothing and fail on their own.  Every rank sees the
         * same argv, so all refuse alike (a usage error ends MPI cleanly). */
        if (strcmp(names[i], "-") == 0 && aniso_sched_size() > 1) {
            st = aniso_cli_usage_error(cmd, "-: points from standard input cannot be read "
                                            "under MPI (mpirun gives them to rank 0 only); "
                                            "write them to a file and name it");
            goto done;
        }
        if ((st = aniso_pointset_read(names[i], &ro, &read[i]))) {
            st = aniso_cli_error(cmd, st);
            goto done;
        }
        /* insertion sort by N, stable: files of one N keep their order */
        for (j = i; j > 0 && aniso_pointset_n(read[order[j - 1]]) > aniso_pointset_n(read[i]);
             j--)
            order[j] = order[j - 1];
        order[j] = i;
    }
    for (i = 0; i < m; i = j) {
        size_t n = aniso_pointset_n(read[order[i]]);
        for (j = i; j < m && aniso_pointset_n(read[order[j]]) == n; j++)
            tmp[j - i] = read[order[j]];
        k = j - i;
        if (k == 1) {
            groups[ngroups++] = tmp[0];
            read[order[i]] = NULL;
        } else if ((st = concat_sets(cmd, names, tmp, order + i, k, &groups[ngroups++]))) {
            ngroups--;
            goto done;
        }
    }
    *sets = groups;
    *count = ngroups;
    groups = NULL;
done:
    for (i = 0; read && i < m; i++)
        aniso_pointset_free(read[i]);
    free(read);
    free(order);
    free(tmp);
    aniso_cli_free_sets(groups, ngroups);
    aniso_cli_free_names(names, m);
    return st;
}

const char *
aniso_cli_inputs_text(const aniso_cli_common *c)
{
    static char buf[4096];
    size_t i, len = 0;
    buf[0] = '\0';
    for (i = 0; i < c->ninputs && len < sizeof buf; i++)
        len += (size_t) snprintf(buf + len, sizeof buf - len, "%s%s", i ? "," : "", c->inputs[i]);
    return buf;
}

char *
aniso_cli_source_escaped(const aniso_cli_common *c)
{
    return aniso_pointset_escape(c->sampler ? c->sampler : aniso_cli_inputs_text(c));
}

size_t
aniso_cli_default_freq(size_t n)
{
    size_t K = (size_t) (2.0 * ceil(sqrt((double) n)));
    return K < 32 ? 32 : K > ANISO_CLI_FREQ_CAP ? ANISO_CLI_FREQ_CAP : K;
}

int
aniso_cli_check_integrand(const char *cmd, const char *spec)
{
    const aniso_integrand_type *const *types = aniso_integrand_types();
    const aniso_integrand_type *t = aniso_integrand_type_lookup(spec);
    const char *names[64], *hint;
    char known[1024] = "", with_arg[128] = "";
    size_t i, n = 0, len = 0;

    /* A type that takes an argument (plugin:PATH) needs a non-empty one. */
    if (t && t->arg)
        return spec[strlen(t->name)] ? 0
               : aniso_cli_usage_error(cmd, "'%s' needs a %s after it (%s)", t->name, t->arg,
                                       t->description);
    if (t)
        return 0;
    for (i = 0; types[i]; i++) {
        if (types[i]->arg) {
            snprintf(with_arg, sizeof with_arg, "; or %s%s", types[i]->name, types[i]->arg);
            continue;
        }
        if (n < 64)
            names[n++] = types[i]->name;
        len += (size_t) snprintf(known + len, len < sizeof known ? sizeof known - len : 0,
                                 "%s%s", len ? ", " : "", types[i]->name);
    }
    hint = aniso_cli_suggest(spec, names, n);
    if (hint)
        return aniso_cli_usage_error(cmd, "unknown integrand '%s' (did you mean '%s'?)", spec,
                                     hint);
    return aniso_cli_usage_error(cmd, "unknown integrand '%s' (known: %s%s)", spec, known,
                                 with_arg);
}

/* The one reader of a claims file for verify and report (see cli.h). */
int
aniso_cli_read_claims(const char *cmd, const char *path, aniso_verify_user_claim *claims, size_t *n,
            size_t max)
{
    FILE *fp = fopen(path, "r");
    char line[256];
    size_t lineno = 0;
    if (!fp) {
        aniso_error(ANISO_EIO, "%s: cannot open the claims file", path);
        return aniso_cli_error(cmd, ANISO_EIO);
    }
    while (fgets(line, sizeof line, fp)) {
        char *h = strchr(line, '#'), *p = line, *e;
        lineno++;
        if (!strchr(line, '\n') && !feof(fp)) {
            /* A longer line would be read as two claims. */
            fclose(fp);
            return aniso_cli_usage_error(cmd, "%s:%zu: line longer than %zu characters", path,
                                         lineno, sizeof line - 2);
        }
        if (h)
            *h = '\0';
        e = p + strlen(p);
        while (e > p && (e[-1] == '\n' || e[-1] == '\r' || e[-1] == ' ' || e[-1] == '\t'))
            *--e = '\0';
        while (*p == ' ' || *p == '\t')
            p++;
        if (!*p)
            continue;
        if (*n == max) {
            fclose(fp);
            return aniso_cli_usage_error(cmd, "%s:%zu: more than %zu claims", path, lineno, max);
        }
        if (aniso_verify_claim_parse(p, &claims[*n])) {
            char msg[512];
            snprintf(msg, sizeof msg, "%s", aniso_error_message());
            fclose(fp);
            aniso_error(ANISO_EFORMAT, "%s:%zu: %s", path, lineno, msg);
            return aniso_cli_error(cmd, ANISO_EFORMAT);
        }
        (*n)++;
    }
    fclose(fp);
    return 0;
}
