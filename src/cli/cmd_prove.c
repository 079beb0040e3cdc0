/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_prove.c: `aniso prove [FILE...]`: check the derivations written
 * as claim files and print one row per step. */
#include <config.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <jansson.h>
#include <mpfr.h>

#include "../core/error.h"
#include "../theory/prove.h"
#include "cli.h"
#include "commands.h"

#ifndef ANISO_PKGDATADIR
#define ANISO_PKGDATADIR "/usr/local/share/aniso"
#endif

/* The help text before the options (names the installed proofs folder). */
static const char *
description(void)
{
    static char buf[2048];
    snprintf(buf, sizeof buf,
             "Check the supplementary material's derivations step by step.  Each claim\n"
             "file states its steps in a small expression language evaluated in MPFR:\n"
             "identities and inequalities certified by ball arithmetic over their box\n"
             "where possible, else at random points (to 1e-40), integrals against\n"
             "closed forms, limits, asymptotic rates fitted over a sweep, and Monte\n"
             "Carlo checks, which state the relative error they detect with\n"
             "probability 0.99 (\"detects X %%\").  Prints file, step, method, measured,\n"
             "expected, margin (positive when the step holds), what the verdict rests\n"
             "on and the verdict: PROVED (certified by ball arithmetic over the whole\n"
             "box), CHECKED (numerical evidence: sampled at k points, fitted over a\n"
             "sweep, Monte Carlo detecting x %%), FAILED (shown false) or UNDECIDED\n"
             "(out of time, precision or power; see proofs/README.md for what each\n"
             "verdict guarantees).\n\n"
             "With no FILE, checks every *.claim in $ANISO_PROOFS_DIR, else in the\n"
             "installed %s/proofs, else in ./proofs.", ANISO_PKGDATADIR);
    return buf;
}

static int
is_dir(const char *p)
{
    struct stat sb;
    return stat(p, &sb) == 0 && S_ISDIR(sb.st_mode);
}

static int
cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *) a, *(char *const *) b);
}

/* Every *.claim in dir, sorted; *n receives the count. */
static char **
list_claims(const char *dir, size_t *n)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char **v = NULL;
    size_t cap = 0;
    *n = 0;
    if (!d)
        return NULL;
    while ((e = readdir(d))) {
        size_t len = strlen(e->d_name);
        char *p;
        if (len < 7 || strcmp(e->d_name + len - 6, ".claim") != 0 || e->d_name[0] == '.')
            continue;
        if (*n == cap) {
            char **nv;
            cap = cap ? 2 * cap : 16;
            nv = realloc(v, cap * sizeof *v);
            if (!nv)
                break;
            v = nv;
        }
        p = malloc(strlen(dir) + len + 2);
        if (!p)
            break;
        sprintf(p, "%s/%s", dir, e->d_name);
        v[(*n)++] = p;
    }
    closedir(d);
    if (*n)
        qsort(v, *n, sizeof *v, cmp_str);
    return v;
}

static const char *
base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

static void
print_table(const aniso_prove_table *t, int verbose)
{
    size_t i, n = aniso_prove_table_size(t);
    int wf = 4, ws = 4, wm = 6, wme = 8, we = 8, wg = 6, wk = 4;
    for (i = 0; i < n; i++) {
        const aniso_prove_row *r = aniso_prove_table_row(t, i);
        int l;
        /* The widths of what is printed: a name with a control character
         * is shown escaped, longer than its raw bytes. */
        if ((l = (int) strlen(aniso_cli_shown(base_name(r->file)))) > wf) wf = l;
        if ((l = (int) strlen(aniso_cli_shown(r->step))) > ws) ws = l;
        if ((l = (int) strlen(r->method)) > wm) wm = l;
        if ((l = (int) strlen(r->measured)) > wme) wme = l;
        if ((l = (int) strlen(r->expected)) > we) we = l;
        if ((l = (int) strlen(r->margin)) > wg) wg = l;
        if ((l = (int) strlen(r->kind)) > wk) wk = l;
    }
    printf("%-*s  %-*s  %-*s  %-*s  %-*s  %-*s  %-*s  %s\n", wf, "file", ws, "step", wm,
           "method", wme, "measured", we, "expected", wg, "margin", wk, "kind", "result");
    for (i = 0; i < n; i++) {
        const aniso_prove_row *r = aniso_prove_table_row(t, i);
        printf("%-*s  %-*s  %-*s  %-*s  %-*s  %-*s  %-*s  %s\n", wf,
               aniso_cli_shown(base_name(r->file)), ws, aniso_cli_shown(r->step), wm, r->method, wme, r->measured, we, r->expected, wg, r->margin, wk,
               r->kind, aniso_prove_verdict_name(r->verdict));
        if ((verbose || !r->pass) && r->note[0])
            printf("    %s:%u: %s\n", aniso_cli_shown(r->file), r->line,
                   aniso_cli_shown(r->note));
    }
}

