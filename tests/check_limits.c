/* check_limits.c -- sizes and counts past the documented limits are a clear
 * error before any work, never an overflow: capacities whose block size
 * does not fit, image sizes whose pixel or byte count overflows, depth and
 * sample settings out of range, absurd counts in NFF text.  Public API
 * only, so it runs against the shared library too.  The limits themselves
 * come from whitted.h (65536 per side, 2^28 pixels, RT_MAX_DEPTH,
 * RT_MAX_SPP), not from the code. */
#include <stdint.h>
#include "check_util.h"

#define CANARY (-7.0f)
#define CANARY_N 48

/* A committed one-sphere scene, a camera that sees it, default settings
 * and an image whose pixels are a canary buffer (far too small for the
 * sizes under test: a write would be caught by ASan, or by the canary). */
typedef struct {
    rt_scene *s;
    rt_camera cam;
    rt_settings st;
    rt_image img;
    float pix[CANARY_N];
} fixture;

static void fixture_init(fixture *f)
{
    rt_material m = test_matte(0.5f);
    int i;
    f->s = test_scene(2);
    ck_assert_int_eq(rt_scene_add_material(f->s, &m), 0);
    ck_assert_int_eq(rt_scene_add_sphere(f->s, V(0, 0, 0), 1, 0, 0), 0);
    ck_assert_int_ge(rt_scene_add_point_light(f->s, V(0, 5, 5), V(1, 1, 1), RT_FALLOFF_NONE), 0);
    ck_assert_int_eq(rt_scene_commit(f->s), RT_OK);
    memset(&f->cam, 0, sizeof f->cam);
    f->cam.from = V(0, 0, 5); f->cam.up = V(0, 1, 0); f->cam.fov = 45;
    rt_settings_default(&f->st);
    for (i = 0; i < CANARY_N; i++) f->pix[i] = CANARY;
    f->img.width = 4; f->img.height = 4; f->img.pixels = f->pix;
}

static void assert_untouched(const fixture *f)
{
    int i;
    for (i = 0; i < CANARY_N; i++) ck_assert_float_eq(f->pix[i], CANARY);
}

/* rt_render_check, rt_render and rt_render_tile all refuse with want, and
 * none writes a pixel. */
static void assert_refused(fixture *f, rt_status want)
{
    char msg[256];
    msg[0] = 0;
    ck_assert_int_eq(rt_render_check(f->s, &f->cam, &f->st, &f->img, msg, sizeof msg), want);
    ck_assert_msg(msg[0] != 0, "refusal without a message");
    ck_assert_int_eq(rt_render(f->s, &f->cam, &f->st, &f->img, NULL), want);
    ck_assert_int_eq(rt_render_tile(f->s, &f->cam, &f->st, &f->img, 0, 0, 1, 1, NULL), want);
    assert_untouched(f);
}

/* ------------------------------------------------------------ capacities */

/* Lower bound of any honest block size: what each thing must at least
 * store (a material and a light as the header declares them, a vertex
 * 12 bytes, a sphere centre + radius 16, a plane normal + offset 16, a
 * triangle 3 vertices 36, vertex normals 36, a cone 2 points + 2 radii
 * 32, a polygon its vertex range 4).  A size below it has wrapped. */
static long double lower_bound(const rt_capacity *c)
{
    return (long double)c->materials * sizeof(rt_material) + (long double)c->lights * sizeof(rt_light) +
           (long double)c->polygon_vertices * 12 + (long double)c->normals * 36 + (long double)c->spheres * 16 +
           (long double)c->planes * 16 + (long double)c->triangles * 36 + (long double)c->cones * 32 +
           (long double)c->polygons * 4;
}

START_TEST(huge_capacities_size_to_zero_or_honestly)
{
    static const uint32_t big[] = {0xffffffffu, 0x80000000u, 0x7fffffffu, 0x20000000u, 0x1fffffffu, 0x10000000u};
    rt_capacity c = {0};
    size_t k, field;
    for (field = 0; field < sizeof c / sizeof(uint32_t); field++)
        for (k = 0; k < sizeof big / sizeof big[0]; k++) {
            size_t bytes;
            rt_scene *s = (rt_scene *)1;
            memset(&c, 0, sizeof c);
            ((uint32_t *)(void *)&c)[field] = big[k];
            bytes = rt_scene_bytes(&c);
            /* 0 = "does not fit"; otherwise it must not have wrapped. */
            ck_assert_msg(bytes == 0 || (long double)bytes >= lower_bound(&c),
                          "field %u = %u sized to %zu bytes", (unsigned)field, big[k], bytes);
            /* Either way a small block is refused, and says why. */
            ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &c, &s),
                             bytes == 0 ? RT_ERR_RANGE : RT_ERR_NO_MEMORY);
            ck_assert_ptr_null(s);
        }
}
END_TEST

