/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_report.c: `aniso report`: an HTML convergence report per sampler
 * (and a page comparing all built-in samplers). */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "../report/report.h"
#include "cli.h"
#include "commands.h"

int aniso_cmd_report(int argc, char **argv);

static const char description[] =
    "Writes a convergence report per sampler: DIR/NAME/index.html (one self-contained\n"
    "page: the point set, its expected spectra, radial mean and anisotropy, directional\n"
    "profiles with the fitted monomial and knee, the per-direction b_k, N_k, c_k, the\n"
    "variance convergence per integrand class with the predicted rates, the verdicts of\n"
    "`aniso verify` and the status of `aniso prove`), DIR/NAME/report.json with every\n"
    "number and its provenance (schema: doc/report-schema.json), and every figure as\n"
    "PNG and SVG with its CSV data and the gnuplot script that drew it.  --all does\n"
    "every built-in sampler and writes DIR/index.html comparing them; so do several\n"
    "--sampler.  --input takes one point file per N (repeat the option, or give a folder\n"
    "or a quoted glob: expanded as for verify) for a sweep.\n"
    "--claim, --claims and --n-rule are the user's, as for `aniso verify`: the page\n"
    "and report.json show the user's claims first, with their verdicts.  The folder\n"
    "DIR/NAME is named by --name (default: a built-in sampler's name, an exec:\n"
    "program's base name, the point files' common stem); a NAME that two samplers of\n"
    "the run would share, or whose folder holds another source's report, is refused.";

static const char epilog[] =
    "Default sizes: the verdicts at `aniso verify`'s (--sizes default: variance\n"
    "over N 16..4096, ratio 2, R = 256, predictions to N = 1024; --sizes quick or\n"
    "paper as for verify), spectra and fits with R = 16 at N near 1024 (window\n"
    "K = 64) and over N 64..4096 (ratio 4).  Figures need gnuplot (ANISO_GNUPLOT overrides its\n"
    "path); without it the page says so and keeps the data and scripts.\n\n"
    "Exit status: 0 every report complete; 4 some piece failed (said on the page\n"
    "and below) or a folder could not be written; 2 usage; 3 bad input.\n\n"
    "Every verdict is `aniso verify`'s: the same sizes and seed give the same\n"
    "verdicts for a sampler, an exec: sampler or point files (--input).\n";

typedef struct {
    int active;
    int width;
    char last[160];
} bar;

static void
draw_bar(void *ctx, const char *sampler, const char *step, double fraction)
{
    bar *b = ctx;
    int i, fill;
    char text[160];
    if (!b->active)
        return;
    if (fraction < 0)
        fraction = 0;
    if (fraction > 1)
        fraction = 1;
    fill = (int) (fraction * 30 + 0.5);
    snprintf(text, sizeof text, "%s: %s", aniso_cli_shown(sampler ? sampler : ""),
             aniso_cli_shown(step ? step : ""));
    if (strlen(text) > 44) {
        text[41] = text[42] = text[43] = '.';
        text[44] = '\0';
    }
    fputs("\r[", stderr);
    for (i = 0; i < 30; i++)
        fputc(i < fill ? '#' : '.', stderr);
    fprintf(stderr, "] %3d%% %-44s", (int) (fraction * 100 + 0.5), text);
    fflush(stderr);
}

static void
end_bar(bar *b)
{
    if (b->active) {
        fputs("\r", stderr);
        fprintf(stderr, "%-84s\r", "");
        fflush(stderr);
    }
}

static void
print_result(const aniso_report_result *r)
{
    size_t k;
    for (k = 0; k < aniso_report_result_problems(r); k++)
        /* the problems are library messages, escaped already (aniso_error) */
        fprintf(stderr, "aniso report: %s: %s\n", aniso_cli_shown(aniso_report_result_name(r)),
                aniso_report_result_problem(r, k));
}

/* What `aniso report` parses beyond the shared groups and the options. */
typedef struct {
    const char *claim_text[64], *claims_file, *names[ANISO_CLI_MAX_INPUTS];
    size_t nclaim_text, nnames;
    size_t n_list[ANISO_CLI_MAX_NLIST], n_count;
    aniso_verify_user_claim claims[64];
    size_t nclaims;
} user_args;

