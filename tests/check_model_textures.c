/* check_model_textures.c -- the model texture hand-over (tools/
 * scene_file.c, tools/model_pbr.c) on small files written here: an OBJ
 * whose MTL has map_Ks, a glTF with a metallicRoughnessTexture and a base
 * colour texture, a GLB whose base colour image is embedded in its binary
 * chunk (PNG, and JPEG where the build decodes it).  Each renders as the
 * same file with the textures replaced by the constant colours the
 * documented mapping gives (docs/formats.md), computed here by its
 * formulas; the map_Ks highlight also has the texture's colour. */
#include <stdarg.h>
#include "check_util.h"
#include "whitted_tools.h"
#include <png.h>
#ifdef WT_HAVE_JPEG
#include <jpeglib.h>
#endif

#define DIR "/tmp/whitted_check_model_textures"
enum { W = 64, H = 48 };

static double srgb(int c)
{
    double x = c / 255.0;
    return x <= 0.04045 ? x / 12.92 : pow((x + 0.055) / 1.055, 2.4);
}

static void put_file(const char *name, const void *bytes, size_t size)
{
    char path[256];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", DIR, name);
    ck_assert_int_eq(system("mkdir -p " DIR), 0);
    f = fopen(path, "wb");
    ck_assert_msg(f != NULL, "%s", path);
    ck_assert_uint_eq(fwrite(bytes, 1, size, f), size);
    fclose(f);
}

static void put_text(const char *name, const char *text) { put_file(name, text, strlen(text)); }

/* A w x h RGB PNG of the given bytes (row 0 on top), in memory: *size
 * bytes, free() the result. */
static unsigned char *png_bytes(const unsigned char *rgb, int w, int h, size_t *size)
{
    png_image img;
    png_alloc_size_t n = 0;
    unsigned char *out;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    img.width = (png_uint_32)w;
    img.height = (png_uint_32)h;
    img.format = PNG_FORMAT_RGB;
    ck_assert(png_image_write_to_memory(&img, NULL, &n, 0, rgb, 0, NULL));
    out = malloc(n);
    ck_assert(out != NULL);
    ck_assert(png_image_write_to_memory(&img, out, &n, 0, rgb, 0, NULL));
    *size = n;
    return out;
}

static unsigned char *constant_rgb(int w, int h, int r, int g, int b)
{
    unsigned char *p = malloc((size_t)w * h * 3);
    int i;
    ck_assert(p != NULL);
    for (i = 0; i < w * h; i++) { p[3 * i] = (unsigned char)r; p[3 * i + 1] = (unsigned char)g; p[3 * i + 2] = (unsigned char)b; }
    return p;
}

/* Renders a loaded scene with its own camera. */
static void render(const wt_scene *ws, float *px)
{
    rt_settings st;
    rt_image img = {W, H, px};
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render(ws->scene, &ws->camera, &st, &img, NULL), RT_OK);
}

/* The model m (materials changed by the caller, maps cleared) in a scene
 * of its own, rendered with the camera it frames, into px. */
static void render_model(wt_model *m, float *px, void **block)
{
    rt_capacity cap = {0};
    wt_scene ws;
    char err[256];
    size_t bytes;
    memset(&ws, 0, sizeof ws);
    wt_model_capacity(m, &cap);
    bytes = rt_scene_bytes(&cap);
    *block = malloc(bytes);
    ck_assert(*block != NULL);
    ck_assert_int_eq(rt_scene_init(*block, bytes, &cap, &ws.scene), RT_OK);
    ck_assert_msg(wt_model_add(m, ws.scene, W, H, &ws.camera, NULL, err, sizeof err) == 0, "%s", err);
    ck_assert_int_eq(rt_scene_commit(ws.scene), RT_OK);
    render(&ws, px);
}

