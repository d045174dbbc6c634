/* check_brute.h -- the nearest hit by brute force, for suites that use
 * src/internal.h: every sphere, cone, triangle and plane of the scene
 * tested one by one on the ray, no BVH, and the check of rt_intersect
 * against it.  Header-only (static). */
#ifndef CHECK_BRUTE_H
#define CHECK_BRUTE_H

#include "internal.h"

/* The nearest t in (0, inf) over those primitives; INFINITY if none. */
static inline float brute_nearest(const rt_scene *s, const ray_ctx *r)
{
    float best = INFINITY;
    hit_rec tmp;
    uint32_t k;
    for (k = 0; k < s->used.spheres; k++) {
        prim_sphere p = sphere_get(s, k);
        if (rti_sphere_intersect(&p, r, 0.0f, best, &tmp)) best = tmp.t;
    }
    for (k = 0; k < s->used.cones; k++)
        if (rti_cone_intersect(&s->cones[k], r, 0.0f, best, &tmp)) best = tmp.t;
    for (k = 0; k < s->used.triangles; k++) {
        prim_triangle t = triangle_get(s, k);
        if (rti_triangle_intersect(&t, r, 0.0f, best, &tmp)) best = tmp.t;
    }
    for (k = 0; k < s->used.planes; k++)
        if (rti_plane_intersect(&s->planes[k], r, 0.0f, best, &tmp)) best = tmp.t;
    return best;
}

/* rt_intersect on *ray must say hit exactly when brute force does, at
 * its t to the bit.  Returns brute force's t (INFINITY: a miss).  Needs
 * Check and string.h (check_util.h, included first). */
static inline float expect_brute_nearest(const rt_scene *s, const rt_ray *ray)
{
    ray_ctx r;
    rt_hit hit;
    float best;
    ray_ctx_init(&r, ray->origin, ray->dir);
    best = brute_nearest(s, &r);
    ck_assert_int_eq(rt_intersect(s, ray, 0.0f, INFINITY, &hit), best < INFINITY ? RT_HIT : RT_MISS);
    if (best < INFINITY) ck_assert(memcmp(&hit.t, &best, sizeof best) == 0);
    return best;
}

#endif
