/* check_threads.c -- "a committed scene may be rendered and queried from
 * many threads at once" (whitted.h).  Many pthreads render distinct tiles
 * of one image, render whole images of their own, and intersect the same
 * rays, all on one committed scene at the same time; everything must equal
 * a single-threaded reference to the bit (images, summed stats of the same
 * tiles, hits).
 * Under `make tsan` (mk/hardening.mk) ThreadSanitizer also checks that no
 * two of these calls race on anything.  Public API only (plus the tools
 * layer's thread pool, wt_render_parallel, which the CLI uses). */
#include <pthread.h>
#include "check_util.h"
#include "whitted_tools.h"

#define THREADS 8
#define W 48
#define H 32
#define TILE 8
#define TILES_X (W / TILE)
#define TILES (TILES_X * (H / TILE))
#define SMALL_W 16
#define SMALL_H 12
#define RAYS 512

typedef struct {
    const rt_scene *s;
    const rt_camera *cam;
    const rt_settings *st;
    rt_image *shared;           /* tiles of it, distinct per thread */
    const rt_ray *rays;
    pthread_barrier_t *start;
    int id;
    /* results, checked by the main thread after join */
    rt_status worst;
    rt_stats tile_stats;        /* sum over this thread's tiles */
    float small[SMALL_W * SMALL_H * 3];
    rt_hit hits[RAYS];
    rt_status occluded[RAYS];
} worker;

static void note(worker *w, rt_status e)
{
    if (e < 0 && w->worst == RT_OK) w->worst = e;
}

static void *run(void *arg)
{
    worker *w = arg;
    rt_image small;
    int t, i;
    pthread_barrier_wait(w->start);
    /* Interleaved tiles: neighbours render at the same moment. */
    for (t = w->id; t < TILES; t += THREADS) {
        int x0 = (t % TILES_X) * TILE, y0 = (t / TILES_X) * TILE;
        rt_stats st;
        note(w, rt_render_tile(w->s, w->cam, w->st, w->shared, x0, y0, x0 + TILE, y0 + TILE, &st));
        rt_stats_add(&w->tile_stats, &st);
    }
    small.width = SMALL_W; small.height = SMALL_H; small.pixels = w->small;
    note(w, rt_render(w->s, w->cam, w->st, &small, NULL));
    /* Every thread walks the rays from a different start. */
    for (i = 0; i < RAYS; i++) {
        int k = (i + w->id * (RAYS / THREADS)) % RAYS;
        rt_status e = rt_intersect(w->s, &w->rays[k], 0.0f, INFINITY, &w->hits[k]);
        note(w, e);
        w->occluded[k] = rt_occluded(w->s, &w->rays[k], 0.0f, INFINITY);
        note(w, w->occluded[k]);
    }
    return NULL;
}

/* Deterministic rays from around the scene towards its middle. */
static void make_rays(rt_ray *rays, rt_vec3 centre)
{
    uint32_t x = 12345u;
    int i;
    for (i = 0; i < RAYS; i++) {
        float a[6];
        int k;
        for (k = 0; k < 6; k++) {
            x = x * 1664525u + 1013904223u;
            a[k] = (float)(x >> 8) / 16777216.0f - 0.5f;
        }
        rays[i].origin = V(centre.x + 16 * a[0], centre.y + 8 + 8 * a[1], centre.z + 16 * a[2]);
        rays[i].dir = V(centre.x + 4 * a[3] - rays[i].origin.x, centre.y + 2 * a[4] - rays[i].origin.y,
                        centre.z + 4 * a[5] - rays[i].origin.z);
    }
}

/* Ray counts never depend on the tiling; work counts (tests, node
 * visits) are those of the tiles rendered (the shadow cache lives for one
 * rt_render_tile call), so they are compared only for the same tiles. */
static void stats_equal(const rt_stats *a, const rt_stats *b, int rays_only)
{
    int k;
    ck_assert_uint_eq(a->eye_rays, b->eye_rays);
    ck_assert_uint_eq(a->eye_hits, b->eye_hits);
    ck_assert_uint_eq(a->reflection_rays, b->reflection_rays);
    ck_assert_uint_eq(a->refraction_rays, b->refraction_rays);
    ck_assert_uint_eq(a->shadow_rays, b->shadow_rays);
    if (rays_only) return;
    for (k = 0; k < RT_KIND_COUNT; k++) ck_assert_uint_eq(a->tests[k], b->tests[k]);
    ck_assert_uint_eq(a->node_visits, b->node_visits);
}

static float ref_pix[W * H * 3], shared_pix[W * H * 3], ref_small[SMALL_W * SMALL_H * 3];
static rt_ray rays[RAYS];
static rt_hit ref_hits[RAYS];
static rt_status ref_occ[RAYS];
static worker workers[THREADS];

/* Loads built-in `name`, renders the references on this thread, then runs
 * THREADS workers at once and compares. */
