/* geom.h -- the geometry layer: what each primitive kind stores, the
 * per-ray context, the watertight triangle test and every kernel. */
#ifndef WHITTED_GEOM_H
#define WHITTED_GEOM_H

#include "util.h"

/* ---- primitives: what each kind stores, and no more */
/* A sphere as its kernels take it.  The scene stores it so only until
 * commit (scene_layout.h, sphere_stage); after that its only copy is a
 * lane of an sph4 block (accel.h) and sphere_get (scene_layout.h) puts
 * this together from there and from its sphere_rec. */
typedef struct {
    rt_vec3 c;
    float r;
    int32_t object, material;
    uint32_t flags;     /* SPHERE_INSIDE_ONLY */
} prim_sphere;
/* What the scene keeps of a sphere besides its block lane: where the
 * lane is.  Its object id and material are the scene's rule, or arrays
 * only a scene that breaks the rule keeps (sphere_object_lane, scene_layout.h). */
typedef struct {
    uint32_t at;        /* its block's first pool unit << 2 | its lane (bvh_build.c) */
} sphere_rec;
#define SPHERE_INSIDE_ONLY 1u   /* shows only its inner side */
static inline int sphere_inside_only(const prim_sphere *p) { return (p->flags & SPHERE_INSIDE_ONLY) != 0; }

typedef struct {
    rt_vec3 n;          /* unit */
    float d;            /* dot(n, p) = d */
    int32_t object, material;
} prim_plane;

/* A triangle as its kernels take it; like a sphere (above), stored so only
 * until commit, then its vertices' only copy is a lane of a tri4 block
 * (triangle_get, scene_layout.h).  The geometric normal is computed from
 * them where a hit needs it (rti_triangle_surface), as mesh hits do. */
typedef struct {
    rt_vec3 v0, v1, v2;
    int32_t object, material;
    int32_t normals;    /* index of 3 vertex normals, -1 = flat */
} prim_triangle;
/* What the scene keeps of a triangle besides its block lane. */
typedef struct {
    int32_t object, material;
    int32_t normals;    /* index of 3 vertex normals, -1 = flat */
    uint32_t at;        /* its block's first pool unit << 2 | its lane (bvh_build.c) */
} triangle_rec;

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


#define REF_KIND_SHIFT 29u
#define REF_INDEX_MASK ((1u << REF_KIND_SHIFT) - 1u)
#define REF_MAKE(kind, idx) (((uint32_t)(kind) << REF_KIND_SHIFT) | (uint32_t)(idx))
#define REF_KIND(r) ((int)((r) >> REF_KIND_SHIFT))
#define REF_INDEX(r) ((r) & REF_INDEX_MASK)

/* An axis-aligned box: what a primitive's bounds function fills. */
typedef struct { float lo[3], hi[3]; } bvh_box;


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
    uint32_t member;            /* instance of a group: the mesh hit (its
                                   index into meshes); set by group walks only */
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
 * operations rti_triangle_intersect uses on the same three vertices: a wedge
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

/* Which of the triangles sharing an edge or a vertex a ray exactly through
 * it crosses, for counting crossings (shadow transmittance): the closed
 * test accepts the ray in every one of them, so a glass shadow ray through
 * a shared edge was dimmed by kt^2, through a vertex of valence 6 by kt^6.
 *
 * The rule is the half-open (top-left) edge rule of rasterisers, in the
 * ray's shear plane, where the ray is the point (0, 0): an edge whose edge
 * function is exactly zero claims the ray only if the ray, moved by an
 * infinitesimal e w with w = (-1, -delta) (delta infinitesimal in turn),
 * lies on the triangle's side of it.  With d the edge's direction as the
 * triangle winds round its inside (p -> q where the edge function of
 * (p, q) has the sign s of the others, reversed if s < 0), that side is
 * cross(d, w) > 0, which is d.y > 0, or d.y == 0 and d.x < 0.
 *
 * Why it is exact: every triangle decides as if the ray were that moved
 * ray, and the moved ray passes through no edge or vertex, so it crosses
 * each sheet of surface around the shared point exactly once (or a fold,
 * a silhouette, twice or not at all, as rays next to it do).  It needs
 * only what the watertight test already guarantees: each shear-space
 * vertex is computed once per ray, the same bits in every triangle; the
 * edge function of (q, p) is exactly the negation of (p, q)'s, in float
 * and in the double fallback (products of floats are exact in double),
 * so neighbours agree on which edges are exactly zero; and d.x, d.y are
 * float differences of the same vertices, whose signs are exact.  Two
 * triangles on either side of a shared edge wind it in opposite
 * directions, so exactly one of them claims it; around a vertex the moved
 * ray lies in exactly one triangle's corner.  It costs nothing unless an
 * edge function is exactly zero (the fallback branch), and only the
 * crossing count takes it: closest-hit and opaque shadow tests keep the
 * closed test, so no image or opaque ray changes. */
