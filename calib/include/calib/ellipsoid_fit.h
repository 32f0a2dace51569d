/*
 * ellipsoid_fit.h — the 10-term least-squares ellipsoid fit of the on-site calibration
 * (seed eqs. 9-11, in a well-posed form), float32, no heap, memory independent of the
 * number of samples.
 *
 * Model. A distorted field reading m (µT, sensor frame, factory-corrected) lies on the
 * quadric  φ(u)·v = 0,  u = (m − c0)/s,
 *     φ(u) = [x², y², z², 2xy, 2xz, 2yz, 2x, 2y, 2z, 1],
 * with c0 a provisional centre (the first sample unless set) and s a field scale. The fit
 * is the homogeneous least-squares problem  min ||D v||  subject to ||v|| = 1  (D: one row
 * φ(u_i) per sample), solved as the smallest right singular vector of D's R factor. The
 * seed's eq. 10-11 (free intercept B10 with right-hand side M²) is degenerate because M²
 * can be absorbed into B10; the unit-norm constraint removes that freedom.
 *
 * Float32: rows are folded into R by Givens rotations (never D^T D), and the centring by c0
 * and scaling by s keep every φ entry O(1) even when the hard iron exceeds the Earth field
 * (ellipsoid through the sensor origin). Memory: struct ellipsoid_acc, ~300 bytes.
 *
 * From v: the quadratic form Q, centre h, and the soft-iron correction W = the symmetric
 * square root of the normalised form, scaled so that |W(m − h)| = M. M is the expected
 * field when given, else the geometric-mean radius of the ellipsoid (det W = 1).
 * ellipsoid_fit_refine() then minimises the geometric residuals |W(m − h)| − M over the
 * retained points by Levenberg-Marquardt (9 parameters: h, the 6 of symmetric W).
 */
#ifndef CALIB_ELLIPSOID_FIT_H
#define CALIB_ELLIPSOID_FIT_H

#include "calib/cal_quality.h"
#include "calib/vec3.h"

#define ELLIPSOID_TERMS 10
#define ELLIPSOID_R_PACKED (ELLIPSOID_TERMS * (ELLIPSOID_TERMS + 1) / 2)

/* Field scale used when the caller knows none (mid-range of 22-65 µT). */
#define ELLIPSOID_DEFAULT_SCALE_UT 45.0f
/* A sample beyond this magnitude is a sensor fault, not a field (saturated/garbage). */
#define ELLIPSOID_MAX_SAMPLE_UT 2000.0f

/* 1 when m_ut can be a field sample: finite and below ELLIPSOID_MAX_SAMPLE_UT. The test
 * of every moment accumulator of the field (and of what is kept to be folded later). */
static inline int ellipsoid_sample_ok(vec3f_t m_ut)
{
    return vec3f_is_finite(m_ut) && vec3f_norm(m_ut) < ELLIPSOID_MAX_SAMPLE_UT;
}

/* The accumulators' field scale: field_scale_ut when it is a plausible one (1 µT to
 * ELLIPSOID_MAX_SAMPLE_UT), else ELLIPSOID_DEFAULT_SCALE_UT. */
static inline float ellipsoid_scale_ut(float field_scale_ut)
{
    return (field_scale_ut > 1.0f && field_scale_ut < ELLIPSOID_MAX_SAMPLE_UT) ? field_scale_ut
                                                                              : ELLIPSOID_DEFAULT_SCALE_UT;
}
/* Spread test: smallest/largest eigenvalue of the sample scatter below this = COPLANAR.
 * A full-sphere set gives ~1; a level turn gives ~(noise/field)^2; 0.02 is a ~14 % thick
 * slab, where the out-of-plane terms of the fit are already poorly determined. */
#define ELLIPSOID_MIN_SPREAD_RATIO 0.02f
/* The null vector is unique only when the smallest singular value is well below the next
 * one; at 0.5 the two directions mix by a large angle under noise (the data cover too
 * little of the surface to pin every term). Above it: POOR_COVERAGE. Shared by the
 * ellipsoid, sphere and ellipse fits. */
