/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_profile.c: `aniso profile`: directional profiles of the expected
 * periodogram and the fitted b_k, gamma_k, rho_k, N_k per direction, with
 * c_k across an N sweep and the directions that stand out. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "../core/error.h"
#include "../spectrum/fit.h"
#include "../core/outfile.h"
#include "../core/pointset.h"
#include "../spectrum/profile.h"
#include "../core/rng.h"
#include "../samplers/sampler.h"
#include "../spectrum/spectrum.h"
#include "../spectrum/sweep.h"
#include "cli.h"
#include "commands.h"

int aniso_cmd_profile(int argc, char **argv);

#define MAX_DIRS 3600

static void
fmt_ci(char *buf, size_t len, double x, const double ci[2])
{
    if (!isfinite(x))
        snprintf(buf, len, "%s", "-");
    else if (isfinite(ci[0]) && isfinite(ci[1]))
        snprintf(buf, len, "%.4g [%.4g, %.4g]", x, ci[0], ci[1]);
    else
        snprintf(buf, len, "%.4g", x);
}

/* Everything one run needs besides the shared options. */
typedef struct {
    double angles[MAX_DIRS];
    size_t ndir, scan, dims[2], ndims, boot;
    const char *path_name;
    aniso_profile_options po;
    aniso_fit_options fo;
    /* the sweep */
    aniso_sampler *smp;              /* NULL with --input */
    aniso_pointset **sets;           /* --input: one set per N */
    size_t nsweep, sweep[ANISO_CLI_MAX_NLIST], R, d;
    int deterministic;
    /* results: direction i at the k-th N */
    aniso_profile_sweep *sw;
    aniso_growth *growth;
    int *flags;
    char *f_prof, *f_fit;
} job;

static void
job_clear(job *j)
{
    aniso_profile_sweep_free(j->sw);
    free(j->growth);
    free(j->flags);
    free(j->f_prof);
    free(j->f_fit);
    aniso_cli_free_sets(j->sets, j->sets ? j->nsweep : 0);
    aniso_sampler_free(j->smp);
}

static int
cmp_size(const void *a, const void *b)
{
    size_t x = *(const size_t *) a, y = *(const size_t *) b;
    return x < y ? -1 : x > y;
}

/* The N of the sweep: --n-range's valid values, --n's list, -n, or 4096;
 * with --input, one level per N among the files. */
static int
plan_sweep(const char *cmd, const aniso_cli_common *c, job *j)
{
    size_t k;
    int st;
    if (!c->sampler) {
        if ((st = aniso_cli_read_inputs(cmd, c, &j->sets, &j->nsweep)))
            return st;
        j->R = aniso_pointset_realizations(j->sets[0]);
        j->d = aniso_pointset_dim(j->sets[0]);
        return 0;
    }
    if ((st = aniso_cli_sampler(cmd, c, &j->smp)))
        return st;
    j->deterministic = aniso_sampler_is_deterministic(j->smp);
    j->R = aniso_cli_realizations(c, j->smp);
    j->d = aniso_sampler_dim(j->smp);
    if (c->have_range) {
        j->nsweep = aniso_sampler_n_sweep(j->smp, c->n_range[0], c->n_range[1], c->ratio,
                                          j->sweep, ANISO_CLI_MAX_NLIST);
        if (j->nsweep < 2)
            return aniso_cli_usage_error(cmd, "--n-range %zu:%zu holds %zu valid N for %s "
                                         "(need 2 or more)", c->n_range[0], c->n_range[1],
                                         j->nsweep, c->sampler);
        return 0;
    }
    j->nsweep = c->n_count ? c->n_count : 1;
    for (k = 0; k < j->nsweep; k++)
        if ((st = aniso_cli_resolve_n(cmd, c, j->smp, c->n_count ? c->n_list[k] : 0, 4096,
                                      &j->sweep[k])))
            return st;
    qsort(j->sweep, j->nsweep, sizeof j->sweep[0], cmp_size);
    for (k = 1; k < j->nsweep; k++)
        if (j->sweep[k] == j->sweep[k - 1])
            return aniso_cli_usage_error(cmd, "--n gives N = %zu twice", j->sweep[k]);
    return 0;
}

