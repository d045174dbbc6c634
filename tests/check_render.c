/* check_render.c -- whole renders against independent expectations:
 * Lambert's cosine law pixel by pixel, shadow-ray intervals, mirror depth,
 * thread-count independence, debug views. */
#include <unistd.h>
#include "check_util.h"
#include "whitted_tools.h"

static rt_camera look(rt_vec3 from, rt_vec3 at, float fov)
{
    rt_camera c = {0};
    c.from = from; c.at = at; c.up = V(0, 1, 0); c.fov = fov; c.hither = 0;
    return c;
}

static rt_settings plain(void)
{
    rt_settings st;
    rt_settings_default(&st);
    return st;
}

/* One diffuse sphere, one directional light, no ambient: every pixel is
 * kd * I * max(0, n.s), with n from the analytic hit in double. */
START_TEST(lambert_sphere_pixel_by_pixel)
{
    enum { W = 48, H = 48 };
    static float px[W * H * 3];
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.7f);
    rt_camera cam = look(V(0, 0, 6), V(0, 0, 0), 30);
    rt_settings st = plain();
    rt_image img = {W, H, px};
    double sl[3] = {0.3, 0.5, 0.8}, len = sqrt(0.09 + 0.25 + 0.64);
    int x, y, lit = 0, checked = 0;
    m.ambient = V(0, 0, 0);
    rt_scene_add_material(s, &m);
    rt_scene_add_sphere(s, V(0, 0, 0), 1.2f, 0, 0);
    rt_scene_add_directional_light(s, V((float)-sl[0], (float)-sl[1], (float)-sl[2]), V(1.5f, 1.5f, 1.5f));
    rt_scene_set_background(s, V(0.25f, 0.5f, 0.75f));
    rt_scene_commit(s);
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            rt_ray r;
            double o[3], d[3], b = 0, c = 0, disc, t, n[3], ndl = 0, expect;
            int i;
            rt_camera_ray(&cam, W, H, x + 0.5f, y + 0.5f, &r, NULL);
            o[0] = r.origin.x; o[1] = r.origin.y; o[2] = r.origin.z;
            d[0] = r.dir.x; d[1] = r.dir.y; d[2] = r.dir.z;
            for (i = 0; i < 3; i++) { b += o[i] * d[i]; c += o[i] * o[i]; }
            c -= 1.44;
            disc = b * b - c;
            if (fabs(disc) < 1e-3) continue;
            if (disc < 0) {
                ck_assert_float_eq_tol(pixel_at(&img, x, y)[2], 0.75f, 1e-6f);
                continue;
            }
            t = -b - sqrt(disc);
            for (i = 0; i < 3; i++) { n[i] = (o[i] + t * d[i]) / 1.2; ndl += n[i] * sl[i] / len; }
            expect = 0.7 * 1.5 * (ndl > 0 ? ndl : 0);
            for (i = 0; i < 3; i++) ck_assert_double_eq_tol(pixel_at(&img, x, y)[i], expect, 2e-4);
            lit += ndl > 0;
            checked++;
        }
    ck_assert_int_gt(checked, 300);
    ck_assert_int_gt(lit, 100);
}
END_TEST

/* A shadow ray only counts blockers between the point and the light: a
 * sphere behind the light or behind the shaded point casts nothing. */
static float ground_radiance(rt_vec3 blocker)
{
    static float px[3];
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(1.0f);
    rt_camera cam = look(V(3, 0.5f, 0), V(0, 0, 0), 1);
    rt_settings st = plain();
    rt_image img = {1, 1, px};
    m.ambient = V(0, 0, 0);
    rt_scene_add_material(s, &m);
    rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), 0);
    rt_scene_add_sphere(s, blocker, 0.3f, 0, 0);
    rt_scene_add_point_light(s, V(0, 2, 0), V(1, 1, 1), RT_FALLOFF_NONE);
    rt_scene_commit(s);
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    return px[0];
}

START_TEST(shadow_interval_is_point_to_light)
{
    /* The camera sees ground point (0,0,0) from the side, the light is
     * straight above at (0,2,0): unshadowed radiance kd * I * cos = 1. */
    ck_assert_float_eq_tol(ground_radiance(V(-3, 1, 3)), 1.0f, 1e-4f); /* off the path */
    ck_assert_float_eq_tol(ground_radiance(V(0, 1, 0)), 0.0f, 1e-6f);  /* between: shadow */
    ck_assert_float_eq_tol(ground_radiance(V(0, 3, 0)), 1.0f, 1e-4f);  /* behind the light */
}
END_TEST

