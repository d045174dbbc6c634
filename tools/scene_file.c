/* scene_file.c -- scenes from files for the tools: read the file, size the
 * block with the counting pass, allocate it, parse, commit; time both. */
#define _DEFAULT_SOURCE   /* MAP_POPULATE (Linux) is outside POSIX */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <fcntl.h>
#include <stdint.h>
#include <unistd.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include "whitted_tools.h"

double wt_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

/* Opens path for reading: the descriptor and its stat, or -1 with err
 * (a directory gets its own message: read() would fail with a bare
 * "read error"). */
static int open_file(const char *path, struct stat *sb, char *err, size_t n)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0) { snprintf(err, n, "%s: %s", path, strerror(errno)); return -1; }
    if (fstat(fd, sb) != 0) { snprintf(err, n, "%s: %s", path, strerror(errno)); close(fd); return -1; }
    if (S_ISDIR(sb->st_mode)) {
        close(fd);
        snprintf(err, n, "%s: is a directory, not a scene file", path);
        return -1;
    }
    return fd;
}

/* The bytes of fd to the end: a regular file in one read() of its size
 * (a buffer grown by doubling cost 0.09 s more on 87 MB: every page of
 * every copy faulted in), then on until read() says the end, for files
 * that grow and for pipes. */
static char *read_fd(int fd, const struct stat *sb, const char *path, size_t *len, char *err, size_t n)
{
    size_t cap = S_ISREG(sb->st_mode) && sb->st_size > 0 ? (size_t)sb->st_size + 1 : (size_t)1 << 16, used = 0;
    char *buf = malloc(cap);
    if (!buf) { snprintf(err, n, "%s: out of memory", path); return NULL; }
    for (;;) {
        ssize_t got;
        if (used == cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) { free(buf); snprintf(err, n, "%s: out of memory", path); return NULL; }
            buf = nb;
            cap *= 2;
        }
        got = read(fd, buf + used, cap - used);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) { free(buf); snprintf(err, n, "%s: read error", path); return NULL; }
        if (got == 0) break;
        used += (size_t)got;
    }
    *len = used;
    return buf;
}

char *wt_read_file(const char *path, size_t *len, char *err, size_t n)
{
    struct stat sb;
    char *buf;
    int fd = open_file(path, &sb, err, n);
    if (fd < 0) return NULL;
    buf = read_fd(fd, &sb, path, len, err, n);
    close(fd);
    return buf;
}

/* Below this a file is read: a mapping's set-up costs more than the copy. */
#define MAP_MIN_BYTES ((off_t)1 << 20)

char *wt_map_file(const char *path, size_t *len, int *mapped, char *err, size_t n)
{
    struct stat sb;
    char *buf = NULL;
    int fd = open_file(path, &sb, err, n);
    *mapped = 0;
    if (fd < 0) return NULL;
    if (S_ISREG(sb.st_mode) && sb.st_size >= MAP_MIN_BYTES && (uintmax_t)sb.st_size <= SIZE_MAX) {
        /* The page cache's own pages, mapped: 0.012 s for 87 MB against 0.09 s
         * to read them into fresh memory (parse_bench).  MAP_POPULATE maps
         * them all at once rather than fault by fault. */
#ifdef MAP_POPULATE
        void *m = mmap(NULL, (size_t)sb.st_size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
#else
        void *m = mmap(NULL, (size_t)sb.st_size, PROT_READ, MAP_PRIVATE, fd, 0);
#endif
        if (m != MAP_FAILED) {
            buf = m;
            *len = (size_t)sb.st_size;
            *mapped = 1;
        }
    }
    if (!buf) buf = read_fd(fd, &sb, path, len, err, n);
    close(fd);
    return buf;
}

void wt_unmap_file(char *text, size_t len, int mapped)
{
    if (mapped) munmap(text, len);
    else free(text);
}

static wt_file_reader reader = NULL;
static void *reader_ud = NULL;

void wt_set_file_reader(wt_file_reader fn, void *ud)
{
    reader = fn;
    reader_ud = ud;
}

char *wt_read_scene_file(const char *path, size_t *len, char *err, size_t n)
{
    return reader ? reader(path, len, err, n, reader_ud) : wt_read_file(path, len, err, n);
}

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

/* Bytes this machine can still give (Linux MemAvailable), or 0 if unknown.
 * WHITTED_MEM_AVAILABLE overrides it (to test the message). */
static unsigned long long memory_available(void)
{
    const char *env = getenv("WHITTED_MEM_AVAILABLE");
    unsigned long long kb = 0;
    char line[256];
    FILE *f;
    if (env && *env) return strtoull(env, NULL, 10);
    if (!(f = fopen("/proc/meminfo", "r"))) return 0;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "MemAvailable: %llu kB", &kb) == 1) break;
    fclose(f);
    return kb * 1024ull;
}

