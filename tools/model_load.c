/* model_load.c -- model files (OBJ + MTL, PLY, STL, glTF 2.0) for the
 * tools, read by Assimp's C API and handed to the core through its public
 * API only.  Reading (wt_model_read) and adding to a scene (wt_model_add)
 * are apart so that a caller sizes its own block in between (the CLI
 * mallocs one, Python hands over a ctypes buffer).  The material mapping
 * and the defaults for files without camera or light are in
 * docs/formats.md.  Built without Assimp (no pkg-config assimp), every
 * reader reports that and nothing else changes. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "whitted_tools.h"

#ifdef WT_HAVE_ASSIMP
#include <assimp/cimport.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/GltfMaterial.h>
#include <assimp/ObjMaterial.h>
#endif

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

static rt_vec3 rgb(float r, float g, float b) { rt_vec3 v; v.x = r; v.y = g; v.z = b; return v; }
/* Read by the Assimp import and the one-triangle-a-call fallback only. */
#if defined(WT_HAVE_ASSIMP) || !defined(RT_MESH_BYTES_PER_TRIANGLE)
static rt_vec3 v3(const float *p) { return rgb(p[0], p[1], p[2]); }
#endif


int32_t wt_model_format(const char *path)
{
    static const struct { const char *ext; int32_t format; } exts[] = {
        {"obj", WT_MODEL_OBJ}, {"ply", WT_MODEL_PLY}, {"stl", WT_MODEL_STL},
        {"gltf", WT_MODEL_GLTF}, {"glb", WT_MODEL_GLTF}};
    const char *dot = strrchr(base_name(path), '.');
    char ext[8];
    size_t i;
    if (!dot || strlen(dot + 1) >= sizeof ext) return WT_MODEL_NONE;
    for (i = 0; dot[1 + i]; i++) ext[i] = (char)tolower((unsigned char)dot[1 + i]);
    ext[i] = 0;
    for (i = 0; i < sizeof exts / sizeof exts[0]; i++)
        if (!strcmp(ext, exts[i].ext)) return exts[i].format;
    return WT_MODEL_NONE;
}

int wt_model_have_assimp(void)
{
#ifdef WT_HAVE_ASSIMP
    return 1;
#else
    return 0;
#endif
}

void wt_model_free(wt_model *m)
{
    int32_t i;
    if (!m) return;
    for (i = 0; i < m->mesh_count; i++) {
        free(m->meshes[i].positions);
        free(m->meshes[i].normals);
        free(m->meshes[i].uvs);
        free(m->meshes[i].indices);
    }
    free(m->meshes);
    free(m->instances);
    for (i = 0; i < m->group_count; i++) free(m->groups[i].members);
    free(m->groups);
    free(m->materials);
    free(m->lights);
    for (i = 0; i < m->image_count; i++) free(m->images[i].bytes);
    free(m->images);
    memset(m, 0, sizeof *m);
}

#ifdef WT_HAVE_ASSIMP

/* ---------------------------------------------------------- materials */

static void note(wt_model *m, const char *fmt, ...)
{
    size_t used = strlen(m->notes);
    va_list ap;
    if (used + 2 >= sizeof m->notes) return;
    if (used) m->notes[used++] = '\n';
    va_start(ap, fmt);
    vsnprintf(m->notes + used, sizeof m->notes - used, fmt, ap);
    va_end(ap);
}


static float clamp01(float x) { return x < 0 ? 0 : x > 1 ? 1 : x; }
static rt_vec3 scale3(rt_vec3 a, float k) { return rgb(a.x * k, a.y * k, a.z * k); }

static int get_color(const struct aiMaterial *am, const char *key, unsigned type, unsigned idx, rt_vec3 *out)
{
    struct aiColor4D c;
    if (aiGetMaterialColor(am, key, type, idx, &c) != aiReturn_SUCCESS) return 0;
    *out = rgb(clamp01(c.r), clamp01(c.g), clamp01(c.b));
    return 1;
}

static int get_float(const struct aiMaterial *am, const char *key, unsigned type, unsigned idx, float *out)
{
    ai_real v;
    if (aiGetMaterialFloatArray(am, key, type, idx, &v, NULL) != aiReturn_SUCCESS || !isfinite(v)) return 0;
    *out = (float)v;
    return 1;
}

static void get_texture(const struct aiMaterial *am, enum aiTextureType type, char *out, size_t n)
{
    struct aiString p;
    if (aiGetMaterialTextureCount(am, type) > 0 &&
        aiGetMaterialTexture(am, type, 0, &p, NULL, NULL, NULL, NULL, NULL, NULL) == aiReturn_SUCCESS)
        snprintf(out, n, "%s", p.data);
}

/* MTL (Wavefront): Kd, Ks, Ns as they are; ambient = Kd (Ka ignored:
 * exporters write 0, 1 or Kd); illum picks mirror and glass terms; d < 1
 * lets light through.  See docs/formats.md for the table. */
static void map_mtl(const struct aiMaterial *am, rt_material *r)
{
    rt_vec3 kd = r->diffuse, ks = rgb(0, 0, 0), tf = rgb(1, 1, 1);
    float ns = 0, d = 1, ni = 1;
    int illum = 2;
    get_color(am, AI_MATKEY_COLOR_DIFFUSE, &kd);
    get_color(am, AI_MATKEY_COLOR_SPECULAR, &ks);
    get_color(am, AI_MATKEY_COLOR_TRANSPARENT, &tf);
    get_float(am, AI_MATKEY_SHININESS, &ns);
    get_float(am, AI_MATKEY_OPACITY, &d);
    get_float(am, AI_MATKEY_REFRACTI, &ni);
    aiGetMaterialIntegerArray(am, AI_MATKEY_OBJ_ILLUM, &illum, NULL);
    d = clamp01(d);
    if (!(ni > 0)) ni = 1;
    r->diffuse = scale3(kd, d);
    r->ambient = r->diffuse;
    r->specular = (illum == 0 || illum == 1) ? rgb(0, 0, 0) : ks;
    r->shininess = ns > 1 ? ns : 1;
    /* illum 3 and up ray-trace reflections, weighted by Ks (MTL spec). */
    if (illum >= 3 && illum != 10) r->reflective = ks;
    if (illum == 4 || illum == 6 || illum == 7 || illum == 9) {
        /* Glass: Tf is the transmission filter (default white); d scales
         * what is left opaque. */
        float t = illum == 4 || illum == 9 ? 1 - d : 1;
        r->transmissive = rgb(tf.x * t, tf.y * t, tf.z * t);
        r->ior = ni;
        if (illum == 7) r->flags |= RT_MAT_FRESNEL;
        if (illum == 6 || illum == 7) r->diffuse = r->ambient = scale3(kd, 0);
    } else if (d < 1) {
        /* Dissolve without refraction: see-through, no bending. */
        r->transmissive = rgb(1 - d, 1 - d, 1 - d);
        r->ior = 1;
    }
}

