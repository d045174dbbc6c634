/* check_accuracy.c -- the accuracy study's references are right, and the
 * renderer converges to them.
 *
 * The references (tools/accuracy/reference.c, softscene.c, compiled in
 * here) are checked against second methods: Gauss-Legendre quadrature of
 * the irradiance integral, brute-force visibility, supersampled coverage,
 * and the Fresnel equations' known values.  Then the renderer's area-light
 * estimate at 16 x 16 samples must stay within an error bound derived
 * from how a stratified estimator works (below). */
#include "check_util.h"
#include "accuracy/reference.c"
#include "accuracy/softscene.c"

#define PI_D 3.14159265358979323846

/* Gauss-Legendre on [a, b] split into panels. */
typedef struct { double x[16], w[16]; } gl_rule;

static gl_rule gl(void)
{
    gl_rule r;
    int i;
    for (i = 0; i < 16; i++) { r.x[i] = ref_gl16_node(i); r.w[i] = ref_gl16_weight(i); }
    return r;
}

/* Integrand of E: L cos_p cos_l / d^2 for a light point q of normal nl. */
static double kernel(ref_vec p, ref_vec n, ref_vec q, ref_vec nl)
{
    ref_vec d = ref_sub(q, p);
    double d2 = ref_dot(d, d), cp = ref_dot(n, d), cl = -ref_dot(nl, d);
    if (cp <= 0 || cl <= 0) return 0;
    return cp * cl / (d2 * d2);
}

/* E from a disk (centre c, normal -z, radius R) cut to dot(q - c, m) <= s,
 * integrated over the region itself: x = R sin(psi) along m, y across it
 * over the chord; smooth in (psi, t), so Gauss-Legendre is exact to 1e-12. */
static double disk_quadrature(ref_vec p, ref_vec n, ref_vec c, double R, ref_vec m, double s)
{
    gl_rule g = gl();
    ref_vec nl = ref_v(0, 0, -1), m2 = ref_cross(nl, m);
    double lo = -0.5 * PI_D, hi = s >= R ? 0.5 * PI_D : asin(s / R), sum = 0;
    int P = 24, i, j, a, b;
    for (a = 0; a < P; a++)
        for (i = 0; i < 16; i++) {
            double hp = (hi - lo) / P, psi = lo + (a + 0.5) * hp + 0.5 * hp * g.x[i];
            double x = R * sin(psi), half = R * cos(psi), wx = 0.5 * hp * g.w[i] * R * cos(psi);
            for (b = 0; b < 4; b++)
                for (j = 0; j < 16; j++) {
                    double t = -1 + (b + 0.5) * 0.5 + 0.25 * g.x[j], wy = 0.25 * g.w[j] * half;
                    ref_vec q = ref_add(c, ref_add(ref_scale(m, x), ref_scale(m2, t * half)));
                    sum += wx * wy * kernel(p, n, q, nl);
                }
        }
    return sum;
}

/* E from a convex polygon (normal nl), by fan triangles and the Duffy map
 * of the square onto each triangle (smooth, so Gauss-Legendre converges). */
static double polygon_quadrature(ref_vec p, ref_vec n, const ref_vec *v, int k, ref_vec nl)
{
    gl_rule g = gl();
    double sum = 0;
    int t, i, j, a, b, P = 6;
    for (t = 1; t + 1 < k; t++) {
        ref_vec e1 = ref_sub(v[t], v[0]), e2 = ref_sub(v[t + 1], v[0]);
        double area2 = ref_len(ref_cross(e1, e2));
        for (a = 0; a < P; a++)
            for (i = 0; i < 16; i++)
                for (b = 0; b < P; b++)
                    for (j = 0; j < 16; j++) {
                        double u = (a + 0.5 + 0.5 * g.x[i]) / P, w = (b + 0.5 + 0.5 * g.x[j]) / P;
                        ref_vec q = ref_add(v[0], ref_add(ref_scale(e1, u * (1 - w)), ref_scale(e2, u * w)));
                        sum += g.w[i] * g.w[j] / (4.0 * P * P) * u * area2 * kernel(p, n, q, nl);
                    }
    }
    return sum;
}

