#include "fake_board.h"

#include <string.h>

static uint64_t b_now(void *ctx) { return ((struct fake_board *)ctx)->now_us; }

static int b_sensor_read(void *ctx, struct hal_sample *out)
{
    struct fake_board *b = ctx;
    if (b->sample_count == 0) {
        return 0;
    }
    if (b->sensor_error_next > 0) {
        b->sensor_error_next--;
        return HAL_EIO; /* a failed bus read: the sample is not lost from the queue */
    }
    *out = b->samples[b->sample_head];
    b->sample_head = (b->sample_head + 1u) % FAKE_BOARD_SAMPLES;
    b->sample_count--;
    if (out->t_us > b->now_us) {
        b->now_us = out->t_us;
    }
    return 1;
}

static int b_serial_read(void *ctx, uint8_t *buf, size_t cap)
{
    struct fake_board *b = ctx;
    size_t n = 0;
    while (n < cap && b->rx_count > 0) {
        buf[n++] = b->rx[b->rx_head];
        b->rx_head = (b->rx_head + 1u) % FAKE_BOARD_RX;
        b->rx_count--;
    }
    return (int)n;
}

static int b_serial_write(void *ctx, const uint8_t *buf, size_t len)
{
    struct fake_board *b = ctx;
    size_t room = FAKE_BOARD_TX - b->tx_len;
    size_t n = len < room ? len : room;
    memcpy(b->tx + b->tx_len, buf, n);
    b->tx_len += n;
    b->tx[b->tx_len] = '\0';
    b->tx_dropped += (uint32_t)(len - n);
    return (int)n;
}

static int b_set_baud(void *ctx, uint32_t baud)
{
    struct fake_board *b = ctx;
    b->baud = baud;
    b->baud_calls++;
    return HAL_OK;
}

static int b_nv_read(void *ctx, uint32_t addr, void *buf, size_t len)
{
    return fake_flash_read(&((struct fake_board *)ctx)->flash, addr, buf, len);
}

static int b_nv_prog(void *ctx, uint32_t addr, const void *buf, size_t len)
{
    return fake_flash_prog(&((struct fake_board *)ctx)->flash, addr, buf, len);
}

static int b_nv_erase(void *ctx, uint32_t page)
{
    return fake_flash_erase(&((struct fake_board *)ctx)->flash, page);
}

static void b_kick(void *ctx) { ((struct fake_board *)ctx)->watchdog_kicks++; }

void fake_board_init(struct fake_board *b)
{
    memset(b, 0, sizeof *b);
    fake_flash_init(&b->flash, 2048u, 8u, 8u);
    struct hal *h = &b->hal;
    h->ctx = b;
    h->now_us = b_now;
    h->sensor_read = b_sensor_read;
    h->serial_read = b_serial_read;
    h->serial_write = b_serial_write;
    h->serial_set_baud = b_set_baud;
    h->nv = b->flash.nv;
    h->nv_read = b_nv_read;
    h->nv_prog = b_nv_prog;
    h->nv_erase = b_nv_erase;
    h->watchdog_kick = b_kick;
}

int fake_board_rx_bytes(struct fake_board *b, const uint8_t *data, size_t len)
{
    if (len > FAKE_BOARD_RX - b->rx_count) {
        return 0;
    }
    for (size_t i = 0; i < len; i++) {
        b->rx[(b->rx_head + b->rx_count) % FAKE_BOARD_RX] = data[i];
        b->rx_count++;
    }
    return 1;
}

int fake_board_rx(struct fake_board *b, const char *s)
{
    return fake_board_rx_bytes(b, (const uint8_t *)s, strlen(s));
}

int fake_board_rx_line(struct fake_board *b, const char *line)
{
    const int queued = fake_board_rx(b, line);
    return fake_board_rx(b, "\r\n") && queued;
}

int fake_board_push_sample(struct fake_board *b, const struct hal_sample *s)
{
    if (b->sample_count >= FAKE_BOARD_SAMPLES) {
        return 0;
    }
    b->samples[(b->sample_head + b->sample_count) % FAKE_BOARD_SAMPLES] = *s;
    b->sample_count++;
    return 1;
}

struct hal_sample fake_sample(uint64_t t_us, double mx, double my, double mz, double ax, double ay,
                              double az)
{
    struct hal_sample s;
    memset(&s, 0, sizeof s);
    s.t_us = t_us;
    s.mag_ut[0] = (float)mx;
    s.mag_ut[1] = (float)my;
    s.mag_ut[2] = (float)mz;
    s.acc_g[0] = (float)ax;
    s.acc_g[1] = (float)ay;
    s.acc_g[2] = (float)az;
    s.temp_c = 20.0f;
    s.flags = HAL_SAMPLE_MAG_OK | HAL_SAMPLE_ACC_OK | HAL_SAMPLE_TEMP_OK;
    return s;
}

void fake_board_tx_clear(struct fake_board *b)
{
    b->tx_len = 0;
    b->tx[0] = '\0';
}
