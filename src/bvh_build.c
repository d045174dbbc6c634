/* bvh_build.c -- the bounding volume hierarchy over every bounded
 * primitive, built at commit inside the caller's block: a binary tree by
 * binned SAH (Wald 2007; 32 bins, n + 1 for n < 32 primitives) into
 * scratch space, then collapsed into NODE_W-wide nodes (Dammertz et al.
 * 2008: "Shallow bounding volume hierarchies") whose child boxes one SIMD
 * slab test checks at once, and leaves of triangles or spheres packed four
 * to a block for the SIMD primitive tests.  Planes are unbounded and stay
 * outside the tree. */
#include <stddef.h>
#include <string.h>
#include "kind.h"
#if CONFIG_SSE2
#include <emmintrin.h>
#endif

static float box_area(const bvh_box *b)
{
    float x = b->hi[0] - b->lo[0], y = b->hi[1] - b->lo[1], z = b->hi[2] - b->lo[2];
    if (!(x >= 0)) return 0;
    return x * y + y * z + z * x;
}

static void slot_empty(wide_node *n, int i)
{
    /* lo = +inf, hi = -inf: the sign-ordered slab test always misses it. */
    n->b[0][i] = n->b[1][i] = n->b[2][i] = INFINITY;
    n->b[3][i] = n->b[4][i] = n->b[5][i] = -INFINITY;
    n->child[i] = NO_REF;
    n->count[i] = 0;
}

static void slot_set(wide_node *n, int i, const bvh_node *b)
{
    n->b[0][i] = b->lo[0]; n->b[1][i] = b->lo[1]; n->b[2][i] = b->lo[2];
    n->b[3][i] = b->hi[0]; n->b[4][i] = b->hi[1]; n->b[5][i] = b->hi[2];
}

static float node_area(const bvh_node *n)
{
    float x = n->hi[0] - n->lo[0], y = n->hi[1] - n->lo[1], z = n->hi[2] - n->lo[2];
    return x * y + y * z + z * x;
}

/* Binary to NODE_W-wide: each wide node takes a binary node's two
 * children and keeps opening the largest interior one until it has
 * NODE_W.  The top is collapsed breadth first until COLLAPSE_TASKS wide
 * nodes wait to be filled; each of those is then a subtree collapsed
 * depth first as a task, into a range of wide nodes of its own: a first
 * round of tasks counts each subtree's nodes (the same opening, nothing
 * written), the ranges follow one another in that order.  So the
 * numbering, like the tree, does not depend on the runner. */
#define COLLAPSE_TASKS 64

/* The binary nodes wide node b2 gathers, in c; their count.  Each
 * child's area is found once (a leaf's as -1: never opened). */
static float open_area(const bvh_node *n) { return n->count ? -1.0f : node_area(n); }
static int open_node(const bvh_node *bn, uint32_t b2, uint32_t c[NODE_W])
{
    float ar[NODE_W];
    int k = 2, i;
    c[0] = bn[b2].index; c[1] = bn[b2].index + 1;
    ar[0] = open_area(&bn[c[0]]);
    ar[1] = open_area(&bn[c[1]]);
    while (k < NODE_W) {
        int best = -1;
        float area = -1;
        uint32_t o;
        for (i = 0; i < k; i++)
            if (ar[i] > area) { area = ar[i]; best = i; }
        if (best < 0) break;
        o = bn[c[best]].index;
        c[k] = o + 1;
        c[best] = o;
        ar[k++] = open_area(&bn[o + 1]);
        ar[best] = open_area(&bn[o]);
    }
    return k;
}

/* Wide node b4 from binary node b2; its interior children get the
 * numbers *next on, and go to out (their binary and wide numbers). */
static int fill_wide(rt_scene *s, uint32_t b2, uint32_t b4, uint32_t *next, uint32_t out[][2])
{
    const bvh_node *bn = s->nodes;
    wide_node *n = &s->wide[b4];
    uint32_t c[NODE_W];
    int k = open_node(bn, b2, c), i, made = 0;
    for (i = 0; i < NODE_W; i++) {
        if (i >= k) { slot_empty(n, i); continue; }
        slot_set(n, i, &bn[c[i]]);
        if (bn[c[i]].count) {
            n->child[i] = bn[c[i]].index;
            n->count[i] = bn[c[i]].count;
        } else {
            n->child[i] = (*next)++;
            n->count[i] = 0;
            out[made][0] = c[i];
            out[made][1] = n->child[i];
            made++;
        }
    }
    return made;
}

