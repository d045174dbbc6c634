/* check_mesh.c -- rt_scene_add_mesh through the public API only (static
 * and shared library): a mesh against the same triangles added one by one
 * (hits and renders to the bit), barycentrics and texture coordinates
 * against a double-precision reference, picking against brute force,
 * degenerate triangles skipped and counted, failed adds that change no
 * byte, exact sizing. */
#include "check_util.h"
#include <float.h>

static unsigned char block_a[24u << 20], block_b[24u << 20];

/* A bumpy sphere: (n + 1) x (n + 1) grid of vertices in latitude and
 * longitude (the seam and pole vertices repeated, so pole triangles are
 * degenerate: repeated positions, distinct indices), 2 n^2 triangles. */
typedef struct {
    uint32_t nv, nt;
    float *pos, *nrm, *uv;
    uint32_t *ix;
    int32_t *mat;
} test_mesh;

static void make_sphere(test_mesh *m, int n, float bump)
{
    int i, j;
    uint32_t t = 0;
    m->nv = (uint32_t)((n + 1) * (n + 1));
    m->nt = (uint32_t)(2 * n * n);
    m->pos = malloc(3 * sizeof(float) * m->nv);
    m->nrm = malloc(3 * sizeof(float) * m->nv);
    m->uv = malloc(2 * sizeof(float) * m->nv);
    m->ix = malloc(3 * sizeof(uint32_t) * m->nt);
    m->mat = malloc(sizeof(int32_t) * m->nt);
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) {
            double th = 2 * PI * i / n, ph = PI * j / n;
            double r = 1 + bump * sin(5 * th) * sin(3 * ph);
            size_t k = (size_t)j * (n + 1) + i;
            m->pos[3 * k] = (float)(r * sin(ph) * cos(th));
            m->pos[3 * k + 1] = (float)(r * cos(ph));
            m->pos[3 * k + 2] = (float)(r * sin(ph) * sin(th));
            m->nrm[3 * k] = (float)(sin(ph) * cos(th));
            m->nrm[3 * k + 1] = (float)cos(ph);
            m->nrm[3 * k + 2] = (float)(sin(ph) * sin(th));
            if (j == 0 || j == n) m->nrm[3 * k + 1] = j ? -1.0f : 1.0f;
            m->uv[2 * k] = (float)i / (float)n;
            m->uv[2 * k + 1] = (float)j / (float)n;
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            uint32_t a = (uint32_t)(j * (n + 1) + i), b = a + 1, c = a + (uint32_t)n + 1, d = c + 1;
            m->ix[3 * t] = a; m->ix[3 * t + 1] = c; m->ix[3 * t + 2] = d; m->mat[t] = (int32_t)(t % 3); t++;
            m->ix[3 * t] = a; m->ix[3 * t + 1] = d; m->ix[3 * t + 2] = b; m->mat[t] = (int32_t)(t % 3); t++;
        }
}

static void free_mesh(test_mesh *m)
{
    free(m->pos); free(m->nrm); free(m->uv); free(m->ix); free(m->mat);
}

static rt_vec3 vert(uint32_t i, const float *a)
{
    return V(a[3 * (size_t)i], a[3 * (size_t)i + 1], a[3 * (size_t)i + 2]);
}

static int zero_area(const test_mesh *m, uint32_t t)
{
    const uint32_t *ix = m->ix + 3 * (size_t)t;
    rt_vec3 a = vert(ix[0], m->pos), b = vert(ix[1], m->pos), c = vert(ix[2], m->pos);
    /* the same float test rt_scene_add_triangle makes */
    rt_vec3 e1 = V(b.x - a.x, b.y - a.y, b.z - a.z), e2 = V(c.x - a.x, c.y - a.y, c.z - a.z);
    rt_vec3 x = V(e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x);
    return ix[0] == ix[1] || ix[1] == ix[2] || ix[0] == ix[2] || sqrtf(x.x * x.x + x.y * x.y + x.z * x.z) == 0;
}

