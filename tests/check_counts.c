/* check_counts.c -- ray statistics on scenes small enough to count by
 * hand: the test traces its own rays (the camera and ray/sphere, ray/plane
 * formulas, in double) and predicts eye hits, shadow rays (one per hit and
 * light the surface faces), reflection and refraction rays; the library's
 * rt_stats must agree exactly.  Then: SPD corner rays (513 x 513 for
 * 512 x 512), SPD's depth 5 counting the eye ray, and counts that do not
 * depend on the tiling.  Public API only. */
#include "check_util.h"


typedef struct { double x, y, z; } d3;

static d3 d3v(double x, double y, double z) { d3 r; r.x = x; r.y = y; r.z = z; return r; }
static d3 sub(d3 a, d3 b) { return d3v(a.x - b.x, a.y - b.y, a.z - b.z); }
static d3 add(d3 a, d3 b) { return d3v(a.x + b.x, a.y + b.y, a.z + b.z); }
static d3 scale(d3 a, double s) { return d3v(a.x * s, a.y * s, a.z * s); }
static double dot(d3 a, d3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static d3 cross(d3 a, d3 b) { return d3v(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x); }
static d3 norm(d3 a) { return scale(a, 1.0 / sqrt(dot(a, a))); }
static d3 of(rt_vec3 v) { return d3v(v.x, v.y, v.z); }

/* The NFF camera as the header describes it: `fov` spans the centres of
 * the outermost rows (normal mode: h - 1 pitches) or, in SPD mode, the
 * outermost corner rays (h pitches); square pixels; up only a hint. */
typedef struct { d3 eye, w, u, v; double pitch, cx, cy; } cam_model;

static cam_model model(const rt_camera *c, int w, int h, int spd)
{
    cam_model m;
    double half = tan(c->fov * PI / 360.0);
    m.eye = of(c->from);
    m.w = norm(sub(of(c->at), of(c->from)));
    m.u = norm(cross(m.w, of(c->up)));
    m.v = cross(m.u, m.w);
    m.pitch = 2 * half / (spd ? h : (h > 1 ? h - 1 : 1));
    m.cx = 0.5 * w;
    m.cy = 0.5 * h;
    return m;
}

static d3 model_dir(const cam_model *m, double px, double py)
{
    return norm(add(m->w, add(scale(m->u, (px - m->cx) * m->pitch), scale(m->v, (m->cy - py) * m->pitch))));
}

/* Sphere hit; *grazing set when the line passes within a hair of the
 * silhouette, where float and double may rightly disagree (a float ray
 * direction is good to ~1e-7, so 1e-5 of r^2 in the discriminant is far
 * outside that). */
static double sphere_t(d3 o, d3 d, d3 c, double r, int *grazing)
{
    d3 f = sub(o, c);
    double b = dot(f, d), cc = dot(f, f) - r * r, disc = b * b - cc;
    *grazing = fabs(disc) < 1e-5 * r * r;
    if (disc < 0) return -1;
    return -b - sqrt(disc);
}

/* Counts predicted by hand for a scene of one sphere and its lights, and
 * how many of them are too close to call (grazing rays, hits on the
 * terminator); the library must be exact up to those. */
typedef struct { uint64_t rays, hits, shadow, unsure_hits, unsure_shadow; } prediction;

static void predict_sphere(prediction *p, d3 o, d3 d, d3 c, double r, const d3 *lights, int nl)
{
    int grazing, j;
    double t = sphere_t(o, d, c, r, &grazing);
    p->rays++;
    p->unsure_hits += (uint64_t)grazing;
    if (t <= 0) return;
    p->hits++;
    for (j = 0; j < nl; j++) {
        d3 x = add(o, scale(d, t)), n = norm(sub(x, c)), l = norm(sub(lights[j], x));
        if (grazing || fabs(dot(n, l)) < 1e-5) p->unsure_shadow++;
        if (dot(n, l) > 0) p->shadow++; /* no shadow ray towards a light behind the surface */
    }
}

/* got == want up to `unsure` cases either way. */
#define NEAR64(got, want, unsure)                                                                    \
    ck_assert_msg((got) + (unsure) >= (want) && (got) <= (want) + (unsure),                           \
                  #got " = %llu, predicted %llu (+-%llu)", (unsigned long long)(got),                  \
                  (unsigned long long)(want), (unsigned long long)(unsure))

static const d3 sph_c = {0.3, -0.2, 0.0};
static const double sph_r = 1.0;
static const d3 sph_lights[2] = {{5, 4, 6}, {-6, 1, -3}};

static rt_scene *sphere_scene(int nlights, rt_camera *cam)
{
    rt_scene *s = test_scene(4);
    rt_material m = test_matte(0.7f);
    int j;
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V((float)sph_c.x, (float)sph_c.y, (float)sph_c.z), (float)sph_r, 0, 0), 0);
    for (j = 0; j < nlights; j++)
        ck_assert_int_ge(rt_scene_add_point_light(s, V((float)sph_lights[j].x, (float)sph_lights[j].y,
                                                       (float)sph_lights[j].z), V(1, 1, 1), RT_FALLOFF_NONE), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam->from = V(0.5f, 1.0f, 6.0f); cam->at = V(0, 0, 0); cam->up = V(0, 1, 0.3f);
    cam->fov = 30; cam->hither = 0;
    return s;
}