START_TEST(every_field_at_max_does_not_wrap)
{
    rt_capacity c = {0};
    rt_scene *s = (rt_scene *)1;
    size_t bytes;
    memset(&c, 0xff, sizeof c);
    bytes = rt_scene_bytes(&c);
    ck_assert_msg(bytes == 0 || (long double)bytes >= lower_bound(&c), "all-max capacity sized to %zu", bytes);
    ck_assert_int_ne(rt_scene_init(test_block, sizeof test_block, &c, &s), RT_OK);
    ck_assert_ptr_null(s);
    /* Large counts in several fields at once (their sum is what
     * overflows, if anything). */
    memset(&c, 0, sizeof c);
    c.spheres = c.triangles = c.polygons = c.cones = c.planes = 0x10000000u;
    c.normals = c.polygon_vertices = 0x40000000u;
    bytes = rt_scene_bytes(&c);
    ck_assert_msg(bytes == 0 || (long double)bytes >= lower_bound(&c), "sized to %zu", bytes);
}
END_TEST

START_TEST(bytes_are_monotonic_near_the_limits)
{
    static const uint32_t n[] = {0, 1, 1000, 1u << 20, 1u << 26, 1u << 28};
    size_t i;
    for (i = 1; i < sizeof n / sizeof n[0]; i++) {
        rt_capacity a, b;
        memset(&a, 0, sizeof a);
        a.triangles = n[i - 1]; a.materials = n[i - 1];
        b = a;
        b.triangles = n[i]; b.materials = n[i];
        if (rt_scene_bytes(&b) != 0) ck_assert_uint_gt(rt_scene_bytes(&b), rt_scene_bytes(&a));
    }
}
END_TEST

/* ------------------------------------------------------------ image sizes */

START_TEST(image_sizes_past_the_limits_are_refused)
{
    /* The header: 1..65536 per side and at most 2^28 pixels; the byte
     * size (pixels * 12) then fits even a 32-bit size_t. */
    static const int32_t bad[][2] = {
        {0, 1}, {1, 0}, {0, 0}, {-1, 4}, {4, -1}, {INT32_MIN, 1}, {1, INT32_MIN},
        {65537, 1}, {1, 65537}, {65536, 65536}, {INT32_MAX, 1}, {1, INT32_MAX}, {INT32_MAX, INT32_MAX},
        {46341, 46341},            /* pixel count overflows int32 */
        {65536, 32768},            /* 2^31 pixels: overflows int32, bytes overflow uint32 */
        {16385, 16384},            /* 2^28 + 16384 pixels */
        {65536, 4097},             /* 2^28 + 65536 pixels */
    };
    fixture f;
    size_t i;
    fixture_init(&f);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        f.img.width = bad[i][0];
        f.img.height = bad[i][1];
        assert_refused(&f, RT_ERR_RANGE);
    }
}
END_TEST

START_TEST(image_sizes_at_the_limits_are_accepted)
{
    static const int32_t ok[][2] = {{1, 1}, {65536, 1}, {1, 65536}, {16384, 16384}, {65536, 4096}};
    fixture f;
    size_t i;
    fixture_init(&f);
    for (i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        f.img.width = ok[i][0];
        f.img.height = ok[i][1];
        /* Checked only: rendering them would need the real buffer. */
        ck_assert_int_eq(rt_render_check(f.s, &f.cam, &f.st, &f.img, NULL, 0), RT_OK);
    }
}
END_TEST

