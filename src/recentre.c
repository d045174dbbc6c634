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
#if CONFIG_SSE2
#include <emmintrin.h>
#endif

/* The box of the spheres, triangles and mesh vertices, the bulk of a big
 * scene: in chunk tasks (min and max, the same in any order), the
 * triangles and vertices in float (their min and max are the floats'
 * own, exactly as in double), a sphere's c -+ r in double as below. */
#define BOX_CHUNK 65536u
#define BOX_CHUNKS 64u
typedef struct {
    const rt_scene *s;
    uint32_t n, chunks;
    double lo[BOX_CHUNKS][3], hi[BOX_CHUNKS][3];
} box_job;

static void box_task(void *ctx, int32_t c)
{
    box_job *j = ctx;
    const rt_scene *s = j->s;
    uint32_t i = (uint32_t)((uint64_t)j->n * (uint32_t)c / j->chunks);
    uint32_t e = (uint32_t)((uint64_t)j->n * ((uint32_t)c + 1) / j->chunks), ns = s->used.spheres;
    uint32_t nt = s->used.triangles;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    float flo[3] = {INFINITY, INFINITY, INFINITY}, fhi[3] = {-INFINITY, -INFINITY, -INFINITY};
    int a;
#define FGROW(v)                                   \
    do {                                           \
        if ((v).x < flo[0]) flo[0] = (v).x;        \
        if ((v).x > fhi[0]) fhi[0] = (v).x;        \
        if ((v).y < flo[1]) flo[1] = (v).y;        \
        if ((v).y > fhi[1]) fhi[1] = (v).y;        \
        if ((v).z < flo[2]) flo[2] = (v).z;        \
        if ((v).z > fhi[2]) fhi[2] = (v).z;        \
    } while (0)
    for (; i < e && i < ns; i++) {   /* before the build: the spheres as added */
        const prim_sphere *p = &s->sphere_stage[i];
        double q[3], r = p->r;
        q[0] = p->c.x; q[1] = p->c.y; q[2] = p->c.z;
        for (a = 0; a < 3; a++) {
            if (q[a] - r < lo[a]) lo[a] = q[a] - r;
            if (q[a] + r > hi[a]) hi[a] = q[a] + r;
        }
    }
#if CONFIG_SSE2
    {
        /* Four floats from each vertex on: x, y, z and one lane unused. */
        __m128 mlo = _mm_set1_ps(INFINITY), mhi = _mm_set1_ps(-INFINITY);
        float l4[4], h4[4];
        for (; i < e && i < ns + nt; i++) {
            const prim_triangle *t = &s->triangle_stage[i - ns];
            __m128 p = _mm_loadu_ps(&t->v0.x), q = _mm_loadu_ps(&t->v1.x), r = _mm_loadu_ps(&t->v2.x);
            mlo = _mm_min_ps(mlo, _mm_min_ps(p, _mm_min_ps(q, r)));
            mhi = _mm_max_ps(mhi, _mm_max_ps(p, _mm_max_ps(q, r)));
        }
        _mm_storeu_ps(l4, mlo);
        _mm_storeu_ps(h4, mhi);
        for (a = 0; a < 3; a++) { flo[a] = l4[a]; fhi[a] = h4[a]; }
    }
#else
    for (; i < e && i < ns + nt; i++) {
        const prim_triangle *t = &s->triangle_stage[i - ns];
        FGROW(t->v0);
        FGROW(t->v1);
        FGROW(t->v2);
    }
#endif
    for (; i < e; i++) FGROW(s->mesh_vertices[i - ns - nt]);
#undef FGROW
    for (a = 0; a < 3; a++) {
        j->lo[c][a] = lo[a] < flo[a] ? lo[a] : flo[a];
        j->hi[c][a] = hi[a] > fhi[a] ? hi[a] : fhi[a];
    }
}

/* Per axis: the shift, or 0 where the box centre is within 4 P of 0. */
static int choose_shift(const rt_scene *s, const sah_runner *run, double shift[3])
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, e = 0, step;
    uint32_t i, k;
    int a, any = 0;
    box_job job;
#define GROW(x, y, z, r)                                                                         \
    do {                                                                                         \
        double q_[3];                                                                            \
        q_[0] = (x); q_[1] = (y); q_[2] = (z);                                                   \
        for (a = 0; a < 3; a++) {                                                                \
            if (q_[a] - (r) < lo[a]) lo[a] = q_[a] - (r);                                        \
            if (q_[a] + (r) > hi[a]) hi[a] = q_[a] + (r);                                        \
        }                                                                                        \
    } while (0)
    job.s = s;
    job.n = s->used.spheres + s->used.triangles + s->used.mesh_vertices;
    job.chunks = job.n / BOX_CHUNK + 1;
    if (job.chunks > BOX_CHUNKS) job.chunks = BOX_CHUNKS;
    rti_sah_run(run, box_task, &job, (int32_t)job.chunks);
    for (k = 0; k < job.chunks; k++)
        for (a = 0; a < 3; a++) {
            if (job.lo[k][a] < lo[a]) lo[a] = job.lo[k][a];
            if (job.hi[k][a] > hi[a]) hi[a] = job.hi[k][a];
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

void rti_scene_recentre(rt_scene *s, const sah_runner *run)
{
    double sh[3];
    rt_vec3 o;
    uint32_t i, k;
    /* Chosen once, at the first commit that applies one: later updates
     * (update.c) arrive in world coordinates and are moved by origin. */
    if (s->recentred || !choose_shift(s, run, sh)) return;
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
