/* scene.c -- the scene inside the caller's block: sizing, init, adds.
 * Every add validates everything before it writes anything, so a failed
 * add leaves the scene exactly as it was. */
#include <stddef.h>
#include <string.h>
#include <stdio.h>
#include "scene_layout.h"

/* Sections start on 64-byte boundaries: a 256-byte wide node then spans
 * four cache lines, not five (the meshes' trees at 1e6 triangles traced
 * 6% faster, issue 17). */
#define ALIGN 32u
/* The block's base, and the meshes' heap in it, sit on 64-byte
 * boundaries: a mesh's 256-byte wide node then spans four cache lines,
 * not five (a 1M-triangle mesh traced 6% faster, issue 17).  The other
 * sections keep ALIGN, so scenes without meshes keep their layout. */
#define BASE_ALIGN 64u

/* One section of the block: byte offset and size; computed the same way by
 * rt_scene_bytes and rt_scene_init so they cannot disagree. */
#define LAYOUT_KIND(NAME, name, type, array, refs, kernels) size_t array;
#define LAYOUT_POOL(array, type, per) size_t array;
typedef struct {
    size_t materials, lights;
    KIND_TABLE(LAYOUT_KIND, LAYOUT_POOL)   /* spheres, planes, ... meshes */
    size_t instances, mesh_vertices, mesh_indices, mesh_normals,
           mesh_uvs, mesh_materials, mesh_heap, mesh_heap_bytes,
           groups, group_members, group_nodes,
           textures, maps, wide, refs, nodes, boxes, pool_end, sphere_stage, triangle_stage, scratch_end, end;
} layout;
#undef LAYOUT_KIND
#undef LAYOUT_POOL

static int add_section_aligned(size_t *at, size_t count, size_t elem, size_t *out, size_t align)
{
    size_t a = (*at + align - 1) / align * align;
    if (count != 0 && elem > ((size_t)-1 - a) / count) return 0;
    *out = a;
    *at = a + count * elem;
    return 1;
}

static int add_section(size_t *at, size_t count, size_t elem, size_t *out)
{
    return add_section_aligned(at, count, elem, out, ALIGN);
}

/* BVH references: one per bounded primitive and a second one for each
 * cone commit may split in two (bvh_build.c, cone_refs). */
static uint32_t bvh_refs(const rt_capacity *c)
{
    uint64_t n = c->instances;
#define REFS_OF(NAME, name, type, array, refs, kernels) n += (uint64_t)(refs) * c->array;
    KIND_TABLE(REFS_OF, KIND_POOL_NONE)
#undef REFS_OF
    return n > REF_INDEX_MASK ? 0xffffffffu : (uint32_t)n;
}

/* Wide nodes: bvh_wide_bound of the references is enough, but the block
 * keeps one per primitive where that is more: the offsets between the hot
 * sections matter to the caches, not the block's size (measured:
 * docs/performance-notes.md, "Wide-node capacity"). */
static size_t wide_nodes(const rt_capacity *c, uint32_t refs)
{
    size_t prims = c->instances;
#define PRIMS_OF(NAME, name, type, array, refs, kernels) prims += (size_t)((refs) > 0) * c->array;
    KIND_TABLE(PRIMS_OF, KIND_POOL_NONE)
#undef PRIMS_OF
    size_t bound = bvh_wide_bound(refs), old = prims > 1 ? prims - 1 : prims;
    return old > bound ? old : bound;
}

/* The meshes' trees: each mesh's node budget (mesh.h) and its blocks,
 * lane-packed: sum over meshes of n_m / 16 + 1 nodes and (n_m + 3) / 4
 * blocks is at most n / 16 + meshes and (n + 3 meshes) / 4.  0 if it
 * overflows. */
static size_t mesh_heap_bytes(const rt_capacity *c)
{
    uint64_t nodes = (uint64_t)c->mesh_triangles / MESH_NODE_RATIO + c->meshes;
    uint64_t blocks = ((uint64_t)c->mesh_triangles + 3 * (uint64_t)c->meshes) / 4;
    /* and a unit per mesh: each mesh's nodes start on 64 bytes (mesh_build.c) */
    uint64_t b = nodes * sizeof(wide_node) + blocks * sizeof(tri4_block) + (uint64_t)c->meshes * MESH_UNIT;
    if (!c->meshes) return 0;
    return b / MESH_UNIT > 0xffffffffu || b > (size_t)-1 / 2 ? 0 : (size_t)b;
}

/* The leaf blocks' room (the pool, bvh_build.c) must hold a block lane
 * for every sphere and triangle, their only copy after commit: leaves of
 * c >= 2 of one kind take (c + 3) / 4 <= c / 2 blocks, the others a
 * quarter block each, so floor(N / 2) + 1 blocks of the kind hold N.
 * In bytes (0 if that overflows). */
static int pool_bytes_needed(const rt_capacity *c, size_t *out)
{
    uint64_t b = (c->triangles ? (uint64_t)(c->triangles / 2 + 1) * sizeof(tri4_block) : 0) +
                 (c->spheres ? (uint64_t)(c->spheres / 2 + 1) * sizeof(sph4_block) : 0) +
                 /* the spheres' sphere_ids and the arrays of those not added by its rule */
                 (c->spheres ? (1 + 2 * (((uint64_t)c->spheres + 3) / 4)) * sizeof(pool_unit) : 0);
    *out = (size_t)b;
    return b <= (size_t)-1 / 2;
}
/* A lane is (pool unit << 2 | lane) in 32 bits. */
#define POOL_UNITS_MAX (0xffffffffu >> 2)

#define KIND_SECTION(NAME, name, type, array, refs, kernels) \
    add_section(&at, c->array, sizeof(type), &l->array) &&
