/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_spectrum.c: `aniso spectrum`: the expected periodogram of a
 * sampler or a point file on a frequency window, its radial mean, variance
 * and anisotropy, and a PNG picture. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <jansson.h>

#include "../core/error.h"
#include "../spectrum/image.h"
#include "../core/outfile.h"
#include "../core/pointset.h"
#include "../spectrum/profile.h"
#include "../core/rng.h"
#include "../samplers/sampler.h"
#include "../spectrum/spectrum.h"
#include "cli.h"
#include "commands.h"

int aniso_cmd_spectrum(int argc, char **argv);

static double
cpu_seconds(void)
{
    return (double) clock() / CLOCKS_PER_SEC;
}

typedef struct {
    const char *sampler, *input;
    size_t n, d, R, K, dims[2];
    uint64_t seed;
    const aniso_spectrum *s;
} provenance;

static void
write_header(FILE *fp, const provenance *pv, const char *what)
{
    const aniso_spectrum *s = pv->s;
    /* The user's strings escaped: a newline in a name must not start a row
     * (the command line is escaped when it is recorded). */
    char *source = aniso_pointset_escape(pv->sampler ? pv->sampler : pv->input);
    fprintf(fp, "# aniso %s: %s\n", PACKAGE_VERSION, what);
    fprintf(fp, "# command: %s\n", aniso_cli_command_line());
    fprintf(fp, "# %s: %s\n", pv->sampler ? "sampler" : "input", source ? source : "?");
    free(source);
    fprintf(fp, "# n: %zu\n# d: %zu\n# realizations: %zu\n# seed: %llu\n# rng: %s\n", pv->n,
            pv->d, pv->R, (unsigned long long) pv->seed, aniso_rng_name());
    fprintf(fp, "# dims: %zu,%zu\n# freq: %zu\n", pv->dims[0], pv->dims[1], pv->K);
    fprintf(fp, "# normalisation: %s\n", ANISO_SPECTRUM_NORMALISATION);
    fprintf(fp, "# path: %s", aniso_spectrum_path_name(aniso_spectrum_path_used(s)));
    if (aniso_spectrum_path_used(s) == ANISO_SPECTRUM_NUFFT)
        fprintf(fp, " (grid %zu, kernel width %u)", aniso_spectrum_nufft_grid(s),
                aniso_spectrum_nufft_width(s));
    fprintf(fp, "\n# error_bound: %.3g (|P - P_exact| / N)\n", aniso_spectrum_error_bound(s));
    fprintf(fp, "# blas: %s\n# fft: %s\n", aniso_spectrum_blas_name(), aniso_spectrum_fft_name());
}

static void
write_csv(aniso_outfile *of, const provenance *pv)
{
    FILE *fp;
    long K = (long) pv->K, u, v;
    fp = aniso_outfile_stream(of);
    write_header(fp, pv, "expected periodogram on the window");
    fprintf(fp, "u,v,power\n");
    for (u = -K; u <= K; u++)
        for (v = -K; v <= K; v++)
            fprintf(fp, "%ld,%ld,%.17g\n", u, v, aniso_spectrum_at(pv->s, u, v));
}

static void
write_radial(aniso_outfile *of, const provenance *pv, const aniso_radial *r)
{
    FILE *fp;
    size_t i;
    fp = aniso_outfile_stream(of);
    write_header(fp, pv, "radial mean, variance and anisotropy (PSA's definitions)");
    fprintf(fp, "# shells: |nu| in [i w, (i+1) w), w = %g, DC excluded; variance with n-1;\n"
                "# anisotropy_db = 10 log10(variance / mean^2)\n", r->width);
    fprintf(fp, "rho,mean,variance,anisotropy_db,count\n");
    for (i = 0; i < r->nshells; i++)
        fprintf(fp, "%.10g,%.17g,%.17g,%.10g,%zu\n", r->rho[i], r->mean[i], r->variance[i],
                r->anisotropy_db[i], r->count[i]);
}

/* The spectrum and its radial profile are one result: commit them together
 * so that a failure (a full disk) leaves neither. */
static int
write_pair(const char *f_csv, const char *f_rad, const provenance *pv, const aniso_radial *r)
{
    aniso_outfile *of[2];
    int st = aniso_outfile_open(f_csv, &of[0]);
    if (st)
        return st;
    if ((st = aniso_outfile_open(f_rad, &of[1]))) {
        aniso_outfile_abort(of[0]);
        return st;
    }
    write_csv(of[0], pv);
    write_radial(of[1], pv, r);
    return aniso_outfile_commit_all(of, 2);
}

/* The CSV alone, into a device, FIFO or standard output. */
static int
write_csv_only(const char *f_csv, const provenance *pv)
{
    aniso_outfile *of;
    int st = aniso_outfile_open(f_csv, &of);
    if (st)
        return st;
    write_csv(of, pv);
    return aniso_outfile_commit(of);
}

