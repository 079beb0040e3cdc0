/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_verify.c: the verdict logic, Holm-Bonferroni, and verify on real
 * samplers: a right claim passes, a wrong claim fails, a starved sweep is
 * inconclusive. */
#include <config.h>

#include <check.h>
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "verify/integrand.h"
#include "samplers/sampler.h"
#include "verify/variance.h"
#include "verify/verdict.h"
#include "verify/verify.h"

START_TEST(test_decide_cases)
{
    char why[320];
    double ci[2] = { -1.55, -1.45 };
    double wide[2] = { -1.8, -1.2 };
    double shallow[2] = { -1.5, -1.3 };
    /* Tight claim, margin 0.1: the whole interval inside [-1.6, -1.4]: PASS
     * (two one-sided tests at the interval's level). */
    ck_assert_int_eq(aniso_verify_decide(-1.5, -1.5, ci, NAN, 0.1, 0.1, 0, 0, why, sizeof why),
                     ANISO_VERDICT_PASS);
    ck_assert(strstr(why, "TOST") != NULL);
    /* -1.62 +- 0.1 = [-1.72, -1.52] does not hold [-1.55, -1.45]: the old
     * "within half-width + tolerance" rule passed it; equivalence does not. */
    ck_assert_int_eq(aniso_verify_decide(-1.62, -1.5, ci, NAN, 0.1, 0.1, 0, 0, why, sizeof why),
                     ANISO_VERDICT_INCONCLUSIVE);
    ck_assert(strstr(why, "not within") != NULL);
    /* Jitter's disk -1.486 +- 0.059 (95 %) cannot PASS both N^-1.43 and
     * N^-3/2 as tight claims: TOST at 5 % per side uses the 90 % interval,
     * -1.486 +- 1.645 (0.059 / 1.960) = [-1.5355, -1.4365], inside
     * -1.5 +- 0.1 but not inside -1.43 +- 0.1 = [-1.53, -1.33]. */
    {
        double j[2] = { -1.545, -1.427 };
        ck_assert_int_eq(aniso_verify_decide(-1.5, -1.486, j, NAN, 0.1, 0.1, 0, 0, why,
                                             sizeof why), ANISO_VERDICT_PASS);
        ck_assert_int_eq(aniso_verify_decide(-1.43, -1.486, j, NAN, 0.1, 0.1, 0, 0, why,
                                             sizeof why), ANISO_VERDICT_INCONCLUSIVE);
    }
    /* Rejected: FAIL, whatever else holds. */
    ck_assert_int_eq(aniso_verify_decide(-2.0, -1.5, ci, NAN, 0.1, 0.1, 1, 0, why, sizeof why),
                     ANISO_VERDICT_FAIL);
    ck_assert(strstr(why, "Holm") != NULL);
    /* A wide interval does not hide a rejection (the old half-width gate did). */
    ck_assert_int_eq(aniso_verify_decide(-3.0, -1.5, wide, NAN, 0.1, 0.1, 1, 0, why, sizeof why),
                     ANISO_VERDICT_FAIL);
    /* Not rejected and not inside: INCONCLUSIVE. */
    ck_assert_int_eq(aniso_verify_decide(-2.0, -1.5, ci, NAN, 0.1, 0.1, 0, 0, why, sizeof why),
                     ANISO_VERDICT_INCONCLUSIVE);
    ck_assert_int_eq(aniso_verify_decide(-1.5, -1.5, wide, NAN, 0.1, 0.1, 0, 0, why, sizeof why),
                     ANISO_VERDICT_INCONCLUSIVE);
    /* max_halfwidth withholds a PASS. */
    ck_assert_int_eq(aniso_verify_decide(-1.5, -1.5, ci, NAN, 0.1, 0.04, 0, 0, why, sizeof why),
                     ANISO_VERDICT_INCONCLUSIVE);
    ck_assert(strstr(why, "half-width") != NULL);
    /* Transient, symmetric: the upper half heading away from the claim or
     * toward it withholds a PASS alike, and never hides a FAIL. */
    ck_assert_int_eq(aniso_verify_decide(-1.5, -1.5, ci, -1.3, 0.1, 0.1, 0, 0, why, sizeof why),
                     ANISO_VERDICT_INCONCLUSIVE);
    ck_assert(strstr(why, "asymptotic") != NULL);
    ck_assert_int_eq(aniso_verify_decide(-1.5, -1.5, ci, -1.7, 0.1, 0.1, 0, 0, why, sizeof why),
                     ANISO_VERDICT_INCONCLUSIVE);
    ck_assert_int_eq(aniso_verify_decide(-2.0, -1.5, ci, -1.9, 0.1, 0.1, 1, 0, why, sizeof why),
                     ANISO_VERDICT_FAIL);
    ck_assert(strstr(why, "asymptotic") != NULL);
    /* Upper bound O(N^-p): PASS when the upper end <= -p + m. */
    ck_assert_int_eq(aniso_verify_decide(-1.0, -1.5, ci, NAN, 0.1, 0.1, 0, 1, why, sizeof why),
                     ANISO_VERDICT_PASS);
    ck_assert_int_eq(aniso_verify_decide(-1.5, -1.5, ci, NAN, 0.1, 0.1, 0, 1, why, sizeof why),
                     ANISO_VERDICT_PASS);
    ck_assert_int_eq(aniso_verify_decide(-1.5, -1.4, shallow, NAN, 0.1, 0.1, 0, 1, why,
                                         sizeof why), ANISO_VERDICT_INCONCLUSIVE);
    ck_assert_int_eq(aniso_verify_decide(-2.0, -1.5, ci, NAN, 0.1, 0.1, 1, 1, why, sizeof why),
                     ANISO_VERDICT_FAIL);
    /* A steeper slope never contradicts a bound. */
    ck_assert(aniso_verify_p_value(-1.0, -1.5, ci, 0.1, 0.95, 1) > 1.0 - 1e-10);
    ck_assert(aniso_verify_p_value(-1.0, -1.5, ci, 0.1, 0.95, 1) >= 0.0);
    ck_assert(aniso_verify_p_value(-2.0, -1.5, ci, 0.1, 0.95, 1) < 1e-10);
    /* No prediction: INCONCLUSIVE with the reason. */
    ck_assert_int_eq(aniso_verify_decide(NAN, -1.5, ci, NAN, 0.1, 0.1, 0, 0, why, sizeof why),
                     ANISO_VERDICT_INCONCLUSIVE);
}
END_TEST

START_TEST(test_p_value)
{
    double ci[2] = { -1.6, -1.4 };   /* se = 0.1 / 1.959964 */
    double p;
    /* At the margin's edge the null is least favourable: slope -1.5 vs
     * claim -1.6 (|d| = m) gives Q(0) + Q(2 m / se) = 0.5 + Q(3.92). */
    p = aniso_verify_p_value(-1.6, -1.5, ci, 0.1, 0.95, 0);
    ck_assert(fabs(p - (0.5 + 4.43e-5)) < 1e-6);
    /* Excess 0.1 beyond the margin = 1.96 se: p = Q(1.96) + Q(5.88) =
     * 0.025 + 2e-9 (the old two-sided doubling gave 0.05). */
    p = aniso_verify_p_value(-1.7, -1.5, ci, 0.1, 0.95, 0);
    ck_assert(fabs(p - 0.025) < 1e-8);
    /* Bound: slope 0.1 + m above -p: one-sided Q(1.96) = 0.025. */
    p = aniso_verify_p_value(-1.7, -1.5, ci, 0.1, 0.95, 1);
    ck_assert(fabs(p - 0.025) < 1e-8);
}
END_TEST

