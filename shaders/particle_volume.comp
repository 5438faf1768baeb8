#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `particle-volume` (P22, group cascade-update): the particles' dynamic occlusion volume.
// Two dispatches: push.size.x = 0 clears the R32UI cube; 1 splats every particle's extinction
// into the 8 voxels around its centre (trilinear weights, atomic adds of fixed point). A particle
// of half-width s and opacity a stands for a ball whose centre ray has optical depth
// tau = -ln(1 - a): its extinction integrated over the ball is tau * (2/3) pi s^2, and each voxel
// stores the mean extinction over its volume (1/m, in units of density.x).
// Read by the sun cones of cascade-light and the screen trace, and by particle-light
// (shared/particle_volume.glsl).
#include "shared/particle_types.h"

layout(local_size_x = 64) in;
layout(set = 0, binding = 0) uniform ParticleVolumeBlock { ParticleVolumeConstants particle_volume; };
layout(set = 0, binding = 1, r32ui) uniform uimage3D extinction;
layout(set = 0, binding = 2) readonly buffer Particles { GpuParticle particles[]; };
layout(push_constant) uniform Push { ParticlePush push; };

void main() {
    int res = int(particle_volume.info.x);
    uint id = gl_GlobalInvocationID.x;
    if (push.size.x == 0u) {
        if (id >= uint(res * res * res)) return;
        imageStore(extinction, ivec3(int(id) % res, (int(id) / res) % res, int(id) / (res * res)), uvec4(0u));
        return;
    }
    if (id >= push.size.z) return;
    GpuParticle p = particles[push.size.w + id];
    float s = p.position_size.w;
    float tau = -log(1.0 - min(p.albedo_opacity.a, 0.99));
    float voxel = particle_volume.origin_voxel.w;
    float per_voxel = tau * (2.0 / 3.0) * 3.14159265 * s * s / (voxel * voxel * voxel) / particle_volume.density.x;
    vec3 c = (p.position_size.xyz - particle_volume.origin_voxel.xyz) / voxel - 0.5;
    ivec3 base = ivec3(floor(c));
    vec3 f = c - vec3(base);
    for (int k = 0; k < 8; ++k) {
        ivec3 o = ivec3(k & 1, (k >> 1) & 1, k >> 2);
        ivec3 v = base + o;
        if (any(lessThan(v, ivec3(0))) || any(greaterThanEqual(v, ivec3(res)))) continue;
        vec3 w3 = mix(1.0 - f, f, vec3(o));
        uint add = uint(per_voxel * w3.x * w3.y * w3.z + 0.5);
        if (add > 0u) imageAtomicAdd(extinction, v, add);
    }
}
