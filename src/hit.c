/* hit.c -- from the kernels' compact hit record to the full rt_hit:
 * point, normals facing the incoming ray, ids.  Done once per hit kept,
 * never per test.  The point, normals and material come from the kind's
 * own file (kind_surface); what is the same for every kind is here. */
#include <string.h>
#include "kind.h"
#if CONFIG_SSE2
#include <emmintrin.h>
#endif

/* The normals' sanity test: unit vectors pass, vanished or blown-up ones
 * (below) do not. */
static FORCE_INLINE int unit_range(rt_vec3 n) { return v_dot(n, n) > 0.25f && v_dot(n, n) < 4.0f; }

/* rt_hit's inside, geom_normal and normal from a geometric normal that
 * passed unit_range (and the shading normal ns if smooth). */
static FORCE_INLINE void facing(const ray_ctx *r, rt_vec3 ng, int smooth, rt_vec3 ns, rt_hit *out)
{
    out->inside = v_dot(ng, r->d) > 0;
    if (out->inside) ng = v_neg(ng);
    if (smooth) {
        if (!unit_range(ns)) ns = ng;
        /* Interpolated normals may lean past the horizon; flip them to the
         * side of the geometric normal so shading stays on the lit side. */
        else if (v_dot(ns, ng) < 0) ns = v_neg(ns);
    } else ns = ng;     /* what the flip above gives a flat normal: the same bits */
    out->geom_normal = ng;
    out->normal = ns;
}

/* The fields no kind but meshes and textures sets (what a cleared
 * hit_surface gives them). */
static FORCE_INLINE void plain_fields(rt_hit *out, float u, float v)
{
    out->primitive = 0;
    out->u = u; out->v = v;
    out->tex_u = out->tex_v = 0.0f;
    out->has_tex = 0;
}

/* What is the same for every kind, from the kind's surface o. */
static FORCE_INLINE void complete(const ray_ctx *r, const hit_rec *h, const hit_surface *o, int32_t object,
                                  rt_hit *out)
{
    rt_vec3 ng = o->ng, ns = o->ns;
    /* A normal that vanished or blew up in float faces the ray instead: a
     * sphere hit from ~1e8 radii away lands on its centre, geometry under
     * ~1e-19 underflows |n|^2, barycentrics of a near-degenerate smooth
     * triangle overflow the interpolated normal (all found by
     * tools/fuzz/fuzz_api).  Unit normals pass both tests. */
    if (!unit_range(ng)) ng = v_norm(v_neg(r->d));
    out->t = h->t;
    out->point = o->p;
    facing(r, ng, o->smooth, ns, out);
    out->object = object;
    out->material = o->material;
    out->kind = REF_KIND(h->ref) == REF_KIND_INSTANCE ? RT_KIND_MESH : REF_KIND(h->ref);
    out->primitive = o->primitive;
    out->u = o->u; out->v = o->v;
    out->tex_u = o->tex_u; out->tex_v = o->tex_v;
    out->has_tex = o->has_tex;
}

#if !CONFIG_SSE2
/* v_norm(n), then complete()'s unit_range fallback: v_norm's fast path
 * gives a unit vector to a few ulps, which passes the test, so only the
 * other path takes it. */
static FORCE_INLINE rt_vec3 unit_normal(rt_vec3 n, const ray_ctx *r)
{
    float l2 = v_dot(n, n);
    if (l2 >= FLT_MIN && l2 <= FLT_MAX) return v_scale(n, 1.0f / sqrtf(l2));
    n = v_norm(n);
    return unit_range(n) ? n : v_norm(v_neg(r->d));
}

/* A hit on a triangle added alone, the kind most scenes are made of:
 * kind_triangle_surface and complete() written out for it, straight from
 * its block lane (no prim_triangle gathered and handed over, no surface
 * record cleared and copied).  The same operations, so the same bits: the
 * point is blend3, ng is triangle_geom_normal (unit_normal). */
