/* fuzz_api.c -- libFuzzer target for the public scene API: the input is a
 * byte program.  The first bytes pick a tiny capacity and a misalignment
 * of the block (so capacity-full paths and the library's own alignment are
 * exercised); then each opcode byte is one call (add material, sphere,
 * plane, triangle, polygon, cone, lights, background, ambient, commit,
 * render a tile, intersect, occlude, pick, camera ray, mesh, instance,
 * group ...) with its arguments read from the stream.  The mesh,
 * instance and group capacities are derived from the others (the input's
 * header is that of the seeds, which predate them).
 *
 * Beyond sanitizer findings it aborts on broken promises of whitted.h:
 *   - a failing call must leave the block byte-for-byte as it was (except
 *     the last-error text);
 *   - ids are handed out in order (objects over all kinds, materials,
 *     lights), adds after commit return RT_ERR_COMMITTED;
 *   - a hit lies inside (tmin, tmax) with valid ids and a unit normal, and
 *     rt_occluded agrees with rt_intersect on the same interval; a mesh
 *     hit names a mesh in rt_hit.mesh, any other hit -1;
 *   - image sizes over the limits are refused before any pixel is written. */
#include <math.h>
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

typedef struct { const uint8_t *p; size_t n; } reader;

static uint8_t u8(reader *r)
{
    if (!r->n) return 0;
    r->n--;
    return *r->p++;
}

static int32_t i32(reader *r)
{
    uint32_t v = (uint32_t)u8(r) | (uint32_t)u8(r) << 8 | (uint32_t)u8(r) << 16 | (uint32_t)u8(r) << 24;
    int32_t out;
    memcpy(&out, &v, sizeof out);
    return out;
}

/* Mostly small grid values (where geometry meets), some specials that
 * must be refused or survived, some raw bit patterns. */
static float fl(reader *r)
{
    static const float special[16] = {0.0f, 1.0f, -1.0f, 0.5f, 2.0f, 10.0f, -10.0f, 1e-30f,
                                      1e30f, 3.4e38f, -3.4e38f, 1e-45f, 0.0f, 0.0f, 0.0f, 100.0f};
    uint8_t k = u8(r);
    if (k < 64) {
        if ((k & 15) == 12) return NAN;
        if ((k & 15) == 13) return INFINITY;
        if ((k & 15) == 14) return -INFINITY;
        return special[k & 15];
    }
    if (k < 240) return (float)((int)u8(r) - 128) / 16.0f;
    {
        uint32_t v = (uint32_t)i32(r);
        float f;
        memcpy(&f, &v, sizeof f);
        return f;
    }
}

static rt_vec3 vec(reader *r)
{
    rt_vec3 v;
    v.x = fl(r); v.y = fl(r); v.z = fl(r);
    return v;
}

/* Small ids around the valid range, negative ones included. */
static int32_t small_id(reader *r) { return (int32_t)(u8(r) % 10) - 2; }

typedef struct {
    unsigned char *block;
    size_t bytes;
    rt_scene *s;
    unsigned char *snap;
    int32_t next_object, next_material, next_light;
    int committed;
    rt_camera cam;
    unsigned char is_mesh[256];     /* object id -> 1: a mesh (ids < 256) */
} world;

static void snapshot(world *w) { memcpy(w->snap, w->block, w->bytes); }

/* After a failing call: everything but the 256-byte error text is as the
 * snapshot had it. */
static void unchanged(const world *w, const char *what)
{
    size_t off = (size_t)((const unsigned char *)rt_scene_last_error(w->s) - w->block);
    if (off + 256 > w->bytes) fuzz_bug("last error outside the block", what);
    if (memcmp(w->snap, w->block, off) || memcmp(w->snap + off + 256, w->block + off + 256, w->bytes - off - 256))
        fuzz_bug("failed call changed the scene", what);
}

/* Common bookkeeping of an object add. */
static void object_result(world *w, int32_t r, const char *what)
{
    fuzz_status_ok(r < 0 ? r : 0, what);
    if (r < 0) {
        unchanged(w, what);
        if (w->committed && r != RT_ERR_COMMITTED) fuzz_bug("add after commit not RT_ERR_COMMITTED", what);
        return;
    }
    if (w->committed) fuzz_bug("add after commit succeeded", what);
    if (r != w->next_object) fuzz_bug("object ids out of order", what);
    w->next_object++;
}

