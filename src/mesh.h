/* mesh.h -- indexed triangle meshes and their own trees (mesh.c,
 * mesh_build.c, mesh_traverse.c).  A mesh is one reference of kind
 * RT_KIND_MESH in the scene's tree; its triangles live in a tree of their
 * own (the bottom level of a two-level hierarchy), so the scene's tree
 * holds one box per mesh and an instance can place the same mesh again. */
#ifndef WHITTED_MESH_H
#define WHITTED_MESH_H

#include "accel.h"

typedef struct {
    bvh_box box;            /* of the triangles that are not degenerate */
    uint32_t first_vertex;  /* into mesh_vertices (and mesh_normals / mesh_uvs
                               at the same offset minus the first's) */
    uint32_t vertex_count;
    uint32_t first_tri;     /* into mesh_indices (triplets, absolute vertex
                               indices) */
    uint32_t tri_count;
    uint32_t valid;         /* triangles in the tree (not degenerate) */
    int32_t normals;        /* first of vertex_count in mesh_normals, -1 = flat */
    int32_t uvs;            /* first of vertex_count in mesh_uvs, -1 = none */
    int32_t materials;      /* first of tri_count in mesh_materials, -1 = one */
    int32_t material, object;
    int32_t hidden;         /* rt_scene_set_mesh_visible(.., 0): only instances show it */
    uint32_t node_at;       /* its wide nodes, in 32-byte units of mesh_heap */
    uint32_t node_count;
    uint32_t block_at;      /* its leaf blocks, in 32-byte units of mesh_heap */
    uint32_t block_count;
} prim_mesh;

/* Another placement of a mesh (instance.c): world = A local + b with A
 * the 3 x 3 part of xf (row-major 3 x 4).  Rays go into the mesh's space
 * by the inverse, hits come back by xf (points, vertices) and by the
 * inverse transpose (normals). */
typedef struct {
    float xf[12];           /* object to world, rows (a00 a01 a02 b0) ... */
    float inv[12];          /* world to object */
    bvh_box box;            /* world box of the mesh's box, padded */
    uint32_t mesh;          /* index into meshes, or INSTANCE_GROUP | index
                               into groups */
    int32_t material;       /* -1: the mesh's own */
    int32_t object;
} prim_instance;
#define INSTANCE_GROUP 0x80000000u

/* A group (group.c): meshes in one space, placed together by instances.
 * Its tree (group_build.c) is made of the scene's wide_node, in
 * group_nodes from node_at on, root first and every node before its
 * children; a slot with count 1 is a member (child = its index into
 * meshes), count 0 a node (child = its index among the group's nodes). */
typedef struct {
    bvh_box box;            /* of the members' boxes, group space */
    uint32_t first;         /* into group_members (mesh indices, as added) */
    uint32_t count;
    uint32_t valid;         /* members with a triangle in their tree */
    uint32_t node_at, node_count;
    int32_t object;
} prim_group;
#define REF_KIND_INSTANCE RT_KIND_COUNT  /* refs of instances (rt_hit.kind says RT_KIND_MESH) */

/* x' = ((a0 x + a1 y) + a2 z) + b: the order of operations of every
 * transform of a point, so a caller can bake the same bits. */
static inline rt_vec3 xf_point(const float *m, rt_vec3 p)
{
    return v3(m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
              m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]);
}
static inline rt_vec3 xf_dir(const float *m, rt_vec3 d)
{
    return v3(m[0] * d.x + m[1] * d.y + m[2] * d.z, m[4] * d.x + m[5] * d.y + m[6] * d.z,
              m[8] * d.x + m[9] * d.y + m[10] * d.z);
}
/* By the transpose of m's 3 x 3 part: normals go by the inverse's. */
static inline rt_vec3 xf_normal(const float *inv, rt_vec3 n)
{
    return v3(inv[0] * n.x + inv[4] * n.y + inv[8] * n.z, inv[1] * n.x + inv[5] * n.y + inv[9] * n.z,
              inv[2] * n.x + inv[6] * n.y + inv[10] * n.z);
}

