/* check_scene.c -- the scene block: sizing, adds, errors that change
 * nothing, commit rules. */
#include "check_util.h"

START_TEST(bytes_grow_with_capacity)
{
    rt_capacity a, b;
    memset(&a, 0, sizeof a);
    b = a;
    b.spheres = 1000;
    ck_assert_uint_gt(rt_scene_bytes(&b), rt_scene_bytes(&a));
    ck_assert_uint_gt(rt_scene_bytes(&a), 0);
}
END_TEST

START_TEST(small_block_is_no_memory)
{
    rt_capacity c = {0};
    rt_scene *s = (rt_scene *)1;
    memset(&c, 0, sizeof c);
    c.spheres = 10;
    ck_assert_int_eq(rt_scene_init(test_block, rt_scene_bytes(&c) - 1, &c, &s), RT_ERR_NO_MEMORY);
    ck_assert_ptr_null(s);
}
END_TEST

START_TEST(abi_mismatch_is_refused)
{
    rt_capacity c = {0};
    rt_scene *s;
    memset(&c, 0, sizeof c);
    ck_assert_int_eq(rt_scene_init_abi(test_block, sizeof test_block, &c, rt_abi_check() ^ 1u, &s), RT_ERR_ABI);
}
END_TEST

/* A failed add of every kind leaves the block byte-for-byte unchanged. */
START_TEST(failed_add_changes_nothing)
{
    rt_capacity c = {0};
    rt_scene *s;
    size_t bytes;
    unsigned char *snap;
    rt_material m = test_matte(0.5f);
    rt_vec3 tri[3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    rt_vec3 poly[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    memset(&c, 0, sizeof c);
    c.materials = 1; c.spheres = 1; c.triangles = 1; c.lights = 1;
    bytes = rt_scene_bytes(&c);
    ck_assert_int_eq(rt_scene_init(test_block, bytes, &c, &s), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), 0);
    snap = malloc(bytes);
    memcpy(snap, test_block, bytes);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), RT_ERR_NO_MEMORY);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), -1, 0, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(NAN, 0, 0), 1, 0, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 7, 0), RT_ERR_BAD_ID);
    ck_assert_int_eq(rt_scene_add_triangle(s, tri, NULL, 0), RT_ERR_DEGENERATE);
    ck_assert_int_eq(rt_scene_add_polygon(s, poly, 4, 0), RT_ERR_NO_MEMORY);
    ck_assert_int_eq(rt_scene_add_material(s, &m), RT_ERR_NO_MEMORY);
    ck_assert_int_eq(rt_scene_add_point_light(s, V(0, INFINITY, 0), V(1, 1, 1), 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_cone(s, V(0, 0, 0), 1, V(0, 0, 0), 1, 0, 0), RT_ERR_DEGENERATE);
    ck_assert_int_eq(rt_scene_add_cone(s, V(0, 0, 0), 1, V(0, 1, 0), 1, 0, 0), RT_ERR_NO_MEMORY);
    /* Everything but the last-error text is as it was. */
    {
        size_t off = (size_t)((const unsigned char *)rt_scene_last_error(s) - test_block);
        ck_assert_int_eq(memcmp(snap, test_block, off), 0);
        ck_assert_int_eq(memcmp(snap + off + 256, test_block + off + 256, bytes - off - 256), 0);
    }
    free(snap);
}
END_TEST

START_TEST(messages_say_what_was_wrong)
{
    rt_scene *s = test_scene(2);
    rt_material m = test_matte(0.5f);
    rt_scene_add_material(s, &m);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 0, 0, 0), RT_ERR_INVALID_ARG);
    ck_assert_ptr_nonnull(strstr(rt_scene_last_error(s), "radius"));
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 5, 0), RT_ERR_BAD_ID);
    ck_assert_ptr_nonnull(strstr(rt_scene_last_error(s), "material 5"));
}
END_TEST

START_TEST(commit_closes_adds_and_opens_queries)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    rt_ray r;
    rt_hit h;
    r.origin = V(0, 0, -5); r.dir = V(0, 0, 1);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), 0);
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_ERR_NOT_COMMITTED);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(3, 0, 0), 1, 0, 0), RT_ERR_COMMITTED);
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_HIT);
    ck_assert_int_eq(h.object, 0);
}
END_TEST

START_TEST(ids_are_in_order_over_all_kinds)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    rt_vec3 tri[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    rt_scene_add_material(s, &m);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), 0);
    ck_assert_int_eq(rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), 0), 1);
    ck_assert_int_eq(rt_scene_add_triangle(s, tri, NULL, 0), 2);
    ck_assert_int_eq(rt_scene_add_cone(s, V(0, 0, 0), 1, V(0, 1, 0), 0.5f, 0, 0), 3);
}
END_TEST

START_TEST(status_strings_name_every_code)
{
    int c;
    for (c = -10; c <= 1; c++) ck_assert_str_ne(rt_status_string(c), "unknown status");
    ck_assert_str_eq(rt_status_string(-99), "unknown status");
    ck_assert_uint_eq(rt_version(), (WHITTED_VERSION_MAJOR << 16) | (WHITTED_VERSION_MINOR << 8) | WHITTED_VERSION_PATCH);
}
END_TEST

static Suite *scene_suite(void)
{
    Suite *s = suite_create("scene");
    TCase *t = tcase_create("scene");
    tcase_add_test(t, bytes_grow_with_capacity);
    tcase_add_test(t, small_block_is_no_memory);
    tcase_add_test(t, abi_mismatch_is_refused);
    tcase_add_test(t, failed_add_changes_nothing);
    tcase_add_test(t, messages_say_what_was_wrong);
    tcase_add_test(t, commit_closes_adds_and_opens_queries);
    tcase_add_test(t, ids_are_in_order_over_all_kinds);
    tcase_add_test(t, status_strings_name_every_code);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(scene_suite)
