/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* expr_arb.c: rigorous ball enclosures (Arb) of claim expressions
 * (aniso_expr_enclose, certify.h). */
#include <config.h>

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../core/error.h"
#include "expr_impl.h"
#include "certify.h"
#include "expr_arbcache.h"
#include "expr_arb_impl.h"
#include "expr_bj2int.h"
#include <acb_calc.h>
#include <acb_hypgeom.h>

/* ---- Ball enclosures (Arb) ------------------------------------------------- */

static int aev(actx *C, const node *n, arb_t out, const abind *b);
static int aev_int(actx *C, const node *n, arb_t out, const abind *b);
static int is_inf_node(const node *n);
static int inf_sign(const node *n);

static int
anotsup(const node *n, const char *what)
{
    return aniso_error(ANISO_ENOTSUP, "column %zu: %s has no ball enclosure", n->col, what);
}

/* The integer an exact ball holds, within [lo, hi]. */
static int
aget_long(const node *n, const arb_t x, long lo, long hi, const char *what, long *out)
{
    fmpz_t z;
    int ok;
    /* a ball over several integers: the box must be split further */
    if (!arb_is_exact(x))
        return aniso_error(ANISO_ENOCONV, "column %zu: %s spans several values", n->col, what);
    if (!arb_is_int(x))
        return anotsup(n, what);
    fmpz_init(z);
    arf_get_fmpz(z, arb_midref(x), ARF_RND_DOWN);
    ok = fmpz_fits_si(z) && fmpz_get_si(z) >= lo && fmpz_get_si(z) <= hi;
    if (ok)
        *out = fmpz_get_si(z);
    fmpz_clear(z);
    return ok ? ANISO_SUCCESS : anotsup(n, what);
}

/* n is x^c with x >= 0 and c < 0 on the whole ball: then x^c is +inf (at
 * x = 0, as in MPFR) or finite and at least lb = (upper x)^c; 1 and lb
 * set, else 0. */
static int
pow_lower_bound(actx *C, const node *n, arb_t lb, const abind *b)
{
    arb_t x, c;
    arf_t u;
    int ok = 0;
    if (n->type != N_POW)
        return 0;
    arb_init(x);
    arb_init(c);
    arf_init(u);
    if (!aev(C, n->kids[0], x, b) && !aev(C, n->kids[1], c, b) && arb_is_finite(x)
        && arb_is_nonnegative(x) && arb_is_negative(c)) {
        arb_get_ubound_arf(u, x, C->prec);
        if (arf_sgn(u) > 0) {
            arb_set_arf(x, u);
            arb_pow(x, x, c, C->prec);
            arb_get_lbound_arf(u, x, C->prec);
            arb_set_arf(lb, u);
            ok = arb_is_finite(lb);
        }
    }
    arb_clear(x);
    arb_clear(c);
    arf_clear(u);
    return ok;
}

static int
aev_func(actx *C, const node *n, arb_t y, const abind *b)
{
    slong p = C->prec;
    arb_t a, c;
    size_t i;
    long k;
    int st = ANISO_SUCCESS;
    arb_init(a);
    arb_init(c);
    switch (n->fid) {
    case F_MIN: case F_MAX: {
        arb_t lb;
        int big = 0, have = 0;  /* big: a kid known only to be >= lb (x^-3 at 0) */
        arb_init(lb);
        for (i = 0; i < n->nkids && !st; i++) {
            if ((st = aev(C, n->kids[i], a, b)))
                break;
            if (!arb_is_finite(a) && n->fid == F_MIN && !big
                && pow_lower_bound(C, n->kids[i], lb, b)) {
                /* x^c, c < 0, x >= 0: +inf or finite and >= lb, never
                 * NaN; it is left out when the others are below lb */
                big = 1;
                continue;
            }
            /* a ball that may be NaN (non-finite) makes the result
             * unknown: min(1, NaN) is NaN in the evaluator, not 1 */
            if (!arb_is_finite(a))
                arb_indeterminate(y);
            else if (!have)
                arb_set(y, a);
            else if (!arb_is_finite(y))
                continue;
            else if (n->fid == F_MIN)
                arb_min(y, y, a, p);
            else
                arb_max(y, y, a, p);
            have = 1;
        }
        /* the kid left out is >= lb >= the min of the others: that min */
        if (!st && big && !(have && arb_is_finite(y) && arb_le(y, lb)))
            arb_indeterminate(y);
        arb_clear(lb);
        break;
    }
    case F_BESSELJ: case F_BESSELY:
        if ((st = aev(C, n->kids[0], a, b)) || (st = aev(C, n->kids[1], c, b)))
            break;
        if ((st = aget_long(n, a, -ANISO_EXPR_MAX_BESSEL_ORDER, ANISO_EXPR_MAX_BESSEL_ORDER,
                            "a Bessel function of a non-integer order", &k)))
            break;
        if (n->fid == F_BESSELJ) {
            /* Arb's J of a wide ball is loose (radius 10 for x in [10,
             * 10.01]); |J_n'| = |J_{n-1} - J_{n+1}|/2 <= 1 on the real
             * line, so J_n(m) +- r encloses J_n over the ball m +- r */
            mag_t r;
            mag_init(r);
            mag_set(r, arb_radref(c));
            mag_zero(arb_radref(c));
            arb_hypgeom_bessel_j(y, a, c, p);
            arb_add_error_mag(y, r);
            mag_clear(r);
        } else
            arb_hypgeom_bessel_y(y, a, c, p);
        break;
    case F_BJ2INT: {
        arb_t lo, hi;
        int binf = is_inf_node(n->kids[3]);
        arb_init(lo);
        arb_init(hi);
        if (!(st = aev(C, n->kids[0], a, b)) && !(st = aev(C, n->kids[1], c, b))
            && !(st = aev(C, n->kids[2], lo, b)) && !(binf && inf_sign(n->kids[3]) < 0
                                                      ? (st = anotsup(n, "besselj2int to -inf"))
                                                      : !binf && (st = aev(C, n->kids[3], hi, b)))
            && !(st = aget_long(n, a, -ANISO_EXPR_MAX_BESSEL_ORDER, ANISO_EXPR_MAX_BESSEL_ORDER,
                                "a Bessel function of a non-integer order", &k)))
            st = aniso_bj2int_enclose(y, k, c, lo, hi, binf, p);
        arb_clear(lo);
        arb_clear(hi);
        break;
    }
    case F_BESSELJZERO:
        st = anotsup(n, n->name);
        break;
    default:
        if ((st = aev(C, n->kids[0], a, b)))
            break;
        switch (n->fid) {
        case F_SIN: arb_sin(y, a, p); break;
        case F_COS: arb_cos(y, a, p); break;
        case F_TAN: arb_tan(y, a, p); break;
        case F_ATAN: arb_atan(y, a, p); break;
        case F_SINH: arb_sinh(y, a, p); break;
        case F_COSH: arb_cosh(y, a, p); break;
        case F_TANH: arb_tanh(y, a, p); break;
        case F_ASINH: arb_asinh(y, a, p); break;
        case F_EXP: arb_exp(y, a, p); break;
        case F_LOG: arb_log(y, a, p); break;
        case F_SQRT: arb_sqrt(y, a, p); break;
        case F_ABS:
            /* Arb's abs keeps a ball that straddles 0 as it is: clip it
             * to [0, upper] so that abs(x)^c sees a nonnegative base */
            arb_abs(y, a);
            arb_nonnegative_part(y, y);
            break;
        case F_SINC: arb_sinc(y, a, p); break;
        case F_FLOOR: case F_CEIL:
            /* a ball inside one step of the staircase gives that integer
             * exactly; one across a step gives the hull of the integers,
             * and the bisection splits it until each side is exact */
            if (!arb_is_finite(a))
                arb_indeterminate(y);
            else if (n->fid == F_FLOOR)
                arb_floor(y, a, p);
            else
                arb_ceil(y, a, p);
            break;
        case F_GAMMA: arb_gamma(y, a, p); break;
        case F_LNGAMMA:
            /* log|Gamma|; Arb's lgamma is for x > 0 (indeterminate elsewhere) */
            arb_lgamma(y, a, p);
            break;
        default:
            st = anotsup(n, n->name ? n->name : "a function");
        }
    }
    arb_clear(a);
    arb_clear(c);
    return st;
}

