/* star.c -- star polygons: a polygon of 8 or more vertices, star-shaped
 * around its centre c (the vertex mean; SPD's gear faces), kept as one
 * primitive that stands for the fan of wedges (c, v_i, v_i+1).  Stored
 * as triangles, such a fan is n long wedges whose boxes all overlap at c
 * and the BVH cannot tell them apart; as one primitive it is one box.
 *
 * A test finds the ray's wedge and then decides it with exactly the
 * watertight test (Woop, Benthin and Wald 2013) that the fan's triangle
 * (c, v_k, v_k+1) would get, on the same float edge functions: hit or
 * miss, t, u, v, and the rim edges shared with neighbouring triangles are
 * as they were with the fan.
 *
 *  1. The guess: the plane hit q and a search over the spokes c -> v_i,
 *     angularly ordered round c (Preparata and Shamos' wedge search, with
 *     a half-turn split and cross products instead of angles), in a 2D
 *     projection; O(log n).
 *  2. The answer: the shear-space edge function E_i of spoke i says on
 *     which side of it the ray passes, in the very floats the fan's
 *     triangles computed (wedge k's W is E_k and its V is -E_k+1 exactly).
 *     If the guess is off by rounding the signs say which way to step, so
 *     the wedge decided is one the fan's own signs put the ray in.  Where
 *     a spoke's E is within rounding of zero (the ray through a spoke, a
 *     vertex or c) the wedge across it is tested too, and the closer hit
 *     kept, as the fan's BVH would.
 *  3. Where the projected wedges sink into rounding (rays near the plane's
 *     direction, or far away from thin wedges) every wedge is tested: the
 *     fan, one primitive.
 *
 * tests/check_star.c compares all of it with the fan ray by ray. */
#include "geom.h"

#define TWO_PI 6.28318530717958647692
#define STAR_GRAZE 0x1p-10f     /* |cos| below about this: test every wedge */
#define STAR_SLACK 0x1p-12f     /* plane t vs the wedge's t: early-out margin */
#define STAR_NEAR 0x1p-20f      /* an edge function this close to 0 may have the wrong sign */
#define STAR_STEPS 8            /* the guess off by more: test every wedge */

/* ---- set-up */

/* The centre and the first vertex half a turn or more round from v_0.
 * Angles (in double, here only) also check that every wedge turns the
 * same way by less than half a turn and that they add up to one turn: a
 * polygon winding twice round c (an {8/3} star) passes the edge test of
 * rti_polygon_star_centre but is not one fan. */
int rti_star_setup(const rt_vec3 *v, int32_t n, rt_vec3 normal, rt_vec3 *centre, uint32_t *half)
{
    int drop = rti_polygon_drop_axis(normal);
    double sign = v_comp(normal, drop) >= 0 ? 1.0 : -1.0, turn = 0;
    float cx, cy, x0, y0;
    int32_t i;
    if (n < STAR_MIN_VERTICES || !rti_polygon_star_centre(v, n, normal, centre)) return 0;
    *half = 0;
    polygon_project(*centre, drop, &cx, &cy);
    polygon_project(v[0], drop, &x0, &y0);
    for (i = 0; i < n; i++) {
        float x1, y1;
        double ax = (double)x0 - cx, ay = (double)y0 - cy, bx, by, w;
        polygon_project(v[(i + 1) % n], drop, &x1, &y1);
        bx = (double)x1 - cx; by = (double)y1 - cy;
        w = atan2(sign * (ax * by - ay * bx), ax * bx + ay * by);
        if (!(w > 0 && w < TWO_PI / 2)) return 0;
        turn += w;
        if (*half == 0 && turn >= TWO_PI / 2) *half = (uint32_t)i + 1;
        x0 = x1; y0 = y1;
    }
    return fabs(turn - TWO_PI) <= 1e-6 && *half >= 2 && *half < (uint32_t)n;
}

/* How far the vertices stray from the plane (the wedges' own planes are
 * within that), and the narrowest wedge: the smallest distance h of a
 * wedge's vertex from its other spoke's line.  A shear-space vertex is
 * off by some ULPs of its distance D from the ray origin; once that nears
 * h |cos|, rounding can reorder the projected spokes and the search may
 * end in another wedge than the one the rounded fan hits.  So below
 * |cos| = 2^-14 D / h every wedge is tested (graze = 2^-14 / h): in
 * tests/check_star.c 2^-17 still let such rays through, 2^-16 none in 11
 * million. */