START_TEST(test_snap)
{
    int sn;
    double ci[2];
    /* jitter -d 3, (1,1,1) line: c_k 0.218 [0.130, 0.346] holds 1/4 and
     * 1/3: the fitted value, not 1/4. */
    ci[0] = 0.130; ci[1] = 0.346;
    ck_assert(aniso_verify_snap_c(0.218, ci, &sn) == 0.218);
    ck_assert_int_eq(sn, 0);
    /* One candidate inside: snapped. */
    ci[0] = 0.44; ci[1] = 0.57;
    ck_assert(aniso_verify_snap_c(0.47, ci, &sn) == 0.5);
    ck_assert_int_eq(sn, 1);
    /* Near a candidate but the interval excludes it: fitted (the old rule
     * snapped anything within 0.1 of the estimate, widened by 0.02). */
    ci[0] = 0.27; ci[1] = 0.32;
    ck_assert(aniso_verify_snap_c(0.30, ci, &sn) == 0.30);
    ck_assert_int_eq(sn, 0);
    /* Halton-like c_k [-4.0, 5.2]: every candidate inside: no c at all. */
    ci[0] = -4.0; ci[1] = 5.2;
    ck_assert(isnan(aniso_verify_snap_c(0.6, ci, &sn)));
    ck_assert_int_eq(sn, 0);
    /* snap_b(0.66, [0.60, 0.95]): no integer inside: fitted 0.66, not the
     * log regime b = 1 the interval excludes. */
    ci[0] = 0.60; ci[1] = 0.95;
    ck_assert(aniso_verify_snap_b(0.66, ci, &sn) == 0.66);
    ck_assert_int_eq(sn, 0);
    /* b 0.113 [0.031, 0.195] excludes 0: not flat, fitted. */
    ci[0] = 0.031; ci[1] = 0.195;
    ck_assert(aniso_verify_snap_b(0.113, ci, &sn) == 0.113);
    ck_assert_int_eq(sn, 0);
    /* b [-0.2, 0.4] holds 0 only: flat (b = 0). */
    ci[0] = -0.2; ci[1] = 0.4;
    ck_assert(aniso_verify_snap_b(0.1, ci, &sn) == 0.0);
    ck_assert_int_eq(sn, 1);
    /* b [0.8, 1.15] holds 1 only: the log regime. */
    ci[0] = 0.8; ci[1] = 1.15;
    ck_assert(aniso_verify_snap_b(0.97, ci, &sn) == 1.0);
    ck_assert_int_eq(sn, 1);
    /* b [1.6, 2.3]: 2 */
    ci[0] = 1.6; ci[1] = 2.3;
    ck_assert(aniso_verify_snap_b(1.98, ci, &sn) == 2.0);
    /* b [0.7, 2.2] holds 1 and 2: fitted. */
    ci[0] = 0.7; ci[1] = 2.2;
    ck_assert(aniso_verify_snap_b(1.4, ci, &sn) == 1.4);
    ck_assert_int_eq(sn, 0);
    /* b < 0 with the interval below 0: unphysical, no value. */
    ci[0] = -0.9; ci[1] = -0.2;
    ck_assert(isnan(aniso_verify_snap_b(-0.5, ci, &sn)));
}
END_TEST

/* The layout stamp (doc/api.md, ABI): options filled by options_default
 * carry the caller's stamp, which equals the library's when both were
 * built from the same headers; options with any other stamp (a program
 * built against another layout, or options never filled by
 * options_default) are refused with ANISO_EINVAL and a message before
 * anything is run or written, and claim parsing leaves the struct alone. */
START_TEST(test_layout_stamp)
{
    aniso_verify_options o;
    aniso_variance_options vo;
    aniso_verify_user_claim c;
    aniso_verify_result *r = NULL;
    aniso_variance_result *vr = NULL;
    aniso_sampler *s = NULL;
    aniso_integrand *f = NULL;
    aniso_verify_options_default(&o);
    aniso_variance_options_default(&vo);
    ck_assert(o.layout == aniso_verify_layout());
    ck_assert(vo.layout == aniso_variance_layout());
    ck_assert(aniso_verify_layout() != aniso_variance_layout());
    ck_assert_int_eq(aniso_sampler_alloc("random", 2, &s), 0);
    o.layout ^= 1;
    ck_assert_int_eq(aniso_verify_sampler(s, &o, &r), ANISO_EINVAL);
    ck_assert_ptr_null(r);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "another layout of verify/verify.h"));
    ck_assert_int_eq(aniso_verify_samplers(&s, 1, &o, &r), ANISO_EINVAL);
    ck_assert_ptr_null(r);
    memset(&o, 0, sizeof o);  /* never filled by options_default */
    ck_assert_int_eq(aniso_verify_run(&s, 1, &o, &r), ANISO_EINVAL);
    ck_assert_ptr_null(r);
    vo.layout = 0;
    ck_assert_int_eq(aniso_integrand_alloc("disk", NULL, &f), 0);
    ck_assert_int_eq(aniso_variance_sweep(s, f, &vo, &vr), ANISO_EINVAL);
    ck_assert_ptr_null(vr);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "another layout of verify/variance.h"));
    memset(&c, 0x5a, sizeof c);
    ck_assert_int_eq(aniso_verify_claim_parse_checked("disk: N^-1", &c, aniso_verify_layout() + 1),
                     ANISO_EINVAL);
    ck_assert_int_eq(((unsigned char *) &c)[0], 0x5a);
    ck_assert_int_eq(aniso_verify_claim_parse("disk: N^-1", &c), 0);
    aniso_integrand_free(f);
    aniso_sampler_free(s);
}
END_TEST

START_TEST(test_claim_parse)
{
    aniso_verify_user_claim c;
    ck_assert_int_eq(aniso_verify_claim_parse("disk: O(N^-1.5)", &c), 0);
    ck_assert_str_eq(c.key, "disk");
    ck_assert_int_eq(c.upper_bound, 1);
    ck_assert_int_eq((int) c.rate.p_num, 3);
    ck_assert_int_eq((int) c.rate.p_den, 2);
    ck_assert_int_eq(aniso_verify_claim_parse(" gaussian :N^-2", &c), 0);
    ck_assert_str_eq(c.key, "gaussian");
    /* every trailing space trimmed (two used to leave one) */
    ck_assert_int_eq(aniso_verify_claim_parse("  step    : N^-2", &c), 0);
    ck_assert_str_eq(c.key, "step");
    ck_assert_int_eq(c.upper_bound, 0);
    ck_assert(c.rate.p == 2.0);
    ck_assert_int_eq(aniso_verify_claim_parse("ball: Theta(N^-4/3)", &c), 0);
    ck_assert_int_eq((int) c.rate.p_den, 3);
    ck_assert_int_eq(aniso_verify_claim_parse("gaussian: O(N^-3 log N)", &c), 0);
    ck_assert_int_eq(c.rate.q, 1);
    ck_assert_int_eq(aniso_verify_claim_parse("gaussian: N^-3 (log N)^2", &c), 0);
    ck_assert_int_eq(c.rate.q, 2);
    ck_assert_int_eq(aniso_verify_claim_parse("disk N^-1", &c), ANISO_EINVAL);
    ck_assert_int_eq(aniso_verify_claim_parse("disk: N^1", &c), ANISO_EINVAL);
    ck_assert_int_eq(aniso_verify_claim_parse("disk: O(N^-1", &c), ANISO_EINVAL);
    ck_assert_int_eq(aniso_verify_claim_parse("disk: N^-1 extra", &c), ANISO_EINVAL);
    ck_assert_int_eq(aniso_verify_claim_parse(": N^-1", &c), ANISO_EINVAL);
}
END_TEST

