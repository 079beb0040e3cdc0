/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_exec_plan.c: aniso_sampler_plan on an exec: sampler with {count}
 * (issue 22): the program is started exactly as often as the plan says
 * (counted by the program itself, tests/counting-sampler.sh), the sets are
 * the same bits as without a plan, for one worker or several, the memory
 * limit cuts a batch where an eighth of it is full, a failed run is the
 * failure of the request that needs it, and freeing the sampler stops
 * programs nobody will read.  Counts of work only, never wall time. */
#include <config.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <check.h>
#include "core/error.h"
#include "core/pointset.h"
#include "samplers/sampler.h"
#include "testutil.h"

/* Lines in the program's log: one per run. */
static size_t
log_lines(const char *path)
{
    FILE *fp = fopen(path, "r");
    size_t lines = 0;
    int c;
    if (!fp)
        return 0;
    while ((c = getc(fp)) != EOF)
        lines += c == '\n';
    fclose(fp);
    return lines;
}

static aniso_sampler *
counting(const char *log, size_t jobs)
{
    char spec[4096];
    aniso_sampler *s = NULL;
    snprintf(spec, sizeof spec, "exec:%s/counting-sampler.sh {n} {seed} {realization} %s {count}",
             TEST_SRCDIR, log);
    ck_assert_int_eq(aniso_sampler_alloc(spec, 2, &s), ANISO_SUCCESS);
    aniso_sampler_set_jobs(s, jobs);
    return s;
}

/* The requests of a small verify: a profile sweep's 8 sets at 4096, 1024
 * and 256, then a variance sweep's 16 at 16, 256 and 4096. */
static const size_t req_n[] = { 4096, 1024, 256, 16, 256, 4096 };
static const size_t req_c[] = { 8, 8, 8, 16, 16, 16 };
#define NREQ (sizeof req_n / sizeof req_n[0])

/* The requests made in order; each set compared with the unplanned
 * sampler's (the same bits: realisation r depends only on (seed, r)). */
static void
make_requests(aniso_sampler *s, aniso_sampler *ref)
{
    size_t i;
    for (i = 0; i < NREQ; i++) {
        aniso_pointset *a = NULL, *b = NULL;
        ck_assert_int_eq(aniso_sampler_generate(s, req_n[i], req_c[i], 7, &a), ANISO_SUCCESS);
        ck_assert_int_eq(aniso_sampler_generate(ref, req_n[i], req_c[i], 7, &b), ANISO_SUCCESS);
        ck_assert(memcmp(aniso_pointset_const_data(a, 0), aniso_pointset_const_data(b, 0),
                         req_n[i] * 2 * req_c[i] * sizeof(double)) == 0);
        aniso_pointset_free(a);
        aniso_pointset_free(b);
    }
}

/* Within the default memory limit (half the machine, at least hundreds
 * of MiB on any test machine: the largest batch here is 16 x 4096 x 2
 * doubles = 1 MiB) every request adds one run for what the requests
 * before it at that N did not cover: [0,8) at 4096, 1024, 256, [0,16)
 * at 16, [8,16) at 256 and 4096: 6 runs, whatever the jobs count. */
START_TEST(test_plan_runs)
{
    char log[2048], ref_log[2100];
    aniso_sampler *s, *ref;
    size_t runs = 99;
    snprintf(log, sizeof log, "%s/plan-runs-%d-%d.log", TEST_BUILDDIR, (int) getpid(), _i);
    snprintf(ref_log, sizeof ref_log, "%s.ref", log);
    remove(log);
    s = counting(log, (size_t) _i + 1);
    ref = counting(ref_log, 1);
    ck_assert_int_eq(aniso_sampler_plan(s, 7, req_n, req_c, NREQ, &runs), ANISO_SUCCESS);
    ck_assert_uint_eq(runs, 6);
    make_requests(s, ref);
    ck_assert_uint_eq(log_lines(log), runs);
    /* Asked again, nothing is missing: no new run. */
    ck_assert_int_eq(aniso_sampler_plan(s, 7, req_n, req_c, NREQ, &runs), ANISO_SUCCESS);
    ck_assert_uint_eq(runs, 0);
    aniso_sampler_free(s);
    aniso_sampler_free(ref);
    ck_assert_uint_eq(log_lines(log), 6);
    remove(log);
    remove(ref_log);
}
END_TEST

