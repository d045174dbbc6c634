/* bvh_build.c -- the bounding volume hierarchy over every bounded
 * primitive, built at commit inside the caller's block: a binary tree by
 * binned SAH (Wald 2007; 32 bins, n + 1 for n < 32 primitives) into
 * scratch space, then collapsed into NODE_W-wide nodes (Dammertz et al.
 * 2008: "Shallow bounding volume hierarchies") whose child boxes one SIMD
 * slab test checks at once, and leaves of triangles or spheres packed four
 * to a block for the SIMD primitive tests.  Planes are unbounded and stay
 * outside the tree. */
#include <string.h>
#include "kind.h"

static float box_area(const bvh_box *b)
{
    float x = b->hi[0] - b->lo[0], y = b->hi[1] - b->lo[1], z = b->hi[2] - b->lo[2];
    if (!(x >= 0)) return 0;
    return x * y + y * z + z * x;
}

static void slot_empty(wide_node *n, int i)
{
    /* lo = +inf, hi = -inf: the sign-ordered slab test always misses it. */
    n->b[0][i] = n->b[1][i] = n->b[2][i] = INFINITY;
    n->b[3][i] = n->b[4][i] = n->b[5][i] = -INFINITY;
    n->child[i] = NO_REF;
    n->count[i] = 0;
}

static void slot_set(wide_node *n, int i, const bvh_node *b)
{
    n->b[0][i] = b->lo[0]; n->b[1][i] = b->lo[1]; n->b[2][i] = b->lo[2];
    n->b[3][i] = b->hi[0]; n->b[4][i] = b->hi[1]; n->b[5][i] = b->hi[2];
}

static float node_area(const bvh_node *n)
{
    float x = n->hi[0] - n->lo[0], y = n->hi[1] - n->lo[1], z = n->hi[2] - n->lo[2];
    return x * y + y * z + z * x;
}

/* Binary to NODE_W-wide: each wide node takes a binary node's two
 * children and keeps opening the largest interior one until it has
 * NODE_W. */
static void collapse(rt_scene *s)
{
    struct { uint32_t b2, b4; } stack[NODE_W * MAX_TREE_DEPTH + 8];
    int top = 0;
    const bvh_node *bn = s->nodes;
    s->wide_count = 1;
    if (bn[0].count) {
        int i;
        slot_set(&s->wide[0], 0, &bn[0]);
        s->wide[0].child[0] = bn[0].index;
        s->wide[0].count[0] = bn[0].count;
        for (i = 1; i < NODE_W; i++) slot_empty(&s->wide[0], i);
        return;
    }
    stack[0].b2 = 0; stack[0].b4 = 0; top = 1;
    while (top > 0) {
        uint32_t b2 = stack[--top].b2, b4 = stack[top].b4, c[NODE_W];
        wide_node *n = &s->wide[b4];
        int k = 2, i;
        c[0] = bn[b2].index; c[1] = bn[b2].index + 1;
        while (k < NODE_W) {
            int best = -1;
            float area = -1;
            for (i = 0; i < k; i++)
                if (!bn[c[i]].count && node_area(&bn[c[i]]) > area) { area = node_area(&bn[c[i]]); best = i; }
            if (best < 0) break;
            c[k++] = bn[c[best]].index + 1;
            c[best] = bn[c[best]].index;
        }
        for (i = 0; i < NODE_W; i++) {
            if (i >= k) { slot_empty(n, i); continue; }
            slot_set(n, i, &bn[c[i]]);
            if (bn[c[i]].count) {
                n->child[i] = bn[c[i]].index;
                n->count[i] = bn[c[i]].count;
            } else {
                n->child[i] = s->wide_count++;
                n->count[i] = 0;
                stack[top].b2 = c[i]; stack[top].b4 = n->child[i]; top++;
            }
        }
    }
}

/* Leaves of only triangles or only spheres become blocks of four for the
 * SIMD tests (triangle4.c, sphere4.c), while blocks fit in the scratch
 * space the binary tree and build boxes leave behind; other leaves, and
 * leaves that do not fit, keep their refs. */
static void pack_blocks(rt_scene *s)
{
    uint32_t i, j, l;
    int k;
    s->pool_used = 0;
    if (!WHITTED_LEAF_BLOCKS) return;
    for (i = 0; i < s->wide_count; i++) {
        wide_node *n = &s->wide[i];
        for (k = 0; k < NODE_W; k++) {
            uint32_t first = n->child[k], c = n->count[k], blocks, units;
            int kind;
            /* One primitive alone is cheaper through its own test. */
            if (first == NO_REF || c < 2 || c > LEAF_COUNT) continue;
            kind = REF_KIND(s->refs[first]);
            if (kind != RT_KIND_TRIANGLE && kind != RT_KIND_SPHERE) continue;
            for (j = 1; j < c && REF_KIND(s->refs[first + j]) == kind; j++) {}
            blocks = (c + 3) / 4;
            units = blocks * (uint32_t)(kind == RT_KIND_TRIANGLE ? TRI4_UNITS : SPH4_UNITS);
            if (j < c || s->pool_cap - s->pool_used < units) continue;
            for (j = 0; j < blocks; j++) {
                uint32_t idx[4], m = c - 4 * j < 4 ? c - 4 * j : 4;
                for (l = 0; l < m; l++) idx[l] = REF_INDEX(s->refs[first + 4 * j + l]);
                if (kind == RT_KIND_TRIANGLE)
                    rti_tri4_fill((tri4_block *)(void *)&s->pool[s->pool_used + j * TRI4_UNITS], s, idx, (int)m);
                else
                    rti_sph4_fill((sph4_block *)(void *)&s->pool[s->pool_used + j * SPH4_UNITS], s, idx, (int)m);
            }
            n->child[k] = s->pool_used;
            n->count[k] = (kind == RT_KIND_TRIANGLE ? TRI4_LEAF : SPH4_LEAF) | c;
            s->pool_used += units;
        }
    }
}

