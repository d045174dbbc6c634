/* measure.c -- scene blocks, timed renders and error metrics for the
 * accuracy tool. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "measure.h"

int acc_reps = 3;

void acc_check(rt_status e, const char *what)
{
    if (e < 0) {
        fprintf(stderr, "accuracy: %s: %s\n", what, rt_status_string(e));
        exit(1);
    }
}

int acc_scene_new(acc_scene *a, uint32_t n)
{
    rt_capacity cap = {0};
    size_t bytes;
    memset(&cap, 0, sizeof cap);
    cap.materials = n; cap.spheres = n; cap.planes = n; cap.triangles = 2 * n; cap.normals = 0;
    cap.polygons = n; cap.polygon_vertices = 8 * n; cap.cones = 0; cap.lights = n;
    bytes = rt_scene_bytes(&cap);
    a->block = malloc(bytes);
    if (!a->block) return -1;
    acc_check(rt_scene_init(a->block, bytes, &cap, &a->scene), "scene init");
    return 0;
}

void acc_scene_free(acc_scene *a)
{
    free(a->block);
    a->block = NULL;
    a->scene = NULL;
}

rt_image acc_image(int w, int h)
{
    rt_image img;
    img.width = w;
    img.height = h;
    img.pixels = calloc((size_t)w * (size_t)h * 3, sizeof(float));
    if (!img.pixels) { fprintf(stderr, "accuracy: out of memory\n"); exit(1); }
    return img;
}

static double cpu_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

double acc_now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

double acc_median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

acc_timing acc_render(const rt_scene *s, const rt_camera *cam, const rt_settings *st, rt_image *img)
{
    acc_timing t;
    double ms[64], cpu[64];
    int r, n = acc_reps < 1 ? 1 : acc_reps > 64 ? 64 : acc_reps;
    for (r = 0; r < n; r++) {
        double t0 = acc_now_ms(), c0 = cpu_ms();
        acc_check(rt_render(s, cam, st, img, &t.stats), "render");
        ms[r] = acc_now_ms() - t0;
        cpu[r] = cpu_ms() - c0;
    }
    t.ms = acc_median(ms, n);
    t.cpu_ms = acc_median(cpu, n);
    t.rays = (double)(t.stats.eye_rays + t.stats.reflection_rays + t.stats.refraction_rays +
                      t.stats.shadow_rays);
    return t;
}

acc_error acc_compare(const rt_image *img, const double *ref, const unsigned char *mask, double peak)
{
    acc_error e;
    double sum = 0;
    size_t i, n = (size_t)img->width * (size_t)img->height;
    int c;
    memset(&e, 0, sizeof e);
    for (i = 0; i < n; i++) {
        if (mask && !mask[i]) continue;
        for (c = 0; c < 3; c++) {
            double d = fabs((double)img->pixels[3 * i + c] - ref[3 * i + c]);
            sum += d * d;
            if (d > e.max_abs) e.max_abs = d;
            e.count++;
        }
    }
    e.rmse = e.count ? sqrt(sum / e.count) : 0;
    e.psnr = e.rmse > 0 ? 20 * log10(peak / e.rmse) : INFINITY;
    return e;
}

static void *block_for(const rt_capacity *cap, rt_scene **s)
{
    size_t bytes = rt_scene_bytes(cap);
    void *block = malloc(bytes);
    if (!block) { fprintf(stderr, "accuracy: out of memory\n"); exit(1); }
    acc_check(rt_scene_init(block, bytes, cap, s), "scene init");
    return block;
}

void acc_scene_load_nff(acc_scene *a, const char *path, rt_camera *cam)
{
    FILE *f = fopen(path, "rb");
    char err[256];
    rt_capacity cap = {0};
    char *text;
    long n;
    if (!f) { fprintf(stderr, "accuracy: cannot open %s\n", path); exit(1); }
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    text = malloc((size_t)n + 1);
    if (!text || fread(text, 1, (size_t)n, f) != (size_t)n) { fprintf(stderr, "accuracy: cannot read %s\n", path); exit(1); }
    fclose(f);
    if (rt_nff_capacity(text, (size_t)n, &cap, err, sizeof err)) { fprintf(stderr, "accuracy: %s\n", err); exit(1); }
    a->block = block_for(&cap, &a->scene);
    if (rt_load_nff(a->scene, text, (size_t)n, path, 0, cam, NULL)) {
        fprintf(stderr, "accuracy: %s\n", rt_scene_last_error(a->scene));
        exit(1);
    }
    free(text);
    acc_check(rt_scene_commit(a->scene), "commit");
}

void acc_scene_load_builtin(acc_scene *a, const char *name, rt_camera *cam)
{
    rt_capacity cap = {0};
    acc_check(rt_builtin_capacity(name, &cap), name);
    a->block = block_for(&cap, &a->scene);
    acc_check(rt_load_builtin(a->scene, name, cam), name);
    acc_check(rt_scene_commit(a->scene), "commit");
}
