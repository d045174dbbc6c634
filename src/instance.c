/* instance.c -- rt_scene_add_instance: a mesh (or a group of meshes,
 * group.c) placed again under a 3 x 4 affine map, sharing the mesh's
 * vertices and tree (the bottom level of the two-level hierarchy; a
 * group's tree over its members sits between the two); only the map,
 * its inverse and a world box are stored per instance. */
#include <string.h>
#include "scene_layout.h"

/* Index of the mesh with object id `object`, or -1. */
static int32_t find_mesh(const rt_scene *s, int32_t object)
{
    uint32_t i;
    for (i = 0; i < s->used.meshes; i++)
        if (s->meshes[i].object == object) return (int32_t)i;
    return -1;
}

/* The inverse of the affine map in double, rounded once to float: 0 if
 * it is singular or the inverse is not finite in float. */
static int affine_inverse(const float *m, float *inv)
{
    double a[9], c[9], det, b[3];
    int i;
    for (i = 0; i < 3; i++) {
        a[3 * i] = m[4 * i]; a[3 * i + 1] = m[4 * i + 1]; a[3 * i + 2] = m[4 * i + 2];
        b[i] = m[4 * i + 3];
    }
    /* adjugate (cofactors, transposed) over the determinant */
    c[0] = a[4] * a[8] - a[5] * a[7]; c[1] = a[2] * a[7] - a[1] * a[8]; c[2] = a[1] * a[5] - a[2] * a[4];
    c[3] = a[5] * a[6] - a[3] * a[8]; c[4] = a[0] * a[8] - a[2] * a[6]; c[5] = a[2] * a[3] - a[0] * a[5];
    c[6] = a[3] * a[7] - a[4] * a[6]; c[7] = a[1] * a[6] - a[0] * a[7]; c[8] = a[0] * a[4] - a[1] * a[3];
    det = a[0] * c[0] + a[1] * c[3] + a[2] * c[6];
    if (!(fabs(det) > 0) || !isfinite(det)) return 0;
    for (i = 0; i < 3; i++) {
        double r0 = c[3 * i] / det, r1 = c[3 * i + 1] / det, r2 = c[3 * i + 2] / det;
        inv[4 * i] = (float)r0; inv[4 * i + 1] = (float)r1; inv[4 * i + 2] = (float)r2;
        inv[4 * i + 3] = (float)-(r0 * b[0] + r1 * b[1] + r2 * b[2]);
    }
    for (i = 0; i < 12; i++)
        if (!isfinite(inv[i])) return 0;
    /* a matrix whose inverse rounds to zero in float is as good as singular */
    return inv[0] != 0 || inv[1] != 0 || inv[2] != 0;
}

int32_t rt_scene_add_instance(rt_scene *s, int32_t mesh, const float xf[12], int32_t material)
{
    prim_instance *p;
    float inv[12];
    int32_t mi, gi = -1;
    int i;
    rt_status e = rti_scene_can_add(s, "instance");
    if (e) return e;
    if (!xf) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "instance: NULL transform");
    mi = find_mesh(s, mesh);
    if (mi < 0 && (gi = rti_find_group(s, mesh)) < 0) {
        for (i = 0; i < (int)s->used.instances && s->instances[i].object != mesh; i++) {}
        return rti_scene_fail(s, RT_ERR_BAD_ID, "instance: object %d is not a mesh or a group%s", (int)mesh,
                              i < (int)s->used.instances ? " (it is an instance: instances cannot be instanced; "
                                                           "compose the transforms and place its mesh or group)" : "");
    }
    if (material != -1 && (e = rti_scene_check_material(s, material, "instance"))) return e;
    for (i = 0; i < 12; i++)
        if (!isfinite(xf[i])) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "instance: transform entry %d is not finite", i);
    if (!affine_inverse(xf, inv))
        return rti_scene_fail(s, RT_ERR_DEGENERATE, "instance: the transform is singular (its 3 x 3 part has no inverse)");
    if (s->used.instances >= s->cap.instances) return rti_scene_full(s, "instance", "instances", s->cap.instances);
    p = &s->instances[s->used.instances++];
    memcpy(p->xf, xf, sizeof p->xf);
    memcpy(p->inv, inv, sizeof p->inv);
    p->mesh = mi >= 0 ? (uint32_t)mi : INSTANCE_GROUP | (uint32_t)gi;
    p->material = material;
    p->object = s->objects;
    return s->objects++;
}

rt_status rt_scene_set_mesh_visible(rt_scene *s, int32_t mesh, int32_t visible)
{
    int32_t mi;
    rt_status e = rti_scene_can_add(s, "mesh visibility");
    if (e) return e;
    mi = find_mesh(s, mesh);
    if (mi < 0) return rti_scene_fail(s, RT_ERR_BAD_ID, "mesh visibility: object %d is not a mesh", (int)mesh);
    s->meshes[mi].hidden = !visible;
    return RT_OK;
}
