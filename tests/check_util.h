/* check_util.h -- shared fixtures for the Check suites: a scene in a
 * caller-owned buffer, small image helpers.  Header-only (static). */
#ifndef CHECK_UTIL_H
#define CHECK_UTIL_H

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "whitted.h"

#define TEST_BLOCK_BYTES (1u << 22)
#define PI 3.14159265358979323846

/* A small deterministic generator (xorshift32, Marsaglia 2003) so random
 * test inputs reproduce: uniform in [0, 1) with 24 bits. */
static inline double test_urand(uint32_t *state)
{
    *state ^= *state << 13;
    *state ^= *state >> 17;
    *state ^= *state << 5;
    return (double)(*state >> 8) / 16777216.0;
}

/* One 4 MiB block per test process (CK_FORK gives each test its own). */
static unsigned char test_block[TEST_BLOCK_BYTES];

static inline rt_scene *test_scene(uint32_t n)
{
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    memset(&cap, 0, sizeof cap);
    cap.materials = n; cap.spheres = n; cap.planes = n; cap.triangles = n; cap.normals = n;
    cap.polygons = n; cap.polygon_vertices = 8 * n; cap.cones = n; cap.lights = n;
    ck_assert_uint_le(rt_scene_bytes(&cap), sizeof test_block);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    return s;
}

static inline rt_material test_matte(float kd)
{
    rt_material m;
    rt_material_default(&m);
    m.diffuse = m.ambient = (rt_vec3){kd, kd, kd};
    return m;
}

static inline rt_vec3 V(float x, float y, float z)
{
    rt_vec3 r;
    r.x = x; r.y = y; r.z = z;
    return r;
}

/* A point uniform in the cube of side scale round the origin.  The
 * draws are sequenced (as arguments of one call their order would be
 * unspecified: GCC and Clang built different scenes), z first: the order
 * GCC took, so the tests keep the scenes they were written against. */
static inline rt_vec3 test_rand_point(uint32_t *g, float scale)
{
    double z = test_urand(g);
    double y = test_urand(g);
    double x = test_urand(g);
    return V((float)((x - 0.5) * scale), (float)((y - 0.5) * scale), (float)((z - 0.5) * scale));
}

/* The lit stage the mesh and instance suites put their geometry on:
 * materials 0 (shiny matte), 1 (a reflective matte) and 2 (glass), two
 * point lights, and a floor plane at height floor_y in material 1, which
 * takes object id 0 in a fresh scene. */
static inline void test_add_stage(rt_scene *s, float floor_y)
{
    rt_material a = test_matte(0.7f), b = test_matte(0.3f), g;
    rt_material_default(&g);
    a.specular = V(0.4f, 0.4f, 0.4f); a.shininess = 30;
    b.reflective = V(0.5f, 0.5f, 0.5f);
    g.diffuse = V(0.05f, 0.05f, 0.05f); g.transmissive = V(0.8f, 0.9f, 0.8f); g.ior = 1.5f;
    ck_assert_int_eq(rt_scene_add_material(s, &a), 0);
    ck_assert_int_eq(rt_scene_add_material(s, &b), 1);
    ck_assert_int_eq(rt_scene_add_material(s, &g), 2);
    ck_assert_int_ge(rt_scene_add_point_light(s, V(3, 4, 5), V(1, 1, 1), RT_FALLOFF_NONE), 0);
    ck_assert_int_ge(rt_scene_add_point_light(s, V(-4, 2, 1), V(0.6f, 0.5f, 0.4f), RT_FALLOFF_NONE), 0);
    ck_assert_int_ge(rt_scene_add_plane(s, V(0, floor_y, 0), V(0, 1, 0), 1), 0);
}

/* Two scenes that should look alike (instances against the same geometry
 * baked into world space, ...) rendered with one camera and the default
 * settings at w x h, compared channel by channel.  The suites bound the
 * result themselves; with the environment variable pfm_env set, scene a's
 * image is written there as a PFM to look at. */
typedef struct {
    double mean, worst;   /* absolute difference over the w * h * 3 channels */
    int big, n;           /* channels differing by more than 1e-3, of n */
    rt_stats sa, sb;
} test_render_diff;

