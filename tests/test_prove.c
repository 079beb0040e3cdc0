/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_prove.c: the claim checker: every step kind passes on a true claim
 * and fails on a false one, malformed files are rejected with
 * file:line:column before anything runs, runs are reproducible. */
#include <config.h>

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mpfr.h>

#include "core/error.h"
#include "theory/prove.h"

/* Run text; return the table (caller frees); *st receives the status. */
static aniso_prove_table *
run(const char *text, int *st)
{
    aniso_prove_table *t = aniso_prove_table_alloc();
    ck_assert_ptr_nonnull(t);
    *st = aniso_prove_text(t, "t.claim", text);
    return t;
}

static void
expect_rows(const char *text, const int *pass, size_t n)
{
    int st;
    aniso_prove_table *t = run(text, &st);
    size_t i;
    ck_assert_msg(st == 0, "status %d: %s", st, aniso_error_message());
    ck_assert_uint_eq(aniso_prove_table_size(t), n);
    for (i = 0; i < n; i++) {
        const aniso_prove_row *r = aniso_prove_table_row(t, i);
        ck_assert_msg(r->pass == pass[i], "row %zu (%s, %s): pass %d, measured %s, expected %s, "
                      "note %s", i, r->step, r->method, r->pass, r->measured, r->expected,
                      r->note);
        ck_assert_msg((r->margin_value >= 0) == (r->pass != 0) || isnan(r->margin_value)
                      || (r->pass && r->margin_value > 0) || !r->pass,
                      "row %zu: margin sign", i);
    }
    aniso_prove_table_free(t);
}

/* Verdicts: a step out of CPU time is UNDECIDED (not FAILED, not a
 * malformed file); a step that cannot be evaluated as written makes the
 * file malformed with the step's line, keeping the rows before it. */
START_TEST(test_verdicts)
{
    /* about 1e6 terms of an MPFR log at 256 bits: seconds of CPU, far
     * over the 0.05 s budget, under the 1e6-term limit */
    static const char slow[] =
        "identity quick: 1 + 1 = 2\n"
        "identity slow: sum(log(k), k, 1, 999999) = 1\n";
    static const char bad[] =
        "identity ok: 1 = 1\n"
        "identity range: x = x\n"
        "    for x in [1, 0]\n";
    aniso_prove_table *t = aniso_prove_table_alloc();
    int st;
    ck_assert_ptr_nonnull(t);
    aniso_prove_table_set_time_limit(t, 0.05);
    st = aniso_prove_text(t, "slow.claim", slow);
    ck_assert_int_eq(st, 0);
    ck_assert_uint_eq(aniso_prove_table_size(t), 2);
    ck_assert_int_eq(aniso_prove_table_row(t, 0)->verdict, ANISO_PROVE_PROVED);
    ck_assert_int_eq(aniso_prove_table_row(t, 1)->verdict, ANISO_PROVE_UNDECIDED);
    ck_assert(!aniso_prove_table_row(t, 1)->pass);
    ck_assert_uint_eq(aniso_prove_table_count(t, ANISO_PROVE_UNDECIDED), 1);
    ck_assert_uint_eq(aniso_prove_table_failures(t), 1);
    ck_assert_str_eq(aniso_prove_verdict_name(ANISO_PROVE_UNDECIDED), "UNDECIDED");
    st = aniso_prove_text(t, "bad.claim", bad);
    ck_assert_int_eq(st, ANISO_EFORMAT);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "bad.claim:2: step 'range'"));
    ck_assert_uint_eq(aniso_prove_table_size(t), 3);
    aniso_prove_table_free(t);
}
END_TEST

