/* shade.c -- the Whitted shader as a loop over an explicit stack of
 * pending rays, each carrying its weight and depth; no C recursion.
 *
 * Stack bound: every popped ray pushes at most two children (reflected,
 * refracted) one level deeper, and the stack is used depth first, so it
 * never holds more than one waiting sibling per level plus the ray being
 * expanded: max_depth + 1 entries.  RT_MAX_DEPTH + 2 is therefore enough
 * for any accepted setting; the work, not the memory, grows as 2^depth.
 * Glossy lobes push N x N rays at once, so the extended tree (glossy
 * lobes and texture maps, rti_shade_tree_ext) has a larger stack of its own.
 *
 * Model (the lecture's, per colour channel):
 *   L = ka La + sum_j S_j L_j (kd (n.s_j) + ks (v.r_j)^shininess)
 *       + kr L(reflected) + kt L(refracted)
 */
#include "shade.h"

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
    switch (c->set->epsilon_mode) {
    case RT_EPS_FIXED:
        *tmin = c->set->epsilon;
        return p;
    case RT_EPS_RELATIVE:
        *tmin = c->set->epsilon * fmaxf(1.0f, v_maxabs(p));
        return p;
    default:
        *tmin = 0.0f;
        return offset_ray_origin(p, n);
    }
}

/* The origin and tMin of rays leaving a hit on the side of its geometric
 * normal: the same for every shadow ray of the hit and for its reflected
 * ray, so computed once, when first needed. */
typedef struct {
    rt_vec3 o;
    float tmin;
    int ready;
} outer_origin;

static const outer_origin *outer(const shade_ctx *c, const rt_hit *h, outer_origin *oo)
{
    if (!oo->ready) {
        oo->o = spawn_origin(c, h->point, h->geom_normal, &oo->tmin);
        oo->ready = 1;
    }
    return oo;
}

/* direct_light for plain point lights (c->plain, all of SPD's): the same
 * arithmetic as light_sample_point and the general loop, in the same
 * order, without what such lights never need (sample counts, random
 * draws, falloff, the sample record, a test of the colour per hit). */
typedef char plain_lights_are_cached[PLAIN_LIGHTS <= SHADOW_CACHE_LIGHTS ? 1 : -1];
static FORCE_INLINE rt_vec3 direct_plain(const shade_ctx *c, const rt_hit *h, const rt_material *m, rt_vec3 view,
                                         int depth, rt_stats *stats, outer_origin *oo)
{
    const rt_scene *s = c->scene;
    const plain_lights *pl = c->plain;
    rt_vec3 L = v_mul(m->ambient, s->ambient), p = h->point;
    int has_spec = !v_is_zero(m->specular), j, n = pl->n;
    uint32_t lit = pl->lit;
    uint64_t shadow_rays = 0;
    leaf_ref *cache = c->cache ? c->cache->slot[depth < SHADOW_CACHE_LEVELS ? depth : SHADOW_CACHE_LEVELS - 1] : NULL;
    if (!c->spd && !has_spec && v_is_zero(m->diffuse)) return L;
    for (j = 0; j < n; j++) {
        rt_vec3 lp = v3(pl->x[j], pl->y[j], pl->z[j]), d = v_sub(lp, p), dir, contrib;
        float dist = v_len(d), ndl;
        dir = dist > 0 ? v_scale(d, 1.0f / dist) : v3(0, 0, 1);
        ndl = v_dot(h->normal, dir);
        if (ndl <= 0 || !(lit >> j & 1u) || v_dot(h->geom_normal, dir) <= 0) continue;
        if (c->shadows) {
            ray_ctx rc;
            const outer_origin *o = outer(c, h, oo);
            /* isfinite(dist): dist is >= 0 or NaN */
            float tmax = dist < INFINITY ? v_len(v_sub(lp, o->o)) : dist;
            ray_ctx_init(&rc, o->o, dir);
            shadow_rays++;
            if (c->spd) {
                /* Opaque visibility is 0 or 1, and x * 1 is x to the bit. */
                if (!v_is_zero(rti_bvh_shadow(s, &rc, o->tmin, tmax, 1, stats, cache ? &cache[j] : NULL))) goto lit;
                continue;
            } else {
                rt_vec3 vis = rti_bvh_shadow(s, &rc, o->tmin, tmax, 0, stats, cache ? &cache[j] : NULL);
                if (v_is_zero(vis)) continue;
                contrib = v_scale(m->diffuse, ndl);
                if (has_spec) {
                    float vr = v_dot(optics_reflect(v_neg(dir), h->normal), view);
                    if (vr > 0) contrib = v_madd(contrib, m->specular, powf(vr, m->shininess));
                }
                L = v_add(L, v_mul(v_mul(contrib, s->lights[j].color), vis));
                continue;
            }
        }
    lit:
        contrib = v_scale(m->diffuse, ndl);
        if (has_spec) {
            float vr = v_dot(optics_reflect(v_neg(dir), h->normal), view);
            if (vr > 0) contrib = v_madd(contrib, m->specular, powf(vr, m->shininess));
        }
        L = v_add(L, v_mul(contrib, s->lights[j].color));
    }
    if (stats) stats->shadow_rays += shadow_rays;
    return L;
}

