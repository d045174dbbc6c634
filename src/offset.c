/* offset.c -- where a secondary ray starts.  Moving the origin off the
 * surface along the geometric normal by a few float ULPs of the hit point
 * (Waechter and Binder, "A Fast and Robust Method for Avoiding
 * Self-Intersection", Ray Tracing Gems ch. 6, 2019) needs no global
 * epsilon and so works at every scene scale. */
#include <string.h>
#include "internal.h"

#define ORIGIN_ZONE (1.0f / 32.0f)
#define FLOAT_SCALE (1.0f / 65536.0f)
#define INT_SCALE 256.0f

static float nudge(float p, float n)
{
    int32_t bits, of = (int32_t)(INT_SCALE * n);
    float out;
    memcpy(&bits, &p, sizeof bits);
    bits += p < 0 ? -of : of;
    memcpy(&out, &bits, sizeof out);
    return fabsf(p) < ORIGIN_ZONE ? p + FLOAT_SCALE * n : out;
}

/* n is the unit normal on the side the new ray leaves towards. */
rt_vec3 offset_ray_origin(rt_vec3 p, rt_vec3 n)
{
    return v3(nudge(p.x, n.x), nudge(p.y, n.y), nudge(p.z, n.z));
}
