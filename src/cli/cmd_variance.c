/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_variance.c: `aniso variance`: measured Monte Carlo variance of a
 * sampler on an integrand over a sweep of N, the variance predicted from
 * the same point sets, and the fitted log-log slope. */
#include <config.h>

#include <getopt.h>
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

#define MAX_INPUTS 64

static void
help(void)
{
    size_t n, i;
    const aniso_integrand_info *list = aniso_integrand_list(&n);
    printf("Usage: aniso variance (--sampler NAME | --input FILE...) --integrand NAME [options]\n\n"
           "Monte Carlo variance of the estimate (1/N) sum f(x_k) over a sweep of N: every\n"
           "realisation is Cranley-Patterson rotated (a uniform toroidal shift), optionally\n"
           "lens-sheared after it.  Writes PREFIX.csv with n,variance,lower,upper,predicted\n"
           "(after '#' provenance lines): the sample variance over the realisations, its\n"
           "chi-square confidence interval, and the variance predicted from the same point\n"
           "sets by the exact dual form N^-2 sum_{j,k} A(x_j - x_k) - I^2 (nan where not\n"
           "computed: N above --predict-max-n, or no closed-form autocorrelation A).  The\n"
           "log-log slope is fitted by weighted least squares (a rate N^-p gives -p).\n\n"
           "  -s, --sampler NAME        built-in sampler (see 'aniso samplers') or 'exec:CMD'\n"
           "  -i, --input FILE          point sets from a file, one N per file (repeatable;\n"
           "                            a file with one realisation is shifted R times)\n"
           "  -f, --integrand NAME      integrand (below) or plugin:PATH.so\n"
           "      --n-range LO:HI       N range (default 16:65536); the sampler's valid N\n"
           "      --n-ratio X           spacing of the sweep (default 2)\n"
           "  -n, --n LIST              explicit comma-separated N values instead\n"
           "      --n-rule RULE         the N the sampler can make: any, square, pow2,\n"
           "                            pow4, list (= the --n values); sweeps keep to it\n"
           "  -r, --realizations R      realisations per N (default 1000)\n"
           "      --seed S              seed (default 1); same seed, same bits\n"
           "      --shear S             lens shear x'=frac(x+S u), y'=frac(y+S v) after the\n"
           "                            shift (4-D; any real S); S may be 'plane' or\n"
           "                            'occluder': the light field's own depths\n"
           "      --no-shift            no rotation: mean squared error about the reference\n"
           "                            and bias (for deterministic QMC)\n"
           "      --predict-max-n N     largest N predicted (O(N^2) pairs; default 4096)\n"
           "      --predict-realizations P  least number of sets averaged in the prediction\n"
           "                            (default 16)\n"
           "      --predict-pairs M     pair budget per N: more sets where N is small\n"
           "                            (default 16777216)\n"
           "      --confidence C        of every interval (default 0.95)\n"
           "  -o, --output PREFIX       output prefix (default 'variance')\n"
           "      --json                print a JSON object on standard output\n"
           "      --timeout SEC         time limit per run of an exec: sampler (default 60)\n"
           "Integrand parameters:\n"
           "  -d, --dim D               dimension (gaussian, cosines; default 2)\n"
           "      --radius R            disk, ball radius, 0 < R <= 1/4 (default 0.25)\n"
           "      --sigma S             gaussian width (default 0.1)\n"
           "      --center X,Y,..       gaussian, disk, ball centre (default 0.5,..)\n"
           "      --direction P,Q       step direction, integers (default 1,0)\n"
           "      --plane-shear S       lightfield s, lightfield-occluder s2 (2, 1)\n"
           "      --occluder-shear S    lightfield-occluder s1 (default 3)\n"
           "      --occluder-width W    lightfield-occluder stripe width (default 0.5)\n"
           "      --texture-cells P     Perlin cells per period (default 4)\n"
           "  -h, --help                this help\n\nIntegrands:\n");
    for (i = 0; i < n; i++)
        printf("  %-20s %s\n", list[i].name, list[i].description);
    printf("  %-20s a C plugin exporting double aniso_integrand_eval(const double *x,\n"
           "  %-20s size_t d) and const double aniso_integrand_reference\n", "plugin:PATH", "");
}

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
    fprintf(fp, "# aniso %s: variance of the Monte Carlo estimate over N\n", PACKAGE_VERSION);
    fprintf(fp, "# command: %s\n", aniso_cli_command_line());
    if (input)
        fprintf(fp, "# input: %s\n", input);
    else
        fprintf(fp, "# sampler: %s\n", r->sampler);
    fprintf(fp, "# integrand: %s\n", aniso_integrand_description(f));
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
    fprintf(fp, "# predicted: %s\n", r->prediction_note);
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

