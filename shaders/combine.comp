#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `combine` (upscale-combine): outgoing radiance = albedo / pi * irradiance + emission;
// the sky where there is no geometry. The occlusion textures of P19-P21 (SSDO, capsules,
// dynamic objects) will multiply the irradiance here, before the albedo.
#include "shared/gpu_types.h"
#include "shared/common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform sampler2D gbuffer_normal;
layout(set = 0, binding = 2) uniform sampler2D gbuffer_albedo;
layout(set = 0, binding = 3) uniform sampler2D gbuffer_emission;
layout(set = 0, binding = 4) uniform sampler2D irradiance;
layout(set = 0, binding = 5, rgba16f) uniform writeonly image2D out_radiance;

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(pixel), frame.frame_info.xy))) return;
    if (texelFetch(gbuffer_normal, pixel, 0).w == 0.0) {
        imageStore(out_radiance, pixel, vec4(frame.sky_radiance.rgb, 1.0));
        return;
    }
    vec3 e = texelFetch(irradiance, pixel, 0).rgb;
    // (P19-P21: e *= occlusion here.)
    vec3 radiance = texelFetch(gbuffer_albedo, pixel, 0).rgb / PI * e + texelFetch(gbuffer_emission, pixel, 0).rgb;
    imageStore(out_radiance, pixel, vec4(radiance, 1.0));
}
