#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `fail-trace` (P17): a full-resolution cone trace for every pixel the upscale could not
// fill, dispatched indirectly with as many workgroups as there are fail cases; the occlusion
// array applies per cone, exactly (no packing).
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"
#include "shared/common.glsl"

layout(local_size_x = 64) in;
#include "shared/screen_bindings.glsl"
layout(set = 0, binding = 8, rgba16f) uniform writeonly image2D out_irradiance;
layout(set = 0, binding = 9) readonly buffer Fails { uint fail_count; uint fail_capacity; uint pad1, pad2; uint fail_pixels[]; };
#include "shared/fail_list.glsl"

#include "shared/cascade.glsl"
#include "shared/screen_trace.glsl"

void main() {
    uint index = gl_GlobalInvocationID.x;
    // More cases than the list holds: none is traced (they keep the upscale's blend; upscale.comp).
    if (index >= fail_count || fail_count > fail_capacity) return;
    ivec2 pixel = unpack_fail_pixel(fail_pixels[index]);
    vec4 normal = texelFetch(gbuffer_normal, pixel, 0);
    vec3 p = reconstruct_world_position(pixel, vec2(frame.frame_info.xy), texelFetch(gbuffer_depth, pixel, 0).r,
                                        frame.inv_view_proj);
    PixelLight light = pixel_light(p, normalize(normal.xyz), push.size.w, pixel_bias_voxels(pixel), push.params.y);
    float vis[OCCLUSION_LAYERS];
    pixel_visibility(pixel, vis);
    imageStore(out_irradiance, pixel, vec4(occluded_irradiance(light.total, light.direct, light.cone, vis), 1.0));
}
