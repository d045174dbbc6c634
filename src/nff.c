/* nff.c -- Eric Haines' Neutral File Format, parsed from a memory buffer
 * straight into a scene: no allocation, no NUL terminator needed, errors
 * name the line.  One parser serves two passes: with no scene it only
 * counts what a scene would need (rt_nff_capacity).  Our extensions are
 * documented in docs/nff.md.  A loader like any other: it uses the public
 * API (and the util layer's vectors and messages) and nothing of the
 * scene's insides, so a loader for another format can start from it. */
#include <stdio.h>
#include <string.h>
#include "nff_lex.h"

#define POLY_LOCAL 256          /* vertices parsed on the stack; more go to rt_scene_polygon_buffer */
#define ERR_BYTES 256
#define MAX_VERTS (1 << 24)

static rt_status perr(nff_parser *ps, const char *fmt, ...)
{
    char body[200];
    va_list ap;
    /* Name the line the entity (or `v` line) starts on, not where reading
     * stopped: "gears.nff:17: 'p' expects 144 vertices, got 3". */
    int line = ps->item_line ? ps->item_line : ps->line;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    rti_msg_printf(ps->err, ps->errn, "%s:%d: %s", ps->name ? ps->name : "<nff>", line, body);
    if (ps->info) ps->info->line = line;
    return RT_ERR_PARSE;
}

/* Reads n numbers for `what`; the error says which one is missing. */
static rt_status numbers(nff_parser *ps, float *v, int n, const char *what)
{
    int i;
    for (i = read_floats(ps, v, n); i < n; i++) {
        if (!number(ps, &v[i])) {
            if (ps->p >= ps->end) return perr(ps, "'%s' expects %d numbers, file ends after %d", what, n, i);
            return perr(ps, "'%s' expects %d numbers, number %d is not a number", what, n, i + 1);
        }
        if (!isfinite(v[i])) return perr(ps, "'%s': number %d is out of float range", what, i + 1);
    }
    return RT_OK;
}

/* 1 if another number follows on the same line. */
static int number_on_line(nff_parser *ps)
{
    skip(ps, 0);
    return ps->p < ps->end && (*ps->p == '-' || *ps->p == '+' || *ps->p == '.' || (*ps->p >= '0' && *ps->p <= '9'));
}

static rt_status add_result(nff_parser *ps, int32_t r, const char *what)
{
    if (r >= 0) { ps->objects++; return RT_OK; }
    return perr(ps, "'%s': %s", what, rt_scene_last_error(ps->s));
}

static rt_status need_material(nff_parser *ps, const char *what)
{
    if (ps->material < 0 && ps->s) {
        /* Objects before any `f` get a matte white default. */
        rt_material m;
        rt_material_default(&m);
        ps->fill = m;
        ps->material = rt_scene_add_material(ps->s, &m);
        if (ps->material < 0) return perr(ps, "'%s': %s", what, rt_scene_last_error(ps->s));
    } else if (ps->material < 0) {
        ps->cap->materials++;
        ps->material = 0;
    }
    return RT_OK;
}

static rt_status parse_view(nff_parser *ps)
{
    static const char *keys[6] = {"from", "at", "up", "angle", "hither", "resolution"};
    static const int counts[6] = {3, 3, 3, 1, 1, 2};
    float v[6][3];
    char w[32];
    int i, at[6];
    rt_status e;
    for (i = 0; i < 6; i++) {
        ps->item_line = 0;
        if (!word(ps, w, sizeof w)) return perr(ps, "'v' expects '%s', file ends", keys[i]);
        ps->item_line = at[i] = ps->line;
        if (strcmp(w, keys[i]) != 0) return perr(ps, "'v' expects '%s', got '%s'", keys[i], w);
        if ((e = numbers(ps, v[i], counts[i], keys[i]))) return e;
    }
    if (v[5][0] < 1 || v[5][1] < 1 || v[5][0] > 65536 || v[5][1] > 65536 || v[5][0] != floorf(v[5][0]) ||
        v[5][1] != floorf(v[5][1]))
        return perr(ps, "'resolution' expects two integers in 1..65536, got %g %g", (double)v[5][0], (double)v[5][1]);
    ps->item_line = at[3];
    if (!(v[3][0] > 0 && v[3][0] < 180)) return perr(ps, "'angle' expects degrees in (0, 180), got %g", (double)v[3][0]);
    ps->item_line = at[4];
    if (v[4][0] < 0) return perr(ps, "'hither' expects a distance >= 0, got %g", (double)v[4][0]);
    {
        /* A camera the renderer would refuse is this block's error, named
         * by its line, not a render-time "camera: ..." without a file.
         * rt_camera_ray is the judge, so parser and renderer agree. */
        rt_camera c = {0};
        rt_ray r;
        rt_vec3 d;
        c.from = v3(v[0][0], v[0][1], v[0][2]);
        c.at = v3(v[1][0], v[1][1], v[1][2]);
        c.up = v3(v[2][0], v[2][1], v[2][2]);
        c.fov = v[3][0];
        c.hither = v[4][0];
        d = v_sub(c.at, c.from);
        ps->item_line = ps->view_line;
        if (rt_camera_ray(&c, 2, 2, 1.0f, 1.0f, &r, NULL) != RT_OK) {
            if (d.x == 0 && d.y == 0 && d.z == 0)
                return perr(ps, "'v': 'from' and 'at' are the same point (%g %g %g): no view direction",
                            (double)c.from.x, (double)c.from.y, (double)c.from.z);
            if (c.up.x == 0 && c.up.y == 0 && c.up.z == 0) return perr(ps, "'v': 'up' is zero");
            return perr(ps, "'v': 'up' (%g %g %g) is parallel to the view direction (at - from = %g %g %g)",
                        (double)c.up.x, (double)c.up.y, (double)c.up.z, (double)d.x, (double)d.y, (double)d.z);
        }
    }
    if (ps->cam) {
        ps->cam->from = v3(v[0][0], v[0][1], v[0][2]);
        ps->cam->at = v3(v[1][0], v[1][1], v[1][2]);
        ps->cam->up = v3(v[2][0], v[2][1], v[2][2]);
        ps->cam->fov = v[3][0];
        ps->cam->hither = v[4][0];
    }
    if (ps->info) {
        ps->info->has_view = 1;
        ps->info->view_line = ps->view_line;
        ps->info->width = (int32_t)v[5][0];
        ps->info->height = (int32_t)v[5][1];
    }
    return RT_OK;
}