/* An upper bound on the bytes of PREFIX.csv for window K: (2K+1)^2 rows of
 * "u,v,power" (each index at most digits(K) + a sign, %.17g at most 24
 * characters), plus the header; the PNG and the radial file are smaller. */
static double
csv_bytes_bound(size_t K)
{
    double W = 2.0 * (double) K + 1.0, digits = 1.0;
    size_t k;
    for (k = K; k >= 10; k /= 10)
        digits += 1.0;
    return W * W * (2.0 * (digits + 1.0) + 2.0 + 24.0 + 1.0) + 4096.0;
}

/* The summary object of --json. */
static json_t *
summary_json(const provenance *pv, const aniso_radial *rad, double shell, double cpu,
             const char *f_csv, const char *f_rad, const char *f_png)
{
    const aniso_spectrum *s = pv->s;
    json_t *o = json_object(), *prov = json_object(), *files = json_object();
    json_t *radial = json_array(), *dj = json_array();
    size_t i;
    double sum = 0.0;
    long K = (long) pv->K, u, v;
    for (u = -K; u <= K; u++)
        for (v = -K; v <= K; v++)
            if (u || v)
                sum += aniso_spectrum_at(s, u, v);
    json_object_set_new(prov, "aniso_version", json_string(PACKAGE_VERSION));
    json_object_set_new(prov, "command", json_string(aniso_cli_command_line()));
    json_object_set_new(prov, "path", json_string(aniso_spectrum_path_name(
                                          aniso_spectrum_path_used(s))));
    json_object_set_new(prov, "blas", json_string(aniso_spectrum_blas_name()));
    json_object_set_new(prov, "fft", json_string(aniso_spectrum_fft_name()));
    json_object_set_new(prov, "seed", json_integer((json_int_t) pv->seed));
    json_object_set_new(prov, "rng", json_string(aniso_rng_name()));
    json_object_set_new(o, "provenance", prov);
    if (pv->sampler)
        json_object_set_new(o, "sampler", json_string(pv->sampler));
    else
        json_object_set_new(o, "input", json_string(pv->input));
    json_object_set_new(o, "n", json_integer((json_int_t) pv->n));
    json_object_set_new(o, "d", json_integer((json_int_t) pv->d));
    json_object_set_new(o, "realizations", json_integer((json_int_t) pv->R));
    json_array_append_new(dj, json_integer((json_int_t) pv->dims[0]));
    json_array_append_new(dj, json_integer((json_int_t) pv->dims[1]));
    json_object_set_new(o, "dims", dj);
    json_object_set_new(o, "freq", json_integer((json_int_t) K));
    json_object_set_new(o, "normalisation", json_string(ANISO_SPECTRUM_NORMALISATION));
    json_object_set_new(o, "path", json_string(aniso_spectrum_path_name(
                                       aniso_spectrum_path_used(s))));
    json_object_set_new(o, "error_bound", aniso_cli_json_number(aniso_spectrum_error_bound(s)));
    if (aniso_spectrum_path_used(s) == ANISO_SPECTRUM_NUFFT) {
        json_object_set_new(o, "nufft_grid",
                            json_integer((json_int_t) aniso_spectrum_nufft_grid(s)));
        json_object_set_new(o, "nufft_width",
                            json_integer((json_int_t) aniso_spectrum_nufft_width(s)));
    }
    json_object_set_new(o, "cpu_seconds", aniso_cli_json_number(cpu));
    json_object_set_new(o, "dc", aniso_cli_json_number(aniso_spectrum_at(s, 0, 0)));
    json_object_set_new(o, "mean_power",
                        aniso_cli_json_number(sum / ((double) (2 * K + 1) * (2 * K + 1) - 1.0)));
    json_object_set_new(files, "spectrum", json_string(f_csv));
    json_object_set_new(files, "radial", json_string(f_rad));
    if (f_png)
        json_object_set_new(files, "image", json_string(f_png));
    json_object_set_new(o, "files", files);
    json_object_set_new(o, "shell_width", aniso_cli_json_number(shell));
    for (i = 0; i < rad->nshells; i++) {
        json_t *e = json_object();
        json_object_set_new(e, "rho", aniso_cli_json_number(rad->rho[i]));
        json_object_set_new(e, "mean", aniso_cli_json_number(rad->mean[i]));
        json_object_set_new(e, "variance", aniso_cli_json_number(rad->variance[i]));
        json_object_set_new(e, "anisotropy_db", aniso_cli_json_number(rad->anisotropy_db[i]));
        json_object_set_new(e, "count", json_integer((json_int_t) rad->count[i]));
        json_array_append_new(radial, e);
    }
    json_object_set_new(o, "radial", radial);
    return o;
}

