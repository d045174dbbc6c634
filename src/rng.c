/* rng.c -- a tiny deterministic generator.  Each pixel seeds its own from
 * (x, y, seed), so tiles and thread counts cannot change the image. */
#include "shade.h"

/* The "lowbias32" integer hash (Chris Wellons, 2018), chained. */
static uint32_t mix(uint32_t x)
{
    x ^= x >> 16; x *= 0x7feb352du;
    x ^= x >> 15; x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

uint32_t rti_rng_hash(uint32_t a, uint32_t b, uint32_t c)
{
    return mix(a ^ mix(b ^ mix(c + 0x9e3779b9u)));
}

/* Uniform in [0, 1) with 24 bits. */
float rti_rng_float(rng_t *g)
{
    g->state = mix(g->state + 0x9e3779b9u);
    return (float)(g->state >> 8) * (1.0f / 16777216.0f);
}