static void settings_from(reader *r, rt_settings *st)
{
    uint8_t k = u8(r);
    rt_settings_default(st);
    /* Mostly cheap valid settings; bit 7 lets out-of-range values through
     * (they must be refused before any work). */
    st->max_depth = k & 128 ? (int32_t)(u8(r) % 80) - 4 : (int32_t)(u8(r) % 5);
    st->aa = (int32_t)(u8(r) % 4);
    st->spp = k & 128 ? (int32_t)(u8(r) % 70) - 2 : 1 + (int32_t)(u8(r) % 3);
    st->filter = (int32_t)(u8(r) % 3);
    st->light_samples = k & 128 ? (int32_t)(u8(r) % 70) - 2 : 1 + (int32_t)(u8(r) % 3);
    st->light_sampling = (int32_t)(u8(r) % 4);
    st->fresnel = (int32_t)(u8(r) % 3);
    st->epsilon_mode = (int32_t)(u8(r) % 4);
    if (k & 1) st->epsilon = fl(r);
    st->shadows = u8(r) & 1;
    st->debug = (int32_t)(u8(r) % 8);
    st->spd = (k >> 1) & 1;
    if (k & 4) st->cutoff = fl(r);
    st->seed = (uint32_t)i32(r);
    if (!(k & 128)) {
        /* The fuzzer must not spend itself on 64^2 samples per pixel. */
        if (st->aa > RT_AA_JITTER) st->aa = RT_AA_JITTER;
        if (st->filter > RT_FILTER_TENT) st->filter = RT_FILTER_TENT;
    }
}

static void check_hit(const world *w, const rt_hit *h, float tmin, float tmax, const char *what)
{
    rt_capacity used = {0};
    float nl;
    rt_scene_counts(w->s, &used, NULL);
    if (!(h->t > tmin && h->t < tmax)) fuzz_bug("hit outside (tmin, tmax)", what);
    if (h->object < 0 || h->object >= w->next_object) fuzz_bug("hit object id out of range", what);
    if (h->material < 0 || (uint32_t)h->material >= used.materials) fuzz_bug("hit material out of range", what);
    if (h->kind < 0 || h->kind >= RT_KIND_COUNT) fuzz_bug("hit kind out of range", what);
    if (h->kind == RT_KIND_MESH ? h->mesh < 0 || h->mesh >= w->next_object || (h->mesh < 256 && !w->is_mesh[h->mesh])
                                : h->mesh != -1)
        fuzz_bug("hit mesh id wrong for its kind", what);
    nl = (float)sqrt((double)h->normal.x * h->normal.x + (double)h->normal.y * h->normal.y +
                     (double)h->normal.z * h->normal.z);
    if (nl == nl && fabsf(nl - 1.0f) > 1e-3f && isfinite(h->point.x)) {
        char d[200];
        snprintf(d, sizeof d, "%s: kind %d t %g normal %g %g %g point %g %g %g", what, (int)h->kind, (double)h->t,
                 (double)h->normal.x, (double)h->normal.y, (double)h->normal.z, (double)h->point.x,
                 (double)h->point.y, (double)h->point.z);
        fuzz_bug("hit normal not unit", d);
    }
}

static void op_query(world *w, reader *r)
{
    rt_ray ray;
    rt_hit h;
    float tmin, tmax;
    rt_status a, b;
    ray.origin = vec(r); ray.dir = vec(r);
    tmin = u8(r) & 1 ? fl(r) : 0.0f;
    tmax = u8(r) & 1 ? fl(r) : INFINITY;
    a = rt_intersect(w->s, &ray, tmin, tmax, &h);
    b = rt_occluded(w->s, &ray, tmin, tmax);
    fuzz_status_ok(a, "rt_intersect");
    fuzz_status_ok(b, "rt_occluded");
    if (!w->committed && a != RT_ERR_NOT_COMMITTED) fuzz_bug("query before commit", "rt_intersect");
    if (a == RT_HIT) check_hit(w, &h, tmin, tmax, "rt_intersect");
    if (a == RT_MISS && h.object != -1) fuzz_bug("miss with an object", "rt_intersect");
    if ((a == RT_HIT) != (b == RT_HIT)) fuzz_bug("rt_occluded disagrees with rt_intersect", NULL);
}

