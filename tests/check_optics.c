/* check_optics.c -- reflection, Snell refraction, total internal
 * reflection and Fresnel, each against its textbook formula. */
#include "check_util.h"
#include "internal.h"

static double frand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return (double)((*s >> 8) & 0xffffff) / 16777216.0;
}

/* Reflection: angle in = angle out, in the plane of i and n, unit length. */
START_TEST(reflect_keeps_angle_and_plane)
{
    unsigned seed = 7;
    int k;
    for (k = 0; k < 1000; k++) {
        rt_vec3 n = v_norm(v3((float)frand(&seed) - 0.5f, (float)frand(&seed) - 0.5f, (float)frand(&seed) - 0.5f));
        rt_vec3 i = v_norm(v3((float)frand(&seed) - 0.5f, (float)frand(&seed) - 0.5f, (float)frand(&seed) - 0.5f));
        rt_vec3 r = rti_optics_reflect(i, n);
        ck_assert_double_eq_tol(v_dot(r, n), -v_dot(i, n), 1e-5);
        ck_assert_double_eq_tol(v_len(r), 1.0, 1e-5);
        ck_assert_double_eq_tol(v_dot(v_cross(i, n), r), 0.0, 1e-5); /* coplanar */
    }
}
END_TEST

/* Snell: n1 sin(ti) = n2 sin(tt) for random angles and index pairs. */
START_TEST(refract_obeys_snell)
{
    unsigned seed = 11;
    int k;
    for (k = 0; k < 2000; k++) {
        double ti = frand(&seed) * 1.5, n1 = 1.0 + frand(&seed), n2 = 1.0 + frand(&seed);
        rt_vec3 n = v3(0, 0, 1), i = v3((float)sin(ti), 0, (float)-cos(ti)), t;
        double s2 = (n1 / n2) * sin(ti);
        int ok = rti_optics_refract(i, n, (float)(n1 / n2), &t);
        if (s2 < 0.999) {
            ck_assert_int_eq(ok, 1);
            ck_assert_double_eq_tol(n1 * sin(ti), n2 * sqrt(t.x * t.x + t.y * t.y), 2e-5);
            ck_assert(t.z < 0);                 /* continues through */
            ck_assert(t.x >= 0);                /* same side of the normal plane */
        } else if (s2 > 1.001) {
            ck_assert_int_eq(ok, 0);
        }
    }
}
END_TEST

/* TIR exactly beyond the critical angle asin(n2/n1). */
START_TEST(total_internal_reflection_at_critical_angle)
{
    double n1 = 1.5, n2 = 1.0, tc = asin(n2 / n1);
    rt_vec3 n = v3(0, 0, 1), t;
    rt_vec3 below = v3((float)sin(tc - 1e-3), 0, (float)-cos(tc - 1e-3));
    rt_vec3 above = v3((float)sin(tc + 1e-3), 0, (float)-cos(tc + 1e-3));
    ck_assert_int_eq(rti_optics_refract(below, n, (float)(n1 / n2), &t), 1);
    ck_assert_int_eq(rti_optics_refract(above, n, (float)(n1 / n2), &t), 0);
    ck_assert_double_eq_tol(rti_optics_fresnel_exact((float)cos(tc + 1e-3), 1.5f, 1.0f), 1.0, 1e-6);
    ck_assert_double_eq_tol(rti_optics_schlick((float)cos(tc + 1e-3), 1.5f, 1.0f), 1.0, 1e-6);
}
END_TEST

/* The exact Fresnel equations at known points: normal incidence R0, and
 * Brewster's angle where Rp = 0 so R = Rs/2. */
START_TEST(exact_fresnel_known_values)
{
    double n1 = 1.0, n2 = 1.5, r0 = pow((n1 - n2) / (n1 + n2), 2), tb = atan(n2 / n1);
    double ct = sqrt(1 - pow(n1 / n2 * sin(tb), 2));
    double rs = pow((n1 * cos(tb) - n2 * ct) / (n1 * cos(tb) + n2 * ct), 2);
    ck_assert_double_eq_tol(rti_optics_fresnel_exact(1.0f, 1.0f, 1.5f), r0, 1e-7);
    ck_assert_double_eq_tol(rti_optics_fresnel_exact((float)cos(tb), 1.0f, 1.5f), rs / 2, 1e-6);
    ck_assert_double_eq_tol(rti_optics_fresnel_exact(0.0f, 1.0f, 1.5f), 1.0, 1e-6);
}
END_TEST

/* Schlick equals exact at 0 degrees, stays within its known error for
 * glass (under 0.05 entering, using the rarer-side cosine when leaving),
 * and differs most near grazing incidence. */
