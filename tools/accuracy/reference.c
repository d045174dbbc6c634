/* reference.c -- the accuracy study's references, in double and without
 * the renderer (see reference.h for what each one is). */
#include <math.h>
#include <stdlib.h>
#include "reference.h"

#define PI 3.14159265358979323846

ref_vec ref_v(double x, double y, double z)
{
    ref_vec r;
    r.x = x; r.y = y; r.z = z;
    return r;
}
ref_vec ref_sub(ref_vec a, ref_vec b) { return ref_v(a.x - b.x, a.y - b.y, a.z - b.z); }
ref_vec ref_add(ref_vec a, ref_vec b) { return ref_v(a.x + b.x, a.y + b.y, a.z + b.z); }
ref_vec ref_scale(ref_vec a, double s) { return ref_v(a.x * s, a.y * s, a.z * s); }
ref_vec ref_cross(ref_vec a, ref_vec b)
{
    return ref_v(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
double ref_dot(ref_vec a, ref_vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double ref_len(ref_vec a) { return sqrt(ref_dot(a, a)); }

/* Lambert's edge term: the angle edge (a, b) subtends at p, projected on
 * n through the edge plane's normal.  atan2 keeps small angles exact. */
static double edge_term(ref_vec p, ref_vec n, ref_vec a, ref_vec b)
{
    ref_vec ra = ref_sub(a, p), rb = ref_sub(b, p), c = ref_cross(ra, rb);
    double lc = ref_len(c);
    if (lc == 0) return 0;
    return atan2(lc, ref_dot(ra, rb)) * ref_dot(n, c) / lc;
}

double ref_polygon_irradiance(ref_vec p, ref_vec n, const ref_vec *v, int count, double L)
{
    double sum = 0;
    int i;
    for (i = 0; i < count; i++) sum += edge_term(p, n, v[i], v[(i + 1) % count]);
    return 0.5 * L * fabs(sum);
}

/* Sutherland and Hodgman 1974, one plane. */
int ref_clip_halfspace(const ref_vec *v, int count, ref_vec m, double s, ref_vec *out)
{
    int i, k = 0;
    for (i = 0; i < count; i++) {
        ref_vec a = v[i], b = v[(i + 1) % count];
        double da = ref_dot(a, m) - s, db = ref_dot(b, m) - s;
        if (da <= 0) out[k++] = a;
        if ((da < 0 && db > 0) || (da > 0 && db < 0))
            out[k++] = ref_add(a, ref_scale(ref_sub(b, a), da / (da - db)));
    }
    return k;
}

/* Gauss-Legendre nodes on [-1, 1] by Newton's method on P_n (so no table
 * of constants can be mistyped). */
static void gauss_legendre(int n, double *x, double *w)
{
    int i, j, it;
    for (i = 0; i < n; i++) {
        double z = cos(PI * (i + 0.75) / (n + 0.5)), p0 = 1, p1 = 0, dp = 1;
        for (it = 0; it < 100; it++) {
            double z1 = z;
            p0 = 1; p1 = 0;
            for (j = 1; j <= n; j++) {
                double p2 = p1;
                p1 = p0;
                p0 = ((2.0 * j - 1) * z * p1 - (j - 1.0) * p2) / j;
            }
            dp = n * (z * p0 - p1) / (z * z - 1);
            z = z1 - p0 / dp;
            if (fabs(z - z1) < 1e-15) break;
        }
        p0 = 1; p1 = 0;
        for (j = 1; j <= n; j++) {
            double p2 = p1;
            p1 = p0;
            p0 = ((2.0 * j - 1) * z * p1 - (j - 1.0) * p2) / j;
        }
        dp = n * (z * p0 - p1) / (z * z - 1);
        x[i] = z;
        w[i] = 2 / ((1 - z * z) * dp * dp);
    }
}

double ref_gl16_node(int i)
{
    double x[16], w[16];
    gauss_legendre(16, x, w);
    return x[i & 15];
}

double ref_gl16_weight(int i)
{
    double x[16], w[16];
    gauss_legendre(16, x, w);
    return w[i & 15];
}

double ref_disk_segment_irradiance(ref_vec p, ref_vec n, ref_vec c, ref_vec a, double R, ref_vec m,
                                   double s, double L)
{
    enum { PANELS = 32 };
    double x[16], w[16], alpha, lo, hi, h, sum = 0;
    ref_vec m2 = ref_cross(a, m);
    int k, i;
    if (s <= -R) return 0;
    alpha = s >= R ? 0 : acos(s / R);
    lo = alpha;
    hi = 2 * PI - alpha;
    gauss_legendre(16, x, w);
    h = (hi - lo) / PANELS;
    for (k = 0; k < PANELS; k++) {
        double mid = lo + (k + 0.5) * h;
        for (i = 0; i < 16; i++) {
            double phi = mid + 0.5 * h * x[i], cp = cos(phi), sp = sin(phi);
            ref_vec r = ref_sub(ref_add(c, ref_add(ref_scale(m, R * cp), ref_scale(m2, R * sp))), p);
            ref_vec dr = ref_add(ref_scale(m, -R * sp), ref_scale(m2, R * cp));
            sum += 0.5 * h * w[i] * ref_dot(n, ref_cross(r, dr)) / ref_dot(r, r);
        }
    }
    if (alpha > 0) {
        /* The chord closes the contour: from the arc's end back to its start. */
        ref_vec q0 = ref_add(c, ref_add(ref_scale(m, R * cos(lo)), ref_scale(m2, R * sin(lo))));
        ref_vec q1 = ref_add(c, ref_add(ref_scale(m, R * cos(hi)), ref_scale(m2, R * sin(hi))));
        sum += edge_term(p, n, q1, q0);
    }
    return 0.5 * L * fabs(sum);
}

double ref_disk_parallel(double h, double rho, double R, double L)
{
    double x = h * h + rho * rho - R * R, t = h * h + rho * rho + R * R;
    double q = sqrt(t * t - 4 * rho * rho * R * R);
    /* 1 - x/q = (q^2 - x^2) / (q (q + x)) and q^2 - x^2 = 4 R^2 h^2. */
    if (x >= 0) return 2 * PI * L * R * R * h * h / (q * (q + x));
    return 0.5 * PI * L * (1 - x / q);
}

float ref_disk_parallel_float(float h, float rho, float R, float L)
{
    float x = h * h + rho * rho - R * R, t = h * h + rho * rho + R * R;
    float q = sqrtf(t * t - 4 * rho * rho * R * R);
    return 0.5f * (float)PI * L * (1.0f - x / q);
}

/* Adaptive Simpson (Lyness 1969) with Richardson's correction. */
static double simpson_rec(double (*f)(double, void *), void *ud, double a, double b, double fa, double fm,
                          double fb, double whole, double tol, int depth)
{
    double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
    double flm = f(lm, ud), frm = f(rm, ud);
    double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
    double d = left + right - whole;
    /* The tolerance halves per level but never below rounding. */
    if (depth <= 0 || fabs(d) <= 15 * tol || tol < 1e-15 * fabs(whole)) return left + right + d / 15;
    return simpson_rec(f, ud, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1) +
           simpson_rec(f, ud, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1);
}

double ref_simpson(double (*f)(double, void *), void *ud, double a, double b, double tol)
{
    double fa = f(a, ud), fb = f(b, ud), fm = f(0.5 * (a + b), ud);
    return simpson_rec(f, ud, a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), tol, 40);
}

/* Area under the upper half-circle s(t) = sqrt(R^2 - t^2) from -R to x. */
static double half_disk_area(double R, double x)
{
    double s;
    if (x <= -R) return 0;
    if (x >= R) return 0.5 * PI * R * R;
    s = sqrt(R * R - x * x);
    return 0.5 * (x * s + R * R * asin(x / R)) + 0.25 * PI * R * R;
}

/* Area of the disk (centre 0, radius R) with X <= x and Y <= y. */
static double quadrant_area(double R, double x, double y)
{
    double w, a0, a1;
    if (y <= -R || x <= -R) return 0;
    if (x > R) x = R;
    if (y >= R) return 2 * half_disk_area(R, x);
    w = sqrt(R * R - y * y);
    /* Where |t| < w the column is cut at y: length y + s(t); elsewhere it
     * is whole (y >= 0) or empty (y < 0). */
    a0 = x < -w ? x : -w;
    a1 = x < w ? x : w;
    if (y >= 0) {
        double whole = 2 * half_disk_area(R, a0);
        if (x > w) whole += 2 * (half_disk_area(R, x) - half_disk_area(R, w));
        if (a1 > -w) whole += y * (a1 + w) + half_disk_area(R, a1) - half_disk_area(R, -w);
        return whole;
    }
    if (a1 <= -w) return 0;
    return y * (a1 + w) + half_disk_area(R, a1) - half_disk_area(R, -w);
}

double ref_circle_rect_area(double cx, double cy, double R, double x0, double y0, double x1, double y1)
{
    x0 -= cx; x1 -= cx; y0 -= cy; y1 -= cy;
    return quadrant_area(R, x1, y1) - quadrant_area(R, x0, y1) - quadrant_area(R, x1, y0) +
           quadrant_area(R, x0, y0);
}

/* Antiderivative of the unit tent, 0 at -1 and 1 at +1. */
static double tent_cdf(double t)
{
    if (t <= -1) return 0;
    if (t <= 0) return 0.5 * (t + 1) * (t + 1);
    if (t <= 1) return 1 - 0.5 * (1 - t) * (1 - t);
    return 1;
}

typedef struct { double cx, cy, R, px, py; } tent_ctx;

/* Integrand in theta with x = cx + R sin(theta): smooth at the circle's
 * left and right ends, where dx/dtheta vanishes like the chord. */
static double tent_column(double th, void *ud)
{
    const tent_ctx *t = (const tent_ctx *)ud;
    double x = t->cx + t->R * sin(th), half = t->R * cos(th), wx = 1 - fabs(x - t->px);
    if (wx <= 0 || half <= 0) return 0;
    return wx * (tent_cdf(t->cy + half - t->py) - tent_cdf(t->cy - half - t->py)) * t->R * cos(th);
}

static int cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

double ref_circle_tent(double cx, double cy, double R, double px, double py)
{
    tent_ctx t;
    double lo = px - 1 > cx - R ? px - 1 : cx - R, hi = px + 1 < cx + R ? px + 1 : cx + R;
    double cut[10], sum = 0;
    int n = 0, k, i;
    if (lo >= hi) return 0;
    t.cx = cx; t.cy = cy; t.R = R; t.px = px; t.py = py;
    /* Split where the integrand has kinks, so every piece is smooth: the
     * tent's peak, and where the chord's ends cross py - 1, py, py + 1. */
    cut[n++] = lo;
    cut[n++] = hi;
    if (px > lo && px < hi) cut[n++] = px;
    for (k = -1; k <= 1; k++) {
        double dy = py + k - cy, w2 = R * R - dy * dy;
        if (w2 > 0) {
            double w = sqrt(w2);
            if (cx - w > lo && cx - w < hi) cut[n++] = cx - w;
            if (cx + w > lo && cx + w < hi) cut[n++] = cx + w;
        }
    }
    qsort(cut, (size_t)n, sizeof cut[0], cmp_dbl);
    for (i = 0; i + 1 < n; i++) {
        double a = asin((cut[i] - cx) / R), b = asin((cut[i + 1] - cx) / R);
        if (b > a) sum += ref_simpson(tent_column, &t, a, b, 1e-12);
    }
    return sum;
}

double ref_polygon_rect_area(const ref_vec *v, int count, double x0, double y0, double x1, double y1)
{
    ref_vec a[20], b[20];
    double area = 0;
    int k = count, i;
    for (i = 0; i < count; i++) a[i] = v[i];
    k = ref_clip_halfspace(a, k, ref_v(1, 0, 0), x1, b);
    k = ref_clip_halfspace(b, k, ref_v(-1, 0, 0), -x0, a);
    k = ref_clip_halfspace(a, k, ref_v(0, 1, 0), y1, b);
    k = ref_clip_halfspace(b, k, ref_v(0, -1, 0), -y0, a);
    for (i = 0; i < k; i++) area += a[i].x * a[(i + 1) % k].y - a[(i + 1) % k].x * a[i].y;
    return 0.5 * fabs(area);
}

double ref_fresnel(double cos_i, double n1, double n2)
{
    double ti, st, tt, rs, rp;
    if (cos_i > 1) cos_i = 1;
    ti = acos(cos_i);
    st = n1 / n2 * sin(ti);
    if (st >= 1) return 1;
    if (ti < 1e-6) return ((n1 - n2) / (n1 + n2)) * ((n1 - n2) / (n1 + n2));
    tt = asin(st);
    rs = sin(ti - tt) / sin(ti + tt);
    rp = tan(ti - tt) / tan(ti + tt);
    return 0.5 * (rs * rs + rp * rp);
}
