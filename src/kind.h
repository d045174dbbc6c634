/* kind.h -- the one place that dispatches on a primitive's kind: one
 * switch per operation (pbrt-v4's TaggedPointer::Dispatch), each written
 * out by the preprocessor from the rows of kind_table.h.  The
 * acceleration layer (bvh_build.c, bvh_traverse.c) and hit.c reach the
 * kernels of geom.h only through these.  Inline, because the tree walks
 * call them per primitive test and the AVX2 build of bvh_traverse.c
 * compiles them a second time; after inlining each case is the direct
 * call to the kernel that a hand-written switch makes.
 *
 * Each operation calls the kind's adapter kind_<name>_<op>(s, i, ...):
 * generated below for a STD row, written out here for an OWN row (kinds
 * whose kernels read the scene's shared pools, or that are trees of their
 * own).  Adding a kind: docs/architecture.md.  The leaf blocks of four
 * (triangle4.c, sphere4.c) are a shortcut for two kinds, not a kind.  A
 * mesh (RT_KIND_MESH) is a tree of its own: its closest, any and shadow
 * walks are in mesh_traverse.c, compiled per instruction set like
 * bvh_traverse.c, which calls them before it comes here; its bounds are
 * its tree's box (mesh_build.c).  Instances (REF_KIND_INSTANCE) are
 * references only and have their own cases. */
#ifndef WHITTED_KIND_H
#define WHITTED_KIND_H

#include "scene_layout.h"

/* ---- mesh_geom.c: a mesh triangle's surface (mesh.h has the rest),
 * and an instance's (REF_KIND_INSTANCE: refs only, not an RT_KIND_; its
 * hits report RT_KIND_MESH) */
void rti_mesh_surface(const rt_scene *s, const prim_mesh *m, const hit_rec *h, hit_surface *o);
void rti_instance_surface(const rt_scene *s, const prim_instance *in, const hit_rec *h, hit_surface *o);

/* ---- the adapters of the STD rows, from the four standard kernels;
 * the other rows' are written out below. */
#define KIND_ADAPTERS_OWN(name, type, array)
#define KIND_ADAPTERS_OWN_ANY(name, type, array)
#define KIND_ADAPTERS_WALK(name, type, array)
#define KIND_ADAPTERS_STD(name, type, array)                                                            \
    static inline void kind_##name##_bounds(const rt_scene *s, uint32_t i, bvh_box *b)                  \
    {                                                                                                   \
        rti_##name##_bounds(&s->array[i], b);                                                           \
    }                                                                                                   \
    static inline int kind_##name##_intersect(const rt_scene *s, uint32_t i, const ray_ctx *r,          \
                                              float tmin, float tmax, hit_rec *h)                       \
    {                                                                                                   \
        return rti_##name##_intersect(&s->array[i], r, tmin, tmax, h);                                  \
    }                                                                                                   \
    static inline int kind_##name##_crossings(const rt_scene *s, uint32_t i, const ray_ctx *r,          \
                                              float tmin, float tmax)                                   \
    {                                                                                                   \
        return rti_##name##_crossings(&s->array[i], r, tmin, tmax);                                     \
    }                                                                                                   \
    static inline void kind_##name##_surface(const rt_scene *s, uint32_t i, const hit_rec *h,           \
                                             hit_surface *o)                                            \
    {                                                                                                   \
        rti_##name##_surface(&s->array[i], h, o);                                                       \
    }
#define KIND_ADAPTERS(NAME, name, type, array, refs, kernels) KIND_ADAPTERS_##kernels(name, type, array)
KIND_TABLE(KIND_ADAPTERS, KIND_POOL_NONE)
#undef KIND_ADAPTERS

/* ---- the adapters of the OWN, OWN_ANY and WALK rows */
/* Spheres: the four standard kernels on the sphere sphere_get puts
 * together (scene_layout.h); the ray tests and the surface, which run
 * only on committed scenes, take its block lane directly. */
