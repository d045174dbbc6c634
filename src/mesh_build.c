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
 * yet read. */
#include <string.h>
#include "scene_layout.h"

#define BINS 32
#define LEAF_MAX 4

typedef struct {
    rt_scene *s;
    const prim_mesh *m;
    uint32_t *refs;         /* mesh-local triangle indices, tree order (in the blocks' space) */
    bvh_box *boxes;         /* boxes[i] is refs[i]'s (in the blocks' space too) */
    wide_node *nodes;
    uint32_t node_count, node_cap;
} builder;

static float box_area(const bvh_box *b)
{
    float x = b->hi[0] - b->lo[0], y = b->hi[1] - b->lo[1], z = b->hi[2] - b->lo[2];
    if (!(x >= 0)) return 0;
    return x * y + y * z + z * x;
}

static float box_centre(const bvh_box *b, int a) { return 0.5f * (b->lo[a] + b->hi[a]); }

static void range_bounds(const builder *b, uint32_t begin, uint32_t end, bvh_box *box, bvh_box *cb)
{
    uint32_t i;
    int a;
    box_empty(box);
    box_empty(cb);
    for (i = begin; i < end; i++) {
        box_grow(box, &b->boxes[i]);
        for (a = 0; a < 3; a++) {
            float c = box_centre(&b->boxes[i], a);
            if (c < cb->lo[a]) cb->lo[a] = c;
            if (c > cb->hi[a]) cb->hi[a] = c;
        }
    }
}

/* Binned SAH split of [begin, end) (centroid bounds cb):
 * the split index, or begin if a leaf is cheaper.  Reorders refs and
 * boxes; a split that partitioned gives the two sides' bounds and
 * centroid bounds in kid and kid_cb and returns 1 in *bounded (the
 * halving fallbacks leave them to the caller).  The plane and partition
 * are sah_build.c's (SIMD bins, the same arithmetic as the scalar rule). */
static uint32_t split(builder *b, uint32_t begin, uint32_t end, const bvh_box *cb,
                      bvh_box kid[2], bvh_box kid_cb[2], int *bounded)
{
    uint32_t mid, n = end - begin, tris[2], sphs[2];
    sah_plane p;
    *bounded = 0;
    /* Up to LEAF_MAX triangles are one block (leaf cost 1): the threshold
     * below is then 0, which no split's cost is under, so they are a leaf
     * without binning. */
    if (n <= LEAF_MAX) return begin;
    rti_sah_best_plane(b->boxes, NULL, begin, end, cb, n, 0, &p);
    if (p.axis < 0) return begin + n / 2;   /* every centroid equal: halve the list */
    mid = rti_sah_partition(b->boxes, b->refs, 0, begin, end, cb, &p, kid, kid_cb, tris, sphs);
    if (mid == begin || mid == end) return begin + n / 2;
    *bounded = 1;
    return mid;
}

typedef struct { uint32_t begin, end; bvh_box box, cb; int leaf; } child_range;
typedef struct { uint32_t node, begin, end, budget, depth; } task;

static void slot_empty(wide_node *n, int i)
{
    n->b[0][i] = n->b[1][i] = n->b[2][i] = INFINITY;
    n->b[3][i] = n->b[4][i] = n->b[5][i] = -INFINITY;
    n->child[i] = NO_REF;
    n->count[i] = 0;
}

/* Builds node t.node over [t.begin, t.end) and pushes its inner children. */
static void build_node(builder *b, const task *t, task *stack, int *top)
{
    child_range c[NODE_W];
    wide_node *n = &b->nodes[t->node];
    uint32_t inner_tris = 0, acc = 0, spare = t->budget - 1;
    bvh_box kid[2], kid_cb[2];
    int k = 1, i, bounded;
    c[0].begin = t->begin; c[0].end = t->end; c[0].leaf = 0;
    range_bounds(b, t->begin, t->end, &c[0].box, &c[0].cb);
    while (k < NODE_W) {
        int best = -1;
        float area = -1;
        uint32_t mid;
        for (i = 0; i < k; i++)
            if (!c[i].leaf && box_area(&c[i].box) > area) { area = box_area(&c[i].box); best = i; }
        if (best < 0) break;
        mid = split(b, c[best].begin, c[best].end, &c[best].cb, kid, kid_cb, &bounded);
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
            split(b, c[i].begin, c[i].end, &c[i].cb, kid, kid_cb, &bounded) == c[i].begin)
            c[i].leaf = 1;
    for (i = 0; i < k; i++)
        if (!c[i].leaf) inner_tris += c[i].end - c[i].begin;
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
            continue;
        }
        n->child[i] = b->node_count++;
        n->count[i] = 0;
        stack[*top].node = n->child[i];
        stack[*top].begin = c[i].begin;
        stack[*top].end = c[i].end;
        stack[*top].budget = share;
        stack[*top].depth = t->depth + 1;
        (*top)++;
    }
}

