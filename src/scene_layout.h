/* scene_layout.h -- struct rt_scene (the layout behind the opaque public
 * handle) and the helpers of the API layer. */
#ifndef WHITTED_SCENE_LAYOUT_H
#define WHITTED_SCENE_LAYOUT_H

#include "mesh.h"
#include "kind_table.h"

#define SCENE_MAGIC 0x57485454u /* "WHTT" */
#define SCENE_ERROR_BYTES 256

/* ---- textures: only scenes of capacity.textures > 0 have these sections */
typedef struct {
    rt_texture t;               /* as added (scale 0 already made 1) */
    size_t row_bytes;           /* stride, or the packed row */
} prim_texture;
/* A material's texture slots (RT_MAP_*; -1 = none) and the strengths of
 * its bump and normal maps. */
typedef struct {
    int32_t tex[RT_MAP_COUNT];
    float bump, normal;
} material_maps;
/* Set in a stored material's flags (never in a caller's: add_material
 * refuses unknown flags) when one of its slots holds a texture. */
#define MAT_MAPPED 0x80000000u

struct rt_scene {
    uint32_t magic;
    int32_t committed;
    rt_capacity cap;
    rt_capacity used;
    int32_t objects;
    rt_vec3 background, ambient;
    float scale;                /* largest |coordinate| + extent, at commit */
    rt_vec3 origin;             /* world position of the coordinates' origin (recentre.c) */
    int32_t recentred;          /* origin is not 0: move rays in and hit points out */
    rt_material *materials;
    rt_light *lights;
    /* One array per kind and pool of kind_table.h, in its order:
     * spheres, planes, triangles, normals (3 per smooth triangle),
     * polygons, polygon_vertices, cones, meshes (mesh.h; all the mesh
     * arrays are empty sections when the capacity has no meshes). */
#define SCENE_KIND_ARRAY(NAME, name, type, array, refs, kernels) type *array;
#define SCENE_POOL_ARRAY(array, type, per) type *array;
    KIND_TABLE(SCENE_KIND_ARRAY, SCENE_POOL_ARRAY)
#undef SCENE_KIND_ARRAY
#undef SCENE_POOL_ARRAY
    prim_instance *instances;
    rt_vec3 *mesh_vertices;
    uint32_t *mesh_indices;     /* 3 per triangle, absolute vertex indices */
    rt_vec3 *mesh_normals;      /* unit */
    float *mesh_uvs;            /* 2 per vertex */
    int32_t *mesh_materials;
    unsigned char *mesh_heap;   /* the meshes' wide nodes and leaf blocks */
    size_t mesh_heap_bytes;
    size_t mesh_heap_used;      /* at commit */
    prim_group *groups;         /* group.c; empty sections without */
    uint32_t *group_members;    /* capacity.groups: mesh indices, then
                                   the groups' trees (group_nodes_of) */
    prim_texture *textures;     /* NULL without capacity.textures */
    material_maps *maps;        /* one per material capacity; NULL without textures */
    bvh_node *nodes;            /* commit scratch: the binary SAH tree */
    wide_node *wide;            /* the traversed NODE_W-wide tree */
    uint32_t *refs;
    bvh_box *build_boxes;       /* commit scratch, one per ref */
    pool_unit *pool;            /* leaf blocks, in the scratch once the build is done */
    prim_sphere *sphere_stage;  /* the spheres and triangles as added (commit scratch,
                                   after the pool's room): what commit builds from; */
    prim_triangle *triangle_stage;  /* NULL once compacted */
    int32_t in_lanes;     /* each sphere and triangle has its block lane (.at) */
    uint32_t pool_cap, pool_used;   /* in units */
    int32_t use_avx2;           /* rti_bvh_uses_avx2() at commit: which traversal runs */
    uint32_t node_count;
    uint32_t wide_count;
    uint32_t ref_count;         /* references leaves list (refs of block leaves are dropped) */
    uint32_t built_refs;        /* references the tree was built over */
    size_t bytes_total;         /* of the block from the scene on; after rt_scene_compact, what is kept */
    size_t base_offset;         /* the scene's bytes from the start of the caller's block (alignment) */
    int32_t compacted;          /* rt_scene_compact ran: no scratch, refs and pool moved down */
    int32_t walk;               /* at commit: bvh_dispatch.c's choice (WALK_*), one read per ray
                                   (in the padding before refs_at: rt_scene keeps its size) */
    size_t refs_at, pool_at;    /* there, from the scene's first byte */
    struct {                    /* rt_scene_savepoint */
        rt_capacity used;
        int32_t objects, set;
        rt_vec3 background, ambient;
    } mark;
    char error[SCENE_ERROR_BYTES];
    uint32_t sphere_ids;        /* at commit: the pool unit of the spheres' sphere_ids (in the
                                   struct's tail padding: rt_scene keeps its size) */
};

