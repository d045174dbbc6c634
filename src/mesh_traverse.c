/* mesh_traverse.c -- walking one mesh's tree (mesh_build.c): closest hit
 * front to back, any hit, and the transmittance product of a shadow ray.
 * The node test is the scene walk's (box_test.h) and the leaf test the
 * four-lane watertight test (tri4_kernel.h) with the lanes of other
 * leaves masked off, so a mesh triangle gives the t, u and v bits the
 * same triangle added alone gives.  Compiled twice like bvh_traverse.c
 * (names ending in _base and _avx2); the unsuffixed entry points pick
 * one by s->use_avx2. */
#include "scene_layout.h"
#include "wide_walk.h"
#include "tri4_kernel.h"

#ifndef BVH_SUFFIX
#define BVH_SUFFIX _base
#define MESH_DISPATCH 1
#endif
#define MESH_CAT2(a, b) a##b
#define MESH_CAT(a, b) MESH_CAT2(a, b)
#define MESH_NAME(n) MESH_CAT(n, BVH_SUFFIX)

static inline const wide_node *mesh_nodes(const rt_scene *s, const prim_mesh *m)
{
    return (const wide_node *)(const void *)(s->mesh_heap + (size_t)m->node_at * MESH_UNIT);
}

static inline const tri4_block *mesh_blocks(const rt_scene *s, const prim_mesh *m)
{
    return (const tri4_block *)(const void *)(s->mesh_heap + (size_t)m->block_at * MESH_UNIT);
}

/* Lane `lane` of a block on its own: the scalar watertight test on the
 * block's copy of the vertices, which are the mesh's bits. */
static int lane_test(const tri4_block *b, int lane, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    rt_vec3 a = v3(b->v[0][lane], b->v[1][lane], b->v[2][lane]);
    rt_vec3 c1 = v3(b->v[3][lane], b->v[4][lane], b->v[5][lane]);
    rt_vec3 c2 = v3(b->v[6][lane], b->v[7][lane], b->v[8][lane]);
    return woop_hit(woop_vertex(r, a), woop_vertex(r, c1), woop_vertex(r, c2), r, tmin, tmax, h);
}

/* lane_test counting crossings: a ray exactly through an edge or vertex
 * the mesh's triangles share crosses one of them (the half-open rule of
 * woop_hit_rule, geom.h), as separate triangles do. */
static int lane_crossing(const tri4_block *b, int lane, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    rt_vec3 a = v3(b->v[0][lane], b->v[1][lane], b->v[2][lane]);
    rt_vec3 c1 = v3(b->v[3][lane], b->v[4][lane], b->v[5][lane]);
    rt_vec3 c2 = v3(b->v[6][lane], b->v[7][lane], b->v[8][lane]);
    return woop_hit_rule(woop_vertex(r, a), woop_vertex(r, c1), woop_vertex(r, c2), &a, &c1, &c2, r, tmin, tmax,
                         h, 1);
}

/* Lanes [first, first + count) of the blocks: the nearest hit below
 * tmax into *h (part = the lane: its block holds the triangle's index
 * and the vertices rti_hit_complete needs, still in cache), 1 if any.  any = 1 stops at the
 * first hit. */
