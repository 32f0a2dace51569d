/*
 * vm_compass.c — compass-linux against the VM's devices: the sensor chips emulated in
 * i2c-stub with their data-ready lines on gpio-sim (vm_chips.c), its serial port on a pipe
 * (`--serial -`), its CAN port on vcan0. Every expected value is worked out here from the
 * attitude the registers were filled for (vm_attitude.c), not from the program.
 */
#include "vm_attitude.h"
#include "vm_check.h"
#include "vm_chips.h"
#include "vm_io.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#define PARAMS_PATH "/data/params.bin"
#define PARAMS_BYTES 16384 /* the board's parameter flash: 16 KiB */
#define SAMPLE_PERIOD_US 20000u /* 50 Hz, the magnetometer's continuous rate */
#define RAD2DEG (180.0 / M_PI)

static const struct vm_env *env;
static struct vm_dut dut;
static int can_fd = -1;

static size_t boot_cursor; /* serial lines before the latest start */

static int start_dut(void)
{
    boot_cursor = vm_io_line_count();
    char *argv[] = {(char *)env->compass_linux, "--serial", "-", "--i2c", (char *)env->i2c_dev,
                    "--gpiochip", (char *)env->gpiochip, "--mag-drdy", "0", "--acc-drdy", "1",
                    "--can", (char *)env->can_if, "--params", PARAMS_PATH, NULL};
    if (vm_dut_start(&dut, argv) != 0) {
        return -1;
    }
    vm_io_attach(can_fd, &dut);
    return 0;
}

static void set_attitude(double heading, double pitch, double roll, int iron)
{
    struct vm_attitude a = {heading, pitch, roll};
    double m[3], g[3];
    vm_attitude_body(&a, iron, m, g);
    vm_chips_set(m, g);
}

static double field_num(const char *s, int n)
{
    char f[32];
    return vm_nmea_field(s, n, f, sizeof f) && f[0] ? atof(f) : (double)NAN;
}

/* Over window_s from now: the largest deviation of HDG's heading from want and of XDR's
 * pitch/roll from theirs, and the number of sentences with a bad checksum. */
struct serial_window {
    int hdg, xdr, bad_sum;
    double max_dh, max_dp, max_dr;
    size_t first, end; /* the lines looked at */
};

/* On a failure: the sentences it was judged on, for the log. */
static void print_window(const struct serial_window *w)
{
    int shown = 0;
    for (size_t i = w->first; i < w->end && shown < 12; i++) {
        const char *s = vm_io_line(i);
        if (strncmp(s, "$HCHDG", 6) == 0 || strncmp(s, "$HCXDR", 6) == 0 || strncmp(s, "$PMCL", 5) == 0) {
            printf("  serial: %s\n", s);
            shown++;
        }
    }
}

static struct serial_window watch_serial(double window_s, double want_h, double want_p, double want_r)
{
    struct serial_window w = {0};
    size_t cur = vm_io_line_count();
    vm_io_pump(window_s);
    w.first = cur;
    w.end = vm_io_line_count();
    for (; cur < vm_io_line_count(); cur++) {
        const char *s = vm_io_line(cur);
        if (s[0] != '$') {
            continue;
        }
        if (!vm_nmea_checksum_ok(s)) {
            w.bad_sum++;
            continue;
        }
        if (strncmp(s, "$HCHDG,", 7) == 0) {
            double d = fabs(vm_heading_diff_deg(field_num(s, 1), want_h));
            d = isnan(d) ? 999.0 : d; /* an empty heading field */
            w.max_dh = w.hdg++ == 0 || d > w.max_dh ? d : w.max_dh;
        } else if (strncmp(s, "$HCXDR,", 7) == 0) {
            double dp = fabs(field_num(s, 2) - want_p), dr = fabs(field_num(s, 6) - want_r);
            dp = isnan(dp) ? 999.0 : dp;
            dr = isnan(dr) ? 999.0 : dr;
            w.max_dp = w.xdr == 0 || dp > w.max_dp ? dp : w.max_dp;
            w.max_dr = w.xdr == 0 || dr > w.max_dr ? dr : w.max_dr;
            w.xdr++;
        }
    }
    return w;
}

/* PGN 127250 / 127257 frames from the device since frame index `from`. */
struct can_window {
    int heading_frames, attitude_frames, bad_ref;
    double max_dh, max_dp, max_dr;
};

