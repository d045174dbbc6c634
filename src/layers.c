/* layers.c -- what a compositor wants beside the colour: per pixel the
 * distance to the first surface, its shading normal and its object id,
 * from one eye ray through the pixel centre (the ray rt_pick traces,
 * framed as rt_render frames it, SPD mode included).  A separate pass, so
 * a render that asks for no layers does no work for them. */
#include "shade.h"

static void grow(bvh_box *all, const bvh_box *b)
{
    int a;
    for (a = 0; a < 3; a++) {
        if (b->lo[a] < all->lo[a]) all->lo[a] = b->lo[a];
        if (b->hi[a] > all->hi[a]) all->hi[a] = b->hi[a];
    }
}

/* The union of the primitives' boxes (padded as the BVH pads them);
 * planes are unbounded and left out. */
rt_status rt_scene_bounds(const rt_scene *s, rt_vec3 *lo, rt_vec3 *hi)
{
    bvh_box all, b;
    uint32_t i, n = 0;
    if (!scene_valid(s) || !lo || !hi) return RT_ERR_INVALID_ARG;
    all.lo[0] = all.lo[1] = all.lo[2] = INFINITY;
    all.hi[0] = all.hi[1] = all.hi[2] = -INFINITY;
    for (i = 0; i < s->used.spheres; i++, n++) {
        prim_sphere p = sphere_get(s, i);
        rti_sphere_bounds(&p, &b);
        grow(&all, &b);
    }
    for (i = 0; i < s->used.triangles; i++, n++) {
        prim_triangle t = triangle_get(s, i);
        rti_triangle_bounds(&t, &b);
        grow(&all, &b);
    }
    for (i = 0; i < s->used.polygons; i++, n++) {
        rti_polygon_bounds(&s->polygons[i], s->polygon_vertices, &b);
        grow(&all, &b);
    }
    for (i = 0; i < s->used.cones; i++, n++) { rti_cone_bounds(&s->cones[i], &b); grow(&all, &b); }
    for (i = 0; i < s->used.meshes; i++)
        if (!s->meshes[i].hidden) { rti_mesh_vertex_bounds(s, &s->meshes[i], NULL, &b); grow(&all, &b); n++; }
    for (i = 0; i < s->used.instances; i++, n++) {
        const prim_instance *in = &s->instances[i];
        if (in->mesh & INSTANCE_GROUP) {    /* each member's vertices, mapped */
            const prim_group *g = &s->groups[in->mesh & ~INSTANCE_GROUP];
            uint32_t k;
            for (k = 0; k < g->count; k++) {
                rti_mesh_vertex_bounds(s, &s->meshes[s->group_members[g->first + k]], in, &b);
                grow(&all, &b);
            }
        } else {
            rti_mesh_vertex_bounds(s, &s->meshes[in->mesh], in, &b);
            grow(&all, &b);
        }
    }
    if (n == 0) return RT_ERR_DEGENERATE;
    *lo = v3(all.lo[0], all.lo[1], all.lo[2]);
    *hi = v3(all.hi[0], all.hi[1], all.hi[2]);
    return RT_OK;
}

rt_status rt_render_layers(const rt_scene *s, const rt_camera *cam, const rt_settings *set, int32_t width,
                           int32_t height, int32_t x0, int32_t y0, int32_t x1, int32_t y1, float *depth,
                           float *normal, int32_t *object)
{
    camera_frame f;
    rt_image probe;
    rt_status e;
    int32_t x, y;
    /* Whatever rt_render refuses, this refuses (any non-NULL pixels pass). */
    probe.width = width;
    probe.height = height;
    probe.pixels = depth ? depth : normal ? normal : (float *)(void *)object;
    if (!probe.pixels) return RT_ERR_INVALID_ARG;
    if ((e = rt_render_check(s, cam, set, &probe, NULL, 0))) return e;
    if (x0 < 0 || y0 < 0 || x1 > width || y1 > height || x0 > x1 || y0 > y1) return RT_ERR_RANGE;
    rti_camera_frame_init(cam, width, height, set->spd, &f, NULL, 0);
    for (y = y0; y < y1; y++)
        for (x = x0; x < x1; x++) {
            size_t k = (size_t)y * (size_t)width + (size_t)x;
            ray_ctx rc;
            hit_rec hr;
            rt_hit h;
            rt_vec3 d;
            float tmin;
            rt_vec3 o;
            rti_camera_frame_eye_ray(&f, (float)x + 0.5f, (float)y + 0.5f, &o, &d, &tmin);
            ray_ctx_init(&rc, o, d);
            if (rti_bvh_closest(s, &rc, tmin, INFINITY, &hr, NULL)) rti_hit_complete(s, &rc, &hr, &h);
            else { h.t = INFINITY; h.normal = v3(0, 0, 0); h.object = -1; }
            if (depth) depth[k] = h.t;
            if (normal) { normal[3 * k] = h.normal.x; normal[3 * k + 1] = h.normal.y; normal[3 * k + 2] = h.normal.z; }
            if (object) object[k] = h.object;
        }
    return RT_OK;
}
