/* refract.c -- case 4: Snell and Fresnel where they break down (the
 * critical angle, grazing incidence, cosines rounded past 1) and white-
 * furnace renders: with a background of 1, no lights, no ambient and
 * lossless glass, a pixel is the total weight of the paths that escape,
 * so it can never exceed 1 (R + T = 1 at every interface) and falls short
 * only by what the depth limit and the cutoff drop. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"
#include "cases.h"
#include "mesh.h"

#define PI 3.14159265358979323846

static float fresnel(int mode, float ci, float n1, float n2)
{
    return mode == RT_FRESNEL_EXACT ? rti_optics_fresnel_exact(ci, n1, n2) : rti_optics_schlick(ci, n1, n2);
}

/* Fresnel's sine and tangent laws (angles, not cosines: a second form). */
static double fresnel_angles(double ti, double n1, double n2)
{
    double s = n1 / n2 * sin(ti), tt, rs, rp;
    if (s >= 1) return 1;
    tt = asin(s);
    rs = sin(ti - tt) / sin(ti + tt);
    rp = tan(ti - tt) / tan(ti + tt);
    return 0.5 * (rs * rs + rp * rp);
}

/* One incidence: angle ti (radians, or a cosine when by_cos) from n1 into
 * n2.  Accumulates the row: nonfinite, worst error, and ok. */
static void probe(int mode, double ti, double n1, double n2, int want_tir, stab_row *r)
{
    rt_vec3 n = {0, 1, 0}, i, t;
    float ci = (float)cos(ti), R;
    int ok;
    double err = 0;
    i.x = (float)sin(ti); i.y = -ci; i.z = 0;
    ok = rti_optics_refract(i, n, (float)(n1 / n2), &t);
    R = fresnel(mode, ci, (float)n1, (float)n2);
    if (!isfinite(R) || (ok && !v_finite(t))) { r->nonfinite++; r->ok = 0; return; }
    if (R < 0 || R > 1) r->ok = 0;
    if (want_tir >= 0 && ok == want_tir) r->ok = 0;
    if (!ok && R != 1.0f) r->ok = 0;              /* past the critical angle T = 1 - R = 0 */
    if (ok) {
        double st = sqrt((double)t.x * t.x + (double)t.z * t.z);
        err = fabs(n1 * sin(ti) - n2 * st);       /* Snell */
        if (fabs(v_len(t) - 1.0f) > 1e-5f || t.y > 0) r->ok = 0;
    }
    if (mode == RT_FRESNEL_EXACT && ti > 1e-3) {
        double e = fabs(R - fresnel_angles(ti, n1, n2));
        if (e > err) err = e;
    }
    if (err > r->worst) r->worst = err;
}

static void row_init(stab_row *r, const char *name)
{
    memset(r, 0, sizeof *r);
    r->name = name;
    r->ok = 1;
}

int stab_refraction_rows(int mode, stab_row *rows, int max)
{
    const double tc = asin(1.0 / 1.5), d = 1e-3 * PI / 180;
    int n = 0, k;
    if (max < 6) return 0;
    row_init(&rows[n], "glass to air, 1e-3 deg below the critical angle");
    probe(mode, tc - d, 1.5, 1.0, 0, &rows[n]);
    n++;
    row_init(&rows[n], "glass to air, 1e-3 deg above the critical angle");
    probe(mode, tc + d, 1.5, 1.0, 1, &rows[n]);
    n++;
    row_init(&rows[n], "glass to air, 20001 angles within 0.1 deg of critical");
    for (k = -10000; k <= 10000; k++) probe(mode, tc + k * 1e-5 * PI / 180, 1.5, 1.0, -1, &rows[n]);
    n++;
    row_init(&rows[n], "air to glass, grazing (90 - 1e-k deg, k = 1..7, and 90)");
    for (k = 1; k <= 7; k++) probe(mode, PI / 2 - pow(10.0, -k) * PI / 180, 1.0, 1.5, 0, &rows[n]);
    probe(mode, PI / 2, 1.0, 1.5, -1, &rows[n]);
    n++;
    row_init(&rows[n], "glass to air, grazing (past critical)");
    for (k = 1; k <= 7; k++) probe(mode, PI / 2 - pow(10.0, -k) * PI / 180, 1.5, 1.0, 1, &rows[n]);
    n++;
    {
        /* Normal incidence, and cosines a rounding past +-1 as a dot of
         * two unit vectors can give: R must be ((n1 - n2) / (n1 + n2))^2. */
        float cs[3] = {1.0f, 1.0000001f, 0.9999999f};
        row_init(&rows[n], "normal incidence, cos = 1, 1 + 1 ulp, 1 - 1 ulp");
        for (k = 0; k < 3; k++) {
            float R = fresnel(mode, cs[k], 1.0f, 1.5f), R2 = fresnel(mode, cs[k], 1.5f, 1.0f);
            double e = fabs(R - 0.04) > fabs(R2 - 0.04) ? fabs(R - 0.04) : fabs(R2 - 0.04);
            if (!isfinite(R) || !isfinite(R2)) { rows[n].nonfinite++; rows[n].ok = 0; }
            if (e > rows[n].worst) rows[n].worst = e;
            if (e > 1e-4) rows[n].ok = 0;
        }
    }
    n++;
    return n;
}

