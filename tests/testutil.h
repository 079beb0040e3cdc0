/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* testutil.h: the shared test library (tests/testutil.c): one Check runner
 * for every suite, the expensive tier, temporary files, point sets and the
 * scheduler's test items. */
#ifndef ANISO_TESTUTIL_H
#define ANISO_TESTUTIL_H

#include <stddef.h>
#include <stdint.h>
/* The suites that make temporary files rely on these through this header. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <check.h>

#include "core/pointset.h"
#include "verify/integrand.h"

/* Run every test of suite `s` (CK_NORMAL output), free the runner and the
 * suite, release MPFR's caches, and return the process exit status: 0 when
 * every test passed, 1 otherwise.  main() of a suite is
 * `return aniso_test_run(make_suite());`. */
int aniso_test_run(Suite *s);

/* Nonzero when ANISO_TEST_LEVEL is "expensive" (`make check-expensive`):
 * long statistical tests run their slow cases only then.  A test program
 * that is expensive as a whole returns 77 (skip) when this is zero. */
int aniso_test_expensive(void);

/* Add test `tf` to `tc` only in the expensive tier; in the quick tier the
 * test is left out (Check has no per-test skip). */
#define aniso_test_add_expensive(tc, tf) \
    do { \
        if (aniso_test_expensive()) \
            tcase_add_test((tc), (tf)); \
    } while (0)

/* Write `text` to a fresh temporary file; return its path (malloc'd, the
 * caller frees it with testutil_remove), or NULL when it cannot be made. */
char *testutil_write_temp(const char *text);

/* Remove the file and free a path from testutil_write_temp(); NULL is a
 * no-op. */
void testutil_remove(char *path);

/* R realisations of n independent uniform points in [0,1)^d from one
 * aniso_rng stream seeded with `seed`, realisation after realisation.
 * Fails the running test when allocation fails.  The caller frees the set
 * with aniso_pointset_free. */
aniso_pointset *testutil_uniform_set(size_t n, size_t d, size_t R, uint64_t seed);

/* The integrand `name` with parameters p (NULL: defaults); fails the
 * running test with the library's message when it cannot be made.  The
 * caller frees it with aniso_integrand_free. */
aniso_integrand *testutil_integrand(const char *name, const aniso_integrand_params *p);

/* sin(t) / t, 1 at t = 0. */
double testutil_sinc(double t);

/* The result of testutil_draw_item: the stream's first word, the sum of
 * its next 1000 uniform draws, and aniso_sched_in_item() as the item saw
 * it.  `pad` makes the padding explicit, so memcmp of two blocks the
 * scheduler filled compares no indeterminate bytes. */
typedef struct {
    double sum;
    unsigned long first;
    int nested;
    int pad;
} testutil_block;

/* An aniso_sched item (result: a testutil_block, zeroed by the caller or
 * the scheduler) that depends only on its index: draws from the stream
 * (seed 5, item).  Shared by test_sched and test_sched_mpi, which compare
 * its blocks across thread and rank counts. */
int testutil_draw_item(void *ctx, size_t item, void *result);

/* An aniso_sched item (result: a double, zeroed) that runs its own five
 * testutil_draw_item items inside itself and adds their sums; nonzero when
 * that inner run fails. */
int testutil_outer_item(void *ctx, size_t item, void *result);

#endif
