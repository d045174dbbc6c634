/* kernel_bench.c -- ray kernel throughput of whitted against Embree 3 on
 * exactly the same rays, single thread.
 *
 *   kernel_bench [-W 512] [-H 512] [-passes 5] [-call-cost] scene.nff ...
 *
 * For each scene: the W x H primary rays through the pixel centres
 * (rt_camera_ray) and, from each primary hit facing a light, one shadow ray
 * to that light, its origin offset by a small epsilon along the geometric
 * normal.  Both sets are traced by rt_intersect / rt_occluded (the public
 * API, which also validates each ray and fills the full rt_hit), by the
 * internal rti_bvh_closest / rti_bvh_any (the bare kernels, for the lead's
 * profiling) and by Embree's single-ray rtcIntersect1 / rtcOccluded1 (and,
 * as context for what packets would give, by rtcIntersect8 / rtcOccluded8
 * on 4 x 2 pixel blocks and on runs of 8 shadow rays to one light).  Each
 * is timed (thread CPU time) as the median of `passes` passes over the same
 * arrays, the passes taken round-robin over the tracers.  One JSON
 * object per scene goes to stdout; the benchmark script reads it.
 *
 * Embree gets triangles as RTC_GEOMETRY_TYPE_TRIANGLE and spheres as
 * RTC_GEOMETRY_TYPE_SPHERE_POINT (like for like); a star polygon (one
 * primitive here, searched for its wedge) goes to Embree as the fan of
 * triangles (c, v_i, v_i+1) it stands for, Embree's own triangles (like for
 * like: the same surface, each side with its own method).  Cones and the
 * polygons kept for the point-in-polygon test have no Embree primitive, so
 * they are user geometry calling our own kernels (not like for like:
 * Embree's traversal, our tests).
 * Infinite planes cannot be put in a BVH; no SPD scene has any, and a scene
 * with planes is reported with "planes_skipped".
 *
 * Built without WITH_EMBREE it measures only our side. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "internal.h"
#include "bench_time.h"
#ifdef WITH_EMBREE
#include <embree3/rtcore.h>
#endif

/* Everything timed (cpu_s, bench_time.h) runs on this one thread: Embree's
 * device has threads=1 and single-ray calls run on the caller. */

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f) return NULL;
    if (fseek(f, 0, SEEK_END) || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET)) { fclose(f); return NULL; }
    buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) { free(buf); buf = NULL; }
    fclose(f);
    if (buf) { buf[n] = 0; *len = (size_t)n; }
    return buf;
}

/* One ray of either set: the same numbers go to both tracers. */
typedef struct {
    rt_ray ray;
    float tmin, tmax;
    uint32_t light;          /* shadow rays: the light aimed at (packets group by it) */
} bench_ray;

typedef struct {
    bench_ray *rays;
    size_t n;
    unsigned char *ours;     /* 1 = hit / occluded, from rt_intersect / rt_occluded */
    float *t;                /* rt_intersect's t (primary set only) */
    uint32_t *packet;        /* PACKET lanes per packet, ray indices or NO_LANE */
    size_t packets;
} ray_set;

/* Embree's 8-ray packets: the most coherent grouping a renderer could
 * make, as a measure of what packet tracing would give, not as a peer of
 * the single-ray rows.  Primary rays: 4 x 2 pixel blocks; shadow rays:
 * runs of 8 aimed at the same light, in pixel order. */
#define PACKET 8
#define NO_LANE 0xffffffffu

typedef struct {
    double api_s, core_s, embree_s;  /* median seconds per pass */
    double embree8_s;                /* packets; 0 = not measured */
    size_t agree8;                   /* packets: same hit/miss as ours */
    size_t hits;                     /* ours */
    size_t agree;                    /* same hit/miss as Embree */
    size_t t_agree;                  /* both hit and |dt| <= 1e-3 max(1, t) */
    size_t both_hit;
} set_result;

/* ------------------------------------------------------------ our side */

/* One pass of rt_intersect (core = 0) or rti_bvh_closest (core = 1) over the
 * primary set; seconds.  record = 1 keeps rt_intersect's answers. */
