/* acne.c -- case 1: one scene at many scales and far from the origin.
 * The shading of a point-lit, falloff-free scene does not depend on its
 * scale, so every scaled render should equal the scale-1 render wherever
 * the eye ray hits the same object.  A pixel that comes out darker is
 * false self-shadowing (acne, tMin too small for the float error of the
 * hit point); brighter is a shadow or reflection lost (tMin so large it
 * skips the occluder, or an origin pushed past it). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cases.h"
#include "mesh.h"

/* One coordinate: scaled and moved, rounded to float once.  A reference
 * condition (quantize) keeps the float grid of the moved scene but moves
 * it back to the origin exactly (the difference is exact in double), so
 * it shows the same float geometry traced where precision is plentiful. */
static float X1(const stab_acne_cond *c, double v)
{
    float f = (float)(v * c->scale + c->shift);
    return c->quantize ? (float)((double)f - c->shift) : f;
}

static rt_vec3 X(const stab_acne_cond *c, double x, double y, double z)
{
    rt_vec3 p;
    p.x = X1(c, x); p.y = X1(c, y); p.z = X1(c, z);
    return p;
}

static rt_material mat(float kd, float ka, float kr)
{
    rt_material m;
    rt_material_default(&m);
    m.diffuse.x = m.diffuse.y = m.diffuse.z = kd;
    m.ambient.x = m.ambient.y = m.ambient.z = ka;
    m.reflective.x = m.reflective.y = m.reflective.z = kr;
    return m;
}

