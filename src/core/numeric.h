/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* numeric.h: small numeric helpers the layers share (internal to libaniso):
 * a compensated sum, the greatest common divisor, and the one way numbers
 * are written to CSV files.  One copy each, so that every module sums,
 * reduces and prints the same bits. */
#ifndef ANISO_NUMERIC_H
#define ANISO_NUMERIC_H

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <time.h>

/* Neumaier's compensated sum: deterministic (the order of the additions
 * fixes the bits) and accurate to a few ulps whatever the magnitudes.
 * Start from {0, 0}.  Inline: it sits in the innermost loops. */
typedef struct {
    double s, c;
} aniso_numeric_sum;

static inline void
aniso_numeric_sum_add(aniso_numeric_sum *k, double x)
{
    double t = k->s + x;
    if (fabs(k->s) >= fabs(x))
        k->c += (k->s - t) + x;
    else
        k->c += (x - t) + k->s;
    k->s = t;
}

static inline double
aniso_numeric_sum_value(const aniso_numeric_sum *k)
{
    return k->s + k->c;
}

/* gcd(|a|, |b|); gcd(0, 0) = 0. */
long aniso_numeric_gcd(long a, long b);

/* v with 17 significant digits (it reads back to the same double), or
 * "nan" for a value that is not finite. */
void aniso_numeric_fput(FILE *fp, double v);

/* A weighted straight line y = intercept + slope x. */
typedef struct {
    double slope, intercept;
    double wsum;           /* sum of the weights used */
    double xmean;          /* weighted mean of x */
    double sxx;            /* weighted sum of (x - xmean)^2; slope is 0 when not > 0 */
    double chi2;           /* weighted residual sum of squares */
    size_t n;              /* points used */
} aniso_numeric_line;

/* Weighted least squares of y on x (w NULL: equal weights), by direct
 * sums around the weighted means.  Points whose x or y is not finite, or
 * whose weight is not positive and finite, are skipped.  With fewer than 2
 * points only n is set (the rest is NAN); with sxx not > 0 the slope is 0
 * and the intercept the mean of y.  The one line fitter of aniso: the
 * log-log slopes of fit.h, the variance sweeps and the rate fits all reduce
 * to it, so they share its bits. */
void aniso_numeric_line_fit(const double *x, const double *y, const double *w, size_t n,
                            aniso_numeric_line *out);

/* Seconds on the monotonic clock (for durations: timings, timeouts,
 * progress), one definition for every module that measures time. */
static inline double
aniso_numeric_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double) ts.tv_sec + 1e-9 * (double) ts.tv_nsec;
}

/* The most OpenMP threads libaniso runs per parallel region: 4 times the
 * processors this process may run on (its CPU affinity mask, else the
 * online count), at least 4.  Results do not depend on the thread count;
 * past the processors more threads only add a workspace each, and
 * libgomp crashes creating a team of 65534 or more (OMP_NUM_THREADS=65535
 * was a segfault), so the count is clamped, not trusted.  Four times, not
 * once, so that a test or a user can still oversubscribe a small machine
 * on purpose (three threads on two cores). */
int aniso_numeric_thread_cap(void);

/* Lower the calling thread's OpenMP thread count to the cap when it is
 * above it (omp_set_num_threads: the setting is per thread, so every thread
 * that enters libaniso does this once, through aniso_init() in error.h).
 * Returns the count now in force (1 without OpenMP). */
int aniso_numeric_clamp_threads(void);

/* The one escaping of user strings (aniso_pointset_escape's rule: a
 * newline becomes \n, a carriage return \r, a tab \t, a backslash \\,
 * any other control byte or DEL \xHH; other bytes stay): s escaped into
 * dst of size bytes (size > 0), cut before an escape that would not fit,
 * always terminated.  Returns the length of the whole escaped text, so
 * dst = NULL, size = 0 measures it.  Error messages (aniso_error) and
 * every header writer use it, so no name can start a line.  With
 * keep_backslash a backslash stays as it is: messages quote messages
 * (aniso_error(st, "...: %s", aniso_error_message())), and each wrapping
 * would double the backslashes of the escapes already made; a message is
 * read, never parsed back, so it needs no reversible escape. */
size_t aniso_numeric_escape(const char *s, char *dst, size_t size, int keep_backslash);

#endif /* ANISO_NUMERIC_H */
