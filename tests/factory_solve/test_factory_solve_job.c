/* Issue 15: the factory solve stepped by the firmware's job (factory_solve_job.c) gives
 * calib's factory_solve() result bit for bit, in many steps, on random boards at one and at
 * two temperatures (drift terms) and for the accelerometer alone. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "factory_case.h"
#include "firmware/factory_solve_job.h"

static struct factory_session session;
static struct factory_solve_work work;

static void one_case(unsigned long long seed, int hot, int sensors)
{
    struct fc_rng rng;
    fc_seed(&rng, seed);
    struct fc_truth t;
    fc_random_truth(&rng, &t);
    if (hot) {   /* offsets and a gain that drift, as in test_factory_solve's drift case */
        const double mag_drift[3] = {0.030, -0.025, 0.020}, acc_drift[3] = {0.0004, -0.0003, 0.0002};
        for (int i = 0; i < 3; i++) {
            t.mag.offset_per_c[i] = mag_drift[i];
            t.acc.offset_per_c[i] = acc_drift[i];
        }
        t.mag.gain_per_c[0] = 1e-4;
    }
    memset(&session, 0, sizeof session);
    session.n = fc_make_set(&t, &rng, 25.0, hot ? 8 : 0, 60.0, 1, session.pos);
    session.sensors = (enum factory_sensors)sensors;
    session.field_ut = 50.0f;
    session.state = FACTORY_SESSION_COLLECTING;
    struct factory_params cur;
    struct factory_extension ext;
    factory_params_nominal(&cur);
    factory_extension_nominal(&ext);

    struct factory_solve_options o;
    memset(&o, 0, sizeof o);
    o.solve_acc = (sensors & FACTORY_SENSORS_ACC) != 0;
    o.solve_mag = (sensors & FACTORY_SENSORS_MAG) != 0;
    o.field_ut = 50.0f;
    o.current = cur;
    o.current_ext = ext;
    struct factory_solve_result want;
    factory_solve(session.pos, session.n, &o, &work, &want);
    assert_int_equal(want.reason, FACTORY_OK);
    if (hot) {
        assert_true(want.mag.drift_offset && want.acc.drift_offset);   /* the drift stages ran */
    }

    factory_solve_job_start(&session, &cur, &ext);
    int steps = 1;
    while (factory_solve_job_step(&session) != FACTORY_EVENT_SOLVED) {
        assert_int_equal(session.state, FACTORY_SESSION_SOLVING);
        steps++;
        assert_true(steps < 200);
    }
    assert_int_equal(session.state, FACTORY_SESSION_SOLVED);
    assert_true(steps > 5);
    assert_int_equal(session.result.reason, FACTORY_OK);
    assert_memory_equal(&session.result.params, &want.params, sizeof want.params);
    assert_memory_equal(&session.result.ext, &want.ext, sizeof want.ext);
    assert_int_equal(session.result.mag.iterations, want.mag.iterations);
    assert_int_equal(session.result.acc.iterations, want.acc.iterations);
    assert_memory_equal(&session.result.dip_deg, &want.dip_deg, sizeof want.dip_deg);
    assert_int_equal(factory_solve_job_step(&session), FACTORY_EVENT_NONE);   /* no job: nothing */
}

static void test_job_equals_solve(void **state)
{
    (void)state;
    for (unsigned long long seed = 1; seed <= 8; seed++) {
        one_case(seed, 0, FACTORY_SENSORS_BOTH);
        one_case(seed + 100u, 1, FACTORY_SENSORS_BOTH);
    }
    one_case(7, 0, FACTORY_SENSORS_ACC);
    one_case(9, 0, FACTORY_SENSORS_ACC);   /* MAG alone needs a calibrated accelerometer (dip check) */
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_job_equals_solve)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
