/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_verify.c: `aniso verify`: a verdict for every claim about a
 * sampler, or about every built-in sampler. */
#include <config.h>

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "../core/error.h"
#include "../core/rng.h"
#include "../samplers/sampler.h"
#include "../verify/verify.h"
#include "cli.h"
#include "commands.h"

static void
help(void)
{
    printf("Usage: aniso verify (--sampler NAME | --sampler 'exec:CMD' | --input FILE... | --all)\n"
           "                    [options]\n\n"
           "For each claim about a sampler: the rate its measured spectrum implies\n"
           "(per direction b_k and c_k; a flat direction gives N^-1, otherwise the\n"
           "infimum over directions, with a log at b = 1), the rate published for\n"
           "it where one is known, the slope of the variance that the measured\n"
           "profiles integrate to, the measured variance slope with its interval,\n"
           "and a verdict:\n"
           "  FAIL          the claim is rejected by Holm-Bonferroni over every claim of\n"
           "                the run (family-wise error <= alpha)\n"
           "  PASS          tight claim N^-p: the slope's whole interval lies within the\n"
           "                margin m of -p (equivalence, TOST); bound O(N^-p): the\n"
           "                interval's upper end is <= -p + m\n"
           "  INCONCLUSIVE  neither (the reason says why); also a PASS withheld because\n"
           "                the sweep is not yet asymptotic.  Never a significant FAIL.\n"
           "  THEORY        a spectrum claim rejected while the measured profiles\n"
           "                integrate to the measured slope at the same N: the monomial\n"
           "                law is refuted, not the sampler\n"
           "  NOMODEL       model does not apply: the fitted monomial model does not\n"
           "                describe the sampler's variance per N; no symbolic rate\n"
           "  PREASYMPTOTIC rejected at the measured N, but the rate holds far out in a\n"
           "                model that agrees with the measurement there\n"
           "  A sweep whose ln variance is not a line (lack of fit) gets no PASS.\n\n"
           "  -s, --sampler NAME      sampler (see 'aniso samplers') or 'exec:CMD'\n"
           "  -i, --input FILE        your point sets, one file per N (repeat the option;\n"
           "                          each file may hold several realisations)\n"
           "      --wrap              with --input: fold coordinates onto [0,1)\n"
           "  -d, --dim D             its dimension (default: the sampler's own; 2, 3 or 4)\n"
           "      --all               every built-in sampler, in each dimension its type\n"
           "                          lists for verify (jitter: 2-D and 3-D)\n"
           "      --n-range LO:HI     variance sweep (default 16:4096)\n"
           "  -n, --n LIST            the variance sweep's N exactly (comma-separated)\n"
           "      --n-rule RULE       the N the sampler can make: any, square, pow2, pow4,\n"
           "                          list (= the --n values); every sweep keeps to it\n"
           "      --claim 'KEY: RATE' your claim, e.g. 'disk: O(N^-1.5)' or\n"
           "                          'gaussian: N^-2' (tight); repeatable.  KEY: disk,\n"
           "                          gaussian, step (2-D), ball (3-D), lf, lf-sheared,\n"
           "                          gaussian4, occ-near, occ-far (4-D)\n"
           "      --claims FILE       claims, one per line ('#' starts a comment)\n"
           "      --realizations R    variance realisations per N (default 256)\n"
           "      --profile-range LO:HI  spectrum sweep for c_k (default 256:16384,\n"
           "                          four times larger in 4-D)\n"
           "      --seed S            seed (default 1)\n"
           "      --tolerance T       equivalence margin m on slopes (default 0.1)\n"
           "      --max-halfwidth H   INCONCLUSIVE above this half-width (default 0.1)\n"
           "      --alpha A           family-wise error level (default 0.05)\n"
           "      --shear S           light-field plane shear (default 2; non-integer: no\n"
           "                          unsheared light-field claim, the field is not periodic)\n"
           "      --thorough          larger sweeps: N to 16384, R = 1024\n"
           "      --json              one JSON object on standard output\n"
           "  -h, --help              this help\n\n"
           "Exit status 1 when any claim FAILs (THEORY, NOMODEL and PREASYMPTOTIC findings do\n"
           "not fail the sampler).\n");
}

