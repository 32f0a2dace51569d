/*
 * test_qemu_args.c — the QEMU image's command line: percent-decoding of what
 * host-sim/qemu-replay encodes, word splitting, and compass-sim's flag rules.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "qemu_args.h"

static void test_split_decodes_percent_escapes(void **state)
{
    (void)state;
    /* What qemu-replay makes of: --log "my log,1%.csv" --stamp */
    char line[] = "compass-qemu --log my%20log%2C1%25.csv  --stamp";
    char *argv[8];
    int argc = qemu_args_split(line, argv, 8);
    assert_int_equal(argc, 4);
    assert_string_equal(argv[0], "compass-qemu");
    assert_string_equal(argv[1], "--log");
    assert_string_equal(argv[2], "my log,1%.csv");
    assert_string_equal(argv[3], "--stamp");
}

static void test_split_decodes_utf8_bytes(void **state)
{
    (void)state;
    char line[] = "p %C3%A9t%c3%a9.csv"; /* "été.csv", either hex case */
    char *argv[4];
    assert_int_equal(qemu_args_split(line, argv, 4), 2);
    assert_string_equal(argv[1], "\xc3\xa9t\xc3\xa9.csv");
}

static void test_split_rejects_bad_escapes_and_overflow(void **state)
{
    (void)state;
    char *argv[3];
    char a[] = "p %4";
    assert_int_equal(qemu_args_split(a, argv, 3), -1);
    char b[] = "p %zz";
    assert_int_equal(qemu_args_split(b, argv, 3), -1);
    char c[] = "p x%00y"; /* would cut the word short */
    assert_int_equal(qemu_args_split(c, argv, 3), -1);
    char d[] = "a b c d";
    assert_int_equal(qemu_args_split(d, argv, 3), -1);
    char e[] = "   ";
    assert_int_equal(qemu_args_split(e, argv, 3), 0);
}

static void test_parse_all_flags(void **state)
{
    (void)state;
    char *argv[] = {"p", "--log", "l.csv", "--script", "s.txt", "--state", "st.bin",
                    "--stamp", "--can-in", "ci.log", "--can-out", "co.log"};
    struct qemu_args a;
    const char *bad = "unset";
    assert_int_equal(qemu_args_parse(12, argv, &a, &bad), 0);
    assert_null(bad);
    assert_string_equal(a.log_path, "l.csv");
    assert_string_equal(a.script_path, "s.txt");
    assert_string_equal(a.state_path, "st.bin");
    assert_string_equal(a.can_in_path, "ci.log");
    assert_string_equal(a.can_out_path, "co.log");
    assert_int_equal(a.stamp, 1);
    assert_int_equal(a.help, 0);
}

static void test_parse_like_compass_sim(void **state)
{
    (void)state;
    struct qemu_args a;
    const char *bad = NULL;
    char *repeated[] = {"p", "--log", "a.csv", "--log", "b.csv"};
    assert_int_equal(qemu_args_parse(5, repeated, &a, &bad), 0);
    assert_string_equal(a.log_path, "b.csv"); /* the later one wins */
    assert_null(a.script_path);
    assert_int_equal(a.stamp, 0);

    char *missing_value[] = {"p", "--log", "a.csv", "--script"};
    assert_int_equal(qemu_args_parse(4, missing_value, &a, &bad), -1);
    assert_string_equal(bad, "--script");

    char *unknown[] = {"p", "--log", "a.csv", "--fast"};
    assert_int_equal(qemu_args_parse(4, unknown, &a, &bad), -1);
    assert_string_equal(bad, "--fast");

    char *no_log[] = {"p", "--stamp"};
    assert_int_equal(qemu_args_parse(2, no_log, &a, &bad), -1);
    assert_null(bad);

    char *help[] = {"p", "--help", "--bogus"};
    assert_int_equal(qemu_args_parse(3, help, &a, &bad), 0);
    assert_int_equal(a.help, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_split_decodes_percent_escapes),
        cmocka_unit_test(test_split_decodes_utf8_bytes),
        cmocka_unit_test(test_split_rejects_bad_escapes_and_overflow),
        cmocka_unit_test(test_parse_all_flags),
        cmocka_unit_test(test_parse_like_compass_sim),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
