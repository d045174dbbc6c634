/* check_texture.c -- textures against second methods: texel lookups at
 * known coordinates, bilinear weights computed by hand, repeat and clamp,
 * sRGB decoding against IEC 61966-2-1, the documented (u, v) of spheres,
 * planes and cones (a checker rendered and compared with the formula at
 * the hit rt_intersect reports), Blinn bump normals of analytic height
 * fields, a tangent-space normal map, the normal clamp, and bad input. */
#include "check_util.h"
#include "internal.h"
#include "whitted_tools.h"

static rt_scene *tex_scene(void)
{
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    cap.materials = 8; cap.spheres = 4; cap.planes = 4; cap.cones = 4; cap.lights = 2; cap.textures = 8;
    cap.triangles = 4;
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    return s;
}

static rt_texture image_tex(int w, int h, int ch, int fmt, const void *px)
{
    rt_texture t;
    memset(&t, 0, sizeof t);
    t.kind = RT_TEX_IMAGE; t.width = w; t.height = h; t.channels = ch; t.format = fmt; t.pixels = px;
    return t;
}

static double srgb_formula(int c)
{
    double x = c / 255.0;
    return x <= 0.04045 ? x / 12.92 : pow((x + 0.055) / 1.055, 2.4);
}

START_TEST(srgb_decode_matches_the_standard)
{
    int c;
    for (c = 0; c < 256; c++)
        ck_assert_msg(fabs(rti_texture_srgb_decode((uint8_t)c) - srgb_formula(c)) < 1e-6, "%d", c);
}
END_TEST

/* Texel centres return their texel; between them bilinear weights are
 * (1 - fx)(1 - fy) ... computed here from the texel values directly. */
START_TEST(lookup_at_known_coordinates_and_bilinear_weights)
{
    enum { W = 5, H = 3 };
    static float px[W * H];
    rt_scene *s = tex_scene();
    rt_texture t = image_tex(W, H, 1, RT_TEXEL_F32, px);
    const prim_texture *p;
    uint32_t g = 3;
    int i, j, k;
    for (i = 0; i < W * H; i++) px[i] = (float)test_urand(&g);
    ck_assert_int_eq(rt_scene_add_texture(s, &t), 0);
    t.wrap = RT_WRAP_CLAMP;
    ck_assert_int_eq(rt_scene_add_texture(s, &t), 1);
    t.filter = RT_TEXFILTER_NEAREST;
    ck_assert_int_eq(rt_scene_add_texture(s, &t), 2);
    p = &s->textures[0];
    for (j = 0; j < H; j++)
        for (i = 0; i < W; i++) {
            rt_vec3 c = rti_texture_image(p, (i + 0.5f) / W, (j + 0.5f) / H);
            ck_assert(fabsf(c.x - px[j * W + i]) < 1e-6f && c.x == c.y && c.y == c.z);
        }
    for (k = 0; k < 500; k++) {
        double s0 = test_urand(&g) * 3 - 1, t0 = test_urand(&g) * 3 - 1;
        double x = s0 * W - 0.5, y = t0 * H - 0.5, fx = x - floor(x), fy = y - floor(y), want = 0, wantc = 0;
        int x0 = (int)floor(x), y0 = (int)floor(y), dx, dy;
        rt_vec3 got = rti_texture_image(&s->textures[0], (float)s0, (float)t0);
        rt_vec3 gotc = rti_texture_image(&s->textures[1], (float)s0, (float)t0);
        rt_vec3 gotn = rti_texture_image(&s->textures[2], (float)s0, (float)t0);
        double sc = s0 < 0 ? 0 : s0 > 1 ? 1 : s0, tc = t0 < 0 ? 0 : t0 > 1 ? 1 : t0;
        double xc = sc * W - 0.5, yc = tc * H - 0.5, fxc = xc - floor(xc), fyc = yc - floor(yc);
        int xc0 = (int)floor(xc), yc0 = (int)floor(yc);
        int nx = (int)(sc * W), ny = (int)(tc * H);
        for (dy = 0; dy < 2; dy++)
            for (dx = 0; dx < 2; dx++) {
                double w = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy), wc = (dx ? fxc : 1 - fxc) * (dy ? fyc : 1 - fyc);
                int xr = ((x0 + dx) % W + W) % W, yr = ((y0 + dy) % H + H) % H;
                int xl = xc0 + dx < 0 ? 0 : xc0 + dx >= W ? W - 1 : xc0 + dx, yl = yc0 + dy < 0 ? 0 : yc0 + dy >= H ? H - 1 : yc0 + dy;
                want += w * px[yr * W + xr];
                wantc += wc * px[yl * W + xl];
            }
        if (nx >= W) nx = W - 1;
        if (ny >= H) ny = H - 1;
        ck_assert_msg(fabs(got.x - want) < 2e-5, "repeat at (%g %g): %g, by hand %g", s0, t0, (double)got.x, want);
        ck_assert_msg(fabs(gotc.x - wantc) < 2e-5, "clamp at (%g %g): %g, by hand %g", s0, t0, (double)gotc.x, wantc);
        ck_assert(gotn.x == px[ny * W + nx]);
    }
}
END_TEST

