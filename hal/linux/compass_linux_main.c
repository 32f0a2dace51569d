/*
 * compass-linux — the compass firmware core as a Linux program (docs/linux.md). This file is
 * only the command line and the start-up; the HAL is linux_hal.c, the loop linux_loop.c.
 */
#include <stdio.h>

#include "firmware/app.h"
#include "firmware/build_id.h"
#include "linux_hal.h"
#include "linux_loop.h"
#include "linux_options.h"

#ifndef COMPASS_VERSION
#define COMPASS_VERSION "unknown"
#endif

/* The whole device state, static as on the board. */
static struct app g_app;
static struct linux_hal g_lh;
static struct hal g_hal;

int main(int argc, char **argv)
{
    struct linux_options o;
    char err[300];
    if (linux_options_parse(&o, argc, argv, err, sizeof err) != 0) {
        fprintf(stderr, "compass-linux: %s (--help for the options)\n", err);
        return LINUX_EXIT_USAGE;
    }
    if (o.help) {
        linux_options_usage(stdout);
        return LINUX_EXIT_OK;
    }
    if (o.version) {
        printf("compass-linux %s (build %s)\n", COMPASS_VERSION, compass_build_id);
        return LINUX_EXIT_OK;
    }
    int rc = linux_hal_open(&g_lh, &g_hal, &o);
    if (rc == LINUX_EXIT_OK) {
        app_init(&g_app, &g_hal);
        rc = linux_loop_run(&g_app, &g_lh, &o);
    }
    linux_hal_close(&g_lh);
    return rc;
}
