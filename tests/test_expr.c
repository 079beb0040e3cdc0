/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_expr.c: the claim expression language: precedence, functions,
 * integrals and sums, definitions and scoping, the power-law split, and
 * parse errors that name the column. */
#include <config.h>

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "theory/expr.h"
#include "theory/certify.h"

/* Evaluate text at 256 bits with x = 2.385, y = -0.75 and compare with
 * the expected value given as an MPFR-evaluated reference (relative 1e-70,
 * i.e. a few ulps of 256 bits after a handful of operations). */
static void
check_value(const char *text, const aniso_expr_defs *defs, const mpfr_t want)
{
    aniso_expr *e;
    size_t col;
    mpfr_t y, x, yy, d;
    int st = aniso_expr_parse(text, defs, &e, &col);
    ck_assert_msg(st == 0, "'%s' does not parse: %s", text, aniso_error_message());
    mpfr_inits2(256, y, x, yy, d, (mpfr_ptr) 0);
    mpfr_set_d(x, 2.385, MPFR_RNDN);
    mpfr_set_d(yy, -0.75, MPFR_RNDN);
    aniso_expr_set_var(e, "x", x);
    aniso_expr_set_var(e, "y", yy);
    st = aniso_expr_eval(e, y);
    ck_assert_msg(st == 0, "'%s' does not evaluate: %s", text, aniso_error_message());
    mpfr_sub(d, y, want, MPFR_RNDN);
    if (!mpfr_zero_p(want))
        mpfr_div(d, d, want, MPFR_RNDN);
    mpfr_abs(d, d, MPFR_RNDN);
    ck_assert_msg(mpfr_cmp_d(d, 1e-70) <= 0, "'%s' = %.20g, expected %.20g", text,
                  mpfr_get_d(y, MPFR_RNDN), mpfr_get_d(want, MPFR_RNDN));
    mpfr_clears(y, x, yy, d, (mpfr_ptr) 0);
    aniso_expr_free(e);
}

/* Compare with another expression (a different computation of the same
 * number, e.g. 13 + 10*x for a defined function's expansion). */
static void
check_expr(const char *text, const aniso_expr_defs *defs, const char *want_text)
{
    aniso_expr *w;
    size_t col;
    mpfr_t want, x;
    ck_assert_int_eq(aniso_expr_parse(want_text, NULL, &w, &col), 0);
    mpfr_inits2(256, want, x, (mpfr_ptr) 0);
    mpfr_set_d(x, 2.385, MPFR_RNDN);
    aniso_expr_set_var(w, "x", x);
    ck_assert_int_eq(aniso_expr_eval(w, want), 0);
    check_value(text, defs, want);
    mpfr_clears(want, x, (mpfr_ptr) 0);
    aniso_expr_free(w);
}

/* Compare with a double: only for values exact in binary (or exactly the
 * double of x = 2.385 combined exactly). */
static void
check_d(const char *text, const aniso_expr_defs *defs, double want)
{
    mpfr_t w;
    mpfr_init2(w, 256);
    mpfr_set_d(w, want, MPFR_RNDN);
    check_value(text, defs, w);
    mpfr_clear(w);
}

/* Precedence: unary minus below ^, ^ right-associative, left-associative
 * - and /.  Expected values are exact small numbers. */
START_TEST(test_precedence)
{
    check_d("-2^2", NULL, -4);
    check_d("2^-3", NULL, 0.125);
    check_d("2^3^2", NULL, 512);
    check_d("(2^3)^2", NULL, 64);
    check_d("1-2-3", NULL, -4);
    check_d("8/2/2", NULL, 2);
    check_d("2*3+4*5", NULL, 26);
    check_d("-(2+3)*2", NULL, -10);
    check_d("2*-3", NULL, -6);
    check_d("+3 - -2", NULL, 5);
    check_d("-2^-2", NULL, -0.25);
    check_d("2^2*3", NULL, 12);
    check_d("12/3*2", NULL, 8);
    check_d(" 1.5e2 + .5 ", NULL, 150.5);
}
END_TEST