START_TEST(image_without_pixels_is_invalid)
{
    fixture f;
    fixture_init(&f);
    f.img.pixels = NULL;
    ck_assert_int_eq(rt_render_check(f.s, &f.cam, &f.st, &f.img, NULL, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_render(f.s, &f.cam, &f.st, &f.img, NULL), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_render(f.s, &f.cam, &f.st, NULL, NULL), RT_ERR_INVALID_ARG);
}
END_TEST

START_TEST(tiles_outside_the_image_are_refused)
{
    static const int32_t bad[][4] = {
        {-1, 0, 1, 1}, {0, -1, 1, 1}, {0, 0, 5, 1}, {0, 0, 1, 5}, {2, 0, 1, 1}, {0, 2, 1, 1},
        {INT32_MIN, 0, 1, 1}, {0, 0, INT32_MAX, 1}, {0, 0, 1, INT32_MAX}, {INT32_MAX, INT32_MAX, 1, 1},
    };
    fixture f;
    size_t i;
    fixture_init(&f);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++)
        ck_assert_int_eq(rt_render_tile(f.s, &f.cam, &f.st, &f.img, bad[i][0], bad[i][1], bad[i][2], bad[i][3], NULL),
                         RT_ERR_RANGE);
    assert_untouched(&f);
    /* An empty tile is no error and writes nothing. */
    ck_assert_int_eq(rt_render_tile(f.s, &f.cam, &f.st, &f.img, 2, 2, 2, 2, NULL), RT_OK);
    assert_untouched(&f);
}
END_TEST

/* ------------------------------------------------------------ settings */

START_TEST(depth_and_samples_out_of_range_are_refused)
{
    static const int32_t bad_depth[] = {-1, RT_MAX_DEPTH + 1, INT32_MAX, INT32_MIN};
    static const int32_t bad_samples[] = {0, -1, RT_MAX_SPP + 1, INT32_MAX, INT32_MIN};
    fixture f;
    size_t i;
    fixture_init(&f);
    for (i = 0; i < sizeof bad_depth / sizeof bad_depth[0]; i++) {
        rt_settings_default(&f.st);
        f.st.max_depth = bad_depth[i];
        assert_refused(&f, RT_ERR_RANGE);
    }
    for (i = 0; i < sizeof bad_samples / sizeof bad_samples[0]; i++) {
        rt_settings_default(&f.st);
        f.st.spp = bad_samples[i];
        f.st.aa = RT_AA_GRID;
        assert_refused(&f, RT_ERR_RANGE);
        rt_settings_default(&f.st);
        f.st.light_samples = bad_samples[i];
        assert_refused(&f, RT_ERR_RANGE);
    }
    /* The documented maxima themselves pass the check. */
    rt_settings_default(&f.st);
    f.st.max_depth = RT_MAX_DEPTH; f.st.spp = RT_MAX_SPP; f.st.light_samples = RT_MAX_SPP;
    ck_assert_int_eq(rt_render_check(f.s, &f.cam, &f.st, &f.img, NULL, 0), RT_OK);
}
END_TEST

START_TEST(unknown_modes_and_bad_floats_are_refused)
{
    fixture f;
    int k;
    fixture_init(&f);
    for (k = 0; k < 14; k++) {
        rt_settings_default(&f.st);
        switch (k) {
        case 0: f.st.aa = -1; break;
        case 1: f.st.aa = RT_AA_JITTER + 1; break;
        case 2: f.st.filter = RT_FILTER_TENT + 1; break;
        case 3: f.st.light_sampling = RT_SAMPLE_SOBOL + 1; break;
        case 4: f.st.fresnel = RT_FRESNEL_EXACT + 1; break;
        case 5: f.st.epsilon_mode = RT_EPS_RELATIVE + 1; break;
        case 6: f.st.debug = RT_DEBUG_RAYDEPTH + 1; break;
        case 7: f.st.debug = -1; break;
        case 8: f.st.epsilon = NAN; break;
        case 9: f.st.epsilon = -1.0f; break;
        case 10: f.st.epsilon = INFINITY; break;
        case 11: f.st.cutoff = NAN; break;
        case 12: f.st.cutoff = -0.5f; break;
        default: f.st.cutoff = INFINITY; break;
        }
        assert_refused(&f, RT_ERR_RANGE);
    }
}
END_TEST

