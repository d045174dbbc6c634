/* check_image_formats.c -- the image writer's encodings and formats
 * (issue 21): codes against the formulas computed here in double, 16-bit
 * PNG read back through libpng's own reader, OpenEXR read back through
 * the OpenEXR library channel by channel, the layers against rt_pick, and
 * options a format cannot take refused before anything is written. */
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>
#include "check_util.h"
#include "whitted_tools.h"

static double srgb_d(double x)
{
    if (!(x > 0)) return 0;
    if (x >= 1) return 1;
    return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
}

static double clamp01(double x) { return !(x > 0) ? 0 : x > 1 ? 1 : x; }

/* A small image of values that exercise both ends and the middle. */
enum { IW = 7, IH = 5 };
static float test_px[IW * IH * 3];
static rt_image test_image(void)
{
    rt_image img = {IW, IH, test_px};
    int i;
    uint32_t g = 7;
    for (i = 0; i < IW * IH * 3; i++) test_px[i] = (float)(test_urand(&g) * 1.2 - 0.1);
    test_px[0] = 0.078f; test_px[1] = 0.361f; test_px[2] = 0.753f;   /* the SPD sky */
    test_px[3] = NAN; test_px[4] = INFINITY; test_px[5] = -2;
    return img;
}

static char tmpdir[64];
static const char *tmp_path(const char *name)
{
    static char buf[4][128];
    static int k;
    if (!tmpdir[0]) {
        strcpy(tmpdir, "/tmp/check_image_formats.XXXXXX");
        ck_assert_ptr_nonnull(mkdtemp(tmpdir));
    }
    k = (k + 1) & 3;
    snprintf(buf[k], sizeof buf[k], "%s/%s", tmpdir, name);
    return buf[k];
}

START_TEST(linear_8bit_is_the_values_as_they_are)
{
    rt_image img = test_image();
    unsigned char out[IW * IH * 3], s8[IW * IH * 3];
    int i;
    wt_image_to_8bit(&img, WT_ENCODING_LINEAR, out);
    ck_assert_int_eq(out[0], 20);     /* b 0.078 0.361 0.753 -> (20, 92, 192) */
    ck_assert_int_eq(out[1], 92);
    ck_assert_int_eq(out[2], 192);
    ck_assert_int_eq(out[3], 0);      /* NaN */
    ck_assert_int_eq(out[4], 255);    /* +inf */
    ck_assert_int_eq(out[5], 0);      /* negative */
    for (i = 6; i < IW * IH * 3; i++) ck_assert_int_eq(out[i], (int)floor(clamp01(test_px[i]) * 255 + 0.5));
    /* sRGB is the other encoding, unchanged */
    wt_image_to_8bit(&img, WT_ENCODING_SRGB, out);
    wt_image_to_srgb8(&img, s8);
    ck_assert(!memcmp(out, s8, sizeof out));
    ck_assert_str_eq(wt_encoding_name(WT_ENCODING_LINEAR), "linear");
    ck_assert_str_eq(wt_encoding_name(WT_ENCODING_SRGB), "srgb");
}
END_TEST

/* Reads a PNG with libpng's low-level reader, no transformations: the
 * codes as stored. */
