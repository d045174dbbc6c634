/* scale_bench.c -- how build time, trace speed and memory grow with the
 * number of primitives, whitted against Embree 3 on the same generated
 * geometry, single thread.
 *
 *   scale_bench [-kind mesh|tri|sph] [-W 256] [-H 256] [-passes 3] [-tpasses P] [-threads T] [-refit] [-no-huge]
 *               [-write DIR] N ...
 *
 * mesh: a rolling height field of about N triangles (k x k quads, two
 * triangles each, shared vertices: what a mesh from a scanner or a
 * terrain holds) through rt_scene_add_mesh; tri: the same triangles one
 * rt_scene_add_triangle each (how NFF files arrive); sph: N random spheres filling a unit cube to a fixed
 * density (balls-like).  For each N: whitted's scene block (adds timed
 * apart from rt_scene_commit, which is the build; the block's bytes in
 * use) and Embree's scene (rtcCommitScene, and the bytes its device's
 * memory monitor reports, the index and vertex buffers included), each
 * built `passes` times (median); then W x H primary rays from a camera
 * that frames the geometry and, from every hit, one shadow ray to a point
 * light, traced by rt_intersect / rt_occluded and rtcIntersect1 /
 * rtcOccluded1 (median of passes, thread CPU time).  With -threads T (> 1)
 * the build is also timed in wall time on T threads, ours through
 * rt_scene_commit_parallel and wt_task_runner, Embree's on a device of T
 * threads, beside both on one thread in wall time (the speed-up is then
 * wall against wall, on the same machine in the same run).  One JSON
 * object per N on stdout.  With -refit (meshes and spheres): the geometry
 * is moved by a smooth wave of 1%, 10% and 50% of the scene's size; for
 * each, rt_scene_refit against a rebuild (rt_scene_commit after the same
 * updates), times (median of passes) and primary-ray throughput after
 * each, as "refit": [...].  With -write DIR nothing is timed: the scenes
 * are written to DIR as NFF and POV-Ray files (write_scenes).  -tpasses P
 * traces P passes (default: as many as the build's), so that one build
 * can be timed against many trace passes.  Our block comes from
 * wt_block_alloc (2 MB pages where the system gives them, as Embree
 * takes for its own memory); -no-huge: malloc'd, on 4 KB pages.  Built without WITH_EMBREE it measures only our side.
 * The scenes are generated here, never stored. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <pthread.h>
#include "whitted.h"
#include "bench_time.h"
#include "whitted_tools.h"
#include "internal.h"   /* the tree, for its SAH cost (built against the static library) */
#ifdef WITH_EMBREE
#include <embree3/rtcore.h>
#endif


static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* ---- generated geometry */

typedef struct {
    int sph, mesh;
    uint32_t nv, nt, ns;
    float *v;          /* nv x 3 */
    uint32_t *ix;      /* nt x 3 */
    float *s;          /* ns x 4: centre, radius */
    rt_camera cam;
    rt_vec3 light;
} geometry;

static float height(float x, float y)
{
    return 0.08f * sinf(9 * x) * cosf(7 * y) + 0.03f * sinf(31 * x + 17 * y);
}

#define RNG_SEED 0x9E3779B97F4A7C15ull
static uint64_t rng_state = RNG_SEED;
static float rnd(void)
{
    /* xorshift64*: repeatable across runs and platforms */
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (float)((rng_state * 2685821657736338717ull) >> 40) / 16777216.0f;
}

static int make_geometry(geometry *g, int sph, uint32_t n)
{
    memset(g, 0, sizeof *g);
    g->sph = sph;
    rng_state = RNG_SEED;   /* each size the same scene whatever ran before it (-write's files too) */
    if (!sph) {
        uint32_t k = (uint32_t)ceil(sqrt(n / 2.0)), i, j;
        if (k < 1) k = 1;
        g->nv = (k + 1) * (k + 1);
        g->nt = 2 * k * k;
        g->v = malloc(sizeof(float) * 3 * g->nv);
        g->ix = malloc(sizeof(uint32_t) * 3 * g->nt);
        if (!g->v || !g->ix) return -1;
        for (i = 0; i <= k; i++)
            for (j = 0; j <= k; j++) {
                float *p = g->v + 3 * (i * (k + 1) + j);
                p[0] = (float)i / (float)k;
                p[1] = (float)j / (float)k;
                p[2] = height(p[0], p[1]);
            }
        for (i = 0; i < k; i++)
            for (j = 0; j < k; j++) {
                uint32_t a = i * (k + 1) + j, b = a + k + 1, c = b + 1, d = a + 1, *t = g->ix + 6 * (i * k + j);
                t[0] = a; t[1] = b; t[2] = c;
                t[3] = a; t[4] = c; t[5] = d;
            }
        g->cam.from = (rt_vec3){0.5f, -0.9f, 0.9f};
        g->cam.at = (rt_vec3){0.5f, 0.45f, 0.0f};
        g->light = (rt_vec3){2.0f, -2.0f, 4.0f};
    } else {
        /* Spheres filling about a tenth of the cube, as in SPD balls'
         * deeper levels. */
        uint32_t i;
        float r = cbrtf(0.1f * 3.0f / (4.0f * 3.14159265f * (float)n));
        g->ns = n;
        g->s = malloc(sizeof(float) * 4 * n);
        if (!g->s) return -1;
        for (i = 0; i < n; i++) {
            g->s[4 * i] = rnd();
            g->s[4 * i + 1] = rnd();
            g->s[4 * i + 2] = rnd();
            g->s[4 * i + 3] = r;
        }
        g->cam.from = (rt_vec3){2.1f, 1.3f, 1.7f};
        g->cam.at = (rt_vec3){0.5f, 0.5f, 0.5f};
        g->light = (rt_vec3){4.0f, 3.0f, 5.0f};
    }
    g->cam.up = (rt_vec3){0, 0, 1};
    g->cam.fov = 40.0f;
    return 0;
}

