/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_variance.c: `aniso variance`: measured Monte Carlo variance of a
 * sampler on an integrand over a sweep of N, the variance predicted from
 * the same point sets, and the fitted log-log slope. */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "../core/error.h"
#include "../verify/integrand.h"
#include "../core/outfile.h"
#include "../core/pointset.h"
#include "../core/rng.h"
#include "../samplers/sampler.h"
#include "../verify/variance.h"
#include "cli.h"
#include "commands.h"

int aniso_cmd_variance(int argc, char **argv);

static void
progress(void *ctx, size_t done, size_t total, size_t n)
{
    (void) ctx;
    fprintf(stderr, "\raniso variance: N = %zu (%zu/%zu)%s", n, done, total,
            done == total ? "\n" : "");
    fflush(stderr);
}

static void
write_header(FILE *fp, const aniso_variance_result *r, const aniso_integrand *f,
             const char *input)
{
    /* The user's strings escaped: a newline in a name (or in a plugin's
     * path, which the integrand's description holds) must not start a row;
     * the command line is escaped when it is recorded. */
    char *source = aniso_pointset_escape(input ? input : r->sampler);
    char *desc = aniso_pointset_escape(aniso_integrand_description(f));
    fprintf(fp, "# aniso %s: variance of the Monte Carlo estimate over N\n", PACKAGE_VERSION);
    fprintf(fp, "# command: %s\n", aniso_cli_command_line());
    fprintf(fp, "# %s: %s\n", input ? "input" : "sampler", source ? source : "?");
    fprintf(fp, "# integrand: %s\n", desc ? desc : "?");
    free(source);
    free(desc);
    fprintf(fp, "# reference: %s (%s)\n", aniso_integrand_integral_text(f),
            aniso_integrand_integral_method(f));
    fprintf(fp, "# d: %zu\n# realizations: %zu%s\n# seed: %llu\n# rng: %s\n", r->dim,
            r->realizations, r->deterministic ? " (one point set per N)" : "",
            (unsigned long long) r->seed, aniso_rng_name());
    if (r->sheared)
        fprintf(fp, "# shear: %.17g (x'=frac(x+s u), y'=frac(y+s v), after the shift)\n",
                r->shear);
    if (r->no_shift)
        fprintf(fp, "# shift: none; variance = mean squared error about the reference; "
                    "lower, upper: %g chi-square interval\n", r->confidence);
    else
        fprintf(fp, "# shift: Cranley-Patterson rotation per realisation; variance = sample "
                    "variance; lower, upper: %g chi-square interval (kurtosis-adjusted "
                    "degrees of freedom)\n", r->confidence);
    fprintf(fp, "# predicted: %s\n", aniso_cli_shown(r->prediction_note));
    if (!aniso_integrand_is_periodic(f))
        fprintf(fp, "# warning: the integrand is not 1-periodic (non-integer light-field "
                    "shear); the shifted estimator is unbiased but the spectral theory does "
                    "not apply exactly\n");
    fprintf(fp, "# slope: %.6g [%.6g, %.6g] (%g interval, weighted least squares on ln N, "
                "%zu points)\n", r->fit.slope, r->fit.slope_lo, r->fit.slope_hi, r->confidence,
            r->fit.points_used);
}

static json_t *
fit_json(const aniso_variance_fit *fit)
{
    json_t *o = json_object(), *ci = json_array();
    json_object_set_new(o, "slope", aniso_cli_json_number(fit->slope));
    json_array_append_new(ci, aniso_cli_json_number(fit->slope_lo));
    json_array_append_new(ci, aniso_cli_json_number(fit->slope_hi));
    json_object_set_new(o, "slope_ci", ci);
    json_object_set_new(o, "slope_se", aniso_cli_json_number(fit->slope_se));
    json_object_set_new(o, "slope_nu", aniso_cli_json_number(fit->slope_nu));
    json_object_set_new(o, "points_used", json_integer((json_int_t) fit->points_used));
    json_object_set_new(o, "weighted", json_boolean(fit->weighted));
    json_object_set_new(o, "chi2_reduced", aniso_cli_json_number(fit->chi2_red));
    json_object_set_new(o, "lack_of_fit_p", aniso_cli_json_number(fit->lof_p));
    json_object_set_new(o, "lack_of_fit", json_boolean(fit->lack_of_fit));
    return o;
}