START_TEST(schlick_against_exact)
{
    int k, worst_k = 0, dir;
    for (dir = 0; dir < 2; dir++) {
        float n1 = dir ? 1.5f : 1.0f, n2 = dir ? 1.0f : 1.5f;
        double worst = 0;
        ck_assert_double_eq_tol(rti_optics_schlick(1.0f, n1, n2), rti_optics_fresnel_exact(1.0f, n1, n2), 1e-7);
        for (k = 0; k <= 1000; k++) {
            float c = (float)k / 1000.0f;
            double d = fabs(rti_optics_schlick(c, n1, n2) - rti_optics_fresnel_exact(c, n1, n2));
            if (d > worst) { worst = d; worst_k = k; }
        }
        ck_assert_double_lt(worst, 0.05);
        if (!dir) ck_assert_int_lt(worst_k, 300); /* cos < 0.3: near grazing */
    }
    /* The misprinted (1 - cos^2)^5 form is visibly different: make sure
     * ours is not it. */
    {
        float c = 0.5f, r0 = 0.04f;
        double wrong = r0 + (1 - r0) * pow(1 - c * c, 5);
        ck_assert_double_gt(fabs(rti_optics_schlick(c, 1.0f, 1.5f) - wrong), 0.1);
    }
}
END_TEST

/* Equal indices are no boundary: both Fresnel forms give R = 0 at every
 * angle (Schlick's formula alone gives (1 - cos)^5). */
START_TEST(no_reflection_without_index_change)
{
    int k;
    for (k = 0; k <= 1000; k++) {
        float c = (float)k / 1000.0f;
        ck_assert_float_eq(rti_optics_schlick(c, 1.0f, 1.0f), 0.0f);
        ck_assert_float_eq(rti_optics_fresnel_exact(c, 1.0f, 1.0f), 0.0f);
        ck_assert_float_eq(rti_optics_schlick(c, 1.7f, 1.7f), 0.0f);
        ck_assert_float_eq(rti_optics_fresnel_exact(c, 1.7f, 1.7f), 0.0f);
    }
}
END_TEST

/* A clear ior-1 sphere (kt 1, Fresnel split, no kd/ks/ka) in front of a
 * lit floor and a coloured background must be invisible: the render
 * equals the same scene without it, in both Fresnel modes.  The
 * tolerance allows for the rounding of the refracted direction (Snell
 * at eta 1 gives the incident direction to a few ULPs); the rim
 * Schlick drew was up to 0.635. */
static void render_glass(int with_sphere, int fresnel, float *px, int w, int h)
{
    rt_scene *s = test_scene(8);
    rt_material floor = test_matte(0.7f), glass;
    rt_camera cam = {0};
    rt_settings st;
    rt_image img;
    img.width = w; img.height = h; img.pixels = px;
    rt_material_default(&glass);
    glass.ambient = glass.diffuse = V(0, 0, 0);
    glass.transmissive = V(1, 1, 1);
    glass.ior = 1.0f;
    glass.flags = RT_MAT_FRESNEL;
    ck_assert_int_eq(rt_scene_add_material(s, &floor), 0);
    ck_assert_int_eq(rt_scene_add_material(s, &glass), 1);
    rt_scene_add_plane(s, V(0, -1, 0), V(0, 1, 0), 0);
    if (with_sphere) rt_scene_add_sphere(s, V(0, 0, 0), 1.0f, 1, 0);
    rt_scene_add_point_light(s, V(2, 5, 4), V(1, 1, 1), RT_FALLOFF_NONE);
    rt_scene_set_background(s, V(0.2f, 0.4f, 0.9f));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam.from = V(0, 0.5f, 5); cam.at = V(0, -0.2f, 0); cam.up = V(0, 1, 0); cam.fov = 40; cam.hither = 0;
    rt_settings_default(&st);
    st.fresnel = fresnel;
    st.max_depth = 8;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
}

START_TEST(ior_one_sphere_is_invisible)
{
    enum { W = 96, H = 72 };
    static float with[W * H * 3], without[W * H * 3];
    int mode, i;
    for (mode = 0; mode < 2; mode++) {
        int fresnel = mode ? RT_FRESNEL_EXACT : RT_FRESNEL_SCHLICK;
        double worst = 0;
        render_glass(1, fresnel, with, W, H);
        render_glass(0, fresnel, without, W, H);
        for (i = 0; i < W * H * 3; i++) {
            double d = fabs(with[i] - without[i]);
            if (d > worst) worst = d;
        }
        ck_assert_msg(worst < 1e-4, "fresnel mode %d: largest channel difference %g", fresnel, worst);
    }
}
END_TEST

static Suite *optics_suite(void)
{
    Suite *s = suite_create("optics");
    TCase *t = tcase_create("optics");
    tcase_add_test(t, reflect_keeps_angle_and_plane);
    tcase_add_test(t, refract_obeys_snell);
    tcase_add_test(t, total_internal_reflection_at_critical_angle);
    tcase_add_test(t, exact_fresnel_known_values);
    tcase_add_test(t, schlick_against_exact);
    tcase_add_test(t, no_reflection_without_index_change);
    tcase_add_test(t, ior_one_sphere_is_invisible);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(optics_suite)
