/* whitted.c -- the command-line renderer.  Exit codes: 0 ok, 1 render or
 * input error (one line on stderr), 2 usage error, 130 interrupted by
 * SIGINT (143 by SIGTERM), as a shell reports a process killed by it, so
 * `for f in *.nff; do whitted render "$f" || break; done` stops. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "cli_frontend.h"

/* Set by the first SIGINT/SIGTERM; the render's cancel flag.  The handler
 * is installed with SA_RESETHAND, so a second Ctrl-C kills at once. */
static volatile int interrupted = 0;
static void on_signal(int sig) { interrupted = sig; }

static void catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

static rt_status local_render(const wt_frontend *fe, const rt_scene *s, const rt_camera *cam, const rt_settings *st,
                              rt_image *img, int32_t threads, rt_stats *stats,
                              void (*on_progress)(int, int, void *), void *ud, volatile int *cancel);

static void usage(FILE *f)
{
    fprintf(f,
        "usage: whitted render [scene.nff|model.obj|...] [-o out.png|.ppm|.pfm|.exr] [options]\n"
        "       whitted pick [scene.nff] X Y [-W w -H h] [--scene NAME]\n"
        "       whitted --help | --version\n"
        "\n"
        "render options:\n"
        "  -o FILE            output image (default out.png): .png, .ppm, .pfm or .exr (the\n"
        "                     last two linear float; .exr needs a build with OpenEXR)\n"
        "  --encoding srgb|linear  how .png/.ppm store colours: sRGB, or the values as they\n"
        "                     are (default: linear for NFF files and --spd, as NFF means its\n"
        "                     colours; srgb for the built-in scenes)\n"
        "  --bits 8|16        bits per channel of .png/.ppm (default 8)\n"
        "  --ortho HEIGHT     orthographic camera along the scene's view, HEIGHT scene units tall\n"
        "  --region X0 Y0 X1 Y1  render only pixels X0 <= x < X1, Y0 <= y < Y1 of the frame\n"
        "                     (-W x -H) and write that crop; its pixels are the full render's\n"
        "  --layers LIST      extra .exr channels, comma-separated: depth (Z: distance from the\n"
        "                     eye, +inf for the background), normal (N.X N.Y N.Z), object (id, -1)\n"
        "  -W N, -H N         image size (default: the file's resolution, else 640x480)\n"
        "  --scene NAME       built-in scene when no file is given: default, lights, mirrors, extensions\n"
        "  --depth N          max secondary bounces, 0..64 (default 16; 0 = direct light)\n"
        "  --spp N            N x N samples per pixel (default 1 = pixel centre)\n"
        "  --aa grid|jitter   sub-pixel pattern when spp > 1 (default jitter)\n"
        "  --filter box|tent  pixel filter (default box)\n"
        "  --light-samples N  N x N samples per area light (default 8; powers of two suit sobol)\n"
        "  --sampling grid|jitter|halton|sobol  area-light sampling (default sobol)\n"
        "  --fresnel schlick|exact         Fresnel for glass materials (default exact)\n"
        "  --cutoff W         drop rays of weight < W (adaptive depth; default 0.001, 0 = off)\n"
        "  --aperture R       thin-lens radius (depth of field; default the scene's, 0 = pinhole)\n"
        "  --focal-distance D distance of the plane in focus (default the scene's, 0 = |at - from|)\n"
        "  --lens-samples N   N x N lens points per camera sample (default 4)\n"
        "  --glossy-samples N N x N rays per glossy reflection or refraction (default 4, 1..16)\n"
        "  --debug MODE       ambient, noshadow, normal, depth, object, raydepth\n"
        "  --spd              SPD benchmark procedure (513x513 corner rays, depth 5, SPD lights)\n"
        "  --stats            print ray statistics and times\n"
        "  --threads N        render threads (default: all cores)\n"
        "  -q                 no progress (on a terminal a redrawn line; otherwise, once\n"
        "                     a render has run 1 s, a line each 10%% or minute with the time left)\n"
        "  --partial          on Ctrl-C, write what was rendered to OUT.partial.EXT\n"
        "  --frames FILE      render an animation: one camera per line of FILE, 10 numbers, no\n"
        "                     keywords (from_xyz at_xyz up_xyz fov, e.g. 0 2 6 0 1 0 0 1 0 40);\n"
        "                     -o name.png writes name0000.png, name0001.png, ...\n"
        "                     (or give the pattern: -o frame%%03d.png)\n"
        "\n"
        "exit status: 0 done, 1 input or render error, 2 usage error, 130 interrupted\n"
        "(Ctrl-C; 143 SIGTERM): the old output file is kept.\n");
    fprintf(f, "\nscene files: .nff%s\n", wt_model_have_assimp()
                   ? ", and .obj (+ .mtl), .ply, .stl, .gltf, .glb through Assimp (docs/formats.md)"
                   : " only: this whitted was built without Assimp (no .obj/.ply/.stl/.gltf/.glb)");
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (!*s || *end || v < lo || v > hi) return 0;
    *out = (int)v;
    return 1;
}

