/* check_instance.c -- rt_scene_add_instance through the public API: a
 * mesh placed under rotations, non-uniform scales, a shear and mirrorings
 * against the same triangles baked into world space with the header's
 * formula (hits, picking and renders agree to the tolerances below), the
 * bytes an instance costs, and failed adds that change nothing. */
#include "check_util.h"

static unsigned char block_a[16u << 20], block_b[32u << 20];

enum { GRID = 24 };

/* A bumpy sphere, (GRID + 1)^2 vertices with normals and uvs. */
static uint32_t nv, nt;
static float pos[3 * (GRID + 1) * (GRID + 1)], nrm[3 * (GRID + 1) * (GRID + 1)], uvs[2 * (GRID + 1) * (GRID + 1)];
static uint32_t ix[6 * GRID * GRID];

static void make_mesh(void)
{
    test_bumpy_sphere(GRID, pos, nrm, uvs, ix, &nv, &nt);
}

/* The placements: rotation with non-uniform scale; a mirror (det < 0)
 * with a shear; a plain translation; a mirror through a plane. */
#define NI 4
static const float XF[NI][12] = {
    {0.8f * 1.6f, -0.6f * 0.5f, 0, -1.6f, 0.6f * 1.6f, 0.8f * 0.5f, 0, 0.2f, 0, 0, 0.9f, -0.5f},
    {-1.1f, 0.3f, 0, 1.5f, 0, 0.7f, 0.2f, 0.1f, 0.1f, 0, 1.3f, 0.4f},
    {0.6f, 0, 0, 0.1f, 0, 0.6f, 0, 1.4f, 0, 0, 0.6f, -1.2f},
    {1, 0, 0, 0.2f, 0, -0.5f, 0, -1.1f, 0, 0, 1, 1.3f}};

/* Scene a: the mesh hidden, NI instances (instance 1 in glass); scene b:
 * NI meshes baked with test_xf_point, normals by the inverse transpose. */
static void build(rt_scene **a, rt_scene **b)
{
    rt_capacity c = {0};
    static float bp[3 * (GRID + 1) * (GRID + 1)], bn[3 * (GRID + 1) * (GRID + 1)];
    int k;
    uint32_t i;
    make_mesh();
    memset(&c, 0, sizeof c);
    c.materials = 3; c.lights = 2; c.planes = 1; c.meshes = 1; c.mesh_vertices = nv; c.mesh_triangles = nt;
    c.mesh_normals = nv; c.mesh_uvs = nv; c.instances = NI;
    ck_assert_int_eq(rt_scene_init(block_a, sizeof block_a, &c, a), RT_OK);
    test_add_stage(*a, -2.2f);
    ck_assert_int_eq(rt_scene_add_mesh(*a, pos, nv, nrm, uvs, ix, nt, 0, NULL, NULL), 1);
    ck_assert_int_eq(rt_scene_set_mesh_visible(*a, 1, 0), RT_OK);
    for (k = 0; k < NI; k++) ck_assert_int_eq(rt_scene_add_instance(*a, 1, XF[k], k == 1 ? 2 : -1), 2 + k);
    ck_assert_int_eq(rt_scene_commit(*a), RT_OK);
    c.meshes = NI; c.mesh_vertices = NI * nv; c.mesh_triangles = NI * nt; c.mesh_normals = NI * nv;
    c.mesh_uvs = NI * nv; c.instances = 0;
    ck_assert_int_eq(rt_scene_init(block_b, sizeof block_b, &c, b), RT_OK);
    test_add_stage(*b, -2.2f);
    for (k = 0; k < NI; k++) {
        for (i = 0; i < nv; i++) {
            rt_vec3 p = test_xf_point(XF[k], V(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]));
            rt_vec3 n = test_xf_normal(XF[k], V(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]));
            bp[3 * i] = p.x; bp[3 * i + 1] = p.y; bp[3 * i + 2] = p.z;
            bn[3 * i] = n.x; bn[3 * i + 1] = n.y; bn[3 * i + 2] = n.z;
        }
        ck_assert_int_eq(rt_scene_add_mesh(*b, bp, nv, bn, uvs, ix, nt, k == 1 ? 2 : 0, NULL, NULL), 1 + k);
    }
    ck_assert_int_eq(rt_scene_commit(*b), RT_OK);
}