/* 1 to 4 channels of bytes: grey spreads, RGB keeps its order, alpha is
 * ignored; sRGB decodes colour, linear divides by 255. */
START_TEST(channels_and_formats)
{
    static const unsigned char px[4] = {200, 100, 50, 7};
    rt_scene *s = tex_scene();
    int ch;
    for (ch = 1; ch <= 4; ch++) {
        rt_texture t = image_tex(1, 1, ch, RT_TEXEL_U8_SRGB, px);
        int32_t id = rt_scene_add_texture(s, &t);
        rt_vec3 c;
        ck_assert_int_ge(id, 0);
        c = rti_texture_image(&s->textures[id], 0.3f, 0.7f);
        if (ch < 3) ck_assert(fabs(c.x - srgb_formula(200)) < 1e-6 && c.y == c.x && c.z == c.x);
        else ck_assert(fabs(c.x - srgb_formula(200)) < 1e-6 && fabs(c.y - srgb_formula(100)) < 1e-6 &&
                       fabs(c.z - srgb_formula(50)) < 1e-6);
    }
    {
        rt_texture t = image_tex(1, 1, 3, RT_TEXEL_U8_LINEAR, px);
        int32_t id = rt_scene_add_texture(s, &t);
        rt_vec3 c = rti_texture_image(&s->textures[id], 0.5f, 0.5f);
        ck_assert(fabsf(c.x - 200 / 255.0f) < 1e-6f && fabsf(c.z - 50 / 255.0f) < 1e-6f);
    }
}
END_TEST

/* Ambient-only surfaces textured with a fine checker: each pixel is one
 * of the two colours, and which one is what the documented (u, v) of the
 * hit point says (computed here in double from rt_intersect's point). */
static int parity(double u, double v, double su, double sv)
{
    double a = floor(u * su) + floor(v * sv);
    return (int)(a - 2 * floor(a / 2));
}
static double near_edge(double u, double v, double su, double sv)
{
    double a = u * su - floor(u * su), b = v * sv - floor(v * sv);
    a = a < 0.5 ? a : 1 - a;
    b = b < 0.5 ? b : 1 - b;
    return a < b ? a : b;
}

static void checker_kind(int kind)
{
    enum { W = 64, H = 64 };
    static float px[W * H * 3];
    rt_scene *s = tex_scene();
    rt_material m;
    rt_texture t;
    rt_camera cam = {0};
    rt_settings st;
    rt_image img = {W, H, px};
    const double su = 6, sv = 4;
    int32_t mat, x, y, checked = 0;
    memset(&t, 0, sizeof t);
    t.kind = RT_TEX_CHECKER; t.color0 = V(1, 0, 0); t.color1 = V(0, 0, 1);
    t.scale_u = (float)su; t.scale_v = (float)sv;
    rt_material_default(&m);
    m.diffuse = V(0, 0, 0); m.ambient = V(1, 1, 1);
    mat = rt_scene_add_material(s, &m);
    ck_assert_int_eq(rt_scene_add_texture(s, &t), 0);
    ck_assert_int_eq(rt_scene_set_material_map(s, mat, RT_MAP_AMBIENT, 0, 1), RT_OK);
    rt_scene_set_ambient(s, V(1, 1, 1));
    cam.up = V(0, 1, 0); cam.fov = 50;
    if (kind == RT_KIND_SPHERE) {
        rt_scene_add_sphere(s, V(0.2f, -0.1f, 0.3f), 1.3f, mat, 0);
        cam.from = V(1.5f, 2.5f, 5); cam.at = V(0, 0, 0);
    } else if (kind == RT_KIND_PLANE) {
        rt_scene_add_plane(s, V(0, -1, 0), V(0.2f, 1, 0.1f), mat);
        cam.from = V(0.3f, 1, 1.5f); cam.at = V(0, -1, -0.5f);
    } else {
        rt_scene_add_cone(s, V(0, -1, 0), 1.2f, V(0.3f, 1.5f, 0.2f), 0.4f, mat, 0);
        cam.from = V(1, 0.5f, 5); cam.at = V(0, 0.2f, 0);
    }
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            rt_ray r;
            rt_hit h;
            double u, v, q[3];
            float *p = px + 3 * (y * W + x);
            rt_camera_ray(&cam, W, H, x + 0.5f, y + 0.5f, &r, NULL);
            if (rt_intersect(s, &r, 0, INFINITY, &h) != RT_HIT) continue;
            q[0] = h.point.x; q[1] = h.point.y; q[2] = h.point.z;
            if (kind == RT_KIND_SPHERE) {
                double d[3] = {(q[0] - 0.2) / 1.3, (q[1] + 0.1) / 1.3, (q[2] - 0.3) / 1.3};
                u = 0.5 + atan2(d[0], d[2]) / (2 * PI);
                v = acos(d[1] < -1 ? -1 : d[1] > 1 ? 1 : d[1]) / PI;
            } else {
                /* Duff et al.'s frame round the unit normal (plane) or axis (cone) */
                double n[3], len, sign, a, b, t1[3], t2[3];
                if (kind == RT_KIND_PLANE) { n[0] = 0.2; n[1] = 1; n[2] = 0.1; }
                else { n[0] = 0.3; n[1] = 2.5; n[2] = 0.2; }
                len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                n[0] /= len; n[1] /= len; n[2] /= len;
                sign = n[2] >= 0 ? 1 : -1; a = -1 / (sign + n[2]); b = n[0] * n[1] * a;
                t1[0] = 1 + sign * n[0] * n[0] * a; t1[1] = sign * b; t1[2] = -sign * n[0];
                t2[0] = b; t2[1] = sign + n[1] * n[1] * a; t2[2] = -n[1];
                if (kind == RT_KIND_PLANE) {
                    u = q[0] * t1[0] + q[1] * t1[1] + q[2] * t1[2];
                    v = q[0] * t2[0] + q[1] * t2[1] + q[2] * t2[2];
                } else {
                    double w[3] = {q[0], q[1] + 1, q[2]}, ax = w[0] * n[0] + w[1] * n[1] + w[2] * n[2], o[3];
                    int i;
                    for (i = 0; i < 3; i++) o[i] = w[i] - ax * n[i];
                    u = 0.5 + atan2(o[0] * t2[0] + o[1] * t2[1] + o[2] * t2[2], o[0] * t1[0] + o[1] * t1[1] + o[2] * t1[2]) / (2 * PI);
                    v = ax / len;
                }
            }
            if (near_edge(u, v, su, sv) < 0.02) continue;
            checked++;
            ck_assert_msg(parity(u, v, su, sv) ? (p[2] == 1 && p[0] == 0) : (p[0] == 1 && p[2] == 0),
                          "kind %d pixel (%d %d): uv (%g %g) says colour %d, got %g %g %g", kind, x, y, u, v,
                          parity(u, v, su, sv), (double)p[0], (double)p[1], (double)p[2]);
        }
    ck_assert_int_gt(checked, W * H / 8);
}

