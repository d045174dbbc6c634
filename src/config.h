/* config.h -- build knobs of the core, in one place (as Lua keeps them in
 * luaconf.h): the float contract, the SIMD choice, the performance
 * shortcuts.  Every core file sees it first, through vec.h. */
#ifndef WHITTED_CONFIG_H
#define WHITTED_CONFIG_H


/* Inlining that must happen, where a constant argument specialises a
 * kernel's body (GCC and Clang; elsewhere a plain inline). */
#if defined(__GNUC__)
#define FORCE_INLINE inline __attribute__((always_inline))
#else
#define FORCE_INLINE inline
#endif

/* ---- the float contract.  Pairs of code paths promise the same bits:
 * woop_edge and its reverse, triangle4.c / sphere4.c against the single
 * tests, star polygons against their fan, bundles against single eye
 * rays, AVX2 / SSE2 / scalar traversal.  They hold only if every float
 * operation is rounded as written: no contraction into fused multiply-adds,
 * no reassociation.  The Makefile passes -ffp-contract=off; the pragma
 * says it to compilers that honour it (GCC ignores it and warns, so it is
 * given to Clang only); fast-math breaks the contract outright. */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif
#if defined(__FAST_MATH__)
#error "whitted: -ffast-math (or -Ofast) breaks the bit-for-bit float contract of src/config.h"
#endif

/* ---- SIMD: which instruction set each kernel uses.  -DWHITTED_SCALAR
 * gives the scalar code everywhere (make test-scalar compares it bit for
 * bit).  CONFIG_AVX2 is set only in the second build of bvh_traverse.c
 * (-mavx2); CONFIG_AVX2_TU says that build is linked in. */
#if defined(__SSE2__) && !defined(WHITTED_SCALAR)
#define CONFIG_SSE2 1
#else
#define CONFIG_SSE2 0
#endif
#if defined(__AVX2__) && !defined(WHITTED_SCALAR)
#define CONFIG_AVX2 1
#else
#define CONFIG_AVX2 0
#endif
#if defined(WHITTED_AVX2_TU) && (defined(__GNUC__) || defined(__clang__)) && \
    (defined(__x86_64__) || defined(__i386__))
#define CONFIG_AVX2_TU 1
#else
#define CONFIG_AVX2_TU 0
#endif

/* ---- performance shortcuts: one switch each, 1 = on.  None of them may
 * change a primitive's hit (t, u, v, normal, to the bit) or which rays a
 * hit spawns; they change work counts (tests, node visits) and the order
 * in which primitives are tested.  So where a ray meets two primitives at
 * exactly the same t (coplanar faces that overlap, a cylinder meeting its
 * joint sphere) the first found is kept, and a shortcut that reorders the
 * tree can pick the other one: gears and rings at 256x256 have a few such
 * rays (docs/performance-notes.md).  make test-reference builds with all
 * of them off (-DWHITTED_NO_SHORTCUTS), make test-shortcuts with each one
 * off alone, and both compare pixels and ray counts at a size where no
 * SPD ray meets such a tie.  Each is tested with a plain `if`, so both
 * paths compile in every build; -DWHITTED_<NAME>=0 turns one off to
 * bisect.  What each gains, measured: docs/performance-notes.md. */
#ifdef WHITTED_NO_SHORTCUTS
#define WHITTED_SHORTCUTS_DEFAULT 0
#else
#define WHITTED_SHORTCUTS_DEFAULT 1
#endif
/* The leaf that last blocked a shadow ray towards a light is tried first
 * (render.c, bvh_traverse.c). */
#ifndef WHITTED_SHADOW_CACHE
#define WHITTED_SHADOW_CACHE WHITTED_SHORTCUTS_DEFAULT
#endif
/* 16 eye rays of a row proven to miss everything at once (frustum.c). */
#ifndef WHITTED_EYE_BUNDLES
#define WHITTED_EYE_BUNDLES WHITTED_SHORTCUTS_DEFAULT
#endif
/* A long opaque cone gets two BVH references, one per half (bvh_build.c). */
#ifndef WHITTED_CONE_SPLIT
#define WHITTED_CONE_SPLIT WHITTED_SHORTCUTS_DEFAULT
#endif
/* A star-shaped polygon of 8 or more vertices is one primitive searched
 * in O(log n) (star.c), not the fan of n triangles it stands for. */
#ifndef WHITTED_STAR_POLYGONS
#define WHITTED_STAR_POLYGONS WHITTED_SHORTCUTS_DEFAULT
#endif
/* A scene whose lights are all point lights without falloff (every SPD
 * scene) is lit by a lean loop over them (shade.c, direct_plain). */
#ifndef WHITTED_PLAIN_LIGHTS
#define WHITTED_PLAIN_LIGHTS WHITTED_SHORTCUTS_DEFAULT
#endif
/* Leaves of only triangles or only spheres are tested four at a time
 * (triangle4.c, sphere4.c; bvh_build.c packs them). */
#ifndef WHITTED_LEAF_BLOCKS
#define WHITTED_LEAF_BLOCKS WHITTED_SHORTCUTS_DEFAULT
#endif

#endif
