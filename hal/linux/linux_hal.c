#include "linux_hal.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "mcl601_sensors.h"

static uint64_t lx_now(void *ctx)
{
    return linux_clock_now_us(&((struct linux_hal *)ctx)->clock);
}

static int lx_sensor_read(void *ctx, struct hal_sample *out)
{
    struct linux_hal *lh = ctx;
    uint64_t now = linux_clock_now_us(&lh->clock);
    if (lh->replay_on) {
        if (lh->replay_budget <= 0) {
            return 0;
        }
        int rc = replay_source_take(&lh->replay, now, out);
        lh->replay_budget -= rc;
        return rc;
    }
    return sensor_board_read(&lh->board, now, out);
}

static int lx_selftest(void *ctx, char *buf, size_t cap)
{
    struct linux_hal *lh = ctx;
    if (cap == 0) {
        return 0;
    }
    int n = snprintf(buf, cap, "%s", lh->selftest);
    return n < 0 ? 0 : (size_t)n >= cap ? (int)cap - 1 : n;
}

static int lx_serial_read(void *ctx, uint8_t *buf, size_t cap)
{
    return serial_port_read(&((struct linux_hal *)ctx)->serial, buf, cap);
}

static int lx_serial_write(void *ctx, const uint8_t *buf, size_t len)
{
    return serial_port_write(&((struct linux_hal *)ctx)->serial, buf, len);
}

static int lx_serial_set_baud(void *ctx, uint32_t baud)
{
    return serial_port_set_baud(&((struct linux_hal *)ctx)->serial, baud);
}

static int lx_can_recv(void *ctx, struct hal_can_frame *out)
{
    struct linux_hal *lh = ctx;
    return socketcan_recv(&lh->can, out, linux_clock_now_us(&lh->clock));
}

static int lx_can_send(void *ctx, const struct hal_can_frame *f)
{
    struct linux_hal *lh = ctx;
    return socketcan_send(&lh->can, f, linux_clock_now_us(&lh->clock));
}

static void lx_can_status(void *ctx, struct hal_can_status *out)
{
    socketcan_status(&((struct linux_hal *)ctx)->can, out);
}

static size_t lx_device_uid(void *ctx, uint8_t *buf, size_t cap)
{
    struct linux_hal *lh = ctx;
    size_t n = lh->uid_len < cap ? lh->uid_len : cap;
    memcpy(buf, lh->uid, n);
    return n;
}

static int lx_nv_read(void *ctx, uint32_t addr, void *buf, size_t len)
{
    return param_file_read(&((struct linux_hal *)ctx)->params, addr, buf, len);
}

static int lx_nv_prog(void *ctx, uint32_t addr, const void *buf, size_t len)
{
    return param_file_prog(&((struct linux_hal *)ctx)->params, addr, buf, len);
}

static int lx_nv_erase(void *ctx, uint32_t page)
{
    return param_file_erase(&((struct linux_hal *)ctx)->params, page);
}

/* The NAME's unique number comes from the machine's identity (systemd's machine-id, 32
 * hex digits), so two boards on one bus differ; a fixed text otherwise. */
static void read_uid(struct linux_hal *lh)
{
    static const char fallback[] = "compass-linux";
    lh->uid_len = sizeof fallback - 1u;
    memcpy(lh->uid, fallback, lh->uid_len);
    int fd = open("/etc/machine-id", O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        return;
    }
    char hex[33];
    ssize_t n = read(fd, hex, 32);
    close(fd);
    if (n != 32) {
        return;
    }
    for (size_t i = 0; i < 16u; i++) {
        unsigned v;
        char pair[3] = {hex[2u * i], hex[2u * i + 1u], '\0'};
        if (sscanf(pair, "%2x", &v) != 1) {
            return;
        }
        lh->uid[i] = (uint8_t)v;
    }
    lh->uid_len = 16;
}

static void gpio_edge(void *ctx, enum gpio_drdy_line line, uint64_t mono_ns)
{
    struct linux_hal *lh = ctx;
    uint64_t t = linux_clock_from_mono_ns(&lh->clock, mono_ns);
    if (line == GPIO_DRDY_MAG) {
        sensor_board_mag_drdy(&lh->board, t);
    } else {
        sensor_board_acc_drdy(&lh->board, t);
    }
}

