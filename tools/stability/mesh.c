/* mesh.c -- closed test meshes and their adjacency (vertex rings, edges).
 * Positions are computed in double and rounded once, so a vertex has one
 * float value however many triangles use it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "mesh.h"

typedef struct { double x, y, z; } dvec;

static rt_vec3 to_f(dvec p, rt_vec3 c, double r)
{
    rt_vec3 o;
    o.x = (float)(c.x + r * p.x); o.y = (float)(c.y + r * p.y); o.z = (float)(c.z + r * p.z);
    return o;
}

static dvec dnorm(dvec p)
{
    double l = sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    p.x /= l; p.y /= l; p.z /= l;
    return p;
}

/* Open-addressing map from an undirected edge to a value (midpoint index
 * while subdividing, edge slot while listing edges). */
typedef struct { long *key; int *val; long size; } edge_map;

static int map_init(edge_map *h, long n)
{
    long i;
    h->size = 1;
    while (h->size < 2 * n) h->size <<= 1;
    h->key = malloc((size_t)h->size * sizeof *h->key);
    h->val = malloc((size_t)h->size * sizeof *h->val);
    if (!h->key || !h->val) { free(h->key); free(h->val); return -1; }
    for (i = 0; i < h->size; i++) h->key[i] = -1;
    return 0;
}

/* Slot of edge (a, b); *found says whether it was there. */
static long map_slot(const edge_map *h, int a, int b, int *found)
{
    long k = a < b ? (long)a * 4194304L + b : (long)b * 4194304L + a;
    long i = (long)(((unsigned long)k * 2654435761UL) & (unsigned long)(h->size - 1));
    while (h->key[i] != -1 && h->key[i] != k) i = (i + 1) & (h->size - 1);
    *found = h->key[i] == k;
    h->key[i] = k;
    return i;
}

static void map_free(edge_map *h) { free(h->key); free(h->val); }

/* Vertex rings and the unique edge list, from the faces. */
static int finish(stab_mesh *m)
{
    int i, k, *fill;
    edge_map h;
    m->ring_start = calloc((size_t)m->nv + 1, sizeof *m->ring_start);
    m->ring = malloc((size_t)m->nf * 3 * sizeof *m->ring);
    m->e = malloc((size_t)m->nf * 3 * sizeof *m->e);
    fill = calloc((size_t)m->nv, sizeof *fill);
    if (!m->ring_start || !m->ring || !m->e || !fill || map_init(&h, 3L * m->nf) < 0) { free(fill); return -1; }
    for (i = 0; i < m->nf; i++)
        for (k = 0; k < 3; k++) m->ring_start[m->f[i][k] + 1]++;
    for (i = 0; i < m->nv; i++) m->ring_start[i + 1] += m->ring_start[i];
    m->ne = 0;
    for (i = 0; i < m->nf; i++)
        for (k = 0; k < 3; k++) {
            int a = m->f[i][k], b = m->f[i][(k + 1) % 3], found;
            m->ring[m->ring_start[a] + fill[a]++] = i;
            map_slot(&h, a, b, &found);
            if (!found) { m->e[m->ne][0] = a < b ? a : b; m->e[m->ne][1] = a < b ? b : a; m->ne++; }
        }
    free(fill);
    map_free(&h);
    return 0;
}

static int alloc_mesh(stab_mesh *m, int nv, int nf)
{
    memset(m, 0, sizeof *m);
    m->v = malloc((size_t)nv * sizeof *m->v);
    m->f = malloc((size_t)nf * sizeof *m->f);
    return m->v && m->f ? 0 : -1;
}