void rti_star_tolerances(prim_polygon *p, const rt_vec3 *v, rt_vec3 c)
{
    double dev = 0, h = INFINITY;
    uint32_t i;
    for (i = 0; i <= p->count; i++) {
        rt_vec3 q = i < p->count ? v[i] : c;
        double e = fabs((double)p->n.x * q.x + (double)p->n.y * q.y + (double)p->n.z * q.z - p->d);
        if (e > dev) dev = e;
    }
    for (i = 0; i < p->count; i++) {
        rt_vec3 a = v[i], b = v[i + 1 == p->count ? 0 : i + 1];
        double ax = (double)a.x - c.x, ay = (double)a.y - c.y, az = (double)a.z - c.z;
        double bx = (double)b.x - c.x, by = (double)b.y - c.y, bz = (double)b.z - c.z;
        double cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
        double la = sqrt(ax * ax + ay * ay + az * az), lb = sqrt(bx * bx + by * by + bz * bz);
        double w = sqrt(cx * cx + cy * cy + cz * cz) / (la > lb ? la : lb);
        if (w < h) h = w;
    }
    /* The inner disk: no edge comes closer to c (star-shaped round c, so
     * the disk lies inside the polygon, away from every rim edge). */
    {
        double rin = INFINITY;
        for (i = 0; i < p->count; i++) {
            rt_vec3 a = v[i], b = v[i + 1 == p->count ? 0 : i + 1];
            double ex = (double)b.x - a.x, ey = (double)b.y - a.y, ez = (double)b.z - a.z;
            double fx = (double)c.x - a.x, fy = (double)c.y - a.y, fz = (double)c.z - a.z;
            double ee = ex * ex + ey * ey + ez * ez, u = ee > 0 ? (fx * ex + fy * ey + fz * ez) / ee : 0, dx, dy, dz;
            u = u < 0 ? 0 : u > 1 ? 1 : u;
            dx = fx - u * ex; dy = fy - u * ey; dz = fz - u * ez;
            if (sqrt(dx * dx + dy * dy + dz * dz) < rin) rin = sqrt(dx * dx + dy * dy + dz * dz);
        }
        p->rin = rin < INFINITY ? (float)(rin * (1.0 - 0x1p-20)) : 0.0f;
    }
    {
        double rout = 0;
        for (i = 0; i < p->count; i++) {
            double dx = (double)v[i].x - c.x, dy = (double)v[i].y - c.y, dz = (double)v[i].z - c.z;
            double d2 = sqrt(dx * dx + dy * dy + dz * dz);
            if (d2 > rout) rout = d2;
        }
        p->rout = (float)(rout * (1.0 + 0x1p-20));
    }
    p->dev = (float)(dev * (1.0 + 0x1p-20));
    p->graze = h > 0 ? (float)(0x1p-14 / h * (1.0 + 0x1p-20)) : FLT_MAX;
}

/* ---- intersection */

/* Wedge k, tested as the fan triangle (c, v_k, v_k+1). */
static FORCE_INLINE int star_wedge(const prim_polygon *p, const rt_vec3 *v, woop_vert c, uint32_t k,
                                   const ray_ctx *r, float tmin, float tmax, hit_rec *h, int once)
{
    uint32_t k1 = k + 1 == p->count ? 0 : k + 1;
    if (!woop_hit_rule(c, woop_vertex(r, v[k]), woop_vertex(r, v[k1]), v - 1, &v[k], &v[k1], r, tmin, tmax, h, once))
        return 0;
    h->part = k;
    return 1;
}

static FORCE_INLINE int scan_rule(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin,
                                  float tmax, hit_rec *h, int once)
{
    const rt_vec3 *v = pool + p->first + 1;
    woop_vert c = woop_vertex(r, pool[p->first]), a = woop_vertex(r, v[0]), first = a, b;
    uint32_t k;
    int found = 0;
    hit_rec tmp;
    for (k = 0; k < p->count; k++) {
        b = k + 1 < p->count ? woop_vertex(r, v[k + 1]) : first;
        if (woop_hit_rule(c, a, b, &pool[p->first], &v[k], &v[k + 1 < p->count ? k + 1 : 0], r, tmin, tmax, &tmp,
                          once)) {
            tmp.part = k;
            *h = tmp; tmax = tmp.t; found = 1;
        }
        a = b;
    }
    return found;
}

int rti_star_scan(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    return scan_rule(p, pool, r, tmin, tmax, h, 0);
}

/* 1 if edge function e = p.x q.y - p.y q.x is within a few roundings of
 * zero, where its float sign may not be the exact one (and a wedge whose
 * test falls back to double may see the other sign). */
static inline int near_zero(woop_vert p, woop_vert q, float e)
{
    return fabsf(e) <= STAR_NEAR * (fabsf(p.x * q.y) + fabsf(p.y * q.x));
}

/* The plane hit q is at most half a turn on from the spoke to p when
 * (p - c) x (q - c) >= 0 in the projection dropping axis drop, with w =
 * q - c carrying the projection's orientation: p x w >= c x w. */
