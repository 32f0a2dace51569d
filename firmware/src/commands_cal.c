/* CAL commands (ICD §5): on-site calibration sessions and their replies.
 *
 *   $PMCL,CAL,START,<mode>          → $PMCL,ACK,CAL,START,<mode>
 *   $PMCL,CAL,POINT[,<ref_deg>]     → $PMCL,ACK,CAL,POINT,CAPTURING, then after 1 s
 *                                     $PMCL,CAL,POINT,<n>,<coverage %> or ERR,10,MOVED
 *   $PMCL,CAL,END                   → $PMCL,CAL,RESULT,OK,<points>,<rms µT>,<rms %>,<coverage %>,
 *                                     <heading err deg>,<field µT>,<ROT|NOROT>,
 *                                     <ALL_ATTITUDES|HARD_IRON_ONLY|LEVEL_ONLY>
 *                                     [,<assumed deg>: LEVEL_ONLY only]
 *                                     (PLANE_CIRCLE OK: then $PMCL,CAL,TERMS,<FIT|WMM|ROLL|ZERO>,
 *                                     <couplings 0-5>,<ROT|NOROT>,<tilt RMS deg>,<tilt max deg>)
 *                                     or $PMCL,CAL,RESULT,FAIL,<reason>,<points>,<rms µT>,
 *                                     <coverage %>,<heading err deg>, then $PMCL,CAL,HINT,<advice>
 *                                     SPACE_POINTS OK: then $PMCL,CAL,ACC,OK,<x mg>,<y mg>,<z mg>,
 *                                     <1σ mg> or $PMCL,CAL,ACC,NONE,<why> (accelerometer offset)
 *   $PMCL,CAL,SAVE | ABORT | CLEAR  → $PMCL,ACK,CAL,<word>
 */
#include <math.h>

#include "calib/cal_quality.h"
#include "firmware/app_api.h"
#include "firmware/cal_solve_job.h"
#include "firmware/command_args.h"
#include "firmware/commands.h"
#include "firmware/reply.h"

static const struct {
    const char *name;
    enum onsite_mode mode;
} mode_names[] = {{"PLANE_CIRCLE", ONSITE_PLANE_CIRCLE},
                  {"PLANE_POINTS", ONSITE_PLANE_POINTS},
                  {"SPACE_POINTS", ONSITE_SPACE_POINTS},
                  {"SPACE_ROTATION", ONSITE_SPACE_ROTATION}};

/* Reply fields must be finite numbers: a quality figure that is not known prints as 0, and
 * each is clamped to a width that keeps the sentence within 82 characters. */
static void field_or_zero(struct reply *r, float v, float limit, int decimals)
{
    reply_field_fixed(r, isfinite(v) ? fmaxf(0.0f, fminf(v, limit)) : 0.0f, decimals);
}

static const char *acc_offset_why(enum cal_acc_offset_status st)
{
    switch (st) {
    case CAL_ACC_OFFSET_TOO_FEW:
        return "TOO_FEW_POINTS";
    case CAL_ACC_OFFSET_NARROW:
        return "NARROW";
    case CAL_ACC_OFFSET_UNCERTAIN:
        return "UNCERTAIN";
    default:
        return "IMPLAUSIBLE";
    }
}

/* The accelerometer's share (SPACE_POINTS, after an OK RESULT; its own sentence because the
 * RESULT is already at 82 characters in the worst case): the offset estimated, in mg, with
 * its 1-σ error, or why it was not. */
static void cal_send_acc_offset(struct app *app)
{
    const struct cal_acc_offset_result *a = &app->cal.acc_offset;
    struct reply r;
    reply_begin(&r, "CAL");
    reply_field(&r, "ACC");
    if (a->status == CAL_ACC_OFFSET_ESTIMATED) {
        reply_field(&r, "OK");
        const float b[3] = {a->offset_sensor_g.x, a->offset_sensor_g.y, a->offset_sensor_g.z};
        for (int i = 0; i < 3; i++) {
            /* |b| ≤ 20 mg by the solve's own limit */
            reply_field_fixed(&r, fmaxf(-99.999f, fminf(b[i] * 1000.0f, 99.999f)), 3);
        }
        field_or_zero(&r, a->std_err_g * 1000.0f, 9.999f, 3);
    } else {
        reply_field(&r, "NONE");
        reply_field(&r, acc_offset_why(a->status));
    }
    reply_send(app, &r);
}

