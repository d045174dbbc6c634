/* parallel.c -- the core is thread-agnostic; this renders its tiles on a
 * pthread pool.  Tiles are handed out by a shared counter, each tile's
 * stats kept in its own slot and summed in tile order at the end, so the
 * image and the ray counts are identical for any thread count (the work
 * counts follow the tile size, which the thread count picks). */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "whitted_tools.h"
#include "tiling.h"

/* Tiles are square, TILE_MAX on a side unless that leaves fewer than 8
 * per thread (load balance), down to TILE_MIN.  Large tiles matter in SPD
 * mode, where a tile of n x n pixels traces (n + 1)^2 corner rays and its
 * border row and column are traced again by the neighbours: 13% extra eye
 * ray trees at 16, 3% at 64. */
#define TILE_MAX 64
#define TILE_MIN 16

typedef struct {
    const rt_scene *s;
    const rt_camera *cam;
    const rt_settings *st;
    rt_image *img;
    tiling g;                       /* the region and its tiles */
    int32_t next;
    int32_t pixels_done, pixels_total;
    rt_stats *tile_stats;
    rt_status error;
    pthread_mutex_t lock;
    void (*progress)(int, int, void *);
    void *ud;
    volatile int *cancel;
} pool;

int32_t wt_cpu_count(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int32_t)n : 1;
}

/* The core's hook for one tile: adds the tile's new pixels to the pool's
 * count, reports it and passes the cancel flag on (read under the lock, as
 * the progress callback may set it). */
typedef struct { pool *p; int32_t last; } tile_hook;

static int32_t tile_progress(void *user, int32_t done, int32_t total)
{
    tile_hook *h = user;
    pool *p = h->p;
    int32_t stop;
    (void)total;
    pthread_mutex_lock(&p->lock);
    p->pixels_done += done - h->last;
    h->last = done;
    if (p->progress) p->progress(p->pixels_done, p->pixels_total, p->ud);
    stop = p->cancel && *p->cancel;
    pthread_mutex_unlock(&p->lock);
    return stop;
}

static void *worker(void *arg)
{
    pool *p = arg;
    int hooked = p->progress || p->cancel;
    for (;;) {
        int32_t t, r[4];
        tile_hook h;
        rt_status e;
        pthread_mutex_lock(&p->lock);
        t = (p->error || (p->cancel && *p->cancel)) ? p->g.total : p->next++;
        pthread_mutex_unlock(&p->lock);
        if (t >= p->g.total) break;
        tiling_rect(&p->g, t, r);
        h.p = p;
        h.last = 0;
        e = rt_render_tile_progress(p->s, p->cam, p->st, p->img, r[0], r[1], r[2], r[3],
                                    &p->tile_stats[t], hooked ? tile_progress : NULL, &h);
        if (e) {
            pthread_mutex_lock(&p->lock);
            if (!p->error) p->error = e;
            pthread_mutex_unlock(&p->lock);
        }
    }
    return NULL;
}

rt_status wt_render_parallel(const rt_scene *s, const rt_camera *cam, const rt_settings *st, rt_image *img,
                             int32_t threads, rt_stats *stats, void (*progress)(int, int, void *), void *ud,
                             volatile int *cancel)
{
    rt_status e = rt_render_check(s, cam, st, img, NULL, 0);
    if (e) return e;
    return wt_render_region(s, cam, st, img, 0, 0, img->width, img->height, threads, stats, progress, ud, cancel);
}

