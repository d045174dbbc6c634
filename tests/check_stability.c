/* check_stability.c -- issue 7: the seven stability cases of
 * docs/stability.md, asserted.  The experiments live in tools/stability/
 * (linked as a library, see mk/stability.mk) so the report and this test
 * run the same code; every expectation here comes from outside the code
 * under test: a scale-1 render cross-checked with a second method, a
 * double-precision impact parameter, the topology of a closed mesh, the
 * Fresnel angle formulas, closed-form ray counts.  Each case also shows
 * that the weaker method fails where the literature says it does, so the
 * experiment is known to aim at the right place.  Uses src/internal.h
 * through the experiments (kernels called directly): static library only. */
#include "check_util.h"
#include "internal.h"
#include "stability/cases.h"

#define AW 96
#define AH 64

static float ref_rgb[AW * AH * 3], img_rgb[AW * AH * 3];
static int32_t ref_ids[AW * AH], img_ids[AW * AH];

static void acne_run(const stab_acne_cond *c, int mode, float eps, stab_acne_result *r)
{
    stab_acne_cond rc;
    stab_acne_reference(c, &rc);
    ck_assert_int_eq(stab_acne_render(&rc, RT_EPS_OFFSET, 0, AW, AH, ref_rgb, ref_ids), 0);
    ck_assert_int_eq(stab_acne_render(c, mode, eps, AW, AH, img_rgb, img_ids), 0);
    stab_acne_compare(ref_rgb, ref_ids, img_rgb, img_ids, AW, AH, r, NULL);
}

/* ---- case 1 */

/* The references are right: at each reference condition a fixed epsilon
 * sized for that scene (1e-4 of its scale, the textbook choice) gives the
 * same image as the default. */
START_TEST(acne_references_agree_with_a_scaled_fixed_epsilon)
{
    stab_acne_cond c[24], rc;
    int n = stab_acne_conditions(c, 24), i;
    for (i = 0; i < n; i++) {
        stab_acne_result r;
        stab_acne_reference(&c[i], &rc);
        ck_assert_int_eq(stab_acne_render(&rc, RT_EPS_OFFSET, 0, AW, AH, ref_rgb, ref_ids), 0);
        ck_assert_int_eq(stab_acne_render(&rc, RT_EPS_FIXED, (float)(1e-4 * rc.scale), AW, AH, img_rgb, img_ids), 0);
        stab_acne_compare(ref_rgb, ref_ids, img_rgb, img_ids, AW, AH, &r, NULL);
        ck_assert_msg(r.acne + r.leaks + r.silhouette == 0 && r.edge <= 2, "reference %d: %ld acne %ld leaks %ld edge %ld silhouette",
                      i, r.acne, r.leaks, r.edge, r.silhouette);
        ck_assert_int_eq(r.nonfinite, 0);
    }
}
END_TEST

START_TEST(acne_default_offset_is_clean_at_every_condition)
{
    stab_acne_cond c[24];
    int n = stab_acne_conditions(c, 24), i;
    for (i = 0; i < n; i++) {
        stab_acne_result r;
        acne_run(&c[i], RT_EPS_OFFSET, 0, &r);
        ck_assert_msg(r.acne == 0 && r.leaks == 0 && r.nonfinite == 0,
                      "scale %g shift %g zoom %g: %ld acne, %ld leaks, %ld NaN", c[i].scale, c[i].shift, c[i].zoom,
                      r.acne, r.leaks, r.nonfinite);
        /* a sub-pixel shadow-edge shift is not acne, but there are few */
        ck_assert_int_le(r.edge, AW * AH / 500);
        /* most of the image is compared, not lost to silhouettes */
        ck_assert_int_ge(r.compared, AW * AH * 99 / 100);
    }
}
END_TEST

/* A fixed tMin of 1e-4 skips whole occluders in a scene 1e-4 wide (light
 * leaks) and is smaller than the float error at 1e6 (acne); the relative
 * one is floored at 1e-4 absolute so it leaks in the small scene. */
