/* render.c -- pixels: camera samples, antialiasing filters, the SPD corner
 * grid, debug views and statistics.  Every pixel seeds its own generator
 * (when anything random is drawn at all), and SPD corner rays are counted
 * by exactly one pixel, so images and ray counts do not depend on the
 * tiling; work counts (tests, node visits) do, through the shadow cache
 * and the eye-ray bundles, which live for one tile.
 *
 * Both are switches of src/config.h (WHITTED_SHADOW_CACHE,
 * WHITTED_EYE_BUNDLES), off in the reference build `make test-reference`
 * compares images and ray counts with (mk/reference.mk). */
#include <string.h>
#include "shade.h"

#define MAX_PIXELS (1u << 28)
#define MAX_SIDE 65536
#define CHUNK 256               /* SPD corner rows are buffered this wide */
#define BUNDLE 16               /* eye rays of a row tested as one bundle first */

rt_status rt_render_check(const rt_scene *s, const rt_camera *cam, const rt_settings *set,
                          const rt_image *img, char *msg, size_t n)
{
    camera_frame f;
    rt_status e;
    if (!scene_valid(s)) { rti_msg_printf(msg, n, "render: not a scene"); return RT_ERR_INVALID_ARG; }
    if (!s->committed) { rti_msg_printf(msg, n, "render: scene is not committed (call rt_scene_commit)"); return RT_ERR_NOT_COMMITTED; }
    if (s->committed != 1) {
        rti_msg_printf(msg, n, "render: geometry was updated (call rt_scene_refit, or rt_scene_commit to rebuild)");
        return RT_ERR_NOT_COMMITTED;
    }
    if ((e = rti_settings_check(set, msg, n))) return e;
    if (!img || !img->pixels) { rti_msg_printf(msg, n, "render: image has no pixels"); return RT_ERR_INVALID_ARG; }
    if (img->width <= 0 || img->height <= 0 || img->width > MAX_SIDE || img->height > MAX_SIDE ||
        (uint64_t)img->width * (uint64_t)img->height > MAX_PIXELS) {
        rti_msg_printf(msg, n, "render: image size %dx%d outside 1..%d per side and %u pixels", (int)img->width,
                   (int)img->height, MAX_SIDE, (unsigned)MAX_PIXELS);
        return RT_ERR_RANGE;
    }
    return rti_camera_frame_init(cam, img->width, img->height, set->spd, &f, msg, n);
}

/* The caller's progress hook and where this call stands (see
 * rt_render_tile_progress).  Only pointers and counters: the hook costs a
 * test of fn per run of pixels when it is NULL. */
typedef struct {
    rt_progress_fn fn;
    void *user;
    int32_t done, total;        /* finished pixels of this call, all of them */
    int32_t work;               /* pixels or SPD corners since the last call */
    int stop;                   /* fn asked to stop */
} progress_state;

/* Called after `work` more pixels (or corners) were traced, `finished` of
 * them pixels now final.  Calls fn at most every PROGRESS_WORK units and
 * at the end; returns non-zero once fn asked to stop. */
#define PROGRESS_WORK 64
static int progress_tick(progress_state *pg, int32_t finished, int32_t work)
{
    if (!pg->fn) return 0;
    pg->done += finished;
    pg->work += work;
    if (pg->work < PROGRESS_WORK && pg->done < pg->total) return 0;
    pg->work = 0;
    if (pg->fn(pg->user, pg->done, pg->total)) pg->stop = 1;
    return pg->stop;
}

typedef struct {
    shade_ctx sc;
    camera_frame f;
    const rt_settings *set;
    uint32_t object_count;
    int seeded;                 /* the pixel generators are ever drawn from */
    int bundles;                /* misses are plain background: test runs of eye rays as bundles */
    int lens;                   /* thin lens: lens_samples^2 eye rays per camera sample */
    rt_vec3 miss;               /* what rti_shade_eye_ray returns for a miss */
} render_ctx;

