/* check_cone.c -- open cones and cylinders against closed-form roots: the
 * ray is taken into the cone's own frame (axis = z, base at the origin),
 * where x^2 + y^2 = (r0 + (r1 - r0) z / h)^2 is a quadratic in t solved
 * here in double, then the library's first hit must agree.  Rays from
 * outside and inside, general axes, inside-visible culling, and a render
 * that would show shadow acne as dark pixels.  Public API only. */
#include "check_util.h"


static uint32_t rng_state = 12345u;
static double urand(void) { return test_urand(&rng_state); }
static double urange(double lo, double hi) { return lo + (hi - lo) * urand(); }

/* An orthonormal frame (e0, e1, e2 = axis) and an origin: the cone's. */
typedef struct { double o[3], e[3][3]; } frame;

static void frame_make(frame *f, const double o[3], const double axis[3])
{
    double len = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    double a[3], h[3] = {1, 0, 0}, d;
    int i;
    for (i = 0; i < 3; i++) { f->o[i] = o[i]; a[i] = axis[i] / len; f->e[2][i] = a[i]; }
    if (fabs(a[0]) > 0.9) { h[0] = 0; h[1] = 1; }
    d = h[0] * a[0] + h[1] * a[1] + h[2] * a[2];
    for (i = 0; i < 3; i++) f->e[0][i] = h[i] - d * a[i];
    len = sqrt(f->e[0][0] * f->e[0][0] + f->e[0][1] * f->e[0][1] + f->e[0][2] * f->e[0][2]);
    for (i = 0; i < 3; i++) f->e[0][i] /= len;
    f->e[1][0] = a[1] * f->e[0][2] - a[2] * f->e[0][1];
    f->e[1][1] = a[2] * f->e[0][0] - a[0] * f->e[0][2];
    f->e[1][2] = a[0] * f->e[0][1] - a[1] * f->e[0][0];
}

static void to_world(const frame *f, const double l[3], int point, double w[3])
{
    int i;
    for (i = 0; i < 3; i++)
        w[i] = (point ? f->o[i] : 0) + l[0] * f->e[0][i] + l[1] * f->e[1][i] + l[2] * f->e[2][i];
}

/* The cone in its frame: radius r0 at z = 0, r1 at z = h. */
typedef struct { double r0, r1, h; int inside_visible; } cone_def;

/* First root t > tmin of the local-frame ray, or -1.  The outward normal
 * of x^2 + y^2 - rho(z)^2 is (x, y, -rho rho'); *outward_dot gets its dot
 * with d (> 0: the ray hits the inner side). */
static double analytic_first(const cone_def *c, const double o[3], const double d[3], double tmin,
                             double *outward_dot, double n_out[3])
{
    double k = (c->r1 - c->r0) / c->h;
    double rho0 = c->r0 + k * o[2];
    double A = d[0] * d[0] + d[1] * d[1] - k * k * d[2] * d[2];
    double B = 2 * (o[0] * d[0] + o[1] * d[1] - rho0 * k * d[2]);
    double C = o[0] * o[0] + o[1] * o[1] - rho0 * rho0;
    double roots[2], best = -1;
    int n = 0, i;
    if (fabs(A) < 1e-14) {
        if (B != 0) roots[n++] = -C / B;
    } else {
        double disc = B * B - 4 * A * C;
        if (disc >= 0) {
            roots[n++] = (-B - sqrt(disc)) / (2 * A);
            roots[n++] = (-B + sqrt(disc)) / (2 * A);
        }
    }
    for (i = 0; i < n; i++) {
        double t = roots[i], p[3], rho, nn[3], dn;
        int j;
        if (!(t > tmin)) continue;
        for (j = 0; j < 3; j++) p[j] = o[j] + t * d[j];
        rho = c->r0 + k * p[2];
        if (p[2] < 0 || p[2] > c->h || rho < 0) continue;
        nn[0] = p[0]; nn[1] = p[1]; nn[2] = -rho * k;
        dn = nn[0] * d[0] + nn[1] * d[1] + nn[2] * d[2];
        if (c->inside_visible && dn <= 0) continue;
        if (best < 0 || t < best) {
            double len = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
            best = t;
            *outward_dot = dn;
            for (j = 0; j < 3; j++) n_out[j] = nn[j] / len;
        }
    }
    return best;
}

