/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* discrepancy.c: Warnock's and Hickernell's L2 discrepancies (see
 * discrepancy.h). */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "../core/error.h"
#include "discrepancy.h"

static const char *const kind_names[ANISO_DISC_KINDS] = { "l2-star", "centered",
                                                          "wrap-around" };

const char *
aniso_discrepancy_kind_name(aniso_disc_kind k)
{
    return (unsigned) k < ANISO_DISC_KINDS ? kind_names[k] : "unknown";
}

int
aniso_discrepancy_kind_parse(const char *s, aniso_disc_kind *k)
{
    static const struct { const char *name; aniso_disc_kind kind; } names[] = {
        { "l2-star", ANISO_DISC_STAR }, { "star", ANISO_DISC_STAR },
        { "centered", ANISO_DISC_CENTERED }, { "centred", ANISO_DISC_CENTERED },
        { "wrap-around", ANISO_DISC_WRAP }, { "wrap", ANISO_DISC_WRAP }
    };
    size_t i;
    for (i = 0; i < sizeof names / sizeof names[0]; i++)
        if (!strcmp(s, names[i].name)) {
            *k = names[i].kind;
            return ANISO_SUCCESS;
        }
    return aniso_error(ANISO_EINVAL, "unknown discrepancy '%s' (known: l2-star, centered, "
                       "wrap-around)", s);
}

/* Neumaier's compensated sum: s + c carries the rounding of every add. */
typedef struct { double s, c; } csum;

static inline void
csum_add(csum *a, double x)
{
    double t = a->s + x;
    if (fabs(a->s) >= fabs(x))
        a->c += (a->s - t) + x;
    else
        a->c += (x - t) + a->s;
    a->s = t;
}

/* The pair kernels prod_k K(x_ik, x_jk) of each kind. */
static inline double
k_star(const double *a, const double *b, size_t d)
{
    double p = 1.0;
    size_t k;
    for (k = 0; k < d; k++)
        p *= 1.0 - (a[k] > b[k] ? a[k] : b[k]);
    return p;
}

static inline double
k_centered(const double *a, const double *b, size_t d)
{
    double p = 1.0;
    size_t k;
    for (k = 0; k < d; k++)
        p *= 1.0 + 0.5 * fabs(a[k] - 0.5) + 0.5 * fabs(b[k] - 0.5) - 0.5 * fabs(a[k] - b[k]);
    return p;
}

static inline double
k_wrap(const double *a, const double *b, size_t d)
{
    double p = 1.0;
    size_t k;
    for (k = 0; k < d; k++) {
        double t = fabs(a[k] - b[k]);
        p *= 1.5 - t * (1.0 - t);
    }
    return p;
}

static inline double
kernel(const double *a, const double *b, size_t d, aniso_disc_kind kind)
{
    return kind == ANISO_DISC_STAR ? k_star(a, b, d)
         : kind == ANISO_DISC_CENTERED ? k_centered(a, b, d) : k_wrap(a, b, d);
}

/* sum_{j > i} K(i, j) by Kahan's compensated sum: every kernel value is
 * positive (each factor is), so the branch-free form is as accurate as
 * Neumaier's.  Four sums over j mod 4, joined in a fixed order: a single
 * sum's dependency chain (four adds per pair) and not the kernel was what
 * bounded the speed.  One loop per kind, so the kind is not tested per
 * pair. */
