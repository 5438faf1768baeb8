#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-precombine` (P13): for each of the 16 fixed directions, the blend of the 3
// faces a cone along it sees, done once per voxel instead of at every trace step:
// seen_through_faces() of Bounce-Bounce and occlusion: a = the rate at which a cone along the
// direction crosses the voxel's surfaces per voxel of length, rgb = the radiance of the covered
// part times that rate.
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1, rgba16f) uniform readonly image3D in_bounce_bounce;
layout(set = 0, binding = 2, rg16f) uniform readonly image3D in_occlusion;
layout(set = 0, binding = 3, rgba16f) uniform writeonly image3D out_precombined;
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID.xy, int(gl_GlobalInvocationID.z) % r);
    int dir = int(gl_GlobalInvocationID.z) / r;
    if (any(greaterThanEqual(v.xy, ivec2(r))) || dir >= CASCADE_DIRECTIONS) return;
    ivec3 faces;
    vec3 weights;
    faces_seen(cascade.directions[dir].xyz, faces, weights);
    vec4 s[3];
    vec3 occlusion;
    for (int a = 0; a < 3; ++a) {
        ivec3 t = cascade_texel(faces[a], l, v);
        s[a] = imageLoad(in_bounce_bounce, t);
        occlusion[a] = imageLoad(in_occlusion, t).r;
    }
    imageStore(out_precombined, cascade_texel(dir, l, v),
               seen_through_faces(cascade.directions[dir].xyz, weights, s[0], s[1], s[2], occlusion));
}
