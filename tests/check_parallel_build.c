/* check_parallel_build.c -- rt_scene_commit_parallel (src/sah_build.c)
 * builds the same tree whatever the task runner does: the wide nodes, the
 * reference order and the leaf blocks are compared byte for byte between
 * the serial commit and runners that run the tasks in reverse, shuffled,
 * and on 2, 3 and 8 pthreads (tools/parallel.c's wt_task_runner).  The
 * scene mixes every bounded kind, so the kind-priced leaves take the
 * mixed paths as well as the one-kind ones.  And the runner must be
 * handed real parallel work: more than one task per call, and several
 * calls.  A big mesh builds in parallel too (the top wide levels, the
 * chunked binning and partition of big ranges, the boxes pass and the
 * block fill as tasks): its heap (nodes and blocks) must be the same
 * bytes, with a degenerate triangle in a second mesh for the serial
 * boxes path, and hits must agree with brute force over the triangles. */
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

/* The scene's own tree (one reference per mesh here). */
static void expect_same_tree_small(const rt_scene *a, const rt_scene *b)
{
    ck_assert_uint_eq(a->wide_count, b->wide_count);
    ck_assert_uint_eq(a->ref_count, b->ref_count);
    ck_assert_int_eq(memcmp(a->wide, b->wide, a->wide_count * sizeof(wide_node)), 0);
    ck_assert_int_eq(memcmp(a->refs, b->refs, a->ref_count * sizeof(uint32_t)), 0);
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

/* make()'s scene committed serially into block_a, then into block_b by
 * the reverse runner (which must get at least min_calls calls, one of
 * them at least min_count tasks: real parallel work), the shuffled one and
 * wt_task_runner on 2, 3 and 8 threads, each build held to expect(). */
static void build_with_every_runner(rt_scene *(*make)(unsigned char *),
                                    void (*expect)(const rt_scene *, const rt_scene *), uint32_t seed,
                                    int min_calls, int min_count)
{
    rt_scene *a = make(block_a), *b;
    uint32_t g = seed;
    int32_t threads[3] = {2, 3, 8};
    int k;
    ck_assert_int_eq(rt_scene_commit(a), RT_OK);
    b = make(block_b);
    calls = max_count = 0;
    ck_assert_int_eq(rt_scene_commit_parallel(b, reverse_runner, NULL), RT_OK);
    expect(a, b);
    ck_assert_int_ge(calls, min_calls);
    ck_assert_int_ge(max_count, min_count);
    b = make(block_b);
    ck_assert_int_eq(rt_scene_commit_parallel(b, shuffled_runner, &g), RT_OK);
    expect(a, b);
    for (k = 0; k < 3; k++) {
        b = make(block_b);
        ck_assert_int_eq(rt_scene_commit_parallel(b, wt_task_runner, &threads[k]), RT_OK);
        expect(a, b);
    }
}

/* The runner gets the breadth-first levels and the subtrees. */
START_TEST(serial_and_runners_build_the_same_tree)
{
    build_with_every_runner(mixed_scene, expect_same_tree, 4242u, 3, 32);
}
END_TEST

/* A rolling height field of 2 K^2 triangles as one mesh (big enough that
 * its top ranges are chunked: sah_build.c's PAR_MIN is 32768), rotated a
 * little so no axis is special, and a small mesh with one degenerate
 * triangle. */
#define K 200
static float mesh_v[(K + 1) * (K + 1) * 3];
static uint32_t mesh_ix[2 * K * K * 3];
static rt_scene *mesh_scene(unsigned char *mem)
{
    rt_capacity cap = {0};
    rt_scene *s;
    rt_material m;
    int32_t mat;
    uint32_t i, j, degenerate = 0;
    static const float small_v[12] = {0, 0, 2, 1, 0, 2, 0, 1, 2, 2, 0, 2};
    static const uint32_t small_ix[6] = {0, 1, 2, 0, 1, 3};   /* the second is degenerate (collinear) */
    for (i = 0; i <= K; i++)
        for (j = 0; j <= K; j++) {
            float x = (float)i / K, y = (float)j / K, *p = mesh_v + 3 * (i * (K + 1) + j);
            float z = 0.08f * sinf(9 * x) * cosf(7 * y) + 0.03f * sinf(31 * x + 17 * y);
            p[0] = 0.96f * x - 0.28f * y;
            p[1] = 0.28f * x + 0.96f * y;
            p[2] = z;
        }
    for (i = 0; i < K; i++)
        for (j = 0; j < K; j++) {
            uint32_t a = i * (K + 1) + j, b = a + K + 1, c = b + 1, d = a + 1, *t = mesh_ix + 6 * (i * K + j);
            t[0] = a; t[1] = b; t[2] = c;
            t[3] = a; t[4] = c; t[5] = d;
        }
    cap.materials = 1; cap.lights = 1; cap.meshes = 2;
    cap.mesh_vertices = (K + 1) * (K + 1) + 4;
    cap.mesh_triangles = 2 * K * K + 2;
    ck_assert_uint_le(rt_scene_bytes(&cap), BIG);
    ck_assert_int_eq(rt_scene_init(mem, BIG, &cap, &s), RT_OK);
    rt_material_default(&m);
    mat = rt_scene_add_material(s, &m);
    ck_assert_int_ge(rt_scene_add_mesh(s, mesh_v, (K + 1) * (K + 1), NULL, NULL, mesh_ix, 2 * K * K, mat, NULL, NULL), 0);
    ck_assert_int_ge(rt_scene_add_mesh(s, small_v, 4, NULL, NULL, small_ix, 2, mat, NULL, &degenerate), 0);
    ck_assert_uint_eq(degenerate, 1);
    rt_scene_add_point_light(s, V(5, 5, 5), V(1, 1, 1), RT_FALLOFF_NONE);
    return s;
}

static void expect_same_meshes(const rt_scene *a, const rt_scene *b)
{
    uint32_t i;
    ck_assert_uint_eq(a->used.meshes, b->used.meshes);
    ck_assert_uint_gt(a->mesh_heap_used, 1000000);
    ck_assert_uint_eq(a->mesh_heap_used, b->mesh_heap_used);
    ck_assert_int_eq(memcmp(a->mesh_heap, b->mesh_heap, a->mesh_heap_used), 0);
    for (i = 0; i < a->used.meshes; i++)
        ck_assert_int_eq(memcmp(&a->meshes[i], &b->meshes[i], sizeof(prim_mesh)), 0);
    expect_same_tree_small(a, b);
}

/* The one big mesh is handed out: chunks, nodes and subtrees. */
#define MIN_MESH_TASKS 16
START_TEST(mesh_builds_the_same_tree)
{
    build_with_every_runner(mesh_scene, expect_same_meshes, 777u, 5, MIN_MESH_TASKS);
}
END_TEST

/* The parallel-built mesh's hits against every triangle tested in double. */
START_TEST(mesh_hits_match_brute_force)
{
    rt_scene *s = mesh_scene(block_a);
    int32_t two = 2;
    uint32_t g = 31337u;
    int r, hits = 0;
    ck_assert_int_eq(rt_scene_commit_parallel(s, wt_task_runner, &two), RT_OK);
    for (r = 0; r < 300; r++) {
        rt_ray ray;
        rt_hit h;
        double best = INFINITY;
        uint32_t t;
        ray.origin = V((float)test_urand(&g) * 1.2f - 0.3f, (float)test_urand(&g) * 1.2f, 1.0f);
        ray.dir = V((float)test_urand(&g) * 0.4f - 0.2f, (float)test_urand(&g) * 0.4f - 0.2f, -1.0f);
        for (t = 0; t < 2 * K * K; t++) {
            const float *p0 = mesh_v + 3 * mesh_ix[3 * t], *p1 = mesh_v + 3 * mesh_ix[3 * t + 1],
                        *p2 = mesh_v + 3 * mesh_ix[3 * t + 2];
            double e1[3], e2[3], pv[3], tv[3], qv[3], det, u, v, tt;
            int c;
            double o[3] = {ray.origin.x, ray.origin.y, ray.origin.z}, d[3] = {ray.dir.x, ray.dir.y, ray.dir.z};
            for (c = 0; c < 3; c++) { e1[c] = p1[c] - p0[c]; e2[c] = p2[c] - p0[c]; tv[c] = o[c] - p0[c]; }
            pv[0] = d[1] * e2[2] - d[2] * e2[1]; pv[1] = d[2] * e2[0] - d[0] * e2[2]; pv[2] = d[0] * e2[1] - d[1] * e2[0];
            det = e1[0] * pv[0] + e1[1] * pv[1] + e1[2] * pv[2];
            if (fabs(det) < 1e-18) continue;
            u = (tv[0] * pv[0] + tv[1] * pv[1] + tv[2] * pv[2]) / det;
            if (u < 0 || u > 1) continue;
            qv[0] = tv[1] * e1[2] - tv[2] * e1[1]; qv[1] = tv[2] * e1[0] - tv[0] * e1[2]; qv[2] = tv[0] * e1[1] - tv[1] * e1[0];
            v = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) / det;
            if (v < 0 || u + v > 1) continue;
            tt = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) / det;
            if (tt > 1e-6 && tt < best) best = tt;
        }
        if (rt_intersect(s, &ray, 1e-6f, INFINITY, &h) == RT_HIT) {
            hits++;
            ck_assert(isfinite(best));
            ck_assert_double_eq_tol(h.t, best, 1e-4 * (1 + best));
        } else
            ck_assert(!isfinite(best));
    }
    ck_assert_int_gt(hits, 150);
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
    tcase_add_test(tc, mesh_builds_the_same_tree);
    tcase_add_test(tc, mesh_hits_match_brute_force);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(parallel_build_suite)
