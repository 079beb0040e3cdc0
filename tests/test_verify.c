/* test_verify.c: the verdict logic, Holm-Bonferroni, and verify on real
 * samplers: a right claim passes, a wrong claim fails, a starved sweep is
 * inconclusive. */
#include <config.h>

#include <check.h>
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "verify/integrand.h"
#include "samplers/sampler.h"
#include "verify/variance.h"
#include "verify/verify.h"

START_TEST(test_decide_cases)
{
    char why[240];
    double ci[2] = { -1.55, -1.45 };
    double wide[2] = { -1.8, -1.2 };
    /* Inside the interval: PASS. */
    ck_assert_int_eq(aniso_verify_decide(-1.5, -1.5, ci, NAN, 0.1, 0.1, 0, 0, why, sizeof why),
                     ANISO_VERDICT_PASS);
    /* Within half-width + tolerance: PASS. */
    ck_assert_int_eq(aniso_verify_decide(-1.62, -1.5, ci, NAN, 0.1, 0.1, 0, 0, why, sizeof why),
                     ANISO_VERDICT_PASS);
    /* Far outside and rejected: FAIL. */
    ck_assert_int_eq(aniso_verify_decide(-2.0, -1.5, ci, NAN, 0.1, 0.1, 1, 0, why, sizeof why),
                     ANISO_VERDICT_FAIL);
    ck_assert(strstr(why, "Holm") != NULL);
    /* Outside but not significant after the correction: INCONCLUSIVE. */
    ck_assert_int_eq(aniso_verify_decide(-2.0, -1.5, ci, NAN, 0.1, 0.1, 0, 0, why, sizeof why),
                     ANISO_VERDICT_INCONCLUSIVE);
    /* Too wide: INCONCLUSIVE whatever the distance. */
    ck_assert_int_eq(aniso_verify_decide(-3.0, -1.5, wide, NAN, 0.1, 0.1, 1, 0, why, sizeof why),
                     ANISO_VERDICT_INCONCLUSIVE);
    ck_assert(strstr(why, "half-width") != NULL);
    /* Transient: the upper half of the sweep heads for the claim. */
    ck_assert_int_eq(aniso_verify_decide(-2.0, -1.5, ci, -1.9, 0.1, 0.1, 1, 0, why, sizeof why),
                     ANISO_VERDICT_INCONCLUSIVE);
    ck_assert(strstr(why, "asymptotic") != NULL);
    /* An upper bound: a steeper slope passes, a shallower one fails. */
    ck_assert_int_eq(aniso_verify_decide(-1.0, -1.5, ci, NAN, 0.1, 0.1, 1, 1, why, sizeof why),
                     ANISO_VERDICT_PASS);
    ck_assert_int_eq(aniso_verify_decide(-2.0, -1.5, ci, NAN, 0.1, 0.1, 1, 1, why, sizeof why),
                     ANISO_VERDICT_FAIL);
    ck_assert(aniso_verify_p_value(-1.0, -1.5, ci, 0.1, 0.95, 1) == 1.0);
}
END_TEST

START_TEST(test_p_value)
{
    double ci[2] = { -1.6, -1.4 };   /* se = 0.1 / 1.96 */
    /* Within tolerance: p = 1. */
    ck_assert(aniso_verify_p_value(-1.55, -1.5, ci, 0.1, 0.95, 0) == 1.0);
    /* Excess 0.1 beyond tolerance = 1.96 se: two-sided p = 0.05. */
    ck_assert(fabs(aniso_verify_p_value(-1.7, -1.5, ci, 0.1, 0.95, 0) - 0.05) < 1e-9);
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
     * half-width is ~0.3 > 0.1: INCONCLUSIVE, not a false PASS or FAIL. */
    aniso_variance_result *vr = random_disk_sweep(8);
    double ci[2] = { vr->fit.slope_lo, vr->fit.slope_hi };
    char why[240];
    ck_assert(ci[1] - ci[0] > 0.2);
    ck_assert_int_eq(aniso_verify_decide(-1.5, vr->fit.slope, ci, NAN, 0.1, 0.1, 1, 0, why,
                                         sizeof why), ANISO_VERDICT_INCONCLUSIVE);
    aniso_variance_result_free(vr);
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
    o.max_halfwidth = 0.2;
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
            ck_assert(c->rate.p == 2.0);
            saw_step = 1;
        }
    }
    ck_assert(saw_step);
    aniso_verify_result_free(r);
    aniso_sampler_free(s);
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
    tcase_set_timeout(tr, 600);
    /* The full verify of two samplers is the long statistical test of this
     * suite (over a minute on two cores): the expensive tier only. */
    aniso_test_add_expensive(tr, test_verify_jitter_and_nrooks);
    suite_add_tcase(s, tc);
    suite_add_tcase(s, tr);
    return aniso_test_run(s);
}