static FORCE_INLINE int leaf_test(const tri4_block *blocks, uint32_t first, uint32_t count, const ray_ctx *r,
                            float tmin, float tmax, hit_rec *h, int any)
{
    uint32_t bi, end = first + count;
    int found = 0;
    for (bi = first / 4; bi * 4 < end; bi++) {
        const tri4_block *b = &blocks[bi];
        uint32_t lo = bi * 4 < first ? first - bi * 4 : 0, hi = end - bi * 4 < 4 ? end - bi * 4 : 4;
        int lanes = (0xf >> (4 - (hi - lo))) << lo, lane;
#if CONFIG_SSE2
        float t[4], u[4], v[4];
        int slow, m = tri4_sse(b, r, tmin, tmax, t, u, v, &slow);
        m &= lanes;
        slow &= lanes;
        if (!(m | slow)) continue;
        if (any && m) return 1;
        if (!slow) {
            /* Every hit lane is below tmax (tri4_sse tested it): the
             * nearest wins, the lower lane on equal t. */
            lane = tri4_nearest_lane(m, t);
            h->t = t[lane]; h->u = u[lane]; h->v = v[lane];
            h->part = 4 * bi + (uint32_t)lane;
            tmax = h->t; found = 1;
            continue;
        }
        /* h is written only by a hit (lane_test too), field by field. */
        for (lane = 0; lane < 4; lane++) {
            if (m & (1 << lane)) {
                if (!(t[lane] < tmax)) continue;
                h->t = t[lane]; h->u = u[lane]; h->v = v[lane];
            } else if (!(slow & (1 << lane)) || !lane_test(b, lane, r, tmin, tmax, h)) {
                continue;
            }
            h->part = 4 * bi + (uint32_t)lane;
            tmax = h->t; found = 1;
            if (any) return 1;
        }
#else
        for (lane = 0; lane < 4; lane++) {
            if (!(lanes & (1 << lane)) || !lane_test(b, lane, r, tmin, tmax, h)) continue;
            h->part = 4 * bi + (uint32_t)lane;
            tmax = h->t; found = 1;
            if (any) return 1;
        }
#endif
    }
    return found;
}

/* The walks with the ray's box form set up by the caller. */
static FORCE_INLINE int closest_walk(const rt_scene *s, const prim_mesh *m, const ray_ctx *r, const box_ray *br,
                                     float tmin, float tmax, hit_rec *h, uint64_t *tests, uint64_t *visits, int big)
{
    walk_near w;
    const wide_node *nodes = mesh_nodes(s, m);
    const tri4_block *blocks = mesh_blocks(s, m);
    int found = 0;
    uint64_t nt = 0, nv = 0;
    uint32_t first, count;
    hit_rec tmp;
    walk_near_init(&w, 1, tmin);
    while (walk_near_next(&w, nodes, br, tmin, tmax, &first, &count, &nv, big)) {
        nt += count;
        if (leaf_test(blocks, first, count, r, tmin, tmax, &tmp, 0)) {
            *h = tmp; tmax = tmp.t; found = 1;
        }
    }
    *tests += nt;
    *visits += nv;
    return found;
}

static FORCE_INLINE int any_walk(const rt_scene *s, const prim_mesh *m, const ray_ctx *r, const box_ray *br,
                                 float tmin, float tmax, uint64_t *tests, uint64_t *visits)
{
    walk_any w;
    const wide_node *nodes = mesh_nodes(s, m);
    const tri4_block *blocks = mesh_blocks(s, m);
    int blocked = 0;
    uint64_t nt = 0, nv = 0;
    uint32_t first, count;
    hit_rec tmp;
    walk_any_init(&w, 1);
    while (!blocked &&
           walk_any_next(&w, nodes, br, tmin, tmax, &first, &count, &nv, m->node_count > WALK_PREFETCH_NODES)) {
        nt += count;
        blocked = leaf_test(blocks, first, count, r, tmin, tmax, &tmp, 1);
    }
    *tests += nt;
    *visits += nv;
    return blocked;
}

int MESH_NAME(rti_mesh_closest)(const rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                            hit_rec *h, uint64_t *tests, uint64_t *visits)
{
    box_ray br;
    box_ray_init(&br, r);
    /* Two copies, so that each has its form of the slot loop (walk_near_next). */
    return m->node_count > WALK_PREFETCH_NODES ? closest_walk(s, m, r, &br, tmin, tmax, h, tests, visits, 1)
                                               : closest_walk(s, m, r, &br, tmin, tmax, h, tests, visits, 0);
}

int MESH_NAME(rti_mesh_any)(const rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                        uint64_t *tests, uint64_t *visits)
{
    box_ray br;
    box_ray_init(&br, r);
    return any_walk(s, m, r, &br, tmin, tmax, tests, visits);
}

/* A scene whose tree is one mesh (rti_bvh_one_mesh): the mesh's walk
 * behind the scene root's box test, not the scene's walk around it.
 * With stats the root is tested and counted as the scene walk does
 * (an entry past tmax dropped, one visit).  Without, the test is left
 * out: the mesh's root tests boxes inside the root's slot, by the same
 * conservative test, so no hit and no order changes. */
