/* polygon.c -- planar polygons of any vertex count, convex or concave:
 * the plane hit, then a 2D even-odd crossing test (Haines, "Point in
 * Polygon Strategies", Graphics Gems IV) on the two axes the normal
 * projects least onto.  Convex polygons never get here: the scene stores
 * them as triangle fans. */
#include "internal.h"

static void drop_axis(rt_vec3 p, int drop, float *x, float *y)
{
    if (drop == 0) { *x = p.y; *y = p.z; }
    else if (drop == 1) { *x = p.z; *y = p.x; }
    else { *x = p.x; *y = p.y; }
}

int polygon_contains(const rt_vec3 *v, uint32_t n, int drop, rt_vec3 q)
{
    float qx, qy, x0, y0, x1, y1;
    uint32_t i;
    int inside = 0;
    drop_axis(q, drop, &qx, &qy);
    drop_axis(v[n - 1], drop, &x0, &y0);
    for (i = 0; i < n; i++) {
        drop_axis(v[i], drop, &x1, &y1);
        /* Half-open rule on y so a vertex on the scan line counts once. */
        if ((y0 > qy) != (y1 > qy)) {
            float xc = x0 + (qy - y0) * (x1 - x0) / (y1 - y0);
            if (qx < xc) inside = !inside;
        }
        x0 = x1; y0 = y1;
    }
    return inside;
}

int polygon_intersect(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r,
                      float tmin, float tmax, hit_rec *h)
{
    float dn = v_dot(p->n, r->d), t;
    if (dn == 0) return 0;
    t = (p->d - v_dot(p->n, r->o)) / dn;
    if (!(t > tmin && t < tmax)) return 0;
    if (!polygon_contains(pool + p->first, p->count, p->axis, v_madd(r->o, r->d, t))) return 0;
    h->t = t;
    return 1;
}

void polygon_bounds(const prim_polygon *p, const rt_vec3 *pool, bvh_box *b)
{
    rt_vec3 lo = pool[p->first], hi = lo;
    uint32_t i;
    for (i = 1; i < p->count; i++) {
        lo = v_min(lo, pool[p->first + i]);
        hi = v_max(hi, pool[p->first + i]);
    }
    b->lo[0] = lo.x; b->lo[1] = lo.y; b->lo[2] = lo.z;
    b->hi[0] = hi.x; b->hi[1] = hi.y; b->hi[2] = hi.z;
}

/* Newell's method: robust for concave and slightly non-planar polygons. */
rt_vec3 polygon_newell(const rt_vec3 *v, int32_t n)
{
    rt_vec3 s = v3(0, 0, 0);
    int32_t i;
    for (i = 0; i < n; i++) {
        rt_vec3 a = v[i], b = v[(i + 1) % n];
        s.x += (a.y - b.y) * (a.z + b.z);
        s.y += (a.z - b.z) * (a.x + b.x);
        s.z += (a.x - b.x) * (a.y + b.y);
    }
    return s;
}

/* Convex (and simple) iff every turn has the same sign about the normal
 * and the edges wind once around it.  Collinear vertices are allowed. */
int polygon_is_convex(const rt_vec3 *v, int32_t n, rt_vec3 normal)
{
    int32_t i;
    double turn = 0;
    for (i = 0; i < n; i++) {
        rt_vec3 a = v[i], b = v[(i + 1) % n], c = v[(i + 2) % n];
        rt_vec3 e0 = v_sub(b, a), e1 = v_sub(c, b);
        float l0 = v_len(e0), l1 = v_len(e1), cr;
        if (l0 == 0 || l1 == 0) return 0;
        cr = v_dot(v_cross(e0, e1), normal) / (l0 * l1);
        if (cr < -1e-6f) return 0;
        {
            float co = v_dot(e0, e1) / (l0 * l1);
            turn += atan2((double)cr, (double)co);
        }
    }
    return fabs(turn - 2 * 3.14159265358979323846) < 1e-3;
}
