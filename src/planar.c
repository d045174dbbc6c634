/* planar.c -- the 2D geometry of planar polygons that the polygon kinds
 * (polygon.c, star.c) and the polygon decision (scene.c) share: the
 * dropped axis, point in polygon, Newell's normal, star-shape test, ear
 * clipping; and the half-open branch of the watertight test in the ray's
 * shear plane (geom.h), which triangles, star wedges and mesh triangles
 * share.  Below the kinds: it calls none of them. */
#include "geom.h"

/* woop_hit_rule's rare branch, with the half-open edge rule (geom.h). */
int rti_woop_hit_half_open(const rt_vec3 *pa, const rt_vec3 *pb, const rt_vec3 *pc, const ray_ctx *r, float tmin,
                       float tmax, hit_rec *h)
{
    woop_vert a = woop_vertex(r, *pa), b = woop_vertex(r, *pb), c = woop_vertex(r, *pc);
    float U = woop_edge_d(c, b), V = woop_edge_d(a, c), W = woop_edge_d(b, a);
    if (U == 0.0f || V == 0.0f || W == 0.0f) {
        /* U, V, W > 0 wind c -> b, a -> c, b -> a round the inside (geom.h). */
        float sg = U > 0 || V > 0 || W > 0 ? 1.0f : -1.0f;
        if ((U == 0.0f && !woop_edge_claims(c, b, sg)) || (V == 0.0f && !woop_edge_claims(a, c, sg)) ||
            (W == 0.0f && !woop_edge_claims(b, a, sg)))
            return 0;
    }
    return woop_finish(a, b, c, r, tmin, tmax, h, U, V, W);
}


int rti_polygon_drop_axis(rt_vec3 normal)
{
    rt_vec3 a = v3(fabsf(normal.x), fabsf(normal.y), fabsf(normal.z));
    return a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
}

int rti_polygon_contains(const rt_vec3 *v, uint32_t n, int drop, rt_vec3 q)
{
    float qx, qy, x0, y0, x1, y1;
    uint32_t i;
    int inside = 0;
    polygon_project(q, drop, &qx, &qy);
    polygon_project(v[n - 1], drop, &x0, &y0);
    for (i = 0; i < n; i++) {
        polygon_project(v[i], drop, &x1, &y1);
        /* Half-open rule on y so a vertex on the scan line counts once. */
        if ((y0 > qy) != (y1 > qy)) {
            float xc = x0 + (qy - y0) * (x1 - x0) / (y1 - y0);
            if (qx < xc) inside = !inside;
        }
        x0 = x1; y0 = y1;
    }
    return inside;
}


/* Newell's method: robust for concave and slightly non-planar polygons. */
rt_vec3 rti_polygon_newell(const rt_vec3 *v, int32_t n)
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

/* Twice the signed area of 2D triangle (a, b, c). */
static double cross2(const rt_vec3 *v, int drop, int a, int b, int c)
{
    float ax, ay, bx, by, cx, cy;
    polygon_project(v[a], drop, &ax, &ay);
    polygon_project(v[b], drop, &bx, &by);
    polygon_project(v[c], drop, &cx, &cy);
    return ((double)bx - ax) * ((double)cy - ay) - ((double)by - ay) * ((double)cx - ax);
}

/* 1 if p lies inside or on triangle (a, b, c) of orientation sign. */
static int in_triangle(const rt_vec3 *v, int drop, int a, int b, int c, int p, double sign)
{
    return cross2(v, drop, a, b, p) * sign >= 0 && cross2(v, drop, b, c, p) * sign >= 0 &&
           cross2(v, drop, c, a, p) * sign >= 0;
}

/* 1 if every edge sees point c strictly on its inner side: the polygon
 * is star-shaped around c, and the fan (c, v_i, v_i+1) triangulates it
 * with wedges far more compact than ear clipping's slivers (a gear face
 * becomes one wedge per tooth edge). */
int rti_polygon_star_centre(const rt_vec3 *v, int32_t n, rt_vec3 normal, rt_vec3 *centre)
{
    rt_vec3 c = v3(0, 0, 0);
    int drop = rti_polygon_drop_axis(normal);
    double sign = v_comp(normal, drop) >= 0 ? 1.0 : -1.0;
    float cx, cy;
    int32_t i;
    for (i = 0; i < n; i++) c = v_add(c, v[i]);
    c = v_scale(c, 1.0f / (float)n);
    polygon_project(c, drop, &cx, &cy);
    for (i = 0; i < n; i++) {
        float ax, ay, bx, by;
        polygon_project(v[i], drop, &ax, &ay);
        polygon_project(v[(i + 1) % n], drop, &bx, &by);
        if ((((double)bx - ax) * ((double)cy - ay) - ((double)by - ay) * ((double)cx - ax)) * sign <= 0) return 0;
    }
    /* Project the centre onto the plane through v[0]: it must lie on it. */
    *centre = v_madd(c, normal, v_dot(normal, v_sub(v[0], c)));
    return 1;
}

/* Ear clipping (Meisters 1975) in the projection along the normal's
 * dominant axis: correct for any simple polygon, convex or concave (the
 * gears' toothed faces), unlike a fan.  Triangles keep the polygon's
 * winding.  Collinear corners are dropped without a triangle.  Returns
 * the triangle count, or -1 if the polygon is not simple (no ear left). */
int32_t rti_polygon_triangulate(const rt_vec3 *v, int32_t n, rt_vec3 normal, uint16_t *tri)
{
    uint16_t idx[POLYGON_EAR_MAX];
    int drop = rti_polygon_drop_axis(normal);
    double sign = v_comp(normal, drop) >= 0 ? 1.0 : -1.0;
    int32_t count = n, out = 0, i, misses = 0, at = 0;
    if (n < 3 || n > POLYGON_EAR_MAX) return -1;
    for (i = 0; i < n; i++) idx[i] = (uint16_t)i;
    while (count > 3) {
        int ip = (at + count - 1) % count, in = (at + 1) % count;
        int pa = idx[ip], pb = idx[at], pc = idx[in], ear;
        double cr = cross2(v, drop, pa, pb, pc) * sign;
        if (cr == 0) ear = 2;                       /* collinear: drop the corner */
        else if (cr < 0) ear = 0;                   /* reflex */
        else {
            ear = 1;
            for (i = 0; i < count && ear; i++) {
                int q = idx[i];
                if (q == pa || q == pb || q == pc) continue;
                if ((v[q].x == v[pa].x && v[q].y == v[pa].y && v[q].z == v[pa].z) ||
                    (v[q].x == v[pc].x && v[q].y == v[pc].y && v[q].z == v[pc].z))
                    continue;                       /* duplicate of a corner */
                if (in_triangle(v, drop, pa, pb, pc, q, sign)) ear = 0;
            }
        }
        if (!ear) {
            if (++misses > count) return -1;        /* went round without an ear */
            at = in;
            continue;
        }
        if (ear == 1) {
            tri[3 * out] = (uint16_t)pa; tri[3 * out + 1] = (uint16_t)pb; tri[3 * out + 2] = (uint16_t)pc;
            out++;
        }
        for (i = at; i + 1 < count; i++) idx[i] = idx[i + 1];
        count--;
        misses = 0;
        at = ip < at ? ip : ip - 1;                 /* retry the previous corner */
        if (at < 0 || at >= count) at = 0;
    }
    if (cross2(v, drop, idx[0], idx[1], idx[2]) * sign > 0) {
        tri[3 * out] = idx[0]; tri[3 * out + 1] = idx[1]; tri[3 * out + 2] = idx[2];
        out++;
    }
    return out;
}