static json_t *
table_json(const aniso_prove_table *t, char **files, size_t nfiles, size_t malformed,
           double secs)
{
    json_t *o = json_object(), *steps = json_array(), *fl = json_array();
    size_t i, n = aniso_prove_table_size(t);
    for (i = 0; i < nfiles; i++)
        json_array_append_new(fl, json_string(files[i]));
    for (i = 0; i < n; i++) {
        const aniso_prove_row *r = aniso_prove_table_row(t, i);
        json_t *m = isfinite(r->margin_value) ? json_real(r->margin_value) : json_null();
        json_array_append_new(steps, json_pack("{s:s, s:s, s:i, s:s, s:s, s:s, s:s, s:o, s:b, "
                                               "s:f, s:s, s:s, s:s}",
                                               "file", r->file, "step", r->step,
                                               "line", (int) r->line, "method", r->method,
                                               "measured", r->measured,
                                               "expected", r->expected, "margin", r->margin,
                                               "margin_value", m, "pass", r->pass,
                                               "seconds", r->seconds, "note", r->note,
                                               "verdict",
                                               aniso_prove_verdict_name(r->verdict),
                                               "kind", r->kind));
    }
    json_object_set_new(o, "aniso_version", json_string(PACKAGE_VERSION));
    json_object_set_new(o, "command", json_string(aniso_cli_command_line()));
    json_object_set_new(o, "files", fl);
    json_object_set_new(o, "steps", steps);
    json_object_set_new(o, "passed", json_integer((json_int_t) (n - aniso_prove_table_failures(t))));
    json_object_set_new(o, "failed", json_integer((json_int_t) aniso_prove_table_failures(t)));
    json_object_set_new(o, "proved",
                        json_integer((json_int_t) aniso_prove_table_count(t, ANISO_PROVE_PROVED)));
    json_object_set_new(o, "checked",
                        json_integer((json_int_t) aniso_prove_table_count(t, ANISO_PROVE_CHECKED)));
    {
        json_t *sk = json_array();
        for (i = 0; i < aniso_prove_table_nskipped(t); i++)
            json_array_append_new(sk, json_string(aniso_prove_table_skipped(t, i)));
        json_object_set_new(o, "skipped", sk);
    }
    json_object_set_new(o, "refuted",
                        json_integer((json_int_t) aniso_prove_table_count(t, ANISO_PROVE_FAILED)));
    json_object_set_new(o, "undecided",
                        json_integer((json_int_t) aniso_prove_table_count(t,
                                                                          ANISO_PROVE_UNDECIDED)));
    json_object_set_new(o, "malformed_files", json_integer((json_int_t) malformed));
    json_object_set_new(o, "seconds", json_real(secs));
    return o;
}

/* The claim files of the proofs folder (malloc'ed names), or an exit status. */
static int
default_files(char ***files, size_t *nfiles)
{
    const char *env = getenv("ANISO_PROOFS_DIR");
    const char *dir;
    static char installed[4096];
    snprintf(installed, sizeof installed, "%s/proofs", ANISO_PKGDATADIR);
    dir = env && *env ? env : is_dir(installed) ? installed : "proofs";
    if (!is_dir(dir)) {
        fprintf(stderr, "aniso prove: no proofs directory '%s' (set ANISO_PROOFS_DIR or "
                "name claim files)\n", aniso_cli_shown(dir));
        return ANISO_EXIT_RUNTIME;
    }
    *files = list_claims(dir, nfiles);
    if (*nfiles == 0) {
        fprintf(stderr, "aniso prove: no *.claim files in '%s'\n", aniso_cli_shown(dir));
        free(*files);
        *files = NULL;
        return ANISO_EXIT_RUNTIME;
    }
    return 0;
}

