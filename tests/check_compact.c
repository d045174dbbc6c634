/* check_compact.c -- rt_scene_compact and rt_scene_relocate: a committed
 * scene of every kind, compacted and moved to blocks of every alignment,
 * answers every ray and renders every pixel as the same scene left
 * whole; it takes far fewer bytes; updates and refits still work and
 * agree with the whole scene's; a rebuild, and misuse, are refused and
 * change nothing. */
#include <stdlib.h>
#include "check_util.h"

#define N_RAYS 3000

/* Spheres (leaf blocks and single), triangles, a plane, a cone, a
 * polygon, a mesh and two instances of it: random but the same each call. */
static rt_scene *build(void *mem, size_t *bytes_out, rt_capacity *cap_out)
{
    static float pos[3 * 100];
    static uint32_t idx[3 * 162];
    rt_capacity cap;
    rt_scene *s;
    rt_material m = test_matte(0.7f);
    uint32_t g = 7, i, j;
    int32_t mat, mesh;
    size_t bytes;
    float xf[12] = {0.5f, 0, 0, 3, 0, 0.5f, 0, -2, 0, 0, 0.5f, 1};
    const rt_vec3 poly[5] = {{-1, 4, 0}, {1, 4, 0}, {1.5f, 4, 1}, {0, 4, 2}, {-1.5f, 4, 1}};
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.lights = 2; cap.spheres = 900; cap.triangles = 600; cap.planes = 1; cap.cones = 1;
    cap.meshes = 1; cap.mesh_vertices = 100; cap.mesh_triangles = 162;
    cap.instances = 2;
    ck_assert_int_eq(rt_polygon_capacity(poly, 5, &cap), RT_OK);
    bytes = rt_scene_bytes(&cap);
    ck_assert_uint_gt(bytes, 0);
    if (!mem) { *bytes_out = bytes; *cap_out = cap; return NULL; }
    ck_assert_int_eq(rt_scene_init(mem, bytes, &cap, &s), RT_OK);
    mat = rt_scene_add_material(s, &m);
    rt_scene_add_point_light(s, V(4, 5, 6), V(1, 1, 1), RT_FALLOFF_NONE);
    rt_scene_add_point_light(s, V(-5, 3, 2), V(0.5f, 0.5f, 0.5f), RT_FALLOFF_NONE);
    for (i = 0; i < 900; i++) ck_assert_int_ge(rt_scene_add_sphere(s, test_rand_point(&g, 6), 0.1f, mat, 0), 0);
    for (i = 0; i < 600; i++) {
        rt_vec3 c = test_rand_point(&g, 6), v[3];
        v[0] = c; v[1] = V(c.x + 0.3f, c.y, c.z + 0.1f); v[2] = V(c.x, c.y + 0.3f, c.z - 0.1f);
        ck_assert_int_ge(rt_scene_add_triangle(s, v, NULL, mat), 0);
    }
    ck_assert_int_ge(rt_scene_add_plane(s, V(0, 0, -4), V(0, 0, 1), mat), 0);
    ck_assert_int_ge(rt_scene_add_cone(s, V(-2, -2, -3), 0.5f, V(2, 2, 3), 0.1f, mat, 0), 0);
    ck_assert_int_ge(rt_scene_add_polygon(s, poly, 5, mat), 0);
    for (i = 0; i < 10; i++)
        for (j = 0; j < 10; j++) {
            float *p = &pos[3 * (10 * i + j)];
            p[0] = (float)i * 0.2f; p[1] = (float)j * 0.2f; p[2] = 0.1f * (float)((i * j) % 3);
        }
    for (i = 0, j = 0; i < 9; i++) {
        uint32_t k;
        for (k = 0; k < 9; k++) {
            uint32_t a = 10 * i + k;
            idx[j++] = a; idx[j++] = a + 10; idx[j++] = a + 11;
            idx[j++] = a; idx[j++] = a + 11; idx[j++] = a + 1;
        }
    }
    mesh = rt_scene_add_mesh(s, pos, 100, NULL, NULL, idx, 162, mat, NULL, NULL);
    ck_assert_int_ge(mesh, 0);
    ck_assert_int_ge(rt_scene_add_instance(s, mesh, xf, -1), 0);
    xf[3] = -3;
    ck_assert_int_ge(rt_scene_add_instance(s, mesh, xf, -1), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    *bytes_out = bytes;
    *cap_out = cap;
    return s;
}

static void rays(rt_hit *hits, int *occ, const rt_scene *s)
{
    uint32_t g = 99;
    int i;
    for (i = 0; i < N_RAYS; i++) {
        rt_ray r;
        r.origin = test_rand_point(&g, 14);
        r.dir = test_rand_point(&g, 4);
        r.dir = V(r.dir.x - r.origin.x, r.dir.y - r.origin.y, r.dir.z - r.origin.z);
        ck_assert_int_ge(rt_intersect(s, &r, 0, INFINITY, &hits[i]), 0);
        occ[i] = rt_occluded(s, &r, 0, 1);
    }
}

static void picture(float *px, const rt_scene *s)
{
    rt_camera cam = {0};
    rt_settings st;
    rt_image img = {48, 32, px};
    cam.from = V(9, -11, 7); cam.at = V(0, 0, 0); cam.up = V(0, 0, 1); cam.fov = 50;
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
}

START_TEST(compacted_and_moved_scenes_answer_as_the_whole_one)
{
    static rt_hit h0[N_RAYS], h1[N_RAYS];
    static int o0[N_RAYS], o1[N_RAYS];
    static float p0[48 * 32 * 3], p1[48 * 32 * 3];
    size_t bytes, kept, used0, used1;
    rt_capacity cap, u0, u1;
    unsigned char *whole, *mem;
    rt_scene *s, *t;
    int shift;
    build(NULL, &bytes, &cap);
    whole = malloc(bytes);
    ck_assert_ptr_nonnull(whole);
    s = build(whole, &bytes, &cap);
    rays(h0, o0, s);
    picture(p0, s);
    rt_scene_counts(s, &u0, &used0);
    for (shift = 0; shift < 40; shift += 8) {
        mem = malloc(bytes + 64);
        ck_assert_ptr_nonnull(mem);
        t = build(mem + shift, &bytes, &cap);
        ck_assert_int_eq(rt_scene_compact(t, &kept), RT_OK);
        ck_assert_int_eq(rt_scene_compact(t, &kept), RT_OK);    /* again: nothing moves */
        /* Far less than the block: no scratch, no unused node room. */
        ck_assert_uint_lt(kept, bytes / 2);
        ck_assert_uint_ge(kept, used0);
        /* In place, then moved to another alignment as realloc moves */
        rays(h1, o1, t);
        ck_assert(memcmp(h0, h1, sizeof h0) == 0 && memcmp(o0, o1, sizeof o0) == 0);
        {
            unsigned char *moved = malloc(kept + 64);
            size_t to = (size_t)(shift * 3 + 8) % 40;
            ck_assert_ptr_nonnull(moved);
            memset(moved, 0x5a, kept + 64);
            memcpy(moved + to, mem + shift, kept);
            memset(mem, 0xa5, bytes + 64);  /* the old block is gone */
            ck_assert_int_eq(rt_scene_relocate(moved + to, &t), RT_OK);
            rays(h1, o1, t);
            ck_assert(memcmp(h0, h1, sizeof h0) == 0 && memcmp(o0, o1, sizeof o0) == 0);
            picture(p1, t);
            ck_assert(memcmp(p0, p1, sizeof p0) == 0);
            rt_scene_counts(t, &u1, &used1);
            ck_assert(memcmp(&u0, &u1, sizeof u0) == 0 && used0 == used1);
            free(moved);
        }
        free(mem);
    }
    free(whole);
}
END_TEST

START_TEST(updates_and_refits_work_rebuilds_are_refused)
{
    static rt_hit h0[N_RAYS], h1[N_RAYS];
    static int o0[N_RAYS], o1[N_RAYS];
    size_t bytes, kept, used, used2;
    rt_capacity cap;
    unsigned char *a, *b;
    rt_scene *s, *t;
    int i;
    build(NULL, &bytes, &cap);
    a = malloc(bytes);
    b = malloc(bytes);
    ck_assert_ptr_nonnull(a);
    ck_assert_ptr_nonnull(b);
    s = build(a, &bytes, &cap);
    t = build(b, &bytes, &cap);
    ck_assert_int_eq(rt_scene_compact(t, &kept), RT_OK);
    for (i = 0; i < 900; i += 7) {
        /* sphere object ids are 0..899 (the lights take none) */
        rt_vec3 c = V((float)(i % 10) * 0.5f - 2, (float)(i % 13) * 0.3f - 2, 1);
        ck_assert_int_eq(rt_scene_update_sphere(s, i, c, 0.15f), RT_OK);
        ck_assert_int_eq(rt_scene_update_sphere(t, i, c, 0.15f), RT_OK);
    }
    /* updated, not refit: neither commit nor compact */
    ck_assert_int_eq(rt_scene_compact(t, &kept), RT_ERR_NOT_COMMITTED);
    rt_scene_counts(t, NULL, &used);
    ck_assert_int_eq(rt_scene_commit(t), RT_ERR_NO_MEMORY);
    ck_assert_ptr_nonnull(strstr(rt_scene_last_error(t), "compacted"));
    rt_scene_counts(t, NULL, &used2);
    ck_assert_uint_eq(used, used2);
    ck_assert_int_eq(rt_scene_refit(s), RT_OK);
    ck_assert_int_eq(rt_scene_refit(t), RT_OK);
    rays(h0, o0, s);
    rays(h1, o1, t);
    ck_assert(memcmp(h0, h1, sizeof h0) == 0 && memcmp(o0, o1, sizeof o0) == 0);
    free(a);
    free(b);
}
END_TEST

START_TEST(misuse_is_refused)
{
    rt_scene *s = test_scene(4), *t;
    size_t kept = 12345;
    unsigned char junk[256];
    rt_material m = test_matte(0.5f);
    rt_scene_add_material(s, &m);
    rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0);
    ck_assert_int_eq(rt_scene_compact(s, &kept), RT_ERR_NOT_COMMITTED);
    ck_assert_uint_eq(kept, 12345);
    ck_assert_int_eq(rt_scene_compact(NULL, &kept), RT_ERR_INVALID_ARG);
    memset(junk, 0, sizeof junk);
    ck_assert_int_eq(rt_scene_relocate(junk, &t), RT_ERR_INVALID_ARG);
    ck_assert_ptr_null(t);
    ck_assert_int_eq(rt_scene_relocate(NULL, &t), RT_ERR_INVALID_ARG);
    /* a committed scene that was never compacted is not taken up */
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_int_eq(rt_scene_relocate(test_block, &t), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_compact(s, NULL), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);   /* committed, unchanged: nothing to rebuild */
}
END_TEST

static Suite *compact_suite(void)
{
    Suite *s = suite_create("compact");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, compacted_and_moved_scenes_answer_as_the_whole_one);
    tcase_add_test(tc, updates_and_refits_work_rebuilds_are_refused);
    tcase_add_test(tc, misuse_is_refused);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(compact_suite)