static int pick_word(const char *s, const char *const *words, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!strcmp(s, words[i])) return i;
    return -1;
}

/* Progress on stderr: on a terminal one line redrawn in place (at most
 * ten times a second); otherwise, for logs, a first line after a second
 * (quick renders stay silent), then one at each 10% and at least every
 * minute.  Called from
 * one render thread at a time (the pool's lock); done / total are pixels
 * (tiles under whitted-mpi). */
typedef struct {
    int tty;
    double t0, last;            /* start and last output, ms */
    int last_step;              /* tens of percent last logged */
    int drawn;                  /* the terminal line is on screen */
} progress_view;

static void hms(char *buf, size_t n, double ms)
{
    long s = (long)(ms / 1000.0 + 0.5);
    if (s >= 3600) snprintf(buf, n, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
    else snprintf(buf, n, "%ld:%02ld", s / 60, s % 60);
}

static void progress(int done, int total, void *ud)
{
    progress_view *pv = ud;
    double now = wt_now_ms(), el = now - pv->t0;
    double frac = total > 0 ? (double)done / total : 1.0;
    int pct = (int)(100.0 * frac);
    char e[32], left[32];
    hms(e, sizeof e, el);
    if (frac > 0) hms(left, sizeof left, el * (1.0 - frac) / frac);
    else snprintf(left, sizeof left, "?");
    if (pv->tty) {
        if (done < total && now - pv->last < 100.0) return;
        pv->last = now;
        pv->drawn = 1;
        fprintf(stderr, "\rrendering %3d%%  %s elapsed, %s left  ", pct, e, left);
        if (done == total) { fprintf(stderr, "\n"); pv->drawn = 0; }
        return;
    }
    if (el < 1000.0 || done == total) return;
    if (pv->last > 0 && pct / 10 <= pv->last_step && now - pv->last < 60000.0) return;
    pv->last_step = pct / 10;
    pv->last = now;
    fprintf(stderr, "whitted: rendering %d%% (%s elapsed, about %s left)\n", pct, e, left);
}

typedef struct {
    const char *scene_file, *builtin, *out, *frames;
    int w, h, threads, quiet, stats, spd, partial;
    int encoding;               /* WT_ENCODING_*, -1 = by the scene (see default_encoding) */
    int layers;                 /* --layers: 1 depth, 2 normal, 4 object */
    int region[4], have_region; /* --region x0 y0 x1 y1 */
    float ortho;                /* --ortho HEIGHT: orthographic camera, 0 = the scene's */
    wt_write_options wo;
    rt_settings st;
    int px, py, have_pick;
    float aperture, focal;      /* < 0: the scene's */
} options;

static int usage_error(const char *fmt, const char *arg)
{
    fprintf(stderr, "whitted: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, " (see whitted --help)\n");
    return 2;
}

static int parse_args(int argc, char **argv, int pick, options *o)
{
    static const char *const debug_names[] = {"none", "ambient", "noshadow", "normal", "depth", "object", "raydepth"};
    static const char *const aa_names[] = {"center", "grid", "jitter"};
    static const char *const filter_names[] = {"box", "tent"};
    static const char *const sampling_names[] = {"grid", "jitter", "halton", "sobol"};
    static const char *const fresnel_names[] = {"schlick", "exact"};
    int i, positional = 0, aa_set = 0;
    for (i = 2; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int k;
#define NEED_VALUE() do { if (!v) return usage_error("%s needs a value", a); i++; } while (0)
        if (!strcmp(a, "-o")) { NEED_VALUE(); o->out = v; }
        else if (!strcmp(a, "-W")) { NEED_VALUE(); if (!parse_int(v, 1, 65536, &o->w)) return usage_error("-W expects 1..65536, got '%s'", v); }
        else if (!strcmp(a, "-H")) { NEED_VALUE(); if (!parse_int(v, 1, 65536, &o->h)) return usage_error("-H expects 1..65536, got '%s'", v); }
        else if (!strcmp(a, "--depth")) { NEED_VALUE(); if (!parse_int(v, 0, RT_MAX_DEPTH, &o->st.max_depth)) return usage_error("--depth expects 0..64, got '%s'", v); }
        else if (!strcmp(a, "--spp")) { NEED_VALUE(); if (!parse_int(v, 1, RT_MAX_SPP, &o->st.spp)) return usage_error("--spp expects 1..64, got '%s'", v); }
        else if (!strcmp(a, "--light-samples")) { NEED_VALUE(); if (!parse_int(v, 1, RT_MAX_SPP, &o->st.light_samples)) return usage_error("--light-samples expects 1..64, got '%s'", v); }
        else if (!strcmp(a, "--threads")) { NEED_VALUE(); if (!parse_int(v, 0, 256, &o->threads)) return usage_error("--threads expects 0..256, got '%s'", v); }
        else if (!strcmp(a, "--scene")) { NEED_VALUE(); o->builtin = v; }
        else if (!strcmp(a, "--frames") && !pick) { NEED_VALUE(); o->frames = v; }
        else if (!strcmp(a, "--debug")) {
            NEED_VALUE();
            if ((k = pick_word(v, debug_names, 7)) < 0) return usage_error("--debug expects ambient, noshadow, normal, depth, object or raydepth, got '%s'", v);
            o->st.debug = k;
        } else if (!strcmp(a, "--aa")) {
            NEED_VALUE();
            if ((k = pick_word(v, aa_names, 3)) < 0) return usage_error("--aa expects center, grid or jitter, got '%s'", v);
            o->st.aa = k; aa_set = 1;
        } else if (!strcmp(a, "--filter")) {
            NEED_VALUE();
            if ((k = pick_word(v, filter_names, 2)) < 0) return usage_error("--filter expects box or tent, got '%s'", v);
            o->st.filter = k;
        } else if (!strcmp(a, "--sampling")) {
            NEED_VALUE();
            if ((k = pick_word(v, sampling_names, 4)) < 0) return usage_error("--sampling expects grid, jitter, halton or sobol, got '%s'", v);
            o->st.light_sampling = k;
        } else if (!strcmp(a, "--fresnel")) {
            NEED_VALUE();
            if ((k = pick_word(v, fresnel_names, 2)) < 0) return usage_error("--fresnel expects schlick or exact, got '%s'", v);
            o->st.fresnel = k;
        } else if (!strcmp(a, "--cutoff")) {
            char *end;
            NEED_VALUE();
            o->st.cutoff = strtof(v, &end);
            if (*end || !(o->st.cutoff >= 0 && o->st.cutoff <= 1)) return usage_error("--cutoff expects 0..1, got '%s'", v);
        } else if (!strcmp(a, "--aperture") || !strcmp(a, "--focal-distance")) {
            char *end;
            float x;
            NEED_VALUE();
            x = strtof(v, &end);
            if (!*v || *end || !(x >= 0 && x < 1e30f)) return usage_error("--aperture and --focal-distance expect a distance >= 0, got '%s'", v);
            if (a[2] == 'a') o->aperture = x; else o->focal = x;
        } else if (!strcmp(a, "--lens-samples")) { NEED_VALUE(); if (!parse_int(v, 1, RT_MAX_SPP, &o->st.lens_samples)) return usage_error("--lens-samples expects 1..64, got '%s'", v); }
        else if (!strcmp(a, "--glossy-samples")) { NEED_VALUE(); if (!parse_int(v, 1, RT_MAX_GLOSSY, &o->st.glossy_samples)) return usage_error("--glossy-samples expects 1..16, got '%s'", v); }
        else if (!strcmp(a, "--spd")) o->spd = 1;
        else if (!strcmp(a, "--stats")) o->stats = 1;
        else if (!strcmp(a, "-q")) o->quiet = 1;
        else if (!strcmp(a, "--partial") && !pick) o->partial = 1;
        else if (!strcmp(a, "--encoding") && !pick) {
            static const char *const enc_names[] = {"srgb", "linear"};
            NEED_VALUE();
            if ((k = pick_word(v, enc_names, 2)) < 0) return usage_error("--encoding expects srgb or linear, got '%s'", v);
            o->encoding = k;
        } else if (!strcmp(a, "--layers") && !pick) {
            const char *p;
            NEED_VALUE();
            for (p = v; *p;) {
                size_t len = strcspn(p, ",");
                if (len == 5 && !strncmp(p, "depth", 5)) o->layers |= 1;
                else if (len == 6 && !strncmp(p, "normal", 6)) o->layers |= 2;
                else if (len == 6 && !strncmp(p, "object", 6)) o->layers |= 4;
                else return usage_error("--layers expects a comma-separated list of depth, normal, object; got '%s'", v);
                p += len;
                if (*p == ',') p++;
            }
            if (!o->layers) return usage_error("--layers expects depth, normal and/or object, got '%s'", v);
        } else if (!strcmp(a, "--ortho")) {
            char *end;
            NEED_VALUE();
            o->ortho = strtof(v, &end);
            if (*end || !(o->ortho > 0 && o->ortho < 3e38f)) return usage_error("--ortho expects a view height > 0, got '%s'", v);
        } else if (!strcmp(a, "--region") && !pick) {
            int j;
            for (j = 0; j < 4; j++) {
                if (i + 1 >= argc) return usage_error("%s needs four numbers: x0 y0 x1 y1", a);
                if (!parse_int(argv[++i], 0, 65536, &o->region[j]))
                    return usage_error("--region expects pixel numbers 0..65536, got '%s'", argv[i]);
            }
            o->have_region = 1;
        } else if (!strcmp(a, "--bits") && !pick) {
            NEED_VALUE();
            if (strcmp(v, "8") && strcmp(v, "16")) return usage_error("--bits expects 8 or 16, got '%s'", v);
            o->wo.bits = atoi(v);
        }
        else if (a[0] == '-' && a[1] && !(pick && (a[1] >= '0' && a[1] <= '9'))) return usage_error("unknown option '%s'", a);
        else {
            /* Positionals: [scene] for render; [scene] X Y for pick. */
            int num;
            if (pick && parse_int(a, -1000000, 1000000, &num) && positional >= 0) {
                if (!o->have_pick) { o->px = num; o->have_pick = 1; }
                else if (o->have_pick == 1) { o->py = num; o->have_pick = 2; }
                else return usage_error("unexpected argument '%s'", a);
            } else if (!o->scene_file && !o->have_pick) o->scene_file = a;
            else return usage_error("unexpected argument '%s'", a);
            positional++;
        }
#undef NEED_VALUE
    }
    if (o->st.spp > 1 && !aa_set) o->st.aa = RT_AA_JITTER;
    if (o->scene_file && o->builtin) return usage_error("give a scene file or --scene %s, not both", o->builtin);
    if (pick && o->have_pick != 2) return usage_error("%s", "pick needs the pixel X Y");
    return 0;
}

/* Loads on every rank; only rank 0 speaks.  A rank that fails makes all
 * of them stop, with its message. */
static int load(const options *o, wt_scene *ws, const wt_frontend *fe)
{
    char err[512];
    /* Model files without a camera are framed for the image's size. */
    int r = o->scene_file ? wt_scene_load_file(ws, o->scene_file, o->spd, o->w ? o->w : o->spd ? 512 : 640,
                                               o->h ? o->h : o->spd ? 512 : 480, err, sizeof err)
                          : wt_scene_load_builtin(ws, o->builtin ? o->builtin : "default", err, sizeof err);
    if (fe->agree(fe, r != 0, err, sizeof err)) {
        if (fe->rank == 0) fprintf(stderr, "whitted: %s\n", err);
        if (!r) wt_scene_free(ws);
        return -1;
    }
    if (o->ortho > 0) {
        /* The scene's view (from, at, up), looked along in parallel. */
        ws->camera.projection = RT_CAMERA_ORTHO;
        ws->camera.ortho_height = o->ortho;
    }
    if (ws->notes[0] && fe->rank == 0) {
        const char *p = ws->notes, *e;
        for (; *p; p = *e ? e + 1 : e) {
            e = strchr(p, '\n');
            if (!e) e = p + strlen(p);
            fprintf(stderr, "whitted: %.*s\n", (int)(e - p), p);
        }
    }
    return 0;
}

static void size_of(const options *o, const wt_scene *ws, int *w, int *h)
{
    *w = o->w; *h = o->h;
    if (o->spd) { *w = *w ? *w : 512; *h = *h ? *h : 512; }
    if (!*w) *w = ws->info.width ? ws->info.width : 640;
    if (!*h) *h = ws->info.height ? ws->info.height : 480;
}

/* CPU time of the whole process (every thread), in ms: beside the wall
 * clock, the trace time least disturbed by other jobs on a shared machine
 * (time spent waiting for a core is not in it; tools/bench/bench.py). */
static double cpu_now_ms(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts)) return 0;
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static void print_stats(const rt_stats *s, const wt_scene *ws, double trace_ms, double trace_cpu_ms, int threads)
{
    rt_capacity used;
    size_t bytes;
    int k;
    rt_scene_counts(ws->scene, &used, &bytes);
    printf("preprocessing_ms   %.2f (parse %.2f, build %.2f)\n", ws->parse_ms + ws->build_ms, ws->parse_ms, ws->build_ms);
    printf("trace_ms           %.2f (%d threads)\n", trace_ms, threads);
    printf("trace_cpu_ms       %.2f (all threads)\n", trace_cpu_ms);
    printf("eye_rays           %llu\n", (unsigned long long)s->eye_rays);
    printf("eye_hits           %llu\n", (unsigned long long)s->eye_hits);
    printf("reflection_rays    %llu\n", (unsigned long long)s->reflection_rays);
    printf("refraction_rays    %llu\n", (unsigned long long)s->refraction_rays);
    printf("shadow_rays        %llu\n", (unsigned long long)s->shadow_rays);
    for (k = 0; k < RT_KIND_COUNT; k++) printf("tests_%-12s %llu\n", rt_kind_name(k), (unsigned long long)s->tests[k]);
    printf("node_visits        %llu\n", (unsigned long long)s->node_visits);
    printf("max_stack          %llu\n", (unsigned long long)s->max_stack);
    printf("primitives         %u spheres, %u planes, %u triangles, %u polygons, %u cones, %u lights\n",
           used.spheres, used.planes, used.triangles, used.polygons, used.cones, used.lights);
    printf("scene_bytes        %zu\n", bytes);
}

/* NFF files (and --spd) were written for renderers that put their colours
 * on the screen as they are: a surface lit head-on by one light, and the
 * background, show the file's numbers.  Our built-in scenes are linear
 * radiance and get sRGB. */
static int is_nff_path(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash)) return 1;
    return !strcmp(dot, ".nff") || !strcmp(dot, ".NFF") || !strcmp(dot, ".Nff");
}