/* DIR/name loaded (it must load) and, with px, rendered into it. */
static void load_ok(const char *name, wt_scene *ws, float *px)
{
    char path[256], err[512];
    snprintf(path, sizeof path, "%s/%s", DIR, name);
    ck_assert_msg(wt_scene_load_file(ws, path, 0, W, H, err, sizeof err) == 0, "%s", err);
    if (px) render(ws, px);
}

/* Whether the eye ray of pixel (x, y)'s centre hits, and where. */
static int pixel_hit(const wt_scene *ws, int x, int y, rt_hit *h)
{
    rt_ray r;
    ck_assert_int_eq(rt_camera_ray(&ws->camera, W, H, x + 0.5f, y + 0.5f, &r, NULL), RT_OK);
    return rt_intersect(ws->scene, &r, 0, INFINITY, h) == RT_HIT;
}

static void compare(const float *a, const float *b, double abs_tol, double rel_tol, const char *what)
{
    int i, lit = 0;
    for (i = 0; i < W * H * 3; i++) {
        ck_assert_msg(fabs(a[i] - b[i]) <= abs_tol + rel_tol * fabs(b[i]), "%s: pixel %d channel %d: %g, want %g", what,
                      i / 3, i % 3, (double)a[i], (double)b[i]);
        lit += b[i] > 0.05f;
    }
    ck_assert_msg(lit > W * H / 4, "%s: only %d lit values", what, lit);
}

/* ------------------------------------------------------------ OBJ map_Ks */

/* A floor whose MTL takes its specular colour (and, illum 3, its mirror
 * weight: kr = Ks) from a constant PNG, in front of a grey wall it
 * mirrors.  Kd = 0, so Ka = Kd = 0 too: a floor pixel is ks (highlights
 * and the mirrored wall), and with white lights and a grey wall it has
 * the texture's colour exactly. */
START_TEST(obj_map_ks_is_the_specular_and_mirror_colour)
{
    static const char *obj = "mtllib q.mtl\n"
                             "v -2 0 -1\nv 2 0 -1\nv 2 0 2\nv -2 0 2\nv -2 0 -1.2\nv 2 0 -1.2\nv 2 1.5 -1.2\nv -2 1.5 -1.2\n"
                             "vt 0 1\nvt 1 1\nvt 1 0\nvt 0 0\n"
                             "usemtl floor\nf 1/1 4/4 3/3\nf 1/1 3/3 2/2\nusemtl wall\nf 5 6 7\nf 5 7 8\n";
    const int tex[3] = {255, 128, 32};
    static float a[W * H * 3], b[W * H * 3];
    char mtl[512], err[512], path[256];
    unsigned char *rgb, *png;
    size_t size;
    wt_scene ws;
    int x, y, seen = 0;
    if (!wt_model_have_assimp()) return;
    rgb = constant_rgb(4, 4, tex[0], tex[1], tex[2]);
    png = png_bytes(rgb, 4, 4, &size);
    put_file("ks.png", png, size);
    put_text("q.obj", obj);
    snprintf(path, sizeof path, "%s/q.obj", DIR);
    put_text("q.mtl", "newmtl floor\nKd 0 0 0\nKs 1 1 1\nNs 2\nillum 3\nmap_Ks ks.png\n"
                      "newmtl wall\nKd 0.7 0.7 0.7\nKs 0 0 0\nillum 2\n");
    load_ok("q.obj", &ws, a);
    /* The analytic check: every floor pixel with light on it is a multiple
     * of the texture's linear colour. */
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            rt_hit h;
            const float *p = a + 3 * (y * W + x);
            double k;
            if (!pixel_hit(&ws, x, y, &h) || h.material != 0 || p[0] < 0.02f) continue;
            k = p[0] / srgb(tex[0]);
            ck_assert_msg(fabs(p[1] - k * srgb(tex[1])) < 1e-4 + 1e-4 * p[1] &&
                          fabs(p[2] - k * srgb(tex[2])) < 1e-4 + 1e-4 * p[2],
                          "floor pixel (%d %d) = %g %g %g, not a multiple of the texture's %g %g %g", x, y, (double)p[0],
                          (double)p[1], (double)p[2], srgb(tex[0]), srgb(tex[1]), srgb(tex[2]));
            seen++;
        }
    ck_assert_int_gt(seen, W * H / 20);
    wt_scene_free(&ws);
    /* The second method: Ks the texture's linear colour, no map. */
    snprintf(mtl, sizeof mtl,
             "newmtl floor\nKd 0 0 0\nKs %.9g %.9g %.9g\nNs 2\nillum 3\nnewmtl wall\nKd 0.7 0.7 0.7\nKs 0 0 0\nillum 2\n",
             srgb(tex[0]), srgb(tex[1]), srgb(tex[2]));
    put_text("q.mtl", mtl);
    load_ok("q.obj", &ws, b);
    wt_scene_free(&ws);
    compare(a, b, 1e-5, 1e-5, "map_Ks");
    /* A missing map_Ks names its file. */
    put_text("q.mtl", "newmtl floor\nKs 1 1 1\nmap_Ks nothere.png\nnewmtl wall\n");
    ck_assert_int_eq(wt_scene_load_file(&ws, path, 0, W, H, err, sizeof err), -1);
    ck_assert_msg(strstr(err, "nothere.png") && strstr(err, "floor"), "%s", err);
    free(rgb);
    free(png);
}
END_TEST

