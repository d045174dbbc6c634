/* sphere.c -- ray/sphere.  The default test is the numerically stable form
 * of Haines et al., "Precision Improvements for Ray/Sphere Intersection"
 * (Ray Tracing Gems, ch. 7, 2019): the discriminant from the distance of
 * the centre to the ray line, and the smaller root from c/q, so a small
 * sphere far away keeps its hit in float. */
#include "geom.h"

/* Both roots (t0 <= t1) of the ray/sphere equation; 0 if the line misses. */
int rti_sphere_roots(const prim_sphere *p, const ray_ctx *r, float *t0, float *t1)
{
    rt_vec3 f = v_sub(r->o, p->c);
    float a = v_dot(r->d, r->d);
    float b = -v_dot(f, r->d);              /* half of -B */
    rt_vec3 g = v_madd(f, r->d, b / a);     /* centre to closest point on the line */
    float disc = a * (p->r * p->r - v_dot(g, g));
    float c, q;
    if (disc < 0) return 0;
    c = v_dot(f, f) - p->r * p->r;
    q = b + copysignf(sqrtf(disc), b);
    if (q == 0) { *t0 = *t1 = 0; return 1; }
    *t0 = c / q;
    *t1 = q / a;
    if (*t0 > *t1) { float t = *t0; *t0 = *t1; *t1 = t; }
    return 1;
}

/* An inside-only sphere hides the outer side: a root counts only where the
 * ray is leaving (moving outwards), i.e. the larger root. */
int rti_sphere_intersect(const prim_sphere *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    float t0, t1;
    if (!rti_sphere_roots(p, r, &t0, &t1)) return 0;
    if (!sphere_inside_only(p) && t0 > tmin && t0 < tmax) { h->t = t0; return 1; }
    if (t1 > tmin && t1 < tmax) { h->t = t1; return 1; }
    return 0;
}

int rti_sphere_crossings(const prim_sphere *p, const ray_ctx *r, float tmin, float tmax)
{
    float t0, t1;
    int n = 0;
    if (!rti_sphere_roots(p, r, &t0, &t1)) return 0;
    if (!sphere_inside_only(p) && t0 > tmin && t0 < tmax) n++;
    if (t1 > tmin && t1 < tmax) n++;
    return n;
}

void rti_sphere_bounds(const prim_sphere *p, bvh_box *b)
{
    b->lo[0] = p->c.x - p->r; b->lo[1] = p->c.y - p->r; b->lo[2] = p->c.z - p->r;
    b->hi[0] = p->c.x + p->r; b->hi[1] = p->c.y + p->r; b->hi[2] = p->c.z + p->r;
    box_pad(b);
}

rt_vec3 rti_sphere_normal(const prim_sphere *p, rt_vec3 point)
{
    return v_norm(v_sub(point, p->c));
}

void rti_sphere_surface(const prim_sphere *p, const hit_rec *h, hit_surface *o)
{
    (void)h;
    o->ng = rti_sphere_normal(p, o->p);
    /* o + t d carries the error of t, which grows with the ray's length;
     * back on the surface the point's error is a few ULPs of its own
     * coordinates, which is what offset.c assumes (pbrt reprojects sphere
     * hits the same way). */
    o->p = v_madd(p->c, o->ng, p->r);
}
