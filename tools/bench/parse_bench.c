/* parse_bench.c -- how fast an NFF file is read, against how fast the
 * machine gives its bytes (issue 19: a 1M-triangle file at `cat` speed).
 *
 *   parse_bench [-passes P] [-n N] [-keep PATH] [FILE]
 *
 * Without FILE it writes the height field tools/bench/gen_terrain.py
 * writes (2 N^2 triangles as `p 3`, "%.6f"; N = 708: 1M triangles, about
 * 87 MB) to a temporary file (or PATH, kept), never committed.  Then, per
 * pass, in this thread's CPU time: the file read into memory (as the tools
 * read it, wt_read_file), rt_nff_capacity, and the load into a block sized
 * by it (rt_load_nff_counted, as the CLI does, and rt_load_nff, which
 * counts again itself); and the wall time of `cat FILE > /dev/null` with a
 * warm cache.  The block is allocated once, so its pages are faulted in
 * only on the first pass (the medians leave that out).  One line of JSON. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "whitted_tools.h"
#include "bench_time.h"

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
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
    int passes = 3, n = 708, i, p;
    const char *file = NULL, *keep = NULL;
    char tmp[] = "/tmp/parse_bench_XXXXXX", err[512], cmd[1200];
    double t_read[MAX_PASSES], t_cap[MAX_PASSES], t_load[MAX_PASSES], t_load2[MAX_PASSES], t_cat[MAX_PASSES];
    size_t len = 0, bytes;
    char *text = NULL;
    void *mem;
    rt_capacity cap;
    rt_scene *s;
    rt_nff_info info;
    rt_camera cam;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-passes") && i + 1 < argc) passes = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-n") && i + 1 < argc) n = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-keep") && i + 1 < argc) keep = argv[++i];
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
    if (system(cmd)) { fprintf(stderr, "parse_bench: cat failed\n"); return 1; } /* warm the cache */
    for (p = 0; p < passes; p++) {
        double t0 = wall_s();
        if (system(cmd)) return 1;
        t_cat[p] = wall_s() - t0;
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
    }
    bytes = rt_scene_bytes(&cap);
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
    {
        double cat = median(t_cat, passes), rd = median(t_read, passes), c = median(t_cap, passes);
        double l = median(t_load, passes), l2 = median(t_load2, passes);
        printf("{\"file\": \"%s\", \"bytes\": %zu, \"triangles\": %u, \"passes\": %d, \"cat_wall_s\": %.4f, "
               "\"read_cpu_s\": %.4f, \"capacity_cpu_s\": %.4f, \"load_counted_cpu_s\": %.4f, \"load_cpu_s\": %.4f, "
               "\"parse_cpu_s\": %.4f, \"parse_over_cat\": %.2f, \"parse_MB_s\": %.1f}\n",
               keep || file != tmp ? file : "(temporary)", len, (unsigned)cap.triangles, passes, cat, rd, c, l, l2,
               c + l, (c + l) / cat, (double)len / (c + l) * 1e-6);
    }
    if (file == tmp) remove(tmp);
    free(mem);
    free(text);
    return 0;
}
