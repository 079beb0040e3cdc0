/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* sampler.c: the registry, sampler instances and threaded generation
 * (see sampler.h). */
#include <config.h>

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "../core/error.h"
#include "../core/exec.h"
#include "../core/lock.h"
#include "sampler.h"
#include "samplers.h"

static const aniso_sampler_type *const registry[] = {
    &aniso_sampler_random,
    &aniso_sampler_regular,
    &aniso_sampler_jitter,
    &aniso_sampler_nrooks,
    &aniso_sampler_multijitter,
    &aniso_sampler_cmj,
    &aniso_sampler_sobol,
    &aniso_sampler_sobol_owen,
    &aniso_sampler_halton,
    &aniso_sampler_halton_scrambled,
    &aniso_sampler_stratified4d,
    &aniso_sampler_stratified2d,
    &aniso_sampler_multijitter_shuffled,
    &aniso_sampler_cmj_shuffled,
    &aniso_sampler_pmj02,
    &aniso_sampler_poisson_disk,
    &aniso_sampler_rank1,
    &aniso_sampler_rank1_unshifted,
    &aniso_sampler_r2,
    NULL
};

const aniso_sampler_type *const *
aniso_sampler_types(void)
{
    return registry;
}

const aniso_sampler_type *
aniso_sampler_type_lookup(const char *name)
{
    size_t i;
    for (i = 0; registry[i]; i++)
        if (strcmp(registry[i]->name, name) == 0)
            return registry[i];
    return NULL;
}

struct aniso_sampler {
    const aniso_sampler_type *type; /* NULL for exec: and point files */
    char *spec;
    size_t d;
    aniso_exec *exec;
    aniso_pointset **sets;          /* point files, one per N (owned) */
    size_t nsets;
    int rule_set;                   /* the user restricted N to `rule` */
    aniso_n_rule rule;
    size_t *n_list;                 /* ANISO_N_LIST (owned, increasing) */
    size_t n_list_count;
    size_t jobs;                    /* exec: processes at once (0: thread count) */
    size_t hint_r;                  /* realisations callers ask for per N (0: unknown) */
    /* exec: batches already made (any N and seed), see exec_range */
    pthread_mutex_t cache_lock;
    int cache_ready;
    unsigned long cache_clock;      /* request counter: the oldest N goes first */
    struct exec_chunk **chunks;     /* each allocated alone: workers hold pointers */
    size_t nchunks;
    /* aniso_sampler_plan: batches made ahead by worker threads */
    pthread_cond_t cache_cond;      /* a batch changed state, or was read */
    pthread_t *workers;
    size_t nworkers, workers_alive;
    unsigned long plan_seq;         /* order of planned batches */
    int plan_stop, plan_failed;
    aniso_sampler_callback_fn callback; /* a caller's generator (or NULL) */
    void *callback_data;
};

const char *
aniso_sampler_n_rule_name(aniso_n_rule r)
{
    switch (r) {
    case ANISO_N_SQUARE: return "square";
    case ANISO_N_POW2: return "pow2";
    case ANISO_N_POW4: return "pow4";
    case ANISO_N_LIST: return "list";
    default: return "any";
    }
}

int
aniso_sampler_n_rule_parse(const char *str, aniso_n_rule *r)
{
    static const aniso_n_rule all[] = { ANISO_N_ANY, ANISO_N_SQUARE, ANISO_N_POW2,
                                        ANISO_N_POW4, ANISO_N_LIST };
    size_t i;
    for (i = 0; i < sizeof all / sizeof all[0]; i++)
        if (!strcmp(str, aniso_sampler_n_rule_name(all[i]))) {
            *r = all[i];
            return ANISO_SUCCESS;
        }
    return aniso_error(ANISO_EINVAL, "unknown N rule '%s' (known: any, square, pow2, pow4, "
                       "list)", str);
}

/* 1 when n obeys the rule (list: s's list). */
static int
rule_ok(const aniso_sampler *s, aniso_n_rule rule, size_t n)
{
    size_t i;
    switch (rule) {
    case ANISO_N_SQUARE: return aniso_sampler_iroot(n, 2) != 0;
    case ANISO_N_POW2: return aniso_sampler_is_pow2(n);
    case ANISO_N_POW4: return aniso_sampler_is_pow2(n) && (__builtin_ctzl(n) % 2) == 0;
    case ANISO_N_LIST:
        for (i = 0; i < s->n_list_count; i++)
            if (s->n_list[i] == n)
                return 1;
        return 0;
    default: return 1;
    }
}

/* The n obeying the rule nearest to n (ties go up). */
static size_t
rule_round(const aniso_sampler *s, aniso_n_rule rule, size_t n)
{
    size_t a = 1, b, i;
    if (n < 1)
        n = 1;
    switch (rule) {
    case ANISO_N_SQUARE:
        a = (size_t) floor(sqrt((double) n));
        while (a * a > n)
            a--;
        while ((a + 1) * (a + 1) <= n)
            a++;
        if (a == 0)
            return 1;
        b = a + 1;
        return n - a * a < b * b - n ? a * a : b * b;
    case ANISO_N_POW2:
    case ANISO_N_POW4: {
        size_t step = rule == ANISO_N_POW2 ? 2 : 4;
        while (a * step <= n)
            a *= step;
        b = a * step;
        return n - a < b - n ? a : b;
    }
    case ANISO_N_LIST: {
        size_t best = s->n_list_count ? s->n_list[0] : n;
        for (i = 1; i < s->n_list_count; i++) {
            size_t m = s->n_list[i];
            size_t dm = m > n ? m - n : n - m, db = best > n ? best - n : n - best;
            if (dm < db || (dm == db && m > best))
                best = m;
        }
        return best;
    }
    default: return n;
    }
}

