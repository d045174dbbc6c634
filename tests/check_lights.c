/* check_lights.c -- each light kind against its analytic value on a
 * plane, and shadow transmittance through glass blockers. */
#include "check_util.h"

/* Radiance at ground point (gx, 0, 0) of a kd = 1 plane seen from the
 * side, lit by light l, with an optional blocker material. */
static float ground(const rt_light *l, float gx, int blockers, rt_vec3 kt)
{
    static float px[3];
    rt_scene *s = test_scene(8);
    rt_material m = test_matte(1.0f), glass = test_matte(0.0f);
    rt_camera cam = {0};
    rt_settings st;
    rt_image img = {1, 1, px};
    int i;
    m.ambient = V(0, 0, 0);
    glass.transmissive = kt; glass.ior = 1.0f;
    rt_scene_add_material(s, &m);
    rt_scene_add_material(s, &glass);
    rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), 0);
    for (i = 0; i < blockers; i++) rt_scene_add_sphere(s, V(gx, 0.6f + 0.5f * i, 0), 0.2f, 1, 0);
    ck_assert_int_ge(rt_scene_add_light(s, l), 0);
    rt_scene_commit(s);
    cam.from = V(gx + 3, 0.5f, 0); cam.at = V(gx, 0, 0); cam.up = V(0, 1, 0); cam.fov = 0.5f; cam.hither = 0;
    rt_settings_default(&st);
    st.light_samples = 32;
    st.light_sampling = RT_SAMPLE_GRID;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    return px[0];
}

static rt_light point(float h, int falloff)
{
    rt_light l;
    memset(&l, 0, sizeof l);
    l.kind = RT_LIGHT_POINT; l.position = V(0, h, 0); l.color = V(2, 2, 2); l.falloff = falloff;
    return l;
}

/* Point light at height h over ground point (x, 0, 0): E = I cos / f(d)
 * with cos = h / d. */
START_TEST(point_light_falloffs)
{
    float h = 2.0f, x = 1.5f, d = sqrtf(h * h + x * x), c = h / d;
    rt_light l = point(h, RT_FALLOFF_NONE);
    ck_assert_float_eq_tol(ground(&l, x, 0, V(0, 0, 0)), 2 * c, 1e-4f);
    l = point(h, RT_FALLOFF_LINEAR);
    ck_assert_float_eq_tol(ground(&l, x, 0, V(0, 0, 0)), 2 * c / d, 1e-4f);
    l = point(h, RT_FALLOFF_QUADRATIC);
    ck_assert_float_eq_tol(ground(&l, x, 0, V(0, 0, 0)), 2 * c / (d * d), 1e-4f);
}
END_TEST

START_TEST(directional_light_has_no_falloff)
{
    rt_light l;
    memset(&l, 0, sizeof l);
    l.kind = RT_LIGHT_DIRECTIONAL; l.direction = V(1, -2, 0); l.color = V(1, 1, 1);
    ck_assert_float_eq_tol(ground(&l, 0, 0, V(0, 0, 0)), 2 / sqrtf(5), 1e-4f);
    ck_assert_float_eq_tol(ground(&l, 500, 0, V(0, 0, 0)), 2 / sqrtf(5), 1e-4f);
}
END_TEST

/* A glass sphere is crossed twice (in and out): visibility kt^2 per
 * blocker, the product over blockers; an opaque blocker gives 0. */
START_TEST(glass_blockers_multiply_transmittance)
{
    rt_light l = point(3, RT_FALLOFF_NONE);
    float free_ = ground(&l, 0, 0, V(0, 0, 0));
    ck_assert_float_eq_tol(free_, 2.0f, 1e-4f);
    ck_assert_float_eq_tol(ground(&l, 0, 1, V(0.8f, 0.5f, 0.2f)), free_ * 0.64f, 1e-4f);
    ck_assert_float_eq_tol(ground(&l, 0, 2, V(0.8f, 0.5f, 0.2f)), free_ * 0.64f * 0.64f, 1e-4f);
    ck_assert_float_eq(ground(&l, 0, 1, V(0, 0, 0)), 0.0f);
}
END_TEST

/* Disk light of radiance L, radius R, facing down at height h directly
 * above the point: E = pi L R^2 / (h^2 + R^2). */
START_TEST(disk_light_irradiance_converges)
{
    rt_light l;
    float L = 1.0f, R = 0.5f, h = 1.0f, exact = 3.14159265f * L * R * R / (h * h + R * R);
    memset(&l, 0, sizeof l);
    l.kind = RT_LIGHT_DISK; l.position = V(0, h, 0); l.u = V(0, -1, 0); l.radius = R; l.color = V(L, L, L);
    ck_assert_float_eq_tol(ground(&l, 0, 0, V(0, 0, 0)), exact, 2e-3f * exact);
}
END_TEST

