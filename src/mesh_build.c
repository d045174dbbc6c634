/* mesh_build.c -- each mesh's own tree, built at commit straight into
 * NODE_W-wide nodes (Wald et al., "Embree", 2014: a wide node opens its
 * largest child by binned SAH until it has NODE_W), with leaves packed
 * lane by lane into blocks of four triangles.
 *
 * Memory is the point: a mesh costs its vertices and indices, one block
 * lane (40 bytes) per triangle and at most mesh_node_budget() nodes,
 * sized before the tree exists.  The budget is handed down the tree in
 * proportion to triangle counts; a subtree whose share is used up becomes
 * one larger leaf.  The build needs no scratch of its own: the triangle
 * order (refs, 4 bytes each) and the SAH boxes (24) live in the space the
 * blocks (40 bytes a lane) take once the tree is done, and lane i is the
 * i-th triangle of that order, so a leaf is the lane range of its refs
 * (leaves share blocks; the test masks the other lanes).  fill_blocks
 * writes the blocks from the last down, which never overwrites a ref not
 * yet read.
 *
 * In parallel (rt_scene_commit_parallel): a node's budget is also its
 * range of node numbers (the node, then each inner child's share in slot
 * order), so the numbering does not depend on the order nodes are built
 * in.  The top wide levels are built breadth first, the root's splits
 * with their passes in chunk tasks (sah_build.c) and the nodes of the
 * levels below as a task each, until a level has MESH_TASKS nodes; each
 * then builds its subtree as one task.  The boxes pass and the block fill are
 * chunk tasks too.  The tree is the same for any runner. */
#include <string.h>
#include "scene_layout.h"
#if CONFIG_SSE2
#include <emmintrin.h>
#endif

#define LEAF_MAX 4
#define MESH_TASKS 16          /* subtrees handed out: enough to balance unequal ones */
#define BOX_CHUNK 65536u        /* triangles per task of the boxes pass and the block fill */
#define MAX_BOX_CHUNKS 256u

typedef struct {
    rt_scene *s;
    const prim_mesh *m;
    uint32_t *refs;         /* mesh-local triangle indices, tree order (in the blocks' space) */
    bvh_box *boxes;         /* boxes[i] is refs[i]'s (in the blocks' space too) */
    wide_node *nodes;
} builder;

static float box_area(const bvh_box *b)
{
    float x = b->hi[0] - b->lo[0], y = b->hi[1] - b->lo[1], z = b->hi[2] - b->lo[2];
    if (!(x >= 0)) return 0;
    return x * y + y * z + z * x;
}

static float box_centre(const bvh_box *b, int a) { return 0.5f * (b->lo[a] + b->hi[a]); }

static void grow_centre(bvh_box *cb, const bvh_box *b)
{
    int a;
    for (a = 0; a < 3; a++) {
        float c = box_centre(b, a);
        if (c < cb->lo[a]) cb->lo[a] = c;
        if (c > cb->hi[a]) cb->hi[a] = c;
    }
}

static void range_bounds(const builder *b, uint32_t begin, uint32_t end, bvh_box *box, bvh_box *cb)
{
    uint32_t i;
    box_empty(box);
    box_empty(cb);
    for (i = begin; i < end; i++) {
        box_grow(box, &b->boxes[i]);
        grow_centre(cb, &b->boxes[i]);
    }
}

/* Binned SAH split of [begin, end) (centroid bounds cb):
 * the split index, or begin if a leaf is cheaper.  Reorders refs and
 * boxes; a split that partitioned gives the two sides' bounds and
 * centroid bounds in kid and kid_cb and returns 1 in *bounded (the
 * halving fallbacks leave them to the caller).  The plane and partition
 * are sah_build.c's (SIMD bins, the same arithmetic as the scalar rule;
 * a big range's passes as tasks through run). */
static uint32_t split(builder *b, uint32_t begin, uint32_t end, const bvh_box *cb, const sah_runner *run,
                      bvh_box kid[2], bvh_box kid_cb[2], int *bounded)
{
    uint32_t mid, n = end - begin, tris[2], sphs[2];
    sah_plane p;
    *bounded = 0;
    /* Up to LEAF_MAX triangles are one block (leaf cost 1): the threshold
     * below is then 0, which no split's cost is under, so they are a leaf
     * without binning. */
    if (n <= LEAF_MAX) return begin;
    rti_sah_best_plane(b->boxes, NULL, begin, end, cb, n, 0, run, &p);
    if (p.axis < 0) return begin + n / 2;   /* every centroid equal: halve the list */
    mid = rti_sah_partition(b->boxes, b->refs, 0, begin, end, cb, &p, run, kid, kid_cb, tris, sphs);
    if (mid == begin || mid == end) return begin + n / 2;
    *bounded = 1;
    return mid;
}

