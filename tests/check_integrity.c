/* check_integrity.c -- "a call that fails changes nothing" (whitted.h).
 * Two ways to see it, both through the public API only (so this also runs
 * against the shared library):
 *   - byte for byte: snapshot the whole block, make calls that fail,
 *     compare; only the bytes of the new last-error message may differ
 *     (the message sits inside the block; rt_scene_last_error says where);
 *   - by behaviour, for rt_load_nff and rt_load_builtin, which add objects
 *     as they parse and roll back the counts on failure (the unused tail
 *     of the block is scratch, so bytes there may change): the scene must
 *     count, number, render and answer queries exactly like a twin scene
 *     built by the same calls without the failing ones. */
#include "check_util.h"

#define SIDE 12

static rt_capacity base_capacity(void)
{
    rt_capacity c = {0};
    memset(&c, 0, sizeof c);
    c.materials = 8; c.spheres = 8; c.planes = 2; c.triangles = 16; c.normals = 4;
    c.polygons = 3; c.polygon_vertices = 340; c.cones = 3; c.lights = 8;
    return c;
}

/* ---- byte snapshots */

typedef struct {
    unsigned char *mem;
    size_t bytes;
    unsigned char *copy;
    size_t message_span;  /* longest message + NUL written since the snapshot */
} snapshot;

static void snap_take(snapshot *sn, unsigned char *mem, size_t bytes)
{
    sn->mem = mem;
    sn->bytes = bytes;
    sn->message_span = 0;
    sn->copy = realloc(NULL, bytes);
    ck_assert_ptr_nonnull(sn->copy);
    memcpy(sn->copy, mem, bytes);
}

/* The block equals the snapshot outside the last-error message, which the
 * failing call must have set (non-empty).  A message writes its length + 1
 * bytes, so after several failures the bytes up to the longest one may
 * differ (a short message leaves the tail of a longer one). */
static void snap_same_but_message(snapshot *sn, const rt_scene *s, const char *what)
{
    const char *e = rt_scene_last_error(s);
    size_t off = (size_t)((const unsigned char *)e - sn->mem), n = strlen(e) + 1;
    ck_assert_msg(n > 1, "%s: failed without a message", what);
    if (n > sn->message_span) sn->message_span = n;
    n = sn->message_span;
    ck_assert_uint_le(off + n, sn->bytes);
    ck_assert_msg(memcmp(sn->copy, sn->mem, off) == 0 && memcmp(sn->copy + off + n, sn->mem + off + n, sn->bytes - off - n) == 0,
                  "%s changed the scene block", what);
}

static void snap_same(const snapshot *sn, const char *what)
{
    ck_assert_msg(memcmp(sn->copy, sn->mem, sn->bytes) == 0, "%s changed the scene block", what);
}

static void snap_free(snapshot *sn) { free(sn->copy); sn->copy = NULL; }

/* ---- a scene with something of every kind in it */

static const char *base_nff =
    "v\nfrom 0 1 8\nat 0 0 0\nup 0 1 0\nangle 40\nhither 0\nresolution 12 12\n"
    "l 3 6 4\nf 0.3 0.6 0.9 0.8 0.2 20 0 1\ns -1 -1 -1 0.5\n";

