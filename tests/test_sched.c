/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_sched.c: work items give the same bits whatever the thread count,
 * the lowest failing item's error wins, nested calls run serially. */
#include <config.h>

#include <check.h>
#ifdef _OPENMP
#include <omp.h>
#else
#define omp_set_num_threads(t) ((void) (t))
#endif
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/error.h"
#include "core/sched.h"
#include "testutil.h"

START_TEST(test_same_bits_any_threads)
{
    enum { N = 97 };
    static testutil_block one[N], two[N];
    size_t k;

    omp_set_num_threads(1);
    ck_assert_int_eq(aniso_sched_run(N, sizeof(testutil_block), testutil_draw_item, NULL, one),
                     0);
    omp_set_num_threads(2);
    ck_assert_int_eq(aniso_sched_run(N, sizeof(testutil_block), testutil_draw_item, NULL, two),
                     0);
    ck_assert(memcmp(one, two, sizeof one) == 0);
    for (k = 0; k < N; k++)
        ck_assert_int_eq(one[k].nested, 1);
    ck_assert_int_eq(aniso_sched_in_item(), 0);
}
END_TEST

/* Items 30 and 70 fail; the message must be item 30's on every schedule. */
static int
fail_item(void *ctx, size_t item, void *result)
{
    (void) ctx;
    *(size_t *) result = item + 1;
    if (item == 70)
        return aniso_error(ANISO_EDOM, "item %zu failed", item);
    if (item == 30)
        return aniso_error(ANISO_EINVAL, "item %zu failed", item);
    return 0;
}

START_TEST(test_lowest_failure_wins)
{
    size_t res[100];
    int t;

    for (t = 1; t <= 2; t++) {
        omp_set_num_threads(t);
        ck_assert_int_eq(aniso_sched_run(100, sizeof(size_t), fail_item, NULL, res),
                         ANISO_EINVAL);
        ck_assert_str_eq(aniso_error_message(), "item 30 failed");
        /* Items that did not fail still filled their blocks. */
        ck_assert_uint_eq(res[99], 100);
        ck_assert_uint_eq(res[0], 1);
    }
}
END_TEST

START_TEST(test_nested_serial)
{
    double sums[8];
    testutil_block top[5];
    double want = 0;
    size_t k;

    omp_set_num_threads(2);
    ck_assert_int_eq(aniso_sched_run(8, sizeof(double), testutil_outer_item, NULL, sums), 0);
    ck_assert_int_eq(aniso_sched_run(5, sizeof(testutil_block), testutil_draw_item, NULL, top),
                     0);
    for (k = 0; k < 5; k++)
        want += top[k].sum;
    for (k = 0; k < 8; k++)
        ck_assert(sums[k] == want);
}
END_TEST

START_TEST(test_single_process_defaults)
{
    ck_assert_int_eq(aniso_sched_init(NULL, NULL), 0);
    ck_assert_int_eq(aniso_sched_size() >= 1, 1);
    ck_assert_int_eq(aniso_sched_is_root(), aniso_sched_rank() == 0);
    ck_assert_int_eq(aniso_sched_run(0, 8, testutil_draw_item, NULL, NULL), 0);
    ck_assert_int_ne(aniso_sched_run(3, 8, NULL, NULL, NULL), 0);
}
END_TEST

/* ---- aniso_sched_run_bytes -------------------------------------------------------------- */

/* Item k's result: 3k bytes (none for item 0) that depend on k alone. */
static int
bytes_item(void *ctx, size_t item, void **buf, size_t *len)
{
    unsigned char *b;
    size_t i, n = 3 * item;

    (void) ctx;
    if (!n)
        return 0;
    if (!(b = malloc(n)))
        return ANISO_ENOMEM;
    for (i = 0; i < n; i++)
        b[i] = (unsigned char) (item * 131 + i * 7);
    *buf = b;
    *len = n;
    return 0;
}

static void
check_bytes(void **bufs, const size_t *lens, size_t count)
{
    size_t k, i;

    for (k = 0; k < count; k++) {
        ck_assert_uint_eq(lens[k], 3 * k);
        ck_assert((bufs[k] == NULL) == (k == 0));
        for (i = 0; i < lens[k]; i++)
            ck_assert_uint_eq(((unsigned char *) bufs[k])[i], (unsigned char) (k * 131 + i * 7));
    }
}

static void
free_all(void **bufs, size_t count)
{
    size_t k;
    for (k = 0; k < count; k++)
        free(bufs[k]);
}

START_TEST(test_bytes_any_threads)
{
    enum { N = 41 };
    void *bufs[N];
    size_t lens[N], k;
    double cost[N];
    int t;

    for (k = 0; k < N; k++)
        cost[k] = (double) (N - k);
    for (t = 1; t <= 2; t++) {
        omp_set_num_threads(t);
        ck_assert_int_eq(aniso_sched_run_bytes(N, bytes_item, NULL, NULL, bufs, lens), 0);
        check_bytes(bufs, lens, N);
        free_all(bufs, N);
        /* a cost hint changes where items run, never what they give */
        ck_assert_int_eq(aniso_sched_run_bytes(N, bytes_item, NULL, cost, bufs, lens), 0);
        check_bytes(bufs, lens, N);
        free_all(bufs, N);
    }
    ck_assert_int_eq(aniso_sched_in_item(), 0);
    ck_assert_int_eq(aniso_sched_run_bytes(0, bytes_item, NULL, NULL, NULL, NULL), 0);
    ck_assert_int_eq(aniso_sched_run_bytes(3, NULL, NULL, NULL, bufs, lens), ANISO_EINVAL);
}
END_TEST