#define POOL_SECTION(array, type, per) add_section(&at, c->array, (per) * sizeof(type), &l->array) &&
static int make_layout(const rt_capacity *c, layout *l)
{
    size_t at = (sizeof(rt_scene) + ALIGN - 1) / ALIGN * ALIGN;
    uint32_t refs = bvh_refs(c);
    size_t need;
    if (refs == 0xffffffffu || !pool_bytes_needed(c, &need)) return 0;
    /* A reference holds a primitive's index in REF_INDEX_MASK (planes'
     * too: bvh_traverse.c tests them by reference). */
#define INDEX_TOO_LARGE(NAME, name, type, array, refs, kernels) c->array > REF_INDEX_MASK ||
    if (KIND_TABLE(INDEX_TOO_LARGE, KIND_POOL_NONE)
        c->materials > 0x7fffffffu || c->lights > 0x7fffffffu || c->instances > REF_INDEX_MASK ||
        c->mesh_normals > 0x7fffffffu || c->mesh_uvs > 0x7fffffffu || c->mesh_materials > 0x7fffffffu || c->textures > 0x7fffffffu ||
        c->groups > REF_INDEX_MASK || c->group_members > REF_INDEX_MASK)
        return 0;
#undef INDEX_TOO_LARGE
    l->mesh_heap_bytes = mesh_heap_bytes(c);
    if (c->meshes && !l->mesh_heap_bytes) return 0;
    return add_section(&at, c->materials, sizeof(rt_material), &l->materials) &&
           add_section(&at, c->lights, sizeof(rt_light), &l->lights) &&
           /* each kind's section, and its pools after it (kind_table.h) */
           KIND_TABLE(KIND_SECTION, POOL_SECTION)
           add_section(&at, c->instances, sizeof(prim_instance), &l->instances) &&
           add_section(&at, c->mesh_vertices, sizeof(rt_vec3), &l->mesh_vertices) &&
           add_section(&at, c->mesh_triangles, 3 * sizeof(uint32_t), &l->mesh_indices) &&
           add_section(&at, c->mesh_normals, sizeof(rt_vec3), &l->mesh_normals) &&
           add_section(&at, c->mesh_uvs, 2 * sizeof(float), &l->mesh_uvs) &&
           add_section(&at, c->mesh_materials, sizeof(int32_t), &l->mesh_materials) &&
           add_section_aligned(&at, l->mesh_heap_bytes, 1, &l->mesh_heap, l->mesh_heap_bytes ? BASE_ALIGN : ALIGN) &&
           /* Groups (group.c): a tree node per member, more than
            * group_build.c needs (its commit scratch lives in the rest),
            * right after the members (group_nodes_of, scene_layout.h). */
           add_section(&at, c->groups, sizeof(prim_group), &l->groups) &&
           add_section(&at, c->group_members, sizeof(uint32_t), &l->group_members) &&
           add_section(&at, c->group_members, sizeof(wide_node), &l->group_nodes) &&
           /* Textures and the material slots only where textures can be
            * added: other scenes keep their layout to the byte. */
           add_section(&at, c->textures, sizeof(prim_texture), &l->textures) &&
           add_section(&at, c->textures ? c->materials : 0, sizeof(material_maps), &l->maps) &&
           add_section(&at, wide_nodes(c, refs), sizeof(wide_node), &l->wide) &&
           add_section(&at, refs, sizeof(uint32_t), &l->refs) &&
           /* Commit scratch last: the binary tree and the build boxes,
            * dead once the wide tree exists, then hold the triangle
            * and sphere leaf blocks (as many as fit; other leaves keep
            * refs), so the blocks cost the caller no extra bytes. */
           add_section(&at, refs ? 2 * (size_t)refs - 1 : 0, sizeof(bvh_node), &l->nodes) &&
           add_section(&at, refs, sizeof(bvh_box), &l->boxes) &&
           /* ... and as much more as the blocks can need (the spheres'
            * copies come next and must stay whole while they are made) */
           (at = at - l->nodes >= need ? at : l->nodes + need, l->pool_end = at, 1) &&
           (!(c->spheres | c->triangles) || (l->pool_end - l->nodes) / sizeof(pool_unit) <= POOL_UNITS_MAX) &&
           add_section(&at, c->spheres, sizeof(prim_sphere), &l->sphere_stage) &&
           add_section(&at, c->triangles, sizeof(prim_triangle), &l->triangle_stage) &&
           (l->scratch_end = at, 1) &&
           add_section(&at, 1, BASE_ALIGN, &l->end) &&
           /* end is past the slack: aligning mem may use up to BASE_ALIGN - 1
            * bytes before the first section. */
           (l->end = at, 1);
}
#undef KIND_SECTION
#undef POOL_SECTION

size_t rt_scene_bytes(const rt_capacity *cap)
{
    layout l;
    if (!cap || !make_layout(cap, &l)) return 0;
    return l.end;
}

/* Every section pointer from the layout (rt_scene_init, rt_scene_relocate);
 * 0 if the groups' nodes are not where the layout says (cannot happen). */
static int set_sections(rt_scene *s, unsigned char *base, const layout *l)
{
    const rt_capacity *cap = &s->cap;
    s->materials = (rt_material *)(void *)(base + l->materials);
    s->lights = (rt_light *)(void *)(base + l->lights);
#define KIND_AT(NAME, name, type, array, refs, kernels) s->array = (type *)(void *)(base + l->array);
#define POOL_AT(array, type, per) s->array = (type *)(void *)(base + l->array);
    KIND_TABLE(KIND_AT, POOL_AT)
#undef KIND_AT
#undef POOL_AT
    s->instances = (prim_instance *)(void *)(base + l->instances);
    s->mesh_vertices = (rt_vec3 *)(void *)(base + l->mesh_vertices);
    s->mesh_indices = (uint32_t *)(void *)(base + l->mesh_indices);
    s->mesh_normals = (rt_vec3 *)(void *)(base + l->mesh_normals);
    s->mesh_uvs = (float *)(void *)(base + l->mesh_uvs);
    s->mesh_materials = (int32_t *)(void *)(base + l->mesh_materials);
    s->mesh_heap = base + l->mesh_heap;
    s->mesh_heap_bytes = l->mesh_heap_bytes;
    s->groups = (prim_group *)(void *)(base + l->groups);
    s->group_members = (uint32_t *)(void *)(base + l->group_members);
    s->textures = cap->textures ? (prim_texture *)(void *)(base + l->textures) : NULL;
    s->maps = cap->textures ? (material_maps *)(void *)(base + l->maps) : NULL;
    s->nodes = (bvh_node *)(void *)(base + l->nodes);
    s->wide = (wide_node *)(void *)(base + l->wide);
    s->refs = (uint32_t *)(void *)(base + l->refs);
    s->build_boxes = (bvh_box *)(void *)(base + l->boxes);
    s->pool = (pool_unit *)(void *)(base + l->nodes);
    s->sphere_stage = (prim_sphere *)(void *)(base + l->sphere_stage);
    s->triangle_stage = (prim_triangle *)(void *)(base + l->triangle_stage);
    return group_nodes_of(s) == (wide_node *)(void *)(base + l->group_nodes);
}