/* ---- the same geometry as scene files, for the whole-process comparison
 * with Tachyon and POV-Ray (scale.py runs them and our CLI on these):
 * NFF (what our CLI and Tachyon read: `p 3` triangles, `s` spheres) and a
 * POV-Ray 3.7 scene (mesh2 for the height field, one sphere each), both
 * with the camera, light and image size the rays here use, one matte
 * material, no secondary rays, and the 0.1 ambient our NFF load adds
 * (docs/nff.md) given to the peers too.  Numbers in "%.7g", within a
 * unit of the 7th digit of the floats traced here (SPD files carry 6 or
 * fewer).  Written to DIR by `-write DIR`, removed by scale.py after the
 * runs: never committed. */

static const float write_rgb[3] = {0.9f, 0.6f, 0.3f};

static int write_nff(const geometry *g, const char *path, int w, int h)
{
    FILE *f = fopen(path, "w");
    uint32_t i;
    int c;
    if (!f) return -1;
    fprintf(f, "b 0.1 0.15 0.3\nv\nfrom %.7g %.7g %.7g\nat %.7g %.7g %.7g\nup %.7g %.7g %.7g\nangle %.7g\n"
            "hither 0\nresolution %d %d\nl %.7g %.7g %.7g\nf %.7g %.7g %.7g 1 0 0 0 1\n",
            (double)g->cam.from.x, (double)g->cam.from.y, (double)g->cam.from.z, (double)g->cam.at.x,
            (double)g->cam.at.y, (double)g->cam.at.z, (double)g->cam.up.x, (double)g->cam.up.y, (double)g->cam.up.z,
            (double)g->cam.fov, w, h, (double)g->light.x, (double)g->light.y, (double)g->light.z,
            (double)write_rgb[0], (double)write_rgb[1], (double)write_rgb[2]);
    for (i = 0; i < g->nt; i++) {
        fputs("p 3\n", f);
        for (c = 0; c < 3; c++) {
            const float *p = g->v + 3 * g->ix[3 * i + c];
            fprintf(f, "%.7g %.7g %.7g\n", (double)p[0], (double)p[1], (double)p[2]);
        }
    }
    for (i = 0; i < g->ns; i++) {
        const float *p = g->s + 4 * i;
        fprintf(f, "s %.7g %.7g %.7g %.7g\n", (double)p[0], (double)p[1], (double)p[2], (double)p[3]);
    }
    return fclose(f) ? -1 : 0;
}

static void unit(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    v[0] /= l; v[1] /= l; v[2] /= l;
}

static void cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* POV-Ray's camera as the SPD's .pov files give it (scenes/spd-pov):
 * unit direction, and right = direction x up and up = right x direction
 * spanning the whole image, which keeps the right-handed scene unmirrored
 * in POV-Ray's left-handed frame.  NFF's angle runs between the centres
 * of the top and bottom pixel rows, POV-Ray's up between the image's
 * edges: hence h / (h - 1). */
static int write_pov(const geometry *g, const char *path, int w, int h)
{
    FILE *f = fopen(path, "w");
    double d[3] = {g->cam.at.x - g->cam.from.x, g->cam.at.y - g->cam.from.y, g->cam.at.z - g->cam.from.z};
    double u0[3] = {g->cam.up.x, g->cam.up.y, g->cam.up.z}, r[3], u[3];
    double span = 2 * tan(g->cam.fov * 3.14159265358979 / 360) * (h > 1 ? (double)h / (h - 1) : 1);
    uint32_t i;
    int c;
    if (!f) return -1;
    unit(d);
    cross(d, u0, r);
    unit(r);
    cross(r, d, u);
    for (c = 0; c < 3; c++) {
        r[c] *= span * w / h;
        u[c] *= span;
    }
    fprintf(f, "#version 3.7;\nglobal_settings { assumed_gamma 1.0 max_trace_level 5 }\n"
            "background { color rgb <0.1, 0.15, 0.3> }\n"
            "camera {\n    location <%.7g, %.7g, %.7g>\n    direction <%.7g, %.7g, %.7g>\n"
            "    right <%.7g, %.7g, %.7g>\n    up <%.7g, %.7g, %.7g>\n}\n"
            "light_source { <%.7g, %.7g, %.7g> color rgb <1, 1, 1> }\n"
            "#declare T = texture { pigment { color rgb <%.7g, %.7g, %.7g> } finish { ambient 0.1 diffuse 1 } }\n",
            (double)g->cam.from.x, (double)g->cam.from.y, (double)g->cam.from.z, d[0], d[1], d[2], r[0], r[1], r[2],
            u[0], u[1], u[2], (double)g->light.x, (double)g->light.y, (double)g->light.z,
            (double)write_rgb[0], (double)write_rgb[1], (double)write_rgb[2]);
    if (g->nt) {
        fprintf(f, "mesh2 {\n  vertex_vectors { %u", (unsigned)g->nv);
        for (i = 0; i < g->nv; i++)
            fprintf(f, ",\n    <%.7g, %.7g, %.7g>", (double)g->v[3 * i], (double)g->v[3 * i + 1],
                    (double)g->v[3 * i + 2]);
        fprintf(f, "\n  }\n  face_indices { %u", (unsigned)g->nt);
        for (i = 0; i < g->nt; i++)
            fprintf(f, ",\n    <%u, %u, %u>", (unsigned)g->ix[3 * i], (unsigned)g->ix[3 * i + 1],
                    (unsigned)g->ix[3 * i + 2]);
        fputs("\n  }\n  texture { T }\n}\n", f);
    }
    for (i = 0; i < g->ns; i++) {
        const float *p = g->s + 4 * i;
        fprintf(f, "sphere { <%.7g, %.7g, %.7g>, %.7g texture { T } }\n", (double)p[0], (double)p[1], (double)p[2],
                (double)p[3]);
    }
    return fclose(f) ? -1 : 0;
}

