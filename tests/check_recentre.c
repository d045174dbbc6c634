/* check_recentre.c -- rt_scene_commit moves a scene that lies 4 or more
 * extents from the origin next to it (src/recentre.c), exactly: the moved
 * scene renders bit for bit as the same float geometry built at the
 * origin, queries still answer in world coordinates, and a scene nearer
 * the origin is not touched.  The reference is built independently: the
 * same floats minus the offset (exact in float), added to a second scene.
 * Uses src/internal.h (static library only). */
#include "check_util.h"
#include "internal.h"

static unsigned char block2[TEST_BLOCK_BYTES];

static rt_scene *scene_in(void *mem)
{
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    memset(&cap, 0, sizeof cap);
    cap.materials = 8; cap.spheres = 8; cap.planes = 4; cap.triangles = 32; cap.normals = 8;
    cap.polygons = 4; cap.polygon_vertices = 64; cap.cones = 4; cap.lights = 4;
    cap.meshes = 1; cap.mesh_vertices = 4; cap.mesh_triangles = 2;
    ck_assert_int_eq(rt_scene_init(mem, TEST_BLOCK_BYTES, &cap, &s), RT_OK);
    return s;
}

/* A bit of every kind, in a box about 1 wide round c: spheres (one a
 * mirror, one glass), a triangle, an 8-vertex star polygon, a cone, a
 * plane under it all, a point and a rect light. */
static float at(float c, double x, int back)
{
    float q = (float)((double)c + x);
    return back ? q - c : q;     /* exact: Sterbenz */
}

