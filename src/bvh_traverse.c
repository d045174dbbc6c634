/* bvh_traverse.c -- walking the wide BVH: closest hit front to back,
 * any hit, and the transmittance product along shadow rays.  Explicit
 * stacks, no recursion; planes (outside the tree) are tested first so
 * they clip tmax early.
 *
 * The child boxes of a node are tested at once by the slab method with
 * entry and exit planes chosen once per ray by direction sign (Williams
 * et al. 2005), so no per-box min/max and an empty slot (lo = +inf,
 * hi = -inf) always misses.  The AVX2, SSE and scalar paths perform the
 * same IEEE operations in the same order, so they give bit-identical
 * results; build with -DWHITTED_SCALAR to get the scalar one. */
#include "kind.h"
#include "wide_walk.h"
#if CONFIG_SSE2
#include <emmintrin.h>
#endif

/* Compiled twice: as is (SSE2, the x86-64 baseline, or scalar) with
 * names ending in _base, and with -mavx2 -DBVH_SUFFIX=_avx2 when the
 * compiler can (Makefile); bvh_dispatch.c picks one at run time. */
#ifndef BVH_SUFFIX
#define BVH_SUFFIX _base
#endif
#define BVH_CAT2(a, b) a##b
#define BVH_CAT(a, b) BVH_CAT2(a, b)
#define BVH_NAME(n) BVH_CAT(n, BVH_SUFFIX)

/* The walks count per kind in tests[0 .. RT_KIND_COUNT - 1]; a mesh's
 * own node visits go to tests[RT_KIND_COUNT] and join node_visits. */
#define TEST_SLOTS (RT_KIND_COUNT + 1)

static inline int prim_hit(const rt_scene *s, uint32_t ref, const ray_ctx *r, float tmin, float tmax,
                           hit_rec *h, uint64_t *tests)
{
    /* A mesh is a tree of its own, walked by mesh_traverse.c (compiled
     * per instruction set like this file, so not in kind.h). */
    if (REF_KIND(ref) == RT_KIND_MESH)
        return BVH_NAME(rti_mesh_closest)(s, &s->meshes[REF_INDEX(ref)], r, tmin, tmax, h, &tests[RT_KIND_MESH],
                                      &tests[RT_KIND_COUNT]);
    if (REF_KIND(ref) == REF_KIND_INSTANCE)
        return BVH_NAME(rti_instance_closest)(s, &s->instances[REF_INDEX(ref)], r, tmin, tmax, h, &tests[RT_KIND_MESH],
                                          &tests[RT_KIND_COUNT]);
    tests[REF_KIND(ref)]++;
    return kind_intersect(s, ref, r, tmin, tmax, h);
}

/* Two counts per SSE2 add (a walk call flushes once; the scalar loop
 * was ~2% of an SPD trace in gears): the same sums. */
#if CONFIG_SSE2
typedef char kind_count_is_even[RT_KIND_COUNT % 2 == 0 ? 1 : -1];
#endif
static void flush_counts(rt_stats *stats, const uint64_t *tests, uint64_t visits)
{
    int k;
    if (!stats) return;
#if CONFIG_SSE2
    for (k = 0; k < RT_KIND_COUNT; k += 2) {
        __m128i *to = (__m128i *)(void *)&stats->tests[k];
        _mm_storeu_si128(to, _mm_add_epi64(_mm_loadu_si128(to), _mm_loadu_si128((const __m128i *)(const void *)&tests[k])));
    }
#else
    for (k = 0; k < RT_KIND_COUNT; k++) stats->tests[k] += tests[k];
#endif
    stats->node_visits += visits + tests[RT_KIND_COUNT];
}

