/* FACTORY,START|POINT|END|ABORT, the RESULT sentences, and SAVE of a session's result. */
#include "firmware/commands_factory_session.h"

#include <math.h>
#include <string.h>

#include "firmware/app_api.h"
#include "firmware/factory_solve_job.h"
#include "firmware/param_store.h"
#include "firmware/reply.h"

#define RAD_TO_DEG 57.29577951308232f
/* Sentences after the RESULT line (docs/protocol.md). */
#define RESULT_DETAIL_SENTENCES 9u

static const struct {
    const char *name;
    enum factory_sensors sensors;
} sensor_names[] = {{"ACCEL", FACTORY_SENSORS_ACC}, {"MAG", FACTORY_SENSORS_MAG}, {"BOTH", FACTORY_SENSORS_BOTH}};

static const char *sensors_name(enum factory_sensors s)
{
    for (unsigned i = 0; i < sizeof sensor_names / sizeof sensor_names[0]; i++) {
        if (sensor_names[i].sensors == s) {
            return sensor_names[i].name;
        }
    }
    return "?";
}

int factory_session_is_command(const struct args *a)
{
    return arg_is(a, 0, "START") || arg_is(a, 0, "POINT") || arg_is(a, 0, "END") || arg_is(a, 0, "ABORT");
}

static void session_start(struct app *app, struct args *a)
{
    int left = argc_left(a);
    float field = 0.0f;
    int which = -1;
    for (unsigned i = 0; i < sizeof sensor_names / sizeof sensor_names[0]; i++) {
        if (left >= 2 && arg_is(a, 1, sensor_names[i].name)) {
            which = (int)i;
        }
    }
    if (which < 0 || left > 3 || (left == 3 && (!arg_float(a, 2, &field) || !(field >= 10.0f && field <= 100.0f)))) {
        reply_error(app, ERR_BAD_ARG, "START_ACCEL_MAG_BOTH[_FIELD_UT_10_100]");
        return;
    }
    if (app->factory_cal.state == FACTORY_SESSION_COLLECTING) {
        reply_error(app, ERR_STATE, "SESSION_ACTIVE: END or ABORT first");
        return;
    }
    if (app_cal_session_open(app)) {
        /* The two sessions share their RAM (app_state.h). */
        reply_error(app, ERR_STATE, "CAL_SESSION_OPEN: CAL,SAVE or CAL,ABORT first");
        return;
    }
    factory_session_start(&app->factory_cal, sensor_names[which].sensors, field);
    ack_echo(app, a);
}

static void session_point(struct app *app, struct args *a)
{
    int left = argc_left(a);
    float p = 0.0f, r = 0.0f, h = 0.0f;
    int has_ref = (left == 4);
    if ((left != 1 && left != 4) ||
        (has_ref && (!arg_float(a, 1, &p) || !arg_float(a, 2, &r) || !arg_float(a, 3, &h)))) {
        reply_error(app, ERR_BAD_ARG, "POINT[_PITCH_ROLL_HEADING]");
        return;
    }
    if (has_ref && !(p >= -90.0f && p <= 90.0f && r > -180.0f && r <= 180.0f && h >= 0.0f && h < 360.0f)) {
        reply_error(app, ERR_BAD_ARG, "PITCH_90_ROLL_180_HEADING_0_360");
        return;
    }
    struct factory_session *s = &app->factory_cal;
    if (s->state != FACTORY_SESSION_COLLECTING) {
        reply_error(app, ERR_STATE, "NO_FACTORY_SESSION");
        return;
    }
    if (s->capture.active) {
        reply_error(app, ERR_STATE, "CAPTURE_IN_PROGRESS");
        return;
    }
    if (factory_session_point(s, has_ref, p, r, h, app->hal->now_us(app->hal->ctx)) != 0) {
        reply_error(app, ERR_STATE, "POSITIONS_FULL: END now");
        return;
    }
    struct reply rep;
    reply_begin(&rep, "ACK");
    reply_field(&rep, "FACTORY");
    reply_field(&rep, "POINT");
    reply_field(&rep, "CAPTURING");
    reply_send(app, &rep);
}

static void send_result(struct app *app);

void factory_report_event(struct app *app, enum factory_event ev)
{
    const struct factory_session *s = &app->factory_cal;
    struct reply r;
    switch (ev) {
    case FACTORY_EVENT_NONE:
        return;
    case FACTORY_EVENT_POINT_DONE:
        /* $PMCL,FACTORY,POINT,<positions>,<faces so far>,<temp or empty> */
        reply_begin(&r, "FACTORY");
        reply_field(&r, "POINT");
        reply_field_uint(&r, (uint32_t)s->n);
        reply_field_uint(&r, (uint32_t)factory_faces_visited(s->pos, s->n, NULL));
        if (isfinite(s->pos[s->n - 1].temp_c)) {
            reply_field_fixed(&r, s->pos[s->n - 1].temp_c, 1);
        } else {
            reply_field(&r, "");
        }
        reply_send(app, &r);
        return;
    case FACTORY_EVENT_POINT_MOVED:
        reply_error(app, ERR_CAL_FAILED, "MOVED: hold still for 1 s and repeat POINT");
        return;
    case FACTORY_EVENT_POINT_INVALID:
        reply_error(app, ERR_CAL_FAILED, "POINT_INVALID: sensor data missing");
        return;
    case FACTORY_EVENT_SOLVED:
        send_result(app);
        return;
    }
}

