/* check_decimal.c -- the scene files' number reader (src/decimal.c)
 * against the C library's strtod, narrowed to float: every reading equal
 * bit for bit, on random numbers of every length and exponent, on the
 * halfway cases where a double's rounding turns, and on long numbers
 * whose last digit decides.  Uses src/util.h (static library only). */
#include <stdlib.h>
#include <string.h>
#include "check_util.h"
#include "util.h"

static uint32_t rng_state = 12345u;
static uint32_t next(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return rng_state;
}

/* The text as both read it: our reader, and strtod on a NUL-terminated
 * copy (C locale: the test never calls setlocale). */
static void agree(const char *text)
{
    size_t n = strlen(text), k;
    float ours = 12345.0f, want;
    char *end;
    double d = strtod(text, &end);
    uint32_t a, b;
    want = (float)d;
    k = rti_decimal_float(text, text + n, &ours);
    ck_assert_msg(k == (size_t)(end - text), "'%s': read %zu characters, strtod %zu", text, k,
                  (size_t)(end - text));
    memcpy(&a, &ours, 4);
    memcpy(&b, &want, 4);
    ck_assert_msg(a == b, "'%s': %.9g (0x%08x), strtod gives %.9g (0x%08x)", text, (double)ours, (unsigned)a,
                  (double)want, (unsigned)b);
    /* In the middle of a file: more text after it, read eight bytes at a
     * time; the same reading, the same end. */
    if (n < 4000) {
        static char more[4100];
        float again = 0;
        memcpy(more, text, n);
        memcpy(more + n, " 12345678\n9 x 12345678", 22);
        k = rti_decimal_float(more, more + n + 22, &again);
        ck_assert_msg(k == (size_t)(end - text) && memcmp(&again, &ours, 4) == 0, "'%s' followed by text: read %zu",
                      text, k);
        /* The inline reader the loader uses (util.h), with room after the
         * text for its eight-byte reads; followed by a blank, a letter (not x: strtod reads 0x as hex), a
         * point, a second sign or ':' and '?' (which only differ from
         * digits in their low four bits), it reads just as far. */
        {
            static const char *after[6] = {" 12345678 9 x 12345678 1.5 2.5 3.5 4.5 5.5 6.5 7.5 8.5\n",
                                           "q12345678 9 x 12345678 1.5 2.5 3.5 4.5 5.5 6.5 7.5 8.5\n",
                                           ".12345678 9 x 12345678 1.5 2.5 3.5 4.5 5.5 6.5 7.5 8.5\n",
                                           "-12345678 9 x 12345678 1.5 2.5 3.5 4.5 5.5 6.5 7.5 8.5\n",
                                           ":;<=>?:;<=>? 9 x 12345678 1.5 2.5 3.5 4.5 5.5 6.5 7.5 8.5\n",
                                           "? 12345678 9 x 12345678 1.5 2.5 3.5 4.5 5.5 6.5 7.5 8.5\n"};
            int j;
            for (j = 0; j < 6; j++) {
                size_t m = strlen(after[j]);
                char *ne;
                float want2;
                memcpy(more + n, after[j], m);
                more[n + m] = 0;
                want2 = (float)strtod(more, &ne);
                again = 12345.0f;
                k = rti_decimal_float_short(more, more + n + m, &again);
                ck_assert_msg(k == (size_t)(ne - more), "'%s' then '%c': short reader read %zu, strtod %zu", text,
                              after[j][0], k, (size_t)(ne - more));
                memcpy(&a, &again, 4);
                memcpy(&b, &want2, 4);
                ck_assert_msg(!k || a == b, "'%s' then '%c': short reader %.9g, strtod %.9g", text, after[j][0],
                              (double)again, (double)want2);
            }
        }
    }
}

/* A random number of the grammar: sign, up to 30 digits with the point
 * anywhere, an exponent of either sign. */
