#include "sim_runner.h"

#include <math.h>
#include <string.h>

#include "firmware/app.h"
#include "decimal_double.h"
#include "firmware/text.h"
#include "candump.h"
#include "log_parser.h"
#include "emu_replay.h"
#include "replay_hal.h"

/* The whole device state: static, as on the board (and too big for a small stack). */
static struct app g_app;
static struct replay_hal g_replay;
static struct hal g_hal;

struct script_event {
    double t_s;
    char bytes[SIM_LINE_MAX + 2];
    uint32_t len;
};

struct runner {
    const struct sim_io *io;
    struct log_parser log;
    long log_line_no;
    long script_line_no;
    int script_eof;
    int have_event;
    struct script_event event;
    int have_origin;
    double origin_s;
    /* --can-in: the next frame and its time */
    long can_line_no;
    int can_eof;
    int have_can;
    double can_t_s;
    struct hal_can_frame can_frame;
};

static void report(const struct runner *r, const char *file, long line_no, const char *msg)
{
    char buf[160];
    struct text_buf t;
    text_init(&t, buf, sizeof buf);
    text_puts(&t, file);
    text_putc(&t, ':');
    text_put_int(&t, (int32_t)line_no);
    text_puts(&t, ": ");
    text_puts(&t, msg);
    r->io->err(r->io->ctx, buf);
}

/* Read the next script event into r->event; skips comments and reports bad lines. */
static void next_script_event(struct runner *r)
{
    r->have_event = 0;
    if (!r->io->script_line || r->script_eof) {
        return;
    }
    char line[SIM_LINE_MAX];
    for (;;) {
        int n = r->io->script_line(r->io->ctx, line, sizeof line);
        if (n == -1) {
            r->script_eof = 1;
            return;
        }
        r->script_line_no++;
        if (n == -2) {
            report(r, "script", r->script_line_no, "line too long; skipped");
            continue;
        }
        size_t len = (size_t)n;
        if (len > 0 && line[len - 1] == '\r') {
            len--;
        }
        size_t k = 0;
        while (k < len && (line[k] == ' ' || line[k] == '\t')) {
            k++;
        }
        if (k == len || line[k] == '#') {
            continue;
        }
        size_t e = k;
        while (e < len && line[e] != ' ' && line[e] != '\t') {
            e++;
        }
        double t;
        if (!text_parse_double(line + k, e - k, &t)) {
            report(r, "script", r->script_line_no, "time is not a number; line skipped");
            continue;
        }
        /* The bytes are everything after the separator, sent exactly, then CR LF. Extra
         * blanks before them are taken as part of the separator: no terminal user means
         * to start a sentence with a space. */
        size_t b = e;
        while (b < len && (line[b] == ' ' || line[b] == '\t')) {
            b++;
        }
        r->event.t_s = t;
        memcpy(r->event.bytes, line + b, len - b);
        r->event.bytes[len - b] = '\r';
        r->event.bytes[len - b + 1] = '\n';
        r->event.len = (uint32_t)(len - b + 2);
        r->have_event = 1;
        return;
    }
}

/* Read the next --can-in frame; reports malformed lines with their numbers. */
static void next_can_event(struct runner *r)
{
    r->have_can = 0;
    if (!r->io->can_in_line || r->can_eof) {
        return;
    }
    char line[SIM_LINE_MAX];
    for (;;) {
        int n = r->io->can_in_line(r->io->ctx, line, sizeof line);
        if (n == -1) {
            r->can_eof = 1;
            return;
        }
        r->can_line_no++;
        if (n == -2) {
            report(r, "can-in", r->can_line_no, "line too long; skipped");
            continue;
        }
        const char *why = "";
        int rc = candump_parse(line, (size_t)n, &r->can_t_s, &r->can_frame, &why);
        if (rc == 1) {
            r->have_can = 1;
            return;
        }
        if (rc < 0) {
            char msg[128];
            struct text_buf t;
            text_init(&t, msg, sizeof msg);
            text_puts(&t, why);
            text_puts(&t, "; line skipped");
            report(r, "can-in", r->can_line_no, msg);
        }
    }
}

/* Simulated clock: microseconds since one second before the earliest time seen. */
static uint64_t to_clock_us(const struct runner *r, double t_s)
{
    double us = (t_s - r->origin_s) * 1e6;
    return us <= 0.0 ? 0u : (uint64_t)llround(us);
}

static void advance_clock(uint64_t t_us)
{
    if (t_us > g_replay.now_us) {
        g_replay.now_us = t_us;
    }
}