/* One claim in a result of its own, for aniso_verify_holm. */
static aniso_verify_result *
one_claim(double expected, double slope, double lo, double hi)
{
    aniso_verify_result *r = calloc(1, sizeof *r);
    aniso_verify_claim *c = calloc(1, sizeof *c);
    ck_assert(r && c);
    r->claims = c;
    r->nclaims = 1;
    snprintf(c->source, sizeof c->source, "spectrum");
    c->expected_slope = expected;
    c->slope = slope;
    c->slope_ci[0] = lo;
    c->slope_ci[1] = hi;
    c->slope_upper = NAN;
    c->tolerance = 0.1;
    c->model_slope = c->model_slope_common = NAN;
    c->slope_common = c->slope_common_ci[0] = c->slope_common_ci[1] = NAN;
    c->p_value = aniso_verify_p_value(expected, slope, c->slope_ci, 0.1, 0.95, 0);
    /* As verify leaves a claim the model checks could not test. */
    c->model_applies = -1;
    c->asymptotic_slope = c->asymptotic_local = NAN;
    c->lof_p = c->chi2_red = NAN;
    return r;
}

START_TEST(test_theory_demotion)
{
    /* Claim -1.0, measured -1.55 [-1.66, -1.43]: rejected (excess 0.45 =
     * 7.6 se).  Over the same N the model integrates to -1.52: inside the
     * measured interval, 0.52 from the symbolic rate: THEORY. */
    aniso_verify_result *r = one_claim(-1.0, -1.55, -1.66, -1.43);
    aniso_verify_claim *c = &r->claims[0];
    c->model_slope_common = -1.52;
    c->slope_common = -1.55;
    c->slope_common_ci[0] = -1.66;
    c->slope_common_ci[1] = -1.43;
    c->model_disagrees = 1;
    ck_assert_uint_eq(aniso_verify_holm(&r, 1, 0.05, 0.1), 1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_THEORY);
    ck_assert(strstr(c->reason, "THEORY") != NULL);
    ck_assert_str_eq(aniso_verify_verdict_name(c->verdict), "THEORY");
    /* The model at -1.02 disagrees with the measurement too: a FAIL stays
     * a FAIL (the old rule demoted it without looking). */
    c->model_slope_common = -1.02;
    ck_assert_uint_eq(aniso_verify_holm(&r, 1, 0.05, 0.1), 1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_FAIL);
    /* No model over the same N: FAIL. */
    c->model_slope_common = NAN;
    c->model_disagrees = 0;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_FAIL);
    aniso_verify_result_free(r);
}
END_TEST

/* issue 11 item 2: a spectrum claim whose fitted model is shown per N not
 * to describe the sampler gets NOMODEL, whatever its slope says, and the
 * slope's own decision stays in the reason. */
START_TEST(test_nomodel)
{
    /* -1.0 against -1.55 [-1.66, -1.43]: rejected (7.6 se beyond the
     * margin, p ~ 1e-14, far below alpha for one claim). */
    aniso_verify_result *r = one_claim(-1.0, -1.55, -1.66, -1.43);
    aniso_verify_claim *c = &r->claims[0];
    snprintf(c->rate_text, sizeof c->rate_text, "N^-1");
    c->model_applies = 0;
    snprintf(c->model_applies_note, sizeof c->model_applies_note, "model does not apply: "
             "variance / model from 0.2 (N = 16) to 9 (N = 4096) over 9 N");
    c->realizations = 256;
    c->n_lo = 16;
    c->n_hi = 4096;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_NOMODEL);
    ck_assert_str_eq(aniso_verify_verdict_name(c->verdict), "NOMODEL");
    /* The slope already rejects with R = 256 (a single test would need
     * about 13 realisations: (0.059 / (0.45 / 1.645))^2 256), so no "to
     * decide" of more of the same sweep: the model rule holds it. */
    ck_assert(isnan(c->need_realizations) && isnan(c->need_n[0]));
    ck_assert(strncmp(c->reason, "model does not apply: variance / model", 38) == 0);
    ck_assert(strstr(c->reason, "REJECTS") != NULL);
    ck_assert(strstr(c->reason, "FAIL rule") != NULL);   /* the rejection is visible */
    /* A measurement that would PASS the invented rate: still NOMODEL. */
    c->slope = -1.01;
    c->slope_ci[0] = -1.05;
    c->slope_ci[1] = -0.97;
    c->p_value = aniso_verify_p_value(-1.0, c->slope, c->slope_ci, 0.1, 0.95, 0);
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_NOMODEL);
    ck_assert(strstr(c->reason, "would PASS") != NULL);
    /* No symbolic rate at all (c undetermined): the finding is still shown. */
    c->expected_slope = NAN;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_NOMODEL);
    ck_assert(strstr(c->reason, "no symbolic rate") != NULL);
    c->expected_slope = -1.0;
    /* A published rate does not come from the model: its FAIL stays. */
    c->slope = -1.55;
    c->slope_ci[0] = -1.66;
    c->slope_ci[1] = -1.43;
    c->p_value = aniso_verify_p_value(-1.0, c->slope, c->slope_ci, 0.1, 0.95, 0);
    snprintf(c->source, sizeof c->source, "theory");
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_FAIL);
    /* Not tested (-1) is not "does not apply". */
    snprintf(c->source, sizeof c->source, "spectrum");
    c->model_applies = -1;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_FAIL);
    aniso_verify_result_free(r);
}
END_TEST

/* issue 11 item 3: stratified4d's published O(N^-3/2) on the light field,
 * measured -1.05 [-1.15, -0.95] (rejected: 0.35 beyond the margin is 6.9
 * se, p ~ 3e-12), holding far out in a model that agrees with the
 * measurement at the measured N: PREASYMPTOTIC; each missing test leaves
 * the FAIL. */