/* Tachyon reads NFF but ignores its `angle` (0.99b6: the same image for
 * angle 20, 40 and 60, framed wider than ours), so it gets its own scene
 * language, whose ZOOM sets the image plane's height at distance 1 to
 * 1 / ZOOM, edge to edge (hence h / (h - 1) as for POV-Ray); TRI for the
 * NFF's `p 3`, a light of radius 0 (NFF's lights are drawn as visible
 * spheres of radius 1).  Its camera's right is up x view, which mirrors a
 * right-handed scene; every x is written negated, so that the mirror of
 * the mirrored scene is our image. */
static int write_tachyon(const geometry *g, const char *path, int w, int h)
{
    FILE *f = fopen(path, "w");
    double d[3] = {g->cam.at.x - g->cam.from.x, g->cam.at.y - g->cam.from.y, g->cam.at.z - g->cam.from.z};
    double span = 2 * tan(g->cam.fov * 3.14159265358979 / 360) * (h > 1 ? (double)h / (h - 1) : 1);
    uint32_t i;
    int c;
    if (!f) return -1;
    unit(d);
    fprintf(f, "BEGIN_SCENE\n  RESOLUTION %d %d\nCAMERA\n  ZOOM %.7g\n  ASPECTRATIO 1.0\n  ANTIALIASING 0\n"
            "  RAYDEPTH 5\n  CENTER %.7g %.7g %.7g\n  VIEWDIR %.7g %.7g %.7g\n  UPDIR %.7g %.7g %.7g\nEND_CAMERA\n"
            "BACKGROUND 0.1 0.15 0.3\nLIGHT CENTER %.7g %.7g %.7g RAD 0 COLOR 1 1 1\n"
            "TEXDEF T AMBIENT 0.1 DIFFUSE 1 SPECULAR 0 OPACITY 1 COLOR %.7g %.7g %.7g TEXFUNC 0\n",
            w, h, 1 / span, -(double)g->cam.from.x, (double)g->cam.from.y, (double)g->cam.from.z, -d[0], d[1], d[2],
            -(double)g->cam.up.x, (double)g->cam.up.y, (double)g->cam.up.z, -(double)g->light.x, (double)g->light.y,
            (double)g->light.z, (double)write_rgb[0], (double)write_rgb[1], (double)write_rgb[2]);
    for (i = 0; i < g->nt; i++) {
        fputs("TRI", f);
        for (c = 0; c < 3; c++) {
            const float *p = g->v + 3 * g->ix[3 * i + c];
            fprintf(f, " V%d %.7g %.7g %.7g", c, -(double)p[0], (double)p[1], (double)p[2]);
        }
        fputs(" T\n", f);
    }
    for (i = 0; i < g->ns; i++) {
        const float *p = g->s + 4 * i;
        fprintf(f, "SPHERE CENTER %.7g %.7g %.7g RAD %.7g T\n", -(double)p[0], (double)p[1], (double)p[2], (double)p[3]);
    }
    fputs("END_SCENE\n", f);
    return fclose(f) ? -1 : 0;
}

/* -write DIR: DIR/KIND_N.nff, .dat (Tachyon) and .pov for each N, and a JSON
 * line naming them with the primitive count; nothing is timed. */
static int write_scenes(int sph, uint32_t n, int w, int h, const char *dir)
{
    geometry g;
    char nff[4096], pov[4096], dat[4096];
    const char *kind = sph ? "sph" : "tri";
    int bad;
    if (make_geometry(&g, sph, n)) return -1;
    snprintf(nff, sizeof nff, "%s/%s_%u.nff", dir, kind, (unsigned)n);
    snprintf(pov, sizeof pov, "%s/%s_%u.pov", dir, kind, (unsigned)n);
    snprintf(dat, sizeof dat, "%s/%s_%u.dat", dir, kind, (unsigned)n);
    bad = write_nff(&g, nff, w, h) || write_pov(&g, pov, w, h) || write_tachyon(&g, dat, w, h);
    if (bad) fprintf(stderr, "scale_bench: cannot write the scenes of %u in %s\n", (unsigned)n, dir);
    else
        printf("{\"kind\": \"%s\", \"n\": %u, \"width\": %d, \"height\": %d, \"nff\": \"%s\", \"pov\": \"%s\", "
               "\"dat\": \"%s\"}\n", kind, (unsigned)(sph ? g.ns : g.nt), w, h, nff, pov, dat);
    fflush(stdout);
    free(g.v);
    free(g.ix);
    free(g.s);
    return bad ? -1 : 0;
}

/* ---- whitted */

typedef struct {
    void *mem;
    size_t bytes;
    rt_scene *s;
} ours;

/* A runner that runs every task on the calling thread and adds up the
 * thread CPU time spent inside them: the build's share that the tasks
 * hold, which bounds the speed-up on T threads at 1 / (1 - share +
 * share / T) (Amdahl). */
