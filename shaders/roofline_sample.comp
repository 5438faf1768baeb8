#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `roofline-sample` (issue 13): the device's raw trilinear 3D sample rate. Each
// invocation takes push.size.y trilinear samples of a volume of the cascades' light-texture
// format and size, marching like a cone: from its own start, half a texel a step along a
// diagonal, between texel centres (so every sample blends 8 texels), neighbouring invocations
// at neighbouring texels (a coherent march, the best case a cone trace can hope for). The sum
// is stored only where it cannot be (a negative sum of non-negative texels), so the compiler
// keeps every sample and the pass writes next to nothing.
#define FETCH_COUNT_BINDING 2
#include "shared/fetch_count.glsl"

layout(local_size_x = 64) in;
layout(set = 0, binding = 0) uniform sampler3D volume;
layout(set = 0, binding = 1, std430) writeonly buffer Sink { vec4 sink[]; };
// size: x invocations, y samples per invocation
layout(push_constant) uniform Push { uvec4 size; } push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < push.size.x) {
        vec3 texels = vec3(textureSize(volume, 0));
        uvec3 t = uvec3(i % uint(texels.x), (i / uint(texels.x)) % uint(texels.y),
                        (i / uint(texels.x * texels.y)) % uint(texels.z));
        vec3 p = vec3(t) + vec3(0.25, 0.5, 0.75);
        vec3 step = vec3(0.5, 0.5, 0.5) / texels;
        vec3 uvw = p / texels;
        vec4 sum = vec4(0.0);
        for (uint k = 0u; k < push.size.y; ++k) {
            sum += COUNTED(textureLod(volume, fract(uvw), 0.0));
            uvw += step;
        }
        if (sum.x < 0.0) sink[i % 64u] = sum;
    }
    fetch_count_flush();
}