static json_t *
result_json(const aniso_variance_result *r, const aniso_integrand *f, const char *input)
{
    json_t *o = json_object(), *pts = json_array(), *prov = json_object(), *ci = json_array();
    size_t i;
    json_object_set_new(o, "slope", aniso_cli_json_number(r->fit.slope));
    json_array_append_new(ci, aniso_cli_json_number(r->fit.slope_lo));
    json_array_append_new(ci, aniso_cli_json_number(r->fit.slope_hi));
    json_object_set_new(o, "slope_ci", ci);
    json_object_set_new(o, "slope_se", aniso_cli_json_number(r->fit.slope_se));
    json_object_set_new(o, "slope_nu", aniso_cli_json_number(r->fit.slope_nu));
    json_object_set_new(o, "confidence", json_real(r->confidence));
    json_object_set_new(o, "measured_fit", fit_json(&r->fit));
    json_object_set_new(o, "predicted_fit", fit_json(&r->predicted_fit));
    json_object_set_new(o, "prediction_note", json_string(r->prediction_note));
    json_object_set_new(o, "identity_points", json_integer((json_int_t) r->identity_points));
    json_object_set_new(o, "identity_p", aniso_cli_json_number(r->identity_p_family));
    json_object_set_new(o, "statistic", json_string(r->no_shift ? "mean squared error"
                                                                : "sample variance"));
    for (i = 0; i < r->count; i++) {
        const aniso_variance_point *p = &r->points[i];
        json_t *q = json_object();
        json_object_set_new(q, "n", json_integer((json_int_t) p->n));
        json_object_set_new(q, "variance", aniso_cli_json_number(p->variance));
        json_object_set_new(q, "lower", aniso_cli_json_number(p->lower));
        json_object_set_new(q, "upper", aniso_cli_json_number(p->upper));
        json_object_set_new(q, "predicted", aniso_cli_json_number(p->predicted));
        json_object_set_new(q, "predicted_se", aniso_cli_json_number(p->predicted_se));
        json_object_set_new(q, "predicted_realizations",
                            json_integer((json_int_t) p->predicted_realizations));
        json_object_set_new(q, "realizations", json_integer((json_int_t) p->realizations));
        json_object_set_new(q, "mean", aniso_cli_json_number(p->mean));
        json_object_set_new(q, "bias", aniso_cli_json_number(p->bias));
        json_object_set_new(q, "bias_se", aniso_cli_json_number(p->bias_se));
        json_object_set_new(q, "dof", aniso_cli_json_number(p->dof));
        json_object_set_new(q, "identity_z", aniso_cli_json_number(p->identity_z));
        json_object_set_new(q, "identity_p", aniso_cli_json_number(p->identity_p));
        json_array_append_new(pts, q);
    }
    json_object_set_new(o, "points", pts);
    json_object_set_new(prov, "version", json_string(PACKAGE_VERSION));
    json_object_set_new(prov, "seed", json_integer((json_int_t) r->seed));
    json_object_set_new(prov, "rng", json_string(aniso_rng_name()));
    json_object_set_new(prov, "sampler", input ? json_null() : json_string(r->sampler));
    if (input)
        json_object_set_new(prov, "input", json_string(input));
    json_object_set_new(prov, "integrand", json_string(r->integrand));
    json_object_set_new(prov, "integrand_description", json_string(r->integrand_description));
    json_object_set_new(prov, "integrand_class",
                        json_string(aniso_integrand_class_name(aniso_integrand_get_class(f))));
    json_object_set_new(prov, "reference", json_real(r->reference));
    json_object_set_new(prov, "reference_text", json_string(aniso_integrand_integral_text(f)));
    json_object_set_new(prov, "dimension", json_integer((json_int_t) r->dim));
    json_object_set_new(prov, "realizations", json_integer((json_int_t) r->realizations));
    json_object_set_new(prov, "shift", json_boolean(!r->no_shift));
    json_object_set_new(prov, "shear", r->sheared ? json_real(r->shear) : json_null());
    json_object_set_new(prov, "deterministic", json_boolean(r->deterministic));
    json_object_set_new(prov, "command", json_string(aniso_cli_command_line()));
    json_object_set_new(o, "provenance", prov);
    return o;
}