static double dist3(rt_vec3 a, rt_vec3 b)
{
    return sqrt((double)(a.x - b.x) * (a.x - b.x) + (double)(a.y - b.y) * (a.y - b.y) + (double)(a.z - b.z) * (a.z - b.z));
}

/* Hits: the instance's ray is taken into mesh space by the float inverse
 * (a few ULPs), so t, u, v differ from the baked mesh's in the last bits;
 * the point is rebuilt from the world-space vertices, the very ones the
 * baked mesh holds, so it stays on the same plane.  Agreement: same
 * object and primitive except within 1e-4 (barycentric) of an edge, t
 * and the point to 1e-5 of the scene size, normals to 1e-4. */
START_TEST(instances_hit_like_baked_geometry)
{
    rt_scene *a, *b;
    uint32_t g = 3u;
    int i, hits = 0, edge = 0;
    rt_vec3 lo, hi, blo, bhi;
    build(&a, &b);
    /* rt_scene_bounds holds the instances as the baked meshes */
    ck_assert_int_eq(rt_scene_bounds(a, &lo, &hi), RT_OK);
    ck_assert_int_eq(rt_scene_bounds(b, &blo, &bhi), RT_OK);
    ck_assert(lo.x <= blo.x && lo.y <= blo.y && lo.z <= blo.z && hi.x >= bhi.x && hi.y >= bhi.y && hi.z >= bhi.z);
    ck_assert(hi.x - lo.x < 2 * (bhi.x - blo.x));
    for (i = 0; i < 30000; i++) {
        rt_ray r;
        rt_hit ha, hb;
        rt_vec3 p = test_rand_point(&g, 4.0f);
        rt_status sa, sb;
        r.origin = test_rand_point(&g, 14.0f);
        r.dir = V(p.x - r.origin.x, p.y - r.origin.y, p.z - r.origin.z);
        sa = rt_intersect(a, &r, 0, INFINITY, &ha);
        sb = rt_intersect(b, &r, 0, INFINITY, &hb);
        ck_assert_int_eq(rt_occluded(a, &r, 1e-3f, 0.7f), rt_occluded(b, &r, 1e-3f, 0.7f));
        if (sa != sb || (sa == RT_HIT && (ha.object - (ha.kind == RT_KIND_MESH) != hb.object ||
                                          ha.primitive != hb.primitive))) {
            /* only rays through an edge or silhouette may differ */
            ck_assert_msg(sb != RT_HIT || fmin(fmin(hb.u, hb.v), 1 - hb.u - hb.v) < 1e-4 ||
                              (sa == RT_HIT && fmin(fmin(ha.u, ha.v), 1 - ha.u - ha.v) < 1e-4),
                          "ray %d: %d/%d objects %d/%d prims %d/%d", i, sa, sb, ha.object, hb.object, ha.primitive,
                          hb.primitive);
            edge++;
            continue;
        }
        if (sa != RT_HIT || ha.kind == RT_KIND_PLANE) continue;
        hits++;
        ck_assert(ha.point.x >= lo.x && ha.point.y >= lo.y && ha.point.z >= lo.z && ha.point.x <= hi.x &&
                  ha.point.y <= hi.y && ha.point.z <= hi.z);
        ck_assert_int_eq(ha.kind, RT_KIND_MESH);
        ck_assert_int_eq(ha.material, hb.material);
        ck_assert_int_eq(ha.inside, hb.inside);
        ck_assert(fabs(ha.t - hb.t) <= 1e-5 * (hb.t + 1));
        ck_assert(dist3(ha.point, hb.point) <= 1e-5 * 4);
        ck_assert_msg(dist3(ha.geom_normal, hb.geom_normal) <= 1e-4, "geom normal off by %g", dist3(ha.geom_normal, hb.geom_normal));
        ck_assert_msg(dist3(ha.normal, hb.normal) <= 1e-4, "normal off by %g", dist3(ha.normal, hb.normal));
        ck_assert(fabs(ha.tex_u - hb.tex_u) < 1e-4 && fabs(ha.tex_v - hb.tex_v) < 1e-4);
    }
    ck_assert_int_gt(hits, 5000);
    ck_assert_int_lt(edge, 30);
}
END_TEST

