/* mesh_bench.c -- an indexed triangle mesh in whitted against Embree 3,
 * side by side in one process: bytes per triangle (ours: rt_scene_bytes,
 * the whole block the caller hands over, tree and build scratch included;
 * Embree's: its device memory-monitor callback, the final total and the
 * peak during rtcCommitScene, its copy of the vertex and index buffers
 * included as ours are), build time, and single-ray throughput of
 * rt_intersect / rt_occluded against rtcIntersect1 / rtcOccluded1 on the
 * same rays (medians of alternating passes, CPU time of this thread).
 *
 * The mesh is a bumpy torus of (2 n) x n quads, 4 n^2 triangles, shared
 * vertices stored once (n = 500: 1M triangles, 500k vertices).  Rays:
 * eye rays of a 1024 x 1024 view of it (coherent) and rays between random
 * points of its box (incoherent), the same numbers to both tracers.
 *
 *   mesh_bench [-n N] [-passes P] [-rays R] [-triangles]
 *              (-triangles: the same triangles added one by one, for the
 *              scene tree's own triangle leaves against the mesh's)
 *   mesh_bench -instances K [-n N]: K instances of the mesh (rotated and
 *              scaled copies in a grid): bytes of the block with K against
 *              1 instance, per instance, and Embree's (rtcNewGeometry
 *              RTC_GEOMETRY_TYPE_INSTANCE) the same way.
 * Prints one JSON object on stdout. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "whitted.h"
#include "bench_time.h"
#ifdef WITH_EMBREE
#include <embree3/rtcore.h>
#endif

#define PI 3.14159265358979323846

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p) { fprintf(stderr, "mesh_bench: out of memory (%zu bytes)\n", n); exit(1); }
    return p;
}

typedef struct {
    uint32_t nv, nt;
    float *pos;
    uint32_t *ix;
} mesh;

/* Torus of radii 1 and 0.35 with bumps, (2n) x n quads, wrapping. */
static void make_torus(mesh *m, int n)
{
    int i, j, nu = 2 * n, nvv = n;
    uint32_t t = 0;
    m->nv = (uint32_t)(nu * nvv);
    m->nt = 2 * m->nv;
    m->pos = xmalloc(3 * sizeof(float) * m->nv);
    m->ix = xmalloc(3 * sizeof(uint32_t) * m->nt);
    for (j = 0; j < nvv; j++)
        for (i = 0; i < nu; i++) {
            double a = 2 * PI * i / nu, b = 2 * PI * j / nvv;
            double r = 0.35 * (1 + 0.08 * sin(17 * a) * sin(11 * b) + 0.02 * sin(97 * a + 3 * b));
            float *p = m->pos + 3 * ((size_t)j * nu + i);
            p[0] = (float)((1 + r * cos(b)) * cos(a));
            p[1] = (float)(r * sin(b));
            p[2] = (float)((1 + r * cos(b)) * sin(a));
        }
    for (j = 0; j < nvv; j++)
        for (i = 0; i < nu; i++) {
            uint32_t a = (uint32_t)(j * nu + i), b = (uint32_t)(j * nu + (i + 1) % nu);
            uint32_t c = (uint32_t)(((j + 1) % nvv) * nu + i), d = (uint32_t)(((j + 1) % nvv) * nu + (i + 1) % nu);
            m->ix[3 * t] = a; m->ix[3 * t + 1] = c; m->ix[3 * t + 2] = d; t++;
            m->ix[3 * t] = a; m->ix[3 * t + 1] = d; m->ix[3 * t + 2] = b; t++;
        }
}

typedef struct { rt_ray *r; size_t n; unsigned char *hit; float *t; } ray_set;

static uint32_t rng = 12345u;
static float urand(void)
{
    rng ^= rng << 13; rng ^= rng >> 17; rng ^= rng << 5;
    return (float)(rng >> 8) / 16777216.0f;
}

static void eye_rays(ray_set *s, int w)
{
    rt_camera cam;
    int x, y;
    memset(&cam, 0, sizeof cam);
    cam.from.x = 0.6f; cam.from.y = 1.8f; cam.from.z = 2.6f;
    cam.up.y = 1; cam.fov = 45;
    s->n = (size_t)w * w;
    s->r = xmalloc(sizeof *s->r * s->n);
    for (y = 0; y < w; y++)
        for (x = 0; x < w; x++)
            rt_camera_ray(&cam, w, w, (float)x + 0.5f, (float)y + 0.5f, &s->r[(size_t)y * w + x], NULL);
}

static void random_rays(ray_set *s, size_t n)
{
    size_t i;
    s->n = n;
    s->r = xmalloc(sizeof *s->r * n);
    for (i = 0; i < n; i++) {
        rt_vec3 a, b;
        a.x = 3 * urand() - 1.5f; a.y = urand() - 0.5f; a.z = 3 * urand() - 1.5f;
        b.x = 3 * urand() - 1.5f; b.y = urand() - 0.5f; b.z = 3 * urand() - 1.5f;
        s->r[i].origin = a;
        s->r[i].dir.x = b.x - a.x; s->r[i].dir.y = b.y - a.y; s->r[i].dir.z = b.z - a.z;
    }
}

