/* exp_aa.c -- antialiasing: a black sphere on the view axis against a
 * white background.  Seen from the axis the sphere's outline is an exact
 * circle on the image plane (its tangent cone is circular and the image
 * plane is perpendicular to it), of radius tan(asin(r / D)) / pitch
 * pixels, so every pixel's covered fraction is exact (box filter) and the
 * tent-filtered value is a 1-D integral of a closed-form column. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "experiments.h"
#include "measure.h"
#include "reference.h"

#define AA_W 64
#define AA_H 64
#define AA_D 10.0
#define AA_R 1.0
#define AA_FOV 20.0

static void aa_reference(int tent, double *ref, unsigned char *edge)
{
    double pitch = 2 * tan((double)(float)AA_FOV * 3.14159265358979323846 / 360) / (AA_H - 1);
    double R = tan(asin(AA_R / AA_D)) / pitch, cx = 0.5 * AA_W, cy = 0.5 * AA_H;
    int i, j, c;
    for (j = 0; j < AA_H; j++)
        for (i = 0; i < AA_W; i++) {
            double cov = tent ? ref_circle_tent(cx, cy, R, i + 0.5, j + 0.5)
                              : ref_circle_rect_area(cx, cy, R, i, j, i + 1, j + 1);
            size_t k = (size_t)j * AA_W + (size_t)i;
            for (c = 0; c < 3; c++) ref[3 * k + c] = 1 - cov;
            edge[k] = cov > 1e-12 && cov < 1 - 1e-12;
        }
}

void exp_aa(void)
{
    static const int ns[] = {1, 2, 3, 4, 6, 8, 11, 16};
    double *ref[2];
    unsigned char *edge[2];
    rt_image img = acc_image(AA_W, AA_H);
    rt_camera cam;
    rt_material black;
    acc_scene a;
    int f, aa;
    size_t i;
    if (acc_scene_new(&a, 2)) exit(1);
    rt_material_default(&black);
    black.diffuse.x = black.diffuse.y = black.diffuse.z = 0;
    black.ambient = black.diffuse;
    {
        rt_vec3 white = {1, 1, 1}, o = {0, 0, 0};
        acc_check(rt_scene_set_background(a.scene, white), "background");
        acc_check(rt_scene_add_sphere(a.scene, o, (float)AA_R,
                                      rt_scene_add_material(a.scene, &black), 0), "sphere");
    }
    acc_check(rt_scene_commit(a.scene), "commit");
    cam.from.x = 0; cam.from.y = 0; cam.from.z = (float)AA_D;
    cam.at.x = 0; cam.at.y = 0; cam.at.z = 0;
    cam.up.x = 0; cam.up.y = 1; cam.up.z = 0;
    cam.fov = (float)AA_FOV;
    cam.hither = 0;
    for (f = 0; f < 2; f++) {
        ref[f] = malloc(sizeof(double) * AA_W * AA_H * 3);
        edge[f] = malloc(AA_W * AA_H);
        aa_reference(f, ref[f], edge[f]);
    }
    printf("method,filter,n,spp,ms,cpu_ms,rays,rmse,max_abs,psnr,edge_rmse,edge_max,edge_pixels\n");
    for (f = RT_FILTER_BOX; f <= RT_FILTER_TENT; f++)
        for (aa = RT_AA_CENTER; aa <= RT_AA_JITTER; aa++)
            for (i = 0; i < sizeof ns / sizeof ns[0]; i++) {
                rt_settings st;
                acc_timing t;
                acc_error all, ed;
                if (aa == RT_AA_CENTER && i > 0) break;
                if (aa == RT_AA_GRID && ns[i] == 1) continue;
                rt_settings_default(&st);
                st.aa = aa;
                st.spp = ns[i];
                st.filter = f;
                t = acc_render(a.scene, &cam, &st, &img);
                all = acc_compare(&img, ref[f], NULL, 1);
                ed = acc_compare(&img, ref[f], edge[f], 1);
                printf("%s,%s,%d,%d,%.4f,%.4f,%.0f,%.6e,%.6e,%.3f,%.6e,%.6e,%d\n",
                       aa == RT_AA_CENTER ? "center" : aa == RT_AA_GRID ? "grid" : "jitter",
                       f == RT_FILTER_BOX ? "box" : "tent", ns[i], ns[i] * ns[i], t.ms, t.cpu_ms, t.rays, all.rmse,
                       all.max_abs, all.psnr, ed.rmse, ed.max_abs, ed.count / 3);
                fflush(stdout);
            }
    for (f = 0; f < 2; f++) { free(ref[f]); free(edge[f]); }
    free(img.pixels);
    acc_scene_free(&a);
}
