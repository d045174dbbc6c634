/*
 * whitted.h -- the whole public C ABI of whitted, a recursive (Whitted-style)
 * ray tracer with an allocation-free core.
 *
 * This header is the manual.  Read it top to bottom once:
 *   1. version and ABI         5. lights
 *   2. status codes            6. rendering
 *   3. value types             7. queries
 *   4. scene and materials     8. loaders (NFF, built-in scenes)
 *
 * Memory: the caller owns all of it.  Size a block with rt_scene_bytes(),
 * hand it to rt_scene_init(), add objects, rt_scene_commit(), then render or
 * query.  The library never calls malloc/free, keeps no global state, never
 * prints and never exits.  A committed scene may be rendered and queried
 * from many threads at once; edits must not overlap any other call.
 *
 * Errors: every call that can fail returns an rt_status (RT_OK == 0,
 * errors < 0).  Calls on a scene also leave a one-line message in the
 * scene, read with rt_scene_last_error().  A call that fails changes nothing.
 */
#ifndef WHITTED_H
#define WHITTED_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The library is compiled with -fvisibility=hidden (WHITTED_BUILD set):
 * what this header declares is all that is visible outside it. */
#if defined(WHITTED_BUILD) && defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

/* ===================================================== 1. version and ABI */

#define WHITTED_VERSION_MAJOR 0
#define WHITTED_VERSION_MINOR 1
#define WHITTED_VERSION_PATCH 0
#define WHITTED_VERSION_STRING "0.1.0"

/* (major << 16) | (minor << 8) | patch of the library actually linked. */
uint32_t rt_version(void);
/* "0.1.0"; static storage. */
const char *rt_version_string(void);

/* Which public struct rt_struct_size() reports on. */
typedef enum {
    RT_STRUCT_VEC3 = 0,
    RT_STRUCT_CAPACITY = 1,
    RT_STRUCT_MATERIAL = 2,
    RT_STRUCT_CAMERA = 3,
    RT_STRUCT_RAY = 4,
    RT_STRUCT_HIT = 5,
    RT_STRUCT_SETTINGS = 6,
    RT_STRUCT_STATS = 7,
    RT_STRUCT_IMAGE = 8,
    RT_STRUCT_NFF_INFO = 9,
    RT_STRUCT_LIGHT = 10,
    RT_STRUCT_TEXTURE = 11,
    RT_STRUCT_NFF_IMAGE = 12,
    RT_STRUCT_COUNT = 13
} rt_struct_id;

/* Every public struct with its id, in id order: the one list that
 * rt_struct_size() and RT_ABI_CHECK (section 4) are made from.  A new
 * public struct gets an RT_STRUCT_ id above (before RT_STRUCT_COUNT), one
 * line here and a mirror in python/whitted/_ffi.py (STRUCT_IDS); the
 * library does not compile while the list and the ids disagree. */
#define RT_PUBLIC_STRUCTS(X) \
    X(RT_STRUCT_VEC3, rt_vec3) X(RT_STRUCT_CAPACITY, rt_capacity) \
    X(RT_STRUCT_MATERIAL, rt_material) X(RT_STRUCT_CAMERA, rt_camera) \
    X(RT_STRUCT_RAY, rt_ray) X(RT_STRUCT_HIT, rt_hit) \
    X(RT_STRUCT_SETTINGS, rt_settings) X(RT_STRUCT_STATS, rt_stats) \
    X(RT_STRUCT_IMAGE, rt_image) X(RT_STRUCT_NFF_INFO, rt_nff_info) \
    X(RT_STRUCT_LIGHT, rt_light) X(RT_STRUCT_TEXTURE, rt_texture) \
    X(RT_STRUCT_NFF_IMAGE, rt_nff_image)

/* sizeof() of a public struct as the library was compiled, or 0 for an
 * unknown id.  Bindings (Python) compare these against their mirrors. */
size_t rt_struct_size(int32_t which);

/* ===================================================== 2. status codes */

typedef int32_t rt_status;
#define RT_OK                 0
#define RT_HIT                1   /* rt_intersect / rt_occluded: yes */
#define RT_MISS               0   /* rt_intersect / rt_occluded: no */
#define RT_ERR_INVALID_ARG   (-1) /* NULL pointer, NaN/Inf, out-of-range value */
#define RT_ERR_NO_MEMORY     (-2) /* the caller's block (or a capacity) is full */
#define RT_ERR_NOT_COMMITTED (-3) /* render/query before rt_scene_commit */
#define RT_ERR_COMMITTED     (-4) /* add after rt_scene_commit */
#define RT_ERR_PARSE         (-5) /* scene text is malformed (message has line) */
#define RT_ERR_ABI           (-6) /* header and library disagree */
#define RT_ERR_BAD_ID        (-7) /* unknown material or object id */
#define RT_ERR_DEGENERATE    (-8) /* zero-area triangle, zero-length axis, ... */
#define RT_ERR_RANGE         (-9) /* image too large, depth/samples out of range */
#define RT_ERR_NOT_FOUND    (-10) /* unknown built-in scene name */
#define RT_ERR_CANCELLED    (-11) /* a progress hook stopped the render */

/* A constant English name for any status ("RT_ERR_NO_MEMORY: ..."). */
const char *rt_status_string(rt_status code);

/* ===================================================== 3. value types */

typedef struct { float x, y, z; } rt_vec3;

/* How many of each thing a scene may hold; rt_scene_bytes() sizes a block
 * from it (including the BVH built at commit). */
typedef struct {
    uint32_t materials;
    uint32_t spheres;
    uint32_t planes;
    uint32_t triangles;        /* including those polygons are split into */
    uint32_t normals;          /* triangles with per-vertex normals */
    uint32_t polygons;         /* polygons kept whole (see add_polygon) */
    uint32_t polygon_vertices; /* their vertices (a star: 2n + 1, see rt_scene_add_polygon) */
    uint32_t cones;            /* cylinders and cones */
    uint32_t lights;
    /* Meshes and instances (section 4b); all 0 for a scene without them,
     * which then costs not one byte more. */
    uint32_t meshes;           /* rt_scene_add_mesh calls */
    uint32_t mesh_vertices;    /* their vertex positions, summed */
    uint32_t mesh_triangles;   /* their triangles (index triplets), summed */
    uint32_t mesh_normals;     /* vertices of meshes with per-vertex normals */
    uint32_t mesh_uvs;         /* vertices of meshes with texture coordinates */
    uint32_t mesh_materials;   /* triangles of meshes with a material per triangle */
    uint32_t instances;        /* rt_scene_add_instance calls */
    uint32_t textures;         /* 0: no texture sections in the block at all */
    uint32_t groups;           /* rt_scene_add_group calls (section 4b) */
    uint32_t group_members;    /* their mesh counts, summed */
} rt_capacity;

/* Camera kinds (rt_camera.projection). */
#define RT_CAMERA_PINHOLE 0   /* perspective from `from`; the zero value */
#define RT_CAMERA_ORTHO   1   /* orthographic: parallel eye rays */

