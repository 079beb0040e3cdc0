/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_report.c: `aniso report`: an HTML convergence report per sampler
 * (and a page comparing all built-in samplers). */
#include <config.h>

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "../report/report.h"
#include "cli.h"
#include "commands.h"

int aniso_cmd_report(int argc, char **argv);

#define MAX_INPUTS 256

static void
help(void)
{
    printf("Usage: aniso report (--sampler NAME | --sampler 'exec:CMD' | --input FILE... | --all)\n"
           "                    [-o DIR] [--quiet] [--thorough | --tiny] [--seed S]\n\n"
           "Writes a convergence report per sampler: DIR/NAME/index.html (one self-contained\n"
           "page: the point set, its expected spectra, radial mean and anisotropy, directional\n"
           "profiles with the fitted monomial and knee, the per-direction b_k, N_k, c_k, the\n"
           "variance convergence per integrand class with the predicted rates, the verdicts of\n"
           "`aniso verify` and the status of `aniso prove`), DIR/NAME/report.json with every\n"
           "number and its provenance (schema: doc/report-schema.json), and every figure as\n"
           "PNG and SVG with its CSV data and the gnuplot script that drew it.  --all does\n"
           "every built-in sampler and writes DIR/index.html comparing them.\n\n"
           "  -s, --sampler NAME    a built-in sampler (see 'aniso samplers') or 'exec:CMD';\n"
           "                        repeat it for several, with DIR/index.html comparing them\n"
           "  -i, --input FILE      a point file; give one per N (repeat the option) for a sweep\n"
           "      --all             every built-in sampler, and DIR/index.html\n"
           "  -o, --output DIR      where the reports go (default 'reports')\n"
           "  -d, --dim D           the sampler's dimension (default: its own)\n"
           "      --seed S          seed (default 1)\n"
           "      --thorough        the larger sizes a paper needs (about 20x slower):\n"
           "                        variance N 16..65536 with R = 1000, spectra N = 4096 with\n"
           "                        R = 64 and K = 128, fits over N 64..16384\n"
           "      --tiny            very small sizes, to test the pipeline in seconds (the\n"
           "                        numbers are not meaningful)\n"
           "      --proofs DIR      claim files for the prove status (default: the installed\n"
           "                        ones, or $ANISO_PROOFS_DIR)\n"
           "      --no-prove        leave the prove status out\n"
           "  -q, --quiet           no progress bar\n"
           "  -h, --help            this help\n\n"
           "Default sizes (quick): variance over N 16..4096 (ratio 2) with R = 128\n"
           "shifted realisations, spectra and fits with R = 16 at N near 1024 (window\n"
           "K = 64) and over N 64..4096 (ratio 4); all 14 built-in samplers in about\n"
           "3 minutes on 2 cores.  Figures need gnuplot (ANISO_GNUPLOT overrides its\n"
           "path); without it the page says so and keeps the data and scripts.\n\n"
           "Exit status: 0 every report complete; 4 some piece failed (said on the page\n"
           "and below) or a folder could not be written; 2 usage; 3 bad input.\n\n"
           "Every verdict is `aniso verify`'s: the same sizes and seed give the same\n"
           "verdicts for a sampler, an exec: sampler or point files (--input).\n");
}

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
    snprintf(text, sizeof text, "%s: %s", sampler ? sampler : "", step ? step : "");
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

/* The part of a file name used for its report folder: no folder, no extension. */
static const char *
input_folder(const char *path)
{
    static char buf[256];
    const char *b = strrchr(path, '/');
    char *dot;
    snprintf(buf, sizeof buf, "%s", b ? b + 1 : path);
    dot = strrchr(buf, '.');
    if (dot && dot != buf)
        *dot = '\0';
    return aniso_report_folder_name(buf);
}

static void
print_result(const aniso_report_result *r)
{
    size_t k;
    for (k = 0; k < r->problems; k++)
        fprintf(stderr, "aniso report: %s: %s\n", r->name, r->messages[k]);
}

