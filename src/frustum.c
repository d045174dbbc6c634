/* frustum.c -- can any of a bundle of rays from one origin hit anything?
 *
 * Eye rays leave the eye together, and where a run of them misses the
 * scene (the sky around an object; three quarters of the SPD tetra image)
 * one test of the bundle can show it, so none of them needs a ray
 * context or a walk of its own.  The test is interval arithmetic over
 * the bundle (Wald, Ize, Kensler, Knoll and Parker, "Ray tracing
 * animated scenes using coherent grid traversal", 2006): on an axis
 * where every direction has the same sign, each ray's slab distance
 * (b - o) / d lies between (b - o) times the least and the greatest
 * inverse direction, because rounding is monotonic.  So the interval
 * test below is true whenever the per-ray slab test of any ray in the
 * bundle is (bvh_traverse.c, box_test, same SLAB_ROBUST factor): a bundle
 * it rejects everywhere is a bundle of misses, exactly. */
#include "scene_layout.h"

#if CONFIG_SSE2
#include <emmintrin.h>
#define USE_SSE 1
#endif

#define FRUSTUM_STACK 512
/* A bundle that grazes geometry can open many nodes before the answer
 * is known; past this many it is cheaper to let the rays go one by one
 * (tetra: a cap of VISIT_CAP took the test from 9% of the run to ~2%). */
#ifndef VISIT_CAP
#define VISIT_CAP 8
#endif
/* Each visit pops one node and pushes at most NODE_W: the stack holds
 * 1 + (NODE_W - 1) * VISIT_CAP entries at most (C99 has no static_assert). */
typedef char frustum_stack_fits[1 + (NODE_W - 1) * VISIT_CAP <= FRUSTUM_STACK ? 1 : -1];

typedef struct {
    float o[3], ilo[3], ihi[3];
    int near[3];                /* wide_node row of each axis' entry plane */
    int axes, axis[3];          /* axes on which all directions share a sign */
    float tmin;                 /* the least tmin of the bundle */
} bundle;

static void bundle_init(bundle *b, rt_vec3 o, const rt_vec3 *dirs, const float *tmins, int n)
{
    int a, i;
    b->o[0] = o.x; b->o[1] = o.y; b->o[2] = o.z;
    b->axes = 0;
    b->tmin = INFINITY;
    for (i = 0; i < n; i++) b->tmin = slab_min(tmins[i], b->tmin);
    for (a = 0; a < 3; a++) {
        float lo = INFINITY, hi = -INFINITY;
        for (i = 0; i < n; i++) {
            float d = v_comp(dirs[i], a);
            lo = slab_min(d, lo); hi = slab_max(d, hi);
        }
        /* Mixed signs, or a zero (or denormal) component whose inverse
         * is infinite: leave the axis out, which only loosens the test. */
        if (!(lo > 1e-30f || hi < -1e-30f)) continue;
        b->axis[b->axes++] = a;
        /* 1/d falls as d rises within one sign, and the division rounds
         * monotonically: these are exactly the least and greatest of the
         * rays' own 1.0f / d (ray_ctx_init). */
        b->ilo[a] = 1.0f / hi;
        b->ihi[a] = 1.0f / lo;
        b->near[a] = lo > 0 ? a : a + 3;
    }
}

/* Bit k set if some ray of the bundle may cross child box k: the least
 * entry and greatest exit of any ray of the bundle, per slot.  The SSE
 * and scalar forms perform the same operations. */
static int bundle_box_test(const wide_node *nd, const bundle *b)
{
    int j, k, mask = 0;
#if defined(USE_SSE)
    for (k = 0; k < NODE_W; k += 4) {
        __m128 t0 = _mm_set1_ps(b->tmin), t1 = _mm_set1_ps(INFINITY);
        __m128i empty = _mm_cmpeq_epi32(_mm_loadu_si128((const __m128i *)(const void *)(nd->child + k)),
                                        _mm_set1_epi32(-1));
        for (j = 0; j < b->axes; j++) {
            int a = b->axis[j], na = b->near[a], fa = na < 3 ? na + 3 : na - 3;
            __m128 o = _mm_set1_ps(b->o[a]), ilo = _mm_set1_ps(b->ilo[a]), ihi = _mm_set1_ps(b->ihi[a]);
            __m128 dn = _mm_sub_ps(_mm_load_ps(nd->b[na] + k), o), df = _mm_sub_ps(_mm_load_ps(nd->b[fa] + k), o);
            t0 = _mm_max_ps(_mm_min_ps(_mm_mul_ps(dn, ilo), _mm_mul_ps(dn, ihi)), t0);
            t1 = _mm_min_ps(_mm_max_ps(_mm_mul_ps(df, ilo), _mm_mul_ps(df, ihi)), t1);
        }
        mask |= _mm_movemask_ps(_mm_andnot_ps(_mm_castsi128_ps(empty),
                                              _mm_cmple_ps(t0, _mm_mul_ps(t1, _mm_set1_ps(SLAB_ROBUST))))) << k;
    }
#else
    float t0[NODE_W], t1[NODE_W];
    for (k = 0; k < NODE_W; k++) { t0[k] = b->tmin; t1[k] = INFINITY; }
    for (j = 0; j < b->axes; j++) {
        int a = b->axis[j], na = b->near[a], fa = na < 3 ? na + 3 : na - 3;
        float o = b->o[a], ilo = b->ilo[a], ihi = b->ihi[a];
        for (k = 0; k < NODE_W; k++) {
            float dn = nd->b[na][k] - o, df = nd->b[fa][k] - o;
            t0[k] = slab_max(slab_min(dn * ilo, dn * ihi), t0[k]);
            t1[k] = slab_min(slab_max(df * ilo, df * ihi), t1[k]);
        }
    }
    for (k = 0; k < NODE_W; k++)
        if (t0[k] <= t1[k] * SLAB_ROBUST && nd->child[k] != NO_REF) mask |= 1 << k;
#endif
    return mask;
}

int rti_frustum_bundle_misses(const rt_scene *s, rt_vec3 o, const rt_vec3 *dirs, const float *tmins, int n, rt_stats *stats)
{
    uint32_t stack[FRUSTUM_STACK];
    uint64_t visits = 0;
    int top = 0, reached = 0;
    bundle b;
    if (s->used.planes) return 0;      /* unbounded: not worth a test */
    if (!s->wide_count || n <= 0) return 1;
    bundle_init(&b, o, dirs, tmins, n);
    stack[top++] = 0;
    while (top > 0 && !reached) {
        if (visits == VISIT_CAP) { reached = 1; break; }
        const wide_node *nd = &s->wide[stack[--top]];
        int mask = bundle_box_test(nd, &b), k;
        visits++;
        for (k = 0; k < NODE_W; k++)
            if (mask & (1 << k)) {
                if (nd->count[k]) { reached = 1; break; }   /* a leaf: let the rays decide */
                stack[top++] = nd->child[k];
            }
    }
    if (stats) stats->node_visits += visits;
    return !reached;
}
