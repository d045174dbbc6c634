/* wide_walk.h -- the one walk over a wide BVH's nodes, shared by the
 * scene's tree (bvh_traverse.c) and the meshes' (mesh_traverse.c), as two
 * inline iterators that hand out leaves; what a leaf holds and how it is
 * tested stays with the caller.
 *
 *   near: front to back, for the closest hit.  The children a node's box
 *         test hits go on the stack far to near, so the nearest pops first
 *         (equal entry distances: the later slot first); an entry whose
 *         entry distance the shrinking tmax has passed is dropped.
 *   any:  depth first in slot order, for any hit and shadow rays: a
 *         node's hit children are handed out (leaves) or pushed (nodes)
 *         lowest slot first, and the next node is popped only when they
 *         are all out.
 *
 * Both count one visit per node box test.  The order of leaves and of
 * node visits is the order the separate walks had, so every hit and every
 * statistic is unchanged.  Include after the layer headers, in the
 * traversal files only (compiled per instruction set, box_test.h). */
#ifndef WHITTED_WIDE_WALK_H
#define WHITTED_WIDE_WALK_H

#include "box_test.h"

#define WALK_STACK 512          /* >= (NODE_W - 1) * MAX_TREE_DEPTH + 1 */

/* Index of the lowest set bit of m (m != 0). */
static inline int lowest_bit(int m)
{
#if defined(__GNUC__) || defined(__clang__)
    return __builtin_ctz((unsigned)m);
#else
    int k = 0;
    while (!(m & 1)) { m >>= 1; k++; }
    return k;
#endif
}

/* Asks for the cache lines of bytes [p, p + n) (n <= 128) ahead of their
 * use; no effect on any result. */
static inline void walk_prefetch(const void *p, size_t n)
{
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(p);
    __builtin_prefetch((const char *)p + n - 1);
#else
    (void)p; (void)n;
#endif
}

/* Trees of more nodes than this (4 MB of nodes; a mesh's count is its
 * node budget, a triangle in twelve) have the nodes a walk pushes asked
 * for at the push (walk_prefetch_node) and the near walk's slot loop
 * unrolled: at 1e6 mesh triangles, 256 x 256 rays, primary +4%, shadow
 * +3-4% against Embree in the same run.  Trees in cache lose by it: the
 * SPD scenes' shadow rays 6-9%, a 1e5 mesh with 16 x 16 rays 3-10%
 * (while its 256 x 256 rays gained 5%), so trees up to ~2e5 triangles
 * go without (notes of issue 17, mwalk). */
#ifndef WALK_PREFETCH_NODES
#define WALK_PREFETCH_NODES 16384u
#endif

/* The four cache lines of a node a walk will visit later. */
static inline void walk_prefetch_node(const wide_node *n)
{
#if defined(__GNUC__) || defined(__clang__)
    const char *p = (const char *)(const void *)n;
    __builtin_prefetch(p);
    __builtin_prefetch(p + 64);
    __builtin_prefetch(p + 128);
    __builtin_prefetch(p + 192);
#else
    (void)n;
#endif
}

typedef struct { uint32_t child, count; float t; } walk_entry;

typedef struct {
    walk_entry stack[WALK_STACK];
    int top;
} walk_near;

/* Starts at node 0 when the tree has one (nonempty). */
static inline void walk_near_init(walk_near *w, int nonempty, float tmin)
{
    w->stack[0].child = 0;
    w->stack[0].count = 0;
    w->stack[0].t = tmin;
    w->top = nonempty ? 1 : 0;
}

/* The next leaf the ray may reach before tmax: 1 and the slot's child and
 * count (never 0); 0 when the walk is done.  tmax may shrink between
 * calls, never grow.  The hit slots are ordered by entry distance
 * (insertion sort, later slot after earlier on equal distance, so it
 * pops first); the nearest is then taken on without a
 * push and pop, the order unchanged.  Skipping the sort for one or two
 * hits saves instructions but took longer on the SPD scenes (the extra
 * data-dependent branches mispredict; commit log), and a one-hit case
 * measured again at 1e6 primitives saved 3% of the instructions and no
 * time (notes of issue 19).  Tried once more in issue 17 (one hit by the
 * lowest bit, two by a select, more sorted over the set bits): 25% fewer
 * instructions in the 1e5 mesh walk, as fast at 1e6 out of cache and 10%
 * slower with the tree in cache (16 x 16 rays).  pf (large trees): the
 * pushed nodes' lines are asked for at the push, and the slot loop is
 * unrolled. */
