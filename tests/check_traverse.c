/* check_traverse.c -- the two builds of the BVH traversal (baseline
 * SSE2/scalar and AVX2, src/bvh_dispatch.c) must return the same hits to
 * the bit and count the same work, on SPD scenes of every primitive kind;
 * and either must agree with a brute-force loop over every primitive.
 * Uses src/internal.h (static library only). */
#include "check_util.h"
#include "internal.h"      /* static library only (Makefile: PUBLIC_TESTS) */
#include "check_brute.h"

static unsigned char big_block[64u << 20];

#if !CONFIG_AVX2_TU
/* Without the AVX2 build (not x86, or no -mavx2) the library has no
 * _avx2 traversal; rti_bvh_uses_avx2() is 0, these are never called, and the
 * names exist only so this test links everywhere. */
int rti_bvh_closest_avx2(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h, rt_stats *st)
{
    return rti_bvh_closest_base(s, r, tmin, tmax, h, st);
}
int rti_bvh_any_avx2(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *st)
{
    return rti_bvh_any_base(s, r, tmin, tmax, st);
}
rt_vec3 rti_bvh_shadow_avx2(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, int opaque_only, rt_stats *st,
                        leaf_ref *cache)
{
    return rti_bvh_shadow_base(s, r, tmin, tmax, opaque_only, st, cache);
}
#endif

/* z drawn first, y, x: sequenced in the order GCC took (check_util.h). */
static rt_vec3 rand_dir(uint32_t *g)
{
    double z = test_urand(g);
    double y = test_urand(g);
    double x = test_urand(g);
    return V((float)(x * 2 - 1), (float)(y * 2 - 1), (float)(z * 2 - 1));
}

/* Both builds on one scene, rays from cam.from towards cam.at and random
 * ones: closest, any and transmittance shadow hits to the bit, and the
 * same counts of work. */
static void compare_scene(const rt_scene *s, const rt_camera *cam_in)
{
    rt_camera cam = *cam_in;
    uint32_t g = 2024u;
    int i, hits = 0, blocked = 0;
    rt_stats sa, sb;
    memset(&sa, 0, sizeof sa);
    memset(&sb, 0, sizeof sb);
    for (i = 0; i < 20000; i++) {
        ray_ctx r;
        hit_rec ha, hb;
        int fa, fb;
        float tmax = i % 2 ? INFINITY : (float)(test_urand(&g) * 3.0);
        rt_vec3 o = i % 3 ? cam.from : v_scale(rand_dir(&g), 2.0f), d = rand_dir(&g);
        if (i % 3) d = v_add(v_norm(v_sub(cam.at, cam.from)), v_scale(d, 0.5f));
        ray_ctx_init(&r, o, d);
        memset(&ha, 0, sizeof ha);
        memset(&hb, 0, sizeof hb);
        fa = rti_bvh_closest_base(s, &r, 0.0f, INFINITY, &ha, &sa);
        fb = rti_bvh_closest_avx2(s, &r, 0.0f, INFINITY, &hb, &sb);
        ck_assert_int_eq(fa, fb);
        if (fa) {
            hits++;
            /* u, v mean something only for triangles */
            ck_assert_uint_eq(ha.ref, hb.ref);
            ck_assert(memcmp(&ha.t, &hb.t, sizeof ha.t) == 0);
            if (REF_KIND(ha.ref) == RT_KIND_TRIANGLE)
                ck_assert(memcmp(&ha.u, &hb.u, sizeof ha.u) == 0 && memcmp(&ha.v, &hb.v, sizeof ha.v) == 0);
        }
        fa = rti_bvh_any_base(s, &r, 1e-3f, tmax, &sa);
        fb = rti_bvh_any_avx2(s, &r, 1e-3f, tmax, &sb);
        ck_assert_int_eq(fa, fb);
        blocked += fa;
        {
            rt_vec3 ta = rti_bvh_shadow_base(s, &r, 1e-3f, tmax, 0, &sa, NULL);
            rt_vec3 tb = rti_bvh_shadow_avx2(s, &r, 1e-3f, tmax, 0, &sb, NULL);
            ck_assert(memcmp(&ta, &tb, sizeof ta) == 0);
        }
    }
    ck_assert_int_gt(hits, 1000);
    ck_assert_int_gt(blocked, 500);
    ck_assert(memcmp(sa.tests, sb.tests, sizeof sa.tests) == 0);
    ck_assert_uint_eq(sa.node_visits, sb.node_visits);
    if (!rti_bvh_uses_avx2())
        fprintf(stderr, "check_traverse: no AVX2 build or CPU here; both names ran the baseline\n");
}