START_TEST(test_preasymptotic)
{
    aniso_verify_result *r = one_claim(-1.5, -1.05, -1.15, -0.95);
    aniso_verify_claim *c = &r->claims[0];
    snprintf(c->source, sizeof c->source, "theory");
    c->upper_bound = 1;
    c->n_hi = 4096;
    c->p_value = aniso_verify_p_value(-1.5, c->slope, c->slope_ci, 0.1, 0.95, 1);
    c->asymptotic_holds = c->asymptotic_pre = 1;
    c->asymptotic_slope = -1.49;
    c->asymptotic_local = -1.07;
    c->model_applies = 1;
    snprintf(c->model_applies_note, sizeof c->model_applies_note, "the monomial model applies");
    c->model_slope_common = -1.08;
    c->slope_common = -1.05;
    c->slope_common_ci[0] = -1.15;
    c->slope_common_ci[1] = -0.95;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_PREASYMPTOTIC);
    ck_assert_str_eq(aniso_verify_verdict_name(c->verdict), "PREASYMPTOTIC");
    ck_assert(strstr(c->reason, "holds asymptotically in the model") != NULL);
    ck_assert(strstr(c->reason, "the measured range is pre-asymptotic (local slope -1.070 at "
                     "N = 4096)") != NULL);
    ck_assert(strstr(c->reason, "FAIL rule") != NULL);
    /* Without the model integral over the common N the per-N test suffices. */
    c->model_slope_common = NAN;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_PREASYMPTOTIC);
    /* The model integral disagrees with the measurement at the measured N. */
    c->model_slope_common = -1.45;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_FAIL);
    c->model_slope_common = -1.08;
    /* The agreement was not tested. */
    c->model_applies = -1;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_FAIL);
    c->model_applies = 1;
    /* The claim does not hold far out. */
    c->asymptotic_holds = c->asymptotic_pre = 0;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_FAIL);
    /* Holding far out never turns a non-rejected claim into a PASS: the
     * measurement -1.45 [-1.60, -1.30] is neither rejected nor inside. */
    c->asymptotic_holds = c->asymptotic_pre = 1;
    c->slope = -1.45;
    c->slope_ci[0] = -1.60;
    c->slope_ci[1] = -1.30;
    c->p_value = aniso_verify_p_value(-1.5, c->slope, c->slope_ci, 0.1, 0.95, 1);
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_INCONCLUSIVE);
    aniso_verify_result_free(r);
}
END_TEST

/* issue 11 item 4: lack of fit withholds a PASS, keeps a FAIL, and stops
 * the slope-based demotions. */
START_TEST(test_lack_of_fit)
{
    /* -1.50 [-1.55, -1.45] within 0.1 of -1.5: a PASS without lack of fit. */
    aniso_verify_result *r = one_claim(-1.5, -1.50, -1.55, -1.45);
    aniso_verify_claim *c = &r->claims[0];
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_PASS);
    c->lack_of_fit = 1;
    c->lof_p = 1e-6;
    c->chi2_red = 52;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_INCONCLUSIVE);
    ck_assert(strncmp(c->reason, "lack of fit", 11) == 0);
    ck_assert(strstr(c->reason, "compare per N") != NULL);
    /* Rejected (-1.03 [-1.10, -0.96] against -1.5: 5.3 se beyond the
     * margin), with every pre-asymptotic condition met: still a FAIL. */
    c->slope = -1.03;
    c->slope_ci[0] = -1.10;
    c->slope_ci[1] = -0.96;
    c->p_value = aniso_verify_p_value(-1.5, c->slope, c->slope_ci, 0.1, 0.95, 0);
    c->asymptotic_holds = c->asymptotic_pre = 1;
    c->model_applies = 1;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_FAIL);
    ck_assert(strstr(c->reason, "lack of fit") != NULL);
    c->lack_of_fit = 0;
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c->verdict, ANISO_VERDICT_PREASYMPTOTIC);
    aniso_verify_result_free(r);
}
END_TEST

/* issue 11 "What it must show": no claim whose prediction and measurement
 * differ by more than twice the half-width and 0.25 reads PASS or
 * INCONCLUSIVE. */
START_TEST(test_hidden_discrepancies)
{
    aniso_verify_result *r = calloc(1, sizeof *r);
    aniso_verify_claim *c = calloc(5, sizeof *c);
    char text[400];
    size_t i;
    ck_assert(r && c);
    r->claims = c;
    r->nclaims = 5;
    snprintf(r->sampler, sizeof r->sampler, "mine");
    for (i = 0; i < 5; i++) {
        c[i].expected_slope = -1.0;
        c[i].verdict = ANISO_VERDICT_INCONCLUSIVE;
        c[i].slope = c[i].slope_ci[0] = c[i].slope_ci[1] = NAN;   /* no measurement yet */
        snprintf(c[i].rate_text, sizeof c[i].rate_text, "N^-1");
        snprintf(c[i].label, sizeof c[i].label, "claim %zu", i);
    }
    /* 0: gap 0.3, half 0.2: within twice the half-width. */
    c[0].slope = -1.3, c[0].slope_ci[0] = -1.5, c[0].slope_ci[1] = -1.1;
    /* 1: gap 0.2, half 0.05: beyond 2 half-widths but not 0.25. */
    c[1].slope = -1.2, c[1].slope_ci[0] = -1.25, c[1].slope_ci[1] = -1.15;
    /* 2: gap 0.5, half 0.1, FAIL: said. */
    c[2].slope = -1.5, c[2].slope_ci[0] = -1.6, c[2].slope_ci[1] = -1.4;
    c[2].verdict = ANISO_VERDICT_FAIL;
    /* 3: the same, NOMODEL: said. */
    c[3] = c[2];
    c[3].verdict = ANISO_VERDICT_NOMODEL;
    ck_assert_uint_eq(aniso_verify_hidden_discrepancies(r, text, sizeof text), 0);
    /* 4: gap 0.5, half 0.1, INCONCLUSIVE: hidden; PASS: hidden. */
    c[4].slope = -1.5, c[4].slope_ci[0] = -1.6, c[4].slope_ci[1] = -1.4;
    ck_assert_uint_eq(aniso_verify_hidden_discrepancies(r, text, sizeof text), 1);
    ck_assert(strstr(text, "claim 4") != NULL);
    c[4].verdict = ANISO_VERDICT_PASS;
    ck_assert_uint_eq(aniso_verify_hidden_discrepancies(r, NULL, 0), 1);
    /* As a bound O(N^-1), a steeper -1.5 satisfies it (cmj's N^-3 on the
     * Gaussian against O(N^-2)); a shallower -0.5 contradicts it. */
    c[4].upper_bound = 1;
    ck_assert_uint_eq(aniso_verify_hidden_discrepancies(r, NULL, 0), 0);
    c[4].slope = -0.5, c[4].slope_ci[0] = -0.6, c[4].slope_ci[1] = -0.4;
    ck_assert_uint_eq(aniso_verify_hidden_discrepancies(r, NULL, 0), 1);
    c[4].upper_bound = 0;
    /* The verdict engine itself never produces one: decided by Holm, claim
     * 4 (gap 0.5 = 4.9 se beyond the margin) is a FAIL. */
    for (i = 0; i < 5; i++) {
        c[i].model_applies = -1;
        c[i].model_slope_common = c[i].slope_common = NAN;
        c[i].slope_upper = NAN;
        c[i].tolerance = 0.1;
        snprintf(c[i].source, sizeof c[i].source, "spectrum");
        c[i].p_value = aniso_verify_p_value(-1.0, c[i].slope, c[i].slope_ci, 0.1, 0.95, 0);
    }
    aniso_verify_holm(&r, 1, 0.05, 0.1);
    ck_assert_int_eq(c[4].verdict, ANISO_VERDICT_FAIL);
    ck_assert_uint_eq(aniso_verify_hidden_discrepancies(r, NULL, 0), 0);
    aniso_verify_result_free(r);
}
END_TEST

