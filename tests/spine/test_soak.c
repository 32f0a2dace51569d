/*
 * Randomised soak of everything that comes from outside (seeded, repeatable): serial bytes
 * (random garbage, mutated and valid commands, split at random points), sensor samples
 * (including NaN, inf, zero and huge values), and parameter flash contents (random bytes
 * in every area before boot). Invariants: nothing crashes (run under ASan/UBSan too),
 * every byte the device sends is part of a valid NMEA sentence, and afterwards the device
 * still answers correctly.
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
static uint64_t rng_state = 0x9E3779B97F4A7C15ull;

static uint32_t rnd(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (uint32_t)(rng_state >> 16);
}

static uint32_t rnd_below(uint32_t n) { return rnd() % n; }

static unsigned long sentences_checked;

/* Every line sent so far is a valid sentence; then forget it. */
static void check_tx(void)
{
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    assert_true(board.tx_len < FAKE_BOARD_TX);
    int n = nmea_split_stream(board.tx, board.tx_len, lines, NMEA_CHECK_MAX_LINES);
    assert_true(n < NMEA_CHECK_MAX_LINES);
    for (int i = 0; i < n; i++) {
        const char *why = nmea_check_sentence(lines[i].s, lines[i].len);
        if (why) {
            print_error("invalid output \"%.*s\": %s\n", (int)lines[i].len, lines[i].s, why);
        }
        assert_null(why);
    }
    sentences_checked += (unsigned long)n;
    fake_board_tx_clear(&board);
}

static const char *const commands[] = {
    "$PMCL,SET,RATE,10", "$PMCL,SET,RATE,50", "$PMCL,SET,OUTPUT,HDG,HDT,HDM,XDR,HPR,RAW", "$PMCL,SET,OUTPUT,NONE",
    "$PMCL,SET,MOUNT,+Z,-X", "$PMCL,SET,MOUNT,17", "$PMCL,SET,BAUD,115200", "$PMCL,SET,BAUD,4800",
    "$PMCL,SET,DECL,-12.5", "$PMCL,SET,DECL,AUTO,45.5,-122.7,120,2026-12-12", "$PMCL,SET,DECL,OFF",
    "$PMCL,SET,DISTURB,5,3", "$PMCL,SET,FILTER,0.5", "$PMCL,GET,DECL", "$PMCL,GET,CAL", "$PMCL,INFO", "$PMCL,SAVE",
    "$PMCL,CAL,START,SPACE_POINTS", "$PMCL,CAL,START,SPACE_ROTATION", "$PMCL,CAL,START,PLANE_CIRCLE",
    "$PMCL,CAL,START,PLANE_POINTS", "$PMCL,CAL,POINT", "$PMCL,CAL,POINT,123.4", "$PMCL,CAL,END", "$PMCL,CAL,SAVE",
    "$PMCL,CAL,ABORT", "$PMCL,CAL,CLEAR", "$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,FACTORY,SET,MAG_GAIN,1.01,0.99,1",
    "$PMCL,FACTORY,GET,MAG_ALIGN", "$PMCL,FACTORY,RESET", "$PMCL,FACTORY,LOCK", "$PMCL,FACTORY,SAVE",
};
#define N_COMMANDS (sizeof commands / sizeof commands[0])

static const char *const numbers[] = {"1e38", "-1e38", "nan", "inf", "-0", "0", "99999999999", "1e-45", "",
                                      "+", "3.4e39", "-2147483649", "12abc"};

/* A command, mutated a little or a lot; or random bytes. */
static size_t make_line(char *buf, size_t cap)
{
    size_t n = 0;
    uint32_t kind = rnd_below(10);
    if (kind < 2) {
        n = rnd_below((uint32_t)cap);
        for (size_t i = 0; i < n; i++) {
            buf[i] = (char)rnd_below(256);
        }
        return n;
    }
    const char *c = commands[rnd_below(N_COMMANDS)];
    n = strlen(c);
    memcpy(buf, c, n);
    if (kind < 5) {
        /* Replace the last field by a hostile number. */
        char *comma = memrchr(buf, ',', n);
        const char *num = numbers[rnd_below(sizeof numbers / sizeof numbers[0])];
        if (comma && (size_t)(comma - buf) + 1 + strlen(num) < cap) {
            n = (size_t)(comma - buf) + 1;
            memcpy(buf + n, num, strlen(num));
            n += strlen(num);
        }
    } else if (kind < 8) {
        for (uint32_t m = rnd_below(4); m > 0 && n > 0; m--) {
            size_t at = rnd_below((uint32_t)n);
            switch (rnd_below(3)) {
            case 0: buf[at] = (char)(32 + rnd_below(95)); break;
            case 1: memmove(buf + at, buf + at + 1, n - at - 1); n--; break;
            default:
                if (n + 1 < cap) {
                    memmove(buf + at + 1, buf + at, n - at);
                    buf[at] = (char)(32 + rnd_below(95));
                    n++;
                }
            }
        }
    }
    if (rnd_below(3) == 0 && n + 3 < cap) {
        /* A checksum, right or wrong. */
        unsigned x = 0;
        for (size_t i = 1; i < n; i++) {
            x ^= (unsigned char)buf[i];
        }
        x ^= rnd_below(2) ? 0u : rnd_below(256);
        n += (size_t)snprintf(buf + n, cap - n, "*%02X", x & 0xFFu);
    }
    return n;
}