rt_status rt_scene_init_abi(void *mem, size_t bytes, const rt_capacity *cap,
                            uint32_t abi_check, rt_scene **out)
{
    layout l;
    unsigned char *base;
    rt_scene *s;
    if (!out) return RT_ERR_INVALID_ARG;
    *out = NULL;
    if (abi_check != rt_abi_check()) return RT_ERR_ABI;
    if (!mem || !cap) return RT_ERR_INVALID_ARG;
    if (!make_layout(cap, &l)) return RT_ERR_RANGE;
    if (bytes < l.end) return RT_ERR_NO_MEMORY;
    base = (unsigned char *)mem + (BASE_ALIGN - (uintptr_t)mem % BASE_ALIGN) % BASE_ALIGN;
    s = (rt_scene *)(void *)base;
    memset(s, 0, sizeof *s);
    s->magic = SCENE_MAGIC;
    s->cap = *cap;
    s->ambient = v3(0.1f, 0.1f, 0.1f);
    s->base_offset = (size_t)(base - (unsigned char *)mem);
    if (!set_sections(s, base, &l)) return RT_ERR_RANGE;   /* cannot happen */
    s->pool_cap = (uint32_t)((l.pool_end - l.nodes) / sizeof(pool_unit) < 0xffffffffu
                             ? (l.pool_end - l.nodes) / sizeof(pool_unit) : 0xffffffffu);
    s->bytes_total = l.end;
    *out = s;
    return RT_OK;
}

static size_t align_up(size_t n) { return (n + ALIGN - 1) / ALIGN * ALIGN; }

rt_status rt_scene_compact(rt_scene *s, size_t *bytes)
{
    unsigned char *base = (unsigned char *)s;
    if (!scene_valid(s)) return RT_ERR_INVALID_ARG;
    if (s->committed != 1)
        return rti_scene_fail(s, RT_ERR_NOT_COMMITTED, "compact: %s", s->committed
                              ? "the scene has updates: rt_scene_refit or rt_scene_commit first"
                              : "commit the scene first");
    if (!s->compacted) {
        /* After the wide nodes in use, down over their unused room: the
         * references, then the leaf blocks from the dead scratch. */
        size_t refs_at = align_up((size_t)((unsigned char *)(s->wide + s->wide_count) - base));
        size_t pool_at = align_up(refs_at + (size_t)s->ref_count * sizeof(uint32_t));
        memmove(base + refs_at, s->refs, (size_t)s->ref_count * sizeof(uint32_t));
        memmove(base + pool_at, s->pool, (size_t)s->pool_used * sizeof(pool_unit));
        s->refs = (uint32_t *)(void *)(base + refs_at);
        s->pool = (pool_unit *)(void *)(base + pool_at);
        s->refs_at = refs_at;
        s->pool_at = pool_at;
        s->nodes = NULL;
        s->build_boxes = NULL;
        s->sphere_stage = NULL;     /* the blocks hold the spheres and triangles */
        s->triangle_stage = NULL;
        s->pool_cap = s->pool_used;
        s->bytes_total = align_up(pool_at + (size_t)s->pool_used * sizeof(pool_unit));
        s->compacted = 1;
        /* The alignment slack before the scene: zero, so that
         * rt_scene_relocate finds the scene's first bytes past it. */
        memset(base - s->base_offset, 0, s->base_offset);
    }
    if (bytes) *bytes = s->base_offset + s->bytes_total + BASE_ALIGN;
    return RT_OK;
}

rt_status rt_scene_relocate(void *mem, rt_scene **out)
{
    unsigned char *m = (unsigned char *)mem, *base;
    size_t k, total, offset;
    int32_t compacted;
    uint32_t magic = 0;
    rt_scene *s;
    layout l;
    if (!out) return RT_ERR_INVALID_ARG;
    *out = NULL;
    if (!m) return RT_ERR_INVALID_ARG;
    for (k = 0; k < BASE_ALIGN; k++) {
        memcpy(&magic, m + k, sizeof magic);
        if (magic == SCENE_MAGIC) break;
    }
    if (k == BASE_ALIGN) return RT_ERR_INVALID_ARG;
    /* Read where it landed (maybe not aligned), then moved to the aligned
     * place the block's BASE_ALIGN bytes of slack leave room for. */
    memcpy(&compacted, m + k + offsetof(rt_scene, compacted), sizeof compacted);
    memcpy(&offset, m + k + offsetof(rt_scene, base_offset), sizeof offset);
    memcpy(&total, m + k + offsetof(rt_scene, bytes_total), sizeof total);
    if (compacted != 1 || offset != k) return RT_ERR_INVALID_ARG;
    base = m + (BASE_ALIGN - (uintptr_t)m % BASE_ALIGN) % BASE_ALIGN;
    if (base != m + k) memmove(base, m + k, total);
    s = (rt_scene *)(void *)base;
    if (!make_layout(&s->cap, &l) || !set_sections(s, base, &l)) return RT_ERR_RANGE;   /* cannot happen */
    s->refs = (uint32_t *)(void *)(base + s->refs_at);
    s->pool = (pool_unit *)(void *)(base + s->pool_at);
    s->nodes = NULL;
    s->build_boxes = NULL;
    s->sphere_stage = NULL;
    s->triangle_stage = NULL;
    s->base_offset = (size_t)(base - m);
    memset(m, 0, s->base_offset);
    *out = s;
    return RT_OK;
}

rt_status rti_scene_fail(rt_scene *s, rt_status code, const char *fmt, ...)
{
    va_list ap;
    if (!scene_valid(s)) return code;
    va_start(ap, fmt);
    vsnprintf(s->error, sizeof s->error, fmt, ap);
    va_end(ap);
    return code;
}

const char *rt_scene_last_error(const rt_scene *s)
{
    if (!scene_valid(s)) return "not a scene";
    return s->error;
}

