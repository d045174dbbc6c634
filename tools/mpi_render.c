/* mpi_render.c -- one image rendered by every rank of an MPI job.
 *
 * Rank 0 keeps the queue of square tiles.  A worker rank asks for as many
 * tiles as it has threads, renders them at once (one tile per thread,
 * rt_render_tile), sends each back as pixels plus its rt_stats, and asks
 * again; an empty answer ends it.  Rank 0 renders tiles too: its threads
 * take them from the same queue under a lock, while its main thread (the
 * only one that calls MPI, so MPI_THREAD_FUNNELED is enough) answers
 * requests and files results.  Each tile's stats sit in the tile's own
 * slot and are summed in tile order, so the ray counts, and the image, do
 * not depend on the number of ranks or threads (rt_render_tile's image
 * does not depend on the tiling).
 *
 * The ranks exchange raw rt_stats and floats: the job must run one build
 * of whitted on machines of one architecture, as MPI render jobs do. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <mpi.h>
#include "mpi_render.h"
#include "tiling.h"

static wt_mpi_report report;

const wt_mpi_report *wt_mpi_last_report(void) { return &report; }

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

#define TAG_REQUEST 1   /* worker -> 0: int32 tiles wanted */
#define TAG_WORK    2   /* 0 -> worker: int32 count, then count tile ids; 0 = done */
#define TAG_RESULT  3   /* worker -> 0: int32 tile, int32 status, rt_stats, pixels */
#define MAX_BATCH   256

typedef struct {
    const rt_scene *s;
    const rt_camera *cam;
    const rt_settings *st;
    rt_image *img;
    tiling t;                   /* the whole image (tiling.h) */
} tiled;

static void tile_rect(const tiled *g, int32_t t, int32_t r[4]) { tiling_rect(&g->t, t, r); }

static size_t tile_floats(const int32_t r[4]) { return (size_t)(r[2] - r[0]) * (size_t)(r[3] - r[1]) * 3; }

/* ---- rank 0: the queue, its own render threads, the answering loop */

typedef struct {
    tiled g;
    pthread_mutex_t lock;
    int32_t next, done;
    int stop;                   /* cancelled or failed: hand out no more */
    rt_status error;
    rt_stats *tile_stats;
    void (*progress)(int, int, void *);
    void *ud;
    volatile int *cancel;
} master;

/* Up to want tile ids from the queue; 0 when it is empty or stopped. */
static int32_t take_tiles(master *m, int32_t want, int32_t *ids)
{
    int32_t n = 0;
    pthread_mutex_lock(&m->lock);
    if (m->cancel && *m->cancel) m->stop = 1;
    while (!m->stop && n < want && m->next < m->g.t.total) ids[n++] = m->next++;
    pthread_mutex_unlock(&m->lock);
    return n;
}

static void tile_finished(master *m, rt_status e)
{
    pthread_mutex_lock(&m->lock);
    if (e && !m->error) { m->error = e; m->stop = 1; }
    m->done++;
    if (m->progress) m->progress(m->done, m->g.t.total, m->ud);
    pthread_mutex_unlock(&m->lock);
}

static void *master_worker(void *arg)
{
    master *m = arg;
    int32_t t, r[4];
    while (take_tiles(m, 1, &t)) {
        pthread_mutex_lock(&m->lock);
        report.tiles_rank0++;
        pthread_mutex_unlock(&m->lock);
        tile_rect(&m->g, t, r);
        tile_finished(m, rt_render_tile(m->g.s, m->g.cam, m->g.st, m->g.img, r[0], r[1], r[2], r[3],
                                        &m->tile_stats[t]));
    }
    return NULL;
}

static void file_result(master *m, const unsigned char *msg)
{
    int32_t t, e, r[4], y;
    size_t row;
    const float *px;
    memcpy(&t, msg, 4);
    memcpy(&e, msg + 4, 4);
    memcpy(&m->tile_stats[t], msg + 8, sizeof(rt_stats));
    px = (const float *)(const void *)(msg + 8 + sizeof(rt_stats));
    tile_rect(&m->g, t, r);
    row = (size_t)(r[2] - r[0]) * 3;
    for (y = r[1]; y < r[3]; y++)
        memcpy(m->g.img->pixels + ((size_t)y * (size_t)m->g.img->width + (size_t)r[0]) * 3,
               px + (size_t)(y - r[1]) * row, row * sizeof(float));
    tile_finished(m, (rt_status)e);
}

