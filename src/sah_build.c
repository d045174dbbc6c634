/* sah_build.c -- the binary BVH by binned SAH (Wald 2007; 32 bins, n + 1
 * for n < 32 primitives) over an array of reference boxes, in the
 * caller's node array, optionally in parallel through a caller's task
 * runner.
 *
 * The tree is a pure function of the references: every node is split by
 * the same rule whatever order the nodes are split in, so the top levels
 * are split breadth first, one task per node of a level, until the level
 * has SAH_SUBTREES nodes; each node left then becomes one task that
 * builds its subtree depth first.  Node pairs are numbered so that no
 * two tasks share one: a split allocates its children's pair, the top
 * levels from the front of the array, each subtree of m references from
 * its own range of 2 (m - 1) nodes, reserved in task order.  The node
 * array (2 n - 1 nodes) then has room for every subtree's worst case.
 * So the tree, and its numbering, are the same for any number of threads
 * and any order in which the runner runs the tasks.
 *
 * A split's one pass over its references bins them; the partition pass
 * that follows also gathers the two children's bounds and centroid bounds,
 * so a child starts with them instead of another pass (min and max do not
 * depend on order: the same boxes as a pass of their own would give). */
#include <string.h>
#include "accel.h"

#define BINS 32
#define LEAF_MAX 4
/* Subtrees handed out as tasks: plenty per thread to balance unequal
 * halves, and few enough that the breadth-first top stays a small part. */
#define SAH_SUBTREES 64

/* ---- boxes for the build, four lanes (x, y, z, unused) with SSE2.  Grow
 * is written min(o, b) / max(o, b), which is o < b ? o : b: exactly the
 * scalar `if (o < b) b = o`, so both builds give the same boxes and the
 * same tree (make test-scalar). */
#if CONFIG_SSE2
#include <emmintrin.h>
typedef struct { __m128 lo, hi; } box4;
static inline void b4_empty(box4 *b) { b->lo = _mm_set1_ps(INFINITY); b->hi = _mm_set1_ps(-INFINITY); }
/* A reference box as lo (x, y, z, -) and hi (x, y, z, -): two loads
 * inside its 24 bytes and a shuffle. */
static inline box4 b4_load(const bvh_box *p)
{
    const float *f = (const float *)(const void *)p;
    box4 b;
    __m128 h = _mm_loadu_ps(f + 2);
    b.lo = _mm_loadu_ps(f);
    b.hi = _mm_shuffle_ps(h, h, _MM_SHUFFLE(3, 3, 2, 1));
    return b;
}
static inline void b4_grow(box4 *b, box4 o) { b->lo = _mm_min_ps(o.lo, b->lo); b->hi = _mm_max_ps(o.hi, b->hi); }
static inline void b4_grow_centre(box4 *cb, box4 o)
{
    __m128 c = _mm_mul_ps(_mm_set1_ps(0.5f), _mm_add_ps(o.lo, o.hi));
    cb->lo = _mm_min_ps(c, cb->lo);
    cb->hi = _mm_max_ps(c, cb->hi);
}
static inline void b4_store(box4 b, bvh_box *out)
{
    float lo[4], hi[4];
    _mm_storeu_ps(lo, b.lo);
    _mm_storeu_ps(hi, b.hi);
    memcpy(out->lo, lo, sizeof out->lo);
    memcpy(out->hi, hi, sizeof out->hi);
}
/* bin_of on the three axes at once: the same subtraction, product and
 * clamps, lane by lane. */
