/* util.h -- the bottom layer: build knobs, vector algebra, messages.
 * Depends on nothing but libc. */
#ifndef WHITTED_UTIL_H
#define WHITTED_UTIL_H

#include "config.h"
#include "vec.h"

#include <stdarg.h>
#include <stdint.h>
#include <string.h>

/* ---- small helpers */
void rti_msg_printf(char *msg, size_t size, const char *fmt, ...);

/* ---- decimal.c: the decimal number at p (before end; no NUL needed):
 * [sign] digits [. digits] [e [sign] digits], or [sign] . digits ...;
 * *out = (float)strtod of it, bit for bit, in any locale.  The characters
 * read, 0 if p does not start with one (nothing written then). */
size_t rti_decimal_float(const char *p, const char *end, float *out);

/* 10^0 .. 10^22, exact in double (decimal.c). */
extern const double rti_pow10_exact[23];

/* rti_decimal_float, inline for the numbers scene files are made of:
 * [-] digits [. digits], at most 19 digits in all, their integer at most
 * 2^53, at most 8 after the point, and at least 48 bytes before end.
 * That is Clinger's exact case of decimal.c, taken the same way (one
 * correctly rounded division), so the same float; any other text goes
 * to rti_decimal_float.  The digits after the point are read eight bytes
 * at a time (Lemire's SWAR: a mask finds the first non-digit, three
 * multiplications make the integer): about 20% faster than byte by byte
 * on parse_bench's "%.6f" numbers.  No end test per byte: the margin
 * bounds what is read (1 + 20 + 1 + 9 + 1 bytes at most). */
#define ONES_U64 ((uint64_t)0x0101010101010101u)
static inline size_t rti_decimal_float_short(const char *p, const char *end, float *out)
{
    static const uint64_t pow10_u64[9] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};
    const char *q = p;
    uint64_t m = 0;
    int neg, nd, frac = 0;
    double v;
    if (end - p < 48) return rti_decimal_float(p, end, out);
    neg = *q == '-';
    q += neg;
    /* the first digit apart: most numbers have one before the point */
    nd = (unsigned)(*q - '0') < 10u;
    if (nd) {
        m = (uint64_t)(*q++ - '0');
        for (; nd < 20 && (unsigned)(*q - '0') < 10u; nd++) m = m * 10 + (uint64_t)(*q++ - '0');
    }
    if (*q == '.') {
        uint64_t w, x, non_digit;
        int d;
        q++;
        memcpy(&w, q, 8);
        /* bytes '0'..'9' become 0..9; any other has a bit of 0xf0, or of
         * 0x10 once 6 is added (a carry only runs into later bytes) */
        x = w ^ (uint64_t)0x3030303030303030u;
        non_digit = (x & (uint64_t)0xf0f0f0f0f0f0f0f0u) | ((x + (uint64_t)0x0606060606060606u) & (uint64_t)0x1010101010101010u);
        /* the first non-digit byte: the bytes below the lowest bit set
         * (each byte of that bit minus one has its bit 0 set up to and
         * including the bit's own byte, which the multiply counts) */
#if defined(__GNUC__) || defined(__clang__)
        d = non_digit ? __builtin_ctzll(non_digit) >> 3 : 8;
#else
        d = non_digit ? (int)(((((non_digit & (~non_digit + 1)) - 1) & ONES_U64) * ONES_U64) >> 56) - 1 : 8;
#endif
        if (d == 8 && (unsigned)(q[8] - '0') < 10u) return rti_decimal_float(p, end, out);
        if (d) {
            /* the d digits as the last of eight, then 8 digits to an integer */
            uint64_t y = d == 8 ? x : x << (64 - 8 * d);
            y = y * 10 + (y >> 8);
            y = (((y & (uint64_t)0x000000ff000000ffu) * (uint64_t)0x000f424000000064u) +
                 (((y >> 16) & (uint64_t)0x000000ff000000ffu) * (uint64_t)0x0000271000000001u)) >> 32;
            m = m * pow10_u64[d] + y;
            frac = d;
            q += d;
        }
    }
    nd += frac;
    /* nd 1..19; 'e' or 'E' (one test: the case bit set) */
    if ((unsigned)(nd - 1) > 18u || m > ((uint64_t)1 << 53) || (*q | 0x20) == 'e')
        return rti_decimal_float(p, end, out);
    v = (double)(int64_t)m / rti_pow10_exact[frac];
    *out = (float)(neg ? -v : v);
    return (size_t)(q - p);
}

#endif
