/* decimal.c -- decimal text to float, exactly as (float)strtod gives it,
 * fast on the short numbers scene files are made of.
 *
 * The digits go into a 64-bit integer; when there are at most 19 of them,
 * the integer is at most 2^53 and the decimal exponent within +-22, both
 * it and the power of ten are exact doubles and one multiplication or
 * division rounds the exact value once: the correctly rounded double
 * (Clinger, "How to read floating point numbers accurately", PLDI 1990).
 * Every other number (long mantissas, large exponents) is rewritten as
 * its significant digits and an exponent, "DDDeE", and handed to strtod:
 * no decimal point, so no locale's, and a NUL the text need not have. */
#include <stdint.h>
#include <stdlib.h>
#include "util.h"

/* 10^0 .. 10^22 are exact in double. */
const double rti_pow10_exact[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                       1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* Significant digits strtod is given: a double's rounding can depend on
 * up to 767 of them (the longest exact halfway point); past KEEP, the
 * dropped digits only matter as "some non-zero one follows", which a
 * final 1 says. */
#define KEEP 780

static int is_digit(char c) { return (unsigned)(c - '0') < 10u; }

/* The slow, exact reading of the digits in [p, q) (digits, point,
 * digits), times 10^e10, unsigned. */
static double exact(const char *p, const char *q, long long e10)
{
    char buf[KEEP + 32];
    size_t n = 0, k;
    long long e = e10, sig = 0;
    int sticky = 0, seen = 0;
    for (; p < q; p++) {
        if (*p == '.') continue;
        if (!is_digit(*p)) continue;    /* the sign */
        if (!seen && *p == '0') continue;
        seen = 1;
        if (sig < KEEP) buf[n++] = *p;
        else if (*p != '0') sticky = 1;
        sig++;
    }
    if (!seen) return 0.0;
    /* value = kept digits * 10^(e + digits dropped) (+ a little: sticky) */
    if (sig > KEEP) e += sig - KEEP;
    if (sticky) { buf[n++] = '1'; e--; }
    /* Beyond +-(KEEP + 2000) every reading is 0 or infinity already. */
    if (e > 3000) e = 3000;
    if (e < -3000) e = -3000;
    buf[n++] = 'e';
    if (e < 0) { buf[n++] = '-'; e = -e; }
    {
        char d[8];
        k = 0;
        do { d[k++] = (char)('0' + e % 10); e /= 10; } while (e);
        while (k) buf[n++] = d[--k];
    }
    buf[n] = 0;
    return strtod(buf, NULL);
}

/* A run of digits at *qp: the mantissa m times 10 per digit plus it (it
 * wraps past 19 digits, which then take the exact way); their count.
 * Byte by byte: eight at a time in a 64-bit word (Lemire's trick) measured
 * slower on scene files' short numbers. */
static inline long long digit_run(const char **qp, const char *end, uint64_t *m)
{
    const char *q = *qp, *start = q;
    uint64_t v = *m;
    while (q < end && is_digit(*q)) v = v * 10 + (uint64_t)(*q++ - '0');
    *qp = q;
    *m = v;
    return q - start;
}

size_t rti_decimal_float(const char *p, const char *end, float *out)
{
    const char *q = p, *digits, *mend;
    uint64_t m = 0;
    long long nd, frac = 0, e = 0;
    int neg = 0;
    double v;
    if (q < end && (*q == '+' || *q == '-')) neg = *q++ == '-';
    digits = q;
    nd = digit_run(&q, end, &m);
    if (q < end && *q == '.') {
        q++;
        frac = digit_run(&q, end, &m);
        nd += frac;
    }
    if (!nd) return 0;
    mend = q;
    if (q < end && (*q == 'e' || *q == 'E')) {
        const char *r = q + 1;
        int eneg = 0, ed = 0;
        if (r < end && (*r == '+' || *r == '-')) eneg = *r++ == '-';
        /* Saturates far beyond any exponent that is not 0 or infinity. */
        while (r < end && is_digit(*r)) { if (e < 100000000) e = e * 10 + (*r - '0'); r++; ed++; }
        if (!ed) return 0;
        if (eneg) e = -e;
        q = r;
    }
    e -= frac;
    if (nd <= 19 && m <= ((uint64_t)1 << 53) && e >= -22 && e <= 22)
        v = e >= 0 ? (double)(int64_t)m * rti_pow10_exact[e] : (double)(int64_t)m / rti_pow10_exact[-e];
    else if (nd <= 19 && m == 0)
        v = 0;
    else
        v = exact(digits, mend, e);
    *out = (float)(neg ? -v : v);
    return (size_t)(q - p);
}