static double pass_ours_primary(const rt_scene *s, ray_set *rs, int core, int record, size_t *hits)
{
    size_t i, h = 0;
    double t0 = cpu_s();
    if (core) {
        for (i = 0; i < rs->n; i++) {
            ray_ctx rc;
            hit_rec hr;
            ray_ctx_init(&rc, rs->rays[i].ray.origin, rs->rays[i].ray.dir);
            h += (size_t)rti_bvh_closest(s, &rc, rs->rays[i].tmin, rs->rays[i].tmax, &hr, NULL);
        }
    } else {
        for (i = 0; i < rs->n; i++) {
            rt_hit hit;
            int r = rt_intersect(s, &rs->rays[i].ray, rs->rays[i].tmin, rs->rays[i].tmax, &hit) == RT_HIT;
            if (record) { rs->ours[i] = (unsigned char)r; rs->t[i] = hit.t; }
            h += (size_t)r;
        }
    }
    *hits = h;
    return cpu_s() - t0;
}

static double pass_ours_shadow(const rt_scene *s, ray_set *rs, int core, int record, size_t *hits)
{
    size_t i, h = 0;
    double t0 = cpu_s();
    if (core) {
        for (i = 0; i < rs->n; i++) {
            ray_ctx rc;
            ray_ctx_init(&rc, rs->rays[i].ray.origin, rs->rays[i].ray.dir);
            h += (size_t)rti_bvh_any(s, &rc, rs->rays[i].tmin, rs->rays[i].tmax, NULL);
        }
    } else {
        for (i = 0; i < rs->n; i++) {
            int r = rt_occluded(s, &rs->rays[i].ray, rs->rays[i].tmin, rs->rays[i].tmax) == RT_HIT;
            if (record) rs->ours[i] = (unsigned char)r;
            h += (size_t)r;
        }
    }
    *hits = h;
    return cpu_s() - t0;
}

/* Fan triangles of the star polygons, then the user polygons' indices. */
static uint32_t star_triangles(const rt_scene *s, uint32_t *user_polygons)
{
    uint32_t i, n = 0;
    *user_polygons = 0;
    for (i = 0; i < s->used.polygons; i++) {
        if (polygon_is_star(&s->polygons[i])) n += s->polygons[i].count;
        else (*user_polygons)++;
    }
    return n;
}

/* ------------------------------------------------------------ Embree side */
#ifdef WITH_EMBREE

/* User geometry: our cones and point-in-polygon polygons, tested by our
 * own kernels. */
typedef struct {
    const rt_scene *s;
    int kind;                /* RT_KIND_CONE or RT_KIND_POLYGON */
    uint32_t *index;         /* polygons: primID -> polygon (stars are not user geometry) */
} user_geom;

static void user_bounds(const struct RTCBoundsFunctionArguments *a)
{
    const user_geom *g = a->geometryUserPtr;
    bvh_box b;
    if (g->kind == RT_KIND_CONE) rti_cone_bounds(&g->s->cones[a->primID], &b);
    else rti_polygon_bounds(&g->s->polygons[g->index[a->primID]], g->s->polygon_vertices, &b);
    a->bounds_o->lower_x = b.lo[0]; a->bounds_o->lower_y = b.lo[1]; a->bounds_o->lower_z = b.lo[2];
    a->bounds_o->upper_x = b.hi[0]; a->bounds_o->upper_y = b.hi[1]; a->bounds_o->upper_z = b.hi[2];
}

static int user_test(const user_geom *g, unsigned prim, const struct RTCRay *ray, hit_rec *h)
{
    ray_ctx rc;
    rt_vec3 o, d;
    o.x = ray->org_x; o.y = ray->org_y; o.z = ray->org_z;
    d.x = ray->dir_x; d.y = ray->dir_y; d.z = ray->dir_z;
    ray_ctx_init(&rc, o, d);
    if (g->kind == RT_KIND_CONE) return rti_cone_intersect(&g->s->cones[prim], &rc, ray->tnear, ray->tfar, h);
    return kind_intersect(g->s, REF_MAKE(RT_KIND_POLYGON, g->index[prim]), &rc, ray->tnear, ray->tfar, h);
}

