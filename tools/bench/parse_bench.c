/* parse_bench.c -- how fast an NFF file is read, against how fast the
 * machine gives its bytes (issue 19: a 1M-triangle file at `cat` speed).
 *
 *   parse_bench [-passes P] [-n N] [-keep PATH] [FILE]
 *
 * Without FILE it writes the height field tools/bench/gen_terrain.py
 * writes (2 N^2 triangles as `p 3`, "%.6f"; N = 708: 1M triangles, about
 * 87 MB) to a temporary file (or PATH, kept), never committed.
 *
 * The bar, wall time per pass: `cat FILE > /dev/null` with a warm page
 * cache (and cat's CPU time, user + system, which load stretches less),
 * and `dd if=FILE of=/dev/null bs=1M iflag=direct`, the disk's own speed
 * (O_DIRECT passes the page cache by; where the file system refuses it,
 * "direct_s" is null).
 *
 * Ours, per pass: the CLI's way from file to loaded scene (wt_map_file,
 * rt_nff_capacity_bound, rt_load_nff_counted into a block sized by it;
 * not the build), wall and this thread's CPU time; and its steps alone in
 * CPU time, beside the ways they replaced (wt_read_file, rt_nff_capacity,
 * rt_load_nff, which counts again itself).  Then the CLI's way on threads
 * (-threads T, 0 = all cores: wt_nff_read_parallel, rt_load_nff_pieces),
 * wall and process CPU time; and cold: the file's pages dropped from the
 * page cache first (posix_fadvise DONTNEED, which needs no root), for
 * `cat` ("cold_cat_*": the disk as cat gets it) and for ours on threads
 * ("cold_par_wall_s").  "par_load_thread_cpu_s" is the loading thread's
 * own CPU time (size scan, adds, the pieces it read itself): with the
 * others' share (par_cpu_s minus it) the larger is what an idle machine
 * would take at best.  The block is allocated once,
 * so its pages are faulted in only on the first pass (the medians leave
 * that out).  Medians; one line of JSON. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <fcntl.h>
#include <sys/resource.h>
#include "whitted_tools.h"
#include "bench_time.h"

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* CPU time (user + system) of the children that have ended: cat's own
 * cost, which a loaded machine does not stretch as it does wall time. */
