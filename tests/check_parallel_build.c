/* check_parallel_build.c -- rt_scene_commit_parallel (src/sah_build.c)
 * builds the same tree whatever the task runner does: the wide nodes, the
 * reference order and the leaf blocks are compared byte for byte between
 * the serial commit and runners that run the tasks in reverse, shuffled,
 * and on 2, 3 and 8 pthreads (tools/parallel.c's wt_task_runner).  The
 * scene mixes every bounded kind, so the kind-priced leaves take the
 * mixed paths as well as the one-kind ones.  And the runner must be
 * handed real parallel work: more than one task per call, and several
 * calls. */
#include "check_util.h"
#include "internal.h"      /* static library only (Makefile: PUBLIC_TESTS) */
#include "whitted_tools.h"

#define BIG (1u << 24)
static unsigned char block_a[BIG], block_b[BIG];

static rt_scene *mixed_scene(unsigned char *mem)
{
    rt_capacity cap = {0};
    rt_scene *s;
    rt_material m, glass;
    int32_t mat, clear, i;
    uint32_t g = 97531u;
    memset(&cap, 0, sizeof cap);
    cap.materials = 2; cap.lights = 1;
    cap.triangles = 30000; cap.spheres = 6000; cap.cones = 400; cap.polygons = 200; cap.polygon_vertices = 200 * 33;   /* a star: 2n + 1 */
    ck_assert_uint_le(rt_scene_bytes(&cap), BIG);
    ck_assert_int_eq(rt_scene_init(mem, BIG, &cap, &s), RT_OK);
    rt_material_default(&m);
    mat = rt_scene_add_material(s, &m);
    rt_material_default(&glass);
    glass.transmissive = V(0.8f, 0.8f, 0.8f);
    glass.ior = 1.5f;
    clear = rt_scene_add_material(s, &glass);
    /* A clustered part (a height field of triangles) and a uniform one. */
    for (i = 0; i < 15000; i++) {
        int x = i % 100, y = i / 100;
        rt_vec3 v[3];
        float h = 0.1f * sinf(0.3f * (float)x) * cosf(0.2f * (float)y);
        v[0] = V((float)x * 0.01f, (float)y * 0.01f, h);
        v[1] = V((float)x * 0.01f + 0.01f, (float)y * 0.01f, h);
        v[2] = V((float)x * 0.01f, (float)y * 0.01f + 0.01f, h + 0.002f);
        ck_assert_int_ge(rt_scene_add_triangle(s, v, NULL, mat), 0);
    }
    for (i = 0; i < 15000; i++) {
        rt_vec3 c = test_rand_point(&g, 4.0f), v[3];
        v[0] = c;
        v[1] = V(c.x + 0.05f * (float)test_urand(&g), c.y + 0.03f, c.z);
        v[2] = V(c.x, c.y + 0.04f * (float)test_urand(&g), c.z + 0.05f);
        ck_assert_int_ge(rt_scene_add_triangle(s, v, NULL, mat), 0);
    }
    for (i = 0; i < 6000; i++)
        ck_assert_int_ge(rt_scene_add_sphere(s, test_rand_point(&g, 3.0f), 0.01f + 0.02f * (float)test_urand(&g),
                                             i % 7 ? mat : clear, 0), 0);
    for (i = 0; i < 400; i++) {
        rt_vec3 a = test_rand_point(&g, 3.0f), b = test_rand_point(&g, 3.0f);
        ck_assert_int_ge(rt_scene_add_cone(s, a, 0.02f, b, 0.01f, mat, 0), 0);
    }
    for (i = 0; i < 200; i++) {
        rt_vec3 c = test_rand_point(&g, 3.0f), v[16];
        int k;
        for (k = 0; k < 16; k++) {
            double a = 2 * PI * k / 16, r = k % 2 ? 0.05 : 0.02;   /* a star: kept whole */
            v[k] = V(c.x + (float)(r * cos(a)), c.y + (float)(r * sin(a)), c.z);
        }
        ck_assert_int_ge(rt_scene_add_polygon(s, v, 16, mat), 0);
    }
    rt_scene_add_point_light(s, V(5, 5, 5), V(1, 1, 1), RT_FALLOFF_NONE);
    return s;
}

static void expect_same_tree(const rt_scene *a, const rt_scene *b)
{
    ck_assert_uint_gt(a->wide_count, 100);
    ck_assert_uint_eq(a->wide_count, b->wide_count);
    ck_assert_uint_eq(a->ref_count, b->ref_count);
    ck_assert_uint_eq(a->pool_used, b->pool_used);
    ck_assert_int_eq(memcmp(a->wide, b->wide, a->wide_count * sizeof(wide_node)), 0);
    ck_assert_int_eq(memcmp(a->refs, b->refs, a->ref_count * sizeof(uint32_t)), 0);
    ck_assert_int_eq(memcmp(a->pool, b->pool, a->pool_used * sizeof(pool_unit)), 0);
}

