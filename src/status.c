/* status.c -- version, ABI facts and status names. */
#include "scene_layout.h"

uint32_t rt_version(void)
{
    return ((uint32_t)WHITTED_VERSION_MAJOR << 16) | ((uint32_t)WHITTED_VERSION_MINOR << 8) |
           (uint32_t)WHITTED_VERSION_PATCH;
}

const char *rt_version_string(void) { return WHITTED_VERSION_STRING; }

uint32_t rt_abi_check(void) { return RT_ABI_CHECK; }

/* RT_PUBLIC_STRUCTS names every id once: a repeated id is a duplicate
 * case below, a missing one fails this count (C99 has no static assert). */
#define STRUCT_ONE_(id, type) + 1
typedef char struct_list_complete_[(0 RT_PUBLIC_STRUCTS(STRUCT_ONE_)) == RT_STRUCT_COUNT ? 1 : -1];

size_t rt_struct_size(int32_t which)
{
#define STRUCT_SIZE_CASE_(id, type) case id: return sizeof(type);
    switch (which) {
    RT_PUBLIC_STRUCTS(STRUCT_SIZE_CASE_)
    default: return 0;
    }
#undef STRUCT_SIZE_CASE_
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
