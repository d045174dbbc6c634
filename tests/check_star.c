/* check_star.c -- the star polygon (src/star.c: one primitive for the
 * fan of wedges (c, v_i, v_i+1) of a star-shaped polygon, its wedge found
 * by search) against the fan of triangles it replaced: every wedge given
 * to rti_triangle_intersect, the closest hit kept, as the BVH did with the
 * fan.  Random star-shaped polygons (gears, spiky stars, convex ones) in
 * random and axis-aligned planes, rays aimed at random points, vertices,
 * spokes, rim edges and the centre, from near and far, steep and grazing,
 * with interval ends at the hit: hit or miss and t must be exactly the
 * fan's.  A second reference, the winding number in double, checks the
 * points clearly inside or outside.  Then cracks: a closed prism (star top
 * and bottom, triangle sides sharing the rim edges) must stop every ray
 * from inside, and a ring of triangles sharing the rim edges in the
 * star's plane every ray through the shared edges.  Internal API, so
 * static library only. */
#include "check_util.h"
#include "internal.h"

#define MAXN 320

static uint32_t seed = 20240611u;
static double urand(void) { return test_urand(&seed); }
static double urange(double lo, double hi) { return lo + (hi - lo) * urand(); }

/* A polygon in 2D and the plane it is placed in: c + x e0 + y e1. */
typedef struct {
    int n;
    double x[MAXN], y[MAXN];
    double c[3], e0[3], e1[3], nrm[3];
} poly2;

static void unit(double *a)
{
    double l = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    a[0] /= l; a[1] /= l; a[2] /= l;
}

/* A random plane, or (axis >= 0) one perpendicular to that axis, like
 * SPD's gear faces. */
static void plane_of(poly2 *p, int axis)
{
    double h[3] = {0, 0, 1}, d;
    int i;
    for (i = 0; i < 3; i++) { p->nrm[i] = axis < 0 ? urange(-1, 1) : i == axis; p->c[i] = urange(-3, 3); }
    if (axis < 0 && fabs(p->nrm[0]) + fabs(p->nrm[1]) + fabs(p->nrm[2]) < 0.1) p->nrm[2] = 1;
    unit(p->nrm);
    if (fabs(p->nrm[2]) > 0.9) { h[0] = 1; h[2] = 0; }
    d = h[0] * p->nrm[0] + h[1] * p->nrm[1] + h[2] * p->nrm[2];
    for (i = 0; i < 3; i++) p->e0[i] = h[i] - d * p->nrm[i];
    unit(p->e0);
    p->e1[0] = p->nrm[1] * p->e0[2] - p->nrm[2] * p->e0[1];
    p->e1[1] = p->nrm[2] * p->e0[0] - p->nrm[0] * p->e0[2];
    p->e1[2] = p->nrm[0] * p->e0[1] - p->nrm[1] * p->e0[0];
}

/* Star-shaped round the origin: kinds 0 random radii, 1 a gear (teeth of
 * two radii, SPD's shape), 2 spikes (radii 1 and rmin alternating), 3
 * convex (an ellipse), 4 uneven angles (random gaps, each under 0.45 of a
 * turn). */
static void star2(poly2 *p, int kind, int n)
{
    double a[MAXN], ax = urange(0.6, 1.4), ay = urange(0.6, 1.4), rmin = urange(0.05, 0.6), turn = 0;
    int i;
    p->n = n;
    if (kind == 4) {
        double total = 0;
        for (i = 0; i < n; i++) { a[i] = urange(0.05, 1.0); total += a[i]; }
        for (i = 0; i < n; i++) { double g = a[i] / total; a[i] = turn; turn += g * 2 * PI; }
    }
    for (i = 0; i < n; i++) {
        double ang = kind == 4 ? a[i] : 2 * PI * ((double)i + (kind == 0 ? urange(0.1, 0.9) : 0)) / n, r;
        switch (kind) {
        case 0: r = urange(0.2, 1.0); break;
        case 1: r = (i / 2) % 2 ? 0.8 : 1.0; break;
        case 2: r = i % 2 ? rmin : 1.0; break;
        case 3: p->x[i] = ax * cos(ang); p->y[i] = ay * sin(ang); continue;
        default: r = urange(0.3, 1.0);
        }
        p->x[i] = r * cos(ang); p->y[i] = r * sin(ang);
    }
    if (urand() < 0.5) { /* clockwise too */
        for (i = 0; i < n / 2; i++) {
            double tx = p->x[i], ty = p->y[i];
            p->x[i] = p->x[n - 1 - i]; p->y[i] = p->y[n - 1 - i];
            p->x[n - 1 - i] = tx; p->y[n - 1 - i] = ty;
        }
    }
}