static int16_t s16(const uint8_t *b)
{
    return (int16_t)(uint16_t)(b[0] | (b[1] << 8));
}

static struct can_window watch_can(size_t from, double want_h, double want_p, double want_r)
{
    struct can_window w = {0};
    for (size_t i = from; i < vm_io_frame_count(); i++) {
        const struct vm_frame *f = vm_io_frame(i);
        if ((f->id & 0xFFu) != VM_DEVICE_ADDR || f->len != 8) {
            continue;
        }
        uint32_t pgn = vm_n2k_pgn(f->id);
        if (pgn == 127250u && (f->id >> 26) == 2u) {
            uint16_t u = (uint16_t)(f->data[1] | (f->data[2] << 8));
            double d = u == 0xFFFFu ? 999.0 : fabs(vm_heading_diff_deg((double)u * 1e-4 * RAD2DEG, want_h));
            w.max_dh = w.heading_frames++ == 0 || d > w.max_dh ? d : w.max_dh;
            w.bad_ref += (f->data[7] & 3u) != 1u; /* 1 = magnetic */
        } else if (pgn == 127257u && (f->id >> 26) == 3u) {
            double dp = fabs((double)s16(&f->data[3]) * 1e-4 * RAD2DEG - want_p);
            double dr = fabs((double)s16(&f->data[5]) * 1e-4 * RAD2DEG - want_r);
            w.max_dp = w.attitude_frames == 0 || dp > w.max_dp ? dp : w.max_dp;
            w.max_dr = w.attitude_frames == 0 || dr > w.max_dr ? dr : w.max_dr;
            w.attitude_frames++;
        }
    }
    return w;
}

/* Holds an attitude, lets the output settle, then checks serial and CAN against it. */
static void check_attitude(const char *name, double h, double p, double r, int iron, double tol_h, double tol_pr)
{
    set_attitude(h, p, r, iron);
    vm_io_pump(3.0); /* the estimator's 2 s window and the 10 Hz output interval */
    size_t from = vm_io_frame_count();
    struct serial_window s = watch_serial(2.2, h, p, r);
    struct can_window c = watch_can(from, h, p, r);
    if (s.max_dh > tol_h || s.max_dp > tol_pr || s.max_dr > tol_pr) {
        print_window(&s);
    }
    vm_report(s.hdg >= 10 && s.max_dh <= tol_h && s.bad_sum == 0, name,
              "serial: %d HDG, max |heading - %.1f| = %.3f deg (tol %.2f), %d bad checksums", s.hdg, h, s.max_dh,
              tol_h, s.bad_sum);
    vm_report(s.xdr >= 10 && s.max_dp <= tol_pr && s.max_dr <= tol_pr, name,
              "serial: %d XDR, max |pitch - %.1f| = %.3f, max |roll - %.1f| = %.3f deg (tol %.2f)", s.xdr, p,
              s.max_dp, r, s.max_dr, tol_pr);
    vm_report(c.heading_frames >= 10 && c.max_dh <= tol_h + 0.01 && c.bad_ref == 0 && c.attitude_frames >= 1 &&
                  c.max_dp <= tol_pr + 0.01 && c.max_dr <= tol_pr + 0.01,
              name, "CAN: %d PGN 127250, max |heading err| %.3f deg, %d not magnetic; %d PGN 127257, pitch %.3f roll %.3f",
              c.heading_frames, c.max_dh, c.bad_ref, c.attitude_frames, c.max_dp, c.max_dr);
}

/* The boot sentence; NULL after timeout. */
static const char *wait_boot(void)
{
    return vm_io_wait_line(&boot_cursor, "$PMCL,BOOT,", 20.0);
}

static const char *serial_command(const char *body, const char *reply_prefix, double timeout_s)
{
    size_t cur = vm_io_line_count();
    if (vm_dut_send(&dut, body) != 0) {
        return NULL;
    }
    return vm_io_wait_line(&cur, reply_prefix, timeout_s);
}

static size_t reply_cursor;

static const char *can_command(const char *text, const char *reply_prefix, double timeout_s)
{
    if (vm_io_can_command(text) != 0) {
        return NULL;
    }
    return vm_io_wait_reply(&reply_cursor, reply_prefix, timeout_s);
}

