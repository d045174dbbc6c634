/* check_triangle4.c -- the four-lane triangle leaf test (src/triangle4.c)
 * against the one-triangle watertight test taken triangle by triangle,
 * against a double-precision Moeller-Trumbore reference, and the BVH with
 * triangle blocks against a brute-force loop over every triangle.  Uses
 * src/internal.h (static library only). */
#include "check_util.h"
#include "internal.h"

/* Sequential reference: every triangle in lane order, tmax shrinking. */
static int seq_closest(const rt_scene *s, const uint32_t *idx, int n, const ray_ctx *r,
                       float tmin, float tmax, hit_rec *h)
{
    int i, found = 0;
    for (i = 0; i < n; i++) {
        hit_rec tmp;
        prim_triangle t = triangle_get(s, idx[i]);
        if (rti_triangle_intersect(&t, r, tmin, tmax, &tmp)) {
            tmp.ref = REF_MAKE(RT_KIND_TRIANGLE, idx[i]);
            *h = tmp; tmax = tmp.t; found = 1;
        }
    }
    return found;
}

/* Moeller-Trumbore in double: 1 and t if the ray meets the triangle. */
static int ref_hit(const prim_triangle *p, rt_vec3 o, rt_vec3 d, double *t)
{
    double e1[3] = {(double)p->v1.x - p->v0.x, (double)p->v1.y - p->v0.y, (double)p->v1.z - p->v0.z};
    double e2[3] = {(double)p->v2.x - p->v0.x, (double)p->v2.y - p->v0.y, (double)p->v2.z - p->v0.z};
    double pv[3] = {d.y * e2[2] - d.z * e2[1], d.z * e2[0] - d.x * e2[2], d.x * e2[1] - d.y * e2[0]};
    double det = e1[0] * pv[0] + e1[1] * pv[1] + e1[2] * pv[2], tv[3], qv[3], u, v;
    if (fabs(det) < 1e-12) return 0;
    tv[0] = (double)o.x - p->v0.x; tv[1] = (double)o.y - p->v0.y; tv[2] = (double)o.z - p->v0.z;
    u = (tv[0] * pv[0] + tv[1] * pv[1] + tv[2] * pv[2]) / det;
    qv[0] = tv[1] * e1[2] - tv[2] * e1[1]; qv[1] = tv[2] * e1[0] - tv[0] * e1[2]; qv[2] = tv[0] * e1[1] - tv[1] * e1[0];
    v = (d.x * qv[0] + d.y * qv[1] + d.z * qv[2]) / det;
    if (u < 0 || v < 0 || u + v > 1) return 0;
    *t = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) / det;
    return *t > 0;
}

/* A block as the pool holds it: 16-byte aligned, which the SIMD loads
 * (_mm_load_ps) need.  On the stack a block gets only float alignment
 * (clang's code faults on it), so the tests take theirs from malloc,
 * aligned for any type. */
static tri4_block *new_tri4(void)
{
    tri4_block *b = malloc(sizeof *b);
    ck_assert_ptr_nonnull(b);
    ck_assert_uint_eq((uintptr_t)b % 16, 0);
    return b;
}

static void add_tri(rt_scene *s, rt_vec3 a, rt_vec3 b, rt_vec3 c, int32_t m)
{
    rt_vec3 v[3];
    v[0] = a; v[1] = b; v[2] = c;
    ck_assert_int_ge(rt_scene_add_triangle(s, v, NULL, m), 0);
}

