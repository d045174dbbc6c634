/* light.c -- light sampling.  Point and directional lights are one sample.
 * Area lights (rectangle, disk) are N x N samples per shading point, placed
 * on a regular grid (the lecture's grid of point lights), by stratified
 * jitter, as a Halton (2,3) set rotated per shading point (Cranley and
 * Patterson 1976), or as the Sobol' (0,2)-sequence with Owen scrambling
 * per shading point (Burley 2020), the default (rt_settings_default);
 * docs/accuracy.md compares their errors. */
#include "shade.h"

int rti_light_sample_count(const rt_light *l, const rt_settings *set)
{
    int n = l->samples > 0 ? l->samples : set->light_samples;
    if (l->kind == RT_LIGHT_RECT || l->kind == RT_LIGHT_DISK) return n * n;
    return 1;
}

static float halton(uint32_t i, uint32_t base)
{
    float f = 1.0f, r = 0.0f;
    while (i > 0) {
        f /= (float)base;
        r += f * (float)(i % base);
        i /= base;
    }
    return r;
}

static uint32_t reverse_bits(uint32_t x)
{
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
    return (x >> 16) | (x << 16);
}

/* Second Sobol' dimension, bits in reversed order (direction numbers
 * v_{i+1} = v_i ^ (v_i >> 1)); the first dimension is the bit reversal. */
static uint32_t sobol2_reversed(uint32_t i)
{
    uint32_t r = 0, v = 1u;
    for (; i; i >>= 1, v ^= v << 1)
        if (i & 1) r ^= v;
    return r;
}

/* Owen scrambling by hashing in reversed bit order (Laine and Karras
 * 2011; Burley, "Practical Hash-based Owen Scrambling", JCGT 2020). */