static FORCE_INLINE void triangle_complete(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out)
{
    const triangle_rec *q = &s->triangles[REF_INDEX(h->ref)];
    const tri4_block *b = tri4_at(s, q->at);
    const int l = lane_at(q->at);
    const float u = h->u, v = h->v;
    rt_vec3 a = v3(b->v[0][l], b->v[1][l], b->v[2][l]);
    rt_vec3 e1 = v_sub(v3(b->v[3][l], b->v[4][l], b->v[5][l]), a);
    rt_vec3 e2 = v_sub(v3(b->v[6][l], b->v[7][l], b->v[8][l]), a);
    rt_vec3 ng = unit_normal(v_cross(e1, e2), r), ns = ng;
    out->t = h->t;
    out->point = blend3(a, v3(b->v[3][l], b->v[4][l], b->v[5][l]), v3(b->v[6][l], b->v[7][l], b->v[8][l]), u, v);
    if (q->normals >= 0) {
        const rt_vec3 *nv = &s->normals[3 * (size_t)q->normals];
        ns = v_norm(blend3(nv[0], nv[1], nv[2], u, v));
    }
    facing(r, ng, q->normals >= 0, ns, out);
    out->object = q->object;
    out->material = q->material;
    out->kind = RT_KIND_TRIANGLE;
    plain_fields(out, u, v);
}
#endif

#if CONFIG_SSE2
/* triangle_complete with a vector per rt_vec3 (x, y, z, 0): each lane
 * performs the scalar code's operation on that component, and the sums
 * of dot products add x, y, z in its order, so the bits are the same
 * (make test-scalar compares the two); what the scalar code does on an
 * unusual normal (v_norm's slow path, unit_range failing) it does here by
 * the scalar functions themselves. */
#define SHUF3(v, a, b, c) _mm_shuffle_ps((v), (v), _MM_SHUFFLE(3, (c), (b), (a)))
static FORCE_INLINE __m128 lane3(const float (*row)[4], int l)
{
    return _mm_movelh_ps(_mm_unpacklo_ps(_mm_load_ss(&row[0][l]), _mm_load_ss(&row[1][l])), _mm_load_ss(&row[2][l]));
}
static FORCE_INLINE __m128 load3(const rt_vec3 *p)
{
    return _mm_movelh_ps(_mm_unpacklo_ps(_mm_load_ss(&p->x), _mm_load_ss(&p->y)), _mm_load_ss(&p->z));
}
static FORCE_INLINE rt_vec3 vec3_of(__m128 a)
{
    float f[4];
    _mm_storeu_ps(f, a);
    return v3(f[0], f[1], f[2]);
}
static FORCE_INLINE float dot3(__m128 a, __m128 b)
{
    __m128 m = _mm_mul_ps(a, b);
    return _mm_cvtss_f32(_mm_add_ss(_mm_add_ss(m, SHUF3(m, 1, 1, 1)), _mm_movehl_ps(m, m)));
}
/* v_norm's fast path, or 0 and *n untouched when it would take the slow one. */
static FORCE_INLINE int norm3(__m128 *n)
{
    float l2 = dot3(*n, *n);
    if (!(l2 >= FLT_MIN && l2 <= FLT_MAX)) return 0;
    *n = _mm_mul_ps(*n, _mm_set1_ps(1.0f / sqrtf(l2)));
    return 1;
}
static FORCE_INLINE __m128 blend3_sse(__m128 a, __m128 b, __m128 c, float u, float v)
{
    return _mm_add_ps(_mm_mul_ps(a, _mm_set1_ps(1.0f - u - v)),
                      _mm_add_ps(_mm_mul_ps(b, _mm_set1_ps(u)), _mm_mul_ps(c, _mm_set1_ps(v))));
}
static FORCE_INLINE void triangle_complete_sse(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out)
{
    const triangle_rec *q = &s->triangles[REF_INDEX(h->ref)];
    const tri4_block *b = tri4_at(s, q->at);
    const int l = lane_at(q->at);
    const float u = h->u, v = h->v;
    const __m128 sign = _mm_set1_ps(-0.0f);
    __m128 a = lane3(&b->v[0], l), e1 = _mm_sub_ps(lane3(&b->v[3], l), a), e2 = _mm_sub_ps(lane3(&b->v[6], l), a);
    __m128 ng = _mm_sub_ps(_mm_mul_ps(SHUF3(e1, 1, 2, 0), SHUF3(e2, 2, 0, 1)),
                           _mm_mul_ps(SHUF3(e1, 2, 0, 1), SHUF3(e2, 1, 2, 0)));
    __m128 d = load3(&r->d), ns;
    if (!norm3(&ng)) {
        rt_vec3 n = v_norm(vec3_of(ng));
        if (!unit_range(n)) n = v_norm(v_neg(r->d));
        ng = load3(&n);
    }
    out->t = h->t;
    out->point = vec3_of(blend3_sse(a, lane3(&b->v[3], l), lane3(&b->v[6], l), u, v));
    out->inside = dot3(ng, d) > 0;
    if (out->inside) ng = _mm_xor_ps(ng, sign);
    ns = ng;
    if (q->normals >= 0) {
        const rt_vec3 *nv = &s->normals[3 * (size_t)q->normals];
        __m128 m = blend3_sse(load3(&nv[0]), load3(&nv[1]), load3(&nv[2]), u, v);
        if (norm3(&m)) ns = dot3(m, ng) < 0 ? _mm_xor_ps(m, sign) : m;
        else {
            rt_vec3 n = v_norm(vec3_of(m));
            if (unit_range(n)) ns = v_dot(n, vec3_of(ng)) < 0 ? _mm_xor_ps(load3(&n), sign) : load3(&n);
        }
    }
    out->geom_normal = vec3_of(ng);
    out->normal = vec3_of(ns);
    out->object = q->object;
    out->material = q->material;
    out->kind = RT_KIND_TRIANGLE;
    plain_fields(out, u, v);
}
#undef SHUF3
#endif

