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

/* How the integer formats (PNG, PPM) turn linear floats into codes. */
#define WT_ENCODING_SRGB   0  /* the sRGB transfer function (IEC 61966-2-1); the
                                 PNG is tagged sRGB.  For linear-radiance scenes
                                 (our built-ins, model files) */
#define WT_ENCODING_LINEAR 1  /* the values as they are: code = round(v * 255)
                                 (or 65535), clamped; no colour chunk.  What NFF
                                 files mean: their colours went to the screen as
                                 written (SPD sky 0.078 0.361 0.753 -> 20 92 192) */

/* What wt_image_write_with writes besides the colour. */
typedef struct {
    int32_t encoding;        /* WT_ENCODING_*, for PNG and PPM; PFM and EXR
                                always store the linear floats */
    int32_t bits;            /* PNG and PPM: 8 (or 0) or 16 */
    /* OpenEXR only (else an error): extra float channels, each NULL or
     * width*height values (normal: *3), row 0 at the top, as
     * rt_render_layers fills them.  Channels Z, N.X N.Y N.Z, id. */
    const float *depth;
    const float *normal;
    const float *object;
} wt_write_options;

/* sRGB, 8 bits, no layers. */
void wt_write_options_default(wt_write_options *o);
/* "srgb" or "linear". */
const char *wt_encoding_name(int32_t encoding);
/* 8-bit codes of a linear float image by encoding: out holds w*h*3 bytes. */
void wt_image_to_8bit(const rt_image *img, int32_t encoding, unsigned char *out);

/* Writes img to path by its extension: .png (8 or 16 bits via libpng),
 * .ppm (binary P6, 8 or 16 bits), .pfm (linear float, bottom-up as PFM
 * says), .exr (OpenEXR, 32-bit float RGB plus the layers given; needs a
 * build with OpenEXR, see wt_exr_available).  The file is written to a
 * temporary name in the same directory and renamed on success, so a
 * failure never replaces a good file.  Returns 0 or -1 with a message in
 * err (also for options the format cannot honour: 16 bits in a float
 * file, layers outside EXR). */
int wt_image_write_with(const rt_image *img, const char *path, const wt_write_options *o, char *err,
                        size_t err_size);
/* wt_image_write_with the defaults (8-bit sRGB). */
int wt_image_write(const rt_image *img, const char *path, char *err, size_t err_size);

/* Checks, before any rendering, that wt_image_write_with could write path
 * with these options: a known extension, options the format takes, not a
 * directory, its directory exists and is writable.  0, or -1 with the
 * reason in err.  wt_image_check_path: with the defaults. */
int wt_image_check_path_with(const char *path, const wt_write_options *o, char *err, size_t err_size);
int wt_image_check_path(const char *path, char *err, size_t err_size);

/* 1 when this build writes and reads OpenEXR (libopenexr-dev found at
 * build time), else 0. */
int wt_exr_available(void);
/* Writes an EXR file (no atomic rename: wt_image_write_with does that).
 * 0 or -1 with a message. */
int wt_exr_write(const rt_image *img, const char *path, const wt_write_options *o, char *err, size_t err_size);
/* Reads one float channel of an EXR file ("R", "Z", "N.X", "id" ...) into
 * a malloc'd width*height array, row 0 at the top (for tests and tools).
 * 0, or -1 with a message (no such channel, not EXR, built without). */
int wt_exr_read_channel(const char *path, const char *channel, int32_t *width, int32_t *height, float **out,
                        char *err, size_t err_size);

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
/* wt_render_parallel over pixels x0 <= x < x1, y0 <= y < y1 of img only
 * (the camera still frames the whole img; a non-empty region inside it,
 * else RT_ERR_RANGE); progress counts the region's pixels.  The pixels
 * are those of the whole render, to the bit. */
rt_status wt_render_region(const rt_scene *s, const rt_camera *cam, const rt_settings *st, rt_image *img,
                           int32_t x0, int32_t y0, int32_t x1, int32_t y1, int32_t threads, rt_stats *stats,
                           void (*progress)(int done, int total, void *ud), void *ud, volatile int *cancel);
int32_t wt_cpu_count(void);
/* An rt_task_runner on pthreads for rt_scene_commit_parallel: ud points
 * to an int32_t thread count (0 or NULL = all cores). */
void wt_task_runner(void *ud, rt_task_fn fn, void *ctx, int32_t count);
/* Commits on wt_set_build_threads() threads (0, the default: all cores)
 * through wt_task_runner; the scene loaders below commit through it.
 * The tree does not depend on the thread count. */
