/* bvh_dispatch.c -- which build of the traversal runs: the AVX2 one
 * (8 child boxes per instruction) where the library has it and the CPU
 * supports it, else the baseline one (SSE2 four at a time, or scalar).
 * Both perform the same IEEE operations per box in the same order, so
 * images and statistics do not depend on the machine.  The CPU check is
 * GCC's/Clang's __builtin_cpu_supports: a read of a table libgcc fills
 * at load time, no state of ours. */
#include "scene_layout.h"

#if CONFIG_AVX2_TU
int rti_bvh_uses_avx2(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2");
}
#else
int rti_bvh_uses_avx2(void) { return 0; }
#endif

/* The choice is made once, at rt_scene_commit (scene.c), and read from
 * the scene per ray: no global state, and no CPU query per ray.  Without
 * the AVX2 build the _avx2 names do not exist and are not referenced. */
/* Which walk rt_scene_commit chose (s->walk): the AVX2 one or the
 * baseline one, of the scene's tree, or (WALK_ONE_MESH) of a scene whose
 * tree is one mesh and nothing else (one reference, no planes: a model
 * loaded alone), which goes straight into the mesh's walk
 * (mesh_traverse.c) without the scene's walk around it.  One field read
 * per ray, as the instruction set alone was. */
int32_t rti_bvh_walk_of(const rt_scene *s)
{
    int one = s->built_refs == 1 && s->ref_count == 1 && !s->used.planes && REF_KIND(s->refs[0]) == RT_KIND_MESH;
    return (s->use_avx2 ? WALK_AVX2 : 0) | (one ? WALK_ONE_MESH : 0);
}

int rti_bvh_closest(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h, rt_stats *stats)
{
#if CONFIG_AVX2_TU
    if (s->walk == WALK_AVX2) return rti_bvh_closest_avx2(s, r, tmin, tmax, h, stats);
    if (s->walk == (WALK_AVX2 | WALK_ONE_MESH)) return rti_one_mesh_closest_avx2(s, r, tmin, tmax, h, stats);
#endif
    if (s->walk & WALK_ONE_MESH) return rti_one_mesh_closest_base(s, r, tmin, tmax, h, stats);
    return rti_bvh_closest_base(s, r, tmin, tmax, h, stats);
}

int rti_bvh_any(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *stats)
{
#if CONFIG_AVX2_TU
    if (s->walk == WALK_AVX2) return rti_bvh_any_avx2(s, r, tmin, tmax, stats);
    if (s->walk == (WALK_AVX2 | WALK_ONE_MESH)) return rti_one_mesh_any_avx2(s, r, tmin, tmax, stats);
#endif
    if (s->walk & WALK_ONE_MESH) return rti_one_mesh_any_base(s, r, tmin, tmax, stats);
    return rti_bvh_any_base(s, r, tmin, tmax, stats);
}
rt_vec3 rti_bvh_shadow(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, int opaque_only, rt_stats *stats,
                   leaf_ref *cache)
{
#if CONFIG_AVX2_TU
    if (s->use_avx2) return rti_bvh_shadow_avx2(s, r, tmin, tmax, opaque_only, stats, cache);
#endif
    return rti_bvh_shadow_base(s, r, tmin, tmax, opaque_only, stats, cache);
}
