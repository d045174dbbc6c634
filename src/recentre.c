/* recentre.c -- a scene far from the origin is moved next to it at commit,
 * so that everything computed per ray (hit points, offsets, shading
 * normals, light vectors) is computed in coordinates as small as the
 * scene itself and keeps the bits the scene's own floats hold.
 *
 * Moved by 1e3, a unit scene's float coordinates still hold its shape to
 * 2^-14 of 1e3 (6e-5 of its size), but a hit point computed there is off
 * by ULPs of 1e3, and an offset ray origin, a light vector or a sphere
 * normal made from it carries that error into the image
 * (docs/stability.md, case 7).  Renderers answer with camera-relative or
 * scene-centred coordinates; here the scene is centred, once, at commit:
 *
 *  - The shift s is chosen per axis as a multiple of P, the power of two
 *    at or above the scene's extent E (the bounding box of everything
 *    but planes), nearest the box's centre, and only where |s| >= 4 P;
 *    other axes stay.  Then every coordinate x of the box lies within
 *    [s - P, s + P], inside [s / 2, 2 s], where x - s is exact (Sterbenz):
 *    the geometry is moved without a single rounding, and it is the very
 *    float geometry the scene would have had at s = 0.  Scenes within 4
 *    extents of the origin (all the SPD's) are not touched at all.
 *  - What commit derives from coordinates is derived again from the moved
 *    ones, as the adds would have: a star's centre, wedge normals, plane
 *    and tolerances (star.c); a plane's offset, in double.  Triangles'
 *    normals come from vertex differences, which the shift leaves exact.
 *  - Mesh vertices move too (their trees are built after this);
 *    differences of vertices, so normals and degeneracy, stay exact.
 *  - Lights move with the scene; the camera's eye is moved per render
 *    (render.c), and queries move their rays in and their hit points out
 *    (query.c), so the API still speaks world coordinates.
 * Scenes with instances (instance.c) are not moved yet (see below).
 * Cost: nothing per ray; 16 bytes of struct rt_scene; the commit pass is
 * one loop over the primitives, run only when a shift applies. */
#include "scene_layout.h"

/* Per axis: the shift, or 0 where the box centre is within 4 P of 0. */
static int choose_shift(const rt_scene *s, double shift[3])
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, e = 0, step;
    uint32_t i, k;
    int a, any = 0;
#define GROW(x, y, z, r)                                                                         \
    do {                                                                                         \
        double q_[3];                                                                            \
        q_[0] = (x); q_[1] = (y); q_[2] = (z);                                                   \
        for (a = 0; a < 3; a++) {                                                                \
            if (q_[a] - (r) < lo[a]) lo[a] = q_[a] - (r);                                        \
            if (q_[a] + (r) > hi[a]) hi[a] = q_[a] + (r);                                        \
        }                                                                                        \
    } while (0)
    for (i = 0; i < s->used.spheres; i++)   /* before the build: the spheres as added */
        GROW(s->sphere_stage[i].c.x, s->sphere_stage[i].c.y, s->sphere_stage[i].c.z, s->sphere_stage[i].r);
    for (i = 0; i < s->used.triangles; i++) {
        const prim_triangle *t = &s->triangle_stage[i];
        GROW(t->v0.x, t->v0.y, t->v0.z, 0.0);
        GROW(t->v1.x, t->v1.y, t->v1.z, 0.0);
        GROW(t->v2.x, t->v2.y, t->v2.z, 0.0);
    }
    for (i = 0; i < s->used.polygons; i++) {
        const prim_polygon *p = &s->polygons[i];
        uint32_t m = p->count + (uint32_t)polygon_is_star(p);   /* a star's centre comes first */
        for (k = 0; k < m; k++) {
            rt_vec3 v = s->polygon_vertices[p->first + k];
            GROW(v.x, v.y, v.z, 0.0);
        }
    }
    for (i = 0; i < s->used.cones; i++) {
        const prim_cone *c = &s->cones[i];
        double r = c->r0 > c->r1 ? c->r0 : c->r1;
        GROW(c->base.x, c->base.y, c->base.z, r);
        GROW(c->base.x + (double)c->axis.x * c->height, c->base.y + (double)c->axis.y * c->height,
             c->base.z + (double)c->axis.z * c->height, r);
    }
    for (i = 0; i < s->used.mesh_vertices; i++)
        GROW(s->mesh_vertices[i].x, s->mesh_vertices[i].y, s->mesh_vertices[i].z, 0.0);
