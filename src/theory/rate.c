/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* rate.c: symbolic rates, their combination, fits, and numeric
 * confirmation (see rate.h). */
#include <config.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "../core/error.h"
#include "../core/numeric.h"
#include "model.h"
#include "rate.h"

/* ---- Small rational helpers ------------------------------------------------ */

/* gcd(a, b), and 1 for gcd(0, 0): a divisor that leaves 0/x alone. */
static long
gcdl(long a, long b)
{
    long g = aniso_numeric_gcd(a, b);
    return g ? g : 1;
}

static void
reduce(long *num, long *den)
{
    long g;
    if (*den < 0) {
        *den = -*den;
        *num = -*num;
    }
    g = gcdl(*num, *den);
    *num /= g;
    *den /= g;
}

int
aniso_rate_class_parse(const char *s, aniso_rate_class *cls)
{
    if (s && strcasecmp(s, "worst") == 0) {
        *cls = ANISO_RATE_WORST;
        return ANISO_SUCCESS;
    }
    if (s && strcasecmp(s, "best") == 0) {
        *cls = ANISO_RATE_BEST;
        return ANISO_SUCCESS;
    }
    return aniso_error(ANISO_EINVAL, "integrand class must be 'worst' or 'best', not '%s'",
                       s ? s : "");
}

const char *
aniso_rate_class_name(aniso_rate_class cls)
{
    return cls == ANISO_RATE_BEST ? "best" : "worst";
}

/* A decimal "[-]ddd[.ddd][e[+-]dd]" as num/den, exactly. */
static int
parse_decimal(const char *s, const char *end, long *num, long *den)
{
    const char *p = s;
    long n = 0, dn = 1;
    int neg = 0, digits = 0, any = 0;
    long ex = 0;
    if (p < end && (*p == '-' || *p == '+')) {
        neg = *p == '-';
        p++;
    }
    while (p < end && isdigit((unsigned char) *p)) {
        if (++digits > 15)
            return ANISO_EINVAL;
        n = n * 10 + (*p - '0');
        p++;
        any = 1;
    }
    if (p < end && *p == '.') {
        p++;
        while (p < end && isdigit((unsigned char) *p)) {
            if (++digits > 15)
                return ANISO_EINVAL;
            n = n * 10 + (*p - '0');
            dn *= 10;
            p++;
            any = 1;
        }
    }
    if (!any)
        return ANISO_EINVAL;
    if (p < end && (*p == 'e' || *p == 'E')) {
        char buf[16];
        size_t len;
        char *q;
        p++;
        len = (size_t) (end - p);
        if (len == 0 || len >= sizeof buf)
            return ANISO_EINVAL;
        memcpy(buf, p, len);
        buf[len] = '\0';
        errno = 0;
        ex = strtol(buf, &q, 10);
        if (errno || *q || ex > 15 || ex < -15)
            return ANISO_EINVAL;
        p = end;
    }
    if (p != end)
        return ANISO_EINVAL;
    for (; ex > 0; ex--) {
        if (n > 100000000000000L)
            return ANISO_EINVAL;
        n *= 10;
    }
    for (; ex < 0; ex++) {
        if (dn > 100000000000000L)
            return ANISO_EINVAL;
        dn *= 10;
    }
    *num = neg ? -n : n;
    *den = dn;
    reduce(num, den);
    return ANISO_SUCCESS;
}

int
aniso_rate_parse_rational(const char *s, long *num, long *den)
{
    const char *slash, *end;
    long n1, d1, n2, d2;
    if (!s || !*s)
        return aniso_error(ANISO_EINVAL, "empty number");
    end = s + strlen(s);
    slash = strchr(s, '/');
    if (!slash) {
        if (parse_decimal(s, end, num, den))
            return aniso_error(ANISO_EINVAL, "'%s' is not a number (write 2, 0.5 or 3/2)", s);
        return ANISO_SUCCESS;
    }
    if (parse_decimal(s, slash, &n1, &d1) || parse_decimal(slash + 1, end, &n2, &d2) || n2 == 0)
        return aniso_error(ANISO_EINVAL, "'%s' is not a fraction (write 3/2)", s);
    if (__builtin_mul_overflow(n1, d2, num) || __builtin_mul_overflow(d1, n2, den))
        return aniso_error(ANISO_EINVAL, "'%s': numbers too large", s);
    reduce(num, den);
    return ANISO_SUCCESS;
}