START_TEST(disk_formula_matches_quadrature)
{
    static const double cases[][3] = {{2, 0, 0.5}, {2, 0.7, 0.5}, {1, 1.3, 0.9}, {0.5, 0.2, 2}, {3, 5, 0.1}};
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double h = cases[i][0], rho = cases[i][1], R = cases[i][2];
        ref_vec p = ref_v(rho, 0, 0), n = ref_v(0, 0, 1), c = ref_v(0, 0, h), m = ref_v(1, 0, 0);
        double closed = ref_disk_parallel(h, rho, R, 1), quad = disk_quadrature(p, n, c, R, m, R);
        double contour = ref_disk_segment_irradiance(p, n, c, ref_v(0, 0, -1), R, m, R, 1);
        ck_assert_msg(fabs(closed - quad) < 1e-10 * quad, "case %d: closed %.15g quadrature %.15g", (int)i, closed, quad);
        ck_assert_msg(fabs(contour - quad) < 1e-10 * quad, "case %d: contour %.15g quadrature %.15g", (int)i, contour, quad);
    }
    /* Directly above: pi L R^2 / (h^2 + R^2). */
    ck_assert(fabs(ref_disk_parallel(2, 0, 0.5, 1) - PI_D * 0.25 / 4.25) < 1e-15);
}
END_TEST

START_TEST(disk_segment_matches_quadrature)
{
    static const double s[] = {-0.4, -0.1, 0.0, 0.23, 0.45};
    ref_vec c = ref_v(0.1, -0.2, 2), m = ref_v(cos(0.4), sin(0.4), 0);
    ref_vec p = ref_v(0.3, 0.5, 0), n = ref_v(0, 0, 1);
    size_t i;
    for (i = 0; i < sizeof s / sizeof s[0]; i++) {
        double a = ref_disk_segment_irradiance(p, n, c, ref_v(0, 0, -1), 0.5, m, s[i], 1);
        double b = disk_quadrature(p, n, c, 0.5, m, s[i]);
        ck_assert_msg(fabs(a - b) < 1e-10 * b + 1e-14, "s %g: contour %.15g quadrature %.15g", s[i], a, b);
    }
}
END_TEST

START_TEST(lambert_polygon_matches_quadrature)
{
    ref_vec sq[4], out[8], nl = ref_v(0, 0, -1);
    ref_vec ps[3], ns[3];
    int i, k;
    sq[0] = ref_v(-0.5, 0.5, 2); sq[1] = ref_v(0.5, 0.5, 2); sq[2] = ref_v(0.5, -0.5, 2); sq[3] = ref_v(-0.5, -0.5, 2);
    ps[0] = ref_v(0, 0, 0); ps[1] = ref_v(1.2, -0.4, 0); ps[2] = ref_v(-0.3, 0.2, 1.5);
    ns[0] = ref_v(0, 0, 1); ns[1] = ref_v(0, 0, 1); ns[2] = ref_v(0.1, 0, 0.99498743710662);
    for (i = 0; i < 3; i++) {
        double a = ref_polygon_irradiance(ps[i], ns[i], sq, 4, 1), b = polygon_quadrature(ps[i], ns[i], sq, 4, nl);
        ck_assert_msg(fabs(a - b) < 1e-9 * b, "point %d: Lambert %.15g quadrature %.15g", i, a, b);
    }
    /* Clipped by an oblique half-plane: still Lambert's formula on the rest. */
    k = ref_clip_halfspace(sq, 4, ref_v(cos(0.5), sin(0.5), 0), 0.2, out);
    ck_assert_int_eq(k, 5);
    ck_assert(fabs(ref_polygon_irradiance(ps[1], ns[1], out, k, 1) - polygon_quadrature(ps[1], ns[1], out, k, nl)) <
              1e-9);
}
END_TEST

/* Brute force for the soft scene: a 1500 x 1500 midpoint grid over the
 * light, each point's visibility decided by intersecting the segment with
 * the occluder's plane (no projection formula).  Edge cells make the
 * error about (cells cut) / n ~ 2 / 1500 of E. */