static int
aev_sum(actx *C, const node *n, arb_t y, const abind *b)
{
    arb_t lo, hi, k, t;
    long a = 0, z = -1, i;
    int st, prod = n->type == N_PROD;
    abind inner;
    arb_init(lo);
    arb_init(hi);
    arb_init(k);
    arb_init(t);
    if ((st = aev(C, n->kids[2], lo, b)) || (st = aev(C, n->kids[3], hi, b))
        || (st = aget_long(n, lo, LONG_MIN / 2, LONG_MAX / 2,
                           "a sum bound that is not one integer", &a))
        || (st = aget_long(n, hi, LONG_MIN / 2, LONG_MAX / 2,
                           "a sum bound that is not one integer", &z)))
        goto done;
    if (z >= a && (unsigned long) (z - a) >= (unsigned long) ANISO_EXPR_MAX_SUM_TERMS) {
        st = anotsup(n, "a sum over too many terms");
        goto done;
    }
    arb_set_ui(y, prod ? 1 : 0);
    inner.slot = (mpfr_srcptr *) &n->bind;
    inner.val = k;
    inner.up = b;
    for (i = a; i <= z && !st; i++) {
        arb_set_si(k, i);
        if ((st = aev(C, n->kids[0], t, &inner)))
            break;
        if (prod)
            arb_mul(y, y, t, C->prec);
        else
            arb_add(y, y, t, C->prec);
    }
done:
    arb_clear(lo);
    arb_clear(hi);
    arb_clear(k);
    arb_clear(t);
    return st;
}