/* A large scene gives back what its commit no longer needs
 * (rt_scene_compact: the build's scratch and unused node room, about
 * two thirds of a block of triangles or spheres; the move costs about
 * 0.1 s per million triangles, counted in the build's time).  Small ones keep their
 * block as it is: their speed was measured with its section offsets
 * (docs/performance-notes.md, "Wide-node capacity"). */
#define SHRINK_MIN_BYTES ((size_t)16 << 20)
static void shrink_block(wt_scene *ws)
{
    size_t kept;
    void *nb;
    rt_scene *s;
    if (rt_scene_compact(ws->scene, &kept) != RT_OK || ws->bytes - kept < SHRINK_MIN_BYTES || kept > ws->bytes)
        return;
    if (!(nb = realloc(ws->block, kept))) return;   /* the old block is still whole */
    if (nb != ws->block) {
        /* realloc copied the first kept bytes: the scene takes them up */
        if (rt_scene_relocate(nb, &s) != RT_OK) abort();   /* cannot happen: they are a compacted scene */
        ws->scene = s;
    }
    ws->block = nb;
    ws->bytes = kept;
}

static int make_block(wt_scene *ws, const rt_capacity *cap, const char *name, char *err, size_t n)
{
    rt_status e;
    unsigned long long avail;
    ws->bytes = rt_scene_bytes(cap);
    if (!ws->bytes) { snprintf(err, n, "scene too large to size"); return -1; }
    /* Said before the block is touched: past this the kernel would kill the
     * process half-way through the parse, with no message. */
    avail = memory_available();
    if (avail && ws->bytes > avail) {
        snprintf(err, n, "%s: the scene needs %zu bytes, this machine has %llu available", name, ws->bytes, avail);
        return -1;
    }
    ws->block = wt_block_alloc(ws->bytes);
    if (!ws->block) { snprintf(err, n, "out of memory for a %zu-byte scene", ws->bytes); return -1; }
    e = rt_scene_init(ws->block, ws->bytes, cap, &ws->scene);
    if (e) { snprintf(err, n, "rt_scene_init: %s", rt_status_string(e)); free(ws->block); ws->block = NULL; return -1; }
    return 0;
}

/* What a file that is not NFF text is, from its first bytes (the
 * library would call it "unknown entity" with its raw bytes in the
 * message), or NULL for text. */
static const char *not_text(const unsigned char *b, size_t len)
{
    size_t i, bad = 0, k = len < 4096 ? len : 4096;
    if (len >= 8 && !memcmp(b, "\x89PNG\r\n\x1a\n", 8)) return "a PNG image";
    if (len >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff) return "a JPEG image";
    if (len >= 4 && !memcmp(b, "\x76\x2f\x31\x01", 4)) return "an OpenEXR image";
    if (len >= 3 && b[0] == 'P' && (b[1] == '6' || b[1] == 'F' || b[1] == 'f') && (b[2] == '\n' || b[2] == ' '))
        return b[1] == '6' ? "a PPM image" : "a PFM image";
    if (len >= 4 && !memcmp(b, "\x7f" "ELF", 4)) return "a program (ELF executable)";
    if (len >= 2 && b[0] == 0x1f && b[1] == 0x8b) return "gzip-compressed (unpack it first)";
    for (i = 0; i < k; i++)
        if (b[i] == 0 || (b[i] < 0x20 && b[i] != '\n' && b[i] != '\r' && b[i] != '\t' && b[i] != '\f' &&
                          b[i] != '\v'))
            bad++;
    return bad ? "a binary file" : NULL;
}

