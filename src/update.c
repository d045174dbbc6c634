/* update.c -- moving geometry after commit: sphere centres and radii and
 * mesh vertex positions change in place, then rt_scene_refit refits the
 * trees (refit.c) or rt_scene_commit rebuilds them.  Between an update
 * and either of those the scene is stale (committed == 2): renders and
 * queries refuse it, so no ray ever meets boxes that no longer hold their
 * primitives. */
#include "kind.h"
#include "mesh.h"

static rt_status check_updatable(rt_scene *s, const char *what)
{
    if (!scene_valid(s)) return RT_ERR_INVALID_ARG;
    if (!s->committed)
        return rti_scene_fail(s, RT_ERR_NOT_COMMITTED, "%s: commit the scene first; before it, change the adds", what);
    return RT_OK;
}

/* The index of object in the kind's array, -1 if none.  Each add of a
 * sphere or a mesh takes the next object id, so their arrays are sorted
 * by id (not the triangles': rt_scene_add_triangle_to reuses one). */
static int32_t find_object(const rt_scene *s, int kind, int32_t object)
{
    uint32_t lo = 0, hi = kind_count(s, kind);
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2;
        if (kind_object(s, REF_MAKE(kind, mid)) < object) lo = mid + 1;
        else hi = mid;
    }
    return lo < kind_count(s, kind) && kind_object(s, REF_MAKE(kind, lo)) == object ? (int32_t)lo : -1;
}

rt_status rt_scene_update_sphere(rt_scene *s, int32_t object, rt_vec3 center, float radius)
{
    rt_status e = check_updatable(s, "update_sphere");
    int32_t i;
    if (e) return e;
    if ((i = find_object(s, RT_KIND_SPHERE, object)) < 0)
        return rti_scene_fail(s, RT_ERR_BAD_ID, "update_sphere: object %d is not a sphere of this scene", (int)object);
    if (!v_finite(center) || !isfinite(radius) || radius <= 0)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "update_sphere: centre must be finite and radius > 0 (got %g)",
                          (double)radius);
    /* In the scene's own coordinates if commit re-centred it (recentre.c):
     * its block lane (its only copy, scene_layout.h), and the copy a
     * rebuild reads while the scene has its commit scratch. */
    {
        prim_sphere p = sphere_get(s, (uint32_t)i);
        sphere_rec *q = &s->spheres[i];
        p.c = s->recentred ? v_sub(center, s->origin) : center;
        p.r = radius;
        sph4_lane_set((sph4_block *)(void *)&s->pool[q->at >> 2], (int)(q->at & 3u), &p, (uint32_t)i);
        if (s->sphere_stage) s->sphere_stage[i] = p;
    }
    s->committed = 2;
    return RT_OK;
}

rt_status rt_scene_update_mesh(rt_scene *s, int32_t object, const float *positions, uint32_t vertex_count)
{
    rt_status e = check_updatable(s, "update_mesh");
    prim_mesh *m;
    int32_t i;
    uint32_t v;
    if (e) return e;
    if ((i = find_object(s, RT_KIND_MESH, object)) < 0)
        return rti_scene_fail(s, RT_ERR_BAD_ID, "update_mesh: object %d is not a mesh of this scene", (int)object);
    m = &s->meshes[i];
    if (!positions) return rti_scene_fail(s, RT_ERR_INVALID_ARG, "update_mesh: positions is NULL");
    if (vertex_count != m->vertex_count)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "update_mesh: mesh %d has %u vertices, got %u", (int)object,
                          (unsigned)m->vertex_count, (unsigned)vertex_count);
    for (v = 0; v < 3 * m->vertex_count; v++)
        if (!isfinite(positions[v]))
            return rti_scene_fail(s, RT_ERR_INVALID_ARG, "update_mesh: vertex %u is not finite", (unsigned)(v / 3));
    for (v = 0; v < m->vertex_count; v++) {
        rt_vec3 p = v3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
        s->mesh_vertices[m->first_vertex + v] = s->recentred ? v_sub(p, s->origin) : p;
    }
    s->committed = 2;
    return RT_OK;
}

rt_status rt_scene_refit(rt_scene *s)
{
    rt_status e = check_updatable(s, "refit");
    if (e) return e;
    if (s->committed == 2) rti_bvh_refit(s);
    s->committed = 1;
    return RT_OK;
}