/* The block and lane of a sphere's or triangle's record field at (its
 * block's first pool unit << 2 | its lane, bvh_build.c): their only copy
 * once committed. */
static inline const sph4_block *sph4_at(const rt_scene *s, uint32_t at)
{
    return (const sph4_block *)(const void *)&s->pool[at >> 2];
}
static inline const tri4_block *tri4_at(const rt_scene *s, uint32_t at)
{
    return (const tri4_block *)(const void *)&s->pool[at >> 2];
}
static inline int lane_at(uint32_t at) { return (int)(at & 3u); }
/* The spheres' object ids and materials (rti_sphere_ids_pack, sphere4.c):
 * sphere i's object id is object0 + i and its material material0, unless
 * the spheres were not added so: then that field is an array in the pool
 * from unit objects_at (materials_at), NO_REF where the rule holds.  One
 * pool unit, after the blocks. */
typedef struct {
    int32_t object0, material0;
    uint32_t objects_at, materials_at;
} sphere_ids;

/* Sphere i's geometry (c, r, flags) from its block lane: for the ray
 * tests and hit completion, which only run on a committed scene. */
static inline prim_sphere sphere_lane(const rt_scene *s, uint32_t i)
{
    uint32_t at = s->spheres[i].at;
    const sph4_block *b = sph4_at(s, at);
    int l = lane_at(at);
    prim_sphere p;
    p.c = v3(b->c[0][l], b->c[1][l], b->c[2][l]);
    p.r = fabsf(b->r[l]);
    p.flags = b->r[l] < 0 ? SPHERE_INSIDE_ONLY : 0u;
    p.object = p.material = 0;
    return p;
}
/* Sphere i's object id and material once committed (the hits'
 * completion, shadow rays, updates): by the scene's rule or from the
 * pool's arrays (before commit its copy as added has them). */
static inline const sphere_ids *sphere_ids_of(const rt_scene *s)
{
    return (const sphere_ids *)(const void *)&s->pool[s->sphere_ids];
}
static inline int32_t sphere_object_lane(const rt_scene *s, uint32_t i)
{
    const sphere_ids *d = sphere_ids_of(s);
    return d->objects_at == NO_REF ? d->object0 + (int32_t)i : ((const int32_t *)(const void *)&s->pool[d->objects_at])[i];
}
static inline int32_t sphere_material_lane(const rt_scene *s, uint32_t i)
{
    const sphere_ids *d = sphere_ids_of(s);
    return d->materials_at == NO_REF ? d->material0 : ((const int32_t *)(const void *)&s->pool[d->materials_at])[i];
}
/* Triangle i's vertices from its block lane (as sphere_lane), with its
 * normals index. */
static inline prim_triangle triangle_lane(const rt_scene *s, uint32_t i)
{
    const triangle_rec *q = &s->triangles[i];
    prim_triangle t;
    tri4_lane_get(tri4_at(s, q->at), lane_at(q->at), &t);
    t.object = t.material = 0;
    t.normals = q->normals;
    return t;
}
/* The object id and material of primitive i of a kind kept in block
 * lanes: a triangle's record has them; a sphere's copy as added has them
 * until commit, then the scene's rule (sphere_object_lane). */
static inline void sphere_ids_set(const rt_scene *s, uint32_t i, prim_sphere *p)
{
    if (!s->in_lanes) return;
    p->object = sphere_object_lane(s, i);
    p->material = sphere_material_lane(s, i);
}
static inline void triangle_ids_set(const rt_scene *s, uint32_t i, prim_triangle *t)
{
    t->object = s->triangles[i].object;
    t->material = s->triangles[i].material;
}
/* sphere_get, triangle_get: primitive i of a kind kept in block lanes,
 * whole, as its kernels take it: from its lane (NAME_lane) once commit
 * has given it one, before that from the copy it was added as (the
 * kind's stage, whose normals index a triangle's record repeats), with
 * its object and material (NAME_ids_set). */
