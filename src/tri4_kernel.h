/* tri4_kernel.h -- the four-lane watertight triangle test of a
 * tri4_block, inline for triangle4.c (the scene's leaves) and
 * mesh_traverse.c (the meshes' leaves). */
#ifndef WHITTED_TRI4_KERNEL_H
#define WHITTED_TRI4_KERNEL_H

#if CONFIG_SSE2
#include <emmintrin.h>
/* Lanes hit in (tmin, tmax): mask; t, u, v per lane.  Lanes needing the
 * double-precision edge functions come back in *slow, untested. */
static FORCE_INLINE int tri4_sse(const tri4_block *b, const ray_ctx *r, float tmin, float tmax,
                    float t[4], float u[4], float v[4], int *slow)
{
    const int kx = r->kx, ky = r->ky, kz = r->kz;
    /* Indexed, not v_comp: the same values without two branches each
     * (as woop_vertex), once per block test. */
    const float o[3] = {r->o.x, r->o.y, r->o.z};
    __m128 okx = _mm_set1_ps(o[kx]), oky = _mm_set1_ps(o[ky]), okz = _mm_set1_ps(o[kz]);
    __m128 sx = _mm_set1_ps(r->sx), sy = _mm_set1_ps(r->sy), sz = _mm_set1_ps(r->sz);
    __m128 zero = _mm_setzero_ps();
    __m128 Az = _mm_sub_ps(_mm_load_ps(b->v[kz]), okz);
    __m128 Bz = _mm_sub_ps(_mm_load_ps(b->v[3 + kz]), okz);
    __m128 Cz = _mm_sub_ps(_mm_load_ps(b->v[6 + kz]), okz);
    __m128 Ax = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(b->v[kx]), okx), _mm_mul_ps(sx, Az));
    __m128 Ay = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(b->v[ky]), oky), _mm_mul_ps(sy, Az));
    __m128 Bx = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(b->v[3 + kx]), okx), _mm_mul_ps(sx, Bz));
    __m128 By = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(b->v[3 + ky]), oky), _mm_mul_ps(sy, Bz));
    __m128 Cx = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(b->v[6 + kx]), okx), _mm_mul_ps(sx, Cz));
    __m128 Cy = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(b->v[6 + ky]), oky), _mm_mul_ps(sy, Cz));
    __m128 U = _mm_sub_ps(_mm_mul_ps(Cx, By), _mm_mul_ps(Cy, Bx));
    __m128 V = _mm_sub_ps(_mm_mul_ps(Ax, Cy), _mm_mul_ps(Ay, Cx));
    __m128 W = _mm_sub_ps(_mm_mul_ps(Bx, Ay), _mm_mul_ps(By, Ax));
    __m128 valid = _mm_castsi128_ps(_mm_cmpeq_epi32(
        _mm_cmpeq_epi32(_mm_loadu_si128((const __m128i *)(const void *)b->tri), _mm_set1_epi32(-1)),
        _mm_setzero_si128()));
    __m128 zedge = _mm_or_ps(_mm_cmpeq_ps(U, zero), _mm_or_ps(_mm_cmpeq_ps(V, zero), _mm_cmpeq_ps(W, zero)));
    __m128 neg = _mm_or_ps(_mm_cmplt_ps(U, zero), _mm_or_ps(_mm_cmplt_ps(V, zero), _mm_cmplt_ps(W, zero)));
    __m128 pos = _mm_or_ps(_mm_cmpgt_ps(U, zero), _mm_or_ps(_mm_cmpgt_ps(V, zero), _mm_cmpgt_ps(W, zero)));
    __m128 det, T, inv, ok;
    int m;
    *slow = _mm_movemask_ps(_mm_and_ps(valid, zedge));
    ok = _mm_andnot_ps(zedge, valid);
    ok = _mm_andnot_ps(_mm_and_ps(neg, pos), ok);
    if (!_mm_movemask_ps(ok)) return 0;
    det = _mm_add_ps(_mm_add_ps(U, V), W);
    ok = _mm_andnot_ps(_mm_cmpeq_ps(det, zero), ok);
    Az = _mm_mul_ps(Az, sz); Bz = _mm_mul_ps(Bz, sz); Cz = _mm_mul_ps(Cz, sz);
    T = _mm_add_ps(_mm_add_ps(_mm_mul_ps(U, Az), _mm_mul_ps(V, Bz)), _mm_mul_ps(W, Cz));
    inv = _mm_div_ps(_mm_set1_ps(1.0f), det);
    T = _mm_mul_ps(T, inv);
    ok = _mm_and_ps(ok, _mm_and_ps(_mm_cmpgt_ps(T, _mm_set1_ps(tmin)), _mm_cmplt_ps(T, _mm_set1_ps(tmax))));
    m = _mm_movemask_ps(ok);
    if (m) {
        _mm_storeu_ps(t, T);
        _mm_storeu_ps(u, _mm_mul_ps(V, inv));
        _mm_storeu_ps(v, _mm_mul_ps(W, inv));
    }
    return m;
}

/* The lane of m (nonzero, four bits) with the least t, the lowest of
 * equal ones: what a loop over the lanes in order with a shrinking tmax
 * keeps.  Over the set bits only, by selects, so a block with one hit
 * lane (the common case) takes no data-dependent branch. */
static FORCE_INLINE int tri4_nearest_lane(int m, const float t[4])
{
    static const signed char low[16] = {0, 0, 1, 0, 2, 0, 1, 0, 3, 0, 1, 0, 2, 0, 1, 0};
    int best = low[m], l;
    float bt = t[best];
    for (m &= m - 1; m; m &= m - 1) {
        l = low[m];
        best = t[l] < bt ? l : best;
        bt = t[l] < bt ? t[l] : bt;
    }
    return best;
}
#endif

#endif