static inline test_render_diff test_render_compare(const rt_scene *a, const rt_scene *b, const rt_camera *cam, int w,
                                                   int h, const char *label, const char *pfm_env)
{
    test_render_diff r;
    rt_settings st;
    rt_image ia, ib;
    double sum = 0;
    int k;
    memset(&r, 0, sizeof r);
    r.n = w * h * 3;
    rt_settings_default(&st);
    ia.width = ib.width = w; ia.height = ib.height = h;
    ia.pixels = malloc(sizeof(float) * (size_t)r.n);
    ib.pixels = malloc(sizeof(float) * (size_t)r.n);
    ck_assert(ia.pixels && ib.pixels);
    ck_assert_int_eq(rt_render(a, cam, &st, &ia, &r.sa), RT_OK);
    ck_assert_int_eq(rt_render(b, cam, &st, &ib, &r.sb), RT_OK);
    for (k = 0; k < r.n; k++) {
        double d = fabs((double)ia.pixels[k] - ib.pixels[k]);
        sum += d;
        if (d > r.worst) r.worst = d;
        if (d > 1e-3) r.big++;
    }
    r.mean = sum / r.n;
    fprintf(stderr, "%s: mean %.3g, worst %.3g, %d of %d channels > 1e-3\n", label, r.mean, r.worst, r.big, r.n);
    if (pfm_env && getenv(pfm_env)) {
        FILE *f = fopen(getenv(pfm_env), "wb");
        if (f) {
            int y;
            fprintf(f, "PF\n%d %d\n-1\n", w, h);
            for (y = h - 1; y >= 0; y--) fwrite(ia.pixels + (size_t)y * w * 3, sizeof(float), (size_t)w * 3, f);
            fclose(f);
        }
    }
    free(ia.pixels);
    free(ib.pixels);
    return r;
}

/* The bound for instanced against baked renders of the stage (reasoned
 * and measured in check_instance.c): at most 0.2% of the channels off by
 * more than 1e-3, a mean below 1e-6, and the render did shade shadows,
 * glass and meshes. */
static inline void test_assert_renders_alike(const test_render_diff *d)
{
    ck_assert_int_le(d->big, d->n / 500);
    ck_assert(d->mean < 1e-6);
    ck_assert_uint_gt(d->sa.shadow_rays, 0);
    ck_assert_uint_gt(d->sa.refraction_rays, 100);
    ck_assert_uint_gt(d->sa.tests[RT_KIND_MESH], 0);
}

/* A bumpy unit sphere of (grid + 1)^2 vertices with smooth normals and
 * uvs, 2 grid^2 triangles: pos and nrm hold 3 (grid + 1)^2 floats, uvs
 * 2 (grid + 1)^2, ix 6 grid^2 indices.  The instance and group suites'
 * mesh. */
static inline void test_bumpy_sphere(int grid, float *pos, float *nrm, float *uvs, uint32_t *ix, uint32_t *nv,
                                     uint32_t *nt)
{
    int i, j;
    uint32_t v = 0, t = 0;
    for (j = 0; j <= grid; j++)
        for (i = 0; i <= grid; i++, v++) {
            double th = 2 * PI * i / grid, ph = PI * (j + 0.5) / (grid + 1), r = 1 + 0.1 * sin(4 * th) * sin(3 * ph);
            pos[3 * v] = (float)(r * sin(ph) * cos(th));
            pos[3 * v + 1] = (float)(r * cos(ph));
            pos[3 * v + 2] = (float)(r * sin(ph) * sin(th));
            nrm[3 * v] = (float)(sin(ph) * cos(th)); nrm[3 * v + 1] = (float)cos(ph); nrm[3 * v + 2] = (float)(sin(ph) * sin(th));
            uvs[2 * v] = (float)i / grid; uvs[2 * v + 1] = (float)j / grid;
        }
    for (j = 0; j < grid; j++)
        for (i = 0; i < grid; i++) {
            uint32_t a = (uint32_t)(j * (grid + 1) + i), b = a + 1, c = a + grid + 1, d = c + 1;
            ix[3 * t] = a; ix[3 * t + 1] = c; ix[3 * t + 2] = d; t++;
            ix[3 * t] = a; ix[3 * t + 1] = d; ix[3 * t + 2] = b; t++;
        }
    *nv = v;
    *nt = t;
}

/* An instance's 3 x 4 row-major transform applied to a point: the
 * header's formula (rt_scene_add_instance), for geometry baked into world
 * space. */
static inline rt_vec3 test_xf_point(const float *m, rt_vec3 p)
{
    return V(m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
             m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]);
}

/* The cofactor matrix of the 3 x 3 part (det times the inverse
 * transpose), in double, applied to a normal: the sign of det does not
 * matter once normalised and faced to the ray. */
