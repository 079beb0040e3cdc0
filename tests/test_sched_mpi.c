/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_sched_mpi.c: the scheduler under MPI, run by test_sched_mpi.sh as
 * `mpirun -np K test_sched_mpi`.  Every rank checks that it holds every
 * block with the same bits as the items computed one by one in this
 * process, that the lowest failing item's status and message reach every
 * rank whichever rank ran it, that nested and parallel-region calls run
 * locally, and that only the root leaves a file.  Not a Check suite: Check
 * forks each test, and a forked child cannot use its parent's MPI (the
 * items come from the shared test library, testutil.c).
 * Each rank exits 0 only if all its checks passed; the root prints
 * "N passed, M failed". */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/error.h"
#include "core/outfile.h"
#include "core/sched.h"
#include "testutil.h"

static int pass, fail;

#define CHECK(cond, ...)                                                                      \
    do {                                                                                      \
        if (cond) {                                                                           \
            pass++;                                                                           \
        } else {                                                                              \
            fail++;                                                                           \
            fprintf(stderr, "rank %d: FAIL line %d: ", aniso_sched_rank(), __LINE__);         \
            fprintf(stderr, __VA_ARGS__);                                                     \
            fputc('\n', stderr);                                                              \
        }                                                                                     \
    } while (0)

/* Items 31 (rank 1 of 2, by the cyclic deal) and 70 (rank 0) fail. */
static int
fail_item(void *ctx, size_t item, void *result)
{
    (void) ctx;
    *(size_t *) result = item + 1;
    if (item == 70)
        return aniso_error(ANISO_EDOM, "item %zu failed", item);
    if (item == 31)
        return aniso_error(ANISO_EINVAL, "item %zu failed on rank %d", item,
                           aniso_sched_rank());
    return 0;
}

/* Large blocks, to exercise the packing of non-contiguous shares. */
enum { BIG = 3001 };
static int
big_item(void *ctx, size_t item, void *result)
{
    unsigned char *b = result;
    size_t i;

    (void) ctx;
    for (i = 0; i < BIG; i++)
        b[i] = (unsigned char) (item * 31 + i * 7);
    return 0;
}

static int
rank_item(void *ctx, size_t item, void *result)
{
    (void) ctx;
    (void) item;
    *(int *) result = aniso_sched_rank() + 1;
    return 0;
}

static int
noop_item(void *ctx, size_t item, void *result)
{
    (void) ctx;
    (void) item;
    (void) result;
    return 0;
}

static void
test_same_bits(void)
{
    enum { N = 97 };
    static testutil_block got[N], want[N];
    size_t k;
    int t;

    for (k = 0; k < N; k++)
        testutil_draw_item(NULL, k, &want[k]);
    for (t = 1; t <= 2; t++) {
#ifdef _OPENMP
        omp_set_num_threads(t);
#endif
        memset(got, 0xAB, sizeof got);
        CHECK(aniso_sched_run(N, sizeof(testutil_block), testutil_draw_item, NULL, got) == 0,
              "run failed: %s", aniso_error_message());
        for (k = 0; k < N; k++) {
            CHECK(got[k].sum == want[k].sum && got[k].first == want[k].first,
                  "item %zu differs (threads %d)", k, t);
            CHECK(got[k].nested == 1, "item %zu was not marked as in an item", k);
        }
    }
    CHECK(aniso_sched_in_item() == 0, "in_item leaked out of the run");
}

static void
test_deal(void)
{
    enum { N = 10 };
    int who[N], ranks = aniso_sched_size();
    size_t k;

    CHECK(aniso_sched_run(N, sizeof(int), rank_item, NULL, who) == 0, "run failed");
    /* the cyclic deal: item k on rank k mod size, every rank has all */
    for (k = 0; k < N; k++)
        CHECK(who[k] == (int) (k % (size_t) ranks) + 1, "item %zu ran on rank %d, not %d", k,
              who[k] - 1, (int) (k % (size_t) ranks));
    /* fewer items than ranks, and items with no result */
    CHECK(aniso_sched_run(1, sizeof(int), rank_item, NULL, who) == 0 && who[0] == 1,
          "one item: ran on rank %d", who[0] - 1);
    CHECK(aniso_sched_run(5, 0, noop_item, NULL, NULL) == 0, "items without results failed");
}

static void
test_big_blocks(void)
{
    enum { N = 7 };
    unsigned char *got = malloc((size_t) N * BIG), *want = malloc((size_t) N * BIG);
    size_t k;

    if (!got || !want) {
        CHECK(0, "out of memory");
        free(got);
        free(want);
        return;
    }
    for (k = 0; k < N; k++)
        big_item(NULL, k, want + k * BIG);
    CHECK(aniso_sched_run(N, BIG, big_item, NULL, got) == 0, "run failed");
    CHECK(memcmp(got, want, (size_t) N * BIG) == 0, "large blocks differ");
    free(got);
    free(want);
}