static void field_pct(struct reply *r, float gain) { reply_field_fixed(r, (gain - 1.0f) * 100.0f, 3); }

static void three(struct reply *r, vec3f_t v, float scale, int decimals)
{
    reply_field_fixed(r, v.x * scale, decimals);
    reply_field_fixed(r, v.y * scale, decimals);
    reply_field_fixed(r, v.z * scale, decimals);
}

static void field_or_empty(struct reply *r, int have, float v, int decimals)
{
    if (have && isfinite(v)) {
        reply_field_fixed(r, v, decimals);
    } else {
        reply_field(r, "");
    }
}

static void send_sensor(struct app *app, const char *name, const struct factory_axis_params *p, float ofs_scale,
                        const char *ofs_tag, int ofs_decimals)
{
    struct reply r;
    reply_begin(&r, "FACTORY");
    reply_field(&r, name);
    reply_field(&r, "GAIN_PCT");
    field_pct(&r, p->gain.x);
    field_pct(&r, p->gain.y);
    field_pct(&r, p->gain.z);
    reply_field(&r, ofs_tag);
    three(&r, p->offset, ofs_scale, ofs_decimals);
    reply_send(app, &r);
}

static void send_drift(struct app *app, const char *name, const struct factory_axis_drift *d, float ofs_scale,
                       int ofs_decimals)
{
    struct reply r;
    reply_begin(&r, "FACTORY");
    reply_field(&r, name);
    three(&r, d->offset_per_c, ofs_scale, ofs_decimals);
    three(&r, d->gain_per_c, 1e6f, 2);
    reply_send(app, &r);
}

static void send_result(struct app *app)
{
    const struct factory_session *s = &app->factory_cal;
    const struct factory_solve_result *res = &s->result;
    const int ok = res->reason == FACTORY_OK;
    const int acc = (s->sensors & FACTORY_SENSORS_ACC) != 0, mag = (s->sensors & FACTORY_SENSORS_MAG) != 0;
    struct reply r;
    /* 1: $PMCL,FACTORY,RESULT,OK,<sensors>,<positions>,<faces>,<sentences following>
     *    $PMCL,FACTORY,RESULT,FAIL,<reason>,<positions>,<faces>,<sentences following> */
    reply_begin(&r, "FACTORY");
    reply_field(&r, "RESULT");
    reply_field(&r, ok ? "OK" : "FAIL");
    reply_field(&r, ok ? sensors_name(s->sensors) : factory_reason_name(res->reason));
    reply_field_uint(&r, (uint32_t)res->positions);
    reply_field_uint(&r, (uint32_t)res->faces);
    reply_field_uint(&r, ok ? RESULT_DETAIL_SENTENCES : 1u);
    reply_send(app, &r);

    /* 2: RMS,<acc mg>,<mag µT>,FIELD,<µT>,<ABS|REL>,DIP,<deg>,<dip rms deg> (what was reached) */
    reply_begin(&r, "FACTORY");
    reply_field(&r, "RMS");
    field_or_empty(&r, acc && res->acc.iterations > 0, res->acc.rms * 1000.0f, 3);
    field_or_empty(&r, mag && res->mag.iterations > 0, res->mag.rms, 4);
    reply_field(&r, "FIELD");
    field_or_empty(&r, mag && res->field_ut > 0.0f, res->field_ut, 3);
    reply_field(&r, res->field_known ? "ABS" : "REL");
    reply_field(&r, "DIP");
    field_or_empty(&r, 1, res->dip_deg, 3);
    field_or_empty(&r, 1, res->dip_rms_deg, 3);
    reply_send(app, &r);
    if (!ok) {
        return;
    }
    const struct factory_params *p = &res->params;
    const struct factory_extension *e = &res->ext;
    send_sensor(app, "ACC", &p->acc, 1000.0f, "OFS_MG", 2);
    send_sensor(app, "MAG", &p->mag, 1.0f, "OFS_UT", 3);

    reply_begin(&r, "FACTORY");
    reply_field(&r, "NONORTH_DEG");
    reply_field(&r, "ACC");
    three(&r, p->acc.nonorth_rad, RAD_TO_DEG, 3);
    reply_field(&r, "MAG");
    three(&r, p->mag.nonorth_rad, RAD_TO_DEG, 3);
    reply_send(app, &r);

    /* ALIGN_DEG,MAG,<α β γ>,<axes observed>,ACC,<α β γ>|UNOBSERVED */
    reply_begin(&r, "FACTORY");
    reply_field(&r, "ALIGN_DEG");
    reply_field(&r, "MAG");
    vec3f_t ma = factory_rotation_zyx_angles(&p->mag_to_acc);
    three(&r, ma, RAD_TO_DEG, 3);
    reply_field_uint(&r, (uint32_t)res->mag_align_axes);
    reply_field(&r, "ACC");
    if (res->acc_align_observed) {
        three(&r, e->acc_align_rad, RAD_TO_DEG, 3);
    } else {
        reply_field(&r, "UNOBSERVED");
    }
    reply_send(app, &r);

    /* REF,<tilt rms>,HDG,<offset>,<rms>,<n>  or  REF,NONE,ACC_ALIGN_AND_HDG_OFS_UNOBSERVED */
    reply_begin(&r, "FACTORY");
    reply_field(&r, "REF");
    if (res->acc_align_observed) {
        field_or_empty(&r, 1, res->ref_tilt_rms_deg, 3);
        reply_field(&r, "HDG");
        field_or_empty(&r, res->heading_ref_count > 0, res->heading_offset_deg, 3);
        field_or_empty(&r, res->heading_ref_count > 0, res->heading_ref_rms_deg, 3);
        reply_field_uint(&r, (uint32_t)res->heading_ref_count);
    } else {
        reply_field(&r, "NONE");
        reply_field(&r, "ACC_ALIGN_AND_HDG_OFS_UNOBSERVED");
    }
    reply_send(app, &r);

    /* TEMP,<ref °C>,<span °C>,<NONE|OFFSET|OFFSET_GAIN> */
    reply_begin(&r, "FACTORY");
    reply_field(&r, "TEMP");
    reply_field_fixed(&r, e->ref_temp_c, 1);
    field_or_empty(&r, res->temp_max_c >= res->temp_min_c, res->temp_max_c - res->temp_min_c, 1);
    int drift_off = (acc && res->acc.drift_offset) || (mag && res->mag.drift_offset);
    int drift_gain = (acc && res->acc.drift_gain) || (mag && res->mag.drift_gain);
    reply_field(&r, drift_gain ? "OFFSET_GAIN" : (drift_off ? "OFFSET" : "NONE"));
    reply_send(app, &r);
    /* TEMP_ACC,<mg/°C x y z>,<ppm/°C x y z>; TEMP_MAG,<µT/°C x y z>,<ppm/°C x y z> */
    send_drift(app, "TEMP_ACC", &e->acc, 1000.0f, 4);
    send_drift(app, "TEMP_MAG", &e->mag, 1.0f, 4);
}

