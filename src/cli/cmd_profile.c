/* cli/cmd_profile.c: `aniso profile`: directional profiles of the expected
 * periodogram and the fitted b_k, gamma_k, rho_k, N_k per direction, with
 * c_k across an N sweep and the directions that stand out. */
#include <config.h>

#include <getopt.h>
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
#include "cli.h"
#include "commands.h"

int aniso_cmd_profile(int argc, char **argv);

#define MAX_DIRS 3600
#define MAX_SWEEP 64

static void
help(void)
{
    printf("Usage: aniso profile (--sampler NAME [-n N] | --input FILE) [options]\n\n"
           "Directional profiles P_S(rho n) of the expected periodogram and, per\n"
           "direction, the monomial fit of THEORY.md section 4: gamma_k, b_k, the knee\n"
           "rho_k = (gamma_k/A_k)^(1/b_k) and N_k = rho_k / alpha (alpha = sqrt(3)/pi),\n"
           "with bootstrap intervals over realisations; with --n-range also c_k in\n"
           "rho_k ~ N^c_k.  Lattice directions (0, 45, 90 degrees, ...) use exact 1-D\n"
           "spectra of projections; other angles the mean over a cone.\n"
           "Writes PREFIX-profiles.csv and PREFIX-fits.txt.\n\n"
           "  -s, --sampler NAME      built-in sampler or 'exec:CMD'\n"
           "  -i, --input FILE        read points instead\n"
           "  -n, --n N               points (default 4096, rounded to a valid N)\n"
           "  -d, --dim D             sampler dimension (default: the sampler's own)\n"
           "      --directions LIST   angles in degrees (default 0,45,90)\n"
           "      --scan S            S equally spaced angles over [0,180) instead\n"
           "      --n-range LO:HI     sweep N over valid values in [LO,HI] (ratio 2)\n"
           "      --ratio X           sweep spacing (default 2)\n"
           "  -r, --realizations R    realisations (default 32; 1 for deterministic samplers)\n"
           "      --seed S            seed (default 1)\n"
           "      --dims I,J          plane of the angles (default 0,1)\n"
           "      --jmax J            line profiles: highest multiple of the direction\n"
           "                          (default 3N/|a|)\n"
           "      --freq K            cone profiles: window (default max(32, 2 sqrt N))\n"
           "      --cone DEG          cone half-angle (default 3)\n"
           "      --bootstrap B       bootstrap replicates (default 200)\n"
           "      --path P            auto (default), exact or nufft\n"
           "      --round             use the nearest valid N\n"
           "      --wrap              with --input: fold coordinates onto [0,1)\n"
           "  -o, --output PREFIX     output prefix (default 'profile')\n"
           "      --json              one JSON object per direction on standard output\n"
           "  -h, --help              this help\n");
}

typedef struct {
    size_t n;
    aniso_profile **prof;
    aniso_profile_fit *fit;
} level;

static void
level_clear(level *l, size_t ndir)
{
    size_t i;
    if (l->prof)
        for (i = 0; i < ndir; i++)
            aniso_profile_free(l->prof[i]);
    if (l->fit)
        for (i = 0; i < ndir; i++)
            aniso_profile_fit_clear(&l->fit[i]);
    free(l->prof);
    free(l->fit);
    l->prof = NULL;
    l->fit = NULL;
}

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