static int default_encoding(const options *o)
{
    if (o->encoding >= 0) return o->encoding;
    return o->spd || (o->scene_file && is_nff_path(o->scene_file)) ? WT_ENCODING_LINEAR : WT_ENCODING_SRGB;
}

/* out.png -> out.partial.png (the format stays the extension's). */
static void partial_name(const char *out, char *buf, size_t n)
{
    const char *dot = strrchr(out, '.'), *slash = strrchr(out, '/');
    if (!dot || (slash && dot < slash)) snprintf(buf, n, "%s.partial", out);
    else snprintf(buf, n, "%.*s.partial%s", (int)(dot - out), out, dot);
}

/* Writes the finished image, with the --layers asked for (EXR channels
 * from rt_render_layers: one more eye ray per pixel, on this process). */
/* The --region part of a w-wide array of k floats per pixel, packed. */
static void crop(float *dst, const float *src, int w, int k, const int *r)
{
    int y;
    for (y = r[1]; y < r[3]; y++)
        memcpy(dst + (size_t)(y - r[1]) * (size_t)(r[2] - r[0]) * (size_t)k,
               src + ((size_t)y * (size_t)w + (size_t)r[0]) * (size_t)k, (size_t)(r[2] - r[0]) * (size_t)k * sizeof *dst);
}

