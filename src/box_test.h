/* box_test.h -- the slab test of a wide node's child boxes against one
 * ray, shared by the scene's tree walk (bvh_traverse.c) and the meshes'
 * (mesh_traverse.c); both are compiled twice (SSE2 or scalar, and AVX2),
 * and the three forms perform the same IEEE operations per box.
 * Include after the layer headers, in one of those files only. */
#ifndef WHITTED_BOX_TEST_H
#define WHITTED_BOX_TEST_H

#if CONFIG_AVX2 && NODE_W == 8
#include <immintrin.h>
#define USE_AVX 1
#elif CONFIG_SSE2
#include <emmintrin.h>
#define USE_SSE 1
#endif

/* The ray as the box test wants it, set up once per traversal: origin
 * and inverse direction broadcast to all lanes, entry/exit rows. */
typedef struct {
#if defined(USE_AVX)
    __m256 ox, oy, oz, ix, iy, iz;
#elif defined(USE_SSE)
    __m128 ox, oy, oz, ix, iy, iz;
#endif
    const ray_ctx *r;
    int nx, ny, nz, fx, fy, fz;
} box_ray;

static inline void box_ray_init(box_ray *b, const ray_ctx *r)
{
#if defined(USE_AVX)
    b->ox = _mm256_set1_ps(r->o.x); b->oy = _mm256_set1_ps(r->o.y); b->oz = _mm256_set1_ps(r->o.z);
    b->ix = _mm256_set1_ps(r->inv.x); b->iy = _mm256_set1_ps(r->inv.y); b->iz = _mm256_set1_ps(r->inv.z);
#elif defined(USE_SSE)
    b->ox = _mm_set1_ps(r->o.x); b->oy = _mm_set1_ps(r->o.y); b->oz = _mm_set1_ps(r->o.z);
    b->ix = _mm_set1_ps(r->inv.x); b->iy = _mm_set1_ps(r->inv.y); b->iz = _mm_set1_ps(r->inv.z);
#endif
    b->r = r;
    b->nx = r->near[0]; b->ny = r->near[1]; b->nz = r->near[2];
    b->fx = 3 - b->nx; b->fy = 5 - b->ny; b->fz = 7 - b->nz;   /* 0<->3, 1<->4, 2<->5 */
}

/* Bit i set if child box i is hit in [tmin, tmax] and slot i is not empty;
 * tn[i] its entry t.  Empty slots are excluded by index too: a ray with a
 * NaN or Inf origin (from a hit point past float range) ignores the NaN
 * slab distances and "hits" them (found by tools/fuzz/fuzz_api).  AVX
 * tests all eight slots at once, SSE four at a time, the scalar path one:
 * the same operations per slot, so the same bits. */
static inline int box_test(const wide_node *n, const box_ray *b, float tmin, float tmax, float tn[NODE_W])
{
#if defined(USE_AVX)
    __m256 t0 = _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n->b[b->nz]), b->oz), b->iz),
                _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n->b[b->ny]), b->oy), b->iy),
                _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n->b[b->nx]), b->ox), b->ix),
                              _mm256_set1_ps(tmin))));
    __m256 t1 = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n->b[b->fz]), b->oz), b->iz),
                _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n->b[b->fy]), b->oy), b->iy),
                _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n->b[b->fx]), b->ox), b->ix),
                              _mm256_set1_ps(tmax))));
    __m256i empty = _mm256_cmpeq_epi32(_mm256_loadu_si256((const __m256i *)(const void *)n->child),
                                       _mm256_set1_epi32(-1));
    _mm256_storeu_ps(tn, t0);
    return _mm256_movemask_ps(_mm256_andnot_ps(_mm256_castsi256_ps(empty),
                              _mm256_cmp_ps(t0, _mm256_mul_ps(t1, _mm256_set1_ps(SLAB_ROBUST)), _CMP_LE_OQ)));
#elif defined(USE_SSE)
    int g, mask = 0;
    for (g = 0; g < NODE_W; g += 4) {
        __m128 t0 = _mm_max_ps(_mm_mul_ps(_mm_sub_ps(_mm_load_ps(n->b[b->nz] + g), b->oz), b->iz),
                    _mm_max_ps(_mm_mul_ps(_mm_sub_ps(_mm_load_ps(n->b[b->ny] + g), b->oy), b->iy),
                    _mm_max_ps(_mm_mul_ps(_mm_sub_ps(_mm_load_ps(n->b[b->nx] + g), b->ox), b->ix),
                               _mm_set1_ps(tmin))));
        __m128 t1 = _mm_min_ps(_mm_mul_ps(_mm_sub_ps(_mm_load_ps(n->b[b->fz] + g), b->oz), b->iz),
                    _mm_min_ps(_mm_mul_ps(_mm_sub_ps(_mm_load_ps(n->b[b->fy] + g), b->oy), b->iy),
                    _mm_min_ps(_mm_mul_ps(_mm_sub_ps(_mm_load_ps(n->b[b->fx] + g), b->ox), b->ix),
                               _mm_set1_ps(tmax))));
        __m128i empty = _mm_cmpeq_epi32(_mm_loadu_si128((const __m128i *)(const void *)(n->child + g)),
                                        _mm_set1_epi32(-1));
        _mm_storeu_ps(tn + g, t0);
        mask |= _mm_movemask_ps(_mm_andnot_ps(_mm_castsi128_ps(empty),
                                              _mm_cmple_ps(t0, _mm_mul_ps(t1, _mm_set1_ps(SLAB_ROBUST))))) << g;
    }
    return mask;
#else
    const ray_ctx *r = b->r;
    int i, mask = 0;
    for (i = 0; i < NODE_W; i++) {
        float t0 = slab_max((n->b[b->nz][i] - r->o.z) * r->inv.z,
                            slab_max((n->b[b->ny][i] - r->o.y) * r->inv.y,
                                     slab_max((n->b[b->nx][i] - r->o.x) * r->inv.x, tmin)));
        float t1 = slab_min((n->b[b->fz][i] - r->o.z) * r->inv.z,
                            slab_min((n->b[b->fy][i] - r->o.y) * r->inv.y,
                                     slab_min((n->b[b->fx][i] - r->o.x) * r->inv.x, tmax)));
        tn[i] = t0;
        if (t0 <= t1 * SLAB_ROBUST && n->child[i] != NO_REF) mask |= 1 << i;
    }
    return mask;
#endif
}

#endif