static rt_vec3 world(const poly2 *p, double x, double y, double h)
{
    return V((float)(p->c[0] + x * p->e0[0] + y * p->e1[0] + h * p->nrm[0]),
             (float)(p->c[1] + x * p->e0[1] + y * p->e1[1] + h * p->nrm[1]),
             (float)(p->c[2] + x * p->e0[2] + y * p->e1[2] + h * p->nrm[2]));
}

static int winding(const poly2 *p, double px, double py)
{
    int i, w = 0;
    for (i = 0; i < p->n; i++) {
        int j = (i + 1) % p->n;
        double side = (p->x[j] - p->x[i]) * (py - p->y[i]) - (px - p->x[i]) * (p->y[j] - p->y[i]);
        if (p->y[i] <= py) { if (p->y[j] > py && side > 0) w++; }
        else if (p->y[j] <= py && side < 0) w--;
    }
    return w;
}

static double edge_distance(const poly2 *p, double px, double py)
{
    double best = INFINITY;
    int i;
    for (i = 0; i < p->n; i++) {
        int j = (i + 1) % p->n;
        double ex = p->x[j] - p->x[i], ey = p->y[j] - p->y[i], l2 = ex * ex + ey * ey;
        double u = ((px - p->x[i]) * ex + (py - p->y[i]) * ey) / l2, dx, dy;
        u = u < 0 ? 0 : u > 1 ? 1 : u;
        dx = p->x[i] + u * ex - px; dy = p->y[i] + u * ey - py;
        if (sqrt(dx * dx + dy * dy) < best) best = sqrt(dx * dx + dy * dy);
    }
    return best;
}