typedef struct { uint32_t begin, end; bvh_box box, cb; int leaf; } child_range;
/* A node to build: its number, references, the budget that is also its
 * range of node numbers [node, node + budget), bounds and centroid bounds. */
typedef struct { uint32_t node, begin, end, budget, depth; bvh_box box, cb; } task;

static void slot_empty(wide_node *n, int i)
{
    n->b[0][i] = n->b[1][i] = n->b[2][i] = INFINITY;
    n->b[3][i] = n->b[4][i] = n->b[5][i] = -INFINITY;
    n->child[i] = NO_REF;
    n->count[i] = 0;
}

/* Node numbers the tree does not use: empty nodes, so the heap's bytes
 * are a function of the mesh alone (a rebuild equals a fresh build) and
 * the refit's bottom-up walk passes over them. */
static void clear_nodes(wide_node *n, uint32_t count)
{
    uint32_t i;
    int k;
    for (i = 0; i < count; i++)
        for (k = 0; k < NODE_W; k++) slot_empty(&n[i], k);
}

/* Builds node t.node over [t.begin, t.end); its inner children go to
 * out (at most NODE_W), their count is returned. */
static int build_node(builder *b, const task *t, const sah_runner *run, task *out)
{
    child_range c[NODE_W];
    wide_node *n = &b->nodes[t->node];
    uint32_t inner_tris = 0, acc = 0, spare = t->budget - 1, at = t->node + 1;
    bvh_box kid[2], kid_cb[2];
    int k = 1, i, bounded, made = 0;
    c[0].begin = t->begin; c[0].end = t->end; c[0].leaf = 0;
    c[0].box = t->box; c[0].cb = t->cb;
    while (k < NODE_W) {
        int best = -1;
        float area = -1;
        uint32_t mid;
        for (i = 0; i < k; i++)
            if (!c[i].leaf && box_area(&c[i].box) > area) { area = box_area(&c[i].box); best = i; }
        if (best < 0) break;
        mid = split(b, c[best].begin, c[best].end, &c[best].cb, run, kid, kid_cb, &bounded);
        if (mid == c[best].begin) { c[best].leaf = 1; continue; }
        c[k].begin = mid; c[k].end = c[best].end; c[k].leaf = 0;
        c[best].end = mid;
        if (bounded) {
            c[best].box = kid[0]; c[best].cb = kid_cb[0];
            c[k].box = kid[1]; c[k].cb = kid_cb[1];
        } else {
            range_bounds(b, c[best].begin, c[best].end, &c[best].box, &c[best].cb);
            range_bounds(b, c[k].begin, c[k].end, &c[k].box, &c[k].cb);
        }
        k++;
    }
    /* Children the opening did not reach: small ones may be leaves. */
    for (i = 0; i < k; i++)
        if (!c[i].leaf && c[i].end - c[i].begin <= LEAF_MAX &&
            split(b, c[i].begin, c[i].end, &c[i].cb, NULL, kid, kid_cb, &bounded) == c[i].begin)
            c[i].leaf = 1;
    for (i = 0; i < k; i++)
        if (!c[i].leaf) inner_tris += c[i].end - c[i].begin;
    if (!inner_tris) clear_nodes(n + 1, spare);
    for (i = 0; i < NODE_W; i++) {
        uint32_t share, cnt;
        int a;
        if (i >= k) { slot_empty(n, i); continue; }
        for (a = 0; a < 3; a++) { n->b[a][i] = c[i].box.lo[a]; n->b[3 + a][i] = c[i].box.hi[a]; }
        cnt = c[i].end - c[i].begin;
        share = 0;
        if (!c[i].leaf) {
            /* Cumulative rounding: the shares add up to spare exactly. */
            share = (uint32_t)((uint64_t)spare * (acc + cnt) / inner_tris - (uint64_t)spare * acc / inner_tris);
            acc += cnt;
        }
        if (c[i].leaf || share == 0 || t->depth + 1 >= MAX_TREE_DEPTH) {
            n->child[i] = c[i].begin;   /* its first lane */
            n->count[i] = cnt;
            clear_nodes(b->nodes + at, share);
            at += share;
            continue;
        }
        n->child[i] = at;
        n->count[i] = 0;
        out[made].node = at;
        out[made].begin = c[i].begin;
        out[made].end = c[i].end;
        out[made].budget = share;
        out[made].depth = t->depth + 1;
        out[made].box = c[i].box;
        out[made].cb = c[i].cb;
        made++;
        at += share;
    }
    return made;
}