/* Camera.  Two kinds, chosen by `projection`:
 *
 * RT_CAMERA_PINHOLE (0, what a zero-initialised camera is): fov is the
 * full vertical angle in degrees, in (0, 180), between the centres of the
 * top and bottom pixel rows (NFF's `angle`); pixels are square.  `up` need
 * not be orthogonal to at - from.  hither is the tMin of eye rays (0 =
 * start at the eye).  ortho_height is not read.
 *
 * RT_CAMERA_ORTHO: eye rays parallel to at - from, starting on the plane
 * through `from` perpendicular to it, ortho_height scene units (> 0)
 * between the centres of the top and bottom pixel rows; hither as above.
 * fov, aperture and focal_distance are not read.  Any other projection
 * value is RT_ERR_INVALID_ARG with a message.  (Earlier builds chose
 * the orthographic kind by fov == 0; a pinhole camera with fov 0 is now
 * refused with a message that says to set projection instead.)
 *
 * Depth of field (pinhole kind only; thin lens, Cook, Porter and Carpenter
 * 1984): aperture is the lens radius in scene units, 0 = the pinhole (bit
 * for bit the image of a camera without these fields).  focal_distance is
 * the distance along the view axis of the plane in focus, 0 = |at - from|.
 * The eye ray of an image point and lens point l (on the disk of radius
 * aperture round `from`, in the camera's right/up plane) goes from l
 * through the point where the pinhole ray of that image point crosses the
 * focal plane: a point on that plane is sharp, and one at depth z along
 * the view axis is spread over a disk of diameter 2 aperture |1/focal -
 * 1/z| in units of the image plane at distance 1 (divide by the pixel
 * pitch 2 tan(fov/2) / (height - 1) for pixels).  rt_settings.lens_samples
 * sets how many lens points each camera sample takes.
 *
 * `projection` is the last field so that positional initialisers written
 * for the fields before it keep their meaning (and get a pinhole). */
typedef struct {
    rt_vec3 from;
    rt_vec3 at;
    rt_vec3 up;
    float fov;            /* degrees, pinhole only */
    float hither;
    float ortho_height;   /* orthographic only */
    float aperture;       /* lens radius, >= 0; 0 = pinhole */
    float focal_distance; /* >= 0; 0 = |at - from| */
    int32_t projection;   /* RT_CAMERA_PINHOLE (0) or RT_CAMERA_ORTHO */
} rt_camera;

typedef struct {
    rt_vec3 origin;
    rt_vec3 dir;          /* need not be unit length; t is in units of dir;
                             |dir|^2 must be a normal float (about 1e-19 <
                             |dir| < 1e19), else RT_ERR_INVALID_ARG */
} rt_ray;

/* First hit of a ray.  object = -1 when nothing was hit. */
typedef struct {
    float t;
    rt_vec3 point;
    rt_vec3 normal;       /* shading normal, unit, faces the side hit */
    rt_vec3 geom_normal;  /* geometric normal, unit, faces the side hit */
    int32_t object;       /* id returned by rt_scene_add_*; -1 = miss */
    int32_t material;
    int32_t kind;         /* RT_KIND_* */
    int32_t inside;       /* 1 when the ray hit the back (inner) side */
    int32_t primitive;    /* mesh (or instance of one): the triangle's index
                             in the index array given to rt_scene_add_mesh;
                             star polygon: its wedge; otherwise 0 */
    float u, v;           /* barycentrics of a triangle hit (mesh, triangle,
                             polygon): point = (1-u-v) v0 + u v1 + v v2;
                             0 for curved kinds */
    float tex_u, tex_v;   /* texture coordinates interpolated with (u, v)
                             where the object has them (a mesh added with
                             uvs); else 0 */
    int32_t has_tex;      /* 1 if tex_u, tex_v are meaningful */
    int32_t mesh;         /* kind RT_KIND_MESH: the object id of the mesh
                             the triangle is in (the mesh itself, the mesh
                             an instance places, or the member of a group an
                             instance places: object is the instance's id);
                             -1 for every other kind */
} rt_hit;

#define RT_KIND_SPHERE   0
#define RT_KIND_PLANE    1
#define RT_KIND_TRIANGLE 2
#define RT_KIND_POLYGON  3
#define RT_KIND_CONE     4
#define RT_KIND_MESH     5  /* a triangle of a mesh or of an instance of one */
#define RT_KIND_COUNT    6
/* "sphere", "plane", "triangle", "polygon", "cone", "mesh" for
 * RT_KIND_*; NULL for anything else. */
const char *rt_kind_name(int32_t kind);

/* Linear RGB float image, caller-owned: pixels holds width*height*3 floats,
 * row 0 at the top. */
typedef struct {
    int32_t width;
    int32_t height;
    float *pixels;
} rt_image;

/* Exact counts of one render (or tile); sum tiles to get the image's.
 * The ray counts (eye_rays .. shadow_rays, max_stack) are identical for
 * any tiling or thread count.  The work counts (tests, node_visits) are
 * repeatable for the same tiles but depend on the tiling: within one
 * rt_render_tile call a shadow ray first tries the primitives that blocked
 * the previous one towards the same light (Haines and Greenberg's shadow
 * cache), and runs of up to 16 eye rays of a row are first tested as one
 * bundle.  Both save work and never change a pixel or a ray count. */
typedef struct {
    uint64_t eye_rays;
    uint64_t eye_hits;
    uint64_t reflection_rays;
    uint64_t refraction_rays;
    uint64_t shadow_rays;
    uint64_t tests[RT_KIND_COUNT]; /* ray/primitive tests per RT_KIND_* */
    uint64_t node_visits;          /* BVH nodes visited */
    uint64_t max_stack;            /* deepest shading stack seen */
} rt_stats;

/* Adds b into a (for summing tiles).  Never fails. */
void rt_stats_add(rt_stats *a, const rt_stats *b);

/* ===================================================== 4. scene, materials */

typedef struct rt_scene rt_scene; /* opaque: lives inside the caller's block */

/* Bytes a block must have for a scene of this capacity (0 on overflow). */
size_t rt_scene_bytes(const rt_capacity *cap);

/* Builds an empty scene inside mem (bytes long, any alignment; the library
 * aligns inside it).  Returns RT_ERR_NO_MEMORY if bytes is smaller than
 * rt_scene_bytes(cap), RT_ERR_ABI if abi_check does not match this
 * library (call through the rt_scene_init macro).  *out is the handle; it
 * points into mem and is valid as long as mem is. */
rt_status rt_scene_init_abi(void *mem, size_t bytes, const rt_capacity *cap,
                            uint32_t abi_check, rt_scene **out);

/* The ABI guard (zlib's deflateInit_ trick): the major version and the
 * compile-time size of every struct of RT_PUBLIC_STRUCTS, as
 * (major << 24) + the sum of RT_ABI_TERM(id, sizeof) mod 2^32.  Every
 * weight is odd, hence invertible mod 2^32, so a change in the size of any
 * one struct always changes the number: a header with an extra field in
 * any public struct gets RT_ERR_ABI from rt_scene_init. */
