/* builtin.c -- scenes that need no file: the quick-start default, the
 * lights demo (hard vs soft shadows, RGB mixing) and facing mirrors (deep
 * ray trees).  Each is built through the public API like any caller's
 * scene; the loader itself uses nothing else either. */
#include <string.h>
#include "util.h"

typedef rt_status (*builder)(rt_scene *s, rt_camera *cam);

static rt_material matte(float r, float g, float b)
{
    rt_material m;
    rt_material_default(&m);
    m.diffuse = v3(r, g, b);
    m.ambient = m.diffuse;
    return m;
}

#define TRY(x) do { int32_t r_ = (x); if (r_ < 0) return r_; } while (0)

static rt_status build_default(rt_scene *s, rt_camera *cam)
{
    rt_material ground = matte(0.6f, 0.6f, 0.58f), mirror, glass, red = matte(0.8f, 0.25f, 0.2f);
    int32_t mg, mm, mgl, mr;
    rt_material_default(&mirror);
    mirror.diffuse = mirror.ambient = v3(0.03f, 0.03f, 0.03f);
    mirror.specular = v3(0.6f, 0.6f, 0.6f); mirror.shininess = 200;
    mirror.reflective = v3(0.9f, 0.9f, 0.9f);
    rt_material_default(&glass);
    glass.diffuse = glass.ambient = v3(0, 0, 0);
    glass.specular = v3(0.7f, 0.7f, 0.7f); glass.shininess = 300;
    glass.transmissive = v3(0.95f, 0.95f, 0.95f); glass.ior = 1.5f;
    glass.flags = RT_MAT_FRESNEL;
    red.specular = v3(0.3f, 0.3f, 0.3f); red.shininess = 40;
    ground.reflective = v3(0.08f, 0.08f, 0.08f);
    TRY(mg = rt_scene_add_material(s, &ground));
    TRY(mm = rt_scene_add_material(s, &mirror));
    TRY(mgl = rt_scene_add_material(s, &glass));
    TRY(mr = rt_scene_add_material(s, &red));
    TRY(rt_scene_add_plane(s, v3(0, 0, 0), v3(0, 1, 0), mg));
    TRY(rt_scene_add_sphere(s, v3(-2.3f, 1.0f, -0.6f), 1.0f, mm, 0));
    TRY(rt_scene_add_sphere(s, v3(0.0f, 1.0f, 0.9f), 1.0f, mgl, 0));
    TRY(rt_scene_add_sphere(s, v3(2.3f, 1.0f, -0.6f), 1.0f, mr, 0));
    /* Red, green and blue lights apart: each shadow lacks one of them and
     * shows the mix of the other two (cyan, magenta, yellow). */
    TRY(rt_scene_add_point_light(s, v3(-5, 7, 6), v3(0.62f, 0.12f, 0.12f), RT_FALLOFF_NONE));
    TRY(rt_scene_add_point_light(s, v3(0, 8, 7), v3(0.12f, 0.62f, 0.12f), RT_FALLOFF_NONE));
    TRY(rt_scene_add_point_light(s, v3(5, 7, 6), v3(0.12f, 0.12f, 0.62f), RT_FALLOFF_NONE));
    TRY(rt_scene_set_background(s, v3(0.45f, 0.65f, 0.95f)));
    TRY(rt_scene_set_ambient(s, v3(0.08f, 0.08f, 0.1f)));
    cam->from = v3(0, 2.6f, 8.5f); cam->at = v3(0, 0.9f, 0); cam->up = v3(0, 1, 0);
    cam->fov = 38; cam->hither = 0;
    return RT_OK;
}

static rt_status rect_light(rt_scene *s, rt_vec3 centre, float size, rt_vec3 radiance, int32_t samples)
{
    rt_light l;
    memset(&l, 0, sizeof l);
    l.kind = RT_LIGHT_RECT;
    l.position = v3(centre.x - 0.5f * size, centre.y, centre.z - 0.5f * size);
    /* u x v must point down (-y): u = +x, v = +z. */
    l.u = v3(size, 0, 0); l.v = v3(0, 0, size);
    l.color = radiance;
    l.samples = samples;
    return rt_scene_add_light(s, &l);
}

