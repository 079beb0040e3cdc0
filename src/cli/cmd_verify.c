/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_verify.c: `aniso verify`: a verdict for every claim about a
 * sampler, or about every built-in sampler. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "../samplers/sampler.h"
#include "../verify/verify.h"
#include "cli.h"
#include "commands.h"

static void
print_result(const aniso_verify_result *r)
{
    size_t i;
    /* every text below is escaped (aniso_cli_shown): a sampler's, input's
     * or claim's name is one line, whatever it holds */
    printf("== %s (%zu-D%s), %.1f s\n", aniso_cli_shown(r->sampler), r->dim,
           r->deterministic ? ", deterministic: one set per N, randomised by a shift" : "",
           r->seconds);
    printf("  %-30s %-14s %-7s %-20s %s\n", "direction", "b_k [95%]", "N_k", "c_k [95%]",
           "used b, c (s: snapped, f: fitted)");
    for (i = 0; i < r->ndirections; i++) {
        const aniso_verify_direction *d = &r->directions[i];
        char b[48], c[48];
        snprintf(b, sizeof b, "%.2f [%.2f,%.2f]", d->b_k, d->b_k_ci[0], d->b_k_ci[1]);
        if (isfinite(d->c_k))
            snprintf(c, sizeof c, "%.3f [%.2f,%.2f]", d->c_k, d->c_k_ci[0], d->c_k_ci[1]);
        else
            snprintf(c, sizeof c, "-");
        printf("  %-30s %-14s %-7.1f %-20s %.3g%s, %.3g%s%s\n", aniso_cli_shown(d->label), b,
               d->N_k, c,
               d->b_used, d->b_snapped ? "s" : "f", d->c_used,
               d->c_undetermined ? " (undetermined)" : d->c_snapped ? "s" : "f",
               d->flat ? " flat" : "");
    }
    printf("  %-38s %-8s %-12s %-7s %-7s %-22s %s\n", "claim", "source", "rate (O: bound)", "expect",
           "model", "measured [95%]", "verdict");
    for (i = 0; i < r->nclaims; i++) {
        const aniso_verify_claim *c = &r->claims[i];
        char m[48], model[16], bnd[64];
        snprintf(m, sizeof m, "%.3f [%.3f,%.3f]", c->slope, c->slope_ci[0], c->slope_ci[1]);
        if (isfinite(c->model_slope))
            snprintf(model, sizeof model, "%.3f", c->model_slope);
        else
            snprintf(model, sizeof model, "-");
        printf("  %-38s %-8s %-12s %-7.3f %-7s %-22s %s\n", aniso_cli_shown(c->label),
               aniso_cli_shown(c->source),
               c->upper_bound ? (snprintf(bnd, sizeof bnd, "O(%s)", c->rate_text), bnd)
                              : aniso_cli_shown(c->rate_text),
               c->expected_slope, model, m, aniso_verify_verdict_name(c->verdict));
        printf("      %s; %s%s\n", aniso_cli_shown(c->rule), aniso_cli_shown(c->reason),
               r->looks > 1 ? (c->look == 1 ? " [look 1]" : c->look == 2 ? " [look 2]"
                               : c->look == 3 ? " [look 3]" : " [look 4+]") : "");
        if (isfinite(c->need_realizations) && c->realizations)
            printf("      to decide: R = %.0f over N = %.0f..%.0f, about %.0f s at this run's "
                   "speed\n", c->need_realizations, c->need_n[0], c->need_n[1],
                   r->seconds * c->need_realizations / (double) c->realizations);
        if (isfinite(c->asymptotic_slope))   /* issue 11 (model) */
            printf("      model far out: %s\n", aniso_cli_shown(c->asymptotic_note));
        if (c->model_applies >= 0)
            printf("      %s\n", aniso_cli_shown(c->model_applies_note));
    }
    if (r->looks > 1 || (r->looks == 1 && r->look_r[0] > 0)) {
        size_t k;
        printf("  looks taken: %zu", r->looks);
        for (k = 0; k < r->looks && k < ANISO_VERIFY_MAX_LOOKS; k++)
            printf("%s look %zu: N %.0f..%.0f, R %.0f, %.1f s", k ? ";" : " (", k + 1,
                   r->look_n[k][0], r->look_n[k][1], r->look_r[k], r->look_seconds[k]);
        printf(")\n");
    }
    /* issue 11 (model): per N, the measurement beside the exact identity. */
    for (i = 0; i < r->nsweeps; i++) {
        printf("  variance sweep: %s\n", aniso_cli_shown(r->sweep_label[i]));
        aniso_variance_identity_print(r->sweeps[i], "    ", stdout);
    }
}