START_TEST(sphere_uv_as_documented) { checker_kind(RT_KIND_SPHERE); }
END_TEST
START_TEST(plane_uv_as_documented) { checker_kind(RT_KIND_PLANE); }
END_TEST
START_TEST(cone_uv_as_documented) { checker_kind(RT_KIND_CONE); }
END_TEST

/* The shading normal through the debug view (0.5 (n + 1)). */
static rt_vec3 debug_normal_at_centre(rt_scene *s, const rt_camera *cam)
{
    static float px[3];
    rt_image img = {1, 1, px};
    rt_settings st;
    rt_settings_default(&st);
    st.debug = RT_DEBUG_NORMAL;
    ck_assert_int_eq(rt_render(s, cam, &st, &img, NULL), RT_OK);
    return V(2 * px[0] - 1, 2 * px[1] - 1, 2 * px[2] - 1);
}

/* A floor (normal +y: u = x, v = -z) with the height field h = a s, a
 * float ramp that bilinear filtering reproduces exactly between texel
 * centres: Blinn's normal is (-dh/dx, 1, -dh/dz) normalised, here
 * dh/dx = a scale_u, dh/dz = 0.  And h = b sin(2 pi s) sampled finely:
 * dh/dx = 2 pi b scale_u cos(2 pi s). */
START_TEST(bump_normal_of_analytic_height_fields)
{
    enum { N = 256 };
    static float ramp[N], wave[N];
    const float a = 0.4f, b = 0.02f, su = 0.1f;
    int i, k;
    for (i = 0; i < N; i++) {
        ramp[i] = (i + 0.5f) / N;
        wave[i] = sinf(2 * (float)PI * (i + 0.5f) / N);
    }
    for (k = 0; k < 2; k++) {
        float xs[3] = {1.3f, 4.1f, 7.7f};
        int j;
        for (j = 0; j < 3; j++) {
            rt_scene *s = tex_scene();
            rt_material m = test_matte(0.5f);
            rt_texture t = image_tex(N, 1, 1, RT_TEXEL_F32, k ? (const void *)wave : (const void *)ramp);
            rt_camera cam = {0};
            rt_vec3 n;
            double sx = xs[j] * su, want[3], len, dhdx;
            t.wrap = k ? RT_WRAP_REPEAT : RT_WRAP_CLAMP;
            t.scale_u = su;
            rt_scene_add_material(s, &m);
            rt_scene_add_texture(s, &t);
            ck_assert_int_eq(rt_scene_set_material_map(s, 0, RT_MAP_BUMP, 0, k ? b : a), RT_OK);
            rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), 0);
            rt_scene_commit(s);
            cam.from = V(xs[j], 3, 0.5f); cam.at = V(xs[j], 0, 0); cam.up = V(0, 0, -1); cam.fov = 10;
            /* the centre ray of a 1x1 image goes straight to (xs[j], 0, 0)+ */
            n = debug_normal_at_centre(s, &cam);
            dhdx = k ? 2 * PI * b * su * cos(2 * PI * sx) : a * su;
            want[0] = -dhdx; want[1] = 1; want[2] = 0;
            len = sqrt(want[0] * want[0] + 1);
            ck_assert_msg(fabs(n.x - want[0] / len) < 3e-3 && fabs(n.y - 1 / len) < 3e-3 && fabs(n.z) < 3e-3,
                          "field %d at x %g: normal (%g %g %g), Blinn (%g %g 0)", k, (double)xs[j], (double)n.x,
                          (double)n.y, (double)n.z, want[0] / len, 1 / len);
        }
    }
}
END_TEST

