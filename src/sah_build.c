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

/* Built twice (Makefile, accel.h): as is, its split and build calls
 * named _base, and with -mavx2 -DSAH_SUFFIX=_avx2; the base build alone
 * holds the helpers both share and the calls that pick a build. */
#ifndef SAH_SUFFIX
#define SAH_SUFFIX _base
#define SAH_BASE 1
#else
#define SAH_BASE 0
#endif
#define SAH_CAT2(a, b) a##b
#define SAH_CAT(a, b) SAH_CAT2(a, b)
#define rti_sah_build SAH_CAT(rti_sah_build, SAH_SUFFIX)
#define rti_sah_best_plane SAH_CAT(rti_sah_best_plane, SAH_SUFFIX)
#define rti_sah_partition SAH_CAT(rti_sah_partition, SAH_SUFFIX)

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
static inline __m128i bins3v(const binner *q, box4 o)
{
    __m128 c = _mm_mul_ps(_mm_set1_ps(0.5f), _mm_add_ps(o.lo, o.hi));
    __m128 f = _mm_mul_ps(_mm_sub_ps(c, q->lo), q->scale);
    f = _mm_and_ps(f, _mm_cmpgt_ps(f, _mm_setzero_ps()));  /* !(f > 0), NaN included: bin 0 */
    return _mm_cvttps_epi32(_mm_min_ps(f, q->last));
}
static inline void bins3(const binner *q, box4 o, int k[4]) { _mm_storeu_si128((__m128i *)(void *)k, bins3v(q, o)); }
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

#if !CONFIG_SSE2
/* Bin of a centroid, clamped in float before the cast: boxes of huge
 * finite primitives reach Inf, and (Inf - lo) * 0 is NaN, whose int cast
 * is undefined (found by tools/fuzz/fuzz_api). */
static int bin_of(float centre, float lo, float scale, int bins)
{
    float f = (centre - lo) * scale;
    if (!(f > 0)) return 0;
    return f >= (float)bins ? bins - 1 : (int)f;
}
#endif

/* SAH cost of a leaf as the leaf packing will lay it out: triangles and
 * spheres are tested four at a time (triangle4.c, sphere4.c) when a leaf
 * holds only one of the two kinds, so such a leaf costs its blocks, not
 * its primitives (Wald et al., "Embree", 2014); a four-sphere block costs
 * SPH4_COST (1: one test, as a triangle block, and as Embree prices its
 * blocks; at 3, the cost of about three single tests, SAH made leaves of
 * one sphere and the wide nodes were half empty: 115 bytes per sphere at
 * 1e6 against 71 now, docs/performance-notes.md).  Mixed leaves test every primitive; cones
 * and polygons cost OTHER_COST triangle tests each (docs/performance-
 * notes.md has the measurements behind both). */
#define SPH4_COST 1.0f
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

#if SAH_BASE
/* Bounds, centroid bounds and kind counts (see accel.h). */
void rti_sah_bounds(const bvh_box *boxes, const uint32_t *refs, uint32_t begin, uint32_t end, sah_bounds *k)
{
    box4 bb, cc;
    uint32_t i;
    b4_empty(&bb);
    b4_empty(&cc);
    k->tris = k->sphs = 0;
    for (i = begin; i < end; i++) {
        box4 o = b4_load(&boxes[i]);
        b4_grow(&bb, o);
        b4_grow_centre(&cc, o);
        k->tris += REF_KIND(refs[i]) == RT_KIND_TRIANGLE;
        k->sphs += REF_KIND(refs[i]) == RT_KIND_SPHERE;
    }
    b4_store(bb, &k->b);
    b4_store(cc, &k->cb);
}

void rti_sah_bounds_add(sah_bounds *o, const sah_bounds *a)
{
    box_grow(&o->b, &a->b);
    box_grow(&o->cb, &a->cb);
    o->tris += a->tris;
    o->sphs += a->sphs;
}

#endif

/* Bounds, centroid bounds and kind counts of [begin, end) into k. */
static void bounds_of(const sah_tree *t, uint32_t begin, uint32_t end, sah_task *k)
{
    sah_bounds o;
    rti_sah_bounds(t->boxes, t->refs, begin, end, &o);
    k->b = o.b;
    k->cb = o.cb;
    k->tris = o.tris;
    k->sphs = o.sphs;
}

/* Bins for a node of n references: n + 1 below BINS.  A node of n
 * primitives needs no more than about n bins: the bins' fixed cost
 * (clearing, two sweeps per axis) dominated the build of the many small
 * nodes near the leaves.  (Fewer bins for nodes of tens to hundreds, as
 * Embree's 4 + n / 20, saved another 10% of the build's instructions at
 * the same SAH cost, but it changes the tree, and an SPD image (rings:
 * four pixels by 2e-5, a tie between two primitives' hits).) */
static int bins_for(uint32_t n) { return n < BINS ? (int)n + 1 : BINS; }

/* ---- one split: bins, then the plane, then the partition.  A range of
 * PAR_MIN references or more is cut into chunks (how many depends on its
 * size alone): each chunk is binned, and partitioned in place, as a task
 * of its own, and the chunks' bins merge into the same counts and boxes
 * one pass would give (sums and min / max do not depend on order), so
 * the plane is the same as a serial binning's; after the chunks'
 * partitions the references on the wrong side of the range's split point
 * are swapped pairwise, again in tasks.  The order the references end up
 * in is then a function of the range alone, whatever runs the tasks. */
