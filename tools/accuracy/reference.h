/* reference.h -- references for the accuracy study, computed without the
 * renderer and in double: irradiance from polygon and disk lights (with a
 * straight occluder edge), pixel coverage of a circle, the Fresnel
 * equations, and generic quadrature used to check them.  Shared by
 * tools/accuracy/accuracy.c and tests/check_accuracy.c. */
#ifndef ACC_REFERENCE_H
#define ACC_REFERENCE_H

typedef struct { double x, y, z; } ref_vec;

ref_vec ref_v(double x, double y, double z);
ref_vec ref_sub(ref_vec a, ref_vec b);
ref_vec ref_add(ref_vec a, ref_vec b);
ref_vec ref_scale(ref_vec a, double s);
ref_vec ref_cross(ref_vec a, ref_vec b);
double ref_dot(ref_vec a, ref_vec b);
double ref_len(ref_vec a);

/* ---- irradiance from a one-sided Lambertian emitter of radiance L that
 * faces the receiver point p (unit normal n) and lies above its horizon.
 * Everything is the contour form of the form factor (Lambert 1760,
 * Stokes): E = L/2 |sum over the boundary of n . (r x dr) / |r|^2|, which
 * for a straight edge is theta * n . unit(r_i x r_i+1). */

/* Convex or concave polygon, vertices in order (either orientation). */
double ref_polygon_irradiance(ref_vec p, ref_vec n, const ref_vec *v, int count, double L);

/* Clips polygon v (count <= 16) to {q : dot(q, m) <= s}; returns the new
 * count (0 when nothing is left), vertices in out (room for count + 1). */
int ref_clip_halfspace(const ref_vec *v, int count, ref_vec m, double s, ref_vec *out);

/* Disk (centre c, unit normal a, radius R) cut to {q : dot(q - c, m) <= s}
 * for a unit m in the disk's plane: the chord is a Lambert edge, the arc
 * is integrated by composite Gauss-Legendre (smooth integrand, so the
 * result is exact to rounding). s >= R is the whole disk. */
double ref_disk_segment_irradiance(ref_vec p, ref_vec n, ref_vec c, ref_vec a, double R, ref_vec m,
                                   double s, double L);

/* Closed form for a receiver parallel to a disk at height h, its foot at
 * distance rho from the axis: E = pi L / 2 (1 - (h^2 + rho^2 - R^2) /
 * sqrt((h^2 + rho^2 + R^2)^2 - 4 rho^2 R^2)); rho = 0 gives
 * pi L R^2 / (h^2 + R^2).  Written in a cancellation-free form. */
double ref_disk_parallel(double h, double rho, double R, double L);
/* The same formula evaluated naively in float (to show what float costs). */
float ref_disk_parallel_float(float h, float rho, float R, float L);

/* ---- quadrature for the self-checks */
/* Gauss-Legendre node i of 16 on [-1, 1] and its weight. */
double ref_gl16_node(int i);
double ref_gl16_weight(int i);
/* Adaptive Simpson of f over [a, b] to absolute tolerance tol. */
double ref_simpson(double (*f)(double, void *), void *ud, double a, double b, double tol);

/* ---- pixel coverage of a circle (centre cx, cy, radius R, in pixels) */
/* Exact area of the circle inside [x0, x1] x [y0, y1]. */
double ref_circle_rect_area(double cx, double cy, double R, double x0, double y0, double x1, double y1);
/* Integral over the circle of the tent filter (1-|x-px|)(1-|y-py|) of radius
 * one pixel centred at (px, py), i.e. the tent-weighted covered fraction. */
double ref_circle_tent(double cx, double cy, double R, double px, double py);

/* Exact area of a convex polygon (x, y of v; count <= 12) inside
 * [x0, x1] x [y0, y1]: clipped by the four sides, then the shoelace. */
double ref_polygon_rect_area(const ref_vec *v, int count, double x0, double y0, double x1, double y1);

/* ---- Fresnel, unpolarised, from Fresnel's sine and tangent laws
 * (a different form from the library's cosine form). */
double ref_fresnel(double cos_i, double n1, double n2);

#endif
