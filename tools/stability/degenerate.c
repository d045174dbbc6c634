/* degenerate.c -- case 6: degenerate geometry and non-finite values.  Each
 * probe states the documented result (an error from the add, the loader
 * or rt_render_check, or a defined image) and checks it; none may crash,
 * hang or leave a NaN pixel. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cases.h"

#define PW 24
#define PH 18

typedef struct { stab_scene ss; int32_t mat, mat2; rt_camera cam; } fixture;

static int v_finite_(rt_vec3 a) { return isfinite(a.x) && isfinite(a.y) && isfinite(a.z); }

static rt_vec3 V3(float x, float y, float z)
{
    rt_vec3 r;
    r.x = x; r.y = y; r.z = z;
    return r;
}

static int fx_new(fixture *f)
{
    rt_capacity cap = {0};
    rt_material m;
    memset(&cap, 0, sizeof cap);
    cap.materials = 4; cap.spheres = 4200; cap.planes = 4; cap.triangles = 8; cap.polygons = 2;
    cap.polygon_vertices = 16; cap.cones = 2; cap.lights = 4;
    if (stab_scene_new(&f->ss, &cap) < 0) return -1;
    rt_material_default(&m);
    f->mat = rt_scene_add_material(f->ss.s, &m);
    m.diffuse = V3(0.2f, 0.7f, 0.3f);
    f->mat2 = rt_scene_add_material(f->ss.s, &m);
    memset(&f->cam, 0, sizeof f->cam);
    f->cam.from = V3(0, 1, 5); f->cam.up = V3(0, 1, 0); f->cam.fov = 50;
    return 0;
}

/* Renders (committing first); the status, and NaN/Inf pixels in *bad.
 * rgb (may be NULL) gets the image, PW * PH * 3 floats. */
static rt_status fx_render(fixture *f, long *bad, float *rgb)
{
    static float buf[PW * PH * 3];
    rt_image img;
    rt_settings st;
    rt_status e;
    *bad = 0;
    if ((e = rt_scene_commit(f->ss.s)) != RT_OK) return e;
    rt_settings_default(&st);
    img.width = PW; img.height = PH; img.pixels = rgb ? rgb : buf;
    e = rt_render(f->ss.s, &f->cam, &st, &img, NULL);
    if (e == RT_OK) *bad = stab_nonfinite(img.pixels, PW * PH);
    return e;
}

static void got_status(stab_probe *p, rt_status e, const char *extra)
{
    snprintf(p->got, sizeof p->got, "%s%s", rt_status_string(e), extra ? extra : "");
    /* keep the name only ("RT_ERR_DEGENERATE: ..." -> "RT_ERR_DEGENERATE") */
    {
        char *c = strchr(p->got, ':');
        if (c && !extra) *c = 0;
    }
}

static void got_render(stab_probe *p, rt_status e, long bad)
{
    if (e != RT_OK) got_status(p, e, NULL);
    else snprintf(p->got, sizeof p->got, "rendered, %ld NaN/Inf pixels", bad);
}

/* An add that must fail with want and leave the scene unchanged. */
static void expect_add(stab_probe *p, fixture *f, int32_t r, rt_status want)
{
    rt_capacity before, after;
    rt_scene_counts(f->ss.s, &before, NULL);
    got_status(p, r < 0 ? r : RT_OK, NULL);
    rt_scene_counts(f->ss.s, &after, NULL);
    p->ok = r == want && memcmp(&before, &after, sizeof before) == 0;
}

