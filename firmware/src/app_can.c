/* The compass as an NMEA 2000 node: see app_can.h and docs/protocol.md §CAN. */
#include "firmware/app_can.h"

#include <math.h>
#include <string.h>

#include "calib/attitude.h"
#include "firmware/app_state.h"
#include "firmware/commands.h"
#include "firmware/line_reader.h"
#include "firmware/n2k_id.h"
#include "firmware/n2k_name.h"
#include "firmware/n2k_pgn.h"
#include "firmware/reply.h"

#define DEG_TO_RAD 0.017453292519943295f
#define MAX_RX_PER_POLL 32
#define SCHEDULE_SLACK_US 500u
#define SID_COUNT 253u /* 0..252; 253..255 are not sequence numbers */
#define PRIORITY_DEFAULT 6u

static const uint32_t output_pgns[3] = {N2K_PGN_VESSEL_HEADING, N2K_PGN_ATTITUDE, N2K_PGN_MAGNETIC_VARIATION};
static const uint8_t output_priority[3] = {2, 3, 7};

static uint64_t now(const struct app *app) { return app->hal->now_us(app->hal->ctx); }

static int send_frame(struct app *app, const struct hal_can_frame *f)
{
    if (app->hal->can_send(app->hal->ctx, f) == HAL_OK) {
        app->can.n.tx_frames++;
        return 1;
    }
    app->can.n.tx_dropped++;
    return 0;
}

static void make_frame(const struct app *app, uint8_t priority, uint32_t pgn, uint8_t dst, struct hal_can_frame *f)
{
    struct n2k_id id = {.priority = priority, .pgn = pgn, .src = n2k_claim_source(&app->can.claim), .dst = dst};
    memset(f, 0, sizeof *f);
    f->id = n2k_id_compose(&id);
    f->extended = 1;
    f->len = 8;
}

static void send_single(struct app *app, uint8_t priority, uint32_t pgn, uint8_t dst, const uint8_t data[8])
{
    struct hal_can_frame f;
    make_frame(app, priority, pgn, dst, &f);
    memcpy(f.data, data, 8);
    send_frame(app, &f);
}

static void send_fast(struct app *app, uint32_t pgn, uint8_t dst, const uint8_t *payload, size_t len, uint8_t *seq)
{
    struct hal_can_frame f;
    make_frame(app, PRIORITY_DEFAULT, pgn, dst, &f);
    for (unsigned i = 0; n2k_fast_tx_frame(payload, len, *seq, i, f.data); i++) {
        send_frame(app, &f);
    }
    *seq = (uint8_t)((*seq + 1u) & 7u);
}

static void start_claim(struct app *app)
{
    struct app_can *c = &app->can;
    struct hal_can_frame f;
    uint64_t name = n2k_name_compass(c->unique_number, app->cfg.can_mfr_code);
    n2k_claim_start(&c->claim, name, app->cfg.can_last_address, now(app), &f);
    c->claim_resend = (uint8_t)!send_frame(app, &f);
}

void app_can_init(struct app *app)
{
    struct app_can *c = &app->can;
    memset(c, 0, sizeof *c);
    c->reply_dst = APP_CAN_NO_ROUTE;
    c->session_dst = APP_CAN_NO_ROUTE;
    const struct hal *hal = app->hal;
    if (!hal->can_send || !hal->can_recv) {
        return;
    }
    c->enabled = 1;
    uint8_t uid[16];
    size_t n = hal->device_uid ? hal->device_uid(hal->ctx, uid, sizeof uid) : 0u;
    c->unique_number = n2k_name_unique_from_id(uid, (uint32_t)(n > sizeof uid ? sizeof uid : n));
    n2k_fast_rx_init(&c->fast_rx);
    start_claim(app);
}

void app_can_reclaim(struct app *app)
{
    /* The command's reply has already gone out (from the old address). */
    if (app->can.enabled) {
        start_claim(app);
    }
}

/* ISO 11783-5: the address claimed last is tried first at the next power-up. Only that
 * field of the stored record changes; unsaved settings stay unsaved. */
static void remember_address(struct app *app)
{
    uint8_t a = app->can.claim.address;
    if (app->cfg.can_last_address == a) {
        return;
    }
    app->cfg.can_last_address = a;
    struct config stored;
    config_defaults(&stored);
    enum param_load_status st = param_store_load(app->hal, PARAM_AREA_CONFIG, CONFIG_RECORD_KIND,
                                                 CONFIG_RECORD_VERSION, &stored, sizeof stored);
    if ((st == PARAM_LOADED && config_valid(&stored)) || st == PARAM_BLANK) {
        stored.can_last_address = a;
        (void)param_store_save(app->hal, PARAM_AREA_CONFIG, CONFIG_RECORD_KIND, CONFIG_RECORD_VERSION, &stored,
                               sizeof stored);
    }
}