#define CHUNK 16384u
#define PAR_MIN (2u * CHUNK)
#define MAX_CHUNKS 32u
/* Bins merge to the same counts and boxes from any chunks, so a range
 * that a caller with a runner splits (a mesh's root node opens several
 * below PAR_MIN one after another) is binned in chunks of BIN_CHUNK from
 * BIN_PAR_MIN on; its partition stays one pass (chunks would change the
 * order). */
#define BIN_CHUNK 4096u
#define BIN_PAR_MIN (2u * BIN_CHUNK)

/* Counts bin by bin, the three axes side by side (and a fourth lane
 * unused), so the sweep takes all three axes at once. */
typedef struct {
    box4 box[BINS][4];                              /* [bin][axis], the fourth unused */
    uint32_t n[BINS][4], t[BINS][4], s[BINS][4];   /* t, s: mixed ranges only */
} sah_bins;

static void bins_clear(sah_bins *B, int nb, int one_kind)
{
    int axis, b;
    for (b = 0; b < nb; b++)
        for (axis = 0; axis < 3; axis++) b4_empty(&B->box[b][axis]);
    memset(B->n, 0, sizeof B->n[0] * (size_t)nb);
    if (!one_kind) {
        memset(B->t, 0, sizeof B->t[0] * (size_t)nb);
        memset(B->s, 0, sizeof B->s[0] * (size_t)nb);
    }
}

static void bins_merge(sah_bins *B, const sah_bins *o, int nb, int one_kind);
/* From this many references a one-kind fill uses two sets of bins. */
#define FILL2_MIN 256u
static void bins_fill(sah_bins *B, const binner *q, const bvh_box *boxes, const uint32_t *refs, uint32_t begin,
                      uint32_t end, int nb, int one_kind)
{
    uint32_t i;
    int axis;
    (void)nb;   /* the scalar build's fill has one set of bins */
#if CONFIG_SSE2
    /* Bin k of axis a: its count is at byte 16 k + 4 a of n, its box at
     * eight times that in box; one vector of those offsets. */
    if (one_kind) {
        char *nc = (char *)(void *)B->n, *bc = (char *)(void *)B->box;
        const __m128i lane = _mm_setr_epi32(0, 4, 8, 12);
#define BIN_ONE(B_N, B_BOX, at)                                                                          \
        do {                                                                                             \
            box4 o = b4_load(&boxes[at]);                                                                \
            __m128i off = _mm_add_epi32(_mm_slli_epi32(bins3v(q, o), 4), lane);                          \
            size_t o0 = (uint32_t)_mm_cvtsi128_si32(off);                                                \
            size_t o1 = (uint32_t)_mm_cvtsi128_si32(_mm_shuffle_epi32(off, _MM_SHUFFLE(1, 1, 1, 1)));    \
            size_t o2 = (uint32_t)_mm_cvtsi128_si32(_mm_shuffle_epi32(off, _MM_SHUFFLE(2, 2, 2, 2)));    \
            (*(uint32_t *)(void *)(B_N + o0))++;                                                         \
            b4_grow((box4 *)(void *)(B_BOX + 8 * o0), o);                                                \
            (*(uint32_t *)(void *)(B_N + o1))++;                                                         \
            b4_grow((box4 *)(void *)(B_BOX + 8 * o1), o);                                                \
            (*(uint32_t *)(void *)(B_N + o2))++;                                                         \
            b4_grow((box4 *)(void *)(B_BOX + 8 * o2), o);                                                \
        } while (0)
        i = begin;
        if (end - begin >= FILL2_MIN) {
            /* Neighbouring references mostly fall in the same bins, so
             * each one's update would wait on the one before (a load of
             * what was just stored): every other reference goes to a
             * second set of bins instead, merged after (sums and min /
             * max: the same bins in any order). */
            sah_bins B2;
            char *nc2 = (char *)(void *)B2.n, *bc2 = (char *)(void *)B2.box;
            bins_clear(&B2, nb, 1);
            for (; i + 1 < end; i += 2) {
                BIN_ONE(nc, bc, i);
                BIN_ONE(nc2, bc2, i + 1);
            }
            if (i < end) BIN_ONE(nc, bc, i);
            bins_merge(B, &B2, nb, 1);
        } else
            for (; i < end; i++) BIN_ONE(nc, bc, i);
#undef BIN_ONE
    } else
#else
    if (one_kind)
        for (i = begin; i < end; i++) {
            box4 o = b4_load(&boxes[i]);
            int kb[4];
            bins3(q, o, kb);
            B->n[kb[0]][0]++;
            b4_grow(&B->box[kb[0]][0], o);
            B->n[kb[1]][1]++;
            b4_grow(&B->box[kb[1]][1], o);
            B->n[kb[2]][2]++;
            b4_grow(&B->box[kb[2]][2], o);
        }
    else
#endif
        for (i = begin; i < end; i++) {
            box4 o = b4_load(&boxes[i]);
            uint32_t tri = REF_KIND(refs[i]) == RT_KIND_TRIANGLE, sph = REF_KIND(refs[i]) == RT_KIND_SPHERE;
            int kb[4];
            bins3(q, o, kb);
            for (axis = 0; axis < 3; axis++) {
                B->n[kb[axis]][axis]++;
                B->t[kb[axis]][axis] += tri;
                B->s[kb[axis]][axis] += sph;
                b4_grow(&B->box[kb[axis]][axis], o);
            }
        }
}

