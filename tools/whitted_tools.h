/* whitted_tools.h -- libwhitted_tools, the tools layer over the core: what
 * the CLI does, for any C program.  Unlike the core it allocates, does I/O
 * and starts threads.  Prefix wt_.
 *   - image files: wt_image_write (PNG via libpng, PPM, PFM; atomic: a
 *     failed write never replaces a good file), wt_image_check_path;
 *   - rendering on all cores: wt_render_parallel (a pthread pool over
 *     tiles; threads 0 = wt_cpu_count(); the image does not depend on the
 *     thread count), with a progress callback and a cancel flag;
 *   - scene files: wt_scene_load_nff / wt_scene_load_builtin (own their
 *     block; wt_scene_free), camera paths, framing.
 * Installed by `make install` beside whitted.h; build with
 *   cc app.c $(pkg-config --cflags --libs whitted_tools)
 * (static: libwhitted_tools.a libwhitted.a $(pkg-config --libs libpng)
 * -lpthread -lm).  tests/install_app.c is a complete example.  The
 * Python binding loads libwhitted_tools.so too.  Functions return 0 / -1
 * with a message in err, or an rt_status, as each says. */
#ifndef WHITTED_TOOLS_H
#define WHITTED_TOOLS_H

#include "whitted.h"

#ifdef __cplusplus
extern "C" {
#endif

/* sRGB transfer function (IEC 61966-2-1) of a linear value, clamped to [0, 1]. */
float wt_srgb_encode(float linear);
/* 8-bit sRGB of a linear float image: out holds w*h*3 bytes. */
void wt_image_to_srgb8(const rt_image *img, unsigned char *out);

/* Writes img to path by its extension: .png (8-bit sRGB via libpng), .ppm
 * (binary P6, 8-bit sRGB), .pfm (linear float, bottom-up as PFM says).
 * The file is written to a temporary name in the same directory and
 * renamed on success, so a failure never replaces a good file.  Returns 0
 * or -1 with a message in err. */
int wt_image_write(const rt_image *img, const char *path, char *err, size_t err_size);

/* Checks, before any rendering, that wt_image_write could write path: a
 * known extension, not a directory, its directory exists and is
 * writable.  0, or -1 with the reason in err. */
int wt_image_check_path(const char *path, char *err, size_t err_size);

/* Reads a PFM written by wt_image_write (for tests); pixels is malloc'd. */
int wt_pfm_read(const char *path, rt_image *img, char *err, size_t err_size);

/* Renders img on `threads` threads (0 = all cores) over square tiles (16 to 64 pixels); the
 * image and the summed stats do not depend on the thread count.  progress
 * (may be NULL) is called with pixels done / total (the whole image's)
 * from one thread at a time, through the core's rt_render_tile_progress
 * hook (at least every 64 pixels of a tile).  *cancel (may be NULL) set
 * non-zero (from a signal handler, another thread or progress itself)
 * stops every tile within 64 pixels: RT_ERR_CANCELLED, the finished
 * pixels in img. */
rt_status wt_render_parallel(const rt_scene *s, const rt_camera *cam, const rt_settings *st, rt_image *img,
                             int32_t threads, rt_stats *stats, void (*progress)(int done, int total, void *ud),
                             void *ud, volatile int *cancel);
int32_t wt_cpu_count(void);

/* The camera of a scene file that has none (docs/formats.md, "Camera"):
 * +Y up; it looks at the centre of the box lo..hi from azimuth
 * WT_FRAME_AZIMUTH degrees round +Y (0 = from +Z, towards +X positive) and
 * WT_FRAME_ELEVATION degrees above the box's centre, with a vertical fov
 * of WT_FRAME_FOV degrees, from the distance at which the box's
 * circumscribed sphere just touches the narrower side of a width x height
 * image: so every point of the box is in view, whatever its shape.  A
 * box of zero size is framed as a sphere of radius 1.  Returns 0, or -1
 * (cam unchanged) for NULL, a non-positive size, NaN/Inf or lo > hi. */
#define WT_FRAME_FOV 40.0
#define WT_FRAME_AZIMUTH 30.0
#define WT_FRAME_ELEVATION 25.0
int wt_camera_frame(rt_vec3 lo, rt_vec3 hi, int32_t width, int32_t height, rt_camera *cam);

/* A scene loaded from a file or a built-in: owns its malloc'd block. */
typedef struct {
    void *block;
    size_t bytes;
    rt_scene *scene;
    rt_camera camera;
    rt_nff_info info;
    double parse_ms, build_ms;   /* preprocessing: parse and BVH build */
} wt_scene;

/* Loads an NFF file (spd as in rt_load_nff).  0 or -1 with err filled
 * ("gears.nff:17: 'p' expects 144 vertices, got 3"). */
/* Reads a whole file into a malloc'd buffer: NULL with a message naming the
 * file on failure. */
char *wt_read_file(const char *path, size_t *len, char *err, size_t err_size);
/* Replaces how the scene loaders read scene files (NULL = wt_read_file).
 * whitted-mpi reads on rank 0 and broadcasts the bytes.  Process-wide:
 * set it before loading, from one thread. */
typedef char *(*wt_file_reader)(const char *path, size_t *len, char *err, size_t err_size, void *ud);
void wt_set_file_reader(wt_file_reader fn, void *ud);
/* Reads a scene-side file (scene, camera path) through that reader. */
char *wt_read_scene_file(const char *path, size_t *len, char *err, size_t err_size);

int wt_scene_load_nff(wt_scene *ws, const char *path, int32_t spd, char *err, size_t err_size);
int wt_scene_load_builtin(wt_scene *ws, const char *name, char *err, size_t err_size);
void wt_scene_free(wt_scene *ws);

/* A camera path (`--frames`, tools/camera_path.c): one camera per line,
 * from x y z  at x y z  up x y z  fov; '#' comments.  Each camera starts as
 * *base (hither and any other field).  *cams is malloc'd.  0, or -1 with
 * "path.txt:3: expected 10 numbers ..." in err. */
int wt_camera_path_parse(const char *text, size_t len, const char *name, const rt_camera *base, rt_camera **cams,
                         int32_t *count, char *err, size_t err_size);
/* Output name of frame i: pattern with one %d / %04d, or name.png ->
 * name0000.png.  0, or -1 with a message. */
int wt_frame_name(const char *pattern, int32_t frame, char *out, size_t n, char *err, size_t err_size);
double wt_now_ms(void);

#ifdef __cplusplus
}
#endif
#endif
