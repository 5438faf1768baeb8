#version 460
// Pass `roofline-bandwidth` (issue 13): the device's raw streaming bandwidth, a copy of one
// buffer into another (16 bytes read and 16 written per invocation and step), both far larger
// than the caches. Invocation i copies vec4s i, i + n, i + 2n, ... (n invocations in all), so a
// wave reads and writes contiguous memory.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0, std430) readonly buffer Source { vec4 source[]; };
layout(set = 0, binding = 1, std430) writeonly buffer Destination { vec4 destination[]; };
// size: x vec4s to copy, y invocations
layout(push_constant) uniform Push { uvec4 size; } push;

void main() {
    for (uint i = gl_GlobalInvocationID.x; i < push.size.x; i += push.size.y) destination[i] = source[i];
}
