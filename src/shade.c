/* shade.c -- the Whitted shader as a loop over an explicit stack of
 * pending rays, each carrying its weight and depth; no C recursion.
 *
 * Stack bound: every popped ray pushes at most two children (reflected,
 * refracted) one level deeper, and the stack is used depth first, so it
 * never holds more than one waiting sibling per level plus the ray being
 * expanded: max_depth + 1 entries.  RT_MAX_DEPTH + 2 is therefore enough
 * for any accepted setting; the work, not the memory, grows as 2^depth.
 *
 * Model (the lecture's, per colour channel):
 *   L = ka La + sum_j S_j L_j (kd (n.s_j) + ks (v.r_j)^shininess)
 *       + kr L(reflected) + kt L(refracted)
 */
#include "internal.h"

enum { RAY_EYE, RAY_REFLECT, RAY_REFRACT };

typedef struct {
    rt_vec3 o, d, w;
    float tmin;
    int depth;
    int kind;
} pending;

/* Where a secondary ray leaving p towards side n (unit) starts, and its tMin. */
static rt_vec3 spawn_origin(const shade_ctx *c, rt_vec3 p, rt_vec3 n, float *tmin)
{
    switch (c->st->epsilon_mode) {
    case RT_EPS_FIXED:
        *tmin = c->st->epsilon;
        return p;
    case RT_EPS_RELATIVE:
        *tmin = c->st->epsilon * fmaxf(1.0f, v_maxabs(p));
        return p;
    default:
        *tmin = 0.0f;
        return offset_ray_origin(p, n);
    }
}

/* Direct light at a hit: ambient plus every light sample the surface faces,
 * times its shadow-ray visibility. */
static rt_vec3 direct_light(const shade_ctx *c, const rt_hit *h, const rt_material *m, rt_vec3 view,
                            rng_t *g, rt_stats *st)
{
    const rt_scene *s = c->scene;
    rt_vec3 L = v_mul(m->ambient, s->ambient);
    int has_spec = !v_is_zero(m->specular);
    uint32_t j;
    /* A surface with neither kd nor ks (a pure mirror or clear glass) gets
     * nothing from the lights: cast no shadow rays for it.  SPD mode keeps
     * them, as its procedure counts them. */
    if (!c->spd && !has_spec && v_is_zero(m->diffuse)) return L;
    for (j = 0; j < s->used.lights; j++) {
        const rt_light *l = &s->lights[j];
        int n = light_sample_count(l, c->st), k;
        float ru = 0.5f, rv = 0.5f;
        if (n > 1 && c->st->light_sampling >= RT_SAMPLE_HALTON) { ru = rng_float(g); rv = rng_float(g); }
        for (k = 0; k < n; k++) {
            light_sample ls;
            rt_vec3 vis = v3(1, 1, 1), contrib;
            float ndl, f;
            if (n > 1 && c->st->light_sampling == RT_SAMPLE_JITTER) { ru = rng_float(g); rv = rng_float(g); }
            light_sample_get(l, c->st, k, n, ru, rv, h->point, &ls);
            ndl = v_dot(h->normal, ls.dir);
            /* A light behind the surface cannot light it: no shadow ray
             * (SPD rule 10, and work that cannot change the image). */
            if (ndl <= 0 || v_is_zero(ls.radiance) || v_dot(h->geom_normal, ls.dir) <= 0) continue;
            if (c->shadows) {
                ray_ctx rc;
                float tmin, tmax;
                rt_vec3 o = spawn_origin(c, h->point, h->geom_normal, &tmin);
                tmax = isfinite(ls.dist) ? v_len(v_sub(ls.point, o)) : ls.dist;
                ray_ctx_init(&rc, o, ls.dir);
                if (st) st->shadow_rays++;
                vis = bvh_shadow(s, &rc, tmin, tmax, c->spd, st);
                if (v_is_zero(vis)) continue;
            }
            contrib = v_scale(m->diffuse, ndl);
            if (has_spec) {
                float vr = v_dot(optics_reflect(v_neg(ls.dir), h->normal), view);
                if (vr > 0) {
                    f = powf(vr, m->shininess);
                    contrib = v_madd(contrib, m->specular, f);
                }
            }
            L = v_add(L, v_mul(v_mul(contrib, ls.radiance), vis));
        }
    }
    return L;
}

