/* measure.h -- what every accuracy experiment needs: a scene in a
 * malloc'd block, a timed render (median of repeats in one run), and the
 * error of an image against a reference in linear radiance. */
#ifndef ACC_MEASURE_H
#define ACC_MEASURE_H

#include "whitted.h"

/* Repeats per timed configuration (median reported); --reps sets it. */
extern int acc_reps;

/* A scene in its own block; acc_scene_free releases it. */
typedef struct {
    void *block;
    rt_scene *scene;
} acc_scene;

/* Capacity for small hand-built scenes (n of everything). */
int acc_scene_new(acc_scene *a, uint32_t n);
void acc_scene_free(acc_scene *a);
/* Exits with a message when a library call failed (the tool's only error path). */
void acc_check(rt_status e, const char *what);

/* A w x h image (malloc'd pixels). */
rt_image acc_image(int w, int h);

typedef struct {
    double ms;       /* median wall time of acc_reps renders */
    double cpu_ms;   /* median CPU time of this thread (less hurt by a busy machine) */
    double rays;     /* eye + reflection + refraction + shadow rays of one render */
    rt_stats stats;
} acc_timing;

/* Renders img acc_reps times on this thread with rt_render; the image is
 * the last render's (every render is identical). */
acc_timing acc_render(const rt_scene *s, const rt_camera *cam, const rt_settings *st, rt_image *img);

typedef struct {
    double rmse, max_abs, psnr; /* psnr against peak (the reference's largest value) */
    int count;                  /* values compared */
} acc_error;

/* Error over the pixels where mask is non-zero (mask NULL = all), all
 * three channels; ref holds w*h*3 doubles. */
acc_error acc_compare(const rt_image *img, const double *ref, const unsigned char *mask, double peak);

double acc_now_ms(void);
double acc_median(double *v, int n);

/* An NFF file (our light convention, spd = 0) or a built-in scene,
 * committed; the camera it defines goes to *cam.  Exits on failure. */
void acc_scene_load_nff(acc_scene *a, const char *path, rt_camera *cam);
void acc_scene_load_builtin(acc_scene *a, const char *name, rt_camera *cam);
#endif
