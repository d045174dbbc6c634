/* check_brute.h -- the nearest hit by brute force, for suites that use
 * src/internal.h: every sphere, cone, triangle and plane of the scene
 * tested one by one on the ray, no BVH.  Header-only (static). */
#ifndef CHECK_BRUTE_H
#define CHECK_BRUTE_H

#include "internal.h"

/* The nearest t in (0, inf) over those primitives; INFINITY if none. */
static inline float brute_nearest(const rt_scene *s, const ray_ctx *r)
{
    float best = INFINITY;
    hit_rec tmp;
    uint32_t k;
    for (k = 0; k < s->used.spheres; k++)
        if (sphere_intersect(&s->spheres[k], r, 0.0f, best, &tmp)) best = tmp.t;
    for (k = 0; k < s->used.cones; k++)
        if (cone_intersect(&s->cones[k], r, 0.0f, best, &tmp)) best = tmp.t;
    for (k = 0; k < s->used.triangles; k++)
        if (triangle_intersect(&s->triangles[k], r, 0.0f, best, &tmp)) best = tmp.t;
    for (k = 0; k < s->used.planes; k++)
        if (plane_intersect(&s->planes[k], r, 0.0f, best, &tmp)) best = tmp.t;
    return best;
}

#endif
