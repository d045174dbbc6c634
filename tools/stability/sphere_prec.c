/* sphere_prec.c -- case 2: a unit sphere ratio radii away, hit in float.
 * The textbook discriminant b^2 - ac subtracts two numbers of size D^2 to
 * get one of size r^2, so it keeps nothing once D^2 eps > r^2, that is
 * D / r > ~ 1 / sqrt(eps) = 4096 (Haines et al., Ray Tracing Gems ch. 7).
 * The stable form loses its hit only near D / r ~ 1 / eps.  The reference
 * is the impact parameter |f x d| / |d| of the same float ray, in double. */
#include <float.h>
#include <math.h>
#include <string.h>
#include "textbook.h"
#include "cases.h"

static uint32_t next(uint32_t *s)
{
    /* xorshift32 (Marsaglia 2003): deterministic, platform independent */
    *s ^= *s << 13; *s ^= *s >> 17; *s ^= *s << 5;
    return *s;
}

static double urand(uint32_t *s) { return (double)(next(s) >> 8) / 16777216.0; }

typedef struct { double x, y, z; } dv;

static dv dcross(dv a, dv b)
{
    dv r;
    r.x = a.y * b.z - a.z * b.y; r.y = a.z * b.x - a.x * b.z; r.z = a.x * b.y - a.y * b.x;
    return r;
}
static double ddot(dv a, dv b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static dv dnorm(dv a)
{
    double l = sqrt(ddot(a, a));
    a.x /= l; a.y /= l; a.z /= l;
    return a;
}
static dv dof(rt_vec3 a) { dv r; r.x = a.x; r.y = a.y; r.z = a.z; return r; }

/* One ray: origin o, sphere centre at o + ratio * u, aimed at disc point
 * (ax, ay) (units of r = 1).  Returns the kernel's answer; *ref gets the
 * reference (1, 0, -1 grazing), *terr |t - t_ref| on a shared hit. */
static int one_ray(rt_vec3 o, dv u, double ratio, double ax, double ay, int method, int *ref, double *terr,
                   double *perp_out)
{
    prim_sphere p;
    ray_ctx rc;
    hit_rec h;
    dv e1, e2, c, f, d, t;
    rt_vec3 df;
    double perp, dd, tref;
    int got;
    e1 = dnorm(dcross(u, fabs(u.x) < 0.6 ? (dv){1, 0, 0} : (dv){0, 1, 0}));
    e2 = dcross(u, e1);
    memset(&p, 0, sizeof p);
    p.c.x = (float)(o.x + ratio * u.x); p.c.y = (float)(o.y + ratio * u.y); p.c.z = (float)(o.z + ratio * u.z);
    p.r = 1.0f;
    c = dof(p.c);
    t.x = c.x + ax * e1.x + ay * e2.x - o.x;
    t.y = c.y + ax * e1.y + ay * e2.y - o.y;
    t.z = c.z + ax * e1.z + ay * e2.z - o.z;
    t = dnorm(t);
    df.x = (float)t.x; df.y = (float)t.y; df.z = (float)t.z;
    ray_ctx_init(&rc, o, df);
    got = method == STAB_SPHERE_NAIVE ? sphere_intersect_naive(&p, &rc, 0.0f, INFINITY, &h)
                                      : rti_sphere_intersect(&p, &rc, 0.0f, INFINITY, &h);
    /* the reference for exactly these float inputs */
    d = dof(df);
    f.x = (double)o.x - c.x; f.y = (double)o.y - c.y; f.z = (double)o.z - c.z;
    dd = ddot(d, d);
    { dv x = dcross(f, d); perp = sqrt(ddot(x, x) / dd); }
    *ref = perp < 0.999 ? 1 : perp > 1.001 ? 0 : -1;
    *perp_out = perp;
    if (got && *ref == 1) {
        tref = (-ddot(f, d) - sqrt((1.0 - perp * perp) * dd)) / dd;
        *terr = fabs(h.t - tref);
    } else *terr = 0;
    return got;
}

void stab_sphere_precision(double ratio, int method, long n, uint32_t seed, stab_sphere_result *out)
{
    uint32_t s = seed ? seed : 1u;
    long i;
    memset(out, 0, sizeof *out);
    for (i = 0; i < n; i++) {
        rt_vec3 o;
        dv u;
        double rho, phi, terr, perp;
        int ref, got;
        o.x = (float)(2 * urand(&s) - 1); o.y = (float)(2 * urand(&s) - 1); o.z = (float)(2 * urand(&s) - 1);
        u.x = 2 * urand(&s) - 1; u.y = 2 * urand(&s) - 1; u.z = 2 * urand(&s) - 1;
        if (ddot(u, u) < 1e-6) u.x = 1;
        u = dnorm(u);
        rho = 1.2 * sqrt(urand(&s));
        phi = 6.283185307179586 * urand(&s);
        got = one_ray(o, u, ratio, rho * cos(phi), rho * sin(phi), method, &ref, &terr, &perp);
        out->rays++;
        if (ref == 1) {
            out->ref_hits++;
            if (!got) {
                out->lost++;
                if (perp < 1.0 - STAB_SPHERE_RIM * ratio * FLT_EPSILON) out->lost_inner++;
            }
            else if (terr > out->max_terr) out->max_terr = terr;
        } else if (ref == 0 && got) out->false_hits++;
    }
}

int stab_sphere_probe(double ratio, int method, double ax, double ay, int *ref)
{
    rt_vec3 o = {0.3f, -0.2f, 0.1f};
    dv u = {1.0, 0.7, 0.4};
    double terr, perp;
    return one_ray(o, dnorm(u), ratio, ax, ay, method, ref, &terr, &perp);
}