static void add_note(wt_scene *ws, const char *fmt, const char *name, long a, long b)
{
    size_t used = strlen(ws->notes);
    if (used) {
        if (used + 1 >= sizeof ws->notes) return;
        ws->notes[used++] = '\n';
        ws->notes[used] = 0;
    }
    snprintf(ws->notes + used, sizeof ws->notes - used, fmt, name, a, b);
}

struct wt_model_textures {
    rt_nff_image *images;
    int32_t n_images;
};

static int load_images(wt_model_textures *ws, const char *nff_path, const char *text, size_t len, char *err,
                       size_t n);

/* The message of the text's first parse error (rt_nff_capacity's, with the
 * file named), or 0 if it has none.  Asked only when something else failed
 * before the load (textures, memory), so that a file with a syntax error
 * still gets that error first. */
static int parse_error(const char *text, size_t len, const char *path, char *err, size_t n)
{
    rt_capacity exact;
    char msg[512], tmp[600];
    if (rt_nff_capacity(text, len, &exact, msg, sizeof msg) == RT_OK) return 0;
    /* The counting pass names no file; put it in front. */
    snprintf(tmp, sizeof tmp, "%s%s", base_name(path), strchr(msg, ':') ? strchr(msg, ':') : "");
    snprintf(err, n, "%s", tmp);
    return 1;
}

/* What the load needs on the thread that runs it (wt_nff_read_parallel). */
typedef struct {
    wt_scene *ws;
    const char *path, *text;
    size_t len;
    int32_t spd;
    char *err;
    size_t n;
} nff_job;

/* Sizes the block, opens the textures, loads (from the pieces, if any):
 * 0, or -1 with err filled (and ws freed). */
static int load_sized(void *ctx, int32_t n_pieces, rt_nff_piece_fn get, void *ud)
{
    nff_job *j = ctx;
    wt_scene *ws = j->ws;
    rt_capacity cap = {0};
    rt_status e;
    /* Sized by a scan that reads no numbers; the one real reading is the
     * load, which names the line of any error (and reads again should the
     * scan's light count be wrong, which tests/check_nff_bound.c says it
     * is not). */
    rt_nff_capacity_bound(j->text, j->len, &cap);
    if (cap.textures) {
        wt_model_textures *tx = wt_nff_textures_open(j->path, j->text, j->len, j->err, j->n);
        if (!tx) { parse_error(j->text, j->len, j->path, j->err, j->n); return -1; }
        /* The scene owns the texels from here (wt_scene_free frees them). */
        ws->images = tx->images;
        ws->n_images = tx->n_images;
        free(tx);
    }
    if (make_block(ws, &cap, base_name(j->path), j->err, j->n)) {
        parse_error(j->text, j->len, j->path, j->err, j->n);
        wt_scene_free(ws);
        return -1;
    }
    e = n_pieces ? rt_load_nff_pieces(ws->scene, j->text, j->len, base_name(j->path), j->spd, &ws->camera, &ws->info,
                                      ws->images, ws->n_images, &cap, n_pieces, get, ud)
                 : rt_load_nff_counted(ws->scene, j->text, j->len, base_name(j->path), j->spd, &ws->camera,
                                       &ws->info, ws->images, ws->n_images, &cap);
    if (e) { snprintf(j->err, j->n, "%s", rt_scene_last_error(ws->scene)); wt_scene_free(ws); return -1; }
    return 0;
}