int
aniso_sampler_set_n_rule(aniso_sampler *s, aniso_n_rule rule)
{
    if (rule == ANISO_N_LIST && !s->n_list_count)
        return aniso_error(ANISO_EINVAL, "%s: N rule 'list' needs a list of N", s->spec);
    s->rule_set = 1;
    s->rule = rule;
    return ANISO_SUCCESS;
}

int
aniso_sampler_set_n_list(aniso_sampler *s, const size_t *n, size_t count)
{
    size_t *l, i, j;
    if (count == 0)
        return aniso_error(ANISO_EINVAL, "%s: an empty list of N", s->spec);
    l = malloc(count * sizeof *l);
    if (!l)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < count; i++) {
        if (n[i] == 0) {
            free(l);
            return aniso_error(ANISO_EINVAL, "%s: N = 0 in the list of N", s->spec);
        }
        /* Insertion sort: lists are short. */
        for (j = i; j > 0 && l[j - 1] > n[i]; j--)
            l[j] = l[j - 1];
        l[j] = n[i];
    }
    free(s->n_list);
    s->n_list = l;
    s->n_list_count = count;
    s->rule_set = 1;
    s->rule = ANISO_N_LIST;
    return ANISO_SUCCESS;
}

aniso_n_rule
aniso_sampler_sweep_rule(const aniso_sampler *s)
{
    if (s->rule_set)
        return s->rule;
    return s->type ? s->type->sweep_rule : ANISO_N_ANY;
}

const aniso_sampler_rate *
aniso_sampler_rates(const aniso_sampler *s)
{
    return s->type ? s->type->rates : NULL;
}