/* ------------------------------------------------------------ glTF writer */

/* A quad of one material: corners p[4] (x y z), texture coordinates uv[4]. */
typedef struct { float p[4][3], uv[4][2], n[3]; int material; } quad;
/* An image: PNG/JPEG bytes in the binary chunk (uri NULL) or a file uri. */
typedef struct { const unsigned char *bytes; size_t size; const char *mime, *uri; } image;

static void append(char *buf, size_t cap, const char *fmt, ...)
{
    size_t used = strlen(buf);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + used, cap - used, fmt, ap);
    va_end(ap);
    ck_assert(strlen(buf) < cap - 1);
}

/* A .glb of one mesh, one primitive per quad, the materials' JSON as
 * given (textures i = images i), no camera, no lights. */
static void write_glb(const char *name, const quad *q, int nq, const char *materials, const image *im, int ni)
{
    static char json[16384];
    static unsigned char bin[65536];
    unsigned char *file;
    size_t nb = 0, jl, total;
    int i, k, views = 0;
    uint32_t word;
    json[0] = 0;
    append(json, sizeof json, "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
                              "\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[");
    for (i = 0; i < nq; i++)
        append(json, sizeof json, "%s{\"attributes\":{\"POSITION\":%d,\"NORMAL\":%d,\"TEXCOORD_0\":%d},\"indices\":%d,"
                                  "\"material\":%d}", i ? "," : "", 4 * i, 4 * i + 1, 4 * i + 2, 4 * i + 3, q[i].material);
    append(json, sizeof json, "]}],\"accessors\":[");
    for (i = 0; i < nq; i++) {
        float lo[3], hi[3];
        for (k = 0; k < 3; k++) {
            int c;
            lo[k] = hi[k] = q[i].p[0][k];
            for (c = 1; c < 4; c++) {
                if (q[i].p[c][k] < lo[k]) lo[k] = q[i].p[c][k];
                if (q[i].p[c][k] > hi[k]) hi[k] = q[i].p[c][k];
            }
        }
        append(json, sizeof json,
               "%s{\"bufferView\":%d,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\",\"min\":[%g,%g,%g],"
               "\"max\":[%g,%g,%g]},{\"bufferView\":%d,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"},"
               "{\"bufferView\":%d,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},"
               "{\"bufferView\":%d,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"}",
               i ? "," : "", 4 * i, (double)lo[0], (double)lo[1], (double)lo[2], (double)hi[0], (double)hi[1],
               (double)hi[2], 4 * i + 1, 4 * i + 2, 4 * i + 3);
    }
    append(json, sizeof json, "],\"bufferViews\":[");
    for (i = 0; i < nq; i++) {
        static const uint16_t ix[6] = {0, 1, 2, 0, 2, 3};
        float nrm[12];
        for (k = 0; k < 4; k++) memcpy(nrm + 3 * k, q[i].n, sizeof q[i].n);
        append(json, sizeof json, "%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":48}", views++ ? "," : "", nb);
        memcpy(bin + nb, q[i].p, 48); nb += 48;
        append(json, sizeof json, ",{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":48}", nb);
        memcpy(bin + nb, nrm, 48); nb += 48;
        append(json, sizeof json, ",{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":32}", nb);
        memcpy(bin + nb, q[i].uv, 32); nb += 32;
        append(json, sizeof json, ",{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":12}", nb);
        memcpy(bin + nb, ix, 12); nb += 12;
        nb = (nb + 3) & ~(size_t)3;
        views += 3;
    }
    for (i = 0; i < ni; i++) {
        if (im[i].uri) continue;
        ck_assert_uint_lt(nb + im[i].size, sizeof bin);
        append(json, sizeof json, ",{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu}", nb, im[i].size);
        memcpy(bin + nb, im[i].bytes, im[i].size);
        nb = (nb + im[i].size + 3) & ~(size_t)3;
    }
    append(json, sizeof json, "],\"buffers\":[{\"byteLength\":%zu}],\"materials\":%s", nb, materials);
    if (ni) {
        int v = views;
        append(json, sizeof json, ",\"textures\":[");
        for (i = 0; i < ni; i++) append(json, sizeof json, "%s{\"source\":%d}", i ? "," : "", i);
        append(json, sizeof json, "],\"images\":[");
        for (i = 0; i < ni; i++)
            if (im[i].uri) append(json, sizeof json, "%s{\"uri\":\"%s\"}", i ? "," : "", im[i].uri);
            else append(json, sizeof json, "%s{\"bufferView\":%d,\"mimeType\":\"%s\"}", i ? "," : "", v++, im[i].mime);
        append(json, sizeof json, "]");
    }
    append(json, sizeof json, "}");
    while (strlen(json) % 4) append(json, sizeof json, " ");
    jl = strlen(json);
    total = 12 + 8 + jl + 8 + nb;
    file = calloc(1, total);
    ck_assert(file != NULL);
    memcpy(file, "glTF", 4);
    word = 2; memcpy(file + 4, &word, 4);
    word = (uint32_t)total; memcpy(file + 8, &word, 4);
    word = (uint32_t)jl; memcpy(file + 12, &word, 4);
    memcpy(file + 16, "JSON", 4);
    memcpy(file + 20, json, jl);
    word = (uint32_t)nb; memcpy(file + 20 + jl, &word, 4);
    memcpy(file + 24 + jl, "BIN\0", 4);
    memcpy(file + 28 + jl, bin, nb);
    put_file(name, file, total);
    free(file);
}