static void
progress(void *ctx, const char *sampler, const char *step, double fraction)
{
    (void) ctx;
    fprintf(stderr, "\r\033[K[%3.0f%%] %s: %s", 100.0 * fraction, aniso_cli_shown(sampler),
            aniso_cli_shown(step));
    if (fraction >= 1.0)
        fputc('\n', stderr);
    fflush(stderr);
}

static const char verify_description[] =
    "For each claim about a sampler: the rate its measured spectrum implies\n"
    "(per direction b_k and c_k; a flat direction gives N^-1, otherwise the\n"
    "infimum over directions, with a log at b = 1), the rate published for\n"
    "it where one is known, the slope of the variance that the measured\n"
    "profiles integrate to, the measured variance slope with its interval,\n"
    "and a verdict:\n"
    "  FAIL          the claim is rejected by Holm-Bonferroni over its family\n"
    "                (--family user: your claims, and the others; family-wise\n"
    "                error <= alpha)\n"
    "  PASS          tight claim N^-p: two one-sided tests at 5 % each put the\n"
    "                slope within the margin m of -p (the 90 % interval inside);\n"
    "                bound O(N^-p): the one-sided 95 % bound is <= -p + m\n"
    "  INCONCLUSIVE  neither (the reason says why); also a PASS withheld because\n"
    "                the sweep is not yet asymptotic.  Never a significant FAIL.\n"
    "  THEORY        a spectrum claim rejected while the measured profiles\n"
    "                integrate to the measured slope at the same N: the monomial\n"
    "                law is refuted, not the sampler\n"
    "  NOMODEL       model does not apply: the fitted monomial model does not\n"
    "                describe the sampler's variance per N; no symbolic rate\n"
    "  PREASYMPTOTIC rejected at the measured N, but the rate holds far out in a\n"
    "                model that agrees with the measurement there\n"
    "  A sweep whose ln variance is not a line (lack of fit) gets no PASS.\n"
    "-d/--dim is 2, 3 or 4 (default: the sampler's own).  --input files of one N\n"
    "are realisations of that N (each file may hold several); --n-range selects\n"
    "among the files' N.  Default sweep --n-range 16:4096, -r 256.  --budget S\n"
    "extends undecided claims' evidence look by look (doc/guide.md section 5).";

/* Everything `aniso verify` parses beyond the shared groups. */
typedef struct {
    aniso_cli_common c;
    const char *nrule_text, *claims_file, *claim_text[64], *family_text;
    size_t nclaim_text;
    size_t prange[2];
    int all, thorough, have_prange, print_rules;
} verify_args;

/* The options into a and vo, claims into claims[0..*nclaims-1];
 * ANISO_CLI_RUN or an exit status. */