static rt_capacity mesh_cap(const test_mesh *m, int normals, int uvs, int mats)
{
    rt_capacity c = {0};
    memset(&c, 0, sizeof c);
    c.materials = 4; c.lights = 2; c.planes = 1;
    c.meshes = 1; c.mesh_vertices = m->nv; c.mesh_triangles = m->nt;
    c.mesh_normals = normals ? m->nv : 0;
    c.mesh_uvs = uvs ? m->nv : 0;
    c.mesh_materials = mats ? m->nt : 0;
    return c;
}

/* Scene a: the mesh; scene b: its triangles one by one (degenerate ones
 * left out, as add_triangle refuses them).  ids[k] = mesh index of b's
 * k-th triangle object. */
static void build_pair(const test_mesh *m, int normals, int mats, int stage, rt_scene **a, rt_scene **b,
                       uint32_t *ids, int32_t *first_b)
{
    rt_capacity ca = mesh_cap(m, normals, 1, mats), cb;
    uint32_t t, degenerate = 12345, bad = 0, k = 0;
    memset(&cb, 0, sizeof cb);
    cb.materials = 4; cb.lights = 2; cb.planes = 1; cb.triangles = m->nt; cb.normals = normals ? m->nt : 0;
    ck_assert_uint_le(rt_scene_bytes(&ca), sizeof block_a);
    ck_assert_uint_le(rt_scene_bytes(&cb), sizeof block_b);
    ck_assert_int_eq(rt_scene_init(block_a, sizeof block_a, &ca, a), RT_OK);
    ck_assert_int_eq(rt_scene_init(block_b, sizeof block_b, &cb, b), RT_OK);
    if (stage) {
        test_add_stage(*a, -1.3f);
        test_add_stage(*b, -1.3f);
    } else {
        /* the materials test_add_stage adds, without its plane: the mesh
         * is then the scene's whole tree (bvh_dispatch.c's one_mesh) */
        rt_material mt = test_matte(0.6f);
        ck_assert_int_eq(rt_scene_add_material(*a, &mt), 0);
        ck_assert_int_eq(rt_scene_add_material(*b, &mt), 0);
        ck_assert_int_ge(rt_scene_add_point_light(*a, V(3, 4, 5), V(1, 1, 1), RT_FALLOFF_NONE), 0);
        ck_assert_int_ge(rt_scene_add_point_light(*b, V(3, 4, 5), V(1, 1, 1), RT_FALLOFF_NONE), 0);
    }
    ck_assert_int_eq(rt_scene_add_mesh(*a, m->pos, m->nv, normals ? m->nrm : NULL, m->uv, m->ix, m->nt, 0,
                                       mats ? m->mat : NULL, &degenerate), stage ? 1 : 0);
    *first_b = -1;
    for (t = 0; t < m->nt; t++) {
        rt_vec3 v[3], n[3];
        int32_t id;
        int c;
        if (zero_area(m, t)) { bad++; continue; }
        for (c = 0; c < 3; c++) {
            v[c] = vert(m->ix[3 * t + c], m->pos);
            n[c] = vert(m->ix[3 * t + c], m->nrm);
        }
        id = rt_scene_add_triangle(*b, v, normals ? n : NULL, mats ? m->mat[t] : 0);
        ck_assert_int_ge(id, 0);
        if (*first_b < 0) *first_b = id;
        ids[k++] = t;
    }
    ck_assert_uint_eq(degenerate, bad);
    ck_assert_uint_gt(bad, 0);  /* the poles */
    ck_assert_int_eq(rt_scene_commit(*a), RT_OK);
    ck_assert_int_eq(rt_scene_commit(*b), RT_OK);
}

static rt_ray rand_ray(uint32_t *g)
{
    rt_ray r;
    rt_vec3 p = test_rand_point(g, 1.6f);
    r.origin = test_rand_point(g, 8.0f);
    r.dir = V(p.x - r.origin.x, p.y - r.origin.y, p.z - r.origin.z);
    return r;
}

#define SAME(a, b) (memcmp(&(a), &(b), sizeof(a)) == 0)