#define RT_ABI_WEIGHT(id) ((uint32_t)(2u * (uint32_t)(id) + 1u) * 2654435761u)
#define RT_ABI_TERM(id, size) ((uint32_t)(RT_ABI_WEIGHT(id) * (uint32_t)(size)))
#define RT_ABI_TERM_OF_(id, type) + RT_ABI_TERM(id, sizeof(type))
#define RT_ABI_CHECK ((uint32_t)(((uint32_t)WHITTED_VERSION_MAJOR << 24) RT_PUBLIC_STRUCTS(RT_ABI_TERM_OF_)))
#define rt_scene_init(mem, bytes, cap, out) \
    rt_scene_init_abi((mem), (bytes), (cap), RT_ABI_CHECK, (out))
/* The number RT_ABI_CHECK must equal (for bindings). */
uint32_t rt_abi_check(void);

/* The last error message on this scene ("" if none); owned by the scene. */
const char *rt_scene_last_error(const rt_scene *s);

/* Background (miss) colour, default black; ambient light La, default 0.1. */
rt_status rt_scene_set_background(rt_scene *s, rt_vec3 color);
rt_status rt_scene_set_ambient(rt_scene *s, rt_vec3 color);

/* Material flags. */
/* All surfaces are two-sided (hit and shaded from both sides, the normal
 * flipped towards the ray) except spheres and cones added inside_visible. */
#define RT_MAT_FRESNEL   1u   /* split kt into kt*F reflected, kt*(1-F) refracted */

/* The lecture's Phong + mirror + refraction model:
 *   L = ka*La + sum_j S_j*L_j*(kd*(n.s_j) + ks*(v.r_j)^shininess)
 *       + kr*L(reflected) + kt*L(refracted)
 * absorption is Beer-Lambert sigma per unit length inside a transmitting
 * body (0 = clear; costs nothing when 0). */
typedef struct {
    rt_vec3 ambient;      /* ka */
    rt_vec3 diffuse;      /* kd */
    rt_vec3 specular;     /* ks, Phong highlight */
    float shininess;
    rt_vec3 reflective;   /* kr, perfect mirror weight */
    rt_vec3 transmissive; /* kt, refraction weight; also shadow transmittance */
    float ior;            /* index of refraction (inside / outside) */
    rt_vec3 absorption;
    uint32_t flags;       /* RT_MAT_* */
    float gloss_reflect;  /* glossy reflection: Phong exponent e of a lobe
                             (e + 1)/(2 pi) cos^e round the mirror direction,
                             sampled by rt_settings.glossy_samples rays;
                             0 = the perfect mirror (one ray).  Larger is
                             sharper: e = 10 is brushed metal, 1e4 nearly a
                             mirror. */
    float gloss_refract;  /* the same round the Snell direction (frosted
                             glass); 0 = clear refraction */
} rt_material;

/* Fills m with a matte grey material (kd 0.8, ka 0.8, no ks/kr/kt, ior 1). */
void rt_material_default(rt_material *m);

/* Adds a material; returns its id (>= 0) or RT_ERR_INVALID_ARG (NaN/Inf,
 * negative weights, ior <= 0 with kt > 0), RT_ERR_NO_MEMORY, RT_ERR_COMMITTED. */
int32_t rt_scene_add_material(rt_scene *s, const rt_material *m);
/* Replaces material id with *m before commit (its texture maps stay), as
 * rt_scene_add_material checks it: RT_OK, RT_ERR_BAD_ID,
 * RT_ERR_INVALID_ARG, RT_ERR_COMMITTED. */
rt_status rt_scene_set_material(rt_scene *s, int32_t id, const rt_material *m);

/* Object adds return the object id (>= 0, one id space over all kinds, in
 * order of adding) or a negative status; on failure the scene is unchanged.
 * inside_visible (sphere, cone): 1 = only the inside is seen (NFF negative
 * radius). */
int32_t rt_scene_add_sphere(rt_scene *s, rt_vec3 center, float radius,
                            int32_t material, int32_t inside_visible);
/* The plane dot(normal, p) = dot(normal, point); both sides visible. */
int32_t rt_scene_add_plane(rt_scene *s, rt_vec3 point, rt_vec3 normal,
                           int32_t material);
/* Counter-clockwise seen from the front.  normals may be NULL (flat) or
 * point to 3 vertex normals (smooth, need not be unit). */
int32_t rt_scene_add_triangle(rt_scene *s, const rt_vec3 v[3],
                              const rt_vec3 *normals, int32_t material);
/* Planar polygon of n >= 3 vertices, convex or concave; one object id.
 * When n >= 8 and it is star-shaped around its vertex mean it is kept
 * whole as a star polygon (kind RT_KIND_POLYGON: the fan of n triangles
 * from that centre, tested as one primitive): a polygon and 2n + 1
 * polygon_vertices of capacity (the centre, the n vertices and each
 * wedge's normal).  (One that winds twice round the centre
 * becomes that fan as n triangles.)  Others are stored as triangles by
 * ear clipping (n - 2, fewer where corners are collinear); only
 * self-intersecting or over-1024-vertex ones are kept whole and tested
 * point-in-polygon (even-odd rule): a polygon and n polygon_vertices.
 * RT_ERR_DEGENERATE if zero area. */
int32_t rt_scene_add_polygon(rt_scene *s, const rt_vec3 *v, int32_t n,
                             int32_t material);
/* Open cone or cylinder between base and apex with those radii (>= 0, not
 * both 0); no caps. */
int32_t rt_scene_add_cone(rt_scene *s, rt_vec3 base, float base_radius,
                          rt_vec3 apex, float apex_radius, int32_t material,
                          int32_t inside_visible);

/* ------------------------------------------- 4b. meshes and instances */

/* An indexed triangle mesh, one object id.  The library copies the
 * arrays (the caller may free them after the call):
 *   positions  3 * vertex_count floats (x, y, z per vertex)
 *   normals    NULL, or 3 * vertex_count floats: per-vertex shading
 *              normals (need not be unit; stored unit)
 *   uvs        NULL, or 2 * vertex_count floats: texture coordinates,
 *              interpolated into rt_hit.tex_u / tex_v
 *   indices    3 * triangle_count uint32 vertex indices, counter-clockwise
 *              seen from the front (both sides are visible)
 *   material   the material of every triangle, unless materials is not
 *              NULL: then materials[i] is triangle i's material id
 *   degenerate NULL, or receives the number of triangles skipped because
 *              they have zero area (a repeated index, coincident or
 *              collinear vertices): they cost no tree space and are never
 *              hit; the others keep their index (rt_hit.primitive)
 * Capacity: meshes 1, mesh_vertices vertex_count, mesh_triangles
 * triangle_count, and mesh_normals / mesh_uvs vertex_count when normals /
 * uvs are given, mesh_materials triangle_count when materials is.
 * Bytes: rt_scene_bytes() grows by at most RT_MESH_BYTES_PER_VERTEX per
 * vertex (plus 12 with normals, 8 with uvs) and RT_MESH_BYTES_PER_TRIANGLE
 * per triangle (plus 4 with materials), the acceleration structure
 * included, plus RT_MESH_BYTES_PER_MESH per mesh.
 * Returns the object id, or RT_ERR_INVALID_ARG (NULL arrays, NaN/Inf in
 * any array, zero-length normal, an index >= vertex_count, zero counts),
 * RT_ERR_BAD_ID (a material), RT_ERR_NO_MEMORY (capacity),
 * RT_ERR_COMMITTED.  On failure nothing changes (not even *degenerate). */
