/* internal.h -- every internal header at once, for the white-box tests
 * (tests/) and the harnesses in tools/ that reach below the public API.
 * Core files include only the layer headers they need:
 *   config.h, util.h  build knobs, vectors, messages
 *   geom.h            primitives, ray context, kernels
 *   accel.h           BVH nodes, leaf blocks, traversal
 *   scene_layout.h    struct rt_scene, API-layer helpers
 *   shade.h           optics, camera, rng, lights, shading
 * Nothing here is part of the ABI; the shared library hides it all. */
#ifndef WHITTED_INTERNAL_H
#define WHITTED_INTERNAL_H

#include "shade.h"

#endif