static double brute_irradiance(int kind, int occluder, ref_vec p)
{
    ref_vec e0, m, n = ref_v(0, 0, 1), nl = ref_v(0, 0, -1);
    double zo, zl, R, sum = 0;
    int i, j, M = 1500;
    soft_geometry(occluder, &e0, &m, &zo, &zl, &R);
    for (j = 0; j < M; j++)
        for (i = 0; i < M; i++) {
            double u = (i + 0.5) / M, v = (j + 0.5) / M, dA;
            ref_vec q, x;
            if (kind == SOFT_RECT) {
                q = ref_v(-0.5 + u, 0.5 - v, zl);
                dA = 1.0 / ((double)M * M);
            } else {
                q = ref_v((2 * u - 1) * R, (2 * v - 1) * R, zl);
                if (hypot(q.x, q.y) > R) continue;
                dA = 4 * R * R / ((double)M * M);
            }
            if (occluder) {
                double t = (zo - p.z) / (q.z - p.z);
                x = ref_add(p, ref_scale(ref_sub(q, p), t));
                if (ref_dot(ref_sub(x, e0), m) > 0) continue;
            }
            sum += kernel(p, n, q, nl) * dA;
        }
    return sum;
}

START_TEST(soft_scene_reference_matches_brute_force)
{
    static const double pts[][2] = {{0.0, 0.0}, {0.25, -0.3}, {-0.2, 0.4}};
    int kind, occ;
    size_t i;
    for (kind = SOFT_RECT; kind <= SOFT_DISK; kind++)
        for (occ = SOFT_OPEN; occ <= SOFT_EDGE30; occ++)
            for (i = 0; i < 3; i++) {
                ref_vec p = ref_v(pts[i][0], pts[i][1], 0);
                double a = soft_irradiance(kind, occ, p), b = brute_irradiance(kind, occ, p);
                ck_assert_msg(fabs(a - b) < 4e-3 * soft_irradiance(kind, SOFT_OPEN, p),
                              "kind %d occluder %d point %d: reference %.8g brute force %.8g", kind, occ, (int)i, a, b);
            }
}
END_TEST

/* The pixel mapping the reference assumes is the camera's: the pixel
 * centre ray hits the plane where soft_pixel_point says. */
START_TEST(soft_pixel_point_is_the_camera_ray)
{
    rt_camera cam = {0};
    int i, j;
    soft_camera(&cam);
    for (j = 0; j < 24; j += 5)
        for (i = 0; i < 24; i += 7) {
            rt_ray r;
            ref_vec p = soft_pixel_point(24, 24, i, j);
            double t;
            ck_assert_int_eq(rt_camera_ray(&cam, 24, 24, (float)i + 0.5f, (float)j + 0.5f, &r, NULL), RT_OK);
            t = -(double)r.origin.z / r.dir.z;
            ck_assert(fabs(r.origin.x + t * r.dir.x - p.x) < 1e-5 && fabs(r.origin.y + t * r.dir.y - p.y) < 1e-5);
        }
}
END_TEST

/* Exact coverage against 32 x 32 = 1024 supersamples: the two can differ
 * only in the sub-cells the circle passes through, by at most their area,
 * so |difference| <= cells cut / 1024. */
