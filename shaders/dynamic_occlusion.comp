#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `dynamic-occlusion` (P21): each dynamic mesh whose padded grid (at this frame's transform)
// holds a texel's surface point occludes the 16 trace cones by its baked visibility
// (core/passes/dynamic_occlusion_bake.h): the SH sampled in the mesh's own space, its occluded
// part turned into a cap, intersected exactly with each cone; the open fractions multiply into
// the occlusion array, object by object. Ratios are relative to the part of each cone above the
// surface's horizon, as the SSDO's are, and only the occluder's part above the horizon counts
// (docs/pipeline-decisions.md, "Dynamic objects").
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
        if (any(lessThan(po, lo)) || any(greaterThan(po, hi))) continue;
        float res = objects[o].atlas.y;
        vec3 extent = hi - lo;
        vec3 texel = extent / res;
        // One texel off the surface along the normal, so that on the object's own surface the
        // trilinear filter does not reach the texels inside it (marked fully occluded).
        vec3 no = normalize(mat3(to_object) * n);
        vec3 uvw = (po + no * max(texel.x, max(texel.y, texel.z)) - lo) / extent;
        // Fade to nothing over the grid's outer texel: no seam where the grid ends.
        vec3 inside = min(uvw, 1.0 - uvw) * res;
        float fade = clamp(min(inside.x, min(inside.y, inside.z)), 0.0, 1.0);
        if (fade <= 0.0) continue;
        vec3 t = clamp(uvw * res, vec3(0.5), vec3(res - 0.5));  // stay inside this object's slab
        vec3 coord = vec3(t.xy / res, (objects[o].atlas.x + t.z) / objects[o].atlas.z);
        vec4 visible = textureLod(visibility_atlas, coord, 0.0);
        // The occluded directions' SH: the whole sphere's (4 pi Y0, 0, 0, 0) less the visible.
        vec4 occluded = vec4(4.0 * SHV_PI * SH_Y0, 0.0, 0.0, 0.0) - visible;
        float omega = clamp(occluded.x / SH_Y0 * fade, 0.0, 2.0 * SHV_PI);
        if (omega < 1e-4) continue;
        vec3 linear = vec3(occluded.w, occluded.y, occluded.z);
        if (length(linear) < 1e-6) continue;  // no direction to put a cap on (inside, or symmetric)
        // Object -> world for a direction: the transpose of the rigid rotation's inverse.
        vec3 axis = normalize(transpose(mat3(to_object)) * linear);
        float cos_occ = 1.0 - omega / (2.0 * SHV_PI);
        // The share of the occluder above the horizon: on the object's own flat faces it lies
        // below and the surface is not darkened by what the cosine weight already removes.
        float above = cap_intersection_solid_angle(cos_occ, 0.0, dot(axis, n)) / cap_solid_angle(cos_occ);
        if (above <= 1e-4) continue;
        touched = true;
        for (int i = 0; i < CASCADE_DIRECTIONS; ++i) {
            vec3 cone_axis = cascade.directions[i].xyz;
            float open_part = cap_intersection_solid_angle(0.0, cos_cone, dot(n, cone_axis));
            if (open_part <= 1e-6) continue;  // wholly below the horizon: weight 0
            float covered = cap_intersection_solid_angle(cos_occ, cos_cone, dot(axis, cone_axis)) * above;
            float v = 1.0 - clamp(covered / open_part, 0.0, 1.0);
            open[i] *= mix(1.0, v, strength);
        }
    }
    if (!touched) return;
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) {
        float v = imageLoad(occlusion, ivec3(q, i)).r;
        imageStore(occlusion, ivec3(q, i), vec4(v * open[i]));
    }
}