/* The profile (p) and fit (f) of direction i at the k-th N; its N. */
#define PROF(j, i, k) aniso_profile_sweep_profile((j)->sw, (i), (k))
#define FIT(j, i, k) aniso_profile_sweep_fit((j)->sw, (i), (k))
#define LEVEL_N(j, k) aniso_profile_sweep_n((j)->sw, (k))

/* The library sweep over the planned N and directions. */
static int
measure(const char *cmd, const aniso_cli_common *c, job *j)
{
    aniso_profile_sweep_options so;
    size_t i, k, R[ANISO_CLI_MAX_NLIST];
    int st;
    aniso_profile_sweep_options_default(&so);
    so.profile = j->po;
    so.fit = j->fo;
    so.seed = c->seed;
    if ((st = aniso_profile_sweep_alloc(&so, j->d, &j->sw)))
        return aniso_cli_error(cmd, st);
    for (i = 0; i < j->ndir; i++)
        if ((st = aniso_profile_sweep_add_angle(j->sw, j->angles[i], NULL)))
            return aniso_cli_error(cmd, st);
    if (j->smp) {
        for (k = 0; k < j->nsweep; k++) {
            if (j->sweep[k] > ANISO_POINTSET_MAX_VALUES / j->d / j->R)
                return aniso_cli_usage_error(cmd, "N x d x R = %zu x %zu x %zu is above the "
                                             "limit of %zu coordinates; lower -n or -r",
                                             j->sweep[k], j->d, j->R,
                                             ANISO_POINTSET_MAX_VALUES);
            R[k] = j->R;
        }
        st = aniso_profile_sweep_run(j->sw, j->smp, j->sweep, R, j->nsweep);
    } else {
        st = aniso_profile_sweep_run_sets(j->sw, (const aniso_pointset *const *) j->sets,
                                          j->nsweep);
    }
    if (st || (st = aniso_profile_sweep_check(j->sw)))
        return aniso_cli_error(cmd, st);
    return 0;
}

/* Profiles and fits at every N of the sweep, then c_k per direction and
 * the directions that stand out at the largest N.  An exit status. */
static int
run_sweep(const char *cmd, const aniso_cli_common *c, job *j)
{
    aniso_profile_fit *top;
    size_t i;
    int st;
    j->growth = calloc(j->ndir, sizeof *j->growth);
    j->flags = calloc(j->ndir, sizeof *j->flags);
    top = calloc(j->ndir, sizeof *top);
    if (!j->growth || !j->flags || !top) {
        free(top);
        return aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "out of memory"));
    }
    if ((st = measure(cmd, c, j))) {
        free(top);
        return st;
    }
    for (i = 0; i < j->ndir; i++) {
        if (j->nsweep > 1
            && aniso_profile_sweep_growth(j->sw, i, 0.95, ANISO_GROWTH_KNEE, &j->growth[i])) {
            aniso_error_clear(); /* undefined (flat direction): c_k stays NAN */
            j->growth[i].c_k = j->growth[i].c_k_ci[0] = j->growth[i].c_k_ci[1] = NAN;
        }
        top[i] = *FIT(j, i, j->nsweep - 1);
    }
    st = aniso_fit_outliers(top, j->ndir, j->flags);
    free(top);
    if (st)
        return aniso_cli_error(cmd, st);
    return 0;
}