rt_status wt_scene_commit(rt_scene *s);
void wt_set_build_threads(int32_t threads);
/* The thread count the scene loaders build (and read large NFF files)
 * on: wt_set_build_threads's, or all cores. */
int32_t wt_build_threads(void);
/* Memory for a scene block of `bytes` (block_alloc.c): a large one is
 * aligned to 2 MiB and asks for huge pages (fewer page faults in the
 * commit, fewer TLB misses in the walks), a small one is malloc'd.  NULL
 * when out of memory; release with free() (realloc is allowed). */
void *wt_block_alloc(size_t bytes);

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

/* Decodes a PNG or JPEG file into an RT_TEX_IMAGE texture (8-bit sRGB,
 * the file's 1-4 channels, other fields zero): t->pixels is malloc'd,
 * free((void *)t->pixels) when done.  0 or -1 with a message in err. */
int wt_texture_read(const char *path, rt_texture *t, char *err, size_t err_size);
/* The same for a PNG or JPEG file held in memory (a model's embedded
 * image), told apart by its first bytes; name is for the messages. */
int wt_texture_decode(const void *bytes, size_t size, const char *name, rt_texture *t, char *err, size_t err_size);

/* A scene loaded from a file or a built-in: owns its malloc'd block and
 * the decoded texture images an NFF file named (`ft ... image`).  A file's
 * scene whose commit leaves 16 MiB or more of the block unused is
 * compacted (rt_scene_compact) and its block shrunk to bytes: it renders
 * and refits, but does not rebuild. */
typedef struct {
    void *block;
    size_t bytes;
    rt_scene *scene;
    rt_camera camera;
    rt_nff_info info;
    double parse_ms, build_ms;   /* preprocessing: parse and BVH build */
    char notes[1024];            /* model files: warnings and notes for stderr, one per line ("" = none) */
    rt_nff_image *images;
    int32_t n_images;
} wt_scene;

/* Loads an NFF file (spd as in rt_load_nff).  0 or -1 with err filled
 * ("gears.nff:17: 'p' expects 144 vertices, got 3"). */
/* Reads a whole file into a malloc'd buffer: NULL with a message naming the
 * file on failure. */
char *wt_read_file(const char *path, size_t *len, char *err, size_t err_size);
/* wt_read_file for a large regular file without the copy: its pages are
 * mapped read-only (*mapped = 1; the text has no NUL after it), smaller
 * files and pipes are read (*mapped = 0).  Give it back with
 * wt_unmap_file(text, len, mapped).  The file must not shrink while
 * mapped (reading past its new end is a SIGBUS). */
char *wt_map_file(const char *path, size_t *len, int *mapped, char *err, size_t err_size);
void wt_unmap_file(char *text, size_t len, int mapped);
/* Replaces how the scene loaders read scene files (NULL = wt_read_file).
 * whitted-mpi reads on rank 0 and broadcasts the bytes.  Process-wide:
 * set it before loading, from one thread. */
typedef char *(*wt_file_reader)(const char *path, size_t *len, char *err, size_t err_size, void *ud);
void wt_set_file_reader(wt_file_reader fn, void *ud);
/* Reads a scene-side file (scene, camera path) through that reader. */
char *wt_read_scene_file(const char *path, size_t *len, char *err, size_t err_size);

int wt_scene_load_nff(wt_scene *ws, const char *path, int32_t spd, char *err, size_t err_size);

/* An NFF text read on threads (tools/nff_pieces.c; wt_scene_load_nff
 * uses it): load(ctx, n, get, ud) runs on one thread and passes n, get
 * and ud on to rt_load_nff_pieces, while the others read the text's n
 * pieces (rt_nff_read_piece, half a megabyte each, beginning at `p`
 * lines) into a ring of blocks; get returns piece i once it is read,
 * reading it (or one after it) itself rather than wait.  threads 0 = all
 * cores; with 1, or a text under 1 MiB, load gets n = 0 (read the text
 * alone).  Returns load's result. */
typedef int (*wt_nff_piece_load)(void *ctx, int32_t n_pieces, rt_nff_piece_fn get, void *ud);
int wt_nff_read_parallel(const char *text, size_t len, int32_t threads, wt_nff_piece_load load, void *ctx);
int wt_scene_load_builtin(wt_scene *ws, const char *name, char *err, size_t err_size);
void wt_scene_free(wt_scene *ws);

