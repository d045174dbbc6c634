/* check_progress.c -- the progress/cancel hook of rt_render_progress and
 * rt_render_tile_progress, and wt_render_parallel's cancel flag over it.
 * The second method each time is the same render without a hook: a hook
 * that never stops must change no pixel and no count; one that stops must
 * leave every pixel either as it was (a NaN sentinel) or as the full
 * render has it. */
#include "check_util.h"
#include "whitted_tools.h"

enum { W = 37, H = 29 };   /* rows not a multiple of the bundle width */

typedef struct {
    int calls;
    int32_t last_done, last_total, max_gap;
    int monotonic;
    int stop_after;        /* return non-zero on this call (0 = never) */
} recorder;

static int32_t record(void *user, int32_t done, int32_t total)
{
    recorder *r = user;
    r->calls++;
    if (done < r->last_done || done > total) r->monotonic = 0;
    if (done - r->last_done > r->max_gap) r->max_gap = done - r->last_done;
    r->last_done = done;
    r->last_total = total;
    return r->stop_after && r->calls >= r->stop_after;
}

static void recorder_init(recorder *r, int stop_after)
{
    memset(r, 0, sizeof *r);
    r->monotonic = 1;
    r->stop_after = stop_after;
}

static rt_scene *builtin(rt_camera *cam)
{
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    ck_assert_int_eq(rt_builtin_capacity("default", &cap), RT_OK);
    ck_assert_uint_le(rt_scene_bytes(&cap), sizeof test_block);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_load_builtin(s, "default", cam), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

static void fill_nan(float *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) p[i] = NAN;
}

static int same_stats(const rt_stats *a, const rt_stats *b) { return !memcmp(a, b, sizeof *a); }

/* The three pixel loops: centre rays in bundles, N x N grid per pixel,
 * SPD corner rays. */
static rt_settings mode(int i)
{
    rt_settings st;
    rt_settings_default(&st);
    if (i == 1) { st.aa = RT_AA_GRID; st.spp = 2; }
    if (i == 2) st.spd = 1;
    return st;
}

START_TEST(hook_that_goes_on_changes_nothing)
{
    static float ref[W * H * 3], got[W * H * 3];
    rt_camera cam = {0};
    rt_scene *s = builtin(&cam);
    rt_settings st = mode(_i);
    rt_image a = {W, H, ref}, b = {W, H, got};
    rt_stats sa, sb;
    recorder r;
    recorder_init(&r, 0);
    ck_assert_int_eq(rt_render(s, &cam, &st, &a, &sa), RT_OK);
    ck_assert_int_eq(rt_render_progress(s, &cam, &st, &b, &sb, record, &r), RT_OK);
    ck_assert(!memcmp(ref, got, sizeof ref));
    ck_assert(same_stats(&sa, &sb));
    ck_assert(r.monotonic);
    ck_assert_int_eq(r.last_done, W * H);
    ck_assert_int_eq(r.last_total, W * H);
    /* At least once every 80 pixels (64 plus a bundle of 16). */
    if (!st.spd) ck_assert_int_le(r.max_gap, 80);
    else ck_assert_int_le(r.max_gap, 2 * W);  /* SPD: every 64 corners, a row of pixels per corner row */
    ck_assert_int_ge(r.calls, W * H / 80);
    /* A NULL hook is rt_render. */
    ck_assert_int_eq(rt_render_progress(s, &cam, &st, &b, &sb, NULL, NULL), RT_OK);
    ck_assert(!memcmp(ref, got, sizeof ref));
    ck_assert(same_stats(&sa, &sb));
}
END_TEST

START_TEST(hook_that_stops_leaves_finished_pixels_only)
{
    static float ref[W * H * 3], got[W * H * 3];
    rt_camera cam = {0};
    rt_scene *s = builtin(&cam);
    rt_settings st = mode(_i);
    rt_image a = {W, H, ref}, b = {W, H, got};
    rt_stats sa, sb;
    recorder r;
    int i, written = 0, k;
    ck_assert_int_eq(rt_render(s, &cam, &st, &a, &sa), RT_OK);
    for (k = 1; k <= 3; k++) {
        recorder_init(&r, k);
        fill_nan(got, W * H * 3);
        ck_assert_int_eq(rt_render_progress(s, &cam, &st, &b, &sb, record, &r), RT_ERR_CANCELLED);
        ck_assert_int_eq(r.calls, k);          /* not called again after it said stop */
        written = 0;
        for (i = 0; i < W * H; i++) {
            if (isnan(got[3 * i])) continue;
            ck_assert(!memcmp(got + 3 * i, ref + 3 * i, 3 * sizeof(float)));
            written++;
        }
        ck_assert_int_ge(written, r.last_done);
        ck_assert_int_lt(written, W * H);
        ck_assert_uint_lt(sb.eye_rays, sa.eye_rays);
        ck_assert_uint_le(sb.shadow_rays, sa.shadow_rays);
    }
}
END_TEST

START_TEST(tile_counts_its_own_pixels)
{
    static float px[W * H * 3];
    rt_camera cam = {0};
    rt_scene *s = builtin(&cam);
    rt_settings st = mode(0);
    rt_image img = {W, H, px};
    recorder r;
    recorder_init(&r, 0);
    ck_assert_int_eq(rt_render_tile_progress(s, &cam, &st, &img, 3, 4, 20, 9, NULL, record, &r), RT_OK);
    ck_assert_int_eq(r.last_done, 17 * 5);
    ck_assert_int_eq(r.last_total, 17 * 5);
    /* An empty tile still reports done == total once. */
    recorder_init(&r, 0);
    ck_assert_int_eq(rt_render_tile_progress(s, &cam, &st, &img, 5, 5, 5, 9, NULL, record, &r), RT_OK);
    ck_assert_int_eq(r.calls, 1);
    ck_assert_int_eq(r.last_total, 0);
    /* Bad arguments are refused before the hook is ever called. */
    recorder_init(&r, 0);
    ck_assert_int_eq(rt_render_tile_progress(s, &cam, &st, &img, 0, 0, W + 1, 1, NULL, record, &r), RT_ERR_RANGE);
    ck_assert_int_eq(r.calls, 0);
}
END_TEST