static void same_hits(int normals, int mats, int stage)
{
    test_mesh m;
    rt_scene *a, *b;
    uint32_t *ids, g = 99u;
    int32_t first_b;
    int i, hits = 0;
    make_sphere(&m, 48, 0.15f);
    ids = malloc(sizeof *ids * m.nt);
    build_pair(&m, normals, mats, stage, &a, &b, ids, &first_b);
    for (i = 0; i < 20000; i++) {
        rt_ray r = rand_ray(&g);
        rt_hit ha, hb;
        rt_status sa = rt_intersect(a, &r, 0.0f, INFINITY, &ha), sb = rt_intersect(b, &r, 0.0f, INFINITY, &hb);
        ck_assert_int_eq(sa, sb);
        ck_assert_int_eq(rt_occluded(a, &r, 1e-3f, 5.0f), rt_occluded(b, &r, 1e-3f, 5.0f));
        if (sa != RT_HIT) continue;
        ck_assert(SAME(ha.t, hb.t) && SAME(ha.point, hb.point) && SAME(ha.normal, hb.normal) &&
                  SAME(ha.geom_normal, hb.geom_normal) && SAME(ha.u, hb.u) && SAME(ha.v, hb.v));
        ck_assert_int_eq(ha.material, hb.material);
        ck_assert_int_eq(ha.inside, hb.inside);
        if (hb.kind == RT_KIND_PLANE) { ck_assert_int_eq(ha.kind, RT_KIND_PLANE); continue; }
        hits++;
        ck_assert_int_eq(ha.kind, RT_KIND_MESH);
        ck_assert_int_eq(hb.kind, RT_KIND_TRIANGLE);
        ck_assert_int_eq(ha.object, stage ? 1 : 0);
        ck_assert_int_eq(ha.primitive, (int32_t)ids[hb.object - first_b]);
        if (mats) ck_assert_int_eq(ha.material, m.mat[ha.primitive]);
        ck_assert_int_eq(ha.has_tex, 1);
        ck_assert_int_eq(hb.has_tex, 0);
    }
    ck_assert_int_gt(hits, 8000);
    {
        /* renders: shading, reflection, refraction through the glass
         * triangles (mats), shadows: the same pixels and ray counts */
        rt_camera cam = {0};
        rt_settings st;
        rt_image ia, ib;
        rt_stats ta, tb;
        memset(&cam, 0, sizeof cam);
        cam.from = V(0.5f, 1.0f, 4.0f); cam.at = V(0, 0, 0); cam.up = V(0, 1, 0); cam.fov = 40;
        rt_settings_default(&st);
        ia.width = ib.width = 96; ia.height = ib.height = 72;
        ia.pixels = malloc(sizeof(float) * 3 * 96 * 72);
        ib.pixels = malloc(sizeof(float) * 3 * 96 * 72);
        ck_assert_int_eq(rt_render(a, &cam, &st, &ia, &ta), RT_OK);
        ck_assert_int_eq(rt_render(b, &cam, &st, &ib, &tb), RT_OK);
        ck_assert(memcmp(ia.pixels, ib.pixels, sizeof(float) * 3 * 96 * 72) == 0);
        ck_assert_uint_eq(ta.eye_rays, tb.eye_rays);
        ck_assert_uint_eq(ta.reflection_rays, tb.reflection_rays);
        ck_assert_uint_eq(ta.refraction_rays, tb.refraction_rays);
        ck_assert_uint_eq(ta.shadow_rays, tb.shadow_rays);
        ck_assert_uint_gt(ta.tests[RT_KIND_MESH], 0);
        ck_assert_uint_eq(tb.tests[RT_KIND_MESH], 0);
        free(ia.pixels); free(ib.pixels);
    }
    free(ids);
    free_mesh(&m);
}

START_TEST(mesh_matches_triangles_flat) { same_hits(0, 0, 1); }
END_TEST

START_TEST(mesh_matches_triangles_smooth_materials) { same_hits(1, 1, 1); }
END_TEST

/* No plane: the scene's tree is the mesh alone, walked without the
 * scene's walk around it (bvh_dispatch.c). */
START_TEST(one_mesh_scene_matches_triangles) { same_hits(1, 0, 0); }
END_TEST