static int
verify_parse(verify_args *a, aniso_verify_options *vo, aniso_n_rule *nrule,
             aniso_verify_user_claim *claims, size_t *nclaims, int argc, char **argv)
{
    const char *cmd = "verify";
    const double maxn = (double) ANISO_CLI_MAX_N;
    const aniso_cli_opt opts[] = {
        { "all", 0, ANISO_CLI_FLAG, &a->all, 0, 0, 0, NULL,
          "every built-in sampler, in each dimension its type\nlists for verify (jitter: "
          "2-D and 3-D)", .seen = NULL },
        { "n-rule", 0, ANISO_CLI_STRING, &a->nrule_text, 0, 0, 0, "RULE",
          "the N the sampler can make: any, square, pow2,\npow4, list (= the --n values); "
          "every sweep keeps to it", .seen = NULL },
        { "claim", 0, ANISO_CLI_STRINGS, a->claim_text, 0, 0, 0, "'KEY: RATE'",
          "your claim, e.g. 'disk: O(N^-1.5)' or\n'gaussian: N^-2' (tight); repeatable.  "
          "KEY: disk,\ngaussian, step (2-D), ball (3-D), lf, lf-sheared,\ngaussian4, "
          "occ-near, occ-far (4-D)", .cap = 64, .count = &a->nclaim_text },
        { "claims", 0, ANISO_CLI_STRING, &a->claims_file, 0, 0, 0, "FILE",
          "claims, one per line ('#' starts a comment)", .seen = NULL },
        { "profile-range", 0, ANISO_CLI_RANGE, a->prange, 1, maxn, 0, "LO:HI",
          "spectrum sweep for c_k (default 256:16384, four\ntimes larger in 4-D)",
          .seen = &a->have_prange },
        { "tolerance", 0, ANISO_CLI_DOUBLE, &vo->rules.margin, 0, 10, 0, "T",
          "equivalence margin m on slopes (default 0.1)", .seen = NULL },
        { "max-halfwidth", 0, ANISO_CLI_DOUBLE, &vo->rules.max_halfwidth, 0, 10, ANISO_CLI_OPEN_MIN,
          "H", "INCONCLUSIVE above this half-width (default 0.1)", .seen = NULL },
        { "alpha", 0, ANISO_CLI_DOUBLE, &vo->rules.alpha, 0, 1,
          ANISO_CLI_OPEN_MIN | ANISO_CLI_OPEN_MAX, "A",
          "family-wise error level (default 0.05)", .seen = NULL },
        { "shear", 0, ANISO_CLI_DOUBLE, &vo->shear, -1000, 1000, 0, "S",
          "light-field plane shear (default 2; non-integer: no\nunsheared light-field "
          "claim, the field is not periodic)", .seen = NULL },
        { "thorough", 0, ANISO_CLI_FLAG, &a->thorough, 0, 0, 0, NULL,
          "larger sweeps: N to 16384, R = 1024, 64 profile sets;\n"
          "an explicit -r, --n-range or --profile-range stays", .seen = NULL },
        { "budget", 0, ANISO_CLI_DOUBLE, &vo->budget, 0, 1e6, ANISO_CLI_OPEN_MIN, "SECONDS",
          "extend the evidence of undecided claims look by\nlook (at most 4, each at alpha/4) "
          "within this\nwall time; see doc/guide.md section 5", .seen = NULL },
        { "print-rules", 0, ANISO_CLI_FLAG, &a->print_rules, 0, 0, 0, NULL,
          "print every verdict threshold (name value) after\nthe options and exit",
          .seen = NULL },
        { "family", 0, ANISO_CLI_STRING, &a->family_text, 0, 0, 0, "user|all",
          "Holm families: user (default): your claims one\nfamily, the spectrum's "
          "and published another;\nall: every claim of the run in one", .seen = NULL },
        { NULL, 0, ANISO_CLI_FLAG, NULL, 0, 0, 0, NULL, NULL, .seen = NULL }
    };
    aniso_cli_spec spec = { "verify",
                            "verify (--sampler NAME | --sampler 'exec:CMD' | --input FILE... | "
                            "--all)\n                    [options]",
                            verify_description,
                            ANISO_CLI_SOURCE | ANISO_CLI_SOURCE_OPTIONAL | ANISO_CLI_SWEEP
                                | ANISO_CLI_SHORT_N_LIST | ANISO_CLI_REALIZATIONS
                                | ANISO_CLI_SEED | ANISO_CLI_JSON | ANISO_CLI_QUIET
                                | ANISO_CLI_SIZES_PRESET | ANISO_CLI_INPUT_TAKES_R | ANISO_CLI_INPUT_TAKES_SEED
                                | ANISO_CLI_INPUT_TAKES_RANGE,
                            opts,
                            "Exit status 1 when any claim FAILs (THEORY, NOMODEL and "
                            "PREASYMPTOTIC findings do not fail the sampler).\n" };
    aniso_cli_common *c = &a->c;
    size_t i;
    int st;

    memset(a, 0, sizeof *a);
    aniso_cli_common_init(c);
    c->seed = vo->seed;
    c->R = vo->realizations;
    c->ratio = vo->n_ratio;
    c->help_n = "the variance sweep's N exactly (as --n)";
    c->help_r = "variance realisations per N, at least 8\n(default 256; also --realisations)";
    if ((st = aniso_cli_parse(&spec, c, argc, argv)) != ANISO_CLI_RUN)
        return st;
    for (i = 0; i < a->nclaim_text; i++) {
        if (aniso_verify_claim_parse(a->claim_text[i], &claims[*nclaims]))
            return aniso_cli_usage_error(cmd, "--claim: %s", aniso_error_message());
        (*nclaims)++;
    }
    if (a->claims_file && (st = aniso_cli_read_claims(cmd, a->claims_file, claims, nclaims, 64)))
        return st;
    if (a->family_text && !strcmp(a->family_text, "all"))
        vo->rules.family = ANISO_VERDICT_FAMILY_ALL;
    else if (a->family_text && strcmp(a->family_text, "user"))
        return aniso_cli_usage_error(cmd, "--family: '%s' is not user or all", a->family_text);
    if (a->nrule_text && aniso_sampler_n_rule_parse(a->nrule_text, nrule))
        return aniso_cli_usage_error(cmd, "--n-rule: %s", aniso_error_message());
    if (a->print_rules) {
        char text[1024];
        aniso_verdict_rules_format(&vo->rules, text, sizeof text);
        fputs(text, stdout);
        return ANISO_EXIT_OK;
    }
    if ((c->sampler != NULL) + !!a->all + (c->ninputs > 0) != 1)
        return aniso_cli_usage_error(cmd, "give exactly one of --sampler, --input and --all");
    if (c->R < 8)
        return aniso_cli_usage_error(cmd, "--realizations must be at least 8");
    if (c->have_sizes && a->thorough)
        return aniso_cli_usage_error(cmd, "give --sizes or --thorough, not both");
    /* The preset first; every size given explicitly overrides it. */
    if (c->have_sizes)
        aniso_verify_options_sizes(vo, (aniso_sizes) c->sizes);
    if (c->have_range) {
        vo->n_min = c->n_range[0];
        vo->n_max = c->n_range[1];
        vo->n_max_4d = 0;
    }
    if (a->have_prange) {
        vo->profile_n_min = a->prange[0];
        vo->profile_n_max = a->prange[1];
    }
    vo->seed = c->seed;
    if (c->have_r || !c->have_sizes)
        vo->realizations = c->R;
    if (c->have_ratio || !c->have_sizes)
        vo->n_ratio = c->ratio;
    return ANISO_CLI_RUN;
}

