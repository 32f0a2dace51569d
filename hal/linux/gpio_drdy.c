#include "gpio_drdy.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef COMPASS_HAVE_GPIOD
#include <gpiod.h>

int gpio_drdy_available(void) { return 1; }

static int resolve(struct gpiod_chip *chip, const char *spec, unsigned *offset)
{
    char *end;
    errno = 0;
    unsigned long v = strtoul(spec, &end, 10);
    if (*spec != '\0' && *end == '\0' && errno == 0 && v < 4096u) {
        *offset = (unsigned)v;
        return 0;
    }
    int o = gpiod_chip_get_line_offset_from_name(chip, spec);
    if (o < 0) {
        return -1;
    }
    *offset = (unsigned)o;
    return 0;
}

int gpio_drdy_open(struct gpio_drdy *g, const char *chip_path, const char *mag_line, const char *acc_line,
                   char *err, size_t cap)
{
    memset(g, 0, sizeof *g);
    const char *spec[GPIO_DRDY_LINES] = {mag_line, acc_line};
    static const char *const what[GPIO_DRDY_LINES] = {"--mag-drdy", "--acc-drdy"};
    struct gpiod_chip *chip = gpiod_chip_open(chip_path);
    if (!chip) {
        snprintf(err, cap, "cannot open GPIO chip %s: %s", chip_path, strerror(errno));
        return -1;
    }
    g->chip = chip;
    unsigned offsets[GPIO_DRDY_LINES];
    size_t n = 0;
    for (int i = 0; i < GPIO_DRDY_LINES; i++) {
        if (!spec[i]) {
            continue;
        }
        if (resolve(chip, spec[i], &g->offset[i]) != 0) {
            snprintf(err, cap, "GPIO chip %s has no line '%s' (%s)", chip_path, spec[i], what[i]);
            gpio_drdy_close(g);
            return -1;
        }
        if (n == 1 && offsets[0] == g->offset[i]) {
            snprintf(err, cap, "--mag-drdy and --acc-drdy name the same line %u", g->offset[i]);
            gpio_drdy_close(g);
            return -1;
        }
        g->have[i] = 1;
        offsets[n++] = g->offset[i];
    }
    if (n == 0) {
        return 0;
    }
    struct gpiod_line_settings *ls = gpiod_line_settings_new();
    struct gpiod_line_config *lc = gpiod_line_config_new();
    struct gpiod_request_config *rc = gpiod_request_config_new();
    int ok = ls && lc && rc;
    /* Data-ready is active high on both chips; the edge that matters is the rising one.
     * The time stamps come from CLOCK_MONOTONIC, the clock now_us is read from. */
    ok = ok && gpiod_line_settings_set_direction(ls, GPIOD_LINE_DIRECTION_INPUT) == 0;
    ok = ok && gpiod_line_settings_set_edge_detection(ls, GPIOD_LINE_EDGE_RISING) == 0;
    ok = ok && gpiod_line_settings_set_event_clock(ls, GPIOD_LINE_CLOCK_MONOTONIC) == 0;
    ok = ok && gpiod_line_config_add_line_settings(lc, offsets, n, ls) == 0;
    if (ok) {
        gpiod_request_config_set_consumer(rc, "compass-linux");
        gpiod_request_config_set_event_buffer_size(rc, 64);
        g->request = gpiod_chip_request_lines(chip, rc, lc);
    }
    int e = errno;
    gpiod_line_settings_free(ls);
    gpiod_line_config_free(lc);
    gpiod_request_config_free(rc);
    if (!g->request) {
        snprintf(err, cap, "cannot request data-ready line(s) on %s as rising-edge inputs: %s", chip_path,
                 strerror(e));
        gpio_drdy_close(g);
        return -1;
    }
    g->events = gpiod_edge_event_buffer_new(16);
    if (!g->events) {
        snprintf(err, cap, "GPIO edge event buffer: %s", strerror(errno));
        gpio_drdy_close(g);
        return -1;
    }
    return 0;
}

void gpio_drdy_close(struct gpio_drdy *g)
{
    if (g->events) {
        gpiod_edge_event_buffer_free(g->events);
    }
    if (g->request) {
        gpiod_line_request_release(g->request);
    }
    if (g->chip) {
        gpiod_chip_close(g->chip);
    }
    memset(g, 0, sizeof *g);
}

int gpio_drdy_fd(const struct gpio_drdy *g)
{
    return g->request ? gpiod_line_request_get_fd(g->request) : -1;
}

int gpio_drdy_dispatch(struct gpio_drdy *g, gpio_drdy_edge_fn fn, void *ctx)
{
    if (!g->request) {
        return 0;
    }
    int n = gpiod_line_request_read_edge_events(g->request, g->events, 16);
    if (n < 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        struct gpiod_edge_event *ev = gpiod_edge_event_buffer_get_event(g->events, (unsigned long)i);
        if (!ev || gpiod_edge_event_get_event_type(ev) != GPIOD_EDGE_EVENT_RISING_EDGE) {
            continue;
        }
        unsigned off = gpiod_edge_event_get_line_offset(ev);
        for (int l = 0; l < GPIO_DRDY_LINES; l++) {
            if (g->have[l] && g->offset[l] == off) {
                g->edges[l]++;
                fn(ctx, (enum gpio_drdy_line)l, gpiod_edge_event_get_timestamp_ns(ev));
            }
        }
    }
    return n;
}

int gpio_drdy_is_high(const struct gpio_drdy *g, enum gpio_drdy_line line)
{
    if (!g->request || !g->have[line]) {
        return 0;
    }
    return gpiod_line_request_get_value(g->request, g->offset[line]) == GPIOD_LINE_VALUE_ACTIVE;
}

#else /* built without libgpiod 2 */

int gpio_drdy_available(void) { return 0; }

int gpio_drdy_open(struct gpio_drdy *g, const char *chip_path, const char *mag_line, const char *acc_line,
                   char *err, size_t cap)
{
    (void)mag_line;
    (void)acc_line;
    memset(g, 0, sizeof *g);
    snprintf(err, cap, "GPIO chip %s: compass-linux was built without libgpiod 2 "
             "(install libgpiod-dev from bookworm-backports and rebuild)", chip_path);
    return -1;
}

void gpio_drdy_close(struct gpio_drdy *g) { memset(g, 0, sizeof *g); }
int gpio_drdy_fd(const struct gpio_drdy *g) { (void)g; return -1; }
int gpio_drdy_dispatch(struct gpio_drdy *g, gpio_drdy_edge_fn fn, void *ctx)
{
    (void)g;
    (void)fn;
    (void)ctx;
    return 0;
}
int gpio_drdy_is_high(const struct gpio_drdy *g, enum gpio_drdy_line line)
{
    (void)g;
    (void)line;
    return 0;
}
#endif