int
aniso_cmd_profile(int argc, char **argv)
{
    enum { O_SEED = 256, O_DIRS, O_SCAN, O_NRANGE, O_RATIO, O_DIMS, O_JMAX, O_FREQ, O_CONE,
           O_BOOT, O_PATH, O_ROUND, O_WRAP, O_JSON };
    static const struct option opts[] = {
        { "sampler", required_argument, NULL, 's' },
        { "input", required_argument, NULL, 'i' },
        { "n", required_argument, NULL, 'n' },
        { "dim", required_argument, NULL, 'd' },
        { "directions", required_argument, NULL, O_DIRS },
        { "scan", required_argument, NULL, O_SCAN },
        { "n-range", required_argument, NULL, O_NRANGE },
        { "ratio", required_argument, NULL, O_RATIO },
        { "realizations", required_argument, NULL, 'r' },
        { "seed", required_argument, NULL, O_SEED },
        { "dims", required_argument, NULL, O_DIMS },
        { "jmax", required_argument, NULL, O_JMAX },
        { "freq", required_argument, NULL, O_FREQ },
        { "cone", required_argument, NULL, O_CONE },
        { "bootstrap", required_argument, NULL, O_BOOT },
        { "path", required_argument, NULL, O_PATH },
        { "round", no_argument, NULL, O_ROUND },
        { "wrap", no_argument, NULL, O_WRAP },
        { "output", required_argument, NULL, 'o' },
        { "json", no_argument, NULL, O_JSON },
        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 }
    };
    const char *cmd = "profile", *sampler = NULL, *input = NULL, *prefix = "profile";
    const char *path_name = "auto";
    static double angles[MAX_DIRS];
    size_t ndir = 0, scan = 0, n = 0, d = 0, R = 32, nlo = 0, nhi = 0, ndims = 0, dims[2] = { 0, 1 };
    size_t nsweep = 0, sweep[MAX_SWEEP], i, k, boot = 200;
    double ratio = 2.0;
    uint64_t seed = 1;
    int do_round = 0, wrap = 0, json = 0, have_r = 0, have_range = 0, deterministic = 0, c, st = 0;
    aniso_profile_options po = aniso_profile_options_default();
    aniso_fit_options fo = aniso_fit_options_default();
    aniso_sampler *smp = NULL;
    level *lv = NULL;
    aniso_growth *growth = NULL;
    int *flags = NULL;
    char *f_prof = NULL, *f_fit = NULL;

    while ((c = getopt_long(argc, argv, "s:i:n:d:r:o:h", opts, NULL)) != -1) {
        st = 0;
        switch (c) {
        case 's': sampler = optarg; break;
        case 'i': input = optarg; break;
        case 'n': st = aniso_cli_parse_size(cmd, "-n", optarg, &n); break;
        case 'd': st = aniso_cli_parse_size(cmd, "-d", optarg, &d); break;
        case O_DIRS:
            st = aniso_cli_parse_doubles(cmd, "--directions", optarg, angles, MAX_DIRS, &ndir);
            break;
        case O_SCAN: st = aniso_cli_parse_size(cmd, "--scan", optarg, &scan); break;
        case O_NRANGE: st = aniso_cli_parse_range(cmd, "--n-range", optarg, &nlo, &nhi);
            have_range = 1;
            break;
        case O_RATIO: st = aniso_cli_parse_double(cmd, "--ratio", optarg, &ratio); break;
        case 'r': st = aniso_cli_parse_size(cmd, "--realizations", optarg, &R); have_r = 1; break;
        case O_SEED: st = aniso_cli_parse_u64(cmd, "--seed", optarg, &seed); break;
        case O_DIMS: st = aniso_cli_parse_sizes(cmd, "--dims", optarg, dims, 2, &ndims);
            if (!st && ndims != 2)
                st = aniso_cli_usage_error(cmd, "--dims needs two coordinates I,J");
            break;
        case O_JMAX: st = aniso_cli_parse_size(cmd, "--jmax", optarg, &po.jmax); break;
        case O_FREQ: st = aniso_cli_parse_size(cmd, "--freq", optarg, &po.freq); break;
        case O_CONE: st = aniso_cli_parse_double(cmd, "--cone", optarg, &po.half_angle); break;
        case O_BOOT: st = aniso_cli_parse_size(cmd, "--bootstrap", optarg, &boot); break;
        case O_PATH: path_name = optarg; break;
        case O_ROUND: do_round = 1; break;
        case O_WRAP: wrap = 1; break;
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
    if (!!sampler == !!input)
        return aniso_cli_usage_error(cmd, "give exactly one of --sampler and --input");
    if (ndir && scan)
        return aniso_cli_usage_error(cmd, "give --directions or --scan, not both");
    if (scan > MAX_DIRS)
        return aniso_cli_usage_error(cmd, "--scan takes at most %d angles", MAX_DIRS);
    if (have_range && input)
        return aniso_cli_usage_error(cmd, "--n-range needs --sampler");
    if (R == 0)
        return aniso_cli_usage_error(cmd, "--realizations must be at least 1");
    if (!(ratio >= 1.1))
        return aniso_cli_usage_error(cmd, "--ratio must be at least 1.1");
    if (po.freq > 4096)
        return aniso_cli_usage_error(cmd, "--freq %zu is above 4096", po.freq);
    if (po.half_angle < 0.0 || po.half_angle > 90.0)
        return aniso_cli_usage_error(cmd, "--cone needs a half-angle in (0, 90] degrees");
    if (aniso_spectrum_path_parse(path_name, &po.path))
        return aniso_cli_usage_error(cmd, "--path must be auto, exact or nufft, not '%s'",
                                     path_name);
    if (!*prefix)
        return aniso_cli_usage_error(cmd, "-o needs a prefix");
    if (scan)
        aniso_profile_scan_angles(scan, angles), ndir = scan;
    if (!ndir) {
        angles[0] = 0.0;
        angles[1] = 45.0;
        angles[2] = 90.0;
        ndir = 3;
    }
    po.dims[0] = dims[0];
    po.dims[1] = dims[1];
    fo.bootstrap = boot;
    fo.no_bootstrap = boot == 0;
    fo.seed = seed;

    if (sampler) {
        if ((st = aniso_sampler_alloc(sampler, d, &smp)))
            return aniso_cli_error(cmd, st);
        deterministic = aniso_sampler_is_deterministic(smp);
        if (deterministic && !have_r)
            R = 1;
        if (have_range) {
            nsweep = aniso_sampler_n_sweep(smp, nlo, nhi, ratio, sweep, MAX_SWEEP);
            if (nsweep < 2) {
                aniso_sampler_free(smp);
                return aniso_cli_usage_error(cmd, "--n-range %zu:%zu holds %zu valid N for %s "
                                             "(need 2 or more)", nlo, nhi, nsweep, sampler);
            }
        } else {
            if (n == 0)
                n = aniso_sampler_round_n(smp, 4096);
            else if (do_round)
                n = aniso_sampler_round_n(smp, n);
            if ((st = aniso_sampler_check_n(smp, n))) {
                aniso_sampler_free(smp);
                return aniso_cli_error(cmd, st);
            }
            sweep[0] = n;
            nsweep = 1;
        }
    } else {
        nsweep = 1;
    }
    fo.deterministic = deterministic;

    lv = calloc(nsweep, sizeof *lv);
    growth = calloc(ndir, sizeof *growth);
    flags = calloc(ndir, sizeof *flags);
    if (!lv || !growth || !flags) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto fail;
    }
    for (k = 0; k < nsweep; k++) {
        aniso_pointset *ps = NULL;
        if (smp) {
            st = aniso_sampler_generate(smp, sweep[k], R, seed, &ps);
        } else {
            aniso_read_options ro;
            memset(&ro, 0, sizeof ro);
            ro.wrap = wrap;
            ro.expect_dim = d;
            st = aniso_pointset_read(input, &ro, &ps);
        }
        if (st)
            goto fail;
        lv[k].n = aniso_pointset_n(ps);
        if (k == 0) {
            R = aniso_pointset_realizations(ps);
            d = aniso_pointset_dim(ps);
        }
        lv[k].prof = calloc(ndir, sizeof(aniso_profile *));
        lv[k].fit = calloc(ndir, sizeof(aniso_profile_fit));
        if (!lv[k].prof || !lv[k].fit) {
            aniso_pointset_free(ps);
            st = aniso_error(ANISO_ENOMEM, "out of memory");
            goto fail;
        }
        st = aniso_profile_directions(ps, angles, ndir, &po, lv[k].prof);
        aniso_pointset_free(ps);
        if (st)
            goto fail;
        for (i = 0; i < ndir && !st; i++)
            st = aniso_fit_profile(lv[k].prof[i], &fo, &lv[k].fit[i]);
        if (st)
            goto fail;
    }
    if (nsweep > 1) {
        double nv[MAX_SWEEP];
        aniso_profile_fit *col = malloc(sizeof(aniso_profile_fit) * nsweep);
        if (!col) {
            st = aniso_error(ANISO_ENOMEM, "out of memory");
            goto fail;
        }
        for (k = 0; k < nsweep; k++)
            nv[k] = (double) lv[k].n;
        for (i = 0; i < ndir; i++) {
            for (k = 0; k < nsweep; k++)
                col[k] = lv[k].fit[i];
            if (aniso_fit_growth(nv, col, nsweep, 0.95, &growth[i])) {
                aniso_error_clear(); /* undefined (flat direction): c_k stays NAN */
                growth[i].c_k = growth[i].c_k_ci[0] = growth[i].c_k_ci[1] = NAN;
            }
        }
        free(col);
    }
    {
        const level *top = &lv[nsweep - 1];
        if ((st = aniso_fit_outliers(top->fit, ndir, flags)))
            goto fail;
    }

    /* ---- outputs ---- */
    f_prof = malloc(strlen(prefix) + 20);
    f_fit = malloc(strlen(prefix) + 20);
    if (!f_prof || !f_fit) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto fail;
    }
    sprintf(f_prof, "%s-profiles.csv", prefix);
    sprintf(f_fit, "%s-fits.txt", prefix);
    {
        const aniso_profile *p0 = lv[0].prof[0];
        aniso_outfile *of;
        FILE *fp;
        int pass;
        for (pass = 0; pass < 2; pass++) {
            if ((st = aniso_outfile_open(pass ? f_fit : f_prof, &of)))
                goto fail;
            fp = aniso_outfile_stream(of);
            fprintf(fp, "# aniso %s: %s\n", PACKAGE_VERSION,
                    pass ? "monomial fits per direction (THEORY.md section 4)"
                         : "directional profiles of the expected periodogram");
            fprintf(fp, "# command: %s\n", aniso_cli_command_line());
            fprintf(fp, "# %s: %s\n", sampler ? "sampler" : "input", sampler ? sampler : input);
            fprintf(fp, "# d: %zu\n# realizations: %zu\n# seed: %llu\n# rng: %s\n", d, R,
                    (unsigned long long) seed, aniso_rng_name());
            fprintf(fp, "# normalisation: %s\n", ANISO_SPECTRUM_NORMALISATION);
            fprintf(fp, "# path: %s (error bound %.3g N)\n", aniso_spectrum_path_name(p0->path),
                    p0->error_bound);
            fprintf(fp, "# blas: %s\n# fft: %s\n", aniso_spectrum_blas_name(),
                    aniso_spectrum_fft_name());
            fprintf(fp, "# alpha: sqrt(3)/pi (N_k = rho_k / alpha)\n");
            fprintf(fp, "# intervals: 95%%, %s%s\n", aniso_fit_ci_name(lv[0].fit[0].intervals),
                    deterministic ? " (deterministic sampler: one realisation per N; c_k's "
                                    "interval from the residuals over the N sweep)" : "");
            if (!pass) {
                fprintf(fp, "n,angle,lattice,rho,power,count\n");
                for (k = 0; k < nsweep; k++)
                    for (i = 0; i < ndir; i++) {
                        const aniso_profile *p = lv[k].prof[i];
                        size_t b;
                        for (b = 0; b < p->nbins; b++)
                            fprintf(fp, "%zu,%.10g,%d,%.10g,%.17g,%.0f\n", lv[k].n, angles[i],
                                    p->lattice, p->rho[b], p->mean[b], p->count[b]);
                    }
            } else {
                for (k = 0; k < nsweep; k++) {
                    fprintf(fp, "\nN = %zu\n", lv[k].n);
                    fprintf(fp, "%8s %-9s %-26s %-10s %-28s %-28s%s %s\n", "angle", "kind",
                            "b_k [95%]", "gamma_k", "rho_k [95%]", "N_k [95%]",
                            (nsweep > 1 && k == nsweep - 1) ? " c_k [95%]                 " : "",
                            "flags");
                    for (i = 0; i < ndir; i++) {
                        const aniso_profile_fit *f = &lv[k].fit[i];
                        const aniso_profile *p = lv[k].prof[i];
                        char bb[64], rb[64], nb[64], cb[64], kind[32];
                        fmt_ci(bb, sizeof bb, f->b_k, f->b_k_ci);
                        fmt_ci(rb, sizeof rb, f->rho_k, f->rho_k_ci);
                        fmt_ci(nb, sizeof nb, f->N_k, f->N_k_ci);
                        fmt_ci(cb, sizeof cb, growth[i].c_k, growth[i].c_k_ci);
                        if (p->lattice)
                            snprintf(kind, sizeof kind, "(%ld,%ld)", p->dir[dims[0]],
                                     p->dir[dims[1]]);
                        else
                            snprintf(kind, sizeof kind, "cone%g", p->half_angle);
                        fprintf(fp, "%8.3f %-9s %-26s %-10.4g %-28s %-28s", angles[i], kind, bb,
                                f->gamma_k, rb, nb);
                        if (nsweep > 1 && k == nsweep - 1)
                            fprintf(fp, " %-26s", cb);
                        fprintf(fp, " %s%s%s%s\n", f->flat ? "flat " : "",
                                (k == nsweep - 1 && (flags[i] & ANISO_FIT_STANDS_N)) ? "N_k-stands-out " : "",
                                (k == nsweep - 1 && (flags[i] & ANISO_FIT_STANDS_B)) ? "b_k-stands-out " : "",
                                f->converged ? "" : "not-converged");
                    }
                }
            }
            if ((st = aniso_outfile_commit(of)))
                goto fail;
        }
    }

    if (json) {
        const level *top = &lv[nsweep - 1];
        json_t *o = json_object(), *prov = json_object(), *arr = json_array();
        json_object_set_new(prov, "aniso_version", json_string(PACKAGE_VERSION));
        json_object_set_new(prov, "command", json_string(aniso_cli_command_line()));
        json_object_set_new(prov, "path", json_string(aniso_spectrum_path_name(top->prof[0]->path)));
        json_object_set_new(prov, "blas", json_string(aniso_spectrum_blas_name()));
        json_object_set_new(prov, "fft", json_string(aniso_spectrum_fft_name()));
        json_object_set_new(prov, "seed", json_integer((json_int_t) seed));
        json_object_set_new(prov, "rng", json_string(aniso_rng_name()));
        json_object_set_new(prov, "normalisation", json_string(ANISO_SPECTRUM_NORMALISATION));
        json_object_set_new(prov, "alpha", json_real(ANISO_FIT_ALPHA));
        json_object_set_new(o, "provenance", prov);
        json_object_set_new(o, sampler ? "sampler" : "input", json_string(sampler ? sampler : input));
        json_object_set_new(o, "n", json_integer((json_int_t) top->n));
        json_object_set_new(o, "d", json_integer((json_int_t) d));
        json_object_set_new(o, "realizations", json_integer((json_int_t) R));
        json_object_set_new(o, "deterministic", json_boolean(deterministic));
        json_object_set_new(o, "intervals", json_string(aniso_fit_ci_name(top->fit[0].intervals)));
        json_object_set_new(o, "files", json_pack("{s:s,s:s}", "profiles", f_prof, "fits", f_fit));
        for (i = 0; i < ndir; i++) {
            const aniso_profile_fit *f = &top->fit[i];
            const aniso_profile *p = top->prof[i];
            json_t *e = json_object();
            json_object_set_new(e, "angle", json_real(angles[i]));
            json_object_set_new(e, "b_k", aniso_cli_json_number(f->b_k));
            json_object_set_new(e, "b_k_ci", aniso_cli_json_pair(f->b_k_ci));
            json_object_set_new(e, "gamma_k", aniso_cli_json_number(f->gamma_k));
            json_object_set_new(e, "gamma_k_ci", aniso_cli_json_pair(f->gamma_k_ci));
            json_object_set_new(e, "rho_k", aniso_cli_json_number(f->rho_k));
            json_object_set_new(e, "rho_k_ci", aniso_cli_json_pair(f->rho_k_ci));
            json_object_set_new(e, "N_k", aniso_cli_json_number(f->N_k));
            json_object_set_new(e, "N_k_ci", aniso_cli_json_pair(f->N_k_ci));
            if (nsweep > 1) {
                json_t *sw = json_array();
                json_object_set_new(e, "c_k", aniso_cli_json_number(growth[i].c_k));
                json_object_set_new(e, "c_k_ci", aniso_cli_json_pair(growth[i].c_k_ci));
                json_object_set_new(e, "c_k_intervals", json_string(aniso_fit_ci_name(growth[i].intervals)));
                for (k = 0; k < nsweep; k++) {
                    const aniso_profile_fit *g = &lv[k].fit[i];
                    json_t *s = json_object();
                    json_object_set_new(s, "n", json_integer((json_int_t) lv[k].n));
                    json_object_set_new(s, "b_k", aniso_cli_json_number(g->b_k));
                    json_object_set_new(s, "rho_k", aniso_cli_json_number(g->rho_k));
                    json_object_set_new(s, "rho_k_ci", aniso_cli_json_pair(g->rho_k_ci));
                    json_object_set_new(s, "N_k", aniso_cli_json_number(g->N_k));
                    json_array_append_new(sw, s);
                }
                json_object_set_new(e, "sweep", sw);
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
            json_object_set_new(e, "hairline", json_boolean(flags[i] != 0));
            json_object_set_new(e, "stands_out_N_k", json_boolean(flags[i] & ANISO_FIT_STANDS_N));
            json_object_set_new(e, "stands_out_b_k", json_boolean(flags[i] & ANISO_FIT_STANDS_B));
            json_array_append_new(arr, e);
        }
        json_object_set_new(o, "directions", arr);
        json_dumpf(o, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
        fputc('\n', stdout);
        json_decref(o);
    } else {
        FILE *fp = fopen(f_fit, "r");
        char line[1024];
        if (fp) {
            while (fgets(line, sizeof line, fp))
                if (line[0] != '#')
                    fputs(line, stdout);
            fclose(fp);
        }
        printf("\nwrote %s, %s\n", f_prof, f_fit);
    }
    st = 0;
fail:
    if (lv)
        for (k = 0; k < nsweep; k++)
            level_clear(&lv[k], ndir);
    free(lv);
    free(growth);
    free(flags);
    free(f_prof);
    free(f_fit);
    aniso_sampler_free(smp);
    return st ? aniso_cli_error(cmd, st) : ANISO_EXIT_OK;
}