/* The user's claims, N rule and names into o (u holds them); ANISO_CLI_RUN
 * or an exit status. */
static int
user_options(const aniso_cli_common *c, user_args *u, aniso_report_options *o, int all)
{
    const char *cmd = "report";
    size_t i, nsrc = all ? 0 : c->sampler ? c->nsamplers : 1;
    aniso_n_rule rule;
    for (i = 0; i < u->nclaim_text; i++) {
        if (aniso_verify_claim_parse(u->claim_text[i], &u->claims[u->nclaims]))
            return aniso_cli_usage_error(cmd, "--claim: %s", aniso_error_message());
        u->nclaims++;
    }
    if (u->claims_file) {
        int st = aniso_cli_read_claims(cmd, u->claims_file, u->claims, &u->nclaims, 64);
        if (st)
            return st;
    }
    if ((u->nclaims || o->n_rule_text || u->n_count) && nsrc != 1)
        return aniso_cli_usage_error(cmd, "--claim, --claims, --n-rule and --n describe one "
                                     "sampler: not with --all or several --sampler");
    if (o->n_rule_text && aniso_sampler_n_rule_parse(o->n_rule_text, &rule))
        return aniso_cli_usage_error(cmd, "--n-rule: %s", aniso_error_message());
    if (o->n_rule_text && rule == ANISO_N_LIST && !u->n_count)
        return aniso_cli_usage_error(cmd, "--n-rule list needs --n LIST");
    if (u->n_count && !(o->n_rule_text && rule == ANISO_N_LIST))
        return aniso_cli_usage_error(cmd, "--n LIST goes with --n-rule list");
    if (all && u->nnames)
        return aniso_cli_usage_error(cmd, "--name does not apply to --all");
    if (u->nnames && u->nnames != nsrc)
        return aniso_cli_usage_error(cmd, "give one --name per --sampler (%zu names for %zu "
                                     "sampler%s)", u->nnames, nsrc, nsrc == 1 ? "" : "s");
    o->user_claims = u->claims;
    o->nuser_claims = u->nclaims;
    o->n_list = u->n_list;
    o->n_count = u->n_count;
    if (u->nnames == 1 && nsrc == 1)
        o->name = u->names[0];
    if (u->nnames > 1)
        o->names = u->names;
    return ANISO_CLI_RUN;
}