static rt_status build_lights(rt_scene *s, rt_camera *cam)
{
    rt_material floor = matte(0.8f, 0.8f, 0.8f), ball = matte(0.7f, 0.7f, 0.7f);
    int32_t mf, mb;
    float L = 1.6f, I = 7.0f;
    TRY(mf = rt_scene_add_material(s, &floor));
    TRY(mb = rt_scene_add_material(s, &ball));
    TRY(rt_scene_add_plane(s, v3(0, 0, 0), v3(0, 1, 0), mf));
    /* Left: R, G, B point lights, hard coloured shadows.  Middle: a square
     * light at 4x4 samples.  Right: the same light at 10x10. */
    TRY(rt_scene_add_sphere(s, v3(-7, 1, 0), 1, mb, 0));
    TRY(rt_scene_add_sphere(s, v3(0, 1, 0), 1, mb, 0));
    TRY(rt_scene_add_sphere(s, v3(7, 1, 0), 1, mb, 0));
    /* Quadratic falloff keeps each stage's lights on their own stage. */
    TRY(rt_scene_add_point_light(s, v3(-8.2f, 3.5f, 0.8f), v3(I, 0, 0), RT_FALLOFF_QUADRATIC));
    TRY(rt_scene_add_point_light(s, v3(-7.0f, 3.5f, -1.2f), v3(0, I, 0), RT_FALLOFF_QUADRATIC));
    TRY(rt_scene_add_point_light(s, v3(-5.8f, 3.5f, 0.8f), v3(0, 0, I), RT_FALLOFF_QUADRATIC));
    TRY(rect_light(s, v3(0, 3.5f, 0), 2.0f, v3(L, L, L), 4));
    TRY(rect_light(s, v3(7, 3.5f, 0), 2.0f, v3(L, L, L), 10));
    TRY(rt_scene_set_background(s, v3(0.05f, 0.05f, 0.08f)));
    TRY(rt_scene_set_ambient(s, v3(0.05f, 0.05f, 0.05f)));
    cam->from = v3(0, 7, 12); cam->at = v3(0, 0.2f, 0.8f); cam->up = v3(0, 1, 0);
    cam->fov = 42; cam->hither = 0;
    return RT_OK;
}

static rt_status build_mirrors(rt_scene *s, rt_camera *cam)
{
    rt_material mirror = matte(0.05f, 0.05f, 0.05f), glass, floor = matte(0.6f, 0.6f, 0.6f);
    int32_t mm, mg, mf;
    mirror.reflective = v3(0.92f, 0.92f, 0.92f);
    rt_material_default(&glass);
    glass.diffuse = glass.ambient = v3(0.02f, 0.05f, 0.02f);
    glass.transmissive = v3(0.85f, 0.95f, 0.85f); glass.ior = 1.5f; glass.flags = RT_MAT_FRESNEL;
    glass.specular = v3(0.5f, 0.5f, 0.5f); glass.shininess = 100;
    TRY(mm = rt_scene_add_material(s, &mirror));
    TRY(mg = rt_scene_add_material(s, &glass));
    TRY(mf = rt_scene_add_material(s, &floor));
    TRY(rt_scene_add_plane(s, v3(-3, 0, 0), v3(1, 0, 0), mm));
    TRY(rt_scene_add_plane(s, v3(3, 0, 0), v3(-1, 0, 0), mm));
    TRY(rt_scene_add_plane(s, v3(0, -1, 0), v3(0, 1, 0), mf));
    TRY(rt_scene_add_sphere(s, v3(0, 0, 0), 1, mg, 0));
    TRY(rt_scene_add_point_light(s, v3(0, 5, 4), v3(0.9f, 0.9f, 0.9f), RT_FALLOFF_NONE));
    TRY(rt_scene_set_background(s, v3(0.3f, 0.4f, 0.6f)));
    cam->from = v3(0.5f, 1.0f, 6); cam->at = v3(0, 0, 0); cam->up = v3(0, 1, 0);
    cam->fov = 60; cam->hither = 0;
    return RT_OK;
}