/* Ray against triangle in double: t and barycentrics (u of v1, v of v2)
 * by Cramer's rule; 0 if parallel. */
static int ref_hit(const rt_ray *r, rt_vec3 a, rt_vec3 b, rt_vec3 c, double *t, double *u, double *v)
{
    double e1[3] = {(double)b.x - a.x, (double)b.y - a.y, (double)b.z - a.z};
    double e2[3] = {(double)c.x - a.x, (double)c.y - a.y, (double)c.z - a.z};
    double d[3] = {r->dir.x, r->dir.y, r->dir.z}, s[3] = {(double)r->origin.x - a.x, (double)r->origin.y - a.y,
                                                          (double)r->origin.z - a.z};
    double p[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2], d[0] * e2[1] - d[1] * e2[0]};
    double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2], q[3];
    if (det == 0) return 0;
    *u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
    q[0] = s[1] * e1[2] - s[2] * e1[1]; q[1] = s[2] * e1[0] - s[0] * e1[2]; q[2] = s[0] * e1[1] - s[1] * e1[0];
    *v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
    *t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
    return 1;
}

/* Barycentrics and texture coordinates of every mesh hit against the
 * double reference on the triangle the hit names; and that triangle is
 * the nearest by brute force in double wherever the nearest is clear of
 * its edges (a ray within rounding of an edge may take either side). */
