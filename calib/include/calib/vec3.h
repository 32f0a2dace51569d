/*
 * vec3.h — float32 3-vectors and 3x3 matrices used by all of calib/.
 * Pure value types; every function is O(1), no memory beyond its arguments.
 */
#ifndef CALIB_VEC3_H
#define CALIB_VEC3_H

typedef struct {
    float x, y, z;
} vec3f_t;

/* Row-major: m[row][col]. */
typedef struct {
    float m[3][3];
} mat3f_t;

static inline vec3f_t vec3f(float x, float y, float z)
{
    vec3f_t v = {x, y, z};
    return v;
}

static inline vec3f_t vec3f_add(vec3f_t a, vec3f_t b) { return vec3f(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline vec3f_t vec3f_sub(vec3f_t a, vec3f_t b) { return vec3f(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline vec3f_t vec3f_scale(vec3f_t a, float s) { return vec3f(a.x * s, a.y * s, a.z * s); }
static inline float vec3f_dot(vec3f_t a, vec3f_t b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static inline vec3f_t vec3f_cross(vec3f_t a, vec3f_t b)
{
    return vec3f(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

float vec3f_norm(vec3f_t a);

/* Finite in all three components (no NaN, no inf). */
int vec3f_is_finite(vec3f_t a);

mat3f_t mat3f_identity(void);
vec3f_t mat3f_mul_vec(const mat3f_t *a, vec3f_t v);
/* a^T v without forming the transpose. */
vec3f_t mat3f_tmul_vec(const mat3f_t *a, vec3f_t v);
mat3f_t mat3f_mul(const mat3f_t *a, const mat3f_t *b);
mat3f_t mat3f_transpose(const mat3f_t *a);
float mat3f_det(const mat3f_t *a);
/* Inverse; returns 0 and leaves *out untouched when |det| is below rel_eps times the
 * product of the row norms (numerically singular). */
int mat3f_inverse(const mat3f_t *a, mat3f_t *out, float rel_eps);

#endif /* CALIB_VEC3_H */
