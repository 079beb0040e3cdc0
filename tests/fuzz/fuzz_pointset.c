/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* fuzz_pointset.c: libFuzzer harness for the point-file reader.
 *
 * The input is a point file; every outcome but a crash, a leak or undefined
 * behaviour is fine.  The first byte chooses the read options (wrap, an
 * expected dimension, a column selection) so that those paths are fuzzed
 * too. */
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>

#include "core/error.h"
#include "core/pointset.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const size_t cols[2] = { 2, 3 };
    aniso_read_options opt = { 0, 0, NULL, 0 };
    aniso_pointset *ps = NULL;
    FILE *fp;

    if (size > 0) {
        opt.wrap = data[0] & 1;
        opt.expect_dim = (data[0] >> 1) & 3;
        if (data[0] & 8) {
            opt.columns = cols;
            opt.ncolumns = (data[0] & 16) ? 2 : 1;
        }
        data++;
        size--;
    }
    fp = fmemopen(size ? (void *) data : (void *) "", size, "r");
    if (!fp)
        return 0;
    if (aniso_pointset_read_stream(fp, "fuzz", &opt, &ps) == ANISO_SUCCESS) {
        /* What the reader accepts must be a valid set. */
        if (aniso_pointset_validate(ps) != ANISO_SUCCESS)
            abort();
        aniso_pointset_free(ps);
    }
    fclose(fp);
    return 0;
}