int
aniso_sampler_alloc(const char *spec, size_t d, aniso_sampler **out)
{
    aniso_sampler *s;
    const aniso_sampler_type *t = NULL;
    int status;

    if (strncmp(spec, "exec:", 5) != 0) {
        t = aniso_sampler_type_lookup(spec);
        if (!t) {
            char list[1024] = "";
            size_t i;
            for (i = 0; registry[i]; i++) {
                if (i)
                    strncat(list, ", ", sizeof list - strlen(list) - 1);
                strncat(list, registry[i]->name, sizeof list - strlen(list) - 1);
            }
            return aniso_error(ANISO_EINVAL, "unknown sampler '%s' (known: %s; or exec:CMD)",
                               spec, list);
        }
        if (d == 0)
            d = t->dim_default;
        if (d < t->dim_min || (t->dim_max && d > t->dim_max)) {
            if (t->dim_max == t->dim_min)
                return aniso_error(ANISO_ENOTSUP, "sampler '%s' is %zu-dimensional, not %zu-D",
                                   t->name, t->dim_min, d);
            if (t->dim_max)
                return aniso_error(ANISO_ENOTSUP, "sampler '%s' supports %zu to %zu dimensions, "
                                   "not %zu", t->name, t->dim_min, t->dim_max, d);
            return aniso_error(ANISO_ENOTSUP, "sampler '%s' needs at least %zu dimensions, "
                               "not %zu", t->name, t->dim_min, d);
        }
    } else {
        if (d == 0)
            d = 2;
        if (d > ANISO_MAX_DIM)
            return aniso_error(ANISO_ENOTSUP, "dimension %zu exceeds the maximum %d", d,
                               ANISO_MAX_DIM);
    }
    s = calloc(1, sizeof *s);
    if (!s)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    s->spec = strdup(spec);
    if (!s->spec) {
        free(s);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    s->type = t;
    s->d = d;
    if (!t) {
        status = aniso_exec_alloc(spec + 5, &s->exec);
        if (status) {
            free(s->spec);
            free(s);
            return status;
        }
        pthread_mutex_init(&s->cache_lock, NULL);
        pthread_cond_init(&s->cache_cond, NULL);
        s->cache_ready = 1;
    }
    *out = s;
    return ANISO_SUCCESS;
}

int
aniso_sampler_alloc_sets(const char *name, aniso_pointset **sets, size_t count,
                         aniso_sampler **out)
{
    aniso_sampler *s;
    size_t i, j;

    if (count == 0)
        return aniso_error(ANISO_EINVAL, "%s: no point sets", name);
    for (i = 0; i < count; i++) {
        if (aniso_pointset_dim(sets[i]) != aniso_pointset_dim(sets[0]))
            return aniso_error(ANISO_EFORMAT, "%s: point set %zu is %zu-D but set 1 is %zu-D",
                               name, i + 1, aniso_pointset_dim(sets[i]),
                               aniso_pointset_dim(sets[0]));
        for (j = 0; j < i; j++)
            if (aniso_pointset_n(sets[j]) == aniso_pointset_n(sets[i]))
                return aniso_error(ANISO_EINVAL, "%s: two point sets have N = %zu (give one "
                                   "file per N)", name, aniso_pointset_n(sets[i]));
    }
    s = calloc(1, sizeof *s);
    if (!s)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    s->spec = strdup(name);
    s->sets = malloc(count * sizeof *s->sets);
    if (!s->spec || !s->sets) {
        free(s->spec);
        free(s->sets);
        free(s);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    memcpy(s->sets, sets, count * sizeof *s->sets);
    s->nsets = count;
    s->d = aniso_pointset_dim(sets[0]);
    *out = s;
    return ANISO_SUCCESS;
}

int
aniso_sampler_alloc_callback(const char *name, size_t d, aniso_sampler_callback_fn fn,
                             void *user_data, aniso_sampler **out)
{
    aniso_sampler *s;

    if (!fn)
        return aniso_error(ANISO_EINVAL, "%s: no generator function", name);
    if (d < 1 || d > ANISO_MAX_DIM)
        return aniso_error(ANISO_ENOTSUP, "%s: dimension %zu is not in 1 .. %d", name, d,
                           ANISO_MAX_DIM);
    s = calloc(1, sizeof *s);
    if (!s)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    s->spec = strdup(name);
    if (!s->spec) {
        free(s);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    s->d = d;
    s->callback = fn;
    s->callback_data = user_data;
    *out = s;
    return ANISO_SUCCESS;
}

/* A callback sampler's realisations, one after another: the caller's
 * function need not be re-entrant within one generation. */
static int
generate_callback(aniso_sampler *s, size_t n, uint64_t seed, size_t first, size_t count,
                  aniso_pointset *ps)
{
    size_t i;
    int st = ANISO_SUCCESS;
    for (i = 0; i < count && !st; i++) {
        aniso_error_clear();
        st = s->callback(n, s->d, seed, first + i, aniso_pointset_data(ps, i),
                         s->callback_data);
        if (st && !aniso_error_message()[0])
            st = aniso_error(st, "realisation %zu: the generator failed (%s)", first + i,
                             aniso_strerror(st));
    }
    return st;
}

size_t
aniso_sampler_max_realizations(const aniso_sampler *s)
{
    size_t i, m = 0;
    for (i = 0; i < s->nsets; i++)
        if (m == 0 || aniso_pointset_realizations(s->sets[i]) < m)
            m = aniso_pointset_realizations(s->sets[i]);
    return m;
}

/* The point set of s with n points, or NULL. */
static const aniso_pointset *
set_for_n(const aniso_sampler *s, size_t n)
{
    size_t i;
    for (i = 0; i < s->nsets; i++)
        if (aniso_pointset_n(s->sets[i]) == n)
            return s->sets[i];
    return NULL;
}

/* ---- exec: batches -------------------------------------------------------- */

/* A batch's state: made (data holds it), planned and not started, being
 * made by a worker, or failed (status and msg say why). */
enum { CHUNK_READY, CHUNK_PENDING, CHUNK_RUNNING, CHUNK_FAILED };

/* One batch of an exec: sampler with {count}: realisations first ..
 * first+count-1 at (n, seed), last used at request `used`.  A planned
 * batch (aniso_sampler_plan) also counts the realisations its plan will
 * still read (`unread`): until they are read it is not evicted. */
struct exec_chunk {
    size_t n, first, count, unread;
    uint64_t seed;
    unsigned long used, seq;
    int state, status, wanted;
    char *msg;
    double *data;
};

static void stop_workers(aniso_sampler *s);

static void
drop_chunks(aniso_sampler *s)
{
    size_t i;
    for (i = 0; i < s->nchunks; i++) {
        free(s->chunks[i]->data);
        free(s->chunks[i]->msg);
        free(s->chunks[i]);
    }
    free(s->chunks);
    s->chunks = NULL;
    s->nchunks = 0;
}

void
aniso_sampler_free(aniso_sampler *s)
{
    if (!s)
        return;
    if (s->sets) {
        size_t i;
        for (i = 0; i < s->nsets; i++)
            aniso_pointset_free(s->sets[i]);
        free(s->sets);
    }
    if (s->cache_ready) {
        stop_workers(s);
        drop_chunks(s);
        pthread_cond_destroy(&s->cache_cond);
        pthread_mutex_destroy(&s->cache_lock);
    }
    aniso_exec_free(s->exec);
    free(s->n_list);
    free(s->spec);
    free(s);
}

const char *aniso_sampler_name(const aniso_sampler *s) { return s->spec; }
size_t aniso_sampler_dim(const aniso_sampler *s) { return s->d; }
const aniso_sampler_type *aniso_sampler_get_type(const aniso_sampler *s) { return s->type; }

int
aniso_sampler_is_deterministic(const aniso_sampler *s)
{
    if (s->sets)
        return aniso_sampler_max_realizations(s) == 1;
    return s->type ? s->type->deterministic : 0;
}

void
aniso_sampler_set_timeout(aniso_sampler *s, double seconds)
{
    if (s->exec)
        aniso_exec_set_timeout(s->exec, seconds);
}

void
aniso_sampler_set_jobs(aniso_sampler *s, size_t jobs)
{
    s->jobs = jobs > ANISO_EXEC_MAX_JOBS ? ANISO_EXEC_MAX_JOBS : jobs;
}

size_t
aniso_sampler_jobs(const aniso_sampler *s)
{
    if (s->jobs)
        return s->jobs;
#ifdef _OPENMP
    return (size_t) omp_get_max_threads();
#else
    return 1;
#endif
}

void
aniso_sampler_set_realizations_hint(aniso_sampler *s, size_t realizations)
{
    s->hint_r = realizations;
}

/* Batches per N: a fixed count, so that the batches never depend on
 * --jobs or the thread count (the protocol asks that realisation r depend
 * only on the seed and r; this keeps even a program that seeds once per
 * batch reproducible).  Two, not more: every run pays the program's
 * start-up (an interpreter, imports), which is most of the cost of a
 * Python sampler at verify's sizes, and two runs of one N at once keep
 * two cores busy (doc/benchmarks.md, bench_exec.sh). */
#define EXEC_CHUNKS_PER_N 2
/* The memory a batch may take: an eighth of the memory limit (several
 * batches are held and made at once), at most 256 MiB. */
#define EXEC_CHUNK_MAX_BYTES ((size_t) 256 << 20)

/* Realisations per batch at n for requests of `count`: the hint (or the
 * request) cut into EXEC_CHUNKS_PER_N, within the memory share. */
static size_t
chunk_size(const aniso_sampler *s, size_t n, size_t count)
{
    size_t R = s->hint_r ? s->hint_r : count, per = n * s->d * sizeof(double);
    size_t bytes = aniso_memory_limit() / 8, C = (R + EXEC_CHUNKS_PER_N - 1) / EXEC_CHUNKS_PER_N;
    if (bytes > EXEC_CHUNK_MAX_BYTES)
        bytes = EXEC_CHUNK_MAX_BYTES;
    if (C > bytes / per)
        C = bytes / per;
    return C ? C : 1;
}

/* The cached batch holding realisation r at (n, seed), or NULL. */
static struct exec_chunk *
find_chunk(const aniso_sampler *s, size_t n, uint64_t seed, size_t r)
{
    size_t i;
    for (i = 0; i < s->nchunks; i++) {
        struct exec_chunk *ch = s->chunks[i];
        if (ch->n == n && ch->seed == seed && r >= ch->first && r - ch->first < ch->count)
            return ch;
    }
    return NULL;
}

/* Realisations held for n (any seed): whether callers have been here. */
static int
holds_n(const aniso_sampler *s, size_t n, uint64_t seed)
{
    size_t i;
    for (i = 0; i < s->nchunks; i++)
        if (s->chunks[i]->n == n && s->chunks[i]->seed == seed)
            return 1;
    return 0;
}

/* Whether cached batch k may go before batch v: another (N, seed)'s
 * before this one's, then the least recently used. */
static int
evict_before(const aniso_sampler *s, size_t k, size_t v, size_t n, uint64_t seed)
{
    const struct exec_chunk *a = s->chunks[k], *b = s->chunks[v];
    int a_other = a->n != n || a->seed != seed, b_other = b->n != n || b->seed != seed;
    if (a_other != b_other)
        return a_other;
    return a->used < b->used;
}

/* Values the cache holds: made batches and those being made. */
static size_t
held_values(const aniso_sampler *s)
{
    size_t held = 0, i;
    for (i = 0; i < s->nchunks; i++)
        if (s->chunks[i]->state == CHUNK_READY || s->chunks[i]->state == CHUNK_RUNNING)
            held += s->chunks[i]->count * s->chunks[i]->n * s->d;
    return held;
}

/* The cache's share of the memory limit, in values: a quarter. */
static size_t
cache_cap(void)
{
    return aniso_memory_limit() / 4 / sizeof(double);
}

/* Keep the cache within cache_cap() before `need` more values: batches
 * of other N go first, least recently used first, then those of this N
 * that [lo, hi) does not touch.  Only made batches whose plan has read
 * them go (a planned batch not yet read is work that would be redone).
 * 1 when it fits. */
static int
trim_cache(aniso_sampler *s, size_t n, uint64_t seed, size_t lo, size_t hi, size_t need)
{
    const size_t cap = cache_cap();
    size_t held = held_values(s);
    while (held + need > cap) {
        size_t victim = s->nchunks, k;
        struct exec_chunk *ch;
        for (k = 0; k < s->nchunks; k++) {
            ch = s->chunks[k];
            if (ch->state != CHUNK_READY || ch->unread)
                continue;
            if (ch->n == n && ch->seed == seed && ch->first < hi && ch->first + ch->count > lo)
                continue; /* this request needs it */
            if (victim == s->nchunks || evict_before(s, k, victim, n, seed))
                victim = k;
        }
        if (victim == s->nchunks)
            return 0;
        ch = s->chunks[victim];
        held -= ch->count * ch->n * s->d;
        free(ch->data);
        free(ch->msg);
        free(ch);
        s->chunks[victim] = s->chunks[--s->nchunks];
    }
    return 1;
}

/* Add job [first, first+count) unless empty; *want counts the jobs. */
static int
add_job(aniso_exec_job **job, size_t *want, size_t *cap, size_t first, size_t count,
        size_t vals)
{
    aniso_exec_job *j;
    if (!count)
        return ANISO_SUCCESS;
    if (aniso_memory_check(count * vals, sizeof(double), "an exec: batch") != 0)
        return ANISO_ENOMEM;
    if (*want == *cap) {
        size_t nc = *cap ? 2 * *cap : 8;
        if (!(j = realloc(*job, nc * sizeof *j)))
            return aniso_error(ANISO_ENOMEM, "out of memory");
        *job = j;
        *cap = nc;
    }
    j = &(*job)[*want];
    memset(j, 0, sizeof *j);
    j->first = first;
    j->count = count;
    if (!(j->out = malloc(count * vals * sizeof(double))))
        return aniso_error(ANISO_ENOMEM, "out of memory");
    (*want)++;
    return ANISO_SUCCESS;
}

/* Jobs for the realisations of [lo, hi) not yet held at (n, seed), one per
 * maximal run of missing ones (a batch already made is never made again). */
static int
add_missing(const aniso_sampler *s, size_t n, uint64_t seed, size_t lo, size_t hi,
            aniso_exec_job **job, size_t *want, size_t *cap)
{
    size_t r = lo, start;
    int st = ANISO_SUCCESS;
    while (r < hi && !st) {
        const struct exec_chunk *ch;
        while (r < hi && (ch = find_chunk(s, n, seed, r)))
            r = ch->first + ch->count;
        for (start = r; r < hi && !find_chunk(s, n, seed, r); r++)
            ;
        st = add_job(job, want, cap, start, r - start, n * s->d);
    }
    return st;
}

/* Make what a request for [first, first+count) at (n, seed) lacks, on the
 * grid of batches of size C, and add it to the cache.  A request that is
 * one of many at this N (a part of a sweep through
 * aniso_sampler_generate_range: a second one, or one below half a batch,
 * as a variance sweep's work item of R/16) gets whole batches, and those
 * after them within the hint up to the number of jobs, so that `jobs`
 * programs run at once.  A `whole` request (aniso_sampler_generate: the
 * caller's every realisation at this N at once, as the profile sweep's
 * few) gets exactly what it asks for, cut at the grid: a batch it would
 * not use costs the program's time for nothing.  Only the timing depends
 * on this choice: realisation r depends only on (seed, r). */
static int
fetch_chunks(aniso_sampler *s, size_t n, uint64_t seed, size_t C, size_t first, size_t count,
             int whole)
{
    size_t jobs = aniso_sampler_jobs(s), want = 0, cap = 0, b, i, vals = n * s->d, need = 0;
    size_t made = 0;
    size_t b0 = first / C, b1 = (first + count - 1) / C;
    int prefetch = !whole && s->hint_r && (holds_n(s, n, seed) || 2 * count < C);
    aniso_exec_job *job = NULL;
    int st = ANISO_SUCCESS;

    for (b = b0; !st && (b <= b1 || (prefetch && want < jobs && b * C < s->hint_r)); b++) {
        size_t lo = b * C, hi = (b + 1) * C, had = want;
        if (!prefetch) {
            lo = lo < first ? first : lo;
            hi = hi > first + count ? first + count : hi;
        }
        if (b > b1 && aniso_memory_check(need + C * vals, sizeof(double), "") != 0) {
            aniso_error_clear();
            break; /* prefetching is only worth it within the limit */
        }
        st = add_missing(s, n, seed, lo, hi, &job, &want, &cap);
        for (i = had; i < want; i++)
            need += job[i].count * vals;
    }
    if (!st && want) {
        trim_cache(s, n, seed, first, first + count, need);
        st = aniso_exec_run_jobs(s->exec, n, s->d, seed, job, want, jobs);
    }
    if (!st && want) {
        struct exec_chunk **grown = realloc(s->chunks, (s->nchunks + want) * sizeof *grown);
        if (!grown)
            st = aniso_error(ANISO_ENOMEM, "out of memory");
        else
            s->chunks = grown;
    }
    for (made = 0; made < want && !st; made++)
        if (!(s->chunks[s->nchunks + made] = calloc(1, sizeof **s->chunks)))
            st = aniso_error(ANISO_ENOMEM, "out of memory");
    if (st) {
        for (i = 0; i < want; i++)
            free(job[i].out);
        for (i = 0; i + 1 < made; i++)
            free(s->chunks[s->nchunks + i]);
        free(job);
        return st;
    }
    for (i = 0; i < want; i++) {
        struct exec_chunk *ch = s->chunks[s->nchunks++];
        ch->state = CHUNK_READY;
        ch->n = n;
        ch->seed = seed;
        ch->first = job[i].first;
        ch->count = job[i].count;
        ch->used = s->cache_clock;
        ch->data = job[i].out;
    }
    free(job);
    return ANISO_SUCCESS;
}

/* ---- planned batches (aniso_sampler_plan) ------------------------------ */

/* Make planned batch ch (PENDING) with the cache lock held; the lock is
 * released while the program runs.  Its outcome is recorded in ch and
 * every waiter woken. */
static void
run_planned(aniso_sampler *s, struct exec_chunk *ch)
{
    size_t vals = ch->count * ch->n * s->d;
    aniso_exec_job job;
    double *data;
    int st;
    char msg[1024] = "";

    ch->state = CHUNK_RUNNING;
    pthread_mutex_unlock(&s->cache_lock);
    data = malloc(vals * sizeof *data);
    memset(&job, 0, sizeof job);
    job.first = ch->first;
    job.count = ch->count;
    job.out = data;
    st = data ? aniso_exec_run_jobs(s->exec, ch->n, s->d, ch->seed, &job, 1, 1)
              : aniso_error(ANISO_ENOMEM, "out of memory");
    if (st)
        snprintf(msg, sizeof msg, "%s", aniso_error_message());
    pthread_mutex_lock(&s->cache_lock);
    if (st) {
        free(data);
        ch->state = CHUNK_FAILED;
        ch->status = st;
        ch->msg = strdup(msg);
        s->plan_failed = 1; /* no batch nobody waits for is started after a failure */
    } else {
        ch->data = data;
        ch->state = CHUNK_READY;
        ch->used = s->cache_clock;
    }
    pthread_cond_broadcast(&s->cache_cond);
}

/* Wait until the batch holding realisation r at (n, seed) is made (*ch:
 * it), asking the workers for it first; with no worker left (none could
 * be started) the caller makes it.  Its error if it failed. */
static int
await_chunk(aniso_sampler *s, size_t n, uint64_t seed, size_t r, struct exec_chunk **chp)
{
    struct exec_chunk *ch = *chp;
    while (ch->state == CHUNK_PENDING || ch->state == CHUNK_RUNNING) {
        if (ch->state == CHUNK_PENDING && s->workers_alive == 0) {
            run_planned(s, ch);
            continue;
        }
        if (!ch->wanted) {
            ch->wanted = 1;
            pthread_cond_broadcast(&s->cache_cond);
        }
        pthread_cond_wait(&s->cache_cond, &s->cache_lock);
    }
    if (ch->state == CHUNK_FAILED)
        return aniso_error(ch->status, "%s", ch->msg ? ch->msg : "exec: batch failed");
    *chp = find_chunk(s, n, seed, r);
    return ANISO_SUCCESS;
}

/* The planned batch a worker makes next, or NULL: one a caller waits for
 * first (whatever the memory: the caller would make it anyway), else the
 * earliest planned that fits in the cache's share of memory (made batches
 * the plan has read make room), none after a failure. */
static struct exec_chunk *
next_planned(aniso_sampler *s, int *pending)
{
    struct exec_chunk *best = NULL, *wanted = NULL;
    size_t i;
    *pending = 0;
    for (i = 0; i < s->nchunks; i++) {
        struct exec_chunk *ch = s->chunks[i];
        if (ch->state != CHUNK_PENDING)
            continue;
        *pending = 1;
        if (ch->wanted && (!wanted || ch->seq < wanted->seq))
            wanted = ch;
        if (!best || ch->seq < best->seq)
            best = ch;
    }
    if (wanted)
        return wanted;
    if (!best || s->plan_failed)
        return NULL;
    if (!trim_cache(s, best->n, best->seed, best->first, best->first + best->count,
                    best->count * best->n * s->d))
        return NULL;
    return best;
}

static void *
plan_worker(void *arg)
{
    aniso_sampler *s = arg;
    pthread_mutex_lock(&s->cache_lock);
    for (;;) {
        int pending;
        struct exec_chunk *ch = s->plan_stop ? NULL : next_planned(s, &pending);
        if (ch) {
            run_planned(s, ch);
            continue;
        }
        if (s->plan_stop || !pending)
            break;
        pthread_cond_wait(&s->cache_cond, &s->cache_lock);
    }
    s->workers_alive--;
    pthread_cond_broadcast(&s->cache_cond);
    pthread_mutex_unlock(&s->cache_lock);
    return NULL;
}

/* End the workers: those making a batch see their program stopped
 * (aniso_exec_cancel), as nothing will read it. */
static void
stop_workers(aniso_sampler *s)
{
    size_t i;
    if (!s->nworkers)
        return;
    pthread_mutex_lock(&s->cache_lock);
    s->plan_stop = 1;
    pthread_cond_broadcast(&s->cache_cond);
    if (s->workers_alive)
        aniso_exec_cancel(s->exec);
    pthread_mutex_unlock(&s->cache_lock);
    for (i = 0; i < s->nworkers; i++)
        pthread_join(s->workers[i], NULL);
    free(s->workers);
    s->workers = NULL;
    s->nworkers = 0;
}

/* Realisations per planned batch at n: as many as an eighth of the memory
 * limit (at most EXEC_CHUNK_MAX_BYTES) holds.  It depends on n, d and the
 * limit only, never on --jobs. */
static size_t
plan_batch(const aniso_sampler *s, size_t n)
{
    size_t bytes = aniso_memory_limit() / 8, per = n * s->d * sizeof(double);
    if (bytes > EXEC_CHUNK_MAX_BYTES)
        bytes = EXEC_CHUNK_MAX_BYTES;
    return bytes / per ? bytes / per : 1;
}

/* New PENDING batches for what [0, hi) at (n, seed) lacks, each at most
 * plan_batch(n) realisations; *runs counts them. */
static int
plan_n(aniso_sampler *s, size_t n, uint64_t seed, size_t hi, size_t *runs)
{
    size_t C = plan_batch(s, n), r = 0;
    while (r < hi) {
        const struct exec_chunk *have;
        size_t start, end;
        struct exec_chunk **grown, *ch;
        while (r < hi && (have = find_chunk(s, n, seed, r)))
            r = have->first + have->count;
        for (start = r; r < hi && r - start < C && !find_chunk(s, n, seed, r); r++)
            ;
        end = r;
        if (end == start)
            continue;
        if (!(grown = realloc(s->chunks, (s->nchunks + 1) * sizeof *grown)))
            return aniso_error(ANISO_ENOMEM, "out of memory");
        s->chunks = grown;
        if (!(ch = calloc(1, sizeof *ch)))
            return aniso_error(ANISO_ENOMEM, "out of memory");
        ch->n = n;
        ch->seed = seed;
        ch->first = start;
        ch->count = end - start;
        ch->state = CHUNK_PENDING;
        ch->seq = ++s->plan_seq;
        s->chunks[s->nchunks++] = ch;
        (*runs)++;
    }
    return ANISO_SUCCESS;
}

/* The plan's requests [0, count) at n mark the batches they will read. */
static void
plan_mark(aniso_sampler *s, size_t n, uint64_t seed, size_t count)
{
    size_t i;
    for (i = 0; i < s->nchunks; i++) {
        struct exec_chunk *ch = s->chunks[i];
        size_t hi = ch->first + ch->count < count ? ch->first + ch->count : count;
        if (ch->n == n && ch->seed == seed && ch->state != CHUNK_FAILED && ch->first < hi)
            ch->unread += hi - ch->first;
    }
}

/* A new plan replaces the last: what it planned and nobody asked for yet
 * is dropped, and what it made but nobody read may be evicted, so that an
 * abandoned plan (a verify that stopped early) holds no memory for ever. */
static void
plan_forget(aniso_sampler *s)
{
    size_t i = 0;
    while (i < s->nchunks) {
        struct exec_chunk *ch = s->chunks[i];
        ch->unread = 0;
        if (ch->state == CHUNK_PENDING && !ch->wanted) {
            free(ch);
            s->chunks[i] = s->chunks[--s->nchunks];
            continue;
        }
        i++;
    }
}

/* Workers up to the jobs count, while batches are pending. */
static void
plan_start_workers(aniso_sampler *s, size_t pending)
{
    size_t want = aniso_sampler_jobs(s);
    if (want > pending)
        want = pending;
    if (s->workers_alive == 0 && s->nworkers) {
        /* the previous plan's, all finished */
        size_t i;
        pthread_mutex_unlock(&s->cache_lock);
        for (i = 0; i < s->nworkers; i++)
            pthread_join(s->workers[i], NULL);
        pthread_mutex_lock(&s->cache_lock);
        s->nworkers = 0;
    }
    while (s->workers_alive < want) {
        pthread_t *grown = realloc(s->workers, (s->nworkers + 1) * sizeof *grown);
        if (!grown)
            break;
        s->workers = grown;
        if (pthread_create(&s->workers[s->nworkers], NULL, plan_worker, s) != 0)
            break; /* fewer workers: callers make what is left (await_chunk) */
        s->nworkers++;
        s->workers_alive++;
    }
}

int
aniso_sampler_plan(aniso_sampler *s, uint64_t seed, const size_t *n, const size_t *count,
                   size_t k, size_t *runs)
{
    size_t i, planned = 0;
    int st = ANISO_SUCCESS;
    if (runs)
        *runs = 0;
    if (!s->exec || !aniso_exec_batched(s->exec) || !k)
        return ANISO_SUCCESS;
    pthread_mutex_lock(&s->cache_lock);
    plan_forget(s);
    /* Request by request: a request's sets are there as early as its
     * place allows, and a later, larger one at the same N adds a run for
     * the rest (the profile sweep's few sets at an N come before the
     * variance sweep's many). */
    for (i = 0; i < k && !st; i++) {
        if (aniso_sampler_check_n(s, n[i]) != ANISO_SUCCESS) {
            aniso_error_clear(); /* an N the caller's own request will report */
            continue;
        }
        st = plan_n(s, n[i], seed, count[i], &planned);
    }
    for (i = 0; i < k && !st; i++)
        plan_mark(s, n[i], seed, count[i]);
    if (!st && planned)
        plan_start_workers(s, planned);
    pthread_mutex_unlock(&s->cache_lock);
    if (runs)
        *runs = planned;
    return st;
}

/* Realisations first..first+count-1 of an exec: sampler into ps.  Without
 * {count}: one run per realisation, `jobs` at once.  With it: batches on
 * the grid chunk_size() makes (or just the request, see fetch_chunks),
 * each made once and kept for every N and seed while memory allows, so a
 * sweep's many small requests cost a few runs and a second sweep at the
 * same N and seed (verify's variance after its profile) reuses the
 * first's. */
static int
exec_range(aniso_sampler *s, size_t n, uint64_t seed, size_t first, size_t count, int whole,
           aniso_pointset *ps)
{
    size_t vals = n * s->d, C, r;
    int st = ANISO_SUCCESS;

    if (!aniso_exec_batched(s->exec)) {
        aniso_exec_job *job = calloc(count, sizeof *job);
        size_t i;
        if (!job)
            return aniso_error(ANISO_ENOMEM, "out of memory");
        for (i = 0; i < count; i++) {
            job[i].first = first + i;
            job[i].count = 1;
            job[i].out = aniso_pointset_data(ps, i);
        }
        st = aniso_exec_run_jobs(s->exec, n, s->d, seed, job, count, aniso_sampler_jobs(s));
        free(job);
        return st;
    }
    if (!count)
        return ANISO_SUCCESS;
    C = chunk_size(s, n, count);
    pthread_mutex_lock(&s->cache_lock);
    s->cache_clock++;
    /* What no batch (made, planned or being made) covers is made here. */
    for (r = first; r < first + count && find_chunk(s, n, seed, r); r++)
        ;
    if (r < first + count)
        st = fetch_chunks(s, n, seed, C, first, count, whole);
    for (r = first; r < first + count && !st; r++) {
        struct exec_chunk *ch = find_chunk(s, n, seed, r);
        /* A planned batch: wait for its worker (or make it, see
         * await_chunk); its failure is this request's. */
        if (ch->state != CHUNK_READY && (st = await_chunk(s, n, seed, r, &ch)))
            break;
        ch->used = s->cache_clock;
        memcpy(aniso_pointset_data(ps, r - first), ch->data + (r - ch->first) * vals,
               vals * sizeof(double));
        if (ch->unread && --ch->unread == 0)
            pthread_cond_broadcast(&s->cache_cond); /* evictable now: room for a worker */
    }
    pthread_mutex_unlock(&s->cache_lock);
    return st;
}

/* Largest N any sampler is asked for; beyond it sizes are absurd. */
#define MAX_N ((size_t) 1 << 30)

size_t
aniso_sampler_round_n(const aniso_sampler *s, size_t n)
{
    if (s->sets) {
        /* The nearest N a file provides (ties go up). */
        size_t i, best = aniso_pointset_n(s->sets[0]);
        for (i = 1; i < s->nsets; i++) {
            size_t m = aniso_pointset_n(s->sets[i]);
            size_t dm = m > n ? m - n : n - m, db = best > n ? best - n : n - best;
            if (dm < db || (dm == db && m > best))
                best = m;
        }
        return best;
    }
    if (n > MAX_N)
        n = MAX_N;
    if (s->rule_set)
        n = rule_round(s, s->rule, n);
    if (!s->type)
        return n ? n : 1;
    return s->type->n_round(n ? n : 1, s->d);
}

int
aniso_sampler_check_n(const aniso_sampler *s, size_t n)
{
    if (n == 0)
        return aniso_error(ANISO_EINVAL, "N must be at least 1");
    if (n > MAX_N)
        return aniso_error(ANISO_EINVAL, "N = %zu is too large (at most %zu)", n, MAX_N);
    if (s->sets) {
        if (set_for_n(s, n))
            return ANISO_SUCCESS;
        return aniso_error(ANISO_EINVAL, "%s: no point file has N = %zu; the nearest is %zu",
                           s->spec, n, aniso_sampler_round_n(s, n));
    }
    if (s->rule_set && !rule_ok(s, s->rule, n))
        return aniso_error(ANISO_EINVAL, "sampler '%s' is restricted to N rule '%s': N = %zu "
                           "is not allowed; the nearest allowed is %zu", s->spec,
                           aniso_sampler_n_rule_name(s->rule), n, rule_round(s, s->rule, n));
    if (!s->type || s->type->n_ok(n, s->d))
        return ANISO_SUCCESS;
    return aniso_error(ANISO_EINVAL, "sampler '%s' cannot make N = %zu points in %zu-D: it "
                       "needs %s; the nearest it can do is %zu (or use --round)",
                       s->spec, n, s->d, s->type->n_rule, aniso_sampler_round_n(s, n));
}

size_t
aniso_sampler_n_sweep(const aniso_sampler *s, size_t lo, size_t hi, double ratio,
                      size_t *out, size_t max)
{
    size_t count = 0, last = 0;
    double target;

    if (ratio < 1.1)
        ratio = 1.1;
    if (lo < 1)
        lo = 1;
    for (target = (double) lo; target <= (double) hi * 1.0000001 && count < max;
         target *= ratio) {
        size_t n = aniso_sampler_round_n(s, (size_t) llround(target));
        aniso_n_rule rule = aniso_sampler_sweep_rule(s);
        /* A type whose structure is complete only at some N (its
         * sweep_rule) is swept there: between them the variance jumps. */
        if (!s->sets && !s->rule_set && rule != ANISO_N_ANY) {
            n = rule_round(s, rule, (size_t) llround(target));
            if (s->type && !s->type->n_ok(n, s->d))
                continue;
        }
        /* A sparse rule (e.g. Fibonacci N) can round the first or last
         * target outside [lo, hi]: walk the target inward, within one
         * step, to the nearest valid N inside. */
        if ((n < lo || n > hi) && !s->sets && !s->rule_set && rule == ANISO_N_ANY) {
            double t, f = n < lo ? 1.02 : 1.0 / 1.02;
            for (t = target * f; t >= target / ratio && t <= target * ratio; t *= f) {
                n = aniso_sampler_round_n(s, (size_t) llround(t));
                if (n >= lo && n <= hi)
                    break;
            }
        }
        if (n >= lo && n <= hi && n > last && (s->sets || !s->rule_set || rule_ok(s, s->rule, n)))
            out[count++] = last = n;
    }
    return count;
}

/* generate_range; `whole`: the caller's every realisation at n (no
 * prefetching of batches it will not ask for, see fetch_chunks). */
static int
generate(aniso_sampler *s, size_t n, uint64_t seed, size_t first, size_t count, int whole,
         aniso_pointset **out)
{
    aniso_pointset *ps;
    int status = aniso_sampler_check_n(s, n);
    long i;

    if (status)
        return status;
    ps = aniso_pointset_alloc(n, s->d, count);
    if (!ps)
        return ANISO_ENOMEM;
    aniso_pointset_set_source(ps, s->spec, seed);

    if (s->sets) {
        /* A caller that declared how many realisations it asks for
         * (aniso_sampler_set_realizations_hint: verify) gets an error past
         * the files' count; reusing set r mod R with a fresh shift would
         * pass R sets off as more independent ones.  Others get set
         * r mod R, as before. */
        const aniso_pointset *src = set_for_n(s, n);
        size_t R = aniso_pointset_realizations(src);
        if (s->hint_r && first + count > R) {
            aniso_pointset_free(ps);
            return aniso_error(ANISO_EINVAL, "%s: the point files hold %zu realisation%s at "
                               "N = %zu but %zu were asked for (-r %zu or fewer, or give "
                               "more files)", s->spec, R, R == 1 ? "" : "s", n, first + count,
                               R);
        }
        for (i = 0; i < (long) count; i++)
            memcpy(aniso_pointset_data(ps, (size_t) i),
                   aniso_pointset_const_data(src, (first + (size_t) i) % R),
                   n * s->d * sizeof(double));
    } else if (s->callback) {
        status = generate_callback(s, n, seed, first, count, ps);
    } else if (s->exec) {
        status = exec_range(s, n, seed, first, count, whole, ps);
    } else {
        int failed = 0;
        char msg[1024] = "";
        /* Each realisation depends only on (seed, index), so the schedule
         * cannot change a bit of the result. */
#pragma omp parallel for schedule(dynamic, 1)
        for (i = 0; i < (long) count; i++) {
            int st;
            if (failed)
                continue;
            st = s->type->generate(n, s->d, seed, first + (size_t) i,
                                   aniso_pointset_data(ps, (size_t) i));
            if (st) {
                static aniso_lock err_lock = ANISO_LOCK_INIT; /* without OpenMP too */
                aniso_lock_acquire(&err_lock);
                if (!failed) {
                    failed = st;
                    strncpy(msg, aniso_error_message(), sizeof msg - 1);
                }
                aniso_lock_release(&err_lock);
            }
        }
        if (failed)
            status = aniso_error(failed, "%s", msg);
    }
    if (!status)
        status = aniso_pointset_validate(ps);
    if (status) {
        /* escaped: a user's command may hold a newline */
        char *shown = aniso_pointset_escape(s->spec);
        aniso_pointset_free(ps);
        aniso_error_prefix(status, "sampler '%s'", shown ? shown : "?");
        free(shown);
        return status;
    }
    *out = ps;
    return ANISO_SUCCESS;
}

int
aniso_sampler_generate_range(aniso_sampler *s, size_t n, uint64_t seed, size_t first,
                             size_t count, aniso_pointset **out)
{
    return generate(s, n, seed, first, count, 0, out);
}

int
aniso_sampler_generate(aniso_sampler *s, size_t n, size_t realizations, uint64_t seed,
                       aniso_pointset **out)
{
    return generate(s, n, seed, 0, realizations, 1, out);
}

size_t
aniso_sampler_iroot(size_t n, size_t d)
{
    size_t m, p, j;
    double guess;

    if (d == 0 || n == 0)
        return 0;
    guess = pow((double) n, 1.0 / (double) d);
    for (m = (size_t) guess > 0 ? (size_t) guess - 1 : 0; m <= (size_t) guess + 1; m++) {
        if (m == 0)
            continue;
        for (p = 1, j = 0; j < d && p <= n; j++)
            p *= m;
        if (p == n)
            return m;
    }
    return 0;
}

int
aniso_sampler_is_pow2(size_t n)
{
    return n && !(n & (n - 1));
}