static void build_base(rt_scene *s)
{
    rt_material m = test_matte(0.6f), mirror = test_matte(0.1f), glass = test_matte(0.0f);
    rt_vec3 tri[3] = {{-2, 0, -2}, {2, 0, -2}, {0, 2, -2}};
    rt_vec3 nrm[3] = {{0, 0, 1}, {0.2f, 0, 1}, {0, 0.2f, 1}};
    rt_vec3 quad[4] = {{-3, -1, 1}, {-2, -1, 1}, {-2, 0, 1}, {-3, 0, 1}};
    rt_vec3 ell[6] = {{1, -1, 1}, {3, -1, 1}, {3, -0.5f, 1}, {1.5f, -0.5f, 1}, {1.5f, 1, 1}, {1, 1, 1}};
    rt_light rect;
    mirror.reflective = V(0.8f, 0.8f, 0.8f);
    glass.transmissive = V(0.9f, 0.9f, 0.9f); glass.ior = 1.5f; glass.flags = RT_MAT_FRESNEL;
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_material(s, &mirror), 1);
    ck_assert_int_eq(rt_scene_add_material(s, &glass), 2);
    ck_assert_int_eq(rt_scene_add_plane(s, V(0, -1, 0), V(0, 1, 0), 0), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 1, 0), 1);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(1.5f, 0.5f, 2), 0.5f, 2, 0), 2);
    ck_assert_int_eq(rt_scene_add_triangle(s, tri, NULL, 0), 3);
    tri[0].z = tri[1].z = tri[2].z = -3;
    ck_assert_int_eq(rt_scene_add_triangle(s, tri, nrm, 0), 4);
    ck_assert_int_eq(rt_scene_add_polygon(s, quad, 4, 0), 5);
    ck_assert_int_eq(rt_scene_add_polygon(s, ell, 6, 0), 6);
    ck_assert_int_eq(rt_scene_add_cone(s, V(-2, -1, 0), 0.4f, V(-2, 1, 0), 0.1f, 0, 0), 7);
    ck_assert_int_eq(rt_scene_add_point_light(s, V(-3, 5, 5), V(0.6f, 0.5f, 0.4f), RT_FALLOFF_NONE), 0);
    memset(&rect, 0, sizeof rect);
    rect.kind = RT_LIGHT_RECT; rect.color = V(0.3f, 0.3f, 0.3f);
    rect.position = V(-1, 4, -1); rect.u = V(2, 0, 0); rect.v = V(0, 0, 2); rect.samples = 2;
    ck_assert_int_eq(rt_scene_add_light(s, &rect), 1);
    ck_assert_int_eq(rt_scene_set_background(s, V(0.1f, 0.2f, 0.3f)), RT_OK);
    ck_assert_int_eq(rt_load_nff(s, base_nff, strlen(base_nff), "base.nff", 0, NULL, NULL), RT_OK);
    /* The NFF load sets ambient; set ours after it. */
    ck_assert_int_eq(rt_scene_set_ambient(s, V(0.05f, 0.06f, 0.07f)), RT_OK);
}

static unsigned char twin_block[TEST_BLOCK_BYTES];

static rt_scene *make_scene(unsigned char *mem, rt_capacity cap, size_t *bytes)
{
    rt_scene *s;
    *bytes = rt_scene_bytes(&cap);
    ck_assert_uint_le(*bytes, TEST_BLOCK_BYTES);
    ck_assert_int_eq(rt_scene_init(mem, *bytes, &cap, &s), RT_OK);
    return s;
}

/* Both scenes count, number, render and answer the same, to the bit. */
static void assert_twins(rt_scene *a, rt_scene *b)
{
    rt_capacity ua, ub;
    size_t ba, bb;
    rt_camera cam = {0};
    rt_settings st;
    rt_image ia, ib;
    rt_material m = test_matte(0.3f);
    float pa[SIDE * SIDE * 3], pb[SIDE * SIDE * 3];
    int32_t i;
    ck_assert_int_eq(rt_scene_counts(a, &ua, &ba), RT_OK);
    ck_assert_int_eq(rt_scene_counts(b, &ub, &bb), RT_OK);
    ck_assert_int_eq(memcmp(&ua, &ub, sizeof ua), 0);
    ck_assert_uint_eq(ba, bb);
    /* The next ids continue where the twin's do. */
    ck_assert_int_eq(rt_scene_add_material(a, &m), rt_scene_add_material(b, &m));
    ck_assert_int_eq(rt_scene_add_sphere(a, V(2, 1, -1), 0.4f, 0, 0), rt_scene_add_sphere(b, V(2, 1, -1), 0.4f, 0, 0));
    ck_assert_int_eq(rt_scene_commit(a), RT_OK);
    ck_assert_int_eq(rt_scene_commit(b), RT_OK);
    memset(&cam, 0, sizeof cam);
    cam.from = V(0.5f, 2, 9); cam.up = V(0, 1, 0); cam.fov = 50;
    rt_settings_default(&st);
    st.max_depth = 3; st.light_samples = 2;
    ia.width = ib.width = SIDE; ia.height = ib.height = SIDE; ia.pixels = pa; ib.pixels = pb;
    ck_assert_int_eq(rt_render(a, &cam, &st, &ia, NULL), RT_OK);
    ck_assert_int_eq(rt_render(b, &cam, &st, &ib, NULL), RT_OK);
    ck_assert_msg(memcmp(pa, pb, sizeof pa) == 0, "images differ from the twin scene's");
    for (i = 0; i < SIDE * SIDE; i++) {
        rt_hit ha, hb;
        int32_t x = i % SIDE, y = i / SIDE;
        ck_assert_int_eq(rt_pick(a, &cam, SIDE, SIDE, x, y, &ha), rt_pick(b, &cam, SIDE, SIDE, x, y, &hb));
        ck_assert_int_eq(ha.object, hb.object);
        ck_assert_int_eq(ha.material, hb.material);
    }
}