static void handle_request(struct app *app, const struct n2k_id *id, const struct hal_can_frame *f)
{
    struct app_can *c = &app->can;
    uint32_t pgn;
    if (!n2k_dec_iso_request(f->data, f->len, &pgn)) {
        c->n.rx_ignored++;
        return;
    }
    c->n.requests++;
    struct hal_can_frame out;
    if (pgn == N2K_PGN_ADDRESS_CLAIM) {
        if (n2k_claim_frame(&c->claim, &out)) {
            send_frame(app, &out);
        }
        return;
    }
    if (!n2k_claim_ready(&c->claim)) {
        return;
    }
    if (pgn == N2K_PGN_PRODUCT_INFO) {
        char serial[8];
        static const char hex[] = "0123456789ABCDEF";
        for (int i = 0; i < 6; i++) {
            serial[i] = hex[(c->unique_number >> (20 - 4 * i)) & 0xFu];
        }
        serial[6] = '\0';
        const struct n2k_product_info info = {
            .nmea2000_version = 2100, .product_code = 601, .model_id = "MCL601 compass",
            .software_version = COMPASS_VERSION, .model_version = "MCL601", .serial_code = serial,
            .certification_level = 0, .load_equivalency = 1,
        };
        uint8_t payload[N2K_PRODUCT_INFO_BYTES];
        n2k_enc_product_info(payload, &info);
        send_fast(app, N2K_PGN_PRODUCT_INFO, N2K_ADDR_GLOBAL, payload, sizeof payload, &c->seq_info);
        return;
    }
    for (unsigned k = 0; k < 3; k++) {
        if (pgn == output_pgns[k] && c->have_last[k]) {
            send_single(app, output_priority[k], pgn, N2K_ADDR_GLOBAL, c->last_pgn[k]);
            return;
        }
    }
    /* A global request for something we do not send gets no answer (ISO 11783-3). */
    if (id->dst != N2K_ADDR_GLOBAL) {
        uint8_t ack[8];
        n2k_enc_iso_ack(ack, N2K_NAK, pgn);
        send_single(app, PRIORITY_DEFAULT, N2K_PGN_ISO_ACK, id->src, ack);
        c->n.naks++;
    }
}

static void run_command(struct app *app, const struct n2k_fast_msg *m)
{
    struct app_can *c = &app->can;
    if (m->len < 2) {
        c->n.rx_ignored++;
        return;
    }
    uint16_t hdr = (uint16_t)(m->data[0] | (m->data[1] << 8));
    if ((hdr & 0x7FFu) != app->cfg.can_mfr_code || (hdr >> 13) != N2K_INDUSTRY_MARINE) {
        c->n.rx_ignored++; /* another manufacturer's proprietary message */
        return;
    }
    const uint8_t *text = m->data + 2;
    size_t n = (size_t)m->len - 2u;
    while (n > 0 && (text[n - 1] == '\r' || text[n - 1] == '\n' || text[n - 1] == '\0')) {
        n--;
    }
    if (n == 0) {
        return; /* an empty line, ignored as on serial */
    }
    c->n.commands++;
    c->reply_dst = m->src;
    char line[LINE_READER_MAX + 1];
    size_t k = 0;
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        bad |= text[i] < 0x20u || text[i] > 0x7Eu;
    }
    if (text[0] != '$') {
        line[k++] = '$'; /* the $ framing is optional on CAN */
    }
    if (bad) {
        reply_error(app, ERR_NOT_SENTENCE, "BAD_BYTES");
    } else if (n + k > LINE_READER_MAX) {
        reply_error(app, ERR_TOO_LONG, "LINE_TOO_LONG");
    } else {
        memcpy(line + k, text, n);
        line[k + n] = '\0';
        int was_collecting = app->cal.state == CAL_SESSION_COLLECTING;
        commands_handle_line(app, line);
        if (!was_collecting && app->cal.state == CAL_SESSION_COLLECTING) {
            c->session_dst = m->src;
            c->session_active = 1;
        }
    }
    c->reply_dst = APP_CAN_NO_ROUTE;
}