typedef struct {
    rt_scene *s;
    uint32_t (*pending)[2];   /* binary node, wide node */
    uint32_t *count;          /* wide nodes under each, itself included; then its first descendant's number */
} collapse_job;

static void count_task(void *ctx, int32_t t)
{
    collapse_job *j = ctx;
    const bvh_node *bn = j->s->nodes;
    uint32_t stack[NODE_W * MAX_TREE_DEPTH + 8], c[NODE_W], n = 0;
    int top = 0, k, i;
    stack[top++] = j->pending[t][0];
    while (top > 0) {
        uint32_t b2 = stack[--top];
        n++;
        k = open_node(bn, b2, c);
        for (i = 0; i < k; i++)
            if (!bn[c[i]].count) stack[top++] = c[i];
    }
    j->count[t] = n;
}

static void subtree_task(void *ctx, int32_t t)
{
    collapse_job *j = ctx;
    uint32_t stack[NODE_W * MAX_TREE_DEPTH + 8][2], next = j->count[t];
    int top = 0;
    stack[top][0] = j->pending[t][0];
    stack[top][1] = j->pending[t][1];
    top++;
    while (top > 0) {
        top--;
        top += fill_wide(j->s, stack[top][0], stack[top][1], &next, stack + top);
    }
}

static void collapse(rt_scene *s, const sah_runner *run)
{
    /* A level of the top: fewer than COLLAPSE_TASKS nodes, each with at
     * most NODE_W interior children. */
    uint32_t level[NODE_W * COLLAPSE_TASKS][2], kids[NODE_W * COLLAPSE_TASKS][2], count[NODE_W * COLLAPSE_TASKS];
    uint32_t at;
    int32_t n = 1, i;
    collapse_job job;
    const bvh_node *bn = s->nodes;
    s->wide_count = 1;
    if (bn[0].count) {
        slot_set(&s->wide[0], 0, &bn[0]);
        s->wide[0].child[0] = bn[0].index;
        s->wide[0].count[0] = bn[0].count;
        for (i = 1; i < NODE_W; i++) slot_empty(&s->wide[0], i);
        return;
    }
    level[0][0] = 0; level[0][1] = 0;
    while (n > 0 && n < COLLAPSE_TASKS) {
        int32_t made = 0;
        for (i = 0; i < n; i++) made += fill_wide(s, level[i][0], level[i][1], &s->wide_count, kids + made);
        memcpy(level, kids, sizeof kids[0] * (size_t)made);
        n = made;
    }
    job.s = s;
    job.pending = level;
    job.count = count;
    rti_sah_run(run, count_task, &job, n);
    for (at = s->wide_count, i = 0; i < n; i++) {
        uint32_t c = count[i];
        count[i] = at;          /* the subtree's first descendant */
        at += c - 1;
    }
    rti_sah_run(run, subtree_task, &job, n);
    s->wide_count = at;
}

/* Leaves of only triangles or only spheres become blocks of four for the
 * SIMD tests (triangle4.c, sphere4.c), while blocks fit in the scratch
 * space the binary tree and build boxes leave behind; other leaves, and
 * leaves that do not fit, keep their refs.  In chunks of wide nodes, as
 * tasks: each chunk counts its blocks' units, the chunks take their pool
 * offsets in node order, and each fills its own (the same pool, unit
 * for unit, as one pass in node order), unless the blocks would not all
 * fit: then one pass packs until the pool is full. */
#define PACK_NODES 256u
#define PACK_CHUNKS 256u

/* Pool units slot k's leaf takes as blocks (0: it stays refs). */
static uint32_t slot_units(const rt_scene *s, const wide_node *n, int k, int *kind)
{
    uint32_t first = n->child[k], c = n->count[k], j;
    /* One primitive alone is cheaper through its own test. */
    if (first == NO_REF || c < 2 || c > LEAF_COUNT) return 0;
    *kind = REF_KIND(s->refs[first]);
    if (*kind != RT_KIND_TRIANGLE && *kind != RT_KIND_SPHERE) return 0;
    for (j = 1; j < c && REF_KIND(s->refs[first + j]) == *kind; j++) {}
    if (j < c) return 0;
    return (c + 3) / 4 * (uint32_t)(*kind == RT_KIND_TRIANGLE ? TRI4_UNITS : SPH4_UNITS);
}

