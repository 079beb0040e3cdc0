/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* budget.c: aniso_verify_run, verify until every claim is PASS or FAIL or
 * the budget is spent (see verify.h): a fixed maximum of K looks at
 * alpha / K each (Bonferroni over the looks), each look's sweeps a
 * deterministic function of the last look's evidence. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "../core/error.h"
#include "../core/numeric.h"
#include "verify.h"

/* The largest sweep a look extends to: beyond it a look adds realisations only. */
#define BUDGET_N_CAP ((size_t) 1 << 22)
#define BUDGET_R_CAP ((size_t) 1 << 14)

/* The budget's clock: this process's CPU seconds over its threads, the
 * wall time of an idle machine.  A machine shared with other jobs would
 * make wall time count their work too, and so cut looks short. */
static double
budget_seconds(void)
{
    struct timespec ts;
    double threads = 1.0;
#ifdef _OPENMP
    threads = (double) omp_get_max_threads();
#endif
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0)
        return aniso_numeric_seconds();
    return ((double) ts.tv_sec + 1e-9 * (double) ts.tv_nsec) / (threads >= 1.0 ? threads : 1.0);
}

static int
decided(aniso_verdict v)
{
    return v == ANISO_VERDICT_PASS || v == ANISO_VERDICT_FAIL;
}

static int
open_claims(const aniso_verify_result *r)
{
    size_t j;
    for (j = 0; j < r->nclaims; j++)
        if (!decided(r->claims[j].verdict))
            return 1;
    return 0;
}

/* The work of a look's variance sweeps: realisations times the sum of its
 * N (what the sets cost to make and measure); the profile sweep, the same
 * at every look, is counted in it, which overestimates later looks. */
static double
sweep_work(const aniso_verify_options *o, size_t dim)
{
    double sum = 0.0, n, top = (double) (dim >= 4 && o->n_max_4d ? o->n_max_4d : o->n_max);
    size_t i;
    if (o->n_list && o->n_count)
        for (i = 0; i < o->n_count; i++)
            sum += (double) o->n_list[i];
    else
        for (n = (double) o->n_min; n <= top * (1.0 + 1e-12); n *= o->n_ratio > 1.0 ? o->n_ratio : 2.0)
            sum += n;
    return sum * (double) o->realizations;
}

/* The next look's options for a sampler whose last result is r, one step
 * of this order: (1) lack of fit or the transient rule on an open claim:
 * the sweep starts at its upper half's start (the low N are the
 * pre-asymptotic ones the rule saw) and its top doubles, so it keeps its
 * number of N, with twice the realisations when the open claims need
 * more (aniso_verdict_needed); (2) otherwise the top N is raised 4 times and the
 * realisations to what the open claims need (aniso_verdict_needed), at
 * most 4 times, a power of two times the last.  An explicit N list keeps
 * its N: realisations only. */
static void
next_look(const aniso_verify_result *r, const aniso_verify_options *cur,
          const aniso_verdict_rules *rules, aniso_verify_options *next)
{
    size_t j, top = r->dim >= 4 && cur->n_max_4d ? cur->n_max_4d : cur->n_max, grow = 4;
    int shift = 0, list = cur->n_list && cur->n_count;
    double lo = NAN, hi = NAN, need = (double) cur->realizations;
    *next = *cur;
    for (j = 0; j < r->nclaims; j++) {
        const aniso_verify_claim *c = &r->claims[j];
        aniso_verdict_evidence e;
        aniso_verdict_rules rr = *rules;
        if (decided(c->verdict))
            continue;
        aniso_verify_claim_evidence(c, &e);
        rr.margin = c->tolerance;
        if (c->lack_of_fit || aniso_verdict_transient(&e, &rr)) {
            shift = 1;
            lo = c->n_lo;
            hi = c->n_hi;
        }
        if (isfinite(c->need_realizations) && c->need_realizations > need)
            need = c->need_realizations;
    }
    if (shift && !list && isfinite(lo) && isfinite(hi)) {
        next->n_min = (size_t) floor(sqrt(lo * hi));
        grow = 2;
        /* A shifted sweep that would still be too wide to decide: twice the
         * realisations as well (the sweep's cost then about doubles twice,
         * so no more than that). */
        if (need > (double) cur->realizations && 2 * cur->realizations <= BUDGET_R_CAP)
            next->realizations = 2 * cur->realizations;
    } else {
        size_t R = cur->realizations;
        while (R < BUDGET_R_CAP && (double) R < need && R < 4 * cur->realizations)
            R *= 2;
        if (list && R == cur->realizations && R < BUDGET_R_CAP)
            R *= 2;
        next->realizations = R;
    }
    if (!list && top < BUDGET_N_CAP) {
        if (r->dim >= 4 && cur->n_max_4d)
            next->n_max_4d = grow * cur->n_max_4d;
        else
            next->n_max = grow * cur->n_max;
    }
}

