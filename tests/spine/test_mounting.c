/* The 24 axis-aligned mountings (calib/mounting.c, ICD §5 SET,MOUNT). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "calib/attitude.h"
#include "calib/mounting.h"
#include "ref_math.h"

/* The axis codes +X −X +Y −Y +Z −Z as carrier-frame unit vectors, written out by hand. */
static const double axis_vec[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

static void test_rotations_proper(void **state)
{
    (void)state;
    for (int i = 0; i < MOUNTING_COUNT; i++) {
        mat3f_t r = mounting_rotation(i);
        assert_true(mat3f_det(&r) == 1.0f);
        for (int a = 0; a < 3; a++) {
            for (int b = 0; b < 3; b++) {
                float dot = r.m[0][a] * r.m[0][b] + r.m[1][a] * r.m[1][b] + r.m[2][a] * r.m[2][b];
                assert_true(dot == (a == b ? 1.0f : 0.0f));
                /* Axis-aligned: every entry is exactly 0 or ±1. */
                assert_true(r.m[a][b] == 0.0f || fabsf(r.m[a][b]) == 1.0f);
            }
        }
    }
}

static void test_rotations_distinct(void **state)
{
    (void)state;
    for (int i = 0; i < MOUNTING_COUNT; i++) {
        for (int j = i + 1; j < MOUNTING_COUNT; j++) {
            mat3f_t a = mounting_rotation(i), b = mounting_rotation(j);
            assert_true(memcmp(&a, &b, sizeof a) != 0);
        }
    }
}

static void test_index_axes_round_trip(void **state)
{
    (void)state;
    int seen[MOUNTING_COUNT] = {0};
    for (int sx = 0; sx < 6; sx++) {
        for (int sy = 0; sy < 6; sy++) {
            int idx = mounting_index((enum mount_axis)sx, (enum mount_axis)sy);
            if (sx / 2 == sy / 2) {
                assert_int_equal(idx, -1); /* parallel or antiparallel */
                continue;
            }
            assert_true(idx >= 0 && idx < MOUNTING_COUNT);
            seen[idx]++;
            enum mount_axis bx, by;
            assert_int_equal(mounting_axes(idx, &bx, &by), 1);
            assert_int_equal(bx, sx);
            assert_int_equal(by, sy);
            /* Columns: compass X along e(sx), Y along e(sy), Z = X × Y. */
            mat3f_t r = mounting_rotation(idx);
            const double *ex = axis_vec[sx], *ey = axis_vec[sy];
            double ez[3] = {ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2],
                            ex[0] * ey[1] - ex[1] * ey[0]};
            for (int k = 0; k < 3; k++) {
                assert_true(r.m[k][0] == (float)ex[k]);
                assert_true(r.m[k][1] == (float)ey[k]);
                assert_true(r.m[k][2] == (float)ez[k]);
            }
        }
    }
    for (int i = 0; i < MOUNTING_COUNT; i++) {
        assert_int_equal(seen[i], 1);
    }
}

/* The index table of the header: index = 4·i(sx) + j, j over perpendicular axes in order. */
static void test_index_table(void **state)
{
    (void)state;
    assert_int_equal(mounting_index(MOUNT_PX, MOUNT_PY), 0);
    assert_int_equal(mounting_index(MOUNT_PX, MOUNT_NY), 1);
    assert_int_equal(mounting_index(MOUNT_PX, MOUNT_PZ), 2);
    assert_int_equal(mounting_index(MOUNT_PX, MOUNT_NZ), 3);
    assert_int_equal(mounting_index(MOUNT_NX, MOUNT_PY), 4);
    assert_int_equal(mounting_index(MOUNT_PY, MOUNT_PX), 8);
    assert_int_equal(mounting_index(MOUNT_PY, MOUNT_NZ), 11);
    assert_int_equal(mounting_index(MOUNT_PZ, MOUNT_NX), 17);
    assert_int_equal(mounting_index(MOUNT_NZ, MOUNT_NY), 23);
    mat3f_t id = mounting_rotation(0), want = mat3f_identity();
    assert_memory_equal(&id, &want, sizeof id);
}

