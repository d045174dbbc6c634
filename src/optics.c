/* optics.c -- mirror reflection, Snell refraction, Fresnel reflectance,
 * glossy lobes. */
#include "shade.h"

/* r = i - 2 (i.n) n */
rt_vec3 rti_optics_reflect(rt_vec3 i, rt_vec3 n)
{
    return optics_reflect(i, n);
}

/* Snell: eta = n1/n2, cos_t^2 = 1 - eta^2 (1 - cos_i^2); total internal
 * reflection when that is negative (sin^2 theta_t > 1). */
int rti_optics_refract(rt_vec3 i, rt_vec3 n, float eta, rt_vec3 *t)
{
    return optics_refract(i, n, eta, t);
}

/* Schlick 1994: R0 + (1 - R0)(1 - cos)^5, with cos taken on the rarer side
 * (the transmitted angle when leaving the denser medium).  Equal indices
 * are no boundary at all: R = 0, where the formula would still give
 * (1 - cos)^5 (an ior-1 sphere drew a rim up to 0.635 bright). */
float rti_optics_schlick(float cos_i, float n1, float n2)
{
    float r0 = (n1 - n2) / (n1 + n2), c = cos_i, x;
    if (n1 == n2) return 0.0f;
    r0 *= r0;
    if (n1 > n2) {
        float eta = n1 / n2, s2 = eta * eta * (1.0f - cos_i * cos_i);
        if (s2 >= 1.0f) return 1.0f;
        c = sqrtf(1.0f - s2);
    }
    x = 1.0f - c;
    return r0 + (1.0f - r0) * x * x * x * x * x;
}

/* The dielectric Fresnel equations, unpolarised: (Rs + Rp) / 2.  Equal
 * indices give R = 0 exactly (the equations' limit; computed, cos_t
 * rounds a little off cos_i and grazing rays would be 0 / 0). */
float rti_optics_fresnel_exact(float cos_i, float n1, float n2)
{
    double ci = cos_i, eta = (double)n1 / n2, s2 = eta * eta * (1.0 - ci * ci), ct, rs, rp;
    if (n1 == n2) return 0.0f;
    if (s2 >= 1.0) return 1.0f;
    ct = sqrt(1.0 - s2);
    rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct);
    rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct);
    return (float)(0.5 * (rs * rs + rp * rp));
}

/* An orthonormal frame (t, b, n) round unit n without a branch on n's
 * direction (Duff et al., "Building an Orthonormal Basis, Revisited",
 * JCGT 2017). */
void rti_optics_frame(rt_vec3 n, rt_vec3 *t, rt_vec3 *b)
{
    float sign = copysignf(1.0f, n.z), a = -1.0f / (sign + n.z), c = n.x * n.y * a;
    *t = v3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    *b = v3(c, sign + n.y * n.y * a, -n.y);
}

/* The Phong lobe p(d) = (e + 1) / (2 pi) cos^e(alpha) round unit axis n
 * (frame t, b): inverting its CDF, P(cos alpha <= c) = c^(e + 1), gives
 * cos alpha = u^(1 / (e + 1)), and the azimuth is 2 pi v (Lafortune and
 * Willems 1994; Shirley's sampling of a Phong lobe). */
rt_vec3 rti_optics_lobe(rt_vec3 n, rt_vec3 t, rt_vec3 b, float e, float u, float v)
{
    float ca = powf(u, 1.0f / (e + 1.0f)), sa = sqrtf(fmaxf(0.0f, 1.0f - ca * ca)), phi = 6.28318530718f * v;
    return v_norm(v_add(v_scale(n, ca), v_scale(v_add(v_scale(t, cosf(phi)), v_scale(b, sinf(phi))), sa)));
}