static int
aev(actx *C, const node *n, arb_t out, const abind *b)
{
    slong p = C->prec;
    arb_t a, c;
    size_t i;
    int st = ANISO_SUCCESS;
    /* the step's deadline, as in ev(): the clock every 4096 nodes */
    if (C->e->deadline > 0 && ++C->tick >= 4096) {
        C->tick = 0;
        if ((double) clock() / CLOCKS_PER_SEC > C->e->deadline) {
            C->timed_out = 1;
            return aniso_error(ANISO_ENOCONV, "the time limit ran out");
        }
    }
    switch (n->type) {
    case N_NUM: {
        /* the decimal text, enclosed (0.1 is not a binary number); a
         * short integer directly */
        size_t len = strspn(n->name, "0123456789");
        if (len > 0 && len < 18 && n->name[len] == '\0') {
            arb_set_si(out, strtol(n->name, NULL, 10));
            return ANISO_SUCCESS;
        }
        if (arb_set_str(out, n->name, p))
            return anotsup(n, "the number");
        return ANISO_SUCCESS;
    }
    case N_PI:
        arb_const_pi(out, p);
        return ANISO_SUCCESS;
    case N_INF:
        return anotsup(n, "inf");
    case N_VAR: {
        const abind *s;
        for (s = b; s; s = s->up)
            if (s->slot == n->slot) {
                arb_set(out, s->val);
                return ANISO_SUCCESS;
            }
        for (i = 0; i < C->e->nvars; i++)
            if (n->slot == &C->e->vars[i]->value)
                return C->var(out, C->e->vars[i]->name, p, C->data);
        return anotsup(n, "the variable");
    }
    case N_NEG:
        if ((st = aev(C, n->kids[0], out, b)))
            return st;
        arb_neg(out, out);
        return ANISO_SUCCESS;
    case N_ADD: case N_SUB: case N_MUL: case N_DIV: case N_POW:
        arb_init(a);
        arb_init(c);
        if (!(st = aev(C, n->kids[0], a, b)) && !(st = aev(C, n->kids[1], c, b))) {
            switch (n->type) {
            case N_ADD: arb_add(out, a, c, p); break;
            case N_SUB: arb_sub(out, a, c, p); break;
            case N_MUL: case N_DIV:
                if (n->type == N_MUL)
                    arb_mul(out, a, c, p);
                else
                    arb_div(out, a, c, p);
                /* x/100 of a ball [0, e] must stay >= 0 (rounding puts
                 * its lower end below 0, and (x/100)^2.5 of that is NaN):
                 * a product or quotient of nonnegative numbers is one */
                if (arb_is_nonnegative(a) && (n->type == N_MUL ? arb_is_nonnegative(c)
                                                               : arb_is_positive(c)))
                    arb_nonnegative_part(out, out);
                break;
            default:
                if (arb_is_exact(c) && arb_is_int(c) && arf_cmpabs_2exp_si(arb_midref(c), 30) < 0) {
                    /* an integer power is defined for every base, as in MPFR */
                    fmpz_t z;
                    fmpz_init(z);
                    arf_get_fmpz(z, arb_midref(c), ARF_RND_DOWN);
                    arb_pow_fmpz(out, a, z, p);
                    fmpz_clear(z);
                } else if (arb_is_nonnegative(a) && arb_is_positive(c) && !arb_is_positive(a)) {
                    /* a ball [0, u]: x^c rises with x for c > 0, so x^c lies
                     * in [0, max over c of u^c] (0^c = 0, as in MPFR) */
                    arb_t u;
                    arf_t hi;
                    arb_init(u);
                    arf_init(hi);
                    arb_get_ubound_arf(hi, a, p);
                    arb_set_arf(u, hi);
                    arb_pow(u, u, c, p);
                    arb_get_ubound_arf(hi, u, p);
                    {
                        /* [0, hi] (not aliased with out: the midpoint is
                         * written before the lower end is read) */
                        arf_t z0;
                        arf_init(z0);
                        arb_set_interval_arf(out, z0, hi, p);
                        arf_clear(z0);
                    }
                    arb_clear(u);
                    arf_clear(hi);
                } else
                    /* exp(c log a): indeterminate unless a > 0, where MPFR
                     * would give NaN for a < 0 */
                    arb_pow(out, a, c, p);
            }
        }
        arb_clear(a);
        arb_clear(c);
        return st;
    case N_FUNC:
        return aev_func(C, n, out, b);
    case N_SUM: case N_PROD:
        return aev_sum(C, n, out, b);
    case N_CALL: {
        arb_ptr args = _arb_vec_init(n->nkids ? (slong) n->nkids : 1);
        abind *bs = calloc(n->nkids ? n->nkids : 1, sizeof *bs);
        if (!bs) {
            _arb_vec_clear(args, n->nkids ? (slong) n->nkids : 1);
            return ANISO_ENOMEM;
        }
        for (i = 0; i < n->nkids && !st; i++) {
            st = aev(C, n->kids[i], args + i, b);
            bs[i].slot = &n->args[i];
            bs[i].val = args + i;
            bs[i].up = i ? &bs[i - 1] : b;
        }
        if (!st)
            st = aev(C, n->body, out, n->nkids ? &bs[n->nkids - 1] : b);
        free(bs);
        _arb_vec_clear(args, n->nkids ? (slong) n->nkids : 1);
        return st;
    }
    case N_INT:
        return aev_int(C, n, out, b);
    case N_CFUNC:
        if (n->cf && n->cf->ballfn) {
            arb_ptr args = _arb_vec_init(n->nkids ? (slong) n->nkids : 1);
            for (i = 0; i < n->nkids && !st; i++)
                st = aev(C, n->kids[i], args + i, b);
            if (!st)
                st = ((aniso_expr_ball_cfunc) n->cf->ballfn)(out, n->nkids, args, p,
                                                             n->cf->data);
            _arb_vec_clear(args, n->nkids ? (slong) n->nkids : 1);
            return st;
        }
        return anotsup(n, n->name ? n->name : "the expression");
    default:
        return anotsup(n, n->name ? n->name : "the expression");
    }
}

int
aniso_arb_eval_node(actx *C, const node *n, arb_t out, const abind *b)
{
    return aev(C, n, out, b);
}

/* ---- Integrals (Arb's rigorous integration) -------------------------------- */

/* Complex bindings inside an integrand: the integration variable (a
 * complex ball when Arb checks holomorphy), sum variables and the
 * parameters of defined functions called inside it. */
typedef struct cbind {
    mpfr_srcptr *slot;
    acb_srcptr val;
    const struct cbind *up;
} cbind;

static int cev(actx *C, const node *n, acb_t out, const cbind *cb, const abind *b);

/* The exact integer a complex ball holds. */
static int
cget_long(const node *n, const acb_t x, long lo, long hi, const char *what, long *out)
{
    if (!arb_is_zero(acb_imagref(x)))
        return aniso_error(ANISO_ENOCONV, "column %zu: %s is not real", n->col, what);
    return aget_long(n, acb_realref(x), lo, hi, what, out);
}

/* Re z > 0 on the whole ball: where sqrt, log and a real power are the
 * analytic continuations of their real values (elsewhere MPFR gives NaN
 * on the real line, or the branch cut is near). */
static int
re_positive(const acb_t z)
{
    return arb_is_positive(acb_realref(z));
}

static int
cev_func(actx *C, const node *n, acb_t y, const cbind *cb, const abind *b)
{
    slong p = C->prec;
    acb_t a, c;
    size_t i;
    long k;
    int st = ANISO_SUCCESS;
    acb_init(a);
    acb_init(c);
    switch (n->fid) {
    case F_MIN: case F_MAX:
        /* piecewise: holomorphic where the real parts of the arguments
         * are ordered on the whole ball (acb_real_min/max, analytic) */
        for (i = 0; i < n->nkids && !st; i++) {
            if ((st = cev(C, n->kids[i], a, cb, b)))
                break;
            if (i == 0)
                acb_set(y, a);
            else if (n->fid == F_MIN)
                acb_real_min(y, y, a, 1, p);
            else
                acb_real_max(y, y, a, 1, p);
        }
        break;
    case F_BESSELJ:
        if ((st = cev(C, n->kids[0], a, cb, b)) || (st = cev(C, n->kids[1], c, cb, b)))
            break;
        if ((st = cget_long(n, a, -ANISO_EXPR_MAX_BESSEL_ORDER, ANISO_EXPR_MAX_BESSEL_ORDER,
                            "a Bessel function of a non-integer order", &k)))
            break;
        /* J_n of an integer order is entire */
        acb_hypgeom_bessel_j(y, a, c, p);
        break;
    default:
        if ((st = cev(C, n->kids[0], a, cb, b)))
            break;
        switch (n->fid) {
        case F_SIN: acb_sin(y, a, p); break;
        case F_COS: acb_cos(y, a, p); break;
        case F_TAN: acb_tan(y, a, p); break;
        case F_SINH: acb_sinh(y, a, p); break;
        case F_COSH: acb_cosh(y, a, p); break;
        case F_TANH: acb_tanh(y, a, p); break;
        case F_EXP: acb_exp(y, a, p); break;
        case F_SINC: acb_sinc(y, a, p); break;
        case F_GAMMA: acb_gamma(y, a, p); break;
        case F_LOG: case F_SQRT:
            if (!re_positive(a))
                acb_indeterminate(y);
            else if (n->fid == F_LOG)
                acb_log_analytic(y, a, 1, p);
            else
                acb_sqrt_analytic(y, a, 1, p);
            break;
        case F_ABS: acb_real_abs(y, a, 1, p); break;
        case F_FLOOR: acb_real_floor(y, a, 1, p); break;
        case F_CEIL: acb_real_ceil(y, a, 1, p); break;
        default:
            st = anotsup(n, n->name ? n->name : "a function in an integrand");
        }
    }
    acb_clear(a);
    acb_clear(c);
    return st;
}