static void pack_slot(rt_scene *s, wide_node *n, int k, int kind, uint32_t at)
{
    uint32_t first = n->child[k], c = n->count[k], blocks = (c + 3) / 4, j, l;
    for (j = 0; j < blocks; j++) {
        uint32_t idx[4], m = c - 4 * j < 4 ? c - 4 * j : 4;
        for (l = 0; l < m; l++) idx[l] = REF_INDEX(s->refs[first + 4 * j + l]);
        if (kind == RT_KIND_TRIANGLE) {
            rti_tri4_fill((tri4_block *)(void *)&s->pool[at + j * TRI4_UNITS], s, idx, (int)m);
            for (l = 0; l < m; l++) s->triangles[idx[l]].at = (at + j * (uint32_t)TRI4_UNITS) << 2 | l;
        } else {
            rti_sph4_fill((sph4_block *)(void *)&s->pool[at + j * SPH4_UNITS], s, idx, (int)m);
            for (l = 0; l < m; l++) s->spheres[idx[l]].at = (at + j * (uint32_t)SPH4_UNITS) << 2 | l;
        }
    }
    n->child[k] = at;
    n->count[k] = (kind == RT_KIND_TRIANGLE ? TRI4_LEAF : SPH4_LEAF) | c;
}

typedef struct {
    rt_scene *s;
    uint32_t chunks;
    uint32_t base[PACK_CHUNKS + 1];   /* a chunk's first pool unit; base[c + 1] its units while counting */
} pack_job;

static uint32_t pack_node(const pack_job *j, uint32_t c) { return (uint32_t)((uint64_t)j->s->wide_count * c / j->chunks); }

static void pack_count(void *ctx, int32_t c)
{
    pack_job *j = ctx;
    uint32_t i, units = 0;
    int k, kind;
    for (i = pack_node(j, (uint32_t)c); i < pack_node(j, (uint32_t)c + 1); i++)
        for (k = 0; k < NODE_W; k++) units += slot_units(j->s, &j->s->wide[i], k, &kind);
    j->base[c + 1] = units;
}

static void pack_fill(void *ctx, int32_t c)
{
    pack_job *j = ctx;
    uint32_t i, at = j->base[c];
    int k, kind;
    for (i = pack_node(j, (uint32_t)c); i < pack_node(j, (uint32_t)c + 1); i++)
        for (k = 0; k < NODE_W; k++) {
            uint32_t u = slot_units(j->s, &j->s->wide[i], k, &kind);
            if (!u) continue;
            pack_slot(j->s, &j->s->wide[i], k, kind, at);
            at += u;
        }
}

static void fill_sph4(void *b, const rt_scene *s, const uint32_t *idx, int n) { rti_sph4_fill(b, s, idx, n); }
static void fill_tri4(void *b, const rt_scene *s, const uint32_t *idx, int n) { rti_tri4_fill(b, s, idx, n); }

/* One kind's loose records: count of them, the first one's `at` and the
 * record size (so record i's `at` is stride * i bytes on), its block's
 * fill call and size in pool units. */
static rt_status pack_loose_kind(rt_scene *s, uint32_t count, uint32_t *at0, size_t stride,
                                 void (*fill)(void *, const rt_scene *, const uint32_t *, int), uint32_t units)
{
    uint32_t i, idx[4];
    int m = 0, l;
#define AT(i) (*(uint32_t *)(void *)((char *)at0 + (size_t)(i) * stride))
    for (i = 0; i <= count; i++) {
        if (i < count && AT(i) != NO_REF) continue;
        if (i < count) idx[m++] = i;
        if (m == 4 || (i == count && m > 0)) {
            if (s->pool_cap - s->pool_used < units) return RT_ERR_NO_MEMORY;   /* cannot happen */
            fill(&s->pool[s->pool_used], s, idx, m);
            for (l = 0; l < m; l++) AT(idx[l]) = s->pool_used << 2 | (uint32_t)l;
            s->pool_used += units;
            m = 0;
        }
    }
#undef AT
    return RT_OK;
}

/* The spheres and triangles that no leaf block holds (leaves of one, or
 * of several kinds), four to a block after the leaf blocks, in index
 * order: a block lane is their only copy once the build is done
 * (sphere_get, triangle_get, scene_layout.h).  scene.c sizes the pool so
 * that they always fit. */
