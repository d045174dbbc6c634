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

#endif