/* A memory limit of 1 MiB: a planned batch holds at most an eighth of it,
 * 128 KiB, i.e. 131072 / (n * 2 * 8) sets: 2 at N = 4096, 8 at 1024, 32 at
 * 256.  So [0,8) at 4096 takes 4 runs, [8,16) 4 more, the rest one each:
 * 12.  The batches in flight and unread keep to a quarter (256 KiB): the
 * workers wait for the requests to read theirs, the requests ask for
 * theirs first, and all of it finishes (a deadlock would hang the test). */
START_TEST(test_plan_memory)
{
    char log[2048], ref_log[2100];
    aniso_sampler *s, *ref;
    size_t runs = 0, limit = aniso_memory_limit();
    snprintf(log, sizeof log, "%s/plan-mem-%d-%d.log", TEST_BUILDDIR, (int) getpid(), _i);
    snprintf(ref_log, sizeof ref_log, "%s.ref", log);
    remove(log);
    aniso_memory_set_limit((size_t) 1 << 20);
    s = counting(log, (size_t) _i + 1);
    ref = counting(ref_log, 1);
    ck_assert_int_eq(aniso_sampler_plan(s, 7, req_n, req_c, NREQ, &runs), ANISO_SUCCESS);
    ck_assert_uint_eq(runs, 12);
    make_requests(s, ref);
    ck_assert_uint_eq(log_lines(log), 12);
    aniso_sampler_free(s);
    aniso_sampler_free(ref);
    aniso_memory_set_limit(limit);
    remove(log);
    remove(ref_log);
}
END_TEST

/* A planned run that fails is the error of the request needing it, with
 * the program's status in the message; other samplers plan nothing. */
START_TEST(test_plan_failure)
{
    aniso_sampler *s = NULL;
    aniso_pointset *ps = NULL;
    size_t runs = 0;
    ck_assert_int_eq(aniso_sampler_alloc("exec:sh -c 'exit 5' {count}", 2, &s), ANISO_SUCCESS);
    ck_assert_int_eq(aniso_sampler_plan(s, 1, req_n, req_c, NREQ, &runs), ANISO_SUCCESS);
    ck_assert_uint_eq(runs, 6);
    ck_assert_int_ne(aniso_sampler_generate(s, 4096, 8, 1, &ps), ANISO_SUCCESS);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "exited with status 5"));
    aniso_error_clear();
    aniso_sampler_free(s);
    ck_assert_int_eq(aniso_sampler_alloc("jitter", 2, &s), ANISO_SUCCESS);
    ck_assert_int_eq(aniso_sampler_plan(s, 1, req_n, req_c, NREQ, &runs), ANISO_SUCCESS);
    ck_assert_uint_eq(runs, 0);
    aniso_sampler_free(s);
}
END_TEST

/* Freed before anything is read: the programs (which would sleep 600 s,
 * far past Check's limit) are stopped, and free returns. */
START_TEST(test_plan_cancel)
{
    aniso_sampler *s = NULL;
    size_t runs = 0;
    ck_assert_int_eq(aniso_sampler_alloc("exec:sh -c 'exec sleep 600' {count}", 2, &s),
                     ANISO_SUCCESS);
    aniso_sampler_set_jobs(s, 2);
    ck_assert_int_eq(aniso_sampler_plan(s, 1, req_n, req_c, NREQ, &runs), ANISO_SUCCESS);
    ck_assert_uint_eq(runs, 6);
    aniso_sampler_free(s);
}
END_TEST

static Suite *
plan_suite(void)
{
    Suite *s = suite_create("exec_plan");
    TCase *tc = tcase_create("plan");
    /* _i + 1 workers: 1 and 2 */
    tcase_add_loop_test(tc, test_plan_runs, 0, 2);
    tcase_add_loop_test(tc, test_plan_memory, 0, 2);
    tcase_add_test(tc, test_plan_failure);
    tcase_add_test(tc, test_plan_cancel);
    suite_add_tcase(s, tc);
    return s;
}

int
main(void)
{
    return aniso_test_run(plan_suite());
}
