/* kind_table.h -- the primitive kinds, one row each.  Everything that is
 * per kind and not the kind's own geometry is generated from this list
 * (an X-macro, like RT_PUBLIC_STRUCTS in whitted.h): the arrays of struct
 * rt_scene, the sections of the caller's block and their sizes
 * (scene.c), the BVH reference counts, the dispatch switches of kind.h,
 * rt_kind_name (kind.c) and the layer of the kind's file
 * (tools/check_layers.sh reads the rows).  Still a tag and a switch, as
 * STYLE.md asks, never a table of function pointers: the switches are
 * written out by the preprocessor.
 *
 *   K(NAME, name, type, array, refs, kernels)
 *     NAME     RT_KIND_<NAME> in whitted.h, a public constant (with the
 *              kind's capacity field and its add call, the part of a kind
 *              that must be in the public header); the rows are in
 *              RT_KIND_* order (kind.c does not compile otherwise)
 *     name     rt_kind_name(), the prefix of its kernels rti_<name>_ and
 *              of its adapters kind_<name>_ (kind.h), and its file
 *              src/<name>.c, in the kind layer unless tools/check_layers.sh
 *              places it elsewhere (mesh.c is the API's)
 *     type     its record (geom.h)
 *     array    the member of struct rt_scene and the field of rt_capacity
 *     refs     BVH references one primitive may take: a cone split in two
 *              at commit takes 2 (bvh_build.c); 0: not in the tree, tested
 *              by every ray (planes; bvh_traverse.c)
 *     kernels  STD: src/<name>.c has the four standard kernels (geom.h),
 *                void rti_<name>_bounds(const type *, bvh_box *);
 *                int  rti_<name>_intersect(const type *, const ray_ctx *, float tmin, float tmax, hit_rec *);
 *                int  rti_<name>_crossings(const type *, const ray_ctx *, float tmin, float tmax);
 *                void rti_<name>_surface(const type *, const hit_rec *, hit_surface *);
 *              (any hit = intersect's answer; crossings 0, 1 or 2) and
 *              kind.h generates its adapters from them;
 *              OWN: kind.h has its adapters kind_<name>_bounds, _intersect,
 *              _crossings, _surface written out (kernels that read the
 *              scene's shared pools, or take other arguments);
 *              OWN_ANY: OWN, and a faster any-hit test for some of its
 *              primitives (kind_<name>_any_applies, kind_<name>_any: stars);
 *              WALK: a tree of its own whose rays bvh_traverse.c hands to
 *              its own walks (meshes, mesh_traverse.c): only _bounds and
 *              _surface
 *   P(array, type, per)
 *     a section of the block holding per elements of type for each count
 *     of capacity field `array`, used by the kind of the row above it;
 *     it sits after that kind's own section, so the rows give the order
 *     of the block's sections exactly.
 *
 * REF_KIND_INSTANCE (mesh.h) is RT_KIND_COUNT: instances are references
 * only (their hits report RT_KIND_MESH), with their own cases in kind.h.
 * A reference keeps its kind in 3 bits (REF_KIND_SHIFT, geom.h): at most
 * 7 rows, the 8th tag being the instances'. */
#ifndef WHITTED_KIND_TABLE_H
#define WHITTED_KIND_TABLE_H

#define KIND_TABLE(K, P)                                      \
    K(SPHERE, sphere, sphere_rec, spheres, 1, OWN)            \
    K(PLANE, plane, prim_plane, planes, 0, OWN)               \
    K(TRIANGLE, triangle, triangle_rec, triangles, 1, OWN)    \
    P(normals, rt_vec3, 3)                                    \
    K(POLYGON, polygon, prim_polygon, polygons, 1, OWN_ANY)   \
    P(polygon_vertices, rt_vec3, 1)                           \
    K(CONE, cone, prim_cone, cones, 2, STD)                   \
    K(MESH, mesh, prim_mesh, meshes, 1, WALK)

/* For lists that want only one of the two kinds of row. */
#define KIND_ROW_NONE(a, b, c, d, e, f)
#define KIND_POOL_NONE(a, b, c)

#endif
