/*
 * Fuzz target "cal_session": calibration sessions fed arbitrary samples and commands
 * through the main loop. The input is a program of one-byte operations:
 *   0x00-0x3F  a command: START in each mode, POINT (with or without a reference), END,
 *              SAVE, ABORT, CLEAR, GET,CAL (op % 12);
 *   0x40-0x7F  a raw sample: the next 28 bytes are 7 floats as bits (mag xyz, acc xyz,
 *              temperature — NaN, inf, denormals, huge), the next byte the HAL flags;
 *   0x80-0xFF  a hold: the next 3 bytes a yaw/pitch/roll, the op's low bits a count of
 *              ideal-ish samples at that attitude (so the fuzzer reaches real solves).
 * Asserts: every sentence valid and at most 82 characters; the device answers at the end.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "firmware/app.h"
#include "fuzz_check.h"

static struct fake_board board;
static struct app app;
static uint64_t t_us;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void command(const char *line)
{
    fake_board_rx_line(&board, line);
    app_poll(&app);
    fuzz_check_tx(&board);
}

static void sample(const struct hal_sample *s)
{
    fake_board_push_sample(&board, s);
    app_poll(&app);
    fuzz_check_tx(&board);
}

static void hold(uint8_t yaw_b, uint8_t pitch_b, uint8_t roll_b, int n)
{
    const double d2r = 0.017453292519943295;
    double yaw = yaw_b * (360.0 / 256.0) * d2r, pitch = (pitch_b * (180.0 / 256.0) - 90.0) * d2r;
    double roll = roll_b * (360.0 / 256.0) * d2r;
    double cy = cos(yaw), sy = sin(yaw), cp = cos(pitch), sp = sin(pitch), cr = cos(roll), sr = sin(roll);
    double r[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                      {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                      {-sp, cp * sr, cp * cr}};
    const double w_mag[3] = {20.0, 0.0, 44.0}, hard[3] = {10.0, -5.0, 3.0};
    double m[3], a[3];
    for (int i = 0; i < 3; i++) {
        m[i] = hard[i];
        a[i] = r[2][i];
        for (int k = 0; k < 3; k++) {
            m[i] += r[k][i] * w_mag[k];
        }
    }
    for (int i = 0; i < n; i++) {
        struct hal_sample s = fake_sample(t_us, m[0], m[1], m[2], a[0], a[1], a[2]);
        t_us += 20000u;
        sample(&s);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const commands[12] = {
        "$PMCL,CAL,START,SPACE_POINTS", "$PMCL,CAL,START,SPACE_ROTATION", "$PMCL,CAL,START,PLANE_CIRCLE",
        "$PMCL,CAL,START,PLANE_POINTS", "$PMCL,CAL,POINT", "$PMCL,CAL,POINT,123.4", "$PMCL,CAL,END",
        "$PMCL,CAL,SAVE", "$PMCL,CAL,ABORT", "$PMCL,CAL,CLEAR", "$PMCL,GET,CAL", "$PMCL,INFO"};
    fake_board_init(&board);
    app_init(&app, &board.hal);
    fuzz_check_tx(&board);
    t_us = 1000000u;
    size_t i = 0;
    while (i < size) {
        uint8_t op = data[i++];
        if (op < 0x40u) {
            command(commands[op % 12u]);
        } else if (op < 0x80u) {
            if (size - i < 29u) {
                break;
            }
            struct hal_sample s;
            memset(&s, 0, sizeof s);
            float v[7];
            memcpy(v, data + i, sizeof v);
            i += sizeof v;
            memcpy(s.mag_ut, v, sizeof s.mag_ut);
            memcpy(s.acc_g, v + 3, sizeof s.acc_g);
            s.temp_c = v[6];
            s.flags = data[i++];
            s.t_us = t_us;
            t_us += 20000u;
            sample(&s);
        } else {
            if (size - i < 3u) {
                break;
            }
            hold(data[i], data[i + 1u], data[i + 2u], 1 + (op & 0x3F));
            i += 3u;
        }
    }
    command("$PMCL,GET,RATE");
    return 0;
}