typedef struct { __m128 lo, scale, last; } binner;
static inline void binner_init(binner *q, const bvh_box *cb, const float scale[3], int nb)
{
    q->lo = _mm_setr_ps(cb->lo[0], cb->lo[1], cb->lo[2], 0.0f);
    q->scale = _mm_setr_ps(scale[0], scale[1], scale[2], 0.0f);
    q->last = _mm_set1_ps((float)(nb - 1));
}
static inline void bins3(const binner *q, box4 o, int k[4])
{
    __m128 c = _mm_mul_ps(_mm_set1_ps(0.5f), _mm_add_ps(o.lo, o.hi));
    __m128 f = _mm_mul_ps(_mm_sub_ps(c, q->lo), q->scale);
    f = _mm_and_ps(f, _mm_cmpgt_ps(f, _mm_setzero_ps()));  /* !(f > 0), NaN included: bin 0 */
    _mm_storeu_si128((__m128i *)(void *)k, _mm_cvttps_epi32(_mm_min_ps(f, q->last)));
}
#else
typedef bvh_box box4;
static inline void b4_empty(box4 *b)
{
    b->lo[0] = b->lo[1] = b->lo[2] = INFINITY;
    b->hi[0] = b->hi[1] = b->hi[2] = -INFINITY;
}
static inline box4 b4_load(const bvh_box *p) { return *p; }
static inline void b4_grow(box4 *b, box4 o)
{
    int i;
    for (i = 0; i < 3; i++) {
        if (o.lo[i] < b->lo[i]) b->lo[i] = o.lo[i];
        if (o.hi[i] > b->hi[i]) b->hi[i] = o.hi[i];
    }
}
static inline void b4_grow_centre(box4 *cb, box4 o)
{
    int a;
    for (a = 0; a < 3; a++) {
        float c = 0.5f * (o.lo[a] + o.hi[a]);
        if (c < cb->lo[a]) cb->lo[a] = c;
        if (c > cb->hi[a]) cb->hi[a] = c;
    }
}
static inline void b4_store(box4 b, bvh_box *out) { *out = b; }
typedef struct { float lo[3], scale[3]; int nb; } binner;
static inline void binner_init(binner *q, const bvh_box *cb, const float scale[3], int nb)
{
    int a;
    for (a = 0; a < 3; a++) { q->lo[a] = cb->lo[a]; q->scale[a] = scale[a]; }
    q->nb = nb;
}
static int bin_of(float centre, float lo, float scale, int bins);
static inline void bins3(const binner *q, box4 o, int k[4])
{
    int a;
    for (a = 0; a < 3; a++) k[a] = bin_of(0.5f * (o.lo[a] + o.hi[a]), q->lo[a], q->scale[a], q->nb);
}
#endif

/* Half the surface area, x y + y z + z x in that order (as the scalar
 * formula adds them); an empty box has none. */
#if CONFIG_SSE2
static FORCE_INLINE float b4_area(box4 b)
{
    __m128 d = _mm_sub_ps(b.hi, b.lo);
    __m128 p = _mm_mul_ps(d, _mm_shuffle_ps(d, d, _MM_SHUFFLE(3, 0, 2, 1)));   /* xy, yz, zx */
    __m128 sum = _mm_add_ss(_mm_add_ss(p, _mm_shuffle_ps(p, p, _MM_SHUFFLE(1, 1, 1, 1))),
                            _mm_shuffle_ps(p, p, _MM_SHUFFLE(2, 2, 2, 2)));
    if (!(_mm_cvtss_f32(d) >= 0)) return 0;
    return _mm_cvtss_f32(sum);
}
#else
static FORCE_INLINE float b4_area(box4 b)
{
    float dx = b.hi[0] - b.lo[0], dy = b.hi[1] - b.lo[1], dz = b.hi[2] - b.lo[2];
    if (!(dx >= 0)) return 0;
    return dx * dy + dy * dz + dz * dx;
}
#endif

static float box_area(const bvh_box *b) { return b4_area(b4_load(b)); }

static float box_centre(const bvh_box *b, int axis) { return 0.5f * (b->lo[axis] + b->hi[axis]); }

/* Bin of a centroid, clamped in float before the cast: boxes of huge
 * finite primitives reach Inf, and (Inf - lo) * 0 is NaN, whose int cast
 * is undefined (found by tools/fuzz/fuzz_api). */
static int bin_of(float centre, float lo, float scale, int bins)
{
    float f = (centre - lo) * scale;
    if (!(f > 0)) return 0;
    return f >= (float)bins ? bins - 1 : (int)f;
}

/* SAH cost of a leaf as the leaf packing will lay it out: triangles and
 * spheres are tested four at a time (triangle4.c, sphere4.c) when a leaf
 * holds only one of the two kinds, so such a leaf costs its blocks, not
 * its primitives (Wald et al., "Embree", 2014); a four-sphere test costs
 * about SPH4_COST single ones.  Mixed leaves test every primitive; cones
 * and polygons cost OTHER_COST triangle tests each (docs/performance-
 * notes.md has the measurements behind both). */
#define SPH4_COST 3.0f
#define OTHER_COST 4.0f
static FORCE_INLINE float leaf_cost(uint32_t triangles, uint32_t spheres, uint32_t n)
{
    if (triangles == n) return (float)((n + 3) / 4);
    if (spheres == n && n > 1 && SPH4_COST * (float)((n + 3) / 4) < (float)n) return SPH4_COST * (float)((n + 3) / 4);
    return (float)(triangles + spheres) + OTHER_COST * (float)(n - triangles - spheres);
}