int wt_scene_load_nff(wt_scene *ws, const char *path, int32_t spd, char *err, size_t n)
{
    size_t len;
    char *text;
    rt_status e;
    double t0 = wt_now_ms(), t1;
    int mapped = 0, r;
    nff_job job;
    memset(ws, 0, sizeof *ws);
    /* A replaced reader (whitted-mpi's broadcast) gives malloc'd bytes. */
    text = reader ? reader(path, &len, err, n, reader_ud) : wt_map_file(path, &len, &mapped, err, n);
    if (!text) return -1;
    {
        const char *what = not_text((const unsigned char *)text, len);
        if (what) {
            snprintf(err, n, "%s: is %s, not an NFF scene%s", base_name(path), what,
                     !strcmp(what, "a PNG image") ? " (did you mean -o?)" : "");
            wt_unmap_file(text, len, mapped);
            return -1;
        }
    }
    job.ws = ws;
    job.path = path;
    job.text = text;
    job.len = len;
    job.spd = spd;
    job.err = err;
    job.n = n;
    /* A large file is read on the build's threads (the same scene). */
    r = wt_nff_read_parallel(text, len, wt_build_threads(), load_sized, &job);
    t1 = wt_now_ms();
    wt_unmap_file(text, len, mapped);
    if (r) return -1;
    if (ws->info.entities == 0) {
        snprintf(err, n, "%s: the file is empty%s", base_name(path), len ? " (only blanks and comments)" : "");
        wt_scene_free(ws);
        return -1;
    }
    e = wt_scene_commit(ws->scene);
    if (!e) shrink_block(ws);   /* part of the build's time */
    ws->parse_ms = t1 - t0;
    ws->build_ms = wt_now_ms() - t1;
    if (e) { snprintf(err, n, "%s", rt_scene_last_error(ws->scene)); wt_scene_free(ws); return -1; }
    if (ws->info.skipped_polygons)
        add_note(ws, "note: %s: skipped %ld zero-area 'p' polygons (they cover nothing; first at line %ld)",
                 base_name(path), (long)ws->info.skipped_polygons, (long)ws->info.skipped_line);
    if (ws->info.skipped)
        add_note(ws, ws->info.skipped_polygons ? "note: %s: skipped %ld zero-area 'pp' patches (they cover nothing)"
                                               : "note: %s: skipped %ld zero-area 'pp' patches (they cover nothing; "
                                                 "first at line %ld)",
                 base_name(path), (long)ws->info.skipped, (long)ws->info.skipped_line);
    if (ws->info.lights == 0)
        add_note(ws, "warning: %s has no lights: the image is ambient light only", base_name(path), 0L, 0L);
    return 0;
}

/* An NFF file without a `v` block gets the camera model files get
 * (wt_camera_frame, docs/formats.md) for the image's size. */
static int frame_nff(wt_scene *ws, const char *path, int32_t width, int32_t height, char *err, size_t n)
{
    rt_vec3 lo, hi;
    if (ws->info.has_view) return 0;
    if (rt_scene_bounds(ws->scene, &lo, &hi) != RT_OK || wt_camera_frame(lo, hi, width, height, &ws->camera)) {
        snprintf(err, n, "%s: no 'v' block, and nothing finite to frame a camera on (only planes)", base_name(path));
        return -1;
    }
    add_note(ws, "note: %s has no 'v' block: the camera frames the scene's bounding box (docs/formats.md)",
             base_name(path), 0L, 0L);
    return 0;
}

int wt_scene_load_builtin(wt_scene *ws, const char *name, char *err, size_t n)
{
    rt_capacity cap = {0};
    rt_status e;
    memset(ws, 0, sizeof *ws);
    e = rt_builtin_capacity(name, &cap);
    if (e) { snprintf(err, n, "no built-in scene '%s'", name); return -1; }
    if (make_block(ws, &cap, name, err, n)) return -1;
    e = rt_load_builtin(ws->scene, name, &ws->camera);
    if (!e) e = wt_scene_commit(ws->scene);
    if (e) { snprintf(err, n, "%s", rt_scene_last_error(ws->scene)); wt_scene_free(ws); return -1; }
    return 0;
}

void wt_scene_free(wt_scene *ws)
{
    int32_t i;
    for (i = 0; i < ws->n_images; i++) {
        free((void *)ws->images[i].path);
        free((void *)ws->images[i].texture.pixels);
    }
    free(ws->images);
    free(ws->block);
    memset(ws, 0, sizeof *ws);
}

/* The ws->images entry of a model's map as the file names it, or -1. */
static int32_t find_image(const wt_model_textures *ws, const char *map)
{
    int32_t k;
    for (k = 0; k < ws->n_images; k++)
        if (ws->images[k].path && !strcmp(ws->images[k].path, map)) return k;
    return -1;
}

/* One map of a model: the file path relative to the model's directory,
 * or "*N", the model's embedded image N, decoded into a new ws->images
 * entry named map (once: materials that share an image share its
 * texels).  0, or -1 with err naming the material. */
