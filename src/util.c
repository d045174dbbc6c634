/* util.c -- the bottom layer's one function: bounded message
 * formatting (a NULL or empty buffer takes nothing).  Every layer may
 * call it; it calls nothing of ours. */
#include <stdio.h>
#include "util.h"

void rti_msg_printf(char *msg, size_t size, const char *fmt, ...)
{
    va_list ap;
    if (!msg || size == 0) return;
    va_start(ap, fmt);
    vsnprintf(msg, size, fmt, ap);
    va_end(ap);
}
