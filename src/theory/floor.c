/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* floor.c: the rates and the cross-over N of a spectrum with a
 * low-frequency floor (floor.h, doc/theory.md "A low-frequency floor"). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_gamma.h>

#include "../core/error.h"
#include "floor.h"

/* Largest N searched for the cross-over: 2^60. */
#define LOG_N_MAX (60.0 * M_LN2)

/* integral_lo^hi rho^e d rho (hi may be INFINITY when e < -1). */
static double
power_integral(double e, double lo, double hi)
{
    if (!(hi > lo))
        return 0.0;
    if (fabs(e + 1.0) < 1e-12)
        return log(hi / lo);
    if (isinf(hi))
        return -pow(lo, e + 1.0) / (e + 1.0);
    return (pow(hi, e + 1.0) - pow(lo, e + 1.0)) / (e + 1.0);
}

/* The regularised lower incomplete gamma P(s, x), x may be INFINITY. */
static double
gamma_p(double s, double x)
{
    gsl_sf_result r;
    gsl_error_handler_t *old;
    int st;
    if (isinf(x))
        return 1.0;
    if (!(x > 0.0))
        return 0.0;
    old = gsl_set_error_handler_off();
    st = gsl_sf_gamma_inc_P_e(s, x, &r);
    gsl_set_error_handler(old);
    return st ? (x > s ? 1.0 : 0.0) : r.val;
}

/* integral_lo^hi rho^a w(rho) d rho with the class's model spectrum w. */
static double
weighted(aniso_rate_class cls, unsigned d, double a, double lo, double hi)
{
    if (!(hi > lo))
        return 0.0;
    if (cls == ANISO_RATE_BEST) {
        /* integral rho^a exp(-rho^2) = Gamma(s) / 2 [P(s, hi^2) - P(s, lo^2)], s = (a+1)/2;
         * the difference of the upper tails where both are near 1 */
        double s = 0.5 * (a + 1.0);
        double pl = gamma_p(s, lo * lo), ph = gamma_p(s, hi * hi);
        return 0.5 * gsl_sf_gamma(s) * (ph - pl);
    }
    {
        double part = 0.0;
        if (lo < 1.0)
            part += power_integral(a, lo, hi < 1.0 ? hi : 1.0);
        if (hi > 1.0)
            part += power_integral(a - (double) d - 1.0, lo > 1.0 ? lo : 1.0, hi);
        return part;
    }
}

/* A rate as text: exact ones as aniso_rate_format writes them ("N^-3/2"),
 * inexact ones (a fitted b) at three digits ("N^-1.57"). */
void
aniso_floor_rate_text(const aniso_rate *r, char *buf, size_t size)
{
    if (r->exact) {
        aniso_rate_format(r, buf, size);
        return;
    }
    if (r->q == 0)
        snprintf(buf, size, "N^-%.3g", r->p);
    else if (r->q == 1)
        snprintf(buf, size, "N^-%.3g log N", r->p);
    else
        snprintf(buf, size, "N^-%.3g (log N)^%d", r->p, r->q);
}

static int
check_model(const aniso_floor_model *m)
{
    if (!m)
        return aniso_error(ANISO_EINVAL, "floor: missing model");
    if (!(m->level > 0.0) || !(m->gamma > m->level) || !isfinite(m->gamma)
        || !(m->rho_f > 0.0) || !isfinite(m->rho_f) || !(m->b > 0.0) || !isfinite(m->b)
        || !(m->c > 0.0) || !isfinite(m->c) || !(m->n0 >= 1.0) || !isfinite(m->n0)
        || !isfinite(m->level_growth) || m->d < 1)
        return aniso_error(ANISO_EINVAL, "floor: model out of range (F = %g, gamma = %g, "
                           "rho_f = %g, b = %g, c = %g, g = %g, n0 = %g, d = %u)", m->level,
                           m->gamma, m->rho_f, m->b, m->c, m->level_growth, m->n0, m->d);
    return ANISO_SUCCESS;
}