static void build(rt_scene *s, rt_vec3 c, int back, rt_camera *cam)
{
    rt_material m = test_matte(0.7f), mirror, glass;
    rt_vec3 tri[3], star[8];
    rt_light rect;
    int i;
#define P(px_, py_, pz_) V(at(c.x, (px_), back), at(c.y, (py_), back), at(c.z, (pz_), back))
    rt_material_default(&mirror);
    mirror.reflective = V(0.6f, 0.6f, 0.6f);
    rt_material_default(&glass);
    glass.ambient = glass.diffuse = V(0.05f, 0.05f, 0.05f);
    glass.transmissive = V(0.8f, 0.8f, 0.8f);
    glass.ior = 1.5f;
    glass.flags = RT_MAT_FRESNEL;
    rt_scene_add_material(s, &m);
    rt_scene_add_material(s, &mirror);
    rt_scene_add_material(s, &glass);
    ck_assert_int_ge(rt_scene_add_sphere(s, P(-0.25, 0.1, 0), 0.15f, 1, 0), 0);
    ck_assert_int_ge(rt_scene_add_sphere(s, P(0.2, 0.12, 0.1), 0.12f, 2, 0), 0);
    ck_assert_int_ge(rt_scene_add_sphere(s, P(0.05, 0.03, -0.3), 0.03f, 0, 0), 0);
    tri[0] = P(-0.4, 0, -0.4); tri[1] = P(0.1, 0, -0.45); tri[2] = P(-0.1, 0.35, -0.42);
    ck_assert_int_ge(rt_scene_add_triangle(s, tri, NULL, 0), 0);
    for (i = 0; i < 8; i++) {
        double a = i * 3.14159265358979 / 4;
        star[i] = P(0.3 + 0.12 * cos(a), 0.25 + 0.12 * sin(a), -0.35);
    }
    ck_assert_int_ge(rt_scene_add_polygon(s, star, 8, 0), 0);
    ck_assert_int_ge(rt_scene_add_cone(s, P(-0.1, 0, 0.25), 0.06f, P(-0.05, 0.3, 0.25), 0.02f, 0, 0), 0);
    ck_assert_int_ge(rt_scene_add_plane(s, P(0, -0.0625, 0), V(0, 1, 0), 0), 0);
    {
        /* a mirror quad as an indexed mesh, standing behind the rest */
        static const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
        rt_vec3 q[4];
        float pos[12];
        q[0] = P(-0.5, 0, -0.6); q[1] = P(0.5, 0, -0.62); q[2] = P(0.5, 0.5, -0.6); q[3] = P(-0.5, 0.5, -0.58);
        for (i = 0; i < 4; i++) { pos[3 * i] = q[i].x; pos[3 * i + 1] = q[i].y; pos[3 * i + 2] = q[i].z; }
        ck_assert_int_ge(rt_scene_add_mesh(s, pos, 4, NULL, NULL, idx, 2, 1, NULL, NULL), 0);
    }
    ck_assert_int_ge(rt_scene_add_point_light(s, P(1, 2, 1.5), V(0.8f, 0.8f, 0.8f), RT_FALLOFF_NONE), 0);
    memset(&rect, 0, sizeof rect);
    rect.kind = RT_LIGHT_RECT;
    rect.color = V(2, 2, 2);
    rect.position = P(-0.5, 1.5, -0.25);
    rect.u = V(0.25f, 0, 0); rect.v = V(0, 0, 0.25f);
    rect.falloff = RT_FALLOFF_NONE;
    rect.samples = 2;
    ck_assert_int_ge(rt_scene_add_light(s, &rect), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    memset(cam, 0, sizeof *cam);
    cam->from = P(0.3, 0.6, 1.5); cam->at = P(0, 0.1, 0); cam->up = V(0, 1, 0); cam->fov = 45; cam->hither = 0;
#undef P
}

static void render(const rt_scene *s, const rt_camera *cam, float *px, int w, int h)
{
    rt_settings st;
    rt_image img;
    rt_settings_default(&st);
    img.width = w; img.height = h; img.pixels = px;
    ck_assert_int_eq(rt_render(s, cam, &st, &img, NULL), RT_OK);
}

START_TEST(far_scene_renders_as_at_the_origin)
{
    enum { W = 80, H = 60 };
    static float a[W * H * 3], b[W * H * 3];
    static const float far[3] = {1024, 4096, -65536};
    int k;
    for (k = 0; k < 3; k++) {
        rt_scene *s0 = scene_in(test_block), *s1 = scene_in(block2);
        rt_camera c0, c1;
        rt_vec3 o = V(far[k], k == 1 ? 0 : far[k] / 2, -far[k]);
        int i, differ = 0;
        /* the reference: the far scene's floats, moved back exactly */
        build(s0, o, 1, &c0);
        build(s1, o, 0, &c1);
        ck_assert_int_eq(s0->recentred, 0);
        ck_assert_int_eq(s1->recentred, 1);
        render(s0, &c0, a, W, H);
        render(s1, &c1, b, W, H);
        for (i = 0; i < W * H * 3; i++) differ += a[i] != b[i];
        ck_assert_msg(differ == 0, "moved by (%g, %g, %g): %d channels differ", o.x, o.y, o.z, differ);
    }
}
END_TEST

/* Queries take and give world coordinates. */
START_TEST(queries_answer_in_world_coordinates)
{
    rt_scene *s0 = scene_in(test_block), *s1 = scene_in(block2);
    rt_camera c0, c1;
    rt_vec3 o = V(8192, -16384, 4096);
    int x, y, hits = 0;
    build(s0, o, 1, &c0);
    build(s1, o, 0, &c1);
    ck_assert_int_eq(s1->recentred, 1);
    for (y = 0; y < 30; y++)
        for (x = 0; x < 40; x++) {
            rt_hit h0, h1;
            rt_ray r0, r1;
            rt_status e0, e1;
            rt_camera_ray(&c0, 40, 30, x + 0.5f, y + 0.5f, &r0, NULL);
            rt_camera_ray(&c1, 40, 30, x + 0.5f, y + 0.5f, &r1, NULL);
            e0 = rt_intersect(s0, &r0, 0, INFINITY, &h0);
            e1 = rt_intersect(s1, &r1, 0, INFINITY, &h1);
            ck_assert_int_eq(e0, e1);
            ck_assert_int_eq(rt_occluded(s0, &r0, 0, INFINITY), rt_occluded(s1, &r1, 0, INFINITY));
            if (e0 != RT_HIT) continue;
            hits++;
            ck_assert_int_eq(h0.object, h1.object);
            ck_assert_float_eq(h0.t, h1.t);
            /* the world point: the local one moved out (one rounding) */
            ck_assert_float_eq(h1.point.x, h0.point.x + o.x);
            ck_assert_float_eq(h1.point.y, h0.point.y + o.y);
            ck_assert_float_eq(h1.point.z, h0.point.z + o.z);
            ck_assert_float_eq(h0.normal.x, h1.normal.x);
        }
    ck_assert_int_gt(hits, 600);
}
END_TEST

/* Updates after commit take world coordinates too: moving a sphere (and
 * refitting, or rebuilding) gives the image of the reference moved the
 * same way. */
START_TEST(updates_take_world_coordinates)
{
    enum { W = 64, H = 48 };
    static float a[W * H * 3], b[W * H * 3];
    rt_scene *s0 = scene_in(test_block), *s1 = scene_in(block2);
    rt_camera c0, c1;
    rt_vec3 o = V(2048, 1024, -4096);
    int i, pass, differ;
    build(s0, o, 1, &c0);
    build(s1, o, 0, &c1);
    ck_assert_int_eq(s1->recentred, 1);
    for (pass = 0; pass < 2; pass++) {
        ck_assert_int_eq(rt_scene_update_sphere(s0, 0, V(at(o.x, 0.1, 1), at(o.y, 0.2, 1), at(o.z, 0.05, 1)), 0.1f),
                         RT_OK);
        ck_assert_int_eq(rt_scene_update_sphere(s1, 0, V(at(o.x, 0.1, 0), at(o.y, 0.2, 0), at(o.z, 0.05, 0)), 0.1f),
                         RT_OK);
        if (pass) { ck_assert_int_eq(rt_scene_commit(s0), RT_OK); ck_assert_int_eq(rt_scene_commit(s1), RT_OK); }
        else { ck_assert_int_eq(rt_scene_refit(s0), RT_OK); ck_assert_int_eq(rt_scene_refit(s1), RT_OK); }
        render(s0, &c0, a, W, H);
        render(s1, &c1, b, W, H);
        for (differ = 0, i = 0; i < W * H * 3; i++) differ += a[i] != b[i];
        ck_assert_msg(differ == 0, "after %s: %d channels differ", pass ? "commit" : "refit", differ);
    }
}
END_TEST

/* Within 4 extents of the origin nothing moves, on any axis; an axis near
 * 0 stays where another is moved. */
START_TEST(near_scenes_stay)
{
    rt_scene *s = scene_in(test_block);
    rt_camera c = {0};
    build(s, V(3, -2, 3.5f), 0, &c);
    ck_assert_int_eq(s->recentred, 0);
    ck_assert_float_eq(sphere_get(s, 0).c.x, at(3, -0.25, 0));
    s = scene_in(block2);
    build(s, V(100, 0.25f, -1), 0, &c);
    ck_assert_int_eq(s->recentred, 1);
    ck_assert_float_eq(s->origin.y, 0);
    ck_assert_float_eq(s->origin.z, 0);
    ck_assert_float_eq(sphere_get(s, 0).c.y, at(0.25f, 0.1, 0));
    ck_assert_float_eq(sphere_get(s, 0).c.x, at(100, -0.25, 0) - s->origin.x);
}
END_TEST

static Suite *recentre_suite(void)
{
    Suite *s = suite_create("recentre");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, far_scene_renders_as_at_the_origin);
    tcase_add_test(tc, queries_answer_in_world_coordinates);
    tcase_add_test(tc, updates_take_world_coordinates);
    tcase_add_test(tc, near_scenes_stay);
    tcase_set_timeout(tc, 60);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(recentre_suite)