/* A floor quad (y = 0, x in x0..x1, z in -1..1) with u over u0..u1 and
 * v over 0.25..0.75, and a wall behind it at z = -1.2. */
static quad floor_quad(float x0, float x1, float u0, float u1, int material)
{
    quad q;
    float p[4][3] = {{0, 0, 1}, {0, 0, 1}, {0, 0, -1}, {0, 0, -1}}, uv[4][2] = {{0, 0.75f}, {0, 0.75f}, {0, 0.25f}, {0, 0.25f}};
    p[0][0] = p[3][0] = x0; p[1][0] = p[2][0] = x1;
    uv[0][0] = uv[3][0] = u0; uv[1][0] = uv[2][0] = u1;
    memcpy(q.p, p, sizeof p);
    memcpy(q.uv, uv, sizeof uv);
    q.n[0] = 0; q.n[1] = 1; q.n[2] = 0;
    q.material = material;
    return q;
}

static quad wall_quad(int material)
{
    quad q = floor_quad(-2, 2, 0, 1, material);
    float p[4][3] = {{-2, 0, -1.2f}, {2, 0, -1.2f}, {2, 1.5f, -1.2f}, {-2, 1.5f, -1.2f}};
    memcpy(q.p, p, sizeof p);
    q.n[0] = 0; q.n[1] = 0; q.n[2] = 1;
    return q;
}

