#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-far` (P14): two cones traced along the same direction from nearby points take
// ever more similar samples further out, so the far part of every cone is traced once per
// voxel and direction and stored: from `cascades.far_split` voxels of the level to the end.
// rgb = radiance gathered by the far part (sky included where it escapes), a = its opacity.
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1) uniform sampler3D precombined;
layout(set = 0, binding = 2, rgba16f) uniform writeonly image3D out_far;
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"
#include "shared/cone_trace.glsl"

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID.xy, int(gl_GlobalInvocationID.z) % r);
    int dir = int(gl_GlobalInvocationID.z) / r;
    if (any(greaterThanEqual(v.xy, ivec2(r))) || dir >= CASCADE_DIRECTIONS) return;
    bool escaped;
    float split = cascade.cone.z * level_voxel(l);
    vec4 far = trace_precombined(voxel_centre(l, v), dir, cascade.cone.x, l, split, cascade.cone.w, escaped);
    if (escaped) far.rgb += (1.0 - far.a) * cascade.sky_radiance.rgb;
    imageStore(out_far, cascade_texel(dir, l, v), far);
}
