/*
 * linux_hal.h — struct hal for compass-linux: the Linux pieces (clock, sensors through the
 * board's drivers or a replayed log, serial port, SocketCAN, parameter file) behind the
 * same operations the STM32 board and the replay implement.
 */
#ifndef LINUX_HAL_H
#define LINUX_HAL_H

#include "gpio_drdy.h"
#include "hal/hal.h"
#include "i2c_bus.h"
#include "linux_clock.h"
#include "linux_options.h"
#include "param_file.h"
#include "replay_source.h"
#include "sensor_board.h"
#include "serial_port.h"
#include "socketcan.h"
#include "spidev_bus.h"

struct linux_hal {
    struct linux_clock clock;
    int replay_on;
    struct replay_source replay;
    int replay_budget;  /* rows sensor_read may still hand out in this app_poll pass */

    /* the chips (not with --replay) */
    struct i2c_port i2c_mag, i2c_acc;
    struct spidev_port spi_mag, spi_acc;
    int mag_on_spi, acc_on_spi;
    struct sensor_bus mag_bus, acc_bus;
    struct mmc5983ma_config mag_cfg;
    struct adxl355_config acc_cfg;
    struct sensor_board_config board_cfg;
    struct sensor_board board;
    char selftest[32];
    struct gpio_drdy gpio;
    int poll_mag, poll_acc;  /* no data-ready line: the timer stands in for it */

    struct serial_port serial;
    int can_on;
    struct socketcan can;
    struct param_file params;
    uint8_t uid[16];
    size_t uid_len;
};

/* Open every device the options name and fill hal. Returns LINUX_EXIT_OK or the exit
 * status (message already on stderr). */
int linux_hal_open(struct linux_hal *lh, struct hal *hal, const struct linux_options *o);
void linux_hal_close(struct linux_hal *lh);

/* Data-ready edges and polling ticks into the sensor board. */
void linux_hal_gpio_events(struct linux_hal *lh);
void linux_hal_poll_tick(struct linux_hal *lh);

#endif