/* Renders: shading, shadows, mirror and glass (instance 1) through the
 * instances against the baked meshes.  The pixels come from hits that
 * agree as above, so each differs by rounding (well under 1e-4) except
 * where an eye or secondary ray passes within rounding of an edge or a
 * silhouette and takes the other side: a handful of pixels.  Bound: at
 * most 0.2% of the channels differ by more than 1e-3 and the mean
 * difference is below 1e-6 (measured: 2e-8 mean, 1e-5 worst, none over
 * 1e-3 at 160 x 120).  Self-shadowing acne from a wrong epsilon
 * under the mirror and scale would break both (it darkens whole areas). */
START_TEST(instances_render_like_baked_geometry)
{
    rt_scene *a, *b;
    rt_camera cam = {0};
    test_render_diff d;
    build(&a, &b);
    memset(&cam, 0, sizeof cam);
    cam.from = V(0.5f, 1.5f, 7.0f); cam.at = V(0, 0, 0); cam.up = V(0, 1, 0); cam.fov = 45;
    d = test_render_compare(a, b, &cam, 160, 120, "instances vs baked", NULL);
    test_assert_renders_alike(&d);
}
END_TEST

/* Picking an instance names it and the triangle under the pixel. */
START_TEST(picking_an_instance)
{
    rt_scene *a, *b;
    rt_camera cam = {0};
    int x, y, agree = 0;
    build(&a, &b);
    memset(&cam, 0, sizeof cam);
    cam.from = V(0.5f, 1.5f, 7.0f); cam.at = V(0, 0, 0); cam.up = V(0, 1, 0); cam.fov = 45;
    for (y = 0; y < 60; y += 3)
        for (x = 0; x < 80; x += 3) {
            rt_hit ha, hb;
            rt_status s1 = rt_pick(a, &cam, 80, 60, x, y, &ha), s2 = rt_pick(b, &cam, 80, 60, x, y, &hb);
            if (s1 != RT_HIT || s2 != RT_HIT || hb.kind != RT_KIND_MESH) continue;
            if (fmin(fmin(hb.u, hb.v), 1 - hb.u - hb.v) < 1e-4) continue;
            ck_assert_int_eq(ha.object, hb.object + 1);
            ck_assert_int_eq(ha.primitive, hb.primitive);
            agree++;
        }
    ck_assert_int_gt(agree, 50);
}
END_TEST

/* 1000 instances of a 100k-triangle mesh: the mesh once, then at most
 * RT_INSTANCE_BYTES per instance. */
START_TEST(instance_bytes)
{
    rt_capacity c = {0};
    size_t one, many;
    memset(&c, 0, sizeof c);
    c.materials = 1; c.meshes = 1; c.mesh_vertices = 50000; c.mesh_triangles = 100000; c.instances = 1;
    one = rt_scene_bytes(&c);
    c.instances = 1000;
    many = rt_scene_bytes(&c);
    fprintf(stderr, "1 instance %zu bytes, 1000: %zu (%.1f per instance)\n", one, many, (double)(many - one) / 999);
    ck_assert_uint_le(many - one, 999 * (size_t)RT_INSTANCE_BYTES);
    ck_assert_uint_le(one, 50000 * 12 + 100000 * (size_t)RT_MESH_BYTES_PER_TRIANGLE + RT_MESH_BYTES_PER_MESH +
                               RT_INSTANCE_BYTES + 4096);
}
END_TEST

START_TEST(bad_instances_change_nothing)
{
    static unsigned char before[1u << 20];
    float p3[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0}, xf[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}, bad[12];
    uint32_t t3[3] = {0, 1, 2};
    rt_capacity c = {0};
    rt_scene *s;
    rt_material m = test_matte(0.5f);
    size_t bytes, off;
    memset(&c, 0, sizeof c);
    c.materials = 1; c.meshes = 1; c.mesh_vertices = 3; c.mesh_triangles = 1; c.instances = 1; c.spheres = 1;
    bytes = rt_scene_bytes(&c);
    ck_assert_int_eq(rt_scene_init(block_a, bytes, &c, &s), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_mesh(s, p3, 3, NULL, NULL, t3, 1, 0, NULL, NULL), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), 1);
    memcpy(before, block_a, bytes);
    memcpy(bad, xf, sizeof xf); bad[5] = NAN;
    ck_assert_int_eq(rt_scene_add_instance(s, 0, bad, -1), RT_ERR_INVALID_ARG);
    memcpy(bad, xf, sizeof xf); bad[8] = 0; bad[10] = 0; /* third row zero: singular */
    ck_assert_int_eq(rt_scene_add_instance(s, 0, bad, -1), RT_ERR_DEGENERATE);
    ck_assert_int_eq(rt_scene_add_instance(s, 1, xf, -1), RT_ERR_BAD_ID);   /* a sphere */
    ck_assert_int_eq(rt_scene_add_instance(s, 7, xf, -1), RT_ERR_BAD_ID);
    ck_assert_int_eq(rt_scene_add_instance(s, 0, xf, 3), RT_ERR_BAD_ID);
    ck_assert_int_eq(rt_scene_add_instance(s, 0, NULL, -1), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_set_mesh_visible(s, 1, 0), RT_ERR_BAD_ID);
    off = (size_t)((const unsigned char *)rt_scene_last_error(s) - block_a);
    ck_assert(memcmp(before, block_a, off) == 0);
    ck_assert(memcmp(before + off + 256, block_a + off + 256, bytes - off - 256) == 0);
    ck_assert_int_eq(rt_scene_add_instance(s, 0, xf, -1), 2);
    ck_assert_int_eq(rt_scene_add_instance(s, 0, xf, -1), RT_ERR_NO_MEMORY);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_int_eq(rt_scene_add_instance(s, 0, xf, -1), RT_ERR_COMMITTED);
}
END_TEST

