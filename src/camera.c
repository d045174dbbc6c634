/* camera.c -- pinhole camera with NFF's conventions: `angle` spans the
 * centres of the outermost pixel rows, pixels are square, `up` is only a
 * hint (made orthogonal here), `hither` is a near plane along the view
 * axis; and the thin lens round it (depth of field). */
#include "shade.h"
#if CONFIG_SSE2
#include <emmintrin.h>
#endif

rt_status rti_camera_frame_init(const rt_camera *cam, int32_t w, int32_t h, int spd, camera_frame *f,
                            char *msg, size_t msg_size)
{
    rt_vec3 fwd, right;
    float half, span;
    if (!cam) { rti_msg_printf(msg, msg_size, "camera: NULL"); return RT_ERR_INVALID_ARG; }
    if (cam->projection != RT_CAMERA_PINHOLE && cam->projection != RT_CAMERA_ORTHO) {
        rti_msg_printf(msg, msg_size, "camera: projection must be RT_CAMERA_PINHOLE (0) or RT_CAMERA_ORTHO (1), got %ld",
                       (long)cam->projection);
        return RT_ERR_INVALID_ARG;
    }
    if (!v_finite(cam->from) || !v_finite(cam->at) || !v_finite(cam->up) || !isfinite(cam->hither) ||
        (cam->projection == RT_CAMERA_PINHOLE && !isfinite(cam->fov))) {
        rti_msg_printf(msg, msg_size, "camera: from, at, up, fov and hither must be finite");
        return RT_ERR_INVALID_ARG;
    }
    if (cam->projection == RT_CAMERA_ORTHO) {
        if (!(isfinite(cam->ortho_height) && cam->ortho_height > 0)) {
            rti_msg_printf(msg, msg_size, "camera: an orthographic camera needs ortho_height > 0, got %g",
                       (double)cam->ortho_height);
            return RT_ERR_INVALID_ARG;
        }
    } else if (cam->fov == 0) {
        /* What selected the orthographic kind before it had a field:
         * say how to ask for it now rather than just "out of range". */
        rti_msg_printf(msg, msg_size, "camera: fov must be in (0, 180) degrees, got 0 "
                       "(for an orthographic camera set projection = RT_CAMERA_ORTHO and ortho_height)");
        return RT_ERR_INVALID_ARG;
    } else if (!(cam->fov > 0 && cam->fov < 180)) {
        rti_msg_printf(msg, msg_size, "camera: fov must be in (0, 180) degrees, got %g", (double)cam->fov);
        return RT_ERR_INVALID_ARG;
    }
    if (cam->projection == RT_CAMERA_PINHOLE &&
        (!isfinite(cam->aperture) || !isfinite(cam->focal_distance) || cam->aperture < 0 ||
         cam->focal_distance < 0)) {
        rti_msg_printf(msg, msg_size, "camera: aperture and focal_distance must be finite and >= 0, got %g and %g",
                   (double)cam->aperture, (double)cam->focal_distance);
        return RT_ERR_INVALID_ARG;
    }
    if (cam->hither < 0) {
        rti_msg_printf(msg, msg_size, "camera: hither must be >= 0, got %g", (double)cam->hither);
        return RT_ERR_INVALID_ARG;
    }
    fwd = v_sub(cam->at, cam->from);
    if (!v_finite(fwd)) {
        /* from and at near opposite ends of float range (found by
         * tools/fuzz/fuzz_api): the view direction overflows. */
        rti_msg_printf(msg, msg_size, "camera: at - from overflows float");
        return RT_ERR_INVALID_ARG;
    }
    if (v_len(fwd) == 0) {
        rti_msg_printf(msg, msg_size, "camera: from and at coincide");
        return RT_ERR_INVALID_ARG;
    }
    fwd = v_norm(fwd);
    right = v_cross(fwd, cam->up);
    if (!(v_len(right) > 1e-6f * v_len(cam->up))) {
        rti_msg_printf(msg, msg_size, "camera: up is zero or parallel to the view direction");
        return RT_ERR_INVALID_ARG;
    }
    if (w <= 0 || h <= 0) {
        rti_msg_printf(msg, msg_size, "camera: image size must be positive, got %dx%d", (int)w, (int)h);
        return RT_ERR_INVALID_ARG;
    }
    f->eye = cam->from;
    f->w = fwd;
    f->u = v_norm(right);
    f->v = v_cross(f->u, f->w);
    f->ortho = cam->projection == RT_CAMERA_ORTHO;
    /* The image plane at distance 1 (pinhole) spans 2 tan(fov / 2); an
     * orthographic one spans ortho_height, at the eye. */
    half = f->ortho ? 0.5f * cam->ortho_height : tanf(cam->fov * 3.14159265358979f / 360.0f);
    /* Normal mode: outermost pixel centres at +-half (h - 1 pitches).
     * SPD mode: the 513 corner rays of 512 rows span it (h pitches). */
    span = spd ? (float)h : (h > 1 ? (float)(h - 1) : 1.0f);
    f->pitch = 2.0f * half / span;
    f->cx = 0.5f * (float)w;
    f->cy = 0.5f * (float)h;
    f->hither = cam->hither;
    f->aperture = f->ortho ? 0 : cam->aperture;
    f->focal = !f->ortho && cam->focal_distance > 0 ? cam->focal_distance : v_len(v_sub(cam->at, cam->from));
    return RT_OK;
}

