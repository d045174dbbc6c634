/* check_nff_bound.c -- rt_nff_capacity_bound against rt_nff_capacity,
 * the counting pass that reads every number: never less, the same light
 * and material counts, exactly the same on the SPD files; a scene sized by
 * it and loaded with rt_load_nff_counted renders the same pixels as the
 * exactly sized, self-counting rt_load_nff_images; and on broken text the
 * load reports the same error as with room to spare (never a capacity
 * error first). */
#include "nff_random.h"

#define HALF (TEST_BLOCK_BYTES / 2)

static int field_count(void) { return (int)(sizeof(rt_capacity) / sizeof(uint32_t)); }

static void assert_bound(const rt_capacity *b, const rt_capacity *e, const char *what)
{
    const uint32_t *pb = (const uint32_t *)b, *pe = (const uint32_t *)e;
    int k;
    for (k = 0; k < field_count(); k++) ck_assert_msg(pb[k] >= pe[k], "%s: field %d: bound %u < %u", what, k, pb[k], pe[k]);
    ck_assert_msg(b->lights == e->lights, "%s: lights %u, exactly %u", what, b->lights, e->lights);
    ck_assert_msg(b->materials == e->materials, "%s: materials %u, exactly %u", what, b->materials, e->materials);
}

START_TEST(spd_files_exactly)
{
    static const char *names[] = {"spd/balls.nff", "spd/gears.nff", "spd/mount.nff", "spd/rings.nff",
                                  "spd/teapot.nff", "spd/tetra.nff", "spd/tree.nff", "spd/sizes/gears1.nff",
                                  "spd/sizes/teapot2.nff", "spd/sizes/teapot1.nff"};
    int i;
    for (i = 0; i < (int)(sizeof names / sizeof names[0]); i++) {
        char path[512], err[256];
        size_t len = 0;
        rt_capacity b, e;
        char *text;
        snprintf(path, sizeof path, "%s/%s", scenes_dir(), names[i]);
        text = slurp(path, &len);
        ck_assert_msg(text != NULL, "cannot read %s (set WHITTED_SCENES)", path);
        ck_assert_int_eq(rt_nff_capacity(text, len, &e, err, sizeof err), RT_OK);
        ck_assert_int_eq(rt_nff_capacity_bound(text, len, &b), RT_OK);
        assert_bound(&b, &e, names[i]);
        /* teapot1 has zero-area patches, counted as kept; the rest are exact */
        if (!strstr(names[i], "teapot1")) ck_assert_msg(memcmp(&b, &e, sizeof b) == 0, "%s: not exact", names[i]);
        else ck_assert_uint_gt(b.triangles, e.triangles);
        free(text);
    }
    ck_assert_int_eq(rt_nff_capacity_bound(NULL, 0, &(rt_capacity){0}), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_nff_capacity_bound("s 0 0 0 1", 9, NULL), RT_ERR_INVALID_ARG);
}
END_TEST

/* The text loaded two ways: sized by the bound, counted by it
 * (rt_load_nff_counted); sized exactly, counting itself.  Same result. */
static void same_scene(const char *text, size_t len, const rt_capacity *bound, const rt_capacity *exact)
{
    static float pa[16 * 12 * 3], pb[16 * 12 * 3];
    unsigned char *ba = test_block, *bb = test_block + HALF;
    rt_nff_image im[2];
    rt_scene *a, *b;
    rt_camera ca = {0}, cb = {0};
    rt_nff_info ia, ib;
    rt_capacity ua, ub;
    rt_settings st;
    rt_image img = {16, 12, pa};
    size_t bytes_a, bytes_b;
    images(im);
    ck_assert_uint_le(rt_scene_bytes(bound), HALF);
    ck_assert_int_eq(rt_scene_init(ba, HALF, bound, &a), RT_OK);
    ck_assert_int_eq(rt_scene_init(bb, HALF, exact, &b), RT_OK);
    ck_assert_msg(rt_load_nff_counted(a, text, len, "r.nff", 1, &ca, &ia, im, 2, bound) == RT_OK, "%s",
                  rt_scene_last_error(a));
    ck_assert_msg(rt_load_nff_images(b, text, len, "r.nff", 1, &cb, &ib, im, 2) == RT_OK, "%s", rt_scene_last_error(b));
    ck_assert(memcmp(&ia, &ib, sizeof ia) == 0);
    ck_assert_int_eq(ia.lights, (int32_t)bound->lights);
    rt_scene_counts(a, &ua, &bytes_a);
    rt_scene_counts(b, &ub, &bytes_b);
    ck_assert(memcmp(&ua, &ub, sizeof ua) == 0);
    if (!ia.has_view) {
        ca.from = cb.from = V(0, -6, 1); ca.up = cb.up = V(0, 0, 1); ca.fov = cb.fov = 45;
    }
    ck_assert_int_eq(rt_scene_commit(a), RT_OK);
    ck_assert_int_eq(rt_scene_commit(b), RT_OK);
    rt_settings_default(&st);
    st.spd = 1;
    ck_assert_int_eq(rt_render(a, &ca, &st, &img, NULL), RT_OK);
    img.pixels = pb;
    ck_assert_int_eq(rt_render(b, &cb, &st, &img, NULL), RT_OK);
    ck_assert(memcmp(pa, pb, sizeof pa) == 0);
}