#define ROW_SUM(NAME, K)                                                                      \
    static double NAME(const double *x, size_t i, size_t n, size_t d)                         \
    {                                                                                         \
        const double *a = x + i * d;                                                          \
        double s[4] = { 0.0, 0.0, 0.0, 0.0 }, c[4] = { 0.0, 0.0, 0.0, 0.0 };                  \
        size_t j = i + 1, l;                                                                  \
        csum all = { 0.0, 0.0 };                                                              \
        for (; j + 4 <= n; j += 4)                                                            \
            for (l = 0; l < 4; l++) {                                                         \
                double y = K(a, x + (j + l) * d, d) - c[l], t = s[l] + y;                     \
                c[l] = (t - s[l]) - y;                                                        \
                s[l] = t;                                                                     \
            }                                                                                 \
        for (l = 0; j < n; j++, l++) {                                                        \
            double y = K(a, x + j * d, d) - c[l], t = s[l] + y;                               \
            c[l] = (t - s[l]) - y;                                                            \
            s[l] = t;                                                                         \
        }                                                                                     \
        for (l = 0; l < 4; l++) {                                                             \
            csum_add(&all, s[l]);                                                             \
            csum_add(&all, -c[l]);                                                            \
        }                                                                                     \
        return all.s + all.c;                                                                 \
    }
ROW_SUM(row_star, k_star)
ROW_SUM(row_centered, k_centered)
ROW_SUM(row_wrap, k_wrap)

/* The one-point term prod_k g(x_ik) (0 for wrap-around, which has none). */
static inline double
single(const double *a, size_t d, aniso_disc_kind kind)
{
    double p = 1.0;
    size_t k;

    if (kind == ANISO_DISC_STAR) {
        for (k = 0; k < d; k++)
            p *= 1.0 - a[k] * a[k];
    } else if (kind == ANISO_DISC_CENTERED) {
        for (k = 0; k < d; k++) {
            double z = fabs(a[k] - 0.5);
            p *= 1.0 + 0.5 * z - 0.5 * z * z;
        }
    } else {
        p = 0.0;
    }
    return p;
}

static int
check_input(const double *x, size_t n, size_t d)
{
    size_t i;
    if (n == 0)
        return aniso_error(ANISO_EINVAL, "discrepancy: no points");
    if (d < 1 || d > ANISO_DISC_MAX_DIM)
        return aniso_error(ANISO_ENOTSUP, "discrepancy: %zu dimensions (1 to %d supported)", d,
                           ANISO_DISC_MAX_DIM);
    if (n > ANISO_DISC_MAX_N)
        return aniso_error(ANISO_EINVAL, "discrepancy: N = %zu exceeds %zu (the cost is "
                           "O(N^2 d))", n, ANISO_DISC_MAX_N);
    for (i = 0; i < n * d; i++)
        if (!(x[i] >= 0.0 && x[i] <= 1.0))
            return aniso_error(ANISO_EINVAL, "discrepancy: point %zu, coordinate %zu = %g is "
                               "outside [0,1]", i / d + 1, i % d + 1, x[i]);
    return ANISO_SUCCESS;
}

int
aniso_discrepancy_squared(const double *x, size_t n, size_t d, aniso_disc_kind kind,
                          double *d2)
{
    double *row, dn = (double) n, c0, c1;
    csum pairs = { 0.0, 0.0 }, ones = { 0.0, 0.0 };
    long i;
    int status = check_input(x, n, d);

    if (status)
        return status;
    if ((unsigned) kind >= ANISO_DISC_KINDS)
        return aniso_error(ANISO_EINVAL, "discrepancy: unknown kind %d", (int) kind);
    row = malloc(n * sizeof *row);
    if (!row)
        return aniso_error(ANISO_ENOMEM, "discrepancy: out of memory for N = %zu", n);
    /* row[i] = K(i,i) + 2 sum_{j>i} K(i,j); rows shrink, so deal them
     * dynamically.  One thread per row: the bits do not depend on the
     * schedule. */
#pragma omp parallel for schedule(dynamic, 16)
    for (i = 0; i < (long) n; i++) {
        const double *a = x + (size_t) i * d;
        double r = kind == ANISO_DISC_STAR ? row_star(x, (size_t) i, n, d)
                 : kind == ANISO_DISC_CENTERED ? row_centered(x, (size_t) i, n, d)
                 : row_wrap(x, (size_t) i, n, d);
        row[i] = 2.0 * r + kernel(a, a, d, kind);
    }
    for (i = 0; i < (long) n; i++) {
        csum_add(&pairs, row[i]);
        csum_add(&ones, single(x + (size_t) i * d, d, kind));
    }
    free(row);
    switch (kind) {
    case ANISO_DISC_STAR:
        c0 = pow(3.0, -(double) d);
        c1 = pow(2.0, 1.0 - (double) d);
        break;
    case ANISO_DISC_CENTERED:
        c0 = pow(13.0 / 12.0, (double) d);
        c1 = 2.0;
        break;
    default:
        c0 = -pow(4.0 / 3.0, (double) d);
        c1 = 0.0;
        break;
    }
    {
        /* The three terms nearly cancel for good sets: add them in
         * compensated form too. */
        csum t = { 0.0, 0.0 };
        csum_add(&t, c0);
        csum_add(&t, -c1 * ones.s / dn);
        csum_add(&t, -c1 * ones.c / dn);
        csum_add(&t, pairs.s / (dn * dn));
        csum_add(&t, pairs.c / (dn * dn));
        *d2 = t.s + t.c;
    }
    return ANISO_SUCCESS;
}