static double task_cpu_s;
static void timing_runner(void *ud, rt_task_fn fn, void *ctx, int32_t count)
{
    double t0 = cpu_s();
    int32_t i;
    (void)ud;
    for (i = 0; i < count; i++) fn(ctx, i);
    task_cpu_s += cpu_s() - t0;
}

/* The critical path of a two-thread build in thread CPU time, which the
 * machine's load does not stretch: each runner call's tasks run here one
 * after another, each timed, and are scheduled as wt_task_runner hands
 * them out (in order, each to the thread that is free first); the call
 * costs the busier thread's total, and the work between calls runs on
 * this thread alone.  On two idle cores the build's wall time would be
 * about that, plus what the model leaves out: waking the workers and the
 * two threads sharing the memory bus.  (Two real threads measured this
 * way gave a load-dependent answer: under load the worker often started
 * after the caller had taken every task.) */
static double crit_tasks_s, crit_main_s, crit_total_s;
static void crit_runner(void *ud, rt_task_fn fn, void *ctx, int32_t count)
{
    double busy[2] = {0, 0}, t0 = cpu_s();
    int32_t i;
    (void)ud;
    for (i = 0; i < count; i++) {
        double a = cpu_s();
        fn(ctx, i);
        busy[busy[1] < busy[0]] += cpu_s() - a;
    }
    crit_main_s += cpu_s() - t0;
    crit_tasks_s += busy[0] > busy[1] ? busy[0] : busy[1];
}

/* threads 0: rt_scene_commit timed in thread CPU time; -2: the critical
 * path on two threads (crit_runner) in *build_s; -1: the same
 * through timing_runner; else wall time of rt_scene_commit_parallel on
 * that many threads. */
/* -no-huge: the scene block on the default 4 KB pages; -tpasses N: trace
 * passes (default: as many as build passes). */
static int huge_pages = 1, trace_passes = 0;

static int ours_build(ours *o, const geometry *g, int32_t threads, double *add_s, double *build_s)
{
    rt_capacity cap;
    rt_material m;
    int32_t mat;
    uint32_t i;
    double t0, t1;
    memset(&cap, 0, sizeof cap);
    cap.materials = 1;
    cap.lights = 1;
    if (g->mesh) {
        cap.meshes = 1;
        cap.mesh_vertices = g->nv;
        cap.mesh_triangles = g->nt;
    } else
        cap.triangles = g->nt;
    cap.spheres = g->ns;
    o->bytes = rt_scene_bytes(&cap);
    /* wt_block_alloc, as the CLI's loaders: huge pages where the system
     * gives them, as Embree takes for its build memory (so neither side
     * pays 4 KiB first-touch faults the other does not); -no-huge: malloc. */
    if (!o->bytes || !(o->mem = huge_pages ? wt_block_alloc(o->bytes) : malloc(o->bytes))) return -1;
    if (rt_scene_init(o->mem, o->bytes, &cap, &o->s) != RT_OK) return -1;
    rt_material_default(&m);
    mat = rt_scene_add_material(o->s, &m);
    rt_scene_add_point_light(o->s, g->light, (rt_vec3){1, 1, 1}, RT_FALLOFF_NONE);
    t0 = cpu_s();
    if (g->mesh && rt_scene_add_mesh(o->s, g->v, g->nv, NULL, NULL, g->ix, g->nt, mat, NULL, NULL) < 0) return -1;
    for (i = 0; !g->mesh && i < g->nt; i++) {
        rt_vec3 v[3];
        int c;
        for (c = 0; c < 3; c++) {
            const float *p = g->v + 3 * g->ix[3 * i + c];
            v[c].x = p[0];
            v[c].y = p[1];
            v[c].z = p[2];
        }
        if (rt_scene_add_triangle(o->s, v, NULL, mat) < 0) return -1;
    }
    for (i = 0; i < g->ns; i++) {
        const float *p = g->s + 4 * i;
        if (rt_scene_add_sphere(o->s, (rt_vec3){p[0], p[1], p[2]}, p[3], mat, 0) < 0) return -1;
    }
    t1 = cpu_s();
    *add_s = t1 - t0;
    if (threads == -2) {
        crit_tasks_s = crit_main_s = 0;
        if (rt_scene_commit_parallel(o->s, crit_runner, NULL) != RT_OK) return -1;
        crit_total_s = cpu_s() - t1;
        *build_s = (crit_total_s - crit_main_s) + crit_tasks_s;
        return 0;
    }
    if (threads < 0) {
        task_cpu_s = 0;
        if (rt_scene_commit_parallel(o->s, timing_runner, NULL) != RT_OK) return -1;
        *build_s = cpu_s() - t1;
        return 0;
    }
    if (threads) {
        double w0 = wall_s();
        if (rt_scene_commit_parallel(o->s, wt_task_runner, &threads) != RT_OK) return -1;
        *build_s = wall_s() - w0;
        return 0;
    }
    if (rt_scene_commit(o->s) != RT_OK) return -1;
    *build_s = cpu_s() - t1;
    return 0;
}

/* ---- the tree's SAH cost: the expected work of a ray through the scene's
 * box, a wide node visit costing 1 and a leaf its blocks of four (or its
 * references; a mesh's reference its own tree's cost), each weighted by
 * its box's area over the root's (surface area heuristic, MacDonald and
 * Booth 1990).  A builder change that keeps this and the trace speed
 * keeps the tree's quality. */
static double half_area(const float lo[3], const float hi[3])
{
    double x = hi[0] - lo[0], y = hi[1] - lo[1], z = hi[2] - lo[2];
    return x < 0 ? 0 : x * y + y * z + z * x;
}