START_TEST(light_samples_per_light_out_of_range_are_refused)
{
    rt_scene *s = test_scene(4);
    rt_light l;
    rt_capacity used = {0};
    memset(&l, 0, sizeof l);
    l.kind = RT_LIGHT_RECT; l.color = V(1, 1, 1); l.u = V(1, 0, 0); l.v = V(0, 0, 1);
    l.samples = RT_MAX_SPP + 1;
    ck_assert_int_eq(rt_scene_add_light(s, &l), RT_ERR_RANGE);
    l.samples = -1;
    ck_assert_int_eq(rt_scene_add_light(s, &l), RT_ERR_RANGE);
    l.samples = INT32_MIN;
    ck_assert_int_eq(rt_scene_add_light(s, &l), RT_ERR_RANGE);
    ck_assert_int_eq(rt_scene_counts(s, &used, NULL), RT_OK);
    ck_assert_uint_eq(used.lights, 0);
    l.samples = RT_MAX_SPP;
    ck_assert_int_eq(rt_scene_add_light(s, &l), 0);
}
END_TEST

START_TEST(counts_in_calls_out_of_range_are_refused)
{
    fixture f;
    rt_vec3 v[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    rt_ray r;
    rt_hit h;
    rt_scene *s;
    rt_material m = test_matte(0.5f);
    fixture_init(&f);
    r.origin = V(0, 0, 5); r.dir = V(0, 0, -1);
    ck_assert_int_eq(rt_intersect_many(f.s, &r, -1, 0, INFINITY, &h), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_intersect_many(f.s, &r, INT32_MIN, 0, INFINITY, &h), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_intersect_many(f.s, NULL, 0, 0, INFINITY, NULL), RT_OK);
    ck_assert_int_eq(rt_pick(f.s, &f.cam, 4, 4, 4, 0, &h), RT_ERR_RANGE);
    ck_assert_int_eq(rt_pick(f.s, &f.cam, 4, 4, -1, 0, &h), RT_ERR_RANGE);
    ck_assert_int_eq(rt_pick(f.s, &f.cam, 4, 4, 0, INT32_MAX, &h), RT_ERR_RANGE);
    ck_assert_int_eq(rt_pick(f.s, &f.cam, 0, 0, 0, 0, &h), RT_ERR_RANGE);
    ck_assert_int_eq(rt_camera_ray(&f.cam, 0, 4, 0, 0, &r, NULL), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_camera_ray(&f.cam, 4, INT32_MIN, 0, 0, &r, NULL), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_camera_ray(&f.cam, 4, 4, NAN, 0, &r, NULL), RT_ERR_INVALID_ARG);
    /* Polygon vertex counts below 3 (or negative) never read vertices. */
    s = test_scene(4); /* a fresh, uncommitted scene in the same block */
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_polygon(s, v, 2, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_polygon(s, v, -1, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_polygon(s, v, INT32_MIN, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_polygon(s, NULL, 4, 0), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_polygon(s, v, 4, 0), 0);
}
END_TEST

/* ------------------------------------------------------------ NFF counts */

/* Parses text with both passes: both must refuse it with RT_ERR_PARSE,
 * name line `line`, leave the capacity zero and the scene empty. */
static void assert_nff_refused(const char *text, int line)
{
    rt_capacity cap, used;
    rt_nff_info info;
    char err[256];
    char want[32];
    rt_scene *s;
    size_t len = strlen(text);
    memset(&cap, 0xff, sizeof cap);
    err[0] = 0;
    ck_assert_msg(rt_nff_capacity(text, len, &cap, err, sizeof err) == RT_ERR_PARSE, "accepted: %s", text);
    snprintf(want, sizeof want, ":%d:", line);
    ck_assert_msg(strstr(err, want) != NULL, "'%s' gave '%s', want line %d", text, err, line);
    ck_assert_uint_eq(cap.triangles, 0);
    ck_assert_uint_eq(cap.polygon_vertices, 0);
    s = test_scene(64);
    memset(&info, 0, sizeof info);
    ck_assert_int_eq(rt_load_nff(s, text, len, "t.nff", 0, NULL, &info), RT_ERR_PARSE);
    ck_assert_int_eq(info.line, line);
    ck_assert_ptr_nonnull(strstr(rt_scene_last_error(s), "t.nff"));
    ck_assert_int_eq(rt_scene_counts(s, &used, NULL), RT_OK);
    ck_assert_uint_eq(used.triangles + used.polygons + used.polygon_vertices + used.materials + used.lights, 0);
}

START_TEST(absurd_nff_counts_are_parse_errors)
{
    assert_nff_refused("p 2000000000\n0 0 0\n1 0 0\n0 1 0\n", 1);
    assert_nff_refused("f 1 1 1 1 0 0 0 0\np 4294967296\n0 0 0\n", 2);
    assert_nff_refused("p 1e30\n", 1);
    assert_nff_refused("p 16777217\n", 1);
    assert_nff_refused("p -3\n0 0 0\n", 1);
    assert_nff_refused("p 2\n0 0 0\n1 0 0\n", 1);
    assert_nff_refused("p 3.5\n0 0 0\n1 0 0\n0 1 0\n", 1);
    assert_nff_refused("p nan\n", 1);
    assert_nff_refused("p\n", 1);
    assert_nff_refused("pp 2000000000\n", 1);
    assert_nff_refused("pp 257\n", 1);
    /* More vertices than the file could hold: refused from its length. */
    assert_nff_refused("\n\np 100\n0 0 0\n1 0 0\n0 1 0\n", 3);
}
END_TEST

START_TEST(nff_numbers_out_of_range_are_parse_errors)
{
    char text[1200];
    assert_nff_refused("s 0 0 0 1e39\n", 1);
    assert_nff_refused("s 0 0 0 -1e39\n", 1);
    assert_nff_refused("s 1e99999999999999 0 0 1\n", 1);
    assert_nff_refused("l 0 0 0 1e40 1 1\n", 1);
    /* 400 digits: the mantissa alone is past double range. */
    memset(text, '9', sizeof text);
    memcpy(text, "s 0 0 0 ", 8);
    text[408] = '\n';
    text[409] = 0;
    assert_nff_refused(text, 1);
    assert_nff_refused("v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 0\nresolution 65537 1\n", 7);
    assert_nff_refused("v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 0\nresolution 1e10 1e10\n", 7);
    assert_nff_refused("v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 0\nresolution 0 0\n", 7);
    assert_nff_refused("v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 0\nresolution 2.5 4\n", 7);
    assert_nff_refused("v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 180\nhither 0\nresolution 4 4\n", 5);
}
END_TEST

/* The NFF resolution limit is the render limit: a file's own size renders. */
START_TEST(nff_resolution_limit_matches_render_limit)
{
    const char *text = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 0\nresolution 65536 1\ns 0 0 0 1\n";
    rt_capacity cap = {0};
    rt_nff_info info;
    rt_camera cam = {0};
    rt_settings st;
    rt_image img;
    float pix[3];
    rt_scene *s;
    ck_assert_int_eq(rt_nff_capacity(text, strlen(text), &cap, NULL, 0), RT_OK);
    ck_assert_uint_le(rt_scene_bytes(&cap), sizeof test_block);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_load_nff(s, text, strlen(text), "r.nff", 0, &cam, &info), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_int_eq(info.width, 65536);
    rt_settings_default(&st);
    img.width = info.width; img.height = info.height; img.pixels = pix;
    ck_assert_int_eq(rt_render_check(s, &cam, &st, &img, NULL, 0), RT_OK);
}
END_TEST

static Suite *limits_suite(void)
{
    Suite *s = suite_create("limits");
    TCase *t = tcase_create("limits");
    tcase_add_test(t, huge_capacities_size_to_zero_or_honestly);
    tcase_add_test(t, every_field_at_max_does_not_wrap);
    tcase_add_test(t, bytes_are_monotonic_near_the_limits);
    tcase_add_test(t, image_sizes_past_the_limits_are_refused);
    tcase_add_test(t, image_sizes_at_the_limits_are_accepted);
    tcase_add_test(t, image_without_pixels_is_invalid);
    tcase_add_test(t, tiles_outside_the_image_are_refused);
    tcase_add_test(t, depth_and_samples_out_of_range_are_refused);
    tcase_add_test(t, unknown_modes_and_bad_floats_are_refused);
    tcase_add_test(t, light_samples_per_light_out_of_range_are_refused);
    tcase_add_test(t, counts_in_calls_out_of_range_are_refused);
    tcase_add_test(t, absurd_nff_counts_are_parse_errors);
    tcase_add_test(t, nff_numbers_out_of_range_are_parse_errors);
    tcase_add_test(t, nff_resolution_limit_matches_render_limit);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(limits_suite)