START_TEST(coverage_matches_supersampling)
{
    double cx = 32.0, cy = 32.0, R = 17.95, total = 0;
    int i, j, a, b, edge = 0;
    for (j = 8; j < 56; j++)
        for (i = 8; i < 56; i++) {
            double exact = ref_circle_rect_area(cx, cy, R, i, j, i + 1, j + 1), in = 0;
            int cut = 0;
            for (b = 0; b < 32; b++)
                for (a = 0; a < 32; a++) {
                    double x0 = i + a / 32.0, y0 = j + b / 32.0, x1 = x0 + 1 / 32.0, y1 = y0 + 1 / 32.0;
                    double xn = fmax(x0, fmin(cx, x1)) - cx, yn = fmax(y0, fmin(cy, y1)) - cy;
                    double xf = fmax(fabs(x0 - cx), fabs(x1 - cx)), yf = fmax(fabs(y0 - cy), fabs(y1 - cy));
                    double mx = (x0 + x1) / 2 - cx, my = (y0 + y1) / 2 - cy;
                    if (mx * mx + my * my < R * R) in += 1 / 1024.0;
                    if (xn * xn + yn * yn < R * R && xf * xf + yf * yf > R * R) cut++;
                }
            ck_assert_msg(fabs(exact - in) <= cut / 1024.0 + 1e-12, "pixel %d,%d: exact %.6f sampled %.6f cut %d", i,
                          j, exact, in, cut);
            if (exact > 0 && exact < 1) edge++;
            total += exact;
        }
    ck_assert_int_gt(edge, 100);
    ck_assert(fabs(total - PI_D * R * R) < 1e-9);
    /* An off-centre circle crossing a pixel, against the half-disk area. */
    ck_assert(fabs(ref_circle_rect_area(0, 0, 1, 0, -2, 2, 2) - PI_D / 2) < 1e-14);
    ck_assert(fabs(ref_circle_rect_area(0, 0, 1, 0, 0, 2, 2) - PI_D / 4) < 1e-14);
}
END_TEST

/* A convex polygon's pixel coverage against 1024 supersamples: a cell is
 * counted as cut unless its corners are all inside, or all outside one
 * edge's line. */
START_TEST(polygon_coverage_matches_supersampling)
{
    ref_vec tri[3];
    int i, j, a, b, e, k, edge = 0;
    double total = 0;
    tri[0] = ref_v(8.3, 10.7, 0); tri[1] = ref_v(56.2, 12.1, 0); tri[2] = ref_v(10.1, 55.6, 0);
    for (j = 0; j < 64; j++)
        for (i = 0; i < 64; i++) {
            double exact = ref_polygon_rect_area(tri, 3, i, j, i + 1, j + 1), in = 0;
            int cut = 0;
            for (b = 0; b < 32; b++)
                for (a = 0; a < 32; a++) {
                    double x0 = i + a / 32.0, y0 = j + b / 32.0, h = 1 / 32.0;
                    int inside_all = 1, outside_one = 0, mid_in = 1;
                    for (e = 0; e < 3; e++) {
                        ref_vec p = tri[e], q = tri[(e + 1) % 3];
                        int out = 0;
                        double sm = (q.x - p.x) * (y0 + h / 2 - p.y) - (q.y - p.y) * (x0 + h / 2 - p.x);
                        /* The triangle runs clockwise in y-down pixels: inside is s > 0. */
                        if (sm <= 0) mid_in = 0;
                        for (k = 0; k < 4; k++) {
                            double x = x0 + (k & 1) * h, y = y0 + (k >> 1) * h;
                            double sc = (q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x);
                            if (sc <= 0) { inside_all = 0; out++; }
                        }
                        if (out == 4) outside_one = 1;
                    }
                    if (mid_in) in += 1 / 1024.0;
                    if (!inside_all && !outside_one) cut++;
                }
            ck_assert_msg(fabs(exact - in) <= cut / 1024.0 + 1e-12, "pixel %d,%d: exact %.6f sampled %.6f cut %d", i,
                          j, exact, in, cut);
            if (exact > 0 && exact < 1) edge++;
            total += exact;
        }
    ck_assert_int_gt(edge, 100);
    /* Shoelace of the whole triangle. */
    ck_assert(fabs(total - 0.5 * fabs((56.2 - 8.3) * (55.6 - 10.7) - (10.1 - 8.3) * (12.1 - 10.7))) < 1e-9);
}
END_TEST

/* The tent-weighted coverage against 1024 supersamples of the 2 x 2
 * footprint: cell error <= its weight (tent at its centre + slope bound)
 * times its area when the circle cuts it. */