/* The options into c and o; ANISO_CLI_RUN or an exit status. */
static int
parse_args(aniso_cli_common *c, aniso_report_options *o, user_args *u, int *all, int argc,
           char **argv)
{
    const char *cmd = "report";
    const double maxn = (double) ANISO_CLI_MAX_N, maxr = (double) ANISO_CLI_MAX_R;
    size_t vrange[2], prange[2];
    int have_vrange = 0, have_prange = 0;
    const aniso_cli_opt opts[] = {
        { "all", 0, ANISO_CLI_FLAG, all, 0, 0, 0, NULL,
          "every built-in sampler, and DIR/index.html", .seen = NULL },
        { "thorough", 0, ANISO_CLI_FLAG, &o->thorough, 0, 0, 0, NULL,
          "the larger sizes a paper needs (about 20x slower):\nvariance N 16..65536 with "
          "R = 1000, spectra N = 4096\nwith R = 64 and K = 128, fits over N 64..16384",
          .seen = NULL },
        { "tiny", 0, ANISO_CLI_FLAG, &o->tiny, 0, 0, 0, NULL,
          "very small sizes, to test the pipeline in seconds\n(the numbers are not "
          "meaningful)", .seen = NULL },
        { "proofs", 0, ANISO_CLI_STRING, &o->proofs_dir, 0, 0, 0, "DIR",
          "claim files for the prove status (default: the\ninstalled ones, or "
          "$ANISO_PROOFS_DIR)", .seen = NULL },
        { "no-prove", 0, ANISO_CLI_FLAG, &o->no_prove, 0, 0, 0, NULL,
          "leave the prove status out", .seen = NULL },
        { "budget", 0, ANISO_CLI_DOUBLE, &o->budget, 0, 1e6, ANISO_CLI_OPEN_MIN, "SECONDS",
          "per sampler: extend the evidence of undecided\nclaims look by look, as `aniso "
          "verify --budget`", .seen = NULL },
        { "n-range", 0, ANISO_CLI_RANGE, vrange, 1, maxn, 0, "LO:HI",
          "N range of the variance sweep", .seen = &have_vrange },
        { "profile-range", 0, ANISO_CLI_RANGE, prange, 1, maxn, 0, "LO:HI",
          "N range of the profile fits", .seen = &have_prange },
        { "realizations", 'r', ANISO_CLI_SIZE, &o->variance_realizations, 8, maxr, 0, "R",
          "realisations of the variance sweep, at least 8\n(also --realisations)",
          .seen = NULL },
        { "realisations", 0, ANISO_CLI_SIZE, &o->variance_realizations, 8, maxr,
          ANISO_CLI_HIDDEN, "R", NULL, .seen = NULL },
        { "claim", 0, ANISO_CLI_STRINGS, u->claim_text, 0, 0, 0, "'KEY: RATE'",
          "your claim, checked and shown first, e.g.\n'disk: O(N^-1.5)' or 'gaussian: N^-2' "
          "(tight);\nrepeatable; keys as for `aniso verify`", .cap = 64,
          .count = &u->nclaim_text },
        { "claims", 0, ANISO_CLI_STRING, &u->claims_file, 0, 0, 0, "FILE",
          "claims, one per line ('#' starts a comment)", .seen = NULL },
        { "n-rule", 0, ANISO_CLI_STRING, &o->n_rule_text, 0, 0, 0, "RULE",
          "the N the sampler can make: any, square, pow2,\npow4, list (= the --n values)",
          .seen = NULL },
        { "n", 0, ANISO_CLI_SIZES, u->n_list, 1, maxn, 0, "LIST",
          "the N of --n-rule list", .cap = ANISO_CLI_MAX_NLIST, .count = &u->n_count },
        { "name", 0, ANISO_CLI_STRINGS, u->names, 0, 0, 0, "NAME",
          "the report's title and folder DIR/NAME (one per\n--sampler, in order)",
          .cap = ANISO_CLI_MAX_INPUTS, .count = &u->nnames },
        { NULL, 0, ANISO_CLI_FLAG, NULL, 0, 0, 0, NULL, NULL, .seen = NULL }
    };
    aniso_cli_spec spec = { "report",
                            "report (--sampler NAME | --sampler 'exec:CMD' | --input FILE... | "
                            "--all)\n                    [-o DIR] [--quiet] [--thorough | "
                            "--tiny] [--seed S]",
                            description,
                            ANISO_CLI_SOURCE | ANISO_CLI_SOURCE_OPTIONAL
                                | ANISO_CLI_SAMPLER_REPEAT | ANISO_CLI_INPUT_TAKES_SEED
                                | ANISO_CLI_SEED | ANISO_CLI_OUTPUT | ANISO_CLI_QUIET
                                | ANISO_CLI_SIZES_PRESET,
                            opts, epilog };
    int st;
    aniso_cli_common_init(c);
    c->seed = o->seed;
    c->output = "reports";
    c->arg_output = "DIR";
    c->help_output = "where the reports go (default 'reports')";
    if ((st = aniso_cli_parse(&spec, c, argc, argv)) != ANISO_CLI_RUN)
        return st;
    if ((c->sampler != NULL) + (c->ninputs > 0) + *all != 1)
        return aniso_cli_usage_error(cmd, "give exactly one of --sampler, --input and --all");
    if (o->thorough && o->tiny)
        return aniso_cli_usage_error(cmd, "give --thorough or --tiny, not both");
    if (c->have_sizes && (o->thorough || o->tiny))
        return aniso_cli_usage_error(cmd, "give --sizes or --%s, not both",
                                     o->thorough ? "thorough" : "tiny");
    o->sizes = c->sizes;
    if (c->have_dim && !c->sampler)
        return aniso_cli_usage_error(cmd, "--dim goes with --sampler");
    if (c->wrap || c->ncolumns)
        return aniso_cli_usage_error(cmd, "--wrap and --columns do not apply to 'aniso "
                                     "report' (it reads the files as they are)");
    if (have_vrange) {
        o->variance_n_min = vrange[0];
        o->variance_n_max = vrange[1];
    }
    if (have_prange) {
        o->profile_n_min = prange[0];
        o->profile_n_max = prange[1];
    }
    o->seed = c->seed;
    o->dim = c->dim;
    o->exec_timeout = c->timeout;
    return user_options(c, u, o, *all);
}