static void cal_send_result(struct app *app)
{
    const struct cal_session *s = &app->cal;
    const struct cal_quality *q = &s->result.quality;
    int ok = (q->reason == CAL_OK);
    struct reply r;
    reply_begin(&r, "CAL");
    reply_field(&r, "RESULT");
    int points = cal_session_points(s);
    uint32_t shown_points = (points < 0) ? 0u : (points > 99999 ? 99999u : (uint32_t)points);
    if (ok) {
        reply_field(&r, "OK");
        reply_field_uint(&r, shown_points);
        field_or_zero(&r, q->residual_rms_ut, 99.999f, 3);
        /* 99.99: an OK result's residual is a few % at most; the width leaves room for
         * the LEVEL_ONLY result's last field. */
        field_or_zero(&r, q->residual_pct, 99.99f, 2);
        field_or_zero(&r, q->coverage_pct, 100.0f, 0);
        field_or_zero(&r, cal_quality_reported_error_deg(q), 99.99f, 2);
        field_or_zero(&r, q->field_ut, 999.99f, 2);
        reply_field(&r, q->rotation_observed ? "ROT" : "NOROT");
        reply_field(&r, q->level_only ? "LEVEL_ONLY" : (q->hard_iron_only ? "HARD_IRON_ONLY" : "ALL_ATTITUDES"));
        if (q->level_only) {
            /* Appended (docs/protocol.md): the part of the figure that is assumed. */
            field_or_zero(&r, q->assumed_error_deg, 9.99f, 2);
        }
    } else {
        reply_field(&r, "FAIL");
        reply_field(&r, cal_reason_name(q->reason));
        reply_field_uint(&r, shown_points);
        field_or_zero(&r, q->residual_rms_ut, 99.999f, 3);
        field_or_zero(&r, q->coverage_pct, 100.0f, 0);
        field_or_zero(&r, cal_quality_reported_error_deg(q), 99.99f, 2);
    }
    reply_send(app, &r);
    if (ok && s->mode == ONSITE_SPACE_POINTS) {
        cal_send_acc_offset(app);
    }
    if (ok && s->mode == ONSITE_PLANE_CIRCLE) {
        /* What the turn determined (rolling deck, docs/protocol.md): hz source, how many
         * of the 5 vertical soft-iron couplings, the rotation about the vertical, RMS and
         * largest tilt of the turn. */
        static const char *const hz_names[] = {"ZERO", "WMM", "FIT", "ROLL"};
        const struct cal_deck_info *d = &s->deck;
        unsigned hz = (unsigned)d->hz_source;
        reply_begin(&r, "CAL");
        reply_field(&r, "TERMS");
        reply_field(&r, hz < sizeof hz_names / sizeof hz_names[0] ? hz_names[hz] : "ZERO");
        reply_field_uint(&r, (uint32_t)(d->couplings_fitted < 0 ? 0 : d->couplings_fitted));
        reply_field(&r, d->rotation_fitted ? "ROT" : "NOROT");
        field_or_zero(&r, d->tilt_rms_deg, 90.0f, 1);
        field_or_zero(&r, d->tilt_max_deg, 90.0f, 1);
        reply_send(app, &r);
    }
    if (!ok) {
        reply_begin(&r, "CAL");
        reply_field(&r, "HINT");
        /* A deck whose tilts barely see the vertical terms gets its own advice: repeating
         * the same calm turn would fail the same way. No commas: one field. */
        const int calm_deck = s->mode == ONSITE_PLANE_CIRCLE && s->deck.bias_unknown &&
                              q->reason == CAL_FAIL_NUMERICAL;
        reply_field(&r, calm_deck ? "deck rolls too little: roll more / turn level / SET DECL AUTO"
                                  : cal_reason_advice(q->reason));
        reply_send(app, &r);
    }
}

