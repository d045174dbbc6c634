/* texture.c -- textures at a hit: image lookups (bilinear or nearest,
 * repeat or clamp, sRGB decoding), the checker and Perlin noise, the
 * surface (u, v) of each primitive kind with its derivatives, and the
 * shading of a mapped material: its colours and its bump- or normal-mapped
 * shading normal.  Only materials with a map ever come here (shade.c). */
#include "shade.h"
#include "mesh.h"

/* 8-bit sRGB to linear, IEC 61966-2-1: c / 12.92 up to 0.04045, else
 * ((c + 0.055) / 1.055)^2.4. */
static const float srgb_to_linear[256] = {
    0.0f, 0.000303526984f, 0.000607053967f, 0.000910580951f, 0.00121410793f, 0.00151763492f, 0.0018211619f, 0.00212468888f,
    0.00242821587f, 0.00273174285f, 0.00303526984f, 0.00334653576f, 0.00367650732f, 0.00402471702f, 0.00439144204f, 0.00477695348f,
    0.0051815167f, 0.00560539162f, 0.00604883302f, 0.00651209079f, 0.00699541019f, 0.00749903204f, 0.00802319299f, 0.00856812562f,
    0.0091340587f, 0.00972121732f, 0.010329823f, 0.010960094f, 0.0116122452f, 0.0122864884f, 0.0129830323f, 0.013702083f,
    0.0144438436f, 0.0152085144f, 0.0159962934f, 0.0168073758f, 0.0176419545f, 0.0185002201f, 0.019382361f, 0.0202885631f,
    0.0212190104f, 0.0221738848f, 0.0231533662f, 0.0241576324f, 0.0251868596f, 0.0262412219f, 0.0273208916f, 0.0284260395f,
    0.0295568344f, 0.0307134437f, 0.0318960331f, 0.0331047666f, 0.0343398068f, 0.0356013149f, 0.0368894504f, 0.0382043716f,
    0.0395462353f, 0.0409151969f, 0.0423114106f, 0.0437350293f, 0.0451862044f, 0.0466650863f, 0.0481718242f, 0.049706566f,
    0.0512694584f, 0.052860647f, 0.0544802764f, 0.05612849f, 0.0578054302f, 0.0595112382f, 0.0612460542f, 0.0630100177f,
    0.0648032667f, 0.0666259386f, 0.0684781698f, 0.0703600957f, 0.0722718507f, 0.0742135684f, 0.0761853815f, 0.0781874218f,
    0.0802198203f, 0.0822827071f, 0.0843762115f, 0.086500462f, 0.0886555863f, 0.0908417112f, 0.0930589628f, 0.0953074666f,
    0.0975873471f, 0.0998987282f, 0.102241733f, 0.104616484f, 0.107023103f, 0.109461711f, 0.111932428f, 0.114435374f,
    0.116970668f, 0.119538428f, 0.122138772f, 0.124771818f, 0.12743768f, 0.130136477f, 0.132868322f, 0.13563333f,
    0.138431615f, 0.141263291f, 0.144128471f, 0.147027266f, 0.14995979f, 0.152926152f, 0.155926464f, 0.158960835f,
    0.162029376f, 0.165132195f, 0.1682694f, 0.171441101f, 0.174647404f, 0.177888416f, 0.181164244f, 0.184474995f,
    0.187820772f, 0.191201683f, 0.19461783f, 0.19806932f, 0.201556254f, 0.205078736f, 0.20863687f, 0.212230757f,
    0.2158605f, 0.2195262f, 0.223227957f, 0.226965874f, 0.230740049f, 0.234550582f, 0.238397574f, 0.242281122f,
    0.246201327f, 0.250158285f, 0.254152094f, 0.258182853f, 0.262250658f, 0.266355605f, 0.270497791f, 0.274677312f,
    0.278894263f, 0.28314874f, 0.287440838f, 0.29177065f, 0.296138271f, 0.300543794f, 0.304987314f, 0.309468923f,
    0.313988713f, 0.318546778f, 0.323143209f, 0.327778098f, 0.332451536f, 0.337163615f, 0.341914425f, 0.346704056f,
    0.3515326f, 0.356400144f, 0.36130678f, 0.366252596f, 0.37123768f, 0.376262123f, 0.381326011f, 0.386429434f,
    0.391572478f, 0.396755231f, 0.40197778f, 0.407240212f, 0.412542613f, 0.417885071f, 0.42326767f, 0.428690497f,
    0.434153636f, 0.439657174f, 0.445201195f, 0.450785783f, 0.456411023f, 0.462077f, 0.467783796f, 0.473531496f,
    0.479320183f, 0.48514994f, 0.49102085f, 0.496932995f, 0.502886458f, 0.508881321f, 0.514917665f, 0.520995573f,
    0.527115126f, 0.533276404f, 0.539479489f, 0.545724461f, 0.552011402f, 0.55834039f, 0.564711506f, 0.571124829f,
    0.57758044f, 0.584078418f, 0.590618841f, 0.597201788f, 0.603827339f, 0.610495571f, 0.617206562f, 0.623960392f,
    0.630757136f, 0.637596874f, 0.644479682f, 0.651405637f, 0.658374817f, 0.665387298f, 0.672443157f, 0.67954247f,
    0.686685312f, 0.693871761f, 0.701101892f, 0.70837578f, 0.715693501f, 0.723055129f, 0.73046074f, 0.737910409f,
    0.74540421f, 0.752942217f, 0.760524505f, 0.768151147f, 0.775822218f, 0.783537792f, 0.79129794f, 0.799102738f,
    0.806952258f, 0.814846572f, 0.822785754f, 0.830769877f, 0.838799012f, 0.846873232f, 0.854992608f, 0.863157213f,
    0.871367119f, 0.879622397f, 0.887923118f, 0.896269353f, 0.904661174f, 0.913098652f, 0.921581856f, 0.930110858f,
    0.938685728f, 0.947306537f, 0.955973353f, 0.964686248f, 0.97344529f, 0.98225055f, 0.991102097f, 1.0f
};

