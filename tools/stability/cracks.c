/* cracks.c -- case 3: rays from inside a closed mesh aimed exactly at its
 * vertices and at points of its edges.  A closed surface separates inside
 * from outside, so every such ray must hit some triangle; one that hits
 * none went through a crack.  Only the triangles around the aimed vertex
 * or edge are tested: in exact arithmetic the ray leaves through them
 * (the meshes are convex), and a crack is a property of that neighbourhood.
 * Moeller-Trumbore computes the barycentrics of the two triangles of an
 * edge with different roundings, so a ray can fall outside both (Woop et
 * al. 2013, fig. 1); the watertight test evaluates the shared edge
 * function identically from both sides. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "textbook.h"
#include "cases.h"
#include "mesh.h"

static uint32_t next(uint32_t *s)
{
    *s ^= *s << 13; *s ^= *s >> 17; *s ^= *s << 5;   /* xorshift32 */
    return *s;
}
static float frand(uint32_t *s) { return (float)(next(s) >> 8) / 16777216.0f; }

const char *stab_mesh_name(int mesh)
{
    switch (mesh) {
    case STAB_MESH_ICOSPHERE: return "icosphere (1280 triangles)";
    case STAB_MESH_UVSPHERE: return "UV sphere 48x24 (pole valence 48)";
    case STAB_MESH_CUBE: return "cube 16x16 per face (coplanar)";
    default: return "icosphere at (1e3, 1e3, 1e3)";
    }
}

static int make_mesh(int mesh, stab_mesh *m, rt_vec3 *c)
{
    c->x = c->y = c->z = mesh == STAB_MESH_FAR_ICOSPHERE ? 1000.0f : 0.0f;
    switch (mesh) {
    case STAB_MESH_UVSPHERE: return stab_mesh_uvsphere(m, 48, 24, *c, 1.0f);
    case STAB_MESH_CUBE: return stab_mesh_cube(m, 16, *c, 1.0f);
    default: return stab_mesh_icosphere(m, 3, *c, 1.0f);
    }
}

static int hit_any(const stab_mesh *m, const int *verts, int nverts, const ray_ctx *rc, int method)
{
    int k, j;
    for (k = 0; k < nverts; k++)
        for (j = m->ring_start[verts[k]]; j < m->ring_start[verts[k] + 1]; j++) {
            const int *f = m->f[m->ring[j]];
            prim_triangle t;
            hit_rec h;
            t.v0 = m->v[f[0]]; t.v1 = m->v[f[1]]; t.v2 = m->v[f[2]];
            t.object = t.material = 0; t.normals = -1;
            if (method == STAB_TRI_MT ? triangle_intersect_mt(&t, rc, 0.0f, INFINITY, &h)
                                      : rti_triangle_intersect(&t, rc, 0.0f, INFINITY, &h))
                return 1;
        }
    return 0;
}

