/* check_nff.c -- the NFF loader on hand-written snippets, through the
 * public API only: every entity is loaded and then checked where it must
 * be (rt_intersect hits where the formula says, rt_pick, 1x1 renders whose
 * value the shading formula gives), and every malformed input must fail
 * with a message naming the line and leave the scene as it was. */
#include "check_util.h"


/* A scene sized for text by the counting pass, with room for `extra` more
 * of everything (so tests can add objects of their own first). */
static rt_scene *scene_for(const char *text, size_t len, uint32_t extra)
{
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    char err[256];
    ck_assert_msg(rt_nff_capacity(text, len, &cap, err, sizeof err) == RT_OK, "capacity: %s", err);
    cap.materials += extra; cap.spheres += extra; cap.planes += extra; cap.triangles += extra;
    cap.normals += extra; cap.polygons += extra; cap.polygon_vertices += 8 * extra; cap.cones += extra;
    cap.lights += extra;
    ck_assert_uint_le(rt_scene_bytes(&cap), sizeof test_block);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    return s;
}

/* Loads text (spd light rule as given), commits, and returns the scene. */
static rt_scene *load_ok(const char *text, int32_t spd, rt_camera *cam, rt_nff_info *info)
{
    rt_scene *s = scene_for(text, strlen(text), 0);
    rt_status e = rt_load_nff(s, text, strlen(text), "t.nff", spd, cam, info);
    ck_assert_msg(e == RT_OK, "load: %s", rt_scene_last_error(s));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    return s;
}

static rt_hit shoot(const rt_scene *s, rt_vec3 o, rt_vec3 d, rt_status want)
{
    rt_ray r;
    rt_hit h;
    r.origin = o;
    r.dir = d;
    ck_assert_int_eq(rt_intersect(s, &r, 0, INFINITY, &h), want);
    return h;
}

/* One pixel through the centre of the view (normal mode, default settings). */
static rt_vec3 render_centre(const rt_scene *s, const rt_camera *cam)
{
    rt_settings st;
    rt_image img;
    float px[3];
    rt_settings_default(&st);
    img.width = img.height = 1;
    img.pixels = px;
    ck_assert_int_eq(rt_render(s, cam, &st, &img, NULL), RT_OK);
    return V(px[0], px[1], px[2]);
}

static void assert_rgb(rt_vec3 got, float r, float g, float b, float tol)
{
    ck_assert_msg(fabsf(got.x - r) <= tol && fabsf(got.y - g) <= tol && fabsf(got.z - b) <= tol,
                  "got (%g %g %g), expected (%g %g %g)", (double)got.x, (double)got.y, (double)got.z,
                  (double)r, (double)g, (double)b);
}

static float angle_between(rt_vec3 a, rt_vec3 b)
{
    float d = a.x * b.x + a.y * b.y + a.z * b.z;
    float la = sqrtf(a.x * a.x + a.y * a.y + a.z * a.z), lb = sqrtf(b.x * b.x + b.y * b.y + b.z * b.z);
    return acosf(d / (la * lb)) * 180.0f / (float)PI;
}

/* ------------------------------------------------------------------ v */

static const char *view_text =
    "v\n"
    "from 1 2 10\n"
    "at 1 2 0\n"
    "up 0 1 1\n"          /* not orthogonal to the view: only a hint */
    "angle 40\n"
    "hither 0.5\n"
    "resolution 320 200\n";

START_TEST(view_all_six_lines)
{
    rt_camera cam = {0};
    rt_nff_info info;
    rt_scene *s;
    rt_ray r;
    float tmin;
    memset(&cam, 0, sizeof cam);
    s = load_ok(view_text, 0, &cam, &info);
    ck_assert_int_eq(info.has_view, 1);
    ck_assert_int_eq(info.width, 320);
    ck_assert_int_eq(info.height, 200);
    ck_assert_int_eq(info.objects, 0);
    ck_assert_int_eq(info.lights, 0);
    ck_assert_int_eq(info.line, 0);
    ck_assert_float_eq(cam.from.x, 1); ck_assert_float_eq(cam.from.y, 2); ck_assert_float_eq(cam.from.z, 10);
    ck_assert_float_eq(cam.at.z, 0);
    ck_assert_float_eq(cam.up.y, 1); ck_assert_float_eq(cam.up.z, 1);
    ck_assert_float_eq(cam.fov, 40);
    ck_assert_float_eq(cam.hither, 0.5f);
    /* angle spans the centres of the outermost rows: for 5 rows the top
     * row's centre (y = 0.5) is 20 degrees above the axis; up = (0 1 1)
     * with the view along -z means screen-up is +y. */
    ck_assert_int_eq(rt_camera_ray(&cam, 5, 5, 2.5f, 0.5f, &r, &tmin), RT_OK);
    ck_assert_float_eq_tol(angle_between(r.dir, V(0, 0, -1)), 20.0f, 1e-3f);
    ck_assert_float_eq_tol(r.dir.x, 0.0f, 1e-6f);
    ck_assert_float_gt(r.dir.y, 0.0f);
    /* Bottom row: 20 degrees below; columns span the same pitch (square
     * pixels): the leftmost of 5 columns is 20 degrees to the left. */
    ck_assert_int_eq(rt_camera_ray(&cam, 5, 5, 2.5f, 4.5f, &r, &tmin), RT_OK);
    ck_assert_float_eq_tol(angle_between(r.dir, V(0, 0, -1)), 20.0f, 1e-3f);
    ck_assert_float_lt(r.dir.y, 0.0f);
    ck_assert_int_eq(rt_camera_ray(&cam, 5, 5, 0.5f, 2.5f, &r, &tmin), RT_OK);
    ck_assert_float_eq_tol(angle_between(r.dir, V(0, 0, -1)), 20.0f, 1e-3f);
    ck_assert_float_lt(r.dir.x, 0.0f);
    /* hither is the eye ray's tMin along the view axis. */
    ck_assert_int_eq(rt_camera_ray(&cam, 5, 5, 2.5f, 2.5f, &r, &tmin), RT_OK);
    ck_assert_float_eq_tol(tmin, 0.5f, 1e-6f);
    (void)s;
}
END_TEST

/* hither really clips: a red sphere 1.5..2.5 in front of the eye before
 * a green square; hither 0 sees red, 2 sees the sphere's inside (still red,
 * inside), 3 sees green.  Checked by rt_pick and by a render. */
