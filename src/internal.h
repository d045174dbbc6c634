/* internal.h -- the scene's layout and the functions core files share.
 * Nothing here is part of the ABI; the shared library hides it all. */
#ifndef WHITTED_INTERNAL_H
#define WHITTED_INTERNAL_H

#include <stdarg.h>
#include "whitted.h"
#include "vec.h"

/* Inlining that must happen, where a constant argument specialises a
 * kernel's body (GCC and Clang; elsewhere a plain inline). */
#if defined(__GNUC__)
#define FORCE_INLINE inline __attribute__((always_inline))
#else
#define FORCE_INLINE inline
#endif

/* ---- primitives: what each kind stores, and no more */
typedef struct {
    rt_vec3 c;
    float r;
    int32_t object, material;
    uint32_t flags;     /* bit 0: SPHERE_INSIDE_ONLY; above: sphere_alone_block */
} prim_sphere;
#define SPHERE_INSIDE_ONLY 1u   /* shows only its inner side */
static inline int sphere_inside_only(const prim_sphere *p) { return (p->flags & SPHERE_INSIDE_ONLY) != 0; }
/* Set at commit (sphere_alone.c), what a ray inside the sphere must test
 * for its next hit: SPHERE_SELF (nothing else reaches into the ball), or
 * 2 + the pool unit of the four-sphere block that holds the sphere and
 * all that reaches in; 0: the whole tree. */
#define SPHERE_SELF 1u
static inline uint32_t sphere_alone_block(const prim_sphere *p) { return p->flags >> 1; }

typedef struct {
    rt_vec3 n;          /* unit */
    float d;            /* dot(n, p) = d */
    int32_t object, material;
} prim_plane;

typedef struct {
    rt_vec3 v0, v1, v2;
    rt_vec3 ng;         /* unit geometric normal, triangle_geom_normal at add:
                         * a hit needs it and its sqrt and division were the
                         * longest latency chain of rt_intersect */
    int32_t object, material;
    int32_t normals;    /* index of 3 vertex normals, -1 = flat */
} prim_triangle;

/* A polygon kept whole: either a star (a fan of n wedges (c, v_i, v_i+1)
 * around its centre c, one primitive searched in O(log n), star.c) or a
 * large polygon tested point-in-polygon. */
typedef struct {
    rt_vec3 n;          /* unit, from Newell's method */
    float d;
    uint32_t first;     /* into the polygon vertex pool; a star's centre comes first */
    uint32_t count;     /* vertices, not counting a star's centre */
    int32_t axis;       /* dropped axis: the 2D tests use the other two */
    uint32_t half;      /* star: first vertex half a turn or more round from v_0; 0: not a star */
    float dev;          /* star: largest distance of a vertex (or c) from the plane */
    float graze;        /* star: test every wedge when |cos| < graze * distance (star.c) */
    float rin;          /* star: radius of a disk round c inside every wedge (0: none) */
    float rout;         /* star: radius of a disk round c holding every wedge */
    int32_t object, material;
} prim_polygon;
static inline int polygon_is_star(const prim_polygon *p) { return p->half != 0; }

typedef struct {
    double k;           /* (r1 - r0) / height in double, as cone_roots needs it */
    rt_vec3 base;
    rt_vec3 axis;       /* unit, base to apex */
    float height, r0, r1;
    int32_t object, material;
    int32_t inside_only;
} prim_cone;

/* ---- BVH: 32-byte nodes, two per cache line */
typedef struct {
    float lo[3];
    uint32_t index;     /* interior: left child (right = index + 1); leaf: first ref */
    float hi[3];
    uint32_t count;     /* 0 = interior, else refs in the leaf */
} bvh_node;

#define REF_KIND_SHIFT 29u
#define REF_INDEX_MASK ((1u << REF_KIND_SHIFT) - 1u)
#define REF_MAKE(kind, idx) (((uint32_t)(kind) << REF_KIND_SHIFT) | (uint32_t)(idx))
#define REF_KIND(r) ((int)((r) >> REF_KIND_SHIFT))
#define REF_INDEX(r) ((r) & REF_INDEX_MASK)

typedef struct { float lo[3], hi[3]; } bvh_box;

#define MAX_TREE_DEPTH 60     /* deeper splits become leaves: stack bound */

