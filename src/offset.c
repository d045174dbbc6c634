/* offset.c -- where a secondary ray starts.  Moving the origin off the
 * surface along the geometric normal by a few float ULPs of the hit point
 * (Waechter and Binder, "A Fast and Robust Method for Avoiding
 * Self-Intersection", Ray Tracing Gems ch. 6, 2019) needs no global
 * epsilon and so works at every scene scale. */
#include "shade.h"

/* Unlike the chapter, the ULPs are those of the largest coordinate of p,
 * on every axis, and there is no fixed offset near the origin.  The error
 * of a hit point is a few ULPs of the largest coordinate involved, not of
 * each coordinate: a floor at y = 0 in a scene 1e4 wide needs far more
 * than the chapter's 1/65536 along y (acne), and a scene 1e-4 wide must
 * not be moved by 1/65536 at all (lost contact shadows).  hit.c puts every
 * hit back onto its surface (barycentrics for triangles), so that error no
 * longer grows with the length of the ray, and 16 to 32 ULPs are enough:
 * the chapter's 256 lifted rays off the floor of a scene 100 wide moved
 * 1e5 from the origin by 3% of its size (lost contact shadows).
 * docs/stability.md, case 1, measured all three. */
#define REL_OFFSET (1.0f / 524288.0f) /* 2^-19 |p|: 16 to 32 ULPs of it */
#define MIN_OFFSET 1e-30f            /* p exactly at the origin */

/* n is the unit normal on the side the new ray leaves towards. */
rt_vec3 rti_offset_ray_origin(rt_vec3 p, rt_vec3 n)
{
    /* shade.h's offset_ray_origin is this, inline: the same constants. */
    typedef char same_offset[REL_OFFSET == 1.0f / 524288.0f && MIN_OFFSET == 1e-30f ? 1 : -1];
    (void)sizeof(same_offset);
    return offset_ray_origin(p, n);
}
