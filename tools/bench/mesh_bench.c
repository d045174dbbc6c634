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
 *   mesh_bench -instances K [-group M] [-n N] [-passes P] [-rays R]: K
 *              instances of the mesh (rotated, unevenly scaled, every
 *              third mirrored, on a grid; n = 158 by default: 99856
 *              triangles): bytes of the block with K against 1 instance,
 *              per instance, and single-ray speed on eye rays over the grid
 *              and random segments in its box, against Embree's instances
 *              of a scene holding the mesh (RTC_GEOMETRY_TYPE_INSTANCE,
 *              its memory monitor the same way).  -group M: the mesh cut
 *              into M meshes (sectors round its ring) made one group
 *              (rt_scene_add_group) and the instances place the group,
 *              for the cost of the group level; Embree's instanced scene
 *              then holds the M geometries.
 * Prints one JSON object on stdout. */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE 1   /* MADV_HUGEPAGE (bench_time.h) is a Linux extension */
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

/* ---- -instances: the placements, a grid of g x g cells 3 apart */
static void placement(int k, int g, float xf[12])
{
    double a = 0.7 * k, c = cos(a), s = sin(a), sx = (k % 3 == 0 ? -1 : 1) * (0.8 + 0.05 * (k % 5)), sy = 0.6 + 0.1 * (k % 4);
    memset(xf, 0, 12 * sizeof *xf);
    xf[0] = (float)(c * sx); xf[2] = (float)s; xf[3] = (float)(3.0 * (k % g));
    xf[5] = (float)sy; xf[7] = (float)(0.2 * (k % 7));
    xf[8] = (float)(-s * sx); xf[10] = (float)c; xf[11] = (float)(3.0 * (k / g));
}

/* The torus's triangles reordered sector by sector round its ring (nu
 * quads round it), so that the runs of triangles the parts take are
 * separate pieces, as a model's parts are. */
static void sector_order(mesh *m, int nu, uint32_t parts)
{
    uint32_t *ix = xmalloc(3 * sizeof(uint32_t) * m->nt), k, t, o = 0;
    for (k = 0; k < parts; k++)
        for (t = 0; t < m->nt; t++)
            if ((uint32_t)((t / 2) % (uint32_t)nu) * parts / (uint32_t)nu == k) {
                memcpy(ix + 3 * (size_t)o, m->ix + 3 * (size_t)t, 3 * sizeof(uint32_t));
                o++;
            }
    free(m->ix);
    m->ix = ix;
}

static rt_scene *instanced_scene(const mesh *m, uint32_t k, uint32_t parts, void **mem, size_t *bytes, double *commit_s)
{
    rt_capacity cap;
    rt_material mat;
    rt_scene *s;
    uint32_t i, g = (uint32_t)ceil(sqrt((double)k));
    int32_t target, ids[64];
    double t0;
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.meshes = parts ? parts : 1; cap.mesh_vertices = (parts ? parts : 1) * m->nv;
    cap.mesh_triangles = m->nt; cap.instances = k;
    if (parts) { cap.groups = 1; cap.group_members = parts; }
    *bytes = rt_scene_bytes(&cap);
    *mem = xmalloc(*bytes);
    bench_huge_pages(*mem, *bytes);
    if (rt_scene_init(*mem, *bytes, &cap, &s)) { fprintf(stderr, "mesh_bench: init failed\n"); exit(1); }
    rt_material_default(&mat);
    rt_scene_add_material(s, &mat);
    for (i = 0; i < (parts ? parts : 1); i++) {
        uint32_t a = parts ? m->nt / parts * i : 0, b = parts && i + 1 < parts ? m->nt / parts * (i + 1) : m->nt;
        /* every part keeps all the vertices (the simplest cut; the bytes
         * of the group level are the difference to measure) */
        ids[i] = rt_scene_add_mesh(s, m->pos, m->nv, NULL, NULL, m->ix + 3 * (size_t)a, b - a, 0, NULL, NULL);
        if (ids[i] < 0 || rt_scene_set_mesh_visible(s, ids[i], 0)) { fprintf(stderr, "mesh_bench: %s\n", rt_scene_last_error(s)); exit(1); }
    }
    target = parts ? rt_scene_add_group(s, ids, parts) : ids[0];
    for (i = 0; i < k; i++) {
        float xf[12];
        placement((int)i, (int)g, xf);
        if (target < 0 || rt_scene_add_instance(s, target, xf, -1) < 0) {
            fprintf(stderr, "mesh_bench: %s\n", rt_scene_last_error(s));
            exit(1);
        }
    }
    t0 = cpu_s();
    rt_scene_commit(s);
    *commit_s = cpu_s() - t0;
    return s;
}

