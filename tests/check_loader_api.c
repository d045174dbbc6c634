/* check_loader_api.c -- the public calls a loader needs beyond the adds
 * (rt_polygon_capacity, rt_scene_polygon_buffer, rt_scene_add_triangle_to,
 * rt_scene_savepoint / rt_scene_rollback, rt_scene_set_error), each
 * checked against what the scene itself then does. */
#include "check_util.h"

static const rt_material mat = {{0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}, {0, 0, 0}, 1, {0, 0, 0}, {0, 0, 0}, 1, {0, 0, 0}, 0, 0, 0};

/* What an add took of the capacity: counts after minus counts before. */
static rt_capacity taken(const rt_capacity *a, const rt_capacity *b)
{
    rt_capacity d = {0};
    d.materials = b->materials - a->materials;
    d.spheres = b->spheres - a->spheres;
    d.planes = b->planes - a->planes;
    d.triangles = b->triangles - a->triangles;
    d.normals = b->normals - a->normals;
    d.polygons = b->polygons - a->polygons;
    d.polygon_vertices = b->polygon_vertices - a->polygon_vertices;
    d.cones = b->cones - a->cones;
    d.lights = b->lights - a->lights;
    d.textures = b->textures - a->textures;
    return d;
}

/* n points on a circle of radius 1 in z = 0, going round `turns` times. */
static void ring(rt_vec3 *v, int n, int turns)
{
    int i;
    for (i = 0; i < n; i++) {
        double a = 2 * PI * turns * i / n;
        v[i] = V((float)cos(a), (float)sin(a), 0);
    }
}

/* Each of rt_scene_add_polygon's ways (star, fan of a polygon winding
 * twice, ear clipping, kept whole): rt_polygon_capacity says exactly what
 * the add then takes, and the NULL bound holds. */
START_TEST(polygon_capacity_is_what_add_takes)
{
    rt_vec3 star[12], twice[14], ell[6], bow[7];
    const rt_vec3 *polys[4];
    int ns[4] = {12, 14, 6, 7}, k;
    int32_t m;
    rt_scene *s = test_scene(64);
    ring(star, 12, 1);
    ring(twice, 14, 3);  /* 14 and 3 coprime: one closed path, three turns */
    ell[0] = V(0, 0, 0); ell[1] = V(2, 0, 0); ell[2] = V(2, 1, 0);
    ell[3] = V(1, 1, 0); ell[4] = V(1, 2, 0); ell[5] = V(0, 2, 0);
    ring(bow, 7, 3);     /* a {7/3} star polygon: self-crossing, no ear */
    polys[0] = star; polys[1] = twice; polys[2] = ell; polys[3] = bow;
    m = rt_scene_add_material(s, &mat);
    ck_assert_int_ge(m, 0);
    for (k = 0; k < 4; k++) {
        rt_capacity before, after, want, bound, got;
        memset(&want, 0, sizeof want);
        memset(&bound, 0, sizeof bound);
        ck_assert_int_eq(rt_polygon_capacity(polys[k], ns[k], &want), RT_OK);
        ck_assert_int_eq(rt_polygon_capacity(NULL, ns[k], &bound), RT_OK);
        ck_assert_int_eq(rt_scene_counts(s, &before, NULL), RT_OK);
        ck_assert_int_ge(rt_scene_add_polygon(s, polys[k], ns[k], m), 0);
        ck_assert_int_eq(rt_scene_counts(s, &after, NULL), RT_OK);
        got = taken(&before, &after);
        ck_assert_mem_eq(&got, &want, sizeof got);
        ck_assert_uint_le(want.triangles, bound.triangles);
        ck_assert_uint_le(want.polygons, bound.polygons);
        ck_assert_uint_le(want.polygon_vertices, bound.polygon_vertices);
    }
    /* The four took four different ways. */
    {
        rt_capacity c[4];
        for (k = 0; k < 4; k++) {
            memset(&c[k], 0, sizeof c[k]);
            rt_polygon_capacity(polys[k], ns[k], &c[k]);
        }
        ck_assert_uint_eq(c[0].polygons, 1);
        ck_assert_uint_eq(c[0].polygon_vertices, 2 * 12 + 1);
        ck_assert_uint_eq(c[1].triangles, 14);
        ck_assert_uint_eq(c[2].triangles, 4);
        ck_assert_uint_eq(c[3].polygons, 1);
        ck_assert_uint_eq(c[3].polygon_vertices, 7);
    }
}
END_TEST