/* The title and folder of each source of the run, refused (exit 2, naming
 * both, before anything is written) when two would share a folder or the
 * folder holds another source's report. */
static int
check_folders(const aniso_cli_common *cc, const aniso_report_options *o, int all,
              char *const *files, size_t nfiles, char *single, size_t single_size)
{
    const char *cmd = "report";
    const aniso_sampler_type *const *types = aniso_sampler_types();
    size_t n = 0, i, j;
    char titles[ANISO_CLI_MAX_INPUTS][256], owner[1024], source[4096];
    const char *specs[ANISO_CLI_MAX_INPUTS];

    if (all)
        for (n = 0; types[n] && n < ANISO_CLI_MAX_INPUTS; n++)
            specs[n] = types[n]->name;
    else if (cc->sampler)
        for (n = 0; n < cc->nsamplers; n++)
            specs[n] = cc->samplers[n];
    for (i = 0; i < n; i++) {
        const char *given = o->names ? o->names[i] : n == 1 ? o->name : NULL;
        if (given)
            snprintf(titles[i], sizeof titles[i], "%s", given);
        else
            aniso_report_default_name(specs[i], NULL, 0, titles[i], sizeof titles[i]);
    }
    if (!n) {
        size_t k = 0;
        if (o->name)
            snprintf(titles[0], sizeof titles[0], "%s", o->name);
        else
            aniso_report_default_name(NULL, (const char *const *) files, nfiles, titles[0],
                                      sizeof titles[0]);
        for (i = 0; i < nfiles && k < sizeof source; i++)
            k += (size_t) snprintf(source + k, sizeof source - k, "%s%s", i ? " " : "",
                                   files[i]);
        specs[0] = source;
        n = 1;
    }
    for (i = 0; i < n; i++) {
        char folder[80], *path;
        int ok;
        snprintf(folder, sizeof folder, "%s", aniso_report_folder_name(titles[i]));
        for (j = 0; j < i; j++)
            if (strcmp(folder, aniso_report_folder_name(titles[j])) == 0)
                return aniso_cli_usage_error(cmd, "%s and %s would both be reported in %s/%s: "
                                             "give each its own --name", specs[j], specs[i],
                                             cc->output, folder);
        path = malloc(strlen(cc->output) + strlen(folder) + 2);
        if (!path)
            return aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "out of memory"));
        sprintf(path, "%s/%s", cc->output, folder);
        ok = aniso_report_folder_free_for(path, specs[i], owner, sizeof owner);
        free(path);
        if (!ok)
            return aniso_cli_usage_error(cmd, "%s/%s holds the report of %s, not of %s: give "
                                         "--name or another -o", cc->output, folder, owner,
                                         specs[i]);
    }
    snprintf(single, single_size, "%s", aniso_report_folder_name(titles[0]));
    return ANISO_CLI_RUN;
}

static int run_report(const aniso_cli_common *cc, aniso_report_options *o, int all,
                      char *const *files, size_t nfiles, const char *folder);

int
aniso_cmd_report(int argc, char **argv)
{
    const char *cmd = "report";
    int all = 0, st = 0;
    aniso_cli_common cc;
    aniso_report_options o;
    static user_args u;   /* the claims outlive parse_args; too large for the stack */
    char folder[80], **files = NULL;
    size_t nfiles = 0;

    aniso_report_options_default(&o);
    memset(&u, 0, sizeof u);
    if ((st = parse_args(&cc, &o, &u, &all, argc, argv)) != ANISO_CLI_RUN)
        return st;
    /* Folders and quoted globs become their files, as for verify. */
    if (cc.ninputs && (st = aniso_cli_expand_inputs(cmd, &cc, &files, &nfiles)))
        return st;
    st = check_folders(&cc, &o, all, files, nfiles, folder, sizeof folder);
    if (st == ANISO_CLI_RUN)
        st = run_report(&cc, &o, all, files, nfiles, folder);
    aniso_cli_free_names(files, nfiles);
    return st;
}

