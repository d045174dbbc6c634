/* check_queries.c -- rt_intersect, rt_occluded and rt_pick against
 * analytic roots (spheres, planes, triangles), from outside and inside. */
#include "check_util.h"


static double frand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return (double)((*s >> 8) & 0xffffff) / 16777216.0;
}

/* Random rays against a sphere: t from the quadratic in double. */
START_TEST(sphere_hits_match_quadratic)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    unsigned seed = 3;
    int k, hits = 0, inside = 0;
    rt_scene_add_material(s, &m);
    rt_scene_add_sphere(s, V(0.5f, -0.25f, 2.0f), 1.5f, 0, 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    for (k = 0; k < 5000; k++) {
        rt_ray r;
        rt_hit h;
        double o[3], d[3], f[3], a = 0, b = 0, c = 0, disc, t;
        int i, got;
        for (i = 0; i < 3; i++) { o[i] = (frand(&seed) - 0.5) * 8; d[i] = frand(&seed) - 0.5; }
        r.origin = V((float)o[0], (float)o[1], (float)o[2]);
        r.dir = V((float)d[0], (float)d[1], (float)d[2]);
        /* Use the float values the library sees. */
        o[0] = r.origin.x; o[1] = r.origin.y; o[2] = r.origin.z;
        d[0] = r.dir.x; d[1] = r.dir.y; d[2] = r.dir.z;
        f[0] = o[0] - 0.5; f[1] = o[1] + 0.25; f[2] = o[2] - 2.0;
        for (i = 0; i < 3; i++) { a += d[i] * d[i]; b += f[i] * d[i]; c += f[i] * f[i]; }
        c -= 1.5 * 1.5;
        disc = b * b - a * c;
        got = rt_intersect(s, &r, 0, INFINITY, &h);
        if (fabs(disc) < 1e-3 * a) continue; /* grazing: either answer is right */
        if (disc < 0) { ck_assert_int_eq(got, RT_MISS); continue; }
        t = (-b - sqrt(disc)) / a;
        if (t <= 0) t = (-b + sqrt(disc)) / a;
        if (t <= 0) { ck_assert_int_eq(got, RT_MISS); continue; }
        ck_assert_int_eq(got, RT_HIT);
        ck_assert_double_eq_tol(h.t, t, 1e-4 * (1 + t));
        ck_assert_int_eq(h.object, 0);
        ck_assert_int_eq(h.kind, RT_KIND_SPHERE);
        /* The returned normal faces the ray and is radial. */
        ck_assert_double_le(h.normal.x * r.dir.x + h.normal.y * r.dir.y + h.normal.z * r.dir.z, 0);
        ck_assert_int_eq(h.inside, c < 0);
        hits++;
        inside += c < 0;
    }
    ck_assert_int_gt(hits, 300);
    ck_assert_int_gt(inside, 50);
}
END_TEST

START_TEST(plane_hit_is_distance_over_cosine)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    rt_ray r;
    rt_hit h;
    rt_scene_add_material(s, &m);
    rt_scene_add_plane(s, V(0, -2, 0), V(0, 3, 0), 0);
    rt_scene_commit(s);
    r.origin = V(1, 5, 1);
    r.dir = V(0.6f, -0.8f, 0);
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_HIT);
    ck_assert_double_eq_tol(h.t, 7.0 / 0.8, 1e-5);
    ck_assert_double_eq_tol(h.point.y, -2, 1e-5);
    ck_assert_double_eq_tol(h.normal.y, 1, 1e-6);
    /* From below the normal flips to face the ray. */
    r.origin = V(0, -9, 0); r.dir = V(0, 1, 0);
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_HIT);
    ck_assert_double_eq_tol(h.normal.y, -1, 1e-6);
    ck_assert_int_eq(h.inside, 1);
    /* Parallel rays and tMax before the plane miss. */
    r.dir = V(1, 0, 0);
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_MISS);
    ck_assert_int_eq(h.object, -1);
    r.dir = V(0, 1, 0);
    ck_assert_int_eq(rt_intersect(s, &r, 0, 6.9f, &h), RT_MISS);
    ck_assert_int_eq(rt_occluded(s, &r, 0, 7.1f), RT_HIT);
    ck_assert_int_eq(rt_occluded(s, &r, 0, 6.9f), RT_MISS);
}
END_TEST