float rti_texture_srgb_decode(uint8_t c) { return srgb_to_linear[c]; }

static int wrap_index(int i, int n, int wrap)
{
    if (wrap == RT_WRAP_CLAMP) return i < 0 ? 0 : i >= n ? n - 1 : i;
    i %= n;
    return i < 0 ? i + n : i;
}

/* Texel (x, y) as linear RGB (grey spread to all three). */
static rt_vec3 texel(const prim_texture *p, int x, int y)
{
    const rt_texture *t = &p->t;
    const unsigned char *row = (const unsigned char *)t->pixels + (size_t)y * p->row_bytes;
    int n = t->channels, colour = n >= 3 ? 3 : 1, k;
    float c[3];
    if (t->format == RT_TEXEL_F32) {
        const float *f = (const float *)(const void *)row + (size_t)x * (size_t)n;
        for (k = 0; k < colour; k++) c[k] = f[k];
    } else {
        const unsigned char *b = row + (size_t)x * (size_t)n;
        for (k = 0; k < colour; k++) c[k] = t->format == RT_TEXEL_U8_SRGB ? srgb_to_linear[b[k]] : (float)b[k] / 255.0f;
    }
    return colour == 3 ? v3(c[0], c[1], c[2]) : v3(c[0], c[0], c[0]);
}

static rt_vec3 lerp3(rt_vec3 a, rt_vec3 b, float f) { return v_add(a, v_scale(v_sub(b, a), f)); }

/* Image lookup at texture coordinates (s, t): texel centres at
 * ((i + 1/2) / w, (j + 1/2) / h).  Repeat first takes the fraction and
 * clamp the unit interval, so no coordinate overflows an int. */
rt_vec3 rti_texture_image(const prim_texture *p, float s, float t)
{
    const rt_texture *tx = &p->t;
    int w = tx->width, h = tx->height, x0, y0;
    float x, y, fx, fy;
    if (!isfinite(s)) s = 0;
    if (!isfinite(t)) t = 0;
    if (tx->wrap == RT_WRAP_REPEAT) { s -= floorf(s); t -= floorf(t); }
    else { s = fminf(fmaxf(s, 0.0f), 1.0f); t = fminf(fmaxf(t, 0.0f), 1.0f); }
    if (tx->filter == RT_TEXFILTER_NEAREST)
        return texel(p, wrap_index((int)(s * (float)w), w, tx->wrap), wrap_index((int)(t * (float)h), h, tx->wrap));
    x = s * (float)w - 0.5f;
    y = t * (float)h - 0.5f;
    x0 = (int)floorf(x);
    y0 = (int)floorf(y);
    fx = x - (float)x0;
    fy = y - (float)y0;
    {
        int xa = wrap_index(x0, w, tx->wrap), xb = wrap_index(x0 + 1, w, tx->wrap);
        int ya = wrap_index(y0, h, tx->wrap), yb = wrap_index(y0 + 1, h, tx->wrap);
        return lerp3(lerp3(texel(p, xa, ya), texel(p, xb, ya), fx), lerp3(texel(p, xa, yb), texel(p, xb, yb), fx), fy);
    }
}

