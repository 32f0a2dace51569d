/*
 * linux_clock.h — the HAL's now_us on Linux: CLOCK_MONOTONIC microseconds since the program
 * started, optionally scaled (a --replay run faster than real time keeps the log's time as
 * the device's time, so the output grid is the same at any speed).
 */
#ifndef LINUX_CLOCK_H
#define LINUX_CLOCK_H

#include <stdint.h>
#include <time.h>

struct linux_clock {
    struct timespec start; /* CLOCK_MONOTONIC at start */
    double speed;          /* device seconds per wall second (1 unless --replay-speed) */
};

void linux_clock_init(struct linux_clock *c, double speed);
/* Device microseconds since start. */
uint64_t linux_clock_now_us(const struct linux_clock *c);
/* A CLOCK_MONOTONIC time stamp (ns, e.g. a GPIO edge event) on the device clock. */
uint64_t linux_clock_from_mono_ns(const struct linux_clock *c, uint64_t mono_ns);
/* The CLOCK_MONOTONIC time (absolute) at which the device clock reads t_us. */
struct timespec linux_clock_wall_at(const struct linux_clock *c, uint64_t t_us);
/* Busy-free wait (nanosleep), wall time; used by the drivers at boot only. */
void linux_delay_us(uint32_t us);

#endif