static int
cev_sum(actx *C, const node *n, acb_t y, const cbind *cb, const abind *b)
{
    acb_t lo, hi, k, t;
    long a = 0, z = -1, i;
    int st, prod = n->type == N_PROD;
    cbind inner;
    acb_init(lo);
    acb_init(hi);
    acb_init(k);
    acb_init(t);
    if ((st = cev(C, n->kids[2], lo, cb, b)) || (st = cev(C, n->kids[3], hi, cb, b))
        || (st = cget_long(n, lo, LONG_MIN / 2, LONG_MAX / 2,
                           "a sum bound that is not one integer", &a))
        || (st = cget_long(n, hi, LONG_MIN / 2, LONG_MAX / 2,
                           "a sum bound that is not one integer", &z)))
        goto done;
    if (z >= a && (unsigned long) (z - a) >= (unsigned long) ANISO_EXPR_MAX_SUM_TERMS) {
        st = anotsup(n, "a sum over too many terms");
        goto done;
    }
    acb_set_ui(y, prod ? 1 : 0);
    inner.slot = (mpfr_srcptr *) &n->bind;
    inner.val = k;
    inner.up = cb;
    for (i = a; i <= z && !st; i++) {
        acb_set_si(k, i);
        if ((st = cev(C, n->kids[0], t, &inner, b)))
            break;
        if (prod)
            acb_mul(y, y, t, C->prec);
        else
            acb_add(y, y, t, C->prec);
    }
done:
    acb_clear(lo);
    acb_clear(hi);
    acb_clear(k);
    acb_clear(t);
    return st;
}

static int
cev_pow(actx *C, acb_t out, const acb_t a, const acb_t c)
{
    slong p = C->prec;
    if (arb_is_zero(acb_imagref(c)) && arb_is_exact(acb_realref(c)) && arb_is_int(acb_realref(c))
        && arf_cmpabs_2exp_si(arb_midref(acb_realref(c)), 30) < 0) {
        /* an integer power: entire (a pole at 0 for a negative one,
         * where the division gives a non-finite ball) */
        fmpz_t z;
        fmpz_init(z);
        arf_get_fmpz(z, arb_midref(acb_realref(c)), ARF_RND_DOWN);
        acb_pow_fmpz(out, a, z, p);
        fmpz_clear(z);
    } else if (re_positive(a))
        acb_pow_analytic(out, a, c, 1, p);
    else
        acb_indeterminate(out);
    return ANISO_SUCCESS;
}

/* The complex enclosure of an integrand: every operation used is
 * holomorphic on the ball wherever the result is finite (piecewise
 * functions are decided on the whole ball, sqrt/log/real powers need a
 * positive real part), as acb_calc_integrate requires. */
static int
cev(actx *C, const node *n, acb_t out, const cbind *cb, const abind *b)
{
    slong p = C->prec;
    acb_t a, c;
    size_t i;
    int st = ANISO_SUCCESS;
    if (C->e->deadline > 0 && ++C->tick >= 4096) {
        C->tick = 0;
        if ((double) clock() / CLOCKS_PER_SEC > C->e->deadline) {
            C->timed_out = 1;
            return aniso_error(ANISO_ENOCONV, "the time limit ran out");
        }
    }
    switch (n->type) {
    case N_NUM: case N_PI:
        arb_zero(acb_imagref(out));
        return aev(C, n, acb_realref(out), b);
    case N_VAR: {
        const cbind *s;
        for (s = cb; s; s = s->up)
            if (s->slot == n->slot) {
                acb_set(out, s->val);
                return ANISO_SUCCESS;
            }
        arb_zero(acb_imagref(out));
        return aev(C, n, acb_realref(out), b);
    }
    case N_NEG:
        if ((st = cev(C, n->kids[0], out, cb, b)))
            return st;
        acb_neg(out, out);
        return ANISO_SUCCESS;
    case N_ADD: case N_SUB: case N_MUL: case N_DIV: case N_POW:
        acb_init(a);
        acb_init(c);
        if (!(st = cev(C, n->kids[0], a, cb, b)) && !(st = cev(C, n->kids[1], c, cb, b))) {
            switch (n->type) {
            case N_ADD: acb_add(out, a, c, p); break;
            case N_SUB: acb_sub(out, a, c, p); break;
            case N_MUL: acb_mul(out, a, c, p); break;
            case N_DIV: acb_div(out, a, c, p); break;
            default: st = cev_pow(C, out, a, c);
            }
        }
        acb_clear(a);
        acb_clear(c);
        return st;
    case N_FUNC:
        return cev_func(C, n, out, cb, b);
    case N_SUM: case N_PROD:
        return cev_sum(C, n, out, cb, b);
    case N_CALL: {
        acb_ptr args = _acb_vec_init(n->nkids ? (slong) n->nkids : 1);
        cbind *bs = calloc(n->nkids ? n->nkids : 1, sizeof *bs);
        if (!bs) {
            _acb_vec_clear(args, n->nkids ? (slong) n->nkids : 1);
            return ANISO_ENOMEM;
        }
        for (i = 0; i < n->nkids && !st; i++) {
            st = cev(C, n->kids[i], args + i, cb, b);
            bs[i].slot = &n->args[i];
            bs[i].val = args + i;
            bs[i].up = i ? &bs[i - 1] : cb;
        }
        if (!st)
            st = cev(C, n->body, out, n->nkids ? &bs[n->nkids - 1] : cb, b);
        free(bs);
        _acb_vec_clear(args, n->nkids ? (slong) n->nkids : 1);
        return st;
    }
    default:
        return anotsup(n, n->type == N_INT ? "int() inside an integrand"
                          : n->name ? n->name : "the expression in an integrand");
    }
}

typedef struct {
    actx *C;
    const node *n;      /* the N_INT node */
    const abind *b;     /* the bindings outside it */
    int err;            /* a status other than "no enclosure here" */
} intctx;