static rt_status parse_light(nff_parser *ps)
{
    float p[3], c[3] = {1, 1, 1};
    rt_status e = numbers(ps, p, 3, "l");
    int coloured = 0;
    if (e) return e;
    if (number_on_line(ps)) {
        if ((e = numbers(ps, c, 3, "l colour"))) return e;
        coloured = 1;
    }
    ps->lights++;
    if (!ps->s) { ps->cap->lights++; return RT_OK; }
    {
        /* An uncoloured light's intensity depends on the file's light
         * count, which rt_load_nff's counting pass found. */
        rt_vec3 colour = coloured ? v3(c[0], c[1], c[2]) : ps->uncoloured;
        int32_t r = rt_scene_add_point_light(ps->s, v3(p[0], p[1], p[2]), colour, RT_FALLOFF_NONE);
        if (r < 0) return perr(ps, "'l': %s", rt_scene_last_error(ps->s));
    }
    return RT_OK;
}

/* Our light extensions (docs/nff-extensions.md); plain NFF never uses
 * these keywords, so plain files read exactly as before.
 *   ld dx dy dz r g b                         directional (travel direction)
 *   lp x y z r g b falloff                    point light, falloff 0 none, 1 linear, 2 quadratic
 *   lr px py pz ux uy uz vx vy vz r g b [n]   rectangle: corner, edges, radiance, n x n samples
 *   lk cx cy cz nx ny nz radius r g b [n]     disk: centre, normal, radius, radiance, samples */
static rt_status parse_light_ext(nff_parser *ps, const char *w)
{
    float f[13], samples = 0;
    rt_light l;
    int want = !strcmp(w, "ld") ? 6 : !strcmp(w, "lp") ? 7 : !strcmp(w, "lr") ? 12 : 10;
    rt_status e = numbers(ps, f, want, w);
    if (e) return e;
    if ((w[1] == 'r' || w[1] == 'k') && number_on_line(ps)) {
        if ((e = numbers(ps, &samples, 1, w))) return e;
        if (samples < 1 || samples > RT_MAX_SPP || samples != floorf(samples))
            return perr(ps, "'%s' expects samples per side in 1..%d, got %g", w, RT_MAX_SPP, (double)samples);
    }
    ps->lights++;
    if (!ps->s) { ps->cap->lights++; return RT_OK; }
    memset(&l, 0, sizeof l);
    l.samples = (int32_t)samples;
    switch (w[1]) {
    case 'd':
        l.kind = RT_LIGHT_DIRECTIONAL; l.direction = v3(f[0], f[1], f[2]); l.color = v3(f[3], f[4], f[5]);
        break;
    case 'p':
        if (f[6] != 0 && f[6] != 1 && f[6] != 2) return perr(ps, "'lp' expects falloff 0, 1 or 2, got %g", (double)f[6]);
        l.kind = RT_LIGHT_POINT; l.position = v3(f[0], f[1], f[2]); l.color = v3(f[3], f[4], f[5]);
        l.falloff = (int32_t)f[6];
        break;
    case 'r':
        l.kind = RT_LIGHT_RECT; l.position = v3(f[0], f[1], f[2]); l.u = v3(f[3], f[4], f[5]);
        l.v = v3(f[6], f[7], f[8]); l.color = v3(f[9], f[10], f[11]);
        break;
    default:
        l.kind = RT_LIGHT_DISK; l.position = v3(f[0], f[1], f[2]); l.u = v3(f[3], f[4], f[5]);
        l.radius = f[6]; l.color = v3(f[7], f[8], f[9]);
    }
    if (rt_scene_add_light(ps->s, &l) < 0) return perr(ps, "'%s': %s", w, rt_scene_last_error(ps->s));
    return RT_OK;
}