/* A unit cube resting on the plane, turned 30 degrees about y. */
static int add_cube(rt_scene *s, const stab_acne_cond *c, int32_t m)
{
    static const int q[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    rt_vec3 v[8];
    int i;
    double ca = cos(0.5236), sa = sin(0.5236);
    for (i = 0; i < 8; i++) {
        double x = (i & 1 ? 0.4 : -0.4), y = (i & 2 ? 0.8 : 0.0), z = (i & 4 ? 0.4 : -0.4);
        v[i] = X(c, 2.2 + ca * x + sa * z, y, 0.9 - sa * x + ca * z);
    }
    for (i = 0; i < 6; i++) {
        rt_vec3 t1[3], t2[3];
        t1[0] = v[q[i][0]]; t1[1] = v[q[i][1]]; t1[2] = v[q[i][2]];
        t2[0] = v[q[i][0]]; t2[1] = v[q[i][2]]; t2[2] = v[q[i][3]];
        if (rt_scene_add_triangle(s, t1, NULL, m) < 0 || rt_scene_add_triangle(s, t2, NULL, m) < 0) return -1;
    }
    return 0;
}

static int build(rt_scene *s, const stab_acne_cond *c, rt_camera *cam)
{
    rt_material ground = mat(0.7f, 0.25f, 0.15f), matte = mat(0.75f, 0.25f, 0.0f), mirror = mat(0.1f, 0.05f, 0.85f);
    int32_t mg, mm, mr, i;
    stab_mesh ico;
    rt_vec3 zero = {0, 0, 0}, up = {0, 1, 0}, white = {0.9f, 0.9f, 0.9f};
    if ((mg = rt_scene_add_material(s, &ground)) < 0 || (mm = rt_scene_add_material(s, &matte)) < 0 ||
        (mr = rt_scene_add_material(s, &mirror)) < 0)
        return -1;
    if (c->tri_floor) {
        rt_vec3 f1[3], f2[3];
        f1[0] = X(c, -60, 0, -60); f1[1] = X(c, 60, 0, 60); f1[2] = X(c, 60, 0, -60);
        f2[0] = X(c, -60, 0, -60); f2[1] = X(c, -60, 0, 60); f2[2] = X(c, 60, 0, 60);
        if (rt_scene_add_triangle(s, f1, NULL, mg) < 0 || rt_scene_add_triangle(s, f2, NULL, mg) < 0) return -1;
    } else if (rt_scene_add_plane(s, X(c, 0, 0, 0), up, mg) < 0) return -1;
    if (rt_scene_add_sphere(s, X(c, -1.2, 1.0, 0.0), (float)c->scale, mm, 0) < 0) return -1;
    if (rt_scene_add_sphere(s, X(c, 1.3, 0.7, -0.5), (float)(0.7 * c->scale), mr, 0) < 0) return -1;
    if (stab_mesh_icosphere(&ico, 2, zero, 0.5f) < 0) return -1;
    for (i = 0; i < ico.nf; i++) {
        rt_vec3 t[3];
        int k;
        for (k = 0; k < 3; k++) {
            rt_vec3 p = ico.v[ico.f[i][k]];
            t[k] = X(c, 0.4 + p.x, 0.5 + p.y, 1.4 + p.z);
        }
        if (rt_scene_add_triangle(s, t, NULL, mm) < 0) { stab_mesh_free(&ico); return -1; }
    }
    stab_mesh_free(&ico);
    if (add_cube(s, c, mm) < 0) return -1;
    /* Low light: long shadows and grazing shadow rays on the plane. */
    if (rt_scene_add_point_light(s, X(c, -5, 4, 3), white, RT_FALLOFF_NONE) < 0) return -1;
    {
        /* zoom > 1 moves the eye back along the view and narrows the fov
         * to frame the same picture: eye rays start far from the points
         * they hit. */
        double z = c->zoom > 1 ? c->zoom : 1;
        cam->from = X(c, 0.3 * z, 0.5 + 1.9 * z, 6.5 * z);
        cam->at = X(c, 0, 0.5, 0);
        cam->up = up;
        cam->fov = (float)(2.0 * atan(tan(21.0 * 3.14159265358979 / 180.0) / z) * 180.0 / 3.14159265358979);
    }
    cam->hither = 0;
    return rt_scene_commit(s);
}

int stab_acne_render(const stab_acne_cond *c, int mode, float eps, int w, int h, float *rgb, int32_t *ids)
{
    rt_capacity cap = {0};
    stab_scene ss;
    rt_camera cam = {0};
    rt_settings st;
    rt_image img;
    int x, y, rc = 0;
    memset(&cap, 0, sizeof cap);
    cap.materials = 3; cap.spheres = 2; cap.planes = 1; cap.triangles = 320 + 12 + 2; cap.lights = 1;
    if (stab_scene_new(&ss, &cap) < 0) return -1;
    if (build(ss.s, c, &cam) != RT_OK) { stab_scene_free(&ss); return -1; }
    rt_settings_default(&st);
    st.epsilon_mode = mode;
    st.epsilon = eps;
    st.max_depth = 3;
    img.width = w; img.height = h; img.pixels = rgb;
    if (rt_render(ss.s, &cam, &st, &img, NULL) != RT_OK) rc = -1;
    for (y = 0; y < h && rc == 0; y++)
        for (x = 0; x < w; x++) {
            rt_hit hit;
            if (rt_pick(ss.s, &cam, w, h, x, y, &hit) < 0) { rc = -1; break; }
            ids[y * w + x] = hit.object;
        }
    stab_scene_free(&ss);
    return rc;
}

static float maxdiff(const float *a, const float *b)
{
    float d = 0;
    int k;
    for (k = 0; k < 3; k++) {
        if (!(fabsf(a[k] - b[k]) <= d)) d = fabsf(a[k] - b[k]);
        if (b[k] != b[k]) d = 1e30f;
    }
    return d;
}

void stab_acne_compare(const float *ref, const int32_t *ref_ids, const float *img, const int32_t *ids,
                       int w, int h, stab_acne_result *r, unsigned char *mask)
{
    long i, n = (long)w * h;
    memset(r, 0, sizeof *r);
    r->nonfinite = stab_nonfinite(img, n);
    for (i = 0; i < n; i++) {
        const float *a = ref + 3 * i, *b = img + 3 * i;
        int m = 0;
        if (ref_ids[i] != ids[i]) { r->silhouette++; m = 3; }
        else {
            r->compared++;
            if (maxdiff(a, b) > STAB_ACNE_TOL) {
                /* A shadow or reflection edge that moved by under a pixel
                 * leaves the new colour next door in the reference. */
                int x = (int)(i % w), y = (int)(i / w), dx, dy, near = 0;
                for (dy = -1; dy <= 1 && !near; dy++)
                    for (dx = -1; dx <= 1; dx++) {
                        int xx = x + dx, yy = y + dy;
                        if ((dx || dy) && xx >= 0 && yy >= 0 && xx < w && yy < h &&
                            maxdiff(ref + 3 * ((long)yy * w + xx), b) <= STAB_ACNE_TOL) { near = 1; break; }
                    }
                if (near) { r->edge++; m = 4; }
                else if (b[0] + b[1] + b[2] < a[0] + a[1] + a[2]) { r->acne++; m = 1; }
                else { r->leaks++; m = 2; }
            }
        }
        if (mask) mask[i] = (unsigned char)m;
    }
}

int stab_acne_conditions(stab_acne_cond *c, int max)
{
    /* scale, shift, zoom, triangle floor */
    static const double rows[][4] = {
        {1e-4, 0, 0, 0}, {1e-2, 0, 0, 0}, {1, 0, 0, 0}, {1e2, 0, 0, 0}, {1e4, 0, 0, 0}, {1e6, 0, 0, 0},
        {1e2, 1e5, 0, 0}, {1e4, 1e5, 0, 0}, {1e-3, 0, 30, 0}, {1, 0, 30, 0}, {1e3, 0, 30, 0},
        {1e-4, 0, 0, 1}, {1e4, 0, 0, 1}, {1, 0, 30, 1}};
    int i, n = (int)(sizeof rows / sizeof rows[0]);
    for (i = 0; i < n && i < max; i++) {
        c[i].scale = rows[i][0]; c[i].shift = rows[i][1]; c[i].zoom = rows[i][2]; c[i].quantize = 0;
        c[i].tri_floor = rows[i][3] != 0;
    }
    return i;
}

void stab_acne_reference(const stab_acne_cond *c, stab_acne_cond *ref)
{
    *ref = *c;
    if (c->shift != 0) ref->quantize = 1;
    else ref->scale = 1;
}