/* Copies of every result's claims (to restore the decided ones after a
 * look's Holm); NULL on failure. */
static aniso_verify_claim **
save_claims(aniso_verify_result *const *out, size_t count)
{
    aniso_verify_claim **saved = calloc(count, sizeof *saved);
    size_t i;
    for (i = 0; saved && i < count; i++) {
        saved[i] = malloc((out[i]->nclaims ? out[i]->nclaims : 1) * sizeof **saved);
        if (!saved[i]) {
            while (i-- > 0)
                free(saved[i]);
            free(saved);
            return NULL;
        }
        memcpy(saved[i], out[i]->claims, out[i]->nclaims * sizeof **saved);
    }
    return saved;
}

static void
free_saved(aniso_verify_claim **saved, size_t count)
{
    size_t i;
    for (i = 0; saved && i < count; i++)
        free(saved[i]);
    free(saved);
}

/* Look number `look` (0-based) of r, run with options o in seconds; the
 * looks before it from prev (NULL for the first). */
static void
record_look(aniso_verify_result *r, size_t look, const aniso_verify_options *o,
            const aniso_verify_result *prev, double seconds)
{
    size_t j;
    if (prev) {
        memcpy(r->look_n, prev->look_n, sizeof r->look_n);
        memcpy(r->look_r, prev->look_r, sizeof r->look_r);
        memcpy(r->look_seconds, prev->look_seconds, sizeof r->look_seconds);
    }
    r->looks = look + 1;
    r->look_n[look][0] = (double) o->n_min;
    r->look_n[look][1] = (double) (r->dim >= 4 && o->n_max_4d ? o->n_max_4d : o->n_max);
    if (o->n_list && o->n_count) {
        r->look_n[look][0] = (double) o->n_list[0];
        r->look_n[look][1] = (double) o->n_list[o->n_count - 1];
    }
    r->look_r[look] = (double) o->realizations;
    r->look_seconds[look] = seconds;
    for (j = 0; j < r->nclaims; j++)
        r->claims[j].look = (int) look + 1;
}

/* Run the next look on the samplers with open claims (next[i] their
 * options), each new result replacing out[i]; *ran = 0 when none is open
 * or the estimate does not fit the budget. */
static int
one_look(aniso_sampler *const *s, size_t count, const aniso_verify_options *o,
         const aniso_verdict_rules *rules, const aniso_verify_options *cur,
         aniso_verify_options *next, aniso_verify_result **out, size_t look, double t_start,
         double per_work, double fixed_share, int *ran)
{
    const aniso_verify_options **each = calloc(count, sizeof *each);
    aniso_verify_result **res = calloc(count, sizeof *res);
    aniso_sampler **sub = calloc(count, sizeof *sub);
    double est = 0.0, t0 = budget_seconds();
    size_t i, nopen = 0;
    int st = ANISO_SUCCESS;

    *ran = 0;
    if (!each || !res || !sub) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto out;
    }
    for (i = 0; i < count; i++) {
        next[i] = cur[i];
        if (!open_claims(out[i]))
            continue;
        next_look(out[i], &cur[i], rules, &next[i]);
        est += per_work * sweep_work(&next[i], out[i]->dim) + fixed_share * out[i]->seconds;
        each[nopen] = &next[i];
        sub[nopen++] = s[i];
    }
    if (!nopen || t0 - t_start + est > o->budget)
        goto out;
    if ((st = aniso_verify_samplers_each(sub, nopen, each, res)))
        goto out;
    for (i = 0, nopen = 0; i < count; i++) {
        if (!open_claims(out[i]))
            continue;
        record_look(res[nopen], look, &next[i], out[i], budget_seconds() - t0);
        aniso_verify_result_free(out[i]);
        out[i] = res[nopen];
        res[nopen++] = NULL;
    }
    *ran = 1;
