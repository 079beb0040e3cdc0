/* cli/cmd_generate.c: `aniso generate`: write point sets of a sampler (or
 * of a point file), optionally sheared, rotated or projected. */
#include <config.h>

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "../core/pointset.h"
#include "../samplers/sampler.h"
#include "../core/transform.h"
#include "cli.h"
#include "commands.h"

static void
help(void)
{
    printf("Usage: aniso generate (--sampler NAME -n N | --input FILE) [options]\n\n"
           "Write R realisations of a sampler as a point file (aniso's format:\n"
           "'#' header lines, one point per line with 17 significant digits, a line\n"
           "holding '#' between realisations).\n\n"
           "  -s, --sampler NAME      built-in sampler (see 'aniso samplers') or 'exec:CMD'\n"
           "  -i, --input FILE        read points instead (aniso, UTK, PSA or CSV format)\n"
           "  -n, --n N               number of points per realisation\n"
           "  -d, --dim D             dimension (default: the sampler's own)\n"
           "  -r, --realizations R    number of realisations (default 1)\n"
           "      --seed S            seed (default 1); same seed, same bits\n"
           "      --round             use the nearest N the sampler can make\n"
           "      --shear S           lens shear x'=frac(x+S u), y'=frac(y+S v) (4-D)\n"
           "      --shear-matrix M    x'=frac(M x), M given row-major as d*d numbers\n"
           "                          (unit triangular, or integer with det +-1)\n"
           "      --shift             Cranley-Patterson rotation per realisation (applied\n"
           "                          after --shear-matrix, before --shear)\n"
           "      --project I,J,..    keep only these coordinates (numbered from 0)\n"
           "      --wrap              with --input: fold coordinates onto [0,1)\n"
           "      --timeout SEC       time limit per run of an exec: sampler (default 60)\n"
           "  -o, --output FILE       output file (default standard output); written\n"
           "                          to a temporary file and renamed\n"
           "  -h, --help              this help\n");
}

int
aniso_cmd_generate(int argc, char **argv)
{
    enum { O_SEED = 256, O_ROUND, O_SHEAR, O_SHEARM, O_SHIFT, O_PROJECT, O_WRAP, O_TIMEOUT };
    static const struct option opts[] = {
        { "sampler", required_argument, NULL, 's' },
        { "input", required_argument, NULL, 'i' },
        { "n", required_argument, NULL, 'n' },
        { "dim", required_argument, NULL, 'd' },
        { "realizations", required_argument, NULL, 'r' },
        { "seed", required_argument, NULL, O_SEED },
        { "round", no_argument, NULL, O_ROUND },
        { "shear", required_argument, NULL, O_SHEAR },
        { "shear-matrix", required_argument, NULL, O_SHEARM },
        { "shift", no_argument, NULL, O_SHIFT },
        { "project", required_argument, NULL, O_PROJECT },
        { "wrap", no_argument, NULL, O_WRAP },
        { "timeout", required_argument, NULL, O_TIMEOUT },
        { "output", required_argument, NULL, 'o' },
        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 }
    };
    const char *cmd = "generate", *sampler = NULL, *input = NULL, *output = "-";
    size_t n = 0, d = 0, R = 1, nproj = 0, proj[ANISO_MAX_DIM], nmat = 0;
    uint64_t seed = 1;
    int do_round = 0, do_shift = 0, wrap = 0, have_shear = 0, c, st;
    double shear = 0.0, timeout = 60.0, mat[ANISO_MAX_DIM * ANISO_MAX_DIM];
    aniso_pointset *ps = NULL;
    aniso_sampler *s = NULL;

    while ((c = getopt_long(argc, argv, "s:i:n:d:r:o:h", opts, NULL)) != -1) {
        st = 0;
        switch (c) {
        case 's': sampler = optarg; break;
        case 'i': input = optarg; break;
        case 'n': st = aniso_cli_parse_size(cmd, "-n", optarg, &n); break;
        case 'd': st = aniso_cli_parse_size(cmd, "-d", optarg, &d); break;
        case 'r': st = aniso_cli_parse_size(cmd, "--realizations", optarg, &R); break;
        case O_SEED: st = aniso_cli_parse_u64(cmd, "--seed", optarg, &seed); break;
        case O_ROUND: do_round = 1; break;
        case O_SHEAR: st = aniso_cli_parse_double(cmd, "--shear", optarg, &shear); have_shear = 1; break;
        case O_SHEARM:
            st = aniso_cli_parse_doubles(cmd, "--shear-matrix", optarg, mat,
                                         ANISO_MAX_DIM * ANISO_MAX_DIM, &nmat);
            break;
        case O_SHIFT: do_shift = 1; break;
        case O_PROJECT:
            st = aniso_cli_parse_sizes(cmd, "--project", optarg, proj, ANISO_MAX_DIM, &nproj);
            break;
        case O_WRAP: wrap = 1; break;
        case O_TIMEOUT: st = aniso_cli_parse_double(cmd, "--timeout", optarg, &timeout); break;
        case 'o': output = optarg; break;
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
    if (sampler && n == 0)
        return aniso_cli_usage_error(cmd, "--sampler needs -n N (at least 1)");
    if (R == 0)
        return aniso_cli_usage_error(cmd, "--realizations must be at least 1");

    if (sampler) {
        if ((st = aniso_sampler_alloc(sampler, d, &s)))
            return aniso_cli_error(cmd, st);
        aniso_sampler_set_timeout(s, timeout);
        if (do_round)
            n = aniso_sampler_round_n(s, n);
        st = aniso_sampler_generate(s, n, R, seed, &ps);
        aniso_sampler_free(s);
        if (st)
            return aniso_cli_error(cmd, st);
    } else {
        aniso_read_options ro;
        memset(&ro, 0, sizeof ro);
        ro.wrap = wrap;
        ro.expect_dim = d;
        if ((st = aniso_pointset_read(input, &ro, &ps)))
            return aniso_cli_error(cmd, st);
    }

    st = ANISO_SUCCESS;
    if (nmat) {
        size_t dim = aniso_pointset_dim(ps);
        if (nmat != dim * dim) {
            aniso_pointset_free(ps);
            return aniso_cli_usage_error(cmd, "--shear-matrix needs %zu numbers for %zu-D points, "
                                         "not %zu", dim * dim, dim, nmat);
        }
        st = aniso_transform_shear_matrix(ps, mat);
    }
    /* The shift before the lens shear, as `aniso variance` does: then
     * x' - s u' is frac(x + dx) mod 1 for every real s. */
    if (!st && do_shift)
        st = aniso_transform_shift(ps, seed);
    if (!st && have_shear)
        st = aniso_transform_shear_lens(ps, shear);
    if (!st && nproj) {
        aniso_pointset *p = NULL;
        st = aniso_pointset_project(ps, proj, nproj, &p);
        if (!st) {
            aniso_pointset_free(ps);
            ps = p;
        }
    }
    if (!st)
        st = aniso_pointset_write(ps, output);
    aniso_pointset_free(ps);
    return st ? aniso_cli_error(cmd, st) : ANISO_EXIT_OK;
}