static void op_many(world *w, reader *r)
{
    rt_ray rays[4];
    rt_hit hits[4];
    int32_t n = (int32_t)(u8(r) % 6) - 1, i;
    rt_status e;
    for (i = 0; i < 4; i++) { rays[i].origin = vec(r); rays[i].dir = vec(r); }
    e = rt_intersect_many(w->s, rays, n > 4 ? 4 : n, 0.0f, INFINITY, hits);
    fuzz_status_ok(e, "rt_intersect_many");
    if (n < 0 && e != RT_ERR_INVALID_ARG) fuzz_bug("negative ray count accepted", NULL);
    if (e == RT_OK)
        for (i = 0; i < (n > 4 ? 4 : n); i++)
            if (hits[i].object != -1) check_hit(w, &hits[i], 0.0f, INFINITY, "rt_intersect_many");
}

static void op_render(world *w, reader *r)
{
    rt_settings st;
    rt_camera cam = w->cam;
    int wd = 1 + u8(r) % FUZZ_SIDE, ht = 1 + u8(r) % FUZZ_SIDE;
    uint8_t how = u8(r);
    settings_from(r, &st);
    if (how & 1) { cam.from = vec(r); cam.at = vec(r); cam.up = vec(r); cam.fov = fl(r); cam.hither = fl(r); }
    if (how & 2) {
        /* One tile of a wd x ht image: bounds from the stream, some outside. */
        float pix[FUZZ_SIDE * FUZZ_SIDE * 3];
        rt_image img;
        rt_stats stats;
        int32_t x0 = (int32_t)(u8(r) % 12) - 2, y0 = (int32_t)(u8(r) % 12) - 2;
        int32_t x1 = (int32_t)(u8(r) % 12) - 2, y1 = (int32_t)(u8(r) % 12) - 2;
        rt_status e;
        int i;
        img.width = wd; img.height = ht; img.pixels = pix;
        for (i = 0; i < FUZZ_SIDE * FUZZ_SIDE * 3; i++) pix[i] = -12345.0f;
        e = rt_render_tile(w->s, &cam, &st, &img, x0, y0, x1, y1, &stats);
        fuzz_status_ok(e, "rt_render_tile");
        if (e == RT_OK && (x0 < 0 || y0 < 0 || x1 > wd || y1 > ht || x0 > x1 || y0 > y1))
            fuzz_bug("tile outside the image accepted", NULL);
        for (i = 0; i < wd * ht; i++) {
            int x = i % wd, y = i / wd;
            int inside = e == RT_OK && x >= x0 && x < x1 && y >= y0 && y < y1;
            if ((pix[3 * i] == -12345.0f) == inside) fuzz_bug("tile wrote outside itself or missed a pixel", NULL);
        }
        for (i = wd * ht * 3; i < FUZZ_SIDE * FUZZ_SIDE * 3; i++)
            if (pix[i] != -12345.0f) fuzz_bug("render wrote past the image", NULL);
    } else {
        fuzz_render(w->s, &cam, &st, wd, ht);
    }
}

/* Image sizes near and over the limits: refused, and nothing written. */
static void op_size(world *w, reader *r)
{
    float pix[3] = {-1.0f, -1.0f, -1.0f};
    rt_image img;
    rt_settings st;
    rt_status e;
    uint64_t px;
    rt_settings_default(&st);
    img.width = i32(r); img.height = i32(r); img.pixels = pix;
    px = (uint64_t)(img.width > 0 ? img.width : 0) * (uint64_t)(img.height > 0 ? img.height : 0);
    if (img.width == 1 && img.height == 1) return;
    e = rt_render_check(w->s, &w->cam, &st, &img, NULL, 0);
    fuzz_status_ok(e, "rt_render_check");
    if (img.width <= 0 || img.height <= 0 || img.width > 65536 || img.height > 65536 || px > (1u << 28)) {
        if (e == RT_OK) fuzz_bug("image size over the limits accepted", NULL);
        if (rt_render(w->s, &w->cam, &st, &img, NULL) == RT_OK) fuzz_bug("rt_render accepted a bad size", NULL);
        if (pix[0] != -1.0f || pix[1] != -1.0f || pix[2] != -1.0f) fuzz_bug("refused render wrote pixels", NULL);
    }
}