/* A sphere's hit, the same way (kind_sphere_surface and complete()). */
static FORCE_INLINE void sphere_complete(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out)
{
    const uint32_t i = REF_INDEX(h->ref);
    const sphere_rec *q = &s->spheres[i];
    const sph4_block *b = sph4_at(s, q->at);
    const int l = lane_at(q->at);
    /* the ids by the scene's rule (scene_layout.h), read before out is written */
    const int32_t object = sphere_object_lane(s, i), material = sphere_material_lane(s, i);
    rt_vec3 c = v3(b->c[0][l], b->c[1][l], b->c[2][l]);
    rt_vec3 ng = v_norm(v_sub(v_madd(r->o, r->d, h->t), c));
    out->t = h->t;
    out->point = v_madd(c, ng, fabsf(b->r[l]));
    if (!unit_range(ng)) ng = v_norm(v_neg(r->d));
    facing(r, ng, 0, ng, out);
    out->object = object;
    out->material = material;
    out->kind = RT_KIND_SPHERE;
    plain_fields(out, 0.0f, 0.0f);
}

void rti_hit_complete(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out)
{
    hit_surface o;
    if (REF_KIND(h->ref) == RT_KIND_TRIANGLE) {
#if CONFIG_SSE2
        triangle_complete_sse(s, r, h, out);
#else
        triangle_complete(s, r, h, out);
#endif
        return;
    }
    if (REF_KIND(h->ref) == RT_KIND_SPHERE) {
        sphere_complete(s, r, h, out);
        return;
    }
    memset(&o, 0, sizeof o);
    o.p = v_madd(r->o, r->d, h->t);
    kind_surface(s, h, &o);
    complete(r, h, &o, kind_object(s, h->ref), out);
}

/* A hit on a mesh itself (REF_KIND_MESH: the one-mesh scene's queries):
 * the same fields, bit for bit, without the switches over kinds (the
 * mesh's surface sets the point and the material itself), and
 * rt_hit.mesh. */
void rti_hit_complete_mesh(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out)
{
    hit_surface o;
    const prim_mesh *m = &s->meshes[REF_INDEX(h->ref)];
    memset(&o, 0, sizeof o);
    rti_mesh_surface(s, m, h, &o);
    complete(r, h, &o, m->object, out);
    out->mesh = m->object;
}

/* rt_hit.mesh, for the queries only (shading never reads it, so a render
 * pays nothing for it). */
int32_t rti_hit_mesh(const rt_scene *s, const hit_rec *h)
{
    if (REF_KIND(h->ref) != RT_KIND_MESH && REF_KIND(h->ref) != REF_KIND_INSTANCE) return -1;
    return hit_mesh(s, h)->object;
}