static void bins_merge(sah_bins *B, const sah_bins *o, int nb, int one_kind)
{
    int axis, b;
    for (axis = 0; axis < 3; axis++)
        for (b = 0; b < nb; b++) {
            b4_grow(&B->box[b][axis], o->box[b][axis]);
            B->n[b][axis] += o->n[b][axis];
            if (!one_kind) {
                B->t[b][axis] += o->t[b][axis];
                B->s[b][axis] += o->s[b][axis];
            }
        }
}

/* The cheapest plane over the bins: axes in order, each from its last
 * bin down, the first of equal costs kept. */
#if CONFIG_SSE2
/* All three axes at once, lane by lane the scalar sweep's arithmetic in
 * the same order (so the same plane, bit for bit: make test-scalar):
 * b4_area's x y + y z + z x of three boxes transposed, leaf_cost's cases
 * as masks, and each lane's first best bin, then the first best axis. */
static FORCE_INLINE __m128 area3(box4 a0, box4 a1, box4 a2)
{
    __m128 dx = _mm_sub_ps(a0.hi, a0.lo), dy = _mm_sub_ps(a1.hi, a1.lo), dz = _mm_sub_ps(a2.hi, a2.lo);
    __m128 dw = _mm_setzero_ps(), sum;
    _MM_TRANSPOSE4_PS(dx, dy, dz, dw);   /* dx = the three boxes' x extents, ... */
    sum = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dy), _mm_mul_ps(dy, dz)), _mm_mul_ps(dz, dx));
    return _mm_and_ps(sum, _mm_cmpge_ps(dx, _mm_setzero_ps()));
}
static FORCE_INLINE __m128 sel(__m128 m, __m128 a, __m128 b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); }
static FORCE_INLINE __m128 leaf_cost3(__m128i t, __m128i sp, __m128i n)
{
    __m128 blocks = _mm_cvtepi32_ps(_mm_srli_epi32(_mm_add_epi32(n, _mm_set1_epi32(3)), 2)), fn = _mm_cvtepi32_ps(n);
    __m128 sph = _mm_mul_ps(_mm_set1_ps(SPH4_COST), blocks);
    __m128 other = _mm_add_ps(_mm_cvtepi32_ps(_mm_add_epi32(t, sp)),
                              _mm_mul_ps(_mm_set1_ps(OTHER_COST), _mm_cvtepi32_ps(_mm_sub_epi32(_mm_sub_epi32(n, t), sp))));
    __m128 is_tri = _mm_castsi128_ps(_mm_cmpeq_epi32(t, n));
    __m128 is_sph = _mm_and_ps(_mm_castsi128_ps(_mm_and_si128(_mm_cmpeq_epi32(sp, n), _mm_cmpgt_epi32(n, _mm_set1_epi32(1)))),
                               _mm_cmplt_ps(sph, fn));
    return sel(is_tri, blocks, sel(is_sph, sph, other));
}
/* Leaf costs by what a range holds: one kind of triangles (blocks), of
 * spheres, of neither, or mixed (per-bin kind counts).  Each is
 * leaf_cost3 of the counts that range gives, its cases folded: spheres
 * cost SPH4_COST per block where that is below one per sphere and n > 1,
 * else n (n + 4 * 0). */
enum { LC_TRI, LC_SPH, LC_OTHER, LC_MIXED };
static FORCE_INLINE __m128 lc_of(int mode, __m128i t, __m128i sp, __m128i n)
{
    __m128i zero = _mm_setzero_si128();
    __m128 blocks;
    if (mode == LC_OTHER) return leaf_cost3(zero, zero, n);
    if (mode == LC_MIXED) return leaf_cost3(t, sp, n);
    blocks = _mm_cvtepi32_ps(_mm_srli_epi32(_mm_add_epi32(n, _mm_set1_epi32(3)), 2));
    if (mode == LC_TRI) return blocks;
    {
        __m128 fn = _mm_cvtepi32_ps(n), sph = _mm_mul_ps(_mm_set1_ps(SPH4_COST), blocks);
        __m128 many = _mm_castsi128_ps(_mm_cmpgt_epi32(n, _mm_set1_epi32(1)));
        return sel(_mm_and_ps(many, _mm_cmplt_ps(sph, fn)), sph, fn);
    }
}
/* One side's running sums as the sweep takes bin b into it: its boxes
 * on the three axes, its count and (mixed kinds) its triangle and sphere
 * counts; the side's cost (area times leaf cost) for each axis. */
typedef struct {
    box4 a0, a1, a2;
    __m128i n, tr, sp;
} sweep_side;
static FORCE_INLINE void side_empty(sweep_side *d)
{
    b4_empty(&d->a0);
    b4_empty(&d->a1);
    b4_empty(&d->a2);
    d->n = d->tr = d->sp = _mm_setzero_si128();
}
static FORCE_INLINE __m128 side_take(sweep_side *d, const sah_bins *B, int b, int mode)
{
    b4_grow(&d->a0, B->box[b][0]);
    b4_grow(&d->a1, B->box[b][1]);
    b4_grow(&d->a2, B->box[b][2]);
    d->n = _mm_add_epi32(d->n, _mm_loadu_si128((const __m128i *)(const void *)B->n[b]));
    if (mode == LC_MIXED) {
        d->tr = _mm_add_epi32(d->tr, _mm_loadu_si128((const __m128i *)(const void *)B->t[b]));
        d->sp = _mm_add_epi32(d->sp, _mm_loadu_si128((const __m128i *)(const void *)B->s[b]));
    }
    return _mm_mul_ps(area3(d->a0, d->a1, d->a2), lc_of(mode, d->tr, d->sp, d->n));
}
/* The left side's cost of every plane (area times leaf cost) in a first
 * pass, +Inf where the left side is empty or the axis flat: then that
 * plane's cost is Inf or NaN, never below the best, as the scalar sweep
 * skips it.  The boxes stay in registers, the axes unrolled. */
