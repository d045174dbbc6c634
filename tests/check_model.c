/* check_model.c -- the model readers (tools/model_load.c) on the small
 * files of tests/models (written by tests/models/make_models.py): each
 * format's box renders bit for bit as the same 12 triangles added here by
 * hand, with the materials docs/formats.md's mapping gives, the framing
 * camera and the default rig; hits agree at every pixel; the material
 * mapping of each MTL illum model and of glTF metallic-roughness against
 * its formula; a glTF node transform (uneven scale, mirror, parent
 * translation) against the triangles transformed here; a glTF camera and
 * light; and the error cases (truncated files, missing MTL, bad indices,
 * unknown extension, missing file): one line naming the file, nothing
 * loaded. */
#include "check_util.h"
#include "whitted_tools.h"

#define W 96
#define H 72

static const char *models_dir(void)
{
    const char *d = getenv("WHITTED_MODELS");
    return d ? d : "tests/models";
}

static const char *model_path(const char *name)
{
    static char p[1024];
    snprintf(p, sizeof p, "%s/%s", models_dir(), name);
    return p;
}

/* The box of make_models.py, written out again here. */
static const float LO[3] = {-0.75f, -0.5f, -1.25f}, HI[3] = {1.25f, 1.0f, 0.75f};
static const int QUADS[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};

static rt_vec3 corner(int i) { return V(i & 4 ? HI[0] : LO[0], i & 2 ? HI[1] : LO[1], i & 1 ? HI[2] : LO[2]); }

/* Triangle t (0..11) of the box: quad t/2, split (a b c), (a c d). */
static void box_triangle(int t, rt_vec3 v[3])
{
    const int *q = QUADS[t / 2];
    v[0] = corner(q[0]);
    v[1] = corner(t & 1 ? q[2] : q[1]);
    v[2] = corner(t & 1 ? q[3] : q[2]);
}

/* Materials as docs/formats.md maps them. */
static rt_material obj_red(void)
{
    rt_material m;
    rt_material_default(&m);
    m.diffuse = m.ambient = V(0.75f, 0.125f, 0.125f);
    m.specular = V(0.5f, 0.5f, 0.5f);
    m.shininess = 32;
    return m;
}

static rt_material obj_mirror(void)
{
    rt_material m;
    rt_material_default(&m);
    m.diffuse = m.ambient = V(0.125f, 0.125f, 0.125f);
    m.specular = m.reflective = V(0.75f, 0.75f, 0.75f);
    m.shininess = 200;
    return m;
}

/* glTF red: base (0.75, 0.125, 0.125), metallic 0, roughness 0.5:
 * F0 0.04, n = (2 / 0.25^2 - 2) / 4 = 7.5, mirror 0.04 (1 - 0.5)^2. */
static rt_material gltf_red(void)
{
    rt_material m;
    rt_material_default(&m);
    m.diffuse = m.ambient = V(0.75f, 0.125f, 0.125f);
    m.specular = V(0.04f, 0.04f, 0.04f);
    m.shininess = 7.5f;
    m.reflective = V(0.01f, 0.01f, 0.01f);
    return m;
}

/* glTF mirror: base 0.875, metallic 1, roughness 0: no diffuse, F0 =
 * base, the largest exponent (10000), a full mirror of F0. */
static rt_material gltf_mirror(void)
{
    rt_material m;
    rt_material_default(&m);
    m.diffuse = V(0, 0, 0);
    m.ambient = m.specular = m.reflective = V(0.875f, 0.875f, 0.875f);
    m.shininess = 10000;
    return m;
}

typedef struct {
    rt_scene *s;
    rt_camera cam;
    void *block;
} hand_scene;

/* The box by hand in the files' order: triangles 4..11 in material a,
 * then 0..3 in b (all in a when b is NULL: PLY, STL).  xf (may be NULL)
 * maps each corner. */