/* A constant tangent-space normal (0.6, -0.48, 0.64) on the floor: the
 * frame is (dp/du, dp/dv, n) = (+x, -z, +y), so the world normal is
 * 0.6 x + 0.48 z + 0.64 y.  Steeper than the view allows, it is clamped. */
START_TEST(normal_map_and_clamp)
{
    static float px[3];
    rt_scene *s = tex_scene();
    rt_material m = test_matte(0.5f);
    rt_texture t = image_tex(1, 1, 3, RT_TEXEL_F32, px);
    rt_camera cam = {0};
    rt_vec3 n;
    px[0] = 0.5f * (0.6f + 1); px[1] = 0.5f * (-0.48f + 1); px[2] = 0.5f * (0.64f + 1);
    rt_scene_add_material(s, &m);
    rt_scene_add_texture(s, &t);
    ck_assert_int_eq(rt_scene_set_material_map(s, 0, RT_MAP_NORMAL, 0, 1), RT_OK);
    rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), 0);
    rt_scene_commit(s);
    cam.from = V(0, 3, 0.01f); cam.at = V(0, 0, 0); cam.up = V(0, 0, -1); cam.fov = 10;
    n = debug_normal_at_centre(s, &cam);
    ck_assert_msg(fabsf(n.x - 0.6f) < 2e-3f && fabsf(n.y - 0.64f) < 2e-3f && fabsf(n.z - 0.48f) < 2e-3f,
                  "normal map: (%g %g %g)", (double)n.x, (double)n.y, (double)n.z);
    /* Seen from far along -x at a grazing angle, the leaning normal would
     * face away from the viewer: n . v must stay >= 0.01 (to rounding). */
    {
        rt_vec3 v = v_norm(V(-10, 0.3f, 0)), ng = V(0, 1, 0), c = rti_texture_clamp_normal(v_norm(V(0.6f, 0.64f, 0.48f)), ng, v);
        ck_assert_msg(v_dot(c, v) > 0.0099f && v_dot(c, ng) > 0.0099f, "clamped n.v %g n.ng %g", (double)v_dot(c, v),
                      (double)v_dot(c, ng));
        c = rti_texture_clamp_normal(V(0, -1, 0), ng, v);
        ck_assert(v_dot(c, v) > 0.0099f && v_dot(c, ng) > 0.0099f);
        /* a normal the viewer already sees is left alone */
        c = rti_texture_clamp_normal(v_norm(V(0.1f, 1, 0)), ng, v_norm(V(0.2f, 1, 0)));
        ck_assert(fabsf(c.x - v_norm(V(0.1f, 1, 0)).x) < 1e-6f);
    }
}
END_TEST