static void check_address_claim(size_t from)
{
    int claims = 0, name_ok = 0;
    uint64_t name = 0;
    for (size_t i = from; i < vm_io_frame_count(); i++) {
        const struct vm_frame *f = vm_io_frame(i);
        if (vm_n2k_pgn(f->id) == 60928u && (f->id & 0xFFu) == VM_DEVICE_ADDR && ((f->id >> 8) & 0xFFu) == 0xFFu &&
            f->len == 8) {
            name = 0;
            for (int b = 7; b >= 0; b--) {
                name = (name << 8) | f->data[b];
            }
            claims++;
            /* ISO NAME: function bits 40-47, class 49-55, industry 60-62, AAC bit 63,
             * manufacturer 21-31. */
            name_ok = ((name >> 40) & 0xFFu) == 140u && ((name >> 49) & 0x7Fu) == 60u && ((name >> 60) & 7u) == 4u &&
                      (name >> 63) == 1u && ((name >> 21) & 0x7FFu) == 2046u;
        }
    }
    vm_report(claims >= 1 && name_ok, "can.address_claim",
              "%d claims of 0x%02X (PGN 60928), NAME %016llX: function %u class %u industry %u mfr %u", claims,
              VM_DEVICE_ADDR, (unsigned long long)name, (unsigned)((name >> 40) & 0xFFu),
              (unsigned)((name >> 49) & 0x7Fu), (unsigned)((name >> 60) & 7u), (unsigned)((name >> 21) & 0x7FFu));
}

static void check_can_commands(void)
{
    size_t serial_from = vm_io_line_count();
    const char *r = can_command("PMCL,GET,RATE", "$PMCL,", 5.0);
    vm_report(r && strncmp(r, "$PMCL,ACK,GET,RATE,10", 21) == 0 && vm_nmea_checksum_ok(r), "can.command.get",
              "GET,RATE over PGN 126720 answered %s", r ? r : "(nothing)");
    r = can_command("$PMCL,BOGUS", "$PMCL,", 5.0);
    vm_report(r && strncmp(r, "$PMCL,ERR,2,", 12) == 0, "can.command.unknown", "BOGUS answered %s",
              r ? r : "(nothing)");
    int leaked = 0;
    for (size_t i = serial_from; i < vm_io_line_count(); i++) {
        leaked += strncmp(vm_io_line(i), "$PMCL,ACK,GET,RATE", 18) == 0 || strncmp(vm_io_line(i), "$PMCL,ERR", 9) == 0;
    }
    vm_report(leaked == 0, "can.command.reply_route", "%d CAN replies also on the serial port (want 0)", leaked);

    /* ISO Request for the address claim, addressed to the device. */
    size_t from = vm_io_frame_count();
    struct can_frame req = {.can_id = CAN_EFF_FLAG | (6u << 26) | ((0xEA00u | VM_DEVICE_ADDR) << 8) | VM_TESTER_ADDR,
                            .len = 3,
                            .data = {0x00, 0xEE, 0x00}};
    int sent = vm_io_can_send(&req) == 0;
    vm_io_pump(1.0);
    int answered = 0;
    for (size_t i = from; i < vm_io_frame_count(); i++) {
        const struct vm_frame *f = vm_io_frame(i);
        answered += vm_n2k_pgn(f->id) == 60928u && (f->id & 0xFFu) == VM_DEVICE_ADDR;
    }
    vm_report(sent && answered >= 1, "can.iso_request", "request for PGN 60928 answered by %d claim(s)", answered);
}

static int heading_frames_since(size_t from)
{
    int n = 0;
    for (size_t i = from; i < vm_io_frame_count(); i++) {
        const struct vm_frame *f = vm_io_frame(i);
        n += vm_n2k_pgn(f->id) == 127250u && (f->id & 0xFFu) == VM_DEVICE_ADDR;
    }
    return n;
}

/* The CAN status the device reports: INFO's CANERR sentence, read over serial. */
static const char *can_status_line(void)
{
    return serial_command("PMCL,INFO", "$PMCL,INFO,CANERR,", 5.0);
}

/* Error frames as a CAN controller driver reports them (SocketCAN error classes), and the
 * interface going down and up: counted, reported, and the node carries on. */
