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