int32_t rt_scene_add_mesh(rt_scene *s, const float *positions,
                          uint32_t vertex_count, const float *normals,
                          const float *uvs, const uint32_t *indices,
                          uint32_t triangle_count, int32_t material,
                          const int32_t *materials, uint32_t *degenerate);

/* Places mesh (an object id from rt_scene_add_mesh, or a group from
 * rt_scene_add_group, below) again, as a new
 * object, under the affine map xf: 3 rows of 4 floats, world =
 * A local + b with xf = {a00, a01, a02, b0,  a10, a11, a12, b1,  a20, a21,
 * a22, b2}, each coordinate computed as ((a0 x + a1 y) + a2 z) + b in
 * float (so geometry baked with that expression has the same vertices).
 * Any invertible A: rotation, non-uniform scale, shear, mirroring.
 * material -1 keeps the mesh's own materials, else every triangle of this
 * placement takes that one.  The mesh is stored once: an instance costs
 * RT_INSTANCE_BYTES bytes of the block (capacity: instances 1), its
 * rays go into the mesh's space by the inverse map (a two-level tree).
 * Hits report kind RT_KIND_MESH, the instance's object id, the triangle
 * as primitive; points and normals in world space (normals by the
 * inverse transpose).  Returns the object id or RT_ERR_BAD_ID (not a
 * mesh or group -- an instance cannot be instanced --, material),
 * RT_ERR_INVALID_ARG (NULL, NaN/Inf), RT_ERR_DEGENERATE
 * (A singular), RT_ERR_NO_MEMORY, RT_ERR_COMMITTED. */
int32_t rt_scene_add_instance(rt_scene *s, int32_t mesh, const float xf[12],
                              int32_t material);
/* A group: several meshes placed together by one instance (Embree's
 * instance of a scene, pbrt's ObjectBegin / ObjectInstance, a USD
 * prototype).  meshes holds count >= 1 object ids from rt_scene_add_mesh;
 * the group is their union in their own coordinates (the group's space).
 * rt_scene_add_instance(s, group, xf, material) then places the whole
 * group under xf, as one object: its hits report the instance's object
 * id, the member's id in rt_hit.mesh and the member's triangle index as
 * primitive; material -1 keeps each member's own materials.
 * A group is a prototype: it is never drawn itself (it returns an id in
 * the object id space only to be instanced), and its members stay drawn
 * where they were added unless rt_scene_set_mesh_visible hides them.
 * Only meshes can be members: not spheres or other kinds (make a mesh of
 * them), not instances and not groups -- one level of instancing, so an
 * instance of an instance or of a group inside a group is RT_ERR_BAD_ID
 * (compose the transforms and instance the mesh or group itself).  A
 * mesh may be listed twice (it is then there twice).
 * Cost: the group is stored once, RT_GROUP_BYTES plus
 * RT_GROUP_MEMBER_BYTES per member (its own small tree over the members'
 * boxes; capacity: groups 1, group_members count); each instance of it
 * is one instance record, RT_INSTANCE_BYTES, as for a mesh.  A ray
 * through an instance of a group is taken into the group's space once,
 * then walks the group's tree and the trees of the members it meets.
 * Returns the group's id (>= 0) or RT_ERR_INVALID_ARG (NULL, count 0),
 * RT_ERR_BAD_ID (an id that is not a mesh), RT_ERR_NO_MEMORY (capacity),
 * RT_ERR_COMMITTED; on failure nothing changes.  A scene of capacity
 * groups 0 has no group sections and its rays do no group work. */
int32_t rt_scene_add_group(rt_scene *s, const int32_t *meshes, uint32_t count);
#define RT_GROUP_BYTES        64u
#define RT_GROUP_MEMBER_BYTES 288u

/* visible = 0: the mesh itself is not drawn where it was added, only its
 * instances are (a mesh kept as a prototype).  RT_ERR_BAD_ID if not a
 * mesh; before commit only. */
rt_status rt_scene_set_mesh_visible(rt_scene *s, int32_t mesh, int32_t visible);
#define RT_INSTANCE_BYTES 640u

#define RT_MESH_BYTES_PER_VERTEX   12u
#define RT_MESH_BYTES_PER_TRIANGLE 74u
#define RT_MESH_BYTES_PER_MESH     2048u

/* Builds the BVH inside the block.  After it, adds return
 * RT_ERR_COMMITTED; render and queries work.  Idempotent. */
rt_status rt_scene_commit(rt_scene *s);

/* ------------------------------------------- 4c. moving geometry (refit)
 * After commit, spheres and mesh vertices may move: update them, then
 * either rt_scene_refit (every box of the trees recomputed bottom up in
 * linear time, the trees' shape kept: fast, but the tree fits the new
 * geometry less well the further it moved, see docs/scaling.md) or
 * rt_scene_commit (a full rebuild; the tree is then exactly the one a new
 * scene with this geometry would get).  Between an update and either,
 * renders and queries return RT_ERR_NOT_COMMITTED.  Updates, refit and
 * commit must not run while renders or queries do.  Other kinds
 * (triangles, polygons, cones, planes) are fixed once committed. */

/* Moves sphere `object` (an id rt_scene_add_sphere returned).  Returns
 * RT_OK, RT_ERR_NOT_COMMITTED (before commit), RT_ERR_BAD_ID (not a
 * sphere), RT_ERR_INVALID_ARG (NaN/Inf, radius <= 0).  A failed call
 * changes nothing. */
rt_status rt_scene_update_sphere(rt_scene *s, int32_t object, rt_vec3 center, float radius);
/* Replaces the vertex positions of mesh `object`: 3 * vertex_count floats;
 * vertex_count must be its count at add (else RT_ERR_INVALID_ARG).  Shading normals and texture coordinates stay as
 * added.  Triangles degenerate at add stay out of the tree until a
 * rebuild; one that becomes degenerate is never hit.  Returns as
 * rt_scene_update_sphere (RT_ERR_INVALID_ARG: NULL or NaN/Inf). */
rt_status rt_scene_update_mesh(rt_scene *s, int32_t object, const float *positions,
                               uint32_t vertex_count);
/* Refits the trees to the updates (a no-op without any).  Returns RT_OK,
 * RT_ERR_NOT_COMMITTED (never committed), RT_ERR_INVALID_ARG. */
rt_status rt_scene_refit(rt_scene *s);

/* The box round every finite object added so far (planes are left out),
 * slightly padded as the BVH pads curved surfaces: RT_OK, or
 * RT_ERR_DEGENERATE when the scene has no finite object (lo, hi then
 * untouched).  For framing a camera on a file that has none. */
rt_status rt_scene_bounds(const rt_scene *s, rt_vec3 *lo, rt_vec3 *hi);

/* What the scene holds now (objects, materials ...) and bytes in use. */
rt_status rt_scene_counts(const rt_scene *s, rt_capacity *used,
                          size_t *bytes_used);

/* ---- for loaders: what a reader of a file format needs beyond the adds
 * (src/nff.c and src/builtin.c use the public API and nothing else). */