/* Image point (px, py), y down, to a unit direction and the eye-ray tMin. */
void rti_camera_frame_ray(const camera_frame *f, float px, float py, rt_vec3 *dir, float *tmin)
{
    float x = (px - f->cx) * f->pitch, y = (f->cy - py) * f->pitch;
    rt_vec3 d = v_add(f->w, v_add(v_scale(f->u, x), v_scale(f->v, y)));
    float len = v_len(d);
    *dir = v_scale(d, 1.0f / len);
    *tmin = f->hither * len;
}

/* Four at a time: lane by lane the operations of rti_camera_frame_ray in
 * its order (products, sums, the square root and the division are IEEE
 * in every lane), so the same bits. */
void rti_camera_frame_row(const camera_frame *f, float px0, float py, int n, rt_vec3 *dirs, float *tmins)
{
    int i = 0;
#if CONFIG_SSE2
    const float y = (f->cy - py) * f->pitch;
    const __m128 cx = _mm_set1_ps(f->cx), pitch = _mm_set1_ps(f->pitch), one = _mm_set1_ps(1.0f);
    const __m128 wx = _mm_set1_ps(f->w.x), wy = _mm_set1_ps(f->w.y), wz = _mm_set1_ps(f->w.z);
    const __m128 ux = _mm_set1_ps(f->u.x), uy = _mm_set1_ps(f->u.y), uz = _mm_set1_ps(f->u.z);
    const __m128 vyx = _mm_set1_ps(f->v.x * y), vyy = _mm_set1_ps(f->v.y * y), vyz = _mm_set1_ps(f->v.z * y);
    const __m128 hither = _mm_set1_ps(f->hither), p0 = _mm_set1_ps(px0);
    for (; i + 4 <= n; i += 4) {
        float ox[4], oy[4], oz[4], ot[4];
        int k;
        __m128 px = _mm_add_ps(p0, _mm_set_ps((float)(i + 3), (float)(i + 2), (float)(i + 1), (float)i));
        __m128 x = _mm_mul_ps(_mm_sub_ps(px, cx), pitch);
        __m128 dx = _mm_add_ps(wx, _mm_add_ps(_mm_mul_ps(ux, x), vyx));
        __m128 dy = _mm_add_ps(wy, _mm_add_ps(_mm_mul_ps(uy, x), vyy));
        __m128 dz = _mm_add_ps(wz, _mm_add_ps(_mm_mul_ps(uz, x), vyz));
        __m128 len = _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz)));
        __m128 inv = _mm_div_ps(one, len);
        _mm_storeu_ps(ox, _mm_mul_ps(dx, inv));
        _mm_storeu_ps(oy, _mm_mul_ps(dy, inv));
        _mm_storeu_ps(oz, _mm_mul_ps(dz, inv));
        _mm_storeu_ps(ot, _mm_mul_ps(hither, len));
        for (k = 0; k < 4; k++) {
            dirs[i + k].x = ox[k]; dirs[i + k].y = oy[k]; dirs[i + k].z = oz[k];
            tmins[i + k] = ot[k];
        }
    }