/* The same intervals through the query API. */
START_TEST(blockers_behind_light_or_origin_do_not_shadow)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(1.0f);
    rt_ray r;
    rt_scene_add_material(s, &m);
    rt_scene_add_sphere(s, V(0, 3, 0), 0.3f, 0, 0);   /* beyond the light at y = 2 */
    rt_scene_add_sphere(s, V(0, -1, 0), 0.3f, 0, 0);  /* behind the origin */
    rt_scene_commit(s);
    r.origin = V(0, 0, 0); r.dir = V(0, 1, 0);
    ck_assert_int_eq(rt_occluded(s, &r, 1e-4f, 2.0f), RT_MISS);
    ck_assert_int_eq(rt_occluded(s, &r, 1e-4f, 3.0f), RT_HIT);
    r.dir = V(0, -1, 0);
    ck_assert_int_eq(rt_occluded(s, &r, 1e-4f, 0.5f), RT_MISS);
}
END_TEST

/* A camera ray hitting a perfect mirror (kr = 1, kd = 0) that faces a
 * sky: depth 0 shows only the mirror's ambient, depth 1 adds the
 * background reflected once. */
START_TEST(mirror_depth_limit)
{
    static float px[3];
    rt_scene *s = test_scene(4);
    rt_material m;
    rt_camera cam = look(V(0, 0, 5), V(0, 0, 0), 1);
    rt_settings st = plain();
    rt_image img = {1, 1, px};
    rt_stats stats;
    rt_material_default(&m);
    m.diffuse = V(0, 0, 0); m.ambient = V(0.1f, 0.1f, 0.1f);
    m.reflective = V(0.5f, 0.5f, 0.5f);
    rt_scene_add_material(s, &m);
    rt_scene_add_plane(s, V(0, 0, 0), V(0, 0, 1), 0);
    rt_scene_set_background(s, V(0.8f, 0.4f, 0.2f));
    rt_scene_set_ambient(s, V(1, 1, 1));
    rt_scene_commit(s);
    st.max_depth = 0;
    rt_render(s, &cam, &st, &img, &stats);
    ck_assert_float_eq_tol(px[0], 0.1f, 1e-6f);
    ck_assert_uint_eq(stats.reflection_rays, 0);
    st.max_depth = 1;
    rt_render(s, &cam, &st, &img, &stats);
    ck_assert_float_eq_tol(px[0], 0.1f + 0.5f * 0.8f, 1e-6f);
    ck_assert_float_eq_tol(px[2], 0.1f + 0.5f * 0.2f, 1e-6f);
    ck_assert_uint_eq(stats.reflection_rays, 1);
}
END_TEST

/* Two facing mirrors, a ray bouncing between them at depth 64: every
 * bounce is traced (64 reflection rays), the radiance is the geometric
 * series sum_k a k r^k, the stack stays within its bound. */
START_TEST(facing_mirrors_depth_64)
{
    static float px[3];
    rt_scene *s = test_scene(4);
    rt_material m;
    rt_camera cam = look(V(0, 0, 0), V(1, 0, 0), 1);
    rt_settings st = plain();
    rt_image img = {1, 1, px};
    rt_stats stats;
    double expect = 0, w = 1;
    int k;
    rt_material_default(&m);
    m.diffuse = V(0, 0, 0); m.ambient = V(0.1f, 0.1f, 0.1f);
    m.reflective = V(0.9f, 0.9f, 0.9f);
    rt_scene_add_material(s, &m);
    rt_scene_add_plane(s, V(1, 0, 0), V(-1, 0, 0), 0);
    rt_scene_add_plane(s, V(-1, 0, 0), V(1, 0, 0), 0);
    rt_scene_set_ambient(s, V(1, 1, 1));
    rt_scene_commit(s);
    st.max_depth = 64;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, &stats), RT_OK);
    for (k = 0; k <= 64; k++) { expect += 0.1 * w; w *= 0.9; }
    ck_assert_uint_eq(stats.reflection_rays, 64);
    ck_assert_uint_le(stats.max_stack, 65);
    ck_assert_double_eq_tol(px[0], expect, 1e-4);
    st.max_depth = RT_MAX_DEPTH + 1;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, &stats), RT_ERR_RANGE);
}
END_TEST

