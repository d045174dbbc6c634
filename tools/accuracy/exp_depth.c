/* exp_depth.c -- recursion depth and the adaptive cut-off.
 *
 * The mirror corridor: planes z = 0 and z = 1, both with ka = a (La = 1),
 * kd = 0 and mirror weight rho per channel; a camera between them looking
 * obliquely down.  Every eye ray bounces between the planes forever, and
 * depth d (d + 1 hits) sees a (1 - rho^(d+1)) / (1 - rho); the infinite
 * depth radiance a / (1 - rho) is the reference for every pixel. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "experiments.h"
#include "measure.h"

#define COR_W 48
#define COR_H 48
#define SPD_W 96
#define SPD_H 96
static const double cor_a = 0.1, cor_rho[3] = {0.5, 0.8, 0.95};

static void corridor(acc_scene *a, rt_camera *cam)
{
    rt_material m;
    rt_vec3 p0 = {0, 0, 0}, p1 = {0, 0, 1}, n = {0, 0, 1}, one = {1, 1, 1};
    int32_t id;
    if (acc_scene_new(a, 2)) exit(1);
    rt_material_default(&m);
    m.diffuse.x = m.diffuse.y = m.diffuse.z = 0;
    m.ambient.x = m.ambient.y = m.ambient.z = (float)cor_a;
    m.reflective.x = (float)cor_rho[0]; m.reflective.y = (float)cor_rho[1]; m.reflective.z = (float)cor_rho[2];
    acc_check(rt_scene_set_ambient(a->scene, one), "ambient");
    acc_check(id = rt_scene_add_material(a->scene, &m), "material");
    acc_check(rt_scene_add_plane(a->scene, p0, n, id), "plane");
    acc_check(rt_scene_add_plane(a->scene, p1, n, id), "plane");
    acc_check(rt_scene_commit(a->scene), "commit");
    /* Rays from -11.6 to -41.6 degrees below the horizon: none parallel. */
    cam->from.x = 0; cam->from.y = 0; cam->from.z = 0.5f;
    cam->at.x = 1; cam->at.y = 0; cam->at.z = 0;
    cam->up.x = 0; cam->up.y = 0; cam->up.z = 1;
    cam->fov = 30;
    cam->hither = 0;
}

static double *corridor_reference(void)
{
    double *ref = malloc(sizeof(double) * COR_W * COR_H * 3);
    size_t i;
    int c;
    for (i = 0; i < COR_W * COR_H; i++)
        for (c = 0; c < 3; c++) ref[3 * i + c] = cor_a / (1 - cor_rho[c]);
    return ref;
}

static const char *scenes_dir(void)
{
    const char *d = getenv("WHITTED_SCENES");
    return d ? d : "scenes";
}

/* Scene i of the SPD-like set: 0 balls, 1 mount (SPD files), 2 the
 * built-in facing mirrors with a glass sphere. */
static const char *spd_name[] = {"balls", "mount", "mirrors"};
static void spd_scene(int i, acc_scene *a, rt_camera *cam)
{
    char path[1024];
    if (i == 2) { acc_scene_load_builtin(a, "mirrors", cam); return; }
    snprintf(path, sizeof path, "%s/spd/%s.nff", scenes_dir(), spd_name[i]);
    acc_scene_load_nff(a, path, cam);
}

static double *to_double(const rt_image *img)
{
    size_t i, n = (size_t)img->width * (size_t)img->height * 3;
    double *r = malloc(sizeof(double) * n);
    for (i = 0; i < n; i++) r[i] = img->pixels[i];
    return r;
}

static double peak_of(const double *r, size_t n)
{
    double p = 0;
    size_t i;
    for (i = 0; i < n; i++) if (r[i] > p) p = r[i];
    return p > 0 ? p : 1;
}