/* Functions against MPFR directly (x = 2.385). */
START_TEST(test_functions)
{
    mpfr_t w, t;
    mpfr_inits2(256, w, t, (mpfr_ptr) 0);
    mpfr_set_d(t, 2.385, MPFR_RNDN);
    mpfr_sin(w, t, MPFR_RNDN);
    mpfr_sqr(w, w, MPFR_RNDN);
    mpfr_mul(t, t, t, MPFR_RNDN);
    mpfr_div(w, w, t, MPFR_RNDN);
    check_value("sinc(x)^2", NULL, w);
    mpfr_set_d(t, 2.385, MPFR_RNDN);
    mpfr_jn(w, 3, t, MPFR_RNDN);
    check_value("besselj(3, x)", NULL, w);
    mpfr_gamma(w, t, MPFR_RNDN);
    check_value("gamma(x)", NULL, w);
    mpfr_const_pi(w, MPFR_RNDN);
    check_value("gamma(1/2)^2", NULL, w);
    check_value("4*atan(1)", NULL, w);
    check_d("sqrt(2)^2", NULL, 2);
    check_d("log(exp(x))", NULL, 2.385);
    check_d("ln(exp(1.25))", NULL, 1.25);
    check_d("abs(y) + floor(x)", NULL, 2.75);
    check_expr("min(3, x, 2.5) + max(y, -1)", NULL, "x - 3/4");
    check_d("sinc(0) + cos(0) + sinh(0)", NULL, 2);
    check_d("cosh(x)^2 - sinh(x)^2", NULL, 1);
    check_expr("tanh(asinh(0.75))", NULL, "3/5");
    check_d("exp(lngamma(6))", NULL, 120);
    mpfr_clears(w, t, (mpfr_ptr) 0);
}
END_TEST

/* Integrals and sums with closed forms. */
START_TEST(test_int_sum)
{
    mpfr_t w;
    mpfr_init2(w, 256);
    check_d("int(u^2, u, 0, 3)", NULL, 9);
    check_d("int(u^2, u, 3, 0)", NULL, -9);
    check_d("int(log(u), u, 0, 1)", NULL, -1);
    check_d("int(1/sqrt(u), u, 0, 1, 0.5)", NULL, 2);
    /* the kink at 1/4 (exact in binary) as a breakpoint */
    check_d("int(abs(u - 0.25), u, 0, 1, 0.25)", NULL, (0.0625 + 0.5625) / 2);
    check_d("int(int(u*v, u, 0, 1), v, 0, 2)", NULL, 1);
    check_d("sum(k, k, 1, 100)", NULL, 5050);
    check_d("sum(k, k, 5, 4)", NULL, 0);
    check_d("prod(k, k, 1, 10)", NULL, 3628800);
    check_d("sum(sum(j*k, j, 1, 3), k, 1, 4)", NULL, 60);
    /* an integral to inf, and the variable x of int shadowing the free x */
    mpfr_const_pi(w, MPFR_RNDN);
    mpfr_sqrt(w, w, MPFR_RNDN);
    mpfr_div_2ui(w, w, 1, MPFR_RNDN);
    check_value("int(exp(-x^2), x, 0, inf)", NULL, w);
    check_expr("int(x, x, 0, 1) + x", NULL, "1/2 + x");
    /* the oscillatory Bessel integral: int_0^inf J_1^2 / x = 1/2 */
    check_d("besselj2int(1, -1, 0, inf)", NULL, 0.5);
    mpfr_clear(w);
}
END_TEST