static FORCE_INLINE void sweep_mode(const sah_bins *B, int nb, int mode, sah_plane *p)
{
    __m128 left[BINS], inf = _mm_set1_ps(INFINITY), best = inf;
    __m128i zero = _mm_setzero_si128(), best_bin = zero, bv;
    __m128 axes = _mm_cmpneq_ps(_mm_setr_ps(p->scale[0], p->scale[1], p->scale[2], 0), _mm_setzero_ps());
    sweep_side d;
    float bc[4];
    int32_t bb[4];
    int axis, b;
    side_empty(&d);
    for (b = 0; b < nb - 1; b++) {
        __m128 cost = side_take(&d, B, b, mode);
        left[b] = sel(_mm_andnot_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(d.n, zero)), axes), cost, inf);
    }
    side_empty(&d);
    bv = _mm_set1_epi32(nb - 1);
    for (b = nb - 1; b > 0; b--) {
        __m128 cost = _mm_add_ps(left[b - 1], side_take(&d, B, b, mode)), ok;
        ok = _mm_andnot_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(d.n, zero)), _mm_cmplt_ps(cost, best));
        best = sel(ok, cost, best);
        best_bin = _mm_castps_si128(sel(ok, _mm_castsi128_ps(bv), _mm_castsi128_ps(best_bin)));
        bv = _mm_sub_epi32(bv, _mm_set1_epi32(1));
    }
    _mm_storeu_ps(bc, best);
    _mm_storeu_si128((__m128i *)(void *)bb, best_bin);
    for (axis = 0; axis < 3; axis++)
        if (bc[axis] < p->cost) { p->cost = bc[axis]; p->axis = axis; p->bin = bb[axis]; }
}
static void bins_sweep(const sah_bins *B, int nb, int one_kind, uint32_t tris, uint32_t sphs, sah_plane *p)
{
    /* One kind: a range's triangles (spheres) are all of it or none. */
    if (!one_kind) sweep_mode(B, nb, LC_MIXED, p);
    else if (tris) sweep_mode(B, nb, LC_TRI, p);
    else if (sphs) sweep_mode(B, nb, LC_SPH, p);
    else sweep_mode(B, nb, LC_OTHER, p);
}
#else
static void bins_sweep(const sah_bins *B, int nb, int one_kind, uint32_t tris, uint32_t sphs, sah_plane *p)
{
    float left_area[BINS];
    uint32_t left_n[BINS], left_t[BINS], left_s[BINS];
    int axis, b;
    for (axis = 0; axis < 3; axis++) {
        box4 acc, rb;
        uint32_t n = 0, tr = 0, sp = 0, right_n = 0, right_t = 0, right_s = 0;
        /* One kind: a range's triangles (spheres) are all of it or none. */
        uint32_t tm = one_kind && !tris ? 0 : ~0u, sm = one_kind && !sphs ? 0 : ~0u;
        if (p->scale[axis] == 0) continue;
        b4_empty(&acc);
        for (b = 0; b < nb - 1; b++) {
            b4_grow(&acc, B->box[b][axis]);
            n += B->n[b][axis];
            tr += (one_kind ? B->n : B->t)[b][axis] & tm;
            sp += (one_kind ? B->n : B->s)[b][axis] & sm;
            left_area[b] = b4_area(acc);
            left_n[b] = n;
            left_t[b] = tr;
            left_s[b] = sp;
        }
        b4_empty(&rb);
        for (b = nb - 1; b > 0; b--) {
            float cost;
            b4_grow(&rb, B->box[b][axis]);
            right_n += B->n[b][axis];
            right_t += (one_kind ? B->n : B->t)[b][axis] & tm;
            right_s += (one_kind ? B->n : B->s)[b][axis] & sm;
            if (left_n[b - 1] == 0 || right_n == 0) continue;
            cost = left_area[b - 1] * leaf_cost(left_t[b - 1], left_s[b - 1], left_n[b - 1]) +
                   b4_area(rb) * leaf_cost(right_t, right_s, right_n);
            if (cost < p->cost) { p->cost = cost; p->axis = axis; p->bin = b; }
        }
    }
}
#endif

static uint32_t chunk_count(uint32_t n)
{
    uint32_t c = n < PAR_MIN ? 1 : (n + CHUNK - 1) / CHUNK;
    return c > MAX_CHUNKS ? MAX_CHUNKS : c;
}
static uint32_t chunk_at(uint32_t begin, uint32_t n, uint32_t c, uint32_t chunks)
{
    return begin + (uint32_t)((uint64_t)n * c / chunks);
}

#if SAH_BASE
void rti_sah_run(const sah_runner *run, rt_task_fn fn, void *ctx, int32_t count)
{
    int32_t i;
    if (count <= 0) return;
    if (run && run->fn && count > 1) { run->fn(run->ud, fn, ctx, count); return; }
    for (i = 0; i < count; i++) fn(ctx, i);
}

void rti_sah_largest_first(int32_t *idx, const uint32_t *size, int32_t n)
{
    int32_t i, k;
    for (i = 1; i < n; i++) {   /* insertion sort: stable, n is at most a few hundred */
        int32_t x = idx[i];
        for (k = i; k > 0 && size[idx[k - 1]] < size[x]; k--) idx[k] = idx[k - 1];
        idx[k] = x;
    }
}