/* glTF 2.0 metallic-roughness: the factors, turned into our material by
 * wt_pbr_material (tools/model_pbr.c, docs/formats.md), and kept for the
 * texture hand-over, which evaluates the same formula per texel where a
 * metallicRoughnessTexture is given. */
static void map_pbr(const struct aiMaterial *am, wt_model_material *out)
{
    struct aiColor4D bc;
    struct aiString mode;
    wt_pbr *p = &out->pbr_factors;
    p->base = rgb(1, 1, 1);
    p->alpha = 1; p->metallic = 1; p->roughness = 1; p->transmission = 0; p->ior = 1.5f;
    if (aiGetMaterialColor(am, AI_MATKEY_BASE_COLOR, &bc) == aiReturn_SUCCESS) {
        p->base = rgb(clamp01(bc.r), clamp01(bc.g), clamp01(bc.b));
        p->alpha = clamp01(bc.a);
    }
    get_float(am, AI_MATKEY_METALLIC_FACTOR, &p->metallic);
    get_float(am, AI_MATKEY_ROUGHNESS_FACTOR, &p->roughness);
    get_float(am, AI_MATKEY_TRANSMISSION_FACTOR, &p->transmission);
    get_float(am, AI_MATKEY_REFRACTI, &p->ior);
    if (aiGetMaterialString(am, AI_MATKEY_GLTF_ALPHAMODE, &mode) != aiReturn_SUCCESS || strcmp(mode.data, "BLEND"))
        p->alpha = 1;
    out->pbr = 1;
    wt_pbr_material(p, &out->material);
}

/* The one place a file's material becomes ours (textures: the paths are
 * kept for the texture support to pick up; see wt_model_material). */
static void map_material(const struct aiMaterial *am, int32_t format, int mtl_ok, wt_model_material *out)
{
    struct aiString name;
    float probe;
    memset(out, 0, sizeof *out);
    rt_material_default(&out->material);
    if (aiGetMaterialString(am, AI_MATKEY_NAME, &name) == aiReturn_SUCCESS)
        snprintf(out->name, sizeof out->name, "%.*s", (int)sizeof out->name - 1, name.data);
    /* PLY and STL carry no materials (Assimp invents a white one); an OBJ
     * whose MTL is missing gets the default (and a warning). */
    if (format == WT_MODEL_PLY || format == WT_MODEL_STL || !mtl_ok) return;
    if (format == WT_MODEL_GLTF || get_float(am, AI_MATKEY_METALLIC_FACTOR, &probe)) map_pbr(am, out);
    else map_mtl(am, &out->material);
    get_texture(am, format == WT_MODEL_GLTF ? aiTextureType_BASE_COLOR : aiTextureType_DIFFUSE, out->map_kd,
                sizeof out->map_kd);
    if (!out->map_kd[0]) get_texture(am, aiTextureType_DIFFUSE, out->map_kd, sizeof out->map_kd);
    get_texture(am, aiTextureType_HEIGHT, out->map_bump, sizeof out->map_bump);
    get_texture(am, aiTextureType_NORMALS, out->map_normal, sizeof out->map_normal);
    if (out->pbr) {
        /* Assimp 5 gives glTF's metallicRoughnessTexture as UNKNOWN 0
         * (and, from 5.1, also as METALNESS). */
        get_texture(am, aiTextureType_UNKNOWN, out->map_mr, sizeof out->map_mr);
        if (!out->map_mr[0]) get_texture(am, aiTextureType_METALNESS, out->map_mr, sizeof out->map_mr);
    } else get_texture(am, aiTextureType_SPECULAR, out->map_ks, sizeof out->map_ks);
}


/* ---------------------------------------------------------- geometry */

typedef struct { double m[3][4]; } xform;

static xform xform_of(const struct aiMatrix4x4 *a)
{
    xform x;
    x.m[0][0] = a->a1; x.m[0][1] = a->a2; x.m[0][2] = a->a3; x.m[0][3] = a->a4;
    x.m[1][0] = a->b1; x.m[1][1] = a->b2; x.m[1][2] = a->b3; x.m[1][3] = a->b4;
    x.m[2][0] = a->c1; x.m[2][1] = a->c2; x.m[2][2] = a->c3; x.m[2][3] = a->c4;
    return x;
}

static xform xform_mul(const xform *a, const xform *b)
{
    xform r;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++)
            r.m[i][j] = a->m[i][0] * b->m[0][j] + a->m[i][1] * b->m[1][j] + a->m[i][2] * b->m[2][j] +
                        (j == 3 ? a->m[i][3] : 0);
    return r;
}

static int xform_is_identity(const xform *x)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++)
            if (x->m[i][j] != (i == j ? 1.0 : 0.0)) return 0;
    return 1;
}

/* p' = M p (w = 1) or M d (w = 0), rounded once to float. */
static void xform_apply(const xform *x, const float *p, double w, float *out)
{
    int i;
    for (i = 0; i < 3; i++)
        out[i] = (float)(x->m[i][0] * p[0] + x->m[i][1] * p[1] + x->m[i][2] * p[2] + x->m[i][3] * w);
}

/* Normals go through the cofactor matrix (det M times M^-T), with det's
 * sign so a mirroring transform keeps them outwards. */
static xform normal_xform(const xform *x)
{
    const double (*a)[4] = x->m;
    xform c;
    double det;
    int i, j;
    memset(&c, 0, sizeof c);
    c.m[0][0] = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    c.m[0][1] = a[1][2] * a[2][0] - a[1][0] * a[2][2];
    c.m[0][2] = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    c.m[1][0] = a[0][2] * a[2][1] - a[0][1] * a[2][2];
    c.m[1][1] = a[0][0] * a[2][2] - a[0][2] * a[2][0];
    c.m[1][2] = a[0][1] * a[2][0] - a[0][0] * a[2][1];
    c.m[2][0] = a[0][1] * a[1][2] - a[0][2] * a[1][1];
    c.m[2][1] = a[0][2] * a[1][0] - a[0][0] * a[1][2];
    c.m[2][2] = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    det = a[0][0] * c.m[0][0] + a[0][1] * c.m[0][1] + a[0][2] * c.m[0][2];
    if (det < 0)
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) c.m[i][j] = -c.m[i][j];
    return c;
}

