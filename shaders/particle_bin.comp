#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `particle-bin` (P22, group upscale-combine): for each PARTICLE_TILE^2 screen tile, the
// particles whose billboard can touch it, in the sorted order (farthest first), so the draw
// (particles.comp) walks only its tile's list and blends the same particles in the same order:
// the image is bit for bit the whole-list walk's. One invocation a tile, PARTICLE_BIN_GROUP^2
// tiles a workgroup; per batch of 64 particles the workgroup projects each once into shared
// memory and every tile tests the 64 rectangles in order, appending the ones it meets. Serial
// per tile keeps the order without a scan (one barrier pair a batch; a per-tile workgroup with a
// prefix sum needs a dozen, which llvmpipe pays dearly for: docs/pipeline-decisions.md).
//
// The bound is conservative: the billboard is the disk of radius position_size.w in the plane
// through its centre facing the view axis (as particles.comp intersects it), inside the square
// centre +- w right +- w up, whose projected corners bound it on screen; padded one pixel for the
// rounding between this projection and the draw's per-pixel ray. A billboard whose square
// reaches the camera plane (a corner at clip w <= 0) or whose bound is not finite covers every
// tile; one clearly behind the camera (the draw skips plane <= 0) none. The depth and soft
// tests are the draw's.
#include "shared/gpu_types.h"
#include "shared/particle_types.h"

layout(local_size_x = PARTICLE_BIN_GROUP, local_size_y = PARTICLE_BIN_GROUP) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) readonly buffer Particles { GpuParticle particles[]; };
layout(set = 0, binding = 2) writeonly buffer TileCounts { uint tile_count[]; };
layout(set = 0, binding = 3) writeonly buffer TileLists { uint tile_list[]; };
layout(push_constant) uniform Push { ParticlePush push; };

const uint kBatch = PARTICLE_BIN_GROUP * PARTICLE_BIN_GROUP;
shared ivec4 rect[kBatch];  // tiles touched, inclusive: x0, y0, x1, y1 (x0 > x1: none)

ivec4 tile_rect(uint k) {
    const ivec4 none = ivec4(1, 1, 0, 0);
    const ivec4 every = ivec4(0, 0, ivec2(push.bin.yz) - 1);
    vec4 ps = particles[push.size.w + k].position_size;
    vec3 eye = frame.camera_position.xyz;
    vec3 right = vec3(frame.view[0][0], frame.view[1][0], frame.view[2][0]);
    vec3 up = vec3(frame.view[0][1], frame.view[1][1], frame.view[2][1]);
    vec3 forward = -vec3(frame.view[0][2], frame.view[1][2], frame.view[2][2]);
    float plane = dot(ps.xyz - eye, forward);
    float reach = length(ps.xyz - eye) + ps.w;
    if (plane < -1e-4 * reach) return none;  // behind the camera beyond any rounding: the draw skips it
    vec2 size = vec2(push.size.xy);
    vec2 lo = vec2(3.0e38), hi = vec2(-3.0e38);
    for (int c = 0; c < 4; ++c) {
        vec2 s = vec2((c & 1) != 0 ? 1.0 : -1.0, (c & 2) != 0 ? 1.0 : -1.0);
        vec4 clip = frame.view_proj * vec4(ps.xyz + ps.w * (s.x * right + s.y * up), 1.0);
        if (!(clip.w > 1e-6 * reach)) return every;
        vec2 p = (clip.xy / clip.w * 0.5 + 0.5) * size - 0.5;  // pixel-centre coordinates
        lo = min(lo, p);
        hi = max(hi, p);
    }
    lo -= 1.0;
    hi += 1.0;
    if (any(isnan(lo)) || any(isnan(hi)) || any(isinf(lo)) || any(isinf(hi))) return every;
    if (hi.x < 0.0 || hi.y < 0.0 || lo.x > size.x - 1.0 || lo.y > size.y - 1.0) return none;  // off screen
    ivec2 first = ivec2(clamp(floor(lo), vec2(0.0), size - 1.0)) / PARTICLE_TILE;
    ivec2 last = ivec2(clamp(ceil(hi), vec2(0.0), size - 1.0)) / PARTICLE_TILE;
    return ivec4(first, last);
}

void main() {
    ivec2 tile = ivec2(gl_GlobalInvocationID.xy);
    bool inside = all(lessThan(uvec2(tile), push.bin.yz));
    uint index = uint(tile.y) * push.bin.y + uint(tile.x);
    uint capacity = push.bin.x;
    uint touching = 0u;
    for (uint start = 0u; start < push.size.z; start += kBatch) {  // uniform: barriers are legal
        uint k = start + gl_LocalInvocationIndex;
        rect[gl_LocalInvocationIndex] = k < push.size.z ? tile_rect(k) : ivec4(1, 1, 0, 0);
        barrier();
        uint batch = min(kBatch, push.size.z - start);
        if (inside) {
            for (uint b = 0u; b < batch; ++b) {
                ivec4 r = rect[b];
                if (all(greaterThanEqual(tile, r.xy)) && all(lessThanEqual(tile, r.zw))) {
                    if (touching < capacity) tile_list[index * capacity + touching] = start + b;
                    ++touching;
                }
            }
        }
        barrier();
    }
    if (inside) tile_count[index] = touching;
}