/* A node still to be split: its references, bounds and centroid bounds. */
typedef struct {
    uint32_t node, begin, end, depth;
    uint32_t tris, sphs;       /* how many of the references are triangles, spheres */
    bvh_box b, cb;
} sah_task;

/* Bounds, centroid bounds and kind counts of [begin, end) into k. */
static void bounds_of(const sah_tree *t, uint32_t begin, uint32_t end, sah_task *k)
{
    box4 bb, cc;
    uint32_t i;
    b4_empty(&bb);
    b4_empty(&cc);
    k->tris = k->sphs = 0;
    for (i = begin; i < end; i++) {
        box4 o = b4_load(&t->boxes[i]);
        b4_grow(&bb, o);
        b4_grow_centre(&cc, o);
        k->tris += REF_KIND(t->refs[i]) == RT_KIND_TRIANGLE;
        k->sphs += REF_KIND(t->refs[i]) == RT_KIND_SPHERE;
    }
    b4_store(bb, &k->b);
    b4_store(cc, &k->cb);
}

/* The best binned-SAH plane of boxes[begin, end) (see accel.h). */
void rti_sah_best_plane(const bvh_box *boxes, const uint32_t *refs, uint32_t begin, uint32_t end, const bvh_box *cb,
                    uint32_t tris, uint32_t sphs, sah_plane *p)
{
    box4 bin_box[3][BINS];
    float left_area[BINS];
    uint32_t bin_n[3][BINS], bin_t[3][BINS], bin_s[3][BINS], left_n[BINS], left_t[BINS], left_s[BINS], i;
    /* One kind only (the usual case): per-bin kind counts follow from
     * the bin counts. */
    int one_kind = !refs || tris == end - begin || sphs == end - begin || (tris == 0 && sphs == 0);
    /* A node of n primitives needs no more than about n bins: the bins'
     * fixed cost (clearing, two sweeps per axis) dominated the build of
     * the many small nodes near the leaves. */
    int nb = end - begin < BINS ? (int)(end - begin) + 1 : BINS;
    int axis, b;
    binner q;
    p->axis = -1;
    p->bin = 0;
    p->nb = nb;
    p->cost = INFINITY;
    for (axis = 0; axis < 3; axis++) {
        float ext = cb->hi[axis] - cb->lo[axis];
        p->scale[axis] = ext > 0 ? (float)nb / ext : 0;
        for (b = 0; b < nb; b++) {
            b4_empty(&bin_box[axis][b]);
            bin_n[axis][b] = bin_t[axis][b] = bin_s[axis][b] = 0;
        }
    }
    binner_init(&q, cb, p->scale, nb);
    if (one_kind)
        for (i = begin; i < end; i++) {
            box4 o = b4_load(&boxes[i]);
            int kb[4];
            bins3(&q, o, kb);
            for (axis = 0; axis < 3; axis++) {
                bin_n[axis][kb[axis]]++;
                b4_grow(&bin_box[axis][kb[axis]], o);
            }
        }
    else
        for (i = begin; i < end; i++) {
            box4 o = b4_load(&boxes[i]);
            uint32_t tri = REF_KIND(refs[i]) == RT_KIND_TRIANGLE, sph = REF_KIND(refs[i]) == RT_KIND_SPHERE;
            int kb[4];
            bins3(&q, o, kb);
            for (axis = 0; axis < 3; axis++) {
                bin_n[axis][kb[axis]]++;
                bin_t[axis][kb[axis]] += tri;
                bin_s[axis][kb[axis]] += sph;
                b4_grow(&bin_box[axis][kb[axis]], o);
            }
        }
    if (one_kind)
        for (axis = 0; axis < 3; axis++)
            for (b = 0; b < nb; b++) {
                bin_t[axis][b] = tris ? bin_n[axis][b] : 0;
                bin_s[axis][b] = sphs ? bin_n[axis][b] : 0;
            }
    for (axis = 0; axis < 3; axis++) {
        box4 acc, rb;
        uint32_t n = 0, tr = 0, sp = 0, right_n = 0, right_t = 0, right_s = 0;
        if (p->scale[axis] == 0) continue;
        b4_empty(&acc);
        for (b = 0; b < nb - 1; b++) {
            b4_grow(&acc, bin_box[axis][b]);
            n += bin_n[axis][b];
            tr += bin_t[axis][b];
            sp += bin_s[axis][b];
            left_area[b] = b4_area(acc);
            left_n[b] = n;
            left_t[b] = tr;
            left_s[b] = sp;
        }
        b4_empty(&rb);
        for (b = nb - 1; b > 0; b--) {
            float cost;
            b4_grow(&rb, bin_box[axis][b]);
            right_n += bin_n[axis][b];
            right_t += bin_t[axis][b];
            right_s += bin_s[axis][b];
            if (left_n[b - 1] == 0 || right_n == 0) continue;
            cost = left_area[b - 1] * leaf_cost(left_t[b - 1], left_s[b - 1], left_n[b - 1]) +
                   b4_area(rb) * leaf_cost(right_t, right_s, right_n);
            if (cost < p->cost) { p->cost = cost; p->axis = axis; p->bin = b; }
        }
    }
}