START_TEST(test_holm)
{
    /* Textbook example: p = 0.01, 0.04, 0.03, 0.005 at alpha 0.05:
     * sorted 0.005 (<= 0.0125), 0.01 (<= 0.0167), 0.03 (> 0.025): stop. */
    double p[4] = { 0.01, 0.04, 0.03, 0.005 }, adj[4];
    int rej[4];
    ck_assert_int_eq(aniso_verify_holm_reject(p, 4, 0.05, rej, adj), 0);
    ck_assert_int_eq(rej[0], 1);
    ck_assert_int_eq(rej[3], 1);
    ck_assert_int_eq(rej[1], 0);
    ck_assert_int_eq(rej[2], 0);
    /* Adjusted: 4*0.005 = 0.02, 3*0.01 = 0.03, 2*0.03 = 0.06, max(0.04, 0.06). */
    ck_assert(fabs(adj[3] - 0.02) < 1e-15);
    ck_assert(fabs(adj[0] - 0.03) < 1e-15);
    ck_assert(fabs(adj[2] - 0.06) < 1e-15);
    ck_assert(fabs(adj[1] - 0.06) < 1e-15);
    /* A claim without a prediction has p = 1 and must not stop the chain. */
    {
        double ci[2] = { -1.6, -1.4 };
        double q[3];
        int r3[3];
        q[0] = aniso_verify_p_value(NAN, -1.5, ci, 0.1, 0.95, 0);
        q[1] = aniso_verify_p_value(-3.0, -1.5, ci, 0.1, 0.95, 0);
        q[2] = 1.0;
        ck_assert(q[0] == 1.0);
        ck_assert_int_eq(aniso_verify_holm_reject(q, 3, 0.05, r3, NULL), 0);
        ck_assert_int_eq(r3[1], 1);
        q[0] = NAN;
        ck_assert_int_eq(aniso_verify_holm_reject(q, 3, 0.05, r3, NULL), ANISO_EINVAL);
    }
}
END_TEST

/* The measured slope of random sampling on the disk, N = 16..1024. */
static aniso_variance_result *
random_disk_sweep(size_t R)
{
    aniso_sampler *s = NULL;
    aniso_integrand *f = NULL;
    aniso_variance_options vo;
    aniso_variance_result *vr = NULL;
    ck_assert_int_eq(aniso_sampler_alloc("random", 2, &s), 0);
    ck_assert_int_eq(aniso_integrand_alloc("disk", NULL, &f), 0);
    aniso_variance_options_default(&vo);
    vo.n_min = 16;
    vo.n_max = 1024;
    vo.realizations = R;
    vo.predict_max_n = 0;
    vo.seed = 3;
    ck_assert_int_eq(aniso_variance_sweep(s, f, &vo, &vr), 0);
    aniso_integrand_free(f);
    aniso_sampler_free(s);
    return vr;
}

START_TEST(test_wrong_claim_fails)
{
    /* Claim jitter's N^-3/2 for random points: the true rate is N^-1.
     * With R = 400 the log-variance of each of the 7 N values has s.e.
     * sqrt(2/399) = 0.071, so the slope's s.e. is about 0.02 and the
     * distance 0.5 - 0.1 tolerance is ~20 s.e.: Holm rejects it even among
     * many claims, and the verdict is FAIL. */
    aniso_variance_result *vr = random_disk_sweep(400);
    double ci[2] = { vr->fit.slope_lo, vr->fit.slope_hi };
    double p = aniso_verify_p_value(-1.5, vr->fit.slope, ci, 0.1, 0.95, 0);
    int rej;
    char why[240];
    ck_assert_int_eq(aniso_verify_holm_reject(&p, 1, 0.05, &rej, NULL), 0);
    ck_assert_int_eq(aniso_verify_decide(-1.5, vr->fit.slope, ci, NAN, 0.1, 0.1, rej, 0, why,
                                         sizeof why), ANISO_VERDICT_FAIL);
    /* And the right claim passes on the same data. */
    p = aniso_verify_p_value(-1.0, vr->fit.slope, ci, 0.1, 0.95, 0);
    ck_assert_int_eq(aniso_verify_holm_reject(&p, 1, 0.05, &rej, NULL), 0);
    ck_assert_int_eq(aniso_verify_decide(-1.0, vr->fit.slope, ci, NAN, 0.1, 0.1, rej, 0, why,
                                         sizeof why), ANISO_VERDICT_PASS);
    aniso_variance_result_free(vr);
}
END_TEST

START_TEST(test_starved_sweep_inconclusive)
{
    /* R = 8: each log-variance has s.e. sqrt(2/7) = 0.53, the slope's
     * half-width is ~0.3 > 0.1: the true claim N^-1 can neither PASS (the
     * interval is wider than the margin) nor be rejected (under its null the
     * p-value is super-uniform; at this fixed seed it is far above 0.05):
     * INCONCLUSIVE, not a false PASS or FAIL. */
    aniso_variance_result *vr = random_disk_sweep(8);
    double ci[2] = { vr->fit.slope_lo, vr->fit.slope_hi };
    double p = aniso_verify_p_value(-1.0, vr->fit.slope, ci, 0.1, 0.95, 0);
    int rej;
    char why[320];
    ck_assert(ci[1] - ci[0] > 0.2);
    ck_assert_int_eq(aniso_verify_holm_reject(&p, 1, 0.05, &rej, NULL), 0);
    ck_assert_int_eq(rej, 0);
    ck_assert_int_eq(aniso_verify_decide(-1.0, vr->fit.slope, ci, NAN, 0.1, 0.1, rej, 0, why,
                                         sizeof why), ANISO_VERDICT_INCONCLUSIVE);
    ck_assert(strstr(why, "not within") != NULL);
    aniso_variance_result_free(vr);
}
END_TEST

/* Small sweeps: a full verify of random points in a few seconds. */
static void
small_options(aniso_verify_options *o)
{
    aniso_verify_options_default(o);
    o->n_min = 16;
    o->n_max = 1024;
    o->realizations = 200;
    o->profile_n_min = 256;
    o->profile_n_max = 1024;
    o->profile_ratio = 2.0;
    o->profile_realizations = 8;
    o->predict_max_n = 0;
}

