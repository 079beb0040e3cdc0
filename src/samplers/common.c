/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* samplers/common.c: helpers shared by the built-in samplers (see common.h). */
#include <config.h>

#include <math.h>

#include "../core/error.h"
#include "../core/pointset.h"
#include "../core/rng.h"
#include "common.h"

/* ---- random numbers --------------------------------------------------- */

int
aniso_smp_rng_alloc(uint64_t seed, size_t realization, gsl_rng **out)
{
    *out = aniso_rng_alloc(seed, (uint64_t) realization);
    if (!*out)
        return aniso_error(ANISO_ENOMEM, "out of memory allocating a random number generator");
    return ANISO_SUCCESS;
}

uint32_t
aniso_smp_uniform_int(gsl_rng *r, uint32_t n)
{
    uint64_t prod;
    uint32_t low;

    if (r->type->min != 0 || r->type->max != 0xffffffffUL)
        return (uint32_t) gsl_rng_uniform_int(r, n);
    prod = (uint64_t) (uint32_t) gsl_rng_get(r) * n;
    low = (uint32_t) prod;
    if (low < n) {
        /* Reject the 2^32 mod n values that would favour small results. */
        uint32_t threshold = (uint32_t) (-n) % n;
        while (low < threshold) {
            prod = (uint64_t) (uint32_t) gsl_rng_get(r) * n;
            low = (uint32_t) prod;
        }
    }
    return (uint32_t) (prod >> 32);
}

void
aniso_smp_random_perm(gsl_rng *r, uint32_t *a, size_t n)
{
    size_t i;

    for (i = 0; i < n; i++) {
        uint32_t j = aniso_smp_uniform_int(r, (uint32_t) i + 1);
        a[i] = a[j];
        a[j] = (uint32_t) i;
    }
}

void
aniso_smp_shuffle_rows(gsl_rng *r, double *out, size_t n, size_t stride, size_t cols)
{
    size_t i, c;

    for (i = n; i > 1; i--) {
        size_t j = aniso_smp_uniform_int(r, (uint32_t) i);
        double *a = out + (i - 1) * stride, *b = out + j * stride;
        for (c = 0; c < cols; c++) {
            double t = a[c];
            a[c] = b[c];
            b[c] = t;
        }
    }
}

/* ---- strata ------------------------------------------------------------- */

double
aniso_smp_stratum_fix(double x, size_t c, size_t n)
{
    double lo = (double) c, hi = (double) c + 1.0, dn = (double) n;

    /* fma rounds once, so the sign of x n - c is exact. */
    while (fma(x, dn, -hi) >= 0.0)
        x = nextafter(x, 0.0);
    while (fma(x, dn, -lo) < 0.0)
        x = nextafter(x, 1.0);
    return x < 1.0 ? x : ANISO_SMP_BELOW_ONE;
}

/* ---- N rules -------------------------------------------------------------- */

int
aniso_smp_n_any_ok(size_t n, size_t d)
{
    (void) d;
    return n >= 1;
}

size_t
aniso_smp_n_any_round(size_t n, size_t d)
{
    (void) d;
    return n ? n : 1;
}

size_t
aniso_smp_ipow(size_t m, size_t k)
{
    size_t p = 1;

    while (k--) {
        if (m && p > SIZE_MAX / m)
            return SIZE_MAX;
        p *= m;
    }
    return p;
}

/* floor(n^(1/d)). */
static size_t
iroot_floor(size_t n, size_t d)
{
    size_t m;

    if (d == 1)
        return n;
    m = (size_t) floor(pow((double) n, 1.0 / (double) d));
    while (m > 0 && aniso_smp_ipow(m, d) > n)
        m--;
    while (aniso_smp_ipow(m + 1, d) <= n)
        m++;
    return m;
}

int
aniso_smp_n_power_ok(size_t n, size_t d)
{
    return n >= 1 && d >= 1 && aniso_smp_ipow(iroot_floor(n, d), d) == n;
}

size_t
aniso_smp_n_power_round(size_t n, size_t d)
{
    size_t m, lo, hi;

    if (n <= 1 || d == 0)
        return 1;
    m = iroot_floor(n, d);
    lo = aniso_smp_ipow(m, d);
    if (lo == n)
        return n;
    hi = aniso_smp_ipow(m + 1, d);
    if (hi == SIZE_MAX)
        return lo;
    return (hi - n <= n - lo) ? hi : lo;
}

size_t
aniso_smp_isqrt(size_t n)
{
    return iroot_floor(n, 2);
}

int
aniso_smp_mj_factor(size_t n, size_t *m_out, size_t *k_out)
{
    size_t m;

    if (n == 0)
        return 0;
    for (m = aniso_smp_isqrt(n); m >= 1; m--) {
        if (n % m == 0) {
            size_t k = n / m;
            if (k > 2 * m)
                return 0;
            if (m_out)
                *m_out = m;
            if (k_out)
                *k_out = k;
            return 1;
        }
        /* Every smaller divisor m' gives n / m' >= n / m > 2 m' once
         * 2 m^2 < n; stop early. */
        if (2 * (m - 1) * (m - 1) < n)
            return 0;
    }
    return 0;
}

