/* sphere_alone.c -- which transmissive spheres hold nothing else.
 *
 * A ray refracted into a sphere, or reflected on its inner side, travels
 * inside the ball until it leaves it.  If no other primitive of the tree
 * reaches into the ball, its next hit is on that sphere or a plane; if
 * all that do sit in the sphere's own four-sphere leaf block, it is on
 * the block or a plane.  So the shader tests the planes (outside the
 * tree, the walk tests them first too) and then the sphere or the block,
 * instead of walking the tree (shade.c).  The walk would find the same
 * hit bit for bit: it tests them with the same arithmetic (sphere4.c
 * agrees with sphere.c) and in the same order, and the rest of the tree
 * lies outside the ball, beyond the exit.  A glass ball resting on a
 * floor plane, as in the default scene, qualifies; touching spheres, as
 * in SPD mount, reach into each other by rounding, and their shared
 * block keeps them exact.
 *
 * Decided at commit on the packed tree, and only for spheres that can
 * refract (nothing else sends a ray into a sphere), so opaque scenes pay
 * nothing. */
#include "scene_layout.h"


/* Squared distance from c to the box (0 inside): Arvo, Graphics Gems 1990. */
static float box_dist2(const float lo[3], const float hi[3], rt_vec3 c)
{
    const float p[3] = {c.x, c.y, c.z};
    float d2 = 0;
    int a;
    for (a = 0; a < 3; a++) {
        float e = p[a] < lo[a] ? lo[a] - p[a] : p[a] > hi[a] ? p[a] - hi[a] : 0.0f;
        d2 += e * e;
    }
    return d2;
}

static int box_within(const bvh_box *b, rt_vec3 c, float reach)
{
    return box_dist2(b->lo, b->hi, c) <= reach * reach;
}

/* Whether a primitive of a ref list (not self) comes within reach of c:
 * spheres by their centres, the rest by their boxes, which hold them. */
static int ref_within(const rt_scene *s, uint32_t ref, rt_vec3 c, float reach)
{
    uint32_t i = REF_INDEX(ref);
    bvh_box b;
    switch (REF_KIND(ref)) {
    case RT_KIND_SPHERE: return v_len(v_sub(s->spheres[i].c, c)) <= reach + s->spheres[i].r;
    case RT_KIND_TRIANGLE: triangle_bounds(&s->triangles[i], &b); break;
    case RT_KIND_POLYGON: polygon_bounds(&s->polygons[i], s->polygon_vertices, &b); break;
    case RT_KIND_CONE: cone_bounds(&s->cones[i], &b); break;
    default: return 1;
    }
    return box_within(&b, c, reach);
}

/* What a ray inside sphere self must test, as sphere_alone_block says:
 * SPHERE_SELF if no other primitive comes within reach of its centre c,
 * 2 + the pool unit of its block if all that do are in that block, 0
 * otherwise. */
static uint32_t alone_block(const rt_scene *s, uint32_t self, rt_vec3 c, float reach)
{
    uint32_t stack[(NODE_W - 1) * MAX_TREE_DEPTH + 8];
    uint32_t own = NO_REF, near_block = NO_REF, i;
    int top = 0, near = 0, in_list = 0, lane;
    stack[top++] = 0;
    while (top > 0) {
        const wide_node *n = &s->wide[stack[--top]];
        int k;
        for (k = 0; k < NODE_W; k++) {
            uint32_t child = n->child[k], count = n->count[k], units, end;
            const float lo[3] = {n->b[0][k], n->b[1][k], n->b[2][k]}, hi[3] = {n->b[3][k], n->b[4][k], n->b[5][k]};
            if (child == NO_REF || !(box_dist2(lo, hi, c) <= reach * reach)) continue;
            if (!count) { stack[top++] = child; continue; }
            if (!(count & (TRI4_LEAF | SPH4_LEAF))) {
                for (i = child; i < child + count; i++)
                    if (s->refs[i] == REF_MAKE(RT_KIND_SPHERE, self)) in_list = 1;
                    else if (ref_within(s, s->refs[i], c, reach)) return 0;
                continue;
            }
            units = count & TRI4_LEAF ? (uint32_t)TRI4_UNITS : (uint32_t)SPH4_UNITS;
            end = child + (((count & LEAF_COUNT) + 3) >> 2) * units;
            for (i = child; i < end; i += units)
                for (lane = 0; lane < 4; lane++) {
                    if (count & TRI4_LEAF) {
                        uint32_t t = ((const tri4_block *)(const void *)&s->pool[i])->tri[lane];
                        if (t != NO_REF && ref_within(s, REF_MAKE(RT_KIND_TRIANGLE, t), c, reach)) return 0;
                    } else {
                        uint32_t o = ((const sph4_block *)(const void *)&s->pool[i])->sph[lane];
                        if (o == self) own = i;
                        else if (o != NO_REF && ref_within(s, REF_MAKE(RT_KIND_SPHERE, o), c, reach)) {
                            if (near && near_block != i) return 0;
                            near = 1; near_block = i;
                        }
                    }
                }
        }
    }
    if (!near && (in_list || own != NO_REF)) return SPHERE_SELF;
    return own != NO_REF && own < 0x7ffffffdu && near_block == own ? own + 2 : 0;
}

void sphere_mark_alone(rt_scene *s)
{
    uint32_t i;
    for (i = 0; i < s->used.spheres; i++) {
        prim_sphere *p = &s->spheres[i];
        /* The margin covers a ray origin that rounding put just outside
         * the surface (the fixed and relative epsilon modes start on it):
         * with it, nothing else is on the ray's way to the exit either. */
        float margin = 1e-4f * (p->r + v_maxabs(p->c));
        p->flags &= SPHERE_INSIDE_ONLY;
        if (WHITTED_SPHERE_ALONE && !v_is_zero(s->materials[p->material].transmissive))
            p->flags |= alone_block(s, i, p->c, p->r + margin) << 1;
    }
}