static int
write_csv(const char *prefix, const aniso_variance_result *r, const aniso_integrand *f,
          const char *input)
{
    aniso_outfile *of;
    size_t len = strlen(prefix) + 8;
    char *path = malloc(len);
    int st;
    if (!path)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    snprintf(path, len, "%s.csv", prefix);
    st = aniso_outfile_open(path, &of);
    if (!st) {
        FILE *fp = aniso_outfile_stream(of);
        write_header(fp, r, f, input);
        st = aniso_variance_write_csv(r, fp);
        if (st)
            aniso_outfile_abort(of);
        else
            st = aniso_outfile_commit(of);
    }
    free(path);
    return st;
}

/* Everything `aniso variance` parses. */
typedef struct {
    aniso_cli_common c;
    const char *integrand, *nrule_text, *shear_arg;
    aniso_variance_options o;
    aniso_integrand_params p;
    double center[ANISO_MAX_DIM], dirs[ANISO_MAX_DIM], plane_shear;
    long dir[ANISO_MAX_DIM];
    size_t ncenter, ndir;
    int have_plane_shear, have_predict_max;
    aniso_n_rule nrule;
} variance_args;

static const char description[] =
    "Monte Carlo variance of the estimate (1/N) sum f(x_k) over a sweep of N: every\n"
    "realisation is Cranley-Patterson rotated (a uniform toroidal shift), optionally\n"
    "lens-sheared after it.  Writes PREFIX.csv with n,variance,lower,upper,predicted\n"
    "(after '#' provenance lines): the sample variance over the realisations, its\n"
    "chi-square confidence interval, and the variance predicted from the same point\n"
    "sets by the exact dual form N^-2 sum_{j,k} A(x_j - x_k) - I^2 (nan where not\n"
    "computed: N above --predict-max-n, or no closed-form autocorrelation A).  The\n"
    "log-log slope is fitted by weighted least squares (a rate N^-p gives -p).  The\n"
    "default sweep is --n-range 16:65536.\n"
    "-d/--dim is the sampler's dimension and the integrand's (gaussian, cosines,\n"
    "ball; default 2).  With --input, files of one N are realisations of that N, and\n"
    "a single realisation is shifted R times (-r, default 1000).";

/* The integrand list after the options (built once: the list is the library's). */
static const char *
epilog(void)
{
    static char buf[4096];
    const aniso_integrand_type *const *t = aniso_integrand_types();
    size_t len, i;
    len = (size_t) snprintf(buf, sizeof buf, "Integrands:\n");
    for (i = 0; t[i] && len < sizeof buf; i++) {
        char name[64];
        const char *d = t[i]->description, *cut, *q;
        const char *col = name;
        snprintf(name, sizeof name, "%s%s", t[i]->name, t[i]->arg ? t[i]->arg : "");
        /* the description in lines of at most 56 characters, cut at spaces */
        while (strlen(d) > 56 && len < sizeof buf) {
            for (cut = NULL, q = d; *q && q - d <= 56; q++)
                if (*q == ' ')
                    cut = q;
            if (!cut)
                break;
            len += (size_t) snprintf(buf + len, sizeof buf - len, "  %-20s %.*s\n", col,
                                     (int) (cut - d), d);
            d = cut + 1;
            col = "";
        }
        if (len < sizeof buf)
            len += (size_t) snprintf(buf + len, sizeof buf - len, "  %-20s %s\n", col, d);
    }
    return buf;
}