static float hostile_float(void)
{
    switch (rnd_below(12)) {
    case 0: return NAN;
    case 1: return INFINITY;
    case 2: return -INFINITY;
    case 3: return 0.0f;
    case 4: return 3.0e38f;
    case 5: return -1.0e-39f;
    default: return (float)((int32_t)rnd_below(200000) - 100000) * 0.001f;
    }
}

static uint64_t t_us;

static void push_samples(int n)
{
    for (int i = 0; i < n; i++) {
        struct hal_sample s = fake_sample(t_us, 20.0, 1.0, 43.0, 0.0, 0.01, 1.0);
        if (rnd_below(8) == 0) {
            s.mag_ut[rnd_below(3)] = hostile_float();
            s.acc_g[rnd_below(3)] = hostile_float();
            s.temp_c = hostile_float();
            s.flags = rnd_below(32);
        } else if (rnd_below(4) == 0) {
            for (int k = 0; k < 3; k++) {
                s.mag_ut[k] = (float)((int32_t)rnd_below(120) - 60);
                s.acc_g[k] = (float)((int32_t)rnd_below(200) - 100) * 0.01f;
            }
        }
        fake_board_push_sample(&board, &s);
        /* Mostly 50 Hz, sometimes a gap or a repeated time stamp. */
        uint32_t r = rnd_below(20);
        t_us += (r == 0) ? 5000000u : (r == 1 ? 0u : 20000u);
    }
}

static void test_soak_serial_and_samples(void **state)
{
    (void)state;
    fake_board_init(&board);
    app_init(&app, &board.hal);
    check_tx();
    t_us = 1000000u;
    char line[140];
    for (int iter = 0; iter < 20000; iter++) {
        size_t n = make_line(line, sizeof line - 2);
        if (rnd_below(4) != 0) {
            line[n++] = '\r';
            line[n++] = '\n';
        }
        /* Deliver in random pieces with main-loop passes (and samples) in between. */
        size_t off = 0;
        while (off < n) {
            size_t piece = 1 + rnd_below(16);
            if (piece > n - off) {
                piece = n - off;
            }
            fake_board_rx_bytes(&board, (const uint8_t *)line + off, piece);
            off += piece;
            if (rnd_below(3) == 0) {
                push_samples((int)rnd_below(6));
            }
            app_poll(&app);
        }
        check_tx();
    }
    print_message("  %lu sentences checked, %u lines, %u samples, %u sensor errors\n", sentences_checked,
                  (unsigned)app.counters.rx_lines, (unsigned)app.counters.samples, (unsigned)app.counters.sensor_errors);
    /* The soak really exercised the device: many replies and outputs. */
    assert_true(app.counters.rx_lines > 10000u && app.counters.samples > 10000u && sentences_checked > 20000u);
    /* Still a working device: a clean line and a command after all that. */
    fake_board_rx(&board, "\r\n$PMCL,SET,OUTPUT,HDG\r\n$PMCL,GET,OUTPUT\r\n");
    for (int i = 0; i < 4; i++) {
        app_poll(&app);
    }
    assert_non_null(strstr(board.tx, "$PMCL,ACK,GET,OUTPUT,HDG*"));
    check_tx();
}

/* Random bytes in the parameter flash: the device boots (with defaults where a record is
 * not valid), says so, and works. */
static void test_soak_flash_contents(void **state)
{
    (void)state;
    for (int round = 0; round < 300; round++) {
        fake_board_init(&board);
        if (round % 3 == 0) {
            /* Start from real records, then damage them. */
            app_init(&app, &board.hal);
            fake_board_rx(&board, "$PMCL,SET,RATE,5\r\n$PMCL,SAVE\r\n$PMCL,CAL,CLEAR\r\n");
            app_poll(&app);
        }
        uint32_t bytes = board.flash.nv.page_size * board.flash.nv.page_count;
        for (uint32_t k = rnd_below(64) + 1; k > 0; k--) {
            uint32_t at = rnd_below(bytes);
            board.flash.mem[at] = (rnd_below(2) == 0) ? (uint8_t)rnd_below(256) : (uint8_t)(board.flash.mem[at] ^ (1u << rnd_below(8)));
        }
        fake_board_tx_clear(&board);
        app_init(&app, &board.hal);
        assert_non_null(strstr(board.tx, "$PMCL,BOOT,"));
        t_us = 1000000u;
        push_samples(20);
        fake_board_rx(&board, "$PMCL,GET,RATE\r\n");
        for (int i = 0; i < 4; i++) {
            app_poll(&app);
        }
        assert_non_null(strstr(board.tx, "$PMCL,ACK,GET,RATE,"));
        check_tx();
    }
}