static inline void kind_sphere_bounds(const rt_scene *s, uint32_t i, bvh_box *b)
{
    prim_sphere p = sphere_get(s, i);
    rti_sphere_bounds(&p, b);
}
static inline int kind_sphere_intersect(const rt_scene *s, uint32_t i, const ray_ctx *r, float tmin, float tmax,
                                        hit_rec *h)
{
    prim_sphere p = sphere_lane(s, i);
    return rti_sphere_intersect(&p, r, tmin, tmax, h);
}
static inline int kind_sphere_crossings(const rt_scene *s, uint32_t i, const ray_ctx *r, float tmin, float tmax)
{
    prim_sphere p = sphere_lane(s, i);
    return rti_sphere_crossings(&p, r, tmin, tmax);
}
static inline void kind_sphere_surface(const rt_scene *s, uint32_t i, const hit_rec *h, hit_surface *o)
{
    prim_sphere p = sphere_lane(s, i);
    rti_sphere_surface(&p, h, o);
}

/* Planes are not in the tree (kind_in_tree): no bounds; a ray crosses
 * one once at most. */
static inline void kind_plane_bounds(const rt_scene *s, uint32_t i, bvh_box *b) { (void)s; (void)i; (void)b; }
static inline int kind_plane_intersect(const rt_scene *s, uint32_t i, const ray_ctx *r, float tmin, float tmax,
                                       hit_rec *h)
{
    return rti_plane_intersect(&s->planes[i], r, tmin, tmax, h);
}
static inline int kind_plane_crossings(const rt_scene *s, uint32_t i, const ray_ctx *r, float tmin, float tmax)
{
    hit_rec tmp;
    return rti_plane_intersect(&s->planes[i], r, tmin, tmax, &tmp);
}
static inline void kind_plane_surface(const rt_scene *s, uint32_t i, const hit_rec *h, hit_surface *o)
{
    (void)h;
    rti_plane_surface(&s->planes[i], o);
}

/* Triangles (from their block lanes after commit, triangle_get): smooth ones read the normals pool.  Crossings decide a ray
 * exactly through an edge or vertex they share by the half-open rule
 * (woop_hit_rule, geom.h), so that one of them, not each, counts it. */
static inline void kind_triangle_bounds(const rt_scene *s, uint32_t i, bvh_box *b)
{
    prim_triangle t = triangle_get(s, i);
    rti_triangle_bounds(&t, b);
}
static inline int kind_triangle_intersect(const rt_scene *s, uint32_t i, const ray_ctx *r, float tmin, float tmax,
                                          hit_rec *h)
{
    prim_triangle t = triangle_lane(s, i);
    return rti_triangle_intersect(&t, r, tmin, tmax, h);
}
static inline int kind_triangle_crossings(const rt_scene *s, uint32_t i, const ray_ctx *r, float tmin, float tmax)
{
    hit_rec tmp;
    prim_triangle t = triangle_lane(s, i);
    return rti_triangle_crossing(&t, r, tmin, tmax, &tmp);
}
static inline void kind_triangle_surface(const rt_scene *s, uint32_t i, const hit_rec *h, hit_surface *o)
{
    prim_triangle t = triangle_lane(s, i);
    rti_triangle_surface(&t, s->normals, h, o);
}

/* Polygons kept whole read the vertex pool; a star (star.c) is searched
 * by its own kernels, has an any-hit test that needs no wedge, and
 * decides shared edges by the half-open rule like triangles; the even-odd
 * test of other polygons is not made exact against its neighbours. */
static inline void kind_polygon_bounds(const rt_scene *s, uint32_t i, bvh_box *b)
{
    rti_polygon_bounds(&s->polygons[i], s->polygon_vertices, b);
}
static inline int kind_polygon_intersect(const rt_scene *s, uint32_t i, const ray_ctx *r, float tmin, float tmax,
                                         hit_rec *h)
{
    if (polygon_is_star(&s->polygons[i])) return rti_star_intersect(&s->polygons[i], s->polygon_vertices, r, tmin, tmax, h);
    return rti_polygon_intersect(&s->polygons[i], s->polygon_vertices, r, tmin, tmax, h);
}
static inline int kind_polygon_any_applies(const rt_scene *s, uint32_t i) { return polygon_is_star(&s->polygons[i]); }
static inline int kind_polygon_any(const rt_scene *s, uint32_t i, const ray_ctx *r, float tmin, float tmax)
{
    return rti_star_occludes(&s->polygons[i], s->polygon_vertices, r, tmin, tmax);
}
static inline int kind_polygon_crossings(const rt_scene *s, uint32_t i, const ray_ctx *r, float tmin, float tmax)
{
    hit_rec tmp;
    if (polygon_is_star(&s->polygons[i])) return rti_star_crossing(&s->polygons[i], s->polygon_vertices, r, tmin, tmax, &tmp);
    return rti_polygon_intersect(&s->polygons[i], s->polygon_vertices, r, tmin, tmax, &tmp);
}
static inline void kind_polygon_surface(const rt_scene *s, uint32_t i, const hit_rec *h, hit_surface *o)
{
    if (polygon_is_star(&s->polygons[i])) rti_star_surface(&s->polygons[i], s->polygon_vertices, h, o);
    else rti_polygon_surface(&s->polygons[i], o);
}