static float image_px[600 * 600 * 3];

static rt_stats render_stats(const rt_scene *s, const rt_camera *cam, const rt_settings *st, int w, int h)
{
    rt_image img;
    rt_stats stats;
    img.width = w; img.height = h; img.pixels = image_px;
    ck_assert_uint_le((size_t)w * (size_t)h * 3, sizeof image_px / sizeof image_px[0]);
    memset(&stats, 0xee, sizeof stats);
    ck_assert_int_eq(rt_render(s, cam, st, &img, &stats), RT_OK);
    return stats;
}

#define EQ64(a, b) ck_assert_msg((a) == (b), #a " = %llu, predicted %llu", (unsigned long long)(a), \
                                 (unsigned long long)(b))

/* One sphere, one or two lights, one ray per pixel centre. */
START_TEST(one_sphere_pixel_centres)
{
    static const int sizes[3][2] = {{41, 41}, {64, 48}, {17, 90}};
    int k, nl;
    for (nl = 1; nl <= 2; nl++)
        for (k = 0; k < 3; k++) {
            int w = sizes[k][0], h = sizes[k][1], x, y;
            rt_camera cam = {0};
            rt_scene *s = sphere_scene(nl, &cam);
            rt_settings st;
            rt_stats got;
            prediction p;
            cam_model m = model(&cam, w, h, 0);
            memset(&p, 0, sizeof p);
            for (y = 0; y < h; y++)
                for (x = 0; x < w; x++)
                    predict_sphere(&p, m.eye, model_dir(&m, x + 0.5, y + 0.5), sph_c, sph_r, sph_lights, nl);
            /* This view is chosen so that nothing is too close to call. */
            EQ64(p.unsure_hits + p.unsure_shadow, 0);
            ck_assert_uint_gt(p.hits, 0);
            ck_assert_uint_lt(p.hits, p.rays);
            rt_settings_default(&st);
            got = render_stats(s, &cam, &st, w, h);
            EQ64(got.eye_rays, (uint64_t)w * (uint64_t)h);
            EQ64(got.eye_hits, p.hits);
            EQ64(got.shadow_rays, p.shadow);
            EQ64(got.reflection_rays, 0);
            EQ64(got.refraction_rays, 0);
            EQ64(got.max_stack, 0);
            /* Shadows off: no shadow rays, the rest unchanged. */
            st.shadows = 0;
            got = render_stats(s, &cam, &st, w, h);
            EQ64(got.shadow_rays, 0);
            EQ64(got.eye_hits, p.hits);
        }
}
END_TEST

/* spp 3 on a regular grid: 9 eye rays per pixel at (i + (a + 0.5) / 3). */
START_TEST(one_sphere_grid_samples)
{
    int w = 30, h = 30, x, y, a, b;
    rt_camera cam = {0};
    rt_scene *s = sphere_scene(2, &cam);
    rt_settings st;
    rt_stats got;
    prediction p;
    cam_model m = model(&cam, w, h, 0);
    memset(&p, 0, sizeof p);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (b = 0; b < 3; b++)
                for (a = 0; a < 3; a++)
                    predict_sphere(&p, m.eye, model_dir(&m, x + (a + 0.5) / 3, y + (b + 0.5) / 3), sph_c, sph_r,
                                   sph_lights, 2);
    ck_assert_uint_le(p.unsure_hits + p.unsure_shadow, 4);
    rt_settings_default(&st);
    st.aa = RT_AA_GRID;
    st.spp = 3;
    got = render_stats(s, &cam, &st, w, h);
    EQ64(got.eye_rays, 9u * (uint64_t)w * (uint64_t)h);
    NEAR64(got.eye_hits, p.hits, p.unsure_hits);
    NEAR64(got.shadow_rays, p.shadow, p.unsure_shadow);
}
END_TEST

/* SPD mode: rays through the (w + 1) x (h + 1) pixel corners, the
 * outermost corners spanning the fov; 513 x 513 for 512 x 512. */