rt_status rt_scene_set_error(rt_scene *s, rt_status code, const char *message)
{
    return rti_scene_fail(s, code, "%s", message ? message : "");
}

rt_status rt_scene_savepoint(rt_scene *s)
{
    if (!scene_valid(s)) return RT_ERR_INVALID_ARG;
    if (s->committed) return rti_scene_fail(s, RT_ERR_COMMITTED, "savepoint: scene is committed");
    s->mark.used = s->used;
    s->mark.objects = s->objects;
    s->mark.background = s->background;
    s->mark.ambient = s->ambient;
    s->mark.set = 1;
    return RT_OK;
}

rt_status rt_scene_rollback(rt_scene *s)
{
    if (!scene_valid(s)) return RT_ERR_INVALID_ARG;
    if (s->committed) return rti_scene_fail(s, RT_ERR_COMMITTED, "rollback: scene is committed");
    if (!s->mark.set) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "rollback: no savepoint");
    s->used = s->mark.used;
    s->objects = s->mark.objects;
    s->background = s->mark.background;
    s->ambient = s->mark.ambient;
    return RT_OK;
}

/* Checks shared by every add; a message and a status, or RT_OK. */
static rt_status can_add(rt_scene *s, const char *what)
{
    if (!scene_valid(s)) return RT_ERR_INVALID_ARG;
    if (s->committed)
        return rti_scene_fail(s, RT_ERR_COMMITTED, "%s: scene is committed; add before rt_scene_commit", what);
    if (s->objects == 0x7fffffff) return rti_scene_fail(s, RT_ERR_RANGE, "%s: too many objects", what);
    return RT_OK;
}

static rt_status check_material(rt_scene *s, int32_t m, const char *what)
{
    if (m < 0 || (uint32_t)m >= s->used.materials)
        return rti_scene_fail(s, RT_ERR_BAD_ID, "%s: material %d does not exist (%u materials)", what,
                          (int)m, (unsigned)s->used.materials);
    return RT_OK;
}

static rt_status full(rt_scene *s, const char *what, const char *field, uint32_t cap)
{
    return rti_scene_fail(s, RT_ERR_NO_MEMORY, "%s: capacity of %u %s is used up", what, (unsigned)cap, field);
}

static int nonneg3(rt_vec3 a) { return v_finite(a) && a.x >= 0 && a.y >= 0 && a.z >= 0; }

rt_status rt_scene_set_background(rt_scene *s, rt_vec3 c)
{
    if (!scene_valid(s)) return RT_ERR_INVALID_ARG;
    if (!nonneg3(c)) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "background: colour must be finite and >= 0");
    s->background = c;
    return RT_OK;
}

rt_status rt_scene_set_ambient(rt_scene *s, rt_vec3 c)
{
    if (!scene_valid(s)) return RT_ERR_INVALID_ARG;
    if (!nonneg3(c)) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "ambient: colour must be finite and >= 0");
    s->ambient = c;
    return RT_OK;
}

void rt_material_default(rt_material *m)
{
    if (!m) return;
    memset(m, 0, sizeof *m);
    m->ambient = v3(0.8f, 0.8f, 0.8f);
    m->diffuse = v3(0.8f, 0.8f, 0.8f);
    m->shininess = 1.0f;
    m->ior = 1.0f;
}

static rt_status material_check(rt_scene *s, const rt_material *m)
{
    if (!m) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "material: NULL");
    if (!nonneg3(m->ambient) || !nonneg3(m->diffuse) || !nonneg3(m->specular) ||
        !nonneg3(m->reflective) || !nonneg3(m->transmissive) || !nonneg3(m->absorption))
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "material: colours and weights must be finite and >= 0");
    if (!isfinite(m->shininess) || m->shininess < 0)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "material: shininess must be finite and >= 0");
    if (!isfinite(m->gloss_reflect) || m->gloss_reflect < 0 || !isfinite(m->gloss_refract) || m->gloss_refract < 0)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "material: gloss_reflect and gloss_refract must be finite and >= 0 (0 = sharp)");
    if (!isfinite(m->ior) || (m->ior <= 0 && !v_is_zero(m->transmissive)))
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "material: ior must be > 0 when transmissive");
    if (m->flags & ~(uint32_t)RT_MAT_FRESNEL)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "material: unknown flags 0x%x", (unsigned)m->flags);
    return RT_OK;
}

rt_status rt_scene_set_material(rt_scene *s, int32_t id, const rt_material *m)
{
    rt_status st;
    uint32_t mapped;
    if (!scene_valid(s)) return RT_ERR_INVALID_ARG;
    if (s->committed) return rti_scene_fail(s, RT_ERR_COMMITTED, "material: scene is committed; set before rt_scene_commit");
    if (id < 0 || (uint32_t)id >= s->used.materials)
        return rti_scene_fail(s, RT_ERR_BAD_ID, "material: material %d does not exist (%u materials)", (int)id,
                          (unsigned)s->used.materials);
    if ((st = material_check(s, m))) return st;
    mapped = s->materials[id].flags & MAT_MAPPED;   /* its maps stay */
    s->materials[id] = *m;
    s->materials[id].flags |= mapped;
    if (s->materials[id].ior <= 0) s->materials[id].ior = 1.0f;
    return RT_OK;
}

int32_t rt_scene_add_material(rt_scene *s, const rt_material *m)
{
    rt_status st = can_add(s, "material");
    if (st || (st = material_check(s, m))) return st;
    if (s->used.materials >= s->cap.materials) return full(s, "material", "materials", s->cap.materials);
    s->materials[s->used.materials] = *m;
    if (s->materials[s->used.materials].ior <= 0) s->materials[s->used.materials].ior = 1.0f;
    if (s->maps) {
        material_maps *mm = &s->maps[s->used.materials];
        int k;
        for (k = 0; k < RT_MAP_COUNT; k++) mm->tex[k] = -1;
        mm->bump = mm->normal = 0;
    }
    return (int32_t)s->used.materials++;
}

