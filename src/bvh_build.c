/* bvh.c -- bounding volume hierarchy over every bounded primitive, built
 * at commit inside the caller's block (binned SAH, Wald 2007, 16 bins) and
 * traversed front to back with an explicit stack.  Planes are unbounded
 * and tested apart, before the tree, so they clip tmax early. */
#include <string.h>
#include "internal.h"

#define BINS 16
#define LEAF_MAX 4
#define MAX_TREE_DEPTH 60     /* deeper splits become leaves: stack bound */
#define STACK_SIZE 64

size_t bvh_bytes(uint32_t prims)
{
    return prims ? (2 * (size_t)prims - 1) * sizeof(bvh_node) + prims * sizeof(uint32_t) : 0;
}

static void box_empty(bvh_box *b)
{
    b->lo[0] = b->lo[1] = b->lo[2] = INFINITY;
    b->hi[0] = b->hi[1] = b->hi[2] = -INFINITY;
}

static void box_grow(bvh_box *b, const bvh_box *o)
{
    int i;
    for (i = 0; i < 3; i++) {
        if (o->lo[i] < b->lo[i]) b->lo[i] = o->lo[i];
        if (o->hi[i] > b->hi[i]) b->hi[i] = o->hi[i];
    }
}

static float box_area(const bvh_box *b)
{
    float x = b->hi[0] - b->lo[0], y = b->hi[1] - b->lo[1], z = b->hi[2] - b->lo[2];
    if (!(x >= 0)) return 0;
    return x * y + y * z + z * x;
}

static float box_centre(const bvh_box *b, int axis) { return 0.5f * (b->lo[axis] + b->hi[axis]); }

typedef struct { uint32_t node, begin, end, depth; } build_task;

/* Bin of a centroid, clamped in float before the cast: boxes of huge
 * finite primitives reach Inf, and (Inf - lo) * 0 is NaN, whose int cast
 * is undefined (found by tools/fuzz/fuzz_api). */
static int bin_of(float centre, float lo, float scale)
{
    float f = (centre - lo) * scale;
    if (!(f > 0)) return 0;
    return f >= (float)BINS ? BINS - 1 : (int)f;
}

/* Binned SAH split of refs[begin,end); returns the split index or begin if
 * a leaf is cheaper.  Reorders refs and their boxes. */
static uint32_t sah_split(rt_scene *s, uint32_t begin, uint32_t end, const bvh_box *bounds)
{
    bvh_box cb, bin_box[BINS], left_box[BINS];
    uint32_t bin_n[BINS], left_n[BINS], i, mid;
    float best = INFINITY, lo, ext, scale;
    int axis, best_axis = -1, best_bin = 0, b;
    box_empty(&cb);
    for (i = begin; i < end; i++) {
        bvh_box c;
        int a;
        for (a = 0; a < 3; a++) c.lo[a] = c.hi[a] = box_centre(&s->build_boxes[i], a);
        box_grow(&cb, &c);
    }
    for (axis = 0; axis < 3; axis++) {
        float right_area = 0;
        uint32_t right_n = 0;
        bvh_box rb;
        lo = cb.lo[axis];
        ext = cb.hi[axis] - lo;
        if (!(ext > 0)) continue;
        scale = BINS / ext;
        for (b = 0; b < BINS; b++) { box_empty(&bin_box[b]); bin_n[b] = 0; }
        for (i = begin; i < end; i++) {
            int k = bin_of(box_centre(&s->build_boxes[i], axis), lo, scale);
            bin_n[k]++;
            box_grow(&bin_box[k], &s->build_boxes[i]);
        }
        box_empty(&left_box[0]);
        {
            bvh_box acc;
            uint32_t n = 0;
            box_empty(&acc);
            for (b = 0; b < BINS - 1; b++) {
                box_grow(&acc, &bin_box[b]);
                n += bin_n[b];
                left_box[b] = acc;
                left_n[b] = n;
            }
        }
        box_empty(&rb);
        for (b = BINS - 1; b > 0; b--) {
            float cost;
            box_grow(&rb, &bin_box[b]);
            right_n += bin_n[b];
            right_area = box_area(&rb);
            if (left_n[b - 1] == 0 || right_n == 0) continue;
            cost = box_area(&left_box[b - 1]) * (float)left_n[b - 1] + right_area * (float)right_n;
            if (cost < best) { best = cost; best_axis = axis; best_bin = b; }
        }
    }
    /* Leaf cost n * area against traversal 1 * area + split cost. */
    if (best_axis < 0) return begin;
    if (end - begin <= LEAF_MAX && best >= box_area(bounds) * (float)(end - begin - 1)) return begin;
    lo = cb.lo[best_axis];
    scale = BINS / (cb.hi[best_axis] - lo);
    mid = begin;
    for (i = begin; i < end; i++) {
        int k = bin_of(box_centre(&s->build_boxes[i], best_axis), lo, scale);
        if (k < best_bin) {
            bvh_box tb = s->build_boxes[i];
            uint32_t tr = s->refs[i];
            s->build_boxes[i] = s->build_boxes[mid]; s->refs[i] = s->refs[mid];
            s->build_boxes[mid] = tb; s->refs[mid] = tr;
            mid++;
        }
    }
    if (mid == begin || mid == end) mid = begin + (end - begin) / 2;
    return mid;
}