#endif
    for (; i < n; i++) rti_camera_frame_ray(f, px0 + (float)i, py, &dirs[i], &tmins[i]);
}

void rti_camera_frame_eye_ray(const camera_frame *f, float px, float py, rt_vec3 *origin, rt_vec3 *dir, float *tmin)
{
    float x, y;
    if (!f->ortho) { *origin = f->eye; rti_camera_frame_ray(f, px, py, dir, tmin); return; }
    x = (px - f->cx) * f->pitch;
    y = (f->cy - py) * f->pitch;
    *origin = v_add(f->eye, v_add(v_scale(f->u, x), v_scale(f->v, y)));
    *dir = f->w;
    *tmin = f->hither;
}

/* Thin lens (Cook et al. 1984): from lens point (lx, ly) on the unit disk
 * through the point where pinhole ray d (unit) meets the focal plane
 * w . (q - eye) = focal.  The hither plane is measured from the lens. */
void rti_camera_lens_ray(const camera_frame *f, rt_vec3 d, float lx, float ly, rt_vec3 *o, rt_vec3 *dir, float *tmin)
{
    rt_vec3 focus = v_madd(f->eye, d, f->focal / v_dot(d, f->w));
    rt_vec3 l = v_add(f->eye, v_add(v_scale(f->u, lx * f->aperture), v_scale(f->v, ly * f->aperture)));
    rt_vec3 nd = v_norm(v_sub(focus, l));
    *o = l;
    *dir = nd;
    *tmin = f->hither / v_dot(nd, f->w);
}

rt_status rt_camera_ray_lens(const rt_camera *cam, int32_t w, int32_t h, float px, float py, float lu, float lv,
                             rt_ray *ray, float *tmin)
{
    camera_frame f;
    float tm, x, y;
    rt_vec3 d;
    rt_status st;
    if (!ray || !isfinite(px) || !isfinite(py) || !(lu >= 0 && lu <= 1) || !(lv >= 0 && lv <= 1))
        return RT_ERR_INVALID_ARG;
    st = rti_camera_frame_init(cam, w, h, 0, &f, NULL, 0);
    if (st) return st;
    rti_camera_frame_eye_ray(&f, px, py, &ray->origin, &d, &tm);
    ray->dir = d;
    if (f.aperture > 0 && !f.ortho) {
        rti_sample_concentric(lu, lv, &x, &y);
        rti_camera_lens_ray(&f, d, x, y, &ray->origin, &ray->dir, &tm);
    }
    if (tmin) *tmin = tm;
    return RT_OK;
}

rt_status rt_camera_ray(const rt_camera *cam, int32_t w, int32_t h, float px, float py, rt_ray *ray, float *tmin)
{
    camera_frame f;
    float tm;
    rt_status e;
    if (!ray || !isfinite(px) || !isfinite(py)) return RT_ERR_INVALID_ARG;
    e = rti_camera_frame_init(cam, w, h, 0, &f, NULL, 0);
    if (e) return e;
    rti_camera_frame_eye_ray(&f, px, py, &ray->origin, &ray->dir, &tm);
    if (tmin) *tmin = tm;
    return RT_OK;
}