/* Items 30 and 70 fail (30 after setting a buffer, which must not leak
 * or be returned). */
static int
bytes_fail_item(void *ctx, size_t item, void **buf, size_t *len)
{
    int st = bytes_item(ctx, item, buf, len);
    if (st)
        return st;
    if (item == 70)
        return aniso_error(ANISO_EDOM, "item %zu failed", item);
    if (item == 30)
        return aniso_error(ANISO_EINVAL, "item %zu failed", item);
    return 0;
}

START_TEST(test_bytes_lowest_failure)
{
    void *bufs[100];
    size_t lens[100], k;
    int t;

    for (t = 1; t <= 2; t++) {
        omp_set_num_threads(t);
        ck_assert_int_eq(aniso_sched_run_bytes(100, bytes_fail_item, NULL, NULL, bufs, lens),
                         ANISO_EINVAL);
        ck_assert_str_eq(aniso_error_message(), "item 30 failed");
        /* on failure no buffer is returned */
        for (k = 0; k < 100; k++) {
            ck_assert_ptr_null(bufs[k]);
            ck_assert_uint_eq(lens[k], 0);
        }
    }
}
END_TEST

/* An item of aniso_sched_run that makes a bytes call: it runs inside the
 * item, serially, and gives what a top-level call gives. */
static int
outer_bytes_item(void *ctx, size_t item, void *result)
{
    void *bufs[6];
    size_t lens[6], k, *total = result;

    (void) ctx;
    (void) item;
    if (aniso_sched_run_bytes(6, bytes_item, NULL, NULL, bufs, lens))
        return 1;
    for (k = 0; k < 6; k++)
        *total += lens[k] + (bufs[k] ? ((unsigned char *) bufs[k])[lens[k] - 1] : 0);
    free_all(bufs, 6);
    return 0;
}

/* ANISO_SCHED_TRACE: one line per top-level call (the nested calls of an
 * item are in its time), with the call's items and bytes, and the same
 * results as without it. */
START_TEST(test_trace)
{
    char path[] = "/tmp/aniso-trace-XXXXXX", kind[16], line[256];
    double sums[8], want[8], sum, max, wall;
    size_t items, bytes, n = 0, k;
    int fd = mkstemp(path), rank;
    FILE *f;

    ck_assert_int_ge(fd, 0);
    close(fd);
    omp_set_num_threads(2);
    ck_assert_int_eq(aniso_sched_run(8, sizeof(double), testutil_outer_item, NULL, want), 0);
    setenv("ANISO_SCHED_TRACE", path, 1);
    ck_assert_int_eq(aniso_sched_run(8, sizeof(double), testutil_outer_item, NULL, sums), 0);
    unsetenv("ANISO_SCHED_TRACE");
    for (k = 0; k < 8; k++)
        ck_assert(sums[k] == want[k]);
    ck_assert_ptr_nonnull(f = fopen(path, "r"));
    while (fgets(line, sizeof line, f)) {
        n++;
        ck_assert_int_eq(sscanf(line, "%d\t%15s\t%zu\t%zu\t%lf\t%lf\t%lf", &rank, kind, &items,
                                &bytes, &sum, &max, &wall), 7);
        ck_assert_int_eq(rank, 0);
        ck_assert_str_eq(kind, "run");
        ck_assert_uint_eq(items, 8);
        ck_assert_uint_eq(bytes, 8 * sizeof(double));
        ck_assert(sum >= max && max >= 0.0 && wall >= max);
    }
    fclose(f);
    unlink(path);
    ck_assert_uint_eq(n, 1);
}
END_TEST

START_TEST(test_bytes_nested)
{
    size_t totals[4], want = 0, k;
    void *bufs[6];
    size_t lens[6];

    omp_set_num_threads(2);
    ck_assert_int_eq(aniso_sched_run(4, sizeof(size_t), outer_bytes_item, NULL, totals), 0);
    ck_assert_int_eq(aniso_sched_run_bytes(6, bytes_item, NULL, NULL, bufs, lens), 0);
    for (k = 0; k < 6; k++)
        want += lens[k] + (bufs[k] ? ((unsigned char *) bufs[k])[lens[k] - 1] : 0);
    free_all(bufs, 6);
    for (k = 0; k < 4; k++)
        ck_assert_uint_eq(totals[k], want);
}
END_TEST

int
main(void)
{
    Suite *s = suite_create("sched");
    TCase *tc = tcase_create("core");

    tcase_add_test(tc, test_same_bits_any_threads);
    tcase_add_test(tc, test_lowest_failure_wins);
    tcase_add_test(tc, test_nested_serial);
    tcase_add_test(tc, test_single_process_defaults);
    tcase_add_test(tc, test_bytes_any_threads);
    tcase_add_test(tc, test_bytes_lowest_failure);
    tcase_add_test(tc, test_bytes_nested);
    tcase_add_test(tc, test_trace);
    suite_add_tcase(s, tc);
    return aniso_test_run(s);
}