static void set_node_box(bvh_node *n, const bvh_box *b)
{
    memcpy(n->lo, b->lo, sizeof n->lo);
    memcpy(n->hi, b->hi, sizeof n->hi);
}

rt_status bvh_build(rt_scene *s)
{
    build_task stack[2 * MAX_TREE_DEPTH + 8];
    int top = 0;
    uint32_t i, n = 0;
    float scale = 0;
    for (i = 0; i < s->used.spheres; i++) {
        s->refs[n] = REF_MAKE(RT_KIND_SPHERE, i);
        sphere_bounds(&s->spheres[i], &s->build_boxes[n++]);
    }
    for (i = 0; i < s->used.triangles; i++) {
        s->refs[n] = REF_MAKE(RT_KIND_TRIANGLE, i);
        triangle_bounds(&s->triangles[i], &s->build_boxes[n++]);
    }
    for (i = 0; i < s->used.polygons; i++) {
        s->refs[n] = REF_MAKE(RT_KIND_POLYGON, i);
        polygon_bounds(&s->polygons[i], s->polygon_vertices, &s->build_boxes[n++]);
    }
    for (i = 0; i < s->used.cones; i++) {
        s->refs[n] = REF_MAKE(RT_KIND_CONE, i);
        cone_bounds(&s->cones[i], &s->build_boxes[n++]);
    }
    s->ref_count = n;
    s->node_count = 0;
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
    s->node_count = 1;
    stack[top].node = 0; stack[top].begin = 0; stack[top].end = n; stack[top].depth = 0; top++;
    while (top > 0) {
        build_task t = stack[--top];
        bvh_node *node = &s->nodes[t.node];
        bvh_box b;
        uint32_t mid;
        box_empty(&b);
        for (i = t.begin; i < t.end; i++) box_grow(&b, &s->build_boxes[i]);
        set_node_box(node, &b);
        mid = (t.end - t.begin <= 1 || t.depth >= MAX_TREE_DEPTH) ? t.begin : sah_split(s, t.begin, t.end, &b);
        if (mid == t.begin) {
            node->index = t.begin;
            node->count = t.end - t.begin;
            continue;
        }
        node->index = s->node_count;
        node->count = 0;
        s->node_count += 2;
        stack[top].node = node->index; stack[top].begin = t.begin; stack[top].end = mid;
        stack[top].depth = t.depth + 1; top++;
        stack[top].node = node->index + 1; stack[top].begin = mid; stack[top].end = t.end;
        stack[top].depth = t.depth + 1; top++;
    }
    return RT_OK;
}

/* min/max as plain compares (minss/maxss), not fminf/fmaxf, which are
 * library calls at -O2.  The running value is always the second operand:
 * a NaN slab distance (origin on a slab plane, zero direction component)
 * then compares false and leaves the running value unchanged, which keeps
 * the box (conservative). */
static inline float mn(float a, float b) { return a < b ? a : b; }
static inline float mx(float a, float b) { return a > b ? a : b; }

/* Slab test; tmax scaled by 1 + 2 gamma(3) so the float box test never
 * misses a box the ray grazes (Ize, "Robust BVH Ray Traversal", JCGT 2013). */
