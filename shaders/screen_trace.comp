#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `screen-trace` (P17, P18, P25): diffuse irradiance per pixel from 16 cones through the
// cascades, at 1/trace.scale of the width and of the height. Each low-resolution pixel takes
// the G-buffer sample at the centre of its footprint. rgb: irradiance; a: 1 where geometry.
// Upscaled (trace.scale > 1), it also writes the direct part and each cone's luminance, so the
// upscale can apply the full-resolution occlusion array per cone; at trace.scale = 1 it applies
// the array itself.
// The counting variant (shared/fetch_count.glsl) counts every 3D sample of the cascades.
#define FETCH_COUNT_BINDING 20
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"
#include "shared/common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
#include "shared/screen_bindings.glsl"
layout(set = 0, binding = 8, rgba16f) uniform writeonly image2D out_irradiance;
layout(set = 0, binding = 14, rgba16f) uniform writeonly image2D out_direct;
layout(set = 0, binding = 15, rgba32ui) uniform writeonly uimage2D out_cone_weights;

#include "shared/cascade.glsl"
#include "shared/screen_trace.glsl"

void trace_pixel() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(q), push.size.xy))) return;
    int scale = int(push.size.z);
    // At trace.scale = 1 the direct and cone-weight images are 1x1 stand-ins, written once so
    // that every image the pass writes is defined (captures hash them).
    if (scale == 1 && q == ivec2(0)) {
        imageStore(out_direct, q, vec4(0.0));
        imageStore(out_cone_weights, q, uvec4(0u));
    }
    ivec2 full = min(q * scale + scale / 2, ivec2(frame.frame_info.xy) - 1);
    vec4 normal = texelFetch(gbuffer_normal, full, 0);
    if (normal.w == 0.0) {
        imageStore(out_irradiance, q, vec4(0.0));
        if (scale > 1) {
            imageStore(out_direct, q, vec4(0.0));
            imageStore(out_cone_weights, q, uvec4(0u));
        }
        return;
    }
    vec3 p = reconstruct_world_position(full, vec2(frame.frame_info.xy), texelFetch(gbuffer_depth, full, 0).r,
                                        frame.inv_view_proj);
    PixelLight light = pixel_light(p, normalize(normal.xyz), push.size.w, pixel_bias_voxels(full), push.params.y);
    if (scale == 1) {
        float vis[OCCLUSION_LAYERS];
        pixel_visibility(q, vis);
        imageStore(out_irradiance, q, vec4(occluded_irradiance(light.total, light.direct, light.cone, vis), 1.0));
        return;
    }
    imageStore(out_irradiance, q, vec4(light.total, 1.0));
    imageStore(out_direct, q, vec4(light.direct, 1.0));
    imageStore(out_cone_weights, q, pack_cone_weights(light.cone));
}

void main() {
    trace_pixel();
    fetch_count_flush();
}
