/* group_traverse.c -- an instance of a group (group.c): the ray, already
 * in group space (mesh_traverse.c's instance walks took it there), walks
 * the group's tree (group_build.c) with the scene walk's box test and
 * hands each member it reaches to that member's own tree walk
 * (mesh_traverse.c) in the same space.  Closest hit front to back (the
 * member recorded in h->member), any hit, and the shadow transmittance
 * product.  Compiled twice like mesh_traverse.c (names ending in _base
 * and _avx2): each calls the mesh walks of its own instruction set. */
#include "scene_layout.h"
#include "box_test.h"

#ifndef BVH_SUFFIX
#define BVH_SUFFIX _base
#endif
#define GROUP_CAT2(a, b) a##b
#define GROUP_CAT(a, b) GROUP_CAT2(a, b)
#define GROUP_NAME(n) GROUP_CAT(n, BVH_SUFFIX)

#define STACK_SIZE 256          /* >= (NODE_W - 1) * 32 levels + 1 */

typedef struct { uint32_t child, count; float t; } entry;

static inline const wide_node *group_nodes(const rt_scene *s, const prim_group *g)
{
    return group_nodes_of(s) + g->node_at;
}

int GROUP_NAME(rti_group_closest)(const rt_scene *s, const prim_group *g, const ray_ctx *r, float tmin, float tmax,
                                  hit_rec *h, uint64_t *tests, uint64_t *visits)
{
    entry stack[STACK_SIZE];
    const wide_node *nodes = group_nodes(s, g);
    int top = 1, found = 0;
    hit_rec tmp;
    box_ray br;
    if (!g->node_count) return 0;
    if (g->valid == 1) {    /* its box is the instance's: straight to the member's tree */
        found = GROUP_NAME(rti_mesh_closest)(s, &s->meshes[nodes[0].child[0]], r, tmin, tmax, h, tests, visits);
        if (found) h->member = nodes[0].child[0];
        return found;
    }
    box_ray_init(&br, r);
    stack[0].child = 0; stack[0].count = 0; stack[0].t = tmin;
    while (top > 0) {
        entry e = stack[--top];
        if (e.t > tmax) continue;
        if (!e.count) {
            const wide_node *n = &nodes[e.child];
            float tn[NODE_W];
            int mask = box_test(n, &br, tmin, tmax, tn), k, c = 0, order[NODE_W];
            (*visits)++;
            for (k = 0; k < NODE_W; k++)
                if (mask & (1 << k)) {
                    int j = c++;
                    while (j > 0 && tn[order[j - 1]] < tn[k]) { order[j] = order[j - 1]; j--; }
                    order[j] = k;
                }
            for (k = 0; k < c; k++) {
                stack[top].child = n->child[order[k]];
                stack[top].count = n->count[order[k]];
                stack[top].t = tn[order[k]];
                top++;
            }
            continue;
        }
        if (GROUP_NAME(rti_mesh_closest)(s, &s->meshes[e.child], r, tmin, tmax, &tmp, tests, visits)) {
            tmp.member = e.child;
            *h = tmp; tmax = tmp.t; found = 1;
        }
    }
    return found;
}

/* The members whose boxes the ray meets, in no particular order, until
 * one blocks: any = 1 stops at the first hit, else the transmittances
 * multiply into *trans. */
static int walk_shadow(const rt_scene *s, const prim_group *g, int32_t material, const ray_ctx *r, float tmin,
                       float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits)
{
    uint32_t stack[STACK_SIZE];
    const wide_node *nodes = group_nodes(s, g);
    int top = 1, blocked = 0;
    box_ray br;
    if (!g->node_count) return 0;
    if (g->valid == 1) {
        const prim_mesh *m = &s->meshes[nodes[0].child[0]];
        return trans ? GROUP_NAME(rti_mesh_shadow_as)(s, m, material, r, tmin, tmax, trans, tests, visits)
                     : GROUP_NAME(rti_mesh_any)(s, m, r, tmin, tmax, tests, visits);
    }
    box_ray_init(&br, r);
    stack[0] = 0;
    while (top > 0 && !blocked) {
        const wide_node *n = &nodes[stack[--top]];
        float tn[NODE_W];
        int mask = box_test(n, &br, tmin, tmax, tn), k;
        (*visits)++;
        for (k = 0; k < NODE_W && !blocked; k++) {
            const prim_mesh *m;
            if (!(mask & (1 << k))) continue;
            if (!n->count[k]) { stack[top++] = n->child[k]; continue; }
            m = &s->meshes[n->child[k]];
            blocked = trans ? GROUP_NAME(rti_mesh_shadow_as)(s, m, material, r, tmin, tmax, trans, tests, visits)
                            : GROUP_NAME(rti_mesh_any)(s, m, r, tmin, tmax, tests, visits);
        }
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