static void
write_header(FILE *fp, const aniso_cli_common *c, const job *j, int fits)
{
    const aniso_profile *p0 = PROF(j, 0, 0);
    /* The user's strings escaped: a newline in a name must not start a row
     * (the command line is escaped when it is recorded). */
    char *source = aniso_cli_source_escaped(c);
    fprintf(fp, "# aniso %s: %s\n", PACKAGE_VERSION,
            fits ? "monomial fits per direction (doc/theory.md section 4)"
                 : "directional profiles of the expected periodogram");
    fprintf(fp, "# command: %s\n", aniso_cli_command_line());
    fprintf(fp, "# %s: %s\n", c->sampler ? "sampler" : "input", source ? source : "?");
    free(source);
    fprintf(fp, "# d: %zu\n# realizations: %zu\n# seed: %llu\n# rng: %s\n", j->d, j->R,
            (unsigned long long) c->seed, aniso_rng_name());
    fprintf(fp, "# normalisation: %s\n", ANISO_SPECTRUM_NORMALISATION);
    fprintf(fp, "# path: %s (error bound %.3g N)\n", aniso_spectrum_path_name(p0->path),
            p0->error_bound);
    fprintf(fp, "# blas: %s\n# fft: %s\n", aniso_spectrum_blas_name(), aniso_spectrum_fft_name());
    fprintf(fp, "# alpha: sqrt(3)/pi (N_k = rho_k / alpha)\n");
    fprintf(fp, "# intervals: 95%%, %s%s\n", aniso_fit_ci_name(FIT(j, 0, 0)->intervals),
            j->deterministic ? " (deterministic sampler: one realisation per N; c_k's "
                               "interval from the residuals over the N sweep)" : "");
}

static void
write_profiles(FILE *fp, const job *j)
{
    size_t i, k, b;
    fprintf(fp, "n,angle,lattice,rho,power,count\n");
    for (k = 0; k < j->nsweep; k++)
        for (i = 0; i < j->ndir; i++) {
            const aniso_profile *p = PROF(j, i, k);
            for (b = 0; b < p->nbins; b++)
                fprintf(fp, "%zu,%.10g,%d,%.10g,%.17g,%.0f\n", LEVEL_N(j, k), j->angles[i],
                        p->lattice, p->rho[b], p->mean[b], p->count[b]);
        }
}

static void
write_fit_row(FILE *fp, const job *j, size_t k, size_t i)
{
    const aniso_profile_fit *f = FIT(j, i, k);
    const aniso_profile *p = PROF(j, i, k);
    int last = k == j->nsweep - 1;
    char bb[64], rb[64], nb[64], cb[64], kind[32];
    fmt_ci(bb, sizeof bb, f->b_k, f->b_k_ci);
    fmt_ci(rb, sizeof rb, f->rho_k, f->rho_k_ci);
    fmt_ci(nb, sizeof nb, f->N_k, f->N_k_ci);
    fmt_ci(cb, sizeof cb, j->growth[i].c_k, j->growth[i].c_k_ci);
    if (p->lattice)
        snprintf(kind, sizeof kind, "(%ld,%ld)", p->dir[j->dims[0]], p->dir[j->dims[1]]);
    else
        snprintf(kind, sizeof kind, "cone%g", p->half_angle);
    fprintf(fp, "%8.3f %-9s %-26s %-10.4g %-28s %-28s", j->angles[i], kind, bb, f->gamma_k, rb,
            nb);
    if (j->nsweep > 1 && last)
        fprintf(fp, " %-26s", cb);
    fprintf(fp, " %s%s%s%s\n", f->flat ? "flat " : "",
            (last && (j->flags[i] & ANISO_FIT_STANDS_N)) ? "N_k-stands-out " : "",
            (last && (j->flags[i] & ANISO_FIT_STANDS_B)) ? "b_k-stands-out " : "",
            f->converged ? "" : "not-converged");
}

static void
write_fits(FILE *fp, const job *j)
{
    size_t i, k;
    for (k = 0; k < j->nsweep; k++) {
        fprintf(fp, "\nN = %zu\n", LEVEL_N(j, k));
        fprintf(fp, "%8s %-9s %-26s %-10s %-28s %-28s%s %s\n", "angle", "kind", "b_k [95%]",
                "gamma_k", "rho_k [95%]", "N_k [95%]",
                (j->nsweep > 1 && k == j->nsweep - 1) ? " c_k [95%]                 " : "",
                "flags");
        for (i = 0; i < j->ndir; i++)
            write_fit_row(fp, j, k, i);
    }
}