double
aniso_discrepancy_random_mean(aniso_disc_kind kind, size_t d)
{
    double dd = (double) d;
    /* D^2 = c0 - (2/N) sum g + N^-2 sum K; for i.i.d. uniform points
     * c0 - 2 E g + E K(x, y) = 0, so E[D^2] = (E K(x, x) - E K(x, y)) / N. */
    switch (kind) {
    case ANISO_DISC_STAR: return pow(2.0, -dd) - pow(3.0, -dd);
    case ANISO_DISC_CENTERED: return pow(1.25, dd) - pow(13.0 / 12.0, dd);
    default: return pow(1.5, dd) - pow(4.0 / 3.0, dd);
    }
}

int
aniso_discrepancy_pointset(const aniso_pointset *ps, aniso_disc_kind kind, double *d2)
{
    size_t r, R = aniso_pointset_realizations(ps);
    for (r = 0; r < R; r++) {
        int st = aniso_discrepancy_squared(aniso_pointset_const_data(ps, r),
                                           aniso_pointset_n(ps), aniso_pointset_dim(ps),
                                           kind, d2 + r);
        if (st)
            return aniso_error_prefix(st, "realisation %zu", r + 1);
    }
    return ANISO_SUCCESS;
}

static int
sweep_alloc(size_t count, size_t R, aniso_disc_kind kind, aniso_discrepancy_sweep **out)
{
    aniso_discrepancy_sweep *sw = calloc(1, sizeof *sw);
    if (!sw)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    sw->kind = kind;
    sw->count = count;
    sw->realizations = R;
    sw->n = calloc(count ? count : 1, sizeof *sw->n);
    sw->d2_mean = calloc(count ? count : 1, sizeof *sw->d2_mean);
    sw->d2_se = calloc(count ? count : 1, sizeof *sw->d2_se);
    sw->rms = calloc(count ? count : 1, sizeof *sw->rms);
    if (!sw->n || !sw->d2_mean || !sw->d2_se || !sw->rms) {
        aniso_discrepancy_sweep_free(sw);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    *out = sw;
    return ANISO_SUCCESS;
}

/* Entry k of the sweep from the R values of D^2. */
static void
sweep_entry(aniso_discrepancy_sweep *sw, size_t k, size_t n, const double *d2, size_t R)
{
    double m = 0.0, v = 0.0;
    size_t r;
    for (r = 0; r < R; r++)
        m += d2[r];
    m /= (double) R;
    for (r = 0; r < R; r++)
        v += (d2[r] - m) * (d2[r] - m);
    sw->n[k] = n;
    sw->d2_mean[k] = m;
    sw->d2_se[k] = R > 1 ? sqrt(v / (double) (R - 1) / (double) R) : 0.0;
    sw->rms[k] = sqrt(m > 0.0 ? m : 0.0);
}

/* The slope of log rms on log N: equal weights and an interval from the
 * fit's residuals (t quantile).  Weights from each N's own standard error
 * would correlate with its estimate (a low D^2 tends to come with a low
 * se); with one R for every N, equal weights are what the per-N errors
 * imply anyway (D^2's relative spread hardly depends on N).  For random
 * points (E[T^2] = 0.1389 / N in 2-D exactly) seeds 5 and 7 at R = 128 over
 * N = 16..4096 give -0.511 [-0.522, -0.501] and -0.493 [-0.509, -0.477]. */
static void
sweep_fit(aniso_discrepancy_sweep *sw, double level)
{
    double *x = malloc(sw->count * sizeof *x);
    size_t k;

    sw->have_slope = 0;
    if (!x || sw->count < 2) {
        free(x);
        return;
    }
    for (k = 0; k < sw->count; k++)
        x[k] = (double) sw->n[k];
    sw->have_slope = aniso_fit_loglog(x, sw->rms, NULL, sw->count, level, 1, &sw->slope) ==
                     ANISO_SUCCESS;
    free(x);
}

int
aniso_discrepancy_sweep_sets(const aniso_pointset *const *sets, size_t count,
                             aniso_disc_kind kind, double level,
                             aniso_discrepancy_sweep **out)
{
    aniso_discrepancy_sweep *sw;
    size_t k, Rmax = 0;
    double *d2;
    int st;

    for (k = 0; k < count; k++)
        if (aniso_pointset_realizations(sets[k]) > Rmax)
            Rmax = aniso_pointset_realizations(sets[k]);
    if ((st = sweep_alloc(count, Rmax, kind, &sw)))
        return st;
    d2 = malloc((Rmax ? Rmax : 1) * sizeof *d2);
    if (!d2) {
        aniso_discrepancy_sweep_free(sw);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    for (k = 0; k < count; k++) {
        size_t R = aniso_pointset_realizations(sets[k]);
        if ((st = aniso_discrepancy_pointset(sets[k], kind, d2))) {
            free(d2);
            aniso_discrepancy_sweep_free(sw);
            return aniso_error_prefix(st, "N = %zu", aniso_pointset_n(sets[k]));
        }
        sweep_entry(sw, k, aniso_pointset_n(sets[k]), d2, R);
    }
    free(d2);
    sweep_fit(sw, level);
    *out = sw;
    return ANISO_SUCCESS;
}

int
aniso_discrepancy_sweep_run(aniso_sampler *s, const size_t *ns, size_t count, size_t R,
                            uint64_t seed, aniso_disc_kind kind, double level,
                            aniso_discrepancy_sweep **out)
{
    aniso_discrepancy_sweep *sw;
    double *d2;
    size_t k;
    int st;

    if (R == 0)
        return aniso_error(ANISO_EINVAL, "discrepancy: no realisations");
    if (aniso_sampler_is_deterministic(s))
        R = 1;
    if ((st = sweep_alloc(count, R, kind, &sw)))
        return st;
    d2 = malloc(R * sizeof *d2);
    if (!d2) {
        aniso_discrepancy_sweep_free(sw);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    for (k = 0; k < count; k++) {
        aniso_pointset *ps = NULL;
        st = aniso_sampler_generate(s, ns[k], R, seed, &ps);
        if (!st)
            st = aniso_discrepancy_pointset(ps, kind, d2);
        aniso_pointset_free(ps);
        if (st) {
            free(d2);
            aniso_discrepancy_sweep_free(sw);
            return aniso_error_prefix(st, "N = %zu", ns[k]);
        }
        sweep_entry(sw, k, ns[k], d2, R);
    }
    free(d2);
    sweep_fit(sw, level);
    *out = sw;
    return ANISO_SUCCESS;
}

void
aniso_discrepancy_sweep_free(aniso_discrepancy_sweep *sw)
{
    if (!sw)
        return;
    free(sw->n);
    free(sw->d2_mean);
    free(sw->d2_se);
    free(sw->rms);
    free(sw);
}
