/* triangle4.c -- four triangles of a BVH leaf tested at once: the
 * watertight test of triangle.c (Woop, Benthin and Wald, JCGT 2013) on
 * one SSE lane per triangle, the vertices stored structure-of-arrays in
 * the leaf (as Embree's triangle4 does) so the ray's shear permutation is
 * just a choice of rows.
 *
 * Each lane performs exactly the IEEE operations of rti_triangle_intersect in
 * the same order, and a lane whose edge function is exactly zero (the
 * case rti_triangle_intersect redoes in double) is handed to
 * rti_triangle_intersect itself, so the SSE path, the scalar path
 * (-DWHITTED_SCALAR) and the one-triangle test agree bit for bit.  Of
 * several hits the nearest wins and, at equal t, the lower lane: what a
 * sequential loop with a shrinking tmax keeps. */
#include "scene_layout.h"
#include "tri4_kernel.h"

#if CONFIG_SSE2
#include <emmintrin.h>
#define USE_SSE 1
#endif

void rti_tri4_fill(tri4_block *b, const rt_scene *s, const uint32_t *tri, int n)
{
    int lane, a;
    for (lane = 0; lane < 4; lane++) {
        const prim_triangle *t = lane < n ? &s->triangle_stage[tri[lane]] : NULL;
        const rt_vec3 *v[3];
        if (!t) {
            /* Empty lanes are masked by index; zeros keep them finite. */
            for (a = 0; a < 9; a++) b->v[a][lane] = 0.0f;
            b->tri[lane] = NO_REF;
            continue;
        }
        v[0] = &t->v0; v[1] = &t->v1; v[2] = &t->v2;
        for (a = 0; a < 3; a++) {
            b->v[3 * a][lane] = v[a]->x;
            b->v[3 * a + 1][lane] = v[a]->y;
            b->v[3 * a + 2][lane] = v[a]->z;
        }
        b->tri[lane] = tri[lane];
    }
}


/* The one-triangle test on a lane: its vertices are the triangle's (its
 * only copy after commit), so the answer is rti_triangle_intersect's. */
static int lane_intersect(const tri4_block *b, int lane, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    prim_triangle t;
    tri4_lane_get(b, lane, &t);
    return rti_triangle_intersect(&t, r, tmin, tmax, h);
}

int rti_tri4_closest(const tri4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    int lane, found = 0;
    (void)s;    /* the lanes hold the triangles */
#ifdef USE_SSE
    float t[4], u[4], v[4];
    int slow, m = tri4_sse(b, r, tmin, tmax, t, u, v, &slow);
    if (!(m | slow)) return 0;
    if (!slow) {
        /* Every hit lane is below tmax: the nearest, the lower on equal t. */
        lane = tri4_nearest_lane(m, t);
        h->t = t[lane]; h->u = u[lane]; h->v = v[lane];
        h->ref = REF_MAKE(RT_KIND_TRIANGLE, b->tri[lane]);
        return 1;
    }
    for (lane = 0; lane < 4; lane++) {
        hit_rec tmp;
        if (m & (1 << lane)) {
            if (!(t[lane] < tmax)) continue;
            tmp.t = t[lane]; tmp.u = u[lane]; tmp.v = v[lane];
        } else if (!(slow & (1 << lane)) || !lane_intersect(b, lane, r, tmin, tmax, &tmp)) {
            continue;
        }
        tmp.ref = REF_MAKE(RT_KIND_TRIANGLE, b->tri[lane]);
        *h = tmp; tmax = tmp.t; found = 1;
    }
#else
    for (lane = 0; lane < 4; lane++) {
        hit_rec tmp;
        if (b->tri[lane] == NO_REF) continue;
        if (lane_intersect(b, lane, r, tmin, tmax, &tmp)) {
            tmp.ref = REF_MAKE(RT_KIND_TRIANGLE, b->tri[lane]);
            *h = tmp; tmax = tmp.t; found = 1;
        }
    }
#endif
    return found;
}

int rti_tri4_any(const tri4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax)
{
    int lane;
    (void)s;
#ifdef USE_SSE
    float t[4], u[4], v[4];
    int slow, m = tri4_sse(b, r, tmin, tmax, t, u, v, &slow);
    hit_rec tmp;
    if (m) return 1;
    for (lane = 0; lane < 4; lane++)
        if ((slow & (1 << lane)) && lane_intersect(b, lane, r, tmin, tmax, &tmp))
            return 1;
#else
    hit_rec tmp;
    for (lane = 0; lane < 4; lane++)
        if (b->tri[lane] != NO_REF && lane_intersect(b, lane, r, tmin, tmax, &tmp))
            return 1;
#endif
    return 0;
}
