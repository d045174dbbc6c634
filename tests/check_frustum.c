/* check_frustum.c -- rti_frustum_bundle_misses (src/frustum.c) may say "all of
 * these rays miss" only when every one of them does: on SPD scenes,
 * bundles of eye-like rays from one origin (narrow and wide, some with a
 * zero or mixed-sign direction component) are checked ray by ray against
 * rti_bvh_closest.  And the renderer, which skips the rays of such bundles,
 * must count as eye hits exactly the eye rays that hit when traced here
 * one by one, and give the image of 1x1 tiles (bundles of at most 2 in
 * SPD mode, none otherwise).  The build without bundles or shadow cache
 * (mk/reference.mk) is the full reference.  Uses src/internal.h (static
 * library only). */
#include "check_util.h"
#include "internal.h"

static unsigned char big_block[64u << 20];

static float urand_sym(uint32_t *g) { return (float)(test_urand(g) * 2 - 1); }

static void check_bundles(const char *name)
{
    rt_camera cam = {0};
    rt_scene *s = load_spd(name, &cam, big_block, sizeof big_block);
    rt_vec3 view = v_norm(v_sub(cam.at, cam.from));
    uint32_t g = 4242u;
    int b, i, proven = 0, mixed = 0;
    for (b = 0; b < 20000; b++) {
        rt_vec3 dirs[16], centre;
        float tmins[16], spread = b % 4 == 0 ? 0.3f : b % 4 == 1 ? 0.03f : 0.003f;
        int n = 2 + (int)(test_urand(&g) * 15) % 15, misses;
        /* around the view, out to 1.2 rad off it */
        centre = v_norm(v_add(view, V(1.2f * urand_sym(&g), 1.2f * urand_sym(&g), 1.2f * urand_sym(&g))));
        for (i = 0; i < n; i++) {
            dirs[i] = v_norm(v_add(centre, V(spread * urand_sym(&g), spread * urand_sym(&g), spread * urand_sym(&g))));
            tmins[i] = (float)test_urand(&g) * 0.1f;
        }
        if (b % 16 == 0) { dirs[0].x = 0.0f; mixed++; }          /* a zero component */
        if (b % 16 == 1) { dirs[0].y = -dirs[1].y; mixed++; }     /* mixed signs */
        misses = rti_frustum_bundle_misses(s, cam.from, dirs, tmins, n, NULL);
        if (!misses) continue;
        proven++;
        for (i = 0; i < n; i++) {
            ray_ctx r;
            hit_rec h;
            ray_ctx_init(&r, cam.from, dirs[i]);
            ck_assert_msg(!rti_bvh_closest(s, &r, tmins[i], INFINITY, &h, NULL),
                          "%s bundle %d ray %d: said to miss, hits at t = %g", name, b, i, (double)h.t);
        }
    }
    /* The test ran both ways. */
    ck_assert_msg(proven > 1000 && proven < 19000, "%s: %d of 20000 bundles proven to miss", name, proven);
    ck_assert_int_gt(mixed, 0);
}

START_TEST(proven_bundles_really_miss)
{
    check_bundles("tetra2.nff");
    check_bundles("teapot2.nff");
    check_bundles("rings2.nff");
    check_bundles("gears2.nff");
}
END_TEST

static float whole_px[200 * 160 * 3], tiles_px[200 * 160 * 3];

/* The eye rays the renderer shoots (SPD: the (w+1) x (h+1) pixel corners;
 * else the pixel centres), traced one at a time: how many hit. */
static uint64_t eye_hits_one_by_one(const rt_scene *s, const rt_camera *cam, int w, int h, int spd)
{
    camera_frame f;
    uint64_t hits = 0;
    int x, y, n = spd ? 1 : 0;
    ck_assert_int_eq(rti_camera_frame_init(cam, w, h, spd, &f, NULL, 0), RT_OK);
    for (y = 0; y < h + n; y++)
        for (x = 0; x < w + n; x++) {
            rt_vec3 d;
            float tmin, o = spd ? 0.0f : 0.5f;
            ray_ctx r;
            hit_rec hr;
            rti_camera_frame_ray(&f, (float)x + o, (float)y + o, &d, &tmin);
            ray_ctx_init(&r, f.eye, d);
            hits += (uint64_t)rti_bvh_closest(s, &r, tmin, INFINITY, &hr, NULL);
        }
    return hits;
}