static void handle_frame(struct app *app, const struct hal_can_frame *f, uint64_t t_us)
{
    struct app_can *c = &app->can;
    if (!f->extended || f->len > 8) {
        c->n.rx_ignored++;
        return;
    }
    const struct n2k_id id = n2k_id_parse(f->id);
    const uint8_t mine = n2k_claim_source(&c->claim);
    struct hal_can_frame out;
    switch (id.pgn) {
    case N2K_PGN_ADDRESS_CLAIM:
        if (f->len == 8 && n2k_claim_on_claim(&c->claim, id.src, n2k_get_u64le(f->data), t_us, &out)) {
            c->claim_resend = (uint8_t)!send_frame(app, &out);
        }
        return;
    case N2K_PGN_ISO_REQUEST:
        if (id.dst == N2K_ADDR_GLOBAL || (id.dst == mine && mine != N2K_ADDR_NULL)) {
            handle_request(app, &id, f);
        }
        return;
    case N2K_PGN_PROPRIETARY_FAST:
        if (id.dst == mine && n2k_claim_ready(&c->claim)) {
            struct n2k_fast_msg m;
            if (n2k_fast_rx_feed(&c->fast_rx, id.src, id.pgn, f->data, f->len, t_us, &m)) {
                run_command(app, &m);
            }
        }
        return;
    default:
        c->n.rx_ignored++;
        return;
    }
}

void app_can_poll(struct app *app)
{
    struct app_can *c = &app->can;
    if (!c->enabled) {
        return;
    }
    const struct hal *hal = app->hal;
    struct hal_can_frame f;
    /* Time first: a claim whose 250 ms are over is ours before the frames are read. */
    if (n2k_claim_poll(&c->claim, now(app))) {
        remember_address(app);
    }
    /* While a solve job runs, frames wait in the driver's queue (commands are deferred as
     * on the serial port). */
    for (int i = 0; i < MAX_RX_PER_POLL && !app_solve_busy(app) && hal->can_recv(hal->ctx, &f) == 1; i++) {
        c->n.rx_frames++;
        handle_frame(app, &f, now(app));
    }
    if (c->claim_resend && n2k_claim_frame(&c->claim, &f)) {
        c->claim_resend = (uint8_t)!send_frame(app, &f);
    }
    uint64_t t = now(app);
    if (n2k_claim_poll(&c->claim, t)) {
        remember_address(app);
    }
    n2k_fast_rx_expire(&c->fast_rx, t);
    if (app->cal.state != CAL_SESSION_COLLECTING && app->cal.state != CAL_SESSION_SOLVING) {
        c->session_active = 0;
    }
}

/* This epoch sends PGN k when its period has come (the grid follows the output epochs, so
 * a PGN is never faster than the serial output rate). */
static int due(struct app_can *c, unsigned k, uint8_t hz, uint64_t t_us)
{
    if (hz == 0) {
        return 0;
    }
    const uint64_t period = 1000000u / hz;
    if (t_us + SCHEDULE_SLACK_US < c->next_due_us[k]) {
        return 0;
    }
    c->next_due_us[k] += period;
    if (c->next_due_us[k] + SCHEDULE_SLACK_US <= t_us) {
        c->next_due_us[k] = t_us + period; /* after a gap: restart the grid */
    }
    return 1;
}

static float wrap_pm180(float deg)
{
    float w = angle_wrap_360(deg);
    return w > 180.0f ? w - 360.0f : w;
}

void app_can_output(struct app *app, const struct output_frame *f, int have_attitude)
{
    struct app_can *c = &app->can;
    if (!c->enabled || !n2k_claim_ready(&c->claim)) {
        return;
    }
    const uint64_t t = app->last_sample_t_us;
    const uint8_t rates[3] = {app->cfg.can_rate_heading_hz, app->cfg.can_rate_attitude_hz,
                              f->decl_known ? app->cfg.can_rate_variation_hz : 0u};
    int send[3], any = 0;
    for (unsigned k = 0; k < 3; k++) {
        send[k] = due(c, k, rates[k], t);
        any |= send[k];
    }
    if (!any) {
        return;
    }
    const uint8_t sid = c->sid;
    c->sid = (uint8_t)((sid + 1u) % SID_COUNT);

    const float na = NAN;
    const int heading_ok = f->heading_valid && have_attitude;
    const float mag_rad = heading_ok ? angle_wrap_360(f->heading_mag_deg) * DEG_TO_RAD : na;
    const float var_rad = f->decl_known ? f->decl_deg * DEG_TO_RAD : na;
    /* Yaw as PTNTHPR's heading: true while a declination is known, magnetic otherwise. */
    const float yaw_deg = f->decl_known ? f->heading_mag_deg + f->decl_deg : f->heading_mag_deg;
    const float yaw_rad = heading_ok ? wrap_pm180(yaw_deg) * DEG_TO_RAD : na;
    /* A value the serial sentences leave empty (a tilt alarm) is "not available" here too. */
    const float pitch_rad = (have_attitude && !f->pitch_empty) ? f->pitch_deg * DEG_TO_RAD : na;
    const int roll_ok = have_attitude && !f->roll_empty && !(app->accum.flags_or & SAMPLE_NEAR_VERTICAL);
    const float roll_rad = roll_ok ? wrap_pm180(f->roll_deg) * DEG_TO_RAD : na;

    n2k_enc_vessel_heading(c->last_pgn[0], sid, mag_rad, na, var_rad, N2K_REF_MAGNETIC);
    n2k_enc_attitude(c->last_pgn[1], sid, yaw_rad, pitch_rad, roll_rad);
    const struct decl_config *d = &app->cfg.decl;
    const int wmm = d->mode == DECL_AUTO;
    n2k_enc_magnetic_variation(c->last_pgn[2], sid, wmm ? N2K_VAR_WMM2025 : N2K_VAR_MANUAL,
                               wmm ? n2k_days_since_1970(d->year, d->month, d->day) : (uint16_t)N2K_U16_NA, var_rad);
    for (unsigned k = 0; k < 3; k++) {
        c->have_last[k] = (uint8_t)(k < 2 || f->decl_known);
        if (send[k]) {
            send_single(app, output_priority[k], output_pgns[k], N2K_ADDR_GLOBAL, c->last_pgn[k]);
        }
    }
}