int
aniso_cmd_report(int argc, char **argv)
{
    enum { O_ALL = 256, O_SEED, O_THOROUGH, O_TINY, O_PROOFS, O_NOPROVE, O_NRANGE, O_PRANGE };
    static const struct option opts[] = {
        { "sampler", required_argument, NULL, 's' },
        { "input", required_argument, NULL, 'i' },
        { "all", no_argument, NULL, O_ALL },
        { "output", required_argument, NULL, 'o' },
        { "dim", required_argument, NULL, 'd' },
        { "seed", required_argument, NULL, O_SEED },
        { "thorough", no_argument, NULL, O_THOROUGH },
        { "tiny", no_argument, NULL, O_TINY },
        { "proofs", required_argument, NULL, O_PROOFS },
        { "no-prove", no_argument, NULL, O_NOPROVE },
        { "n-range", required_argument, NULL, O_NRANGE },
        { "profile-range", required_argument, NULL, O_PRANGE },
        { "realizations", required_argument, NULL, 'r' },
        { "realisations", required_argument, NULL, 'r' },
        { "quiet", no_argument, NULL, 'q' },
        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 }
    };
    const char *cmd = "report", *sampler = NULL, *outdir = "reports";
    const char *inputs[MAX_INPUTS], *samplers[MAX_INPUTS];
    size_t ninputs = 0, nsamplers = 0, d = 0;
    int all = 0, quiet = 0, c, st = 0, code = ANISO_EXIT_OK;
    aniso_report_options o;
    bar b;

    aniso_report_options_default(&o);
    optind = 1;
    while ((c = getopt_long(argc, argv, "s:i:o:d:r:qh", opts, NULL)) != -1) {
        st = 0;
        switch (c) {
        case 's':
            if (nsamplers == MAX_INPUTS)
                return aniso_cli_usage_error(cmd, "at most %d --sampler", MAX_INPUTS);
            samplers[nsamplers++] = sampler = optarg;
            if (!*optarg)
                return aniso_cli_usage_error(cmd, "--sampler needs a name");
            break;
        case 'i':
            if (ninputs == MAX_INPUTS)
                return aniso_cli_usage_error(cmd, "at most %d --input files", MAX_INPUTS);
            inputs[ninputs++] = optarg;
            break;
        case O_ALL: all = 1; break;
        case 'o': outdir = optarg; break;
        case 'd': st = aniso_cli_parse_size(cmd, "--dim", optarg, &d); break;
        case O_SEED: st = aniso_cli_parse_u64(cmd, "--seed", optarg, &o.seed); break;
        case O_THOROUGH: o.thorough = 1; break;
        case O_TINY: o.tiny = 1; break;
        case O_PROOFS: o.proofs_dir = optarg; break;
        case O_NOPROVE: o.no_prove = 1; break;
        case O_NRANGE:
            st = aniso_cli_parse_range(cmd, "--n-range", optarg, &o.variance_n_min,
                                       &o.variance_n_max);
            break;
        case O_PRANGE:
            st = aniso_cli_parse_range(cmd, "--profile-range", optarg, &o.profile_n_min,
                                       &o.profile_n_max);
            break;
        case 'r':
            st = aniso_cli_parse_size(cmd, "--realizations", optarg, &o.variance_realizations);
            break;
        case 'q': quiet = 1; break;
        case 'h': help(); return ANISO_EXIT_OK;
        default: return aniso_cli_usage_error(cmd, "unknown option");
        }
        if (st)
            return st;
    }
    if (optind < argc)
        return aniso_cli_usage_error(cmd, "unexpected argument '%s'", argv[optind]);
    if ((sampler != NULL) + (ninputs > 0) + all != 1)
        return aniso_cli_usage_error(cmd, "give exactly one of --sampler, --input and --all");
    if (!*outdir)
        return aniso_cli_usage_error(cmd, "-o needs a folder");
    if (o.thorough && o.tiny)
        return aniso_cli_usage_error(cmd, "give --thorough or --tiny, not both");
    if (o.variance_realizations && o.variance_realizations < 8)
        return aniso_cli_usage_error(cmd, "--realizations must be at least 8");
    if (d && !sampler)
        return aniso_cli_usage_error(cmd, "--dim goes with --sampler");
    o.dim = d;
    o.command_line = aniso_cli_command_line();
    memset(&b, 0, sizeof b);
    b.active = !quiet && aniso_cli_stderr_is_tty();
    o.progress = draw_bar;
    o.progress_ctx = &b;

    if (all || nsamplers > 1) {
        aniso_report_result **res = NULL;
        size_t n = 0, i, pass = 0, fail = 0, inc = 0, problems = 0;
        if (all)
            st = aniso_report_all(outdir, &o, &res, &n);
        else
            st = aniso_report_many(outdir, samplers, nsamplers, &o, &res, &n);
        end_bar(&b);
        if (st)
            return aniso_cli_error(cmd, st);
        for (i = 0; i < n; i++) {
            if (!res[i])
                continue;
            print_result(res[i]);
            pass += res[i]->pass;
            fail += res[i]->fail;
            inc += res[i]->inconclusive;
            problems += res[i]->problems;
            aniso_report_result_free(res[i]);
        }
        free(res);
        printf("aniso report: %zu samplers: %zu PASS, %zu FAIL, %zu INCONCLUSIVE%s\n", n, pass,
               fail, inc, problems ? "" : "; every report complete");
        if (problems)
            printf("aniso report: %zu problem%s (listed above and on the pages)\n", problems,
                   problems == 1 ? "" : "s");
        printf("aniso report: open %s/index.html\n", outdir);
        return problems ? ANISO_EXIT_RUNTIME : ANISO_EXIT_OK;
    }

    {
        aniso_report_result *r = NULL;
        char *dir;
        const char *folder = sampler ? aniso_report_folder_name(sampler)
                                     : input_folder(inputs[0]);
        size_t len = strlen(outdir) + strlen(folder) + 2;
        dir = malloc(len);
        if (!dir)
            return aniso_cli_error(cmd, aniso_error(ANISO_ENOMEM, "out of memory"));
        snprintf(dir, len, "%s/%s", outdir, folder);
        if (sampler)
            st = aniso_report_sampler(sampler, dir, &o, &r);
        else
            st = aniso_report_input(inputs, ninputs, dir, &o, &r);
        end_bar(&b);
        free(dir);
        if (st)
            return aniso_cli_error(cmd, st);
        print_result(r);
        printf("aniso report: %s: %zu PASS, %zu FAIL, %zu INCONCLUSIVE%s\n", r->name, r->pass,
               r->fail, r->inconclusive, r->problems ? "" : "; report complete");
        if (r->problems) {
            printf("aniso report: %zu problem%s (listed above and on the page)\n", r->problems,
                   r->problems == 1 ? "" : "s");
            code = ANISO_EXIT_RUNTIME;
        }
        printf("aniso report: open %s\n", r->index);
        aniso_report_result_free(r);
    }
    return code;
}