/* The rounded box of a curved (or Newell-plane) primitive can fall a few
 * ULPs inside the surface its own test accepts rays on.  Its bounds
 * function pads it by about eight ULPs of its coordinates, so every ray
 * the primitive test accepts passes the box test too, and a primitive
 * tested without its box (the shadow cache, bvh_traverse.c) answers as
 * the tree walk does.  Triangles and stars are tested against their own
 * vertices, whose min and max the box is exactly. */
static inline void box_pad(bvh_box *b)
{
    int a;
    for (a = 0; a < 3; a++) {
        float m = (fabsf(b->lo[a]) + fabsf(b->hi[a])) * 1e-6f;
        b->lo[a] -= m;
        b->hi[a] += m;
    }
}

/* The tree that is traversed: NODE_W children per node, structure of
 * arrays so one SIMD slab test covers all child boxes (8 wide: 256 bytes,
 * four cache lines; Wald et al., "Embree", 2014, use the same shape). */
#define NODE_W 8
typedef struct {
    float b[6][NODE_W];      /* lo x, y, z then hi x, y, z of each child slot */
    uint32_t child[NODE_W];  /* node index, or first ref of a leaf; NO_REF = empty */
    uint32_t count[NODE_W];  /* refs in a leaf child; 0 = the child is a node */
} wide_node;
#define NO_REF 0xffffffffu

/* Wide nodes a tree over n references can need.  collapse() (bvh_build.c)
 * stops giving a wide node children before NODE_W only when all of them
 * are leaves.  So with B such bottom nodes (2 leaves or more each: 2B <= L
 * for L leaves) and N full ones, and a wide node of k children taking the
 * place of k - 1 binary interior nodes (L - 1 of them in all):
 * B + (NODE_W - 1) N <= L - 1, and the count B + N is at most
 * (NODE_W / 2 L - 1) / (NODE_W - 1): 4/7 of the leaves for NODE_W = 8,
 * where one per binary interior node gives all of them (scene.c sizes by
 * the larger of that and one per primitive). */
static inline size_t bvh_wide_bound(uint32_t refs)
{
    return refs < 2 ? refs : ((size_t)(NODE_W / 2) * refs - 1) / (NODE_W - 1);
}

/* Slab tests of child boxes (bvh_traverse.c per ray, frustum.c per
 * bundle): the exit distance is scaled by 1 + 2 gamma(3) so rounding
 * never loses a box (Ize, "Robust BVH Ray Traversal", JCGT 2013).  The
 * bundle test is exact only because both use the same factor and the
 * same running-value-second min/max: a NaN slab distance (origin on a
 * slab plane, zero direction component) leaves the value unchanged, as
 * _mm_max_ps / _mm_min_ps do. */
#define SLAB_ROBUST 1.00000024f
static inline float slab_max(float a, float b) { return a > b ? a : b; }
static inline float slab_min(float a, float b) { return a < b ? a : b; }

/* Leaves of up to four triangles or four spheres laid out for one SIMD
 * test (triangle4.c, sphere4.c), one lane per primitive, in a pool of
 * 16-byte units.  A leaf slot whose count has TRI4_LEAF or SPH4_LEAF set
 * holds (count & LEAF_COUNT) primitives in blocks from pool unit child
 * on, all full but the last; other leaves list refs. */
typedef struct { float f[4]; } pool_unit;
typedef struct {
    float v[9][4];       /* v0 x, y, z, v1 x, y, z, v2 x, y, z */
    uint32_t tri[4];     /* triangle index; NO_REF = empty lane */
} tri4_block;
typedef struct {
    float c[3][4];       /* centre x, y, z */
    float r[4];
    uint32_t inside_only[4];
    uint32_t sph[4];     /* sphere index; NO_REF = empty lane */
} sph4_block;
#define TRI4_LEAF 0x80000000u
#define SPH4_LEAF 0x40000000u
#define LEAF_COUNT 0x3fffffffu
#define TRI4_UNITS (sizeof(tri4_block) / sizeof(pool_unit))
#define SPH4_UNITS (sizeof(sph4_block) / sizeof(pool_unit))

#define SCENE_MAGIC 0x57485454u /* "WHTT" */
#define SCENE_ERROR_BYTES 256

