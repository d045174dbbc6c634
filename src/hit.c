/* hit.c -- from the kernels' compact hit record to the full rt_hit:
 * point, normals facing the incoming ray, ids.  Done once per hit kept,
 * never per test.  The point, normals and material come from the kind's
 * own file (kind_surface); what is the same for every kind is here. */
#include <string.h>
#include "kind.h"

/* What is the same for every kind, from the kind's surface o. */
static FORCE_INLINE void complete(const ray_ctx *r, const hit_rec *h, const hit_surface *o, int32_t object,
                                  rt_hit *out)
{
    rt_vec3 ng = o->ng, ns = o->ns;
    /* A normal that vanished or blew up in float faces the ray instead: a
     * sphere hit from ~1e8 radii away lands on its centre, geometry under
     * ~1e-19 underflows |n|^2, barycentrics of a near-degenerate smooth
     * triangle overflow the interpolated normal (all found by
     * tools/fuzz/fuzz_api).  Unit normals pass both tests. */
    if (!(v_dot(ng, ng) > 0.25f && v_dot(ng, ng) < 4.0f)) ng = v_norm(v_neg(r->d));
    out->t = h->t;
    out->point = o->p;
    out->inside = v_dot(ng, r->d) > 0;
    if (out->inside) ng = v_neg(ng);
    if (o->smooth) {
        if (!(v_dot(ns, ns) > 0.25f && v_dot(ns, ns) < 4.0f)) ns = ng;
        /* Interpolated normals may lean past the horizon; flip them to the
         * side of the geometric normal so shading stays on the lit side. */
        else if (v_dot(ns, ng) < 0) ns = v_neg(ns);
    } else ns = ng;     /* what the flip above gives a flat normal: the same bits */
    out->geom_normal = ng;
    out->normal = ns;
    out->object = object;
    out->material = o->material;
    out->kind = REF_KIND(h->ref) == REF_KIND_INSTANCE ? RT_KIND_MESH : REF_KIND(h->ref);
    out->primitive = o->primitive;
    out->u = o->u; out->v = o->v;
    out->tex_u = o->tex_u; out->tex_v = o->tex_v;
    out->has_tex = o->has_tex;
}

void rti_hit_complete(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out)
{
    hit_surface o;
    memset(&o, 0, sizeof o);
    o.p = v_madd(r->o, r->d, h->t);
    kind_surface(s, h, &o);
    complete(r, h, &o, kind_object(s, h->ref), out);
}

/* A hit on a mesh itself (REF_KIND_MESH: the one-mesh scene's queries):
 * the same fields, bit for bit, without the switches over kinds (the
 * mesh's surface sets the point and the material itself), and
 * rt_hit.mesh. */
void rti_hit_complete_mesh(const rt_scene *s, const ray_ctx *r, const hit_rec *h, rt_hit *out)
{
    hit_surface o;
    const prim_mesh *m = &s->meshes[REF_INDEX(h->ref)];
    memset(&o, 0, sizeof o);
    rti_mesh_surface(s, m, h, &o);
    complete(r, h, &o, m->object, out);
    out->mesh = m->object;
}

/* rt_hit.mesh, for the queries only (shading never reads it, so a render
 * pays nothing for it). */
int32_t rti_hit_mesh(const rt_scene *s, const hit_rec *h)
{
    if (REF_KIND(h->ref) != RT_KIND_MESH && REF_KIND(h->ref) != REF_KIND_INSTANCE) return -1;
    return hit_mesh(s, h)->object;
}