static hand_scene hand_box(const rt_material *a, const rt_material *b, void (*xf)(rt_vec3 *))
{
    hand_scene h;
    rt_capacity cap = {0};
    rt_vec3 lo, hi;
    int32_t ma, mb;
    int t, k;
    memset(&cap, 0, sizeof cap);
    cap.materials = 2; cap.triangles = 12; cap.lights = 2;
    h.block = malloc(rt_scene_bytes(&cap));
    ck_assert_int_eq(rt_scene_init(h.block, rt_scene_bytes(&cap), &cap, &h.s), RT_OK);
    ma = rt_scene_add_material(h.s, a);
    mb = b ? rt_scene_add_material(h.s, b) : ma;
    ck_assert_int_ge(ma, 0);
    ck_assert_int_ge(mb, 0);
    lo = V(1e30f, 1e30f, 1e30f); hi = V(-1e30f, -1e30f, -1e30f);
    for (t = 0; t < 12; t++) {
        int tri = t < 8 ? t + 4 : t - 8;
        rt_vec3 v[3];
        box_triangle(tri, v);
        for (k = 0; k < 3; k++) {
            if (xf) xf(&v[k]);
            lo = V(fminf(lo.x, v[k].x), fminf(lo.y, v[k].y), fminf(lo.z, v[k].z));
            hi = V(fmaxf(hi.x, v[k].x), fmaxf(hi.y, v[k].y), fmaxf(hi.z, v[k].z));
        }
        ck_assert_int_ge(rt_scene_add_triangle(h.s, v, NULL, b && t >= 8 ? mb : ma), 0);
    }
    ck_assert_int_eq(wt_camera_frame(lo, hi, W, H, &h.cam), 0);
    ck_assert_int_eq(wt_default_lights(h.s, &h.cam), RT_OK);
    ck_assert_int_eq(rt_scene_commit(h.s), RT_OK);
    return h;
}

static void render(const rt_scene *s, const rt_camera *cam, float *px)
{
    rt_settings st;
    rt_image img;
    rt_settings_default(&st);
    img.width = W; img.height = H; img.pixels = px;
    ck_assert_int_eq(rt_render(s, cam, &st, &img, NULL), RT_OK);
}

/* Loads name through the CLI's path and compares with the hand scene:
 * camera, every pixel's bits, every pixel's hit (t, point, normal,
 * material; object ids are the reader's business). */
static void same_as_hand(const char *name, const rt_material *a, const rt_material *b, void (*xf)(rt_vec3 *))
{
    static float p1[W * H * 3], p2[W * H * 3];
    hand_scene h = hand_box(a, b, xf);
    wt_scene ws;
    char err[512];
    int x, y, lit = 0;
    ck_assert_msg(wt_scene_load_file(&ws, model_path(name), 0, W, H, err, sizeof err) == 0, "%s: %s", name, err);
    ck_assert_msg(strstr(ws.notes, "no lights") != NULL, "%s: notes '%s'", name, ws.notes);
    ck_assert_int_eq(memcmp(&ws.camera, &h.cam, sizeof h.cam), 0);
    /* A sky for the mirror faces to show (black would hide kr). */
    ck_assert_int_eq(rt_scene_set_background(ws.scene, V(0.25f, 0.5f, 0.75f)), RT_OK);
    ck_assert_int_eq(rt_scene_set_background(h.s, V(0.25f, 0.5f, 0.75f)), RT_OK);
    render(ws.scene, &ws.camera, p1);
    render(h.s, &h.cam, p2);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            rt_hit a1, a2;
            const float *q1 = p1 + 3 * (y * W + x), *q2 = p2 + 3 * (y * W + x);
            ck_assert_msg(!memcmp(q1, q2, 3 * sizeof(float)), "%s: pixel %d %d: %g %g %g, by hand %g %g %g", name, x,
                          y, (double)q1[0], (double)q1[1], (double)q1[2], (double)q2[0], (double)q2[1], (double)q2[2]);
            ck_assert_int_ge(rt_pick(ws.scene, &ws.camera, W, H, x, y, &a1), 0);
            ck_assert_int_ge(rt_pick(h.s, &h.cam, W, H, x, y, &a2), 0);
            ck_assert_int_eq(a1.object < 0, a2.object < 0);
            if (a1.object < 0) continue;
            lit++;
            ck_assert_msg(a1.t == a2.t && a1.material == a2.material && !memcmp(&a1.point, &a2.point, sizeof a1.point) &&
                              !memcmp(&a1.normal, &a2.normal, sizeof a1.normal),
                          "%s: hit at pixel %d %d differs", name, x, y);
        }
    /* The box is in the picture (a blank pair of images proves nothing). */
    ck_assert_int_gt(lit, W * H / 8);
    wt_scene_free(&ws);
    free(h.block);
}