START_TEST(test_verify_user_claims)
{
    /* The user claims N^-2 for random points on the disk: the truth is
     * N^-1.  R = 200 at 7 N gives a slope s.e. near 0.03, the excess
     * 1 - 0.1 is ~30 s.e.: rejected among any number of claims here, FAIL.
     * The user's O(N^-1) for the Gaussian is a true bound: never FAIL
     * (its rejection probability is at most alpha; at this seed it
     * passes). */
    aniso_verify_options o;
    aniso_verify_user_claim uc[2];
    aniso_sampler *s = NULL;
    aniso_verify_result *r = NULL;
    size_t i, nuser = 0;
    small_options(&o);
    ck_assert_int_eq(aniso_verify_claim_parse("disk: N^-2", &uc[0]), 0);
    ck_assert_int_eq(aniso_verify_claim_parse("gaussian: O(N^-1)", &uc[1]), 0);
    o.user_claims = uc;
    o.nuser_claims = 2;
    ck_assert_int_eq(aniso_sampler_alloc("random", 2, &s), 0);
    ck_assert_msg(aniso_verify_sampler(s, &o, &r) == 0, "%s", aniso_error_message());
    for (i = 0; i < r->nclaims; i++) {
        const aniso_verify_claim *c = &r->claims[i];
        if (strcmp(c->source, "user"))
            continue;
        nuser++;
        if (!strcmp(c->integrand, "disk"))
            ck_assert_msg(c->verdict == ANISO_VERDICT_FAIL, "%s", c->reason);
        else
            ck_assert_msg(c->verdict != ANISO_VERDICT_FAIL, "%s", c->reason);
    }
    ck_assert_uint_eq(nuser, 2);
    aniso_verify_result_free(r);
    /* A claim about an integrand the dimension does not have is an error. */
    ck_assert_int_eq(aniso_verify_claim_parse("ball: N^-2", &uc[0]), 0);
    o.nuser_claims = 1;
    ck_assert_int_eq(aniso_verify_sampler(s, &o, &r), ANISO_EINVAL);
    aniso_sampler_free(s);
}
END_TEST

/* aniso_verify_samplers_each: sampler i verified with its own options
 * o[i], the same numbers as aniso_verify_sampler(s[i], o[i]) alone (the
 * samplers run side by side on the threads, their items serially inside
 * them).  Two seeds for one sampler give different sweeps: the options
 * are not mixed up. */
START_TEST(test_verify_samplers_each)
{
    aniso_verify_options o[2];
    const aniso_verify_options *op[2];
    aniso_sampler *s[2];
    aniso_verify_result *each[2] = { NULL, NULL }, *alone = NULL;
    size_t i, k;

    for (i = 0; i < 2; i++) {
        small_options(&o[i]);
        o[i].realizations = 64;
        o[i].seed = 11 + 6 * i;
        op[i] = &o[i];
        ck_assert_int_eq(aniso_sampler_alloc("random", 2, &s[i]), 0);
    }
    ck_assert_msg(aniso_verify_samplers_each(s, 2, op, each) == 0, "%s", aniso_error_message());
    for (i = 0; i < 2; i++) {
        ck_assert_msg(aniso_verify_sampler(s[i], &o[i], &alone) == 0, "%s",
                      aniso_error_message());
        ck_assert_uint_eq(each[i]->nclaims, alone->nclaims);
        for (k = 0; k < alone->nclaims; k++) {
            ck_assert(each[i]->claims[k].slope == alone->claims[k].slope);
            ck_assert_int_eq(each[i]->claims[k].verdict, alone->claims[k].verdict);
        }
        aniso_verify_result_free(alone);
    }
    ck_assert(each[0]->claims[0].slope != each[1]->claims[0].slope);
    for (i = 0; i < 2; i++) {
        aniso_verify_result_free(each[i]);
        aniso_sampler_free(s[i]);
    }
}
END_TEST

START_TEST(test_verify_jitter_and_nrooks)
{
    /* Small sweeps keep the suite fast; the claims are the paper's
     * textbook cases, so none may FAIL. */
    aniso_verify_options o;
    aniso_sampler *s = NULL;
    aniso_verify_result *r = NULL;
    size_t i;
    int saw_step = 0;

    aniso_verify_options_default(&o);
    o.n_max = 1024;
    o.realizations = 128;
    o.profile_n_min = 256;
    o.profile_n_max = 4096;
    o.profile_ratio = 2.0;
    o.profile_realizations = 16;
    o.predict_max_n = 0;
    o.rules.max_halfwidth = 0.2;
    ck_assert_int_eq(aniso_sampler_alloc("jitter", 2, &s), 0);
    ck_assert_msg(aniso_verify_sampler(s, &o, &r) == 0, "%s", aniso_error_message());
    ck_assert_uint_eq(r->nclaims, 6);
    for (i = 0; i < r->nclaims; i++)
        ck_assert_msg(r->claims[i].verdict != ANISO_VERDICT_FAIL, "%s %s: %s",
                      r->claims[i].label, r->claims[i].source, r->claims[i].reason);
    /* The spectrum predicts N^-3/2 for the disk and N^-2 for the Gaussian. */
    ck_assert_int_eq((int) r->claims[0].rate.p_num, 3);
    ck_assert_int_eq((int) r->claims[0].rate.p_den, 2);
    ck_assert(r->claims[2].rate.p == 2.0);
    aniso_verify_result_free(r);
    aniso_sampler_free(s);

    /* nrooks: flat off the axes (N^-1 for the disk), N strata on the axis
     * (N^-2 for the axis step). */
    ck_assert_int_eq(aniso_sampler_alloc("nrooks", 2, &s), 0);
    ck_assert_msg(aniso_verify_sampler(s, &o, &r) == 0, "%s", aniso_error_message());
    for (i = 0; i < r->nclaims; i++) {
        const aniso_verify_claim *c = &r->claims[i];
        ck_assert_msg(c->verdict != ANISO_VERDICT_FAIL, "%s %s: %s", c->label, c->source,
                      c->reason);
        if (!strcmp(c->integrand, "disk") && !strcmp(c->source, "spectrum"))
            ck_assert(c->rate.p == 1.0);
        if (!strcmp(c->integrand, "step") && !strcmp(c->source, "spectrum")) {
            /* With 16 realisations over N = 256..4096 the axis line's c_k
             * interval may hold two candidates (then the fitted value is
             * used, unsnapped): the rate is 2 or a fitted number within
             * the 0.1 margin of it. */
            ck_assert_msg(fabs(c->rate.p - 2.0) <= 0.1, "step rate %g: %s", c->rate.p, c->rule);
            saw_step = 1;
        }
    }
    ck_assert(saw_step);
    aniso_verify_result_free(r);
    aniso_sampler_free(s);
}
END_TEST

/* ---- verdict.c on evidence records (pure: the numbers are exact) -------- */

/* A claim `expected` measured at slope s with se and nu, the reported 95 %
 * interval s +- t_nu(0.975) se, over N = 16..4096. */
static void
evidence(aniso_verdict_evidence *e, double expected, double s, double se, double nu)
{
    double q = isfinite(nu) ? gsl_cdf_tdist_Pinv(0.975, nu) : gsl_cdf_ugaussian_Pinv(0.975);
    aniso_verdict_evidence_init(e);
    e->expected = expected;
    e->slope = s;
    e->se = se;
    e->nu = nu;
    e->ci[0] = s - q * se;
    e->ci[1] = s + q * se;
    e->n_lo = 16;
    e->n_hi = 4096;
}