/* Ken Perlin's permutation ("Improving Noise", SIGGRAPH 2002). */
static const unsigned char perm[256] = {
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69, 142, 8, 99, 37,
    240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219, 203, 117, 35, 11, 32, 57, 177,
    33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175, 74, 165, 71, 134, 139, 48, 27, 166, 77, 146,
    158, 231, 83, 111, 229, 122, 60, 211, 133, 230, 220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25,
    63, 161, 1, 216, 80, 73, 209, 76, 132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100,
    109, 198, 173, 186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206,
    59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163, 70, 221, 153,
    101, 155, 167, 43, 172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232, 178, 185, 112, 104, 218, 246,
    97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162, 241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192,
    214, 31, 181, 199, 106, 157, 184, 84, 204, 176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114,
    67, 29, 24, 72, 243, 141, 128, 195, 78, 66, 215, 61, 156, 180};

static float lerpf(float t, float a, float b) { return a + t * (b - a); }
static float fade(float t) { return t * t * t * (t * (t * 6 - 15) + 10); }
static float grad(int h, float x, float y, float z)
{
    float u, v;
    h &= 15;
    u = h < 8 ? x : y;
    v = h < 4 ? y : (h == 12 || h == 14) ? x : z;
    return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}
static int P(int i) { return perm[i & 255]; }

/* Perlin's improved gradient noise, in about [-1, 1]. */
float rti_texture_perlin(float x, float y, float z)
{
    float fx = floorf(x), fy = floorf(y), fz = floorf(z);
    /* The lattice cell modulo 256, taken in float so no coordinate
     * overflows an int. */
    int X = (int)(fx - 256.0f * floorf(fx / 256.0f)), Y = (int)(fy - 256.0f * floorf(fy / 256.0f)),
        Z = (int)(fz - 256.0f * floorf(fz / 256.0f));
    float u, v, w;
    int A, AA, AB, B, BA, BB;
    x -= fx; y -= fy; z -= fz;
    u = fade(x); v = fade(y); w = fade(z);
    A = P(X) + Y; AA = P(A) + Z; AB = P(A + 1) + Z;
    B = P(X + 1) + Y; BA = P(B) + Z; BB = P(B + 1) + Z;
    return lerpf(w, lerpf(v, lerpf(u, grad(P(AA), x, y, z), grad(P(BA), x - 1, y, z)),
                            lerpf(u, grad(P(AB), x, y - 1, z), grad(P(BB), x - 1, y - 1, z))),
                 lerpf(v, lerpf(u, grad(P(AA + 1), x, y, z - 1), grad(P(BA + 1), x - 1, y, z - 1)),
                       lerpf(u, grad(P(AB + 1), x, y - 1, z - 1), grad(P(BB + 1), x - 1, y - 1, z - 1))));
}

/* The texture's colour at surface coordinates (u, v) and point p. */
rt_vec3 rti_texture_eval(const prim_texture *p, float u, float v, rt_vec3 point)
{
    const rt_texture *t = &p->t;
    float s = u * t->scale_u + t->offset_u, q = v * t->scale_v + t->offset_v;
    switch (t->kind) {
    case RT_TEX_IMAGE: return rti_texture_image(p, s, q);
    case RT_TEX_CHECKER: {
        /* Parity of floor(s) + floor(t), in float (no int overflow). */
        float a = floorf(s) + floorf(q);
        if (!isfinite(a)) return t->color0;
        return a - 2.0f * floorf(0.5f * a) == 0 ? t->color0 : t->color1;
    }
    default: {
        float sum = 0, amp = 1, norm = 0, f = t->frequency, x;
        int o;
        for (o = 0; o < t->octaves; o++, amp *= 0.5f, f *= 2.0f) {
            sum += amp * rti_texture_perlin(point.x * f, point.y * f, point.z * f);
            norm += amp;
        }
        x = 0.5f + 0.5f * sum / norm;
        x = fminf(fmaxf(x, 0.0f), 1.0f);
        return lerp3(t->color0, t->color1, x);
    }
    }
}