/* The command's own options (the ranges are the library's: integrand.c). */
static void
own_options(variance_args *a, aniso_cli_opt *t)
{
    aniso_variance_options *o = &a->o;
    aniso_integrand_params *p = &a->p;
    size_t k = 0;
#define OPT(...) (t[k++] = (aniso_cli_opt) { __VA_ARGS__ })
    OPT("integrand", 'f', ANISO_CLI_STRING, &a->integrand, 0, 0, 0, "NAME",
        "integrand (below) or plugin:PATH.so", .seen = NULL);
    OPT("n-rule", 0, ANISO_CLI_STRING, &a->nrule_text, 0, 0, 0, "RULE",
        "the N the sampler can make: any, square, pow2,\npow4, list (= the --n values); "
        "sweeps keep to it", .seen = NULL);
    OPT("shear", 0, ANISO_CLI_STRING, &a->shear_arg, 0, 0, 0, "S",
        "lens shear x'=frac(x+S u), y'=frac(y+S v) after the\nshift (4-D; any real S); S "
        "may be 'plane' or\n'occluder': the light field's own depths", .seen = NULL);
    OPT("no-shift", 0, ANISO_CLI_FLAG, &o->no_shift, 0, 0, 0, NULL,
        "no rotation: mean squared error about the reference\nand bias (for deterministic "
        "QMC)", .seen = NULL);
    OPT("predict-max-n", 0, ANISO_CLI_SIZE, &o->predict_max_n, 0, (double) ANISO_CLI_MAX_N, 0,
        "N", "largest N predicted (O(N^2) pairs; default 4096)", .seen = &a->have_predict_max);
    OPT("predict-realizations", 0, ANISO_CLI_SIZE, &o->predict_realizations, 1,
        (double) ANISO_CLI_MAX_R, 0, "P",
        "least number of sets averaged in the prediction\n(default 16)", .seen = NULL);
    OPT("predict-pairs", 0, ANISO_CLI_DOUBLE, &o->predict_pairs, 0, 1e18, 0, "M",
        "pair budget per N: more sets where N is small\n(default 16777216)", .seen = NULL);
    OPT("confidence", 0, ANISO_CLI_DOUBLE, &o->confidence, 0, 1,
        ANISO_CLI_OPEN_MIN | ANISO_CLI_OPEN_MAX, "C", "of every interval (default 0.95)",
        .seen = NULL);
    OPT("radius", 0, ANISO_CLI_DOUBLE, &p->radius, 0, 0.25, ANISO_CLI_OPEN_MIN, "R",
        "disk, ball radius, 0 < R <= 1/4 (default 0.25)", .seen = NULL);
    OPT("sigma", 0, ANISO_CLI_DOUBLE, &p->sigma, 0, 1, ANISO_CLI_OPEN_MIN, "S",
        "gaussian width, in (0, 1] (default 0.1)", .seen = NULL);
    OPT("center", 0, ANISO_CLI_DOUBLES, a->center, -1e6, 1e6, 0, "X,Y,..",
        "gaussian, disk, ball centre (default 0.5,..)", .cap = ANISO_MAX_DIM,
        .count = &a->ncenter);
    OPT("direction", 0, ANISO_CLI_DOUBLES, a->dirs, -1e6, 1e6, 0, "P,Q",
        "step direction, integers (default 1,0)", .cap = ANISO_MAX_DIM, .count = &a->ndir);
    OPT("plane-shear", 0, ANISO_CLI_DOUBLE, &a->plane_shear, -1000, 1000, 0, "S",
        "lightfield s, lightfield-occluder s2 (2, 1)", .seen = &a->have_plane_shear);
    OPT("occluder-shear", 0, ANISO_CLI_DOUBLE, &p->shear_occluder, -100, 100, 0, "S",
        "lightfield-occluder s1 (default 3)", .seen = NULL);
    OPT("occluder-width", 0, ANISO_CLI_DOUBLE, &p->occluder_width, 0, 1,
        ANISO_CLI_OPEN_MIN | ANISO_CLI_OPEN_MAX, "W",
        "lightfield-occluder stripe width (default 0.5)", .seen = NULL);
    OPT("texture-cells", 0, ANISO_CLI_SIZE, &p->texture_cells, 1, 64, 0, "P",
        "Perlin cells per period, 1..64 (default 4)", .seen = NULL);
#undef OPT
    t[k] = (aniso_cli_opt) { NULL, 0, ANISO_CLI_FLAG, NULL, 0, 0, 0, NULL, NULL, .seen = NULL };
}

/* The options into a, with the library's options and parameters filled in.
 * ANISO_CLI_RUN or an exit status. */
