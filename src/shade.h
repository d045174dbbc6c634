/* shade.h -- the shading layer: optics, ray offsets, the camera, random
 * numbers, light sampling and the ray tree. */
#ifndef WHITTED_SHADE_H
#define WHITTED_SHADE_H

#include "kind.h"

/* ---- optics.c */
/* r = i - 2 (i.n) n; inline for the shading loop, rti_optics_reflect is
 * the same out of line. */
static inline rt_vec3 optics_reflect(rt_vec3 i, rt_vec3 n)
{
    return v_madd(i, n, -2.0f * v_dot(i, n));
}
rt_vec3 rti_optics_reflect(rt_vec3 i, rt_vec3 n);
/* Refracts unit i through unit n (facing i) with eta = n1 / n2; 0 on total
 * internal reflection. */
int rti_optics_refract(rt_vec3 i, rt_vec3 n, float eta, rt_vec3 *t);
/* Snell: eta = n1/n2, cos_t^2 = 1 - eta^2 (1 - cos_i^2); total internal
 * reflection when that is negative (sin^2 theta_t > 1).  Inline for the
 * shading loop; rti_optics_refract is the same out of line. */
static inline int optics_refract(rt_vec3 i, rt_vec3 n, float eta, rt_vec3 *t)
{
    float ci = -v_dot(i, n);
    float k = 1.0f - eta * eta * (1.0f - ci * ci);
    if (k < 0) return 0;
    *t = v_norm(v_add(v_scale(i, eta), v_scale(n, eta * ci - sqrtf(k))));
    return 1;
}
float rti_optics_schlick(float cos_i, float n1, float n2);
float rti_optics_fresnel_exact(float cos_i, float n1, float n2);
/* Unit t, b with (t, b, n) orthonormal (Duff et al. 2017). */
void rti_optics_frame(rt_vec3 n, rt_vec3 *t, rt_vec3 *b);
/* The direction of (u, v) in [0, 1)^2 under a Phong lobe of exponent e
 * round unit n (frame t, b from rti_optics_frame): cos alpha = u^(1/(e+1)). */
rt_vec3 rti_optics_lobe(rt_vec3 n, rt_vec3 t, rt_vec3 b, float e, float u, float v);

/* ---- offset.c: where secondary rays start */
rt_vec3 rti_offset_ray_origin(rt_vec3 p, rt_vec3 n);
/* rti_offset_ray_origin inline, for the shading loop (offset.c says why
 * 2^-19 of the largest coordinate, at least 1e-30). */
static inline rt_vec3 offset_ray_origin(rt_vec3 p, rt_vec3 n)
{
    float e = (1.0f / 524288.0f) * v_maxabs(p);
    if (!(e > 1e-30f)) e = 1e-30f;
    return v_madd(p, n, e);
}

/* ---- camera.c */
typedef struct {
    rt_vec3 eye, w, u, v;       /* view axis, right, up (unit) */
    float pitch;                /* image-plane distance between pixel centres */
    float cx, cy;               /* image-plane position of the centre point */
    float hither;
    int ortho;                  /* parallel rays from the image plane through eye */
    float aperture;             /* lens radius; 0 = pinhole */
    float focal;                /* distance of the focal plane along w */
} camera_frame;
rt_status rti_camera_frame_init(const rt_camera *cam, int32_t w, int32_t h, int spd, camera_frame *f,
                            char *msg, size_t msg_size);
/* The pinhole ray (from f->eye) through (px, py): what the eye-ray bundles
 * use, which are never built for an orthographic camera. */
void rti_camera_frame_ray(const camera_frame *f, float px, float py, rt_vec3 *dir, float *tmin);
/* The pinhole rays through (px0 + i, py), i < n, as rti_camera_frame_ray
 * gives each, to the bit. */
void rti_camera_frame_row(const camera_frame *f, float px0, float py, int n, rt_vec3 *dirs, float *tmins);
/* Any kind: where the eye ray through (px, py) starts (the eye, or its
 * point on the orthographic image plane), its direction and tMin. */
void rti_camera_frame_eye_ray(const camera_frame *f, float px, float py, rt_vec3 *origin, rt_vec3 *dir, float *tmin);
/* The thin-lens ray of pinhole direction d (unit) from lens point (lx, ly)
 * of the unit disk: origin, unit direction, tMin. */