/* The tree is built: lane i of the blocks gets triangle refs[i]; lanes
 * past the last triangle stay empty.  Last block first: block k covers
 * bytes [160 k, 160 k + 160) of the space where refs[j] sits at byte 4 j,
 * so it holds only refs of lanes >= 40 k, all read already (k >= 1), or
 * its own four (k = 0), read before it is written.  The boxes (after the
 * refs) are dead by now. */
static void fill_blocks(builder *b, tri4_block *blocks, uint32_t n, uint32_t count)
{
    uint32_t k;
    for (k = count; k-- > 0;) {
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
}

/* Units of the heap a mesh of n valid triangles may need at most. */
static uint64_t mesh_units(uint32_t n)
{
    return n ? (uint64_t)mesh_node_budget(n) * MESH_NODE_UNITS + (uint64_t)mesh_block_need(n) * MESH_BLOCK_UNITS : 0;
}

static void build_mesh(rt_scene *s, prim_mesh *m, uint32_t at)
{
    task stack[(NODE_W - 1) * MAX_TREE_DEPTH + 8];
    builder b;
    tri4_block *blocks;
    uint32_t i, n = 0, budget = mesh_node_budget(m->valid);
    int top = 0;
    b.s = s; b.m = m;
    b.nodes = (wide_node *)(void *)(s->mesh_heap + (size_t)at * MESH_UNIT);
    m->node_at = at;
    m->block_at = at + budget * (uint32_t)MESH_NODE_UNITS;
    m->block_count = mesh_block_need(m->valid);
    blocks = (tri4_block *)(void *)(s->mesh_heap + (size_t)m->block_at * MESH_UNIT);
    b.refs = (uint32_t *)(void *)blocks;
    b.boxes = (bvh_box *)(void *)(b.refs + m->valid);   /* 28 bytes a triangle of the blocks' 40 */
    b.node_count = 1;
    b.node_cap = budget;
    box_empty(&m->box);
    for (i = 0; i < m->tri_count; i++) {
        rt_vec3 v[3];
        bvh_box bx;
        if (!rti_mesh_triangle_valid(s, m, i)) continue;
        rti_mesh_triangle(s, m, i, v);
        bx.lo[0] = fminf(v[0].x, fminf(v[1].x, v[2].x)); bx.hi[0] = fmaxf(v[0].x, fmaxf(v[1].x, v[2].x));
        bx.lo[1] = fminf(v[0].y, fminf(v[1].y, v[2].y)); bx.hi[1] = fmaxf(v[0].y, fmaxf(v[1].y, v[2].y));
        bx.lo[2] = fminf(v[0].z, fminf(v[1].z, v[2].z)); bx.hi[2] = fmaxf(v[0].z, fmaxf(v[1].z, v[2].z));
        box_grow(&m->box, &bx);
        b.boxes[n] = bx;
        b.refs[n++] = i;
    }
    stack[0].node = 0; stack[0].begin = 0; stack[0].end = n; stack[0].budget = budget; stack[0].depth = 0;
    top = 1;
    while (top > 0) {
        task t = stack[--top];
        build_node(&b, &t, stack, &top);
    }
    m->node_count = b.node_count;
    /* The budget the tree left unused is cleared, so the heap's bytes are
     * a function of the mesh alone (a rebuild equals a fresh build). */
    memset(b.nodes + b.node_count, 0, (size_t)(budget - b.node_count) * sizeof(wide_node));
    fill_blocks(&b, blocks, n, m->block_count);
}

/* Each mesh takes its whole node budget and then its blocks: the blocks
 * are where the build keeps its working set, so they sit at a fixed place
 * before the tree exists.  What the tree leaves of the budget is unused. */
void rti_mesh_build_all(rt_scene *s)
{
    uint32_t i, at = 0;
    s->mesh_heap_used = 0;
    for (i = 0; i < s->used.meshes; i++) {
        prim_mesh *m = &s->meshes[i];
        if (!m->valid) { box_empty(&m->box); m->node_count = m->block_count = 0; continue; }
        build_mesh(s, m, at);
        at += (uint32_t)mesh_units(m->valid);
        s->mesh_heap_used = (size_t)at * MESH_UNIT;
    }
}
