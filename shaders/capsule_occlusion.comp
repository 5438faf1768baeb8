#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `capsule-occlusion` (P20): each character capsule within capsules.range of its radii of a
// texel's surface point occludes each of the 16 trace cones from that point by its sphere nearest
// the cone's axis (sh_visibility.glsl); the open fractions (1 - covered) multiply into the
// occlusion array, capsule by capsule. A texel on a capsule's own surface skips that capsule.
// The per-texel rule is sh_visibility.glsl's (capsule_occludes_at, capsule_cone_open), shared
// with core/passes/occlusion_factors.cpp.
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"
#include "shared/common.glsl"
#include "shared/sh_visibility.glsl"

#define CAPSULE_BLOCK 64  // ScreenOcclusion::kMaxCapsules

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 2) uniform sampler2D gbuffer_depth;
layout(set = 0, binding = 3) uniform sampler2D gbuffer_normal;
layout(set = 0, binding = 4, r8) uniform image2DArray occlusion;
layout(set = 0, binding = 5) uniform Capsules { GpuCapsule capsules[CAPSULE_BLOCK]; };
layout(push_constant) uniform Push { OcclusionPush push; };

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(q), push.size.xy))) return;
    int scale = int(push.size.z);
    ivec2 full = min(q * scale + scale / 2, ivec2(frame.frame_info.xy) - 1);
    vec4 normal = texelFetch(gbuffer_normal, full, 0);
    if (normal.w == 0.0) return;
    vec3 n = normalize(normal.xyz);
    vec3 p = reconstruct_world_position(full, vec2(frame.frame_info.xy), texelFetch(gbuffer_depth, full, 0).r,
                                        frame.inv_view_proj);
    float cos_cone = inversesqrt(1.0 + cascade.cone.x * cascade.cone.x);
    float open[CASCADE_DIRECTIONS];
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) open[i] = 1.0;
    bool touched = false;
    uint count = min(push.counts.x, uint(CAPSULE_BLOCK));
    for (uint c = 0u; c < count; ++c) {
        vec3 a = capsules[c].a_radius.xyz, b = capsules[c].b.xyz;
        float r = capsules[c].a_radius.w;
        if (!capsule_occludes_at(p, a, b, r, push.params.w)) continue;
        touched = true;
        for (int i = 0; i < CASCADE_DIRECTIONS; ++i)
            open[i] *= capsule_cone_open(p, n, cascade.directions[i].xyz, cos_cone, a, b, r);
    }
    if (!touched) return;
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) {
        float v = imageLoad(occlusion, ivec3(q, i)).r;
        imageStore(occlusion, ivec3(q, i), vec4(v * open[i]));
    }
}