/* The point sets of the command's source: R realisations of the sampler at
 * its N, or the --input files (one N). */
static int
load_points(const char *cmd, aniso_cli_common *c, aniso_pointset **ps)
{
    if (c->sampler) {
        aniso_sampler *smp;
        size_t n = 0;
        int st = aniso_cli_sampler(cmd, c, &smp);
        if (!st)
            st = aniso_cli_resolve_n(cmd, c, smp, c->n_count ? c->n_list[0] : 0, 0, &n);
        if (!st)
            st = aniso_cli_generate(cmd, c, smp, n, aniso_cli_realizations(c, smp), ps);
        aniso_sampler_free(smp);
        return st;
    } else {
        aniso_pointset **sets;
        size_t nsets;
        int st = aniso_cli_read_inputs(cmd, c, &sets, &nsets);
        if (st)
            return st;
        if (nsets > 1) {
            aniso_cli_free_sets(sets, nsets);
            return aniso_cli_usage_error(cmd, "the --input files hold %zu different N; the "
                                         "spectrum averages realisations of one N", nsets);
        }
        *ps = sets[0];
        free(sets);
        return 0;
    }
}

/* PREFIX.csv, PREFIX-radial.csv and (unless NULL) PREFIX.png. */
static int
write_outputs(const provenance *pv, const aniso_radial *rad, const char *f_csv,
              const char *f_rad, const char *f_png)
{
    int st = f_rad ? write_pair(f_csv, f_rad, pv, rad) : write_csv_only(f_csv, pv);
    if (!st && f_png)
        st = aniso_image_write_spectrum(pv->s, f_png);
    return st;
}