/* The integrand for acb_calc_integrate: on the real segment (order 0) the
 * real enclosure (kinks allowed); elsewhere the complex one, which is
 * holomorphic where finite. */
static int
integrand(acb_ptr out, const acb_t x, void *param, slong order, slong prec)
{
    intctx *I = param;
    actx *C = I->C;
    slong p0 = C->prec;
    int st;
    C->prec = prec;
    if (I->err || C->timed_out) {
        acb_indeterminate(out);
        C->prec = p0;
        return 0;
    }
    if (order == 0 && arb_is_zero(acb_imagref(x))) {
        abind in;
        in.slot = (mpfr_srcptr *) &I->n->bind;
        in.val = acb_realref(x);
        in.up = I->b;
        st = aev(C, I->n->kids[0], acb_realref(out), &in);
        arb_zero(acb_imagref(out));
    } else {
        cbind in;
        in.slot = (mpfr_srcptr *) &I->n->bind;
        in.val = x;
        in.up = NULL;
        st = cev(C, I->n->kids[0], out, &in, I->b);
    }
    if (st) {
        acb_indeterminate(out);
        if (st != ANISO_ENOCONV && st != ANISO_ENOTSUP)
            I->err = st;
        else if (st == ANISO_ENOTSUP && !I->err)
            I->err = st;
    }
    C->prec = p0;
    return 0;
}

/* ---- The integral cache: expr_arbcache.c ---- */

/* A growing string. */
typedef struct {
    char *s;
    size_t len, cap;
    int oom;
} sbuf;

static void
sb_add(sbuf *B, const char *t)
{
    size_t l = strlen(t);
    if (B->oom)
        return;
    if (B->len + l + 1 > B->cap) {
        size_t nc = (B->len + l + 1) * 2;
        char *ns = realloc(B->s, nc);
        if (!ns) {
            B->oom = 1;
            return;
        }
        B->s = ns;
        B->cap = nc;
    }
    memcpy(B->s + B->len, t, l + 1);
    B->len += l;
}

/* The slots bound inside the integrand while it is walked. */
typedef struct fslot {
    mpfr_srcptr *slot;
    const struct fslot *up;
} fslot;

/* The shape of n (the variables bound inside it by their depth, the
 * outer ones by their order of first use, their nodes kept in ext). */
static void
fingerprint(sbuf *B, const node *n, const fslot *in, const node **ext, size_t *next,
            size_t maxext, int depth)
{
    char buf[64];
    size_t i;
    if (depth > 400 || *next > maxext) {
        B->oom = 1;
        return;
    }
    snprintf(buf, sizeof buf, "(%d,%d", (int) n->type, n->fid);
    sb_add(B, buf);
    switch (n->type) {
    case N_NUM:
        sb_add(B, ",");
        sb_add(B, n->name);
        break;
    case N_VAR: {
        const fslot *s;
        int d = 0;
        for (s = in; s; s = s->up, d++)
            if (s->slot == n->slot)
                break;
        if (s)
            snprintf(buf, sizeof buf, ",b%d", d);
        else {
            for (i = 0; i < *next; i++)
                if (ext[i]->slot == n->slot)
                    break;
            if (i == *next) {
                if (*next == maxext) {
                    B->oom = 1;
                    return;
                }
                ext[(*next)++] = n;
            }
            snprintf(buf, sizeof buf, ",e%zu", i);
        }
        sb_add(B, buf);
        break;
    }
    case N_INT: case N_SUM: case N_PROD: {
        fslot f;
        for (i = 2; i < n->nkids; i++)
            fingerprint(B, n->kids[i], in, ext, next, maxext, depth + 1);
        f.slot = (mpfr_srcptr *) &n->bind;
        f.up = in;
        fingerprint(B, n->kids[0], &f, ext, next, maxext, depth + 1);
        break;
    }
    case N_CALL: {
        fslot *fs = calloc(n->nkids ? n->nkids : 1, sizeof *fs);
        if (!fs) {
            B->oom = 1;
            return;
        }
        for (i = 0; i < n->nkids; i++) {
            fingerprint(B, n->kids[i], in, ext, next, maxext, depth + 1);
            fs[i].slot = &n->args[i];
            fs[i].up = i ? &fs[i - 1] : in;
        }
        /* the body sees only its parameters and free variables */
        fingerprint(B, n->body, n->nkids ? &fs[n->nkids - 1] : in, ext, next, maxext,
                    depth + 1);
        free(fs);
        break;
    }
    default:
        for (i = 0; i < n->nkids; i++)
            fingerprint(B, n->kids[i], in, ext, next, maxext, depth + 1);
    }
    sb_add(B, ")");
}

/* A ball narrow enough to integrate with: exact, or of relative radius
 * below 2^(10 - prec) (a let such as 1/10). */
static int
pointlike(const arb_t x, slong prec)
{
    if (!arb_is_finite(x))
        return 0;
    if (arb_is_exact(x))
        return 1;
    return arb_rel_accuracy_bits(x) >= prec - 10;
}

static void
sb_ball(sbuf *B, const arb_t x)
{
    char *d;
    if (arb_is_exact(x) && arf_is_int(arb_midref(x))
        && arf_cmpabs_2exp_si(arb_midref(x), 62) < 0) {
        /* the common case, an integer: its digits, without printf */
        char buf[24], *q = buf + sizeof buf;
        slong v = arf_get_si(arb_midref(x), ARF_RND_DOWN);
        ulong u = v < 0 ? (ulong) -v : (ulong) v;
        *--q = '\0';
        do
            *--q = (char) ('0' + u % 10);
        while ((u /= 10) > 0);
        *--q = v < 0 ? '-' : '+';
        *--q = '|';
        sb_add(B, q);
        return;
    }
    d = arb_dump_str(x);
    if (!d) {
        B->oom = 1;
        return;
    }
    sb_add(B, "|");
    sb_add(B, d);
    flint_free(d);
}

static int
is_inf_node(const node *n)
{
    while (n->type == N_NEG)
        n = n->kids[0];
    return n->type == N_INF;
}

/* A branch point at the lower end lo of a piece (r^b at r = 0, b not an
 * integer): the complex enclosure near lo is not finite, and Arb would
 * bisect towards lo until its budget ends.  Then [lo, lo + e] is bounded
 * directly, e times the real enclosure of f on the whole segment (the
 * integral of f over it lies in e f([lo, lo + e]), rigorously), with e =
 * (hi - lo) 2^-k for the first k in 16, 32, ... whose bound is within
 * tol/4, and lo moves to lo + e (*piece gets the bound).  0 when lo is
 * regular or no k will do. */