/* Meshes: their rays are walked in mesh_traverse.c before bvh_traverse.c
 * comes here, so only the box and the surface are asked of this. */
static inline void kind_mesh_bounds(const rt_scene *s, uint32_t i, bvh_box *b) { *b = s->meshes[i].box; }
static inline void kind_mesh_surface(const rt_scene *s, uint32_t i, const hit_rec *h, hit_surface *o)
{
    rti_mesh_surface(s, &s->meshes[i], h, o);
}

/* ---- the operations: one switch each, a case per row (the ray tests
 * none for a WALK row; the any-hit test its own only for an OWN_ANY row) */
#define KIND_HIT_CASE_STD(x) x
#define KIND_HIT_CASE_OWN(x) x
#define KIND_HIT_CASE_OWN_ANY(x) x
#define KIND_HIT_CASE_WALK(x)
#define KIND_ANY_CASE_STD(x)
#define KIND_ANY_CASE_OWN(x)
#define KIND_ANY_CASE_OWN_ANY(x) x
#define KIND_ANY_CASE_WALK(x)

/* How many of the kind the scene holds. */
static inline uint32_t kind_count(const rt_scene *s, int kind)
{
    switch (kind) {
#define KIND_CASE(NAME, name, type, array, refs, kernels) \
    case RT_KIND_##NAME: return s->used.array;
    KIND_TABLE(KIND_CASE, KIND_POOL_NONE)
#undef KIND_CASE
    default: return 0;
    }
}

/* Whether the kind is bounded and lives in the BVH (planes are tested by
 * every ray, outside it). */
static inline int kind_in_tree(int kind)
{
    switch (kind) {
#define KIND_CASE(NAME, name, type, array, refs, kernels) \
    case RT_KIND_##NAME: return (refs) > 0;
    KIND_TABLE(KIND_CASE, KIND_POOL_NONE)
#undef KIND_CASE
    default: return 0;
    }
}

/* The box of primitive ref (kind_in_tree kinds). */
static inline void kind_bounds(const rt_scene *s, uint32_t ref, bvh_box *b)
{
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
#define KIND_CASE(NAME, name, type, array, refs, kernels) \
    case RT_KIND_##NAME: kind_##name##_bounds(s, i, b); break;
    KIND_TABLE(KIND_CASE, KIND_POOL_NONE)
#undef KIND_CASE
    case REF_KIND_INSTANCE: *b = s->instances[i].box; break;
    default: break;
    }
}

/* Closest hit of ref in (tmin, tmax): 1 and t (u, v, part) in *h. */
static inline int kind_intersect(const rt_scene *s, uint32_t ref, const ray_ctx *r, float tmin, float tmax,
                                 hit_rec *h)
{
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
#define KIND_CASE(NAME, name, type, array, refs, kernels) \
    KIND_HIT_CASE_##kernels(case RT_KIND_##NAME: return kind_##name##_intersect(s, i, r, tmin, tmax, h);)
    KIND_TABLE(KIND_CASE, KIND_POOL_NONE)
#undef KIND_CASE
    default: return 0;
    }
}

/* Any hit of ref in (tmin, tmax): kind_intersect's answer, or for the
 * primitives of an OWN_ANY row that kind_<name>_any_applies to, a faster
 * test that needs no hit record (a star needs no wedge).  The test for
 * those comes first and the closest-hit switch after it, as one would
 * write it by hand: GCC then inlines the walks' callers as before. */
static inline int kind_occludes(const rt_scene *s, uint32_t ref, const ray_ctx *r, float tmin, float tmax)
{
    hit_rec tmp;
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
#define KIND_CASE(NAME, name, type, array, refs, kernels) \
    KIND_ANY_CASE_##kernels(case RT_KIND_##NAME: if (kind_##name##_any_applies(s, i)) return kind_##name##_any(s, i, r, tmin, tmax); break;)
    KIND_TABLE(KIND_CASE, KIND_POOL_NONE)
#undef KIND_CASE
    default: break;
    }
    return kind_intersect(s, ref, r, tmin, tmax, &tmp);
}

