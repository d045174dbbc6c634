/* check_polygon.c -- polygons through the public API against a second
 * method done here: random concave polygons (star-shaped, gear-like, combs)
 * in random planes, and rays through random points of their plane; the
 * library (rt_intersect on rt_scene_add_polygon) must say hit exactly where
 * the winding number, computed in double in the polygon's own 2D frame, is
 * non-zero.  Inside, the library keeps a star-shaped polygon of 8 or more
 * vertices as one star primitive (its fan of wedges searched, star.c;
 * compared with the fan itself in check_star.c), ear-clips other small
 * ones into triangles and keeps the point-in-polygon test only past 1024
 * vertices: all paths are checked the same way, whatever kind of
 * primitive answers. */
#include "check_util.h"

#define MAXV 1200

static uint32_t rng_state = 987654321u;
static double urand(void) { return test_urand(&rng_state); }
static double urange(double lo, double hi) { return lo + (hi - lo) * urand(); }

/* A polygon in 2D and the plane it is placed in: c + x e0 + y e1. */
typedef struct {
    int n;
    double x[MAXV], y[MAXV];
    double c[3], e0[3], e1[3], nrm[3];
} poly;

/* Winding number of (px, py) (Sunday's crossing form, sign by side). */
static int winding(const poly *p, double px, double py)
{
    int i, w = 0;
    for (i = 0; i < p->n; i++) {
        int j = (i + 1) % p->n;
        double x0 = p->x[i], y0 = p->y[i], x1 = p->x[j], y1 = p->y[j];
        double side = (x1 - x0) * (py - y0) - (px - x0) * (y1 - y0);
        if (y0 <= py) { if (y1 > py && side > 0) w++; }
        else if (y1 <= py && side < 0) w--;
    }
    return w;
}

/* Distance from (px, py) to the nearest edge: points closer than a margin
 * are where float and double rightly disagree, so they are not asked. */
static double edge_distance(const poly *p, double px, double py)
{
    double best = INFINITY;
    int i;
    for (i = 0; i < p->n; i++) {
        int j = (i + 1) % p->n;
        double ex = p->x[j] - p->x[i], ey = p->y[j] - p->y[i];
        double l2 = ex * ex + ey * ey, u = l2 > 0 ? ((px - p->x[i]) * ex + (py - p->y[i]) * ey) / l2 : 0, dx, dy, d;
        if (u < 0) u = 0;
        if (u > 1) u = 1;
        dx = p->x[i] + u * ex - px; dy = p->y[i] + u * ey - py;
        d = sqrt(dx * dx + dy * dy);
        if (d < best) best = d;
    }
    return best;
}

/* Convex iff every turn has one sign (our generators make simple ones). */
static int is_convex(const poly *p)
{
    int i, pos = 0, neg = 0;
    for (i = 0; i < p->n; i++) {
        int j = (i + 1) % p->n, k = (i + 2) % p->n;
        double cr = (p->x[j] - p->x[i]) * (p->y[k] - p->y[j]) - (p->y[j] - p->y[i]) * (p->x[k] - p->x[j]);
        if (cr > 1e-9) pos++;
        else if (cr < -1e-9) neg++;
    }
    return !(pos && neg);
}

static void random_plane(poly *p)
{
    double a[3], len, h[3] = {0, 0, 1}, d;
    int i;
    for (i = 0; i < 3; i++) { a[i] = urange(-1, 1); p->c[i] = urange(-5, 5); }
    len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (len < 0.1) { a[0] = 0; a[1] = 0; a[2] = len = 1; }
    for (i = 0; i < 3; i++) p->nrm[i] = a[i] / len;
    if (fabs(p->nrm[2]) > 0.9) { h[0] = 1; h[2] = 0; }
    d = h[0] * p->nrm[0] + h[1] * p->nrm[1] + h[2] * p->nrm[2];
    for (i = 0; i < 3; i++) p->e0[i] = h[i] - d * p->nrm[i];
    len = sqrt(p->e0[0] * p->e0[0] + p->e0[1] * p->e0[1] + p->e0[2] * p->e0[2]);
    for (i = 0; i < 3; i++) p->e0[i] /= len;
    p->e1[0] = p->nrm[1] * p->e0[2] - p->nrm[2] * p->e0[1];
    p->e1[1] = p->nrm[2] * p->e0[0] - p->nrm[0] * p->e0[2];
    p->e1[2] = p->nrm[0] * p->e0[1] - p->nrm[1] * p->e0[0];
}