static int model_image(wt_model_textures *ws, const wt_model *m, int32_t i, const char *map, const char *path, char *err,
                       size_t n)
{
    const char *slash = strrchr(path, '/');
    char full[2 * WT_MODEL_PATH_MAX];
    rt_nff_image *ni;
    rt_texture *t;
    int e;
    if (find_image(ws, map) >= 0) return 0;
    ni = realloc(ws->images, (size_t)(ws->n_images + 1) * sizeof *ni);
    if (!ni) { snprintf(err, n, "out of memory for textures"); return -1; }
    ws->images = ni;
    memset(&ni[ws->n_images], 0, sizeof *ni);
    if (!(ni[ws->n_images].path = strdup(map))) { snprintf(err, n, "out of memory for textures"); return -1; }
    t = &ni[ws->n_images].texture;
    if (map[0] == '*') {
        char *end;
        long k = strtol(map + 1, &end, 10);
        snprintf(full, sizeof full, "embedded image %s", map + 1);
        if (end == map + 1 || *end || k < 0 || k >= m->image_count) {
            snprintf(err, n, "names embedded image '%s', the file holds %d", map, (int)m->image_count);
            e = -1;
        } else if (!m->images[k].width) {
            e = wt_texture_decode(m->images[k].bytes, m->images[k].size, full, t, err, n);
        } else {
            const wt_model_image *im = &m->images[k];
            void *px = malloc(im->size);
            if (!px) { snprintf(err, n, "out of memory for textures"); e = -1; }
            else {
                memcpy(px, im->bytes, im->size);
                t->kind = RT_TEX_IMAGE; t->format = RT_TEXEL_U8_SRGB; t->channels = 4;
                t->width = im->width; t->height = im->height; t->pixels = px;
                e = 0;
            }
        }
    } else {
        if (map[0] == '/' || !slash) snprintf(full, sizeof full, "%s", map);
        else snprintf(full, sizeof full, "%.*s/%s", (int)(slash - path), path, map);
        e = wt_texture_read(full, t, err, n);
    }
    if (e) {
        char tmp[512];
        free((void *)ni[ws->n_images].path);
        ni[ws->n_images].path = NULL;
        snprintf(tmp, sizeof tmp, "%s: material '%s': %s", base_name(path), m->materials[i].name, err);
        snprintf(err, n, "%s", tmp);
        return -1;
    }
    ws->n_images++;
    return 0;
}

/* The texture hand-over of model files (issue 18): the maps wt_model_read
 * found (files relative to the model's directory, or the file's embedded
 * images), decoded into ws->images.  With s NULL it decodes and counts
 * the textures it will add into cap->textures; with s it binds them to
 * the model's materials, whose ids are 0.. in order (wt_model_add into an
 * empty scene): MTL map_Kd / glTF base colour to diffuse and ambient,
 * map_Ks to specular (and to the mirror term where Ks is the mirror's
 * weight, illum 3 and up), bump to a height of 0.002 of the model's
 * bounding-box diagonal per unit of the map (the file gives no scale we
 * read), normal maps as they are.  A glTF metallicRoughnessTexture is
 * evaluated with the base colour texel by texel (wt_pbr_bake) into the
 * diffuse, specular, mirror (and transmission) colours and the Phong
 * exponent.  Assimp's v runs up from the bottom of the image for every
 * format (OBJ's as the file has it; glTF's, which runs down, it flips on
 * import), ours down from the top: every map is flipped back. */
enum { MAP_KD, MAP_BUMP, MAP_NORMAL, MAP_KS, MAP_MR, MAPS };