/* Best fraction n/d for x with d <= maxden (continued fractions). */
static void
to_fraction(double x, long maxden, long *num, long *den)
{
    long h0 = 0, h1 = 1, k0 = 1, k1 = 0;
    double r = x;
    int i;
    for (i = 0; i < 64; i++) {
        double a = floor(r);
        long ai, h2, k2;
        if (fabs(a) > 1e15)
            break;
        ai = (long) a;
        h2 = ai * h1 + h0;
        k2 = ai * k1 + k0;
        if (k2 > maxden || k2 <= 0)
            break;
        h0 = h1;
        h1 = h2;
        k0 = k1;
        k1 = k2;
        if (fabs(r - a) < 1e-15)
            break;
        r = 1.0 / (r - a);
    }
    if (k1 == 0) {
        h1 = (long) llround(x);
        k1 = 1;
    }
    *num = h1;
    *den = k1;
    reduce(num, den);
}

/* ---- Prediction ---------------------------------------------------------------- */

int
aniso_rate_predict_q(aniso_rate_class cls, long b_num, long b_den, unsigned d, long c_num,
                     long c_den, aniso_rate *rate)
{
    long t1, t2, pn, pd;
    int cmp1;

    if (b_den == 0 || c_den == 0)
        return aniso_error(ANISO_EINVAL, "aniso_rate_predict: zero denominator");
    reduce(&b_num, &b_den);
    reduce(&c_num, &c_den);
    if (b_num < 0)
        return aniso_error(ANISO_EINVAL, "aniso_rate_predict: b must be >= 0");
    if (c_num < 0)
        return aniso_error(ANISO_EINVAL, "aniso_rate_predict: c must be >= 0");
    if (d < 1)
        return aniso_error(ANISO_EINVAL, "aniso_rate_predict: d must be >= 1");
    if (cls != ANISO_RATE_WORST && cls != ANISO_RATE_BEST)
        return aniso_error(ANISO_EINVAL, "aniso_rate_predict: unknown class");
    memset(rate, 0, sizeof *rate);
    rate->exact = 1;
    if (c_num == 0 || b_num == 0) {
        rate->p_num = 1;
        rate->p_den = 1;
        rate->q = 0;
        rate->regime = b_num == 0 ? "b = 0" : "c = 0";
    } else {
        cmp1 = b_num > b_den ? 1 : b_num < b_den ? -1 : 0;
        if (cls == ANISO_RATE_WORST && cmp1 >= 0) {
            /* p = 1 + c */
            if (__builtin_add_overflow(c_den, c_num, &pn))
                return aniso_error(ANISO_EINVAL, "aniso_rate_predict: numbers too large");
            pd = c_den;
            rate->q = cmp1 == 0 ? 1 : 0;
            rate->regime = cmp1 == 0 ? "b = 1" : "b > 1";
        } else {
            /* p = 1 + b c */
            if (__builtin_mul_overflow(b_den, c_den, &pd)
                || __builtin_mul_overflow(b_num, c_num, &t1)
                || __builtin_add_overflow(pd, t1, &t2))
                return aniso_error(ANISO_EINVAL, "aniso_rate_predict: numbers too large");
            pn = t2;
            rate->q = 0;
            rate->regime = cls == ANISO_RATE_WORST ? "0 < b < 1" : "b > 0";
        }
        reduce(&pn, &pd);
        rate->p_num = pn;
        rate->p_den = pd;
    }
    rate->p = (double) rate->p_num / (double) rate->p_den;
    return ANISO_SUCCESS;
}

/* x as an exact fraction with den <= 10^6 if it is one (to 1e-12). */
static int
exact_fraction(double x, long *num, long *den)
{
    to_fraction(x, 1000000, num, den);
    return fabs(x - (double) *num / (double) *den) <= 1e-12 * fmax(1.0, fabs(x));
}