typedef struct {
    wt_model *m;
    const struct aiScene *sc;
    int32_t *mat_of;        /* aiScene material -> model material, -1 unseen */
    int mtl_ok;
    int have_bounds;
    char *err;
    size_t n;
    const char *name;
    uint32_t *uses;         /* aiScene mesh -> nodes showing it */
    int32_t *proto;         /* aiScene mesh -> its prototype in m->meshes, -1 none yet */
} reader;

static int grow(void **p, int32_t count, size_t size)
{
    void *q;
    /* Doubling at powers of two; count is the number held before. */
    if (count & (count - 1)) return 0;
    q = realloc(*p, (size_t)(count ? 2 * count : 1) * size);
    if (!q) return -1;
    *p = q;
    return 0;
}

static void bounds_add(wt_model *m, int *have, const float *p)
{
    if (!*have) {
        *have = 1;
        m->lo.x = m->hi.x = p[0]; m->lo.y = m->hi.y = p[1]; m->lo.z = m->hi.z = p[2];
        return;
    }
    m->lo.x = fminf(m->lo.x, p[0]); m->hi.x = fmaxf(m->hi.x, p[0]);
    m->lo.y = fminf(m->lo.y, p[1]); m->hi.y = fmaxf(m->hi.y, p[1]);
    m->lo.z = fminf(m->lo.z, p[2]); m->hi.z = fmaxf(m->hi.z, p[2]);
}

/* Shared vertices stored once: equal bits of position, normal and uv
 * (what an OBJ index or a PLY vertex shares; Assimp's OBJ and STL readers
 * give every triangle corner its own vertex).  A hash table, in place
 * (vertex j <= i is only written from i): Assimp's JoinIdenticalVertices
 * does the same by a spatial sort and took 7.9 of 12.9 s on a 998000-
 * triangle OBJ.  remap[i] is vertex i's new index; 0 or -1 (no memory). */
static int weld(wt_model_mesh *me, uint32_t *remap)
{
    uint32_t n = me->vertices, size = 1, *table, i, count = 0;
    while (size < 2 * n) size *= 2;
    table = malloc((size_t)size * sizeof *table);
    if (!table) return -1;
    memset(table, 0xff, (size_t)size * sizeof *table);
    for (i = 0; i < n; i++) {
        uint32_t h = 2166136261u, j, slot;
        const unsigned char *b;
        size_t k;
        /* FNV-1a over the attribute bytes. */
        for (b = (const unsigned char *)(me->positions + 3 * i), k = 0; k < 12; k++) h = (h ^ b[k]) * 16777619u;
        if (me->normals)
            for (b = (const unsigned char *)(me->normals + 3 * i), k = 0; k < 12; k++) h = (h ^ b[k]) * 16777619u;
        if (me->uvs)
            for (b = (const unsigned char *)(me->uvs + 2 * i), k = 0; k < 8; k++) h = (h ^ b[k]) * 16777619u;
        for (slot = h & (size - 1);; slot = (slot + 1) & (size - 1)) {
            j = table[slot];
            if (j == 0xffffffffu) break;
            if (!memcmp(me->positions + 3 * j, me->positions + 3 * i, 12) &&
                (!me->normals || !memcmp(me->normals + 3 * j, me->normals + 3 * i, 12)) &&
                (!me->uvs || !memcmp(me->uvs + 2 * j, me->uvs + 2 * i, 8)))
                break;
        }
        if (j == 0xffffffffu) {
            j = table[slot] = count++;
            memmove(me->positions + 3 * j, me->positions + 3 * i, 12);
            if (me->normals) memmove(me->normals + 3 * j, me->normals + 3 * i, 12);
            if (me->uvs) memmove(me->uvs + 2 * j, me->uvs + 2 * i, 8);
        }
        remap[i] = j;
    }
    free(table);
    me->vertices = count;
    return 0;
}

/* prototype = 1: x is the identity, the mesh is a prototype and its
 * bounds come with each instance (add_instance). */
