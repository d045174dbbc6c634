/* check_shadow_edges.c -- a glass shadow ray is dimmed by kt once for each
 * surface it crosses, also where it passes exactly through an edge or a
 * vertex that several triangles (or star wedges) share: the half-open
 * rule of woop_hit_rule (src/geom.h).  Expectations are geometric: a ray
 * crossing a flat sheet crosses it once (kt), a ray passing through a
 * closed convex body crosses its surface twice (kt^2).  The rays are
 * exactly through grid vertices and edge points (dyadic coordinates and
 * directions, so the shear-space edge functions there are exactly zero);
 * the closed test counted each triangle there (kt^2 on an edge, kt^k on a
 * vertex of valence k).  Then a render of the symmetric case (a glass
 * grid with the light on a grid line) against Lambert's law: no dark line.
 * Uses src/internal.h (static library only). */
#include "check_util.h"
#include "internal.h"

#define KT 0.5f

static int32_t glass_material(rt_scene *s)
{
    rt_material m;
    rt_material_default(&m);
    m.ambient = m.diffuse = V(0, 0, 0);
    m.transmissive = V(KT, KT, KT);
    m.ior = 1.0f;
    return rt_scene_add_material(s, &m);
}

/* A quad (a, b, c, d counter-clockwise) as two triangles split along a-c
 * (diag 0) or b-d (diag 1). */
static void add_quad(rt_scene *s, rt_vec3 a, rt_vec3 b, rt_vec3 c, rt_vec3 d, int diag, int32_t mat)
{
    rt_vec3 t0[3], t1[3];
    if (!diag) {
        t0[0] = a; t0[1] = b; t0[2] = c;
        t1[0] = a; t1[1] = c; t1[2] = d;
    } else {
        t0[0] = a; t0[1] = b; t0[2] = d;
        t1[0] = b; t1[1] = c; t1[2] = d;
    }
    ck_assert_int_ge(rt_scene_add_triangle(s, t0, NULL, mat), 0);
    ck_assert_int_ge(rt_scene_add_triangle(s, t1, NULL, mat), 0);
}

/* Transmittance of the segment o + t d, t in (0, tmax), as a shadow ray
 * that carries it (opaque_only = 0), uncached. */
static float transmittance(const rt_scene *s, rt_vec3 o, rt_vec3 d, float tmax)
{
    ray_ctx rc;
    rt_vec3 t;
    ray_ctx_init(&rc, o, d);
    t = rti_bvh_shadow(s, &rc, 0.0f, tmax, 0, NULL, NULL);
    ck_assert_float_eq(t.x, t.y);
    ck_assert_float_eq(t.x, t.z);
    return t.x;
}

/* Directions with dyadic components whose largest is +-1, so the shear
 * factors d_k / d_z and every sheared vertex are exact. */
static const float dirs[][3] = {
    {0, 0, 1}, {0, 0, -1}, {0, 0.5f, 1}, {0.25f, 0, -1}, {0.5f, -0.25f, 1}, {-1, 0.5f, 1},
    {0.25f, 1, -0.5f}, {1, 1, 1}, {-0.75f, 0.5f, -1}, {1, -0.125f, 0.5f},
};
#define NDIRS ((int)(sizeof dirs / sizeof dirs[0]))

/* The sheet z = 0 over [-1, 1]^2 as n x n quads: diagonals all one way
 * (pattern 0: interior vertices of valence 6) or alternating (pattern 1:
 * valence 4 and 8). */
static rt_scene *grid_sheet(int n, int pattern)
{
    rt_scene *s = test_scene(4 * n * n + 8);
    int32_t g = glass_material(s);
    int i, j;
    float h = 2.0f / (float)n;
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            float x0 = -1 + h * (float)i, y0 = -1 + h * (float)j;
            add_quad(s, V(x0, y0, 0), V(x0 + h, y0, 0), V(x0 + h, y0 + h, 0), V(x0, y0 + h, 0),
                     pattern ? (i + j) & 1 : 0, g);
        }
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