/* What rt_scene_add_polygon(s, v, n, ...) takes of the capacity, added
 * to *cap (in the spirit of zlib's deflateBound): with v, exactly the
 * triangles, polygons and polygon_vertices it will store; with v NULL, a
 * bound that holds for every polygon of n vertices.  RT_ERR_DEGENERATE
 * (zero area) or RT_ERR_INVALID_ARG (n < 3, a vertex not finite) leave
 * *cap unchanged. */
rt_status rt_polygon_capacity(const rt_vec3 *v, int32_t n, rt_capacity *cap);
/* Room for n vertices in the free part of the scene's polygon_vertices
 * capacity, for a polygon too large for the caller's buffers: fill it and
 * pass it to rt_scene_add_polygon.  NULL (and a message) if fewer than n
 * are free or the scene is committed.  Valid until the next add. */
rt_vec3 *rt_scene_polygon_buffer(rt_scene *s, int32_t n);
/* rt_scene_add_triangle, but the triangle joins object `object`, which
 * must be the last object added (RT_ERR_BAD_ID otherwise): a surface
 * built of several triangles stays one object.  Returns object. */
int32_t rt_scene_add_triangle_to(rt_scene *s, int32_t object,
                                 const rt_vec3 v[3], const rt_vec3 *normals,
                                 int32_t material);
/* One savepoint per scene: rt_scene_savepoint remembers what the scene
 * holds (every count, background, ambient); rt_scene_rollback drops all
 * added since and restores them, keeping the last-error message, so that
 * a loader's failing call changes nothing.  A new savepoint replaces the
 * old one.  RT_ERR_COMMITTED once committed; rollback without a
 * savepoint: RT_ERR_INVALID_ARG. */
rt_status rt_scene_savepoint(rt_scene *s);
rt_status rt_scene_rollback(rt_scene *s);
/* Sets what rt_scene_last_error() returns and returns code: loaders report
 * their own errors (file, line, what was expected) this way. */
rt_status rt_scene_set_error(rt_scene *s, rt_status code, const char *message);

/* Commit with the build's work spread over the caller's threads.  The
 * library starts no thread: it calls run(ud, fn, ctx, count), which must
 * call fn(ctx, i) exactly once for every i in 0..count-1, in any order and
 * on any threads (all at once is the point), and return when all have
 * returned.  The tree, and so every image and count, is the same whatever
 * the runner does.  run NULL is rt_scene_commit.  Returns as
 * rt_scene_commit.  The tools library's wt_task_runner runs on a pthread
 * pool. */
typedef void (*rt_task_fn)(void *ctx, int32_t index);
typedef void (*rt_task_runner)(void *ud, rt_task_fn fn, void *ctx, int32_t count);
rt_status rt_scene_commit_parallel(rt_scene *s, rt_task_runner run, void *ud);

/* After a commit, the block rt_scene_bytes sized is mostly the build's:
 * its scratch (the binary tree and boxes, 88 bytes a primitive) and room
 * for the worst-case tree (a wide node per primitive).  rt_scene_compact
 * moves the tree's live parts (nodes in use, leaf references and leaf
 * blocks) to the front, so that from then on only the first *bytes bytes
 * of the block given to rt_scene_init are needed: the rest may be given
 * back (realloc(mem, *bytes)).  Renders, queries, updates and refits work
 * as before, with the same results; a rebuild (a commit after updates)
 * needs the full block and is refused (RT_ERR_NO_MEMORY).  Not committed,
 * or updated since: RT_ERR_NOT_COMMITTED.  Again: nothing moves. */
rt_status rt_scene_compact(rt_scene *s, size_t *bytes);
/* A compacted scene whose first *bytes bytes were moved to mem (realloc
 * returned another address, or memcpy to a new block): *out is its handle
 * there; the old one is dead.  RT_ERR_INVALID_ARG if mem holds no
 * compacted scene. */
rt_status rt_scene_relocate(void *mem, rt_scene **out);

/* ---- textures (any colour of a material, bump and normal maps) */

#define RT_TEX_IMAGE   0  /* texels in caller memory */
#define RT_TEX_CHECKER 1  /* color0 / color1 in unit squares of (s, t) */
#define RT_TEX_NOISE   2  /* Perlin noise (2002) of the hit point: a sum of
                             `octaves` octaves (0 = 1) at `frequency`
                             features per scene unit, mapped from [-1, 1]
                             to color0 .. color1; a solid texture, no uv */

#define RT_TEXEL_U8_SRGB   0  /* bytes, colour channels sRGB-encoded (decoded
                                 by IEC 61966-2-1 to linear), alpha linear */
#define RT_TEXEL_U8_LINEAR 1  /* bytes, value / 255 (height, normal maps) */
#define RT_TEXEL_F32       2  /* floats, linear */

#define RT_WRAP_REPEAT 0      /* the texture tiles the plane */
#define RT_WRAP_CLAMP  1      /* edge texels extend outwards */

#define RT_TEXFILTER_BILINEAR 0
#define RT_TEXFILTER_NEAREST  1

/* A texture.  Images are referenced, not copied: pixels (row 0 = t = 0,
 * the top; `stride` bytes apart, 0 = packed) must stay valid and unchanged
 * as long as the scene is used.  1 channel = grey, 2 = grey + alpha,
 * 3 = RGB, 4 = RGBA; alpha is not used.
 *
 * Texture coordinates: (s, t) = (u scale_u + offset_u, v scale_v +
 * offset_v) (scale 0 = 1) from the surface's (u, v):
 *   sphere    u = 1/2 + atan2(x, z) / 2 pi, v = acos(y) / pi, for (x, y, z)
 *             the unit vector from the centre (v = 0 at the +y pole)
 *   plane, polygon, and triangles without texture coordinates:
 *             u = p . t1, v = p . t2 (scene units) for the frame (t1, t2,
 *             n) of Duff et al. 2017 round the unit normal as given (a
 *             floor with normal +y: u = x, v = -z)
 *   mesh      its texture coordinates (rt_scene_add_mesh uvs), else as
 *             a plane of the triangle's geometric normal
 *   cone      u = 1/2 + atan2(q . t2, q . t1) / 2 pi round the axis (same
 *             frame of the unit axis, q the point's offset from the axis),
 *             v = 0 at the base to 1 at the apex
 *   any other kind: as a plane of the hit's geometric normal
 * An image texel (i, j) is centred on ((i + 1/2) / width, (j + 1/2) /
 * height); bilinear filtering weights the four nearest centres. */
typedef struct {
    int32_t kind;         /* RT_TEX_* */
    int32_t width, height;
    int32_t channels;     /* 1..4 */
    int32_t format;       /* RT_TEXEL_* */
    int32_t wrap;         /* RT_WRAP_* */
    int32_t filter;       /* RT_TEXFILTER_* */
    int32_t stride;       /* bytes from row to row; 0 = width * channels * texel */
    const void *pixels;   /* image texels, caller-owned */
    float scale_u, scale_v, offset_u, offset_v;
    rt_vec3 color0, color1;  /* checker, noise */
    float frequency;      /* noise */
    int32_t octaves;      /* noise */
} rt_texture;

/* Adds a texture; returns its id (>= 0) or RT_ERR_INVALID_ARG (unknown
 * kind, format, wrap or filter, size < 1 or over 65536, channels outside
 * 1..4, NULL pixels, a stride shorter than a row, NaN or infinite
 * numbers), RT_ERR_NO_MEMORY (capacity.textures), RT_ERR_COMMITTED. */
