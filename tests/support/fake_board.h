/*
 * fake_board.h — a whole struct hal for driving the real firmware (app_init / app_poll) in
 * tests: a queue of sensor samples (the clock follows the samples), a serial RX queue, a
 * captured serial TX stream, the baud rate the firmware asked for, and a fake_flash that
 * survives "power cycles" (app_init again on the same board).
 */
#ifndef TEST_FAKE_BOARD_H
#define TEST_FAKE_BOARD_H

#include <stddef.h>
#include <stdint.h>

#include "fake_flash.h"
#include "hal/hal.h"

#define FAKE_BOARD_SAMPLES 512u
#define FAKE_BOARD_RX 4096u
#define FAKE_BOARD_TX 65536u

struct fake_board {
    struct hal hal;
    struct fake_flash flash;
    uint64_t now_us;

    struct hal_sample samples[FAKE_BOARD_SAMPLES];
    uint32_t sample_head, sample_count;

    uint8_t rx[FAKE_BOARD_RX];
    uint32_t rx_head, rx_count;

    char tx[FAKE_BOARD_TX + 1]; /* NUL-terminated capture */
    size_t tx_len;
    uint32_t tx_dropped;

    uint32_t baud;        /* last serial_set_baud */
    uint32_t baud_calls;
    uint32_t watchdog_kicks;
    uint32_t sensor_error_next; /* this many sensor reads fail with HAL_EIO first */
};

/* Erased flash with the simulator's geometry (2 KiB pages x 8, 8-byte programs). */
void fake_board_init(struct fake_board *b);
/* Queue serial bytes (a NUL-terminated string). Returns 0 when the queue is full. */
int fake_board_rx(struct fake_board *b, const char *s);
/* Queue one command line and its CR LF (the CR LF even when the line did not fit, as two
 * fake_board_rx calls would). Returns 1 when both were queued. */
int fake_board_rx_line(struct fake_board *b, const char *line);
int fake_board_rx_bytes(struct fake_board *b, const uint8_t *data, size_t len);
/* Queue one sample; now_us becomes its t_us when the firmware reads it. */
int fake_board_push_sample(struct fake_board *b, const struct hal_sample *s);
/* A valid sample: mag (µT) and acc (g) in the sensor frame, temperature 20 °C. */
struct hal_sample fake_sample(uint64_t t_us, double mx, double my, double mz, double ax, double ay,
                              double az);
/* Forget what was transmitted so far. */
void fake_board_tx_clear(struct fake_board *b);

#endif
