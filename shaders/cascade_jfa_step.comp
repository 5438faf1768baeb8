#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-jfa-step` (P24, group specular), run jfa_step_count(R) times: one jump-flood step
// of both fields of each level that updated. Run i reads parity i % 2 and writes the other: each
// voxel takes, of its own seed and those of the 26 voxels `step` away, the nearest.
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1, r32ui) uniform uimage3D seeds;
// level.x: the level; level.y: the run (0-based).
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"
#include "shared/jump_flood.glsl"

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    int run = push.level.y;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r)))) return;
    int step = jfa_step(r, run);
    int read = run % 2, write = 1 - run % 2;
    for (int field = 0; field < 2; ++field) {
        uint best = JFA_NONE;
        int best_d2 = 0x7fffffff;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    ivec3 n = v + step * ivec3(dx, dy, dz);
                    if (any(lessThan(n, ivec3(0))) || any(greaterThanEqual(n, ivec3(r)))) continue;
                    uint s = imageLoad(seeds, cascade_texel(2 * field + read, push.level.z, n)).r;
                    if (s == JFA_NONE) continue;
                    ivec3 d = jfa_unpack(s) - v;
                    int d2 = d.x * d.x + d.y * d.y + d.z * d.z;
                    if (d2 < best_d2) {
                        best_d2 = d2;
                        best = s;
                    }
                }
        imageStore(seeds, cascade_texel(2 * field + write, push.level.z, v), uvec4(best));
    }
}
