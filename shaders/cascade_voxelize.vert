#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-voxelize` (P7): projects static geometry orthographically along one axis onto
// a (4R)^2 raster covering the level: 4x4 samples per voxel column (16x supersampling).
#include "shared/cascade_types.h"

layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(push_constant) uniform Push { VoxelizePush push; };

#include "shared/cascade.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in uint in_material;

layout(location = 0) out vec3 out_normal;
layout(location = 1) flat out uint out_material;
layout(location = 2) out float out_depth;  // along the axis, 0..1 across the level, unclamped

void main() {
    int l = push.level_axis.x;
    int axis = push.level_axis.y;
    vec3 world = (push.model * vec4(in_position, 1.0)).xyz;
    vec3 c = level_coord(l, world) / float(cascade_resolution());
    vec3 q = axis == 0 ? c.yzx : (axis == 1 ? c.zxy : c.xyz);
    out_normal = mat3(push.model) * in_normal;
    out_material = in_material;
    out_depth = q.z;
    // Depth clamp is on: geometry in front of or behind the level still rasterizes, so the
    // winding count of every column starts from outside the scene (see the fragment shader).
    gl_Position = vec4(q.xy * 2.0 - 1.0, q.z, 1.0);
}