START_TEST(hither_is_eye_tmin)
{
    static const double hithers[3] = {0, 2, 3};
    int i;
    for (i = 0; i < 3; i++) {
        char text[512];
        rt_camera cam = {0};
        rt_scene *s;
        rt_hit h;
        rt_vec3 c;
        snprintf(text, sizeof text,
                 "v\nfrom 0 0 10\nat 0 0 0\nup 0 1 0\nangle 30\nhither %g\nresolution 1 1\n"
                 "l 0 0 20\n"
                 "f 1 0 0 1 0 0 0 1\ns 0 0 8 0.5\n"
                 "f 0 1 0 1 0 0 0 1\np 4\n-5 -5 0\n5 -5 0\n5 5 0\n-5 5 0\n", hithers[i]);
        s = load_ok(text, 0, &cam, NULL);
        ck_assert_int_eq(rt_pick(s, &cam, 1, 1, 0, 0, &h), RT_HIT);
        if (i == 0) { ck_assert_int_eq(h.object, 0); ck_assert_float_eq_tol(h.t, 1.5f, 1e-5f); ck_assert_int_eq(h.inside, 0); }
        if (i == 1) { ck_assert_int_eq(h.object, 0); ck_assert_float_eq_tol(h.t, 2.5f, 1e-5f); ck_assert_int_eq(h.inside, 1); }
        if (i == 2) { ck_assert_int_eq(h.object, 1); ck_assert_float_eq_tol(h.t, 10.0f, 1e-5f); }
        c = render_centre(s, &cam);
        if (i < 2) { ck_assert_float_gt(c.x, 0.05f); ck_assert_float_eq(c.y, 0.0f); }
        else { ck_assert_float_eq(c.x, 0.0f); ck_assert_float_gt(c.y, 0.05f); }
    }
}
END_TEST

/* ------------------------------------------------------------------ b, l */

/* The floor z = 0 seen straight down from (0 0 5), white matte
 * (f 1 1 1 1 0 0 0 1: kd = ka = 1), lights straight above: the centre
 * pixel is La + sum of light intensities (n.l = 1, no falloff). */
static rt_vec3 floor_with_lights(const char *lights, int32_t spd)
{
    char text[1024];
    rt_camera cam = {0};
    rt_scene *s;
    snprintf(text, sizeof text,
             "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 30\nhither 0\nresolution 1 1\n%s"
             "f 1 1 1 1 0 0 0 1\np 4\n-9 -9 0\n9 -9 0\n9 9 0\n-9 9 0\n", lights);
    s = load_ok(text, spd, &cam, NULL);
    return render_centre(s, &cam);
}

START_TEST(light_intensity_ours)
{
    float r3 = 1.0f / sqrtf(3.0f);
    /* Ours: uncoloured lights 1/sqrt(n) each, ambient 0.1. */
    assert_rgb(floor_with_lights("l 0 0 10\n", 0), 1.1f, 1.1f, 1.1f, 1e-4f);
    assert_rgb(floor_with_lights("l 0 0 10\nl 0 0 20\nl 0 0 30\nl 0 0 40\n", 0), 2.1f, 2.1f, 2.1f, 1e-4f);
    /* A coloured light keeps its colour; n counts every light. */
    assert_rgb(floor_with_lights("l 0 0 10\nl 0 0 12 0.2 0.4 0.6\nl 0 0 14\n", 0),
               0.1f + 2 * r3 + 0.2f, 0.1f + 2 * r3 + 0.4f, 0.1f + 2 * r3 + 0.6f, 1e-4f);
}
END_TEST

START_TEST(light_intensity_spd)
{
    /* SPD: sqrt(n)/(2n) for every uncoloured light and for the ambient. */
    assert_rgb(floor_with_lights("l 0 0 10\n", 1), 1.0f, 1.0f, 1.0f, 1e-4f);
    assert_rgb(floor_with_lights("l 0 0 10\nl 0 0 20\nl 0 0 30\nl 0 0 40\n", 1), 1.25f, 1.25f, 1.25f, 1e-4f);
    assert_rgb(floor_with_lights("l 0 0 10 0.2 0.4 0.6\n", 1), 0.7f, 0.9f, 1.1f, 1e-4f);
}
END_TEST

START_TEST(background)
{
    rt_camera cam = {0};
    rt_scene *s = load_ok("b 0.25 0.5 0.75\nv\nfrom 0 0 0\nat 0 0 1\nup 0 1 0\nangle 45\nhither 0\n"
                          "resolution 4 4\nl 0 0 -10\ns 0 0 -5 1\n", 0, &cam, NULL);
    /* The view misses the sphere behind the eye: background. */
    assert_rgb(render_centre(s, &cam), 0.25f, 0.5f, 0.75f, 0);
}
END_TEST

/* ------------------------------------------------------------------ f */

/* f r g b Kd Ks Shine T ior: diffuse = ambient = Kd (r g b). */
START_TEST(fill_diffuse_is_kd_times_colour)
{
    rt_vec3 c;
    char text[512];
    rt_camera cam = {0};
    snprintf(text, sizeof text, "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 30\nhither 0\nresolution 1 1\n"
             "l 0 0 10\nf 0.5 0.25 1 0.8 0 0 0 1\np 4\n-9 -9 0\n9 -9 0\n9 9 0\n-9 9 0\n");
    c = render_centre(load_ok(text, 0, &cam, NULL), &cam);
    /* ka La + kd (n.l) = 0.1 kd + kd */
    assert_rgb(c, 1.1f * 0.4f, 1.1f * 0.2f, 1.1f * 0.8f, 1e-4f);
}
END_TEST

/* specular = Ks with exponent Shine, reflective = Ks.  Light at 45
 * degrees: v.r = cos 45, so the highlight is Ks cos^4 45 = Ks / 4; the
 * mirror ray goes straight up to the background. */
START_TEST(fill_specular_shininess_and_mirror)
{
    rt_vec3 c;
    rt_camera cam = {0};
    c = render_centre(load_ok("b 0.2 0.4 0.6\nv\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 30\nhither 0\nresolution 1 1\n"
                              "l 0 10 10\nf 1 1 1 0 0.5 4 0 1\np 4\n-9 -9 0\n9 -9 0\n9 9 0\n-9 9 0\n",
                              0, &cam, NULL), &cam);
    assert_rgb(c, 0.125f + 0.5f * 0.2f, 0.125f + 0.5f * 0.4f, 0.125f + 0.5f * 0.6f, 1e-4f);
}
END_TEST

/* transmissive = T, ior bends the ray by Snell's law: looking down at 45
 * degrees through a glass sheet at z = 0, the refracted ray reaches
 * z = -1 at x = 1 + tan(asin(sin 45 / ior)): 1.5345 for ior 1.5 (red
 * receiver) and 2 for ior 1 (green).  ior 0 with T > 0 is an error
 * (see the error table). */
static rt_vec3 through_glass(const char *ior)
{
    char text[1024];
    rt_camera cam = {0};
    snprintf(text, sizeof text,
             "v\nfrom 0 0 1\nat 1 0 0\nup 0 0 1\nangle 10\nhither 0\nresolution 1 1\n"
             "l 1 0 -10\n"
             "f 1 1 1 0 0 0 1 %s\np 4\n0.5 -1 0\n1.5 -1 0\n1.5 1 0\n0.5 1 0\n"
             "f 1 0 0 1 0 0 0 0\np 4\n1.2 -1 -1\n1.8 -1 -1\n1.8 1 -1\n1.2 1 -1\n"
             "f 0 1 0 1 0 0 0 0\np 4\n1.8 -1 -1\n2.6 -1 -1\n2.6 1 -1\n1.8 1 -1\n", ior);
    return render_centre(load_ok(text, 0, &cam, NULL), &cam);
}

