/* check_sphere_alone.c -- rays inside a transmissive sphere whose leaf
 * block holds everything that reaches into its ball skip the tree walk
 * (src/sphere_alone.c, shade.c trace_pending).  Checked here:
 *  - which spheres qualify: a lone glass ball yes, also one a plane cuts
 *    (planes are tested first on every ray); opaque ones, and ones a
 *    triangle or a sphere of another block reaches into, no;
 *  - for every sphere that qualifies, brute force over all primitives
 *    finds nothing within its ball that is not in its block;
 *  - rays from inside: the block's nearest hit equals the walk's
 *    (t bits and primitive) and brute force's t;
 *  - whole renders are bit-identical with the shortcut and with the walk
 *    (flags cleared after commit), and the shortcut saved node visits.
 * Uses src/internal.h (static library only). */
#include "check_util.h"
#include "internal.h"      /* static library only (Makefile: PUBLIC_TESTS) */
#include "check_brute.h"

static unsigned char big_block[16u << 20];
static uint32_t rng_state = 1357u;

static int32_t glass(rt_scene *s)
{
    rt_material m = test_matte(0.1f);
    m.transmissive = V(0.9f, 0.9f, 0.9f);
    m.ior = 1.5f;
    return rt_scene_add_material(s, &m);
}

static int32_t opaque(rt_scene *s)
{
    rt_material m = test_matte(0.7f);
    return rt_scene_add_material(s, &m);
}

static uint32_t block_of(const rt_scene *s, uint32_t i) { return sphere_alone_block(&s->spheres[i]); }

/* The block a qualifying sphere's inner rays test, NULL for itself alone. */
static const sph4_block *block_ptr(const rt_scene *s, uint32_t i)
{
    uint32_t b = block_of(s, i);
    ck_assert_uint_ne(b, 0);
    return b == SPHERE_SELF ? NULL : (const sph4_block *)(const void *)&s->pool[b - 2];
}

