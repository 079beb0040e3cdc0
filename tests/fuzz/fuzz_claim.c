/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* fuzz_claim.c: libFuzzer harness for the claim-file parser
 * (aniso_prove_text, public in theory/prove.h).
 *
 * aniso_prove_text parses and then checks the steps, so the harness keeps
 * inputs to what the parser is for: no exec: or plugin: (they run code),
 * and small files (a few steps; checking big ones is slow, not a bug). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "theory/prove.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    aniso_prove_table *t;
    char *text;

    if (size > 4096)
        return 0;
    text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    if (strlen(text) != size || strstr(text, "exec:") || strstr(text, "plugin:")) {
        free(text);
        return 0;
    }
    t = aniso_prove_table_alloc();
    if (t) {
        (void) aniso_prove_text(t, "fuzz.claim", text);
        aniso_prove_table_free(t);
    }
    free(text);
    return 0;
}
