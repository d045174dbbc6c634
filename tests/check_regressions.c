/* check_regressions.c -- inputs the fuzzers (tools/fuzz) found, kept as
 * tests.  Each states what went wrong; the undefined behaviour itself only
 * aborts under `make sanitize` (UBSan), the answers are checked always.
 * Findings without a short public-API repro stay as their fuzz inputs
 * (tools/fuzz/corpus/regress_*), replayed by `make fuzz-replay`. */
#include "check_util.h"

static void assert_hit_at(const rt_scene *s, rt_vec3 o, rt_vec3 d, float t, int32_t object)
{
    rt_ray r;
    rt_hit h;
    r.origin = o; r.dir = d;
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_HIT);
    ck_assert_int_eq(h.object, object);
    ck_assert_float_eq_tol(h.t, t, 1e-4f * t);
}

/* fuzz_api crash-c308bec: a finite sphere whose box reaches +Inf
 * (centre 3e38, radius 3e38) made the BVH centroid extent Inf, the bin
 * scale 16/Inf = 0 and (Inf - lo) * 0 = NaN, cast to int (bvh.c sah_split). */
START_TEST(bvh_build_with_infinite_bounds)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(3e38f, 0, 0), 3e38f, 0, 0), 1);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 10, 0), 1, 0, 0), 2);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    /* The small spheres are still found where the formula puts them. */
    assert_hit_at(s, V(0, 0, 5), V(0, 0, -1), 4.0f, 0);
    assert_hit_at(s, V(0, 10, 5), V(0, 0, -1), 4.0f, 2);
}
END_TEST

/* fuzz_nff crash-d08a368: a quad with one vertex at z = 1e-38 split into
 * two triangles whose centroid extent in z is denormal; 16 / extent
 * overflowed to Inf and 0 * Inf = NaN was cast to int. */
START_TEST(bvh_build_with_denormal_extent)
{
    const char *text = "f 1 1 1 1 0 0 0 0\np 4\n50 52 0\n-50 50 0\n-50 -50 0\n50 -5 1e-38\n";
    rt_capacity cap = {0};
    rt_scene *s;
    ck_assert_int_eq(rt_nff_capacity(text, strlen(text), &cap, NULL, 0), RT_OK);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_load_nff(s, text, strlen(text), "q.nff", 0, NULL, NULL), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    assert_hit_at(s, V(0, 0, 5), V(0, 0, -1), 5.0f, 0);
    assert_hit_at(s, V(-40, -40, 5), V(0, 0, -1), 5.0f, 0);
}
END_TEST

/* fuzz_api crash-c378b6b: a ray through the apex of a cone got a zero
 * shading normal (the side normal vanishes there); whitted.h promises a
 * unit normal facing the ray. */
START_TEST(cone_apex_hit_has_a_unit_normal)
{
    static const float apex_y[] = {0.0f, 1.0f, -3.0f};
    size_t i;
    for (i = 0; i < sizeof apex_y / sizeof apex_y[0]; i++) {
        rt_scene *s = test_scene(2);
        rt_material m = test_matte(0.5f);
        rt_ray r;
        rt_hit h;
        float len;
        ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
        ck_assert_int_eq(rt_scene_add_cone(s, V(0, apex_y[i] - 2, 0), 1, V(0, apex_y[i], 0), 0, 0, 0), 0);
        ck_assert_int_eq(rt_scene_commit(s), RT_OK);
        /* Straight down the axis onto the apex: the first hit is the apex. */
        r.origin = V(0, apex_y[i] + 5, 0); r.dir = V(0, -1, 0);
        if (rt_intersect(s, &r, 0, INFINITY, &h) != RT_HIT) continue; /* a grazing miss is fine */
        len = sqrtf(h.normal.x * h.normal.x + h.normal.y * h.normal.y + h.normal.z * h.normal.z);
        ck_assert_float_eq_tol(len, 1.0f, 1e-5f);
        ck_assert_float_lt(h.normal.x * r.dir.x + h.normal.y * r.dir.y + h.normal.z * r.dir.z, 0.0f);
    }
}
END_TEST

/* fuzz_api crash-0e0bd3f and a later one: the normal vanished in float.
 * A unit sphere seen from 1e30 away: o + t d lands exactly on the centre,
 * and the normal from it was (0, 0, 0).  A sphere of radius 1e-25: |n|^2
 * underflowed and v_norm left n unnormalised. */
static void assert_unit_normal_facing(const rt_scene *s, rt_vec3 o, rt_vec3 d)
{
    rt_ray r;
    rt_hit h;
    float len;
    r.origin = o; r.dir = d;
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_HIT);
    len = sqrtf(h.normal.x * h.normal.x + h.normal.y * h.normal.y + h.normal.z * h.normal.z);
    ck_assert_float_eq_tol(len, 1.0f, 1e-5f);
    len = sqrtf(h.geom_normal.x * h.geom_normal.x + h.geom_normal.y * h.geom_normal.y + h.geom_normal.z * h.geom_normal.z);
    ck_assert_float_eq_tol(len, 1.0f, 1e-5f);
    ck_assert_float_lt(h.normal.x * d.x + h.normal.y * d.y + h.normal.z * d.z, 0.0f);
}