/* How often a shadow ray crosses ref's surface in (tmin, tmax): a closed
 * quadric can be crossed twice, anything else once or not at all. */
static inline int kind_crossings(const rt_scene *s, uint32_t ref, const ray_ctx *r, float tmin, float tmax)
{
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
#define KIND_CASE(NAME, name, type, array, refs, kernels) \
    KIND_HIT_CASE_##kernels(case RT_KIND_##NAME: return kind_##name##_crossings(s, i, r, tmin, tmax);)
    KIND_TABLE(KIND_CASE, KIND_POOL_NONE)
#undef KIND_CASE
    default: return 0;
    }
}

/* Each kind's object id and material: its record's, a sphere's by the
 * scene's rule (sphere_object_lane, scene_layout.h).  Only for a committed
 * scene (queries, shading, updates): a sphere's from its lane's side. */
#define KIND_RECORD_IDS(name, array)                                                                  \
    static inline int32_t kind_##name##_object(const rt_scene *s, uint32_t i) { return s->array[i].object; } \
    static inline int32_t kind_##name##_material(const rt_scene *s, uint32_t i) { return s->array[i].material; }
KIND_RECORD_IDS(plane, planes)
KIND_RECORD_IDS(triangle, triangles)
KIND_RECORD_IDS(polygon, polygons)
KIND_RECORD_IDS(cone, cones)
KIND_RECORD_IDS(mesh, meshes)
#undef KIND_RECORD_IDS
static inline int32_t kind_sphere_object(const rt_scene *s, uint32_t i) { return sphere_object_lane(s, i); }
static inline int32_t kind_sphere_material(const rt_scene *s, uint32_t i) { return sphere_material_lane(s, i); }

/* Every record has its material and object id; an instance's material
 * -1 is its mesh's (a mesh's per triangle: rti_mesh_material). */
static inline int32_t kind_material(const rt_scene *s, uint32_t ref)
{
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
#define KIND_CASE(NAME, name, type, array, refs, kernels) \
    case RT_KIND_##NAME: return kind_##name##_material(s, i);
    KIND_TABLE(KIND_CASE, KIND_POOL_NONE)
#undef KIND_CASE
    default: {   /* REF_KIND_INSTANCE; per triangle and member: mesh_geom.c's surface */
        const prim_instance *in = &s->instances[i];
        if (in->material >= 0) return in->material;
        if (in->mesh & INSTANCE_GROUP) return s->meshes[s->group_members[s->groups[in->mesh & ~INSTANCE_GROUP].first]].material;
        return s->meshes[in->mesh].material;
    }
    }
}

static inline int32_t kind_object(const rt_scene *s, uint32_t ref)
{
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
#define KIND_CASE(NAME, name, type, array, refs, kernels) \
    case RT_KIND_##NAME: return kind_##name##_object(s, i);
    KIND_TABLE(KIND_CASE, KIND_POOL_NONE)
#undef KIND_CASE
    default: return s->instances[i].object;   /* REF_KIND_INSTANCE */
    }
}

/* The point on the surface, its normals and material for hit h (o->p =
 * o + t d on entry, everything else 0). */
static inline void kind_surface(const rt_scene *s, const hit_rec *h, hit_surface *o)
{
    uint32_t i = REF_INDEX(h->ref);
    o->material = kind_material(s, h->ref);
    switch (REF_KIND(h->ref)) {
#define KIND_CASE(NAME, name, type, array, refs, kernels) \
    case RT_KIND_##NAME: kind_##name##_surface(s, i, h, o); break;
    KIND_TABLE(KIND_CASE, KIND_POOL_NONE)
#undef KIND_CASE
    default: rti_instance_surface(s, &s->instances[i], h, o); break;   /* REF_KIND_INSTANCE */
    }
}

/* ---- hit.c: the full rt_hit of a hit_rec */
void rti_hit_complete(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out);
int32_t rti_hit_mesh(const rt_scene *s, const hit_rec *h);
/* rti_hit_complete and rt_hit.mesh of a REF_KIND_MESH hit. */
void rti_hit_complete_mesh(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out);

#endif
