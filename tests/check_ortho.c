/* check_ortho.c -- the orthographic camera kind (RT_CAMERA_ORTHO): eye rays
 * parallel to the view from the image plane.  Against the analytic
 * sphere (which pixels hit, at what distance) and against itself moved
 * back along the view (the image must not change). */
#include "check_util.h"

enum { N = 41 };

static rt_camera ortho(float z)
{
    rt_camera c = {0};
    memset(&c, 0, sizeof c);
    c.from = V(0, 0, z); c.at = V(0, 0, 0); c.up = V(0, 1, 0);
    c.projection = RT_CAMERA_ORTHO;
    c.fov = 40;           /* not read */
    c.ortho_height = 4;   /* 40 pitches of 0.1 between the outer pixel centres */
    return c;
}

static rt_scene *one_sphere(void)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.7f);
    rt_scene_add_material(s, &m);
    rt_scene_add_sphere(s, V(0, 0, 0), 1.05f, 0, 0);
    rt_scene_add_directional_light(s, V(-0.3f, -0.5f, -0.8f), V(1, 1, 1));
    rt_scene_set_background(s, V(0.2f, 0.3f, 0.4f));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

START_TEST(rays_are_parallel_from_the_image_plane)
{
    rt_camera c = ortho(10);
    int i, j;
    for (j = 0; j < N; j += 5)
        for (i = 0; i < N; i += 4) {
            rt_ray r;
            float tmin = -1;
            ck_assert_int_eq(rt_camera_ray(&c, N, N, (float)i + 0.5f, (float)j + 0.5f, &r, &tmin), RT_OK);
            ck_assert_float_eq_tol(r.origin.x, (float)(i - 20) * 0.1f, 1e-5f);
            ck_assert_float_eq_tol(r.origin.y, (float)(20 - j) * 0.1f, 1e-5f);
            ck_assert_float_eq(r.origin.z, 10);
            ck_assert(r.dir.x == 0 && r.dir.y == 0 && r.dir.z == -1);
            ck_assert_float_eq(tmin, 0);
        }
}
END_TEST

START_TEST(sphere_depth_is_analytic)
{
    rt_scene *s = one_sphere();
    rt_camera c = ortho(10);
    rt_settings st;
    static float depth[N * N];
    static int32_t obj[N * N];
    int i, j, hits = 0;
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render_layers(s, &c, &st, N, N, 0, 0, N, N, depth, NULL, obj), RT_OK);
    for (j = 0; j < N; j++)
        for (i = 0; i < N; i++) {
            double x = (i - 20) * 0.1, y = (20 - j) * 0.1, q = 1.05 * 1.05 - x * x - y * y;
            if (fabs(q) < 1e-3) continue;   /* grazing */
            if (q < 0) { ck_assert_int_eq(obj[j * N + i], -1); continue; }
            ck_assert_int_eq(obj[j * N + i], 0);
            ck_assert_msg(fabs(depth[j * N + i] - (10 - sqrt(q))) < 1e-4, "pixel %d %d: %g vs %g", i, j,
                          (double)depth[j * N + i], 10 - sqrt(q));
            hits++;
        }
    /* pi r^2 / pitch^2 = 346 pixel centres inside the disk */
    ck_assert_int_gt(hits, 330);
    ck_assert_int_lt(hits, 350);
}
END_TEST

START_TEST(image_does_not_depend_on_distance)
{
    rt_scene *s = one_sphere();
    rt_camera a = ortho(10), b = ortho(40);
    rt_settings st;
    static float pa[N * N * 3], pb[N * N * 3];
    rt_image ia = {N, N, pa}, ib = {N, N, pb};
    int k, lit = 0;
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render(s, &a, &st, &ia, NULL), RT_OK);
    ck_assert_int_eq(rt_render(s, &b, &st, &ib, NULL), RT_OK);
    for (k = 0; k < N * N * 3; k++) {
        ck_assert_float_eq_tol(pa[k], pb[k], 1e-4f);
        if (pa[k] > 0.45f) lit++;
    }
    ck_assert_int_gt(lit, 100);
    /* SPD's corner grid and the antialiased path take the same camera */
    st.spd = 1;
    ck_assert_int_eq(rt_render(s, &a, &st, &ia, NULL), RT_OK);
    st.spd = 0; st.aa = RT_AA_GRID; st.spp = 2;
    ck_assert_int_eq(rt_render(s, &a, &st, &ia, NULL), RT_OK);
}
END_TEST

/* What the refusal tests render: one sphere, an orthographic camera 10
 * units tall, the default settings, a 4 x 4 image, room for a message. */
typedef struct {
    rt_scene *s;
    rt_camera c;
    rt_settings st;
    rt_image img;
    char msg[200];
} refusal;

static float refusal_px[4 * 4 * 3];
static void refusal_setup(refusal *f)
{
    f->s = one_sphere();
    f->c = ortho(10);
    rt_settings_default(&f->st);
    f->img.width = f->img.height = 4;
    f->img.pixels = refusal_px;
    f->msg[0] = 0;
}