/* ------------------------------------------------------------ adds */

START_TEST(failed_adds_change_no_byte)
{
    rt_capacity cap = base_capacity();
    size_t bytes;
    rt_scene *s = make_scene(test_block, cap, &bytes);
    snapshot sn;
    rt_material bad;
    rt_light l;
    rt_vec3 col[3] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
    rt_vec3 ok3[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    rt_vec3 zero_n[3] = {{0, 0, 1}, {0, 0, 0}, {0, 0, 1}};
    rt_vec3 nan3[3] = {{0, 0, 0}, {1, NAN, 0}, {0, 1, 0}};
    rt_vec3 flat[4] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
    int k;
    build_base(s);
    snap_take(&sn, test_block, bytes);
#define FAILS(call, code, what) do { ck_assert_int_eq((call), (code)); snap_same_but_message(&sn, s, what); } while (0)
    FAILS(rt_scene_add_sphere(s, V(0, 0, 0), -1, 0, 0), RT_ERR_INVALID_ARG, "sphere radius < 0");
    FAILS(rt_scene_add_sphere(s, V(0, 0, 0), 0, 0, 0), RT_ERR_INVALID_ARG, "sphere radius 0");
    FAILS(rt_scene_add_sphere(s, V(INFINITY, 0, 0), 1, 0, 0), RT_ERR_INVALID_ARG, "sphere Inf");
    FAILS(rt_scene_add_sphere(s, V(0, 0, 0), NAN, 0, 0), RT_ERR_INVALID_ARG, "sphere NaN");
    FAILS(rt_scene_add_sphere(s, V(0, 0, 0), 1, -1, 0), RT_ERR_BAD_ID, "sphere material -1");
    FAILS(rt_scene_add_sphere(s, V(0, 0, 0), 1, 4, 0), RT_ERR_BAD_ID, "sphere material past the end");
    FAILS(rt_scene_add_sphere(s, V(0, 0, 0), 1, INT32_MAX, 0), RT_ERR_BAD_ID, "sphere material INT32_MAX");
    FAILS(rt_scene_add_plane(s, V(0, 0, 0), V(0, 0, 0), 0), RT_ERR_INVALID_ARG, "plane zero normal");
    FAILS(rt_scene_add_plane(s, V(0, 0, 0), V(1e30f, 1e30f, 0), 0), RT_ERR_INVALID_ARG, "plane normal overflowing");
    FAILS(rt_scene_add_triangle(s, col, NULL, 0), RT_ERR_DEGENERATE, "collinear triangle");
    FAILS(rt_scene_add_triangle(s, nan3, NULL, 0), RT_ERR_INVALID_ARG, "NaN triangle");
    FAILS(rt_scene_add_triangle(s, ok3, zero_n, 0), RT_ERR_INVALID_ARG, "zero vertex normal");
    FAILS(rt_scene_add_triangle(s, NULL, NULL, 0), RT_ERR_INVALID_ARG, "NULL triangle");
    FAILS(rt_scene_add_polygon(s, flat, 4, 0), RT_ERR_DEGENERATE, "zero-area polygon");
    FAILS(rt_scene_add_polygon(s, ok3, 2, 0), RT_ERR_INVALID_ARG, "2-gon");
    FAILS(rt_scene_add_polygon(s, nan3, 3, 0), RT_ERR_INVALID_ARG, "NaN polygon");
    FAILS(rt_scene_add_cone(s, V(0, 0, 0), 1, V(0, 0, 0), 1, 0, 0), RT_ERR_DEGENERATE, "zero-axis cone");
    FAILS(rt_scene_add_cone(s, V(0, 0, 0), 0, V(0, 1, 0), 0, 0, 0), RT_ERR_INVALID_ARG, "zero-radius cone");
    FAILS(rt_scene_add_cone(s, V(0, 0, 0), -1, V(0, 1, 0), 1, 0, 0), RT_ERR_INVALID_ARG, "negative-radius cone");
    FAILS(rt_scene_add_point_light(s, V(0, 0, 0), V(-1, 1, 1), RT_FALLOFF_NONE), RT_ERR_INVALID_ARG, "negative light");
    FAILS(rt_scene_add_point_light(s, V(0, 0, 0), V(1, 1, 1), 7), RT_ERR_INVALID_ARG, "unknown falloff");
    FAILS(rt_scene_add_directional_light(s, V(0, 0, 0), V(1, 1, 1)), RT_ERR_INVALID_ARG, "zero direction");
    FAILS(rt_scene_add_light(s, NULL), RT_ERR_INVALID_ARG, "NULL light");
    memset(&l, 0, sizeof l);
    l.color = V(1, 1, 1);
    for (k = 0; k < 4; k++) {
        rt_status want = RT_ERR_DEGENERATE;
        l.kind = RT_LIGHT_RECT; l.u = V(1, 0, 0); l.v = V(2, 0, 0); l.radius = 1; l.samples = 0;
        if (k == 1) { l.kind = RT_LIGHT_DISK; l.u = V(0, -1, 0); l.radius = 0; }
        if (k == 2) { l.kind = 9; want = RT_ERR_INVALID_ARG; }
        if (k == 3) { l.v = V(0, 0, 1); l.samples = RT_MAX_SPP + 1; want = RT_ERR_RANGE; }
        FAILS(rt_scene_add_light(s, &l), want, "bad area light");
    }
    for (k = 0; k < 6; k++) {
        bad = test_matte(0.5f);
        if (k == 0) bad.diffuse.y = -0.1f;
        if (k == 1) bad.specular.z = NAN;
        if (k == 2) bad.shininess = -1;
        if (k == 3) { bad.transmissive = V(0.5f, 0.5f, 0.5f); bad.ior = 0; }
        if (k == 4) bad.flags = 0x80;
        if (k == 5) bad.absorption.x = INFINITY;
        FAILS(rt_scene_add_material(s, &bad), RT_ERR_INVALID_ARG, "bad material");
    }
    FAILS(rt_scene_add_material(s, NULL), RT_ERR_INVALID_ARG, "NULL material");
    FAILS(rt_scene_set_background(s, V(NAN, 0, 0)), RT_ERR_INVALID_ARG, "NaN background");
    FAILS(rt_scene_set_ambient(s, V(0, -1, 0)), RT_ERR_INVALID_ARG, "negative ambient");
    FAILS(rt_load_builtin(s, "default", NULL), RT_ERR_INVALID_ARG, "built-in into a full scene");
    FAILS(rt_load_builtin(s, "no-such-scene", NULL), RT_ERR_NOT_FOUND, "unknown built-in");
    FAILS(rt_load_nff(s, NULL, 4, "x.nff", 0, NULL, NULL), RT_ERR_INVALID_ARG, "NULL NFF text");
#undef FAILS
    snap_free(&sn);
}
END_TEST

START_TEST(full_capacity_changes_no_byte)
{
    rt_capacity cap = {0};
    size_t bytes;
    rt_scene *s;
    snapshot sn;
    rt_material m = test_matte(0.5f);
    rt_vec3 pent[5] = {{0, 0, 0}, {2, 0, 0}, {3, 1, 0}, {1, 2, 0}, {-1, 1, 0}};
    rt_vec3 ell[6] = {{0, 0, 0}, {2, 0, 0}, {2, 0.5f, 0}, {0.5f, 0.5f, 0}, {0.5f, 2, 0}, {0, 2, 0}};
    rt_vec3 tri[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    rt_vec3 nrm[3] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.spheres = 1; cap.triangles = 3; cap.polygons = 1; cap.polygon_vertices = 5;
    cap.cones = 1; cap.lights = 1; cap.planes = 1;
    s = make_scene(test_block, cap, &bytes);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), 0);
    ck_assert_int_eq(rt_scene_add_triangle(s, tri, NULL, 0), 1);
    ck_assert_int_eq(rt_scene_add_cone(s, V(0, 0, 0), 1, V(0, 1, 0), 1, 0, 0), 2);
    ck_assert_int_eq(rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), 0), 3);
    ck_assert_int_eq(rt_scene_add_point_light(s, V(0, 5, 0), V(1, 1, 1), 0), 0);
    snap_take(&sn, test_block, bytes);
