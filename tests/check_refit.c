/* check_refit.c -- moving geometry after commit (src/update.c,
 * src/refit.c).  Checked here:
 *  - a refit of geometry that did not move gives the tree it had, byte
 *    for byte (the scene's wide nodes and leaf blocks, the meshes' heap);
 *  - after random moves of spheres and of a mesh's vertices, rt_intersect
 *    on the refitted scene finds the same t, to the bit, as a scene
 *    built from scratch with the moved geometry, and both agree with a
 *    brute-force double-precision test of every sphere and triangle;
 *  - a rebuild (rt_scene_commit after updates) gives exactly the fresh
 *    scene's tree;
 *  - between an update and the refit, renders and queries are refused;
 *    bad updates are refused and change nothing. */
#include "check_util.h"
#include "internal.h"      /* static library only (Makefile: PUBLIC_TESTS) */

#define BIG (1u << 23)
static unsigned char block_a[BIG], block_b[BIG], snapshot[BIG];

#define GRID 40            /* mesh: GRID x GRID quads */
#define NV ((GRID + 1) * (GRID + 1))
#define NT (2 * GRID * GRID)
#define NS 3000
#define NCONE 40

static float pos[3 * NV];
static uint32_t idx[3 * NT];
static rt_vec3 centre[NS];
static float radius[NS];

static void make_geometry(uint32_t seed)
{
    uint32_t g = seed;
    int i, j, k = 0;
    for (i = 0; i <= GRID; i++)
        for (j = 0; j <= GRID; j++, k++) {
            pos[3 * k] = (float)i / GRID * 4.0f - 2.0f;
            pos[3 * k + 1] = (float)j / GRID * 4.0f - 2.0f;
            pos[3 * k + 2] = 0.2f * sinf((float)i * 0.4f) * cosf((float)j * 0.3f);
        }
    for (k = 0, i = 0; i < GRID; i++)
        for (j = 0; j < GRID; j++) {
            uint32_t a = (uint32_t)(i * (GRID + 1) + j), b = a + GRID + 1;
            idx[k++] = a; idx[k++] = b; idx[k++] = b + 1;
            idx[k++] = a; idx[k++] = b + 1; idx[k++] = a + 1;
        }
    for (i = 0; i < NS; i++) {
        centre[i] = test_rand_point(&g, 4.0f);
        radius[i] = 0.02f + 0.05f * (float)test_urand(&g);
    }
}

/* Spheres, the mesh, and fixed cones and triangles mixed into the same
 * leaves.  Object ids: spheres 0..NS-1, then the mesh, cones, triangles. */
