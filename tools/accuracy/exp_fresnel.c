/* exp_fresnel.c -- Schlick's approximation and the library's exact
 * Fresnel against the sine/tangent-law reference, entering and leaving
 * glass, water and diamond; their cost per call and in a render. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "experiments.h"
#include "measure.h"
#include "reference.h"
#include "internal.h"

typedef struct { const char *name; double ior; } medium;
static const medium media[] = {{"glass", 1.5}, {"water", 1.333}, {"diamond", 2.419}};
#define MEDIA (sizeof media / sizeof media[0])
#define DEG 0.017453292519943295

void exp_fresnel(void)
{
    size_t m;
    int dir, a;
    printf("material,ior,direction,angle_deg,cos_i,reference,schlick,exact,err_schlick,err_exact\n");
    for (m = 0; m < MEDIA; m++)
        for (dir = 0; dir < 2; dir++)
            for (a = 0; a <= 360; a++) {
                double th = a * 0.25 * DEG, ci = cos(th);
                float n1 = dir ? (float)media[m].ior : 1.0f, n2 = dir ? 1.0f : (float)media[m].ior;
                double r = ref_fresnel(ci, n1, n2);
                float s = rti_optics_schlick((float)ci, n1, n2), e = rti_optics_fresnel_exact((float)ci, n1, n2);
                printf("%s,%.3f,%s,%.2f,%.8f,%.9e,%.9e,%.9e,%.4e,%.4e\n", media[m].name, media[m].ior,
                       dir ? "leaving" : "entering", a * 0.25, ci, r, (double)s, (double)e, fabs(s - r), fabs(e - r));
            }
}

/* ns per call over a sweep of angles; the sink keeps the calls alive. */
static double ns_per_call(int exact, float n1, float n2)
{
    enum { CALLS = 4000000 };
    volatile float sink = 0;
    double best = INFINITY;
    int rep, i;
    for (rep = 0; rep < 3; rep++) {
        double t0 = acc_now_ms(), ms;
        float acc = 0;
        for (i = 0; i < CALLS; i++) {
            float c = (float)(i & 1023) * (1.0f / 1023.0f);
            acc += exact ? rti_optics_fresnel_exact(c, n1, n2) : rti_optics_schlick(c, n1, n2);
        }
        sink = acc;
        ms = acc_now_ms() - t0;
        if (ms < best) best = ms;
    }
    (void)sink;
    return best * 1e6 / CALLS;
}

void exp_fresnel_cost(void)
{
    size_t m;
    int dir, method;
    static const char *scenes[] = {"default", "mirrors"};
    printf("kind,case,method,ns_per_call_or_ms,cpu_ms,rays,max_abs,rms\n");
    /* Per call: error summaries over angles uniform in solid angle on the
     * incident side (cos uniform), where a renderer meets them. */
    for (m = 0; m < MEDIA; m++)
        for (dir = 0; dir < 2; dir++)
            for (method = 0; method < 2; method++) {
                float n1 = dir ? (float)media[m].ior : 1.0f, n2 = dir ? 1.0f : (float)media[m].ior;
                double mx = 0, sum = 0;
                int k, K = 2000;
                for (k = 0; k < K; k++) {
                    double ci = (k + 0.5) / K, r = ref_fresnel(ci, n1, n2);
                    double f = method ? rti_optics_fresnel_exact((float)ci, n1, n2) : rti_optics_schlick((float)ci, n1, n2);
                    double d = fabs(f - r);
                    if (d > mx) mx = d;
                    sum += d * d;
                }
                printf("call,%s_%s,%s,%.3f,0,0,%.4e,%.4e\n", media[m].name, dir ? "leaving" : "entering",
                       method ? "exact" : "schlick", ns_per_call(method, n1, n2), mx, sqrt(sum / K));
            }
    /* In a render: built-in scenes with RT_MAT_FRESNEL glass; the exact
     * equations' image is the reference. */
    for (m = 0; m < 2; m++) {
        acc_scene a;
        rt_camera cam = {0};
        rt_image img[2];
        acc_timing t[2];
        double *ref;
        size_t i, n = 160 * 120 * 3;
        acc_scene_load_builtin(&a, scenes[m], &cam);
        for (method = 0; method < 2; method++) {
            rt_settings st;
            rt_settings_default(&st);
            st.fresnel = method ? RT_FRESNEL_EXACT : RT_FRESNEL_SCHLICK;
            img[method] = acc_image(160, 120);
            t[method] = acc_render(a.scene, &cam, &st, &img[method]);
        }
        ref = malloc(sizeof(double) * n);
        for (i = 0; i < n; i++) ref[i] = img[1].pixels[i];
        for (method = 0; method < 2; method++) {
            acc_error e = acc_compare(&img[method], ref, NULL, 1);
            printf("render,%s,%s,%.3f,%.3f,%.0f,%.4e,%.4e\n", scenes[m], method ? "exact" : "schlick", t[method].ms,
                   t[method].cpu_ms, t[method].rays, e.max_abs, e.rmse);
            free(img[method].pixels);
        }
        free(ref);
        acc_scene_free(&a);
    }
}
