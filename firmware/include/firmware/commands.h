/*
 * commands.h — the $PMCL command set of ICD §5 and §8.
 */
#ifndef FIRMWARE_COMMANDS_H
#define FIRMWARE_COMMANDS_H

#include "firmware/app_state.h"

/* Handle one received line (no line end). Always answers exactly one reply, except for the
 * multi-sentence INFO. */
void commands_handle_line(struct app *app, const char *line);

#endif