/* Object ids around the ones handed out, negative ones included. */
static int32_t object_id(const world *w, reader *r) { return (int32_t)(u8(r) % (uint32_t)(w->next_object + 3)) - 1; }

/* Meshes (some indices out of range, some triangles degenerate),
 * instances of anything (a mesh, a group, an instance, a sphere, nothing)
 * under maps with the float specials, groups of any ids. */
static void op_instancing(world *w, reader *r, int op)
{
    int32_t res, i;
    snapshot(w);
    if (op == 20) {
        float pos[3 * 6], nrm[3 * 6];
        uint32_t ix[3 * 4], nv = u8(r) % 7, nt = u8(r) % 5, deg = 12345;
        uint8_t k = u8(r);
        int32_t mats[4];
        for (i = 0; i < (int32_t)(3 * nv); i++) { pos[i] = fl(r); nrm[i] = k & 1 ? fl(r) : 1.0f; }
        for (i = 0; i < (int32_t)(3 * nt); i++) ix[i] = u8(r) % (nv + 2);
        for (i = 0; i < 4; i++) mats[i] = small_id(r);
        res = rt_scene_add_mesh(w->s, nv ? pos : NULL, nv, k & 2 ? nrm : NULL, NULL, nt ? ix : NULL, nt, small_id(r),
                                k & 4 ? mats : NULL, &deg);
        object_result(w, res, "mesh");
        if (res < 0 && deg != 12345) fuzz_bug("failed mesh add wrote *degenerate", NULL);
        if (res >= 0 && deg > nt) fuzz_bug("more degenerate triangles than triangles", NULL);
        if (res >= 0 && res < 256) w->is_mesh[res] = 1;
    } else if (op == 21) {
        float xf[12];
        int32_t target = object_id(w, r), mat = u8(r) & 1 ? small_id(r) : -1;
        uint8_t k = u8(r);
        for (i = 0; i < 12; i++) xf[i] = k & 1 ? fl(r) : (i % 5 == 0 ? 1.0f : 0.0f);
        if (k & 2) xf[3] = fl(r);
        res = rt_scene_add_instance(w->s, target, k & 4 ? NULL : xf, mat);
        object_result(w, res, "instance");
    } else {
        int32_t ids[4], n = (int32_t)(u8(r) % 5);
        for (i = 0; i < 4; i++) ids[i] = object_id(w, r);
        res = rt_scene_add_group(w->s, u8(r) & 1 ? NULL : ids, (uint32_t)n);
        object_result(w, res, "group");
        if (res >= 0)
            for (i = 0; i < n; i++)
                if (ids[i] < 0 || ids[i] >= 256 || !w->is_mesh[ids[i]]) fuzz_bug("a group took a member that is not a mesh", NULL);
    }
}