static inline rt_vec3 test_xf_normal(const float *m, rt_vec3 n)
{
    double a[9] = {m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]}, c[9];
    c[0] = a[4] * a[8] - a[5] * a[7]; c[1] = a[5] * a[6] - a[3] * a[8]; c[2] = a[3] * a[7] - a[4] * a[6];
    c[3] = a[2] * a[7] - a[1] * a[8]; c[4] = a[0] * a[8] - a[2] * a[6]; c[5] = a[1] * a[6] - a[0] * a[7];
    c[6] = a[1] * a[5] - a[2] * a[4]; c[7] = a[2] * a[3] - a[0] * a[5]; c[8] = a[0] * a[4] - a[1] * a[3];
    return V((float)(c[0] * n.x + c[1] * n.y + c[2] * n.z), (float)(c[3] * n.x + c[4] * n.y + c[5] * n.z),
             (float)(c[6] * n.x + c[7] * n.y + c[8] * n.z));
}

/* The lane suites' scene (check_sphere4, check_triangle4): cap's counts
 * in test_block and two matte materials, the first's index in *m. */
static inline rt_scene *test_lane_scene(const rt_capacity *cap, int32_t *m)
{
    rt_material mat = test_matte(0.5f);
    rt_scene *s = NULL;
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, cap, &s), RT_OK);
    *m = rt_scene_add_material(s, &mat);
    ck_assert_int_ge(rt_scene_add_material(s, &mat), 0);
    return s;
}

/* What a lane suite checks after each step of its walk (commit, update,
 * refit, rebuild, compaction): as_added, that the primitives read back as
 * the test added them, and rays, that rays hit as its brute force over its
 * own copies says (seed picks the rays). */
typedef struct {
    void (*as_added)(const rt_scene *s);
    void (*rays)(const rt_scene *s, uint32_t seed);
} test_lane_checks;

static inline void test_lanes_check(const rt_scene *s, const test_lane_checks *k, uint32_t seed)
{
    k->as_added(s);
    k->rays(s, seed);
}

/* rt_scene_commit (a first build, or a rebuild), then the checks. */
static inline void test_commit_check(rt_scene *s, const test_lane_checks *k, uint32_t seed)
{
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    test_lanes_check(s, k, seed);
}

/* The scene in test_block compacted, its bytes moved 16 bytes into a copy
 * of the block (off its alignment, so relocation must mend every section)
 * and relocated there, then the checks on the moved scene, which is
 * returned (it lives until the next call). */
static inline rt_scene *test_compact_move_check(rt_scene *s, const test_lane_checks *k, uint32_t seed)
{
    static unsigned char copy[TEST_BLOCK_BYTES + 64];
    rt_scene *c = NULL;
    size_t bytes = 0;
    ck_assert_int_eq(rt_scene_compact(s, &bytes), RT_OK);
    ck_assert_uint_le(bytes + 16, sizeof copy);
    memcpy(copy + 16, test_block, bytes);
    ck_assert_int_eq(rt_scene_relocate(copy + 16, &c), RT_OK);
    test_lanes_check(c, k, seed);
    return c;
}

static inline float *pixel_at(const rt_image *img, int x, int y)
{
    return img->pixels + 3 * ((size_t)y * (size_t)img->width + (size_t)x);
}

/* Where the SPD files are: $WHITTED_SCENES, or the repository's scenes/
 * when run from its top directory (as make does). */
static inline const char *scenes_dir(void)
{
    const char *d = getenv("WHITTED_SCENES");
    return d ? d : "scenes";
}

static inline char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) { free(buf); buf = NULL; }
    fclose(f);
    if (buf) { buf[n] = 0; *len = (size_t)n; }
    return buf;
}

/* An SPD file of spd/sizes/ loaded and committed into the caller's
 * block (which a later call may reuse). */
static inline rt_scene *load_spd(const char *name, rt_camera *cam, void *block, size_t bytes)
{
    char path[512];
    size_t len = 0;
    char *text;
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    char err[256];
    snprintf(path, sizeof path, "%s/spd/sizes/%s", scenes_dir(), name);
    text = slurp(path, &len);
    ck_assert_msg(text != NULL, "cannot read %s (set WHITTED_SCENES)", path);
    ck_assert_int_eq(rt_nff_capacity(text, len, &cap, err, sizeof err), RT_OK);
    ck_assert_uint_le(rt_scene_bytes(&cap), bytes);
    ck_assert_int_eq(rt_scene_init(block, bytes, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_load_nff(s, text, len, name, 1, cam, NULL), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    free(text);
    return s;
}

#define RUN_SUITE(fn)                                                   \
    int main(void)                                                      \
    {                                                                   \
        SRunner *sr = srunner_create(fn());                             \
        int failed;                                                     \
        srunner_run_all(sr, CK_NORMAL);                                 \
        failed = srunner_ntests_failed(sr);                             \
        srunner_free(sr);                                               \
        return failed ? EXIT_FAILURE : EXIT_SUCCESS;                    \
    }

#endif