static void session_end(struct app *app)
{
    struct factory_session *s = &app->factory_cal;
    if (s->state != FACTORY_SESSION_COLLECTING) {
        reply_error(app, ERR_STATE, "NO_FACTORY_SESSION");
        return;
    }
    /* The solve runs as a job of bounded steps from the main loop (factory_solve_job.h);
     * the RESULT goes out when it finishes (FACTORY_EVENT_SOLVED). */
    factory_solve_job_start(s, &app->factory.params, &app->factory.ext);
}

void factory_session_command(struct app *app, struct args *a)
{
    if (arg_is(a, 0, "START")) {
        session_start(app, a);
    } else if (arg_is(a, 0, "POINT")) {
        session_point(app, a);
    } else if (arg_is(a, 0, "END") && argc_left(a) == 1) {
        session_end(app);
    } else if (arg_is(a, 0, "ABORT") && argc_left(a) == 1) {
        if (app_factory_session_open(app)) {
            factory_session_abort(&app->factory_cal);   /* an on-site session is not touched */
        }
        ack_echo(app, a);
    } else {
        reply_error(app, ERR_BAD_ARG, "UNKNOWN_FACTORY_COMMAND");
    }
}

int factory_session_save(struct app *app, struct args *a)
{
    struct factory_session *s = &app->factory_cal;
    if (!app_factory_session_open(app)) {
        return 0;
    }
    if (s->state == FACTORY_SESSION_COLLECTING) {
        reply_error(app, ERR_STATE, "SESSION_ACTIVE: END or ABORT first");
        return 1;
    }
    if (s->result.reason != FACTORY_OK) {
        reply_error(app, ERR_CAL_FAILED, "NO_OK_RESULT_TO_SAVE");
        return 1;
    }
    /* Store first; only a stored result becomes the one in use. */
    struct factory_record rec = app->factory;
    rec.params = s->result.params;
    rec.ext = s->result.ext;
    if (param_store_save(app->hal, PARAM_AREA_FACTORY, FACTORY_RECORD_KIND, FACTORY_RECORD_VERSION, &rec,
                         sizeof rec) != HAL_OK) {
        reply_error(app, ERR_STORE, "FACTORY_WRITE_FAILED");
        return 1;
    }
    app_set_factory_params(app, &rec.params);
    app_set_factory_extension(app, &rec.ext);
    app->factory_status = PARAM_LOADED;
    s->state = FACTORY_SESSION_IDLE;
    ack_echo(app, a);
    return 1;
}