int
aniso_cmd_variance(int argc, char **argv)
{
    enum { O_SEED = 256, O_NRANGE, O_NRATIO, O_NLIST, O_NRULE, O_SHEAR, O_NOSHIFT, O_PMAX, O_PREAL,
           O_CONF, O_PPAIRS, O_JSON, O_TIMEOUT, O_RADIUS, O_SIGMA, O_CENTER, O_DIRECTION, O_PSHEAR,
           O_OSHEAR, O_OWIDTH, O_CELLS };
    static const struct option opts[] = {
        { "sampler", required_argument, NULL, 's' },
        { "input", required_argument, NULL, 'i' },
        { "integrand", required_argument, NULL, 'f' },
        { "n-range", required_argument, NULL, O_NRANGE },
        { "n-ratio", required_argument, NULL, O_NRATIO },
        { "n", required_argument, NULL, 'n' },
        { "n-rule", required_argument, NULL, O_NRULE },
        { "realizations", required_argument, NULL, 'r' },
        { "seed", required_argument, NULL, O_SEED },
        { "shear", required_argument, NULL, O_SHEAR },
        { "no-shift", no_argument, NULL, O_NOSHIFT },
        { "predict-max-n", required_argument, NULL, O_PMAX },
        { "predict-realizations", required_argument, NULL, O_PREAL },
        { "confidence", required_argument, NULL, O_CONF },
        { "predict-pairs", required_argument, NULL, O_PPAIRS },
        { "output", required_argument, NULL, 'o' },
        { "json", no_argument, NULL, O_JSON },
        { "timeout", required_argument, NULL, O_TIMEOUT },
        { "dim", required_argument, NULL, 'd' },
        { "radius", required_argument, NULL, O_RADIUS },
        { "sigma", required_argument, NULL, O_SIGMA },
        { "center", required_argument, NULL, O_CENTER },
        { "direction", required_argument, NULL, O_DIRECTION },
        { "plane-shear", required_argument, NULL, O_PSHEAR },
        { "occluder-shear", required_argument, NULL, O_OSHEAR },
        { "occluder-width", required_argument, NULL, O_OWIDTH },
        { "texture-cells", required_argument, NULL, O_CELLS },
        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 }
    };
    const char *cmd = "variance", *sampler = NULL, *integrand = NULL, *prefix = "variance";
    const char *inputs[MAX_INPUTS], *shear_arg = NULL;
    size_t ninputs = 0, nlist[ANISO_VARIANCE_MAX_POINTS], nn = 0, ncenter = 0, ndir = 0, i;
    size_t R = 1000;
    double center[ANISO_MAX_DIM], dirs[ANISO_MAX_DIM], timeout = 60.0, v;
    long dir[ANISO_MAX_DIM];
    int json = 0, have_r = 0, c, st = 0, code = ANISO_EXIT_OK;
    int have_rule = 0;
    aniso_n_rule nrule = ANISO_N_ANY;
    aniso_variance_options o;
    aniso_integrand_params p;
    aniso_integrand *f = NULL;
    aniso_sampler *s = NULL;
    aniso_variance_result *res = NULL;
    aniso_pointset *sets[MAX_INPUTS];
    char inputs_text[4096] = "";

    aniso_variance_options_default(&o);
    aniso_integrand_params_default(&p);
    while ((c = getopt_long(argc, argv, "s:i:f:r:o:d:n:h", opts, NULL)) != -1) {
        st = 0;
        switch (c) {
        case 's': sampler = optarg; break;
        case 'i':
            if (ninputs == MAX_INPUTS)
                return aniso_cli_usage_error(cmd, "at most %d --input files", MAX_INPUTS);
            inputs[ninputs++] = optarg;
            break;
        case 'f': integrand = optarg; break;
        case O_NRANGE: st = aniso_cli_parse_range(cmd, "--n-range", optarg, &o.n_min, &o.n_max); break;
        case O_NRATIO:
            st = aniso_cli_parse_double(cmd, "--n-ratio", optarg, &o.n_ratio);
            if (!st && o.n_ratio < 1.1)
                return aniso_cli_usage_error(cmd, "--n-ratio must be at least 1.1");
            break;
        case O_NRULE:
            if (aniso_n_rule_parse(optarg, &nrule))
                return aniso_cli_usage_error(cmd, "--n-rule: %s", aniso_error_message());
            have_rule = 1;
            break;
        case 'n':
        case O_NLIST:
            st = aniso_cli_parse_sizes(cmd, "--n", optarg, nlist, ANISO_VARIANCE_MAX_POINTS, &nn);
            break;
        case 'r': st = aniso_cli_parse_size(cmd, "--realizations", optarg, &R); have_r = 1; break;
        case O_SEED: st = aniso_cli_parse_u64(cmd, "--seed", optarg, &o.seed); break;
        case O_SHEAR: shear_arg = optarg; break;
        case O_NOSHIFT: o.no_shift = 1; break;
        case O_PMAX: st = aniso_cli_parse_size(cmd, "--predict-max-n", optarg, &o.predict_max_n); break;
        case O_PREAL:
            st = aniso_cli_parse_size(cmd, "--predict-realizations", optarg,
                                      &o.predict_realizations);
            break;
        case O_CONF:
            st = aniso_cli_parse_double(cmd, "--confidence", optarg, &o.confidence);
            if (!st && !(o.confidence > 0.0 && o.confidence < 1.0))
                return aniso_cli_usage_error(cmd, "--confidence must be in (0, 1)");
            break;
        case O_PPAIRS:
            st = aniso_cli_parse_double(cmd, "--predict-pairs", optarg, &o.predict_pairs);
            if (!st && o.predict_pairs < 0)
                return aniso_cli_usage_error(cmd, "--predict-pairs must not be negative");
            break;
        case 'o': prefix = optarg; break;
        case O_JSON: json = 1; break;
        case O_TIMEOUT: st = aniso_cli_parse_double(cmd, "--timeout", optarg, &timeout); break;
        case 'd': st = aniso_cli_parse_size(cmd, "--dim", optarg, &p.dim); break;
        case O_RADIUS: st = aniso_cli_parse_double(cmd, "--radius", optarg, &p.radius); break;
        case O_SIGMA: st = aniso_cli_parse_double(cmd, "--sigma", optarg, &p.sigma); break;
        case O_CENTER:
            st = aniso_cli_parse_doubles(cmd, "--center", optarg, center, ANISO_MAX_DIM, &ncenter);
            break;
        case O_DIRECTION:
            st = aniso_cli_parse_doubles(cmd, "--direction", optarg, dirs, ANISO_MAX_DIM, &ndir);
            for (i = 0; !st && i < ndir; i++) {
                if (dirs[i] != floor(dirs[i]) || fabs(dirs[i]) > 1e6)
                    return aniso_cli_usage_error(cmd, "--direction needs integers, not '%s'",
                                                 optarg);
                dir[i] = (long) dirs[i];
            }
            break;
        case O_PSHEAR: st = aniso_cli_parse_double(cmd, "--plane-shear", optarg, &v); p.shear = p.shear_plane = v; break;
        case O_OSHEAR: st = aniso_cli_parse_double(cmd, "--occluder-shear", optarg, &p.shear_occluder); break;
        case O_OWIDTH: st = aniso_cli_parse_double(cmd, "--occluder-width", optarg, &p.occluder_width); break;
        case O_CELLS: st = aniso_cli_parse_size(cmd, "--texture-cells", optarg, &p.texture_cells); break;
        case 'h': help(); return ANISO_EXIT_OK;
        default: return aniso_cli_usage_error(cmd, "unknown option");
        }
        if (st)
            return st;
    }
    if (optind < argc)
        return aniso_cli_usage_error(cmd, "unexpected argument '%s'", argv[optind]);
    if (!!sampler == !!ninputs)
        return aniso_cli_usage_error(cmd, "give exactly one of --sampler and --input");
    if (!integrand)
        return aniso_cli_usage_error(cmd, "--integrand is required (see --help for the list)");
    if (nn && ninputs)
        return aniso_cli_usage_error(cmd, "--n does not apply to --input");
    if (ncenter)
        p.center = center;
    if (ndir) {
        p.direction = dir;
        p.direction_len = ndir;
    }
    o.realizations = R;
    if (ninputs && !have_r)
        o.realizations = 0; /* every realisation of a file; 1000 shifts of a single set */
    if (nn) {
        o.n_list = nlist;
        o.n_count = nn;
    }

    if ((st = aniso_integrand_alloc(integrand, &p, &f)))
        return aniso_cli_error(cmd, st);
    if (shear_arg) {
        double plane, occ;
        o.shear_set = 1;
        if (strcmp(shear_arg, "plane") == 0 || strcmp(shear_arg, "occluder") == 0) {
            if ((st = aniso_integrand_lightfield_shears(f, &plane, &occ))) {
                aniso_integrand_free(f);
                return aniso_cli_error(cmd, st);
            }
            o.shear = strcmp(shear_arg, "plane") == 0 ? plane : occ;
            if (isnan(o.shear)) {
                aniso_integrand_free(f);
                return aniso_cli_usage_error(cmd, "integrand '%s' has no occluder depth",
                                             integrand);
            }
        } else if ((st = aniso_cli_parse_double(cmd, "--shear", shear_arg, &o.shear))) {
            aniso_integrand_free(f);
            return st;
        }
    }
    if (!json && aniso_cli_stderr_is_tty())
        o.progress = progress;

    if (sampler) {
        st = aniso_sampler_alloc(sampler, aniso_integrand_dim(f), &s);
        /* The N the sampler can make: a rule, or (--n-rule list) the --n list. */
        if (!st && have_rule && nrule == ANISO_N_LIST)
            st = nn ? aniso_sampler_set_n_list(s, nlist, nn)
                    : aniso_error(ANISO_EINVAL, "--n-rule list needs --n LIST");
        else if (!st && have_rule)
            st = aniso_sampler_set_n_rule(s, nrule);
        if (!st) {
            aniso_sampler_set_timeout(s, timeout);
            st = aniso_variance_sweep(s, f, &o, &res);
        }
    } else {
        aniso_read_options ro;
        memset(&ro, 0, sizeof ro);
        ro.expect_dim = aniso_integrand_dim(f);
        for (i = 0; i < ninputs && !st; i++) {
            st = aniso_pointset_read(inputs[i], &ro, &sets[i]);
            if (st)
                ninputs = i;
            else {
                size_t used = strlen(inputs_text);
                snprintf(inputs_text + used, sizeof inputs_text - used, "%s%s", i ? "," : "",
                         inputs[i]);
            }
        }
        if (!st)
            st = aniso_variance_sweep_pointsets((const aniso_pointset *const *) sets, ninputs,
                                                f, &o, &res);
        for (i = 0; i < ninputs; i++)
            aniso_pointset_free(sets[i]);
    }
    if (!st)
        st = write_csv(prefix, res, f, sampler ? NULL : inputs_text);
    /* The measurement must agree with the identity from the same sets:
     * otherwise aniso is wrong, not the sampler (exit 4). */
    if (!st)
        st = aniso_variance_identity_check(res, 0.0);
    if (st) {
        code = aniso_cli_error(cmd, st);
    } else if (json) {
        json_t *j = result_json(res, f, sampler ? NULL : inputs_text);
        char *text = json_dumps(j, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
        if (text) {
            printf("%s\n", text);
            free(text);
        } else
            code = aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "cannot format JSON"));
        json_decref(j);
    } else {
        printf("%s on %s: slope %.4f [%.4f, %.4f] (%g interval, %zu N from %zu to %zu)\n",
               res->sampler, aniso_integrand_name(f), res->fit.slope, res->fit.slope_lo,
               res->fit.slope_hi, res->confidence, res->count, res->points[0].n,
               res->points[res->count - 1].n);
        printf("predicted: %s\n", res->prediction_note);
        if (res->identity_points || res->fit.lack_of_fit)
            aniso_variance_identity_print(res, "  ", stdout);
        printf("wrote %s.csv\n", prefix);
    }
    aniso_variance_result_free(res);
    aniso_sampler_free(s);
    aniso_integrand_free(f);
    return code;
}