/* Blocking receives in Open MPI spin; the answering loop shares rank 0's
 * cores with its render threads, so it polls and naps instead. */
static void nap(void)
{
    struct timespec ts = {0, 100000};
    nanosleep(&ts, NULL);
}

static rt_status run_master(master *m, int32_t ranks, int32_t threads, size_t result_max)
{
    pthread_t tids[256];
    int32_t started = 0, i, workers = ranks - 1, pending = 0;
    unsigned char *msg = malloc(result_max);
    int32_t *ids = malloc(sizeof(int32_t) * (MAX_BATCH + 1));
    if (!msg || !ids) { free(msg); free(ids); return RT_ERR_NO_MEMORY; }
    /* With workers, rank 0's main thread answers them: one render thread
     * fewer than cores would leave its own core idle between messages,
     * so it keeps all of them. */
    for (i = 0; i < threads && i < 256; i++)
        if (pthread_create(&tids[i], NULL, master_worker, m) == 0) started++;
    if (!started) master_worker(m);
    while (workers > 0 || pending > 0) {
        int flag;
        MPI_Status ms;
        /* Interrupted (Ctrl-C, or mpirun's SIGTERM when another rank died):
         * stop at once, without waiting for tiles that may never come. */
        if (m->cancel && *m->cancel) { m->stop = 1; break; }
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &ms);
        if (!flag) { nap(); continue; }
        if (ms.MPI_TAG == TAG_REQUEST) {
            int32_t want;
            MPI_Recv(&want, 1, MPI_INT32_T, ms.MPI_SOURCE, TAG_REQUEST, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            if (want < 1) want = 1;
            if (want > MAX_BATCH) want = MAX_BATCH;
            ids[0] = take_tiles(m, want, ids + 1);
            MPI_Send(ids, ids[0] + 1, MPI_INT32_T, ms.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
            if (ids[0] == 0) workers--;
            pending += ids[0];
        } else {
            int n;
            MPI_Get_count(&ms, MPI_BYTE, &n);
            double t0;
            MPI_Recv(msg, n, MPI_BYTE, ms.MPI_SOURCE, TAG_RESULT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            t0 = now_ms();
            file_result(m, msg);
            report.assemble_ms += now_ms() - t0;
            report.bytes_received += (unsigned long long)n;
            pending--;
        }
    }
    for (i = 0; i < started; i++) pthread_join(tids[i], NULL);
    free(msg);
    free(ids);
    return RT_OK;
}

/* ---- worker ranks: a batch of tiles, one per thread, sent back */

typedef struct {
    const tiled *g;
    int32_t tile;
    unsigned char *msg;     /* the result message, rendered into */
    rt_image scratch;       /* the full-size image rt_render_tile writes into */
} job;

static void *render_job(void *arg)
{
    job *j = arg;
    int32_t r[4], y, e;
    size_t row;
    rt_stats stats;
    float *px = (float *)(void *)(j->msg + 8 + sizeof(rt_stats));
    tile_rect(j->g, j->tile, r);
    e = rt_render_tile(j->g->s, j->g->cam, j->g->st, &j->scratch, r[0], r[1], r[2], r[3], &stats);
    row = (size_t)(r[2] - r[0]) * 3;
    for (y = r[1]; y < r[3]; y++)
        memcpy(px + (size_t)(y - r[1]) * row,
               j->scratch.pixels + ((size_t)y * (size_t)j->scratch.width + (size_t)r[0]) * 3, row * sizeof(float));
    memcpy(j->msg, &j->tile, 4);
    memcpy(j->msg + 4, &e, 4);
    memcpy(j->msg + 8, &stats, sizeof stats);
    return NULL;
}

static rt_status run_worker(const tiled *g, int32_t threads, size_t result_max, rt_image *scratch)
{
    int32_t ids[MAX_BATCH + 1], i;
    job *jobs;
    pthread_t *tids;
    if (threads > MAX_BATCH) threads = MAX_BATCH;
    jobs = calloc((size_t)threads, sizeof *jobs);
    tids = calloc((size_t)threads, sizeof *tids);
    if (!jobs || !tids) { free(jobs); free(tids); return RT_ERR_NO_MEMORY; }
    for (i = 0; i < threads; i++) {
        jobs[i].g = g;
        jobs[i].scratch = *scratch;
        if (!(jobs[i].msg = malloc(result_max))) threads = i;
    }
    for (;;) {
        int32_t want = threads > 0 ? threads : 1;
        MPI_Request rq;
        int done = 0;
        MPI_Send(&want, 1, MPI_INT32_T, 0, TAG_REQUEST, MPI_COMM_WORLD);
        /* Polled, not a blocking receive: Open MPI's spins, and on a busy
         * machine rank 0 may take milliseconds to be scheduled and answer;
         * a spinning worker would burn that time (measured: +42% CPU for
         * 3 ranks at load 14 before). */
        MPI_Irecv(ids, MAX_BATCH + 1, MPI_INT32_T, 0, TAG_WORK, MPI_COMM_WORLD, &rq);
        for (;;) {
            MPI_Test(&rq, &done, MPI_STATUS_IGNORE);
            if (done) break;
            nap();
        }
        if (ids[0] == 0) break;
        for (i = 0; i < ids[0]; i++) jobs[i].tile = ids[1 + i];
        for (i = 1; i < ids[0]; i++)
            if (pthread_create(&tids[i], NULL, render_job, &jobs[i])) render_job(&jobs[i]), tids[i] = 0;
        render_job(&jobs[0]);
        for (i = 1; i < ids[0]; i++)
            if (tids[i]) pthread_join(tids[i], NULL);
        for (i = 0; i < ids[0]; i++) {
            int32_t r[4];
            tile_rect(g, jobs[i].tile, r);
            MPI_Send(jobs[i].msg, (int)(8 + sizeof(rt_stats) + tile_floats(r) * sizeof(float)), MPI_BYTE, 0,
                     TAG_RESULT, MPI_COMM_WORLD);
        }
    }
    for (i = 0; i < threads; i++) free(jobs[i].msg);
    free(jobs);
    free(tids);
    return RT_OK;
}

rt_status wt_mpi_render(const rt_scene *s, const rt_camera *cam, const rt_settings *st, rt_image *img,
                        int32_t tile, int32_t threads, rt_stats *stats,
                        void (*progress)(int, int, void *), void *ud, volatile int *cancel)
{
    int rank, ranks;
    tiled g;
    size_t result_max;
    rt_status e = rt_render_check(s, cam, st, img, NULL, 0), worst;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    if (e) return e;
    if (threads <= 0) threads = wt_cpu_count();
    if (tile < 1) tile = WT_MPI_TILE;
    g.s = s; g.cam = cam; g.st = st; g.img = img;
    tiling_init(&g.t, 0, 0, img->width, img->height, tile);
    result_max = 8 + sizeof(rt_stats) + (size_t)tile * (size_t)tile * 3 * sizeof(float);
    memset(&report, 0, sizeof report);
    report.ranks = ranks;
    report.tile = tile;
    report.tiles = g.t.total;
    if (rank == 0) {
        master m;
        int32_t i;
        memset(&m, 0, sizeof m);
        m.g = g;
        m.progress = progress; m.ud = ud; m.cancel = cancel;
        m.tile_stats = calloc((size_t)g.t.total, sizeof *m.tile_stats);
        if (!m.tile_stats) e = RT_ERR_NO_MEMORY;
        pthread_mutex_init(&m.lock, NULL);
        if (!e) e = run_master(&m, ranks, threads, result_max);
        pthread_mutex_destroy(&m.lock);
        if (!e) e = m.error;
        if (!e && m.stop) e = RT_ERR_CANCELLED;    /* cancelled, as wt_render_parallel reports it */
        if (!e && stats) {
            memset(stats, 0, sizeof *stats);
            for (i = 0; i < g.t.total; i++) rt_stats_add(stats, &m.tile_stats[i]);
        }
        free(m.tile_stats);
    } else {
        e = run_worker(&g, threads, result_max, img);
    }
    /* Rank 0 interrupted returns at once (whitted-mpi then ends the job
     * with MPI_Abort); otherwise every rank returns the same status. */
    if (rank == 0 && e == RT_ERR_CANCELLED) return e;
    MPI_Allreduce(&e, &worst, 1, MPI_INT32_T, MPI_MIN, MPI_COMM_WORLD);
    return worst;
}