static int add_mesh(reader *r, const struct aiMesh *am, const xform *x, int prototype)
{
    wt_model *m = r->m;
    wt_model_mesh mesh;
    uint32_t i, k, t = 0, *remap;
    xform nx = normal_xform(x);
    /* Points and lines are not surfaces (SortByPType split them off). */
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) {
        m->skipped_primitives += am->mNumFaces;
        return 0;
    }
    if (!am->mNumVertices || !am->mNumFaces) return 0;
    memset(&mesh, 0, sizeof mesh);
    mesh.vertices = am->mNumVertices;
    mesh.positions = malloc((size_t)mesh.vertices * 3 * sizeof(float));
    mesh.indices = malloc((size_t)am->mNumFaces * 3 * sizeof(uint32_t));
    /* STL's facet normals are the geometric ones at best (and often wrong
     * in the wild): flat shading is what they mean. */
    if (am->mNormals && m->format != WT_MODEL_STL) mesh.normals = malloc((size_t)mesh.vertices * 3 * sizeof(float));
    if (am->mTextureCoords[0]) mesh.uvs = malloc((size_t)mesh.vertices * 2 * sizeof(float));
    if (!mesh.positions || !mesh.indices || (am->mNormals && m->format != WT_MODEL_STL && !mesh.normals) ||
        (am->mTextureCoords[0] && !mesh.uvs) || grow((void **)&m->meshes, m->mesh_count, sizeof *m->meshes)) {
        free(mesh.positions); free(mesh.indices); free(mesh.normals); free(mesh.uvs);
        snprintf(r->err, r->n, "%s: out of memory", r->name);
        return -1;
    }
    for (i = 0; i < mesh.vertices; i++) {
        float p[3];
        p[0] = am->mVertices[i].x; p[1] = am->mVertices[i].y; p[2] = am->mVertices[i].z;
        xform_apply(x, p, 1, mesh.positions + 3 * i);
        if (!isfinite(mesh.positions[3 * i]) || !isfinite(mesh.positions[3 * i + 1]) || !isfinite(mesh.positions[3 * i + 2])) {
            free(mesh.positions); free(mesh.indices); free(mesh.normals); free(mesh.uvs);
            snprintf(r->err, r->n, "%s: mesh '%s' vertex %u is not finite", r->name, am->mName.data, (unsigned)i);
            return -1;
        }
        if (mesh.normals) {
            p[0] = am->mNormals[i].x; p[1] = am->mNormals[i].y; p[2] = am->mNormals[i].z;
            xform_apply(&nx, p, 0, mesh.normals + 3 * i);
        }
        if (mesh.uvs) {
            mesh.uvs[2 * i] = am->mTextureCoords[0][i].x;
            mesh.uvs[2 * i + 1] = am->mTextureCoords[0][i].y;
        }
    }
    remap = malloc((size_t)am->mNumVertices * sizeof *remap);
    if (!remap || weld(&mesh, remap)) {
        free(remap); free(mesh.positions); free(mesh.indices); free(mesh.normals); free(mesh.uvs);
        snprintf(r->err, r->n, "%s: out of memory", r->name);
        return -1;
    }
    for (i = 0; i < am->mNumFaces; i++) {
        const struct aiFace *f = &am->mFaces[i];
        if (f->mNumIndices != 3) { m->skipped_primitives++; continue; }
        for (k = 0; k < 3; k++) {
            if (f->mIndices[k] >= am->mNumVertices) {
                free(remap); free(mesh.positions); free(mesh.indices); free(mesh.normals); free(mesh.uvs);
                snprintf(r->err, r->n, "%s: mesh '%s' triangle %u uses vertex %u of %u", r->name, am->mName.data,
                         (unsigned)i, (unsigned)f->mIndices[k], (unsigned)am->mNumVertices);
                return -1;
            }
            mesh.indices[3 * t + k] = remap[f->mIndices[k]];
            if (!prototype) bounds_add(m, &r->have_bounds, mesh.positions + 3 * remap[f->mIndices[k]]);
        }
        t++;
        m->triangles++;
    }
    free(remap);
    mesh.triangles = t;
    /* Materials in order of first use, so ids do not depend on what the
     * file defines but never uses. */
    if (r->mat_of[am->mMaterialIndex] < 0) {
        if (grow((void **)&m->materials, m->material_count, sizeof *m->materials)) {
            free(mesh.positions); free(mesh.indices); free(mesh.normals); free(mesh.uvs);
            snprintf(r->err, r->n, "%s: out of memory", r->name);
            return -1;
        }
        map_material(r->sc->mMaterials[am->mMaterialIndex], m->format, r->mtl_ok, &m->materials[m->material_count]);
        r->mat_of[am->mMaterialIndex] = m->material_count++;
    }
    mesh.material = r->mat_of[am->mMaterialIndex];
    mesh.prototype = prototype;
    m->meshes[m->mesh_count++] = mesh;
    return 0;
}

/* How many nodes show each mesh of the file. */
static void count_uses(reader *r, const struct aiNode *n, int depth)
{
    unsigned i;
    if (depth > 1000) return;   /* walk() reports it */
    for (i = 0; i < n->mNumMeshes; i++)
        if (n->mMeshes[i] < r->sc->mNumMeshes) r->uses[n->mMeshes[i]]++;
    for (i = 0; i < n->mNumChildren; i++) count_uses(r, n->mChildren[i], depth + 1);
}

/* Whether x can place a shared mesh as an instance: finite, and its 3 x 3
 * part comfortably invertible in float (else the mesh is baked, as
 * before, and a singular node's triangles are skipped as degenerate). */
static int instance_ok(const xform *x)
{
    const double (*a)[4] = x->m;
    double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                 a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]), big = 0;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++) {
            if (!isfinite(a[i][j]) || !isfinite((float)a[i][j])) return 0;
            if (j < 3 && fabs(a[i][j]) > big) big = fabs(a[i][j]);
        }
    return isfinite(det) && big > 1e-12 && fabs(det) > 1e-12 * big * big * big;
}

/* One more node showing prototypes p[0 .. n-1]: an instance of the one,
 * or of the group of them (found, or made, by the list), and the model's
 * bounds grown by their vertices mapped as add_mesh would have baked
 * them (so the framing camera is the baked model's to the bit). */
static int add_instance(reader *r, const int32_t *p, int32_t n, const xform *x)
{
    wt_model *m = r->m;
    wt_model_instance *in;
    uint32_t t;
    int32_t g = -1, k;
    int i, j;
    if (n > 1) {
        for (g = 0; g < m->group_count; g++)
            if (m->groups[g].count == n && !memcmp(m->groups[g].members, p, (size_t)n * sizeof *p)) break;
        if (g == m->group_count) {
            int32_t *copy = malloc((size_t)n * sizeof *copy);
            if (!copy || grow((void **)&m->groups, m->group_count, sizeof *m->groups)) {
                free(copy);
                snprintf(r->err, r->n, "%s: out of memory", r->name);
                return -1;
            }
            memcpy(copy, p, (size_t)n * sizeof *p);
            m->groups[m->group_count].members = copy;
            m->groups[m->group_count++].count = n;
        }
    }
    if (grow((void **)&m->instances, m->instance_count, sizeof *m->instances)) {
        snprintf(r->err, r->n, "%s: out of memory", r->name);
        return -1;
    }
    in = &m->instances[m->instance_count++];
    in->mesh = p[0];
    in->group = g;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++) in->xf[4 * i + j] = (float)x->m[i][j];
    for (k = 0; k < n; k++) {
        const wt_model_mesh *me = &m->meshes[p[k]];
        for (t = 0; t < 3 * me->triangles; t++) {
            float q[3];
            xform_apply(x, me->positions + 3 * me->indices[t], 1, q);
            bounds_add(m, &r->have_bounds, q);
        }
    }
    return 0;
}

static const struct aiNode *find_node(const struct aiNode *n, const char *name, xform *world, const xform *parent)
{
    xform local = xform_of(&n->mTransformation), w = xform_mul(parent, &local);
    unsigned i;
    if (!strcmp(n->mName.data, name)) { *world = w; return n; }
    for (i = 0; i < n->mNumChildren; i++) {
        const struct aiNode *f = find_node(n->mChildren[i], name, world, &w);
        if (f) return f;
    }
    return NULL;
}

