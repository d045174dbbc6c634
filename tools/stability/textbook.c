/* textbook.c -- the textbook sphere and triangle tests, moved out of the
 * core (they only ever served the stability report): cases 2 and 3 of
 * docs/stability.md show what they lose against rti_sphere_intersect and the
 * watertight rti_triangle_intersect. */
#include "textbook.h"

int sphere_intersect_naive(const prim_sphere *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    rt_vec3 f = v_sub(r->o, p->c);
    float a = v_dot(r->d, r->d), b = v_dot(f, r->d), c = v_dot(f, f) - p->r * p->r;
    float disc = b * b - a * c, sq, t;
    if (disc < 0) return 0;
    sq = sqrtf(disc);
    t = (-b - sq) / a;
    if (!sphere_inside_only(p) && t > tmin && t < tmax) { h->t = t; return 1; }
    t = (-b + sq) / a;
    if (t > tmin && t < tmax) { h->t = t; return 1; }
    return 0;
}

int triangle_intersect_mt(const prim_triangle *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    rt_vec3 e1 = v_sub(p->v1, p->v0), e2 = v_sub(p->v2, p->v0);
    rt_vec3 pv = v_cross(r->d, e2), tv, qv;
    float det = v_dot(e1, pv), inv, u, v, t;
    if (det == 0.0f) return 0;
    inv = 1.0f / det;
    tv = v_sub(r->o, p->v0);
    u = v_dot(tv, pv) * inv;
    if (u < 0.0f || u > 1.0f) return 0;
    qv = v_cross(tv, e1);
    v = v_dot(r->d, qv) * inv;
    if (v < 0.0f || u + v > 1.0f) return 0;
    t = v_dot(e2, qv) * inv;
    if (!(t > tmin && t < tmax)) return 0;
    h->t = t; h->u = u; h->v = v;
    return 1;
}