/* ---- Model files (tools/model_load.c, docs/formats.md): OBJ + MTL, PLY,
 * STL, glTF 2.0 (.gltf, .glb), read through Assimp's C API when whitted
 * was built with it (pkg-config assimp), added through the public API. */
#define WT_MODEL_NONE 0   /* not a model extension */
#define WT_MODEL_OBJ  1
#define WT_MODEL_PLY  2
#define WT_MODEL_STL  3
#define WT_MODEL_GLTF 4   /* .gltf and .glb */
#define WT_MODEL_PATH_MAX 1024

/* glTF 2.0 metallic-roughness (docs/formats.md): the factors, or one
 * texel's values, that wt_pbr_material turns into our material. */
typedef struct {
    rt_vec3 base;          /* base colour, linear */
    float alpha;           /* base alpha; 1 unless alphaMode is BLEND */
    float metallic, roughness, transmission, ior;
} wt_pbr;
/* Our material for p (docs/formats.md's table): F0 = mix(0.04, base,
 * metallic), kd = base (1 - metallic)(1 - transmission) alpha, ka = base
 * alpha, ks = F0, the Phong exponent of the roughness, kr = F0 (1 -
 * roughness)^2, and light through it for transmission or alpha < 1.
 * Inputs are clamped to [0, 1] (ior > 0, else 1.5). */
void wt_pbr_material(const wt_pbr *p, rt_material *m);
/* A metallicRoughnessTexture (mr: roughness in G, metallic in B, linear
 * bytes, times the factors) with the base colour texture (base, sRGB
 * bytes, or NULL: the factor), both as wt_texture_read decodes them,
 * evaluated by wt_pbr_material texel by texel on the larger of the two
 * grids (each sampled at its nearest texel): out[0..3] are the diffuse,
 * specular, reflective and (with transmission) transmissive colours as
 * 8-bit sRGB RGB textures, out[4] the Phong exponent over its largest as
 * a float texture (for RT_MAP_SHININESS); malloc'd pixels, or pixels
 * NULL where a colour is black everywhere or the exponent the same
 * everywhere.  *m is the material they multiply: 1 in the mapped
 * colours, 0 in the black ones, the largest exponent, the rest
 * wt_pbr_material's for f.  0, or -1 with a message (out of memory;
 * nothing allocated). */
#define WT_PBR_MAPS 5
int wt_pbr_bake(const wt_pbr *f, const rt_texture *base, const rt_texture *mr, rt_texture out[WT_PBR_MAPS],
                rt_material *m, char *err, size_t err_size);

/* A file's material, mapped to ours, with the texture paths as the file
 * names them (relative to the model's directory; "*N" is embedded texture
 * N of a .glb), "" when absent.  The paths are not read yet: they are for
 * the texture support to pick up. */
typedef struct {
    char name[128];
    rt_material material;
    char map_kd[WT_MODEL_PATH_MAX];     /* MTL map_Kd, glTF baseColorTexture */
    char map_bump[WT_MODEL_PATH_MAX];   /* MTL bump / map_bump (height) */
    char map_normal[WT_MODEL_PATH_MAX]; /* MTL norm, glTF normalTexture */
    char map_ks[WT_MODEL_PATH_MAX];     /* MTL map_Ks (specular colour) */
    char map_mr[WT_MODEL_PATH_MAX];     /* glTF metallicRoughnessTexture (G roughness, B metallic) */
    int32_t pbr;                        /* 1: material is wt_pbr_material(&pbr_factors) */
    wt_pbr pbr_factors;
} wt_model_material;

/* An image a model file carries inside it (a .glb's buffer views, a
 * .gltf's data: URIs), copied out of the importer's scene: "*N" in a
 * map path is images[N].  width 0: bytes is a PNG or JPEG file of size
 * bytes (wt_texture_decode); else width x height RGBA texels, 8-bit sRGB. */
typedef struct {
    unsigned char *bytes;
    size_t size;
    int32_t width, height;
} wt_model_image;

/* One indexed triangle mesh in world space (node transforms applied):
 * exactly what rt_scene_add_mesh takes.  malloc'd arrays.  A mesh the
 * file's node tree uses more than once (glTF nodes sharing a mesh) is
 * read once, in its own space (prototype 1), and placed by one
 * wt_model_instance per node instead of being copied. */
