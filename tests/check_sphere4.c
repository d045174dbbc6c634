/* check_sphere4.c -- the four-lane sphere leaf test (src/sphere4.c)
 * against the one-sphere test taken sphere by sphere, against the
 * quadratic in double, and the BVH with sphere blocks against a
 * brute-force loop over every sphere.  Uses src/internal.h (static
 * library only). */
#include "check_util.h"
#include "internal.h"

static int seq_closest(const rt_scene *s, const uint32_t *idx, int n, const ray_ctx *r,
                       float tmin, float tmax, hit_rec *h)
{
    int i, found = 0;
    for (i = 0; i < n; i++) {
        hit_rec tmp;
        prim_sphere p = sphere_get(s, idx[i]);
        if (rti_sphere_intersect(&p, r, tmin, tmax, &tmp)) {
            tmp.ref = REF_MAKE(RT_KIND_SPHERE, idx[i]);
            *h = tmp; tmax = tmp.t; found = 1;
        }
    }
    return found;
}

/* Smallest root in (tmin, inf) of |o + t d - c| = r, in double; the
 * larger one only for an inside-only sphere. */
static int ref_root(const prim_sphere *p, rt_vec3 o, rt_vec3 d, double tmin, double *t)
{
    double f[3] = {(double)o.x - p->c.x, (double)o.y - p->c.y, (double)o.z - p->c.z};
    double a = (double)d.x * d.x + (double)d.y * d.y + (double)d.z * d.z;
    double b = f[0] * d.x + f[1] * d.y + f[2] * d.z;
    double c = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - (double)p->r * p->r;
    double disc = b * b - a * c, t0, t1;
    if (disc < 0) return 0;
    t0 = (-b - sqrt(disc)) / a;
    t1 = (-b + sqrt(disc)) / a;
    if (!sphere_inside_only(p) && t0 > tmin) { *t = t0; return 1; }
    if (t1 > tmin) { *t = t1; return 1; }
    return 0;
}

/* A block as the pool holds it: 16-byte aligned, which the SIMD loads
 * (_mm_load_ps) need.  On the stack a block gets only float alignment
 * (clang's code faults on it), so the tests take theirs from malloc,
 * aligned for any type. */
static sph4_block *new_sph4(void)
{
    sph4_block *b = malloc(sizeof *b);
    ck_assert_ptr_nonnull(b);
    ck_assert_uint_eq((uintptr_t)b % 16, 0);
    return b;
}

START_TEST(blocks_match_the_one_sphere_test)
{
    rt_scene *s = test_scene(64);
    rt_material mat = test_matte(0.5f);
    int32_t m = rt_scene_add_material(s, &mat);
    uint32_t g = 4242u, idx[4];
    int i, trial, hits = 0, checked = 0, inside_hits = 0;
    sph4_block *b = new_sph4();
    for (i = 0; i < 64; i++)
        ck_assert_int_ge(rt_scene_add_sphere(s, test_rand_point(&g, 6.0f), 0.2f + (float)test_urand(&g), m, i % 5 == 0), 0);
    for (trial = 0; trial < 20000; trial++) {
        ray_ctx r;
        hit_rec h1, h2;
        int n = 1 + trial % 4, f1, f2;
        float tmax = trial % 3 ? INFINITY : (float)(test_urand(&g) * 8.0);
        rt_vec3 o, d;
        for (i = 0; i < n; i++) idx[i] = (uint32_t)(test_urand(&g) * 64) % 64;
        /* from outside towards a sphere, or from inside one */
        prim_sphere p0 = sphere_get(s, idx[0]);
        o = trial % 4 == 1 ? p0.c : test_rand_point(&g, 16.0f);
        d = v_sub(v_add(p0.c, test_rand_point(&g, 2.0f * p0.r)), o);
        if (trial % 4 == 1) d = test_rand_point(&g, 2.0f);
        if (v_dot(d, d) == 0) continue;
        rti_sph4_fill(b, s, idx, n);
        ray_ctx_init(&r, o, d);
        f1 = rti_sph4_closest(b, s, &r, 1e-4f, tmax, &h1);
        f2 = seq_closest(s, idx, n, &r, 1e-4f, tmax, &h2);
        ck_assert_int_eq(f1, f2);
        ck_assert_int_eq(rti_sph4_any(b, s, &r, 1e-4f, tmax), f2);
        if (!f1) continue;
        hits++;
        ck_assert_uint_eq(h1.ref, h2.ref);
        ck_assert(memcmp(&h1.t, &h2.t, sizeof h1.t) == 0);
        {
            const prim_sphere ph = sphere_get(s, REF_INDEX(h1.ref)), *p = &ph;
            double tr;
            ck_assert(ref_root(p, o, d, 1e-4, &tr));
            ck_assert_msg(fabs(tr - h1.t) <= 1e-4 * fabs(tr) + 1e-5, "t %g vs double %g", (double)h1.t, tr);
            checked++;
            inside_hits += sphere_inside_only(p);
        }
    }
    free(b);
    ck_assert_int_gt(hits, 5000);
    ck_assert_int_eq(checked, hits);
    ck_assert_int_gt(inside_hits, 200);
}
END_TEST

