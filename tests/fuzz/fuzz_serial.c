/*
 * Fuzz target "serial": arbitrary bytes on the serial port through the real main loop
 * (line reader, NMEA split, every command handler), interleaved with level samples so the
 * output path runs too. Asserts: every byte sent is part of a valid sentence of at most 82
 * characters, and afterwards the device still answers a command.
 */
#include <stddef.h>
#include <stdint.h>

#include "firmware/app.h"
#include "fuzz_check.h"

/* Passes allowed to read a backlog and finish the jobs it starts: generous, 1000 a job
 * (each takes a few dozen) for 100 jobs. */
#define MAX_DRAIN_PASSES 100000

static struct fake_board board;
static struct app app;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void poll_with_sample(uint64_t *t_us)
{
    struct hal_sample s = fake_sample(*t_us, 20.0, -3.0, 40.0, 0.01, -0.02, 1.0);
    *t_us += 20000u;
    fake_board_push_sample(&board, &s);
    app_poll(&app);
    fuzz_check_tx(&board);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fake_board_init(&board);
    app_init(&app, &board.hal);
    fuzz_check_tx(&board);
    uint64_t t_us = 1000000u;
    /* Chunks of up to 24 bytes, each followed by one poll with a sample: lines arrive split
     * at every possible point across polls. */
    for (size_t off = 0; off < size;) {
        size_t n = (size - off) < 24u ? (size - off) : 24u;
        fake_board_rx_bytes(&board, data + off, n);
        off += n;
        poll_with_sample(&t_us);
    }
    /* Still alive: a fresh line gets its answer once the input is read. The reader holds
     * bytes while a solve job runs, so the input can leave a backlog in the ring, and a
     * line in it can start another job (a job is a few dozen passes). */
    int passes = 0;
    while ((app_solve_busy(&app) || board.rx_count > 0) && passes < MAX_DRAIN_PASSES) {
        poll_with_sample(&t_us);
        passes++;
    }
    if (app_solve_busy(&app) || board.rx_count > 0) {
        fuzz_fail("input not read, or a solve job not done, in the passes allowed", board.tx, board.tx_len);
    }
    fake_board_rx(&board, "\r\n$PMCL,GET,RATE\r\n");
    app_poll(&app);
    if (!fuzz_tx_has(&board, "$PMCL,ACK,GET,RATE,")) {
        fuzz_fail("no answer to GET,RATE after the input", board.tx, board.tx_len);
    }
    fuzz_check_tx(&board);
    return 0;
}
