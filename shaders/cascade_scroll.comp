#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-scroll` (P6, P12): when a level's snapped centre moves by whole voxels, its
// light moves with it: voxel v of the new placement takes what voxel v + delta held; the slabs
// that scroll in take the next level up's light at the same place (zero on the top level).
// Why copying and not toroidal addressing: every trace sample of every pixel would otherwise
// pay for wrapping, and trilinear filtering across the wrap seam would need manual filtering;
// a copy costs R^3 x 6 texels on the frames a level moves.
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1) uniform sampler3D cur_direct;
layout(set = 0, binding = 2) uniform sampler3D cur_bounce;
layout(set = 0, binding = 3) uniform sampler3D cur_bounce_bounce;
layout(set = 0, binding = 4, rgba16f) uniform writeonly image3D next_direct;
layout(set = 0, binding = 5, rgba16f) uniform writeonly image3D next_bounce;
layout(set = 0, binding = 6, rgba16f) uniform writeonly image3D next_bounce_bounce;
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"

// Coordinates and bounds in the placement the data had before this frame.
vec3 previous_coord(int l, vec3 p) {
    return (p - cascade.previous[l].origin_voxel.xyz) / cascade.previous[l].origin_voxel.w;
}

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r)))) return;
    ivec3 delta = cascade.levels[l].min_index.xyz - cascade.previous[l].min_index.xyz;
    ivec3 old = v + delta;
    bool kept = all(greaterThanEqual(old, ivec3(0))) && all(lessThan(old, ivec3(r)));
    int parent = l + 1;
    vec3 p = voxel_centre(l, v);
    bool from_parent = !kept && parent < cascade_count() && cascade.previous[parent].min_index.w != 0;
    vec3 pc = from_parent ? previous_coord(parent, p) : vec3(0.0);
    from_parent = from_parent && all(greaterThanEqual(pc, vec3(0.0))) && all(lessThanEqual(pc, vec3(float(r))));
    for (int f = 0; f < 6; ++f) {
        vec4 d = vec4(0.0), b = vec4(0.0), bb = vec4(0.0);
        if (kept) {
            ivec3 t = cascade_texel(f, l, old);
            d = texelFetch(cur_direct, t, 0);
            b = texelFetch(cur_bounce, t, 0);
            bb = texelFetch(cur_bounce_bounce, t, 0);
        } else if (from_parent) {
            vec3 uvw = cascade_uvw(f, 6, parent, pc);
            d = textureLod(cur_direct, uvw, 0.0);
            b = textureLod(cur_bounce, uvw, 0.0);
            bb = textureLod(cur_bounce_bounce, uvw, 0.0);
        }
        ivec3 t = cascade_texel(f, push.level.z, v);  // the level's tile of the *_next scratch
        imageStore(next_direct, t, d);
        imageStore(next_bounce, t, b);
        imageStore(next_bounce_bounce, t, bb);
    }
}