/* Our camera and material extensions (docs/nff-extensions.md):
 *   vl aperture focal_distance        thin lens of the view (0 focal = |at - from|)
 *   fg reflect_exponent refract_exponent   glossy lobes of the current `f` (0 = sharp) */
static rt_status parse_lens(nff_parser *ps)
{
    float f[2];
    rt_status e = numbers(ps, f, 2, "vl");
    if (e) return e;
    if (!(f[0] >= 0) || !(f[1] >= 0) || !isfinite(f[0]) || !isfinite(f[1]))
        return perr(ps, "'vl' expects aperture and focal distance >= 0, got %g %g", (double)f[0], (double)f[1]);
    if (ps->cam) { ps->cam->aperture = f[0]; ps->cam->focal_distance = f[1]; }
    return RT_OK;
}


static rt_status parse_gloss(nff_parser *ps)
{
    float f[2];
    rt_status e = numbers(ps, f, 2, "fg");
    if (e || (e = need_material(ps, "fg"))) return e;
    if (!(f[0] >= 0) || !(f[1] >= 0) || !isfinite(f[0]) || !isfinite(f[1]))
        return perr(ps, "'fg' expects Phong exponents >= 0 (0 = sharp), got %g %g", (double)f[0], (double)f[1]);
    if (!ps->s) return RT_OK;
    ps->fill.gloss_reflect = f[0];
    ps->fill.gloss_refract = f[1];
    if (rt_scene_set_material(ps->s, ps->material, &ps->fill)) return perr(ps, "'fg': %s", rt_scene_last_error(ps->s));
    return RT_OK;
}

/* The next word if it is on this line. */
static int line_word(nff_parser *ps, char *w, size_t n)
{
    skip(ps, 0);
    if (ps->p >= ps->end || *ps->p == '\n' || *ps->p == '#') return 0;
    return word(ps, w, n);
}

/* Our texture extension (docs/nff-extensions.md), for the material of the
 * last `f`:
 *   ft SLOT checker r0 g0 b0 r1 g1 b1 scale_u scale_v [strength]
 *   ft SLOT noise   r0 g0 b0 r1 g1 b1 frequency octaves [strength]
 *   ft SLOT image   PATH [repeat|clamp] [strength]
 * SLOT is color (ambient and diffuse), ambient, diffuse, specular,
 * reflective, transmissive, bump or normal.  Images come decoded from the
 * caller (rt_load_nff_images); the core never opens a file. */
static rt_status parse_texture(nff_parser *ps)
{
    static const char *const slots[] = {"ambient", "diffuse", "specular", "reflective", "transmissive",
                                        "bump", "normal", "color"};
    char slot[32], kind[32], path[1024];
    float f[8], strength = 1;
    rt_texture t;
    int sl = -1, k, img = -1, wrap = -1;
    rt_status e = need_material(ps, "ft");
    if (e) return e;
    if (!line_word(ps, slot, sizeof slot) || !line_word(ps, kind, sizeof kind))
        return perr(ps, "'ft' expects a slot and a kind (checker, noise or image)");
    for (k = 0; k < 8; k++)
        if (!strcmp(slot, slots[k])) sl = k;
    if (sl < 0)
        return perr(ps, "'ft' slot '%s' unknown (expected color, ambient, diffuse, specular, reflective, transmissive, "
                    "bump or normal)", slot);
    memset(&t, 0, sizeof t);
    if (!strcmp(kind, "checker") || !strcmp(kind, "noise")) {
        if ((e = numbers(ps, f, 8, "ft"))) return e;
        t.kind = kind[0] == 'c' ? RT_TEX_CHECKER : RT_TEX_NOISE;
        t.color0 = v3(f[0], f[1], f[2]);
        t.color1 = v3(f[3], f[4], f[5]);
        if (t.kind == RT_TEX_CHECKER) { t.scale_u = f[6]; t.scale_v = f[7]; }
        else {
            if (!(f[6] > 0) || f[7] < 1 || f[7] > 16 || f[7] != floorf(f[7]))
                return perr(ps, "'ft' noise expects frequency > 0 and octaves 1..16, got %g %g", (double)f[6], (double)f[7]);
            t.frequency = f[6];
            t.octaves = (int32_t)f[7];
        }
    } else if (!strcmp(kind, "image")) {
        char w[32];
        if (!line_word(ps, path, sizeof path)) return perr(ps, "'ft' image expects a file name");
        skip(ps, 0);
        if (ps->p < ps->end && ((*ps->p >= 'a' && *ps->p <= 'z') || (*ps->p >= 'A' && *ps->p <= 'Z'))) {
            line_word(ps, w, sizeof w);
            if (!strcmp(w, "repeat")) wrap = RT_WRAP_REPEAT;
            else if (!strcmp(w, "clamp")) wrap = RT_WRAP_CLAMP;
            else return perr(ps, "'ft' image wrap '%s' unknown (expected repeat or clamp)", w);
        }
        for (k = 0; k < ps->n_images && img < 0; k++)
            if (ps->images[k].path && !strcmp(ps->images[k].path, path)) img = k;
        if (ps->s && img < 0)
            return perr(ps, "'ft' image '%s' was not decoded by the caller (rt_load_nff_images; the CLI and "
                        "wt_scene_load_nff do it)", path);
    } else return perr(ps, "'ft' kind '%s' unknown (expected checker, noise or image)", kind);
    if (number_on_line(ps) && (e = numbers(ps, &strength, 1, "ft strength"))) return e;
    if (!ps->s) { ps->cap->textures++; return RT_OK; }
    if (img >= 0) {
        t = ps->images[img].texture;
        if (wrap >= 0) t.wrap = wrap;
    }
    {
        int32_t id = rt_scene_add_texture(ps->s, &t);
        if (id < 0) return perr(ps, "'ft': %s", rt_scene_last_error(ps->s));
        for (k = sl == 7 ? 0 : sl; k <= (sl == 7 ? 1 : sl); k++)
            if (rt_scene_set_material_map(ps->s, ps->material, k, id, strength))
                return perr(ps, "'ft': %s", rt_scene_last_error(ps->s));
    }
    return RT_OK;
}