/* Defined functions: parameters are local, other names are free. */
START_TEST(test_defs)
{
    aniso_expr_defs *d = aniso_expr_defs_alloc();
    aniso_expr *e;
    size_t col;
    ck_assert_ptr_nonnull(d);
    ck_assert_int_eq(aniso_expr_defs_define(d, "sq(t) = t*t", &col), 0);
    ck_assert_int_eq(aniso_expr_defs_define(d, "g(a, b) = sq(a) + b*x", &col), 0);
    ck_assert_int_eq(aniso_expr_defs_define(d, "h(gamma) = gamma + 1", &col), 0);
    check_expr("sq(3) + g(2, 10)", d, "13 + 10*x");
    check_d("h(2)", d, 3);
    /* x inside g is the free x even inside an int over x */
    check_expr("int(g(1, 1), x, 0, 1)", d, "1 + x");
    check_d("int(sq(x), x, 0, 3)", d, 9);
    ck_assert_int_eq(aniso_expr_parse("g(1, 2) + y", d, &e, &col), 0);
    ck_assert_uint_eq(aniso_expr_nvars(e), 2);
    ck_assert(aniso_expr_uses_var(e, "x") && aniso_expr_uses_var(e, "y"));
    ck_assert(!aniso_expr_uses_var(e, "a"));
    aniso_expr_free(e);
    /* errors in definitions */
    ck_assert_int_eq(aniso_expr_defs_define(d, "sq(t) = t", &col), ANISO_EFORMAT);
    ck_assert_uint_eq(col, 1);
    ck_assert_int_eq(aniso_expr_defs_define(d, "sin(t) = t", &col), ANISO_EFORMAT);
    ck_assert_int_eq(aniso_expr_defs_define(d, "f(t) t", &col), ANISO_EFORMAT);
    ck_assert_uint_eq(col, 6);
    ck_assert_int_eq(aniso_expr_defs_define(d, "f(t) = t +", &col), ANISO_EFORMAT);
    ck_assert_uint_eq(col, 11);
    /* a function cannot call itself (it is not yet defined) */
    ck_assert_int_eq(aniso_expr_defs_define(d, "r(t) = r(t)", &col), ANISO_EFORMAT);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "unknown function 'r'"));
    aniso_expr_defs_free(d);
}
END_TEST

/* Parse errors: the message and the column. */
static void
check_parse_error(const char *text, size_t want_col, const char *want_msg)
{
    aniso_expr *e = NULL;
    size_t col = 0;
    int st = aniso_expr_parse(text, NULL, &e, &col);
    ck_assert_msg(st == ANISO_EFORMAT, "'%s' parsed", text);
    ck_assert_ptr_null(e);
    ck_assert_msg(col == want_col, "'%s': column %zu, expected %zu (%s)", text, col, want_col,
                  aniso_error_message());
    ck_assert_msg(strstr(aniso_error_message(), want_msg) != NULL, "'%s': message '%s'", text,
                  aniso_error_message());
    {
        char prefix[32];
        snprintf(prefix, sizeof prefix, "column %zu: ", want_col);
        ck_assert_msg(strncmp(aniso_error_message(), prefix, strlen(prefix)) == 0,
                      "'%s': message does not start with '%s'", text, prefix);
    }
}

START_TEST(test_parse_errors)
{
    check_parse_error("2*(3+4", 7, "expected ')' to close the '(' at column 3");
    check_parse_error("sin(x,", 7, "expected a number");
    check_parse_error("2x", 2, "missing operator");
    check_parse_error("foo(1)", 1, "unknown function 'foo'");
    check_parse_error("sin", 1, "'sin' is a function");
    check_parse_error("1 +", 4, "expected a number");
    check_parse_error("int(x, 3, 0, 1)", 8, "must be a variable name");
    check_parse_error(")", 1, "found ')'");
    check_parse_error("3 4", 3, "missing operator");
    check_parse_error("(1 + 2))", 8, "unmatched ')'");
    check_parse_error("besselj(1)", 1, "takes 2 arguments");
    check_parse_error("sum(k, k, 1)", 1, "takes 4 arguments");
    check_parse_error("1e+", 2, "malformed exponent");
    check_parse_error("", 1, "found end of expression");
    check_parse_error("sin(x y)", 7, "expected ',' or ')' in the call of 'sin'");
}
END_TEST

