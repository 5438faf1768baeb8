// The one place that lets a header be read both as GLSL and as C++.
// Structs shared with shaders use only 4-component vectors, mat4 and 32-bit scalars packed in
// groups of four, so std140, std430 and C++ agree without hidden padding; no bool.
// Shared code (functions, not only structs: cascade.glsl, cone_trace.glsl) is read by C++
// through cs::glsl, GLSL's vocabulary as GLM spells it, and CS_OUT for out parameters.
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
#define CS_OUT(T) T&

// What shared GLSL functions use, for C++: `using namespace cs::glsl;` where they are included
// (GLM's scalar and vector overloads, so min(int, int) and min(vec3, vec3) both resolve).
namespace cs::glsl {
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using ivec2 = glm::ivec2;
using ivec3 = glm::ivec3;
using ivec4 = glm::ivec4;
using uvec4 = glm::uvec4;
using mat3 = glm::mat3;
using uint = uint32_t;
using glm::abs;
using glm::acos;
using glm::all;
using glm::any;
using glm::clamp;
using glm::dot;
using glm::floor;
using glm::greaterThan;
using glm::greaterThanEqual;
using glm::length;
using glm::lessThan;
using glm::lessThanEqual;
using glm::log2;
using glm::max;
using glm::min;
using glm::mix;
using glm::normalize;
using glm::smoothstep;
using glm::sqrt;
}  // namespace cs::glsl
#else
#define CS_GPU_BEGIN
#define CS_GPU_END
#define CS_GPU_ASSERT_SIZE(T, bytes)
#define CS_GPU_ASSERT_OFFSET(T, field, bytes)
#define CS_OUT(T) out T
#endif

#endif