int32_t rt_scene_add_texture(rt_scene *s, const rt_texture *t);

/* What a material takes from a texture.  Colour maps multiply the
 * material's colour (so kd = 1 shows the texture as it is); strength is
 * then ignored. */
#define RT_MAP_AMBIENT      0
#define RT_MAP_DIFFUSE      1
#define RT_MAP_SPECULAR     2
#define RT_MAP_REFLECTIVE   3
#define RT_MAP_TRANSMISSIVE 4
#define RT_MAP_BUMP         5  /* height h = strength * (first channel), in
                                  scene units: the shading normal of the
                                  surface p + h n (Blinn 1978) */
#define RT_MAP_NORMAL       6  /* tangent-space normal map, RGB in [0, 1] ->
                                  [-1, 1] along (dp/du, dp/dv, n); strength
                                  scales its x, y (1 = as given) */
#define RT_MAP_SHININESS    7  /* the Phong exponent times the first channel
                                  (below 0 counts as 0; use a linear or
                                  float texture): a highlight whose width
                                  varies over the surface, such as glTF's
                                  roughness (docs/formats.md); strength is
                                  ignored */
#define RT_MAP_COUNT        8

/* Binds texture (or -1: none) to one slot of material.  Bump and normal
 * maps bend only the shading normal, and never so far that the viewer
 * would see it from behind: it is bent back towards the geometric normal
 * n_g, as n + t n_g with the least t >= 0 that leaves both n . n_g and
 * n . v at 0.01 or more once renormalised (v towards the viewer; when the
 * viewer grazes the surface itself, within 0.01, only n . n_g is kept).
 * Shadow, reflected and refracted rays still start from the geometric
 * surface (the offset of rt_settings.epsilon_mode).  Returns RT_OK,
 * RT_ERR_BAD_ID, RT_ERR_INVALID_ARG (slot, NaN strength), RT_ERR_NO_MEMORY
 * (a scene of capacity.textures 0), RT_ERR_COMMITTED. */
rt_status rt_scene_set_material_map(rt_scene *s, int32_t material, int32_t slot,
                                    int32_t texture, float strength);

/* ===================================================== 5. lights */

#define RT_LIGHT_POINT       0
#define RT_LIGHT_DIRECTIONAL 1
#define RT_LIGHT_RECT        2  /* rectangle: position = corner, edges u, v */
#define RT_LIGHT_DISK        3  /* disk: position = centre, u = normal, radius */

/* Falloff of point and area lights: attenuation = 1 / (c + l*d + q*d*d). */
#define RT_FALLOFF_NONE      0  /* c=1, l=0, q=0 */
#define RT_FALLOFF_LINEAR    1  /* c=0, l=1, q=0 */
#define RT_FALLOFF_QUADRATIC 2  /* c=0, l=0, q=1 */

typedef struct {
    int32_t kind;         /* RT_LIGHT_* */
    rt_vec3 color;        /* point/directional: intensity per channel;
                             rect/disk: emitted radiance of a one-sided
                             Lambertian emitter (falloff is then the
                             physical cos/d^2 and `falloff` is ignored) */
    rt_vec3 position;     /* point position, disk centre, rect corner */
    rt_vec3 direction;    /* directional: direction the light travels */
    rt_vec3 u, v;         /* rect: edges (emits towards u x v);
                             disk: u = normal (emits towards it) */
    float radius;         /* disk */
    int32_t falloff;      /* RT_FALLOFF_* */
    int32_t samples;      /* area lights: N of N x N per shading point;
                             0 = rt_settings.light_samples */
} rt_light;

/* Point light at p with colour (intensity) c and a falloff. */
int32_t rt_scene_add_point_light(rt_scene *s, rt_vec3 p, rt_vec3 color,
                                 int32_t falloff);
/* Light travelling along dir (need not be unit), no falloff, shadow rays to
 * infinity. */
int32_t rt_scene_add_directional_light(rt_scene *s, rt_vec3 dir, rt_vec3 color);
/* Any kind, described fully. */
int32_t rt_scene_add_light(rt_scene *s, const rt_light *l);

/* ===================================================== 6. rendering */

#define RT_AA_CENTER  0   /* one ray through each pixel centre */
#define RT_AA_GRID    1   /* spp x spp regular sub-pixel grid */
#define RT_AA_JITTER  2   /* spp x spp stratified jitter */

#define RT_FILTER_BOX  0
#define RT_FILTER_TENT 1  /* tent of radius one pixel */

#define RT_SAMPLE_GRID    0 /* area lights: regular N x N point lights */
#define RT_SAMPLE_JITTER  1 /* stratified N x N */
#define RT_SAMPLE_HALTON  2 /* N*N points of a (2,3) Halton sequence,
                               Cranley-Patterson rotated per shading point */
#define RT_SAMPLE_SOBOL   3 /* N*N points of the Sobol' (0,2)-sequence, Owen-
                               scrambled per shading point (Burley 2020) */

#define RT_FRESNEL_SCHLICK 0 /* Schlick 1994 */
#define RT_FRESNEL_EXACT   1 /* unpolarised dielectric Fresnel equations */

#define RT_EPS_OFFSET   0 /* default: origin offset along the geometric
                             normal by ULPs scaled with |p| (Waechter and
                             Binder 2019); no global epsilon */
#define RT_EPS_FIXED    1 /* tMin = epsilon */
#define RT_EPS_RELATIVE 2 /* tMin = epsilon * max(1, |p|) */

#define RT_DEBUG_NONE     0
#define RT_DEBUG_AMBIENT  1 /* ambient colour of the object hit */
#define RT_DEBUG_NOSHADOW 2 /* full lighting, no shadow rays */
#define RT_DEBUG_NORMAL   3 /* shading normal as colour, 0.5*(n+1) */
#define RT_DEBUG_DEPTH    4 /* hit distance, near white to far black */
#define RT_DEBUG_OBJECT   5 /* a colour per object id */
#define RT_DEBUG_RAYDEPTH 6 /* heat map of rays per pixel */

#define RT_MAX_DEPTH 64     /* largest max_depth accepted */
#define RT_MAX_SPP   64     /* largest spp, light_samples and lens_samples accepted */
#define RT_MAX_GLOSSY 16    /* largest glossy_samples accepted (the shading
                               stack holds one split of N x N rays) */

typedef struct {
    int32_t max_depth;      /* secondary bounces; 0 = direct light only */
    int32_t aa;             /* RT_AA_* */
    int32_t spp;            /* N of the N x N sub-pixel samples (>= 1) */
    int32_t filter;         /* RT_FILTER_* */
    int32_t light_samples;  /* N of the N x N samples per area light */
    int32_t light_sampling; /* RT_SAMPLE_* */
    int32_t fresnel;        /* RT_FRESNEL_* (for RT_MAT_FRESNEL materials) */
    int32_t epsilon_mode;   /* RT_EPS_* */
    float epsilon;          /* for RT_EPS_FIXED / RT_EPS_RELATIVE */
    int32_t shadows;        /* 1 = cast shadow rays (default) */
    int32_t debug;          /* RT_DEBUG_* */
    int32_t spd;            /* 1 = SPD benchmark procedure (see README) */
    float cutoff;           /* drop rays whose weight < cutoff; 0 = off */
    uint32_t seed;          /* jitter seed; the image is a function of it */
    int32_t lens_samples;   /* N of the N x N lens points per camera sample
                               (cameras with an aperture only), placed by
                               light_sampling; 1..RT_MAX_SPP */
    int32_t glossy_samples; /* N of the N x N rays of a glossy reflection or
                               refraction (see rt_material.gloss_*), placed
                               by light_sampling; 1..RT_MAX_GLOSSY */
} rt_settings;