int
aniso_cmd_spectrum(int argc, char **argv)
{
    size_t dims[2] = { 0, 1 }, ndims = 0, K = 0;
    const char *path_name = "auto";
    double tol = 0.0, shell = 1.0;
    int zgemm = 0, no_png = 0, stream = 0;
    const aniso_cli_opt opts[] = {
        { "dims", 0, ANISO_CLI_SIZES, dims, 0, ANISO_MAX_DIM - 1, 0, "I,J",
          "projection coordinates (default 0,1)", .cap = 2, .count = &ndims },
        { "freq", 0, ANISO_CLI_SIZE, &K, 1, ANISO_CLI_MAX_FREQ, 0, "K",
          "window half-width, 1..4096 (default max(32, 2 ceil(sqrt N)),\nat most 512)",
          .seen = NULL },
        { "path", 0, ANISO_CLI_STRING, &path_name, 0, 0, 0, "P",
          "auto (default), exact (phase tables + BLAS) or nufft", .seen = NULL },
        { "tol", 0, ANISO_CLI_DOUBLE, &tol, 0, 1, ANISO_CLI_OPEN_MAX, "T",
          "nufft error bound on |P - P_exact| / N (default 1e-12)", .seen = NULL },
        { "zgemm", 0, ANISO_CLI_FLAG, &zgemm, 0, 0, 0, NULL,
          "exact path: complex zgemm instead of the real dgemm form", .seen = NULL },
        { "shell", 0, ANISO_CLI_DOUBLE, &shell, 0, ANISO_CLI_MAX_FREQ, ANISO_CLI_OPEN_MIN, "W",
          "radial shell width (default 1)", .seen = NULL },
        { "no-png", 0, ANISO_CLI_FLAG, &no_png, 0, 0, 0, NULL, "skip the picture",
          .seen = NULL },
        { .name = NULL }
    };
    const aniso_cli_spec spec = {
        "spectrum", "spectrum (--sampler NAME -n N | --input FILE...) [options]",
        "Expected power spectrum (mean periodogram over realisations) on the integer\n"
        "window [-K,K]^2 of a 2-D projection, in the normalisation\n"
        "P(nu) = |sum_k exp(-2 pi i nu.x_k)|^2 / N (random = 1, P(0) = N).\n"
        "Writes PREFIX.csv (u,v,power: every lattice point of the window),\n"
        "PREFIX-radial.csv (rho,mean,variance,anisotropy_db,count) and PREFIX.png\n"
        "(log10 P with u and v axes and a colour bar).",
        ANISO_CLI_SOURCE | ANISO_CLI_N | ANISO_CLI_REALIZATIONS | ANISO_CLI_SEED
            | ANISO_CLI_ROUND | ANISO_CLI_OUTPUT | ANISO_CLI_JSON | ANISO_CLI_QUIET,
        opts, NULL
    };
    const char *cmd = spec.name;
    aniso_cli_common c;
    provenance pv;
    double t0, t1;
    int st;
    aniso_spectrum_options so;
    aniso_pointset *ps = NULL;
    aniso_spectrum *s = NULL;
    aniso_radial *rad = NULL;
    char *f_csv = NULL, *f_rad = NULL, *f_png = NULL;

    aniso_cli_common_init(&c);
    c.R = 16;
    c.output = "spectrum";
    c.help_r = "realisations to average (default 16; 1 for\ndeterministic samplers; also "
               "--realisations)";
    c.help_output = "output prefix (default 'spectrum')";
    if ((st = aniso_cli_parse(&spec, &c, argc, argv)) != ANISO_CLI_RUN)
        return st;
    if (ndims && ndims != 2)
        return aniso_cli_usage_error(cmd, "--dims needs two coordinates I,J");
    so = aniso_spectrum_options_default(1);
    if (aniso_spectrum_path_parse(path_name, &so.path))
        return aniso_cli_usage_error(cmd, "--path must be auto, exact or nufft, not '%s'",
                                     path_name);
    if ((st = load_points(cmd, &c, &ps)))
        return st;

    memset(&pv, 0, sizeof pv);
    pv.sampler = c.sampler;
    pv.input = c.ninputs ? aniso_cli_inputs_text(&c) : NULL;
    pv.seed = c.seed;
    pv.n = aniso_pointset_n(ps);
    pv.d = aniso_pointset_dim(ps);
    pv.R = aniso_pointset_realizations(ps);
    pv.K = so.freq = K ? K : aniso_cli_default_freq(pv.n);
    pv.dims[0] = so.dims[0] = dims[0];
    pv.dims[1] = so.dims[1] = dims[1];
    so.tol = tol;
    so.complex_product = zgemm;
    /* -o naming a device, a FIFO or standard output: the CSV goes there and
     * no companion file is made beside it (issue 23: -o /dev/null made
     * /dev/null.csv, /dev/null-radial.csv and /dev/null.png) */
    stream = aniso_outfile_is_stream(c.output);
    if (stream && c.json && aniso_outfile_names_stdout(c.output)) {
        aniso_pointset_free(ps);
        return aniso_cli_usage_error(cmd, "-o %s and --json would both write to standard "
                                     "output", c.output);
    }
    if ((st = aniso_output_check(csv_bytes_bound(pv.K), "the spectrum CSV"))) {
        aniso_pointset_free(ps);
        return aniso_cli_error(cmd, st);
    }

    t0 = cpu_seconds();
    st = aniso_spectrum_compute(ps, &so, &s);
    t1 = cpu_seconds();
    aniso_pointset_free(ps);
    if (st)
        return aniso_cli_error(cmd, st);
    pv.s = s;
    if ((st = aniso_profile_radial_compute(s, shell, &rad)))
        goto done;
    f_csv = malloc(strlen(c.output) + 16);
    f_rad = malloc(strlen(c.output) + 16);
    f_png = malloc(strlen(c.output) + 16);
    if (!f_csv || !f_rad || !f_png) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto done;
    }
    sprintf(f_csv, "%s.csv", c.output);
    sprintf(f_rad, "%s-radial.csv", c.output);
    sprintf(f_png, "%s.png", c.output);
    if (stream) {
        strcpy(f_csv, c.output);
        free(f_rad);
        f_rad = NULL;
        no_png = 1;
        aniso_cli_note(&c, cmd, "%s is not a regular file: the spectrum CSV is written to it, "
                       "the radial CSV and the PNG are not written (give -o a prefix in a "
                       "folder for them)", strcmp(c.output, "-") ? c.output : "standard output");
    }
    if (no_png) {
        free(f_png);
        f_png = NULL;
    }
    if ((st = write_outputs(&pv, rad, f_csv, f_rad, f_png)))
        goto done;
    if (c.json) {
        json_t *o = summary_json(&pv, rad, shell, t1 - t0, f_csv, f_rad, f_png);
        json_dumpf(o, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(12));
        fputc('\n', stdout);
        json_decref(o);
    } else if (!stream || !aniso_outfile_names_stdout(c.output)) {
        printf("spectrum: n = %zu, d = %zu, R = %zu, dims %zu,%zu, K = %zu, path %s, "
               "%.3f s CPU\n", pv.n, pv.d, pv.R, dims[0], dims[1], pv.K,
               aniso_spectrum_path_name(aniso_spectrum_path_used(s)), t1 - t0);
        printf("wrote %s%s%s%s%s\n", aniso_cli_shown(f_csv), f_rad ? ", " : "",
               f_rad ? aniso_cli_shown(f_rad) : "", f_png ? ", " : "",
               f_png ? aniso_cli_shown(f_png) : "");
    }
done:
    free(f_csv);
    free(f_rad);
    free(f_png);
    aniso_profile_radial_free(rad);
    aniso_spectrum_free(s);
    return st ? aniso_cli_error(cmd, st) : ANISO_EXIT_OK;
}
