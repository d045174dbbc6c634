/* model_pbr.c -- glTF 2.0 metallic-roughness in our Phong + mirror model
 * (docs/formats.md): the one formula, used for a material's factors by
 * model_load.c and texel by texel by wt_pbr_bake when the material has a
 * metallicRoughnessTexture.  Our colour maps only multiply one material
 * colour by one texture, and glTF's diffuse, specular and mirror terms
 * are each a product of two textures (base colour and metallic or
 * roughness), so the tools evaluate the formula per texel and hand the
 * core the results as ordinary colour textures. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "whitted_tools.h"

static float clamp01(float x) { return x < 0 ? 0 : x > 1 ? 1 : x; }
static rt_vec3 rgb(float r, float g, float b) { rt_vec3 v; v.x = r; v.y = g; v.z = b; return v; }
static rt_vec3 scale3(rt_vec3 a, float k) { return rgb(a.x * k, a.y * k, a.z * k); }

/* The Phong exponent from roughness by Blinn-Phong's alpha = roughness^2
 * equivalence (n_blinn = 2 / alpha^2 - 2, Walter et al. 2007) and
 * n_phong = n_blinn / 4; a mirror term F0 (1 - roughness)^2 that fades as
 * the surface roughens; KHR_materials_transmission and alphaMode BLEND
 * (alpha < 1 here) let light through. */
void wt_pbr_material(const wt_pbr *p, rt_material *r)
{
    rt_vec3 base = rgb(clamp01(p->base.x), clamp01(p->base.y), clamp01(p->base.z)), f0;
    float metal = clamp01(p->metallic), rough = clamp01(p->roughness), trans = clamp01(p->transmission);
    float alpha = clamp01(p->alpha), ior = p->ior > 0 ? p->ior : 1.5f, a2, n, gloss;
    rt_material_default(r);
    /* In this form metallic 0 and 1 give 0.04 and the base colour exactly. */
    f0 = rgb(metal * base.x + (1 - metal) * 0.04f, metal * base.y + (1 - metal) * 0.04f,
             metal * base.z + (1 - metal) * 0.04f);
    a2 = rough * rough;
    a2 = a2 * a2;
    n = a2 > 0 ? (2 / a2 - 2) / 4 : 10000;
    gloss = (1 - rough) * (1 - rough);
    r->diffuse = scale3(base, (1 - metal) * (1 - trans) * alpha);
    r->ambient = scale3(base, alpha);
    r->specular = f0;
    r->shininess = n < 1 ? 1 : n > 10000 ? 10000 : n;
    r->reflective = scale3(f0, gloss);
    if (trans > 0) {
        r->transmissive = scale3(base, trans * (1 - metal));
        r->ior = ior;
        r->flags |= RT_MAT_FRESNEL;
    } else if (alpha < 1) {
        r->transmissive = rgb(1 - alpha, 1 - alpha, 1 - alpha);
        r->ior = 1;
    }
}

static float srgb_to_linear(int c)
{
    double x = c / 255.0;
    return (float)(x <= 0.04045 ? x / 12.92 : pow((x + 0.055) / 1.055, 2.4));
}

static unsigned char linear_to_srgb(float v)
{
    double x = v <= 0 ? 0 : v >= 1 ? 1 : v, e = x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
    return (unsigned char)(e * 255 + 0.5);
}

/* Channel c (0 R, 1 G, 2 B) of the nearest texel of t at grid texel (i, j)
 * of a gw x gh grid, as a byte; grey images give their grey. */
static int texel(const rt_texture *t, int32_t i, int32_t j, int32_t gw, int32_t gh, int c)
{
    int32_t x = (int32_t)((2 * (int64_t)i + 1) * t->width / (2 * (int64_t)gw));
    int32_t y = (int32_t)((2 * (int64_t)j + 1) * t->height / (2 * (int64_t)gh)), ch = t->channels;
    const unsigned char *row;
    if (x >= t->width) x = t->width - 1;
    if (y >= t->height) y = t->height - 1;
    row = (const unsigned char *)t->pixels + (size_t)y * (size_t)(t->stride ? t->stride : t->width * ch);
    return row[(size_t)x * (size_t)ch + (ch >= 3 ? (size_t)c : 0)];
}