static void compare_builds(const char *name)
{
    rt_camera cam = {0};
    rt_scene *s = load_spd(name, &cam, big_block, sizeof big_block);
    compare_scene(s, &cam);
}

/* A bumpy grid as one indexed mesh, shown itself and by two instances
 * (rotated and scaled; mirrored, in glass so shadow rays multiply
 * through its triangles): the meshes' walks (mesh_traverse.c) of both
 * builds. */
#define MGRID 48
static float mpos[3 * (MGRID + 1) * (MGRID + 1)];
static uint32_t mix[6 * MGRID * MGRID];

START_TEST(avx2_and_baseline_agree_on_meshes)
{
    static const float xf_a[12] = {0.8f, 0, 0.6f, 1.5f, 0, 1.2f, 0, 0.2f, -0.6f, 0, 0.8f, -0.5f};
    static const float xf_b[12] = {-1, 0, 0, -1.4f, 0, 0.7f, 0.1f, 0.3f, 0, 0, 1, 0.6f};
    rt_capacity c = {0};
    rt_camera cam = {0};
    rt_scene *s;
    uint32_t g = 99u, nv = (MGRID + 1) * (MGRID + 1), nt = 2 * MGRID * MGRID, i, j, k = 0;
    for (j = 0; j <= MGRID; j++)
        for (i = 0; i <= MGRID; i++) {
            float x = (float)i / MGRID * 2 - 1, z = (float)j / MGRID * 2 - 1;
            float *p = &mpos[3 * (j * (MGRID + 1) + i)];
            p[0] = x + (float)(test_urand(&g) - 0.5) * 0.02f;
            p[1] = 0.3f * sinf(3 * x) * cosf(2 * z) + (float)test_urand(&g) * 0.05f;
            p[2] = z;
        }
    for (j = 0; j < MGRID; j++)
        for (i = 0; i < MGRID; i++) {
            uint32_t a = j * (MGRID + 1) + i, b = a + 1, d = a + MGRID + 1, e = d + 1;
            mix[k++] = a; mix[k++] = b; mix[k++] = e;
            mix[k++] = a; mix[k++] = e; mix[k++] = d;
        }
    c.materials = 3; c.lights = 2; c.planes = 1; c.meshes = 1; c.mesh_vertices = nv; c.mesh_triangles = nt;
    c.instances = 2;
    ck_assert_uint_le(rt_scene_bytes(&c), sizeof big_block);
    ck_assert_int_eq(rt_scene_init(big_block, sizeof big_block, &c, &s), RT_OK);
    test_add_stage(s, -1.0f);
    ck_assert_int_eq(rt_scene_add_mesh(s, mpos, nv, NULL, NULL, mix, nt, 0, NULL, NULL), 1);
    ck_assert_int_eq(rt_scene_add_instance(s, 1, xf_a, -1), 2);
    ck_assert_int_eq(rt_scene_add_instance(s, 1, xf_b, 2), 3);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam.from = V(0.3f, 2.5f, 3.5f);
    cam.at = V(0, 0, 0);
    compare_scene(s, &cam);
}
END_TEST

/* mesh_build.c lays the leaves out so that none of four or fewer
 * crosses a block boundary (but the few a class has in excess), and the
 * lanes stay a permutation: every lane in exactly one leaf, every
 * triangle in exactly one lane.  Lane-by-lane packing of the same tree
 * straddles about half the leaves of a grid like this one. */
