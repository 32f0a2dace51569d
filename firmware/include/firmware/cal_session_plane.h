/*
 * cal_session_plane.h — the plane modes of a calibration session (PLANE_CIRCLE,
 * PLANE_POINTS): near-level operation only. Points are kept as the factory-corrected field
 * in the carrier frame (where "level" is the carrier's); the 2-D correction found there
 * (calib/cal_plane.h) is mapped back into the sensor-frame eq. 8 parameters through the
 * mounting rotation of the model.
 */
#ifndef FIRMWARE_CAL_SESSION_PLANE_H
#define FIRMWARE_CAL_SESSION_PLANE_H

#include "firmware/cal_session.h"

/* One plane-circle sample. Returns 1 when the full turn is complete (auto END). */
int session_plane_circle_sample(struct cal_session *s, uint64_t t_us, const struct compass_reading *r,
                                const struct compass_model *model);
/* Solve a plane session into s->result (parameters in the sensor frame): all at once, or
 * in the solve job's stages (cal_solve_job.c), which are this sequence:
 *   if (session_plane_begin(s)) {                     // the 2-D fit (and the deck fit's start)
 *       while (session_plane_deck_iterate(s)) {}      // half a Gauss–Newton iteration per call
 *       if (session_plane_deck_finish(s)) {           // dip check, retained points, params
 *           while (session_plane_deck_predict_begin(s)) {}   // covariance (two calls)
 *           while (session_plane_deck_predict(s, k)) {}   // k test attitudes per call
 *       }
 *   }
 *   why = session_plane_finish(s, model);             // the plane prediction, sensor frame
 * session_plane_begin returns 1 when the rolling-deck stages follow (reason so far in
 * s->job.plane_why; the deck work in s->job.deck). */
enum cal_reason session_plane_solve(struct cal_session *s, const struct compass_model *model);
int session_plane_begin(struct cal_session *s);
int session_plane_deck_iterate(struct cal_session *s);
int session_plane_deck_finish(struct cal_session *s);
int session_plane_deck_predict_begin(struct cal_session *s);
int session_plane_deck_predict(struct cal_session *s, int attitudes);
enum cal_reason session_plane_finish(struct cal_session *s, const struct compass_model *model);
/* PLANE_CIRCLE's disturbance reference from the moments (no points): the mean corrected
 * magnitude and dip of the turn's samples through the pending record's parameters (what
 * the main loop will see after SAVE). Returns 0, or -1 (outputs unset) without moments. */
int session_plane_circle_reference(const struct cal_session *s, const struct compass_model *model, float *field_ut,
                                   float *dip_deg);
/* Plane-specific parts of the pending record (deviation coefficients, level-only). */
void session_plane_fill_pending(struct cal_session *s);

#endif