int32_t rt_scene_add_sphere(rt_scene *s, rt_vec3 c, float r, int32_t material, int32_t inside)
{
    prim_sphere *p;
    sphere_rec *q;
    rt_status e = can_add(s, "sphere");
    if (e || (e = check_material(s, material, "sphere"))) return e;
    if (!v_finite(c) || !isfinite(r) || r <= 0)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "sphere: centre must be finite and radius > 0 (got %g)", (double)r);
    if (s->used.spheres >= s->cap.spheres) return full(s, "sphere", "spheres", s->cap.spheres);
    p = &s->sphere_stage[s->used.spheres];
    q = &s->spheres[s->used.spheres++];
    p->c = c; p->r = r; p->material = material; p->flags = inside ? SPHERE_INSIDE_ONLY : 0u;
    p->object = s->objects;
    q->at = NO_REF;
    return s->objects++;
}

int32_t rt_scene_add_plane(rt_scene *s, rt_vec3 point, rt_vec3 n, int32_t material)
{
    prim_plane *p;
    rt_status e = can_add(s, "plane");
    if (e || (e = check_material(s, material, "plane"))) return e;
    if (!v_finite(point) || !v_finite(n) || v_len(n) == 0 || !isfinite(v_len(n)))
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "plane: point and normal must be finite, normal non-zero");
    if (s->used.planes >= s->cap.planes) return full(s, "plane", "planes", s->cap.planes);
    p = &s->planes[s->used.planes++];
    p->n = v_norm(n); p->d = v_dot(p->n, point); p->material = material;
    p->object = s->objects;
    return s->objects++;
}

/* Validates and stores one triangle under an existing object id. */
static rt_status put_triangle(rt_scene *s, rt_vec3 a, rt_vec3 b, rt_vec3 c, const rt_vec3 *nrm,
                              int32_t material, int32_t object)
{
    prim_triangle *t = &s->triangle_stage[s->used.triangles];
    triangle_rec *q = &s->triangles[s->used.triangles++];
    t->v0 = a; t->v1 = b; t->v2 = c;
    t->material = material; t->object = object; t->normals = -1;
    if (nrm) {
        rt_vec3 *dst = &s->normals[3 * (size_t)s->used.normals];
        dst[0] = v_norm(nrm[0]); dst[1] = v_norm(nrm[1]); dst[2] = v_norm(nrm[2]);
        t->normals = (int32_t)s->used.normals++;
    }
    q->object = object; q->material = material; q->normals = t->normals; q->at = NO_REF;
    return RT_OK;
}

static int32_t add_triangle(rt_scene *s, const rt_vec3 v[3], const rt_vec3 *normals, int32_t material,
                            int32_t object)
{
    rt_status e = can_add(s, "triangle");
    if (e || (e = check_material(s, material, "triangle"))) return e;
    if (!v) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "triangle: NULL vertices");
    if (!v_finite(v[0]) || !v_finite(v[1]) || !v_finite(v[2]))
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "triangle: vertices must be finite");
    if (v_len(v_cross(v_sub(v[1], v[0]), v_sub(v[2], v[0]))) == 0)
        return rti_scene_fail(s, RT_ERR_DEGENERATE, "triangle: zero area");
    if (normals) {
        int i;
        for (i = 0; i < 3; i++)
            if (!v_finite(normals[i]) || v_len(normals[i]) == 0 || !isfinite(v_len(normals[i])))
                return rti_scene_fail(s, RT_ERR_INVALID_ARG, "triangle: vertex normal %d must be finite and non-zero", i);
        if (s->used.normals >= s->cap.normals) return full(s, "triangle", "normals", s->cap.normals);
    }
    if (s->used.triangles >= s->cap.triangles) return full(s, "triangle", "triangles", s->cap.triangles);
    put_triangle(s, v[0], v[1], v[2], normals, material, object < 0 ? s->objects : object);
    return object < 0 ? s->objects++ : object;
}

int32_t rt_scene_add_triangle(rt_scene *s, const rt_vec3 v[3], const rt_vec3 *normals, int32_t material)
{
    return add_triangle(s, v, normals, material, -1);
}

int32_t rt_scene_add_triangle_to(rt_scene *s, int32_t object, const rt_vec3 v[3], const rt_vec3 *normals,
                                 int32_t material)
{
    if (scene_valid(s) && (object < 0 || object != s->objects - 1))
        return rti_scene_fail(s, RT_ERR_BAD_ID, "triangle: object %d is not the last one added (%d objects)",
                          (int)object, (int)s->objects);
    return add_triangle(s, v, normals, material, object);
}

/* The polygon decision, written once: what rt_scene_add_polygon stores
 * and rt_polygon_capacity counts.  A star (one primitive, star.c); a
 * star-shaped polygon that winds twice round its centre, as its fan of n
 * triangles; a simple one by ear clipping; anything else kept whole and
 * tested point-in-polygon (polygon.c).  s may be NULL (no message). */
enum { PLAN_STAR, PLAN_FAN, PLAN_EARS, PLAN_WHOLE };
typedef struct {
    int how;
    rt_vec3 nn, centre;     /* unit normal; star and fan centre */
    uint32_t half;          /* star */
    int32_t ntri;           /* ears */
} polygon_plan;

static rt_status plan_polygon(rt_scene *s, const rt_vec3 *v, int32_t n, uint16_t *tri, polygon_plan *p)
{
    float area2;
    int32_t i;
    if (!v || n < 3) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "polygon: needs at least 3 vertices, got %d", (int)n);
    for (i = 0; i < n; i++)
        if (!v_finite(v[i])) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "polygon: vertex %d is not finite", (int)i);
    p->nn = rti_polygon_newell(v, n);
    area2 = v_len(p->nn);
    if (!(area2 > 0) || !isfinite(area2)) return rti_scene_fail(s, RT_ERR_DEGENERATE, "polygon: zero area");
    p->nn = v_scale(p->nn, 1.0f / area2);
    if (WHITTED_STAR_POLYGONS && rti_star_setup(v, n, p->nn, &p->centre, &p->half)) { p->how = PLAN_STAR; return RT_OK; }
    /* Star-shaped but not one fan (it winds twice round the centre): the
     * fan as triangles. */
    if (n >= STAR_MIN_VERTICES && rti_polygon_star_centre(v, n, p->nn, &p->centre)) { p->how = PLAN_FAN; return RT_OK; }
    p->ntri = n <= POLYGON_EAR_MAX ? rti_polygon_triangulate(v, n, p->nn, tri) : -1;
    if (p->ntri == 0) return rti_scene_fail(s, RT_ERR_DEGENERATE, "polygon: zero area");
    p->how = p->ntri > 0 ? PLAN_EARS : PLAN_WHOLE;
    return RT_OK;
}