START_TEST(tent_coverage_matches_supersampling)
{
    static const double px[][2] = {{50.5, 32.5}, {45.5, 45.5}, {32.5, 14.5}, {14.5, 30.5}};
    double cx = 32.0, cy = 32.0, R = 17.95;
    size_t k;
    int a, b;
    for (k = 0; k < 4; k++) {
        double exact = ref_circle_tent(cx, cy, R, px[k][0], px[k][1]), sum = 0, bound = 0, h = 2.0 / 32;
        for (b = 0; b < 32; b++)
            for (a = 0; a < 32; a++) {
                double x = px[k][0] - 1 + (a + 0.5) * h, y = px[k][1] - 1 + (b + 0.5) * h;
                double w = (1 - fabs(x - px[k][0])) * (1 - fabs(y - px[k][1]));
                double dc = hypot(x - cx, y - cy);
                if (dc < R) sum += w * h * h;
                /* Weight error within a cell is <= h (slope 1 per axis). */
                if (fabs(dc - R) < h * 0.7072) bound += (w + h) * h * h;
                else if (dc < R) bound += h * h * h; /* smooth weight: midpoint error */
            }
        ck_assert_msg(fabs(exact - sum) <= bound, "pixel %g,%g: exact %.6f sampled %.6f bound %.6f", px[k][0],
                      px[k][1], exact, sum, bound);
        ck_assert(exact > 0 && exact < 1);
    }
    /* Fully inside: the tent integrates to 1. */
    ck_assert(fabs(ref_circle_tent(cx, cy, R, 32.5, 32.5) - 1) < 1e-9);
}
END_TEST

START_TEST(fresnel_reference_known_values)
{
    static const double ior[] = {1.333, 1.5, 2.419};
    size_t i;
    for (i = 0; i < 3; i++) {
        double n = ior[i], r0 = ((n - 1) / (n + 1)) * ((n - 1) / (n + 1));
        double tb = atan(n), rs = (1 - n * n) / (1 + n * n), ti, tt;
        ck_assert(fabs(ref_fresnel(1, 1, n) - r0) < 1e-15);
        ck_assert(fabs(ref_fresnel(1, n, 1) - r0) < 1e-15);
        /* Brewster: Rp = 0, so F = Rs / 2 = ((1 - n^2) / (1 + n^2))^2 / 2. */
        ck_assert(fabs(ref_fresnel(cos(tb), 1, n) - 0.5 * rs * rs) < 1e-12);
        /* Reciprocity: entering at ti equals leaving at the refracted tt. */
        for (ti = 0.05; ti < 1.5; ti += 0.1) {
            tt = asin(sin(ti) / n);
            ck_assert(fabs(ref_fresnel(cos(ti), 1, n) - ref_fresnel(cos(tt), n, 1)) < 1e-12);
        }
        /* Total internal reflection past the critical angle; grazing = 1. */
        ck_assert(ref_fresnel(cos(asin(1 / n) + 1e-6), n, 1) == 1);
        ck_assert(fabs(ref_fresnel(1e-9, 1, n) - 1) < 1e-6);
    }
}
END_TEST

/* ---- the renderer converges to the analytic irradiance.
 *
 * Grid and jitter put one sample in each of the n = N^2 equal-area strata
 * of the light's unit square (the rectangle's affine map, the disk's
 * equal-area concentric map).  A stratum's sample then errs from the
 * stratum's mean by at most its oscillation: its full weight (A/n) f_max
 * if the shadow edge cuts it, else (A/n) G diam, with f = L h^2 / d^4 <=
 * L / h^2 and |grad f| <= G = 4 (0.2588) L / h^3 (maximum of rho / d^6 at
 * rho = h / sqrt 5), diam the stratum's diameter on the light (the
 * concentric map's Jacobian has norm <= 2 R sqrt(1 + pi^2/8) in u, v).  Summed:
 *   |E_N - E| <= (A/n) (n_cut L/h^2 + (n - n_cut) G diam)   (grid, jitter)
 * and, as the jittered errors are independent with variance <= osc^2/4,
 *   E[(E_N - E)^2] <= (A/n)^2 (n_cut (L/h^2)^2 + (n - n_cut) (G diam)^2) / 4
 * which bounds the RMSE over the pixels for jitter; Halton (2,3) at
 * n = 2^8 stratifies u into 256 and v into 243 intervals and is held to
 * the jittered bound too.  Sobol' points 0..2^8-1 are a (0,8,2)-net, and
 * Owen scrambling keeps that: one point in each 1/16 x 1/16 stratum, so
 * the hard bound holds for Sobol' exactly as for jitter (and the RMSE
 * bound is applied as for Halton).  n_cut is counted per pixel by testing each
 * stratum's boundary (8 points per side) for a change of visibility. */
