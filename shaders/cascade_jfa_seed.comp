#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-jfa-seed` (P24, group specular): the seeds of jump flooding for each level that
// updated (shared/jump_flood.glsl): a geometry seed where the voxel is occupied, a light seed
// where it emits or holds a point light; parity 0 of both fields.
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 2, rg16f) uniform readonly image3D in_occlusion;
layout(set = 0, binding = 3, rgba16f) uniform readonly image3D in_input;
layout(set = 0, binding = 4, r32ui) uniform writeonly uimage3D out_seeds;
layout(set = 0, binding = 5) readonly buffer Lights { GpuPointLight lights[]; };
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"
#include "shared/jump_flood.glsl"

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r)))) return;
    bool occupied = false, emits = false;
    for (int f = 0; f < CASCADE_FACES; ++f) {
        ivec3 t = cascade_texel(f, l, v);
        occupied = occupied || imageLoad(in_occlusion, t).r >= JFA_OCCUPIED;
        vec3 e = imageLoad(in_input, t).rgb;
        emits = emits || max(e.r, max(e.g, e.b)) > 0.0;
    }
    for (uint i = 0u; i < frame.frame_info.z && !emits; ++i)
        emits = all(equal(ivec3(floor(level_coord(l, lights[i].position_radius.xyz))), v));
    imageStore(out_seeds, cascade_texel(2 * JFA_FIELD_GEOMETRY, push.level.z, v), uvec4(occupied ? jfa_pack(v) : JFA_NONE));
    imageStore(out_seeds, cascade_texel(2 * JFA_FIELD_LIGHTS, push.level.z, v), uvec4(emits ? jfa_pack(v) : JFA_NONE));
}