/* Partition by plane p (see accel.h). */
uint32_t rti_sah_partition(bvh_box *boxes, uint32_t *refs, int kinds, uint32_t begin, uint32_t end, const bvh_box *cb,
                       const sah_plane *p, bvh_box b[2], bvh_box cbs[2], uint32_t tris[2], uint32_t sphs[2])
{
    box4 kid[2], kid_cb[2];
    uint32_t i, mid = begin;
    int a = p->axis;
    b4_empty(&kid[0]); b4_empty(&kid[1]);
    b4_empty(&kid_cb[0]); b4_empty(&kid_cb[1]);
    tris[0] = tris[1] = sphs[0] = sphs[1] = 0;
    for (i = begin; i < end; i++) {
        box4 o = b4_load(&boxes[i]);
        int side = bin_of(box_centre(&boxes[i], a), cb->lo[a], p->scale[a], p->nb) >= p->bin;
        b4_grow(&kid[side], o);
        b4_grow_centre(&kid_cb[side], o);
        if (kinds) {
            tris[side] += REF_KIND(refs[i]) == RT_KIND_TRIANGLE;
            sphs[side] += REF_KIND(refs[i]) == RT_KIND_SPHERE;
        } else
            tris[side]++;
        if (!side) {
            bvh_box tb = boxes[i];
            uint32_t tr = refs[i];
            boxes[i] = boxes[mid]; refs[i] = refs[mid];
            boxes[mid] = tb; refs[mid] = tr;
            mid++;
        }
    }
    for (i = 0; i < 2; i++) {
        b4_store(kid[i], &b[i]);
        b4_store(kid_cb[i], &cbs[i]);
    }
    return mid;
}

/* Binned SAH split of task k's references; returns the split index, or
 * begin if a leaf is cheaper, and the two children.  Reorders the
 * references and their boxes within [begin, end). */
static uint32_t sah_split(const sah_tree *t, const sah_task *k, sah_task kids[2])
{
    uint32_t begin = k->begin, end = k->end, mid, tris[2], sphs[2];
    sah_plane p;
    int i;
    /* Up to LEAF_MAX triangles are one block: the leaf costs one test, no
     * split can cost less than the threshold below (0), so they are a
     * leaf without binning. */
    if (end - begin <= LEAF_MAX && k->tris == end - begin) return begin;
    rti_sah_best_plane(t->boxes, t->refs, begin, end, &k->cb, k->tris, k->sphs, &p);
    /* Leaf cost against traversal (1 * area) plus the children's cost. */
    if (p.axis < 0) return begin;
    if (end - begin <= LEAF_MAX && p.cost >= box_area(&k->b) * (leaf_cost(k->tris, k->sphs, end - begin) - 1.0f))
        return begin;
    {
        bvh_box b[2], cbs[2];
        mid = rti_sah_partition(t->boxes, t->refs, 1, begin, end, &k->cb, &p, b, cbs, tris, sphs);
        if (mid == begin || mid == end) {
            mid = begin + (end - begin) / 2;
            bounds_of(t, begin, mid, &kids[0]);
            bounds_of(t, mid, end, &kids[1]);
            return mid;
        }
        for (i = 0; i < 2; i++) {
            kids[i].b = b[i];
            kids[i].cb = cbs[i];
            kids[i].tris = tris[i];
            kids[i].sphs = sphs[i];
        }
    }
    return mid;
}

static void set_node_box(bvh_node *n, const bvh_box *b)
{
    memcpy(n->lo, b->lo, sizeof n->lo);
    memcpy(n->hi, b->hi, sizeof n->hi);
}