struct rt_scene {
    uint32_t magic;
    int32_t committed;
    rt_capacity cap;
    rt_capacity used;
    int32_t objects;
    rt_vec3 background, ambient;
    float scale;                /* largest |coordinate| + extent, at commit */
    rt_material *materials;
    rt_light *lights;
    prim_sphere *spheres;
    prim_plane *planes;
    prim_triangle *triangles;
    rt_vec3 *normals;           /* 3 per smooth triangle */
    prim_polygon *polygons;
    rt_vec3 *polygon_vertices;
    prim_cone *cones;
    bvh_node *nodes;            /* commit scratch: the binary SAH tree */
    wide_node *wide;            /* the traversed NODE_W-wide tree */
    uint32_t *refs;
    bvh_box *build_boxes;       /* commit scratch, one per ref */
    pool_unit *pool;            /* leaf blocks, in the scratch once the build is done */
    uint32_t pool_cap, pool_used;   /* in units */
    int32_t use_avx2;           /* bvh_uses_avx2() at commit: which traversal runs */
    uint32_t node_count;
    uint32_t wide_count;
    uint32_t ref_count;
    size_t bytes_total;
    char error[SCENE_ERROR_BYTES];
};

/* ---- scene.c */
rt_status scene_fail(rt_scene *s, rt_status code, const char *fmt, ...);
static inline int scene_valid(const rt_scene *s) { return s && s->magic == SCENE_MAGIC; }
size_t scene_bytes_used(const rt_scene *s);

/* ---- per-ray data the kernels precompute once */
typedef struct {
    rt_vec3 o, d, inv;
    int near[3];                /* wide_node row of each axis' entry plane */
    int kx, ky, kz;             /* watertight triangle test, Woop et al. 2013 */
    float sx, sy, sz;
} ray_ctx;

typedef struct {
    float t;
    uint32_t ref;               /* REF_MAKE(kind, index); planes use kind PLANE */
    float u, v;                 /* triangle barycentrics of v1, v2 */
    uint32_t part;              /* star polygon: the wedge hit */
} hit_rec;

/* Inline: every ray sets one up, and its divisions then overlap the
 * caller's work. */
static inline void ray_ctx_init(ray_ctx *rc, rt_vec3 o, rt_vec3 d)
{
    /* Components by index, not chains of selects; sz is 1 / dz, the same
     * IEEE division as inv's, so it is taken from there. */
    const int next[3] = {1, 2, 0};
    const float dv[3] = {d.x, d.y, d.z};
    float ax = fabsf(d.x), ay = fabsf(d.y), az = fabsf(d.z), iv[3];
    int kz = ax >= ay && ax >= az ? 0 : ay >= az ? 1 : 2;
    int kx = next[kz], ky = next[kx];
    float dz = dv[kz];
    iv[0] = 1.0f / d.x; iv[1] = 1.0f / d.y; iv[2] = 1.0f / d.z;
    rc->o = o;
    rc->d = d;
    rc->inv = v3(iv[0], iv[1], iv[2]);
    /* Entry planes by direction sign (rows 0-2 lo, 3-5 hi); a -0 component
     * gives -inf and takes the hi plane, as it must. */
    rc->near[0] = iv[0] >= 0 ? 0 : 3;
    rc->near[1] = iv[1] >= 0 ? 1 : 4;
    rc->near[2] = iv[2] >= 0 ? 2 : 5;
    if (dz < 0) { int t = kx; kx = ky; ky = t; } /* keep the winding */
    rc->kx = kx; rc->ky = ky; rc->kz = kz;
    rc->sx = dv[kx] / dz;
    rc->sy = dv[ky] / dz;
    rc->sz = iv[kz];
}

/* ---- the watertight triangle test (Woop, Benthin and Wald, JCGT 2013) in
 * pieces, so that a star polygon decides each wedge with exactly the float
 * operations triangle_intersect uses on the same three vertices: a wedge
 * shares its edge functions bit for bit with the triangles around it. */
typedef struct { float x, y, z; } woop_vert;    /* sheared; z not yet scaled by sz */

static inline woop_vert woop_vertex(const ray_ctx *r, rt_vec3 p)
{
    /* Indexed, not v_comp: the same values without three branches each. */
    float a[3];
    woop_vert w;
    a[0] = p.x - r->o.x; a[1] = p.y - r->o.y; a[2] = p.z - r->o.z;
    w.z = a[r->kz];
    w.x = a[r->kx] - r->sx * w.z;
    w.y = a[r->ky] - r->sy * w.z;
    return w;
}