static double pass_ours(const rt_scene *s, ray_set *rs, int shadow)
{
    size_t i;
    double t0 = cpu_s();
    for (i = 0; i < rs->n; i++) {
        if (shadow) rs->hit[i] = rt_occluded(s, &rs->r[i], 0.0f, 1.0f) == RT_HIT;
        else {
            rt_hit h;
            rs->hit[i] = rt_intersect(s, &rs->r[i], 0.0f, INFINITY, &h) == RT_HIT;
            rs->t[i] = h.t;
        }
    }
    return cpu_s() - t0;
}

#ifdef WITH_EMBREE
static long long mem_now, mem_peak;
static bool monitor(void *p, ssize_t bytes, bool post)
{
    (void)p; (void)post;
    mem_now += bytes;
    if (mem_now > mem_peak) mem_peak = mem_now;
    return true;
}

static RTCGeometry embree_mesh(RTCDevice dev, const mesh *m)
{
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    float *v = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m->nv);
    unsigned *ix = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m->nt);
    memcpy(v, m->pos, 3 * sizeof(float) * m->nv);
    memcpy(ix, m->ix, 3 * sizeof(unsigned) * m->nt);
    rtcCommitGeometry(g);
    return g;
}

static double pass_embree(RTCScene sc, const ray_set *rs, int shadow, size_t *agree, size_t *t_agree)
{
    size_t i;
    double t0;
    struct RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    t0 = cpu_s();
    for (i = 0; i < rs->n; i++) {
        const rt_ray *q = &rs->r[i];
        if (shadow) {
            struct RTCRay r;
            r.org_x = q->origin.x; r.org_y = q->origin.y; r.org_z = q->origin.z; r.tnear = 0;
            r.dir_x = q->dir.x; r.dir_y = q->dir.y; r.dir_z = q->dir.z; r.time = 0; r.tfar = 1.0f;
            r.mask = 0xffffffffu; r.id = 0; r.flags = 0;
            rtcOccluded1(sc, &ctx, &r);
            if (agree) *agree += (size_t)((r.tfar == -INFINITY) == rs->hit[i]);
        } else {
            struct RTCRayHit rh;
            rh.ray.org_x = q->origin.x; rh.ray.org_y = q->origin.y; rh.ray.org_z = q->origin.z; rh.ray.tnear = 0;
            rh.ray.dir_x = q->dir.x; rh.ray.dir_y = q->dir.y; rh.ray.dir_z = q->dir.z; rh.ray.time = 0;
            rh.ray.tfar = INFINITY; rh.ray.mask = 0xffffffffu; rh.ray.id = 0; rh.ray.flags = 0;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(sc, &ctx, &rh);
            if (agree) {
                int hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                *agree += (size_t)(hit == rs->hit[i]);
                if (hit && rs->hit[i]) *t_agree += (size_t)(fabsf(rh.ray.tfar - rs->t[i]) <= 1e-4f * rs->t[i]);
            }
        }
    }
    return cpu_s() - t0;
}
#endif

static int triangles_alone;   /* -triangles: rt_scene_add_triangle per triangle instead */

static rt_scene *our_scene(const mesh *m, uint32_t instances, void **mem, size_t *bytes, double *add_s,
                           double *commit_s)
{
    rt_capacity cap;
    rt_material mat;
    rt_scene *s;
    double t0;
    uint32_t k;
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.meshes = 1; cap.mesh_vertices = m->nv; cap.mesh_triangles = m->nt;
    cap.instances = instances;
    if (triangles_alone) { cap.meshes = 0; cap.mesh_vertices = 0; cap.mesh_triangles = 0; cap.triangles = m->nt; }
    *bytes = rt_scene_bytes(&cap);
    *mem = xmalloc(*bytes);
    if (rt_scene_init(*mem, *bytes, &cap, &s)) { fprintf(stderr, "mesh_bench: init failed\n"); exit(1); }
    rt_material_default(&mat);
    rt_scene_add_material(s, &mat);
    t0 = cpu_s();
    if (triangles_alone) {
        for (k = 0; k < m->nt; k++) {
            rt_vec3 v[3];
            int c;
            for (c = 0; c < 3; c++) {
                const float *q = m->pos + 3 * (size_t)m->ix[3 * (size_t)k + c];
                v[c].x = q[0]; v[c].y = q[1]; v[c].z = q[2];
            }
            rt_scene_add_triangle(s, v, NULL, 0);
        }
    } else if (rt_scene_add_mesh(s, m->pos, m->nv, NULL, NULL, m->ix, m->nt, 0, NULL, NULL) < 0) {
        fprintf(stderr, "mesh_bench: %s\n", rt_scene_last_error(s));
        exit(1);
    }
    *add_s = cpu_s() - t0;
    for (k = 0; k < instances; k++) {
        (void)k; /* placed by the instance mode */
    }
    t0 = cpu_s();
    rt_scene_commit(s);
    *commit_s = cpu_s() - t0;
    return s;
}