START_TEST(acne_global_epsilons_fail_where_predicted)
{
    stab_acne_cond tiny = {1e-4, 0, 0, 0, 0}, huge = {1e6, 0, 0, 0, 0};
    stab_acne_result r;
    acne_run(&tiny, RT_EPS_FIXED, 1e-4f, &r);
    ck_assert_int_gt(r.leaks, 20);
    acne_run(&huge, RT_EPS_FIXED, 1e-4f, &r);
    ck_assert_int_gt(r.acne, 20);
    acne_run(&tiny, RT_EPS_RELATIVE, 1e-4f, &r);
    ck_assert_int_gt(r.leaks, 20);
    acne_run(&huge, RT_EPS_RELATIVE, 1e-4f, &r);
    ck_assert_int_eq(r.acne + r.leaks, 0);
}
END_TEST

/* ---- case 2 */

START_TEST(sphere_stable_keeps_every_resolvable_hit)
{
    double ratio;
    for (ratio = 1e2; ratio < 2e7; ratio *= 10) {
        stab_sphere_result r;
        stab_sphere_precision(ratio, STAB_SPHERE_STABLE, 20000, 7, &r);
        ck_assert_int_gt(r.ref_hits, 10000);
        ck_assert_msg(r.lost_inner == 0, "ratio %g: %ld hits lost inside the resolvable disc", ratio, r.lost_inner);
        if (ratio <= 1e4) {
            ck_assert_int_eq(r.lost, 0);
            ck_assert_int_eq(r.false_hits, 0);
            ck_assert(r.max_terr < 0.05);   /* t within 5% of r */
        }
    }
}
END_TEST

/* b^2 - ac cancels to nothing once (D/r)^2 eps ~ 1: losses from 1e3 on,
 * most of the disc by 1e4, with t wrong by more than the radius. */
START_TEST(sphere_naive_loses_hits_from_1e3)
{
    stab_sphere_result r;
    stab_sphere_precision(1e2, STAB_SPHERE_NAIVE, 20000, 7, &r);
    ck_assert_int_eq(r.lost, 0);
    stab_sphere_precision(1e3, STAB_SPHERE_NAIVE, 20000, 7, &r);
    ck_assert_int_gt(r.lost_inner, 0);
    stab_sphere_precision(1e4, STAB_SPHERE_NAIVE, 20000, 7, &r);
    ck_assert_int_gt(r.lost_inner, r.ref_hits / 10);
    ck_assert(r.max_terr > 1.0);
}
END_TEST

/* ---- case 3 */

START_TEST(cracks_watertight_never_leaks)
{
    int mesh;
    for (mesh = 0; mesh < STAB_MESH_COUNT; mesh++) {
        stab_crack_result r;
        ck_assert_int_eq(stab_cracks(mesh, STAB_TRI_WATERTIGHT, 100000, 11, &r, NULL, 0), 0);
        ck_assert_int_eq(r.rays, 100000);
        ck_assert_msg(r.leaks == 0, "%s: %ld leaks", stab_mesh_name(mesh), r.leaks);
    }
}
END_TEST

START_TEST(cracks_moeller_trumbore_leaks)
{
    int mesh;
    for (mesh = 0; mesh < STAB_MESH_COUNT; mesh++) {
        stab_crack_result r;
        ck_assert_int_eq(stab_cracks(mesh, STAB_TRI_MT, 100000, 11, &r, NULL, 0), 0);
        ck_assert_msg(r.leaks > 0, "%s: MT did not leak (the rays miss the edges)", stab_mesh_name(mesh));
    }
}
END_TEST

