/* refit.c -- the trees refitted to moved geometry in linear time
 * (rt_scene_refit): every box recomputed from the primitives under it,
 * bottom up, the shape of the trees kept.
 *
 * Wide nodes are numbered parents first (collapse() in bvh_build.c and
 * build_node() in mesh_build.c number a child when they open its
 * parent), so one pass from the last node to the first meets every child
 * before its parent.  A leaf's box is the union of its primitives' boxes
 * from the same bounds functions the build used, and an inner slot's the
 * union of its child's slots, which is what the build's boxes are: so a
 * refit of geometry that did not move gives the tree it had, bit for bit
 * (tests/check_refit.c).  Leaf blocks hold copies of the vertices and
 * sphere centres; they are refilled.  Primitives that cannot move
 * (triangles, polygons, cones) keep their leaves' boxes: a cone split in
 * two (cone_refs) has two references whose half boxes (padded, and so not
 * inside the cone's own box) the reference does not record, so a leaf
 * that mixes a cone with a moved sphere keeps its old box and grows by
 * the sphere's: never smaller than the cone's part, and the old box
 * exactly when nothing moved. */
#include "kind.h"
#include "mesh.h"

static void slot_box(const wide_node *n, int k, bvh_box *b)
{
    int a;
    for (a = 0; a < 3; a++) {
        b->lo[a] = n->b[a][k];
        b->hi[a] = n->b[3 + a][k];
    }
}

static void set_slot_box(wide_node *n, int k, const bvh_box *b)
{
    int a;
    for (a = 0; a < 3; a++) {
        n->b[a][k] = b->lo[a];
        n->b[3 + a][k] = b->hi[a];
    }
}

/* The union of node n's slots. */
static void node_box(const wide_node *n, bvh_box *b)
{
    int k;
    box_empty(b);
    for (k = 0; k < NODE_W; k++)
        if (n->child[k] != NO_REF) {
            bvh_box c;
            slot_box(n, k, &c);
            box_grow(b, &c);
        }
}

/* ---- a mesh's own tree */

static void tri_box(const rt_vec3 v[3], bvh_box *bx)
{
    bx->lo[0] = fminf(v[0].x, fminf(v[1].x, v[2].x)); bx->hi[0] = fmaxf(v[0].x, fmaxf(v[1].x, v[2].x));
    bx->lo[1] = fminf(v[0].y, fminf(v[1].y, v[2].y)); bx->hi[1] = fmaxf(v[0].y, fmaxf(v[1].y, v[2].y));
    bx->lo[2] = fminf(v[0].z, fminf(v[1].z, v[2].z)); bx->hi[2] = fmaxf(v[0].z, fmaxf(v[1].z, v[2].z));
}

static void refit_mesh(rt_scene *s, prim_mesh *m)
{
    wide_node *nodes = (wide_node *)(void *)(s->mesh_heap + (size_t)m->node_at * MESH_UNIT);
    tri4_block *blocks = (tri4_block *)(void *)(s->mesh_heap + (size_t)m->block_at * MESH_UNIT);
    uint32_t i;
    if (!m->valid || !m->node_count) return;
    for (i = m->node_count; i-- > 0;) {
        wide_node *n = &nodes[i];
        int k;
        for (k = 0; k < NODE_W; k++) {
            bvh_box b;
            uint32_t lane;
            if (n->child[k] == NO_REF) continue;
            if (!n->count[k]) {
                node_box(&nodes[n->child[k]], &b);
                set_slot_box(n, k, &b);
                continue;
            }
            box_empty(&b);
            for (lane = n->child[k]; lane < n->child[k] + n->count[k]; lane++) {
                tri4_block *bl = &blocks[lane / 4];
                int l = (int)(lane % 4), a;
                rt_vec3 v[3];
                bvh_box tb;
                rti_mesh_triangle(s, m, bl->tri[l], v);
                for (a = 0; a < 3; a++) {
                    bl->v[3 * a][l] = v[a].x;
                    bl->v[3 * a + 1][l] = v[a].y;
                    bl->v[3 * a + 2][l] = v[a].z;
                }
                tri_box(v, &tb);
                box_grow(&b, &tb);
            }
            set_slot_box(n, k, &b);
        }
    }
    node_box(&nodes[0], &m->box);
}

/* ---- the scene's tree */

/* The new box of leaf slot k of n, or 0 if nothing in it can have moved
 * (the box stays). */
static int leaf_box(rt_scene *s, wide_node *n, int k, bvh_box *out)
{
    uint32_t first = n->child[k], c = n->count[k], i, j;
    bvh_box old;
    slot_box(n, k, &old);
    box_empty(out);
    if (c & TRI4_LEAF) return 0;
    if (c & SPH4_LEAF) {
        uint32_t left = c & LEAF_COUNT;
        /* The lanes are the spheres (update.c moved them there). */
        for (j = 0; left > 0; j++) {
            const sph4_block *bl = (const sph4_block *)(const void *)&s->pool[first + j * SPH4_UNITS];
            int m = left < 4 ? (int)left : 4, l;
            for (l = 0; l < m; l++) {
                bvh_box b;
                prim_sphere p = sphere_get(s, bl->sph[l]);
                rti_sphere_bounds(&p, &b);
                box_grow(out, &b);
            }
            left -= (uint32_t)m;
        }
        return 1;
    }
    for (i = 0; i < c; i++) {
        int kind = REF_KIND(s->refs[first + i]);
        if (kind == RT_KIND_SPHERE || kind == RT_KIND_MESH || kind == REF_KIND_INSTANCE) break;
    }
    if (i == c) return 0;
    for (i = 0; i < c; i++) {
        uint32_t ref = s->refs[first + i];
        bvh_box b;
        if (REF_KIND(ref) == RT_KIND_CONE) {
            box_grow(out, &old);
            continue;
        }
        kind_bounds(s, ref, &b);
        box_grow(out, &b);
    }
    return 1;
}

void rti_bvh_refit(rt_scene *s)
{
    uint32_t i;
    float scale = 0;
    for (i = 0; i < s->used.meshes; i++) refit_mesh(s, &s->meshes[i]);
    rti_group_refit_all(s);         /* their members' boxes moved */
    rti_instance_bounds_all(s);     /* their meshes' (groups') boxes moved */
    for (i = s->wide_count; i-- > 0;) {
        wide_node *n = &s->wide[i];
        int k;
        for (k = 0; k < NODE_W; k++) {
            bvh_box b;
            if (n->child[k] == NO_REF) continue;
            if (!n->count[k]) node_box(&s->wide[n->child[k]], &b);
            else if (!leaf_box(s, n, k, &b)) continue;
            set_slot_box(n, k, &b);
        }
    }
    /* The largest coordinate, as rti_bvh_build takes it: over every box (their
     * union, the root's slots) and the planes. */
    if (s->wide_count) {
        bvh_box all;
        int a;
        node_box(&s->wide[0], &all);
        for (a = 0; a < 3; a++) {
            if (fabsf(all.lo[a]) > scale) scale = fabsf(all.lo[a]);
            if (fabsf(all.hi[a]) > scale) scale = fabsf(all.hi[a]);
        }
    }
    for (i = 0; i < s->used.planes; i++)
        if (fabsf(s->planes[i].d) > scale) scale = fabsf(s->planes[i].d);
    s->scale = scale > 0 ? scale : 1.0f;
}
