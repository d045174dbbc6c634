/* util.h -- the bottom layer: build knobs, vector algebra, messages.
 * Depends on nothing but libc. */
#ifndef WHITTED_UTIL_H
#define WHITTED_UTIL_H

#include "config.h"
#include "vec.h"

#include <stdarg.h>

/* ---- small helpers */
void rti_msg_printf(char *msg, size_t size, const char *fmt, ...);

#endif