#endif

typedef struct {
    const bvh_box *boxes;
    const uint32_t *refs;
    uint32_t begin, n, chunks;
    int nb, one_kind;
    binner q;
    sah_bins bins[MAX_CHUNKS];
} bin_job;

static void bin_chunk(void *ctx, int32_t c)
{
    bin_job *j = ctx;
    bins_clear(&j->bins[c], j->nb, j->one_kind);
    bins_fill(&j->bins[c], &j->q, j->boxes, j->refs, chunk_at(j->begin, j->n, (uint32_t)c, j->chunks),
              chunk_at(j->begin, j->n, (uint32_t)c + 1, j->chunks), j->nb, j->one_kind);
}

/* The best binned-SAH plane of boxes[begin, end) (see accel.h). */
void rti_sah_best_plane(const bvh_box *boxes, const uint32_t *refs, uint32_t begin, uint32_t end, const bvh_box *cb,
                        uint32_t tris, uint32_t sphs, const sah_runner *run, sah_plane *p)
{
    /* One kind only (the usual case): per-bin kind counts follow from
     * the bin counts. */
    int one_kind = !refs || tris == end - begin || sphs == end - begin || (tris == 0 && sphs == 0);
    int nb = bins_for(end - begin);
    int axis;
    binner q;
    p->axis = -1;
    p->bin = 0;
    p->nb = nb;
    p->cost = INFINITY;
    for (axis = 0; axis < 3; axis++) {
        float ext = cb->hi[axis] - cb->lo[axis];
        p->scale[axis] = ext > 0 ? (float)nb / ext : 0;
    }
    binner_init(&q, cb, p->scale, nb);
    if (end - begin < PAR_MIN && (end - begin < BIN_PAR_MIN || !run || !run->fn)) {
        sah_bins B;
        bins_clear(&B, nb, one_kind);
        bins_fill(&B, &q, boxes, refs, begin, end, nb, one_kind);
        bins_sweep(&B, nb, one_kind, tris, sphs, p);
    } else {
        static const bin_job zero;
        bin_job *j;
        /* A big range's chunk bins (about 140 KB) on the stack of the
         * thread that commits, once per split of the top levels. */
        bin_job job = zero;
        uint32_t c;
        j = &job;
        j->boxes = boxes; j->refs = refs; j->begin = begin; j->n = end - begin;
        j->chunks = end - begin < PAR_MIN ? (end - begin) / BIN_CHUNK : chunk_count(end - begin);
        j->nb = nb; j->one_kind = one_kind; j->q = q;
        rti_sah_run(run, bin_chunk, j, (int32_t)j->chunks);
        for (c = 1; c < j->chunks; c++) bins_merge(&j->bins[0], &j->bins[c], nb, one_kind);
        bins_sweep(&j->bins[0], nb, one_kind, tris, sphs, p);
    }
}

/* Partition by plane p, from both ends (Hoare): only the references on
 * the wrong side move.  A reference goes right when its centroid's bin on
 * the axis is p->bin or above; with p->bin >= 1 that is
 * (c - lo) * scale >= p->bin, the binner's own arithmetic without its
 * clamps (a NaN or negative value is bin 0, one past the last bin is the
 * last: both on the same side as before the clamp). */
static FORCE_INLINE int goes_right(const bvh_box *b, int a, float lo, float scale, float bin)
{
    return (0.5f * (b->lo[a] + b->hi[a]) - lo) * scale >= bin;
}

typedef struct {
    box4 kid[2], kid_cb[2];
    uint32_t tris[2], sphs[2], mid;
} part_out;

/* Hoare's partition swaps the k-th right-goer from the left with the
 * k-th left-goer from the right until they cross, so it can be done
 * without its unpredictable branches (Edelkamp and Weiss,
 * "BlockQuicksort", 2016): a block of PART_BLOCK references at each end
 * is classified into a list of the misplaced ones, the two lists are
 * swapped pair by pair, and a block whose list is used up holds only its
 * side's references, whose bounds then grow without a branch.  While the
 * blocks do not meet, that is Hoare's sequence of swaps.  What is left
 * (fewer than 2 PART_BLOCK, from the first unfinished block on) is
 * classified whole: its left-goers fill [i, mid), and Hoare swaps the
 * right-goers below mid, in order, with the left-goers from mid on, from
 * the last back.  So the order is Hoare's, reference for reference. */
#define PART_BLOCK 64u

static FORCE_INLINE void swap_ref(bvh_box *boxes, uint32_t *refs, uint32_t u, uint32_t v)
{
    bvh_box tb = boxes[u];
    uint32_t tr = refs[u];
    boxes[u] = boxes[v]; refs[u] = refs[v];
    boxes[v] = tb; refs[v] = tr;
}

/* Bounds and centroid bounds of boxes [at, end), on two accumulators
 * (min and max: the same in any order). */
static FORCE_INLINE void grow_range(const bvh_box *boxes, uint32_t at, uint32_t end, box4 *kid, box4 *cb)
{
    box4 k2, c2;
    b4_empty(&k2);
    b4_empty(&c2);
    for (; at + 1 < end; at += 2) {
        box4 b = b4_load(&boxes[at]), d = b4_load(&boxes[at + 1]);
        b4_grow(kid, b);
        b4_grow_centre(cb, b);
        b4_grow(&k2, d);
        b4_grow_centre(&c2, d);
    }
    if (at < end) {
        box4 b = b4_load(&boxes[at]);
        b4_grow(kid, b);
        b4_grow_centre(cb, b);
    }
    b4_grow(kid, k2);
    b4_grow(cb, c2);
}

