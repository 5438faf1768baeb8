#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `combine` (upscale-combine): outgoing radiance = albedo / pi * irradiance + emission;
// the sky where there is no geometry. Where the specular pass ran this frame (P24), the diffuse
// is multiplied by what of it the specular lobe leaves (its diffuse factor: (1 - lobe albedo)
// (1 - metalness), computed here by specular_surface.glsl for the pixel the specular texel
// stands for, as the march did) and the reflected light of the nearest specular texel
// (1/specular.scale) is added. A material without specular has a factor of exactly 1 and adds 0.
// Where the subsurface pass ran (P23), the light through translucent surfaces is added.
#include "shared/gpu_types.h"
#include "shared/common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform sampler2D gbuffer_normal;
layout(set = 0, binding = 2) uniform sampler2D gbuffer_albedo;
layout(set = 0, binding = 3) uniform sampler2D gbuffer_emission;
layout(set = 0, binding = 4) uniform sampler2D irradiance;
layout(set = 0, binding = 5, rgba16f) uniform writeonly image2D out_radiance;
layout(set = 0, binding = 6) uniform sampler2D specular_radiance;
layout(set = 0, binding = 7) uniform sampler2D split_sum_table;
layout(set = 0, binding = 8) uniform sampler2D subsurface_radiance;
layout(set = 0, binding = 9) uniform sampler2D gbuffer_depth;
layout(set = 0, binding = 10) uniform sampler2D gbuffer_material;
layout(push_constant) uniform Push { CombinePush push; };

#include "shared/specular_brdf.glsl"
#include "shared/specular_surface.glsl"

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(pixel), frame.frame_info.xy))) return;
    if (texelFetch(gbuffer_normal, pixel, 0).w == 0.0) {
        imageStore(out_radiance, pixel, vec4(frame.sky_radiance.rgb, 1.0));
        return;
    }
    vec3 e = texelFetch(irradiance, pixel, 0).rgb;
    vec3 diffuse = texelFetch(gbuffer_albedo, pixel, 0).rgb / PI * e;
    vec3 radiance = texelFetch(gbuffer_emission, pixel, 0).rgb;
    if (push.flags.x != 0u) {
        int scale = int(push.flags.y);
        ivec2 s = min(pixel / scale, textureSize(specular_radiance, 0) - 1);
        vec3 factor = specular_diffuse_factor(specular_surface(specular_texel_pixel(s, scale)));
        radiance += factor * diffuse + texelFetch(specular_radiance, s, 0).rgb;
    } else {
        radiance += diffuse;
    }
    // P23: the light through a translucent surface from its back. The pass writes exactly 0
    // where translucency is 0, and x + 0 is x, so opaque pixels are bit for bit as before.
    if (push.flags.z != 0u) radiance += texelFetch(subsurface_radiance, pixel, 0).rgb;
    imageStore(out_radiance, pixel, vec4(radiance, 1.0));
}
