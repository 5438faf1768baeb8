#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `preview-direct`: a clearly named PREVIEW shading until the cone-traced lighting exists.
// Unshadowed direct light only: the sun (irradiance E_sun * cos), the uniform sky as if the
// whole hemisphere were open (irradiance pi * L_sky), point lights (I * cos / d^2) and the
// emitters that are lights (Lambert's polygon irradiance, direct_light.glsl), times albedo / pi,
// plus emission. No occlusion, no bounce: not the pipeline's answer.
#include "shared/gpu_types.h"
#include "shared/common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) readonly buffer Lights { GpuPointLight lights[]; };
layout(set = 0, binding = 2) uniform sampler2D gbuffer_depth;
layout(set = 0, binding = 3) uniform sampler2D gbuffer_normal;
layout(set = 0, binding = 4) uniform sampler2D gbuffer_albedo;
layout(set = 0, binding = 5) uniform sampler2D gbuffer_emission;
layout(set = 0, binding = 6, rgba16f) uniform writeonly image2D out_radiance;
layout(set = 0, binding = 7) readonly buffer EmitterClusters { uvec4 emitter_header; GpuEmitterCluster emitter_clusters[]; };
layout(set = 0, binding = 8) readonly buffer EmitterTriangles { GpuEmitterTriangle emitter_triangles[]; };

#include "shared/emitters.glsl"

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    uvec2 size = frame.frame_info.xy;
    if (any(greaterThanEqual(uvec2(pixel), size))) return;

    vec4 normal = texelFetch(gbuffer_normal, pixel, 0);
    if (normal.w == 0.0) {  // no geometry: the sky
        imageStore(out_radiance, pixel, vec4(frame.sky_radiance.rgb, 1.0));
        return;
    }
    vec3 n = normal.xyz;
    vec3 albedo = texelFetch(gbuffer_albedo, pixel, 0).rgb;
    vec3 emission = texelFetch(gbuffer_emission, pixel, 0).rgb;
    float depth = texelFetch(gbuffer_depth, pixel, 0).r;
    vec3 p = reconstruct_world_position(pixel, vec2(size), depth, frame.inv_view_proj);

    vec3 irradiance = frame.sun_irradiance.rgb * max(dot(n, frame.sun_direction.xyz), 0.0);
    irradiance += PI * frame.sky_radiance.rgb;
    for (uint i = 0; i < frame.frame_info.z; ++i) {
        vec3 to_light = lights[i].position_radius.xyz - p;
        float d2 = max(dot(to_light, to_light), lights[i].position_radius.w * lights[i].position_radius.w);
        irradiance += lights[i].intensity.rgb * max(dot(n, normalize(to_light)), 0.0) / d2;
    }
    for (uint i = 0u; i < emitter_cluster_count(); ++i) irradiance += emitter_irradiance(i, p, n, 1e-4);
    imageStore(out_radiance, pixel, vec4(albedo / PI * irradiance + emission, 1.0));
}