/* Our defaults, each at the knee of its measured speed/accuracy curve
 * (docs/accuracy.md): depth 16 with cutoff 1e-3, one ray per pixel
 * centre, 8x8 Owen-scrambled Sobol' area-light samples, exact Fresnel, RT_EPS_OFFSET,
 * shadows on.  SPD mode ignores depth, cutoff and Fresnel (see README). */
void rt_settings_default(rt_settings *st);

/* Checks what rt_render would check and explains the first problem in msg
 * (may be NULL): RT_OK, RT_ERR_NOT_COMMITTED, RT_ERR_INVALID_ARG (NULL, NaN,
 * camera up parallel to the view, image without pixels), RT_ERR_RANGE
 * (size over 65536 x 65536 or 2^28 pixels, depth > RT_MAX_DEPTH, spp or
 * light_samples outside 1..RT_MAX_SPP, unknown mode).  Render and query
 * calls take a const scene and so cannot store a message; call this for one. */
rt_status rt_render_check(const rt_scene *s, const rt_camera *cam,
                          const rt_settings *st, const rt_image *img,
                          char *msg, size_t msg_size);

/* Renders the whole image.  stats may be NULL.  Returns RT_ERR_NOT_COMMITTED,
 * RT_ERR_INVALID_ARG (NULL, bad camera), RT_ERR_RANGE (settings). */
rt_status rt_render(const rt_scene *s, const rt_camera *cam,
                    const rt_settings *st, rt_image *img, rt_stats *stats);

/* Renders pixels x0 <= x < x1, y0 <= y < y1 of img only (the camera frames
 * the whole img).  Safe to call from many threads on distinct tiles; the
 * image does not depend on the tiling (work counts do, see rt_stats).
 * stats (may be NULL) receives the
 * tile's counts (overwritten, not added). */
rt_status rt_render_tile(const rt_scene *s, const rt_camera *cam,
                         const rt_settings *st, rt_image *img,
                         int32_t x0, int32_t y0, int32_t x1, int32_t y1,
                         rt_stats *stats);

/* Progress and cancellation (Lua's hook, zlib's callbacks: the caller's
 * function, called from inside the call, on the calling thread).  done
 * and total count the pixels of this call (the tile's for
 * rt_render_tile_progress, the image's for rt_render_progress); the
 * pixels counted in done are final in img.  The hook is called after
 * every 64 to 79 pixels traced (SPD mode: corner rays, and done grows a
 * row at a time) and always once with done == total.  Return 0 to go on;
 * non-zero stops the render, which then returns RT_ERR_CANCELLED with
 * the pixels finished so far in img (the others as they were) and the
 * counts of what was traced in stats.  The hook must not edit the scene.
 * A NULL fn is rt_render / rt_render_tile exactly, at no cost. */
typedef int32_t (*rt_progress_fn)(void *user, int32_t done, int32_t total);

rt_status rt_render_progress(const rt_scene *s, const rt_camera *cam,
                             const rt_settings *st, rt_image *img,
                             rt_stats *stats, rt_progress_fn fn, void *user);
rt_status rt_render_tile_progress(const rt_scene *s, const rt_camera *cam,
                                  const rt_settings *st, rt_image *img,
                                  int32_t x0, int32_t y0, int32_t x1,
                                  int32_t y1, rt_stats *stats,
                                  rt_progress_fn fn, void *user);

/* Layers beside the colour, for compositing: per pixel of a width x
 * height image of cam (framed as rt_render frames it with st, SPD mode
 * included), from one eye ray through the pixel centre (rt_pick's ray):
 * depth = distance from the eye to the first hit along the ray (+inf for
 * the background), normal = its unit shading normal (3 floats, 0 0 0 for
 * the background), object = its object id (-1).  Each array may be NULL
 * (not all three) and holds width*height entries (normal: *3), row 0 at
 * the top; only pixels x0 <= x < x1, y0 <= y < y1 are written.  Costs one
 * eye ray per pixel, and nothing for renders that do not call it.
 * Returns what rt_render_check would, or RT_ERR_RANGE for the region. */
rt_status rt_render_layers(const rt_scene *s, const rt_camera *cam,
                           const rt_settings *st, int32_t width,
                           int32_t height, int32_t x0, int32_t y0,
                           int32_t x1, int32_t y1, float *depth,
                           float *normal, int32_t *object);

/* ===================================================== 7. queries */

/* The camera ray through image point (px, py) of a w x h image: pixel
 * (i, j) spans [i, i+1) x [j, j+1), its centre is (i + 0.5, j + 0.5).
 * ray->dir is unit length; the eye ray's tMin is cam->hither / (dir . view
 * axis), which rt_camera_ray returns in *tmin if tmin is not NULL.
 * A camera with an aperture gives the ray through the lens centre (the
 * pinhole ray). */
rt_status rt_camera_ray(const rt_camera *cam, int32_t w, int32_t h,
                        float px, float py, rt_ray *ray, float *tmin);
/* The same through lens point (lu, lv) in [0, 1]^2, mapped to the lens
 * disk by Shirley and Chiu's concentric map ((0.5, 0.5) is the centre):
 * the ray starts on the lens and passes the focal-plane point of (px, py).
 * With aperture 0 it is rt_camera_ray's ray for any (lu, lv). */
rt_status rt_camera_ray_lens(const rt_camera *cam, int32_t w, int32_t h,
                             float px, float py, float lu, float lv,
                             rt_ray *ray, float *tmin);

/* First hit with tmin < t < tmax.  Returns RT_HIT or RT_MISS (hit->object
 * = -1), or an error.  Opaque one-sided culling does not apply: every
 * surface is hit. */
rt_status rt_intersect(const rt_scene *s, const rt_ray *ray, float tmin,
                       float tmax, rt_hit *hit);
/* Any hit with tmin < t < tmax: RT_HIT (occluded) or RT_MISS. */
rt_status rt_occluded(const rt_scene *s, const rt_ray *ray, float tmin,
                      float tmax);
/* n rays at once (for bindings): hits[i] as rt_intersect gives it. */
rt_status rt_intersect_many(const rt_scene *s, const rt_ray *rays, int32_t n,
                            float tmin, float tmax, rt_hit *hits);
/* The object under pixel centre (px, py) of a w x h image of cam. */
rt_status rt_pick(const rt_scene *s, const rt_camera *cam, int32_t w,
                  int32_t h, int32_t px, int32_t py, rt_hit *hit);

/* ===================================================== 8. loaders */