static unsigned char *read_png_raw(const char *path, int *w, int *h, int *bits, int *has_srgb)
{
    FILE *f = fopen(path, "rb");
    png_structp png;
    png_infop info;
    unsigned char *data;
    size_t row;
    int y;
    ck_assert_ptr_nonnull(f);
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    info = png_create_info_struct(png);
    ck_assert(!setjmp(png_jmpbuf(png)));
    png_init_io(png, f);
    png_read_info(png, info);
    *w = (int)png_get_image_width(png, info);
    *h = (int)png_get_image_height(png, info);
    *bits = png_get_bit_depth(png, info);
    *has_srgb = png_get_valid(png, info, PNG_INFO_sRGB) != 0;
    ck_assert_int_eq(png_get_color_type(png, info), PNG_COLOR_TYPE_RGB);
    row = png_get_rowbytes(png, info);
    data = malloc(row * (size_t)*h);
    for (y = 0; y < *h; y++) png_read_row(png, data + row * (size_t)y, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(f);
    return data;
}

START_TEST(png_16_bit_both_encodings)
{
    rt_image img = test_image();
    wt_write_options o;
    char err[256];
    int enc;
    for (enc = 0; enc < 2; enc++) {
        int w, h, bits, srgb, i;
        unsigned char *d;
        const char *p = tmp_path("a16.png");
        wt_write_options_default(&o);
        o.bits = 16;
        o.encoding = enc;
        ck_assert_msg(wt_image_write_with(&img, p, &o, err, sizeof err) == 0, "%s", err);
        d = read_png_raw(p, &w, &h, &bits, &srgb);
        ck_assert_int_eq(w, IW);
        ck_assert_int_eq(h, IH);
        ck_assert_int_eq(bits, 16);
        ck_assert_int_eq(srgb, enc == WT_ENCODING_SRGB);   /* linear files carry no colour chunk */
        for (i = 0; i < IW * IH * 3; i++) {
            int code = d[2 * i] << 8 | d[2 * i + 1];
            double v = enc == WT_ENCODING_LINEAR ? clamp01(test_px[i]) : srgb_d(test_px[i]);
            /* float arithmetic in the writer, double here: at most one code apart */
            ck_assert_msg(abs(code - (int)floor(v * 65535 + 0.5)) <= 1, "enc %d value %g: code %d, expected %g", enc,
                          (double)test_px[i], code, v * 65535);
        }
        free(d);
    }
}
END_TEST

START_TEST(png_8_bit_linear_and_ppm_16)
{
    rt_image img = test_image();
    wt_write_options o;
    char err[256];
    unsigned char *d, codes[IW * IH * 3];
    int w, h, bits, srgb, i;
    FILE *f;
    char hdr[32];
    const char *p = tmp_path("l8.png");
    wt_write_options_default(&o);
    o.encoding = WT_ENCODING_LINEAR;
    ck_assert_int_eq(wt_image_write_with(&img, p, &o, err, sizeof err), 0);
    d = read_png_raw(p, &w, &h, &bits, &srgb);
    wt_image_to_8bit(&img, WT_ENCODING_LINEAR, codes);
    ck_assert_int_eq(bits, 8);
    ck_assert_int_eq(srgb, 0);
    ck_assert(!memcmp(d, codes, sizeof codes));
    free(d);
    /* the default writer is still 8-bit sRGB, tagged */
    p = tmp_path("s8.png");
    ck_assert_int_eq(wt_image_write(&img, p, err, sizeof err), 0);
    d = read_png_raw(p, &w, &h, &bits, &srgb);
    wt_image_to_srgb8(&img, codes);
    ck_assert_int_eq(srgb, 1);
    ck_assert(!memcmp(d, codes, sizeof codes));
    free(d);
    /* PPM, 16 bits: maxval 65535, big-endian */
    p = tmp_path("l16.ppm");
    o.bits = 16;
    ck_assert_int_eq(wt_image_write_with(&img, p, &o, err, sizeof err), 0);
    f = fopen(p, "rb");
    ck_assert_ptr_nonnull(f);
    ck_assert_ptr_nonnull(fgets(hdr, sizeof hdr, f));
    ck_assert_str_eq(hdr, "P6\n");
    ck_assert_ptr_nonnull(fgets(hdr, sizeof hdr, f));
    ck_assert_str_eq(hdr, "7 5\n");
    ck_assert_ptr_nonnull(fgets(hdr, sizeof hdr, f));
    ck_assert_str_eq(hdr, "65535\n");
    for (i = 0; i < IW * IH * 3; i++) {
        int hi = fgetc(f), lo = fgetc(f);
        ck_assert_int_eq(hi << 8 | lo, (int)floor(clamp01(test_px[i]) * 65535 + 0.5));
    }
    ck_assert_int_eq(fgetc(f), EOF);
    fclose(f);
}
END_TEST

START_TEST(options_a_format_cannot_take)
{
    rt_image img = test_image();
    wt_write_options o;
    char err[256];
    float layer[IW * IH];
    struct stat sb;
    wt_write_options_default(&o);
    o.bits = 16;
    ck_assert_int_eq(wt_image_write_with(&img, tmp_path("x.pfm"), &o, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "16 bits is for .png and .ppm"));
    ck_assert_int_eq(wt_image_check_path_with(tmp_path("x.pfm"), &o, err, sizeof err), -1);
    o.bits = 12;
    ck_assert_int_eq(wt_image_write_with(&img, tmp_path("x.png"), &o, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "bits must be 8 or 16"));
    wt_write_options_default(&o);
    o.encoding = 7;
    ck_assert_int_eq(wt_image_write_with(&img, tmp_path("x.png"), &o, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "unknown encoding"));
    wt_write_options_default(&o);
    o.depth = layer;
    ck_assert_int_eq(wt_image_write_with(&img, tmp_path("x.png"), &o, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "need an .exr file"));
    ck_assert_int_eq(wt_image_check_path_with(tmp_path("x.ppm"), &o, err, sizeof err), -1);
    /* nothing was written by any of them */
    ck_assert_int_ne(stat(tmp_path("x.pfm"), &sb), 0);
    ck_assert_int_ne(stat(tmp_path("x.png"), &sb), 0);
    ck_assert_int_ne(stat(tmp_path("x.ppm"), &sb), 0);
    ck_assert_int_eq(wt_image_check_path("/nonexistent-dir/x.png", err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "does not exist"));
    ck_assert_int_eq(wt_image_check_path(tmp_path("x.tiff"), err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "unknown image format '.tiff'"));
    ck_assert_int_eq(wt_image_check_path(tmp_path("x.exr"), err, sizeof err), wt_exr_available() ? 0 : -1);
}
END_TEST

/* The EXR file holds exactly the floats given, channel by channel, as
 * the OpenEXR library reads them back. */
START_TEST(exr_round_trip_channel_by_channel)
{
    rt_image img = test_image();
    wt_write_options o;
    char err[256];
    float depth[IW * IH], normal[IW * IH * 3], id[IW * IH];
    static const char *const names[] = {"R", "G", "B", "Z", "N.X", "N.Y", "N.Z", "id"};
    int i, c;
    const char *p = tmp_path("a.exr");
    if (!wt_exr_available()) {
        wt_write_options_default(&o);
        ck_assert_int_eq(wt_image_write_with(&img, p, &o, err, sizeof err), -1);
        ck_assert_ptr_nonnull(strstr(err, "no OpenEXR support"));
        return;
    }
    for (i = 0; i < IW * IH; i++) {
        depth[i] = i % 5 == 0 ? INFINITY : 0.25f * (float)i + 1e-3f;
        normal[3 * i] = (float)i / 100.0f; normal[3 * i + 1] = -1.0f / (float)(i + 1); normal[3 * i + 2] = 0.5f;
        id[i] = i % 3 == 0 ? -1.0f : (float)(i * 1000);
    }
    wt_write_options_default(&o);
    o.depth = depth; o.normal = normal; o.object = id;
    /* encoding and bits do not touch the floats */
    o.encoding = WT_ENCODING_LINEAR;
    ck_assert_msg(wt_image_write_with(&img, p, &o, err, sizeof err) == 0, "%s", err);
    for (c = 0; c < 8; c++) {
        int32_t w = 0, h = 0;
        float *got = NULL;
        ck_assert_msg(wt_exr_read_channel(p, names[c], &w, &h, &got, err, sizeof err) == 0, "%s", err);
        ck_assert_int_eq(w, IW);
        ck_assert_int_eq(h, IH);
        for (i = 0; i < IW * IH; i++) {
            float want = c < 3 ? test_px[3 * i + c] : c == 3 ? depth[i] : c < 7 ? normal[3 * i + c - 4] : id[i];
            ck_assert_msg(!memcmp(&got[i], &want, sizeof want) || (isnan(got[i]) && isnan(want)),
                          "channel %s pixel %d: %g != %g", names[c], i, (double)got[i], (double)want);
        }
        free(got);
    }
    /* without layers there is no Z */
    wt_write_options_default(&o);
    ck_assert_int_eq(wt_image_write_with(&img, p, &o, err, sizeof err), 0);
    {
        int32_t w, h;
        float *got = NULL;
        ck_assert_int_eq(wt_exr_read_channel(p, "Z", &w, &h, &got, err, sizeof err), -1);
        ck_assert_ptr_nonnull(strstr(err, "no such channel"));
        ck_assert_int_eq(wt_exr_read_channel(tmp_path("missing.exr"), "R", &w, &h, &got, err, sizeof err), -1);
    }
}
END_TEST

/* rt_render_layers against rt_pick, pixel by pixel (the same ray, traced
 * through another entry point). */
START_TEST(layers_match_pick)
{
    enum { W = 40, H = 30 };
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    rt_camera cam = {0};
    rt_settings st;
    float depth[W * H], normal[W * H * 3];
    int32_t obj[W * H];
    int x, y, hits = 0, misses = 0;
    ck_assert_int_eq(rt_builtin_capacity("default", &cap), RT_OK);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_load_builtin(s, "default", &cam), RT_OK);
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render_layers(s, &cam, &st, W, H, 0, 0, W, H, depth, NULL, NULL), RT_ERR_NOT_COMMITTED);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam.at.y += 1.5f;   /* so that some of the sky is in view */
    ck_assert_int_eq(rt_render_layers(s, &cam, &st, W, H, 0, 0, W, H, depth, normal, obj), RT_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            rt_hit h;
            int k = y * W + x;
            rt_status e = rt_pick(s, &cam, W, H, x, y, &h);
            if (e == RT_MISS) {
                ck_assert(isinf(depth[k]) && depth[k] > 0);
                ck_assert_int_eq(obj[k], -1);
                ck_assert(normal[3 * k] == 0 && normal[3 * k + 1] == 0 && normal[3 * k + 2] == 0);
                misses++;
                continue;
            }
            ck_assert_int_eq(e, RT_HIT);
            ck_assert(depth[k] == h.t);
            ck_assert_int_eq(obj[k], h.object);
            ck_assert(normal[3 * k] == h.normal.x && normal[3 * k + 1] == h.normal.y && normal[3 * k + 2] == h.normal.z);
            hits++;
        }
    ck_assert_int_gt(hits, 0);
    ck_assert_int_gt(misses, 0);
    /* a region writes only itself; arrays may be NULL, not all */
    for (x = 0; x < W * H; x++) obj[x] = 12345;
    ck_assert_int_eq(rt_render_layers(s, &cam, &st, W, H, 5, 6, 9, 8, NULL, NULL, obj), RT_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            int inside = x >= 5 && x < 9 && y >= 6 && y < 8;
            ck_assert(inside ? obj[y * W + x] != 12345 : obj[y * W + x] == 12345);
        }
    ck_assert_int_eq(rt_render_layers(s, &cam, &st, W, H, 0, 0, W, H, NULL, NULL, NULL), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_render_layers(s, &cam, &st, W, H, 0, 0, W + 1, H, depth, NULL, NULL), RT_ERR_RANGE);
}
END_TEST