static int instances_main(const mesh *m, uint32_t k, uint32_t parts, int passes, size_t nrand, int w)
{
    void *mem1, *mem;
    size_t b1, bk, i;
    double c1, ck;
    uint32_t g = (uint32_t)ceil(sqrt((double)k));
    rt_scene *s1 = instanced_scene(m, 1, parts, &mem1, &b1, &c1), *s;
    ray_set sets[2];
    const char *names[2] = {"eye", "random"};
    rt_camera cam;
    int x, y, p, j;
    float span = 3.0f * (float)g;
    free(mem1);
    (void)s1;
    s = instanced_scene(m, k, parts, &mem, &bk, &ck);
    /* eye rays over the grid, random segments inside its box */
    memset(&cam, 0, sizeof cam);
    cam.from.x = 0.5f * span; cam.from.y = 0.6f * span + 2; cam.from.z = -0.35f * span - 2;
    cam.at.x = 0.5f * span - 1.5f; cam.at.z = 0.5f * span - 1.5f; cam.up.y = 1; cam.fov = 50;
    sets[0].n = (size_t)w * w;
    sets[0].r = xmalloc(sizeof *sets[0].r * sets[0].n);
    for (y = 0; y < w; y++)
        for (x = 0; x < w; x++) rt_camera_ray(&cam, w, w, (float)x + 0.5f, (float)y + 0.5f, &sets[0].r[(size_t)y * w + x], NULL);
    sets[1].n = nrand;
    sets[1].r = xmalloc(sizeof *sets[1].r * nrand);
    for (i = 0; i < nrand; i++) {
        rt_vec3 a, b;
        a.x = span * urand() - 1.5f; a.y = urand() - 0.5f; a.z = span * urand() - 1.5f;
        b.x = span * urand() - 1.5f; b.y = urand() - 0.5f; b.z = span * urand() - 1.5f;
        sets[1].r[i].origin = a;
        sets[1].r[i].dir.x = b.x - a.x; sets[1].r[i].dir.y = b.y - a.y; sets[1].r[i].dir.z = b.z - a.z;
    }
    for (j = 0; j < 2; j++) { sets[j].hit = xmalloc(sets[j].n); sets[j].t = xmalloc(sizeof(float) * sets[j].n); }
    printf("{\"triangles\": %u, \"instances\": %u, \"group_members\": %u, \"ours_bytes_1\": %zu, \"ours_bytes\": %zu, "
           "\"ours_bytes_per_instance\": %.1f, \"ours_commit_s\": %.4f",
           m->nt, k, parts, b1, bk, (double)(bk - b1) / (k - 1), ck);
#ifdef WITH_EMBREE
    {
        RTCDevice dev = rtcNewDevice("threads=1");
        long long e1 = 0, ek = 0;
        double te[2][2][MAX_PASSES], to[2][2][MAX_PASSES], tb = 0;
        int round;
        RTCScene top = NULL, proto = NULL;
        rtcSetDeviceMemoryMonitorFunction(dev, monitor, NULL);
        for (round = 0; round < 2; round++) {   /* 1 instance, then k: the bytes per instance */
            uint32_t n = round ? k : 1, q;
            if (top) { rtcReleaseScene(top); rtcReleaseScene(proto); }
            mem_now = mem_peak = 0;
            tb = cpu_s();
            proto = rtcNewScene(dev);
            for (q = 0; q < (parts ? parts : 1); q++) {
                mesh part = *m;
                uint32_t a = parts ? m->nt / parts * q : 0, b = parts && q + 1 < parts ? m->nt / parts * (q + 1) : m->nt;
                RTCGeometry geo;
                part.ix = m->ix + 3 * (size_t)a;
                part.nt = b - a;
                geo = embree_mesh(dev, &part);
                rtcAttachGeometry(proto, geo);
                rtcReleaseGeometry(geo);
            }
            rtcCommitScene(proto);
            top = rtcNewScene(dev);
            for (q = 0; q < n; q++) {
                float xf[12];
                RTCGeometry inst = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE);
                placement((int)q, (int)g, xf);
                rtcSetGeometryInstancedScene(inst, proto);
                rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, xf);
                rtcCommitGeometry(inst);
                rtcAttachGeometry(top, inst);
                rtcReleaseGeometry(inst);
            }
            rtcCommitScene(top);
            tb = cpu_s() - tb;
            if (round) ek = mem_now; else e1 = mem_now;
        }
        printf(", \"embree_bytes_1\": %lld, \"embree_bytes\": %lld, \"embree_bytes_per_instance\": %.1f, "
               "\"embree_build_s\": %.4f", e1, ek, (double)(ek - e1) / (k - 1), tb);
        for (j = 0; j < 2; j++) {
            size_t agree[2] = {0, 0}, t_agree = 0;
            int sh;
            for (p = 0; p < passes; p++)
                for (sh = 0; sh < 2; sh++) {
                    if (p % 2 == 0) {
                        to[j][sh][p] = pass_ours(s, &sets[j], sh);
                        te[j][sh][p] = pass_embree(top, &sets[j], sh, p == 0 ? &agree[sh] : NULL, &t_agree);
                    } else {
                        te[j][sh][p] = pass_embree(top, &sets[j], sh, NULL, NULL);
                        to[j][sh][p] = pass_ours(s, &sets[j], sh);
                    }
                }
            for (sh = 0; sh < 2; sh++) {
                double a = median(to[j][sh], passes), b = median(te[j][sh], passes);
                printf(", \"%s_%s\": {\"rays\": %zu, \"ours_mrays\": %.3f, \"embree_mrays\": %.3f, \"ratio\": %.3f, "
                       "\"agree\": %.6f",
                       names[j], sh ? "occluded" : "intersect", sets[j].n, sets[j].n / a * 1e-6, sets[j].n / b * 1e-6,
                       b / a, (double)agree[sh] / sets[j].n);
                if (!sh) printf(", \"t_agree_of_hits\": %zu", t_agree);
                printf("}");
            }
        }
        rtcReleaseScene(top);
        rtcReleaseScene(proto);
        rtcReleaseDevice(dev);
    }