START_TEST(mesh_leaves_do_not_straddle_blocks)
{
    enum { G = 160 };
    static float pos[3 * (G + 1) * (G + 1)];
    static uint32_t ix[6 * G * G];
    static unsigned char lane_seen[2 * G * G], tri_seen[2 * G * G];
    rt_capacity c = {0};
    rt_scene *s;
    const prim_mesh *m;
    const wide_node *nodes;
    const tri4_block *blocks;
    uint32_t g = 7u, nv = (G + 1) * (G + 1), nt = 2 * G * G, i, j, k = 0, leaves = 0, straddle = 0, cls[4] = {0};
    int q;
    for (j = 0; j <= G; j++)
        for (i = 0; i <= G; i++) {
            float *p = &pos[3 * (j * (G + 1) + i)];
            p[0] = (float)i / G + (float)(test_urand(&g) - 0.5) * 0.002f;
            p[1] = (float)j / G;
            p[2] = 0.1f * sinf(9.0f * p[0]) * cosf(7.0f * p[1]);
        }
    for (j = 0; j < G; j++)
        for (i = 0; i < G; i++) {
            uint32_t a = j * (G + 1) + i, b = a + 1, d = a + G + 1, e = d + 1;
            ix[k++] = a; ix[k++] = b; ix[k++] = e;
            ix[k++] = a; ix[k++] = e; ix[k++] = d;
        }
    c.materials = 1; c.meshes = 1; c.mesh_vertices = nv; c.mesh_triangles = nt;
    ck_assert_uint_le(rt_scene_bytes(&c), sizeof big_block);
    ck_assert_int_eq(rt_scene_init(big_block, sizeof big_block, &c, &s), RT_OK);
    {
        rt_material mt = test_matte(0.5f);
        ck_assert_int_eq(rt_scene_add_material(s, &mt), 0);
    }
    ck_assert_int_eq(rt_scene_add_mesh(s, pos, nv, NULL, NULL, ix, nt, 0, NULL, NULL), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    m = &s->meshes[0];
    nodes = (const wide_node *)(const void *)(s->mesh_heap + (size_t)m->node_at * MESH_UNIT);
    blocks = (const tri4_block *)(const void *)(s->mesh_heap + (size_t)m->block_at * MESH_UNIT);
    ck_assert_uint_eq((uintptr_t)(const void *)nodes % 64, 0);   /* scene.c: 4 cache lines a node */
    memset(lane_seen, 0, sizeof lane_seen);
    memset(tri_seen, 0, sizeof tri_seen);
    for (i = 0; i < m->node_count; i++)
        for (q = 0; q < NODE_W; q++) {
            uint32_t first = nodes[i].child[q], n = nodes[i].count[q], l;
            if (!n || first == NO_REF) continue;
            leaves++;
            cls[n % 4]++;
            if ((first + n - 1) / 4 - first / 4 + 1 > (n + 3) / 4) straddle++;
            for (l = first; l < first + n; l++) {
                uint32_t t = blocks[l / 4].tri[l % 4];
                ck_assert_uint_lt(l, nt);
                ck_assert_uint_lt(t, nt);
                ck_assert_int_eq(lane_seen[l]++, 0);
                ck_assert_int_eq(tri_seen[t]++, 0);
            }
        }
    for (i = 0; i < nt; i++) ck_assert(lane_seen[i] && tri_seen[i]);
    ck_assert_uint_gt(leaves, nt / 8);
    ck_assert_uint_le(straddle, (cls[1] > cls[3] ? cls[1] - cls[3] : cls[3] - cls[1]) + (cls[2] & 1u));
}
END_TEST

START_TEST(avx2_and_baseline_agree_on_triangles) { compare_builds("teapot2.nff"); compare_builds("gears2.nff"); }
END_TEST
START_TEST(avx2_and_baseline_agree_on_spheres_and_cones) { compare_builds("balls2.nff"); compare_builds("rings2.nff"); }
END_TEST

/* Brute force over every primitive of a mixed scene: the nearest t. */
START_TEST(tree_finds_the_nearest_of_all_primitives)
{
    rt_camera cam = {0};
    rt_scene *s = load_spd("rings2.nff", &cam, big_block, sizeof big_block);
    uint32_t g = 7u;
    int i, hits = 0;
    for (i = 0; i < 3000; i++) {
        rt_ray ray;
        ray.origin = cam.from;
        ray.dir = v_add(v_norm(v_sub(cam.at, cam.from)), v_scale(rand_dir(&g), 0.4f));
        hits += expect_brute_nearest(s, &ray) < INFINITY;
    }
    ck_assert_int_gt(hits, 1000);
}
END_TEST

static Suite *traverse_suite(void)
{
    Suite *s = suite_create("traverse");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, avx2_and_baseline_agree_on_triangles);
    tcase_add_test(tc, avx2_and_baseline_agree_on_spheres_and_cones);
    tcase_add_test(tc, avx2_and_baseline_agree_on_meshes);
    tcase_add_test(tc, mesh_leaves_do_not_straddle_blocks);
    tcase_add_test(tc, tree_finds_the_nearest_of_all_primitives);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(traverse_suite)
