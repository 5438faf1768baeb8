#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-distance` (P24, group specular): each voxel's distance, in voxels of its level,
// to the nearest seed jump flooding found (shared/jump_flood.glsl): r geometry, g lights;
// 2 R where the level has none. The specular march samples it with trilinear filtering.
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1, r32ui) uniform readonly uimage3D seeds;
layout(set = 0, binding = 2, rgba16f) uniform writeonly image3D out_distance;
// level.x: the level; level.y: the parity the last step wrote.
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"
#include "shared/jump_flood.glsl"

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r)))) return;
    vec2 d = vec2(2.0 * float(r));
    for (int field = 0; field < 2; ++field) {
        uint s = imageLoad(seeds, cascade_texel(2 * field + push.level.y, push.level.z, v)).r;
        if (s != JFA_NONE) d[field] = length(vec3(jfa_unpack(s) - v));
    }
    imageStore(out_distance, cascade_texel(0, l, v), vec4(d, 0.0, 0.0));
}
