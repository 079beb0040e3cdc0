/* cli/cmd_spectrum.c: `aniso spectrum`: the expected periodogram of a
 * sampler or a point file on a frequency window, its radial mean, variance
 * and anisotropy, and a PNG picture. */
#include <config.h>

#include <getopt.h>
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

static void
help(void)
{
    printf("Usage: aniso spectrum (--sampler NAME -n N | --input FILE) [options]\n\n"
           "Expected power spectrum (mean periodogram over realisations) on the integer\n"
           "window [-K,K]^2 of a 2-D projection, in the normalisation\n"
           "P(nu) = |sum_k exp(-2 pi i nu.x_k)|^2 / N (random = 1, P(0) = N).\n"
           "Writes PREFIX.csv (u,v,power: every lattice point of the window),\n"
           "PREFIX-radial.csv (rho,mean,variance,anisotropy_db,count) and PREFIX.png.\n\n"
           "  -s, --sampler NAME      built-in sampler (see 'aniso samplers') or 'exec:CMD'\n"
           "  -i, --input FILE        read points instead (aniso, UTK, PSA or CSV format)\n"
           "  -n, --n N               points per realisation\n"
           "  -d, --dim D             sampler dimension (default: the sampler's own)\n"
           "  -r, --realizations R    realisations to average (default 16; 1 for\n"
           "                          deterministic samplers)\n"
           "      --seed S            seed (default 1)\n"
           "      --dims I,J          projection coordinates (default 0,1)\n"
           "      --freq K            window half-width (default max(32, 2 ceil(sqrt N)))\n"
           "      --path P            auto (default), exact (phase tables + BLAS) or nufft\n"
           "      --tol T             nufft error bound on |P - P_exact| / N (default 1e-12)\n"
           "      --zgemm             exact path: complex zgemm instead of the real dgemm form\n"
           "      --shell W           radial shell width (default 1)\n"
           "      --round             use the nearest N the sampler can make\n"
           "      --wrap              with --input: fold coordinates onto [0,1)\n"
           "      --no-png            skip the picture\n"
           "  -o, --output PREFIX     output prefix (default 'spectrum')\n"
           "      --json              print a JSON summary on standard output\n"
           "  -h, --help              this help\n");
}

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
    fprintf(fp, "# aniso %s: %s\n", PACKAGE_VERSION, what);
    fprintf(fp, "# command: %s\n", aniso_cli_command_line());
    if (pv->sampler)
        fprintf(fp, "# sampler: %s\n", pv->sampler);
    else
        fprintf(fp, "# input: %s\n", pv->input);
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