/* Front to back (wide_walk.h's near walk), planes first. */
int BVH_NAME(rti_bvh_closest)(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h, rt_stats *stats)
{
    walk_near w;
    uint64_t tests[TEST_SLOTS] = {0}, visits = 0;
    int found = 0;
    uint32_t i, child, count;
    hit_rec tmp;
    box_ray br;
    for (i = 0; i < s->used.planes; i++)
        if (prim_hit(s, REF_MAKE(RT_KIND_PLANE, i), r, tmin, tmax, &tmp, tests)) {
            tmp.ref = REF_MAKE(RT_KIND_PLANE, i);
            *h = tmp; tmax = tmp.t; found = 1;
        }
    box_ray_init(&br, r);
    walk_near_init(&w, s->wide_count != 0, tmin);
    while (walk_near_next(&w, s->wide, &br, tmin, tmax, &child, &count, &visits,
                          s->wide_count > WALK_PREFETCH_NODES)) {
        if (count & TRI4_LEAF) {
            uint32_t end = child + (((count & LEAF_COUNT) + 3) >> 2) * (uint32_t)TRI4_UNITS;
            tests[RT_KIND_TRIANGLE] += count & LEAF_COUNT;
            for (i = child; i < end; i += (uint32_t)TRI4_UNITS)
                if (rti_tri4_closest((const tri4_block *)(const void *)&s->pool[i], s, r, tmin, tmax, &tmp)) {
                    *h = tmp; tmax = tmp.t; found = 1;
                    /* The hit's completion reads the triangle's record,
                     * a cache miss in a large scene: ask for it now. */
                    walk_prefetch(&s->triangles[REF_INDEX(tmp.ref)], sizeof(triangle_rec));
                }
        } else if (count & SPH4_LEAF) {
            uint32_t end = child + (((count & LEAF_COUNT) + 3) >> 2) * (uint32_t)SPH4_UNITS;
            tests[RT_KIND_SPHERE] += count & LEAF_COUNT;
            for (i = child; i < end; i += (uint32_t)SPH4_UNITS)
                if (rti_sph4_closest((const sph4_block *)(const void *)&s->pool[i], s, r, tmin, tmax, &tmp)) {
                    *h = tmp; tmax = tmp.t; found = 1;
                    walk_prefetch(&s->spheres[REF_INDEX(tmp.ref)], sizeof(sphere_rec));
                }
        } else {
            for (i = child; i < child + count; i++)
                if (prim_hit(s, s->refs[i], r, tmin, tmax, &tmp, tests)) {
                    tmp.ref = s->refs[i];
                    *h = tmp; tmax = tmp.t; found = 1;
                }
        }
    }
    flush_counts(stats, tests, visits);
    return found;
}

/* One primitive on a shadow ray that carries transmittance: multiplies
 * the transmittance of each crossing in (spheres and cones can be crossed
 * twice); 1 = blocks, when that reaches zero.  Triangles and star wedges
 * count a ray through an edge or vertex they share once, not once per
 * primitive there (woop_hit_rule, geom.h).  Opaque visibility uses
 * prim_hit directly and keeps this rarer path out of its loop. */
static int shadow_prim(const rt_scene *s, uint32_t ref, const ray_ctx *r, float tmin, float tmax,
                       rt_vec3 *trans, uint64_t *tests)
{
    int crossings;
    rt_vec3 kt;
    if (REF_KIND(ref) == RT_KIND_MESH)   /* its triangles' materials multiply themselves in */
        return BVH_NAME(rti_mesh_shadow)(s, &s->meshes[REF_INDEX(ref)], r, tmin, tmax, trans, &tests[RT_KIND_MESH],
                                     &tests[RT_KIND_COUNT]);
    if (REF_KIND(ref) == REF_KIND_INSTANCE)
        return BVH_NAME(rti_instance_shadow)(s, &s->instances[REF_INDEX(ref)], r, tmin, tmax, trans,
                                         &tests[RT_KIND_MESH], &tests[RT_KIND_COUNT]);
    tests[REF_KIND(ref)]++;
    crossings = kind_crossings(s, ref, r, tmin, tmax);
    if (!crossings) return 0;
    kt = s->materials[kind_material(s, ref)].transmissive;
    *trans = v_mul(*trans, kt);
    if (crossings == 2) *trans = v_mul(*trans, kt);
    return v_is_zero(*trans);
}

/* With trans == NULL the first hit blocks (opaque visibility). */
static inline int shadow_test(const rt_scene *s, uint32_t ref, const ray_ctx *r, float tmin, float tmax,
                              rt_vec3 *trans, uint64_t *tests)
{
    if (!trans) {
        if (REF_KIND(ref) == RT_KIND_MESH)
            return BVH_NAME(rti_mesh_any)(s, &s->meshes[REF_INDEX(ref)], r, tmin, tmax, &tests[RT_KIND_MESH],
                                      &tests[RT_KIND_COUNT]);
        if (REF_KIND(ref) == REF_KIND_INSTANCE)
            return BVH_NAME(rti_instance_any)(s, &s->instances[REF_INDEX(ref)], r, tmin, tmax, &tests[RT_KIND_MESH],
                                          &tests[RT_KIND_COUNT]);
        tests[REF_KIND(ref)]++;
        return kind_occludes(s, ref, r, tmin, tmax);
    }
    return shadow_prim(s, ref, r, tmin, tmax, trans, tests);
}

/* A block leaf on a shadow ray: opaque visibility takes the SIMD any-hit
 * test; transmittances go primitive by primitive in lane order, the
 * order the refs had.  On a block, *why (may be NULL) gets the block of
 * four that blocked, as a leaf of its own. */