static int
parse_args(variance_args *a, int argc, char **argv)
{
    const char *cmd = "variance";
    aniso_cli_opt table[24];
    aniso_cli_spec spec = { "variance",
                            "variance (--sampler NAME | --input FILE...) --integrand NAME "
                            "[options]",
                            description,
                            ANISO_CLI_SOURCE | ANISO_CLI_SWEEP | ANISO_CLI_SHORT_N_LIST
                                | ANISO_CLI_REALIZATIONS | ANISO_CLI_SEED | ANISO_CLI_OUTPUT
                                | ANISO_CLI_JSON | ANISO_CLI_QUIET | ANISO_CLI_INPUT_TAKES_R
                                | ANISO_CLI_INPUT_TAKES_SEED | ANISO_CLI_SIZES_PRESET,
                            table, NULL };
    aniso_cli_common *c = &a->c;
    size_t i;
    int st;

    memset(a, 0, sizeof *a);
    aniso_variance_options_default(&a->o);
    aniso_integrand_params_default(&a->p);
    aniso_cli_common_init(c);
    c->R = a->o.realizations;
    c->output = "variance";
    c->help_n = "N values, comma-separated (as --n)";
    c->help_r = "realisations per N (default 1000; also\n--realisations)";
    c->help_output = "output prefix (default 'variance')";
    a->nrule = ANISO_N_ANY;
    spec.epilog = epilog();
    own_options(a, table);
    if ((st = aniso_cli_parse(&spec, c, argc, argv)) != ANISO_CLI_RUN)
        return st;
    if (!a->integrand)
        return aniso_cli_usage_error(cmd, "--integrand is required (see --help for the list)");
    if ((st = aniso_cli_check_integrand(cmd, a->integrand)))
        return st;
    if (a->nrule_text && aniso_sampler_n_rule_parse(a->nrule_text, &a->nrule))
        return aniso_cli_usage_error(cmd, "--n-rule: %s", aniso_error_message());
    for (i = 0; i < a->ndir; i++) {
        if (a->dirs[i] != floor(a->dirs[i]))
            return aniso_cli_usage_error(cmd, "--direction needs integers, not '%.17g'",
                                         a->dirs[i]);
        a->dir[i] = (long) a->dirs[i];
    }
    if (c->have_dim)
        a->p.dim = c->dim;
    if (a->ncenter)
        a->p.center = a->center;
    if (a->ndir) {
        a->p.direction = a->dir;
        a->p.direction_len = a->ndir;
    }
    if (a->have_plane_shear)
        a->p.shear = a->p.shear_plane = a->plane_shear;
    if (c->have_sizes && c->ninputs)
        return aniso_cli_usage_error(cmd, "--sizes sets a sampler's sweep: not with --input "
                                     "(the files are the sizes)");
    if (c->have_range) {
        a->o.n_min = c->n_range[0];
        a->o.n_max = c->n_range[1];
    }
    a->o.n_ratio = c->ratio;
    a->o.seed = c->seed;
    a->o.realizations = c->R;
    if (c->ninputs && !c->have_r)
        a->o.realizations = 0; /* every realisation of a file; 1000 shifts of a single set */
    if (c->n_count) {
        a->o.n_list = c->n_list;
        a->o.n_count = c->n_count;
    }
    return ANISO_CLI_RUN;
}

/* --shear S, 'plane' or 'occluder' (the integrand's own depths) into o. */
static int
resolve_shear(const char *cmd, variance_args *a, const aniso_integrand *f)
{
    const char *arg = a->shear_arg;
    double plane, occ;
    int st;
    if (!arg)
        return 0;
    a->o.shear_set = 1;
    if (strcmp(arg, "plane") != 0 && strcmp(arg, "occluder") != 0)
        return aniso_cli_parse_double(cmd, "--shear", arg, &a->o.shear);
    if ((st = aniso_integrand_lightfield_shears(f, &plane, &occ)))
        return aniso_cli_error(cmd, st);
    a->o.shear = strcmp(arg, "plane") == 0 ? plane : occ;
    if (isnan(a->o.shear))
        return aniso_cli_usage_error(cmd, "integrand '%s' has no occluder depth", a->integrand);
    return 0;
}

/* --sizes for a sampler of dimension dim: the preset, then every size the
 * user gave explicitly over it. */
static void
apply_sizes(variance_args *a, size_t dim)
{
    aniso_cli_common *c = &a->c;
    size_t pmax = a->o.predict_max_n;
    if (!c->have_sizes)
        return;
    aniso_variance_options_sizes(&a->o, (aniso_sizes) c->sizes, dim);
    if (c->have_range) {
        a->o.n_min = c->n_range[0];
        a->o.n_max = c->n_range[1];
    }
    if (c->have_r)
        a->o.realizations = c->R;
    if (a->have_predict_max)
        a->o.predict_max_n = pmax;
}

