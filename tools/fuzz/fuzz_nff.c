/* fuzz_nff.c -- libFuzzer target for the NFF loader: the input bytes are
 * the file (no NUL terminator, exactly as long as libFuzzer made it, so
 * ASan sees any read past the end).  Capacity pass, block, init, load,
 * commit, an 8x8 render with the file's camera.  Bugs it reports besides
 * sanitizer findings: a load that runs out of the capacity the counting
 * pass gave, a failed load that changes the scene, counts that disagree;
 * and a load from pieces (rt_load_nff_pieces, the text cut at places the
 * input picks) that differs from rt_load_nff_counted in status, message
 * or counts. */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FUZZ_PIECES 3

static const void *piece_at(void *ud, int32_t k) { return ((void **)ud)[k]; }

/* The text loaded plainly and from three pieces, each into its own block
 * of cap: the same status, message and counts. */
static void compare_pieces(const uint8_t *data, size_t size, const rt_capacity *cap, size_t bytes)
{
    const char *text = (const char *)data;
    void *piece[FUZZ_PIECES] = {NULL}, *ba = malloc(bytes), *bb = malloc(bytes);
    size_t at[FUZZ_PIECES + 1], ua, ub;
    rt_capacity ca, cb;
    rt_scene *a, *b;
    rt_status ea, eb;
    int k;
    at[0] = 0;
    at[FUZZ_PIECES] = size;
    /* cut where the last bytes say, anywhere (inside numbers, words, comments) */
    for (k = 1; k < FUZZ_PIECES; k++)
        at[k] = size > (size_t)k ? (at[k - 1] + (size_t)data[size - (size_t)k] * 7919u % (size + 1)) % (size + 1) : 0;
    for (k = 1; k < FUZZ_PIECES; k++)
        if (at[k] < at[k - 1]) at[k] = at[k - 1];
    for (k = 0; ba && bb && k < FUZZ_PIECES; k++) {
        size_t n = rt_nff_piece_bytes(at[k + 1] - at[k]);
        if (!(piece[k] = malloc(n))) break;
        if (rt_nff_read_piece(text, size, at[k], at[k + 1], piece[k], n) != RT_OK) fuzz_bug("rt_nff_read_piece refused", NULL);
    }
    if (ba && bb && k == FUZZ_PIECES && rt_scene_init(ba, bytes, cap, &a) == RT_OK &&
        rt_scene_init(bb, bytes, cap, &b) == RT_OK) {
        ea = rt_load_nff_counted(a, text, size, "fuzz.nff", 0, NULL, NULL, NULL, 0, cap);
        eb = rt_load_nff_pieces(b, text, size, "fuzz.nff", 0, NULL, NULL, NULL, 0, cap, FUZZ_PIECES, piece_at, piece);
        rt_scene_counts(a, &ca, &ua);
        rt_scene_counts(b, &cb, &ub);
        if (ea != eb || (ea && strcmp(rt_scene_last_error(a), rt_scene_last_error(b))))
            fuzz_bug("rt_load_nff_pieces and rt_load_nff_counted disagree", rt_scene_last_error(b));
        if (memcmp(&ca, &cb, sizeof ca) || ua != ub) fuzz_bug("pieces: counts differ", NULL);
    }
    for (k = 0; k < FUZZ_PIECES; k++) free(piece[k]);
    free(ba);
    free(bb);
}

static void default_camera(rt_camera *cam)
{
    memset(cam, 0, sizeof *cam);
    cam->from.z = 5; cam->up.y = 1; cam->fov = 45;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *text = (const char *)data;
    rt_capacity cap, used, used_after;
    rt_camera cam = {0};
    rt_nff_info info;
    rt_settings st;
    rt_scene *s;
    void *block;
    size_t bytes, bytes_used, bytes_after;
    char err[256];
    rt_status e;
    int spd = size > 0 && (data[0] & 1);
    e = rt_nff_capacity(text, size, &cap, err, sizeof err);
    fuzz_status_ok(e, "rt_nff_capacity");
    if (e) {
        /* A refused text must also be refused by the loader, on a scene
         * big enough for anything, and leave it empty. */
        memset(&cap, 0, sizeof cap);
        cap.materials = cap.spheres = cap.lights = 4;
    }
    bytes = rt_scene_bytes(&cap);
    if (bytes == 0) fuzz_bug("rt_scene_bytes is 0 for a counted capacity", NULL);
    if (bytes > ((size_t)256 << 20)) return 0; /* the input bounds it; stay under the rss limit */
    block = malloc(bytes);
    if (!block) return 0;
    if (rt_scene_init(block, bytes, &cap, &s) != RT_OK) fuzz_bug("rt_scene_init refused its own size", NULL);
    rt_scene_counts(s, &used, &bytes_used);
    default_camera(&cam);
    e = rt_load_nff(s, text, size, "fuzz.nff", spd, &cam, &info);
    fuzz_status_ok(e, "rt_load_nff");
    if (e == RT_OK && info.objects < 0) fuzz_bug("negative object count", NULL);
    if (e) {
        if (strstr(rt_scene_last_error(s), "is used up") && rt_nff_capacity(text, size, &cap, NULL, 0) == RT_OK)
            fuzz_bug("load ran out of the capacity rt_nff_capacity counted", rt_scene_last_error(s));
        rt_scene_counts(s, &used_after, &bytes_after);
        if (memcmp(&used, &used_after, sizeof used) || bytes_used != bytes_after)
            fuzz_bug("failed rt_load_nff changed the scene", rt_scene_last_error(s));
    }
    if (bytes <= ((size_t)16 << 20)) compare_pieces(data, size, &cap, bytes);
    if (rt_scene_commit(s) != RT_OK) fuzz_bug("commit failed", rt_scene_last_error(s));
    rt_settings_default(&st);
    st.spd = spd;
    st.max_depth = 3;
    st.light_samples = 1;
    fuzz_render(s, &cam, &st, FUZZ_SIDE, FUZZ_SIDE);
    if (size > 1 && (data[1] & 1)) {
        st.debug = RT_DEBUG_DEPTH;
        fuzz_render(s, &cam, &st, 3, 5);
    }
    free(block);
    return 0;
}
