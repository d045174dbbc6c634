/* common.c -- helpers every experiment uses: a scene in a malloc'd block. */
#include <math.h>
#include <stdlib.h>
#include "cases.h"

int stab_scene_new(stab_scene *ss, const rt_capacity *cap)
{
    size_t n = rt_scene_bytes(cap);
    ss->s = NULL;
    ss->mem = n ? malloc(n) : NULL;
    if (!ss->mem) return -1;
    if (rt_scene_init(ss->mem, n, cap, &ss->s) != RT_OK) { free(ss->mem); ss->mem = NULL; return -1; }
    return 0;
}

void stab_scene_free(stab_scene *ss)
{
    free(ss->mem);
    ss->mem = NULL;
    ss->s = NULL;
}

long stab_nonfinite(const float *rgb, long pixels)
{
    long i, n = 0;
    for (i = 0; i < pixels; i++)
        if (!isfinite(rgb[3 * i]) || !isfinite(rgb[3 * i + 1]) || !isfinite(rgb[3 * i + 2])) n++;
    return n;
}