int MESH_NAME(rti_one_mesh_closest)(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h,
                                rt_stats *stats)
{
    uint64_t tests = 0, visits = 0;
    uint32_t ref = s->refs[0];
    const prim_mesh *m;
    int found;
    box_ray br;
    if (tmin > tmax) return 0;      /* the scene walk's root entry is past tmax: no visit */
    box_ray_init(&br, r);
    if (stats) {
        float tn[NODE_W];
        int mask = box_test(s->wide, &br, tmin, tmax, tn);
        stats->node_visits++;
        if (!mask || tn[lowest_bit(mask)] > tmax) return 0;
    }
    m = &s->meshes[REF_INDEX(ref)];
    found = m->node_count > WALK_PREFETCH_NODES ? closest_walk(s, m, r, &br, tmin, tmax, h, &tests, &visits, 1)
                                                : closest_walk(s, m, r, &br, tmin, tmax, h, &tests, &visits, 0);
    if (found) h->ref = ref;
    if (stats) {
        stats->tests[RT_KIND_MESH] += tests;
        stats->node_visits += visits;
    }
    return found;
}

int MESH_NAME(rti_one_mesh_any)(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *stats)
{
    uint64_t tests = 0, visits = 0;
    int blocked;
    box_ray br;
    box_ray_init(&br, r);
    if (stats) {
        float tn[NODE_W];
        stats->node_visits++;
        if (!box_test(s->wide, &br, tmin, tmax, tn)) return 0;
    }
    blocked = any_walk(s, &s->meshes[REF_INDEX(s->refs[0])], r, &br, tmin, tmax, &tests, &visits);
    if (stats) {
        stats->tests[RT_KIND_MESH] += tests;
        stats->node_visits += visits;
    }
    return blocked;
}

/* material >= 0 stands for every triangle's own (an instance's). */
int MESH_NAME(rti_mesh_shadow_as)(const rt_scene *s, const prim_mesh *m, int32_t material, const ray_ctx *r,
                              float tmin, float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits)
{
    walk_any w;
    const wide_node *nodes = mesh_nodes(s, m);
    const tri4_block *blocks = mesh_blocks(s, m);
    int blocked = 0;
    uint64_t nt = 0, nv = 0;
    uint32_t first, count, lane;
    box_ray br;
    box_ray_init(&br, r);
    walk_any_init(&w, 1);
    while (!blocked &&
           walk_any_next(&w, nodes, &br, tmin, tmax, &first, &count, &nv, m->node_count > WALK_PREFETCH_NODES)) {
        nt += count;
        /* Every crossing multiplies, as each triangle added alone would:
         * lane by lane, in lane order. */
        for (lane = first; lane < first + count && !blocked; lane++) {
            const tri4_block *b = &blocks[lane / 4];
            hit_rec tmp;
            int32_t mat;
            if (!lane_crossing(b, (int)(lane % 4), r, tmin, tmax, &tmp)) continue;
            mat = material >= 0 ? material : rti_mesh_material(s, m, b->tri[lane % 4]);
            *trans = v_mul(*trans, s->materials[mat].transmissive);
            blocked = v_is_zero(*trans);
        }
    }
    *tests += nt;
    *visits += nv;
    return blocked;
}

int MESH_NAME(rti_mesh_shadow)(const rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                           rt_vec3 *trans, uint64_t *tests, uint64_t *visits)
{
    return MESH_NAME(rti_mesh_shadow_as)(s, m, -1, r, tmin, tmax, trans, tests, visits);
}

/* The ray in the instance's mesh space: o and d by the inverse, t kept. */
static inline void instance_ray(const prim_instance *in, const ray_ctx *r, ray_ctx *out)
{
    ray_ctx_init(out, xf_point(in->inv, r->o), xf_dir(in->inv, r->d));
}

int MESH_NAME(rti_instance_closest)(const rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin,
                                float tmax, hit_rec *h, uint64_t *tests, uint64_t *visits)
{
    ray_ctx rl;
    instance_ray(in, r, &rl);
    if (in->mesh & INSTANCE_GROUP)  /* group.c: a tree of meshes in between */
        return MESH_NAME(rti_group_closest)(s, &s->groups[in->mesh & ~INSTANCE_GROUP], &rl, tmin, tmax, h, tests, visits);
    return MESH_NAME(rti_mesh_closest)(s, &s->meshes[in->mesh], &rl, tmin, tmax, h, tests, visits);
}