static rt_status parse_fill(nff_parser *ps)
{
    float f[8];
    rt_material m;
    rt_status e = numbers(ps, f, 8, "f");
    if (e) return e;
    if (f[6] > 0 && !(f[7] > 0))
        return perr(ps, "'f' has transmittance %g but index of refraction %g (expected > 0)", (double)f[6], (double)f[7]);
    if (!ps->s) { ps->cap->materials++; ps->material = 0; return RT_OK; }
    memset(&m, 0, sizeof m);
    m.diffuse = v3(f[0] * f[3], f[1] * f[3], f[2] * f[3]);
    m.ambient = m.diffuse;
    m.specular = v3(f[4], f[4], f[4]);
    m.shininess = f[5];
    m.reflective = m.specular;
    m.transmissive = v3(f[6], f[6], f[6]);
    m.ior = f[7] > 0 ? f[7] : 1.0f;  /* real files say 0 on opaque materials */
    ps->fill = m;
    ps->material = rt_scene_add_material(ps->s, &m);
    if (ps->material < 0) return perr(ps, "'f': %s", rt_scene_last_error(ps->s));
    return RT_OK;
}

static rt_status parse_sphere(nff_parser *ps)
{
    float v[4];
    rt_status e = numbers(ps, v, 4, "s");
    if (e || (e = need_material(ps, "s"))) return e;
    if (v[3] == 0) return perr(ps, "'s' expects a non-zero radius");
    if (!ps->s) { ps->cap->spheres++; return RT_OK; }
    return add_result(ps, rt_scene_add_sphere(ps->s, v3(v[0], v[1], v[2]), fabsf(v[3]), ps->material, v[3] < 0), "s");
}

static rt_status parse_cone(nff_parser *ps)
{
    float v[8];
    rt_status e = numbers(ps, v, 8, "c");
    if (e || (e = need_material(ps, "c"))) return e;
    if ((v[3] < 0) != (v[7] < 0) && v[3] != 0 && v[7] != 0)
        return perr(ps, "'c' expects both radii of one sign (negative = inside visible), got %g and %g",
                    (double)v[3], (double)v[7]);
    if (v[0] == v[4] && v[1] == v[5] && v[2] == v[6]) return perr(ps, "'c' has a zero-length axis (base = apex)");
    if (v[3] == 0 && v[7] == 0) return perr(ps, "'c' expects a non-zero radius");
    if (!ps->s) { ps->cap->cones++; return RT_OK; }
    return add_result(ps, rt_scene_add_cone(ps->s, v3(v[0], v[1], v[2]), fabsf(v[3]), v3(v[4], v[5], v[6]),
                                            fabsf(v[7]), ps->material, v[3] < 0 || v[7] < 0), "c");
}

static rt_status vertex_count(nff_parser *ps, const char *what, int per, int32_t *n)
{
    float f;
    size_t left;
    const char *q = ps->p;
    if (q + 2 < ps->end && q[0] == ' ' && q[1] == '3' && ends_number(q[2])) {
        /* " 3" and a blank (a triangle): what read_floats makes of it */
        f = 3;
        ps->p = q + 2;
    } else if ((read_floats(ps, &f, 1) != 1 && !number(ps, &f)) || f != floorf(f))
        return perr(ps, "'%s' expects a vertex count", what);
    if (f < 3) return perr(ps, "'%s' expects at least 3 vertices, got %g", what, (double)f);
    left = (size_t)(ps->end - ps->p);
    /* Each vertex takes at least 2 * per characters: refuse absurd counts
     * before any work. */
    if (f > MAX_VERTS || (size_t)f * 2 * (size_t)per > left + 1)
        return perr(ps, "'%s' expects %.0f vertices, the file is too short for that many", what, (double)f);
    *n = (int32_t)f;
    return RT_OK;
}