/* Star-shaped about the origin: increasing angles, random radii. */
static void random_star(poly *p, int n, double rmin)
{
    int i;
    p->n = n;
    for (i = 0; i < n; i++) {
        double a = 2 * PI * ((double)i + urange(0.1, 0.9)) / n, r = urange(rmin, 1.0);
        p->x[i] = r * cos(a); p->y[i] = r * sin(a);
    }
}

/* A gear face like SPD's gears: teeth of alternating outer/inner radius. */
static void gear(poly *p, int teeth)
{
    int i;
    p->n = 4 * teeth;
    for (i = 0; i < p->n; i++) {
        double a = 2 * PI * (double)i / p->n, r = (i / 2) % 2 ? 0.8 : 1.0;
        p->x[i] = r * cos(a); p->y[i] = r * sin(a);
    }
}

/* A comb: not star-shaped; k teeth rising from a bar. */
static void comb(poly *p, int k)
{
    int i, n = 0;
    double w = 2.0 / (2 * k - 1);
    p->x[n] = -1; p->y[n++] = -1;
    p->x[n] = 1; p->y[n++] = -1;
    for (i = k - 1; i >= 0; i--) {
        double x0 = -1 + 2 * i * w, x1 = x0 + w, top = urange(0.2, 1.0);
        p->x[n] = x1; p->y[n++] = top;
        p->x[n] = x0; p->y[n++] = top;
        if (i > 0) { p->x[n] = x0; p->y[n++] = -0.6; p->x[n] = x0 - w; p->y[n++] = -0.6; }
    }
    /* The last tooth's left edge closes back to (-1, -1). */
    p->n = n;
}

/* Regular-ish convex polygon: increasing angles on an ellipse. */
static void random_convex(poly *p, int n)
{
    int i;
    double ax = urange(0.5, 1.5), ay = urange(0.5, 1.5);
    p->n = n;
    for (i = 0; i < n; i++) {
        double a = 2 * PI * ((double)i + urange(0.2, 0.8)) / n;
        p->x[i] = ax * cos(a); p->y[i] = ay * sin(a);
    }
}

static void reverse(poly *p)
{
    int i;
    for (i = 0; i < p->n / 2; i++) {
        double tx = p->x[i], ty = p->y[i];
        p->x[i] = p->x[p->n - 1 - i]; p->y[i] = p->y[p->n - 1 - i];
        p->x[p->n - 1 - i] = tx; p->y[p->n - 1 - i] = ty;
    }
}

static void world(const poly *p, double x, double y, double out[3])
{
    int i;
    for (i = 0; i < 3; i++) out[i] = p->c[i] + x * p->e0[i] + y * p->e1[i];
}

