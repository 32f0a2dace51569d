/*
 * app_internal.h — what the command handlers use of the main loop.
 */
#ifndef FIRMWARE_APP_INTERNAL_H
#define FIRMWARE_APP_INTERNAL_H

#include "firmware/app_state.h"

/* Apply a changed configuration to the running state (mount rotation, schedule). */
void app_config_changed(struct app *app);
/* Restart the output interval at the next sample (after a rate change). */
void app_restart_schedule(struct app *app);
/* Is a declination known (manual or computed)? */
int app_decl_known(const struct app *app);

#endif