START_TEST(fill_transmission_and_ior)
{
    /* Only the receiver's ambient, 0.1 x colour, reaches the eye. */
    assert_rgb(through_glass("1.5"), 0.1f, 0, 0, 1e-5f);
    assert_rgb(through_glass("1"), 0, 0.1f, 0, 1e-5f);
}
END_TEST

/* Objects before any f get a default material; ior 0 on an opaque f is
 * legal (real files do it). */
START_TEST(fill_defaults_and_ior_zero)
{
    rt_nff_info info;
    rt_scene *s = load_ok("s 0 0 0 1\nf 0.5 0.5 0.5 1 0 0 0 0\ns 5 0 0 1\n", 0, NULL, &info);
    rt_hit a = shoot(s, V(0, 0, 5), V(0, 0, -1), RT_HIT), b = shoot(s, V(5, 0, 5), V(0, 0, -1), RT_HIT);
    ck_assert_int_eq(info.objects, 2);
    ck_assert_int_ne(a.material, b.material);
}
END_TEST

/* ------------------------------------------------------------------ s */

START_TEST(spheres_and_negative_radius)
{
    rt_nff_info info;
    rt_scene *s = load_ok("f 1 1 1 1 0 0 0 1\ns 0 0 0 1\ns 10 0 0 -2\n", 0, NULL, &info);
    rt_hit h;
    ck_assert_int_eq(info.objects, 2);
    /* Outside visible: near side at t = 4. */
    h = shoot(s, V(-5, 0, 0), V(1, 0, 0), RT_HIT);
    ck_assert_int_eq(h.object, 0);
    ck_assert_int_eq(h.kind, RT_KIND_SPHERE);
    ck_assert_float_eq_tol(h.t, 4.0f, 1e-5f);
    ck_assert_float_eq_tol(h.normal.x, -1.0f, 1e-5f);
    /* Negative radius (centre x = 10, radius 2): only the inside is seen,
     * so from x = 5 the far wall at x = 12 (t = 7) is the first hit. */
    h = shoot(s, V(5, 0, 0), V(1, 0, 0), RT_HIT);
    ck_assert_int_eq(h.object, 1);
    ck_assert_float_eq_tol(h.t, 7.0f, 1e-5f);
    ck_assert_int_eq(h.inside, 1);
    ck_assert_float_eq_tol(h.normal.x, -1.0f, 1e-5f);
    /* From its centre: radius 2. */
    h = shoot(s, V(10, 0, 0), V(0, 1, 0), RT_HIT);
    ck_assert_float_eq_tol(h.t, 2.0f, 1e-5f);
    ck_assert_int_eq(h.inside, 1);
}
END_TEST

/* ------------------------------------------------------------------ c */

START_TEST(cones_and_cylinders)
{
    rt_nff_info info;
    rt_capacity used = {0};
    size_t bytes;
    /* A cylinder in the two-line form, a cone in the one-line form (as
     * rings.nff writes it), an inside-visible cylinder. */
    rt_scene *s = load_ok("f 1 1 1 1 0 0 0 1\n"
                          "c\n0 0 0 1\n0 0 2 1\n"
                          "c 0 10 0 1 0 10 2 0.5\n"
                          "c\n0 20 0 -1\n0 20 2 -1\n", 0, NULL, &info);
    rt_hit h;
    ck_assert_int_eq(info.objects, 3);
    ck_assert_int_eq(rt_scene_counts(s, &used, &bytes), RT_OK);
    ck_assert_uint_eq(used.cones, 3);
    h = shoot(s, V(5, 0, 1), V(-1, 0, 0), RT_HIT);
    ck_assert_int_eq(h.kind, RT_KIND_CONE);
    ck_assert_float_eq_tol(h.t, 4.0f, 1e-5f);
    /* Cone radius at z = 1 is 0.75; the outward normal leans up by
     * atan(0.25) (gradient (1.5, 0, 0.375) normalised). */
    h = shoot(s, V(5, 10, 1), V(-1, 0, 0), RT_HIT);
    ck_assert_int_eq(h.object, 1);
    ck_assert_float_eq_tol(h.t, 4.25f, 1e-5f);
    ck_assert_float_eq_tol(h.normal.x, 1.5f / sqrtf(1.5f * 1.5f + 0.375f * 0.375f), 1e-5f);
    ck_assert_float_eq_tol(h.normal.z, 0.375f / sqrtf(1.5f * 1.5f + 0.375f * 0.375f), 1e-5f);
    /* No caps: above the cone's tip plane nothing. */
    shoot(s, V(5, 10, 2.5f), V(-1, 0, 0), RT_MISS);
    /* Inside visible: the near wall is not there, the far wall is. */
    h = shoot(s, V(5, 20, 1), V(-1, 0, 0), RT_HIT);
    ck_assert_int_eq(h.object, 2);
    ck_assert_float_eq_tol(h.t, 6.0f, 1e-5f);
    ck_assert_int_eq(h.inside, 1);
}
END_TEST

/* ------------------------------------------------------------------ p */

START_TEST(polygons_any_count_and_concave)
{
    rt_nff_info info;
    rt_capacity used = {0};
    size_t bytes;
    /* A triangle, a convex quad, and a concave L (a 2x2 square missing its
     * top-right quarter). */
    rt_scene *s = load_ok("f 1 1 1 1 0 0 0 1\n"
                          "p 3\n0 0 0\n1 0 0\n0 1 0\n"
                          "p 4\n10 0 0\n12 0 0\n12 2 0\n10 2 0\n"
                          "p 6\n20 0 0\n22 0 0\n22 1 0\n21 1 0\n21 2 0\n20 2 0\n", 0, NULL, &info);
    rt_hit h;
    ck_assert_int_eq(info.objects, 3);
    rt_scene_counts(s, &used, &bytes);
    /* However the library stores them (triangles: p 3 is one), the
     * counting pass reserved exactly that (load_ok sized the scene by it). */
    ck_assert_uint_ge(used.triangles, 1 + 2);
    h = shoot(s, V(0.2f, 0.2f, 1), V(0, 0, -1), RT_HIT);
    ck_assert_int_eq(h.object, 0);
    shoot(s, V(0.8f, 0.8f, 1), V(0, 0, -1), RT_MISS);
    /* The quad's two fan triangles are one object. */
    ck_assert_int_eq(shoot(s, V(11.5f, 0.5f, 1), V(0, 0, -1), RT_HIT).object, 1);
    ck_assert_int_eq(shoot(s, V(10.5f, 1.5f, 1), V(0, 0, -1), RT_HIT).object, 1);
    /* Concave: the three filled quarters hit, the missing one does not;
     * from below as well (two-sided). */
    h = shoot(s, V(20.5f, 0.5f, 1), V(0, 0, -1), RT_HIT);
    ck_assert_int_eq(h.object, 2);
    ck_assert_float_eq_tol(h.t, 1.0f, 1e-6f);
    ck_assert_int_eq(shoot(s, V(21.5f, 0.5f, 1), V(0, 0, -1), RT_HIT).object, 2);
    ck_assert_int_eq(shoot(s, V(20.5f, 1.5f, -1), V(0, 0, 1), RT_HIT).object, 2);
    shoot(s, V(21.5f, 1.5f, 1), V(0, 0, -1), RT_MISS);
    shoot(s, V(21.5f, 1.5f, -1), V(0, 0, 1), RT_MISS);
}
END_TEST