void linux_hal_gpio_events(struct linux_hal *lh)
{
    if (gpio_drdy_dispatch(&lh->gpio, gpio_edge, lh) < 0) {
        fprintf(stderr, "compass-linux: reading GPIO edge events: %s\n", strerror(errno));
    }
}

void linux_hal_poll_tick(struct linux_hal *lh)
{
    uint64_t now = linux_clock_now_us(&lh->clock);
    /* A tick stands for a data-ready edge: the driver then reads the status register and
     * takes a conversion only if one is ready. */
    if (lh->poll_mag) {
        sensor_board_mag_drdy(&lh->board, now);
    }
    if (lh->poll_acc) {
        sensor_board_acc_drdy(&lh->board, now);
    }
}

static int open_chip_bus(struct linux_hal *lh, const struct linux_options *o)
{
    char err[300];
    if (o->spi_mag) {
        if (spidev_port_open(&lh->spi_mag, o->spi_mag, SPI_FRAME_RW_MSB, err, sizeof err) != 0) {
            goto fail;
        }
        spidev_bus_init(&lh->mag_bus, &lh->spi_mag);
        lh->mag_on_spi = 1;
    } else {
        if (i2c_port_open(&lh->i2c_mag, o->i2c, o->mag_addr, err, sizeof err) != 0) {
            goto fail;
        }
        i2c_bus_init(&lh->mag_bus, &lh->i2c_mag);
    }
    if (o->spi_acc) {
        if (spidev_port_open(&lh->spi_acc, o->spi_acc, SPI_FRAME_ADDR_RW_LSB, err, sizeof err) != 0) {
            goto fail;
        }
        spidev_bus_init(&lh->acc_bus, &lh->spi_acc);
        lh->acc_on_spi = 1;
    } else {
        if (i2c_port_open(&lh->i2c_acc, o->i2c, o->acc_addr, err, sizeof err) != 0) {
            goto fail;
        }
        i2c_bus_init(&lh->acc_bus, &lh->i2c_acc);
    }
    return 0;
fail:
    fprintf(stderr, "compass-linux: %s\n", err);
    return -1;
}

static int open_sensors(struct linux_hal *lh, const struct linux_options *o)
{
    if (open_chip_bus(lh, o) != 0) {
        return LINUX_EXIT_DEVICE;
    }
    static const int8_t mag_map[3] = MCL601_MAG_AXIS_MAP;
    static const int8_t acc_map[3] = MCL601_ACC_AXIS_MAP;
    lh->mag_cfg.bus = &lh->mag_bus;
    lh->acc_cfg.bus = &lh->acc_bus;
    memcpy(lh->mag_cfg.axis_map, mag_map, sizeof mag_map);
    memcpy(lh->acc_cfg.axis_map, acc_map, sizeof acc_map);
    lh->board_cfg.mag = &lh->mag_cfg;
    lh->board_cfg.acc = &lh->acc_cfg;
    lh->board_cfg.mag_period_us = MCL601_MAG_PERIOD_US;
    lh->board_cfg.acc_period_us = MCL601_ACC_PERIOD_US;
    lh->board_cfg.frozen_samples = MCL601_FROZEN_SAMPLES;
    lh->board_cfg.recover_period_us = MCL601_RECOVER_PERIOD_US;
    /* Boot the chips (reset, self-test: about 300 ms) before any data-ready line is armed,
     * as the board does; a chip that does not answer is reported and retried later by the
     * board code, the program keeps running. */
    int rc = sensor_board_init(&lh->board, &lh->board_cfg, linux_clock_now_us(&lh->clock));
    (void)sensor_board_selftest_text(&lh->board, lh->selftest, sizeof lh->selftest);
    if (rc != HAL_OK) {
        fprintf(stderr, "compass-linux: sensor boot: %s (error %d); the firmware reports the channel "
                "invalid and retries every second\n", lh->selftest, rc);
    }
    if (o->gpiochip) {
        char err[300];
        if (gpio_drdy_open(&lh->gpio, o->gpiochip, o->mag_drdy, o->acc_drdy, err, sizeof err) != 0) {
            fprintf(stderr, "compass-linux: %s\n", err);
            return LINUX_EXIT_DEVICE;
        }
        /* A line already high gives no edge until the chip is read: take it as one. */
        uint64_t now = linux_clock_now_us(&lh->clock);
        if (gpio_drdy_is_high(&lh->gpio, GPIO_DRDY_MAG)) {
            sensor_board_mag_drdy(&lh->board, now);
        }
        if (gpio_drdy_is_high(&lh->gpio, GPIO_DRDY_ACC)) {
            sensor_board_acc_drdy(&lh->board, now);
        }
    }
    lh->poll_mag = !o->mag_drdy;
    lh->poll_acc = !o->acc_drdy;
    return LINUX_EXIT_OK;
}