START_TEST(test_true_steps)
{
    static const char text[] =
        "# prose\n"
        "precision 128\n"
        "points 8\n"
        "let a = 3/2\n"
        "def sq(t) = t*t\n"
        "identity binomial: sq(x + y) = x^2 + 2*x*y + y^2\n"
        "    for x in [-2, 2], y in [0.1, 10] log; tol 1e-30\n"
        "integral gauss: int(exp(-u^2), u, -inf, inf) = sqrt(pi)\n"
        "    tol 1e-30\n"
        "inequality amgm: sqrt(x*y) <= (x + y)/2\n"
        "    for x in [0.01, 100] log, y in [0.01, 100] log\n"
        "inequality strict: x < x + 1\n"
        "    for x in [1, 5] int\n"
        "limit sine: n*sin(1/n) = 1\n"
        "    as n -> inf; over [2^20, 2^100]; tol 1e-40\n"
        "asymptotic power: a*N^-a*log(N) + N^-2 ~ a * N^(-a) * log(N)\n"
        "    as N -> inf\n"
        "asymptotic small: sin(e)^2 ~ e^2\n"
        "    as e -> 0; over [2^-10, 2^-50]\n"
        "asymptotic bound: N^-3 ~ N^-2\n"
        "    as N -> inf; bound O\n"
        /* 2000 samples detect about 13 % (u^2 has relative SD 0.89):
         * without `detect 0.2` the default power (1 %) makes it UNDECIDED */
        "mc uniform-mean: u^2 = 1/3\n"
        "    for u in [0, 1]; samples 2000; precision 64; detect 0.2\n";
    static const int pass[] = { 1, 1, 1, 1, 1, 1, 1, 1, 1 };
    expect_rows(text, pass, 9);
}
END_TEST

START_TEST(test_false_steps)
{
    static const char text[] =
        "points 8\n"
        "identity dream: (x + y)^2 = x^2 + y^2\n"
        "    for x in [0.5, 2], y in [0.5, 2]\n"
        "integral wrong-constant: int(exp(-u^2), u, 0, inf) = sqrt(pi)/3\n"
        "inequality reversed: sqrt(x*y) >= (x + y)/2\n"
        "    for x in [0.01, 100] log, y in [0.01, 100] log\n"
        "inequality not-strict: x < x\n"
        "    for x in [1, 5]\n"
        "limit wrong-limit: n*sin(1/n) = 0.999\n"
        "    as n -> inf\n"
        "asymptotic wrong-exponent: N^-2 ~ N^-1\n"
        "    as N -> inf\n"
        "asymptotic wrong-log: N^-2*log(N) ~ N^-2\n"
        "    as N -> inf\n"
        "asymptotic wrong-coefficient: 3*N^-2 ~ 2*N^-2\n"
        "    as N -> inf\n"
        "asymptotic not-a-bound: N^-1 ~ N^-2\n"
        "    as N -> inf; bound O\n"
        "mc wrong-mean: u^2 = 0.4\n"
        "    for u in [0, 1]; samples 4000; precision 64\n"
        "identity nan: sqrt(-1 - x^2) = 1\n"
        "    for x in [0, 1]\n";
    static const int pass[] = { 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 };
    expect_rows(text, pass, 11);
}
END_TEST

/* An exact fit: far out, g = ln|f| - P ln N is 0 (or ln C) to the last
 * bit, so the residual is 0.  The tolerances must still come from the fit's
 * design (a zero residual once made them 0 and failed every true claim),
 * and a wrong exponent, log or constant must still fail there. */
START_TEST(test_exact_fit)
{
    static const char text[] =
        "asymptotic exact: N^-1 ~ N^-1\n"
        "    as N -> inf; over [2^4000, 2^16000]\n"
        "asymptotic exact-c: N^-1 ~ 1*N^-1\n"
        "    as N -> inf; over [2^4000, 2^16000]\n"
        "asymptotic off-exp: N^(-1 - 1/128) ~ N^-1\n"
        "    as N -> inf; over [2^4000, 2^16000]\n"
        "asymptotic off-log: N^-1*log(N) ~ N^-1\n"
        "    as N -> inf; over [2^4000, 2^16000]\n"
        "asymptotic off-c: N^-1 ~ 1.0001*N^-1\n"
        "    as N -> inf; over [2^4000, 2^16000]\n";
    static const int pass[] = { 1, 1, 0, 0, 0 };
    expect_rows(text, pass, 5);
}
END_TEST