/* Every interior vertex, and points on every kind of interior edge (grid
 * lines and diagonals: the points with one half-step coordinate lie on a
 * grid line, the cell centres on a diagonal), crossed from either side. */
START_TEST(sheet_edges_and_vertices_once)
{
    int pattern, i, j, k, n = 4, rays = 0;
    float h = 2.0f / (float)n;
    for (pattern = 0; pattern < 2; pattern++) {
        rt_scene *s = grid_sheet(n, pattern);
        for (j = 1; j < 2 * n; j++)
            for (i = 1; i < 2 * n; i++) {
                rt_vec3 p = V(-1 + 0.5f * h * (float)i, -1 + 0.5f * h * (float)j, 0);
                for (k = 0; k < NDIRS; k++) {
                    rt_vec3 d = V(dirs[k][0], dirs[k][1], dirs[k][2]), o;
                    float tr;
                    if (d.z == 0) continue;
                    o = V(p.x - 2 * d.x, p.y - 2 * d.y, p.z - 2 * d.z);
                    tr = transmittance(s, o, d, 4.0f);
                    ck_assert_msg(tr == KT, "pattern %d, ray through (%g, %g) along (%g, %g, %g): %g, want %g",
                                  pattern, p.x, p.y, d.x, d.y, d.z, tr, KT);
                    rays++;
                }
            }
    }
    ck_assert_int_gt(rays, 900);
}
END_TEST

/* The closed surface of the cube [-1, 1]^3, each face an m x m grid of
 * quads, diagonals alternating, wound outward. */