static void
test_lowest_failure(void)
{
    size_t res[100];
    int st, t;
    char want[80];

    /* item 31 ran on rank 31 mod size */
    snprintf(want, sizeof want, "item 31 failed on rank %d", 31 % aniso_sched_size());
    for (t = 1; t <= 2; t++) {
#ifdef _OPENMP
        omp_set_num_threads(t);
#endif
        st = aniso_sched_run(100, sizeof(size_t), fail_item, NULL, res);
        CHECK(st == ANISO_EINVAL, "status %d, not EINVAL", st);
        CHECK(strcmp(aniso_error_message(), want) == 0, "message '%s', not '%s'",
              aniso_error_message(), want);
        /* blocks of items that did not fail are still filled, every rank's */
        CHECK(res[0] == 1 && res[99] == 100 && res[31] == 32 && res[33] == 34,
              "blocks not gathered after a failure");
    }
}

static void
test_nested(void)
{
    double sums[8];
    testutil_block top[5];
    double want = 0;
    size_t k;

    CHECK(aniso_sched_run(8, sizeof(double), testutil_outer_item, NULL, sums) == 0,
          "nested run failed");
    CHECK(aniso_sched_run(5, sizeof(testutil_block), testutil_draw_item, NULL, top) == 0,
          "run failed");
    for (k = 0; k < 5; k++)
        want += top[k].sum;
    for (k = 0; k < 8; k++)
        CHECK(sums[k] == want, "nested item %zu differs", k);
}

/* Called from inside a parallel region by every thread at once: the calls
 * cannot all join one collective, so each runs locally. */
static void
test_parallel_region(void)
{
    int bad = 0;

#ifdef _OPENMP
    omp_set_num_threads(2);
#endif
#pragma omp parallel reduction(+ : bad)
    {
        testutil_block b[6], w;
        size_t k;
        if (aniso_sched_run(6, sizeof(testutil_block), testutil_draw_item, NULL, b))
            bad++;
        for (k = 0; k < 6; k++) {
            memset(&w, 0, sizeof w);
            testutil_draw_item(NULL, k, &w);
            if (b[k].sum != w.sum)
                bad++;
        }
    }
    CHECK(bad == 0, "%d mismatches in calls from a parallel region", bad);
}

/* ---- aniso_sched_run_bytes under MPI ---------------------------------------------------- */

/* Item k: 3k + k % 5 bytes that depend on k alone (none for item 0), and
 * the rank that made them as the first byte. */
static int
bytes_item(void *ctx, size_t item, void **buf, size_t *len)
{
    unsigned char *b;
    size_t i, n = 3 * item + item % 5;

    (void) ctx;
    if (!n)
        return 0;
    if (!(b = malloc(n)))
        return ANISO_ENOMEM;
    for (i = 0; i < n; i++)
        b[i] = (unsigned char) (item * 131 + i * 7);
    b[0] = (unsigned char) aniso_sched_rank();
    *buf = b;
    *len = n;
    return 0;
}

/* Every rank holds every item's bytes; who[k] the rank that made item k. */
static int
bytes_ok(void **bufs, const size_t *lens, size_t count, int *who)
{
    size_t k, i, n;
    int ok = 1;

    for (k = 0; k < count; k++) {
        n = 3 * k + k % 5;
        ok &= lens[k] == n && (bufs[k] == NULL) == (n == 0);
        for (i = 1; ok && i < n; i++)
            ok &= ((unsigned char *) bufs[k])[i] == (unsigned char) (k * 131 + i * 7);
        who[k] = ok && n ? ((unsigned char *) bufs[k])[0] : -1;
    }
    return ok;
}

/* Costs 1, 2, .., n (the dynamic deal takes them costliest first). */
static const double *
cost_ramp(double *cost, size_t n)
{
    size_t k;

    for (k = 0; k < n; k++)
        cost[k] = (double) (k + 1);
    return cost;
}

/* Run n <= 32 bytes_item items (with costs or NULL) and check that every
 * rank holds their bytes; who[k] gets the rank that made item k.  The
 * buffers are freed. */
