/* plane.c -- ray/plane.  Planes are unbounded, so they live outside the
 * BVH and every ray tests them directly. */
#include "geom.h"

int rti_plane_intersect(const prim_plane *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    float dn = v_dot(p->n, r->d), t;
    if (dn == 0) return 0;
    t = (p->d - v_dot(p->n, r->o)) / dn;
    if (!(t > tmin && t < tmax)) return 0;
    h->t = t;
    return 1;
}

void rti_plane_surface(const prim_plane *p, hit_surface *o)
{
    o->ng = p->n;
    o->p = v_madd(o->p, o->ng, p->d - v_dot(o->ng, o->p));   /* onto the plane, as rti_sphere_surface */
}
