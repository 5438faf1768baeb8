#version 460
// Pass `upscale`, last step: turns the fail-case count into vkCmdDispatchIndirect arguments
// for `fail-trace` (64 pixels a workgroup); none when the list overflowed.
layout(local_size_x = 1) in;
layout(set = 0, binding = 0) readonly buffer Fails { uint fail_count; uint fail_capacity; };
layout(set = 0, binding = 1) writeonly buffer Args { uint groups_x, groups_y, groups_z; };
void main() {
    groups_x = fail_count <= fail_capacity ? (fail_count + 63u) / 64u : 0u;  // an overflowed list: none (upscale.comp)
    groups_y = 1u;
    groups_z = 1u;
}
