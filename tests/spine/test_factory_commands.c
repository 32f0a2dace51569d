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
    fake_board_rx(&board, line);
    fake_board_rx(&board, "\r\n");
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_factory_lock_code_and_storage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