static int
carve_low(intctx *I, acb_t lo, const acb_t hi, const mag_t tol, arb_t piece, slong p)
{
    acb_t z, f;
    arb_t len, e;
    mag_t t;
    slong k;
    int done = 0;
    acb_init(z);
    acb_init(f);
    arb_init(len);
    arb_init(e);
    mag_init(t);
    arb_sub(len, acb_realref(hi), acb_realref(lo), p);
    /* the probe: a complex ball about lo, 2^-10 of the piece wide */
    acb_set(z, lo);
    arb_get_mag(t, len);
    mag_mul_2exp_si(t, t, -10);
    mag_set(arb_radref(acb_realref(z)), t);
    mag_set(arb_radref(acb_imagref(z)), t);
    integrand(f, z, I, 1, p);
    if (!acb_is_finite(f) && !I->err && !I->C->timed_out) {
        for (k = 16; k <= 4 * p && !done && !I->err; k *= 2) {
            arb_mul_2exp_si(e, len, -k);
            arf_t u;
            arf_init(u);
            /* e exact (len is the difference of exact ends, rounded: any
             * e will do), the segment [lo, lo + e] with exact ends */
            /* a power of two, so that the ball [lo, lo + e] is exactly
             * mid lo + e/2, radius e/2: its lower end is lo, not below it
             * (x^1.5 of a ball reaching below 0 is NaN) */
            arf_set_si_2exp_si(arb_midref(e), 1, arf_abs_bound_lt_2exp_si(arb_midref(e)) - 1);
            mag_zero(arb_radref(e));
            arf_mul_2exp_si(u, arb_midref(e), -1);
            arb_zero(acb_imagref(z));
            arf_add(arb_midref(acb_realref(z)), arb_midref(acb_realref(lo)), u, ARF_PREC_EXACT,
                    ARF_RND_DOWN);
            arf_get_mag_lower(arb_radref(acb_realref(z)), u);  /* exact: a power of 2 */
            arf_clear(u);
            integrand(f, z, I, 0, p);
            if (!arb_is_finite(acb_realref(f)))
                continue;
            arb_mul(piece, acb_realref(f), e, p);
            arb_get_mag(t, piece);
            mag_mul_2exp_si(t, t, 2);
            if (mag_cmp(t, tol) <= 0) {
                /* exactly (e is a power of 2): the next piece starts
                 * where this one ends, at an exact point */
                arf_add(arb_midref(acb_realref(lo)), arb_midref(acb_realref(lo)),
                        arb_midref(e), ARF_PREC_EXACT, ARF_RND_DOWN);
                done = 1;
            }
        }
    }
    acb_clear(z);
    acb_clear(f);
    arb_clear(len);
    arb_clear(e);
    mag_clear(t);
    return done;
}

/* Enclose the integral over [a, b] (a < b certain) split at the
 * breakpoints pts[0..m) (sorted, strictly inside). */
static int
integrate_pieces(actx *C, intctx *I, arb_t out, const arb_t a, const arb_t b, arb_srcptr pts,
                 size_t m)
{
    acb_t r, lo, hi;
    mag_t tol;
    acb_calc_integrate_opt_t opt;
    size_t i;
    slong p = C->prec;
    int st = ANISO_SUCCESS, retried = 0;
    arb_t cut;
    arb_init(cut);
    acb_init(r);
    acb_init(lo);
    acb_init(hi);
    mag_init(tol);
    acb_calc_integrate_opt_init(opt);
    /* an integrand Arb cannot bound near a point (r^b at 0, a removable
     * 0/0) would use the default budget of 1000 prec + prec^2
     * evaluations for nothing: the smooth integrands of claims need a few
     * hundred */
    opt->eval_limit = 50 * p + 1000;
    /* the absolute floor: 2^-prec (an integral that is 0 must still end) */
    mag_set_ui_2exp_si(tol, 1, -p);
    arb_zero(out);
    for (i = 0; i <= m && !st; i++) {
        acb_set_arb(lo, i == 0 ? a : pts + i - 1);
        acb_set_arb(hi, i == m ? b : pts + i);
        arb_zero(cut);
        if (acb_is_exact(lo) && carve_low(I, lo, hi, tol, cut, p))
            arb_add(out, out, cut, p);
        acb_calc_integrate(r, integrand, I, lo, hi, p, tol, opt, p);
        if (I->err)
            st = I->err == ANISO_ENOTSUP ? ANISO_ENOTSUP : I->err;
        else if (C->timed_out)
            st = aniso_error(ANISO_ENOCONV, "the time limit ran out");
        else if (!arb_is_zero(acb_imagref(r)) && !arb_contains_zero(acb_imagref(r)))
            st = aniso_error(ANISO_ENOTSUP, "column %zu: int() of a real integrand came out "
                             "complex", I->n->col);
        else
            arb_add(out, out, acb_realref(r), p);
        if (!st && i == m && !retried && !arb_contains_zero(out)
            && arb_rel_accuracy_bits(out) < p - 16) {
            /* the absolute floor 2^-prec is too coarse for a small
             * integral (exp(-132) at a = 11.5): once more, relative to it */
            arb_get_mag_lower(tol, out);
            mag_mul_2exp_si(tol, tol, -p);
            retried = 1;
            arb_zero(out);
            i = (size_t) -1;
        }
    }
    acb_clear(r);
    acb_clear(lo);
    acb_clear(hi);
    mag_clear(tol);
    arb_clear(cut);
    return st;
}

/* +1 for inf, -1 for -inf (the parity of the minus signs). */
static int
inf_sign(const node *n)
{
    int s = 1;
    while (n->type == N_NEG) {
        s = -s;
        n = n->kids[0];
    }
    return s;
}

/* Sort the breakpoints pts[0..k) by midpoint, keep those certainly inside
 * (lo, hi) and certainly apart: their number. */
static size_t
inner_points(arb_ptr pts, size_t k, const arb_t lo, const arb_t hi)
{
    size_t i, j, m = 0;
    for (i = 0; i < k; i++)
        if (arb_lt(lo, pts + i) && arb_lt(pts + i, hi))
            arb_swap(pts + m++, pts + i);
    for (i = 1; i < m; i++)
        for (j = i; j > 0 && arf_cmp(arb_midref(pts + j - 1), arb_midref(pts + j)) > 0; j--)
            arb_swap(pts + j - 1, pts + j);
    for (i = 1, j = m ? 1 : 0; i < m; i++)
        if (arb_lt(pts + j - 1, pts + i))
            arb_swap(pts + j++, pts + i);
    return j;
}