START_TEST(polygon_capacity_refuses_what_add_refuses)
{
    rt_vec3 line[4];
    rt_capacity c, zero;
    int i;
    for (i = 0; i < 4; i++) line[i] = V((float)i, 2.0f * (float)i, 0);
    memset(&c, 0, sizeof c);
    zero = c;
    ck_assert_int_eq(rt_polygon_capacity(line, 4, &c), RT_ERR_DEGENERATE);
    ck_assert_int_eq(rt_polygon_capacity(line, 2, &c), RT_ERR_INVALID_ARG);
    line[1].x = NAN;
    ck_assert_int_eq(rt_polygon_capacity(line, 4, &c), RT_ERR_INVALID_ARG);
    ck_assert_mem_eq(&c, &zero, sizeof c);
}
END_TEST

/* A scene sized by nothing but rt_polygon_capacity holds the polygon. */
START_TEST(polygon_capacity_sizes_a_scene)
{
    rt_vec3 v[40];
    rt_capacity cap = {0};
    rt_scene *s;
    ring(v, 40, 1);
    memset(&cap, 0, sizeof cap);
    cap.materials = 1;
    ck_assert_int_eq(rt_polygon_capacity(v, 40, &cap), RT_OK);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    ck_assert_int_ge(rt_scene_add_material(s, &mat), 0);
    ck_assert_int_eq(rt_scene_add_polygon(s, v, 40, 0), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
}
END_TEST

START_TEST(polygon_buffer_is_free_room)
{
    rt_scene *s = test_scene(4);   /* 32 polygon vertices */
    rt_vec3 *b;
    int32_t m = rt_scene_add_material(s, &mat);
    ck_assert_ptr_null(rt_scene_polygon_buffer(s, 33));
    ck_assert_ptr_nonnull(strstr(rt_scene_last_error(s), "polygon vertices"));
    b = rt_scene_polygon_buffer(s, 12);
    ck_assert_ptr_nonnull(b);
    ring(b, 12, 1);
    ck_assert_int_eq(rt_scene_add_polygon(s, b, 12, m), 0);   /* a star: 25 of the 32 */
    ck_assert_ptr_null(rt_scene_polygon_buffer(s, 8));
    ck_assert_ptr_nonnull(rt_scene_polygon_buffer(s, 7));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_ptr_null(rt_scene_polygon_buffer(s, 1));
}
END_TEST

START_TEST(triangle_to_joins_the_last_object)
{
    rt_scene *s = test_scene(8);
    rt_vec3 a[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, b[3] = {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    rt_capacity before, after;
    rt_hit hit;
    rt_ray ray;
    int32_t m = rt_scene_add_material(s, &mat), t0, t1;
    t0 = rt_scene_add_triangle(s, a, NULL, m);
    t1 = rt_scene_add_triangle(s, a, NULL, m);
    ck_assert_int_eq(t1, t0 + 1);
    /* Not the last object: refused, nothing changes. */
    rt_scene_counts(s, &before, NULL);
    ck_assert_int_eq(rt_scene_add_triangle_to(s, t0, b, NULL, m), RT_ERR_BAD_ID);
    rt_scene_counts(s, &after, NULL);
    ck_assert_mem_eq(&before, &after, sizeof before);
    ck_assert_int_eq(rt_scene_add_triangle_to(s, t1, b, NULL, m), t1);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(5, 5, 5), 1, m, 0), t1 + 1);  /* no id was used up */
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    /* A ray through the second triangle reports the object it joined. */
    memset(&ray, 0, sizeof ray);
    ray.origin = V(0.8f, 0.8f, 1);
    ray.dir = V(0, 0, -1);
    ck_assert_int_ge(rt_intersect(s, &ray, 0, INFINITY, &hit), 0);
    ck_assert_int_eq(hit.object, t1);
}
END_TEST

START_TEST(rollback_returns_to_the_savepoint)
{
    rt_scene *s = test_scene(8);
    rt_capacity at_mark, now;
    rt_vec3 v[6];
    int32_t m = rt_scene_add_material(s, &mat), id;
    ck_assert_int_eq(rt_scene_rollback(s), RT_ERR_INVALID_ARG);   /* no savepoint yet */
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, m, 0), 0);
    ck_assert_int_eq(rt_scene_savepoint(s), RT_OK);
    rt_scene_counts(s, &at_mark, NULL);
    ring(v, 6, 1);
    ck_assert_int_ge(rt_scene_add_material(s, &mat), 0);
    ck_assert_int_ge(rt_scene_add_polygon(s, v, 6, m), 0);
    ck_assert_int_ge(rt_scene_add_point_light(s, V(0, 9, 0), V(1, 1, 1), RT_FALLOFF_NONE), 0);
    ck_assert_int_eq(rt_scene_set_background(s, V(1, 0, 0)), RT_OK);
    rt_scene_set_error(s, RT_ERR_PARSE, "x.nff:3: kept");
    ck_assert_int_eq(rt_scene_rollback(s), RT_OK);
    rt_scene_counts(s, &now, NULL);
    ck_assert_mem_eq(&now, &at_mark, sizeof now);
    ck_assert_str_eq(rt_scene_last_error(s), "x.nff:3: kept");
    id = rt_scene_add_sphere(s, V(3, 0, 0), 1, m, 0);
    ck_assert_int_eq(id, 1);                    /* the ids after the mark are free again */
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_int_eq(rt_scene_savepoint(s), RT_ERR_COMMITTED);
    ck_assert_int_eq(rt_scene_rollback(s), RT_ERR_COMMITTED);
}
END_TEST

