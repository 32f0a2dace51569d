/*
 * gpio_drdy.h — the sensors' data-ready lines through libgpiod 2 (the GPIO character
 * device v2 uAPI): one line request on the chip with rising-edge detection for each given
 * line, events read from the request's descriptor into an edge-event buffer, each with its
 * kernel time stamp (CLOCK_MONOTONIC), which becomes the sample's time.
 */
#ifndef GPIO_DRDY_H
#define GPIO_DRDY_H

#include <stddef.h>
#include <stdint.h>

enum gpio_drdy_line { GPIO_DRDY_MAG = 0, GPIO_DRDY_ACC = 1, GPIO_DRDY_LINES = 2 };

struct gpio_drdy {
    void *chip;     /* struct gpiod_chip * */
    void *request;  /* struct gpiod_line_request * */
    void *events;   /* struct gpiod_edge_event_buffer * */
    int have[GPIO_DRDY_LINES];
    unsigned offset[GPIO_DRDY_LINES];
    uint32_t edges[GPIO_DRDY_LINES];
};

/* Edge callback: which line, kernel CLOCK_MONOTONIC time stamp in ns. */
typedef void (*gpio_drdy_edge_fn)(void *ctx, enum gpio_drdy_line line, uint64_t mono_ns);

/* 1 when the build has libgpiod 2. */
int gpio_drdy_available(void);

/* Request the named lines (NULL = not wired; a decimal offset or a line name) on chip_path
 * as rising-edge inputs. Returns 0, or -1 with a message naming the chip/line and errno. */
int gpio_drdy_open(struct gpio_drdy *g, const char *chip_path, const char *mag_line, const char *acc_line,
                   char *err, size_t cap);
void gpio_drdy_close(struct gpio_drdy *g);
/* The request's descriptor for poll(); -1 when no line is requested. */
int gpio_drdy_fd(const struct gpio_drdy *g);
/* After POLLIN: read the pending edge events and call fn for each rising edge.
 * Returns the count, or -1 on a read error. */
int gpio_drdy_dispatch(struct gpio_drdy *g, gpio_drdy_edge_fn fn, void *ctx);
/* 1 when the line is high now (a data-ready that was already up when requested gives no
 * edge); 0 low or unknown. */
int gpio_drdy_is_high(const struct gpio_drdy *g, enum gpio_drdy_line line);

#endif