static double children_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_CHILDREN, &ru);
    return (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
           (double)(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

static double self_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
           (double)(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

/* Drops the file's pages from the page cache (clean pages: no root
 * needed): the next read comes from the disk. */
static int evict(const char *path)
{
    int fd = open(path, O_RDONLY), r;
    if (fd < 0) return -1;
    r = posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    close(fd);
    return r ? -1 : 0;
}

/* The CLI's way on threads: what load_sized in scene_file.c does, into
 * the bench's block. */
typedef struct {
    const char *text;
    size_t len, bytes;
    void *mem;
    double load_cpu;    /* the loading thread's CPU time */
} par_job;

static int par_load(void *ctx, int32_t n, rt_nff_piece_fn get, void *ud)
{
    par_job *j = ctx;
    rt_capacity bound;
    rt_scene *s;
    rt_camera cam;
    rt_nff_info info;
    double c0 = cpu_s();
    int r;
    rt_nff_capacity_bound(j->text, j->len, &bound);
    if (rt_scene_bytes(&bound) > j->bytes || rt_scene_init(j->mem, j->bytes, &bound, &s)) return -1;
    r = rt_load_nff_pieces(s, j->text, j->len, "bench.nff", 0, &cam, &info, NULL, 0, &bound, n, get, ud) ? -1 : 0;
    j->load_cpu = cpu_s() - c0;
    return r;
}

static int par_way(const char *file, int32_t threads, void *mem, size_t bytes, double *load_cpu)
{
    char err[512];
    int mapped, r;
    par_job j;
    char *t = wt_map_file(file, &j.len, &mapped, err, sizeof err);
    if (!t) { fprintf(stderr, "%s\n", err); return -1; }
    j.text = t;
    j.mem = mem;
    j.bytes = bytes;
    j.load_cpu = 0;
    r = wt_nff_read_parallel(t, j.len, threads, par_load, &j);
    wt_unmap_file(t, j.len, mapped);
    if (load_cpu) *load_cpu = j.load_cpu;
    return r;
}

static double height(double x, double y)
{
    return 0.08 * sin(9 * x) * cos(7 * y) + 0.03 * sin(31 * x + 17 * y);
}

static int write_terrain(const char *path, int n)
{
    FILE *f = fopen(path, "w");
    int i, j, c;
    if (!f) return -1;
    fputs("b 0.3 0.4 0.6\nv\nfrom 0.5 -0.9 0.9\nat 0.5 0.45 0\nup 0 0 1\nangle 40\nhither 0.001\n"
          "resolution 512 512\nl 2 -2 4\nf 0.7 0.6 0.45 0.8 0.2 20 0 0\n", f);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            /* a, b, c and a, c, d of the cell, as gen_terrain.py */
            static const int di[6] = {0, 1, 1, 0, 1, 0}, dj[6] = {0, 0, 1, 0, 1, 1};
            for (c = 0; c < 6; c++) {
                int u = i + di[c], v = j + dj[c];
                double x = (double)u / n, y = (double)v / n;
                if (c % 3 == 0) fputs("p 3\n", f);
                fprintf(f, "%.6f %.6f %.6f\n", x, y, height(x, y));
            }
        }
    return fclose(f) ? -1 : 0;
}

int main(int argc, char **argv)
{
    int passes = 3, n = 708, i, p, direct_ok = 1, cold_ok = 1;
    int32_t threads = 0;
    const char *file = NULL, *keep = NULL;
    char tmp[] = "/tmp/parse_bench_XXXXXX", err[512], cmd[1200], dd[1200];
    double t_read[MAX_PASSES], t_map[MAX_PASSES], t_cap[MAX_PASSES], t_bound[MAX_PASSES], t_load[MAX_PASSES],
        t_load2[MAX_PASSES], t_cat[MAX_PASSES], t_dd[MAX_PASSES], t_ours[MAX_PASSES], t_ours_cpu[MAX_PASSES],
        t_cat_cpu[MAX_PASSES], t_par[MAX_PASSES], t_par_cpu[MAX_PASSES], t_cold_cat[MAX_PASSES],
        t_cold_cat_cpu[MAX_PASSES], t_cold_par[MAX_PASSES], t_par_load[MAX_PASSES];
    size_t len = 0, bytes;
    char *text = NULL;
    void *mem;
    rt_capacity cap, bound;
    rt_scene *s;
    rt_nff_info info;
    rt_camera cam;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-passes") && i + 1 < argc) passes = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-n") && i + 1 < argc) n = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-keep") && i + 1 < argc) keep = argv[++i];
        else if (!strcmp(argv[i], "-threads") && i + 1 < argc) threads = atoi(argv[++i]);
        else file = argv[i];
    }
    if (passes < 1 || passes > MAX_PASSES || n < 1) { fprintf(stderr, "parse_bench: bad arguments\n"); return 2; }
    if (!file) {
        if (keep) file = keep;
        else {
            int fd = mkstemp(tmp);
            if (fd < 0) { perror("mkstemp"); return 1; }
            close(fd);
            file = tmp;
        }
        if (write_terrain(file, n)) { fprintf(stderr, "parse_bench: cannot write %s\n", file); return 1; }
    }
    snprintf(cmd, sizeof cmd, "cat '%s' > /dev/null", file);
    snprintf(dd, sizeof dd, "dd if='%s' of=/dev/null bs=1M iflag=direct 2>/dev/null", file);
    if (system(cmd)) { fprintf(stderr, "parse_bench: cat failed\n"); return 1; } /* warm the cache */
    for (p = 0; p < passes; p++) {
        double t0 = wall_s(), k0 = children_s();
        if (system(cmd)) return 1;
        t_cat[p] = wall_s() - t0;
        t_cat_cpu[p] = children_s() - k0;
        t0 = wall_s();
        if (direct_ok && system(dd)) direct_ok = 0;
        t_dd[p] = wall_s() - t0;
    }
    for (p = 0; p < passes; p++) {
        double t0 = cpu_s();
        free(text);
        if (!(text = wt_read_file(file, &len, err, sizeof err))) { fprintf(stderr, "%s\n", err); return 1; }
        t_read[p] = cpu_s() - t0;
    }
    for (p = 0; p < passes; p++) {
        double t0 = cpu_s();
        if (rt_nff_capacity(text, len, &cap, err, sizeof err)) { fprintf(stderr, "%s\n", err); return 1; }
        t_cap[p] = cpu_s() - t0;
        t0 = cpu_s();
        rt_nff_capacity_bound(text, len, &bound);
        t_bound[p] = cpu_s() - t0;
    }
    bytes = rt_scene_bytes(&bound);
    if (!bytes || !(mem = malloc(bytes))) { fprintf(stderr, "parse_bench: no memory for the scene\n"); return 1; }
    for (p = 0; p < 2 * passes; p++) {
        double t0, t1;
        if (rt_scene_init(mem, bytes, &cap, &s)) return 1;
        t0 = cpu_s();
        if ((p % 2 ? rt_load_nff(s, text, len, "bench.nff", 0, &cam, &info)
                   : rt_load_nff_counted(s, text, len, "bench.nff", 0, &cam, &info, NULL, 0, &cap))) {
            fprintf(stderr, "%s\n", rt_scene_last_error(s));
            return 1;
        }
        t1 = cpu_s() - t0;
        if (p % 2) t_load2[p / 2] = t1;
        else t_load[p / 2] = t1;
    }
    free(text);
    text = NULL;
    for (p = 0; p < passes; p++) {
        /* The CLI's way (wt_scene_load_nff up to the commit), whole. */
        double w0 = wall_s(), c0 = cpu_s(), c1;
        int mapped;
        char *t = wt_map_file(file, &len, &mapped, err, sizeof err);
        if (!t) { fprintf(stderr, "%s\n", err); return 1; }
        c1 = cpu_s();
        rt_nff_capacity_bound(t, len, &bound);
        if (rt_scene_bytes(&bound) > bytes || rt_scene_init(mem, bytes, &bound, &s) ||
            rt_load_nff_counted(s, t, len, "bench.nff", 0, &cam, &info, NULL, 0, &bound)) {
            fprintf(stderr, "parse_bench: the CLI's way failed\n");
            return 1;
        }
        t_map[p] = c1 - c0;
        wt_unmap_file(t, len, mapped);
        t_ours_cpu[p] = cpu_s() - c0;
        t_ours[p] = wall_s() - w0;
    }
    if (threads <= 0) threads = wt_cpu_count();
    for (p = 0; p < passes; p++) {
        /* Warm, on threads; then cold: cat, and ours. */
        double w0 = wall_s(), c0 = self_s(), k0;
        if (par_way(file, threads, mem, bytes, &t_par_load[p])) {
            fprintf(stderr, "parse_bench: the threads' way failed\n");
            return 1;
        }
        t_par[p] = wall_s() - w0;
        t_par_cpu[p] = self_s() - c0;
        if (cold_ok && evict(file)) cold_ok = 0;
        w0 = wall_s();
        k0 = children_s();
        if (system(cmd)) return 1;
        t_cold_cat[p] = wall_s() - w0;
        t_cold_cat_cpu[p] = children_s() - k0;
        if (cold_ok && evict(file)) cold_ok = 0;
        w0 = wall_s();
        if (par_way(file, threads, mem, bytes, NULL)) return 1;
        t_cold_par[p] = wall_s() - w0;
    }
    {
        double par = median(t_par, passes), par_cpu = median(t_par_cpu, passes);
        double cold_cat = median(t_cold_cat, passes), cold_cat_cpu = median(t_cold_cat_cpu, passes);
        double cold_par = median(t_cold_par, passes), par_load_cpu = median(t_par_load, passes);
        double cat_cpu = median(t_cat_cpu, passes);
        double cat = median(t_cat, passes), ddm = median(t_dd, passes), rd = median(t_read, passes);
        double c = median(t_cap, passes), b = median(t_bound, passes), l = median(t_load, passes);
        double l2 = median(t_load2, passes), mp = median(t_map, passes);
        double ours = median(t_ours, passes), ours_cpu = median(t_ours_cpu, passes);
        char direct[32], ratio[32];
        if (direct_ok) snprintf(direct, sizeof direct, "%.4f", ddm);
        else snprintf(direct, sizeof direct, "null");
        if (direct_ok) snprintf(ratio, sizeof ratio, "%.2f", ours_cpu / ddm);
        else snprintf(ratio, sizeof ratio, "null");
        printf("{\"file\": \"%s\", \"bytes\": %zu, \"triangles\": %u, \"passes\": %d, \"cat_wall_s\": %.4f, "
               "\"cat_cpu_s\": %.4f, "
               "\"direct_s\": %s, \"ours_wall_s\": %.4f, \"ours_cpu_s\": %.4f, \"map_cpu_s\": %.4f, "
               "\"bound_cpu_s\": %.4f, \"load_counted_cpu_s\": %.4f, "
               "\"read_cpu_s\": %.4f, \"capacity_cpu_s\": %.4f, \"load_cpu_s\": %.4f, "
               "\"ours_over_cat\": %.2f, \"ours_over_direct\": %s, \"ours_MB_s\": %.1f, "
               "\"threads\": %d, \"par_wall_s\": %.4f, \"par_cpu_s\": %.4f, \"cold\": %s, "
               "\"cold_cat_wall_s\": %.4f, \"cold_cat_cpu_s\": %.4f, \"cold_par_wall_s\": %.4f, "
               "\"par_load_thread_cpu_s\": %.4f}\n",
               keep || file != tmp ? file : "(temporary)", len, (unsigned)bound.triangles, passes, cat, cat_cpu, direct,
               ours,
               ours_cpu, mp, b, l, rd, c, l2, ours_cpu / cat, ratio, (double)len / ours_cpu * 1e-6, (int)threads, par,
               par_cpu, cold_ok ? "true" : "false", cold_cat, cold_cat_cpu, cold_par, par_load_cpu);
    }
    if (file == tmp) remove(tmp);
    free(mem);
    return 0;
}