static void random_number(char *buf)
{
    size_t n = 0;
    int digits = 1 + (int)(next() % 30), point = (int)(next() % (uint32_t)(digits + 2)) - 1, i;
    uint32_t sign = next() % 3;
    if (sign == 1) buf[n++] = '-';
    if (sign == 2) buf[n++] = '+';
    if (point == -1) point = digits; /* no point */
    for (i = 0; i < digits; i++) {
        if (i == point && point < digits) buf[n++] = '.';
        /* runs of zeros and nines, where carries and ties live */
        buf[n++] = (char)('0' + (next() % 4 == 0 ? (next() % 2 ? 0 : 9) : next() % 10));
    }
    if (next() % 2) {
        int e = (int)(next() % 90) - 45;
        if (next() % 8 == 0) e = (int)(next() % 800) - 400;
        n += (size_t)sprintf(buf + n, "%c%s%d", next() % 2 ? 'e' : 'E', e >= 0 && next() % 2 ? "+" : "", e);
    }
    buf[n] = 0;
}

START_TEST(random_numbers_read_as_strtod_reads_them)
{
    char buf[64];
    int i;
    for (i = 0; i < 200000; i++) {
        random_number(buf);
        agree(buf);
    }
}
END_TEST

/* Short decimals as scene files write them (%g, %.6f): the fast path. */
START_TEST(short_decimals_read_as_strtod_reads_them)
{
    char buf[64];
    int i;
    for (i = 0; i < 150000; i++) {
        float f;
        uint32_t bits = next();
        memcpy(&f, &bits, 4);
        if (!isfinite(f)) continue;
        sprintf(buf, i % 3 == 0 ? "%g" : i % 3 == 1 ? "%.9g" : "%.6f", (double)f);
        agree(buf);
        sprintf(buf, "%.17g", (double)f * 1.0000001);
        agree(buf);
    }
}
END_TEST

/* Halfway between two doubles (and between two floats), exactly and a
 * hair to either side, written out in full: 2^-1075-spaced ties need up to
 * 767 digits, and the last one decides. */