/* rt_render_layers for region r of a w x h frame, packed to the region's
 * size: traced into frame-sized arrays (the layers index the whole frame),
 * then cropped. */
static rt_status layers_cropped(const wt_scene *ws, const rt_camera *cam, const rt_settings *st, int w, int h,
                                const int *r, float *depth, float *normal, int32_t *obj)
{
    size_t px = (size_t)w * (size_t)h;
    float *fd = depth ? malloc(px * sizeof *fd) : NULL, *fn = normal ? malloc(px * 3 * sizeof *fn) : NULL;
    int32_t *fo = obj ? malloc(px * sizeof *fo) : NULL;
    rt_status e = RT_ERR_NO_MEMORY;
    int y;
    if ((!depth || fd) && (!normal || fn) && (!obj || fo)) {
        e = rt_render_layers(ws->scene, cam, st, w, h, r[0], r[1], r[2], r[3], fd, fn, fo);
        if (!e) {
            if (fd) crop(depth, fd, w, 1, r);
            if (fn) crop(normal, fn, w, 3, r);
            if (fo)
                for (y = r[1]; y < r[3]; y++)
                    memcpy(obj + (size_t)(y - r[1]) * (size_t)(r[2] - r[0]), fo + (size_t)y * (size_t)w + (size_t)r[0],
                           (size_t)(r[2] - r[0]) * sizeof *obj);
        }
    }
    free(fd); free(fn); free(fo);
    return e;
}