static void user_intersect(const struct RTCIntersectFunctionNArguments *a)
{
    struct RTCRayHit *rh = (struct RTCRayHit *)a->rayhit;
    hit_rec h;
    if (a->N != 1 || !a->valid[0]) return;
    if (user_test(a->geometryUserPtr, a->primID, &rh->ray, &h)) {
        rh->ray.tfar = h.t;
        rh->hit.u = h.u; rh->hit.v = h.v;
        rh->hit.Ng_x = rh->hit.Ng_y = 0; rh->hit.Ng_z = 1;
        rh->hit.primID = a->primID;
        rh->hit.geomID = a->geomID;
        rh->hit.instID[0] = a->context->instID[0];
    }
}

static void user_occluded(const struct RTCOccludedFunctionNArguments *a)
{
    struct RTCRay *ray = (struct RTCRay *)a->ray;
    hit_rec h;
    if (a->N != 1 || !a->valid[0]) return;
    if (user_test(a->geometryUserPtr, a->primID, ray, &h)) ray->tfar = -INFINITY;
}

static void add_user(RTCDevice dev, RTCScene sc, user_geom *g, unsigned count)
{
    RTCGeometry geom;
    if (!count) return;
    geom = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, count);
    rtcSetGeometryUserData(geom, g);
    rtcSetGeometryBoundsFunction(geom, user_bounds, NULL);
    rtcSetGeometryIntersectFunction(geom, user_intersect);
    rtcSetGeometryOccludedFunction(geom, user_occluded);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(sc, geom);
    rtcReleaseGeometry(geom);
}

static void put_tri(float *v, unsigned *ix, uint32_t i, rt_vec3 a, rt_vec3 b, rt_vec3 c)
{
    const rt_vec3 *p[3];
    int k;
    p[0] = &a; p[1] = &b; p[2] = &c;
    for (k = 0; k < 3; k++) {
        float *o = v + 9 * (size_t)i + 3 * (size_t)k;
        o[0] = p[k]->x; o[1] = p[k]->y; o[2] = p[k]->z;
        ix[3 * (size_t)i + k] = 3 * i + (unsigned)k;
    }
}

static RTCScene embree_scene(RTCDevice dev, const rt_scene *s, user_geom ug[2], double *build_s)
{
    RTCScene sc = rtcNewScene(dev);
    uint32_t i, users, fan = star_triangles(s, &users), total = s->used.triangles + fan;
    double t0 = cpu_s();
    if (total) {
        RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
        float *v = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                           3 * sizeof(float), 3 * (size_t)total);
        unsigned *ix = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                               3 * sizeof(unsigned), total);
        uint32_t at = 0;
        for (i = 0; i < s->used.triangles; i++, at++) {
            prim_triangle t = triangle_get(s, i);
            put_tri(v, ix, at, t.v0, t.v1, t.v2);
        }
        for (i = 0; i < s->used.polygons; i++) {
            const prim_polygon *q = &s->polygons[i];
            const rt_vec3 *pool = s->polygon_vertices + q->first;
            uint32_t k;
            if (!polygon_is_star(q)) continue;
            for (k = 0; k < q->count; k++, at++)
                put_tri(v, ix, at, pool[0], pool[1 + k], pool[1 + (k + 1) % q->count]);
        }
        rtcCommitGeometry(g);
        rtcAttachGeometry(sc, g);
        rtcReleaseGeometry(g);
    }
    if (s->used.spheres) {
        RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        float *v = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                           4 * sizeof(float), s->used.spheres);
        for (i = 0; i < s->used.spheres; i++) {
            prim_sphere p = sphere_get(s, i);
            v[4 * i] = p.c.x; v[4 * i + 1] = p.c.y;
            v[4 * i + 2] = p.c.z; v[4 * i + 3] = p.r;
        }
        rtcCommitGeometry(g);
        rtcAttachGeometry(sc, g);
        rtcReleaseGeometry(g);
    }
    ug[0].s = ug[1].s = s;
    ug[0].kind = RT_KIND_CONE;
    ug[1].kind = RT_KIND_POLYGON;
    ug[0].index = NULL;
    ug[1].index = malloc((users ? users : 1) * sizeof *ug[1].index);
    if (!ug[1].index) { fprintf(stderr, "kernel_bench: out of memory\n"); exit(1); }
    for (i = 0, users = 0; i < s->used.polygons; i++)
        if (!polygon_is_star(&s->polygons[i])) ug[1].index[users++] = i;
    add_user(dev, sc, &ug[0], s->used.cones);
    add_user(dev, sc, &ug[1], users);
    rtcCommitScene(sc);
    *build_s = cpu_s() - t0;
    return sc;
}