static uint32_t owen_reversed(uint32_t x, uint32_t seed)
{
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

/* Sample k of n in the unit square. */
void rti_sample_square(const rt_settings *set, int k, int n, float ru, float rv, float *u, float *v)
{
    int side = (int)(sqrtf((float)n) + 0.5f), i = k % side, j = k / side;
    switch (set->light_sampling) {
    case RT_SAMPLE_JITTER:
        *u = ((float)i + ru) / (float)side;
        *v = ((float)j + rv) / (float)side;
        return;
    case RT_SAMPLE_HALTON:
        /* One sample is not rotated (ru = rv = 0.5): take the centre, as
         * grid and jitter do, not Halton point 1 + 0.5 = the light's edge. */
        if (n == 1) { *u = *v = 0.5f; return; }
        *u = halton((uint32_t)k + 1, 2) + ru;
        *v = halton((uint32_t)k + 1, 3) + rv;
        if (*u >= 1.0f) *u -= 1.0f;
        if (*v >= 1.0f) *v -= 1.0f;
        return;
    case RT_SAMPLE_SOBOL: {
        if (n == 1) { *u = *v = 0.5f; return; }
        /* The first 2^m points of the (0,2)-sequence form a net: stratified
         * on every 2^a x 2^b grid with a + b = m, so at least as evenly as
         * jitter; Owen scrambling keeps that and decorrelates shading
         * points.  The seed comes from the per-point generator. */
        uint32_t s0 = (uint32_t)(ru * 16777216.0f) * 0x9e3779b9u, s1 = (uint32_t)(rv * 16777216.0f) * 0x85ebca6bu;
        uint32_t x = reverse_bits(owen_reversed((uint32_t)k, s0));        /* dim 0: van der Corput */
        uint32_t y = reverse_bits(owen_reversed(sobol2_reversed((uint32_t)k), s1));
        *u = (float)(x >> 8) * (1.0f / 16777216.0f);
        *v = (float)(y >> 8) * (1.0f / 16777216.0f);
        return;
    }
    default:
        *u = ((float)i + 0.5f) / (float)side;
        *v = ((float)j + 0.5f) / (float)side;
        return;
    }
}

/* Concentric square-to-disk map (Shirley and Chiu 1997): keeps the
 * stratification of the square. */
void rti_sample_concentric(float u, float v, float *x, float *y)
{
    float a = 2.0f * u - 1.0f, b = 2.0f * v - 1.0f, r, phi;
    const float q = 0.78539816339f;
    if (a == 0 && b == 0) { *x = *y = 0; return; }
    if (fabsf(a) > fabsf(b)) { r = a; phi = q * (b / a); }
    else { r = b; phi = 2.0f * q - q * (a / b); }
    *x = r * cosf(phi);
    *y = r * sinf(phi);
}

/* Sample k of n on an area light (rectangle or disk), seen from p.  Not
 * static, so the compiler keeps it out of line (a static function called
 * once is inlined): the point-light path of rti_light_sample_get then needs no
 * stack frame.  Hidden from the shared library like every non-rt_ name. */
void rti_light_area_sample(const rt_light *l, const rt_settings *set, int k, int n,
                       float ru, float rv, rt_vec3 p, light_sample *out);
void rti_light_area_sample(const rt_light *l, const rt_settings *set, int k, int n,
                       float ru, float rv, rt_vec3 p, light_sample *out)
{
    rt_vec3 q, nl, d;
    float area, dist, cosl, u, v;
    rti_sample_square(set, k, n, ru, rv, &u, &v);
    if (l->kind == RT_LIGHT_RECT) {
        rt_vec3 c = v_cross(l->u, l->v);
        q = v_add(l->position, v_add(v_scale(l->u, u), v_scale(l->v, v)));
        area = v_len(c);
        nl = v_scale(c, 1.0f / area);
    } else {
        rt_vec3 t = fabsf(l->u.x) < 0.9f ? v3(1, 0, 0) : v3(0, 1, 0);
        rt_vec3 a = v_norm(v_cross(l->u, t)), b = v_cross(l->u, a);
        float x, y;
        rti_sample_concentric(u, v, &x, &y);
        q = v_add(l->position, v_add(v_scale(a, x * l->radius), v_scale(b, y * l->radius)));
        area = 3.14159265358979f * l->radius * l->radius;
        nl = l->u;
    }
    d = v_sub(q, p);
    dist = v_len(d);
    out->point = q;
    out->dist = dist;
    out->dir = dist > 0 ? v_scale(d, 1.0f / dist) : nl;
    /* One-sided Lambertian emitter of radiance L: each of n samples stands
     * for area/n of it, E = L cos_l (A/n) / d^2 before the receiver cosine. */
    cosl = -v_dot(nl, out->dir);
    if (cosl <= 0 || dist <= 0) { out->radiance = v3(0, 0, 0); return; }
    out->radiance = v_scale(l->color, cosl * area / ((float)n * dist * dist));
}

void rti_light_sample_get(const rt_light *l, const rt_settings *set, int k, int n,
                      float ru, float rv, rt_vec3 p, light_sample *out)
{
    if (l->kind == RT_LIGHT_POINT) {
        light_sample_point(l, p, out);
        return;
    }
    if (l->kind == RT_LIGHT_DIRECTIONAL) {
        out->dir = v_neg(l->direction);
        out->dist = INFINITY;
        out->point = p;
        out->radiance = l->color;
        return;
    }
    rti_light_area_sample(l, set, k, n, ru, rv, p, out);
}

void rti_light_plain_init(const rt_scene *s, plain_lights *pl)
{
    uint32_t j;
    memset(pl, 0, sizeof *pl);
    if (s->used.lights > PLAIN_LIGHTS) return;
    for (j = 0; j < s->used.lights; j++) {
        const rt_light *l = &s->lights[j];
        if (l->kind != RT_LIGHT_POINT || l->falloff != RT_FALLOFF_NONE) return;
    }
    for (j = 0; j < s->used.lights; j++) {
        const rt_light *l = &s->lights[j];
        pl->x[j] = l->position.x;
        pl->y[j] = l->position.y;
        pl->z[j] = l->position.z;
        if (!v_is_zero(l->color)) pl->lit |= 1u << j;
    }
    pl->n = (int)s->used.lights;
}