#define FULL(call, what) do { ck_assert_int_eq((call), RT_ERR_NO_MEMORY); snap_same_but_message(&sn, s, what); } while (0)
    FULL(rt_scene_add_material(s, &m), "material");
    FULL(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), "sphere");
    FULL(rt_scene_add_cone(s, V(0, 0, 0), 1, V(0, 1, 0), 1, 0, 0), "cone");
    FULL(rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), 0), "plane");
    FULL(rt_scene_add_point_light(s, V(0, 5, 0), V(1, 1, 1), 0), "light");
    FULL(rt_scene_add_triangle(s, tri, nrm, 0), "smooth triangle without normals capacity");
    /* 3 fan triangles needed, 2 left: none may be stored. */
    FULL(rt_scene_add_polygon(s, pent, 5, 0), "convex polygon");
    /* 6 vertices needed, 5 left. */
    FULL(rt_scene_add_polygon(s, ell, 6, 0), "concave polygon");
#undef FULL
    snap_free(&sn);
}
END_TEST

START_TEST(failed_init_changes_no_byte)
{
    rt_capacity cap = base_capacity();
    size_t bytes = rt_scene_bytes(&cap);
    snapshot sn;
    rt_scene *s = NULL;
    memset(test_block, 0xa5, bytes);
    snap_take(&sn, test_block, bytes);
    ck_assert_int_eq(rt_scene_init(test_block, bytes - 1, &cap, &s), RT_ERR_NO_MEMORY);
    ck_assert_int_eq(rt_scene_init_abi(test_block, bytes, &cap, rt_abi_check() + 1, &s), RT_ERR_ABI);
    memset(&cap, 0xff, sizeof cap);
    ck_assert_int_ne(rt_scene_init(test_block, bytes, &cap, &s), RT_OK);
    ck_assert_ptr_null(s);
    snap_same(&sn, "failed rt_scene_init");
    snap_free(&sn);
}
END_TEST