START_TEST(halfway_cases_and_long_numbers)
{
    static const char *const fixed[] = {
        "0", "-0", "+0", "0.0", "-0.000", "0e999", "-0e-999", ".5", "-.5", "5.", "00001.2500", "1e0",
        "9007199254740992", "9007199254740993", "9007199254740994", "9007199254740995",
        "18446744073709551615", "18446744073709551616", "1000000000000000000000", "10000000000000000000000",
        "123456789012345678901234567890", "0.1", "0.2", "0.3", "1e22", "1e23", "1e-22", "1e-23",
        "3.4028234663852886e38", "3.4028235677973366e38", "3.4028236e38", "1e39", "-1e39",
        "1.17549435e-38", "1.4e-45", "7.0064923216240854e-46", "7.006492321624086e-46", "1e-46",
        "2.2250738585072011e-308", "2.2250738585072012e-308", "4.9406564584124654e-324", "1e-400",
        "1e400", "1e100000000000", "1e-100000000000", "0.000000000000000000000000000001",
        "16777217", "16777217.000000000000000000001", "16777216.999999999999999999999",
        "0.100000001490116119384765625", "0.1000000014901161193847656250000000000001",
        "0.1000000014901161193847656249999999999999",
        /* 1 + 2^-24, the tie between 1 and the next float, and a hair
         * above it: the double rounds to the tie, the float to 1 */
        "1.000000059604644775390625", "1.00000005960464477539062500000000000000001",
        "1.00000005960464477539062501", "1.0000000596046448", "1.0000000596046447"};
    char *big = malloc(4000);
    size_t i;
    int k;
    for (i = 0; i < sizeof fixed / sizeof fixed[0]; i++) agree(fixed[i]);
    ck_assert_ptr_nonnull(big);
    /* 2^53 + 1 (a double tie) padded with zeros, then a final 1 that
     * breaks the tie upwards; with and without it. */
    for (k = 0; k < 3; k++) {
        size_t n = (size_t)sprintf(big, "9007199254740993.");
        memset(big + n, '0', 1500);
        n += 1500;
        if (k == 1) big[n++] = '1';
        if (k == 2) { memset(big, '0', 1); }
        big[n] = 0;
        agree(big);
    }
    /* 1 + 2^-53 in full (53 digits after the point), then variations. */
    {
        const char *tie = "1.00000000000000011102230246251565404236316680908203125";
        sprintf(big, "%s", tie);
        agree(big);
        sprintf(big, "%s00000000000000000000000000000000000000000001", tie);
        agree(big);
        sprintf(big, "%.54s", tie);
        agree(big);
    }
    /* Half the smallest double, 2^-1075 = 5^1075 / 10^1075, written out
     * (752 significant digits), and the neighbours of its last digit. */
    {
        static unsigned char d[800];
        size_t nd = 1, n, j;
        int p;
        d[0] = 1; /* little-endian decimal digits of 5^p */
        for (p = 0; p < 1075; p++) {
            unsigned c = 0;
            for (j = 0; j < nd; j++) { c += 5u * d[j]; d[j] = (unsigned char)(c % 10); c /= 10; }
            while (c) { d[nd++] = (unsigned char)(c % 10); c /= 10; }
        }
        ck_assert_uint_eq(nd, 752);
        n = (size_t)sprintf(big, "0.");
        memset(big + n, '0', 1075 - nd);
        n += 1075 - nd;
        for (j = nd; j-- > 0;) big[n++] = (char)('0' + d[j]);
        big[n] = 0;
        agree(big);
        big[n - 1]++;
        agree(big);
        big[n - 1] -= 2;
        agree(big);
        big[n - 1]++;
        sprintf(big + n, "e-%d", 0);
        agree(big);
    }
    /* 5000 digits of random noise with the point in the middle. */
    for (k = 0; k < 200; k++) {
        size_t n = 0, len = 1 + next() % 3000, j;
        for (j = 0; j < len; j++) {
            if (j == len / 2) big[n++] = '.';
            big[n++] = (char)('0' + (k % 2 ? next() % 10 : (j < 5 ? next() % 10 : 0)));
        }
        n += (size_t)sprintf(big + n, "e%d", (int)(next() % 700) - 350 - (int)len / 2);
        big[n] = 0;
        agree(big);
    }
    free(big);
}
END_TEST

/* Numbers at the turning points of (float)strtod: H, halfway between a
 * float tie F (halfway between two floats, itself a double) and the next
 * double up.  Exactly H, the double is F (ties to even) and the float F's
 * even neighbour; a hair above, the double is past F and the float
 * rounds up.  H = N 2^(s-53), N = (2 m + 1) 2^29 + 1, written out in full
 * (N 5^k / 10^k for k = 53 - s > 0): up to 150 digits, the last one
 * deciding, or one past 900 zeros; and near 2^53..2^63, integers of 17-20 digits, where the fast
 * path ends. */