START_TEST(blocks_match_the_one_triangle_test)
{
    rt_scene *s = test_scene(64);
    rt_material mat = test_matte(0.5f);
    int32_t m = rt_scene_add_material(s, &mat);
    uint32_t g = 12345u, idx[4];
    int i, trial, hits = 0, checked = 0;
    tri4_block *b = new_tri4();
    for (i = 0; i < 64; i++) {
        rt_vec3 c = test_rand_point(&g, 4.0f);
        add_tri(s, c, v_add(c, test_rand_point(&g, 2.0f)), v_add(c, test_rand_point(&g, 2.0f)), m);
    }
    for (trial = 0; trial < 20000; trial++) {
        ray_ctx r;
        hit_rec h1, h2;
        int n = 1 + trial % 4, f1, f2;
        float tmax = trial % 3 ? INFINITY : (float)(test_urand(&g) * 8.0);
        rt_vec3 o = test_rand_point(&g, 12.0f), d;
        for (i = 0; i < n; i++) idx[i] = (uint32_t)(test_urand(&g) * 64) % 64;
        /* aim at one triangle's interior or near its edges */
        {
            const prim_triangle tv = triangle_get(s, idx[0]), *t = &tv;
            double wu = test_urand(&g) * 1.2 - 0.1, wv = test_urand(&g) * (1.2 - wu) - 0.1;
            rt_vec3 p = v_add(v_scale(t->v0, (float)(1 - wu - wv)),
                              v_add(v_scale(t->v1, (float)wu), v_scale(t->v2, (float)wv)));
            d = v_sub(p, o);
        }
        rti_tri4_fill(b, s, idx, n);
        ray_ctx_init(&r, o, d);
        f1 = rti_tri4_closest(b, s, &r, 0.0f, tmax, &h1);
        f2 = seq_closest(s, idx, n, &r, 0.0f, tmax, &h2);
        ck_assert_int_eq(f1, f2);
        ck_assert_int_eq(rti_tri4_any(b, s, &r, 0.0f, tmax), f2);
        if (!f1) continue;
        hits++;
        /* bit-identical to the one-triangle test: same IEEE operations */
        ck_assert_uint_eq(h1.ref, h2.ref);
        ck_assert(memcmp(&h1.t, &h2.t, sizeof h1.t) == 0);
        ck_assert(memcmp(&h1.u, &h2.u, sizeof h1.u) == 0);
        ck_assert(memcmp(&h1.v, &h2.v, sizeof h1.v) == 0);
        {
            double tr;
            const prim_triangle tv = triangle_get(s, REF_INDEX(h1.ref)), *t = &tv;
            if (ref_hit(t, o, d, &tr) && h1.u > 1e-3f && h1.v > 1e-3f && h1.u + h1.v < 0.999f) {
                ck_assert_msg(fabs(tr - h1.t) <= 1e-3 * fabs(tr) + 1e-6, "t %g vs double %g", (double)h1.t, tr);
                checked++;
            }
        }
    }
    ck_assert_int_gt(hits, 5000);
    ck_assert_int_gt(checked, 2000);
    free(b);
}
END_TEST

/* A fan on the integer lattice: rays through its vertices and shared edges
 * make edge functions exactly zero, the lanes the SSE path hands to the
 * double-precision fallback.  Every ray inside the fan must hit it. */
START_TEST(shared_edges_and_vertices_take_the_exact_path)
{
    rt_scene *s = test_scene(16);
    rt_material mat = test_matte(0.5f);
    int32_t m = rt_scene_add_material(s, &mat);
    uint32_t idx[4] = {0, 1, 2, 3};
    tri4_block *b = new_tri4();
    int x, y, misses = 0, rays = 0;
    add_tri(s, V(0, 0, 0), V(4, 0, 0), V(4, 4, 0), m);
    add_tri(s, V(0, 0, 0), V(4, 4, 0), V(0, 4, 0), m);
    add_tri(s, V(0, 0, 0), V(0, 4, 0), V(-4, 4, 0), m);
    add_tri(s, V(0, 0, 0), V(-4, 4, 0), V(-4, 0, 0), m);
    rti_tri4_fill(b, s, idx, 4);
    for (y = 0; y <= 16; y++)
        for (x = -16; x <= 16; x++) {
            ray_ctx r;
            hit_rec h1, h2;
            rt_vec3 o = V(0.37f, -0.21f, 5.0f), p = V((float)x / 4.0f, (float)y / 4.0f, 0.0f);
            int f1, f2;
            ray_ctx_init(&r, o, v_sub(p, o));
            f1 = rti_tri4_closest(b, s, &r, 0.0f, INFINITY, &h1);
            f2 = seq_closest(s, idx, 4, &r, 0.0f, INFINITY, &h2);
            ck_assert_int_eq(f1, f2);
            ck_assert_int_eq(rti_tri4_any(b, s, &r, 0.0f, INFINITY), f2);
            if (f1) {
                ck_assert_uint_eq(h1.ref, h2.ref);
                ck_assert(memcmp(&h1.t, &h2.t, sizeof h1.t) == 0);
            }
            rays++;                     /* all on or inside the fan's rectangle */
            misses += !f1;
        }
    free(b);
    ck_assert_int_gt(rays, 500);
    ck_assert_msg(misses == 0, "%d of %d rays slipped through the fan", misses, rays);
}
END_TEST

/* Whole scenes: the BVH with triangle blocks against a brute-force loop
 * over every triangle (no tree), on random rays. */