/* ------------------------------------------------------------ glTF metallic-roughness */

/* The floor's metallicRoughnessTexture is 8 x 2 texels: the left four
 * columns metallic 1, roughness 0 (a mirror of the base colour), the
 * right four metallic 0, roughness 1 (matte).  The floor is two quads,
 * the left one's u in 0.1..0.4 and the right one's in 0.6..0.9, so each
 * sees only its half (between texel centres, under bilinear filtering).
 * The base colour is a constant 4 x 4 texture times a factor, so the
 * maps are evaluated on an 8 x 4 grid.  The expected materials, by the
 * formulas of docs/formats.md, with b the base colour: left kd = 0,
 * ks = kr = b, shininess 10000 (roughness 0); right kd = b, ks = 0.04,
 * kr = 0, shininess 1 ((2 / 1 - 2) / 4 = 0, raised to 1); ka = b. */
START_TEST(gltf_metallic_roughness_texture)
{
    static const char *mats = "[{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.9,0.8,0.6,1],"
                              "\"baseColorTexture\":{\"index\":0},\"metallicRoughnessTexture\":{\"index\":1}}},"
                              "{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.7,0.7,0.7,1],\"metallicFactor\":0,"
                              "\"roughnessFactor\":1}}]";
    const int tex[3] = {230, 160, 90};
    const double factor[3] = {0.9, 0.8, 0.6};
    static float a[W * H * 3], b[W * H * 3];
    unsigned char mr[8 * 2 * 3], *base, *png[2];
    size_t size[2];
    quad q[3];
    image im[2];
    char path[256], err[512];
    wt_scene ws;
    wt_model m;
    void *block;
    int i;
    rt_vec3 bc;
    if (!wt_model_have_assimp()) return;
    base = constant_rgb(4, 4, tex[0], tex[1], tex[2]);
    for (i = 0; i < 16; i++) {
        int left = i % 8 < 4;
        mr[3 * i] = 255;                         /* R: occlusion, unused */
        mr[3 * i + 1] = left ? 0 : 255;          /* G: roughness */
        mr[3 * i + 2] = left ? 255 : 0;          /* B: metallic */
    }
    png[0] = png_bytes(base, 4, 4, &size[0]);
    png[1] = png_bytes(mr, 8, 2, &size[1]);
    put_file("base.png", png[0], size[0]);
    put_file("mr.png", png[1], size[1]);
    im[0].uri = "base.png"; im[1].uri = "mr.png";
    q[0] = floor_quad(-2, 0, 0.1f, 0.4f, 0);
    q[1] = floor_quad(0, 2, 0.6f, 0.9f, 0);
    q[2] = wall_quad(1);
    write_glb("mr.glb", q, 3, mats, im, 2);
    snprintf(path, sizeof path, "%s/mr.glb", DIR);
    load_ok("mr.glb", &ws, a);
    wt_scene_free(&ws);
    /* The reference: the same model, the floor's two halves given the
     * constant materials above (a third material for the right half). */
    ck_assert_msg(wt_model_read(&m, path, err, sizeof err) == 0, "%s", err);
    ck_assert_int_eq(m.material_count, 2);
    ck_assert_int_eq(m.mesh_count, 3);
    ck_assert_msg(m.materials[0].map_mr[0] && m.materials[0].map_kd[0], "maps '%s' '%s'", m.materials[0].map_mr,
                  m.materials[0].map_kd);
    m.materials = realloc(m.materials, 3 * sizeof *m.materials);
    ck_assert(m.materials != NULL);
    m.materials[2] = m.materials[0];
    m.material_count = 3;
    bc.x = (float)(factor[0] * srgb(tex[0])); bc.y = (float)(factor[1] * srgb(tex[1])); bc.z = (float)(factor[2] * srgb(tex[2]));
    for (i = 0; i < 3; i += 2) {
        rt_material *t = &m.materials[i].material;
        m.materials[i].map_kd[0] = m.materials[i].map_mr[0] = 0;
        rt_material_default(t);
        t->ambient = bc;
        t->shininess = i ? 1.0f : 10000.0f;
        t->diffuse = i ? bc : V(0, 0, 0);
        t->specular = i ? V(0.04f, 0.04f, 0.04f) : bc;
        t->reflective = i ? V(0, 0, 0) : bc;
    }
    for (i = 0; i < m.mesh_count; i++)
        if (m.meshes[i].material == 0) {
            /* the right half: every vertex at x >= 0 */
            uint32_t v, right = 1;
            for (v = 0; v < m.meshes[i].vertices; v++) right &= m.meshes[i].positions[3 * v] >= 0;
            if (right) m.meshes[i].material = 2;
        }
    render_model(&m, b, &block);
    wt_model_free(&m);
    free(block);
    /* Baked maps are 8-bit sRGB: within half a step of the value. */
    compare(a, b, 2e-3, 1e-2, "metallic-roughness");
    for (i = 0; i < 2; i++) free(png[i]);
    free(base);
}
END_TEST