/* More vertices than the parser keeps on its stack (256): a convex
 * 300-gon (a circle) and a concave 300-vertex gear (star polygons), and a
 * 1100-vertex comb (past 1024 vertices and not star-shaped: the
 * point-in-polygon test). */
START_TEST(polygons_with_300_vertices)
{
    static char text[120000];
    size_t n = 0;
    int i;
    rt_scene *s;
    rt_camera cam = {0};
    rt_capacity used, cap;
    size_t bytes;
    rt_hit h;
    char err[64];
    n += (size_t)snprintf(text + n, sizeof text - n,
                          "v\nfrom 0 0 10\nat 0 0 0\nup 0 1 0\nangle 60\nhither 0\nresolution 64 64\n"
                          "f 1 1 1 1 0 0 0 1\np 300\n");
    for (i = 0; i < 300; i++) {
        double a = 2 * PI * i / 300;
        n += (size_t)snprintf(text + n, sizeof text - n, "%.7f %.7f 0\n", cos(a) - 3, sin(a));
    }
    n += (size_t)snprintf(text + n, sizeof text - n, "p 300\n");
    for (i = 0; i < 300; i++) {
        double a = 2 * PI * i / 300, r = (i / 5) % 2 ? 0.7 : 1.0;
        n += (size_t)snprintf(text + n, sizeof text - n, "%.7f %.7f 0\n", r * cos(a) + 3, r * sin(a));
    }
    /* The comb at y = 3..4: 275 teeth of width 1/549 rising from a bar. */
    n += (size_t)snprintf(text + n, sizeof text - n, "p 1100\n-1 3 0\n1 3 0\n");
    for (i = 274; i >= 0; i--) {
        double w = 2.0 / 549, x0 = -1 + 2 * i * w, x1 = x0 + w;
        n += (size_t)snprintf(text + n, sizeof text - n, "%.7f 4 0\n%.7f 4 0\n", x1, x0);
        if (i > 0) n += (size_t)snprintf(text + n, sizeof text - n, "%.7f 3.2 0\n%.7f 3.2 0\n", x0, x0 - w);
    }
    ck_assert_int_eq(rt_nff_capacity(text, n, &cap, err, sizeof err), RT_OK);
    s = load_ok(text, 0, &cam, NULL);
    rt_scene_counts(s, &used, &bytes);
    /* Large polygons reserve room for any storage; the load fits in it. */
    ck_assert_uint_le(used.triangles, cap.triangles);
    ck_assert_uint_le(used.polygon_vertices, cap.polygon_vertices);
    /* The circle and the gear are star polygons (centre, 300 vertices and
     * 300 wedge normals each in the pool), the comb keeps the even-odd test. */
    ck_assert_uint_eq(used.polygons, 3);
    ck_assert_uint_eq(used.polygon_vertices, 1100 + 2 * 601);
    ck_assert_uint_eq(used.triangles, 0);
    h = shoot(s, V((float)(-1 + 2.5 * 2.0 / 549), 3.9f, 1), V(0, 0, -1), RT_HIT); /* tooth 1 */
    ck_assert_int_eq(h.object, 2);
    ck_assert_int_eq(h.kind, RT_KIND_POLYGON);
    shoot(s, V((float)(-1 + 1.5 * 2.0 / 549), 3.9f, 1), V(0, 0, -1), RT_MISS);     /* gap 0 */
    ck_assert_int_eq(shoot(s, V(0.3f, 3.1f, 1), V(0, 0, -1), RT_HIT).object, 2);   /* bar */
    ck_assert_int_eq(shoot(s, V(-3, 0, 1), V(0, 0, -1), RT_HIT).object, 0);
    ck_assert_int_eq(shoot(s, V(-3.95f, 0, 1), V(0, 0, -1), RT_HIT).object, 0);
    shoot(s, V(-3, 1.01f, 1), V(0, 0, -1), RT_MISS);
    /* The gear: tooth i covers vertices 10k..10k+4 (radius 1), the gaps
     * 10k+5..10k+9 (radius 0.7).  Middle of tooth 0 at angle 2 deg, middle
     * of the first gap at angle 8.4 deg, both at radius 0.85. */
    h = shoot(s, V(3 + 0.85f * cosf(2.0f * (float)PI / 180), 0.85f * sinf(2.0f * (float)PI / 180), 1), V(0, 0, -1), RT_HIT);
    ck_assert_int_eq(h.object, 1);
    shoot(s, V(3 + 0.85f * cosf(8.4f * (float)PI / 180), 0.85f * sinf(8.4f * (float)PI / 180), 1), V(0, 0, -1), RT_MISS);
    /* rt_pick on the loaded view: the image centre is between the two. */
    ck_assert_int_eq(rt_pick(s, &cam, 64, 64, 32, 32, &h), RT_MISS);
    ck_assert_int_eq(rt_pick(s, &cam, 64, 64, 32 - 17, 32, &h), RT_HIT);
    ck_assert_int_eq(h.object, 0);
    ck_assert_int_eq(rt_pick(s, &cam, 64, 64, 32 + 17, 32, &h), RT_HIT);
    ck_assert_int_eq(h.object, 1);
}
END_TEST

/* ------------------------------------------------------------------ pp */

START_TEST(patches_have_smooth_normals)
{
    rt_nff_info info;
    rt_hit h;
    float nx = 0.5f * 0 + 0.25f * 0.6f, ny = 0.25f * 0.6f, nz = 0.5f + 0.25f * 0.8f * 2, len;
    /* A triangle with unit normals tilting away from its corners, and a
     * quad patch (a fan of two triangles, one object). */
    rt_scene *s = load_ok("f 1 1 1 1 0 0 0 1\n"
                          "pp 3\n0 0 0 0 0 1\n1 0 0 0.6 0 0.8\n0 1 0 0 0.6 0.8\n"
                          "pp 4\n10 0 0 0 0 1\n11 0 0 0 0 1\n11 1 0 0 0 1\n10 1 0 0 0 1\n", 0, NULL, &info);
    ck_assert_int_eq(info.objects, 2);
    /* At (0.25, 0.25) the barycentric weights are 0.5, 0.25, 0.25. */
    h = shoot(s, V(0.25f, 0.25f, 1), V(0, 0, -1), RT_HIT);
    len = sqrtf(nx * nx + ny * ny + nz * nz);
    ck_assert_int_eq(h.object, 0);
    ck_assert_float_eq_tol(h.normal.x, nx / len, 1e-5f);
    ck_assert_float_eq_tol(h.normal.y, ny / len, 1e-5f);
    ck_assert_float_eq_tol(h.normal.z, nz / len, 1e-5f);
    ck_assert_float_eq_tol(h.geom_normal.z, 1.0f, 1e-6f);
    /* Seen from below, both normals face the ray. */
    h = shoot(s, V(0.25f, 0.25f, -1), V(0, 0, 1), RT_HIT);
    ck_assert_float_eq_tol(h.normal.z, -nz / len, 1e-5f);
    ck_assert_float_eq_tol(h.geom_normal.z, -1.0f, 1e-6f);
    ck_assert_int_eq(shoot(s, V(10.8f, 0.2f, 1), V(0, 0, -1), RT_HIT).object, 1);
    ck_assert_int_eq(shoot(s, V(10.2f, 0.8f, 1), V(0, 0, -1), RT_HIT).object, 1);
}
END_TEST

