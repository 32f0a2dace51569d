/* $PMCL,STATUS (issue 11, ICD §4/§5): the health counters, on request, as three sentences
 * (each within 82 characters even with every counter at 2^32 - 1):
 *   $PMCL,STATUS,SAMPLES,<samples>,<rejected: range mag>,<range acc>,<frozen>,<saturated>
 *   $PMCL,STATUS,ERRORS,<sensor read errors>,<sensor lost>,<serial>,<CAN>,<flash>
 *   $PMCL,STATUS,RESET,<POWER_ON|WATCHDOG|BROWNOUT|SOFTWARE|PIN|UNKNOWN>,UPTIME,<s>
 * SET,TILT,<warn deg>,<alarm deg>,<acc g> and GET,TILT: the pitch/roll status limits. */
#include "firmware/time_div.h"
#include "firmware/command_args.h"
#include "firmware/reply.h"

void commands_status(struct app *app, struct args *a)
{
    if (argc_left(a) != 0) {
        reply_error(app, ERR_BAD_ARG, "STATUS_TAKES_NO_ARGUMENTS");
        return;
    }
    const struct app_counters *c = &app->counters;
    struct reply r;
    reply_begin(&r, "STATUS");
    reply_field(&r, "SAMPLES");
    reply_field_uint(&r, c->samples);
    reply_field_uint(&r, c->rejected_mag_range);
    reply_field_uint(&r, c->rejected_acc_range);
    reply_field_uint(&r, c->rejected_frozen);
    reply_field_uint(&r, c->rejected_saturated);
    reply_send(app, &r);

    reply_begin(&r, "STATUS");
    reply_field(&r, "ERRORS");
    reply_field_uint(&r, c->sensor_errors);
    reply_field_uint(&r, c->sensor_lost);
    reply_field_uint(&r, c->serial_errors);
    reply_field_uint(&r, 0u); /* CAN: no CAN channel in this build */
    reply_field_uint(&r, c->flash_errors);
    reply_send(app, &r);

    static const char *const causes[] = {"UNKNOWN", "POWER_ON", "WATCHDOG", "BROWNOUT", "SOFTWARE", "PIN"};
    reply_begin(&r, "STATUS");
    reply_field(&r, "RESET");
    reply_field(&r, causes[app->reset_cause < 6u ? app->reset_cause : 0u]);
    reply_field(&r, "UPTIME");
    reply_field_uint(&r, time_us_to_s(app->hal->now_us(app->hal->ctx)));
    reply_send(app, &r);
}

void commands_set_tilt(struct app *app, struct args *a)
{
    float warn, alarm, acc;
    if (argc_left(a) != 3 || !arg_float(a, 0, &warn) || !arg_float(a, 1, &alarm) || !arg_float(a, 2, &acc) ||
        !config_tilt_valid(warn, alarm, acc)) {
        reply_error(app, ERR_BAD_ARG, "TILT_WARN_1_89_ALARM_TO_89.5_ACC_0.01_2");
        return;
    }
    app->cfg.tilt_warn_deg = warn;
    app->cfg.tilt_alarm_deg = alarm;
    app->cfg.acc_limit_g = acc;
    ack_echo(app, a);
}

void commands_get_tilt(const struct app *app, struct reply *r)
{
    reply_field_fixed(r, app->cfg.tilt_warn_deg, 1);
    reply_field_fixed(r, app->cfg.tilt_alarm_deg, 1);
    reply_field_fixed(r, app->cfg.acc_limit_g, 2);
}
