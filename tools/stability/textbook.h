/* textbook.h -- the textbook kernels the stability report compares the
 * core's against: not part of the library (tools/stability/textbook.c). */
#ifndef STAB_TEXTBOOK_H
#define STAB_TEXTBOOK_H
#include "internal.h"

/* The quadratic as textbooks write it: loses digits to cancellation in
 * b*b - a*c (the core's rti_sphere_intersect does not). */
int sphere_intersect_naive(const prim_sphere *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);
/* Moeller-Trumbore (1997): not watertight (the core's rti_triangle_intersect is). */
int triangle_intersect_mt(const prim_triangle *p, const ray_ctx *r, float tmin, float tmax, hit_rec *h);

#endif