/* ------------------------------------------------------------ embedded images */

/* A GLB whose base colour image lives in its binary chunk ("*0" to
 * Assimp): the floor renders as the same file with the base colour factor
 * set to the image's linear colour and no texture. */
static void embedded_case(const unsigned char *bytes, size_t size, const char *mime, const double lin[3], double tol)
{
    static const char *mats = "[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0},\"metallicFactor\":0,"
                              "\"roughnessFactor\":1}},{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.7,0.7,0.7,1],"
                              "\"metallicFactor\":0,\"roughnessFactor\":1}}]";
    static float a[W * H * 3], b[W * H * 3];
    quad q[2];
    image im;
    char path[256], err[512];
    wt_scene ws;
    wt_model m;
    void *block;
    int k;
    im.bytes = bytes; im.size = size; im.mime = mime; im.uri = NULL;
    q[0] = floor_quad(-2, 2, 0, 1, 0);
    q[1] = wall_quad(1);
    write_glb("embedded.glb", q, 2, mats, &im, 1);
    snprintf(path, sizeof path, "%s/embedded.glb", DIR);
    load_ok("embedded.glb", &ws, a);
    ck_assert_uint_eq(ws.n_images, 1);
    wt_scene_free(&ws);
    ck_assert_msg(wt_model_read(&m, path, err, sizeof err) == 0, "%s", err);
    ck_assert_str_eq(m.materials[0].map_kd, "*0");
    ck_assert_int_eq(m.image_count, 1);
    m.materials[0].map_kd[0] = 0;
    {
        rt_material *t = &m.materials[0].material;
        for (k = 0; k < 3; k++) {
            float *d = k == 0 ? &t->diffuse.x : k == 1 ? &t->diffuse.y : &t->diffuse.z;
            float *am = k == 0 ? &t->ambient.x : k == 1 ? &t->ambient.y : &t->ambient.z;
            ck_assert(*d == 1 && *am == 1);   /* base factor 1, metallic 0 */
            *d = *am = (float)lin[k];
        }
    }
    render_model(&m, b, &block);
    wt_model_free(&m);
    free(block);
    compare(a, b, tol, tol, mime);
}