/* The glass sphere between mirrors spawns two children per hit: the
 * stack bound max_depth + 1 holds for a branching tree too. */
START_TEST(branching_tree_stack_bound)
{
    static float px[8 * 8 * 3];
    rt_capacity cap = {0};
    static unsigned char block[1 << 16];
    rt_scene *s;
    rt_camera cam = {0};
    rt_settings st = plain();
    rt_image img = {8, 8, px};
    rt_stats stats;
    int i;
    ck_assert_int_eq(rt_builtin_capacity("mirrors", &cap), RT_OK);
    ck_assert_int_eq(rt_scene_init(block, sizeof block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_load_builtin(s, "mirrors", &cam), RT_OK);
    rt_scene_commit(s);
    st.max_depth = 12;
    st.cutoff = 0;      /* every ray spawned: the full binary tree */
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, &stats), RT_OK);
    ck_assert_uint_le(stats.max_stack, 13);
    ck_assert_uint_gt(stats.refraction_rays, 16);
    for (i = 0; i < 8 * 8 * 3; i++) ck_assert(isfinite(px[i]));
}
END_TEST

static void render_default(int threads, float *px, rt_stats *stats, int w, int h)
{
    rt_capacity cap = {0};
    static unsigned char block[1 << 16];
    rt_scene *s;
    rt_camera cam = {0};
    rt_settings st = plain();
    rt_image img;
    img.width = w; img.height = h; img.pixels = px;
    ck_assert_int_eq(rt_builtin_capacity("default", &cap), RT_OK);
    ck_assert_int_eq(rt_scene_init(block, sizeof block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_load_builtin(s, "default", &cam), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    st.aa = RT_AA_JITTER; st.spp = 2;
    ck_assert_int_eq(wt_render_parallel(s, &cam, &st, &img, threads, stats, NULL, NULL, NULL), RT_OK);
}

START_TEST(default_scene_is_finite_and_thread_independent)
{
    enum { W = 67, H = 45 };
    static float a[W * H * 3], b[W * H * 3];
    rt_stats sa, sb;
    int i;
    render_default(1, a, &sa, W, H);
    render_default(4, b, &sb, W, H);
    for (i = 0; i < W * H * 3; i++) ck_assert(isfinite(a[i]) && a[i] >= 0);
    ck_assert_int_eq(memcmp(a, b, sizeof a), 0);
    ck_assert_int_eq(memcmp(&sa, &sb, sizeof sa), 0);
    ck_assert_uint_eq(sa.eye_rays, (uint64_t)W * H * 4);
}
END_TEST

/* Debug views: normal view of a sphere's centre pixel faces the camera
 * (0.5, 0.5, 1); object view gives distinct colours per object; ambient
 * view is the material's ka. */
START_TEST(debug_views_show_what_they_say)
{
    static float px[9 * 9 * 3];
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    rt_camera cam = look(V(0, 0, 5), V(0, 0, 0), 20);
    rt_settings st = plain();
    rt_image img = {9, 9, px};
    m.ambient = V(0.2f, 0.3f, 0.4f);
    rt_scene_add_material(s, &m);
    rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0);
    rt_scene_add_point_light(s, V(0, 5, 5), V(1, 1, 1), 0);
    rt_scene_commit(s);
    st.debug = RT_DEBUG_NORMAL;
    rt_render(s, &cam, &st, &img, NULL);
    ck_assert_float_eq_tol(pixel_at(&img, 4, 4)[0], 0.5f, 1e-3f);
    ck_assert_float_eq_tol(pixel_at(&img, 4, 4)[2], 1.0f, 1e-3f);
    st.debug = RT_DEBUG_AMBIENT;
    rt_render(s, &cam, &st, &img, NULL);
    ck_assert_float_eq_tol(pixel_at(&img, 4, 4)[1], 0.3f, 1e-6f);
    st.debug = RT_DEBUG_DEPTH;
    rt_render(s, &cam, &st, &img, NULL);
    ck_assert_float_gt(pixel_at(&img, 4, 4)[0], 0.0f);
    ck_assert_float_eq(pixel_at(&img, 0, 0)[0], 0.0f);
    st.debug = 99;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_ERR_RANGE);
}
END_TEST

/* A PFM header whose w * h * 3 floats would wrap size_t is refused before
 * any allocation (was a 32-byte buffer and an out-of-bounds write). */
