#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-inject` (P9, Input Light): the radiance each voxel face emits by itself,
// premultiplied by the face's shown coverage, and that coverage in alpha, like every light
// texture (cascade_types.h). Point
// lights are not injected: the light pass lights surface voxels by them through shadow cones
// (docs/pipeline-decisions.md).
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1, rg16f) uniform readonly image3D in_occlusion;
layout(set = 0, binding = 2, rgba16f) uniform readonly image3D in_emission;
layout(set = 0, binding = 3, rgba16f) uniform writeonly image3D out_input;
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r)))) return;
    for (int f = 0; f < 6; ++f) {
        ivec3 t = cascade_texel(f, l, v);
        float shown = imageLoad(in_occlusion, t).g;
        imageStore(out_input, t, vec4(shown * imageLoad(in_emission, t).rgb, shown));
    }
}
