#include "calib/mounting.h"

/* Axis codes are 2·axis + sign: axis = code / 2 (x, y, z), negative when code is odd. */
static int axis_of(enum mount_axis a) { return (int)a / 2; }

vec3f_t mounting_axis_vector(enum mount_axis a)
{
    float s = ((int)a % 2) ? -1.0f : 1.0f;
    switch (axis_of(a)) {
    case 0: return vec3f(s, 0.0f, 0.0f);
    case 1: return vec3f(0.0f, s, 0.0f);
    default: return vec3f(0.0f, 0.0f, s);
    }
}

int mounting_index(enum mount_axis sx, enum mount_axis sy)
{
    /* Unsigned compare: the enum may be unsigned (short enums on ARM), and a negative code
     * from a cast still lands out of range. */
    if ((unsigned)sx > 5u || (unsigned)sy > 5u || axis_of(sx) == axis_of(sy)) {
        return -1;
    }
    int j = 0;
    for (int c = 0; c < 6; c++) {
        if (axis_of((enum mount_axis)c) == axis_of(sx)) {
            continue;
        }
        if (c == (int)sy) {
            return 4 * (int)sx + j;
        }
        j++;
    }
    return -1;
}

int mounting_axes(int index, enum mount_axis *sx, enum mount_axis *sy)
{
    if (index < 0 || index >= MOUNTING_COUNT) {
        return 0;
    }
    int i = index / 4, want = index % 4, j = 0;
    for (int c = 0; c < 6; c++) {
        if (axis_of((enum mount_axis)c) == axis_of((enum mount_axis)i)) {
            continue;
        }
        if (j == want) {
            *sx = (enum mount_axis)i;
            *sy = (enum mount_axis)c;
            return 1;
        }
        j++;
    }
    return 0;
}

mat3f_t mounting_rotation(int index)
{
    enum mount_axis sx, sy;
    if (!mounting_axes(index, &sx, &sy)) {
        return mat3f_identity();
    }
    vec3f_t cx = mounting_axis_vector(sx), cy = mounting_axis_vector(sy);
    vec3f_t cz = vec3f_cross(cx, cy);
    mat3f_t r = {{{cx.x, cy.x, cz.x}, {cx.y, cy.y, cz.y}, {cx.z, cy.z, cz.z}}};
    return r;
}