static int write_output(const options *o, const wt_scene *ws, const rt_camera *cam, const rt_image *full,
                        const char *out, char *msg, size_t n)
{
    wt_write_options wo = o->wo;
    rt_image cropped, *img = (rt_image *)(void *)full;
    size_t px, i;
    float *depth = NULL, *normal = NULL, *objf = NULL;
    int32_t *obj = NULL;
    int r = -1, whole[4];
    const int *reg = o->have_region ? o->region : whole;
    rt_status e;
    whole[0] = 0; whole[1] = 0; whole[2] = full->width; whole[3] = full->height;
    if (o->have_region) {
        /* The file holds the region only: a crop of the frame. */
        cropped.width = reg[2] - reg[0];
        cropped.height = reg[3] - reg[1];
        cropped.pixels = malloc((size_t)cropped.width * (size_t)cropped.height * 3 * sizeof(float));
        if (!cropped.pixels) { snprintf(msg, n, "out of memory for the region"); return -1; }
        crop(cropped.pixels, full->pixels, full->width, 3, reg);
        img = &cropped;
    }
    px = (size_t)img->width * (size_t)img->height;
    if (!o->layers) {
        r = wt_image_write_with(img, out, &wo, msg, n);
        if (img != full) free(img->pixels);
        return r;
    }
    if (o->layers & 1) depth = malloc(px * sizeof *depth);
    if (o->layers & 2) normal = malloc(px * 3 * sizeof *normal);
    if (o->layers & 4) { obj = malloc(px * sizeof *obj); objf = malloc(px * sizeof *objf); }
    if (((o->layers & 1) && !depth) || ((o->layers & 2) && !normal) || ((o->layers & 4) && (!obj || !objf)))
        snprintf(msg, n, "out of memory for the layers of a %dx%d image", (int)img->width, (int)img->height);
    else if ((e = layers_cropped(ws, cam, &o->st, full->width, full->height, reg, depth, normal, obj)))
        snprintf(msg, n, "layers: %s", rt_status_string(e));
    else {
        /* EXR channels are float: ids are exact up to 2^24. */
        if (obj)
            for (i = 0; i < px; i++) objf[i] = (float)obj[i];
        wo.depth = depth;
        wo.normal = normal;
        wo.object = objf;
        r = wt_image_write_with(img, out, &wo, msg, n);
    }
    free(depth); free(normal); free(obj); free(objf);
    if (img != full) free(img->pixels);
    return r;
}