/* The reply to `line` is valid sentences and no ERR (such as REPLY_TOO_LONG). */
static void assert_acked(const char *line)
{
    fake_board_tx_clear(&board);
    fake_board_rx_line(&board, line);
    app_poll(&app);
    static struct nmea_line lines[8];
    int n = nmea_split_stream(board.tx, board.tx_len, lines, 8);
    assert_true(n >= 1);
    for (int i = 0; i < n; i++) {
        if (nmea_check_sentence(lines[i].s, lines[i].len) != NULL || strncmp(lines[i].s, "$PMCL,ERR,", 10) == 0) {
            print_error("%s -> %s\n", line, board.tx);
            fail();
        }
    }
    check_tx();
}

/* CRC-valid damage: real records of every kind with a few random bytes changed, stored with
 * a good CRC through the real store (what a firmware bug, a foreign tool or a fault that
 * lands before the CRC is computed leaves). The boot must load the record only if it is in
 * range, else say CORRUPT; either way the replies that print it are ACKs. Both outcomes
 * must occur, or the damage never reached the range checks. */
static void test_soak_crc_valid_records(void **state)
{
    (void)state;
    unsigned loaded = 0, corrupt = 0;
    for (int round = 0; round < 600; round++) {
        fake_board_init(&board);
        union {
            struct config c;
            struct onsite_record o;
            struct factory_record f;
            uint8_t b[sizeof(struct onsite_record) + sizeof(struct factory_record) + sizeof(struct config)];
        } rec;
        memset(&rec, 0, sizeof rec);
        enum param_area area;
        uint16_t kind, version;
        size_t len;
        const char *store;
        switch (round % 3) {
        case 0:
            config_defaults(&rec.c);
            if (rnd_below(2)) {
                rec.c.decl = (struct decl_config){DECL_AUTO, 6, 1, 0, 2026, 0, 5.1f, 55.7f, 12.6f, 0.0f, 50.7f, 70.5f};
            }
            area = PARAM_AREA_CONFIG, kind = CONFIG_RECORD_KIND, version = CONFIG_RECORD_VERSION;
            len = sizeof rec.c, store = ",CFG,";
            break;
        case 1:
            onsite_record_none(&rec.o);
            if (rnd_below(2)) {
                rec.o.mode = ONSITE_SPACE_POINTS;
                rec.o.params.c = vec3f(5.0f, -3.0f, 2.0f);
                rec.o.field_ut = 48.0f;
                rec.o.dip_deg = 62.0f;
                rec.o.predicted_error_deg = 0.4f;
                rec.o.points = 18;
            }
            area = PARAM_AREA_ONSITE, kind = ONSITE_RECORD_KIND, version = ONSITE_RECORD_VERSION;
            len = sizeof rec.o, store = ",CAL,";
            break;
        default:
            factory_record_nominal(&rec.f);
            area = PARAM_AREA_FACTORY, kind = FACTORY_RECORD_KIND, version = FACTORY_RECORD_VERSION;
            len = sizeof rec.f, store = ",FAC,";
            break;
        }
        for (uint32_t k = rnd_below(3) + 1; k > 0; k--) {
            uint32_t at = rnd_below((uint32_t)len);
            rec.b[at] = (rnd_below(2) == 0) ? (uint8_t)rnd_below(256) : (uint8_t)(rec.b[at] ^ (1u << rnd_below(8)));
        }
        assert_int_equal(param_store_save(&board.hal, area, kind, version, &rec, len), HAL_OK);
        fake_board_tx_clear(&board);
        app_init(&app, &board.hal);
        const char *st = strstr(board.tx, store);
        assert_non_null(st);
        st += strlen(store);
        if (strncmp(st, "OK", 2) == 0) {
            loaded++;
        } else {
            assert_true(strncmp(st, "CORRUPT", 7) == 0);
            corrupt++;
        }
        check_tx();
        assert_acked("$PMCL,GET,DECL");
        assert_acked("$PMCL,GET,CAL");
        assert_acked("$PMCL,GET,DISTURB");
        assert_acked("$PMCL,INFO");
        t_us = 1000000u;
        push_samples(20);
        for (int i = 0; i < 4; i++) {
            app_poll(&app);
        }
        check_tx();
    }
    print_message("CRC-valid damaged records: %u loaded, %u CORRUPT\n", loaded, corrupt);
    assert_true(loaded > 0);
    assert_true(corrupt > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_soak_serial_and_samples),
        cmocka_unit_test(test_soak_flash_contents),
        cmocka_unit_test(test_soak_crc_valid_records),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