size_t
aniso_smp_mj_round(size_t n)
{
    size_t best = 0, best_dist = SIZE_MAX, m, m_lo, m_hi, r;

    if (n <= 1)
        return 1;
    if (aniso_smp_mj_factor(n, NULL, NULL))
        return n;
    /* The nearest valid N is m k with m <= k <= 2 m; it is within the gap
     * between consecutive squares of n, so m lies between sqrt((n - gap)/2)
     * and sqrt(n + gap). */
    r = aniso_smp_isqrt(n);
    m_lo = aniso_smp_isqrt((n > 2 * r + 2 ? n - 2 * r - 2 : 0) / 2);
    m_hi = aniso_smp_isqrt(n + 2 * r + 3) + 1;
    if (m_lo < 1)
        m_lo = 1;
    for (m = m_lo; m <= m_hi; m++) {
        size_t q = n / m, cand[2], i;
        cand[0] = q;
        cand[1] = q + 1;
        for (i = 0; i < 2; i++) {
            size_t k = cand[i], v, dist;
            if (k < m)
                k = m;
            if (k > 2 * m)
                k = 2 * m;
            v = m * k;
            dist = v > n ? v - n : n - v;
            if (dist < best_dist || (dist == best_dist && v > best)) {
                best = v;
                best_dist = dist;
            }
        }
    }
    return best;
}

/* ---- shared 2-D constructions ---------------------------------------------- */

void
aniso_smp_jitter_fill(gsl_rng *r, size_t m, size_t d, double *out, size_t stride)
{
    size_t n = aniso_smp_ipow(m, d), k, j;
    size_t cell[ANISO_MAX_DIM];
    double inv_m = 1.0 / (double) m;

    if (d == 2) {
        /* The common case, without the odometer. */
        size_t i0, i1;
        for (i1 = 0, k = 0; i1 < m; i1++)
            for (i0 = 0; i0 < m; i0++, k++) {
                double *x = out + k * stride;
                x[0] = aniso_smp_stratum(i0, gsl_rng_uniform(r), m, inv_m);
                x[1] = aniso_smp_stratum(i1, gsl_rng_uniform(r), m, inv_m);
            }
        return;
    }
    for (j = 0; j < d; j++)
        cell[j] = 0;
    for (k = 0; k < n; k++) {
        double *x = out + k * stride;
        for (j = 0; j < d; j++)
            x[j] = aniso_smp_stratum(cell[j], gsl_rng_uniform(r), m, inv_m);
        for (j = 0; j < d && ++cell[j] == m; j++)
            cell[j] = 0;
    }
}

void
aniso_smp_multijitter_fill(gsl_rng *r, size_t m, size_t k, double *out, size_t stride,
                           uint32_t *scratch)
{
    size_t n = m * k, i, j;
    uint32_t *sx = scratch;     /* sx[i * k + j]: x sub-column of cell (i, j) */
    uint32_t *sy = scratch + n; /* the current row's y sub-rows */
    double inv_n = 1.0 / (double) n;

    for (i = 0; i < m; i++)
        aniso_smp_random_perm(r, sx + i * k, k);
    for (j = 0; j < k; j++) {
        aniso_smp_random_perm(r, sy, m);
        for (i = 0; i < m; i++) {
            double *x = out + (j * m + i) * stride;
            /* x = (i + (sx + r1)/k)/m, y = (j + (sy + r2)/m)/k, written as
             * strata of width 1/n. */
            x[0] = aniso_smp_stratum(i * k + sx[i * k + j], gsl_rng_uniform(r), n, inv_n);
            x[1] = aniso_smp_stratum(j * m + sy[i], gsl_rng_uniform(r), n, inv_n);
        }
    }
}

void
aniso_smp_cmj_fill(size_t n, uint32_t p, double *out, size_t stride)
{
    uint32_t nn = (uint32_t) n;
    uint32_t m = (uint32_t) aniso_smp_isqrt(n);
    uint32_t k = (nn + m - 1) / m;
    size_t mk = (size_t) m * k, s;
    double inv_n = 1.0 / (double) n, inv_mk = 1.0 / (double) mk;
    uint32_t p_order = p * 0x51633e2dU, p_sx = p * 0x68bc21ebU, p_sy = p * 0x02e5be93U;
    uint32_t p_jx = p * 0x967a889bU, p_jy = p * 0x368cc8b7U;

    for (s = 0; s < n; s++) {
        uint32_t t = aniso_smp_cmj_permute((uint32_t) s, nn, p_order);
        uint32_t sx = aniso_smp_cmj_permute(t % m, m, p_sx);
        uint32_t sy = aniso_smp_cmj_permute(t / m, k, p_sy);
        double jx = aniso_smp_cmj_randfloat(t, p_jx);
        double jy = aniso_smp_cmj_randfloat(t, p_jy);
        double *x = out + s * stride;
        /* x = (sx + (sy + jx)/k)/m: stratum sx k + sy of width 1/(m k);
         * y = (t + jy)/n. */
        x[0] = aniso_smp_stratum((size_t) sx * k + sy, jx, mk, inv_mk);
        x[1] = aniso_smp_stratum(t, jy, n, inv_n);
    }
}
