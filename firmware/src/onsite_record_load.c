#include "firmware/onsite_record_load.h"

#include <stddef.h>
#include <string.h>

/* The migration relies on version 1 being the exact prefix of version 2. */
_Static_assert(offsetof(struct onsite_record, acc_offset_g) == ONSITE_RECORD_V1_BYTES,
               "on-site record version 2 appends to version 1");

enum param_load_status onsite_record_load(const struct hal *hal, struct onsite_record *out)
{
    struct onsite_record rec;
    enum param_load_status st =
        param_store_load(hal, PARAM_AREA_ONSITE, ONSITE_RECORD_KIND, ONSITE_RECORD_VERSION, &rec, sizeof rec);
    if (st == PARAM_OLD_VERSION) {
        /* Version 1: read it in place and give it the zero (not estimated) offset. */
        memset(&rec, 0, sizeof rec);
        st = param_store_load(hal, PARAM_AREA_ONSITE, ONSITE_RECORD_KIND, ONSITE_RECORD_VERSION_1, &rec,
                              ONSITE_RECORD_V1_BYTES);
        if (st != PARAM_LOADED) {
            return PARAM_OLD_VERSION; /* some other format: keep saying so */
        }
    }
    if (st != PARAM_LOADED) {
        return st;
    }
    if (!onsite_record_valid(&rec)) {
        return PARAM_CORRUPT;
    }
    *out = rec;
    return PARAM_LOADED;
}
