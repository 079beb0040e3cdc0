/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_generate.c: `aniso generate`: write point sets of a sampler (or
 * of point files), optionally sheared, rotated or projected. */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "../core/pointset.h"
#include "../samplers/sampler.h"
#include "../core/transform.h"
#include "cli.h"
#include "commands.h"

typedef struct {
    double shear, mat[ANISO_MAX_DIM * ANISO_MAX_DIM];
    size_t nmat, proj[ANISO_MAX_DIM], nproj;
    int have_shear, shift;
} transforms;

/* The transforms in the order the help gives them. */
static int
apply(const char *cmd, const transforms *t, uint64_t seed, aniso_pointset **ps)
{
    int st = ANISO_SUCCESS;
    if (t->nmat) {
        size_t dim = aniso_pointset_dim(*ps);
        if (t->nmat != dim * dim)
            return aniso_cli_usage_error(cmd, "--shear-matrix needs %zu numbers for %zu-D "
                                         "points, not %zu", dim * dim, dim, t->nmat);
        st = aniso_transform_shear_matrix(*ps, t->mat);
    }
    /* The shift before the lens shear, as `aniso variance` does: then
     * x' - s u' is frac(x + dx) mod 1 for every real s. */
    if (!st && t->shift)
        st = aniso_transform_shift(*ps, seed);
    if (!st && t->have_shear)
        st = aniso_transform_shear_lens(*ps, t->shear);
    if (!st && t->nproj) {
        aniso_pointset *p = NULL;
        if (!(st = aniso_pointset_project(*ps, t->proj, t->nproj, &p))) {
            aniso_pointset_free(*ps);
            *ps = p;
        }
    }
    return st ? aniso_cli_error(cmd, st) : 0;
}

int
aniso_cmd_generate(int argc, char **argv)
{
    transforms t;
    const aniso_cli_opt opts[] = {
        { "shear", 0, ANISO_CLI_DOUBLE, &t.shear, -1e6, 1e6, 0, "S",
          "lens shear x'=frac(x+S u), y'=frac(y+S v) (4-D)", .seen = &t.have_shear },
        { "shear-matrix", 0, ANISO_CLI_DOUBLES, t.mat, -1e6, 1e6, 0, "M",
          "x'=frac(M x), M given row-major as d*d numbers\n(unit triangular, or integer "
          "with det +-1)", .cap = ANISO_MAX_DIM * ANISO_MAX_DIM, .count = &t.nmat },
        { "shift", 0, ANISO_CLI_FLAG, &t.shift, 0, 0, 0, NULL,
          "Cranley-Patterson rotation per realisation (uses --seed;\napplied after --shear-matrix, before --shear)", .seen = NULL },
        { "project", 0, ANISO_CLI_SIZES, t.proj, 0, ANISO_MAX_DIM - 1, 0, "I,J,..",
          "keep only these coordinates (numbered from 0)", .cap = ANISO_MAX_DIM,
          .count = &t.nproj },
        { .name = NULL }
    };
    const aniso_cli_spec spec = {
        "generate", "generate (--sampler NAME -n N | --input FILE...) [options]",
        "Write R realisations of a sampler as a point file (aniso's format:\n"
        "'#' header lines, one point per line with 17 significant digits, a line\n"
        "holding '#' between realisations).",
        ANISO_CLI_SOURCE | ANISO_CLI_N | ANISO_CLI_REALIZATIONS | ANISO_CLI_SEED
            | ANISO_CLI_ROUND | ANISO_CLI_OUTPUT | ANISO_CLI_QUIET | ANISO_CLI_INPUT_TAKES_SEED,
        opts, NULL
    };
    const char *cmd = spec.name;
    aniso_cli_common c;
    aniso_pointset *ps = NULL, **sets = NULL;
    aniso_sampler *s = NULL;
    size_t n = 0, nsets = 0;
    int st;

    memset(&t, 0, sizeof t);
    aniso_cli_common_init(&c);
    c.output = "-";
    c.help_r = "realisations (default 1; also --realisations)";
    c.arg_output = "FILE";
    c.help_output = "output file (default standard output, also '-');\nwritten to a "
                    "temporary file and renamed";
    if ((st = aniso_cli_parse(&spec, &c, argc, argv)) != ANISO_CLI_RUN)
        return st;
    if (c.ninputs && c.have_seed && !t.shift)
        aniso_cli_note(&c, cmd, "warning: --seed has no effect with --input unless --shift");

    if (c.sampler) {
        if ((st = aniso_cli_sampler(cmd, &c, &s)))
            return st;
        st = aniso_cli_resolve_n(cmd, &c, s, c.n_count ? c.n_list[0] : 0, 0, &n);
        if (!st)
            st = aniso_cli_generate(cmd, &c, s, n, c.R, &ps);
        aniso_sampler_free(s);
        if (st)
            return st;
    } else {
        if ((st = aniso_cli_read_inputs(cmd, &c, &sets, &nsets)))
            return st;
        if (nsets > 1) {
            aniso_cli_free_sets(sets, nsets);
            return aniso_cli_usage_error(cmd, "the --input files hold %zu different N; "
                                         "one file is written per N", nsets);
        }
        ps = sets[0];
        free(sets);
    }
    if (!(st = apply(cmd, &t, c.seed, &ps)) && (st = aniso_pointset_write(ps, c.output)))
        st = aniso_cli_error(cmd, st);
    aniso_pointset_free(ps);
    return st;
}
