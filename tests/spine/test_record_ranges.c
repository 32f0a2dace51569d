/*
 * Issue 11 defect 2: a stored record with a valid CRC but a field out of range is external
 * garbage, not a configuration. Each case starts from a record the firmware itself would
 * write (checked to load OK), damages one field, stores it with a valid CRC through the real
 * parameter store, boots the real firmware and asserts: the banner says CORRUPT for that
 * store, the defaults are in use, and the replies that print the record's numbers are
 * normal sentences (no REPLY_TOO_LONG).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "fake_board.h"
#include "firmware/app.h"
#include "nmea_check.h"

static struct fake_board board;
static struct app app;

static const char *boot(void)
{
    board.sample_count = 0;
    board.rx_count = 0;
    fake_board_tx_clear(&board);
    app_init(&app, &board.hal);
    return board.tx;
}

static const char *cmd(const char *line)
{
    fake_board_tx_clear(&board);
    fake_board_rx_line(&board, line);
    app_poll(&app);
    return board.tx;
}

/* Every line of the reply is a well-formed sentence, and none is an error. */
static void assert_normal_reply(const char *line)
{
    const char *r = cmd(line);
    struct nmea_line lines[8];
    int n = nmea_split_stream(r, strlen(r), lines, 8);
    assert_true(n >= 1);
    for (int i = 0; i < n; i++) {
        const char *why = nmea_check_sentence(lines[i].s, lines[i].len);
        if (why || strncmp(lines[i].s, "$PMCL,ERR,", 10) == 0) {
            print_error("%s -> %s (%s)\n", line, r, why ? why : "an error");
            fail();
        }
    }
}

/* The reply is exactly "$<body>*hh\r\n", the checksum computed by the test's own XOR. */
static void assert_reply_body(const char *line, const char *body)
{
    char want[128];
    snprintf(want, sizeof want, "$%s*%02X\r\n", body, nmea_check_xor(body));
    assert_string_equal(cmd(line), want);
}

/* "CFG,OK" etc. in the banner. */
static void assert_banner(const char *banner, const char *store, const char *status)
{
    char want[32];
    snprintf(want, sizeof want, ",%s,%s", store, status);
    const char *p = strstr(banner, want);
    if (p == NULL || (p[strlen(want)] != ',' && p[strlen(want)] != '*')) {
        print_error("banner %s lacks %s\n", banner, want);
        fail();
    }
}

static void store(enum param_area area, uint16_t kind, uint16_t version, const void *rec, size_t len)
{
    assert_int_equal(param_store_save(&board.hal, area, kind, version, rec, len), HAL_OK);
}

/* ---- configuration ---- */

/* What the firmware writes after SET,DECL,AUTO,55.7,12.6,0,2026-06-01 (WMM values close to
 * the real ones at Copenhagen). */
static struct config auto_config(void)
{
    struct config c;
    config_defaults(&c);
    c.decl.mode = DECL_AUTO;
    c.decl.decl_deg = 5.1f;
    c.decl.lat_deg = 55.7f;
    c.decl.lon_deg = 12.6f;
    c.decl.alt_m = 0.0f;
    c.decl.year = 2026;
    c.decl.month = 6;
    c.decl.day = 1;
    c.decl.zone = 0;
    c.decl.field_ut = 50.7f;
    c.decl.dip_deg = 70.5f;
    return c;
}

static void config_case(const struct config *c, const char *want)
{
    fake_board_init(&board);
    store(PARAM_AREA_CONFIG, CONFIG_RECORD_KIND, CONFIG_RECORD_VERSION, c, sizeof *c);
    assert_banner(boot(), "CFG", want);
    assert_normal_reply("$PMCL,GET,DECL");
    assert_normal_reply("$PMCL,GET,DISTURB");
    assert_normal_reply("$PMCL,GET,FILTER");
    assert_normal_reply("$PMCL,INFO");
    if (strcmp(want, "CORRUPT") == 0) {
        assert_reply_body("$PMCL,GET,DECL", "PMCL,ACK,GET,DECL,OFF"); /* defaults */
    }
}

static void test_config_good_records_load(void **state)
{
    (void)state;
    struct config c = auto_config();
    config_case(&c, "OK");
    assert_reply_body("$PMCL,GET,DECL", "PMCL,ACK,GET,DECL,AUTO,5.10,70.50,50700,NORMAL");
    c.decl.mode = DECL_OFF; /* SET,DECL,OFF after AUTO keeps the AUTO inputs */
    c.decl.decl_deg = 0.0f;
    config_case(&c, "OK");
    config_defaults(&c);
    c.decl.mode = DECL_MANUAL;
    c.decl.decl_deg = -12.5f;
    config_case(&c, "OK");
    assert_reply_body("$PMCL,GET,DECL", "PMCL,ACK,GET,DECL,MANUAL,-12.50");
}