START_TEST(pfm_reader_refuses_huge_headers)
{
    char path[] = "/tmp/whitted-pfm-XXXXXX", err[128];
    rt_image img;
    int fd = mkstemp(path);
    FILE *f;
    ck_assert_int_ge(fd, 0);
    f = fdopen(fd, "wb");
    fputs("PF\n842443544 1824726041\n-1.0\n", f);
    {   /* more data than the wrapped allocation held: ASan catches the old bug */
        static char junk[4096];
        fwrite(junk, 1, sizeof junk, f);
    }
    fclose(f);
    img.pixels = NULL;
    ck_assert_int_eq(wt_pfm_read(path, &img, err, sizeof err), -1);
    ck_assert_ptr_null(img.pixels);
    remove(path);
}
END_TEST

/* Renders a ground plane under a rectangle light (or a point light) with a
 * sphere casting a penumbra, with the given settings; 1 if two seeds give
 * different images. */
static int seed_changes_image(int area, int spd, int sampling, int aa)
{
    enum { W = 16, H = 16 };
    static float a[W * H * 3], b[W * H * 3];
    rt_scene *s = test_scene(8);
    rt_material m = test_matte(0.8f);
    rt_camera cam = look(V(0, 3, 3), V(0, 0, 0), 40);
    rt_settings st = plain();
    rt_image ia = {W, H, a}, ib = {W, H, b};
    rt_light l;
    rt_scene_add_material(s, &m);
    rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), 0);
    rt_scene_add_sphere(s, V(0, 0.6f, 0), 0.4f, 0, 0);
    memset(&l, 0, sizeof l);
    l.kind = RT_LIGHT_RECT; l.position = V(-1, 2, -1); l.u = V(2, 0, 0); l.v = V(0, 0, 2);
    l.color = V(1, 1, 1); l.samples = 4;
    if (area) ck_assert_int_ge(rt_scene_add_light(s, &l), 0);
    else rt_scene_add_point_light(s, V(0.3f, 2, 0.2f), V(1, 1, 1), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    st.spd = spd; st.light_sampling = sampling; st.aa = aa; st.spp = aa == RT_AA_CENTER ? 1 : 2;
    st.seed = 1;
    ck_assert_int_eq(rt_render(s, &cam, &st, &ia, NULL), RT_OK);
    st.seed = 2;
    ck_assert_int_eq(rt_render(s, &cam, &st, &ib, NULL), RT_OK);
    return memcmp(a, b, sizeof a) != 0;
}

/* The seed reaches every random choice (area-light samples other than the
 * fixed grid, jittered pixels), in SPD mode too, and only those: a render
 * that draws nothing random does not depend on it. */
START_TEST(seed_used_exactly_where_sampling_is_random)
{
    int spd, smp;
    for (spd = 0; spd <= 1; spd++) {
        for (smp = RT_SAMPLE_JITTER; smp <= RT_SAMPLE_SOBOL; smp++)
            ck_assert_msg(seed_changes_image(1, spd, smp, RT_AA_CENTER), "spd %d sampling %d ignores the seed", spd, smp);
        ck_assert(!seed_changes_image(1, spd, RT_SAMPLE_GRID, RT_AA_CENTER));
        ck_assert(!seed_changes_image(0, spd, RT_SAMPLE_JITTER, RT_AA_CENTER));
    }
    ck_assert(seed_changes_image(0, 0, RT_SAMPLE_GRID, RT_AA_JITTER));
    ck_assert(!seed_changes_image(0, 0, RT_SAMPLE_GRID, RT_AA_GRID));
}
END_TEST

static Suite *render_suite(void)
{
    Suite *s = suite_create("render");
    TCase *t = tcase_create("render");
    tcase_set_timeout(t, 60);
    tcase_add_test(t, lambert_sphere_pixel_by_pixel);
    tcase_add_test(t, shadow_interval_is_point_to_light);
    tcase_add_test(t, blockers_behind_light_or_origin_do_not_shadow);
    tcase_add_test(t, mirror_depth_limit);
    tcase_add_test(t, facing_mirrors_depth_64);
    tcase_add_test(t, branching_tree_stack_bound);
    tcase_add_test(t, default_scene_is_finite_and_thread_independent);
    tcase_add_test(t, debug_views_show_what_they_say);
    tcase_add_test(t, pfm_reader_refuses_huge_headers);
    tcase_add_test(t, seed_used_exactly_where_sampling_is_random);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(render_suite)