int
aniso_rate_predict(aniso_rate_class cls, double b, unsigned d, double c, aniso_rate *rate)
{
    long bn, bd, cn, cd;
    int st;
    if (!isfinite(b) || !isfinite(c) || b < 0 || c < 0)
        return aniso_error(ANISO_EINVAL, "aniso_rate_predict: need finite b >= 0, c >= 0");
    if (exact_fraction(b, &bn, &bd) && exact_fraction(c, &cn, &cd))
        return aniso_rate_predict_q(cls, bn, bd, d, cn, cd, rate);
    /* Inexact: the regimes from the doubles, p in double. */
    st = aniso_rate_predict_q(cls, 0, 1, d, 1, 1, rate); /* validates cls, d */
    if (st)
        return st;
    memset(rate, 0, sizeof *rate);
    if (b == 0 || c == 0) {
        rate->p = 1;
        rate->regime = b == 0 ? "b = 0" : "c = 0";
    } else if (cls == ANISO_RATE_WORST && b >= 1) {
        rate->p = 1 + c;
        rate->q = b == 1 ? 1 : 0;
        rate->regime = b == 1 ? "b = 1" : "b > 1";
    } else {
        rate->p = 1 + b * c;
        rate->regime = cls == ANISO_RATE_WORST ? "0 < b < 1" : "b > 0";
    }
    rate->exact = 0;
    to_fraction(rate->p, 1000, &rate->p_num, &rate->p_den);
    return ANISO_SUCCESS;
}

int
aniso_rate_format(const aniso_rate *rate, char *buf, size_t size)
{
    char p[48], lg[24] = "";
    int w;
    if (!rate->exact)
        snprintf(p, sizeof p, "%.6g", rate->p);
    else if (rate->p_den == 1)
        snprintf(p, sizeof p, "%ld", rate->p_num);
    else
        snprintf(p, sizeof p, "%ld/%ld", rate->p_num, rate->p_den);
    if (rate->q == 1)
        snprintf(lg, sizeof lg, " log N");
    else if (rate->q > 1)
        snprintf(lg, sizeof lg, " (log N)^%d", rate->q);
    w = snprintf(buf, size, "N^-%s%s", p, lg);
    if (w < 0 || (size_t) w >= size)
        return aniso_error(ANISO_EINVAL, "aniso_rate_format: buffer too small");
    return ANISO_SUCCESS;
}

int
aniso_rate_combine(aniso_rate_class cls, unsigned d, const aniso_rate_direction *dirs,
                   size_t n, aniso_rate *out, size_t *dominant)
{
    size_t i, best = (size_t) -1;
    aniso_rate r;
    int st;
    for (i = 0; i < n; i++) {
        if (!(dirs[i].measure > 0))
            continue;
        if ((st = aniso_rate_predict(cls, dirs[i].b, d, dirs[i].c, &r)))
            return aniso_error_prefix(st, "direction %zu", i + 1);
        /* the slowest rate: smallest p, then the larger log power */
        if (best == (size_t) -1 || r.p < out->p - 1e-15
            || (fabs(r.p - out->p) <= 1e-15 && r.q > out->q)) {
            *out = r;
            best = i;
        }
    }
    if (best == (size_t) -1)
        return aniso_error(ANISO_EINVAL, "aniso_rate_combine: no direction of non-zero measure");
    if (dominant)
        *dominant = best;
    return ANISO_SUCCESS;
}

/* ---- Fits ------------------------------------------------------------------------ */

/* Linear least squares of z on t: z = a + s t (s = 0 when all t are
 * equal); returns the RMS residual. */
static double
linfit(const double *t, const double *z, size_t n, double *a, double *s)
{
    aniso_numeric_line line;
    aniso_numeric_line_fit(t, z, NULL, n, &line);
    *s = line.slope;
    *a = line.intercept;
    return sqrt(line.chi2 / (double) n);
}

static double
fit_at(const double *t, const double *y, double *z, size_t n, int q, double c0, double *a,
       double *s)
{
    size_t i;
    for (i = 0; i < n; i++) {
        double l = fabs(t[i]) + c0;
        if (!(l > 0))
            return INFINITY;
        z[i] = y[i] - q * log(l);
    }
    return linfit(t, z, n, a, s);
}