/* Edge function of (p, q) at the ray: exactly the negation of (q, p)'s. */
static inline float woop_edge(woop_vert p, woop_vert q) { return p.x * q.y - p.y * q.x; }
static inline float woop_edge_d(woop_vert p, woop_vert q)
{
    return (float)((double)p.x * q.y - (double)p.y * q.x);
}

/* Triangle (a, b, c) in shear space: 1 and t, u, v on a hit in (tmin, tmax).
 * U, V, W are the edge functions of (b, c), (c, a), (a, b); if one of them
 * is exactly zero, all three are redone in double. */
static inline int woop_hit(woop_vert a, woop_vert b, woop_vert c, const ray_ctx *r,
                           float tmin, float tmax, hit_rec *h)
{
    float U = woop_edge(c, b), V = woop_edge(a, c), W = woop_edge(b, a);
    float det, T, inv;
    if (U == 0.0f || V == 0.0f || W == 0.0f) {
        U = woop_edge_d(c, b);
        V = woop_edge_d(a, c);
        W = woop_edge_d(b, a);
    }
    if ((U < 0 || V < 0 || W < 0) && (U > 0 || V > 0 || W > 0)) return 0;
    det = U + V + W;
    if (det == 0.0f) return 0;
    /* Both windings are accepted: surfaces are two-sided. */
    T = U * (a.z * r->sz) + V * (b.z * r->sz) + W * (c.z * r->sz);
    inv = 1.0f / det;
    T *= inv;
    if (!(T > tmin && T < tmax)) return 0;
    h->t = T;
    h->u = V * inv;
    h->v = W * inv;
    return 1;
}