/* (u, v) of a point on a plane of unit normal n (frame of Duff et al.). */
static void planar(rt_vec3 n, rt_vec3 p, surface_uv *o)
{
    rti_optics_frame(n, &o->dpdu, &o->dpdv);
    o->u = v_dot(p, o->dpdu);
    o->v = v_dot(p, o->dpdv);
}

/* A mesh triangle with texture coordinates: (u, v) as rti_hit_complete
 * interpolated them, and dp/du, dp/dv solved from its edges and their uv
 * differences (the tangent frame of normal maps, Lengyel 2001); without
 * them, or where the uv triangle is degenerate, the planar frame. */
static void mesh_uv_surface(const rt_scene *s, const hit_rec *h, const rt_hit *hit, surface_uv *o)
{
    const prim_instance *in = REF_KIND(h->ref) == REF_KIND_INSTANCE ? &s->instances[REF_INDEX(h->ref)] : NULL;
    const prim_mesh *m = hit_mesh(s, h);
    /* hit->primitive: the mesh-local triangle (mesh_geom.c) */
    const uint32_t *ix = s->mesh_indices + 3 * ((size_t)m->first_tri + (uint32_t)hit->primitive);
    rt_vec3 p0 = s->mesh_vertices[ix[0]], p1 = s->mesh_vertices[ix[1]], p2 = s->mesh_vertices[ix[2]], e1, e2;
    if (in) { p0 = xf_point(in->xf, p0); p1 = xf_point(in->xf, p1); p2 = xf_point(in->xf, p2); }
    e1 = v_sub(p1, p0);
    e2 = v_sub(p2, p0);
    planar(hit->geom_normal, hit->point, o);
    if (hit->has_tex && m->uvs >= 0) {
        const float *uv = s->mesh_uvs + 2 * (size_t)(uint32_t)m->uvs;
        size_t a = 2 * (size_t)(ix[0] - m->first_vertex), b = 2 * (size_t)(ix[1] - m->first_vertex),
               c = 2 * (size_t)(ix[2] - m->first_vertex);
        float du1 = uv[b] - uv[a], dv1 = uv[b + 1] - uv[a + 1], du2 = uv[c] - uv[a], dv2 = uv[c + 1] - uv[a + 1];
        float det = du1 * dv2 - du2 * dv1;
        o->u = hit->tex_u;
        o->v = hit->tex_v;
        if (det != 0 && isfinite(1.0f / det)) {
            float r = 1.0f / det;
            o->dpdu = v_scale(v_sub(v_scale(e1, dv2), v_scale(e2, dv1)), r);
            o->dpdv = v_scale(v_sub(v_scale(e2, du1), v_scale(e1, du2)), r);
        }
    }
}

/* The documented parameterisation of each kind (whitted.h) and its
 * derivatives dp/du, dp/dv. */
