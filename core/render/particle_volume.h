// The particles' dynamic occlusion volume (P22), as the passes that read it bind it: the per-slot
// ParticleVolumeConstants and the R32UI extinction cube (shaders/shared/particle_volume.glsl).
// Owned by the renderer and made before the cascades, whose light pass reads it (as do the
// screen trace, the fail trace and particle-light); written by pass particle-volume
// (core/passes/particles.h). With no particles its constants say "empty" and readers skip it.
#pragma once

#include "core/graph/binding_table.h"
#include "core/vk/resources.h"
#include "shaders/shared/particle_types.h"

#include <cstring>

namespace cs {

struct ParticleVolume {
    Buffer constants[kFramesInFlight];  // host-visible ParticleVolumeConstants, one per frame in flight
    Image extinction;                   // R32UI, resolution^3: mean extinction per voxel in units of density.x
    UniqueHandle<VkSampler> nearest;

    void write(uint32_t slot, const gpu::ParticleVolumeConstants& c) { std::memcpy(constants[slot].mapped(), &c, sizeof c); }
    // Adds the two rows a reader's shader declares at PARTICLE_VOLUME_BINDING = first.
    void bind(BindingTable& table, uint32_t first) {
        table.uniform(first, constants).sampled_image(first + 1, extinction, nearest);
    }
};

}  // namespace cs
