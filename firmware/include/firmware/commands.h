/*
 * commands.h — the $PMCL command set of ICD §5 and §8.
 */
#ifndef FIRMWARE_COMMANDS_H
#define FIRMWARE_COMMANDS_H

#include "firmware/app_state.h"

/* Handle one received line (no line end). Always answers exactly one reply, except for the
 * multi-sentence INFO. */
void commands_handle_line(struct app *app, const char *line);

/* Report a calibration session event (POINT done/refused, PROGRESS, automatic END). */
void cal_report_event(struct app *app, enum cal_event ev);
/* $PMCL,CAL,RESULT,... of the session's last solve. */
void cal_send_result(struct app *app);

#endif