static void test_config_garbage_is_corrupt(void **state)
{
    (void)state;
    struct config c;
    /* NaN / inf in the WMM fields outside AUTO. */
    c = auto_config(); c.decl.mode = DECL_MANUAL; c.decl.field_ut = NAN; config_case(&c, "CORRUPT");
    c = auto_config(); c.decl.mode = DECL_MANUAL; c.decl.dip_deg = INFINITY; config_case(&c, "CORRUPT");
    c = auto_config(); c.decl.mode = DECL_OFF; c.decl.decl_deg = 0.0f; c.decl.field_ut = -INFINITY; config_case(&c, "CORRUPT");
    /* A finite but impossible field in AUTO (GET,DECL would print 31 digits). */
    c = auto_config(); c.decl.field_ut = 1e30f; config_case(&c, "CORRUPT");
    c = auto_config(); c.decl.field_ut = 0.5f; config_case(&c, "CORRUPT");
    c = auto_config(); c.decl.dip_deg = 91.0f; config_case(&c, "CORRUPT");
    c = auto_config(); c.decl.alt_m = 1e7f; config_case(&c, "CORRUPT");
    c = auto_config(); c.decl.zone = 3; config_case(&c, "CORRUPT");
    /* Dates that are not dates. */
    c = auto_config(); c.decl.month = 13; config_case(&c, "CORRUPT");
    c = auto_config(); c.decl.month = 0; config_case(&c, "CORRUPT");
    c = auto_config(); c.decl.month = 2; c.decl.day = 30; config_case(&c, "CORRUPT");
    c = auto_config(); c.decl.year = 2025; c.decl.month = 2; c.decl.day = 29; config_case(&c, "CORRUPT");
    c = auto_config(); c.decl.year = -32768; config_case(&c, "CORRUPT");
    c = auto_config(); c.decl.day = 0; config_case(&c, "CORRUPT");
    /* OFF with a declination, MANUAL with half an AUTO set, an unknown mode, reserved bits. */
    c = auto_config(); c.decl.mode = DECL_OFF; c.decl.decl_deg = 3.0f; config_case(&c, "CORRUPT");
    config_defaults(&c); c.decl.mode = DECL_MANUAL; c.decl.decl_deg = 2.0f; c.decl.month = 7; config_case(&c, "CORRUPT");
    config_defaults(&c); c.decl.mode = 3; config_case(&c, "CORRUPT");
    config_defaults(&c); c.decl.reserved = 1; config_case(&c, "CORRUPT");
    config_defaults(&c); c.decl.mode = DECL_MANUAL; c.decl.decl_deg = NAN; config_case(&c, "CORRUPT");
    /* The other fields. */
    config_defaults(&c); c.disturb_field_pct = NAN; config_case(&c, "CORRUPT");
    config_defaults(&c); c.filter_s = INFINITY; config_case(&c, "CORRUPT");
    config_defaults(&c); c.rate_hz = 0; config_case(&c, "CORRUPT");
    config_defaults(&c); c.baud = 12345; config_case(&c, "CORRUPT");
    config_defaults(&c); c.mount_index = 24; config_case(&c, "CORRUPT");
    config_defaults(&c); c.output_mask = 0xFFFF; config_case(&c, "CORRUPT");
}

/* ---- on-site calibration ---- */

static struct onsite_record space_record(void)
{
    struct onsite_record r;
    onsite_record_none(&r);
    r.mode = ONSITE_SPACE_POINTS;
    r.params.a = mat3f_identity();
    r.params.a.m[0][0] = 1.03f;
    r.params.a.m[0][1] = 0.02f;
    r.params.c = vec3f(5.0f, -3.0f, 2.0f);
    r.field_ut = 48.0f;
    r.dip_deg = 62.0f;
    r.predicted_error_deg = 0.4f;
    r.points = 18;
    return r;
}

static struct onsite_record plane_points_record(void)
{
    struct onsite_record r = space_record();
    r.mode = ONSITE_PLANE_POINTS;
    r.level_only = 1;
    r.has_deviation = 1;
    r.deviation_deg[0] = 0.5f;
    r.deviation_deg[1] = -1.2f;
    r.deviation_deg[3] = 0.3f;
    return r;
}

static void onsite_case(const struct onsite_record *r, const char *want)
{
    fake_board_init(&board);
    store(PARAM_AREA_ONSITE, ONSITE_RECORD_KIND, ONSITE_RECORD_VERSION, r, sizeof *r);
    assert_banner(boot(), "CAL", want);
    assert_normal_reply("$PMCL,GET,CAL");
    assert_normal_reply("$PMCL,INFO");
    if (strcmp(want, "CORRUPT") == 0) {
        assert_reply_body("$PMCL,GET,CAL", "PMCL,ACK,GET,CAL,NONE,0,0.00");
    }
}