/* Direct light at a hit: ambient plus every light sample the surface faces,
 * times its shadow-ray visibility. */
static FORCE_INLINE rt_vec3 direct_light(const shade_ctx *c, const rt_hit *h, const rt_material *m, rt_vec3 view, int depth,
                            rng_t *g, rt_stats *stats, outer_origin *oo)
{
    const rt_scene *s = c->scene;
    const rt_settings *set = c->set;
    const rt_light *l = s->lights, *end = s->lights + s->used.lights;
    rt_vec3 L = v_mul(m->ambient, s->ambient);
    int has_spec = !v_is_zero(m->specular);
    uint64_t shadow_rays = 0;
    leaf_ref *cache = c->cache ? c->cache->slot[depth < SHADOW_CACHE_LEVELS ? depth : SHADOW_CACHE_LEVELS - 1] : NULL;
    if (c->plain) return direct_plain(c, h, m, view, depth, stats, oo);
    /* A surface with neither kd nor ks (a pure mirror or clear glass) gets
     * nothing from the lights: cast no shadow rays for it.  SPD mode keeps
     * them, as its procedure counts them. */
    if (!c->spd && !has_spec && v_is_zero(m->diffuse)) return L;
    for (; l < end; l++) {
        /* Point and directional lights are one sample (light.c). */
        int n = l->kind == RT_LIGHT_RECT || l->kind == RT_LIGHT_DISK ? rti_light_sample_count(l, set) : 1, k;
        float ru = 0.5f, rv = 0.5f;
        if (n > 1 && set->light_sampling >= RT_SAMPLE_HALTON) { ru = rti_rng_float(g); rv = rti_rng_float(g); }
        for (k = 0; k < n; k++) {
            light_sample ls;
            rt_vec3 vis = v3(1, 1, 1), contrib;
            float ndl, f;
            if (n > 1 && set->light_sampling == RT_SAMPLE_JITTER) { ru = rti_rng_float(g); rv = rti_rng_float(g); }
            if (l->kind == RT_LIGHT_POINT) light_sample_point(l, h->point, &ls);
            else rti_light_sample_get(l, set, k, n, ru, rv, h->point, &ls);
            ndl = v_dot(h->normal, ls.dir);
            /* A light behind the surface cannot light it: no shadow ray
             * (SPD rule 10, and work that cannot change the image). */
            if (ndl <= 0 || v_is_zero(ls.radiance) || v_dot(h->geom_normal, ls.dir) <= 0) continue;
            if (c->shadows) {
                ray_ctx rc;
                const outer_origin *o = outer(c, h, oo);
                float tmax = isfinite(ls.dist) ? v_len(v_sub(ls.point, o->o)) : ls.dist;
                ray_ctx_init(&rc, o->o, ls.dir);
                shadow_rays++;
                vis = rti_bvh_shadow(s, &rc, o->tmin, tmax, c->spd, stats,
                                 cache && l - s->lights < SHADOW_CACHE_LIGHTS ? &cache[l - s->lights] : NULL);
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
    if (stats) stats->shadow_rays += shadow_rays;
    return L;
}

/* Whether a child ray of weight w is traced.  SPD mode traces every
 * child its procedure spawns, whatever its weight (rules 8 and 9: no
 * adaptive cut-off; a zero weight adds exactly 0 to the pixel). */
static int worth(const shade_ctx *c, rt_vec3 w)
{
    float m = v_maxc(w);
    return c->spd || (m > 0 && m >= c->set->cutoff);
}

/* The glossy tree's stack (rti_shade_tree_ext): the plain bound for the
 * rays round a split, one split's rays of two lobes, and the waiting
 * siblings below its rays' own trees. */
#define GLOSSY_STACK (2 * RT_MAX_DEPTH + 2 + 2 * RT_MAX_GLOSSY * RT_MAX_GLOSSY)

/* Pushes the rays of a Phong lobe of exponent e round unit axis, each a
 * copy of proto: n of them placed by the area-light sampler, or with
 * n == 1 one drawn at random.  Rays that would leave on the wrong side of
 * the surface (side * (d . ng) <= 0) are dropped and the kept ones share
 * proto's weight, so the lobe's rays always carry exactly kr (or kt); if
 * none is kept the axis itself is traced. */
static int push_lobe(const shade_ctx *c, pending *stack, int top, int n, rt_vec3 axis, float e, rt_vec3 ng,
                     float side, const pending *proto, rng_t *g)
{
    const rt_settings *set = c->set;
    float ru = 0.5f, rv = 0.5f, share;
    int k, first = top;
    rt_vec3 t, b;
    rti_optics_frame(axis, &t, &b);
    if (n > 1 && set->light_sampling >= RT_SAMPLE_HALTON) { ru = rti_rng_float(g); rv = rti_rng_float(g); }
    for (k = 0; k < n; k++) {
        float u, v;
        rt_vec3 d;
        if (n == 1) { u = rti_rng_float(g); v = rti_rng_float(g); }
        else {
            if (set->light_sampling == RT_SAMPLE_JITTER) { ru = rti_rng_float(g); rv = rti_rng_float(g); }
            rti_sample_square(set, k, n, ru, rv, &u, &v);
        }
        d = rti_optics_lobe(axis, t, b, e, u, v);
        if (side * v_dot(d, ng) <= 0) continue;
        stack[top] = *proto;
        stack[top].d = d;
        top++;
    }
    if (top == first) {
        stack[top] = *proto;
        stack[top].d = axis;
        return top + 1;
    }
    share = 1.0f / (float)(top - first);
    for (k = first; k < top; k++) stack[k].w = v_scale(stack[k].w, share);
    return top;
}

/* Shades the hit of ray p: adds its direct light to *L and pushes its
 * reflected and refracted rays, the reflected last so it is traced next.
 * Returns the new stack top.  ext is a constant: 0 builds the plain
 * Whitted tree (no lobe or map is looked at), 1 the tree with glossy
 * lobes and texture maps, whose ray budget policy is in rti_shade_tree_ext. */
static FORCE_INLINE int shade_hit(const shade_ctx *c, const pending *p, const ray_ctx *rc, const hit_rec *hr,
                                  pending *stack, int top, rt_vec3 *L, rng_t *g, rt_stats *stats, const int ext,
                                  int *split_base)
{
    const rt_scene *s = c->scene;
    rt_hit h;
    outer_origin oo;
    const rt_material *m;
    rt_material mapped;
    int entry = top, lobe_n = 1, split = 0;
    rt_vec3 kr, kt, w = p->w;
    rti_hit_complete(s, rc, hr, &h);
    m = &s->materials[h.material];
    if (ext && (m->flags & MAT_MAPPED)) {
        mapped = *m;
        rti_texture_shade(s, hr, &h, v_neg(p->d), &mapped);
        m = &mapped;
    }
    /* Beer-Lambert inside a coloured dielectric: the ray reaching the
     * inner side travelled t through it.  Free when absorption is 0. */
    if (h.inside && !v_is_zero(m->absorption))
        w = v_mul(w, v3(expf(-m->absorption.x * h.t), expf(-m->absorption.y * h.t),
                        expf(-m->absorption.z * h.t)));
    oo.ready = 0;
    *L = v_add(*L, v_mul(w, direct_light(c, &h, m, v_neg(p->d), p->depth, g, stats, &oo)));
    if (p->depth >= c->max_depth) return top;
    kr = m->reflective;
    kt = m->transmissive;
    if (ext && entry < *split_base) {
        /* Outside any split: this hit may split its lobes N x N. */
        lobe_n = c->set->glossy_samples * c->set->glossy_samples;
        if (lobe_n > (GLOSSY_STACK - 2 * RT_MAX_DEPTH - 2) / 2) lobe_n = (GLOSSY_STACK - 2 * RT_MAX_DEPTH - 2) / 2;
    }
    if (!v_is_zero(kt)) {
        /* Entering or leaving: the side hit decides the ior ratio. */
        float n1 = h.inside ? m->ior : 1.0f, n2 = h.inside ? 1.0f : m->ior;
        float cos_i = -v_dot(p->d, h.normal);
        rt_vec3 tdir;
        int ok = optics_refract(p->d, h.normal, n1 / n2, &tdir);
        if (ok && (m->flags & RT_MAT_FRESNEL) && !c->spd) {
            float F = c->set->fresnel == RT_FRESNEL_EXACT ? rti_optics_fresnel_exact(cos_i, n1, n2)
                                                         : rti_optics_schlick(cos_i, n1, n2);
            kr = v_madd(kr, kt, F);
            kt = v_scale(kt, 1.0f - F);
        }
        if (!ok) {      /* total internal reflection */
            kr = v_add(kr, kt); kt = v3(0, 0, 0);
            /* SPD's table counts the refraction ray of every transmitting
             * hit below the depth limit, total internal reflection or not
             * (its "rays generated by transmitting surfaces"): counted,
             * not traced (docs/spd.md, "Counting as the SPD counts"). */
            if (c->spd && stats) stats->refraction_rays++;
        }
        if (ok && worth(c, v_mul(w, kt)) && v_dot(tdir, h.geom_normal) < 0) {
            pending *q = &stack[top++];
            q->o = spawn_origin(c, h.point, v_neg(h.geom_normal), &q->tmin);
            q->d = tdir; q->w = v_mul(w, kt); q->depth = p->depth + 1; q->kind = RAY_REFRACT;
            if (ext && m->gloss_refract > 0) {
                pending proto = *q;
                top = push_lobe(c, stack, top - 1, lobe_n, tdir, m->gloss_refract, h.geom_normal, -1.0f, &proto, g);
                split |= lobe_n > 1;
            }
        }
    }
    /* SPD rule 8: a hit on a reflective or a transmitting surface spawns
     * a reflection ray (on clear glass with Ks 0, gears, of weight 0). */
    if (c->spd ? !v_is_zero(kr) || !v_is_zero(m->transmissive) : worth(c, v_mul(w, kr))) {
        pending *q = &stack[top++];
        const outer_origin *so = outer(c, &h, &oo);
        rt_vec3 r = optics_reflect(p->d, h.normal);
        /* A bent shading normal can send r below the surface: mirror
         * about the geometric normal instead. */
        if (v_dot(r, h.geom_normal) <= 0) r = optics_reflect(p->d, h.geom_normal);
        q->o = so->o; q->tmin = so->tmin;
        q->d = v_norm(r); q->w = v_mul(w, kr); q->depth = p->depth + 1; q->kind = RAY_REFLECT;
        if (ext && m->gloss_reflect > 0) {
            pending proto = *q;
            top = push_lobe(c, stack, top - 1, lobe_n, proto.d, m->gloss_reflect, h.geom_normal, 1.0f, &proto, g);
            split |= lobe_n > 1;
        }
    }
    if (ext && split) *split_base = entry;
    return top;
}

/* Everything after the eye ray *eye hit (rc, hr): its shading and the tree
 * of rays it spawns, traced depth first.  The stack holds the rays still
 * waiting, exactly as if the ray being traced had been popped from it.
 * ext: a constant, as in shade_hit. */
static FORCE_INLINE rt_vec3 shade_tree_with(const shade_ctx *c, const pending *eye, const ray_ctx *erc,
                                            const hit_rec *ehr, rng_t *g, rt_stats *stats, uint32_t *rays,
                                            pending *stack, const int ext)
{
    const rt_scene *s = c->scene;
    int split_base = GLOSSY_STACK + 1;
    rt_vec3 L = v3(0, 0, 0);
    /* Counted here and added once: rays by kind. */
    uint32_t counts[3] = {1, 0, 0};
    const pending *p = eye;
    const ray_ctx *rc = erc;
    const hit_rec *hr = ehr;
    pending next;
    ray_ctx nrc;
    hit_rec nhr;
    int top = 0, max_top = 0;
    /* One call site of shade_hit, so it is inlined: shade the hit, then
     * trace waiting rays until one hits (adding the misses) or none is left. */
    for (;;) {
        int hit = 0;
        top = shade_hit(c, p, rc, hr, stack, top, &L, g, stats, ext, &split_base);
        if (top > max_top) max_top = top;
        while (top > 0 && !hit) {
            next = stack[--top];
            counts[next.kind]++;
            ray_ctx_init(&nrc, next.o, next.d);
            hit = rti_bvh_closest(s, &nrc, next.tmin, INFINITY, &nhr, stats);
            if (!hit) L = v_add(L, v_mul(next.w, s->background));
        }
        if (!hit) break;
        p = &next; rc = &nrc; hr = &nhr;
    }
    if (stats) {
        stats->eye_rays++;
        stats->eye_hits++;
        stats->reflection_rays += counts[RAY_REFLECT];
        stats->refraction_rays += counts[RAY_REFRACT];
        if ((uint64_t)max_top > stats->max_stack) stats->max_stack = (uint64_t)max_top;
    }
    if (rays) *rays = counts[RAY_EYE] + counts[RAY_REFLECT] + counts[RAY_REFRACT];
    return L;
}

static rt_vec3 shade_tree(const shade_ctx *c, const pending *eye, const ray_ctx *erc, const hit_rec *ehr,
                          rng_t *g, rt_stats *stats, uint32_t *rays)
{
    pending stack[RT_MAX_DEPTH + 2];
    return shade_tree_with(c, eye, erc, ehr, g, stats, rays, stack, 0);
}

/* The extended tree: glossy lobes and texture maps.  Ray budget of lobes: a hit splits its lobes into
 * N x N rays (rt_settings.glossy_samples) only when no ray above it on
 * its path was split; below a split every glossy hit traces one ray drawn
 * from its lobe.  So a pixel costs at most N^2 times the plain tree's rays
 * per glossy split (not (N^2)^depth), the first glossy bounce -- the one
 * seen sharpest -- gets the stratified samples, and deeper ones, already
 * averaged over N^2 paths, get the noise.  A ray is below a split exactly
 * when it was popped from the stack at or above the split's first ray
 * (split_base): depth first, those rays are the split's until the stack
 * drops under it, so no per-ray flag is needed and at most one split is
 * live at a time (GLOSSY_STACK).  Out of line and not static, so its
 * 30 kB stack is never part of the plain tree's frame. */
rt_vec3 rti_shade_tree_ext(const shade_ctx *c, const pending *eye, const ray_ctx *erc, const hit_rec *ehr, rng_t *g,
                          rt_stats *stats, uint32_t *rays);
rt_vec3 rti_shade_tree_ext(const shade_ctx *c, const pending *eye, const ray_ctx *erc, const hit_rec *ehr, rng_t *g,
                          rt_stats *stats, uint32_t *rays)
{
    pending stack[GLOSSY_STACK];
    return shade_tree_with(c, eye, erc, ehr, g, stats, rays, stack, 1);
}

int rti_shade_scene_extended(const rt_scene *s)
{
    uint32_t j;
    for (j = 0; j < s->used.materials; j++)
        if (s->materials[j].gloss_reflect > 0 || s->materials[j].gloss_refract > 0 ||
            (s->materials[j].flags & MAT_MAPPED))
            return 1;
    return 0;
}

/* The eye ray first: a miss (most of many SPD images) needs none of the
 * shading machinery. */
rt_vec3 rti_shade_eye_ray(const shade_ctx *c, rt_vec3 o, rt_vec3 d, float tmin, rng_t *g,
                      rt_stats *stats, uint32_t *rays)
{
    ray_ctx rc;
    hit_rec hr;
    pending p;
    ray_ctx_init(&rc, o, d);
    if (!rti_bvh_closest(c->scene, &rc, tmin, INFINITY, &hr, stats)) {
        if (stats) stats->eye_rays++;
        if (rays) *rays = 1;
        return shade_miss(c->scene);
    }
    p.o = o; p.d = d; p.w = v3(1, 1, 1);
    p.tmin = tmin; p.depth = 0; p.kind = RAY_EYE;
    if (c->extended) return rti_shade_tree_ext(c, &p, &rc, &hr, g, stats, rays);
    return shade_tree(c, &p, &rc, &hr, g, stats, rays);
}
