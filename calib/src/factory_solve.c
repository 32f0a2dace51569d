/* The factory solve: checks, both sensors, alignment, temperature, references. */
#include "calib/factory_solve.h"

#include <math.h>
#include <string.h>

#include "calib/angles.h"
#include "calib/attitude.h"
#include "calib/cal_rotation.h"
#include "calib/ellipsoid_fit.h"
#include "factory_solve_internal.h"
#include "calib/trig.h"

#define RAD_TO_DEG 57.29577951308232f
/* Usable reference headings: below this |pitch| the heading is well defined. */
#define HEADING_REF_MAX_PITCH_DEG 60.0f
/* Drift terms need each temperature half to hold this many positions / faces. */
#define DRIFT_MIN_POSITIONS 4
#define DRIFT_OFFSET_MIN_FACES 4

static const char *const reason_names[FACTORY_REASON_COUNT] = {
    "OK", "TOO_FEW_POSITIONS", "TOO_FEW_FACES", "COPLANAR", "FIELD_NOT_UNIFORM", "GRAVITY_RESIDUAL",
    "FIELD_IMPLAUSIBLE", "MIXED_REFERENCES", "REFERENCE_MISMATCH", "POOR_COVERAGE", "PARAMS_IMPLAUSIBLE",
    "NUMERICAL", "INVALID_INPUT"};

const char *factory_reason_name(enum factory_reason r)
{
    return ((unsigned)r < FACTORY_REASON_COUNT) ? reason_names[r] : "UNKNOWN";
}

static int position_valid(const struct factory_position *p)
{
    if (!vec3f_is_finite(p->mag_raw_ut) || !vec3f_is_finite(p->acc_raw_g) || !(vec3f_norm(p->acc_raw_g) > 0.1f) ||
        !(vec3f_norm(p->acc_raw_g) < 4.0f) || !(vec3f_norm(p->mag_raw_ut) < ELLIPSOID_MAX_SAMPLE_UT)) {
        return 0;
    }
    if (!p->has_ref) {
        return 1;
    }
    return p->ref_pitch_deg >= -90.0f && p->ref_pitch_deg <= 90.0f && p->ref_roll_deg > -180.001f &&
           p->ref_roll_deg <= 180.0f && p->ref_heading_deg >= 0.0f && p->ref_heading_deg < 360.0f;
}

/* Smallest/largest eigenvalue ratio of the directions' scatter (0: in one plane). */
static float direction_spread(const vec3f_t *v, int n)
{
    struct ellipsoid_acc acc;
    ellipsoid_acc_init(&acc, 1.0f);
    for (int i = 0; i < n; i++) {
        float len = vec3f_norm(v[i]);
        if (len > 0.0f) {
            (void)ellipsoid_acc_add(&acc, vec3f_scale(v[i], 1.0f / len));
        }
    }
    return ellipsoid_acc_spread_ratio(&acc);
}

/* Which drift terms these temperatures determine: both halves about the mid temperature
 * must hold enough positions (offsets) and all six faces (gains too). */
static void drift_terms(const struct factory_position *pos, int n, float tmin, float tmax, int *offset, int *gain)
{
    *offset = *gain = 0;
    if (!(tmax - tmin >= FACTORY_MIN_TEMP_SPAN_C)) {
        return;
    }
    const float mid = 0.5f * (tmin + tmax);
    unsigned mask[2] = {0u, 0u};
    int count[2] = {0, 0}, faces[2] = {0, 0};
    for (int i = 0; i < n; i++) {
        int h = pos[i].temp_c > mid;
        unsigned m = 0;
        (void)factory_faces_visited(&pos[i], 1, &m);
        mask[h] |= m;
        count[h]++;
    }
    for (int h = 0; h < 2; h++) {
        for (int k = 0; k < 6; k++) {
            faces[h] += (int)((mask[h] >> k) & 1u);
        }
    }
    int enough = count[0] >= DRIFT_MIN_POSITIONS && count[1] >= DRIFT_MIN_POSITIONS;
    *offset = enough && faces[0] >= DRIFT_OFFSET_MIN_FACES && faces[1] >= DRIFT_OFFSET_MIN_FACES;
    *gain = *offset && faces[0] == 6 && faces[1] == 6;
}