START_TEST(barycentrics_and_picking_match_double_reference)
{
    rt_material mat = test_matte(0.8f);
    test_mesh m;
    rt_capacity c = {0};
    rt_scene *s;
    rt_camera cam = {0};
    uint32_t g = 7u, t;
    int i, checked = 0, picked = 0;
    double worst = 0;
    make_sphere(&m, 40, 0.2f);
    c = mesh_cap(&m, 1, 1, 0);
    ck_assert_int_eq(rt_scene_init(block_a, sizeof block_a, &c, &s), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(s, &mat), 0);
    ck_assert_int_eq(rt_scene_add_mesh(s, m.pos, m.nv, m.nrm, m.uv, m.ix, m.nt, 0, NULL, NULL), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    memset(&cam, 0, sizeof cam);
    cam.from = V(0.3f, 2.0f, 3.5f); cam.at = V(0, 0, 0); cam.up = V(0, 1, 0); cam.fov = 45;
    for (i = 0; i < 12000; i++) {
        rt_ray r;
        rt_hit h;
        double bt = INFINITY, bu = 0, bv = 0, tt, uu, vv, margin = 1;
        int32_t best = -1;
        int px = i % 120, py = i / 120;
        const uint32_t *ix;
        if (i < 6000) r = rand_ray(&g);
        else ck_assert_int_eq(rt_camera_ray(&cam, 120, 50, (float)px + 0.5f, (float)(py - 50) + 0.5f, &r, NULL),
                              RT_OK);
        for (t = 0; t < m.nt; t++) {
            const uint32_t *q = m.ix + 3 * t;
            if (zero_area(&m, t)) continue;
            if (ref_hit(&r, vert(q[0], m.pos), vert(q[1], m.pos), vert(q[2], m.pos), &tt, &uu, &vv) &&
                uu >= 0 && vv >= 0 && uu + vv <= 1 && tt > 0 && tt < bt) {
                bt = tt; bu = uu; bv = vv; best = (int32_t)t;
            }
        }
        if (i >= 6000) {
            rt_hit hp;
            ck_assert_int_eq(rt_pick(s, &cam, 120, 50, px, py - 50, &hp), best >= 0 ? RT_HIT : RT_MISS);
            margin = fmin(fmin(bu, bv), 1 - bu - bv);
            if (best >= 0 && margin > 1e-4) { ck_assert_int_eq(hp.primitive, best); picked++; }
        }
        if (rt_intersect(s, &r, 0.0f, INFINITY, &h) != RT_HIT) { ck_assert_int_lt(best, 0); continue; }
        ck_assert_int_ge(best, 0);
        if (i < 6000) margin = fmin(fmin(bu, bv), 1 - bu - bv);
        if (margin > 1e-4) ck_assert_int_eq(h.primitive, best);
        /* on the triangle it names: u, v against the double values */
        ix = m.ix + 3 * (size_t)h.primitive;
        ck_assert(ref_hit(&r, vert(ix[0], m.pos), vert(ix[1], m.pos), vert(ix[2], m.pos), &tt, &uu, &vv));
        {
            /* The watertight test's edge functions are products of
             * coordinates of size L (the vertices' distance from the
             * origin), each good to a few ULPs of L^2; divided by det,
             * twice the triangle's area projected along the ray.  So the
             * float barycentrics are good to about 8 eps L^2 / det. */
            rt_vec3 a0 = vert(ix[0], m.pos), a1 = vert(ix[1], m.pos), a2 = vert(ix[2], m.pos);
            double L = 0, e1[3] = {a1.x - a0.x, a1.y - a0.y, a1.z - a0.z}, e2[3] = {a2.x - a0.x, a2.y - a0.y,
                                                                                  a2.z - a0.z};
            double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
            double dm = fmax(fabs(r.dir.x), fmax(fabs(r.dir.y), fabs(r.dir.z)));
            double det = fabs(n[0] * r.dir.x + n[1] * r.dir.y + n[2] * r.dir.z) / dm, tol;
            rt_vec3 q[3];
            int c2;
            q[0] = a0; q[1] = a1; q[2] = a2;
            for (c2 = 0; c2 < 3; c2++)
                L = fmax(L, fmax(fabs((double)q[c2].x - r.origin.x), fmax(fabs((double)q[c2].y - r.origin.y),
                                                                     fabs((double)q[c2].z - r.origin.z))));
            tol = 8 * FLT_EPSILON * L * L / det + 1e-6;
            ck_assert_msg(fabs(h.u - uu) < tol && fabs(h.v - vv) < tol, "u %.9g vs %.9g, v %.9g vs %.9g (tol %g)",
                          h.u, uu, h.v, vv, tol);
            ck_assert(fabs(h.t - tt) <= tol * L / dm + 1e-6 * tt);
            if (tol > worst) worst = tol;
        }
        {
            double w = 1 - uu - vv, su, sv;
            su = w * m.uv[2 * ix[0]] + uu * m.uv[2 * ix[1]] + vv * m.uv[2 * ix[2]];
            sv = w * m.uv[2 * ix[0] + 1] + uu * m.uv[2 * ix[1] + 1] + vv * m.uv[2 * ix[2] + 1];
            ck_assert_int_eq(h.has_tex, 1);
            ck_assert(fabs(h.tex_u - su) < 2e-5 && fabs(h.tex_v - sv) < 2e-5);
        }
        checked++;
    }
    ck_assert_int_gt(checked, 6000);
    ck_assert_int_gt(picked, 500);
    free_mesh(&m);
}
END_TEST

/* Every rejected add leaves every byte of the block as it was. */
START_TEST(bad_meshes_change_nothing)
{
    rt_material mat = test_matte(0.8f);
    static unsigned char before[1u << 20];
    float pos[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, bad[12], nrm[12], uv[8] = {0, 0, 1, 0, 0, 1, 1, 1};
    uint32_t ix[6] = {0, 1, 2, 1, 3, 2}, bix[6], deg = 77;
    int32_t mats[2] = {0, 5};
    rt_capacity c = {0};
    rt_scene *s;
    size_t bytes;
    int k;
    memset(&c, 0, sizeof c);
    c.materials = 1; c.meshes = 2; c.mesh_vertices = 8; c.mesh_triangles = 4; c.mesh_normals = 4; c.mesh_uvs = 4;
    c.mesh_materials = 2;
    bytes = rt_scene_bytes(&c);
    ck_assert_uint_le(bytes, sizeof before);
    ck_assert_int_eq(rt_scene_init(block_a, bytes, &c, &s), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(s, &mat), 0);
    for (k = 0; k < 12; k++) nrm[k] = k % 3 == 2 ? 1.0f : 0.0f;
    memcpy(before, block_a, bytes);
#define UNCHANGED(call, code)                                                              \
    do {                                                                                   \
        ck_assert_int_eq((call), (code));                                                  \
        ck_assert_msg(strlen(rt_scene_last_error(s)) > 0, "no message");                   \
        ck_assert_uint_eq(deg, 77);                                                        \
    } while (0)
    memcpy(bix, ix, sizeof ix); bix[4] = 4;
    UNCHANGED(rt_scene_add_mesh(s, pos, 4, NULL, NULL, bix, 2, 0, NULL, &deg), RT_ERR_INVALID_ARG);
    ck_assert(strstr(rt_scene_last_error(s), "triangle 1: index 4") != NULL);
    memcpy(bad, pos, sizeof pos); bad[7] = NAN;
    UNCHANGED(rt_scene_add_mesh(s, bad, 4, NULL, NULL, ix, 2, 0, NULL, &deg), RT_ERR_INVALID_ARG);
    ck_assert(strstr(rt_scene_last_error(s), "vertex 2") != NULL);
    bad[7] = INFINITY;
    UNCHANGED(rt_scene_add_mesh(s, bad, 4, NULL, NULL, ix, 2, 0, NULL, &deg), RT_ERR_INVALID_ARG);
    memcpy(bad, nrm, sizeof nrm); bad[5] = NAN;
    UNCHANGED(rt_scene_add_mesh(s, pos, 4, bad, NULL, ix, 2, 0, NULL, &deg), RT_ERR_INVALID_ARG);
    bad[5] = 0;  /* a zero-length normal */
    UNCHANGED(rt_scene_add_mesh(s, pos, 4, bad, NULL, ix, 2, 0, NULL, &deg), RT_ERR_INVALID_ARG);
    memcpy(bad, uv, sizeof uv); bad[3] = -INFINITY;
    UNCHANGED(rt_scene_add_mesh(s, pos, 4, NULL, bad, ix, 2, 0, NULL, &deg), RT_ERR_INVALID_ARG);
    UNCHANGED(rt_scene_add_mesh(s, pos, 4, NULL, NULL, ix, 2, 3, NULL, &deg), RT_ERR_BAD_ID);
    UNCHANGED(rt_scene_add_mesh(s, pos, 4, NULL, NULL, ix, 2, 0, mats, &deg), RT_ERR_BAD_ID);
    UNCHANGED(rt_scene_add_mesh(s, NULL, 4, NULL, NULL, ix, 2, 0, NULL, &deg), RT_ERR_INVALID_ARG);
    UNCHANGED(rt_scene_add_mesh(s, pos, 4, NULL, NULL, NULL, 2, 0, NULL, &deg), RT_ERR_INVALID_ARG);
    UNCHANGED(rt_scene_add_mesh(s, pos, 0, NULL, NULL, ix, 0, 0, NULL, &deg), RT_ERR_INVALID_ARG);
    {
        uint32_t ix5[15] = {0, 1, 2, 1, 3, 2, 0, 1, 3, 0, 3, 2, 2, 1, 0};  /* 5 > 4 triangles of capacity */
        UNCHANGED(rt_scene_add_mesh(s, pos, 4, NULL, NULL, ix5, 5, 0, NULL, &deg), RT_ERR_NO_MEMORY);
    }
    UNCHANGED(rt_scene_add_mesh(NULL, pos, 4, NULL, NULL, ix, 2, 0, NULL, &deg), RT_ERR_INVALID_ARG);
    /* the error messages live in the scene: compare all but those */
    {
        const char *e = rt_scene_last_error(s);
        size_t off = (size_t)((const unsigned char *)e - block_a);
        ck_assert_uint_lt(off, bytes);
        ck_assert(memcmp(before, block_a, off) == 0);
        ck_assert(memcmp(before + off + 256, block_a + off + 256, bytes - off - 256) == 0);
    }
    /* and a good one still fits exactly: two meshes of the capacity */
    mats[1] = 0;
    ck_assert_int_eq(rt_scene_add_mesh(s, pos, 4, nrm, uv, ix, 2, 0, mats, &deg), 0);
    ck_assert_uint_eq(deg, 0);
    ck_assert_int_eq(rt_scene_add_mesh(s, pos, 4, nrm, uv, ix, 2, 0, NULL, NULL), RT_ERR_NO_MEMORY);
    ck_assert_int_eq(rt_scene_add_mesh(s, pos, 4, NULL, NULL, ix, 2, 0, NULL, NULL), 1);
    ck_assert_int_eq(rt_scene_add_mesh(s, pos, 4, NULL, NULL, ix, 2, 0, NULL, NULL), RT_ERR_NO_MEMORY);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_int_eq(rt_scene_add_mesh(s, pos, 4, NULL, NULL, ix, 2, 0, NULL, NULL), RT_ERR_COMMITTED);
}
END_TEST

/* Degenerate triangles: repeated indices and collinear or coincident
 * vertices are skipped, counted, and never hit; the others keep their
 * index.  A mesh of nothing but degenerate ones is allowed and invisible. */
START_TEST(degenerate_triangles_skipped_and_counted)
{
    rt_material mat = test_matte(0.8f);
    float pos[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, 0, 0, 0};
    /* 0: good; 1: repeated index; 2: collinear (0, 1, 3 on the x axis);
     * 3: coincident vertices 0 and 4; 4: good (reversed) */
    uint32_t ix[15] = {0, 1, 2, 0, 0, 2, 0, 1, 3, 0, 4, 2, 2, 1, 0}, deg = 0;
    rt_capacity c = {0};
    rt_scene *s;
    rt_ray r;
    rt_hit h;
    size_t used;
    memset(&c, 0, sizeof c);
    c.materials = 1; c.meshes = 2; c.mesh_vertices = 10; c.mesh_triangles = 8;
    ck_assert_int_eq(rt_scene_init(block_a, sizeof block_a, &c, &s), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(s, &mat), 0);
    ck_assert_int_eq(rt_scene_add_mesh(s, pos, 5, NULL, NULL, ix, 5, 0, NULL, &deg), 0);
    ck_assert_uint_eq(deg, 3);
    ck_assert_int_eq(rt_scene_add_mesh(s, pos, 5, NULL, NULL, ix + 3, 3, 0, NULL, &deg), 1);
    ck_assert_uint_eq(deg, 3);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_int_eq(rt_scene_counts(s, NULL, &used), RT_OK);
    r.origin = V(0.2f, 0.2f, 1); r.dir = V(0, 0, -1);
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_HIT);
    ck_assert_int_eq(h.object, 0);
    ck_assert(h.primitive == 0 || h.primitive == 4);
    ck_assert(fabsf(h.u - 0.2f) < 1e-6f && fabsf(h.v - 0.2f) < 1e-6f);
    r.origin = V(1.5f, 0.0f, 1); /* on the collinear triangle's line only */
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_MISS);
}
END_TEST