typedef struct {
    uint32_t vertices, triangles;
    float *positions;     /* 3 per vertex */
    float *normals;       /* 3 per vertex, or NULL (flat; STL's are dropped) */
    float *uvs;           /* 2 per vertex, or NULL */
    uint32_t *indices;    /* 3 per triangle, each < vertices */
    int32_t material;     /* index into wt_model.materials */
    int32_t prototype;    /* 1: not drawn itself, only by instances */
} wt_model_mesh;

/* A node that shows shared meshes: rt_scene_add_instance's map (3 rows
 * of 4, the node's world transform rounded to float) of one prototype,
 * or of a group of them when the node shows several (one object per
 * node, as rt_scene_add_group places them). */
typedef struct {
    int32_t mesh;         /* index into wt_model.meshes (a prototype), or */
    int32_t group;        /* >= 0: index into wt_model.groups instead */
    float xf[12];
} wt_model_instance;

/* The prototypes one node shows together (the same list at every node
 * that shows it: one group). */
typedef struct {
    int32_t *members;     /* indices into wt_model.meshes */
    int32_t count;
} wt_model_group;

typedef struct {
    int32_t format;                 /* WT_MODEL_* */
    wt_model_mesh *meshes;
    int32_t mesh_count;
    wt_model_instance *instances;   /* placements of prototype meshes */
    int32_t instance_count;
    wt_model_group *groups;
    int32_t group_count;
    wt_model_material *materials;   /* in order of first use by meshes */
    int32_t material_count;
    rt_light *lights;               /* the file's lights (glTF KHR_lights_punctual) */
    int32_t light_count;
    int32_t has_camera;             /* 1: camera is the file's first camera */
    rt_camera camera;
    wt_model_image *images;         /* embedded images ("*N" map paths) */
    int32_t image_count;
    rt_vec3 lo, hi;                 /* bounds of every triangle's vertices */
    uint32_t triangles;             /* summed over meshes */
    uint32_t skipped_primitives;    /* points and lines (not surfaces) */
    char notes[1024];               /* warnings and notes, one per line */
} wt_model;

/* WT_MODEL_* of path's extension (case-insensitive). */
int32_t wt_model_format(const char *path);
/* 1 if this build reads model files (was built with Assimp). */
int wt_model_have_assimp(void);
/* Reads a model file.  0, or -1 with one line in err naming the file
 * ("cube.obj: cannot read: OBJ: vertex index out of range"; unknown
 * extension; built without Assimp); on -1 *m holds nothing.  A missing
 * MTL is not an error: a warning in m->notes and the default material.
 * Free with wt_model_free. */
int wt_model_read(wt_model *m, const char *path, char *err, size_t err_size);
void wt_model_free(wt_model *m);
/* The same for bindings, which cannot mirror wt_model: a malloc'd model
 * (NULL with err filled on failure), its notes, its counts, and close. */
wt_model *wt_model_open(const char *path, char *err, size_t err_size);
void wt_model_close(wt_model *m);
const char *wt_model_notes(const wt_model *m);
/* format, meshes, materials, lights, has_camera, triangles in out[0..5]. */
void wt_model_counts(const wt_model *m, int32_t out[6]);
/* Adds (+=) to *cap what wt_model_add will put into a scene. */
void wt_model_capacity(const wt_model *m, rt_capacity *cap);

/* What wt_model_add added. */
typedef struct {
    int32_t objects;         /* object ids used */
    uint32_t degenerate;     /* zero-area triangles skipped */
    int32_t default_lights;  /* 1: the file had no light, the rig was added */
} wt_model_added;

/* Adds the model's materials, meshes and lights to an uncommitted scene
 * sized with wt_model_capacity; a file without lights gets the default
 * rig (wt_default_lights), one without a camera wt_camera_frame's for a
 * width x height image.  *cam (may be NULL) receives the camera, *added
 * (may be NULL) the counts.  0, or -1 with a message; on -1 the scene
 * holds part of the model (discard it). */
int wt_model_add(const wt_model *m, rt_scene *s, int32_t width, int32_t height, rt_camera *cam,
                 wt_model_added *added, char *err, size_t err_size);