static void test_onsite_good_records_load(void **state)
{
    (void)state;
    struct onsite_record r = space_record();
    onsite_case(&r, "OK");
    assert_reply_body("$PMCL,GET,CAL", "PMCL,ACK,GET,CAL,SPACE_POINTS,18,0.40");
    r = plane_points_record();
    onsite_case(&r, "OK");
    onsite_record_none(&r); /* CAL,CLEAR's record */
    onsite_case(&r, "OK");
}

static void test_onsite_garbage_is_corrupt(void **state)
{
    (void)state;
    struct onsite_record r;
    r = space_record(); r.predicted_error_deg = NAN; onsite_case(&r, "CORRUPT");
    r = space_record(); r.predicted_error_deg = 1e30f; onsite_case(&r, "CORRUPT");
    r = space_record(); r.predicted_error_deg = -1.0f; onsite_case(&r, "CORRUPT");
    r = space_record(); r.points = 0xFFFFFFFFu; onsite_case(&r, "CORRUPT");
    r = space_record(); r.field_ut = INFINITY; onsite_case(&r, "CORRUPT");
    r = space_record(); r.dip_deg = NAN; onsite_case(&r, "CORRUPT");
    r = space_record(); r.params.c.x = NAN; onsite_case(&r, "CORRUPT");
    r = space_record(); r.params.a.m[2][1] = 1e6f; onsite_case(&r, "CORRUPT"); /* det alone is fine */
    r = space_record(); r.params.a.m[0][0] = 1e3f; r.params.a.m[1][1] = 1e-3f; onsite_case(&r, "CORRUPT");
    r = space_record(); r.mode = 5; onsite_case(&r, "CORRUPT");
    r = space_record(); r.level_only = 1; onsite_case(&r, "CORRUPT");
    r = space_record(); r.has_deviation = 1; r.deviation_deg[0] = 1.0f; onsite_case(&r, "CORRUPT");
    r = space_record(); r.deviation_deg[2] = 3.0f; onsite_case(&r, "CORRUPT"); /* no curve but numbers */
    r = space_record(); r.rotation_observed = 2; onsite_case(&r, "CORRUPT");
    r = plane_points_record(); r.level_only = 0; onsite_case(&r, "CORRUPT");
    r = plane_points_record(); r.deviation_deg[4] = NAN; onsite_case(&r, "CORRUPT");
    r = plane_points_record(); r.has_deviation = 7; onsite_case(&r, "CORRUPT");
    /* Mode NONE with anything but the identity and zeros. */
    onsite_record_none(&r); r.params.a.m[0][0] = 1.5f; onsite_case(&r, "CORRUPT");
    onsite_record_none(&r); r.params.c.z = 10.0f; onsite_case(&r, "CORRUPT");
    onsite_record_none(&r); r.points = 12; onsite_case(&r, "CORRUPT");
    onsite_record_none(&r); r.predicted_error_deg = 1e30f; onsite_case(&r, "CORRUPT");
    onsite_record_none(&r); r.field_ut = 48.0f; onsite_case(&r, "CORRUPT");
}

/* ---- factory ---- */

static void factory_case(const struct factory_record *r, const char *want)
{
    fake_board_init(&board);
    store(PARAM_AREA_FACTORY, FACTORY_RECORD_KIND, FACTORY_RECORD_VERSION, r, sizeof *r);
    assert_banner(boot(), "FAC", want);
    assert_normal_reply("$PMCL,INFO");
}

static void test_factory_records(void **state)
{
    (void)state;
    struct factory_record r;
    factory_record_nominal(&r);
    r.params.mag.gain = vec3f(1.1f, 0.9f, 1.05f);
    factory_case(&r, "OK");
    struct factory_record good = r;
    r = good; r.params.mag.gain.y = NAN; factory_case(&r, "CORRUPT");
    r = good; r.params.acc.offset.z = 1e30f; factory_case(&r, "CORRUPT");
    r = good; r.params.mag_to_acc.m[0][0] = 2.0f; factory_case(&r, "CORRUPT");
    r = good; memcpy(r.unlock_code, "A B", 4); factory_case(&r, "CORRUPT");
    r = good; r.unlock_code[0] = '\0'; factory_case(&r, "CORRUPT");
    r = good; memset(r.unlock_code, 'X', sizeof r.unlock_code); factory_case(&r, "CORRUPT"); /* no NUL */
    r = good; r.unlock_code[10] = 'Q'; factory_case(&r, "CORRUPT"); /* stray byte after the NUL */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_good_records_load),
        cmocka_unit_test(test_config_garbage_is_corrupt),
        cmocka_unit_test(test_onsite_good_records_load),
        cmocka_unit_test(test_onsite_garbage_is_corrupt),
        cmocka_unit_test(test_factory_records),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