/* The lecture's "what else", all at once: a checker-textured floor, a
 * sphere bump-mapped with noise, a marble (noise-coloured) sphere, glossy
 * metal, frosted glass, under an area light, seen through a thin lens
 * focused on the middle row. */
static rt_status build_extensions(rt_scene *s, rt_camera *cam)
{
    rt_material floor = matte(1, 1, 1), bumpy = matte(0.85f, 0.3f, 0.15f), marble = matte(1, 1, 1), metal, frost;
    rt_texture checker, noise, veins;
    rt_light l;
    int32_t mf, mb, mm, mt, mg, tc, tn, tv;
    memset(&checker, 0, sizeof checker);
    checker.kind = RT_TEX_CHECKER;
    checker.color0 = v3(0.75f, 0.72f, 0.65f); checker.color1 = v3(0.18f, 0.2f, 0.26f);
    checker.scale_u = checker.scale_v = 0.8f;
    noise = checker;
    noise.kind = RT_TEX_NOISE; noise.frequency = 2.5f; noise.octaves = 4;
    noise.color0 = v3(0, 0, 0); noise.color1 = v3(1, 1, 1);
    veins = noise;
    veins.frequency = 1.2f; veins.octaves = 5;
    veins.color0 = v3(0.05f, 0.25f, 0.55f); veins.color1 = v3(1.0f, 0.97f, 0.9f);
    bumpy.specular = v3(0.4f, 0.4f, 0.4f); bumpy.shininess = 60;
    marble.specular = v3(0.3f, 0.3f, 0.3f); marble.shininess = 80;
    rt_material_default(&metal);
    metal.ambient = metal.diffuse = v3(0.05f, 0.04f, 0.02f);
    metal.specular = v3(0.5f, 0.45f, 0.3f); metal.shininess = 30;
    metal.reflective = v3(0.85f, 0.65f, 0.3f);
    metal.gloss_reflect = 60;
    rt_material_default(&frost);
    frost.ambient = frost.diffuse = v3(0, 0, 0);
    frost.specular = v3(0.4f, 0.4f, 0.4f); frost.shininess = 200;
    frost.transmissive = v3(0.9f, 0.95f, 1.0f); frost.ior = 1.5f; frost.flags = RT_MAT_FRESNEL;
    frost.gloss_refract = 25; frost.gloss_reflect = 200;
    TRY(tc = rt_scene_add_texture(s, &checker));
    TRY(tn = rt_scene_add_texture(s, &noise));
    TRY(tv = rt_scene_add_texture(s, &veins));
    TRY(mf = rt_scene_add_material(s, &floor));
    TRY(mb = rt_scene_add_material(s, &bumpy));
    TRY(mm = rt_scene_add_material(s, &marble));
    TRY(mt = rt_scene_add_material(s, &metal));
    TRY(mg = rt_scene_add_material(s, &frost));
    TRY(rt_scene_set_material_map(s, mf, RT_MAP_DIFFUSE, tc, 1));
    TRY(rt_scene_set_material_map(s, mf, RT_MAP_AMBIENT, tc, 1));
    TRY(rt_scene_set_material_map(s, mb, RT_MAP_BUMP, tn, 0.06f));
    TRY(rt_scene_set_material_map(s, mm, RT_MAP_DIFFUSE, tv, 1));
    TRY(rt_scene_set_material_map(s, mm, RT_MAP_AMBIENT, tv, 1));
    TRY(rt_scene_add_plane(s, v3(0, 0, 0), v3(0, 1, 0), mf));
    TRY(rt_scene_add_sphere(s, v3(-2.6f, 1.0f, 0.2f), 1.0f, mt, 0));
    TRY(rt_scene_add_sphere(s, v3(0.0f, 1.0f, -0.4f), 1.0f, mg, 0));
    TRY(rt_scene_add_sphere(s, v3(2.6f, 1.0f, 0.2f), 1.0f, mb, 0));
    TRY(rt_scene_add_sphere(s, v3(-1.2f, 0.55f, 2.9f), 0.55f, mm, 0));    /* near: out of focus */
    TRY(rt_scene_add_sphere(s, v3(1.8f, 1.4f, -6.0f), 1.4f, mm, 0));     /* far: out of focus */
    memset(&l, 0, sizeof l);
    l.kind = RT_LIGHT_RECT;
    l.position = v3(-3.0f, 6.0f, 1.0f); l.u = v3(2, 0, 0); l.v = v3(0, 0, 2);
    l.color = v3(5.5f, 5.2f, 4.8f);
    l.samples = 4;      /* the lens rays average the penumbra further */
    TRY(rt_scene_add_light(s, &l));
    TRY(rt_scene_add_point_light(s, v3(6, 5, 7), v3(0.35f, 0.38f, 0.45f), RT_FALLOFF_NONE));
    TRY(rt_scene_set_background(s, v3(0.55f, 0.7f, 0.9f)));
    TRY(rt_scene_set_ambient(s, v3(0.12f, 0.12f, 0.14f)));
    cam->from = v3(0, 2.2f, 8.0f); cam->at = v3(0, 0.9f, 0); cam->up = v3(0, 1, 0);
    cam->fov = 40; cam->hither = 0;
    cam->aperture = 0.12f;
    cam->focal_distance = 8.0f;
    return RT_OK;
}