/* ------------------------------------------------------------ committed */

START_TEST(committed_scene_is_read_only)
{
    rt_capacity cap = base_capacity();
    size_t bytes;
    rt_scene *s = make_scene(test_block, cap, &bytes);
    snapshot sn;
    rt_material m = test_matte(0.5f);
    rt_camera cam = {0};
    rt_settings st;
    rt_image img;
    rt_ray r;
    rt_hit h;
    float pix[SIDE * SIDE * 3];
    build_base(s);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    snap_take(&sn, test_block, bytes);
    /* Commit is idempotent, and renders and queries never write the scene. */
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    memset(&cam, 0, sizeof cam);
    cam.from = V(0, 1, 8); cam.up = V(0, 1, 0); cam.fov = 40;
    rt_settings_default(&st);
    img.width = img.height = SIDE; img.pixels = pix;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    st.max_depth = -1;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_ERR_RANGE);
    r.origin = V(0, 0, 5); r.dir = V(0, 0, -1);
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), RT_HIT);
    ck_assert_int_ge(rt_occluded(s, &r, 0, INFINITY), 0);
    ck_assert_int_eq(rt_pick(s, &cam, SIDE, SIDE, 6, 6, &h), RT_HIT);
    snap_same(&sn, "commit, render and queries");
    ck_assert_int_eq(rt_scene_add_material(s, &m), RT_ERR_COMMITTED);
    snap_same_but_message(&sn, s, "material after commit");
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), RT_ERR_COMMITTED);
    snap_same_but_message(&sn, s, "sphere after commit");
    ck_assert_int_eq(rt_load_nff(s, base_nff, strlen(base_nff), "x.nff", 0, NULL, NULL), RT_ERR_COMMITTED);
    snap_same_but_message(&sn, s, "rt_load_nff after commit");
    snap_free(&sn);
}
END_TEST

