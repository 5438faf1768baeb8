#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `particles` (P22, group upscale-combine): the particles blended into the final radiance,
// back to front (the host sorts them by distance, farthest first), each a camera-facing
// billboard depth-tested against the G-buffer depth and faded where it nears the surface behind
// it (soft particles, over one half-width), its light interpolated bilinearly between the
// PARTICLE_GRID^2 vertices particle-light lit (the 2 x 2 quads of the tessellated billboard),
// its opacity a round puff (1 - r^2)^2 times the particle's. A compute pass over the pixels,
// not a raster draw. Binned (push.bin.w = 1, particles.binning): each pixel walks its tile's
// list from particle-bin (particle_bin.comp), the particles that can touch the tile in the
// sorted order, or the whole list where the tile's overflowed its capacity; the same particles
// in the same order through the same code, so the image is bit for bit the brute-force walk's
// (push.bin.w = 0: every pixel walks the whole list, cost pixels x particles).
// push.phase.y: 0 the final image; 1 `particles` view, the particles alone over black; 2
// `particle-lighting` view, the interpolated isotropic irradiance / pi over black.
#include "shared/gpu_types.h"
#include "shared/particle_types.h"
#include "shared/common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform sampler2D gbuffer_depth;
layout(set = 0, binding = 2) readonly buffer Particles { GpuParticle particles[]; };
layout(set = 0, binding = 3) readonly buffer VertexLight { GpuParticleVertexLight vertex_light[]; };
layout(set = 0, binding = 4, rgba16f) uniform image2D final_radiance;
layout(set = 0, binding = 5) readonly buffer TileCounts { uint tile_count[]; };
layout(set = 0, binding = 6) readonly buffer TileLists { uint tile_list[]; };
layout(push_constant) uniform Push { ParticlePush push; };

vec3 vertex_value(uint particle, int i, int j, bool irradiance) {
    GpuParticleVertexLight l = vertex_light[particle * uint(PARTICLE_VERTICES) + uint(j * PARTICLE_GRID + i)];
    return irradiance ? l.irradiance.rgb / PI : l.radiance.rgb;
}

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(pixel), push.size.xy))) return;
    int view = int(push.phase.y);
    vec4 colour = view == 0 ? imageLoad(final_radiance, pixel) : vec4(0.0, 0.0, 0.0, 1.0);
    vec2 size = vec2(push.size.xy);
    vec3 eye = frame.camera_position.xyz;
    float depth = texelFetch(gbuffer_depth, pixel, 0).r;
    vec3 far_point = reconstruct_world_position(pixel, size, 1.0, frame.inv_view_proj);
    vec3 dir = normalize(far_point - eye);
    float scene_t = depth < 1.0 ? length(reconstruct_world_position(pixel, size, depth, frame.inv_view_proj) - eye) : 1e30;
    vec3 right = vec3(frame.view[0][0], frame.view[1][0], frame.view[2][0]);
    vec3 up = vec3(frame.view[0][1], frame.view[1][1], frame.view[2][1]);
    vec3 forward = -vec3(frame.view[0][2], frame.view[1][2], frame.view[2][2]);
    float dir_forward = dot(dir, forward);
    uint tile = uint(pixel.y / PARTICLE_TILE) * push.bin.y + uint(pixel.x / PARTICLE_TILE);
    uint listed = push.bin.w != 0u ? tile_count[tile] : 0xffffffffu;
    bool from_list = listed <= push.bin.x;  // else brute force, or the tile's list overflowed
    uint walk = from_list ? listed : push.size.z;
    for (uint n = 0u; n < walk; ++n) {
        uint k = from_list ? tile_list[tile * push.bin.x + n] : n;
        uint i = push.size.w + k;
        vec4 ps = particles[i].position_size;
        float plane = dot(ps.xyz - eye, forward);  // the billboard's distance along the view axis
        if (plane <= 0.0) continue;
        float t = plane / dir_forward;
        vec3 q = eye + dir * t - ps.xyz;
        float u = dot(q, right) / ps.w, v = dot(q, up) / ps.w;
        float r2 = u * u + v * v;
        if (r2 >= 1.0 || t >= scene_t) continue;
        float shape = (1.0 - r2) * (1.0 - r2);
        float soft = clamp((scene_t - t) / ps.w, 0.0, 1.0);
        float alpha = particles[i].albedo_opacity.a * shape * soft;
        // Bilinear in the quad of the 3 x 3 grid that holds (u, v).
        vec2 g = (vec2(u, v) + 1.0) * 0.5 * float(PARTICLE_GRID - 1);
        ivec2 cell = clamp(ivec2(floor(g)), ivec2(0), ivec2(PARTICLE_GRID - 2));
        vec2 f = g - vec2(cell);
        bool irr = view == 2;
        vec3 light = mix(mix(vertex_value(k, cell.x, cell.y, irr), vertex_value(k, cell.x + 1, cell.y, irr), f.x),
                         mix(vertex_value(k, cell.x, cell.y + 1, irr), vertex_value(k, cell.x + 1, cell.y + 1, irr), f.x), f.y);
        colour.rgb = mix(colour.rgb, light, alpha);
    }
    imageStore(final_radiance, pixel, colour);
}
