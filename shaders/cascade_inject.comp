#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-inject` (P9, Input Light): the radiance each voxel face emits by itself or
// reflects straight from the point lights: emission + albedo / pi * sum I cos / d^2.
// Point lights are not shadowed here; the cone traces that gather this texture are.
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 2) readonly buffer Lights { GpuPointLight lights[]; };
layout(set = 0, binding = 3, rgba16f) uniform readonly image3D in_albedo;
layout(set = 0, binding = 4, rgba16f) uniform readonly image3D in_emission;
layout(set = 0, binding = 5, rgba16f) uniform writeonly image3D out_input;
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"

const float PI = 3.14159265358979;

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r)))) return;
    vec3 p = voxel_centre(l, v);
    for (int f = 0; f < 6; ++f) {
        ivec3 t = cascade_texel(f, l, v);
        vec3 albedo = imageLoad(in_albedo, t).rgb;
        vec3 radiance = imageLoad(in_emission, t).rgb;
        vec3 n = face_dir(f);
        for (uint i = 0; i < frame.frame_info.z; ++i) {
            vec3 to_light = lights[i].position_radius.xyz - p;
            float rad = max(lights[i].position_radius.w, 0.5 * level_voxel(l));
            float d2 = max(dot(to_light, to_light), rad * rad);
            radiance += albedo / PI * lights[i].intensity.rgb * max(dot(n, normalize(to_light)), 0.0) / d2;
        }
        imageStore(out_input, t, vec4(radiance, 0.0));
    }
}
