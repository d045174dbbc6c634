/* kind.h -- the one place that dispatches on a primitive's kind: one
 * switch per operation (pbrt-v4's TaggedPointer::Dispatch, by hand).
 * The acceleration layer (bvh_build.c, bvh_traverse.c) and hit.c reach
 * the kernels of geom.h only through these.  Inline, because the tree
 * walks call them per primitive test and the AVX2 build of
 * bvh_traverse.c compiles them a second time.
 *
 * Adding a kind: its file (struct and kernel prototypes in geom.h), an
 * RT_KIND_* constant, its section in scene_layout.h and scene.c, a case
 * in each switch below and a row in kind.c.  The leaf blocks of four
 * (triangle4.c, sphere4.c) are a shortcut for two kinds, not a kind.  A
 * mesh (RT_KIND_MESH) is a tree of its own: its closest, any and shadow
 * walks are in mesh_traverse.c, compiled per instruction set like
 * bvh_traverse.c, which calls them before it comes here; its bounds are
 * its tree's box (bvh_build.c). */
#ifndef WHITTED_KIND_H
#define WHITTED_KIND_H

#include "scene_layout.h"

/* ---- mesh_geom.c: a mesh triangle's surface (mesh.h has the rest),
 * and an instance's (REF_KIND_INSTANCE: refs only, not an RT_KIND_; its
 * hits report RT_KIND_MESH) */
void rti_mesh_surface(const rt_scene *s, const prim_mesh *m, const hit_rec *h, hit_surface *o);
void rti_instance_surface(const rt_scene *s, const prim_instance *in, const hit_rec *h, hit_surface *o);

/* How many of the kind the scene holds. */
static inline uint32_t kind_count(const rt_scene *s, int kind)
{
    switch (kind) {
    case RT_KIND_SPHERE: return s->used.spheres;
    case RT_KIND_PLANE: return s->used.planes;
    case RT_KIND_TRIANGLE: return s->used.triangles;
    case RT_KIND_POLYGON: return s->used.polygons;
    case RT_KIND_CONE: return s->used.cones;
    case RT_KIND_MESH: return s->used.meshes;
    default: return 0;
    }
}

/* Whether the kind is bounded and lives in the BVH (planes are tested by
 * every ray, outside it). */
static inline int kind_in_tree(int kind) { return kind != RT_KIND_PLANE; }

/* The box of primitive ref (kind_in_tree kinds). */
static inline void kind_bounds(const rt_scene *s, uint32_t ref, bvh_box *b)
{
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
    case RT_KIND_SPHERE: rti_sphere_bounds(&s->spheres[i], b); break;
    case RT_KIND_TRIANGLE: rti_triangle_bounds(&s->triangles[i], b); break;
    case RT_KIND_POLYGON: rti_polygon_bounds(&s->polygons[i], s->polygon_vertices, b); break;
    case RT_KIND_MESH: *b = s->meshes[i].box; break;
    case REF_KIND_INSTANCE: *b = s->instances[i].box; break;
    default: rti_cone_bounds(&s->cones[i], b); break;
    }
}

/* Closest hit of ref in (tmin, tmax): 1 and t (u, v, part) in *h. */
static inline int kind_intersect(const rt_scene *s, uint32_t ref, const ray_ctx *r, float tmin, float tmax,
                                       hit_rec *h)
{
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
    case RT_KIND_SPHERE: return rti_sphere_intersect(&s->spheres[i], r, tmin, tmax, h);
    case RT_KIND_TRIANGLE: return rti_triangle_intersect(&s->triangles[i], r, tmin, tmax, h);
    case RT_KIND_POLYGON:
        if (polygon_is_star(&s->polygons[i])) return rti_star_intersect(&s->polygons[i], s->polygon_vertices, r, tmin, tmax, h);
        return rti_polygon_intersect(&s->polygons[i], s->polygon_vertices, r, tmin, tmax, h);
    case RT_KIND_CONE: return rti_cone_intersect(&s->cones[i], r, tmin, tmax, h);
    case RT_KIND_PLANE: return rti_plane_intersect(&s->planes[i], r, tmin, tmax, h);
    default: return 0;
    }
}

/* Any hit of ref in (tmin, tmax): kind_intersect's answer, where a kind
 * has a faster test that needs no hit record (a star needs no wedge). */
