/* hit.c -- from the kernels' compact hit record to the full rt_hit:
 * point, normals facing the incoming ray, ids.  Done once per hit kept,
 * never per test. */
#include "scene_layout.h"

int32_t ref_material(const rt_scene *s, uint32_t ref)
{
    uint32_t i = REF_INDEX(ref);
    switch (REF_KIND(ref)) {
    case RT_KIND_SPHERE: return s->spheres[i].material;
    case RT_KIND_PLANE: return s->planes[i].material;
    case RT_KIND_TRIANGLE: return s->triangles[i].material;
    case RT_KIND_POLYGON: return s->polygons[i].material;
    case RT_KIND_MESH: return s->meshes[i].material;   /* per triangle: mesh_material */
    default: return s->cones[i].material;
    }
}

/* (1 - u - v) a + u b + v c, in this order of operations (the shading of
 * triangles and star wedges depends on the bits). */
static rt_vec3 blend3(rt_vec3 a, rt_vec3 b, rt_vec3 c, float u, float v)
{
    return v_add(v_scale(a, 1.0f - u - v), v_add(v_scale(b, u), v_scale(c, v)));
}

void hit_complete(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out)
{
    uint32_t i = REF_INDEX(h->ref);
    rt_vec3 p = v_madd(r->o, r->d, h->t), ng, ns;
    int32_t object, material;
    int smooth = 0;             /* ns differs from ng: only interpolated normals */
    out->primitive = 0;
    out->u = out->v = 0;
    out->tex_u = out->tex_v = 0;
    out->has_tex = 0;
    switch (REF_KIND(h->ref)) {
    case RT_KIND_SPHERE: {
        const prim_sphere *sp = &s->spheres[i];
        ng = sphere_normal(sp, p);
        /* o + t d carries the error of t, which grows with the ray's
         * length; back on the surface the point's error is a few ULPs of
         * its own coordinates, which is what offset.c assumes (pbrt
         * reprojects sphere hits the same way). */
        p = v_madd(sp->c, ng, sp->r);
        object = sp->object; material = sp->material;
        break;
    }
    case RT_KIND_PLANE: {
        const prim_plane *pl = &s->planes[i];
        ng = pl->n;
        p = v_madd(p, ng, pl->d - v_dot(ng, p));   /* onto the plane, as above */
        object = pl->object; material = pl->material;
        break;
    }
    case RT_KIND_TRIANGLE: {
        const prim_triangle *t = &s->triangles[i];
        /* The point from barycentrics lies on the triangle's plane, which
         * keeps the offset origin on the right side. */
        p = blend3(t->v0, t->v1, t->v2, h->u, h->v);
        ng = t->ng;
        if (t->normals >= 0) {
            const rt_vec3 *n = &s->normals[3 * (size_t)t->normals];
            ns = v_norm(blend3(n[0], n[1], n[2], h->u, h->v));
            smooth = 1;
        }
        object = t->object; material = t->material;
        out->u = h->u; out->v = h->v;
        break;
    }
    case RT_KIND_MESH: {
        /* The same arithmetic as a triangle added alone (above), with the
         * normal triangle_geom_normal would have stored: the same bits. */
        const prim_mesh *m = &s->meshes[i];
        const uint32_t *ix = s->mesh_indices + 3 * ((size_t)m->first_tri + h->part);
        prim_triangle t;
        t.v0 = s->mesh_vertices[ix[0]]; t.v1 = s->mesh_vertices[ix[1]]; t.v2 = s->mesh_vertices[ix[2]];
        p = blend3(t.v0, t.v1, t.v2, h->u, h->v);
        ng = triangle_geom_normal(&t);
        if (m->normals >= 0) {
            const rt_vec3 *n = s->mesh_normals + (uint32_t)m->normals;   /* by mesh-local vertex */
            ns = v_norm(blend3(n[ix[0] - m->first_vertex], n[ix[1] - m->first_vertex], n[ix[2] - m->first_vertex],
                               h->u, h->v));
            smooth = 1;
        }
        if (m->uvs >= 0) {
            const float *uv = s->mesh_uvs + 2 * (size_t)(uint32_t)m->uvs;
            size_t a = 2 * (size_t)(ix[0] - m->first_vertex), b = 2 * (size_t)(ix[1] - m->first_vertex),
                   c = 2 * (size_t)(ix[2] - m->first_vertex);
            float w = 1.0f - h->u - h->v;
            out->tex_u = w * uv[a] + (h->u * uv[b] + h->v * uv[c]);
            out->tex_v = w * uv[a + 1] + (h->u * uv[b + 1] + h->v * uv[c + 1]);
            out->has_tex = 1;
        }
        object = m->object; material = mesh_material(s, m, h->part);
        out->primitive = (int32_t)h->part;
        out->u = h->u; out->v = h->v;
        break;
    }
    case RT_KIND_POLYGON: {
        const prim_polygon *q = &s->polygons[i];
        if (polygon_is_star(q)) {
            /* The wedge's point and normal, exactly as its fan triangle
             * gave them: a star shades bit for bit like the fan. */
            const rt_vec3 *v = s->polygon_vertices + q->first;
            p = blend3(v[0], v[1 + h->part], v[1 + (h->part + 1 == q->count ? 0 : h->part + 1)], h->u, h->v);
            ng = v[1 + q->count + h->part];        /* the wedge's triangle_geom_normal, kept at add */
            out->primitive = (int32_t)h->part;
            out->u = h->u; out->v = h->v;
        } else {
            ng = q->n;
            p = v_madd(p, ng, q->d - v_dot(ng, p));
        }
        object = q->object; material = q->material;
        break;
    }
    default: {
        /* radially back onto the cone's surface at the same height */
        const prim_cone *c = &s->cones[i];
        rt_vec3 w = v_sub(p, c->base), q;
        float a = v_dot(w, c->axis), lq;
        q = v_madd(w, c->axis, -a);
        lq = v_len(q);
        if (lq > 0) p = v_add(v_madd(c->base, c->axis, a), v_scale(q, (c->r0 + (c->r1 - c->r0) * a / c->height) / lq));
        ng = cone_normal(c, p);
        object = c->object; material = c->material;
        break;
    }
    }
    /* A normal that vanished or blew up in float faces the ray instead: a
     * sphere hit from ~1e8 radii away lands on its centre, geometry under
     * ~1e-19 underflows |n|^2, barycentrics of a near-degenerate smooth
     * triangle overflow the interpolated normal (all found by
     * tools/fuzz/fuzz_api).  Unit normals pass both tests. */
    if (!(v_dot(ng, ng) > 0.25f && v_dot(ng, ng) < 4.0f)) ng = v_norm(v_neg(r->d));
    out->t = h->t;
    out->point = p;
    out->inside = v_dot(ng, r->d) > 0;
    if (out->inside) ng = v_neg(ng);
    if (smooth) {
        if (!(v_dot(ns, ns) > 0.25f && v_dot(ns, ns) < 4.0f)) ns = ng;
        /* Interpolated normals may lean past the horizon; flip them to the
         * side of the geometric normal so shading stays on the lit side. */
        else if (v_dot(ns, ng) < 0) ns = v_neg(ns);
    } else ns = ng;     /* what the flip above gives a flat normal: the same bits */
    out->geom_normal = ng;
    out->normal = ns;
    out->object = object;
    out->material = material;
    out->kind = REF_KIND(h->ref);
}
