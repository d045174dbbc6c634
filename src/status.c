/* status.c -- version, ABI facts and status names. */
#include "scene_layout.h"

uint32_t rt_version(void)
{
    return ((uint32_t)WHITTED_VERSION_MAJOR << 16) | ((uint32_t)WHITTED_VERSION_MINOR << 8) |
           (uint32_t)WHITTED_VERSION_PATCH;
}

const char *rt_version_string(void) { return WHITTED_VERSION_STRING; }

uint32_t rt_abi_check(void) { return RT_ABI_CHECK; }

size_t rt_struct_size(int32_t which)
{
    switch (which) {
    case RT_STRUCT_VEC3: return sizeof(rt_vec3);
    case RT_STRUCT_CAPACITY: return sizeof(rt_capacity);
    case RT_STRUCT_MATERIAL: return sizeof(rt_material);
    case RT_STRUCT_CAMERA: return sizeof(rt_camera);
    case RT_STRUCT_RAY: return sizeof(rt_ray);
    case RT_STRUCT_HIT: return sizeof(rt_hit);
    case RT_STRUCT_SETTINGS: return sizeof(rt_settings);
    case RT_STRUCT_STATS: return sizeof(rt_stats);
    case RT_STRUCT_IMAGE: return sizeof(rt_image);
    case RT_STRUCT_NFF_INFO: return sizeof(rt_nff_info);
    case RT_STRUCT_LIGHT: return sizeof(rt_light);
    default: return 0;
    }
}

const char *rt_status_string(rt_status code)
{
    switch (code) {
    case RT_OK: return "RT_OK: success (RT_MISS for queries)";
    case RT_HIT: return "RT_HIT: the ray hit something";
    case RT_ERR_INVALID_ARG: return "RT_ERR_INVALID_ARG: invalid argument (NULL, NaN/Inf or out of its domain)";
    case RT_ERR_NO_MEMORY: return "RT_ERR_NO_MEMORY: the scene block or a capacity is full";
    case RT_ERR_NOT_COMMITTED: return "RT_ERR_NOT_COMMITTED: call rt_scene_commit before rendering or querying";
    case RT_ERR_COMMITTED: return "RT_ERR_COMMITTED: the scene is committed; adds are closed";
    case RT_ERR_PARSE: return "RT_ERR_PARSE: the scene text is malformed";
    case RT_ERR_ABI: return "RT_ERR_ABI: header and library versions or struct sizes differ";
    case RT_ERR_BAD_ID: return "RT_ERR_BAD_ID: no material or object with that id";
    case RT_ERR_DEGENERATE: return "RT_ERR_DEGENERATE: degenerate geometry (zero area or zero-length axis)";
    case RT_ERR_RANGE: return "RT_ERR_RANGE: a size, count or setting is out of range";
    case RT_ERR_NOT_FOUND: return "RT_ERR_NOT_FOUND: no built-in scene of that name";
    case RT_ERR_CANCELLED: return "RT_ERR_CANCELLED: the render was cancelled by its progress hook";
    default: return "unknown status";
    }
}