/* A sensor not solved keeps its parameters, moved to the new reference temperature:
 * k(1 + γ(T − t0)) = k(1 + γΔ)·(1 + γ/(1 + γΔ)·(T − t1)), Δ = t1 − t0. */
static void rereference(struct factory_axis_params *p, struct factory_axis_drift *d, float delta_c)
{
    float *k[3] = {&p->gain.x, &p->gain.y, &p->gain.z};
    float *o[3] = {&p->offset.x, &p->offset.y, &p->offset.z};
    float *g[3] = {&d->gain_per_c.x, &d->gain_per_c.y, &d->gain_per_c.z};
    const float od[3] = {d->offset_per_c.x, d->offset_per_c.y, d->offset_per_c.z};
    for (int i = 0; i < 3; i++) {
        float s = 1.0f + *g[i] * delta_c;
        *k[i] *= s;
        *g[i] /= s;
        *o[i] += od[i] * delta_c;
    }
}

/* Fit results → eq. 4/5 parameters. */
static int to_axis_params(const struct factory_sensor_fit *f, struct factory_axis_params *p,
                          struct factory_axis_drift *d)
{
    if (factory_decompose_lower(&f->l, &p->gain, &p->nonorth_rad) != 0) {
        return -1;
    }
    p->offset = vec3f(-p->gain.x * f->h_out.x, -p->gain.y * f->h_out.y, -p->gain.z * f->h_out.z);
    d->offset_per_c = vec3f(-p->gain.x * f->e_per_c.x, -p->gain.y * f->e_per_c.y, -p->gain.z * f->e_per_c.z);
    d->gain_per_c = f->gamma_per_c;
    return 0;
}

static enum factory_reason check_inputs(const struct factory_position *pos, int n,
                                        const struct factory_solve_options *opt, vec3f_t *dirs,
                                        struct factory_solve_result *out)
{
    if (n < 0 || n > FACTORY_MAX_POSITIONS || (!opt->solve_acc && !opt->solve_mag) || !isfinite(opt->field_ut)) {
        return FACTORY_FAIL_INVALID_INPUT;
    }
    int refs = 0;
    out->temp_min_c = INFINITY;
    out->temp_max_c = -INFINITY;
    for (int i = 0; i < n; i++) {
        if (!position_valid(&pos[i])) {
            return FACTORY_FAIL_INVALID_INPUT;
        }
        refs += pos[i].has_ref != 0;
        if (isfinite(pos[i].temp_c)) {
            out->temp_min_c = fminf(out->temp_min_c, pos[i].temp_c);
            out->temp_max_c = fmaxf(out->temp_max_c, pos[i].temp_c);
        }
    }
    out->faces = factory_faces_visited(pos, n, NULL);
    if (n < FACTORY_MIN_POSITIONS) {
        return FACTORY_FAIL_TOO_FEW_POSITIONS;
    }
    if (refs != 0 && refs != n) {
        return FACTORY_FAIL_MIXED_REFERENCES;
    }
    for (int i = 0; i < n; i++) {
        dirs[i] = pos[i].acc_raw_g;
    }
    if (direction_spread(dirs, n) < ELLIPSOID_MIN_SPREAD_RATIO) {
        return FACTORY_FAIL_COPLANAR;
    }
    if (out->faces < 6) {
        return FACTORY_FAIL_TOO_FEW_FACES;
    }
    if (opt->solve_mag) {
        for (int i = 0; i < n; i++) {
            dirs[i] = pos[i].mag_raw_ut;
        }
        if (direction_spread(dirs, n) < ELLIPSOID_MIN_SPREAD_RATIO) {
            return FACTORY_FAIL_COPLANAR;
        }
    }
    return FACTORY_OK;
}