static rt_vec3 vd(const double a[3]) { return V((float)a[0], (float)a[1], (float)a[2]); }

/* A ray whose hit (if any) is not within a hair of a rim or a tangent:
 * those are where float and double may rightly disagree. */
static int well_conditioned(const cone_def *c, const double o[3], const double d[3])
{
    double on, n[3], tt;
    double eps[2] = {-1e-3, 1e-3};
    int i;
    double t = analytic_first(c, o, d, 1e-4, &on, n);
    for (i = 0; i < 2; i++) {
        cone_def g = *c;
        double dn, n2[3];
        g.r0 *= 1 + eps[i];
        g.r1 *= 1 + eps[i];
        tt = analytic_first(&g, o, d, 1e-4, &dn, n2);
        if ((tt < 0) != (t < 0)) return 0;
        if (t >= 0 && fabs(tt - t) > 0.05 * t + 0.05) return 0;
    }
    if (t >= 0) {
        double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        double z = o[2] + t * d[2];
        if (fabs(on) < 0.05 * dl * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])) return 0;
        if (z < 1e-3 * c->h || z > c->h * (1 - 1e-3)) return 0;
    }
    return 1;
}

/* Builds a scene with the one cone of c placed in frame f. */
static rt_scene *cone_scene(const frame *f, const cone_def *c, int32_t *id)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    double b[3] = {0, 0, 0}, a[3] = {0, 0, 0}, bw[3], aw[3];
    a[2] = c->h;
    to_world(f, b, 1, bw);
    to_world(f, a, 1, aw);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    *id = rt_scene_add_cone(s, vd(bw), (float)c->r0, vd(aw), (float)c->r1, 0, c->inside_visible);
    ck_assert_int_ge(*id, 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

/* Shoots n random rays (from outside the bounding cylinder when outside,
 * else from inside the surface) and compares every well-conditioned one. */
static void compare_random(const frame *f, const cone_def *c, int outside, int n)
{
    int32_t id;
    rt_scene *s = cone_scene(f, c, &id);
    double rmax = c->r0 > c->r1 ? c->r0 : c->r1;
    int i, hits = 0, checked = 0;
    for (i = 0; i < n; i++) {
        double o[3], d[3], ow[3], dw[3], on, nl[3], nw[3], t;
        rt_ray ray;
        rt_hit h;
        rt_status st;
        if (outside) {
            /* Start outside the bounding cylinder, aim at a point inside it. */
            double ang = urange(0, 2 * PI), rad = urange(1.5, 4) * rmax, tgt[3];
            o[0] = rad * cos(ang); o[1] = rad * sin(ang); o[2] = urange(-0.5, 1.5) * c->h;
            tgt[0] = urange(-1, 1) * rmax; tgt[1] = urange(-1, 1) * rmax; tgt[2] = urange(0, 1) * c->h;
            d[0] = tgt[0] - o[0]; d[1] = tgt[1] - o[1]; d[2] = tgt[2] - o[2];
        } else {
            /* Inside: a point strictly within the surface, any direction. */
            double z = urange(0.05, 0.95) * c->h, rho = c->r0 + (c->r1 - c->r0) * z / c->h;
            double ang = urange(0, 2 * PI), rad = urange(0, 0.9) * rho;
            o[0] = rad * cos(ang); o[1] = rad * sin(ang); o[2] = z;
            d[0] = urange(-1, 1); d[1] = urange(-1, 1); d[2] = urange(-1, 1);
        }
        if (!well_conditioned(c, o, d)) continue;
        checked++;
        t = analytic_first(c, o, d, 0, &on, nl);
        to_world(f, o, 1, ow);
        to_world(f, d, 0, dw);
        ray.origin = vd(ow);
        ray.dir = vd(dw);
        st = rt_intersect(s, &ray, 0, INFINITY, &h);
        if (t < 0) {
            ck_assert_msg(st == RT_MISS, "ray %d: expected a miss, got t=%g", i, (double)h.t);
            ck_assert_int_eq(h.object, -1);
            continue;
        }
        hits++;
        ck_assert_msg(st == RT_HIT, "ray %d: expected a hit at t=%g, got a miss", i, t);
        ck_assert_msg(fabs(h.t - t) <= 1e-4 * (t + 1), "ray %d: t %g, analytic %g", i, (double)h.t, t);
        ck_assert_int_eq(h.object, id);
        ck_assert_int_eq(h.kind, RT_KIND_CONE);
        ck_assert_int_eq(h.inside, on > 0);
        /* The normal faces the side hit: against the ray. */
        to_world(f, nl, 0, nw);
        if (on > 0) { nw[0] = -nw[0]; nw[1] = -nw[1]; nw[2] = -nw[2]; }
        ck_assert_msg(fabs(h.geom_normal.x - nw[0]) < 1e-3 && fabs(h.geom_normal.y - nw[1]) < 1e-3 &&
                      fabs(h.geom_normal.z - nw[2]) < 1e-3,
                      "ray %d: normal (%g %g %g), analytic (%g %g %g)", i, (double)h.geom_normal.x,
                      (double)h.geom_normal.y, (double)h.geom_normal.z, nw[0], nw[1], nw[2]);
        ck_assert_float_eq_tol(h.point.x, (float)(ow[0] + t * dw[0]), 1e-3f * (float)(t + 1));
        ck_assert_float_eq_tol(h.point.y, (float)(ow[1] + t * dw[1]), 1e-3f * (float)(t + 1));
        ck_assert_float_eq_tol(h.point.z, (float)(ow[2] + t * dw[2]), 1e-3f * (float)(t + 1));
    }
    /* The generators must actually exercise hits and misses. */
    ck_assert_int_gt(checked, n / 2);
    ck_assert_int_gt(hits, checked / 10);
    if (outside) ck_assert_int_lt(hits, checked);
}

static const double origin0[3] = {0, 0, 0}, zaxis[3] = {0, 0, 1};

START_TEST(cylinder_from_outside)
{
    frame f;
    cone_def c = {1.0, 1.0, 3.0, 0};
    frame_make(&f, origin0, zaxis);
    compare_random(&f, &c, 1, 3000);
}
END_TEST

START_TEST(cylinder_from_inside)
{
    frame f;
    cone_def c = {0.5, 0.5, 2.0, 0};
    frame_make(&f, origin0, zaxis);
    compare_random(&f, &c, 0, 3000);
}
END_TEST

START_TEST(cone_from_outside_and_inside)
{
    frame f;
    cone_def c = {1.0, 0.25, 2.0, 0};
    frame_make(&f, origin0, zaxis);
    compare_random(&f, &c, 1, 3000);
    compare_random(&f, &c, 0, 3000);
}
END_TEST

/* Apex radius 0: a true cone; the NFF allows either end to be the wide one. */
START_TEST(pointed_cone_either_way_up)
{
    frame f;
    cone_def up = {1.0, 0.0, 2.0, 0}, down = {0.0, 1.5, 1.0, 0};
    frame_make(&f, origin0, zaxis);
    compare_random(&f, &up, 1, 2000);
    compare_random(&f, &down, 1, 2000);
}
END_TEST

START_TEST(general_axis_and_position)
{
    frame f;
    double o[3] = {3.0, -2.0, 7.5}, ax[3] = {1.0, 2.0, -0.5};
    cone_def cyl = {0.3, 0.3, 4.0, 0}, cone = {0.8, 0.2, 1.5, 0};
    frame_make(&f, o, ax);
    compare_random(&f, &cyl, 1, 2000);
    compare_random(&f, &cyl, 0, 2000);
    compare_random(&f, &cone, 1, 2000);
    compare_random(&f, &cone, 0, 2000);
}
END_TEST

/* Inside visible (NFF negative radii): only hits where the ray moves away
 * from the axis count, so from outside the near wall is invisible. */
START_TEST(inside_visible_culls_the_outer_side)
{
    frame f;
    double o[3] = {-1.0, 0.5, 2.0}, ax[3] = {0.0, 1.0, 1.0};
    cone_def cyl = {1.0, 1.0, 3.0, 1}, cone = {1.0, 0.4, 2.0, 1};
    frame_make(&f, o, ax);
    compare_random(&f, &cyl, 1, 3000);
    compare_random(&f, &cyl, 0, 2000);
    compare_random(&f, &cone, 1, 3000);
    compare_random(&f, &cone, 0, 2000);
}
END_TEST

/* The hand-worked case: a ray along -x through the middle of a unit
 * cylinder of height 2 hits the near wall at t = 4 (outside) and, inside
 * visible, the far wall at t = 6. */
START_TEST(hand_worked_cylinder)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    rt_ray r;
    rt_hit h;
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_cone(s, V(0, 0, 0), 1, V(0, 0, 2), 1, 0, 0), 0);
    ck_assert_int_eq(rt_scene_add_cone(s, V(0, 10, 0), 1, V(0, 10, 2), 1, 0, 1), 1);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    r.origin = V(5, 0, 1); r.dir = V(-1, 0, 0);
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_HIT);
    ck_assert_float_eq_tol(h.t, 4.0f, 1e-5f);
    ck_assert_float_eq_tol(h.normal.x, 1.0f, 1e-5f);
    ck_assert_int_eq(h.inside, 0);
    r.origin = V(5, 10, 1);
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_HIT);
    ck_assert_int_eq(h.object, 1);
    ck_assert_float_eq_tol(h.t, 6.0f, 1e-5f);
    ck_assert_float_eq_tol(h.normal.x, 1.0f, 1e-5f); /* faces the ray: towards +x */
    ck_assert_int_eq(h.inside, 1);
    /* Open ends: straight down the axis there is nothing to hit. */
    r.origin = V(0, 0, 5); r.dir = V(0, 0, -1);
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_MISS);
    /* Above the top rim, past it: nothing. */
    r.origin = V(5, 0, 2.5f); r.dir = V(-1, 0, 0);
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_MISS);
}
END_TEST