static inline int woop_edge_claims(woop_vert p, woop_vert q, float s)
{
    float dx = s * (q.x - p.x), dy = s * (q.y - p.y);
    return dy > 0 || (dy == 0 && dx < 0);
}

/* The end of the test, from the edge functions on. */
static FORCE_INLINE int woop_finish(woop_vert a, woop_vert b, woop_vert c, const ray_ctx *r, float tmin,
                                    float tmax, hit_rec *h, float U, float V, float W)
{
    float det, T, inv;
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

/* woop_hit_rule once an edge function is exactly zero and the half-open
 * rule applies (planar.c), from the triangle's vertices pa, pb, pc
 * (sheared again, to the same bits): out of line and handed only
 * pointers, so the common path of the crossing test keeps nothing more
 * than the closed test's. */
int rti_woop_hit_half_open(const rt_vec3 *pa, const rt_vec3 *pb, const rt_vec3 *pc, const ray_ctx *r, float tmin,
                       float tmax, hit_rec *h);

/* Triangle (a, b, c) in shear space: 1 and t, u, v on a hit in (tmin, tmax).
 * U, V, W are the edge functions of (b, c), (c, a), (a, b); if one of them
 * is exactly zero, all three are redone in double.  once = 1 (a constant:
 * each caller gets its own copy) then applies the half-open rule above to
 * the edges that are still exactly zero; pa, pb, pc are the vertices a, b,
 * c were sheared from (unused when once = 0). */
static FORCE_INLINE int woop_hit_rule(woop_vert a, woop_vert b, woop_vert c, const rt_vec3 *pa,
                                      const rt_vec3 *pb, const rt_vec3 *pc, const ray_ctx *r, float tmin,
                                      float tmax, hit_rec *h, int once)
{
    float U = woop_edge(c, b), V = woop_edge(a, c), W = woop_edge(b, a);
    if (U == 0.0f || V == 0.0f || W == 0.0f) {
        if (once) return rti_woop_hit_half_open(pa, pb, pc, r, tmin, tmax, h);
        U = woop_edge_d(c, b);
        V = woop_edge_d(a, c);
        W = woop_edge_d(b, a);
    }
    return woop_finish(a, b, c, r, tmin, tmax, h, U, V, W);
}

/* The closed test: rays through shared edges and vertices hit every
 * triangle there (closest hit, opaque shadows). */
static inline int woop_hit(woop_vert a, woop_vert b, woop_vert c, const ray_ctx *r,
                           float tmin, float tmax, hit_rec *h)
{
    return woop_hit_rule(a, b, c, NULL, NULL, NULL, r, tmin, tmax, h, 0);
}

/* ---- kernels: 1 and fill *h (t, u, v) on a hit in (tmin, tmax) */
/* Both roots (t0 <= t1) of the ray/sphere equation; 0 if the line misses. */
int rti_sphere_roots(const prim_sphere *p, const ray_ctx *r, float *t0, float *t1);
int rti_sphere_intersect(const prim_sphere *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
/* All roots in (tmin, tmax) as the shadow pass needs them: count of them. */
int rti_sphere_crossings(const prim_sphere *p, const ray_ctx *r, float tmin, float tmax);
void rti_sphere_bounds(const prim_sphere *p, bvh_box *b);
rt_vec3 rti_sphere_normal(const prim_sphere *p, rt_vec3 point);

int rti_plane_intersect(const prim_plane *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);

int rti_triangle_intersect(const prim_triangle *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
/* rti_triangle_intersect with the half-open rule (woop_hit_rule): how many
 * times (0 or 1) the ray crosses the triangle, for the shadow
 * transmittance product, so that a ray through an edge or vertex shared
 * by several triangles crosses the surface there once. */
int rti_triangle_crossing(const prim_triangle *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
void rti_triangle_bounds(const prim_triangle *p, bvh_box *b);
rt_vec3 rti_triangle_geom_normal(const prim_triangle *p);
/* Its body, inline for the hit completions that compute it (the same
 * operations, so the same bits as rti_triangle_geom_normal's). */
static inline rt_vec3 triangle_geom_normal(const prim_triangle *p)
{
    return v_norm(v_cross(v_sub(p->v1, p->v0), v_sub(p->v2, p->v0)));
}

/* The even-odd test of a polygon kept whole and not a star. */
int rti_polygon_intersect(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r,
                      float tmin, float tmax, hit_rec *h);
void rti_polygon_bounds(const prim_polygon *p, const rt_vec3 *pool, bvh_box *b);
/* ---- planar.c: 2D geometry shared by the polygon kinds and scene.c */
/* The axis the normal projects most onto: the 2D tests drop it. */
int rti_polygon_drop_axis(rt_vec3 normal);
/* p on the other two axes, in a fixed order per drop (right-handed). */
static inline void polygon_project(rt_vec3 p, int drop, float *x, float *y)
{
    if (drop == 0) { *x = p.y; *y = p.z; }
    else if (drop == 1) { *x = p.z; *y = p.x; }
    else { *x = p.x; *y = p.y; }
}
/* 1 if point q lies inside polygon v (even-odd rule) projected along drop. */
int rti_polygon_contains(const rt_vec3 *v, uint32_t n, int drop, rt_vec3 q);
/* Newell's normal (unnormalised; length = 2 * area). */
rt_vec3 rti_polygon_newell(const rt_vec3 *v, int32_t n);
#define POLYGON_EAR_MAX 1024   /* larger polygons keep the point-in-polygon test */
/* Triangulates a simple polygon into tri (3 * (n - 2) indices); returns
 * the triangle count, or -1 if not simple or too large. */
int32_t rti_polygon_triangulate(const rt_vec3 *v, int32_t n, rt_vec3 normal, uint16_t *tri);
/* 1 and the centre if the polygon is star-shaped around its vertex mean. */
int rti_polygon_star_centre(const rt_vec3 *v, int32_t n, rt_vec3 normal, rt_vec3 *centre);

/* ---- star.c: star polygons, one primitive for a fan of wedges */
#define STAR_MIN_VERTICES 8    /* fewer: triangles are cheaper */
/* A star's pool entries: the centre, its n vertices, and the unit normal
 * of each wedge as rti_triangle_geom_normal gives it for the fan triangle
 * (a hit needs it; its sqrt and division were the longest part of
 * rt_intersect on gears). */
#define STAR_POOL(n) (2u * (uint32_t)(n) + 1u)
/* 1, the centre and the half-turn vertex if the polygon is stored as one
 * star (n >= STAR_MIN_VERTICES, star-shaped, winding once round c). */
int rti_star_setup(const rt_vec3 *v, int32_t n, rt_vec3 normal, rt_vec3 *centre, uint32_t *half);
/* dev and graze from the vertices and the centre (n, d and count set). */
void rti_star_tolerances(prim_polygon *p, const rt_vec3 *v, rt_vec3 c);
int rti_star_intersect(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
/* rti_star_intersect with every wedge decided by the half-open rule: a ray
 * through a rim edge or vertex shared with a neighbour crosses one of the
 * two (woop_hit_rule). */
int rti_star_crossing(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
/* 1 if the ray meets the star in (tmin, tmax): rti_star_intersect's answer,
 * faster for rays through the inner disk (shadow rays). */
int rti_star_occludes(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin, float tmax);
/* Every wedge, as the fan of triangles it stands for would be tested. */
int rti_star_scan(const prim_polygon *p, const rt_vec3 *pool, const ray_ctx *r, float tmin, float tmax, hit_rec *h);

int rti_cone_intersect(const prim_cone *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
int rti_cone_crossings(const prim_cone *p, const ray_ctx *r, float tmin, float tmax);
void rti_cone_bounds(const prim_cone *p, bvh_box *b);
void rti_cone_part_bounds(const prim_cone *p, double a, double b, bvh_box *box);
rt_vec3 rti_cone_normal(const prim_cone *p, rt_vec3 point);

/* ---- hit completion, per kind: the point on the surface and its normals
 * (hit.c does the rest, the same for every kind). */
typedef struct {
    rt_vec3 p;          /* on entry o + t d; on return the point on the surface */
    rt_vec3 ng, ns;     /* geometric normal; shading normal if smooth */
    int smooth;         /* ns differs from ng: only interpolated normals */
    int32_t material;   /* set by kind_surface; a mesh's per triangle */
    int32_t primitive;  /* rt_hit's primitive, u, v, tex_u, tex_v, has_tex: */
    float u, v;         /*   0 on entry, set by the kinds that have them */
    float tex_u, tex_v;
    int32_t has_tex;
} hit_surface;
/* (1 - u - v) a + u b + v c, in this order of operations (the shading of
 * triangles and star wedges depends on the bits). */
static inline rt_vec3 blend3(rt_vec3 a, rt_vec3 b, rt_vec3 c, float u, float v)
{
    return v_add(v_scale(a, 1.0f - u - v), v_add(v_scale(b, u), v_scale(c, v)));
}
void rti_sphere_surface(const prim_sphere *p, const hit_rec *h, hit_surface *o);
void rti_plane_surface(const prim_plane *p, hit_surface *o);
void rti_triangle_surface(const prim_triangle *p, const rt_vec3 *normals, const hit_rec *h, hit_surface *o);
void rti_polygon_surface(const prim_polygon *p, hit_surface *o);
void rti_star_surface(const prim_polygon *p, const rt_vec3 *pool, const hit_rec *h, hit_surface *o);
void rti_cone_surface(const prim_cone *p, const hit_rec *h, hit_surface *o);

#endif
