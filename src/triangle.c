/* triangle.c -- ray/triangle.  The default is the watertight test of Woop,
 * Benthin and Wald, "Watertight Ray/Triangle Intersection" (JCGT 2013):
 * edge functions in a ray-aligned shear space, with a double-precision
 * fallback when an edge function is exactly zero, so rays through shared
 * edges and vertices never slip between two triangles.  Its pieces are in
 * geom.h (woop_vertex, woop_edge, woop_hit): star polygons decide
 * their wedges with the very same operations.  Moeller-Trumbore
 * (1997), for the crack comparison in the stability report, is in
 * tools/stability/textbook.c: it does not ship in the core. */
#include "geom.h"

int rti_triangle_intersect(const prim_triangle *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    return woop_hit(woop_vertex(r, p->v0), woop_vertex(r, p->v1), woop_vertex(r, p->v2), r, tmin, tmax, h);
}

int rti_triangle_crossing(const prim_triangle *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    return woop_hit_rule(woop_vertex(r, p->v0), woop_vertex(r, p->v1), woop_vertex(r, p->v2), &p->v0, &p->v1,
                         &p->v2, r, tmin, tmax, h, 1);
}

void rti_triangle_bounds(const prim_triangle *p, bvh_box *b)
{
    rt_vec3 lo = v_min(p->v0, v_min(p->v1, p->v2)), hi = v_max(p->v0, v_max(p->v1, p->v2));
    b->lo[0] = lo.x; b->lo[1] = lo.y; b->lo[2] = lo.z;
    b->hi[0] = hi.x; b->hi[1] = hi.y; b->hi[2] = hi.z;
}

rt_vec3 rti_triangle_geom_normal(const prim_triangle *p) { return triangle_geom_normal(p); }

void rti_triangle_surface(const prim_triangle *p, const rt_vec3 *normals, const hit_rec *h, hit_surface *o)
{
    /* The point from barycentrics lies on the triangle's plane, which
     * keeps the offset origin on the right side. */
    o->p = blend3(p->v0, p->v1, p->v2, h->u, h->v);
    o->ng = triangle_geom_normal(p);
    if (p->normals >= 0) {
        const rt_vec3 *n = &normals[3 * (size_t)p->normals];
        o->ns = v_norm(blend3(n[0], n[1], n[2], h->u, h->v));
        o->smooth = 1;
    }
    o->u = h->u; o->v = h->v;
}
