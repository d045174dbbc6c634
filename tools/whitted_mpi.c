/* whitted_mpi.c -- `mpirun -np N whitted-mpi render scene.nff -o out.png
 * [every option of whitted render] [--tile N]`: the CLI of tools/whitted.c
 * run on every rank of an MPI job.
 *
 * A separate program rather than a switch of `whitted`, so that the plain
 * CLI neither links nor needs Open MPI on machines without it, and so
 * that `mpirun whitted-mpi` can never fall back silently to N independent
 * single-process renders.
 *
 * Rank 0 reads each scene file once and broadcasts its bytes (the reader
 * hook of tools/scene_file.c); every rank parses and builds the scene
 * itself; rank 0 hands out tiles (tools/mpi_render.c), assembles the image
 * and writes it as `whitted` does (temporary file, then rename).  Only rank
 * 0 prints: the other ranks' stdout and stderr go to /dev/null, and their
 * failures reach rank 0 as messages ("rank 2: out of memory ..."). */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <mpi.h>
#include "cli_frontend.h"
#include "mpi_render.h"

static int32_t tile_side = 0;
static double bcast_ms = 0;             /* scene files, for --stats */
static unsigned long long bcast_bytes = 0;

static rt_status mpi_render(const wt_frontend *fe, const rt_scene *s, const rt_camera *cam, const rt_settings *st,
                            rt_image *img, int32_t threads, rt_stats *stats,
                            void (*progress)(int, int, void *), void *ud, volatile int *cancel)
{
    (void)fe;
    return wt_mpi_render(s, cam, st, img, tile_side, threads, stats, progress, ud, cancel);
}

#define TAG_MESSAGE 9

static int mpi_agree(const wt_frontend *fe, int failed, char *err, size_t n)
{
    int mine = failed ? (int)fe->rank : (int)fe->ranks, first;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (first == fe->ranks) return 0;
    if (first != 0) {
        char buf[512];
        if (fe->rank == first) {
            snprintf(buf, sizeof buf, "%s", err);
            MPI_Send(buf, (int)sizeof buf, MPI_CHAR, 0, TAG_MESSAGE, MPI_COMM_WORLD);
        } else if (fe->rank == 0) {
            MPI_Recv(buf, (int)sizeof buf, MPI_CHAR, first, TAG_MESSAGE, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            buf[sizeof buf - 1] = 0;
            snprintf(err, n, "rank %d: %s", first, buf);
        }
    }
    return -1;
}

/* Rank 0 reads, every rank gets the bytes; a file of any size goes in
 * pieces of at most 1 GiB (MPI counts are int). */
static char *bcast_reader(const char *path, size_t *len, char *err, size_t n, void *ud)
{
    const wt_frontend *fe = ud;
    char *text = NULL;
    long long size = -1;
    size_t done;
    double t0;
    if (fe->rank == 0) {
        text = wt_read_file(path, len, err, n);
        size = text ? (long long)*len : -1;
    }
    t0 = MPI_Wtime();
    MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    if (size < 0) {
        if (fe->rank != 0) snprintf(err, n, "%s: rank 0 could not read it", path);
        return NULL;
    }
    if (fe->rank != 0 && !(text = malloc(size ? (size_t)size : 1))) {
        snprintf(err, n, "%s: out of memory for its %lld bytes", path, size);
        /* Still take part in the broadcast, into a scratch byte at a time. */
    }
    for (done = 0; done < (size_t)size;) {
        size_t piece = (size_t)size - done < (1u << 30) ? (size_t)size - done : (1u << 30);
        if (text) MPI_Bcast(text + done, (int)piece, MPI_BYTE, 0, MPI_COMM_WORLD);
        else {
            char *tmp = malloc(piece);
            MPI_Bcast(tmp ? tmp : (char *)&size, tmp ? (int)piece : 0, MPI_BYTE, 0, MPI_COMM_WORLD);
            free(tmp);
        }
        done += piece;
    }
    *len = (size_t)size;
    bcast_ms += (MPI_Wtime() - t0) * 1e3;
    bcast_bytes += (unsigned long long)size;
    return text;
}

int main(int argc, char **argv)
{
    wt_frontend fe;
    int rank, ranks, provided, code, i, j;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    if (rank != 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) { /* keep going */ }
    }
    if (provided < MPI_THREAD_FUNNELED) {
        fprintf(stderr, "whitted-mpi: this MPI gives no thread support (MPI_THREAD_FUNNELED needed)\n");
        MPI_Finalize();
        return 1;
    }
    /* --tile N is ours; the rest goes to the CLI as it is. */
    for (i = j = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--tile")) {
            char *end;
            long v = i + 1 < argc ? strtol(argv[i + 1], &end, 10) : 0;
            if (i + 1 >= argc || *end || v < 8 || v > 4096) {
                fprintf(stderr, "whitted-mpi: --tile expects 8..4096 pixels (see whitted --help)\n");
                MPI_Finalize();
                return 2;
            }
            tile_side = (int32_t)v;
            i++;
        } else argv[j++] = argv[i];
    }
    argc = j;
    argv[argc] = NULL;
    fe.rank = rank;
    fe.ranks = ranks;
    fe.render = mpi_render;
    fe.agree = mpi_agree;
    fe.ctx = NULL;
    wt_set_file_reader(bcast_reader, &fe);
    code = whitted_cli(argc, argv, &fe);
    for (i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--stats") && rank == 0 && code == 0) {
            const wt_mpi_report *r = wt_mpi_last_report();
            printf("mpi_ranks          %d\n", (int)r->ranks);
            printf("mpi_tiles          %d of %d pixels (rank 0 rendered %d)\n", (int)r->tiles, (int)r->tile,
                   (int)r->tiles_rank0);
            printf("mpi_bytes_received %llu (%.0f per tile from other ranks)\n", r->bytes_received,
                   r->tiles > r->tiles_rank0 ? (double)r->bytes_received / (r->tiles - r->tiles_rank0) : 0.0);
            printf("mpi_assemble_ms    %.2f\n", r->assemble_ms);
            printf("mpi_broadcast      %llu bytes in %.2f ms\n", bcast_bytes, bcast_ms);
        }
    /* Interrupted on rank 0 (it has said so in one line): the other ranks
     * may be mid-tile or dead, so end the job here. */
    if (rank == 0 && (code == 130 || code == 143)) {
        fflush(NULL);
        MPI_Abort(MPI_COMM_WORLD, code);
    }
    /* Usage errors are found on every rank alike; other exits agree on the
     * rank-0 code, so mpirun reports one status. */
    MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Finalize();
    return code;
}