int wt_pbr_bake(const wt_pbr *f, const rt_texture *base, const rt_texture *mr, rt_texture out[WT_PBR_MAPS],
                rt_material *m, char *err, size_t n)
{
    /* out[0..3]: colours (3 sRGB bytes a texel); out[4]: the exponent
     * over its largest (one float). */
    int32_t gw = mr->width, gh = mr->height, i, j, k, want = f->transmission > 0 ? 4 : 3;
    void *px[WT_PBR_MAPS] = {NULL, NULL, NULL, NULL, NULL};
    int any[WT_PBR_MAPS] = {0, 0, 0, 0, 0};
    float lin[256], nmin = 0, nmax = 0, *sh;
    size_t texels;
    if (base && base->width > gw) gw = base->width;
    if (base && base->height > gh) gh = base->height;
    texels = (size_t)gw * (size_t)gh;
    for (i = 0; i < 256; i++) lin[i] = srgb_to_linear(i);
    for (k = 0; k < WT_PBR_MAPS; k++) {
        if (k >= want && k < WT_PBR_MAPS - 1) continue;
        if (!(px[k] = malloc(k == WT_PBR_MAPS - 1 ? texels * sizeof(float) : texels * 3))) {
            while (k--) free(px[k]);
            snprintf(err, n, "out of memory for a %dx%d metallic-roughness texture", (int)gw, (int)gh);
            return -1;
        }
    }
    sh = (float *)px[WT_PBR_MAPS - 1];
    for (j = 0; j < gh; j++)
        for (i = 0; i < gw; i++) {
            wt_pbr p = *f;
            rt_material t;
            const rt_vec3 *c[4];
            size_t at = (size_t)j * (size_t)gw + (size_t)i;
            /* glTF: roughness in G, metallic in B, linear, times the factors. */
            p.roughness = f->roughness * (float)texel(mr, i, j, gw, gh, 1) / 255.0f;
            p.metallic = f->metallic * (float)texel(mr, i, j, gw, gh, 2) / 255.0f;
            if (base)
                p.base = rgb(f->base.x * lin[texel(base, i, j, gw, gh, 0)], f->base.y * lin[texel(base, i, j, gw, gh, 1)],
                             f->base.z * lin[texel(base, i, j, gw, gh, 2)]);
            wt_pbr_material(&p, &t);
            c[0] = &t.diffuse; c[1] = &t.specular; c[2] = &t.reflective; c[3] = &t.transmissive;
            for (k = 0; k < want; k++) {
                unsigned char *b = (unsigned char *)px[k] + 3 * at;
                b[0] = linear_to_srgb(c[k]->x);
                b[1] = linear_to_srgb(c[k]->y);
                b[2] = linear_to_srgb(c[k]->z);
                any[k] |= b[0] | b[1] | b[2];
            }
            sh[at] = t.shininess;
            if (!at || t.shininess < nmin) nmin = t.shininess;
            if (!at || t.shininess > nmax) nmax = t.shininess;
        }
    wt_pbr_material(f, m);
    /* The exponent as RT_MAP_SHININESS takes it: a fraction of the
     * largest (wt_pbr_material's are at least 1, so never 0). */
    m->shininess = nmax;
    any[WT_PBR_MAPS - 1] = nmin < nmax;
    if (nmin < nmax)
        for (k = 0; (size_t)k < texels; k++) sh[k] /= nmax;
    for (k = 0; k < WT_PBR_MAPS; k++) {
        rt_vec3 *slot = k == 0 ? &m->diffuse : k == 1 ? &m->specular : k == 2 ? &m->reflective
                      : k == 3 ? &m->transmissive : NULL;
        memset(&out[k], 0, sizeof out[k]);
        if (!px[k]) continue;
        /* A colour map that is black everywhere is no map: the material's
         * zero then costs no rays (a mirror term of a rough surface); an
         * exponent the same everywhere is the material's. */
        if (!any[k]) {
            free(px[k]);
            if (slot) *slot = rgb(0, 0, 0);
            continue;
        }
        if (slot) *slot = rgb(1, 1, 1);
        out[k].kind = RT_TEX_IMAGE;
        out[k].width = gw;
        out[k].height = gh;
        out[k].channels = slot ? 3 : 1;
        out[k].format = slot ? RT_TEXEL_U8_SRGB : RT_TEXEL_F32;
        out[k].pixels = px[k];
    }
    return 0;
}
