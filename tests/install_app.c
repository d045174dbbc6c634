/* install_app.c -- a program outside the tree, built by tests/install.sh
 * against an installed whitted with nothing but
 * `pkg-config --cflags --libs whitted_tools`: it loads a built-in scene,
 * renders it on all cores with a progress callback as the CLI does
 * (wt_render_parallel), checks the image against the core's one-thread
 * rt_render bit for bit, and writes it as a PNG (wt_image_write).
 *   install_app OUT.png   -> prints "ok ..." and exits 0 */
#include <whitted_tools.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct { int calls, last, total; } progress_log;

static void on_progress(int done, int total, void *ud)
{
    progress_log *p = (progress_log *)ud;
    p->calls++; p->last = done; p->total = total;
}

int main(int argc, char **argv)
{
    enum { W = 96, H = 72 };
    wt_scene ws;
    rt_settings st;
    rt_stats stats, one_stats;
    rt_image img, one;
    progress_log log = {0, 0, 0};
    char err[256];
    rt_status e;
    if (argc != 2) { fprintf(stderr, "usage: install_app OUT.png\n"); return 2; }
    if (wt_scene_load_builtin(&ws, "default", err, sizeof err) != 0) { fprintf(stderr, "load: %s\n", err); return 1; }
    rt_settings_default(&st);
    img.width = one.width = W; img.height = one.height = H;
    img.pixels = malloc(sizeof(float) * 3 * W * H);
    one.pixels = malloc(sizeof(float) * 3 * W * H);
    if (!img.pixels || !one.pixels) return 1;
    e = wt_render_parallel(ws.scene, &ws.camera, &st, &img, 0, &stats, on_progress, &log, NULL);
    if (e != RT_OK) { fprintf(stderr, "wt_render_parallel: %s\n", rt_status_string(e)); return 1; }
    if (log.calls == 0 || log.last != log.total || log.total <= 0) {
        fprintf(stderr, "progress: %d calls, last %d of %d\n", log.calls, log.last, log.total);
        return 1;
    }
    e = rt_render(ws.scene, &ws.camera, &st, &one, &one_stats);
    if (e != RT_OK) { fprintf(stderr, "rt_render: %s\n", rt_status_string(e)); return 1; }
    if (memcmp(img.pixels, one.pixels, sizeof(float) * 3 * W * H) != 0 || stats.eye_rays != one_stats.eye_rays) {
        fprintf(stderr, "the image on %d threads differs from rt_render's\n", (int)wt_cpu_count());
        return 1;
    }
    if (wt_image_write(&img, argv[1], err, sizeof err) != 0) { fprintf(stderr, "write: %s\n", err); return 1; }
    printf("ok %s: %dx%d on %d cores, %d progress calls, %llu eye rays\n", rt_version_string(), W, H,
           (int)wt_cpu_count(), log.calls, (unsigned long long)stats.eye_rays);
    free(img.pixels); free(one.pixels);
    wt_scene_free(&ws);
    return 0;
}