/* Monte Carlo power: the row states the relative error the step detects
 * with probability 0.99, (z + 2.326) SE / |value|; with `detect D` a step
 * too weak to see D is UNDECIDED, not PROVED, and so is a step with a
 * single value.  u uniform: u has relative
 * SD 1/sqrt(3), so 2000 samples detect (4 + 2.326) 0.577 / sqrt(2000) =
 * 8.17 % and 200000 detect 0.817 % (the estimated SE is within about 2 %
 * of the true one at 2000 samples, 0.2 % at 200000: the digits checked
 * are safe). */
START_TEST(test_mc_power)
{
    static const char text[] =
        "mc weak: u = 1/2\n"
        "    for u in [0, 1]; samples 2000; precision 64; detect 0.01\n"
        "mc strong: u = 1/2\n"
        "    for u in [0, 1]; samples 200000; precision 64; detect 0.01\n"
        "mc single: x = 1\n"
        "    for x in [1, 1] int; samples 10; precision 64\n";
    int st;
    aniso_prove_table *t = run(text, &st);
    const aniso_prove_row *r;
    ck_assert_int_eq(st, 0);
    r = aniso_prove_table_row(t, 0);
    ck_assert_int_eq(r->verdict, ANISO_PROVE_UNDECIDED);
    ck_assert_msg(strstr(r->expected, "detects 8.") != NULL, "%s", r->expected);
    r = aniso_prove_table_row(t, 1);
    /* Monte Carlo evidence is never a certificate: CHECKED, with its power */
    ck_assert_int_eq(r->verdict, ANISO_PROVE_CHECKED);
    ck_assert_msg(strstr(r->kind, "Monte Carlo detecting 0.8") != NULL, "%s", r->kind);
    ck_assert_msg(strstr(r->expected, "detects 0.8") != NULL, "%s", r->expected);
    /* one enumerated value has no standard error (it once printed "+- -nan"
     * and PROVED) */
    r = aniso_prove_table_row(t, 2);
    ck_assert_int_eq(r->verdict, ANISO_PROVE_UNDECIDED);
    ck_assert_msg(strstr(r->note, "no standard error") != NULL, "%s", r->note);
    aniso_prove_table_free(t);
}
END_TEST

/* One row's verdict, method and note fragment. */
static void
expect_row(const char *text, int verdict, const char *method, const char *frag)
{
    int st;
    aniso_prove_table *t = run(text, &st);
    const aniso_prove_row *r;
    ck_assert_msg(st == 0, "status %d: %s", st, aniso_error_message());
    ck_assert_uint_eq(aniso_prove_table_size(t), 1);
    r = aniso_prove_table_row(t, 0);
    ck_assert_msg(r->verdict == verdict && strcmp(r->method, method) == 0
                  && strstr(r->note, frag) != NULL,
                  "%s: verdict %s, method '%s', measured %s, note %s", r->step,
                  aniso_prove_verdict_name(r->verdict), r->method, r->measured, r->note);
    aniso_prove_table_free(t);
}

/* Certified steps (ball arithmetic, bisection): a true inequality over a
 * box; a constant identity; a claim false on 0.1 % of its box (32 random
 * points miss it with probability 0.97) refuted at a point within that
 * part; a touching inequality (equality at t = 0, no enclosure of its
 * boxes at 0 decides) UNDECIDED when a certificate is required; an
 * identity false only where exp overflows MPFR's exponent range (x > 1e9,
 * exp(x) > 2^(1.4e9), MPFR's default emax is 2^30 - 1) FAILED there. */
