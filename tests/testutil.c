/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* testutil.c: the shared test library (see testutil.h). */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <check.h>
#include <math.h>
#include <gsl/gsl_rng.h>
#include <mpfr.h>

#include "core/error.h"
#include "core/pointset.h"
#include "core/rng.h"
#include "core/sched.h"
#include "testutil.h"
#include "verify/integrand.h"

int
aniso_test_run(Suite *s)
{
    SRunner *sr = srunner_create(s);
    int failed;

    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    /* MPFR keeps constant caches per thread; freeing them keeps valgrind
     * and the sanitizer build quiet about memory the suite did not leak. */
    mpfr_free_cache();
    return failed ? 1 : 0;
}

int
aniso_test_expensive(void)
{
    const char *level = getenv("ANISO_TEST_LEVEL");
    return level != NULL && strcmp(level, "expensive") == 0;
}

char *
testutil_write_temp(const char *text)
{
    char *path = strdup("/tmp/aniso-test-XXXXXX");
    FILE *fp;
    int fd;

    if (path == NULL)
        return NULL;
    fd = mkstemp(path);
    if (fd < 0) {
        free(path);
        return NULL;
    }
    fp = fdopen(fd, "w");
    if (fp == NULL) {
        close(fd);
        unlink(path);
        free(path);
        return NULL;
    }
    fputs(text, fp);
    if (fclose(fp) != 0) {
        unlink(path);
        free(path);
        return NULL;
    }
    return path;
}

void
testutil_remove(char *path)
{
    if (path) {
        unlink(path);
        free(path);
    }
}

aniso_pointset *
testutil_uniform_set(size_t n, size_t d, size_t R, uint64_t seed)
{
    aniso_pointset *ps = aniso_pointset_alloc(n, d, R);
    gsl_rng *r = aniso_rng_alloc(seed, 0);
    size_t i, k;

    ck_assert_ptr_nonnull(ps);
    ck_assert_ptr_nonnull(r);
    for (k = 0; k < R; k++) {
        double *x = aniso_pointset_data(ps, k);
        for (i = 0; i < n * d; i++)
            x[i] = gsl_rng_uniform(r);
    }
    gsl_rng_free(r);
    return ps;
}

aniso_integrand *
testutil_integrand(const char *name, const aniso_integrand_params *p)
{
    aniso_integrand *f = NULL;
    int st = aniso_integrand_alloc(name, p, &f);

    ck_assert_msg(st == 0, "alloc %s: %s", name, aniso_error_message());
    return f;
}

double
testutil_sinc(double t)
{
    return t == 0.0 ? 1.0 : sin(t) / t;
}

int
testutil_draw_item(void *ctx, size_t item, void *result)
{
    testutil_block *b = result;
    gsl_rng *r = aniso_rng_alloc(5, item);
    int i;

    (void) ctx;
    b->first = gsl_rng_get(r);
    for (i = 0; i < 1000; i++)
        b->sum += gsl_rng_uniform(r);
    b->nested = aniso_sched_in_item();
    gsl_rng_free(r);
    return 0;
}

int
testutil_outer_item(void *ctx, size_t item, void *result)
{
    testutil_block inner[5];
    double *sum = result;
    size_t k;

    (void) ctx;
    (void) item;
    if (aniso_sched_run(5, sizeof(testutil_block), testutil_draw_item, NULL, inner))
        return ANISO_EINTERNAL;
    for (k = 0; k < 5; k++)
        *sum += inner[k].sum;
    return 0;
}
