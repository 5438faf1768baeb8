// The tone curves of pass `tonemap`, in the subset GLSL and C++ share (shared/prelude.h): the
// shader applies them on the GPU and the workbench's reference view on the CPU, so both show
// linear radiance through the very same curve.
#ifndef CONESCOPE_SHADERS_SHARED_TONE_CURVE_H
#define CONESCOPE_SHADERS_SHARED_TONE_CURVE_H

#include "prelude.h"
#include "gpu_types.h"

#ifdef __cplusplus
namespace cs::gpu {
using vec3 = glm::vec3;
using glm::clamp;
#define CS_SHARED_FN inline
#else
#define CS_SHARED_FN
#endif

// Narkowicz's fit of the ACES filmic curve (2015).
CS_SHARED_FN vec3 aces_fit(vec3 x) {
    return clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
}

// Exposed linear radiance -> display-linear [0, 1] by operator TONEMAP_*.
CS_SHARED_FN vec3 tone_curve(vec3 c, uint op) {
    if (op == TONEMAP_ACES) return aces_fit(c);
    if (op == TONEMAP_REINHARD) return c / (1.0f + c);
    return clamp(c, 0.0f, 1.0f);
}

#ifdef __cplusplus
}  // namespace cs::gpu
#endif
#undef CS_SHARED_FN

#endif