/* A device's main loop keeps polling while no sample comes; the replay does the same in
 * 10 ms steps across a gap in the log (longer than 50 ms), so a lost sensor is seen on the
 * wire as it would be on the board. */
#define SIM_IDLE_STEP_US 10000u
#define SIM_IDLE_GAP_US 50000u
/* --stamp text of an idle step: the log time of the simulated clock, "<s>.<6 digits>". */
static void stamp_clock(const struct runner *r)
{
    double t = r->origin_s + (double)g_replay.now_us * 1e-6;
    char *p = g_replay.stamp_text;
    if (t < 0.0) {
        *p++ = '-';
        t = -t;
    }
    uint64_t us = (uint64_t)llround(t * 1e6), sec = us / 1000000u, frac = us % 1000000u;
    char digits[24];
    int n = 0;
    do {
        digits[n++] = (char)('0' + sec % 10u);
        sec /= 10u;
    } while (sec > 0u && n < 20);
    while (n > 0) {
        *p++ = digits[--n];
    }
    *p++ = '.';
    for (uint64_t div = 100000u; div > 0u; div /= 10u) {
        *p++ = (char)('0' + (frac / div) % 10u);
    }
    *p = '\0';
}

static void idle_until(const struct runner *r, uint64_t t_us)
{
    if (t_us <= g_replay.now_us + SIM_IDLE_GAP_US) {
        return;
    }
    while (g_replay.now_us + SIM_IDLE_STEP_US < t_us) {
        g_replay.now_us += SIM_IDLE_STEP_US;
        stamp_clock(r);
        app_poll(&g_app);
    }
}

/* Between two samples the board's main loop also runs passes with no sample (its 1 kHz
 * SysTick wakes it): while a calibration solve job runs, the replay gives it one such pass
 * per millisecond of the gap (at least one), so a job steps as on the board. */
#define SIM_JOB_PASS_US 1000u
static void job_passes(uint64_t t_us)
{
    uint64_t gap = (t_us > g_replay.now_us) ? t_us - g_replay.now_us : 0u;
    uint64_t passes = gap / SIM_JOB_PASS_US;
    for (uint64_t k = 0; (k < passes || k == 0u) && app_solve_busy(&g_app); k++) {
        app_poll(&g_app);
    }
}

static void deliver_event(struct runner *r);

static void deliver_can(struct runner *r)
{
    advance_clock(to_clock_us(r, r->can_t_s));
    if (!replay_hal_can_push(&g_replay, &r->can_frame)) {
        report(r, "can-in", r->can_line_no, "CAN receive queue overflow; frame dropped");
    }
    app_poll(&g_app);
    next_can_event(r);
}

/* Script lines and CAN frames due by t_s (all of them when t_s is NULL), in time order. */
static void deliver_inputs(struct runner *r, const double *t_s)
{
    for (;;) {
        int script = r->have_event && (!t_s || r->event.t_s <= *t_s);
        int can = r->have_can && (!t_s || r->can_t_s <= *t_s);
        if (script && can) {
            script = r->event.t_s <= r->can_t_s;
            can = !script;
        }
        if (script) {
            idle_until(r, to_clock_us(r, r->event.t_s));
            deliver_event(r);
        } else if (can) {
            idle_until(r, to_clock_us(r, r->can_t_s));
            deliver_can(r);
        } else {
            return;
        }
    }
}

static void deliver_event(struct runner *r)
{
    advance_clock(to_clock_us(r, r->event.t_s));
    if (!replay_hal_rx_push(&g_replay, (const uint8_t *)r->event.bytes, r->event.len)) {
        report(r, "script", r->script_line_no, "serial receive queue overflow; bytes dropped");
    }
    app_poll(&g_app);
    next_script_event(r);
}

/* Live mode: hand over what arrived on the port before the row at t_s is due. */
static int live_input(struct runner *r, double t_s)
{
    uint8_t buf[256];
    for (;;) {
        int n = r->io->live_rx(r->io->ctx, t_s, buf, sizeof buf);
        if (n <= 0) {
            return n;
        }
        if (!replay_hal_rx_push(&g_replay, buf, (uint32_t)n)) {
            r->io->err(r->io->ctx, "serial: receive queue overflow; bytes dropped");
        }
        app_poll(&g_app);
    }
}