int MESH_NAME(rti_instance_any)(const rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin, float tmax,
                            uint64_t *tests, uint64_t *visits)
{
    ray_ctx rl;
    instance_ray(in, r, &rl);
    if (in->mesh & INSTANCE_GROUP)
        return MESH_NAME(rti_group_any)(s, &s->groups[in->mesh & ~INSTANCE_GROUP], &rl, tmin, tmax, tests, visits);
    return MESH_NAME(rti_mesh_any)(s, &s->meshes[in->mesh], &rl, tmin, tmax, tests, visits);
}

int MESH_NAME(rti_instance_shadow)(const rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin,
                               float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits)
{
    ray_ctx rl;
    instance_ray(in, r, &rl);
    if (in->mesh & INSTANCE_GROUP)
        return MESH_NAME(rti_group_shadow)(s, &s->groups[in->mesh & ~INSTANCE_GROUP], in->material, &rl, tmin, tmax,
                                           trans, tests, visits);
    return MESH_NAME(rti_mesh_shadow_as)(s, &s->meshes[in->mesh], in->material, &rl, tmin, tmax, trans, tests, visits);
}

#ifdef MESH_DISPATCH
#if !CONFIG_AVX2_TU
/* Never called: the names exist so the dispatch below links everywhere. */
int rti_mesh_closest_avx2(const rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                      hit_rec *h, uint64_t *tests, uint64_t *visits)
{
    return rti_mesh_closest_base(s, m, r, tmin, tmax, h, tests, visits);
}
int rti_mesh_any_avx2(const rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                  uint64_t *tests, uint64_t *visits)
{
    return rti_mesh_any_base(s, m, r, tmin, tmax, tests, visits);
}
int rti_mesh_shadow_avx2(const rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                     rt_vec3 *trans, uint64_t *tests, uint64_t *visits)
{
    return rti_mesh_shadow_base(s, m, r, tmin, tmax, trans, tests, visits);
}
int rti_mesh_shadow_as_avx2(const rt_scene *s, const prim_mesh *m, int32_t material, const ray_ctx *r, float tmin,
                        float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits)
{
    return rti_mesh_shadow_as_base(s, m, material, r, tmin, tmax, trans, tests, visits);
}
int rti_instance_closest_avx2(const rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin, float tmax,
                          hit_rec *h, uint64_t *tests, uint64_t *visits)
{
    return rti_instance_closest_base(s, in, r, tmin, tmax, h, tests, visits);
}
int rti_instance_any_avx2(const rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin, float tmax,
                      uint64_t *tests, uint64_t *visits)
{
    return rti_instance_any_base(s, in, r, tmin, tmax, tests, visits);
}
int rti_instance_shadow_avx2(const rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin, float tmax,
                         rt_vec3 *trans, uint64_t *tests, uint64_t *visits)
{
    return rti_instance_shadow_base(s, in, r, tmin, tmax, trans, tests, visits);
}
#endif

int rti_mesh_closest(const rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax, hit_rec *h,
                 uint64_t *tests, uint64_t *visits)
{
    return s->use_avx2 ? rti_mesh_closest_avx2(s, m, r, tmin, tmax, h, tests, visits)
                       : rti_mesh_closest_base(s, m, r, tmin, tmax, h, tests, visits);
}

int rti_mesh_any(const rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax, uint64_t *tests,
             uint64_t *visits)
{
    return s->use_avx2 ? rti_mesh_any_avx2(s, m, r, tmin, tmax, tests, visits)
                       : rti_mesh_any_base(s, m, r, tmin, tmax, tests, visits);
}

int rti_mesh_shadow(const rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax, rt_vec3 *trans,
                uint64_t *tests, uint64_t *visits)
{
    return s->use_avx2 ? rti_mesh_shadow_avx2(s, m, r, tmin, tmax, trans, tests, visits)
                       : rti_mesh_shadow_base(s, m, r, tmin, tmax, trans, tests, visits);
}
#endif