/* The subtree under root, depth first, on the calling thread. */
static void build_subtree(builder *b, const task *root)
{
    task stack[(NODE_W - 1) * MAX_TREE_DEPTH + 8];
    int top = 0;
    stack[top++] = *root;
    while (top > 0) {
        task t = stack[--top];
        top += build_node(b, &t, NULL, stack + top);
    }
}

/* ---- the mesh's build as tasks */

typedef struct {
    builder *b;
    task *level;            /* the nodes of a top level */
    int32_t *small;         /* those built as a task each (all but a root), largest first */
    int32_t *order;         /* the subtrees, largest first */
    task *kids;             /* NODE_W per node of the level */
    int *made;
    /* the boxes pass and the block fill */
    uint32_t n, chunks, k0, k1;
    tri4_block *blocks;
    bvh_box box[MAX_BOX_CHUNKS], cb[MAX_BOX_CHUNKS];
} mesh_job;

static void node_task(void *ctx, int32_t i)
{
    mesh_job *j = ctx;
    int32_t k = j->small[i];
    j->made[k] = build_node(j->b, &j->level[k], NULL, j->kids + NODE_W * k);
}

static void subtree_task(void *ctx, int32_t i)
{
    mesh_job *j = ctx;
    build_subtree(j->b, &j->level[j->order[i]]);
}

static void tri_box(const rt_vec3 v[3], bvh_box *bx)
{
    int a;
    for (a = 0; a < 3; a++) {
        float p = (&v[0].x)[a], q = (&v[1].x)[a], r = (&v[2].x)[a];
        float lo = p < q ? p : q, hi = p > q ? p : q;
        bx->lo[a] = r < lo ? r : lo;
        bx->hi[a] = r > hi ? r : hi;
    }
}

/* Boxes of triangles [chunk's range), every triangle valid: lane i is
 * triangle i. */
static void box_task(void *ctx, int32_t c)
{
    mesh_job *j = ctx;
    uint32_t i = (uint32_t)((uint64_t)j->n * (uint32_t)c / j->chunks);
    uint32_t e = (uint32_t)((uint64_t)j->n * ((uint32_t)c + 1) / j->chunks);
    builder *b = j->b;
    bvh_box box, cb;
    box_empty(&box);
    box_empty(&cb);
#if CONFIG_SSE2
    {
        /* tri_box, box_grow and grow_centre on the three axes at once:
         * each `x < y ? x : y` is minps(x, y) (and maxps for >), lane by
         * lane, so the same boxes and bounds.  The loads stay inside v. */
        __m128 blo = _mm_set1_ps(INFINITY), bhi = _mm_set1_ps(-INFINITY), clo = blo, chi = bhi;
        float l[4], h[4];
        for (; i < e; i++) {
            rt_vec3 v[3];
            __m128 p, q, r, lo, hi, ce;
            rti_mesh_triangle(b->s, b->m, i, v);
            p = _mm_loadu_ps(&v[0].x);
            q = _mm_loadu_ps(&v[1].x);
            r = _mm_loadu_ps(&v[1].z);
            r = _mm_shuffle_ps(r, r, _MM_SHUFFLE(3, 3, 2, 1));   /* v[2] */
            lo = _mm_min_ps(r, _mm_min_ps(p, q));
            hi = _mm_max_ps(r, _mm_max_ps(p, q));
            _mm_storeu_ps(l, lo);
            _mm_storeu_ps(h, hi);
            memcpy(b->boxes[i].lo, l, sizeof b->boxes[i].lo);
            memcpy(b->boxes[i].hi, h, sizeof b->boxes[i].hi);
            b->refs[i] = i;
            blo = _mm_min_ps(lo, blo);
            bhi = _mm_max_ps(hi, bhi);
            ce = _mm_mul_ps(_mm_set1_ps(0.5f), _mm_add_ps(lo, hi));
            clo = _mm_min_ps(ce, clo);
            chi = _mm_max_ps(ce, chi);
        }
        _mm_storeu_ps(l, blo);
        _mm_storeu_ps(h, bhi);
        memcpy(box.lo, l, sizeof box.lo);
        memcpy(box.hi, h, sizeof box.hi);
        _mm_storeu_ps(l, clo);
        _mm_storeu_ps(h, chi);
        memcpy(cb.lo, l, sizeof cb.lo);
        memcpy(cb.hi, h, sizeof cb.hi);
    }
#endif
    for (; i < e; i++) {
        rt_vec3 v[3];
        rti_mesh_triangle(b->s, b->m, i, v);
        tri_box(v, &b->boxes[i]);
        b->refs[i] = i;
        box_grow(&box, &b->boxes[i]);
        grow_centre(&cb, &b->boxes[i]);
    }
    j->box[c] = box;
    j->cb[c] = cb;
}

