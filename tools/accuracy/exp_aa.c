/* exp_aa.c -- antialiasing against exact pixel coverage, on two scenes
 * seen by a camera at distance D on the z axis, white background:
 *   circle:   a black sphere on the view axis.  Its outline is an exact
 *             circle on the image plane (the tangent cone is circular and
 *             the image plane perpendicular to it) of radius
 *             tan(asin(r / D)) / pitch pixels.
 *   triangle: a black triangle in the plane z = 0, parallel to the image
 *             plane, so its image is the triangle mapped linearly; edges
 *             nearly horizontal, nearly vertical and diagonal (the cases
 *             that alias a regular sub-pixel grid).
 * Box filter: the value is 1 - covered fraction (exact areas); tent
 * filter (circle only): 1 - the tent-weighted coverage, a 1-D integral of
 * closed-form columns. */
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

/* The triangle in pixel coordinates (x right, y down). */
static const double tri_px[3][2] = {{8.3, 10.7}, {56.2, 12.1}, {10.1, 55.6}};

static double aa_pitch(void) { return 2 * tan((double)(float)AA_FOV * 3.14159265358979323846 / 360) / (AA_H - 1); }

static void aa_reference(int scene, int tent, double *ref, unsigned char *edge)
{
    double pitch = aa_pitch(), R = tan(asin(AA_R / AA_D)) / pitch, cx = 0.5 * AA_W, cy = 0.5 * AA_H;
    ref_vec tri[3];
    int i, j, c;
    for (i = 0; i < 3; i++) tri[i] = ref_v(tri_px[i][0], tri_px[i][1], 0);
    for (j = 0; j < AA_H; j++)
        for (i = 0; i < AA_W; i++) {
            double cov;
            size_t k = (size_t)j * AA_W + (size_t)i;
            if (scene) cov = ref_polygon_rect_area(tri, 3, i, j, i + 1, j + 1);
            else cov = tent ? ref_circle_tent(cx, cy, R, i + 0.5, j + 0.5)
                            : ref_circle_rect_area(cx, cy, R, i, j, i + 1, j + 1);
            for (c = 0; c < 3; c++) ref[3 * k + c] = 1 - cov;
            edge[k] = cov > 1e-12 && cov < 1 - 1e-12;
        }
}

static void aa_scene(int scene, acc_scene *a)
{
    rt_material black;
    rt_vec3 white = {1, 1, 1}, o = {0, 0, 0};
    int32_t m;
    if (acc_scene_new(a, 2)) exit(1);
    rt_material_default(&black);
    black.diffuse.x = black.diffuse.y = black.diffuse.z = 0;
    black.ambient = black.diffuse;
    acc_check(rt_scene_set_background(a->scene, white), "background");
    acc_check(m = rt_scene_add_material(a->scene, &black), "material");
    if (scene == 0) acc_check(rt_scene_add_sphere(a->scene, o, (float)AA_R, m, 0), "sphere");
    else {
        /* Pixel (px, py) sees world (x, y, 0) with x = (px - w/2) pitch D,
         * y = (h/2 - py) pitch D (camera on +z looking down -z, up +y). */
        rt_vec3 v[3];
        int i;
        for (i = 0; i < 3; i++) {
            v[i].x = (float)((tri_px[i][0] - 0.5 * AA_W) * aa_pitch() * AA_D);
            v[i].y = (float)((0.5 * AA_H - tri_px[i][1]) * aa_pitch() * AA_D);
            v[i].z = 0;
        }
        acc_check(rt_scene_add_polygon(a->scene, v, 3, m), "triangle");
    }
    acc_check(rt_scene_commit(a->scene), "commit");
}

void exp_aa(void)
{
    static const int ns[] = {1, 2, 3, 4, 6, 8, 11, 16};
    static const char *scene_name[] = {"circle", "triangle"};
    double *ref = malloc(sizeof(double) * AA_W * AA_H * 3);
    unsigned char *edge = malloc(AA_W * AA_H);
    rt_image img = acc_image(AA_W, AA_H);
    rt_camera cam = {0};
    int f, aa, sc;
    size_t i;
    cam.from.x = 0; cam.from.y = 0; cam.from.z = (float)AA_D;
    cam.at.x = 0; cam.at.y = 0; cam.at.z = 0;
    cam.up.x = 0; cam.up.y = 1; cam.up.z = 0;
    cam.fov = (float)AA_FOV;
    cam.hither = 0;
    printf("scene,method,filter,n,spp,ms,cpu_ms,rays,rmse,max_abs,psnr,edge_rmse,edge_max,edge_pixels\n");
    for (sc = 0; sc < 2; sc++) {
        acc_scene a;
        aa_scene(sc, &a);
        for (f = RT_FILTER_BOX; f <= (sc ? RT_FILTER_BOX : RT_FILTER_TENT); f++) {
            aa_reference(sc, f, ref, edge);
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
                    all = acc_compare(&img, ref, NULL, 1);
                    ed = acc_compare(&img, ref, edge, 1);
                    printf("%s,%s,%s,%d,%d,%.4f,%.4f,%.0f,%.6e,%.6e,%.3f,%.6e,%.6e,%d\n", scene_name[sc],
                           aa == RT_AA_CENTER ? "center" : aa == RT_AA_GRID ? "grid" : "jitter",
                           f == RT_FILTER_BOX ? "box" : "tent", ns[i], ns[i] * ns[i], t.ms, t.cpu_ms, t.rays,
                           all.rmse, all.max_abs, all.psnr, ed.rmse, ed.max_abs, ed.count / 3);
                    fflush(stdout);
                }
        }
        acc_scene_free(&a);
    }
    free(ref);
    free(edge);
    free(img.pixels);
}