static void check_can_faults(void)
{
    struct can_frame busoff = {.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_CNT, .len = 8};
    busoff.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
    busoff.data[6] = 200; /* TEC */
    busoff.data[7] = 96;  /* REC */
    int sent = vm_io_can_send(&busoff) == 0;
    vm_io_pump(0.3);
    const char *st = can_status_line();
    vm_report(sent && st && strncmp(st, "$PMCL,INFO,CANERR,TEC,200,REC,96,BUS_OFF,BOFF,1,", 48) == 0,
              "can.error.bus_off", "bus-off error frame (TEC 200, REC 96) %s: %s", sent ? "sent" : "NOT sent",
              st ? st : "(no INFO,CANERR)");
    struct can_frame restarted = {.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED | CAN_ERR_CNT, .len = 8};
    sent = vm_io_can_send(&restarted) == 0;
    vm_io_pump(0.3);
    st = can_status_line();
    vm_report(sent && st && strncmp(st, "$PMCL,INFO,CANERR,TEC,0,REC,0,ACTIVE,BOFF,1,", 44) == 0,
              "can.error.restarted", "controller-restarted error frame: %s", st ? st : "(no INFO,CANERR)");

    /* vcan0 down for 1.5 s, then up: the periodic PGNs must come back. */
    int down = system("ip link set vcan0 down") == 0;
    vm_io_pump(1.5);
    int up = system("ip link set vcan0 up") == 0;
    size_t from = vm_io_frame_count();
    vm_io_pump(5.0);
    int resumed = heading_frames_since(from);
    vm_report(down && up && resumed >= 10, "can.link_down_up", "%s down 1.5 s and up again: %d PGN 127250 in the 5 s after",
              env->can_if, resumed);
}

/* Calibration over CAN with a soft- and hard-iron carrier. */
static const struct vm_attitude k_cal_points[] = {
    {0, 0, 0},     {90, 0, 0},     {180, 0, 0},    {270, 0, 0},    {45, 40, 0},     {135, -40, 0},  {225, 40, 30},
    {315, -40, -30}, {0, 0, 90},   {90, 0, -90},   {180, 0, 180},  {270, 20, 150}, {60, -60, 45}, {240, 60, -45},
};

static int calibrate_over_can(void)
{
    const char *r = can_command("PMCL,CAL,START,SPACE_POINTS", "$PMCL,", 5.0);
    if (!r || strncmp(r, "$PMCL,ACK,CAL,START,SPACE_POINTS", 32) != 0) {
        vm_report(0, "cal.start", "CAL,START over CAN answered %s", r ? r : "(nothing)");
        return -1;
    }
    int taken = 0;
    unsigned n = (unsigned)(sizeof k_cal_points / sizeof k_cal_points[0]);
    for (unsigned i = 0; i < n; i++) {
        const struct vm_attitude *a = &k_cal_points[i];
        set_attitude(a->heading_deg, a->pitch_deg, a->roll_deg, 1);
        vm_io_pump(0.3);
        r = can_command("PMCL,CAL,POINT", "$PMCL,", 5.0);
        if (r && strncmp(r, "$PMCL,ACK,CAL,POINT", 19) == 0) {
            r = vm_io_wait_reply(&reply_cursor, "$PMCL,", 8.0);
        }
        if (r && strncmp(r, "$PMCL,CAL,POINT,", 16) == 0) {
            taken++;
        } else {
            printf("cal point %u (%.0f,%.0f,%.0f): %s\n", i, a->heading_deg, a->pitch_deg, a->roll_deg,
                   r ? r : "(nothing)");
        }
    }
    vm_report(taken == (int)n, "cal.points", "%d of %u points captured over CAN", taken, n);
    r = can_command("PMCL,CAL,END", "$PMCL,CAL,RESULT,", 30.0);
    vm_report(r && strncmp(r, "$PMCL,CAL,RESULT,OK,", 20) == 0, "cal.result", "%s", r ? r : "(no RESULT)");
    if (!r || strncmp(r, "$PMCL,CAL,RESULT,OK,", 20) != 0) {
        return -1;
    }
    /* SPACE_POINTS then reports the accelerometer's share: the emulated ADXL355 has no
     * offset, so the estimate is OK and near zero (docs/protocol.md CAL,ACC). */
    r = vm_io_wait_reply(&reply_cursor, "$PMCL,CAL,ACC,", 5.0);
    float ax = 99.0f, ay = 99.0f, az = 99.0f;
    int acc_ok = r && sscanf(r, "$PMCL,CAL,ACC,OK,%f,%f,%f", &ax, &ay, &az) == 3 && fabsf(ax) < 0.3f &&
                 fabsf(ay) < 0.3f && fabsf(az) < 0.3f;
    vm_report(acc_ok, "cal.acc_offset", "%s", r ? r : "(no CAL,ACC)");
    /* Back to level before SAVE: the new correction restarts the attitude estimator, and
     * a step soon after that restart is averaged in over seconds (see docs/testing.md). */
    set_attitude(120.0, 0.0, 0.0, 1);
    vm_io_pump(3.0);
    r = can_command("PMCL,CAL,SAVE", "$PMCL,", 10.0);
    vm_report(r && strncmp(r, "$PMCL,ACK,CAL,SAVE", 18) == 0, "cal.save", "CAL,SAVE over CAN answered %s",
              r ? r : "(nothing)");
    return 0;
}