int stab_cracks(int mesh, int method, long n, uint32_t seed, stab_crack_result *out, float *leak_dirs,
                long max_dirs)
{
    stab_mesh m;
    rt_vec3 c;
    uint32_t s = seed ? seed : 1u;
    long i, nd = 0;
    memset(out, 0, sizeof *out);
    if (make_mesh(mesh, &m, &c) < 0) return -1;
    for (i = 0; i < n; i++) {
        rt_vec3 o = c, target, d;
        int verts[2], nverts, leak;
        ray_ctx rc;
        /* a quarter of the rays from the centre, the rest from random
         * points well inside */
        if (i % 4) {
            o.x += 0.5f * (2 * frand(&s) - 1); o.y += 0.5f * (2 * frand(&s) - 1); o.z += 0.5f * (2 * frand(&s) - 1);
        }
        if (i % 2 == 0) {
            verts[0] = (int)((i / 2) % m.nv);
            nverts = 1;
            target = m.v[verts[0]];
        } else {
            int e = (int)(next(&s) % (uint32_t)m.ne);
            float a = i % 16 == 1 ? 0.5f : frand(&s);
            rt_vec3 p = m.v[m.e[e][0]], q = m.v[m.e[e][1]];
            verts[0] = m.e[e][0]; verts[1] = m.e[e][1];
            nverts = 2;
            target.x = p.x + a * (q.x - p.x); target.y = p.y + a * (q.y - p.y); target.z = p.z + a * (q.z - p.z);
        }
        d.x = target.x - o.x; d.y = target.y - o.y; d.z = target.z - o.z;
        if (d.x == 0 && d.y == 0 && d.z == 0) continue;
        ray_ctx_init(&rc, o, d);
        leak = !hit_any(&m, verts, nverts, &rc, method);
        out->rays++;
        if (nverts == 1) { out->vertex_rays++; out->vertex_leaks += leak; }
        else { out->edge_rays++; out->edge_leaks += leak; }
        if (leak) {
            out->leaks++;
            if (leak_dirs && nd < max_dirs) {
                float l = sqrtf((target.x - c.x) * (target.x - c.x) + (target.y - c.y) * (target.y - c.y) +
                                (target.z - c.z) * (target.z - c.z));
                leak_dirs[3 * nd] = (target.x - c.x) / l;
                leak_dirs[3 * nd + 1] = (target.y - c.y) / l;
                leak_dirs[3 * nd + 2] = (target.z - c.z) / l;
                nd++;
            }
        }
    }
    stab_mesh_free(&m);
    return 0;
}

/* ---- the teapot: not closed, so only its interior edges are judged */

typedef struct { uint32_t key[3]; int id; } vkey;

static int vkey_cmp(const void *a, const void *b)
{
    const vkey *x = a, *y = b;
    int k;
    for (k = 0; k < 3; k++)
        if (x->key[k] != y->key[k]) return x->key[k] < y->key[k] ? -1 : 1;
    return 0;
}

typedef struct { int a, b, tri, opp; } half;

static int half_cmp(const void *x, const void *y)
{
    const half *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    if (p->b != q->b) return p->b < q->b ? -1 : 1;
    return 0;
}

static double side(rt_vec3 o, rt_vec3 a, rt_vec3 b, rt_vec3 p)
{
    /* sign of the plane through o, a, b at p, in double */
    double ax = (double)a.x - o.x, ay = (double)a.y - o.y, az = (double)a.z - o.z;
    double bx = (double)b.x - o.x, by = (double)b.y - o.y, bz = (double)b.z - o.z;
    double px = (double)p.x - o.x, py = (double)p.y - o.y, pz = (double)p.z - o.z;
    return px * (ay * bz - az * by) + py * (az * bx - ax * bz) + pz * (ax * by - ay * bx);
}