static int walk(reader *r, const struct aiNode *n, const xform *parent, int depth)
{
    xform local = xform_of(&n->mTransformation), w = xform_mul(parent, &local);
    unsigned i;
    int32_t *shown = NULL, nshown = 0;
    if (depth > 1000) { snprintf(r->err, r->n, "%s: node tree deeper than 1000", r->name); return -1; }
    for (i = 0; i < n->mNumMeshes; i++) {
        unsigned mi = n->mMeshes[i];
#ifdef RT_INSTANCE_BYTES
        /* A mesh more than one node shows: once, in its own space, and
         * this node's shared meshes placed together by one instance. */
        if (r->uses[mi] > 1 && instance_ok(&w)) {
            if (r->proto[mi] == -1) {
                xform id;
                int32_t before = r->m->mesh_count;
                memset(&id, 0, sizeof id);
                id.m[0][0] = id.m[1][1] = id.m[2][2] = 1;
                if (add_mesh(r, r->sc->mMeshes[mi], &id, 1)) { free(shown); return -1; }
                r->proto[mi] = r->m->mesh_count > before ? before : -2;   /* -2: nothing to place */
            }
            if (r->proto[mi] < 0) continue;
            if (!shown && !(shown = malloc(n->mNumMeshes * sizeof *shown))) {
                snprintf(r->err, r->n, "%s: out of memory", r->name);
                return -1;
            }
            shown[nshown++] = r->proto[mi];
            continue;
        }
#endif
        if (add_mesh(r, r->sc->mMeshes[mi], &w, 0)) { free(shown); return -1; }
    }
    if (nshown && add_instance(r, shown, nshown, &w)) { free(shown); return -1; }
    free(shown);
    for (i = 0; i < n->mNumChildren; i++)
        if (walk(r, n->mChildren[i], &w, depth + 1)) return -1;
    return 0;
}

/* The file's embedded images, copied before the importer's scene goes:
 * compressed ones (mHeight 0: PNG or JPEG bytes) as they are, raw ones
 * (aiTexel: B, G, R, A bytes) reordered to RGBA. */
static int copy_images(reader *r)
{
    unsigned i;
    if (!r->sc->mNumTextures) return 0;
    r->m->images = calloc(r->sc->mNumTextures, sizeof *r->m->images);
    if (!r->m->images) { snprintf(r->err, r->n, "%s: out of memory", r->name); return -1; }
    for (i = 0; i < r->sc->mNumTextures; i++) {
        const struct aiTexture *t = r->sc->mTextures[i];
        wt_model_image *im = &r->m->images[i];
        size_t k, texels = t->mHeight ? (size_t)t->mWidth * t->mHeight : 0;
        if (t->mHeight && (t->mWidth > 65536 || t->mHeight > 65536)) {
            snprintf(r->err, r->n, "%s: embedded image %u is %ux%u texels, more than 65536 per side", r->name, i,
                     t->mWidth, t->mHeight);
            return -1;
        }
        im->size = t->mHeight ? 4 * texels : t->mWidth;
        if (!(im->bytes = malloc(im->size ? im->size : 1))) {
            snprintf(r->err, r->n, "%s: out of memory for embedded image %u", r->name, i);
            return -1;
        }
        r->m->image_count = (int32_t)i + 1;
        if (!t->mHeight) { memcpy(im->bytes, t->pcData, im->size); continue; }
        im->width = (int32_t)t->mWidth;
        im->height = (int32_t)t->mHeight;
        for (k = 0; k < texels; k++) {
            im->bytes[4 * k] = t->pcData[k].r;
            im->bytes[4 * k + 1] = t->pcData[k].g;
            im->bytes[4 * k + 2] = t->pcData[k].b;
            im->bytes[4 * k + 3] = t->pcData[k].a;
        }
    }
    return 0;
}

/* ---------------------------------------------------------- camera, lights */

/* glTF cameras (the only ones our formats carry): the eye is the node's
 * origin (Assimp 5.2 also copies the node's translation into mPosition,
 * so that is not added again); Assimp reports mHorizontalFOV = yfov *
 * aspectRatio, which this undoes. */
static void read_camera(reader *r)
{
    const struct aiCamera *c = r->sc->mCameras[0];
    xform id, w;
    float o[3] = {0, 0, 0}, e[3], d[3], u[3], dir[3], up[3];
    double vfov;
    memset(&id, 0, sizeof id);
    id.m[0][0] = id.m[1][1] = id.m[2][2] = 1;
    if (!find_node(r->sc->mRootNode, c->mName.data, &w, &id)) w = id;
    if (xform_is_identity(&w)) { o[0] = c->mPosition.x; o[1] = c->mPosition.y; o[2] = c->mPosition.z; }
    dir[0] = c->mLookAt.x; dir[1] = c->mLookAt.y; dir[2] = c->mLookAt.z;
    up[0] = c->mUp.x; up[1] = c->mUp.y; up[2] = c->mUp.z;
    xform_apply(&w, o, 1, e);
    xform_apply(&w, dir, 0, d);
    xform_apply(&w, up, 0, u);
    vfov = c->mAspect > 0 ? c->mHorizontalFOV / c->mAspect : c->mHorizontalFOV;
    vfov *= 180 / 3.14159265358979323846;
    if (!(vfov > 0 && vfov < 180)) { note(r->m, "%s: camera '%s' has no usable field of view; framing the model instead", r->name, c->mName.data); return; }
    r->m->camera.from = v3(e);
    r->m->camera.at = rgb(e[0] + d[0], e[1] + d[1], e[2] + d[2]);
    r->m->camera.up = v3(u);
    r->m->camera.fov = (float)vfov;
    r->m->camera.hither = 0;
    r->m->has_camera = 1;
    if (r->sc->mNumCameras > 1) note(r->m, "%s: %u cameras, using the first ('%s')", r->name, r->sc->mNumCameras, c->mName.data);
}