static rt_scene *poly_scene(const poly *p, int32_t *id)
{
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    rt_material m = test_matte(0.5f);
    rt_vec3 v[MAXV];
    int i;
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.triangles = MAXV; cap.polygons = 1; cap.polygon_vertices = 2 * MAXV + 1;
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    for (i = 0; i < p->n; i++) {
        double w[3];
        world(p, p->x[i], p->y[i], w);
        v[i] = V((float)w[0], (float)w[1], (float)w[2]);
    }
    *id = rt_scene_add_polygon(s, v, p->n, 0);
    ck_assert_msg(*id >= 0, "add_polygon: %s", rt_scene_last_error(s));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

/* Rays through random points of the plane (perpendicular and oblique,
 * from either side) must hit iff the winding number is non-zero. */
static void compare(const poly *p, int rays, int want_kind)
{
    int32_t id;
    rt_scene *s = poly_scene(p, &id);
    int i, ins = 0, outs = 0;
    for (i = 0; i < rays; i++) {
        double qx = urange(-1.6, 1.6), qy = urange(-1.6, 1.6), q[3], d[3], o[3], h = urange(0.5, 3), len;
        int k, w;
        rt_ray r;
        rt_hit hit;
        rt_status st;
        if (edge_distance(p, qx, qy) < 1e-3) continue;
        w = winding(p, qx, qy);
        world(p, qx, qy, q);
        for (k = 0; k < 3; k++) d[k] = -p->nrm[k] + (i % 2 ? urange(-0.7, 0.7) : 0);
        if (i % 4 >= 2) for (k = 0; k < 3; k++) d[k] = -d[k]; /* from the other side */
        len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (k = 0; k < 3; k++) { d[k] /= len; o[k] = q[k] - h * d[k]; }
        r.origin = V((float)o[0], (float)o[1], (float)o[2]);
        r.dir = V((float)d[0], (float)d[1], (float)d[2]);
        st = rt_intersect(s, &r, 0, INFINITY, &hit);
        if (w != 0) {
            ins++;
            ck_assert_msg(st == RT_HIT, "point (%g, %g) inside (winding %d) but missed", qx, qy, w);
            ck_assert_int_eq(hit.object, id);
            if (want_kind >= 0) ck_assert_int_eq(hit.kind, want_kind);
            else ck_assert(hit.kind == RT_KIND_TRIANGLE || hit.kind == RT_KIND_POLYGON);
            ck_assert_msg(fabs(hit.t - h) < 1e-4 * (h + 1), "t %g, expected %g", (double)hit.t, h);
        } else {
            outs++;
            ck_assert_msg(st == RT_MISS, "point (%g, %g) outside but hit at t=%g", qx, qy, (double)hit.t);
        }
    }
    ck_assert_int_gt(ins, 0);
    ck_assert_int_gt(outs, 0);
}

START_TEST(random_star_polygons)
{
    int k, concave = 0;
    for (k = 0; k < 150; k++) {
        poly p;
        random_plane(&p);
        random_star(&p, 5 + (int)(urand() * 60), 0.15);
        if (k % 2) reverse(&p);
        concave += !is_convex(&p);
        compare(&p, 300, -1);
    }
    ck_assert_int_gt(concave, 120);
}
END_TEST

START_TEST(gear_faces)
{
    int teeth;
    for (teeth = 3; teeth <= 24; teeth += 3) {
        poly p;
        random_plane(&p);
        gear(&p, teeth);
        if (teeth % 2) reverse(&p);
        compare(&p, 400, -1);
    }
}
END_TEST

START_TEST(combs_are_not_star_shaped)
{
    int k;
    for (k = 2; k <= 12; k++) {
        poly p;
        random_plane(&p);
        comb(&p, k);
        if (k % 2) reverse(&p);
        compare(&p, 400, -1);
    }
}
END_TEST

/* Convex polygons of fewer than 8 vertices are stored as n - 2 triangles
 * of one object (ear clipping); from 8 on as one star polygon (the centre
 * and n vertices in the pool). */
START_TEST(convex_polygons_storage)
{
    int k;
    for (k = 0; k < 60; k++) {
        poly p;
        int32_t id;
        rt_scene *s;
        rt_capacity used = {0};
        size_t bytes;
        random_plane(&p);
        random_convex(&p, 3 + k % 40);
        if (k % 2) reverse(&p);
        s = poly_scene(&p, &id);
        ck_assert_int_eq(rt_scene_counts(s, &used, &bytes), RT_OK);
        if (p.n < 8) {
            ck_assert_uint_eq(used.triangles, (uint32_t)p.n - 2);
            ck_assert_uint_eq(used.polygons, 0);
            compare(&p, 200, RT_KIND_TRIANGLE);
        } else {
            ck_assert_uint_eq(used.triangles, 0);
            ck_assert_uint_eq(used.polygons, 1);
            ck_assert_uint_eq(used.polygon_vertices, 2 * (uint32_t)p.n + 1);   /* centre, vertices, wedge normals */
            compare(&p, 200, RT_KIND_POLYGON);
        }
    }
}
END_TEST

/* A square with a vertex in the middle of every edge: one star polygon
 * (no wedge is degenerate, the centre is off every edge).  With midpoints
 * on two edges only (6 vertices), ear clipping drops the collinear
 * corners (n - 2 triangles at most) and still covers the whole square. */
START_TEST(collinear_vertices)
{
    poly p;
    int32_t id;
    rt_scene *s;
    rt_capacity used = {0};
    size_t bytes;
    static const double sx[8] = {-1, 0, 1, 1, 1, 0, -1, -1}, sy[8] = {-1, -1, -1, 0, 1, 1, 1, 0};
    static const double tx[6] = {-1, 0, 1, 1, -1, -1}, ty[6] = {-1, -1, -1, 1, 1, 0};
    int i;
    random_plane(&p);
    p.n = 8;
    for (i = 0; i < 8; i++) { p.x[i] = sx[i]; p.y[i] = sy[i]; }
    s = poly_scene(&p, &id);
    ck_assert_int_eq(rt_scene_counts(s, &used, &bytes), RT_OK);
    ck_assert_uint_eq(used.polygons, 1);
    ck_assert_uint_eq(used.triangles, 0);
    compare(&p, 400, RT_KIND_POLYGON);
    random_plane(&p);
    p.n = 6;
    for (i = 0; i < 6; i++) { p.x[i] = tx[i]; p.y[i] = ty[i]; }
    s = poly_scene(&p, &id);
    ck_assert_int_eq(rt_scene_counts(s, &used, &bytes), RT_OK);
    ck_assert_uint_eq(used.polygons, 0);
    ck_assert_uint_le(used.triangles, 4);
    compare(&p, 400, RT_KIND_TRIANGLE);
}
END_TEST

/* Past 1024 vertices a polygon that is not star-shaped keeps the
 * point-in-polygon test (a comb of 275 teeth: 1100 vertices); a star-shaped
 * one (a 1200-vertex gear) is a star. */
START_TEST(large_polygons)
{
    poly p;
    int32_t id;
    rt_scene *s;
    rt_capacity used = {0};
    size_t bytes;
    random_plane(&p);
    comb(&p, 275);
    ck_assert_int_eq(p.n, 1100);
    s = poly_scene(&p, &id);
    ck_assert_int_eq(rt_scene_counts(s, &used, &bytes), RT_OK);
    ck_assert_uint_eq(used.polygons, 1);
    ck_assert_uint_eq(used.polygon_vertices, 1100);
    compare(&p, 3000, RT_KIND_POLYGON);
    random_plane(&p);
    gear(&p, 300);
    s = poly_scene(&p, &id);
    ck_assert_int_eq(rt_scene_counts(s, &used, &bytes), RT_OK);
    ck_assert_uint_eq(used.polygons, 1);
    ck_assert_uint_eq(used.polygon_vertices, 2401);
    compare(&p, 3000, RT_KIND_POLYGON);
}
END_TEST

START_TEST(degenerate_polygons_are_refused)
{
    rt_scene *s = test_scene(8);
    rt_material m = test_matte(0.5f);
    rt_vec3 line[4] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
    rt_vec3 same[3] = {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}};
    rt_vec3 nan[3] = {{0, 0, 0}, {1, 0, 0}, {0, NAN, 0}};
    rt_vec3 ok[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    rt_capacity before, after;
    size_t b0, b1;
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    rt_scene_counts(s, &before, &b0);
    ck_assert_int_eq(rt_scene_add_polygon(s, line, 4, 0), RT_ERR_DEGENERATE);
    ck_assert_int_eq(rt_scene_add_polygon(s, same, 3, 0), RT_ERR_DEGENERATE);
    ck_assert_int_eq(rt_scene_add_polygon(s, nan, 3, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_polygon(s, ok, 2, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_polygon(s, NULL, 3, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_polygon(s, ok, 3, 5), RT_ERR_BAD_ID);
    rt_scene_counts(s, &after, &b1);
    ck_assert_int_eq(memcmp(&before, &after, sizeof before), 0);
    ck_assert_uint_eq(b0, b1);
}
END_TEST

static Suite *polygon_suite(void)
{
    Suite *s = suite_create("polygon");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, random_star_polygons);
    tcase_add_test(tc, gear_faces);
    tcase_add_test(tc, combs_are_not_star_shaped);
    tcase_add_test(tc, convex_polygons_storage);
    tcase_add_test(tc, large_polygons);
    tcase_add_test(tc, collinear_vertices);
    tcase_add_test(tc, degenerate_polygons_are_refused);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(polygon_suite)