int
aniso_cmd_prove(int argc, char **argv)
{
    aniso_prove_table *t = NULL;
    char **files = NULL;
    size_t nfiles = 0, i, malformed = 0;
    int allow_exec = 0;
    double time_limit = 120;
    const char *only = NULL, *require = NULL;
    int verbose = 0, exit_code = ANISO_EXIT_OK, own_list = 0, st;
    const aniso_cli_opt opts[] = {
        { "verbose", 'v', ANISO_CLI_FLAG, &verbose, 0, 0, 0, NULL,
          "the details of every step (worst point, error\nestimates)", .seen = NULL },
        { "allow-exec", 0, ANISO_CLI_FLAG, &allow_exec, 0, 0, 0, NULL,
          "let point sets run programs (pointset X exec:CMD);\nwithout it nothing is run "
          "and such steps are\nUNDECIDED", .seen = NULL },
        { "time-limit", 0, ANISO_CLI_DOUBLE, &time_limit, 0, 1e7, 0, "S",
          "CPU seconds per step, 0..1e7 (default 120, 0 =\nnone); a step that runs out is "
          "UNDECIDED", .seen = NULL },
        { "step", 0, ANISO_CLI_STRING, &only, 0, 0, 0, "NAME",
          "check only the steps called NAME (the others are\nskipped, unevaluated); "
          "none found is a usage\nerror", .seen = NULL },
        { "require", 0, ANISO_CLI_STRING, &require, 0, 0, 0, "WORD",
          "proved: exit 1 unless every step is PROVED\n(certified); checked (the default): "
          "CHECKED\nsteps pass too", .seen = NULL },
        { NULL, 0, ANISO_CLI_FLAG, NULL, 0, 0, 0, NULL, NULL, .seen = NULL }
    };
    aniso_cli_spec spec = { "prove",
                            "prove [FILE...] [--json] [--verbose] [--allow-exec] "
                            "[--time-limit S] [--step NAME] [--require proved|checked]",
                            description(), ANISO_CLI_JSON | ANISO_CLI_ARGS, opts,
                            "Exit status: 0 every step PROVED or CHECKED (with --require "
                            "proved: every\nstep PROVED), 1 a step FAILED or UNDECIDED (or "
                            "CHECKED under\n--require proved), 3 a malformed claim file (file:line on standard error; the "
                            "other files are still\nchecked), 4 a file that cannot be "
                            "read.\n" };
    aniso_cli_common c;
    clock_t c0 = clock();
    double secs;

    aniso_cli_common_init(&c);
    if ((st = aniso_cli_parse(&spec, &c, argc, argv)) != ANISO_CLI_RUN)
        return st;
    if (require && strcmp(require, "proved") != 0 && strcmp(require, "checked") != 0) {
        fprintf(stderr, "aniso prove: --require takes 'proved' or 'checked', not '%s'\n",
                aniso_cli_shown(require));
        return ANISO_EXIT_USAGE;
    }
    if (c.nargs) {
        files = c.args;
        nfiles = c.nargs;
    } else {
        if ((st = default_files(&files, &nfiles)))
            return st;
        own_list = 1;
    }
    if (!(t = aniso_prove_table_alloc())) {
        exit_code = aniso_cli_error("prove", ANISO_ENOMEM);
        goto out;
    }
    aniso_prove_table_set_allow_exec(t, allow_exec);
    aniso_prove_table_set_time_limit(t, time_limit);
    if (only && (st = aniso_prove_table_set_step(t, only))) {
        exit_code = aniso_cli_error("prove", st);
        goto out;
    }
    for (i = 0; i < nfiles; i++) {
        int st = aniso_prove_file(t, files[i]);
        if (st) {
            int code = aniso_cli_error("prove", st);
            malformed += st == ANISO_EFORMAT;
            /* a malformed file outranks failed steps; keep checking the rest */
            if (code > exit_code)
                exit_code = code;
        }
    }
    secs = (double) (clock() - c0) / CLOCKS_PER_SEC;
    if (only && aniso_prove_table_size(t) == 0 && exit_code == ANISO_EXIT_OK) {
        fprintf(stderr, "aniso prove: no step named '%s' in the files checked\n",
                aniso_cli_shown(only));
        exit_code = ANISO_EXIT_USAGE;
        goto out;
    }
    if (aniso_prove_table_failures(t) && exit_code == ANISO_EXIT_OK)
        exit_code = ANISO_EXIT_FAIL;
    if (require && strcmp(require, "proved") == 0 && exit_code == ANISO_EXIT_OK
        && aniso_prove_table_count(t, ANISO_PROVE_CHECKED))
        exit_code = ANISO_EXIT_FAIL;
    if (c.json) {
        json_t *o = table_json(t, files, nfiles, malformed, secs);
        char *text = json_dumps(o, JSON_INDENT(2));
        json_decref(o);
        if (text) {
            puts(text);
            free(text);
        } else if (exit_code == ANISO_EXIT_OK)
            exit_code = ANISO_EXIT_RUNTIME;
    } else {
        size_t n = aniso_prove_table_size(t);
        print_table(t, verbose);
        if (aniso_prove_table_nskipped(t)) {
            printf("\nskipped (--step %s): %zu step%s\n", aniso_cli_shown(only),
                   aniso_prove_table_nskipped(t),
                   aniso_prove_table_nskipped(t) == 1 ? "" : "s");
            for (i = 0; i < aniso_prove_table_nskipped(t); i++)
                printf("    %s\n", aniso_cli_shown(aniso_prove_table_skipped(t, i)));
        }
        printf("\n%zu step%s in %zu file%s: %zu proved, %zu checked, %zu failed, %zu "
               "undecided; %zu malformed file%s (%.2f s CPU)\n", n, n == 1 ? "" : "s", nfiles,
               nfiles == 1 ? "" : "s", aniso_prove_table_count(t, ANISO_PROVE_PROVED),
               aniso_prove_table_count(t, ANISO_PROVE_CHECKED),
               aniso_prove_table_count(t, ANISO_PROVE_FAILED),
               aniso_prove_table_count(t, ANISO_PROVE_UNDECIDED), malformed,
               malformed == 1 ? "" : "s", secs);
    }
out:
    aniso_prove_table_free(t);
    if (own_list) {
        for (i = 0; i < nfiles; i++)
            free(files[i]);
        free(files);
    }
    mpfr_free_cache();
    return exit_code;
}