START_TEST(bad_cones_are_refused)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    rt_capacity before, after;
    size_t b0, b1;
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    rt_scene_counts(s, &before, &b0);
    ck_assert_int_eq(rt_scene_add_cone(s, V(1, 2, 3), 1, V(1, 2, 3), 0.5f, 0, 0), RT_ERR_DEGENERATE);
    ck_assert_int_eq(rt_scene_add_cone(s, V(0, 0, 0), 0, V(0, 0, 1), 0, 0, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_cone(s, V(0, 0, 0), -1, V(0, 0, 1), 1, 0, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_cone(s, V(0, 0, 0), 1, V(0, 0, NAN), 1, 0, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_cone(s, V(0, 0, 0), 1, V(0, 0, 1), INFINITY, 0, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_cone(s, V(0, 0, 0), 1, V(0, 0, 1), 1, 3, 0), RT_ERR_BAD_ID);
    rt_scene_counts(s, &after, &b1);
    ck_assert_int_eq(memcmp(&before, &after, sizeof before), 0);
    ck_assert_uint_eq(b0, b1);
}
END_TEST

/* Renders one cylinder, lit by one point light, depth 0, and counts the
 * pixels on it that are not ka La + kd (n.l) as the formula says, using
 * the hit rt_pick reports for the pixel.  Self-shadowing (acne) shows as
 * pixels of ka La. */
static int acne_pixels(rt_vec3 base, rt_vec3 apex, float radius, rt_vec3 light, const rt_camera *cam, int *on)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.8f);
    rt_settings st;
    rt_image img;
    static float px[48 * 48 * 3];
    int x, y, bad = 0;
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_cone(s, base, radius, apex, radius, 0, 0), 0);
    ck_assert_int_ge(rt_scene_add_point_light(s, light, V(1, 1, 1), RT_FALLOFF_NONE), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    rt_settings_default(&st);
    st.max_depth = 0;
    img.width = img.height = 48; img.pixels = px;
    ck_assert_int_eq(rt_render(s, cam, &st, &img, NULL), RT_OK);
    *on = 0;
    for (y = 0; y < 48; y++)
        for (x = 0; x < 48; x++) {
            rt_hit h;
            rt_vec3 l;
            float len, ndl, want;
            if (rt_pick(s, cam, 48, 48, x, y, &h) != RT_HIT) continue;
            (*on)++;
            l = V(light.x - h.point.x, light.y - h.point.y, light.z - h.point.z);
            len = sqrtf(l.x * l.x + l.y * l.y + l.z * l.z);
            ndl = (h.normal.x * l.x + h.normal.y * l.y + h.normal.z * l.z) / len;
            want = 0.8f * 0.1f + (ndl > 0 ? 0.8f * ndl : 0);
            if (fabsf(pixel_at(&img, x, y)[0] - want) > 2e-3f) bad++;
        }
    return bad;
}

/* A thin cylinder (radius 0.1) seen from 250 radii away: in float, the eye
 * ray's root is off by about eps |w|^2 / 2r = 2e-4, deeper than the shadow
 * ray's origin offset (82 of 196 pixels were acne with float roots, before
 * hit points were also put back onto the surface). */
START_TEST(far_thin_cylinder_has_no_acne)
{
    rt_camera cam = {0};
    int on, bad;
    cam.from = V(3, 2.25f, 25); cam.at = V(3, 2.25f, 0.5f); cam.up = V(0, 1, 0);
    cam.fov = 5.0f; cam.hither = 0;
    bad = acne_pixels(V(2.0f, 2.5f, 0.5f), V(4.0f, 2.0f, 0.5f), 0.1f, V(3, 10, 40), &cam, &on);
    ck_assert_int_gt(on, 100);
    ck_assert_msg(bad == 0, "%d of %d cylinder pixels differ from ka La + kd n.l", bad, on);
}
END_TEST

/* A long thin cylinder (length 20, radius 0.1) seen near its far end: the
 * shadow ray starts 18 units from the base, and in float the quadric's C
 * = |w|^2 - (w.a)^2 - r^2 cancels to eps |w|^2 = 2e-5, more than the
 * origin offset puts between the surface and the ray (556 of 1614 pixels
 * were acne even with hit points put back onto the surface). */
START_TEST(long_thin_cylinder_has_no_acne)
{
    rt_camera cam = {0};
    int on, bad;
    cam.from = V(8, -0.15f, 2); cam.at = V(8, -0.15f, 0); cam.up = V(0, 1, 0);
    cam.fov = 8.0f; cam.hither = 0;
    bad = acne_pixels(V(-10, 0.3f, 0.1f), V(10, -0.2f, 0), 0.1f, V(8, 5, 10), &cam, &on);
    ck_assert_int_gt(on, 1000);
    ck_assert_msg(bad == 0, "%d of %d cylinder pixels differ from ka La + kd n.l", bad, on);
}
END_TEST

static Suite *cone_suite(void)
{
    Suite *s = suite_create("cone");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, cylinder_from_outside);
    tcase_add_test(tc, cylinder_from_inside);
    tcase_add_test(tc, cone_from_outside_and_inside);
    tcase_add_test(tc, pointed_cone_either_way_up);
    tcase_add_test(tc, general_axis_and_position);
    tcase_add_test(tc, inside_visible_culls_the_outer_side);
    tcase_add_test(tc, hand_worked_cylinder);
    tcase_add_test(tc, bad_cones_are_refused);
    tcase_add_test(tc, far_thin_cylinder_has_no_acne);
    tcase_add_test(tc, long_thin_cylinder_has_no_acne);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(cone_suite)