static rt_scene *grid_cube(int m)
{
    rt_scene *s = test_scene(12 * m * m + 8);
    int32_t g = glass_material(s);
    int f, i, j;
    float h = 2.0f / (float)m;
    for (f = 0; f < 6; f++) {
        int ax = f / 2;                         /* the face's normal axis */
        float side = f & 1 ? 1.0f : -1.0f;
        for (j = 0; j < m; j++)
            for (i = 0; i < m; i++) {
                float u0 = -1 + h * (float)i, v0 = -1 + h * (float)j, q[4][2], c[4][3];
                int k;
                q[0][0] = u0; q[0][1] = v0; q[1][0] = u0 + h; q[1][1] = v0;
                q[2][0] = u0 + h; q[2][1] = v0 + h; q[3][0] = u0; q[3][1] = v0 + h;
                for (k = 0; k < 4; k++) {
                    /* (u, v) on the two other axes, in the order that winds outward */
                    int a1 = (ax + 1) % 3, a2 = (ax + 2) % 3;
                    c[k][ax] = side;
                    c[k][a1] = side > 0 ? q[k][0] : q[k][1];
                    c[k][a2] = side > 0 ? q[k][1] : q[k][0];
                }
                add_quad(s, V(c[0][0], c[0][1], c[0][2]), V(c[1][0], c[1][1], c[1][2]),
                         V(c[2][0], c[2][1], c[2][2]), V(c[3][0], c[3][1], c[3][2]), (i + j) & 1, g);
            }
    }
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

/* Rays into the cube through vertices and edge points of the face z = 1
 * (they leave through the far side, often through a vertex or an edge
 * again), through points of the cube's own edges and through its corners:
 * each enters once and leaves once, kt^2 (the line through the open box,
 * checked in double, is what makes it two). */
static void cube_rays(const rt_scene *s, int m)
{
    int i, j, k, rays = 0;
    float h = 2.0f / (float)m;
    rt_vec3 pts[256];
    int np = 0;
    for (j = 1; j < 2 * m; j++)
        for (i = 1; i < 2 * m; i++) pts[np++] = V(-1 + 0.5f * h * (float)i, -1 + 0.5f * h * (float)j, 1);
    for (i = 0; i <= 2 * m; i++) {
        float u = -1 + 0.5f * h * (float)i;
        pts[np++] = V(1, u, 1);                  /* the edge x = z = 1 and its corners */
        pts[np++] = V(u, -1, 1);                 /* the edge y = -1, z = 1 */
    }
    for (k = 0; k < np; k++) {
        int dk;
        for (dk = 0; dk < NDIRS; dk++) {
            rt_vec3 p = pts[k], d = V(dirs[dk][0], dirs[dk][1], dirs[dk][2]), o;
            double lo = -INFINITY, hi = INFINITY;
            float tr;
            int a;
            /* Into the cube: the direction must point into the open box at
             * p; the line's interval inside the open box, in double. */
            for (a = 0; a < 3; a++) {
                double pa = a == 0 ? p.x : a == 1 ? p.y : p.z, da = a == 0 ? d.x : a == 1 ? d.y : d.z;
                if (da == 0) {
                    if (!(pa > -1 && pa < 1)) lo = INFINITY;
                    continue;
                }
                {
                    double t0 = (-1 - pa) / da, t1 = (1 - pa) / da;
                    if (t0 > t1) { double x = t0; t0 = t1; t1 = x; }
                    if (t0 > lo) lo = t0;
                    if (t1 < hi) hi = t1;
                }
            }
            if (!(lo < hi && hi > 1e-3 && fabs(lo) < 1e-12)) continue;   /* not entering at p */
            o = V(p.x - 2 * d.x, p.y - 2 * d.y, p.z - 2 * d.z);
            tr = transmittance(s, o, d, 16.0f);
            ck_assert_msg(tr == KT * KT, "ray into the cube at (%g, %g, %g) along (%g, %g, %g): %g, want %g",
                          p.x, p.y, p.z, d.x, d.y, d.z, tr, KT * KT);
            rays++;
        }
    }
    ck_assert_int_gt(rays, 200);
}

/* The same cube as one indexed mesh (rt_scene_add_mesh): its triangles
 * go through the mesh's own tree and rti_mesh_shadow, and must count a
 * shared edge or vertex once as well. */
static rt_scene *mesh_cube(int m)
{
    static float pos[3 * 6 * 9 * 9];
    static uint32_t idx[3 * 12 * 8 * 8];
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    int f, i, j, nv = 0, nt = 0;
    float h = 2.0f / (float)m;
    int32_t g;
    ck_assert_int_le(m, 8);
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.meshes = 1;
    cap.mesh_vertices = (uint32_t)(6 * (m + 1) * (m + 1)); cap.mesh_triangles = (uint32_t)(12 * m * m);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    g = glass_material(s);
    for (f = 0; f < 6; f++) {
        int ax = f / 2, a1 = (ax + 1) % 3, a2 = (ax + 2) % 3, base = nv;
        float side = f & 1 ? 1.0f : -1.0f;
        for (j = 0; j <= m; j++)
            for (i = 0; i <= m; i++) {
                float u = -1 + h * (float)i, v = -1 + h * (float)j;
                pos[3 * nv + ax] = side;
                pos[3 * nv + a1] = side > 0 ? u : v;
                pos[3 * nv + a2] = side > 0 ? v : u;
                nv++;
            }
        for (j = 0; j < m; j++)
            for (i = 0; i < m; i++) {
                uint32_t a = (uint32_t)(base + j * (m + 1) + i), b = a + 1, c = b + (uint32_t)(m + 1), d = a + (uint32_t)(m + 1);
                uint32_t t[6];
                int k;
                if ((i + j) & 1) { t[0] = a; t[1] = b; t[2] = d; t[3] = b; t[4] = c; t[5] = d; }
                else { t[0] = a; t[1] = b; t[2] = c; t[3] = a; t[4] = c; t[5] = d; }
                for (k = 0; k < 6; k++) idx[3 * nt + k] = t[k];
                nt += 2;
            }
    }
    ck_assert_int_ge(rt_scene_add_mesh(s, pos, (uint32_t)nv, NULL, NULL, idx, (uint32_t)nt, g, NULL, NULL), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

START_TEST(closed_mesh_edges_and_vertices_twice)
{
    cube_rays(grid_cube(4), 4);
}
END_TEST

START_TEST(indexed_mesh_edges_and_vertices_twice)
{
    cube_rays(mesh_cube(4), 4);
}
END_TEST

/* Two squares side by side, each given as 8 vertices (corners and side
 * midpoints), so each is kept whole as a star polygon: 8 wedges round
 * its centre.  Rays through the centres (8 wedges meet), the spokes, the
 * shared side and its midpoint (a vertex of both stars) cross once. */
START_TEST(star_polygons_once)
{
    rt_scene *s = test_scene(16);
    int32_t g = glass_material(s);
    int sq, k, i, rays = 0;
    for (sq = 0; sq < 2; sq++) {
        float x0 = sq ? 0.0f : -2.0f;
        rt_vec3 v[8];
        v[0] = V(x0, -1, 0); v[1] = V(x0 + 1, -1, 0); v[2] = V(x0 + 2, -1, 0); v[3] = V(x0 + 2, 0, 0);
        v[4] = V(x0 + 2, 1, 0); v[5] = V(x0 + 1, 1, 0); v[6] = V(x0, 1, 0); v[7] = V(x0, 0, 0);
        ck_assert_int_ge(rt_scene_add_polygon(s, v, 8, g), 0);
    }
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_uint_eq(s->used.polygons, 2);
    ck_assert(polygon_is_star(&s->polygons[0]) && polygon_is_star(&s->polygons[1]));
    for (i = 0; i < 9; i++) {
        /* centres, spoke points, the shared side x = 0 and its midpoint */
        static const float pts[9][2] = {{-1, 0}, {1, 0}, {-0.5f, 0}, {1.5f, 0.5f}, {-1, 0.5f},
                                        {0, 0}, {0, 0.5f}, {0, -0.25f}, {0.5f, -0.5f}};
        rt_vec3 p = V(pts[i][0], pts[i][1], 0);
        for (k = 0; k < NDIRS; k++) {
            rt_vec3 d = V(dirs[k][0], dirs[k][1], dirs[k][2]), o;
            float tr;
            if (d.z == 0) continue;
            o = V(p.x - 2 * d.x, p.y - 2 * d.y, p.z - 2 * d.z);
            tr = transmittance(s, o, d, 4.0f);
            ck_assert_msg(tr == KT, "ray through (%g, %g) along (%g, %g, %g): %g, want %g", p.x, p.y, d.x, d.y,
                          d.z, tr, KT);
            rays++;
        }
    }
    ck_assert_int_gt(rays, 50);
}
END_TEST

/* Opaque shadow rays are not touched: through the same vertex the sheet
 * blocks (the closed test), and rays that miss everything stay lit. */
START_TEST(opaque_shadows_unchanged)
{
    rt_scene *s = grid_sheet(4, 1);
    ray_ctx rc;
    rt_vec3 t;
    ray_ctx_init(&rc, V(0, 0, -2), V(0, 0, 1));
    t = rti_bvh_shadow(s, &rc, 0.0f, 4.0f, 1, NULL, NULL);
    ck_assert(v_is_zero(t));
    ray_ctx_init(&rc, V(0, 0, -2), V(0, 0, -1));
    t = rti_bvh_shadow(s, &rc, 0.0f, 4.0f, 1, NULL, NULL);
    ck_assert_float_eq(t.x, 1.0f);
}
END_TEST

/* The symmetric render: a glass sheet of a triangle grid (kt 0.5) between
 * a matte floor y = 0 and a point light on the grid line x = 0; the
 * camera, between floor and sheet, looks straight down, and its middle
 * column (odd width) sees exactly x = 0, so those pixels' shadow rays run
 * along the grid line through edges and vertices.  Every floor pixel
 * whose shadow ray crosses the sheet well inside it must be kd (n.l) kt
 * (Lambert, in double from the pixel's own ray); before the rule the
 * middle column was a dark line at kt^2 and less. */
START_TEST(symmetric_grid_has_no_dark_line)
{
    enum { W = 33, H = 33 };
    static float px[W * H * 3];
    rt_scene *s = test_scene(256);
    rt_material floor = test_matte(0.8f);
    rt_camera cam = {0};
    rt_settings st;
    rt_image img;
    int32_t g, fm;
    int i, j, x, y, checked = 0, middle = 0, worst_x = -1;
    double worst = 0;
    const double L[3] = {0, 5, 0.25};
    floor.ambient = V(0, 0, 0);
    fm = rt_scene_add_material(s, &floor);
    g = glass_material(s);
    ck_assert_int_eq(fm, 0);
    rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), fm);
    for (j = 0; j < 8; j++)
        for (i = 0; i < 8; i++) {
            float x0 = -2 + 0.5f * (float)i, z0 = -2 + 0.5f * (float)j;
            add_quad(s, V(x0, 1, z0), V(x0, 1, z0 + 0.5f), V(x0 + 0.5f, 1, z0 + 0.5f), V(x0 + 0.5f, 1, z0),
                     (i + j) & 1, g);
        }
    rt_scene_add_point_light(s, V((float)L[0], (float)L[1], (float)L[2]), V(1, 1, 1), RT_FALLOFF_NONE);
    rt_scene_set_ambient(s, V(0, 0, 0));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam.from = V(0, 0.9f, 0); cam.at = V(0, 0, 0); cam.up = V(0, 0, -1); cam.fov = 90; cam.hither = 0;
    rt_settings_default(&st);
    img.width = W; img.height = H; img.pixels = px;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            rt_ray r;
            double t, p[3], l[3], len, ndl, sx, sz, expect;
            rt_camera_ray(&cam, W, H, (float)x + 0.5f, (float)y + 0.5f, &r, NULL);
            if (!(r.dir.y < 0)) continue;
            t = -(double)r.origin.y / r.dir.y;
            p[0] = r.origin.x + t * r.dir.x; p[1] = 0; p[2] = r.origin.z + t * r.dir.z;
            for (i = 0; i < 3; i++) l[i] = L[i] - p[i];
            len = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
            ndl = l[1] / len;
            /* where the shadow ray meets the sheet y = 1: well inside it */
            sx = p[0] + l[0] / l[1]; sz = p[2] + l[2] / l[1];
            if (fabs(sx) > 1.9 || fabs(sz) > 1.9) continue;
            expect = 0.8 * ndl * KT;
            if (fabs(pixel_at(&img, x, y)[1] - expect) > worst) {
                worst = fabs(pixel_at(&img, x, y)[1] - expect);
                worst_x = x;
            }
            checked++;
            if (x == W / 2) {
                ck_assert_float_eq(r.dir.x, 0.0f);   /* the symmetric case indeed */
                middle++;
            }
        }
    ck_assert_int_gt(checked, W * H / 2);
    ck_assert_int_gt(middle, H / 2);
    ck_assert_msg(worst < 1e-5, "largest difference from kd (n.l) kt: %g, in column %d (middle %d)", worst,
                  worst_x, W / 2);
}
END_TEST

static Suite *shadow_edges_suite(void)
{
    Suite *s = suite_create("shadow_edges");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, sheet_edges_and_vertices_once);
    tcase_add_test(tc, closed_mesh_edges_and_vertices_twice);
    tcase_add_test(tc, indexed_mesh_edges_and_vertices_twice);
    tcase_add_test(tc, star_polygons_once);
    tcase_add_test(tc, opaque_shadows_unchanged);
    tcase_add_test(tc, symmetric_grid_has_no_dark_line);
    tcase_set_timeout(tc, 60);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(shadow_edges_suite)
