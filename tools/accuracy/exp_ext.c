/* exp_ext.c -- the knobs of issue 18 against converged references:
 * lens samples (depth of field), glossy samples (a glossy mirror floor),
 * and texture filtering (nearest vs bilinear, with and without pixel
 * supersampling, on a textured floor running to the horizon).  Each row:
 * time of one render and its error against the reference. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "experiments.h"
#include "measure.h"

#define EXT_W 96
#define EXT_H 72

static void ext_scene(acc_scene *a, uint32_t textures)
{
    rt_capacity cap = {0};
    size_t bytes;
    cap.materials = 8; cap.spheres = 8; cap.planes = 2; cap.lights = 4; cap.textures = textures;
    bytes = rt_scene_bytes(&cap);
    a->block = malloc(bytes);
    if (!a->block) { fprintf(stderr, "accuracy: out of memory\n"); exit(1); }
    acc_check(rt_scene_init(a->block, bytes, &cap, &a->scene), "scene init");
}

static rt_vec3 v(float x, float y, float z) { rt_vec3 r; r.x = x; r.y = y; r.z = z; return r; }

/* Spheres at three depths on a checker floor, point lights only (so the
 * lens is the only sampled thing), or a glossy mirror floor. */
static void balls(acc_scene *a, int glossy_floor)
{
    rt_material m, f;
    rt_texture t;
    int32_t mb, mf, tc;
    ext_scene(a, 1);
    rt_material_default(&m);
    m.diffuse = m.ambient = v(0.8f, 0.3f, 0.2f);
    m.specular = v(0.4f, 0.4f, 0.4f); m.shininess = 40;
    rt_material_default(&f);
    f.diffuse = f.ambient = v(1, 1, 1);
    if (glossy_floor) {
        f.diffuse = f.ambient = v(0.1f, 0.1f, 0.1f);
        f.reflective = v(0.8f, 0.8f, 0.8f);
        f.gloss_reflect = 60;
    }
    memset(&t, 0, sizeof t);
    t.kind = RT_TEX_CHECKER; t.color0 = v(0.9f, 0.9f, 0.85f); t.color1 = v(0.15f, 0.15f, 0.2f);
    acc_check((mb = rt_scene_add_material(a->scene, &m)) < 0, "material");
    acc_check((mf = rt_scene_add_material(a->scene, &f)) < 0, "material");
    acc_check((tc = rt_scene_add_texture(a->scene, &t)) < 0, "texture");
    if (!glossy_floor) {
        acc_check(rt_scene_set_material_map(a->scene, mf, RT_MAP_DIFFUSE, tc, 1), "map");
        acc_check(rt_scene_set_material_map(a->scene, mf, RT_MAP_AMBIENT, tc, 1), "map");
    }
    acc_check(rt_scene_add_plane(a->scene, v(0, 0, 0), v(0, 1, 0), mf) < 0, "plane");
    acc_check(rt_scene_add_sphere(a->scene, v(-1.5f, 0.7f, 2.5f), 0.7f, mb, 0) < 0, "sphere");
    acc_check(rt_scene_add_sphere(a->scene, v(0.3f, 1, 0), 1, mb, 0) < 0, "sphere");
    acc_check(rt_scene_add_sphere(a->scene, v(2.2f, 1.2f, -4), 1.2f, mb, 0) < 0, "sphere");
    acc_check(rt_scene_add_point_light(a->scene, v(4, 6, 5), v(0.8f, 0.8f, 0.8f), RT_FALLOFF_NONE) < 0, "light");
    acc_check(rt_scene_set_background(a->scene, v(0.5f, 0.65f, 0.9f)), "background");
    acc_check(rt_scene_commit(a->scene), "commit");
}

static void cam_for(rt_camera *c, float aperture)
{
    memset(c, 0, sizeof *c);
    c->from = v(0, 1.8f, 7); c->at = v(0, 0.8f, 0); c->up = v(0, 1, 0); c->fov = 40;
    c->aperture = aperture;
    c->focal_distance = 7;
}

/* The mean of `seeds` renders: a converged reference when each is fine. */
static void reference(const acc_scene *a, const rt_camera *cam, rt_settings st, int seeds, double *ref)
{
    rt_image img = acc_image(EXT_W, EXT_H);
    int k;
    size_t i;
    for (i = 0; i < (size_t)EXT_W * EXT_H * 3; i++) ref[i] = 0;
    for (k = 0; k < seeds; k++) {
        st.seed = 1000u + (uint32_t)k;
        acc_check(rt_render(a->scene, cam, &st, &img, NULL), "reference render");
        for (i = 0; i < (size_t)EXT_W * EXT_H * 3; i++) ref[i] += img.pixels[i] / seeds;
    }
    free(img.pixels);
}

static const char *sampler_name(int s)
{
    return s == RT_SAMPLE_GRID ? "grid" : s == RT_SAMPLE_JITTER ? "jitter" : s == RT_SAMPLE_HALTON ? "halton" : "sobol";
}

/* One row: a render of scene a at settings st, its time and its error
 * against ref, as "name,n,n*n,ms,cpu_ms,rays,rmse,max_abs,psnr". */
static void row(const acc_scene *a, const rt_camera *cam, const rt_settings *st, rt_image *img, const double *ref,
                const char *name, int n)
{
    acc_timing t = acc_render(a->scene, cam, st, img);
    acc_error e = acc_compare(img, ref, NULL, 1);
    printf("%s,%d,%d,%.4f,%.4f,%.0f,%.6e,%.6e,%.3f\n", name, n, n * n, t.ms, t.cpu_ms, t.rays, e.rmse, e.max_abs,
           e.psnr);
    fflush(stdout);
}