/* $PMCL,CAL,<word>,<points>,<coverage %>: POINT done, or PROGRESS. */
static void reply_progress(struct app *app, const char *word)
{
    struct reply r;
    reply_begin(&r, "CAL");
    reply_field(&r, word);
    reply_field_uint(&r, (uint32_t)cal_session_points(&app->cal));
    reply_field_fixed(&r, cal_session_coverage_pct(&app->cal), 0);
    reply_send(app, &r);
}

void commands_report_cal_event(struct app *app, enum cal_event ev)
{
    switch (ev) {
    case CAL_EVENT_NONE:
        return;
    case CAL_EVENT_POINT_DONE:
        reply_progress(app, "POINT");
        return;
    case CAL_EVENT_POINT_MOVED:
        reply_error(app, ERR_CAL_FAILED, "MOVED: hold still for 1 s and repeat POINT");
        return;
    case CAL_EVENT_POINT_INVALID:
        reply_error(app, ERR_CAL_FAILED, "POINT_INVALID: sensor data missing");
        return;
    case CAL_EVENT_PROGRESS:
        reply_progress(app, "PROGRESS");
        return;
    case CAL_EVENT_AUTO_END:
        return;   /* the solve job runs; its result comes with CAL_EVENT_SOLVED */
    case CAL_EVENT_SOLVED:
        cal_send_result(app);
        return;
    }
}

static void cal_start(struct app *app, struct args *a)
{
    if (argc_left(a) != 1) {
        reply_error(app, ERR_BAD_ARG, "START_NEEDS_MODE");
        return;
    }
    if (app->cal.state == CAL_SESSION_COLLECTING) {
        reply_error(app, ERR_STATE, "SESSION_ACTIVE: END or ABORT first");
        return;
    }
    if (app_factory_session_open(app)) {
        /* The two sessions share their RAM (app_state.h). */
        reply_error(app, ERR_STATE, "FACTORY_SESSION_OPEN: FACTORY,SAVE or FACTORY,ABORT first");
        return;
    }
    for (unsigned i = 0; i < sizeof mode_names / sizeof mode_names[0]; i++) {
        if (arg_is(a, 0, mode_names[i].name)) {
            /* With SET,DECL,AUTO the WMM field is the expected field of the checks. */
            int known = (app->cfg.decl.mode == DECL_AUTO);
            cal_session_start(&app->cal, mode_names[i].mode, known ? app->cfg.decl.field_ut : 0.0f,
                              known ? app->cfg.decl.dip_deg : 0.0f, app->last_sample_t_us);
            ack_echo(app, a);
            return;
        }
    }
    reply_error(app, ERR_BAD_ARG, "UNKNOWN_MODE");
}

static void cal_point(struct app *app, struct args *a)
{
    float ref = 0.0f;
    int has_ref = 0;
    if (argc_left(a) > 1 || (argc_left(a) == 1 && !(has_ref = arg_float(a, 0, &ref)))) {
        reply_error(app, ERR_BAD_ARG, "POINT_REF_HEADING_DEG");
        return;
    }
    if (has_ref && !(ref >= 0.0f && ref < 360.0f)) {
        reply_error(app, ERR_BAD_ARG, "REF_HEADING_0_TO_360");
        return;
    }
    const struct cal_session *s = &app->cal;
    if (s->state != CAL_SESSION_COLLECTING ||
        (s->mode != ONSITE_SPACE_POINTS && s->mode != ONSITE_PLANE_POINTS)) {
        reply_error(app, ERR_STATE, "NO_POINT_SESSION");
        return;
    }
    /* A reference bearing means something only to PLANE_POINTS; elsewhere the point is
     * still taken (refusing it would spoil the session) and the reply says it was ignored. */
    int ref_ignored = has_ref && s->mode != ONSITE_PLANE_POINTS;
    if (ref_ignored) {
        has_ref = 0;
    }
    if (s->capture.active) {
        reply_error(app, ERR_STATE, "CAPTURE_IN_PROGRESS");
        return;
    }
    if (cal_session_point(&app->cal, has_ref, ref, app->hal->now_us(app->hal->ctx)) != CAL_OK) {
        reply_error(app, ERR_STATE, "POINT_BUFFER_FULL");
        return;
    }
    struct reply r;
    reply_begin(&r, "ACK");
    reply_field(&r, "CAL");
    reply_field(&r, "POINT");
    reply_field(&r, "CAPTURING");
    if (ref_ignored) {
        reply_field(&r, "REF_IGNORED");
    }
    reply_send(app, &r);
}

