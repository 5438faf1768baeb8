#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-voxelize`, step 2 (P8): prefix sum of the winding deltas along every sample
// column, in place: afterwards each entry is the winding number at that voxel centre.
#include "shared/cascade_types.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1, r32i) uniform iimage3D winding;

#include "shared/cascade.glsl"

void main() {
    int r = cascade_resolution();
    ivec2 s = ivec2(gl_GlobalInvocationID.xy);
    int axis = int(gl_GlobalInvocationID.z);
    if (any(greaterThanEqual(s, ivec2(4 * r)))) return;
    int sum = 0;
    for (int k = 0; k < r; ++k) {
        ivec3 t = ivec3(s, axis * r + k);
        sum += imageLoad(winding, t).x;
        imageStore(winding, t, ivec4(sum));
    }
}