START_TEST(obj_with_mtl)
{
    rt_material r = obj_red(), m = obj_mirror();
    same_as_hand("cube.obj", &r, &m, NULL);
}
END_TEST

START_TEST(degenerate_triangles_skipped_and_counted)
{
    /* The box plus a triangle with a repeated index and one of three
     * collinear corners: the picture is the box's, the note counts 2. */
    rt_material r = obj_red(), m = obj_mirror();
    wt_scene ws;
    char err[512];
    same_as_hand("degenerate.obj", &r, &m, NULL);
    ck_assert_msg(wt_scene_load_file(&ws, model_path("degenerate.obj"), 0, W, H, err, sizeof err) == 0, "%s", err);
    ck_assert_msg(strstr(ws.notes, "degenerate.obj: skipped 2 zero-area triangles") != NULL, "notes '%s'", ws.notes);
    wt_scene_free(&ws);
}
END_TEST

START_TEST(ply_ascii_and_binary)
{
    rt_material d;
    rt_material_default(&d);
    same_as_hand("cube_ascii.ply", &d, NULL, NULL);
    same_as_hand("cube_binary.ply", &d, NULL, NULL);
}
END_TEST

START_TEST(stl_ascii_and_binary)
{
    rt_material d;
    rt_material_default(&d);
    same_as_hand("cube_ascii.stl", &d, NULL, NULL);
    same_as_hand("cube_binary.stl", &d, NULL, NULL);
}
END_TEST

START_TEST(gltf_embedded_and_glb)
{
    rt_material r = gltf_red(), m = gltf_mirror();
    same_as_hand("cube.gltf", &r, &m, NULL);
    same_as_hand("cube.glb", &r, &m, NULL);
}
END_TEST

/* transformed.gltf: parent translates (1, 2, -3), the box node scales
 * (2, -1, 0.5): p' = (2x + 1, -y + 2, 0.5z - 3). */
static void box_xf(rt_vec3 *p)
{
    *p = V(2 * p->x + 1, -p->y + 2, 0.5f * p->z - 3);
}

START_TEST(gltf_node_transforms)
{
    rt_material r = gltf_red(), m = gltf_mirror();
    same_as_hand("transformed.gltf", &r, &m, box_xf);
}
END_TEST

static void expect_material(const wt_model *m, int i, const char *name, rt_material want)
{
    const rt_material *got = &m->materials[i].material;
    ck_assert_str_eq(m->materials[i].name, name);
#define NEAR3(f) ck_assert_msg(fabsf(got->f.x - want.f.x) < 1e-6f && fabsf(got->f.y - want.f.y) < 1e-6f && \
                               fabsf(got->f.z - want.f.z) < 1e-6f, "%s." #f ": %g %g %g, want %g %g %g", name, \
                               (double)got->f.x, (double)got->f.y, (double)got->f.z, (double)want.f.x, \
                               (double)want.f.y, (double)want.f.z)
    NEAR3(ambient); NEAR3(diffuse); NEAR3(specular); NEAR3(reflective); NEAR3(transmissive);
#undef NEAR3
    ck_assert_msg(fabsf(got->shininess - want.shininess) < 1e-4f, "%s: shininess %g, want %g", name, (double)got->shininess, (double)want.shininess);
    ck_assert_msg(fabsf(got->ior - want.ior) < 1e-6f, "%s: ior %g, want %g", name, (double)got->ior, (double)want.ior);
    ck_assert_uint_eq(got->flags, want.flags);
}