/* Shading draws random numbers only for area lights of more than one
 * sample placed other than on the fixed grid (shade.c, direct_light);
 * without them the per-pixel seed is never read and is not computed. */
static int shading_draws_random(const rt_scene *s, const rt_settings *set)
{
    uint32_t j;
    if (set->light_sampling == RT_SAMPLE_GRID) return 0;
    for (j = 0; j < s->used.lights; j++)
        if (rti_light_sample_count(&s->lights[j], set) > 1) return 1;
    return 0;
}

static rt_vec3 id_colour(int32_t id)
{
    uint32_t h = rti_rng_hash((uint32_t)id, 17u, 0u);
    return v3(0.2f + 0.8f * (float)(h & 255u) / 255.0f, 0.2f + 0.8f * (float)((h >> 8) & 255u) / 255.0f,
              0.2f + 0.8f * (float)((h >> 16) & 255u) / 255.0f);
}

/* Blue (1 ray) through green to red (2^(depth+1) rays or more). */
static rt_vec3 heat(uint32_t rays, int max_depth)
{
    float x = log2f((float)rays) / (float)(max_depth + 1);
    if (x > 1) x = 1;
    if (x < 0.5f) return v3(0, 2 * x, 1 - 2 * x);
    return v3(2 * x - 1, 2 - 2 * x, 0);
}

/* The debug views of one camera sample. */
static rt_vec3 debug_sample(const render_ctx *c, int mode, rt_vec3 o, rt_vec3 d, float tmin, rng_t *g, rt_stats *stats)
{
    const rt_scene *s = c->sc.scene;
    ray_ctx rc;
    hit_rec hr;
    rt_hit h;
    if (mode == RT_DEBUG_RAYDEPTH) {
        uint32_t rays = 0;
        rti_shade_eye_ray(&c->sc, o, d, tmin, g, stats, &rays);
        return heat(rays, c->sc.max_depth);
    }
    ray_ctx_init(&rc, o, d);
    if (stats) stats->eye_rays++;
    if (!rti_bvh_closest(s, &rc, tmin, INFINITY, &hr, stats)) return mode == RT_DEBUG_AMBIENT ? s->background : v3(0, 0, 0);
    if (stats) stats->eye_hits++;
    rti_hit_complete(s, &rc, &hr, &h);
    if (s->materials[h.material].flags & MAT_MAPPED) {
        /* The views show the mapped colour and the bent normal. */
        rt_material m = s->materials[h.material];
        rti_texture_shade(s, &hr, &h, v_neg(d), &m);
        if (mode == RT_DEBUG_AMBIENT) return m.ambient;
    }
    switch (mode) {
    case RT_DEBUG_AMBIENT: return s->materials[h.material].ambient;
    case RT_DEBUG_NORMAL:
        return v3(0.5f * (h.normal.x + 1), 0.5f * (h.normal.y + 1), 0.5f * (h.normal.z + 1));
    case RT_DEBUG_DEPTH: {
        float v = 1.0f / (1.0f + h.t / s->scale);
        return v3(v, v, v);
    }
    default: return id_colour(h.object);
    }
}

/* Radiance (or debug colour) of the camera sample with direction d. */
static inline rt_vec3 sample_ray(const render_ctx *c, rt_vec3 o, rt_vec3 d, float tmin, rng_t *g, rt_stats *stats)
{
    int mode = c->set->debug;
    if (mode == RT_DEBUG_NONE || mode == RT_DEBUG_NOSHADOW)
        return rti_shade_eye_ray(&c->sc, o, d, tmin, g, stats, NULL);
    return debug_sample(c, mode, o, d, tmin, g, stats);
}

/* A pinhole camera's eye ray starts at the eye. */
static inline rt_vec3 sample_dir(const render_ctx *c, rt_vec3 d, float tmin, rng_t *g, rt_stats *stats)
{
    return sample_ray(c, c->f.eye, d, tmin, g, stats);
}

