/* mesh.c -- rt_scene_add_mesh: an indexed triangle mesh copied into the
 * block (each vertex once), validated whole before anything is written so
 * a failed add changes nothing.  Its tree is built at commit
 * (mesh_build.c). */
#include <string.h>
#include "scene_layout.h"

static int finite_n(const float *a, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(a[i])) return 0;
    return 1;
}

static rt_vec3 load3(const float *p) { return v3(p[0], p[1], p[2]); }

/* The test rt_scene_add_triangle rejects with RT_ERR_DEGENERATE, so a
 * mesh keeps exactly the triangles that could be added one by one. */
static int zero_area(rt_vec3 a, rt_vec3 b, rt_vec3 c)
{
    return v_len(v_cross(v_sub(b, a), v_sub(c, a))) == 0;
}

int32_t rt_scene_add_mesh(rt_scene *s, const float *positions, uint32_t nv, const float *normals,
                          const float *uvs, const uint32_t *indices, uint32_t nt, int32_t material,
                          const int32_t *materials, uint32_t *degenerate)
{
    prim_mesh *m;
    uint32_t i, bad = 0, k;
    rt_status st = rti_scene_can_add(s, "mesh");
    if (st) return st;
    if (!positions || !indices || nv == 0 || nt == 0)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "mesh: needs positions and indices (%u vertices, %u triangles)",
                          (unsigned)nv, (unsigned)nt);
    if (nt > REF_INDEX_MASK)
        return rti_scene_fail(s, RT_ERR_RANGE, "mesh: %u triangles, at most %u per mesh", (unsigned)nt,
                          (unsigned)REF_INDEX_MASK);
    if (materials) {
        for (i = 0; i < nt; i++)
            if (materials[i] < 0 || (uint32_t)materials[i] >= s->used.materials)
                return rti_scene_fail(s, RT_ERR_BAD_ID, "mesh: triangle %u: material %d does not exist (%u materials)",
                                  (unsigned)i, (int)materials[i], (unsigned)s->used.materials);
    } else if ((st = rti_scene_check_material(s, material, "mesh")))
        return st;
    if (!finite_n(positions, 3 * (size_t)nv)) {
        for (i = 0; i < nv && finite_n(positions + 3 * (size_t)i, 3); i++) {}
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "mesh: vertex %u is not finite", (unsigned)i);
    }
    if (normals)
        for (i = 0; i < nv; i++) {
            rt_vec3 n = load3(normals + 3 * (size_t)i);
            float l = v_len(n);
            if (!v_finite(n) || !(l > 0) || !isfinite(l))
                return rti_scene_fail(s, RT_ERR_INVALID_ARG, "mesh: normal %u must be finite and non-zero", (unsigned)i);
        }
    if (uvs && !finite_n(uvs, 2 * (size_t)nv)) {
        for (i = 0; i < nv && finite_n(uvs + 2 * (size_t)i, 2); i++) {}
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "mesh: texture coordinate %u is not finite", (unsigned)i);
    }
    for (i = 0; i < nt; i++) {
        const uint32_t *t = indices + 3 * (size_t)i;
        for (k = 0; k < 3; k++)
            if (t[k] >= nv)
                return rti_scene_fail(s, RT_ERR_INVALID_ARG, "mesh: triangle %u: index %u is out of range (%u vertices)",
                                  (unsigned)i, (unsigned)t[k], (unsigned)nv);
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
            zero_area(load3(positions + 3 * (size_t)t[0]), load3(positions + 3 * (size_t)t[1]),
                      load3(positions + 3 * (size_t)t[2])))
            bad++;
    }
    if (s->used.meshes >= s->cap.meshes) return rti_scene_full(s, "mesh", "meshes", s->cap.meshes);
    if (s->cap.mesh_vertices - s->used.mesh_vertices < nv)
        return rti_scene_full(s, "mesh", "mesh vertices", s->cap.mesh_vertices);
    if (s->cap.mesh_triangles - s->used.mesh_triangles < nt)
        return rti_scene_full(s, "mesh", "mesh triangles", s->cap.mesh_triangles);
    if (normals && s->cap.mesh_normals - s->used.mesh_normals < nv)
        return rti_scene_full(s, "mesh", "mesh normals", s->cap.mesh_normals);
    if (uvs && s->cap.mesh_uvs - s->used.mesh_uvs < nv)
        return rti_scene_full(s, "mesh", "mesh uvs", s->cap.mesh_uvs);
    if (materials && s->cap.mesh_materials - s->used.mesh_materials < nt)
        return rti_scene_full(s, "mesh", "mesh materials", s->cap.mesh_materials);

    /* Everything checked: from here on nothing fails. */
    m = &s->meshes[s->used.meshes];
    memset(m, 0, sizeof *m);
    m->first_vertex = s->used.mesh_vertices;
    m->vertex_count = nv;
    m->first_tri = s->used.mesh_triangles;
    m->tri_count = nt;
    m->valid = nt - bad;
    m->material = materials ? materials[0] : material;
    m->object = s->objects;
    m->normals = m->uvs = m->materials = -1;
    for (i = 0; i < nv; i++) s->mesh_vertices[m->first_vertex + i] = load3(positions + 3 * (size_t)i);
    for (i = 0; i < 3 * nt; i++) s->mesh_indices[3 * (size_t)m->first_tri + i] = m->first_vertex + indices[i];
    if (normals) {
        /* Unit at add, as rt_scene_add_triangle stores them: a hit then
         * shades bit for bit like the same triangle added alone. */
        m->normals = (int32_t)s->used.mesh_normals;
        for (i = 0; i < nv; i++) s->mesh_normals[(uint32_t)m->normals + i] = v_norm(load3(normals + 3 * (size_t)i));
        s->used.mesh_normals += nv;
    }
    if (uvs) {
        m->uvs = (int32_t)s->used.mesh_uvs;
        memcpy(s->mesh_uvs + 2 * (size_t)m->uvs, uvs, 2 * (size_t)nv * sizeof *uvs);
        s->used.mesh_uvs += nv;
    }
    if (materials) {
        m->materials = (int32_t)s->used.mesh_materials;
        memcpy(s->mesh_materials + m->materials, materials, (size_t)nt * sizeof *materials);
        s->used.mesh_materials += nt;
    }
    s->used.mesh_vertices += nv;
    s->used.mesh_triangles += nt;
    s->used.meshes++;
    if (degenerate) *degenerate = bad;
    return s->objects++;
}
