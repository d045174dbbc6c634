/* mesh_geom.c -- a mesh's triangles as data: their vertices, material,
 * whether the tree holds them, and the surface at a hit.  Below the
 * acceleration layer (mesh_build.c, mesh_traverse.c and hit.c use it);
 * the add itself is API (mesh.c). */
#include "kind.h"

/* The test rt_scene_add_triangle rejects with RT_ERR_DEGENERATE, so a
 * mesh keeps exactly the triangles that could be added one by one. */
static int zero_area(rt_vec3 a, rt_vec3 b, rt_vec3 c)
{
    return v_len(v_cross(v_sub(b, a), v_sub(c, a))) == 0;
}

void rti_mesh_triangle(const rt_scene *s, const prim_mesh *m, uint32_t t, rt_vec3 v[3])
{
    const uint32_t *ix = s->mesh_indices + 3 * ((size_t)m->first_tri + t);
    v[0] = s->mesh_vertices[ix[0]];
    v[1] = s->mesh_vertices[ix[1]];
    v[2] = s->mesh_vertices[ix[2]];
}

int32_t rti_mesh_material(const rt_scene *s, const prim_mesh *m, uint32_t t)
{
    return m->materials < 0 ? m->material : s->mesh_materials[(uint32_t)m->materials + t];
}

/* 1 if mesh-local triangle t is in the tree: the test of the add. */
int rti_mesh_triangle_valid(const rt_scene *s, const prim_mesh *m, uint32_t t)
{
    const uint32_t *ix = s->mesh_indices + 3 * ((size_t)m->first_tri + t);
    rt_vec3 v[3];
    if (ix[0] == ix[1] || ix[1] == ix[2] || ix[0] == ix[2]) return 0;
    rti_mesh_triangle(s, m, t, v);
    return !zero_area(v[0], v[1], v[2]);
}

/* The box of the mesh's vertices (before commit too), or of an instance
 * of it in world space (the corners mapped, padded). */
void rti_mesh_vertex_bounds(const rt_scene *s, const prim_mesh *m, const prim_instance *in, bvh_box *b)
{
    uint32_t i;
    int a, c;
    bvh_box v;
    v.lo[0] = v.lo[1] = v.lo[2] = INFINITY;
    v.hi[0] = v.hi[1] = v.hi[2] = -INFINITY;
    for (i = 0; i < m->vertex_count; i++) {
        rt_vec3 p = s->mesh_vertices[m->first_vertex + i];
        float q[3];
        q[0] = p.x; q[1] = p.y; q[2] = p.z;
        for (a = 0; a < 3; a++) {
            if (q[a] < v.lo[a]) v.lo[a] = q[a];
            if (q[a] > v.hi[a]) v.hi[a] = q[a];
        }
    }
    if (!in) { *b = v; return; }
    b->lo[0] = b->lo[1] = b->lo[2] = INFINITY;
    b->hi[0] = b->hi[1] = b->hi[2] = -INFINITY;
    for (c = 0; c < 8; c++) {
        rt_vec3 p = xf_point(in->xf, v3(c & 1 ? v.hi[0] : v.lo[0], c & 2 ? v.hi[1] : v.lo[1], c & 4 ? v.hi[2] : v.lo[2]));
        float q[3];
        q[0] = p.x; q[1] = p.y; q[2] = p.z;
        for (a = 0; a < 3; a++) {
            if (q[a] < b->lo[a]) b->lo[a] = q[a];
            if (q[a] > b->hi[a]) b->hi[a] = q[a];
        }
    }
    box_pad(b);
}

/* The same arithmetic as a triangle added alone (rti_triangle_surface), with
 * the normal rti_triangle_geom_normal would have stored: the same bits.  h->part
 * is the lane of the mesh's blocks (mesh_traverse.c): the block the test
 * just read holds the vertices and the triangle's index, still in cache.
 * Through an instance (in not NULL) the vertices are first mapped to
 * world space with xf_point, so the point and normals are those of the
 * same triangle baked into world space: on its plane, as offset.c wants,
 * whatever the map; vertex normals go by the inverse transpose, each
 * normalised, as a baked copy's would be. */