/* ------------------------------------------------------------ loaders */

static const char *const bad_nff[] = {
    "s 0 0 0 1\ns 1 1",                                         /* truncated */
    "f 1 0 0 1 0 0 0 0\ns 0 0 0 1\ns nan 0 0 1\n",              /* NaN */
    "s 0 0 0 1\ns 1 0 0 inf\n",                                 /* Inf */
    "s 0 0 0 1\ns 1 x 0 1\n",                                   /* not a number */
    "s 0 0 0 1\ns 1 1e39 0 1\n",                                /* out of float range */
    "s 0 0 0 1\np 2000000000\n0 0 0\n",                         /* absurd count */
    "s 0 0 0 1\np 4\n0 0 0\n1 0 0\n",                           /* truncated polygon */
    "l 0 5 0\nb 1 0 0\ns 0 0 0 1\nzz 1\n",                      /* unknown entity after b and l */
    "f -1 0 0 1 0 0 0 0\n",                                     /* invalid material */
    "s 0 0 0 1\nc 0 0 0 1 0 0 0 1\n",                           /* zero-length cone axis */
    "pp 3\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\npp 3\n0 0 0 0 0 0\n1 0 0 0 0 1\n0 1 0 0 0 1\n",
    "s 0 0 0 1\x00 2 3\n",                                      /* NUL inside */
    "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 0\nresolution 4 4\ns 0 0 0 1\nv\nfrom 1\n",
    /* more spheres than the capacity has left (3 used of 8 after base) */
    "s 0 0 0 1\ns 0 0 1 1\ns 0 0 2 1\ns 0 0 3 1\ns 0 0 4 1\ns 0 0 5 1\n",
};

/* A concave 300-gon, parsed straight into the vertex pool's free tail,
 * then an error: the pool's tail is scratch, the counts roll back. */
static char *big_then_bad(void)
{
    size_t cap = 300 * 40 + 64, n = 0;
    char *t = malloc(cap);
    int i;
    ck_assert_ptr_nonnull(t);
    n += (size_t)snprintf(t + n, cap - n, "p 300\n");
    for (i = 0; i < 300; i++) {
        double a = 6.283185307179586 * i / 300, r = i % 2 ? 1.0 : 0.6;
        n += (size_t)snprintf(t + n, cap - n, "%.6f %.6f 0.5\n", r * cos(a), r * sin(a));
    }
    snprintf(t + n, cap - n, "s 0 0 0 oops\n");
    return t;
}