/* Block k of the tree order: lane i is triangle refs[i]; lanes past the
 * last triangle stay empty. */
static void fill_block(const builder *b, tri4_block *blocks, uint32_t n, uint32_t k)
{
    uint32_t tri[4];
    tri4_block blk;
    int l, a;
    for (l = 0; l < 4; l++) tri[l] = 4 * k + (uint32_t)l < n ? b->refs[4 * k + (uint32_t)l] : NO_REF;
    memset(&blk, 0, sizeof blk);
    for (l = 0; l < 4; l++) {
        rt_vec3 v[3];
        blk.tri[l] = tri[l];
        if (tri[l] == NO_REF) continue;
        rti_mesh_triangle(b->s, b->m, tri[l], v);
        for (a = 0; a < 3; a++) {
            blk.v[3 * a][l] = v[a].x;
            blk.v[3 * a + 1][l] = v[a].y;
            blk.v[3 * a + 2][l] = v[a].z;
        }
    }
    memcpy(&blocks[k], &blk, sizeof blk);
}

static void fill_task(void *ctx, int32_t c)
{
    mesh_job *j = ctx;
    uint32_t span = j->k1 - j->k0, k = j->k0 + (uint32_t)((uint64_t)span * (uint32_t)c / j->chunks);
    uint32_t e = j->k0 + (uint32_t)((uint64_t)span * ((uint32_t)c + 1) / j->chunks);
    for (; k < e; k++) fill_block(j->b, j->blocks, j->n, k);
}

/* The tree is built: the blocks from the refs.  Block k covers bytes
 * [160 k, 160 k + 160) of the space where refs[j] sits at byte 4 j and
 * reads refs 4 k .. 4 k + 3 (bytes 16 k on).  So blocks [k0, k1) with
 * k1 <= 10 k0 overwrite only refs of lanes >= 40 k0 >= 4 k1, which none
 * of them reads: they are filled together, as tasks, from the last
 * blocks down (blocks from k1 on are done and read nothing below); the
 * first few, and block 0 (its own four refs, read before it is written),
 * one after another.  The boxes (after the refs) are dead by now. */
static void fill_blocks(mesh_job *j, const sah_runner *run, uint32_t n, uint32_t count)
{
    uint32_t k1 = count, k;
    j->n = n;
    while (k1 > 64) {
        uint32_t k0 = (k1 + 9) / 10, span;
        j->k0 = k0;
        j->k1 = k1;
        span = k1 - k0;
        j->chunks = span / (BOX_CHUNK / 4) + 1;
        if (j->chunks > MAX_BOX_CHUNKS) j->chunks = MAX_BOX_CHUNKS;
        rti_sah_run(run, fill_task, j, (int32_t)j->chunks);
        k1 = k0;
    }
    for (k = k1; k-- > 0;) fill_block(j->b, j->blocks, n, k);
}

/* ---- leaves that do not straddle blocks
 *
 * The tree's leaves are lane ranges in the order of the refs, so a leaf
 * of four that starts at lane 4 k + 2 needs two block tests and five or
 * six cache lines instead of three.  Here the leaves are laid out again:
 * by count mod 4 (its class), a leaf of class 1 is followed by one of
 * class 3 and the other way round, one of class 2 by another, so every
 * block boundary falls between leaves; a block is started by the leaf
 * earliest in the old order, so leaves stay near their neighbours.  The
 * leaves a class has in excess (|#1 - #3|, an odd one of class 2) go
 * last, where they may straddle.  The lanes stay a permutation of
 * [0, n): the blocks, the tree and its boxes keep their size and shape,
 * only each leaf slot's first lane moves, and a leaf's triangles keep
 * their order, so every hit, test count and node visit is the same. */