void rti_camera_lens_ray(const camera_frame *f, rt_vec3 d, float lx, float ly, rt_vec3 *o, rt_vec3 *dir, float *tmin);

/* ---- rng.c: small deterministic generator (seeded per pixel) */
typedef struct { uint32_t state; } rng_t;
uint32_t rti_rng_hash(uint32_t a, uint32_t b, uint32_t c);
float rti_rng_float(rng_t *g);

/* ---- light.c */
typedef struct {
    rt_vec3 point;       /* sample position (or far point for directional) */
    rt_vec3 dir;         /* unit, from the shading point to the sample */
    float dist;          /* shadow ray tMax; INFINITY for directional */
    rt_vec3 radiance;    /* incident intensity before visibility and cosine */
} light_sample;
/* Number of samples this light takes per shading point. */
int rti_light_sample_count(const rt_light *l, const rt_settings *set);
void rti_light_sample_get(const rt_light *l, const rt_settings *set, int k, int n,
                      float rot_u, float rot_v, rt_vec3 p, light_sample *out);
/* Sample k of n (a square number) in the unit square by st->light_sampling,
 * rotated or scrambled by (ru, rv) in [0, 1) (the per-point draw): the
 * samplers of area lights, shared by lens and glossy samples. */
void rti_sample_square(const rt_settings *st, int k, int n, float ru, float rv, float *u, float *v);
/* Shirley and Chiu's concentric map of [0, 1]^2 onto the unit disk. */
void rti_sample_concentric(float u, float v, float *x, float *y);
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

/* A scene's lights when every one is a point light without falloff (all
 * of SPD's), at most PLAIN_LIGHTS of them: positions as structure of
 * arrays, so that the shading loop sets up four shadow rays with one
 * square root and division per step instead of one each (shade.c,
 * direct_plain).  n = 0: other lights or more of them, and the general
 * loop runs.  lit: bit j set when light j's colour is not zero. */
#define PLAIN_LIGHTS 16
typedef struct {
    float x[PLAIN_LIGHTS], y[PLAIN_LIGHTS], z[PLAIN_LIGHTS];
    uint32_t lit;
    int n;
} plain_lights;
/* Fills *pl from s (n = 0 when the scene's lights are not all plain). */
void rti_light_plain_init(const rt_scene *s, plain_lights *pl);

/* ---- texture.c (materials with maps only) */
typedef struct {
    float u, v;
    rt_vec3 dpdu, dpdv;
} surface_uv;
float rti_texture_srgb_decode(uint8_t c);
/* Image lookup at texture coordinates (s, t), by the texture's filter and wrap. */
rt_vec3 rti_texture_image(const prim_texture *p, float s, float t);
float rti_texture_perlin(float x, float y, float z);
/* Colour of a texture at surface (u, v) and point p. */
rt_vec3 rti_texture_eval(const prim_texture *p, float u, float v, rt_vec3 point);
/* The documented (u, v) of a hit point and dp/du, dp/dv. */
void rti_texture_surface(const rt_scene *s, const hit_rec *h, const rt_hit *hit, surface_uv *o);
rt_vec3 rti_texture_clamp_normal(rt_vec3 n, rt_vec3 ng, rt_vec3 view);
/* m (a copy of the hit's material) with its maps applied and h->normal
 * bent by its bump or normal map. */
void rti_texture_shade(const rt_scene *s, const hit_rec *hr, rt_hit *h, rt_vec3 view, rt_material *m);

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
    const rt_settings *set;
    int max_depth;
    int shadows;
    int spd;
    shadow_cache *cache;        /* may be NULL; the only state shading writes */
    const plain_lights *plain;  /* may be NULL: the general light loop */
    int extended;               /* some material has a glossy lobe or a map */
} shade_ctx;
/* 1 if a material of s has a glossy lobe or a texture map: its rays need
 * the extended tree (shade.c). */
int rti_shade_scene_extended(const rt_scene *s);
/* Radiance along one eye ray; *rays gets the rays traced for it. */
rt_vec3 rti_shade_eye_ray(const shade_ctx *c, rt_vec3 o, rt_vec3 d, float tmin, rng_t *g,
                      rt_stats *stats, uint32_t *rays);

#endif