START_TEST(mtl_illum_models)
{
    wt_model m;
    rt_material e;
    char err[512];
    ck_assert_msg(wt_model_read(&m, model_path("materials.obj"), err, sizeof err) == 0, "%s", err);
    ck_assert_int_eq(m.material_count, 6);
    /* illum 1: no highlight. */
    rt_material_default(&e);
    e.diffuse = e.ambient = V(0.5f, 0.25f, 0.125f); e.specular = V(0, 0, 0); e.shininess = 10;
    expect_material(&m, 0, "matte", e);
    /* illum 2: Phong. */
    e.specular = V(0.25f, 0.25f, 0.25f); e.shininess = 64;
    expect_material(&m, 1, "plastic", e);
    /* illum 3: mirror of Ks. */
    rt_material_default(&e);
    e.diffuse = e.ambient = V(0.0625f, 0.0625f, 0.0625f);
    e.specular = e.reflective = V(0.875f, 0.875f, 0.875f); e.shininess = 500;
    expect_material(&m, 2, "chrome", e);
    /* illum 4: glass, kt = 1 - d, kd scaled by d, Ni. */
    e.diffuse = e.ambient = V(0.0625f * 0.125f, 0.0625f * 0.125f, 0.0625f * 0.125f);
    e.specular = e.reflective = V(0.5f, 0.5f, 0.5f); e.shininess = 100;
    e.transmissive = V(0.875f, 0.875f, 0.875f); e.ior = 1.5f;
    expect_material(&m, 3, "glass", e);
    /* illum 7: refraction with Fresnel, kt = Tf, no diffuse. */
    rt_material_default(&e);
    e.diffuse = e.ambient = V(0, 0, 0);
    e.specular = e.reflective = V(1, 1, 1); e.shininess = 100;
    e.transmissive = V(0.75f, 0.875f, 1); e.ior = 1.25f; e.flags = RT_MAT_FRESNEL;
    expect_material(&m, 4, "fresnel_glass", e);
    /* illum 2 with d 0.25: dissolve, light through without bending. */
    rt_material_default(&e);
    e.diffuse = e.ambient = V(0.125f, 0.125f, 0.125f);
    e.specular = V(0, 0, 0); e.shininess = 1;
    e.transmissive = V(0.75f, 0.75f, 0.75f); e.ior = 1;
    expect_material(&m, 5, "faded", e);
    wt_model_free(&m);
}
END_TEST

START_TEST(gltf_metallic_roughness)
{
    wt_model m;
    char err[512];
    ck_assert_msg(wt_model_read(&m, model_path("cube.gltf"), err, sizeof err) == 0, "%s", err);
    ck_assert_int_eq(m.material_count, 2);
    expect_material(&m, 0, "red", gltf_red());
    expect_material(&m, 1, "mirror", gltf_mirror());
    ck_assert_int_eq(m.has_camera, 0);
    ck_assert_int_eq(m.light_count, 0);
    ck_assert_uint_eq(m.triangles, 12);
    ck_assert_float_eq(m.lo.x, LO[0]); ck_assert_float_eq(m.hi.z, HI[2]);
    wt_model_free(&m);
}
END_TEST

START_TEST(gltf_camera_and_light)
{
    wt_scene ws;
    wt_model m;
    char err[512];
    rt_hit hit;
    const double yfov = 0.5 * 180 / PI;
    ck_assert_msg(wt_model_read(&m, model_path("camera_light.gltf"), err, sizeof err) == 0, "%s", err);
    ck_assert_int_eq(m.has_camera, 1);
    ck_assert_float_eq(m.camera.from.x, 0.25f); ck_assert_float_eq(m.camera.from.y, 0.25f);
    ck_assert_float_eq(m.camera.from.z, 6);
    ck_assert_float_eq(m.camera.at.x, 0.25f); ck_assert_float_eq(m.camera.at.z, 5);
    ck_assert_float_eq(m.camera.up.y, 1);
    ck_assert_float_eq_tol(m.camera.fov, yfov, 1e-4);
    ck_assert_int_eq(m.light_count, 1);
    ck_assert_int_eq(m.lights[0].kind, RT_LIGHT_POINT);
    ck_assert_float_eq(m.lights[0].position.x, 2); ck_assert_float_eq(m.lights[0].position.y, 4);
    ck_assert_float_eq(m.lights[0].position.z, 3);
    ck_assert_float_eq(m.lights[0].color.x, 2);
    ck_assert_int_eq(m.lights[0].falloff, RT_FALLOFF_QUADRATIC);
    wt_model_free(&m);
    /* Through the scene loader: the file's camera, its light, no rig. */
    ck_assert_msg(wt_scene_load_file(&ws, model_path("camera_light.gltf"), 0, W, H, err, sizeof err) == 0, "%s", err);
    ck_assert_int_eq(ws.info.has_view, 1);
    ck_assert_ptr_null(strstr(ws.notes, "no lights"));
    /* The centre pixel sees the box's +z face at z = 0.75 (eye at 6). */
    ck_assert_int_eq(rt_pick(ws.scene, &ws.camera, W + 1, H + 1, W / 2, H / 2, &hit), RT_HIT);
    ck_assert_float_eq_tol(hit.t, 6 - 0.75, 1e-5);
    wt_scene_free(&ws);
}
END_TEST