int
aniso_cmd_spectrum(int argc, char **argv)
{
    enum { O_SEED = 256, O_DIMS, O_FREQ, O_PATH, O_TOL, O_ZGEMM, O_SHELL, O_ROUND, O_WRAP,
           O_NOPNG, O_JSON };
    static const struct option opts[] = {
        { "sampler", required_argument, NULL, 's' },
        { "input", required_argument, NULL, 'i' },
        { "n", required_argument, NULL, 'n' },
        { "dim", required_argument, NULL, 'd' },
        { "realizations", required_argument, NULL, 'r' },
        { "seed", required_argument, NULL, O_SEED },
        { "dims", required_argument, NULL, O_DIMS },
        { "freq", required_argument, NULL, O_FREQ },
        { "path", required_argument, NULL, O_PATH },
        { "tol", required_argument, NULL, O_TOL },
        { "zgemm", no_argument, NULL, O_ZGEMM },
        { "shell", required_argument, NULL, O_SHELL },
        { "round", no_argument, NULL, O_ROUND },
        { "wrap", no_argument, NULL, O_WRAP },
        { "no-png", no_argument, NULL, O_NOPNG },
        { "output", required_argument, NULL, 'o' },
        { "json", no_argument, NULL, O_JSON },
        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 }
    };
    const char *cmd = "spectrum", *prefix = "spectrum", *path_name = "auto";
    provenance pv;
    size_t ndims = 0, dims[2] = { 0, 1 }, K = 0, R = 16;
    double tol = 0.0, shell = 1.0, t0, t1;
    int do_round = 0, wrap = 0, png = 1, json = 0, zgemm = 0, have_r = 0, c, st;
    aniso_spectrum_options so;
    aniso_pointset *ps = NULL;
    aniso_spectrum *s = NULL;
    aniso_radial *rad = NULL;
    char *f_csv = NULL, *f_rad = NULL, *f_png = NULL;

    memset(&pv, 0, sizeof pv);
    pv.seed = 1;
    while ((c = getopt_long(argc, argv, "s:i:n:d:r:o:h", opts, NULL)) != -1) {
        st = 0;
        switch (c) {
        case 's': pv.sampler = optarg; break;
        case 'i': pv.input = optarg; break;
        case 'n': st = aniso_cli_parse_size(cmd, "-n", optarg, &pv.n); break;
        case 'd': st = aniso_cli_parse_size(cmd, "-d", optarg, &pv.d); break;
        case 'r': st = aniso_cli_parse_size(cmd, "--realizations", optarg, &R); have_r = 1; break;
        case O_SEED: st = aniso_cli_parse_u64(cmd, "--seed", optarg, &pv.seed); break;
        case O_DIMS: st = aniso_cli_parse_sizes(cmd, "--dims", optarg, dims, 2, &ndims);
            if (!st && ndims != 2)
                st = aniso_cli_usage_error(cmd, "--dims needs two coordinates I,J");
            break;
        case O_FREQ: st = aniso_cli_parse_size(cmd, "--freq", optarg, &K); break;
        case O_PATH: path_name = optarg; break;
        case O_TOL: st = aniso_cli_parse_double(cmd, "--tol", optarg, &tol); break;
        case O_ZGEMM: zgemm = 1; break;
        case O_SHELL: st = aniso_cli_parse_double(cmd, "--shell", optarg, &shell); break;
        case O_ROUND: do_round = 1; break;
        case O_WRAP: wrap = 1; break;
        case O_NOPNG: png = 0; break;
        case 'o': prefix = optarg; break;
        case O_JSON: json = 1; break;
        case 'h': help(); return ANISO_EXIT_OK;
        default: return aniso_cli_usage_error(cmd, "unknown option");
        }
        if (st)
            return st;
    }
    if (optind < argc)
        return aniso_cli_usage_error(cmd, "unexpected argument '%s'", argv[optind]);
    if (!!pv.sampler == !!pv.input)
        return aniso_cli_usage_error(cmd, "give exactly one of --sampler and --input");
    if (pv.sampler && pv.n == 0)
        return aniso_cli_usage_error(cmd, "--sampler needs -n N (at least 1)");
    if (R == 0)
        return aniso_cli_usage_error(cmd, "--realizations must be at least 1");
    if (K > 4096)
        return aniso_cli_usage_error(cmd, "--freq %zu is above 4096", K);
    if (!(shell > 0.0))
        return aniso_cli_usage_error(cmd, "--shell needs a positive width");
    if (!(tol >= 0.0 && tol < 1.0))
        return aniso_cli_usage_error(cmd, "--tol needs a value in [0, 1)");
    so = aniso_spectrum_options_default(1);
    if (aniso_spectrum_path_parse(path_name, &so.path))
        return aniso_cli_usage_error(cmd, "--path must be auto, exact or nufft, not '%s'",
                                     path_name);
    if (!*prefix)
        return aniso_cli_usage_error(cmd, "-o needs a prefix");

    if (pv.sampler) {
        aniso_sampler *smp;
        if ((st = aniso_sampler_alloc(pv.sampler, pv.d, &smp)))
            return aniso_cli_error(cmd, st);
        if (do_round)
            pv.n = aniso_sampler_round_n(smp, pv.n);
        if (aniso_sampler_is_deterministic(smp) && !have_r)
            R = 1;
        st = aniso_sampler_check_n(smp, pv.n);
        if (!st)
            st = aniso_sampler_generate(smp, pv.n, R, pv.seed, &ps);
        aniso_sampler_free(smp);
        if (st)
            return aniso_cli_error(cmd, st);
    } else {
        aniso_read_options ro;
        memset(&ro, 0, sizeof ro);
        ro.wrap = wrap;
        ro.expect_dim = pv.d;
        if ((st = aniso_pointset_read(pv.input, &ro, &ps)))
            return aniso_cli_error(cmd, st);
    }
    pv.n = aniso_pointset_n(ps);
    pv.d = aniso_pointset_dim(ps);
    pv.R = aniso_pointset_realizations(ps);
    if (K == 0) {
        K = (size_t) (2.0 * ceil(sqrt((double) pv.n)));
        if (K < 32)
            K = 32;
        if (K > 1024)
            K = 1024;
    }
    pv.K = K;
    pv.dims[0] = dims[0];
    pv.dims[1] = dims[1];
    so.freq = K;
    so.dims[0] = dims[0];
    so.dims[1] = dims[1];
    so.tol = tol;
    so.complex_product = zgemm;

    t0 = cpu_seconds();
    st = aniso_spectrum_compute(ps, &so, &s);
    t1 = cpu_seconds();
    aniso_pointset_free(ps);
    if (st)
        return aniso_cli_error(cmd, st);
    pv.s = s;
    if ((st = aniso_radial_compute(s, shell, &rad)))
        goto fail;

    f_csv = malloc(strlen(prefix) + 16);
    f_rad = malloc(strlen(prefix) + 16);
    f_png = malloc(strlen(prefix) + 16);
    if (!f_csv || !f_rad || !f_png) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto fail;
    }
    sprintf(f_csv, "%s.csv", prefix);
    sprintf(f_rad, "%s-radial.csv", prefix);
    sprintf(f_png, "%s.png", prefix);
    if ((st = write_pair(f_csv, f_rad, &pv, rad)))
        goto fail;
    if (png && (st = aniso_image_write_spectrum(s, f_png)))
        goto fail;

    if (json) {
        json_t *o = json_object(), *prov = json_object(), *files = json_object();
        json_t *radial = json_array(), *dj = json_array();
        size_t i;
        double sum = 0.0;
        long K2 = (long) K, u, v;
        for (u = -K2; u <= K2; u++)
            for (v = -K2; v <= K2; v++)
                if (u || v)
                    sum += aniso_spectrum_at(s, u, v);
        json_object_set_new(prov, "aniso_version", json_string(PACKAGE_VERSION));
        json_object_set_new(prov, "command", json_string(aniso_cli_command_line()));
        json_object_set_new(prov, "path", json_string(aniso_spectrum_path_name(
                                              aniso_spectrum_path_used(s))));
        json_object_set_new(prov, "blas", json_string(aniso_spectrum_blas_name()));
        json_object_set_new(prov, "fft", json_string(aniso_spectrum_fft_name()));
        json_object_set_new(prov, "seed", json_integer((json_int_t) pv.seed));
        json_object_set_new(prov, "rng", json_string(aniso_rng_name()));
        json_object_set_new(o, "provenance", prov);
        if (pv.sampler)
            json_object_set_new(o, "sampler", json_string(pv.sampler));
        else
            json_object_set_new(o, "input", json_string(pv.input));
        json_object_set_new(o, "n", json_integer((json_int_t) pv.n));
        json_object_set_new(o, "d", json_integer((json_int_t) pv.d));
        json_object_set_new(o, "realizations", json_integer((json_int_t) pv.R));
        json_array_append_new(dj, json_integer((json_int_t) dims[0]));
        json_array_append_new(dj, json_integer((json_int_t) dims[1]));
        json_object_set_new(o, "dims", dj);
        json_object_set_new(o, "freq", json_integer((json_int_t) K));
        json_object_set_new(o, "normalisation", json_string(ANISO_SPECTRUM_NORMALISATION));
        json_object_set_new(o, "path", json_string(aniso_spectrum_path_name(
                                           aniso_spectrum_path_used(s))));
        json_object_set_new(o, "error_bound", aniso_cli_json_number(aniso_spectrum_error_bound(s)));
        if (aniso_spectrum_path_used(s) == ANISO_SPECTRUM_NUFFT) {
            json_object_set_new(o, "nufft_grid", json_integer((json_int_t) aniso_spectrum_nufft_grid(s)));
            json_object_set_new(o, "nufft_width", json_integer((json_int_t) aniso_spectrum_nufft_width(s)));
        }
        json_object_set_new(o, "cpu_seconds", aniso_cli_json_number(t1 - t0));
        json_object_set_new(o, "dc", aniso_cli_json_number(aniso_spectrum_at(s, 0, 0)));
        json_object_set_new(o, "mean_power", aniso_cli_json_number(sum / ((double) (2 * K + 1) * (2 * K + 1) - 1.0)));
        json_object_set_new(files, "spectrum", json_string(f_csv));
        json_object_set_new(files, "radial", json_string(f_rad));
        if (png)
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
        json_dumpf(o, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(12));
        fputc('\n', stdout);
        json_decref(o);
    } else {
        printf("spectrum: n = %zu, d = %zu, R = %zu, dims %zu,%zu, K = %zu, path %s, "
               "%.3f s CPU\n", pv.n, pv.d, pv.R, dims[0], dims[1], K,
               aniso_spectrum_path_name(aniso_spectrum_path_used(s)), t1 - t0);
        printf("wrote %s, %s%s%s\n", f_csv, f_rad, png ? ", " : "", png ? f_png : "");
    }
    free(f_csv);
    free(f_rad);
    free(f_png);
    aniso_radial_free(rad);
    aniso_spectrum_free(s);
    return ANISO_EXIT_OK;
fail:
    free(f_csv);
    free(f_rad);
    free(f_png);
    aniso_radial_free(rad);
    aniso_spectrum_free(s);
    return aniso_cli_error(cmd, st);
}