START_TEST(test_certified)
{
    expect_row("inequality log-bound: log(x) < x - 0.5\n"
               "    for x in [0.1, 100] log\n",
               ANISO_PROVE_PROVED, "inequality, certified", "certified");
    expect_row("inequality bessel: besselj(1, x)^2 <= 0.34\n"
               "    for x in [-20, 20]\n",
               ANISO_PROVE_PROVED, "inequality, certified", "certified");
    expect_row("identity machin: 4*atan(1) = 16*atan(1/5) - 4*atan(1/239)\n"
               "    tol 1e-70\n",
               ANISO_PROVE_PROVED, "identity, certified", "certified");
    expect_row("inequality notch: (x - 0.3141)^2 >= 1e-6\n"
               "    for x in [-1, 1]\n",
               ANISO_PROVE_FAILED, "inequality, certified", "counterexample at x=0.31");
    /* with pi in it there is no rational Taylor series at 0 */
    expect_row("inequality touching: 1 - (pi*t)^2/3 <= sinc(pi*t)^2\n"
               "    for t in [-1, 1]; certify require; boxes 64\n",
               ANISO_PROVE_UNDECIDED, "inequality, certified", "neither certified nor refuted");
    /* rational: the exact expansion at 0 (g = 2 t^4/45 + ...) decides the
     * boxes touching 0; a coefficient off by 1e-10 is refuted near 0 */
    expect_row("inequality touching-taylor: 1 - t^2/3 <= sinc(t)^2\n"
               "    for t in [-3, 3]; certify require; boxes 64\n",
               ANISO_PROVE_PROVED, "inequality, certified", "exact Taylor expansion");
    expect_row("inequality touching-off: 1 - t^2/3.0000000001 <= sinc(t)^2\n"
               "    for t in [-3, 3]\n",
               ANISO_PROVE_FAILED, "inequality, certified", "counterexample");
    /* the undecided boxes are located: 1/x is infinite at 0, so no
     * enclosure of a box touching 0 decides, and every other box does */
    expect_row("inequality pole: 1/x >= 0\n"
               "    for x in [0, 1]; certify require; boxes 200\n",
               ANISO_PROVE_UNDECIDED, "inequality, certified", "within x in [0, ");
    /* the same with the default (auto): certification undecided, so the
     * sampled check decides, says so, and the word is CHECKED (a sample
     * is evidence, not a proof) */
    expect_row("inequality touching: 1 - (pi*t)^2/3 <= sinc(pi*t)^2\n"
               "    for t in [-1, 1]; boxes 64\n",
               ANISO_PROVE_CHECKED, "inequality", "sampled, not certified");
    expect_row("identity overflow: log(exp(x)) = x + max(0, x - 1e9)\n"
               "    for x in [0, 2e9]; tol 1e-30\n",
               ANISO_PROVE_FAILED, "identity, certified", "inf");
    /* issue 21: integrals by Arb's rigorous integration (a closed form
     * int_0^1 cos(2 pi n x)^2 = 1/2 at every integer n in 1..12, and a
     * false one, 1/6 claimed to be 0 -- int_0^1 x^2 - x/2 = 1/3 - 1/4);
     * a monomial identity over a real box (exact exponents); an identity
     * of a real box far below what its budget could narrow (stops early,
     * sampled, CHECKED) */
    expect_row("integral cos2: int(cos(2*pi*n*x)^2, x, 0, 1) = 1/2\n"
               "    for n in [1, 12] int; tol 1e-30\n",
               ANISO_PROVE_PROVED, "integral, certified", "certified: ball enclosures");
    expect_row("integral sixth: int(x^2 - x/2, x, 0, 1) = 0\n"
               "    tol 1e-30 abs\n",
               ANISO_PROVE_FAILED, "integral, certified", "counterexample");
    expect_row("identity knee: (pi^2/(3*m^2))*w^2*m^2 = (w*pi/sqrt(3))^2\n"
               "    for w in [0.01, 100] log, m in [2, 1024] int\n",
               ANISO_PROVE_PROVED, "identity, certified", "certified symbolically");
    /* off by 1e-30 relative everywhere: the bisection the Taylor model
     * keeps going refutes it at the first midpoint (w = 1) */
    expect_row("identity near-monomial: (pi^2/3)*w^2 = (w*pi/sqrt(3))^2*(1 + 1e-30)\n"
               "    for w in [0.01, 100] log; tol 1e-40\n",
               ANISO_PROVE_FAILED, "identity, certified", "certified counterexample");
    /* the geometric sum, true: in one real parameter a Taylor model
     * certifies it (expr_tmodel.c); in two it has none, and the
     * enclosure on the box, far wider than 1e-40, says so at once */
    expect_row("identity geometric: 1 + sum(q^k, k, 1, 40) = (1 - q^41)/(1 - q)\n"
               "    for q in [0.01, 0.5]; points 4\n",
               ANISO_PROVE_PROVED, "identity, certified", "a Taylor model");
    expect_row("identity geometric-2: 1 + sum((q*u)^k, k, 1, 40) = (1 - (q*u)^41)/(1 - q*u)\n"
               "    for q in [0.01, 0.5], u in [0.5, 1]; points 4\n",
               ANISO_PROVE_CHECKED, "identity", "times the tolerance");
    /* bigO-sum.claim's bound with the constant 3/2 for 2: false only near
     * C1 = C2, p = q (32 random points of the 4-D log box miss it about
     * 98 % of the time); the geometric midpoint of the box, C1 = C2 =
     * p = q = 1, refutes it (2 > 3/2) */
    expect_row("inequality sum-bound-three-halves: C1*p + C2*q <= 1.5*max(C1, C2)*max(p, q)\n"
               "    for C1 in [1e-6, 1e6] log, C2 in [1e-6, 1e6] log, p in [1e-12, 1e12] log, "
               "q in [1e-12, 1e12] log\n",
               ANISO_PROVE_FAILED, "inequality, certified", "counterexample at C1=1");
    /* int() to inf: certified with its tail (issue 21) */
    expect_row("identity gauss: int(exp(-u^2), u, -inf, inf) = sqrt(pi)\n"
               "    tol 1e-30\n",
               ANISO_PROVE_PROVED, "identity, certified", "certified");
    /* an integrand with no tail envelope (atan): sampled, with the reason */
    expect_row("identity gauss-atan: int(exp(-u^2)*atan(u), u, 0, inf) \\\n"
               "        = int(exp(-u^2)*atan(u), u, 0, inf)\n"
               "    tol 1e-30\n",
               ANISO_PROVE_CHECKED, "identity", "tail of int() to inf");
}
END_TEST

