#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-light-fill` (P8 for the light of P10): the first inner layer of a solid, which
// the resolve gave its surface neighbour's attributes, also takes its light, so trilinear
// samples between a surface voxel and the solid behind it read the surface's radiance and not
// a blend with black. Per face f of a solid interior voxel whose neighbour on f's side is a
// surface voxel: that neighbour's face-f light, unpremultiplied by its shown coverage (the solid
// voxel is opaque, occlusion 1). Runs on the `*_next` textures after cascade-light, in place:
// it reads only surface voxels and writes only interior ones.
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1, rgba16f) uniform readonly image3D in_normal;
layout(set = 0, binding = 2, rg16f) uniform readonly image3D in_occlusion;
layout(set = 0, binding = 3, rgba16f) uniform image3D light_direct;
layout(set = 0, binding = 4, rgba16f) uniform image3D light_bounce;
layout(set = 0, binding = 5, rgba16f) uniform image3D light_bounce_bounce;
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r)))) return;
    if (imageLoad(in_normal, cascade_texel(0, l, v)).w != 0.5) return;  // solid interior only
    for (int f = 0; f < 6; ++f) {
        ivec3 nb = v + ivec3(face_dir(f));
        if (any(lessThan(nb, ivec3(0))) || any(greaterThanEqual(nb, ivec3(r)))) continue;
        if (imageLoad(in_normal, cascade_texel(0, l, nb)).w != 1.0) continue;
        float coverage = imageLoad(in_occlusion, cascade_texel(f, l, nb)).g;  // what of it is a surface face f shows
        if (coverage <= 0.0) continue;
        // The light is in the level's tile of the *_next scratch (CascadePush.level.z).
        ivec3 from = cascade_texel(f, push.level.z, nb);
        ivec3 to = cascade_texel(f, push.level.z, v);
        imageStore(light_direct, to, vec4(imageLoad(light_direct, from).rgb / coverage, 1.0));
        imageStore(light_bounce, to, vec4(imageLoad(light_bounce, from).rgb / coverage, 1.0));
        imageStore(light_bounce_bounce, to, vec4(imageLoad(light_bounce_bounce, from).rgb / coverage, 1.0));
    }
}
