/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_samplers.c: `aniso samplers`: the sampler registry as a table or
 * JSON. */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "../samplers/sampler.h"
#include "cli.h"
#include "commands.h"

static void
dims_text(const aniso_sampler_type *t, char *buf, size_t len)
{
    if (t->dim_max == t->dim_min)
        snprintf(buf, len, "%zu", t->dim_min);
    else if (t->dim_max)
        snprintf(buf, len, "%zu-%zu", t->dim_min, t->dim_max);
    else
        snprintf(buf, len, "%zu+", t->dim_min);
}

int
aniso_cmd_samplers(int argc, char **argv)
{
    const aniso_cli_spec spec = {
        "samplers", "samplers [--json]",
        "List the built-in samplers: name, dimensions, which N each can make,\n"
        "whether it is deterministic, and the algorithm.",
        ANISO_CLI_JSON, NULL,
        "Any command that takes --sampler also takes 'exec:CMD' (your program,\n"
        "with {n} {d} {seed} {realization} substituted) and --input FILE.\n"
    };
    const aniso_sampler_type *const *types = aniso_sampler_types();
    aniso_cli_common c;
    int json, st;
    size_t i;

    aniso_cli_common_init(&c);
    if ((st = aniso_cli_parse(&spec, &c, argc, argv)) != ANISO_CLI_RUN)
        return st;
    json = c.json;
    if (json) {
        json_t *arr = json_array();
        char *text;
        for (i = 0; types[i]; i++) {
            const aniso_sampler_type *t = types[i];
            json_array_append_new(arr, json_pack("{s:s, s:s, s:I, s:I, s:I, s:s, s:b, s:s}",
                "name", t->name, "description", t->description,
                "dim_min", (json_int_t) t->dim_min, "dim_max", (json_int_t) t->dim_max,
                "dim_default", (json_int_t) t->dim_default, "n_rule", t->n_rule,
                "deterministic", t->deterministic, "reference", t->reference));
        }
        text = json_dumps(arr, JSON_INDENT(2));
        json_decref(arr);
        if (!text)
            return ANISO_EXIT_RUNTIME;
        puts(text);
        free(text);
        return ANISO_EXIT_OK;
    }
    /* Name, dimensions and randomness in columns; the N rule and the
     * description, which can be long, on an indented line each. */
    printf("%-22s %-6s %-10s %s\n", "NAME", "DIMS", "RANDOMISED", "DESCRIPTION");
    for (i = 0; types[i]; i++) {
        const aniso_sampler_type *t = types[i];
        char dims[48];
        dims_text(t, dims, sizeof dims);
        printf("%-22s %-6s %-10s %s\n", t->name, dims, t->deterministic ? "no" : "yes",
               t->description);
        printf("%-22s %-6s %-10s N: %s\n", "", "", "", t->n_rule);
    }
    printf("%-22s %-6s %-10s %s\n", "exec:CMD", "any", "-",
           "your program, {n} {d} {seed} {realization} substituted, points on stdout");
    return ANISO_EXIT_OK;
}