START_TEST(test_verdict_p_value_t)
{
    aniso_verdict_evidence e;
    aniso_verdict_rules r;
    double p, se;
    aniso_verdict_rules_default(&r);
    /* |d| = 0.2, m = 0.1, se 0.05, nu 5: p = Q_t5(2) + Q_t5(6), the
     * Student t of the fit's own degrees of freedom (not the normal). */
    evidence(&e, -1.7, -1.5, 0.05, 5.0);
    p = aniso_verdict_p_value(&e, &r);
    ck_assert(fabs(p - (gsl_cdf_tdist_Q(2.0, 5.0) + gsl_cdf_tdist_Q(6.0, 5.0))) < 1e-14);
    /* The bound: one-sided Q_t5((d - m)/se) = Q_t5(2). */
    e.upper_bound = 1;
    ck_assert(fabs(aniso_verdict_p_value(&e, &r) - gsl_cdf_tdist_Q(2.0, 5.0)) < 1e-14);
    /* Without an se it is recovered from the interval with the same t:
     * exactly the se that made the interval. */
    se = aniso_verdict_se_from_ci(e.ci, 0.95, 5.0);
    ck_assert(fabs(se - 0.05) < 1e-14);
    e.se = NAN;
    ck_assert(fabs(aniso_verdict_p_value(&e, &r) - gsl_cdf_tdist_Q(2.0, 5.0)) < 1e-12);
    /* No rate: p = 1 (never a rejection). */
    e.expected = NAN;
    ck_assert(aniso_verdict_p_value(&e, &r) == 1.0);
}
END_TEST

START_TEST(test_verdict_tost_level)
{
    aniso_verdict_evidence e;
    aniso_verdict_rules r;
    char why[640];
    aniso_verdict_rules_default(&r);
    ck_assert(r.tost_level == 0.05);
    r.max_halfwidth = 0.2;
    /* nu 10: t_10(0.95) = 1.812; se 0.05 puts the 90 % interval at
     * -1.96 +- 0.0906 = [-2.0506, -1.8694]: above -1.9, no PASS; se 0.03:
     * +- 0.0544 = [-2.0144, -1.9056], inside -2 +- 0.1: PASS. */
    evidence(&e, -2.0, -1.96, 0.05, 10.0);
    ck_assert_int_eq(aniso_verdict_base(&e, &r, 0, why, sizeof why), ANISO_VERDICT_INCONCLUSIVE);
    evidence(&e, -2.0, -1.96, 0.03, 10.0);
    ck_assert_int_eq(aniso_verdict_base(&e, &r, 0, why, sizeof why), ANISO_VERDICT_PASS);
    ck_assert(strstr(why, "TOST at 5 % per side") != NULL);
    ck_assert(strstr(why, "90 % interval") != NULL);
    /* At 2.5 % per side (t_10(0.975) = 2.228, +- 0.0668: [-2.0268,
     * -1.8932]) the same evidence is not inside: the level is the rule's. */
    r.tost_level = 0.025;
    ck_assert_int_eq(aniso_verdict_base(&e, &r, 0, why, sizeof why), ANISO_VERDICT_INCONCLUSIVE);
}
END_TEST

START_TEST(test_verdict_transient_own_se)
{
    aniso_verdict_evidence e;
    aniso_verdict_rules r;
    char why[640];
    aniso_verdict_rules_default(&r);
    r.max_halfwidth = 0.2;
    /* Whole slope -2.0 (se 0.02, nu 10), upper half -2.15.  With the upper
     * half's se 0.05 (nu 3) the difference's sd is sqrt(0.05^2 - 0.02^2) =
     * 0.0458 and t_3(0.975) = 3.182: 0.15 < 0.1 + 0.146, no transient.
     * With se_upper 0.021 the sd is 0.0064: 0.15 > 0.1 + 0.0204. */
    evidence(&e, -2.0, -2.0, 0.02, 10.0);
    e.slope_upper = -2.15;
    e.se_upper = 0.05;
    e.nu_upper = 3.0;
    ck_assert_int_eq(aniso_verdict_transient(&e, &r), 0);
    ck_assert_int_eq(aniso_verdict_base(&e, &r, 0, why, sizeof why), ANISO_VERDICT_PASS);
    e.se_upper = 0.021;
    ck_assert_int_eq(aniso_verdict_transient(&e, &r), 1);
    ck_assert_int_eq(aniso_verdict_base(&e, &r, 0, why, sizeof why), ANISO_VERDICT_INCONCLUSIVE);
    ck_assert(strstr(why, "not yet asymptotic") != NULL);
    ck_assert(strstr(why, "to decide: a sweep past the transient, N = 256..16384") != NULL);
}
END_TEST

START_TEST(test_verdict_fail_says_where)
{
    aniso_verdict_evidence e;
    aniso_verdict_rules r;
    char why[640];
    aniso_verdict_rules_default(&r);
    /* An Owen-scrambled Sobol's Gaussian: N^-3 claimed, -2.55 over the
     * sweep 16..1024, the upper half -2.95 +- 0.08 (agreeing with -3). */
    evidence(&e, -3.0, -2.55, 0.05, 5.0);
    e.slope_top = -2.9;
    e.top_n[0] = 256;
    e.top_n[1] = 1024;
    e.n_hi = 1024;
    ck_assert_int_eq(aniso_verdict_base(&e, &r, 1, why, sizeof why), ANISO_VERDICT_FAIL);
    ck_assert(strstr(why, "sweep N = 16..1024, local slope at its top -2.900 (N = 256..1024)")
              != NULL);
    ck_assert(strstr(why, "pre-asymptotic") == NULL);
    e.slope_upper = -2.95;
    e.se_upper = 0.08;
    e.nu_upper = 2.0;
    e.upper_n[0] = 128;
    e.upper_n[1] = 1024;
    ck_assert_int_eq(aniso_verdict_base(&e, &r, 1, why, sizeof why), ANISO_VERDICT_FAIL);
    ck_assert(strstr(why, "upper half of the sweep (N = 128..1024) gives -2.950") != NULL);
    ck_assert(strstr(why, "pre-asymptotic, a higher top N would decide") != NULL);
    /* Still a FAIL, not PREASYMPTOTIC: no tested model backs it. */
    ck_assert_int_eq(aniso_verdict_decide(&e, &r, 1, 0.01, why, sizeof why), ANISO_VERDICT_FAIL);
}
END_TEST

START_TEST(test_verdict_demotions)
{
    aniso_verdict_evidence e;
    aniso_verdict_rules r;
    char why[2048];
    aniso_verdict_rules_default(&r);
    /* NOMODEL only for a spectrum claim. */
    evidence(&e, -2.0, -1.5, 0.05, 5.0);
    e.model_applies = 0;
    e.model_applies_note = "model does not apply: at N = 64 ...";
    ck_assert_int_eq(aniso_verdict_decide(&e, &r, 1, 0.01, why, sizeof why), ANISO_VERDICT_FAIL);
    e.spectrum = 1;
    ck_assert_int_eq(aniso_verdict_decide(&e, &r, 1, 0.01, why, sizeof why),
                     ANISO_VERDICT_NOMODEL);
    ck_assert(strstr(why, "REJECTS it") != NULL);
    /* Lack of fit withholds a PASS and keeps a FAIL. */
    evidence(&e, -2.0, -2.0, 0.02, 10.0);
    e.lack_of_fit = 1;
    ck_assert_int_eq(aniso_verdict_decide(&e, &r, 0, 1.0, why, sizeof why),
                     ANISO_VERDICT_INCONCLUSIVE);
    ck_assert(strstr(why, "lack of fit") != NULL);
    /* PREASYMPTOTIC: a FAIL whose rate holds far out in a model tested to
     * apply, without a model integral to compare slopes with. */
    evidence(&e, -3.0, -2.55, 0.05, 5.0);
    e.asymptotic_holds = e.asymptotic_pre = 1;
    e.model_applies = 1;
    e.asymptotic_slope = -3.0;
    e.asymptotic_local = -2.6;
    ck_assert_int_eq(aniso_verdict_decide(&e, &r, 1, 0.01, why, sizeof why),
                     ANISO_VERDICT_PREASYMPTOTIC);
    ck_assert(strstr(why, "N = 2^40") != NULL);
    /* THEORY: a spectrum FAIL whose model integral (-2.52) lies in the
     * common interval widened by m while the symbolic rate does not. */
    evidence(&e, -3.0, -2.55, 0.05, 5.0);
    e.spectrum = 1;
    e.model_disagrees = 1;
    e.model_slope_common = -2.52;
    e.slope_common = -2.55;
    e.slope_common_ci[0] = -2.68;
    e.slope_common_ci[1] = -2.42;
    ck_assert_int_eq(aniso_verdict_decide(&e, &r, 1, 0.01, why, sizeof why),
                     ANISO_VERDICT_THEORY);
    /* Hidden: gap 0.45 > 0.25 and > 2 half-widths, only while undecided. */
    ck_assert_int_eq(aniso_verdict_hidden(&e, ANISO_VERDICT_INCONCLUSIVE, &r, NULL), 1);
    ck_assert_int_eq(aniso_verdict_hidden(&e, ANISO_VERDICT_FAIL, &r, NULL), 0);
}
END_TEST

