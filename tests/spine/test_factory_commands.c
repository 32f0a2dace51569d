/*
 * FACTORY commands through the main loop (ICD §8): locked by default and after every power
 * cycle, the code is never echoed, CODE stores only the code (not unsaved SETs), SET
 * refuses implausible parameters, SAVE survives a power cycle.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "fake_board.h"
#include "firmware/app.h"

static struct fake_board board;
static struct app app;

static void power_on(void)
{
    board.sample_count = 0;
    board.rx_count = 0;
    app_init(&app, &board.hal);
    fake_board_tx_clear(&board);
}

/* Send a command; return the reply text (everything sent). */
static const char *cmd(const char *line)
{
    fake_board_tx_clear(&board);
    fake_board_rx_line(&board, line);
    app_poll(&app);
    return board.tx;
}

static void expect(const char *line, const char *prefix)
{
    const char *r = cmd(line);
    if (strncmp(r, prefix, strlen(prefix)) != 0) {
        print_error("%s -> %s (want %s...)\n", line, r, prefix);
    }
    assert_true(strncmp(r, prefix, strlen(prefix)) == 0);
}

static void test_factory_lock_code_and_storage(void **state)
{
    (void)state;
    fake_board_init(&board);
    power_on();
    /* Locked: everything but UNLOCK is refused, and a wrong code is refused. */
    expect("$PMCL,FACTORY,SET,MAG_GAIN,1.1,1,1", "$PMCL,ERR,9,FACTORY_LOCKED");
    expect("$PMCL,FACTORY,SAVE", "$PMCL,ERR,9,FACTORY_LOCKED");
    expect("$PMCL,FACTORY,UNLOCK,WRONG", "$PMCL,ERR,9,WRONG_CODE");
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,FACTORY,UNLOCK*");
    /* Implausible parameters are refused and change nothing. */
    expect("$PMCL,FACTORY,SET,MAG_GAIN,3.0,1,1", "$PMCL,ERR,3,FACTORY_PARAMS_IMPLAUSIBLE");
    expect("$PMCL,FACTORY,SET,MAG_NONORTH,20,0,0", "$PMCL,ERR,3,FACTORY_PARAMS_IMPLAUSIBLE");
    expect("$PMCL,FACTORY,GET,MAG_GAIN", "$PMCL,ACK,FACTORY,GET,MAG_GAIN,1.000000,1.000000,1.000000*");
    /* A SET not yet saved, then a new code: the code is stored, the SET is not. */
    expect("$PMCL,FACTORY,SET,MAG_GAIN,1.1,1,1", "$PMCL,ACK,FACTORY,SET,MAG_GAIN,1.1,1,1*");
    const char *r = cmd("$PMCL,FACTORY,CODE,SECRET7");
    assert_true(strncmp(r, "$PMCL,ACK,FACTORY,CODE*", 23) == 0);
    assert_null(strstr(r, "SECRET7"));
    power_on();
    expect("$PMCL,FACTORY,GET,MAG_GAIN", "$PMCL,ERR,9,FACTORY_LOCKED"); /* locked again */
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ERR,9,WRONG_CODE");
    expect("$PMCL,FACTORY,UNLOCK,SECRET7", "$PMCL,ACK,FACTORY,UNLOCK*");
    expect("$PMCL,FACTORY,GET,MAG_GAIN", "$PMCL,ACK,FACTORY,GET,MAG_GAIN,1.000000,1.000000,1.000000*");
    /* SET + SAVE survive the power cycle; alignment angles round-trip. */
    expect("$PMCL,FACTORY,SET,ACC_OFFSET,0.01,-0.02,0.015", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,SET,MAG_ALIGN,0.5,-0.3,1.2", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,SAVE", "$PMCL,ACK,FACTORY,SAVE*");
    power_on();
    expect("$PMCL,FACTORY,UNLOCK,SECRET7", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,GET,ACC_OFFSET", "$PMCL,ACK,FACTORY,GET,ACC_OFFSET,0.010000,-0.020000,0.015000*");
    expect("$PMCL,FACTORY,GET,MAG_ALIGN", "$PMCL,ACK,FACTORY,GET,MAG_ALIGN,0.5000,-0.3000,1.2000*");
    /* RESET goes back to nominal (in RAM until SAVE); LOCK locks. */
    expect("$PMCL,FACTORY,RESET", "$PMCL,ACK,FACTORY,RESET*");
    expect("$PMCL,FACTORY,GET,ACC_OFFSET", "$PMCL,ACK,FACTORY,GET,ACC_OFFSET,0.000000,0.000000,0.000000*");
    expect("$PMCL,FACTORY,LOCK", "$PMCL,ACK,FACTORY,LOCK*");
    expect("$PMCL,FACTORY,GET,ACC_OFFSET", "$PMCL,ERR,9,FACTORY_LOCKED");
}

/* Issue 11 defect 1: a code FACTORY,CODE accepts must be one the boot check loads, or the
 * next power cycle reports FAC,CORRUPT, falls back to nominal parameters and the default
 * code, and the next FACTORY,SAVE overwrites the stored calibration. */
static void test_code_accepted_only_if_it_survives_boot(void **state)
{
    (void)state;
    fake_board_init(&board);
    power_on();
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,FACTORY,UNLOCK*");
    expect("$PMCL,FACTORY,SET,MAG_GAIN,1.1,0.9,1.05", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,SAVE", "$PMCL,ACK,FACTORY,SAVE*");
    /* Codes the boot check cannot load: refused, nothing stored. */
    static const char *const bad[] = {"$PMCL,FACTORY,CODE,A B", "$PMCL,FACTORY,CODE,A$B", "$PMCL,FACTORY,CODE, AB",
                                      "$PMCL,FACTORY,CODE,0123456789ABCDEF", "$PMCL,FACTORY,CODE,"};
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        uint32_t progs = board.flash.progs, erases = board.flash.erases;
        expect(bad[i], "$PMCL,ERR,3,CODE_1_TO_15_PRINTABLE_NO_SPACE");
        assert_int_equal(board.flash.progs, progs);
        assert_int_equal(board.flash.erases, erases);
    }
    /* The longest valid code, with every kind of printable character but the delimiters. */
    expect("$PMCL,FACTORY,CODE,a~!#%&()+-./9Z", "$PMCL,ACK,FACTORY,CODE*");
    power_on();
    assert_non_null(strstr(cmd("$PMCL,INFO"), ",FAC,STORED"));
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ERR,9,WRONG_CODE");
    expect("$PMCL,FACTORY,UNLOCK,a~!#%&()+-./9Z", "$PMCL,ACK,FACTORY,UNLOCK*");
    expect("$PMCL,FACTORY,GET,MAG_GAIN", "$PMCL,ACK,FACTORY,GET,MAG_GAIN,1.100000,0.900000,1.050000*");
}

/* The boot banner after a power cycle says what the factory store held. */
static void test_boot_reports_factory_ok_after_code_change(void **state)
{
    (void)state;
    fake_board_init(&board);
    power_on();
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,CODE,K9", "$PMCL,ACK,FACTORY,CODE*");
    app_init(&app, &board.hal);
    assert_non_null(strstr(board.tx, ",FAC,OK*"));
}

static void at_s(double t_s) { board.now_us = (uint64_t)(t_s * 1e6); }

/* Wrong UNLOCK codes: three are free, then each one doubles a wait during which no code,
 * not even the right one, is checked; the right code clears it; LOCK does not; a power
 * cycle does. */
static void test_unlock_backoff(void **state)
{
    (void)state;
    fake_board_init(&board);
    power_on();
    at_s(100.0);
    for (int i = 0; i < 3; i++) {
        expect("$PMCL,FACTORY,UNLOCK,GUESS", "$PMCL,ERR,9,WRONG_CODE");
    }
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,FACTORY,UNLOCK*"); /* still free: no wait */
    expect("$PMCL,FACTORY,LOCK", "$PMCL,ACK,");
    for (int i = 0; i < 4; i++) {
        expect("$PMCL,FACTORY,UNLOCK,GUESS", "$PMCL,ERR,9,WRONG_CODE");
    }
    /* 4th wrong code: 1 s. */
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ERR,9,UNLOCK_BACKOFF");
    at_s(100.999);
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ERR,9,UNLOCK_BACKOFF");
    at_s(101.0);
    expect("$PMCL,FACTORY,UNLOCK,GUESS", "$PMCL,ERR,9,WRONG_CODE"); /* 5th: 2 s */
    at_s(102.9);
    expect("$PMCL,FACTORY,UNLOCK,GUESS", "$PMCL,ERR,9,UNLOCK_BACKOFF"); /* not counted */
    at_s(103.0);
    expect("$PMCL,FACTORY,UNLOCK,GUESS", "$PMCL,ERR,9,WRONG_CODE"); /* 6th: 4 s */
    at_s(106.99);
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ERR,9,UNLOCK_BACKOFF");
    at_s(107.0);
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,FACTORY,UNLOCK*");
    /* The right code cleared the count: three free wrong codes again. */
    expect("$PMCL,FACTORY,LOCK", "$PMCL,ACK,");
    for (int i = 0; i < 3; i++) {
        expect("$PMCL,FACTORY,UNLOCK,GUESS", "$PMCL,ERR,9,WRONG_CODE");
    }
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,FACTORY,UNLOCK*");
    /* A long run of guesses reaches the cap and stays there (the wait never overflows). */
    expect("$PMCL,FACTORY,LOCK", "$PMCL,ACK,");
    double t = 200.0;
    for (int i = 0; i < 40; i++) {
        at_s(t);
        expect("$PMCL,FACTORY,UNLOCK,GUESS", "$PMCL,ERR,9,WRONG_CODE");
        t += 600.0;
    }
    at_s(t - 600.0 + 511.9);
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ERR,9,UNLOCK_BACKOFF");
    at_s(t - 600.0 + 512.0);
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,FACTORY,UNLOCK*");
    /* A power cycle clears the count (the state is RAM only). */
    expect("$PMCL,FACTORY,LOCK", "$PMCL,ACK,");
    for (int i = 0; i < 4; i++) {
        expect("$PMCL,FACTORY,UNLOCK,GUESS", "$PMCL,ERR,9,WRONG_CODE");
    }
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ERR,9,UNLOCK_BACKOFF");
    power_on();
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,FACTORY,UNLOCK*");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_factory_lock_code_and_storage),
        cmocka_unit_test(test_code_accepted_only_if_it_survives_boot),
        cmocka_unit_test(test_boot_reports_factory_ok_after_code_change),
        cmocka_unit_test(test_unlock_backoff),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