int
aniso_rate_fit(const double *t, const double *y, size_t n, int q, double c0_lo, double c0_hi,
               aniso_rate_fit_result *out)
{
    double *z, best = INFINITY, bc = 0, a, s, lo, hi;
    size_t i;
    const size_t grid = 240;
    if (n < 3)
        return aniso_error(ANISO_EINVAL, "aniso_rate_fit: need at least 3 points");
    for (i = 0; i < n; i++)
        if (!isfinite(t[i]) || !isfinite(y[i]))
            return aniso_error(ANISO_EDOM, "aniso_rate_fit: point %zu is not finite", i + 1);
    z = malloc(n * sizeof *z);
    if (!z)
        return aniso_error(ANISO_ENOMEM, "aniso_rate_fit: out of memory");
    if (q == 0) {
        out->rms = fit_at(t, y, z, n, 0, 0, &out->a, &out->s);
        out->c0 = 0;
        free(z);
        return ANISO_SUCCESS;
    }
    /* Grid, then golden section around the best grid point. */
    for (i = 0; i <= grid; i++) {
        double c0 = c0_lo + (c0_hi - c0_lo) * (double) i / (double) grid;
        double r = fit_at(t, y, z, n, q, c0, &a, &s);
        if (r < best) {
            best = r;
            bc = c0;
        }
    }
    lo = fmax(c0_lo, bc - (c0_hi - c0_lo) / (double) grid);
    hi = fmin(c0_hi, bc + (c0_hi - c0_lo) / (double) grid);
    {
        const double g = 0.6180339887498949;
        double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
        double f1 = fit_at(t, y, z, n, q, x1, &a, &s), f2 = fit_at(t, y, z, n, q, x2, &a, &s);
        for (i = 0; i < 100; i++) {
            if (f1 < f2) {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - g * (hi - lo);
                f1 = fit_at(t, y, z, n, q, x1, &a, &s);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + g * (hi - lo);
                f2 = fit_at(t, y, z, n, q, x2, &a, &s);
            }
        }
        if (f1 < best) {
            best = f1;
            bc = x1;
        }
        if (f2 < best) {
            best = f2;
            bc = x2;
        }
    }
    out->rms = fit_at(t, y, z, n, q, bc, &out->a, &out->s);
    out->c0 = bc;
    free(z);
    return ANISO_SUCCESS;
}

int
aniso_rate_fit_best(const double *t, const double *y, size_t n, aniso_rate_fit_result fits[3],
                    int *q_best)
{
    double lmin = INFINITY;
    size_t i;
    int q, st;
    for (i = 0; i < n; i++)
        lmin = fmin(lmin, fabs(t[i]));
    *q_best = 0;
    for (q = 0; q < 3; q++) {
        if ((st = aniso_rate_fit(t, y, n, q, -0.5 * lmin, lmin, &fits[q])))
            return st;
        if (fits[q].rms < fits[*q_best].rms)
            *q_best = q;
    }
    return ANISO_SUCCESS;
}

/* ---- Numeric confirmation ---------------------------------------------------------- */

void
aniso_rate_confirmation_clear(aniso_rate_confirmation *cf)
{
    if (!cf)
        return;
    free(cf->model);
    cf->model = NULL;
}

