/* group_traverse.c -- an instance of a group (group.c): the ray, already
 * in group space (mesh_traverse.c's instance walks took it there), walks
 * the group's tree (group_build.c) with the walks of wide_walk.h and
 * hands each member it reaches to that member's own tree walk
 * (mesh_traverse.c) in the same space.  Closest hit front to back (the
 * member recorded in h->member), any hit, and the shadow transmittance
 * product.  Compiled twice like mesh_traverse.c (names ending in _base
 * and _avx2): each calls the mesh walks of its own instruction set. */
#include "scene_layout.h"
#include "wide_walk.h"

#ifndef BVH_SUFFIX
#define BVH_SUFFIX _base
#endif
#define GROUP_CAT2(a, b) a##b
#define GROUP_CAT(a, b) GROUP_CAT2(a, b)
#define GROUP_NAME(n) GROUP_CAT(n, BVH_SUFFIX)

static inline const wide_node *group_nodes(const rt_scene *s, const prim_group *g)
{
    return group_nodes_of(s) + g->node_at;
}

/* The walks of wide_walk.h over the group's tree; a leaf slot is one
 * member (count 1, child its index into meshes). */
int GROUP_NAME(rti_group_closest)(const rt_scene *s, const prim_group *g, const ray_ctx *r, float tmin, float tmax,
                                  hit_rec *h, uint64_t *tests, uint64_t *visits)
{
    walk_near w;
    const wide_node *nodes = group_nodes(s, g);
    int found = 0;
    uint32_t mesh, count;
    hit_rec tmp;
    box_ray br;
    if (!g->node_count) return 0;
    if (g->valid == 1) {    /* its box is the instance's: straight to the member's tree */
        found = GROUP_NAME(rti_mesh_closest)(s, &s->meshes[nodes[0].child[0]], r, tmin, tmax, h, tests, visits);
        if (found) h->member = nodes[0].child[0];
        return found;
    }
    box_ray_init(&br, r);
    walk_near_init(&w, 1, tmin);
    while (walk_near_next(&w, nodes, &br, tmin, tmax, &mesh, &count, visits, 0))
        if (GROUP_NAME(rti_mesh_closest)(s, &s->meshes[mesh], r, tmin, tmax, &tmp, tests, visits)) {
            tmp.member = mesh;
            *h = tmp; tmax = tmp.t; found = 1;
        }
    return found;
}

/* The members whose boxes the ray meets, depth first, until one blocks:
 * trans NULL stops at the first hit, else the transmittances multiply
 * into *trans. */
static int walk_shadow(const rt_scene *s, const prim_group *g, int32_t material, const ray_ctx *r, float tmin,
                       float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits)
{
    walk_any w;
    const wide_node *nodes = group_nodes(s, g);
    int blocked = 0;
    uint32_t mesh, count;
    box_ray br;
    if (!g->node_count) return 0;
    if (g->valid == 1) {
        const prim_mesh *m = &s->meshes[nodes[0].child[0]];
        return trans ? GROUP_NAME(rti_mesh_shadow_as)(s, m, material, r, tmin, tmax, trans, tests, visits)
                     : GROUP_NAME(rti_mesh_any)(s, m, r, tmin, tmax, tests, visits);
    }
    box_ray_init(&br, r);
    walk_any_init(&w, 1);
    while (!blocked && walk_any_next(&w, nodes, &br, tmin, tmax, &mesh, &count, visits, 0)) {
        const prim_mesh *m = &s->meshes[mesh];
        blocked = trans ? GROUP_NAME(rti_mesh_shadow_as)(s, m, material, r, tmin, tmax, trans, tests, visits)
                        : GROUP_NAME(rti_mesh_any)(s, m, r, tmin, tmax, tests, visits);
    }
    return blocked;
}

int GROUP_NAME(rti_group_any)(const rt_scene *s, const prim_group *g, const ray_ctx *r, float tmin, float tmax,
                              uint64_t *tests, uint64_t *visits)
{
    return walk_shadow(s, g, -1, r, tmin, tmax, NULL, tests, visits);
}

int GROUP_NAME(rti_group_shadow)(const rt_scene *s, const prim_group *g, int32_t material, const ray_ctx *r,
                                 float tmin, float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits)
{
    return walk_shadow(s, g, material, r, tmin, tmax, trans, tests, visits);
}
