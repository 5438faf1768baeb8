#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `tonemap`: linear radiance -> exposure -> tone curve -> sRGB-encoded 8-bit.
#include "shared/gpu_types.h"
#include "shared/common.glsl"
#include "shared/tone_curve.h"

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform sampler2D in_radiance;
layout(set = 0, binding = 2, rgba8) uniform writeonly image2D out_ldr;

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(pixel), frame.frame_info.xy))) return;
    vec3 c = texelFetch(in_radiance, pixel, 0).rgb * frame.tonemap.x;
    c = tone_curve(c, uint(frame.tonemap.y));
    imageStore(out_ldr, pixel, vec4(linear_to_srgb(c), 1.0));
}