/* Bad textures and maps are refused, with a message, and change nothing. */
START_TEST(bad_texture_input_rejected)
{
    static unsigned char px[16];
    rt_scene *s = tex_scene();
    rt_texture t = image_tex(2, 2, 3, RT_TEXEL_U8_SRGB, px), b;
    rt_capacity used = {0};
    rt_material m = test_matte(0.5f);
    struct { const char *what; int field; int32_t value; } cases[] = {
        {"size", 0, 0}, {"size", 1, 0}, {"size", 0, -3}, {"size", 1, 70000}, {"channels", 2, 0},
        {"channels", 2, 5}, {"format", 3, 3}, {"wrap", 4, 2}, {"filter", 5, -1}, {"stride", 6, 5}, {"kind", 7, 3},
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        b = t;
        switch (cases[i].field) {
        case 0: b.width = cases[i].value; break;
        case 1: b.height = cases[i].value; break;
        case 2: b.channels = cases[i].value; break;
        case 3: b.format = cases[i].value; break;
        case 4: b.wrap = cases[i].value; break;
        case 5: b.filter = cases[i].value; break;
        case 6: b.stride = cases[i].value; break;
        default: b.kind = cases[i].value; break;
        }
        ck_assert_int_eq(rt_scene_add_texture(s, &b), RT_ERR_INVALID_ARG);
        ck_assert_msg(strstr(rt_scene_last_error(s), cases[i].what) != NULL, "%s: %s", cases[i].what,
                      rt_scene_last_error(s));
    }
    b = t; b.pixels = NULL;
    ck_assert_int_eq(rt_scene_add_texture(s, &b), RT_ERR_INVALID_ARG);
    b = t; b.scale_u = NAN;
    ck_assert_int_eq(rt_scene_add_texture(s, &b), RT_ERR_INVALID_ARG);
    b = t; b.kind = RT_TEX_NOISE; b.frequency = 0;
    ck_assert_int_eq(rt_scene_add_texture(s, &b), RT_ERR_INVALID_ARG);
    b = t; b.format = RT_TEXEL_F32; b.pixels = px + 1;
    ck_assert_int_eq(rt_scene_add_texture(s, &b), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_texture(s, NULL), RT_ERR_INVALID_ARG);
    rt_scene_counts(s, &used, NULL);
    ck_assert_uint_eq(used.textures, 0);
    ck_assert_int_eq(rt_scene_add_texture(s, &t), 0);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_set_material_map(s, 1, RT_MAP_DIFFUSE, 0, 1), RT_ERR_BAD_ID);
    ck_assert_int_eq(rt_scene_set_material_map(s, 0, RT_MAP_COUNT, 0, 1), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_set_material_map(s, 0, RT_MAP_DIFFUSE, 1, 1), RT_ERR_BAD_ID);
    ck_assert_int_eq(rt_scene_set_material_map(s, 0, RT_MAP_BUMP, 0, NAN), RT_ERR_INVALID_ARG);
    ck_assert(!(s->materials[0].flags & MAT_MAPPED));
    ck_assert_int_eq(rt_scene_set_material_map(s, 0, RT_MAP_DIFFUSE, 0, 1), RT_OK);
    ck_assert(s->materials[0].flags & MAT_MAPPED);
    ck_assert_int_eq(rt_scene_set_material_map(s, 0, RT_MAP_DIFFUSE, -1, 1), RT_OK);
    ck_assert(!(s->materials[0].flags & MAT_MAPPED));
    /* A scene without texture capacity has no texture sections at all. */
    {
        rt_scene *p = test_scene(2);
        rt_texture c = t;
        c.kind = RT_TEX_CHECKER;
        ck_assert_int_eq(rt_scene_add_texture(p, &c), RT_ERR_NO_MEMORY);
        rt_scene_add_material(p, &m);
        ck_assert_int_eq(rt_scene_set_material_map(p, 0, RT_MAP_DIFFUSE, 0, 1), RT_ERR_NO_MEMORY);
        ck_assert(p->textures == NULL && p->maps == NULL);
    }
}
END_TEST

/* Capacity for textures is the only thing that grows the block. */
START_TEST(no_texture_capacity_no_bytes)
{
    rt_capacity a = {0}, b;
    a.materials = 10; a.spheres = 100; a.triangles = 50; a.lights = 2;
    b = a;
    b.textures = 1;
    ck_assert_uint_eq(rt_scene_bytes(&b) - rt_scene_bytes(&a) >= sizeof(prim_texture) + 10 * sizeof(material_maps), 1);
}
END_TEST