/* int(f, x, lo, hi) with lo = -inf and/or hi = inf: Arb's integration
 * over the finite part [lo, T] ([-T, hi], [-T, T]) plus the certified
 * tails beyond T (aniso_arb_tail), T = 2 max(1, |finite limits and
 * breakpoints|) doubled until the tails' enclosures are below 2^-prec of
 * the first tail bound (a Gaussian) or are exact (a power), at most 64
 * times. */
static int
integrate_inf(actx *C, const node *n, const abind *b, arb_t out, arb_ptr lims, size_t nl,
              int loinf, int hiinf)
{
    slong p = C->prec;
    arb_t T, t, lo, hi, th, tl, first;
    arf_t m;
    size_t i, np;
    int st = ANISO_ENOTSUP, it, have_first = 0, done;
    intctx I;
    arb_init(T);
    arb_init(t);
    arb_init(lo);
    arb_init(hi);
    arb_init(th);
    arb_init(tl);
    arb_init(first);
    arf_init(m);
    arf_one(m);
    for (i = 0; i < nl; i++)
        if (!((i == 0 && loinf) || (i == 1 && hiinf))) {
            arb_get_abs_ubound_arf(arb_midref(t), lims + i, 30);
            arf_max(m, m, arb_midref(t));
        }
    arf_mul_2exp_si(m, m, 1);
    arf_set_round(m, m, 30, ARF_RND_CEIL);
    arb_set_arf(T, m);
    for (it = 0; it < 64; it++, arb_mul_2exp_si(T, T, 1)) {
        int sh = hiinf ? aniso_arb_tail(C, n, b, T, 0, th) : (arb_zero(th), 0);
        int sl = !sh && loinf ? aniso_arb_tail(C, n, b, T, 1, tl) : (arb_zero(tl), 0);
        if (C->timed_out)
            break;
        if (sh || sl) {
            st = sh ? sh : sl;
            if (st != ANISO_ENOTSUP)
                break;
            continue;   /* perhaps at a larger T (terms not yet ordered) */
        }
        arb_add(t, th, tl, p);
        st = ANISO_SUCCESS;
        if (!have_first) {
            have_first = 1;
            arb_get_abs_ubound_arf(m, t, p);
            arb_set_arf(first, m);
        }
        /* done when the tails are as narrow as the integral needs */
        if (mag_cmp_2exp_si(arb_radref(t), -p) <= 0
            || (arb_is_exact(first) && arf_is_zero(arb_midref(first))))
            break;
        if (it == 63)
            /* a tail still wide at 2^64 T0 (x^-1.0001): no use */
            st = aniso_error(ANISO_ENOTSUP, "column %zu: the tail of int() to inf stays wide "
                             "(decay too slow)", n->col);
        {
            arb_t r;
            arb_init(r);
            arf_set_mag(arb_midref(r), arb_radref(t));
            arb_mul_2exp_si(first, first, -p);
            done = arb_le(r, first);
            arb_mul_2exp_si(first, first, p);
            arb_clear(r);
            if (done) {
                st = ANISO_SUCCESS;
                break;
            }
        }
    }
    if (C->timed_out)
        st = aniso_error(ANISO_ENOCONV, "the time limit ran out");
    if (st == ANISO_SUCCESS) {
        if (loinf)
            arb_neg(lo, T);
        else
            arb_set(lo, lims);
        if (hiinf)
            arb_set(hi, T);
        else
            arb_set(hi, lims + 1);
        if (!arb_lt(lo, hi))
            st = aniso_error(ANISO_ENOCONV, "column %zu: int() limits overlap", n->col);
    }
    if (st == ANISO_SUCCESS) {
        np = nl > 2 ? inner_points(lims + 2, nl - 2, lo, hi) : 0;
        I.C = C;
        I.n = n;
        I.b = b;
        I.err = 0;
        C->in_int = 1;
        st = integrate_pieces(C, &I, out, lo, hi, lims + 2, np);
        C->in_int = 0;
        if (!st) {
            arb_add(out, out, th, p);
            arb_add(out, out, tl, p);
        }
    } else if (st == ANISO_ENOTSUP && !C->timed_out)
        st = ANISO_ENOTSUP;  /* the message names what has no tail bound */
    arb_clear(T);
    arb_clear(t);
    arb_clear(lo);
    arb_clear(hi);
    arb_clear(th);
    arb_clear(tl);
    arb_clear(first);
    arf_clear(m);
    return st;
}

/* int(f, x, lo, hi, [breakpoints]) enclosed by acb_calc_integrate over
 * each piece between the breakpoints, looked up in the cache first. */
