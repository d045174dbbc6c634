/* scene_file.c -- scenes from files for the tools: read the file, size the
 * block with the counting pass, allocate it, parse, commit; time both. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "whitted_tools.h"

double wt_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

char *wt_read_file(const char *path, size_t *len, char *err, size_t n)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t cap = 0, used = 0;
    if (!f) { snprintf(err, n, "%s: %s", path, strerror(errno)); return NULL; }
    for (;;) {
        size_t got;
        if (used == cap) {
            char *nb = realloc(buf, cap ? cap * 2 : 1 << 16);
            if (!nb) { free(buf); fclose(f); snprintf(err, n, "%s: out of memory", path); return NULL; }
            buf = nb;
            cap = cap ? cap * 2 : 1 << 16;
        }
        got = fread(buf + used, 1, cap - used, f);
        used += got;
        if (got == 0) break;
    }
    if (ferror(f)) { free(buf); fclose(f); snprintf(err, n, "%s: read error", path); return NULL; }
    fclose(f);
    *len = used;
    return buf;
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
    ws->block = malloc(ws->bytes);
    if (!ws->block) { snprintf(err, n, "out of memory for a %zu-byte scene", ws->bytes); return -1; }
    e = rt_scene_init(ws->block, ws->bytes, cap, &ws->scene);
    if (e) { snprintf(err, n, "rt_scene_init: %s", rt_status_string(e)); free(ws->block); ws->block = NULL; return -1; }
    return 0;
}

int wt_scene_load_nff(wt_scene *ws, const char *path, int32_t spd, char *err, size_t n)
{
    size_t len;
    char *text;
    rt_capacity cap;
    rt_status e;
    double t0, t1;
    memset(ws, 0, sizeof *ws);
    text = wt_read_scene_file(path, &len, err, n);
    if (!text) return -1;
    t0 = wt_now_ms();
    e = rt_nff_capacity(text, len, &cap, err, n);
    if (e) {
        /* The counting pass names no file; put it in front. */
        char tmp[512];
        snprintf(tmp, sizeof tmp, "%s%s", base_name(path), strchr(err, ':') ? strchr(err, ':') : "");
        snprintf(err, n, "%s", tmp);
        free(text);
        return -1;
    }
    if (make_block(ws, &cap, base_name(path), err, n)) { free(text); return -1; }
    e = rt_load_nff(ws->scene, text, len, base_name(path), spd, &ws->camera, &ws->info);
    t1 = wt_now_ms();
    free(text);
    if (e) { snprintf(err, n, "%s", rt_scene_last_error(ws->scene)); wt_scene_free(ws); return -1; }
    e = wt_scene_commit(ws->scene);
    ws->parse_ms = t1 - t0;
    ws->build_ms = wt_now_ms() - t1;
    if (e) { snprintf(err, n, "%s", rt_scene_last_error(ws->scene)); wt_scene_free(ws); return -1; }
    return 0;
}

int wt_scene_load_builtin(wt_scene *ws, const char *name, char *err, size_t n)
{
    rt_capacity cap;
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
    free(ws->block);
    memset(ws, 0, sizeof *ws);
}

/* Model files (tools/model_load.c): read, size, add, commit; the notes
 * the CLI prints go into ws->notes. */
int wt_scene_load_model(wt_scene *ws, const char *path, int32_t width, int32_t height, char *err, size_t n)
{
    wt_model m;
    wt_model_added a;
    rt_capacity cap;
    double t0 = wt_now_ms(), t1;
    memset(ws, 0, sizeof *ws);
    if (wt_model_read(&m, path, err, n)) return -1;
    memset(&cap, 0, sizeof cap);
    wt_model_capacity(&m, &cap);
    if (make_block(ws, &cap, base_name(path), err, n)) { wt_model_free(&m); return -1; }
    if (wt_model_add(&m, ws->scene, width, height, &ws->camera, &a, err, n)) {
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
    ws->parse_ms = t1 - t0;
    ws->build_ms = wt_now_ms() - t1;
    return 0;
}

int wt_scene_load_file(wt_scene *ws, const char *path, int32_t spd, int32_t width, int32_t height, char *err,
                       size_t n)
{
    const char *dot = strrchr(base_name(path), '.');
    if (wt_model_format(path) != WT_MODEL_NONE) return wt_scene_load_model(ws, path, width, height, err, n);
    /* .nff, and a name without an extension (NFF was all we read). */
    if (!dot || !strcmp(dot, ".nff") || !strcmp(dot, ".NFF")) return wt_scene_load_nff(ws, path, spd, err, n);
    memset(ws, 0, sizeof *ws);
    snprintf(err, n, "%s: unknown file type '%s' (expected .nff, .obj, .ply, .stl, .gltf or .glb)%s", base_name(path),
             dot, wt_model_have_assimp() ? "" : "; this whitted reads only .nff (built without Assimp)");
    return -1;
}