void rti_texture_surface(const rt_scene *s, const hit_rec *h, const rt_hit *hit, surface_uv *o)
{
    uint32_t i = REF_INDEX(h->ref);
    rt_vec3 p = hit->point;
    switch (REF_KIND(h->ref)) {
    case RT_KIND_MESH:
    case REF_KIND_INSTANCE: mesh_uv_surface(s, h, hit, o); return;
    case RT_KIND_SPHERE: {
        const prim_sphere sphere = sphere_get(s, i), *sp = &sphere;
        rt_vec3 d = v_scale(v_sub(p, sp->c), 1.0f / sp->r);
        float y = fminf(fmaxf(d.y, -1.0f), 1.0f), st = sqrtf(d.x * d.x + d.z * d.z), pi = 3.14159265358979f;
        o->u = 0.5f + atan2f(d.x, d.z) / (2.0f * pi);
        o->v = acosf(y) / pi;
        /* d = (sin th sin ph, cos th, sin th cos ph), ph = 2 pi (u - 1/2), th = pi v */
        o->dpdu = v_scale(v3(d.z, 0, -d.x), 2.0f * pi * sp->r);
        if (st > 1e-6f) o->dpdv = v_scale(v3(y * d.x / st, -st, y * d.z / st), pi * sp->r);
        else o->dpdv = v3(pi * sp->r, 0, 0);   /* at a pole: any tangent */
        if (st <= 1e-6f) o->dpdu = v3(0, 0, 2.0f * pi * sp->r * 1e-6f);
        return;
    }
    case RT_KIND_PLANE: planar(s->planes[i].n, p, o); return;
    case RT_KIND_TRIANGLE: {
        const prim_triangle t = triangle_get(s, i);
        planar(triangle_geom_normal(&t), p, o);
        return;
    }
    case RT_KIND_POLYGON: planar(s->polygons[i].n, p, o); return;
    case RT_KIND_CONE: {
        const prim_cone *c = &s->cones[i];
        rt_vec3 t1, t2, w = v_sub(p, c->base), q, radial;
        float a = v_dot(w, c->axis), x, y, phi, r, pi = 3.14159265358979f;
        rti_optics_frame(c->axis, &t1, &t2);
        q = v_madd(w, c->axis, -a);
        x = v_dot(q, t1); y = v_dot(q, t2);
        phi = atan2f(y, x);
        o->u = 0.5f + phi / (2.0f * pi);
        o->v = a / c->height;
        r = c->r0 + (c->r1 - c->r0) * o->v;
        radial = v_add(v_scale(t1, cosf(phi)), v_scale(t2, sinf(phi)));
        o->dpdu = v_scale(v_add(v_scale(t1, -sinf(phi)), v_scale(t2, cosf(phi))), 2.0f * pi * (r > 1e-6f ? r : 1e-6f));
        o->dpdv = v_add(v_scale(c->axis, c->height), v_scale(radial, c->r1 - c->r0));
        return;
    }
    /* a kind without a parameterisation of its own: as a plane of the
     * hit's geometric normal (whitted.h) */
    default: planar(hit->geom_normal, p, o); return;
    }
}

/* The height of a bump map at (u, v), p. */
static float height(const prim_texture *t, float strength, float u, float v, rt_vec3 p)
{
    return strength * rti_texture_eval(t, u, v, p).x;
}

/* A step in u (or v) of about one texel (images), a hundredth of a noise
 * feature, or a thousandth of a checker square: the central difference
 * of the height over it is its derivative. */
static float step_of(const prim_texture *t, float scale, int n, rt_vec3 dp)
{
    float sc = fabsf(scale) > 0 ? fabsf(scale) : 1.0f, len = v_len(dp);
    if (t->t.kind == RT_TEX_IMAGE) return 1.0f / ((float)n * sc);
    if (t->t.kind == RT_TEX_NOISE) return 0.01f / (t->t.frequency * (len > 0 ? len : 1.0f));
    return 1e-3f / sc;
}

/* n + t ng with the least t >= 0 for which the unit vector along it has
 * at least lo of dir: ((b + t g) / |n + t ng|)^2 = lo^2 with b = n . dir,
 * g = ng . dir, a = n . ng, taking the larger root (the smaller one is
 * where the cosine is -lo).  Needs g > lo, which ng itself meets. */
static rt_vec3 bend_towards(rt_vec3 n, rt_vec3 ng, rt_vec3 dir, float lo)
{
    double b = v_dot(n, dir), g = v_dot(ng, dir), a = v_dot(n, ng), nn = v_dot(n, n);
    double A = g * g - (double)lo * lo, B = 2 * (b * g - (double)lo * lo * a), C = b * b - (double)lo * lo * nn;
    double disc = B * B - 4 * A * C, t;
    if (b >= lo * sqrt(nn)) return n;
    if (!(A > 0) || disc < 0) return ng;
    t = (-B + sqrt(disc)) / (2 * A);
    if (!(t > 0)) return n;
    n = v_madd(n, ng, (float)t);
    /* n opposite ng: the bend passes through zero, ng is the answer */
    return v_dot(n, n) > 1e-12f * (float)nn ? n : ng;
}

/* Bent towards ng until both ng and the viewer see its front by a cosine
 * of 0.01 or more (whitted.h, rt_scene_set_material_map).  The first
 * bend leaves n . ng >= 0.01 and the second only adds ng, which keeps it. */