/* The background comes back too: a ray that misses shows it. */
START_TEST(rollback_restores_the_background)
{
    rt_scene *s = test_scene(2);
    rt_camera cam = {0};
    rt_settings st;
    float px[3 * 4];
    rt_image img;
    ck_assert_int_eq(rt_scene_set_background(s, V(0, 0.5f, 0)), RT_OK);
    ck_assert_int_eq(rt_scene_savepoint(s), RT_OK);
    ck_assert_int_eq(rt_scene_set_background(s, V(1, 0, 0)), RT_OK);
    ck_assert_int_eq(rt_scene_rollback(s), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    memset(&cam, 0, sizeof cam);
    cam.at = V(0, 0, -1); cam.up = V(0, 1, 0); cam.fov = 45;
    rt_settings_default(&st);
    memset(&img, 0, sizeof img);
    img.width = 2; img.height = 2; img.pixels = px;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    ck_assert_float_eq(px[0], 0.0f);
    ck_assert_float_eq(px[1], 0.5f);
}
END_TEST

START_TEST(set_error_is_the_last_error)
{
    rt_scene *s = test_scene(1);
    ck_assert_int_eq(rt_scene_set_error(s, RT_ERR_PARSE, "a.nff:7: 's' expects 4 numbers"), RT_ERR_PARSE);
    ck_assert_str_eq(rt_scene_last_error(s), "a.nff:7: 's' expects 4 numbers");
    ck_assert_int_eq(rt_scene_set_error(NULL, RT_ERR_PARSE, "x"), RT_ERR_PARSE);
}
END_TEST

/* The names the CLI prints: one per kind, and nothing past them. */
START_TEST(kind_names)
{
    ck_assert_str_eq(rt_kind_name(RT_KIND_SPHERE), "sphere");
    ck_assert_str_eq(rt_kind_name(RT_KIND_PLANE), "plane");
    ck_assert_str_eq(rt_kind_name(RT_KIND_TRIANGLE), "triangle");
    ck_assert_str_eq(rt_kind_name(RT_KIND_POLYGON), "polygon");
    ck_assert_str_eq(rt_kind_name(RT_KIND_CONE), "cone");
    ck_assert_str_eq(rt_kind_name(RT_KIND_MESH), "mesh");
    ck_assert_ptr_null(rt_kind_name(RT_KIND_COUNT));
    ck_assert_ptr_null(rt_kind_name(-1));
}
END_TEST

static Suite *loader_api_suite(void)
{
    Suite *s = suite_create("loader_api");
    TCase *t = tcase_create("loader_api");
    tcase_add_test(t, polygon_capacity_is_what_add_takes);
    tcase_add_test(t, polygon_capacity_refuses_what_add_refuses);
    tcase_add_test(t, polygon_capacity_sizes_a_scene);
    tcase_add_test(t, polygon_buffer_is_free_room);
    tcase_add_test(t, triangle_to_joins_the_last_object);
    tcase_add_test(t, rollback_returns_to_the_savepoint);
    tcase_add_test(t, rollback_restores_the_background);
    tcase_add_test(t, set_error_is_the_last_error);
    tcase_add_test(t, kind_names);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(loader_api_suite)