/* Evaluation errors name the column. */
START_TEST(test_eval_errors)
{
    aniso_expr *e;
    size_t col;
    mpfr_t y, v;
    mpfr_inits2(128, y, v, (mpfr_ptr) 0);
    ck_assert_int_eq(aniso_expr_parse("1 + q", NULL, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_eval(e, y), ANISO_EINVAL);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "column 5: variable 'q' has no value"));
    mpfr_set_d(v, 2.5, MPFR_RNDN);
    aniso_expr_set_var(e, "q", v);
    ck_assert_int_eq(aniso_expr_eval(e, y), 0);
    ck_assert(mpfr_cmp_d(y, 3.5) == 0);
    aniso_expr_free(e);
    /* a literal non-integer order is a parse error (column of the order) */
    ck_assert_int_eq(aniso_expr_parse("2 * besselj(1.5, 2)", NULL, &e, &col), ANISO_EFORMAT);
    ck_assert_uint_eq(col, 13);
    /* a computed one cannot be evaluated as written */
    ck_assert_int_eq(aniso_expr_parse("2 * besselj(3/2, 2)", NULL, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_eval(e, y), ANISO_EFORMAT);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "column 5:"));
    aniso_expr_free(e);
    ck_assert_int_eq(aniso_expr_parse("sum(k, k, 0.5, 3)", NULL, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_eval(e, y), ANISO_EFORMAT);
    aniso_expr_free(e);
    /* a sum over 1e8 terms is refused before it runs */
    ck_assert_int_eq(aniso_expr_parse("sum(k, k, 1, 1e8)", NULL, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_eval(e, y), ANISO_EFORMAT);
    aniso_expr_free(e);
    /* log of a negative number is NaN, not an error */
    ck_assert_int_eq(aniso_expr_parse("log(-1)", NULL, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_eval(e, y), 0);
    ck_assert(mpfr_nan_p(y));
    aniso_expr_free(e);
    mpfr_clears(y, v, (mpfr_ptr) 0);
}
END_TEST

/* Depth and size limits hold during parsing: 50,000 nested '(', leading
 * '-' or chained '^' give an error, not a stack overflow; a flat sum of
 * 250 terms is fine. */
START_TEST(test_limits)
{
    static const char *const pre[] = { "(", "-", "2^" };
    size_t k, i, col, n = 50000;
    aniso_expr *e = NULL;
    mpfr_t y;
    mpfr_init2(y, 64);
    for (k = 0; k < 3; k++) {
        size_t lp = strlen(pre[k]);
        char *t = malloc(n * (lp + 1) + 8), *q = t;
        ck_assert_ptr_nonnull(t);
        for (i = 0; i < n; i++) {
            memcpy(q, pre[k], lp);
            q += lp;
        }
        *q++ = '1';
        if (k == 0)
            for (i = 0; i < n; i++)
                *q++ = ')';
        *q = '\0';
        ck_assert_int_eq(aniso_expr_parse(t, NULL, &e, &col), ANISO_EFORMAT);
        ck_assert_ptr_nonnull(strstr(aniso_error_message(), "nested more than"));
        free(t);
    }
    {
        char *t = malloc(250 * 2 + 1), *q = t;
        for (i = 0; i < 250; i++) {
            *q++ = i ? '+' : ' ';
            *q++ = '1';
        }
        *q = '\0';
        ck_assert_int_eq(aniso_expr_parse(t, NULL, &e, &col), 0);
        ck_assert_int_eq(aniso_expr_eval(e, y), 0);
        ck_assert(mpfr_cmp_ui(y, 250) == 0);
        aniso_expr_free(e);
        free(t);
    }
    mpfr_clear(y);
}
END_TEST

/* The power-law split used by asymptotic claims. */
START_TEST(test_power_law)
{
    static const struct {
        const char *text;
        double coef, expo;
        int q;
    } ok[] = {
        { "3*N^-2*log(N)", 3, -2, 1 },
        { "N^(-(1+c))/2", 0.5, -1.25, 0 },
        { "(pi^2/3) * N^2", M_PI * M_PI / 3, 2, 0 },
        { "N*log(N)^2/N^3", 1, -2, 2 },
        { "-N^-1", -1, -1, 0 },
    };
    aniso_expr *e, *cf, *ex;
    size_t i, col;
    int q;
    mpfr_t y, c;
    mpfr_inits2(128, y, c, (mpfr_ptr) 0);
    mpfr_set_d(c, 0.25, MPFR_RNDN);
    for (i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        ck_assert_int_eq(aniso_expr_parse(ok[i].text, NULL, &e, &col), 0);
        ck_assert_msg(aniso_expr_power_law(e, "N", &cf, &ex, &q, &col) == 0, "%s: %s",
                      ok[i].text, aniso_error_message());
        aniso_expr_set_var(cf, "c", c);
        aniso_expr_set_var(ex, "c", c);
        ck_assert_int_eq(aniso_expr_eval(cf, y), 0);
        ck_assert_msg(fabs(mpfr_get_d(y, MPFR_RNDN) - ok[i].coef) <= 1e-15 * fabs(ok[i].coef),
                      "%s: coefficient %g", ok[i].text, mpfr_get_d(y, MPFR_RNDN));
        ck_assert_int_eq(aniso_expr_eval(ex, y), 0);
        ck_assert_msg(fabs(mpfr_get_d(y, MPFR_RNDN) - ok[i].expo) <= 1e-15, "%s: exponent %g",
                      ok[i].text, mpfr_get_d(y, MPFR_RNDN));
        ck_assert_int_eq(q, ok[i].q);
        aniso_expr_free(cf);
        aniso_expr_free(ex);
        aniso_expr_free(e);
    }
    ck_assert_int_eq(aniso_expr_parse("N^2 + 1", NULL, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_power_law(e, "N", &cf, &ex, &q, &col), ANISO_EFORMAT);
    aniso_expr_free(e);
    ck_assert_int_eq(aniso_expr_parse("2*sin(N)", NULL, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_power_law(e, "N", &cf, &ex, &q, &col), ANISO_EFORMAT);
    ck_assert_uint_eq(col, 3);
    aniso_expr_free(e);
    mpfr_clears(y, c, (mpfr_ptr) 0);
}
END_TEST

/* C functions, and the statistics of integrals. */
static int
twice(mpfr_t y, size_t n, mpfr_srcptr *args, void *data)
{
    (void) n;
    (void) data;
    mpfr_mul_2ui(y, args[0], 1, MPFR_RNDN);
    return ANISO_SUCCESS;
}

START_TEST(test_cfunc_stats)
{
    aniso_expr_defs *d = aniso_expr_defs_alloc();
    aniso_expr *e;
    aniso_expr_stats s;
    size_t col;
    mpfr_t y;
    mpfr_init2(y, 128);
    ck_assert_int_eq(aniso_expr_defs_add_cfunc(d, "twice", 1, twice, NULL), 0);
    ck_assert_int_eq(aniso_expr_defs_add_cfunc(d, "twice", 1, twice, NULL), ANISO_EINVAL);
    check_expr("twice(x) + int(twice(u), u, 0, 1)", d, "2*x + 1");
    ck_assert_int_eq(aniso_expr_parse("twice(1, 2)", d, &e, &col), ANISO_EFORMAT);
    ck_assert_int_eq(aniso_expr_parse("int(u, u, 0, 1) + int(u^2, u, 0, 1)", d, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_eval(e, y), 0);
    aniso_expr_get_stats(e, &s);
    ck_assert_uint_eq(s.integrals, 2);
    ck_assert(s.max_relerr < 1e-25);   /* 3/4 of 128 bits */
    ck_assert_str_eq(aniso_expr_text(e), "int(u, u, 0, 1) + int(u^2, u, 0, 1)");
    aniso_expr_free(e);
    aniso_expr_defs_free(d);
    mpfr_clear(y);
}
END_TEST

/* The ball of x for aniso_expr_enclose: data points to it. */
static int
ball_x(arb_t out, const char *name, slong prec, void *data)
{
    (void) prec;
    if (strcmp(name, "x") != 0)
        return aniso_error(ANISO_ENOTSUP, "no ball for %s", name);
    arb_set(out, (arb_srcptr) data);
    return ANISO_SUCCESS;
}

/* Enclosures contain the MPFR value at every point of the ball (checked
 * at 41 points, ends included: an enclosure must hold at each, whatever
 * the rounding), and J_1 over [10, 10.01] stays tight (the J_n(m) +- r
 * bound from |J_n'| <= 1: radius <= 0.005 + rounding, where Arb alone
 * gives about 10); int() has no enclosure. */
START_TEST(test_enclose)
{
    static const char *const texts[] = {
        "besselj(1, x)", "besselj(2, x)*sin(x) + exp(-x^2)/sqrt(1 + x^2)", "sinc(x)^2",
        "abs(x + 1)^2.5 + log(1 + x^2)", "abs(x)^2.5 + abs(x)^0.5", "min(x, 3) - max(x^2, 0.5)", "sum(x^k/k, k, 1, 20)",
        "sq(x + 1) - 0.1*cos(x)", "besselj(3, -x) + gamma(2 + x^2)"
    };
    static const double ranges[][2] = { { -0.5, 0.7 }, { 10, 10.01 }, { 0.25, 0.2501 } };
    aniso_expr_defs *defs = aniso_expr_defs_alloc();
    size_t i, j, col;
    int k;
    arb_t xb, y;
    arf_t lo, hi, t;
    mpfr_t x, v;
    ck_assert_int_eq(aniso_expr_defs_define(defs, "sq(t) = t*t", &col), 0);
    arb_init(xb);
    arb_init(y);
    arf_init(lo);
    arf_init(hi);
    arf_init(t);
    mpfr_inits2(256, x, v, (mpfr_ptr) 0);
    for (i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        aniso_expr *e;
        ck_assert_int_eq(aniso_expr_parse(texts[i], defs, &e, &col), 0);
        aniso_expr_set_var(e, "x", x);
        for (j = 0; j < sizeof ranges / sizeof ranges[0]; j++) {
            arf_set_d(lo, ranges[j][0]);
            arf_set_d(hi, ranges[j][1]);
            arb_set_interval_arf(xb, lo, hi, 256);
            ck_assert_msg(aniso_expr_enclose(e, y, 256, ball_x, xb) == 0, "%s: %s", texts[i],
                          aniso_error_message());
            ck_assert_msg(arb_is_finite(y), "%s over [%g, %g] not finite", texts[i],
                          ranges[j][0], ranges[j][1]);
            for (k = 0; k <= 40; k++) {
                mpfr_set_d(x, ranges[j][0] + (ranges[j][1] - ranges[j][0]) * k / 40.0,
                           MPFR_RNDN);
                ck_assert_int_eq(aniso_expr_eval(e, v), 0);
                arf_set_mpfr(t, v);
                ck_assert_msg(arb_contains_arf(y, t), "%s over [%g, %g] misses its value at "
                              "%g", texts[i], ranges[j][0], ranges[j][1], mpfr_get_d(x, MPFR_RNDN));
            }
            if (i == 0 && j == 1)
                ck_assert_msg(mag_cmp_2exp_si(arb_radref(y), -7) < 0, "J_1 over [10, 10.01] "
                              "has radius %g", mag_get_d(arb_radref(y)));
        }
        aniso_expr_free(e);
    }
    {
        aniso_expr *e;
        arb_t half;
        /* int() with x a ball over a box: split the box first (ENOCONV);
         * at a point, Arb's integration encloses x/2; to inf there is no
         * certified tail (ENOTSUP) */
        ck_assert_int_eq(aniso_expr_parse("int(x*u, u, 0, 1)", NULL, &e, &col), 0);
        arf_set_d(lo, 0.5);
        arf_set_d(hi, 2.0);
        arb_set_interval_arf(xb, lo, hi, 64);
        ck_assert_int_eq(aniso_expr_enclose(e, y, 64, ball_x, xb), ANISO_ENOCONV);
        arb_set_ui(xb, 3);
        ck_assert_int_eq(aniso_expr_enclose(e, y, 64, ball_x, xb), 0);
        arb_init(half);
        arb_set_d(half, 1.5);
        ck_assert_msg(arb_contains(y, half) && mag_cmp_2exp_si(arb_radref(y), -50) < 0,
                      "int(3u, u, 0, 1) enclosed as %s", arb_get_str(y, 20, 0));
        arb_clear(half);
        aniso_expr_free(e);
        /* to inf: Arb over [0, T] and the certified tail exp(-T) (issue
         * 21), so int_0^inf exp(-u) = 1 is enclosed; a growing integrand
         * has no tail bound */
        ck_assert_int_eq(aniso_expr_parse("int(exp(-u), u, 0, inf)", NULL, &e, &col), 0);
        ck_assert_int_eq(aniso_expr_enclose(e, y, 64, ball_x, xb), 0);
        arb_init(half);
        arb_one(half);
        ck_assert_msg(arb_contains(y, half) && mag_cmp_2exp_si(arb_radref(y), -50) < 0,
                      "int(exp(-u), u, 0, inf) enclosed as %s", arb_get_str(y, 20, 0));
        arb_clear(half);
        aniso_expr_free(e);
        ck_assert_int_eq(aniso_expr_parse("int(exp(u), u, 0, inf)", NULL, &e, &col), 0);
        ck_assert_int_eq(aniso_expr_enclose(e, y, 64, ball_x, xb), ANISO_ENOTSUP);
        aniso_expr_free(e);
    }
    arb_clear(xb);
    arb_clear(y);
    arf_clear(lo);
    arf_clear(hi);
    arf_clear(t);
    mpfr_clears(x, v, (mpfr_ptr) 0);
    aniso_expr_defs_free(defs);
}
END_TEST

#include "testutil.h"

/* Issue 21: N^-3/2 is refused with a hint (a person reads N^(-3/2), the
 * grammar (N^-3)/2); a signed exponent before '*' or alone is fine.
 * min/max propagate NaN (mpfr_min would return the other argument), ceil
 * is built in, and a rounding that hides a term is counted. */
START_TEST(test_issue21_language)
{
    aniso_expr *e;
    aniso_expr_stats es;
    size_t col = 0;
    mpfr_t y, x;
    mpfr_inits2(128, y, x, (mpfr_ptr) 0);
    ck_assert_int_eq(aniso_expr_parse("N^-3/2", NULL, &e, &col), ANISO_EFORMAT);
    ck_assert_uint_eq(col, 5);
    ck_assert_msg(strstr(aniso_error_message(), "N^(-3/...)") != NULL, "%s",
                  aniso_error_message());
    ck_assert_int_eq(aniso_expr_parse("2^-3 * 4", NULL, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_eval(e, y), 0);
    ck_assert(mpfr_cmp_d(y, 0.5) == 0);
    aniso_expr_free(e);
    ck_assert_int_eq(aniso_expr_parse("min(1, log(-1))", NULL, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_eval(e, y), 0);
    ck_assert(mpfr_nan_p(y));
    aniso_expr_free(e);
    ck_assert_int_eq(aniso_expr_parse("max(sqrt(-2), 3, 1)", NULL, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_eval(e, y), 0);
    ck_assert(mpfr_nan_p(y));
    aniso_expr_free(e);
    ck_assert_int_eq(aniso_expr_parse("ceil(-2.5) + floor(2.5)", NULL, &e, &col), 0);
    ck_assert_int_eq(aniso_expr_eval(e, y), 0);
    ck_assert(mpfr_cmp_si(y, 0) == 0);
    aniso_expr_free(e);
    /* (x + 1) - x at x = 2^200: the 1 is absorbed at 128 bits, lost = 1 */
    ck_assert_int_eq(aniso_expr_parse("(x + 1) - x", NULL, &e, &col), 0);
    mpfr_set_ui_2exp(x, 1, 200, MPFR_RNDN);
    aniso_expr_set_var(e, "x", x);
    ck_assert_int_eq(aniso_expr_eval(e, y), 0);
    aniso_expr_get_stats(e, &es);
    ck_assert(mpfr_zero_p(y));
    ck_assert_uint_ge(es.absorbed, 1);
    ck_assert(es.lost >= 1);
    /* exact values: nothing is counted */
    mpfr_set_ui(x, 3, MPFR_RNDN);
    ck_assert_int_eq(aniso_expr_eval(e, y), 0);
    aniso_expr_get_stats(e, &es);
    ck_assert_uint_eq(es.absorbed, 0);
    aniso_expr_free(e);
    mpfr_clears(y, x, (mpfr_ptr) 0);
}
END_TEST


int
main(void)
{
Suite *s = suite_create("expr");
    TCase *tc = tcase_create("core");

    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_precedence);
    tcase_add_test(tc, test_functions);
    tcase_add_test(tc, test_int_sum);
    tcase_add_test(tc, test_defs);
    tcase_add_test(tc, test_parse_errors);
    tcase_add_test(tc, test_eval_errors);
    tcase_add_test(tc, test_limits);
    tcase_add_test(tc, test_power_law);
    tcase_add_test(tc, test_cfunc_stats);
    tcase_add_test(tc, test_enclose);
    tcase_add_test(tc, test_issue21_language);
    suite_add_tcase(s, tc);
    return aniso_test_run(s);
}