/* NFF's texture, lens and gloss forms give the scene the API gives. */
START_TEST(nff_forms_match_the_api)
{
    static const char *text =
        "v\nfrom 0 2 6\nat 0 0 0\nup 0 1 0\nangle 40\nhither 0\nresolution 32 24\n"
        "vl 0.1 5.5\n"
        "f 1 1 1 1 0 0 0 0\n"
        "ft color checker 1 0 0 0 0 1 6 4\n"
        "ft bump noise 0 0 0 1 1 1 3 2 0.05\n"
        "fg 40 0\n"
        "s 0 0 0 1.5\n";
    enum { W = 32, H = 24 };
    static float a[W * H * 3], b[W * H * 3];
    rt_capacity cap = {0};
    rt_scene *s = NULL, *q;
    rt_camera cam = {0}, cam2;
    rt_nff_info info;
    rt_settings st;
    rt_image ia = {W, H, a}, ib = {W, H, b};
    rt_texture c, n;
    rt_material m;
    static unsigned char block2[1 << 20];
    ck_assert_int_eq(rt_nff_capacity(text, strlen(text), &cap, NULL, 0), RT_OK);
    ck_assert_uint_eq(cap.textures, 2);
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    ck_assert_int_eq(rt_load_nff(s, text, strlen(text), "t.nff", 0, &cam, &info), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert(cam.aperture == 0.1f && cam.focal_distance == 5.5f);
    /* the same through the API */
    ck_assert_int_eq(rt_scene_init(block2, sizeof block2, &cap, &q), RT_OK);
    memset(&m, 0, sizeof m);
    m.diffuse = m.ambient = V(1, 1, 1); m.ior = 1; m.gloss_reflect = 40;
    rt_scene_add_material(q, &m);
    memset(&c, 0, sizeof c);
    c.kind = RT_TEX_CHECKER; c.color0 = V(1, 0, 0); c.color1 = V(0, 0, 1); c.scale_u = 6; c.scale_v = 4;
    n = c;
    n.kind = RT_TEX_NOISE; n.color0 = V(0, 0, 0); n.color1 = V(1, 1, 1); n.frequency = 3; n.octaves = 2;
    n.scale_u = n.scale_v = 0;
    rt_scene_add_texture(q, &c);
    rt_scene_add_texture(q, &n);
    rt_scene_set_material_map(q, 0, RT_MAP_AMBIENT, 0, 1);
    rt_scene_set_material_map(q, 0, RT_MAP_DIFFUSE, 0, 1);
    rt_scene_set_material_map(q, 0, RT_MAP_BUMP, 1, 0.05f);
    rt_scene_add_sphere(q, V(0, 0, 0), 1.5f, 0, 0);
    rt_scene_set_background(q, V(0, 0, 0));
    rt_scene_commit(q);
    cam2 = cam;
    rt_settings_default(&st);
    st.lens_samples = 2;
    ck_assert_int_eq(rt_render(s, &cam, &st, &ia, NULL), RT_OK);
    ck_assert_int_eq(rt_render(q, &cam2, &st, &ib, NULL), RT_OK);
    /* NFF lights: none here, so both have only ambient 0.1 */
    ck_assert(memcmp(a, b, sizeof a) == 0);
}
END_TEST

START_TEST(nff_texture_errors_name_the_line)
{
    static const char *bad[] = {
        "f 1 1 1 1 0 0 0 0\nft colour checker 1 0 0 0 0 1 6 4\ns 0 0 0 1\n",
        "f 1 1 1 1 0 0 0 0\nft diffuse wood 1 0 0 0 0 1 6 4\ns 0 0 0 1\n",
        "f 1 1 1 1 0 0 0 0\nft diffuse image missing.png\ns 0 0 0 1\n",
        "f 1 1 1 1 0 0 0 0\nft bump noise 0 0 0 1 1 1 0 2\ns 0 0 0 1\n",
        "f 1 1 1 1 0 0 0 0\nft diffuse checker 1 0 0\ns 0 0 0 1\n",
        "f 1 1 1 1 0 0 0 0\nfg -1 0\n",
        "vl 0.1 nan\n",
    };
    const char *want[] = {"slot 'colour'", "kind 'wood'", "missing.png", "frequency", "expects 8 numbers", "fg", "vl"};
    size_t i;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        rt_scene *s = tex_scene();
        rt_capacity before, after;
        rt_scene_counts(s, &before, NULL);
        ck_assert_msg(rt_load_nff(s, bad[i], strlen(bad[i]), "x.nff", 0, NULL, NULL) == RT_ERR_PARSE, "case %zu loads", i);
        ck_assert_msg(strstr(rt_scene_last_error(s), "x.nff:") != NULL && strstr(rt_scene_last_error(s), want[i]),
                      "case %zu: %s", i, rt_scene_last_error(s));
        rt_scene_counts(s, &after, NULL);
        ck_assert(memcmp(&before, &after, sizeof before) == 0);
    }
}
END_TEST

/* RT_MAP_SHININESS multiplies the Phong exponent by the first channel:
 * shininess 40 under a constant 0.25 renders as shininess 10 unmapped
 * (40 * 0.25 is exact); a negative texel counts as 0, i.e. (v.r)^0 = 1:
 * as shininess 0 unmapped. */
START_TEST(shininess_map_scales_the_exponent)
{
    enum { W = 40, H = 30 };
    static float img[3][W * H * 3];
    static const float quarter[1] = {0.25f}, negative[1] = {-2};
    const float shin[3] = {40, 10, 0};
    rt_camera cam = {0};
    rt_settings st;
    double worst = 0, peak = 0;
    int pass, i;
    cam.from = V(0, 0, 5); cam.at = V(0, 0, 0); cam.up = V(0, 1, 0); cam.fov = 40;
    rt_settings_default(&st);
    for (pass = 0; pass < 4; pass++) {
        rt_scene *s = tex_scene();
        rt_material m;
        rt_texture t;
        rt_image im;
        static float neg_img[W * H * 3];
        rt_material_default(&m);
        m.specular = V(0.8f, 0.8f, 0.8f);
        m.shininess = pass == 3 ? 40 : shin[pass];
        ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
        if (pass == 0 || pass == 3) {
            t = image_tex(1, 1, 1, RT_TEXEL_F32, pass ? negative : quarter);
            ck_assert_int_eq(rt_scene_add_texture(s, &t), 0);
            ck_assert_int_eq(rt_scene_set_material_map(s, 0, RT_MAP_SHININESS, 0, 1), RT_OK);
        }
        rt_scene_add_sphere(s, V(0, 0, 0), 1.3f, 0, 0);
        rt_scene_add_point_light(s, V(2, 3, 6), V(1, 1, 1), RT_FALLOFF_NONE);
        ck_assert_int_eq(rt_scene_commit(s), RT_OK);
        im.width = W; im.height = H; im.pixels = pass == 3 ? neg_img : img[pass];
        ck_assert_int_eq(rt_render(s, &cam, &st, &im, NULL), RT_OK);
        if (pass == 3)
            for (i = 0; i < W * H * 3; i++) ck_assert_msg(fabsf(neg_img[i] - img[2][i]) < 1e-6f, "negative texel, %d", i);
    }
    for (i = 0; i < W * H * 3; i++) {
        double d = fabs(img[0][i] - img[1][i]);
        if (d > worst) worst = d;
        if (img[1][i] > peak) peak = img[1][i];
    }
    ck_assert_msg(worst < 1e-6, "mapped 40 x 0.25 differs from 10 by %g", worst);
    ck_assert_msg(peak > 0.5, "no highlight (peak %g)", peak);
}
END_TEST

