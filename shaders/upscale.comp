#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `upscale` (P17): depth- and normal-aware upscale of the low-resolution irradiance. A
// full-resolution pixel blends the 4 low-resolution samples around it, bilinearly weighted,
// keeping only those on the same surface: relative view-depth difference below the depth
// tolerance and normals within the normal tolerance. A pixel with none is a fail case: it goes
// to the append buffer for its own cone trace (pass `fail-trace`) and to the fail mask (1),
// and takes for now the blend of its samples without the tolerances. Should a frame have more
// fail cases than the buffer holds (fail_list.glsl), none is traced: all keep that blend, the
// same whatever order the cases were appended in, so a replay still hashes equal. The
// full-resolution occlusion array (P19-P21) applies here, per cone: each sample's indirect part
// is scaled by this pixel's cone visibilities weighted by that sample's cone luminances.
#include "shared/gpu_types.h"
#include "shared/common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform sampler2D gbuffer_depth;
layout(set = 0, binding = 2) uniform sampler2D gbuffer_normal;
layout(set = 0, binding = 3) uniform sampler2D low_irradiance;
layout(set = 0, binding = 4, rgba16f) uniform writeonly image2D out_irradiance;
layout(set = 0, binding = 5, r8) uniform writeonly image2D out_fail_mask;  // 1: a fail case (one byte a pixel)
layout(set = 0, binding = 6) buffer Fails { uint fail_count; uint fail_capacity; uint pad1, pad2; uint fail_pixels[]; };
layout(set = 0, binding = 7) uniform sampler2D low_direct;
layout(set = 0, binding = 8) uniform usampler2D low_cone_weights;
layout(set = 0, binding = 9) uniform sampler2DArray occlusion_array;
#include "shared/fail_list.glsl"
layout(push_constant) uniform Push { TracePush push; };
#include "shared/occlusion_apply.glsl"

float view_depth(ivec2 pixel) {
    vec3 p = reconstruct_world_position(pixel, vec2(frame.frame_info.xy), texelFetch(gbuffer_depth, pixel, 0).r,
                                        frame.inv_view_proj);
    return length(p - frame.camera_position.xyz);
}

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = ivec2(frame.frame_info.xy);
    if (any(greaterThanEqual(pixel, size))) return;
    vec4 normal = texelFetch(gbuffer_normal, pixel, 0);
    imageStore(out_fail_mask, pixel, vec4(0.0));
    if (normal.w == 0.0) {
        imageStore(out_irradiance, pixel, vec4(0.0));
        return;
    }
    int scale = int(push.size.z);
    ivec2 low_size = ivec2(push.size.xy);
    vec2 u = (vec2(pixel) + 0.5) / float(scale) - 0.5;
    ivec2 base = ivec2(floor(u));
    vec2 f = u - vec2(base);
    float z = view_depth(pixel);
    vec3 n = normalize(normal.xyz);
    float vis[OCCLUSION_LAYERS];
    pixel_visibility(pixel, vis);
    // First the samples on this pixel's surface; for a fail case, all samples with geometry.
    for (int pass = 0; pass < 2; ++pass) {
        bool tolerant = pass == 0;
        vec3 sum = vec3(0.0);
        float wsum = 0.0;
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) {
                ivec2 q = clamp(base + ivec2(i, j), ivec2(0), low_size - 1);
                ivec2 full = min(q * scale + scale / 2, size - 1);
                vec4 nq = texelFetch(gbuffer_normal, full, 0);
                if (nq.w == 0.0) continue;
                if (tolerant) {
                    float zq = view_depth(full);
                    if (abs(zq - z) > push.params.z * z || dot(normalize(nq.xyz), n) < push.params.w) continue;
                }
                float w = (i == 1 ? f.x : 1.0 - f.x) * (j == 1 ? f.y : 1.0 - f.y) + 1e-4;
                vec3 total = texelFetch(low_irradiance, q, 0).rgb;
                if (push.occlusion.x != 0u) {
                    float cone[OCCLUSION_LAYERS];
                    unpack_cone_weights(texelFetch(low_cone_weights, q, 0), cone);
                    total = occluded_irradiance(total, texelFetch(low_direct, q, 0).rgb, cone, vis);
                }
                sum += w * total;
                wsum += w;
            }
        if (wsum > 0.0 || !tolerant) {
            imageStore(out_irradiance, pixel, vec4(wsum > 0.0 ? sum / wsum : vec3(0.0), 1.0));
            if (tolerant) return;
        }
    }
    uint slot = atomicAdd(fail_count, 1u);
    if (slot < fail_capacity) fail_pixels[slot] = pack_fail_pixel(pixel);
    imageStore(out_fail_mask, pixel, vec4(1.0));
}