START_TEST(gltf_embedded_png)
{
    const int tex[3] = {200, 100, 50};
    const double lin[3] = {srgb(tex[0]), srgb(tex[1]), srgb(tex[2])};
    unsigned char *rgb, *png;
    size_t size;
    if (!wt_model_have_assimp()) return;
    rgb = constant_rgb(4, 4, tex[0], tex[1], tex[2]);
    png = png_bytes(rgb, 4, 4, &size);
    embedded_case(png, size, "image/png", lin, 1e-5);
    /* Two materials on one image: decoded once, a texture for each. */
    {
        static const char *mats = "[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}},"
                                  "{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0},\"metallicFactor\":0}}]";
        quad q[2];
        image im;
        wt_scene ws;
        rt_capacity used;
        im.bytes = png; im.size = size; im.mime = "image/png"; im.uri = NULL;
        q[0] = floor_quad(-2, 2, 0, 1, 0);
        q[1] = wall_quad(1);
        write_glb("shared.glb", q, 2, mats, &im, 1);
        load_ok("shared.glb", &ws, NULL);
        ck_assert_int_eq(ws.n_images, 1);
        ck_assert_int_eq(rt_scene_counts(ws.scene, &used, NULL), RT_OK);
        ck_assert_uint_eq(used.textures, 2);
        wt_scene_free(&ws);
    }
    free(png);
    free(rgb);
}
END_TEST

/* glTF's v runs down the image, but Assimp hands it over flipped (v up,
 * as OBJ's): the map must come out upright all the same.  The wall's top
 * edge has v = 0.25 in the file, its bottom v = 0.75; the texture is red
 * in its top half, blue in its bottom half, so the wall is red above and
 * blue below (the other way round before the fix). */
START_TEST(gltf_texture_is_upright)
{
    static const char *mats = "[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0},"
                              "\"metallicFactor\":0,\"roughnessFactor\":1}}]";
    static float a[W * H * 3];
    unsigned char rgb[4 * 8 * 3], *png;
    size_t size;
    quad q;
    image im;
    wt_scene ws;
    int i, x, y, red = 0, blue = 0;
    if (!wt_model_have_assimp()) return;
    for (i = 0; i < 4 * 8; i++) {
        rgb[3 * i] = i < 16 ? 230 : 20; rgb[3 * i + 1] = 20; rgb[3 * i + 2] = i < 16 ? 20 : 230;
    }
    png = png_bytes(rgb, 4, 8, &size);
    im.bytes = png; im.size = size; im.mime = "image/png"; im.uri = NULL;
    q = wall_quad(0);
    write_glb("upright.glb", &q, 1, mats, &im, 1);
    load_ok("upright.glb", &ws, a);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            rt_hit h;
            const float *p = a + 3 * (y * W + x);
            if (!pixel_hit(&ws, x, y, &h)) continue;
            if (h.point.y > 1.0f) {
                ck_assert_msg(p[0] > 4 * p[2], "pixel (%d %d) above: %g %g %g, not red", x, y, (double)p[0],
                              (double)p[1], (double)p[2]);
                red++;
            } else if (h.point.y < 0.5f) {
                ck_assert_msg(p[2] > 4 * p[0], "pixel (%d %d) below: %g %g %g, not blue", x, y, (double)p[0],
                              (double)p[1], (double)p[2]);
                blue++;
            }
        }
    ck_assert_int_gt(red, 20);
    ck_assert_int_gt(blue, 20);
    wt_scene_free(&ws);
    free(png);
}
END_TEST

#ifdef WT_HAVE_JPEG
/* The same with a JPEG: a constant colour at quality 100 decodes to
 * within a level or two of its bytes, so the reference colour is what
 * libjpeg gives back here. */