/* The run's options beyond what verify_parse set: --thorough, progress,
 * the sweep's N list and the user's claims; ANISO_CLI_RUN or an exit
 * status. */
static int
verify_options(const verify_args *a, aniso_n_rule nrule, aniso_verify_user_claim *claims,
               size_t nclaims, aniso_verify_options *vo)
{
    const char *cmd = "verify";
    int have_rule = a->nrule_text != NULL;
    /* --thorough enlarges what the user did not give explicitly. */
    if (a->thorough) {
        if (!a->c.have_range && !a->c.n_count)
            vo->n_max = vo->n_max < 16384 ? 16384 : vo->n_max;
        if (!a->c.have_r)
            vo->realizations = vo->realizations < 1024 ? 1024 : vo->realizations;
        vo->profile_realizations = 64;
        if (!a->have_prange)
            vo->profile_n_max = 16384;
    }
    if (!a->c.quiet && aniso_cli_stderr_is_tty())
        vo->progress = progress;
    if (have_rule && nrule == ANISO_N_LIST && !a->c.n_count)
        return aniso_cli_usage_error(cmd, "--n-rule list needs --n LIST");
    if (a->c.n_count) {
        vo->n_list = a->c.n_list;
        vo->n_count = a->c.n_count;
    }
    vo->user_claims = claims;
    vo->nuser_claims = nclaims;
    if (a->all && (nclaims || have_rule))
        return aniso_cli_usage_error(cmd, "--claim and --n-rule describe one sampler: not "
                                     "with --all");
    return ANISO_CLI_RUN;
}

/* The sampler of one run into *out (also on failure, for the caller to
 * free): the --input sets, or the named sampler in dimension dim, held to
 * the user's N rule.  A failure to read the inputs has been reported: its
 * exit status goes to *code. */