static void test_out_of_range(void **state)
{
    (void)state;
    enum mount_axis sx = MOUNT_NZ, sy = MOUNT_NZ;
    assert_int_equal(mounting_axes(-1, &sx, &sy), 0);
    assert_int_equal(mounting_axes(MOUNTING_COUNT, &sx, &sy), 0);
    assert_int_equal(sx, MOUNT_NZ); /* untouched */
    assert_int_equal(mounting_index((enum mount_axis)6, MOUNT_PX), -1);
    assert_int_equal(mounting_index(MOUNT_PY, (enum mount_axis)7), -1);
    assert_int_equal(mounting_index((enum mount_axis)-1, MOUNT_PY), -1);
    mat3f_t r = mounting_rotation(24), id = mat3f_identity();
    assert_memory_equal(&r, &id, sizeof r);
    r = mounting_rotation(-5);
    assert_memory_equal(&r, &id, sizeof r);
    for (int a = 0; a < 6; a++) {
        vec3f_t v = mounting_axis_vector((enum mount_axis)a);
        assert_true(v.x == (float)axis_vec[a][0] && v.y == (float)axis_vec[a][1] && v.z == (float)axis_vec[a][2]);
    }
}

/* A compass mounted with its X along carrier e(sx) and Y along e(sy) reads a carrier
 * vector v as (e(sx)·v, e(sy)·v, e(sz)·v). Rotating that back with the mounting must give
 * the carrier's own attitude. */
static void test_carrier_attitude(void **state)
{
    (void)state;
    const double att[][3] = {{30, 20, -15}, {200, -40, 50}, {359, 5, 170}, {90, 60, 0}, {271, -10, -120}};
    double worst = 0;
    for (int idx = 0; idx < MOUNTING_COUNT; idx++) {
        enum mount_axis sx, sy;
        assert_true(mounting_axes(idx, &sx, &sy));
        const double *ex = axis_vec[sx], *ey = axis_vec[sy];
        double ez[3] = {ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2], ex[0] * ey[1] - ex[1] * ey[0]};
        mat3f_t r = mounting_rotation(idx);
        for (unsigned k = 0; k < sizeof att / sizeof att[0]; k++) {
            rvec mag_c, acc_c;
            ref_body_vectors(att[k][0], att[k][1], att[k][2], 48.0, 65.0, &mag_c, &acc_c);
            const rvec *src[2] = {&mag_c, &acc_c};
            vec3f_t sensor[2];
            for (int s = 0; s < 2; s++) {
                const double *v = src[s]->v;
                sensor[s] = vec3f((float)(ex[0] * v[0] + ex[1] * v[1] + ex[2] * v[2]),
                                  (float)(ey[0] * v[0] + ey[1] * v[1] + ey[2] * v[2]),
                                  (float)(ez[0] * v[0] + ez[1] * v[1] + ez[2] * v[2]));
            }
            struct attitude a;
            attitude_compute(mat3f_mul_vec(&r, sensor[1]), mat3f_mul_vec(&r, sensor[0]), &a);
            double eh = ref_angle_diff(a.heading_deg, att[k][0]);
            double ep = fabs(a.pitch_deg - att[k][1]);
            double er = ref_angle_diff(a.roll_deg, att[k][2]);
            if (eh > 0.001 || ep > 0.001 || er > 0.001) {
                print_error("mount %d attitude %g/%g/%g: got %g/%g/%g\n", idx, att[k][0], att[k][1], att[k][2],
                            (double)a.heading_deg, (double)a.pitch_deg, (double)a.roll_deg);
            }
            assert_true(eh < 0.001 && ep < 0.001 && er < 0.001);
            assert_int_equal(a.flags, 0);
            worst = fmax(worst, fmax(eh, fmax(ep, er)));
        }
    }
    print_message("carrier attitude through all 24 mounts: worst error %.2e deg\n", worst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotations_proper),      cmocka_unit_test(test_rotations_distinct),
        cmocka_unit_test(test_index_axes_round_trip), cmocka_unit_test(test_index_table),
        cmocka_unit_test(test_out_of_range),          cmocka_unit_test(test_carrier_attitude),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
