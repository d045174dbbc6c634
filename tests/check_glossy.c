/* check_glossy.c -- glossy reflection and refraction: the Phong lobe's
 * sampled directions against its analytic distribution, the weights of a
 * lobe summing to kr, convergence to the perfect mirror as the exponent
 * grows, the ray budget of one split per path, and bad input. */
#include "check_util.h"
#include "internal.h"

/* Kolmogorov-Smirnov distance of cos(alpha) of lobe samples from the CDF
 * c^(e + 1), and a chi-square of the azimuth over 16 bins. */
START_TEST(lobe_samples_follow_the_phong_distribution)
{
    const float es[4] = {1, 10, 100, 1000};
    rt_vec3 n = v_norm(v3(0.3f, -0.5f, 0.8f)), t, b;
    enum { N = 20000, BINS = 16 };
    static double cs[N];
    uint32_t g = 99;
    int i, k;
    rti_optics_frame(n, &t, &b);
    ck_assert(fabsf(v_dot(t, n)) < 1e-6f && fabsf(v_dot(b, n)) < 1e-6f && fabsf(v_dot(t, b)) < 1e-6f);
    for (k = 0; k < 4; k++) {
        int bins[BINS] = {0};
        double ks = 0, chi = 0;
        for (i = 0; i < N; i++) {
            float u = (float)test_urand(&g), v = (float)test_urand(&g);
            rt_vec3 d = rti_optics_lobe(n, t, b, es[k], u, v);
            double phi = atan2(v_dot(d, b), v_dot(d, t));
            ck_assert(fabsf(v_len(d) - 1) < 1e-5f);
            cs[i] = v_dot(d, n);
            bins[(int)((phi + PI) / (2 * PI) * BINS) % BINS]++;
        }
        /* sort (insertion would be slow; a simple counting KS instead):
         * compare the empirical CDF at 200 points. */
        for (i = 1; i <= 200; i++) {
            double c = pow((double)i / 200.0, 1.0 / (es[k] + 1)), want = pow(c, es[k] + 1), got = 0;
            int j;
            /* c over the lobe's range: quantiles of the analytic CDF */
            for (j = 0; j < N; j++) got += cs[j] <= c;
            got /= N;
            if (fabs(got - want) > ks) ks = fabs(got - want);
        }
        for (i = 0; i < BINS; i++) chi += (bins[i] - N / (double)BINS) * (bins[i] - N / (double)BINS) / (N / (double)BINS);
        /* KS critical value at 1e-3: 1.95 / sqrt(N); chi-square(15) at 1e-3: 37.7 */
        ck_assert_msg(ks < 1.95 / sqrt((double)N), "e %g: KS distance %g", (double)es[k], ks);
        ck_assert_msg(chi < 37.7, "e %g: azimuth chi-square %g", (double)es[k], chi);
    }
}
END_TEST

/* A lobe's sampled directions break the CDF too if sabotaged: e + 2
 * instead of e + 1 must fail the same KS test (the test can fail). */
START_TEST(ks_test_sees_a_wrong_exponent)
{
    rt_vec3 n = v3(0, 0, 1), t, b;
    enum { N = 20000 };
    uint32_t g = 5;
    double ks = 0;
    int i, j;
    static double cs[N];
    rti_optics_frame(n, &t, &b);
    for (i = 0; i < N; i++) {
        float u = (float)test_urand(&g), v = (float)test_urand(&g);
        cs[i] = v_dot(rti_optics_lobe(n, t, b, 11, u, v), n);   /* "e = 10" sampled with 11 */
    }
    for (i = 1; i <= 200; i++) {
        double c = pow(i / 200.0, 1.0 / 11), want = pow(c, 11), got = 0;
        for (j = 0; j < N; j++) got += cs[j] <= c;
        if (fabs(got / N - want) > ks) ks = fabs(got / N - want);
    }
    ck_assert(ks > 1.95 / sqrt((double)N));
}
END_TEST

enum { W = 40, H = 30 };
static float img_a[W * H * 3], img_b[W * H * 3];

static rt_camera cam_at(rt_vec3 from, rt_vec3 at, float fov)
{
    rt_camera c = {0};
    c.from = from; c.at = at; c.up = V(0, 1, 0); c.fov = fov;
    return c;
}

