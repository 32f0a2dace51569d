/*
 * vm_attitude.h — the known answers: what a board at a given heading, pitch and roll
 * (ICD §1 conventions, Z-Y-X Euler angles, body X fwd / Y right / Z down) reads, computed
 * in double precision on its own, and the iron that the on-site calibration must remove.
 */
#ifndef VM_ATTITUDE_H
#define VM_ATTITUDE_H

struct vm_attitude {
    double heading_deg, pitch_deg, roll_deg;
};

/* Earth field used by the test (NED, uT): horizontal 20, down 45 (dip 66 deg). */
extern const double vm_earth_ned_ut[3];

/* Body-frame readings at attitude a: field (uT) and gravity-positive acceleration (g).
 * With iron, the field is A * earth_body + h (a soft- and hard-iron carrier). */
void vm_attitude_body(const struct vm_attitude *a, int with_iron, double mag_ut[3], double acc_g[3]);

/* Smallest signed difference a - b of two headings, degrees in (-180, 180]. */
double vm_heading_diff_deg(double a, double b);

#endif