static json_t *
result_json(const aniso_verify_result *r)
{
    json_t *o = json_object(), *dirs = json_array(), *claims = json_array();
    size_t i;
    json_object_set_new(o, "sampler", json_string(r->sampler));
    json_object_set_new(o, "dim", json_integer((json_int_t) r->dim));
    json_object_set_new(o, "deterministic", json_boolean(r->deterministic));
    json_object_set_new(o, "seconds", json_real(r->seconds));
    for (i = 0; i < r->ndirections; i++) {
        const aniso_verify_direction *d = &r->directions[i];
        json_t *e = json_object();
        json_object_set_new(e, "direction", json_string(d->label));
        json_object_set_new(e, "lattice", json_boolean(d->lattice));
        json_object_set_new(e, "b_k", aniso_cli_json_number(d->b_k));
        json_object_set_new(e, "b_k_ci", aniso_cli_json_pair(d->b_k_ci));
        json_object_set_new(e, "rho_k", aniso_cli_json_number(d->rho_k));
        json_object_set_new(e, "N_k", aniso_cli_json_number(d->N_k));
        json_object_set_new(e, "c_k", aniso_cli_json_number(d->c_k));
        json_object_set_new(e, "c_k_ci", aniso_cli_json_pair(d->c_k_ci));
        json_object_set_new(e, "gamma_k", aniso_cli_json_number(d->gamma_k));
        json_object_set_new(e, "g_k", aniso_cli_json_number(d->g_k));
        json_object_set_new(e, "g_k_ci", aniso_cli_json_pair(d->g_k_ci));
        json_object_set_new(e, "g_used", aniso_cli_json_number(d->g_used));
        json_object_set_new(e, "flat", json_boolean(d->flat));
        json_object_set_new(e, "b_used", aniso_cli_json_number(d->b_used));
        json_object_set_new(e, "c_used", aniso_cli_json_number(d->c_used));
        json_object_set_new(e, "b_snapped", json_boolean(d->b_snapped));
        json_object_set_new(e, "c_snapped", json_boolean(d->c_snapped));
        json_object_set_new(e, "c_undetermined", json_boolean(d->c_undetermined));
        json_array_append_new(dirs, e);
    }
    for (i = 0; i < r->nclaims; i++) {
        const aniso_verify_claim *c = &r->claims[i];
        json_t *e = json_object();
        json_object_set_new(e, "integrand", json_string(c->integrand));
        json_object_set_new(e, "label", json_string(c->label));
        json_object_set_new(e, "class", json_string(c->integrand_class));
        json_object_set_new(e, "source", json_string(c->source));
        json_object_set_new(e, "sheared", json_boolean(c->sheared));
        json_object_set_new(e, "rate", json_string(c->rate_text));
        json_object_set_new(e, "bound", json_string(c->upper_bound ? "O" : "Theta"));
        json_object_set_new(e, "p", aniso_cli_json_number(c->rate.p));
        json_object_set_new(e, "log_power", json_integer(c->rate.q));
        json_object_set_new(e, "expected_slope", aniso_cli_json_number(c->expected_slope));
        json_object_set_new(e, "rule", json_string(c->rule));
        json_object_set_new(e, "model_slope", aniso_cli_json_number(c->model_slope));
        json_object_set_new(e, "model", json_string(c->model_note));
        json_object_set_new(e, "asymptotic_slope", aniso_cli_json_number(c->asymptotic_slope));
        json_object_set_new(e, "asymptotic_local_slope",
                            aniso_cli_json_number(c->asymptotic_local));
        json_object_set_new(e, "asymptotic_holds", json_boolean(c->asymptotic_holds));
        json_object_set_new(e, "pre_asymptotic", json_boolean(c->asymptotic_pre));
        json_object_set_new(e, "asymptotic", json_string(c->asymptotic_note));
        json_object_set_new(e, "model_applies", c->model_applies < 0
                                                    ? json_null()
                                                    : json_boolean(c->model_applies));
        json_object_set_new(e, "model_applies_note", json_string(c->model_applies_note));
        json_object_set_new(e, "slope", aniso_cli_json_number(c->slope));
        json_object_set_new(e, "slope_ci", aniso_cli_json_pair(c->slope_ci));
        json_object_set_new(e, "slope_upper_half", aniso_cli_json_number(c->slope_upper));
        json_object_set_new(e, "model_slope_common", aniso_cli_json_number(c->model_slope_common));
        json_object_set_new(e, "slope_common", aniso_cli_json_number(c->slope_common));
        json_object_set_new(e, "slope_common_ci", aniso_cli_json_pair(c->slope_common_ci));
        json_object_set_new(e, "common_n", aniso_cli_json_pair(c->common_n));
        json_object_set_new(e, "n_range", json_pack("[o, o]", aniso_cli_json_number(c->n_lo), aniso_cli_json_number(c->n_hi)));
        json_object_set_new(e, "tolerance", aniso_cli_json_number(c->tolerance));
        json_object_set_new(e, "margin", aniso_cli_json_number(c->tolerance));
        json_object_set_new(e, "p_value", aniso_cli_json_number(c->p_value));
        json_object_set_new(e, "p_holm", aniso_cli_json_number(c->p_holm));
        json_object_set_new(e, "verdict", json_string(aniso_verdict_name(c->verdict)));
        json_object_set_new(e, "reason", json_string(c->reason));
        json_object_set_new(e, "lack_of_fit", json_boolean(c->lack_of_fit));
        json_object_set_new(e, "lof_p", aniso_cli_json_number(c->lof_p));
        json_array_append_new(claims, e);
    }
    json_object_set_new(o, "directions", dirs);
    json_object_set_new(o, "claims", claims);
    return o;
}

