/* accel.h -- the acceleration layer: the BVH's nodes, the leaf blocks
 * of four, and the traversals. */
#ifndef WHITTED_ACCEL_H
#define WHITTED_ACCEL_H

#include "geom.h"

/* ---- BVH: 32-byte nodes, two per cache line */
typedef struct {
    float lo[3];
    uint32_t index;     /* interior: left child (right = index + 1); leaf: first ref */
    float hi[3];
    uint32_t count;     /* 0 = interior, else refs in the leaf */
} bvh_node;


#define MAX_TREE_DEPTH 60     /* deeper splits become leaves: stack bound */

/* The tree that is traversed: NODE_W children per node, structure of
 * arrays so one SIMD slab test covers all child boxes (8 wide: 256 bytes,
 * four cache lines; Wald et al., "Embree", 2014, use the same shape). */
#define NODE_W 8
typedef struct {
    float b[6][NODE_W];      /* lo x, y, z then hi x, y, z of each child slot */
    uint32_t child[NODE_W];  /* node index, or first ref of a leaf; NO_REF = empty */
    uint32_t count[NODE_W];  /* refs in a leaf child; 0 = the child is a node */
} wide_node;
#define NO_REF 0xffffffffu

/* Wide nodes a tree over n references can need.  collapse() (bvh_build.c)
 * stops giving a wide node children before NODE_W only when all of them
 * are leaves.  So with B such bottom nodes (2 leaves or more each: 2B <= L
 * for L leaves) and N full ones, and a wide node of k children taking the
 * place of k - 1 binary interior nodes (L - 1 of them in all):
 * B + (NODE_W - 1) N <= L - 1, and the count B + N is at most
 * (NODE_W / 2 L - 1) / (NODE_W - 1): 4/7 of the leaves for NODE_W = 8,
 * where one per binary interior node gives all of them (scene.c sizes by
 * the larger of that and one per primitive). */
static inline size_t bvh_wide_bound(uint32_t refs)
{
    return refs < 2 ? refs : ((size_t)(NODE_W / 2) * refs - 1) / (NODE_W - 1);
}

/* Slab tests of child boxes (bvh_traverse.c per ray, frustum.c per
 * bundle): the exit distance is scaled by 1 + 2 gamma(3) so rounding
 * never loses a box (Ize, "Robust BVH Ray Traversal", JCGT 2013).  The
 * bundle test is exact only because both use the same factor and the
 * same running-value-second min/max: a NaN slab distance (origin on a
 * slab plane, zero direction component) leaves the value unchanged, as
 * _mm_max_ps / _mm_min_ps do. */
#define SLAB_ROBUST 1.00000024f
static inline float slab_max(float a, float b) { return a > b ? a : b; }
static inline float slab_min(float a, float b) { return a < b ? a : b; }

/* Leaves of up to four triangles or four spheres laid out for one SIMD
 * test (triangle4.c, sphere4.c), one lane per primitive, in a pool of
 * 16-byte units.  A leaf slot whose count has TRI4_LEAF or SPH4_LEAF set
 * holds (count & LEAF_COUNT) primitives in blocks from pool unit child
 * on, all full but the last; other leaves list refs. */
typedef struct { float f[4]; } pool_unit;
/* The scene's triangles, like its spheres (below), have their only copy
 * in these lanes after commit, those in no leaf block of their own in
 * storage blocks after the leaf blocks. */
typedef struct {
    float v[9][4];       /* v0 x, y, z, v1 x, y, z, v2 x, y, z */
    uint32_t tri[4];     /* triangle index; NO_REF = empty lane */
} tri4_block;
/* A sphere's block lane is its only copy after commit (scene_layout.h,
 * sphere_get): spheres in no leaf block of their own (a leaf of one, or
 * of several kinds) are kept four to a block after the leaf blocks,
 * where no ray tests them as a block. */
typedef struct {
    float c[3][4];       /* centre x, y, z */
    float r[4];          /* radius, negative for a sphere that shows only its inside
                            (the roots use r * r) */
    uint32_t sph[4];     /* sphere index; NO_REF = empty lane */
} sph4_block;
#define TRI4_LEAF 0x80000000u
#define SPH4_LEAF 0x40000000u
#define LEAF_COUNT 0x3fffffffu
#define TRI4_UNITS (sizeof(tri4_block) / sizeof(pool_unit))
#define SPH4_UNITS (sizeof(sph4_block) / sizeof(pool_unit))