int app_can_take_reply(struct app *app, const char *buf, size_t len)
{
    struct app_can *c = &app->can;
    if (!c->enabled || c->reply_dst == APP_CAN_NO_ROUTE || !n2k_claim_ready(&c->claim)) {
        return 0;
    }
    while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r')) {
        len--;
    }
    uint8_t payload[2 + NMEA_MAX_SENTENCE];
    if (len > NMEA_MAX_SENTENCE) {
        len = NMEA_MAX_SENTENCE; /* replies are sentences: cannot happen */
    }
    uint16_t hdr = n2k_proprietary_header(app->cfg.can_mfr_code, N2K_INDUSTRY_MARINE);
    payload[0] = (uint8_t)hdr;
    payload[1] = (uint8_t)(hdr >> 8);
    memcpy(payload + 2, buf, len);
    send_fast(app, N2K_PGN_PROPRIETARY_FAST, (uint8_t)c->reply_dst, payload, len + 2u, &c->seq_reply);
    return 1;
}

void app_can_session_route(struct app *app, int on)
{
    struct app_can *c = &app->can;
    c->reply_dst = (on && c->session_active) ? c->session_dst : APP_CAN_NO_ROUTE;
    if (!on && app->cal.state != CAL_SESSION_COLLECTING && app->cal.state != CAL_SESSION_SOLVING) {
        c->session_active = 0;
    }
}

void app_can_info(struct app *app)
{
    struct app_can *c = &app->can;
    if (!c->enabled) {
        return; /* a board without CAN: INFO as before */
    }
    struct reply r;
    reply_begin(&r, "INFO");
    reply_field(&r, "CAN");
    static const char *const states[] = {"IDLE", "CLAIMING", "CLAIMED", "CANNOT_CLAIM"};
    reply_field(&r, states[c->claim.state & 3u]);
    reply_field_uint(&r, n2k_claim_source(&c->claim));
    reply_field(&r, "TX");
    reply_field_uint(&r, c->n.tx_frames);
    reply_field(&r, "RX");
    reply_field_uint(&r, c->n.rx_frames);
    reply_field(&r, "DROP");
    reply_field_uint(&r, c->n.tx_dropped);
    reply_send(app, &r);

    struct hal_can_status st;
    memset(&st, 0, sizeof st);
    if (app->hal->can_status) {
        app->hal->can_status(app->hal->ctx, &st);
    }
    reply_begin(&r, "INFO");
    reply_field(&r, "CANERR");
    reply_field(&r, "TEC");
    reply_field_uint(&r, st.tx_errors);
    reply_field(&r, "REC");
    reply_field_uint(&r, st.rx_errors);
    reply_field(&r, st.bus_off ? "BUS_OFF" : (st.error_passive ? "PASSIVE" : "ACTIVE"));
    reply_field(&r, "BOFF");
    reply_field_uint(&r, st.bus_off_events);
    reply_field(&r, "OVR");
    reply_field_uint(&r, st.rx_overruns);
    reply_send(app, &r);

    const struct n2k_fast_counters *fp = &c->fast_rx.n;
    reply_begin(&r, "INFO");
    reply_field(&r, "CANFP");
    reply_field(&r, "OK");
    reply_field_uint(&r, fp->completed);
    reply_field(&r, "DROP");
    reply_field_uint(&r, fp->out_of_order + fp->timeouts + fp->restarted + fp->malformed + fp->orphans + fp->no_slot);
    reply_send(app, &r);
}
