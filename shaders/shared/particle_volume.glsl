// The particles' dynamic occlusion volume (P22, pass particle-volume): what of the sun gets
// through the smoke to a point. Included by the passes whose sun cones it shadows (cascade-light,
// screen-trace and fail-trace through direct_light.glsl's sun_visibility, and particle-light).
// The including shader defines PARTICLE_VOLUME_BINDING (b) before including this file: b holds
// the ParticleVolumeConstants, b + 1 the R32UI extinction texture. GLSL only.
#ifndef CONESCOPE_SHADERS_SHARED_PARTICLE_VOLUME_GLSL
#define CONESCOPE_SHADERS_SHARED_PARTICLE_VOLUME_GLSL

#include "particle_types.h"

layout(set = 0, binding = PARTICLE_VOLUME_BINDING) uniform ParticleVolumeBlock { ParticleVolumeConstants particle_volume; };
layout(set = 0, binding = PARTICLE_VOLUME_BINDING + 1) uniform usampler3D particle_extinction;

// exp(-optical depth) along unit `d` from `p` to where the ray leaves the cube: one sample per
// voxel (nearest texel, so a dense voxel cannot be stepped over), Beer-Lambert. Exactly 1.0, with
// no texture read, when the volume holds no particles this frame.
float particle_transmittance(vec3 p, vec3 d) {
    if (particle_volume.info.y == 0u) return 1.0;
    float voxel = particle_volume.origin_voxel.w;
    float res = float(particle_volume.info.x);
    vec3 lo = particle_volume.origin_voxel.xyz, hi = lo + vec3(res * voxel);
    // Slab test: the part of the ray inside the cube.
    // An axis the ray runs parallel to gets a huge slope instead of a division by zero.
    vec3 safe = vec3(abs(d.x) > 1e-6 ? d.x : 1e-6, abs(d.y) > 1e-6 ? d.y : 1e-6, abs(d.z) > 1e-6 ? d.z : 1e-6);
    vec3 inv = 1.0 / safe;
    vec3 t0 = (lo - p) * inv, t1 = (hi - p) * inv;
    float t_in = max(max(max(min(t0.x, t1.x), min(t0.y, t1.y)), min(t0.z, t1.z)), 0.0);
    float t_out = min(min(max(t0.x, t1.x), max(t0.y, t1.y)), max(t0.z, t1.z));
    if (t_out <= t_in) return 1.0;
    int steps = min(int(ceil((t_out - t_in) / voxel)), int(particle_volume.density.z));
    float depth = 0.0;
    for (int i = 0; i < steps; ++i) {
        vec3 q = p + d * (t_in + (float(i) + 0.5) * voxel);
        ivec3 v = clamp(ivec3(floor((q - lo) / voxel)), ivec3(0), ivec3(int(res) - 1));
        depth += float(texelFetch(particle_extinction, v, 0).r);
    }
    return exp(-depth * particle_volume.density.x * voxel * particle_volume.density.y);
}

#endif