/* The model hand-over: an OBJ whose MTL names a map_Kd PNG loads with
 * the texture bound to its material's diffuse and ambient, OBJ's v
 * flipped to our top-down rows; a missing file is an error naming it. */
START_TEST(model_map_kd_is_bound)
{
    const char *dir = "/tmp/whitted_check_texture";
    char path[256], err[512];
    float px[2 * 2 * 3] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
    rt_image im = {2, 2, px};
    wt_scene ws;
    FILE *f;
    if (!wt_model_have_assimp()) return;
    ck_assert_int_eq(system("mkdir -p /tmp/whitted_check_texture"), 0);
    snprintf(path, sizeof path, "%s/t.png", dir);
    ck_assert_int_eq(wt_image_write(&im, path, err, sizeof err), 0);
    snprintf(path, sizeof path, "%s/q.mtl", dir);
    f = fopen(path, "w");
    fputs("newmtl t\nKd 1 1 1\nmap_Kd t.png\n", f);
    fclose(f);
    snprintf(path, sizeof path, "%s/q.obj", dir);
    f = fopen(path, "w");
    fputs("mtllib q.mtl\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvt 0 1\nvt 1 1\nvt 1 0\nvt 0 0\n"
          "usemtl t\nf 1/1 4/4 3/3\nf 1/1 3/3 2/2\n", f);
    fclose(f);
    ck_assert_msg(wt_scene_load_file(&ws, path, 0, 64, 48, err, sizeof err) == 0, "%s", err);
    ck_assert_uint_eq(ws.scene->used.textures, 1);
    ck_assert(ws.scene->materials[0].flags & MAT_MAPPED);
    ck_assert_int_eq(ws.scene->maps[0].tex[RT_MAP_DIFFUSE], 0);
    ck_assert_int_eq(ws.scene->maps[0].tex[RT_MAP_AMBIENT], 0);
    ck_assert(ws.scene->textures[0].t.width == 2 && ws.scene->textures[0].t.scale_v == -1);
    /* OBJ (u, v) = (0, 1) is the top-left texel: red */
    {
        rt_vec3 c = rti_texture_eval(&ws.scene->textures[0], 0.25f, 0.75f, v3(0, 0, 0));
        ck_assert_msg(c.x > 0.99f && c.y < 0.01f && c.z < 0.01f, "%g %g %g", (double)c.x, (double)c.y, (double)c.z);
    }
    wt_scene_free(&ws);
    snprintf(path, sizeof path, "%s/q.mtl", dir);
    f = fopen(path, "w");
    fputs("newmtl t\nKd 1 1 1\nmap_Kd gone.png\n", f);
    fclose(f);
    snprintf(path, sizeof path, "%s/q.obj", dir);
    ck_assert_int_eq(wt_scene_load_file(&ws, path, 0, 64, 48, err, sizeof err), -1);
    ck_assert_msg(strstr(err, "gone.png") != NULL, "%s", err);
}
END_TEST

/* A mesh quad with texture coordinates (and an instance of it moved and
 * scaled): each pixel's checker colour is the parity of the uv that
 * rt_intersect reports at its hit, and a constant tangent-space normal
 * map follows dp/du solved from the uvs (u runs along -x here). */