START_TEST(bvh_with_blocks_matches_brute_force)
{
    rt_scene *s = test_scene(2000);
    rt_material mat = test_matte(0.5f);
    int32_t m = rt_scene_add_material(s, &mat);
    uint32_t g = 777u, i;
    int trial, hits = 0;
    for (i = 0; i < 2000; i++) {
        rt_vec3 c = test_rand_point(&g, 10.0f);
        add_tri(s, c, v_add(c, test_rand_point(&g, 0.8f)), v_add(c, test_rand_point(&g, 0.8f)), m);
    }
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_uint_gt(s->pool_used, 0);
    for (trial = 0; trial < 4000; trial++) {
        rt_ray ray;
        rt_hit hit;
        ray_ctx r;
        hit_rec best;
        float tmax = INFINITY;
        int found = 0, e;
        ray.origin = test_rand_point(&g, 30.0f);
        ray.dir = v_sub(test_rand_point(&g, 8.0f), ray.origin);
        ray_ctx_init(&r, ray.origin, ray.dir);
        for (i = 0; i < s->used.triangles; i++) {
            hit_rec tmp;
            prim_triangle t = triangle_get(s, i);
            if (rti_triangle_intersect(&t, &r, 0.0f, tmax, &tmp)) {
                tmp.ref = REF_MAKE(RT_KIND_TRIANGLE, i);
                best = tmp; tmax = tmp.t; found = 1;
            }
        }
        e = rt_intersect(s, &ray, 0.0f, INFINITY, &hit);
        ck_assert_int_eq(e, found ? RT_HIT : RT_MISS);
        ck_assert_int_eq(rt_occluded(s, &ray, 0.0f, INFINITY), found ? RT_HIT : RT_MISS);
        if (!found) continue;
        hits++;
        ck_assert(memcmp(&hit.t, &best.t, sizeof hit.t) == 0);
        ck_assert_int_eq(hit.object, s->triangles[REF_INDEX(best.ref)].object);
    }
    ck_assert_int_gt(hits, 1000);
}
END_TEST

/* After commit a triangle's vertices have their only copy in a tri4
 * block lane (triangle_get, scene_layout.h): triangles in leaf blocks,
 * alone in a leaf, and beside spheres (kept four to a storage block).
 * They must read back bit for bit as added, before and after commit and
 * after a compaction and relocation, and rays must hit as a loop over
 * the test's own copies does: object, t, u, v, the geometric normal (now
 * computed at the hit) and a smooth triangle's shading normal. */
#define TLANE_N 400
static prim_triangle tlane_want[TLANE_N];
static rt_vec3 tlane_normals[TLANE_N][3];

static void tlanes_as_added(const rt_scene *s)
{
    uint32_t i;
    for (i = 0; i < TLANE_N; i++) {
        prim_triangle t = triangle_get(s, i);
        ck_assert(memcmp(&t.v0, &tlane_want[i].v0, sizeof t.v0) == 0);
        ck_assert(memcmp(&t.v1, &tlane_want[i].v1, sizeof t.v1) == 0);
        ck_assert(memcmp(&t.v2, &tlane_want[i].v2, sizeof t.v2) == 0);
        ck_assert_int_eq(t.object, tlane_want[i].object);
        ck_assert_int_eq(t.material, tlane_want[i].material);
        ck_assert_int_eq(t.normals >= 0, tlane_want[i].normals >= 0);
    }
}

static void trays_as_brute_force(const rt_scene *s, uint32_t seed)
{
    uint32_t g = seed, i;
    int trial, hits = 0, smooth = 0;
    for (trial = 0; trial < 2000; trial++) {
        rt_ray ray;
        rt_hit hit;
        ray_ctx r;
        hit_rec tmp, best;
        float tmax = INFINITY;
        int k = -1;
        ray.origin = test_rand_point(&g, 40.0f);
        ray.dir = v_sub(test_rand_point(&g, 20.0f), ray.origin);
        ray_ctx_init(&r, ray.origin, ray.dir);
        for (i = 0; i < TLANE_N; i++)
            if (rti_triangle_intersect(&tlane_want[i], &r, 0.0f, tmax, &tmp)) { tmax = tmp.t; best = tmp; k = (int)i; }
        for (i = 0; i < s->used.spheres; i++) {
            prim_sphere p = sphere_get(s, i);
            if (rti_sphere_intersect(&p, &r, 0.0f, tmax, &tmp)) { tmax = tmp.t; k = -2; }
        }
        ck_assert_int_eq(rt_intersect(s, &ray, 0.0f, INFINITY, &hit), k != -1 ? RT_HIT : RT_MISS);
        if (k == -1) continue;
        ck_assert(memcmp(&hit.t, &tmax, sizeof tmax) == 0);
        if (k >= 0) {
            rt_vec3 ng = v_norm(v_cross(v_sub(tlane_want[k].v1, tlane_want[k].v0), v_sub(tlane_want[k].v2, tlane_want[k].v0)));
            hits++;
            ck_assert_int_eq(hit.object, tlane_want[k].object);
            ck_assert_int_eq(hit.kind, RT_KIND_TRIANGLE);
            ck_assert(memcmp(&hit.u, &best.u, sizeof hit.u) == 0);
            ck_assert(memcmp(&hit.v, &best.v, sizeof hit.v) == 0);
            if (v_dot(ng, ray.dir) > 0) ng = v_neg(ng);
            ck_assert_float_eq_tol(v_dot(hit.geom_normal, ng), 1.0f, 1e-5f);
            if (tlane_want[k].normals >= 0) {
                const rt_vec3 *n = tlane_normals[k];
                rt_vec3 ns = v_norm(v_add(v_scale(v_norm(n[0]), 1 - best.u - best.v),
                                          v_add(v_scale(v_norm(n[1]), best.u), v_scale(v_norm(n[2]), best.v))));
                if (v_dot(ns, ng) < 0) ns = v_neg(ns);
                ck_assert_float_eq_tol(v_dot(hit.normal, ns), 1.0f, 1e-4f);
                smooth++;
            }
        }
    }
    ck_assert_int_gt(hits, 200);
    ck_assert_int_gt(smooth, 20);
}

