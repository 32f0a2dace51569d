#include "calib/vec3.h"

#include <math.h>

float vec3f_norm(vec3f_t a)
{
    return sqrtf(vec3f_dot(a, a));
}

int vec3f_is_finite(vec3f_t a)
{
    return isfinite(a.x) && isfinite(a.y) && isfinite(a.z);
}

mat3f_t mat3f_identity(void)
{
    mat3f_t r = {{{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    return r;
}

vec3f_t mat3f_mul_vec(const mat3f_t *a, vec3f_t v)
{
    return vec3f(a->m[0][0] * v.x + a->m[0][1] * v.y + a->m[0][2] * v.z,
                 a->m[1][0] * v.x + a->m[1][1] * v.y + a->m[1][2] * v.z,
                 a->m[2][0] * v.x + a->m[2][1] * v.y + a->m[2][2] * v.z);
}

vec3f_t mat3f_tmul_vec(const mat3f_t *a, vec3f_t v)
{
    return vec3f(a->m[0][0] * v.x + a->m[1][0] * v.y + a->m[2][0] * v.z,
                 a->m[0][1] * v.x + a->m[1][1] * v.y + a->m[2][1] * v.z,
                 a->m[0][2] * v.x + a->m[1][2] * v.y + a->m[2][2] * v.z);
}

mat3f_t mat3f_mul(const mat3f_t *a, const mat3f_t *b)
{
    mat3f_t r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a->m[i][0] * b->m[0][j] + a->m[i][1] * b->m[1][j] + a->m[i][2] * b->m[2][j];
        }
    }
    return r;
}

mat3f_t mat3f_transpose(const mat3f_t *a)
{
    mat3f_t r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a->m[j][i];
        }
    }
    return r;
}

float mat3f_det(const mat3f_t *a)
{
    const float (*m)[3] = a->m;
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

int mat3f_inverse(const mat3f_t *a, mat3f_t *out, float rel_eps)
{
    const float (*m)[3] = a->m;
    float det = mat3f_det(a);
    float scale = 1.0f;
    for (int i = 0; i < 3; i++) {
        scale *= sqrtf(m[i][0] * m[i][0] + m[i][1] * m[i][1] + m[i][2] * m[i][2]);
    }
    if (!isfinite(det) || !(fabsf(det) > rel_eps * scale)) {
        return 0;
    }
    float inv = 1.0f / det;
    mat3f_t r;
    r.m[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) * inv;
    r.m[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * inv;
    r.m[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * inv;
    r.m[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) * inv;
    r.m[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * inv;
    r.m[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * inv;
    r.m[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) * inv;
    r.m[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * inv;
    r.m[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * inv;
    *out = r;
    return 1;
}
