/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* fuzz_expr.c: libFuzzer harness for the expression parser
 * (aniso_expr_parse, public in theory/expr.h). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "theory/expr.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    aniso_expr *e = NULL;
    size_t col = 0;

    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    if (aniso_expr_parse(text, NULL, &e, &col) == ANISO_SUCCESS)
        aniso_expr_free(e);
    free(text);
    return 0;
}