START_TEST(status_has_a_name)
{
    ck_assert_ptr_nonnull(strstr(rt_status_string(RT_ERR_CANCELLED), "RT_ERR_CANCELLED"));
    ck_assert_int_ne(RT_ERR_CANCELLED, RT_ERR_RANGE);
}
END_TEST

/* wt_render_parallel: progress in pixels up to the whole image; a cancel
 * flag set from the progress callback stops every thread. */
typedef struct { int calls, last, total; volatile int *cancel; int stop_at; } par_rec;
static void par_progress(int done, int total, void *ud)
{
    par_rec *p = ud;
    p->calls++;
    ck_assert_int_ge(done, p->last);
    p->last = done;
    p->total = total;
    if (p->stop_at && p->calls >= p->stop_at) *p->cancel = 1;
}

START_TEST(parallel_cancel)
{
    enum { PW = 160, PH = 120 };
    static float ref[PW * PH * 3], got[PW * PH * 3];
    rt_camera cam = {0};
    rt_scene *s = builtin(&cam);
    rt_settings st = mode(0);
    rt_image a = {PW, PH, ref}, b = {PW, PH, got};
    rt_stats sa, sb;
    volatile int cancel = 0;
    par_rec p;
    int i, written = 0;
    memset(&p, 0, sizeof p);
    p.cancel = &cancel;
    ck_assert_int_eq(rt_render(s, &cam, &st, &a, &sa), RT_OK);
    ck_assert_int_eq(wt_render_parallel(s, &cam, &st, &b, 2, &sb, par_progress, &p, &cancel), RT_OK);
    ck_assert(!memcmp(ref, got, sizeof ref));
    ck_assert_int_eq(p.last, PW * PH);
    ck_assert_int_eq(p.total, PW * PH);
    memset(&p, 0, sizeof p);
    p.cancel = &cancel;
    p.stop_at = 3;
    fill_nan(got, PW * PH * 3);
    ck_assert_int_eq(wt_render_parallel(s, &cam, &st, &b, 2, &sb, par_progress, &p, &cancel), RT_ERR_CANCELLED);
    for (i = 0; i < PW * PH; i++) {
        if (isnan(got[3 * i])) continue;
        ck_assert(!memcmp(got + 3 * i, ref + 3 * i, 3 * sizeof(float)));
        written++;
    }
    ck_assert_int_lt(written, PW * PH / 2);
    /* Set before the call: nothing is rendered. */
    fill_nan(got, PW * PH * 3);
    ck_assert_int_eq(wt_render_parallel(s, &cam, &st, &b, 2, &sb, NULL, NULL, &cancel), RT_ERR_CANCELLED);
    for (i = 0; i < PW * PH * 3; i++) ck_assert(isnan(got[i]));
}
END_TEST

/* wt_render_region: the region's pixels are the full render's, nothing
 * outside it is written, progress counts the region. */
START_TEST(parallel_region)
{
    enum { PW = 70, PH = 50 };
    static float ref[PW * PH * 3], got[PW * PH * 3];
    rt_camera cam = {0};
    rt_scene *s = builtin(&cam);
    rt_settings st = mode(_i);
    rt_image a = {PW, PH, ref}, b = {PW, PH, got};
    rt_stats sb;
    volatile int cancel = 0;
    par_rec p;
    int x, y;
    memset(&p, 0, sizeof p);
    p.cancel = &cancel;
    ck_assert_int_eq(rt_render(s, &cam, &st, &a, NULL), RT_OK);
    fill_nan(got, PW * PH * 3);
    ck_assert_int_eq(wt_render_region(s, &cam, &st, &b, 9, 4, 61, 33, 2, &sb, par_progress, &p, &cancel), RT_OK);
    ck_assert_int_eq(p.total, 52 * 29);
    ck_assert_int_eq(p.last, 52 * 29);
    for (y = 0; y < PH; y++)
        for (x = 0; x < PW; x++) {
            const float *g = got + 3 * (y * PW + x), *r = ref + 3 * (y * PW + x);
            if (x >= 9 && x < 61 && y >= 4 && y < 33) ck_assert(!memcmp(g, r, 3 * sizeof(float)));
            else ck_assert(isnan(g[0]) && isnan(g[1]) && isnan(g[2]));
        }
    ck_assert_int_eq(wt_render_region(s, &cam, &st, &b, 9, 4, 9, 33, 2, &sb, NULL, NULL, NULL), RT_ERR_RANGE);
    ck_assert_int_eq(wt_render_region(s, &cam, &st, &b, 0, 0, PW + 1, 3, 2, &sb, NULL, NULL, NULL), RT_ERR_RANGE);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("progress");
    TCase *t = tcase_create("progress");
    tcase_set_timeout(t, 60);
    tcase_add_loop_test(t, hook_that_goes_on_changes_nothing, 0, 3);
    tcase_add_loop_test(t, hook_that_stops_leaves_finished_pixels_only, 0, 3);
    tcase_add_test(t, tile_counts_its_own_pixels);
    tcase_add_test(t, status_has_a_name);
    tcase_add_test(t, parallel_cancel);
    tcase_add_loop_test(t, parallel_region, 0, 3);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(suite)
