#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-sh` (P24's SH cascades, group cascade-update): for each voxel of each level whose
// light changed this frame, the L1 SH projection of the light its six faces send out
// (shared/sh_cascade.glsl): Bounce-Bounce, every bounce, plus the voxel's own emission where the
// emissive surfaces are lights (then Bounce-Bounce leaves it out, and the pixels add it; a
// reflection must still show it).
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1, rgba16f) uniform readonly image3D in_bounce_bounce;
layout(set = 0, binding = 2, rgba16f) uniform readonly image3D in_input;
layout(set = 0, binding = 3, rgba16f) uniform writeonly image3D out_sh;
// level.x: the level; level.y: 1 when the emissive surfaces are lights (add Input's emission).
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"
#include "shared/sh_cascade.glsl"

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r)))) return;
    bool add_emission = push.level.y != 0;
    vec4 c[SH_CASCADE_SLOTS] = vec4[](vec4(0.0), vec4(0.0), vec4(0.0), vec4(0.0));
    for (int f = 0; f < CASCADE_FACES; ++f) {
        ivec3 t = cascade_texel(f, l, v);
        vec4 s = imageLoad(in_bounce_bounce, t);
        if (add_emission) s.rgb += imageLoad(in_input, t).rgb;
        vec4 lobe = sh_cascade_face_lobe(f);
        for (int k = 0; k < SH_CASCADE_SLOTS; ++k) c[k] += lobe[k] * s;
    }
    for (int k = 0; k < SH_CASCADE_SLOTS; ++k) imageStore(out_sh, cascade_texel(k, l, v), c[k]);
}