/* ---- white furnace */

#define FURNACE_W 48
#define FURNACE_H 36

static int add_glass_cube(rt_scene *s, int32_t m)
{
    stab_mesh c;
    rt_vec3 o = {0.2f, -0.1f, 0.0f};
    int i, k;
    if (stab_mesh_cube(&c, 1, o, 0.9f) < 0) return -1;
    for (i = 0; i < c.nf; i++) {
        rt_vec3 t[3];
        for (k = 0; k < 3; k++) {
            /* turned so that rays meet the side faces near the critical angle */
            rt_vec3 p = c.v[c.f[i][k]];
            float ca = 0.8f, sa = 0.6f;
            t[k].x = ca * p.x + sa * p.z; t[k].y = p.y; t[k].z = -sa * p.x + ca * p.z;
        }
        if (rt_scene_add_triangle(s, t, NULL, m) < 0) { stab_mesh_free(&c); return -1; }
    }
    stab_mesh_free(&c);
    return 0;
}

static int furnace(int mode, int which, stab_row *r)
{
    rt_capacity cap = {0};
    stab_scene ss;
    rt_material g;
    rt_camera cam = {0};
    rt_settings st;
    rt_image img;
    rt_vec3 one = {1, 1, 1}, zero = {0, 0, 0};
    int32_t m;
    int rc = 0;
    long i;
    memset(&cap, 0, sizeof cap);
    cap.materials = 1; cap.spheres = 3; cap.triangles = 12;
    if (stab_scene_new(&ss, &cap) < 0) return -1;
    rt_material_default(&g);
    g.ambient = g.diffuse = zero;
    g.transmissive = one;
    g.ior = 1.5f;
    g.flags = RT_MAT_FRESNEL;
    m = rt_scene_add_material(ss.s, &g);
    rt_scene_set_background(ss.s, one);
    rt_scene_set_ambient(ss.s, zero);
    memset(&cam, 0, sizeof cam);
    cam.from.z = 4; cam.up.y = 1; cam.fov = 40;
    switch (which) {
    case 0: rt_scene_add_sphere(ss.s, zero, 1, m, 0); break;
    case 1: rt_scene_add_sphere(ss.s, zero, 1, m, 0); cam.from.z = 0.3f; cam.fov = 100; break;
    case 2: {
        rt_vec3 c2 = {0.2f, 0.1f, 0.3f};
        rt_scene_add_sphere(ss.s, zero, 1.2f, m, 0);
        rt_scene_add_sphere(ss.s, c2, 0.5f, m, 0);
        break;
    }
    case 3: {
        rt_vec3 a = {-0.6f, 0, 0}, b = {0.6f, 0, 0}, c = {0, 0.9f, 0};
        rt_scene_add_sphere(ss.s, a, 0.6f, m, 0);    /* touching b at the origin */
        rt_scene_add_sphere(ss.s, b, 0.6f, m, 0);
        rt_scene_add_sphere(ss.s, c, 0.5f, m, 0);    /* overlapping both */
        break;
    }
    default: rc = add_glass_cube(ss.s, m); break;
    }
    if (rc || rt_scene_commit(ss.s) != RT_OK) { stab_scene_free(&ss); return -1; }
    rt_settings_default(&st);
    st.fresnel = mode;
    st.max_depth = 16;
    st.cutoff = 1e-4f;
    img.width = FURNACE_W; img.height = FURNACE_H;
    img.pixels = malloc(FURNACE_W * FURNACE_H * 3 * sizeof *img.pixels);
    {
        rt_stats stats;
        if (!img.pixels || rt_render(ss.s, &cam, &st, &img, &stats) != RT_OK) rc = -1;
        else r->refracted = stats.refraction_rays;
    }
    if (!rc) {
        double lo = 1, hi = 0;
        r->nonfinite = stab_nonfinite(img.pixels, FURNACE_W * FURNACE_H);
        for (i = 0; i < FURNACE_W * FURNACE_H * 3; i++) {
            double v = img.pixels[i];
            if (v < lo) lo = v;
            if (v > hi) hi = v;
        }
        /* Above 1 is created energy, a failure anywhere; below 1 is weight
         * the depth limit and cutoff drop (or, nested, trapped by TIR). */
        r->worst = hi - 1;
        r->loss = 1 - lo;
        r->ok = r->nonfinite == 0 && hi <= 1 + 1e-5;
    }
    free(img.pixels);
    stab_scene_free(&ss);
    return rc;
}

int stab_furnace_rows(int mode, stab_row *rows, int max)
{
    static const char *names[5] = {"glass sphere seen from outside", "camera inside a glass sphere",
                                   "nested glass spheres (no medium stack)", "touching and overlapping glass spheres",
                                   "glass cube (TIR on side faces)"};
    int k, n = 0;
    for (k = 0; k < 5 && n < max; k++) {
        row_init(&rows[n], names[k]);
        if (furnace(mode, k, &rows[n]) < 0) rows[n].ok = 0;
        n++;
    }
    return n;
}