START_TEST(mesh_and_instance_uv_textures)
{
    enum { W = 48, H = 36 };
    static float px[W * H * 3], nm[3];
    static const float pos[] = {-1, 0, -1, 1, 0, -1, 1, 0, 1, -1, 0, 1};
    static const float uv[] = {1, 0, 0, 0, 0, 1, 1, 1};      /* u = (1 - x) / 2, v = (z + 1) / 2 */
    static const uint32_t ix[] = {0, 2, 1, 0, 3, 2};
    const float xf[12] = {0.5f, 0, 0, 3, 0, 0.5f, 0, 0, 0, 0, 0.5f, 0};
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    rt_material m;
    rt_texture t;
    rt_camera cam = {0};
    rt_settings st;
    rt_image img = {W, H, px};
    int32_t mesh, x, y, checked = 0, k;
    cap.materials = 4; cap.meshes = 1; cap.mesh_vertices = 4; cap.mesh_triangles = 2; cap.mesh_uvs = 4;
    cap.instances = 1; cap.textures = 2;
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    rt_material_default(&m);
    m.diffuse = V(0, 0, 0); m.ambient = V(1, 1, 1);
    rt_scene_add_material(s, &m);
    memset(&t, 0, sizeof t);
    t.kind = RT_TEX_CHECKER; t.color0 = V(1, 0, 0); t.color1 = V(0, 0, 1); t.scale_u = 4; t.scale_v = 4;
    ck_assert_int_eq(rt_scene_add_texture(s, &t), 0);
    ck_assert_int_eq(rt_scene_set_material_map(s, 0, RT_MAP_AMBIENT, 0, 1), RT_OK);
    mesh = rt_scene_add_mesh(s, pos, 4, NULL, uv, ix, 2, 0, NULL, NULL);
    ck_assert_int_ge(mesh, 0);
    ck_assert_int_ge(rt_scene_add_instance(s, mesh, xf, -1), 0);
    rt_scene_set_ambient(s, V(1, 1, 1));
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    cam.from = V(1.5f, 4, 3); cam.at = V(1.5f, 0, 0); cam.up = V(0, 1, 0); cam.fov = 50;
    rt_settings_default(&st);
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            rt_ray r;
            rt_hit h;
            float *p = px + 3 * (y * W + x);
            rt_camera_ray(&cam, W, H, x + 0.5f, y + 0.5f, &r, NULL);
            if (rt_intersect(s, &r, 0, INFINITY, &h) != RT_HIT) continue;
            ck_assert(h.has_tex);
            if (near_edge(h.tex_u, h.tex_v, 4, 4) < 0.03) continue;
            checked++;
            ck_assert_msg(parity(h.tex_u, h.tex_v, 4, 4) ? (p[2] == 1 && p[0] == 0) : (p[0] == 1 && p[2] == 0),
                          "pixel (%d %d) uv (%g %g): %g %g %g", x, y, (double)h.tex_u, (double)h.tex_v, (double)p[0],
                          (double)p[1], (double)p[2]);
        }
    ck_assert_int_gt(checked, W * H / 10);
    /* normal map (0.6, 0, 0.8) in (dp/du, dp/dv, n): dp/du = -x / 2 per unit u on the mesh */
    nm[0] = 0.8f; nm[1] = 0.5f; nm[2] = 0.9f;
    ck_assert_int_eq(rt_scene_init(test_block, sizeof test_block, &cap, &s), RT_OK);
    rt_scene_add_material(s, &m);
    t = image_tex(1, 1, 3, RT_TEXEL_F32, nm);
    rt_scene_add_texture(s, &t);
    rt_scene_set_material_map(s, 0, RT_MAP_NORMAL, 0, 1);
    mesh = rt_scene_add_mesh(s, pos, 4, NULL, uv, ix, 2, 0, NULL, NULL);
    rt_scene_add_instance(s, mesh, xf, -1);
    rt_scene_commit(s);
    for (k = 0; k < 2; k++) {
        rt_vec3 n;
        cam.from = V(k ? 3.0f : 0.0f, 3, 0.01f); cam.at = V(k ? 3.0f : 0.0f, 0, 0); cam.up = V(0, 0, -1); cam.fov = 5;
        n = debug_normal_at_centre(s, &cam);
        ck_assert_msg(fabsf(n.x + 0.6f) < 3e-3f && fabsf(n.y - 0.8f) < 3e-3f && fabsf(n.z) < 3e-3f,
                      "%s: normal (%g %g %g), want (-0.6 0.8 0)", k ? "instance" : "mesh", (double)n.x, (double)n.y,
                      (double)n.z);
    }
}
END_TEST

static Suite *texture_suite(void)
{
    Suite *s = suite_create("texture");
    TCase *t = tcase_create("texture");
    tcase_set_timeout(t, 60);
    tcase_add_test(t, srgb_decode_matches_the_standard);
    tcase_add_test(t, lookup_at_known_coordinates_and_bilinear_weights);
    tcase_add_test(t, channels_and_formats);
    tcase_add_test(t, sphere_uv_as_documented);
    tcase_add_test(t, plane_uv_as_documented);
    tcase_add_test(t, cone_uv_as_documented);
    tcase_add_test(t, bump_normal_of_analytic_height_fields);
    tcase_add_test(t, normal_map_and_clamp);
    tcase_add_test(t, bad_texture_input_rejected);
    tcase_add_test(t, no_texture_capacity_no_bytes);
    tcase_add_test(t, nff_forms_match_the_api);
    tcase_add_test(t, nff_texture_errors_name_the_line);
    tcase_add_test(t, shininess_map_scales_the_exponent);
    tcase_add_test(t, model_map_kd_is_bound);
    tcase_add_test(t, mesh_and_instance_uv_textures);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(texture_suite)