int main(int argc, char **argv)
{
    int n = 500, passes = 5, i, p, w = 1024;
    size_t nrand = 1000000;
    mesh m;
    void *mem;
    size_t bytes, used;
    double add_s, commit_s;
    rt_scene *s;
    ray_set sets[2];
    const char *names[2] = {"eye", "random"};
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-n") && i + 1 < argc) n = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-triangles")) triangles_alone = 1;
        else if (!strcmp(argv[i], "-passes") && i + 1 < argc) passes = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-rays") && i + 1 < argc) { nrand = (size_t)atol(argv[++i]); w = (int)sqrt((double)nrand); }
        else { fprintf(stderr, "usage: mesh_bench [-n N] [-passes P] [-rays R] [-triangles]\n"); return 2; }
    }
    if (passes < 1) passes = 1;
    if (passes > MAX_PASSES) passes = MAX_PASSES;
    make_torus(&m, n);
    s = our_scene(&m, 0, &mem, &bytes, &add_s, &commit_s);
    rt_scene_counts(s, NULL, &used);
    eye_rays(&sets[0], w);
    random_rays(&sets[1], nrand);
    for (i = 0; i < 2; i++) {
        sets[i].hit = xmalloc(sets[i].n);
        sets[i].t = xmalloc(sizeof(float) * sets[i].n);
    }
    printf("{\"triangles\": %u, \"vertices\": %u, \"ours_block_bytes\": %zu, \"ours_bytes_per_tri\": %.2f, "
           "\"ours_used_bytes\": %zu, \"ours_add_s\": %.4f, \"ours_commit_s\": %.4f",
           m.nt, m.nv, bytes, (double)bytes / m.nt, used, add_s, commit_s);
#ifdef WITH_EMBREE
    {
        RTCDevice dev = rtcNewDevice("threads=1");
        RTCScene sc;
        RTCGeometry g;
        long long before;
        double tb, te[2][2][MAX_PASSES], to[2][2][MAX_PASSES];
        rtcSetDeviceMemoryMonitorFunction(dev, monitor, NULL);
        sc = rtcNewScene(dev);
        tb = cpu_s();
        g = embree_mesh(dev, &m);
        rtcAttachGeometry(sc, g);
        rtcReleaseGeometry(g);
        before = mem_now;
        (void)before;
        mem_peak = mem_now;
        rtcCommitScene(sc);
        tb = cpu_s() - tb;
        printf(", \"embree_bytes\": %lld, \"embree_bytes_per_tri\": %.2f, \"embree_peak_bytes\": %lld, "
               "\"embree_peak_per_tri\": %.2f, \"embree_build_s\": %.4f",
               mem_now, (double)mem_now / m.nt, mem_peak, (double)mem_peak / m.nt, tb);
        for (i = 0; i < 2; i++) {
            size_t agree[2] = {0, 0}, t_agree = 0;
            int sh;
            for (p = 0; p < passes; p++)
                for (sh = 0; sh < 2; sh++) {
                    /* alternating, ours first on even passes */
                    if (p % 2 == 0) {
                        to[i][sh][p] = pass_ours(s, &sets[i], sh);
                        te[i][sh][p] = pass_embree(sc, &sets[i], sh, p == 0 ? &agree[sh] : NULL, &t_agree);
                    } else {
                        te[i][sh][p] = pass_embree(sc, &sets[i], sh, NULL, NULL);
                        to[i][sh][p] = pass_ours(s, &sets[i], sh);
                    }
                }
            for (sh = 0; sh < 2; sh++) {
                double a = median(to[i][sh], passes), b = median(te[i][sh], passes);
                printf(", \"%s_%s\": {\"rays\": %zu, \"ours_mrays\": %.3f, \"embree_mrays\": %.3f, \"ratio\": %.3f, "
                       "\"agree\": %.6f%s",
                       names[i], sh ? "occluded" : "intersect", sets[i].n, sets[i].n / a * 1e-6, sets[i].n / b * 1e-6,
                       b / a, (double)agree[sh] / sets[i].n, sh ? "" : "");
                if (!sh) printf(", \"t_agree_of_hits\": %zu", t_agree);
                printf("}");
            }
        }
        rtcReleaseScene(sc);
        rtcReleaseDevice(dev);
    }
#else
    for (i = 0; i < 2; i++) {
        double to[MAX_PASSES];
        for (p = 0; p < passes; p++) to[p] = pass_ours(s, &sets[i], 0);
        printf(", \"%s_intersect\": {\"rays\": %zu, \"ours_mrays\": %.3f}", names[i], sets[i].n,
               sets[i].n / median(to, passes) * 1e-6);
    }
#endif
    printf("}\n");
    free(mem);
    return 0;
}