/* A long cone lying across the axes fills little of its box, and a ray
 * through the box's empty corners still pays for the quadric in double
 * (rings: half its cone tests miss).  Such a cone gets two references,
 * with the boxes of its two halves, when their areas add up to less than
 * CONE_SPLIT_AREA of the whole box's (WHITTED_CONE_SPLIT; the threshold
 * and the gain are in docs/performance-notes.md).  A ray finds the
 * cone through either reference; a second test of it changes no closest
 * hit (its t is not below the first) and no any-hit answer.  Only opaque
 * cones are split: a shadow ray's transmittance would count a crossing
 * found twice twice.  scene.c sizes the references for a second one per
 * cone. */
#define CONE_SPLIT_AREA 0.78f
static uint32_t cone_refs(rt_scene *s, uint32_t i, uint32_t n)
{
    const prim_cone *c = &s->cones[i];
    bvh_box whole, lo, hi;
    s->refs[n] = REF_MAKE(RT_KIND_CONE, i);
    kind_bounds(s, s->refs[n], &whole);
    s->build_boxes[n] = whole;
    if (WHITTED_CONE_SPLIT && v_is_zero(s->materials[c->material].transmissive)) {
        double mid = 0.5 * (double)c->height;
        rti_cone_part_bounds(c, 0.0, mid, &lo);
        rti_cone_part_bounds(c, mid, c->height, &hi);
        if (box_area(&lo) + box_area(&hi) < CONE_SPLIT_AREA * box_area(&whole)) {
            s->build_boxes[n] = lo;
            s->refs[n + 1] = REF_MAKE(RT_KIND_CONE, i);
            s->build_boxes[n + 1] = hi;
            return n + 2;
        }
    }
    return n + 1;
}

rt_status rti_bvh_build(rt_scene *s, const sah_runner *run)
{
    sah_tree tree;
    uint32_t i, n = 0;
    float scale = 0;
    int k;
    /* One reference per primitive, kind by kind in RT_KIND_* order. */
    for (k = 0; k < RT_KIND_COUNT; k++) {
        if (!kind_in_tree(k)) continue;
        for (i = 0; i < kind_count(s, k); i++) {
            if (k == RT_KIND_CONE) { n = cone_refs(s, i, n); continue; }
            /* A mesh is one reference with its tree's box (mesh_build.c
             * ran first); a mesh of degenerate triangles only has none. */
            if (k == RT_KIND_MESH) {
                if (s->meshes[i].valid && !s->meshes[i].hidden) {
                    s->refs[n] = REF_MAKE(RT_KIND_MESH, i);
                    s->build_boxes[n++] = s->meshes[i].box;
                }
                continue;
            }
            s->refs[n] = REF_MAKE(k, i);
            kind_bounds(s, s->refs[n], &s->build_boxes[n]);
            n++;
        }
    }
    /* Each instance is one reference with the world box of its mesh's
     * (instance.c, after mesh_build.c). */
    for (i = 0; i < s->used.instances; i++)
        if (instance_valid(s, &s->instances[i])) {
            s->refs[n] = REF_MAKE(REF_KIND_INSTANCE, i);
            s->build_boxes[n++] = s->instances[i].box;
        }
    s->ref_count = n;
    s->node_count = 0;
    s->wide_count = 0;
    s->pool_used = 0;
    for (i = 0; i < n; i++) {
        int a;
        for (a = 0; a < 3; a++) {
            if (fabsf(s->build_boxes[i].lo[a]) > scale) scale = fabsf(s->build_boxes[i].lo[a]);
            if (fabsf(s->build_boxes[i].hi[a]) > scale) scale = fabsf(s->build_boxes[i].hi[a]);
        }
    }
    for (i = 0; i < s->used.planes; i++)
        if (fabsf(s->planes[i].d) > scale) scale = fabsf(s->planes[i].d);
    s->scale = scale > 0 ? scale : 1.0f;
    if (n == 0) return RT_OK;
    tree.boxes = s->build_boxes;
    tree.refs = s->refs;
    tree.nodes = s->nodes;
    tree.n = n;
    rti_sah_build(&tree, run);
    s->node_count = tree.node_count;
    collapse(s);
    pack_blocks(s);
    return RT_OK;
}

