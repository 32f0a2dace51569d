/* Issue 15: the stepped on-site solve and the shared session area.
 * - the job's steps give the result calib's all-at-once moments solve gives on the same
 *   session inputs (cal_space_solve_moments), bit for bit, in more than one step, each step leaving the main loop;
 * - while the job runs the command reader takes no line: CAL,END then GET,RATE in one burst
 *   answers GET,RATE after the RESULT, and samples keep being taken (and output) meanwhile;
 * - FACTORY,START is refused while an on-site session is open and CAL,START while a factory
 *   session is, and neither disturbs the other. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fake_board.h"
#include "firmware/app.h"
#include "firmware/cal_solve_job.h"

static struct fake_board board;
static struct app app;
static uint64_t t_us;

/* A distorted field seen from a tumbling board: hard iron (8, -5, 12) µT, slight soft iron. */
static void push_sample(void)
{
    double k = (double)(t_us / 20000u);
    double a = 0.05 * k, b = 0.031 * k;
    double ex = cos(a) * cos(b), ey = sin(a) * cos(b), ez = sin(b);
    double mx = 50.0 * (1.05 * ex + 0.02 * ey) + 8.0, my = 50.0 * (0.97 * ey + 0.02 * ex) - 5.0,
           mz = 50.0 * ez + 12.0;
    struct hal_sample s = fake_sample(t_us, mx, my, mz, 0.3 * sin(a), 0.2 * cos(b), 0.93);
    t_us += 20000u;
    fake_board_push_sample(&board, &s);
}

static void poll_samples(int n)
{
    for (int i = 0; i < n; i++) {
        push_sample();
        app_poll(&app);
    }
}

static void send(const char *line)
{
    fake_board_rx_line(&board, line);
}

static int setup(void **state)
{
    (void)state;
    fake_board_init(&board);
    app_init(&app, &board.hal);
    t_us = 1000000u;
    return 0;
}

static void test_steps_equal_one_go(void **state)
{
    (void)state;
    send("$PMCL,CAL,START,SPACE_ROTATION");
    poll_samples(1500);
    assert_int_equal(app.cal.state, CAL_SESSION_COLLECTING);
    /* The reference: calib's solve in one go on the same inputs (what CAL,END used to run). */
    struct cal_session copy = app.cal;
    struct cal_space_options opt;
    cal_space_options_default(&opt);
    opt.expected_field_ut = copy.expected_field_ut;
    opt.min_points = CAL_ROTATION_SAMPLES_MIN;
    struct cal_result want;
    memset(&want, 0, sizeof want);
    enum cal_reason why = cal_space_solve_moments(&copy.acc, &copy.rot_acc.h, &opt,
                                                  cal_direction_cells_pct(&copy.cells), &want);
    assert_int_equal(why, CAL_OK);

    fake_board_tx_clear(&board);
    send("$PMCL,CAL,END");
    send("$PMCL,GET,RATE");
    int passes = 0;
    uint32_t samples = app.counters.samples;
    while (strstr(board.tx, "$PMCL,CAL,RESULT") == NULL && passes < 200) {
        assert_null(strstr(board.tx, "ACK,GET,RATE"));   /* held while the job runs */
        poll_samples(1);
        passes++;
    }
    assert_true(passes > 5);                              /* it was stepped, not solved at once */
    assert_int_equal(app.counters.samples - samples, (uint32_t)passes);   /* samples kept flowing */
    assert_non_null(strstr(board.tx, "$HCHDG"));          /* and the output kept its epochs */
    assert_int_equal(app.cal.state, CAL_SESSION_SOLVED);
    assert_int_equal(app.cal.result.quality.reason, CAL_OK);
    assert_memory_equal(&app.cal.result.params, &want.params, sizeof want.params);
    assert_memory_equal(&app.cal.result.quality, &want.quality, sizeof want.quality);
    poll_samples(1);
    assert_non_null(strstr(board.tx, "ACK,GET,RATE"));   /* the held line, once done */
    assert_true(strstr(board.tx, "ACK,GET,RATE") > strstr(board.tx, "$PMCL,CAL,RESULT"));
}

static void test_sessions_exclusive(void **state)
{
    (void)state;
    send("$PMCL,FACTORY,UNLOCK,MCL601");
    send("$PMCL,CAL,START,SPACE_POINTS");
    poll_samples(2);
    fake_board_tx_clear(&board);
    send("$PMCL,FACTORY,START,BOTH");
    poll_samples(1);
    assert_non_null(strstr(board.tx, "$PMCL,ERR,"));
    assert_non_null(strstr(board.tx, "CAL_SESSION_OPEN"));
    send("$PMCL,FACTORY,ABORT");   /* no factory session: acknowledged, the on-site one untouched */
    poll_samples(1);
    assert_int_equal(app.cal.state, CAL_SESSION_COLLECTING);
    assert_int_equal(app.cal.mode, ONSITE_SPACE_POINTS);
    send("$PMCL,CAL,ABORT");
    send("$PMCL,FACTORY,START,BOTH");
    poll_samples(2);
    assert_int_equal(app.factory_cal.state, FACTORY_SESSION_COLLECTING);
    fake_board_tx_clear(&board);
    send("$PMCL,CAL,START,SPACE_POINTS");
    send("$PMCL,CAL,ABORT");
    poll_samples(1);
    assert_non_null(strstr(board.tx, "FACTORY_SESSION_OPEN"));
    assert_non_null(strstr(board.tx, "NO_SESSION"));
    assert_int_equal(app.factory_cal.state, FACTORY_SESSION_COLLECTING);
    send("$PMCL,FACTORY,ABORT");
    send("$PMCL,CAL,START,SPACE_POINTS");
    poll_samples(1);
    assert_int_equal(app.cal.state, CAL_SESSION_COLLECTING);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_steps_equal_one_go, setup),
        cmocka_unit_test_setup(test_sessions_exclusive, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