START_TEST(bvh_with_sphere_blocks_matches_brute_force)
{
    rt_scene *s = test_scene(2000);
    rt_material mat = test_matte(0.5f);
    int32_t m = rt_scene_add_material(s, &mat);
    uint32_t g = 99u, i;
    int trial, hits = 0;
    for (i = 0; i < 2000; i++)
        ck_assert_int_ge(rt_scene_add_sphere(s, test_rand_point(&g, 10.0f), 0.05f + 0.3f * (float)test_urand(&g), m, 0), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_uint_gt(s->pool_used, 0);
    for (trial = 0; trial < 4000; trial++) {
        rt_ray ray;
        rt_hit hit;
        ray_ctx r;
        hit_rec best;
        float tmax = INFINITY;
        int found = 0;
        ray.origin = test_rand_point(&g, 30.0f);
        ray.dir = v_sub(test_rand_point(&g, 8.0f), ray.origin);
        ray_ctx_init(&r, ray.origin, ray.dir);
        for (i = 0; i < s->used.spheres; i++) {
            hit_rec tmp;
            prim_sphere p = sphere_get(s, i);
            if (rti_sphere_intersect(&p, &r, 0.0f, tmax, &tmp)) {
                tmp.ref = REF_MAKE(RT_KIND_SPHERE, i);
                best = tmp; tmax = tmp.t; found = 1;
            }
        }
        ck_assert_int_eq(rt_intersect(s, &ray, 0.0f, INFINITY, &hit), found ? RT_HIT : RT_MISS);
        ck_assert_int_eq(rt_occluded(s, &ray, 0.0f, INFINITY), found ? RT_HIT : RT_MISS);
        if (!found) continue;
        hits++;
        ck_assert(memcmp(&hit.t, &best.t, sizeof hit.t) == 0);
        /* the spheres are the only objects, added in order: the scene
         * keeps no ids (its rule, sphere_object_lane) */
        ck_assert_int_eq(hit.object, (int32_t)REF_INDEX(best.ref));
    }
    ck_assert_int_gt(hits, 1000);
    ck_assert_uint_eq(sphere_ids_of(s)->objects_at, NO_REF);
    ck_assert_uint_eq(sphere_ids_of(s)->materials_at, NO_REF);
}
END_TEST

/* After commit a sphere's only copy is its block lane (sphere_get,
 * scene_layout.h): spheres in blocks of their own leaves, alone in a
 * leaf, and beside cones (kept four to a storage block).  Each must read
 * back bit for bit as added, after a refit of moved spheres, a rebuild
 * and a compaction, and rays must hit as a loop over the test's own
 * copies does (object, t, normal), as must rt_pick. */
#define LANE_N 300
static prim_sphere lane_want[LANE_N];

static void lanes_as_added(const rt_scene *s)
{
    uint32_t i;
    for (i = 0; i < LANE_N; i++) {
        prim_sphere p = sphere_get(s, i);
        ck_assert(memcmp(&p.c, &lane_want[i].c, sizeof p.c) == 0);
        ck_assert(memcmp(&p.r, &lane_want[i].r, sizeof p.r) == 0);
        ck_assert_uint_eq(p.flags, lane_want[i].flags);
        ck_assert_int_eq(p.object, lane_want[i].object);
        ck_assert_int_eq(p.material, lane_want[i].material);
    }
}

static void rays_as_brute_force(const rt_scene *s, uint32_t seed)
{
    uint32_t g = seed, i;
    int trial, hits = 0;
    for (trial = 0; trial < 1500; trial++) {
        rt_ray ray;
        rt_hit hit;
        ray_ctx r;
        hit_rec tmp;
        float tmax = INFINITY;
        int32_t obj = -1;
        ray.origin = test_rand_point(&g, 40.0f);
        ray.dir = v_sub(test_rand_point(&g, 24.0f), ray.origin);
        ray_ctx_init(&r, ray.origin, ray.dir);
        for (i = 0; i < LANE_N; i++)
            if (rti_sphere_intersect(&lane_want[i], &r, 0.0f, tmax, &tmp)) { tmax = tmp.t; obj = lane_want[i].object; }
        for (i = 0; i < s->used.cones; i++)
            if (rti_cone_intersect(&s->cones[i], &r, 0.0f, tmax, &tmp)) { tmax = tmp.t; obj = -2; }
        ck_assert_int_eq(rt_intersect(s, &ray, 0.0f, INFINITY, &hit), obj != -1 ? RT_HIT : RT_MISS);
        if (obj == -1) continue;
        ck_assert(memcmp(&hit.t, &tmax, sizeof tmax) == 0);
        if (obj >= 0) {
            hits++;
            ck_assert_int_eq(hit.object, obj);
            ck_assert_int_eq(hit.kind, RT_KIND_SPHERE);
        }
    }
    ck_assert_int_gt(hits, 150);
}

static const test_lane_checks sphere_checks = {lanes_as_added, rays_as_brute_force};

START_TEST(sphere_lanes_hold_the_spheres_as_added)
{
    rt_capacity cap;
    rt_scene *s, *c;
    uint32_t g = 777u, i;
    int32_t m;
    memset(&cap, 0, sizeof cap);
    cap.materials = 2; cap.spheres = LANE_N; cap.cones = 40;
    s = test_lane_scene(&cap, &m);
    for (i = 0; i < LANE_N; i++) {
        prim_sphere *p = &lane_want[i];
        /* a crowd (leaf blocks), a few far apart (leaves of one), and
         * some among the cones (leaves of two kinds) */
        p->c = i < 200 ? test_rand_point(&g, 10.0f) : i < 220 ? v_scale(test_rand_point(&g, 2.0f), 30.0f)
                                                    : v_add(V(0, 0, 16), test_rand_point(&g, 6.0f));
        p->r = 0.1f + 0.5f * (float)test_urand(&g);
        p->flags = i % 7 == 3 ? SPHERE_INSIDE_ONLY : 0u;
        p->material = (int32_t)(i % 2) * m + (int32_t)(i % 2);
        p->object = rt_scene_add_sphere(s, p->c, p->r, p->material, (int32_t)p->flags);
        ck_assert_int_ge(p->object, 0);
        if (i % 8 == 0 && i >= 220) {
            rt_vec3 a = v_add(p->c, test_rand_point(&g, 2.0f));
            ck_assert_int_ge(rt_scene_add_cone(s, a, 0.3f, v_add(a, test_rand_point(&g, 3.0f)), 0.1f, m, 0), 0);
        }
    }
    lanes_as_added(s);  /* before commit: the copies as added */
    test_commit_check(s, &sphere_checks, 5);
    ck_assert_int_eq(s->in_lanes, 1);
    /* cones among the spheres, two materials: both id arrays kept */
    ck_assert_uint_ne(sphere_ids_of(s)->objects_at, NO_REF);
    ck_assert_uint_ne(sphere_ids_of(s)->materials_at, NO_REF);
    {
        /* every sphere has a lane of its own, and the lane names it */
        uint32_t j;
        for (i = 0; i < LANE_N; i++) {
            const sph4_block *b = (const sph4_block *)(const void *)&s->pool[s->spheres[i].at >> 2];
            ck_assert_uint_lt(s->spheres[i].at >> 2, s->pool_used);
            ck_assert_uint_eq(b->sph[s->spheres[i].at & 3], i);
            for (j = 0; j < i; j++) ck_assert_uint_ne(s->spheres[i].at, s->spheres[j].at);
        }
        /* the references kept are those the leaves without blocks list,
         * each leaf's its own */
        {
            uint32_t listed = 0;
            int k;
            for (i = 0; i < s->wide_count; i++)
                for (k = 0; k < NODE_W; k++) {
                    const wide_node *w = &s->wide[i];
                    if (w->child[k] == NO_REF || !w->count[k] || (w->count[k] & (TRI4_LEAF | SPH4_LEAF))) continue;
                    ck_assert_uint_le(w->child[k] + w->count[k], s->ref_count);
                    listed += w->count[k];
                }
            ck_assert_uint_eq(listed, s->ref_count);
            ck_assert_uint_lt(s->ref_count, s->built_refs / 2);
            ck_assert_uint_gt(s->ref_count, 10);
        }
    }
    {
        /* a pick through a sphere's centre names it */
        rt_camera cam = {0};
        rt_hit hit;
        cam.from = V(0, -60, 0); cam.at = lane_want[210].c; cam.up = V(0, 0, 1); cam.fov = 1;
        ck_assert_int_eq(rt_pick(s, &cam, 101, 101, 50, 50, &hit), RT_HIT);
        ck_assert_int_eq(hit.kind, RT_KIND_SPHERE);
        for (i = 0; i < LANE_N && lane_want[i].object != hit.object; i++) {}
        ck_assert_uint_lt(i, LANE_N);
        ck_assert_float_eq_tol(v_len(v_sub(hit.point, lane_want[i].c)), lane_want[i].r, 1e-4f);
    }
    /* moved spheres, refitted, then rebuilt */
    for (i = 0; i < LANE_N; i += 3) {
        lane_want[i].c = v_add(lane_want[i].c, test_rand_point(&g, 1.0f));
        lane_want[i].r *= 1.5f;
        ck_assert_int_eq(rt_scene_update_sphere(s, lane_want[i].object, lane_want[i].c, lane_want[i].r), RT_OK);
    }
    lanes_as_added(s);
    ck_assert_int_eq(rt_scene_refit(s), RT_OK);
    test_lanes_check(s, &sphere_checks, 6);
    ck_assert_int_eq(rt_scene_update_sphere(s, lane_want[1].object, lane_want[1].c, lane_want[1].r), RT_OK);
    test_commit_check(s, &sphere_checks, 7);
    /* compacted and moved: the lanes moved with the pool */
    c = test_compact_move_check(s, &sphere_checks, 8);
    ck_assert_ptr_null(s->sphere_stage);
    for (i = 1; i < LANE_N; i += 5) {
        lane_want[i].c = v_sub(lane_want[i].c, V(0.5f, 0.25f, 0));
        ck_assert_int_eq(rt_scene_update_sphere(c, lane_want[i].object, lane_want[i].c, lane_want[i].r), RT_OK);
    }
    ck_assert_int_eq(rt_scene_refit(c), RT_OK);
    test_lanes_check(c, &sphere_checks, 9);
}
END_TEST

/* The spheres' object ids and materials after commit: a field the
 * spheres follow by the rule (consecutive ids, one material) costs no
 * bytes, one they break costs an int32 a sphere (scene_layout.h,
 * sphere_ids); hits name the object and material as added either way.
 * Four scenes of a row of spheres: by the rule, a plane's id among them,
 * three materials, both. */
START_TEST(sphere_ids_only_for_what_breaks_the_rule)
{
    enum { N = 37 };
    size_t bytes[4];
    int variant;
    for (variant = 0; variant < 4; variant++) {
        int plane_among = variant & 1, materials = variant & 2 ? 3 : 1;
        rt_scene *s = test_scene(2 * N);
        rt_material mat = test_matte(0.5f);
        int32_t obj[N], mid[N], m0 = -1;
        rt_capacity used;
        int k, i;
        for (k = 0; k < materials; k++) {
            int32_t m = rt_scene_add_material(s, &mat);
            if (k == 0) m0 = m;
        }
        for (i = 0; i < N; i++) {
            if (plane_among && i == N / 2) ck_assert_int_ge(rt_scene_add_plane(s, V(0, -50, 0), V(0, 1, 0), m0), 0);
            mid[i] = m0 + i % materials;
            obj[i] = rt_scene_add_sphere(s, V(3.0f * (float)i, 0, 0), 1.0f, mid[i], 0);
            ck_assert_int_ge(obj[i], 0);
        }
        ck_assert_int_eq(rt_scene_commit(s), RT_OK);
        ck_assert_int_eq(sphere_ids_of(s)->objects_at != NO_REF, plane_among);
        ck_assert_int_eq(sphere_ids_of(s)->materials_at != NO_REF, materials > 1);
        for (i = 0; i < N; i++) {
            rt_ray ray;
            rt_hit hit;
            ray.origin = V(3.0f * (float)i, 0, 10);
            ray.dir = V(0, 0, -1);
            ck_assert_int_eq(rt_intersect(s, &ray, 0.0f, INFINITY, &hit), RT_HIT);
            ck_assert_int_eq(hit.object, obj[i]);
            ck_assert_int_eq(hit.material, mid[i]);
            ck_assert_int_eq(hit.kind, RT_KIND_SPHERE);
        }
        ck_assert_int_eq(rt_scene_counts(s, &used, &bytes[variant]), RT_OK);
        /* the plane's record aside, an array costs (N + 3) / 4 pool units */
        if (plane_among) bytes[variant] -= sizeof(prim_plane);
        bytes[variant] -= (size_t)(materials - 1) * sizeof(rt_material);
    }
    ck_assert_uint_eq(bytes[1] - bytes[0], (N + 3) / 4 * sizeof(pool_unit));
    ck_assert_uint_eq(bytes[2] - bytes[0], (N + 3) / 4 * sizeof(pool_unit));
    ck_assert_uint_eq(bytes[3] - bytes[0], 2 * ((N + 3) / 4) * sizeof(pool_unit));
}
END_TEST

static Suite *sphere4_suite(void)
{
    Suite *s = suite_create("sphere4");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, blocks_match_the_one_sphere_test);
    tcase_add_test(tc, bvh_with_sphere_blocks_matches_brute_force);
    tcase_add_test(tc, sphere_lanes_hold_the_spheres_as_added);
    tcase_add_test(tc, sphere_ids_only_for_what_breaks_the_rule);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(sphere4_suite)