/* Vertices are read up to 16 at a time (one read_floats call for a
 * triangle's 9 numbers); the vertex whose numbers it stops in is finished
 * number by number, for the error. */
#define VERTS_PER_READ 16
static rt_status read_vertices(nff_parser *ps, const char *what, int32_t n, int per, rt_vec3 *v, rt_vec3 *nrm)
{
    int32_t i = 0;
    while (i < n) {
        float f[6 * VERTS_PER_READ];
        int m = n - i < VERTS_PER_READ ? (int)(n - i) : VERTS_PER_READ, got = read_floats(ps, f, m * per), j, k;
        for (j = 0; j + per <= got; j += per, i++) {
            if (v) v[i] = v3(f[j], f[j + 1], f[j + 2]);
            if (nrm) nrm[i] = v3(f[j + 3], f[j + 4], f[j + 5]);
        }
        if (got == m * per) continue;
        for (k = got - j; k < per; k++)
            if (!number(ps, &f[j + k]) || !isfinite(f[j + k]))
                return perr(ps, "'%s' expects %d vertices, got %d", what, (int)n, (int)i);
        if (v) v[i] = v3(f[j], f[j + 1], f[j + 2]);
        if (nrm) nrm[i] = v3(f[j + 3], f[j + 4], f[j + 5]);
        i++;
    }
    return RT_OK;
}

/* A `p` polygon's vertices, read, into the scene. */
static rt_status add_polygon(nff_parser *ps, const rt_vec3 *v, int32_t n)
{
    /* Meshes carry zero-area polygons (three equal vertices in a public
     * 2257-triangle teapot): they cover nothing, so like zero-area
     * patches they are skipped and counted (rt_nff_info.skipped_polygons),
     * not a reason to refuse the file. */
    int32_t r = n == 3 ? rt_scene_add_triangle(ps->s, v, NULL, ps->material)
                       : rt_scene_add_polygon(ps->s, v, n, ps->material);
    if (r == RT_ERR_DEGENERATE) {
        if (!ps->skipped_p && !ps->skipped) ps->skipped_line = ps->item_line;
        ps->skipped_p++;
        return RT_OK;
    }
    return add_result(ps, r, "p");
}

static rt_status parse_polygon(nff_parser *ps)
{
    rt_vec3 local[POLY_LOCAL], *v = local;
    int32_t n;
    rt_status e = vertex_count(ps, "p", 3, &n);
    if (e || (e = need_material(ps, "p"))) return e;
    if (n > POLY_LOCAL) {
        if (!ps->s) {
            /* Unknown shape: room for any of rt_scene_add_polygon's ways. */
            if ((e = read_vertices(ps, "p", n, 3, NULL, NULL))) return e;
            rt_polygon_capacity(NULL, n, ps->cap);
            return RT_OK;
        }
        /* Large polygons are parsed straight into the scene's free vertex
         * room (the counting pass reserved it). */
        if (!(v = rt_scene_polygon_buffer(ps->s, n))) return perr(ps, "'p': %s", rt_scene_last_error(ps->s));
    }
    if ((e = read_vertices(ps, "p", n, 3, v, NULL))) return e;
    if (!ps->s) {
        /* Exactly what the loading pass will store (rt_scene_add_triangle
         * and rt_scene_add_polygon decide on the same floats); a zero-area
         * polygon needs nothing. */
        if (n == 3) {
            if (v_len(v_cross(v_sub(v[1], v[0]), v_sub(v[2], v[0]))) != 0) ps->cap->triangles++;
        } else {
            rt_capacity c;
            memset(&c, 0, sizeof c);
            if (rt_polygon_capacity(v, n, &c) == RT_OK) rt_polygon_capacity(v, n, ps->cap);
        }
        return RT_OK;
    }
    return add_polygon(ps, v, n);
}