/* Barycentric inside test in double as the second method. */
START_TEST(triangle_hits_match_barycentric)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    rt_vec3 v[3] = {{-1, -1, 3}, {2, -0.5f, 3.5f}, {0, 2, 2.5f}};
    unsigned seed = 5;
    int k, hits = 0;
    rt_scene_add_material(s, &m);
    rt_scene_add_triangle(s, v, NULL, 0);
    rt_scene_commit(s);
    for (k = 0; k < 4000; k++) {
        rt_ray r;
        rt_hit h;
        double e1[3], e2[3], p[3], q[3], tv[3], det, u, w, t;
        double d[3], o[3], a[3];
        int got;
        r.origin = V(0, 0, 0);
        r.dir = V((float)(frand(&seed) * 1.4 - 0.5), (float)(frand(&seed) * 1.4 - 0.5), 1);
        o[0] = 0; o[1] = 0; o[2] = 0; d[0] = r.dir.x; d[1] = r.dir.y; d[2] = r.dir.z;
        a[0] = v[0].x; a[1] = v[0].y; a[2] = v[0].z;
        e1[0] = v[1].x - a[0]; e1[1] = v[1].y - a[1]; e1[2] = v[1].z - a[2];
        e2[0] = v[2].x - a[0]; e2[1] = v[2].y - a[1]; e2[2] = v[2].z - a[2];
        p[0] = d[1] * e2[2] - d[2] * e2[1]; p[1] = d[2] * e2[0] - d[0] * e2[2]; p[2] = d[0] * e2[1] - d[1] * e2[0];
        det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
        tv[0] = o[0] - a[0]; tv[1] = o[1] - a[1]; tv[2] = o[2] - a[2];
        u = (tv[0] * p[0] + tv[1] * p[1] + tv[2] * p[2]) / det;
        q[0] = tv[1] * e1[2] - tv[2] * e1[1]; q[1] = tv[2] * e1[0] - tv[0] * e1[2]; q[2] = tv[0] * e1[1] - tv[1] * e1[0];
        w = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
        t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
        got = rt_intersect(s, &r, 0, INFINITY, &h);
        if (fabs(u) < 1e-5 || fabs(w) < 1e-5 || fabs(1 - u - w) < 1e-5) continue;
        if (u > 0 && w > 0 && u + w < 1 && t > 0) {
            ck_assert_int_eq(got, RT_HIT);
            ck_assert_double_eq_tol(h.t, t, 1e-5 * t);
            hits++;
        } else ck_assert_int_eq(got, RT_MISS);
    }
    ck_assert_int_gt(hits, 500);
}
END_TEST

/* Picking returns the object under the pixel centre. */
START_TEST(pick_finds_the_object_under_the_pixel)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    rt_camera cam = {0};
    rt_hit h;
    rt_scene_add_material(s, &m);
    rt_scene_add_plane(s, V(0, -1, 0), V(0, 1, 0), 0);
    rt_scene_add_sphere(s, V(-1.5f, 0, 0), 1, 0, 0);
    rt_scene_add_sphere(s, V(1.5f, 0, 0), 1, 0, 0);
    rt_scene_commit(s);
    cam.from = V(0, 0, 10); cam.at = V(0, 0, 0); cam.up = V(0, 1, 0); cam.fov = 30; cam.hither = 0;
    /* Image x grows to the right (+x in the world for this camera). */
    ck_assert_int_eq(rt_pick(s, &cam, 101, 101, 50 - 19, 50, &h), RT_HIT);
    ck_assert_int_eq(h.object, 1);
    ck_assert_int_eq(rt_pick(s, &cam, 101, 101, 50 + 19, 50, &h), RT_HIT);
    ck_assert_int_eq(h.object, 2);
    ck_assert_int_eq(rt_pick(s, &cam, 101, 101, 50, 100, &h), RT_HIT);
    ck_assert_int_eq(h.object, 0);
    ck_assert_int_eq(rt_pick(s, &cam, 101, 101, 50, 0, &h), RT_MISS);
    ck_assert_int_eq(rt_pick(s, &cam, 101, 101, 101, 0, &h), RT_ERR_RANGE);
}
END_TEST

/* fov spans the centres of the outermost rows: the top row's centre ray
 * makes fov/2 with the view axis. */
START_TEST(camera_fov_spans_outer_pixel_centres)
{
    rt_camera cam = {0};
    rt_ray r;
    float tmin;
    cam.from = V(0, 0, 0); cam.at = V(0, 0, -1); cam.up = V(0, 1, 0.3f); cam.fov = 60; cam.hither = 2;
    ck_assert_int_eq(rt_camera_ray(&cam, 64, 32, 32.0f, 0.5f, &r, &tmin), RT_OK);
    ck_assert_double_eq_tol(atan2(r.dir.y, -r.dir.z) * 180 / PI, 30, 1e-3);
    ck_assert_double_eq_tol(tmin * -r.dir.z, 2, 1e-5); /* hither is a plane */
    ck_assert_int_eq(rt_camera_ray(&cam, 64, 32, 32.0f, 31.5f, &r, &tmin), RT_OK);
    ck_assert_double_eq_tol(atan2(r.dir.y, -r.dir.z) * 180 / PI, -30, 1e-3);
    /* Square pixels: 31 pitches to the right of centre = 30 deg * 31/31. */
    ck_assert_int_eq(rt_camera_ray(&cam, 64, 32, 63.5f, 16.0f, &r, &tmin), RT_OK);
    ck_assert_double_eq_tol(r.dir.x / -r.dir.z, tan(PI / 6) * 31.5 / 15.5, 1e-4);
    cam.up = V(0, 0, -1);
    ck_assert_int_eq(rt_camera_ray(&cam, 64, 32, 1, 1, &r, &tmin), RT_ERR_INVALID_ARG);
}
END_TEST

static Suite *queries_suite(void)
{
    Suite *s = suite_create("queries");
    TCase *t = tcase_create("queries");
    tcase_add_test(t, sphere_hits_match_quadratic);
    tcase_add_test(t, plane_hit_is_distance_over_cosine);
    tcase_add_test(t, triangle_hits_match_barycentric);
    tcase_add_test(t, pick_finds_the_object_under_the_pixel);
    tcase_add_test(t, camera_fov_spans_outer_pixel_centres);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(queries_suite)