static long read_file(const char *path, unsigned char **out)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        *out = NULL;
        return -1;
    }
    unsigned char *buf = malloc(1u << 20);
    size_t n = buf ? fread(buf, 1, 1u << 20, f) : 0;
    fclose(f);
    *out = buf;
    return (long)n;
}

static int rate_now(void)
{
    const char *r = serial_command("PMCL,GET,RATE", "$PMCL,ACK,GET,RATE,", 5.0);
    return r ? atoi(r + 19) : -1;
}

/* SET,RATE,10 stored: the "old" record of the kill tests. */
static int store_rate_10(void)
{
    return serial_command("PMCL,SET,RATE,10", "$PMCL,ACK,SET,RATE", 5.0) &&
                   serial_command("PMCL,SAVE", "$PMCL,ACK,SAVE", 10.0)
               ? 0
               : -1;
}

static int restart(void)
{
    vm_chips_power_on(); /* a power cycle: the chips come back in their reset state */
    if (start_dut() != 0) {
        return -1;
    }
    return 0;
}

/* kill -9 at several moments after SAVE was sent; every restart must find the old record
 * (rate 10, the same file) or the new one (rate 5). */
static void check_kill_during_save(void)
{
    static const unsigned delays_us[] = {0, 200, 500, 1000, 2000, 5000, 20000, 100000};
    int olds = 0, news = 0, bad = 0, whole = 1;
    if (store_rate_10() != 0) {
        vm_report(0, "params.kill9", "could not store the initial record");
        return;
    }
    for (unsigned i = 0; i < sizeof delays_us / sizeof delays_us[0]; i++) {
        unsigned char *old = NULL, *now = NULL;
        long old_n = read_file(PARAMS_PATH, &old);
        if (!serial_command("PMCL,SET,RATE,5", "$PMCL,ACK,SET,RATE", 5.0)) {
            bad++;
            free(old);
            break;
        }
        vm_dut_send(&dut, "PMCL,SAVE");
        if (delays_us[i]) {
            usleep(delays_us[i]);
        }
        int status = vm_dut_stop(&dut, SIGKILL, 5.0);
        int killed = status != -1 && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
        long now_n = read_file(PARAMS_PATH, &now);
        int same_as_old = old_n >= 0 && now_n == old_n && memcmp(old, now, (size_t)old_n) == 0;
        /* Every erase and program of the emulated flash replaces the whole 16 KiB image
         * (the board's parameter area); a torn write would show as another size. */
        whole &= now_n == PARAMS_BYTES;
        free(old);
        free(now);
        if (restart() != 0) {
            bad++;
            break;
        }
        const char *boot = wait_boot();
        int cfg_ok = boot && strstr(boot, ",CFG,OK,") && strstr(boot, ",CAL,OK,");
        int rate = rate_now();
        /* Old record: rate 10 and the file exactly as before (compass-linux replaces the
         * file once for a whole SAVE). New record: rate 5 and a changed file. Anything
         * else — an old rate from a changed file, another rate, a CORRUPT boot — fails. */
        int verdict_old = rate == 10 && same_as_old;
        int verdict_new = rate == 5 && !same_as_old;
        printf("kill -9 %u us after SAVE: killed=%d boot=%s rate=%d file %s (%ld bytes)\n", delays_us[i], killed,
               boot ? boot : "(none)", rate, same_as_old ? "unchanged" : "changed", now_n);
        if (!killed || !cfg_ok || !(verdict_old || verdict_new)) {
            bad++;
        } else if (verdict_old) {
            olds++;
        } else {
            news++;
            if (store_rate_10() != 0) {
                bad++;
                break;
            }
        }
    }
    vm_report(bad == 0 && whole && olds + news == (int)(sizeof delays_us / sizeof delays_us[0]), "params.kill9",
              "%d kills during SAVE: %d restarts found the old record (file unchanged), %d the new one, %d neither; "
              "file always %u bytes: %d",
              olds + news + bad, olds, news, bad, PARAMS_BYTES, whole);
}