START_TEST(spd_corner_rays)
{
    static const int sizes[3][2] = {{512, 512}, {7, 5}, {40, 64}};
    int k;
    for (k = 0; k < 3; k++) {
        int w = sizes[k][0], h = sizes[k][1], x, y;
        rt_camera cam = {0};
        rt_scene *s = sphere_scene(2, &cam);
        rt_settings st;
        rt_stats got;
        prediction p;
        cam_model m = model(&cam, w, h, 1);
        memset(&p, 0, sizeof p);
        for (y = 0; y <= h; y++)
            for (x = 0; x <= w; x++) predict_sphere(&p, m.eye, model_dir(&m, x, y), sph_c, sph_r, sph_lights, 2);
        ck_assert_uint_le(p.unsure_hits + p.unsure_shadow, 8);
        rt_settings_default(&st);
        st.spd = 1;
        got = render_stats(s, &cam, &st, w, h);
        EQ64(got.eye_rays, (uint64_t)(w + 1) * (uint64_t)(h + 1));
        NEAR64(got.eye_hits, p.hits, p.unsure_hits);
        NEAR64(got.shadow_rays, p.shadow, p.unsure_shadow);
        EQ64(got.reflection_rays, 0);
        if (w == 512) EQ64(got.eye_rays, 263169);
    }
}
END_TEST

/* A mirror square (kr = 1) at 45 degrees: every eye ray that hits it
 * spawns exactly one reflection, which leaves the scene. */