/* The renderer with bundles (one tile) against 1x1 tiles and against its
 * eye rays traced one by one. */
static void compare_with_single_rays(const char *name, int spd)
{
    rt_camera cam = {0};
    rt_scene *s = load_spd(name, &cam, big_block, sizeof big_block);
    rt_settings st;
    rt_image img;
    rt_stats whole, ones, t;
    int x, y, w = 200, h = 160;
    rt_settings_default(&st);
    st.spd = spd;
    img.width = w; img.height = h;
    img.pixels = whole_px;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, &whole), RT_OK);
    img.pixels = tiles_px;
    memset(&ones, 0, sizeof ones);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            ck_assert_int_eq(rt_render_tile(s, &cam, &st, &img, x, y, x + 1, y + 1, &t), RT_OK);
            rt_stats_add(&ones, &t);
        }
    ck_assert_msg(memcmp(whole_px, tiles_px, sizeof whole_px) == 0, "%s spd %d: bundles changed pixels", name, spd);
    ck_assert_uint_eq(whole.eye_hits, eye_hits_one_by_one(s, &cam, w, h, spd));
    ck_assert_uint_eq(whole.eye_rays, ones.eye_rays);
    ck_assert_uint_eq(whole.eye_hits, ones.eye_hits);
    ck_assert_uint_eq(whole.shadow_rays, ones.shadow_rays);
    ck_assert_uint_eq(whole.reflection_rays, ones.reflection_rays);
    /* tetra's sky: the bundles skip work (fewer node visits in all) */
    if (!strcmp(name, "tetra2.nff")) ck_assert_uint_lt(whole.node_visits, ones.node_visits);
}

START_TEST(bundles_change_no_pixel)
{
    compare_with_single_rays("tetra2.nff", 1);
    compare_with_single_rays("tetra2.nff", 0);
    compare_with_single_rays("teapot2.nff", 0);
    compare_with_single_rays("mount2.nff", 1);
}
END_TEST

/* rti_camera_frame_row (four rays at a time) gives each ray exactly as
 * rti_camera_frame_ray does, for random cameras, image sizes, rows and
 * run lengths (the bundles take their directions from it). */
START_TEST(camera_rows_are_single_rays)
{
    uint32_t g = 19;
    int k;
    for (k = 0; k < 400; k++) {
        rt_camera cam = {0};
        camera_frame f;
        rt_vec3 dirs[16], d;
        float tmins[16], tmin, px0, py;
        int n = 1 + (int)(test_urand(&g) * 16) % 16, i, w = 1 + (int)(test_urand(&g) * 900), h = 1 + (int)(test_urand(&g) * 900);
        cam.from = v3(urand_sym(&g) * 50, urand_sym(&g) * 50, urand_sym(&g) * 50);
        cam.at = v3(urand_sym(&g), urand_sym(&g), urand_sym(&g));
        cam.up = v3(urand_sym(&g), urand_sym(&g), urand_sym(&g));
        cam.fov = 1 + (float)test_urand(&g) * 170;
        cam.hither = (float)test_urand(&g) * 0.1f;
        if (rti_camera_frame_init(&cam, w, h, k & 1, &f, NULL, 0) != RT_OK) continue;
        px0 = (float)(int)(test_urand(&g) * w) + (k & 2 ? 0.5f : 0.0f);
        py = (float)(int)(test_urand(&g) * h) + (k & 2 ? 0.5f : 0.0f);
        rti_camera_frame_row(&f, px0, py, n, dirs, tmins);
        for (i = 0; i < n; i++) {
            rti_camera_frame_ray(&f, px0 + (float)i, py, &d, &tmin);
            ck_assert_msg(memcmp(&d, &dirs[i], sizeof d) == 0 && memcmp(&tmin, &tmins[i], sizeof tmin) == 0,
                          "camera %d ray %d of %d differs", k, i, n);
        }
    }
}
END_TEST

static Suite *frustum_suite(void)
{
    Suite *s = suite_create("frustum");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, proven_bundles_really_miss);
    tcase_add_test(tc, bundles_change_no_pixel);
    tcase_add_test(tc, camera_rows_are_single_rays);
    tcase_set_timeout(tc, 120);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(frustum_suite)
