/* check_camera_frame.c -- wt_camera_frame, the camera of files without
 * one: every corner of the box is in view (checked two ways: projected in
 * double with the camera's own basis, and by rendering the box and finding
 * no hit on the outermost pixel rows and columns), and the frame is tight
 * (the box fills a good part of the narrower side). */
#include "check_util.h"
#include "whitted_tools.h"

/* The 12 triangles of box lo..hi. */
static void add_box(rt_scene *s, rt_vec3 lo, rt_vec3 hi, int32_t mat)
{
    static const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    rt_vec3 c[8];
    int i;
    for (i = 0; i < 8; i++) c[i] = V(i & 4 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 1 ? hi.z : lo.z);
    for (i = 0; i < 6; i++) {
        rt_vec3 a[3], b[3];
        a[0] = c[faces[i][0]]; a[1] = c[faces[i][1]]; a[2] = c[faces[i][2]];
        b[0] = c[faces[i][0]]; b[1] = c[faces[i][2]]; b[2] = c[faces[i][3]];
        ck_assert_int_ge(rt_scene_add_triangle(s, a, NULL, mat), 0);
        ck_assert_int_ge(rt_scene_add_triangle(s, b, NULL, mat), 0);
    }
}

/* Projects the corners with the camera's basis in double: all within the
 * outermost pixel centres' angles.  Returns the largest fraction of the
 * narrower half-extent a corner reaches. */
static double corners_in_view(const rt_camera *cam, rt_vec3 lo, rt_vec3 hi, int w, int h)
{
    double f[3], u[3], v[3], n, tv, th, most = 0;
    int i, k;
    f[0] = cam->at.x - (double)cam->from.x; f[1] = cam->at.y - (double)cam->from.y; f[2] = cam->at.z - (double)cam->from.z;
    n = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (k = 0; k < 3; k++) f[k] /= n;
    /* u = f x up, v = u x f (up = +Y) */
    u[0] = -f[2]; u[1] = 0; u[2] = f[0];
    n = sqrt(u[0] * u[0] + u[2] * u[2]);
    u[0] /= n; u[2] /= n;
    v[0] = u[1] * f[2] - u[2] * f[1]; v[1] = u[2] * f[0] - u[0] * f[2]; v[2] = u[0] * f[1] - u[1] * f[0];
    tv = tan(cam->fov * PI / 360);
    th = tv * (w - 1) / (h - 1);
    for (i = 0; i < 8; i++) {
        double p[3], x = 0, y = 0, z = 0;
        p[0] = (i & 4 ? hi.x : lo.x) - (double)cam->from.x;
        p[1] = (i & 2 ? hi.y : lo.y) - (double)cam->from.y;
        p[2] = (i & 1 ? hi.z : lo.z) - (double)cam->from.z;
        for (k = 0; k < 3; k++) { x += p[k] * u[k]; y += p[k] * v[k]; z += p[k] * f[k]; }
        ck_assert_msg(z > 0, "corner %d behind the eye", i);
        ck_assert_msg(fabs(x / z) < th && fabs(y / z) < tv, "corner %d out of view: %g %g of %g %g", i, x / z, y / z, th, tv);
        most = fmax(most, fmax(fabs(x / z), fabs(y / z)) / fmin(th, tv));
    }
    return most;
}

/* Renders the box's object ids through rt_pick: no hit on the outermost
 * pixel centres; returns the box's longer pixel span as a fraction of the
 * image's narrower side. */
static double rendered_span(rt_vec3 lo, rt_vec3 hi, int w, int h)
{
    rt_scene *s = test_scene(16);
    rt_material m = test_matte(0.5f);
    rt_camera cam = {0};
    rt_hit hit;
    int x, y, x0 = w, x1 = -1, y0 = h, y1 = -1;
    add_box(s, lo, hi, rt_scene_add_material(s, &m));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_int_eq(wt_camera_frame(lo, hi, w, h, &cam), 0);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            ck_assert_int_ge(rt_pick(s, &cam, w, h, x, y, &hit), 0);
            if (hit.object < 0) continue;
            ck_assert_msg(x > 0 && y > 0 && x < w - 1 && y < h - 1, "box reaches the border at pixel %d %d", x, y);
            x0 = x < x0 ? x : x0; x1 = x > x1 ? x : x1;
            y0 = y < y0 ? y : y0; y1 = y > y1 ? y : y1;
        }
    ck_assert_msg(x1 >= 0, "box %g %g %g .. %g %g %g at %dx%d: not seen at all", (double)lo.x, (double)lo.y, (double)lo.z, (double)hi.x, (double)hi.y, (double)hi.z, w, h);
    return (double)(x1 - x0 > y1 - y0 ? x1 - x0 + 1 : y1 - y0 + 1) / (w < h ? w : h);
}