int
aniso_floor_parts(aniso_rate_class cls, const aniso_floor_model *m, double n,
                  double *floor_part, double *power_part)
{
    double s, f, rf, k, dm1;
    int st;
    if ((st = check_model(m)))
        return st;
    if (!(n >= 1.0) || !floor_part || !power_part)
        return aniso_error(ANISO_EINVAL, "floor: N = %g (needs >= 1)", n);
    s = n / m->n0;
    f = m->level * pow(s, m->level_growth);
    rf = m->rho_f * pow(s, m->c);
    /* a floor that grew to the high level has no power law left above it */
    if (f >= m->gamma)
        f = m->gamma;
    k = rf * pow(m->gamma / f, 1.0 / m->b);
    dm1 = (double) m->d - 1.0;
    *floor_part = f * weighted(cls, m->d, dm1, 0.0, rf);
    *power_part = m->gamma * pow(k, -m->b) * weighted(cls, m->d, dm1 + m->b, rf, k)
                  + m->gamma * weighted(cls, m->d, dm1, k, INFINITY);
    return ANISO_SUCCESS;
}

/* log(floor part / power part) at ln N = t (+inf where the power part vanishes). */
static double
balance(aniso_rate_class cls, const aniso_floor_model *m, double t)
{
    double fp, pp;
    if (aniso_floor_parts(cls, m, exp(t), &fp, &pp))
        return NAN;
    if (!(pp > 0.0))
        return INFINITY;
    if (!(fp > 0.0))
        return -INFINITY;
    return log(fp / pp);
}

int
aniso_floor_predict(aniso_rate_class cls, const aniso_floor_model *m,
                    aniso_floor_prediction *out)
{
    double lo = 0.0, hi = LOG_N_MAX, hlo, hhi, fp, pp;
    int st, i;
    if (!out)
        return aniso_error(ANISO_EINVAL, "floor: missing output");
    memset(out, 0, sizeof *out);
    if ((st = check_model(m)))
        return st;
    if ((st = aniso_rate_predict(cls, m->b, m->d, m->c, &out->pre)))
        return st;
    /* the floor's rate N^-(1 - g); the slower of the two rates wins */
    if (fabs(m->level_growth) < 1e-12 || 1.0 - m->level_growth >= out->pre.p) {
        if (fabs(m->level_growth) < 1e-12) {
            out->asymptotic.p_num = 1;
            out->asymptotic.p_den = 1;
            out->asymptotic.p = 1.0;
            out->asymptotic.exact = 1;
            out->asymptotic.q = 0;
            out->asymptotic.regime = "floor";
        } else {
            out->asymptotic = out->pre;
        }
    } else {
        double p = 1.0 - m->level_growth;
        long den = 1000000, num = lround(p * (double) den);
        out->asymptotic.p_num = num;
        out->asymptotic.p_den = den;
        out->asymptotic.p = p;
        out->asymptotic.exact = 0;
        out->asymptotic.q = 0;
        out->asymptotic.regime = "floor";
    }
    if ((st = aniso_floor_parts(cls, m, m->n0, &fp, &pp)))
        return st;
    out->share_n0 = fp + pp > 0.0 ? fp / (fp + pp) : NAN;
    /* The floor's part over the power law's grows with N (rho_f moves
     * over more of the integrand's energy, the power law's part moves out
     * to where the spectrum is small): bisection on ln N. */
    hlo = balance(cls, m, lo);
    hhi = balance(cls, m, hi);
    if (isnan(hlo) || isnan(hhi))
        return aniso_error(ANISO_EINTERNAL, "floor: the parts are not finite");
    if (hlo >= 0.0) {
        out->n_cross = 1.0;
        return ANISO_SUCCESS;
    }
    if (hhi < 0.0 || strcmp(out->asymptotic.regime ? out->asymptotic.regime : "", "floor")) {
        out->n_cross = INFINITY;
        return ANISO_SUCCESS;
    }
    for (i = 0; i < 200 && hi - lo > 1e-10; i++) {
        double mid = 0.5 * (lo + hi), h = balance(cls, m, mid);
        if (h >= 0.0)
            hi = mid;
        else
            lo = mid;
    }
    out->n_cross = exp(0.5 * (lo + hi));
    return ANISO_SUCCESS;
}