/* The scene of one polygon; NULL if the library did not make it a star. */
static rt_scene *star_scene(const poly2 *p, rt_vec3 *v)
{
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    rt_material m = test_matte(0.5f);
    int i;
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.triangles = MAXN; cap.polygons = 1; cap.polygon_vertices = STAR_POOL(MAXN);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    for (i = 0; i < p->n; i++) v[i] = world(p, p->x[i], p->y[i], 0);
    ck_assert_int_eq(rt_scene_add_polygon(s, v, p->n, 0), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    if (s->used.polygons != 1 || !polygon_is_star(&s->polygons[0])) return NULL;
    /* One primitive: no triangles; the centre, the vertices and the wedge
     * normals in the pool. */
    ck_assert_uint_eq(s->used.triangles, 0);
    ck_assert_uint_eq(s->used.polygon_vertices, STAR_POOL(p->n));
    ck_assert_int_eq(memcmp(s->polygon_vertices + 1, v, (size_t)p->n * sizeof *v), 0);
    return s;
}

/* The reference: the fan of triangles (c, v_k, v_k+1) the scene used to
 * store, each through rti_triangle_intersect, the closest kept. */
static int fan_hit(const rt_scene *s, const ray_ctx *rc, float tmin, float tmax, hit_rec *best, int *hits)
{
    const prim_polygon *q = &s->polygons[0];
    const rt_vec3 *pool = s->polygon_vertices + q->first;
    uint32_t k;
    int found = 0;
    *hits = 0;
    for (k = 0; k < q->count; k++) {
        prim_triangle t;
        hit_rec h;
        t.v0 = pool[0]; t.v1 = pool[1 + k]; t.v2 = pool[1 + (k + 1) % q->count];
        if (rti_triangle_intersect(&t, rc, tmin, tmax, &h)) {
            (*hits)++;
            h.part = k;
            *best = h; tmax = h.t; found = 1;
        }
    }
    return found;
}

static rt_vec3 lerp3(rt_vec3 a, rt_vec3 b, float u) { return v_add(a, v_scale(v_sub(b, a), u)); }

typedef struct { long rays, hits, graze, searched, mismatch, inner, occ_mismatch; } tally;

/* One ray at target point q: the star and the fan must agree exactly. */
static void one_ray(const rt_scene *s, const poly2 *p, rt_vec3 q, int aim, tally *ty)
{
    const prim_polygon *pp = &s->polygons[0];
    double d[3], cosv, dist;
    rt_vec3 dir, o;
    float tmin = 0, tmax = INFINITY;
    ray_ctx rc;
    hit_rec hs, hf;
    int k, got, want, fan_hits, mode = (int)(urand() * 10);
    /* Directions: any, steep, grazing (|cos| down to 1e-4), along an axis. */
    if (mode < 4) { for (k = 0; k < 3; k++) d[k] = urange(-1, 1); }
    else if (mode < 6) { for (k = 0; k < 3; k++) d[k] = -p->nrm[k] + urange(-0.2, 0.2); }
    else if (mode < 8) {
        double g = pow(10, urange(-4, -1)), a = urange(0, 2 * PI);
        for (k = 0; k < 3; k++) d[k] = cos(a) * p->e0[k] + sin(a) * p->e1[k] + (urand() < 0.5 ? g : -g) * p->nrm[k];
    } else { for (k = 0; k < 3; k++) d[k] = k == (int)(urand() * 3) ? (urand() < 0.5 ? 1 : -1) : 0; }
    if (fabs(d[0]) + fabs(d[1]) + fabs(d[2]) < 1e-3) d[2] = 1;
    unit(d);
    dir = V((float)d[0], (float)d[1], (float)d[2]);
    cosv = d[0] * p->nrm[0] + d[1] * p->nrm[1] + d[2] * p->nrm[2];
    dist = urand() < 0.1 ? 0 : pow(10, urange(-3, 3));
    o = V(q.x - (float)(dist * d[0]), q.y - (float)(dist * d[1]), q.z - (float)(dist * d[2]));
    /* Interval ends at the hit, a few ULPs either side, now and then. */
    if (dist > 0 && urand() < 0.15) tmax = (float)dist * (1.0f + (float)urange(-3e-7, 3e-7));
    else if (dist > 0 && urand() < 0.15) tmin = (float)dist * (1.0f + (float)urange(-3e-7, 3e-7));
    ray_ctx_init(&rc, o, dir);
    got = (polygon_is_star(pp) ? rti_star_intersect : rti_polygon_intersect)(pp, s->polygon_vertices, &rc, tmin, tmax, &hs);
    want = fan_hit(s, &rc, tmin, tmax, &hf, &fan_hits);
    ty->rays++;
    ty->hits += want;
    ty->graze += fabs(cosv) < 1e-3;
    {
        /* Rays the search decides (the rest test every wedge, like the fan,
         * by star.c's rule): most must be. */
        float far = v_maxabs(v_sub(s->polygon_vertices[pp->first], o)) * pp->graze;
        ty->searched += fabsf(v_dot(pp->n, dir) * rc.sz) >= (far > 0x1p-10f ? far : 0x1p-10f);
    }
    {
        /* The shadow-ray test must give the fan's answer too; count the rays
         * whose plane hit is deep in the inner disk (its shortcut). */
        int occ = rti_star_occludes(pp, s->polygon_vertices, &rc, tmin, tmax);
        rt_vec3 c = s->polygon_vertices[pp->first], e = v_sub(q, c);
        ty->inner += want && v_dot(e, e) < 0.25f * pp->rin * pp->rin && fabs(cosv) > 0.1;
        if (occ != want && ty->occ_mismatch++ < 5)
            fprintf(stderr, "rti_star_occludes %d vs fan %d, aim %d, cos %g, dist %g, n %u\n", occ, want, aim, cosv,
                    dist, pp->count);
    }
    if (got != want || (got && hs.t != hf.t)) {
        if (ty->mismatch++ < 5)
            fprintf(stderr, "star %d vs fan %d (%d wedges hit), t %.9g vs %.9g, aim %d, cos %g, dist %g, n %u\n", got,
                    want, fan_hits, got ? (double)hs.t : 0.0, want ? (double)hf.t : 0.0, aim, cosv, dist, pp->count);
        return;
    }
    if (got) {
        /* Its wedge, barycentrics and t are that wedge's own. */
        prim_triangle t;
        hit_rec h;
        const rt_vec3 *pool = s->polygon_vertices + pp->first;
        ck_assert_uint_lt(hs.part, pp->count);
        t.v0 = pool[0]; t.v1 = pool[1 + hs.part]; t.v2 = pool[1 + (hs.part + 1) % pp->count];
        ck_assert(rti_triangle_intersect(&t, &rc, tmin, tmax, &h));
        ck_assert(h.t == hs.t && h.u == hs.u && h.v == hs.v);
    }
}

/* Target points: random, vertices, spokes, rim edges, the centre. */
static void rays_at(const rt_scene *s, const poly2 *p, const rt_vec3 *v, int count, tally *ty)
{
    rt_vec3 c = s->polygon_vertices[s->polygons[0].first];
    int i, n = p->n;
    for (i = 0; i < count; i++) {
        int aim = i % 6, k = (int)(urand() * n), k1 = (k + 1) % n;
        rt_vec3 q;
        switch (aim) {
        case 0: {
            double x = urange(-1.5, 1.5), y = urange(-1.5, 1.5); /* in this order on every compiler */
            q = world(p, x, y, 0);
            break;
        }
        case 1: q = v[k]; break;
        case 2: q = lerp3(c, v[k], (float)urange(0, 1.3)); break;
        case 3: q = lerp3(v[k], v[k1], (float)urand()); break;
        case 4: {
            /* Off a rim edge, in the plane, by a few ULPs to 1e-5. */
            double e = pow(10, urange(-7, -5)) * (urand() < 0.5 ? 1 : -1);
            q = lerp3(v[k], v[k1], (float)urand());
            q = V(q.x + (float)(e * p->e0[0]), q.y + (float)(e * p->e0[1]), q.z + (float)(e * p->e0[2]));
            break;
        }
        default: q = urand() < 0.5 ? c : lerp3(c, v[k], (float)pow(10, urange(-7, -3)));
        }
        one_ray(s, p, q, aim, ty);
    }
}

START_TEST(star_matches_fan)
{
    tally ty;
    int trial, stars = 0;
    static const int sizes[] = {8, 9, 12, 24, 60, 144, 300};
    memset(&ty, 0, sizeof ty);
    for (trial = 0; trial < 300; trial++) {
        poly2 p;
        rt_vec3 v[MAXN];
        rt_scene *s;
        int kind = trial % 5, n = sizes[(trial / 5) % 7];
        if (kind == 1) n = 4 * (n / 4 > 2 ? n / 4 : 2);
        plane_of(&p, trial % 3 == 0 ? (trial / 3) % 3 : -1);
        star2(&p, kind, n);
        s = star_scene(&p, v);
        if (!s) continue;
        stars++;
        rays_at(s, &p, v, 1500, &ty);
    }
    fprintf(stderr, "star_matches_fan: %d stars, %ld rays, %ld hits, %ld grazing, %ld searched, %ld mismatches, "
            "%ld through the inner disk, %ld occluder mismatches\n",
            stars, ty.rays, ty.hits, ty.graze, ty.searched, ty.mismatch, ty.inner, ty.occ_mismatch);
    ck_assert_int_gt(stars, 200);
    ck_assert_int_gt(ty.hits, ty.rays / 5);
    ck_assert_int_gt(ty.graze, 1000);
    ck_assert_int_gt(ty.searched, ty.rays * 3 / 4);
    ck_assert_int_eq(ty.mismatch, 0);
    ck_assert_int_gt(ty.inner, ty.rays / 50);
    ck_assert_int_eq(ty.occ_mismatch, 0);
}
END_TEST

/* A second method: points clearly inside (winding number != 0) or outside
 * are hit or missed, at the distance they were shot from. */
START_TEST(star_matches_winding_number)
{
    int trial, stars = 0, ins = 0, outs = 0;
    for (trial = 0; trial < 200; trial++) {
        poly2 p;
        rt_vec3 v[MAXN];
        rt_scene *s;
        int i;
        plane_of(&p, trial % 4 == 0 ? trial % 3 : -1);
        star2(&p, trial % 5, 8 + (int)(urand() * 200));
        s = star_scene(&p, v);
        if (!s) continue;
        stars++;
        for (i = 0; i < 300; i++) {
            double x = urange(-1.5, 1.5), y = urange(-1.5, 1.5), d[3], h = urange(0.2, 20);
            int k, w;
            rt_ray r;
            rt_hit hit;
            rt_status st;
            rt_vec3 q;
            if (edge_distance(&p, x, y) < 1e-4) continue;
            w = winding(&p, x, y);
            q = world(&p, x, y, 0);
            for (k = 0; k < 3; k++) d[k] = (i % 2 ? 1 : -1) * p.nrm[k] + urange(-0.8, 0.8);
            unit(d);
            /* Not grazing: there t is only as good as the thinnest
             * wedge's watertight test makes it (as with the fan). */
            if (fabs(d[0] * p.nrm[0] + d[1] * p.nrm[1] + d[2] * p.nrm[2]) < 0.3) continue;
            r.dir = V((float)d[0], (float)d[1], (float)d[2]);
            r.origin = V(q.x - (float)(h * d[0]), q.y - (float)(h * d[1]), q.z - (float)(h * d[2]));
            st = rt_intersect(s, &r, 0, INFINITY, &hit);
            if (w) {
                ins++;
                ck_assert_msg(st == RT_HIT, "(%g, %g) inside, missed", x, y);
                ck_assert_int_eq(hit.kind, RT_KIND_POLYGON);
                ck_assert_int_eq(hit.object, 0);
                ck_assert_int_eq(hit.material, 0);
                ck_assert_double_eq_tol(hit.t, h, 1e-3 * h);
            } else {
                outs++;
                ck_assert_msg(st == RT_MISS, "(%g, %g) outside, hit", x, y);
            }
        }
    }
    ck_assert_int_gt(stars, 120);
    ck_assert_int_gt(ins, 5000);
    ck_assert_int_gt(outs, 10000);
}
END_TEST

/* Cracks 1: a closed prism, star faces top and bottom, a quad (two
 * triangles) on each rim edge, sharing the star's own float vertices.
 * From points inside, rays to points along every rim edge, to every
 * vertex and in random directions must all hit. */
START_TEST(closed_prism_has_no_cracks)
{
    int trial, stars = 0;
    long rays = 0;
    for (trial = 0; trial < 24; trial++) {
        poly2 p;
        rt_vec3 top[MAXN], bot[MAXN], rev[MAXN];
        rt_capacity cap = {0};
        rt_scene *s = NULL;
        rt_material m = test_matte(0.5f);
        int i, j, n = trial % 3 == 0 ? 144 : 8 + (int)(urand() * 60);
        plane_of(&p, trial % 2 ? -1 : trial % 3);
        star2(&p, trial % 5 == 3 ? 1 : trial % 5, trial % 5 == 1 || trial % 5 == 3 ? 4 * (n / 4) : n);
        n = p.n;
        memset(&cap, 0, sizeof cap);
        cap.materials = 1; cap.triangles = 2 * MAXN + 2 * MAXN; cap.polygons = 2; cap.polygon_vertices = 2 * MAXN + 2;
        ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
        ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
        for (i = 0; i < n; i++) {
            top[i] = world(&p, p.x[i], p.y[i], 0.25);
            bot[i] = world(&p, p.x[i], p.y[i], -0.25);
            rev[n - 1 - i] = bot[i];
        }
        ck_assert_int_ge(rt_scene_add_polygon(s, top, n, 0), 0);
        ck_assert_int_ge(rt_scene_add_polygon(s, rev, n, 0), 0);
        for (i = 0; i < n; i++) {
            rt_vec3 t1[3], t2[3];
            int k = (i + 1) % n;
            t1[0] = top[i]; t1[1] = bot[i]; t1[2] = bot[k];
            t2[0] = top[i]; t2[1] = bot[k]; t2[2] = top[k];
            ck_assert_int_ge(rt_scene_add_triangle(s, t1, NULL, 0), 0);
            ck_assert_int_ge(rt_scene_add_triangle(s, t2, NULL, 0), 0);
        }
        if (s->used.polygons != 2) continue;      /* not star-shaped round its mean */
        ck_assert(polygon_is_star(&s->polygons[0]) && polygon_is_star(&s->polygons[1]));
        stars++;
        ck_assert_int_eq(rt_scene_commit(s), RT_OK);
        for (j = 0; j < 4; j++) {
            /* Origins: the centre's column and points near the rim. */
            double a = 0.15 * j, h = urange(-0.2, 0.2);
            rt_vec3 o = world(&p, a * p.x[j * 7 % n], a * p.y[j * 7 % n], h);
            for (i = 0; i < n; i++) {
                int k = (i + 1) % n, g;
                for (g = 0; g <= 64; g++) {
                    rt_ray r;
                    rt_hit hit;
                    const rt_vec3 *face = g % 2 ? bot : top;
                    rt_vec3 q = lerp3(face[i], face[k], (float)g / 64.0f);
                    if (g == 64) q = face[i];
                    r.origin = o;
                    r.dir = v_sub(q, o);
                    rays++;
                    ck_assert_msg(rt_intersect(s, &r, 0, INFINITY, &hit) == RT_HIT,
                                  "prism %d: ray from inside through rim edge %d at %d/64 escaped", trial, i, g);
                }
            }
            for (i = 0; i < 2000; i++) {
                rt_ray r;
                rt_hit hit;
                float dx = (float)urange(-1, 1), dy = (float)urange(-1, 1), dz = (float)urange(-1, 1);
                r.origin = o;
                r.dir = V(dx, dy, dz);
                if (v_len(r.dir) < 1e-3f) continue;
                rays++;
                ck_assert_msg(rt_intersect(s, &r, 0, INFINITY, &hit) == RT_HIT, "prism %d: random ray escaped", trial);
            }
        }
    }
    ck_assert_int_gt(stars, 15);
    ck_assert_int_gt(rays, 100000);
}
END_TEST

/* Cracks 2: a ring of triangles in the star's own plane, sharing its rim
 * edges, out to a convex outline: a dense grid of rays through and
 * across every shared edge, steep and oblique, must hit one of them. */
START_TEST(coplanar_ring_has_no_cracks)
{
    int trial, stars = 0;
    long rays = 0, on_star = 0;
    for (trial = 0; trial < 30; trial++) {
        poly2 p;
        rt_vec3 v[MAXN], out[MAXN];
        rt_capacity cap = {0};
        rt_scene *s = NULL;
        rt_material m = test_matte(0.5f);
        int i, n, star_id;
        plane_of(&p, trial % 2 ? -1 : trial % 3);
        star2(&p, trial % 5, trial % 5 == 1 ? 4 * (3 + trial % 20) : 8 + (int)(urand() * 120));
        n = p.n;
        memset(&cap, 0, sizeof cap);
        cap.materials = 1; cap.triangles = 2 * MAXN; cap.polygons = 1; cap.polygon_vertices = STAR_POOL(MAXN);
        ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
        ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
        for (i = 0; i < n; i++) {
            double a = atan2(p.y[i], p.x[i]);
            v[i] = world(&p, p.x[i], p.y[i], 0);
            out[i] = world(&p, 3 * cos(a), 3 * sin(a), 0);
        }
        star_id = rt_scene_add_polygon(s, v, n, 0);
        ck_assert_int_eq(star_id, 0);
        for (i = 0; i < n; i++) {
            rt_vec3 t1[3], t2[3];
            int k = (i + 1) % n;
            t1[0] = v[i]; t1[1] = out[i]; t1[2] = out[k];
            t2[0] = v[i]; t2[1] = out[k]; t2[2] = v[k];
            ck_assert_int_ge(rt_scene_add_triangle(s, t1, NULL, 0), 0);
            ck_assert_int_ge(rt_scene_add_triangle(s, t2, NULL, 0), 0);
        }
        if (s->used.polygons != 1) continue;      /* not star-shaped round its mean */
        ck_assert(polygon_is_star(&s->polygons[0]));
        stars++;
        ck_assert_int_eq(rt_scene_commit(s), RT_OK);
        for (i = 0; i < n; i++) {
            int k = (i + 1) % n, g, e;
            for (g = 0; g <= 48; g++)
                for (e = -3; e <= 3; e++) {
                    /* Along the edge, and off it by 0, 1e-7, 1e-6 or 1e-5 of
                     * its length to either side. */
                    rt_vec3 q = lerp3(v[i], v[k], (float)g / 48.0f), side = v_sub(out[i], v[i]), dir;
                    double d[3], off = e == 0 ? 0 : (e < 0 ? -1 : 1) * pow(10, -8 + abs(e));
                    rt_ray r;
                    rt_hit hit;
                    int c;
                    q = v_add(q, v_scale(side, (float)off));
                    for (c = 0; c < 3; c++) d[c] = -p.nrm[c] * (g % 2 ? 1 : -1) + (e % 2 ? urange(-0.9, 0.9) : 0);
                    unit(d);
                    dir = V((float)d[0], (float)d[1], (float)d[2]);
                    r.origin = v_sub(q, v_scale(dir, (float)urange(0.5, 50)));
                    r.dir = dir;
                    rays++;
                    ck_assert_msg(rt_intersect(s, &r, 0, INFINITY, &hit) == RT_HIT,
                                  "ring %d: ray through rim edge %d at %d/48, offset %g slipped through",
                                  trial, i, g, off);
                    on_star += hit.object == star_id;
                }
        }
    }
    ck_assert_int_gt(stars, 12);
    ck_assert_int_gt(rays, 100000);
    ck_assert_int_gt(on_star, rays / 5);
}
END_TEST

/* A shadow ray through a transmissive star crosses it once, wherever it
 * goes through: the centre (where every wedge of a fan meets), a vertex,
 * a spoke.  The fan multiplied kt once per wedge that reported a hit. */
START_TEST(transmittance_counts_one_crossing)
{
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    rt_material m = test_matte(0.5f);
    rt_vec3 v[16], targets[4];
    int i;
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.polygons = 1; cap.polygon_vertices = STAR_POOL(16);
    m.transmissive = V(0.5f, 0.5f, 0.5f);
    m.ior = 1.0f;
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    for (i = 0; i < 16; i++) {
        double a = 2 * PI * i / 16, r = i % 2 ? 0.5 : 1.0;
        v[i] = V((float)(r * cos(a)), (float)(r * sin(a)), 0);
    }
    ck_assert_int_eq(rt_scene_add_polygon(s, v, 16, 0), 0);
    ck_assert(s->used.polygons == 1 && polygon_is_star(&s->polygons[0]));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    targets[0] = s->polygon_vertices[0];                  /* the centre */
    targets[1] = v[3];                                    /* a vertex */
    targets[2] = lerp3(targets[0], v[6], 0.5f);           /* a spoke */
    targets[3] = V(0.1f, 0.2f, 0);                        /* inside a wedge */
    for (i = 0; i < 4; i++) {
        ray_ctx rc;
        rt_vec3 o = V(targets[i].x + 0.3f, targets[i].y - 0.2f, 2), t;
        ray_ctx_init(&rc, o, v_sub(targets[i], o));
        t = rti_bvh_shadow(s, &rc, 0, 2, 0, NULL, NULL);
        ck_assert_msg(t.x == 0.5f && t.y == 0.5f && t.z == 0.5f, "target %d: transmittance %g", i, (double)t.x);
        ck_assert(rti_bvh_any(s, &rc, 0, 2, NULL));
    }
}
END_TEST

/* Which polygons become one star: 8 or more vertices, star-shaped round
 * the vertex mean, once round it.  A {8/3} octagram passes the edge test
 * (every edge sees the centre on its left) but winds twice: it stays a
 * fan of 8 triangles.  Fewer than 8 vertices: triangles. */
START_TEST(which_polygons_are_stars)
{
    rt_vec3 oct[8], hept[7];
    rt_scene *s;
    rt_material m = test_matte(0.5f);
    rt_capacity used = {0};
    size_t bytes;
    int i;
    for (i = 0; i < 8; i++) oct[i] = V((float)cos(2 * PI * 3 * i / 8), (float)sin(2 * PI * 3 * i / 8), 0);
    for (i = 0; i < 7; i++) hept[i] = V((float)cos(2 * PI * i / 7), (float)sin(2 * PI * i / 7), 1);
    s = test_scene(20);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_polygon(s, oct, 8, 0), 0);
    rt_scene_counts(s, &used, &bytes);
    ck_assert_uint_eq(used.polygons, 0);
    ck_assert_uint_eq(used.triangles, 8);
    ck_assert_int_eq(rt_scene_add_polygon(s, hept, 7, 0), 1);
    rt_scene_counts(s, &used, &bytes);
    ck_assert_uint_eq(used.polygons, 0);
    ck_assert_uint_eq(used.triangles, 8 + 5);
}
END_TEST

static Suite *star_suite(void)
{
    Suite *s = suite_create("star");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, star_matches_fan);
    tcase_add_test(tc, star_matches_winding_number);
    tcase_add_test(tc, closed_prism_has_no_cracks);
    tcase_add_test(tc, coplanar_ring_has_no_cracks);
    tcase_add_test(tc, transmittance_counts_one_crossing);
    tcase_add_test(tc, which_polygons_are_stars);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(star_suite)
