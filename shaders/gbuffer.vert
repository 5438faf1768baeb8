#version 460
#extension GL_GOOGLE_include_directive : require
// G-buffer fill (pass `gbuffer`): transforms mesh instances into clip space.
#include "shared/gpu_types.h"

layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(push_constant) uniform Draw { DrawConstants draw; };

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in uint in_material;

layout(location = 0) out vec3 out_world_position;
layout(location = 1) out vec3 out_world_normal;
layout(location = 2) flat out uint out_material;

void main() {
    vec4 world = draw.model * vec4(in_position, 1.0);
    out_world_position = world.xyz;
    out_world_normal = mat3(draw.model) * in_normal;  // model is rigid: no inverse-transpose needed
    out_material = in_material;
    gl_Position = frame.view_proj * world;
}