out:
    for (i = 0; res && i < count; i++)
        aniso_verify_result_free(res[i]);
    free(each);
    free(res);
    free(sub);
    return st;
}

int
aniso_verify_run(aniso_sampler *const *s, size_t count, const aniso_verify_options *o,
                 aniso_verify_result **out)
{
    aniso_verify_options *cur = NULL, *next = NULL;
    aniso_verdict_rules rules = o->rules;
    size_t K = o->max_looks ? o->max_looks : 1, look, i, j;
    double t_start = budget_seconds(), work = 0.0, per_work, fixed_share;
    int st;

    if (!(o->budget > 0.0)) {
        if ((st = aniso_verify_samplers(s, count, o, out)))
            return st;
        aniso_verify_holm_rules(out, count, &o->rules);
        return ANISO_SUCCESS;
    }
    if (K > ANISO_VERIFY_MAX_LOOKS)
        return aniso_error(ANISO_EINVAL, "verify: at most %d looks, not %zu",
                           ANISO_VERIFY_MAX_LOOKS, K);
    if (count > 64)
        return aniso_error(ANISO_EINVAL, "verify --budget: at most 64 samplers, not %zu", count);
    /* Bonferroni over the K looks: each look's family at alpha / K, and
     * each TOST side at tost_level / K, whatever the looks taken. */
    rules.alpha /= (double) K;
    rules.tost_level /= (double) K;
    cur = calloc(count ? count : 1, sizeof *cur);
    next = calloc(count ? count : 1, sizeof *next);
    if (!cur || !next) {
        free(cur);
        free(next);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    for (i = 0; i < count; i++) {
        cur[i] = *o;
        cur[i].rules = rules;
    }
    st = aniso_verify_samplers(s, count, &cur[0], out);
    for (i = 0; i < count && !st; i++) {
        record_look(out[i], 0, &cur[i], NULL, budget_seconds() - t_start);
        work += sweep_work(&cur[i], out[i]->dim);
    }
    if (!st)
        aniso_verify_holm_rules(out, count, &rules);
    /* The first look prices the next ones: its time split into the part
     * that does not grow with the sweep (profiles, model integrals, far-out
     * checks) and the sweeps' part, per unit of work; the split from the
     * samplers' own clocks, the total on the budget's clock. */
    {
        double total = 0.0, sweeps = 0.0, t1 = budget_seconds() - t_start, f;
        for (i = 0; i < count && !st; i++) {
            total += out[i]->seconds;
            sweeps += out[i]->sweep_seconds;
        }
        f = total > 0.0 ? sweeps / total : 1.0;
        per_work = work > 0.0 ? t1 * f / work : 0.0;
        /* a sampler's fixed part, per second of its own run */
        fixed_share = total > 0.0 ? t1 * (1.0 - f) / total : 0.0;
    }
    for (look = 1; look < K && !st; look++) {
        aniso_verify_claim **saved = save_claims(out, count);
        size_t nsaved[64];
        int ran = 0;
        for (i = 0; i < count && i < 64; i++)
            nsaved[i] = out[i]->nclaims;
        if (!saved) {
            st = aniso_error(ANISO_ENOMEM, "out of memory");
            break;
        }
        st = one_look(s, count, o, &rules, cur, next, out, look, t_start, per_work, fixed_share,
                      &ran);
        if (!st && ran) {
            /* Holm over every sampler's claims at this look's level; a claim
             * decided at an earlier look keeps that look's verdict. */
            aniso_verify_holm_rules(out, count, &rules);
            for (i = 0; i < count; i++)
                for (j = 0; j < out[i]->nclaims && j < nsaved[i]; j++)
                    if (decided(saved[i][j].verdict))
                        out[i]->claims[j] = saved[i][j];
            memcpy(cur, next, count * sizeof *cur);
        }
        free_saved(saved, count);
        if (!ran)
            break;
    }
    free(cur);
    free(next);
    if (st)
        for (i = 0; i < count; i++) {
            aniso_verify_result_free(out[i]);
            out[i] = NULL;
        }
    return st;
}