static void surface(const rt_scene *s, const prim_mesh *m, const prim_instance *in, const hit_rec *h, hit_surface *o)
{
    const tri4_block *b = mesh_lane_block(s->mesh_heap, m, h->part);
    int l = (int)(h->part % 4);
    uint32_t tri = b->tri[l];
    const uint32_t *ix = s->mesh_indices + 3 * ((size_t)m->first_tri + tri);
    prim_triangle t;
    t.v0 = v3(b->v[0][l], b->v[1][l], b->v[2][l]);
    t.v1 = v3(b->v[3][l], b->v[4][l], b->v[5][l]);
    t.v2 = v3(b->v[6][l], b->v[7][l], b->v[8][l]);
    if (in) { t.v0 = xf_point(in->xf, t.v0); t.v1 = xf_point(in->xf, t.v1); t.v2 = xf_point(in->xf, t.v2); }
    o->p = blend3(t.v0, t.v1, t.v2, h->u, h->v);
    o->ng = rti_triangle_geom_normal(&t);
    if (m->normals >= 0) {
        const rt_vec3 *n = s->mesh_normals + (uint32_t)m->normals;   /* by mesh-local vertex */
        rt_vec3 n0 = n[ix[0] - m->first_vertex], n1 = n[ix[1] - m->first_vertex], n2 = n[ix[2] - m->first_vertex];
        if (in) {
            n0 = v_norm(xf_normal(in->inv, n0));
            n1 = v_norm(xf_normal(in->inv, n1));
            n2 = v_norm(xf_normal(in->inv, n2));
        }
        o->ns = v_norm(blend3(n0, n1, n2, h->u, h->v));
        o->smooth = 1;
    }
    if (m->uvs >= 0) {
        const float *uv = s->mesh_uvs + 2 * (size_t)(uint32_t)m->uvs;
        size_t ua = 2 * (size_t)(ix[0] - m->first_vertex), ub = 2 * (size_t)(ix[1] - m->first_vertex),
               uc = 2 * (size_t)(ix[2] - m->first_vertex);
        float w = 1.0f - h->u - h->v;
        o->tex_u = w * uv[ua] + (h->u * uv[ub] + h->v * uv[uc]);
        o->tex_v = w * uv[ua + 1] + (h->u * uv[ub + 1] + h->v * uv[uc + 1]);
        o->has_tex = 1;
    }
    o->material = in && in->material >= 0 ? in->material : rti_mesh_material(s, m, tri);
    o->primitive = (int32_t)tri;
    o->u = h->u; o->v = h->v;
}

void rti_mesh_surface(const rt_scene *s, const prim_mesh *m, const hit_rec *h, hit_surface *o)
{
    surface(s, m, NULL, h, o);
}

void rti_instance_surface(const rt_scene *s, const prim_instance *in, const hit_rec *h, hit_surface *o)
{
    surface(s, &s->meshes[in->mesh & INSTANCE_GROUP ? h->member : in->mesh], in, h, o);
}

/* The world box of each instance (at commit and refit, after the
 * meshes' trees): its mesh's box corners mapped (in
 * double, rounded outwards by box_pad) so that every world ray whose
 * mesh-space copy meets a triangle passes the box too. */
void rti_instance_bounds_all(rt_scene *s)
{
    uint32_t i;
    for (i = 0; i < s->used.instances; i++) {
        prim_instance *p = &s->instances[i];
        const bvh_box *mb = instance_local_box(s, p);   /* of its mesh, or its group's members */
        int c, a;
        for (a = 0; a < 3; a++) { p->box.lo[a] = INFINITY; p->box.hi[a] = -INFINITY; }
        if (!instance_valid(s, p)) continue;
        for (c = 0; c < 8; c++) {
            double q[3] = {c & 1 ? mb->hi[0] : mb->lo[0], c & 2 ? mb->hi[1] : mb->lo[1], c & 4 ? mb->hi[2] : mb->lo[2]};
            for (a = 0; a < 3; a++) {
                double w = p->xf[4 * a] * q[0] + p->xf[4 * a + 1] * q[1] + p->xf[4 * a + 2] * q[2] + p->xf[4 * a + 3];
                if ((float)w < p->box.lo[a]) p->box.lo[a] = (float)w;
                if ((float)w > p->box.hi[a]) p->box.hi[a] = (float)w;
            }
        }
        box_pad(&p->box);
    }
}