static FORCE_INLINE int star_before(rt_vec3 p, int drop, float wx, float wy, float cw)
{
    float x, y;
    polygon_project(p, drop, &x, &y);
    return x * wy - y * wx >= cw;
}

/* The guess: k with the plane hit q = o + t d between spokes k and k + 1,
 * by rounded 2D signs (near a spoke they may round either way).  Spokes
 * [0, half) are within half a turn of spoke 0, so one test picks the half
 * of the turn q is in, and within it the test is monotone (spoke half - 1
 * comes before any q in the other half, spoke n = spoke 0 after any).
 * [k, k + len), k known to come before q, is then narrowed by one level of
 * seven independent tests and then binary steps; trip counts depend on len
 * only and each level is a count or a select, not a branch, so nothing
 * mispredicts and the chain of dependent loads is 5 deep, not 7 (for
 * n = 144).  Inlined with drop a constant: no branch picks components. */
static FORCE_INLINE uint32_t star_guess(const prim_polygon *p, const rt_vec3 *v, rt_vec3 c, const ray_ctx *r,
                                        float t, int drop)
{
    float ox, oy, dx, dy, cx, cy, wx, wy, cw, sg = v_comp(p->n, drop) >= 0 ? 1.0f : -1.0f;
    uint32_t k, len;
    int up;
    polygon_project(r->o, drop, &ox, &oy);
    polygon_project(r->d, drop, &dx, &dy);
    polygon_project(c, drop, &cx, &cy);
    wx = sg * (ox + dx * t - cx);
    wy = sg * (oy + dy * t - cy);
    cw = cx * wy - cy * wx;
    up = star_before(v[0], drop, wx, wy, cw);
    k = up ? 0 : p->half - 1;
    len = up ? p->half : p->count + 1 - p->half;
    if (len >= 8) {
        const uint32_t step = len / 8;
        const rt_vec3 *b = v + k;
        int m = star_before(b[step], drop, wx, wy, cw) + star_before(b[2 * step], drop, wx, wy, cw) +
                star_before(b[3 * step], drop, wx, wy, cw) + star_before(b[4 * step], drop, wx, wy, cw) +
                star_before(b[5 * step], drop, wx, wy, cw) + star_before(b[6 * step], drop, wx, wy, cw) +
                star_before(b[7 * step], drop, wx, wy, cw);
        k += step * (uint32_t)m;
        len -= 7 * step;
    }
    while (len > 1) {
        const uint32_t step = len / 2;
        k = star_before(v[k + step], drop, wx, wy, cw) ? k + step : k;
        len -= step;
    }
    return k;
}

/* once = 1: every wedge decided by the half-open rule (rti_star_crossing). */
static FORCE_INLINE int star_rule(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin,
                                  float tmax, hit_rec *h, int once)
{
    const rt_vec3 *v = pool + p->first + 1, c = pool[p->first];
    const uint32_t n = p->count;
    float dn = v_dot(p->n, r->d), num, inv, t, slack, s, ea, eb, far;
    woop_vert wc, wa, wb;
    uint32_t k, k1, steps;
    int found;
    hit_rec tmp;
    /* Near the plane's direction, or far from thin wedges, the wedges'
     * shear-space areas sink into rounding and their signs need not
     * agree: every wedge, as the fan.  |dn sz| is |cos| |d| / |d_kz|, in
     * [|cos|, 3^(1/2) |cos|]. */
    far = v_maxabs(v_sub(c, r->o)) * p->graze;
    if (fabsf(dn * r->sz) < (far > STAR_GRAZE ? far : STAR_GRAZE)) return scan_rule(p, pool, r, tmin, tmax, h, once);
    /* The plane's t only rules out what is clearly out of range (by 2^-12
     * of the magnitudes involved, and by the vertices' distance from the
     * plane); the wedge's own t decides. */
    num = p->d - v_dot(p->n, r->o);
    inv = 1.0f / dn;
    t = num * inv;
    slack = ((fabsf(num) + fabsf(p->d) + fabsf(num - p->d)) * STAR_SLACK + p->dev) * fabsf(inv);
    if (!(t > tmin - slack && t < tmax + slack)) return 0;
    /* Clearly outside the disk that holds every wedge: no wedge is hit
     * (the margin covers the plane hit's float error, by the same 2^-12
     * of the distances as the inner disk of rti_star_occludes, and a t off by
     * slack).  Rays through a box corner or between the teeth stop here. */
    {
        rt_vec3 e = v_sub(v_madd(r->o, r->d, t), c);
        float lim = p->rout + (v_maxabs(v_sub(c, r->o)) + v_maxabs(v_scale(r->d, t)) + p->rout) * STAR_SLACK +
                    2.0f * slack * v_maxabs(r->d);
        if (v_dot(e, e) > lim * lim) return 0;
    }
    switch (p->axis) {
    case 0: k = star_guess(p, v, c, r, t, 0); break;
    case 1: k = star_guess(p, v, c, r, t, 1); break;
    default: k = star_guess(p, v, c, r, t, 2); break;
    }
    /* Every wedge winds like the polygon, round n, so its watertight
     * determinant has the sign s of -dot(n, d): the ray is on wedge k's
     * side of spoke k when s E_k >= 0 and on its side of spoke k + 1 when
     * s E_k+1 <= 0.  Step until both hold. */
    s = dn < 0 ? 1.0f : -1.0f;
    k1 = k + 1 == n ? 0 : k + 1;
    wc = woop_vertex(r, c);
    wa = woop_vertex(r, v[k]); ea = woop_edge(wa, wc);
    wb = woop_vertex(r, v[k1]); eb = woop_edge(wb, wc);
    for (steps = 0; !(s * ea >= 0 && !(s * eb >= 0)); steps++) {
        if (steps == STAR_STEPS) return scan_rule(p, pool, r, tmin, tmax, h, once);
        if (!(s * ea >= 0)) {
            k1 = k; wb = wa; eb = ea;
            k = k == 0 ? n - 1 : k - 1;
            wa = woop_vertex(r, v[k]); ea = woop_edge(wa, wc);
        } else {
            k = k1; wa = wb; ea = eb;
            k1 = k1 + 1 == n ? 0 : k1 + 1;
            wb = woop_vertex(r, v[k1]); eb = woop_edge(wb, wc);
        }
    }
    found = woop_hit_rule(wc, wa, wb, &pool[p->first], &v[k], &v[k1], r, tmin, tmax, h, once);
    if (found) h->part = k;
    /* A spoke within rounding of the ray: the wedge across it may be the
     * fan's answer (or a closer one, on the spoke itself). */
    if (near_zero(wa, wc, ea) && star_wedge(p, v, wc, k == 0 ? n - 1 : k - 1, r, tmin, found ? h->t : tmax, &tmp, once)) {
        *h = tmp; found = 1;
    }
    if (near_zero(wb, wc, eb) && star_wedge(p, v, wc, k1, r, tmin, found ? h->t : tmax, &tmp, once)) {
        *h = tmp; found = 1;
    }
    return found;
}