static int leaf_blocks_shadow(const rt_scene *s, uint32_t first, uint32_t count, const ray_ctx *r,
                              float tmin, float tmax, rt_vec3 *trans, uint64_t *tests, leaf_ref *why)
{
    int tri = (count & TRI4_LEAF) != 0, lane;
    uint32_t n = count & LEAF_COUNT, units = tri ? (uint32_t)TRI4_UNITS : (uint32_t)SPH4_UNITS;
    uint32_t i, end = first + ((n + 3) >> 2) * units;
    if (!trans) tests[tri ? RT_KIND_TRIANGLE : RT_KIND_SPHERE] += n;
    for (i = first; i < end; i += units) {
        const void *b = &s->pool[i];
        const uint32_t *ids = tri ? ((const tri4_block *)b)->tri : ((const sph4_block *)b)->sph;
        int blocked = 0;
        if (!trans)
            blocked = tri ? rti_tri4_any((const tri4_block *)b, s, r, tmin, tmax)
                          : rti_sph4_any((const sph4_block *)b, s, r, tmin, tmax);
        else
            for (lane = 0; lane < 4 && !blocked; lane++)
                blocked = ids[lane] != NO_REF &&
                          shadow_prim(s, REF_MAKE(tri ? RT_KIND_TRIANGLE : RT_KIND_SPHERE, ids[lane]), r, tmin,
                                      tmax, trans, tests);
        if (blocked) {
            if (why) {
                uint32_t done = (i - first) / units * 4u;
                why->first = i;
                why->count = (count & ~(uint32_t)LEAF_COUNT) | (n - done < 4u ? n - done : 4u);
            }
            return 1;
        }
    }
    return 0;
}

/* Any-hit walk: with trans == NULL the first hit blocks (opaque
 * visibility); otherwise transmittances multiply until zero.  On a block
 * in the tree, *why (may be NULL) gets the leaf that blocked. */
static int any_walk(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *stats, rt_vec3 *trans,
                    leaf_ref *why)
{
    walk_any w;
    uint64_t tests[TEST_SLOTS] = {0}, visits = 0;
    int blocked = 0;
    uint32_t i, child, count;
    box_ray br;
    for (i = 0; i < s->used.planes && !blocked; i++)
        if (shadow_test(s, REF_MAKE(RT_KIND_PLANE, i), r, tmin, tmax, trans, tests)) blocked = 1;
    box_ray_init(&br, r);
    walk_any_init(&w, !blocked && s->wide_count);
    while (!blocked && walk_any_next(&w, s->wide, &br, tmin, tmax, &child, &count, &visits,
                                     s->wide_count > WALK_PREFETCH_NODES)) {
        if (count & (TRI4_LEAF | SPH4_LEAF)) {
            blocked = leaf_blocks_shadow(s, child, count, r, tmin, tmax, trans, tests, why);
            continue;
        }
        for (i = child; i < child + count; i++)
            if (shadow_test(s, s->refs[i], r, tmin, tmax, trans, tests)) {
                if (why) { why->first = i; why->count = 1; }
                blocked = 1;
                break;
            }
    }
    flush_counts(stats, tests, visits);
    return blocked;
}

/* Whether the remembered leaf alone blocks the ray.  With transmittances
 * it must take them to zero on its own; then the whole product is zero
 * too, so the answer is the walk's. */
static int cache_blocks(const rt_scene *s, leaf_ref c, const ray_ctx *r, float tmin, float tmax, int opaque_only,
                        rt_stats *stats)
{
    uint64_t tests[TEST_SLOTS] = {0};
    rt_vec3 t = v3(1, 1, 1), *trans = opaque_only ? NULL : &t;
    int blocked = 0;
    uint32_t i;
    if (c.count & (TRI4_LEAF | SPH4_LEAF))
        blocked = leaf_blocks_shadow(s, c.first, c.count, r, tmin, tmax, trans, tests, NULL);
    else
        for (i = c.first; i < c.first + c.count && !blocked; i++)
            blocked = shadow_test(s, s->refs[i], r, tmin, tmax, trans, tests);
    flush_counts(stats, tests, 0);
    return blocked;
}

int BVH_NAME(rti_bvh_any)(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *stats)
{
    return any_walk(s, r, tmin, tmax, stats, NULL, NULL);
}

/* Shadow rays of neighbouring pixels towards one light are mostly
 * blocked by the same few primitives (Haines and Greenberg's shadow cache,
 * 1986): the leaf that blocked the last one is tried first.  Only a block
 * is remembered; a lit ray clears the cache, so lit areas pay nothing. */
rt_vec3 BVH_NAME(rti_bvh_shadow)(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, int opaque_only, rt_stats *stats,
                             leaf_ref *cache)
{
    rt_vec3 t = v3(1, 1, 1);
    if (cache && cache->count && cache_blocks(s, *cache, r, tmin, tmax, opaque_only, stats)) return v3(0, 0, 0);
    if (cache) cache->count = 0;
    if (any_walk(s, r, tmin, tmax, stats, opaque_only ? NULL : &t, cache)) return v3(0, 0, 0);
    return t;
}