START_TEST(vanishing_normals_face_the_ray)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 5, 0), 1e-25f, 0, 0), 1);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    assert_unit_normal_facing(s, V(0, 0, 1e30f), V(0, 0, -1));
    assert_unit_normal_facing(s, V(0, 5, 1), V(0, 0, -1));
}
END_TEST

/* fuzz_api crash-cb8ed28: ray directions need not be unit, but one of
 * length 1e30 squared to Inf in v_norm, which then returned zeros (and one
 * of 1e-25 squared to 0 and came back unnormalised); the kernels square
 * it too.  v_norm now rescales, queries refuse such directions, and a
 * camera 1e25 from its target (same overflow) works. */
START_TEST(huge_and_tiny_ray_directions)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    rt_ray r;
    float t;
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), 0);
    ck_assert_int_eq(rt_scene_add_cone(s, V(5, -1, 0), 1, V(5, 1, 0), 0.5f, 0, 0), 1);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    /* Long and short directions within float's squares work... */
    assert_unit_normal_facing(s, V(0, 0, 5), V(0, 0, -1e15f));
    assert_unit_normal_facing(s, V(0, 0, 5), V(0, 0, -1e-15f));
    assert_unit_normal_facing(s, V(5, 0, 5), V(0, 0, -3e15f));
    /* ... beyond them the query is refused, not silently missed. */
    r.origin = V(0, 0, 5); r.dir = V(0, 0, -1e30f);
    ck_assert_int_eq(rt_occluded(s, &r, 0, INFINITY), RT_ERR_INVALID_ARG);
    r.dir = V(0, 0, -1e-25f);
    ck_assert_int_eq(rt_occluded(s, &r, 0, INFINITY), RT_ERR_INVALID_ARG);
    /* rt_camera_ray returns unit directions whatever the camera's scale. */
    {
        rt_camera cam = {0};
        memset(&cam, 0, sizeof cam);
        cam.from = V(0, 0, 1e25f); cam.at = V(0, 0, -1e25f); cam.up = V(0, 1, 0); cam.fov = 30;
        ck_assert_int_eq(rt_camera_ray(&cam, 8, 8, 4, 4, &r, &t), RT_OK);
        ck_assert_float_eq_tol(r.dir.x * r.dir.x + r.dir.y * r.dir.y + r.dir.z * r.dir.z, 1.0f, 1e-5f);
    }
}
END_TEST

/* fuzz_api, a camera: from and at at opposite ends of float range;
 * at - from overflowed to Inf and rt_camera_ray returned RT_OK with a NaN
 * direction and tmin.  Now refused like any other bad camera. */
START_TEST(camera_whose_view_overflows_is_refused)
{
    rt_scene *s = test_scene(2);
    rt_material m = test_matte(0.5f);
    rt_camera cam = {0};
    rt_settings st;
    rt_image img;
    rt_ray r;
    float pix[3] = {-1, -1, -1}, t;
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    memset(&cam, 0, sizeof cam);
    cam.from = V(-3.4e38f, 0, 0); cam.at = V(3.4e38f, 0, 0); cam.up = V(0, 1, 0); cam.fov = 40;
    ck_assert_int_eq(rt_camera_ray(&cam, 4, 4, 2, 2, &r, &t), RT_ERR_INVALID_ARG);
    /* The fuzzer's camera, whose tiny up let it through. */
    cam.from = V(-3.4e38f, 3.4e38f, 3.4e38f); cam.at = V(3.4e38f, 1e30f, -4.4375f);
    cam.up = V(1e-30f, 1e-30f, 1e-30f); cam.fov = 1e-30f; cam.hither = 1e-30f;
    ck_assert_int_eq(rt_camera_ray(&cam, 6, 6, 1e-30f, 1e-30f, &r, &t), RT_ERR_INVALID_ARG);
    rt_settings_default(&st);
    img.width = img.height = 1; img.pixels = pix;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_ERR_INVALID_ARG);
    ck_assert_float_eq(pix[0], -1.0f);
    /* Far apart but within range is fine, and the ray is unit. */
    cam.from = V(-1e38f, 0, 0); cam.at = V(1e38f, 0, 0); cam.up = V(0, 1, 0); cam.fov = 40; cam.hither = 0;
    ck_assert_int_eq(rt_camera_ray(&cam, 4, 4, 2, 2, &r, &t), RT_OK);
    ck_assert_float_eq_tol(r.dir.x * r.dir.x + r.dir.y * r.dir.y + r.dir.z * r.dir.z, 1.0f, 1e-5f);
}
END_TEST

static Suite *regressions_suite(void)
{
    Suite *s = suite_create("regressions");
    TCase *t = tcase_create("regressions");
    tcase_add_test(t, bvh_build_with_infinite_bounds);
    tcase_add_test(t, bvh_build_with_denormal_extent);
    tcase_add_test(t, cone_apex_hit_has_a_unit_normal);
    tcase_add_test(t, vanishing_normals_face_the_ray);
    tcase_add_test(t, huge_and_tiny_ray_directions);
    tcase_add_test(t, camera_whose_view_overflows_is_refused);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(regressions_suite)