/* A thin-lens camera sample of pinhole direction d: the mean of N x N eye
 * rays from lens points placed by the area-light sampler (one rotation
 * per camera sample), through d's point on the focal plane. */
static rt_vec3 lens_sample(const render_ctx *c, rt_vec3 d, rng_t *g, rt_stats *stats)
{
    const rt_settings *set = c->set;
    int n = set->lens_samples * set->lens_samples, k;
    float ru = 0.5f, rv = 0.5f;
    rt_vec3 sum = v3(0, 0, 0);
    if (n > 1 && set->light_sampling >= RT_SAMPLE_HALTON) { ru = rti_rng_float(g); rv = rti_rng_float(g); }
    for (k = 0; k < n; k++) {
        float u, v, x, y, tmin;
        rt_vec3 o, dir;
        if (n > 1 && set->light_sampling == RT_SAMPLE_JITTER) { ru = rti_rng_float(g); rv = rti_rng_float(g); }
        rti_sample_square(set, k, n, ru, rv, &u, &v);
        rti_sample_concentric(u, v, &x, &y);
        rti_camera_lens_ray(&c->f, d, x, y, &o, &dir, &tmin);
        sum = v_add(sum, sample_ray(c, o, dir, tmin, g, stats));
    }
    return v_scale(sum, 1.0f / (float)n);
}

/* Radiance (or debug colour) of one camera sample at image point (px, py). */
static inline rt_vec3 sample(const render_ctx *c, float px, float py, rng_t *g, rt_stats *stats)
{
    rt_vec3 o, d;
    float tmin;
    rti_camera_frame_eye_ray(&c->f, px, py, &o, &d, &tmin);
    if (c->lens) return lens_sample(c, d, g, stats);
    return sample_ray(c, o, d, tmin, g, stats);
}

/* When bundles keep meeting geometry the test is pure cost (balls: +1%
 * instructions), so after each bundle that may hit, the next `skip`
 * runs go ray by ray, skip doubling up to BACKOFF_MAX; a bundle of
 * misses resets it.  Only the work depends on this, never a pixel. */
#define BACKOFF_MAX 8
typedef struct { int skip, wait; } backoff;

/* The eye rays through (px0 + i, py), i < n: their directions, and whether
 * the bundle provably misses everything (then each is background). */
static int bundle_misses(const render_ctx *c, float px0, float py, int n, rt_vec3 *dirs, float *tmins, backoff *bo,
                         rt_stats *stats)
{
    rti_camera_frame_row(&c->f, px0, py, n, dirs, tmins);
    if (n < 2) return 0;
    if (bo->wait > 0) { bo->wait--; return 0; }
    if (rti_frustum_bundle_misses(c->sc.scene, c->f.eye, dirs, tmins, n, stats)) { bo->skip = 0; return 1; }
    bo->skip = bo->skip ? (bo->skip < BACKOFF_MAX ? 2 * bo->skip : BACKOFF_MAX) : 1;
    bo->wait = bo->skip;
    return 0;
}

static void put(rt_image *img, int x, int y, rt_vec3 c)
{
    float *p = img->pixels + 3 * ((size_t)y * (size_t)img->width + (size_t)x);
    p[0] = c.x; p[1] = c.y; p[2] = c.z;
}

/* One pixel in normal mode: centre, grid or jitter, box or tent filter.
 * The tent filter spreads the same N x N pattern over a 2 x 2 pixel
 * footprint weighted (1 - |dx|)(1 - |dy|). */