/* PREFIX-profiles.csv and PREFIX-fits.txt; an exit status. */
static int
write_files(const char *cmd, const aniso_cli_common *c, job *j)
{
    int pass, st;
    j->f_prof = malloc(strlen(c->output) + 20);
    j->f_fit = malloc(strlen(c->output) + 20);
    if (!j->f_prof || !j->f_fit)
        return aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "out of memory"));
    sprintf(j->f_prof, "%s-profiles.csv", c->output);
    sprintf(j->f_fit, "%s-fits.txt", c->output);
    for (pass = 0; pass < 2; pass++) {
        aniso_outfile *of;
        FILE *fp;
        if ((st = aniso_outfile_open(pass ? j->f_fit : j->f_prof, &of)))
            return aniso_cli_error(cmd, st);
        fp = aniso_outfile_stream(of);
        write_header(fp, c, j, pass);
        if (pass)
            write_fits(fp, j);
        else
            write_profiles(fp, j);
        if ((st = aniso_outfile_commit(of)))
            return aniso_cli_error(cmd, st);
    }
    return 0;
}

static json_t *
sweep_json(const job *j, size_t i)
{
    json_t *sw = json_array();
    size_t k;
    for (k = 0; k < j->nsweep; k++) {
        const aniso_profile_fit *g = FIT(j, i, k);
        json_t *s = json_object();
        json_object_set_new(s, "n", json_integer((json_int_t) LEVEL_N(j, k)));
        json_object_set_new(s, "b_k", aniso_cli_json_number(g->b_k));
        json_object_set_new(s, "rho_k", aniso_cli_json_number(g->rho_k));
        json_object_set_new(s, "rho_k_ci", aniso_cli_json_pair(g->rho_k_ci));
        json_object_set_new(s, "N_k", aniso_cli_json_number(g->N_k));
        json_array_append_new(sw, s);
    }
    return sw;
}

static json_t *
direction_json(const job *j, size_t i)
{
    const aniso_profile_fit *f = FIT(j, i, j->nsweep - 1);
    const aniso_profile *p = PROF(j, i, j->nsweep - 1);
    json_t *e = json_object();
    size_t k;
    json_object_set_new(e, "angle", json_real(j->angles[i]));
    json_object_set_new(e, "b_k", aniso_cli_json_number(f->b_k));
    json_object_set_new(e, "b_k_ci", aniso_cli_json_pair(f->b_k_ci));
    json_object_set_new(e, "gamma_k", aniso_cli_json_number(f->gamma_k));
    json_object_set_new(e, "gamma_k_ci", aniso_cli_json_pair(f->gamma_k_ci));
    json_object_set_new(e, "rho_k", aniso_cli_json_number(f->rho_k));
    json_object_set_new(e, "rho_k_ci", aniso_cli_json_pair(f->rho_k_ci));
    json_object_set_new(e, "N_k", aniso_cli_json_number(f->N_k));
    json_object_set_new(e, "N_k_ci", aniso_cli_json_pair(f->N_k_ci));
    if (j->nsweep > 1) {
        json_object_set_new(e, "c_k", aniso_cli_json_number(j->growth[i].c_k));
        json_object_set_new(e, "c_k_ci", aniso_cli_json_pair(j->growth[i].c_k_ci));
        json_object_set_new(e, "c_k_intervals",
                            json_string(aniso_fit_ci_name(j->growth[i].intervals)));
        json_object_set_new(e, "sweep", sweep_json(j, i));
    }
    json_object_set_new(e, "kind", json_string(p->lattice ? "lattice" : "cone"));
    if (p->lattice) {
        json_t *dv = json_array();
        for (k = 0; k < p->d; k++)
            json_array_append_new(dv, json_integer(p->dir[k]));
        json_object_set_new(e, "direction", dv);
    } else {
        json_object_set_new(e, "half_angle", json_real(p->half_angle));
    }
    json_object_set_new(e, "flat", json_boolean(f->flat));
    json_object_set_new(e, "converged", json_boolean(f->converged));
    json_object_set_new(e, "hairline", json_boolean(j->flags[i] != 0));
    json_object_set_new(e, "stands_out_N_k", json_boolean(j->flags[i] & ANISO_FIT_STANDS_N));
    json_object_set_new(e, "stands_out_b_k", json_boolean(j->flags[i] & ANISO_FIT_STANDS_B));
    return e;
}