static const test_lane_checks triangle_checks = {tlanes_as_added, trays_as_brute_force};

START_TEST(triangle_lanes_hold_the_triangles_as_added)
{
    rt_capacity cap;
    rt_scene *s;
    uint32_t g = 4711u, i;
    int32_t m;
    memset(&cap, 0, sizeof cap);
    cap.materials = 2; cap.triangles = TLANE_N; cap.normals = TLANE_N; cap.spheres = 30;
    s = test_lane_scene(&cap, &m);
    for (i = 0; i < TLANE_N; i++) {
        prim_triangle *t = &tlane_want[i];
        rt_vec3 v[3], c0 = i < 300 ? test_rand_point(&g, 10.0f) : i < 330 ? v_scale(test_rand_point(&g, 2.0f), 25.0f)
                                                               : v_add(V(0, 0, 14), test_rand_point(&g, 5.0f));
        v[0] = c0; v[1] = v_add(c0, test_rand_point(&g, 2.0f)); v[2] = v_add(c0, test_rand_point(&g, 2.0f));
        t->v0 = v[0]; t->v1 = v[1]; t->v2 = v[2];
        t->material = (int32_t)(i % 2) * (m + 1);
        t->normals = i % 3 == 0 ? 0 : -1;
        if (i % 3 == 0) {
            int k;
            for (k = 0; k < 3; k++) tlane_normals[i][k] = v_add(V(0, 0, 1), test_rand_point(&g, 1.0f));
        }
        t->object = rt_scene_add_triangle(s, v, i % 3 == 0 ? tlane_normals[i] : NULL, t->material);
        ck_assert_int_ge(t->object, 0);
        if (i % 14 == 0 && i >= 330)
            ck_assert_int_ge(rt_scene_add_sphere(s, v_add(c0, test_rand_point(&g, 1.0f)), 0.4f, m, 0), 0);
    }
    tlanes_as_added(s);
    test_commit_check(s, &triangle_checks, 11);
    {
        uint32_t j;
        for (i = 0; i < TLANE_N; i++) {
            const tri4_block *b = (const tri4_block *)(const void *)&s->pool[s->triangles[i].at >> 2];
            ck_assert_uint_lt(s->triangles[i].at >> 2, s->pool_used);
            ck_assert_uint_eq(b->tri[s->triangles[i].at & 3], i);
            for (j = 0; j < i; j++) ck_assert_uint_ne(s->triangles[i].at, s->triangles[j].at);
        }
    }
    {
        /* a pick at a lone triangle's centroid names it (nothing else is near it) */
        rt_camera cam = {0};
        rt_hit hit;
        const prim_triangle *t = &tlane_want[310];
        rt_vec3 at = v_scale(v_add(t->v0, v_add(t->v1, t->v2)), 1.0f / 3.0f);
        cam.from = v_add(at, v_scale(v_norm(v_cross(v_sub(t->v1, t->v0), v_sub(t->v2, t->v0))), 3.0f));
        cam.at = at; cam.up = fabsf(cam.from.z - at.z) > 2.9f ? V(1, 0, 0) : V(0, 0, 1); cam.fov = 1;
        ck_assert_int_eq(rt_pick(s, &cam, 101, 101, 50, 50, &hit), RT_HIT);
        ck_assert_int_eq(hit.object, t->object);
    }
    /* a rebuild reads the commit copies again */
    s->committed = 2;
    test_commit_check(s, &triangle_checks, 12);
    test_compact_move_check(s, &triangle_checks, 13);
    ck_assert_ptr_null(s->triangle_stage);
}
END_TEST

static Suite *triangle4_suite(void)
{
    Suite *s = suite_create("triangle4");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, blocks_match_the_one_triangle_test);
    tcase_add_test(tc, shared_edges_and_vertices_take_the_exact_path);
    tcase_add_test(tc, bvh_with_blocks_matches_brute_force);
    tcase_add_test(tc, triangle_lanes_hold_the_triangles_as_added);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(triangle4_suite)
