/* offset.c -- where a secondary ray starts.  Moving the origin off the
 * surface along the geometric normal by a few hundred float ULPs of the hit point
 * (Waechter and Binder, "A Fast and Robust Method for Avoiding
 * Self-Intersection", Ray Tracing Gems ch. 6, 2019) needs no global
 * epsilon and so works at every scene scale. */
#include "internal.h"

/* Unlike the chapter, the ULPs are those of the largest coordinate of p,
 * on every axis, and there is no fixed offset near the origin.  The error
 * of a computed hit point (o + t d for planes and spheres) is a fraction
 * of the largest coordinate involved, not of each coordinate: a floor at
 * y = 0 in a scene 1e4 wide needs far more than the chapter's 1/65536
 * along y (acne), and a scene 1e-4 wide must not be moved by 1/65536 at
 * all (lost contact shadows).  docs/stability.md, case 1, measured both. */
#define REL_OFFSET (1.0f / 32768.0f) /* 2^-15 |p|: 256 to 512 ULPs of it */
#define MIN_OFFSET 1e-30f            /* p exactly at the origin */

/* n is the unit normal on the side the new ray leaves towards. */
rt_vec3 offset_ray_origin(rt_vec3 p, rt_vec3 n)
{
    float e = REL_OFFSET * v_maxabs(p);
    if (!(e > MIN_OFFSET)) e = MIN_OFFSET;
    return v_madd(p, n, e);
}