#define ELLIPSOID_MAX_SIGMA_RATIO 0.5f
/* W axis ratio beyond this = SOFT_IRON_IMPLAUSIBLE (gains 0.7-1.3 give <= 1.9). */
#define ELLIPSOID_MAX_AXIS_RATIO 3.0f

struct ellipsoid_acc {
    float r[ELLIPSOID_R_PACKED]; /* packed R factor of D (linalg.h layout) */
    vec3f_t centre_ut;           /* c0 */
    float scale_ut;              /* s */
    int count;                   /* samples folded in */
    int centre_set;              /* c0 fixed (by the first sample or the caller) */
    vec3f_t mean_u;              /* Welford mean of u, for the spread test */
    float scatter_u[6];          /* Welford sum of (u-mean)(u-mean)^T: xx yy zz xy xz yz */
};

struct ellipsoid_solution {
    vec3f_t hard_iron_ut;   /* h: ellipsoid centre */
    mat3f_t w;              /* symmetric soft-iron correction, |W(m − h)| = field_ut */
    float field_ut;         /* M the correction is scaled to */
    float natural_field_ut; /* geometric-mean radius of the ellipsoid (det W = 1 scale) */
    float axis_ratio;       /* largest/smallest eigenvalue of W */
    float sigma_ratio;      /* smallest/second-smallest singular value of R: < 1 unique */
};

/* Start an empty accumulator. field_scale_ut: expected field, or <= 0 / NAN for the
 * default. The provisional centre becomes the first sample. O(1). */
void ellipsoid_acc_init(struct ellipsoid_acc *acc, float field_scale_ut);

/* Fix the provisional centre c0 (e.g. the previous calibration's hard iron) before the
 * first sample. Returns CAL_OK, or CAL_FAIL_INVALID_INPUT if samples were already added
 * or c0 is not finite. O(1). */
enum cal_reason ellipsoid_acc_set_centre(struct ellipsoid_acc *acc, vec3f_t centre_ut);

/* Fold one sample in: O(100) flops, 10 square roots, no memory. Returns CAL_OK, or
 * CAL_FAIL_INVALID_INPUT (sample not finite or above ELLIPSOID_MAX_SAMPLE_UT; the
 * accumulator is unchanged). */
enum cal_reason ellipsoid_acc_add(struct ellipsoid_acc *acc, vec3f_t m_ut);

/* Smallest/largest eigenvalue of the samples' scatter (0 = coplanar or collinear, 1 = fully
 * 3-D). Returns 0 with fewer than 3 samples. O(1) (3x3 Jacobi). */
float ellipsoid_acc_spread_ratio(const struct ellipsoid_acc *acc);

/* Algebraic solve from the accumulator. expected_field_ut: scale W to it when > 0 (the
 * natural radius is still computed); <= 0 or NAN: scale to the natural radius.
 * Stack ~1 KB (10x10 SVD). O(10^4-10^5) flops. Returns CAL_OK or:
 *   TOO_FEW_POINTS (< 10 samples), COPLANAR (spread ratio < ELLIPSOID_MIN_SPREAD_RATIO),
 *   NUMERICAL (SVD failed, null space not unique, non-finite), POOR_COVERAGE (smallest singular value not
 *   below half the next: the data do not pin one quadric), NOT_ELLIPSOID (quadric
 *   not positive definite after sign normalisation), SOFT_IRON_IMPLAUSIBLE (axis ratio
 *   above ELLIPSOID_MAX_AXIS_RATIO). Plausibility of the field itself is the caller's
 *   (see cal_space.h). *out is written on CAL_OK and, for diagnostics, on
 *   SOFT_IRON_IMPLAUSIBLE; otherwise untouched. */
enum cal_reason ellipsoid_fit_solve(const struct ellipsoid_acc *acc, float expected_field_ut,
                                    struct ellipsoid_solution *out);