int stab_teapot_cracks(const char *path, int method, long *edges, long *rays, long *leaks)
{
    FILE *fp = fopen(path, "rb");
    char *text;
    long len, i, nt, nh = 0, k;
    rt_capacity cap = {0};
    stab_scene ss;
    rt_camera cam = {0};
    vkey *keys;
    int *vid;
    half *hs;
    *edges = *rays = *leaks = 0;
    if (!fp) return -1;
    fseek(fp, 0, SEEK_END);
    len = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    text = malloc((size_t)len + 1);
    if (!text || fread(text, 1, (size_t)len, fp) != (size_t)len) { fclose(fp); free(text); return -1; }
    fclose(fp);
    if (rt_nff_capacity(text, (size_t)len, &cap, NULL, 0) != RT_OK || stab_scene_new(&ss, &cap) < 0) { free(text); return -1; }
    if (rt_load_nff(ss.s, text, (size_t)len, "teapot", 0, &cam, NULL) != RT_OK) { free(text); stab_scene_free(&ss); return -1; }
    free(text);
    nt = (long)ss.s->used.triangles;
    /* weld vertices by their exact bits: the file repeats shared ones */
    keys = malloc((size_t)nt * 3 * sizeof *keys);
    vid = malloc((size_t)nt * 3 * sizeof *vid);
    hs = malloc((size_t)nt * 3 * sizeof *hs);
    if (!keys || !vid || !hs) { free(keys); free(vid); free(hs); stab_scene_free(&ss); return -1; }
    for (i = 0; i < nt; i++) {
        const prim_triangle tv = triangle_get(ss.s, (uint32_t)i), *t = &tv;
        const rt_vec3 *v[3];
        v[0] = &t->v0; v[1] = &t->v1; v[2] = &t->v2;
        for (k = 0; k < 3; k++) {
            vkey *q = &keys[3 * i + k];
            memcpy(&q->key[0], &v[k]->x, 4); memcpy(&q->key[1], &v[k]->y, 4); memcpy(&q->key[2], &v[k]->z, 4);
            q->id = (int)(3 * i + k);
        }
    }
    qsort(keys, (size_t)nt * 3, sizeof *keys, vkey_cmp);
    for (i = 0, k = -1; i < 3 * nt; i++) {
        if (i == 0 || vkey_cmp(&keys[i], &keys[i - 1]) != 0) k++;
        vid[keys[i].id] = (int)k;
    }
    for (i = 0; i < nt; i++)
        for (k = 0; k < 3; k++) {
            int a = vid[3 * i + k], b = vid[3 * i + (k + 1) % 3];
            if (a == b) continue;
            hs[nh].a = a < b ? a : b; hs[nh].b = a < b ? b : a; hs[nh].tri = (int)i; hs[nh].opp = (int)((k + 2) % 3);
            nh++;
        }
    qsort(hs, (size_t)nh, sizeof *hs, half_cmp);
    for (i = 0; i + 1 < nh; i++) {
        prim_triangle t1v, t2v;
        const prim_triangle *t1 = &t1v, *t2 = &t2v;
        rt_vec3 pa, pb, o1, o2;
        const rt_vec3 *v1[3], *v2[3];
        int j;
        if (half_cmp(&hs[i], &hs[i + 1]) != 0 || (i + 2 < nh && half_cmp(&hs[i], &hs[i + 2]) == 0)) continue;
        t1v = triangle_get(ss.s, (uint32_t)hs[i].tri); t2v = triangle_get(ss.s, (uint32_t)hs[i + 1].tri);
        v1[0] = &t1->v0; v1[1] = &t1->v1; v1[2] = &t1->v2;
        v2[0] = &t2->v0; v2[1] = &t2->v1; v2[2] = &t2->v2;
        o1 = *v1[hs[i].opp]; o2 = *v2[hs[i + 1].opp];
        pa = *v1[(hs[i].opp + 1) % 3]; pb = *v1[(hs[i].opp + 2) % 3];
        /* Seen from the eye, the two triangles must lie on opposite sides
         * of the edge; otherwise it is a silhouette a ray may graze past. */
        if (!(side(cam.from, pa, pb, o1) * side(cam.from, pa, pb, o2) < 0)) { i++; continue; }
        (*edges)++;
        /* Interior points only: a ray aimed at an end vertex may rightly
         * pass into a third triangle of that vertex's fan. */
        for (j = 1; j < 8; j++) {
            float a = (float)j / 8.0f;
            rt_vec3 target, d;
            ray_ctx rc;
            hit_rec h;
            int hit;
            target.x = pa.x + a * (pb.x - pa.x); target.y = pa.y + a * (pb.y - pa.y); target.z = pa.z + a * (pb.z - pa.z);
            d.x = target.x - cam.from.x; d.y = target.y - cam.from.y; d.z = target.z - cam.from.z;
            ray_ctx_init(&rc, cam.from, d);
            if (method == STAB_TRI_MT)
                hit = triangle_intersect_mt(t1, &rc, 0.0f, INFINITY, &h) || triangle_intersect_mt(t2, &rc, 0.0f, INFINITY, &h);
            else
                hit = rti_triangle_intersect(t1, &rc, 0.0f, INFINITY, &h) || rti_triangle_intersect(t2, &rc, 0.0f, INFINITY, &h);
            (*rays)++;
            if (!hit) (*leaks)++;
        }
        i++;
    }
    free(keys); free(vid); free(hs);
    stab_scene_free(&ss);
    return 0;
}