/* Malformed files: status, and the location in the message. */
static void
expect_malformed(const char *text, const char *where, const char *what)
{
    int st;
    aniso_prove_table *t = run(text, &st);
    ck_assert_msg(st == ANISO_EFORMAT, "status %d for:\n%s", st, text);
    ck_assert_uint_eq(aniso_prove_table_size(t), 0);
    ck_assert_msg(strncmp(aniso_error_message(), where, strlen(where)) == 0,
                  "message '%s' does not start with '%s'", aniso_error_message(), where);
    ck_assert_msg(strstr(aniso_error_message(), what) != NULL, "message '%s' lacks '%s'",
                  aniso_error_message(), what);
    aniso_prove_table_free(t);
}

START_TEST(test_malformed)
{
    expect_malformed("frobnicate x\n", "t.claim:1:1:", "unknown directive");
    /* the left side "1 +" ends at column 16 */
    expect_malformed("# c\nidentity a: 1 + = 2\n", "t.claim:2:16:", "expected a number");
    expect_malformed("identity a: q = 1\n", "t.claim:1:13:", "unknown variable 'q'");
    expect_malformed("identity a: x = 1\n    for x in [0, 1]\n    tolerance 3\n",
                     "t.claim:3:5:", "unknown clause");
    expect_malformed("    for x in [0, 1]\n", "t.claim:1:5:", "must follow a step");
    expect_malformed("identity a 1 = 1\n", "t.claim:1:12:", "expected ':'");
    expect_malformed("identity a: 1 = 1\nidentity a: 2 = 2\n", "t.claim:2:10:",
                     "already exists");
    /* a continuation line: the column is on the second physical line */
    expect_malformed("identity a: 1 + \\\n    2* = 3\n", "t.claim:2:7:", "expected a number");
    expect_malformed("asymptotic a: N^-1 ~ N^-1\n", "t.claim:1:1:", "needs an 'as");
    expect_malformed("asymptotic a: N^-1 ~ sin(N)\n    as N -> inf\n", "t.claim:1:22:",
                     "is not of the form");
    expect_malformed("mc a: 1 = 1\n", "t.claim:1:1:", "needs 'for' ranges");
    expect_malformed("identity a: x = 1\n    for x in [0 1]\n", "t.claim:2:14:", "comma");
    expect_malformed("let x = 1\nlet x = 2\nidentity a: x = 1\n", "t.claim:2:5:",
                     "already defined");
    expect_malformed("pointset X nosuchsampler d=2 n=4\nidentity a: 1 = 1\n",
                     "t.claim:1:12:", "cannot make the point set");
    expect_malformed("# only prose\n", "t.claim:1:1:", "no steps");
    expect_malformed("precision 7\nidentity a: 1 = 1\n", "t.claim:1:10:", "precision");
}
END_TEST