#define LANE_KIND_GET(type, name, stage)                                      \
    static inline type name##_get(const rt_scene *s, uint32_t i)              \
    {                                                                         \
        type p = s->in_lanes ? name##_lane(s, i) : s->stage[i];               \
        name##_ids_set(s, i, &p);                                             \
        return p;                                                             \
    }
LANE_KIND_GET(prim_sphere, sphere, sphere_stage)
LANE_KIND_GET(prim_triangle, triangle, triangle_stage)
#undef LANE_KIND_GET

/* One lane of an sph4 block from sphere p (index i; NULL: an empty lane,
 * a unit sphere at the origin, which keeps its arithmetic finite). */
static inline void sph4_lane_set(sph4_block *b, int lane, const prim_sphere *p, uint32_t i)
{
    b->c[0][lane] = p ? p->c.x : 0.0f;
    b->c[1][lane] = p ? p->c.y : 0.0f;
    b->c[2][lane] = p ? p->c.z : 0.0f;
    b->r[lane] = p ? (sphere_inside_only(p) ? -p->r : p->r) : 1.0f;
    b->sph[lane] = p ? i : NO_REF;
}

/* The mesh of a hit on a mesh or an instance (of a group: the member
 * the group walk recorded). */
static inline const prim_mesh *hit_mesh(const rt_scene *s, const hit_rec *h)
{
    const prim_instance *in;
    if (REF_KIND(h->ref) != REF_KIND_INSTANCE) return &s->meshes[REF_INDEX(h->ref)];
    in = &s->instances[REF_INDEX(h->ref)];
    return &s->meshes[in->mesh & INSTANCE_GROUP ? h->member : in->mesh];
}
/* Whether an instance has a triangle to hit, and the box (mesh or group
 * space) that its world box is mapped from. */
static inline int instance_valid(const rt_scene *s, const prim_instance *in)
{
    return in->mesh & INSTANCE_GROUP ? s->groups[in->mesh & ~INSTANCE_GROUP].valid != 0 : s->meshes[in->mesh].valid != 0;
}
static inline const bvh_box *instance_local_box(const rt_scene *s, const prim_instance *in)
{
    return in->mesh & INSTANCE_GROUP ? &s->groups[in->mesh & ~INSTANCE_GROUP].box : &s->meshes[in->mesh].box;
}

/* The groups' tree nodes: the section after the members (scene.c lays
 * sections out at 32-byte multiples from a 32-byte aligned base; not a
 * pointer of its own, so a scene without groups keeps its header size). */
static inline wide_node *group_nodes_of(const rt_scene *s)
{
    uintptr_t end = (uintptr_t)(s->group_members + s->cap.group_members);
    return (wide_node *)(void *)(end + (32u - end % 32u) % 32u);
}

/* ---- group.c: the group of object id `object`, or -1; the tree nodes
 * the groups use (for rt_scene_counts) */
int32_t rti_find_group(const rt_scene *s, int32_t object);
size_t rti_group_nodes_used(const rt_scene *s);

/* ---- sphere4.c: once every sphere has its lane (bvh_build.c), the rule
 * of the spheres' object ids and materials, and the arrays in the pool
 * after the blocks for what breaks it (the pool's room has them: scene.c,
 * pool_bytes_needed). */
rt_status rti_sphere_ids_pack(rt_scene *s);

/* ---- scene.c */
rt_status rti_scene_fail(rt_scene *s, rt_status code, const char *fmt, ...);
static inline int scene_valid(const rt_scene *s) { return s && s->magic == SCENE_MAGIC; }
size_t rti_scene_bytes_used(const rt_scene *s);
/* The checks every add makes (scene.c), for the adds in other files. */
rt_status rti_scene_can_add(rt_scene *s, const char *what);
rt_status rti_scene_check_material(rt_scene *s, int32_t m, const char *what);
rt_status rti_scene_full(rt_scene *s, const char *what, const char *field, uint32_t cap);

/* ---- recentre.c: at commit, a scene far from the origin is moved next
 * to it exactly (per axis by a multiple of a power of two above its
 * extent, only where it is 4 or more such steps away); sets origin.  The
 * box it looks at is found in tasks through run. */
void rti_scene_recentre(rt_scene *s, const sah_runner *run);

/* ---- settings.c */
rt_status rti_settings_check(const rt_settings *set, char *msg, size_t msg_size);

#endif
