#include "linux_clock.h"

#include <errno.h>

static uint64_t ts_ns(const struct timespec *t)
{
    return (uint64_t)t->tv_sec * 1000000000u + (uint64_t)t->tv_nsec;
}

void linux_clock_init(struct linux_clock *c, double speed)
{
    clock_gettime(CLOCK_MONOTONIC, &c->start);
    c->speed = speed > 0.0 ? speed : 1.0;
}

uint64_t linux_clock_from_mono_ns(const struct linux_clock *c, uint64_t mono_ns)
{
    uint64_t s = ts_ns(&c->start);
    if (mono_ns <= s) {
        return 0;
    }
    uint64_t wall_ns = mono_ns - s;
    if (c->speed == 1.0) {
        return wall_ns / 1000u;
    }
    return (uint64_t)((double)wall_ns * c->speed / 1000.0);
}

uint64_t linux_clock_now_us(const struct linux_clock *c)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return linux_clock_from_mono_ns(c, ts_ns(&now));
}

struct timespec linux_clock_wall_at(const struct linux_clock *c, uint64_t t_us)
{
    uint64_t wall_ns = c->speed == 1.0 ? t_us * 1000u : (uint64_t)((double)t_us * 1000.0 / c->speed);
    uint64_t abs_ns = ts_ns(&c->start) + wall_ns;
    struct timespec t = {.tv_sec = (time_t)(abs_ns / 1000000000u), .tv_nsec = (long)(abs_ns % 1000000000u)};
    return t;
}

void linux_delay_us(uint32_t us)
{
    struct timespec t = {.tv_sec = (time_t)(us / 1000000u), .tv_nsec = (long)(us % 1000000u) * 1000L};
    while (nanosleep(&t, &t) != 0 && errno == EINTR) {
    }
}