static void give_pair(const sah_tree *t, uint32_t node, uint32_t *next, sah_task kids[2])
{
    t->nodes[node].index = *next;
    kids[0].node = *next;
    kids[1].node = *next + 1;
    *next += 2;
}

/* Splits task k once: 1 and the children as tasks, or 0 if the node
 * became a leaf.  The children's pair of nodes is *next, which moves on by
 * 2; next NULL leaves the pair to the caller (give_pair). */
static int split_once(const sah_tree *t, const sah_task *k, uint32_t *next, sah_task kids[2])
{
    bvh_node *node = &t->nodes[k->node];
    uint32_t mid;
    set_node_box(node, &k->b);
    mid = (k->end - k->begin <= 1 || k->depth >= MAX_TREE_DEPTH) ? k->begin : sah_split(t, k, kids);
    if (mid == k->begin) {
        node->index = k->begin;
        node->count = k->end - k->begin;
        return 0;
    }
    node->count = 0;
    kids[0].begin = k->begin; kids[0].end = mid; kids[0].depth = k->depth + 1;
    kids[1].begin = mid; kids[1].end = k->end; kids[1].depth = k->depth + 1;
    if (next) give_pair(t, k->node, next, kids);
    return 1;
}

/* The subtree under k, depth first, its pairs from *next on. */
static void build_subtree(const sah_tree *t, const sah_task *root, uint32_t next)
{
    sah_task stack[2 * MAX_TREE_DEPTH + 8];
    int top = 0;
    stack[top++] = *root;
    while (top > 0) {
        sah_task k = stack[--top], kids[2];
        if (split_once(t, &k, &next, kids)) {
            stack[top++] = kids[0];
            stack[top++] = kids[1];
        }
    }
}

/* ---- the parallel top: one task per node of a level, then per subtree */

typedef struct {
    const sah_tree *t;
    sah_task *level;       /* this level's nodes */
    sah_task *kids;        /* 2 per node: what its split gave */
    int32_t *split;        /* 1 if the node split */
    uint32_t *next;        /* a subtree's first pair */
} level_job;

static void split_task(void *ctx, int32_t i)
{
    level_job *j = ctx;
    j->split[i] = split_once(j->t, &j->level[i], NULL, &j->kids[2 * i]);
}

static void subtree_task(void *ctx, int32_t i)
{
    level_job *j = ctx;
    build_subtree(j->t, &j->level[i], j->next[i]);
}

static void run_tasks(const sah_runner *run, rt_task_fn fn, void *ctx, int32_t count)
{
    int32_t i;
    if (count <= 0) return;
    if (run && run->fn && count > 1) { run->fn(run->ud, fn, ctx, count); return; }
    for (i = 0; i < count; i++) fn(ctx, i);
}

void rti_sah_build(sah_tree *t, const sah_runner *run)
{
    /* A level of the top has at most SAH_SUBTREES nodes: twice that for
     * the children of a level's splits. */
    sah_task level[SAH_SUBTREES], kids[2 * SAH_SUBTREES];
    int32_t split[SAH_SUBTREES], count = 1, i;
    uint32_t next[SAH_SUBTREES], top_next = 1, reserve;
    /* 1 + 2 (top splits) + 2 (m - 1) per subtree of m references is at
     * most 2 n - 1 nodes (every leaf holds a reference). */
    level_job job;
    t->node_count = 0;
    if (t->n == 0) return;
    level[0].node = 0; level[0].begin = 0; level[0].end = t->n; level[0].depth = 0;
    bounds_of(t, 0, t->n, &level[0]);
    job.t = t; job.level = level; job.kids = kids; job.split = split; job.next = next;
    /* Breadth first while a level's children still fit in one level. */
    while (count > 0 && 2 * count <= SAH_SUBTREES) {
        int32_t made = 0;
        run_tasks(run, split_task, &job, count);
        /* Pairs in node order, after the level: the same numbers whatever
         * order the tasks ran in. */
        for (i = 0; i < count; i++)
            if (split[i]) {
                give_pair(t, level[i].node, &top_next, &kids[2 * i]);
                kids[made++] = kids[2 * i];
                kids[made++] = kids[2 * i + 1];
            }
        memcpy(level, kids, sizeof(sah_task) * (size_t)made);
        count = made;
    }
    /* Each remaining node: its subtree from its own range of pairs. */
    reserve = top_next;
    for (i = 0; i < count; i++) {
        next[i] = reserve;
        reserve += 2 * (level[i].end - level[i].begin - 1);
    }
    run_tasks(run, subtree_task, &job, count);
    t->node_count = reserve;
}
