/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_transform.c: shears and rotations keep points on the torus and do
 * what they say. */
#include <config.h>

#include <check.h>
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "core/pointset.h"
#include "core/rng.h"
#include "core/transform.h"

#include "testutil.h"

/* Every call draws the same points (seed 5): tests compare two sets made
 * alike. */
#define uniform_set(n, d, R) testutil_uniform_set((n), (d), (R), 5)

START_TEST(test_frac_edge)
{
    ck_assert(aniso_transform_frac(-1e-300) < 1.0);
    ck_assert(aniso_transform_frac(-1e-300) >= 0.0);
    ck_assert(aniso_transform_frac(2.25) == 0.25);
    ck_assert(aniso_transform_frac(-0.25) == 0.75);
}
END_TEST

START_TEST(test_lens_shear)
{
    aniso_pointset *ps = uniform_set(1000, 4, 1), *orig = uniform_set(1000, 4, 1);
    size_t k;
    ck_assert_int_eq(aniso_transform_shear_lens(ps, 2.7), 0);
    ck_assert_int_eq(aniso_pointset_validate(ps), 0);
    for (k = 0; k < 1000; k++) {
        const double *a = aniso_pointset_data(orig, 0) + 4 * k;
        const double *b = aniso_pointset_data(ps, 0) + 4 * k;
        ck_assert(fabs(b[0] - aniso_transform_frac(a[0] + 2.7 * a[2])) < 1e-15);
        ck_assert(fabs(b[1] - aniso_transform_frac(a[1] + 2.7 * a[3])) < 1e-15);
        ck_assert(b[2] == a[2] && b[3] == a[3]);
    }
    aniso_pointset_free(ps);
    aniso_pointset_free(orig);
    ps = uniform_set(10, 2, 1);
    ck_assert_int_eq(aniso_transform_shear_lens(ps, 1.0), ANISO_EINVAL);
    aniso_pointset_free(ps);
}
END_TEST

START_TEST(test_shear_measure_preserving)
{
    /* Under a measure-preserving map a uniform set stays uniform: the count
     * in the cell [0,1/4)^2 of 40000 points is Binomial(40000, 1/16), sd
     * 48.4; allow 5 sd (failure probability < 1e-6). */
    aniso_pointset *ps = uniform_set(40000, 2, 1);
    double m[4] = { 1, 0.37, 0, 1 };
    size_t k, count = 0;
    ck_assert_int_eq(aniso_transform_shear_matrix(ps, m), 0);
    ck_assert_int_eq(aniso_pointset_validate(ps), 0);
    for (k = 0; k < 40000; k++) {
        const double *x = aniso_pointset_data(ps, 0) + 2 * k;
        count += x[0] < 0.25 && x[1] < 0.25;
    }
    ck_assert(fabs((double) count - 2500.0) < 5 * 48.4);
    aniso_pointset_free(ps);
}
END_TEST

START_TEST(test_shear_rejects_non_measure_preserving)
{
    aniso_pointset *ps = uniform_set(4, 2, 1);
    double scale[4] = { 2, 0, 0, 1 }, cat[4] = { 2, 1, 1, 1 }, skew[4] = { 1, 0.5, 0.5, 1 };
    ck_assert_int_eq(aniso_transform_shear_matrix(ps, scale), ANISO_EINVAL);
    ck_assert(strstr(aniso_error_message(), "measure-preserving") != NULL);
    ck_assert_int_eq(aniso_transform_shear_matrix(ps, skew), ANISO_EINVAL);
    /* Arnold's cat map: integer, det 1, allowed. */
    ck_assert_int_eq(aniso_transform_shear_matrix(ps, cat), 0);
    aniso_pointset_free(ps);
}
END_TEST

START_TEST(test_shift_reproducible_and_per_realisation)
{
    aniso_pointset *a = uniform_set(16, 3, 2), *b = uniform_set(16, 3, 2);
    double s0[3], s1[3];
    size_t j;
    aniso_transform_shift(a, 42);
    aniso_transform_shift(b, 42);
    ck_assert(memcmp(aniso_pointset_data(a, 0), aniso_pointset_data(b, 0),
                     96 * sizeof(double)) == 0);
    aniso_transform_shift_vector(42, 0, 3, s0);
    aniso_transform_shift_vector(42, 1, 3, s1);
    for (j = 0; j < 3; j++) {
        ck_assert(s0[j] >= 0 && s0[j] < 1);
        ck_assert(s0[j] != s1[j]);
    }
    ck_assert_int_eq(aniso_pointset_validate(a), 0);
    aniso_pointset_free(a);
    aniso_pointset_free(b);
}
END_TEST

int
main(void)
{
    Suite *s = suite_create("transform");
    TCase *tc = tcase_create("core");

    tcase_add_test(tc, test_frac_edge);
    tcase_add_test(tc, test_lens_shear);
    tcase_add_test(tc, test_shear_measure_preserving);
    tcase_add_test(tc, test_shear_rejects_non_measure_preserving);
    tcase_add_test(tc, test_shift_reproducible_and_per_realisation);
    suite_add_tcase(s, tc);
    return aniso_test_run(s);
}