/* Renders one image on every rank and writes it on rank 0: 0, or the
 * exit code (1 error, 130 / 143 interrupted). */
static int render_image(const options *o, const wt_frontend *fe, const wt_scene *ws, const rt_camera *cam,
                        rt_image *img, const char *out, int threads, rt_stats *stats, double *ms, double *cpu_ms)
{
    char msg[512];
    rt_status e;
    progress_view pv;
    double t0 = wt_now_ms(), c0 = cpu_now_ms();
    memset(&pv, 0, sizeof pv);
    pv.tty = isatty(2);
    pv.t0 = t0;
    if (o->have_region)
        e = wt_render_region(ws->scene, cam, &o->st, img, o->region[0], o->region[1], o->region[2], o->region[3],
                             threads, stats, o->quiet ? NULL : progress, &pv, &interrupted);
    else
        e = fe->render(fe, ws->scene, cam, &o->st, img, threads, stats,
                       (!o->quiet && fe->rank == 0) ? progress : NULL, &pv, &interrupted);
    *ms = wt_now_ms() - t0;
    *cpu_ms = cpu_now_ms() - c0;
    if (pv.drawn) fprintf(stderr, "\n");
    if (interrupted || e == RT_ERR_CANCELLED) {
        if (fe->rank != 0) return 128 + (interrupted ? interrupted : SIGINT);
        if (o->partial) {
            char part[4096 + 16];
            partial_name(out, part, sizeof part);
            options plain = *o;
            plain.layers = 0;           /* the colour rendered so far, without layers */
            if (write_output(&plain, ws, cam, img, part, msg, sizeof msg)) fprintf(stderr, "whitted: %s\n", msg);
            else fprintf(stderr, "whitted: interrupted; wrote the pixels rendered so far to %s, %s left unchanged\n",
                         part, out);
        } else if (interrupted == SIGTERM && fe->ranks > 1)
            /* mpirun sends SIGTERM to the survivors when a rank dies. */
            fprintf(stderr, "whitted: stopped by SIGTERM (a rank died, or the job was killed); %s left unchanged\n",
                    out);
        else
            fprintf(stderr, "whitted: interrupted; %s left unchanged\n", out);
        return 128 + (interrupted ? interrupted : SIGINT);
    }
    if (e) {
        fprintf(stderr, "whitted: render failed: %s\n", rt_status_string(e));
        return 1;
    }
    if (fe->rank == 0 && write_output(o, ws, cam, img, out, msg, sizeof msg)) {
        fprintf(stderr, "whitted: %s\n", msg);
        return 1;
    }
    return 0;
}

/* The cameras of --frames (read through the scene reader, so whitted-mpi
 * reads the file once), or the scene's one camera. */