int stab_degenerate(stab_probe *out, int max)
{
    int n = 0;
    fixture f;
    long bad = 0;   /* got_render reads it after a failed add too */
    rt_status e;
    float nanf_ = (float)NAN, inff = (float)INFINITY;
#define PROBE(in, ex) (n < max ? (out[n].input = (in), out[n].expect = (ex), out[n].ok = 0, out[n].got[0] = 0, &out[n++]) : NULL)
#define NEW() do { if (fx_new(&f) < 0) return -1; } while (0)
#define END() stab_scene_free(&f.ss)
    stab_probe *p;

    /* ---- zero and near-zero sizes */
    NEW();
    {
        rt_vec3 t[3] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
        if ((p = PROBE("triangle with collinear vertices", "RT_ERR_DEGENERATE"))) expect_add(p, &f, rt_scene_add_triangle(f.ss.s, t, NULL, f.mat), RT_ERR_DEGENERATE);
        t[2] = t[1];
        if ((p = PROBE("triangle with two equal vertices", "RT_ERR_DEGENERATE"))) expect_add(p, &f, rt_scene_add_triangle(f.ss.s, t, NULL, f.mat), RT_ERR_DEGENERATE);
    }
    {
        rt_vec3 q[4] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
        if ((p = PROBE("polygon of 4 collinear vertices", "RT_ERR_DEGENERATE"))) expect_add(p, &f, rt_scene_add_polygon(f.ss.s, q, 4, f.mat), RT_ERR_DEGENERATE);
    }
    if ((p = PROBE("sphere of radius 0", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_sphere(f.ss.s, V3(0, 0, 0), 0, f.mat, 0), RT_ERR_INVALID_ARG);
    if ((p = PROBE("sphere of radius -1", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_sphere(f.ss.s, V3(0, 0, 0), -1, f.mat, 0), RT_ERR_INVALID_ARG);
    if ((p = PROBE("cone with both radii 0", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_cone(f.ss.s, V3(0, 0, 0), 0, V3(0, 1, 0), 0, f.mat, 0), RT_ERR_INVALID_ARG);
    if ((p = PROBE("cone with base = apex", "RT_ERR_DEGENERATE"))) expect_add(p, &f, rt_scene_add_cone(f.ss.s, V3(0, 0, 0), 1, V3(0, 0, 0), 1, f.mat, 0), RT_ERR_DEGENERATE);
    if ((p = PROBE("plane with normal 0", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_plane(f.ss.s, V3(0, 0, 0), V3(0, 0, 0), f.mat), RT_ERR_INVALID_ARG);
    END();

    NEW();
    if ((p = PROBE("sphere of radius 1e-30 (r^2 underflows) and a sliver triangle 1e-7 high", "accepted; renders, no NaN"))) {
        rt_vec3 t[3] = {{-1, 0, 0}, {1, 0, 0}, {0, 1e-7f, 0}};
        int32_t a = rt_scene_add_sphere(f.ss.s, V3(0, 1, 0), 1e-30f, f.mat, 0);
        int32_t b = rt_scene_add_triangle(f.ss.s, t, NULL, f.mat);
        e = a < 0 ? a : b < 0 ? b : fx_render(&f, &bad, NULL);
        got_render(p, e, bad);
        p->ok = e == RT_OK && bad == 0;
    }
    END();

    /* ---- huge values: squares overflow float */
    NEW();
    if ((p = PROBE("triangle with coordinates 1e20 (cross product overflows)", "an add error, or renders with no NaN"))) {
        rt_vec3 t[3] = {{-1e20f, -1e20f, -3e20f}, {1e20f, -1e20f, -3e20f}, {0, 1e20f, -3e20f}};
        int32_t a = rt_scene_add_triangle(f.ss.s, t, NULL, f.mat);
        rt_scene_add_point_light(f.ss.s, V3(0, 5, 5), V3(1, 1, 1), RT_FALLOFF_NONE);
        e = a < 0 ? a : fx_render(&f, &bad, NULL);
        got_render(p, e, bad);
        p->ok = (a < 0) || (e == RT_OK && bad == 0);
    }
    END();
    NEW();
    if ((p = PROBE("sphere of radius 1e20 around the camera (r^2 overflows)", "an add error, or renders with no NaN"))) {
        int32_t a = rt_scene_add_sphere(f.ss.s, V3(0, 0, 0), 1e20f, f.mat, 0);
        rt_scene_add_point_light(f.ss.s, V3(0, 5, 5), V3(1, 1, 1), RT_FALLOFF_NONE);
        e = a < 0 ? a : fx_render(&f, &bad, NULL);
        got_render(p, e, bad);
        p->ok = (a < 0) || (e == RT_OK && bad == 0);
    }
    END();

    /* ---- coincident surfaces */
    {
        static float one[PW * PH * 3], two_a[PW * PH * 3], two_b[PW * PH * 3], both[PW * PH * 3];
        int k;
        for (k = 0; k < 3; k++) {
            static const char *names[3] = {"two coincident spheres, different materials",
                                           "two coincident triangles, different materials",
                                           "a triangle lying in a plane, different materials"};
            float *dst[3] = {two_a, two_b, both};
            int j, mismatch = 0;
            long bads = 0;
            rt_status es = RT_OK;
            p = PROBE(names[k], "each pixel shows one of the two surfaces, lit as alone (no acne between them)");
            /* dst 0: first surface alone, 1: second alone, 2: both */
            for (j = 0; j < 3; j++) {
                rt_vec3 t[3] = {{-1.5f, 0, -1.5f}, {1.5f, 0, -1.5f}, {0, 0, 1.5f}};
                NEW();
                rt_scene_add_point_light(f.ss.s, V3(1, 4, 3), V3(1, 1, 1), RT_FALLOFF_NONE);
                if (k == 0) {
                    if (j != 1) rt_scene_add_sphere(f.ss.s, V3(0, 0.5f, 0), 1, f.mat, 0);
                    if (j != 0) rt_scene_add_sphere(f.ss.s, V3(0, 0.5f, 0), 1, f.mat2, 0);
                } else if (k == 1) {
                    if (j != 1) rt_scene_add_triangle(f.ss.s, t, NULL, f.mat);
                    if (j != 0) rt_scene_add_triangle(f.ss.s, t, NULL, f.mat2);
                } else {
                    if (j != 1) rt_scene_add_triangle(f.ss.s, t, NULL, f.mat);
                    if (j != 0) rt_scene_add_plane(f.ss.s, V3(0, 0, 0), V3(0, 1, 0), f.mat2);
                }
                e = fx_render(&f, &bad, dst[j]);
                if (e != RT_OK) es = e;
                bads += bad;
                END();
            }
            (void)one;
            for (j = 0; j < PW * PH; j++) {
                int c, ma = 1, mb = 1;
                for (c = 0; c < 3; c++) {
                    if (fabsf(both[3 * j + c] - two_a[3 * j + c]) > 1e-4f) ma = 0;
                    if (fabsf(both[3 * j + c] - two_b[3 * j + c]) > 1e-4f) mb = 0;
                }
                /* the plane extends past the triangle: there only b applies */
                if (!ma && !mb) mismatch++;
            }
            if (p) {
                if (es != RT_OK) got_status(p, es, NULL);
                else snprintf(p->got, sizeof p->got, "%d pixels match neither, %ld NaN/Inf", mismatch, bads);
                p->ok = es == RT_OK && mismatch == 0 && bads == 0;
            }
        }
    }

    /* ---- lights and cameras in odd places */
    {
        static float lit[PW * PH * 3], dark[PW * PH * 3];
        int j, diff = 0;
        long b1 = 0, b2 = 0;
        p = PROBE("point light inside an opaque sphere over a plane", "outside, the image equals the scene with no light");
        for (j = 0; j < 2; j++) {
            NEW();
            rt_scene_add_plane(f.ss.s, V3(0, 0, 0), V3(0, 1, 0), f.mat);
            rt_scene_add_sphere(f.ss.s, V3(0, 1, 0), 0.8f, f.mat2, 0);
            if (j == 0) rt_scene_add_point_light(f.ss.s, V3(0.1f, 1.1f, 0), V3(1, 1, 1), RT_FALLOFF_NONE);
            e = fx_render(&f, j ? &b2 : &b1, j ? dark : lit);
            END();
        }
        for (j = 0; j < PW * PH * 3; j++) if (fabsf(lit[j] - dark[j]) > 1e-6f) diff++;
        if (p) {
            snprintf(p->got, sizeof p->got, "%d channels differ, %ld NaN/Inf", diff, b1 + b2);
            p->ok = diff == 0 && b1 + b2 == 0;
        }
    }
    NEW();
    if ((p = PROBE("point light exactly on the plane it lights", "renders, no NaN"))) {
        rt_scene_add_plane(f.ss.s, V3(0, 0, 0), V3(0, 1, 0), f.mat);
        rt_scene_add_point_light(f.ss.s, V3(0, 0, 0), V3(1, 1, 1), RT_FALLOFF_QUADRATIC);
        e = fx_render(&f, &bad, NULL);
        got_render(p, e, bad);
        p->ok = e == RT_OK && bad == 0;
    }
    END();
    NEW();
    if ((p = PROBE("camera inside an opaque sphere, light inside too", "every pixel sees the inner side, no NaN"))) {
        int x, y, miss = 0;
        int32_t id = rt_scene_add_sphere(f.ss.s, V3(0, 1, 4), 3, f.mat, 0);
        rt_scene_add_point_light(f.ss.s, V3(0, 2, 4), V3(1, 1, 1), RT_FALLOFF_NONE);
        e = fx_render(&f, &bad, NULL);
        for (y = 0; y < PH && e == RT_OK; y++)
            for (x = 0; x < PW; x++) {
                rt_hit h;
                rt_pick(f.ss.s, &f.cam, PW, PH, x, y, &h);
                if (h.object != id || !h.inside) miss++;
            }
        if (e == RT_OK) snprintf(p->got, sizeof p->got, "%d pixels not on the inside, %ld NaN/Inf", miss, bad);
        else got_status(p, e, NULL);
        p->ok = e == RT_OK && bad == 0 && miss == 0;
    }
    END();

    /* ---- cameras rt_render_check must refuse */
    {
        static const char *names[6] = {"camera up parallel to the view direction", "camera up = 0", "camera from = at",
                                       "camera fov 0", "camera fov 180", "camera from NaN"};
        int k;
        for (k = 0; k < 6; k++) {
            char msg[160];
            rt_image img;
            rt_settings st;
            static float px[PW * PH * 3];
            NEW();
            p = PROBE(names[k], "RT_ERR_INVALID_ARG from rt_render_check and rt_render, with a message");
            rt_scene_commit(f.ss.s);
            if (k == 0) f.cam.up = V3(0, -2, -10);
            if (k == 1) f.cam.up = V3(0, 0, 0);
            if (k == 2) f.cam.at = f.cam.from;
            if (k == 3) f.cam.fov = 0;
            if (k == 4) f.cam.fov = 180;
            if (k == 5) f.cam.from.x = nanf_;
            rt_settings_default(&st);
            img.width = PW; img.height = PH; img.pixels = px;
            msg[0] = 0;
            e = rt_render_check(f.ss.s, &f.cam, &st, &img, msg, sizeof msg);
            if (p) {
                snprintf(p->got, sizeof p->got, "%.60s", msg[0] ? msg : rt_status_string(e));
                p->ok = e == RT_ERR_INVALID_ARG && msg[0] && rt_render(f.ss.s, &f.cam, &st, &img, NULL) == RT_ERR_INVALID_ARG;
            }
            END();
        }
    }

    /* ---- NaN and Inf in every add */
    NEW();
    {
        rt_vec3 t[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, q[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
        rt_material m;
        rt_light l;
        if ((p = PROBE("sphere centre NaN", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_sphere(f.ss.s, V3(nanf_, 0, 0), 1, f.mat, 0), RT_ERR_INVALID_ARG);
        if ((p = PROBE("sphere radius Inf", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_sphere(f.ss.s, V3(0, 0, 0), inff, f.mat, 0), RT_ERR_INVALID_ARG);
        if ((p = PROBE("plane normal NaN", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_plane(f.ss.s, V3(0, 0, 0), V3(0, nanf_, 0), f.mat), RT_ERR_INVALID_ARG);
        if ((p = PROBE("plane point Inf", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_plane(f.ss.s, V3(0, inff, 0), V3(0, 1, 0), f.mat), RT_ERR_INVALID_ARG);
        t[1].y = inff;
        if ((p = PROBE("triangle vertex Inf", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_triangle(f.ss.s, t, NULL, f.mat), RT_ERR_INVALID_ARG);
        t[1].y = 0;
        {
            rt_vec3 nn[3] = {{0, 0, 1}, {0, 0, nanf_}, {0, 0, 1}};
            if ((p = PROBE("triangle vertex normal NaN", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_triangle(f.ss.s, t, nn, f.mat), RT_ERR_INVALID_ARG);
        }
        q[2].x = nanf_;
        if ((p = PROBE("polygon vertex NaN", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_polygon(f.ss.s, q, 4, f.mat), RT_ERR_INVALID_ARG);
        if ((p = PROBE("cone radius NaN", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_cone(f.ss.s, V3(0, 0, 0), nanf_, V3(0, 1, 0), 1, f.mat, 0), RT_ERR_INVALID_ARG);
        rt_material_default(&m);
        m.diffuse.y = nanf_;
        if ((p = PROBE("material diffuse NaN", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_material(f.ss.s, &m), RT_ERR_INVALID_ARG);
        rt_material_default(&m);
        m.transmissive = V3(1, 1, 1); m.ior = nanf_;
        if ((p = PROBE("material ior NaN", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_material(f.ss.s, &m), RT_ERR_INVALID_ARG);
        if ((p = PROBE("point light position NaN", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_point_light(f.ss.s, V3(0, nanf_, 0), V3(1, 1, 1), 0), RT_ERR_INVALID_ARG);
        if ((p = PROBE("point light colour Inf", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_point_light(f.ss.s, V3(0, 1, 0), V3(inff, 1, 1), 0), RT_ERR_INVALID_ARG);
        memset(&l, 0, sizeof l);
        l.kind = RT_LIGHT_DIRECTIONAL; l.color = V3(1, 1, 1);
        if ((p = PROBE("directional light direction 0", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_add_light(f.ss.s, &l), RT_ERR_INVALID_ARG);
        if ((p = PROBE("background NaN", "RT_ERR_INVALID_ARG"))) expect_add(p, &f, rt_scene_set_background(f.ss.s, V3(nanf_, 0, 0)), RT_ERR_INVALID_ARG);
    }
    END();
    {
        static const char *texts[3] = {"s 0 0 0 nan\n", "s 0 0 0 inf\n", "s 1e39 0 0 1\n"};
        static const char *names[3] = {"NFF sphere radius `nan`", "NFF sphere radius `inf`", "NFF coordinate 1e39 (past float)"};
        int k;
        for (k = 0; k < 3; k++) {
            rt_capacity cap = {0};
            char err[128];
            rt_status e2;
            NEW();
            p = PROBE(names[k], "RT_ERR_PARSE with a line number, from both passes; scene unchanged");
            err[0] = 0;
            e = rt_nff_capacity(texts[k], strlen(texts[k]), &cap, err, sizeof err);
            /* the loading pass must refuse it too, on its own */
            e2 = rt_load_nff(f.ss.s, texts[k], strlen(texts[k]), "x.nff", 0, NULL, NULL);
            if (p) {
                rt_capacity used = {0};
                rt_scene_counts(f.ss.s, &used, NULL);
                snprintf(p->got, sizeof p->got, "%.70s", rt_scene_last_error(f.ss.s));
                p->ok = e == RT_ERR_PARSE && e2 == RT_ERR_PARSE && used.spheres == 0 && err[0];
            }
            END();
        }
    }
    {
        static const char *names[2] = {"settings epsilon NaN", "settings max_depth 65"};
        int k;
        for (k = 0; k < 2; k++) {
            rt_settings st;
            rt_image img;
            static float px[PW * PH * 3];
            NEW();
            rt_scene_commit(f.ss.s);
            p = PROBE(names[k], "RT_ERR_RANGE from rt_render_check");
            rt_settings_default(&st);
            if (k == 0) st.epsilon = nanf_;
            else st.max_depth = RT_MAX_DEPTH + 1;
            img.width = PW; img.height = PH; img.pixels = px;
            e = rt_render_check(f.ss.s, &f.cam, &st, &img, NULL, 0);
            if (p) { got_status(p, e, NULL); p->ok = e == RT_ERR_RANGE; }
            END();
        }
    }

    /* ---- queries with bad rays */
    NEW();
    rt_scene_add_sphere(f.ss.s, V3(0, 0, 0), 1, f.mat, 0);
    rt_scene_commit(f.ss.s);
    {
        rt_ray r;
        rt_hit h;
        r.origin = V3(0, 0, 5); r.dir = V3(0, 0, -1);
        if ((p = PROBE("rt_intersect with tmin NaN", "RT_ERR_INVALID_ARG or a miss"))) {
            e = rt_intersect(f.ss.s, &r, nanf_, INFINITY, &h);
            got_status(p, e, NULL);
            p->ok = e == RT_ERR_INVALID_ARG || e == RT_MISS;
        }
        r.dir = V3(0, 0, 0);
        if ((p = PROBE("rt_intersect with direction 0", "RT_ERR_INVALID_ARG or a miss"))) {
            e = rt_intersect(f.ss.s, &r, 0, INFINITY, &h);
            got_status(p, e, NULL);
            p->ok = e == RT_ERR_INVALID_ARG || e == RT_MISS;
        }
        r.dir = V3(0, 0, -1); r.origin.x = nanf_;
        if ((p = PROBE("rt_intersect with origin NaN", "RT_ERR_INVALID_ARG or a miss"))) {
            e = rt_intersect(f.ss.s, &r, 0, INFINITY, &h);
            got_status(p, e, NULL);
            p->ok = e == RT_ERR_INVALID_ARG || e == RT_MISS;
        }
        r.origin = V3(0, 1, 5);
        if ((p = PROBE("ray exactly tangent to a sphere", "a hit at t = 5 or a miss, no NaN"))) {
            e = rt_intersect(f.ss.s, &r, 0, INFINITY, &h);
            snprintf(p->got, sizeof p->got, "%s, t = %g", e == RT_HIT ? "hit" : e == RT_MISS ? "miss" : "error", (double)h.t);
            p->ok = e == RT_MISS || (e == RT_HIT && fabsf(h.t - 5) < 1e-3f && v_finite_(h.normal));
        }
    }
    END();

    /* ---- many identical primitives: the BVH must not recurse forever */
    NEW();
    if ((p = PROBE("4096 identical spheres", "commit and render succeed, no NaN"))) {
        int k;
        for (k = 0; k < 4096; k++) rt_scene_add_sphere(f.ss.s, V3(0, 0.5f, 0), 1, f.mat, 0);
        rt_scene_add_point_light(f.ss.s, V3(1, 4, 3), V3(1, 1, 1), RT_FALLOFF_NONE);
        e = fx_render(&f, &bad, NULL);
        got_render(p, e, bad);
        p->ok = e == RT_OK && bad == 0;
    }
    END();
#undef PROBE
#undef NEW
#undef END
    return n;
}