typedef struct {
    const char *name;
    builder build;
    rt_capacity cap;    /* by field name: a new capacity field is 0 here without an edit */
} builtin_entry;

static const builtin_entry builtins[] = {
    {"default", build_default, {.materials = 4, .spheres = 3, .planes = 1, .lights = 3}},
    {"lights", build_lights, {.materials = 2, .spheres = 3, .planes = 1, .lights = 5}},
    {"mirrors", build_mirrors, {.materials = 3, .spheres = 1, .planes = 3, .lights = 1}},
    {"extensions", build_extensions, {.materials = 5, .spheres = 5, .planes = 1, .lights = 2, .textures = 3}},
};
#define BUILTIN_COUNT ((int32_t)(sizeof builtins / sizeof builtins[0]))

static const builtin_entry *find(const char *name)
{
    int32_t i;
    if (!name) name = "default";
    for (i = 0; i < BUILTIN_COUNT; i++)
        if (!strcmp(builtins[i].name, name)) return &builtins[i];
    return NULL;
}

const char *rt_builtin_name(int32_t i) { return i >= 0 && i < BUILTIN_COUNT ? builtins[i].name : NULL; }

rt_status rt_builtin_capacity(const char *name, rt_capacity *cap)
{
    const builtin_entry *b = find(name);
    if (!cap) return RT_ERR_INVALID_ARG;
    if (!b) return RT_ERR_NOT_FOUND;
    *cap = b->cap;
    return RT_OK;
}

rt_status rt_load_builtin(rt_scene *s, const char *name, rt_camera *cam)
{
    const builtin_entry *b = find(name);
    rt_camera c;
    rt_capacity used, none;
    rt_status e;
    char msg[96];
    if (rt_scene_counts(s, &used, NULL)) return RT_ERR_INVALID_ARG;
    if (!b) {
        rti_msg_printf(msg, sizeof msg, "no built-in scene '%s'", name);
        return rt_scene_set_error(s, RT_ERR_NOT_FOUND, msg);
    }
    memset(&none, 0, sizeof none);
    if (memcmp(&used, &none, sizeof used) || rt_scene_savepoint(s))
        return rt_scene_set_error(s, RT_ERR_INVALID_ARG, "built-in scenes load into an empty scene");
    memset(&c, 0, sizeof c);    /* a pinhole: no aperture */
    e = b->build(s, &c);
    if (e < 0) {
        rt_scene_rollback(s);   /* keeps the message of the add that failed */
        return e;
    }
    if (cam) *cam = c;
    return RT_OK;
}
