/* mpi_render.h -- an image rendered by every rank of an MPI job
 * (tools/mpi_render.c); used by whitted-mpi. */
#ifndef WHITTED_MPI_RENDER_H
#define WHITTED_MPI_RENDER_H

#include "whitted_tools.h"

/* Default tile side handed out by rank 0: see docs/distributed.md. */
#define WT_MPI_TILE 64

/* Collective: every rank calls it with the same scene, camera, settings and
 * image size.  Rank 0 hands out tiles of tile x tile pixels (0 = default)
 * and renders some itself; on return rank 0's img and stats hold the whole
 * image and the summed counts, equal to wt_render_parallel's.  threads:
 * render threads per rank (0 = all cores).  progress and *cancel are used
 * on rank 0 only; a cancelled render returns RT_ERR_RANGE, as
 * wt_render_parallel does.  Every rank returns the same status. */
rt_status wt_mpi_render(const rt_scene *s, const rt_camera *cam, const rt_settings *st, rt_image *img,
                        int32_t tile, int32_t threads, rt_stats *stats,
                        void (*progress)(int done, int total, void *ud), void *ud, volatile int *cancel);

/* What the last wt_mpi_render cost on rank 0 (--stats of whitted-mpi). */
typedef struct {
    int32_t ranks, tile, tiles, tiles_rank0;  /* tiles rendered by rank 0's own threads */
    unsigned long long bytes_received;         /* result messages from the other ranks */
    double assemble_ms;                        /* copying those into the image */
} wt_mpi_report;
const wt_mpi_report *wt_mpi_last_report(void);

#endif
