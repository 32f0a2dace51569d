#include "calib/onsite_correction.h"

#include <math.h>

void onsite_params_identity(struct onsite_params *p)
{
    p->a = mat3f_identity();
    p->c = vec3f(0.0f, 0.0f, 0.0f);
}

vec3f_t onsite_apply(const struct onsite_params *p, vec3f_t m1_ut)
{
    return vec3f_add(mat3f_mul_vec(&p->a, m1_ut), p->c);
}

void onsite_params_from_hard_soft(struct onsite_params *p, const mat3f_t *w, vec3f_t hard_iron_ut)
{
    p->a = *w;
    p->c = vec3f_scale(mat3f_mul_vec(w, hard_iron_ut), -1.0f);
}

int onsite_params_valid(const struct onsite_params *p)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            if (!isfinite(p->a.m[i][j])) {
                return 0;
            }
        }
    }
    if (!vec3f_is_finite(p->c) || !(vec3f_norm(p->c) < 1000.0f)) {
        return 0;
    }
    float det = mat3f_det(&p->a);
    return det >= 0.2f && det <= 5.0f;
}