int rti_star_intersect(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    return star_rule(p, pool, r, tmin, tmax, h, 0);
}

int rti_star_crossing(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    return star_rule(p, pool, r, tmin, tmax, h, 1);
}

/* Shadow rays: a plane hit well inside the inner disk and well inside
 * (tmin, tmax) is a hit whichever wedge the fan would have found it in
 * (the wedge search and its Woop test are what cost), so it is answered
 * from the plane alone.  Margins: the plane's t against the wedge's by
 * rti_star_intersect's own early-out slack; the hit point by 2^-12 of the
 * distances involved (its float error is a few ULPs of them).  Grazing
 * rays, where the fan's rounding decides, and everything near the rim or
 * the interval's ends take rti_star_intersect; tests/check_star.c compares
 * the two on every kind of ray. */
int rti_star_occludes(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin, float tmax)
{
    const rt_vec3 c = pool[p->first];
    float dn = v_dot(p->n, r->d), far, dist = v_maxabs(v_sub(c, r->o));
    hit_rec tmp;
    far = dist * p->graze;
    if (p->rin > 0 && !(fabsf(dn * r->sz) < (far > STAR_GRAZE ? far : STAR_GRAZE))) {
        float num = p->d - v_dot(p->n, r->o), inv = 1.0f / dn, t = num * inv;
        float slack = ((fabsf(num) + fabsf(p->d) + fabsf(num - p->d)) * STAR_SLACK + p->dev) * fabsf(inv);
        if (t > tmin + slack && t < tmax - slack) {
            rt_vec3 e = v_sub(v_madd(r->o, r->d, t), c);
            float lim = p->rin - (dist + v_maxabs(v_scale(r->d, t)) + p->rin) * STAR_SLACK;
            if (lim > 0 && v_dot(e, e) < lim * lim) return 1;
        }
    }
    return rti_star_intersect(p, pool, r, tmin, tmax, &tmp);
}

void rti_star_surface(const prim_polygon *p, const rt_vec3 *pool, const hit_rec *h, hit_surface *o)
{
    /* The wedge's point and normal, exactly as its fan triangle gave
     * them: a star shades bit for bit like the fan. */
    const rt_vec3 *v = pool + p->first;
    o->p = blend3(v[0], v[1 + h->part], v[1 + (h->part + 1 == p->count ? 0 : h->part + 1)], h->u, h->v);
    o->ng = v[1 + p->count + h->part];        /* the wedge's rti_triangle_geom_normal, kept at add */
    o->primitive = (int32_t)h->part;
    o->u = h->u; o->v = h->v;
}