/* Next valid log row; 0 at end of file. Bad rows are reported and skipped. */
static int next_row(struct runner *r, struct log_row *row, int *bad_header)
{
    char line[SIM_LINE_MAX];
    for (;;) {
        int n = r->io->log_line(r->io->ctx, line, sizeof line);
        if (n == -1) {
            return 0;
        }
        r->log_line_no++;
        if (n == -2) {
            report(r, "log", r->log_line_no, "line too long; skipped");
            continue;
        }
        const char *why = "";
        switch (log_parser_line(&r->log, line, (size_t)n, row, &why)) {
        case LOG_SKIP:
        case LOG_HEADER:
            break;
        case LOG_ROW:
            return 1;
        case LOG_BAD_ROW:
            report(r, "log", r->log_line_no, why);
            break;
        case LOG_BAD_HEADER:
            report(r, "log", r->log_line_no, why);
            *bad_header = 1;
            return 0;
        }
    }
}

static void fill_sample(const struct runner *r, const struct log_row *row, struct hal_sample *s)
{
    s->t_us = to_clock_us(r, row->t_s);
    for (int i = 0; i < 3; i++) {
        s->mag_ut[i] = (float)row->v[COL_MX + i];
        s->acc_g[i] = (float)row->v[COL_AX + i];
    }
    s->temp_c = row->has_temp ? (float)row->v[COL_TEMP] : 0.0f;
    s->flags = HAL_SAMPLE_MAG_OK | HAL_SAMPLE_ACC_OK | (row->has_temp ? HAL_SAMPLE_TEMP_OK : 0u);
}

static int load_state(const struct sim_io *io)
{
    if (!io->state_load) {
        return 0;
    }
    int rc = io->state_load(io->ctx, g_replay.nv, sizeof g_replay.nv);
    if (rc < 0) {
        io->err(io->ctx, "state: cannot read the state file");
        return 3;
    }
    g_replay.nv_backed = 1;
    if (rc == 0 && io->state_store(io->ctx, 0, g_replay.nv, sizeof g_replay.nv) != 0) {
        /* A fresh device: the file is created as erased flash. */
        io->err(io->ctx, "state: cannot create the state file");
        return 3;
    }
    return 0;
}

int sim_run(const struct sim_io *io, const struct sim_options *opt)
{
    static struct runner r;
    memset(&r, 0, sizeof r);
    r.io = io;
    log_parser_init(&r.log);
    replay_hal_init(&g_replay, &g_hal, io, opt->stamp);
    if (io->can_out || io->can_in_line) {
        /* A board with a CAN port: the firmware claims an address and sends its PGNs. */
        replay_hal_enable_can(&g_replay, &g_hal);
    }
    int rc = load_state(io);
    if (rc != 0) {
        return rc;
    }
    if (opt->emulate_sensors && emu_replay_attach(&g_hal, &g_replay, NULL) != HAL_OK) {
        io->err(io->ctx, "emulate-sensors: the emulated sensor board did not boot");
    }

    struct log_row row;
    int bad_header = 0;
    int have_row = next_row(&r, &row, &bad_header);
    if (!r.log.header_done || bad_header) {
        io->err(io->ctx, "log: no valid header (need t_s,mag_x_uT,mag_y_uT,mag_z_uT,acc_x_g,acc_y_g,acc_z_g[,temp_C])");
        return 2;
    }
    next_script_event(&r);
    next_can_event(&r);
    double first = have_row ? row.t_s : 0.0;
    if (r.have_event && (!have_row || r.event.t_s < first)) {
        first = r.event.t_s;
    }
    if (r.have_can && ((!have_row && !r.have_event) || r.can_t_s < first)) {
        first = r.can_t_s;
    }
    r.origin_s = first - 1.0;
    g_replay.origin_us = (int64_t)llround(r.origin_s * 1e6);
    if (have_row) {
        memcpy(g_replay.stamp_text, row.t_text, sizeof row.t_text);
    }

    /* Power on one simulated second before the first event. */
    app_init(&g_app, &g_hal);

    while (have_row) {
        deliver_inputs(&r, &row.t_s);
        if (io->live_rx && live_input(&r, row.t_s) < 0) {
            return 0;
        }
        idle_until(&r, to_clock_us(&r, row.t_s));
        job_passes(to_clock_us(&r, row.t_s));
        advance_clock(to_clock_us(&r, row.t_s));
        fill_sample(&r, &row, &g_replay.pending);
        g_replay.has_pending = 1;
        memcpy(g_replay.stamp_text, row.t_text, sizeof row.t_text);
        app_poll(&g_app);
        have_row = next_row(&r, &row, &bad_header);
        if (bad_header) {
            return 2;
        }
    }
    deliver_inputs(&r, NULL);
    app_poll(&g_app);
    if (app_solve_busy(&g_app)) {
        /* A job started at the end of the log still finishes, and the lines held behind
         * it are read. */
        for (int k = 0; k < 1000 && app_solve_busy(&g_app); k++) {
            app_poll(&g_app);
        }
        app_poll(&g_app);
    }
    return 0;
}
