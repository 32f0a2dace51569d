/* An OK calibration result is one SAVE can store: the session's last solve stage checks the
 * pending record with the boot check's own rule (onsite_record_valid), so a figure the
 * record refuses (non-finite, or beyond 180°) ends the session FAIL NUMERICAL instead of
 * an OK that SAVE then answers RESULT_OUT_OF_RANGE (a rolling deck's refused bias
 * correction once gave such a figure). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "firmware/cal_session.h"
#include "firmware/onsite_record.h"

static struct cal_session session;

/* A session that solved OK in mode with the given figure (deg: the largest expected, and
 * the 1-σ one that is reported when that is not finite). */
static void solved_with(enum onsite_mode mode, float figure_deg, float sigma_deg)
{
    cal_session_start(&session, mode, 0.0f, 0.0f, 0);
    struct cal_quality *q = &session.result.quality;
    cal_quality_reset(q);
    onsite_params_identity(&session.result.params);
    q->reason = CAL_OK;
    q->points_used = 12;
    q->field_ut = 48.0f;
    q->dip_deg = 60.0f;
    q->heading_error_deg = sigma_deg;
    q->heading_error_max_deg = figure_deg;
    cal_session_fill_pending_record(&session);
    cal_session_reference_finish(&session);
}

static void plausible_figure_stays_ok(void **state)
{
    (void)state;
    solved_with(ONSITE_SPACE_POINTS, 0.3f, 0.1f);
    assert_int_equal(session.result.quality.reason, CAL_OK);
    assert_true(onsite_record_valid(&session.pending));
    solved_with(ONSITE_PLANE_CIRCLE, 180.0f, 0.1f);   /* the record's limit itself */
    assert_int_equal(session.result.quality.reason, CAL_OK);
}

static void figure_the_record_refuses_is_not_ok(void **state)
{
    (void)state;
    const float bad[4][2] = {{181.0f, 0.1f}, {NAN, NAN}, {INFINITY, INFINITY}, {-1.0f, 0.1f}};
    for (int i = 0; i < 4; i++) {
        solved_with((i % 2) ? ONSITE_PLANE_CIRCLE : ONSITE_SPACE_POINTS, bad[i][0], bad[i][1]);
        assert_false(onsite_record_valid(&session.pending));
        assert_int_equal(session.result.quality.reason, CAL_FAIL_NUMERICAL);
    }
}

/* A failed result stays as it failed (the check only turns OK results). */
static void failed_result_keeps_its_reason(void **state)
{
    (void)state;
    solved_with(ONSITE_SPACE_POINTS, 500.0f, 0.1f);
    session.result.quality.reason = CAL_FAIL_POOR_COVERAGE;
    cal_session_reference_finish(&session);
    assert_int_equal(session.result.quality.reason, CAL_FAIL_POOR_COVERAGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(plausible_figure_stays_ok),
        cmocka_unit_test(figure_the_record_refuses_is_not_ok),
        cmocka_unit_test(failed_result_keeps_its_reason),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