/* A mesh tree's wide nodes are the scene's wide_node: a slot with count 0
 * is a node (child = its index among the mesh's nodes), else a leaf of
 * `count` triangles in lanes child .. child + count - 1 of the mesh's
 * blocks (lane l is lane l % 4 of block l / 4).  Leaves are packed lane by
 * lane, so a leaf may start inside a block and share it with its
 * neighbours; the test masks the other lanes.  Blocks are tri4_block:
 * the vertices copied, tri[] the mesh-local triangle index (NO_REF on
 * padding lanes). */
#define MESH_UNIT 32u
#define MESH_NODE_UNITS (sizeof(wide_node) / MESH_UNIT)
#define MESH_BLOCK_UNITS (sizeof(tri4_block) / MESH_UNIT)

/* The node budget of a mesh of n triangles: the builder never makes more
 * (it turns a subtree whose share of the budget is used up into one
 * larger leaf), so the block can be sized before the tree exists.  An SAH
 * tree with leaves of up to four needs about n / 25 (measured on the
 * bench meshes), so 1 / 16 rarely binds. */
#define MESH_NODE_RATIO 12u
static inline uint32_t mesh_node_budget(uint32_t n) { return n / MESH_NODE_RATIO + 1u; }
static inline uint32_t mesh_block_need(uint32_t n) { return (n + 3u) / 4u; }

struct rt_scene;
/* ---- mesh.c */
/* The box of the mesh's vertices, or of instance in of it (in world
 * space; in may be NULL). */
void rti_mesh_vertex_bounds(const struct rt_scene *s, const prim_mesh *m, const prim_instance *in, bvh_box *b);
/* 1 if mesh-local triangle t is in the tree (not degenerate). */
int rti_mesh_triangle_valid(const struct rt_scene *s, const prim_mesh *m, uint32_t t);
/* The three vertices of mesh-local triangle t. */
void rti_mesh_triangle(const struct rt_scene *s, const prim_mesh *m, uint32_t t, rt_vec3 v[3]);
int32_t rti_mesh_material(const struct rt_scene *s, const prim_mesh *m, uint32_t t);

/* The block holding lane `lane` of mesh m's leaves. */
static inline const tri4_block *mesh_lane_block(const unsigned char *heap, const prim_mesh *m, uint32_t lane)
{
    return (const tri4_block *)(const void *)(heap + (size_t)m->block_at * MESH_UNIT) + lane / 4;
}

/* ---- mesh_build.c: every mesh's tree, at commit, before the scene's */
/* Through run (may be NULL), as sah_build.c's tasks. */
void rti_mesh_build_all(struct rt_scene *s, const sah_runner *run);

/* ---- mesh_traverse.c (compiled twice like bvh_traverse.c).  r is in
 * the mesh's own space.  Closest: 1 and h (t, u, v, part = the lane of
 * the mesh's blocks that was hit, see mesh_lane_block; ref left to the
 * caller).  Any: 1 if some triangle is hit.  Shadow: the
 * product of the transmittances of every triangle crossed, into *trans;
 * 1 if it reached zero.  tests counts triangle tests, visits nodes. */
int rti_mesh_closest(const struct rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                 hit_rec *h, uint64_t *tests, uint64_t *visits);
int rti_mesh_any(const struct rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
             uint64_t *tests, uint64_t *visits);
int rti_mesh_shadow(const struct rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                rt_vec3 *trans, uint64_t *tests, uint64_t *visits);
/* The scene's tree is one mesh and there are no planes
 * (rti_bvh_one_mesh, bvh_dispatch.c): rti_bvh_closest / rti_bvh_any of
 * that scene, the same hits and counts, without the scene's walk. */
int rti_one_mesh_closest_base(const struct rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h,
                              rt_stats *stats);