rt_status rt_polygon_capacity(const rt_vec3 *v, int32_t n, rt_capacity *cap)
{
    uint16_t tri[3 * POLYGON_EAR_MAX];
    polygon_plan p;
    rt_status e;
    if (!cap || n < 3) return RT_ERR_INVALID_ARG;
    if (!v) {
        /* Any of the plans fits: n triangles (fan), or a polygon and
         * STAR_POOL(n) pool entries (star; the even-odd test takes n). */
        cap->triangles += (uint32_t)n;
        cap->polygons++;
        cap->polygon_vertices += STAR_POOL(n);
        return RT_OK;
    }
    if ((e = plan_polygon(NULL, v, n, tri, &p))) return e;
    switch (p.how) {
    case PLAN_STAR: cap->polygons++; cap->polygon_vertices += STAR_POOL(n); break;
    case PLAN_FAN: cap->triangles += (uint32_t)n; break;
    case PLAN_EARS: cap->triangles += (uint32_t)p.ntri; break;
    default: cap->polygons++; cap->polygon_vertices += (uint32_t)n; break;
    }
    return RT_OK;
}

rt_vec3 *rt_scene_polygon_buffer(rt_scene *s, int32_t n)
{
    if (can_add(s, "polygon")) return NULL;
    if (n < 0 || s->cap.polygon_vertices - s->used.polygon_vertices < (uint32_t)n) {
        full(s, "polygon", "polygon vertices", s->cap.polygon_vertices);
        return NULL;
    }
    return &s->polygon_vertices[s->used.polygon_vertices];
}

int32_t rt_scene_add_polygon(rt_scene *s, const rt_vec3 *v, int32_t n, int32_t material)
{
    uint16_t tri[3 * POLYGON_EAR_MAX];
    polygon_plan plan;
    rt_vec3 nn;
    int32_t i;
    rt_status e = can_add(s, "polygon");
    if (e || (e = check_material(s, material, "polygon"))) return e;
    if ((e = plan_polygon(s, v, n, tri, &plan))) return e;
    nn = plan.nn;
    if (plan.how == PLAN_STAR) {
        /* One primitive for the whole fan (star.c): the centre, then the
         * vertices, in the pool. */
        prim_polygon *p;
        rt_vec3 centre = plan.centre;
        if (s->used.polygons >= s->cap.polygons) return full(s, "polygon", "polygons", s->cap.polygons);
        if (s->cap.polygon_vertices - s->used.polygon_vertices < STAR_POOL(n))
            return full(s, "polygon", "polygon vertices", s->cap.polygon_vertices);
        p = &s->polygons[s->used.polygons++];
        p->n = nn; p->d = v_dot(nn, v[0]);
        p->first = s->used.polygon_vertices; p->count = (uint32_t)n;
        p->axis = rti_polygon_drop_axis(nn);
        p->half = plan.half;
        rti_star_tolerances(p, v, centre);
        p->material = material; p->object = s->objects;
        memmove(&s->polygon_vertices[p->first + 1], v, (size_t)n * sizeof *v); /* v may be the pool tail */
        s->polygon_vertices[p->first] = centre;
        for (i = 0; i < n; i++) {
            prim_triangle t;
            t.v0 = centre;
            t.v1 = s->polygon_vertices[p->first + 1 + (uint32_t)i];
            t.v2 = s->polygon_vertices[p->first + 1 + (uint32_t)((i + 1) % n)];
            s->polygon_vertices[p->first + 1 + (uint32_t)n + (uint32_t)i] = rti_triangle_geom_normal(&t);
        }
        s->used.polygon_vertices += STAR_POOL(n);
        return s->objects++;
    }
    if (plan.how == PLAN_FAN) {
        if (s->cap.triangles - s->used.triangles < (uint32_t)n)
            return full(s, "polygon", "triangles", s->cap.triangles);
        for (i = 0; i < n; i++) put_triangle(s, plan.centre, v[i], v[(i + 1) % n], NULL, material, s->objects);
        return s->objects++;
    }
    if (plan.how == PLAN_EARS) {
        /* A simple polygon becomes triangles: the watertight triangle test
         * is crack-free, and the BVH culls small triangles where the
         * point-in-polygon loop would walk every edge. */
        if (s->cap.triangles - s->used.triangles < (uint32_t)plan.ntri)
            return full(s, "polygon", "triangles", s->cap.triangles);
        for (i = 0; i < plan.ntri; i++)
            put_triangle(s, v[tri[3 * i]], v[tri[3 * i + 1]], v[tri[3 * i + 2]], NULL, material, s->objects);
    } else {
        prim_polygon *p;
        if (s->used.polygons >= s->cap.polygons) return full(s, "polygon", "polygons", s->cap.polygons);
        if (s->cap.polygon_vertices - s->used.polygon_vertices < (uint32_t)n)
            return full(s, "polygon", "polygon vertices", s->cap.polygon_vertices);
        p = &s->polygons[s->used.polygons++];
        p->n = nn; p->d = v_dot(nn, v[0]);
        p->first = s->used.polygon_vertices; p->count = (uint32_t)n;
        p->axis = rti_polygon_drop_axis(nn);
        p->half = 0;
        p->dev = p->graze = p->rin = p->rout = 0;
        p->material = material; p->object = s->objects;
        memmove(&s->polygon_vertices[p->first], v, (size_t)n * sizeof *v); /* v may be the pool tail */
        s->used.polygon_vertices += (uint32_t)n;
    }
    return s->objects++;
}