static rt_status pack_loose(rt_scene *s)
{
    /* Only kinds the scene has: an unused kind's array may be NULL. */
    if (s->used.spheres && pack_loose_kind(s, s->used.spheres, &s->spheres[0].at, sizeof s->spheres[0], fill_sph4,
                                           (uint32_t)SPH4_UNITS))
        return RT_ERR_NO_MEMORY;
    if (s->used.triangles && pack_loose_kind(s, s->used.triangles, &s->triangles[0].at, sizeof s->triangles[0],
                                             fill_tri4, (uint32_t)TRI4_UNITS))
        return RT_ERR_NO_MEMORY;
    if (rti_sphere_ids_pack(s) != RT_OK) return RT_ERR_NO_MEMORY;
    s->in_lanes = 1;
    return RT_OK;
}

/* Once leaves are blocks their references are dead: the leaves that
 * still list references get theirs moved down together, in order, so
 * that the references in use are only theirs.  Ranks of the live ones
 * are counted in the pool's room past its blocks; where that room is
 * too small (tiny scenes) the references stay where they are. */
static void drop_block_refs(rt_scene *s)
{
    uint32_t *rank = (uint32_t *)(void *)&s->pool[s->pool_used], n = s->ref_count, i, j, live = 0;
    int k;
    if ((uint64_t)(s->pool_cap - s->pool_used) * sizeof(pool_unit) < ((uint64_t)n + 1) * sizeof(uint32_t)) return;
    for (i = 0; i <= n; i++) rank[i] = 0;
    for (i = 0; i < s->wide_count; i++)
        for (k = 0; k < NODE_W; k++) {
            const wide_node *w = &s->wide[i];
            if (w->child[k] == NO_REF || !w->count[k] || (w->count[k] & (TRI4_LEAF | SPH4_LEAF))) continue;
            for (j = 0; j < w->count[k]; j++) rank[w->child[k] + j] = 1;
        }
    for (i = 0; i <= n; i++) {   /* exclusive prefix sum: the new index of a live one */
        uint32_t l = rank[i];
        rank[i] = live;
        live += l;
    }
    for (i = 0; i < s->wide_count; i++)
        for (k = 0; k < NODE_W; k++) {
            wide_node *w = &s->wide[i];
            if (w->child[k] == NO_REF || !w->count[k] || (w->count[k] & (TRI4_LEAF | SPH4_LEAF))) continue;
            w->child[k] = rank[w->child[k]];
        }
    for (i = 0; i < n; i++)
        if (rank[i + 1] != rank[i]) s->refs[rank[i]] = s->refs[i];   /* rank[i] <= i: down, in order */
    s->ref_count = rank[n];
}

static void pack_blocks(rt_scene *s, const sah_runner *run)
{
    static const pack_job zero;
    pack_job job = zero;
    uint32_t i, c;
    int k, kind;
    s->pool_used = 0;
    for (i = 0; i < s->used.spheres; i++) s->spheres[i].at = NO_REF;
    for (i = 0; i < s->used.triangles; i++) s->triangles[i].at = NO_REF;
    if (!WHITTED_LEAF_BLOCKS) return;
    job.s = s;
    job.chunks = s->wide_count / PACK_NODES + 1;
    if (job.chunks > PACK_CHUNKS) job.chunks = PACK_CHUNKS;
    rti_sah_run(run, pack_count, &job, (int32_t)job.chunks);
    for (c = 0; c < job.chunks; c++) job.base[c + 1] += job.base[c];
    if (job.base[job.chunks] <= s->pool_cap) {
        rti_sah_run(run, pack_fill, &job, (int32_t)job.chunks);
        s->pool_used = job.base[job.chunks];
        return;
    }
    for (i = 0; i < s->wide_count; i++)
        for (k = 0; k < NODE_W; k++) {
            uint32_t u = slot_units(s, &s->wide[i], k, &kind);
            if (!u || s->pool_cap - s->pool_used < u) continue;
            pack_slot(s, &s->wide[i], k, kind, s->pool_used);
            s->pool_used += u;
        }
}

/* A long cone lying across the axes fills little of its box, and a ray
 * through the box's empty corners still pays for the quadric in double
 * (rings: half its cone tests miss).  Such a cone gets two references,
 * with the boxes of its two halves, when their areas add up to less than
 * CONE_SPLIT_AREA of the whole box's (WHITTED_CONE_SPLIT; the threshold
 * and the gain are in docs/performance-notes.md).  A ray finds the
 * cone through either reference; a second test of it changes no closest
 * hit (its t is not below the first) and no any-hit answer.  Only opaque
 * cones are split: a shadow ray's transmittance would count a crossing
 * found twice twice.  scene.c sizes the references for a second one per
 * cone. */