/* Runners that keep the contract (every index once) in odd orders, and
 * count what they are given. */
static int calls, max_count;
static void count_call(int32_t count)
{
    calls++;
    if (count > max_count) max_count = count;
}

static void reverse_runner(void *ud, rt_task_fn fn, void *ctx, int32_t count)
{
    int32_t i;
    (void)ud;
    count_call(count);
    for (i = count - 1; i >= 0; i--) fn(ctx, i);
}

static void shuffled_runner(void *ud, rt_task_fn fn, void *ctx, int32_t count)
{
    int32_t order[1024], i;
    uint32_t *g = ud;
    count_call(count);
    ck_assert_int_le(count, 1024);
    for (i = 0; i < count; i++) order[i] = i;
    for (i = count - 1; i > 0; i--) {
        int32_t j = (int32_t)(test_urand(g) * (i + 1)), t = order[i];
        order[i] = order[j];
        order[j] = t;
    }
    for (i = 0; i < count; i++) fn(ctx, order[i]);
}

START_TEST(serial_and_runners_build_the_same_tree)
{
    rt_scene *a = mixed_scene(block_a), *b;
    uint32_t g = 4242u;
    int32_t threads[3] = {2, 3, 8};
    int k;
    ck_assert_int_eq(rt_scene_commit(a), RT_OK);
    b = mixed_scene(block_b);
    calls = max_count = 0;
    ck_assert_int_eq(rt_scene_commit_parallel(b, reverse_runner, NULL), RT_OK);
    expect_same_tree(a, b);
    /* The runner got the breadth-first levels and the subtrees. */
    ck_assert_int_ge(calls, 3);
    ck_assert_int_ge(max_count, 32);
    b = mixed_scene(block_b);
    ck_assert_int_eq(rt_scene_commit_parallel(b, shuffled_runner, &g), RT_OK);
    expect_same_tree(a, b);
    for (k = 0; k < 3; k++) {
        b = mixed_scene(block_b);
        ck_assert_int_eq(rt_scene_commit_parallel(b, wt_task_runner, &threads[k]), RT_OK);
        expect_same_tree(a, b);
    }
}
END_TEST

/* Renders from the serial and the threaded build are the same bits. */
START_TEST(renders_match)
{
    rt_scene *a = mixed_scene(block_a), *b = mixed_scene(block_b);
    static float pa[64 * 48 * 3], pb[64 * 48 * 3];
    rt_image ia = {64, 48, pa}, ib = {64, 48, pb};
    rt_camera cam = {{6, 5, 4}, {0, 0, 0}, {0, 0, 1}, 40.0f, 0.0f, 0.0f, 0.0f, 0.0f, RT_CAMERA_PINHOLE};
    rt_settings st;
    rt_stats sa, sb;
    int32_t two = 2;
    rt_settings_default(&st);
    ck_assert_int_eq(rt_scene_commit(a), RT_OK);
    ck_assert_int_eq(rt_scene_commit_parallel(b, wt_task_runner, &two), RT_OK);
    ck_assert_int_eq(rt_render(a, &cam, &st, &ia, &sa), RT_OK);
    ck_assert_int_eq(rt_render(b, &cam, &st, &ib, &sb), RT_OK);
    ck_assert_int_eq(memcmp(pa, pb, sizeof pa), 0);
    ck_assert_int_eq(memcmp(&sa, &sb, sizeof sa), 0);
    ck_assert_uint_gt(sa.eye_hits, 100);
}
END_TEST

/* A commit that cannot start changes nothing, whatever the runner. */
START_TEST(null_runner_is_commit)
{
    rt_scene *a = mixed_scene(block_a), *b = mixed_scene(block_b);
    ck_assert_int_eq(rt_scene_commit(a), RT_OK);
    ck_assert_int_eq(rt_scene_commit_parallel(b, NULL, NULL), RT_OK);
    expect_same_tree(a, b);
    ck_assert_int_eq(rt_scene_commit_parallel(NULL, reverse_runner, NULL), RT_ERR_INVALID_ARG);
}
END_TEST

static Suite *parallel_build_suite(void)
{
    Suite *s = suite_create("parallel_build");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, serial_and_runners_build_the_same_tree);
    tcase_add_test(tc, renders_match);
    tcase_add_test(tc, null_runner_is_commit);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(parallel_build_suite)
