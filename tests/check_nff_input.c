/* check_nff_input.c -- what real NFF files contain (issue 21): a BOM,
 * zero-area polygons inside meshes, cameras the renderer would refuse,
 * other dialects, binary bytes, files with nothing in them.  Expectations
 * are the files' own numbers (counts, lines) and, for skipped polygons,
 * the same file without them. */
#include "check_util.h"

static rt_status load(const char *text, rt_scene **out, rt_camera *cam, rt_nff_info *info, char *err, size_t n)
{
    rt_capacity cap = {0};
    rt_status e = rt_nff_capacity(text, strlen(text), &cap, err, n);
    rt_scene *s = NULL;
    *out = NULL;
    if (e) return e;
    ck_assert_uint_le(rt_scene_bytes(&cap), sizeof test_block);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    *out = s;
    e = rt_load_nff(s, text, strlen(text), "t.nff", 0, cam, info);
    if (e) snprintf(err, n, "%s", rt_scene_last_error(s));
    return e;
}

static const char *VIEW = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 0\nresolution 8 6\n";

START_TEST(bom_is_skipped)
{
    char text[512], err[256];
    rt_scene *s;
    rt_nff_info info;
    rt_capacity used = {0};
    snprintf(text, sizeof text, "\xef\xbb\xbf%sl 1 1 1\ns 0 0 0 1\n", VIEW);
    ck_assert_msg(load(text, &s, NULL, &info, err, sizeof err) == RT_OK, "%s", err);
    ck_assert_int_eq(info.has_view, 1);
    ck_assert_int_eq(info.view_line, 1);
    ck_assert_int_eq(rt_scene_counts(s, &used, NULL), RT_OK);
    ck_assert_uint_eq(used.spheres, 1);
    /* a BOM anywhere but the start is still an error */
    snprintf(text, sizeof text, "s 0 0 0 1\n\xef\xbb\xbfs 0 0 0 1\n");
    ck_assert_int_eq(load(text, &s, NULL, &info, err, sizeof err), RT_ERR_PARSE);
}
END_TEST

/* A mesh with zero-area polygons loads like the same mesh without them:
 * same counts, same object ids for the rest. */
START_TEST(zero_area_polygons_are_skipped_and_counted)
{
    const char *with =
        "l 1 1 1\nf 1 0 0 1 0 0 0 0\n"
        "p 3\n0 0 0\n1 0 0\n0 1 0\n"
        "p 3\n2 2 2\n2 2 2\n2 2 2\n"          /* three equal vertices */
        "p 4\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n"   /* collinear */
        "p 3\n0 0 1\n1 0 1\n0 1 1\n";
    const char *without =
        "l 1 1 1\nf 1 0 0 1 0 0 0 0\n"
        "p 3\n0 0 0\n1 0 0\n0 1 0\n"
        "p 3\n0 0 1\n1 0 1\n0 1 1\n";
    char err[256];
    rt_scene *s;
    rt_nff_info a, b;
    rt_capacity ca, cb, ua, ub;
    ck_assert_int_eq(rt_nff_capacity(with, strlen(with), &ca, err, sizeof err), RT_OK);
    ck_assert_int_eq(rt_nff_capacity(without, strlen(without), &cb, err, sizeof err), RT_OK);
    ck_assert(!memcmp(&ca, &cb, sizeof ca));
    ck_assert_msg(load(with, &s, NULL, &a, err, sizeof err) == RT_OK, "%s", err);
    rt_scene_counts(s, &ua, NULL);
    ck_assert_int_eq(a.skipped_polygons, 2);
    ck_assert_int_eq(a.skipped_line, 7);
    ck_assert_int_eq(a.skipped, 0);
    ck_assert_msg(load(without, &s, NULL, &b, err, sizeof err) == RT_OK, "%s", err);
    rt_scene_counts(s, &ub, NULL);
    ck_assert(!memcmp(&ua, &ub, sizeof ua));
    ck_assert_int_eq(a.objects, b.objects);
    ck_assert_int_eq(b.skipped_polygons, 0);
    ck_assert_int_eq(b.skipped_line, 0);
}
END_TEST