static void embree_ray(const bench_ray *b, struct RTCRay *r)
{
    r->org_x = b->ray.origin.x; r->org_y = b->ray.origin.y; r->org_z = b->ray.origin.z;
    r->dir_x = b->ray.dir.x; r->dir_y = b->ray.dir.y; r->dir_z = b->ray.dir.z;
    r->tnear = b->tmin;
    r->tfar = b->tmax;
    r->time = 0;
    r->mask = 0xFFFFFFFFu;
    r->id = 0;
    r->flags = 0;
}

/* One pass over the set; seconds.  check = 1 compares hit/miss (and t)
 * with our recorded answers. */
static double pass_embree(RTCScene sc, const ray_set *rs, int shadow, int check, set_result *res)
{
    size_t i;
    double t0;
    struct RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    t0 = cpu_s();
    for (i = 0; i < rs->n; i++) {
        int hit;
        if (shadow) {
            struct RTCRay r;
            embree_ray(&rs->rays[i], &r);
            rtcOccluded1(sc, &ctx, &r);
            hit = r.tfar == -INFINITY;
            if (check) res->agree += (size_t)(hit == rs->ours[i]);
        } else {
            struct RTCRayHit rh;
            embree_ray(&rs->rays[i], &rh.ray);
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(sc, &ctx, &rh);
            hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
            if (check) {
                res->agree += (size_t)(hit == rs->ours[i]);
                if (hit && rs->ours[i]) {
                    float t = rs->t[i], dt = fabsf(t - rh.ray.tfar);
                    res->both_hit++;
                    res->t_agree += (size_t)(dt <= 1e-3f * (t > 1 ? t : 1));
                }
            }
        }
    }
    return cpu_s() - t0;
}

/* One pass of rtcIntersect8 / rtcOccluded8 over the set's packets;
 * seconds.  check = 1 counts agreement with our answers. */
static double pass_embree8(RTCScene sc, const ray_set *rs, int shadow, int check, set_result *res)
{
    size_t k;
    int j;
    double t0;
    struct RTCIntersectContext ctx;
    RTC_ALIGN(32) int valid[PACKET];
    RTC_ALIGN(32) struct RTCRayHit8 rh;
    rtcInitIntersectContext(&ctx);
    t0 = cpu_s();
    for (k = 0; k < rs->packets; k++) {
        const uint32_t *lane = rs->packet + k * PACKET;
        for (j = 0; j < PACKET; j++) {
            const bench_ray *b = &rs->rays[lane[j] == NO_LANE ? lane[0] : lane[j]];
            valid[j] = lane[j] == NO_LANE ? 0 : -1;
            rh.ray.org_x[j] = b->ray.origin.x; rh.ray.org_y[j] = b->ray.origin.y; rh.ray.org_z[j] = b->ray.origin.z;
            rh.ray.dir_x[j] = b->ray.dir.x; rh.ray.dir_y[j] = b->ray.dir.y; rh.ray.dir_z[j] = b->ray.dir.z;
            rh.ray.tnear[j] = b->tmin;
            rh.ray.tfar[j] = b->tmax;
            rh.ray.time[j] = 0;
            rh.ray.mask[j] = 0xFFFFFFFFu;
            rh.ray.id[j] = (unsigned)j;
            rh.ray.flags[j] = 0;
            rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
        }
        if (shadow) rtcOccluded8(valid, sc, &ctx, &rh.ray);
        else rtcIntersect8(valid, sc, &ctx, &rh);
        if (check)
            for (j = 0; j < PACKET; j++) {
                int hit;
                if (lane[j] == NO_LANE) continue;
                hit = shadow ? rh.ray.tfar[j] == -INFINITY : rh.hit.geomID[j] != RTC_INVALID_GEOMETRY_ID;
                res->agree8 += (size_t)(hit == rs->ours[lane[j]]);
            }
    }
    return cpu_s() - t0;
}

/* Primary packets: 4 x 2 pixel blocks of the w x h row-major set. */
static int pack_primary(ray_set *rs, int w, int h)
{
    int bx, by, j;
    size_t k = 0;
    rs->packets = (size_t)((w + 3) / 4) * (size_t)((h + 1) / 2);
    rs->packet = malloc(rs->packets * PACKET * sizeof *rs->packet);
    if (!rs->packet) return -1;
    for (by = 0; by < h; by += 2)
        for (bx = 0; bx < w; bx += 4, k++)
            for (j = 0; j < PACKET; j++) {
                int x = bx + j % 4, y = by + j / 4;
                rs->packet[k * PACKET + (size_t)j] = x < w && y < h ? (uint32_t)((size_t)y * (size_t)w + (size_t)x) : NO_LANE;
            }
    return 0;
}

