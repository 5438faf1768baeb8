#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `dynamic-occlusion` (P21): each dynamic mesh whose padded grid (at this frame's transform)
// holds a texel's surface point occludes the 16 trace cones by its baked visibility
// (core/passes/dynamic_occlusion_bake.h): the SH sampled in the mesh's own space, its occluded
// part turned into a cap, intersected exactly with each cone; the open fractions multiply into
// the occlusion array, object by object. Ratios are relative to the part of each cone above the
// surface's horizon, as the SSDO's are, and only the occluder's part above the horizon counts
// (docs/pipeline-decisions.md, "Dynamic objects"). The per-texel rule is sh_visibility.glsl's
// (dynamic_grid_sample, dynamic_occluder_cap, dynamic_cone_open), shared with
// core/passes/occlusion_factors.cpp.
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"
#include "shared/common.glsl"
#include "shared/sh_visibility.glsl"

#define DYNAMIC_BLOCK 16  // ScreenOcclusion::kMaxDynamicObjects

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 2) uniform sampler2D gbuffer_depth;
layout(set = 0, binding = 3) uniform sampler2D gbuffer_normal;
layout(set = 0, binding = 4, r8) uniform image2DArray occlusion;
layout(set = 0, binding = 5) uniform Dynamic { GpuDynamicObject objects[DYNAMIC_BLOCK]; };
layout(set = 0, binding = 6) uniform sampler3D visibility_atlas;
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
    float strength = push.dynamic.x;
    float open[CASCADE_DIRECTIONS];
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) open[i] = 1.0;
    bool touched = false;
    uint count = min(push.counts.y, uint(DYNAMIC_BLOCK));
    for (uint o = 0u; o < count; ++o) {
        mat4 to_object = objects[o].world_to_object;
        vec3 lo = objects[o].grid_min.xyz, hi = objects[o].grid_max.xyz;
        vec3 po = (to_object * vec4(p, 1.0)).xyz;
        vec3 no = normalize(mat3(to_object) * n);
        DynamicGridSample g = dynamic_grid_sample(po, no, lo, hi, objects[o].atlas.y);
        if (g.fade <= 0.0) continue;
        float res = objects[o].atlas.y;
        vec3 coord = vec3(g.texel.xy / res, (objects[o].atlas.x + g.texel.z) / objects[o].atlas.z);
        vec4 visible = textureLod(visibility_atlas, coord, 0.0);
        // Object -> world for a direction: the transpose of the rigid rotation's inverse.
        OccluderCap occ = dynamic_occluder_cap(visible, g.fade, transpose(mat3(to_object)), n);
        if (occ.above <= 0.0) continue;
        touched = true;
        for (int i = 0; i < CASCADE_DIRECTIONS; ++i)
            open[i] *= dynamic_cone_open(occ, n, cascade.directions[i].xyz, cos_cone, strength);
    }
    if (!touched) return;
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) {
        float v = imageLoad(occlusion, ivec3(q, i)).r;
        imageStore(occlusion, ivec3(q, i), vec4(v * open[i]));
    }
}
