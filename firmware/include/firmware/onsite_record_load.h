/*
 * onsite_record_load.h — load the on-site record of any stored format version.
 *
 * Version 1 (no accelerometer offset) is the exact prefix of version 2, which appends the
 * on-site accelerometer offset; a version-1 record is read as such and migrated with a zero
 * offset (not estimated), so a field device keeps its calibration across the upgrade. Flash
 * is not rewritten by the migration; the next CAL,SAVE or CAL,CLEAR stores version 2.
 */
#ifndef FIRMWARE_ONSITE_RECORD_LOAD_H
#define FIRMWARE_ONSITE_RECORD_LOAD_H

#include "firmware/onsite_record.h"
#include "firmware/param_store.h"

#define ONSITE_RECORD_VERSION_1 1u

/* Load into *out (untouched unless PARAM_LOADED): the current version, else version 1
 * migrated. A record that fails onsite_record_valid is PARAM_CORRUPT. O(page) reads. */
enum param_load_status onsite_record_load(const struct hal *hal, struct onsite_record *out);

#endif