static void concurrent_equals_serial(const char *name, const rt_settings *st)
{
    rt_capacity cap = {0};
    rt_scene *s;
    rt_camera cam = {0};
    rt_image ref, shared, small;
    rt_stats ref_stats, ref_tiles, sum;
    pthread_t tid[THREADS];
    pthread_barrier_t start;
    int i, k;
    ck_assert_int_eq(rt_builtin_capacity(name, &cap), RT_OK);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_load_builtin(s, name, &cam), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ref.width = shared.width = W; ref.height = shared.height = H;
    ref.pixels = ref_pix; shared.pixels = shared_pix;
    small.width = SMALL_W; small.height = SMALL_H; small.pixels = ref_small;
    ck_assert_int_eq(rt_render(s, &cam, st, &ref, &ref_stats), RT_OK);
    ck_assert_int_eq(rt_render(s, &cam, st, &small, NULL), RT_OK);
    /* The workers' tiles, one after another on this thread. */
    memset(&ref_tiles, 0, sizeof ref_tiles);
    for (i = 0; i < TILES; i++) {
        int x0 = (i % TILES_X) * TILE, y0 = (i / TILES_X) * TILE;
        rt_stats t;
        ck_assert_int_eq(rt_render_tile(s, &cam, st, &shared, x0, y0, x0 + TILE, y0 + TILE, &t), RT_OK);
        rt_stats_add(&ref_tiles, &t);
    }
    make_rays(rays, cam.at);
    for (i = 0; i < RAYS; i++) {
        ck_assert_int_ge(rt_intersect(s, &rays[i], 0.0f, INFINITY, &ref_hits[i]), 0);
        ref_occ[i] = rt_occluded(s, &rays[i], 0.0f, INFINITY);
    }
    memset(shared_pix, 0, sizeof shared_pix);
    ck_assert_int_eq(pthread_barrier_init(&start, NULL, THREADS), 0);
    for (i = 0; i < THREADS; i++) {
        memset(&workers[i], 0, sizeof workers[i]);
        workers[i].s = s; workers[i].cam = &cam; workers[i].st = st; workers[i].shared = &shared;
        workers[i].rays = rays; workers[i].start = &start; workers[i].id = i;
        ck_assert_int_eq(pthread_create(&tid[i], NULL, run, &workers[i]), 0);
    }
    for (i = 0; i < THREADS; i++) ck_assert_int_eq(pthread_join(tid[i], NULL), 0);
    pthread_barrier_destroy(&start);
    memset(&sum, 0, sizeof sum);
    for (i = 0; i < THREADS; i++) {
        ck_assert_int_eq(workers[i].worst, RT_OK);
        rt_stats_add(&sum, &workers[i].tile_stats);
        ck_assert_msg(memcmp(workers[i].small, ref_small, sizeof ref_small) == 0, "thread %d: whole render differs", i);
        for (k = 0; k < RAYS; k++) {
            ck_assert_msg(memcmp(&workers[i].hits[k], &ref_hits[k], sizeof(rt_hit)) == 0, "thread %d ray %d: hit differs", i, k);
            ck_assert_int_eq(workers[i].occluded[k], ref_occ[k]);
        }
    }
    ck_assert_msg(memcmp(shared_pix, ref_pix, sizeof ref_pix) == 0, "tiled image differs from the serial render");
    stats_equal(&sum, &ref_stats, 1);
    stats_equal(&sum, &ref_tiles, 0);
}

START_TEST(default_scene_from_many_threads)
{
    rt_settings st;
    rt_settings_default(&st);
    st.aa = RT_AA_JITTER; st.spp = 2; st.filter = RT_FILTER_TENT;
    concurrent_equals_serial("default", &st);
}
END_TEST

START_TEST(area_lights_from_many_threads)
{
    rt_settings st;
    rt_settings_default(&st);
    st.light_samples = 3;
    st.light_sampling = RT_SAMPLE_JITTER;
    concurrent_equals_serial("lights", &st);
}
END_TEST

START_TEST(spd_corner_rays_from_many_threads)
{
    rt_settings st;
    rt_settings_default(&st);
    st.spd = 1;
    concurrent_equals_serial("mirrors", &st);
}
END_TEST

/* The tools layer's pool (what the CLI uses): any thread count gives the
 * serial image and stats; a cancel flag set before the start stops it. */
START_TEST(tools_pool_equals_serial)
{
    static const int32_t counts[] = {1, 3, 8};
    rt_capacity cap = {0};
    rt_scene *s;
    rt_camera cam = {0};
    rt_settings st;
    rt_image ref, img;
    rt_stats ref_stats, stats;
    volatile int cancel = 1;
    size_t i;
    ck_assert_int_eq(rt_builtin_capacity("lights", &cap), RT_OK);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_load_builtin(s, "lights", &cam), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    rt_settings_default(&st);
    st.light_samples = 2;
    ref.width = img.width = W; ref.height = img.height = H;
    ref.pixels = ref_pix; img.pixels = shared_pix;
    ck_assert_int_eq(rt_render(s, &cam, &st, &ref, &ref_stats), RT_OK);
    for (i = 0; i < sizeof counts / sizeof counts[0]; i++) {
        memset(shared_pix, 0, sizeof shared_pix);
        ck_assert_int_eq(wt_render_parallel(s, &cam, &st, &img, counts[i], &stats, NULL, NULL, NULL), RT_OK);
        ck_assert_msg(memcmp(shared_pix, ref_pix, sizeof ref_pix) == 0, "%d threads: image differs", (int)counts[i]);
        stats_equal(&stats, &ref_stats, 1);   /* the pool picks its tile size per thread count */
    }
    ck_assert_int_eq(wt_render_parallel(s, &cam, &st, &img, 4, NULL, NULL, NULL, &cancel), RT_ERR_CANCELLED);
}
END_TEST

static Suite *threads_suite(void)
{
    Suite *s = suite_create("threads");
    TCase *t = tcase_create("threads");
    tcase_add_test(t, default_scene_from_many_threads);
    tcase_add_test(t, area_lights_from_many_threads);
    tcase_add_test(t, spd_corner_rays_from_many_threads);
    tcase_add_test(t, tools_pool_equals_serial);
    tcase_set_timeout(t, 60);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(threads_suite)
