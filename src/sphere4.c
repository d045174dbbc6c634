/* sphere4.c -- four spheres of a BVH leaf tested at once: the stable
 * ray/sphere roots of sphere.c (Haines et al., Ray Tracing Gems ch. 7,
 * 2019) on one SSE lane per sphere, centres and radii
 * structure-of-arrays in the leaf.
 *
 * Each lane performs exactly the IEEE operations of rti_sphere_roots in the
 * same order (sqrt and division are correctly rounded in SSE as in
 * scalar code), so the SSE path, the scalar path (-DWHITTED_SCALAR) and
 * rti_sphere_intersect agree bit for bit.  Which root counts is then decided
 * lane by lane in order with a shrinking tmax, as a sequential loop
 * would.  Also what the pool keeps of the spheres beside their lanes:
 * their object ids and materials (rti_sphere_ids_pack). */
#include <stddef.h>
#include <string.h>
#include "scene_layout.h"

#if CONFIG_SSE2
#include <emmintrin.h>
#define USE_SSE 1
#endif

void rti_sph4_fill(sph4_block *b, const rt_scene *s, const uint32_t *sph, int n)
{
    int lane;
    /* Empty lanes are masked by index. */
    for (lane = 0; lane < 4; lane++)
        sph4_lane_set(b, lane, lane < n ? &s->sphere_stage[sph[lane]] : NULL, lane < n ? sph[lane] : NO_REF);
}

/* A scene whose spheres took consecutive object ids (added one after the
 * other) and one material keeps neither per sphere: a field that breaks
 * the rule gets its array, one int32 a sphere. */
static uint32_t sphere_ids_put(rt_scene *s, size_t field)
{
    uint32_t i, at = s->pool_used;
    int32_t *a = (int32_t *)(void *)&s->pool[at];
    for (i = 0; i < s->used.spheres; i++)
        memcpy(&a[i], (const unsigned char *)&s->sphere_stage[i] + field, sizeof a[i]);
    s->pool_used += (s->used.spheres + 3) / 4;
    return at;
}

rt_status rti_sphere_ids_pack(rt_scene *s)
{
    uint32_t i, n = s->used.spheres;
    int objects = 1, materials = 1;
    const prim_sphere *p = s->sphere_stage;
    sphere_ids d;
    s->sphere_ids = NO_REF;
    if (!n) return RT_OK;
    d.object0 = p[0].object;
    d.material0 = p[0].material;
    for (i = 1; i < n; i++) {
        objects &= p[i].object == d.object0 + (int32_t)i;
        materials &= p[i].material == d.material0;
    }
    if (s->pool_cap - s->pool_used < 1 + (uint32_t)(2 - objects - materials) * ((n + 3) / 4))
        return RT_ERR_NO_MEMORY;   /* cannot happen: pool_bytes_needed */
    s->sphere_ids = s->pool_used++;
    d.objects_at = objects ? NO_REF : sphere_ids_put(s, offsetof(prim_sphere, object));
    d.materials_at = materials ? NO_REF : sphere_ids_put(s, offsetof(prim_sphere, material));
    memcpy(&s->pool[s->sphere_ids], &d, sizeof d);
    return RT_OK;
}

#ifdef USE_SSE
/* Both roots per lane (t0 <= t1, as rti_sphere_roots orders them); the mask
 * has the lanes whose line meets the sphere. */
static FORCE_INLINE int sph4_roots(const sph4_block *b, const ray_ctx *r, float t0[4], float t1[4])
{
    const __m128 zero = _mm_setzero_ps(), sign = _mm_set1_ps(-0.0f);
    __m128 dx = _mm_set1_ps(r->d.x), dy = _mm_set1_ps(r->d.y), dz = _mm_set1_ps(r->d.z);
    __m128 fx = _mm_sub_ps(_mm_set1_ps(r->o.x), _mm_load_ps(b->c[0]));
    __m128 fy = _mm_sub_ps(_mm_set1_ps(r->o.y), _mm_load_ps(b->c[1]));
    __m128 fz = _mm_sub_ps(_mm_set1_ps(r->o.z), _mm_load_ps(b->c[2]));
    __m128 rad = _mm_load_ps(b->r), rr = _mm_mul_ps(rad, rad);
    __m128 a = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    __m128 bb = _mm_xor_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(fx, dx), _mm_mul_ps(fy, dy)), _mm_mul_ps(fz, dz)), sign);
    __m128 s = _mm_div_ps(bb, a);
    __m128 gx = _mm_add_ps(fx, _mm_mul_ps(dx, s));
    __m128 gy = _mm_add_ps(fy, _mm_mul_ps(dy, s));
    __m128 gz = _mm_add_ps(fz, _mm_mul_ps(dz, s));
    __m128 gg = _mm_add_ps(_mm_add_ps(_mm_mul_ps(gx, gx), _mm_mul_ps(gy, gy)), _mm_mul_ps(gz, gz));
    __m128 disc = _mm_mul_ps(a, _mm_sub_ps(rr, gg));
    __m128 met = _mm_andnot_ps(_mm_cmplt_ps(disc, zero), _mm_castsi128_ps(_mm_cmpeq_epi32(
        _mm_cmpeq_epi32(_mm_loadu_si128((const __m128i *)(const void *)b->sph), _mm_set1_epi32(-1)),
        _mm_setzero_si128())));
    __m128 c, q, r0, r1, swap, qz;
    int m = _mm_movemask_ps(met);
    if (!m) return 0;
    c = _mm_sub_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(fx, fx), _mm_mul_ps(fy, fy)), _mm_mul_ps(fz, fz)), rr);
    /* copysignf(sqrtf(disc), b) */
    q = _mm_add_ps(bb, _mm_or_ps(_mm_andnot_ps(sign, _mm_sqrt_ps(disc)), _mm_and_ps(sign, bb)));
    r0 = _mm_div_ps(c, q);
    r1 = _mm_div_ps(q, a);
    swap = _mm_cmpgt_ps(r0, r1);
    qz = _mm_cmpeq_ps(q, zero);
    _mm_storeu_ps(t0, _mm_andnot_ps(qz, _mm_or_ps(_mm_and_ps(swap, r1), _mm_andnot_ps(swap, r0))));
    _mm_storeu_ps(t1, _mm_andnot_ps(qz, _mm_or_ps(_mm_and_ps(swap, r0), _mm_andnot_ps(swap, r1))));
    return m;
}
#endif

