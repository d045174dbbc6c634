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

typedef struct {
    const char *name;
    builder build;
    rt_capacity cap;    /* materials, spheres, planes, triangles, normals, polygons, vertices, cones, lights; no meshes */
} builtin_entry;

static const builtin_entry builtins[] = {
    {"default", build_default, {4, 3, 1, 0, 0, 0, 0, 0, 3, 0, 0, 0, 0, 0, 0, 0}},
    {"lights", build_lights, {2, 3, 1, 0, 0, 0, 0, 0, 5, 0, 0, 0, 0, 0, 0, 0}},
    {"mirrors", build_mirrors, {3, 1, 3, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0}},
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
        msg_printf(msg, sizeof msg, "no built-in scene '%s'", name);
        return rt_scene_set_error(s, RT_ERR_NOT_FOUND, msg);
    }
    memset(&none, 0, sizeof none);
    if (memcmp(&used, &none, sizeof used) || rt_scene_savepoint(s))
        return rt_scene_set_error(s, RT_ERR_INVALID_ARG, "built-in scenes load into an empty scene");
    e = b->build(s, &c);
    if (e < 0) {
        rt_scene_rollback(s);   /* keeps the message of the add that failed */
        return e;
    }
    if (cam) *cam = c;
    return RT_OK;
}
