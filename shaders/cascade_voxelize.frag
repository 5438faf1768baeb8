#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-voxelize` (P7, P8): each fragment is one crossing of a sample ray (along +axis)
// with a surface. It adds
//  - to the winding count of its column: +1 entering a surface (normal against the ray),
//    -1 leaving it, at the first voxel whose centre lies beyond the crossing; a prefix sum
//    along the column then gives the winding number at every voxel centre (solid if > 0);
//  - if inside the level, to the voxel's surface accumulators: crossings per face (per axis
//    and the side the surface faces),
//    and per face the normal-weighted albedo, emission and normal (fixed point, atomics).
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"

layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1) readonly buffer Materials { GpuMaterial materials[]; };
layout(set = 0, binding = 2, r32i) uniform iimage3D accum;
layout(set = 0, binding = 3, r32i) uniform iimage3D winding;
layout(push_constant) uniform Push { VoxelizePush push; };

#include "shared/cascade.glsl"
#include "shared/voxel_accum.glsl"

layout(location = 0) in vec3 in_normal;
layout(location = 1) flat in uint in_material;
layout(location = 2) in float in_depth;

void main() {
    int r = cascade_resolution();
    int axis = push.level_axis.y;
    ivec2 s = ivec2(gl_FragCoord.xy);
    float depth = in_depth * float(r);  // voxel units along the axis
    vec3 n = normalize(in_normal);
    float along = n[axis];

    int k0 = depth < 0.0 ? 0 : int(ceil(depth - 0.5));
    if (k0 < r && along != 0.0) imageAtomicAdd(winding, ivec3(s, axis * r + k0), along < 0.0 ? 1 : -1);

    // A surface lying on a voxel boundary belongs to the voxel behind it (the side its normal
    // points away from): the solid's outer layer, leaving the voxel in front of it clear, so
    // cones leaving the surface are not shadowed by a voxel of air.
    float voxel_depth = depth - 1e-3 * sign(along);
    if (voxel_depth < 0.0 || voxel_depth >= float(r)) return;
    ivec3 a = ivec3(s / 4, int(voxel_depth));  // (u, v, depth) in voxels
    ivec3 v = axis == 0 ? ivec3(a.z, a.x, a.y) : (axis == 1 ? ivec3(a.y, a.z, a.x) : a);

    // Counted for the face the surface looks out of along this axis (face 2 axis: +, 2 axis + 1: -).
    imageAtomicAdd(accum, accum_texel(v, ACCUM_COUNT + 2 * axis + (along > 0.0 ? 0 : 1)), 1);
    GpuMaterial m = materials[in_material];
    for (int f = 0; f < 6; ++f) {
        float w = dot(n, face_dir(f));
        if (w <= 0.0) continue;
        int base = ACCUM_FACE + f * ACCUM_FACE_STRIDE;
        imageAtomicAdd(accum, accum_texel(v, base), int(round(w * ACCUM_FIX)));
        for (int c = 0; c < 3; ++c) {
            imageAtomicAdd(accum, accum_texel(v, base + 1 + c), int(round(w * m.albedo[c] * ACCUM_FIX)));
            imageAtomicAdd(accum, accum_texel(v, base + 4 + c), int(round(w * m.emission[c] * ACCUM_FIX_EMISSION)));
            imageAtomicAdd(accum, accum_texel(v, base + 7 + c), int(round(w * n[c] * ACCUM_FIX)));
        }
    }
}