static void part_range(bvh_box *boxes, uint32_t *refs, int kinds, uint32_t begin, uint32_t end, int a, float lo,
                       float scale, float bin, part_out *o)
{
    uint32_t i = begin, j = end, nl = 0, nr = 0, sl = 0, sr = 0, t, m;
    unsigned char offl[2 * PART_BLOCK], offr[2 * PART_BLOCK];
    int k;
    b4_empty(&o->kid[0]); b4_empty(&o->kid[1]);
    b4_empty(&o->kid_cb[0]); b4_empty(&o->kid_cb[1]);
    o->tris[0] = o->tris[1] = o->sphs[0] = o->sphs[1] = 0;
    while (j - i >= 2 * PART_BLOCK) {
        if (!nl)
            for (sl = 0, t = 0; t < PART_BLOCK; t++) {
                offl[nl] = (unsigned char)t;
                nl += (uint32_t)goes_right(&boxes[i + t], a, lo, scale, bin);
            }
        if (!nr)
            for (sr = 0, t = 0; t < PART_BLOCK; t++) {
                offr[nr] = (unsigned char)t;
                nr += (uint32_t)!goes_right(&boxes[j - 1 - t], a, lo, scale, bin);
            }
        m = nl < nr ? nl : nr;
        for (t = 0; t < m; t++) swap_ref(boxes, refs, i + offl[sl + t], j - 1 - offr[sr + t]);
        sl += m; nl -= m;
        sr += m; nr -= m;
        if (!nl) {
            grow_range(boxes, i, i + PART_BLOCK, &o->kid[0], &o->kid_cb[0]);
            i += PART_BLOCK;
        }
        if (!nr) {
            j -= PART_BLOCK;
            grow_range(boxes, j, j + PART_BLOCK, &o->kid[1], &o->kid_cb[1]);
        }
    }
    /* The rest: offr lists its right-goers, offl its left-goers, both in
     * position order. */
    nl = nr = 0;
    for (t = 0; t < j - i; t++) {
        int r = goes_right(&boxes[i + t], a, lo, scale, bin);
        offr[nr] = (unsigned char)t;
        offl[nl] = (unsigned char)t;
        nr += (uint32_t)r;
        nl += (uint32_t)!r;
    }
    for (t = 0; t < nr && offr[t] < nl; t++) swap_ref(boxes, refs, i + offr[t], i + offl[nl - 1 - t]);
    grow_range(boxes, i, i + nl, &o->kid[0], &o->kid_cb[0]);
    grow_range(boxes, i + nl, j, &o->kid[1], &o->kid_cb[1]);
    i += nl;
    if (kinds)
        for (k = 0; k < 2; k++) {
            uint32_t r, r0 = k ? i : begin, r1 = k ? end : i;
            for (r = r0; r < r1; r++) {
                o->tris[k] += REF_KIND(refs[r]) == RT_KIND_TRIANGLE;
                o->sphs[k] += REF_KIND(refs[r]) == RT_KIND_SPHERE;
            }
        }
    else {
        o->tris[0] = i - begin;
        o->tris[1] = end - i;
    }
    o->mid = i;
}

/* The chunked partition: each chunk in place, then the misplaced runs
 * (right-goers below the split point, left-goers above it, each listed
 * in position order) swapped pair by pair, the i-th of one with the i-th
 * of the other. */
typedef struct {
    bvh_box *boxes;
    uint32_t *refs;
    int kinds, a;
    uint32_t begin, n, chunks;
    float lo, scale, bin;
    part_out out[MAX_CHUNKS];
    /* misplaced runs: start and first pair index of each */
    uint32_t r_at[MAX_CHUNKS], r_first[MAX_CHUNKS + 1], l_at[MAX_CHUNKS], l_first[MAX_CHUNKS + 1];
    uint32_t r_runs, l_runs, pairs;
} part_job;

static void part_chunk(void *ctx, int32_t c)
{
    part_job *j = ctx;
    part_range(j->boxes, j->refs, j->kinds, chunk_at(j->begin, j->n, (uint32_t)c, j->chunks),
               chunk_at(j->begin, j->n, (uint32_t)c + 1, j->chunks), j->a, j->lo, j->scale, j->bin, &j->out[c]);
}

/* The position of pair index x in a run list. */
static uint32_t run_pos(const uint32_t *at, const uint32_t *first, uint32_t runs, uint32_t x, uint32_t *r)
{
    while (*r + 1 < runs && first[*r + 1] <= x) (*r)++;
    return at[*r] + (x - first[*r]);
}

static void swap_task(void *ctx, int32_t t)
{
    part_job *j = ctx;
    uint32_t x = (uint32_t)((uint64_t)j->pairs * (uint32_t)t / j->chunks);
    uint32_t x1 = (uint32_t)((uint64_t)j->pairs * ((uint32_t)t + 1) / j->chunks), rr = 0, lr = 0;
    for (; x < x1; x++) {
        uint32_t u = run_pos(j->r_at, j->r_first, j->r_runs, x, &rr), v = run_pos(j->l_at, j->l_first, j->l_runs, x, &lr);
        bvh_box tb = j->boxes[u];
        uint32_t tr = j->refs[u];
        j->boxes[u] = j->boxes[v]; j->refs[u] = j->refs[v];
        j->boxes[v] = tb; j->refs[v] = tr;
    }
}