static inline int kind_occludes(const rt_scene *s, uint32_t ref, const ray_ctx *r, float tmin, float tmax)
{
    hit_rec tmp;
    if (REF_KIND(ref) == RT_KIND_POLYGON && polygon_is_star(&s->polygons[REF_INDEX(ref)]))
        return rti_star_occludes(&s->polygons[REF_INDEX(ref)], s->polygon_vertices, r, tmin, tmax);
    return kind_intersect(s, ref, r, tmin, tmax, &tmp);
}

/* How often a shadow ray crosses ref's surface in (tmin, tmax): a closed
 * quadric can be crossed twice, anything else once or not at all.
 * Triangles and star wedges decide a ray exactly through an edge or
 * vertex they share by the half-open rule (woop_hit_rule, geom.h), so
 * that one of them, not each, counts it; the even-odd polygon test is
 * not made exact against its neighbours. */
static inline int kind_crossings(const rt_scene *s, uint32_t ref, const ray_ctx *r, float tmin, float tmax)
{
    hit_rec tmp;
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
    case RT_KIND_SPHERE: return rti_sphere_crossings(&s->spheres[i], r, tmin, tmax);
    case RT_KIND_CONE: return rti_cone_crossings(&s->cones[i], r, tmin, tmax);
    case RT_KIND_TRIANGLE: return rti_triangle_crossing(&s->triangles[i], r, tmin, tmax, &tmp);
    case RT_KIND_POLYGON:
        if (polygon_is_star(&s->polygons[i])) return rti_star_crossing(&s->polygons[i], s->polygon_vertices, r, tmin, tmax, &tmp);
        return rti_polygon_intersect(&s->polygons[i], s->polygon_vertices, r, tmin, tmax, &tmp);
    default: return kind_intersect(s, ref, r, tmin, tmax, &tmp);
    }
}

static inline int32_t kind_material(const rt_scene *s, uint32_t ref)
{
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
    case RT_KIND_SPHERE: return s->spheres[i].material;
    case RT_KIND_PLANE: return s->planes[i].material;
    case RT_KIND_TRIANGLE: return s->triangles[i].material;
    case RT_KIND_POLYGON: return s->polygons[i].material;
    case RT_KIND_MESH: return s->meshes[i].material;   /* per triangle: rti_mesh_material */
    case REF_KIND_INSTANCE: {    /* per triangle and member: mesh_geom.c's surface */
        const prim_instance *in = &s->instances[i];
        if (in->material >= 0) return in->material;
        if (in->mesh & INSTANCE_GROUP) return s->meshes[s->group_members[s->groups[in->mesh & ~INSTANCE_GROUP].first]].material;
        return s->meshes[in->mesh].material;
    }
    default: return s->cones[i].material;
    }
}

static inline int32_t kind_object(const rt_scene *s, uint32_t ref)
{
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
    case RT_KIND_SPHERE: return s->spheres[i].object;
    case RT_KIND_PLANE: return s->planes[i].object;
    case RT_KIND_TRIANGLE: return s->triangles[i].object;
    case RT_KIND_POLYGON: return s->polygons[i].object;
    case RT_KIND_MESH: return s->meshes[i].object;
    case REF_KIND_INSTANCE: return s->instances[i].object;
    default: return s->cones[i].object;
    }
}

/* The point on the surface, its normals and material for hit h (o->p =
 * o + t d on entry, everything else 0). */
static inline void kind_surface(const rt_scene *s, const hit_rec *h, hit_surface *o)
{
    uint32_t i = REF_INDEX(h->ref);
    o->material = kind_material(s, h->ref);
    switch (REF_KIND(h->ref)) {
    case RT_KIND_SPHERE: rti_sphere_surface(&s->spheres[i], o); break;
    case RT_KIND_PLANE: rti_plane_surface(&s->planes[i], o); break;
    case RT_KIND_TRIANGLE: rti_triangle_surface(&s->triangles[i], s->normals, h, o); break;
    case RT_KIND_POLYGON:
        if (polygon_is_star(&s->polygons[i])) rti_star_surface(&s->polygons[i], s->polygon_vertices, h, o);
        else rti_polygon_surface(&s->polygons[i], o);
        break;
    case RT_KIND_MESH: rti_mesh_surface(s, &s->meshes[i], h, o); break;
    case REF_KIND_INSTANCE: rti_instance_surface(s, &s->instances[i], h, o); break;
    default: rti_cone_surface(&s->cones[i], o); break;
    }
}

/* ---- hit.c: the full rt_hit of a hit_rec */
void rti_hit_complete(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out);
int32_t rti_hit_mesh(const rt_scene *s, const hit_rec *h);

#endif