static int worth(const shade_ctx *c, rt_vec3 w)
{
    float m = v_maxc(w);
    return m > 0 && (c->spd || m >= c->st->cutoff);
}

rt_vec3 shade_eye_ray(const shade_ctx *c, rt_vec3 o, rt_vec3 d, float tmin, rng_t *g,
                      rt_stats *st, uint32_t *rays)
{
    const rt_scene *s = c->scene;
    pending stack[RT_MAX_DEPTH + 2];
    int top = 0;
    rt_vec3 L = v3(0, 0, 0);
    uint32_t traced = 0;
    stack[0].o = o; stack[0].d = d; stack[0].w = v3(1, 1, 1);
    stack[0].tmin = tmin; stack[0].depth = 0; stack[0].kind = RAY_EYE;
    top = 1;
    while (top > 0) {
        pending p = stack[--top];
        ray_ctx rc;
        hit_rec hr;
        rt_hit h;
        const rt_material *m;
        rt_vec3 kr, kt, w = p.w;
        traced++;
        if (st) {
            if (p.kind == RAY_EYE) st->eye_rays++;
            else if (p.kind == RAY_REFLECT) st->reflection_rays++;
            else st->refraction_rays++;
        }
        ray_ctx_init(&rc, p.o, p.d);
        if (!bvh_closest(s, &rc, p.tmin, INFINITY, &hr, st)) {
            L = v_add(L, v_mul(w, s->background));
            continue;
        }
        if (st && p.kind == RAY_EYE) st->eye_hits++;
        hit_complete(s, &rc, &hr, &h);
        m = &s->materials[h.material];
        /* Beer-Lambert inside a coloured dielectric: the ray reaching the
         * inner side travelled t through it.  Free when absorption is 0. */
        if (h.inside && !v_is_zero(m->absorption))
            w = v_mul(w, v3(expf(-m->absorption.x * h.t), expf(-m->absorption.y * h.t),
                            expf(-m->absorption.z * h.t)));
        L = v_add(L, v_mul(w, direct_light(c, &h, m, v_neg(p.d), g, st)));
        if (p.depth >= c->max_depth) continue;
        kr = m->reflective;
        kt = m->transmissive;
        if (!v_is_zero(kt)) {
            /* Entering or leaving: the side hit decides the ior ratio. */
            float n1 = h.inside ? m->ior : 1.0f, n2 = h.inside ? 1.0f : m->ior;
            float cos_i = -v_dot(p.d, h.normal);
            rt_vec3 tdir;
            int ok = optics_refract(p.d, h.normal, n1 / n2, &tdir);
            if (ok && (m->flags & RT_MAT_FRESNEL) && !c->spd) {
                float F = c->st->fresnel == RT_FRESNEL_EXACT ? optics_fresnel_exact(cos_i, n1, n2)
                                                             : optics_schlick(cos_i, n1, n2);
                kr = v_madd(kr, kt, F);
                kt = v_scale(kt, 1.0f - F);
            }
            if (!ok) { kr = v_add(kr, kt); kt = v3(0, 0, 0); } /* total internal reflection */
            if (ok && worth(c, v_mul(w, kt)) && v_dot(tdir, h.geom_normal) < 0) {
                pending *q = &stack[top++];
                q->o = spawn_origin(c, h.point, v_neg(h.geom_normal), &q->tmin);
                q->d = tdir; q->w = v_mul(w, kt); q->depth = p.depth + 1; q->kind = RAY_REFRACT;
            }
        }
        if (worth(c, v_mul(w, kr))) {
            pending *q = &stack[top++];
            rt_vec3 r = optics_reflect(p.d, h.normal);
            /* A bent shading normal can send r below the surface: mirror
             * about the geometric normal instead. */
            if (v_dot(r, h.geom_normal) <= 0) r = optics_reflect(p.d, h.geom_normal);
            q->o = spawn_origin(c, h.point, h.geom_normal, &q->tmin);
            q->d = v_norm(r); q->w = v_mul(w, kr); q->depth = p.depth + 1; q->kind = RAY_REFLECT;
        }
        if (st && (uint64_t)top > st->max_stack) st->max_stack = (uint64_t)top;
    }
    if (rays) *rays = traced;
    return L;
}