#undef GROW
    for (a = 0; a < 3; a++) {
        shift[a] = 0;
        if (!(hi[a] >= lo[a])) return 0;       /* nothing bounded: planes only */
        if (hi[a] - lo[a] > e) e = hi[a] - lo[a];
    }
    if (!(e > 0) || !isfinite(e)) return 0;
    step = ldexp(1.0, ilogb(e) + 1);          /* P: a power of two > e */
    for (a = 0; a < 3; a++) {
        double c = 0.5 * (lo[a] + hi[a]), m = floor(c / step + 0.5) * step;
        /* The box lies within m +- P, inside [m / 2, 2 m] once |m| >= 4 P;
         * m must be a float itself. */
        if (fabs(m) >= 4 * step && fabs(m) <= FLT_MAX && (double)(float)m == m) { shift[a] = m; any = 1; }
    }
    return any;
}

static rt_vec3 moved(rt_vec3 v, rt_vec3 s) { return v_sub(v, s); }   /* exact in the box (see above) */

/* A star's derived data, again from its moved vertices, as
 * rt_scene_add_polygon derives it; if the moved vertices were not a star
 * (rounding of the test itself), its old data, moved, stays. */
static void star_again(rt_scene *s, prim_polygon *p)
{
    rt_vec3 *pool = s->polygon_vertices + p->first, *v = pool + 1, nn, centre;
    uint32_t half, i, n = p->count;
    float len;
    nn = rti_polygon_newell(v, (int32_t)n);
    len = v_len(nn);
    if (!(len > 0) || !isfinite(len)) nn = v3(0, 0, 0);
    else nn = v_scale(nn, 1.0f / len);
    if (v_is_zero(nn) || !rti_star_setup(v, (int32_t)n, nn, &centre, &half)) {
        p->d = v_dot(p->n, v[0]);
        rti_star_tolerances(p, v, pool[0]);
        return;
    }
    p->n = nn; p->d = v_dot(nn, v[0]);
    p->axis = rti_polygon_drop_axis(nn);
    p->half = half;
    rti_star_tolerances(p, v, centre);
    pool[0] = centre;
    for (i = 0; i < n; i++) {
        prim_triangle t;
        t.v0 = centre; t.v1 = v[i]; t.v2 = v[i + 1 == n ? 0 : i + 1];
        v[n + i] = rti_triangle_geom_normal(&t);
    }
}

void rti_scene_recentre(rt_scene *s)
{
    double sh[3];
    rt_vec3 o;
    uint32_t i, k;
    /* Chosen once, at the first commit that applies one: later updates
     * (update.c) arrive in world coordinates and are moved by origin. */
    if (s->recentred || !choose_shift(s, sh)) return;
    /* Not yet with instances: their maps take mesh space (which moves with
     * the mesh's vertices) to world space, and moving both exactly needs
     * b - o + A o, which rounds.  Such a scene stays where it is. */
    if (s->used.instances) return;
    o = v3((float)sh[0], (float)sh[1], (float)sh[2]);
    for (i = 0; i < s->used.spheres; i++) s->sphere_stage[i].c = moved(s->sphere_stage[i].c, o);
    for (i = 0; i < s->used.triangles; i++) {
        prim_triangle *t = &s->triangle_stage[i];
        t->v0 = moved(t->v0, o); t->v1 = moved(t->v1, o); t->v2 = moved(t->v2, o);
    }
    for (i = 0; i < s->used.polygons; i++) {
        prim_polygon *p = &s->polygons[i];
        int star = polygon_is_star(p);
        for (k = 0; k < p->count + (uint32_t)star; k++)
            s->polygon_vertices[p->first + k] = moved(s->polygon_vertices[p->first + k], o);
        if (star) star_again(s, p);
        else p->d = v_dot(p->n, s->polygon_vertices[p->first]);
    }
    for (i = 0; i < s->used.cones; i++) s->cones[i].base = moved(s->cones[i].base, o);
    /* Meshes: their vertices; trees and boxes are built after this. */
    for (i = 0; i < s->used.mesh_vertices; i++) s->mesh_vertices[i] = moved(s->mesh_vertices[i], o);
    for (i = 0; i < s->used.planes; i++)
        s->planes[i].d = (float)((double)s->planes[i].d - ((double)s->planes[i].n.x * sh[0] +
                                                           (double)s->planes[i].n.y * sh[1] +
                                                           (double)s->planes[i].n.z * sh[2]));
    for (i = 0; i < s->used.lights; i++)
        if (s->lights[i].kind != RT_LIGHT_DIRECTIONAL) s->lights[i].position = moved(s->lights[i].position, o);
    s->origin = o;
    s->recentred = 1;
}