rt_status wt_render_region(const rt_scene *s, const rt_camera *cam, const rt_settings *st, rt_image *img,
                           int32_t x0, int32_t y0, int32_t x1, int32_t y1, int32_t threads, rt_stats *stats,
                           void (*progress)(int, int, void *), void *ud, volatile int *cancel)
{
    int32_t rw, rh, tile;
    pool p;
    pthread_t *tids;
    int i, started = 0;
    rt_status e = rt_render_check(s, cam, st, img, NULL, 0);
    if (e) return e;
    if (x0 < 0 || y0 < 0 || x1 > img->width || y1 > img->height || x0 >= x1 || y0 >= y1) return RT_ERR_RANGE;
    rw = x1 - x0;
    rh = y1 - y0;
    if (threads <= 0) threads = wt_cpu_count();
    if (threads > 256) threads = 256;
    memset(&p, 0, sizeof p);
    p.s = s; p.cam = cam; p.st = st; p.img = img;
    tile = TILE_MAX;
    while (tile > TILE_MIN && (long)((rw + tile - 1) / tile) * ((rh + tile - 1) / tile) < 8L * threads) tile /= 2;
    /* SPD mode on one thread: nothing to balance, so the region is one
     * tile and no corner ray tree is traced twice (the core's progress
     * hook still reports and cancels inside it).  Elsewhere pixels are
     * not shared and the tiles stay as they are. */
    if (threads == 1 && st->spd) tile = rw > rh ? rw : rh;
    tiling_init(&p.g, x0, y0, x1, y1, tile);
    p.pixels_total = rw * rh;
    p.progress = progress; p.ud = ud; p.cancel = cancel;
    p.tile_stats = calloc((size_t)p.g.total, sizeof *p.tile_stats);
    tids = calloc((size_t)threads, sizeof *tids);
    if (!p.tile_stats || !tids) { free(p.tile_stats); free(tids); return RT_ERR_NO_MEMORY; }
    pthread_mutex_init(&p.lock, NULL);
    for (i = 1; i < threads; i++)
        if (pthread_create(&tids[i], NULL, worker, &p) == 0) started++;
        else break;
    worker(&p);
    for (i = 1; i <= started; i++) pthread_join(tids[i], NULL);
    pthread_mutex_destroy(&p.lock);
    if (stats) {
        memset(stats, 0, sizeof *stats);
        for (i = 0; i < p.g.total; i++) rt_stats_add(stats, &p.tile_stats[i]);
    }
    e = p.error;
    if (!e && cancel && *cancel) e = RT_ERR_CANCELLED;
    free(p.tile_stats);
    free(tids);
    return e;
}

/* ---- rt_task_runner on pthreads: the build's tasks (rt_scene_commit_parallel).
 * A commit calls the runner a few dozen times (each level of the tree's
 * top, each chunked pass), so the threads are made once and kept: a
 * pool of workers that sleep on a condition variable between calls.  A
 * call takes the pool for itself (one call at a time; a call that finds
 * it taken, from another thread, makes its own threads as before), wakes
 * as many workers as its thread count asks for, runs tasks itself too,
 * and returns when every task has run and every worker that joined has
 * left.  Tasks are handed out by a shared counter, as before. */

#define POOL_MAX 255

typedef struct {
    rt_task_fn fn;
    void *ctx;
    int32_t count, next;
    pthread_mutex_t lock;
} task_pool;

static void run_tasks(task_pool *p)
{
    for (;;) {
        int32_t i;
        pthread_mutex_lock(&p->lock);
        i = p->next < p->count ? p->next++ : -1;
        pthread_mutex_unlock(&p->lock);
        if (i < 0) break;
        p->fn(p->ctx, i);
    }
}

static void *task_worker(void *arg)
{
    run_tasks(arg);
    return NULL;
}

/* The old way: threads made for this call alone. */
static void run_own_threads(rt_task_fn fn, void *ctx, int32_t count, int32_t threads)
{
    pthread_t tids[POOL_MAX + 1];
    task_pool p;
    int32_t started = 0, i;
    p.fn = fn; p.ctx = ctx; p.count = count; p.next = 0;
    pthread_mutex_init(&p.lock, NULL);
    for (i = 1; i < threads; i++)
        if (pthread_create(&tids[started], NULL, task_worker, &p) == 0) started++;
    run_tasks(&p);
    for (i = 0; i < started; i++) pthread_join(tids[i], NULL);
    pthread_mutex_destroy(&p.lock);
}

static struct {
    pthread_mutex_t busy;        /* held by the call that uses the pool */
    pthread_mutex_t lock;        /* the fields below */
    pthread_cond_t wake, done;
    task_pool *job;
    uint32_t generation;         /* a new job */
    int32_t count;               /* threads made */
    int32_t want, joined, left;  /* this job: workers asked for, come, gone */
    int quit;
    pthread_t tids[POOL_MAX];
} crew = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, PTHREAD_COND_INITIALIZER,
          NULL, 0, 0, 0, 0, 0, 0, {0}};