/* Shadow packets: per light, its rays in set (pixel) order, 8 at a time. */
static int pack_shadow(ray_set *rs, uint32_t lights)
{
    uint32_t l;
    size_t i, k = 0, lane = 0;
    rs->packet = malloc((rs->n + (size_t)lights * PACKET + 1) * sizeof *rs->packet);
    if (!rs->packet) return -1;
    for (l = 0; l < lights; l++) {
        for (i = 0; i < rs->n; i++)
            if (rs->rays[i].light == l) {
                rs->packet[k * PACKET + lane] = (uint32_t)i;
                if (++lane == PACKET) { lane = 0; k++; }
            }
        if (lane) {
            for (; lane < PACKET; lane++) rs->packet[k * PACKET + lane] = NO_LANE;
            lane = 0; k++;
        }
    }
    rs->packets = k;
    return 0;
}
#endif /* WITH_EMBREE */

/* ------------------------------------------------------------ rays */

static int make_primary(const rt_scene *s, const rt_camera *cam, int w, int h, ray_set *rs)
{
    int x, y;
    (void)s;
    rs->n = (size_t)w * (size_t)h;
    rs->rays = malloc(rs->n * sizeof *rs->rays);
    rs->ours = calloc(rs->n, 1);
    rs->t = malloc(rs->n * sizeof *rs->t);
    if (!rs->rays || !rs->ours || !rs->t) return -1;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            bench_ray *b = &rs->rays[(size_t)y * (size_t)w + (size_t)x];
            if (rt_camera_ray(cam, w, h, (float)x + 0.5f, (float)y + 0.5f, &b->ray, &b->tmin)) return -1;
            b->tmax = INFINITY;
            b->light = 0;
        }
    return 0;
}

/* From each primary hit, a shadow ray to each light the surface faces (a
 * renderer casts no others).  The origin moves off the surface by a
 * relative epsilon along the geometric normal, which faces the eye. */
static int make_shadow(const rt_scene *s, const ray_set *prim, ray_set *rs)
{
    size_t i, cap = 0;
    uint32_t l;
    for (i = 0; i < prim->n; i++) cap += prim->ours[i] ? s->used.lights : 0;
    rs->n = 0;
    rs->rays = malloc((cap ? cap : 1) * sizeof *rs->rays);
    rs->ours = calloc(cap ? cap : 1, 1);
    rs->t = NULL;
    if (!rs->rays || !rs->ours) return -1;
    for (i = 0; i < prim->n; i++) {
        rt_hit hit;
        rt_vec3 p;
        float eps;
        if (!prim->ours[i]) continue;
        if (rt_intersect(s, &prim->rays[i].ray, prim->rays[i].tmin, prim->rays[i].tmax, &hit) != RT_HIT) continue;
        eps = 1e-4f * (v_maxabs(hit.point) > 1 ? v_maxabs(hit.point) : 1);
        p = v_madd(hit.point, hit.geom_normal, eps);
        for (l = 0; l < s->used.lights; l++) {
            const rt_light *li = &s->lights[l];
            bench_ray *b = &rs->rays[rs->n];
            rt_vec3 d;
            float dist;
            if (li->kind == RT_LIGHT_DIRECTIONAL) { d = v_norm(v_neg(li->direction)); dist = INFINITY; }
            else {
                d = v_sub(li->position, p);
                dist = v_len(d);
                if (!(dist > 0)) continue;
                d = v_scale(d, 1.0f / dist);
            }
            if (v_dot(d, hit.geom_normal) <= 0) continue;
            b->ray.origin = p;
            b->ray.dir = d;
            b->tmin = 0;
            b->tmax = dist;
            b->light = l;
            rs->n++;
        }
    }
    return 0;
}

static void free_set(ray_set *rs)
{
    free(rs->rays); free(rs->ours); free(rs->t); free(rs->packet);
    memset(rs, 0, sizeof *rs);
}