void vm_compass(const struct vm_env *e)
{
    env = e;
    can_fd = vm_can_open(env->can_if);
    if (can_fd < 0) {
        vm_report(0, "compass.setup", "CAN socket on %s", env->can_if);
        return;
    }
    vm_io_attach(can_fd, NULL);
    set_attitude(30.0, 0.0, 0.0, 0);
    if (vm_chips_start(env, SAMPLE_PERIOD_US) != 0) {
        vm_report(0, "compass.setup", "chip emulation did not start");
        return;
    }
    unlink(PARAMS_PATH);
    if (start_dut() != 0) {
        vm_report(0, "compass.start", "cannot run %s", env->compass_linux);
        vm_chips_stop();
        return;
    }
    const char *boot = wait_boot();
    vm_report(boot && strstr(boot, "ST,MAG:PASS;ACC:PASS"), "compass.boot", "%s", boot ? boot : "(no BOOT sentence)");
    struct vm_chips_stats cs = vm_chips_stats();
    vm_report(cs.mag_set >= 2 && cs.mag_reset >= 1 && cs.mag_selftest >= 1 && cs.acc_resets >= 1 &&
                  cs.acc_selftest >= 1,
              "compass.driver_boot",
              "drivers over i2c-dev: MMC5983MA SET %llu RESET %llu self-test %llu, ADXL355 reset %llu self-test %llu",
              (unsigned long long)cs.mag_set, (unsigned long long)cs.mag_reset, (unsigned long long)cs.mag_selftest,
              (unsigned long long)cs.acc_resets, (unsigned long long)cs.acc_selftest);
    if (!boot) {
        vm_dut_stop(&dut, SIGKILL, 2.0);
        vm_chips_stop();
        return;
    }
    vm_io_pump(1.0);
    check_address_claim(0);
    check_attitude("heading.level", 30.0, 0.0, 0.0, 0, 0.1, 0.1);
    check_attitude("heading.tilted", 200.0, 12.0, -18.0, 0, 0.2, 0.2);
    check_can_commands();
    check_can_faults();

    /* The iron: uncalibrated the heading must be clearly off, calibrated back to truth. */
    set_attitude(120.0, 0.0, 0.0, 1);
    vm_io_pump(3.0);
    struct serial_window before = watch_serial(1.2, 120.0, 0.0, 0.0);
    vm_report(before.hdg > 0 && before.max_dh > 10.0, "cal.iron_visible",
              "with the carrier's iron, before calibration: heading off by up to %.2f deg", before.max_dh);
    if (calibrate_over_can() == 0) {
        check_attitude("cal.heading.level", 120.0, 0.0, 0.0, 1, 0.3, 0.2);

        check_attitude("cal.heading.tilted", 200.0, 12.0, -18.0, 1, 0.5, 0.3);
        check_attitude("cal.heading.tilted2", 75.0, -25.0, 30.0, 1, 0.5, 0.3);
    }
    check_kill_during_save();

    int status = vm_dut_stop(&dut, SIGTERM, 5.0);
    vm_report(status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0, "compass.sigterm",
              "SIGTERM: exit status %d", status == -1 ? -1 : WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
    vm_chips_stop();
    cs = vm_chips_stats();
    size_t from_dev = 0;
    for (size_t i = 0; i < vm_io_frame_count(); i++) {
        from_dev += (vm_io_frame(i)->id & 0xFFu) == VM_DEVICE_ADDR;
    }
    printf("VMTEST coverage: CAN frames from the device %zu, to it %llu; GPIO edges %llu; samples %llu; "
           "I2C transactions of the emulation %llu (%llu failed); serial lines %zu\n",
           from_dev, (unsigned long long)vm_io_frames_sent(), (unsigned long long)cs.edges,
           (unsigned long long)cs.samples, (unsigned long long)cs.i2c_xfers, (unsigned long long)cs.errors,
           vm_io_line_count());
}