static void *pool_worker(void *arg)
{
    uint32_t seen = 0;
    (void)arg;
    pthread_mutex_lock(&crew.lock);
    for (;;) {
        task_pool *job;
        while (!crew.quit && (crew.generation == seen || crew.joined >= crew.want)) {
            seen = crew.generation;
            pthread_cond_wait(&crew.wake, &crew.lock);
        }
        if (crew.quit) break;
        seen = crew.generation;
        job = crew.job;
        crew.joined++;
        pthread_mutex_unlock(&crew.lock);
        run_tasks(job);
        pthread_mutex_lock(&crew.lock);
        if (++crew.left == crew.joined) pthread_cond_signal(&crew.done);
    }
    pthread_mutex_unlock(&crew.lock);
    return NULL;
}

/* A child of fork has none of the parent's workers (and the pool is not
 * busy there: only the forking thread lives on). */
static void pool_forked(void)
{
    pthread_mutex_init(&crew.busy, NULL);
    pthread_mutex_init(&crew.lock, NULL);
    pthread_cond_init(&crew.wake, NULL);
    pthread_cond_init(&crew.done, NULL);
    crew.count = 0;
    crew.job = NULL;
    crew.want = crew.joined = crew.left = 0;
}
static pthread_once_t pool_once = PTHREAD_ONCE_INIT;
static void pool_init(void) { pthread_atfork(NULL, NULL, pool_forked); }

/* At exit (or unload) the idle pool's workers are stopped and joined. */
__attribute__((destructor)) static void pool_stop(void)
{
    int32_t i, n;
    if (pthread_mutex_trylock(&crew.busy) != 0) return;
    pthread_mutex_lock(&crew.lock);
    crew.quit = 1;
    n = crew.count;
    pthread_cond_broadcast(&crew.wake);
    pthread_mutex_unlock(&crew.lock);
    for (i = 0; i < n; i++) pthread_join(crew.tids[i], NULL);
    crew.count = 0;
    pthread_mutex_unlock(&crew.busy);
}

void wt_task_runner(void *ud, rt_task_fn fn, void *ctx, int32_t count)
{
    task_pool p;
    int32_t threads = ud ? *(const int32_t *)ud : 0;
    if (threads <= 0) threads = wt_cpu_count();
    if (threads > count) threads = count;
    if (threads > POOL_MAX + 1) threads = POOL_MAX + 1;
    if (threads <= 1) {
        int32_t i;
        for (i = 0; i < count; i++) fn(ctx, i);
        return;
    }
    if (pthread_mutex_trylock(&crew.busy) != 0) {
        run_own_threads(fn, ctx, count, threads);
        return;
    }
    pthread_once(&pool_once, pool_init);
    p.fn = fn; p.ctx = ctx; p.count = count; p.next = 0;
    pthread_mutex_init(&p.lock, NULL);
    pthread_mutex_lock(&crew.lock);
    while (!crew.quit && crew.count < threads - 1 &&
           pthread_create(&crew.tids[crew.count], NULL, pool_worker, NULL) == 0)
        crew.count++;
    crew.job = &p;
    crew.want = threads - 1;
    crew.joined = crew.left = 0;
    crew.generation++;
    pthread_cond_broadcast(&crew.wake);
    pthread_mutex_unlock(&crew.lock);
    run_tasks(&p);
    /* No worker joins from here on; wait for those that did. */
    pthread_mutex_lock(&crew.lock);
    crew.want = 0;
    while (crew.left < crew.joined) pthread_cond_wait(&crew.done, &crew.lock);
    crew.job = NULL;
    pthread_mutex_unlock(&crew.lock);
    pthread_mutex_destroy(&p.lock);
    pthread_mutex_unlock(&crew.busy);
}

static int32_t build_threads = 0;
void wt_set_build_threads(int32_t threads) { build_threads = threads; }
int32_t wt_build_threads(void) { return build_threads > 0 ? build_threads : wt_cpu_count(); }

rt_status wt_scene_commit(rt_scene *s)
{
    int32_t threads = build_threads > 0 ? build_threads : wt_cpu_count();
    return threads == 1 ? rt_scene_commit(s) : rt_scene_commit_parallel(s, wt_task_runner, &threads);
}
