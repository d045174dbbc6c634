/* vec.h -- small inline vector algebra shared by every core file. */
#ifndef WHITTED_VEC_H
#define WHITTED_VEC_H

#include "config.h"
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>
#include "whitted.h"

static inline rt_vec3 v3(float x, float y, float z)
{
    rt_vec3 r;
    r.x = x; r.y = y; r.z = z;
    return r;
}
static inline rt_vec3 v_add(rt_vec3 a, rt_vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline rt_vec3 v_sub(rt_vec3 a, rt_vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline rt_vec3 v_mul(rt_vec3 a, rt_vec3 b) { return v3(a.x * b.x, a.y * b.y, a.z * b.z); }
static inline rt_vec3 v_scale(rt_vec3 a, float s) { return v3(a.x * s, a.y * s, a.z * s); }
static inline rt_vec3 v_madd(rt_vec3 a, rt_vec3 b, float s) { return v3(a.x + b.x * s, a.y + b.y * s, a.z + b.z * s); }
static inline rt_vec3 v_neg(rt_vec3 a) { return v3(-a.x, -a.y, -a.z); }
static inline float v_dot(rt_vec3 a, rt_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline rt_vec3 v_cross(rt_vec3 a, rt_vec3 b)
{
    return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline float v_len(rt_vec3 a) { return sqrtf(v_dot(a, a)); }
static inline rt_vec3 v_norm(rt_vec3 a)
{
    float l2 = v_dot(a, a), m;
    if (l2 >= FLT_MIN && l2 <= FLT_MAX) return v_scale(a, 1.0f / sqrtf(l2));
    /* |a|^2 under- or overflows float (components beyond ~1e-19..1e19,
     * found by tools/fuzz/fuzz_api): scale by the largest component first.
     * Zero, NaN and Inf vectors come back unchanged. */
    m = fabsf(a.x) > fabsf(a.y) ? fabsf(a.x) : fabsf(a.y);
    m = fabsf(a.z) > m ? fabsf(a.z) : m;
    if (!(m > 0.0f) || !isfinite(m)) return a;
    a = v3(a.x / m, a.y / m, a.z / m);
    return v_scale(a, 1.0f / sqrtf(v_dot(a, a)));
}
static inline float v_maxabs(rt_vec3 a)
{
    float m = fabsf(a.x);
    if (fabsf(a.y) > m) m = fabsf(a.y);
    if (fabsf(a.z) > m) m = fabsf(a.z);
    return m;
}
static inline rt_vec3 v_min(rt_vec3 a, rt_vec3 b)
{
    return v3(a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y, a.z < b.z ? a.z : b.z);
}
static inline rt_vec3 v_max(rt_vec3 a, rt_vec3 b)
{
    return v3(a.x > b.x ? a.x : b.x, a.y > b.y ? a.y : b.y, a.z > b.z ? a.z : b.z);
}
static inline float v_comp(rt_vec3 a, int axis) { return axis == 0 ? a.x : axis == 1 ? a.y : a.z; }
static inline int v_finite(rt_vec3 a) { return isfinite(a.x) && isfinite(a.y) && isfinite(a.z); }
/* a.x == 0 && a.y == 0 && a.z == 0 (either sign of zero; NaN is not zero)
 * on the bits: one test instead of three compare-and-branch chains. */
static inline int v_is_zero(rt_vec3 a)
{
    uint32_t x, y, z;
    memcpy(&x, &a.x, sizeof x);
    memcpy(&y, &a.y, sizeof y);
    memcpy(&z, &a.z, sizeof z);
    return ((x | y | z) & 0x7fffffffu) == 0;
}
static inline float v_maxc(rt_vec3 a)
{
    float m = a.x > a.y ? a.x : a.y;
    return m > a.z ? m : a.z;
}

#endif