static int
aev_int(actx *C, const node *n, arb_t out, const abind *b)
{
    size_t nl = n->nkids - 2, i, m = 0, next = 0;
    arb_ptr lims = NULL, vals = NULL;
    const node *ext[32];
    sbuf B = { NULL, 0, 0, 0 };
    fslot f;
    int st = ANISO_SUCCESS, sign = 1;
    slong p = C->prec;
    int loinf = 0, hiinf = 0;
    if (C->in_int)
        return anotsup(n, "int() inside an integrand");
    for (i = 0; i < nl; i++)
        if (is_inf_node(n->kids[2 + i])) {
            /* -inf as the lower limit, inf as the upper: a certified tail
             * (expr_tail.c); any other infinite limit has none */
            if (i == 0 && inf_sign(n->kids[2]) < 0)
                loinf = 1;
            else if (i == 1 && inf_sign(n->kids[3]) > 0)
                hiinf = 1;
            else
                return anotsup(n, "int() with this infinite limit");
        }
    lims = _arb_vec_init((slong) nl);
    for (i = 0; i < nl && !st; i++) {
        if ((i == 0 && loinf) || (i == 1 && hiinf))
            continue;   /* lims[i] stays 0; the key says inf */
        st = aev(C, n->kids[2 + i], lims + i, b);
        if (!st && !pointlike(lims + i, p))
            st = arb_is_finite(lims + i)
                 ? aniso_error(ANISO_ENOCONV, "column %zu: int() limits span a box", n->col)
                 : anotsup(n, "int() with a non-finite limit");
    }
    /* the shape of the integrand and the outer variables it reads,
     * found once per node */
    if (!st && !n->afp) {
        node *w = (node *) n;
        sbuf F = { NULL, 0, 0, 0 };
        f.slot = (mpfr_srcptr *) &n->bind;
        f.up = NULL;
        fingerprint(&F, n->kids[0], &f, ext, &next, sizeof ext / sizeof ext[0], 0);
        if (F.oom || !F.s || !(w->afpext = malloc((next ? next : 1) * sizeof *ext))) {
            free(F.s);
            st = anotsup(n, "int() with this integrand");
        } else {
            memcpy(w->afpext, ext, next * sizeof *ext);
            w->afpn = next;
            w->afp = F.s;
        }
    }
    if (!st) {
        next = n->afpn;
        memcpy(ext, n->afpext, next * sizeof *ext);
        {
            arb_t pp;
            arb_init(pp);
            arb_set_si(pp, p);
            sb_ball(&B, pp);  /* the precision, then the shape */
            arb_clear(pp);
        }
        sb_add(&B, n->afp);
    }
    if (!st) {
        vals = _arb_vec_init((slong) (next ? next : 1));
        for (i = 0; i < next && !st; i++) {
            st = aev(C, ext[i], vals + i, b);
            if (!st && !pointlike(vals + i, p))
                st = aniso_error(ANISO_ENOCONV, "column %zu: an integrand's variable spans "
                                 "a box", n->col);
            if (!st)
                sb_ball(&B, vals + i);
        }
        for (i = 0; i < nl && !st; i++)
            if ((i == 0 && loinf) || (i == 1 && hiinf))
                sb_add(&B, i ? "|+inf" : "|-inf");
            else
                sb_ball(&B, lims + i);
        if (!st && B.oom)
            st = ANISO_ENOMEM;
    }
    if (!st) {
        centry *hit = aniso_arbcache_find(C->cache, B.s);
        if (hit) {
            arb_set(out, &hit->val);
            goto done;
        }
    }
    if (!st) {
        arb_srcptr lo = lims, hi = lims + 1;
        arb_ptr pts = lims + 2;
        intctx I;
        if (loinf || hiinf) {
            st = integrate_inf(C, n, b, out, lims, nl, loinf, hiinf);
            goto store;
        }
        if (arb_equal(lims, lims + 1) && arb_is_exact(lims)) {
            arb_zero(out);
            goto store;
        }
        if (arb_gt(lims, lims + 1)) {
            lo = lims + 1;
            hi = lims;
            sign = -1;
        } else if (!arb_lt(lims, lims + 1)) {
            st = aniso_error(ANISO_ENOCONV, "column %zu: int() limits overlap", n->col);
            goto done;
        }
        /* breakpoints certainly inside, sorted by midpoint, overlapping
         * ones dropped (integrating across a kink is still rigorous) */
        m = nl > 2 ? inner_points(pts, nl - 2, lo, hi) : 0;
        I.C = C;
        I.n = n;
        I.b = b;
        I.err = 0;
        C->in_int = 1;
        st = integrate_pieces(C, &I, out, lo, hi, pts, m);
        C->in_int = 0;
        if (st == ANISO_ENOTSUP && I.err == ANISO_ENOTSUP)
            st = ANISO_ENOTSUP;  /* the message names what has no enclosure */
        if (!st && sign < 0)
            arb_neg(out, out);
    store:
        if (!st && arb_is_finite(out)) {
            aniso_arbcache_put(C->cache, B.s, out);
            B.s = NULL;
        }
    }
done:
    free(B.s);
    _arb_vec_clear(lims, (slong) nl);
    if (vals)
        _arb_vec_clear(vals, (slong) (next ? next : 1));
    return st;
}

/* 1 when n has nothing without an enclosure (besselj2int, besseljzero,
 * inf, a C function without a ball version). */
static int
enclosable(const node *n, int depth)
{
    size_t i;
    if (depth > 400)
        return 0;
    if (n->type == N_INF || (n->type == N_CFUNC && !(n->cf && n->cf->ballfn))
        || (n->type == N_FUNC && n->fid == F_BESSELJZERO))
        return 0;
    if (n->type == N_CALL && n->body && !enclosable(n->body, depth + 1))
        return 0;
    for (i = 0; i < n->nkids; i++)
        if (!(n->type == N_INT && (i == 2 || i == 3) && is_inf_node(n->kids[i]))
            && !(n->type == N_FUNC && n->fid == F_BJ2INT && i == 3 && is_inf_node(n->kids[i]))
            && !enclosable(n->kids[i], depth + 1))
            return 0;
    return 1;
}

int
aniso_expr_enclosable(const aniso_expr *e)
{
    return e && e->root && enclosable(e->root, 0);
}

static int
has_int(const node *n, int depth)
{
    size_t i;
    if (depth > 400)
        return 1;
    if (n->type == N_INT)
        return 1;
    if (n->type == N_CALL && n->body && has_int(n->body, depth + 1))
        return 1;
    for (i = 0; i < n->nkids; i++)
        if (has_int(n->kids[i], depth + 1))
            return 1;
    return 0;
}

int
aniso_expr_has_int(const aniso_expr *e)
{
    return e && e->root && has_int(e->root, 0);
}

int
aniso_expr_defs_set_ball(aniso_expr_defs *d, const char *name, aniso_expr_ball_cfunc fn)
{
    size_t i;
    for (i = 0; i < d->ncfuncs; i++)
        if (strcmp(d->cfuncs[i].name, name) == 0) {
            d->cfuncs[i].ballfn = (void *) fn;
            return ANISO_SUCCESS;
        }
    return aniso_error(ANISO_EINVAL, "aniso_expr_defs_set_ball: no C function '%s'", name);
}

int
aniso_expr_enclose(const aniso_expr *e, arb_t out, slong prec, aniso_expr_ball_var var,
                   void *data)
{
    return aniso_expr_enclose_cached(e, out, prec, var, data, NULL);
}

int
aniso_expr_enclose_cached(const aniso_expr *e, arb_t out, slong prec, aniso_expr_ball_var var,
                          void *data, aniso_arb_cache *cache)
{
    actx C;
    memset(&C, 0, sizeof C);
    C.e = e;
    C.var = var;
    C.data = data;
    C.prec = prec;
    C.cache = cache;
    return aev(&C, e->root, out, NULL);
}

