/* camera_frame.c -- the camera a scene file without one gets: it frames
 * the bounding box.  One rule for every loader (models, NFF without a `v`
 * block), documented in docs/formats.md. */
#include <math.h>
#include "whitted_tools.h"

int wt_camera_frame(rt_vec3 lo, rt_vec3 hi, int32_t width, int32_t height, rt_camera *cam)
{
    const double pi = 3.14159265358979323846;
    const double fov = WT_FRAME_FOV, az = WT_FRAME_AZIMUTH * pi / 180, el = WT_FRAME_ELEVATION * pi / 180;
    double c[3], r, tv, th, t, dist, dx, dy, dz;
    rt_camera k = {0};
    if (!cam || width <= 0 || height <= 0) return -1;
    if (!isfinite(lo.x) || !isfinite(lo.y) || !isfinite(lo.z) || !isfinite(hi.x) || !isfinite(hi.y) ||
        !isfinite(hi.z) || !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z))
        return -1;
    c[0] = 0.5 * ((double)lo.x + hi.x);
    c[1] = 0.5 * ((double)lo.y + hi.y);
    c[2] = 0.5 * ((double)lo.z + hi.z);
    dx = (double)hi.x - lo.x; dy = (double)hi.y - lo.y; dz = (double)hi.z - lo.z;
    /* The box's circumscribed sphere: it fits whatever the view direction,
     * so the rule needs no projection of corners. */
    r = 0.5 * sqrt(dx * dx + dy * dy + dz * dz);
    if (!(r > 0)) r = 1;
    /* The field is measured between the outermost pixel centres (as the
     * camera defines fov); the narrower of the two directions decides. */
    tv = tan(fov * pi / 360);
    th = height > 1 ? tv * (double)(width > 1 ? width - 1 : 1) / (double)(height - 1) : tv * (double)width;
    t = th < tv ? th : tv;
    /* A sphere of radius r at distance d is tangent to a cone of half
     * angle a when d = r / sin(a). */
    dist = r * sqrt(1 + t * t) / t;
    k.at.x = (float)c[0]; k.at.y = (float)c[1]; k.at.z = (float)c[2];
    k.from.x = (float)(c[0] + dist * sin(az) * cos(el));
    k.from.y = (float)(c[1] + dist * sin(el));
    k.from.z = (float)(c[2] + dist * cos(az) * cos(el));
    k.up.x = 0; k.up.y = 1; k.up.z = 0;
    k.fov = (float)fov;
    k.hither = 0;
    /* A box near FLT_MAX puts the eye past float range. */
    if (!isfinite(k.from.x) || !isfinite(k.from.y) || !isfinite(k.from.z)) return -1;
    *cam = k;
    return 0;
}