START_TEST(gltf_embedded_jpeg)
{
    const int tex[3] = {60, 140, 220};
    unsigned char *rgb, *out = NULL;
    unsigned long size = 0;
    struct jpeg_compress_struct c;
    struct jpeg_error_mgr e;
    double lin[3];
    rt_texture t;
    char err[256];
    int k;
    if (!wt_model_have_assimp()) return;
    rgb = constant_rgb(16, 16, tex[0], tex[1], tex[2]);
    c.err = jpeg_std_error(&e);
    jpeg_create_compress(&c);
    jpeg_mem_dest(&c, &out, &size);
    c.image_width = 16; c.image_height = 16; c.input_components = 3; c.in_color_space = JCS_RGB;
    jpeg_set_defaults(&c);
    jpeg_set_quality(&c, 100, TRUE);
    jpeg_start_compress(&c, TRUE);
    while (c.next_scanline < 16) {
        JSAMPROW r = rgb + 16 * 3 * c.next_scanline;
        jpeg_write_scanlines(&c, &r, 1);
    }
    jpeg_finish_compress(&c);
    jpeg_destroy_compress(&c);
    ck_assert_int_eq(wt_texture_decode(out, size, "x", &t, err, sizeof err), 0);
    for (k = 0; k < 3; k++) {
        int v = ((const unsigned char *)t.pixels)[3 * 17 + k];
        ck_assert_msg(abs(v - tex[k]) <= 2, "channel %d: %d, wrote %d", k, v, tex[k]);
        lin[k] = srgb(v);
    }
    free((void *)t.pixels);
    embedded_case(out, size, "image/jpeg", lin, 2e-3);
    free(out);
    free(rgb);
}
END_TEST
#endif

START_TEST(bad_embedded_images)
{
    static const unsigned char junk[] = "not an image at all";
    rt_texture t;
    char err[256];
    memset(&t, 0x5a, sizeof t);
    ck_assert_int_eq(wt_texture_decode(junk, sizeof junk, "embedded image 3", &t, err, sizeof err), -1);
    ck_assert_msg(strstr(err, "embedded image 3") && strstr(err, "neither PNG nor JPEG"), "%s", err);
    ck_assert_int_eq(((const unsigned char *)&t)[0], 0x5a);
    /* PNG signature, then garbage: libpng's message, the name in front */
    {
        unsigned char bad[64] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 1, 2, 3};
        ck_assert_int_eq(wt_texture_decode(bad, sizeof bad, "embedded image 0", &t, err, sizeof err), -1);
        ck_assert_msg(strstr(err, "embedded image 0:") == err, "%s", err);
    }
    /* A GLB whose material names an image that is not a picture. */
    if (wt_model_have_assimp()) {
        wt_scene ws;
        char path[256];
        {
            static const char *mats = "[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}}]";
            quad q = floor_quad(-2, 2, 0, 1, 0);
            image im;
            im.bytes = junk; im.size = sizeof junk; im.mime = "image/png"; im.uri = NULL;
            write_glb("junk.glb", &q, 1, mats, &im, 1);
        }
        snprintf(path, sizeof path, "%s/junk.glb", DIR);
        ck_assert_int_eq(wt_scene_load_file(&ws, path, 0, W, H, err, sizeof err), -1);
        ck_assert_msg(strstr(err, "junk.glb") && strstr(err, "embedded image 0"), "%s", err);
    }
}
END_TEST

static Suite *model_textures_suite(void)
{
    Suite *s = suite_create("model_textures");
    TCase *t = tcase_create("model_textures");
    tcase_set_timeout(t, 60);
    tcase_add_test(t, obj_map_ks_is_the_specular_and_mirror_colour);
    tcase_add_test(t, gltf_metallic_roughness_texture);
    tcase_add_test(t, gltf_embedded_png);
    tcase_add_test(t, gltf_texture_is_upright);
#ifdef WT_HAVE_JPEG
    tcase_add_test(t, gltf_embedded_jpeg);
#endif
    tcase_add_test(t, bad_embedded_images);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(model_textures_suite)