/* rt_scene_bytes grows by no more than the header says per vertex,
 * triangle and mesh, and by nothing for a capacity without meshes. */
START_TEST(bytes_per_triangle_as_documented)
{
    rt_capacity c = {0};
    size_t base, with;
    uint32_t nt;
    memset(&c, 0, sizeof c);
    c.materials = 1;
    base = rt_scene_bytes(&c);
    for (nt = 1; nt <= 1000000; nt *= 10) {
        c.meshes = 1; c.mesh_vertices = nt / 2 + 3; c.mesh_triangles = nt;
        with = rt_scene_bytes(&c);
        ck_assert_uint_le(with - base, (size_t)c.mesh_vertices * RT_MESH_BYTES_PER_VERTEX +
                                           (size_t)nt * RT_MESH_BYTES_PER_TRIANGLE + RT_MESH_BYTES_PER_MESH);
        c.mesh_normals = c.mesh_vertices; c.mesh_uvs = c.mesh_vertices; c.mesh_materials = nt;
        ck_assert_uint_le(rt_scene_bytes(&c) - with, (size_t)c.mesh_vertices * 20 + (size_t)nt * 4 + 96);
        c.mesh_normals = c.mesh_uvs = c.mesh_materials = 0;
    }
    memset(&c, 0, sizeof c);
    c.materials = 1; c.mesh_normals = 0;
    ck_assert_uint_eq(rt_scene_bytes(&c), base);
}
END_TEST