#ifndef USE_SSE
/* The root a sequential loop keeps for one sphere: the nearer one unless
 * the sphere shows only its inside. */
static inline int pick_root(int inside_only, float t0, float t1, float tmin, float tmax, float *t)
{
    if (!inside_only && t0 > tmin && t0 < tmax) { *t = t0; return 1; }
    if (t1 > tmin && t1 < tmax) { *t = t1; return 1; }
    return 0;
}

/* The lanes' roots in lane order with a shrinking tmax, as a sequential
 * loop over the spheres would pick them. */
static inline int pick_lanes(const sph4_block *b, const float t0[4], const float t1[4], int m, float tmin, float tmax,
                             hit_rec *h)
{
    int lane, found = 0;
    float t;
    for (lane = 0; m; lane++, m >>= 1)
        if ((m & 1) && pick_root(b->r[lane] < 0, t0[lane], t1[lane], tmin, tmax, &t)) {
            h->t = t;
            h->ref = REF_MAKE(RT_KIND_SPHERE, b->sph[lane]);
            tmax = t; found = 1;
        }
    if (found) h->u = h->v = 0.0f;
    return found;
}

/* rti_sphere_roots per lane, as the SSE path gives them (mask: the lanes whose
 * line meets their sphere). */
static int sph4_roots(const sph4_block *b, const rt_scene *s, const ray_ctx *r, float t0[4], float t1[4])
{
    int lane, m = 0;
    (void)s;
    for (lane = 0; lane < 4; lane++) {
        prim_sphere p;
        if (b->sph[lane] == NO_REF) continue;
        p.c = v3(b->c[0][lane], b->c[1][lane], b->c[2][lane]);
        p.r = fabsf(b->r[lane]);
        if (rti_sphere_roots(&p, r, &t0[lane], &t1[lane])) m |= 1 << lane;
    }
    return m;
}
#define ROOTS(b, s, r, t0, t1) sph4_roots(b, s, r, t0, t1)
#else
#define ROOTS(b, s, r, t0, t1) ((void)(s), sph4_roots(b, r, t0, t1))
#endif

#ifdef USE_SSE
/* pick_lanes without its loop: each lane's root as pick_root takes it
 * against tmax itself, then the least, the lower lane on equal t.  The
 * same answer: a root pick_root refuses once an earlier lane has lowered
 * tmax is not below that lane's (t1 >= t0), and one it would take there
 * is the least so far.  Mask: the lanes with a root in range. */
static FORCE_INLINE int sph4_candidates(const sph4_block *b, const float t0[4], const float t1[4], int m, float tmin,
                                        float tmax, float t[4])
{
    __m128 lo = _mm_set1_ps(tmin), hi = _mm_set1_ps(tmax), a = _mm_loadu_ps(t0), c = _mm_loadu_ps(t1);
    __m128 in0 = _mm_andnot_ps(_mm_cmplt_ps(_mm_load_ps(b->r), _mm_setzero_ps()),
                               _mm_and_ps(_mm_cmpgt_ps(a, lo), _mm_cmplt_ps(a, hi)));
    __m128 in1 = _mm_and_ps(_mm_cmpgt_ps(c, lo), _mm_cmplt_ps(c, hi));
    _mm_storeu_ps(t, _mm_or_ps(_mm_and_ps(in0, a), _mm_andnot_ps(in0, c)));
    return m & _mm_movemask_ps(_mm_or_ps(in0, in1));
}
#endif

int rti_sph4_closest(const sph4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    float t0[4], t1[4];
    int m = ROOTS(b, s, r, t0, t1);
#ifdef USE_SSE
    static const signed char low[16] = {0, 0, 1, 0, 2, 0, 1, 0, 3, 0, 1, 0, 2, 0, 1, 0};
    float t[4], bt;
    int best, l;
    if (!m || !(m = sph4_candidates(b, t0, t1, m, tmin, tmax, t))) return 0;
    best = low[m];
    bt = t[best];
    for (m &= m - 1; m; m &= m - 1) {
        l = low[m];
        best = t[l] < bt ? l : best;
        bt = t[l] < bt ? t[l] : bt;
    }
    h->t = bt;
    h->ref = REF_MAKE(RT_KIND_SPHERE, b->sph[best]);
    h->u = h->v = 0.0f;
    return 1;
#else
    return m ? pick_lanes(b, t0, t1, m, tmin, tmax, h) : 0;
#endif
}

int rti_sph4_any(const sph4_block *b, const rt_scene *s, const ray_ctx *r, float tmin, float tmax)
{
#ifdef USE_SSE
    float t0[4], t1[4], t[4];
    int m = ROOTS(b, s, r, t0, t1);
    return m && sph4_candidates(b, t0, t1, m, tmin, tmax, t) != 0;   /* any lane in range is a hit */
#else
    hit_rec h;
    return rti_sph4_closest(b, s, r, tmin, tmax, &h);
#endif
}
