/* The stored records and what is derived from them: one owner for both. Every change of a
 * record that the correction chain depends on goes through here, so the model, the estimator
 * and the line speed can never disagree with the records. */
#include <string.h>

#include "calib/mounting.h"
#include "firmware/app_api.h"
#include "firmware/app_boot.h"
#include "firmware/factory_record_load.h"
#include "firmware/onsite_record_load.h"

/* The correction model follows the records: factory parameters, the active on-site
 * calibration, the mounting. A jump in any of them restarts the attitude estimator (it
 * would otherwise blend two different corrections). */
static void refresh_model(struct app *app)
{
    app->model.factory = app->factory.params;
    app->model.factory_ext = app->factory.ext;
    onsite_record_to_model(&app->onsite, &app->model);
    app->model.R_carrier_sensor = mounting_rotation(app->cfg.mount_index);
    attitude_estimator_reset(&app->est);
}

void app_apply_config(struct app *app)
{
    refresh_model(app);
    /* Only a real change of speed touches the line (it waits for queued output). */
    if (app->hal->serial_set_baud && app->line_baud != app->cfg.baud) {
        app->hal->serial_set_baud(app->hal->ctx, app->cfg.baud);
    }
    app->line_baud = app->cfg.baud;
}

void app_set_rate(struct app *app, uint16_t rate_hz)
{
    app->cfg.rate_hz = rate_hz;
    output_accum_reset(&app->accum);
    app->schedule_started = 0;
}

void app_set_factory_params(struct app *app, const struct factory_params *params)
{
    app->factory.params = *params;
    refresh_model(app);
}

void app_set_factory_extension(struct app *app, const struct factory_extension *ext)
{
    app->factory.ext = *ext;
    refresh_model(app);
}

void app_activate_onsite(struct app *app, const struct onsite_record *rec)
{
    app->onsite = *rec;
    refresh_model(app);
}

int app_decl_known(const struct app *app)
{
    return app->cfg.decl.mode != DECL_OFF;
}

/* Validity checks of each record type, as one signature. */
static int config_ok(const void *r) { return config_valid(r); }

/* Load a record into *dst only when it is present, of this format, and passes its own
 * field checks (flash is external input); otherwise *dst keeps its defaults. */
static enum param_load_status load_checked(const struct hal *hal, enum param_area area, uint16_t kind,
                                           uint16_t version, void *dst, size_t len, int (*valid)(const void *))
{
    union {
        struct config c;
    } scratch;
    if (len > sizeof scratch) {
        return PARAM_CORRUPT;
    }
    enum param_load_status st = param_store_load(hal, area, kind, version, &scratch, len);
    if (st == PARAM_LOADED) {
        if (!valid(&scratch)) {
            return PARAM_CORRUPT;
        }
        memcpy(dst, &scratch, len);
    }
    return st;
}

void app_load_stores(struct app *app)
{
    factory_record_nominal(&app->factory);
    onsite_record_none(&app->onsite);
    config_defaults(&app->cfg);
    app->factory_status = factory_record_load(app->hal, &app->factory); /* migrates version 1 */
    app->onsite_status = onsite_record_load(app->hal, &app->onsite); /* migrates version 1 */
    app->cfg_status = load_checked(app->hal, PARAM_AREA_CONFIG, CONFIG_RECORD_KIND, CONFIG_RECORD_VERSION,
                                   &app->cfg, sizeof app->cfg, config_ok);
    if (app->cfg_status == PARAM_OLD_VERSION) {
        app->cfg_status = config_load_v1(app->hal, &app->cfg);
    }
    app_apply_config(app);
}