/* Heading against the fixture's reference headings: offset (mean) and RMS about it. */
static void heading_check(const struct factory_position *pos, int n, const vec3f_t *acc_b, const vec3f_t *mag_b,
                          float *diff, struct factory_solve_result *out)
{
    float s = 0.0f, c = 0.0f;
    int k = 0;
    for (int i = 0; i < n; i++) {
        if (!pos[i].has_ref || fabsf(pos[i].ref_pitch_deg) > HEADING_REF_MAX_PITCH_DEG) {
            continue;
        }
        struct attitude att;
        attitude_compute(acc_b[i], mag_b[i], &att);
        if (att.flags & ATT_HEADING_UNDEFINED) {
            continue;
        }
        diff[k] = angle_wrap_180(att.heading_deg - pos[i].ref_heading_deg);
        s += trig_sinf(diff[k] / RAD_TO_DEG);
        c += trig_cosf(diff[k] / RAD_TO_DEG);
        k++;
    }
    out->heading_ref_count = k;
    out->heading_offset_deg = NAN;
    out->heading_ref_rms_deg = NAN;
    if (k == 0) {
        return;
    }
    float mean = atan2f(s, c) * RAD_TO_DEG;
    float ss = 0.0f;
    for (int i = 0; i < k; i++) {
        float d = angle_wrap_180(diff[i] - mean);
        ss += d * d;
    }
    out->heading_offset_deg = mean;
    out->heading_ref_rms_deg = sqrtf(ss / (float)k);
}

enum factory_reason factory_solve_stage_begin(struct factory_solve_job *j, const struct factory_position *pos, int n,
                                              const struct factory_solve_options *opt,
                                              struct factory_solve_work *work, struct factory_solve_result *out)
{
    j->pos = pos;
    j->n = n;
    j->opt = opt;
    j->work = work;
    j->out = out;
    j->fitting = 0;
    memset(out, 0, sizeof *out);
    out->positions = n;
    out->ref_tilt_rms_deg = NAN;
    out->heading_offset_deg = NAN;
    out->heading_ref_rms_deg = NAN;
    out->dip_deg = NAN;
    out->dip_rms_deg = NAN;
    out->params = opt->current;
    out->ext = opt->current_ext;
    out->reason = check_inputs(pos, n, opt, work->a, out);
    if (out->reason != FACTORY_OK) {
        return out->reason;
    }
    const int have_temp = out->temp_max_c >= out->temp_min_c;
    int all_temp = have_temp;
    float tsum = 0.0f;
    for (int i = 0; i < n; i++) {
        all_temp = all_temp && isfinite(pos[i].temp_c);
        tsum += isfinite(pos[i].temp_c) ? pos[i].temp_c : 0.0f;
    }
    int drift_offset = 0, drift_gain = 0;
    if (all_temp) {
        drift_terms(pos, n, out->temp_min_c, out->temp_max_c, &drift_offset, &drift_gain);
    }
    /* The new reference temperature: the mean of the positions' (0.1 °C). */
    const float t_ref = all_temp ? roundf(tsum / (float)n * 10.0f) * 0.1f : opt->current_ext.ref_temp_c;
    const float delta_ref = t_ref - opt->current_ext.ref_temp_c;
    rereference(&out->params.acc, &out->ext.acc, delta_ref);
    rereference(&out->params.mag, &out->ext.mag, delta_ref);
    out->ext.ref_temp_c = t_ref;

    float *dt = work->dt_c;
    for (int i = 0; i < n; i++) {
        dt[i] = all_temp ? pos[i].temp_c - t_ref : 0.0f;
    }
    j->all_temp = all_temp;
    j->drift_offset = drift_offset;
    j->drift_gain = drift_gain;
    j->t_ref = t_ref;
    return FACTORY_OK;
}

/* Accelerometer: eq. 5, |g| = 1. Magnetometer: eq. 4 in a uniform field. The algebraic
 * start of the sensor's fit (nothing when that sensor is not solved). */
enum factory_reason factory_solve_stage_sensor_start(struct factory_solve_job *j, int mag)
{
    const struct factory_position *pos = j->pos;
    const int n = j->n;
    struct factory_solve_result *out = j->out;
    vec3f_t *v = j->work->a;
    j->fitting = 0;
    if (!mag) {
        if (!j->opt->solve_acc) {
            return FACTORY_OK;
        }
        for (int i = 0; i < n; i++) {
            v[i] = pos[i].acc_raw_g;
        }
        out->reason = factory_fit_sensor_begin(&j->fit, v, j->work->dt_c, n, 1.0f, 1.0f, j->drift_offset,
                                               j->drift_gain, j->work);
    } else {
        if (!j->opt->solve_mag) {
            return FACTORY_OK;
        }
        float mean_len = 0.0f;
        for (int i = 0; i < n; i++) {
            v[i] = pos[i].mag_raw_ut;
            mean_len += vec3f_norm(v[i]) / (float)n;
        }
        const float m_known = j->opt->field_ut > 0.0f ? j->opt->field_ut : 0.0f;
        out->reason = factory_fit_sensor_begin(&j->fit, v, j->work->dt_c, n, m_known,
                                               m_known > 0.0f ? m_known : mean_len, j->drift_offset, j->drift_gain,
                                               j->work);
    }
    j->fitting = (out->reason == FACTORY_OK);
    return out->reason;
}