#define CONV_W 24
#define CONV_N 16

static void unit_to_light(int kind, double R, double zl, double u, double v, ref_vec *q)
{
    if (kind == SOFT_RECT) { *q = ref_v(-0.5 + u, 0.5 - v, zl); return; }
    {
        /* Shirley and Chiu 1997 concentric map, as whitted.h's disk sampling. */
        double a = 2 * u - 1, b = 2 * v - 1, r, phi;
        if (a == 0 && b == 0) { *q = ref_v(0, 0, zl); return; }
        if (fabs(a) > fabs(b)) { r = a; phi = PI_D / 4 * (b / a); }
        else { r = b; phi = PI_D / 2 - PI_D / 4 * (a / b); }
        *q = ref_v(R * r * cos(phi), R * r * sin(phi), zl);
    }
}

static int visible(int occluder, ref_vec p, ref_vec q)
{
    ref_vec e0, m;
    double zo, zl, R, t;
    if (!occluder) return 1;
    soft_geometry(occluder, &e0, &m, &zo, &zl, &R);
    t = (zo - p.z) / (q.z - p.z);
    return ref_dot(ref_sub(ref_add(p, ref_scale(ref_sub(q, p), t)), e0), m) <= 0;
}

static int strata_cut(int kind, int occluder, ref_vec p)
{
    ref_vec e0, m;
    double zo, zl, R;
    int i, j, k, cut = 0;
    if (!occluder) return 0;
    soft_geometry(occluder, &e0, &m, &zo, &zl, &R);
    for (j = 0; j < CONV_N; j++)
        for (i = 0; i < CONV_N; i++) {
            int seen[2] = {0, 0};
            for (k = 0; k < 32; k++) {
                double s = (k % 8) / 8.0, u, v;
                ref_vec q;
                switch (k / 8) {
                case 0: u = i + s; v = j; break;
                case 1: u = i + 1; v = j + s; break;
                case 2: u = i + 1 - s; v = j + 1; break;
                default: u = i; v = j + 1 - s; break;
                }
                unit_to_light(kind, R, zl, u / CONV_N, v / CONV_N, &q);
                seen[visible(occluder, p, q)] = 1;
            }
            cut += seen[0] && seen[1];
        }
    return cut;
}