START_TEST(mirror_one_reflection_per_hit)
{
    rt_scene *s = test_scene(4);
    rt_material m;
    rt_camera cam = {0};
    rt_settings st;
    rt_stats got;
    /* The square: centre origin, normal (0, 1, 1)/sqrt2, side 2. */
    d3 c = d3v(0, 0, 0), n = norm(d3v(0, 1, 1)), e0 = d3v(1, 0, 0), e1 = cross(n, e0), light = d3v(1, 3, 4);
    rt_vec3 v[4];
    uint64_t hits = 0, shadow = 0;
    int w = 50, h = 40, x, y, i, spd;
    cam_model cm;
    for (i = 0; i < 4; i++) {
        double a = (i == 0 || i == 3) ? -1 : 1, b = (i < 2) ? -1 : 1;
        d3 p = add(c, add(scale(e0, a), scale(e1, b)));
        v[i] = V((float)p.x, (float)p.y, (float)p.z);
    }
    rt_material_default(&m);
    m.diffuse = m.ambient = V(0.1f, 0.1f, 0.1f);
    m.reflective = V(1, 1, 1);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_ge(rt_scene_add_polygon(s, v, 4, 0), 0);
    ck_assert_int_ge(rt_scene_add_point_light(s, V((float)light.x, (float)light.y, (float)light.z), V(1, 1, 1),
                                              RT_FALLOFF_NONE), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam.from = V(0, 0.3f, 5); cam.at = V(0, 0, 0); cam.up = V(0, 1, 0); cam.fov = 35; cam.hither = 0;
    for (spd = 0; spd <= 1; spd++) {
        hits = shadow = 0;
        cm = model(&cam, w, h, spd);
        for (y = 0; y <= h - !spd; y++)
            for (x = 0; x <= w - !spd; x++) {
                d3 d = model_dir(&cm, x + (spd ? 0 : 0.5), y + (spd ? 0 : 0.5)), p;
                double t = dot(sub(c, cm.eye), n) / dot(d, n), a, b;
                if (t <= 0) continue;
                p = sub(add(cm.eye, scale(d, t)), c);
                a = dot(p, e0); b = dot(p, e1);
                ck_assert_msg(fabs(fabs(a) - 1) > 1e-4 && fabs(fabs(b) - 1) > 1e-4, "a ray grazes an edge");
                if (fabs(a) >= 1 || fabs(b) >= 1) continue;
                hits++;
                /* The normal faces the eye; the light is on that side too. */
                if (dot(n, sub(light, add(c, p))) * dot(n, scale(d, -1)) > 0) shadow++;
            }
        ck_assert_uint_gt(hits, 100);
        rt_settings_default(&st);
        st.spd = spd;
        got = render_stats(s, &cam, &st, w, h);
        EQ64(got.eye_hits, hits);
        EQ64(got.reflection_rays, hits);
        EQ64(got.refraction_rays, 0);
        EQ64(got.shadow_rays, shadow);
        EQ64(got.max_stack, 1);
    }
}
END_TEST

/* Between two parallel mirror planes every ray hits: each eye ray spawns
 * a chain of exactly max_depth reflections; SPD mode stops at depth 5
 * counting the eye ray, i.e. 4 reflections.  A light between the planes
 * is faced by every hit: one shadow ray per hit.  Every ray tests both
 * planes (unbounded, outside any hierarchy). */
START_TEST(facing_mirrors_depth)
{
    rt_scene *s = test_scene(4);
    rt_material m;
    rt_camera cam = {0};
    rt_settings st;
    rt_stats got;
    int depth, w = 20, h = 16;
    rt_material_default(&m);
    m.reflective = V(0.9f, 0.9f, 0.9f);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_ge(rt_scene_add_plane(s, V(0, 0, 0), V(0, 0, 1), 0), 0);
    ck_assert_int_ge(rt_scene_add_plane(s, V(0, 0, 10), V(0, 0, -1), 0), 0);
    ck_assert_int_ge(rt_scene_add_point_light(s, V(0.1f, 0.2f, 5), V(1, 1, 1), RT_FALLOFF_NONE), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam.from = V(0, 0, 5); cam.at = V(0.3f, 0.2f, 0); cam.up = V(0, 1, 0); cam.fov = 40; cam.hither = 0;
    for (depth = 0; depth <= 7; depth++) {
        uint64_t eye = (uint64_t)w * (uint64_t)h, refl = eye * (uint64_t)depth;
        rt_settings_default(&st);
        st.max_depth = depth;
        got = render_stats(s, &cam, &st, w, h);
        EQ64(got.eye_rays, eye);
        EQ64(got.eye_hits, eye);
        EQ64(got.reflection_rays, refl);
        EQ64(got.shadow_rays, eye + refl);
        EQ64(got.tests[RT_KIND_PLANE], 2 * (eye + refl + eye + refl));
        EQ64(got.max_stack, depth > 0 ? 1 : 0);
    }
    rt_settings_default(&st);
    st.spd = 1;
    st.max_depth = 9; /* ignored: SPD fixes it */
    got = render_stats(s, &cam, &st, w, h);
    EQ64(got.eye_rays, (uint64_t)(w + 1) * (h + 1));
    EQ64(got.reflection_rays, 4u * (uint64_t)(w + 1) * (h + 1));
}
END_TEST

/* A glass plane (kr = 0.5, kt = 1): every hit spawns one reflection and
 * one refraction; both leave the scene.  In both modes; no cutoff. */
START_TEST(glass_sheet_reflects_and_refracts)
{
    rt_scene *s = test_scene(4);
    rt_material m;
    rt_camera cam = {0};
    rt_settings st;
    rt_stats got;
    int spd, w = 24, h = 18;
    rt_material_default(&m);
    m.reflective = V(0.5f, 0.5f, 0.5f);
    m.transmissive = V(1, 1, 1);
    m.ior = 1.5f;
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_ge(rt_scene_add_plane(s, V(0, 0, 0), V(0, 0, 1), 0), 0);
    ck_assert_int_ge(rt_scene_add_point_light(s, V(0, 0, 20), V(1, 1, 1), RT_FALLOFF_NONE), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam.from = V(0, 0, 5); cam.at = V(1, 0, 0); cam.up = V(0, 0, 1); cam.fov = 30; cam.hither = 0;
    for (spd = 0; spd <= 1; spd++) {
        uint64_t eye = spd ? (uint64_t)(w + 1) * (h + 1) : (uint64_t)w * h;
        rt_settings_default(&st);
        st.spd = spd;
        got = render_stats(s, &cam, &st, w, h);
        EQ64(got.eye_rays, eye);
        EQ64(got.eye_hits, eye);
        EQ64(got.reflection_rays, eye);
        EQ64(got.refraction_rays, eye);
        EQ64(got.shadow_rays, eye);
        EQ64(got.max_stack, 2);
    }
    /* A cutoff above every weight drops all secondaries outside SPD mode;
     * SPD mode allows no cutoff. */
    rt_settings_default(&st);
    st.cutoff = 2.0f;
    got = render_stats(s, &cam, &st, w, h);
    EQ64(got.reflection_rays + got.refraction_rays, 0);
    st.spd = 1;
    got = render_stats(s, &cam, &st, w, h);
    EQ64(got.reflection_rays, (uint64_t)(w + 1) * (h + 1));
}
END_TEST

/* Clear glass (kr 0, the gears' Ks 0) seen from inside, below the plane
 * z = 0 with ior 1.5: past the critical angle asin(1 / 1.5) the eye ray
 * is totally reflected.  SPD mode follows the SPD procedure and its
 * table: a reflection ray at every hit on a transmitting surface, of
 * weight 0 here (rule 8), a refraction ray traced below the critical
 * angle, and at every transmitting hit one refraction counted, as the
 * SPD's table counts the rays its transmitting surfaces generate (TIR or
 * not).  Outside SPD mode only what carries weight is traced: the TIR
 * reflection and the refractions.  Predicted in double from the camera
 * model; rays within 1e-6 of the critical angle are left undecided. */
START_TEST(clear_glass_counts_follow_spd)
{
    rt_scene *s = test_scene(4);
    rt_material m;
    rt_camera cam = {0};
    rt_settings st;
    rt_stats got;
    int spd, w = 40, h = 30, x, y;
    rt_material_default(&m);
    m.diffuse = m.ambient = V(0, 0, 0);
    m.transmissive = V(0.8f, 0.8f, 0.8f);
    m.ior = 1.5f;
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_ge(rt_scene_add_plane(s, V(0, 0, 0), V(0, 0, 1), 0), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam.from = V(0, 0, -2); cam.at = V(1, 0, 0); cam.up = V(0, 0, 1); cam.fov = 60; cam.hither = 0;
    for (spd = 0; spd <= 1; spd++) {
        cam_model cm = model(&cam, w, h, spd);
        uint64_t hits = 0, tir = 0, unsure = 0;
        double sc = 1.0 / 1.5;
        int nx = spd ? w + 1 : w, ny = spd ? h + 1 : h;
        for (y = 0; y < ny; y++)
            for (x = 0; x < nx; x++) {
                d3 d = spd ? model_dir(&cm, x, y) : model_dir(&cm, x + 0.5, y + 0.5);
                double sin_i;
                if (d.z <= 1e-9) continue;
                hits++;
                sin_i = sqrt(1 - d.z * d.z);
                if (fabs(sin_i - sc) < 1e-6) unsure++;
                else if (sin_i > sc) tir++;
            }
        ck_assert_uint_gt(tir, 0);
        ck_assert_uint_gt(hits - tir, 0);
        rt_settings_default(&st);
        st.spd = spd;
        got = render_stats(s, &cam, &st, w, h);
        NEAR64(got.eye_hits, hits, 0);
        if (spd) {
            EQ64(got.reflection_rays, hits);
            EQ64(got.refraction_rays, hits);
        } else {
            NEAR64(got.reflection_rays, tir, unsure);
            NEAR64(got.refraction_rays, hits - tir, unsure);
        }
    }
}
END_TEST

/* The seven standard SPD scenes in SPD mode against the table their
 * author published (the SPD's Readme.txt, section "Database Analysis",
 * version 3.14): every count within 1 %.  The Readme says correct
 * classical ray tracers agree "within about 10 %"; before SPD mode
 * followed rules 8 and 9 to the letter, gears was off by 71 % (reflection)
 * and 52 % (refraction). */
static const struct {
    const char *name;
    uint64_t hits, reflect, refract, shadow;
} spd_table[] = {
    {"balls", 263169, 175095, 0, 954368},
    {"gears", 245086, 304643, 207564, 2246955},
    {"mount", 173125, 354769, 354769, 412922},
    {"rings", 263169, 315236, 0, 1085002},
    {"teapot", 161120, 225248, 0, 407656},
    {"tetra", 49788, 0, 0, 46112},
    {"tree", 169836, 0, 0, 1097419},
};

static void within_1pc(const char *scene, const char *what, uint64_t got, uint64_t want)
{
    double d = fabs((double)got - (double)want);
    ck_assert_msg(d <= 0.01 * (double)want, "%s %s: %llu, published %llu (%+.2f %%)", scene, what,
                  (unsigned long long)got, (unsigned long long)want,
                  want ? 100.0 * ((double)got - (double)want) / (double)want : 0.0);
}

START_TEST(spd_counts_match_the_published_table)
{
    size_t bytes = (size_t)16 << 20;
    void *block = malloc(bytes);
    int k;
    ck_assert_ptr_nonnull(block);
    for (k = 0; k < (int)(sizeof spd_table / sizeof spd_table[0]); k++) {
        char path[512], err[256];
        size_t len = 0;
        char *text;
        rt_capacity cap = {0};
        rt_scene *s = NULL;
        rt_camera cam = {0};
        rt_settings st;
        rt_stats got;
        rt_image img;
        static float px[512 * 512 * 3];
        snprintf(path, sizeof path, "%s/spd/%s.nff", scenes_dir(), spd_table[k].name);
        text = slurp(path, &len);
        ck_assert_msg(text != NULL, "cannot read %s (set WHITTED_SCENES)", path);
        ck_assert_int_eq(rt_nff_capacity(text, len, &cap, err, sizeof err), RT_OK);
        ck_assert_uint_le(rt_scene_bytes(&cap), bytes);
        ck_assert_int_eq(rt_scene_init(block, bytes, &cap, &s), RT_OK);
        ck_assert_int_eq(rt_load_nff(s, text, len, spd_table[k].name, 1, &cam, NULL), RT_OK);
        ck_assert_int_eq(rt_scene_commit(s), RT_OK);
        free(text);
        rt_settings_default(&st);
        st.spd = 1;
        img.width = 512; img.height = 512; img.pixels = px;
        ck_assert_int_eq(rt_render(s, &cam, &st, &img, &got), RT_OK);
        EQ64(got.eye_rays, 263169);
        within_1pc(spd_table[k].name, "eye hits", got.eye_hits, spd_table[k].hits);
        within_1pc(spd_table[k].name, "reflection rays", got.reflection_rays, spd_table[k].reflect);
        within_1pc(spd_table[k].name, "refraction rays", got.refraction_rays, spd_table[k].refract);
        within_1pc(spd_table[k].name, "shadow rays", got.shadow_rays, spd_table[k].shadow);
    }
    free(block);
}
END_TEST

/* ------------------------------------------------------------------ tiling */

/* rays_only: eye, hit, reflection, refraction and shadow rays and the
 * stack depth, not the work per ray (primitive tests, node visits). */
static int stats_equal(const rt_stats *a, const rt_stats *b, int rays_only, char *why, size_t n)
{
    int k;
#define CMP(f) if (a->f != b->f) { snprintf(why, n, #f " %llu vs %llu", (unsigned long long)a->f, \
                                            (unsigned long long)b->f); return 0; }
    CMP(eye_rays) CMP(eye_hits) CMP(reflection_rays) CMP(refraction_rays) CMP(shadow_rays) CMP(max_stack)
    if (rays_only) return 1;
    for (k = 0; k < RT_KIND_COUNT; k++)
        if (a->tests[k] != b->tests[k]) {
            snprintf(why, n, "tests[%s] %llu vs %llu", rt_kind_name(k), (unsigned long long)a->tests[k],
                     (unsigned long long)b->tests[k]);
            return 0;
        }
    CMP(node_visits)
#undef CMP
    return 1;
}

/* A scene with a bit of everything: occluders, a mirror, glass, a cone. */
static rt_scene *busy_scene(rt_camera *cam)
{
    rt_scene *s = test_scene(32);
    rt_material matte = test_matte(0.6f), mirror, glass;
    rt_vec3 tri[3] = {{-1, 0.2f, -1}, {1, 0.2f, -1.2f}, {0, 1.5f, -1.1f}};
    int i;
    rt_material_default(&mirror);
    mirror.reflective = V(0.8f, 0.8f, 0.8f);
    rt_material_default(&glass);
    glass.diffuse = glass.ambient = V(0, 0, 0);
    glass.reflective = V(0.1f, 0.1f, 0.1f);
    glass.transmissive = V(0.9f, 0.9f, 0.9f);
    glass.ior = 1.5f;
    ck_assert_int_eq(rt_scene_add_material(s, &matte), 0);
    ck_assert_int_eq(rt_scene_add_material(s, &mirror), 1);
    ck_assert_int_eq(rt_scene_add_material(s, &glass), 2);
    ck_assert_int_ge(rt_scene_add_plane(s, V(0, -1, 0), V(0, 1, 0), 0), 0);
    for (i = 0; i < 6; i++)
        ck_assert_int_ge(rt_scene_add_sphere(s, V(-2.0f + 0.8f * i, -0.6f + 0.1f * i, 0.3f * (i % 3)), 0.35f,
                                             i % 3, 0), 0);
    ck_assert_int_ge(rt_scene_add_triangle(s, tri, NULL, 1), 0);
    ck_assert_int_ge(rt_scene_add_cone(s, V(1.5f, -1, -0.5f), 0.4f, V(1.5f, 0.5f, -0.5f), 0.1f, 0, 0), 0);
    ck_assert_int_ge(rt_scene_add_point_light(s, V(3, 4, 5), V(0.7f, 0.7f, 0.7f), RT_FALLOFF_NONE), 0);
    ck_assert_int_ge(rt_scene_add_point_light(s, V(-4, 3, 2), V(0.5f, 0.5f, 0.5f), RT_FALLOFF_NONE), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam->from = V(0, 1, 6); cam->at = V(0, -0.3f, 0); cam->up = V(0, 1, 0); cam->fov = 45; cam->hither = 0;
    return s;
}

/* Renders in tiles of tw x th with rt_render_tile and sums the counts. */
static rt_stats tiled(const rt_scene *s, const rt_camera *cam, const rt_settings *st, int w, int h, int tw, int th)
{
    rt_image img;
    rt_stats sum, t;
    int x, y;
    img.width = w; img.height = h; img.pixels = image_px;
    memset(&sum, 0, sizeof sum);
    for (y = 0; y < h; y += th)
        for (x = 0; x < w; x += tw) {
            int x1 = x + tw < w ? x + tw : w, y1 = y + th < h ? y + th : h;
            memset(&t, 0xee, sizeof t);
            ck_assert_int_eq(rt_render_tile(s, cam, st, &img, x, y, x1, y1, &t), RT_OK);
            rt_stats_add(&sum, &t);
        }
    return sum;
}

static void tiling_invariance(int rays_only)
{
    static const int tiles[][2] = {{1, 1}, {3, 5}, {16, 16}, {37, 1}, {1, 29}, {8, 29}, {37, 29}, {100, 100}};
    rt_camera cam = {0};
    rt_scene *s = busy_scene(&cam);
    int spd, k, w = 37, h = 29;
    for (spd = 0; spd <= 1; spd++) {
        rt_settings st;
        rt_stats whole;
        rt_settings_default(&st);
        st.spd = spd;
        whole = render_stats(s, &cam, &st, w, h);
        ck_assert_uint_gt(whole.reflection_rays, 0);
        ck_assert_uint_gt(whole.refraction_rays, 0);
        ck_assert_uint_gt(whole.shadow_rays, 0);
        ck_assert_uint_eq(whole.eye_rays, spd ? (uint64_t)(w + 1) * (h + 1) : (uint64_t)w * h);
        for (k = 0; k < (int)(sizeof tiles / sizeof tiles[0]); k++) {
            char why[128];
            rt_stats t = tiled(s, &cam, &st, w, h, tiles[k][0], tiles[k][1]);
            ck_assert_msg(stats_equal(&whole, &t, rays_only, why, sizeof why), "spd %d, %dx%d tiles: %s", spd,
                          tiles[k][0], tiles[k][1], why);
        }
    }
}

START_TEST(ray_counts_do_not_depend_on_tiling)
{
    tiling_invariance(1);
}
END_TEST

/* Work counts (tests, node visits) are those of the tiles rendered: the
 * shadow cache and the eye-ray bundles live for one rt_render_tile call.
 * The same tiles give the same counts. */
START_TEST(work_counts_repeat_for_the_same_tiles)
{
    static const int tiles[][2] = {{3, 5}, {16, 16}, {37, 29}};
    rt_camera cam = {0};
    rt_scene *s = busy_scene(&cam);
    int spd, k, w = 37, h = 29;
    for (spd = 0; spd <= 1; spd++) {
        rt_settings st;
        char why[128];
        rt_settings_default(&st);
        st.spd = spd;
        for (k = 0; k < (int)(sizeof tiles / sizeof tiles[0]); k++) {
            rt_stats a = tiled(s, &cam, &st, w, h, tiles[k][0], tiles[k][1]);
            rt_stats b = tiled(s, &cam, &st, w, h, tiles[k][0], tiles[k][1]);
            ck_assert_msg(stats_equal(&a, &b, 0, why, sizeof why), "spd %d, %dx%d tiles twice: %s", spd, tiles[k][0],
                          tiles[k][1], why);
        }
    }
}
END_TEST

static float pixels_whole[48 * 40 * 3], pixels_tiled[48 * 40 * 3];

/* A floor partly in the shadow of a roof of 288 small triangles, with a
 * crowd of small spheres beside it, so a shadow ray walks a few levels
 * before it meets its blocker.  Rendered whole, neighbouring shadow rays
 * find the blocker in the cache; in 1x1 tiles every pixel starts with an
 * empty cache.  Same pixels, same rays, less work. */
START_TEST(shadow_cache_saves_work_not_rays_or_pixels)
{
    rt_scene *s = test_scene(600);
    rt_material matte = test_matte(0.7f);
    rt_vec3 floor0[3] = {{-20, 0, -20}, {20, 0, -20}, {20, 0, 20}}, floor1[3] = {{-20, 0, -20}, {20, 0, 20}, {-20, 0, 20}};
    rt_camera cam = {0};
    rt_settings st;
    rt_image img;
    rt_stats whole, ones;
    char why[128];
    int i, j, w = 48, h = 40, spd;
    ck_assert_int_eq(rt_scene_add_material(s, &matte), 0);
    ck_assert_int_ge(rt_scene_add_triangle(s, floor0, NULL, 0), 0);
    ck_assert_int_ge(rt_scene_add_triangle(s, floor1, NULL, 0), 0);
    for (i = 0; i < 12; i++)
        for (j = 0; j < 12; j++) {
            float x0 = -3.0f + 0.5f * (float)i, z0 = -3.0f + 0.5f * (float)j;
            rt_vec3 a[3] = {{x0, 1, z0}, {x0 + 0.5f, 1, z0}, {x0 + 0.5f, 1, z0 + 0.5f}};
            rt_vec3 b[3] = {{x0, 1, z0}, {x0 + 0.5f, 1, z0 + 0.5f}, {x0, 1, z0 + 0.5f}};
            ck_assert_int_ge(rt_scene_add_triangle(s, a, NULL, 0), 0);
            ck_assert_int_ge(rt_scene_add_triangle(s, b, NULL, 0), 0);
        }
    for (i = 0; i < 200; i++)
        ck_assert_int_ge(rt_scene_add_sphere(s, V(-3.5f + 0.5f * (float)(i % 15), 2.0f + 0.4f * (float)(i / 15), -3.5f),
                                             0.1f, 0, 0), 0);
    ck_assert_int_ge(rt_scene_add_point_light(s, V(-30, 10, 0.5f), V(1, 1, 1), RT_FALLOFF_NONE), 0);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam.from = V(5, 14, 3); cam.at = V(5, 0, 0); cam.up = V(0, 1, 0); cam.fov = 40; cam.hither = 0;
    img.width = w; img.height = h;
    for (spd = 0; spd <= 1; spd++) {
        int x, y;
        rt_settings_default(&st);
        st.spd = spd;
        img.pixels = pixels_whole;
        ck_assert_int_eq(rt_render(s, &cam, &st, &img, &whole), RT_OK);
        img.pixels = pixels_tiled;
        memset(&ones, 0, sizeof ones);
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) {
                rt_stats t;
                ck_assert_int_eq(rt_render_tile(s, &cam, &st, &img, x, y, x + 1, y + 1, &t), RT_OK);
                rt_stats_add(&ones, &t);
            }
        ck_assert_msg(memcmp(pixels_whole, pixels_tiled, sizeof pixels_whole) == 0, "spd %d: the cache changed pixels",
                      spd);
        ck_assert_msg(stats_equal(&whole, &ones, 1, why, sizeof why), "spd %d: %s", spd, why);
        ck_assert_uint_gt(whole.shadow_rays, (uint64_t)(w * h / 2));
        /* About 450 of the 1920 pixels see floor in the roof's shadow:
         * their shadow rays walk at least one node to the blocker without
         * the cache and none with it (eye rays walk the same in both), so
         * at least one visit per five shadow rays is saved. */
        ck_assert_msg(whole.node_visits + whole.shadow_rays / 5 < ones.node_visits,
                      "spd %d: node visits %llu whole vs %llu in 1x1 tiles", spd, (unsigned long long)whole.node_visits,
                      (unsigned long long)ones.node_visits);
    }
}
END_TEST

/* Tiles out of range or inverted are refused; an empty tile counts 0. */
START_TEST(tile_bounds)
{
    rt_camera cam = {0};
    rt_scene *s = busy_scene(&cam);
    rt_settings st;
    rt_image img;
    rt_stats t;
    rt_settings_default(&st);
    img.width = 10; img.height = 10; img.pixels = image_px;
    ck_assert_int_eq(rt_render_tile(s, &cam, &st, &img, 0, 0, 11, 10, &t), RT_ERR_RANGE);
    ck_assert_int_eq(rt_render_tile(s, &cam, &st, &img, -1, 0, 5, 5, &t), RT_ERR_RANGE);
    ck_assert_int_eq(rt_render_tile(s, &cam, &st, &img, 5, 0, 4, 5, &t), RT_ERR_RANGE);
    memset(&t, 0xee, sizeof t);
    ck_assert_int_eq(rt_render_tile(s, &cam, &st, &img, 3, 3, 3, 7, &t), RT_OK);
    ck_assert_uint_eq(t.eye_rays, 0);
    ck_assert_uint_eq(t.shadow_rays, 0);
}
END_TEST

static Suite *counts_suite(void)
{
    Suite *s = suite_create("counts");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, one_sphere_pixel_centres);
    tcase_add_test(tc, one_sphere_grid_samples);
    tcase_add_test(tc, spd_corner_rays);
    tcase_add_test(tc, mirror_one_reflection_per_hit);
    tcase_add_test(tc, facing_mirrors_depth);
    tcase_add_test(tc, glass_sheet_reflects_and_refracts);
    tcase_add_test(tc, clear_glass_counts_follow_spd);
    tcase_add_test(tc, spd_counts_match_the_published_table);
    tcase_add_test(tc, ray_counts_do_not_depend_on_tiling);
    tcase_add_test(tc, work_counts_repeat_for_the_same_tiles);
    tcase_add_test(tc, shadow_cache_saves_work_not_rays_or_pixels);
    tcase_add_test(tc, tile_bounds);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(counts_suite)
