/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_rng.c: per-(seed, stream) generators are reproducible and distinct. */
#include <config.h>

#include <check.h>
#include <math.h>

#include "core/rng.h"

START_TEST(test_same_seed_same_stream)
{
    gsl_rng *a = aniso_rng_alloc(7, 3), *b = aniso_rng_alloc(7, 3);
    int i;
    for (i = 0; i < 1000; i++)
        ck_assert_uint_eq(gsl_rng_get(a), gsl_rng_get(b));
    gsl_rng_free(a);
    gsl_rng_free(b);
}
END_TEST

START_TEST(test_streams_differ)
{
    /* Two distinct mt19937 streams agree on a 32-bit draw with probability
     * 2^-32 per draw; 100 draws all equal is impossible in practice. */
    uint64_t s, t;
    for (s = 0; s < 4; s++)
        for (t = 0; t < 4; t++) {
            gsl_rng *a = aniso_rng_alloc(s, t), *b = aniso_rng_alloc(t, s);
            int i, same = 0;
            for (i = 0; i < 100; i++)
                same += gsl_rng_get(a) == gsl_rng_get(b);
            if (s != t)
                ck_assert_int_lt(same, 3);
            gsl_rng_free(a);
            gsl_rng_free(b);
        }
}
END_TEST

START_TEST(test_reseed_matches_alloc)
{
    gsl_rng *a = aniso_rng_alloc(11, 5), *b = aniso_rng_alloc(0, 0);
    aniso_rng_reseed(b, 11, 5);
    ck_assert_uint_eq(gsl_rng_get(a), gsl_rng_get(b));
    gsl_rng_free(a);
    gsl_rng_free(b);
}
END_TEST

START_TEST(test_uniform_mean)
{
    /* Mean of 10^5 uniforms: sd = sqrt(1/12/1e5) = 9.1e-4; 5 sd = 4.6e-3
     * (failure probability 6e-7). */
    gsl_rng *r = aniso_rng_alloc(1, 0);
    double sum = 0;
    int i;
    for (i = 0; i < 100000; i++)
        sum += gsl_rng_uniform(r);
    ck_assert(fabs(sum / 100000 - 0.5) < 4.6e-3);
    gsl_rng_free(r);
}
END_TEST

START_TEST(test_mix_bijective_sample)
{
    /* The mix is a bijection; distinct inputs in a small range map to
     * distinct outputs. */
    uint64_t i, j, v[256];
    for (i = 0; i < 256; i++)
        v[i] = aniso_rng_mix64(i);
    for (i = 0; i < 256; i++)
        for (j = i + 1; j < 256; j++)
            ck_assert(v[i] != v[j]);
    ck_assert(aniso_rng_derive(1, 2, 3) != aniso_rng_derive(2, 1, 3));
}
END_TEST

#include "testutil.h"

int
main(void)
{
    Suite *s = suite_create("rng");
    TCase *tc = tcase_create("core");

    tcase_add_test(tc, test_same_seed_same_stream);
    tcase_add_test(tc, test_streams_differ);
    tcase_add_test(tc, test_reseed_matches_alloc);
    tcase_add_test(tc, test_uniform_mean);
    tcase_add_test(tc, test_mix_bijective_sample);
    suite_add_tcase(s, tc);
    return aniso_test_run(s);
}