/* ---- kernels: 1 and fill *h (t, u, v) on a hit in (tmin, tmax) */
/* Both roots (t0 <= t1) of the ray/sphere equation; 0 if the line misses. */
int sphere_roots(const prim_sphere *p, const ray_ctx *r, float *t0, float *t1);
int sphere_intersect(const prim_sphere *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
int sphere_intersect_naive(const prim_sphere *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
/* All roots in (tmin, tmax) as the shadow pass needs them: count of them. */
int sphere_crossings(const prim_sphere *p, const ray_ctx *r, float tmin, float tmax);
void sphere_bounds(const prim_sphere *p, bvh_box *b);
rt_vec3 sphere_normal(const prim_sphere *p, rt_vec3 point);
/* sphere_alone.c: sets sphere_alone_block at commit, on the packed tree */
void sphere_mark_alone(rt_scene *s);

int plane_intersect(const prim_plane *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);

int triangle_intersect(const prim_triangle *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
int triangle_intersect_mt(const prim_triangle *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
void triangle_bounds(const prim_triangle *p, bvh_box *b);
rt_vec3 triangle_geom_normal(const prim_triangle *p);

/* A star's wedges (star.c), else the even-odd test. */
int polygon_intersect(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r,
                      float tmin, float tmax, hit_rec *h);
void polygon_bounds(const prim_polygon *p, const rt_vec3 *pool, bvh_box *b);
/* The axis the normal projects most onto: the 2D tests drop it. */
int polygon_drop_axis(rt_vec3 normal);
/* p on the other two axes, in a fixed order per drop (right-handed). */
static inline void polygon_project(rt_vec3 p, int drop, float *x, float *y)
{
    if (drop == 0) { *x = p.y; *y = p.z; }
    else if (drop == 1) { *x = p.z; *y = p.x; }
    else { *x = p.x; *y = p.y; }
}
/* 1 if point q lies inside polygon v (even-odd rule) projected along drop. */
int polygon_contains(const rt_vec3 *v, uint32_t n, int drop, rt_vec3 q);
/* Newell's normal (unnormalised; length = 2 * area). */
rt_vec3 polygon_newell(const rt_vec3 *v, int32_t n);
#define POLYGON_EAR_MAX 1024   /* larger polygons keep the point-in-polygon test */
/* Triangulates a simple polygon into tri (3 * (n - 2) indices); returns
 * the triangle count, or -1 if not simple or too large. */
int32_t polygon_triangulate(const rt_vec3 *v, int32_t n, rt_vec3 normal, uint16_t *tri);
/* 1 and the centre if the polygon is star-shaped around its vertex mean. */
int polygon_star_centre(const rt_vec3 *v, int32_t n, rt_vec3 normal, rt_vec3 *centre);

/* ---- triangle4.c */
void tri4_fill(tri4_block *b, const rt_scene *s, const uint32_t *tri, int n);
/* Nearest hit among the block's triangles in (tmin, tmax): 1 and *h. */
int tri4_closest(const tri4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
int tri4_any(const tri4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax);

/* ---- sphere4.c */
void sph4_fill(sph4_block *b, const rt_scene *s, const uint32_t *sph, int n);
int sph4_closest(const sph4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
int sph4_closest_from(const sph4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, int self, hit_rec *h);
int sph4_any(const sph4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax);

/* ---- star.c: star polygons, one primitive for a fan of wedges */
#define STAR_MIN_VERTICES 8    /* fewer: triangles are cheaper */
/* A star's pool entries: the centre, its n vertices, and the unit normal
 * of each wedge as triangle_geom_normal gives it for the fan triangle
 * (a hit needs it; its sqrt and division were the longest part of
 * rt_intersect on gears). */
#define STAR_POOL(n) (2u * (uint32_t)(n) + 1u)
/* 1, the centre and the half-turn vertex if the polygon is stored as one
 * star (n >= STAR_MIN_VERTICES, star-shaped, winding once round c). */
int star_setup(const rt_vec3 *v, int32_t n, rt_vec3 normal, rt_vec3 *centre, uint32_t *half);
/* dev and graze from the vertices and the centre (n, d and count set). */
void star_tolerances(prim_polygon *p, const rt_vec3 *v, rt_vec3 c);
int star_intersect(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
/* 1 if the ray meets the star in (tmin, tmax): star_intersect's answer,
 * faster for rays through the inner disk (shadow rays). */
int star_occludes(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin, float tmax);
/* Every wedge, as the fan of triangles it stands for would be tested. */
int star_scan(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin, float tmax, hit_rec *h);

int cone_intersect(const prim_cone *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
int cone_crossings(const prim_cone *p, const ray_ctx *r, float tmin, float tmax);
void cone_bounds(const prim_cone *p, bvh_box *b);
void cone_part_bounds(const prim_cone *p, double a, double b, bvh_box *box);
rt_vec3 cone_normal(const prim_cone *p, rt_vec3 point);

/* ---- bvh_build.c, bvh_traverse.c */
rt_status bvh_build(rt_scene *s);
/* Closest hit; 1 if any.  stats may be NULL. */
int bvh_closest(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h, rt_stats *st);
/* Any hit (opaque visibility): 1 if occluded. */
int bvh_any(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *st);
/* A leaf, or one block of four in it, or one entry of refs: where a
 * shadow ray was last blocked (count 0 = nothing remembered). */
typedef struct { uint32_t first, count; } leaf_ref;
/* Visibility along a shadow ray: opaque_only = any hit blocks (SPD),
 * else the product of the transmittances crossed.  cache (may be NULL) is
 * tested first and then holds the leaf that blocked, or nothing. */
rt_vec3 bvh_shadow(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, int opaque_only, rt_stats *st,
                   leaf_ref *cache);
/* The two builds of bvh_traverse.c the three above dispatch to (same
 * results bit for bit; _avx2 exists where the compiler can make it). */
int bvh_closest_base(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h, rt_stats *st);
int bvh_any_base(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *st);
rt_vec3 bvh_shadow_base(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, int opaque_only, rt_stats *st,
                        leaf_ref *cache);
int bvh_closest_avx2(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h, rt_stats *st);
int bvh_any_avx2(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, rt_stats *st);
rt_vec3 bvh_shadow_avx2(const rt_scene *s, const ray_ctx *r, float tmin, float tmax, int opaque_only, rt_stats *st,
                        leaf_ref *cache);
/* ---- frustum.c: 1 if none of n rays from o (directions dirs, each from
 * its tmins[i] to infinity) can hit anything, proven for all at once;
 * 0 means some may.  Node visits go to st (may be NULL). */
int frustum_bundle_misses(const rt_scene *s, rt_vec3 o, const rt_vec3 *dirs, const float *tmins, int n, rt_stats *st);

/* 1 if the _avx2 build is linked in and this CPU runs it. */
int bvh_uses_avx2(void);

/* ---- hit.c: the full rt_hit of a hit_rec */
void hit_complete(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out);
int32_t ref_material(const rt_scene *s, uint32_t ref);

/* ---- optics.c */
rt_vec3 optics_reflect(rt_vec3 i, rt_vec3 n);
/* Refracts unit i through unit n (facing i) with eta = n1 / n2; 0 on total
 * internal reflection. */
int optics_refract(rt_vec3 i, rt_vec3 n, float eta, rt_vec3 *t);
float optics_schlick(float cos_i, float n1, float n2);
float optics_fresnel_exact(float cos_i, float n1, float n2);

/* ---- offset.c: where secondary rays start */
rt_vec3 offset_ray_origin(rt_vec3 p, rt_vec3 n);

/* ---- camera.c */
typedef struct {
    rt_vec3 eye, w, u, v;       /* view axis, right, up (unit) */
    float pitch;                /* image-plane distance between pixel centres */
    float cx, cy;               /* image-plane position of the centre point */
    float hither;
} camera_frame;
rt_status camera_frame_init(const rt_camera *cam, int32_t w, int32_t h, int spd, camera_frame *f,
                            char *msg, size_t msg_size);
void camera_frame_ray(const camera_frame *f, float px, float py, rt_vec3 *dir, float *tmin);

/* ---- rng.c: small deterministic generator (seeded per pixel) */
typedef struct { uint32_t state; } rng_t;
uint32_t rng_hash(uint32_t a, uint32_t b, uint32_t c);
float rng_float(rng_t *g);

/* ---- light.c */
typedef struct {
    rt_vec3 point;       /* sample position (or far point for directional) */
    rt_vec3 dir;         /* unit, from the shading point to the sample */
    float dist;          /* shadow ray tMax; INFINITY for directional */
    rt_vec3 radiance;    /* incident intensity before visibility and cosine */
} light_sample;
/* Number of samples this light takes per shading point. */
int light_sample_count(const rt_light *l, const rt_settings *st);
void light_sample_get(const rt_light *l, const rt_settings *st, int k, int n,
                      float rot_u, float rot_v, rt_vec3 p, light_sample *out);
static inline float light_falloff(const rt_light *l, float d)
{
    switch (l->falloff) {
    case RT_FALLOFF_LINEAR: return d > 0 ? 1.0f / d : INFINITY;
    case RT_FALLOFF_QUADRATIC: return d > 0 ? 1.0f / (d * d) : INFINITY;
    default: return 1.0f;
    }
}
/* A point light (one sample), inline: the shading loop calls it per light
 * and per hit, and its square root and division then overlap the
 * caller's work. */
static inline void light_sample_point(const rt_light *l, rt_vec3 p, light_sample *out)
{
    rt_vec3 d = v_sub(l->position, p);
    float dist = v_len(d);
    out->point = l->position;
    out->dist = dist;
    out->dir = dist > 0 ? v_scale(d, 1.0f / dist) : v3(0, 0, 1);
    /* No falloff (SPD's lights) scales by exactly 1: skip it. */
    out->radiance = l->falloff == RT_FALLOFF_NONE ? l->color : v_scale(l->color, light_falloff(l, dist));
}

/* ---- shade.c */
/* What an eye ray that hits nothing returns: exactly the arithmetic the
 * ray tree does for a miss (L = 0 + w * background, w = 1), so pixels
 * filled without a ray (bundles) match traced ones to the bit. */
static inline rt_vec3 shade_miss(const rt_scene *s)
{
    return v_add(v3(0, 0, 0), v_mul(v3(1, 1, 1), s->background));
}
/* The last blocker per light and ray depth, for the shadow rays of one
 * rt_render_tile call (its pixels run in order): 512 bytes on its stack.
 * Lights past the first 16 go uncached; depths past 3 share a slot. */
#define SHADOW_CACHE_LIGHTS 16
#define SHADOW_CACHE_LEVELS 4
typedef struct { leaf_ref slot[SHADOW_CACHE_LEVELS][SHADOW_CACHE_LIGHTS]; } shadow_cache;

typedef struct {
    const rt_scene *scene;
    const rt_settings *st;
    int max_depth;
    int shadows;
    int spd;
    shadow_cache *cache;        /* may be NULL; the only state shading writes */
} shade_ctx;
/* Radiance along one eye ray; *rays gets the rays traced for it. */
rt_vec3 shade_eye_ray(const shade_ctx *c, rt_vec3 o, rt_vec3 d, float tmin, rng_t *g,
                      rt_stats *stats, uint32_t *rays);

/* ---- settings.c */
rt_status settings_check(const rt_settings *st, char *msg, size_t msg_size);

/* ---- small helpers */
void msg_printf(char *msg, size_t size, const char *fmt, ...);

#endif