START_TEST(frames_boxes_of_any_shape)
{
    static const float boxes[][6] = {
        {-1, -1, -1, 1, 1, 1},  {0, 0, 0, 10, 0.5f, 0.5f}, {-0.5f, -5, 0, 0.5f, 5, 0.7f},
        {100, 200, -300, 101, 203, -290}, {-1e-3f, -1e-3f, -1e-3f, 2e-3f, 1e-3f, 1e-3f}};
    static const int sizes[][2] = {{64, 48}, {48, 64}, {80, 20}};
    size_t b, k;
    for (b = 0; b < sizeof boxes / sizeof boxes[0]; b++)
        for (k = 0; k < 3; k++) {
            rt_vec3 lo = V(boxes[b][0], boxes[b][1], boxes[b][2]), hi = V(boxes[b][3], boxes[b][4], boxes[b][5]);
            int w = sizes[k][0], h = sizes[k][1];
            rt_camera cam = {0};
            double reach, span;
            ck_assert_int_eq(wt_camera_frame(lo, hi, w, h, &cam), 0);
            reach = corners_in_view(&cam, lo, hi, w, h);
            /* Tight: the circumscribed sphere touches the narrower side,
             * so the farthest corner is not far inside it. */
            ck_assert_msg(reach > 0.5, "box %zu at %dx%d: corners reach only %.2f of the view", b, w, h, reach);
            span = rendered_span(lo, hi, w, h);
            ck_assert_msg(span > 0.3, "box %zu at %dx%d: spans %.2f of the narrower side", b, w, h, span);
        }
}
END_TEST

START_TEST(rule_as_documented)
{
    /* A unit cube at the origin, square image: eye on the 30 deg azimuth /
     * 25 deg elevation ray at d = r / sin(20 deg), r = sqrt(3). */
    rt_camera cam = {0};
    double d = sqrt(3.0) / sin(20 * PI / 180), el = 25 * PI / 180, az = 30 * PI / 180;
    ck_assert_int_eq(wt_camera_frame(V(-1, -1, -1), V(1, 1, 1), 101, 101, &cam), 0);
    ck_assert_float_eq_tol(cam.from.x, d * cos(el) * sin(az), 1e-4);
    ck_assert_float_eq_tol(cam.from.y, d * sin(el), 1e-4);
    ck_assert_float_eq_tol(cam.from.z, d * cos(el) * cos(az), 1e-4);
    ck_assert_float_eq(cam.at.x, 0); ck_assert_float_eq(cam.at.y, 0); ck_assert_float_eq(cam.at.z, 0);
    ck_assert_float_eq(cam.up.y, 1);
    ck_assert_float_eq(cam.fov, 40);
}
END_TEST

START_TEST(bad_input_changes_nothing)
{
    rt_camera cam, before;
    memset(&cam, 0x5a, sizeof cam);
    before = cam;
    ck_assert_int_eq(wt_camera_frame(V(1, 0, 0), V(0, 1, 1), 64, 48, &cam), -1);
    ck_assert_int_eq(wt_camera_frame(V(0, 0, 0), V((float)NAN, 1, 1), 64, 48, &cam), -1);
    ck_assert_int_eq(wt_camera_frame(V(0, 0, 0), V((float)INFINITY, 1, 1), 64, 48, &cam), -1);
    ck_assert_int_eq(wt_camera_frame(V(-3e38f, 0, 0), V(3e38f, 1, 1), 64, 48, &cam), -1);
    ck_assert_int_eq(wt_camera_frame(V(0, 0, 0), V(1, 1, 1), 0, 48, &cam), -1);
    ck_assert_int_eq(wt_camera_frame(V(0, 0, 0), V(1, 1, 1), 64, 48, NULL), -1);
    ck_assert_int_eq(memcmp(&cam, &before, sizeof cam), 0);
    /* A single point is framed as a unit sphere round it. */
    ck_assert_int_eq(wt_camera_frame(V(2, 2, 2), V(2, 2, 2), 64, 48, &cam), 0);
    ck_assert_float_eq(cam.at.x, 2);
}
END_TEST

static Suite *camera_frame_suite(void)
{
    Suite *s = suite_create("camera_frame");
    TCase *t = tcase_create("frame");
    tcase_set_timeout(t, 60);
    tcase_add_test(t, frames_boxes_of_any_shape);
    tcase_add_test(t, rule_as_documented);
    tcase_add_test(t, bad_input_changes_nothing);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(camera_frame_suite)