/* ------------------------------------------------------------------ lexing */

/* Comments anywhere, CRLF, tabs, blank lines, exponents (also huge ones
 * on a zero), leading '+' and '.', ior 0 on an opaque material. */
START_TEST(odd_but_legal_text)
{
    const char *text =
        "# a comment line\r\n"
        "\r\n"
        "v\r\n"
        "from\t0 0 5   # eye\r\n"
        "at 0 0 0\r\n"
        "up 0 1 0\r\n"
        "angle 45\r\n"
        "hither 1.11022e-16\r\n"
        "resolution 8 8\r\n"
        "l 0 0 10\t# uncoloured\r\n"
        "f 1 1 1 1 0 0 0 0\r\n"
        "s\t1.11022e-16 -0 +0 .5E+0\r\n"
        "s 3E0 0e999 -0E-400 5e-1 # second\r\n"
        "\t\r\n"
        "# end";
    rt_nff_info info;
    rt_camera cam = {0};
    rt_scene *s = load_ok(text, 0, &cam, &info);
    rt_hit h;
    ck_assert_int_eq(info.objects, 2);
    ck_assert_int_eq(info.lights, 1);
    ck_assert_int_eq(info.width, 8);
    ck_assert_float_eq_tol(cam.hither, 1.11022e-16f, 1e-22f);
    h = shoot(s, V(0, 0, 5), V(0, 0, -1), RT_HIT);
    ck_assert_float_eq_tol(h.t, 4.5f, 1e-5f);
    h = shoot(s, V(3, 0, 5), V(0, 0, -1), RT_HIT);
    ck_assert_int_eq(h.object, 1);
    ck_assert_float_eq_tol(h.t, 4.5f, 1e-5f);
}
END_TEST

/* The text need not end in NUL: only `length` bytes are read. */
START_TEST(length_not_nul)
{
    static const char buf[] = "s 0 0 0 19";
    rt_scene *s = scene_for(buf, 9, 0);
    ck_assert_int_eq(rt_load_nff(s, buf, 9, "t.nff", 0, NULL, NULL), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_float_eq_tol(shoot(s, V(0, 0, 5), V(0, 0, -1), RT_HIT).t, 4.0f, 1e-5f);
    /* And cut inside a number's exponent, "s 0 0 0 1e" is an error. */
    s = test_scene(4);
    ck_assert_int_eq(rt_load_nff(s, "s 0 0 0 1e1", 10, "t.nff", 0, NULL, NULL), RT_ERR_PARSE);
}
END_TEST

/* The counting pass gives exactly what the load uses; a scene of exactly
 * that capacity loads, one short of it fails and stays empty. */
START_TEST(capacity_is_exact)
{
    const char *text = "l 0 0 10\nl 1 1 1 1 1 1\nf 1 1 1 1 0 0 0 1\ns 0 0 0 1\nc\n0 0 0 1\n0 0 1 1\n"
                       "p 3\n0 0 0\n1 0 0\n0 1 0\np 4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                       "p 6\n20 0 0\n22 0 0\n22 1 0\n21 1 0\n21 2 0\n20 2 0\n"
                       "p 12\n40 0 0\n42 0 0\n42 2 0\n40 2 0\n40 4 0\n38 4 0\n38 2 0\n36 2 0\n36 0 0\n"
                       "38 0 0\n38 -2 0\n40 -2 0\n"
                       "f 1 0 0 1 0 0 0 1\npp 3\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n";
    rt_capacity cap, used, small;
    rt_scene *s;
    size_t bytes;
    char err[64];
    ck_assert_int_eq(rt_nff_capacity(text, strlen(text), &cap, err, sizeof err), RT_OK);
    ck_assert_uint_eq(cap.lights, 2);
    ck_assert_uint_eq(cap.materials, 2);
    ck_assert_uint_eq(cap.spheres, 1);
    ck_assert_uint_eq(cap.cones, 1);
    ck_assert_uint_eq(cap.normals, 1);
    /* Triangles (and any kept polygons) depend on how the library splits
     * polygons; whatever it is, the load must use exactly that.  The
     * 12-vertex cross is star-shaped round its centre: one star polygon,
     * the centre, 12 vertices and 12 wedge normals in the pool. */
    ck_assert_uint_ge(cap.triangles, 1 + 2 + 1);
    ck_assert_uint_eq(cap.polygons, 1);
    ck_assert_uint_eq(cap.polygon_vertices, 25);
    ck_assert_int_eq(rt_scene_init(test_block, rt_scene_bytes(&cap), &cap, &s), RT_OK);
    ck_assert_int_eq(rt_load_nff(s, text, strlen(text), "t.nff", 0, NULL, NULL), RT_OK);
    ck_assert_int_eq(rt_scene_counts(s, &used, &bytes), RT_OK);
    ck_assert_int_eq(memcmp(&used, &cap, sizeof cap), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    small = cap;
    small.triangles--;
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &small, &s), RT_OK);
    ck_assert_int_eq(rt_load_nff(s, text, strlen(text), "t.nff", 0, NULL, NULL), RT_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(rt_scene_last_error(s), "t.nff:"));
    ck_assert_int_eq(rt_scene_counts(s, &used, &bytes), RT_OK);
    ck_assert_uint_eq(used.triangles + used.spheres + used.lights + used.materials + used.cones, 0);
}
END_TEST

/* Two files into one scene: the second adds to the first. */
START_TEST(two_files_append)
{
    rt_scene *s = test_scene(8);
    rt_capacity used = {0};
    size_t bytes;
    rt_nff_info info;
    const char *a = "l 0 0 10\nf 1 1 1 1 0 0 0 1\ns 0 0 0 1\n", *b = "l 0 0 20\ns 5 0 0 1\ns 9 0 0 1\n";
    ck_assert_int_eq(rt_load_nff(s, a, strlen(a), "a.nff", 0, NULL, &info), RT_OK);
    ck_assert_int_eq(rt_load_nff(s, b, strlen(b), "b.nff", 0, NULL, &info), RT_OK);
    ck_assert_int_eq(info.objects, 2);
    rt_scene_counts(s, &used, &bytes);
    ck_assert_uint_eq(used.spheres, 3);
    ck_assert_uint_eq(used.lights, 2);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_int_eq(shoot(s, V(9, 0, 5), V(0, 0, -1), RT_HIT).object, 2);
}
END_TEST

