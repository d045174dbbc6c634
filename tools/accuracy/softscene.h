/* softscene.h -- the soft-shadow scene of the accuracy study and its
 * reference image.  A white Lambertian plane z = 0 (kd = 1, no ambient)
 * under an area light at height 2 (a unit square or a disk of unit
 * area, radiance 1), optionally with an opaque half-plane at height 1
 * whose edge runs parallel to the square's v edge (SOFT_EDGE0, the case
 * that aliases a regular grid) or at 30 degrees to it (SOFT_EDGE30); a
 * camera at height
 * 0.9, under the occluder, looks straight down.
 *
 * The shader sums kd (n.s) L cos_l (A/n) / d^2 over the light's samples,
 * with no 1/pi: the expected pixel is kd * E, E the irradiance. */
#ifndef ACC_SOFTSCENE_H
#define ACC_SOFTSCENE_H

#include "whitted.h"
#include "reference.h"

#define SOFT_RECT 0
#define SOFT_DISK 1
#define SOFT_OPEN 0    /* no occluder */
#define SOFT_EDGE0 1
#define SOFT_EDGE30 2

void soft_camera(rt_camera *cam);
/* Adds the plane, light and occluder (SOFT_*); RT_OK or a status. */
rt_status soft_build(rt_scene *s, int kind, int occluder);
/* Where the ray through the centre of pixel (i, j) of a w x h image meets
 * the plane, from the documented camera convention (not rt_camera_ray). */
ref_vec soft_pixel_point(int w, int h, int i, int j);
/* Irradiance at plane point p. */
double soft_irradiance(int kind, int occluder, ref_vec p);
/* The reference image (w*h*3) and, if penumbra is not NULL, a mask of the
 * pixels partly lit (0 < E < E without occluder). */
void soft_reference(int kind, int occluder, int w, int h, double *ref, unsigned char *penumbra);

/* The numbers above, for checks that rebuild the geometry: a point e0 on
 * the occluder's edge and the unit m it blocks towards (dot(x - e0, m) > 0
 * at z = occluder_z), the light's height and the disk's radius. */
void soft_geometry(int occluder, ref_vec *e0, ref_vec *m, double *occluder_z, double *light_z, double *disk_r);

#endif