/* The texture hand-over of model files (issue 18, docs/formats.md): the
 * maps the model's materials name (map_Kd, map_Ks, bump, norm, glTF base
 * colour, normal and metallic-roughness; files relative to path's
 * directory, or the file's embedded images), decoded into texels this
 * handle owns.  wt_scene_load_model (the CLI) and the Python binding both
 * go through it:
 *   1. wt_model_textures_open after wt_model_capacity: decodes every map
 *      once and adds (+=) to cap->textures what step 2 adds; NULL with a
 *      message naming the file and the material on failure (unreadable
 *      image, bad "*N").  A model without maps gets an empty handle.
 *   2. wt_model_textures_add after wt_model_add into a scene that was
 *      empty before it (the model's materials are ids 0..): adds the
 *      textures and binds them to the materials (and, for a glTF
 *      metallic-roughness map, replaces the material by the baked one).
 *      0, or -1 with a message (the scene then holds part of it: discard).
 *   3. wt_model_textures_close: frees the texels.  The scene's textures
 *      point into them: close only after the scene is no longer used
 *      (NULL is a no-op). */
typedef struct wt_model_textures wt_model_textures;
wt_model_textures *wt_model_textures_open(const wt_model *m, const char *path, rt_capacity *cap, char *err,
                                          size_t err_size);
int wt_model_textures_add(wt_model_textures *t, const wt_model *m, rt_scene *s, char *err, size_t err_size);
void wt_model_textures_close(wt_model_textures *t);

/* The same handle for an NFF file's `ft SLOT image PATH` lines
 * (docs/nff-extensions.md): each PATH (relative to path's directory)
 * decoded once; wt_scene_load_nff and Python's Scene.from_nff go through
 * it.  NULL with "file.nff:LINE: ..." in err.  Close as above, after the
 * scene. */
wt_model_textures *wt_nff_textures_open(const char *path, const char *text, size_t len, char *err, size_t err_size);
/* t's decoded images, for rt_load_nff_images / rt_load_nff_counted:
 * *count entries (NULL, 0 for t NULL). */
const rt_nff_image *wt_textures_images(const wt_model_textures *t, int32_t *count);

/* The default light rig (docs/formats.md): two directional lights set in
 * the camera's frame, a key of WT_DEFAULT_KEY from above-left of the eye
 * and a fill of WT_DEFAULT_FILL from its right.  RT_OK or an error status. */
#define WT_DEFAULT_LIGHT_COUNT 2
#define WT_DEFAULT_KEY 0.8f
#define WT_DEFAULT_FILL 0.3f
rt_status wt_default_lights(rt_scene *s, const rt_camera *cam);

/* Reads a model file into a new committed scene (as wt_scene_load_nff);
 * notes for stderr in ws->notes, among them one when the default rig was
 * added. */
int wt_scene_load_model(wt_scene *ws, const char *path, int32_t width, int32_t height, char *err, size_t err_size);
/* Any scene file by extension: .nff (spd as in rt_load_nff), or a model
 * (width x height frames it when it has no camera). */
int wt_scene_load_file(wt_scene *ws, const char *path, int32_t spd, int32_t width, int32_t height, char *err,
                       size_t err_size);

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

/* ---- batch queries for bindings (tools/batch.c; python/ calls them in
 * row or ray chunks from several threads, so each is one plain loop) ---- */

/* First hits of the pixel-centre eye rays of rows y0 <= y < y1 of a w x h
 * image of cam (as rt_pick gives them, tmin = the camera's hither): hits
 * holds (y1 - y0) * w entries, row by row.  The pinhole ray is used even
 * for a camera with an aperture.  RT_OK, or rt_pick's errors, RT_ERR_RANGE
 * for rows outside 0..h; nothing is written on an error found up front. */
rt_status wt_camera_hits(const rt_scene *s, const rt_camera *cam, int32_t w, int32_t h,
                         int32_t y0, int32_t y1, rt_hit *hits);
/* rt_occluded of n rays, each with the same tmin and tmax: occluded[i]
 * is 1 if something lies on ray i with tmin < t < tmax, else 0.  RT_OK or
 * the first error of rt_occluded (entries before it written). */
rt_status wt_occluded_many(const rt_scene *s, const rt_ray *rays, int32_t n, float tmin, float tmax,
                           int32_t *occluded);
/* 1 when the tools were built with libpng (the default); a PNG_FOUND=0
 * build (the portable Python wheel, mk/python.mk) refuses .png files, and
 * the binding encodes PNG itself from wt_image_to_8bit/16bit's codes. */
int wt_png_available(void);
/* The 16-bit codes wt_image_write_with puts in a 16-bit PNG or PPM:
 * width * height * 3 big-endian pairs in out (6 bytes a pixel). */
void wt_image_to_16bit(const rt_image *img, int32_t encoding, unsigned char *out);

#ifdef __cplusplus
}
#endif
#endif