static rt_vec3 pixel(const render_ctx *c, int x, int y, rt_stats *stats)
{
    const rt_settings *set = c->set;
    rng_t g;
    rt_vec3 sum = v3(0, 0, 0);
    float wsum = 0;
    int n = set->aa == RT_AA_CENTER ? 1 : set->spp, i, j;
    float span = set->filter == RT_FILTER_TENT ? 2.0f : 1.0f;
    g.state = c->seeded || set->aa == RT_AA_JITTER ? rti_rng_hash((uint32_t)x, (uint32_t)y, set->seed) : 0;
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            float ox = 0.5f, oy = 0.5f, w = 1.0f, dx, dy;
            if (set->aa == RT_AA_GRID) { ox = ((float)i + 0.5f) / (float)n; oy = ((float)j + 0.5f) / (float)n; }
            else if (set->aa == RT_AA_JITTER) { ox = ((float)i + rti_rng_float(&g)) / (float)n; oy = ((float)j + rti_rng_float(&g)) / (float)n; }
            dx = (ox - 0.5f) * span;
            dy = (oy - 0.5f) * span;
            if (set->filter == RT_FILTER_TENT && n > 1) w = (1.0f - fabsf(dx)) * (1.0f - fabsf(dy));
            sum = v_add(sum, v_scale(sample(c, (float)x + 0.5f + dx, (float)y + 0.5f + dy, &g, stats), w));
            wsum += w;
        }
    return wsum > 0 ? v_scale(sum, 1.0f / wsum) : sum;
}

/* A pixel of one centre sample as pixel() computes it (sum from zero,
 * weight 1, divided by the weight sum 1): rows of centre samples then
 * match pixel() to the bit. */
static rt_vec3 one_sample_pixel(rt_vec3 x)
{
    return v_scale(v_add(v3(0, 0, 0), v_scale(x, 1.0f)), 1.0f / 1.0f);
}

/* One row of pixel-centre samples, BUNDLE at a time: a bundle that misses
 * everything is background without a ray of its own.  A miss pixel is
 * the value pixel() computes for it, to the bit. */
static int centre_row(const render_ctx *c, rt_image *img, int x0, int x1, int y, rt_stats *stats, progress_state *pg)
{
    rt_vec3 miss = one_sample_pixel(c->miss);
    backoff bo = {0, 0};
    int x, n, j;
    for (x = x0; x < x1; x += n) {
        rt_vec3 dirs[BUNDLE];
        float tmins[BUNDLE];
        n = x1 - x < BUNDLE ? x1 - x : BUNDLE;
        if (bundle_misses(c, (float)x + 0.5f, (float)y + 0.5f, n, dirs, tmins, &bo, stats)) {
            for (j = 0; j < n; j++) put(img, x + j, y, miss);
            if (stats) stats->eye_rays += (uint64_t)n;
        } else
            for (j = 0; j < n; j++) {
                rng_t g;
                g.state = c->seeded ? rti_rng_hash((uint32_t)(x + j), (uint32_t)y, c->set->seed) : 0;
                put(img, x + j, y, one_sample_pixel(sample_dir(c, dirs[j], tmins[j], &g, stats)));
            }
        if (progress_tick(pg, n, n)) return 1;
    }
    return 0;
}

/* Whether the tile ending at corner column cx1 and row y1 counts corner
 * (cx, cy): each corner is counted by pixel (min(cx, w-1), min(cy, h-1)). */
static int owns_corner(const rt_image *img, int cx, int cy, int cx1, int y1)
{
    return (cx < cx1 || cx == img->width) && (cy < y1 || cy == img->height);
}

/* SPD mode: eye rays through pixel corners (513 x 513 for 512 x 512), each
 * pixel the mean of its four.  A tile traces the corners it shares with
 * its neighbours again but counts only its own (owns_corner). */
