/* util.h -- the bottom layer: build knobs, vector algebra, messages.
 * Depends on nothing but libc. */
#ifndef WHITTED_UTIL_H
#define WHITTED_UTIL_H

#include "config.h"
#include "vec.h"

#include <stdarg.h>

/* ---- small helpers */
void rti_msg_printf(char *msg, size_t size, const char *fmt, ...);

/* ---- decimal.c: the decimal number at p (before end; no NUL needed):
 * [sign] digits [. digits] [e [sign] digits], or [sign] . digits ...;
 * *out = (float)strtod of it, bit for bit, in any locale.  The characters
 * read, 0 if p does not start with one (nothing written then). */
size_t rti_decimal_float(const char *p, const char *end, float *out);

#endif