static int cameras_of(const options *o, const wt_frontend *fe, const wt_scene *ws, rt_camera **cams, int32_t *n)
{
    char err[512];
    size_t len;
    char *text;
    int r = -1;
    if (!o->frames) {
        *cams = malloc(sizeof **cams);
        if (!*cams) return -1;
        **cams = ws->camera;
        *n = 1;
        return 0;
    }
    text = wt_read_scene_file(o->frames, &len, err, sizeof err);
    if (text) r = wt_camera_path_parse(text, len, o->frames, &ws->camera, cams, n, err, sizeof err);
    free(text);
    if (fe->agree(fe, r != 0, err, sizeof err)) {
        fprintf(stderr, "whitted: %s\n", err);
        if (!r) free(*cams);
        return -1;
    }
    return 0;
}

static int cmd_render(int argc, char **argv, const wt_frontend *fe)
{
    options o;
    wt_scene ws;
    rt_image img;
    rt_stats stats, total;
    rt_camera *cams = NULL;
    char msg[512], name[4096];
    int w, h, threads, r = 0;
    int32_t ncam = 0, i;
    rt_status e;
    double ms = 0, frame_ms, cpu_ms = 0, frame_cpu_ms;
    memset(&o, 0, sizeof o);
    o.aperture = o.focal = -1;
    rt_settings_default(&o.st);
    wt_write_options_default(&o.wo);
    o.encoding = -1;
    o.out = "out.png";
    if ((e = parse_args(argc, argv, 0, &o))) return e;
    o.st.spd = o.spd;
    wt_set_build_threads(o.threads);
    if (o.frames && wt_frame_name(o.out, 0, name, sizeof name, msg, sizeof msg)) {
        fprintf(stderr, "whitted: %s\n", msg);
        return 2;
    }
    /* The output is checked before anything is loaded or rendered: a typo
     * in the extension or a missing directory fails at once. */
    o.wo.encoding = default_encoding(&o);
    {
        /* The layers are checked as they will be written (any non-NULL
         * pointer stands for them here). */
        wt_write_options check = o.wo;
        if (o.layers & 1) check.depth = &o.st.epsilon;
        if (o.layers & 2) check.normal = &o.st.epsilon;
        if (o.layers & 4) check.object = &o.st.epsilon;
        e = fe->rank == 0 && wt_image_check_path_with(o.frames ? name : o.out, &check, msg, sizeof msg);
    }
    if (fe->agree(fe, e != 0, msg, sizeof msg)) {
        if (fe->rank == 0) fprintf(stderr, "whitted: %s\n", msg);
        return 1;
    }
    if (load(&o, &ws, fe)) return 1;
    if (o.aperture >= 0) ws.camera.aperture = o.aperture;
    if (o.focal >= 0) ws.camera.focal_distance = o.focal;
    if (cameras_of(&o, fe, &ws, &cams, &ncam)) { wt_scene_free(&ws); return 1; }
    for (i = 0; i < ncam; i++) {
        if (o.aperture >= 0) cams[i].aperture = o.aperture;
        if (o.focal >= 0) cams[i].focal_distance = o.focal;
    }
    size_of(&o, &ws, &w, &h);
    if (o.have_region) {
        const int *g = o.region;
        if (!(g[0] < g[2] && g[1] < g[3] && g[2] <= w && g[3] <= h)) {
            fprintf(stderr, "whitted: --region %d %d %d %d is not inside the %dx%d image (need 0 <= x0 < x1 <= %d, "
                    "0 <= y0 < y1 <= %d)\n", g[0], g[1], g[2], g[3], w, h, w, h);
            free(cams); wt_scene_free(&ws);
            return 2;
        }
        if (fe->render != local_render) {
            if (fe->rank == 0) fprintf(stderr, "whitted: --region is not supported by whitted-mpi\n");
            free(cams); wt_scene_free(&ws);
            return 2;
        }
    }
    img.width = w; img.height = h;
    /* Validate every camera before allocating: an oversized image is a size
     * error, not a failed gigabyte calloc.  Any non-NULL pointer passes. */
    img.pixels = &o.st.epsilon;
    for (i = 0; i < ncam; i++)
        if ((e = rt_render_check(ws.scene, &cams[i], &o.st, &img, msg, sizeof msg))) {
            if (o.frames) fprintf(stderr, "whitted: %s: camera %d: %s\n", o.frames, (int)i + 1, msg);
            else fprintf(stderr, "whitted: %s\n", msg);
            free(cams); wt_scene_free(&ws);
            return 1;
        }
    img.pixels = calloc((size_t)w * (size_t)h * 3, sizeof(float));
    snprintf(msg, sizeof msg, "out of memory for a %dx%d image", w, h);
    if (fe->agree(fe, !img.pixels, msg, sizeof msg)) {
        fprintf(stderr, "whitted: %s\n", msg);
        free(img.pixels); free(cams); wt_scene_free(&ws);
        return 1;
    }
    threads = o.threads ? o.threads : wt_cpu_count();
    catch_signals();
    memset(&total, 0, sizeof total);
    for (i = 0; i < ncam && !r; i++) {
        const char *out = o.out;
        if (o.frames) {
            wt_frame_name(o.out, i, name, sizeof name, msg, sizeof msg);
            out = name;
            if (!o.quiet) fprintf(stderr, "%sframe %d/%d -> %s\n", isatty(2) ? "\r" : "", (int)i + 1, (int)ncam, out);
        }
        r = render_image(&o, fe, &ws, &cams[i], &img, out, threads, &stats, &frame_ms, &frame_cpu_ms);
        rt_stats_add(&total, &stats);
        ms += frame_ms;
        cpu_ms += frame_cpu_ms;
    }
    if (!r && o.stats && fe->rank == 0) print_stats(&total, &ws, ms, cpu_ms, threads * fe->ranks);
    free(img.pixels);
    free(cams);
    wt_scene_free(&ws);
    return r;
}