/* Square light over the point: E from Lambert's polygon formula,
 * E = L/2 sum_i beta_i (n . gamma_i) with the ground normal. */
START_TEST(rect_light_matches_lambert_edge_formula)
{
    rt_light l;
    double p[4][3] = {{-0.5, 1, -0.5}, {0.5, 1, -0.5}, {0.5, 1, 0.5}, {-0.5, 1, 0.5}}, E = 0;
    int i;
    memset(&l, 0, sizeof l);
    l.kind = RT_LIGHT_RECT; l.position = V(-0.5f, 1, -0.5f); l.u = V(1, 0, 0); l.v = V(0, 0, 1);
    l.color = V(1, 1, 1);
    for (i = 0; i < 4; i++) {
        double *a = p[i], *b = p[(i + 1) % 4], la, lb, c[3], lc, beta;
        la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
        beta = acos((a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (la * lb));
        c[0] = a[1] * b[2] - a[2] * b[1]; c[1] = a[2] * b[0] - a[0] * b[2]; c[2] = a[0] * b[1] - a[1] * b[0];
        lc = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        E += beta * c[1] / lc;
    }
    E = fabs(E) / 2;
    ck_assert_float_eq_tol(ground(&l, 0, 0, V(0, 0, 0)), (float)E, 2e-3f * (float)E);
}
END_TEST

/* Two of three coloured lights reach a shadowed point: the mix shows. */
START_TEST(coloured_lights_mix)
{
    static float px[3];
    rt_scene *s = test_scene(8);
    rt_material m = test_matte(1.0f);
    rt_camera cam = {0};
    rt_settings st;
    rt_image img = {1, 1, px};
    m.ambient = V(0, 0, 0);
    rt_scene_add_material(s, &m);
    rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), 0);
    rt_scene_add_sphere(s, V(0, 1, 0), 0.2f, 0, 0);               /* blocks the red light only */
    rt_scene_add_point_light(s, V(0, 2, 0), V(1, 0, 0), 0);
    rt_scene_add_point_light(s, V(2, 2, 0), V(0, 1, 0), 0);
    rt_scene_add_point_light(s, V(0, 2, 2), V(0, 0, 1), 0);
    rt_scene_commit(s);
    cam.from = V(-3, 0.5f, -3); cam.at = V(0, 0, 0); cam.up = V(0, 1, 0); cam.fov = 0.5f; cam.hither = 0;
    rt_settings_default(&st);
    rt_render(s, &cam, &st, &img, NULL);
    ck_assert_float_eq(px[0], 0.0f);
    ck_assert_float_eq_tol(px[1], 1 / sqrtf(2), 1e-4f);
    ck_assert_float_eq_tol(px[2], 1 / sqrtf(2), 1e-4f);
}
END_TEST

/* Beer-Lambert: looking through the centre of a clear (ior 1) sphere of
 * radius R with absorption sigma, the background arrives times
 * exp(-sigma 2R); without absorption, unchanged. */
START_TEST(beer_lambert_through_a_sphere)
{
    static float px[3];
    rt_scene *s = test_scene(4);
    rt_material m;
    rt_camera cam = {0};
    rt_settings st;
    rt_image img = {1, 1, px};
    rt_material_default(&m);
    m.diffuse = m.ambient = V(0, 0, 0);
    m.transmissive = V(1, 1, 1); m.ior = 1.0f;
    m.absorption = V(0.5f, 1.0f, 0.0f);
    rt_scene_add_material(s, &m);
    rt_scene_add_sphere(s, V(0, 0, 0), 0.75f, 0, 0);
    rt_scene_set_background(s, V(1, 1, 1));
    rt_scene_commit(s);
    cam.from = V(0, 0, 5); cam.at = V(0, 0, 0); cam.up = V(0, 1, 0); cam.fov = 0.5f; cam.hither = 0;
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    ck_assert_float_eq_tol(px[0], expf(-0.5f * 1.5f), 1e-4f);
    ck_assert_float_eq_tol(px[1], expf(-1.0f * 1.5f), 1e-4f);
    ck_assert_float_eq_tol(px[2], 1.0f, 1e-5f);
}
END_TEST

static Suite *lights_suite(void)
{
    Suite *s = suite_create("lights");
    TCase *t = tcase_create("lights");
    tcase_add_test(t, point_light_falloffs);
    tcase_add_test(t, directional_light_has_no_falloff);
    tcase_add_test(t, glass_blockers_multiply_transmittance);
    tcase_add_test(t, disk_light_irradiance_converges);
    tcase_add_test(t, rect_light_matches_lambert_edge_formula);
    tcase_add_test(t, coloured_lights_mix);
    tcase_add_test(t, beer_lambert_through_a_sphere);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(lights_suite)
