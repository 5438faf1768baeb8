// GLSL helpers shared by the passes (GLSL only; structs shared with C++ are in gpu_types.h).
#ifndef CONESCOPE_SHADERS_SHARED_COMMON_GLSL
#define CONESCOPE_SHADERS_SHARED_COMMON_GLSL

const float PI = 3.14159265358979;

// World position of a pixel centre from its depth (Vulkan depth 0..1) and the inverse
// view-projection. `pixel` is in pixels, `size` the image size.
vec3 reconstruct_world_position(ivec2 pixel, vec2 size, float depth, mat4 inv_view_proj) {
    vec2 ndc = (vec2(pixel) + 0.5) / size * 2.0 - 1.0;
    vec4 world = inv_view_proj * vec4(ndc, depth, 1.0);
    return world.xyz / world.w;
}

float linear_to_srgb(float c) {
    c = clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

vec3 linear_to_srgb(vec3 c) { return vec3(linear_to_srgb(c.r), linear_to_srgb(c.g), linear_to_srgb(c.b)); }

#endif