static void cal_end(struct app *app, struct args *a)
{
    (void)a;
    if (app->cal.state != CAL_SESSION_COLLECTING) {
        reply_error(app, ERR_STATE, "NO_SESSION");
        return;
    }
    /* The solve runs as a job of bounded steps from the main loop (cal_solve_job.h); the
     * RESULT goes out when it finishes, and the command reader takes no further line until
     * then (docs/protocol.md). */
    cal_solve_job_start(&app->cal);
}

static int store_onsite(struct app *app, const struct onsite_record *rec)
{
    /* Only what the boot check loads again is stored (the same rule both ways). */
    if (!onsite_record_valid(rec)) {
        reply_error(app, ERR_CAL_FAILED, "RESULT_OUT_OF_RANGE");
        return 0;
    }
    if (param_store_save(app->hal, PARAM_AREA_ONSITE, ONSITE_RECORD_KIND, ONSITE_RECORD_VERSION, rec,
                         sizeof *rec) != HAL_OK) {
        reply_error(app, ERR_STORE, "CAL_WRITE_FAILED: previous calibration kept");
        return 0;
    }
    app_activate_onsite(app, rec);
    app->onsite_status = PARAM_LOADED;
    return 1;
}

static void cal_save(struct app *app, struct args *a)
{
    const struct cal_session *s = &app->cal;
    if (s->state != CAL_SESSION_SOLVED || s->result.quality.reason != CAL_OK) {
        reply_error(app, ERR_CAL_FAILED, "NO_OK_RESULT_TO_SAVE");
        return;
    }
    if (store_onsite(app, &s->pending)) {
        cal_session_close(&app->cal);
        ack_echo(app, a);
    }
}

static void cal_abort(struct app *app, struct args *a)
{
    if (!app_cal_session_open(app)) {
        reply_error(app, ERR_STATE, "NO_SESSION");
        return;
    }
    cal_session_abort(&app->cal);
    ack_echo(app, a);
}

static void cal_clear(struct app *app, struct args *a)
{
    if (app->cal.state == CAL_SESSION_COLLECTING) {
        reply_error(app, ERR_STATE, "SESSION_ACTIVE: END or ABORT first");
        return;
    }
    /* Cleared is stored as a record of its own, so a power cut can never bring an older
     * calibration back (erasing the two pages one after the other could). */
    struct onsite_record none;
    onsite_record_none(&none);
    if (store_onsite(app, &none)) {
        ack_echo(app, a);
    }
}

void commands_cal(struct app *app, struct args *a)
{
    static const struct {
        const char *word;
        int args; /* -1: handler checks */
        void (*fn)(struct app *, struct args *);
    } table[] = {{"START", -1, cal_start}, {"POINT", -1, cal_point}, {"END", 0, cal_end},
                 {"SAVE", 0, cal_save}, {"ABORT", 0, cal_abort}, {"CLEAR", 0, cal_clear}};
    for (unsigned i = 0; i < sizeof table / sizeof table[0]; i++) {
        if (arg_is(a, 0, table[i].word)) {
            a->base++;
            if (table[i].args >= 0 && argc_left(a) != table[i].args) {
                reply_error(app, ERR_BAD_ARG, "UNEXPECTED_ARGUMENTS");
                return;
            }
            table[i].fn(app, a);
            return;
        }
    }
    reply_error(app, ERR_BAD_ARG, "UNKNOWN_CAL_COMMAND");
}
