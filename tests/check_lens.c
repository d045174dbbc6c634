/* check_lens.c -- the thin-lens camera against the thin-lens formula: a
 * point on the focal plane stays sharp, a point at depth z is spread over
 * a disk of radius A |1/f - 1/z| (image plane at distance 1), and a zero
 * aperture is the pinhole to the bit. */
#include "check_util.h"

static rt_camera lens_camera(float aperture, float focal, float fov)
{
    rt_camera c = {0};
    c.from = V(0, 0, 0); c.at = V(0, 0, -1); c.up = V(0, 1, 0); c.fov = fov;
    c.aperture = aperture; c.focal_distance = focal;
    return c;
}

/* A glowing ball of radius rho at depth z on the view axis, black around. */
static rt_scene *ball_scene(float z, float rho)
{
    rt_scene *s = test_scene(2);
    rt_material m;
    rt_material_default(&m);
    m.diffuse = V(0, 0, 0); m.ambient = V(1, 1, 1);
    rt_scene_add_material(s, &m);
    rt_scene_add_sphere(s, V(0, 0, -z), rho, 0, 0);
    rt_scene_set_ambient(s, V(1, 1, 1));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

enum { W = 64, H = 64 };
static float px[W * H * 3];

/* Intensity-weighted mean squared distance (pixels^2) of the image from
 * its centre, and the largest distance of a lit pixel centre. */
static double second_moment(double *rmax)
{
    double sum = 0, m2 = 0;
    int x, y;
    *rmax = 0;
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            double v = px[3 * (y * W + x)], dx = x + 0.5 - W / 2.0, dy = y + 0.5 - H / 2.0;
            sum += v;
            m2 += v * (dx * dx + dy * dy);
            if (v > 0 && sqrt(dx * dx + dy * dy) > *rmax) *rmax = sqrt(dx * dx + dy * dy);
        }
    ck_assert(sum > 0);
    return m2 / sum;
}

static double render_moment(float z, float rho, float aperture, float focal, float fov, int n, double *rmax)
{
    rt_scene *s = ball_scene(z, rho);
    rt_camera cam = lens_camera(aperture, focal, fov);
    rt_settings st;
    rt_image img = {W, H, px};
    rt_settings_default(&st);
    st.lens_samples = n;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    return second_moment(rmax);
}

/* Blur disk of a point at depth z (its image-plane radius A |1/f - 1/z|)
 * convolved with the ball's own disk (radius rho / z): uniform disks of
 * radii a and b have second moments a^2/2 and b^2/2, which add. */
START_TEST(blur_circle_has_the_thin_lens_diameter)
{
    const float fov = 20, rho = 0.05f, A = 2.0f, f = 10;
    const float zs[3] = {6, 8, 16};
    double pitch = 2 * tan(fov * PI / 360) / (H - 1);
    int i;
    for (i = 0; i < 3; i++) {
        float z = zs[i];
        double rb = A * fabs(1.0 / f - 1.0 / z) / pitch, rs = rho / z / pitch, rmax;
        double want = 0.5 * (rb * rb + rs * rs);
        double got = render_moment(z, rho, A, f, fov, 16, &rmax);
        ck_assert_msg(fabs(got - want) < 0.04 * want, "z %g: second moment %g px^2, thin lens says %g (blur radius %g px)",
                      (double)z, got, want, rb);
        /* The lit disk reaches the blur radius plus the ball's own. */
        ck_assert_msg(rmax < rb + rs + 1.0 && rmax > rb + rs - 1.5, "z %g: lit out to %g px, formula %g", (double)z,
                      rmax, rb + rs);
    }
}
END_TEST

/* On the focal plane the lens changes nothing but noise: the ball images
 * as through the pinhole (its own disk of radius rho / z). */
START_TEST(focal_plane_point_stays_sharp)
{
    const float fov = 20, rho = 0.3f, f = 10;
    double pitch = 2 * tan(fov * PI / 360) / (H - 1), rs = rho / f / pitch, rmax, rmax_pin;
    double lens = render_moment(f, rho, 0.5f, f, fov, 8, &rmax);
    double pin = render_moment(f, rho, 0, 0, fov, 1, &rmax_pin);
    ck_assert_msg(fabs(lens - pin) < 0.02 * pin && fabs(pin - 0.5 * rs * rs) < 0.05 * 0.5 * rs * rs,
                  "focal plane: lens %g px^2, pinhole %g, formula %g", lens, pin, 0.5 * rs * rs);
    ck_assert(fabs(rmax - rmax_pin) <= 1.0);
}
END_TEST

/* Every lens ray of an image point passes the pinhole ray's point on the
 * focal plane; the lens centre is the pinhole ray; aperture 0 gives the
 * pinhole ray for any lens point. */