static void
run_checked(size_t n, const double *cost, int *who, const char *what, int threads)
{
    void *bufs[32];
    size_t lens[32], k;
    int st;

#ifdef _OPENMP
    omp_set_num_threads(threads);
#endif
    st = aniso_sched_run_bytes(n, bytes_item, NULL, cost, bufs, lens);
    CHECK(st == 0, "%s, threads %d: %s", what, threads, aniso_error_message());
    if (st)
        return;
    CHECK(bytes_ok(bufs, lens, n, who), "bytes differ (%s, threads %d)", what, threads);
    for (k = 0; k < n; k++)
        free(bufs[k]);
}

static void
test_bytes(void)
{
    enum { N = 23 };
    size_t k, K = (size_t) aniso_sched_size();
    double cost[N], load[2] = { 0, 0 };
    int who[N], t;

    /* the dynamic deal (the default): the same bytes, each item from some rank */
    for (t = 1; t <= 2; t++) {
        run_checked(N, NULL, who, "dynamic deal", t);
        for (k = 1; k < N; k++)
            CHECK(who[k] >= 0 && who[k] < (int) K, "item %zu ran on rank %d", k, who[k]);
        run_checked(10, cost_ramp(cost, 10), who, "dynamic deal, costs", t);
    }
    setenv("ANISO_SCHED_DEAL", "static", 1);
    for (t = 1; t <= 2; t++) {
        run_checked(N, NULL, who, "snake deal", t);
        /* the snake deal: 0, 1, .., K-1, K-1, .., 0, ... */
        for (k = 1; k < N; k++) {
            size_t want = (k / K) % 2 ? K - 1 - k % K : k % K;
            CHECK(who[k] == (int) want, "item %zu ran on rank %d, not %zu", k, who[k], want);
        }
    }
    /* a cost hint: with 2 ranks, item 0 (cost 10) alone on rank 0 and the
     * nine others (cost 1 each) on rank 1 */
    for (k = 0; k < N; k++)
        cost[k] = k == 0 ? 10.0 : k < 10 ? 1.0 : 0.0;
    run_checked(10, cost, who, "cost hint", 2);
    for (k = 1; k < 10; k++)
        if (who[k] >= 0 && who[k] < 2)
            load[who[k]] += cost[k];
    if (K == 2)
        CHECK(load[0] == 0.0 && load[1] == 9.0, "cost hint: loads %g and %g", load[0], load[1]);
    /* in pieces: a gather of at most 50 bytes per rank at a time */
    setenv("ANISO_SCHED_PIECE", "50", 1);
    run_checked(N, NULL, who, "in pieces", 2);
    unsetenv("ANISO_SCHED_PIECE");
    unsetenv("ANISO_SCHED_DEAL");
}

/* Item 0 sleeps 1 s, items 1..9 take 10 ms: under the dynamic deal the
 * rank that runs item 0 is still busy with it when the other has taken
 * every short item, so with 2 ranks of one thread the other rank runs all
 * 9 (it needs 90 ms for them); the test asks for at least 7, which fails
 * only if that rank is held up for some 800 ms.  The static (snake) deal
 * gives it 5 of the 9 whatever the costs, and fails the test. */
static int
sleepy_item(void *ctx, size_t item, void **buf, size_t *len)
{
    struct timespec ts;

    ts.tv_sec = item == 0 ? 1 : 0;
    ts.tv_nsec = item == 0 ? 0 : 10000000L;
    nanosleep(&ts, NULL);
    return bytes_item(ctx, item + 1, buf, len);
}

/* The dynamic deal, by default (the ranks of a test share one machine)
 * and when asked for (ANISO_SCHED_DEAL=dynamic, as on a cluster). */
static void
test_bytes_dynamic(void)
{
    static const char *const deal[2] = { NULL, "dynamic" };
    void *bufs[10];
    size_t lens[10], k, other;
    int r0, d;

#ifdef _OPENMP
    omp_set_num_threads(1);
#endif
    for (d = 0; d < 2; d++) {
        if (deal[d])
            setenv("ANISO_SCHED_DEAL", deal[d], 1);
        CHECK(aniso_sched_run_bytes(10, sleepy_item, NULL, NULL, bufs, lens) == 0, "run: %s",
              aniso_error_message());
        unsetenv("ANISO_SCHED_DEAL");
        for (k = 0; k < 10; k++)
            CHECK(lens[k] == 3 * (k + 1) + (k + 1) % 5 && bufs[k], "item %zu: %zu bytes", k,
                  lens[k]);
        if (aniso_sched_size() == 2 && bufs[0]) {
            r0 = ((unsigned char *) bufs[0])[0];
            for (k = 1, other = 0; k < 10; k++)
                other += bufs[k] && ((unsigned char *) bufs[k])[0] != r0;
            CHECK(other >= 7, "%s deal: the rank without the long item ran %zu of the 9 short "
                  "ones", deal[d] ? deal[d] : "default", other);
        }
        for (k = 0; k < 10; k++)
            free(bufs[k]);
    }
}