static inline int box_hit(const bvh_node *n, const ray_ctx *r, float tmin, float tmax, float *tnear)
{
    float tx0 = (n->lo[0] - r->o.x) * r->inv.x, tx1 = (n->hi[0] - r->o.x) * r->inv.x;
    float ty0 = (n->lo[1] - r->o.y) * r->inv.y, ty1 = (n->hi[1] - r->o.y) * r->inv.y;
    float tz0 = (n->lo[2] - r->o.z) * r->inv.z, tz1 = (n->hi[2] - r->o.z) * r->inv.z;
    float t0 = mx(mn(tz0, tz1), mx(mn(ty0, ty1), mx(mn(tx0, tx1), tmin)));
    float t1 = mn(mx(tz0, tz1), mn(mx(ty0, ty1), mn(mx(tx0, tx1), tmax)));
    *tnear = t0;
    return t0 <= t1 * 1.00000024f;
}

static inline int prim_hit(const rt_scene *s, uint32_t ref, const ray_ctx *r, float tmin, float tmax,
                           hit_rec *h, uint64_t *tests)
{
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
    case RT_KIND_SPHERE: tests[RT_KIND_SPHERE]++; return sphere_intersect(&s->spheres[i], r, tmin, tmax, h);
    case RT_KIND_TRIANGLE: tests[RT_KIND_TRIANGLE]++; return triangle_intersect(&s->triangles[i], r, tmin, tmax, h);
    case RT_KIND_POLYGON:
        tests[RT_KIND_POLYGON]++;
        return polygon_intersect(&s->polygons[i], s->polygon_vertices, r, tmin, tmax, h);
    case RT_KIND_CONE: tests[RT_KIND_CONE]++; return cone_intersect(&s->cones[i], r, tmin, tmax, h);
    default: return 0;
    }
}

static void flush_counts(rt_stats *st, const uint64_t *tests, uint64_t visits)
{
    int k;
    if (!st) return;
    for (k = 0; k < RT_KIND_COUNT; k++) st->tests[k] += tests[k];
    st->node_visits += visits;
}

int bvh_closest(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h, rt_stats *st)
{
    uint32_t stack[STACK_SIZE];
    float stack_t[STACK_SIZE];
    uint64_t tests[RT_KIND_COUNT] = {0, 0, 0, 0, 0}, visits = 0;
    int top = 0, found = 0;
    uint32_t i, node = 0;
    hit_rec tmp;
    for (i = 0; i < s->used.planes; i++) {
        tests[RT_KIND_PLANE]++;
        if (plane_intersect(&s->planes[i], r, tmin, tmax, &tmp)) {
            tmp.ref = REF_MAKE(RT_KIND_PLANE, i);
            *h = tmp; tmax = tmp.t; found = 1;
        }
    }
    if (s->node_count) {
        float tn;
        visits++;
        if (!box_hit(&s->nodes[0], r, tmin, tmax, &tn)) { flush_counts(st, tests, visits); return found; }
        for (;;) {
            const bvh_node *n = &s->nodes[node];
            if (n->count) {
                for (i = n->index; i < n->index + n->count; i++)
                    if (prim_hit(s, s->refs[i], r, tmin, tmax, &tmp, tests)) {
                        tmp.ref = s->refs[i];
                        *h = tmp; tmax = tmp.t; found = 1;
                    }
            } else {
                float ta, tb;
                int ha, hb;
                visits += 2;
                ha = box_hit(&s->nodes[n->index], r, tmin, tmax, &ta);
                hb = box_hit(&s->nodes[n->index + 1], r, tmin, tmax, &tb);
                if (ha && hb) {
                    if (ta <= tb) { stack_t[top] = tb; stack[top++] = n->index + 1; node = n->index; }
                    else { stack_t[top] = ta; stack[top++] = n->index; node = n->index + 1; }
                    continue;
                }
                if (ha) { node = n->index; continue; }
                if (hb) { node = n->index + 1; continue; }
            }
            /* Pop the nearest waiting node the shrunken interval still
             * reaches; the others cannot hold a closer hit. */
            while (top > 0 && stack_t[top - 1] > tmax) top--;
            if (top == 0) break;
            node = stack[--top];
        }
    }
    flush_counts(st, tests, visits);
    return found;
}

/* Shared any-hit walk.  With trans == NULL: stop at the first hit (opaque
 * occlusion).  Otherwise multiply *trans by the transmittance of each
 * surface crossed, once per crossing, and stop when it reaches zero. */
