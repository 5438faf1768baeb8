// The particles of P22, one definition for GLSL and C++ (see prelude.h). The CPU simulation
// (core/scene/particles.h) writes these, the particle passes read them.
// Spaces: world space, metres; colours linear RGB.
#ifndef CONESCOPE_SHADERS_SHARED_PARTICLE_TYPES_H
#define CONESCOPE_SHADERS_SHARED_PARTICLE_TYPES_H

#include "prelude.h"

CS_GPU_BEGIN

// One live particle at the frame's time: a camera-facing billboard.
struct GpuParticle {
    vec4 position_size;   // xyz: centre, world metres; w: billboard half-width, metres
    vec4 albedo_opacity;  // rgb: single-scattering albedo [0,1]; a: opacity [0,1] at this age
};

// The billboards are tessellated into PARTICLE_GRID x PARTICLE_GRID vertices (2 x 2 quads); the
// light is evaluated at each (particle_light.comp) and interpolated across (particles.comp).
#define PARTICLE_GRID 3
#define PARTICLE_VERTICES (PARTICLE_GRID * PARTICLE_GRID)

// The tile-binned draw (pass particle-bin, shaders/particle_bin.comp): the image is cut into
// PARTICLE_TILE x PARTICLE_TILE pixel tiles; for each, the particles whose billboard can touch
// it, in the sorted (back to front) order, at most `capacity` a tile (particles.bin_capacity).
// A tile's count is the number that touch it, which may exceed the capacity: then its list is
// incomplete and the draw walks the whole sorted list there instead. particle_bin.comp runs
// PARTICLE_BIN_GROUP x PARTICLE_BIN_GROUP tiles a workgroup, one invocation a tile.
#define PARTICLE_TILE 16
#define PARTICLE_BIN_GROUP 8

// What particle-light writes per billboard vertex.
struct GpuParticleVertexLight {
    vec4 radiance;    // rgb: radiance scattered towards the eye (albedo * (phase-weighted SH + sun)); a: unused
    vec4 irradiance;  // rgb: isotropic irradiance, W/m^2: the mean over orientations of a surface's irradiance
                      // there (pi * SH_Y0 * c0, pi L under a uniform sky L), plus the sun's, shadowed; a: sun visibility
};

// particle-light's probe (the SH lobe view's particle): for the one particle push.probe.x names,
// each vertex's incoming radiance (the sun's excepted) as L1 SH per colour channel, basis order
// (Y00, y, z, x) of sh_visibility.glsl. One particle's worth, so the per-vertex buffer stays 32 B.
struct GpuParticleProbeVertex {
    vec4 sh_r, sh_g, sh_b;
};
struct GpuParticleProbe {
    uvec4 header;  // x: the particle (index in the frame's sorted list); y: the serial of the frame that wrote it; zw: unused
    GpuParticleProbeVertex vertices[PARTICLE_VERTICES];
};

// The dynamic occlusion volume of the particles (pass particle-volume, group cascade-update): a
// cube of `resolution`^3 voxels holding the particles' extinction coefficient, read by the sun
// cones of cascade-light and of the screen trace (particle_volume.glsl) and by particle-light.
struct ParticleVolumeConstants {
    vec4 origin_voxel;  // xyz: world position of the cube's min corner, m; w: voxel edge, m
    uvec4 info;         // x: resolution; y: 1 when the volume holds particles this frame (0: readers skip it,
                        // so a scene without particles renders bit for bit as before P22); z: particle count;
                        // w: the frame slot's first particle in the particle buffer
    vec4 density;       // x: extinction (1/m) per stored unit (the fixed point of the R32UI texels);
                        // y: particles.shadow_strength; z: march steps towards the sun; w: unused
};

struct ParticlePush {
    uvec4 size;   // particles: xy the image size; particle-volume: x the step (0 clear, 1 splat);
                  // all: z the particle count, w the frame slot's first particle in the buffer
    vec4 phase;   // x: Henyey-Greenstein g; y: view (0 final, 1 particles alone, 2 particle-lighting); zw: unused
    ivec4 probe;  // particle-light: x the particle whose vertices' SH go into the probe buffer (-1: none);
                  // y the frame's serial, written into the probe's header; zw: unused
    uvec4 bin;    // particle-bin and particles: x the tile lists' capacity (entries a tile); yz the tiles
                  // across and down; w (particles) 1: draw each tile's list, 0: walk the whole list
                  // (particles.binning false, the brute-force reference)
};

CS_GPU_END

CS_GPU_ASSERT_SIZE(GpuParticle, 32);
CS_GPU_ASSERT_SIZE(GpuParticleVertexLight, 32);
CS_GPU_ASSERT_SIZE(GpuParticleProbe, 16 + 48 * PARTICLE_VERTICES);
CS_GPU_ASSERT_SIZE(ParticleVolumeConstants, 48);
CS_GPU_ASSERT_SIZE(ParticlePush, 64);
CS_GPU_ASSERT_OFFSET(GpuParticle, albedo_opacity, 16);

#endif