static int read_lights(reader *r)
{
    unsigned i;
    xform id;
    memset(&id, 0, sizeof id);
    id.m[0][0] = id.m[1][1] = id.m[2][2] = 1;
    for (i = 0; i < r->sc->mNumLights; i++) {
        const struct aiLight *al = r->sc->mLights[i];
        rt_light l;
        xform w;
        float p[3], d[3], e[3];
        if (al->mType != aiLightSource_POINT && al->mType != aiLightSource_DIRECTIONAL &&
            al->mType != aiLightSource_SPOT) {
            note(r->m, "%s: light '%s' of Assimp type %d skipped", r->name, al->mName.data, (int)al->mType);
            continue;
        }
        if (grow((void **)&r->m->lights, r->m->light_count, sizeof *r->m->lights)) {
            snprintf(r->err, r->n, "%s: out of memory", r->name);
            return -1;
        }
        if (!find_node(r->sc->mRootNode, al->mName.data, &w, &id)) w = id;
        memset(&l, 0, sizeof l);
        l.color = rgb(al->mColorDiffuse.r, al->mColorDiffuse.g, al->mColorDiffuse.b);
        p[0] = al->mPosition.x; p[1] = al->mPosition.y; p[2] = al->mPosition.z;
        d[0] = al->mDirection.x; d[1] = al->mDirection.y; d[2] = al->mDirection.z;
        if (al->mType == aiLightSource_DIRECTIONAL) {
            l.kind = RT_LIGHT_DIRECTIONAL;
            xform_apply(&w, d, 0, e);
            l.direction = v3(e);
        } else {
            l.kind = RT_LIGHT_POINT;
            xform_apply(&w, p, 1, e);
            l.position = v3(e);
            l.falloff = al->mAttenuationQuadratic > 0 ? RT_FALLOFF_QUADRATIC
                      : al->mAttenuationLinear > 0 ? RT_FALLOFF_LINEAR : RT_FALLOFF_NONE;
            if (al->mType == aiLightSource_SPOT) note(r->m, "%s: spot light '%s' read as a point light (no cone)", r->name, al->mName.data);
        }
        r->m->lights[r->m->light_count++] = l;
    }
    return 0;
}

/* OBJ: Assimp goes on without a missing MTL (and gives every material its
 * own grey); we say so, and use the default material. */
static int mtl_libraries_present(reader *r, const char *path)
{
    FILE *f = fopen(path, "r");
    char line[2048], dir[4096];
    const char *slash = strrchr(path, '/');
    int ok = 1;
    if (!f) return 1;
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path + 1) : 0, path);
    while (fgets(line, sizeof line, f)) {
        char *p = line, *end;
        while (*p == ' ' || *p == '\t') p++;
        if (strncmp(p, "mtllib", 6) || !isspace((unsigned char)p[6])) continue;
        p += 6;
        while (isspace((unsigned char)*p)) p++;
        end = p + strlen(p);
        while (end > p && isspace((unsigned char)end[-1])) *--end = 0;
        if (*p) {
            char full[8192];
            FILE *g;
            snprintf(full, sizeof full, "%s%s", *p == '/' ? "" : dir, p);
            if (!(g = fopen(full, "r"))) {
                note(r->m, "warning: %s: material library '%s' not found; using the default material", r->name, p);
                ok = 0;
            } else fclose(g);
        }
    }
    fclose(f);
    return ok;
}

/* ASCII PLY: Assimp fills faces a cut-off file does not have (found with
 * a copy cut two lines short: 12 faces read); the header's element counts
 * say how many data lines there must be.  0, or -1 with the message. */
static int ply_ascii_complete(reader *r, const char *path)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    unsigned long long want = 0, got = 0, count;
    int ascii = 0, in_header = 1;
    if (!f) return 0;
    while (fgets(line, sizeof line, f)) {
        if (in_header) {
            if (!strncmp(line, "format ascii", 12)) ascii = 1;
            else if (sscanf(line, "element %*s %llu", &count) == 1) want += count;
            else if (!strncmp(line, "end_header", 10)) {
                in_header = 0;
                if (!ascii) break;
            }
            continue;
        }
        {
            const char *p = line;
            while (isspace((unsigned char)*p)) p++;
            if (*p) got++;
        }
    }
    fclose(f);
    if (ascii && !in_header && got < want) {
        snprintf(r->err, r->n, "%s: truncated: the header declares %llu elements, the file holds %llu", r->name, want, got);
        return -1;
    }
    return 0;
}

/* ASCII STL: Assimp reads one cut at a facet boundary as a smaller model;
 * a complete one ends with `endsolid`.  (A binary STL may also begin with
 * "solid": it is the one whose size is 84 + 50 n for its count n.) */
static int stl_ascii_complete(reader *r, const char *path)
{
    FILE *f = fopen(path, "rb");
    unsigned char head[84];
    char tail[512];
    long size, n;
    size_t got, i;
    uint32_t count;
    if (!f) return 0;
    got = fread(head, 1, sizeof head, f);
    fseek(f, 0, SEEK_END);
    size = ftell(f);
    if (got < 5 || memcmp(head, "solid", 5)) { fclose(f); return 0; }
    if (got == sizeof head) {
        count = (uint32_t)head[80] | (uint32_t)head[81] << 8 | (uint32_t)head[82] << 16 | (uint32_t)head[83] << 24;
        if (size == 84 + 50 * (long)count) { fclose(f); return 0; }
    }
    n = size < (long)sizeof tail - 1 ? size : (long)sizeof tail - 1;
    fseek(f, size - n, SEEK_SET);
    got = fread(tail, 1, (size_t)n, f);
    fclose(f);
    tail[got] = 0;
    for (i = got; i > 0 && isspace((unsigned char)tail[i - 1]); i--) tail[i - 1] = 0;
    {
        const char *last = strrchr(tail, '\n');
        last = last ? last + 1 : tail;
        while (isspace((unsigned char)*last)) last++;
        if (strncmp(last, "endsolid", 8)) {
            snprintf(r->err, r->n, "%s: truncated: an ASCII STL ends with 'endsolid', this one with '%.40s'", r->name, last);
            return -1;
        }
    }
    return 0;
}

/* Assimp's messages name no file and sometimes end in a newline. */
static void import_error(reader *r)
{
    const char *e = aiGetErrorString();
    size_t len = strlen(e);
    while (len && isspace((unsigned char)e[len - 1])) len--;
    /* A .gltf cut inside its JSON is not recognised as glTF at all. */
    snprintf(r->err, r->n, "%s: cannot read: %.*s%s", r->name, (int)len, e,
             r->m->format == WT_MODEL_GLTF && strstr(e, "No suitable reader") ? " (truncated, or not glTF?)" : "");
}
#endif /* WT_HAVE_ASSIMP */

