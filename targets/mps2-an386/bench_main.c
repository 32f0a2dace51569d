/*
 * bench_main.c — compass-bench: the QEMU image's replay with every app_poll() timed, for
 * Cortex-M4 instruction counts under `qemu-system-arm -icount shift=0` (one instruction
 * per virtual nanosecond). SysTick runs from the CPU clock and is read around each
 * app_poll (the link wraps app_poll: -Wl,--wrap=app_poll); a loop of known length
 * calibrates ticks to instructions. Each poll is classified by what it did: took a
 * sample, sent an output epoch, answered CAL,END (its CAL,RESULT), answered
 * SET,DECL,AUTO (one WMM evaluation). The summary goes to stderr; stdout is the serial
 * output as with compass-qemu.
 *
 *   qemu-system-arm -M mps2-an386 -icount shift=0 ... -kernel compass-bench.elf
 *   (arguments as compass-sim: --log LOG [--script S] [--emulate-sensors])
 */
#include <string.h>

#include "cortex_m.h"
#include "firmware/app.h"
#include "firmware/app_state.h"
#include "firmware/text.h"
#include "qemu_args.h"
#include "semihost.h"
#include "sim_io_semihost.h"
#include "sim_runner.h"

#define CMDLINE_BYTES 4096
#define SYST_MASK 0xFFFFFFu

void __real_app_poll(struct app *app);
void __wrap_app_poll(struct app *app);
/* With --emulate-sensors: time inside the chip emulators, so it can be taken out (on the
 * board that work is the chips' own). */
struct hal_sample;
struct emu_board;
int __real_mmc5983ma_emu_xfer(void *emu, const uint8_t *tx, uint8_t *rx, size_t len);
int __wrap_mmc5983ma_emu_xfer(void *emu, const uint8_t *tx, uint8_t *rx, size_t len);
int __real_adxl355_emu_xfer(void *emu, const uint8_t *tx, uint8_t *rx, size_t len);
int __wrap_adxl355_emu_xfer(void *emu, const uint8_t *tx, uint8_t *rx, size_t len);
void __real_emu_board_feed(struct emu_board *eb, const struct hal_sample *s);
void __wrap_emu_board_feed(struct emu_board *eb, const struct hal_sample *s);
static uint64_t s_emu_ticks;
/* Solve job steps (cal_solve_job_step wrapped): per stage, and the trace of every poll for
 * the cadence model (tests/qemu/cadence_test.py). */
#include "firmware/cal_solve_job.h"
enum cal_event __real_cal_solve_job_step(struct cal_session *s, const struct compass_model *model);
enum cal_event __wrap_cal_solve_job_step(struct cal_session *s, const struct compass_model *model);
#include "firmware/factory_solve_job.h"
enum factory_event __real_factory_solve_job_step(struct factory_session *s);
enum factory_event __wrap_factory_solve_job_step(struct factory_session *s);
/* Stages: the on-site job's 0..23, the factory job's 24..39. */
#define BENCH_FACTORY_STAGE0 24
#define BENCH_STAGES 40
static uint64_t s_step_ticks_max[BENCH_STAGES], s_step_ticks_sum[BENCH_STAGES];
static uint32_t s_step_n[BENCH_STAGES];
static uint64_t s_poll_step_ticks;

static char s_cmdline[CMDLINE_BYTES];
static struct sim_io_semihost s_host;
static struct sim_io s_io;
static void (*s_out)(void *ctx, const char *buf, size_t len);

/* What the current poll wrote. */
static uint32_t s_out_bytes;
static int s_saw_result, s_saw_decl_auto, s_saw_sentence;

struct stat {
    const char *name;
    uint32_t n;
    uint64_t sum, max, min;
};

enum { ST_IDLE, ST_SAMPLE, ST_SAMPLE_OUTPUT, ST_CAL_END, ST_DECL_AUTO, ST_SAMPLE_NO_EMU, ST_COUNT };
static struct stat s_stat[ST_COUNT] = {
    {"poll, nothing to do", 0, 0, 0, UINT64_MAX},
    {"poll with one sample, no output", 0, 0, 0, UINT64_MAX},
    {"poll with one sample and an output epoch", 0, 0, 0, UINT64_MAX},
    {"poll answering CAL,END (solve)", 0, 0, 0, UINT64_MAX},
    {"poll answering SET,DECL,AUTO (one WMM evaluation)", 0, 0, 0, UINT64_MAX},
    {"poll with one sample, no output, emulator time taken out", 0, 0, 0, UINT64_MAX},
};
static uint64_t s_total_ticks;

static void out_probe(void *ctx, const char *buf, size_t len)
{
    s_out_bytes += (uint32_t)len;
    for (size_t i = 0; i + 1 < len; i++) {
        if (buf[i] == '$' && buf[i + 1] == 'H') {
            s_saw_sentence = 1;
        }
    }
    /* Lines arrive whole or in pieces; a marker inside one write is enough here. */
    if (len >= 16) {
        for (size_t i = 0; i + 16 <= len; i++) {
            if (memcmp(buf + i, "$PMCL,CAL,RESULT", 16) == 0) {
                s_saw_result = 1;
            }
        }
    }
    for (size_t i = 0; i + 17 <= len; i++) {
        if (memcmp(buf + i, "ACK,SET,DECL,AUTO", 17) == 0) {
            s_saw_decl_auto = 1;
        }
    }
    s_out(ctx, buf, len);
}