/* Same input, same output (random points come from fixed streams). */
START_TEST(test_reproducible)
{
    static const char text[] =
        "identity a: sin(x)^2 + cos(x)^2 = 1\n    for x in [-10, 10]\n"
        "mc b: u = 1/2\n    for u in [0, 1]; samples 500; precision 64\n";
    int st;
    aniso_prove_table *t1 = run(text, &st), *t2 = run(text, &st);
    size_t i;
    for (i = 0; i < 2; i++) {
        ck_assert_str_eq(aniso_prove_table_row(t1, i)->measured,
                         aniso_prove_table_row(t2, i)->measured);
        ck_assert_str_eq(aniso_prove_table_row(t1, i)->note, aniso_prove_table_row(t2, i)->note);
    }
    aniso_prove_table_free(t1);
    aniso_prove_table_free(t2);
}
END_TEST

/* Point sets: the periodogram at 0 is N, coordinates lie in [0, 1), and a
 * jitter set has one point per cell (enumerated as an mc step). */
START_TEST(test_pointset)
{
    static const char text[] =
        "pointset X jitter d=2 n=16 realizations=2 seed=5\n"
        "identity dc: periodogram(X, r, 0, 0) = npoints(X)\n"
        "    for r in [0, 1] int; points 4; precision 64; tol 1e-15\n"
        "inequality in-cell: abs(coord(X, 1, k, 0)*4 - floor(coord(X, 1, k, 0)*4) - 1/2) <= 1/2\n"
        "    for k in [0, 15] int; points 16\n";
    static const int pass[] = { 1, 1 };
    expect_rows(text, pass, 2);
}
END_TEST

START_TEST(test_file_errors)
{
    aniso_prove_table *t = aniso_prove_table_alloc();
    ck_assert_int_eq(aniso_prove_file(t, "/nonexistent/dir/x.claim"), ANISO_EIO);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "/nonexistent/dir/x.claim"));
    ck_assert_uint_eq(aniso_prove_table_failures(t), 0);
    aniso_prove_table_free(t);
}
END_TEST

#include "testutil.h"

int
main(void)
{
    Suite *s = suite_create("prove");
    TCase *tc = tcase_create("core");

    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_true_steps);
    tcase_add_test(tc, test_verdicts);
    tcase_add_test(tc, test_false_steps);
    tcase_add_test(tc, test_exact_fit);
    tcase_add_test(tc, test_mc_power);
    tcase_add_test(tc, test_certified);
    tcase_add_test(tc, test_malformed);
    tcase_add_test(tc, test_reproducible);
    tcase_add_test(tc, test_pointset);
    tcase_add_test(tc, test_file_errors);
    suite_add_tcase(s, tc);
    return aniso_test_run(s);
}