#define CONE_SPLIT_AREA 0.78f
static uint32_t cone_refs(rt_scene *s, uint32_t i, uint32_t n)
{
    const prim_cone *c = &s->cones[i];
    bvh_box whole, lo, hi;
    s->refs[n] = REF_MAKE(RT_KIND_CONE, i);
    kind_bounds(s, s->refs[n], &whole);
    s->build_boxes[n] = whole;
    if (WHITTED_CONE_SPLIT && v_is_zero(s->materials[c->material].transmissive)) {
        double mid = 0.5 * (double)c->height;
        rti_cone_part_bounds(c, 0.0, mid, &lo);
        rti_cone_part_bounds(c, mid, c->height, &hi);
        if (box_area(&lo) + box_area(&hi) < CONE_SPLIT_AREA * box_area(&whole)) {
            s->build_boxes[n] = lo;
            s->refs[n + 1] = REF_MAKE(RT_KIND_CONE, i);
            s->build_boxes[n + 1] = hi;
            return n + 2;
        }
    }
    return n + 1;
}

/* References n on for the kind's primitives, one each, and their boxes,
 * and each chunk's bounds for the root (the tree needs no pass of its
 * own for them): chunk tasks (the same refs whatever runs them). */
#define REF_CHUNK 65536u
#define REF_CHUNKS 256u
typedef struct {
    rt_scene *s;
    int kind;
    uint32_t at, count, chunks;
    sah_bounds bounds[REF_CHUNKS];
} ref_job;

#if CONFIG_SSE2
/* rti_sphere_bounds of the sphere as added (commit reads the staged
 * copies, sphere_get), its centre and radius in one load and the three
 * axes at once: the same subtractions, additions and box_pad's
 * (|lo| + |hi|) * 1e-6 lane by lane, so the same box. */
typedef char sphere_radius_follows_centre[offsetof(prim_sphere, r) == sizeof(rt_vec3) ? 1 : -1];
typedef char triangle_vertices_in_a_row[offsetof(prim_triangle, v2) == 2 * sizeof(rt_vec3) ? 1 : -1];
static void stage_sphere_box(const prim_sphere *p, bvh_box *b)
{
    __m128 v = _mm_loadu_ps(&p->c.x), r = _mm_shuffle_ps(v, v, _MM_SHUFFLE(3, 3, 3, 3));
    __m128 lo = _mm_sub_ps(v, r), hi = _mm_add_ps(v, r), sign = _mm_set1_ps(-0.0f), m;
    float l[4], h[4];
    m = _mm_mul_ps(_mm_add_ps(_mm_andnot_ps(sign, lo), _mm_andnot_ps(sign, hi)), _mm_set1_ps(1e-6f));
    _mm_storeu_ps(l, _mm_sub_ps(lo, m));
    _mm_storeu_ps(h, _mm_add_ps(hi, m));
    memcpy(b->lo, l, sizeof b->lo);
    memcpy(b->hi, h, sizeof b->hi);
}
/* rti_triangle_bounds of the triangle as added: v_min (a < b ? a : b)
 * and v_max are minps and maxps lane by lane, so the same box.  Three
 * 16-byte loads inside the vertices (the fourth lanes are vertex
 * coordinates too, and unused). */
static void stage_triangle_box(const prim_triangle *p, bvh_box *b)
{
    __m128 a = _mm_loadu_ps(&p->v0.x), c = _mm_loadu_ps(&p->v1.x), d = _mm_loadu_ps(&p->v1.z);
    float l[4], h[4];
    d = _mm_shuffle_ps(d, d, _MM_SHUFFLE(3, 3, 2, 1));   /* v2.x v2.y v2.z v2.z */
    _mm_storeu_ps(l, _mm_min_ps(a, _mm_min_ps(c, d)));
    _mm_storeu_ps(h, _mm_max_ps(a, _mm_max_ps(c, d)));
    memcpy(b->lo, l, sizeof b->lo);
    memcpy(b->hi, h, sizeof b->hi);
}
#endif

