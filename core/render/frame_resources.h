// Resources every pass of a frame may read: the per-slot frame constants and the G-buffer.
#pragma once

#include "core/graph/pass_graph.h"
#include "core/vk/resources.h"
#include "shaders/shared/gpu_types.h"

namespace cs {

struct FrameConstantsRing {
    Buffer slots[kFramesInFlight];  // host-visible, one per frame in flight
    void write(uint32_t slot, const gpu::FrameConstants& constants) {
        std::memcpy(slots[slot].mapped(), &constants, sizeof(constants));
    }
};

// G-buffer of one frame (pass `gbuffer`), full resolution.
struct GBuffer {
    Image depth;     // D32_SFLOAT, Vulkan depth 0 (near) .. 1 (far)
    Image normal;    // RGBA16F: xyz unit world normal facing the camera, w 1 where geometry
    Image albedo;    // RGBA16F: rgb diffuse reflectance (the whole albedo, metals' too)
    Image emission;  // RGBA16F: rgb emitted radiance
    // RGBA8_UNORM: r perceptual roughness, g metalness, b dielectric F0 (Material::specular),
    // a 1 where geometry (0 elsewhere, all cleared to 0). 8 bits are the precision these [0,1]
    // factors have in the usual authoring textures; quantisation is 1/255.
    Image material;
};

}  // namespace cs