int
aniso_rate_confirm(aniso_rate_class cls, double b, unsigned d, double c,
                   const aniso_rate *rate, const aniso_rate_confirm_options *opt_in,
                   aniso_rate_confirmation *out)
{
    aniso_rate_confirm_options opt;
    aniso_model_spectrum *pf = NULL;
    aniso_model_profile *ps = NULL;
    aniso_quad_workspace *w = NULL;
    aniso_quad_options qo;
    aniso_quad_result r;
    aniso_model_cone cone;
    aniso_rate_fit_result fits[3];
    double *t = NULL, *y = NULL, lo, hi;
    mpfr_t N, rk, lv;
    size_t i;
    int st = ANISO_SUCCESS, q;
    char pdesc[128], sdesc[128];

    memset(out, 0, sizeof *out);
    if (opt_in)
        opt = *opt_in;
    else
        memset(&opt, 0, sizeof opt);
    if (!opt.npoints)
        opt.npoints = 13;
    if (opt.epsrel <= 0)
        opt.epsrel = 1e-20;
    if (opt.npoints < 4)
        return aniso_error(ANISO_EINVAL, "aniso_rate_confirm: need at least 4 points");
    if (!isfinite(b) || !isfinite(c) || b < 0 || c < 0 || d < 1)
        return aniso_error(ANISO_EINVAL, "aniso_rate_confirm: need b >= 0, c >= 0, d >= 1");
    /* Sweep: far enough that the next-order term is below ~1e-6 of the
     * leading one (it decays like rho_k^-|b-1| in the worst case), and that
     * rho_k >= 2^8 in the best case (so exp(-rho_k^2) is nothing). */
    lo = opt.log2n_lo;
    hi = opt.log2n_hi;
    if (lo <= 0) {
        lo = 100;
        if (c > 0 && b > 0) {
            if (cls == ANISO_RATE_WORST) {
                if (b != 1)
                    lo = fmax(lo, 20.0 / (c * fabs(b - 1)));
                else
                    lo = fmax(lo, 10.0 / c);
            } else
                lo = fmax(lo, 8.0 / c);
        }
        lo = fmin(lo, 1e8);
    }
    if (hi <= lo)
        hi = 4 * lo;
    out->log2n_lo = lo;
    out->log2n_hi = hi;
    out->npoints = opt.npoints;

    st = cls == ANISO_RATE_WORST ? aniso_model_spectrum_worst(1, 1, d, &pf)
                                 : aniso_model_spectrum_gaussian(1, 1, &pf);
    if (st)
        return st;
    t = malloc(opt.npoints * sizeof *t);
    y = malloc(opt.npoints * sizeof *y);
    w = aniso_quad_alloc();
    if (!t || !y || !w) {
        st = aniso_error(ANISO_ENOMEM, "aniso_rate_confirm: out of memory");
        goto out;
    }
    aniso_quad_options_default(&qo);
    qo.epsrel = opt.epsrel;
    /* the model integrands are exponentials of linear functions of ln rho,
     * accurate to a few ulps: one pass per integral */
    qo.confirm = 0;
    aniso_quad_result_init(&r);
    mpfr_inits2(128, N, rk, lv, (mpfr_ptr) 0);
    cone.measure = aniso_model_sphere_area(d);
    for (i = 0; i < opt.npoints && !st; i++) {
        double L = lo + (hi - lo) * (double) i / (double) (opt.npoints - 1);
        mpfr_set_d(N, L, MPFR_RNDN);
        mpfr_exp2(N, N, MPFR_RNDN);
        mpfr_set_d(rk, L * c, MPFR_RNDN);
        mpfr_exp2(rk, rk, MPFR_RNDN);
        aniso_model_profile_free(ps);
        ps = NULL;
        if ((st = aniso_model_profile_monomial_mpfr(1, b, rk, &ps)))
            break;
        cone.profile = ps;
        if ((st = aniso_model_variance(&cone, 1, pf, d, N, &qo, w, &r)))
            break;
        mpfr_log(lv, r.value, MPFR_RNDN);
        t[i] = L * M_LN2;
        y[i] = mpfr_get_d(lv, MPFR_RNDN);
    }
    mpfr_clears(N, rk, lv, (mpfr_ptr) 0);
    aniso_quad_result_clear(&r);
    if (st)
        goto out;
    if ((st = aniso_rate_fit_best(t, y, opt.npoints, fits, &out->q_fit)))
        goto out;
    for (q = 0; q < 3; q++) {
        out->p_fit[q] = -fits[q].s;
        out->rms[q] = fits[q].rms;
        out->c0[q] = fits[q].c0;
    }
    q = rate->q < 3 ? rate->q : 2;
    out->p_err = fabs(out->p_fit[q] - rate->p);
    out->pass = out->q_fit == rate->q && out->p_err <= 0.01;
    if (ps)
        aniso_model_profile_describe(ps, pdesc, sizeof pdesc);
    aniso_model_spectrum_describe(pf, sdesc, sizeof sdesc);
    {
        char model[1024];
        snprintf(model, sizeof model,
                 "monomial profile gamma=1 b=%g rho_k=N^%g x %s over S^%u, N = 2^%.6g .. "
                 "2^%.6g (%zu points), fit C N^-p (ln N + c0)^q, q = 0, 1, 2", b, c, sdesc,
                 d - 1, lo, hi, opt.npoints);
        if (!(out->model = strdup(model)))
            st = aniso_error(ANISO_ENOMEM, "out of memory");
    }
out:
    aniso_model_profile_free(ps);
    aniso_model_spectrum_free(pf);
    aniso_quad_free(w);
    free(t);
    free(y);
    return st;
}