START_TEST(renderer_converges_to_irradiance)
{
    static double ref[CONV_W * CONV_W * 3];
    static float px[CONV_W * CONV_W * 3];
    static const char *names[] = {"grid", "jitter", "halton", "sobol"};
    rt_image img;
    rt_camera cam = {0};
    int kind, occ, smp, i, j;
    img.width = img.height = CONV_W;
    img.pixels = px;
    soft_camera(&cam);
    for (kind = SOFT_RECT; kind <= SOFT_DISK; kind++)
        for (occ = SOFT_OPEN; occ <= SOFT_EDGE30; occ++) {
            rt_scene *s = test_scene(4);
            ref_vec e0, m;
            double zo, zl, R, area, diam, G, fmax, bound[CONV_W * CONV_W], var = 0;
            int n = CONV_N * CONV_N;
            ck_assert_int_eq(soft_build(s, kind, occ), RT_OK);
            ck_assert_int_eq(rt_scene_commit(s), RT_OK);
            soft_reference(kind, occ, CONV_W, CONV_W, ref, NULL);
            soft_geometry(occ, &e0, &m, &zo, &zl, &R);
            area = 1; /* both lights have unit area */
            diam = kind == SOFT_RECT ? sqrt(2.0) / CONV_N : 2 * R * sqrt(1 + PI_D * PI_D / 8) * sqrt(2.0) / CONV_N;
            G = 4 * 0.2588 / (zl * zl * zl);
            fmax = 1 / (zl * zl);
            for (j = 0; j < CONV_W; j++)
                for (i = 0; i < CONV_W; i++) {
                    int cut = strata_cut(kind, occ, soft_pixel_point(CONV_W, CONV_W, i, j));
                    bound[j * CONV_W + i] = area / n * (cut * fmax + (n - cut) * G * diam);
                    var += (area / n) * (area / n) * (cut * fmax * fmax + (n - cut) * G * G * diam * diam) / 4;
                }
            var /= CONV_W * CONV_W;
            for (smp = RT_SAMPLE_GRID; smp <= RT_SAMPLE_SOBOL; smp++) {
                rt_settings st;
                double sum = 0, worst = 0;
                int k;
                rt_settings_default(&st);
                st.max_depth = 0;
                st.light_samples = CONV_N;
                st.light_sampling = smp;
                ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
                for (k = 0; k < CONV_W * CONV_W; k++) {
                    double d = fabs(px[3 * k] - ref[3 * k]);
                    sum += d * d;
                    if (smp != RT_SAMPLE_HALTON)
                        ck_assert_msg(d <= bound[k] + 1e-6, "%s kind %d occluder %d pixel %d: error %.3g > bound %.3g",
                                      names[smp], kind, occ, k, d, bound[k]);
                    if (d > worst) worst = d;
                }
                /* The grid is deterministic: only its hard bound applies. */
                if (smp != RT_SAMPLE_GRID)
                    ck_assert_msg(sqrt(sum / (CONV_W * CONV_W)) <= 2 * sqrt(var) + 1e-6,
                                  "%s kind %d occluder %d: RMSE %.3g > 2 x bound %.3g", names[smp], kind, occ,
                                  sqrt(sum / (CONV_W * CONV_W)), sqrt(var));
                (void)worst;
            }
        }
}
END_TEST

/* ---- the Sobol' sampler against the others, on the closed-form
 * references (no renderer output is a reference).
 *
 * Edge0's shadow edge is parallel to the square's v edge, so visibility
 * is a step in u alone.  Jitter puts N = 8 samples in each u column, so
 * the step is resolved to 1/N in u (error O(N^-1.5)); Halton's base-2 u
 * and Sobol's first dimension put one of the n = 64 points in each 1/64
 * interval of u (O(1/n)), and Sobol' is in addition a (0,6,2)-net, so the
 * smooth part of the integrand is integrated better than by Halton's
 * (2,3) points.  Measured at 64 x 64: jitter 3.0e-3, Halton 1.4e-3,
 * Sobol' 1.1e-3, stable to a few per cent over image sizes 32..72. */
static double soft_rmse(const rt_scene *s, int kind, int occ, int smp, int n, int w)
{
    static double ref[64 * 64 * 3];
    static unsigned char pen[64 * 64];
    static float px[64 * 64 * 3];
    rt_image img;
    rt_camera cam = {0};
    rt_settings st;
    double sum = 0;
    int k, count = 0;
    ck_assert_int_le(w, 64);
    img.width = img.height = w;
    img.pixels = px;
    soft_camera(&cam);
    soft_reference(kind, occ, w, w, ref, pen);
    rt_settings_default(&st);
    st.max_depth = 0;
    st.light_samples = n;
    st.light_sampling = smp;
    ck_assert_int_eq(rt_render(s, &cam, &st, &img, NULL), RT_OK);
    for (k = 0; k < w * w; k++)
        if (occ == SOFT_OPEN || pen[k]) {
            double d = px[3 * k] - ref[3 * k];
            sum += d * d;
            count++;
        }
    ck_assert_int_gt(count, 50);
    return sqrt(sum / count);
}

