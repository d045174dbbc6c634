/* tiling.h -- the square tiles that both renderers of the tools library,
 * the thread pool (parallel.c) and the MPI one (mpi_render.c), cut a
 * region of the image into: numbered row by row from the region's top
 * left corner, the last row and column clipped to the region.  Private to
 * the tools library (not installed). */
#ifndef WT_TILING_H
#define WT_TILING_H

#include <stdint.h>

typedef struct {
    int32_t x0, y0, x1, y1;     /* the region, x1 and y1 exclusive */
    int32_t tile;               /* a tile's side in pixels */
    int32_t tiles_x, total;     /* tiles per row; tiles in all */
} tiling;

static inline void tiling_init(tiling *g, int32_t x0, int32_t y0, int32_t x1, int32_t y1, int32_t tile)
{
    g->x0 = x0; g->y0 = y0; g->x1 = x1; g->y1 = y1;
    g->tile = tile;
    g->tiles_x = (x1 - x0 + tile - 1) / tile;
    g->total = g->tiles_x * ((y1 - y0 + tile - 1) / tile);
}

/* Tile t's rectangle: r = x0, y0, x1, y1 as rt_render_tile takes them. */
static inline void tiling_rect(const tiling *g, int32_t t, int32_t r[4])
{
    r[0] = g->x0 + (t % g->tiles_x) * g->tile;
    r[1] = g->y0 + (t / g->tiles_x) * g->tile;
    r[2] = r[0] + g->tile < g->x1 ? r[0] + g->tile : g->x1;
    r[3] = r[1] + g->tile < g->y1 ? r[1] + g->tile : g->y1;
}

#endif