START_TEST(scene_bounds)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.5f);
    rt_vec3 lo = V(9, 9, 9), hi = V(9, 9, 9), tri[3];
    rt_scene_add_material(s, &m);
    rt_scene_add_plane(s, V(0, -100, 0), V(0, 1, 0), 0);
    ck_assert_int_eq(rt_scene_bounds(s, &lo, &hi), RT_ERR_DEGENERATE);   /* planes only */
    ck_assert(lo.x == 9 && hi.z == 9);
    rt_scene_add_sphere(s, V(1, 2, 3), 0.5f, 0, 0);
    tri[0] = V(-4, 0, 0); tri[1] = V(0, 5, 0); tri[2] = V(0, 0, 6);
    rt_scene_add_triangle(s, tri, NULL, 0);
    ck_assert_int_eq(rt_scene_bounds(s, &lo, &hi), RT_OK);
    /* the exact box is [-4, 0, 0] .. [1.5, 5, 6]; padding is a few ulps */
    ck_assert_float_eq_tol(lo.x, -4, 1e-4f); ck_assert_float_eq_tol(lo.y, 0, 1e-4f); ck_assert_float_eq_tol(lo.z, 0, 1e-4f);
    ck_assert_float_eq_tol(hi.x, 1.5f, 1e-4f); ck_assert_float_eq_tol(hi.y, 5, 1e-4f); ck_assert_float_eq_tol(hi.z, 6, 1e-4f);
    ck_assert(lo.x <= -4 && lo.y <= 0 && hi.x >= 1.5f && hi.y >= 5 && hi.z >= 6);
    ck_assert_int_eq(rt_scene_bounds(NULL, &lo, &hi), RT_ERR_INVALID_ARG);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("image_formats");
    TCase *t = tcase_create("image_formats");
    tcase_add_test(t, linear_8bit_is_the_values_as_they_are);
    tcase_add_test(t, png_16_bit_both_encodings);
    tcase_add_test(t, png_8_bit_linear_and_ppm_16);
    tcase_add_test(t, options_a_format_cannot_take);
    tcase_add_test(t, exr_round_trip_channel_by_channel);
    tcase_add_test(t, layers_match_pick);
    tcase_add_test(t, scene_bounds);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(suite)