START_TEST(needs_a_height)
{
    refusal f;
    refusal_setup(&f);
    f.c.ortho_height = 0;
    ck_assert_int_eq(rt_render_check(f.s, &f.c, &f.st, &f.img, f.msg, sizeof f.msg), RT_ERR_INVALID_ARG);
    ck_assert_str_eq(f.msg, "camera: an orthographic camera needs ortho_height > 0, got 0");
    f.c.ortho_height = NAN;
    ck_assert_int_eq(rt_render(f.s, &f.c, &f.st, &f.img, NULL), RT_ERR_INVALID_ARG);
    /* a pinhole camera never reads ortho_height */
    f.c.projection = RT_CAMERA_PINHOLE;
    ck_assert_int_eq(rt_render(f.s, &f.c, &f.st, &f.img, NULL), RT_OK);
    /* nor does an orthographic one read fov or the lens */
    f.c.projection = RT_CAMERA_ORTHO;
    f.c.ortho_height = 4;
    f.c.fov = NAN; f.c.aperture = -1; f.c.focal_distance = INFINITY;
    ck_assert_int_eq(rt_render(f.s, &f.c, &f.st, &f.img, NULL), RT_OK);
}
END_TEST

/* fov == 0 chose the orthographic kind before it had a field; a pinhole
 * camera with fov 0 now says how to ask for it.  Other kinds are refused. */
START_TEST(fov_zero_and_unknown_kinds_are_refused)
{
    refusal f;
    rt_ray r;
    refusal_setup(&f);
    f.c.projection = RT_CAMERA_PINHOLE;
    f.c.fov = 0;
    ck_assert_int_eq(rt_render_check(f.s, &f.c, &f.st, &f.img, f.msg, sizeof f.msg), RT_ERR_INVALID_ARG);
    ck_assert_str_eq(f.msg, "camera: fov must be in (0, 180) degrees, got 0 (for an orthographic camera set "
                            "projection = RT_CAMERA_ORTHO and ortho_height)");
    ck_assert_int_eq(rt_camera_ray(&f.c, 4, 4, 1, 1, &r, NULL), RT_ERR_INVALID_ARG);
    f.c.fov = 40;
    f.c.projection = 2;
    ck_assert_int_eq(rt_render_check(f.s, &f.c, &f.st, &f.img, f.msg, sizeof f.msg), RT_ERR_INVALID_ARG);
    ck_assert_str_eq(f.msg, "camera: projection must be RT_CAMERA_PINHOLE (0) or RT_CAMERA_ORTHO (1), got 2");
    f.c.projection = -1;
    ck_assert_int_eq(rt_render(f.s, &f.c, &f.st, &f.img, NULL), RT_ERR_INVALID_ARG);
}
END_TEST

/* Parallel geometry: two equal spheres side by side, one 30 units further
 * away.  Orthographic, both cover the same pixels as the analytic disk of
 * their radius (pixel centres inside r), whatever the depth; the pinhole
 * view of the same scene shrinks the far one, as a check that the test
 * can tell the two apart. */
static int disk_pixels(double cx, double r)
{
    int i, j, n = 0;
    for (j = 0; j < N; j++)
        for (i = 0; i < N; i++) {
            double x = (i - 20) * 0.1 - cx, y = (20 - j) * 0.1;
            if (x * x + y * y < r * r) n++;
        }
    return n;
}

START_TEST(sizes_do_not_depend_on_depth)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.7f);
    rt_camera c = ortho(10);
    rt_settings st;
    static int32_t obj[N * N];
    int i, near_px = 0, far_px = 0, expect = disk_pixels(-1.0, 0.83);
    rt_scene_add_material(s, &m);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(-1.0f, 0, 0), 0.83f, 0, 0), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(1.0f, 0, -30), 0.83f, 0, 0), 1);
    rt_scene_add_directional_light(s, V(0, 0, -1), V(1, 1, 1));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render_layers(s, &c, &st, N, N, 0, 0, N, N, NULL, NULL, obj), RT_OK);
    for (i = 0; i < N * N; i++) {
        near_px += obj[i] == 0;
        far_px += obj[i] == 1;
    }
    ck_assert_int_eq(expect, disk_pixels(1.0, 0.83));
    ck_assert_int_gt(expect, 200);
    ck_assert_int_eq(near_px, expect);
    ck_assert_int_eq(far_px, expect);
    /* the same view as a pinhole (fov chosen so that z = 0 is 4 units
     * tall): the far sphere is about 10/40 of the size across */
    c.projection = RT_CAMERA_PINHOLE;
    c.fov = (float)(2 * atan(0.2) * 180 / 3.14159265358979);
    ck_assert_int_eq(rt_render_layers(s, &c, &st, N, N, 0, 0, N, N, NULL, NULL, obj), RT_OK);
    near_px = far_px = 0;
    for (i = 0; i < N * N; i++) {
        near_px += obj[i] == 0;
        far_px += obj[i] == 1;
    }
    ck_assert_int_gt(near_px, expect * 9 / 10);
    ck_assert_int_lt(far_px, expect / 10);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("ortho");
    TCase *t = tcase_create("ortho");
    tcase_add_test(t, rays_are_parallel_from_the_image_plane);
    tcase_add_test(t, sphere_depth_is_analytic);
    tcase_add_test(t, image_does_not_depend_on_distance);
    tcase_add_test(t, needs_a_height);
    tcase_add_test(t, fov_zero_and_unknown_kinds_are_refused);
    tcase_add_test(t, sizes_do_not_depend_on_depth);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(suite)