static int model_textures(wt_model_textures *ws, const wt_model *m, const char *path, rt_scene *s, rt_capacity *cap,
                          char *err, size_t n)
{
    int32_t i, k;
    rt_vec3 d = {m->hi.x - m->lo.x, m->hi.y - m->lo.y, m->hi.z - m->lo.z};
    float diag = sqrtf(d.x * d.x + d.y * d.y + d.z * d.z);
    for (i = 0; i < m->material_count; i++) {
        const wt_model_material *mm = &m->materials[i];
        const char *maps[MAPS];
        rt_texture *base = NULL, *mr = NULL;
        maps[MAP_KD] = mm->map_kd; maps[MAP_BUMP] = mm->map_bump; maps[MAP_NORMAL] = mm->map_normal;
        maps[MAP_KS] = mm->map_ks; maps[MAP_MR] = mm->pbr ? mm->map_mr : "";
        for (k = 0; k < MAPS; k++) {
            rt_texture t;
            int32_t id, at;
            int e;
            if (!maps[k][0]) continue;
            if (!s) {
                if (model_image(ws, m, i, maps[k], path, err, n)) return -1;
                /* The metallic-roughness image is not a texture itself. */
                cap->textures += k == MAP_MR ? WT_PBR_MAPS : 1;
                continue;
            }
            at = find_image(ws, maps[k]);
            if (k == MAP_KD) base = &ws->images[at].texture;
            if (k == MAP_MR) { mr = &ws->images[at].texture; continue; }
            t = ws->images[at].texture;
            /* heights and normals are data, not colour */
            if (k == MAP_BUMP || k == MAP_NORMAL) t.format = RT_TEXEL_U8_LINEAR;
            t.scale_v = -1; t.offset_v = 1;   /* Assimp's v runs up (see above) */
            if ((id = rt_scene_add_texture(s, &t)) < 0) e = 1;
            else if (k == MAP_KD)
                e = rt_scene_set_material_map(s, i, RT_MAP_DIFFUSE, id, 1) ||
                    rt_scene_set_material_map(s, i, RT_MAP_AMBIENT, id, 1);
            else if (k == MAP_BUMP) e = rt_scene_set_material_map(s, i, RT_MAP_BUMP, id, 0.002f * diag);
            else if (k == MAP_NORMAL) e = rt_scene_set_material_map(s, i, RT_MAP_NORMAL, id, 1);
            else {
                const rt_vec3 kr = mm->material.reflective;
                e = rt_scene_set_material_map(s, i, RT_MAP_SPECULAR, id, 1) ||
                    ((kr.x > 0 || kr.y > 0 || kr.z > 0) && rt_scene_set_material_map(s, i, RT_MAP_REFLECTIVE, id, 1));
            }
            if (e) {
                snprintf(err, n, "material '%s': %s", mm->name, rt_scene_last_error(s));
                return -1;
            }
        }
        if (mr) {
            static const int32_t slot[WT_PBR_MAPS] = {RT_MAP_DIFFUSE, RT_MAP_SPECULAR, RT_MAP_REFLECTIVE,
                                                      RT_MAP_TRANSMISSIVE, RT_MAP_SHININESS};
            rt_texture out[WT_PBR_MAPS];
            rt_material baked;
            if (wt_pbr_bake(&mm->pbr_factors, base, mr, out, &baked, err, n)) return -1;
            for (k = 0; k < WT_PBR_MAPS; k++) {
                rt_nff_image *ni;
                int32_t id;
                /* A black map: none (the base colour leaves the diffuse slot). */
                if (!out[k].pixels) {
                    if (rt_scene_set_material_map(s, i, slot[k], -1, 1)) {
                        for (k++; k < WT_PBR_MAPS; k++) free((void *)out[k].pixels);
                        snprintf(err, n, "material '%s': %s", mm->name, rt_scene_last_error(s));
                        return -1;
                    }
                    continue;
                }
                ni = realloc(ws->images, (size_t)(ws->n_images + 1) * sizeof *ni);
                if (!ni) {
                    for (; k < WT_PBR_MAPS; k++) free((void *)out[k].pixels);
                    snprintf(err, n, "out of memory for textures");
                    return -1;
                }
                ws->images = ni;
                memset(&ni[ws->n_images], 0, sizeof *ni);
                ni[ws->n_images++].texture = out[k];
                out[k].scale_v = -1; out[k].offset_v = 1;   /* on the grids of the images it baked */
                if ((id = rt_scene_add_texture(s, &out[k])) < 0 || rt_scene_set_material_map(s, i, slot[k], id, 1)) {
                    for (k++; k < WT_PBR_MAPS; k++) free((void *)out[k].pixels);
                    snprintf(err, n, "material '%s': %s", mm->name, rt_scene_last_error(s));
                    return -1;
                }
            }
            if (rt_scene_set_material(s, i, &baked)) {
                snprintf(err, n, "material '%s': %s", mm->name, rt_scene_last_error(s));
                return -1;
            }
        }
    }
    return 0;
}