static int cmd_pick(int argc, char **argv, const wt_frontend *fe)
{
    options o;
    wt_scene ws;
    rt_hit hit;
    int w, h;
    rt_status e;
    memset(&o, 0, sizeof o);
    o.aperture = o.focal = -1;
    rt_settings_default(&o.st);
    if ((e = parse_args(argc, argv, 1, &o))) return e;
    if (load(&o, &ws, fe)) return 1;
    size_of(&o, &ws, &w, &h);
    e = rt_pick(ws.scene, &ws.camera, w, h, o.px, o.py, &hit);
    if (e == RT_ERR_RANGE) {
        fprintf(stderr, "whitted: pixel (%d, %d) is outside the %dx%d image\n", o.px, o.py, w, h);
        wt_scene_free(&ws);
        return 2;
    }
    if (e < 0) {
        /* A camera (or scene) problem: say which, as render would. */
        char msg[512];
        rt_image probe;
        probe.width = w; probe.height = h; probe.pixels = &o.st.epsilon;
        if (rt_render_check(ws.scene, &ws.camera, &o.st, &probe, msg, sizeof msg) == RT_OK)
            snprintf(msg, sizeof msg, "pick: %s", rt_status_string(e));
        fprintf(stderr, "whitted: %s\n", msg);
        wt_scene_free(&ws);
        return 1;
    }
    if (e == RT_MISS) printf("pixel %d %d: background\n", o.px, o.py);
    else
        printf("pixel %d %d: object %d (%s) material %d t %.6g point %.6g %.6g %.6g normal %.4f %.4f %.4f\n", o.px, o.py,
               (int)hit.object, rt_kind_name(hit.kind), (int)hit.material, (double)hit.t, (double)hit.point.x,
               (double)hit.point.y, (double)hit.point.z, (double)hit.normal.x, (double)hit.normal.y,
               (double)hit.normal.z);
    wt_scene_free(&ws);
    return 0;
}

static rt_status local_render(const wt_frontend *fe, const rt_scene *s, const rt_camera *cam, const rt_settings *st,
                              rt_image *img, int32_t threads, rt_stats *stats,
                              void (*on_progress)(int, int, void *), void *ud, volatile int *cancel)
{
    (void)fe;
    return wt_render_parallel(s, cam, st, img, threads, stats, on_progress, ud, cancel);
}

static int local_agree(const wt_frontend *fe, int failed, char *err, size_t err_size)
{
    (void)fe; (void)err; (void)err_size;
    return failed ? -1 : 0;
}

int whitted_cli(int argc, char **argv, const wt_frontend *fe)
{
    static const wt_frontend local = {0, 1, local_render, local_agree, NULL};
    if (!fe) fe = &local;
    if (argc < 2) { usage(stderr); return 2; }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) { usage(stdout); return 0; }
    if (!strcmp(argv[1], "--version")) { printf("whitted %s\n", rt_version_string()); return 0; }
    if (!strcmp(argv[1], "render")) return cmd_render(argc, argv, fe);
    if (!strcmp(argv[1], "pick")) return cmd_pick(argc, argv, fe);
    fprintf(stderr, "whitted: unknown command '%s' (expected render or pick; see whitted --help)\n", argv[1]);
    return 2;
}

#ifndef WHITTED_CLI_NO_MAIN
int main(int argc, char **argv) { return whitted_cli(argc, argv, NULL); }
#endif
