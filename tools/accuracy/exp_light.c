/* exp_light.c -- soft shadows: the renderer's area-light estimate against
 * the closed-form irradiance, per sampler and sample count. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "experiments.h"
#include "measure.h"
#include "softscene.h"

#define SOFT_W 64
#define SOFT_H 64

static const char *sampler_name(int s)
{
    return s == RT_SAMPLE_GRID ? "grid" : s == RT_SAMPLE_JITTER ? "jitter" : s == RT_SAMPLE_HALTON ? "halton" : "sobol";
}

void exp_soft(void)
{
    static const char *occ_name[] = {"none", "edge0", "edge30"};
    static const int ns[] = {1, 2, 3, 4, 6, 8, 11, 16, 23, 32};
    double *ref = malloc(sizeof(double) * SOFT_W * SOFT_H * 3);
    unsigned char *pen = malloc(SOFT_W * SOFT_H);
    rt_image img = acc_image(SOFT_W, SOFT_H);
    rt_camera cam = {0};
    int kind, occ, smp;
    size_t k;
    soft_camera(&cam);
    printf("light,occluder,sampling,n,samples,ms,cpu_ms,rays,shadow_rays,rmse,max_abs,psnr,pen_rmse,pen_max,pen_pixels\n");
    for (kind = SOFT_RECT; kind <= SOFT_DISK; kind++)
        for (occ = SOFT_OPEN; occ <= SOFT_EDGE30; occ++) {
            acc_scene a;
            double peak = 0;
            if (acc_scene_new(&a, 4)) exit(1);
            acc_check(soft_build(a.scene, kind, occ), "soft scene");
            acc_check(rt_scene_commit(a.scene), "commit");
            soft_reference(kind, occ, SOFT_W, SOFT_H, ref, pen);
            for (k = 0; k < (size_t)SOFT_W * SOFT_H * 3; k++) if (ref[k] > peak) peak = ref[k];
            for (smp = RT_SAMPLE_GRID; smp <= RT_SAMPLE_SOBOL; smp++) {
                size_t i;
                for (i = 0; i < sizeof ns / sizeof ns[0]; i++) {
                    rt_settings st;
                    acc_timing t;
                    acc_error all, pe;
                    rt_settings_default(&st);
                    st.max_depth = 0;
                    st.light_samples = ns[i];
                    st.light_sampling = smp;
                    t = acc_render(a.scene, &cam, &st, &img);
                    all = acc_compare(&img, ref, NULL, peak);
                    pe = acc_compare(&img, ref, occ ? pen : NULL, peak);
                    printf("%s,%s,%s,%d,%d,%.4f,%.4f,%.0f,%llu,%.6e,%.6e,%.3f,%.6e,%.6e,%d\n",
                           kind == SOFT_RECT ? "rect" : "disk", occ_name[occ], sampler_name(smp), ns[i], ns[i] * ns[i], t.ms,
                           t.cpu_ms, t.rays, (unsigned long long)t.stats.shadow_rays, all.rmse, all.max_abs, all.psnr,
                           pe.rmse, pe.max_abs, pe.count / 3);
                    fflush(stdout);
                }
            }
            acc_scene_free(&a);
        }
    free(ref);
    free(pen);
    free(img.pixels);
}

/* The off-axis disk formula in float loses everything to cancellation in
 * 1 - x/q once R/h is small; the references must be double (and are
 * written cancellation-free). */
void exp_precision(void)
{
    static const double rhos[] = {0.0, 1.0};
    double r;
    size_t i;
    printf("quantity,rho_over_h,R_over_h,reference,float_naive,rel_err_float\n");
    for (i = 0; i < 2; i++)
        for (r = 1e-4; r <= 1.0001; r *= sqrt(10.0)) {
            double e = ref_disk_parallel(1, rhos[i], r, 1);
            float f = ref_disk_parallel_float(1.0f, (float)rhos[i], (float)r, 1.0f);
            printf("disk_irradiance,%g,%.6g,%.10e,%.10e,%.4e\n", rhos[i], r, e, (double)f,
                   fabs((double)f - e) / e);
        }
}

/* One row across the penumbra at 4 x 4 samples: the grid's error is a
 * staircase (N hard-shadow copies; banding), jitter's, Halton's and
 * Sobol's is noise (smallest for Sobol', whose 16 points are a (0,4,2)-net). */
void exp_profile(void)
{
    enum { W = 256 };
    static float px[W * W * 3];
    rt_image img;
    rt_camera cam = {0};
    int occ, smp, i, c;
    img.width = img.height = W;
    img.pixels = px;
    soft_camera(&cam);
    printf("occluder,x,reference,grid,jitter,halton,sobol\n");
    for (occ = SOFT_EDGE0; occ <= SOFT_EDGE30; occ++) {
        acc_scene a;
        static float row[RT_SAMPLE_SOBOL + 1][W];
        if (acc_scene_new(&a, 4)) exit(1);
        acc_check(soft_build(a.scene, SOFT_RECT, occ), "soft scene");
        acc_check(rt_scene_commit(a.scene), "commit");
        for (smp = RT_SAMPLE_GRID; smp <= RT_SAMPLE_SOBOL; smp++) {
            rt_settings st;
            rt_settings_default(&st);
            st.max_depth = 0;
            st.light_samples = 4;
            st.light_sampling = smp;
            acc_check(rt_render_tile(a.scene, &cam, &st, &img, 0, W / 2, W, W / 2 + 1, NULL), "render");
            for (i = 0; i < W; i++) row[smp][i] = px[3 * ((W / 2) * W + i)];
        }
        for (i = 0; i < W; i++) {
            ref_vec p = soft_pixel_point(W, W, i, W / 2);
            printf("%s,%.6f,%.8e", occ == SOFT_EDGE0 ? "edge0" : "edge30", p.x, soft_irradiance(SOFT_RECT, occ, p));
            for (c = 0; c <= RT_SAMPLE_SOBOL; c++) printf(",%.8e", (double)row[c][i]);
            printf("\n");
        }
        acc_scene_free(&a);
    }
}