/* The lens (glossy == 0: depth of field, the balls on a checker floor)
 * or the glossy floor's samples, n = ns[i], for every sampler from
 * first on, against the mean of `seeds` renders at top_n. */
static void sampler_sweep(int glossy, const int *ns, size_t count, int first, int top_n, int seeds)
{
    acc_scene a;
    rt_camera cam = {0};
    rt_settings st;
    int32_t *knob = glossy ? &st.glossy_samples : &st.lens_samples;
    rt_image img = acc_image(EXT_W, EXT_H);
    double *ref = malloc(sizeof(double) * EXT_W * EXT_H * 3);
    int smp;
    size_t i;
    if (!ref) { fprintf(stderr, "accuracy: out of memory\n"); exit(1); }
    balls(&a, glossy);
    cam_for(&cam, glossy ? 0 : 0.25f);
    rt_settings_default(&st);
    *knob = top_n;
    reference(&a, &cam, st, seeds, ref);
    printf("sampling,n,samples,ms,cpu_ms,rays,rmse,max_abs,psnr\n");
    for (smp = first; smp <= RT_SAMPLE_SOBOL; smp++)
        for (i = 0; i < count; i++) {
            rt_settings_default(&st);
            st.light_sampling = smp;
            *knob = ns[i];
            row(&a, &cam, &st, &img, ref, sampler_name(smp), ns[i]);
        }
    acc_scene_free(&a);
    free(ref);
    free(img.pixels);
}

void exp_lens(void)
{
    static const int ns[] = {1, 2, 3, 4, 6, 8, 12};
    sampler_sweep(0, ns, sizeof ns / sizeof ns[0], RT_SAMPLE_GRID, 32, 4);
}

void exp_glossy(void)
{
    static const int ns[] = {1, 2, 3, 4, 6, 8, 12, 16};
    sampler_sweep(1, ns, sizeof ns / sizeof ns[0], RT_SAMPLE_JITTER, RT_MAX_GLOSSY, 16);
}

/* The textured floor (a scene per filter: the filter is the texture's). */
static void floor_scene(acc_scene *a, const rt_material *f, const rt_texture *t)
{
    ext_scene(a, 1);
    acc_check(rt_scene_add_material(a->scene, f) < 0, "material");
    acc_check(rt_scene_add_texture(a->scene, t) < 0, "texture");
    acc_check(rt_scene_set_material_map(a->scene, 0, RT_MAP_DIFFUSE, 0, 1), "map");
    acc_check(rt_scene_set_material_map(a->scene, 0, RT_MAP_AMBIENT, 0, 1), "map");
    acc_check(rt_scene_add_plane(a->scene, v(0, 0, 0), v(0, 1, 0), 0) < 0, "plane");
    acc_check(rt_scene_add_point_light(a->scene, v(2, 5, 4), v(0.8f, 0.8f, 0.8f), RT_FALLOFF_NONE) < 0, "light");
    acc_check(rt_scene_commit(a->scene), "commit");
}

/* A floor with a 64 x 64 image texture (a smooth pattern with sharp
 * stripes) magnified near the camera and minified towards the horizon. */
void exp_texfilter(void)
{
    enum { T = 64 };
    static const int ns[] = {1, 2, 3, 4, 6, 8};
    static unsigned char tex[T * T * 3];
    acc_scene a;
    rt_camera cam = {0};
    rt_settings st;
    rt_material f;
    rt_texture t;
    rt_image img = acc_image(EXT_W, EXT_H);
    double *ref = malloc(sizeof(double) * EXT_W * EXT_H * 3);
    int x, y, filt;
    size_t i;
    for (y = 0; y < T; y++)
        for (x = 0; x < T; x++) {
            unsigned char *p = tex + 3 * (y * T + x);
            p[0] = (unsigned char)(128 + 100 * ((x / 4 + y / 4) % 2 ? 1 : -1));
            p[1] = (unsigned char)(x * 4);
            p[2] = (unsigned char)(y * 4);
        }
    rt_material_default(&f);
    f.diffuse = f.ambient = v(1, 1, 1);
    memset(&t, 0, sizeof t);
    t.kind = RT_TEX_IMAGE; t.width = T; t.height = T; t.channels = 3; t.format = RT_TEXEL_U8_SRGB; t.pixels = tex;
    t.scale_u = t.scale_v = 0.25f;
    floor_scene(&a, &f, &t);
    memset(&cam, 0, sizeof cam);
    cam.from = v(0, 1.2f, 3); cam.at = v(0, 0, -2); cam.up = v(0, 1, 0); cam.fov = 50;
    rt_settings_default(&st);
    st.aa = RT_AA_JITTER; st.spp = 24;
    reference(&a, &cam, st, 2, ref);
    printf("filter,spp,samples,ms,cpu_ms,rays,rmse,max_abs,psnr\n");
    for (filt = RT_TEXFILTER_BILINEAR; filt <= RT_TEXFILTER_NEAREST; filt++) {
        for (i = 0; i < sizeof ns / sizeof ns[0]; i++) {
            acc_scene b;
            t.filter = filt;
            floor_scene(&b, &f, &t);
            rt_settings_default(&st);
            st.aa = ns[i] > 1 ? RT_AA_JITTER : RT_AA_CENTER;
            st.spp = ns[i];
            row(&b, &cam, &st, &img, ref, filt == RT_TEXFILTER_BILINEAR ? "bilinear" : "nearest", ns[i]);
            acc_scene_free(&b);
        }
    }
    acc_scene_free(&a);
    free(ref);
    free(img.pixels);
}
