/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_error.c: error messages and status codes. */
#include <config.h>

#include <check.h>
#include <string.h>

#include "core/error.h"

START_TEST(test_message_and_status)
{
    int st = aniso_error(ANISO_EINVAL, "bad value %d at %s", 42, "here");
    ck_assert_int_eq(st, ANISO_EINVAL);
    ck_assert_str_eq(aniso_error_message(), "bad value 42 at here");
    st = aniso_error_prefix(st, "file.txt:%d", 3);
    ck_assert_int_eq(st, ANISO_EINVAL);
    ck_assert_str_eq(aniso_error_message(), "file.txt:3: bad value 42 at here");
    aniso_error_clear();
    ck_assert_str_eq(aniso_error_message(), "");
}
END_TEST

START_TEST(test_strerror_distinct)
{
    int a, b;
    for (a = 0; a <= ANISO_EFAILED; a++)
        for (b = a + 1; b <= ANISO_EFAILED; b++)
            ck_assert_str_ne(aniso_strerror(a), aniso_strerror(b));
    ck_assert_str_eq(aniso_strerror(12345), "unknown error");
}
END_TEST

START_TEST(test_long_message_truncated_safely)
{
    char big[4000];
    memset(big, 'x', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    aniso_error(ANISO_EIO, "%s", big);
    ck_assert_uint_lt(strlen(aniso_error_message()), 1024);
}
END_TEST

#include "testutil.h"

int
main(void)
{
    Suite *s = suite_create("error");
    TCase *tc = tcase_create("core");

    tcase_add_test(tc, test_message_and_status);
    tcase_add_test(tc, test_strerror_distinct);
    tcase_add_test(tc, test_long_message_truncated_safely);
    suite_add_tcase(s, tc);
    return aniso_test_run(s);
}