/* ---- triangle4.c: a block from the triangles' commit copies (triangle_stage) */
void rti_tri4_fill(tri4_block *b, const rt_scene *s, const uint32_t *tri, int n);
/* Lane l of a block as a triangle (vertices only). */
static inline void tri4_lane_get(const tri4_block *b, int l, prim_triangle *t)
{
    t->v0 = v3(b->v[0][l], b->v[1][l], b->v[2][l]);
    t->v1 = v3(b->v[3][l], b->v[4][l], b->v[5][l]);
    t->v2 = v3(b->v[6][l], b->v[7][l], b->v[8][l]);
}
/* Nearest hit among the block's triangles in (tmin, tmax): 1 and *h. */
int rti_tri4_closest(const tri4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
int rti_tri4_any(const tri4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax);

/* ---- sphere4.c: a block from the spheres' commit copies (sphere_stage) */
void rti_sph4_fill(sph4_block *b, const rt_scene *s, const uint32_t *sph, int n);
int rti_sph4_closest(const sph4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
int rti_sph4_any(const sph4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax);


/* The empty box (grows into any box) and the union, for the builders and
 * the refit. */
static inline void box_empty(bvh_box *b)
{
    b->lo[0] = b->lo[1] = b->lo[2] = INFINITY;
    b->hi[0] = b->hi[1] = b->hi[2] = -INFINITY;
}

static inline void box_grow(bvh_box *b, const bvh_box *o)
{
    int i;
    for (i = 0; i < 3; i++) {
        if (o->lo[i] < b->lo[i]) b->lo[i] = o->lo[i];
        if (o->hi[i] > b->hi[i]) b->hi[i] = o->hi[i];
    }
}

/* ---- sah_build.c: the binary tree by binned SAH over reference boxes */
typedef struct {
    rt_task_runner fn;     /* NULL: every task on the calling thread */
    void *ud;
} sah_runner;
typedef struct {
    bvh_box *boxes;        /* one per reference, reordered with refs */
    uint32_t *refs;        /* REF_MAKE(kind, index): the kind prices leaves */
    bvh_node *nodes;       /* room for 2 n - 1; node 0 is the root */
    uint32_t n;
    const struct sah_bounds *root;   /* the references' bounds if the caller has them, else NULL */
    uint32_t node_count;   /* out: nodes up to the last one used */
} sah_tree;
/* Bounds, centroid bounds and kind counts of references [begin, end),
 * and their union with another range's (the same in any order): the
 * root's, from a caller that makes the references in chunks. */
typedef struct sah_bounds { bvh_box b, cb; uint32_t tris, sphs; } sah_bounds;
void rti_sah_bounds(const bvh_box *boxes, const uint32_t *refs, uint32_t begin, uint32_t end, sah_bounds *o);
void rti_sah_bounds_add(sah_bounds *o, const sah_bounds *a);
/* The same tree for any runner and any number of threads. */
void rti_sah_build(sah_tree *t, const sah_runner *run);
/* The pieces of one split, for builders of their own (mesh_build.c): the
 * best binned-SAH plane of boxes[begin, end) with centroid bounds cb
 * (axis -1: no plane separates them), leaves priced by kind from refs'
 * REF_KIND, or as triangles when refs is NULL (tris, sphs: the range's
 * counts); then the partition by that plane, which also gives each
 * side's bounds, centroid bounds and kind counts (kinds 0: refs are not
 * REF_MAKE values, every one counts as a triangle). */
typedef struct { int axis, bin, nb; float cost, scale[3]; } sah_plane;
void rti_sah_best_plane(const bvh_box *boxes, const uint32_t *refs, uint32_t begin, uint32_t end, const bvh_box *cb,
                        uint32_t tris, uint32_t sphs, const sah_runner *run, sah_plane *p);
uint32_t rti_sah_partition(bvh_box *boxes, uint32_t *refs, int kinds, uint32_t begin, uint32_t end, const bvh_box *cb,
                           const sah_plane *p, const sah_runner *run, bvh_box b[2], bvh_box cbs[2], uint32_t tris[2],
                           uint32_t sphs[2]);
/* sah_build.c is built twice where the compiler can (as the traversal
 * is): _base as is, _avx2 with -mavx2 (VEX encodings of the same IEEE
 * operations, so the same planes, order and tree); the three calls above
 * run the _avx2 build where rti_bvh_uses_avx2() says so. */
#define SAH_PROTOS(sfx)                                                                                            \
    void rti_sah_build##sfx(sah_tree *t, const sah_runner *run);                                                   \
    void rti_sah_best_plane##sfx(const bvh_box *boxes, const uint32_t *refs, uint32_t begin, uint32_t end,         \
                                 const bvh_box *cb, uint32_t tris, uint32_t sphs, const sah_runner *run,           \
                                 sah_plane *p);                                                                   \
    uint32_t rti_sah_partition##sfx(bvh_box *boxes, uint32_t *refs, int kinds, uint32_t begin, uint32_t end,       \
                                    const bvh_box *cb, const sah_plane *p, const sah_runner *run, bvh_box b[2],    \
                                    bvh_box cbs[2], uint32_t tris[2], uint32_t sphs[2]);
