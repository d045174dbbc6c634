/* check_nff_lights.c -- our NFF light extensions (ld, lp, lr, lk): they
 * load, light the scene as their analytic values say, and bad values
 * are refused with the line named. */
#include "check_util.h"

static rt_scene *load(const char *text, rt_status want, rt_camera *cam)
{
    rt_capacity cap = {0};
    rt_scene *s;
    char err[256];
    rt_status e = rt_nff_capacity(text, strlen(text), &cap, err, sizeof err);
    if (want != RT_OK && e != RT_OK) { ck_assert_int_eq(e, want); return NULL; }
    ck_assert_msg(e == RT_OK, "capacity: %s", err);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    e = rt_load_nff(s, text, strlen(text), "x.nff", 0, cam, NULL);
    ck_assert_msg(e == want, "load: %s", rt_scene_last_error(s));
    if (e == RT_OK) ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

/* A kd = 1 floor seen from the side; each light alone must give its
 * closed-form irradiance at the origin. */
static float floor_value(const char *light)
{
    static float px[3];
    char text[1024];
    rt_camera cam = {0};
    rt_settings st;
    rt_image img = {1, 1, px};
    rt_scene *s;
    snprintf(text, sizeof text,
             "v\nfrom 3 0.5 0\nat 0 0 0\nup 0 1 0\nangle 0.5\nhither 0\nresolution 1 1\n%s\n"
             "f 1 1 1 1 0 1 0 0\np 4\n-50 0 -50\n-50 0 50\n50 0 50\n50 0 -50\n", light);
    s = load(text, RT_OK, &cam);
    rt_scene_set_ambient(s, V(0, 0, 0));
    rt_settings_default(&st);
    st.light_samples = 32;
    st.light_sampling = RT_SAMPLE_GRID;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    return px[0];
}

START_TEST(extension_lights_match_formulas)
{
    /* lp quadratic at height 2: I / d^2 * cos = 2 / 4. */
    ck_assert_float_eq_tol(floor_value("lp 0 2 0 2 2 2 2"), 0.5f, 1e-4f);
    /* ld: cos of the travel direction with the normal. */
    ck_assert_float_eq_tol(floor_value("ld 0 -1 -1 1 1 1"), 1 / sqrtf(2), 1e-4f);
    /* lk disk radius R at height h facing down: pi L R^2 / (h^2 + R^2). */
    ck_assert_float_eq_tol(floor_value("lk 0 1 0 0 -1 0 0.5 1 1 1 16"), 3.14159265f * 0.25f / 1.25f, 2e-3f);
    /* lr facing away (u x v up) gives nothing; facing down lights. */
    ck_assert_float_eq(floor_value("lr -0.5 1 -0.5 0 0 1 1 0 0 1 1 1"), 0.0f);
    ck_assert_float_gt(floor_value("lr -0.5 1 -0.5 1 0 0 0 0 1 1 1 1"), 0.5f);
}
END_TEST

START_TEST(extension_errors_name_the_line)
{
    rt_camera cam = {0};
    rt_scene *s = load("b 0 0 0\nlp 0 1 0 1 1 1 3\n", RT_ERR_PARSE, &cam);
    if (s) ck_assert_ptr_nonnull(strstr(rt_scene_last_error(s), "x.nff:2: 'lp' expects falloff"));
    s = load("lr 0 1 0 1 0 0 0 0 1 1 1 1 99\n", RT_ERR_PARSE, &cam);
    s = load("lk 0 1 0 0 -1 0 0 1 1 1\n", RT_ERR_PARSE, &cam);
    if (s) ck_assert_ptr_nonnull(strstr(rt_scene_last_error(s), "x.nff:1: 'lk'"));
    s = load("ld 0 0 0 1 1 1\n", RT_ERR_PARSE, &cam);
    s = load("ld 0 -1\n", RT_ERR_PARSE, &cam);
}
END_TEST

/* rt_load_nff_counted (the text read once, the light count from
 * rt_nff_capacity) gives the picture rt_load_nff gives, and both the one
 * the same file gives with its uncoloured lights written out at the
 * intensity docs/nff.md states: 4 lights, 1/sqrt(4) = 0.5 (ours) or
 * sqrt(4)/8 = 0.25 (SPD), exact in float. */
static void render_text(const char *text, int spd, int how, unsigned lights, float *px)
{
    static unsigned char block[1 << 20];
    rt_capacity cap = {0}, counted;
    rt_camera cam = {0};
    rt_settings st;
    rt_image img = {8, 8, px};
    rt_scene *s;
    char err[256];
    ck_assert_int_eq(rt_nff_capacity(text, strlen(text), &cap, err, sizeof err), RT_OK);
    ck_assert_int_eq(rt_scene_init(block, sizeof block, &cap, &s), RT_OK);
    counted = cap;
    if (lights) counted.lights = lights;
    if (how) ck_assert_int_eq(rt_load_nff_counted(s, text, strlen(text), "x.nff", spd, &cam, NULL, NULL, 0, &counted),
                              RT_OK);
    else ck_assert_int_eq(rt_load_nff(s, text, strlen(text), "x.nff", spd, &cam, NULL), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
}

START_TEST(counted_load_is_the_same_scene)
{
    static const char *view = "v\nfrom 0 -4 1\nat 0 0 0\nup 0 0 1\nangle 40\nhither 0.01\nresolution 8 8\n"
                              "f 0.8 0.6 0.4 1 0.3 10 0 0\ns 0 0 0 1\np 3\n-3 -3 -1\n3 -3 -1\n0 3 -1\n";
    static const char *lights[2] = {"l 2 -3 4\nl -2 -3 4\nl 0 -5 1\nl 0 2 5 0.5 0.2 0.1\n",
                                    "l 2 -3 4 %s %s %s\nl -2 -3 4 %s %s %s\nl 0 -5 1 %s %s %s\nl 0 2 5 0.5 0.2 0.1\n"};
    char text[1024], lit[256];
    float a[8 * 8 * 3], b[8 * 8 * 3], c[8 * 8 * 3];
    int spd;
    for (spd = 0; spd < 2; spd++) {
        const char *I = spd ? "0.25" : "0.5";
        snprintf(text, sizeof text, "%s%s", view, lights[0]);
        render_text(text, spd, 0, 0, a);
        render_text(text, spd, 1, 0, b);
        ck_assert(memcmp(a, b, sizeof a) == 0);
        snprintf(lit, sizeof lit, lights[1], I, I, I, I, I, I, I, I, I);
        snprintf(text, sizeof text, "%s%s", view, lit);
        render_text(text, spd, 1, 0, c);
        ck_assert(memcmp(a, c, sizeof a) == 0); /* (SPD's ambient is I too: four lights either way) */
        /* Told 1 light, the load finds 4 and reads the text again with
         * 4: the same picture (it would be brighter with 1). */
        snprintf(text, sizeof text, "%s%s", view, lights[0]);
        render_text(text, spd, 1, 1, c);
        ck_assert(memcmp(a, c, sizeof a) == 0);
        render_text(text, spd, 1, 9, c);
        ck_assert(memcmp(a, c, sizeof a) == 0);
    }
}
END_TEST

START_TEST(counted_load_without_counts_changes_nothing)
{
    rt_capacity cap = {0}, before, after;
    rt_scene *s;
    char err[256];
    const char *text = "l 0 0 5\ns 0 0 0 1\n";
    size_t b0, b1;
    ck_assert_int_eq(rt_nff_capacity(text, strlen(text), &cap, err, sizeof err), RT_OK);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    rt_scene_counts(s, &before, &b0);
    ck_assert_int_eq(rt_load_nff_counted(s, text, strlen(text), "x.nff", 0, NULL, NULL, NULL, 0, NULL),
                     RT_ERR_INVALID_ARG);
    ck_assert_ptr_nonnull(strstr(rt_scene_last_error(s), "counted"));
    rt_scene_counts(s, &after, &b1);
    ck_assert(memcmp(&before, &after, sizeof before) == 0 && b0 == b1);
    ck_assert_int_eq(rt_load_nff_counted(NULL, text, strlen(text), "x.nff", 0, NULL, NULL, NULL, 0, &cap),
                     RT_ERR_INVALID_ARG);
    /* and a parse error is the one rt_load_nff reports, the scene as before */
    ck_assert_int_eq(rt_load_nff_counted(s, "l 0 0\n", 6, "x.nff", 0, NULL, NULL, NULL, 0, &cap), RT_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(rt_scene_last_error(s), "x.nff:1: 'l' expects 3 numbers"));
    rt_scene_counts(s, &after, &b1);
    ck_assert(memcmp(&before, &after, sizeof before) == 0 && b0 == b1);
}
END_TEST

static Suite *nff_lights_suite(void)
{
    Suite *s = suite_create("nff_lights");
    TCase *t = tcase_create("nff_lights");
    tcase_add_test(t, extension_lights_match_formulas);
    tcase_add_test(t, extension_errors_name_the_line);
    tcase_add_test(t, counted_load_is_the_same_scene);
    tcase_add_test(t, counted_load_without_counts_changes_nothing);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(nff_lights_suite)