static double mesh_sah(const rt_scene *s, const prim_mesh *m, uint32_t node, double area);
static double wide_sah(const rt_scene *s, const wide_node *nodes, int mesh, const prim_mesh *m, uint32_t node,
                       double area)
{
    const wide_node *n = &nodes[node];
    double c = area;   /* this node's visit */
    int k;
    for (k = 0; k < NODE_W; k++) {
        float lo[3] = {n->b[0][k], n->b[1][k], n->b[2][k]}, hi[3] = {n->b[3][k], n->b[4][k], n->b[5][k]};
        double a = half_area(lo, hi);
        uint32_t first = n->child[k], cnt = n->count[k], j;
        if (first == NO_REF) continue;
        if (!cnt) { c += wide_sah(s, nodes, mesh, m, first, a); continue; }
        if (mesh) { c += a * (double)((first + cnt - 1) / 4 - first / 4 + 1); continue; }
        if (cnt & (TRI4_LEAF | SPH4_LEAF)) { c += a * (double)(((cnt & LEAF_COUNT) + 3) / 4); continue; }
        for (j = 0; j < cnt; j++) {
            uint32_t r = s->refs[first + j];
            if (REF_KIND(r) == RT_KIND_MESH) c += mesh_sah(s, &s->meshes[REF_INDEX(r)], 0, a);
            else c += a;
        }
    }
    (void)m;
    return c;
}

static double mesh_sah(const rt_scene *s, const prim_mesh *m, uint32_t node, double area)
{
    const wide_node *nodes = (const wide_node *)(const void *)(s->mesh_heap + (size_t)m->node_at * MESH_UNIT);
    bvh_box b = m->box;
    double root = half_area(b.lo, b.hi);
    return root > 0 ? wide_sah(s, nodes, 1, m, node, 1.0) * area : 0;
}

static double tree_sah(const rt_scene *s)
{
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    int k, a;
    if (!s->wide_count) return 0;
    for (k = 0; k < NODE_W; k++)
        if (s->wide[0].child[k] != NO_REF)
            for (a = 0; a < 3; a++) {
                if (s->wide[0].b[a][k] < lo[a]) lo[a] = s->wide[0].b[a][k];
                if (s->wide[0].b[3 + a][k] > hi[a]) hi[a] = s->wide[0].b[3 + a][k];
            }
    return wide_sah(s, s->wide, 0, NULL, 0, half_area(lo, hi)) / half_area(lo, hi);
}

/* ---- rays: the same numbers go to both tracers */

typedef struct {
    rt_ray *ray;
    float *tmin, *tmax;
    size_t n;
} ray_set;

static int ray_set_alloc(ray_set *r, size_t n)
{
    r->ray = malloc(sizeof(rt_ray) * n);
    r->tmin = malloc(sizeof(float) * n);
    r->tmax = malloc(sizeof(float) * n);
    r->n = 0;
    return r->ray && r->tmin && r->tmax ? 0 : -1;
}

static void ray_set_free(ray_set *r)
{
    free(r->ray);
    free(r->tmin);
    free(r->tmax);
}

/* Primary rays through the pixel centres and, from each hit, a shadow ray
 * to the light leaving from just off the surface on the light's side. */
static int make_rays(const geometry *g, const ours *o, int w, int h, ray_set *p, ray_set *sh)
{
    int x, y;
    if (ray_set_alloc(p, (size_t)w * (size_t)h) || ray_set_alloc(sh, (size_t)w * (size_t)h)) return -1;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            rt_hit hit;
            size_t k = p->n++;
            float t0;
            rt_camera_ray(&g->cam, w, h, (float)x + 0.5f, (float)y + 0.5f, &p->ray[k], &t0);
            p->tmin[k] = t0;
            p->tmax[k] = INFINITY;
            if (rt_intersect(o->s, &p->ray[k], t0, INFINITY, &hit) == RT_HIT) {
                rt_vec3 d = {g->light.x - hit.point.x, g->light.y - hit.point.y, g->light.z - hit.point.z};
                float side = d.x * hit.geom_normal.x + d.y * hit.geom_normal.y + d.z * hit.geom_normal.z;
                float e = side > 0 ? 1e-4f : -1e-4f;
                size_t m = sh->n++;
                sh->ray[m].origin = (rt_vec3){hit.point.x + e * hit.geom_normal.x, hit.point.y + e * hit.geom_normal.y,
                                              hit.point.z + e * hit.geom_normal.z};
                sh->ray[m].dir = d;
                sh->tmin[m] = 0;
                sh->tmax[m] = 1;
            }
        }
    return 0;
}

static double trace_ours(const ours *o, const ray_set *r, int shadow, size_t *hits)
{
    size_t i, h = 0;
    double t0 = cpu_s();
    rt_hit hit;
    for (i = 0; i < r->n; i++)
        h += shadow ? rt_occluded(o->s, &r->ray[i], r->tmin[i], r->tmax[i]) == RT_HIT
                    : rt_intersect(o->s, &r->ray[i], r->tmin[i], r->tmax[i], &hit) == RT_HIT;
    *hits = h;
    return cpu_s() - t0;
}

#ifdef WITH_EMBREE
static ssize_t embree_bytes = 0;
static bool monitor(void *ud, ssize_t bytes, bool post)
{
    (void)ud;
    (void)post;
    embree_bytes += bytes;
    return true;
}

