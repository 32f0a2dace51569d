/* The main loop: serial input to the command layer, sensor samples through the correction
 * chain to the output, session events back to the command layer for their replies. This
 * file is the only one that knows both the core (app_boot.h) and the protocol
 * (commands.h); neither of those includes the other. */
#include "firmware/app.h"

#include <string.h>

#include "firmware/app_boot.h"
#include "firmware/app_can.h"
#include "firmware/cal_solve_job.h"
#include "firmware/factory_solve_job.h"
#include "firmware/commands.h"
#include "firmware/commands_factory_session.h"
#include "firmware/reply.h"

/* Most samples handled in one app_poll(), so that serial input is never starved. */
#define MAX_SAMPLES_PER_POLL 16

void app_init(struct app *app, const struct hal *hal)
{
    memset(app, 0, sizeof *app);
    app->hal = hal;
    line_reader_init(&app->rx);
    output_accum_reset(&app->accum);
    status_accum_reset(&app->status);
    app->reset_cause = (uint8_t)(hal->reset_cause ? hal->reset_cause(hal->ctx) : HAL_RESET_UNKNOWN);
    app_load_stores(app);
    commands_send_boot_banner(app);
    app_can_init(app);
}

/* While a solve job runs the reader takes no byte: the next command waits in the board's
 * receive ring (docs/protocol.md), so a script CAL,END then CAL,SAVE works as before. One
 * byte a read, so that a line that starts a job leaves the bytes behind it in the ring. */
static void poll_serial(struct app *app)
{
    const struct hal *hal = app->hal;
    uint8_t buf[1];
    int n;
    while (!app_solve_busy(app) && (n = hal->serial_read(hal->ctx, buf, sizeof buf)) > 0) {
        for (int i = 0; i < n; i++) {
            switch (line_reader_feed(&app->rx, buf[i])) {
            case LINE_READY:
                app->counters.rx_lines++;
                commands_handle_line(app, app->rx.buf);
                break;
            case LINE_TOO_LONG:
                reply_error(app, ERR_TOO_LONG, "LINE_TOO_LONG");
                break;
            case LINE_BAD_BYTES:
                reply_error(app, ERR_NOT_SENTENCE, "BAD_BYTES");
                break;
            case LINE_NONE:
                break;
            }
        }
    }
}

void app_poll(struct app *app)
{
    const struct hal *hal = app->hal;
    app_can_poll(app);
    poll_serial(app);
    struct hal_sample s;
    int got = 0;
    for (int i = 0; i < MAX_SAMPLES_PER_POLL; i++) {
        int rc = hal->sensor_read(hal->ctx, &s);
        if (rc == 0) {
            break;
        }
        if (rc < 0) {
            app->counters.sensor_errors++;
            continue;
        }
        app->counters.samples++;
        got = 1;
        app_can_session_route(app, 1); /* session events to whoever started it */
        commands_report_cal_event(app, app_take_sample(app, &s));
        if (app_factory_session_open(app)) {   /* the area may hold an on-site session */
            factory_report_event(app, factory_session_take_event(&app->factory_cal));
        }
        app_can_session_route(app, 0);
        app_output_if_due(app, s.t_us);
    }
    if (!got) {
        app_output_if_lost(app, hal->now_us(hal->ctx));
    }
    /* One bounded step of a running solve job, after every sample that was due (so the
     * job never delays an output epoch by more than one step, and always progresses). */
    if (app_solve_busy(app)) {
        app_can_session_route(app, 1);
        commands_report_cal_event(app, cal_solve_job_step(&app->cal, &app->model));
        factory_report_event(app, factory_solve_job_step(&app->factory_cal));
        app_can_session_route(app, 0);
    }
    if (hal->watchdog_kick) {
        hal->watchdog_kick(hal->ctx);
    }
}
