/* batch.c -- loops over the core's one-ray queries for bindings, so that
 * a Python batch costs one foreign call, not one per ray.  No threads
 * here: python/ splits a batch into chunks over its own threads (ctypes
 * releases the GIL in each call) and checks for Ctrl-C between chunks. */
#include <math.h>
#include "whitted_tools.h"

rt_status wt_camera_hits(const rt_scene *s, const rt_camera *cam, int32_t w, int32_t h,
                         int32_t y0, int32_t y1, rt_hit *hits)
{
    int32_t x, y;
    rt_hit probe;
    rt_status e;
    if (!hits) return RT_ERR_INVALID_ARG;
    if (w < 1 || h < 1 || y0 < 0 || y1 > h || y0 > y1) return RT_ERR_RANGE;
    /* rt_pick of one pixel checks the scene, the camera and the size once,
     * so the loop below fails only where rt_pick itself would. */
    e = rt_pick(s, cam, w, h, 0, 0, &probe);
    if (e < 0) return e;
    for (y = y0; y < y1; y++)
        for (x = 0; x < w; x++) {
            rt_ray r;
            float tmin;
            rt_hit *hit = &hits[(size_t)(y - y0) * (size_t)w + (size_t)x];
            e = rt_camera_ray(cam, w, h, (float)x + 0.5f, (float)y + 0.5f, &r, &tmin);
            if (e == RT_OK) e = rt_intersect(s, &r, tmin, INFINITY, hit);
            if (e < 0) return e;
        }
    return RT_OK;
}

rt_status wt_occluded_many(const rt_scene *s, const rt_ray *rays, int32_t n, float tmin, float tmax,
                           int32_t *occluded)
{
    int32_t i;
    if (n < 0 || (n > 0 && (!rays || !occluded))) return RT_ERR_INVALID_ARG;
    for (i = 0; i < n; i++) {
        rt_status e = rt_occluded(s, &rays[i], tmin, tmax);
        if (e < 0) return e;
        occluded[i] = e == RT_HIT;
    }
    return RT_OK;
}
