/* fuzz_util.h -- what both libFuzzer targets share: a tiny render that
 * must succeed or fail cleanly, and checks whose failure is a bug (abort,
 * so libFuzzer saves the input). */
#ifndef FUZZ_UTIL_H
#define FUZZ_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "whitted.h"

#define FUZZ_SIDE 8

static void fuzz_bug(const char *what, const char *detail)
{
    fprintf(stderr, "fuzz invariant broken: %s (%s)\n", what, detail ? detail : "");
    abort();
}

/* Every status a call may return is one of the documented ones. */
static void fuzz_status_ok(rt_status e, const char *what)
{
    if (e > RT_HIT || e < RT_ERR_CANCELLED) fuzz_bug(what, "undocumented status");
}

/* Renders a w x h image (w, h <= FUZZ_SIDE) with st: rt_render must agree
 * with rt_render_check, and a render counts at least one eye ray per
 * pixel, and writes every pixel (a sentinel must not survive).  NaN is
 * not a failure: finite but huge inputs can overflow to Inf and on. */
static void fuzz_render(const rt_scene *s, const rt_camera *cam, const rt_settings *st, int w, int h)
{
    float pix[FUZZ_SIDE * FUZZ_SIDE * 3];
    rt_image img;
    rt_stats stats;
    rt_status chk, e;
    char msg[256];
    int i;
    img.width = w; img.height = h; img.pixels = pix;
    for (i = 0; i < FUZZ_SIDE * FUZZ_SIDE * 3; i++) pix[i] = -12345.0f;
    chk = rt_render_check(s, cam, st, &img, msg, sizeof msg);
    fuzz_status_ok(chk, "rt_render_check");
    e = rt_render(s, cam, st, &img, &stats);
    if (e != chk) fuzz_bug("rt_render and rt_render_check disagree", msg);
    if (e) return;
    for (i = 0; i < w * h * 3; i++)
        if (pix[i] == -12345.0f) fuzz_bug("pixel not written", NULL);
    if (stats.eye_rays < (uint64_t)w * (uint64_t)h) fuzz_bug("fewer eye rays than pixels", NULL);
}

#endif