static uint32_t systick_now(void) { return CM_SYST_CVR & SYST_MASK; }

static uint32_t ticks_since(uint32_t start);

int __wrap_mmc5983ma_emu_xfer(void *emu, const uint8_t *tx, uint8_t *rx, size_t len)
{
    uint32_t t0 = systick_now();
    int rc = __real_mmc5983ma_emu_xfer(emu, tx, rx, len);
    s_emu_ticks += ticks_since(t0);
    return rc;
}

int __wrap_adxl355_emu_xfer(void *emu, const uint8_t *tx, uint8_t *rx, size_t len)
{
    uint32_t t0 = systick_now();
    int rc = __real_adxl355_emu_xfer(emu, tx, rx, len);
    s_emu_ticks += ticks_since(t0);
    return rc;
}

void __wrap_emu_board_feed(struct emu_board *eb, const struct hal_sample *s)
{
    uint32_t t0 = systick_now();
    __real_emu_board_feed(eb, s);
    s_emu_ticks += ticks_since(t0);
}

static uint32_t ticks_since(uint32_t start)
{
    return (start - systick_now()) & SYST_MASK; /* SysTick counts down */
}

enum cal_event __wrap_cal_solve_job_step(struct cal_session *s, const struct compass_model *model)
{
    int stage = s->job.stage;
    uint32_t t0 = systick_now();
    enum cal_event ev = __real_cal_solve_job_step(s, model);
    uint32_t ticks = ticks_since(t0);
    if (s->state == CAL_SESSION_SOLVING || ev == CAL_EVENT_SOLVED) {
        int k = (stage >= 0 && stage < BENCH_FACTORY_STAGE0) ? stage : BENCH_FACTORY_STAGE0 - 1;
        s_step_n[k]++;
        s_step_ticks_sum[k] += ticks;
        s_step_ticks_max[k] = ticks > s_step_ticks_max[k] ? ticks : s_step_ticks_max[k];
        s_poll_step_ticks += ticks;
    }
    return ev;
}

enum factory_event __wrap_factory_solve_job_step(struct factory_session *s)
{
    int stage = BENCH_FACTORY_STAGE0 + s->job_stage;
    uint32_t t0 = systick_now();
    enum factory_event ev = __real_factory_solve_job_step(s);
    uint32_t ticks = ticks_since(t0);
    if (s->state == FACTORY_SESSION_SOLVING || ev == FACTORY_EVENT_SOLVED) {
        int k = (stage >= BENCH_FACTORY_STAGE0 && stage < BENCH_STAGES) ? stage : BENCH_STAGES - 1;
        s_step_n[k]++;
        s_step_ticks_sum[k] += ticks;
        s_step_ticks_max[k] = ticks > s_step_ticks_max[k] ? ticks : s_step_ticks_max[k];
        s_poll_step_ticks += ticks;
    }
    return ev;
}

static void add(struct stat *st, uint64_t ticks)
{
    st->n++;
    st->sum += ticks;
    st->max = ticks > st->max ? ticks : st->max;
    st->min = ticks < st->min ? ticks : st->min;
}

static void put_u64(struct text_buf *t, uint64_t v);
static uint64_t s_insn_per_tick_x1000;
/* One line per poll: "T <sim clock µs> <samples taken> <output epoch 0/1> <instructions>
 * <of which solve step> <emulator instructions>". */
static void trace_poll(uint64_t now_us, uint32_t took, uint32_t ticks, uint64_t step_ticks)
{
    char line[120];
    struct text_buf t;
    text_init(&t, line, sizeof line);
    text_puts(&t, "T ");
    put_u64(&t, now_us);
    text_putc(&t, ' ');
    put_u64(&t, took);
    text_puts(&t, s_saw_sentence ? " 1 " : " 0 ");
    put_u64(&t, (uint64_t)ticks * s_insn_per_tick_x1000 / 1000u);
    text_putc(&t, ' ');
    put_u64(&t, step_ticks * s_insn_per_tick_x1000 / 1000u);
    text_putc(&t, ' ');
    put_u64(&t, s_emu_ticks * s_insn_per_tick_x1000 / 1000u);
    text_putc(&t, '\n');
    sim_io_semihost_stderr(&s_host, line);
}