static void op_add(world *w, reader *r, int op)
{
    int32_t res;
    rt_vec3 v[12], nrm[3];
    int32_t n, i;
    snapshot(w);
    switch (op) {
    case 0: {
        rt_material m;
        rt_material_default(&m);
        if (u8(r) & 1) {
            m.ambient = vec(r); m.diffuse = vec(r); m.specular = vec(r); m.shininess = fl(r);
            m.reflective = vec(r); m.transmissive = vec(r); m.ior = fl(r); m.absorption = vec(r);
            m.flags = u8(r) % 4;
        }
        res = rt_scene_add_material(w->s, &m);
        fuzz_status_ok(res < 0 ? res : 0, "material");
        if (res < 0) unchanged(w, "material");
        else if (res != w->next_material++) fuzz_bug("material ids out of order", NULL);
        return;
    }
    case 1: {
        rt_vec3 c = vec(r);
        float rad = fl(r);
        int32_t m = small_id(r);
        res = rt_scene_add_sphere(w->s, c, rad, m, u8(r) & 1);
        object_result(w, res, "sphere");
        return;
    }
    case 2: {
        rt_vec3 p = vec(r), nn = vec(r);
        res = rt_scene_add_plane(w->s, p, nn, small_id(r));
        object_result(w, res, "plane");
        return;
    }
    case 3: {
        uint8_t k = u8(r);
        for (i = 0; i < 3; i++) v[i] = vec(r);
        if (k & 1)
            for (i = 0; i < 3; i++) nrm[i] = vec(r);
        res = rt_scene_add_triangle(w->s, v, k & 1 ? nrm : NULL, small_id(r));
        object_result(w, res, "triangle");
        return;
    }
    case 4:
        n = (int32_t)(u8(r) % 13);
        for (i = 0; i < n; i++) v[i] = vec(r);
        res = rt_scene_add_polygon(w->s, n ? v : NULL, n, small_id(r));
        object_result(w, res, "polygon");
        return;
    case 5: {
        rt_vec3 b = vec(r), a;
        float r0 = fl(r), r1;
        a = vec(r);
        r1 = fl(r);
        res = rt_scene_add_cone(w->s, b, r0, a, r1, small_id(r), u8(r) & 1);
        object_result(w, res, "cone");
        return;
    }
    default: {
        rt_light l;
        memset(&l, 0, sizeof l);
        if (op == 6) {
            rt_vec3 p = vec(r), c = vec(r);
            res = rt_scene_add_point_light(w->s, p, c, (int32_t)(u8(r) % 4) - 1);
        } else if (op == 7) {
            rt_vec3 d = vec(r), c = vec(r);
            res = rt_scene_add_directional_light(w->s, d, c);
        } else {
            l.kind = (int32_t)(u8(r) % 6) - 1;
            l.color = vec(r); l.position = vec(r); l.direction = vec(r); l.u = vec(r); l.v = vec(r);
            l.radius = fl(r);
            l.falloff = (int32_t)(u8(r) % 4) - 1;
            l.samples = (int32_t)(u8(r) % 8) - 1;
            if (l.samples == 6) l.samples = 65;
            res = rt_scene_add_light(w->s, &l);
        }
        fuzz_status_ok(res < 0 ? res : 0, "light");
        if (res < 0) unchanged(w, "light");
        else if (res != w->next_light++) fuzz_bug("light ids out of order", NULL);
        return;
    }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader r;
    world w;
    rt_capacity cap = {0};
    unsigned char *mem;
    size_t off;
    int steps = 0;
    r.p = data; r.n = size;
    memset(&w, 0, sizeof w);
    memset(&cap, 0, sizeof cap);
    cap.materials = u8(&r) % 8; cap.spheres = u8(&r) % 8; cap.planes = u8(&r) % 4;
    cap.triangles = u8(&r) % 16; cap.normals = u8(&r) % 8; cap.polygons = u8(&r) % 4;
    cap.polygon_vertices = u8(&r) % 32; cap.cones = u8(&r) % 8; cap.lights = u8(&r) % 6;
    off = u8(&r) % 32;
    /* Derived, so the seeds' header stays what it was. */
    cap.meshes = cap.cones / 2 + (cap.lights & 1);
    cap.mesh_vertices = cap.mesh_triangles = 6 * cap.meshes + cap.triangles;
    cap.mesh_normals = cap.mesh_vertices / 2;
    cap.mesh_materials = cap.mesh_triangles / 2;
    cap.instances = cap.spheres / 2;
    cap.groups = cap.planes / 2 + (cap.polygons & 1);
    cap.group_members = cap.normals;
    w.bytes = rt_scene_bytes(&cap);
    if (w.bytes == 0) fuzz_bug("rt_scene_bytes is 0 for a tiny capacity", NULL);
    /* The block ends exactly where the caller said: ASan sees any write past it. */
    mem = malloc(off + w.bytes);
    w.snap = malloc(w.bytes);
    if (!mem || !w.snap) { free(mem); free(w.snap); return 0; }
    w.block = mem + off;
    if (rt_scene_init(w.block, w.bytes - (u8(&r) == 255), &cap, &w.s) != RT_OK) {
        if (w.s) fuzz_bug("failed init left a handle", NULL);
        free(mem); free(w.snap);
        return 0;
    }
    w.cam.from.z = 6; w.cam.from.y = 1; w.cam.up.y = 1; w.cam.fov = 50;
    while (r.n > 0 && steps++ < 64) {
        int op = u8(&r) % 23;
        switch (op) {
        case 9: case 10: {
            rt_vec3 c = vec(&r);
            rt_status e;
            snapshot(&w);
            e = op == 9 ? rt_scene_set_background(w.s, c) : rt_scene_set_ambient(w.s, c);
            fuzz_status_ok(e, "background/ambient");
            if (e) unchanged(&w, "background/ambient");
            break;
        }
        case 11: {
            rt_status e = rt_scene_commit(w.s);
            if (e) fuzz_bug("commit failed", rt_scene_last_error(w.s));
            w.committed = 1;
            break;
        }
        case 12: case 13: op_render(&w, &r); break;
        case 14: op_query(&w, &r); break;
        case 15: op_many(&w, &r); break;
        case 16: {
            rt_hit h;
            int32_t pw = (int32_t)(u8(&r) % 10) - 1, ph = (int32_t)(u8(&r) % 10) - 1;
            int32_t px = (int32_t)(u8(&r) % 12) - 2, py = (int32_t)(u8(&r) % 12) - 2;
            rt_status e = rt_pick(w.s, &w.cam, pw, ph, px, py, &h);
            fuzz_status_ok(e, "rt_pick");
            if (e >= 0 && (px < 0 || py < 0 || px >= pw || py >= ph)) fuzz_bug("pick outside the image", NULL);
            if (e == RT_HIT) check_hit(&w, &h, 0.0f, INFINITY, "rt_pick");
            break;
        }
        case 17: {
            rt_ray ray;
            float tmin = -1;
            rt_camera cam = {0};
            rt_status e;
            cam.from = vec(&r); cam.at = vec(&r); cam.up = vec(&r); cam.fov = fl(&r); cam.hither = fl(&r);
            {
                int32_t cw = (int32_t)(u8(&r) % 10) - 1, ch = (int32_t)(u8(&r) % 10) - 1;
                float px = fl(&r), py = fl(&r);
                e = rt_camera_ray(&cam, cw, ch, px, py, &ray, &tmin);
                fuzz_status_ok(e, "rt_camera_ray");
                /* Image points far outside the image may overflow; near it
                 * the ray must be usable. */
                if (e == RT_OK && fabsf(px) < 1e4f && fabsf(py) < 1e4f && !(tmin >= 0)) {
                    char d[300];
                    snprintf(d, sizeof d, "from %g %g %g at %g %g %g up %g %g %g fov %g hither %g, %dx%d at %g %g: tmin %g dir %g %g %g",
                             (double)cam.from.x, (double)cam.from.y, (double)cam.from.z, (double)cam.at.x,
                             (double)cam.at.y, (double)cam.at.z, (double)cam.up.x, (double)cam.up.y, (double)cam.up.z,
                             (double)cam.fov, (double)cam.hither, (int)cw, (int)ch, (double)px, (double)py,
                             (double)tmin, (double)ray.dir.x, (double)ray.dir.y, (double)ray.dir.z);
                    fuzz_bug("camera ray tmin negative or NaN", d);
                }
            }
            break;
        }
        case 18: op_size(&w, &r); break;
        case 20: case 21: case 22: op_instancing(&w, &r, op); break;
        case 19: {
            rt_status e;
            snapshot(&w);
            e = rt_load_builtin(w.s, u8(&r) & 1 ? "default" : "nope", NULL);
            fuzz_status_ok(e, "rt_load_builtin");
            if (e == RT_ERR_NOT_FOUND || e == RT_ERR_INVALID_ARG || e == RT_ERR_COMMITTED) {
                unchanged(&w, "rt_load_builtin");
                break;
            }
            /* Loaded, or a partial load undone by counts only (its
             * objects' bytes stay in the unused tail): either way the block
             * is no longer what we track, so stop here. */
            goto done;
        }
        default: op_add(&w, &r, op); break;
        }
    }
done:
    free(mem);
    free(w.snap);
    return 0;
}