void wt_model_textures_close(wt_model_textures *t)
{
    int32_t i;
    if (!t) return;
    for (i = 0; i < t->n_images; i++) {
        free((void *)t->images[i].path);
        free((void *)t->images[i].texture.pixels);
    }
    free(t->images);
    free(t);
}

wt_model_textures *wt_model_textures_open(const wt_model *m, const char *path, rt_capacity *cap, char *err,
                                          size_t n)
{
    wt_model_textures *t = calloc(1, sizeof *t);
    if (!t) { snprintf(err, n, "%s: out of memory for textures", base_name(path)); return NULL; }
    if (model_textures(t, m, path, NULL, cap, err, n)) { wt_model_textures_close(t); return NULL; }
    return t;
}

int wt_model_textures_add(wt_model_textures *t, const wt_model *m, rt_scene *s, char *err, size_t n)
{
    return model_textures(t, m, "", s, NULL, err, n);
}

/* Model files (tools/model_load.c): read, size, add, commit; the notes
 * the CLI prints go into ws->notes. */
int wt_scene_load_model(wt_scene *ws, const char *path, int32_t width, int32_t height, char *err, size_t n)
{
    wt_model m;
    wt_model_added a;
    rt_capacity cap = {0};
    wt_model_textures *tx;
    int e;
    double t0 = wt_now_ms(), t1;
    memset(ws, 0, sizeof *ws);
    if (wt_model_read(&m, path, err, n)) return -1;
    memset(&cap, 0, sizeof cap);
    wt_model_capacity(&m, &cap);
    if (!(tx = wt_model_textures_open(&m, path, &cap, err, n))) { wt_model_free(&m); return -1; }
    if (make_block(ws, &cap, base_name(path), err, n)) {
        wt_model_textures_close(tx);
        wt_model_free(&m);
        wt_scene_free(ws);
        return -1;
    }
    e = wt_model_add(&m, ws->scene, width, height, &ws->camera, &a, err, n) ||
        wt_model_textures_add(tx, &m, ws->scene, err, n);
    /* The scene owns the texels from here (wt_scene_free frees them). */
    ws->images = tx->images;
    ws->n_images = tx->n_images;
    free(tx);
    if (e) {
        /* err names no file yet. */
        char tmp[512];
        snprintf(tmp, sizeof tmp, "%s: %s", base_name(path), err);
        snprintf(err, n, "%s", tmp);
        wt_model_free(&m);
        wt_scene_free(ws);
        return -1;
    }
    snprintf(ws->notes, sizeof ws->notes, "%s", m.notes);
    if (a.default_lights) {
        size_t used = strlen(ws->notes);
        snprintf(ws->notes + used, sizeof ws->notes - used, "%snote: %s has no lights; added the default rig "
                 "(docs/formats.md)", used ? "\n" : "", base_name(path));
    }
    if (a.degenerate) {
        size_t used = strlen(ws->notes);
        snprintf(ws->notes + used, sizeof ws->notes - used, "%snote: %s: skipped %u zero-area triangles",
                 used ? "\n" : "", base_name(path), (unsigned)a.degenerate);
    }
    ws->info.has_view = m.has_camera;
    ws->info.lights = m.light_count ? m.light_count : WT_DEFAULT_LIGHT_COUNT;
    ws->info.objects = a.objects;
    wt_model_free(&m);
    t1 = wt_now_ms();
    if (rt_scene_commit(ws->scene)) {
        snprintf(err, n, "%s: %s", base_name(path), rt_scene_last_error(ws->scene));
        wt_scene_free(ws);
        return -1;
    }
    shrink_block(ws);
    ws->parse_ms = t1 - t0;
    ws->build_ms = wt_now_ms() - t1;
    return 0;
}