static rt_scene *build(unsigned char *mem, int32_t *mesh_id)
{
    rt_capacity cap = {0};
    rt_scene *s;
    rt_material m;
    int32_t mat, i;
    uint32_t g = 777u;
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.lights = 1; cap.spheres = NS; cap.cones = NCONE; cap.triangles = 200;
    cap.meshes = 1; cap.mesh_vertices = NV; cap.mesh_triangles = NT;
    ck_assert_uint_le(rt_scene_bytes(&cap), BIG);
    memset(mem, 0, BIG);
    ck_assert_int_eq(rt_scene_init(mem, BIG, &cap, &s), RT_OK);
    rt_material_default(&m);
    mat = rt_scene_add_material(s, &m);
    for (i = 0; i < NS; i++) ck_assert_int_eq(rt_scene_add_sphere(s, centre[i], radius[i], mat, 0), i);
    *mesh_id = rt_scene_add_mesh(s, pos, NV, NULL, NULL, idx, NT, mat, NULL, NULL);
    ck_assert_int_ge(*mesh_id, 0);
    for (i = 0; i < NCONE; i++) {
        rt_vec3 a = test_rand_point(&g, 4.0f), b = test_rand_point(&g, 4.0f);
        ck_assert_int_ge(rt_scene_add_cone(s, a, 0.03f, b, 0.01f, mat, 0), 0);
    }
    for (i = 0; i < 200; i++) {
        rt_vec3 v[3];
        v[0] = test_rand_point(&g, 4.0f);
        v[1] = V(v[0].x + 0.1f, v[0].y, v[0].z + 0.02f);
        v[2] = V(v[0].x, v[0].y + 0.1f, v[0].z - 0.03f);
        ck_assert_int_ge(rt_scene_add_triangle(s, v, NULL, mat), 0);
    }
    rt_scene_add_point_light(s, V(5, 5, 8), V(1, 1, 1), RT_FALLOFF_NONE);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

static void expect_same_tree(const rt_scene *a, const rt_scene *b)
{
    ck_assert_uint_gt(a->wide_count, 10);
    ck_assert_uint_eq(a->wide_count, b->wide_count);
    ck_assert_uint_eq(a->pool_used, b->pool_used);
    ck_assert_uint_eq(a->mesh_heap_used, b->mesh_heap_used);
    ck_assert_int_eq(memcmp(a->wide, b->wide, a->wide_count * sizeof(wide_node)), 0);
    ck_assert_int_eq(memcmp(a->refs, b->refs, a->ref_count * sizeof(uint32_t)), 0);
    ck_assert_int_eq(memcmp(a->pool, b->pool, a->pool_used * sizeof(pool_unit)), 0);
    ck_assert_int_eq(memcmp(a->mesh_heap, b->mesh_heap, a->mesh_heap_used), 0);
    ck_assert_int_eq(memcmp(&a->meshes[0].box, &b->meshes[0].box, sizeof(bvh_box)), 0);
    ck_assert(a->scale == b->scale);
}

/* Moves every sphere and every mesh vertex a little, at random. */
static void move_geometry(uint32_t *g)
{
    int i;
    for (i = 0; i < NS; i++) {
        /* sequenced, z first: the order GCC took (check_util.h) */
        double dz = test_urand(g);
        double dy = test_urand(g);
        double dx = test_urand(g);
        centre[i] = V(centre[i].x + (float)(dx - 0.5) * 0.6f, centre[i].y + (float)(dy - 0.5) * 0.6f,
                      centre[i].z + (float)(dz - 0.5) * 0.6f);
        radius[i] *= 0.5f + (float)test_urand(g);
    }
    for (i = 0; i < 3 * NV; i++) pos[i] += (float)(test_urand(g) - 0.5) * 0.05f;
}

static void apply_updates(rt_scene *s, int32_t mesh_id)
{
    int i;
    for (i = 0; i < NS; i++) ck_assert_int_eq(rt_scene_update_sphere(s, i, centre[i], radius[i]), RT_OK);
    ck_assert_int_eq(rt_scene_update_mesh(s, mesh_id, pos, NV), RT_OK);
}

/* Nearest sphere or mesh triangle in double; cones and triangles are
 * left out, so rays are aimed where they are not (z below -2.1). */
static double brute(const rt_ray *r)
{
    double best = INFINITY, o[3] = {r->origin.x, r->origin.y, r->origin.z}, d[3] = {r->dir.x, r->dir.y, r->dir.z};
    int i;
    for (i = 0; i < NS; i++) {
        double oc[3] = {o[0] - centre[i].x, o[1] - centre[i].y, o[2] - centre[i].z};
        double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], b = oc[0] * d[0] + oc[1] * d[1] + oc[2] * d[2];
        double c = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - (double)radius[i] * radius[i], disc = b * b - a * c;
        if (disc >= 0) {
            double t0 = (-b - sqrt(disc)) / a, t1 = (-b + sqrt(disc)) / a;
            double t = t0 > 0 ? t0 : t1;
            if (t > 0 && t < best) best = t;
        }
    }
    for (i = 0; i < NT; i++) {   /* Moller-Trumbore in double */
        const float *p0 = pos + 3 * idx[3 * i], *p1 = pos + 3 * idx[3 * i + 1], *p2 = pos + 3 * idx[3 * i + 2];
        double e1[3], e2[3], pv[3], tv[3], qv[3], det, u, v, t;
        int k;
        for (k = 0; k < 3; k++) { e1[k] = p1[k] - p0[k]; e2[k] = p2[k] - p0[k]; tv[k] = o[k] - p0[k]; }
        pv[0] = d[1] * e2[2] - d[2] * e2[1]; pv[1] = d[2] * e2[0] - d[0] * e2[2]; pv[2] = d[0] * e2[1] - d[1] * e2[0];
        det = e1[0] * pv[0] + e1[1] * pv[1] + e1[2] * pv[2];
        if (fabs(det) < 1e-18) continue;
        u = (tv[0] * pv[0] + tv[1] * pv[1] + tv[2] * pv[2]) / det;
        qv[0] = tv[1] * e1[2] - tv[2] * e1[1]; qv[1] = tv[2] * e1[0] - tv[0] * e1[2]; qv[2] = tv[0] * e1[1] - tv[1] * e1[0];
        v = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) / det;
        t = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) / det;
        if (u >= 0 && v >= 0 && u + v <= 1 && t > 0 && t < best) best = t;
    }
    return best;
}