START_TEST(random_texts_load_the_same)
{
    static char text[1 << 16];
    buf o = {text, 0, sizeof text};
    uint32_t g = 19;
    int t, differed = 0;
    for (t = 0; t < 400; t++) {
        rt_capacity b, e;
        char err[256];
        random_text(&o, &g, 1 + (int)pick(&g, 40));
        ck_assert_msg(rt_nff_capacity(o.b, o.n, &e, err, sizeof err) == RT_OK, "%s\n%s", err, o.b);
        ck_assert_int_eq(rt_nff_capacity_bound(o.b, o.n, &b), RT_OK);
        assert_bound(&b, &e, o.b);
        differed += memcmp(&b, &e, sizeof b) != 0;
        same_scene(o.b, o.n, &b, &e);
    }
    /* zero-area triangles were among them (the bound counts them) */
    ck_assert_int_gt(differed, 10);
}
END_TEST

/* Broken text: the load into a block the bound sized fails (or not)
 * exactly as a load with room to spare, with the same message: the first
 * error of the text (a syntax error or a refused value), never "no room". */
START_TEST(broken_texts_same_error)
{
    static char text[1 << 16], cut[1 << 16];
    static const char bytes[] = "lspf3.-e#\n \t0pp";
    buf o = {text, 0, sizeof text};
    uint32_t g = 7;
    int t, failed = 0;
    rt_nff_image im[2];
    images(im);
    for (t = 0; t < 1500; t++) {
        rt_capacity b, roomy;
        rt_scene *a, *r;
        rt_nff_info ia, ir;
        rt_status ea, er;
        size_t n;
        int k;
        random_text(&o, &g, 1 + (int)pick(&g, 12));
        n = pick(&g, 3) ? o.n : (size_t)pick(&g, (uint32_t)o.n + 1);   /* cut short, or whole */
        memcpy(cut, o.b, n);
        for (k = 0; k < 1 + (int)pick(&g, 3); k++)
            if (n) cut[pick(&g, (uint32_t)n)] = bytes[pick(&g, sizeof bytes - 1)];
        ck_assert_int_eq(rt_nff_capacity_bound(cut, n, &b), RT_OK);
        memset(&roomy, 0, sizeof roomy);
        roomy.materials = roomy.spheres = roomy.triangles = roomy.normals = roomy.cones = roomy.lights = 400;
        roomy.polygons = 100; roomy.polygon_vertices = 2000; roomy.textures = 100;
        ck_assert_uint_le(rt_scene_bytes(&b), HALF);
        ck_assert_int_eq(rt_scene_init(test_block, HALF, &b, &a), RT_OK);
        ck_assert_int_eq(rt_scene_init(test_block + HALF, HALF, &roomy, &r), RT_OK);
        ea = rt_load_nff_counted(a, cut, n, "c.nff", 0, NULL, &ia, im, 2, &b);
        er = rt_load_nff_counted(r, cut, n, "c.nff", 0, NULL, &ir, im, 2, &b);
        ck_assert_int_eq(ea, er);
        if (er) {
            failed++;
            ck_assert_str_eq(rt_scene_last_error(a), rt_scene_last_error(r));
        } else ck_assert_int_eq(ia.lights, (int32_t)b.lights);
    }
    ck_assert_int_gt(failed, 300);
}
END_TEST

static Suite *nff_bound_suite(void)
{
    Suite *s = suite_create("nff_bound");
    TCase *t = tcase_create("nff_bound");
    tcase_set_timeout(t, 120);
    tcase_add_test(t, spd_files_exactly);
    tcase_add_test(t, random_texts_load_the_same);
    tcase_add_test(t, broken_texts_same_error);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(nff_bound_suite)