/* Items 5 (rank 1 of 2 in the snake deal) and 8 (rank 0) fail. */
static int
bytes_fail_item(void *ctx, size_t item, void **buf, size_t *len)
{
    int st = bytes_item(ctx, item, buf, len);
    if (!st && item == 8)
        return aniso_error(ANISO_EDOM, "item %zu failed", item);
    if (!st && item == 5)
        return aniso_error(ANISO_EINVAL, "item %zu failed on rank %d", item,
                           aniso_sched_rank());
    return st;
}

static void
test_bytes_failure(void)
{
    void *bufs[12];
    size_t lens[12], k;
    char want[80];
    int st, none = 1;

    /* the dynamic deal: whichever rank ran item 5 */
    st = aniso_sched_run_bytes(12, bytes_fail_item, NULL, NULL, bufs, lens);
    CHECK(st == ANISO_EINVAL, "status %d, not EINVAL", st);
    CHECK(strncmp(aniso_error_message(), "item 5 failed on rank ", 22) == 0,
          "message '%s'", aniso_error_message());
    for (k = 0; k < 12; k++)
        none &= bufs[k] == NULL && lens[k] == 0;
    CHECK(none, "buffers returned after a failure (dynamic deal)");
    /* the static deal: item 5 on rank 1 */
    setenv("ANISO_SCHED_DEAL", "static", 1);
    snprintf(want, sizeof want, "item 5 failed on rank %d", aniso_sched_size() > 1 ? 1 : 0);
    st = aniso_sched_run_bytes(12, bytes_fail_item, NULL, NULL, bufs, lens);
    unsetenv("ANISO_SCHED_DEAL");
    CHECK(st == ANISO_EINVAL, "status %d, not EINVAL", st);
    CHECK(strcmp(aniso_error_message(), want) == 0, "message '%s', not '%s'",
          aniso_error_message(), want);
    for (k = 0; k < 12; k++)
        none &= bufs[k] == NULL && lens[k] == 0;
    CHECK(none, "buffers returned after a failure");
}

/* Every rank writes the same file; only the root's lands. */
static void
test_root_writes(const char *dir)
{
    char path[4096], line[64];
    aniso_outfile *f;
    int dummy[2];
    FILE *fp;

    snprintf(path, sizeof path, "%s/shared.txt", dir);
    CHECK(aniso_outfile_open(path, &f) == 0, "open %s: %s", path, aniso_error_message());
    fprintf(aniso_outfile_stream(f), "rank %d\n", aniso_sched_rank());
    CHECK(aniso_outfile_commit(f) == 0, "commit: %s", aniso_error_message());
    /* a run is a collective: past it, every rank has committed */
    aniso_sched_run(2, sizeof(int), rank_item, NULL, dummy);
    if (aniso_sched_is_root()) {
        fp = fopen(path, "r");
        CHECK(fp && fgets(line, sizeof line, fp) && strcmp(line, "rank 0\n") == 0
                  && !fgets(line, sizeof line, fp),
              "%s does not hold exactly the root's line", path);
        if (fp)
            fclose(fp);
    }
}

int
main(int argc, char **argv)
{
    int expect;
    const char *env = getenv("TEST_SCHED_MPI_RANKS");

    if (aniso_sched_init(&argc, &argv)) {
        fprintf(stderr, "aniso_sched_init: %s\n", aniso_error_message());
        return 1;
    }
    CHECK(aniso_sched_have_mpi() == 1, "built without MPI");
    expect = env ? atoi(env) : 0;
    CHECK(!expect || aniso_sched_size() == expect, "%d ranks, expected %d", aniso_sched_size(),
          expect);
    CHECK(aniso_sched_is_root() == (aniso_sched_rank() == 0), "is_root disagrees with rank");
    CHECK(aniso_sched_init(&argc, &argv) == 0, "a second init failed");
    test_same_bits();
    test_deal();
    test_big_blocks();
    test_lowest_failure();
    test_nested();
    test_parallel_region();
    test_bytes();
    test_bytes_failure();
    test_bytes_dynamic();
    if (argc > 1)
        test_root_writes(argv[1]);
    if (aniso_sched_is_root())
        printf("test_sched_mpi (%d ranks): %d passed, %d failed\n", aniso_sched_size(), pass,
               fail);
    fflush(stdout);
    /* A failed check is this rank's own result: end normally and let the
     * exit status tell mpirun. */
    aniso_sched_finalize(0);
    return fail ? 1 : 0;
}
