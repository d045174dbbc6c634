/* group_build.c -- the tree of each group (group.c) over its members'
 * boxes, in group space: the level between the scene's tree (one box per
 * instance) and the members' own trees.  Groups are small next to their
 * meshes (a handful to thousands of members, each a whole tree), so an
 * object median split is enough: each node takes its members, cuts the
 * largest part in two at the median centroid along that part's widest
 * axis until it has NODE_W parts, and makes a node of each part of two or
 * more.  Every node so has two children or more: a group of n members
 * needs at most n - 1 nodes (1 for n = 1), and scene.c reserves n.  Nodes
 * are numbered root first, each before its children, so a refit can
 * recompute the boxes in one backward pass. */
#include <stdlib.h>
#include "scene_layout.h"

typedef struct { float c[3]; uint32_t mesh; } item;   /* the group scratch */

static int cmp_on(const item *a, const item *b, int axis)
{
    if (a->c[axis] != b->c[axis]) return a->c[axis] < b->c[axis] ? -1 : 1;
    return a->mesh < b->mesh ? -1 : a->mesh > b->mesh;   /* a total order: the same tree every build */
}
static int cmp_x(const void *a, const void *b) { return cmp_on((const item *)a, (const item *)b, 0); }
static int cmp_y(const void *a, const void *b) { return cmp_on((const item *)a, (const item *)b, 1); }
static int cmp_z(const void *a, const void *b) { return cmp_on((const item *)a, (const item *)b, 2); }

static void box_clear(bvh_box *b)
{
    b->lo[0] = b->lo[1] = b->lo[2] = INFINITY;
    b->hi[0] = b->hi[1] = b->hi[2] = -INFINITY;
}

static void box_union(bvh_box *a, const bvh_box *b)
{
    int k;
    for (k = 0; k < 3; k++) {
        if (b->lo[k] < a->lo[k]) a->lo[k] = b->lo[k];
        if (b->hi[k] > a->hi[k]) a->hi[k] = b->hi[k];
    }
}

static void slot_set(wide_node *n, int k, const bvh_box *b, uint32_t child, uint32_t count)
{
    int a;
    for (a = 0; a < 3; a++) { n->b[a][k] = b->lo[a]; n->b[3 + a][k] = b->hi[a]; }
    n->child[k] = child;
    n->count[k] = count;
}

static void slot_box(const wide_node *n, int k, bvh_box *b)
{
    int a;
    for (a = 0; a < 3; a++) { b->lo[a] = n->b[a][k]; b->hi[a] = n->b[3 + a][k]; }
}

/* The node of members it[0 .. n-1] (n >= 1), its box into *out; returns
 * its index among the group's nodes.  Recursion depth: every part is at
 * most half of its node's, so under 32 levels. */
static uint32_t build_node(rt_scene *s, prim_group *g, item *it, uint32_t n, bvh_box *out)
{
    static int (*const cmp[3])(const void *, const void *) = {cmp_x, cmp_y, cmp_z};
    uint32_t at = g->node_count++, lo[NODE_W], cnt[NODE_W], i;
    int parts = 1, k;
    lo[0] = 0;
    cnt[0] = n;
    while (parts < NODE_W) {
        int big = 0, axis = 0, a;
        float ext[3];
        bvh_box c;
        for (k = 1; k < parts; k++)
            if (cnt[k] > cnt[big]) big = k;
        if (cnt[big] < 2) break;
        box_clear(&c);
        for (i = lo[big]; i < lo[big] + cnt[big]; i++)
            for (a = 0; a < 3; a++) {
                if (it[i].c[a] < c.lo[a]) c.lo[a] = it[i].c[a];
                if (it[i].c[a] > c.hi[a]) c.hi[a] = it[i].c[a];
            }
        for (a = 0; a < 3; a++) ext[a] = c.hi[a] - c.lo[a];
        axis = ext[1] > ext[axis] ? 1 : 0;
        if (ext[2] > ext[axis]) axis = 2;
        qsort(it + lo[big], cnt[big], sizeof *it, cmp[axis]);
        lo[parts] = lo[big] + cnt[big] / 2;
        cnt[parts] = cnt[big] - cnt[big] / 2;
        cnt[big] /= 2;
        parts++;
    }
    box_clear(out);
    for (k = 0; k < NODE_W; k++) {
        wide_node *node = &group_nodes_of(s)[g->node_at + at];
        bvh_box b;
        if (k >= parts) {
            box_clear(&b);
            slot_set(node, k, &b, NO_REF, 0);
            continue;
        }
        if (cnt[k] == 1) {
            b = s->meshes[it[lo[k]].mesh].box;
            slot_set(node, k, &b, it[lo[k]].mesh, 1);
        } else {
            uint32_t child = build_node(s, g, it + lo[k], cnt[k], &b);
            slot_set(node, k, &b, child, 0);
        }
        box_union(out, &b);
    }
    return at;
}

void rti_group_build_all(rt_scene *s)
{
    uint32_t gi, i, at = 0;
    for (gi = 0; gi < s->used.groups; gi++) {
        prim_group *g = &s->groups[gi];
        /* The scratch: the tail of the group's count nodes, 16 bytes a
         * member.  The tree never reaches it: with every node of fewer
         * than NODE_W children holding only members (build_node splits
         * until NODE_W parts or parts of one), a tree over n >= 2
         * members has at most (4 n - 1) / 7 nodes (bvh_wide_bound,
         * accel.h), and 256 (4 n - 1) / 7 + 16 n < 256 n. */
        item *it = (item *)(void *)(group_nodes_of(s) + g->node_at + g->count) - g->count;
        uint32_t n = 0;
        for (i = 0; i < g->count; i++) {
            const prim_mesh *m = &s->meshes[s->group_members[g->first + i]];
            int a;
            if (!m->valid) continue;     /* nothing of it can be hit */
            for (a = 0; a < 3; a++) it[n].c[a] = 0.5f * m->box.lo[a] + 0.5f * m->box.hi[a];
            it[n++].mesh = s->group_members[g->first + i];
        }
        g->valid = n;
        g->node_at = at;            /* the bound: g->count nodes */
        g->node_count = 0;
        box_clear(&g->box);
        if (n) build_node(s, g, it, n, &g->box);
        at += g->count;
    }
}

void rti_group_refit_all(rt_scene *s)
{
    uint32_t gi, i;
    for (gi = 0; gi < s->used.groups; gi++) {
        prim_group *g = &s->groups[gi];
        box_clear(&g->box);
        for (i = g->node_count; i-- > 0;) {
            wide_node *node = &group_nodes_of(s)[g->node_at + i];
            int k, j;
            for (k = 0; k < NODE_W; k++) {
                bvh_box b;
                if (node->child[k] == NO_REF) continue;
                if (node->count[k]) b = s->meshes[node->child[k]].box;
                else {
                    const wide_node *c = &group_nodes_of(s)[g->node_at + node->child[k]];
                    box_clear(&b);
                    for (j = 0; j < NODE_W; j++) {
                        bvh_box cb;
                        if (c->child[j] == NO_REF) continue;
                        slot_box(c, j, &cb);
                        box_union(&b, &cb);
                    }
                }
                slot_set(node, k, &b, node->child[k], node->count[k]);
                if (i == 0) box_union(&g->box, &b);
            }
        }
    }
}