int wt_model_read(wt_model *m, const char *path, char *err, size_t n)
{
    int32_t format;
    if (!m || !path) { snprintf(err, n, "wt_model_read: NULL argument"); return -1; }
    memset(m, 0, sizeof *m);
    format = wt_model_format(path);
    if (format == WT_MODEL_NONE) {
        snprintf(err, n, "%s: unknown file type (expected .nff, .obj, .ply, .stl, .gltf or .glb)", base_name(path));
        return -1;
    }
#ifndef WT_HAVE_ASSIMP
    snprintf(err, n, "%s: this whitted was built without Assimp, so it reads no .obj/.ply/.stl/.gltf/.glb "
             "(install libassimp-dev and rebuild)", base_name(path));
    return -1;
#else
    {
        reader r;
        const struct aiScene *sc;
        xform id;
        FILE *probe = fopen(path, "rb");
        int e;
        unsigned i;
        if (!probe) { snprintf(err, n, "%s: %s", path, strerror(errno)); return -1; }
        fclose(probe);
        memset(&r, 0, sizeof r);
        r.m = m; r.err = err; r.n = n; r.name = base_name(path); r.mtl_ok = 1;
        m->format = format;
        if (format == WT_MODEL_OBJ) r.mtl_ok = mtl_libraries_present(&r, path);
        if (format == WT_MODEL_PLY && ply_ascii_complete(&r, path)) return -1;
        if (format == WT_MODEL_STL && stl_ascii_complete(&r, path)) return -1;
        /* ValidateDataStructure catches out-of-range indices (PLY, glTF);
         * shared vertices are found by weld(), not JoinIdenticalVertices;
         * no GenNormals: a file without normals is shaded flat, as its
         * triangles are. */
        sc = aiImportFile(path, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_ValidateDataStructure);
        if (!sc) { import_error(&r); wt_model_free(m); return -1; }
        if (!sc->mRootNode || (sc->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
            snprintf(err, n, "%s: cannot read: the file holds no complete scene", r.name);
            aiReleaseImport(sc);
            wt_model_free(m);
            return -1;
        }
        r.sc = sc;
        r.mat_of = malloc((sc->mNumMaterials + 1) * sizeof *r.mat_of);
        if (!r.mat_of) { snprintf(err, n, "%s: out of memory", r.name); aiReleaseImport(sc); wt_model_free(m); return -1; }
        for (i = 0; i < sc->mNumMaterials; i++) r.mat_of[i] = -1;
        r.uses = calloc(sc->mNumMeshes + 1, sizeof *r.uses);
        r.proto = malloc((sc->mNumMeshes + 1) * sizeof *r.proto);
        if (!r.uses || !r.proto) {
            snprintf(err, n, "%s: out of memory", r.name);
            free(r.uses); free(r.proto); free(r.mat_of); aiReleaseImport(sc); wt_model_free(m);
            return -1;
        }
        for (i = 0; i < sc->mNumMeshes; i++) r.proto[i] = -1;
        count_uses(&r, sc->mRootNode, 0);
        memset(&id, 0, sizeof id);
        id.m[0][0] = id.m[1][1] = id.m[2][2] = 1;
        e = walk(&r, sc->mRootNode, &id, 0);
        if (!e && sc->mNumCameras) read_camera(&r);
        if (!e) e = read_lights(&r);
        if (!e) e = copy_images(&r);
        free(r.uses);
        free(r.proto);
        free(r.mat_of);
        aiReleaseImport(sc);
        if (!e && !m->triangles) { snprintf(err, n, "%s: no triangles in the file", r.name); e = -1; }
        if (e) { wt_model_free(m); return -1; }
        if (m->skipped_primitives)
            note(m, "%s: skipped %u points, lines or polygons that are not triangles", r.name, (unsigned)m->skipped_primitives);
        return 0;
    }
#endif
}

wt_model *wt_model_open(const char *path, char *err, size_t n)
{
    wt_model *m = malloc(sizeof *m);
    if (!m) { snprintf(err, n, "out of memory"); return NULL; }
    if (wt_model_read(m, path, err, n)) { free(m); return NULL; }
    return m;
}

void wt_model_close(wt_model *m)
{
    wt_model_free(m);
    free(m);
}

const char *wt_model_notes(const wt_model *m) { return m->notes; }

void wt_model_counts(const wt_model *m, int32_t out[6])
{
    out[0] = m->format;
    out[1] = m->mesh_count;
    out[2] = m->material_count;
    out[3] = m->light_count;
    out[4] = m->has_camera;
    out[5] = (int32_t)m->triangles;
}

/* ---------------------------------------------------------- into a scene */

void wt_model_capacity(const wt_model *m, rt_capacity *cap)
{
    int32_t i;
    cap->materials += (uint32_t)m->material_count;
#ifdef RT_INSTANCE_BYTES
    cap->instances += (uint32_t)m->instance_count;
    cap->groups += (uint32_t)m->group_count;
    for (i = 0; i < m->group_count; i++) cap->group_members += (uint32_t)m->groups[i].count;
#endif
    cap->lights += (uint32_t)(m->light_count ? m->light_count : WT_DEFAULT_LIGHT_COUNT);
    for (i = 0; i < m->mesh_count; i++) {
        const wt_model_mesh *me = &m->meshes[i];
#ifdef RT_MESH_BYTES_PER_TRIANGLE
        cap->meshes += 1;
        cap->mesh_vertices += me->vertices;
        cap->mesh_triangles += me->triangles;
        if (me->normals) cap->mesh_normals += me->vertices;
        if (me->uvs) cap->mesh_uvs += me->vertices;
#else
        cap->triangles += me->triangles;
        if (me->normals) cap->normals += me->triangles;
#endif
    }
}

/* One mesh into the scene: rt_scene_add_mesh where the core has it, else
 * one rt_scene_add_triangle per triangle (texture coordinates are then
 * dropped).  Zero-area triangles are skipped and counted either way. */
static int32_t add_mesh_to_scene(rt_scene *s, const wt_model_mesh *me, int32_t material, uint32_t *degenerate)
{
#ifdef RT_MESH_BYTES_PER_TRIANGLE
    uint32_t d = 0;
    int32_t id = rt_scene_add_mesh(s, me->positions, me->vertices, me->normals, me->uvs, me->indices, me->triangles,
                                   material, NULL, &d);
    if (id >= 0) *degenerate += d;
    return id;
#else
    uint32_t t;
    int32_t first = -1;
    for (t = 0; t < me->triangles; t++) {
        rt_vec3 v[3], nv[3];
        int32_t id;
        int k;
        for (k = 0; k < 3; k++) {
            uint32_t i = me->indices[3 * t + k];
            v[k] = v3(me->positions + 3 * i);
            if (me->normals) nv[k] = v3(me->normals + 3 * i);
        }
        id = rt_scene_add_triangle(s, v, me->normals ? nv : NULL, material);
        if (id == RT_ERR_DEGENERATE) { (*degenerate)++; continue; }
        if (id < 0) return id;
        if (first < 0) first = id;
    }
    return first < 0 ? 0 : first;
#endif
}

static rt_vec3 vnorm(rt_vec3 a)
{
    float l = sqrtf(a.x * a.x + a.y * a.y + a.z * a.z);
    a.x /= l; a.y /= l; a.z /= l;
    return a;
}

static rt_vec3 vcross(rt_vec3 a, rt_vec3 b)
{
    rt_vec3 r;
    r.x = a.y * b.z - a.z * b.y; r.y = a.z * b.x - a.x * b.z; r.z = a.x * b.y - a.y * b.x;
    return r;
}

rt_status wt_default_lights(rt_scene *s, const rt_camera *cam)
{
    /* A key light from above the camera's left shoulder and a weaker fill
     * from its right, both directional (so the model's scale does not
     * matter) and both in the camera's frame, so they light what it sees. */
    rt_vec3 f, u, v, key, fill;
    f = vnorm(rgb(cam->at.x - cam->from.x, cam->at.y - cam->from.y, cam->at.z - cam->from.z));
    u = vcross(f, cam->up);
    if (!(u.x * u.x + u.y * u.y + u.z * u.z > 0)) return RT_ERR_INVALID_ARG;
    u = vnorm(u);
    v = vcross(u, f);
    /* Travel directions: towards the scene, from (-0.5 u + 0.8 v - f) and (0.8 u + 0.1 v - f). */
    key = rgb(f.x + 0.5f * u.x - 0.8f * v.x, f.y + 0.5f * u.y - 0.8f * v.y, f.z + 0.5f * u.z - 0.8f * v.z);
    fill = rgb(f.x - 0.8f * u.x - 0.1f * v.x, f.y - 0.8f * u.y - 0.1f * v.y, f.z - 0.8f * u.z - 0.1f * v.z);
    if (rt_scene_add_directional_light(s, key, rgb(WT_DEFAULT_KEY, WT_DEFAULT_KEY, WT_DEFAULT_KEY)) < 0)
        return RT_ERR_NO_MEMORY;
    if (rt_scene_add_directional_light(s, fill, rgb(WT_DEFAULT_FILL, WT_DEFAULT_FILL, WT_DEFAULT_FILL)) < 0)
        return RT_ERR_NO_MEMORY;
    return RT_OK;
}

int wt_model_add(const wt_model *m, rt_scene *s, int32_t width, int32_t height, rt_camera *cam,
                 wt_model_added *added, char *err, size_t n)
{
    int32_t *ids, *mesh_ids, i;
#ifdef RT_INSTANCE_BYTES
    int32_t *group_ids;
#endif
    wt_model_added a;
    rt_camera c = {0};
    memset(&a, 0, sizeof a);
    if (m->has_camera) c = m->camera;
    else if (wt_camera_frame(m->lo, m->hi, width, height, &c)) {
        snprintf(err, n, "cannot frame a model whose bounds are not finite");
        return -1;
    }
    ids = malloc(((size_t)m->material_count + 1) * sizeof *ids);
    if (!ids) { snprintf(err, n, "out of memory"); return -1; }
    for (i = 0; i < m->material_count; i++) {
        ids[i] = rt_scene_add_material(s, &m->materials[i].material);
        if (ids[i] < 0) {
            snprintf(err, n, "material '%s': %s", m->materials[i].name, rt_scene_last_error(s));
            free(ids);
            return -1;
        }
    }
    mesh_ids = malloc(((size_t)m->mesh_count + 1) * sizeof *mesh_ids);
    if (!mesh_ids) { snprintf(err, n, "out of memory"); free(ids); return -1; }
    for (i = 0; i < m->mesh_count; i++) {
        int32_t id = add_mesh_to_scene(s, &m->meshes[i], ids[m->meshes[i].material], &a.degenerate);
        if (id < 0) {
            snprintf(err, n, "mesh %d: %s", (int)i, rt_scene_last_error(s));
            free(ids); free(mesh_ids);
            return -1;
        }
        mesh_ids[i] = id;
#ifdef RT_INSTANCE_BYTES
        if (m->meshes[i].prototype) rt_scene_set_mesh_visible(s, id, 0);   /* drawn by its instances */
#endif
        a.objects++;
    }
#ifdef RT_INSTANCE_BYTES
    /* A node showing several shared meshes: their group, then one
     * instance per node. */
    group_ids = malloc(((size_t)m->group_count + 1) * sizeof *group_ids);
    if (!group_ids) { snprintf(err, n, "out of memory"); free(ids); free(mesh_ids); return -1; }
    for (i = 0; i < m->group_count; i++) {
        int32_t k, *members = malloc((size_t)m->groups[i].count * sizeof *members);
        if (!members) { snprintf(err, n, "out of memory"); free(ids); free(mesh_ids); free(group_ids); return -1; }
        for (k = 0; k < m->groups[i].count; k++) members[k] = mesh_ids[m->groups[i].members[k]];
        group_ids[i] = rt_scene_add_group(s, members, (uint32_t)m->groups[i].count);
        free(members);
        if (group_ids[i] < 0) {
            snprintf(err, n, "group %d: %s", (int)i, rt_scene_last_error(s));
            free(ids); free(mesh_ids); free(group_ids);
            return -1;
        }
        a.objects++;
    }
    for (i = 0; i < m->instance_count; i++) {
        const wt_model_instance *in = &m->instances[i];
        if (rt_scene_add_instance(s, in->group >= 0 ? group_ids[in->group] : mesh_ids[in->mesh], in->xf, -1) < 0) {
            snprintf(err, n, "instance %d: %s", (int)i, rt_scene_last_error(s));
            free(ids); free(mesh_ids); free(group_ids);
            return -1;
        }
        a.objects++;
    }
    free(group_ids);
#endif
    free(ids);
    free(mesh_ids);
    for (i = 0; i < m->light_count; i++)
        if (rt_scene_add_light(s, &m->lights[i]) < 0) {
            snprintf(err, n, "light %d: %s", (int)i, rt_scene_last_error(s));
            return -1;
        }
    if (!m->light_count) {
        if (wt_default_lights(s, &c)) { snprintf(err, n, "default lights: %s", rt_scene_last_error(s)); return -1; }
        a.default_lights = 1;
    }
    if (cam) *cam = c;
    if (added) *added = a;
    return 0;
}