int32_t rt_scene_add_cone(rt_scene *s, rt_vec3 base, float r0, rt_vec3 apex, float r1,
                          int32_t material, int32_t inside)
{
    prim_cone *p;
    float h;
    rt_status e = can_add(s, "cone");
    if (e || (e = check_material(s, material, "cone"))) return e;
    if (!v_finite(base) || !v_finite(apex) || !isfinite(r0) || !isfinite(r1))
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "cone: points and radii must be finite");
    if (r0 < 0 || r1 < 0 || (r0 == 0 && r1 == 0))
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "cone: radii must be >= 0 and not both 0 (got %g, %g)",
                          (double)r0, (double)r1);
    h = v_len(v_sub(apex, base));
    if (!(h > 0) || !isfinite(h)) return rti_scene_fail(s, RT_ERR_DEGENERATE, "cone: base and apex coincide (zero-length axis)");
    if (s->used.cones >= s->cap.cones) return full(s, "cone", "cones", s->cap.cones);
    p = &s->cones[s->used.cones++];
    p->base = base; p->axis = v_scale(v_sub(apex, base), 1.0f / h); p->height = h;
    p->r0 = r0; p->r1 = r1; p->material = material; p->inside_only = inside != 0;
    p->k = ((double)r1 - r0) / h;   /* per test a double division otherwise */
    p->object = s->objects;
    return s->objects++;
}

int32_t rt_scene_add_light(rt_scene *s, const rt_light *l)
{
    rt_light c;
    rt_status e = can_add(s, "light");
    if (e) return e;
    if (!l) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "light: NULL");
    c = *l;
    if (!nonneg3(c.color)) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "light: colour must be finite and >= 0");
    if (!v_finite(c.position) || !v_finite(c.direction) || !v_finite(c.u) || !v_finite(c.v) || !isfinite(c.radius))
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "light: position, direction and edges must be finite");
    if (c.samples < 0 || c.samples > RT_MAX_SPP)
        return rti_scene_fail(s, RT_ERR_RANGE, "light: samples must be 0..%d, got %d", RT_MAX_SPP, (int)c.samples);
    if (c.falloff < RT_FALLOFF_NONE || c.falloff > RT_FALLOFF_QUADRATIC)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "light: unknown falloff %d (0 none, 1 linear, 2 quadratic)", (int)c.falloff);
    switch (c.kind) {
    case RT_LIGHT_POINT: break;
    case RT_LIGHT_DIRECTIONAL:
        if (v_len(c.direction) == 0) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "light: directional light needs a non-zero direction");
        c.direction = v_norm(c.direction);
        break;
    case RT_LIGHT_RECT:
        if (v_len(v_cross(c.u, c.v)) == 0) return rti_scene_fail(s, RT_ERR_DEGENERATE, "light: rectangle edges are parallel or zero");
        break;
    case RT_LIGHT_DISK:
        if (v_len(c.u) == 0 || !(c.radius > 0))
            return rti_scene_fail(s, RT_ERR_DEGENERATE, "light: disk needs a non-zero normal (u) and radius > 0");
        c.u = v_norm(c.u);
        break;
    default:
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "light: unknown kind %d", (int)c.kind);
    }
    if (s->used.lights >= s->cap.lights) return full(s, "light", "lights", s->cap.lights);
    s->lights[s->used.lights] = c;
    return (int32_t)s->used.lights++;
}

int32_t rt_scene_add_point_light(rt_scene *s, rt_vec3 p, rt_vec3 color, int32_t falloff)
{
    rt_light l;
    memset(&l, 0, sizeof l);
    l.kind = RT_LIGHT_POINT; l.position = p; l.color = color; l.falloff = falloff;
    return rt_scene_add_light(s, &l);
}

int32_t rt_scene_add_directional_light(rt_scene *s, rt_vec3 dir, rt_vec3 color)
{
    rt_light l;
    memset(&l, 0, sizeof l);
    l.kind = RT_LIGHT_DIRECTIONAL; l.direction = dir; l.color = color;
    return rt_scene_add_light(s, &l);
}

rt_status rt_scene_commit(rt_scene *s) { return rt_scene_commit_parallel(s, NULL, NULL); }

rt_status rt_scene_commit_parallel(rt_scene *s, rt_task_runner run, void *ud)
{
    rt_status e;
    sah_runner runner;
    if (!scene_valid(s)) return RT_ERR_INVALID_ARG;
    if (s->committed == 1) return RT_OK;
    if (s->compacted)
        return rti_scene_fail(s, RT_ERR_NO_MEMORY, "commit: the scene was compacted (rt_scene_compact) and a rebuild "
                              "needs the build's scratch: rt_scene_refit, or build the scene again");
    /* A rebuild after updates (committed == 2): which mesh triangles are
     * degenerate follows the new positions. */
    if (s->committed == 2) {
        uint32_t i, t;
        for (i = 0; i < s->used.meshes; i++) {
            prim_mesh *m = &s->meshes[i];
            for (m->valid = 0, t = 0; t < m->tri_count; t++) m->valid += (uint32_t)rti_mesh_triangle_valid(s, m, t);
        }
    }
    runner.fn = run;
    runner.ud = ud;
    /* Before anything is built from the coordinates; rti_bvh_build cannot
     * fail once the scene is valid, so the shift needs no undo. */
    rti_scene_recentre(s, &runner);
    rti_mesh_build_all(s, &runner);
    rti_group_build_all(s);
    rti_instance_bounds_all(s);
    e = rti_bvh_build(s, &runner);
    if (e) return e;
    s->use_avx2 = rti_bvh_uses_avx2();
    s->walk = rti_bvh_walk_of(s);
    s->committed = 1;
    return RT_OK;
}

size_t rti_scene_bytes_used(const rt_scene *s)
{
    const rt_capacity *u = &s->used;
    size_t kinds = 0;
#define KIND_USED(NAME, name, type, array, refs, kernels) kinds += u->array * sizeof(type);
#define POOL_USED(array, type, per) kinds += u->array * (per) * sizeof(type);
    KIND_TABLE(KIND_USED, POOL_USED)
#undef KIND_USED
#undef POOL_USED
    return sizeof(rt_scene) + u->materials * sizeof(rt_material) + u->lights * sizeof(rt_light) + kinds +
           u->mesh_vertices * sizeof(rt_vec3) + u->mesh_triangles * 3 * sizeof(uint32_t) +
           u->mesh_normals * sizeof(rt_vec3) + u->mesh_uvs * 2 * sizeof(float) +
           u->mesh_materials * sizeof(int32_t) + s->mesh_heap_used + u->instances * sizeof(prim_instance) +
           u->groups * sizeof(prim_group) + u->group_members * sizeof(uint32_t) +
           rti_group_nodes_used(s) * sizeof(wide_node) +
           u->textures * sizeof(prim_texture) + (s->maps ? u->materials * sizeof(material_maps) : 0) +
           s->wide_count * sizeof(wide_node) +
           s->ref_count * sizeof(uint32_t) + s->pool_used * sizeof(pool_unit);
}