static rt_status parse_patch(nff_parser *ps)
{
    rt_vec3 v[POLY_LOCAL], nrm[POLY_LOCAL];
    int32_t n, i;
    rt_status e = vertex_count(ps, "pp", 6, &n);
    if (e || (e = need_material(ps, "pp"))) return e;
    if (n > POLY_LOCAL) return perr(ps, "'pp' supports up to %d vertices, got %d", POLY_LOCAL, (int)n);
    if ((e = read_vertices(ps, "pp", n, 6, v, nrm))) return e;
    for (i = 0; i < n; i++)
        if (v_len(nrm[i]) == 0) return perr(ps, "'pp' vertex %d has a zero normal", (int)i + 1);
    /* SPD patches are triangles; larger (convex) patches become fans.
     * Tessellators emit zero-area patches at poles (SPD's teapot does at
     * the lid and spout): they cover nothing, so they are skipped and
     * counted in rt_nff_info.skipped rather than failing the file. */
    {
        int32_t obj = -1;
        for (i = 1; i + 1 < n; i++) {
            rt_vec3 tv[3], tn[3];
            int32_t r;
            if (v_len(v_cross(v_sub(v[i], v[0]), v_sub(v[i + 1], v[0]))) == 0) continue;
            if (!ps->s) { ps->cap->triangles++; ps->cap->normals++; continue; }
            tv[0] = v[0]; tv[1] = v[i]; tv[2] = v[i + 1];
            tn[0] = nrm[0]; tn[1] = nrm[i]; tn[2] = nrm[i + 1];
            /* One patch is one object: later fan triangles join it. */
            r = obj < 0 ? rt_scene_add_triangle(ps->s, tv, tn, ps->material)
                        : rt_scene_add_triangle_to(ps->s, obj, tv, tn, ps->material);
            if (r < 0) return perr(ps, "'pp': %s", rt_scene_last_error(ps->s));
            obj = r;
        }
        if (obj >= 0) ps->objects++;
        else if (ps->s) {
            if (!ps->skipped_p && !ps->skipped) ps->skipped_line = ps->item_line;
            ps->skipped++;
        }
    }
    return RT_OK;
}

/* Words other NFF dialects use, so that their files get a hint rather
 * than a bare "unknown entity" (docs/nff.md, "Other dialects"). */
static rt_status unknown_entity(nff_parser *ps, const char *w)
{
    const unsigned char *u = (const unsigned char *)w;
    size_t i;
    for (i = 0; u[i]; i++)
        if (u[i] < 0x20 || u[i] == 0x7f)
            return perr(ps, "binary data (byte 0x%02x), not NFF text", (unsigned)u[i]);
    if (!strcmp(w, "nff") && ps->entities == 1)
        return perr(ps, "'nff' header: this is Sense8's NFF (WorldToolKit), a different format of the same "
                        "name that whitted does not read (docs/nff.md)");
    if (!strcmp(w, "fm") || !strcmp(w, "tt") || !strcmp(w, "tpa") || !strcmp(w, "anim") || !strcmp(w, "am") ||
        !strcmp(w, "k") || !strcmp(w, "x") || !strcmp(w, "mesh") || !strcmp(w, "i"))
        return perr(ps, "unknown entity '%s': this is BART's NFF extension (animated scenes: fm, tt, tpa, anim, "
                        "x, k, mesh), which whitted does not read (docs/nff.md)", w);
    if (!strcmp(w, "L"))
        /* L r g b power atten c0 c1 c2, emitter polygons, L 0 0 0 0: its
         * emitters are arbitrary polygons with their own falloff model,
         * which our rectangle and disk lights (physical cos/d^2) do not
         * reproduce, so it is refused rather than read approximately. */
        return perr(ps, "'L' is the course area-light extension (L r g b power atten c0 c1 c2, polygons, "
                        "L 0 0 0 0); whitted does not read it: write the emitters as our 'lr' rectangle or "
                        "'lk' disk lights (docs/nff-extensions.md)");
    return perr(ps, "unknown entity '%s' (expected v, b, l, f, c, s, p, pp, #, or our ld, lp, lr, lk, vl, fg, ft)", w);
}

/* A UTF-8 byte-order mark, as some editors write one. */
static void skip_bom(nff_parser *ps)
{
    if (ps->p == ps->start && ps->end - ps->p >= 3 && (unsigned char)ps->p[0] == 0xef &&
        (unsigned char)ps->p[1] == 0xbb && (unsigned char)ps->p[2] == 0xbf)
        ps->p += 3;
}

/* The entities that start before limit (ps->end: all); the last may go
 * on past it. */
static rt_status parse_until(nff_parser *ps, const char *limit)
{
    char w[32];
    rt_status e = RT_OK;
    for (;;) {
        skip(ps, 1);
        if (ps->p >= limit || !word(ps, w, sizeof w)) break;
        ps->item_line = ps->line;
        ps->entities++;
        if (!strcmp(w, "v")) { ps->view_line = ps->line; e = parse_view(ps); }
        else if (!strcmp(w, "b")) {
            float c[3];
            if (!(e = numbers(ps, c, 3, "b")) && ps->s && rt_scene_set_background(ps->s, v3(c[0], c[1], c[2])))
                e = perr(ps, "'b': %s", rt_scene_last_error(ps->s));
        } else if (!strcmp(w, "l")) e = parse_light(ps);
        else if (!strcmp(w, "f")) e = parse_fill(ps);
        else if (!strcmp(w, "s")) e = parse_sphere(ps);
        else if (!strcmp(w, "c")) e = parse_cone(ps);
        else if (!strcmp(w, "p")) e = parse_polygon(ps);
        else if (!strcmp(w, "pp")) e = parse_patch(ps);
        else if (!strcmp(w, "ld") || !strcmp(w, "lp") || !strcmp(w, "lr") || !strcmp(w, "lk")) e = parse_light_ext(ps, w);
        else if (!strcmp(w, "vl")) e = parse_lens(ps);
        else if (!strcmp(w, "fg")) e = parse_gloss(ps);
        else if (!strcmp(w, "ft")) e = parse_texture(ps);
        else e = unknown_entity(ps, w);
        if (e) return e;
    }
    return RT_OK;
}

