/* check_cone_split.c -- long cones get two BVH references, one per half
 * (bvh_build.c, cone_refs).  Checked here:
 *  - which cones are split: long, thin and across the axes yes; stubby or
 *    transparent ones no;
 *  - each half's box holds its half of the surface, sampled densely in
 *    double;
 *  - closest hits and occlusion in a scene of split cones and spheres
 *    match brute force over every primitive, bit for bit;
 *  - the wide-node bound (bvh_wide_bound) scene.c relies on where split
 *    cones add references holds for the trees actually built, including
 *    a degenerate one. */
#include "check_util.h"
#include "internal.h"      /* static library only (Makefile: PUBLIC_TESTS) */
#include "check_brute.h"

static unsigned char big_block[1u << 24];

static uint32_t rng_state = 2468u;
static double urand(void) { return test_urand(&rng_state); }

static int32_t opaque(rt_scene *s)
{
    rt_material m = test_matte(0.7f);
    return rt_scene_add_material(s, &m);
}

static uint32_t commit_refs(rt_scene *s)
{
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s->built_refs;
}

START_TEST(long_thin_diagonal_cones_are_split)
{
    rt_scene *s = test_scene(4);
    int32_t m = opaque(s);
    ck_assert_int_ge(rt_scene_add_cone(s, V(0, 0, 0), 0.05f, V(3, 3, 3), 0.05f, m, 0), 0);
    ck_assert_uint_eq(commit_refs(s), 2);
}
END_TEST

START_TEST(stubby_or_axis_aligned_cones_are_not)
{
    rt_scene *s = test_scene(4);
    int32_t m = opaque(s);
    /* Along z the box is as tight as a box gets: halves add up to the whole. */
    ck_assert_int_ge(rt_scene_add_cone(s, V(0, 0, 0), 0.05f, V(0, 0, 3), 0.05f, m, 0), 0);
    /* Short and thick: the end disks fill the box. */
    ck_assert_int_ge(rt_scene_add_cone(s, V(5, 0, 0), 1.0f, V(5.5f, 0.5f, 0.5f), 0.8f, m, 0), 0);
    ck_assert_uint_eq(commit_refs(s), 2);
}
END_TEST

START_TEST(transparent_cones_are_not_split)
{
    rt_scene *s = test_scene(4);
    rt_material glass = test_matte(0.1f);
    int32_t m;
    glass.transmissive = V(0.5f, 0.5f, 0.5f);
    glass.ior = 1.0f;
    m = rt_scene_add_material(s, &glass);
    ck_assert_int_ge(m, 0);
    /* A shadow ray's transmittance would count this one's crossings twice. */
    ck_assert_int_ge(rt_scene_add_cone(s, V(0, 0, 0), 0.05f, V(3, 3, 3), 0.05f, m, 0), 0);
    ck_assert_uint_eq(commit_refs(s), 1);
}
END_TEST

static rt_vec3 rand_unit(void)
{
    for (;;) {
        double x = 2 * urand() - 1, y = 2 * urand() - 1, z = 2 * urand() - 1, l = x * x + y * y + z * z;
        if (l > 0.01 && l <= 1) return V((float)(x / sqrt(l)), (float)(y / sqrt(l)), (float)(z / sqrt(l)));
    }
}

static int inside(const bvh_box *b, const double p[3])
{
    int a;
    for (a = 0; a < 3; a++)
        if (!(p[a] >= b->lo[a] && p[a] <= b->hi[a])) return 0;
    return 1;
}

/* Points of the surface at heights s and angles phi, in double, from the
 * stored (float) base, axis and radii: every one must lie in the box of
 * the half it belongs to (both, at the middle). */
START_TEST(half_boxes_hold_their_halves)
{
    int c, i, j;
    for (c = 0; c < 300; c++) {
        prim_cone p;
        bvh_box lo, hi;
        double e0[3], e1[3], ax[3], len, mid;
        rt_vec3 a = rand_unit();
        memset(&p, 0, sizeof p);
        p.base = V((float)(urand() * 200 - 100), (float)(urand() * 200 - 100), (float)(urand() * 200 - 100));
        p.axis = a;
        p.height = (float)(0.1 + urand() * 50);
        p.r0 = (float)(urand() * 2);
        p.r1 = c % 3 == 0 ? 0.0f : (float)(urand() * 2);
        p.k = ((double)p.r1 - p.r0) / p.height;
        ax[0] = a.x; ax[1] = a.y; ax[2] = a.z;
        /* Two unit vectors across the axis. */
        e0[0] = -ax[1]; e0[1] = ax[0]; e0[2] = 0;
        if (fabs(ax[2]) > 0.9) { e0[0] = 0; e0[1] = -ax[2]; e0[2] = ax[1]; }
        len = sqrt(e0[0] * e0[0] + e0[1] * e0[1] + e0[2] * e0[2]);
        for (i = 0; i < 3; i++) e0[i] /= len;
        e1[0] = ax[1] * e0[2] - ax[2] * e0[1];
        e1[1] = ax[2] * e0[0] - ax[0] * e0[2];
        e1[2] = ax[0] * e0[1] - ax[1] * e0[0];
        mid = 0.5 * (double)p.height;
        rti_cone_part_bounds(&p, 0.0, mid, &lo);
        rti_cone_part_bounds(&p, mid, p.height, &hi);
        for (i = 0; i <= 64; i++) {
            double sh = (double)p.height * i / 64, r = p.r0 + p.k * sh;
            for (j = 0; j < 32; j++) {
                double phi = 2 * PI * j / 32, q[3];
                int k;
                for (k = 0; k < 3; k++)
                    q[k] = (double)v_comp(p.base, k) + ax[k] * sh + r * (cos(phi) * e0[k] + sin(phi) * e1[k]);
                if (sh <= mid) ck_assert_msg(inside(&lo, q), "cone %d: s %g, angle %d outside the lower box", c, sh, j);
                if (sh >= mid) ck_assert_msg(inside(&hi, q), "cone %d: s %g, angle %d outside the upper box", c, sh, j);
            }
        }
    }
}
END_TEST