int linux_hal_open(struct linux_hal *lh, struct hal *hal, const struct linux_options *o)
{
    memset(lh, 0, sizeof *lh);
    lh->i2c_mag.fd = lh->i2c_acc.fd = lh->spi_mag.fd = lh->spi_acc.fd = -1;
    lh->serial.rx_fd = lh->serial.tx_fd = -1;
    lh->can.fd = -1;
    memset(hal, 0, sizeof *hal);
    linux_clock_init(&lh->clock, o->replay ? o->replay_speed : 1.0);

    char msg[400];
    enum param_file_open_status ps = param_file_open(&lh->params, o->params, msg, sizeof msg);
    if (ps == PARAM_FILE_ERROR) {
        fprintf(stderr, "compass-linux: %s\n", msg);
        return LINUX_EXIT_PARAMS;
    }
    if (ps == PARAM_FILE_BAD_SIZE) {
        fprintf(stderr, "compass-linux: %s\n", msg);
    }

    if (strcmp(o->serial, "-") == 0) {
        serial_port_open_stdio(&lh->serial, o->baud);
    } else if (serial_port_open_path(&lh->serial, o->serial, o->baud, o->baud_given, msg, sizeof msg) != 0) {
        fprintf(stderr, "compass-linux: %s\n", msg);
        return LINUX_EXIT_DEVICE;
    }

    if (o->can) {
        if (socketcan_open(&lh->can, o->can, msg, sizeof msg) != 0) {
            fprintf(stderr, "compass-linux: %s\n", msg);
            return LINUX_EXIT_DEVICE;
        }
        lh->can_on = 1;
        read_uid(lh);
    }

    if (o->replay) {
        enum replay_open_status rs = replay_source_open(&lh->replay, o->replay);
        if (rs != REPLAY_OPEN_OK) {
            return rs == REPLAY_OPEN_NO_HEADER ? LINUX_EXIT_LOG_HEADER : LINUX_EXIT_DEVICE;
        }
        lh->replay_on = 1;
    } else {
        int rc = open_sensors(lh, o);
        if (rc != LINUX_EXIT_OK) {
            return rc;
        }
    }

    hal->ctx = lh;
    hal->now_us = lx_now;
    hal->sensor_read = lx_sensor_read;
    hal->serial_read = lx_serial_read;
    hal->serial_write = lx_serial_write;
    /* --baud fixes the speed; on stdin/stdout the speed means nothing either way. */
    hal->serial_set_baud = lx_serial_set_baud;
    if (lh->can_on) {
        hal->can_recv = lx_can_recv;
        hal->can_send = lx_can_send;
        hal->can_status = lx_can_status;
        hal->device_uid = lx_device_uid;
    }
    hal->nv = param_file_geometry();
    hal->nv_read = lx_nv_read;
    hal->nv_prog = lx_nv_prog;
    hal->nv_erase = lx_nv_erase;
    if (!lh->replay_on) {
        hal->sensor_selftest = lx_selftest;
    }
    return LINUX_EXIT_OK;
}

void linux_hal_close(struct linux_hal *lh)
{
    replay_source_close(&lh->replay);
    gpio_drdy_close(&lh->gpio);
    if (lh->mag_on_spi) {
        spidev_port_close(&lh->spi_mag);
    } else {
        i2c_port_close(&lh->i2c_mag);
    }
    if (lh->acc_on_spi) {
        spidev_port_close(&lh->spi_acc);
    } else {
        i2c_port_close(&lh->i2c_acc);
    }
    socketcan_close(&lh->can);
    serial_port_close(&lh->serial);
}
