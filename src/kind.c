/* kind.c -- what is known of each primitive kind as data: one row per
 * kind (kind.h holds the operations, one switch each). */
#include "kind.h"

static const char *const kind_names[RT_KIND_COUNT] = {
    "sphere",       /* RT_KIND_SPHERE */
    "plane",        /* RT_KIND_PLANE */
    "triangle",     /* RT_KIND_TRIANGLE */
    "polygon",      /* RT_KIND_POLYGON */
    "cone",         /* RT_KIND_CONE */
    "mesh",         /* RT_KIND_MESH */
};

const char *rt_kind_name(int32_t kind)
{
    return kind >= 0 && kind < RT_KIND_COUNT ? kind_names[kind] : NULL;
}