rt_status rt_scene_counts(const rt_scene *s, rt_capacity *used, size_t *bytes_used)
{
    if (!scene_valid(s)) return RT_ERR_INVALID_ARG;
    if (used) *used = s->used;
    if (bytes_used) *bytes_used = rti_scene_bytes_used(s);
    return RT_OK;
}

/* The add checks, for the adds that live in their own files (mesh.c). */
rt_status rti_scene_can_add(rt_scene *s, const char *what) { return can_add(s, what); }
rt_status rti_scene_check_material(rt_scene *s, int32_t m, const char *what) { return check_material(s, m, what); }
rt_status rti_scene_full(rt_scene *s, const char *what, const char *field, uint32_t cap)
{
    return full(s, what, field, cap);
}

/* ---- textures */
static size_t texel_bytes(int32_t format) { return format == RT_TEXEL_F32 ? sizeof(float) : 1u; }

int32_t rt_scene_add_texture(rt_scene *s, const rt_texture *t)
{
    prim_texture p;
    rt_status st = can_add(s, "texture");
    if (st) return st;
    if (!t) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "texture: NULL");
    if (t->kind < RT_TEX_IMAGE || t->kind > RT_TEX_NOISE)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "texture: unknown kind %d (expected RT_TEX_IMAGE, _CHECKER or _NOISE)",
                          (int)t->kind);
    if (!isfinite(t->scale_u) || !isfinite(t->scale_v) || !isfinite(t->offset_u) || !isfinite(t->offset_v) ||
        !v_finite(t->color0) || !v_finite(t->color1) || !isfinite(t->frequency))
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "texture: scales, offsets, colours and frequency must be finite");
    if (t->wrap < RT_WRAP_REPEAT || t->wrap > RT_WRAP_CLAMP || t->filter < RT_TEXFILTER_BILINEAR ||
        t->filter > RT_TEXFILTER_NEAREST)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "texture: unknown wrap %d or filter %d", (int)t->wrap, (int)t->filter);
    if (t->kind == RT_TEX_NOISE && (!(t->frequency > 0) || t->octaves < 0 || t->octaves > 16))
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "texture: noise needs frequency > 0 and octaves 0..16 (got %g, %d)",
                          (double)t->frequency, (int)t->octaves);
    p.t = *t;
    p.row_bytes = 0;
    if (t->kind == RT_TEX_IMAGE) {
        size_t row;
        if (t->width < 1 || t->height < 1 || t->width > 65536 || t->height > 65536)
            return rti_scene_fail(s, RT_ERR_INVALID_ARG, "texture: image size %dx%d outside 1..65536 per side",
                              (int)t->width, (int)t->height);
        if (t->channels < 1 || t->channels > 4)
            return rti_scene_fail(s, RT_ERR_INVALID_ARG, "texture: %d channels (expected 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA)",
                              (int)t->channels);
        if (t->format < RT_TEXEL_U8_SRGB || t->format > RT_TEXEL_F32)
            return rti_scene_fail(s, RT_ERR_INVALID_ARG, "texture: unknown texel format %d", (int)t->format);
        if (!t->pixels) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "texture: NULL pixels");
        row = (size_t)t->width * (size_t)t->channels * texel_bytes(t->format);
        if (t->stride < 0 || (t->stride > 0 && (size_t)t->stride < row))
            return rti_scene_fail(s, RT_ERR_INVALID_ARG, "texture: stride %d shorter than a row of %zu bytes", (int)t->stride, row);
        p.row_bytes = t->stride ? (size_t)t->stride : row;
        if (t->format == RT_TEXEL_F32 && (((uintptr_t)t->pixels % sizeof(float)) || p.row_bytes % sizeof(float)))
            return rti_scene_fail(s, RT_ERR_INVALID_ARG, "texture: float texels and stride must be 4-byte aligned");
    }
    if (s->used.textures >= s->cap.textures) return full(s, "texture", "textures", s->cap.textures);
    if (p.t.scale_u == 0) p.t.scale_u = 1;
    if (p.t.scale_v == 0) p.t.scale_v = 1;
    if (p.t.octaves == 0) p.t.octaves = 1;
    s->textures[s->used.textures] = p;
    return (int32_t)s->used.textures++;
}

rt_status rt_scene_set_material_map(rt_scene *s, int32_t material, int32_t slot, int32_t texture, float strength)
{
    material_maps *mm;
    int k, any = 0;
    if (!scene_valid(s)) return RT_ERR_INVALID_ARG;
    if (s->committed)
        return rti_scene_fail(s, RT_ERR_COMMITTED, "material map: scene is committed; set maps before rt_scene_commit");
    if (!s->maps) return rti_scene_fail(s, RT_ERR_NO_MEMORY, "material map: the scene has no texture capacity");
    if (material < 0 || (uint32_t)material >= s->used.materials)
        return rti_scene_fail(s, RT_ERR_BAD_ID, "material map: material %d does not exist (%u materials)", (int)material,
                          (unsigned)s->used.materials);
    if (slot < 0 || slot >= RT_MAP_COUNT)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "material map: unknown slot %d (expected RT_MAP_*)", (int)slot);
    if (texture < -1 || texture >= (int32_t)s->used.textures)
        return rti_scene_fail(s, RT_ERR_BAD_ID, "material map: texture %d does not exist (%u textures)", (int)texture,
                          (unsigned)s->used.textures);
    if (!isfinite(strength)) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "material map: strength must be finite");
    mm = &s->maps[material];
    mm->tex[slot] = texture;
    if (slot == RT_MAP_BUMP) mm->bump = strength;
    if (slot == RT_MAP_NORMAL) mm->normal = strength;
    for (k = 0; k < RT_MAP_COUNT; k++) any |= mm->tex[k] >= 0;
    if (any) s->materials[material].flags |= MAT_MAPPED;
    else s->materials[material].flags &= ~MAT_MAPPED;
    return RT_OK;
}