/* A failing load: one line naming the file, nothing held. */
static void expect_error(const char *name, const char *says)
{
    wt_scene ws;
    char err[512];
    memset(&ws, 0x5a, sizeof ws);
    ck_assert_msg(wt_scene_load_file(&ws, model_path(name), 0, W, H, err, sizeof err) == -1, "%s loaded", name);
    ck_assert_msg(strstr(err, name) != NULL, "%s: message names no file: '%s'", name, err);
    ck_assert_msg(!strchr(err, '\n'), "%s: message is not one line: '%s'", name, err);
    ck_assert_msg(strstr(err, says) != NULL, "%s: '%s' does not say '%s'", name, err, says);
    ck_assert_ptr_null(ws.block);
    ck_assert_ptr_null(ws.scene);
}

START_TEST(errors)
{
    expect_error("bad_index.obj", "index out of range");
    expect_error("truncated.ply", "cannot read");
    expect_error("truncated_ascii.ply", "truncated");
    expect_error("truncated.stl", "cannot read");
    expect_error("truncated_ascii.stl", "truncated: an ASCII STL ends with 'endsolid'");
    expect_error("truncated.gltf", "(truncated, or not glTF?)");
    expect_error("truncated.glb", "cannot read");
    expect_error("unknown.xyz", "unknown file type");
    expect_error("no_such_file.obj", "No such file");
}
END_TEST

START_TEST(missing_mtl_warns_and_uses_default)
{
    wt_model m;
    char err[512];
    rt_material d;
    int i;
    rt_material_default(&d);
    ck_assert_msg(wt_model_read(&m, model_path("missing_mtl.obj"), err, sizeof err) == 0, "%s", err);
    ck_assert_msg(strstr(m.notes, "warning: missing_mtl.obj: material library 'no_such_file.mtl' not found") != NULL,
                  "notes: '%s'", m.notes);
    ck_assert_int_eq(m.material_count, 2);
    for (i = 0; i < m.material_count; i++) ck_assert_int_eq(memcmp(&m.materials[i].material, &d, sizeof d), 0);
    ck_assert_uint_eq(m.triangles, 12);
    wt_model_free(&m);
}
END_TEST

/* shared.gltf: one mesh (two primitives, so two of ours) shown by 24
 * nodes under rotations, uneven scales and mirrors, read once, the two
 * made one group, placed by 24 instances of it; shared_baked.gltf: the same nodes each with their own
 * copy of the mesh, baked as before.  The scene of the first grows over
 * cube.gltf's (the mesh shown once) by at most RT_INSTANCE_BYTES an
 * instance, not by copies; the framing camera is the same to the bit (the
 * bounds are the baked vertices'); the images agree as check_instance.c's
 * do (instance vertices are mapped in float by the header's formula, the
 * baked ones in double: last-bit differences, and rays within rounding of
 * an edge may take the other side): mean difference under 1e-6, at most
 * 0.2% of the channels over 1e-3. */