/* Many long cylinders in random directions with spheres at their ends
 * (rings' shape, at random): rays from inside and outside, some along
 * the axes, against every primitive tested one by one. */
START_TEST(split_cones_hit_as_brute_force_says)
{
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    int32_t m;
    int i, hits = 0, blocked = 0;
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.cones = 300; cap.spheres = 300;
    ck_assert_uint_le(rt_scene_bytes(&cap), sizeof big_block);
    ck_assert_int_eq(rt_scene_init(big_block, sizeof big_block, &cap, &s), RT_OK);
    m = opaque(s);
    for (i = 0; i < 300; i++) {
        rt_vec3 b = V((float)(urand() * 20 - 10), (float)(urand() * 20 - 10), (float)(urand() * 20 - 10));
        rt_vec3 a = v_add(b, v_scale(rand_unit(), (float)(2 + urand() * 6)));
        float r = (float)(0.02 + urand() * 0.2);
        ck_assert_int_ge(rt_scene_add_cone(s, b, r, a, i % 4 ? r : 0.5f * r, m, 0), 0);
        ck_assert_int_ge(rt_scene_add_sphere(s, a, r, m, 0), 0);
    }
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_uint_gt(s->built_refs, 600 + 100);     /* most of the cones split */
    for (i = 0; i < 20000; i++) {
        rt_ray ray;
        float best, tmax;
        const prim_cone *c = &s->cones[(uint32_t)i % s->used.cones];
        if (i % 5 == 0) {
            /* along a cone's axis from near its base: grazing its own wall */
            ray.origin = v_madd(c->base, rand_unit(), (float)(urand() * 0.05));
            ray.dir = v_add(c->axis, v_scale(rand_unit(), 0.02f));
        } else {
            ray.origin = V((float)(urand() * 30 - 15), (float)(urand() * 30 - 15), (float)(urand() * 30 - 15));
            ray.dir = rand_unit();
        }
        best = expect_brute_nearest(s, &ray);
        hits += best < INFINITY;
        /* Occlusion of a segment that ends short of or past the first hit. */
        tmax = (float)(urand() * 20);
        ck_assert_int_eq(rt_occluded(s, &ray, 0.0f, tmax), best < tmax ? RT_HIT : RT_MISS);
        blocked += best < tmax;
    }
    ck_assert_int_gt(hits, 2000);
    ck_assert_int_gt(blocked, 1000);
}
END_TEST

/* The bound the block relies on, against the trees built: the SPD
 * scenes at sizes 1-2 and a chain of spheres, each twice as far from the
 * last, which drives SAH to one primitive per leaf down a lopsided tree. */
START_TEST(wide_nodes_stay_within_the_bound)
{
    static const char *names[] = {"balls1.nff", "gears1.nff", "mount1.nff", "rings1.nff", "teapot1.nff",
                                  "tetra1.nff", "tree1.nff", "balls2.nff", "rings2.nff", "tree2.nff"};
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    int32_t m;
    size_t i;
    for (i = 0; i < sizeof names / sizeof *names; i++) {
        rt_camera cam = {0};
        s = load_spd(names[i], &cam, big_block, sizeof big_block);
        ck_assert_msg(s->wide_count <= bvh_wide_bound(s->built_refs), "%s: %u wide nodes for %u refs", names[i],
                      s->wide_count, s->built_refs);
    }
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.spheres = 60;
    ck_assert_int_eq(rt_scene_init(big_block, sizeof big_block, &cap, &s), RT_OK);
    m = opaque(s);
    for (i = 0; i < 60; i++)
        ck_assert_int_ge(rt_scene_add_sphere(s, V((float)ldexp(1.0, (int)i % 40), 0, 0), 0.25f, m, 0), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_uint_le(s->wide_count, bvh_wide_bound(s->built_refs));
    ck_assert_uint_le(bvh_wide_bound(60), 34);      /* (4 * 60 - 1) / 7 */
}
END_TEST

static Suite *cone_split_suite(void)
{
    Suite *s = suite_create("cone_split");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, long_thin_diagonal_cones_are_split);
    tcase_add_test(tc, stubby_or_axis_aligned_cones_are_not);
    tcase_add_test(tc, transparent_cones_are_not_split);
    tcase_add_test(tc, half_boxes_hold_their_halves);
    tcase_add_test(tc, split_cones_hit_as_brute_force_says);
    tcase_add_test(tc, wide_nodes_stay_within_the_bound);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(cone_split_suite)
