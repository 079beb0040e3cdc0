/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* model.c: profile models, integrand spectra and the polar variance
 * integral (see model.h).
 *
 * Piecewise power laws (monomial and tabulated profiles, the worst-case
 * envelope, tabulated spectra) are stored as knots with ln(knot), ln(value)
 * and the slope of each segment, so that in the variable u = ln rho every
 * factor is exp(linear in u): the radial integrand rho^d P_S P_f (the extra
 * rho is du = drho / rho) costs one exponential per node and is smooth
 * between the knots, which become the breakpoints.
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "model.h"

#define LN_PREC 256  /* precision of the stored logarithms (re-rounded as needed) */

typedef struct {
    size_t nk;
    mpfr_t *lnk;     /* ln knot, increasing */
    mpfr_t *lnv;     /* ln value at the knot */
    double *slope;   /* nk + 1 segments: below knot 0, between, above the last */
} ppl;

struct aniso_model_profile {
    int kind;        /* 0 monomial, 1 tabulated */
    double gamma, b;
    ppl pl;
};

enum { S_WORST, S_DISK, S_GAUSS, S_TABLE };

struct aniso_model_spectrum {
    int kind;
    double C, c, R, rho_min;
    unsigned d;
    ppl pl;          /* S_WORST, S_TABLE */
};

/* ---- Piecewise power laws ------------------------------------------------ */

static int
ppl_alloc(ppl *pl, size_t nk)
{
    size_t i;
    memset(pl, 0, sizeof *pl);
    pl->lnk = malloc(nk * sizeof *pl->lnk);
    pl->lnv = malloc(nk * sizeof *pl->lnv);
    pl->slope = malloc((nk + 1) * sizeof *pl->slope);
    if (!pl->lnk || !pl->lnv || !pl->slope) {
        free(pl->lnk);
        free(pl->lnv);
        free(pl->slope);
        memset(pl, 0, sizeof *pl);
        return aniso_error(ANISO_ENOMEM, "aniso_model: out of memory");
    }
    for (i = 0; i < nk; i++) {
        mpfr_init2(pl->lnk[i], LN_PREC);
        mpfr_init2(pl->lnv[i], LN_PREC);
    }
    pl->nk = nk;
    return ANISO_SUCCESS;
}

static void
ppl_free(ppl *pl)
{
    size_t i;
    for (i = 0; i < pl->nk; i++) {
        mpfr_clear(pl->lnk[i]);
        mpfr_clear(pl->lnv[i]);
    }
    free(pl->lnk);
    free(pl->lnv);
    free(pl->slope);
    memset(pl, 0, sizeof *pl);
}