START_TEST(failed_nff_loads_leave_a_twin)
{
    rt_capacity cap = base_capacity();
    size_t bytes, twin_bytes, i;
    rt_scene *s = make_scene(test_block, cap, &bytes), *t = make_scene(twin_block, cap, &twin_bytes);
    rt_camera cam, cam_before;
    rt_nff_info info;
    char *big = big_then_bad();
    build_base(s);
    build_base(t);
    memset(&cam, 0x5a, sizeof cam);
    cam_before = cam;
    for (i = 0; i < sizeof bad_nff / sizeof bad_nff[0] + 1; i++) {
        const char *text = i < sizeof bad_nff / sizeof bad_nff[0] ? bad_nff[i] : big;
        size_t len = i == 11 ? 15 : strlen(text); /* case 11 has a NUL inside */
        rt_capacity before, after;
        size_t ub, ua;
        rt_scene_counts(s, &before, &ub);
        ck_assert_msg(rt_load_nff(s, text, len, "bad.nff", (int32_t)(i & 1), &cam, &info) == RT_ERR_PARSE,
                      "bad NFF %u was accepted", (unsigned)i);
        ck_assert_ptr_nonnull(strstr(rt_scene_last_error(s), "bad.nff:"));
        ck_assert_int_gt(info.line, 0);
        ck_assert_int_eq(info.objects, 0);
        ck_assert_msg(memcmp(&cam, &cam_before, sizeof cam) == 0, "failed load %u wrote the camera", (unsigned)i);
        rt_scene_counts(s, &after, &ua);
        ck_assert_msg(memcmp(&before, &after, sizeof before) == 0 && ub == ua, "failed load %u kept objects", (unsigned)i);
    }
    free(big);
    assert_twins(s, t);
}
END_TEST

/* The last of several loads fails: the earlier ones stay, exactly. */
START_TEST(failed_nff_after_good_nff)
{
    rt_capacity cap = base_capacity();
    size_t bytes, twin_bytes;
    rt_scene *s = make_scene(test_block, cap, &bytes), *t = make_scene(twin_block, cap, &twin_bytes);
    const char *good = "b 0.5 0.4 0.3\nl -2 4 4\nf 0.9 0.2 0.2 1 0.3 30 0 1\ns 2 0 -1 0.7\n"
                       "pp 3\n0 1 -1 0 0 1\n1 1 -1 0 0 1\n0 2 -1 0 0 1\n";
    const char *bad = "b 0 1 0\nl 0 9 0\nf 0.1 0.9 0.1 1 0 0 0 0\ns 0 3 0 0.5\npp 3\n0 1 -1 0 0 1\n";
    build_base(s);
    build_base(t);
    ck_assert_int_eq(rt_load_nff(s, good, strlen(good), "good.nff", 0, NULL, NULL), RT_OK);
    ck_assert_int_eq(rt_load_nff(t, good, strlen(good), "good.nff", 0, NULL, NULL), RT_OK);
    ck_assert_int_eq(rt_load_nff(s, bad, strlen(bad), "bad.nff", 0, NULL, NULL), RT_ERR_PARSE);
    ck_assert_int_eq(rt_load_nff(s, bad, strlen(bad), "bad.nff", 1, NULL, NULL), RT_ERR_PARSE);
    assert_twins(s, t);
}
END_TEST

START_TEST(failed_builtin_load_leaves_an_empty_scene)
{
    rt_capacity cap, small;
    size_t bytes, twin_bytes;
    rt_scene *s, *t;
    rt_camera cam, cam_before;
    ck_assert_int_eq(rt_builtin_capacity("default", &cap), RT_OK);
    small = cap;
    small.lights = cap.lights - 1; /* room for all but the last light */
    s = make_scene(test_block, small, &bytes);
    t = make_scene(twin_block, small, &twin_bytes);
    memset(&cam, 0x33, sizeof cam);
    cam_before = cam;
    ck_assert_int_eq(rt_load_builtin(s, "default", &cam), RT_ERR_NO_MEMORY);
    ck_assert_int_eq(memcmp(&cam, &cam_before, sizeof cam), 0);
    assert_twins(s, t);
}
END_TEST

static Suite *integrity_suite(void)
{
    Suite *s = suite_create("integrity");
    TCase *t = tcase_create("integrity");
    tcase_add_test(t, failed_adds_change_no_byte);
    tcase_add_test(t, full_capacity_changes_no_byte);
    tcase_add_test(t, failed_init_changes_no_byte);
    tcase_add_test(t, committed_scene_is_read_only);
    tcase_add_test(t, failed_nff_loads_leave_a_twin);
    tcase_add_test(t, failed_nff_after_good_nff);
    tcase_add_test(t, failed_builtin_load_leaves_an_empty_scene);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(integrity_suite)