/* ------------------------------------------------------------ main */

static void print_set(const char *name, const ray_set *rs, const set_result *r, int embree)
{
    printf("\"%s\": {\"rays\": %zu, \"hits\": %zu, \"ours_api_s\": %.6f, \"ours_core_s\": %.6f, "
           "\"ours_api_mrays\": %.4f, \"ours_core_mrays\": %.4f",
           name, rs->n, r->hits, r->api_s, r->core_s,
           r->api_s > 0 ? (double)rs->n / r->api_s * 1e-6 : 0.0,
           r->core_s > 0 ? (double)rs->n / r->core_s * 1e-6 : 0.0);
    if (embree)
        printf(", \"embree_s\": %.6f, \"embree_mrays\": %.4f, \"agree\": %.6f, \"t_agree\": %.6f",
               r->embree_s, r->embree_s > 0 ? (double)rs->n / r->embree_s * 1e-6 : 0.0,
               rs->n ? (double)r->agree / (double)rs->n : 1.0,
               r->both_hit ? (double)r->t_agree / (double)r->both_hit : 1.0);
    if (embree && r->embree8_s > 0)
        printf(", \"embree8_s\": %.6f, \"embree8_mrays\": %.4f, \"agree8\": %.6f", r->embree8_s,
               (double)rs->n / r->embree8_s * 1e-6, rs->n ? (double)r->agree8 / (double)rs->n : 1.0);
    printf("}");
}

static int bench_scene(const char *path, int w, int h, int passes
#ifdef WITH_EMBREE
                       , RTCDevice dev
#endif
                       )
{
    size_t len, bytes, used_bytes;
    char *text = read_all(path, &len), err[256];
    rt_capacity cap, used;
    rt_camera cam = {0};
    rt_scene *s;
    void *mem;
    rt_status e;
    ray_set prim, shad;
    set_result rp, rsh;
    int embree = 0, p;
    uint32_t users, fan;
    double build_s = 0, tp[4][MAX_PASSES], ts[4][MAX_PASSES];
#ifdef WITH_EMBREE
    user_geom ug[2];
    RTCScene sc;
    int packets;
#endif
    const char *name = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    if (!text) { fprintf(stderr, "kernel_bench: cannot read %s\n", path); return -1; }
    if ((e = rt_nff_capacity(text, len, &cap, err, sizeof err))) {
        fprintf(stderr, "kernel_bench: %s: %s\n", path, err);
        free(text);
        return -1;
    }
    bytes = rt_scene_bytes(&cap);
    mem = malloc(bytes);
    if (!mem || rt_scene_init(mem, bytes, &cap, &s) || rt_load_nff(s, text, len, name, 1, &cam, NULL) ||
        rt_scene_commit(s)) {
        fprintf(stderr, "kernel_bench: %s: %s\n", path, mem ? rt_scene_last_error(s) : "out of memory");
        free(text); free(mem);
        return -1;
    }
    free(text);
    rt_scene_counts(s, &used, &used_bytes);
    fan = star_triangles(s, &users);
    memset(&prim, 0, sizeof prim); memset(&shad, 0, sizeof shad);
    memset(&rp, 0, sizeof rp); memset(&rsh, 0, sizeof rsh);
    if (make_primary(s, &cam, w, h, &prim)) { fprintf(stderr, "kernel_bench: primary rays failed\n"); return -1; }
    /* rt_intersect's answers, which the shadow rays start from. */
    pass_ours_primary(s, &prim, 0, 1, &rp.hits);
    if (make_shadow(s, &prim, &shad)) { fprintf(stderr, "kernel_bench: shadow rays failed\n"); return -1; }
    pass_ours_shadow(s, &shad, 0, 1, &rsh.hits);
#ifdef WITH_EMBREE
    sc = embree_scene(dev, s, ug, &build_s);
    embree = 1;
    /* Packets only where Embree tests every primitive itself: our user
     * geometry callbacks take one ray at a time. */
    packets = used.cones == 0 && users == 0 &&
              rtcGetDeviceProperty(dev, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) &&
              !pack_primary(&prim, w, h) && !pack_shadow(&shad, s->used.lights);
#endif
    /* Passes go round-robin over the tracers, so that a change of load on
     * a shared machine falls on all of them alike. */
    for (p = 0; p < passes; p++) {
        tp[0][p] = pass_ours_primary(s, &prim, 0, 0, &rp.hits);
        tp[1][p] = pass_ours_primary(s, &prim, 1, 0, &rp.hits);
        ts[0][p] = pass_ours_shadow(s, &shad, 0, 0, &rsh.hits);
        ts[1][p] = pass_ours_shadow(s, &shad, 1, 0, &rsh.hits);
#ifdef WITH_EMBREE
        tp[2][p] = pass_embree(sc, &prim, 0, p == 0, &rp);
        ts[2][p] = pass_embree(sc, &shad, 1, p == 0, &rsh);
        if (packets) {
            tp[3][p] = pass_embree8(sc, &prim, 0, p == 0, &rp);
            ts[3][p] = pass_embree8(sc, &shad, 1, p == 0, &rsh);
        }
#endif
    }
    rp.api_s = median(tp[0], passes); rp.core_s = median(tp[1], passes);
    rsh.api_s = median(ts[0], passes); rsh.core_s = median(ts[1], passes);
#ifdef WITH_EMBREE
    rp.embree_s = median(tp[2], passes); rsh.embree_s = median(ts[2], passes);
    if (packets) { rp.embree8_s = median(tp[3], passes); rsh.embree8_s = median(ts[3], passes); }
    rtcReleaseScene(sc);
    free(ug[1].index);
#endif
    printf("{\"scene\": \"%s\", \"width\": %d, \"height\": %d, \"passes\": %d, "
           "\"spheres\": %u, \"triangles\": %u, \"polygons\": %u, \"star_polygons\": %u, "
           "\"star_fan_triangles\": %u, \"user_polygons\": %u, \"cones\": %u, \"planes_skipped\": %u, "
           "\"lights\": %u, \"scene_bytes\": %zu, \"embree\": %s, \"embree_build_s\": %.6f, ",
           name, w, h, passes, used.spheres, used.triangles, used.polygons, used.polygons - users, fan, users,
           used.cones, used.planes, used.lights, used_bytes, embree ? "true" : "false", build_s);
    print_set("primary", &prim, &rp, embree);
    printf(", ");
    print_set("shadow", &shad, &rsh, embree);
    printf("}\n");
    fflush(stdout);
    free_set(&prim); free_set(&shad);
    free(mem);
    return 0;
}