static void
print_json(const aniso_cli_common *c, const job *j)
{
    const size_t top = j->nsweep - 1;
    json_t *o = json_object(), *prov = json_object(), *arr = json_array();
    size_t i;
    json_object_set_new(prov, "aniso_version", json_string(PACKAGE_VERSION));
    json_object_set_new(prov, "command", json_string(aniso_cli_command_line()));
    json_object_set_new(prov, "path", json_string(aniso_spectrum_path_name(PROF(j, 0, top)->path)));
    json_object_set_new(prov, "blas", json_string(aniso_spectrum_blas_name()));
    json_object_set_new(prov, "fft", json_string(aniso_spectrum_fft_name()));
    json_object_set_new(prov, "seed", json_integer((json_int_t) c->seed));
    json_object_set_new(prov, "rng", json_string(aniso_rng_name()));
    json_object_set_new(prov, "normalisation", json_string(ANISO_SPECTRUM_NORMALISATION));
    json_object_set_new(prov, "alpha", json_real(ANISO_FIT_ALPHA));
    json_object_set_new(o, "provenance", prov);
    json_object_set_new(o, c->sampler ? "sampler" : "input",
                        json_string(c->sampler ? c->sampler : aniso_cli_inputs_text(c)));
    json_object_set_new(o, "n", json_integer((json_int_t) LEVEL_N(j, top)));
    json_object_set_new(o, "d", json_integer((json_int_t) j->d));
    json_object_set_new(o, "realizations", json_integer((json_int_t) j->R));
    json_object_set_new(o, "deterministic", json_boolean(j->deterministic));
    json_object_set_new(o, "intervals", json_string(aniso_fit_ci_name(FIT(j, 0, top)->intervals)));
    json_object_set_new(o, "files", json_pack("{s:s,s:s}", "profiles", j->f_prof, "fits",
                                              j->f_fit));
    for (i = 0; i < j->ndir; i++)
        json_array_append_new(arr, direction_json(j, i));
    json_object_set_new(o, "directions", arr);
    json_dumpf(o, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    fputc('\n', stdout);
    json_decref(o);
}

static void
print_text(const job *j)
{
    write_fits(stdout, j);
    printf("\nwrote %s, %s\n", aniso_cli_shown(j->f_prof), aniso_cli_shown(j->f_fit));
}

int
aniso_cmd_profile(int argc, char **argv)
{
    static job j;
    const aniso_cli_opt opts[] = {
        { "directions", 0, ANISO_CLI_DOUBLES, j.angles, -3600, 3600, 0, "LIST",
          "angles in degrees (default 0,45,90)", .cap = MAX_DIRS, .count = &j.ndir },
        { "scan", 0, ANISO_CLI_SIZE, &j.scan, 1, MAX_DIRS, 0, "S",
          "S equally spaced angles over [0,180) instead", .seen = NULL },
        { "dims", 0, ANISO_CLI_SIZES, j.dims, 0, ANISO_MAX_DIM - 1, 0, "I,J",
          "plane of the angles (default 0,1)", .cap = 2, .count = &j.ndims },
        { "jmax", 0, ANISO_CLI_SIZE, &j.po.jmax, 1, 1 << 25, 0, "J",
          "line profiles: highest multiple of the direction,\n1..33554432 (default 3N/|a|)",
          .seen = NULL },
        { "freq", 0, ANISO_CLI_SIZE, &j.po.freq, 1, ANISO_CLI_MAX_FREQ, 0, "K",
          "cone profiles: window, 1..4096 (default max(32,\n2 ceil(sqrt N)), at most 512)",
          .seen = NULL },
        { "cone", 0, ANISO_CLI_DOUBLE, &j.po.half_angle, 0, 90, ANISO_CLI_OPEN_MIN, "DEG",
          "cone half-angle, (0, 90] (default 3)", .seen = NULL },
        { "bootstrap", 0, ANISO_CLI_SIZE, &j.boot, 0, 100000, 0, "B",
          "bootstrap replicates, 0..100000 (default 200)", .seen = NULL },
        { "path", 0, ANISO_CLI_STRING, &j.path_name, 0, 0, 0, "P",
          "auto (default), exact or nufft", .seen = NULL },
        { .name = NULL }
    };
    const aniso_cli_spec spec = {
        "profile", "profile (--sampler NAME [-n N | --n LIST | --n-range LO:HI] |\n"
        "                     --input FILE...) [options]",
        "Directional profiles P_S(rho n) of the expected periodogram and, per\n"
        "direction, the monomial fit of doc/theory.md section 4: gamma_k, b_k, the knee\n"
        "rho_k = (gamma_k/A_k)^(1/b_k) and N_k = rho_k / alpha (alpha = sqrt(3)/pi),\n"
        "with bootstrap intervals over realisations; over an N sweep (--n-range,\n"
        "--n LIST, or --input files of several N) also c_k in rho_k ~ N^c_k.\n"
        "Lattice directions (0, 45, 90 degrees, ...) use exact 1-D spectra of\n"
        "projections; other angles the mean over a cone.\n"
        "Writes PREFIX-profiles.csv and PREFIX-fits.txt.",
        ANISO_CLI_SOURCE | ANISO_CLI_SWEEP | ANISO_CLI_REALIZATIONS | ANISO_CLI_SEED
            | ANISO_CLI_ROUND | ANISO_CLI_OUTPUT | ANISO_CLI_JSON | ANISO_CLI_QUIET
            | ANISO_CLI_INPUT_TAKES_SEED,
        opts, NULL
    };
    const char *cmd = spec.name;
    aniso_cli_common c;
    int st;

    memset(&j, 0, sizeof j);
    j.dims[1] = 1;
    j.boot = 200;
    j.path_name = "auto";
    j.po = aniso_profile_options_default();
    j.fo = aniso_fit_options_default();
    aniso_cli_common_init(&c);
    c.R = 32;
    c.output = "profile";
    c.help_n = "one N (default 4096, rounded to a valid N)";
    c.help_r = "realisations (default 32; 1 for deterministic\nsamplers; also --realisations)";
    c.help_output = "output prefix (default 'profile')";
    if ((st = aniso_cli_parse(&spec, &c, argc, argv)) != ANISO_CLI_RUN)
        return st;
    if (j.ndir && j.scan)
        return aniso_cli_usage_error(cmd, "give --directions or --scan, not both");
    if (j.ndims && j.ndims != 2)
        return aniso_cli_usage_error(cmd, "--dims needs two coordinates I,J");
    if (aniso_spectrum_path_parse(j.path_name, &j.po.path))
        return aniso_cli_usage_error(cmd, "--path must be auto, exact or nufft, not '%s'",
                                     j.path_name);
    if (j.scan)
        aniso_profile_scan_angles(j.scan, j.angles), j.ndir = j.scan;
    if (!j.ndir) {
        j.angles[0] = 0.0;
        j.angles[1] = 45.0;
        j.angles[2] = 90.0;
        j.ndir = 3;
    }
    j.po.dims[0] = j.dims[0];
    j.po.dims[1] = j.dims[1];
    j.fo.bootstrap = j.boot;
    j.fo.no_bootstrap = j.boot == 0;
    j.fo.seed = c.seed;

    if (!(st = plan_sweep(cmd, &c, &j))) {
        j.fo.deterministic = j.deterministic;
        if (!(st = run_sweep(cmd, &c, &j)) && !(st = write_files(cmd, &c, &j))) {
            if (c.json)
                print_json(&c, &j);
            else
                print_text(&j);
        }
    }
    job_clear(&j);
    return st;
}
