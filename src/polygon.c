/* polygon.c -- the polygon kept whole and tested point-in-polygon: one
 * that is self-intersecting or has more than 1024 vertices (what
 * becomes of the others, scene.c plan_polygon: a star, star.c, or
 * triangles).  The plane hit and a 2D even-odd crossing test (Haines,
 * "Point in Polygon Strategies", Graphics Gems IV, planar.c) on the two
 * axes the normal projects least onto. */
#include "geom.h"

/* The even-odd test (a star is tested by star.c: kind.h picks). */
int rti_polygon_intersect(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r,
                      float tmin, float tmax, hit_rec *h)
{
    float dn, t;
    dn = v_dot(p->n, r->d);
    if (dn == 0) return 0;
    t = (p->d - v_dot(p->n, r->o)) / dn;
    if (!(t > tmin && t < tmax)) return 0;
    if (!rti_polygon_contains(pool + p->first, p->count, p->axis, v_madd(r->o, r->d, t))) return 0;
    h->t = t;
    return 1;
}

void rti_polygon_bounds(const prim_polygon *p, const rt_vec3 *pool, bvh_box *b)
{
    rt_vec3 lo = pool[p->first], hi = lo;
    uint32_t i, m = p->count + (uint32_t)polygon_is_star(p);   /* a star's centre too, as its wedges had */
    for (i = 1; i < m; i++) {
        lo = v_min(lo, pool[p->first + i]);
        hi = v_max(hi, pool[p->first + i]);
    }
    b->lo[0] = lo.x; b->lo[1] = lo.y; b->lo[2] = lo.z;
    b->hi[0] = hi.x; b->hi[1] = hi.y; b->hi[2] = hi.z;
    if (!polygon_is_star(p)) box_pad(b);
}

void rti_polygon_surface(const prim_polygon *p, hit_surface *o)
{
    o->ng = p->n;
    o->p = v_madd(o->p, o->ng, p->d - v_dot(o->ng, o->p));
}