/* Partition by plane p (see accel.h). */
uint32_t rti_sah_partition(bvh_box *boxes, uint32_t *refs, int kinds, uint32_t begin, uint32_t end, const bvh_box *cb,
                           const sah_plane *p, const sah_runner *run, bvh_box b[2], bvh_box cbs[2], uint32_t tris[2],
                           uint32_t sphs[2])
{
    int a = p->axis, k;
    float lo = cb->lo[a], scale = p->scale[a], bin = (float)p->bin;
    part_out o;
    if (end - begin < PAR_MIN)
        part_range(boxes, refs, kinds, begin, end, a, lo, scale, bin, &o);
    else {
        static const part_job zero;
        part_job job = zero, *j = &job;
        uint32_t c, m;
        j->boxes = boxes; j->refs = refs; j->kinds = kinds; j->a = a;
        j->begin = begin; j->n = end - begin; j->chunks = chunk_count(end - begin);
        j->lo = lo; j->scale = scale; j->bin = bin;
        rti_sah_run(run, part_chunk, j, (int32_t)j->chunks);
        o = j->out[0];
        m = begin + (o.mid - begin);
        for (c = 1; c < j->chunks; c++) {
            const part_out *q = &j->out[c];
            for (k = 0; k < 2; k++) {
                b4_grow(&o.kid[k], q->kid[k]);
                b4_grow(&o.kid_cb[k], q->kid_cb[k]);
                o.tris[k] += q->tris[k];
                o.sphs[k] += q->sphs[k];
            }
            m += q->mid - chunk_at(begin, j->n, c, j->chunks);
        }
        o.mid = m;
        j->r_runs = j->l_runs = 0;
        j->r_first[0] = j->l_first[0] = 0;
        for (c = 0; c < j->chunks; c++) {
            uint32_t s0 = chunk_at(begin, j->n, c, j->chunks), s1 = chunk_at(begin, j->n, c + 1, j->chunks);
            uint32_t mid = j->out[c].mid;
            /* right-goers [mid, s1) below m; left-goers [s0, mid) at m or above */
            uint32_t r0 = mid, r1 = s1 < m ? s1 : m, l0 = s0 > m ? s0 : m, l1 = mid;
            if (r0 < r1) {
                j->r_at[j->r_runs] = r0;
                j->r_first[j->r_runs + 1] = j->r_first[j->r_runs] + (r1 - r0);
                j->r_runs++;
            }
            if (l0 < l1) {
                j->l_at[j->l_runs] = l0;
                j->l_first[j->l_runs + 1] = j->l_first[j->l_runs] + (l1 - l0);
                j->l_runs++;
            }
        }
        j->pairs = j->r_first[j->r_runs];
        if (j->pairs) rti_sah_run(run, swap_task, j, (int32_t)j->chunks);
    }
    for (k = 0; k < 2; k++) {
        b4_store(o.kid[k], &b[k]);
        b4_store(o.kid_cb[k], &cbs[k]);
        tris[k] = o.tris[k];
        sphs[k] = o.sphs[k];
    }
    return o.mid;
}

/* Binned SAH split of task k's references; returns the split index, or
 * begin if a leaf is cheaper, and the two children.  Reorders the
 * references and their boxes within [begin, end). */