void __wrap_app_poll(struct app *app)
{
    uint32_t samples = app->counters.samples;
    s_out_bytes = 0;
    s_saw_result = s_saw_decl_auto = s_saw_sentence = 0;
    s_emu_ticks = 0;
    s_poll_step_ticks = 0;
    uint64_t now_us = app->hal->now_us(app->hal->ctx);
    uint32_t t0 = systick_now();
    __real_app_poll(app);
    uint32_t ticks = ticks_since(t0);
    s_total_ticks += ticks;
    uint32_t took = app->counters.samples - samples;
    trace_poll(now_us, took, ticks, s_poll_step_ticks);
    if (s_saw_result) {
        add(&s_stat[ST_CAL_END], ticks);
    } else if (s_saw_decl_auto) {
        add(&s_stat[ST_DECL_AUTO], ticks);
    } else if (took == 1u && s_saw_sentence) {
        add(&s_stat[ST_SAMPLE_OUTPUT], ticks);
    } else if (took == 1u && s_out_bytes == 0u) {
        add(&s_stat[ST_SAMPLE], ticks);
        if (s_emu_ticks) {
            add(&s_stat[ST_SAMPLE_NO_EMU], ticks - s_emu_ticks);
        }
    } else if (took == 0u && s_out_bytes == 0u) {
        add(&s_stat[ST_IDLE], ticks);
    }
}

/* Known work: n iterations of `subs; bne` = 2n instructions. */
static uint32_t calibrate_ticks(uint32_t n)
{
    uint32_t t0 = systick_now();
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    return ticks_since(t0);
}

static void put_u64(struct text_buf *t, uint64_t v)
{
    char d[24];
    int k = 0;
    do {
        d[k++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v);
    while (k) {
        text_putc(t, d[--k]);
    }
}

static void report(uint64_t insn_per_tick_x1000)
{
    char line[200];
    for (int i = 0; i < ST_COUNT; i++) {
        const struct stat *st = &s_stat[i];
        struct text_buf t;
        text_init(&t, line, sizeof line);
        text_puts(&t, "bench: ");
        text_puts(&t, st->name);
        text_puts(&t, ": n ");
        put_u64(&t, st->n);
        if (st->n) {
            text_puts(&t, ", instructions mean ");
            put_u64(&t, st->sum * insn_per_tick_x1000 / 1000u / st->n);
            text_puts(&t, " min ");
            put_u64(&t, st->min * insn_per_tick_x1000 / 1000u);
            text_puts(&t, " max ");
            put_u64(&t, st->max * insn_per_tick_x1000 / 1000u);
        }
        text_puts(&t, "\n");
        sim_io_semihost_stderr(&s_host, line);
    }
    for (int k = 0; k < BENCH_STAGES; k++) {
        if (!s_step_n[k]) {
            continue;
        }
        struct text_buf t;
        text_init(&t, line, sizeof line);
        text_puts(&t, "bench: solve job stage ");
        put_u64(&t, (uint64_t)k);
        text_puts(&t, ": steps ");
        put_u64(&t, s_step_n[k]);
        text_puts(&t, ", instructions total ");
        put_u64(&t, s_step_ticks_sum[k] * insn_per_tick_x1000 / 1000u);
        text_puts(&t, " max step ");
        put_u64(&t, s_step_ticks_max[k] * insn_per_tick_x1000 / 1000u);
        text_puts(&t, "\n");
        sim_io_semihost_stderr(&s_host, line);
    }
    struct text_buf t;
    text_init(&t, line, sizeof line);
    text_puts(&t, "bench: all app_poll calls: instructions ");
    put_u64(&t, s_total_ticks * insn_per_tick_x1000 / 1000u);
    text_puts(&t, "; instructions per SysTick tick x1000 ");
    put_u64(&t, insn_per_tick_x1000);
    text_puts(&t, "\n");
    sim_io_semihost_stderr(&s_host, line);
}

int main(void)
{
    if (sim_io_semihost_init(&s_host) != 0) {
        return 1;
    }
    CM_SYST_RVR = SYST_MASK;
    CM_SYST_CVR = 0u;
    CM_SYST_CSR = CM_SYST_CSR_ENABLE | CM_SYST_CSR_CLKSOURCE_CPU;
    const uint32_t loops = 2000000u;
    uint32_t cal = calibrate_ticks(loops);
    uint64_t insn_per_tick_x1000 = cal ? (uint64_t)2u * loops * 1000u / cal : 0u;
    s_insn_per_tick_x1000 = insn_per_tick_x1000;

    char *argv[QEMU_ARGS_MAX];
    int argc = -1;
    if (semihost_get_cmdline(s_cmdline, sizeof s_cmdline) >= 0) {
        argc = qemu_args_split(s_cmdline, argv, QEMU_ARGS_MAX);
    }
    struct qemu_args args;
    const char *bad = NULL;
    if (argc < 1 || qemu_args_parse(argc, argv, &args, &bad) != 0) {
        sim_io_semihost_error(&s_host, "usage: compass-bench --log LOG [--script S] [--emulate-sensors]");
        return QEMU_ARGS_USAGE_STATUS;
    }
    int rc = sim_io_semihost_open(&s_host, &args, &s_io);
    if (rc != 0) {
        return rc;
    }
    s_out = s_io.out;
    s_io.out = out_probe;
    struct sim_options opt = {.stamp = args.stamp, .emulate_sensors = args.emulate_sensors};
    rc = sim_run(&s_io, &opt);
    report(insn_per_tick_x1000);
    if (sim_io_semihost_close(&s_host) != 0 && rc == 0) {
        rc = 1;
    }
    return rc;
}
