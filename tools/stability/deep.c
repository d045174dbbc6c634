/* deep.c -- case 5: ray trees as deep as RT_MAX_DEPTH.  Two scenes have a
 * closed form for their ray counts: between two perfect facing mirrors
 * every ray has one child, so a pixel costs 1 + D rays; between two half
 * mirrors (kr = kt = 1/2, ior 1) every ray has two children, one of which
 * leaves at once, so a pixel costs 1 + 2D rays and the shading stack holds
 * one waiting sibling per level: D + 1 entries, the bound shade.c claims.
 * The built-in "mirrors" scene adds a glass sphere and has no closed form;
 * its counts are reported as measured.  Cutoff 0: every ray is spawned. */
#include <stdlib.h>
#include <string.h>
#include "cases.h"

static int facing(rt_scene *s, int splitters, rt_camera *cam)
{
    rt_material m;
    rt_vec3 px = {3, 0, 0}, nx = {-3, 0, 0}, ex = {1, 0, 0}, wx = {-1, 0, 0}, lp = {0, 2, 0.5f}, lc = {0.8f, 0.8f, 0.8f};
    int32_t id;
    rt_material_default(&m);
    m.diffuse.x = m.diffuse.y = m.diffuse.z = 0.05f;
    m.ambient = m.diffuse;
    if (splitters) {
        m.diffuse.x = m.diffuse.y = m.diffuse.z = 0;
        m.reflective.x = m.reflective.y = m.reflective.z = 0.5f;
        m.transmissive = m.reflective;
        m.ior = 1.0f;
    } else m.reflective.x = m.reflective.y = m.reflective.z = 0.9f;
    if ((id = rt_scene_add_material(s, &m)) < 0) return -1;
    if (rt_scene_add_plane(s, px, wx, id) < 0 || rt_scene_add_plane(s, nx, ex, id) < 0) return -1;
    if (rt_scene_add_point_light(s, lp, lc, RT_FALLOFF_NONE) < 0) return -1;
    /* Looking along +x with a 30 degree field: every eye ray meets the
     * mirror at x = 3 and every reflection the other one. */
    memset(cam, 0, sizeof *cam);
    cam->at.x = 1; cam->at.z = 0.2f;
    cam->up.y = 1;
    cam->fov = 30;
    return 0;
}

int stab_deep(int scene, int depth, int w, int h, stab_deep_row *row)
{
    rt_capacity cap = {0};
    stab_scene ss;
    rt_camera cam = {0};
    rt_settings st;
    rt_image img;
    int rc = 0;
    memset(row, 0, sizeof *row);
    row->depth = depth;
    memset(&cap, 0, sizeof cap);
    if (scene == STAB_DEEP_BUILTIN) {
        if (rt_builtin_capacity("mirrors", &cap) != RT_OK) return -1;
    } else { cap.materials = 1; cap.planes = 2; cap.lights = 1; }
    if (stab_scene_new(&ss, &cap) < 0) return -1;
    if (scene == STAB_DEEP_BUILTIN ? rt_load_builtin(ss.s, "mirrors", &cam) != RT_OK
                                   : facing(ss.s, scene == STAB_DEEP_SPLITTERS, &cam) < 0)
        rc = -1;
    if (!rc && rt_scene_commit(ss.s) != RT_OK) rc = -1;
    img.width = w; img.height = h;
    img.pixels = malloc((size_t)w * (size_t)h * 3 * sizeof *img.pixels);
    if (!img.pixels) rc = -1;
    rt_settings_default(&st);
    st.max_depth = depth;
    st.cutoff = 0;
    if (!rc && rt_render(ss.s, &cam, &st, &img, &row->st) != RT_OK) rc = -1;
    if (!rc) {
        uint64_t n = (uint64_t)w * (uint64_t)h;
        row->nonfinite = stab_nonfinite(img.pixels, (long)n);
        if (scene == STAB_DEEP_MIRRORS) row->predicted = n * (uint64_t)depth;
        else if (scene == STAB_DEEP_SPLITTERS) row->predicted = 2 * n * (uint64_t)depth;
        rt_scene_counts(ss.s, NULL, &row->bytes_used);
    }
    free(img.pixels);
    stab_scene_free(&ss);
    return rc;
}
