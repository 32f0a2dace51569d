/*
 * linux_loop.h — compass-linux's main loop: poll() on the serial port, the CAN socket, the
 * GPIO line request, a timerfd and a signalfd; app_poll() after every wake-up. SIGINT and
 * SIGTERM end it between two passes of app_poll, so a SAVE in progress has finished (its
 * file writes are atomic anyway) and the queued output is flushed before exit.
 */
#ifndef LINUX_LOOP_H
#define LINUX_LOOP_H

#include "firmware/app.h"
#include "linux_hal.h"

/* Runs until a signal, the end of --replay, or an I/O error. Returns the exit status. */
int linux_loop_run(struct app *app, struct linux_hal *lh, const struct linux_options *o);

#endif