static int
open_sampler(const verify_args *a, aniso_n_rule nrule, const char *name, size_t dim,
             aniso_sampler **out, int *code)
{
    aniso_sampler *s = NULL;
    int st;
    *out = NULL;
    if (a->c.ninputs) {
        aniso_pointset **sets = NULL;
        size_t nsets = 0;
        if ((*code = aniso_cli_read_inputs("verify", &a->c, &sets, &nsets)))
            return ANISO_SUCCESS;
        if ((st = aniso_sampler_alloc_sets(a->c.inputs[0], sets, nsets, &s)))
            aniso_cli_free_sets(sets, nsets);
        else
            free(sets); /* s owns the sets */
    } else {
        st = aniso_sampler_alloc(name, dim, &s);
        if (!st) {
            aniso_sampler_set_timeout(s, a->c.timeout);
            aniso_sampler_set_jobs(s, a->c.jobs);
        }
    }
    if (!st && a->nrule_text && nrule == ANISO_N_LIST)
        st = aniso_sampler_set_n_list(s, a->c.n_list, a->c.n_count);
    else if (!st && a->nrule_text)
        st = aniso_sampler_set_n_rule(s, nrule);
    *out = s;
    return st;
}

/* Every sampler of the run into smps[0..*nres-1] (room for 32): the one
 * given, or with --all every built-in in each dimension its type lists
 * for verify.  *code as for open_sampler. */
static int
open_samplers(const verify_args *a, aniso_n_rule nrule, aniso_sampler **smps, size_t *nres,
              int *code)
{
    const aniso_sampler_type *const *types = aniso_sampler_types();
    size_t i;
    int st = ANISO_SUCCESS;
    for (i = 0; (a->all ? types[i] != NULL : i == 0) && !st; i++) {
        const char *name = a->all ? types[i]->name : a->c.sampler;
        const size_t *vdims = a->all ? types[i]->verify_dims : NULL;
        size_t pass, npasses = 1;
        while (vdims && vdims[npasses])
            npasses++;
        if (vdims && !vdims[0])
            npasses = 0;
        for (pass = 0; pass < npasses && !st; pass++) {
            aniso_sampler *s;
            size_t dim = a->all ? (vdims ? vdims[pass] : types[i]->dim_default) : a->c.dim;
            st = open_sampler(a, nrule, name, dim, &s, code);
            if (*code)
                return ANISO_SUCCESS;
            if (!st && *nres == 32)
                st = aniso_error(ANISO_EINVAL, "more than 32 verify runs");
            if (!st)
                smps[(*nres)++] = s;
            else
                aniso_sampler_free(s);
        }
    }
    return st;
}

/* The run as text on standard output; m claims in all. */
static void
print_text(aniso_verify_result *const *results, size_t nres, const aniso_verify_options *vo,
           size_t m, const aniso_verify_counts *n)
{
    size_t i;
    size_t nuser = 0, k;
    char fam[160];
    for (i = 0; i < nres; i++) {
        print_result(results[i]);
        for (k = 0; k < results[i]->nclaims; k++)
            nuser += !strcmp(results[i]->claims[k].source, "user");
    }
    /* Without claims of the user's: what each sampler achieves per integrand. */
    for (i = 0; i < nres && !nuser; i++) {
        char line[512];
        printf("\n%s achieves:\n", aniso_cli_shown(results[i]->sampler));
        for (k = 0; k < results[i]->nclaims; k++)
            if (aniso_verify_achievement(results[i], k, line, sizeof line))
                printf("  %s\n", aniso_cli_shown(line));
    }
    if (vo->rules.family == ANISO_VERDICT_FAMILY_USER && nuser)
        snprintf(fam, sizeof fam, "in two families, your %zu claim%s and the other %zu", nuser,
                 nuser == 1 ? "" : "s", m - nuser);
    else
        snprintf(fam, sizeof fam, "over all %zu claims", m);
    printf("\n%zu claims: %zu PASS, %zu FAIL, %zu INCONCLUSIVE, %zu THEORY, %zu NOMODEL, "
           "%zu PREASYMPTOTIC; family-wise error controlled at %.3g by Holm-Bonferroni "
           "%s; equivalence margin %.2g.\n", m, n->pass, n->fail, n->inconclusive,
           n->theory, n->nomodel, n->preasymptotic, vo->rules.alpha, fam, vo->rules.margin);
    if (n->hidden) {
        char first[400] = "";
        for (i = 0; i < nres && !first[0]; i++)
            if (aniso_verify_hidden_discrepancies(results[i], first, sizeof first) == 0)
                first[0] = '\0';
        printf("%zu claim%s differ from the prediction by more than twice the half-width "
               "and 0.25 without a FAIL or finding, first: %s\n", n->hidden,
               n->hidden == 1 ? "" : "s", aniso_cli_shown(first));
    }
}

