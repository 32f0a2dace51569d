/*
 * linux_options.h — the compass-linux command line (docs/linux.md). Pure parsing and
 * validation, no devices touched, so it is unit-tested as is.
 */
#ifndef LINUX_OPTIONS_H
#define LINUX_OPTIONS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* Exit statuses of compass-linux (as compass-sim's where they mean the same). */
enum linux_exit {
    LINUX_EXIT_OK = 0,          /* clean: end of --replay, SIGINT or SIGTERM */
    LINUX_EXIT_DEVICE = 1,      /* a device or file cannot be opened (message names it) */
    LINUX_EXIT_LOG_HEADER = 2,  /* --replay log without a valid header */
    LINUX_EXIT_PARAMS = 3,      /* parameter file unreadable or its directory not writable */
    LINUX_EXIT_USAGE = 64,      /* bad command line */
    LINUX_EXIT_RUNTIME = 70,    /* an I/O error while running (serial write, poll) */
};

#define LINUX_DEFAULT_PARAMS "./compass-params.bin"
#define LINUX_DEFAULT_BAUD 19200u
#define LINUX_DEFAULT_RATE_HZ 100.0

struct linux_options {
    const char *serial;      /* path or "-" */
    uint32_t baud;
    int baud_given;          /* --baud: fixed line speed */
    const char *i2c;
    uint16_t mag_addr, acc_addr;
    const char *spi_mag, *spi_acc;
    const char *gpiochip, *mag_drdy, *acc_drdy;
    const char *can;
    const char *params;
    const char *replay;
    double replay_speed;     /* --replay-speed */
    double rate_hz;          /* sensor polling rate for chips without a data-ready line */
    int help, version;
};

/* Fill o from argv. Returns 0, or -1 with a message in err (exit LINUX_EXIT_USAGE). */
int linux_options_parse(struct linux_options *o, int argc, char **argv, char *err, size_t cap);
void linux_options_usage(FILE *f);

#endif