/* What an NFF file said beyond geometry. */
typedef struct {
    int32_t width, height;   /* `resolution`, 0 if absent */
    int32_t has_view;        /* 1 if a `v` block was read */
    int32_t lights;          /* lights read */
    int32_t objects;         /* objects read */
    int32_t line;            /* line of the error, 0 if none */
    int32_t skipped;         /* zero-area `pp` patches skipped (they cover
                                nothing) */
    int32_t skipped_polygons;/* zero-area `p` polygons skipped (likewise) */
    int32_t skipped_line;    /* line of the first one skipped, 0 if none */
    int32_t view_line;       /* line of the `v` block, 0 if none */
    int32_t entities;        /* keywords read: 0 for a file of only blanks
                                and comments */
} rt_nff_info;

/* Counting pass: the capacity an NFF text needs (no scene required).
 * Returns RT_OK or RT_ERR_PARSE (err, if not NULL, gets the message). */
rt_status rt_nff_capacity(const char *text, size_t length, rt_capacity *cap,
                          char *err, size_t err_size);

/* A capacity that holds for the scene rt_load_nff makes of this text
 * (every field at least what rt_nff_capacity gives; lights and materials
 * exactly that for a text that loads), found without reading its numbers:
 * a scan at memory speed, so that a loader sizes the scene and then reads
 * the text once (rt_load_nff_counted).  Zero-area polygons are counted,
 * and polygons of more than 3 vertices by rt_polygon_capacity's bound.
 * It never fails on bad text: the load reports it.  RT_OK, or
 * RT_ERR_INVALID_ARG for a NULL argument. */
rt_status rt_nff_capacity_bound(const char *text, size_t length, rt_capacity *cap);

/* Parses NFF text into an uncommitted scene (call rt_scene_commit after;
 * more objects may be added first).  name is used
 * in messages ("gears.nff:17: ..."), may be NULL.  cam and info may be
 * NULL.  spd = 1 applies the SPD light intensity sqrt(n)/(2n) to lights and
 * ambient; spd = 0 uses ours (uncoloured lights 1/sqrt(n), ambient 0.1;
 * see docs/nff.md).  On any error the scene is
 * restored to what it held before the call. */
rt_status rt_load_nff(rt_scene *s, const char *text, size_t length,
                      const char *name, int32_t spd, rt_camera *cam,
                      rt_nff_info *info);

/* An image an NFF file's `ft ... image PATH` names, decoded by the caller
 * (the core opens no files): path as written in the file, texture an
 * RT_TEX_IMAGE whose pixels stay valid as long as the scene. */
typedef struct {
    const char *path;
    rt_texture texture;
} rt_nff_image;

/* rt_load_nff with the decoded images of the file's `ft ... image` lines
 * (docs/nff-extensions.md); a path not among them is an RT_ERR_PARSE
 * naming the line.  rt_load_nff is this with no images. */
rt_status rt_load_nff_images(rt_scene *s, const char *text, size_t length,
                             const char *name, int32_t spd, rt_camera *cam,
                             rt_nff_info *info, const rt_nff_image *images,
                             int32_t n_images);

/* rt_load_nff_images for a caller that has run rt_nff_capacity or
 * rt_nff_capacity_bound on the same text (and sized the scene by it, as
 * the CLI does): counted is what that gave, and its lights count sets the
 * light intensities, so the text is read once here, not twice
 * (rt_load_nff_images counts again itself).  Should the count not be the
 * text's, the text is read a second time with the count the first reading
 * found: the same scene as rt_load_nff_images always.  The same errors
 * but one: a semantic error (a value only the scene refuses) before a
 * syntax error is reported, where rt_load_nff_images's counting pass
 * reports the syntax error first.  counted NULL is RT_ERR_INVALID_ARG. */
rt_status rt_load_nff_counted(rt_scene *s, const char *text, size_t length,
                              const char *name, int32_t spd, rt_camera *cam,
                              rt_nff_info *info, const rt_nff_image *images,
                              int32_t n_images, const rt_capacity *counted);

/* ---- NFF read in pieces on the caller's threads (docs/nff.md, "Reading
 * in pieces").  The core makes no threads: rt_nff_read_piece reads the
 * bytes begin..end of a text into records in the caller's block (only
 * arguments, no scene: call it on any thread, for many pieces at once),
 * and rt_load_nff_pieces loads the text as rt_load_nff_counted does,
 * taking the pieces' records in file order where it would read their
 * text.  The scene, camera, info and every error (file, line, message)
 * are rt_load_nff_counted's, whatever the pieces: a record holds what the
 * parser would read at its place, records stand only for `p 3`
 * triangles, and all else (any text the reader was not sure of, a piece
 * begun inside an entity) is read as text.
 *
 * A block's bytes for every record of a piece of length bytes (0 if that
 * does not fit a size_t).  A smaller block (at least 128 bytes) also
 * works: what does not fit is read as text by the load. */
size_t rt_nff_piece_bytes(size_t length);
/* Reads text[begin..end) (any bounds; a line start is the fast one) of
 * the whole text (length bytes: entities may end past end) into block,
 * 8-byte aligned.  RT_OK, or RT_ERR_INVALID_ARG (NULL, misaligned or too
 * small a block, begin > end > length). */
rt_status rt_nff_read_piece(const char *text, size_t length, size_t begin,
                            size_t end, void *block, size_t bytes);
/* rt_load_nff_pieces calls get(ud, i) for i = 0, 1, ... n_pieces - 1 in
 * order (fewer once an error stops it), each once: the block of piece i,
 * read from the same text, piece 0 beginning at 0 and each where the one
 * before ended; it is read until the next call (or the return).  NULL, or
 * a block that is not such a piece, and the rest of the text from there
 * is read as text; so is any text after the last piece.  get may wait
 * for the piece (on another thread), or read it itself. */
typedef const void *(*rt_nff_piece_fn)(void *ud, int32_t index);
/* counted: as rt_load_nff_counted; n_pieces 0 reads the text alone.
 * RT_ERR_INVALID_ARG for NULL counted, n_pieces < 0 or NULL get. */
rt_status rt_load_nff_pieces(rt_scene *s, const char *text, size_t length,
                             const char *name, int32_t spd, rt_camera *cam,
                             rt_nff_info *info, const rt_nff_image *images,
                             int32_t n_images, const rt_capacity *counted,
                             int32_t n_pieces, rt_nff_piece_fn get, void *ud);

/* Built-in scenes: "default" (mirror, glass and diffuse spheres on a plane,
 * red/green/blue lights), "lights" (hard vs soft shadows, RGB mixing),
 * "mirrors" (two facing mirrors), "extensions" (textures, bump mapping,
 * glossy metal, frosted glass, depth of field).  capacity first, then load into an empty
 * scene, then rt_scene_commit. */
rt_status rt_builtin_capacity(const char *name, rt_capacity *cap);
rt_status rt_load_builtin(rt_scene *s, const char *name, rt_camera *cam);
/* Name of built-in scene i (0..), NULL past the end. */
const char *rt_builtin_name(int32_t i);

#if defined(WHITTED_BUILD) && defined(__GNUC__)
#pragma GCC visibility pop
#endif

#ifdef __cplusplus
}
#endif
#endif /* WHITTED_H */