typedef struct {
    wide_node *nodes;
    const uint32_t *slot_at;    /* slot + 1 of the leaf starting at each lane, else 0 */
    const uint32_t *refs;
    uint32_t *out;              /* the refs in the new lane order */
    uint32_t n, cursor;
    uint32_t head[4], left[4];  /* per class: next leaf to place (n: none), how many still to */
} packer;

static uint32_t leaf_count_at(const packer *k, uint32_t lane)
{
    uint32_t slot = k->slot_at[lane] - 1;
    return k->nodes[slot / NODE_W].count[slot % NODE_W];
}

/* The first leaf of class c from lane on (n: none). */
static uint32_t next_of_class(const packer *k, uint32_t lane, int c)
{
    while (lane < k->n && (int)(leaf_count_at(k, lane) % 4) != c) lane += leaf_count_at(k, lane);
    return lane;
}

static void pack_emit(packer *k, uint32_t first)
{
    uint32_t slot = k->slot_at[first] - 1, count = leaf_count_at(k, first);
    memcpy(k->out + k->cursor, k->refs + first, sizeof(uint32_t) * count);
    k->nodes[slot / NODE_W].child[slot % NODE_W] = k->cursor;
    k->cursor += count;
}

static void pack_leaves(builder *b, uint32_t n, uint32_t node_count)
{
    /* Scratch in the dead boxes (24 bytes a lane): the leaf slot that
     * starts at each lane, then the refs in their new order. */
    uint32_t *slot_at = (uint32_t *)(void *)b->boxes, i, l, seen[4] = {0, 0, 0, 0}, kept[4], pairs;
    packer k;
    int j, c;
    if (n <= 4) return;
    memset(slot_at, 0, sizeof(uint32_t) * n);
    for (i = 0; i < node_count; i++)
        for (j = 0; j < NODE_W; j++)
            if (b->nodes[i].count[j] && b->nodes[i].child[j] != NO_REF)
                slot_at[b->nodes[i].child[j]] = i * NODE_W + (uint32_t)j + 1;
    k.nodes = b->nodes;
    k.slot_at = slot_at;
    k.refs = b->refs;
    k.out = slot_at + n;
    k.n = n;
    k.cursor = 0;
    for (l = 0; l < n; l += leaf_count_at(&k, l)) seen[leaf_count_at(&k, l) % 4]++;
    pairs = seen[1] < seen[3] ? seen[1] : seen[3];
    kept[0] = seen[0];
    kept[1] = kept[3] = pairs;
    kept[2] = seen[2] & ~1u;
    for (c = 0; c < 4; c++) {
        k.left[c] = kept[c];
        k.head[c] = kept[c] ? next_of_class(&k, 0, c) : n;
    }
    for (;;) {
        uint32_t gap = (4 - k.cursor % 4) % 4;
        int pick = -1;
        if (gap && k.left[gap]) pick = (int)gap;   /* fills the block exactly */
        else
            for (c = 0; c < 4; c++)
                if (k.left[c] && (pick < 0 || k.head[c] < k.head[pick])) pick = c;
        if (pick < 0) break;
        pack_emit(&k, k.head[pick]);
        if (--k.left[pick]) k.head[pick] = next_of_class(&k, k.head[pick] + leaf_count_at(&k, k.head[pick]), pick);
    }
    /* The excess last, in the old order: each class's leaves after the
     * first kept[c], which are placed. */
    for (c = 0; c < 4; c++) seen[c] = 0;
    for (l = 0; l < n; l += leaf_count_at(&k, l)) {
        c = (int)(leaf_count_at(&k, l) % 4);
        if (++seen[c] > kept[c]) pack_emit(&k, l);
    }
    memcpy(b->refs, k.out, sizeof(uint32_t) * n);
}

/* Units of the heap a mesh of n valid triangles may need at most. */
static uint64_t mesh_units(uint32_t n)
{
    return n ? (uint64_t)mesh_node_budget(n) * MESH_NODE_UNITS + (uint64_t)mesh_block_need(n) * MESH_BLOCK_UNITS : 0;
}