/* The variance realisations against the samplers: an exec: sampler is
 * told R (its {count} batches follow it); point files hold what they hold:
 * without -r the run takes the fewest any N has, and -r asking for more is
 * an error with the count.  0 or an exit status. */
static int
sampler_realizations(const verify_args *a, aniso_sampler **smps, size_t nres,
                     aniso_verify_options *vo)
{
    size_t i;
    for (i = 0; i < nres; i++) {
        size_t R = aniso_sampler_max_realizations(smps[i]), nv[2];
        aniso_sampler_set_realizations_hint(smps[i], vo->realizations);
        if (R <= 1 || R >= vo->realizations)
            continue; /* generators, a deterministic set, or enough */
        /* Files of fewer than 2 N cannot be swept at all: verify says so
         * ("fewer than 2 valid N"), which is the first thing to fix. */
        if (aniso_sampler_n_sweep(smps[i], 1, (size_t) -1 / 2, 1.1, nv, 2) < 2)
            continue;
        if (a->c.have_r)
            return aniso_cli_usage_error("verify", "-r %zu: the --input files hold only %zu "
                                         "realisations at some N: give -r %zu or fewer, or "
                                         "more files", vo->realizations, R, R);
        if (R < 8) {
            fprintf(stderr, "aniso verify: the --input files hold only %zu realisations at "
                    "some N; verify needs at least 8 per N (or one: a deterministic set)\n", R);
            return ANISO_EXIT_DATA;
        }
        vo->realizations = R; /* the result records it (realizations) */
        aniso_sampler_set_realizations_hint(smps[i], R);
    }
    return 0;
}

int
aniso_cmd_verify(int argc, char **argv)
{
    const char *cmd = "verify";
    aniso_verify_options vo;
    aniso_verify_result **results = NULL;
    aniso_sampler **smps = NULL;
    size_t nres = 0, i, m;
    aniso_n_rule nrule = ANISO_N_ANY;
    aniso_verify_user_claim claims[64];
    size_t nclaims = 0;
    aniso_verify_counts n;
    int st, code = 0;
    verify_args a;

    aniso_verify_options_default(&vo);
    if ((st = verify_parse(&a, &vo, &nrule, claims, &nclaims, argc, argv)) != ANISO_CLI_RUN)
        return st;
    if ((st = verify_options(&a, nrule, claims, nclaims, &vo)) != ANISO_CLI_RUN)
        return st;

    results = calloc(32, sizeof *results);
    smps = calloc(32, sizeof *smps);
    if (!results || !smps) {
        free(results);
        free(smps);
        return aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "out of memory"));
    }
    st = open_samplers(&a, nrule, smps, &nres, &code);
    if (!st && !code)
        code = sampler_realizations(&a, smps, nres, &vo);
    /* Every sampler as a work item (one after another under MPI); the
     * results in the samplers' order. */
    if (!st && !code)
        st = aniso_verify_run(smps, nres, &vo, results);
    for (i = 0; i < nres; i++)
        aniso_sampler_free(smps[i]);
    free(smps);
    if (code || st) {
        /* aniso_verify_samplers leaves no result when it fails. */
        free(results);
        return code ? code : aniso_cli_error(cmd, st);
    }
    for (i = 0, m = 0; i < nres; i++)
        m += results[i]->nclaims;
    aniso_verify_count(results, nres, &n);
    if (a.c.json) {
        char *text = NULL;
        if ((st = aniso_verify_json(results, nres, &vo, aniso_cli_command_line(), &text))) {
            for (i = 0; i < nres; i++)
                aniso_verify_result_free(results[i]);
            free(results);
            return aniso_cli_error(cmd, st);
        }
        puts(text);
        free(text);
    } else
        print_text(results, nres, &vo, m, &n);
    for (i = 0; i < nres; i++)
        aniso_verify_result_free(results[i]);
    free(results);
    return n.fail ? ANISO_EXIT_FAIL : ANISO_EXIT_OK;
}