START_TEST(a_lone_glass_ball_qualifies_an_opaque_one_does_not)
{
    rt_scene *s = test_scene(8);
    int32_t g = glass(s), o = opaque(s);
    ck_assert_int_ge(rt_scene_add_sphere(s, V(0, 0, 0), 1, g, 0), 0);
    ck_assert_int_ge(rt_scene_add_sphere(s, V(5, 0, 0), 1, o, 0), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_uint_ne(block_of(s, 0), 0);
    ck_assert_uint_eq(block_of(s, 1), 0);
}
END_TEST

START_TEST(what_reaches_in_disqualifies)
{
    rt_scene *s = test_scene(8);
    int32_t g = glass(s), o = opaque(s);
    rt_vec3 tri[3];
    ck_assert_int_ge(rt_scene_add_sphere(s, V(0, 0, 0), 1, g, 0), 0);    /* cut by the plane: still alone */
    ck_assert_int_ge(rt_scene_add_sphere(s, V(4, 5, 0), 1, g, 0), 0);    /* the triangle's tip */
    ck_assert_int_ge(rt_scene_add_sphere(s, V(20, 5, 0), 1, g, 0), 0);   /* clear of all */
    ck_assert_int_ge(rt_scene_add_plane(s, V(0, 0.5f, 0), V(0, 1, 0), o), 0);
    /* Its tip 0.5 inside ball 1, the rest 2 below the centre. */
    tri[0] = V(4, 4.5f, 0); tri[1] = V(4.2f, 3, 0); tri[2] = V(3.8f, 3, 0.1f);
    ck_assert_int_ge(rt_scene_add_triangle(s, tri, NULL, o), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_uint_eq(block_of(s, 0), SPHERE_SELF);
    ck_assert_uint_eq(block_of(s, 1), 0);
    ck_assert_uint_eq(block_of(s, 2), SPHERE_SELF);
}
END_TEST

static int in_block(const sph4_block *b, uint32_t sphere)
{
    int lane, n = 0;
    for (lane = 0; b && lane < 4; lane++) n += b->sph[lane] == sphere;
    return n;
}

/* A ball nested in a glass ball, and a third glass ball overlapping the
 * outer one: the nested pair shares a leaf block (SAH keeps them
 * together), so the inner ball qualifies with the block; the overlapping
 * pair qualifies only if that leaf holds the third ball too. */
START_TEST(spheres_that_reach_in_must_share_the_block)
{
    rt_scene *s = test_scene(8);
    int32_t g = glass(s);
    ck_assert_int_ge(rt_scene_add_sphere(s, V(0, 0, 0), 1, g, 0), 0);
    ck_assert_int_ge(rt_scene_add_sphere(s, V(0.2f, 0, 0), 0.3f, g, 0), 0);
    ck_assert_int_ge(rt_scene_add_sphere(s, V(1.9f, 0, 0), 1, g, 0), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_uint_gt(block_of(s, 1), SPHERE_SELF);
    ck_assert_int_eq(in_block(block_ptr(s, 1), 0), 1);
    if (in_block(block_ptr(s, 1), 2)) {
        ck_assert_uint_eq(block_of(s, 0), block_of(s, 1));
        ck_assert_uint_eq(block_of(s, 2), block_of(s, 1));
    } else {
        ck_assert_uint_eq(block_of(s, 0), 0);
        ck_assert_uint_eq(block_of(s, 2), 0);
    }
}
END_TEST

/* Independent of sphere_alone.c's walk: every primitive of the tree that
 * comes within the ball of a qualifying sphere (exact distances for
 * spheres, boxes for triangles) is a sphere of its block. */
static void check_blocks_by_brute_force(const rt_scene *s, int *qualified)
{
    uint32_t i, k;
    for (i = 0; i < s->used.spheres; i++) {
        const prim_sphere *p = &s->spheres[i];
        const sph4_block *blk;
        if (!block_of(s, i)) continue;
        ++*qualified;
        blk = block_ptr(s, i);
        ck_assert(!v_is_zero(s->materials[p->material].transmissive));
        for (k = 0; k < s->used.spheres; k++) {
            if (k == i || v_len(v_sub(s->spheres[k].c, p->c)) > p->r + s->spheres[k].r) continue;
            ck_assert_msg(in_block(blk, k), "sphere %u reaches into sphere %u outside its block", k, i);
        }
        for (k = 0; k < s->used.triangles; k++) {
            bvh_box tb;
            float d2 = 0;
            int a;
            triangle_bounds(&s->triangles[k], &tb);
            for (a = 0; a < 3; a++) {
                float c = a == 0 ? p->c.x : a == 1 ? p->c.y : p->c.z;
                float e = c < tb.lo[a] ? tb.lo[a] - c : c > tb.hi[a] ? c - tb.hi[a] : 0.0f;
                d2 += e * e;
            }
            ck_assert_msg(d2 > p->r * p->r, "triangle %u's box reaches into sphere %u", k, i);
        }
    }
}

/* Rays from inside qualifying spheres: the block's answer is the walk's. */
static void check_inside_rays(const rt_scene *s, int rays_per_sphere)
{
    uint32_t i;
    int k;
    for (i = 0; i < s->used.spheres; i++) {
        const prim_sphere *p = &s->spheres[i];
        const sph4_block *blk;
        if (!block_of(s, i)) continue;
        blk = block_ptr(s, i);
        for (k = 0; k < rays_per_sphere; k++) {
            /* Uniform in the ball by rejection; one ray in four starts
             * just inside the surface, where the shader's rays start. */
            rt_vec3 q, d;
            ray_ctx rc;
            hit_rec hw, hb;
            int walk, got;
            do q = test_rand_point(&rng_state, 2.0f); while (v_dot(q, q) > 1.0f);
            if (k % 4 == 0) q = v_scale(v_norm(q), 0.99999f);
            do d = test_rand_point(&rng_state, 2.0f); while (v_dot(d, d) > 1.0f || v_dot(d, d) < 1e-4f);
            ray_ctx_init(&rc, v_madd(p->c, q, p->r), v_norm(d));
            walk = bvh_closest(s, &rc, 0.0f, INFINITY, &hw, NULL);
            if (blk) got = sph4_closest(blk, s, &rc, 0.0f, INFINITY, &hb);
            else if ((got = sphere_intersect(p, &rc, 0.0f, INFINITY, &hb)) != 0) hb.ref = REF_MAKE(RT_KIND_SPHERE, i);
            ck_assert_msg(walk && got, "sphere %u ray %d: walk %d, shortcut %d", i, k, walk, got);
            ck_assert_msg(memcmp(&hw.t, &hb.t, sizeof hw.t) == 0 && hw.ref == hb.ref,
                          "sphere %u ray %d: walk t %.9g ref %x, block t %.9g ref %x", i, k, hw.t, hw.ref, hb.t,
                          hb.ref);
            ck_assert_msg(memcmp(&hw.t, &(float){brute_nearest(s, &rc)}, sizeof hw.t) == 0,
                          "sphere %u ray %d: brute force disagrees", i, k);
        }
    }
}

START_TEST(blocks_hold_what_reaches_in_and_answer_as_the_walk)
{
    static const char *names[] = {"mount1.nff", "mount2.nff", "mount3.nff"};
    int n;
    for (n = 0; n < 3; n++) {
        rt_camera cam;
        rt_scene *s = load_spd(names[n], &cam, big_block, sizeof big_block);
        int qualified = 0;
        check_blocks_by_brute_force(s, &qualified);
        /* SPD mount's four glass balls touch (and overlap by rounding): all
         * four qualify, together in one block. */
        ck_assert_int_eq(qualified, 4);
        check_inside_rays(s, 3000);
    }
}
END_TEST

/* A random cluster of overlapping glass balls and triangles: some
 * qualify, some do not; the same checks. */
START_TEST(random_clusters_answer_as_the_walk)
{
    int trial, qualified = 0;
    for (trial = 0; trial < 20; trial++) {
        rt_scene *s = test_scene(64);
        int32_t g = glass(s), o = opaque(s);
        int k;
        for (k = 0; k < 24; k++)
            ck_assert_int_ge(rt_scene_add_sphere(s, test_rand_point(&rng_state, 12.0f),
                                                 (float)(0.2 + test_urand(&rng_state)), k % 5 ? g : o, 0), 0);
        for (k = 0; k < 12; k++) {
            rt_vec3 c = test_rand_point(&rng_state, 12.0f), t[3];
            t[0] = c; t[1] = v_add(c, test_rand_point(&rng_state, 1.0f)); t[2] = v_add(c, test_rand_point(&rng_state, 1.0f));
            ck_assert_int_ge(rt_scene_add_triangle(s, t, NULL, o), 0);
        }
        ck_assert_int_eq(rt_scene_commit(s), RT_OK);
        check_blocks_by_brute_force(s, &qualified);
        check_inside_rays(s, 200);
    }
    ck_assert_int_gt(qualified, 20);
}
END_TEST

static float img_a[256 * 256 * 3], img_b[256 * 256 * 3];

/* Renders with the shortcut and with every ray walking the tree (the
 * marks cleared after commit): bit-identical images and ray counts, and
 * fewer node visits with the shortcut. */
static void compare_renders(rt_scene *s, const rt_camera *cam)
{
    rt_settings set;
    rt_image a, b;
    rt_stats sa, sb;
    uint32_t i;
    int spd;
    for (spd = 0; spd <= 1; spd++) {
        rt_settings_default(&set);
        set.spd = spd;
        set.max_depth = 6;
        a.width = b.width = 256; a.height = b.height = 256;
        a.pixels = img_a; b.pixels = img_b;
        ck_assert_int_eq(rt_render(s, cam, &set, &a, &sa), RT_OK);
        for (i = 0; i < s->used.spheres; i++) s->spheres[i].flags &= SPHERE_INSIDE_ONLY;
        ck_assert_int_eq(rt_render(s, cam, &set, &b, &sb), RT_OK);
        sphere_mark_alone(s);
        ck_assert(memcmp(img_a, img_b, sizeof img_a) == 0);
        ck_assert_uint_eq(sa.reflection_rays, sb.reflection_rays);
        ck_assert_uint_eq(sa.refraction_rays, sb.refraction_rays);
        ck_assert_uint_eq(sa.shadow_rays, sb.shadow_rays);
        ck_assert_uint_gt(sa.refraction_rays, 1000);
        ck_assert_uint_lt(sa.node_visits, sb.node_visits);
    }
}

START_TEST(renders_are_bit_identical_with_and_without)
{
    rt_camera cam;
    rt_scene *s = load_spd("mount2.nff", &cam, big_block, sizeof big_block);
    compare_renders(s, &cam);
}
END_TEST

/* A glass ball inside a glass ball (one block) over a checker of
 * triangles, a mirror plane cutting both: most inner rays of the outer
 * ball meet the inner one or the plane. */
START_TEST(nested_glass_renders_are_bit_identical)
{
    rt_scene *s = test_scene(64);
    int32_t g = glass(s), o = opaque(s);
    rt_camera cam;
    int x, z;
    ck_assert_int_ge(rt_scene_add_sphere(s, V(0, 0, 0), 1, g, 0), 0);
    ck_assert_int_ge(rt_scene_add_sphere(s, V(0.3f, 0.1f, 0.2f), 0.45f, g, 0), 0);
    for (x = -3; x < 3; x++)
        for (z = -3; z < 3; z++)
            if ((x + z) & 1) {
                rt_vec3 t[3];
                t[0] = V((float)x, -1.5f, (float)z); t[1] = V((float)x + 1, -1.5f, (float)z);
                t[2] = V((float)x, -1.5f, (float)z + 1);
                ck_assert_int_ge(rt_scene_add_triangle(s, t, NULL, o), 0);
            }
    {
        rt_material mirror = test_matte(0.2f);
        mirror.reflective = V(0.6f, 0.6f, 0.6f);
        ck_assert_int_ge(rt_scene_add_plane(s, V(0, 0, -0.2f), V(0.1f, 0.2f, 1), rt_scene_add_material(s, &mirror)), 0);
    }
    ck_assert_int_ge(rt_scene_add_point_light(s, V(3, 6, 4), V(1, 1, 1), RT_FALLOFF_NONE), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_uint_gt(block_of(s, 0), SPHERE_SELF);
    memset(&cam, 0, sizeof cam);
    cam.from = V(0.5f, 1.5f, 4.0f); cam.at = V(0, -0.3f, 0); cam.up = V(0, 1, 0);
    cam.fov = 45; cam.hither = 0;
    compare_renders(s, &cam);
}
END_TEST

static Suite *sphere_alone_suite(void)
{
    Suite *s = suite_create("sphere_alone");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, a_lone_glass_ball_qualifies_an_opaque_one_does_not);
    tcase_add_test(tc, what_reaches_in_disqualifies);
    tcase_add_test(tc, spheres_that_reach_in_must_share_the_block);
    tcase_add_test(tc, blocks_hold_what_reaches_in_and_answer_as_the_walk);
    tcase_add_test(tc, random_clusters_answer_as_the_walk);
    tcase_add_test(tc, renders_are_bit_identical_with_and_without);
    tcase_add_test(tc, nested_glass_renders_are_bit_identical);
    tcase_set_timeout(tc, 120);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(sphere_alone_suite)