/* ------------------------------------------------------ fixed call cost */

/* What one call costs before any traversal: a scene of one triangle and
 * rays that miss its box (origins spread so no call repeats the last),
 * ns per call, median of the passes.  Subtracted from a per-ray time it
 * gives the tree walk alone (bench.py, "Where the 10x POV-Ray target
 * fails").  Prints one JSON object {"call_cost": ...}. */
#define CALL_RAYS 400000
static int call_cost(int passes
#ifdef WITH_EMBREE
                     , RTCDevice dev
#endif
                     )
{
    static unsigned char mem[1 << 16];
    double t[4][MAX_PASSES];
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    rt_material m;
    rt_vec3 v[3];
    rt_ray *rays = malloc(CALL_RAYS * sizeof *rays);
    size_t hits = 0;
    int p, i;
#ifdef WITH_EMBREE
    RTCScene sc = rtcNewScene(dev);
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    float *ev = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3);
    unsigned *ix = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), 1);
    struct RTCIntersectContext ctx;
#endif
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.triangles = 1;
    v[0].x = 0; v[0].y = 0; v[0].z = 0;
    v[1].x = 1; v[1].y = 0; v[1].z = 0;
    v[2].x = 0; v[2].y = 1; v[2].z = 0;
    rt_material_default(&m);
    if (!rays || rt_scene_bytes(&cap) > sizeof mem || rt_scene_init(mem, sizeof mem, &cap, &s) != RT_OK ||
        rt_scene_add_material(s, &m) != 0 || rt_scene_add_triangle(s, v, NULL, 0) < 0 || rt_scene_commit(s) != RT_OK) {
        fprintf(stderr, "kernel_bench: call-cost scene failed\n");
        free(rays);
        return -1;
    }
    for (i = 0; i < CALL_RAYS; i++) {
        /* above the triangle's plane, going up: the root box is missed */
        rays[i].origin.x = (float)(i % 631) / 631.0f; rays[i].origin.y = (float)(i % 479) / 479.0f;
        rays[i].origin.z = 1.0f + (float)i * 1e-6f;
        rays[i].dir.x = 0.1f; rays[i].dir.y = 0.2f; rays[i].dir.z = 1.0f;
    }