/* Cameras rt_render would refuse are errors of the `v` block's line. */
START_TEST(bad_cameras_name_the_v_line)
{
    char err[256];
    rt_scene *s;
    rt_nff_info info;
    rt_camera cam = {0};
    const char *same = "l 1 1 1\n\nv\nfrom 1 2 3\nat 1 2 3\nup 0 1 0\nangle 40\nhither 0\nresolution 8 6\n";
    const char *par = "# c\nv\nfrom 0 0 5\nat 0 0 0\nup 0 0 -2\nangle 40\nhither 0\nresolution 8 6\n";
    const char *zero = "v\nfrom 0 0 5\nat 0 0 0\nup 0 0 0\nangle 40\nhither 0\nresolution 8 6\n";
    ck_assert_int_eq(rt_nff_capacity(same, strlen(same), &(rt_capacity){0}, err, sizeof err), RT_ERR_PARSE);
    ck_assert_str_eq(err, "<nff>:3: 'v': 'from' and 'at' are the same point (1 2 3): no view direction");
    /* the loading pass says the same, with the file's name and info.line */
    s = test_scene(4);
    ck_assert_int_eq(rt_load_nff(s, par, strlen(par), "t.nff", 0, &cam, &info), RT_ERR_PARSE);
    ck_assert_str_eq(rt_scene_last_error(s),
                     "t.nff:2: 'v': 'up' (0 0 -2) is parallel to the view direction (at - from = 0 0 -5)");
    ck_assert_int_eq(info.line, 2);
    ck_assert_int_eq(rt_load_nff(s, zero, strlen(zero), "t.nff", 0, &cam, &info), RT_ERR_PARSE);
    ck_assert_str_eq(rt_scene_last_error(s), "t.nff:1: 'v': 'up' is zero");
    /* and every camera the parser accepts, rt_camera_ray accepts */
    ck_assert_int_eq(load(VIEW, &s, &cam, &info, err, sizeof err), RT_OK);
    ck_assert_int_eq(rt_camera_ray(&cam, 8, 6, 1, 1, &(rt_ray){{0, 0, 0}, {0, 0, 0}}, NULL), RT_OK);
}
END_TEST

START_TEST(other_dialects_get_a_hint)
{
    char err[256];
    rt_capacity cap = {0};
    const char *sense8 = "nff\nversion 2.0\nviewpos 0 0 0\n";
    const char *bart = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 0\nresolution 8 6\nfm 1 1 1\n";
    const char *bin = "s 0 0 0 1\n\x01\x02\x03\n";
    ck_assert_int_eq(rt_nff_capacity(sense8, strlen(sense8), &cap, err, sizeof err), RT_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(err, ":1: 'nff' header: this is Sense8's NFF"));
    ck_assert_int_eq(rt_nff_capacity(bart, strlen(bart), &cap, err, sizeof err), RT_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(err, ":8: unknown entity 'fm': this is BART's NFF extension"));
    ck_assert_int_eq(rt_nff_capacity(bin, strlen(bin), &cap, err, sizeof err), RT_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(err, ":2: binary data (byte 0x01), not NFF text"));
    ck_assert_int_eq(rt_nff_capacity("L 1 1 1 10 0 1 0 0\n", 19, &cap, err, sizeof err), RT_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(err, ":1: 'L' is the course area-light extension"));
    /* 'nff' later in a file is just an unknown word */
    ck_assert_int_eq(rt_nff_capacity("s 0 0 0 1\nnff\n", 14, &cap, err, sizeof err), RT_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(err, "unknown entity 'nff' (expected"));
}
END_TEST

START_TEST(entities_tell_an_empty_file)
{
    char err[256];
    rt_scene *s;
    rt_nff_info info;
    ck_assert_int_eq(load("", &s, NULL, &info, err, sizeof err), RT_OK);
    ck_assert_int_eq(info.entities, 0);
    ck_assert_int_eq(load("# only a comment\n\n  \n", &s, NULL, &info, err, sizeof err), RT_OK);
    ck_assert_int_eq(info.entities, 0);
    ck_assert_int_eq(load("b 0 0 0\nl 1 1 1\n", &s, NULL, &info, err, sizeof err), RT_OK);
    ck_assert_int_eq(info.entities, 2);
    ck_assert_int_eq(info.lights, 1);
    ck_assert_int_eq(info.has_view, 0);
    ck_assert_int_eq(info.view_line, 0);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("nff_input");
    TCase *t = tcase_create("nff_input");
    tcase_add_test(t, bom_is_skipped);
    tcase_add_test(t, zero_area_polygons_are_skipped_and_counted);
    tcase_add_test(t, bad_cameras_name_the_v_line);
    tcase_add_test(t, other_dialects_get_a_hint);
    tcase_add_test(t, entities_tell_an_empty_file);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(suite)