START_TEST(refit_without_motion_keeps_the_tree)
{
    int32_t mesh_a, mesh_b;
    rt_scene *a, *b;
    make_geometry(1u);
    a = build(block_a, &mesh_a);
    b = build(block_b, &mesh_b);
    apply_updates(b, mesh_b);            /* the same values again */
    ck_assert_int_eq(rt_scene_refit(b), RT_OK);
    expect_same_tree(a, b);
}
END_TEST

START_TEST(refit_hits_as_rebuild_and_brute_force)
{
    int32_t mesh_a, mesh_b, i, round;
    uint32_t g = 2024u;
    rt_scene *a, *b;
    make_geometry(2u);
    a = build(block_a, &mesh_a);
    for (round = 0; round < 3; round++) {
        int hits = 0;
        move_geometry(&g);
        apply_updates(a, mesh_a);
        ck_assert_int_eq(rt_scene_refit(a), RT_OK);
        b = build(block_b, &mesh_b);     /* the moved geometry from scratch */
        for (i = 0; i < 4000; i++) {
            rt_ray r;
            rt_hit ha, hb;
            int sa, sb;
            double t, oy, ox, dy, dx;
            /* From above, down through the mesh and the spheres (the fixed
             * cones and triangles lie above z = -2.1 too, so aim the
             * brute-force rays at the part without them: below).  The
             * draws sequenced in the order GCC took (check_util.h). */
            oy = test_urand(&g);
            ox = test_urand(&g);
            dy = test_urand(&g);
            dx = test_urand(&g);
            r.origin = V((float)(ox * 4 - 2), (float)(oy * 4 - 2), 3.0f);
            r.dir = V((float)(dx - 0.5) * 0.3f, (float)(dy - 0.5) * 0.3f, -1.0f);
            sa = rt_intersect(a, &r, 0.0f, INFINITY, &ha);
            sb = rt_intersect(b, &r, 0.0f, INFINITY, &hb);
            ck_assert_int_eq(sa, sb);
            if (sa == RT_HIT) {
                ck_assert(memcmp(&ha.t, &hb.t, sizeof ha.t) == 0);
                hits++;
            }
            /* Brute force, on rays the fixed primitives cannot reach. */
            r.origin.z = -2.5f;
            r.dir.z = 1.0f;
            sa = rt_intersect(a, &r, 0.0f, 0.35f, &ha);
            t = brute(&r);
            if (t < 0.35 * (1 - 1e-5) || t > 0.35 * (1 + 1e-5)) {
                ck_assert_int_eq(sa, t < 0.35 ? RT_HIT : RT_MISS);
                if (sa == RT_HIT) ck_assert(fabs(ha.t - t) <= 1e-4 * (1 + t));
            }
        }
        ck_assert_int_gt(hits, 1000);
    }
}
END_TEST

START_TEST(rebuild_after_updates_is_a_fresh_tree)
{
    int32_t mesh_a, mesh_b;
    uint32_t g = 99u;
    rt_scene *a, *b;
    make_geometry(3u);
    a = build(block_a, &mesh_a);
    move_geometry(&g);
    apply_updates(a, mesh_a);
    ck_assert_int_eq(rt_scene_commit(a), RT_OK);
    b = build(block_b, &mesh_b);
    expect_same_tree(a, b);
}
END_TEST