static void
print_result(const aniso_verify_result *r)
{
    size_t i;
    printf("== %s (%zu-D%s), %.1f s\n", r->sampler, r->dim,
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
        printf("  %-30s %-14s %-7.1f %-20s %.3g%s, %.3g%s%s\n", d->label, b, d->N_k, c,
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
        printf("  %-38s %-8s %-12s %-7.3f %-7s %-22s %s\n", c->label, c->source,
               c->upper_bound ? (snprintf(bnd, sizeof bnd, "O(%s)", c->rate_text), bnd)
                              : c->rate_text,
               c->expected_slope, model, m, aniso_verdict_name(c->verdict));
        printf("      %s; %s\n", c->rule, c->reason);
        if (isfinite(c->asymptotic_slope))   /* issue 11 (model) */
            printf("      model far out: %s\n", c->asymptotic_note);
        if (c->model_applies >= 0)
            printf("      %s\n", c->model_applies_note);
    }
    /* issue 11 (model): per N, the measurement beside the exact identity. */
    for (i = 0; i < r->nsweeps; i++) {
        printf("  variance sweep: %s\n", r->sweep_label[i]);
        aniso_variance_identity_print(r->sweeps[i], "    ", stdout);
    }
}

static void
progress(void *ctx, const char *sampler, const char *step, double fraction)
{
    (void) ctx;
    fprintf(stderr, "\r\033[K[%3.0f%%] %s: %s", 100.0 * fraction, sampler, step);
    if (fraction >= 1.0)
        fputc('\n', stderr);
    fflush(stderr);
}

/* Claims from a file, one `KEY: RATE` per line; '#' starts a comment. */
static int
read_claims(const char *cmd, const char *path, aniso_verify_user_claim *claims, size_t *n,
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

int
aniso_cmd_verify(int argc, char **argv)
{
    enum { O_ALL = 256, O_NRANGE, O_NRULE, O_CLAIM, O_CLAIMS, O_PRANGE, O_SEED, O_TOL, O_HALF, O_ALPHA, O_SHEAR,
           O_THOROUGH, O_JSON, O_QUIET, O_WRAP };
    static const struct option opts[] = {
        { "sampler", required_argument, NULL, 's' },
        { "input", required_argument, NULL, 'i' },
        { "wrap", no_argument, NULL, O_WRAP },
        { "dim", required_argument, NULL, 'd' },
        { "all", no_argument, NULL, O_ALL },
        { "n-range", required_argument, NULL, O_NRANGE },
        { "realizations", required_argument, NULL, 'r' },
        { "n", required_argument, NULL, 'n' },
        { "n-rule", required_argument, NULL, O_NRULE },
        { "claim", required_argument, NULL, O_CLAIM },
        { "claims", required_argument, NULL, O_CLAIMS },
        { "profile-range", required_argument, NULL, O_PRANGE },
        { "seed", required_argument, NULL, O_SEED },
        { "tolerance", required_argument, NULL, O_TOL },
        { "max-halfwidth", required_argument, NULL, O_HALF },
        { "alpha", required_argument, NULL, O_ALPHA },
        { "shear", required_argument, NULL, O_SHEAR },
        { "thorough", no_argument, NULL, O_THOROUGH },
        { "json", no_argument, NULL, O_JSON },
        { "quiet", no_argument, NULL, O_QUIET },
        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 }
    };
    const char *cmd = "verify", *sampler = NULL;
    aniso_verify_options vo;
    aniso_verify_result **results = NULL;
    size_t nres = 0, d = 0, i, nfail = 0, npass = 0, ninc = 0, ntheory = 0, m;
    size_t nnomodel = 0, npre = 0, nhidden = 0;
    char hidden[400] = "";
    size_t nlist[64], nn = 0;
    aniso_n_rule nrule = ANISO_N_ANY;
    int have_rule = 0;
    aniso_verify_user_claim claims[64];
    size_t nclaims = 0;
    int all = 0, json = 0, quiet = 0, thorough = 0, wrap = 0, c, st = 0;
    const char *inputs[64];
    size_t ninputs = 0;
    const aniso_sampler_type *const *types = aniso_sampler_types();

    aniso_verify_options_default(&vo);
    while ((c = getopt_long(argc, argv, "s:i:d:r:n:h", opts, NULL)) != -1) {
        st = 0;
        switch (c) {
        case 's': sampler = optarg; break;
        case 'i':
            if (ninputs == 64)
                return aniso_cli_usage_error(cmd, "at most 64 --input files");
            inputs[ninputs++] = optarg;
            break;
        case O_WRAP: wrap = 1; break;
        case 'd': st = aniso_cli_parse_size(cmd, "-d", optarg, &d); break;
        case O_ALL: all = 1; break;
        case O_NRANGE: st = aniso_cli_parse_range(cmd, "--n-range", optarg, &vo.n_min, &vo.n_max); break;
        case 'r': st = aniso_cli_parse_size(cmd, "--realizations", optarg, &vo.realizations); break;
        case 'n': st = aniso_cli_parse_sizes(cmd, "--n", optarg, nlist, 64, &nn); break;
        case O_NRULE:
            if (aniso_n_rule_parse(optarg, &nrule))
                return aniso_cli_usage_error(cmd, "--n-rule: %s", aniso_error_message());
            have_rule = 1;
            break;
        case O_CLAIM:
            if (nclaims == 64)
                return aniso_cli_usage_error(cmd, "at most 64 claims");
            if (aniso_verify_claim_parse(optarg, &claims[nclaims]))
                return aniso_cli_usage_error(cmd, "--claim: %s", aniso_error_message());
            nclaims++;
            break;
        case O_CLAIMS: st = read_claims(cmd, optarg, claims, &nclaims, 64); break;
        case O_PRANGE:
            st = aniso_cli_parse_range(cmd, "--profile-range", optarg, &vo.profile_n_min,
                                       &vo.profile_n_max);
            break;
        case O_SEED: st = aniso_cli_parse_u64(cmd, "--seed", optarg, &vo.seed); break;
        case O_TOL: st = aniso_cli_parse_double(cmd, "--tolerance", optarg, &vo.tolerance); break;
        case O_HALF: st = aniso_cli_parse_double(cmd, "--max-halfwidth", optarg, &vo.max_halfwidth); break;
        case O_ALPHA: st = aniso_cli_parse_double(cmd, "--alpha", optarg, &vo.alpha); break;
        case O_SHEAR: st = aniso_cli_parse_double(cmd, "--shear", optarg, &vo.shear); break;
        case O_THOROUGH: thorough = 1; break;
        case O_JSON: json = 1; break;
        case O_QUIET: quiet = 1; break;
        case 'h': help(); return ANISO_EXIT_OK;
        default: return aniso_cli_usage_error(cmd, "unknown option");
        }
        if (st)
            return st;
    }
    if (optind < argc)
        return aniso_cli_usage_error(cmd, "unexpected argument '%s'", argv[optind]);
    if (!!sampler + !!all + !!ninputs != 1)
        return aniso_cli_usage_error(cmd, "give exactly one of --sampler, --input and --all");
    if (vo.realizations < 8)
        return aniso_cli_usage_error(cmd, "--realizations must be at least 8");
    /* issue 11 (model): any finite shear; the sets are shifted before the
     * shear, so the sheared light field is exact 2-D integration. */
    if (!isfinite(vo.shear) || fabs(vo.shear) > 1000.0)
        return aniso_cli_usage_error(cmd, "--shear must be finite, at most 1000 in magnitude");
    if (!(vo.alpha > 0 && vo.alpha < 1))
        return aniso_cli_usage_error(cmd, "--alpha must be in (0, 1)");
    if (thorough) {
        vo.n_max = vo.n_max < 16384 ? 16384 : vo.n_max;
        vo.realizations = vo.realizations < 1024 ? 1024 : vo.realizations;
        vo.profile_realizations = 64;
        vo.profile_n_max = 16384;
    }
    if (!quiet && aniso_cli_stderr_is_tty())
        vo.progress = progress;
    if (have_rule && nrule == ANISO_N_LIST && !nn)
        return aniso_cli_usage_error(cmd, "--n-rule list needs --n LIST");
    if (nn) {
        vo.n_list = nlist;
        vo.n_count = nn;
    }
    vo.user_claims = claims;
    vo.nuser_claims = nclaims;
    if (all && (nclaims || have_rule))
        return aniso_cli_usage_error(cmd, "--claim and --n-rule describe one sampler: not "
                                     "with --all");

    results = calloc(32, sizeof *results);
    if (!results)
        return aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "out of memory"));
    for (i = 0; (all ? types[i] != NULL : i == 0) && !st; i++) {
        const char *name = all ? types[i]->name : sampler;
        const size_t *vdims = all ? types[i]->verify_dims : NULL;
        size_t pass, npasses = 1;
        while (vdims && vdims[npasses])
            npasses++;
        if (vdims && !vdims[0])
            npasses = 0;
        for (pass = 0; pass < npasses && !st; pass++) {
            aniso_sampler *s = NULL;
            size_t dim = all ? (vdims ? vdims[pass] : types[i]->dim_default) : d;
            if (ninputs) {
                aniso_pointset *sets[64];
                aniso_read_options ro;
                size_t k, nread = 0;
                memset(&ro, 0, sizeof ro);
                ro.wrap = wrap;
                ro.expect_dim = d;
                for (k = 0; k < ninputs && !st; k++)
                    if (!(st = aniso_pointset_read(inputs[k], &ro, &sets[k])))
                        nread++;
                if (!st)
                    st = aniso_sampler_alloc_sets(inputs[0], sets, nread, &s);
                if (st)
                    for (k = 0; k < nread; k++)
                        aniso_pointset_free(sets[k]);
            } else {
                st = aniso_sampler_alloc(name, dim, &s);
            }
            if (!st && have_rule && nrule == ANISO_N_LIST)
                st = aniso_sampler_set_n_list(s, nlist, nn);
            else if (!st && have_rule)
                st = aniso_sampler_set_n_rule(s, nrule);
            if (!st && nres == 32)
                st = aniso_error(ANISO_EINVAL, "more than 32 verify runs");
            if (!st)
                st = aniso_verify_sampler(s, &vo, &results[nres]);
            if (!st)
                nres++;
            aniso_sampler_free(s);
        }
    }
    if (st) {
        int code = aniso_cli_error(cmd, st);
        for (i = 0; i < nres; i++)
            aniso_verify_result_free(results[i]);
        free(results);
        return code;
    }
    m = aniso_verify_holm(results, nres, vo.alpha, vo.max_halfwidth);
    for (i = 0; i < nres; i++) {
        size_t k;
        for (k = 0; k < results[i]->nclaims; k++) {
            aniso_verdict v = results[i]->claims[k].verdict;
            nfail += v == ANISO_VERDICT_FAIL;
            npass += v == ANISO_VERDICT_PASS;
            ninc += v == ANISO_VERDICT_INCONCLUSIVE;
            ntheory += v == ANISO_VERDICT_THEORY;
            nnomodel += v == ANISO_VERDICT_NOMODEL;
            npre += v == ANISO_VERDICT_PREASYMPTOTIC;
        }
        /* issue 11: a discrepancy beyond twice the half-width and 0.25
         * must read FAIL or a finding, never PASS or INCONCLUSIVE. */
        nhidden += aniso_verify_hidden_discrepancies(results[i], nhidden ? NULL : hidden,
                                                     sizeof hidden);
    }
    if (json) {
        json_t *o = json_object(), *arr = json_array();
        char *text;
        for (i = 0; i < nres; i++)
            json_array_append_new(arr, result_json(results[i]));
        json_object_set_new(o, "results", arr);
        json_object_set_new(o, "summary", json_pack("{s:I, s:I, s:I, s:I, s:I, s:I, s:I, s:I}",
                            "claims", (json_int_t) m, "pass", (json_int_t) npass, "fail",
                            (json_int_t) nfail, "inconclusive", (json_int_t) ninc,
                            "theory", (json_int_t) ntheory, "nomodel", (json_int_t) nnomodel,
                            "preasymptotic", (json_int_t) npre,
                            "hidden_discrepancies", (json_int_t) nhidden));
        json_object_set_new(o, "rules", json_pack("{s:s, s:s, s:s, s:s, s:s, s:s, s:s, s:f, s:f}",
                            "fail", "rejected by Holm-Bonferroni over every claim of the run",
                            "pass", "tight: the whole interval within margin of -p (TOST); "
                            "bound: the interval's upper end <= -p + margin",
                            "inconclusive", "neither; or a PASS withheld (not yet asymptotic, "
                            "half-width above max_halfwidth)",
                            "theory", "a rejected spectrum claim whose model integral agrees "
                            "with the measurement at the same N",
                            "nomodel", "model does not apply: a spectrum claim whose fitted "
                            "monomial model does not describe the sampler's variance per N "
                            "(no symbolic rate; the measurement's decision is in the reason)",
                            "preasymptotic", "rejected at the measured N, but holds far out "
                            "(N = 2^40) in a model tested to agree with the measurement there",
                            "lack_of_fit", "ln variance not a line over the sweep: no PASS "
                            "(INCONCLUSIVE, compare per N); a FAIL stays a FAIL",
                            "margin", vo.tolerance, "confidence", vo.confidence));
        json_object_set_new(o, "multiple_testing", json_pack("{s:s, s:f, s:I}", "method",
                            "Holm-Bonferroni", "alpha", vo.alpha, "family", (json_int_t) m));
        json_object_set_new(o, "provenance", json_pack("{s:s, s:I, s:s, s:s}", "version",
                            PACKAGE_VERSION, "seed", (json_int_t) vo.seed, "rng",
                            aniso_rng_name(), "command", aniso_cli_command_line()));
        text = json_dumps(o, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
        json_decref(o);
        if (text) {
            puts(text);
            free(text);
        }
    } else {
        for (i = 0; i < nres; i++)
            print_result(results[i]);
        printf("\n%zu claims: %zu PASS, %zu FAIL, %zu INCONCLUSIVE, %zu THEORY, %zu NOMODEL, "
               "%zu PREASYMPTOTIC; family-wise error controlled at %.3g by Holm-Bonferroni "
               "over all %zu claims; equivalence margin %.2g.\n", m, npass, nfail, ninc,
               ntheory, nnomodel, npre, vo.alpha, m, vo.tolerance);
        if (nhidden)
            printf("%zu claim%s differ from the prediction by more than twice the half-width "
                   "and 0.25 without a FAIL or finding, first: %s\n", nhidden,
                   nhidden == 1 ? "" : "s", hidden);
    }
    for (i = 0; i < nres; i++)
        aniso_verify_result_free(results[i]);
    free(results);
    return nfail ? ANISO_EXIT_FAIL : ANISO_EXIT_OK;
}
