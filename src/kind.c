/* kind.c -- what is known of each primitive kind as data: its name, from
 * the rows of kind_table.h (kind.h holds the operations). */
#include "kind.h"

/* The rows are in RT_KIND_* order and there is one per RT_KIND_: each
 * check is a negative array size otherwise. */
enum {
#define KIND_ROW(NAME, name, type, array, refs, kernels) KIND_ROW_##NAME,
    KIND_TABLE(KIND_ROW, KIND_POOL_NONE)
#undef KIND_ROW
    KIND_ROWS
};
#define KIND_ORDER(NAME, name, type, array, refs, kernels) \
    typedef char kind_order_##name[RT_KIND_##NAME == KIND_ROW_##NAME ? 1 : -1];
KIND_TABLE(KIND_ORDER, KIND_POOL_NONE)
#undef KIND_ORDER
typedef char kind_rows_are_the_kinds[KIND_ROWS == RT_KIND_COUNT ? 1 : -1];
/* ... and a reference's 3 tag bits hold every kind and the instances'. */
typedef char kind_tags_fit[REF_KIND_INSTANCE < (1 << (32 - REF_KIND_SHIFT)) ? 1 : -1];

static const char *const kind_names[RT_KIND_COUNT] = {
#define KIND_NAME(NAME, name, type, array, refs, kernels) #name,
    KIND_TABLE(KIND_NAME, KIND_POOL_NONE)
#undef KIND_NAME
};

const char *rt_kind_name(int32_t kind)
{
    return kind >= 0 && kind < RT_KIND_COUNT ? kind_names[kind] : NULL;
}