static uint32_t sah_split(const sah_tree *t, const sah_task *k, const sah_runner *run, sah_task kids[2])
{
    uint32_t begin = k->begin, end = k->end, mid, tris[2], sphs[2];
    sah_plane p;
    int i;
    /* Up to LEAF_MAX triangles (or spheres, at SPH4_COST 1) are one block:
     * the leaf costs one test, no split can cost less than the threshold
     * below (0), so they are a leaf without binning. */
    if (end - begin <= LEAF_MAX && (k->tris == end - begin || (SPH4_COST <= 1.0f && k->sphs == end - begin)))
        return begin;
    rti_sah_best_plane(t->boxes, t->refs, begin, end, &k->cb, k->tris, k->sphs, run, &p);
    /* Leaf cost against traversal (1 * area) plus the children's cost. */
    if (p.axis < 0) return begin;
    if (end - begin <= LEAF_MAX && p.cost >= box_area(&k->b) * (leaf_cost(k->tris, k->sphs, end - begin) - 1.0f))
        return begin;
    {
        bvh_box b[2], cbs[2];
        /* A node of one kind has children of that kind: no need to look. */
        int mixed = !(k->tris == end - begin || k->sphs == end - begin || (k->tris == 0 && k->sphs == 0));
        mid = rti_sah_partition(t->boxes, t->refs, mixed, begin, end, &k->cb, &p, run, b, cbs, tris, sphs);
        if (!mixed)
            for (i = 0; i < 2; i++) {
                uint32_t c = tris[i];
                tris[i] = k->tris ? c : 0;
                sphs[i] = k->sphs ? c : 0;
            }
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
static int split_once(const sah_tree *t, const sah_task *k, uint32_t *next, const sah_runner *run, sah_task kids[2])
{
    bvh_node *node = &t->nodes[k->node];
    uint32_t mid;
    set_node_box(node, &k->b);
    mid = (k->end - k->begin <= 1 || k->depth >= MAX_TREE_DEPTH) ? k->begin : sah_split(t, k, run, kids);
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
        if (split_once(t, &k, &next, NULL, kids)) {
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
    int32_t *small;        /* the level's nodes split as tasks of their own */
    uint32_t *next;        /* a subtree's first pair */
    int32_t *order;        /* the subtrees, largest first */
} level_job;

static void split_task(void *ctx, int32_t i)
{
    level_job *j = ctx;
    int32_t k = j->small[i];
    j->split[k] = split_once(j->t, &j->level[k], NULL, NULL, &j->kids[2 * k]);
}

static void subtree_task(void *ctx, int32_t i)
{
    level_job *j = ctx;
    build_subtree(j->t, &j->level[j->order[i]], j->next[j->order[i]]);
}

typedef struct {
    const sah_tree *t;
    uint32_t chunks;
    sah_task k[MAX_CHUNKS];
} root_job;

static void root_task(void *ctx, int32_t c)
{
    root_job *j = ctx;
    bounds_of(j->t, chunk_at(0, j->t->n, (uint32_t)c, j->chunks), chunk_at(0, j->t->n, (uint32_t)c + 1, j->chunks), &j->k[c]);
}

void rti_sah_build(sah_tree *t, const sah_runner *run)
{
    /* A level of the top has at most SAH_SUBTREES nodes: twice that for
     * the children of a level's splits. */
    sah_task level[SAH_SUBTREES], kids[2 * SAH_SUBTREES];
    int32_t split[SAH_SUBTREES], small[SAH_SUBTREES], order[SAH_SUBTREES], count = 1, i;
    uint32_t next[SAH_SUBTREES], size[SAH_SUBTREES], top_next = 1, reserve;
    /* 1 + 2 (top splits) + 2 (m - 1) per subtree of m references is at
     * most 2 n - 1 nodes (every leaf holds a reference). */
    level_job job;
    t->node_count = 0;
    if (t->n == 0) return;
    level[0].node = 0; level[0].begin = 0; level[0].end = t->n; level[0].depth = 0;
    if (t->root) {
        level[0].b = t->root->b;
        level[0].cb = t->root->cb;
        level[0].tris = t->root->tris;
        level[0].sphs = t->root->sphs;
    } else if (t->n < PAR_MIN)
        bounds_of(t, 0, t->n, &level[0]);
    else {
        /* In chunk tasks (min, max and counts: the same in any order). */
        static const root_job zero;
        root_job rj = zero;
        uint32_t c;
        rj.t = t;
        rj.chunks = chunk_count(t->n);
        rti_sah_run(run, root_task, &rj, (int32_t)rj.chunks);
        level[0].b = rj.k[0].b; level[0].cb = rj.k[0].cb; level[0].tris = rj.k[0].tris; level[0].sphs = rj.k[0].sphs;
        for (c = 1; c < rj.chunks; c++) {
            box_grow(&level[0].b, &rj.k[c].b);
            box_grow(&level[0].cb, &rj.k[c].cb);
            level[0].tris += rj.k[c].tris;
            level[0].sphs += rj.k[c].sphs;
        }
    }
    job.t = t; job.level = level; job.kids = kids; job.split = split; job.small = small; job.next = next;
    job.order = order;
    /* Breadth first while a level's children still fit in one level. */
    while (count > 0 && 2 * count <= SAH_SUBTREES) {
        int32_t made = 0, smalls = 0;
        /* While a level has too few nodes to keep the threads busy, a
         * big node is split here, its passes in chunk tasks; otherwise
         * every node is a task (a big one's chunks then run inside it:
         * the same split).  Each runner call costs the threads' start,
         * so fewer and bigger calls. */
        for (i = 0; i < count; i++)
            if (count < 4 && level[i].end - level[i].begin >= PAR_MIN)
                split[i] = split_once(t, &level[i], NULL, run, &kids[2 * i]);
            else
                small[smalls++] = i;
        for (i = 0; i < count; i++) size[i] = level[i].end - level[i].begin;
        rti_sah_largest_first(small, size, smalls);
        rti_sah_run(run, split_task, &job, smalls);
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
        size[i] = level[i].end - level[i].begin;
        order[i] = i;
    }
    rti_sah_largest_first(order, size, count);
    rti_sah_run(run, subtree_task, &job, count);
    t->node_count = reserve;
}

#if SAH_BASE
/* ---- the calls that pick a build */
#undef rti_sah_build
#undef rti_sah_best_plane
#undef rti_sah_partition
#if CONFIG_AVX2_TU
#define SAH_PICK(call) (rti_bvh_uses_avx2() ? SAH_CAT(call, _avx2) : SAH_CAT(call, _base))
#else
#define SAH_PICK(call) SAH_CAT(call, _base)
#endif
void rti_sah_build(sah_tree *t, const sah_runner *run) { SAH_PICK(rti_sah_build)(t, run); }
void rti_sah_best_plane(const bvh_box *boxes, const uint32_t *refs, uint32_t begin, uint32_t end, const bvh_box *cb,
                        uint32_t tris, uint32_t sphs, const sah_runner *run, sah_plane *p)
{
    SAH_PICK(rti_sah_best_plane)(boxes, refs, begin, end, cb, tris, sphs, run, p);
}
uint32_t rti_sah_partition(bvh_box *boxes, uint32_t *refs, int kinds, uint32_t begin, uint32_t end, const bvh_box *cb,
                           const sah_plane *p, const sah_runner *run, bvh_box b[2], bvh_box cbs[2], uint32_t tris[2],
                           uint32_t sphs[2])
{
    return SAH_PICK(rti_sah_partition)(boxes, refs, kinds, begin, end, cb, p, run, b, cbs, tris, sphs);
}
#endif