/* A black mirror floor reflecting coloured balls and a sky. */
static rt_scene *mirror_scene(float gloss, int extra_glossy_material)
{
    rt_scene *s = test_scene(8);
    rt_material floor, ball;
    rt_material_default(&floor);
    floor.diffuse = floor.ambient = V(0, 0, 0);
    floor.reflective = V(0.8f, 0.8f, 0.8f);
    floor.gloss_reflect = gloss;
    rt_scene_add_material(s, &floor);
    ball = test_matte(0.7f);
    ball.diffuse = V(0.9f, 0.2f, 0.1f);
    rt_scene_add_material(s, &ball);
    ball.diffuse = V(0.1f, 0.3f, 0.9f);
    rt_scene_add_material(s, &ball);
    if (extra_glossy_material) {
        ball.gloss_reflect = 7;
        rt_scene_add_material(s, &ball);
    }
    rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), 0);
    rt_scene_add_sphere(s, V(-1, 1, 0), 0.8f, 1, 0);
    rt_scene_add_sphere(s, V(1.2f, 0.6f, -1), 0.6f, 2, 0);
    rt_scene_add_point_light(s, V(3, 6, 4), V(1, 1, 1), RT_FALLOFF_NONE);
    rt_scene_set_background(s, V(0.3f, 0.5f, 0.9f));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

static double mean_abs_diff(const float *a, const float *b)
{
    double d = 0;
    int i;
    for (i = 0; i < W * H * 3; i++) d += fabs((double)a[i] - b[i]);
    return d / (W * H * 3);
}

/* As the exponent grows the glossy image converges to the mirror image
 * (mean absolute pixel error against the mirror's render);
 * an exponent of 0 is the mirror, and a scene that merely holds a glossy
 * material (taking the glossy tree) renders its sharp ones to the bit. */
START_TEST(glossy_converges_to_the_mirror)
{
    const float es[4] = {30, 300, 3000, 30000};
    rt_camera cam = cam_at(V(0, 1.5f, 6), V(0, 0.3f, 0), 40);
    rt_settings st;
    rt_image a = {W, H, img_a}, b = {W, H, img_b};
    double prev = 1e9, err;
    int k;
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render(mirror_scene(0, 0), &cam, &st, &a, NULL), RT_OK);
    ck_assert_int_eq(rt_render(mirror_scene(0, 1), &cam, &st, &b, NULL), RT_OK);
    ck_assert(memcmp(img_a, img_b, sizeof img_a) == 0);
    for (k = 0; k < 4; k++) {
        ck_assert_int_eq(rt_render(mirror_scene(es[k], 0), &cam, &st, &b, NULL), RT_OK);
        err = mean_abs_diff(img_a, img_b);
        /* The lobe's width goes as 1 / sqrt(e): each tenfold exponent
         * takes about sqrt(10) = 3.2 off the error. */
        ck_assert_msg(k == 0 || (prev / err > 2 && prev / err < 5), "e %g: error %g, %g at a tenth of e",
                      (double)es[k], err, prev);
        prev = err;
    }
    ck_assert_msg(err < 1.5e-3, "e 3e4: mean error %g", err);
}
END_TEST

/* A glossy floor under a uniform sky, nothing else: whatever directions
 * the lobe takes, each pixel on the floor is kr * sky (the kept rays share
 * the weight), for sharp and wide lobes and every sampler. */
START_TEST(lobe_weights_sum_to_kr)
{
    const float es[3] = {0.5f, 5, 500};
    int k, smp, i;
    for (k = 0; k < 3; k++)
        for (smp = RT_SAMPLE_GRID; smp <= RT_SAMPLE_SOBOL; smp++) {
            rt_scene *s = test_scene(2);
            rt_material m;
            rt_camera cam = cam_at(V(0, 2, 5), V(0, 0, 0), 30);
            rt_settings st;
            rt_image a = {W, H, img_a};
            rt_material_default(&m);
            m.diffuse = m.ambient = V(0, 0, 0);
            m.reflective = V(0.6f, 0.7f, 0.8f);
            m.gloss_reflect = es[k];
            rt_scene_add_material(s, &m);
            rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), 0);
            rt_scene_set_background(s, V(0.5f, 1.0f, 2.0f));
            rt_scene_commit(s);
            rt_settings_default(&st);
            st.light_sampling = smp;
            st.glossy_samples = 3;
            ck_assert_int_eq(rt_render(s, &cam, &st, &a, NULL), RT_OK);
            for (i = 0; i < W * H; i++) {
                /* every pixel looks down at the floor (camera above it) */
                ck_assert_msg(fabsf(img_a[3 * i] - 0.3f) < 1e-5f && fabsf(img_a[3 * i + 1] - 0.7f) < 1e-5f &&
                                  fabsf(img_a[3 * i + 2] - 1.6f) < 1e-5f,
                              "e %g sampler %d pixel %d: %g %g %g", (double)es[k], smp, i, (double)img_a[3 * i],
                              (double)img_a[3 * i + 1], (double)img_a[3 * i + 2]);
            }
        }
}
END_TEST