int factory_solve_stage_sensor_iterate(struct factory_solve_job *j)
{
    return j->fitting && factory_fit_sensor_iterate(&j->fit);
}

enum factory_reason factory_solve_stage_acc_finish(struct factory_solve_job *j)
{
    const struct factory_position *pos = j->pos;
    const int n = j->n;
    const struct factory_solve_options *opt = j->opt;
    struct factory_solve_work *work = j->work;
    struct factory_solve_result *out = j->out;
    const float *dt = work->dt_c;
    vec3f_t *acc_s = work->acc_s;
    if (j->fitting) {
        struct factory_sensor_fit f;
        j->fitting = 0;
        out->reason = factory_fit_sensor_finish(&j->fit, &f);
        if (out->reason != FACTORY_OK) {
            return out->reason;
        }
        out->acc.rms = f.rms;
        out->acc.iterations = f.iterations;
        out->acc.drift_offset = j->drift_offset;
        out->acc.drift_gain = j->drift_gain;
        if (f.rms > FACTORY_ACC_MAX_RMS_G) {
            out->reason = FACTORY_FAIL_GRAVITY_RESIDUAL;
            return out->reason;
        }
        if (to_axis_params(&f, &out->params.acc, &out->ext.acc) != 0) {
            out->reason = FACTORY_FAIL_NUMERICAL;
            return out->reason;
        }
    }
    for (int i = 0; i < n; i++) {
        acc_s[i] = factory_apply_axis_at(&out->params.acc, &out->ext.acc, dt[i], pos[i].acc_raw_g);
    }

    /* Accelerometer → board from the fixture's pitch and roll. */
    mat3f_t rab = factory_rotation_zyx(out->ext.acc_align_rad);
    if (pos[0].has_ref && opt->solve_acc) {
        vec3f_t *a = work->a, *g = work->b;
        for (int i = 0; i < n; i++) {
            a[i] = vec3f_scale(acc_s[i], 1.0f / vec3f_norm(acc_s[i]));
            g[i] = factory_gravity_from_angles(pos[i].ref_pitch_deg, pos[i].ref_roll_deg);
        }
        if (factory_absolute_orientation(a, g, n, &rab) != 0) {
            out->reason = FACTORY_FAIL_POOR_COVERAGE;
            return out->reason;
        }
        float ss = 0.0f;
        for (int i = 0; i < n; i++) {
            vec3f_t ra = mat3f_mul_vec(&rab, a[i]);
            float ang = atan2f(vec3f_norm(vec3f_cross(ra, g[i])), vec3f_dot(ra, g[i])) * RAD_TO_DEG;
            ss += ang * ang;
        }
        out->ref_tilt_rms_deg = sqrtf(ss / (float)n);
        out->acc_align_observed = 1;
        if (out->ref_tilt_rms_deg > FACTORY_MAX_REF_RMS_DEG) {
            out->reason = FACTORY_FAIL_REFERENCE_MISMATCH;
            return out->reason;
        }
        out->ext.acc_align_rad = factory_rotation_zyx_angles(&rab);
    }
    j->rab = rab;
    return FACTORY_OK;
}

