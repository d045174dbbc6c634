/* cone.c -- open cones and cylinders (NFF `c`): the quadric
 *   |q(t)|^2 = (r0 + k s(t))^2,  s = (p - base).axis,  q = p - base - s axis,
 *   k = (r1 - r0) / height,
 * limited to 0 <= s <= height, no caps.  Roots by the stable quadratic
 * (q = -(b + sign(b) sqrt(disc)), Numerical Recipes 5.6). */
#include "geom.h"

/* Roots of the cone quadric with 0 <= s <= h, sorted; returns how many.
 * In double: in float, C = |q|^2 - r^2 for an origin far from the cone
 * (an eye ray) loses about eps |w|^2 / r of hit position, more than the
 * secondary-ray offset, and thin cones seen from afar get shadow acne. */
static int cone_roots(const prim_cone *p, const ray_ctx *r, float t[2])
{
    double wx = (double)r->o.x - p->base.x, wy = (double)r->o.y - p->base.y, wz = (double)r->o.z - p->base.z;
    double dx = r->d.x, dy = r->d.y, dz = r->d.z, ax = p->axis.x, ay = p->axis.y, az = p->axis.z;
    double k = p->k, kk = 1.0 + k * k;
    double ws = wx * ax + wy * ay + wz * az, ds = dx * ax + dy * ay + dz * az;
    double dd = dx * dx + dy * dy + dz * dz;
    double A = dd - kk * ds * ds;
    double B = wx * dx + wy * dy + wz * dz - kk * ws * ds - k * p->r0 * ds;   /* half of B */
    double rw = p->r0 + k * ws;
    double C = wx * wx + wy * wy + wz * wz - ws * ws - rw * rw;
    double cand[2];
    int n = 0, i, m = 0;
    if (fabs(A) < 1e-12 * dd) {
        if (B == 0) return 0;
        cand[n++] = -C / (2 * B);
    } else {
        double disc = B * B - A * C, q;
        if (disc < 0) return 0;
        q = -(B + copysign(sqrt(disc), B));
        if (q == 0) return 0;
        cand[n++] = q / A;
        cand[n++] = C / q;
        if (cand[0] > cand[1]) { double x = cand[0]; cand[0] = cand[1]; cand[1] = x; }
    }
    for (i = 0; i < n; i++) {
        double s = ws + cand[i] * ds;
        if (s >= 0 && s <= p->height && p->r0 + k * s >= 0) t[m++] = (float)cand[i];
    }
    return m;
}

/* 1 if the ray at t moves away from the axis (hits the inner side). */
static int hits_inside(const prim_cone *p, const ray_ctx *r, float t)
{
    return v_dot(rti_cone_normal(p, v_madd(r->o, r->d, t)), r->d) > 0;
}

int rti_cone_intersect(const prim_cone *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h)
{
    float t[2];
    int n = cone_roots(p, r, t), i;
    for (i = 0; i < n; i++) {
        if (!(t[i] > tmin && t[i] < tmax)) continue;
        if (p->inside_only && !hits_inside(p, r, t[i])) continue;
        h->t = t[i];
        return 1;
    }
    return 0;
}

int rti_cone_crossings(const prim_cone *p, const ray_ctx *r, float tmin, float tmax)
{
    float t[2];
    int n = cone_roots(p, r, t), i, c = 0;
    for (i = 0; i < n; i++)
        if (t[i] > tmin && t[i] < tmax && (!p->inside_only || hits_inside(p, r, t[i]))) c++;
    return c;
}

/* Tight box of the two end disks: per axis, the disk extends by
 * r * sqrt(1 - axis_i^2). */
void rti_cone_bounds(const prim_cone *p, bvh_box *b)
{
    rt_vec3 apex = v_madd(p->base, p->axis, p->height);
    float e[3];
    int i;
    e[0] = sqrtf(fmaxf(0.0f, 1.0f - p->axis.x * p->axis.x));
    e[1] = sqrtf(fmaxf(0.0f, 1.0f - p->axis.y * p->axis.y));
    e[2] = sqrtf(fmaxf(0.0f, 1.0f - p->axis.z * p->axis.z));
    for (i = 0; i < 3; i++) {
        float c0 = v_comp(p->base, i), c1 = v_comp(apex, i);
        float lo0 = c0 - p->r0 * e[i], hi0 = c0 + p->r0 * e[i];
        float lo1 = c1 - p->r1 * e[i], hi1 = c1 + p->r1 * e[i];
        b->lo[i] = fminf(lo0, lo1);
        b->hi[i] = fmaxf(hi0, hi1);
    }
    box_pad(b);
}

/* Box of the part of the cone with a <= s <= b (commit splits long cones
 * in two, bvh_build.c): the end disks at a and b in double, rounded
 * outwards to float, then padded as rti_cone_bounds pads. */
static float round_down(double x)
{
    float f = (float)x;
    return (double)f > x ? nextafterf(f, -INFINITY) : f;
}

static float round_up(double x)
{
    float f = (float)x;
    return (double)f < x ? nextafterf(f, INFINITY) : f;
}

void rti_cone_part_bounds(const prim_cone *p, double a, double b, bvh_box *box)
{
    const double ax[3] = {p->axis.x, p->axis.y, p->axis.z}, base[3] = {p->base.x, p->base.y, p->base.z};
    double ra = p->r0 + p->k * a, rb = p->r0 + p->k * b;
    int i;
    if (ra < 0) ra = 0;
    if (rb < 0) rb = 0;
    for (i = 0; i < 3; i++) {
        double e = sqrt(fmax(0.0, 1.0 - ax[i] * ax[i]));
        double ca = base[i] + ax[i] * a, cb = base[i] + ax[i] * b;
        box->lo[i] = round_down(fmin(ca - ra * e, cb - rb * e));
        box->hi[i] = round_up(fmax(ca + ra * e, cb + rb * e));
    }
    box_pad(box);
}

/* Gradient of |q|^2 - r(s)^2: q - r(s) k axis (outward). */
rt_vec3 rti_cone_normal(const prim_cone *p, rt_vec3 point)
{
    float k = (p->r1 - p->r0) / p->height;
    rt_vec3 w = v_sub(point, p->base);
    float s = v_dot(w, p->axis);
    rt_vec3 q = v_madd(w, p->axis, -s);
    float rs = p->r0 + k * s;
    rt_vec3 n = v_madd(q, p->axis, -rs * k);
    /* At the apex (q = 0, rs = 0) the normal is undefined and came out
     * zero (found by tools/fuzz/fuzz_api): take the axis direction the
     * side normals lean towards there. */
    if (v_is_zero(n)) n = v_scale(p->axis, k < 0 ? 1.0f : -1.0f);
    return v_norm(n);
}

void rti_cone_surface(const prim_cone *p, const hit_rec *h, hit_surface *o)
{
    /* radially back onto the cone's surface at the same height */
    rt_vec3 w = v_sub(o->p, p->base), q;
    float a = v_dot(w, p->axis), lq;
    (void)h;
    q = v_madd(w, p->axis, -a);
    lq = v_len(q);
    if (lq > 0) o->p = v_add(v_madd(p->base, p->axis, a), v_scale(q, (p->r0 + (p->r1 - p->r0) * a / p->height) / lq));
    o->ng = rti_cone_normal(p, o->p);
}