/* Two facing glossy mirrors, every ray hits one: the eye ray's hit splits
 * N x N, and each of those rays continues as a single chain to the depth
 * limit, so a pixel traces exactly N^2 * depth reflection rays (not
 * (N^2)^depth). */
START_TEST(one_split_per_path)
{
    rt_scene *s = test_scene(4);
    rt_material m;
    rt_camera cam = cam_at(V(0, 0, 0), V(0, 0, -1), 20);
    rt_settings st;
    rt_image a = {W, H, img_a};
    rt_stats stats;
    const int N = 3, D = 5;
    rt_material_default(&m);
    m.reflective = V(0.9f, 0.9f, 0.9f);
    m.gloss_reflect = 20;
    rt_scene_add_material(s, &m);
    rt_scene_add_plane(s, V(0, 0, -2), V(0, 0, 1), 0);
    rt_scene_add_plane(s, V(0, 0, 2), V(0, 0, -1), 0);
    rt_scene_commit(s);
    rt_settings_default(&st);
    st.glossy_samples = N;
    st.max_depth = D;
    st.cutoff = 0;
    ck_assert_int_eq(rt_render(s, &cam, &st, &a, &stats), RT_OK);
    ck_assert_uint_eq(stats.eye_rays, (uint64_t)W * H);
    ck_assert_uint_eq(stats.reflection_rays, (uint64_t)W * H * N * N * D);
}
END_TEST

START_TEST(bad_glossy_input_rejected)
{
    rt_scene *s = test_scene(4);
    rt_material m;
    rt_capacity used = {0};
    rt_camera cam = cam_at(V(0, 0, 5), V(0, 0, 0), 30);
    rt_settings st;
    rt_image a = {W, H, img_a};
    char msg[200];
    rt_material_default(&m);
    m.gloss_reflect = NAN;
    ck_assert_int_eq(rt_scene_add_material(s, &m), RT_ERR_INVALID_ARG);
    ck_assert(strstr(rt_scene_last_error(s), "gloss") != NULL);
    m.gloss_reflect = 0; m.gloss_refract = -1;
    ck_assert_int_eq(rt_scene_add_material(s, &m), RT_ERR_INVALID_ARG);
    m.gloss_refract = INFINITY;
    ck_assert_int_eq(rt_scene_add_material(s, &m), RT_ERR_INVALID_ARG);
    rt_scene_counts(s, &used, NULL);
    ck_assert_uint_eq(used.materials, 0);
    m.gloss_refract = 10;
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0);
    rt_scene_commit(s);
    rt_settings_default(&st);
    st.glossy_samples = 0;
    ck_assert_int_eq(rt_render_check(s, &cam, &st, &a, msg, sizeof msg), RT_ERR_RANGE);
    ck_assert(strstr(msg, "glossy_samples") != NULL);
    st.glossy_samples = RT_MAX_GLOSSY + 1;
    ck_assert_int_eq(rt_render(s, &cam, &st, &a, NULL), RT_ERR_RANGE);
    st.glossy_samples = RT_MAX_GLOSSY;
    ck_assert_int_eq(rt_render(s, &cam, &st, &a, NULL), RT_OK);
}
END_TEST

static Suite *glossy_suite(void)
{
    Suite *s = suite_create("glossy");
    TCase *t = tcase_create("glossy");
    tcase_set_timeout(t, 120);
    tcase_add_test(t, lobe_samples_follow_the_phong_distribution);
    tcase_add_test(t, ks_test_sees_a_wrong_exponent);
    tcase_add_test(t, glossy_converges_to_the_mirror);
    tcase_add_test(t, lobe_weights_sum_to_kr);
    tcase_add_test(t, one_split_per_path);
    tcase_add_test(t, bad_glossy_input_rejected);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(glossy_suite)