START_TEST(cracks_teapot_interior_edges)
{
    char path[1024];
    long e, n, leaks;
    snprintf(path, sizeof path, "%s/spd/teapot.nff", scenes_dir());
    if (stab_teapot_cracks(path, STAB_TRI_WATERTIGHT, &e, &n, &leaks) < 0) {
        fprintf(stderr, "check_stability: %s not readable, teapot skipped\n", path);
        return;
    }
    ck_assert_int_gt(e, 1000);
    ck_assert_int_eq(leaks, 0);
    ck_assert_int_eq(stab_teapot_cracks(path, STAB_TRI_MT, &e, &n, &leaks), 0);
    ck_assert_int_gt(leaks, 0);
}
END_TEST

/* ---- case 4 */

START_TEST(refraction_edge_cases)
{
    stab_row rows[16];
    int mode, n, i;
    for (mode = RT_FRESNEL_SCHLICK; mode <= RT_FRESNEL_EXACT; mode++) {
        n = stab_refraction_rows(mode, rows, 16);
        ck_assert_int_ge(n, 6);
        for (i = 0; i < n; i++) {
            ck_assert_msg(rows[i].ok && rows[i].nonfinite == 0, "fresnel %d, %s: worst %g", mode, rows[i].name,
                          rows[i].worst);
            /* Snell to float precision; exact Fresnel equal to the angle form */
            ck_assert_msg(rows[i].worst < 1e-3, "%s: %g", rows[i].name, rows[i].worst);
        }
    }
}
END_TEST

START_TEST(refraction_furnace_conserves_energy)
{
    stab_row rows[16];
    int mode, n, i;
    for (mode = RT_FRESNEL_SCHLICK; mode <= RT_FRESNEL_EXACT; mode++) {
        n = stab_furnace_rows(mode, rows, 16);
        ck_assert_int_eq(n, 5);
        for (i = 0; i < n; i++) {
            ck_assert_msg(rows[i].ok, "fresnel %d, %s: NaN %ld, created %g", mode, rows[i].name, rows[i].nonfinite,
                          rows[i].worst);
            ck_assert_uint_gt(rows[i].refracted, 100);
            /* dropped weight stays small except where TIR traps light */
            if (i != 2) ck_assert_msg(rows[i].loss < 0.02, "%s: lost %g", rows[i].name, rows[i].loss);
        }
    }
}
END_TEST

/* Against Snell and the Fresnel equations directly, not via the rows. */
START_TEST(refraction_critical_angle_direct)
{
    const double tc = asin(1.0 / 1.5);
    rt_vec3 n = {0, 1, 0}, i, t;
    double a;
    for (a = tc - 1e-4; a <= tc + 1e-4; a += 1e-6) {
        float R = rti_optics_fresnel_exact((float)cos(a), 1.5f, 1.0f), S = rti_optics_schlick((float)cos(a), 1.5f, 1.0f);
        int ok;
        i.x = (float)sin(a); i.y = -(float)cos(a); i.z = 0;
        ok = rti_optics_refract(i, n, 1.5f, &t);
        ck_assert(R >= 0 && R <= 1 && S >= 0 && S <= 1);
        if (!ok) { ck_assert_float_eq(R, 1.0f); ck_assert_float_eq(S, 1.0f); }
        else ck_assert(isfinite(t.x) && isfinite(t.y) && t.y <= 0);
        if (a > tc + 1e-6) ck_assert_int_eq(ok, 0);
        if (a < tc - 1e-6) ck_assert_int_eq(ok, 1);
    }
}
END_TEST

/* ---- case 5 */

