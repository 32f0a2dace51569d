/* SET,DECL,AUTO,<lat>,<lon>,<alt_m>,<yyyy-mm-dd> (ICD §5): declination from WMM2025 on the
 * device. Reply: $PMCL,ACK,SET,DECL,AUTO,<D deg>,<I deg>,<F nT>,<zone>[,DATE_OUTSIDE_MODEL]. */
#include "calib/wmm.h"
#include "firmware/command_args.h"
#include "firmware/reply.h"

static int digits(const char *s, int n, int32_t *out)
{
    int32_t v = 0;
    for (int i = 0; i < n; i++) {
        if (s[i] < '0' || s[i] > '9') {
            return 0;
        }
        v = v * 10 + (s[i] - '0');
    }
    *out = v;
    return 1;
}

/* Strict "yyyy-mm-dd". The calendar check is wmm_date_to_decimal_year's. */
static int parse_date(const struct args *a, int i, int32_t *y, int32_t *m, int32_t *d)
{
    int k = a->base + i;
    if (k >= a->f->count || a->f->len[k] != 10) {
        return 0;
    }
    const char *s = a->f->field[k];
    return s[4] == '-' && s[7] == '-' && digits(s, 4, y) && digits(s + 5, 2, m) && digits(s + 8, 2, d);
}

void commands_set_decl_auto(struct app *app, struct args *a)
{
    float lat, lon, alt, year_dec;
    int32_t y, m, d;
    if (argc_left(a) != 4 || !arg_float(a, 0, &lat) || !arg_float(a, 1, &lon) || !arg_float(a, 2, &alt)) {
        reply_error(app, ERR_BAD_ARG, "DECL_AUTO_LAT_LON_ALT_DATE");
        return;
    }
    if (!(lat >= -90.0f && lat <= 90.0f) || !(lon >= -180.0f && lon <= 180.0f)) {
        reply_error(app, ERR_BAD_ARG, "LAT_OR_LON_OUT_OF_RANGE");
        return;
    }
    if (!(alt >= WMM_ALT_MIN_M && alt <= WMM_ALT_MAX_M)) {
        reply_error(app, ERR_BAD_ARG, "ALT_OUT_OF_RANGE");
        return;
    }
    if (!parse_date(a, 3, &y, &m, &d) || wmm_date_to_decimal_year((int)y, (int)m, (int)d, &year_dec) != WMM_OK) {
        reply_error(app, ERR_BAD_ARG, "DATE_YYYY-MM-DD");
        return;
    }
    struct wmm_result w;
    int rc = wmm_evaluate(lat, lon, alt, year_dec, &w);
    if (rc < 0) {
        reply_error(app, ERR_BAD_ARG, "WMM_INPUT_REJECTED");
        return;
    }
    struct decl_config *dc = &app->cfg.decl;
    dc->mode = DECL_AUTO;
    dc->decl_deg = w.decl_deg;
    dc->lat_deg = lat;
    dc->lon_deg = lon;
    dc->alt_m = alt;
    dc->year = (int16_t)y;
    dc->month = (uint8_t)m;
    dc->day = (uint8_t)d;
    dc->zone = (uint8_t)w.zone;
    dc->field_ut = w.f_nt * 0.001f;
    dc->dip_deg = w.incl_deg;

    static const char *const zones[] = {"NORMAL", "CAUTION", "BLACKOUT"};
    struct reply r;
    reply_begin(&r, "ACK");
    reply_field(&r, "SET");
    reply_field(&r, "DECL");
    reply_field(&r, "AUTO");
    reply_field_fixed(&r, w.decl_deg, 2);
    reply_field_fixed(&r, w.incl_deg, 2);
    reply_field_fixed(&r, w.f_nt, 0);
    reply_field(&r, zones[w.zone]);
    if (rc == WMM_WARN_DATE_OUTSIDE_MODEL) {
        reply_field(&r, "DATE_OUTSIDE_MODEL");
    }
    reply_send(app, &r);
}