/* ------------------------------------------------------------------ errors */

typedef struct {
    const char *body;
    int line;           /* line the message must name */
    const char *needle; /* text the message must contain */
    int load_only;      /* 1: the counting pass may accept it */
} bad_case;

/* Every body follows this 4-line preamble, which adds a light, a material,
 * a sphere at (0 0 10) and sets the background: all must be undone. */
#define PREAMBLE "l 0 0 100\nf 1 0 0 1 0 0 0 1\ns 0 0 10 1\nb 1 1 1\n"
#define VIEW5 "v\nfrom 0 0 0\nat 0 0 -1\nup 0 1 0\n" /* lines 5-8 */

static const bad_case bad[] = {
    {"s 0 0", 5, "'s' expects 4 numbers, file ends after 2", 0},
    {"f 1 1 1 1 0 1 0.5 0\n", 5, "'f' has transmittance 0.5 but index of refraction 0", 0},
    {"s 0 0\n\n", 5, "'s' expects 4 numbers, file ends after 2", 0},
    {"s 0 0 zero 1\n", 5, "'s' expects 4 numbers, number 3 is not a number", 0},
    {"s nan 0 0 1\n", 5, "number 1 is not a number", 0},
    {"s 0 0 0 inf\n", 5, "number 4 is not a number", 0},
    {"s 0 0 0 -INF\n", 5, "number 4 is not a number", 0},
    {"s 0 0 0 1x\n", 5, "number 4 is not a number", 0},
    {"s 0 0 0 1.2.3\n", 5, "number 4 is not a number", 0},
    {"s 0 0 0 --1\n", 5, "number 4 is not a number", 0},
    {"s 1e39 0 0 1\n", 5, "number 1 is out of float range", 0},
    {"s 0 0 0 -1e39\n", 5, "number 4 is out of float range", 0},
    {"s 0 0 0 0\n", 5, "non-zero radius", 0},
    {"s 0 0 0 1 2\n", 5, "unknown entity '2'", 0},
    {"\r\n\r\ns 0 0 zero 1\r\n", 7, "number 3 is not a number", 0},
    {"\n\nc\n0 0 0 1\n0 0 0 1\n", 7, "'c' has a zero-length axis", 0},
    {"c\n1 2 3 1\n1 2 3 0.5\n", 5, "zero-length axis", 0},
    {"c\n0 0 0 1\n0 0 1 -1\n", 5, "both radii of one sign", 0},
    {"c 0 0 0 0 0 0 1 0\n", 5, "non-zero radius", 0},
    {"c\n0 0 0 1\n0 0 1\n", 5, "'c' expects 8 numbers, file ends after 7", 0},
    /* zero-area `p` is skipped and counted, not an error (check_nff_input.c) */
    {"p 4\n0 0 0\n1 0 0\n1 1 0\ns 0 0 0 1\n", 5, "'p' expects 4 vertices, got 3", 0},
    {"p 4\n0 0 0\n1 0 0\n1 1 0\n", 5, "'p' expects 4 vertices", 0},
    {"p -3\n0 0 0\n1 0 0\n1 1 0\n", 5, "'p' expects at least 3 vertices, got -3", 0},
    {"p 2\n0 0 0\n1 0 0\n", 5, "'p' expects at least 3 vertices, got 2", 0},
    {"p 2000000000\n0 0 0\n1 0 0\n1 1 0\n", 5, "'p' expects 2000000000 vertices", 0},
    {"p 1e10\n0 0 0\n1 0 0\n1 1 0\n", 5, "'p' expects 10000000000 vertices", 0},
    {"pp 2000000000\n0 0 0 0 0 1\n", 5, "'pp' expects 2000000000 vertices", 0},
    {"p 3.5\n0 0 0\n1 0 0\n1 1 0\n", 5, "'p' expects a vertex count", 0},
    {"p\n", 5, "'p' expects a vertex count", 0},
    {"p three\n", 5, "'p' expects a vertex count", 0},
    {"p 3\n0 0 0\n1 nan 0\n0 1 0\n", 5, "'p' expects 3 vertices, got 1", 0},
    {"p 3\n0 0 0\n1 0 0\n0 1e39 0\n", 5, "'p' expects 3 vertices, got 2", 0},
    {"pp 3\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 0\n", 5, "'pp' vertex 3 has a zero normal", 0},
    {"pp 3\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0\n", 5, "'pp' expects 3 vertices", 0},
    {"frob 1 2 3\n", 5, "unknown entity 'frob'", 0},
    {"sphere 0 0 0 1\n", 5, "unknown entity 'sphere'", 0},
    {VIEW5 "angle 45\n", 10, "'v' expects 'hither', file ends", 0},
    {"v\nat 0 0 -1\n", 6, "'v' expects 'from', got 'at'", 0},
    {VIEW5 "angle 180\nhither 0\nresolution 8 8\n", 9, "'angle' expects degrees in (0, 180), got 180", 0},
    {VIEW5 "angle 0\nhither 0\nresolution 8 8\n", 9, "'angle'", 0},
    {VIEW5 "angle 45\nhither -1\nresolution 8 8\n", 10, "'hither' expects a distance >= 0, got -1", 0},
    {VIEW5 "angle 45\nhither 0\nresolution 0 8\n", 11, "'resolution' expects two integers", 0},
    {VIEW5 "angle 45\nhither 0\nresolution 8.5 8\n", 11, "'resolution' expects two integers", 0},
    {VIEW5 "angle 45\nhither 0\nresolution 70000 8\n", 11, "'resolution' expects two integers", 0},
    {VIEW5 "angle 45\nhither 0\nresolution 8\n", 11, "'resolution' expects 2 numbers, file ends after 1", 0},
    {VIEW5 "angle nan\nhither 0\nresolution 8 8\n", 9, "'angle' expects 1 numbers, number 1 is not a number", 0},
    {"l 0 0\n", 5, "'l' expects 3 numbers, file ends after 2", 0},
    {"l 0 0 10 1 1\n", 5, "'l colour' expects 3 numbers, file ends after 2", 0},
    {"l 0 0 10 1 1 x\n", 5, "'l colour' expects 3 numbers, number 3 is not a number", 0},
    {"f 1 1 1 0.5 0.5 10 0\ns 0 0 0 1\n", 5, "'f' expects 8 numbers, number 8 is not a number", 0},
    {"f 1 1 1 -1 0 0 0 1\n", 5, "'f': material", 1},
    {"b 0 0\n", 5, "'b' expects 3 numbers, file ends after 2", 0},
    {"b 1 0 0\ns 0 0\n", 6, "'s' expects 4 numbers", 0},
};

