/* softscene.c -- the soft-shadow scene and its closed-form reference
 * (see softscene.h). */
#include <math.h>
#include "softscene.h"

#define SOFT_PI 3.14159265358979323846
#define LIGHT_Z 2.0
#define OCCLUDER_Z 1.0
#define CAMERA_Z 0.9
#define HALF_VIEW 1.5   /* plane half-width seen by the outermost pixel centres */
#define EDGE_X 0.1      /* a point on the occluder's edge */
#define EDGE_Y 0.05
/* The occluder blocks dot(xy - edge, (cos a, sin a)) > 0, a = 0 (edge parallel
 * to the square's v edge) or 30 degrees. */

static rt_vec3 fv(double x, double y, double z)
{
    rt_vec3 r;
    r.x = (float)x; r.y = (float)y; r.z = (float)z;
    return r;
}

void soft_camera(rt_camera *cam)
{
    cam->from = fv(0, 0, CAMERA_Z);
    cam->at = fv(0, 0, 0);
    cam->up = fv(0, 1, 0);
    cam->fov = (float)(2 * atan(HALF_VIEW / CAMERA_Z) * 180 / SOFT_PI);
    cam->hither = 0;
}

static double disk_radius(void) { return 1 / sqrt(SOFT_PI); }

static double edge_rad(int occluder) { return (occluder == SOFT_EDGE0 ? 0.0 : 30.0) * SOFT_PI / 180; }

rt_status soft_build(rt_scene *s, int kind, int occluder)
{
    rt_material white, black;
    rt_light l;
    int32_t mw, mb, e;
    rt_material_default(&white);
    white.diffuse = fv(1, 1, 1);
    white.ambient = fv(0, 0, 0);
    black = white;
    black.diffuse = fv(0, 0, 0);
    if ((e = rt_scene_set_ambient(s, fv(0, 0, 0))) < 0) return e;
    if ((mw = rt_scene_add_material(s, &white)) < 0) return mw;
    if ((mb = rt_scene_add_material(s, &black)) < 0) return mb;
    if ((e = rt_scene_add_plane(s, fv(0, 0, 0), fv(0, 0, 1), mw)) < 0) return e;
    if (occluder) {
        double c = cos(edge_rad(occluder)), sn = sin(edge_rad(occluder)), big = 50;
        rt_vec3 v[4];
        /* Along the edge (-sn, c), away from it along (c, sn). */
        v[0] = fv(EDGE_X - big * -sn, EDGE_Y - big * c, OCCLUDER_Z);
        v[1] = fv(EDGE_X + big * -sn, EDGE_Y + big * c, OCCLUDER_Z);
        v[2] = fv(EDGE_X + big * -sn + big * c, EDGE_Y + big * c + big * sn, OCCLUDER_Z);
        v[3] = fv(EDGE_X - big * -sn + big * c, EDGE_Y - big * c + big * sn, OCCLUDER_Z);
        if ((e = rt_scene_add_polygon(s, v, 4, mb)) < 0) return e;
    }
    l.kind = kind == SOFT_RECT ? RT_LIGHT_RECT : RT_LIGHT_DISK;
    l.color = fv(1, 1, 1);
    l.direction = fv(0, 0, -1);
    l.falloff = RT_FALLOFF_NONE;
    l.samples = 0;
    if (kind == SOFT_RECT) {
        /* u x v = -z: the square emits downwards. */
        l.position = fv(-0.5, 0.5, LIGHT_Z);
        l.u = fv(1, 0, 0);
        l.v = fv(0, -1, 0);
        l.radius = 0;
    } else {
        l.position = fv(0, 0, LIGHT_Z);
        l.u = fv(0, 0, -1);
        l.v = fv(0, 0, 0);
        l.radius = (float)disk_radius();
    }
    if ((e = rt_scene_add_light(s, &l)) < 0) return e;
    return RT_OK;
}

ref_vec soft_pixel_point(int w, int h, int i, int j)
{
    rt_camera cam = {0};
    double pitch, x, y;
    soft_camera(&cam);
    /* whitted.h: fov spans the centres of the top and bottom rows; square
     * pixels; the image centre is (w/2, h/2); y grows downwards. */
    pitch = 2 * tan((double)cam.fov * SOFT_PI / 360) / (h > 1 ? h - 1 : 1);
    x = (i + 0.5 - 0.5 * w) * pitch;
    y = (0.5 * h - (j + 0.5)) * pitch;
    return ref_v(x * CAMERA_Z, y * CAMERA_Z, 0);
}

double soft_irradiance(int kind, int occluder, ref_vec p)
{
    ref_vec n = ref_v(0, 0, 1);
    ref_vec m = ref_v(cos(edge_rad(occluder)), sin(edge_rad(occluder)), 0);
    ref_vec e0 = ref_v(EDGE_X, EDGE_Y, 0);
    /* A light point q is hidden iff the segment p-q crosses the occluder's
     * plane beyond the edge; with t = (zo - pz) / (zl - pz) that is
     * dot(q, m) > dot(p, m) + dot(e0 - p, m) / t: a half-plane on the light. */
    double t = (OCCLUDER_Z - p.z) / (LIGHT_Z - p.z);
    double s = ref_dot(p, m) + ref_dot(ref_sub(e0, p), m) / t;
    if (kind == SOFT_RECT) {
        ref_vec v[4], out[8];
        int k;
        v[0] = ref_v(-0.5, 0.5, LIGHT_Z);
        v[1] = ref_v(0.5, 0.5, LIGHT_Z);
        v[2] = ref_v(0.5, -0.5, LIGHT_Z);
        v[3] = ref_v(-0.5, -0.5, LIGHT_Z);
        if (!occluder) return ref_polygon_irradiance(p, n, v, 4, 1);
        k = ref_clip_halfspace(v, 4, m, s, out);
        return k >= 3 ? ref_polygon_irradiance(p, n, out, k, 1) : 0;
    } else {
        ref_vec c = ref_v(0, 0, LIGHT_Z);
        if (!occluder) return ref_disk_parallel(LIGHT_Z - p.z, hypot(p.x, p.y), disk_radius(), 1);
        return ref_disk_segment_irradiance(p, n, c, ref_v(0, 0, -1), disk_radius(), m, s - ref_dot(c, m), 1);
    }
}

void soft_reference(int kind, int occluder, int w, int h, double *ref, unsigned char *penumbra)
{
    int i, j, c;
    for (j = 0; j < h; j++)
        for (i = 0; i < w; i++) {
            ref_vec p = soft_pixel_point(w, h, i, j);
            double e = soft_irradiance(kind, occluder, p);
            size_t k = (size_t)j * (size_t)w + (size_t)i;
            for (c = 0; c < 3; c++) ref[3 * k + c] = e;
            if (penumbra) {
                double full = soft_irradiance(kind, 0, p);
                penumbra[k] = occluder && e > 1e-9 * full && e < (1 - 1e-9) * full;
            }
        }
}

void soft_geometry(int occluder, ref_vec *e0, ref_vec *m, double *occluder_z, double *light_z, double *disk_r)
{
    *e0 = ref_v(EDGE_X, EDGE_Y, 0);
    *m = ref_v(cos(edge_rad(occluder)), sin(edge_rad(occluder)), 0);
    *occluder_z = OCCLUDER_Z;
    *light_z = LIGHT_Z;
    *disk_r = disk_radius();
}