START_TEST(lens_rays_meet_on_the_focal_plane)
{
    rt_camera cam = lens_camera(0.7f, 5, 40), pin = lens_camera(0, 0, 40);
    uint32_t g = 7;
    int k;
    for (k = 0; k < 200; k++) {
        float x = (float)(test_urand(&g) * 100), y = (float)(test_urand(&g) * 80);
        float lu = (float)test_urand(&g), lv = (float)test_urand(&g), tl, tp;
        rt_ray r, p;
        double t, q[3], want[3], pl;
        ck_assert_int_eq(rt_camera_ray(&cam, 100, 80, x, y, &p, &tp), RT_OK);
        ck_assert_int_eq(rt_camera_ray_lens(&cam, 100, 80, x, y, lu, lv, &r, &tl), RT_OK);
        /* lens origin on the disk of radius 0.7 in the z = 0 plane */
        ck_assert(fabs(r.origin.z) < 1e-6 && hypot(r.origin.x, r.origin.y) <= 0.7 + 1e-5);
        t = -5.0 / r.dir.z;
        q[0] = r.origin.x + t * r.dir.x; q[1] = r.origin.y + t * r.dir.y; q[2] = -5;
        pl = -5.0 / p.dir.z;
        want[0] = pl * p.dir.x; want[1] = pl * p.dir.y; want[2] = -5;
        ck_assert_msg(fabs(q[0] - want[0]) < 2e-5 && fabs(q[1] - want[1]) < 2e-5, "focal point (%g %g) vs (%g %g)",
                      q[0], q[1], want[0], want[1]);
        ck_assert_int_eq(rt_camera_ray_lens(&pin, 100, 80, x, y, lu, lv, &r, &tl), RT_OK);
        ck_assert(r.origin.x == p.origin.x && r.dir.x == p.dir.x && r.dir.y == p.dir.y && r.dir.z == p.dir.z);
    }
    ck_assert_int_eq(rt_camera_ray_lens(&cam, 100, 80, 50, 40, 0.5f, 0.5f, &(rt_ray){{0, 0, 0}, {0, 0, 0}}, NULL), RT_OK);
}
END_TEST

/* Aperture 0 ignores lens_samples: the image is the pinhole's to the bit. */
START_TEST(zero_aperture_is_the_pinhole)
{
    static float a[W * H * 3], b[W * H * 3];
    rt_scene *s = ball_scene(7, 0.8f);
    rt_camera cam = lens_camera(0, 3, 30);
    rt_settings st;
    rt_image ia = {W, H, a}, ib = {W, H, b};
    rt_stats sa, sb;
    rt_settings_default(&st);
    st.lens_samples = 1;
    ck_assert_int_eq(rt_render(s, &cam, &st, &ia, &sa), RT_OK);
    st.lens_samples = 9;
    ck_assert_int_eq(rt_render(s, &cam, &st, &ib, &sb), RT_OK);
    ck_assert(memcmp(a, b, sizeof a) == 0);
    ck_assert_uint_eq(sa.eye_rays, (uint64_t)W * H);
    ck_assert_uint_eq(sb.eye_rays, (uint64_t)W * H);
}
END_TEST

/* Bad lens parameters are refused and change nothing. */
START_TEST(bad_lens_parameters_rejected)
{
    rt_scene *s = ball_scene(7, 0.8f);
    rt_camera cam = lens_camera(-1, 0, 30);
    rt_settings st;
    rt_image img = {W, H, px};
    char msg[200];
    rt_ray r;
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render_check(s, &cam, &st, &img, msg, sizeof msg), RT_ERR_INVALID_ARG);
    ck_assert(strstr(msg, "aperture") != NULL);
    cam.aperture = NAN;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_ERR_INVALID_ARG);
    cam.aperture = 0.1f; cam.focal_distance = INFINITY;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_ERR_INVALID_ARG);
    cam.focal_distance = 4;
    st.lens_samples = 0;
    ck_assert_int_eq(rt_render_check(s, &cam, &st, &img, msg, sizeof msg), RT_ERR_RANGE);
    ck_assert(strstr(msg, "lens_samples") != NULL);
    st.lens_samples = RT_MAX_SPP + 1;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_ERR_RANGE);
    ck_assert_int_eq(rt_camera_ray_lens(&cam, 10, 10, 5, 5, 1.5f, 0.5f, &r, NULL), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_camera_ray_lens(&cam, 10, 10, 5, 5, 0.5f, NAN, &r, NULL), RT_ERR_INVALID_ARG);
}
END_TEST

static Suite *lens_suite(void)
{
    Suite *s = suite_create("lens");
    TCase *t = tcase_create("lens");
    tcase_set_timeout(t, 120);
    tcase_add_test(t, blur_circle_has_the_thin_lens_diameter);
    tcase_add_test(t, focal_plane_point_stays_sharp);
    tcase_add_test(t, lens_rays_meet_on_the_focal_plane);
    tcase_add_test(t, zero_aperture_is_the_pinhole);
    tcase_add_test(t, bad_lens_parameters_rejected);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(lens_suite)