/* The magnetometer's results, then the dip invariant for mag → accel. */
enum factory_reason factory_solve_stage_mag_finish(struct factory_solve_job *j)
{
    const struct factory_position *pos = j->pos;
    const int n = j->n;
    const struct factory_solve_options *opt = j->opt;
    struct factory_solve_work *work = j->work;
    struct factory_solve_result *out = j->out;
    const float *dt = work->dt_c;
    vec3f_t *acc_s = work->acc_s, *mag_s = work->mag_s;
    mat3f_t rma = out->params.mag_to_acc;
    if (opt->solve_mag) {
        struct factory_sensor_fit f;
        const float m_known = opt->field_ut > 0.0f ? opt->field_ut : 0.0f;
        j->fitting = 0;
        out->reason = factory_fit_sensor_finish(&j->fit, &f);
        if (out->reason != FACTORY_OK) {
            return out->reason;
        }
        out->mag.rms = f.rms;
        out->mag.iterations = f.iterations;
        out->mag.drift_offset = j->drift_offset;
        out->mag.drift_gain = j->drift_gain;
        out->field_ut = f.m;
        out->field_known = m_known > 0.0f;
        if (!(f.natural_m > 10.0f && f.natural_m < 100.0f) ||
            (m_known > 0.0f && fabsf(f.natural_m - m_known) > FACTORY_MAX_FIELD_DEV_FRAC * m_known)) {
            out->reason = FACTORY_FAIL_FIELD_IMPLAUSIBLE;
            return out->reason;
        }
        if (f.rms > FACTORY_MAG_MAX_RMS_FRAC * f.m) {
            out->reason = FACTORY_FAIL_FIELD_NOT_UNIFORM;
            return out->reason;
        }
        if (to_axis_params(&f, &out->params.mag, &out->ext.mag) != 0) {
            out->reason = FACTORY_FAIL_NUMERICAL;
            return out->reason;
        }
        for (int i = 0; i < n; i++) {
            mag_s[i] = factory_apply_axis_at(&out->params.mag, &out->ext.mag, dt[i], pos[i].mag_raw_ut);
        }
        struct cal_rotation_result rot;
        enum cal_reason cr = cal_rotation_solve(NULL, vec3f(0, 0, 0), mag_s, acc_s, n, 10, &rot);
        if (cr != CAL_OK) {
            out->reason = (cr == CAL_FAIL_NUMERICAL) ? FACTORY_FAIL_PARAMS_IMPLAUSIBLE : FACTORY_FAIL_NUMERICAL;
            return out->reason;
        }
        out->dip_deg = rot.dip_deg;
        out->dip_rms_deg = rot.residual_rms / trig_cosf(rot.dip_deg / RAD_TO_DEG) * RAD_TO_DEG;
        out->mag_align_axes = rot.observed_axes;
        if (!(out->dip_rms_deg <= FACTORY_MAX_DIP_RMS_DEG)) {
            out->reason = FACTORY_FAIL_FIELD_NOT_UNIFORM;
            return out->reason;
        }
        rma = rot.r;
        out->params.mag_to_acc = rma;
    } else {
        for (int i = 0; i < n; i++) {
            mag_s[i] = factory_apply_axis_at(&out->params.mag, &out->ext.mag, dt[i], pos[i].mag_raw_ut);
        }
    }
    j->rma = rma;
    return FACTORY_OK;
}

void factory_solve_stage_end(struct factory_solve_job *j)
{
    const struct factory_position *pos = j->pos;
    const int n = j->n;
    struct factory_solve_work *work = j->work;
    struct factory_solve_result *out = j->out;
    const vec3f_t *acc_s = work->acc_s, *mag_s = work->mag_s;
    if (pos[0].has_ref) {
        vec3f_t *acc_b = work->a, *mag_b = work->b;
        mat3f_t rmb = mat3f_mul(&j->rab, &j->rma);
        for (int i = 0; i < n; i++) {
            acc_b[i] = mat3f_mul_vec(&j->rab, acc_s[i]);
            mag_b[i] = mat3f_mul_vec(&rmb, mag_s[i]);
        }
        heading_check(pos, n, acc_b, mag_b, work->tau, out);
    }
    if (!factory_params_valid(&out->params) || !factory_extension_valid(&out->ext)) {
        out->reason = FACTORY_FAIL_PARAMS_IMPLAUSIBLE;
    }
}

void factory_solve(const struct factory_position *pos, int n, const struct factory_solve_options *opt,
                   struct factory_solve_work *work, struct factory_solve_result *out)
{
    struct factory_solve_job j;
    if (factory_solve_stage_begin(&j, pos, n, opt, work, out) != FACTORY_OK ||
        factory_solve_stage_sensor_start(&j, 0) != FACTORY_OK) {
        return;
    }
    while (factory_solve_stage_sensor_iterate(&j)) {
    }
    if (factory_solve_stage_acc_finish(&j) != FACTORY_OK || factory_solve_stage_sensor_start(&j, 1) != FACTORY_OK) {
        return;
    }
    while (factory_solve_stage_sensor_iterate(&j)) {
    }
    if (factory_solve_stage_mag_finish(&j) == FACTORY_OK) {
        factory_solve_stage_end(&j);
    }
}