START_TEST(errors_name_the_line_and_change_nothing)
{
    const bad_case *c = &bad[_i];
    char text[1024], want[64], err[256];
    rt_scene *s = test_scene(64);
    rt_material m = test_matte(0.5f);
    rt_capacity before, after, cap;
    size_t b0, b1;
    rt_nff_info info;
    rt_camera cam, cam0;
    rt_status e;
    rt_hit h;
    snprintf(text, sizeof text, "%s%s", PREAMBLE, c->body);
    /* What was there before: a material, a sphere at (0 0 -50), a light,
     * a background. */
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, -50), 1, 0, 0), 0);
    ck_assert_int_ge(rt_scene_add_point_light(s, V(0, 0, -40), V(1, 1, 1), RT_FALLOFF_NONE), 0);
    ck_assert_int_eq(rt_scene_set_background(s, V(0.3f, 0.2f, 0.1f)), RT_OK);
    ck_assert_int_eq(rt_scene_counts(s, &before, &b0), RT_OK);
    memset(&cam, 0x5a, sizeof cam);
    cam0 = cam;
    memset(&info, 0x5a, sizeof info);
    e = rt_load_nff(s, text, strlen(text), "t.nff", 0, &cam, &info);
    ck_assert_msg(e == RT_ERR_PARSE, "case %d: status %d, message '%s'", _i, (int)e, rt_scene_last_error(s));
    snprintf(want, sizeof want, "t.nff:%d: ", c->line);
    ck_assert_msg(strncmp(rt_scene_last_error(s), want, strlen(want)) == 0, "case %d: '%s' does not start '%s'", _i,
                  rt_scene_last_error(s), want);
    ck_assert_msg(strstr(rt_scene_last_error(s), c->needle) != NULL, "case %d: '%s' lacks '%s'", _i,
                  rt_scene_last_error(s), c->needle);
    ck_assert_int_eq(info.line, c->line);
    ck_assert_int_eq(info.objects, 0);
    ck_assert_int_eq(memcmp(&cam, &cam0, sizeof cam), 0);
    ck_assert_int_eq(rt_scene_counts(s, &after, &b1), RT_OK);
    ck_assert_int_eq(memcmp(&before, &after, sizeof before), 0);
    ck_assert_uint_eq(b0, b1);
    /* The counting pass finds the same error (same line). */
    if (!c->load_only) {
        memset(&cap, 0x5a, sizeof cap);
        e = rt_nff_capacity(text, strlen(text), &cap, err, sizeof err);
        ck_assert_msg(e == RT_ERR_PARSE, "case %d: capacity status %d", _i, (int)e);
        snprintf(want, sizeof want, ":%d: ", c->line);
        ck_assert_msg(strstr(err, want) != NULL, "case %d: capacity message '%s' lacks '%s'", _i, err, want);
        ck_assert_uint_eq(cap.spheres + cap.lights + cap.materials + cap.triangles, 0);
    }
    /* The scene still works and holds only what it held. */
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    h = shoot(s, V(0, 0, 0), V(0, 0, -1), RT_HIT);
    ck_assert_int_eq(h.object, 0);
    ck_assert_float_eq_tol(h.t, 49.0f, 1e-4f);
    shoot(s, V(0, 0, 0), V(0, 0, 1), RT_MISS);
    cam.from = V(0, 0, 0); cam.at = V(0, 0, 1); cam.up = V(0, 1, 0); cam.fov = 30; cam.hither = 0;
    cam.aperture = 0; cam.focal_distance = 0; cam.projection = RT_CAMERA_PINHOLE;
    assert_rgb(render_centre(s, &cam), 0.3f, 0.2f, 0.1f, 0);
}
END_TEST

/* The issue's own example: a 144-vertex gear face cut short after three
 * vertices, with more text (a long comment, another f) after it. */
START_TEST(truncated_polygon_names_its_line)
{
    static char text[4096];
    size_t n = 0;
    int i;
    rt_scene *s = test_scene(8);
    for (i = 1; i < 17; i++) n += (size_t)snprintf(text + n, sizeof text - n, "# line %d\n", i);
    n += (size_t)snprintf(text + n, sizeof text - n, "p 144\n0 0 0\n1 0 0\n1 1 0\n#");
    for (i = 0; i < 1200; i++) text[n++] = '-';
    n += (size_t)snprintf(text + n, sizeof text - n, "\nf 1 1 1 1 0 0 0 1\ns 0 0 0 1\n");
    ck_assert_int_eq(rt_load_nff(s, text, n, "gears.nff", 0, NULL, NULL), RT_ERR_PARSE);
    ck_assert_str_eq(rt_scene_last_error(s), "gears.nff:17: 'p' expects 144 vertices, got 3");
}
END_TEST

/* A failure after a big polygon went into the vertex pool (more than the
 * parser's 256 on-stack vertices) still restores everything. */
START_TEST(failure_after_pool_polygon)
{
    static char text[40000];
    size_t n = 0;
    int i;
    rt_capacity cap, before, after;
    size_t b0, b1;
    rt_scene *s;
    rt_nff_info info;
    char err[128];
    n += (size_t)snprintf(text + n, sizeof text - n, "f 1 1 1 1 0 0 0 1\np 300\n");
    for (i = 0; i < 300; i++) {
        double a = 2 * PI * i / 300, r = (i / 5) % 2 ? 0.7 : 1.0;
        n += (size_t)snprintf(text + n, sizeof text - n, "%.7f %.7f 0\n", r * cos(a), r * sin(a));
    }
    ck_assert_int_eq(rt_nff_capacity(text, n, &cap, err, sizeof err), RT_OK);
    n += (size_t)snprintf(text + n, sizeof text - n, "s 0 0 0 0\n");
    cap.spheres = 1;
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    rt_scene_counts(s, &before, &b0);
    ck_assert_int_eq(rt_load_nff(s, text, n, "t.nff", 0, NULL, NULL), RT_ERR_PARSE);
    ck_assert_str_eq(rt_scene_last_error(s), "t.nff:303: 's' expects a non-zero radius");
    rt_scene_counts(s, &after, &b1);
    ck_assert_int_eq(memcmp(&before, &after, sizeof before), 0);
    /* And the same text without the bad sphere then loads into it. */
    ck_assert_int_eq(rt_load_nff(s, text, n - 10, "t.nff", 0, NULL, &info), RT_OK);
    ck_assert_int_eq(info.objects, 1);
    rt_scene_counts(s, &after, &b1);
    ck_assert_uint_gt(after.triangles + after.polygons, 0);
}
END_TEST