static int spd_tile(const render_ctx *c, rt_image *img, int x0, int y0, int x1, int y1, rt_stats *stats,
                    progress_state *pg)
{
    rt_vec3 rows[2][CHUNK + 1];
    rt_stats scratch;
    backoff bo = {0, 0};
    int cx0, y, x, n;
    for (cx0 = x0; cx0 < x1; cx0 += CHUNK) {
        int cx1 = cx0 + CHUNK < x1 ? cx0 + CHUNK : x1;
        for (y = y0; y <= y1; y++) {
            rt_vec3 *row = rows[(y - y0) & 1];
            for (x = cx0; x <= cx1; x += n) {
                rt_vec3 dirs[BUNDLE];
                float tmins[BUNDLE];
                int j;
                n = cx1 + 1 - x < BUNDLE ? cx1 + 1 - x : BUNDLE;
                if (!c->bundles) n = 1;
                if (c->bundles && bundle_misses(c, (float)x, (float)y, n, dirs, tmins, &bo, stats)) {
                    for (j = 0; j < n; j++) {
                        row[x + j - cx0] = c->miss;
                        if (stats && owns_corner(img, x + j, y, cx1, y1)) stats->eye_rays++;
                    }
                    if (progress_tick(pg, 0, n)) return 1;
                    continue;
                }
                for (j = 0; j < n; j++) {
                    int xj = x + j, own = owns_corner(img, xj, y, cx1, y1);
                    rng_t g;
                    rt_vec3 own_o;
                    const rt_vec3 *o = &c->f.eye;   /* bundles: pinhole rays from the eye */
                    g.state = c->seeded ? rti_rng_hash((uint32_t)xj, (uint32_t)y, c->set->seed) : 0;
                    if (!c->bundles) {
                        rti_camera_frame_eye_ray(&c->f, (float)xj, (float)y, &own_o, &dirs[j], &tmins[j]);
                        o = &own_o;
                    }
                    if (own) row[xj - cx0] = sample_ray(c, *o, dirs[j], tmins[j], &g, stats);
                    else {
                        memset(&scratch, 0, sizeof scratch);
                        row[xj - cx0] = sample_ray(c, *o, dirs[j], tmins[j], &g, &scratch);
                        if (stats && scratch.max_stack > stats->max_stack) stats->max_stack = scratch.max_stack;
                    }
                }
                if (progress_tick(pg, 0, n)) return 1;
            }
            if (y > y0) {
                rt_vec3 *up = rows[(y - 1 - y0) & 1];
                for (x = cx0; x < cx1; x++) {
                    rt_vec3 a = v_add(up[x - cx0], up[x - cx0 + 1]), b = v_add(row[x - cx0], row[x - cx0 + 1]);
                    put(img, x, y - 1, v_scale(v_add(a, b), 0.25f));
                }
                if (progress_tick(pg, cx1 - cx0, 0)) return 1;
            }
        }
    }
    return 0;
}

