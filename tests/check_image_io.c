/* check_image_io.c -- the 8-bit sRGB conversion against the transfer
 * function it stands for: every code boundary, a sweep of float bit
 * patterns, the special values, and the IEC 61966-2-1 formula in double. */
#include <stdint.h>
#include "check_util.h"
#include "whitted_tools.h"

#define SWEEP_STRIDE 251u   /* bit-pattern step: 4.2 million floats in [0, 1] */
#define BATCH (3 * 65536)

/* The definition wt_image_to_srgb8 promises to match bit for bit. */
static int code_of(float x) { return (int)(unsigned char)(wt_srgb_encode(x) * 255.0f + 0.5f); }

static double srgb_double(double x)
{
    if (!(x > 0)) return 0;
    if (x >= 1) return 1;
    return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
}

static float float_of_bits(uint32_t b)
{
    float f;
    memcpy(&f, &b, sizeof f);
    return f;
}

static uint32_t bits_of(float f)
{
    uint32_t b;
    memcpy(&b, &f, sizeof b);
    return b;
}

/* Converts n values (n a multiple of 3) and checks each against code_of
 * and, within one code, the double formula; returns n. */
static long check_batch(const float *x, int n)
{
    static float px[BATCH];
    static unsigned char out[BATCH];
    rt_image img;
    int i;
    memcpy(px, x, (size_t)n * sizeof *px);
    img.width = n / 3; img.height = 1; img.pixels = px;
    wt_image_to_srgb8(&img, out);
    for (i = 0; i < n; i++) {
        int want = code_of(x[i]), d = (int)floor(srgb_double(x[i]) * 255.0 + 0.5);
        if (out[i] != want)
            ck_abort_msg("x = %a (bits %08x): code %d, the formula gives %d", (double)x[i], (unsigned)bits_of(x[i]),
                         out[i], want);
        ck_assert_int_le(abs(out[i] - d), 1);
    }
    return n;
}

/* 64 floats either side of each boundary, placed by the inverse transfer
 * function in double: an edge off by one ULP is caught.  The window must
 * hold the boundary of the float formula too, or the test proves nothing. */
START_TEST(every_code_boundary)
{
    static float x[255 * 128];      /* a multiple of 3 */
    int k, j;
    for (k = 1; k < 256; k++) {
        double y = (k - 0.5) / 255.0;
        uint32_t b = bits_of((float)(y <= 0.04045 ? y / 12.92 : pow((y + 0.055) / 1.055, 2.4)));
        float *w = x + 128 * (k - 1);
        for (j = 0; j < 128; j++) w[j] = float_of_bits(b - 64 + (uint32_t)j);
        ck_assert_int_lt(code_of(w[0]), k);
        ck_assert_int_ge(code_of(w[127]), k);
    }
    check_batch(x, 255 * 128);
}
END_TEST

START_TEST(sweep_of_bit_patterns)
{
    float x[BATCH];
    uint32_t b;
    int n = 0;
    long checked = 0;
    for (b = 0; b <= 0x3f800000u + 4096u * SWEEP_STRIDE; b += SWEEP_STRIDE) {
        x[n++] = float_of_bits(b);
        if (n == BATCH) { checked += check_batch(x, n); n = 0; }
    }
    n -= n % 3;
    checked += check_batch(x, n);
    ck_assert_int_gt(checked, 4000000);
}
END_TEST

START_TEST(special_values)
{
    float x[12] = {0.0f, -0.0f, -1.0f, NAN, -NAN, INFINITY, -INFINITY, 1.0f, 2.0f, 1e-45f, 0.5f, 1e30f};
    unsigned char want[12] = {0, 0, 0, 0, 0, 255, 0, 255, 255, 0, 188, 255}, out[12];
    rt_image img;
    int i;
    img.width = 4; img.height = 1; img.pixels = x;
    wt_image_to_srgb8(&img, out);
    for (i = 0; i < 12; i++) ck_assert_int_eq(out[i], want[i]);
    /* 0.5 linear is 0.7354 in sRGB: 187.5 -> 188 (IEC 61966-2-1). */
    ck_assert_int_eq((int)floor(srgb_double(0.5) * 255.0 + 0.5), 188);
}
END_TEST

static Suite *image_io_suite(void)
{
    Suite *s = suite_create("image_io");
    TCase *t = tcase_create("srgb8");
    tcase_set_timeout(t, 60);
    tcase_add_test(t, every_code_boundary);
    tcase_add_test(t, sweep_of_bit_patterns);
    tcase_add_test(t, special_values);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(image_io_suite)
