// The one place that lets a header be read both as GLSL and as C++.
// Structs shared with shaders use only 4-component vectors, mat4 and 32-bit scalars packed in
// groups of four, so std140, std430 and C++ agree without hidden padding; no bool.
#ifndef CONESCOPE_SHADERS_SHARED_PRELUDE_H
#define CONESCOPE_SHADERS_SHARED_PRELUDE_H

#ifdef __cplusplus
#include <glm/glm.hpp>
#include <cstddef>
#include <cstdint>
#define CS_GPU_BEGIN namespace cs::gpu { using vec4 = glm::vec4; using uvec4 = glm::uvec4; using ivec4 = glm::ivec4; using mat4 = glm::mat4; using uint = uint32_t;
#define CS_GPU_END }
// Pins a C++ layout: size and field offsets must match what std430/std140 gives in GLSL.
#define CS_GPU_ASSERT_SIZE(T, bytes) static_assert(sizeof(cs::gpu::T) == (bytes), #T " layout changed")
#define CS_GPU_ASSERT_OFFSET(T, field, bytes) static_assert(offsetof(cs::gpu::T, field) == (bytes), #T "." #field " moved")
#else
#define CS_GPU_BEGIN
#define CS_GPU_END
#define CS_GPU_ASSERT_SIZE(T, bytes)
#define CS_GPU_ASSERT_OFFSET(T, field, bytes)
#endif

#endif