static rt_status parse_all(nff_parser *ps)
{
    skip_bom(ps);
    return parse_until(ps, ps->end);
}

rt_status rt_nff_capacity(const char *text, size_t length, rt_capacity *cap, char *err, size_t err_size)
{
    nff_parser ps;
    rt_status e;
    if (!text || !cap) { rti_msg_printf(err, err_size, "rt_nff_capacity: NULL argument"); return RT_ERR_INVALID_ARG; }
    memset(&ps, 0, sizeof ps);
    memset(cap, 0, sizeof *cap);
    ps.p = ps.start = text; ps.end = text + length; ps.line = 1;
    ps.err = err; ps.errn = err_size; ps.cap = cap; ps.material = -1;
    if (err && err_size) err[0] = 0;
    e = parse_all(&ps);
    if (e) memset(cap, 0, sizeof *cap);
    return e;
}

rt_status rt_load_nff(rt_scene *s, const char *text, size_t length, const char *name, int32_t spd,
                      rt_camera *cam, rt_nff_info *info)
{
    return rt_load_nff_images(s, text, length, name, spd, cam, info, NULL, 0);
}

/* The pieces a caller read (rt_nff_read_piece), if any. */
typedef struct {
    int32_t n;
    rt_nff_piece_fn get;
    void *ud;
} piece_source;

/* A block from rt_nff_read_piece on this text, starting where the last
 * ended, or NULL. */
static const nff_piece_head *piece_ok(const void *block, size_t length, uint64_t begin)
{
    const nff_piece_head *h = block;
    if (!h || ((uintptr_t)h & 7) || h->magic != NFF_PIECE_MAGIC || h->length != length || h->begin != begin ||
        h->end < begin || h->end > length || h->used > h->room)
        return NULL;
    return h;
}

/* parse_all over the pieces' records: a span is read as text, a run of
 * triangles is added from its records when the text's reading has come
 * to its first one (else, say where a piece began inside an entity, the
 * rest of the text is read as text).  Each record holds what
 * parse_polygon would have read there, so the scene and every message
 * are parse_all's. */
static rt_status parse_pieces(nff_parser *ps, const piece_source *src)
{
    const char *text = ps->start;
    size_t length = (size_t)(ps->end - ps->start);
    uint64_t at = 0;
    int line = 1;               /* of the piece's begin */
    int32_t k;
    rt_status e;
    skip_bom(ps);
    for (k = 0; k < src->n; k++) {
        const nff_piece_head *h = piece_ok(src->get(src->ud, k), length, at);
        const unsigned char *b, *stop;
        if (!h) break;
        b = (const unsigned char *)(h + 1);
        stop = b + h->used;
        while (b + sizeof(nff_piece_item) <= stop) {
            const nff_piece_item *it = (const nff_piece_item *)b;
            const nff_piece_tri *t = (const nff_piece_tri *)(it + 1);
            uint32_t i;
            b += sizeof *it;
            if (it->to > length) return parse_until(ps, ps->end);
            if (!it->count) {
                if ((e = parse_until(ps, text + it->to))) return e;
                continue;
            }
            if ((size_t)(stop - b) / sizeof *t < it->count) return parse_until(ps, ps->end);
            skip(ps, 1);
            if (ps->p != text + it->at) return parse_until(ps, ps->end);
            for (i = 0; i < it->count; i++, t++) {
                rt_vec3 v[3];
                ps->item_line = line + t->line;
                ps->entities++;
                if ((e = need_material(ps, "p"))) return e;
                v[0] = v3(t->v[0], t->v[1], t->v[2]);
                v[1] = v3(t->v[3], t->v[4], t->v[5]);
                v[2] = v3(t->v[6], t->v[7], t->v[8]);
                if ((e = add_polygon(ps, v, 3))) return e;
            }
            ps->p = text + it->to;
            ps->line = line + it->end_line;
            b = (const unsigned char *)t;
        }
        at = h->end;
        line += (int)h->lines;
    }
    return parse_until(ps, ps->end);
}

/* The loading pass; lights >= 0: the light count (rt_load_nff_counted),
 * else a counting pass finds it first.  src: read the pieces' records
 * (the first reading only). */