#else
    for (j = 0; j < 2; j++) {
        double to[MAX_PASSES];
        for (p = 0; p < passes; p++) to[p] = pass_ours(s, &sets[j], 0);
        printf(", \"%s_intersect\": {\"rays\": %zu, \"ours_mrays\": %.3f}", names[j], sets[j].n,
               sets[j].n / median(to, passes) * 1e-6);
    }
#endif
    printf("}\n");
    free(mem);
    return 0;
}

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
    bench_huge_pages(*mem, *bytes);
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
    t0 = cpu_s();
    rt_scene_commit(s);
    *commit_s = cpu_s() - t0;
    return s;
}

int main(int argc, char **argv)
{
    int n = 500, passes = 5, i, p, w = 1024, n_set = 0;
    uint32_t instances = 0, parts = 0;
    size_t nrand = 1000000;
    mesh m;
    void *mem;
    size_t bytes, used;
    double add_s, commit_s;
    rt_scene *s;
    ray_set sets[2];
    const char *names[2] = {"eye", "random"};
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-n") && i + 1 < argc) { n = atoi(argv[++i]); n_set = 1; }
        else if (!strcmp(argv[i], "-instances") && i + 1 < argc) instances = (uint32_t)atoi(argv[++i]);
        else if (!strcmp(argv[i], "-group") && i + 1 < argc) parts = (uint32_t)atoi(argv[++i]);
        else if (!strcmp(argv[i], "-triangles")) triangles_alone = 1;
        else if (!strcmp(argv[i], "-passes") && i + 1 < argc) passes = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-rays") && i + 1 < argc) { nrand = (size_t)atol(argv[++i]); w = (int)sqrt((double)nrand); }
        else {
            fprintf(stderr, "usage: mesh_bench [-n N] [-passes P] [-rays R] [-triangles]\n"
                            "       mesh_bench -instances K [-group M] [-n N] [-passes P] [-rays R]\n");
            return 2;
        }
    }
    if (passes < 1) passes = 1;
    if (passes > MAX_PASSES) passes = MAX_PASSES;
    if (instances) {
        if (instances < 2 || parts > 64) { fprintf(stderr, "mesh_bench: -instances 2.. and -group 0..64\n"); return 2; }
        make_torus(&m, n_set ? n : 158);
        if (parts) sector_order(&m, 2 * (n_set ? n : 158), parts);
        return instances_main(&m, instances, parts, passes, nrand, w);
    }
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