static void halfway_text(uint64_t n, int s, int variant, char *out)
{
    unsigned char d[400];
    size_t nd = 0, o = 0, j;
    int k = 53 - s, i;
    while (n) { d[nd++] = (unsigned char)(n % 10); n /= 10; }
    for (i = 0; i < (k > 0 ? k : -k); i++) {
        unsigned c = 0, f = k > 0 ? 5u : 2u;
        for (j = 0; j < nd; j++) { c += f * d[j]; d[j] = (unsigned char)(c % 10); c /= 10; }
        while (c) { d[nd++] = (unsigned char)(c % 10); c /= 10; }
    }
    if (k < 0) k = 0;
    /* digits d[nd-1..0], the point k from the right */
    if ((size_t)k >= nd) {
        out[o++] = '0';
        out[o++] = '.';
        for (j = 0; j < (size_t)k - nd; j++) out[o++] = '0';
    }
    for (j = nd; j-- > 0;) {
        out[o++] = (char)('0' + d[j]);
        if (j == (size_t)k && j) out[o++] = '.';
    }
    if (variant == 1) { if (!k) out[o++] = '.'; memcpy(out + o, "0000001", 7); o += 7; }
    if (variant == 3) {
        /* a hair above H past strtod's 780 digits: only the sticky 1 says it */
        if (!k) out[o++] = '.';
        memset(out + o, '0', 900);
        o += 900;
        out[o++] = '1';
    }
    if (variant == 2) {
        /* H minus a hair: the last digit (odd N: a 5, or for k = 0 any)
         * one lower, then nines */
        if (out[o - 1] > '0') { out[o - 1]--; if (!k) out[o++] = '.'; memcpy(out + o, "999999", 6); o += 6; }
    }
    out[o] = 0;
}

START_TEST(float_turning_points)
{
    char buf[2048];
    int i, v;
    for (i = 0; i < 20000; i++) {
        uint64_t m = (1u << 23) | (next() & 0x7fffffu);
        int s = i % 2 ? (int)(next() % 247) - 126 : 53 + (int)(next() % 11);
        uint64_t n = ((2 * m + 1) << 29) + 1;
        for (v = 0; v < 4; v++) {
            halfway_text(n, s, v, buf);
            agree(buf);
        }
    }
    agree("9007199791611904.9");
    agree("9007199791611905.1");
    agree("9007199791611905");
}
END_TEST

/* The reader on the first n characters of s: one pointer into one array
 * (two equal string literals need not be one array). */
static size_t read_prefix(const char *s, size_t n, float *f)
{
    return rti_decimal_float(s, s + n, f);
}

/* The reader stops where the grammar does and never reads past end. */
START_TEST(grammar_and_bounds)
{
    float f = 7;
    ck_assert_uint_eq(read_prefix("", 0, &f), 0);
    ck_assert_uint_eq(read_prefix("-", 1, &f), 0);
    ck_assert_uint_eq(read_prefix(".", 1, &f), 0);
    ck_assert_uint_eq(read_prefix("e5", 2, &f), 0);
    ck_assert_uint_eq(read_prefix("1e", 2, &f), 0);   /* an exponent needs digits */
    ck_assert_uint_eq(read_prefix("1e+", 3, &f), 0);
    ck_assert(f == 7);
    ck_assert_uint_eq(read_prefix("123456", 3, &f), 3);
    ck_assert(f == 123);
    ck_assert_uint_eq(read_prefix("2.5e3x", 6, &f), 5);
    ck_assert(f == 2500);
    ck_assert_uint_eq(read_prefix("1.5e9", 4, &f), 0); /* "1.5e" */
    ck_assert_uint_eq(read_prefix("0x10", 4, &f), 1);   /* no hex */
    ck_assert(f == 0);
    /* Every byte that is not a digit ends a run, at each place of the
     * eight-byte window and after it. */
    {
        char t[32];
        int c, at;
        for (c = 0; c < 256; c++) {
            if (c >= '0' && c <= '9') continue;
            for (at = 1; at < 12; at++) {
                memcpy(t, "12345678901234567890", 20);
                t[at] = (char)c;
                ck_assert_uint_eq(rti_decimal_float(t, t + 20, &f), (c == '.' || c == 'e' || c == 'E' ? 20u : (size_t)at));
            }
        }
    }
}
END_TEST

static Suite *decimal_suite(void)
{
    Suite *s = suite_create("decimal");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, random_numbers_read_as_strtod_reads_them);
    tcase_add_test(tc, short_decimals_read_as_strtod_reads_them);
    tcase_add_test(tc, halfway_cases_and_long_numbers);
    tcase_add_test(tc, float_turning_points);
    tcase_add_test(tc, grammar_and_bounds);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(decimal_suite)