START_TEST(test_verdict_needed)
{
    aniso_verdict_evidence e;
    aniso_verdict_rules r;
    double R, n[2], need;
    char text[320];
    aniso_verdict_rules_default(&r);
    /* Slope -1.95 for -2 (nu unknown: normal), se 0.04, R 256: a PASS
     * needs z(0.95) se <= 0.05 and z(0.975) se <= 0.1, so se 0.05/1.645 =
     * 0.0304 and R = 256 (0.04 / 0.0304)^2, rounded up. */
    evidence(&e, -2.0, -1.95, 0.04, NAN);
    e.realizations = 256;
    aniso_verdict_needed(&e, &r, &R, n, text, sizeof text);
    need = 0.05 / gsl_cdf_ugaussian_Pinv(0.95);
    ck_assert(R == ceil(256.0 * (0.04 / need) * (0.04 / need)));
    ck_assert(n[0] == 16 && n[1] == 4096);
    ck_assert(strstr(text, "realisations over N = 16..4096") != NULL);
    /* Off by 0.3: a FAIL needs (0.3 - 0.1) / se >= z(0.95). */
    evidence(&e, -2.0, -1.7, 0.2, NAN);
    e.realizations = 64;
    aniso_verdict_needed(&e, &r, &R, n, text, sizeof text);
    need = 0.2 / gsl_cdf_ugaussian_Pinv(0.95);
    ck_assert(R == ceil(64.0 * (0.2 / need) * (0.2 / need)));
}
END_TEST

START_TEST(test_verdict_rules_text)
{
    aniso_verdict_rules r;
    char text[1024];
    aniso_verdict_rules_default(&r);
    ck_assert(aniso_verdict_rules_format(&r, text, sizeof text) < (int) sizeof text);
    ck_assert(strstr(text, "alpha 0.05\n") != NULL);
    ck_assert(strstr(text, "tost_level 0.05\n") != NULL);
    ck_assert(strstr(text, "family user\n") != NULL);
}
END_TEST

/* With family USER a single user claim is its own family: p = 0.03 is
 * rejected at alpha 0.05; with all seven claims in one family the first
 * Holm step needs p <= 0.05 / 7 = 0.0071, so it is not (adjusted 0.21). */
START_TEST(test_verdict_families)
{
    aniso_verify_result *r = calloc(1, sizeof *r);
    aniso_verdict_rules rules;
    size_t i;
    ck_assert_ptr_nonnull(r);
    r->nclaims = 7;
    r->claims = calloc(7, sizeof *r->claims);
    ck_assert_ptr_nonnull(r->claims);
    for (i = 0; i < 7; i++) {
        aniso_verify_claim *c = &r->claims[i];
        c->expected_slope = -2.0;
        c->slope = -1.95;
        c->slope_ci[0] = -2.0;
        c->slope_ci[1] = -1.9;
        c->tolerance = 0.1;
        c->model_applies = -1;
        c->model_slope_common = c->slope_common = c->slope_upper = NAN;
        c->p_value = 0.5;
        snprintf(c->source, sizeof c->source, "%s", i == 6 ? "user" : "spectrum");
    }
    r->claims[6].slope = -1.7;
    r->claims[6].slope_ci[0] = -1.8;
    r->claims[6].slope_ci[1] = -1.6;
    r->claims[6].p_value = 0.03;
    aniso_verdict_rules_default(&rules);
    aniso_verify_holm_rules(&r, 1, &rules);
    ck_assert_int_eq(r->claims[6].verdict, ANISO_VERDICT_FAIL);
    ck_assert(fabs(r->claims[6].p_holm - 0.03) < 1e-15);
    rules.family = ANISO_VERDICT_FAMILY_ALL;
    aniso_verify_holm_rules(&r, 1, &rules);
    ck_assert_int_ne(r->claims[6].verdict, ANISO_VERDICT_FAIL);
    ck_assert(fabs(r->claims[6].p_holm - 0.21) < 1e-15);
    aniso_verify_result_free(r);
}
END_TEST


#include "testutil.h"

int
main(void)
{
    Suite *s = suite_create("verify");
    TCase *tc = tcase_create("logic"), *tr = tcase_create("samplers");

    tcase_add_test(tc, test_decide_cases);
    tcase_add_test(tc, test_p_value);
    tcase_add_test(tc, test_holm);
    tcase_add_test(tc, test_wrong_claim_fails);
    tcase_add_test(tc, test_starved_sweep_inconclusive);
    tcase_add_test(tc, test_snap);
    tcase_add_test(tc, test_claim_parse);
    tcase_add_test(tc, test_layout_stamp);
    tcase_add_test(tc, test_theory_demotion);
    tcase_add_test(tc, test_nomodel);
    tcase_add_test(tc, test_preasymptotic);
    tcase_add_test(tc, test_lack_of_fit);
    tcase_add_test(tc, test_hidden_discrepancies);
    tcase_add_test(tc, test_verdict_p_value_t);
    tcase_add_test(tc, test_verdict_tost_level);
    tcase_add_test(tc, test_verdict_transient_own_se);
    tcase_add_test(tc, test_verdict_fail_says_where);
    tcase_add_test(tc, test_verdict_demotions);
    tcase_add_test(tc, test_verdict_needed);
    tcase_add_test(tc, test_verdict_rules_text);
    tcase_add_test(tc, test_verdict_families);
    tcase_set_timeout(tc, 120);
    tcase_set_timeout(tr, 600);
    tcase_add_test(tr, test_verify_user_claims);
    tcase_add_test(tr, test_verify_samplers_each);
    /* The full verify of two samplers is the long statistical test of this
     * suite (over a minute on two cores): the expensive tier only. */
    aniso_test_add_expensive(tr, test_verify_jitter_and_nrooks);
    suite_add_tcase(s, tc);
    suite_add_tcase(s, tr);
    return aniso_test_run(s);
}