static void ref_task(void *ctx, int32_t c)
{
    ref_job *j = ctx;
    uint32_t i = (uint32_t)((uint64_t)j->count * (uint32_t)c / j->chunks);
    uint32_t e = (uint32_t)((uint64_t)j->count * ((uint32_t)c + 1) / j->chunks);
    uint32_t i0 = i;
#if CONFIG_SSE2
    if (j->kind == RT_KIND_SPHERE && !j->s->in_lanes)
        for (; i < e; i++) {
            j->s->refs[j->at + i] = REF_MAKE(RT_KIND_SPHERE, i);
            stage_sphere_box(&j->s->sphere_stage[i], &j->s->build_boxes[j->at + i]);
        }
    if (j->kind == RT_KIND_TRIANGLE && !j->s->in_lanes)
        for (; i < e; i++) {
            j->s->refs[j->at + i] = REF_MAKE(RT_KIND_TRIANGLE, i);
            stage_triangle_box(&j->s->triangle_stage[i], &j->s->build_boxes[j->at + i]);
        }
#endif
    for (; i < e; i++) {
        j->s->refs[j->at + i] = REF_MAKE(j->kind, i);
        kind_bounds(j->s, j->s->refs[j->at + i], &j->s->build_boxes[j->at + i]);
    }
    rti_sah_bounds(j->s->build_boxes, j->s->refs, j->at + i0, j->at + e, &j->bounds[c]);
}

rt_status rti_bvh_build(rt_scene *s, const sah_runner *run)
{
    sah_tree tree;
    sah_bounds root, part;
    uint32_t i, n = 0, counted = 0;
    float scale = 0;
    int k, a;
    rt_status e;
    box_empty(&root.b);
    box_empty(&root.cb);
    root.tris = root.sphs = 0;
    /* The tree's scratch overwrites the blocks: spheres and triangles are
     * read from their commit copies until they have blocks again. */
    s->in_lanes = 0;
    /* One reference per primitive, kind by kind in RT_KIND_* order. */
    for (k = 0; k < RT_KIND_COUNT; k++) {
        if (!kind_in_tree(k)) continue;
        if (k == RT_KIND_CONE)
            for (i = 0; i < kind_count(s, k); i++) n = cone_refs(s, i, n);
        else if (k == RT_KIND_MESH) {
            /* A mesh is one reference with its tree's box (mesh_build.c
             * ran first); a mesh of degenerate triangles only has none. */
            for (i = 0; i < kind_count(s, k); i++)
                if (s->meshes[i].valid && !s->meshes[i].hidden) {
                    s->refs[n] = REF_MAKE(RT_KIND_MESH, i);
                    s->build_boxes[n++] = s->meshes[i].box;
                }
        } else {
            /* One reference each, n on: in chunk tasks.  The root's
             * bounds take the references before them, then theirs. */
            ref_job job;
            uint32_t c;
            job.s = s; job.kind = k; job.at = n; job.count = kind_count(s, k);
            job.chunks = job.count / REF_CHUNK + 1;
            if (job.chunks > REF_CHUNKS) job.chunks = REF_CHUNKS;
            rti_sah_run(run, ref_task, &job, (int32_t)job.chunks);
            rti_sah_bounds(s->build_boxes, s->refs, counted, n, &part);
            rti_sah_bounds_add(&root, &part);
            for (c = 0; c < job.chunks; c++) rti_sah_bounds_add(&root, &job.bounds[c]);
            n += job.count;
            counted = n;
        }
    }
    /* Each instance is one reference with the world box of its mesh's
     * (instance.c, after mesh_build.c). */
    for (i = 0; i < s->used.instances; i++)
        if (instance_valid(s, &s->instances[i])) {
            s->refs[n] = REF_MAKE(REF_KIND_INSTANCE, i);
            s->build_boxes[n++] = s->instances[i].box;
        }
    rti_sah_bounds(s->build_boxes, s->refs, counted, n, &part);
    rti_sah_bounds_add(&root, &part);
    s->ref_count = s->built_refs = n;
    s->node_count = 0;
    s->wide_count = 0;
    s->pool_used = 0;
    /* The largest coordinate of the boxes is one of the root box's. */
    for (a = 0; n && a < 3; a++) {
        if (fabsf(root.b.lo[a]) > scale) scale = fabsf(root.b.lo[a]);
        if (fabsf(root.b.hi[a]) > scale) scale = fabsf(root.b.hi[a]);
    }
    for (i = 0; i < s->used.planes; i++)
        if (fabsf(s->planes[i].d) > scale) scale = fabsf(s->planes[i].d);
    s->scale = scale > 0 ? scale : 1.0f;
    if (n == 0) return pack_loose(s);
    tree.boxes = s->build_boxes;
    tree.refs = s->refs;
    tree.nodes = s->nodes;
    tree.n = n;
    tree.root = &root;
    rti_sah_build(&tree, run);
    s->node_count = tree.node_count;
    collapse(s, run);
    pack_blocks(s, run);
    if ((e = pack_loose(s)) != RT_OK) return e;
    drop_block_refs(s);
    return RT_OK;
}