static RTCScene embree_build(RTCDevice dev, const geometry *g, int wall, double *build_s)
{
    RTCScene sc = rtcNewScene(dev);
    RTCGeometry geo;
    double t0;
    if (!g->sph) {
        float *v;
        unsigned *ix;
        geo = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
        v = rtcSetNewGeometryBuffer(geo, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), g->nv);
        ix = rtcSetNewGeometryBuffer(geo, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), g->nt);
        memcpy(v, g->v, sizeof(float) * 3 * g->nv);
        memcpy(ix, g->ix, sizeof(unsigned) * 3 * g->nt);
    } else {
        float *v;
        geo = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        v = rtcSetNewGeometryBuffer(geo, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), g->ns);
        memcpy(v, g->s, sizeof(float) * 4 * g->ns);
    }
    rtcCommitGeometry(geo);
    rtcAttachGeometry(sc, geo);
    rtcReleaseGeometry(geo);
    t0 = wall ? wall_s() : cpu_s();
    rtcCommitScene(sc);
    *build_s = (wall ? wall_s() : cpu_s()) - t0;
    return sc;
}

static double trace_embree(RTCScene sc, const ray_set *r, int shadow, size_t *hits)
{
    struct RTCIntersectContext ctx;
    size_t i, h = 0;
    double t0;
    rtcInitIntersectContext(&ctx);
    t0 = cpu_s();
    for (i = 0; i < r->n; i++) {
        struct RTCRayHit rh;
        rh.ray.org_x = r->ray[i].origin.x;
        rh.ray.org_y = r->ray[i].origin.y;
        rh.ray.org_z = r->ray[i].origin.z;
        rh.ray.dir_x = r->ray[i].dir.x;
        rh.ray.dir_y = r->ray[i].dir.y;
        rh.ray.dir_z = r->ray[i].dir.z;
        rh.ray.tnear = r->tmin[i];
        rh.ray.tfar = r->tmax[i];
        rh.ray.mask = 0xffffffffu;
        rh.ray.flags = 0;
        rh.ray.time = 0;
        if (shadow) {
            rtcOccluded1(sc, &ctx, &rh.ray);
            h += rh.ray.tfar < 0;
        } else {
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(sc, &ctx, &rh);
            h += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
    }
    *hits = h;
    return cpu_s() - t0;
}
#endif

/* Moves the geometry of o by a wave of amplitude amp (in scene units; the
 * scenes are about 1 across), through the update calls. */
static int move_all(ours *o, const geometry *g, float amp, float *scratch)
{
    uint32_t i;
    if (g->mesh) {
        for (i = 0; i < g->nv; i++) {
            const float *p = g->v + 3 * i;
            scratch[3 * i] = p[0];
            scratch[3 * i + 1] = p[1];
            scratch[3 * i + 2] = p[2] + amp * sinf(6.0f * p[0]) * sinf(5.0f * p[1]);
        }
        /* the mesh is the scene's only object after the light's material */
        return rt_scene_update_mesh(o->s, 0, scratch, g->nv) == RT_OK ? 0 : -1;
    }
    for (i = 0; i < g->ns; i++) {
        const float *p = g->s + 4 * i;
        rt_vec3 c = {p[0] + amp * sinf(6.0f * p[1]), p[1] + amp * sinf(5.0f * p[2]), p[2] + amp * sinf(7.0f * p[0])};
        if (rt_scene_update_sphere(o->s, (int32_t)i, c, p[3]) != RT_OK) return -1;
    }
    return 0;
}

static void refit_rows(const geometry *g, const ray_set *pr, int passes)
{
    static const float amps[3] = {0.01f, 0.1f, 0.5f};
    float *scratch = g->mesh ? malloc(sizeof(float) * 3 * g->nv) : NULL;
    int a, i;
    printf(", \"refit\": [");
    for (a = 0; a < 3; a++) {
        double tr[MAX_PASSES], tb[MAX_PASSES], pr_r[MAX_PASSES], pr_b[MAX_PASSES], dummy;
        ours o, b;
        size_t hits;
        memset(&o, 0, sizeof o);
        memset(&b, 0, sizeof b);
        if (ours_build(&o, g, 0, &dummy, &dummy) || ours_build(&b, g, 0, &dummy, &dummy)) return;
        for (i = 0; i < passes; i++) {
            double t0;
            if (move_all(&o, g, amps[a] * (i % 2 ? 1.0f : 0.999f), scratch)) return;
            t0 = cpu_s();
            rt_scene_refit(o.s);
            tr[i] = cpu_s() - t0;
            if (move_all(&b, g, amps[a] * (i % 2 ? 1.0f : 0.999f), scratch)) return;
            t0 = cpu_s();
            rt_scene_commit(b.s);
            tb[i] = cpu_s() - t0;
        }
        /* Both hold the last (full-amplitude) geometry now. */
        for (i = 0; i < passes; i++) {
            pr_r[i] = trace_ours(&o, pr, 0, &hits);
            pr_b[i] = trace_ours(&b, pr, 0, &hits);
        }
        printf("%s{\"amplitude\": %g, \"refit_s\": %.6f, \"rebuild_s\": %.6f, \"primary_mrays_refit\": %.4f, "
               "\"primary_mrays_rebuild\": %.4f}", a ? ", " : "", (double)amps[a], median(tr, passes), median(tb, passes),
               (double)pr->n / median(pr_r, passes) * 1e-6, (double)pr->n / median(pr_b, passes) * 1e-6);
        free(o.mem);
        free(b.mem);
    }
    printf("]");
    free(scratch);
}

static int bench(int sph, int mesh, uint32_t n, int w, int h, int passes, int32_t threads, int refit
#ifdef WITH_EMBREE
                 , RTCDevice dev, RTCDevice dev1w, const char *tcfg
#endif
                 )
{
    geometry g;
    ours o;
    ray_set pr, sr;
    double add[MAX_PASSES], build[MAX_PASSES], tp[MAX_PASSES], ts[MAX_PASSES];
    size_t prims, bytes_used, hp = 0, hs = 0;
    rt_capacity used;
    int i, tpasses;
#ifdef WITH_EMBREE
    double eb[MAX_PASSES], ep[MAX_PASSES], es[MAX_PASSES];
    size_t ehp = 0, ehs = 0;
    ssize_t ebytes = 0;
    RTCScene sc = NULL;
#endif
    if (make_geometry(&g, sph, n)) return -1;
    g.mesh = mesh && !sph;
    prims = sph ? g.ns : g.nt;
    memset(&o, 0, sizeof o);
    for (i = 0; i < passes; i++) {
        free(o.mem);
        memset(&o, 0, sizeof o);
        if (ours_build(&o, &g, 0, &add[i], &build[i])) { fprintf(stderr, "scale_bench: whitted build failed\n"); return -1; }
    }
    rt_scene_counts(o.s, &used, &bytes_used);
    if (make_rays(&g, &o, w, h, &pr, &sr)) return -1;
#ifdef WITH_EMBREE
    rtcSetDeviceMemoryMonitorFunction(dev, monitor, NULL);
    for (i = 0; i < passes; i++) {
        if (sc) rtcReleaseScene(sc);
        embree_bytes = 0;
        sc = embree_build(dev, &g, 0, &eb[i]);
        ebytes = embree_bytes;
    }
#endif
    /* Passes round-robin over the tracers, so a slow spell of the shared
     * machine falls on both. */
    tpasses = trace_passes ? trace_passes : passes;
    for (i = 0; i < tpasses; i++) {
        tp[i] = trace_ours(&o, &pr, 0, &hp);
        ts[i] = trace_ours(&o, &sr, 1, &hs);
#ifdef WITH_EMBREE
        ep[i] = trace_embree(sc, &pr, 0, &ehp);
        es[i] = trace_embree(sc, &sr, 1, &ehs);
#endif
    }
    printf("{\"kind\": \"%s\", \"n\": %zu, \"width\": %d, \"height\": %d, \"passes\": %d, "
           "\"ours_add_s\": %.6f, \"ours_build_s\": %.6f, \"ours_bytes\": %zu, \"ours_bytes_per_prim\": %.2f, "
           "\"primary_rays\": %zu, \"shadow_rays\": %zu, \"ours_primary_mrays\": %.4f, \"ours_shadow_mrays\": %.4f, "
           "\"ours_primary_hits\": %zu, \"ours_shadow_hits\": %zu, \"ours_sah\": %.3f",
           sph ? "sph" : g.mesh ? "mesh" : "tri", prims, w, h, passes, median(add, passes), median(build, passes), bytes_used,
           (double)bytes_used / (double)prims, pr.n, sr.n, (double)pr.n / median(tp, tpasses) * 1e-6,
           (double)sr.n / median(ts, tpasses) * 1e-6, hp, hs, tree_sah(o.s));
    /* Where the bytes in use go, per primitive: the records of the kind
     * (with the spheres' object ids and materials where the scene keeps
     * them: in the pool after the blocks), the wide nodes, the references
     * and the leaf blocks (the rest is the header, materials and lights,
     * and for meshes their arrays). */
    {
        const sphere_ids *d = used.spheres ? sphere_ids_of(o.s) : NULL;
        size_t ids = d ? (1 + (size_t)((d->objects_at != NO_REF) + (d->materials_at != NO_REF)) * ((used.spheres + 3) / 4)) *
                             sizeof(pool_unit) : 0;
        printf(", \"ours_records_per_prim\": %.2f, \"ours_wide_per_prim\": %.2f, \"ours_refs_per_prim\": %.2f, "
               "\"ours_blocks_per_prim\": %.2f",
               (double)(sph ? used.spheres * sizeof(o.s->spheres[0]) + ids : used.triangles * sizeof(o.s->triangles[0])) /
                   (double)prims,
               (double)o.s->wide_count * sizeof(wide_node) / (double)prims,
               (double)o.s->ref_count * sizeof(uint32_t) / (double)prims,
               (double)(o.s->pool_used * sizeof(pool_unit) - ids) / (double)prims);
    }
#ifdef WITH_EMBREE
    printf(", \"embree_build_s\": %.6f, \"embree_bytes\": %zd, \"embree_bytes_per_prim\": %.2f, "
           "\"embree_primary_mrays\": %.4f, \"embree_shadow_mrays\": %.4f, \"embree_primary_hits\": %zu, "
           "\"embree_shadow_hits\": %zu",
           median(eb, passes), ebytes, (double)ebytes / (double)prims, (double)pr.n / median(ep, tpasses) * 1e-6,
           (double)sr.n / median(es, tpasses) * 1e-6, ehp, ehs);
    rtcReleaseScene(sc);
    rtcSetDeviceMemoryMonitorFunction(dev, NULL, NULL);
#endif
    if (refit && (g.mesh || g.sph)) refit_rows(&g, &pr, passes);
    if (threads > 1) {
        /* Wall time, one thread and T, alternating so a busy spell of the
         * machine falls on both. */
        double w1[MAX_PASSES], wt[MAX_PASSES], dummy;
        int32_t one = 1;
        ours p;
#ifdef WITH_EMBREE
        double e1[MAX_PASSES], et[MAX_PASSES];
#endif
        for (i = 0; i < passes; i++) {
            memset(&p, 0, sizeof p);
            if (ours_build(&p, &g, one, &dummy, &w1[i])) return -1;
            free(p.mem);
            memset(&p, 0, sizeof p);
            if (ours_build(&p, &g, threads, &dummy, &wt[i])) return -1;
            free(p.mem);
#ifdef WITH_EMBREE
            rtcReleaseScene(embree_build(dev1w, &g, 1, &e1[i]));
#endif
        }
#ifdef WITH_EMBREE
        {
            /* The T-thread device is made only after every one-thread
             * build of the process: once one has existed, TBB runs the
             * "threads=1" devices' builds on T threads too (their thread
             * CPU time then counted half the work: Embree's one-thread
             * build looked 1.5-2x faster on an idle machine, and its
             * T-thread speed-up was 1.0).  So with -threads, give one N. */
            RTCDevice devt = rtcNewDevice(tcfg);
            if (!devt) { fprintf(stderr, "scale_bench: rtcNewDevice(%s) failed\n", tcfg); return -1; }
            for (i = 0; i < passes; i++) rtcReleaseScene(embree_build(devt, &g, 1, &et[i]));
            rtcReleaseDevice(devt);
        }
#endif
        printf(", \"threads\": %d, \"ours_build_wall_1t_s\": %.6f, \"ours_build_wall_s\": %.6f", (int)threads,
               median(w1, passes), median(wt, passes));
        {
            double share[MAX_PASSES], total, model[MAX_PASSES];
            for (i = 0; i < passes; i++) {
                memset(&p, 0, sizeof p);
                if (ours_build(&p, &g, -1, &dummy, &total)) return -1;
                share[i] = task_cpu_s / total;
                free(p.mem);
            }
            printf(", \"ours_task_share\": %.4f", median(share, passes));
            for (i = 0; i < passes; i++) {
                memset(&p, 0, sizeof p);
                if (ours_build(&p, &g, -2, &dummy, &share[i])) return -1;
                model[i] = crit_total_s / share[i];
                free(p.mem);
            }
            /* The model's speed-up: the same run's one-thread CPU time
             * over its critical path. */
            printf(", \"ours_crit2_s\": %.6f, \"ours_crit2_speedup\": %.3f", median(share, passes), median(model, passes));
        }
#ifdef WITH_EMBREE
        printf(", \"embree_build_wall_1t_s\": %.6f, \"embree_build_wall_s\": %.6f", median(e1, passes),
               median(et, passes));
#endif
    }
    printf("}\n");
    fflush(stdout);
    free(o.mem);
    free(g.v);
    free(g.ix);
    free(g.s);
    ray_set_free(&pr);
    ray_set_free(&sr);
    return 0;
}

int main(int argc, char **argv)
{
    int i, w = 256, h = 256, passes = 3, sph = 0, mesh = 1, bad = 0;
    int32_t threads = 0;
    int refit = 0;
    const char *write_dir = NULL;
#ifdef WITH_EMBREE
    char cfg[64];
    RTCDevice dev = rtcNewDevice("threads=1"), dev1w = rtcNewDevice("threads=1");
    if (!dev || !dev1w) { fprintf(stderr, "scale_bench: rtcNewDevice failed\n"); return 1; }
    for (i = 1; i + 1 < argc; i++)
        if (!strcmp(argv[i], "-threads")) threads = atoi(argv[i + 1]);
    {
        /* One size with -threads (see the T-thread device in bench). */
        int sizes = 0;
        for (i = 1; i < argc; i++)
            if (argv[i][0] == '-') i += strcmp(argv[i], "-refit") && strcmp(argv[i], "-no-huge") ? 1 : 0;
            else sizes++;
        if (threads > 1 && sizes > 1) { fprintf(stderr, "scale_bench: -threads takes one N per run\n"); return 2; }
    }
    snprintf(cfg, sizeof cfg, "threads=%d", threads > 1 ? (int)threads : 1);
#endif
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-W") && i + 1 < argc) w = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-H") && i + 1 < argc) h = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-passes") && i + 1 < argc) passes = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-kind") && i + 1 < argc) {
            i++;
            sph = !strcmp(argv[i], "sph");
            mesh = !strcmp(argv[i], "mesh");
            if (!sph && !mesh && strcmp(argv[i], "tri")) { fprintf(stderr, "scale_bench: -kind mesh, tri or sph\n"); return 2; }
        }
        else if (!strcmp(argv[i], "-threads") && i + 1 < argc) threads = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-refit")) refit = 1;
        else if (!strcmp(argv[i], "-no-huge")) huge_pages = 0;
        else if (!strcmp(argv[i], "-tpasses") && i + 1 < argc) {
            trace_passes = atoi(argv[++i]);
            if (trace_passes < 1 || trace_passes > MAX_PASSES) { fprintf(stderr, "scale_bench: -tpasses 1..%d\n", MAX_PASSES); return 2; }
        }
        else if (!strcmp(argv[i], "-write") && i + 1 < argc) write_dir = argv[++i];
        else if (argv[i][0] == '-' || atof(argv[i]) < 1 || w < 1 || h < 1 || passes < 1 || passes > MAX_PASSES) {
            fprintf(stderr, "usage: scale_bench [-kind tri|sph] [-W n] [-H n] [-passes n] [-tpasses n] [-threads n] [-refit] [-no-huge] [-write DIR] N ...\n");
            return 2;
        } else if (write_dir)
            bad |= write_scenes(sph, (uint32_t)atof(argv[i]), w, h, write_dir) != 0;
        else
            bad |= bench(sph, mesh, (uint32_t)atof(argv[i]), w, h, passes, threads, refit
#ifdef WITH_EMBREE
                         , dev, dev1w, cfg
#endif
                         ) != 0;
    }
#ifdef WITH_EMBREE
    rtcReleaseDevice(dev);
    rtcReleaseDevice(dev1w);
#endif
    return bad;
}