#ifdef WITH_EMBREE
    ev[0] = 0; ev[1] = 0; ev[2] = 0; ev[3] = 1; ev[4] = 0; ev[5] = 0; ev[6] = 0; ev[7] = 1; ev[8] = 0;
    ix[0] = 0; ix[1] = 1; ix[2] = 2;
    rtcCommitGeometry(g);
    rtcAttachGeometry(sc, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(sc);
    rtcInitIntersectContext(&ctx);
#endif
    for (p = 0; p < passes; p++) {
        double t0 = cpu_s();
        for (i = 0; i < CALL_RAYS; i++) hits += rt_occluded(s, &rays[i], 0.0f, INFINITY) == RT_HIT;
        t[0][p] = (cpu_s() - t0) / CALL_RAYS * 1e9;
        t0 = cpu_s();
        for (i = 0; i < CALL_RAYS; i++) {
            rt_hit h;
            hits += rt_intersect(s, &rays[i], 0.0f, INFINITY, &h) == RT_HIT;
        }
        t[1][p] = (cpu_s() - t0) / CALL_RAYS * 1e9;
#ifdef WITH_EMBREE
        t0 = cpu_s();
        for (i = 0; i < CALL_RAYS; i++) {
            struct RTCRay r;
            bench_ray b;
            b.ray = rays[i]; b.tmin = 0.0f; b.tmax = INFINITY;
            embree_ray(&b, &r);
            rtcOccluded1(sc, &ctx, &r);
            hits += r.tfar == -INFINITY;
        }
        t[2][p] = (cpu_s() - t0) / CALL_RAYS * 1e9;
        t0 = cpu_s();
        for (i = 0; i < CALL_RAYS; i++) {
            struct RTCRayHit rh;
            bench_ray b;
            b.ray = rays[i]; b.tmin = 0.0f; b.tmax = INFINITY;
            embree_ray(&b, &rh.ray);
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(sc, &ctx, &rh);
            hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
        t[3][p] = (cpu_s() - t0) / CALL_RAYS * 1e9;
#endif
    }
    printf("{\"call_cost\": {\"passes\": %d, \"hits\": %zu, \"ours_occluded_ns\": %.2f, \"ours_intersect_ns\": %.2f",
           passes, hits, median(t[0], passes), median(t[1], passes));
#ifdef WITH_EMBREE
    printf(", \"embree_occluded_ns\": %.2f, \"embree_intersect_ns\": %.2f", median(t[2], passes),
           median(t[3], passes));
    rtcReleaseScene(sc);
#endif
    printf("}}\n");
    fflush(stdout);
    free(rays);
    return hits ? -1 : 0;       /* every ray misses: a hit means the set-up is wrong */
}

int main(int argc, char **argv)
{
    int i, w = 512, h = 512, passes = 5, bad = 0;
#ifdef WITH_EMBREE
    /* threads=1: the build may not compete with the timed single thread,
     * and traversal here is single-ray, single-thread by design. */
    RTCDevice dev = rtcNewDevice("threads=1");
    if (!dev) { fprintf(stderr, "kernel_bench: rtcNewDevice failed\n"); return 1; }
#endif
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-W") && i + 1 < argc) w = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-H") && i + 1 < argc) h = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-passes") && i + 1 < argc) passes = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-call-cost")) {
            if (passes < 1 || passes > MAX_PASSES) { fprintf(stderr, "kernel_bench: bad -passes\n"); return 2; }
            bad |= call_cost(passes
#ifdef WITH_EMBREE
                             , dev
#endif
                             ) != 0;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "usage: kernel_bench [-W n] [-H n] [-passes n] [-call-cost] scene.nff ...\n");
            return 2;
        } else {
            if (w < 1 || h < 1 || passes < 1 || passes > MAX_PASSES) {
                fprintf(stderr, "kernel_bench: bad -W/-H/-passes\n");
                return 2;
            }
            bad |= bench_scene(argv[i], w, h, passes
#ifdef WITH_EMBREE
                               , dev
#endif
                               ) != 0;
        }
    }
#ifdef WITH_EMBREE
    rtcReleaseDevice(dev);
#endif
    return bad;
}