START_TEST(deep_trees_follow_the_closed_forms)
{
    int d;
    size_t bytes0 = 0;
    for (d = 1; d <= RT_MAX_DEPTH; d++) {
        stab_deep_row m, s, b;
        ck_assert_int_eq(stab_deep(STAB_DEEP_MIRRORS, d, 8, 6, &m), 0);
        ck_assert_int_eq(stab_deep(STAB_DEEP_SPLITTERS, d, 8, 6, &s), 0);
        ck_assert_int_eq(stab_deep(STAB_DEEP_BUILTIN, d, 8, 6, &b), 0);
        ck_assert_uint_eq(m.st.eye_rays, 48);
        ck_assert_uint_eq(m.st.reflection_rays + m.st.refraction_rays, m.predicted);
        ck_assert_uint_eq(s.st.reflection_rays, 48u * (unsigned)d);
        ck_assert_uint_eq(s.st.refraction_rays, 48u * (unsigned)d);
        /* one waiting sibling per level plus the ray expanded: exactly the bound */
        ck_assert_uint_eq(s.st.max_stack, (uint64_t)d + 1);
        ck_assert_uint_le(m.st.max_stack, (uint64_t)d + 1);
        ck_assert_uint_le(b.st.max_stack, (uint64_t)d + 1);
        ck_assert_int_eq(m.nonfinite + s.nonfinite + b.nonfinite, 0);
        if (d == 1) bytes0 = s.bytes_used;
        ck_assert_uint_eq(s.bytes_used, bytes0);   /* the scene does not grow with depth */
    }
}
END_TEST

/* ---- case 6 */

START_TEST(degenerate_inputs_have_defined_results)
{
    stab_probe p[96];
    int n = stab_degenerate(p, 96), i;
    ck_assert_int_gt(n, 40);
    for (i = 0; i < n; i++) ck_assert_msg(p[i].ok, "%s: expected %s, got %s", p[i].input, p[i].expect, p[i].got);
}
END_TEST

/* ---- case 7 */

/* The SPD scenes, unit-sized and moved by 1e3 and 1e4, render exactly as
 * the same float geometry at the origin (rt_scene_commit re-centres
 * them, src/recentre.c).  With the shift disabled thousands of pixels of
 * each changed (docs/stability.md, case 7). */
START_TEST(far_scenes_render_as_at_the_origin)
{
    static const char *scenes[7] = {"balls", "gears", "mount", "rings", "teapot", "tetra", "tree"};
    static const double moves[2] = {1e3, 1e4};
    int k, m;
    for (k = 0; k < 7; k++)
        for (m = 0; m < 2; m++) {
            char path[512];
            stab_far_result r;
            snprintf(path, sizeof path, "%s/spd/%s.nff", scenes_dir(), scenes[k]);
            ck_assert_int_eq(stab_far(path, moves[m], 128, 128, &r), 0);
            ck_assert_int_eq(r.pixels, 128 * 128);
            ck_assert_msg(r.differ == 0 && r.nonfinite == 0, "%s moved by %g: %ld pixels differ (%ld by > 1/255), largest %g",
                          scenes[k], moves[m], r.differ, r.visible, (double)r.worst);
            /* most of the scene is still there */
            if (m == 0) ck_assert_int_eq(r.dropped, 0);
        }
}
END_TEST

static Suite *stability_suite(void)
{
    Suite *s = suite_create("stability");
    TCase *t = tcase_create("cases");
    tcase_set_timeout(t, 180);
    tcase_add_test(t, acne_references_agree_with_a_scaled_fixed_epsilon);
    tcase_add_test(t, acne_default_offset_is_clean_at_every_condition);
    tcase_add_test(t, acne_global_epsilons_fail_where_predicted);
    tcase_add_test(t, sphere_stable_keeps_every_resolvable_hit);
    tcase_add_test(t, sphere_naive_loses_hits_from_1e3);
    tcase_add_test(t, cracks_watertight_never_leaks);
    tcase_add_test(t, cracks_moeller_trumbore_leaks);
    tcase_add_test(t, cracks_teapot_interior_edges);
    tcase_add_test(t, refraction_edge_cases);
    tcase_add_test(t, refraction_furnace_conserves_energy);
    tcase_add_test(t, refraction_critical_angle_direct);
    tcase_add_test(t, deep_trees_follow_the_closed_forms);
    tcase_add_test(t, degenerate_inputs_have_defined_results);
    tcase_add_test(t, far_scenes_render_as_at_the_origin);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(stability_suite)