static FORCE_INLINE int walk_near_next(walk_near *w, const wide_node *nodes, const box_ray *br, float tmin,
                                       float tmax, uint32_t *child, uint32_t *count, uint64_t *visits, int pf)
{
    while (w->top > 0) {
        walk_entry e = w->stack[--w->top];
        /* The nearest hit child is taken on at once instead of being
         * pushed and popped again: the same order, one push less. */
        for (;;) {
            const wide_node *n;
            float tn[NODE_W];
            int mask, m = 0, order[NODE_W], k;
            if (e.t > tmax) break;      /* the interval shrank past it */
            if (e.count) { *child = e.child; *count = e.count; return 1; }
            n = &nodes[e.child];
            mask = box_test(n, br, tmin, tmax, tn);
            (*visits)++;
            if (!mask) break;
            /* All NODE_W slots in a fixed loop, not the set bits: more
             * instructions, but the loop's own branch never mispredicts
             * (1e4 primitives, alternating runs: 5-8% faster).  Large
             * trees take it unrolled, a branch of its own per slot: at
             * 1e6 mesh triangles primary rays +2-7% (4 of 4 pairs), while
             * the SPD scenes' primary rays were 4-6% slower with it. */
#define WALK_SLOT(k) \
            if (mask & (1 << (k))) { \
                int j = m++; \
                while (j > 0 && tn[order[j - 1]] < tn[k]) { order[j] = order[j - 1]; j--; } \
                order[j] = (k); \
            }
            if (pf) {
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 8
#endif
                for (k = 0; k < NODE_W; k++) WALK_SLOT(k)
            } else {
                for (k = 0; k < NODE_W; k++) WALK_SLOT(k)
            }
#undef WALK_SLOT
            for (k = 0; k < m - 1; k++) {
                walk_entry *s = &w->stack[w->top++];
                s->child = n->child[order[k]];
                s->count = n->count[order[k]];
                s->t = tn[order[k]];
                if (pf && !s->count) walk_prefetch_node(&nodes[s->child]);
            }
            e.child = n->child[order[m - 1]];
            e.count = n->count[order[m - 1]];
            e.t = tn[order[m - 1]];
        }
    }
    return 0;
}

/* Bit k set if slot k of n holds a leaf (count != 0). */
static inline int leaf_slots(const wide_node *n)
{
#if defined(USE_AVX)
    __m256i z = _mm256_cmpeq_epi32(_mm256_loadu_si256((const __m256i *)(const void *)n->count),
                                   _mm256_setzero_si256());
    return ~_mm256_movemask_ps(_mm256_castsi256_ps(z)) & 0xff;
#elif defined(USE_SSE)
    int g, m = 0;
    for (g = 0; g < NODE_W; g += 4)
        m |= _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(
                 _mm_loadu_si128((const __m128i *)(const void *)(n->count + g)), _mm_setzero_si128()))) << g;
    return ~m & ((1 << NODE_W) - 1);
#else
    int k, m = 0;
    for (k = 0; k < NODE_W; k++)
        if (n->count[k]) m |= 1 << k;
    return m;
#endif
}

typedef struct {
    uint32_t stack[WALK_STACK];
    int top, mask;              /* mask: n's hit slots not yet handed out */
    const wide_node *n;
} walk_any;

static inline void walk_any_init(walk_any *w, int nonempty)
{
    w->stack[0] = 0;
    w->top = nonempty ? 1 : 0;
    w->mask = 0;
    w->n = NULL;
}

/* The next leaf in depth-first slot order: 1 and its child and count; 0
 * when done.  A caller that has its answer just stops calling.  pf as
 * for walk_near_next (the pushed nodes' lines asked for).  A visit
 * pushes the node's inner children at once, in a fixed unrolled loop
 * (one branch per slot), and hands out its leaves from a mask after:
 * at 1e6 mesh triangles in cache (16 x 16 rays) shadow rays went from
 * 0.83-0.86 to 1.06-1.14 of Embree's speed, out of cache unchanged, SPD
 * within noise (issue 17).  Over the set bits instead of a fixed loop
 * the same idea was 8% slower. */
static FORCE_INLINE int walk_any_next(walk_any *w, const wide_node *nodes, const box_ray *br, float tmin,
                                      float tmax, uint32_t *child, uint32_t *count, uint64_t *visits, int pf)
{
    for (;;) {
        while (w->mask) {
            int k = lowest_bit(w->mask);
            w->mask &= w->mask - 1;
            if (!w->n->count[k]) {
                w->stack[w->top++] = w->n->child[k];
                if (pf) walk_prefetch_node(&nodes[w->n->child[k]]);
                continue;
            }
            *child = w->n->child[k];
            *count = w->n->count[k];
            return 1;
        }
        if (!w->top) return 0;
        {
            float tn[NODE_W];
            w->n = &nodes[w->stack[--w->top]];
            w->mask = box_test(w->n, br, tmin, tmax, tn);
            (*visits)++;
            if (w->mask) {
                /* The inner children pushed at the visit by an unrolled
                 * loop, so the loop above sees leaves only.  The same
                 * leaves and visits in the same order: no node is popped
                 * before the node's leaves are out. */
                int leaves = w->mask & leaf_slots(w->n), inner = w->mask & ~leaves, k;
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 8
#endif
                for (k = 0; k < NODE_W; k++)
                    if (inner & (1 << k)) {
                        w->stack[w->top++] = w->n->child[k];
                        if (pf) walk_prefetch_node(&nodes[w->n->child[k]]);
                    }
                w->mask = leaves;
            }
        }
    }
}

#endif