START_TEST(gltf_shared_mesh_becomes_instances)
{
    static float p1[W * H * 3], p2[W * H * 3];
    wt_model shared, baked, cube;
    rt_capacity cs, cb, cc;
    wt_scene a, b;
    char err[512];
    size_t bs, bb, bc;
    int32_t i;
    int k, big = 0, lit = 0;
    double sum = 0, worst = 0;
    ck_assert_msg(wt_model_read(&shared, model_path("shared.gltf"), err, sizeof err) == 0, "%s", err);
    ck_assert_msg(wt_model_read(&baked, model_path("shared_baked.gltf"), err, sizeof err) == 0, "%s", err);
    ck_assert_msg(wt_model_read(&cube, model_path("cube.gltf"), err, sizeof err) == 0, "%s", err);
    ck_assert_int_eq(shared.mesh_count, 2);
    ck_assert_int_eq(shared.instance_count, 24);
    ck_assert_int_eq(shared.group_count, 1);
    ck_assert_int_eq(shared.groups[0].count, 2);
    for (i = 0; i < shared.mesh_count; i++) ck_assert_int_eq(shared.meshes[i].prototype, 1);
    for (i = 0; i < shared.instance_count; i++) ck_assert_int_eq(shared.instances[i].group, 0);
    ck_assert_int_eq(baked.mesh_count, 48);
    ck_assert_int_eq(baked.instance_count, 0);
    ck_assert(!memcmp(&shared.lo, &baked.lo, sizeof shared.lo) && !memcmp(&shared.hi, &baked.hi, sizeof shared.hi));
    memset(&cs, 0, sizeof cs); memset(&cb, 0, sizeof cb); memset(&cc, 0, sizeof cc);
    wt_model_capacity(&shared, &cs);
    wt_model_capacity(&baked, &cb);
    wt_model_capacity(&cube, &cc);
    bs = rt_scene_bytes(&cs); bb = rt_scene_bytes(&cb); bc = rt_scene_bytes(&cc);
    fprintf(stderr, "24 nodes of one mesh: instanced %zu bytes, baked %zu, the mesh once %zu: +%.1f per node\n", bs,
            bb, bc, (double)(bs - bc) / 24);
    ck_assert_uint_le(bs - bc, 24 * (size_t)RT_INSTANCE_BYTES + RT_GROUP_BYTES + 2 * (size_t)RT_GROUP_MEMBER_BYTES);
    ck_assert_uint_eq(cs.mesh_triangles, 12);            /* the triangles once */
    ck_assert_uint_eq(cb.mesh_triangles, 24 * 12);       /* against 24 copies */
    ck_assert_uint_ge(bb - bc, 23 * 12 * 40);            /* a copy's leaf blocks alone: 40 bytes a triangle */
    wt_model_free(&shared); wt_model_free(&baked); wt_model_free(&cube);
    ck_assert_msg(wt_scene_load_file(&a, model_path("shared.gltf"), 0, W, H, err, sizeof err) == 0, "%s", err);
    ck_assert_msg(wt_scene_load_file(&b, model_path("shared_baked.gltf"), 0, W, H, err, sizeof err) == 0, "%s", err);
    ck_assert_int_eq(memcmp(&a.camera, &b.camera, sizeof a.camera), 0);
    ck_assert_int_eq(rt_scene_set_background(a.scene, V(0.25f, 0.5f, 0.75f)), RT_OK);
    ck_assert_int_eq(rt_scene_set_background(b.scene, V(0.25f, 0.5f, 0.75f)), RT_OK);
    render(a.scene, &a.camera, p1);
    render(b.scene, &b.camera, p2);
    for (k = 0; k < W * H * 3; k++) {
        double d = fabs((double)p1[k] - p2[k]);
        sum += d;
        if (d > worst) worst = d;
        if (d > 1e-3) big++;
    }
    for (k = 0; k < W * H; k++) {
        rt_hit h1, h2;
        ck_assert_int_ge(rt_pick(a.scene, &a.camera, W, H, k % W, k / W, &h1), 0);
        ck_assert_int_ge(rt_pick(b.scene, &b.camera, W, H, k % W, k / W, &h2), 0);
        if (h2.object < 0 || fmin(fmin(h2.u, h2.v), 1 - h2.u - h2.v) < 1e-4) continue;
        ck_assert_int_eq(h1.kind, RT_KIND_MESH);
        /* one object per node (the instance), the primitive's mesh as member:
         * baked meshes are node-major (2 per node), instances follow the 2
         * prototypes and the group */
        ck_assert_int_eq(h1.object, 3 + (h2.object / 2));
        ck_assert_int_eq(h1.mesh, h2.object % 2);
        ck_assert_int_eq(h1.primitive, h2.primitive);
        ck_assert_int_eq(h1.material, h2.material);
        ck_assert(fabs(h1.t - h2.t) <= 1e-5 * h2.t);
        lit++;
    }
    fprintf(stderr, "shared.gltf vs baked: mean %.3g, worst %.3g, %d of %d channels > 1e-3, %d pixels on a box\n",
            sum / (W * H * 3), worst, big, W * H * 3, lit);
    ck_assert_int_gt(lit, W * H / 20);
    ck_assert(sum / (W * H * 3) < 1e-6);
    ck_assert_int_le(big, W * H * 3 / 500);
    wt_scene_free(&a);
    wt_scene_free(&b);
}
END_TEST