START_TEST(null_and_committed)
{
    rt_scene *s = test_scene(4);
    rt_capacity cap = {0};
    char err[64];
    ck_assert_int_eq(rt_load_nff(s, NULL, 3, "t.nff", 0, NULL, NULL), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_load_nff(NULL, "s 0 0 0 1", 9, "t.nff", 0, NULL, NULL), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_nff_capacity(NULL, 3, &cap, err, sizeof err), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_nff_capacity("s 0 0 0 1", 9, NULL, err, sizeof err), RT_ERR_INVALID_ARG);
    /* Empty and comment-only texts are fine and hold nothing. */
    ck_assert_int_eq(rt_load_nff(s, "", 0, "t.nff", 0, NULL, NULL), RT_OK);
    ck_assert_int_eq(rt_load_nff(s, "# nothing\n", 10, "t.nff", 0, NULL, NULL), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_int_eq(rt_load_nff(s, "s 0 0 0 1", 9, "t.nff", 0, NULL, NULL), RT_ERR_COMMITTED);
}
END_TEST

/* What only a scene can judge, so the counting pass lets it through: a
 * material's or the background's values, an extension light's fields. */
static int scene_judged(const char *msg)
{
    return strstr(msg, "'f': material") || strstr(msg, "'b': background") || strstr(msg, ": 'l");
}

static int line_of(const char *msg)
{
    const char *c = strchr(msg, ':');
    return c ? atoi(c + 1) : -1;
}

/* Every prefix of a file that uses every entity, and random one-byte
 * corruptions of it: the counting pass and the load agree (both succeed,
 * the load fitting the counted capacity, or both fail with the same
 * message, or the load fails earlier on something only a scene can
 * judge), and a failed load leaves the scene as it was.  Nothing may
 * crash. */
static void load_agrees_with_count(const char *text, size_t len)
{
    rt_capacity cap, before, after;
    size_t b0, b1;
    char err[256];
    rt_scene *s;
    rt_nff_info info;
    rt_status ec = rt_nff_capacity(text, len, &cap, err, sizeof err), el;
    if (ec == RT_OK) {
        ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
        el = rt_load_nff(s, text, len, "t.nff", 0, NULL, &info);
        if (el != RT_OK) {
            ck_assert_int_eq(el, RT_ERR_PARSE);
            ck_assert_msg(scene_judged(rt_scene_last_error(s)), "counted fine but load failed: %s",
                          rt_scene_last_error(s));
        }
        return;
    }
    ck_assert_int_eq(ec, RT_ERR_PARSE);
    s = test_scene(64);
    rt_scene_counts(s, &before, &b0);
    el = rt_load_nff(s, text, len, "t.nff", 0, NULL, &info);
    ck_assert_int_eq(el, RT_ERR_PARSE);
    /* Same line and text: "<nff>:L: ..." against "t.nff:L: ...". */
    if (strcmp(strchr(err, ':'), strchr(rt_scene_last_error(s), ':')) != 0) {
        const char *lm = rt_scene_last_error(s);
        /* The passes word a degenerate polygon differently. */
        int both_zero_area = strstr(err, "zero area") && strstr(lm, "zero area") && line_of(err) == line_of(lm);
        ck_assert_msg(both_zero_area || (scene_judged(lm) && line_of(lm) <= line_of(err)),
                      "count: '%s', load: '%s'", err, lm);
    }
    rt_scene_counts(s, &after, &b1);
    ck_assert_int_eq(memcmp(&before, &after, sizeof before), 0);
    ck_assert_uint_eq(b0, b1);
}

static const char *sample_text =
    "# every entity\n"
    "b 0.1 0.2 0.3\n"
    "v\nfrom 0 -5 2\nat 0 0 0\nup 0 0 1\nangle 45\nhither 0.01\nresolution 32 32\n"
    "l 4 3 2\nl 1 -4 4 0.5 0.5 0.5\n"
    "f 1 0.75 0.33 0.8 0.2 10 0 1\n"
    "s 0 0 0 0.5\ns 1 1 0 -0.25\n"
    "c\n0 0 0 0.3\n0 0 1 0.1\n"
    "f 0.5 0.5 1 0.5 0.5 100 0.5 1.5\n"
    "p 4\n-2 -2 -1\n2 -2 -1\n2 2 -1\n-2 2 -1\n"
    "p 6\n0 0 1\n2 0 1\n2 1 1\n1 1 1\n1 2 1\n0 2 1\n"
    "pp 3\n0 0 2 0 0 1\n1 0 2 0.6 0 0.8\n0 1 2 0 0.6 0.8\n";

START_TEST(every_prefix_is_consistent)
{
    size_t n = strlen(sample_text), len;
    for (len = 0; len <= n; len++) load_agrees_with_count(sample_text, len);
}
END_TEST

START_TEST(random_corruptions_are_consistent)
{
    static const char junk[] = "0123456789.-+eE #\n\r\tpsclfvb\x01\x7f\xff";
    char buf[1024];
    size_t n = strlen(sample_text);
    uint32_t x = 2463534242u;
    int k;
    ck_assert_uint_lt(n, sizeof buf);
    for (k = 0; k < 20000; k++) {
        int m;
        memcpy(buf, sample_text, n);
        for (m = 0; m < 1 + k % 3; m++) {
            x ^= x << 13; x ^= x >> 17; x ^= x << 5;
            buf[(x >> 8) % n] = junk[(x >> 20) % (sizeof junk - 1)];
        }
        load_agrees_with_count(buf, n);
    }
}
END_TEST

static Suite *nff_suite(void)
{
    Suite *s = suite_create("nff");
    TCase *tc = tcase_create("entities");
    TCase *te = tcase_create("errors");
    tcase_add_test(tc, view_all_six_lines);
    tcase_add_test(tc, hither_is_eye_tmin);
    tcase_add_test(tc, light_intensity_ours);
    tcase_add_test(tc, light_intensity_spd);
    tcase_add_test(tc, background);
    tcase_add_test(tc, fill_diffuse_is_kd_times_colour);
    tcase_add_test(tc, fill_specular_shininess_and_mirror);
    tcase_add_test(tc, fill_transmission_and_ior);
    tcase_add_test(tc, fill_defaults_and_ior_zero);
    tcase_add_test(tc, spheres_and_negative_radius);
    tcase_add_test(tc, cones_and_cylinders);
    tcase_add_test(tc, polygons_any_count_and_concave);
    tcase_add_test(tc, polygons_with_300_vertices);
    tcase_add_test(tc, patches_have_smooth_normals);
    tcase_add_test(tc, odd_but_legal_text);
    tcase_add_test(tc, length_not_nul);
    tcase_add_test(tc, capacity_is_exact);
    tcase_add_test(tc, two_files_append);
    suite_add_tcase(s, tc);
    tcase_add_loop_test(te, errors_name_the_line_and_change_nothing, 0, (int)(sizeof bad / sizeof bad[0]));
    tcase_add_test(te, truncated_polygon_names_its_line);
    tcase_add_test(te, failure_after_pool_polygon);
    tcase_add_test(te, null_and_committed);
    tcase_add_test(te, every_prefix_is_consistent);
    tcase_add_test(te, random_corruptions_are_consistent);
    suite_add_tcase(s, te);
    return s;
}

RUN_SUITE(nff_suite)