/* The report(s) once the arguments and folders are checked. */
static int
run_report(const aniso_cli_common *cc, aniso_report_options *o, int all, char *const *files,
           size_t nfiles, const char *folder)
{
    const char *cmd = "report", *sampler, *outdir;
    int st = 0, code = ANISO_EXIT_OK;
    bar b;

    sampler = cc->sampler;
    outdir = cc->output;
    o->command_line = aniso_cli_command_line();
    memset(&b, 0, sizeof b);
    b.active = !cc->quiet && aniso_cli_stderr_is_tty();
    o->progress = draw_bar;
    o->progress_ctx = &b;

    if (all || cc->nsamplers > 1) {
        aniso_report_result **res = NULL;
        size_t n = 0, i, pass = 0, fail = 0, inc = 0, problems = 0;
        size_t theory = 0, nomodel = 0, pre = 0;
        if (all)
            st = aniso_report_all(outdir, o, &res, &n);
        else
            st = aniso_report_many(outdir, cc->samplers, cc->nsamplers, o, &res, &n);
        end_bar(&b);
        if (st)
            return aniso_cli_error(cmd, st);
        for (i = 0; i < n; i++) {
            if (!res[i])
                continue;
            print_result(res[i]);
            pass += aniso_report_result_count(res[i], ANISO_VERDICT_PASS);
            fail += aniso_report_result_count(res[i], ANISO_VERDICT_FAIL);
            inc += aniso_report_result_count(res[i], ANISO_VERDICT_INCONCLUSIVE);
            theory += aniso_report_result_count(res[i], ANISO_VERDICT_THEORY);
            nomodel += aniso_report_result_count(res[i], ANISO_VERDICT_NOMODEL);
            pre += aniso_report_result_count(res[i], ANISO_VERDICT_PREASYMPTOTIC);
            problems += aniso_report_result_problems(res[i]);
            aniso_report_result_free(res[i]);
        }
        free(res);
        printf("aniso report: %zu samplers: %zu PASS, %zu FAIL, %zu INCONCLUSIVE", n, pass,
               fail, inc);
        if (theory)
            printf(", %zu THEORY", theory);
        if (nomodel)
            printf(", %zu NOMODEL", nomodel);
        if (pre)
            printf(", %zu PREASYMPTOTIC", pre);
        printf("%s\n", problems ? "" : "; every report complete");
        if (problems)
            printf("aniso report: %zu problem%s (listed above and on the pages)\n", problems,
                   problems == 1 ? "" : "s");
        printf("aniso report: open %s/index.html\n", aniso_cli_shown(outdir));
        /* the problems are counted from the results every rank holds */
        aniso_cli_outcome_agreed();
        return problems ? ANISO_EXIT_RUNTIME : ANISO_EXIT_OK;
    }

    {
        aniso_report_result *r = NULL;
        char *dir;
        size_t len = strlen(outdir) + strlen(folder) + 2;
        dir = malloc(len);
        if (!dir)
            return aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "out of memory"));
        snprintf(dir, len, "%s/%s", outdir, folder);
        if (sampler)
            st = aniso_report_sampler(sampler, dir, o, &r);
        else
            st = aniso_report_input((const char *const *) files, nfiles, dir, o, &r);
        end_bar(&b);
        free(dir);
        if (st)
            return aniso_cli_error(cmd, st);
        print_result(r);
        /* the summary of the run record: the page's header says the same */
        size_t nprob = aniso_report_result_problems(r);
        printf("aniso report: %s: %s%s\n", aniso_cli_shown(aniso_report_result_name(r)),
               aniso_report_result_summary(r), nprob ? "" : "; report complete");
        if (nprob) {
            printf("aniso report: %zu problem%s (listed above and on the page)\n", nprob,
                   nprob == 1 ? "" : "s");
            code = ANISO_EXIT_RUNTIME;
            aniso_cli_outcome_agreed();
        }
        printf("aniso report: open %s\n", aniso_cli_shown(aniso_report_result_index(r)));
        aniso_report_result_free(r);
    }
    return code;
}