static rt_status load(rt_scene *s, const char *text, size_t length, const char *name, int32_t spd, rt_camera *cam,
                      rt_nff_info *info, const rt_nff_image *images, int32_t n_images, int32_t lights,
                      const piece_source *src)
{
    nff_parser ps;
    rt_capacity count;
    rt_camera cam_tmp;
    rt_nff_info info_tmp;
    char err[ERR_BYTES];
    rt_status e = RT_OK;
    float I = 1.0f;
    if (rt_scene_counts(s, NULL, NULL)) return RT_ERR_INVALID_ARG;
    if (!text) return rt_scene_set_error(s, RT_ERR_INVALID_ARG, "rt_load_nff: NULL text");
    if ((e = rt_scene_savepoint(s)))
        return e == RT_ERR_COMMITTED ? rt_scene_set_error(s, e, "rt_load_nff: scene is committed") : e;
    memset(&info_tmp, 0, sizeof info_tmp);
    memset(&cam_tmp, 0, sizeof cam_tmp);
    err[0] = 0;
    if (n_images < 0 || (n_images > 0 && !images))
        return rt_scene_set_error(s, RT_ERR_INVALID_ARG, "rt_load_nff_images: a negative count or NULL images");
    if (lights < 0) {
        /* A counting pass first: SPD's light intensity depends on how
         * many lights the file has, and lights come before they are
         * counted. */
        memset(&ps, 0, sizeof ps);
        memset(&count, 0, sizeof count);
        ps.p = ps.start = text; ps.end = text + length; ps.line = 1; ps.name = name;
        ps.err = err; ps.errn = sizeof err; ps.cap = &count; ps.material = -1; ps.info = &info_tmp;
        e = parse_all(&ps);
        lights = ps.lights;
    }
    while (!e) {
        int n = lights > 0 ? lights : 1;
        I = spd ? sqrtf((float)n) / (2.0f * (float)n) : 1.0f / sqrtf((float)n);
        memset(&ps, 0, sizeof ps);
        memset(&info_tmp, 0, sizeof info_tmp);
        ps.p = ps.start = text; ps.end = text + length; ps.line = 1; ps.name = name;
        ps.err = err; ps.errn = sizeof err; ps.s = s; ps.spd = spd; ps.material = -1;
        ps.cam = &cam_tmp; ps.info = &info_tmp;
        ps.images = images; ps.n_images = n_images;
        ps.uncoloured = v3(I, I, I);
        e = src ? parse_pieces(&ps, src) : parse_all(&ps);
        src = NULL;
        if (e || ps.lights == lights) break;
        /* The caller's count (rt_load_nff_counted) was not the text's: the
         * intensities are wrong, so the text is read again with the count
         * this reading found. */
        lights = ps.lights;
        if ((e = rt_scene_rollback(s)) || (e = rt_scene_savepoint(s))) break;
    }
    if (!e) e = rt_scene_set_ambient(s, spd ? v3(I, I, I) : v3(0.1f, 0.1f, 0.1f));
    if (e) {
        rt_scene_rollback(s);
        rt_scene_set_error(s, e, err);
        if (info) { info_tmp.objects = 0; *info = info_tmp; }
        return e;
    }
    info_tmp.lights = ps.lights;
    info_tmp.objects = ps.objects;
    info_tmp.skipped = ps.skipped;
    info_tmp.skipped_polygons = ps.skipped_p;
    info_tmp.skipped_line = ps.skipped_line;
    info_tmp.entities = ps.entities;
    if (cam && info_tmp.has_view) *cam = cam_tmp;
    if (info) *info = info_tmp;
    return RT_OK;
}

rt_status rt_load_nff_images(rt_scene *s, const char *text, size_t length, const char *name, int32_t spd,
                             rt_camera *cam, rt_nff_info *info, const rt_nff_image *images, int32_t n_images)
{
    return load(s, text, length, name, spd, cam, info, images, n_images, -1, NULL);
}

rt_status rt_load_nff_counted(rt_scene *s, const char *text, size_t length, const char *name, int32_t spd,
                              rt_camera *cam, rt_nff_info *info, const rt_nff_image *images, int32_t n_images,
                              const rt_capacity *counted)
{
    if (rt_scene_counts(s, NULL, NULL)) return RT_ERR_INVALID_ARG;
    if (!counted) return rt_scene_set_error(s, RT_ERR_INVALID_ARG, "rt_load_nff_counted: NULL counted capacity");
    return load(s, text, length, name, spd, cam, info, images, n_images,
                counted->lights > 0x7fffffffu ? 0x7fffffff : (int32_t)counted->lights, NULL);
}

rt_status rt_load_nff_pieces(rt_scene *s, const char *text, size_t length, const char *name, int32_t spd,
                             rt_camera *cam, rt_nff_info *info, const rt_nff_image *images, int32_t n_images,
                             const rt_capacity *counted, int32_t n_pieces, rt_nff_piece_fn get, void *ud)
{
    piece_source src;
    if (rt_scene_counts(s, NULL, NULL)) return RT_ERR_INVALID_ARG;
    if (!counted || n_pieces < 0 || (n_pieces > 0 && !get))
        return rt_scene_set_error(s, RT_ERR_INVALID_ARG, "rt_load_nff_pieces: NULL counted capacity or piece source");
    src.n = n_pieces;
    src.get = get;
    src.ud = ud;
    return load(s, text, length, name, spd, cam, info, images, n_images,
                counted->lights > 0x7fffffffu ? 0x7fffffff : (int32_t)counted->lights, &src);
}
