/* cli_frontend.h -- what the CLI (tools/whitted.c) needs from the process
 * model it runs in: one process with a thread pool (the default), or one
 * rank of an MPI job (tools/whitted_mpi.c).  The CLI itself is the same
 * code in both, so every option of `whitted render` works under mpirun. */
#ifndef WHITTED_CLI_FRONTEND_H
#define WHITTED_CLI_FRONTEND_H

#include "whitted_tools.h"

typedef struct wt_frontend wt_frontend;
struct wt_frontend {
    int32_t rank;     /* 0 prints, writes files and owns the finished image */
    int32_t ranks;
    /* Renders img the way wt_render_parallel does.  Every rank calls it with
     * the same arguments; on return only rank 0's img and stats are whole. */
    rt_status (*render)(const wt_frontend *fe, const rt_scene *s, const rt_camera *cam, const rt_settings *st,
                        rt_image *img, int32_t threads, rt_stats *stats,
                        void (*progress)(int done, int total, void *ud), void *ud, volatile int *cancel);
    /* Every rank reports whether its step failed (err holds its message);
     * returns 0 when every rank succeeded, else -1 on every rank with, on
     * rank 0, the first failing rank's message in err. */
    int (*agree)(const wt_frontend *fe, int failed, char *err, size_t err_size);
    void *ctx;
};

/* The whole CLI: `whitted render ...`, `whitted pick ...`; returns the exit code. */
int whitted_cli(int argc, char **argv, const wt_frontend *fe);

#endif