/* Moving the mesh's vertices and refitting moves every instance of it:
 * the refit scene answers as one committed from scratch with the moved
 * vertices (same trees' triangles, so the same t bits). */
START_TEST(refit_moves_instances)
{
    rt_scene *a, *b;
    static float moved[3 * (GRID + 1) * (GRID + 1)];
    rt_capacity c = {0};
    rt_scene *f;
    uint32_t i, g = 11u;
    int k, hits = 0;
    build(&a, &b);
    for (i = 0; i < 3 * nv; i++) moved[i] = pos[i] * (i % 3 == 1 ? 1.3f : 0.9f) + (i % 3 == 0 ? 0.05f : 0.0f);
    ck_assert_int_eq(rt_scene_update_mesh(a, 1, moved, nv), RT_OK);
    ck_assert_int_eq(rt_scene_refit(a), RT_OK);
    memset(&c, 0, sizeof c);
    c.materials = 3; c.lights = 2; c.planes = 1; c.meshes = 1; c.mesh_vertices = nv; c.mesh_triangles = nt;
    c.mesh_normals = nv; c.mesh_uvs = nv; c.instances = NI;
    ck_assert_int_eq(rt_scene_init(block_b, sizeof block_b, &c, &f), RT_OK);
    test_add_stage(f, -2.2f);
    ck_assert_int_eq(rt_scene_add_mesh(f, moved, nv, nrm, uvs, ix, nt, 0, NULL, NULL), 1);
    ck_assert_int_eq(rt_scene_set_mesh_visible(f, 1, 0), RT_OK);
    for (k = 0; k < NI; k++) ck_assert_int_eq(rt_scene_add_instance(f, 1, XF[k], k == 1 ? 2 : -1), 2 + k);
    ck_assert_int_eq(rt_scene_commit(f), RT_OK);
    for (k = 0; k < 20000; k++) {
        rt_ray r;
        rt_hit ha, hf;
        rt_vec3 p = test_rand_point(&g, 4.0f);
        r.origin = test_rand_point(&g, 14.0f);
        r.dir = V(p.x - r.origin.x, p.y - r.origin.y, p.z - r.origin.z);
        ck_assert_int_eq(rt_intersect(a, &r, 0, INFINITY, &ha), rt_intersect(f, &r, 0, INFINITY, &hf));
        ck_assert_int_eq(rt_occluded(a, &r, 1e-3f, 0.7f), rt_occluded(f, &r, 1e-3f, 0.7f));
        if (ha.object < 0) continue;
        ck_assert(memcmp(&ha.t, &hf.t, sizeof ha.t) == 0);
        hits += ha.kind == RT_KIND_MESH;
    }
    ck_assert_int_gt(hits, 3000);
}
END_TEST

static Suite *instance_suite(void)
{
    Suite *s = suite_create("instance");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, instances_hit_like_baked_geometry);
    tcase_add_test(tc, instances_render_like_baked_geometry);
    tcase_add_test(tc, picking_an_instance);
    tcase_add_test(tc, instance_bytes);
    tcase_add_test(tc, bad_instances_change_nothing);
    tcase_add_test(tc, refit_moves_instances);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(instance_suite)