/* The segment index of u (0 .. nk). */
static size_t
ppl_segment(const ppl *pl, const mpfr_t u)
{
    size_t lo = 0, hi = pl->nk;
    /* first knot with lnk > u */
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (mpfr_cmp(pl->lnk[mid], u) <= 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* ln P(e^u) into y. */
static void
ppl_ln(const ppl *pl, mpfr_t y, const mpfr_t u, mpfr_t tmp)
{
    size_t s = ppl_segment(pl, u);
    size_t anchor = s == 0 ? 0 : s - 1;
    mpfr_sub(tmp, u, pl->lnk[anchor], MPFR_RNDN);
    mpfr_mul_d(tmp, tmp, pl->slope[s], MPFR_RNDN);
    mpfr_add(y, tmp, pl->lnv[anchor], MPFR_RNDN);
}

/* From a table: knots rho[i], values v[i] > 0; the end slopes given. */
static int
ppl_from_table(ppl *pl, const double *rho, const double *v, size_t n, int first_law,
               int last_law, const char *what)
{
    size_t i;
    int st;
    if (n < 2)
        return aniso_error(ANISO_EINVAL, "%s: need at least 2 points", what);
    for (i = 0; i < n; i++) {
        if (!(rho[i] > 0) || !isfinite(rho[i]) || !(v[i] > 0) || !isfinite(v[i]))
            return aniso_error(ANISO_EINVAL, "%s: point %zu: rho and value must be finite "
                               "and > 0", what, i + 1);
        if (i && !(rho[i] > rho[i - 1]))
            return aniso_error(ANISO_EINVAL, "%s: rho must increase (point %zu)", what, i + 1);
    }
    if ((st = ppl_alloc(pl, n)))
        return st;
    for (i = 0; i < n; i++) {
        mpfr_set_d(pl->lnk[i], rho[i], MPFR_RNDN);
        mpfr_log(pl->lnk[i], pl->lnk[i], MPFR_RNDN);
        mpfr_set_d(pl->lnv[i], v[i], MPFR_RNDN);
        mpfr_log(pl->lnv[i], pl->lnv[i], MPFR_RNDN);
    }
    for (i = 1; i < n; i++)
        pl->slope[i] = (log(v[i]) - log(v[i - 1])) / (log(rho[i]) - log(rho[i - 1]));
    pl->slope[0] = first_law ? pl->slope[1] : 0.0;
    pl->slope[n] = last_law ? pl->slope[n - 1] : 0.0;
    return ANISO_SUCCESS;
}

/* ---- Profiles --------------------------------------------------------------- */

int
aniso_model_profile_monomial_mpfr(double gamma, double b, const mpfr_t rho_k,
                                  aniso_model_profile **out)
{
    aniso_model_profile *p;
    int st;
    *out = NULL;
    if (!(gamma > 0) || !isfinite(gamma) || !(b >= 0) || !isfinite(b)
        || !mpfr_number_p(rho_k) || mpfr_sgn(rho_k) <= 0)
        return aniso_error(ANISO_EINVAL, "aniso_model_profile_monomial: need gamma > 0, "
                           "b >= 0, rho_k > 0");
    p = calloc(1, sizeof *p);
    if (!p)
        return aniso_error(ANISO_ENOMEM, "aniso_model_profile_monomial: out of memory");
    if ((st = ppl_alloc(&p->pl, 1))) {
        free(p);
        return st;
    }
    p->kind = 0;
    p->gamma = gamma;
    p->b = b;
    mpfr_log(p->pl.lnk[0], rho_k, MPFR_RNDN);
    mpfr_set_d(p->pl.lnv[0], gamma, MPFR_RNDN);
    mpfr_log(p->pl.lnv[0], p->pl.lnv[0], MPFR_RNDN);
    p->pl.slope[0] = b;
    p->pl.slope[1] = 0;
    *out = p;
    return ANISO_SUCCESS;
}

int
aniso_model_profile_monomial(double gamma, double b, double rho_k, aniso_model_profile **out)
{
    mpfr_t r;
    int st;
    mpfr_init2(r, 64);
    mpfr_set_d(r, rho_k, MPFR_RNDN);
    if (!isfinite(rho_k))
        mpfr_set_nan(r);
    st = aniso_model_profile_monomial_mpfr(gamma, b, r, out);
    mpfr_clear(r);
    return st;
}

int
aniso_model_profile_monomial_n(double gamma, double b, double alpha, double a, double c,
                               double log2_n, aniso_model_profile **out)
{
    mpfr_t r, t;
    int st;
    *out = NULL;
    if (!(alpha > 0) || !(a > 0) || !(c >= 0) || !isfinite(alpha) || !isfinite(a)
        || !isfinite(c) || !isfinite(log2_n))
        return aniso_error(ANISO_EINVAL, "aniso_model_profile_monomial_n: need alpha, a > 0, "
                           "c >= 0 and a finite log2 N");
    mpfr_inits2(LN_PREC, r, t, (mpfr_ptr) 0);
    /* rho_k = alpha a 2^(c log2 N) */
    mpfr_set_d(r, c, MPFR_RNDN);
    mpfr_mul_d(r, r, log2_n, MPFR_RNDN);
    mpfr_exp2(r, r, MPFR_RNDN);
    mpfr_mul_d(r, r, alpha, MPFR_RNDN);
    mpfr_mul_d(r, r, a, MPFR_RNDN);
    st = aniso_model_profile_monomial_mpfr(gamma, b, r, out);
    mpfr_clears(r, t, (mpfr_ptr) 0);
    return st;
}

int
aniso_model_profile_tabulated(const double *rho, const double *value, size_t n,
                              aniso_model_profile **out)
{
    aniso_model_profile *p = calloc(1, sizeof *p);
    int st;
    *out = NULL;
    if (!p)
        return aniso_error(ANISO_ENOMEM, "aniso_model_profile_tabulated: out of memory");
    p->kind = 1;
    if ((st = ppl_from_table(&p->pl, rho, value, n, 1, 0, "aniso_model_profile_tabulated"))) {
        free(p);
        return st;
    }
    *out = p;
    return ANISO_SUCCESS;
}

void
aniso_model_profile_free(aniso_model_profile *p)
{
    if (!p)
        return;
    ppl_free(&p->pl);
    free(p);
}

/* exp(ln P(ln rho)) for a piecewise power law. */
static int
ppl_eval(const ppl *pl, mpfr_t y, const mpfr_t rho)
{
    mpfr_t u, t;
    if (mpfr_nan_p(rho) || mpfr_sgn(rho) < 0) {
        mpfr_set_nan(y);
        return aniso_error(ANISO_EDOM, "aniso_model: rho must be >= 0");
    }
    if (mpfr_zero_p(rho)) {
        /* the limit: 0 for a positive first slope, the plateau for 0 */
        if (pl->slope[0] > 0)
            mpfr_set_zero(y, 1);
        else if (pl->slope[0] == 0)
            mpfr_exp(y, pl->lnv[0], MPFR_RNDN);
        else
            mpfr_set_inf(y, 1);
        return ANISO_SUCCESS;
    }
    mpfr_inits2(mpfr_get_prec(y) + 16, u, t, (mpfr_ptr) 0);
    mpfr_log(u, rho, MPFR_RNDN);
    ppl_ln(pl, u, u, t);
    mpfr_exp(y, u, MPFR_RNDN);
    mpfr_clears(u, t, (mpfr_ptr) 0);
    return ANISO_SUCCESS;
}

int
aniso_model_profile_eval(const aniso_model_profile *p, mpfr_t y, const mpfr_t rho)
{
    return ppl_eval(&p->pl, y, rho);
}

double
aniso_model_profile_eval_d(const aniso_model_profile *p, double rho)
{
    mpfr_t y, r;
    double v;
    mpfr_inits2(64, y, r, (mpfr_ptr) 0);
    mpfr_set_d(r, rho, MPFR_RNDN);
    if (ppl_eval(&p->pl, y, r))
        mpfr_set_nan(y);
    v = mpfr_get_d(y, MPFR_RNDN);
    mpfr_clears(y, r, (mpfr_ptr) 0);
    return v;
}

/* ---- Spectra ------------------------------------------------------------------ */

static aniso_model_spectrum *
spectrum_new(int kind)
{
    aniso_model_spectrum *s = calloc(1, sizeof *s);
    if (!s)
        aniso_error(ANISO_ENOMEM, "aniso_model_spectrum: out of memory");
    else
        s->kind = kind;
    return s;
}

int
aniso_model_spectrum_worst(double C, double rho_min, unsigned d, aniso_model_spectrum **out)
{
    aniso_model_spectrum *s;
    int st;
    *out = NULL;
    if (!(C > 0) || !isfinite(C) || !(rho_min > 0) || !isfinite(rho_min) || d < 1)
        return aniso_error(ANISO_EINVAL, "aniso_model_spectrum_worst: need C > 0, "
                           "rho_min > 0, d >= 1");
    if (!(s = spectrum_new(S_WORST)))
        return ANISO_ENOMEM;
    if ((st = ppl_alloc(&s->pl, 1))) {
        free(s);
        return st;
    }
    s->C = C;
    s->rho_min = rho_min;
    s->d = d;
    mpfr_set_d(s->pl.lnk[0], rho_min, MPFR_RNDN);
    mpfr_log(s->pl.lnk[0], s->pl.lnk[0], MPFR_RNDN);
    mpfr_set_d(s->pl.lnv[0], C, MPFR_RNDN);
    mpfr_log(s->pl.lnv[0], s->pl.lnv[0], MPFR_RNDN);
    s->pl.slope[0] = 0;
    s->pl.slope[1] = -(double) (d + 1);
    *out = s;
    return ANISO_SUCCESS;
}

int
aniso_model_spectrum_disk(double R, aniso_model_spectrum **out)
{
    aniso_model_spectrum *s;
    *out = NULL;
    if (!(R > 0) || !isfinite(R))
        return aniso_error(ANISO_EINVAL, "aniso_model_spectrum_disk: need R > 0");
    if (!(s = spectrum_new(S_DISK)))
        return ANISO_ENOMEM;
    s->R = R;
    s->d = 2;
    *out = s;
    return ANISO_SUCCESS;
}

int
aniso_model_spectrum_gaussian(double C, double c, aniso_model_spectrum **out)
{
    aniso_model_spectrum *s;
    *out = NULL;
    if (!(C > 0) || !isfinite(C) || !(c > 0) || !isfinite(c))
        return aniso_error(ANISO_EINVAL, "aniso_model_spectrum_gaussian: need C > 0, c > 0");
    if (!(s = spectrum_new(S_GAUSS)))
        return ANISO_ENOMEM;
    s->C = C;
    s->c = c;
    *out = s;
    return ANISO_SUCCESS;
}

int
aniso_model_spectrum_tabulated(const double *rho, const double *value, size_t n,
                               aniso_model_spectrum **out)
{
    aniso_model_spectrum *s;
    int st;
    *out = NULL;
    if (!(s = spectrum_new(S_TABLE)))
        return ANISO_ENOMEM;
    if ((st = ppl_from_table(&s->pl, rho, value, n, 0, 1, "aniso_model_spectrum_tabulated"))) {
        free(s);
        return st;
    }
    *out = s;
    return ANISO_SUCCESS;
}

void
aniso_model_spectrum_free(aniso_model_spectrum *s)
{
    if (!s)
        return;
    if (s->kind == S_WORST || s->kind == S_TABLE)
        ppl_free(&s->pl);
    free(s);
}

int
aniso_model_spectrum_eval(const aniso_model_spectrum *s, mpfr_t y, const mpfr_t rho)
{
    mpfr_prec_t p = mpfr_get_prec(y) + 16;
    mpfr_t t, u;
    if (mpfr_nan_p(rho) || mpfr_sgn(rho) < 0) {
        mpfr_set_nan(y);
        return aniso_error(ANISO_EDOM, "aniso_model: rho must be >= 0");
    }
    switch (s->kind) {
    case S_WORST:
    case S_TABLE:
        return ppl_eval(&s->pl, y, rho);
    case S_GAUSS:
        mpfr_init2(t, p);
        mpfr_sqr(t, rho, MPFR_RNDN);
        mpfr_mul_d(t, t, -s->c, MPFR_RNDN);
        mpfr_exp(t, t, MPFR_RNDN);
        mpfr_mul_d(y, t, s->C, MPFR_RNDN);
        mpfr_clear(t);
        return ANISO_SUCCESS;
    default: /* disk */
        mpfr_inits2(p, t, u, (mpfr_ptr) 0);
        if (mpfr_zero_p(rho)) {
            /* limit R^2 (pi R rho)^2 / rho^2 = pi^2 R^4 */
            mpfr_const_pi(t, MPFR_RNDN);
            mpfr_mul_d(t, t, s->R * s->R, MPFR_RNDN);
            mpfr_sqr(y, t, MPFR_RNDN);
        } else {
            mpfr_const_pi(t, MPFR_RNDN);
            mpfr_mul_d(t, t, 2 * s->R, MPFR_RNDN);
            mpfr_mul(t, t, rho, MPFR_RNDN);
            mpfr_j1(u, t, MPFR_RNDN);
            mpfr_div(u, u, rho, MPFR_RNDN);
            mpfr_mul_d(u, u, s->R, MPFR_RNDN);
            mpfr_sqr(y, u, MPFR_RNDN);
        }
        mpfr_clears(t, u, (mpfr_ptr) 0);
        return ANISO_SUCCESS;
    }
}

double
aniso_model_spectrum_eval_d(const aniso_model_spectrum *s, double rho)
{
    mpfr_t y, r;
    double v;
    mpfr_inits2(64, y, r, (mpfr_ptr) 0);
    mpfr_set_d(r, rho, MPFR_RNDN);
    if (aniso_model_spectrum_eval(s, y, r))
        mpfr_set_nan(y);
    v = mpfr_get_d(y, MPFR_RNDN);
    mpfr_clears(y, r, (mpfr_ptr) 0);
    return v;
}

/* rho = e^u as "2^x" when huge, else %g. */
static void
fmt_knot(char *buf, size_t size, const mpfr_t lnk)
{
    double l = mpfr_get_d(lnk, MPFR_RNDN);
    if (fabs(l) > 40 * M_LN2)
        snprintf(buf, size, "2^%.6g", l / M_LN2);
    else
        snprintf(buf, size, "%.6g", exp(l));
}

void
aniso_model_profile_describe(const aniso_model_profile *p, char *buf, size_t size)
{
    char k[48];
    if (p->kind == 0) {
        fmt_knot(k, sizeof k, p->pl.lnk[0]);
        snprintf(buf, size, "monomial profile gamma=%g b=%g rho_k=%s", p->gamma, p->b, k);
    } else
        snprintf(buf, size, "tabulated profile (%zu points, log-log)", p->pl.nk);
}

void
aniso_model_spectrum_describe(const aniso_model_spectrum *s, char *buf, size_t size)
{
    switch (s->kind) {
    case S_WORST:
        snprintf(buf, size, "worst-case spectrum %g min(1, (rho/%g)^-%u)", s->C, s->rho_min,
                 s->d + 1);
        break;
    case S_DISK:
        snprintf(buf, size, "disk spectrum R^2 J_1^2(2 pi R rho)/rho^2, R=%g", s->R);
        break;
    case S_GAUSS:
        snprintf(buf, size, "Gaussian spectrum %g exp(-%g rho^2)", s->C, s->c);
        break;
    default:
        snprintf(buf, size, "tabulated spectrum (%zu points, log-log)", s->pl.nk);
    }
}

/* ---- The radial integral ----------------------------------------------------- */

typedef struct {
    const ppl *ps;
    const aniso_model_spectrum *pf;
    unsigned d;
    mpfr_t s, t, g;  /* temporaries, at the precision of the last call */
    mpfr_t lnC;      /* the Gaussian's ln C at that precision */
} radial_ctx;

/* The guard bits of radial_u at node u: 16, and one more per bit of |u|
 * beyond 2^10.  The exponent d u + ln P_S + ln P_f is a sum of terms of
 * size up to about (d + |slopes|) |u|, each with a relative rounding error
 * of 2^-(p + guard), so that its absolute error stays a fraction of 2^-p
 * and exp() of it is good to about an ulp: the integrand is accurate to a
 * few ulps wherever it is not negligible, as quad.h's error estimate
 * assumes. */
static mpfr_prec_t
radial_guard(const mpfr_t u)
{
    mpfr_exp_t e = mpfr_regular_p(u) ? mpfr_get_exp(u) : 0;
    return 16 + (e > 10 ? (mpfr_prec_t) (e - 10) : 0);
}

/* h(u) = exp(d u + ln P_S(e^u) + ln P_f(e^u)). */
static int
radial_u(mpfr_t y, const mpfr_t u, void *params)
{
    radial_ctx *c = params;
    mpfr_prec_t p = mpfr_get_prec(y) + radial_guard(u);
    mpfr_ptr s = c->s, t = c->t, g = c->g;
    if (mpfr_get_prec(s) != p) {
        mpfr_set_prec(s, p);
        mpfr_set_prec(t, p);
        mpfr_set_prec(g, p);
        if (c->pf->kind == S_GAUSS) {
            mpfr_set_prec(c->lnC, p);
            mpfr_set_d(c->lnC, c->pf->C, MPFR_RNDN);
            mpfr_log(c->lnC, c->lnC, MPFR_RNDN);
        }
    }
    ppl_ln(c->ps, s, u, t);
    mpfr_mul_ui(t, u, c->d, MPFR_RNDN);
    mpfr_add(s, s, t, MPFR_RNDN);
    if (c->pf->kind == S_GAUSS) {
        /* ln C - c e^(2u) */
        mpfr_mul_2ui(g, u, 1, MPFR_RNDN);
        mpfr_exp(g, g, MPFR_RNDN);
        mpfr_mul_d(g, g, -c->pf->c, MPFR_RNDN);
        mpfr_add(s, s, g, MPFR_RNDN);
        mpfr_add(s, s, c->lnC, MPFR_RNDN);
    } else {
        ppl_ln(&c->pf->pl, g, u, t);
        mpfr_add(s, s, g, MPFR_RNDN);
    }
    mpfr_exp(y, s, MPFR_RNDN);
    return ANISO_SUCCESS;
}

static int
cmp_mpfr_ptr(const void *a, const void *b)
{
    mpfr_srcptr x = *(mpfr_srcptr const *) a, y = *(mpfr_srcptr const *) b;
    return mpfr_cmp(x, y);
}

/* The disk: sum over the profile's segments of A R^2 (2 pi R)^-s
 * int x^(s-1) J_1(x)^2 dx, x = 2 pi R rho, P_S = A rho^s on the segment. */
static int
radial_disk(const ppl *ps, const aniso_model_spectrum *pf, const aniso_quad_options *opt,
            aniso_quad_workspace *w, aniso_quad_result *r)
{
    mpfr_prec_t p = 64;
    aniso_quad_result sr;
    mpfr_t mu, lo, hi, lnA, t, tpr, sum, err, ln2piR;
    size_t i;
    int st = ANISO_SUCCESS;
    double eps = opt->epsrel > 0 ? opt->epsrel : 1e-30;

    p = (mpfr_prec_t) ceil(-log2(eps)) + 64;
    if (opt->prec > p)
        p = opt->prec + 32;
    aniso_quad_result_init(&sr);
    mpfr_inits2(p, mu, lo, hi, lnA, t, tpr, sum, ln2piR, (mpfr_ptr) 0);
    mpfr_init2(err, 64);
    mpfr_set_zero(sum, 1);
    mpfr_set_zero(err, 1);
    mpfr_const_pi(ln2piR, MPFR_RNDN);
    mpfr_mul_d(ln2piR, ln2piR, 2 * pf->R, MPFR_RNDN);
    mpfr_log(ln2piR, ln2piR, MPFR_RNDN);
    r->neval = 0;
    r->level = 0;
    r->passes = 0;
    r->prec = 0;
    for (i = 0; i <= ps->nk && !st; i++) {
        double s = ps->slope[i];
        size_t anchor = i == 0 ? 0 : i - 1;
        /* ends in x: 2 pi R e^(lnk) */
        if (i == 0)
            mpfr_set_zero(lo, 1);
        else {
            mpfr_add(t, ps->lnk[i - 1], ln2piR, MPFR_RNDN);
            mpfr_exp(lo, t, MPFR_RNDN);
        }
        if (i == ps->nk)
            mpfr_set_inf(hi, 1);
        else {
            mpfr_add(t, ps->lnk[i], ln2piR, MPFR_RNDN);
            mpfr_exp(hi, t, MPFR_RNDN);
        }
        mpfr_set_d(mu, s - 1, MPFR_RNDN);
        st = aniso_quad_besselj2_integral(1, mu, lo, hi, opt, w, &sr);
        if (st)
            break;
        /* factor: exp(lnv - s lnk - s ln(2 pi R)) R^2 */
        mpfr_mul_d(t, ps->lnk[anchor], -s, MPFR_RNDN);
        mpfr_add(lnA, ps->lnv[anchor], t, MPFR_RNDN);
        mpfr_mul_d(t, ln2piR, -s, MPFR_RNDN);
        mpfr_add(lnA, lnA, t, MPFR_RNDN);
        mpfr_exp(tpr, lnA, MPFR_RNDN);
        mpfr_mul_d(tpr, tpr, pf->R * pf->R, MPFR_RNDN);
        mpfr_mul(t, sr.value, tpr, MPFR_RNDN);
        mpfr_add(sum, sum, t, MPFR_RNDN);
        mpfr_mul(t, sr.abserr, tpr, MPFR_RNDU);
        mpfr_add(err, err, t, MPFR_RNDU);
        r->neval += sr.neval;
        r->passes += sr.passes;
        if (sr.level > r->level)
            r->level = sr.level;
        if (sr.prec > r->prec)
            r->prec = sr.prec;
    }
    if (!st) {
        mpfr_set_prec(r->value, p);
        mpfr_set(r->value, sum, MPFR_RNDN);
        mpfr_set_prec(r->abserr, 64);
        mpfr_set(r->abserr, err, MPFR_RNDU);
    }
    mpfr_clears(mu, lo, hi, lnA, t, tpr, sum, ln2piR, err, (mpfr_ptr) 0);
    aniso_quad_result_clear(&sr);
    return st;
}

/* The Gaussian's radial integral split at its cut-off pts[icut] (where
 * exp(-c rho^2) is below the tolerance times 2^-32): below it as one
 * integral with the knots as breakpoints, above it as a second one without
 * them, given what is left of the tolerance, eps v1 - e1.  A profile
 * measured far beyond the Gaussian's reach (verify's go to rho ~ 250, the
 * cut-off is near 11) had every far knot as a piece of its own, each
 * integrated to the full relative tolerance at the cost of a real piece
 * though the sum of them is below 1e-20 of the total.  The two errors add
 * up to at most eps (v1 + v2) (positive integrand).  If the far integral
 * does not converge without its knots (a profile with real weight and
 * corners out there), it is redone with them. */
static int
radial_gauss_split(radial_ctx *c, mpfr_srcptr *pts, size_t m, size_t icut,
                   const aniso_quad_options *opt, aniso_quad_workspace *w,
                   aniso_quad_result *r)
{
    aniso_quad_options o2 = *opt;
    aniso_quad_result r2;
    mpfr_t lo, hi, t;
    mpfr_prec_t p;
    int st;

    mpfr_inits2(LN_PREC, lo, hi, (mpfr_ptr) 0);
    mpfr_set_inf(lo, -1);
    mpfr_set_inf(hi, 1);
    aniso_quad_result_init(&r2);
    st = aniso_quad_integrate(radial_u, c, lo, pts[icut], icut, pts, opt, w, r);
    if (st == ANISO_SUCCESS) {
        mpfr_init2(t, 64);
        mpfr_abs(t, r->value, MPFR_RNDD);
        mpfr_mul_d(t, t, opt->epsrel, MPFR_RNDD);
        mpfr_sub(t, t, r->abserr, MPFR_RNDD);
        o2.epsabs = mpfr_sgn(t) > 0 ? mpfr_get_d(t, MPFR_RNDD) : 0.0;
        mpfr_clear(t);
        st = aniso_quad_integrate(radial_u, c, pts[icut], hi, 0, NULL, &o2, w, &r2);
        if (st == ANISO_ENOCONV && icut + 1 < m) {
            aniso_error_clear();
            st = aniso_quad_integrate(radial_u, c, pts[icut], hi, m - icut - 1, pts + icut + 1,
                                      &o2, w, &r2);
        }
    }
    if (st == ANISO_SUCCESS) {
        p = mpfr_get_prec(r->value) > mpfr_get_prec(r2.value) ? mpfr_get_prec(r->value)
                                                              : mpfr_get_prec(r2.value);
        mpfr_prec_round(r->value, p, MPFR_RNDN);
        mpfr_add(r->value, r->value, r2.value, MPFR_RNDN);
        mpfr_add(r->abserr, r->abserr, r2.abserr, MPFR_RNDU);
        r->neval += r2.neval;
        if (r2.passes > r->passes)
            r->passes = r2.passes;
        if (r2.level > r->level)
            r->level = r2.level;
        if (r2.prec > r->prec)
            r->prec = r2.prec;
    }
    aniso_quad_result_clear(&r2);
    mpfr_clears(lo, hi, (mpfr_ptr) 0);
    return st;
}

int
aniso_model_radial(const aniso_model_profile *ps, const aniso_model_spectrum *pf, unsigned d,
                   const aniso_quad_options *opt_in, aniso_quad_workspace *w,
                   aniso_quad_result *r)
{
    aniso_quad_options opt;
    radial_ctx c;
    mpfr_srcptr *pts;
    size_t n = 0, i, m;
    mpfr_t a, b, g, gc;
    int st;
    double top, bottom;

    if (opt_in)
        opt = *opt_in;
    else
        aniso_quad_options_default(&opt);
    if (d < 1)
        return aniso_error(ANISO_EINVAL, "aniso_model_radial: d must be >= 1");
    if (pf->kind == S_DISK) {
        if (d != 2)
            return aniso_error(ANISO_EINVAL, "aniso_model_radial: the disk spectrum is 2-D");
        return radial_disk(&ps->pl, pf, &opt, w, r);
    }
    /* Convergence at both ends: rho^(d-1+s) integrable. */
    bottom = (double) d + ps->pl.slope[0] + (pf->kind == S_GAUSS ? 0 : pf->pl.slope[0]);
    top = (double) d + ps->pl.slope[ps->pl.nk] + (pf->kind == S_GAUSS ? -INFINITY
                                                  : pf->pl.slope[pf->pl.nk]);
    if (!(bottom > 0))
        return aniso_error(ANISO_EDOM, "aniso_model_radial: the integral diverges at rho = 0 "
                           "(rho^(d-1) P_S P_f ~ rho^%g)", bottom - 1);
    if (!(top < 0))
        return aniso_error(ANISO_EDOM, "aniso_model_radial: the integral diverges at rho = inf "
                           "(rho^(d-1) P_S P_f ~ rho^%g)", top - 1);
    m = ps->pl.nk + (pf->kind == S_GAUSS ? 2 : pf->pl.nk);
    pts = malloc(m * sizeof *pts);
    if (!pts)
        return aniso_error(ANISO_ENOMEM, "aniso_model_radial: out of memory");
    mpfr_inits2(LN_PREC, a, b, g, gc, (mpfr_ptr) 0);
    for (i = 0; i < ps->pl.nk; i++)
        pts[n++] = ps->pl.lnk[i];
    if (pf->kind == S_GAUSS) {
        /* the Gaussian's own scale: u = ln(1/sqrt(c)) */
        mpfr_set_d(g, pf->c, MPFR_RNDN);
        mpfr_log(g, g, MPFR_RNDN);
        mpfr_div_si(g, g, -2, MPFR_RNDN);
        pts[n++] = g;
        /* and where exp(-c rho^2) falls below the tolerance times 2^-32:
         * rho^2 = (ln(1/eps) + 32 ln 2) / c, so that the far, negligible
         * part is a piece of its own */
        {
            double eps = opt.epsrel > 0 ? opt.epsrel : 1e-30;
            mpfr_set_d(gc, (-log(eps) + 32 * M_LN2) / pf->c, MPFR_RNDN);
            mpfr_log(gc, gc, MPFR_RNDN);
            mpfr_div_2ui(gc, gc, 1, MPFR_RNDN);
            if (mpfr_cmp(gc, g) > 0)
                pts[n++] = gc;
        }
    } else
        for (i = 0; i < pf->pl.nk; i++)
            pts[n++] = pf->pl.lnk[i];
    qsort(pts, n, sizeof *pts, cmp_mpfr_ptr);
    /* drop duplicates */
    for (i = 1, m = n ? 1 : 0; i < n; i++)
        if (mpfr_cmp(pts[i], pts[m - 1]) != 0)
            pts[m++] = pts[i];
    c.ps = &ps->pl;
    c.pf = pf;
    c.d = d;
    mpfr_inits2(MPFR_PREC_MIN, c.s, c.t, c.g, c.lnC, (mpfr_ptr) 0);
    mpfr_set_inf(a, -1);
    mpfr_set_inf(b, 1);
    if (opt.scale <= 0)
        opt.scale = 1;
    for (i = 0; i < m && pf->kind == S_GAUSS && opt.epsabs == 0 && opt.epsrel > 0; i++)
        if (pts[i] == (mpfr_srcptr) gc || mpfr_equal_p(pts[i], gc))
            break;
    if (pf->kind == S_GAUSS && opt.epsabs == 0 && opt.epsrel > 0 && i < m)
        st = radial_gauss_split(&c, pts, m, i, &opt, w, r);
    else
        st = aniso_quad_integrate(radial_u, &c, a, b, m, pts, &opt, w, r);
    mpfr_clears(c.s, c.t, c.g, c.lnC, (mpfr_ptr) 0);
    mpfr_clears(a, b, g, gc, (mpfr_ptr) 0);
    free(pts);
    return st;
}

int
aniso_model_variance(const aniso_model_cone *cones, size_t ncones,
                     const aniso_model_spectrum *pf, unsigned d, const mpfr_t N,
                     const aniso_quad_options *opt, aniso_quad_workspace *w,
                     aniso_quad_result *r)
{
    aniso_quad_result cr;
    mpfr_t sum, err, t;
    mpfr_prec_t p = 64;
    size_t k;
    int st = ANISO_SUCCESS;

    if (ncones == 0 || !mpfr_number_p(N) || mpfr_sgn(N) <= 0)
        return aniso_error(ANISO_EINVAL, "aniso_model_variance: need cones and N > 0");
    for (k = 0; k < ncones; k++)
        if (!cones[k].profile || !(cones[k].measure >= 0) || !isfinite(cones[k].measure))
            return aniso_error(ANISO_EINVAL, "aniso_model_variance: cone %zu needs a profile "
                               "and a measure >= 0", k + 1);
    if (!w) {
        /* One workspace for all the cones' integrals (and, for the disk,
         * all their segments): its nodes and Bessel zeros are made once. */
        aniso_quad_workspace *own = aniso_quad_alloc();
        if (!own)
            return ANISO_ENOMEM;
        st = aniso_model_variance(cones, ncones, pf, d, N, opt, own, r);
        aniso_quad_free(own);
        return st;
    }
    aniso_quad_result_init(&cr);
    mpfr_inits2(64, sum, t, (mpfr_ptr) 0);
    mpfr_init2(err, 64);
    mpfr_set_zero(err, 1);
    mpfr_set_zero(sum, 1);
    r->neval = 0;
    r->passes = 0;
    r->level = 0;
    for (k = 0; k < ncones && !st; k++) {
        if (cones[k].measure == 0)
            continue;
        st = aniso_model_radial(cones[k].profile, pf, d, opt, w, &cr);
        if (st)
            break;
        if (mpfr_get_prec(cr.value) > p) {
            p = mpfr_get_prec(cr.value);
            mpfr_prec_round(sum, p, MPFR_RNDN);
            mpfr_set_prec(t, p);
        }
        mpfr_mul_d(t, cr.value, cones[k].measure, MPFR_RNDN);
        mpfr_add(sum, sum, t, MPFR_RNDN);
        mpfr_mul_d(t, cr.abserr, cones[k].measure, MPFR_RNDU);
        mpfr_add(err, err, t, MPFR_RNDU);
        r->neval += cr.neval;
        r->passes += cr.passes;
        if (cr.level > r->level)
            r->level = cr.level;
        r->prec = cr.prec;
    }
    if (!st) {
        mpfr_set_prec(r->value, p);
        mpfr_div(r->value, sum, N, MPFR_RNDN);
        mpfr_set_prec(r->abserr, 64);
        mpfr_div(r->abserr, err, N, MPFR_RNDU);
    }
    mpfr_clears(sum, t, err, (mpfr_ptr) 0);
    aniso_quad_result_clear(&cr);
    return st;
}

int
aniso_model_variance_d_eps(const aniso_model_cone *cones, size_t ncones,
                           const aniso_model_spectrum *pf, unsigned d, double N, double epsrel,
                           aniso_quad_workspace *w, double *var, double *abserr)
{
    aniso_quad_options opt;
    aniso_quad_result r;
    mpfr_t n;
    int st;
    if (!(epsrel > 0.0))
        return aniso_error(ANISO_EINVAL, "aniso_model_variance_d_eps: epsrel must be > 0");
    aniso_quad_options_default(&opt);
    opt.epsrel = epsrel;
    /* One pass (no confirming pass at 1.5 times the bits): that pass only
     * compares rounding noise, and these integrands have none to speak
     * of.  They are positive (int |f| = |int f|, no cancellation), and
     * accurate to a few ulps where they matter: the piecewise power laws
     * and the Gaussian are exp() of a sum formed with guard bits
     * (radial_guard), the disk's x^mu J_1(x)^2 is a product of correctly
     * rounded MPFR functions, and its Hankel tails carry rigorous bounds.
     * The working precision has 32 bits beyond the tolerance, so even
     * 2^20 ulps of integrand error would stay below 2^-12 of it. */
    opt.confirm = 0;
    aniso_quad_result_init(&r);
    mpfr_init2(n, 64);
    mpfr_set_d(n, N, MPFR_RNDN);
    if (!isfinite(N))
        mpfr_set_nan(n);
    st = aniso_model_variance(cones, ncones, pf, d, n, &opt, w, &r);
    *var = st ? NAN : aniso_quad_result_get_d(&r);
    if (abserr)
        *abserr = st ? NAN : aniso_quad_result_err_d(&r);
    mpfr_clear(n);
    aniso_quad_result_clear(&r);
    return st;
}

int
aniso_model_variance_d(const aniso_model_cone *cones, size_t ncones,
                       const aniso_model_spectrum *pf, unsigned d, double N, double *var,
                       double *abserr)
{
    return aniso_model_variance_d_eps(cones, ncones, pf, d, N, 1e-12, NULL, var, abserr);
}

double
aniso_model_sphere_area(unsigned d)
{
    if (d < 1)
        return NAN;
    return 2 * pow(M_PI, d / 2.0) / tgamma(d / 2.0);
}