SAH_PROTOS(_base)
SAH_PROTOS(_avx2)
#undef SAH_PROTOS
/* count tasks fn(ctx, i) through run, or on the calling thread (run or
 * its fn NULL, or one task). */
void rti_sah_run(const sah_runner *run, rt_task_fn fn, void *ctx, int32_t count);
/* idx[0, n) reordered by size[idx[i]], largest first, ties in index
 * order: a runner that hands tasks out in order then starts the longest
 * ones first, so the last to finish is a short one.  What a task builds
 * (its nodes, their numbers) does not depend on when it runs. */
void rti_sah_largest_first(int32_t *idx, const uint32_t *size, int32_t n);
/* A big range (sah_build.c's PAR_MIN references or more) is binned and
 * partitioned in chunks, as tasks through run (NULL: on the calling
 * thread; the same plane and the same order either way).  The runner
 * must not be one whose task is running the call (no nesting). */

/* ---- refit.c: every box of the scene's and the meshes' trees recomputed
 * from the moved primitives, the trees' shape kept (rt_scene_refit) */
void rti_bvh_refit(rt_scene *s);

/* ---- bvh_build.c, bvh_traverse.c */
rt_status rti_bvh_build(rt_scene *s, const sah_runner *run);
/* Closest hit; 1 if any.  stats may be NULL. */
int rti_bvh_closest(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h, rt_stats *stats);
/* Any hit (opaque visibility): 1 if occluded. */
int rti_bvh_any(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *stats);
/* A leaf, or one block of four in it, or one entry of refs: where a
 * shadow ray was last blocked (count 0 = nothing remembered). */
typedef struct { uint32_t first, count; } leaf_ref;
/* Visibility along a shadow ray: opaque_only = any hit blocks (SPD),
 * else the product of the transmittances crossed.  cache (may be NULL) is
 * tested first and then holds the leaf that blocked, or nothing. */
rt_vec3 rti_bvh_shadow(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, int opaque_only, rt_stats *stats,
                   leaf_ref *cache);
/* The two builds of bvh_traverse.c the three above dispatch to (same
 * results bit for bit; _avx2 exists where the compiler can make it). */
int rti_bvh_closest_base(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h, rt_stats *stats);
int rti_bvh_any_base(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *stats);
rt_vec3 rti_bvh_shadow_base(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, int opaque_only, rt_stats *stats,
                        leaf_ref *cache);
int rti_bvh_closest_avx2(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h, rt_stats *stats);
int rti_bvh_any_avx2(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *stats);
rt_vec3 rti_bvh_shadow_avx2(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, int opaque_only, rt_stats *stats,
                        leaf_ref *cache);
/* ---- frustum.c: 1 if none of n rays from o (directions dirs, each from
 * its tmins[i] to infinity) can hit anything, proven for all at once;
 * 0 means some may.  Node visits go to stats (may be NULL). */
int rti_frustum_bundle_misses(const rt_scene *s, rt_vec3 o, const rt_vec3 *dirs, const float *tmins, int n, rt_stats *stats);

/* 1 if the _avx2 build is linked in and this CPU runs it. */
int rti_bvh_uses_avx2(void);
/* The walk of a committed scene (bvh_dispatch.c; scene.c stores it in
 * s->walk after use_avx2): the AVX2 build, and the one-mesh entry. */
#define WALK_AVX2 1
#define WALK_ONE_MESH 2
int32_t rti_bvh_walk_of(const rt_scene *s);

#endif