START_TEST(stale_scene_is_refused_until_refit)
{
    int32_t mesh_a;
    rt_scene *a;
    /* Outside everything else (the random primitives fill a cube of side
     * 4 round the origin), so only the moved sphere can be hit. */
    rt_ray r = {{10, 10, 13}, {0, 0, -1}};
    rt_hit h;
    static float px[8 * 8 * 3];
    rt_image img = {8, 8, px};
    rt_camera cam = {{0, -6, 3}, {0, 0, 0}, {0, 0, 1}, 40.0f, 0.0f, 0.0f, 0.0f, 0.0f, RT_CAMERA_PINHOLE};
    rt_settings st;
    char msg[200];
    make_geometry(4u);
    a = build(block_a, &mesh_a);
    rt_settings_default(&st);
    ck_assert_int_eq(rt_intersect(a, &r, 0, INFINITY, &h), RT_MISS);
    ck_assert_int_eq(rt_scene_update_sphere(a, 5, V(10, 10, 10), 0.5f), RT_OK);
    ck_assert_int_eq(rt_intersect(a, &r, 0, INFINITY, &h), RT_ERR_NOT_COMMITTED);
    ck_assert_int_eq(rt_occluded(a, &r, 0, INFINITY), RT_ERR_NOT_COMMITTED);
    ck_assert_int_eq(rt_render_check(a, &cam, &st, &img, msg, sizeof msg), RT_ERR_NOT_COMMITTED);
    ck_assert_ptr_nonnull(strstr(msg, "rt_scene_refit"));
    ck_assert_int_eq(rt_scene_refit(a), RT_OK);
    ck_assert_int_eq(rt_intersect(a, &r, 0, INFINITY, &h), RT_HIT);
    ck_assert_int_eq(h.object, 5);
    ck_assert(fabsf(h.t - 2.5f) < 1e-5f);
    ck_assert_int_eq(rt_render(a, &cam, &st, &img, NULL), RT_OK);
}
END_TEST

START_TEST(bad_updates_change_nothing)
{
    int32_t mesh_a;
    rt_scene *a, *fresh;
    rt_capacity cap = {0};
    static float bad[3 * NV];
    make_geometry(5u);
    a = build(block_a, &mesh_a);
    memcpy(snapshot, block_a, BIG);
    ck_assert_int_eq(rt_scene_update_sphere(a, NS + 5000, V(0, 0, 0), 1.0f), RT_ERR_BAD_ID);
    ck_assert_int_eq(rt_scene_update_sphere(a, mesh_a, V(0, 0, 0), 1.0f), RT_ERR_BAD_ID);
    ck_assert_int_eq(rt_scene_update_sphere(a, 3, V(NAN, 0, 0), 1.0f), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_update_sphere(a, 3, V(0, 0, 0), 0.0f), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_update_mesh(a, 3, pos, NV), RT_ERR_BAD_ID);
    ck_assert_int_eq(rt_scene_update_mesh(a, mesh_a, NULL, NV), RT_ERR_INVALID_ARG);
    memcpy(bad, pos, sizeof bad);
    bad[3 * NV - 1] = INFINITY;
    ck_assert_int_eq(rt_scene_update_mesh(a, mesh_a, bad, NV), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_update_mesh(a, mesh_a, pos, NV - 1), RT_ERR_INVALID_ARG);
    /* Everything but the last-error text is as it was. */
    ck_assert_int_eq(memcmp(snapshot, block_a, offsetof(struct rt_scene, error)), 0);
    ck_assert_int_eq(memcmp(snapshot + sizeof(struct rt_scene), block_a + sizeof(struct rt_scene),
                            BIG - sizeof(struct rt_scene)), 0);
    /* Before commit there is nothing to update. */
    memset(&cap, 0, sizeof cap);
    cap.spheres = 1; cap.materials = 1;
    ck_assert_int_eq(rt_scene_init(block_b, BIG, &cap, &fresh), RT_OK);
    ck_assert_int_eq(rt_scene_update_sphere(fresh, 0, V(0, 0, 0), 1.0f), RT_ERR_NOT_COMMITTED);
    ck_assert_int_eq(rt_scene_refit(fresh), RT_ERR_NOT_COMMITTED);
}
END_TEST

static Suite *refit_suite(void)
{
    Suite *s = suite_create("refit");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, refit_without_motion_keeps_the_tree);
    tcase_add_test(tc, refit_hits_as_rebuild_and_brute_force);
    tcase_add_test(tc, rebuild_after_updates_is_a_fresh_tree);
    tcase_add_test(tc, stale_scene_is_refused_until_refit);
    tcase_add_test(tc, bad_updates_change_nothing);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(refit_suite)