int wt_scene_load_file(wt_scene *ws, const char *path, int32_t spd, int32_t width, int32_t height, char *err,
                       size_t n)
{
    const char *dot = strrchr(base_name(path), '.');
    struct stat sb;
    if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode)) {
        memset(ws, 0, sizeof *ws);
        snprintf(err, n, "%s: is a directory, not a scene file", path);
        return -1;
    }
    if (wt_model_format(path) != WT_MODEL_NONE) return wt_scene_load_model(ws, path, width, height, err, n);
    /* .nff, and a name without an extension (NFF was all we read). */
    if (!dot || !strcmp(dot, ".nff") || !strcmp(dot, ".NFF")) {
        if (wt_scene_load_nff(ws, path, spd, err, n)) return -1;
        if (frame_nff(ws, path, width, height, err, n)) { wt_scene_free(ws); return -1; }
        return 0;
    }
    memset(ws, 0, sizeof *ws);
    if (!strcmp(dot, ".png") || !strcmp(dot, ".ppm") || !strcmp(dot, ".pfm") || !strcmp(dot, ".exr") ||
        !strcmp(dot, ".jpg") || !strcmp(dot, ".jpeg")) {
        snprintf(err, n, "%s: is an image, not a scene (the output image is given with -o)", base_name(path));
        return -1;
    }
    snprintf(err, n, "%s: unknown file type '%s' (expected .nff, .obj, .ply, .stl, .gltf or .glb)%s", base_name(path),
             dot, wt_model_have_assimp() ? "" : "; this whitted reads only .nff (built without Assimp)");
    return -1;
}

/* The images the NFF text names on `ft SLOT image PATH` lines, decoded,
 * PATH taken relative to the file's directory.  0, or -1 with err. */
static int load_images(wt_model_textures *ws, const char *nff_path, const char *text, size_t len, char *err,
                       size_t n)
{
    const char *p = text, *end = text + len;
    int line = 1;
    while (p < end) {
        const char *eol = memchr(p, '\n', (size_t)(end - p)), *q = p;
        char tok[4][1024];
        int k = 0;
        if (!eol) eol = end;
        while (k < 4 && q < eol) {
            size_t m = 0;
            while (q < eol && (*q == ' ' || *q == '\t' || *q == '\r')) q++;
            if (q >= eol || *q == '#') break;
            while (q < eol && *q != ' ' && *q != '\t' && *q != '\r' && *q != '#') {
                if (m + 1 < sizeof tok[k]) tok[k][m++] = *q;
                q++;
            }
            tok[k++][m] = 0;
        }
        if (k == 4 && !strcmp(tok[0], "ft") && !strcmp(tok[2], "image")) {
            int32_t i, seen = 0;
            for (i = 0; i < ws->n_images; i++) seen |= !strcmp(ws->images[i].path, tok[3]);
            if (!seen) {
                char full[2048];
                const char *slash = strrchr(nff_path, '/');
                rt_nff_image *ni = realloc(ws->images, (size_t)(ws->n_images + 1) * sizeof *ni);
                if (!ni) { snprintf(err, n, "out of memory for textures"); return -1; }
                ws->images = ni;
                if (tok[3][0] == '/' || !slash) snprintf(full, sizeof full, "%s", tok[3]);
                else snprintf(full, sizeof full, "%.*s/%s", (int)(slash - nff_path), nff_path, tok[3]);
                memset(&ni[ws->n_images], 0, sizeof *ni);
                if (wt_texture_read(full, &ni[ws->n_images].texture, err, n)) {
                    char tmp[512];
                    snprintf(tmp, sizeof tmp, "%s:%d: %s", base_name(nff_path), line, err);
                    snprintf(err, n, "%s", tmp);
                    return -1;
                }
                ni[ws->n_images].path = strdup(tok[3]);
                ws->n_images++;
                if (!ni[ws->n_images - 1].path) { snprintf(err, n, "out of memory for textures"); return -1; }
            }
        }
        p = eol + 1;
        line++;
    }
    return 0;
}

wt_model_textures *wt_nff_textures_open(const char *path, const char *text, size_t len, char *err, size_t n)
{
    wt_model_textures *t = calloc(1, sizeof *t);
    if (!t) { snprintf(err, n, "%s: out of memory for textures", base_name(path)); return NULL; }
    if (load_images(t, path, text, len, err, n)) { wt_model_textures_close(t); return NULL; }
    return t;
}

const rt_nff_image *wt_textures_images(const wt_model_textures *t, int32_t *count)
{
    *count = t ? t->n_images : 0;
    return t ? t->images : NULL;
}
