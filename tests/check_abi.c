/* check_abi.c -- the ABI guard covers every public struct: RT_PUBLIC_STRUCTS
 * lists each rt_struct_id once, rt_struct_size() reports each as compiled,
 * and a header that disagrees with the library about the size of any one
 * struct (or the major version) gets RT_ERR_ABI from rt_scene_init and no
 * scene.  The disagreeing header is simulated by the value its
 * RT_ABI_CHECK would have: RT_ABI_CHECK with one struct's term at another
 * size.  python/tests/test_abi_guard.py compiles real edited headers. */
#include "check_util.h"

typedef struct {
    int32_t id;
    size_t size;
    const char *name;
} struct_row;

#define ROW_(id, type) {id, sizeof(type), #type},
static const struct_row rows[] = {RT_PUBLIC_STRUCTS(ROW_)};
#undef ROW_
#define NROWS ((int32_t)(sizeof rows / sizeof rows[0]))

/* rt_scene_init_abi with this check value: its status, and whether it
 * left no scene behind (*out NULL, the block's bytes as they were). */
static rt_status init_with(uint32_t check, int *no_scene)
{
    enum { N = 4096 };
    static unsigned char before[N];
    rt_capacity c = {0};
    rt_scene *s = (rt_scene *)&c;
    rt_status e;
    memset(&c, 0, sizeof c);
    c.materials = 1; c.spheres = 1;
    memset(test_block, 0xa5, N);
    memcpy(before, test_block, N);
    e = rt_scene_init_abi(test_block, sizeof test_block, &c, check, &s);
    *no_scene = s == NULL && memcmp(before, test_block, N) == 0;
    return e;
}

START_TEST(list_names_every_struct_id_once_in_order)
{
    int32_t i;
    ck_assert_int_eq(NROWS, RT_STRUCT_COUNT);
    for (i = 0; i < NROWS; i++) {
        ck_assert_msg(rows[i].id == i, "RT_PUBLIC_STRUCTS entry %d (%s) has id %d", i, rows[i].name, rows[i].id);
        ck_assert_msg(rt_struct_size(rows[i].id) == rows[i].size, "%s: library %zu bytes, header %zu",
                      rows[i].name, rt_struct_size(rows[i].id), rows[i].size);
    }
    ck_assert_uint_eq(rt_struct_size(RT_STRUCT_COUNT), 0);
    ck_assert_uint_eq(rt_struct_size(-1), 0);
}
END_TEST

START_TEST(the_check_is_the_header_fold)
{
    /* Recomputed from the rows, without the RT_ABI_CHECK macro. */
    uint32_t h = (uint32_t)WHITTED_VERSION_MAJOR << 24, header = RT_ABI_CHECK;
    int32_t i;
    int no_scene;
    for (i = 0; i < NROWS; i++) h += (uint32_t)(2u * (uint32_t)i + 1u) * 2654435761u * (uint32_t)rows[i].size;
    ck_assert_uint_eq(h, header);
    ck_assert_uint_eq(rt_abi_check(), header);
    ck_assert_int_eq(init_with(RT_ABI_CHECK, &no_scene), RT_OK);
    ck_assert(!no_scene);   /* the control: the right value makes a scene */
}
END_TEST

/* Each struct in turn, grown or shrunk as an edited header would make it
 * (a field added or removed, padding of another ABI), and sizes that
 * differ by multiples of large powers of two (which a shifted XOR fold
 * loses in its high bits). */
START_TEST(a_size_mismatch_in_any_one_struct_is_refused)
{
    static const long deltas[] = {1, 4, 8, -4, 64, 256, 4096, 1L << 20, 1L << 24, 3L << 28};
    int32_t i;
    size_t k;
    int no_scene;
    for (i = 0; i < NROWS; i++) {
        for (k = 0; k < sizeof deltas / sizeof deltas[0]; k++) {
            size_t other;
            uint32_t check;
            if (deltas[k] < 0 && rows[i].size < (size_t)-deltas[k]) continue;
            other = (size_t)((long)rows[i].size + deltas[k]);
            check = RT_ABI_CHECK - RT_ABI_TERM(rows[i].id, rows[i].size) + RT_ABI_TERM(rows[i].id, other);
            ck_assert_msg(check != RT_ABI_CHECK, "%s at %zu bytes folds to the same check", rows[i].name, other);
            ck_assert_msg(init_with(check, &no_scene) == RT_ERR_ABI, "%s at %zu bytes not refused",
                          rows[i].name, other);
            ck_assert(no_scene);
        }
    }
}
END_TEST

START_TEST(another_major_version_is_refused)
{
    int no_scene;
    uint32_t check = RT_ABI_CHECK - ((uint32_t)WHITTED_VERSION_MAJOR << 24) + ((uint32_t)(WHITTED_VERSION_MAJOR + 1) << 24);
    ck_assert_int_eq(init_with(check, &no_scene), RT_ERR_ABI);
    ck_assert(no_scene);
}
END_TEST

static Suite *abi_suite(void)
{
    Suite *s = suite_create("abi");
    TCase *t = tcase_create("abi");
    tcase_add_test(t, list_names_every_struct_id_once_in_order);
    tcase_add_test(t, the_check_is_the_header_fold);
    tcase_add_test(t, a_size_mismatch_in_any_one_struct_is_refused);
    tcase_add_test(t, another_major_version_is_refused);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(abi_suite)