void exp_depth(void)
{
    static const int depths[] = {0, 1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 24, 32, 48, 64};
    static const int spd_ref_depth[] = {16, 12, 16};
    acc_scene a;
    rt_camera cam = {0};
    rt_image img = acc_image(COR_W, COR_H);
    double *ref = corridor_reference();
    size_t i;
    int s;
    printf("scene,depth,ms,cpu_ms,rays,rmse,max_abs,psnr,err_r,err_g,err_b,pred_r,pred_g,pred_b\n");
    corridor(&a, &cam);
    for (i = 0; i < sizeof depths / sizeof depths[0]; i++) {
        rt_settings st;
        acc_timing t;
        acc_error e;
        double err[3] = {0, 0, 0};
        size_t k;
        int c;
        rt_settings_default(&st);
        /* Depth alone: the default cut-off (1e-3) would end paths early. */
        st.cutoff = 0;
        st.max_depth = depths[i];
        t = acc_render(a.scene, &cam, &st, &img);
        e = acc_compare(&img, ref, NULL, cor_a / (1 - cor_rho[2]));
        for (k = 0; k < COR_W * COR_H; k++)
            for (c = 0; c < 3; c++) err[c] += (ref[3 * k + c] - img.pixels[3 * k + c]) / (COR_W * COR_H);
        printf("corridor,%d,%.4f,%.4f,%.0f,%.6e,%.6e,%.3f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e\n", depths[i], t.ms, t.cpu_ms, t.rays,
               e.rmse, e.max_abs, e.psnr, err[0], err[1], err[2],
               cor_a * pow(cor_rho[0], depths[i] + 1) / (1 - cor_rho[0]),
               cor_a * pow(cor_rho[1], depths[i] + 1) / (1 - cor_rho[1]),
               cor_a * pow(cor_rho[2], depths[i] + 1) / (1 - cor_rho[2]));
        fflush(stdout);
    }
    acc_scene_free(&a);
    free(ref);
    free(img.pixels);
    /* SPD scenes: no closed form, so the reference is a much deeper render. */
    img = acc_image(SPD_W, SPD_H);
    for (s = 0; s < 3; s++) {
        rt_settings st;
        double *deep, peak;
        spd_scene(s, &a, &cam);
        rt_settings_default(&st);
        st.cutoff = 0;
        st.max_depth = spd_ref_depth[s];
        acc_check(rt_render(a.scene, &cam, &st, &img, NULL), "render");
        deep = to_double(&img);
        peak = peak_of(deep, SPD_W * SPD_H * 3);
        for (i = 0; i < sizeof depths / sizeof depths[0] && depths[i] < spd_ref_depth[s]; i++) {
            acc_timing t;
            acc_error e;
            st.max_depth = depths[i];
            t = acc_render(a.scene, &cam, &st, &img);
            e = acc_compare(&img, deep, NULL, peak);
            printf("%s,%d,%.4f,%.4f,%.0f,%.6e,%.6e,%.3f,0,0,0,0,0,0\n", spd_name[s], depths[i], t.ms, t.cpu_ms, t.rays, e.rmse,
                   e.max_abs, e.psnr);
            fflush(stdout);
        }
        free(deep);
        acc_scene_free(&a);
    }
    free(img.pixels);
}

void exp_cutoff(void)
{
    static const float cuts[] = {0, 1e-4f, 3e-4f, 1e-3f, 3e-3f, 0.01f, 0.03f, 0.1f, 0.3f};
    static const int deep[] = {64, 16, 12, 16};
    int s, pass;
    printf("scene,max_depth,cutoff,ms,cpu_ms,rays,rmse,max_abs,psnr,rmse_vs_exact\n");
    for (s = 0; s < 4; s++)
        for (pass = 0; pass < 2; pass++) {
            acc_scene a;
            rt_camera cam = {0};
            rt_settings st;
            rt_image img;
            double *base, *exact = NULL, peak;
            int depth = pass ? deep[s] : 5, w = s ? SPD_W : COR_W, h = s ? SPD_H : COR_H;
            size_t i;
            if (s == 0) { corridor(&a, &cam); exact = corridor_reference(); }
            else spd_scene(s - 1, &a, &cam);
            img = acc_image(w, h);
            rt_settings_default(&st);
            /* The base is cut-off 0, not the default's 1e-3. */
            st.cutoff = 0;
            st.max_depth = depth;
            acc_check(rt_render(a.scene, &cam, &st, &img, NULL), "render");
            base = to_double(&img);
            peak = peak_of(base, (size_t)w * h * 3);
            for (i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
                acc_timing t;
                acc_error e, x;
                st.cutoff = cuts[i];
                t = acc_render(a.scene, &cam, &st, &img);
                e = acc_compare(&img, base, NULL, peak);
                if (exact) x = acc_compare(&img, exact, NULL, peak);
                else memset(&x, 0, sizeof x);
                printf("%s,%d,%g,%.4f,%.4f,%.0f,%.6e,%.6e,%.3f,%.6e\n", s ? spd_name[s - 1] : "corridor", depth,
                       (double)cuts[i], t.ms, t.cpu_ms, t.rays, e.rmse, e.max_abs, e.psnr, x.rmse);
                fflush(stdout);
            }
            free(base);
            free(exact);
            free(img.pixels);
            acc_scene_free(&a);
        }
}