int stab_mesh_icosphere(stab_mesh *m, int subdiv, rt_vec3 c, float r)
{
    static const int f0[20][3] = {
        {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
        {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    double t = (1.0 + sqrt(5.0)) / 2.0;
    dvec base[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                     {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    int nf = 20, nv = 12, s, i, k, maxf = 20, maxv;
    dvec *dv;
    int (*f)[3], (*g)[3];
    for (s = 0; s < subdiv; s++) maxf *= 4;
    maxv = maxf / 2 + 2;
    dv = malloc((size_t)maxv * sizeof *dv);
    f = malloc((size_t)maxf * sizeof *f);
    g = malloc((size_t)maxf * sizeof *g);
    if (!dv || !f || !g || alloc_mesh(m, maxv, maxf) < 0) { free(dv); free(f); free(g); return -1; }
    for (i = 0; i < 12; i++) dv[i] = dnorm(base[i]);
    memcpy(f, f0, sizeof f0);
    for (s = 0; s < subdiv; s++) {
        edge_map h;
        int ng = 0;
        if (map_init(&h, 3L * nf) < 0) { free(dv); free(f); free(g); return -1; }
        for (i = 0; i < nf; i++) {
            int mid[3];
            for (k = 0; k < 3; k++) {
                int a = f[i][k], b = f[i][(k + 1) % 3], found;
                long slot = map_slot(&h, a, b, &found);
                if (!found) {
                    dvec p;
                    p.x = dv[a].x + dv[b].x; p.y = dv[a].y + dv[b].y; p.z = dv[a].z + dv[b].z;
                    dv[nv] = dnorm(p);
                    h.val[slot] = nv++;
                }
                mid[k] = h.val[slot];
            }
            g[ng][0] = f[i][0]; g[ng][1] = mid[0]; g[ng][2] = mid[2]; ng++;
            g[ng][0] = f[i][1]; g[ng][1] = mid[1]; g[ng][2] = mid[0]; ng++;
            g[ng][0] = f[i][2]; g[ng][1] = mid[2]; g[ng][2] = mid[1]; ng++;
            g[ng][0] = mid[0]; g[ng][1] = mid[1]; g[ng][2] = mid[2]; ng++;
        }
        map_free(&h);
        memcpy(f, g, (size_t)ng * sizeof *f);
        nf = ng;
    }
    m->nv = nv; m->nf = nf;
    for (i = 0; i < nv; i++) m->v[i] = to_f(dv[i], c, r);
    memcpy(m->f, f, (size_t)nf * sizeof *f);
    free(dv); free(f); free(g);
    return finish(m);
}

int stab_mesh_uvsphere(stab_mesh *m, int slices, int stacks, rt_vec3 c, float r)
{
    int nv = 2 + (stacks - 1) * slices, nf = 2 * slices * (stacks - 1), i, j, n = 0;
    const double pi = 3.14159265358979323846;
    dvec p;
    if (alloc_mesh(m, nv, nf) < 0) return -1;
    p.x = 0; p.y = 1; p.z = 0;
    m->v[0] = to_f(p, c, r);
    for (j = 1; j < stacks; j++)
        for (i = 0; i < slices; i++) {
            double th = pi * j / stacks, ph = 2 * pi * i / slices;
            p.x = sin(th) * cos(ph); p.y = cos(th); p.z = -sin(th) * sin(ph);
            m->v[1 + (j - 1) * slices + i] = to_f(p, c, r);
        }
    p.x = 0; p.y = -1; p.z = 0;
    m->v[nv - 1] = to_f(p, c, r);
    for (i = 0; i < slices; i++) {
        int a = 1 + i, b = 1 + (i + 1) % slices;
        m->f[n][0] = 0; m->f[n][1] = a; m->f[n][2] = b; n++;
    }
    for (j = 1; j + 1 < stacks; j++)
        for (i = 0; i < slices; i++) {
            int a = 1 + (j - 1) * slices + i, b = 1 + (j - 1) * slices + (i + 1) % slices;
            int a2 = a + slices, b2 = b + slices;
            m->f[n][0] = a; m->f[n][1] = a2; m->f[n][2] = b2; n++;
            m->f[n][0] = a; m->f[n][1] = b2; m->f[n][2] = b; n++;
        }
    for (i = 0; i < slices; i++) {
        int a = 1 + (stacks - 2) * slices + i, b = 1 + (stacks - 2) * slices + (i + 1) % slices;
        m->f[n][0] = nv - 1; m->f[n][1] = b; m->f[n][2] = a; n++;
    }
    m->nv = nv; m->nf = n;
    return finish(m);
}

int stab_mesh_cube(stab_mesh *m, int n, rt_vec3 c, float h)
{
    int side = n + 1, *id, i, j, k, nv = 0, nf = 0, axis, sgn;
    if (alloc_mesh(m, 6 * side * side, 12 * n * n) < 0) return -1;
    id = malloc((size_t)side * side * side * sizeof *id);
    if (!id) return -1;
    for (i = 0; i < side * side * side; i++) id[i] = -1;
    for (i = 0; i < side; i++)
        for (j = 0; j < side; j++)
            for (k = 0; k < side; k++)
                if (i == 0 || j == 0 || k == 0 || i == n || j == n || k == n) {
                    dvec p;
                    p.x = 2.0 * i / n - 1; p.y = 2.0 * j / n - 1; p.z = 2.0 * k / n - 1;
                    id[(i * side + j) * side + k] = nv;
                    m->v[nv++] = to_f(p, c, h);
                }
    /* Each face: the fixed axis at 0 or n, a grid over the other two. */
    for (axis = 0; axis < 3; axis++)
        for (sgn = 0; sgn < 2; sgn++)
            for (i = 0; i < n; i++)
                for (j = 0; j < n; j++) {
                    int q[4], t, cc[4][3], ua = (axis + 1) % 3, va = (axis + 2) % 3;
                    int du[4] = {0, 1, 1, 0}, dw[4] = {0, 0, 1, 1};
                    for (t = 0; t < 4; t++) {
                        cc[t][axis] = sgn ? n : 0;
                        cc[t][ua] = i + du[t];
                        cc[t][va] = j + dw[t];
                        q[t] = id[(cc[t][0] * side + cc[t][1]) * side + cc[t][2]];
                    }
                    if (!sgn) { t = q[1]; q[1] = q[3]; q[3] = t; }
                    m->f[nf][0] = q[0]; m->f[nf][1] = q[1]; m->f[nf][2] = q[2]; nf++;
                    m->f[nf][0] = q[0]; m->f[nf][1] = q[2]; m->f[nf][2] = q[3]; nf++;
                }
    free(id);
    m->nv = nv; m->nf = nf;
    return finish(m);
}

void stab_mesh_free(stab_mesh *m)
{
    free(m->v); free(m->f); free(m->ring_start); free(m->ring); free(m->e);
    memset(m, 0, sizeof *m);
}