static void build_mesh(rt_scene *s, prim_mesh *m, uint32_t at, const sah_runner *run)
{
    /* A top level has fewer than MESH_TASKS nodes; its children at most
     * NODE_W each. */
    task level[NODE_W * MESH_TASKS], kids[NODE_W * MESH_TASKS];
    int32_t small[NODE_W * MESH_TASKS], order[NODE_W * MESH_TASKS], count = 1, i;
    uint32_t size[NODE_W * MESH_TASKS];
    int made[NODE_W * MESH_TASKS];
    static const mesh_job zero;
    mesh_job job = zero;
    builder b;
    uint32_t n = 0, budget = mesh_node_budget(m->valid), c;
    b.s = s; b.m = m;
    b.nodes = (wide_node *)(void *)(s->mesh_heap + (size_t)at * MESH_UNIT);
    m->node_at = at;
    m->block_at = at + budget * (uint32_t)MESH_NODE_UNITS;
    m->block_count = mesh_block_need(m->valid);
    job.blocks = (tri4_block *)(void *)(s->mesh_heap + (size_t)m->block_at * MESH_UNIT);
    b.refs = (uint32_t *)(void *)job.blocks;
    b.boxes = (bvh_box *)(void *)(b.refs + m->valid);   /* 28 bytes a triangle of the blocks' 40 */
    job.b = &b;
    level[0].node = 0; level[0].begin = 0; level[0].depth = 0; level[0].budget = budget;
    box_empty(&level[0].box);
    box_empty(&level[0].cb);
    if (m->valid == m->tri_count) {
        /* Every triangle is valid (the usual case): lane i is triangle i. */
        n = m->valid;
        job.n = n;
        job.chunks = n / BOX_CHUNK + 1;
        if (job.chunks > MAX_BOX_CHUNKS) job.chunks = MAX_BOX_CHUNKS;
        rti_sah_run(run, box_task, &job, (int32_t)job.chunks);
        for (c = 0; c < job.chunks; c++) {
            box_grow(&level[0].box, &job.box[c]);
            box_grow(&level[0].cb, &job.cb[c]);
        }
    } else
        for (c = 0; c < m->tri_count; c++) {
            rt_vec3 v[3];
            if (!rti_mesh_triangle_valid(s, m, c)) continue;
            rti_mesh_triangle(s, m, c, v);
            tri_box(v, &b.boxes[n]);
            b.refs[n] = c;
            box_grow(&level[0].box, &b.boxes[n]);
            grow_centre(&level[0].cb, &b.boxes[n]);
            n++;
        }
    m->box = level[0].box;
    level[0].end = n;
    job.level = level; job.small = small; job.order = order; job.kids = kids; job.made = made;
    /* Breadth first while a level is small. */
    while (count > 0 && count < MESH_TASKS) {
        int32_t smalls = 0, next = 0;
        /* The root here, its big splits' passes in chunk tasks; the
         * nodes of the levels below as a task each. */
        for (i = 0; i < count; i++)
            if (count == 1)
                made[i] = build_node(&b, &level[i], run, kids + NODE_W * i);
            else
                small[smalls++] = i;
        for (i = 0; i < count; i++) size[i] = level[i].end - level[i].begin;
        rti_sah_largest_first(small, size, smalls);
        rti_sah_run(run, node_task, &job, smalls);
        for (i = 0; i < count; i++) {
            int k;
            for (k = 0; k < made[i]; k++) level[next++] = kids[NODE_W * i + k];
        }
        count = next;
    }
    for (i = 0; i < count; i++) {
        size[i] = level[i].end - level[i].begin;
        order[i] = i;
    }
    rti_sah_largest_first(order, size, count);
    rti_sah_run(run, subtree_task, &job, count);
    pack_leaves(&b, n, budget);
    m->node_count = budget;
    fill_blocks(&job, run, n, m->block_count);
}

/* Each mesh takes its whole node budget and then its blocks: the blocks
 * are where the build keeps its working set, so they sit at a fixed place
 * before the tree exists.  What the tree leaves of the budget is unused. */
void rti_mesh_build_all(rt_scene *s, const sah_runner *run)
{
    uint32_t i, at = 0;
    s->mesh_heap_used = 0;
    for (i = 0; i < s->used.meshes; i++) {
        prim_mesh *m = &s->meshes[i];
        if (!m->valid) { box_empty(&m->box); m->node_count = m->block_count = 0; continue; }
        build_mesh(s, m, at, run);
        at += (uint32_t)mesh_units(m->valid);
        s->mesh_heap_used = (size_t)at * MESH_UNIT;
        at += at & 1u;  /* the next mesh's nodes on 64 bytes, as the heap's start (scene.c) */
    }
}