START_TEST(sobol_beats_jitter_and_halton_on_aligned_penumbra)
{
    rt_scene *s = test_scene(4);
    double e[RT_SAMPLE_SOBOL + 1];
    int smp;
    ck_assert_int_eq(soft_build(s, SOFT_RECT, SOFT_EDGE0), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    for (smp = RT_SAMPLE_JITTER; smp <= RT_SAMPLE_SOBOL; smp++) e[smp] = soft_rmse(s, SOFT_RECT, SOFT_EDGE0, smp, 8, 64);
    ck_assert_msg(e[RT_SAMPLE_SOBOL] < e[RT_SAMPLE_JITTER] && e[RT_SAMPLE_SOBOL] < e[RT_SAMPLE_HALTON],
                  "penumbra RMSE at 8 x 8: sobol %.3g, jitter %.3g, halton %.3g", e[RT_SAMPLE_SOBOL],
                  e[RT_SAMPLE_JITTER], e[RT_SAMPLE_HALTON]);
}
END_TEST

/* Open square light (smooth integrand): jittered sampling's RMSE falls as
 * n^-1 = N^-2 (stratified, 2-D), an Owen-scrambled net's as
 * n^-1.5 (log n)^1/2 ~ N^-3 (Owen 1997).  The slope of log RMSE against
 * log N is fitted over N = 4, 8, 16 (n = 2^4, 2^6, 2^8: Sobol' nets);
 * measured -2.0 and -2.95.  The margin 0.5 is half the predicted gap. */
static double fitted_slope(const rt_scene *s, int smp)
{
    static const int ns[] = {4, 8, 16};
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int i;
    for (i = 0; i < 3; i++) {
        double x = log((double)ns[i]), y = log(soft_rmse(s, SOFT_RECT, SOFT_OPEN, smp, ns[i], 32));
        sx += x; sy += y; sxx += x * x; sxy += x * y;
    }
    return (3 * sxy - sx * sy) / (3 * sxx - sx * sx);
}

START_TEST(sobol_converges_faster_than_jitter_on_open_light)
{
    rt_scene *s = test_scene(4);
    double sj, ss;
    ck_assert_int_eq(soft_build(s, SOFT_RECT, SOFT_OPEN), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    sj = fitted_slope(s, RT_SAMPLE_JITTER);
    ss = fitted_slope(s, RT_SAMPLE_SOBOL);
    ck_assert_msg(sj > -2.3 && sj < -1.7, "jitter slope %.3f, theory -2", sj);
    ck_assert_msg(ss < sj - 0.5, "sobol slope %.3f not steeper than jitter's %.3f by 0.5", ss, sj);
    /* And lower error, not only a steeper line, from N = 4 on. */
    ck_assert(soft_rmse(s, SOFT_RECT, SOFT_OPEN, RT_SAMPLE_SOBOL, 4, 32) <
              soft_rmse(s, SOFT_RECT, SOFT_OPEN, RT_SAMPLE_JITTER, 4, 32));
}
END_TEST

static Suite *accuracy_suite(void)
{
    Suite *s = suite_create("accuracy");
    TCase *t = tcase_create("references");
    TCase *r = tcase_create("renderer");
    tcase_add_test(t, disk_formula_matches_quadrature);
    tcase_add_test(t, disk_segment_matches_quadrature);
    tcase_add_test(t, lambert_polygon_matches_quadrature);
    tcase_add_test(t, soft_scene_reference_matches_brute_force);
    tcase_add_test(t, soft_pixel_point_is_the_camera_ray);
    tcase_add_test(t, coverage_matches_supersampling);
    tcase_add_test(t, polygon_coverage_matches_supersampling);
    tcase_add_test(t, tent_coverage_matches_supersampling);
    tcase_add_test(t, fresnel_reference_known_values);
    tcase_add_test(r, renderer_converges_to_irradiance);
    tcase_add_test(r, sobol_beats_jitter_and_halton_on_aligned_penumbra);
    tcase_add_test(r, sobol_converges_faster_than_jitter_on_open_light);
    tcase_set_timeout(t, 60);
    tcase_set_timeout(r, 60);
    suite_add_tcase(s, t);
    suite_add_tcase(s, r);
    return s;
}

RUN_SUITE(accuracy_suite)