rt_vec3 rti_texture_clamp_normal(rt_vec3 n, rt_vec3 ng, rt_vec3 view)
{
    const float lo = 0.01f;
    n = v_norm(bend_towards(n, ng, ng, lo));
    if (v_dot(ng, view) > lo) n = bend_towards(n, ng, view, lo);
    return v_norm(n);
}

/* The material of a hit with its maps applied (colours multiplied, the
 * shading normal bent); view points from the hit towards the viewer. */
void rti_texture_shade(const rt_scene *s, const hit_rec *hr, rt_hit *h, rt_vec3 view, rt_material *m)
{
    const material_maps *mm = &s->maps[h->material];
    surface_uv su;
    int k;
    rti_texture_surface(s, hr, h, &su);
    for (k = RT_MAP_AMBIENT; k <= RT_MAP_TRANSMISSIVE; k++) {
        rt_vec3 *field, c;
        if (mm->tex[k] < 0) continue;
        c = rti_texture_eval(&s->textures[mm->tex[k]], su.u, su.v, h->point);
        field = k == RT_MAP_AMBIENT ? &m->ambient : k == RT_MAP_DIFFUSE ? &m->diffuse : k == RT_MAP_SPECULAR
                ? &m->specular : k == RT_MAP_REFLECTIVE ? &m->reflective : &m->transmissive;
        *field = v_mul(*field, c);
    }
    if (mm->tex[RT_MAP_SHININESS] >= 0) {
        float f = rti_texture_eval(&s->textures[mm->tex[RT_MAP_SHININESS]], su.u, su.v, h->point).x;
        m->shininess *= f > 0 ? f : 0;
    }
    if (mm->tex[RT_MAP_BUMP] >= 0 || mm->tex[RT_MAP_NORMAL] >= 0) {
        rt_vec3 n = h->normal, cr = v_cross(su.dpdu, su.dpdv);
        float sign = v_dot(cr, n) < 0 ? -1.0f : 1.0f, area = v_len(cr);
        if (mm->tex[RT_MAP_BUMP] >= 0 && area > 0) {
            /* Blinn 1978: p' = p + h n, so n' ~ n + (h_u (n x p_v) + h_v (p_u x n)) / |p_u x p_v|
             * oriented like p_u x p_v; sign turns it to n's side. */
            const prim_texture *t = &s->textures[mm->tex[RT_MAP_BUMP]];
            float du = step_of(t, t->t.scale_u, t->t.width, su.dpdu), dv = step_of(t, t->t.scale_v, t->t.height, su.dpdv);
            float hu = (height(t, mm->bump, su.u + du, su.v, v_madd(h->point, su.dpdu, du)) -
                        height(t, mm->bump, su.u - du, su.v, v_madd(h->point, su.dpdu, -du))) / (2.0f * du);
            float hv = (height(t, mm->bump, su.u, su.v + dv, v_madd(h->point, su.dpdv, dv)) -
                        height(t, mm->bump, su.u, su.v - dv, v_madd(h->point, su.dpdv, -dv))) / (2.0f * dv);
            rt_vec3 d = v_add(v_scale(v_cross(n, su.dpdv), hu), v_scale(v_cross(su.dpdu, n), hv));
            n = v_norm(v_add(n, v_scale(d, sign / area)));
        }
        if (mm->tex[RT_MAP_NORMAL] >= 0) {
            /* Tangent space (dp/du, dp/dv, n), Gram-Schmidt from the surface. */
            rt_vec3 c = rti_texture_eval(&s->textures[mm->tex[RT_MAP_NORMAL]], su.u, su.v, h->point), t, b;
            t = v_madd(su.dpdu, n, -v_dot(su.dpdu, n));
            if (v_dot(t, t) > 0) {
                t = v_norm(t);
                b = v_madd(v_madd(su.dpdv, n, -v_dot(su.dpdv, n)), t, -v_dot(su.dpdv, t));
                b = v_dot(b, b) > 0 ? v_norm(b) : v_scale(v_cross(n, t), sign);
                n = v_norm(v_add(v_add(v_scale(t, mm->normal * (2 * c.x - 1)), v_scale(b, mm->normal * (2 * c.y - 1))),
                                 v_scale(n, 2 * c.z - 1)));
            }
        }
        if (v_finite(n)) h->normal = rti_texture_clamp_normal(n, h->geom_normal, view);
    }
}
