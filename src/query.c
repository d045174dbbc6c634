/* query.c -- ray queries for callers: first hit, occlusion, picking. */
#include "kind.h"

static rt_status query_check(const rt_scene *s, const rt_ray *ray, float tmin, float tmax)
{
    rt_vec3 o, d;
    float dd;
    if (!scene_valid(s) || !ray) return RT_ERR_INVALID_ARG;
    if (s->committed != 1) return RT_ERR_NOT_COMMITTED;   /* 2: updated, not refitted */
    o = ray->origin; d = ray->dir;
    /* The kernels square dir: a length whose square under- or overflows
     * float would miss silently (found by tools/fuzz/fuzz_api).  The same
     * test refuses a zero, infinite or NaN direction; x - x is 0 exactly
     * for finite x and NaN otherwise.  One pass, as it runs per ray. */
    dd = v_dot(d, d);
    if (!(dd >= FLT_MIN && dd <= FLT_MAX) || !((o.x - o.x) + (o.y - o.y) + (o.z - o.z) == 0.0f) ||
        tmin != tmin || tmax != tmax)
        return RT_ERR_INVALID_ARG;
    return RT_OK;
}

static void miss(rt_hit *h)
{
    h->t = INFINITY;
    h->point = h->normal = h->geom_normal = v3(0, 0, 0);
    h->object = h->material = h->kind = h->mesh = -1;
    h->inside = 0;
    h->primitive = 0;
    h->u = h->v = h->tex_u = h->tex_v = 0;
    h->has_tex = 0;
}

/* rt_intersect of a one-mesh scene (bvh_dispatch.c): its hits are the
 * mesh's, completed without the switches over kinds. */
static rt_status one_mesh_intersect(const rt_scene *s, const rt_ray *ray, float tmin, float tmax, rt_hit *hit)
{
    ray_ctx rc;
    hit_rec hr;
    ray_ctx_init(&rc, s->recentred ? v_sub(ray->origin, s->origin) : ray->origin, ray->dir);
    if (!rti_bvh_closest(s, &rc, tmin, tmax, &hr, NULL)) { miss(hit); return RT_MISS; }
    rti_hit_complete_mesh(s, &rc, &hr, hit);
    if (s->recentred) hit->point = v_add(hit->point, s->origin);
    return RT_HIT;
}

rt_status rt_intersect(const rt_scene *s, const rt_ray *ray, float tmin, float tmax, rt_hit *hit)
{
    ray_ctx rc;
    hit_rec hr;
    rt_status e = query_check(s, ray, tmin, tmax);
    if (e) return e;
    if (!hit) return RT_ERR_INVALID_ARG;
    if (s->walk & WALK_ONE_MESH) return one_mesh_intersect(s, ray, tmin, tmax, hit);
    /* Rays and hit points are in world coordinates; a recentred scene
     * (recentre.c) is traced in its own. */
    ray_ctx_init(&rc, s->recentred ? v_sub(ray->origin, s->origin) : ray->origin, ray->dir);
    if (!rti_bvh_closest(s, &rc, tmin, tmax, &hr, NULL)) { miss(hit); return RT_MISS; }
    rti_hit_complete(s, &rc, &hr, hit);
    hit->mesh = rti_hit_mesh(s, &hr);
    if (s->recentred) hit->point = v_add(hit->point, s->origin);
    return RT_HIT;
}

rt_status rt_occluded(const rt_scene *s, const rt_ray *ray, float tmin, float tmax)
{
    ray_ctx rc;
    rt_status e = query_check(s, ray, tmin, tmax);
    if (e) return e;
    ray_ctx_init(&rc, s->recentred ? v_sub(ray->origin, s->origin) : ray->origin, ray->dir);
    return rti_bvh_any(s, &rc, tmin, tmax, NULL) ? RT_HIT : RT_MISS;
}

rt_status rt_intersect_many(const rt_scene *s, const rt_ray *rays, int32_t n, float tmin, float tmax, rt_hit *hits)
{
    int32_t i;
    if (!scene_valid(s) || n < 0 || (n > 0 && (!rays || !hits))) return RT_ERR_INVALID_ARG;
    if (s->committed != 1) return RT_ERR_NOT_COMMITTED;   /* 2: updated, not refitted */
    for (i = 0; i < n; i++) {
        rt_status e = rt_intersect(s, &rays[i], tmin, tmax, &hits[i]);
        if (e < 0) return e;
    }
    return RT_OK;
}

rt_status rt_pick(const rt_scene *s, const rt_camera *cam, int32_t w, int32_t h, int32_t px, int32_t py, rt_hit *hit)
{
    rt_ray r;
    float tmin;
    rt_status e;
    if (!scene_valid(s) || !hit) return RT_ERR_INVALID_ARG;
    if (s->committed != 1) return RT_ERR_NOT_COMMITTED;   /* 2: updated, not refitted */
    if (px < 0 || py < 0 || px >= w || py >= h) return RT_ERR_RANGE;
    e = rt_camera_ray(cam, w, h, (float)px + 0.5f, (float)py + 0.5f, &r, &tmin);
    if (e) return e;
    return rt_intersect(s, &r, tmin, INFINITY, hit);
}