/* Geometric refinement: Levenberg-Marquardt on r_i = |W(m_i − h)| − field_ut over n
 * retained points (n >= 10), at most max_iter iterations (<= 20 used), field_ut kept.
 * O(max_iter · n · 100) flops, stack ~1 KB. Returns CAL_OK (sol updated when the cost
 * went down; unchanged otherwise), TOO_FEW_POINTS, INVALID_INPUT (non-finite point),
 * NUMERICAL (non-finite step: sol unchanged). */
enum cal_reason ellipsoid_fit_refine(struct ellipsoid_solution *sol, const vec3f_t *m_ut, int n,
                                     int max_iter);

/* The same refinement, resumable: one Levenberg-Marquardt iteration per
 * ellipsoid_fit_refine_iterate() call (O(n · 100) flops), so a caller can spread it over
 * main-loop passes. begin → iterate while it returns 1 → finish gives exactly what
 * ellipsoid_fit_refine() gives (which is that sequence). The points must not change in
 * between. begin returns CAL_OK or the refine's input errors; finish CAL_OK or NUMERICAL. */
struct ellipsoid_refine_state {
    float p[9];             /* h/M and the 6 of symmetric W */
    float cost, lambda, inv_field, field_ut;
    int it, max_iter;
};
enum cal_reason ellipsoid_fit_refine_begin(struct ellipsoid_refine_state *st, const struct ellipsoid_solution *sol,
                                           const vec3f_t *m_ut, int n, int max_iter);
int ellipsoid_fit_refine_iterate(struct ellipsoid_refine_state *st, const vec3f_t *m_ut, int n);
enum cal_reason ellipsoid_fit_refine_finish(const struct ellipsoid_refine_state *st, struct ellipsoid_solution *sol);

/* The reduced model, a sphere: hard iron h and one scale (W = (field/R)·I), from the same
 * accumulator: the 10-term residual restricted to the sphere's 5 terms (R·T, T mapping
 * (a, b, d) onto (a, a, a, 0, 0, 0, b, d)), smallest singular vector. Needs far less of the
 * sphere covered than the full ellipsoid and cannot overfit a shape. Stack ~300 B.
 * Returns CAL_OK, TOO_FEW_POINTS (< 6), POOR_COVERAGE (not unique), NOT_ELLIPSOID (no
 * real sphere), NUMERICAL. */
enum cal_reason ellipsoid_fit_solve_sphere(const struct ellipsoid_acc *acc, float expected_field_ut,
                                           struct ellipsoid_solution *out);

/* Gauss-Newton on r_i = |m_i − h| − R (4 unknowns) over n >= 5 points, at most max_iter
 * (<= 20) steps; keeps sol->field_ut and sets W = (field/R)·I. O(max_iter · n · 30) flops.
 * Returns CAL_OK (sol updated), TOO_FEW_POINTS, INVALID_INPUT, NUMERICAL (sol unchanged). */
enum cal_reason ellipsoid_fit_refine_sphere(struct ellipsoid_solution *sol, const vec3f_t *m_ut, int n,
                                            int max_iter);

/* RMS of |W(m_i − h)| − field_ut over n points (µT); NAN for n <= 0. O(n). */
float ellipsoid_residual_rms_ut(const struct ellipsoid_solution *sol, const vec3f_t *m_ut, int n);

/* Symmetric square root of a symmetric positive-definite 3x3 matrix and its eigenvalue
 * extremes. Returns 0, or -1 when not positive definite / non-finite. O(1). */
int ellipsoid_sym_sqrt(const mat3f_t *e, mat3f_t *root, float *eig_min, float *eig_max);
/* Eigenvalue extremes of a symmetric 3x3 correction w (taken as it is). Returns 0, or -1
 * when not positive definite / non-finite: a refined W must stay positive definite. O(1). */
int ellipsoid_w_eig_range(const mat3f_t *w, float *eig_min, float *eig_max);

#endif /* CALIB_ELLIPSOID_FIT_H */
