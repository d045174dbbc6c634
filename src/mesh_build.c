/* mesh_build.c -- each mesh's own tree, built at commit straight into
 * NODE_W-wide nodes (Wald et al., "Embree", 2014: a wide node opens its
 * largest child by binned SAH until it has NODE_W), with leaves packed
 * lane by lane into blocks of four triangles.
 *
 * Memory is the point: a mesh costs its vertices and indices, one block
 * lane (40 bytes) per triangle and at most mesh_node_budget() nodes,
 * sized before the tree exists.  The budget is handed down the tree in
 * proportion to triangle counts; a subtree whose share is used up becomes
 * one larger leaf.  The SAH boxes of the build live, for the build only,
 * in the heap space the mesh's blocks take afterwards; the triangle order
 * (mesh_refs) is the only other scratch. */
#include <string.h>
#include "scene_layout.h"

#define BINS 32
#define LEAF_MAX 4

typedef struct {
    rt_scene *s;
    const prim_mesh *m;
    uint32_t *refs;         /* mesh-local triangle indices, tree order */
    bvh_box *boxes;         /* boxes[i] is refs[i]'s */
    wide_node *nodes;
    uint32_t node_count, node_cap;
} builder;

static void box_empty(bvh_box *b)
{
    b->lo[0] = b->lo[1] = b->lo[2] = INFINITY;
    b->hi[0] = b->hi[1] = b->hi[2] = -INFINITY;
}

static void box_grow(bvh_box *b, const bvh_box *o)
{
    int i;
    for (i = 0; i < 3; i++) {
        if (o->lo[i] < b->lo[i]) b->lo[i] = o->lo[i];
        if (o->hi[i] > b->hi[i]) b->hi[i] = o->hi[i];
    }
}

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
    sah_best_plane(b->boxes, NULL, begin, end, cb, n, 0, &p);
    if (p.axis < 0) return begin + n / 2;   /* every centroid equal: halve the list */
    mid = sah_partition(b->boxes, b->refs, 0, begin, end, cb, &p, kid, kid_cb, tris, sphs);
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
            n->child[i] = c[i].begin;   /* a ref position until lanes are laid out */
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

/* Leaves to lanes, depth first.  A leaf that would straddle one block
 * more than it needs starts at the next block instead, while the heap
 * has room for the padding (limit: blocks this mesh may use). */
static uint32_t lay_out(builder *b, tri4_block *blocks, uint32_t limit)
{
    uint32_t stack[(NODE_W - 1) * MAX_TREE_DEPTH + 8];
    uint32_t lane = 0, left = b->m->valid, started = 0;
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        wide_node *n = &b->nodes[stack[--top]];
        int k;
        for (k = NODE_W - 1; k >= 0; k--) {
            uint32_t first = n->child[k], cnt = n->count[k], i;
            if (first == NO_REF) continue;
            if (!cnt) { stack[top++] = first; continue; }
            if ((lane % 4 + cnt + 3) / 4 > (cnt + 3) / 4 && (lane + 3) / 4 + (left + 3) / 4 <= limit)
                lane = (lane + 3) / 4 * 4;
            n->child[k] = lane;
            for (i = 0; i < cnt; i++, lane++) {
                tri4_block *bl = &blocks[lane / 4];
                rt_vec3 v[3];
                int a, l = (int)(lane % 4);
                while (started <= lane / 4) {
                    tri4_block *z = &blocks[started++];
                    memset(z, 0, sizeof *z);
                    for (a = 0; a < 4; a++) z->tri[a] = NO_REF;
                }
                mesh_triangle(b->s, b->m, b->refs[first + i], v);
                for (a = 0; a < 3; a++) {
                    bl->v[3 * a][l] = v[a].x;
                    bl->v[3 * a + 1][l] = v[a].y;
                    bl->v[3 * a + 2][l] = v[a].z;
                }
                bl->tri[l] = b->refs[first + i];
            }
            left -= cnt;
        }
    }
    return started;
}

/* Units of the heap a mesh of n valid triangles may need at most. */
static uint64_t mesh_units(uint32_t n)
{
    return n ? (uint64_t)mesh_node_budget(n) * MESH_NODE_UNITS + (uint64_t)mesh_block_need(n) * MESH_BLOCK_UNITS : 0;
}

static void build_mesh(rt_scene *s, prim_mesh *m, uint32_t at, uint64_t limit)
{
    task stack[(NODE_W - 1) * MAX_TREE_DEPTH + 8];
    builder b;
    uint32_t i, n = 0, budget = mesh_node_budget(m->valid);
    int top = 0;
    b.s = s; b.m = m;
    b.refs = s->mesh_refs + m->first_tri;
    b.nodes = (wide_node *)(void *)(s->mesh_heap + (size_t)at * MESH_UNIT);
    b.boxes = (bvh_box *)(void *)(s->mesh_heap + ((size_t)at + (size_t)budget * MESH_NODE_UNITS) * MESH_UNIT);
    b.node_count = 1;
    b.node_cap = budget;
    box_empty(&m->box);
    for (i = 0; i < m->tri_count; i++) {
        rt_vec3 v[3];
        bvh_box *bx;
        if (!mesh_triangle_valid(s, m, i)) continue;
        mesh_triangle(s, m, i, v);
        bx = &b.boxes[n];
        bx->lo[0] = fminf(v[0].x, fminf(v[1].x, v[2].x)); bx->hi[0] = fmaxf(v[0].x, fmaxf(v[1].x, v[2].x));
        bx->lo[1] = fminf(v[0].y, fminf(v[1].y, v[2].y)); bx->hi[1] = fmaxf(v[0].y, fmaxf(v[1].y, v[2].y));
        bx->lo[2] = fminf(v[0].z, fminf(v[1].z, v[2].z)); bx->hi[2] = fmaxf(v[0].z, fmaxf(v[1].z, v[2].z));
        box_grow(&m->box, bx);
        b.refs[n++] = i;
    }
    m->node_at = at;
    stack[0].node = 0; stack[0].begin = 0; stack[0].end = n; stack[0].budget = budget; stack[0].depth = 0;
    top = 1;
    while (top > 0) {
        task t = stack[--top];
        build_node(&b, &t, stack, &top);
    }
    m->node_count = b.node_count;
    m->block_at = at + b.node_count * (uint32_t)MESH_NODE_UNITS;
    m->block_count = lay_out(&b, (tri4_block *)(void *)(s->mesh_heap + (size_t)m->block_at * MESH_UNIT),
                             (uint32_t)((limit - m->block_at) / MESH_BLOCK_UNITS));
    s->mesh_heap_used = ((size_t)m->block_at + (size_t)m->block_count * MESH_BLOCK_UNITS) * MESH_UNIT;
}

void mesh_build_all(rt_scene *s)
{
    uint64_t reserve = 0, heap_units = s->mesh_heap_bytes / MESH_UNIT;
    uint32_t i, at = 0;
    for (i = 0; i < s->used.meshes; i++) reserve += mesh_units(s->meshes[i].valid);
    s->mesh_heap_used = 0;
    for (i = 0; i < s->used.meshes; i++) {
        prim_mesh *m = &s->meshes[i];
        reserve -= mesh_units(m->valid);
        if (!m->valid) { box_empty(&m->box); m->node_count = m->block_count = 0; continue; }
        build_mesh(s, m, at, heap_units - reserve);
        at = (uint32_t)(s->mesh_heap_used / MESH_UNIT);
    }
}