START_TEST(capacity_is_exact)
{
    /* wt_model_capacity sizes exactly what wt_model_add adds. */
    static const char *const names[] = {"cube.obj", "cube_ascii.stl", "camera_light.gltf", "shared.gltf"};
    size_t i;
    for (i = 0; i < 4; i++) {
        wt_model m;
        rt_capacity cap, used;
        rt_scene *s;
        void *block;
        size_t bytes;
        char err[512];
        ck_assert_msg(wt_model_read(&m, model_path(names[i]), err, sizeof err) == 0, "%s", err);
        memset(&cap, 0, sizeof cap);
        wt_model_capacity(&m, &cap);
        block = malloc(rt_scene_bytes(&cap));
        ck_assert_int_eq(rt_scene_init(block, rt_scene_bytes(&cap), &cap, &s), RT_OK);
        ck_assert_int_eq(wt_model_add(&m, s, W, H, NULL, NULL, err, sizeof err), 0);
        ck_assert_int_eq(rt_scene_counts(s, &used, &bytes), RT_OK);
        ck_assert_int_eq(memcmp(&used, &cap, sizeof cap), 0);
        free(block);
        wt_model_free(&m);
    }
}
END_TEST

START_TEST(formats_by_extension)
{
    ck_assert_int_eq(wt_model_format("a/b/c.OBJ"), WT_MODEL_OBJ);
    ck_assert_int_eq(wt_model_format("x.ply"), WT_MODEL_PLY);
    ck_assert_int_eq(wt_model_format("x.Stl"), WT_MODEL_STL);
    ck_assert_int_eq(wt_model_format("x.gltf"), WT_MODEL_GLTF);
    ck_assert_int_eq(wt_model_format("x.glb"), WT_MODEL_GLTF);
    ck_assert_int_eq(wt_model_format("x.nff"), WT_MODEL_NONE);
    ck_assert_int_eq(wt_model_format("dir.obj/x"), WT_MODEL_NONE);
}
END_TEST

START_TEST(without_assimp_says_so)
{
    wt_scene ws;
    char err[512];
    ck_assert_int_eq(wt_scene_load_file(&ws, model_path("cube.obj"), 0, W, H, err, sizeof err), -1);
    ck_assert_msg(strstr(err, "cube.obj: this whitted was built without Assimp") != NULL, "'%s'", err);
    ck_assert_ptr_null(ws.block);
}
END_TEST

static Suite *model_suite(void)
{
    Suite *s = suite_create("model");
    TCase *t = tcase_create("readers");
    tcase_set_timeout(t, 60);
    tcase_add_test(t, formats_by_extension);
    if (wt_model_have_assimp()) {
        tcase_add_test(t, obj_with_mtl);
        tcase_add_test(t, degenerate_triangles_skipped_and_counted);
        tcase_add_test(t, ply_ascii_and_binary);
        tcase_add_test(t, stl_ascii_and_binary);
        tcase_add_test(t, gltf_embedded_and_glb);
        tcase_add_test(t, gltf_node_transforms);
        tcase_add_test(t, mtl_illum_models);
        tcase_add_test(t, gltf_metallic_roughness);
        tcase_add_test(t, gltf_camera_and_light);
        tcase_add_test(t, errors);
        tcase_add_test(t, missing_mtl_warns_and_uses_default);
        tcase_add_test(t, capacity_is_exact);
        tcase_add_test(t, gltf_shared_mesh_becomes_instances);
    } else {
        fprintf(stderr, "check_model: built without Assimp; only the extension and no-Assimp tests run\n");
        tcase_add_test(t, without_assimp_says_so);
    }
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(model_suite)
