/*
 * cal_space_moments.h — the SPACE_POINTS / SPACE_ROTATION solve in O(1) memory: the same
 * pipeline as cal_space_solve (cal_space.h) — both models, parsimony, checks, rotation,
 * prediction, eq. 8 result — from the accumulators alone, no retained points:
 *   ellipsoid and sphere: algebraic solve, then the refinement on the moments
 *     (ellipsoid_moments.h), residual RMS from the moments;
 *   rotation: the g⊗m moments (cal_rotation_acc.h; static points with the on-site
 *     accelerometer offset taken out);
 *   prediction: the covariance from the moments' normal matrix (cal_predict.h);
 *   coverage: given by the caller (its direction cells, cal_direction_cells.h).
 *
 * Session (the firmware owns the state; each step one call):
 *     ellipsoid_acc_add(&acc, m); cal_rotation_acc_add(&rot, m, a); cal_direction_cells_add(...)
 *     [SPACE_POINTS: cal_rotation_acc_static_add(&rot_static, m, a) instead, and
 *      cal_acc_offset_add(&acc_off, a) ... cal_acc_offset_solve(...)]
 *     cal_space_solve_moments(&acc, &rot.h (or &rot_static.h), &opt, &result)
 */
#ifndef CALIB_CAL_SPACE_MOMENTS_H
#define CALIB_CAL_SPACE_MOMENTS_H

#include "calib/cal_predict.h"
#include "calib/cal_rotation_acc.h"
#include "calib/cal_space.h"
#include "calib/ellipsoid_fit.h"

/* opt as for cal_space_solve: expected field, tolerances, min_points, recover_rotation,
 * refine_iterations, point_noise_ut, max_predicted_error_deg, acc_offset_g (static
 * accumulators only) and its error; rotation_mag_ut/acc_g and rotation_acc are ignored (rot
 * is the rotation's accumulator, either form through its head: &acc.h; NULL: no rotation
 * step). coverage_pct: the caller's
 * figure, copied to the quality. Same reasons as cal_space_solve; a rotation that cannot be
 * solved, or whose dip residual RMS exceeds CAL_ROTATION_MAX_RESIDUAL or standard error
 * CAL_ROTATION_MAX_STD_ERR_DEG, is left out (NOROT). quality.points_refined = 0.
 * Stack < 2 KB; O(refine_iterations · 10³) flops, independent of the sample count. */
enum cal_reason cal_space_solve_moments(const struct ellipsoid_acc *acc, const struct cal_rotation_acc_head *rot,
                                        const struct cal_space_options *opt, float coverage_pct,
                                        struct cal_result *out);

/* The same solve in stages, for a caller that spreads it over main-loop passes (the
 * firmware's solve job). cal_space_solve_moments() is exactly this sequence:
 *     r = cal_space_moments_stage_begin(&w, acc, rot, opt, coverage_pct, out);  (input checks)
 *     cal_space_moments_stage_full(&w);          (10-term algebraic fit, field check)
 *     cal_space_moments_stage_full_refine(&w);   (its refinement on the moments, checks)
 *     cal_space_moments_stage_sphere(&w);        (sphere fit, field check)
 *     cal_space_moments_stage_sphere_refine(&w); (its refinement, checks)
 *     r = cal_space_moments_stage_select(&w);    (model choice, residual)
 *     cal_space_moments_stage_rotation(&w);      (rotation step, dip)
 *     cal_space_moments_stage_predict_begin(&w); (covariance)
 *     while (cal_space_moments_stage_predict(&w, k)) {}  (k of the 36 test attitudes per call)
 *     r = cal_space_moments_stage_finish(&w);    (prediction checks, eq. 8 parameters)
 * each stopping at the first r != CAL_OK (out then holds the failure). acc, rot, opt and
 * out must stay unchanged until the end. */
struct cal_space_moments_work {
    const struct ellipsoid_acc *acc;
    const struct cal_rotation_acc_head *rot_acc;
    const struct cal_space_options *opt;
    struct cal_result *out;
    float expected;
    struct ellipsoid_solution sol;
    enum cal_reason r_full, r_sphere;
    int use_sphere, rotation_done, predict_ok;
    float rms_full, rms_sphere, rot_se_deg, noise_ut, dip_for_error;
    mat3f_t rot;
    union {
        struct {
            struct ellipsoid_solution full, sphere;   /* the two fits, until the choice */
        };
        struct cal_predict_state predict;         /* from the covariance on */
    };
};
enum cal_reason cal_space_moments_stage_begin(struct cal_space_moments_work *w, const struct ellipsoid_acc *acc,
                                              const struct cal_rotation_acc_head *rot,
                                              const struct cal_space_options *opt, float coverage_pct,
                                              struct cal_result *out);
void cal_space_moments_stage_full(struct cal_space_moments_work *w);
void cal_space_moments_stage_full_refine(struct cal_space_moments_work *w);
void cal_space_moments_stage_sphere(struct cal_space_moments_work *w);
void cal_space_moments_stage_sphere_refine(struct cal_space_moments_work *w);
enum cal_reason cal_space_moments_stage_select(struct cal_space_moments_work *w);
void cal_space_moments_stage_rotation(struct cal_space_moments_work *w);
void cal_space_moments_stage_predict_begin(struct cal_space_moments_work *w);
int cal_space_moments_stage_predict(struct cal_space_moments_work *w, int max_attitudes);
enum cal_reason cal_space_moments_stage_finish(struct cal_space_moments_work *w);

#endif /* CALIB_CAL_SPACE_MOMENTS_H */