int rti_one_mesh_any_base(const struct rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *stats);
int rti_one_mesh_closest_avx2(const struct rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h,
                              rt_stats *stats);
int rti_one_mesh_any_avx2(const struct rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *stats);
/* The same through an instance: the ray taken into the mesh's space
 * (t is the same on both sides: the map is affine); shadow takes the
 * instance's material when it has one. */
int rti_instance_closest_base(const struct rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin,
                          float tmax, hit_rec *h, uint64_t *tests, uint64_t *visits);
int rti_instance_any_base(const struct rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin, float tmax,
                      uint64_t *tests, uint64_t *visits);
int rti_instance_shadow_base(const struct rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin,
                         float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits);
int rti_instance_closest_avx2(const struct rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin,
                          float tmax, hit_rec *h, uint64_t *tests, uint64_t *visits);
int rti_instance_any_avx2(const struct rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin, float tmax,
                      uint64_t *tests, uint64_t *visits);
int rti_instance_shadow_avx2(const struct rt_scene *s, const prim_instance *in, const ray_ctx *r, float tmin,
                         float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits);
/* ---- group_build.c: every group's tree, at commit after the meshes'
 * (build) and at refit after theirs (refit: boxes only, shape kept) */
void rti_group_build_all(struct rt_scene *s);
void rti_group_refit_all(struct rt_scene *s);
/* ---- group_traverse.c (compiled twice): a group's tree and its members'
 * in group space, as the mesh walks above; h->member is the mesh hit.
 * material >= 0 stands for every triangle's own in shadow. */
int rti_group_closest_base(const struct rt_scene *s, const prim_group *g, const ray_ctx *r, float tmin, float tmax,
                           hit_rec *h, uint64_t *tests, uint64_t *visits);
int rti_group_any_base(const struct rt_scene *s, const prim_group *g, const ray_ctx *r, float tmin, float tmax,
                       uint64_t *tests, uint64_t *visits);
int rti_group_shadow_base(const struct rt_scene *s, const prim_group *g, int32_t material, const ray_ctx *r,
                          float tmin, float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits);
int rti_group_closest_avx2(const struct rt_scene *s, const prim_group *g, const ray_ctx *r, float tmin, float tmax,
                           hit_rec *h, uint64_t *tests, uint64_t *visits);
int rti_group_any_avx2(const struct rt_scene *s, const prim_group *g, const ray_ctx *r, float tmin, float tmax,
                       uint64_t *tests, uint64_t *visits);
int rti_group_shadow_avx2(const struct rt_scene *s, const prim_group *g, int32_t material, const ray_ctx *r,
                          float tmin, float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits);

/* ---- mesh_geom.c: instance boxes, at commit and refit, after the
 * meshes' trees */
void rti_instance_bounds_all(struct rt_scene *s);
int rti_mesh_closest_base(const struct rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                      hit_rec *h, uint64_t *tests, uint64_t *visits);
int rti_mesh_any_base(const struct rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                  uint64_t *tests, uint64_t *visits);
int rti_mesh_shadow_base(const struct rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                     rt_vec3 *trans, uint64_t *tests, uint64_t *visits);
int rti_mesh_shadow_as_base(const struct rt_scene *s, const prim_mesh *m, int32_t material, const ray_ctx *r,
                        float tmin, float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits);
int rti_mesh_shadow_as_avx2(const struct rt_scene *s, const prim_mesh *m, int32_t material, const ray_ctx *r,
                        float tmin, float tmax, rt_vec3 *trans, uint64_t *tests, uint64_t *visits);
int rti_mesh_closest_avx2(const struct rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                      hit_rec *h, uint64_t *tests, uint64_t *visits);
int rti_mesh_any_avx2(const struct rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                  uint64_t *tests, uint64_t *visits);
int rti_mesh_shadow_avx2(const struct rt_scene *s, const prim_mesh *m, const ray_ctx *r, float tmin, float tmax,
                     rt_vec3 *trans, uint64_t *tests, uint64_t *visits);

#endif