rt_status rt_render_tile_progress(const rt_scene *s, const rt_camera *cam, const rt_settings *set, rt_image *img,
                                  int32_t x0, int32_t y0, int32_t x1, int32_t y1, rt_stats *stats,
                                  rt_progress_fn fn, void *user)
{
    render_ctx c;
    shadow_cache cache;
    plain_lights plain;
    rt_stats local;
    progress_state pg;
    rt_status e = rt_render_check(s, cam, set, img, NULL, 0);
    int x, y, stop = 0;
    if (e) return e;
    if (x0 < 0 || y0 < 0 || x1 > img->width || y1 > img->height || x0 > x1 || y0 > y1) return RT_ERR_RANGE;
    memset(&local, 0, sizeof local);
    memset(&pg, 0, sizeof pg);
    pg.fn = fn;
    pg.user = user;
    pg.total = (x1 - x0) * (y1 - y0);
    rti_camera_frame_init(cam, img->width, img->height, set->spd, &c.f, NULL, 0);
    /* A recentred scene (recentre.c) is seen from the eye moved with it;
     * the view axes come from at - from, which the move does not change. */
    if (s->recentred) c.f.eye = v_sub(c.f.eye, s->origin);
    c.set = set;
    c.sc.scene = s;
    c.sc.set = set;
    /* SPD: depth 5 counting the eye ray as 1 is four bounces. */
    c.sc.max_depth = set->spd ? 4 : set->max_depth;
    c.sc.shadows = set->shadows && set->debug != RT_DEBUG_NOSHADOW;
    c.sc.spd = set->spd != 0;
    memset(&cache, 0, sizeof cache);
    c.sc.cache = &cache;
    rti_light_plain_init(s, &plain);
    c.sc.plain = plain.n && WHITTED_PLAIN_LIGHTS ? &plain : NULL;
    /* SPD mode is the pinhole procedure (as it ignores depth and cutoff). */
    c.lens = !set->spd && cam->aperture > 0 && !c.f.ortho;
    /* Glossy lobes and maps: not in SPD mode (its procedure is the lecture's). */
    c.sc.extended = !set->spd && rti_shade_scene_extended(s);
    c.seeded = shading_draws_random(s, set) || (c.sc.extended && c.sc.max_depth > 0) ||
               (c.lens && set->lens_samples > 1 && set->light_sampling != RT_SAMPLE_GRID);
    /* Bundles need a miss to be plain background: shading or the debug
     * views that colour misses otherwise are traced ray by ray.  Lens rays
     * do not share an origin, which the bundle test needs. */
    c.bundles = (set->debug == RT_DEBUG_NONE || set->debug == RT_DEBUG_NOSHADOW) && !c.lens;
    if (!WHITTED_EYE_BUNDLES) c.bundles = 0;
    /* Bundles are frusta from one eye; orthographic rays have none. */
    if (c.f.ortho) c.bundles = 0;
    if (!WHITTED_SHADOW_CACHE) c.sc.cache = NULL;
    c.miss = shade_miss(s);
    if (set->spd) stop = spd_tile(&c, img, x0, y0, x1, y1, &local, &pg);
    else if (c.bundles && set->aa == RT_AA_CENTER)
        for (y = y0; y < y1 && !stop; y++) stop = centre_row(&c, img, x0, x1, y, &local, &pg);
    else
        for (y = y0; y < y1 && !stop; y++)
            for (x = x0; x < x1 && !stop; x++) {
                put(img, x, y, pixel(&c, x, y, &local));
                stop = progress_tick(&pg, 1, 1);
            }
    if (stats) *stats = local;
    /* A hook that is called at all is called once with done == total (the
     * last tick always reaches it), even for an empty tile. */
    if (!stop && fn && pg.total == 0) stop = fn(user, 0, 0) != 0;
    return stop ? RT_ERR_CANCELLED : RT_OK;
}

rt_status rt_render_tile(const rt_scene *s, const rt_camera *cam, const rt_settings *set, rt_image *img,
                         int32_t x0, int32_t y0, int32_t x1, int32_t y1, rt_stats *stats)
{
    return rt_render_tile_progress(s, cam, set, img, x0, y0, x1, y1, stats, NULL, NULL);
}

rt_status rt_render_progress(const rt_scene *s, const rt_camera *cam, const rt_settings *set, rt_image *img,
                             rt_stats *stats, rt_progress_fn fn, void *user)
{
    rt_status e = rt_render_check(s, cam, set, img, NULL, 0);
    if (e) return e;
    return rt_render_tile_progress(s, cam, set, img, 0, 0, img->width, img->height, stats, fn, user);
}

rt_status rt_render(const rt_scene *s, const rt_camera *cam, const rt_settings *set, rt_image *img, rt_stats *stats)
{
    return rt_render_progress(s, cam, set, img, stats, NULL, NULL);
}

void rt_stats_add(rt_stats *a, const rt_stats *b)
{
    int k;
    if (!a || !b) return;
    a->eye_rays += b->eye_rays;
    a->eye_hits += b->eye_hits;
    a->reflection_rays += b->reflection_rays;
    a->refraction_rays += b->refraction_rays;
    a->shadow_rays += b->shadow_rays;
    for (k = 0; k < RT_KIND_COUNT; k++) a->tests[k] += b->tests[k];
    a->node_visits += b->node_visits;
    if (b->max_stack > a->max_stack) a->max_stack = b->max_stack;
}
