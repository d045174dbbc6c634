/* check_shadow_cache.c -- the shadow-ray cache (rti_bvh_shadow's leaf_ref,
 * src/bvh_traverse.c) may change the work done, never the answer: with any
 * leaf of the tree remembered -- the right one, a stale one, one the ray
 * passes next to -- the visibility must equal the uncached walk's to the
 * bit, in opaque (SPD) and transmittance mode, and afterwards the cache
 * must hold a leaf that blocks the ray, or nothing when the ray is lit.
 * Uses src/internal.h (static library only). */
#include "check_util.h"
#include "internal.h"

static unsigned char big_block[64u << 20];

#define MAX_LEAVES 200000
static leaf_ref leaves[MAX_LEAVES];
static bvh_box boxes[MAX_LEAVES];   /* the box of the leaf each came from */

/* Every leaf_ref rti_bvh_shadow can store: one per block of four in a block
 * leaf, one per entry of refs in a plain leaf. */
static int list_leaves(const rt_scene *s)
{
    int n = 0;
    uint32_t i, k, j;
    for (i = 0; i < s->wide_count; i++)
        for (k = 0; k < NODE_W; k++) {
            uint32_t child = s->wide[i].child[k], count = s->wide[i].count[k];
            bvh_box box;
            int m;
            if (child == NO_REF || !count) continue;
            for (m = 0; m < 3; m++) { box.lo[m] = s->wide[i].b[m][k]; box.hi[m] = s->wide[i].b[3 + m][k]; }
            if (count & (TRI4_LEAF | SPH4_LEAF)) {
                uint32_t prims = count & LEAF_COUNT;
                uint32_t units = count & TRI4_LEAF ? (uint32_t)TRI4_UNITS : (uint32_t)SPH4_UNITS;
                for (j = 0; j * 4 < prims; j++) {
                    ck_assert_int_lt(n, MAX_LEAVES);
                    leaves[n].first = child + j * units;
                    leaves[n].count = (count & ~(uint32_t)LEAF_COUNT) | (prims - 4 * j < 4 ? prims - 4 * j : 4);
                    boxes[n++] = box;
                }
            } else
                for (j = 0; j < count; j++) {
                    ck_assert_int_lt(n, MAX_LEAVES);
                    leaves[n].first = child + j;
                    leaves[n].count = 1;
                    boxes[n++] = box;
                }
        }
    return n;
}

/* A point in (twice the size of) the box of a random leaf: near geometry. */
static rt_vec3 rand_point(uint32_t *g, int n)
{
    const bvh_box *b = &boxes[(int)(test_urand(g) * n) % n];
    float p[3];
    int m;
    for (m = 0; m < 3; m++) {
        float c = 0.5f * (b->lo[m] + b->hi[m]), h = b->hi[m] - b->lo[m];
        if (h > 10.0f) h = 10.0f;   /* the SPD floors are huge */
        p[m] = c + h * (float)(test_urand(g) * 2 - 1);
    }
    return V(p[0], p[1], p[2]);
}

static int same_vec(rt_vec3 a, rt_vec3 b) { return memcmp(&a, &b, sizeof a) == 0; }

static void check_scene(const char *name)
{
    rt_camera cam = {0};
    rt_scene *s = load_spd(name, &cam, big_block, sizeof big_block);
    int n = list_leaves(s), i, mode, cached_blocks = 0, cached_misses = 0, blocked = 0;
    uint32_t g = 77u;
    leaf_ref last = {0, 0};
    ck_assert_int_gt(n, 8);
    for (mode = 0; mode <= 1; mode++)
        for (i = 0; i < 6000; i++) {
            /* Segments between points near geometry; a third of them
             * cut short, so a remembered leaf is often past tmax. */
            rt_vec3 a = rand_point(&g, n), b = rand_point(&g, n), d = v_sub(b, a);
            float len = v_len(d), tmax = i % 3 ? len : len * (float)test_urand(&g);
            ray_ctx rc;
            rt_stats st;
            leaf_ref tries[3], after;
            rt_vec3 want;
            int k;
            ray_ctx_init(&rc, a, v_scale(d, 1.0f / len));
            want = rti_bvh_shadow(s, &rc, 1e-4f, tmax, mode, NULL, NULL);
            tries[0] = leaves[(int)(test_urand(&g) * n) % n];
            tries[1] = last;
            tries[2].first = 0; tries[2].count = 0;
            for (k = 0; k < 3; k++) {
                rt_vec3 got;
                uint64_t walked;
                after = tries[k];
                memset(&st, 0, sizeof st);
                got = rti_bvh_shadow(s, &rc, 1e-4f, tmax, mode, &st, &after);
                walked = st.node_visits;
                ck_assert_msg(same_vec(got, want), "%s mode %d ray %d try %d: visibility changed by the cache", name,
                              mode, i, k);
                if (v_is_zero(want)) {
                    /* What is left in the cache blocks this ray by itself:
                     * asked again, the tree is not walked. */
                    leaf_ref again = after;
                    ck_assert_uint_ne(after.count, 0);
                    memset(&st, 0, sizeof st);
                    ck_assert(v_is_zero(rti_bvh_shadow(s, &rc, 1e-4f, tmax, mode, &st, &again)));
                    ck_assert_uint_eq(st.node_visits, 0);
                    ck_assert(memcmp(&again, &after, sizeof again) == 0);
                } else
                    ck_assert_uint_eq(after.count, 0);
                if (tries[k].count) {
                    if (walked == 0) cached_blocks++; else cached_misses++;
                }
            }
            if (v_is_zero(want)) { blocked++; last = after; }
        }
    /* The rays exercised both ways through the cache. */
    ck_assert_msg(blocked > 500, "%s: only %d blocked rays", name, blocked);
    ck_assert_int_gt(cached_blocks, 100);
    ck_assert_int_gt(cached_misses, 100);
}

START_TEST(cache_keeps_visibility_on_triangles_and_polygons) { check_scene("gears2.nff"); check_scene("teapot2.nff"); }
END_TEST
START_TEST(cache_keeps_visibility_on_spheres_and_cones) { check_scene("balls2.nff"); check_scene("rings2.nff"); check_scene("mount2.nff"); }
END_TEST

static Suite *shadow_cache_suite(void)
{
    Suite *s = suite_create("shadow_cache");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, cache_keeps_visibility_on_triangles_and_polygons);
    tcase_add_test(tc, cache_keeps_visibility_on_spheres_and_cones);
    tcase_set_timeout(tc, 120);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(shadow_cache_suite)
