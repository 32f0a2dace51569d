/*
 * app_state.h — the firmware's state: one statically allocated struct app per device.
 *
 * Owners: the stored records (cfg, factory, onsite) are written only through app_api.h,
 * which re-derives what depends on them (the correction model, the attitude estimator); the
 * calibration sessions own their structs and are driven through their own APIs.
 */
#ifndef FIRMWARE_APP_STATE_H
#define FIRMWARE_APP_STATE_H

#include <stddef.h>
#include <stdint.h>

#include "calib/attitude_estimator.h"
#include "calib/compass_model.h"
#include "calib/vec3.h"
#include "firmware/app_can.h"
#include "firmware/cal_session.h"
#include "firmware/config.h"
#include "firmware/factory_record.h"
#include "firmware/factory_session.h"
#include "firmware/line_reader.h"
#include "firmware/onsite_record.h"
#include "firmware/output_frame.h"
#include "firmware/param_store.h"
#include "firmware/sample_screen.h"
#include "firmware/status_judge.h"
#include "firmware/unlock_backoff.h"
#include "hal/hal.h"

/* What the main loop counts; reported by $PMCL,INFO. */
struct app_counters {
    uint32_t samples;          /* samples read from the HAL */
    uint32_t sensor_errors;    /* sensor reads that failed (sample lost) */
    uint32_t tx_dropped_bytes; /* serial bytes the HAL could not take */
    uint32_t rx_lines;         /* command lines received */
    /* issue 11: $PMCL,STATUS */
    uint32_t rejected_mag_range;  /* magnetometer readings implausible (sample_screen.h) */
    uint32_t rejected_acc_range;  /* accelerometer readings implausible */
    uint32_t rejected_frozen;     /* magnetometer readings frozen */
    uint32_t rejected_saturated;  /* readings the driver flagged saturated */
    uint32_t sensor_lost;         /* gaps without any sample (each counted once) */
    uint32_t serial_errors;       /* input lines refused: too long, bad bytes, checksum */
    uint32_t flash_errors;        /* saves that failed (ERR,8) */
};

struct app {
    const struct hal *hal;

    /* stored records, as loaded (or defaults), and what each store held at boot */
    struct config cfg;
    struct factory_record factory;
    struct onsite_record onsite;
    enum param_load_status cfg_status, factory_status, onsite_status;

    /* derived from the records by app_api.h (never written elsewhere) */
    struct compass_model model;
    struct attitude_estimator est;   /* SET,FILTER: heading/pitch/roll with rates (restarted with the model) */
    uint32_t line_baud;              /* the speed the serial line was last set to (0: none) */

    /* serial input and the output interval */
    struct line_reader rx;
    struct output_accum accum;
    uint64_t next_output_us;
    int schedule_started;
    uint64_t last_sample_t_us;       /* time of the latest sample processed */
    struct sample_screen screen;     /* frozen-value state (sample_screen.h) */
    struct status_accum status;      /* the interval's status letters (status_judge.h) */
    int sensor_lost;                 /* no sample for longer than APP_SENSOR_LOST_US */
    uint8_t reset_cause;             /* enum hal_reset_cause, read at boot */

    uint8_t factory_unlocked;        /* ICD §8: cleared on every boot */
    struct unlock_backoff unlock_backoff; /* wrong UNLOCK codes (RAM: cleared on boot) */
    /* The on-site (ICD §5 CAL) and the factory (ICD §8 FACTORY,START..END) sessions never
     * run together: one RAM area. The state word both start with says which one is open
     * (the two enums' values are apart; 0 is IDLE for both); each START is refused while
     * the other session is open (app_cal_session_open / app_factory_session_open). */
    union {
        struct cal_session cal;
        struct factory_session factory_cal;
    };
    struct app_counters counters;
    struct app_can can;              /* NMEA 2000 node (app_can.c) */
};

_Static_assert(offsetof(struct cal_session, state) == 0 && offsetof(struct factory_session, state) == 0 &&
                   sizeof(enum cal_session_state) == sizeof(enum factory_session_state),
               "the session union needs both states at its start");

/* The shared session area holds an on-site session (collecting, solving or holding its
 * result) / a factory session. */
static inline int app_cal_session_open(const struct app *app)
{
    return app->cal.state == CAL_SESSION_COLLECTING || app->cal.state == CAL_SESSION_SOLVED ||
           app->cal.state == CAL_SESSION_SOLVING;
}
static inline int app_factory_session_open(const struct app *app)
{
    return app->factory_cal.state == FACTORY_SESSION_COLLECTING || app->factory_cal.state == FACTORY_SESSION_SOLVED ||
           app->factory_cal.state == FACTORY_SESSION_SOLVING;
}

/* A calibration solve job runs (cal_solve_job.h): the command readers hold their input. */
static inline int app_solve_busy(const struct app *app)
{
    return app->cal.state == CAL_SESSION_SOLVING || app->factory_cal.state == FACTORY_SESSION_SOLVING;
}

#endif /* FIRMWARE_APP_STATE_H */
