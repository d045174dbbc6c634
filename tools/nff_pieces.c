/* nff_pieces.c -- an NFF text read on several threads: the pieces
 * (rt_nff_read_piece) on wt_task_runner's threads while this thread loads
 * them in file order (rt_load_nff_pieces), pipelined, so the load's own
 * thread mostly adds what the others read.  It reads pieces too whenever
 * the next is not ready: on 2 cores both read, one of them adds; and it
 * never waits: a piece another thread has not finished, with nothing
 * else left to read, it reads again itself.  Blocks are a ring of
 * SLOTS_PER_THREAD per thread: memory stays a few MB whatever the file. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include "whitted_tools.h"

#define PIECE_BYTES ((size_t)512 << 10)   /* text per piece */
#define SEEK_BYTES ((size_t)64 << 10)     /* how far a piece's start looks for a `p` line */
#define SLOTS_PER_THREAD 6

typedef struct {
    const char *text;
    size_t len;
    int32_t n, slots;
    size_t slot_bytes;
    unsigned char *mem;
    int32_t *held;             /* the piece a slot holds, read (-1: none) */
    unsigned char *busy;       /* a slot being read into */
    unsigned char *own;        /* the load's own block, for a piece another thread is slow to read */
    pthread_mutex_t lock;
    pthread_cond_t change;
    int32_t next;              /* the next piece no one reads yet */
    int32_t want;              /* the piece the load asked for last: slots of those before are free */
    int stop;
    wt_nff_piece_load load;
    void *load_ctx;
    int result;
} crew;

/* Where piece k begins: at a line that starts with "p " at or after
 * k * PIECE_BYTES (the reader's fast case), else at a line start. */
static size_t piece_begin(const crew *c, int32_t k)
{
    size_t at = (size_t)k * PIECE_BYTES, seek_end, first = 0, q;
    const char *t = c->text;
    if (k <= 0) return 0;
    if (k >= c->n || at >= c->len) return c->len;
    seek_end = at + SEEK_BYTES < c->len ? at + SEEK_BYTES : c->len;
    for (q = at - 1; q < seek_end;) {
        const char *nl = memchr(t + q, '\n', seek_end - q);
        if (!nl) break;
        at = (size_t)(nl - t) + 1;
        if (!first) first = at;
        if (at + 1 < c->len && t[at] == 'p' && t[at + 1] == ' ') return at;
        q = at;
    }
    if (first) return first;
    {
        const char *nl = memchr(t + seek_end - 1, '\n', c->len - (seek_end - 1));
        return nl ? (size_t)(nl - t) + 1 : c->len;
    }
}

static unsigned char *slot_of(crew *c, int32_t k) { return c->mem + (size_t)(k % c->slots) * c->slot_bytes; }

/* Reads piece k into block (the lock not held). */
static void read_into(crew *c, int32_t k, unsigned char *block)
{
    size_t b = piece_begin(c, k), e = piece_begin(c, k + 1);
    if (e < b) e = b;
    /* cannot fail: the block is aligned and large enough */
    rt_nff_read_piece(c->text, c->len, b, e, block, c->slot_bytes);
}

/* Reads piece k into its slot; with the lock held on entry and return. */
static void read_one(crew *c, int32_t k)
{
    int32_t i = k % c->slots;
    c->busy[i] = 1;
    c->held[i] = -1;
    pthread_mutex_unlock(&c->lock);
    read_into(c, k, slot_of(c, k));
    pthread_mutex_lock(&c->lock);
    c->busy[i] = 0;
    c->held[i] = k;
    pthread_cond_broadcast(&c->change);
}

/* The next piece for a reader, or -1: its slot must be free (the load
 * has asked for the piece that held it before, or one after, and no
 * thread is still reading into it). */
static int32_t claim(crew *c)
{
    if (c->stop || c->next >= c->n || c->next >= c->want + c->slots || c->busy[c->next % c->slots]) return -1;
    return c->next++;
}

static const void *get_piece(void *ud, int32_t k)
{
    crew *c = ud;
    const void *r;
    pthread_mutex_lock(&c->lock);
    c->want = k;
    pthread_cond_broadcast(&c->change);
    for (;;) {
        int32_t j;
        if (c->held[k % c->slots] == k) break;
        if ((j = claim(c)) >= 0) { read_one(c, j); continue; }
        /* Piece k is another thread's, still being read, and there is
         * nothing else to do: read it again here rather than wait (on a
         * loaded machine that thread may not get a core for a while;
         * its copy is left unread). */
        pthread_mutex_unlock(&c->lock);
        read_into(c, k, c->own);
        return c->own;
    }
    r = slot_of(c, k);
    pthread_mutex_unlock(&c->lock);
    return r;
}

static void task(void *ctx, int32_t index)
{
    crew *c = ctx;
    if (index == 0) {
        c->result = c->load(c->load_ctx, c->n, get_piece, c);
        pthread_mutex_lock(&c->lock);
        c->stop = 1;
        pthread_cond_broadcast(&c->change);
        pthread_mutex_unlock(&c->lock);
        return;
    }
    pthread_mutex_lock(&c->lock);
    while (!c->stop && c->next < c->n) {
        int32_t j = claim(c);
        if (j >= 0) read_one(c, j);
        else pthread_cond_wait(&c->change, &c->lock);
    }
    pthread_mutex_unlock(&c->lock);
}

int wt_nff_read_parallel(const char *text, size_t len, int32_t threads, wt_nff_piece_load load, void *ctx)
{
    crew c;
    int32_t i;
    if (threads <= 0) threads = wt_cpu_count();
    if (threads <= 1 || len < 2 * PIECE_BYTES) return load(ctx, 0, NULL, NULL);
    memset(&c, 0, sizeof c);
    c.text = text;
    c.len = len;
    c.n = (int32_t)((len + PIECE_BYTES - 1) / PIECE_BYTES);
    c.slots = SLOTS_PER_THREAD * threads;
    /* A piece is at most PIECE_BYTES + SEEK_BYTES but for lines that long */
    c.slot_bytes = (rt_nff_piece_bytes(PIECE_BYTES + SEEK_BYTES) + 63) & ~(size_t)63;
    c.mem = malloc(c.slot_bytes * (size_t)(c.slots + 1));
    c.held = malloc(sizeof *c.held * (size_t)c.slots);
    c.busy = calloc((size_t)c.slots, 1);
    if (!c.mem || !c.held || !c.busy) {
        free(c.mem);
        free(c.held);
        free(c.busy);
        return load(ctx, 0, NULL, NULL);
    }
    c.own = c.mem + c.slot_bytes * (size_t)c.slots;
    for (i = 0; i < c.slots; i++) c.held[i] = -1;
    pthread_mutex_init(&c.lock, NULL);
    pthread_cond_init(&c.change, NULL);
    c.load = load;
    c.load_ctx = ctx;
    wt_task_runner(&threads, task, &c, threads);
    pthread_cond_destroy(&c.change);
    pthread_mutex_destroy(&c.lock);
    free(c.mem);
    free(c.held);
    free(c.busy);
    return c.result;
}