/* A soup of random triangles (long thin ones, overlapping, in one
 * cube): where an SAH tree would want more nodes than the budget the
 * builder makes larger leaves; the nearest hit must still be brute
 * force's to the bit, and every hit must be counted. */
START_TEST(random_soup_matches_brute_force)
{
    rt_material mat = test_matte(0.8f);
    enum { NT = 6000 };
    static float pos[9 * NT];
    static uint32_t ix[3 * NT];
    rt_capacity c = {0};
    rt_scene *s, *b;
    uint32_t g = 5u, i;
    int k, hits = 0;
    for (i = 0; i < 3 * NT; i++) {
        rt_vec3 p = test_rand_point(&g, i % 3 == 0 ? 4.0f : 0.6f);
        if (i % 3) {
            p.x += pos[9 * (i / 3)]; p.y += pos[9 * (i / 3) + 1]; p.z += pos[9 * (i / 3) + 2];
            if (i % 3 == 2 && i % 7 == 0) { p.x *= 3; }
        }
        pos[3 * i] = p.x; pos[3 * i + 1] = p.y; pos[3 * i + 2] = p.z;
        ix[i] = i;
    }
    memset(&c, 0, sizeof c);
    c.materials = 1; c.meshes = 1; c.mesh_vertices = 3 * NT; c.mesh_triangles = NT;
    ck_assert_int_eq(rt_scene_init(block_a, sizeof block_a, &c, &s), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(s, &mat), 0);
    ck_assert_int_eq(rt_scene_add_mesh(s, pos, 3 * NT, NULL, NULL, ix, NT, 0, NULL, NULL), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    memset(&c, 0, sizeof c);
    c.materials = 1; c.triangles = NT;
    ck_assert_int_eq(rt_scene_init(block_b, sizeof block_b, &c, &b), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(b, &mat), 0);
    for (i = 0; i < NT; i++) {
        rt_vec3 v[3] = {V(pos[9 * i], pos[9 * i + 1], pos[9 * i + 2]), V(pos[9 * i + 3], pos[9 * i + 4], pos[9 * i + 5]),
                        V(pos[9 * i + 6], pos[9 * i + 7], pos[9 * i + 8])};
        ck_assert_int_ge(rt_scene_add_triangle(b, v, NULL, 0), 0);
    }
    ck_assert_int_eq(rt_scene_commit(b), RT_OK);
    for (k = 0; k < 5000; k++) {
        rt_ray r = rand_ray(&g);
        rt_hit ha, hb;
        int sa = rt_intersect(s, &r, 0, INFINITY, &ha), sb = rt_intersect(b, &r, 0, INFINITY, &hb);
        ck_assert_int_eq(sa, sb);
        ck_assert_int_eq(rt_occluded(s, &r, 0, 2.0f), rt_occluded(b, &r, 0, 2.0f));
        if (sa != RT_HIT) continue;
        hits++;
        ck_assert(SAME(ha.t, hb.t));
        /* at equal t two triangles may both be hit: same point then */
        ck_assert(ha.primitive == hb.object || SAME(ha.point, hb.point));
    }
    ck_assert_int_gt(hits, 1000);
}
END_TEST

static Suite *mesh_suite(void)
{
    Suite *s = suite_create("mesh");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, mesh_matches_triangles_flat);
    tcase_add_test(tc, mesh_matches_triangles_smooth_materials);
    tcase_add_test(tc, one_mesh_scene_matches_triangles);
    tcase_add_test(tc, barycentrics_and_picking_match_double_reference);
    tcase_add_test(tc, bad_meshes_change_nothing);
    tcase_add_test(tc, degenerate_triangles_skipped_and_counted);
    tcase_add_test(tc, bytes_per_triangle_as_documented);
    tcase_add_test(tc, random_soup_matches_brute_force);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(mesh_suite)