/* The sweep from the sampler or the --input files; a library status (the
 * input-reading errors are printed and returned as an exit status in *code). */
static int
run_sweep(const char *cmd, variance_args *a, const aniso_integrand *f,
          aniso_variance_result **res, int *code)
{
    aniso_cli_common *c = &a->c;
    aniso_sampler *s = NULL;
    aniso_pointset **sets = NULL;
    size_t nsets = 0;
    int st;
    if (c->sampler) {
        st = aniso_sampler_alloc(c->sampler, aniso_integrand_dim(f), &s);
        /* The N the sampler can make: a rule, or (--n-rule list) the --n list. */
        if (!st && a->nrule_text && a->nrule == ANISO_N_LIST)
            st = c->n_count ? aniso_sampler_set_n_list(s, c->n_list, c->n_count)
                            : aniso_error(ANISO_EINVAL, "--n-rule list needs --n LIST");
        else if (!st && a->nrule_text)
            st = aniso_sampler_set_n_rule(s, a->nrule);
        if (!st) {
            aniso_sampler_set_timeout(s, c->timeout);
            apply_sizes(a, aniso_integrand_dim(f));
            st = aniso_variance_sweep(s, f, &a->o, res);
        }
        aniso_sampler_free(s);
        return st;
    }
    c->dim = aniso_integrand_dim(f);
    if ((*code = aniso_cli_read_inputs(cmd, c, &sets, &nsets)))
        return ANISO_SUCCESS;
    st = aniso_variance_sweep_pointsets((const aniso_pointset *const *) sets, nsets, f, &a->o,
                                        res);
    aniso_cli_free_sets(sets, nsets);
    return st;
}

static int
print_result(const char *cmd, const variance_args *a, const aniso_variance_result *res,
             const aniso_integrand *f, const char *input)
{
    if (a->c.json) {
        json_t *j = result_json(res, f, input);
        char *text = json_dumps(j, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
        int code = ANISO_EXIT_OK;
        if (text) {
            printf("%s\n", text);
            free(text);
        } else
            code = aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "cannot format JSON"));
        json_decref(j);
        return code;
    }
    printf("%s on %s: slope %.4f [%.4f, %.4f] (%g interval, %zu N from %zu to %zu)\n",
           aniso_cli_shown(res->sampler), aniso_cli_shown(aniso_integrand_name(f)),
           res->fit.slope, res->fit.slope_lo,
           res->fit.slope_hi, res->confidence, res->count, res->points[0].n,
           res->points[res->count - 1].n);
    printf("predicted: %s\n", aniso_cli_shown(res->prediction_note));
    if (res->identity_points || res->fit.lack_of_fit)
        aniso_variance_identity_print(res, "  ", stdout);
    printf("wrote %s.csv\n", aniso_cli_shown(a->c.output));
    return ANISO_EXIT_OK;
}

int
aniso_cmd_variance(int argc, char **argv)
{
    const char *cmd = "variance", *input;
    variance_args a;
    aniso_integrand *f = NULL;
    aniso_variance_result *res = NULL;
    int st, code = ANISO_EXIT_OK;

    if ((st = parse_args(&a, argc, argv)) != ANISO_CLI_RUN)
        return st;
    if ((st = aniso_integrand_alloc(a.integrand, &a.p, &f)))
        return aniso_cli_error(cmd, st);
    if ((code = resolve_shear(cmd, &a, f))) {
        aniso_integrand_free(f);
        return code;
    }
    if (!a.c.json && !a.c.quiet && aniso_cli_stderr_is_tty())
        a.o.progress = progress;
    input = a.c.sampler ? NULL : aniso_cli_inputs_text(&a.c);
    st = run_sweep(cmd, &a, f, &res, &code);
    if (!st && !code)
        st = write_csv(a.c.output, res, f, input);
    /* The measurement must agree with the identity from the same sets:
     * otherwise aniso is wrong, not the sampler (exit 4). */
    if (!st && !code)
        st = aniso_variance_identity_check(res, 0.0);
    if (st)
        code = aniso_cli_error(cmd, st);
    else if (!code)
        code = print_result(cmd, &a, res, f, input);
    aniso_variance_result_free(res);
    aniso_integrand_free(f);
    return code;
}