static int any_walk(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *st, rt_vec3 *trans,
                    uint32_t *blocker)
{
    uint32_t stack[STACK_SIZE];
    uint64_t tests[RT_KIND_COUNT] = {0, 0, 0, 0, 0}, visits = 0;
    int top = 0, blocked = 0;
    uint32_t i, node = 0;
    hit_rec tmp;
    for (i = 0; i < s->used.planes && !blocked; i++) {
        tests[RT_KIND_PLANE]++;
        if (plane_intersect(&s->planes[i], r, tmin, tmax, &tmp)) {
            if (!trans) blocked = 1;
            else {
                *trans = v_mul(*trans, s->materials[s->planes[i].material].transmissive);
                if (v_is_zero(*trans)) blocked = 1;
            }
            if (blocked) *blocker = REF_MAKE(RT_KIND_PLANE, i);
        }
    }
    if (!blocked && s->node_count) {
        float tn;
        visits++;
        if (box_hit(&s->nodes[0], r, tmin, tmax, &tn)) {
            for (;;) {
                const bvh_node *n = &s->nodes[node];
                if (n->count) {
                    for (i = n->index; i < n->index + n->count; i++) {
                        uint32_t ref = s->refs[i], k = REF_INDEX(ref);
                        int crossings;
                        if (!trans) {
                            if (prim_hit(s, ref, r, tmin, tmax, &tmp, tests)) { blocked = 1; *blocker = ref; break; }
                            continue;
                        }
                        switch (REF_KIND(ref)) {
                        case RT_KIND_SPHERE:
                            tests[RT_KIND_SPHERE]++;
                            crossings = sphere_crossings(&s->spheres[k], r, tmin, tmax);
                            break;
                        case RT_KIND_CONE:
                            tests[RT_KIND_CONE]++;
                            crossings = cone_crossings(&s->cones[k], r, tmin, tmax);
                            break;
                        default:
                            crossings = prim_hit(s, ref, r, tmin, tmax, &tmp, tests);
                        }
                        if (crossings) {
                            rt_vec3 kt = s->materials[ref_material(s, ref)].transmissive;
                            *trans = v_mul(*trans, kt);
                            if (crossings == 2) *trans = v_mul(*trans, kt);
                            if (v_is_zero(*trans)) { blocked = 1; *blocker = ref; break; }
                        }
                    }
                    if (blocked) break;
                } else {
                    float ta, tb;
                    int ha, hb;
                    visits += 2;
                    ha = box_hit(&s->nodes[n->index], r, tmin, tmax, &ta);
                    hb = box_hit(&s->nodes[n->index + 1], r, tmin, tmax, &tb);
                    if (ha && hb) {
                        if (ta <= tb) { stack[top++] = n->index + 1; node = n->index; }
                        else { stack[top++] = n->index; node = n->index + 1; }
                        continue;
                    }
                    if (ha) { node = n->index; continue; }
                    if (hb) { node = n->index + 1; continue; }
                }
                if (top == 0) break;
                node = stack[--top];
            }
        }
    }
    flush_counts(st, tests, visits);
    return blocked;
}

int bvh_any(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *st)
{
    uint32_t blocker;
    return any_walk(s, r, tmin, tmax, st, NULL, &blocker);
}

rt_vec3 bvh_transmittance(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *st)
{
    uint32_t blocker;
    return bvh_shadow(s, r, tmin, tmax, 0, NULL, st, &blocker);
}

/* Shadow-ray visibility with a one-entry occluder cache (Haines and
 * Greenberg's light buffer idea, reduced to "the last blocker of this
 * light"): neighbouring shading points are usually blocked by the same
 * primitive, so it is tried before the tree.  The answer is the same with
 * or without the cache; only the work differs. */
rt_vec3 bvh_shadow(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, int opaque_only,
                   uint32_t *cache, rt_stats *st, uint32_t *blocker)
{
    rt_vec3 t = v3(1, 1, 1);
    *blocker = NO_REF;
    if (cache && *cache != NO_REF) {
        uint32_t ref = *cache;
        uint64_t tests[RT_KIND_COUNT] = {0, 0, 0, 0, 0};
        hit_rec tmp;
        int hit, m = ref_material(s, ref);
        if (REF_KIND(ref) == RT_KIND_PLANE) {
            tests[RT_KIND_PLANE]++;
            hit = plane_intersect(&s->planes[REF_INDEX(ref)], r, tmin, tmax, &tmp);
        } else
            hit = prim_hit(s, ref, r, tmin, tmax, &tmp, tests);
        flush_counts(st, tests, 0);
        if (hit && (opaque_only || v_is_zero(s->materials[m].transmissive))) { *blocker = ref; return v3(0, 0, 0); }
    }
    if (any_walk(s, r, tmin, tmax, st, opaque_only ? NULL : &t, blocker)) {
        if (cache) *cache = *blocker;
        return v3(0, 0, 0);
    }
    return t;
}
